/*
 * sim_plant_swing_event.c - swinging joint, exact integrator: local series, roots, turning points.
 */
#include "sim_plant_swing.h"

/* ---- local Taylor series: the events inside a substep ------------------ */


/*
 * The state over [a, a + len] as x(a + sg len) = sum_k c_k sg^k, sg in
 * [0, 1], from x at a: the linear model (motor held, or slipping against
 * the friction fric) driven by the motor torque u_m - fric + u_e exp(-s/T_i)
 * and the human torque tau_H + n(s) (np).  The series of the exponential is
 * carried in the recursion, so the degree covers len / T_i as well.
 */
void plant_sw_series(const sim_plant_t *p, const sw_tick_t *tk, const sw_npoly_t *np, bool held,
                      double fric, const sim_x_t *x, double a, double len, sw_series_t *ts)
{
    const sim_plant_cfg_t *c = &p->cfg;
    const sim_human_t *hu = &c->human;
    const double k = c->stiffness_nm_rad;
    const double cm = c->damping_nms_rad;
    const double ch = hu->damping_nms_rad;
    const double mgl = hu->mgl_nm;
    double e_k = 0.0; /* u_e exp(-a / T_i) (-len / T_i)^k / k! */
    double ratio = 0.0;
    if (c->current_tau_s > 0.0) {
        e_k = tk->u_e * exp(-a / c->current_tau_s);
        ratio = -len / c->current_tau_s;
    }
    /* n about a, in powers of sg: n(y0 + r sg), y0 = (a - s0) / L, r = len / L */
    const double *q = np->cn;
    const double y0 = (a - np->s0) * np->inv_len;
    const double r = len * np->inv_len;
    const double fh[4] = {hu->torque_nm + q[0] + y0 * (q[1] + y0 * (q[2] + y0 * q[3])),
                          r * (q[1] + y0 * (2.0 * q[2] + 3.0 * y0 * q[3])),
                          r * r * (q[2] + 3.0 * y0 * q[3]), r * r * r * q[3]};
    ts->c[0][0] = x->th_m;
    ts->c[0][1] = held ? 0.0 : x->w_m;
    ts->c[0][2] = x->th_h;
    ts->c[0][3] = x->w_h;
    static const double inv[SIM_SW_SERIES_MAX + 1] = {
        1.0,        1.0 / 2.0,  1.0 / 3.0,  1.0 / 4.0,  1.0 / 5.0,  1.0 / 6.0,  1.0 / 7.0,
        1.0 / 8.0,  1.0 / 9.0,  1.0 / 10.0, 1.0 / 11.0, 1.0 / 12.0, 1.0 / 13.0, 1.0 / 14.0,
        1.0 / 15.0, 1.0 / 16.0, 1.0 / 17.0, 1.0 / 18.0, 1.0 / 19.0, 1.0 / 20.0, 1.0 / 21.0,
        1.0 / 22.0, 1.0 / 23.0, 1.0 / 24.0, 1.0 / 25.0, 1.0 / 26.0, 1.0 / 27.0, 1.0 / 28.0,
        1.0 / 29.0, 1.0 / 30.0, 1.0 / 31.0, 1.0 / 32.0, 1.0 / 33.0, 1.0 / 34.0, 1.0 / 35.0,
        1.0 / 36.0, 1.0 / 37.0, 1.0 / 38.0, 1.0 / 39.0, 1.0 / 40.0, 1.0 / 41.0}; /* 1 / (n + 1) */
    /* Stop once two successive terms are below 1e-18 rad and 1e-16 rad/s (the
     * series has no other use than angles in rad over a substep), at the
     * latest at the degree the rates bound (swing_series_deg). */
    const int deg = p->swing_series_deg;
    int quiet = 0;
    int n = 0;
    for (; n < deg && quiet < 2; ++n) {
        const double g = len * inv[n];
        const double *ck = ts->c[n];
        double *cn = ts->c[n + 1];
        const double defl = ck[0] - ck[2];
        if (held) {
            cn[0] = 0.0;
            cn[1] = 0.0;
        } else {
            const double fm = (n == 0 ? tk->u_m - fric : 0.0) + e_k;
            cn[0] = g * ck[1];
            cn[1] = g * p->inv_inertia * (fm - cm * ck[1] - k * defl);
        }
        cn[2] = g * ck[3];
        cn[3] = g * p->inv_inertia_h *
                (k * defl - ch * ck[3] - mgl * ck[2] + (n < 4 ? fh[n] : 0.0));
        e_k *= ratio * inv[n];
        const bool small = n >= 3 && fabs(cn[0]) <= 1e-18 && fabs(cn[2]) <= 1e-18 &&
                           fabs(cn[1]) <= 1e-16 && fabs(cn[3]) <= 1e-16 &&
                           (held || fabs(e_k) * len * p->inv_inertia <= 1e-16);
        quiet = small ? quiet + 1 : 0;
    }
    ts->deg = n;
}

