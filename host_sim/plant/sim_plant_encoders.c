// SPDX-License-Identifier: Apache-2.0
/*
 * sim_plant_encoders.c - the motor and joint encoders of the plant.
 */
#include "sim_plant_internal.h"

static int64_t quantise(double angle_rad, uint32_t counts_per_rev)
{
    return (int64_t)floor(angle_rad * ((double)counts_per_rev / FJA_TWO_PI));
}

void sim_plant_joint_err_coeffs(const sim_plant_cfg_t *cfg, double *cos_counts, double *sin_counts)
{
    for (size_t k = 0; k < SIM_PLANT_ENC_HARMONICS; ++k) {
        cos_counts[k] = cfg->joint_err_counts[k] * sin(cfg->joint_err_phase_rad[k]);
        sin_counts[k] = cfg->joint_err_counts[k] * cos(cfg->joint_err_phase_rad[k]);
    }
}

double sim_plant_joint_err_counts(const sim_plant_cfg_t *cfg, double th_rad)
{
    double e = 0.0;
    for (size_t k = 0; k < SIM_PLANT_ENC_HARMONICS; ++k) {
        if (cfg->joint_err_counts[k] != 0.0) {
            e += cfg->joint_err_counts[k] *
                 sin((double)(k + 1u) * th_rad + cfg->joint_err_phase_rad[k]);
        }
    }
    return e;
}

void sim_plant_joint_err_reading_coeffs(const sim_plant_cfg_t *cfg, double *cos_counts,
                                        double *sin_counts)
{
    /* e as a function of the reading's angle phi = th + e(th) 2 pi / cpr:
     * th by fixed-point iteration (|de/dth| 2 pi / cpr << 1), then the DFT
     * of e(th(phi)) on a fine grid. */
    enum { N = 4096 };
    const double cnt = FJA_TWO_PI / (double)cfg->joint_counts_per_rev;
    for (size_t k = 0; k < SIM_PLANT_ENC_HARMONICS; ++k) {
        cos_counts[k] = 0.0;
        sin_counts[k] = 0.0;
    }
    for (int j = 0; j < N; ++j) {
        const double phi = FJA_TWO_PI * (double)j / (double)N;
        double th = phi;
        for (int it = 0; it < 20; ++it) {
            th = phi - sim_plant_joint_err_counts(cfg, th) * cnt;
        }
        const double e = sim_plant_joint_err_counts(cfg, th);
        for (size_t k = 0; k < SIM_PLANT_ENC_HARMONICS; ++k) {
            cos_counts[k] += e * cos((double)(k + 1u) * phi) * (2.0 / (double)N);
            sin_counts[k] += e * sin((double)(k + 1u) * phi) * (2.0 / (double)N);
        }
    }
}

static bool has_joint_err(const sim_plant_cfg_t *cfg)
{
    for (size_t k = 0; k < SIM_PLANT_ENC_HARMONICS; ++k) {
        if (cfg->joint_err_counts[k] != 0.0) {
            return true;
        }
    }
    return false;
}

/* Angle v (0 motor, 2 joint: columns of p->past) age_s before the
 * present, 0 < age_s <= 2 ticks: the cubic Hermite interpolant over the
 * tick that holds that instant (sim_plant.h, "Sample age"). */
static double past_angle(const sim_plant_t *p, size_t v, double age_s)
{
    const double T = p->cfg.tick_s;
    size_t k = (size_t)floor(age_s / T); /* that tick ends k ticks ago */
    if (k >= 2u) {
        return p->past[2][v]; /* exactly two ticks */
    }
    const double *x1 = p->past[k];      /* its end */
    const double *x0 = p->past[k + 1u]; /* its start */
    const double s = 1.0 - (age_s - (double)k * T) / T;
    const double s2 = s * s;
    const double s3 = s2 * s;
    return (2.0 * s3 - 3.0 * s2 + 1.0) * x0[v] + (s3 - 2.0 * s2 + s) * T * x0[v + 1u] +
           (3.0 * s2 - 2.0 * s3) * x1[v] + (s3 - s2) * T * x1[v + 1u];
}

void sim_plant_encoders(sim_plant_t *p, uint32_t *motor_raw, uint32_t *joint_raw)
{
    const sim_plant_cfg_t *c = &p->cfg;
    double th_m = p->theta_m_rad;
    double th_h = p->theta_h_rad;
    if (c->motor_age_s > 0.0) {
        th_m = past_angle(p, 0u, c->motor_age_s);
    }
    if (c->joint_age_s > 0.0) {
        th_h = c->human.kind == SIM_HUMAN_SWING
                   ? past_angle(p, 2u, c->joint_age_s)
                   : sim_plant_source_theta_rad(&c->human, p->t_s - c->joint_age_s);
    }
    /* an injected reading fault: the part's disc or magnet stands off the
     * shaft's angle (sim_plant_set_reading_fault) */
    th_m += p->read_offset_rad[0];
    th_h += p->read_offset_rad[1];
    p->read_offset_rad[0] += p->read_drift_rad[0];
    p->read_offset_rad[1] += p->read_drift_rad[1];
    const double th_disc = th_h; /* the angle the joint encoder's disc stands at */
    if (has_joint_err(c)) {      /* skipped when ideal: the reading stays bit for bit */
        th_h +=
            sim_plant_joint_err_counts(c, th_disc) * (FJA_TWO_PI / (double)c->joint_counts_per_rev);
    }
    if (c->motor_noise_rad > 0.0) {
        th_m += c->motor_noise_rad * sim_rng_gauss(&p->rng);
    }
    if (c->joint_noise_rad > 0.0) {
        th_h += c->joint_noise_rad * sim_rng_gauss(&p->rng);
    }
    /* Two's-complement wrap of the free-running counter: modulo 2^32. */
    *motor_raw = (uint32_t)(uint64_t)quantise(th_m, c->motor_counts_per_rev);
    const int64_t mod = (int64_t)c->joint_counts_per_rev;
    int64_t jc = quantise(th_h, c->joint_counts_per_rev) % mod;
    if (jc < 0) {
        jc += mod;
    }
    *joint_raw = (uint32_t)jc;
}

void sim_plant_set_reading_fault(sim_plant_t *p, bool joint, double offset_rad,
                                 double drift_rad_per_tick)
{
    const size_t i = joint ? 1u : 0u;
    p->read_offset_rad[i] = offset_rad;
    p->read_drift_rad[i] = drift_rad_per_tick;
}

/* The centre of the count an ideal encoder of n counts per revolution gives
 * at angle_rad, minus angle_rad. */
static double reading_error_rad(double angle_rad, uint32_t n)
{
    const double count = (double)quantise(angle_rad, n);
    return (count + 0.5) * (FJA_TWO_PI / (double)n) - angle_rad;
}

double sim_plant_joint_reading_error_rad(const sim_plant_t *p)
{
    return reading_error_rad(p->theta_h_rad, p->cfg.joint_counts_per_rev);
}

double sim_plant_motor_reading_error_rad(const sim_plant_t *p)
{
    return reading_error_rad(p->theta_m_rad, p->cfg.motor_counts_per_rev);
}
