// SPDX-License-Identifier: Apache-2.0
/*
 * sim_plant_rk4.c - the RK4 integrator of the plant (the reference method).
 */
#include "sim_plant_internal.h"

/* Right-hand side.  th_h_src: the joint angle when it is prescribed. */
static void rhs(const sim_plant_t *p, const sim_x_t *x, double tau_m, double th_h_src,
                double fric_nm, sim_x_t *dx)
{
    const sim_plant_cfg_t *c = &p->cfg;
    const bool swing = c->human.kind == SIM_HUMAN_SWING;
    const double th_h = swing ? x->th_h : th_h_src;
    const double tau_s = c->stiffness_nm_rad * (x->th_m - th_h);
    if (p->stuck) {
        dx->th_m = 0.0;
        dx->w_m = 0.0;
    } else {
        dx->th_m = x->w_m;
        dx->w_m = (tau_m - c->damping_nms_rad * x->w_m - fric_nm - c->load_torque_nm - tau_s) *
                  p->inv_inertia;
    }
    if (swing) {
        const sim_human_t *h = &c->human;
        dx->th_h = x->w_h;
        dx->w_h = (tau_s - h->damping_nms_rad * x->w_h - h->mgl_nm * sin(x->th_h) + h->torque_nm) *
                  p->inv_inertia_h;
    } else {
        dx->th_h = 0.0;
        dx->w_h = 0.0;
    }
}

static void axpy(sim_x_t *out, const sim_x_t *x, double a, const sim_x_t *d)
{
    out->th_m = x->th_m + a * d->th_m;
    out->w_m = x->w_m + a * d->w_m;
    out->th_h = x->th_h + a * d->th_h;
    out->w_h = x->w_h + a * d->w_h;
}

/* x += RK4 combination of the four stages. */
static void rk4_combine(sim_x_t *x, double dt, const sim_x_t *k1, const sim_x_t *k2,
                        const sim_x_t *k3, const sim_x_t *k4)
{
    const double h6 = dt / 6.0;
    x->th_m += h6 * (k1->th_m + 2.0 * (k2->th_m + k3->th_m) + k4->th_m);
    x->w_m += h6 * (k1->w_m + 2.0 * (k2->w_m + k3->w_m) + k4->w_m);
    x->th_h += h6 * (k1->th_h + 2.0 * (k2->th_h + k3->th_h) + k4->th_h);
    x->w_h += h6 * (k1->w_h + 2.0 * (k2->w_h + k3->w_h) + k4->w_h);
}

/* One RK4 step of any length dt from local time t0 (inputs evaluated directly). */
void plant_rk4_span(const sim_plant_t *p, const sim_tick_in_t *in, sim_x_t *x, double t0, double dt,
                    double fric)
{
    const double tm[3] = {tau_m_at(p, in, t0), tau_m_at(p, in, t0 + 0.5 * dt),
                          tau_m_at(p, in, t0 + dt)};
    const double th[3] = {th_src_at(p, t0), th_src_at(p, t0 + 0.5 * dt), th_src_at(p, t0 + dt)};
    sim_x_t k1, k2, k3, k4, tmp;
    rhs(p, x, tm[0], th[0], fric, &k1);
    axpy(&tmp, x, 0.5 * dt, &k1);
    rhs(p, &tmp, tm[1], th[1], fric, &k2);
    axpy(&tmp, x, 0.5 * dt, &k2);
    rhs(p, &tmp, tm[1], th[1], fric, &k3);
    axpy(&tmp, x, dt, &k3);
    rhs(p, &tmp, tm[2], th[2], fric, &k4);
    rk4_combine(x, dt, &k1, &k2, &k3, &k4);
}

/* Stick or slip for the motor state x, given the motor torque and joint
 * angle (the prescribed one; SWING uses x) at that instant. */
void plant_substep_rk4(sim_plant_t *p, sim_x_t *x, const sim_tick_in_t *in, uint32_t j)
{
    const uint32_t m = 2u * j;
    const double h = p->h_s;
    plant_update_stick(p, x, in->tau_m[m], in->th_src[m]);
    const double fric = plant_friction(p);
    const sim_x_t x0 = *x;
    sim_x_t k1, k2, k3, k4, tmp;
    rhs(p, x, in->tau_m[m], in->th_src[m], fric, &k1);
    axpy(&tmp, x, 0.5 * h, &k1);
    rhs(p, &tmp, in->tau_m[m + 1u], in->th_src[m + 1u], fric, &k2);
    axpy(&tmp, x, 0.5 * h, &k2);
    rhs(p, &tmp, in->tau_m[m + 1u], in->th_src[m + 1u], fric, &k3);
    axpy(&tmp, x, h, &k3);
    rhs(p, &tmp, in->tau_m[m + 2u], in->th_src[m + 2u], fric, &k4);
    rk4_combine(x, h, &k1, &k2, &k3, &k4);
    plant_end_substep(p, in, &x0, j, x);
}

/* One exact substep j (grounded joint or an ideal source: th_h prescribed). */
