// SPDX-License-Identifier: Apache-2.0
/*
 * test_joint_classes.c - the joint classes of docs/protocols.md on the
 * simulated actuator: each P3 case runs with its class's design, P1 and P4
 * with the knee's, and P1 and P4 report the full row's effort with every
 * class's design (sim_p1_result_t.class_effort, sim_p4_result_t
 * .class_effort_full; JSON cmd_rms_by_class, cmd_rms_full_by_class).
 *
 * A class's design is the shared ctrl_* design with the class's overrides
 * (<class>_ctrl_* keys, sim_params_for_class).  These runs set
 * class_designs = 0, so that every class starts from the shared default
 * design rather than the firmware's design for it (test_class_designs.c
 * checks those).  The checks:
 *   - with no override every class runs the shared design: each class's
 *     P1 effort is its own run and equals the full row's (the simulation is
 *     deterministic);
 *   - an ankle design (ankle_ctrl_ph_taps = 8) reaches the ankle and only
 *     the ankle: P3's ankle_f case, P1's and P4's ankle effort equal the
 *     runs of the shared design with ctrl_ph_taps = 8, and differ from the
 *     default; the knee_m case, P1's rows and the knee and hip efforts stay
 *     the default's.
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

enum { ANKLE = 0, KNEE = 1, HIP = 2 }; /* sim_effort_class order */

typedef struct {
    sim_p1_result_t p1_def;    /**< defaults */
    sim_p1_result_t p1_ankle8; /**< ankle_ctrl_ph_taps = 8 */
    sim_p1_row_t p1_shared8;   /**< full row, ctrl_ph_taps = 8 for every class */
    sim_p4_result_t p4_def;
    sim_p4_result_t p4_ankle8;
    sim_p4_result_t p4_shared8;
    sim_p3_case_t ankle_def, ankle_ankle8, ankle_shared8;
    sim_p3_case_t knee_def, knee_ankle8;
} class_runs_t;

static const sim_case_t *case_named(const sim_case_t *cases, size_t n, const char *name)
{
    for (size_t i = 0; i < n; ++i) {
        if (strcmp(cases[i].name, name) == 0) {
            return &cases[i];
        }
    }
    return NULL;
}

static int run_case(const sim_params_t *prm, const char *name, sim_p3_case_t *out)
{
    sim_case_t cases[SIM_P3_CASES];
    const size_t n = sim_p3_cases(prm, cases);
    const sim_case_t *c = case_named(cases, n, name);
    return c != NULL && sim_p3_run_case(prm, c, out) == FJA_OK ? 0 : -1;
}

static int run_classes(void *buf)
{
    class_runs_t *r = buf;
    sim_params_t def;
    sim_params_default(&def);
    def.class_designs = 0u; /* every class starts from the shared default design */
    sim_params_t ankle8 = def;
    sim_params_t shared8 = def;
    shared8.ctrl_ph_taps = 8.0;
    char err[160];
    if (sim_params_set(&ankle8, "ankle_ctrl_ph_taps", "8", err, sizeof err) != FJA_OK) {
        fprintf(stderr, "%s\n", err);
        return -1;
    }
    const bool ok = sim_p1_run(&def, &r->p1_def) == FJA_OK &&
                    sim_p1_run(&ankle8, &r->p1_ankle8) == FJA_OK &&
                    sim_p1_run_row(&shared8, SIM_CONTROL_FULL, &r->p1_shared8) == FJA_OK &&
                    sim_p4_run(&def, &r->p4_def, NULL) == FJA_OK &&
                    sim_p4_run(&ankle8, &r->p4_ankle8, NULL) == FJA_OK &&
                    sim_p4_run_rows(&shared8, &r->p4_shared8, NULL) == FJA_OK &&
                    run_case(&def, "ankle_f", &r->ankle_def) == 0 &&
                    run_case(&ankle8, "ankle_f", &r->ankle_ankle8) == 0 &&
                    run_case(&shared8, "ankle_f", &r->ankle_shared8) == 0 &&
                    run_case(&def, "knee_m", &r->knee_def) == 0 &&
                    run_case(&ankle8, "knee_m", &r->knee_ankle8) == 0;
    return ok ? 0 : -1;
}

static int setup(void **state)
{
    class_runs_t *r = calloc(1u, sizeof *r);
    if (r == NULL || cached_run_(r, sizeof *r, run_classes) != 0) {
        free(r);
        return -1;
    }
    for (size_t i = 0; i < SIM_EFFORT_CLASSES; ++i) {
        printf("  P1 cmd_rms with the %-5s design: default %.4f N m, ankle_ctrl_ph_taps = 8: "
               "%.4f N m;  P4: %.4f / %.4f N m\n",
               sim_joint_class_name(sim_effort_class(i)), r->p1_def.class_effort[i].cmd_rms_nm,
               r->p1_ankle8.class_effort[i].cmd_rms_nm, r->p4_def.class_effort_full[i].cmd_rms_nm,
               r->p4_ankle8.class_effort_full[i].cmd_rms_nm);
    }
    printf("  ankle_f lag to 8 Hz: default %.3f deg, ankle design %.3f deg, shared 8 taps "
           "%.3f deg; knee_m: %.3f / %.3f deg\n",
           r->ankle_def.max_lag_deg_8hz, r->ankle_ankle8.max_lag_deg_8hz,
           r->ankle_shared8.max_lag_deg_8hz, r->knee_def.max_lag_deg_8hz,
           r->knee_ankle8.max_lag_deg_8hz);
    *state = r;
    return 0;
}

