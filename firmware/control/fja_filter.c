// SPDX-License-Identifier: Apache-2.0
/*
 * fja_filter.c - ZOH model of the nominal plant and the zero-lag low-pass
 * (see fja_filter.h for the algorithm).
 */
#include "fja_filter.h"

#include <math.h>
#include <stddef.h>

#include "fja_err.h"
#include "fja_math.h"

/* Terms of the Taylor series of e^{AT}; with ||A|| T <= 0.5 (balanced) the
 * 13th term is below 1e-13 of the first, far under float32 resolution. */
#define ZOH_SERIES_TERMS 12

_Static_assert(FJA_ZL_H_TAPS >= FJA_ZL_MAX_POLES && FJA_ZL_H_TAPS == FJA_ZL_MAX_TAPS - 1,
               "H holds (N - D)/(1 - z^-1) for the longest numerator and denominator");

void fja_zoh2_phi_gamma(float inertia, float damping, float stiffness, float period_s, float phi[4],
                        float gamma[2])
{
    /* A = [-C/I  -k/I; 1 0], B = [1/I; 0].  term_j = (A T)^j / j! and
     * Gamma = sum_j term_j T / (j + 1) B; Phi - I is accumulated apart from
     * the identity so that its small entries keep their precision. */
    const float a11 = -damping / inertia * period_s;
    const float a12 = -stiffness / inertia * period_s;
    const float a21 = period_s;
    float t11 = 1.0f, t12 = 0.0f, t21 = 0.0f, t22 = 1.0f; /* term_j */
    float m11 = 0.0f, m12 = 0.0f, m21 = 0.0f, m22 = 0.0f; /* Phi - I */
    float g1 = period_s / inertia, g2 = 0.0f;             /* j = 0 term of Gamma */

    for (int j = 1; j <= ZOH_SERIES_TERMS; ++j) {
        const float inv_j = 1.0f / (float)j;
        /* term_j = term_{j-1} (A T) / j */
        const float n11 = (t11 * a11 + t12 * a21) * inv_j;
        const float n12 = (t11 * a12) * inv_j;
        const float n21 = (t21 * a11 + t22 * a21) * inv_j;
        const float n22 = (t21 * a12) * inv_j;
        t11 = n11;
        t12 = n12;
        t21 = n21;
        t22 = n22;
        m11 += t11;
        m12 += t12;
        m21 += t21;
        m22 += t22;
        /* Gamma += term_j T/(j+1) B, B = [1/I; 0] picks the first column */
        const float w = period_s / ((float)(j + 1) * inertia);
        g1 += t11 * w;
        g2 += t21 * w;
    }
    phi[0] = m11; /* returned as Phi - I: see header of fja_zoh2_design */
    phi[1] = m12;
    phi[2] = m21;
    phi[3] = m22;
    gamma[0] = g1;
    gamma[1] = g2;
}

int fja_zoh2_design(float inertia, float damping, float stiffness, float period_s, fja_zoh2_t *m)
{
    if (m == NULL) {
        return FJA_ERR_NULL;
    }
    if (!isfinite(inertia) || !isfinite(damping) || !isfinite(stiffness) || !isfinite(period_s)) {
        return FJA_ERR_NONFINITE;
    }
    if (!(inertia > 0.0f) || damping < 0.0f || stiffness < 0.0f || !(period_s > 0.0f)) {
        return FJA_ERR_RANGE;
    }
    if (damping / inertia * period_s > 0.5f || sqrtf(stiffness / inertia) * period_s > 0.5f) {
        return FJA_ERR_RANGE;
    }
    float pm[4], g[2];
    fja_zoh2_phi_gamma(inertia, damping, stiffness, period_s, pm, g);
    const float tr = pm[0] + pm[3];
    const float det = pm[0] * pm[3] - pm[1] * pm[2];
    fja_zoh2_t r;
    r.e1 = -tr;
    r.e2 = tr + det;
    r.b1 = g[1];
    r.b2 = pm[2] * g[0] - (1.0f + pm[0]) * g[1];
    r.b_sum = r.b1 + r.b2;
    if (!(r.b_sum > 0.0f)) {
        return FJA_ERR_RANGE;
    }
    r.beta1 = r.b1 / r.b_sum;
    r.beta2 = r.b2 / r.b_sum;
    r.delay_samples = r.beta1 + 2.0f * r.beta2;
    r.delay_var = r.beta1 + 4.0f * r.beta2 - r.delay_samples * r.delay_samples;
    *m = r;
    return FJA_OK;
}

