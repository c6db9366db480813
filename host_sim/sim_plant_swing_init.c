/*
 * sim_plant_swing_init.c - swinging joint, exact integrator: the transitions computed at init.
 */
#include "sim_plant_swing.h"

/* ---- swinging joint: exact linear part, collocated gravity correction --- */

/*
 * One span of length L (a tick or a substep) in scaled time sg = s / L, as
 * an augmented linear system dz/dsg = M z with
 *   z = [th_m, L w_m, th_h, L w_h, e, c_m, c_h, y_0, y_1, y_2, y_3]:
 *   e   = u_me exp(-s / T_i)   the decaying part of the motor torque
 *   c_m, c_h                   the constant motor-side and human torques
 *   y_0 = n(sg), y_k' = y_{k+1}, y_3' = 0, so n = sum_k y_k(0) sg^k / k!
 * n is the gravity correction mgl (th_h - sin th_h): the gravity linearised
 * about th_h = 0, -mgl th_h, is part of the linear model.  With the motor
 * held the motor rows are zero.  Scaling the velocities by L keeps every
 * entry of M near unit size, so exp(M sg) by scaling and squaring is exact
 * to rounding.  Its rows, recombined into the columns of sim_swing_col_t,
 * are the transitions of sim_swing_zoh_t.
 */

/* Lobatto nodes of the gravity correction, as fractions of the span. */
const double plant_sw_node[4] = {0.0, 0.27639320225002103036, 0.72360679774997896964, 1.0};

typedef struct {
    double a[SW_AUG][SW_AUG];
} sw_mat_t;

static void mat_mul(const sw_mat_t *a, const sw_mat_t *b, sw_mat_t *c)
{
    for (int i = 0; i < SW_AUG; ++i) {
        for (int j = 0; j < SW_AUG; ++j) {
            double s = 0.0;
            for (int k = 0; k < SW_AUG; ++k) {
                s += a->a[i][k] * b->a[k][j];
            }
            c->a[i][j] = s;
        }
    }
}

/* e = exp(m t): scaling and squaring with a degree-16 Taylor polynomial. */
static void mat_expm(const sw_mat_t *m, double t, sw_mat_t *e)
{
    double norm = 0.0;
    for (int j = 0; j < SW_AUG; ++j) {
        double col = 0.0;
        for (int i = 0; i < SW_AUG; ++i) {
            col += fabs(m->a[i][j]);
        }
        norm = fmax(norm, col);
    }
    double scale = t;
    int squarings = 0;
    while (norm * fabs(scale) > 0.25 && squarings < 60) {
        scale *= 0.5;
        ++squarings;
    }
    sw_mat_t b;
    sw_mat_t tmp;
    for (int i = 0; i < SW_AUG; ++i) {
        for (int j = 0; j < SW_AUG; ++j) {
            b.a[i][j] = m->a[i][j] * scale;
            e->a[i][j] = i == j ? 1.0 : 0.0;
        }
    }
    /* Horner: I + B (I + B / 2 (I + ... (I + B / 16))); truncation < 1e-25 */
    for (int k = 16; k >= 1; --k) {
        mat_mul(&b, e, &tmp);
        for (int i = 0; i < SW_AUG; ++i) {
            for (int j = 0; j < SW_AUG; ++j) {
                e->a[i][j] = (i == j ? 1.0 : 0.0) + tmp.a[i][j] / (double)k;
            }
        }
    }
    for (; squarings > 0; --squarings) {
        mat_mul(e, e, &tmp);
        *e = tmp;
    }
}

