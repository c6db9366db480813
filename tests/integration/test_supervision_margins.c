// SPDX-License-Identifier: Apache-2.0
/*
 * test_supervision_margins.c - the supervision's bounds against the
 * protocols and the human cases: no protocol P1-P6 latches any fault with
 * the default bounds, and the figures the bounds judge stay well inside
 * them on every human case of P3 driven as P3 drives it at its hardest
 * (a 10 N m torque sine at 8 Hz) and on a joint moved at P1's top speed.
 * Prints each case's peak joint speed, deflection rate and DOB residual
 * beside its bound, and the figures the sensor-consistency checks judge
 * (fja_sensor_mon.h) and the oscillation check's longest chain
 * (fja_osc_mon.h, at most half its bound), at the limit and growing,
 * beside theirs ("MARGIN ..."): docs/safety.md's justification of the
 * bounds.  Both joint encoders: the default 14-bit and the 19-bit one.
 * Then the same with joint-encoder noise and the stuck-value check on
 * (JOINT_STUCK; the noise and bound of test_sensor_frozen.c): no run
 * latches JOINT_STUCK (nor any SENSOR-bit cause), and the longest run of
 * unchanged joint readings is printed beside the bound ("MARGIN ...
 * repeats").
 */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "sim_loop.h"
#include "sim_params.h"
#include "sim_protocols.h"
#include "sim_test_runs.h"
#include "fja_math.h"

/* The noise and bound of the noisy supervision runs (sim_test_runs.h). */
static void set_noise(sim_params_t *prm, const char *reference)
{
    const size_t r = strcmp(reference, "hires") == 0 ? 1u : 0u;
    prm->noise_joint_rad = sim_test_joint_noise_rad[r];
    prm->p5_noise_joint_rad = prm->noise_joint_rad;
    prm->joint_stuck_readings = sim_test_joint_stuck_bound[r];
}

/* 3 s of the 10 N m, 8 Hz desired torque on case h; the caller frees it. */
static sim_loop_t *run_swing(const sim_params_t *prm, const sim_human_t *h)
{
    sim_loop_t *l = calloc(1u, sizeof *l);
    assert_non_null(l);
    assert_int_equal(sim_loop_init(l, prm, h), FJA_OK);
    assert_int_equal(sim_loop_enable(l, SIM_CONTROL_FULL, FJA_MODE_TORQUE), FJA_OK);
    for (uint32_t n = 0; n < 3000u; ++n) {
        const double t = (double)n * 1.0e-3;
        assert_int_equal(sim_loop_set_torque(l, 10.0 * sin(FJA_TWO_PI * 8.0 * t)), FJA_OK);
        sim_loop_tick(l, NULL);
    }
    return l;
}

/* With noise: no SENSOR-bit cause (JOINT_STUCK among them) and the
 * longest run of unchanged joint readings under half the bound. */
static void run_noisy_case(const char *name, const sim_params_t *prm, const sim_human_t *h)
{
    sim_loop_t *l = run_swing(prm, h);
    const fja_app_telemetry_t *tel = fja_app_telemetry(&l->app);
    printf("MARGIN %-16s noise %.0e rad: joint repeats %u of %u, faults 0x%x\n", name,
           prm->noise_joint_rad, (unsigned)tel->peak_joint_repeats,
           (unsigned)l->app_cfg.joint_stuck_readings, (unsigned)tel->fault_causes);
    assert_int_equal(tel->fault_count[FJA_FAULT_JOINT_STUCK], 0u);
    assert_int_equal(tel->ctrl.fault & FJA_FAULT_BIT_SENSOR, 0u);
    assert_true(2u * tel->peak_joint_repeats < l->app_cfg.joint_stuck_readings);
    free(l);
}

