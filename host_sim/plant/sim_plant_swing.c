// SPDX-License-Identifier: Apache-2.0
/*
 * sim_plant_swing.c - the swinging human joint, exact integrator
 * (SIM_HUMAN_SWING with SIM_INTEGRATOR_EXACT; the model is in sim_plant.h).
 *
 * Between friction events the plant is linear except for the gravity
 * beyond its linear part:
 *
 *   motor  I_M w_m' = u_m(s) - C_M w_m - k (th_m - th_h)   (held: th_m' = w_m' = 0)
 *   joint  I_H w_h' = k (th_m - th_h) - C_H w_h - mgl th_h + tau_H + n(s)
 *   u_m(s) = N K_t (i_cmd + di exp(-s / T_i)) - d_0 - F_c dir,   di = i(0) - i_cmd
 *   n(s)   = mgl (th_h - sin th_h)
 *
 * 1. Tables, at init (sim_plant_swing_init.c).  Take n as a cubic in
 *    sigma = s / L over a span of length L.  Then every input is a known function of time and the
 * state at any instant of the span is a fixed linear combination of ten columns (sim_swing_col_t):
 * the start state, the two motor torques (constant; exp(-s / T_i)) and the human torque's
 * coefficients of sigma^0 .. sigma^3.  The combination is found by integrating the linear model
 * once per column, with RK4 at SW_FINE steps per substep (exact to rounding), for the tick (at
 * every substep end and at the two interior Lobatto nodes) and for one substep; for the slipping
 * and the held motor.
 * 2. Gravity, per tick.  n is the cubic through its values n_0 .. n_3 at the
 *    Lobatto nodes 0, (5 -+ sqrt 5) / 10, 1 of the tick (Lobatto IIIA
 *    collocation, order 6).  n_0 comes from the start; n_1 .. n_3 solve
 *    n_i = mgl (th_h(s_i) - sin th_h(s_i)), th_h(s_i) from the tables, by
 *    fixed-point iteration from the last tick's cubic carried on.  The map
 *    contracts by rho < 1/2 per round (checked at init; about 1e-4 for the
 *    P3 joints), so it stops when the a-posteriori bound puts the nodes'
 *    angles within SW_TOL_RAD of the fixed point, typically after one round.
 * 3. Friction events, as the RK4 path has them (sim_plant_friction.c): the
 *    stick test at substep starts, a velocity reversal or a breakaway
 *    located inside its substep.  A tick whose substep ends show none (a
 *    slipping motor keeps the sign of its velocity, a held one stays within
 *    stiction) is read off the tick table.  Otherwise from the first
 *    substep with an event on, substep by substep through the substep
 *    table, and inside the substep with the event the state is a Taylor
 *    series in time, exact for the linear model (c_{k+1} = L / (k + 1)
 *    (A c_k + f_k)); its root gives the instant and a new series the rest
 *    of the substep.  The gravity correction of such a tick stays that of
 *    its event-free prediction: an event moves th_h within the tick by
 *    ~1e-8 rad, the correction by at most 2 mgl times that.
 */
#include "sim_plant_internal.h"

#define SW_TOL_RAD    1e-15 /* gravity fixed point: the nodes' angles to within this, rad */
#define SW_MAX_ROUNDS 50

/* ---- one tick ------------------------------------------------------------ */

/* The inputs of a tick. */
typedef struct {
    double i_cmd; /* current command (after the clamp) */
    double di;    /* actual current at the tick start minus i_cmd */
    double q[4];  /* the gravity correction n over the tick, coefficients of sigma^k */
} sw_in_t;

/* The state at one instant of a span: its rows times the columns v (held:
 * the motor stays where it is). */
static void rows_state(const sim_swing_rows_t *z, const double v[SIM_SW_COLS], bool held,
                       sim_x_t *x)
{
    double a[4] = {0.0, 0.0, 0.0, 0.0};
    for (int col = 0; col < (int)SIM_SW_COLS; ++col) {
        for (int r = 0; r < 4; ++r) {
            a[r] += z->c[col][r] * v[col];
        }
    }
    *x = (sim_x_t){held ? v[SIM_SW_TH_M] : a[0], held ? 0.0 : a[1], a[2], a[3]};
}

