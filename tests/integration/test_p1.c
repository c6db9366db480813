/*
 * test_p1.c - P1, impedance at zero desired torque (Table I), over the eight
 * start phases of docs/protocols.md, through the same code fja_sim runs
 * (sim_p1_run_row).  The rows are run once, in the group setup (shared by
 * the ctest entries through the fixture of tests/integration/CMakeLists.txt).
 *
 * Targets (issues 1 and 9):
 *   no control: a1, a2, a3 each within 3 % of the paper's No Control row
 *               (-1.509, 0.9572, 0.1414): this checks the plant;
 *   full, mean over the phases: |a1| <= 1.3e-3 N m, |a2| <= 1.5e-4 N m,
 *               |a3| <= |encoder floor a3| + 2e-5 N m s/rad;
 *   full, worst phase: |a2| <= 3e-4 N m, |a3| <= 2e-4 N m s/rad;
 *   full, command effort: cmd_rms <= 3 N m, clip_frac = 0.
 * Every run must also end without a latched fault.
 *
 * The encoder floor (sim_p1_row_t): the 14-bit joint reading's own mean
 * error over each 2 s window, fitted like the torques.  Its worst phase has
 * |a3| 2.06e-4, above the worst-phase target: a motor that followed the
 * reading exactly would miss it.  One test states that fact, and that the
 * floor vanishes with a 24-bit joint encoder.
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
    sim_p1_row_t none;
    sim_p1_row_t full;
    sim_p1_row_t full_24bit; /**< the full row with a 24-bit joint encoder */
} p1_runs_t;

static void print_row(const sim_p1_row_t *row, const char *what)
{
    printf("  P1 %-12s a1 % .4e  a2 % .4e  a3 % .4e  worst |a2| %.3e |a3| %.3e  "
           "floor a2 % .3e a3 % .3e (worst %.3e %.3e)  cmd_rms %.3f N m  clip %.4f  fault 0x%x\n",
           what, row->a1, row->a2, row->a3, row->a2_worst, row->a3_worst, row->floor_a2,
           row->floor_a3, row->floor_a2_worst, row->floor_a3_worst, row->effort.cmd_rms_nm,
           row->effort.clip_frac, (unsigned)row->health.fault);
}

static int run_rows(void *buf)
{
    p1_runs_t *r = buf;
    sim_params_t prm;
    sim_params_default(&prm);
    sim_params_t fine = prm;
    fine.plant_joint_counts_per_rev = 16777216u;
    if (sim_p1_run_row(&prm, SIM_CONTROL_NONE, &r->none) != SIM_OK ||
        sim_p1_run_row(&prm, SIM_CONTROL_FULL, &r->full) != SIM_OK ||
        sim_p1_run_row(&fine, SIM_CONTROL_FULL, &r->full_24bit) != SIM_OK) {
        return -1;
    }
    return 0;
}

static int setup(void **state)
{
    p1_runs_t *r = calloc(1u, sizeof *r);
    if (r == NULL || cached_run_(r, sizeof *r, run_rows) != 0) {
        free(r);
        return -1;
    }
    print_row(&r->none, "none");
    print_row(&r->full, "full");
    print_row(&r->full_24bit, "full, 24-bit");
    *state = r;
    return 0;
}

static const sim_p1_row_t *full(void **state)
{
    const p1_runs_t *r = *state;
    EXPECT_NO_FAULT("full row", r->full.health.fault);
    return &r->full;
}

static void test_p1_no_control_reproduces_table_one(void **state)
{
    const sim_p1_row_t *r = &((const p1_runs_t *)*state)->none;
    EXPECT_REL("a1", r->a1, -1.509, 0.03);
    EXPECT_REL("a2", r->a2, 0.9572, 0.03);
    EXPECT_REL("a3", r->a3, 0.1414, 0.03);
    EXPECT_NO_FAULT("none row", r->health.fault);
    expect_done();
}

/* One test per figure, so that each target has its own verdict in ctest
 * (tests/integration/CMakeLists.txt lists the ones known short). */
static void test_p1_full_controller_has_near_zero_bias(void **state)
{
    const sim_p1_row_t *r = full(state);
    EXPECT_ABS_LE("mean a1 [N m]", r->a1, 1.3e-3);
    expect_done();
}

static void test_p1_full_controller_has_near_zero_friction(void **state)
{
    const sim_p1_row_t *r = full(state);
    EXPECT_ABS_LE("mean a2 [N m]", r->a2, 1.5e-4);
    expect_done();
}

