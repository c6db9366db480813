// SPDX-License-Identifier: Apache-2.0
/*
 * test_filter.c - ZOH model of the nominal plant and the zero-lag low-pass.
 *
 * References are computed here in double from the definitions (matrix
 * exponential by eigen-decomposition, difference equations), independent of
 * the device's float32 series and closed forms.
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

#include "fja_ctrl.h"
#include "fja_design.h"
#include "fja_defaults.h"
#include "fja_filter.h"
#include "fja_math.h"

#define I_REF 0.134
#define C_REF 0.1414
#define K_REF 200.0
#define T_REF 1.0e-3

static fja_zoh2_t reference_model(void)
{
    fja_zoh2_t m;
    assert_int_equal(fja_zoh2_design((float)I_REF, (float)C_REF, (float)K_REF, (float)T_REF, &m),
                     FJA_OK);
    return m;
}

/* Underdamped 1/(I s^2 + C s + k): exact Phi = e^{AT}, Gamma, by the closed
 * form of the damped oscillator. */
static void exact_phi_gamma(double phi[2][2], double gamma[2])
{
    const double sig = C_REF / (2.0 * I_REF);
    const double w0 = sqrt(K_REF / I_REF);
    const double wd = sqrt(w0 * w0 - sig * sig);
    const double e = exp(-sig * T_REF), c = cos(wd * T_REF), s = sin(wd * T_REF);
    /* x = [theta_dot, theta] */
    phi[1][1] = e * (c + sig / wd * s);
    phi[1][0] = e * s / wd;
    phi[0][1] = -w0 * w0 * e * s / wd;
    phi[0][0] = e * (c - sig / wd * s);
    /* Gamma = A^-1 (Phi - I) B,  B = [1/I; 0],  A^-1 = [0 1; -I/k -C/k] */
    const double pm00 = phi[0][0] - 1.0, pm10 = phi[1][0];
    const double v0 = pm00 / I_REF, v1 = pm10 / I_REF;
    gamma[0] = v1;
    gamma[1] = -(I_REF / K_REF) * v0 - (C_REF / K_REF) * v1;
}

static void test_zoh_model_matches_the_exact_matrix_exponential(void **state)
{
    (void)state;
    float pm[4], g[2];
    fja_zoh2_phi_gamma((float)I_REF, (float)C_REF, (float)K_REF, (float)T_REF, pm, g);
    double phi[2][2], gamma[2];
    exact_phi_gamma(phi, gamma);
    assert_true(fabs((double)pm[0] - (phi[0][0] - 1.0)) <= 1e-6 * fabs(phi[0][0] - 1.0) + 1e-10);
    assert_true(fabs((double)pm[1] - phi[0][1]) <= 1e-5 * fabs(phi[0][1]));
    assert_true(fabs((double)pm[2] - phi[1][0]) <= 1e-5 * fabs(phi[1][0]));
    assert_true(fabs((double)pm[3] - (phi[1][1] - 1.0)) <= 1e-5 * fabs(phi[1][1] - 1.0));
    assert_true(fabs((double)g[0] - gamma[0]) <= 1e-5 * fabs(gamma[0]));
    assert_true(fabs((double)g[1] - gamma[1]) <= 1e-4 * fabs(gamma[1]));
}

static void test_zoh_model_has_the_static_gain_of_the_spring(void **state)
{
    (void)state;
    const fja_zoh2_t m = reference_model();
    /* P(1) = B(1) / A(1) = 1 / k, with A(1) = e1 + e2 */
    const double dc = (double)m.b_sum / ((double)m.e1 + (double)m.e2);
    assert_true(fabs(dc * K_REF - 1.0) <= 1e-4);
    assert_true(fabs((double)m.beta1 + (double)m.beta2 - 1.0) <= 1e-6);
    /* a ZOH of a relative-degree-two plant delays by about 1.5 samples */
    assert_true(m.delay_samples > 1.45f && m.delay_samples < 1.55f);
}

static void test_zoh_rejects_a_spring_resonance_beyond_the_tick(void **state)
{
    (void)state;
    fja_zoh2_t m = {0};
    m.b_sum = 42.0f;
    assert_int_equal(fja_zoh2_design(0.001f, 0.1f, 1.0e6f, 1e-3f, &m), FJA_ERR_RANGE);
    assert_int_equal(fja_zoh2_design(0.1f, 0.1f, 200.0f, NAN, &m), FJA_ERR_NONFINITE);
    assert_int_equal(fja_zoh2_design(-0.1f, 0.1f, 200.0f, 1e-3f, &m), FJA_ERR_RANGE);
    assert_true(m.b_sum == 42.0f); /* untouched */
}