/* The cubic q(sigma) in the variable sg of sigma = a + r sg. */
static void cubic_shift(const double q[4], double a, double r, double out[4])
{
    out[0] = q[0] + a * (q[1] + a * (q[2] + a * q[3]));
    out[1] = r * (q[1] + a * (2.0 * q[2] + 3.0 * a * q[3]));
    out[2] = r * r * (q[2] + 3.0 * a * q[3]);
    out[3] = r * r * r * q[3];
}

/*
 * The gravity correction of the tick (section 2 of the header comment):
 * v holds the start state and the motor torques; the human columns are
 * filled here (tau_H + n as a cubic), in->q gets n alone.
 */
static void swing_gravity(sim_plant_t *p, const sim_swing_table_t *z, sw_in_t *in,
                          double v[SIM_SW_COLS])
{
    const double mgl = p->cfg.human.mgl_nm;
    const double th0 = v[SIM_SW_TH_H];
    double n[4] = {0.0, 0.0, 0.0, 0.0};
    v[SIM_SW_H0] = p->cfg.human.torque_nm;
    v[SIM_SW_H0 + 1] = v[SIM_SW_H0 + 2] = v[SIM_SW_H0 + 3] = 0.0;
    if (mgl > 0.0) {
        n[0] = mgl * (th0 - sin(th0));
        const bool carry = p->swing_nodes_ok && th0 == p->swing_th_end;
        for (int i = 0; i < 3; ++i) {
            const double *e = p->swing_extrap[i];
            const double *m = p->swing_nodes;
            n[i + 1] = carry ? e[0] * m[0] + e[1] * m[1] + e[2] * m[2] + e[3] * m[3] : n[0];
        }
        /* th_h at nodes 1, 2, 3 with n = 0, then linear in n */
        double a[3] = {0.0, 0.0, 0.0};
        for (int col = 0; col < (int)SIM_SW_COLS; ++col) {
            for (int i = 0; i < 3; ++i) {
                a[i] += z->th_node[col][i] * v[col];
            }
        }
        const double bound = z->gsum * z->rho / (1.0 - z->rho);
        for (int round = 0; round < SW_MAX_ROUNDS; ++round) {
            double th[3];
            for (int i = 0; i < 3; ++i) {
                const double *d = z->dth[i];
                th[i] = a[i] + d[0] * n[0] + d[1] * n[1] + d[2] * n[2] + d[3] * n[3];
            }
            double dn = 0.0;
            for (int i = 0; i < 3; ++i) {
                const double ni = mgl * (th[i] - sin(th[i]));
                dn = fmax(dn, fabs(ni - n[i + 1]));
                n[i + 1] = ni;
            }
            /* the nodes' angles are now within bound * dn of the fixed point */
            if (bound * dn <= SW_TOL_RAD) {
                break;
            }
        }
    }
    for (int k = 0; k < 4; ++k) {
        const double q = p->swing_lag[0][k] * n[0] + p->swing_lag[1][k] * n[1] +
                         p->swing_lag[2][k] * n[2] + p->swing_lag[3][k] * n[3];
        in->q[k] = q;
        v[SIM_SW_H0 + k] += q;
    }
    p->swing_nodes_ok = mgl > 0.0;
    for (int i = 0; i < 4; ++i) {
        p->swing_nodes[i] = n[i];
    }
}

/* Motor torque N K_t i at the end of substep j - 1 (j = 0: the tick start). */
static double tau_m_end(const sim_plant_t *p, const sw_in_t *in, uint32_t j)
{
    return p->torque_per_amp_nm * (in->i_cmd + in->di * p->decay[2u * j]);
}

/* Net non-friction torque on a held motor at th_m with the joint at th_h. */
static double net_torque(const sim_plant_t *p, double tau_m, double th_m, double th_h)
{
    return tau_m - p->cfg.load_torque_nm - p->cfg.stiffness_nm_rad * (th_m - th_h);
}

/* The first substep whose end shows a friction event in the event-free
 * tick v (substeps if none). */
