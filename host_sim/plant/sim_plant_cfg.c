// SPDX-License-Identifier: Apache-2.0
/*
 * sim_plant_cfg.c - the plant's default configuration and its checks.
 */
#include "sim_plant_internal.h"

void sim_plant_cfg_default(sim_plant_cfg_t *cfg)
{
    *cfg = (sim_plant_cfg_t){
        .inertia_kgm2 = 0.134,
        .damping_nms_rad = 0.1414,
        .coulomb_nm = 0.957,
        .stiction_ratio = 1.0,
        .load_torque_nm = -1.509,
        .stiffness_nm_rad = 200.0,
        .gear_ratio = 100.0,
        .torque_constant_nm_a = 0.0603,
        .current_limit_a = 6.0,
        .current_tau_s = 0.2e-3,
        .motor_counts_per_rev = 409600u,
        .joint_counts_per_rev = 16384u,
        .motor_noise_rad = 0.0,
        .joint_noise_rad = 0.0,
        .noise_seed = 1u,
        .substeps = 10u,
        .integrator = SIM_INTEGRATOR_EXACT,
        .tick_s = 1.0e-3,
        .human = {.kind = SIM_HUMAN_GROUNDED},
    };
}

static bool finite_ge(double x, double lo)
{
    return isfinite(x) && x >= lo;
}

static bool finite_gt(double x, double lo)
{
    return isfinite(x) && x > lo;
}

static int check_human(const sim_human_t *h)
{
    if (!isfinite(h->theta0_rad)) {
        return FJA_ERR_RANGE;
    }
    switch (h->kind) {
    case SIM_HUMAN_GROUNDED:
        return FJA_OK;
    case SIM_HUMAN_SWING:
        return (finite_gt(h->inertia_kgm2, 0.0) && finite_ge(h->damping_nms_rad, 0.0) &&
                finite_ge(h->mgl_nm, 0.0) && isfinite(h->torque_nm))
                   ? FJA_OK
                   : FJA_ERR_RANGE;
    case SIM_HUMAN_VELOCITY:
        return isfinite(h->velocity_rad_s) ? FJA_OK : FJA_ERR_RANGE;
    case SIM_HUMAN_POSITION:
        return (isfinite(h->amplitude_rad) && finite_ge(h->freq_hz, 0.0)) ? FJA_OK : FJA_ERR_RANGE;
    default:
        return FJA_ERR_RANGE;
    }
}

static bool joint_err_ok(const sim_plant_cfg_t *c)
{
    for (size_t k = 0; k < SIM_PLANT_ENC_HARMONICS; ++k) {
        if (!isfinite(c->joint_err_counts[k]) || !isfinite(c->joint_err_phase_rad[k]) ||
            fabs(c->joint_err_counts[k]) > SIM_PLANT_ENC_ERR_MAX_COUNTS ||
            fabs(c->joint_err_phase_rad[k]) > 1.0e3) {
            return false;
        }
    }
    return true;
}

int plant_check_cfg(const sim_plant_cfg_t *c)
{
    const bool ok =
        finite_gt(c->inertia_kgm2, 0.0) && finite_ge(c->damping_nms_rad, 0.0) &&
        finite_ge(c->coulomb_nm, 0.0) && finite_ge(c->stiction_ratio, 1.0) &&
        isfinite(c->load_torque_nm) && finite_gt(c->stiffness_nm_rad, 0.0) &&
        finite_gt(c->gear_ratio, 0.0) && finite_gt(c->torque_constant_nm_a, 0.0) &&
        finite_gt(c->current_limit_a, 0.0) && finite_ge(c->current_tau_s, 0.0) &&
        c->motor_counts_per_rev >= 2u && c->joint_counts_per_rev >= 2u &&
        finite_ge(c->motor_noise_rad, 0.0) && finite_ge(c->joint_noise_rad, 0.0) &&
        joint_err_ok(c) && c->substeps >= 1u && c->substeps <= SIM_PLANT_MAX_SUBSTEPS &&
        (c->integrator == SIM_INTEGRATOR_EXACT || c->integrator == SIM_INTEGRATOR_RK4) &&
        finite_gt(c->tick_s, 0.0) && finite_ge(c->motor_age_s, 0.0) &&
        c->motor_age_s <= 2.0 * c->tick_s && finite_ge(c->joint_age_s, 0.0) &&
        c->joint_age_s <= 2.0 * c->tick_s;
    return ok ? check_human(&c->human) : FJA_ERR_RANGE;
}