static fja_zl_coef_t design_taps(const fja_zoh2_t *m, uint8_t order, uint8_t taps, float hz,
                                 float zeta, uint8_t extra, float extra_hz)
{
    fja_zl_coef_t c;
    assert_int_equal(fja_zl_design(m, order, taps, (float)FJA_TWO_PI * hz, zeta, extra,
                                   (float)FJA_TWO_PI * extra_hz, (float)T_REF, &c),
                     FJA_OK);
    return c;
}

static fja_zl_coef_t design(const fja_zoh2_t *m, uint8_t order, float hz, float zeta, uint8_t extra,
                            float extra_hz)
{
    return design_taps(m, order, 0u, hz, zeta, extra, extra_hz);
}

/* Run x through X; return the worst |X x - x| over the last samples. */
static double worst_tracking_error(const fja_zoh2_t *m, const fja_zl_coef_t *c, int order_of_input)
{
    fja_zl_state_t st;
    fja_zl_reset(&st, 0.0f);
    double worst = 0.0;
    for (int n = 0; n < 3000; ++n) {
        const double t = n * T_REF;
        const double x = (order_of_input == 1) ? 0.7 * t : 0.5 * t * t;
        fja_zl_step(c, &st, (float)x);
        const double y = (double)fja_zl_out(m, &st);
        if (n > 2000) {
            worst = fmax(worst, fabs(y - x));
        }
    }
    return worst;
}

static void test_zero_lag_filter_passes_a_ramp_without_lag(void **state)
{
    (void)state;
    const fja_zoh2_t m = reference_model();
    const fja_zl_coef_t c = design(&m, 2u, 40.0f, 1.0f, 2u, 150.0f);
    /* a plain low-pass of this corner would lag 0.7 rad/s by ~ 5e-3 rad;
     * float32 rounding of a 2 rad signal is ~ 2e-7 */
    assert_true(worst_tracking_error(&m, &c, 1) < 2e-6);
}

static void test_third_order_zero_lag_filter_passes_a_parabola(void **state)
{
    (void)state;
    const fja_zoh2_t m = reference_model();
    const fja_zl_coef_t c2 = design(&m, 2u, 40.0f, 1.5f, 0u, 100.0f);
    const fja_zl_coef_t c3 = design(&m, 3u, 40.0f, 1.5f, 0u, 100.0f);
    /* order 2 lags a parabola by a constant; order 3 does not */
    assert_true(worst_tracking_error(&m, &c2, 2) > 1e-5);
    assert_true(worst_tracking_error(&m, &c3, 2) < 4e-6);
}

static double sum_sq(const fja_zl_coef_t *c)
{
    double s = 0.0;
    for (int j = 0; j < FJA_ZL_MAX_TAPS; ++j) {
        s += (double)c->c[j] * (double)c->c[j];
    }
    return s;
}

static void test_longer_numerators_keep_the_zero_lag_with_smaller_taps(void **state)
{
    (void)state;
    const fja_zoh2_t m = reference_model();
    /* taps = order is the unique solution the default (0) gives */
    const fja_zl_coef_t c3 = design(&m, 3u, 60.0f, 1.0f, 2u, 200.0f);
    const fja_zl_coef_t c3e = design_taps(&m, 3u, 3u, 60.0f, 1.0f, 2u, 200.0f);
    assert_int_equal(c3.n_taps, 3u);
    assert_memory_equal(c3.c, c3e.c, sizeof c3.c);
    double prev = sum_sq(&c3);
    for (uint8_t taps = 4u; taps <= FJA_ZL_MAX_TAPS; ++taps) {
        const fja_zl_coef_t c = design_taps(&m, 3u, taps, 60.0f, 1.0f, 2u, 200.0f);
        assert_int_equal(c.n_taps, taps);
        for (int j = taps; j < FJA_ZL_MAX_TAPS; ++j) {
            assert_true(c.c[j] == 0.0f);
        }
        /* least squares over a growing set: the norm can only fall (it
         * falls a lot: the lead is no longer crowded into three taps) */
        const double ss = sum_sq(&c);
        assert_true(ss < prev);
        prev = ss;
        /* and the zero of order 3 is still there */
        assert_true(worst_tracking_error(&m, &c, 2) < 4e-6);
    }
    assert_true(prev < 0.05 * sum_sq(&c3));
    const fja_zl_coef_t c2 = design_taps(&m, 2u, FJA_ZL_MAX_TAPS, 90.0f, 1.0f, 2u, 200.0f);
    assert_true(worst_tracking_error(&m, &c2, 1) < 2e-6);
}

