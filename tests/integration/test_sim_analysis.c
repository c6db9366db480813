// SPDX-License-Identifier: Apache-2.0
/*
 * test_sim_analysis.c - the fits, the single-bin DFT and the bandwidth
 * interpolation that the protocols report, on data with known answers.
 */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "sim_analysis.h"
#include "fja_math.h"

#define ASSERT_NEAR(a, b, tol)                                                  \
    do {                                                                        \
        const double a_ = (a), b_ = (b), t_ = (tol);                            \
        if (!(fabs(a_ - b_) <= t_)) {                                           \
            fail_msg("%s = %.12g, expected %.12g within %.3g", #a, a_, b_, t_); \
        }                                                                       \
    } while (0)

static void test_impedance_fit_recovers_table_one(void **state)
{
    (void)state;
    const double w[10] = {-2, -1, -0.5, -0.2, -0.1, 0.1, 0.2, 0.5, 1, 2};
    double tau[10];
    for (int i = 0; i < 10; ++i) {
        tau[i] = -1.509 + 0.9572 * (w[i] > 0 ? 1.0 : -1.0) + 0.1414 * w[i];
    }
    double a[3];
    assert_int_equal(sim_fit_impedance(w, tau, 10, a), FJA_OK);
    ASSERT_NEAR(a[0], -1.509, 1e-12);
    ASSERT_NEAR(a[1], 0.9572, 1e-12);
    ASSERT_NEAR(a[2], 0.1414, 1e-12);
}

static void test_impedance_fit_needs_both_signs(void **state)
{
    (void)state;
    const double w[3] = {0.1, 0.2, 0.5};
    const double tau[3] = {1, 2, 3};
    double a[3];
    assert_int_equal(sim_fit_impedance(w, tau, 3, a), FJA_ERR_RANGE);
}

static void test_line_fit_gives_slope_offset_and_r2(void **state)
{
    (void)state;
    const double x[5] = {-2, -1, 0, 1, 2};
    const double y[5] = {-3.9, -1.9, 0.1, 2.1, 4.1};
    double s, o, r2;
    assert_int_equal(sim_fit_line(x, y, 5, &s, &o, &r2), FJA_OK);
    ASSERT_NEAR(s, 2.0, 1e-12);
    ASSERT_NEAR(o, 0.1, 1e-12);
    ASSERT_NEAR(r2, 1.0, 1e-12);
    const double y2[5] = {0, 1, 0, 1, 0};
    assert_int_equal(sim_fit_line(x, y2, 5, &s, &o, &r2), FJA_OK);
    ASSERT_NEAR(s, 0.0, 1e-12);
    ASSERT_NEAR(r2, 0.0, 1e-12);
}

static void test_dft_measures_gain_and_lag_of_a_delayed_sine(void **state)
{
    (void)state;
    /* 7 Hz, 10 periods at 1 kHz: out = 0.5 ref delayed 30 deg, plus DC and a harmonic. */
    const double f = 10.0 / 1.428; /* N = 1428 samples hold exactly 10 periods */
    sim_dft_t d;
    sim_dft_start(&d, f);
    for (int n = 0; n < 1428; ++n) {
        const double t = n * 1e-3;
        const double ref = sin(2 * FJA_PI * f * t);
        const double out =
            0.5 * sin(2 * FJA_PI * f * t - FJA_PI / 6) + 0.3 + 0.1 * sin(4 * FJA_PI * f * t);
        sim_dft_add(&d, t, out, ref);
    }
    double g, ph;
    sim_dft_result(&d, &g, &ph);
    ASSERT_NEAR(g, 20 * log10(0.5), 1e-9);
    ASSERT_NEAR(ph, -30.0, 1e-9);
    ASSERT_NEAR(sim_dft_out_amplitude(&d), 0.5, 1e-9);
}

static void test_bandwidth_interpolates_in_log_frequency(void **state)
{
    (void)state;
    const double f[4] = {1, 10, 20, 40};
    const double g[4] = {0, -1, -5, -10};
    bool beyond = true;
    /* -3 dB halfway (in dB) between 10 and 20 Hz: at sqrt(10 * 20) */
    ASSERT_NEAR(sim_bw_3db_hz(f, g, 4, &beyond), sqrt(200.0), 1e-9);
    assert_false(beyond);
    const double flat[4] = {0, 0.5, -1, -2.9};
    ASSERT_NEAR(sim_bw_3db_hz(f, flat, 4, &beyond), 40.0, 0.0);
    assert_true(beyond);
}

static void test_unwrap_removes_jumps_of_360(void **state)
{
    (void)state;
    double ph[4] = {-170, 175, 160, -10};
    sim_unwrap_deg(ph, 4);
    ASSERT_NEAR(ph[1], -185, 1e-12);
    ASSERT_NEAR(ph[2], -200, 1e-12);
    ASSERT_NEAR(ph[3], -370, 1e-12);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_impedance_fit_recovers_table_one),
        cmocka_unit_test(test_impedance_fit_needs_both_signs),
        cmocka_unit_test(test_line_fit_gives_slope_offset_and_r2),
        cmocka_unit_test(test_dft_measures_gain_and_lag_of_a_delayed_sine),
        cmocka_unit_test(test_bandwidth_interpolates_in_log_frequency),
        cmocka_unit_test(test_unwrap_removes_jumps_of_360),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