static void swing_model(const sim_plant_t *p, double len, bool held, sw_mat_t *m)
{
    const sim_plant_cfg_t *c = &p->cfg;
    const sim_human_t *h = &c->human;
    const double k = c->stiffness_nm_rad;
    *m = (sw_mat_t){{{0.0}}};
    if (!held) {
        const double gm = len * len / c->inertia_kgm2;
        m->a[0][1] = 1.0;
        m->a[1][0] = -k * gm;
        m->a[1][1] = -c->damping_nms_rad * len / c->inertia_kgm2;
        m->a[1][2] = k * gm;
        m->a[1][SW_Z_CM] = gm;
        if (c->current_tau_s > 0.0) { /* ideal current loop: no decaying part */
            m->a[1][SW_Z_E] = gm;
            m->a[SW_Z_E][SW_Z_E] = -len / c->current_tau_s;
        }
    }
    const double gh = len * len / h->inertia_kgm2;
    m->a[2][3] = 1.0;
    m->a[3][0] = k * gh;
    m->a[3][2] = -(k + h->mgl_nm) * gh;
    m->a[3][3] = -h->damping_nms_rad * len / h->inertia_kgm2;
    m->a[3][SW_Z_CH] = gh;
    m->a[3][SW_Z_Y0] = gh;
    for (int i = SW_Z_Y0; i < SW_AUG - 1; ++i) {
        m->a[i][i + 1] = 1.0;
    }
}

/* lag[i][k]: coefficient of sg^k in the Lagrange polynomial of node i. */
static void lagrange_coeffs(double lag[4][4])
{
    for (int i = 0; i < 4; ++i) {
        double poly[4] = {1.0, 0.0, 0.0, 0.0};
        double denom = 1.0;
        for (int j = 0; j < 4; ++j) {
            if (j == i) {
                continue;
            }
            for (int k = 3; k >= 0; --k) { /* poly *= (sg - node_j) */
                poly[k] = (k > 0 ? poly[k - 1] : 0.0) - plant_sw_node[j] * poly[k];
            }
            denom *= plant_sw_node[i] - plant_sw_node[j];
        }
        for (int k = 0; k < 4; ++k) {
            lag[i][k] = poly[k] / denom;
        }
    }
}

/* Row r of e (an output of z) as the columns of sim_swing_col_t, physical units. */
static void swing_row(const sw_mat_t *e, int r, double len, const double lag[4][4],
                      double out[SIM_SW_COLS])
{
    const double *row = e->a[r];
    const double sc = (r == 1 || r == 3) ? 1.0 / len : 1.0; /* rows of L w */
    out[SIM_SW_TH_M] = sc * row[0];
    out[SIM_SW_W_M] = sc * row[1] * len;
    out[SIM_SW_TH_H] = sc * row[2];
    out[SIM_SW_W_H] = sc * row[3] * len;
    out[SIM_SW_U_MC] = sc * row[SW_Z_CM];
    out[SIM_SW_U_ME] = sc * row[SW_Z_E];
    out[SIM_SW_U_HC] = sc * row[SW_Z_CH];
    for (int i = 0; i < 4; ++i) {
        /* n = sum_i n_i l_i(sg) = sum_k y_k(0) sg^k / k!: y_k(0) = k! sum_i lag[i][k] n_i */
        double s = 0.0;
        double fact = 1.0;
        for (int k = 0; k < 4; ++k) {
            s += row[SW_Z_Y0 + k] * fact * lag[i][k];
            fact *= (double)(k + 1);
        }
        out[SIM_SW_N0 + i] = sc * s;
    }
}

/* The span transition (interior nodes and end) of a span of length len. */
static void swing_span_of(const sw_mat_t *m, const sw_mat_t *e_end, double len,
                          const double lag[4][4], double mgl, sim_swing_span_t *sp)
{
    for (int r = 0; r < 4; ++r) {
        swing_row(e_end, r, len, lag, sp->end[r]);
    }
    for (int i = 0; i < 2; ++i) {
        sw_mat_t e;
        mat_expm(m, plant_sw_node[1 + i], &e);
        swing_row(&e, 2, len, lag, sp->th_node[i]);
    }
    const double *rows[3] = {sp->th_node[0], sp->th_node[1], sp->end[2]};
    double g = 0.0;
    for (int i = 0; i < 3; ++i) {
        const double *r = rows[i];
        g = fmax(g, fabs(r[SIM_SW_N0 + 1]) + fabs(r[SIM_SW_N0 + 2]) + fabs(r[SIM_SW_N0 + 3]));
    }
    sp->gsum = g;
    sp->rho = 2.0 * mgl * g; /* |d/dth (mgl (th - sin th))| <= 2 mgl */
    sp->tol_scale = sp->rho < 0.5 ? (1.0 - sp->rho) / fmax(sp->rho, 1e-300) : 1.0;
    sp->tol_dn = SW_TOL_RAD * sp->tol_scale / (sp->gsum > 0.0 ? sp->gsum : 1.0);
}

