// SPDX-License-Identifier: Apache-2.0
/*
 * fja_filter.h - the discrete filters of the controller.
 *
 * 1. fja_zoh2: the exact zero-order-hold model of the nominal plant (8)
 *        P_n(s) = 1 / (I s^2 + C s + k)
 *    at period T, as
 *        P_n(z) = B(z) / A(z),  A(z) = 1 + a1 z^-1 + a2 z^-2,
 *                               B(z) = b1 z^-1 + b2 z^-2.
 *    A is stored as  A(z) = (1 - z^-1)^2 + e1 z^-1 + e2 z^-2  (e1 = a1 + 2,
 *    e2 = a2 - 1, both small) so that A applied to an angle does not cancel
 *    large numbers in float32.  Phi = e^{AT} and Gamma are summed as a fixed
 *    12-term Taylor series, which needs ||A|| T <= 0.5 (checked).
 *
 * 2. fja_zl (zero-lag low-pass): the filter
 *        X(z) = [B(z)/B(1)] G(z),   G(z) = (c0 + c1 z^-1 + ... + c_{M-1} z^-(M-1))
 *                                          / prod_i (1 - p_i z^-1)
 *    whose numerator is chosen so that 1 - X(z) has a zero of order 2
 *    (X(1) = 1, X'(1) = 0: a ramp passes with no lag) or 3 (a parabola
 *    passes too) at z = 1.  Seen as a signed distribution, the impulse
 *    response of X must then have mean 0 (and variance 0): the cumulants of
 *    the factors add, so c is solved in closed form from those of B(z)/B(1)
 *    (mean beta1 + 2 beta2) and of each pole (mean p/(1-p), variance
 *    p/(1-p)^2).  With M = order taps the solution is unique; with more taps
 *    (up to FJA_ZL_MAX_TAPS) it is the one of least sum c_j^2.  The lead the
 *    numerator must supply (the poles' and the ZOH's delay, 3-5 samples) is
 *    then spread over M taps instead of crowded into two or three, which
 *    cuts the large alternating coefficients that make an order-3 filter
 *    amplify encoder quantisation; the price is more overshoot of |X| above
 *    the corner.
 *    Both the reference model P_R (18) and the DOB's Q (16)-(17) have this
 *    form; carrying B(z) as a factor means P_n^-1 is never inverted through
 *    the ZOH zero near z = -1 and Q P_n^-1 is causal:
 *        X P_n^-1 = A(z) G(z) / B(1).
 *    G is run in increment form  g = x + H(z) (x - x[-1]),
 *    H = (G - 1) / (1 - z^-1),  so a large angle never enters a recursion.
 *    Poles p_i = exp(-w_i T) from continuous poles s = -w_i: a real pair
 *    w = w0 (zeta +- sqrt(zeta^2 - 1)) (zeta >= 1), plus n_extra poles at
 *    w_extra that give the roll-off (so the nominal inverse X P_n^-1 does not
 *    amplify encoder quantisation up to Nyquist).  The continuous analogue is
 *    (a s + 1) / ((s^2/w0^2 + 2 zeta s/w0 + 1)(s/w_extra + 1)^n_extra), with
 *    a chosen to remove the DC lag.
 *
 * State is owned by the caller; the step functions never fail, never block
 * and cost a fixed handful of multiply-adds.  They are inline functions of
 * this header, because the controller calls them ten times a tick and a
 * call costs about as much as their body.
 */
#ifndef FJA_FILTER_H
#define FJA_FILTER_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/** Exact ZOH model of 1 / (I s^2 + C s + k). */
typedef struct {
    float e1, e2;        /**< A(z) = (1 - z^-1)^2 + e1 z^-1 + e2 z^-2 */
    float b1, b2;        /**< B(z) = b1 z^-1 + b2 z^-2 */
    float b_sum;         /**< B(1) = b1 + b2 */
    float beta1, beta2;  /**< b1 / B(1), b2 / B(1) (sum to 1) */
    float delay_samples; /**< DC group delay of B(z)/B(1): beta1 + 2 beta2 */
    float delay_var;     /**< its variance: beta1 + 4 beta2 - delay_samples^2 */
} fja_zoh2_t;

