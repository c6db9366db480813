// SPDX-License-Identifier: Apache-2.0
/*
 * test_encoder_cal.c - protocol CAL (host_sim/sim_cal.h): the firmware's
 * joint-encoder calibration run against a plant whose 14-bit joint encoder
 * has a periodic error of a few counts (sim_cal_default_error: 3, 1.5, 0.7
 * and 0.3 counts at 1, 2, 4 and 8 per revolution), then P1 (full row) and
 * P4 with the fitted calibration against the error-free encoder.  The run
 * is the firmware's default: 16 revolutions at 0.1 rad/s.  Run once (the fixture entry),
 * shared by the entries; the last entry runs eight draws of its own.
 *
 * Targets, stated against the error-free encoder's figures (the
 * quantisation floor): P1's calibrated mean |a1| within 2e-5 N m of the
 * error-free one (an absolute difference: the error-free mean is a
 * cancellation over the eight start phases); P1's mean and worst |a2| and
 * |a3| at most the larger of 1.5 times the error-free figure and the
 * error-free figure plus 2e-5 (N m, N m s/rad); P4's rms_full within 1.5
 * times the error-free one.
 * The fit's tolerance: every coefficient within 3e-3 counts of the true
 * error as a function of the reading (sim_plant_joint_err_reading_coeffs).
 */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>

#include <cmocka.h>

#include "fja_cal.h"
#include "sim_cal.h"
#include "sim_report.h"
#include "sim_test_util.h"

/* The protocol's run: the firmware's default revolutions (0), 16 at
 * 0.1 rad/s, 1,011 s of simulated time; 4 leave the fit's error about 1.5
 * times as large, 7.3e-4 against 4.7e-4 counts over 20 draws
 * (docs/results.md). */
#define CAL_REVOLUTIONS 0u

static void cal_params(sim_params_t *prm, int draw)
{
    sim_params_default(prm);
    sim_cal_default_error(prm);
    prm->cal_revolutions = CAL_REVOLUTIONS;
    prm->cal_link_inertia_kgm2 *= 1.0 + (double)draw * 1e-7;
}

static int run_cal(void *buf)
{
    sim_params_t prm;
    cal_params(&prm, 0);
    return sim_cal_run(&prm, buf) == FJA_OK ? 0 : -1;
}

static int setup(void **state)
{
    sim_cal_result_t *r = calloc(1u, sizeof *r);
    if (r == NULL || cached_run_(r, sizeof *r, run_cal) != 0) {
        free(r);
        return -1;
    }
    sim_report_cal_text(stdout, r);
    *state = r;
    return 0;
}

static const sim_cal_result_t *result(void **state)
{
    const sim_cal_result_t *r = *state;
    for (int c = 0; c < (int)SIM_CAL_CASES; ++c) {
        EXPECT_NO_FAULT(sim_cal_case_name((sim_cal_case_t)c), r->fig[c].fault);
    }
    return r;
}

static void test_encoder_cal_run_is_accepted(void **state)
{
    const sim_cal_result_t *r = result(state);
    EXPECT_LE("state (2: done)", fabs((double)r->state - (double)FJA_CAL_DONE), 0.0);
    EXPECT_LE("residual [counts RMS]", r->residual_counts, 0.02);
    /* nothing attached: the spring carried almost nothing */
    EXPECT_LE("largest |tau_A| during the run [N m]", r->max_abs_tau_nm, 0.5);
    expect_done();
}

static void test_encoder_cal_fit_matches_the_true_error(void **state)
{
    const sim_cal_result_t *r = result(state);
    EXPECT_LE("largest |fit - true| [counts]", r->coef_err_max_counts, 3e-3);
    expect_done();
}

