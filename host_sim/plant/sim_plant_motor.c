// SPDX-License-Identifier: Apache-2.0
/*
 * sim_plant_motor.c - motor and current loop: the exact substep transition of the linear motor
 * model.
 */
#include "sim_plant_internal.h"

/* ---- exact substep transition of the linear motor model ---------------- */

#define ZOH_FINE_STEPS 256u

/* Time profile k of the inputs at time s within a substep. */
static double profile(const sim_plant_t *p, sim_profile_t k, double s)
{
    const double w = FJA_TWO_PI * p->cfg.human.freq_hz;
    switch (k) {
    case SIM_PROFILE_CONST:
        return 1.0;
    case SIM_PROFILE_EXP:
        return p->cfg.current_tau_s > 0.0 ? exp(-s / p->cfg.current_tau_s) : 0.0;
    case SIM_PROFILE_RAMP:
        return s;
    case SIM_PROFILE_COS:
        return cos(w * s);
    case SIM_PROFILE_SIN:
        return sin(w * s);
    case SIM_PROFILE_COUNT_:
    default:
        return 0.0;
    }
}

/* x' = [w; (u - C w - k th) / I], u = gain * profile(s). */
static void lin_rhs(const sim_plant_t *p, const double x[2], double u, double dx[2])
{
    const sim_plant_cfg_t *c = &p->cfg;
    dx[0] = x[1];
    dx[1] = (u - c->damping_nms_rad * x[1] - c->stiffness_nm_rad * x[0]) * p->inv_inertia;
}

/* Integrate the linear model from profile time s0 over n_sub substeps, in place. */
static void lin_integrate(const sim_plant_t *p, double x[2], double gain, sim_profile_t k,
                          double s0, uint32_t n_sub)
{
    const double dt = p->h_s / (double)ZOH_FINE_STEPS;
    for (uint32_t n = 0; n < ZOH_FINE_STEPS * n_sub; ++n) {
        const double s = s0 + (double)n * dt;
        const double u0 = gain * profile(p, k, s);
        const double u1 = gain * profile(p, k, s + 0.5 * dt);
        const double u2 = gain * profile(p, k, s + dt);
        double k1[2], k2[2], k3[2], k4[2], t[2];
        lin_rhs(p, x, u0, k1);
        t[0] = x[0] + 0.5 * dt * k1[0];
        t[1] = x[1] + 0.5 * dt * k1[1];
        lin_rhs(p, t, u1, k2);
        t[0] = x[0] + 0.5 * dt * k2[0];
        t[1] = x[1] + 0.5 * dt * k2[1];
        lin_rhs(p, t, u1, k3);
        t[0] = x[0] + dt * k3[0];
        t[1] = x[1] + dt * k3[1];
        lin_rhs(p, t, u2, k4);
        x[0] += dt / 6.0 * (k1[0] + 2.0 * (k2[0] + k3[0]) + k4[0]);
        x[1] += dt / 6.0 * (k1[1] + 2.0 * (k2[1] + k3[1]) + k4[1]);
    }
}

/*
 * Transitions of one substep (zoh) and from the tick start to the end of
 * each substep j (zoh_tick[j]), for unit initial states and unit inputs of
 * each profile, the profiles timed from the start of the span.
 */
void plant_compute_zoh(sim_plant_t *p)
{
    const uint32_t n_sub = p->cfg.substeps;
    for (int col = 0; col < 2; ++col) {
        double x[2] = {col == 0 ? 1.0 : 0.0, col == 1 ? 1.0 : 0.0};
        for (uint32_t j = 0; j < n_sub; ++j) {
            lin_integrate(p, x, 0.0, SIM_PROFILE_CONST, (double)j * p->h_s, 1u);
            p->zoh_tick[j].phi[0][col] = x[0];
            p->zoh_tick[j].phi[1][col] = x[1];
        }
    }
    for (int k = 0; k < (int)SIM_PROFILE_COUNT_; ++k) {
        double x[2] = {0.0, 0.0};
        for (uint32_t j = 0; j < n_sub; ++j) {
            lin_integrate(p, x, 1.0, (sim_profile_t)k, (double)j * p->h_s, 1u);
            p->zoh_tick[j].gamma[k][0] = x[0];
            p->zoh_tick[j].gamma[k][1] = x[1];
        }
    }
    p->zoh = p->zoh_tick[0];
}

