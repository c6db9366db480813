/*
 * test_joint_taps.c - the joint-angle path's numerator taps against the
 * command noise (issue 9, "Command noise against transparency" in README.md),
 * through the same code fja_sim runs: P1's full row, P3's female ankle and P4,
 * once with the firmware default (six taps) and once with eight
 * (ctrl_ph_taps = 8; ctrl.design.ph_taps in the stored record).  The runs
 * happen once, in the group setup (a SHARED fixture).
 *
 * What is claimed for eight taps (measured: P1 cmd_rms 10.35 -> 4.87 N m,
 * P4 12.10 -> 8.09 N m; ankle 0.74 dB, 9.57 deg; P4 0.87 %):
 *   the command noise falls: P1 cmd_rms <= 0.6 x the default's, P4
 *   cmd_rms_full <= 0.75 x, neither at the current limit;
 *   the transparency targets of P3 (ankle within 1 dB and 10 deg to 8 Hz)
 *   and P4 (<= 1 %) still hold;
 *   P1's friction targets (mean |a2| <= 1.5e-4, worst |a2| <= 3e-4) hold.
 * What is not claimed: P1's mean |a3| (3.0e-5 here, against the floor's
 * 4.6e-6 + 2e-5): it scatters by +-5e-5 between neighbouring corners for
 * six taps as for eight (README), so it is not pinned here.
 */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "sim_protocols.h"
#include "sim_test_util.h"

typedef struct {
    sim_p1_row_t p1;
    sim_p3_case_t ankle;
    sim_p4_result_t p4;
} taps_run_t;

typedef struct {
    taps_run_t def;   /**< the firmware default (six taps) */
    taps_run_t eight; /**< ctrl_ph_taps = 8 */
} taps_runs_t;

static int run_one(const sim_params_t *prm, taps_run_t *r)
{
    sim_case_t cases[SIM_P3_CASES];
    const size_t n = sim_p3_cases(prm, cases);
    const sim_case_t *ankle = NULL;
    for (size_t i = 0; i < n; ++i) {
        if (strcmp(cases[i].name, "ankle_f") == 0) {
            ankle = &cases[i];
        }
    }
    if (ankle == NULL || sim_p1_run_row(prm, SIM_CONTROL_FULL, &r->p1) != SIM_OK ||
        sim_p3_run_case(prm, ankle, &r->ankle) != SIM_OK ||
        sim_p4_run(prm, &r->p4, NULL) != SIM_OK) {
        return -1;
    }
    return 0;
}

static int run_all(void *buf)
{
    taps_runs_t *r = buf;
    sim_params_t prm;
    sim_params_default(&prm);
    sim_params_t eight = prm;
    eight.ctrl_ph_taps = 8.0;
    return (run_one(&prm, &r->def) == 0 && run_one(&eight, &r->eight) == 0) ? 0 : -1;
}

static void print_run(const taps_run_t *r, const char *what)
{
    printf("  %-8s P1 cmd_rms %.3f N m clip %.4f a2 % .3e a3 % .3e worst %.3e %.3e | ankle %.3f dB "
           "%.2f deg | P4 ratio %.5f cmd_rms %.3f N m clip %.4f\n",
           what, r->p1.effort.cmd_rms_nm, r->p1.effort.clip_frac, r->p1.a2, r->p1.a3,
           r->p1.a2_worst, r->p1.a3_worst, r->ankle.max_gain_db_8hz, r->ankle.max_lag_deg_8hz,
           r->p4.rms_full / r->p4.rms_none, r->p4.effort_full.cmd_rms_nm,
           r->p4.effort_full.clip_frac);
}

static int setup(void **state)
{
    taps_runs_t *r = calloc(1u, sizeof *r);
    if (r == NULL || cached_run_(r, sizeof *r, run_all) != 0) {
        free(r);
        return -1;
    }
    print_run(&r->def, "default");
    print_run(&r->eight, "8 taps");
    *state = r;
    return 0;
}

static const taps_runs_t *runs(void **state)
{
    const taps_runs_t *r = *state;
    EXPECT_NO_FAULT("default P1", r->def.p1.health.fault);
    EXPECT_NO_FAULT("8 taps P1", r->eight.p1.health.fault);
    EXPECT_NO_FAULT("8 taps ankle", r->eight.ankle.health.fault);
    EXPECT_NO_FAULT("8 taps P4", r->eight.p4.health_full.fault);
    return r;
}

static void test_joint_taps_eight_cut_the_command_noise(void **state)
{
    const taps_runs_t *r = runs(state);
    EXPECT_LE("P1 cmd_rms, 8 taps / default", r->eight.p1.effort.cmd_rms_nm /
              r->def.p1.effort.cmd_rms_nm, 0.6);
    EXPECT_LE("P4 cmd_rms_full, 8 taps / default", r->eight.p4.effort_full.cmd_rms_nm /
              r->def.p4.effort_full.cmd_rms_nm, 0.75);
    EXPECT_LE("P1 clip_frac, 8 taps", r->eight.p1.effort.clip_frac, 0.0);
    EXPECT_LE("P4 clip_frac_full, 8 taps", r->eight.p4.effort_full.clip_frac, 0.0);
    expect_done();
}

static void test_joint_taps_eight_keep_the_transparency(void **state)
{
    const taps_runs_t *r = runs(state);
    EXPECT_ABS_LE("ankle_f max |gain| to 8 Hz [dB], 8 taps", r->eight.ankle.max_gain_db_8hz, 1.0);
    EXPECT_LE("ankle_f lag to 8 Hz [deg], 8 taps", r->eight.ankle.max_lag_deg_8hz, 10.0);
    EXPECT_LE("P4 rms_full / rms_none, 8 taps", r->eight.p4.rms_full / r->eight.p4.rms_none, 0.01);
    expect_done();
}

static void test_joint_taps_eight_keep_the_friction_targets(void **state)
{
    const taps_runs_t *r = runs(state);
    EXPECT_ABS_LE("P1 mean a2 [N m], 8 taps", r->eight.p1.a2, 1.5e-4);
    EXPECT_LE("P1 worst |a2| [N m], 8 taps", r->eight.p1.a2_worst, 3e-4);
    expect_done();
}

int main(int argc, char **argv)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_joint_taps_eight_cut_the_command_noise),
        cmocka_unit_test(test_joint_taps_eight_keep_the_transparency),
        cmocka_unit_test(test_joint_taps_eight_keep_the_friction_targets),
    };
    return RUN_PROTOCOL_TESTS(tests, argc, argv, setup, free_state_);
}