/* The error matters: without the calibration P1 and P4 are far off. */
static void test_encoder_cal_uncalibrated_encoder_is_far_off(void **state)
{
    const sim_cal_result_t *r = result(state);
    const sim_cal_figures_t *u = &r->fig[SIM_CAL_UNCAL];
    const sim_cal_figures_t *i = &r->fig[SIM_CAL_IDEAL];
    EXPECT_GE("uncalibrated / ideal P4 rms_full", u->p4_rms_full / i->p4_rms_full, 5.0);
    EXPECT_GE("uncalibrated worst |a2| [N m]", u->a2_worst, 10.0 * i->a2_worst);
    expect_done();
}

/* The allowance of a P1 figure over the error-free encoder's: 1.5 times
 * it, or it plus 2e-5, whichever is larger. */
static double floor_allowance(double ideal)
{
    return fmax(1.5 * fabs(ideal), fabs(ideal) + 2e-5);
}

static void test_encoder_cal_p1_friction_within_1_5x_or_2e5(void **state)
{
    const sim_cal_result_t *r = result(state);
    const sim_cal_figures_t *c = &r->fig[SIM_CAL_FITTED];
    const sim_cal_figures_t *i = &r->fig[SIM_CAL_IDEAL];
    EXPECT_LE("calibrated mean |a2| [N m]", fabs(c->a2), floor_allowance(i->a2));
    expect_done();
}

/* Met by this run (9.99e-5 against 1.055e-4), but a draw: 6 of the 8 draws
 * of the last entry meet it, and the exact calibration misses it
 * (1.170e-4): P1 of a calibrated encoder is another draw of the
 * quantisation floor than the error-free encoder's (docs/results.md). */
static void test_encoder_cal_p1_worst_phase_friction_within_1_5x_or_2e5(void **state)
{
    const sim_cal_result_t *r = result(state);
    const sim_cal_figures_t *c = &r->fig[SIM_CAL_FITTED];
    const sim_cal_figures_t *i = &r->fig[SIM_CAL_IDEAL];
    EXPECT_LE("calibrated worst |a2| [N m]", c->a2_worst, floor_allowance(i->a2_worst));
    expect_done();
}

static void test_encoder_cal_p1_worst_phase_damping_within_1_5x_or_2e5(void **state)
{
    const sim_cal_result_t *r = result(state);
    const sim_cal_figures_t *c = &r->fig[SIM_CAL_FITTED];
    const sim_cal_figures_t *i = &r->fig[SIM_CAL_IDEAL];
    EXPECT_LE("calibrated worst |a3| [N m s/rad]", c->a3_worst, floor_allowance(i->a3_worst));
    expect_done();
}

static void test_encoder_cal_p4_within_1_5x(void **state)
{
    const sim_cal_result_t *r = result(state);
    EXPECT_LE("calibrated / ideal P4 rms_full", r->ratio_p4, 1.5);
    expect_done();
}

static void test_encoder_cal_p1_bias_within_2e5(void **state)
{
    const sim_cal_result_t *r = result(state);
    const sim_cal_figures_t *c = &r->fig[SIM_CAL_FITTED];
    const sim_cal_figures_t *i = &r->fig[SIM_CAL_IDEAL];
    EXPECT_LE("calibrated mean |a1| - error-free mean |a1| [N m]", fabs(fabs(c->a1) - fabs(i->a1)),
              2e-5);
    expect_done();
}

static void test_encoder_cal_p1_damping_within_1_5x_or_2e5(void **state)
{
    const sim_cal_result_t *r = result(state);
    const sim_cal_figures_t *c = &r->fig[SIM_CAL_FITTED];
    const sim_cal_figures_t *i = &r->fig[SIM_CAL_IDEAL];
    EXPECT_LE("calibrated mean |a3| [N m s/rad]", fabs(c->a3), floor_allowance(i->a3));
    expect_done();
}

