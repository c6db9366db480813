/*
 * test_p1.c - P1, impedance at zero desired torque (Table I), through the
 * same code fja_sim runs (sim_p1_run_row).
 *
 * Targets (issues):
 *   no control: a1, a2, a3 each within 3 % of the paper's No Control row
 *               (-1.509, 0.9572, 0.1414): this checks the plant;
 *   full:       |a1| <= 1.3e-3 N m, |a2| <= 1.5e-4 N m, |a3| <= 3e-5 N m s/rad.
 * Every run must also end without a latched fault.
 *
 * The encoder floor (sim_p1_row_t): the 14-bit joint reading's own mean
 * error over each 2 s window, fitted like the torques, is a2 1.9e-4 and
 * a3 9.4e-5 on its own; a motor that followed the reading exactly would
 * show it.  Two tests state that fact and hold the controller to the
 * targets for what it adds on top of it.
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

static void test_p1_encoder_floor_is_above_the_friction_and_damping_targets(void **state)
{
    (void)state;
    const sim_p1_row_t r = run_row(SIM_CONTROL_FULL);
    printf("  P1 encoder floor: a1 %.6g  a2 %.6g  a3 %.6g\n", r.floor_a1, r.floor_a2, r.floor_a3);
    /* why the two shortfall entries above cannot pass with this encoder */
    EXPECT_GE("floor a2 [N m]", fabs(r.floor_a2), 1.5e-4);
    EXPECT_GE("floor a3 [N m s/rad]", fabs(r.floor_a3), 3e-5);
    /* and the floor is the reading's alone: with a 24-bit joint encoder it
     * all but vanishes */
    sim_params_t fine;
    sim_params_default(&fine);
    fine.plant_joint_counts_per_rev = 16777216u;
    sim_p1_row_t rf;
    assert_int_equal(sim_p1_run_row(&fine, SIM_CONTROL_FULL, &rf), SIM_OK);
    printf("  P1 encoder floor, 24-bit: a2 %.3g  a3 %.3g\n", rf.floor_a2, rf.floor_a3);
    EXPECT_ABS_LE("24-bit floor a2 [N m]", rf.floor_a2, 1e-6);
    EXPECT_ABS_LE("24-bit floor a3 [N m s/rad]", rf.floor_a3, 1e-6);
    expect_done();
}

static void test_p1_full_controller_adds_less_than_the_targets_to_the_floor(void **state)
{
    (void)state;
    const sim_p1_row_t r = run_row(SIM_CONTROL_FULL);
    printf("  P1 full - floor: a1 %.3g  a2 %.3g  a3 %.3g\n", r.a1 - r.floor_a1, r.a2 - r.floor_a2,
           r.a3 - r.floor_a3);
    EXPECT_ABS_LE("a1 - floor a1 [N m]", r.a1 - r.floor_a1, 1.3e-3);
    EXPECT_ABS_LE("a2 - floor a2 [N m]", r.a2 - r.floor_a2, 1.5e-4);
    EXPECT_ABS_LE("a3 - floor a3 [N m s/rad]", r.a3 - r.floor_a3, 3e-5);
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
        cmocka_unit_test(test_p1_encoder_floor_is_above_the_friction_and_damping_targets),
        cmocka_unit_test(test_p1_full_controller_adds_less_than_the_targets_to_the_floor),
    };
    return RUN_PROTOCOL_TESTS(tests, argc, argv, NULL, NULL);
}