int fja_zl_design(const fja_zoh2_t *m, uint8_t order, uint8_t n_taps, float w0_rad_s, float zeta,
                  uint8_t n_extra, float w_extra_rad_s, float period_s, fja_zl_coef_t *c)
{
    if (m == NULL || c == NULL) {
        return FJA_ERR_NULL;
    }
    if (!isfinite(w0_rad_s) || !isfinite(zeta) || !isfinite(period_s) || !isfinite(w_extra_rad_s)) {
        return FJA_ERR_NONFINITE;
    }
    if (n_taps == 0u) {
        n_taps = order;
    }
    if (n_extra > FJA_ZL_MAX_POLES - 2 || !(period_s > 0.0f) || zeta < 1.0f ||
        (order != 2u && order != 3u) || n_taps < order || n_taps > FJA_ZL_MAX_TAPS) {
        return FJA_ERR_RANGE;
    }
    float w[FJA_ZL_MAX_POLES];
    const float r = sqrtf(zeta * zeta - 1.0f);
    w[0] = w0_rad_s * (zeta + r);
    w[1] = w0_rad_s / (zeta + r); /* w0 (zeta - r) without the cancellation */
    for (uint8_t i = 0; i < n_extra; ++i) {
        w[2 + i] = w_extra_rad_s;
    }
    const uint8_t n = (uint8_t)(2u + n_extra);
    fja_zl_coef_t res = {0};
    res.n_poles = n;
    res.den[0] = 1.0f;
    float dc = 1.0f;       /* D(1) = prod (1 - p_i) */
    float mean_den = 0.0f; /* DC group delay of 1/D: sum p_i / (1 - p_i) */
    float var_den = 0.0f;  /* and its variance: sum p_i / (1 - p_i)^2 */
    for (uint8_t i = 0; i < n; ++i) {
        if (!(w[i] > 0.0f) || w[i] * period_s > 3.0f) {
            return FJA_ERR_RANGE;
        }
        const float one_minus_p = -expm1f(-w[i] * period_s);
        const float p = 1.0f - one_minus_p;
        res.p[i] = p;
        dc *= one_minus_p;
        mean_den += p / one_minus_p;
        var_den += p / (one_minus_p * one_minus_p);
        /* den *= (1 - p z^-1) */
        for (uint8_t j = (uint8_t)(i + 1u); j > 0u; --j) {
            res.den[j] -= p * res.den[j - 1u];
        }
    }
    /* Numerator as a signed distribution w = c / D(1) over taps 0 .. M-1
     * (sum 1) whose mean (and variance, for order 3) cancel those of B/B(1)
     * and of 1/D.  Least sum w_j^2 under those two or three constraints is
     * w = sum_a r_a P_a / |P_a|^2 in the discrete orthogonal polynomials
     * P0 = 1, P1 = j - mu, P2 = (j - mu)^2 - s2 of the taps (mu, s2 their
     * mean and variance), r_a the constraint each imposes; with M = order
     * this is the unique solution. */
    res.order = order;
    res.n_taps = n_taps;
    const float mean = -(m->delay_samples + mean_den);
    const float nt = (float)n_taps;
    const float mu = 0.5f * (nt - 1.0f);
    const float s2 = (nt * nt - 1.0f) / 12.0f;
    const float r1 = (mean - mu) / (nt * s2);
    float r2 = 0.0f;
    if (order == 3u) {
        /* E_w[(j - mu)^2] - s2, from the variance the numerator must carry */
        const float var = -(m->delay_var + var_den);
        const float m4 = (nt * nt - 1.0f) * (3.0f * nt * nt - 7.0f) / 240.0f;
        r2 = (var + (mean - mu) * (mean - mu) - s2) / (nt * (m4 - s2 * s2));
    }
    float sum_rest = 0.0f;
    for (uint8_t j = 1; j < n_taps; ++j) {
        const float d = (float)j - mu;
        res.c[j] = dc * (1.0f / nt + r1 * d + r2 * (d * d - s2));
        sum_rest += res.c[j];
    }
    res.c[0] = dc - sum_rest; /* G(1) = 1 exactly */
    /* H = (G - 1) / (1 - z^-1) = h(z) / D(z): divide N - D by (1 - z^-1);
     * the remainder is zero because N(1) = D(1). */
    float q = 0.0f;
    for (uint8_t j = 0; j < FJA_ZL_H_TAPS; ++j) {
        q += res.c[j] - res.den[j]; /* FJA_ZL_H_TAPS < FJA_ZL_MAX_TAPS */
        res.h[j] = q;
    }
    res.n_h = (uint8_t)((n_taps - 1u > n) ? n_taps - 1u : n);
    *c = res;
    return FJA_OK;
}

void fja_zl_response(const fja_zoh2_t *m, const fja_zl_coef_t *c, float f_hz, float period_s,
                     float *re, float *im)
{
    /* X(z) = (beta1 z^-1 + beta2 z^-2) C(z^-1) / D(z^-1) */
    const float wt = FJA_TWO_PI_F * f_hz * period_s;
    float nr = 0.0f, ni = 0.0f, dr = 0.0f, di = 0.0f;
    for (int j = 1; j <= FJA_ZL_MAX_TAPS + 1; ++j) {
        const float cj1 = (j - 1 < FJA_ZL_MAX_TAPS) ? c->c[j - 1] : 0.0f;
        const float cj2 = (j >= 2) ? c->c[j - 2] : 0.0f;
        const float num = m->beta1 * cj1 + m->beta2 * cj2;
        nr += num * cosf((float)j * wt);
        ni -= num * sinf((float)j * wt);
    }
    for (int j = 0; j <= FJA_ZL_H_TAPS; ++j) {
        dr += c->den[j] * cosf((float)j * wt);
        di -= c->den[j] * sinf((float)j * wt);
    }
    const float dd = dr * dr + di * di;
    *re = (nr * dr + ni * di) / dd;
    *im = (ni * dr - nr * di) / dd;
}