/*
 * The result is not one lucky draw: eight runs whose closed loop on
 * quantised readings takes another trajectory each (the bench link's
 * inertia 0.01 (1 + i 1e-7), i = 0..7; tools/plot/cal_spread.py) are each
 * accepted and each fit within DRAW_ERR_BOUND counts of the true error
 * (hard checks), and each calibrated encoder is held to all six targets
 * above.  Short (label shortfall, docs/results.md "Calibration"): with P1
 * on the knee class's design, worst |a2| misses in draws 1 and 2 (1.07 and
 * 1.01 times the allowance) and mean |a3| in draw 2 (1.003 times).  The
 * bound, a regression limit: every draw's figure within 1.25 times its
 * allowance.  Measured: fit error 3.5e-4 to 6.8e-4 counts.
 */
#define DRAWS          8
#define DRAW_ERR_BOUND 8e-4
#define DRAW_BOUND     1.25 /* times the allowance */

static void test_encoder_cal_eight_draws_meet_every_target(void **state)
{
    (void)state;
    sim_cal_result_t *r = calloc(1u, sizeof *r);
    assert_non_null(r);
    for (int d = 0; d < DRAWS; ++d) {
        sim_params_t prm;
        cal_params(&prm, d);
        assert_int_equal(sim_cal_run(&prm, r), FJA_OK);
        const sim_cal_figures_t *c = &r->fig[SIM_CAL_FITTED];
        const sim_cal_figures_t *i = &r->fig[SIM_CAL_IDEAL];
        print_message("draw %d: %s, fit error %.3g counts\n", d, sim_cal_state_name(r->state),
                      r->coef_err_max_counts);
        /* hard: the run and its fit */
        EXPECT_NO_FAULT("calibrated", c->fault);
        EXPECT_STATE("calibration", r->state, FJA_CAL_DONE, sim_cal_state_name);
        BOUND_LE("largest |fit - true| [counts]", r->coef_err_max_counts, DRAW_ERR_BOUND);
        /* the six targets, each with its regression bound */
        const struct {
            const char *what;
            double value, allowance;
        } fig[] = {
            {"calibrated mean |a1| - error-free mean |a1| [N m]", fabs(fabs(c->a1) - fabs(i->a1)),
             2e-5},
            {"calibrated mean |a2| [N m]", fabs(c->a2), floor_allowance(i->a2)},
            {"calibrated worst |a2| [N m]", c->a2_worst, floor_allowance(i->a2_worst)},
            {"calibrated mean |a3| [N m s/rad]", fabs(c->a3), floor_allowance(i->a3)},
            {"calibrated worst |a3| [N m s/rad]", c->a3_worst, floor_allowance(i->a3_worst)},
            {"calibrated / ideal P4 rms_full", r->ratio_p4, 1.5},
        };
        for (size_t k = 0; k < sizeof fig / sizeof fig[0]; ++k) {
            EXPECT_LE(fig[k].what, fig[k].value, fig[k].allowance);
            BOUND_LE(fig[k].what, fig[k].value, DRAW_BOUND * fig[k].allowance);
        }
    }
    free(r);
    expect_done();
}

int main(int argc, char **argv)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_encoder_cal_run_is_accepted),
        cmocka_unit_test(test_encoder_cal_fit_matches_the_true_error),
        cmocka_unit_test(test_encoder_cal_uncalibrated_encoder_is_far_off),
        cmocka_unit_test(test_encoder_cal_p1_friction_within_1_5x_or_2e5),
        cmocka_unit_test(test_encoder_cal_p1_worst_phase_friction_within_1_5x_or_2e5),
        cmocka_unit_test(test_encoder_cal_p1_worst_phase_damping_within_1_5x_or_2e5),
        cmocka_unit_test(test_encoder_cal_p4_within_1_5x),
        cmocka_unit_test(test_encoder_cal_p1_bias_within_2e5),
        cmocka_unit_test(test_encoder_cal_p1_damping_within_1_5x_or_2e5),
        cmocka_unit_test(test_encoder_cal_eight_draws_meet_every_target),
    };
    return RUN_PROTOCOL_TESTS(tests, argc, argv, setup, free_state_);
}
