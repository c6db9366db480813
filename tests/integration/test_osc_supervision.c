// SPDX-License-Identifier: Apache-2.0
/*
 * test_osc_supervision.c - two ticks of transport delay that the
 * configuration does not declare make the reference design ring against
 * the current limit; the supervision (fja_osc_mon.h) must latch
 * OSCILLATION, and it first, within 100 ms of the ringing's onset (the
 * enable, or the step that starts it), and the current is zero from the
 * latching tick on (docs/protocols.md, P5).  The cases are P5's
 * (sim_p5_supervision_case, the knee class's design):
 *   ring_down: the grounded joint without Coulomb friction and d_0, 1 s at
 *     zero torque, then a 1 N m step (the onset);
 *   ring_down_friction: the same on the full plant;
 *   knee_swing: P4's ideal 0.5 rad, 1 Hz position source from steady
 *     motion, zero torque (the onset: the enable);
 *   knee_m: the male knee swinging under gravity, a 1 N m, 2 Hz torque
 *     sine (the onset: the enable).
 * Each case also runs with the two ticks declared (ctrl_delay_ticks), with
 * none and with one undeclared tick: then nothing may latch.  Every case
 * runs on both joint encoders, the default 14-bit one and the 19-bit one
 * (where the check's growing chain latches before the limit is reached).
 * Prints each run ("OSC ...").
 */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include <cmocka.h>

#include "fja_fault.h"
#include "sim_params.h"
#include "sim_protocols.h"

static void run(const char *reference, sim_sup_case_t c, uint32_t undeclared, uint32_t declared,
                sim_sup_result_t *o)
{
    sim_params_t prm;
    sim_params_default(&prm);
    assert_int_equal(sim_params_set_reference(&prm, reference, NULL, 0u), FJA_OK);
    assert_int_equal(sim_p5_supervision_case(&prm, c, undeclared, declared, o), FJA_OK);
    printf("OSC %-7s %-18s undeclared %u declared %u: first cause %u (%s), causes 0x%x, latched "
           "%.3f s after the onset, value %.3g, longest chain %u, growing %u\n",
           reference, o->name, (unsigned)undeclared, (unsigned)declared, (unsigned)o->first_cause,
           o->first_cause != 0u ? fja_fault_name((int)o->first_cause) : "none", (unsigned)o->causes,
           o->trip_s, o->fault_value, (unsigned)o->osc_peak_count, (unsigned)o->osc_peak_grow);
}

static void expect_detected_and_quiet_otherwise(const char *reference, sim_sup_case_t c)
{
    sim_sup_result_t o;
    run(reference, c, 2u, 0u, &o);
    assert_int_equal(o.first_cause, FJA_FAULT_OSCILLATION);
    assert_true(o.trip_s >= 0.0 && o.trip_s <= 0.1);
    assert_int_equal(o.nonzero_after_trip, 0u);
    run(reference, c, 0u, 0u, &o);
    assert_int_equal(o.causes, 0u);
    run(reference, c, 0u, 2u, &o); /* the two ticks declared (P6) */
    assert_int_equal(o.causes, 0u);
    run(reference, c, 1u, 0u, &o); /* one undeclared tick (a P5 run): stable, no trip */
    assert_int_equal(o.causes, 0u);
}

static void test_osc_supervision_ring_down(void **state)
{
    (void)state;
    expect_detected_and_quiet_otherwise("default", SIM_SUP_RING_DOWN);
}

static void test_osc_supervision_hires_ring_down(void **state)
{
    (void)state;
    expect_detected_and_quiet_otherwise("hires", SIM_SUP_RING_DOWN);
}

static void test_osc_supervision_ring_down_with_friction(void **state)
{
    (void)state;
    expect_detected_and_quiet_otherwise("default", SIM_SUP_RING_DOWN_FRICTION);
}

static void test_osc_supervision_hires_ring_down_with_friction(void **state)
{
    (void)state;
    expect_detected_and_quiet_otherwise("hires", SIM_SUP_RING_DOWN_FRICTION);
}

static void test_osc_supervision_knee_swing(void **state)
{
    (void)state;
    expect_detected_and_quiet_otherwise("default", SIM_SUP_KNEE_SWING);
}

static void test_osc_supervision_hires_knee_swing(void **state)
{
    (void)state;
    expect_detected_and_quiet_otherwise("hires", SIM_SUP_KNEE_SWING);
}

static void test_osc_supervision_male_knee_swinging(void **state)
{
    (void)state;
    expect_detected_and_quiet_otherwise("default", SIM_SUP_KNEE_M);
}

static void test_osc_supervision_hires_male_knee_swinging(void **state)
{
    (void)state;
    expect_detected_and_quiet_otherwise("hires", SIM_SUP_KNEE_M);
}

static void test_osc_supervision_refuses_bad_arguments(void **state)
{
    (void)state;
    sim_params_t prm;
    sim_params_default(&prm);
    sim_sup_result_t o;
    assert_int_equal(sim_p5_supervision_case(NULL, SIM_SUP_RING_DOWN, 2u, 0u, &o), FJA_ERR_NULL);
    assert_int_equal(sim_p5_supervision_case(&prm, SIM_SUP_RING_DOWN, 2u, 0u, NULL), FJA_ERR_NULL);
    assert_int_equal(sim_p5_supervision_case(&prm, SIM_SUP_CASES, 2u, 0u, &o), FJA_ERR_RANGE);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_osc_supervision_ring_down),
        cmocka_unit_test(test_osc_supervision_hires_ring_down),
        cmocka_unit_test(test_osc_supervision_ring_down_with_friction),
        cmocka_unit_test(test_osc_supervision_hires_ring_down_with_friction),
        cmocka_unit_test(test_osc_supervision_knee_swing),
        cmocka_unit_test(test_osc_supervision_hires_knee_swing),
        cmocka_unit_test(test_osc_supervision_male_knee_swinging),
        cmocka_unit_test(test_osc_supervision_hires_male_knee_swinging),
        cmocka_unit_test(test_osc_supervision_refuses_bad_arguments),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
