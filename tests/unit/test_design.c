// SPDX-License-Identifier: Apache-2.0
/*
 * test_design.c - LQ-optimal PD gains (9)-(12) and the design entry point.
 *
 * The device's closed form is checked against the Riccati residual and
 * against an independent solution (Newton-Kleinman iteration in double,
 * written here from the equations, not from the device code).
 */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "fja_ctrl.h"
#include "fja_defaults.h"
#include "fja_design.h"

#define I_REF 0.134
#define C_REF 0.1414
#define K_REF 200.0
#define R_REF 1.0e-7

/* Solve A'X + X A + Q = 0 for symmetric 2x2 X (Q symmetric). */
static void lyap2(const double a[2][2], const double q[2][2], double x[2][2])
{
    /* unknowns x11, x12, x22; the three distinct equations */
    double m[3][4] = {
        {2.0 * a[0][0], 2.0 * a[1][0], 0.0, -q[0][0]},
        {a[0][1], a[0][0] + a[1][1], a[1][0], -q[0][1]},
        {0.0, 2.0 * a[0][1], 2.0 * a[1][1], -q[1][1]},
    };
    for (int i = 0; i < 3; ++i) {
        int piv = i;
        for (int r = i + 1; r < 3; ++r) {
            if (fabs(m[r][i]) > fabs(m[piv][i])) {
                piv = r;
            }
        }
        for (int c = 0; c < 4; ++c) {
            const double t = m[i][c];
            m[i][c] = m[piv][c];
            m[piv][c] = t;
        }
        for (int r = 0; r < 3; ++r) {
            if (r != i) {
                const double f = m[r][i] / m[i][i];
                for (int c = 0; c < 4; ++c) {
                    m[r][c] -= f * m[i][c];
                }
            }
        }
    }
    x[0][0] = m[0][3] / m[0][0];
    x[0][1] = x[1][0] = m[1][3] / m[1][1];
    x[1][1] = m[2][3] / m[2][2];
}

/* Newton-Kleinman: K_{j+1} = R^-1 B' X_j, X_j solves the Lyapunov equation
 * of A - B K_j with Q + K_j' R K_j.  A is stable, so K_0 = 0 is stabilising.
 * out_c selects the penalised output: {0, 1} angle, {1, 0} velocity. */
static void kleinman(double inertia, double damping, double stiffness, double r,
                     const double out_c[2], double k_out[2])
{
    const double a[2][2] = {{-damping / inertia, -stiffness / inertia}, {1.0, 0.0}};
    const double b[2] = {1.0 / inertia, 0.0};
    double k[2] = {0.0, 0.0};
    for (int it = 0; it < 60; ++it) {
        double acl[2][2], q[2][2], x[2][2];
        for (int i = 0; i < 2; ++i) {
            for (int j = 0; j < 2; ++j) {
                acl[i][j] = a[i][j] - b[i] * k[j];
                q[i][j] = out_c[i] * out_c[j] + k[i] * r * k[j];
            }
        }
        lyap2(acl, q, x);
        k[0] = (b[0] * x[0][0] + b[1] * x[1][0]) / r;
        k[1] = (b[0] * x[0][1] + b[1] * x[1][1]) / r;
    }
    k_out[0] = k[0];
    k_out[1] = k[1];
}

static void test_lq_gains_hold_a_position(void **state)
{
    (void)state;
    float kp, kd;
    assert_int_equal(
        fja_lq_pd_gains((float)I_REF, (float)C_REF, (float)K_REF, (float)R_REF, &kp, &kd, NULL),
        FJA_OK);
    assert_true(kp > 0.0f);
    assert_true(kd > 0.0f);
}

static void test_lq_gains_agree_with_independent_kleinman_solution(void **state)
{
    (void)state;
    const double r_values[] = {1e-4, 1e-6, 1e-7, 1e-8};
    for (size_t i = 0; i < sizeof r_values / sizeof r_values[0]; ++i) {
        float kp, kd;
        assert_int_equal(fja_lq_pd_gains((float)I_REF, (float)C_REF, (float)K_REF,
                                         (float)r_values[i], &kp, &kd, NULL),
                         FJA_OK);
        double k_ref[2];
        const double angle[2] = {0.0, 1.0};
        kleinman(I_REF, C_REF, K_REF, r_values[i], angle, k_ref);
        assert_true(fabs((double)kd - k_ref[0]) <= 1e-4 * fabs(k_ref[0]));
        assert_true(fabs((double)kp - k_ref[1]) <= 1e-4 * fabs(k_ref[1]));
    }
}

