/*
 * fja_design.c - LQ-optimal PD gains and the discrete filters (fja_design.h).
 */
#include "fja_design.h"

#include <math.h>
#include <stddef.h>

#include "fja_err.h"
#include "fja_math.h"

int fja_lq_pd_gains(float inertia, float damping, float stiffness, float r,
                    float *kp, float *kd, float p[3])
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

int fja_design_solve(const fja_design_cfg_t *cfg, fja_design_t *d)
{
    if (cfg == NULL || d == NULL) {
        return FJA_ERR_NULL;
    }
    const float v[] = {cfg->inertia_kgm2, cfg->damping_nms_rad, cfg->stiffness_nm_rad, cfg->lq_r,
                       cfg->pr_hz,        cfg->pr_zeta,         cfg->q_hz,             cfg->q_zeta,
                       cfg->period_s,     cfg->pr_extra_hz,     cfg->q_extra_hz,
                       cfg->ph_hz,        cfg->ph_zeta,         cfg->ph_extra_hz};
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
    fja_design_t r;
    int err = fja_lq_pd_gains(cfg->inertia_kgm2, cfg->damping_nms_rad, cfg->stiffness_nm_rad,
                              cfg->lq_r, &r.kp_nm_rad, &r.kd_nms_rad, r.riccati_p);
    if (err != FJA_OK) {
        return err;
    }
    err = fja_zoh2_design(cfg->inertia_kgm2, cfg->damping_nms_rad, cfg->stiffness_nm_rad,
                          cfg->period_s, &r.plant);
    if (err != FJA_OK) {
        return err;
    }
    err = fja_zl_design(&r.plant, cfg->pr_order, cfg->pr_taps,
                        FJA_TWO_PI_F * cfg->pr_hz, cfg->pr_zeta, cfg->pr_extra_poles,
                        FJA_TWO_PI_F * cfg->pr_extra_hz, cfg->period_s, &r.pr);
    if (err != FJA_OK) {
        return err;
    }
    err = fja_zl_design(&r.plant, cfg->ph_order, cfg->ph_taps,
                        FJA_TWO_PI_F * cfg->ph_hz, cfg->ph_zeta,
                        cfg->ph_extra_poles, FJA_TWO_PI_F * cfg->ph_extra_hz, cfg->period_s, &r.ph);
    if (err != FJA_OK) {
        return err;
    }
    err = fja_zl_design(&r.plant, cfg->q_order, cfg->q_taps,
                        FJA_TWO_PI_F * cfg->q_hz, cfg->q_zeta, cfg->q_extra_poles,
                        FJA_TWO_PI_F * cfg->q_extra_hz, cfg->period_s, &r.q);
    if (err != FJA_OK) {
        return err;
    }
    *d = r;
    return FJA_OK;
}
