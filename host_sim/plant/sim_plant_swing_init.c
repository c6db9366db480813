// SPDX-License-Identifier: Apache-2.0
/*
 * sim_plant_swing_init.c - the swinging human joint, exact integrator: the
 * tables made at init (step 1 of sim_plant_swing.c's header comment) and
 * the conditions of the exact path.
 */
#include "sim_plant_internal.h"

#define SW_FINE 256u /* RK4 steps per substep for the tables */

/* Lobatto nodes of the tick, as fractions of it. */
static const double sw_node[4] = {0.0, 0.27639320225002103036, 0.72360679774997896964, 1.0};

/* ---- tables -------------------------------------------------------------- */

/* The linear model: x' for motor torque um and human torque uh. */
static void lin_rhs(const sim_plant_t *p, bool held, const double x[4], double um, double uh,
                    double dx[4])
{
    const sim_plant_cfg_t *c = &p->cfg;
    const sim_human_t *h = &c->human;
    const double tau_s = c->stiffness_nm_rad * (x[0] - x[2]);
    dx[0] = held ? 0.0 : x[1];
    dx[1] = held ? 0.0 : (um - c->damping_nms_rad * x[1] - tau_s) * p->inv_inertia;
    dx[2] = x[3];
    dx[3] = (tau_s - h->damping_nms_rad * x[3] - h->mgl_nm * x[2] + uh) * p->inv_inertia_h;
}

/* The unit input of column col at time s of a span of length len. */
static void col_input(const sim_plant_t *p, int col, double s, double len, double *um, double *uh)
{
    const double tau = p->cfg.current_tau_s;
    *um = 0.0;
    *uh = 0.0;
    if (col == SIM_SW_U_MC) {
        *um = 1.0;
    } else if (col == SIM_SW_U_ME) {
        *um = tau > 0.0 ? exp(-s / tau) : 0.0; /* ideal current loop: no decaying part */
    } else if (col >= SIM_SW_H0) {
        *uh = 1.0;
        for (int k = SIM_SW_H0; k < col; ++k) {
            *uh *= s / len;
        }
    }
}

/* Column col from time s0, n RK4 steps of dt, x in place. */
static void col_integrate(const sim_plant_t *p, bool held, int col, double len, double s0,
                          double dt, uint32_t n, double x[4])
{
    for (uint32_t i = 0; i < n; ++i) {
        const double s = s0 + (double)i * dt;
        double um[3], uh[3];
        col_input(p, col, s, len, &um[0], &uh[0]);
        col_input(p, col, s + 0.5 * dt, len, &um[1], &uh[1]);
        col_input(p, col, s + dt, len, &um[2], &uh[2]);
        double k1[4], k2[4], k3[4], k4[4], t[4];
        lin_rhs(p, held, x, um[0], uh[0], k1);
        for (int r = 0; r < 4; ++r) {
            t[r] = x[r] + 0.5 * dt * k1[r];
        }
        lin_rhs(p, held, t, um[1], uh[1], k2);
        for (int r = 0; r < 4; ++r) {
            t[r] = x[r] + 0.5 * dt * k2[r];
        }
        lin_rhs(p, held, t, um[1], uh[1], k3);
        for (int r = 0; r < 4; ++r) {
            t[r] = x[r] + dt * k3[r];
        }
        lin_rhs(p, held, t, um[2], uh[2], k4);
        for (int r = 0; r < 4; ++r) {
            x[r] += dt / 6.0 * (k1[r] + 2.0 * (k2[r] + k3[r]) + k4[r]);
        }
    }
}

static void set_col(sim_swing_rows_t *out, int col, const double x[4])
{
    for (int r = 0; r < 4; ++r) {
        out->c[col][r] = x[r];
    }
}

static void build_table(sim_plant_t *p, bool held, sim_swing_table_t *z)
{
    const uint32_t n_sub = p->cfg.substeps;
    const double tick = p->cfg.tick_s;
    const double h = p->h_s;
    const double dt = h / (double)SW_FINE;
    for (int col = 0; col < (int)SIM_SW_COLS; ++col) {
        const double x0[4] = {col == 0 ? 1.0 : 0.0, col == 1 ? 1.0 : 0.0, col == 2 ? 1.0 : 0.0,
                              col == 3 ? 1.0 : 0.0};
        /* the tick in one pass, through the substep ends and the interior
         * nodes in time order, about SW_FINE steps per substep */
        double x[4] = {x0[0], x0[1], x0[2], x0[3]};
        double t = 0.0;
        uint32_t j = 0;
        int i = 0;
        while (j < n_sub) {
            const double t_node = i < 2 ? sw_node[1 + i] * tick : (double)INFINITY;
            const double t_next = fmin((double)(j + 1u) * h, t_node);
            const uint32_t n = (uint32_t)ceil((t_next - t) / dt - 1e-9);
            if (n > 0u) {
                col_integrate(p, held, col, tick, t, (t_next - t) / (double)n, n, x);
            }
            t = t_next;
            if (t_next == t_node) {
                set_col(&z->node[i++], col, x);
            } else {
                set_col(&z->bnd[j], col, x);
                z->w_bnd[col][j] = x[1];
                z->th_bnd[col][j] = x[2];
                ++j;
            }
        }
        double xs[4] = {x0[0], x0[1], x0[2], x0[3]}; /* one substep */
        col_integrate(p, held, col, h, 0.0, dt, SW_FINE, xs);
        set_col(&z->sub, col, xs);
    }
    /* th_h at nodes 1, 2 and the tick end as functions of n_0 .. n_3 */
    const sim_swing_rows_t *rows[3] = {&z->node[0], &z->node[1], &z->bnd[n_sub - 1u]};
    for (int i = 0; i < 3; ++i) {
        for (int col = 0; col < (int)SIM_SW_COLS; ++col) {
            z->th_node[col][i] = rows[i]->c[col][2];
        }
    }
    z->gsum = 0.0;
    for (int i = 0; i < 3; ++i) {
        double sum = 0.0;
        for (int j = 0; j < 4; ++j) {
            double d = 0.0;
            for (int k = 0; k < 4; ++k) {
                d += rows[i]->c[SIM_SW_H0 + k][2] * p->swing_lag[j][k];
            }
            z->dth[i][j] = d;
            sum += j > 0 ? fabs(d) : 0.0;
        }
        z->gsum = fmax(z->gsum, sum);
    }
    z->rho = 2.0 * p->cfg.human.mgl_nm * z->gsum; /* |d/dth mgl (th - sin th)| <= 2 mgl */
    /* each column's w_m at the substep ends: its largest distance from the
     * chord between the tick start and end (the screen of first_event) */
    for (int col = 0; col < (int)SIM_SW_COLS; ++col) {
        const double w0 = col == SIM_SW_W_M ? 1.0 : 0.0;
        const double w1 = z->w_bnd[col][n_sub - 1u];
        double e = 0.0;
        for (uint32_t j = 0; j < n_sub; ++j) {
            const double f = (double)(j + 1u) / (double)n_sub;
            e = fmax(e, fabs(z->w_bnd[col][j] - (w0 + f * (w1 - w0))));
        }
        z->w_chord[col] = e;
    }
}

