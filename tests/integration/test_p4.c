/*
 * test_p4.c - P4, transparency while the joint follows a 0.5 rad, 1 Hz
 * position source, through sim_p4_run.
 *
 * Target (issues): RMS of tau_A with the full controller <= 1 % of the RMS
 * without control; no latched fault.
 */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "sim_protocols.h"
#include "sim_test_util.h"

static void test_p4_full_controller_removes_99_percent_of_the_torque(void **state)
{
    (void)state;
    sim_params_t prm;
    sim_params_default(&prm);
    sim_p4_result_t r;
    assert_int_equal(sim_p4_run(&prm, &r, NULL), SIM_OK);
    printf("  rms_none %.6g N m, rms_full %.6g N m\n", r.rms_none, r.rms_full);
    EXPECT_GE("rms_none [N m] (the plant resists)", r.rms_none, 0.1);
    EXPECT_LE("rms_full / rms_none", r.rms_full / r.rms_none, 0.01);
    EXPECT_LE("fault bits (full)", (double)r.health_full.fault, 0.0);
    expect_done();
}

int main(int argc, char **argv)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_p4_full_controller_removes_99_percent_of_the_torque),
    };
    return RUN_PROTOCOL_TESTS(tests, argc, argv, NULL, NULL);
}
