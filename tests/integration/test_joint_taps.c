// SPDX-License-Identifier: Apache-2.0
/*
 * test_joint_taps.c - the joint-angle path's numerator taps against the
 * command noise (docs/results.md, "Command noise"), through the same code
 * fja_sim runs: P1's full row, P3's female ankle and P4, with the firmware
 * default (seven taps at 54 Hz), with six taps at 50 Hz (the joint path of
 * the earlier default) and with eight taps at 54 Hz (ctrl_ph_taps,
 * ctrl_ph_hz; ctrl.design.ph_taps and ph_hz in the stored record), each with
 * the default's declared 0.2 ms current loop, in every run (class_designs =
 * 0: not the firmware's per-class designs).  The runs happen once, in the
 * group setup (a SHARED fixture).
 *
 * Measured: P1 cmd_rms 10.49 (six) -> 7.19 (seven) -> 5.10 N m (eight), P4
 * 12.02 -> 9.99 -> 8.28 N m; ankle lag 8.43 -> 8.96 -> 10.17 deg.  Claimed:
 *   seven taps cut the command noise: P1 cmd_rms <= 0.75 x six's, P4
 *   cmd_rms_full <= 0.9 x, neither at the current limit;
 *   eight cut it further (P1 <= 0.8 x seven's) but the ankle then lags
 *   beyond P3's 10 degrees, which is why seven is the default.
 * The default's own targets are the P1, P3 and P4 entries.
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
    taps_run_t def;   /**< the firmware default (seven taps at 54 Hz) */
    taps_run_t six;   /**< ctrl_ph_taps = 6, ctrl_ph_hz = 50 */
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
    if (ankle == NULL || sim_p1_run_row(prm, SIM_CONTROL_FULL, &r->p1) != FJA_OK ||
        sim_p3_run_case(prm, ankle, &r->ankle) != FJA_OK ||
        sim_p4_run(prm, &r->p4, NULL) != FJA_OK) {
        return -1;
    }
    return 0;
}

static int run_all(void *buf)
{
    taps_runs_t *r = buf;
    sim_params_t prm;
    sim_params_default(&prm);
    prm.class_designs = 0u; /* the shared default design in every run */
    sim_params_t six = prm;
    six.ctrl_ph_taps = 6.0;
    six.ctrl_ph_hz = 50.0;
    sim_params_t eight = prm;
    eight.ctrl_ph_taps = 8.0;
    return (run_one(&prm, &r->def) == 0 && run_one(&six, &r->six) == 0 &&
            run_one(&eight, &r->eight) == 0)
               ? 0
               : -1;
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
    print_run(&r->six, "6 taps");
    print_run(&r->eight, "8 taps");
    *state = r;
    return 0;
}

static const taps_runs_t *runs(void **state)
{
    const taps_runs_t *r = *state;
    EXPECT_NO_FAULT("default P1", r->def.p1.health.fault);
    EXPECT_NO_FAULT("default P4", r->def.p4.health_full.fault);
    EXPECT_NO_FAULT("6 taps P1", r->six.p1.health.fault);
    EXPECT_NO_FAULT("8 taps P1", r->eight.p1.health.fault);
    EXPECT_NO_FAULT("8 taps ankle", r->eight.ankle.health.fault);
    EXPECT_NO_FAULT("8 taps P4", r->eight.p4.health_full.fault);
    return r;
}

static void test_joint_taps_seven_cut_the_command_noise(void **state)
{
    const taps_runs_t *r = runs(state);
    EXPECT_LE("P1 cmd_rms, default / 6 taps",
              r->def.p1.effort.cmd_rms_nm / r->six.p1.effort.cmd_rms_nm, 0.75);
    EXPECT_LE("P4 cmd_rms_full, default / 6 taps",
              r->def.p4.effort_full.cmd_rms_nm / r->six.p4.effort_full.cmd_rms_nm, 0.9);
    EXPECT_LE("P1 clip_frac, default", r->def.p1.effort.clip_frac, 0.0);
    EXPECT_LE("P4 clip_frac_full, default", r->def.p4.effort_full.clip_frac, 0.0);
    expect_done();
}

static void test_joint_taps_eight_cut_more_but_the_ankle_lags(void **state)
{
    const taps_runs_t *r = runs(state);
    EXPECT_LE("P1 cmd_rms, 8 taps / default",
              r->eight.p1.effort.cmd_rms_nm / r->def.p1.effort.cmd_rms_nm, 0.8);
    EXPECT_LE("ankle_f lag to 8 Hz [deg], default", r->def.ankle.max_lag_deg_8hz, 10.0);
    EXPECT_GE("ankle_f lag to 8 Hz [deg], 8 taps (beyond P3's target)",
              r->eight.ankle.max_lag_deg_8hz, 10.0);
    expect_done();
}

int main(int argc, char **argv)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_joint_taps_seven_cut_the_command_noise),
        cmocka_unit_test(test_joint_taps_eight_cut_more_but_the_ankle_lags),
    };
    return RUN_PROTOCOL_TESTS(tests, argc, argv, setup, free_state_);
}