static double sw_series_at(const sw_series_t *ts, int i, double sg)
{
    double s = ts->c[ts->deg][i];
    for (int n = ts->deg - 1; n >= 0; --n) {
        s = s * sg + ts->c[n][i];
    }
    return s;
}

/* Component i and its derivative in sg. */
static double sw_series_d(const sw_series_t *ts, int i, double sg, double *deriv)
{
    double s = ts->c[ts->deg][i];
    double d = 0.0;
    for (int n = ts->deg - 1; n >= 0; --n) {
        d = d * sg + s;
        s = s * sg + ts->c[n][i];
    }
    *deriv = d;
    return s;
}

void plant_sw_series_state(const sw_series_t *ts, double sg, sim_x_t *x)
{
    x->th_m = sw_series_at(ts, 0, sg);
    x->w_m = sw_series_at(ts, 1, sg);
    x->th_h = sw_series_at(ts, 2, sg);
    x->w_h = sw_series_at(ts, 3, sg);
}

/*
 * Root of g on [0, 1] with g(0) < 0 <= g(1) (oriented by the caller):
 * Newton's method kept inside a shrinking bracket, bisection when a step
 * leaves it.  eval returns g and its derivative.
 */

double plant_sw_root(sw_fn_t eval, const void *ctx, double g0, double g1)
{
    double lo = 0.0;
    double hi = 1.0;
    double sg = g0 / (g0 - g1);
    for (int it = 0; it < 60; ++it) {
        double dg;
        const double g = eval(ctx, sg, &dg);
        if (g < 0.0) {
            lo = sg;
        } else {
            hi = sg;
        }
        if (g == 0.0) {
            return sg;
        }
        const double step = g / dg;
        if (fabs(step) <= 1e-15) { /* converged (before the bracket test, see sw_cubic_root) */
            sg -= step;
            break;
        }
        double next = sg - step;
        if (!(next > lo && next < hi)) {
            next = 0.5 * (lo + hi);
        }
        sg = next;
        if (hi - lo <= 1e-15) {
            break;
        }
    }
    return sg < 0.0 ? 0.0 : (sg > 1.0 ? 1.0 : sg);
}


typedef struct {
    const sw_series_t *ts;
    double dir;
} sw_rev_ctx_t;

/* -dir w_m: negative before the turning point. */
static double sw_rev_fn(const void *ctx, double sg, double *dg)
{
    const sw_rev_ctx_t *c = ctx;
    const double w = sw_series_d(c->ts, 1, sg, dg);
    *dg *= -c->dir;
    return -c->dir * w;
}

/* Turning point sg of the slipping series (w_m dir > 0 at 0); 1 if it has none. */
double plant_sw_reversal_sg(const sw_series_t *ts, double dir)
{
    const double g0 = -dir * ts->c[0][1];
    const double g1 = -dir * sw_series_at(ts, 1, 1.0);
    if (!(g1 >= 0.0)) {
        return 1.0; /* the series and the table disagree at rounding level */
    }
    const sw_rev_ctx_t ctx = {ts, dir};
    return plant_sw_root(sw_rev_fn, &ctx, g0, g1);
}


/* side * net - F_s for the held motor: negative while it holds. */
double plant_sw_brk_fn(const void *ctx, double sg, double *dg)
{
    const sw_brk_ctx_t *c = ctx;
    const sim_plant_t *p = c->p;
    const double k = p->cfg.stiffness_nm_rad;
    const double tau = p->cfg.current_tau_s;
    double dth;
    const double th_h = sw_series_d(c->ts, 2, sg, &dth);
    double tau_m = p->torque_per_amp_nm * c->tk->i_cmd;
    double dtau = 0.0;
    if (tau > 0.0) {
        const double e = p->torque_per_amp_nm * c->tk->di * exp(-(c->a + sg * c->len) / tau);
        tau_m += e;
        dtau = -e * c->len / tau;
    }
    const double net = tau_m - p->cfg.load_torque_nm - k * (c->ts->c[0][0] - th_h);
    *dg = c->side * (dtau + k * dth);
    return c->side * net - p->stiction_nm;
}

