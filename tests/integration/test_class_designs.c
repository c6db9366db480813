// SPDX-License-Identifier: Apache-2.0
/*
 * test_class_designs.c - the firmware's design per joint class
 * (fja_ctrl_cfg_default_class, chosen by `fja_design --choose-classes`)
 * against the targets of a design per joint, from the figures fja_sim
 * prints: P1's cmd_rms_by_class, P4's cmd_rms_full_by_class and each P3
 * case, run with its class's design (docs/protocols.md, "Joint classes").
 *
 *   knee (female and male) and hip: P1 and P4 cmd_rms at most 3 N m, no
 *     tick at the current limit, and the class's P3 cases within 1 dB and
 *     10 degrees up to 8 Hz;
 *   ankle: P1 and P4 cmd_rms below the shared default design's (every
 *     class on fja_ctrl_cfg_default, class_designs = 0), no tick at the
 *     current limit, and the ankle within 1 dB and 10 degrees;
 *   each class's runs are on the firmware's design for it: the
 *     configuration the simulator builds for a class is fja_app_cfg_set_class's.
 * The other targets (P1 means, P2, P4's ratio, P6) run with the knee's
 * design and are the protocols' own entries.
 */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "fja_app.h"
#include "fja_defaults.h"
#include "sim_loop.h"
#include "sim_protocols.h"
#include "sim_test_util.h"

enum { ANKLE = 0, KNEE = 1, HIP = 2 }; /* sim_effort_class order */

typedef struct {
    sim_p1_result_t p1;
    sim_p4_result_t p4;
    sim_p3_result_t p3;
    sim_p1_row_t p1_shared; /**< the full row, shared default design */
    sim_p4_result_t p4_shared;
} class_design_runs_t;

static int run_all(void *buf)
{
    class_design_runs_t *r = buf;
    sim_params_t def;
    sim_params_default(&def);
    sim_params_t shared = def;
    shared.class_designs = 0u;
    const bool ok = sim_p1_run(&def, &r->p1) == FJA_OK &&
                    sim_p4_run(&def, &r->p4, NULL) == FJA_OK &&
                    sim_p3_run(&def, &r->p3) == FJA_OK &&
                    sim_p1_run_row(&shared, SIM_CONTROL_FULL, &r->p1_shared) == FJA_OK &&
                    sim_p4_run_rows(&shared, &r->p4_shared, NULL) == FJA_OK;
    return ok ? 0 : -1;
}

static int setup(void **state)
{
    class_design_runs_t *r = calloc(1u, sizeof *r);
    if (r == NULL || cached_run_(r, sizeof *r, run_all) != 0) {
        free(r);
        return -1;
    }
    for (size_t i = 0; i < SIM_EFFORT_CLASSES; ++i) {
        printf(
            "  %-5s design: P1 cmd_rms %.3f N m clip %.4f;  P4 cmd_rms_full %.3f N m clip %.4f\n",
            sim_joint_class_name(sim_effort_class(i)), r->p1.class_effort[i].cmd_rms_nm,
            r->p1.class_effort[i].clip_frac, r->p4.class_effort_full[i].cmd_rms_nm,
            r->p4.class_effort_full[i].clip_frac);
    }
    printf("  shared default design: P1 cmd_rms %.3f N m;  P4 cmd_rms_full %.3f N m\n",
           r->p1_shared.effort.cmd_rms_nm, r->p4_shared.effort_full.cmd_rms_nm);
    for (size_t i = 0; i < r->p3.n_cases; ++i) {
        const sim_p3_case_t *c = &r->p3.cases[i];
        printf("  P3 %-8s (%s design): %.3f dB, %.2f deg to 8 Hz, peak %.3f dB\n", c->name,
               sim_joint_class_name(c->cls), c->max_gain_db_8hz, c->max_lag_deg_8hz, c->peak_db);
    }
    *state = r;
    return 0;
}

