/*
 * sim_plant_encoders.c - the motor and joint encoders of the plant.
 */
#include "sim_plant_internal.h"

static int64_t quantise(double angle_rad, uint32_t counts_per_rev)
{
    return (int64_t)floor(angle_rad * ((double)counts_per_rev / SIM_TWO_PI));
}

void sim_plant_encoders(sim_plant_t *p, uint32_t *motor_raw, uint32_t *joint_raw)
{
    const sim_plant_cfg_t *c = &p->cfg;
    double th_m = p->theta_m_rad;
    double th_h = p->theta_h_rad;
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

double sim_plant_joint_reading_error_rad(const sim_plant_t *p)
{
    const uint32_t n = p->cfg.joint_counts_per_rev;
    const double count = (double)quantise(p->theta_h_rad, n);
    return (count + 0.5) * (SIM_TWO_PI / (double)n) - p->theta_h_rad;
}