void plant_substep_exact(sim_plant_t *p, sim_x_t *x, const sim_tick_in_t *in, uint32_t j)
{
    plant_update_stick(p, x, in->tau_m[2u * j], in->th_src[2u * j]);
    if (p->stuck) {
        /* The motor is held and nothing else has state; it may break away
         * before the substep ends. */
        const sim_x_t x0 = *x;
        plant_end_substep(p, in, &x0, j, x);
        return;
    }
    const sim_motor_zoh_t *z = &p->zoh;
    const double *u = in->u[j];
    const double u_c = u[SIM_PROFILE_CONST] - plant_friction(p);
    const sim_x_t x0 = *x;
    double th =
        z->phi[0][0] * x0.th_m + z->phi[0][1] * x0.w_m + z->gamma[SIM_PROFILE_CONST][0] * u_c;
    double w =
        z->phi[1][0] * x0.th_m + z->phi[1][1] * x0.w_m + z->gamma[SIM_PROFILE_CONST][1] * u_c;
    for (int k = SIM_PROFILE_EXP; k < (int)SIM_PROFILE_COUNT_; ++k) {
        th += z->gamma[k][0] * u[k];
        w += z->gamma[k][1] * u[k];
    }
    x->th_m = th;
    x->w_m = w;
    plant_end_substep(p, in, &x0, j, x);
}

/* Inputs of the exact transition for each substep (see sim_plant.h). */
void plant_fill_exact_inputs(const sim_plant_t *p, sim_tick_in_t *in)
{
    const sim_plant_cfg_t *c = &p->cfg;
    const sim_human_t *hu = &c->human;
    const double k = c->stiffness_nm_rad;
    const double w = FJA_TWO_PI * hu->freq_hz;
    for (uint32_t j = 0; j < c->substeps; ++j) {
        double *u = in->u[j];
        const double t_j = p->t_s + (double)j * p->h_s;
        double th_const = hu->theta0_rad;
        u[SIM_PROFILE_RAMP] = 0.0;
        u[SIM_PROFILE_COS] = 0.0;
        u[SIM_PROFILE_SIN] = 0.0;
        if (hu->kind == SIM_HUMAN_VELOCITY) {
            th_const = in->th_src[2u * j];
            u[SIM_PROFILE_RAMP] = k * hu->velocity_rad_s;
        } else if (hu->kind == SIM_HUMAN_POSITION) {
            /* A sin(w (t_j + s)) = A sin(w t_j) cos(w s) + A cos(w t_j) sin(w s) */
            u[SIM_PROFILE_COS] = k * hu->amplitude_rad * sin(w * t_j);
            u[SIM_PROFILE_SIN] = k * hu->amplitude_rad * cos(w * t_j);
        }
        u[SIM_PROFILE_CONST] = p->torque_per_amp_nm * in->i_cmd - c->load_torque_nm + k * th_const;
        u[SIM_PROFILE_EXP] = p->torque_per_amp_nm * in->di * p->decay[2u * j];
    }
}

void plant_fill_tick_inputs(const sim_plant_t *p, double i_cmd, sim_tick_in_t *in)
{
    const sim_plant_cfg_t *c = &p->cfg;
    const uint32_t n = 2u * c->substeps;
    in->i_cmd = i_cmd;
    in->di = p->current_a - i_cmd;
    for (uint32_t m = 0; m <= n; ++m) {
        in->tau_m[m] = p->torque_per_amp_nm * (i_cmd + in->di * p->decay[m]);
    }
    const sim_human_kind_t kind = c->human.kind;
    if (kind == SIM_HUMAN_VELOCITY || kind == SIM_HUMAN_POSITION) {
        for (uint32_t m = 0; m <= n; ++m) {
            in->th_src[m] = th_src_at(p, (double)m * 0.5 * p->h_s);
        }
    } else {
        for (uint32_t m = 0; m <= n; ++m) {
            in->th_src[m] = c->human.theta0_rad;
        }
    }
}

