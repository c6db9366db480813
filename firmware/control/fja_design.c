// SPDX-License-Identifier: Apache-2.0
/*
 * fja_design.c - LQ-optimal PD gains and the discrete filters (fja_design.h).
 */
#include "fja_design.h"

#include <math.h>
#include <stddef.h>

#include "fja_err.h"
#include "fja_math.h"

int fja_lq_pd_gains(float inertia, float damping, float stiffness, float r, float *kp, float *kd,
                    float p[3])
{
    if (kp == NULL || kd == NULL) {
        return FJA_ERR_NULL;
    }
    if (!isfinite(inertia) || !isfinite(damping) || !isfinite(stiffness) || !isfinite(r)) {
        return FJA_ERR_NONFINITE;
    }
    if (!(inertia > 0.0f) || damping < 0.0f || !(stiffness > 0.0f) || !(r > 0.0f)) {
        return FJA_ERR_RANGE;
    }
    const float a = damping / inertia;
    const float b = stiffness / inertia;
    const float q = 1.0f / (r * inertia * inertia); /* 1 / (R I^2) */
    if (!isfinite(q)) {
        return FJA_ERR_RANGE;
    }
    /* beta - b = q / (sqrt(b^2 + q) + b), alpha - a likewise: no cancellation
     * when the weight is large and the gains small. */
    const float beta_minus_b = q / (sqrtf(b * b + q) + b);
    const float two_bmb = 2.0f * beta_minus_b;
    const float alpha_minus_a = two_bmb / (sqrtf(a * a + two_bmb) + a);
    const float k_p = inertia * beta_minus_b;
    const float k_d = inertia * alpha_minus_a;
    if (!isfinite(k_p) || !isfinite(k_d) || !(k_p > 0.0f) || !(k_d > 0.0f)) {
        return FJA_ERR_DESIGN;
    }
    *kp = k_p;
    *kd = k_d;
    if (p != NULL) {
        const float p11 = r * inertia * k_d;
        const float p12 = r * inertia * k_p;
        p[0] = p11;
        p[1] = p12;
        p[2] = b * p11 + a * p12 + p11 * p12 * q;
    }
    return FJA_OK;
}

int fja_lag_design(const fja_zoh2_t *m, float inertia, float damping, float stiffness,
                   float period_s, float tau_s, fja_lag_t *lag)
{
    if (m == NULL || lag == NULL) {
        return FJA_ERR_NULL;
    }
    if (!isfinite(tau_s)) {
        return FJA_ERR_NONFINITE;
    }
    if (tau_s < 0.0f || tau_s > FJA_DESIGN_MAX_CURRENT_TAU_S) {
        return FJA_ERR_RANGE;
    }
    if (tau_s == 0.0f) {
        *lag = (fja_lag_t){0};
        return FJA_OK;
    }
    float pm[4], g[2];
    fja_zoh2_phi_gamma(inertia, damping, stiffness, period_s, pm, g);
    const float one_minus_a = -expm1f(-period_s / tau_s);
    /* v = (Phi - a I) b, b = [1/I; 0]; M = I + tau A = [1 - tau C/I, -tau k/I; tau, 1] */
    const float v1 = (one_minus_a + pm[0]) / inertia;
    const float v2 = pm[2] / inertia;
    const float det = 1.0f + tau_s * (tau_s * stiffness - damping) / inertia;
    if (!(det >= 0.5f)) {
        return FJA_ERR_DESIGN;
    }
    const float s = tau_s / det;
    const float phi_w = s * (v1 + tau_s * stiffness / inertia * v2);
    const float phi_t = s * ((1.0f - tau_s * damping / inertia) * v2 - tau_s * v1);
    const float n1 = phi_t;
    const float n2 = pm[2] * phi_w - (1.0f + pm[0]) * phi_t;
    fja_lag_t r = {
        .on = 1u, .a = expf(-period_s / tau_s), .nu1 = n1 / m->b_sum, .nu2 = n2 / m->b_sum};
    if (!isfinite(r.nu1) || !isfinite(r.nu2)) {
        return FJA_ERR_DESIGN;
    }
    *lag = r;
    return FJA_OK;
}