static void test_joint_classes_default_designs_are_the_shared_one(void **state)
{
    const class_runs_t *r = *state;
    const double full = r->p1_def.rows[2].effort.cmd_rms_nm;
    for (size_t i = 0; i < SIM_EFFORT_CLASSES; ++i) {
        const char *name = sim_joint_class_name(sim_effort_class(i));
        const sim_effort_t *e = &r->p1_def.class_effort[i];
        expect_true_(EXPECT_HARD_, e->ticks > 0u && isfinite(e->cmd_rms_nm),
                     "P1 %s design: cmd_rms %.6g N m over %llu ticks", name, e->cmd_rms_nm,
                     (unsigned long long)e->ticks);
        expect_true_(EXPECT_TARGET_, e->cmd_rms_nm == full,
                     "P1 %s design, no override: cmd_rms %.9g N m equals the full row's %.9g", name,
                     e->cmd_rms_nm, full);
        EXPECT_NO_FAULT(name, r->p1_def.class_health[i].fault);
    }
    expect_done();
}

static void test_joint_classes_an_ankle_design_reaches_only_the_ankle(void **state)
{
    const class_runs_t *r = *state;
    /* the ankle's runs are those of the 8-tap design */
    expect_true_(EXPECT_TARGET_,
                 r->ankle_ankle8.max_lag_deg_8hz == r->ankle_shared8.max_lag_deg_8hz &&
                     r->ankle_ankle8.max_lag_deg_8hz != r->ankle_def.max_lag_deg_8hz,
                 "P3 ankle_f lag: ankle design %.6g deg, 8 taps shared %.6g, default %.6g",
                 r->ankle_ankle8.max_lag_deg_8hz, r->ankle_shared8.max_lag_deg_8hz,
                 r->ankle_def.max_lag_deg_8hz);
    expect_true_(EXPECT_TARGET_,
                 r->p1_ankle8.class_effort[ANKLE].cmd_rms_nm == r->p1_shared8.effort.cmd_rms_nm &&
                     r->p1_ankle8.class_effort[ANKLE].cmd_rms_nm !=
                         r->p1_def.class_effort[ANKLE].cmd_rms_nm,
                 "P1 ankle effort: ankle design %.6g N m, 8 taps shared %.6g, default %.6g",
                 r->p1_ankle8.class_effort[ANKLE].cmd_rms_nm, r->p1_shared8.effort.cmd_rms_nm,
                 r->p1_def.class_effort[ANKLE].cmd_rms_nm);
    expect_true_(
        EXPECT_TARGET_,
        r->p4_ankle8.class_effort_full[ANKLE].cmd_rms_nm == r->p4_shared8.effort_full.cmd_rms_nm,
        "P4 ankle effort: ankle design %.6g N m, 8 taps shared %.6g",
        r->p4_ankle8.class_effort_full[ANKLE].cmd_rms_nm, r->p4_shared8.effort_full.cmd_rms_nm);
    /* nothing else moved */
    expect_true_(EXPECT_TARGET_, r->knee_ankle8.max_lag_deg_8hz == r->knee_def.max_lag_deg_8hz,
                 "P3 knee_m lag: %.6g deg with the ankle design set, %.6g by default",
                 r->knee_ankle8.max_lag_deg_8hz, r->knee_def.max_lag_deg_8hz);
    const size_t others[2] = {KNEE, HIP};
    for (size_t k = 0; k < 2u; ++k) {
        const size_t i = others[k];
        expect_true_(
            EXPECT_TARGET_,
            r->p1_ankle8.class_effort[i].cmd_rms_nm == r->p1_def.class_effort[i].cmd_rms_nm &&
                r->p4_ankle8.class_effort_full[i].cmd_rms_nm ==
                    r->p4_def.class_effort_full[i].cmd_rms_nm,
            "%s effort unchanged: P1 %.6g / %.6g N m, P4 %.6g / %.6g N m",
            sim_joint_class_name(sim_effort_class(i)), r->p1_ankle8.class_effort[i].cmd_rms_nm,
            r->p1_def.class_effort[i].cmd_rms_nm, r->p4_ankle8.class_effort_full[i].cmd_rms_nm,
            r->p4_def.class_effort_full[i].cmd_rms_nm);
    }
    expect_true_(EXPECT_TARGET_,
                 r->p1_ankle8.rows[2].a3_worst == r->p1_def.rows[2].a3_worst &&
                     r->p4_ankle8.rms_full == r->p4_def.rms_full,
                 "P1 and P4 rows (the knee's design) unchanged: a3_worst %.6g / %.6g, P4 "
                 "rms_full %.6g / %.6g",
                 r->p1_ankle8.rows[2].a3_worst, r->p1_def.rows[2].a3_worst, r->p4_ankle8.rms_full,
                 r->p4_def.rms_full);
    expect_done();
}

int main(int argc, char **argv)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_joint_classes_default_designs_are_the_shared_one),
        cmocka_unit_test(test_joint_classes_an_ankle_design_reaches_only_the_ankle),
    };
    return RUN_PROTOCOL_TESTS(tests, argc, argv, setup, free_state_);
}
