// SPDX-License-Identifier: Apache-2.0
/*
 * sim_plant.c - flexible joint actuator plant (see sim_plant.h): init, the set calls and the tick.
 */
#include <stddef.h>

#include "sim_plant_internal.h"

/* The sample ages' history: the present state, and before it the state
 * carried back at its own velocity. */
static void past_reset(sim_plant_t *p)
{
    const double T = p->cfg.tick_s;
    for (size_t k = 0; k < 3u; ++k) {
        p->past[k][0] = p->theta_m_rad - (double)k * T * p->omega_m_rad_s;
        p->past[k][1] = p->omega_m_rad_s;
        p->past[k][2] = p->theta_h_rad - (double)k * T * p->omega_h_rad_s;
        p->past[k][3] = p->omega_h_rad_s;
    }
}

int sim_plant_init(sim_plant_t *p, const sim_plant_cfg_t *cfg)
{
    if (p == NULL || cfg == NULL) {
        return FJA_ERR_NULL;
    }
    const int err = plant_check_cfg(cfg);
    if (err != FJA_OK) {
        return err;
    }
    *p = (sim_plant_t){.cfg = *cfg};
    p->h_s = cfg->tick_s / (double)cfg->substeps;
    p->inv_inertia = 1.0 / cfg->inertia_kgm2;
    p->inv_inertia_h = cfg->human.kind == SIM_HUMAN_SWING ? 1.0 / cfg->human.inertia_kgm2 : 0.0;
    p->stiction_nm = cfg->stiction_ratio * cfg->coulomb_nm;
    p->torque_per_amp_nm = cfg->gear_ratio * cfg->torque_constant_nm_a;
    for (uint32_t m = 0; m <= 2u * cfg->substeps; ++m) {
        /* Ideal current loop (T_i = 0): the command applies at once. */
        p->decay[m] =
            cfg->current_tau_s > 0.0 ? exp(-(double)m * 0.5 * p->h_s / cfg->current_tau_s) : 0.0;
    }
    p->exact = cfg->integrator == SIM_INTEGRATOR_EXACT && cfg->human.kind != SIM_HUMAN_SWING;
    if (p->exact) {
        plant_compute_zoh(p);
    }
    /* the swinging joint's exact integrator where its conditions hold
     * (sim_plant_swing.c), else RK4 */
    p->swing_exact = cfg->integrator == SIM_INTEGRATOR_EXACT &&
                     cfg->human.kind == SIM_HUMAN_SWING && plant_swing_init(p);
    p->theta_h_rad = sim_plant_source_theta_rad(&cfg->human, 0.0);
    p->omega_h_rad_s = sim_plant_source_omega_rad_s(&cfg->human, 0.0);
    p->theta_m_rad = p->theta_h_rad;
    p->slip_dir = 1;
    sim_rng_seed(&p->rng, cfg->noise_seed);
    past_reset(p);
    return FJA_OK;
}

void sim_plant_set_motor(sim_plant_t *p, double theta_m_rad, double omega_m_rad_s)
{
    p->theta_m_rad = theta_m_rad;
    p->omega_m_rad_s = omega_m_rad_s;
    p->stuck = false;
    if (omega_m_rad_s != 0.0) {
        p->slip_dir = omega_m_rad_s > 0.0 ? 1 : -1;
    }
    past_reset(p);
}

void sim_plant_set_human(sim_plant_t *p, double theta_h_rad, double omega_h_rad_s)
{
    if (p->cfg.human.kind == SIM_HUMAN_SWING) {
        p->theta_h_rad = theta_h_rad;
        p->omega_h_rad_s = omega_h_rad_s;
        past_reset(p);
    }
}

void sim_plant_set_current(sim_plant_t *p, double current_a)
{
    const double lim = p->cfg.current_limit_a;
    p->current_a = isfinite(current_a) ? fmin(fmax(current_a, -lim), lim) : 0.0;
}

void sim_plant_step(sim_plant_t *p, double current_cmd_a)
{
    const sim_plant_cfg_t *c = &p->cfg;
    const double lim = c->current_limit_a;
    /* (comparisons rather than fmin / fmax: the same for finite values, no calls) */
    const double i_cmd =
        isfinite(current_cmd_a)
            ? (current_cmd_a < -lim ? -lim : (current_cmd_a > lim ? lim : current_cmd_a))
            : 0.0;
    sim_tick_in_t in;
    sim_x_t x = {p->theta_m_rad, p->omega_m_rad_s, p->theta_h_rad, p->omega_h_rad_s};
    if (p->exact) {
        plant_fill_tick_inputs(p, i_cmd, &in);
        if (!plant_tick_exact_fast(p, &in, &x)) {
            plant_fill_exact_inputs(p, &in);
            for (uint32_t j = 0; j < c->substeps; ++j) {
                plant_substep_exact(p, &x, &in, j);
            }
        }
    } else if (p->swing_exact) {
        plant_step_swing(p, i_cmd, &x);
    } else {
        plant_fill_tick_inputs(p, i_cmd, &in);
        for (uint32_t j = 0; j < c->substeps; ++j) {
            plant_substep_rk4(p, &x, &in, j);
        }
    }
    p->current_a = i_cmd + (p->current_a - i_cmd) * p->decay[2u * c->substeps];
    p->current_cmd_a = i_cmd;
    p->ticks++;
    /* Time from the tick count, so it does not accumulate rounding. */
    p->t_s = (double)p->ticks * c->tick_s;
    p->theta_m_rad = x.th_m;
    p->omega_m_rad_s = x.w_m;
    if (c->human.kind == SIM_HUMAN_SWING) {
        p->theta_h_rad = x.th_h;
        p->omega_h_rad_s = x.w_h;
    } else {
        p->theta_h_rad = sim_plant_source_theta_rad(&c->human, p->t_s);
        p->omega_h_rad_s = sim_plant_source_omega_rad_s(&c->human, p->t_s);
    }
    for (size_t k = 2u; k > 0u; --k) {
        for (size_t v = 0; v < 4u; ++v) {
            p->past[k][v] = p->past[k - 1u][v];
        }
    }
    p->past[0][0] = p->theta_m_rad;
    p->past[0][1] = p->omega_m_rad_s;
    p->past[0][2] = p->theta_h_rad;
    p->past[0][3] = p->omega_h_rad_s;
}

double sim_plant_spring_torque_nm(const sim_plant_t *p)
{
    return p->cfg.stiffness_nm_rad * (p->theta_m_rad - p->theta_h_rad);
}

double sim_plant_energy_j(const sim_plant_t *p)
{
    const sim_plant_cfg_t *c = &p->cfg;
    const double defl = p->theta_m_rad - p->theta_h_rad;
    double e = 0.5 * c->inertia_kgm2 * p->omega_m_rad_s * p->omega_m_rad_s +
               0.5 * c->stiffness_nm_rad * defl * defl;
    if (c->human.kind == SIM_HUMAN_SWING) {
        e += 0.5 * c->human.inertia_kgm2 * p->omega_h_rad_s * p->omega_h_rad_s +
             c->human.mgl_nm * (1.0 - cos(p->theta_h_rad));
    }
    return e;
}