static void test_nominal_inverse_drives_the_model_onto_the_filtered_reference(void **state)
{
    (void)state;
    /* X P^-1 fed to the ZOH model P must give back X: tau = A G x / B(1),
     * and A theta = B tau  with theta the filter's own output. */
    const fja_zoh2_t m = reference_model();
    const fja_zl_coef_t c = design(&m, 2u, 60.0f, 2.0f, 2u, 200.0f);
    fja_zl_state_t st;
    fja_zl_reset(&st, 0.0f);
    double th[3] = {0.0, 0.0, 0.0}; /* model output theta[n], [n-1], [n-2] */
    double tau[3] = {0.0, 0.0, 0.0};
    const double a1 = (double)m.e1 - 2.0, a2 = (double)m.e2 + 1.0;
    double worst = 0.0;
    for (int n = 0; n < 2000; ++n) {
        const double x = 0.05 * sin(FJA_TWO_PI * 3.0 * n * T_REF) + 0.01 * (n > 500);
        fja_zl_step(&c, &st, (float)x);
        /* model: theta[n] = -a1 theta[n-1] - a2 theta[n-2] + b1 tau[n-1] + b2 tau[n-2] */
        const double th_n =
            -a1 * th[0] - a2 * th[1] + (double)m.b1 * tau[0] + (double)m.b2 * tau[1];
        th[2] = th[1];
        th[1] = th[0];
        th[0] = th_n;
        tau[2] = tau[1];
        tau[1] = tau[0];
        tau[0] = (double)fja_zl_out_inverse(&m, &st);
        worst = fmax(worst, fabs(th_n - (double)fja_zl_out(&m, &st)));
    }
    assert_true(worst < 2e-6);
}

static void test_reset_starts_the_filter_in_steady_state(void **state)
{
    (void)state;
    const fja_zoh2_t m = reference_model();
    const fja_zl_coef_t c = design(&m, 2u, 40.0f, 1.0f, 2u, 150.0f);
    fja_zl_state_t st;
    fja_zl_reset(&st, 1.25f);
    for (int n = 0; n < 50; ++n) {
        fja_zl_step(&c, &st, 1.25f);
        assert_float_equal(fja_zl_out(&m, &st), 1.25f, 1e-6f);
        /* the nominal inverse of a constant angle is the spring torque k x */
        assert_float_equal(fja_zl_out_inverse(&m, &st), (float)(K_REF * 1.25), 0.05f);
    }
}

static void test_frequency_response_matches_the_time_domain(void **state)
{
    (void)state;
    const fja_zoh2_t m = reference_model();
    const fja_zl_coef_t c = design(&m, 2u, 60.0f, 2.0f, 2u, 200.0f);
    const double freqs[] = {1.0, 8.0, 40.0, 125.0};
    for (size_t i = 0; i < sizeof freqs / sizeof freqs[0]; ++i) {
        fja_zl_state_t st;
        fja_zl_reset(&st, 0.0f);
        double sr = 0.0, si = 0.0;
        const int settle = 1000, len = 1000; /* whole periods of every f above */
        for (int n = 0; n < settle + len; ++n) {
            const double ph = FJA_TWO_PI * freqs[i] * n * T_REF;
            fja_zl_step(&c, &st, (float)sin(ph));
            if (n >= settle) {
                const double y = (double)fja_zl_out(&m, &st);
                sr += y * sin(ph);
                si += y * cos(ph);
            }
        }
        float re, im;
        fja_zl_response(&m, &c, (float)freqs[i], (float)T_REF, &re, &im);
        assert_true(fabs(2.0 * sr / len - (double)re) < 1e-3);
        assert_true(fabs(2.0 * si / len - (double)im) < 1e-3);
    }
}

/* One filter's rows of the design tool's CSV (filter,f_hz,re,im). */
static size_t load_reference(const char *filter, double f[], double re[], double im[], size_t max)
{
    const char *path = getenv("FJA_FILTER_REFERENCE");
    assert_non_null(path); /* set by tests/unit/control.cmake */
    FILE *in = fopen(path, "r");
    assert_non_null(in);
    char line[256];
    size_t n = 0;
    while (fgets(line, sizeof line, in) != NULL) {
        char name[32];
        double a, b, c;
        if (sscanf(line, "%31[^,],%lf,%lf,%lf", name, &a, &b, &c) == 4 &&
            strcmp(name, filter) == 0 && n < max) {
            f[n] = a;
            re[n] = b;
            im[n] = c;
            ++n;
        }
    }
    (void)fclose(in);
    return n;
}