int fja_design_solve(const fja_design_cfg_t *cfg, fja_design_t *d)
{
    if (cfg == NULL || d == NULL) {
        return FJA_ERR_NULL;
    }
    const float v[] = {cfg->inertia_kgm2, cfg->damping_nms_rad, cfg->stiffness_nm_rad,
                       cfg->lq_r,         cfg->pr_hz,           cfg->pr_zeta,
                       cfg->q_hz,         cfg->q_zeta,          cfg->period_s,
                       cfg->pr_extra_hz,  cfg->q_extra_hz,      cfg->ph_hz,
                       cfg->ph_zeta,      cfg->ph_extra_hz,     cfg->current_tau_s};
    for (size_t i = 0; i < sizeof v / sizeof v[0]; ++i) {
        if (!isfinite(v[i])) {
            return FJA_ERR_NONFINITE;
        }
    }
    if (!(cfg->period_s > 0.0f) || !(cfg->pr_hz > 0.0f) || !(cfg->q_hz > 0.0f) ||
        !(cfg->ph_hz > 0.0f) || cfg->delay_ticks > FJA_DESIGN_MAX_DELAY) {
        return FJA_ERR_RANGE;
    }
    /* Both corners below a third of Nyquist: above that the zero-lag
     * numerator amplifies quantisation noise more than it buys. */
    const float f_max = 1.0f / (6.0f * cfg->period_s);
    if (cfg->pr_hz > f_max || cfg->q_hz > f_max || cfg->ph_hz > f_max) {
        return FJA_ERR_RANGE;
    }
    /* Written in place, not through a copy: the whole design is ~430 B, and
     * the boot's parameter check runs this at the bottom of the thread's
     * deepest stack path (build.arm_stack). */
    fja_design_t *const r = d;
    int err = fja_lq_pd_gains(cfg->inertia_kgm2, cfg->damping_nms_rad, cfg->stiffness_nm_rad,
                              cfg->lq_r, &r->kp_nm_rad, &r->kd_nms_rad, r->riccati_p);
    if (err != FJA_OK) {
        return err;
    }
    err = fja_zoh2_design(cfg->inertia_kgm2, cfg->damping_nms_rad, cfg->stiffness_nm_rad,
                          cfg->period_s, &r->plant);
    if (err != FJA_OK) {
        return err;
    }
    err = fja_zl_design(&r->plant, cfg->pr_order, cfg->pr_taps, FJA_TWO_PI_F * cfg->pr_hz,
                        cfg->pr_zeta, cfg->pr_extra_poles, FJA_TWO_PI_F * cfg->pr_extra_hz,
                        cfg->period_s, &r->pr);
    if (err != FJA_OK) {
        return err;
    }
    err = fja_zl_design(&r->plant, cfg->ph_order, cfg->ph_taps, FJA_TWO_PI_F * cfg->ph_hz,
                        cfg->ph_zeta, cfg->ph_extra_poles, FJA_TWO_PI_F * cfg->ph_extra_hz,
                        cfg->period_s, &r->ph);
    if (err != FJA_OK) {
        return err;
    }
    err = fja_zl_design(&r->plant, cfg->q_order, cfg->q_taps, FJA_TWO_PI_F * cfg->q_hz, cfg->q_zeta,
                        cfg->q_extra_poles, FJA_TWO_PI_F * cfg->q_extra_hz, cfg->period_s, &r->q);
    if (err != FJA_OK) {
        return err;
    }
    err = fja_lag_design(&r->plant, cfg->inertia_kgm2, cfg->damping_nms_rad, cfg->stiffness_nm_rad,
                         cfg->period_s, cfg->current_tau_s, &r->lag);
    if (err != FJA_OK) {
        return err;
    }
    return FJA_OK;
}