/*
 * Root in [0, 1] of the cubic c (c(0) = f0 and c(1) = f1 of opposite signs,
 * or f1 = 0): Newton from the chord's root, kept inside the bracket; stops
 * after a step below 1e-8 (of h / SIM_SW_FINE), which leaves an error of
 * order 1e-16 of it.
 */
static double sw_cubic_root(const double c[4], double f0, double f1)
{
    /* Three Newton steps from the chord's root, clamped to [0, 1], with no
     * branch on the data (the cubics here are nearly straight: the steps
     * shrink like 1e-2, 1e-4, 1e-8); the bracketed loop only when the last
     * step was not small. */
    double x = f0 / (f0 - f1);
    double last = 1.0;
    for (int it = 0; it < 3; ++it) {
        const double g = c[0] + x * (c[1] + x * (c[2] + x * c[3]));
        const double dg = c[1] + x * (2.0 * c[2] + 3.0 * x * c[3]);
        last = g / dg;
        const double next = x - last;
        x = next < 0.0 ? 0.0 : (next > 1.0 ? 1.0 : next);
    }
    if (fabs(last) <= 1e-6) { /* then the error is ~1e-12 (of h / SIM_SW_FINE) */
        return x;
    }
    const double sgn = f0 > 0.0 ? -1.0 : 1.0; /* sgn c < 0 at the low end */
    double lo = 0.0;
    double hi = 1.0;
    x = f0 / (f0 - f1);
    for (int it = 0; it < 40; ++it) {
        const double g = sgn * (c[0] + x * (c[1] + x * (c[2] + x * c[3])));
        const double dg = sgn * (c[1] + x * (2.0 * c[2] + 3.0 * x * c[3]));
        if (g < 0.0) {
            lo = x;
        } else {
            hi = x;
        }
        if (g == 0.0) {
            break;
        }
        const double step = g / dg;
        if (fabs(step) <= 1e-8) { /* converged: Newton's error after this step is of
                                      order step^2 (checked before the bracket test, which a
                                      step below the rounding of x would fail) */
            x -= step;
            break;
        }
        double next = x - step;
        if (!(next > lo && next < hi)) {
            next = 0.5 * (lo + hi);
        }
        x = next;
    }
    return x < 0.0 ? 0.0 : (x > 1.0 ? 1.0 : x);
}

/* Cubic Hermite on [0, 1] through (f0, d0) and (f1, d1), as power coefficients. */
static void sw_hermite(double f0, double d0, double f1, double d1, double c[4])
{
    c[0] = f0;
    c[1] = d0;
    c[2] = -3.0 * f0 - 2.0 * d0 + 3.0 * f1 - d1;
    c[3] = 2.0 * f0 + d0 - 2.0 * f1 + d1;
}

static inline double sw_cubic_at(const double c[4], double x)
{
    return c[0] + x * (c[1] + x * (c[2] + x * c[3]));
}


/*
 * The turning point of a slipping substep whose velocity goes from
 * u[SIM_SW_W_M] (dir > 0) to w_end (dir <= 0), u its columns (the state at
 * its start, its inputs, its gravity nodes): the exact dense output
 * swing_fine (SIM_SW_FINE points) brackets it by interpolation search, a
 * cubic Hermite through the two points around it (values and
 * accelerations) gives the instant, and Hermites of the spring deflection
 * (and with full, of th_h and w_h, with their derivatives w_h and the human
 * acceleration) give the state there.  Over h / SIM_SW_FINE the Hermite
 * is good to ~1e-10 rad/s in w_m even just after a 5 A current step (the
 * instant to ~1e-12 s), to ~1e-15 rad in the angles and ~1e-13 rad/s in w_h.
 */
