/*
 * test_p2.c - P2, linearity of the generated torque on a grounded joint
 * (Fig. 8), through sim_p2_run.
 *
 * Targets (issues): slope within 1 +- 1e-3, |offset| <= 1e-3 N m,
 * largest deviation from tau_A = tau_des <= 0.02 N m, R^2 >= 0.99999,
 * and no latched fault.
 */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "sim_protocols.h"
#include "sim_test_util.h"

static void test_p2_torque_is_linear_in_the_desired_torque(void **state)
{
    (void)state;
    sim_params_t prm;
    sim_params_default(&prm);
    sim_p2_result_t r;
    assert_int_equal(sim_p2_run(&prm, &r), SIM_OK);
    for (size_t i = 0; i < SIM_P2_HOLDS; ++i) {
        printf("  tau_des %6.1f  tau_A %.6f\n", r.tau_des_nm[i], r.tau_a_nm[i]);
    }
    EXPECT_ABS_LE("slope - 1", r.slope - 1.0, 1e-3);
    EXPECT_ABS_LE("offset [N m]", r.offset, 1e-3);
    EXPECT_LE("max_dev [N m]", r.max_dev, 0.02);
    EXPECT_GE("r2", r.r2, 0.99999);
    EXPECT_LE("fault bits", (double)r.health.fault, 0.0);
    expect_done();
}

int main(int argc, char **argv)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_p2_torque_is_linear_in_the_desired_torque),
    };
    return RUN_PROTOCOL_TESTS(tests, argc, argv, NULL, NULL);
}