/**
 * Discretise.  inertia > 0, damping >= 0, stiffness >= 0, period > 0,
 * C/I * T <= 0.5 and sqrt(k/I) * T <= 0.5 (the exponential's series
 * converges in these; T alone enters each entry of it linearly); m
 * untouched on error (the codes: fja_err.h).
 * @retval FJA_OK m written
 * @retval FJA_ERR_NULL m is NULL
 * @retval FJA_ERR_NONFINITE an input is NaN or infinite
 * @retval FJA_ERR_RANGE an input outside its range, or B(1) <= 0
 */
int fja_zoh2_design(float inertia, float damping, float stiffness, float period_s, fja_zoh2_t *m);

/**
 * The state-space ZOH model of x = [theta_dot, theta]: writes Phi - I
 * (row-major 2x2; the identity is left out to keep the small entries exact)
 * and Gamma (2x1).  For cross-checks against an independent discretisation.
 */
void fja_zoh2_phi_gamma(float inertia, float damping, float stiffness, float period_s, float phi[4],
                        float gamma[2]);

#define FJA_ZL_MAX_POLES 4
#define FJA_ZL_MAX_TAPS  8
/** Taps of H = (G - 1)/(1 - z^-1): max(FJA_ZL_MAX_TAPS - 1, FJA_ZL_MAX_POLES). */
#define FJA_ZL_H_TAPS 7

/** Coefficients of one zero-lag low-pass X(z) = [B(z)/B(1)] G(z). */
typedef struct {
    uint8_t n_poles;              /**< 2 + n_extra */
    float p[FJA_ZL_MAX_POLES];    /**< discrete poles, 0 <= p < 1 */
    uint8_t order;                /**< 1 - X has a zero of this order at z = 1 (2 or 3) */
    uint8_t n_taps;               /**< numerator taps M, order .. FJA_ZL_MAX_TAPS */
    uint8_t n_h;                  /**< taps of H in use: max(M - 1, n_poles) <= FJA_ZL_H_TAPS */
    float c[FJA_ZL_MAX_TAPS];     /**< G numerator c0 + c1 z^-1 + ..., zero past n_taps */
    float den[FJA_ZL_H_TAPS + 1]; /**< G denominator, den[0] = 1, zero past n_poles */
    float h[FJA_ZL_H_TAPS];       /**< H numerator (H = (G - 1)/(1 - z^-1)) */
} fja_zl_coef_t;

/**
 * Design X for a model m: a pole pair at corner w0 (rad/s) with zeta >= 1,
 * and n_extra (0 to FJA_ZL_MAX_POLES - 2) further poles at w_extra (rad/s);
 * a numerator of n_taps taps (0: as many as the order, the shortest).
 * Returns 0 or FJA_ERR_RANGE (a pole with w T outside (0, 3], zeta < 1,
 * n_extra too large, order not 2 or 3, n_taps outside order ..
 * FJA_ZL_MAX_TAPS), FJA_ERR_NONFINITE.
 * @retval FJA_OK designed
 * @retval FJA_ERR_NULL m or c is NULL
 * @retval FJA_ERR_NONFINITE an argument is NaN or infinite
 * @retval FJA_ERR_RANGE a pole with w T outside (0, 3], zeta < 1, n_extra too large, order not 2 or
 * 3, n_taps outside order .. FJA_ZL_MAX_TAPS
 */
int fja_zl_design(const fja_zoh2_t *m, uint8_t order, uint8_t n_taps, float w0_rad_s, float zeta,
                  uint8_t n_extra, float w_extra_rad_s, float period_s, fja_zl_coef_t *c);

/** Running state of G in increment form. */
typedef struct {
    float x_prev;           /**< last input */
    float s[FJA_ZL_H_TAPS]; /**< DF2T state of H */
    float g[3];             /**< g[n], g[n-1], g[n-2] */
} fja_zl_state_t;

/** Start in steady state at a constant input x0 (so the output is x0, no transient). */
static inline void fja_zl_reset(fja_zl_state_t *st, float x0)
{
    st->x_prev = x0;
    for (int i = 0; i < FJA_ZL_H_TAPS; ++i) {
        st->s[i] = 0.0f;
    }
    st->g[0] = x0;
    st->g[1] = x0;
    st->g[2] = x0;
}

/**
 * Start a state whose H part is already zero (fresh from fja_zl_reset and
 * not stepped since) in steady state at x0, right before its step of the
 * same tick: fja_zl_reset without clearing s, which is the costly part of
 * the controller's first tick.  g[n-2] is left as it is, because that step
 * shifts it out before anything reads it; call fja_zl_step (or
 * fja_zl_step2) on st before any fja_zl_out*.
 */
