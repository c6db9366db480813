// SPDX-License-Identifier: Apache-2.0
/*
 * test_cal.c - the joint encoder's periodic-error calibration (fja_cal.h):
 * the correction table reproduces the harmonic sum it was built from; the
 * encoder front end subtracts it from the angle and the exact deflection
 * adds it back; the fit recovers the harmonics of synthetic samples that
 * carry the joint count's quantisation; a run that missed part of the
 * revolution, strayed, or is not a periodic error is refused.
 */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "fja_cal.h"
#include "fja_ctrl.h" /* fja_err_t */
#include "fja_defl.h"
#include "fja_enc.h"
#include "fja_math.h"

#define CPR 16384u

static const fja_cal_cfg_t SOME = {
    .cos_counts = {1.5f, 1.477f, 0.0f, -0.239f, 0.0f, 0.0f, 0.0f, -0.26f},
    .sin_counts = {2.598f, -0.26f, 0.0f, -0.657f, 0.0f, 0.0f, 0.0f, 0.15f}};

static double model(const fja_cal_cfg_t *c, double th)
{
    double e = 0.0;
    for (int k = 1; k <= (int)FJA_CAL_HARMONICS; ++k) {
        e +=
            (double)c->cos_counts[k - 1] * cos(k * th) + (double)c->sin_counts[k - 1] * sin(k * th);
    }
    return e;
}

static void test_table_reproduces_the_harmonics_to_a_thousandth_of_a_count(void **state)
{
    (void)state;
    fja_cal_t cal;
    assert_int_equal(fja_cal_init(&cal, &SOME, CPR), FJA_OK);
    assert_true(cal.active);
    /* Pointwise: linear interpolation of the 8th harmonic over 64 counts is
     * within (k h)^2 / 8 of its amplitude; the mean over a cell is exact to
     * O(h^4) (the pre-scaled gains), so the cell means are compared tighter. */
    double worst = 0.0;
    double worst_cell = 0.0;
    for (uint32_t cell = 0; cell < FJA_CAL_TABLE_N; ++cell) {
        double sum = 0.0;
        double sum_true = 0.0;
        const uint32_t w = CPR / FJA_CAL_TABLE_N;
        for (uint32_t r = cell * w; r < (cell + 1u) * w; ++r) {
            const double th = 2.0 * FJA_PI * ((double)r + 0.5) / (double)CPR;
            const double got = (double)fja_cal_error_counts(&cal, r);
            worst = fmax(worst, fabs(got - model(&SOME, th)));
            sum += got;
            sum_true += model(&SOME, th);
        }
        worst_cell = fmax(worst_cell, fabs(sum - sum_true) / (double)w);
    }
    assert_true(worst < 3.0e-3);
    assert_true(worst_cell < 3.0e-4);
}

static void test_zero_calibration_is_inactive_and_bad_ones_are_refused(void **state)
{
    (void)state;
    fja_cal_t cal;
    const fja_cal_cfg_t zero = {{0}, {0}};
    assert_int_equal(fja_cal_init(&cal, &zero, CPR), FJA_OK);
    assert_false(cal.active);
    /* A denormal coefficient is no correction (its table scale would
     * underflow to zero and the table fill NaN: found by fuzz_params). */
    fja_cal_cfg_t tiny = {{0}, {0}};
    tiny.sin_counts[6] = 5.5e-40f;
    assert_int_equal(fja_cal_init(&cal, &tiny, CPR), FJA_OK);
    assert_false(cal.active);
    fja_cal_cfg_t bad = SOME;
    bad.sin_counts[5] = NAN;
    assert_int_equal(fja_cal_check_cfg(&bad), FJA_ERR_NONFINITE);
    bad.sin_counts[5] = 50.5f;
    assert_int_equal(fja_cal_check_cfg(&bad), FJA_ERR_RANGE);
    memset(&cal, 0x5A, sizeof cal);
    const fja_cal_t before = cal;
    assert_int_equal(fja_cal_init(&cal, &bad, CPR), FJA_ERR_RANGE);
    assert_memory_equal(&cal, &before, sizeof cal); /* untouched */
    assert_int_equal(fja_cal_init(&cal, &SOME, 1u), FJA_ERR_RANGE);
    assert_int_equal(fja_cal_check_cfg(NULL), FJA_ERR_NULL);
}