static uint32_t first_event(const sim_plant_t *p, const sim_swing_table_t *z, const sw_in_t *in,
                            const double v[SIM_SW_COLS])
{
    const uint32_t n_sub = p->cfg.substeps;
    if (p->cfg.coulomb_nm <= 0.0) {
        return n_sub;
    }
    const double dir = (double)p->slip_dir;
    if (!p->stuck) {
        /* screen: w_m at a substep end is within sum |v_col| w_chord[col] of
         * the chord from the start to the end; when that keeps it away from
         * zero, no substep end can change sign */
        double w1 = 0.0;
        double dev = 0.0;
        double mag = 0.0; /* for the rounding of the sums */
        for (int col = 0; col < (int)SIM_SW_COLS; ++col) {
            const double t = z->w_bnd[col][n_sub - 1u] * v[col];
            w1 += t;
            mag += fabs(t);
            dev += z->w_chord[col] * fabs(v[col]);
        }
        if (fmin(v[SIM_SW_W_M] * dir, w1 * dir) > 1.001 * dev + 1e-13 * mag) {
            return n_sub;
        }
    }
    /* th_h (held) or w_m (slipping) at the substep ends */
    const double(*m)[SIM_PLANT_MAX_SUBSTEPS] = p->stuck ? z->th_bnd : z->w_bnd;
    double b[SIM_PLANT_MAX_SUBSTEPS];
    for (uint32_t j = 0; j < n_sub; ++j) {
        b[j] = 0.0;
    }
    for (int col = 0; col < (int)SIM_SW_COLS; ++col) {
        for (uint32_t j = 0; j < n_sub; ++j) {
            b[j] += m[col][j] * v[col];
        }
    }
    for (uint32_t j = 0; j < n_sub; ++j) {
        if (p->stuck ? fabs(net_torque(p, tau_m_end(p, in, j + 1u), v[SIM_SW_TH_M], b[j])) >
                           p->stiction_nm
                     : b[j] * dir <= 0.0) {
            return j;
        }
    }
    return n_sub;
}

/* ---- inside a substep: the Taylor series --------------------------------- */

typedef struct {
    double c[PLANT_SW_SERIES_MAX + 1][4]; /* [th_m, w_m, th_h, w_h], coefficient of sg^k */
    double tau[PLANT_SW_SERIES_MAX + 1];  /* motor torque N K_t i */
    int deg;
} sw_series_t;

static const double inv_n1[PLANT_SW_SERIES_MAX] = {/* 1 / (n + 1) */
                                                   1.0,        1.0 / 2.0,  1.0 / 3.0,  1.0 / 4.0,
                                                   1.0 / 5.0,  1.0 / 6.0,  1.0 / 7.0,  1.0 / 8.0,
                                                   1.0 / 9.0,  1.0 / 10.0, 1.0 / 11.0, 1.0 / 12.0,
                                                   1.0 / 13.0, 1.0 / 14.0, 1.0 / 15.0, 1.0 / 16.0,
                                                   1.0 / 17.0, 1.0 / 18.0, 1.0 / 19.0, 1.0 / 20.0,
                                                   1.0 / 21.0, 1.0 / 22.0, 1.0 / 23.0, 1.0 / 24.0,
                                                   1.0 / 25.0, 1.0 / 26.0, 1.0 / 27.0, 1.0 / 28.0,
                                                   1.0 / 29.0, 1.0 / 30.0, 1.0 / 31.0, 1.0 / 32.0,
                                                   1.0 / 33.0, 1.0 / 34.0, 1.0 / 35.0, 1.0 / 36.0,
                                                   1.0 / 37.0, 1.0 / 38.0, 1.0 / 39.0, 1.0 / 40.0};

/*
 * The state over [t_a, t_a + len] of the tick as x(t_a + sg len) =
 * sum_k c_k sg^k, sg in [0, 1], from xa, in the present friction regime,
 * to degree swing_series_deg (its truncation error below 1e-16 of the
 * terms' scale, from the rate bound at init).  The inputs' own series: the
 * motor torque's exponential term by term, the human torque tau_H + n as
 * the tick's cubic shifted.
 */
