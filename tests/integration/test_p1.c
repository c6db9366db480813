// SPDX-License-Identifier: Apache-2.0
/*
 * test_p1.c - P1, impedance at zero desired torque (Table I), over the eight
 * start phases of docs/protocols.md, through the same code fja_sim runs
 * (sim_p1_run_row).  The rows are run once, in the group setup (shared by
 * the ctest entries through the fixture of tests/integration/CMakeLists.txt).
 *
 * Targets:
 *   no control: a1, a2, a3 each within 3 % of the paper's No Control row
 *               (-1.509, 0.9572, 0.1414): this checks the plant;
 *   full, mean over the phases: |a1| <= 1.3e-3 N m, |a2| <= 1.5e-4 N m,
 *               |a3| <= |encoder floor a3| + 2e-5 N m s/rad;
 *   full, worst phase: |a2| <= 3e-4 N m, |a3| <= the encoder floor's
 *               worst-phase |a3| + 5e-5 N m s/rad;
 *   full, command effort: cmd_rms <= 3 N m, clip_frac = 0.
 * Every run must also end without a latched fault.
 *
 * The encoder floor (sim_p1_row_t): the 14-bit joint reading's own mean
 * error over each 2 s window, fitted like the torques.  Its worst phase has
 * |a3| 2.06e-4, above an absolute worst-phase target of 2e-4: a motor that
 * followed the reading exactly would miss it, which is why the worst-phase
 * |a3| target is stated against the floor.  One test states that fact, and
 * that the floor vanishes with a 24-bit joint encoder.
 *
 * With a 24-bit joint encoder ("exact angles") the full row is
 * still about 7e-5 N m in a2 and 5e-5 in a3.  That is the 409,600-count
 * motor encoder's floor (sim_p1_row_t.motor_floor), 41 times coarser than a
 * 24-bit joint count; the controller's own part (the row less both floors,
 * per phase) is 2e-6 to 5e-6, the float32 arithmetic of the controller.
 * Two tests pin this: the own part is small, and the whole residual goes
 * when only the motor encoder is made 64 times finer.
 *
 * The hires reference (sim_params_set_reference "hires", a 19-bit joint
 * encoder of 524,288 counts per revolution): the start phases are eighths
 * of its count, its floor is far below the 14-bit one, and the full row
 * meets the 19-bit targets: cmd_rms <= 1.5 N m with no clipping, mean
 * |a2| <= 5e-5 N m, worst-phase |a3| <= 5e-5 N m s/rad.
 */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>

#include <cmocka.h>

#include "fja_math.h"
#include "sim_protocols.h"
#include "sim_test_util.h"

typedef struct {
    sim_p1_row_t none;
    sim_p1_row_t full;
    sim_p1_row_t full_24bit;            /**< the full row with a 24-bit joint encoder */
    sim_p1_row_t full_24bit_fine_motor; /**< and a 64 times finer motor encoder */
    sim_p1_row_t full_hires; /**< the full row on the hires reference (19-bit joint encoder) */
} p1_runs_t;

/* 409,600 x 64 counts per output turn: 25 x 2^20, so that the exact
 * deflection (fja_defl.h) still applies with the 24-bit joint encoder. */
#define FINE_MOTOR_COUNTS_PER_REV 26214400u

static void print_row(const sim_p1_row_t *row, const char *what)
{
    printf("  P1 %-12s a1 % .4e  a2 % .4e  a3 % .4e  worst |a2| %.3e |a3| %.3e  "
           "floor a2 % .3e a3 % .3e (worst %.3e %.3e)  cmd_rms %.3f N m  clip %.4f  fault 0x%x\n",
           what, row->a1, row->a2, row->a3, row->a2_worst, row->a3_worst, row->floor_a2,
           row->floor_a3, row->floor_a2_worst, row->floor_a3_worst, row->effort.cmd_rms_nm,
           row->effort.clip_frac, (unsigned)row->health.fault);
    printf("  P1 %-12s motor floor a2 % .3e a3 % .3e (worst %.3e %.3e)  own a2 % .3e a3 % .3e "
           "(worst %.3e %.3e)\n",
           what, row->motor_floor.a2, row->motor_floor.a3, row->motor_floor.a2_worst,
           row->motor_floor.a3_worst, row->own.a2, row->own.a3, row->own.a2_worst,
           row->own.a3_worst);
}