void plant_compute_swing_zoh(sim_plant_t *p, bool held, sim_swing_zoh_t *z)
{
    const uint32_t n_sub = p->cfg.substeps;
    double lag[4][4];
    lagrange_coeffs(lag);
    sw_mat_t m;
    sw_mat_t e_sub;
    sw_mat_t e_j;
    sw_mat_t tmp;
    /* The tick: substep ends at sg = j / n by powers of exp(M / n). */
    const double tick = p->cfg.tick_s;
    swing_model(p, tick, held, &m);
    mat_expm(&m, 1.0 / (double)n_sub, &e_sub);
    e_j = e_sub;
    for (uint32_t j = 0; j < n_sub; ++j) {
        if (j > 0u) {
            mat_mul(&e_j, &e_sub, &tmp);
            e_j = tmp;
        }
        for (int r = 0; r < 4; ++r) {
            double col[SIM_SW_COLS];
            swing_row(&e_j, r, tick, lag, col);
            for (int k = 0; k < (int)SIM_SW_COLS; ++k) {
                z->bnd[r][j][k] = col[k];
            }
        }
    }
    swing_span_of(&m, &e_j, tick, lag, p->cfg.human.mgl_nm, &z->tick);
    /* One substep. */
    swing_model(p, p->h_s, held, &m);
    mat_expm(&m, 1.0, &e_sub);
    swing_span_of(&m, &e_sub, p->h_s, lag, p->cfg.human.mgl_nm, &z->sub);
    if (held) {
        return;
    }
    /* Dense output of the slipping substep, by powers of exp(M / SIM_SW_FINE). */
    sw_mat_t e_f;
    mat_expm(&m, 1.0 / (double)SIM_SW_FINE, &e_f);
    e_j = e_f;
    for (int q = 0; q < SIM_SW_FINE; ++q) {
        if (q > 0) {
            mat_mul(&e_j, &e_f, &tmp);
            e_j = tmp;
        }
        double th_m[SIM_SW_COLS];
        double th_h[SIM_SW_COLS];
        swing_row(&e_j, 1, p->h_s, lag, p->swing_fine[q][0]);
        swing_row(&e_j, 0, p->h_s, lag, th_m);
        swing_row(&e_j, 2, p->h_s, lag, th_h);
        swing_row(&e_j, 3, p->h_s, lag, p->swing_fine[q][2]);
        for (int k = 0; k < (int)SIM_SW_COLS; ++k) {
            p->swing_fine[q][1][k] = th_m[k] - th_h[k];
            p->swing_fine[q][3][k] = th_h[k];
        }
    }
    for (int q = 0; q <= SIM_SW_FINE; ++q) {
        const double y = (double)q / (double)SIM_SW_FINE;
        for (int i = 0; i < 4; ++i) {
            const double *l = lag[i];
            p->swing_fine_lag[q][i] = l[0] + y * (l[1] + y * (l[2] + y * l[3]));
        }
        p->swing_fine_decay[q] =
            p->cfg.current_tau_s > 0.0
                ? exp(-(double)q * p->h_s / ((double)SIM_SW_FINE * p->cfg.current_tau_s))
                : 0.0;
    }
}

/* A rough bound of the fastest rate of the slipping model, 1/s. */
double plant_swing_rate_bound(const sim_plant_t *p)
{
    const sim_plant_cfg_t *c = &p->cfg;
    const sim_human_t *h = &c->human;
    const double k = c->stiffness_nm_rad;
    return sqrt(k * p->inv_inertia + (k + h->mgl_nm) * p->inv_inertia_h) +
           c->damping_nms_rad * p->inv_inertia + h->damping_nms_rad * p->inv_inertia_h;
}

