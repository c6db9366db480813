// SPDX-License-Identifier: Apache-2.0
/*
 * test_p4.c - P4, transparency during a 1 Hz, 0.5 rad knee swing from an ideal
 * position source, through sim_p4_run (once, in the group setup).
 *
 * Targets: rms_full <= 1 % of rms_none; the full
 * controller's motor torque command: cmd_rms_full <= 3 N m, clip_frac_full
 * = 0.  No fault.  The full row is also run with each class's design
 * (cmd_rms_full_by_class: ankle, knee, hip), each finite and without a
 * fault.  On the hires reference (19-bit joint encoder): rms_full <= 1 %
 * of rms_none and cmd_rms_full <= 1.5 N m (the 19-bit target; short: the
 * swing's own command is about 2.26 N m of the measured 2.31 N m).
 */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>

#include <cmocka.h>

#include "sim_protocols.h"
#include "sim_test_util.h"

typedef struct {
    sim_p4_result_t def;
    sim_p4_result_t hires;
} p4_runs_t;

static void print_result(const char *what, const sim_p4_result_t *r)
{
    printf("  %s: rms_none %.6g N m, rms_full %.6g N m, cmd_rms_full %.4f N m, clip_frac_full "
           "%.5f; by class:",
           what, r->rms_none, r->rms_full, r->effort_full.cmd_rms_nm, r->effort_full.clip_frac);
    for (size_t i = 0; i < SIM_EFFORT_CLASSES; ++i) {
        printf(" %s %.4f N m", sim_joint_class_name(sim_effort_class(i)),
               r->class_effort_full[i].cmd_rms_nm);
    }
    putchar('\n');
}

static int setup(void **state)
{
    sim_params_t prm;
    sim_params_default(&prm);
    sim_params_t hires = prm;
    p4_runs_t *r = calloc(1u, sizeof *r);
    if (r == NULL || sim_params_set_reference(&hires, "hires", NULL, 0u) != FJA_OK ||
        sim_p4_run(&prm, &r->def, NULL) != FJA_OK ||
        sim_p4_run(&hires, &r->hires, NULL) != FJA_OK) {
        free(r);
        return -1;
    }
    print_result("default", &r->def);
    print_result("hires", &r->hires);
    *state = r;
    return 0;
}

static const sim_p4_result_t *result(void **state)
{
    const sim_p4_result_t *r = &((const p4_runs_t *)*state)->def;
    EXPECT_NO_FAULT("full", r->health_full.fault);
    return r;
}

static const sim_p4_result_t *hires_result(void **state)
{
    const sim_p4_result_t *r = &((const p4_runs_t *)*state)->hires;
    EXPECT_NO_FAULT("full, hires", r->health_full.fault);
    return r;
}

static void test_p4_full_controller_removes_99_percent_of_the_torque(void **state)
{
    const sim_p4_result_t *r = result(state);
    EXPECT_GE("rms_none [N m] (the plant resists)", r->rms_none, 0.1);
    EXPECT_LE("rms_full / rms_none", r->rms_full / r->rms_none, 0.01);
    expect_done();
}

static void test_p4_command_rms_is_at_most_3nm(void **state)
{
    const sim_p4_result_t *r = result(state);
    EXPECT_LE("cmd_rms_full [N m]", r->effort_full.cmd_rms_nm, 3.0);
    expect_done();
}

static void test_p4_command_never_reaches_the_current_limit(void **state)
{
    const sim_p4_result_t *r = result(state);
    EXPECT_LE("clip_frac_full", r->effort_full.clip_frac, 0.0);
    BOUND_LE("clip_frac_full", r->effort_full.clip_frac, 1e-3);
    expect_done();
}

static void test_p4_every_class_design_is_run(void **state)
{
    const sim_p4_result_t *r = result(state);
    for (size_t i = 0; i < SIM_EFFORT_CLASSES; ++i) {
        const char *name = sim_joint_class_name(sim_effort_class(i));
        expect_true_(EXPECT_HARD_,
                     isfinite(r->class_effort_full[i].cmd_rms_nm) &&
                         r->class_effort_full[i].ticks > 0u && isfinite(r->class_rms_full[i]),
                     "%s design: cmd_rms_full %.4g N m over %llu ticks, rms_full %.4g N m", name,
                     r->class_effort_full[i].cmd_rms_nm,
                     (unsigned long long)r->class_effort_full[i].ticks, r->class_rms_full[i]);
        EXPECT_NO_FAULT(name, r->class_health_full[i].fault);
    }
    expect_done();
}

static void test_p4_hires_full_controller_removes_99_percent_of_the_torque(void **state)
{
    const sim_p4_result_t *r = hires_result(state);
    EXPECT_LE("hires rms_full / rms_none", r->rms_full / r->rms_none, 0.01);
    expect_done();
}

static void test_p4_hires_command_rms_is_at_most_1_5nm(void **state)
{
    const sim_p4_result_t *r = hires_result(state);
    EXPECT_LE("hires cmd_rms_full [N m]", r->effort_full.cmd_rms_nm, 1.5);
    EXPECT_LE("hires clip_frac_full", r->effort_full.clip_frac, 0.0);
    /* bound while short, most of the command the swing's own; each check
     * prints its measured value (ctest -R p4.hires_command -V) */
    BOUND_LE("hires cmd_rms_full [N m]", r->effort_full.cmd_rms_nm, 2.6);
    expect_done();
}

int main(int argc, char **argv)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_p4_every_class_design_is_run),
        cmocka_unit_test(test_p4_hires_full_controller_removes_99_percent_of_the_torque),
        cmocka_unit_test(test_p4_hires_command_rms_is_at_most_1_5nm),
        cmocka_unit_test(test_p4_full_controller_removes_99_percent_of_the_torque),
        cmocka_unit_test(test_p4_command_rms_is_at_most_3nm),
        cmocka_unit_test(test_p4_command_never_reaches_the_current_limit),
    };
    return RUN_PROTOCOL_TESTS(tests, argc, argv, setup, free_state_);
}