static const sim_p3_case_t *find_case(void **state, const char *name)
{
    const class_design_runs_t *r = *state;
    for (size_t i = 0; i < r->p3.n_cases; ++i) {
        if (strcmp(r->p3.cases[i].name, name) == 0) {
            return &r->p3.cases[i];
        }
    }
    fail_msg("no P3 case %s", name);
    return NULL;
}

/* P1 and P4 effort of class i's design: at most limit_nm, never at the limit. */
static void expect_effort(const class_design_runs_t *r, size_t i, double limit_nm)
{
    const char *name = sim_joint_class_name(sim_effort_class(i));
    char what[80];
    (void)snprintf(what, sizeof what, "%s design: P1 cmd_rms [N m]", name);
    EXPECT_LE(what, r->p1.class_effort[i].cmd_rms_nm, limit_nm);
    (void)snprintf(what, sizeof what, "%s design: P1 clip_frac", name);
    EXPECT_LE(what, r->p1.class_effort[i].clip_frac, 0.0);
    (void)snprintf(what, sizeof what, "%s design: P4 cmd_rms_full [N m]", name);
    EXPECT_LE(what, r->p4.class_effort_full[i].cmd_rms_nm, limit_nm);
    (void)snprintf(what, sizeof what, "%s design: P4 clip_frac_full", name);
    EXPECT_LE(what, r->p4.class_effort_full[i].clip_frac, 0.0);
    EXPECT_NO_FAULT(name, r->p1.class_health[i].fault | r->p4.class_health_full[i].fault);
}

/* A P3 case of class cls within 1 dB and 10 degrees to 8 Hz. */
static void expect_case(void **state, const char *name, sim_joint_class_t cls)
{
    const sim_p3_case_t *c = find_case(state, name);
    expect_true_(EXPECT_HARD_, c->cls == cls, "P3 %s ran the %s design, expected the %s one", name,
                 sim_joint_class_name(c->cls), sim_joint_class_name(cls));
    printf("  %s:\n", name);
    EXPECT_ABS_LE("max |gain| up to 8 Hz [dB]", c->max_gain_db_8hz, 1.0);
    EXPECT_LE("max lag up to 8 Hz [deg]", c->max_lag_deg_8hz, 10.0);
    EXPECT_NO_FAULT(name, c->health.fault);
}

static void test_class_designs_knee_command_is_at_most_3nm(void **state)
{
    expect_effort(*state, KNEE, 3.0);
    expect_done();
}

static void test_class_designs_knees_are_within_1db_and_10deg_to_8hz(void **state)
{
    expect_case(state, "knee_f", SIM_CLASS_KNEE);
    expect_case(state, "knee_m", SIM_CLASS_KNEE);
    expect_done();
}

static void test_class_designs_hip_command_is_at_most_3nm(void **state)
{
    expect_effort(*state, HIP, 3.0);
    expect_done();
}

static void test_class_designs_hip_is_within_1db_and_10deg_to_8hz(void **state)
{
    expect_case(state, "hip_m", SIM_CLASS_HIP);
    expect_done();
}

static void test_class_designs_ankle_command_is_below_the_shared_design(void **state)
{
    const class_design_runs_t *r = *state;
    /* below the shared design's: by a tenth of a per cent at least */
    EXPECT_LE("ankle design P1 cmd_rms / shared design's",
              r->p1.class_effort[ANKLE].cmd_rms_nm / r->p1_shared.effort.cmd_rms_nm, 0.999);
    EXPECT_LE("ankle design P4 cmd_rms_full / shared design's",
              r->p4.class_effort_full[ANKLE].cmd_rms_nm / r->p4_shared.effort_full.cmd_rms_nm,
              0.999);
    EXPECT_LE("ankle design P1 clip_frac", r->p1.class_effort[ANKLE].clip_frac, 0.0);
    EXPECT_LE("ankle design P4 clip_frac_full", r->p4.class_effort_full[ANKLE].clip_frac, 0.0);
    EXPECT_NO_FAULT("ankle", r->p1.class_health[ANKLE].fault);
    expect_case(state, "ankle_f", SIM_CLASS_ANKLE);
    expect_done();
}