static void test_p1_full_controller_has_near_zero_damping(void **state)
{
    const sim_p1_row_t *r = full(state);
    EXPECT_ABS_LE("mean a3 [N m s/rad]", r->a3, fabs(r->floor_a3) + 2e-5);
    expect_done();
}

static void test_p1_full_controller_worst_phase_friction(void **state)
{
    const sim_p1_row_t *r = full(state);
    EXPECT_LE("worst |a2| [N m]", r->a2_worst, 3e-4);
    /* bound while short: what the controller adds to the floor's worst phase */
    BOUND_LE("worst |a2| [N m]", r->a2_worst, r->floor_a2_worst + 1e-4);
    expect_done();
}

static void test_p1_full_controller_worst_phase_damping(void **state)
{
    const sim_p1_row_t *r = full(state);
    EXPECT_LE("worst |a3| [N m s/rad]", r->a3_worst, 2e-4);
    BOUND_LE("worst |a3| [N m s/rad]", r->a3_worst, r->floor_a3_worst + 1e-4);
    expect_done();
}

static void test_p1_command_rms_is_at_most_3nm(void **state)
{
    const sim_p1_row_t *r = full(state);
    EXPECT_LE("cmd_rms [N m]", r->effort.cmd_rms_nm, 3.0);
    /* bound while short: 10.3 N m measured on the controller of issue 9's start */
    BOUND_LE("cmd_rms [N m]", r->effort.cmd_rms_nm, 12.0);
    expect_done();
}

static void test_p1_command_never_reaches_the_current_limit(void **state)
{
    const sim_p1_row_t *r = full(state);
    EXPECT_LE("clip_frac", r->effort.clip_frac, 0.0);
    BOUND_LE("clip_frac", r->effort.clip_frac, 1e-3);
    expect_done();
}

static void test_p1_encoder_floor_is_above_the_worst_phase_damping_target(void **state)
{
    const p1_runs_t *r = *state;
    /* why the worst-phase damping target cannot be met with this encoder by a
     * joint path that is a linear filter of the reading */
    EXPECT_GE("floor worst |a3| [N m s/rad]", r->full.floor_a3_worst, 2e-4);
    /* and the floor is the reading's alone: with a 24-bit joint encoder it
     * all but vanishes, phase by phase */
    EXPECT_LE("24-bit floor worst |a2| [N m]", r->full_24bit.floor_a2_worst, 1e-6);
    EXPECT_LE("24-bit floor worst |a3| [N m s/rad]", r->full_24bit.floor_a3_worst, 1e-6);
    expect_done();
}

static void test_p1_full_controller_adds_less_than_the_targets_to_the_floor(void **state)
{
    const sim_p1_row_t *r = full(state);
    printf("  P1 full - floor: a1 %.3g  a2 %.3g  a3 %.3g\n", r->a1 - r->floor_a1,
           r->a2 - r->floor_a2, r->a3 - r->floor_a3);
    EXPECT_ABS_LE("a1 - floor a1 [N m]", r->a1 - r->floor_a1, 1.3e-3);
    EXPECT_ABS_LE("a2 - floor a2 [N m]", r->a2 - r->floor_a2, 1.5e-4);
    EXPECT_ABS_LE("a3 - floor a3 [N m s/rad]", r->a3 - r->floor_a3, 3e-5);
    expect_done();
}

int main(int argc, char **argv)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_p1_no_control_reproduces_table_one),
        cmocka_unit_test(test_p1_full_controller_has_near_zero_bias),
        cmocka_unit_test(test_p1_full_controller_has_near_zero_friction),
        cmocka_unit_test(test_p1_full_controller_has_near_zero_damping),
        cmocka_unit_test(test_p1_full_controller_worst_phase_friction),
        cmocka_unit_test(test_p1_full_controller_worst_phase_damping),
        cmocka_unit_test(test_p1_command_rms_is_at_most_3nm),
        cmocka_unit_test(test_p1_command_never_reaches_the_current_limit),
        cmocka_unit_test(test_p1_encoder_floor_is_above_the_worst_phase_damping_target),
        cmocka_unit_test(test_p1_full_controller_adds_less_than_the_targets_to_the_floor),
    };
    return RUN_PROTOCOL_TESTS(tests, argc, argv, setup, free_state_);
}