static void test_lq_solution_satisfies_the_riccati_equation(void **state)
{
    (void)state;
    float kp, kd, pf[3];
    assert_int_equal(
        fja_lq_pd_gains((float)I_REF, (float)C_REF, (float)K_REF, (float)R_REF, &kp, &kd, pf),
        FJA_OK);
    const double p[2][2] = {{pf[0], pf[1]}, {pf[1], pf[2]}};
    const double a[2][2] = {{-C_REF / I_REF, -K_REF / I_REF}, {1.0, 0.0}};
    const double b[2] = {1.0 / I_REF, 0.0};
    const double cc[2][2] = {{0.0, 0.0}, {0.0, 1.0}};
    double scale = 0.0, worst = 0.0;
    for (int i = 0; i < 2; ++i) {
        for (int j = 0; j < 2; ++j) {
            double atp = 0.0, pa = 0.0;
            for (int m = 0; m < 2; ++m) {
                atp += a[m][i] * p[m][j];
                pa += p[i][m] * a[m][j];
            }
            const double pb_i = p[i][0] * b[0] + p[i][1] * b[1];
            const double pb_j = p[j][0] * b[0] + p[j][1] * b[1];
            const double pbbp = pb_i * pb_j / R_REF;
            const double res = atp + pa - pbbp + cc[i][j];
            scale = fmax(scale, fmax(fabs(atp), fabs(pbbp)));
            worst = fmax(worst, fabs(res));
        }
    }
    assert_true(worst <= 1e-4 * scale);
    /* positive definite */
    assert_true(p[0][0] > 0.0);
    assert_true(p[0][0] * p[1][1] - p[0][1] * p[0][1] > 0.0);
}

static void test_penalising_velocity_only_would_give_zero_kp(void **state)
{
    (void)state;
    /* The other reading of (9)-(10): C = [1 0].  The independent solver
     * gives K_P = 0, a controller that cannot hold a position, which is why
     * the device penalises the angle. */
    double k_ref[2];
    const double velocity[2] = {1.0, 0.0};
    kleinman(I_REF, C_REF, K_REF, R_REF, velocity, k_ref);
    assert_true(fabs(k_ref[1]) < 1e-6 * fabs(k_ref[0]));
    assert_true(k_ref[0] > 0.0);
}

static void test_lq_rejects_bad_parameters(void **state)
{
    (void)state;
    float kp = 1.0f, kd = 1.0f;
    assert_int_equal(fja_lq_pd_gains(0.0f, 0.1f, 200.0f, 1e-7f, &kp, &kd, NULL), FJA_ERR_RANGE);
    assert_int_equal(fja_lq_pd_gains(0.1f, -0.1f, 200.0f, 1e-7f, &kp, &kd, NULL), FJA_ERR_RANGE);
    assert_int_equal(fja_lq_pd_gains(0.1f, 0.1f, 200.0f, 0.0f, &kp, &kd, NULL), FJA_ERR_RANGE);
    assert_int_equal(fja_lq_pd_gains(0.1f, 0.1f, NAN, 1e-7f, &kp, &kd, NULL), FJA_ERR_NONFINITE);
    assert_int_equal(fja_lq_pd_gains(0.1f, 0.1f, 200.0f, 1e-7f, NULL, &kd, NULL), FJA_ERR_NULL);
    assert_true(kp == 1.0f && kd == 1.0f); /* untouched on error */
}

static void test_design_solves_the_reference_actuator(void **state)
{
    (void)state;
    fja_ctrl_cfg_t cfg;
    fja_ctrl_cfg_default(&cfg);
    fja_design_t d;
    assert_int_equal(fja_design_solve(&cfg.design, &d), FJA_OK);
    /* closed loop I s^2 + (C + K_D) s + (k + K_P): natural frequency from R */
    const double wn2 = (K_REF + (double)d.kp_nm_rad) / I_REF;
    const double beta =
        sqrt(pow(K_REF / I_REF, 2.0) + 1.0 / ((double)cfg.design.lq_r * I_REF * I_REF));
    assert_true(fabs(wn2 - beta) <= 1e-4 * beta);
}

/* No lag declared: the lag term is off and zero; the reference actuator's
 * 0.2 ms (the default): a = exp(-5), and at low frequency the term is a
 * delay of tau, T (nu1 + nu2) / (1 - a) (the design tool checks the whole
 * numerator). */