static void swing_series(const sim_plant_t *p, const sw_in_t *in, const sim_x_t *xa, double t_a,
                         double len, sw_series_t *s)
{
    const sim_plant_cfg_t *c = &p->cfg;
    const sim_human_t *hu = &c->human;
    const double k = c->stiffness_nm_rad;
    const double slip = p->stuck ? 0.0 : 1.0; /* held: the motor rows vanish */
    const double tau = c->current_tau_s;
    double e = tau > 0.0 ? p->torque_per_amp_nm * in->di * exp(-t_a / tau) : 0.0;
    const double ratio = tau > 0.0 ? -len / tau : 0.0;
    double fh[4];
    cubic_shift(in->q, t_a / c->tick_s, len / c->tick_s, fh);
    fh[0] += hu->torque_nm;
    const double km = k * p->inv_inertia;
    const double cm = c->damping_nms_rad * p->inv_inertia;
    const double kh = k * p->inv_inertia_h;
    const double ch = hu->damping_nms_rad * p->inv_inertia_h;
    const double gh = hu->mgl_nm * p->inv_inertia_h;
    s->c[0][0] = xa->th_m;
    s->c[0][1] = slip * xa->w_m;
    s->c[0][2] = xa->th_h;
    s->c[0][3] = xa->w_h;
    s->tau[0] = p->torque_per_amp_nm * in->i_cmd + e;
    const double fm0 = -c->load_torque_nm - plant_friction(p);
    const int deg = p->swing_series_deg;
    for (int n = 0; n < deg; ++n) {
        const double g = len * inv_n1[n];
        const double *ck = s->c[n];
        double *cn = s->c[n + 1];
        const double defl = ck[0] - ck[2];
        const double um = (s->tau[n] + (n == 0 ? fm0 : 0.0)) * p->inv_inertia;
        const double uh = (n < 4 ? fh[n] : 0.0) * p->inv_inertia_h;
        cn[0] = slip * g * ck[1];
        cn[1] = slip * g * (um - cm * ck[1] - km * defl);
        cn[2] = g * ck[3];
        cn[3] = g * (kh * defl - ch * ck[3] - gh * ck[2] + uh);
        e *= ratio * inv_n1[n];
        s->tau[n + 1] = e;
    }
    s->deg = deg;
}

/* Horner: sum_k a[k * stride] x^k, k = 0 .. deg, and its derivative. */
static double poly_at(const double *a, int stride, int deg, double x, double *deriv)
{
    double f = a[deg * stride];
    double d = 0.0;
    for (int k = deg - 1; k >= 0; --k) {
        d = d * x + f;
        f = f * x + a[k * stride];
    }
    *deriv = d;
    return f;
}

static void series_state(const sw_series_t *s, double sg, sim_x_t *x)
{
    double a[4] = {s->c[s->deg][0], s->c[s->deg][1], s->c[s->deg][2], s->c[s->deg][3]};
    for (int k = s->deg - 1; k >= 0; --k) {
        for (int r = 0; r < 4; ++r) {
            a[r] = a[r] * sg + s->c[k][r];
        }
    }
    *x = (sim_x_t){a[0], a[1], a[2], a[3]};
}

/* Root in [0, 1] of the polynomial g (g(0) < 0 <= g(1)): Newton's method
 * kept inside the bracket, bisection when a step leaves it. */
static double poly_root(const double *g, int deg)
{
    double d;
    const double g0 = g[0];
    const double g1 = poly_at(g, 1, deg, 1.0, &d);
    double lo = 0.0;
    double hi = 1.0;
    double x = g0 / (g0 - g1);
    for (int it = 0; it < 60; ++it) {
        const double f = poly_at(g, 1, deg, x, &d);
        if (f == 0.0) {
            return x;
        }
        if (f < 0.0) {
            lo = x;
        } else {
            hi = x;
        }
        const double step = f / d;
        if (fabs(step) <= 1e-8) { /* quadratic convergence: then within ~1e-16 */
            return x - step;
        }
        double next = x - step;
        if (!(next > lo && next < hi)) {
            next = 0.5 * (lo + hi);
        }
        x = next;
    }
    return x;
}

