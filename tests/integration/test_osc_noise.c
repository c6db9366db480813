// SPDX-License-Identifier: Apache-2.0
/*
 * test_osc_noise.c - the loop supervision against the 14-bit joint
 * encoder's reading noise (docs/safety.md, "Oscillation", "Reading noise").
 *
 * With 2e-4 rad of white noise on the joint angle (0.52 counts at 14 bits),
 * the ankle class's design (and the shared default design; the grounded
 * class's own path hardly) pass the noise to the motor command at
 * 100-170 Hz, up to the current limit for two ticks one way and then the
 * other: a stable loop whose torque tracks as it does noise-free.
 * The oscillation check (fja_osc_mon.h) must not take that for ringing, and
 * must still latch on a loop that rings:
 *   - P6 (the knee class's design, 1..3 declared ticks; P3's grounded and
 *     male knee cases with their own designs): no run latches any fault;
 *   - P5's list: no run latches any fault, but the two whose ankle design
 *     rings noise-free as well (one undeclared tick: about 77 Hz; the
 *     undeclared 1.5 ms current lag: about 66 Hz), which latch EXTERNAL;
 *   - P5's supervision cases, two undeclared ticks, with the same noise:
 *     a fault latches within 100 ms of the onset, the current zero from
 *     then on.
 * Prints each run ("NOISE ...").
 */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include <cmocka.h>

#include "fja_fault.h"
#include "sim_params.h"
#include "sim_protocols.h"

/** The noise the 14-bit loop is held to: std dev of the joint angle, rad. */
#define NOISE_JOINT_RAD 2.0e-4

static void noisy_params(sim_params_t *prm)
{
    sim_params_default(prm);
    assert_int_equal(sim_params_set_reference(prm, "default", NULL, 0u), FJA_OK);
    prm->noise_joint_rad = NOISE_JOINT_RAD;
}

static void test_p6_latches_no_fault_under_joint_noise(void **state)
{
    (void)state;
    sim_params_t prm;
    noisy_params(&prm);
    static sim_p6_result_t p6;
    assert_int_equal(sim_p6_run(&prm, &p6), FJA_OK);
    assert_true(p6.n_runs >= 1u);
    for (size_t i = 0; i < p6.n_runs; ++i) {
        const sim_p6_run_t *r = &p6.runs[i];
        printf("NOISE P6 delay %u fault %u (grounded %u, knee_m %u) hold %.4f N m\n",
               (unsigned)r->delay_ticks, (unsigned)r->stab.health.fault,
               (unsigned)r->cases[0].health.fault, (unsigned)r->cases[1].health.fault,
               r->stab.hold_ac_rms_nm);
        assert_int_equal(r->stab.health.fault, 0u); /* the cases' merged in */
    }
}

/* The P5 runs whose ankle design rings without noise too (measured:
 * command 13-21 N m rms against 1.7 N m without the perturbation, not
 * decaying): the check must latch there. */
static bool rings(const char *perturbation)
{
    return strcmp(perturbation, "delay+1") == 0 || strcmp(perturbation, "i_lag 1.5ms") == 0;
}

static void test_p5_latches_no_fault_under_joint_noise_but_where_it_rings(void **state)
{
    (void)state;
    sim_params_t prm;
    noisy_params(&prm);
    static sim_p5_result_t p5;
    assert_int_equal(sim_p5_run(&prm, &p5), FJA_OK);
    size_t ringing = 0u;
    for (size_t i = 0; i < p5.n_runs; ++i) {
        const sim_p5_run_t *r = &p5.runs[i];
        printf("NOISE P5 %s fault %u\n", r->perturbation, (unsigned)r->health.fault);
        if (rings(r->perturbation)) {
            ringing++;
            assert_int_equal(r->health.fault & FJA_FAULT_BIT_EXTERNAL, FJA_FAULT_BIT_EXTERNAL);
        } else {
            assert_int_equal(r->health.fault, 0u);
        }
    }
    assert_int_equal(ringing, 2u);
    for (size_t c = 0; c < SIM_SUP_CASES; ++c) {
        const sim_sup_result_t *s = &p5.supervision[c];
        printf("NOISE P5 supervision %s cause %s after %.0f ms\n", s->name,
               fja_fault_name((int)s->first_cause), 1e3 * s->trip_s);
        assert_int_equal(s->undeclared_ticks, 2u);
        assert_true(s->first_cause != FJA_FAULT_NONE);
        assert_true(s->trip_s <= 0.100);
        assert_int_equal(s->nonzero_after_trip, 0u);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_p6_latches_no_fault_under_joint_noise),
        cmocka_unit_test(test_p5_latches_no_fault_under_joint_noise_but_where_it_rings),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