static void test_design_current_lag_term(void **state)
{
    (void)state;
    fja_ctrl_cfg_t base;
    fja_ctrl_cfg_default(&base);
    assert_true(base.design.current_tau_s == 0.2e-3f);
    fja_design_cfg_t c = base.design;
    c.current_tau_s = 0.0f;
    fja_design_t d;
    assert_int_equal(fja_design_solve(&c, &d), FJA_OK);
    assert_true(d.lag.on == 0u && d.lag.a == 0.0f && d.lag.nu1 == 0.0f && d.lag.nu2 == 0.0f);
    c.current_tau_s = 0.2e-3f;
    assert_int_equal(fja_design_solve(&c, &d), FJA_OK);
    assert_true(d.lag.on == 1u);
    assert_true(fabsf(d.lag.a - expf(-5.0f)) < 1e-7f);
    const float tau_eq = c.period_s * (d.lag.nu1 + d.lag.nu2) / (1.0f - d.lag.a);
    assert_true(fabsf(tau_eq - 0.2e-3f) < 1e-3f * 0.2e-3f);
}

static void test_design_rejects_each_bad_field(void **state)
{
    (void)state;
    fja_ctrl_cfg_t base;
    fja_ctrl_cfg_default(&base);
    fja_design_t d;
    fja_design_cfg_t c = base.design;
    c.period_s = 0.0f;
    assert_int_equal(fja_design_solve(&c, &d), FJA_ERR_RANGE);
    c = base.design;
    c.q_hz = INFINITY;
    assert_int_equal(fja_design_solve(&c, &d), FJA_ERR_NONFINITE);
    c = base.design;
    c.pr_zeta = 0.5f;
    assert_int_equal(fja_design_solve(&c, &d), FJA_ERR_RANGE);
    c = base.design;
    c.ph_hz = 400.0f; /* above a third of Nyquist */
    assert_int_equal(fja_design_solve(&c, &d), FJA_ERR_RANGE);
    c = base.design;
    c.q_order = 4u;
    assert_int_equal(fja_design_solve(&c, &d), FJA_ERR_RANGE);
    c = base.design;
    c.stiffness_nm_rad = 1.0e6f; /* spring resonance beyond the tick */
    assert_int_equal(fja_design_solve(&c, &d), FJA_ERR_RANGE);
    c = base.design;
    c.delay_ticks = FJA_DESIGN_MAX_DELAY + 1u;
    assert_int_equal(fja_design_solve(&c, &d), FJA_ERR_RANGE);
    c.delay_ticks = FJA_DESIGN_MAX_DELAY;
    assert_int_equal(fja_design_solve(&c, &d), FJA_OK);
    /* the declared current-loop time constant: finite, 0 .. the bound */
    c = base.design;
    c.current_tau_s = NAN;
    assert_int_equal(fja_design_solve(&c, &d), FJA_ERR_NONFINITE);
    c.current_tau_s = INFINITY;
    assert_int_equal(fja_design_solve(&c, &d), FJA_ERR_NONFINITE);
    c.current_tau_s = -1e-6f;
    assert_int_equal(fja_design_solve(&c, &d), FJA_ERR_RANGE);
    c.current_tau_s = FJA_DESIGN_MAX_CURRENT_TAU_S * 1.001f;
    assert_int_equal(fja_design_solve(&c, &d), FJA_ERR_RANGE);
    c.current_tau_s = FJA_DESIGN_MAX_CURRENT_TAU_S;
    assert_int_equal(fja_design_solve(&c, &d), FJA_OK);
    assert_true(d.lag.on == 1u && d.lag.a > 0.9f && d.lag.a < 0.91f); /* exp(-0.1) */
    /* an over-damped nominal model whose real pole the lag's nearly meets */
    c.damping_nms_rad = 15.0f;
    c.current_tau_s = 5e-3f; /* det(I + tau A) = 1 + tau (tau k - C) / I = 0.48 */
    assert_int_equal(fja_design_solve(&c, &d), FJA_ERR_DESIGN);
    c.current_tau_s = 0.2e-3f;
    assert_int_equal(fja_design_solve(&c, &d), FJA_OK);
    assert_int_equal(fja_design_solve(NULL, &d), FJA_ERR_NULL);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_lq_gains_hold_a_position),
        cmocka_unit_test(test_lq_gains_agree_with_independent_kleinman_solution),
        cmocka_unit_test(test_lq_solution_satisfies_the_riccati_equation),
        cmocka_unit_test(test_penalising_velocity_only_would_give_zero_kp),
        cmocka_unit_test(test_lq_rejects_bad_parameters),
        cmocka_unit_test(test_design_solves_the_reference_actuator),
        cmocka_unit_test(test_design_rejects_each_bad_field),
        cmocka_unit_test(test_design_current_lag_term),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