/* Net non-friction torque on a held motor at half-step m (tables; not SWING). */
static double net_table(const sim_plant_t *p, const sim_tick_in_t *in, double th_m, uint32_t m)
{
    const sim_plant_cfg_t *c = &p->cfg;
    return in->tau_m[m] - c->load_torque_nm - c->stiffness_nm_rad * (th_m - in->th_src[m]);
}

/*
 * The whole tick at once, for the exact integrator, when no friction event
 * happens in it: the state at the end of every substep comes straight from
 * the tick start through zoh_tick[j] (independent of each other, so cheap),
 * and the tick is accepted when the substep loop would have seen no event
 * at those same points: a held motor stays within stiction at every
 * substep boundary, a slipping one keeps the sign of its velocity.  Returns
 * false, state untouched, when the substep loop must run instead.
 */
bool plant_tick_exact_fast(sim_plant_t *p, const sim_tick_in_t *in, sim_x_t *x)
{
    const sim_plant_cfg_t *c = &p->cfg;
    const uint32_t n_sub = c->substeps;
    const bool friction_on = c->coulomb_nm > 0.0;
    int8_t dir = p->slip_dir;
    if (friction_on && x->w_m == 0.0) {
        if (!p->stuck) {
            return false; /* at rest and not held: the stick test decides */
        }
        for (uint32_t m = 0; m <= 2u * n_sub; m += 2u) {
            if (fabs(net_table(p, in, x->th_m, m)) > p->stiction_nm) {
                return false;
            }
        }
        return true; /* held all tick */
    }
    if (x->w_m != 0.0) {
        dir = x->w_m > 0.0 ? 1 : -1;
    }
    const sim_human_t *hu = &c->human;
    const double k = c->stiffness_nm_rad;
    const double w_src = FJA_TWO_PI * hu->freq_hz;
    double u[SIM_PROFILE_COUNT_] = {0.0};
    double th_const = hu->theta0_rad;
    if (hu->kind == SIM_HUMAN_VELOCITY) {
        th_const = in->th_src[0];
        u[SIM_PROFILE_RAMP] = k * hu->velocity_rad_s;
    } else if (hu->kind == SIM_HUMAN_POSITION) {
        u[SIM_PROFILE_COS] = k * hu->amplitude_rad * sin(w_src * p->t_s);
        u[SIM_PROFILE_SIN] = k * hu->amplitude_rad * cos(w_src * p->t_s);
    }
    const double fric = friction_on ? c->coulomb_nm * (double)dir : 0.0;
    u[SIM_PROFILE_CONST] =
        p->torque_per_amp_nm * in->i_cmd - c->load_torque_nm + k * th_const - fric;
    u[SIM_PROFILE_EXP] = p->torque_per_amp_nm * in->di;
    double th_end = 0.0;
    double w_end = 0.0;
    for (uint32_t j = 0; j < n_sub; ++j) {
        const sim_motor_zoh_t *z = &p->zoh_tick[j];
        double w = z->phi[1][0] * x->th_m + z->phi[1][1] * x->w_m;
        for (int i = 0; i < (int)SIM_PROFILE_COUNT_; ++i) {
            w += z->gamma[i][1] * u[i];
        }
        if (friction_on && w * (double)dir <= 0.0) {
            return false;
        }
        w_end = w;
    }
    const sim_motor_zoh_t *z = &p->zoh_tick[n_sub - 1u];
    th_end = z->phi[0][0] * x->th_m + z->phi[0][1] * x->w_m;
    for (int i = 0; i < (int)SIM_PROFILE_COUNT_; ++i) {
        th_end += z->gamma[i][0] * u[i];
    }
    x->th_m = th_end;
    x->w_m = w_end;
    p->stuck = false;
    p->slip_dir = dir;
    return true;
}