static void run_case(const char *name, const sim_params_t *prm, const sim_human_t *h)
{
    sim_loop_t *l = run_swing(prm, h);
    const fja_app_telemetry_t *tel = fja_app_telemetry(&l->app);
    const fja_app_cfg_t *c = &l->app_cfg;
    printf("MARGIN %-16s joint %.2f of %.0f rad/s, deflection rate %.2f of %.0f rad/s, DOB rest "
           "%.2f of %.0f N m\n",
           name, (double)tel->peak_joint_rate_rad_s, (double)c->joint_speed_max_rad_s,
           (double)tel->peak_deflection_rate_rad_s,
           (double)(c->joint_speed_max_rad_s + c->ctrl.velocity_max_rad_s),
           (double)tel->peak_dob_nm, (double)c->dob_max_nm);
    const fja_sensor_mon_t *m = fja_app_sensor_mon(&l->app);
    const fja_sensor_mon_cfg_t *mc = &c->sensor_mon;
    printf("MARGIN %-16s frozen joint %.2f of %.1f N m, frozen motor %.2f of %.1f N m, "
           "disagreement %.2f of %.1f N m\n",
           name, (double)m->peak_joint_nm, (double)mc->joint_frozen_nm, (double)m->peak_motor_nm,
           (double)mc->motor_frozen_nm, (double)m->peak_disagree_nm, (double)mc->disagree_nm);
    const fja_osc_mon_t *om = fja_app_osc_mon(&l->app);
    printf("MARGIN %-16s oscillation: longest chain %u of %u episodes, longest growing chain %u "
           "of %u lobes (floor %.2f N m)\n",
           name, (unsigned)om->peak_count, (unsigned)c->osc_mon.episodes, (unsigned)om->peak_grow,
           (unsigned)FJA_OSC_MON_GROW_LOBES, (double)om->grow_floor_nm);
    assert_true(2u * om->peak_count <= c->osc_mon.episodes);
    assert_true(2u * om->peak_grow <= FJA_OSC_MON_GROW_LOBES);
    assert_true(m->peak_joint_nm < 0.5f * mc->joint_frozen_nm);
    assert_true(m->peak_motor_nm < 0.5f * mc->motor_frozen_nm);
    assert_true(m->peak_disagree_nm < 0.5f * mc->disagree_nm);
    assert_int_equal(tel->fault_causes, 0u);
    /* Half the bound at most: a margin of two on the hardest drive. */
    assert_true(tel->peak_joint_rate_rad_s < 0.5f * c->joint_speed_max_rad_s);
    assert_true(tel->peak_deflection_rate_rad_s <
                0.5f * (c->joint_speed_max_rad_s + c->ctrl.velocity_max_rad_s));
    assert_true(tel->peak_dob_nm < 0.5f * c->dob_max_nm);
    free(l);
}

static void human_cases(const char *reference, bool noisy)
{
    sim_params_t prm;
    sim_params_default(&prm);
    assert_int_equal(sim_params_set_reference(&prm, reference, NULL, 0u), FJA_OK);
    if (noisy) {
        set_noise(&prm, reference);
    }
    printf("MARGIN reference %s\n", reference);
    sim_case_t cases[SIM_P3_CASES];
    const size_t n = sim_p3_cases(&prm, cases);
    /* Each case on its class's design, as P3 runs it and as the firmware of
     * an actuator mounted on that joint runs; the moved joint on the knee's. */
    sim_params_t c;
    for (size_t i = 0; i < n; ++i) {
        sim_params_for_class(&prm, cases[i].cls, &c);
        (noisy ? run_noisy_case : run_case)(cases[i].name, &c, &cases[i].human);
    }
    const sim_human_t moving = {.kind = SIM_HUMAN_VELOCITY, .velocity_rad_s = 4.0};
    sim_params_for_class(&prm, SIM_CLASS_KNEE, &c);
    (noisy ? run_noisy_case : run_case)("velocity 4 rad/s", &c, &moving);
}

static void test_human_cases_stay_within_half_of_every_bound(void **state)
{
    (void)state;
    human_cases("default", false);
}

/* The same on the 19-bit joint encoder, where the growth check's floor is 0.96 N m. */
static void test_hires_human_cases_stay_within_half_of_every_bound(void **state)
{
    (void)state;
    human_cases("hires", false);
}