static fja_hal_encoder_t reading(uint32_t raw, uint16_t seq)
{
    fja_hal_encoder_t r;
    memset(&r, 0, sizeof r);
    r.raw = raw;
    r.seq = seq;
    r.valid = true;
    return r;
}

/* The corrected joint angle is the count's centre minus e; the motor angle
 * the deflection path gives is still the motor's own. */
static void test_front_end_subtracts_the_error_and_the_deflection_adds_it_back(void **state)
{
    (void)state;
    const fja_enc_cfg_t jc = {.modulus = CPR, .counts_per_rev = 16384.0f, .direction = -1};
    const fja_enc_cfg_t mc = {
        .modulus = FJA_ENC_MODULUS_MAX, .counts_per_rev = 409600.0f, .direction = -1};
    fja_cal_t cal;
    assert_int_equal(fja_cal_init(&cal, &SOME, CPR), FJA_OK);
    fja_enc_t j;
    fja_enc_t j_plain;
    fja_enc_t m;
    assert_int_equal(fja_enc_init(&j, &jc), FJA_OK);
    assert_int_equal(fja_enc_init(&j_plain, &jc), FJA_OK);
    assert_int_equal(fja_enc_init(&m, &mc), FJA_OK);
    fja_enc_set_cal(&j, &cal);
    fja_defl_t d;
    fja_defl_init(&d, &mc, &jc);
    const uint32_t raws[] = {0u, 1234u, 8191u, 16383u};
    for (size_t i = 0; i < sizeof raws / sizeof raws[0]; ++i) {
        const fja_hal_encoder_t r = reading(raws[i], (uint16_t)(i + 1u));
        assert_true(fja_enc_step(&j, &r, 3u));
        assert_true(fja_enc_step(&j_plain, &r, 3u));
        const double e = (double)fja_cal_error_counts(&cal, raws[i]);
        const double cnt = 2.0 * FJA_PI / 16384.0;
        /* direction -1: the angle moves against the counts, so does e */
        assert_true(fabs((double)fja_enc_angle_rad(&j) -
                         ((double)fja_enc_angle_rad(&j_plain) + e * cnt)) < 2e-6);
        const uint32_t mraw = (uint32_t)(fja_enc_count(&j) * 25 + 7); /* a little deflection */
        const fja_hal_encoder_t rm = reading(mraw, (uint16_t)(i + 1u));
        assert_true(fja_enc_step(&m, &rm, 3u));
        const double with_cal = (double)fja_defl_motor_angle(&d, &m, &j);
        const double without = (double)fja_defl_motor_angle(&d, &m, &j_plain);
        assert_true(fabs(with_cal - without) < 1e-6);
    }
    fja_enc_set_cal(&j, NULL);
    const fja_hal_encoder_t r = reading(99u, 9u);
    assert_true(fja_enc_step(&j, &r, 3u));
    assert_true(fja_enc_corr_rad(&j) == 0.0f);
}

/* Synthetic run: the joint turns uniformly through n revolutions at a
 * non-integral number of counts per sample; each sample is the quantised
 * reading's centre minus the true angle (the motor's, exact), plus the error. */
static void feed(fja_cal_acc_t *acc, const fja_cal_cfg_t *truth, double revs, double step_counts,
                 double offset_counts)
{
    fja_cal_acc_start(acc, CPR);
    const uint64_t n = (uint64_t)(revs * (double)CPR / step_counts);
    for (uint64_t i = 0; i < n; ++i) {
        const double phi = 100.3 + step_counts * (double)i; /* reading angle, counts */
        const double th = 2.0 * FJA_PI * phi / (double)CPR;
        const double c = floor(phi);
        const uint32_t raw = (uint32_t)fmod(c, (double)CPR);
        const double sample = (c + 0.5) - (phi - model(truth, th)) + offset_counts;
        fja_cal_acc_add(acc, raw, (float)sample);
    }
}

static fja_cal_acc_t acc; /* large: not on the test's stack */