/* Smallest degree d with x^(d+1) / (d+1)! <= 1e-18 (x = rate * span), at most the cap. */
static int series_degree(double x)
{
    double term = 1.0;
    for (int m = 1; m <= SIM_SW_SERIES_MAX; ++m) {
        term *= x / (double)m;
        if (term <= 1e-18 && m >= 4) {
            return m - 1;
        }
    }
    return SIM_SW_SERIES_MAX;
}

/*
 * The Lagrange polynomials of the nodes, the degree of the local Taylor
 * series over a substep (sw_series), and the response of the slipping model
 * to a unit step of motor torque over a substep as a power series in s / h:
 * c_0 = 0, c_{k+1} = h / (k + 1) (A c_k + b_m [k = 0]).  It converges
 * fast (rates of a few hundred 1/s over 0.1 ms); when it would not,
 * superposition is off and reversals take the substep loop.
 */
void plant_compute_swing_series(sim_plant_t *p)
{
    const sim_plant_cfg_t *c = &p->cfg;
    const sim_human_t *hu = &c->human;
    lagrange_coeffs(p->swing_lag);
    for (int i = 0; i < 3; ++i) { /* Lagrange basis of the last tick at 1 + node */
        const double y = 1.0 + plant_sw_node[i + 1];
        for (int k = 0; k < 4; ++k) {
            const double *l = p->swing_lag[k];
            p->swing_extrap[i][k] = l[0] + y * (l[1] + y * (l[2] + y * l[3]));
        }
    }
    const double rate = plant_swing_rate_bound(p);
    const double exp_rate = c->current_tau_s > 0.0 ? 1.0 / c->current_tau_s : 0.0;
    p->swing_series_deg = series_degree(fmax(rate, exp_rate) * p->h_s);
    const double len = p->h_s;
    const double k = c->stiffness_nm_rad;
    double scale[4] = {0.0, 0.0, 0.0, 0.0};
    int quiet = 0;
    p->swing_superpose = false;
    p->swing_step_deg = SIM_SW_SERIES_MAX;
    for (int i = 0; i < 4; ++i) {
        p->swing_step[0][i] = 0.0;
    }
    for (int n = 0; n < SIM_SW_SERIES_MAX; ++n) {
        const double *ck = p->swing_step[n];
        double *cn = p->swing_step[n + 1];
        const double g = len / (double)(n + 1);
        const double defl = ck[0] - ck[2];
        cn[0] = g * ck[1];
        cn[1] = g * p->inv_inertia *
                ((n == 0 ? 1.0 : 0.0) - c->damping_nms_rad * ck[1] - k * defl);
        cn[2] = g * ck[3];
        cn[3] = g * p->inv_inertia_h *
                (k * defl - hu->damping_nms_rad * ck[3] - hu->mgl_nm * ck[2]);
        /* negligible against the largest angle (rad) and velocity (rad/s
         * times h) coefficients so far: 1e-13 of a step response that is
         * itself ~1e-7 rad per N m */
        bool small = n + 1 >= 4;
        for (int i = 0; i < 4; ++i) {
            scale[i] = fmax(scale[i], fabs(cn[i]));
        }
        const double th_scale = fmax(scale[0], scale[2]);
        const double w_scale = fmax(scale[1], scale[3]);
        small = small && fabs(cn[0]) <= 1e-13 * th_scale && fabs(cn[2]) <= 1e-13 * th_scale &&
                fabs(cn[1]) <= 1e-13 * w_scale && fabs(cn[3]) <= 1e-13 * w_scale;
        quiet = small ? quiet + 1 : 0;
        if (quiet == 2) {
            p->swing_step_deg = n + 1;
            p->swing_superpose = rate * len < 4.0;
            break;
        }
    }
}