static inline void fja_zl_restart_before_step(fja_zl_state_t *st, float x0)
{
    st->x_prev = x0;
    st->g[0] = x0;
    st->g[1] = x0;
}

/** Advance G one sample with input x; returns g[n]. */
static inline float fja_zl_step(const fja_zl_coef_t *c, fja_zl_state_t *st, float x)
{
    const float u = x - st->x_prev;
    st->x_prev = x;
    /* H in transposed direct form II over its n_h taps (at most
     * FJA_ZL_H_TAPS: bounded time); h and den are zero past their lengths.
     * A loop, not an unrolled chain: n_h >= 2 (fja_zl_design), so its first
     * pass is a tap; the post-incremented den is its one induction
     * variable, at the unrolled chain's cost per tap on the Cortex-M4, and
     * s stays indexed, so that the compiler sees the stores stay in it. */
    const int nh = c->n_h;
    const float y = c->h[0] * u + st->s[0];
    const float *den = &c->den[1];
    const float *const den_end = &c->den[nh];
    int i = 0;
    do {
        st->s[i] = c->h[i + 1] * u - *den++ * y + st->s[i + 1];
        ++i;
    } while (den < den_end);
    st->s[nh - 1] = -c->den[nh] * y;
    st->g[2] = st->g[1];
    st->g[1] = st->g[0];
    st->g[0] = x + y;
    return st->g[0];
}

/**
 * Advance two states of the same filter c one sample, with inputs xa and xb:
 * the same arithmetic as fja_zl_step on each (the same results, bit for
 * bit), in one pass over the coefficients.
 */
static inline void fja_zl_step2(const fja_zl_coef_t *c, fja_zl_state_t *a, float xa,
                                fja_zl_state_t *b, float xb)
{
    const float ua = xa - a->x_prev;
    const float ub = xb - b->x_prev;
    a->x_prev = xa;
    b->x_prev = xb;
    const int nh = c->n_h;
    const float ya = c->h[0] * ua + a->s[0];
    const float yb = c->h[0] * ub + b->s[0];
    const float *den = &c->den[1]; /* the loop of fja_zl_step */
    const float *const den_end = &c->den[nh];
    int i = 0;
    do {
        const float hi = c->h[i + 1], di = *den++;
        a->s[i] = hi * ua - di * ya + a->s[i + 1];
        b->s[i] = hi * ub - di * yb + b->s[i + 1];
        ++i;
    } while (den < den_end);
    a->s[nh - 1] = -c->den[nh] * ya;
    b->s[nh - 1] = -c->den[nh] * yb;
    a->g[2] = a->g[1];
    a->g[1] = a->g[0];
    a->g[0] = xa + ya;
    b->g[2] = b->g[1];
    b->g[1] = b->g[0];
    b->g[0] = xb + yb;
}

/** X applied: B(z)/B(1) G x, from the state after fja_zl_step. */
static inline float fja_zl_out(const fja_zoh2_t *m, const fja_zl_state_t *st)
{
    return m->beta1 * st->g[1] + m->beta2 * st->g[2];
}

/**
 * X applied to an input that is itself one sample late (the command applied
 * last tick, stepped into st at the start of this tick).
 */
static inline float fja_zl_out_delayed(const fja_zoh2_t *m, const fja_zl_state_t *st)
{
    return m->beta1 * st->g[0] + m->beta2 * st->g[1];
}

/** X P_n^-1 applied: A(z) G x / B(1), from the state after fja_zl_step. */
static inline float fja_zl_out_inverse(const fja_zoh2_t *m, const fja_zl_state_t *st)
{
    const float d2 = (st->g[0] - st->g[1]) - (st->g[1] - st->g[2]);
    return (d2 + m->e1 * st->g[1] + m->e2 * st->g[2]) / m->b_sum;
}

/**
 * Frequency response of X at f_hz (for tests and the design report):
 * writes re, im of X(e^{j w T}).
 */
void fja_zl_response(const fja_zoh2_t *m, const fja_zl_coef_t *c, float f_hz, float period_s,
                     float *re, float *im);

#ifdef __cplusplus
}
#endif

#endif /* FJA_FILTER_H */