/* swing_lag[i][k]: coefficient of sigma^k in the Lagrange polynomial of node i. */
static void lagrange_coeffs(double lag[4][4])
{
    for (int i = 0; i < 4; ++i) {
        double poly[4] = {1.0, 0.0, 0.0, 0.0};
        double denom = 1.0;
        for (int j = 0; j < 4; ++j) {
            if (j != i) {
                for (int k = 3; k >= 0; --k) { /* poly *= (sigma - node_j) */
                    poly[k] = (k > 0 ? poly[k - 1] : 0.0) - sw_node[j] * poly[k];
                }
                denom *= sw_node[i] - sw_node[j];
            }
        }
        for (int k = 0; k < 4; ++k) {
            lag[i][k] = poly[k] / denom;
        }
    }
}

bool plant_swing_init(sim_plant_t *p)
{
    const sim_plant_cfg_t *c = &p->cfg;
    const sim_human_t *hu = &c->human;
    lagrange_coeffs(p->swing_lag);
    for (int i = 0; i < 3; ++i) { /* the last tick's Lagrange polynomials at 1 + node */
        const double y = 1.0 + sw_node[i + 1];
        for (int k = 0; k < 4; ++k) {
            const double *l = p->swing_lag[k];
            p->swing_extrap[i][k] = l[0] + y * (l[1] + y * (l[2] + y * l[3]));
        }
    }
    build_table(p, false, &p->swing_slip);
    bool ok = p->swing_slip.rho < 0.5;
    if (c->coulomb_nm > 0.0) {
        build_table(p, true, &p->swing_held);
        ok = ok && p->swing_held.rho < 0.5;
    }
    /* the degree of the event series: its truncation x^(d+1) / (d+1)! below
     * 1e-15, x the fastest rate times the substep */
    const double k = c->stiffness_nm_rad;
    const double rate = sqrt(k * p->inv_inertia + (k + hu->mgl_nm) * p->inv_inertia_h) +
                        c->damping_nms_rad * p->inv_inertia +
                        hu->damping_nms_rad * p->inv_inertia_h;
    const double exp_rate = c->current_tau_s > 0.0 ? 1.0 / c->current_tau_s : 0.0;
    const double x = fmax(rate, exp_rate) * p->h_s;
    double term = 1.0; /* x^d / d! */
    p->swing_series_deg = 0;
    for (int d = 1; d <= PLANT_SW_SERIES_MAX && p->swing_series_deg == 0; ++d) {
        term *= x / (double)d;
        if (d >= 4 && term <= 1e-15) {
            p->swing_series_deg = d;
        }
    }
    /* (x at most 6: the largest term, x^6 / 6!, costs two digits of 16) */
    ok = ok && p->swing_series_deg > 0 && x <= 6.0;
    /* the slipping model's response to a unit motor torque switched on at
     * s = 0, from rest, as a power series in s / h (no fast input: a few terms) */
    const sim_human_t *h = hu;
    for (int i = 0; i < 4; ++i) {
        p->swing_step[0][i] = 0.0;
    }
    p->swing_step_deg = SIM_SW_STEP_MAX;
    double scale = 0.0;
    for (int n = 0; n < SIM_SW_STEP_MAX; ++n) {
        const double *r = p->swing_step[n];
        double *q = p->swing_step[n + 1];
        const double g = p->h_s / (double)(n + 1);
        const double defl = r[0] - r[2];
        q[0] = g * r[1];
        q[1] = g * ((n == 0 ? 1.0 : 0.0) - c->damping_nms_rad * r[1] - k * defl) * p->inv_inertia;
        q[2] = g * r[3];
        q[3] = g * (k * defl - h->damping_nms_rad * r[3] - h->mgl_nm * r[2]) * p->inv_inertia_h;
        double big = 0.0;
        for (int i = 0; i < 4; ++i) {
            big = fmax(big, fabs(q[i]));
        }
        scale = fmax(scale, big);
        if (n >= 2 && big <= 1e-17 * scale) {
            p->swing_step_deg = n + 1;
            break;
        }
    }
    ok = ok && p->swing_step_deg < SIM_SW_STEP_MAX;
    p->swing_nodes_ok = false;
    p->swing_th_end = NAN;
    return ok;
}