static int run_rows(void *buf)
{
    p1_runs_t *r = buf;
    sim_params_t prm;
    sim_params_default(&prm);
    /* P1 runs with the knee class's design, as fja_sim's P1 does */
    sim_params_for_class(&prm, SIM_CLASS_KNEE, &prm);
    sim_params_t fine = prm;
    fine.plant_joint_counts_per_rev = 16777216u;
    sim_params_t both_fine = fine;
    both_fine.plant_motor_counts_per_rev = FINE_MOTOR_COUNTS_PER_REV;
    sim_params_t hires = prm;
    if (sim_params_set_reference(&hires, "hires", NULL, 0u) != FJA_OK ||
        sim_p1_run_row(&hires, SIM_CONTROL_FULL, &r->full_hires) != FJA_OK) {
        return -1;
    }
    if (sim_p1_run_row(&prm, SIM_CONTROL_NONE, &r->none) != FJA_OK ||
        sim_p1_run_row(&prm, SIM_CONTROL_FULL, &r->full) != FJA_OK ||
        sim_p1_run_row(&fine, SIM_CONTROL_FULL, &r->full_24bit) != FJA_OK ||
        sim_p1_run_row(&both_fine, SIM_CONTROL_FULL, &r->full_24bit_fine_motor) != FJA_OK) {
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
    print_row(&r->full_24bit_fine_motor, "24-bit, fine motor");
    print_row(&r->full_hires, "full, hires");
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
    /* stated against the joint encoder's own worst phase, which the
     * controller cannot go below by following the reading */
    EXPECT_LE("worst |a3| - floor worst |a3| [N m s/rad]", r->a3_worst - r->floor_a3_worst, 5e-5);
    expect_done();
}

static void test_p1_command_rms_is_at_most_3nm(void **state)
{
    const sim_p1_row_t *r = full(state);
    EXPECT_LE("cmd_rms [N m]", r->effort.cmd_rms_nm, 3.0);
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
    /* why an absolute worst-phase damping target of 2e-4 cannot be met with
     * this encoder by a joint path that is a linear filter of the reading,
     * and the target is stated against the floor */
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

/* With a 24-bit joint encoder the joint floor vanishes (above); what the
 * full row keeps is the motor encoder's floor.  Less both floors, phase by
 * phase, the controller adds at most 1e-5. */
static void test_p1_24bit_joint_controller_adds_little_to_the_two_floors(void **state)
{
    const p1_runs_t *r = *state;
    const sim_p1_row_t *f = &r->full_24bit;
    EXPECT_NO_FAULT("full row, 24-bit", f->health.fault);
    EXPECT_ABS_LE("own mean a2 [N m]", f->own.a2, 1e-5);
    EXPECT_ABS_LE("own mean a3 [N m s/rad]", f->own.a3, 1e-5);
    EXPECT_LE("own worst |a2| [N m]", f->own.a2_worst, 1e-5);
    EXPECT_LE("own worst |a3| [N m s/rad]", f->own.a3_worst, 1e-5);
    /* the motor floor is not negligible here: it is what is left */
    EXPECT_GE("motor floor worst |a2| [N m]", f->motor_floor.a2_worst, 3e-5);
    expect_done();
}

/* The same, without any floor accounting: only the motor encoder is made
 * 64 times finer, and the full row itself falls to a few 1e-6. */
static void test_p1_24bit_joint_residual_goes_with_a_finer_motor_encoder(void **state)
{
    const p1_runs_t *r = *state;
    const sim_p1_row_t *f = &r->full_24bit_fine_motor;
    EXPECT_NO_FAULT("full row, 24-bit, fine motor", f->health.fault);
    EXPECT_LE("worst |a2| [N m]", f->a2_worst, 1e-5);
    EXPECT_LE("worst |a3| [N m s/rad]", f->a3_worst, 1e-5);
    EXPECT_LE("motor floor worst |a2| [N m]", f->motor_floor.a2_worst, 2e-6);
    EXPECT_LE("motor floor worst |a3| [N m s/rad]", f->motor_floor.a3_worst, 2e-6);
    expect_done();
}

static void test_p1_hires_start_phases_are_eighths_of_its_count(void **state)
{
    const sim_p1_row_t *f = &((const p1_runs_t *)*state)->full_hires;
    const double count_rad = 2.0 * FJA_PI / 524288.0;
    expect_true_(EXPECT_HARD_, f->n_phases == 8u, "hires phases: %zu, expected 8", f->n_phases);
    for (size_t j = 0; j < f->n_phases; ++j) {
        const double want = ((double)j + 0.5) / 8.0 * count_rad;
        expect_true_(EXPECT_HARD_, fabs(f->theta0_rad[j] - want) <= 1e-9 * want,
                     "hires phase %zu: theta0 %.9g rad, expected %.9g", j, f->theta0_rad[j], want);
    }
    expect_done();
}

static void test_p1_hires_encoder_floor_is_far_below_the_14bit_floor(void **state)
{
    const p1_runs_t *r = *state;
    /* counts 32 times finer: the floor falls by more than an order of
     * magnitude (measured: 29 times in worst |a2|, 430 times in worst |a3|) */
    EXPECT_LE("hires floor worst |a2| [N m]", r->full_hires.floor_a2_worst,
              r->full.floor_a2_worst / 16.0);
    EXPECT_LE("hires floor worst |a3| [N m s/rad]", r->full_hires.floor_a3_worst,
              r->full.floor_a3_worst / 16.0);
    expect_done();
}

static void test_p1_hires_full_controller_meets_the_19bit_targets(void **state)
{
    const sim_p1_row_t *f = &((const p1_runs_t *)*state)->full_hires;
    EXPECT_NO_FAULT("full row, hires", f->health.fault);
    EXPECT_LE("hires cmd_rms [N m]", f->effort.cmd_rms_nm, 1.5);
    EXPECT_LE("hires clip_frac", f->effort.clip_frac, 0.0);
    EXPECT_ABS_LE("hires mean a2 [N m]", f->a2, 5e-5);
    EXPECT_LE("hires worst |a3| [N m s/rad]", f->a3_worst, 5e-5);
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
        cmocka_unit_test(test_p1_24bit_joint_controller_adds_little_to_the_two_floors),
        cmocka_unit_test(test_p1_24bit_joint_residual_goes_with_a_finer_motor_encoder),
        cmocka_unit_test(test_p1_hires_start_phases_are_eighths_of_its_count),
        cmocka_unit_test(test_p1_hires_encoder_floor_is_far_below_the_14bit_floor),
        cmocka_unit_test(test_p1_hires_full_controller_meets_the_19bit_targets),
    };
    return RUN_PROTOCOL_TESTS(tests, argc, argv, setup, free_state_);
}