void plant_sw_turning_point(const sim_plant_t *p, const sw_tick_t *tk, const double u[SIM_SW_ROW],
                             double dir, double w_end, bool full, sw_turn_t *tp)
{
    const sim_plant_cfg_t *c = &p->cfg;
    const double k = c->stiffness_nm_rad;
    const double dq = p->h_s / (double)SIM_SW_FINE;
    int lo = 0;
    int hi = SIM_SW_FINE;
    double w_lo = u[SIM_SW_W_M] * dir;
    double w_hi = w_end * dir;
    while (hi - lo > 1) {
        int mid = lo + (int)((double)(hi - lo) * w_lo / (w_lo - w_hi));
        mid = mid <= lo ? lo + 1 : (mid >= hi ? hi - 1 : mid);
        const double wm = sw_dot(p->swing_fine[mid - 1][0], u) * dir;
        if (wm > 0.0) {
            lo = mid;
            w_lo = wm;
            if (hi - lo > 1) { /* the sign change is most likely just after */
                const double wn = sw_dot(p->swing_fine[lo][0], u) * dir;
                if (wn > 0.0) {
                    lo = lo + 1;
                    w_lo = wn;
                } else {
                    hi = lo + 1;
                    w_hi = wn;
                }
            }
        } else {
            hi = mid;
            w_hi = wm;
            if (hi - lo > 1) {
                const double wp = sw_dot(p->swing_fine[hi - 2][0], u) * dir;
                if (wp > 0.0) {
                    lo = hi - 1;
                    w_lo = wp;
                } else {
                    hi = hi - 1;
                    w_hi = wp;
                }
            }
        }
    }
    /* [w_m, th_m - th_h, w_h] at both ends (w_m from the search) */
    const double s0[3] = {w_lo * dir,
                          lo > 0 ? sw_dot(p->swing_fine[lo - 1][1], u)
                                 : u[SIM_SW_TH_M] - u[SIM_SW_TH_H],
                          lo > 0 ? sw_dot(p->swing_fine[lo - 1][2], u) : u[SIM_SW_W_H]};
    const double s1[3] = {w_hi * dir, sw_dot(p->swing_fine[hi - 1][1], u),
                          sw_dot(p->swing_fine[hi - 1][2], u)};
    const double u_mc = u[SIM_SW_U_MC];
    const double e0 = u[SIM_SW_U_ME];
    const double cm = c->damping_nms_rad;
    const double a0 =
        (u_mc + e0 * p->swing_fine_decay[lo] - cm * s0[0] - k * s0[1]) * p->inv_inertia;
    const double a1 =
        (u_mc + e0 * p->swing_fine_decay[hi] - cm * s1[0] - k * s1[1]) * p->inv_inertia;
    double cw[4];
    sw_hermite(s0[0], a0 * dq, s1[0], a1 * dq, cw);
    const double xr = sw_cubic_root(cw, s0[0], s1[0]);
    double cd[4];
    sw_hermite(s0[1], (s0[0] - s0[2]) * dq, s1[1], (s1[0] - s1[2]) * dq, cd);
    tp->frac = ((double)lo + xr) / (double)SIM_SW_FINE;
    tp->defl = sw_cubic_at(cd, xr);
    /* exp(-t_e / T_i) from the tables and a short series for the rest of the step */
    const double y = xr * dq / (c->current_tau_s > 0.0 ? c->current_tau_s : 1.0);
    const double y2 = y * y;
    const double ey = ((1.0 - y) + y2 * (0.5 - y * (1.0 / 6.0))) +
                      y2 * y2 * ((1.0 / 24.0 - y * (1.0 / 120.0)) + y2 * (1.0 / 720.0));
    tp->tau_m = p->torque_per_amp_nm * tk->i_cmd + e0 * p->swing_fine_decay[lo] * ey;
    if (full) {
        const sim_human_t *hu = &c->human;
        const double th0 = lo > 0 ? sw_dot(p->swing_fine[lo - 1][3], u) : u[SIM_SW_TH_H];
        const double th1 = sw_dot(p->swing_fine[hi - 1][3], u);
        const double *l0 = p->swing_fine_lag[lo];
        const double *l1 = p->swing_fine_lag[hi];
        const double n0 = l0[0] * u[SIM_SW_N0] + l0[1] * u[SIM_SW_N0 + 1] +
                          l0[2] * u[SIM_SW_N0 + 2] + l0[3] * u[SIM_SW_N0 + 3];
        const double n1 = l1[0] * u[SIM_SW_N0] + l1[1] * u[SIM_SW_N0 + 1] +
                          l1[2] * u[SIM_SW_N0 + 2] + l1[3] * u[SIM_SW_N0 + 3];
        const double ah0 = (k * s0[1] - hu->damping_nms_rad * s0[2] - hu->mgl_nm * th0 +
                            u[SIM_SW_U_HC] + n0) * p->inv_inertia_h;
        const double ah1 = (k * s1[1] - hu->damping_nms_rad * s1[2] - hu->mgl_nm * th1 +
                            u[SIM_SW_U_HC] + n1) * p->inv_inertia_h;
        double ct[4];
        sw_hermite(th0, s0[2] * dq, th1, s1[2] * dq, ct);
        double cv[4];
        sw_hermite(s0[2], ah0 * dq, s1[2], ah1 * dq, cv);
        tp->th_h = sw_cubic_at(ct, xr);
        tp->w_h = sw_cubic_at(cv, xr);
    } else {
        tp->th_h = 0.0;
        tp->w_h = 0.0;
    }
}