static void test_filters_match_the_design_tool_reference_responses(void **state)
{
    (void)state;
    fja_ctrl_cfg_t cfg;
    fja_ctrl_cfg_default(&cfg);
    fja_design_t d;
    assert_int_equal(fja_design_solve(&cfg.design, &d), FJA_OK);
    const struct {
        const char *name;
        const fja_zl_coef_t *coef;
    } filters[] = {{"pr", &d.pr}, {"ph", &d.ph}, {"q", &d.q}};
    for (size_t k = 0; k < sizeof filters / sizeof filters[0]; ++k) {
        double f[256], re[256], im[256];
        const size_t n = load_reference(filters[k].name, f, re, im, 256);
        assert_true(n >= 50); /* the tool gives 0 to 500 Hz */
        for (size_t i = 0; i < n; ++i) {
            float dr, di;
            fja_zl_response(&d.plant, filters[k].coef, (float)f[i], cfg.design.period_s, &dr, &di);
            const double err = hypot((double)dr - re[i], (double)di - im[i]);
            if (err > 1e-3) {
                print_error("%s at %g Hz: device %g%+gj, tool %g%+gj\n", filters[k].name, f[i],
                            (double)dr, (double)di, re[i], im[i]);
            }
            assert_true(err <= 1e-3);
        }
    }
}

static void test_zero_lag_design_rejects_bad_arguments(void **state)
{
    (void)state;
    const fja_zoh2_t m = reference_model();
    fja_zl_coef_t c;
    c.n_poles = 9u;
    assert_int_equal(fja_zl_design(&m, 1u, 0u, 100.0f, 1.0f, 0u, 1.0f, 1e-3f, &c), FJA_ERR_RANGE);
    assert_int_equal(fja_zl_design(&m, 2u, 0u, 100.0f, 0.7f, 0u, 1.0f, 1e-3f, &c), FJA_ERR_RANGE);
    assert_int_equal(fja_zl_design(&m, 2u, 0u, 100.0f, 1.0f, 3u, 1000.0f, 1e-3f, &c),
                     FJA_ERR_RANGE);
    assert_int_equal(fja_zl_design(&m, 2u, 0u, 100.0f, 1.0f, 1u, -5.0f, 1e-3f, &c), FJA_ERR_RANGE);
    assert_int_equal(fja_zl_design(&m, 2u, 0u, NAN, 1.0f, 0u, 1.0f, 1e-3f, &c), FJA_ERR_NONFINITE);
    assert_int_equal(fja_zl_design(NULL, 2u, 0u, 100.0f, 1.0f, 0u, 1.0f, 1e-3f, &c), FJA_ERR_NULL);
    assert_int_equal(fja_zl_design(&m, 3u, 2u, 100.0f, 1.0f, 0u, 1.0f, 1e-3f, &c), FJA_ERR_RANGE);
    assert_int_equal(fja_zl_design(&m, 2u, FJA_ZL_MAX_TAPS + 1u, 100.0f, 1.0f, 0u, 1.0f, 1e-3f, &c),
                     FJA_ERR_RANGE);
    assert_int_equal(c.n_poles, 9u);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_zoh_model_matches_the_exact_matrix_exponential),
        cmocka_unit_test(test_zoh_model_has_the_static_gain_of_the_spring),
        cmocka_unit_test(test_zoh_rejects_a_spring_resonance_beyond_the_tick),
        cmocka_unit_test(test_zero_lag_filter_passes_a_ramp_without_lag),
        cmocka_unit_test(test_third_order_zero_lag_filter_passes_a_parabola),
        cmocka_unit_test(test_longer_numerators_keep_the_zero_lag_with_smaller_taps),
        cmocka_unit_test(test_nominal_inverse_drives_the_model_onto_the_filtered_reference),
        cmocka_unit_test(test_reset_starts_the_filter_in_steady_state),
        cmocka_unit_test(test_frequency_response_matches_the_time_domain),
        cmocka_unit_test(test_filters_match_the_design_tool_reference_responses),
        cmocka_unit_test(test_zero_lag_design_rejects_bad_arguments),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