/* The rest of substep [t0, t0 + h] from sg in the present regime (held: the motor stays). */
static void series_rest(const sim_plant_t *p, const sw_in_t *in, double t0, double sg, sim_x_t *xs)
{
    if (sg < 1.0) {
        const double h = p->h_s;
        const double th_m = xs->th_m;
        sw_series_t s;
        swing_series(p, in, xs, t0 + sg * h, (1.0 - sg) * h, &s);
        series_state(&s, 1.0, xs);
        if (p->stuck) {
            xs->th_m = th_m;
            xs->w_m = 0.0;
        }
    }
}

/* The velocity of the slipping motor changed sign inside the substep from
 * x0 at t0 (cf. resolve_reversal): the turning point, stick or slip there,
 * the rest of the substep in the new regime. */
SIM_COLD static void swing_reversal(sim_plant_t *p, const sw_in_t *in, const sim_x_t *x0, double t0,
                                    sim_x_t *x1)
{
    sw_series_t s;
    swing_series(p, in, x0, t0, p->h_s, &s);
    const double dir = (double)p->slip_dir;
    double g[PLANT_SW_SERIES_MAX + 1];
    for (int k = 0; k <= s.deg; ++k) {
        g[k] = -dir * s.c[k][1];
    }
    double d;
    /* (no sign change in the series: it and the table disagree at rounding level) */
    const double sg = poly_at(g, 1, s.deg, 1.0, &d) >= 0.0 ? poly_root(g, s.deg) : 1.0;
    double defl[PLANT_SW_SERIES_MAX + 1];
    for (int k = 0; k <= s.deg; ++k) {
        defl[k] = s.c[k][0] - s.c[k][2];
    }
    const double th_h = poly_at(&s.c[0][2], 4, s.deg, sg, &d);
    const sim_x_t xt = {th_h + poly_at(defl, 1, s.deg, sg, &d), 0.0, th_h, 0.0};
    plant_update_stick(p, &xt, poly_at(s.tau, 1, s.deg, sg, &d), 0.0);
    sim_x_t xs;
    if (p->stuck) { /* held from the turning point on */
        series_state(&s, sg, &xs);
        xs.w_m = 0.0;
        series_rest(p, in, t0, sg, &xs);
    } else {
        /* slipping on: the old series carried on, plus the response to the
         * step of friction -F_c (dir_new - dir) at the turning point */
        double e[4] = {0.0, 0.0, 0.0, 0.0}; /* the series at sg = 1 */
        for (int k = 0; k <= s.deg; ++k) {
            for (int i = 0; i < 4; ++i) {
                e[i] += s.c[k][i];
            }
        }
        xs = (sim_x_t){e[0], e[1], e[2], e[3]};
        const double du = -p->cfg.coulomb_nm * ((double)p->slip_dir - dir);
        const double y = 1.0 - sg; /* R(y h) = sum_k swing_step[k] y^k, k >= 1 */
        double r[4];
        for (int i = 0; i < 4; ++i) {
            r[i] = p->swing_step[p->swing_step_deg][i];
        }
        for (int k = p->swing_step_deg - 1; k >= 1; --k) {
            for (int i = 0; i < 4; ++i) {
                r[i] = r[i] * y + p->swing_step[k][i];
            }
        }
        xs.th_m += du * r[0] * y;
        xs.w_m += du * r[1] * y;
        xs.th_h += du * r[2] * y;
        xs.w_h += du * r[3] * y;
    }
    /* A second reversal within the same remainder is not resolved: stop at zero. */
    if (!p->stuck && xs.w_m * (double)p->slip_dir < 0.0) {
        xs.w_m = 0.0;
    }
    *x1 = xs;
}

/* Held through the substep from x0 at t0 but beyond stiction at its end
 * (cf. resolve_breakaway): the breakaway instant, slip from there. */