static void test_class_designs_each_class_runs_its_firmware_design(void **state)
{
    (void)state;
    sim_params_t def;
    sim_params_default(&def);
    for (unsigned c = 0; c < (unsigned)SIM_CLASS_COUNT; ++c) {
        sim_params_t prm;
        sim_params_for_class(&def, (sim_joint_class_t)c, &prm);
        fja_app_cfg_t sim_cfg;
        fja_app_cfg_t fw_cfg;
        fja_app_cfg_default(&fw_cfg);
        expect_true_(EXPECT_HARD_,
                     sim_loop_app_cfg(&prm, &sim_cfg) == FJA_OK &&
                         fja_app_cfg_set_class(&fw_cfg, c) == FJA_OK,
                     "class %u: no configuration", c);
        const fja_design_cfg_t *a = &sim_cfg.ctrl.design;
        const fja_design_cfg_t *b = &fw_cfg.ctrl.design;
        expect_true_(EXPECT_TARGET_,
                     sim_cfg.joint_class == c && a->ph_order == b->ph_order &&
                         a->ph_taps == b->ph_taps && a->ph_hz == b->ph_hz &&
                         a->ph_zeta == b->ph_zeta && a->ph_extra_poles == b->ph_extra_poles &&
                         a->ph_extra_hz == b->ph_extra_hz && a->q_hz == b->q_hz &&
                         a->lq_r == b->lq_r && a->pr_hz == b->pr_hz,
                     "class %s: the simulator's joint_class %u, ph %u taps at %g Hz (%u poles at "
                     "%g Hz); the firmware's %u taps at %g Hz (%u poles at %g Hz)",
                     sim_joint_class_name((sim_joint_class_t)c), (unsigned)sim_cfg.joint_class,
                     (unsigned)a->ph_taps, (double)a->ph_hz, (unsigned)a->ph_extra_poles,
                     (double)a->ph_extra_hz, (unsigned)b->ph_taps, (double)b->ph_hz,
                     (unsigned)b->ph_extra_poles, (double)b->ph_extra_hz);
    }
    /* and the classes differ where the tool chose differently */
    fja_ctrl_cfg_t knee, ankle;
    expect_true_(EXPECT_HARD_,
                 fja_ctrl_cfg_default_class(&knee, FJA_JOINT_KNEE) == FJA_OK &&
                     fja_ctrl_cfg_default_class(&ankle, FJA_JOINT_ANKLE) == FJA_OK &&
                     fja_ctrl_cfg_default_class(&ankle, FJA_JOINT_CLASS_COUNT) == FJA_ERR_RANGE,
                 "fja_ctrl_cfg_default_class");
    expect_true_(EXPECT_TARGET_, knee.design.ph_hz != ankle.design.ph_hz,
                 "knee and ankle joint paths differ: %g / %g Hz", (double)knee.design.ph_hz,
                 (double)ankle.design.ph_hz);
    expect_done();
}

int main(int argc, char **argv)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_class_designs_knee_command_is_at_most_3nm),
        cmocka_unit_test(test_class_designs_knees_are_within_1db_and_10deg_to_8hz),
        cmocka_unit_test(test_class_designs_hip_command_is_at_most_3nm),
        cmocka_unit_test(test_class_designs_hip_is_within_1db_and_10deg_to_8hz),
        cmocka_unit_test(test_class_designs_ankle_command_is_below_the_shared_design),
        cmocka_unit_test(test_class_designs_each_class_runs_its_firmware_design),
    };
    return RUN_PROTOCOL_TESTS(tests, argc, argv, setup, free_state_);
}