static void test_fit_recovers_the_harmonics(void **state)
{
    (void)state;
    feed(&acc, &SOME, 2.0, 0.2608, 3.0); /* 0.1 rad/s, a constant deflection */
    fja_cal_cfg_t fit;
    float rms = -1.0f;
    assert_int_equal(fja_cal_acc_fit(&acc, &fit, &rms), FJA_CAL_DONE);
    for (size_t k = 0; k < FJA_CAL_HARMONICS; ++k) {
        assert_true(fabsf(fit.cos_counts[k] - SOME.cos_counts[k]) < 2e-3f);
        assert_true(fabsf(fit.sin_counts[k] - SOME.sin_counts[k]) < 2e-3f);
    }
    assert_true(rms >= 0.0f && rms < 0.02f);
}

static void test_a_full_bin_takes_no_more_and_the_fit_holds(void **state)
{
    (void)state;
    /* 0.0004 rad/s: 256 samples per count, 65,536 per bin, one more than
     * a bin holds; the last samples of every bin are left out */
    feed(&acc, &SOME, 1.0, 1.0 / 256.0, 0.0);
    for (size_t b = 0; b < FJA_CAL_BINS; ++b) {
        assert_int_equal(acc.n[b], UINT16_MAX);
    }
    fja_cal_cfg_t fit;
    assert_int_equal(fja_cal_acc_fit(&acc, &fit, NULL), FJA_CAL_DONE);
    for (size_t k = 0; k < FJA_CAL_HARMONICS; ++k) {
        assert_true(fabsf(fit.cos_counts[k] - SOME.cos_counts[k]) < 2e-3f);
        assert_true(fabsf(fit.sin_counts[k] - SOME.sin_counts[k]) < 2e-3f);
    }
}

static void test_partial_revolution_is_refused(void **state)
{
    (void)state;
    feed(&acc, &SOME, 0.9, 0.2608, 0.0);
    fja_cal_cfg_t fit = SOME;
    assert_int_equal(fja_cal_acc_fit(&acc, &fit, NULL), FJA_CAL_REJ_COVERAGE);
}

static void test_a_stray_sample_is_refused(void **state)
{
    (void)state;
    feed(&acc, &SOME, 1.5, 0.2608, 0.0);
    fja_cal_acc_add(&acc, 5000u, acc.ref_counts + FJA_CAL_MAX_DEV_COUNTS + 1.0f);
    assert_true(acc.strayed);
    fja_cal_cfg_t fit;
    assert_int_equal(fja_cal_acc_fit(&acc, &fit, NULL), FJA_CAL_REJ_DEFLECTION);
}

static void test_an_error_beyond_the_model_is_refused(void **state)
{
    (void)state;
    /* a 20th harmonic of 3 counts: the fit leaves it in the residual */
    fja_cal_acc_start(&acc, CPR);
    for (uint32_t r = 0; r < CPR; ++r) {
        const double th = 2.0 * FJA_PI * ((double)r + 0.5) / (double)CPR;
        for (int s = 0; s < 2; ++s) {
            fja_cal_acc_add(&acc, r, (float)(3.0 * sin(20.0 * th)));
        }
    }
    fja_cal_cfg_t fit;
    float rms = 0.0f;
    assert_int_equal(fja_cal_acc_fit(&acc, &fit, &rms), FJA_CAL_REJ_FIT);
    assert_true(rms > FJA_CAL_MAX_RESIDUAL_COUNTS);
    /* and a first harmonic above the bound */
    fja_cal_acc_start(&acc, CPR);
    for (uint32_t r = 0; r < CPR; ++r) {
        const double th = 2.0 * FJA_PI * ((double)r + 0.5) / (double)CPR;
        fja_cal_acc_add(&acc, r, (float)(55.0 * cos(th)));
    }
    assert_int_equal(fja_cal_acc_fit(&acc, &fit, NULL), FJA_CAL_REJ_FIT);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_table_reproduces_the_harmonics_to_a_thousandth_of_a_count),
        cmocka_unit_test(test_zero_calibration_is_inactive_and_bad_ones_are_refused),
        cmocka_unit_test(test_front_end_subtracts_the_error_and_the_deflection_adds_it_back),
        cmocka_unit_test(test_fit_recovers_the_harmonics),
        cmocka_unit_test(test_a_full_bin_takes_no_more_and_the_fit_holds),
        cmocka_unit_test(test_partial_revolution_is_refused),
        cmocka_unit_test(test_a_stray_sample_is_refused),
        cmocka_unit_test(test_an_error_beyond_the_model_is_refused),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