SIM_COLD static void swing_breakaway(sim_plant_t *p, const sw_in_t *in, const sim_x_t *x0,
                                     double t0, sim_x_t *x1)
{
    sw_series_t s;
    swing_series(p, in, x0, t0, p->h_s, &s);
    const double k = p->cfg.stiffness_nm_rad;
    double net[PLANT_SW_SERIES_MAX + 1]; /* the net torque, then side * net - F_s */
    for (int m = 0; m <= s.deg; ++m) {
        net[m] = s.tau[m] + k * s.c[m][2];
    }
    net[0] += -p->cfg.load_torque_nm - k * x0->th_m;
    double d;
    const double side = poly_at(net, 1, s.deg, 1.0, &d) > 0.0 ? 1.0 : -1.0;
    for (int m = 0; m <= s.deg; ++m) {
        net[m] *= side;
    }
    net[0] -= p->stiction_nm;
    const double sg = net[0] < 0.0 ? poly_root(net, s.deg) : 0.0;
    sim_x_t xs;
    series_state(&s, sg, &xs);
    xs.th_m = x0->th_m;
    xs.w_m = 0.0;
    p->stuck = false;
    p->slip_dir = side > 0.0 ? 1 : -1;
    series_rest(p, in, t0, sg, &xs);
    if (xs.w_m * (double)p->slip_dir < 0.0) {
        xs.w_m = 0.0; /* turned back within the remainder: stop, decide next substep */
    }
    *x1 = xs;
}

/* Substep j of a tick with an event (cf. substep_rk4 and end_substep). */
static void swing_substep(sim_plant_t *p, const sw_in_t *in, uint32_t j, sim_x_t *x)
{
    const sim_plant_cfg_t *c = &p->cfg;
    plant_update_stick(p, x, tau_m_end(p, in, j), 0.0);
    const sim_x_t x0 = *x;
    const bool held = p->stuck;
    double v[SIM_SW_COLS] = {x0.th_m,
                             x0.w_m,
                             x0.th_h,
                             x0.w_h,
                             p->torque_per_amp_nm * in->i_cmd - c->load_torque_nm -
                                 plant_friction(p),
                             p->torque_per_amp_nm * in->di * p->decay[2u * j]};
    const double inv_sub = 1.0 / (double)c->substeps;
    cubic_shift(in->q, (double)j * inv_sub, inv_sub, &v[SIM_SW_H0]);
    v[SIM_SW_H0] += c->human.torque_nm;
    rows_state(held ? &p->swing_held.sub : &p->swing_slip.sub, v, held, x);
    if (c->coulomb_nm <= 0.0) {
        return;
    }
    const double t0 = (double)j * p->h_s;
    if (held) {
        if (fabs(net_torque(p, tau_m_end(p, in, j + 1u), x->th_m, x->th_h)) > p->stiction_nm) {
            swing_breakaway(p, in, &x0, t0, x);
        }
    } else if (x->w_m * (double)p->slip_dir <= 0.0) {
        if (x0.w_m * (double)p->slip_dir > 0.0) {
            swing_reversal(p, in, &x0, t0, x);
        } else {
            x->w_m = 0.0; /* broke away but did not move: decide again next substep */
        }
    }
}

void plant_step_swing(sim_plant_t *p, double i_cmd, sim_x_t *x)
{
    const sim_plant_cfg_t *c = &p->cfg;
    sw_in_t in = {.i_cmd = i_cmd, .di = p->current_a - i_cmd};
    /* stick or slip at the tick start, as substep 0 decides it */
    plant_update_stick(p, x, tau_m_end(p, &in, 0u), 0.0);
    const bool held = p->stuck;
    const sim_swing_table_t *z = held ? &p->swing_held : &p->swing_slip;
    double v[SIM_SW_COLS] = {x->th_m,
                             x->w_m,
                             x->th_h,
                             x->w_h,
                             p->torque_per_amp_nm * i_cmd - c->load_torque_nm - plant_friction(p),
                             p->torque_per_amp_nm * in.di};
    swing_gravity(p, z, &in, v);
    const uint32_t j_ev = first_event(p, z, &in, v);
    if (j_ev == c->substeps) {
        rows_state(&z->bnd[c->substeps - 1u], v, held, x);
    } else {
        if (j_ev > 0u) { /* the event-free tick holds up to substep j_ev */
            rows_state(&z->bnd[j_ev - 1u], v, held, x);
        }
        for (uint32_t j = j_ev; j < c->substeps; ++j) {
            swing_substep(p, &in, j, x);
        }
    }
    p->swing_th_end = x->th_h;
}
