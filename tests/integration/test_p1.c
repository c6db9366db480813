/*
 * test_p1.c - P1, impedance at zero desired torque (Table I), through the
 * same code fja_sim runs (sim_p1_run_row).
 *
 * Targets (issues):
 *   no control: a1, a2, a3 each within 3 % of the paper's No Control row
 *               (-1.509, 0.9572, 0.1414): this checks the plant;
 *   full:       |a1| <= 1.3e-3 N m, |a2| <= 1.5e-4 N m, |a3| <= 3e-5 N m s/rad.
 * Every run must also end without a latched fault.
 */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "sim_protocols.h"
#include "sim_test_util.h"

static sim_p1_row_t run_row(sim_control_t control)
{
    sim_params_t prm;
    sim_params_default(&prm);
    sim_p1_row_t row;
    assert_int_equal(sim_p1_run_row(&prm, control, &row), SIM_OK);
    printf("  P1 %s: a1 %.6g  a2 %.6g  a3 %.6g  fault 0x%x\n", sim_control_name(control), row.a1,
           row.a2, row.a3, (unsigned)row.health.fault);
    return row;
}

static void test_p1_no_control_reproduces_table_one(void **state)
{
    (void)state;
    const sim_p1_row_t r = run_row(SIM_CONTROL_NONE);
    EXPECT_REL("a1", r.a1, -1.509, 0.03);
    EXPECT_REL("a2", r.a2, 0.9572, 0.03);
    EXPECT_REL("a3", r.a3, 0.1414, 0.03);
    EXPECT_LE("fault bits", (double)r.health.fault, 0.0);
    expect_done();
}

/* One test per coefficient, so that each target has its own verdict in
 * ctest (tests/integration/CMakeLists.txt lists the ones known short). */
static void test_p1_full_controller_has_near_zero_bias(void **state)
{
    (void)state;
    const sim_p1_row_t r = run_row(SIM_CONTROL_FULL);
    EXPECT_ABS_LE("a1 [N m]", r.a1, 1.3e-3);
    EXPECT_LE("fault bits", (double)r.health.fault, 0.0);
    expect_done();
}

static void test_p1_full_controller_has_near_zero_friction(void **state)
{
    (void)state;
    const sim_p1_row_t r = run_row(SIM_CONTROL_FULL);
    EXPECT_ABS_LE("a2 [N m]", r.a2, 1.5e-4);
    EXPECT_LE("fault bits", (double)r.health.fault, 0.0);
    expect_done();
}

static void test_p1_full_controller_has_near_zero_damping(void **state)
{
    (void)state;
    const sim_p1_row_t r = run_row(SIM_CONTROL_FULL);
    EXPECT_ABS_LE("a3 [N m s/rad]", r.a3, 3e-5);
    EXPECT_LE("fault bits", (double)r.health.fault, 0.0);
    expect_done();
}

int main(int argc, char **argv)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_p1_no_control_reproduces_table_one),
        cmocka_unit_test(test_p1_full_controller_has_near_zero_bias),
        cmocka_unit_test(test_p1_full_controller_has_near_zero_friction),
        cmocka_unit_test(test_p1_full_controller_has_near_zero_damping),
    };
    return RUN_PROTOCOL_TESTS(tests, argc, argv, NULL, NULL);
}
