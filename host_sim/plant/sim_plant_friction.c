// SPDX-License-Identifier: Apache-2.0
/*
 * sim_plant_friction.c - friction: stick / slip, velocity reversals and breakaway inside a substep.
 */
#include "sim_plant_internal.h"

void plant_update_stick(sim_plant_t *p, const sim_x_t *x, double tau_m, double th_src)
{
    const sim_plant_cfg_t *c = &p->cfg;
    if (c->coulomb_nm <= 0.0) {
        p->stuck = false; /* no friction: nothing to stick on */
        return;
    }
    if (x->w_m != 0.0) {
        p->stuck = false;
        p->slip_dir = x->w_m > 0.0 ? 1 : -1;
        return;
    }
    const double th_h = c->human.kind == SIM_HUMAN_SWING ? x->th_h : th_src;
    const double net = tau_m - c->load_torque_nm - c->stiffness_nm_rad * (x->th_m - th_h);
    if (fabs(net) <= p->stiction_nm) {
        if (!p->stuck) {
            p->stick_events++;
        }
        p->stuck = true;
    } else {
        p->stuck = false;
        p->slip_dir = net > 0.0 ? 1 : -1;
    }
}

double plant_friction(const sim_plant_t *p)
{
    return p->stuck ? 0.0 : p->cfg.coulomb_nm * (double)p->slip_dir;
}

/*
 * The motor velocity changed sign inside the substep [t0, t0 + h] that
 * started at x0 and ended at x1: find the turning point t* by regula falsi
 * (Illinois) on w(t), each trial an RK4 step from x0; stop there with
 * w = 0, decide stick or slip at t*, and integrate the rest of the substep
 * in the new regime.  Rare (a few times per reversal of the motion), so cost
 * does not matter; without it a reversal would lose the velocity gained
 * after the turning point.
 */
SIM_COLD static void resolve_reversal(sim_plant_t *p, const sim_tick_in_t *in, const sim_x_t *x0,
                                      double t0, double h, sim_x_t *x1)
{
    const double fric = plant_friction(p);
    double ta = 0.0;
    double wa = x0->w_m;
    double tb = h;
    double wb = x1->w_m;
    sim_x_t xs = *x1;
    double ts = h;
    int side = 0;
    for (int it = 0; it < 30 && wa != wb; ++it) {
        ts = ta + (tb - ta) * wa / (wa - wb);
        xs = *x0;
        plant_rk4_span(p, in, &xs, t0, ts, fric);
        if (fabs(xs.w_m) < 1e-13 || tb - ta < 1e-13 * h) {
            break;
        }
        if (xs.w_m * (double)p->slip_dir > 0.0) {
            ta = ts;
            wa = xs.w_m;
            wb = side == 1 ? 0.5 * wb : wb; /* Illinois: halve the stale end */
            side = 1;
        } else {
            tb = ts;
            wb = xs.w_m;
            wa = side == -1 ? 0.5 * wa : wa;
            side = -1;
        }
    }
    xs.w_m = 0.0;
    plant_update_stick(p, &xs, tau_m_at(p, in, t0 + ts), th_src_at(p, t0 + ts));
    if (h - ts > 0.0) {
        plant_rk4_span(p, in, &xs, t0 + ts, h - ts, plant_friction(p));
    }
    /* A second reversal within the same remainder is not resolved: stop at zero. */
    if (!p->stuck && xs.w_m * (double)p->slip_dir < 0.0) {
        xs.w_m = 0.0;
    }
    *x1 = xs;
}

/* Net non-friction torque on a motor at rest (state x, local time t). */
static double net_torque_at(const sim_plant_t *p, const sim_tick_in_t *in, const sim_x_t *x,
                            double t_local)
{
    const sim_plant_cfg_t *c = &p->cfg;
    const double th_h = c->human.kind == SIM_HUMAN_SWING ? x->th_h : th_src_at(p, t_local);
    return tau_m_at(p, in, t_local) - c->load_torque_nm - c->stiffness_nm_rad * (x->th_m - th_h);
}

/*
 * The motor was held through the substep [t0, t0 + h] from x0 but the net
 * torque at its end x1 exceeds stiction: find the breakaway instant t*
 * where |net| = F_s by regula falsi (Illinois), and slip from there to the
 * end of the substep.  Without it breakaway would wait for the next
 * substep boundary.
 */
SIM_COLD static void resolve_breakaway(sim_plant_t *p, const sim_tick_in_t *in, const sim_x_t *x0,
                                       double t0, double h, sim_x_t *x1)
{
    const double fs = p->stiction_nm;
    double ta = 0.0;
    double ga = fabs(net_torque_at(p, in, x0, t0)) - fs;
    double tb = h;
    double gb = fabs(net_torque_at(p, in, x1, t0 + h)) - fs;
    sim_x_t xs = *x1;
    double ts = h;
    int side = 0;
    for (int it = 0; it < 30 && ga < 0.0 && gb > ga; ++it) {
        ts = ta + (tb - ta) * ga / (ga - gb);
        xs = *x0;
        if (ts > 0.0) {
            plant_rk4_span(p, in, &xs, t0, ts, 0.0); /* stuck: only the joint moves */
        }
        const double g = fabs(net_torque_at(p, in, &xs, t0 + ts)) - fs;
        if (fabs(g) < 1e-12 * fs || tb - ta < 1e-13 * h) {
            break;
        }
        if (g < 0.0) {
            ta = ts;
            ga = g;
            gb = side == 1 ? 0.5 * gb : gb;
            side = 1;
        } else {
            tb = ts;
            gb = g;
            ga = side == -1 ? 0.5 * ga : ga;
            side = -1;
        }
    }
    const double net = net_torque_at(p, in, &xs, t0 + ts);
    p->stuck = false;
    p->slip_dir = net > 0.0 ? 1 : -1;
    if (h - ts > 0.0) {
        plant_rk4_span(p, in, &xs, t0 + ts, h - ts, plant_friction(p));
    }
    if (xs.w_m * (double)p->slip_dir < 0.0) {
        xs.w_m = 0.0; /* turned back within the remainder: stop, decide next substep */
    }
    *x1 = xs;
}

/* After a substep from x0: a breakaway or a velocity sign change inside it. */
void plant_end_substep(sim_plant_t *p, const sim_tick_in_t *in, const sim_x_t *x0, uint32_t j,
                       sim_x_t *x1)
{
    const double t0 = (double)j * p->h_s;
    if (p->cfg.coulomb_nm <= 0.0) {
        return;
    }
    if (p->stuck) {
        /* The tables hold the inputs at the substep's end (half-step 2 j + 2). */
        const uint32_t m_end = 2u * j + 2u;
        const sim_plant_cfg_t *c = &p->cfg;
        const double th_h = c->human.kind == SIM_HUMAN_SWING ? x1->th_h : in->th_src[m_end];
        const double net_end =
            in->tau_m[m_end] - c->load_torque_nm - c->stiffness_nm_rad * (x1->th_m - th_h);
        if (fabs(net_end) > p->stiction_nm) {
            resolve_breakaway(p, in, x0, t0, p->h_s, x1);
        }
        return;
    }
    if (x1->w_m * (double)p->slip_dir <= 0.0) {
        if (x0->w_m * (double)p->slip_dir > 0.0) {
            resolve_reversal(p, in, x0, t0, p->h_s, x1);
        } else {
            x1->w_m = 0.0; /* broke away but did not move: decide again next substep */
        }
    }
}

/* One RK4 substep j of the tick (half-step points 2j, 2j+1, 2j+2). */
