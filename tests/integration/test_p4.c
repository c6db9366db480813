/*
 * test_p4.c - P4, transparency during a 1 Hz, 0.5 rad knee swing from an ideal
 * position source, through sim_p4_run (once, in the group setup).
 *
 * Targets (issues 1 and 9): rms_full <= 1 % of rms_none; the full
 * controller's motor torque command: cmd_rms_full <= 3 N m, clip_frac_full
 * = 0.  No fault.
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

static int setup(void **state)
{
    sim_params_t prm;
    sim_params_default(&prm);
    sim_p4_result_t *r = calloc(1u, sizeof *r);
    if (r == NULL || sim_p4_run(&prm, r, NULL) != SIM_OK) {
        free(r);
        return -1;
    }
    printf("  rms_none %.6g N m, rms_full %.6g N m, cmd_rms_full %.4f N m, clip_frac_full %.5f\n",
           r->rms_none, r->rms_full, r->effort_full.cmd_rms_nm, r->effort_full.clip_frac);
    *state = r;
    return 0;
}

static const sim_p4_result_t *result(void **state)
{
    const sim_p4_result_t *r = *state;
    EXPECT_NO_FAULT("full", r->health_full.fault);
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
    /* bound while short of the 3 N m target above */
    BOUND_LE("cmd_rms_full [N m]", r->effort_full.cmd_rms_nm, 14.0);
    expect_done();
}

static void test_p4_command_never_reaches_the_current_limit(void **state)
{
    const sim_p4_result_t *r = result(state);
    EXPECT_LE("clip_frac_full", r->effort_full.clip_frac, 0.0);
    BOUND_LE("clip_frac_full", r->effort_full.clip_frac, 1e-3);
    expect_done();
}

int main(int argc, char **argv)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_p4_full_controller_removes_99_percent_of_the_torque),
        cmocka_unit_test(test_p4_command_rms_is_at_most_3nm),
        cmocka_unit_test(test_p4_command_never_reaches_the_current_limit),
    };
    return RUN_PROTOCOL_TESTS(tests, argc, argv, setup, free_state_);
}