/* P1-P6 on base: no run latches any of the fault bits in mask. */
static void protocols_latch_no(const sim_params_t *base, uint32_t mask)
{
    sim_params_t prm = *base;
    static sim_p5_result_t p5;
    sim_test_p1_to_p4_latch_no(&prm, mask);
    /* P5's list holds no loop that rings (two undeclared ticks are the
     * supervision's case, test_osc_supervision.c): no run may fault, the
     * runs whose verdict misses for a static stiffness error or noise peaks
     * included.  One noise seed instead of eight keeps this test's cost
     * (the eight are P5's own entries). */
    prm.p5_noise_seeds = 1u;
    assert_int_equal(sim_p5_run(&prm, &p5), FJA_OK);
    for (size_t i = 0; i < p5.n_runs; ++i) {
        printf("P5 %-20s fault 0x%x\n", p5.runs[i].perturbation, (unsigned)p5.runs[i].health.fault);
        assert_int_equal(p5.runs[i].health.fault & mask, 0u);
    }
    /* P6: one to three ticks, declared */
    static sim_p6_result_t p6;
    prm = *base;
    assert_int_equal(sim_p6_run(&prm, &p6), FJA_OK);
    for (size_t i = 0; i < p6.n_runs; ++i) {
        printf("P6 d = %u fault 0x%x\n", (unsigned)p6.runs[i].delay_ticks,
               (unsigned)p6.runs[i].stab.health.fault);
        assert_int_equal(p6.runs[i].stab.health.fault & mask, 0u);
        for (size_t k = 0; k < SIM_P6_CASES; ++k) {
            assert_int_equal(p6.runs[i].cases[k].health.fault & mask, 0u);
        }
    }
}

static void no_protocol_latches_a_fault(const char *reference)
{
    sim_params_t prm;
    sim_params_default(&prm);
    assert_int_equal(sim_params_set_reference(&prm, reference, NULL, 0u), FJA_OK);
    printf("reference %s\n", reference);
    protocols_latch_no(&prm, UINT32_MAX);
}

/* With the joint noise (P5's noise run at the same figure) and the check
 * on: no run latches a SENSOR-bit cause, JOINT_STUCK among them (the
 * 14-bit encoder's noise makes some runs ring, OSCILLATION, an EXTERNAL
 * cause: printed, not judged here). */
static void no_protocol_latches_joint_stuck_with_noise(const char *reference)
{
    sim_params_t prm;
    sim_params_default(&prm);
    assert_int_equal(sim_params_set_reference(&prm, reference, NULL, 0u), FJA_OK);
    set_noise(&prm, reference);
    printf("reference %s, noise %.0e rad, stuck bound %u\n", reference, prm.noise_joint_rad,
           (unsigned)prm.joint_stuck_readings);
    protocols_latch_no(&prm, FJA_FAULT_BIT_SENSOR);
}

static void test_noisy_human_cases_latch_no_joint_stuck(void **state)
{
    (void)state;
    human_cases("default", true);
    human_cases("hires", true);
}

static void test_noisy_protocols_latch_no_joint_stuck(void **state)
{
    (void)state;
    no_protocol_latches_joint_stuck_with_noise("default");
    no_protocol_latches_joint_stuck_with_noise("hires");
}

static void test_no_protocol_latches_a_fault(void **state)
{
    (void)state;
    no_protocol_latches_a_fault("default");
}

/* Every run of P1-P6 on the 19-bit joint encoder as well. */
static void test_hires_no_protocol_latches_a_fault(void **state)
{
    (void)state;
    no_protocol_latches_a_fault("hires");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_human_cases_stay_within_half_of_every_bound),
        cmocka_unit_test(test_hires_human_cases_stay_within_half_of_every_bound),
        cmocka_unit_test(test_no_protocol_latches_a_fault),
        cmocka_unit_test(test_hires_no_protocol_latches_a_fault),
        cmocka_unit_test(test_noisy_human_cases_latch_no_joint_stuck),
        cmocka_unit_test(test_noisy_protocols_latch_no_joint_stuck),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
