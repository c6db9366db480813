/*
 * sim_plant.c - flexible joint actuator plant (see sim_plant.h).
 */
#include "sim_plant.h"

#include <math.h>
#include <stddef.h>
#include <string.h>

#define SIM_PI     3.14159265358979323846264338328
#define SIM_TWO_PI (2.0 * SIM_PI)

/* The event handlers run a few times per reversal of the motion; keeping
 * them out of line keeps the per-substep path small (host code only). */
#if defined(__GNUC__)
#define SIM_COLD __attribute__((noinline, cold))
#else
#define SIM_COLD
#endif

/* Mechanical state integrated by RK4. */
typedef struct {
    double th_m, w_m, th_h, w_h;
} sim_x_t;

#define N_HALF (2u * SIM_PLANT_MAX_SUBSTEPS + 1u)

/* Per-tick inputs, at the 2 S + 1 half-substep points m (time m h / 2), and
 * for the exact transition per substep j (profile amplitudes, N m). */
typedef struct {
    double tau_m[N_HALF];                                 /* motor torque */
    double th_src[N_HALF];                                /* prescribed joint angle */
    double u[SIM_PLANT_MAX_SUBSTEPS][SIM_PROFILE_COUNT_]; /* exact: inputs without friction */
    double i_cmd; /* current command of the tick (after the clamp) */
    double di;    /* actual current at the tick start minus i_cmd */
} sim_tick_in_t;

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
        return SIM_ERR_RANGE;
    }
    switch (h->kind) {
    case SIM_HUMAN_GROUNDED:
        return SIM_OK;
    case SIM_HUMAN_SWING:
        return (finite_gt(h->inertia_kgm2, 0.0) && finite_ge(h->damping_nms_rad, 0.0) &&
                finite_ge(h->mgl_nm, 0.0) && isfinite(h->torque_nm))
                   ? SIM_OK
                   : SIM_ERR_RANGE;
    case SIM_HUMAN_VELOCITY:
        return isfinite(h->velocity_rad_s) ? SIM_OK : SIM_ERR_RANGE;
    case SIM_HUMAN_POSITION:
        return (isfinite(h->amplitude_rad) && finite_ge(h->freq_hz, 0.0)) ? SIM_OK : SIM_ERR_RANGE;
    default:
        return SIM_ERR_RANGE;
    }
}

static int check_cfg(const sim_plant_cfg_t *c)
{
    const bool ok =
        finite_gt(c->inertia_kgm2, 0.0) && finite_ge(c->damping_nms_rad, 0.0) &&
        finite_ge(c->coulomb_nm, 0.0) && finite_ge(c->stiction_ratio, 1.0) &&
        isfinite(c->load_torque_nm) && finite_gt(c->stiffness_nm_rad, 0.0) &&
        finite_gt(c->gear_ratio, 0.0) && finite_gt(c->torque_constant_nm_a, 0.0) &&
        finite_gt(c->current_limit_a, 0.0) && finite_ge(c->current_tau_s, 0.0) &&
        c->motor_counts_per_rev >= 2u && c->joint_counts_per_rev >= 2u &&
        finite_ge(c->motor_noise_rad, 0.0) && finite_ge(c->joint_noise_rad, 0.0) &&
        c->substeps >= 1u && c->substeps <= SIM_PLANT_MAX_SUBSTEPS &&
        (c->integrator == SIM_INTEGRATOR_EXACT || c->integrator == SIM_INTEGRATOR_RK4) &&
        finite_gt(c->tick_s, 0.0);
    return ok ? check_human(&c->human) : SIM_ERR_RANGE;
}

double sim_plant_source_theta_rad(const sim_human_t *h, double t_s)
{
    switch (h->kind) {
    case SIM_HUMAN_VELOCITY:
        return h->theta0_rad + h->velocity_rad_s * t_s;
    case SIM_HUMAN_POSITION:
        return h->theta0_rad + h->amplitude_rad * sin(SIM_TWO_PI * h->freq_hz * t_s);
    case SIM_HUMAN_GROUNDED:
    case SIM_HUMAN_SWING:
    default:
        return h->theta0_rad;
    }
}

double sim_plant_source_omega_rad_s(const sim_human_t *h, double t_s)
{
    switch (h->kind) {
    case SIM_HUMAN_VELOCITY:
        return h->velocity_rad_s;
    case SIM_HUMAN_POSITION: {
        const double w = SIM_TWO_PI * h->freq_hz;
        return h->amplitude_rad * w * cos(w * t_s);
    }
    case SIM_HUMAN_GROUNDED:
    case SIM_HUMAN_SWING:
    default:
        return 0.0;
    }
}

/* ---- exact substep transition of the linear motor model ---------------- */

#define ZOH_FINE_STEPS 256u

/* Time profile k of the inputs at time s within a substep. */
static double profile(const sim_plant_t *p, sim_profile_t k, double s)
{
    const double w = SIM_TWO_PI * p->cfg.human.freq_hz;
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
static void compute_zoh(sim_plant_t *p)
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
#define SW_AUG  11
#define SW_TOL_RAD 1e-15 /* the gravity fixed point: distance of the nodes from it, rad */
#define SW_Z_E  4
#define SW_Z_CM 5
#define SW_Z_CH 6
#define SW_Z_Y0 7

/* Lobatto nodes of the gravity correction, as fractions of the span. */
static const double sw_node[4] = {0.0, 0.27639320225002103036, 0.72360679774997896964, 1.0};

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
                poly[k] = (k > 0 ? poly[k - 1] : 0.0) - sw_node[j] * poly[k];
            }
            denom *= sw_node[i] - sw_node[j];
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
        mat_expm(m, sw_node[1 + i], &e);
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

static void compute_swing_zoh(sim_plant_t *p, bool held, sim_swing_zoh_t *z)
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
static double swing_rate_bound(const sim_plant_t *p)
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
static void compute_swing_series(sim_plant_t *p)
{
    const sim_plant_cfg_t *c = &p->cfg;
    const sim_human_t *hu = &c->human;
    lagrange_coeffs(p->swing_lag);
    for (int i = 0; i < 3; ++i) { /* Lagrange basis of the last tick at 1 + node */
        const double y = 1.0 + sw_node[i + 1];
        for (int k = 0; k < 4; ++k) {
            const double *l = p->swing_lag[k];
            p->swing_extrap[i][k] = l[0] + y * (l[1] + y * (l[2] + y * l[3]));
        }
    }
    const double rate = swing_rate_bound(p);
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

int sim_plant_init(sim_plant_t *p, const sim_plant_cfg_t *cfg)
{
    if (p == NULL || cfg == NULL) {
        return SIM_ERR_NULL;
    }
    const int err = check_cfg(cfg);
    if (err != SIM_OK) {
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
        compute_zoh(p);
    }
    p->swing_exact =
        cfg->integrator == SIM_INTEGRATOR_EXACT && cfg->human.kind == SIM_HUMAN_SWING;
    if (p->swing_exact) {
        compute_swing_zoh(p, false, &p->swing_slip);
        if (cfg->coulomb_nm > 0.0) {
            compute_swing_zoh(p, true, &p->swing_stuck);
        }
        compute_swing_series(p);
        p->swing_psi_max = 0.0;
        p->swing_psi_pos = true;
        for (uint32_t j = 0; j < cfg->substeps; ++j) {
            p->swing_psi[j] = p->swing_slip.bnd[1][j][SIM_SW_U_ME];
            p->swing_psi_max = fmax(p->swing_psi_max, p->swing_psi[j]);
            p->swing_psi_pos = p->swing_psi_pos && p->swing_psi[j] >= 0.0;
        }
        const sim_swing_span_t *te = &p->swing_slip.tick;
        p->swing_psi_end[0] = te->end[1][SIM_SW_U_ME];
        p->swing_psi_end[1] = te->end[0][SIM_SW_U_ME] - te->end[2][SIM_SW_U_ME];
        p->swing_psi_end[2] = te->end[3][SIM_SW_U_ME];
        p->swing_rate = swing_rate_bound(p);
        /* R_w((m + 1) h), the slipping motor's velocity response to a unit
         * torque step (the U_MC column at the substep ends); positive and
         * increasing over the tick, and the series over the first substep
         * below its end value, or the bound of tick_swing_reversals is off */
        p->swing_step_mono = true;
        for (uint32_t m = 0; m < cfg->substeps; ++m) {
            p->swing_step_w[m] = p->swing_slip.bnd[1][m][SIM_SW_U_MC];
            p->swing_step_mono = p->swing_step_mono && p->swing_step_w[m] > 0.0 &&
                                 (m == 0u || p->swing_step_w[m] > p->swing_step_w[m - 1u]);
        }
        for (int q = 1; q <= 16; ++q) { /* the first substep, from its series */
            const double sg = (double)q / 16.0;
            double r = p->swing_step[p->swing_step_deg][1];
            for (int m = p->swing_step_deg - 1; m >= 0; --m) {
                r = r * sg + p->swing_step[m][1];
            }
            p->swing_step_mono =
                p->swing_step_mono && r > 0.0 && r <= p->swing_step_w[0] * (1.0 + 1e-12);
        }
        /* the dense output's cells short enough for the Hermites of
         * sw_turning_point (their error goes as the 4th power of this) */
        p->swing_fine_ok = p->h_s / (double)SIM_SW_FINE *
                               fmax(p->swing_rate, cfg->current_tau_s > 0.0
                                                       ? 1.0 / cfg->current_tau_s
                                                       : 0.0) <=
                           0.05;
        p->swing_superpose = p->swing_superpose && p->swing_fine_ok;
        p->swing_inv_sub = 1.0 / (double)cfg->substeps;
        for (uint32_t j = 0; j < cfg->substeps; ++j) {
            for (int i = 0; i < 4; ++i) {
                const double y = ((double)j + sw_node[i]) / (double)cfg->substeps;
                for (int k = 0; k < 4; ++k) {
                    const double *l = p->swing_lag[k];
                    p->swing_subn[j][i][k] = l[0] + y * (l[1] + y * (l[2] + y * l[3]));
                }
            }
        }
        p->swing_gref_ok = false;
        p->swing_th_end = NAN;
    }
    p->theta_h_rad = sim_plant_source_theta_rad(&cfg->human, 0.0);
    p->omega_h_rad_s = sim_plant_source_omega_rad_s(&cfg->human, 0.0);
    p->theta_m_rad = p->theta_h_rad;
    p->slip_dir = 1;
    sim_rng_seed(&p->rng, cfg->noise_seed);
    return SIM_OK;
}

void sim_plant_set_motor(sim_plant_t *p, double theta_m_rad, double omega_m_rad_s)
{
    p->theta_m_rad = theta_m_rad;
    p->omega_m_rad_s = omega_m_rad_s;
    p->stuck = false;
    if (omega_m_rad_s != 0.0) {
        p->slip_dir = omega_m_rad_s > 0.0 ? 1 : -1;
    }
}

void sim_plant_set_human(sim_plant_t *p, double theta_h_rad, double omega_h_rad_s)
{
    if (p->cfg.human.kind == SIM_HUMAN_SWING) {
        p->theta_h_rad = theta_h_rad;
        p->omega_h_rad_s = omega_h_rad_s;
    }
}

void sim_plant_set_current(sim_plant_t *p, double current_a)
{
    const double lim = p->cfg.current_limit_a;
    p->current_a = isfinite(current_a) ? fmin(fmax(current_a, -lim), lim) : 0.0;
}

/* Motor torque at local time t of the tick (the lag solved exactly). */
static double tau_m_at(const sim_plant_t *p, const sim_tick_in_t *in, double t_local)
{
    const double tau = p->cfg.current_tau_s;
    const double decay = tau > 0.0 ? exp(-t_local / tau) : 0.0;
    return p->torque_per_amp_nm * (in->i_cmd + in->di * decay);
}

/* Joint angle at local time t when it is prescribed (not SWING). */
static double th_src_at(const sim_plant_t *p, double t_local)
{
    return sim_plant_source_theta_rad(&p->cfg.human, p->t_s + t_local);
}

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
static void rk4_span(const sim_plant_t *p, const sim_tick_in_t *in, sim_x_t *x, double t0,
                     double dt, double fric)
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
static void update_stick(sim_plant_t *p, const sim_x_t *x, double tau_m, double th_src)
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

static double friction(const sim_plant_t *p)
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
    const double fric = friction(p);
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
        rk4_span(p, in, &xs, t0, ts, fric);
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
    update_stick(p, &xs, tau_m_at(p, in, t0 + ts), th_src_at(p, t0 + ts));
    if (h - ts > 0.0) {
        rk4_span(p, in, &xs, t0 + ts, h - ts, friction(p));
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
            rk4_span(p, in, &xs, t0, ts, 0.0); /* stuck: only the joint moves */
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
        rk4_span(p, in, &xs, t0 + ts, h - ts, friction(p));
    }
    if (xs.w_m * (double)p->slip_dir < 0.0) {
        xs.w_m = 0.0; /* turned back within the remainder: stop, decide next substep */
    }
    *x1 = xs;
}

/* After a substep from x0: a breakaway or a velocity sign change inside it. */
static void end_substep(sim_plant_t *p, const sim_tick_in_t *in, const sim_x_t *x0, uint32_t j,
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
static void substep_rk4(sim_plant_t *p, sim_x_t *x, const sim_tick_in_t *in, uint32_t j)
{
    const uint32_t m = 2u * j;
    const double h = p->h_s;
    update_stick(p, x, in->tau_m[m], in->th_src[m]);
    const double fric = friction(p);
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
    end_substep(p, in, &x0, j, x);
}

/* One exact substep j (grounded joint or an ideal source: th_h prescribed). */
static void substep_exact(sim_plant_t *p, sim_x_t *x, const sim_tick_in_t *in, uint32_t j)
{
    update_stick(p, x, in->tau_m[2u * j], in->th_src[2u * j]);
    if (p->stuck) {
        /* The motor is held and nothing else has state; it may break away
         * before the substep ends. */
        const sim_x_t x0 = *x;
        end_substep(p, in, &x0, j, x);
        return;
    }
    const sim_motor_zoh_t *z = &p->zoh;
    const double *u = in->u[j];
    const double u_c = u[SIM_PROFILE_CONST] - friction(p);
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
    end_substep(p, in, &x0, j, x);
}

/* Inputs of the exact transition for each substep (see sim_plant.h). */
static void fill_exact_inputs(const sim_plant_t *p, sim_tick_in_t *in)
{
    const sim_plant_cfg_t *c = &p->cfg;
    const sim_human_t *hu = &c->human;
    const double k = c->stiffness_nm_rad;
    const double w = SIM_TWO_PI * hu->freq_hz;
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

static void fill_tick_inputs(const sim_plant_t *p, double i_cmd, sim_tick_in_t *in)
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
static bool tick_exact_fast(sim_plant_t *p, const sim_tick_in_t *in, sim_x_t *x)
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
    const double w_src = SIM_TWO_PI * hu->freq_hz;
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

/* ---- swinging joint, exact integrator: per tick and per substep -------- */

/* Rounds of the gravity fixed point: the whole-tick path gives up after
 * SW_FAST_ROUNDS (the substep loop, 100 times better conditioned, takes
 * over); the substep loop stops at SW_SLOW_ROUNDS whatever happens. */
#define SW_FAST_ROUNDS 6
#define SW_SLOW_ROUNDS 40
#define SW_MAX_EVENTS  4 /* velocity reversals per tick by superposition */

/*
 * Gravity reference: th_r, sin th_r, cos th_r, and the Taylor coefficients
 * of th - sin th about th_r,
 *   th - sin th = sum_k t_k d^k, d = th - th_r,
 *   t_0 = th_r - sin th_r, t_1 = 1 - cos th_r, t_k = -sin^(k)(th_r) / k!,
 * free of cancellation for small angles.  Truncated by |d|: degree 7 to
 * 1e-2, 9 to 3e-2, 11 to 0.1 (remainders below 3e-21); libm beyond.
 */
typedef sim_swing_ref_t sw_ref_t;

static void sw_ref_set(sw_ref_t *r, double th, double s, double c)
{
    r->th = th;
    r->s = s;
    r->c = c;
    r->t[0] = th - s;
    r->t[1] = 1.0 - c;
    r->t[2] = s * (1.0 / 2.0);
    r->t[3] = c * (1.0 / 6.0);
    r->t[4] = s * (-1.0 / 24.0);
    r->t[5] = c * (-1.0 / 120.0);
    r->t[6] = s * (1.0 / 720.0);
    r->t[7] = c * (1.0 / 5040.0);
    r->t[8] = s * (-1.0 / 40320.0);
    r->t[9] = c * (-1.0 / 362880.0);
    r->t[10] = s * (1.0 / 3628800.0);
    r->t[11] = c * (1.0 / 39916800.0);
}


static inline double th_minus_sin(const sw_ref_t *r, double th)
{
    const double d = th - r->th;
    const double ad = fabs(d);
    const double *t = r->t;
    if (ad <= 1e-2) { /* degree 7 by Estrin's scheme (short dependency chains) */
        const double d2 = d * d;
        const double d4 = d2 * d2;
        const double lo = (t[0] + d * t[1]) + d2 * (t[2] + d * t[3]);
        const double hi = (t[4] + d * t[5]) + d2 * (t[6] + d * t[7]);
        return lo + d4 * hi;
    }
    if (ad <= 3e-2) { /* degree 9 */
        const double d2 = d * d;
        const double d4 = d2 * d2;
        const double lo = (t[0] + d * t[1]) + d2 * (t[2] + d * t[3]);
        const double hi = (t[4] + d * t[5]) + d2 * (t[6] + d * t[7]);
        return lo + d4 * (hi + d4 * (t[8] + d * t[9]));
    }
    if (ad <= 0.1) {
        double q = t[11];
        for (int k = 10; k >= 0; --k) {
            q = q * d + t[k];
        }
        return q;
    }
    return th - sin(th);
}


/* The gravity correction over a span as a cubic, n(s) = sum_m cn[m] ((s - s0) / len)^m. */
typedef struct {
    double cn[4];
    double s0;
    double len;
    double inv_len;
} sw_npoly_t;

/* Inputs of one tick of the swinging joint. */
typedef struct {
    double i_cmd;          /* current command (after the clamp) */
    double di;             /* actual current at the tick start minus i_cmd */
    double u_m;            /* N K_t i_cmd - d_0: the constant motor-side torque, friction apart */
    double u_e;            /* N K_t di: the decaying part at the tick start */
    const sw_ref_t *ref;   /* the gravity series' reference */
    const double *guess;   /* predicted gravity correction at nodes 1..3, or NULL */
    double guess_n[3];     /* storage of the prediction */
    bool nodes_ok;         /* the whole tick's collocation settled: */
    double nodes[4];       /* its gravity correction at the nodes */
    sw_npoly_t np;         /* the same as a cubic (made when needed) */
    uint32_t j_start;      /* the substep loop can start at this substep, */
    sim_x_t x_start;       /* from this state (the event-free tick is exact before it) */
} sw_tick_t;


/*
 * Dot products of the transition rows with the column vector v.  With GCC
 * or Clang the columns go in pairs through their generic vector extension
 * (SSE2 / NEON on the hosts of interest); otherwise plain loops.  The two
 * give the same result up to the order of the additions.
 */
#if defined(__GNUC__)
#define SW_VEC 1
typedef double sw_v2_t __attribute__((vector_size(16)));

static sw_v2_t sw_ld2(const double *a)
{
    sw_v2_t r;
    memcpy(&r, a, sizeof r);
    return r;
}
#else
#define SW_VEC 0
#endif

/* The pair v[k], v[k + 1] from two scalar loads: v is usually written just
 * before as scalars, and a 16-byte load of two 8-byte stores would stall
 * store forwarding. */
#if SW_VEC
static inline sw_v2_t sw_pair(const double *v)
{
    const sw_v2_t r = {v[0], v[1]};
    return r;
}
#endif

/* row . v over columns 0..7 (the state, the inputs and n_0). */
static inline double sw_dot8(const double *row, const double *v)
{
#if SW_VEC
    sw_v2_t a = sw_ld2(row) * sw_pair(v);
    sw_v2_t b = sw_ld2(row + 2) * sw_pair(v + 2);
    a += sw_ld2(row + 4) * sw_pair(v + 4);
    b += sw_ld2(row + 6) * sw_pair(v + 6);
    a += b;
    return a[0] + a[1];
#else
    double s = 0.0;
    for (int k = 0; k < 8; ++k) {
        s += row[k] * v[k];
    }
    return s;
#endif
}

/* row . v over a padded row (SIM_SW_ROW columns, the last zero). */
static inline double sw_dot(const double *row, const double *v)
{
#if SW_VEC
    sw_v2_t a = sw_ld2(row) * sw_pair(v);
    sw_v2_t b = sw_ld2(row + 2) * sw_pair(v + 2);
    a += sw_ld2(row + 4) * sw_pair(v + 4);
    b += sw_ld2(row + 6) * sw_pair(v + 6);
    a += sw_ld2(row + 8) * sw_pair(v + 8);
    b += sw_ld2(row + 10) * sw_pair(v + 10);
    a += b;
    return a[0] + a[1];
#else
    double s = 0.0;
    for (int k = 0; k < (int)SIM_SW_ROW; ++k) {
        s += row[k] * v[k];
    }
    return s;
#endif
}

/*
 * Advance over one span: v holds the state and the inputs (columns
 * SIM_SW_TH_M .. SIM_SW_U_HC); the gravity corrections n_0 .. n_3 at the
 * nodes are found here and left in v.  n_0 is exact (th_h at the start);
 * th_h at nodes 1..3 is linear in n_1..n_3 with coefficients of about
 * L^2 / (2 I_H), so the fixed point n_i = mgl (th_i - sin th_i) contracts
 * by at most sp->rho per round (2 mgl L^2 / I_H or so: below 3e-4 for the
 * P3 joints over a tick).  It stops when the contraction bound puts the
 * nodes within SW_TOL_RAD of the fixed point, or when the observed rate of
 * contraction does; with the last tick's cubic extrapolated as the start
 * (guess) one round is typical.  Returns false when it did not stop within
 * max_rounds (the result is then the last iterate).
 */
static bool swing_span(const sim_plant_t *p, const sim_swing_span_t *sp, const sw_ref_t *ref,
                       const double *guess, int max_rounds, double v[SIM_SW_ROW], sim_x_t *x1)
{
    const double mgl = p->cfg.human.mgl_nm;
    bool settled = true;
    const double th0 = v[SIM_SW_TH_H];
    const double n0 = mgl > 0.0 ? mgl * th_minus_sin(ref, th0) : 0.0;
    v[SIM_SW_N0] = n0;
    /* the end state without n_1..n_3, while the gravity is being solved */
    double e8[4];
    for (int r = 0; r < 4; ++r) {
        e8[r] = sw_dot8(sp->end[r], v);
    }
    double n[3] = {n0, n0, n0};
    if (mgl > 0.0) {
        const double *r[3] = {sp->th_node[0], sp->th_node[1], sp->end[SIM_SW_TH_H]};
        const double a[3] = {sw_dot8(r[0], v), sw_dot8(r[1], v), e8[SIM_SW_TH_H]};
        double th[3];
        if (guess != NULL) {
            n[0] = guess[0];
            n[1] = guess[1];
            n[2] = guess[2];
        }
        for (int i = 0; i < 3; ++i) {
            th[i] = a[i] + r[i][SIM_SW_N0 + 1] * n[0] + r[i][SIM_SW_N0 + 2] * n[1] +
                    r[i][SIM_SW_N0 + 3] * n[2];
        }
        /* n -> mgl (th(n) - sin th(n)) is a contraction with constant rho
         * = 2 mgl gsum: after a round that changed n by at most dn, the
         * nodes are within gsum rho / (1 - rho) dn of the fixed point */
        const double tol = SW_TOL_RAD * (1.0 + 0.1 * fabs(th0));
        const double tol_dn = sp->tol_dn * (1.0 + 0.1 * fabs(th0));
        double prev = 0.0;
        settled = false;
        for (int round = 0; round < max_rounds && !settled; ++round) {
            double dn = 0.0;
            for (int i = 0; i < 3; ++i) {
                const double ni = mgl * th_minus_sin(ref, th[i]);
                const double d = fabs(ni - n[i]);
                dn = d > dn ? d : dn;
                n[i] = ni;
            }
            settled = dn <= tol_dn ||
                      (prev > 0.0 && dn < 0.1 * prev && dn * dn * sp->gsum <= tol * prev);
            prev = dn;
            if (!settled) {
                for (int i = 0; i < 3; ++i) {
                    th[i] = a[i] + r[i][SIM_SW_N0 + 1] * n[0] + r[i][SIM_SW_N0 + 2] * n[1] +
                            r[i][SIM_SW_N0 + 3] * n[2];
                }
            }
        }
    } else {
        n[0] = n[1] = n[2] = 0.0;
    }
    v[SIM_SW_N0 + 1] = n[0];
    v[SIM_SW_N0 + 2] = n[1];
    v[SIM_SW_N0 + 3] = n[2];
    double x[4];
    for (int r = 0; r < 4; ++r) {
        const double *row = sp->end[r];
        x[r] = e8[r] + (row[SIM_SW_N0 + 1] * n[0] + row[SIM_SW_N0 + 2] * n[1] +
                        row[SIM_SW_N0 + 3] * n[2]);
    }
    *x1 = (sim_x_t){x[0], x[1], x[2], x[3]};
    return settled;
}

/* The gravity correction of a span [s0, s0 + len] as a cubic, from its node values in v. */
static void sw_npoly(const sim_plant_t *p, const double v[SIM_SW_ROW], double s0, double len,
                     sw_npoly_t *np)
{
    for (int m = 0; m < 4; ++m) {
        double s = 0.0;
        for (int i = 0; i < 4; ++i) {
            s += p->swing_lag[i][m] * v[SIM_SW_N0 + i];
        }
        np->cn[m] = s;
    }
    np->s0 = s0;
    np->len = len;
    np->inv_len = 1.0 / len;
}

static double sw_npoly_at(const sw_npoly_t *np, double s)
{
    const double y = (s - np->s0) * np->inv_len;
    return np->cn[0] + y * (np->cn[1] + y * (np->cn[2] + y * np->cn[3]));
}

/* Output r (0..3) at the end of substep j (from the tick start): table row times v. */
static inline double sw_bnd(const sim_swing_zoh_t *z, int r, uint32_t j, const double v[SIM_SW_ROW])
{
    return sw_dot(z->bnd[r][j], v);
}

/* ---- local Taylor series: the events inside a substep ------------------ */

typedef struct {
    double c[SIM_SW_SERIES_MAX + 1][4]; /* [th_m, w_m, th_h, w_h] by power of sg */
    int deg;
} sw_series_t;

/*
 * The state over [a, a + len] as x(a + sg len) = sum_k c_k sg^k, sg in
 * [0, 1], from x at a: the linear model (motor held, or slipping against
 * the friction fric) driven by the motor torque u_m - fric + u_e exp(-s/T_i)
 * and the human torque tau_H + n(s) (np).  The series of the exponential is
 * carried in the recursion, so the degree covers len / T_i as well.
 */
static void sw_series(const sim_plant_t *p, const sw_tick_t *tk, const sw_npoly_t *np, bool held,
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

static void sw_series_state(const sw_series_t *ts, double sg, sim_x_t *x)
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
typedef double (*sw_fn_t)(const void *ctx, double sg, double *dg);

static double sw_root(sw_fn_t eval, const void *ctx, double g0, double g1)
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
static double sw_reversal_sg(const sw_series_t *ts, double dir)
{
    const double g0 = -dir * ts->c[0][1];
    const double g1 = -dir * sw_series_at(ts, 1, 1.0);
    if (!(g1 >= 0.0)) {
        return 1.0; /* the series and the table disagree at rounding level */
    }
    const sw_rev_ctx_t ctx = {ts, dir};
    return sw_root(sw_rev_fn, &ctx, g0, g1);
}

typedef struct {
    const sim_plant_t *p;
    const sw_tick_t *tk;
    const sw_series_t *ts;
    double a;    /* start of the span, tick time */
    double len;  /* its length */
    double side; /* sign of the net torque at the end */
} sw_brk_ctx_t;

/* side * net - F_s for the held motor: negative while it holds. */
static double sw_brk_fn(const void *ctx, double sg, double *dg)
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

/* A turning point of the slipping motor inside a substep. */
typedef struct {
    double frac;  /* (t_e - substep start) / h */
    double defl;  /* th_m - th_h there */
    double tau_m; /* motor torque there */
    double th_h;  /* (full only) */
    double w_h;   /* (full only) */
} sw_turn_t;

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
static void sw_turning_point(const sim_plant_t *p, const sw_tick_t *tk, const double u[SIM_SW_ROW],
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

/*
 * The velocity changed sign inside substep j (from x0 to x1; v its
 * columns): the turning point from the dense output (sw_turning_point; from
 * the substep's Taylor series when its cells are too coarse), w_m = 0
 * there, stick or slip decided at that instant, and the rest of the substep
 * in the new regime from its Taylor series (the semantics of
 * resolve_reversal, exact instead of RK4).
 */
SIM_COLD static void resolve_reversal_swing(sim_plant_t *p, const sw_tick_t *tk,
                                            const sw_npoly_t *np, const double v[SIM_SW_ROW],
                                            double t0, sim_x_t *x1)
{
    const double h = p->h_s;
    double sg;
    sim_x_t xs;
    double tau_m;
    if (p->swing_fine_ok) {
        sw_turn_t tp;
        sw_turning_point(p, tk, v, (double)p->slip_dir, x1->w_m, true, &tp);
        sg = tp.frac;
        xs = (sim_x_t){tp.th_h + tp.defl, 0.0, tp.th_h, tp.w_h};
        tau_m = tp.tau_m;
    } else { /* substeps too long for the dense output: the substep's series */
        const sim_x_t x0 = {v[SIM_SW_TH_M], v[SIM_SW_W_M], v[SIM_SW_TH_H], v[SIM_SW_W_H]};
        sw_series_t ts;
        sw_series(p, tk, np, false, friction(p), &x0, t0, h, &ts);
        sg = sw_reversal_sg(&ts, (double)p->slip_dir);
        sw_series_state(&ts, sg, &xs);
        xs.w_m = 0.0;
        const double tau = p->cfg.current_tau_s;
        tau_m = p->torque_per_amp_nm *
                (tk->i_cmd + (tau > 0.0 ? tk->di * exp(-(t0 + sg * h) / tau) : 0.0));
    }
    const double ta = t0 + sg * h;
    update_stick(p, &xs, tau_m, 0.0);
    if (sg < 1.0) {
        const double th_m = xs.th_m;
        sw_series_t ts;
        sw_series(p, tk, np, p->stuck, friction(p), &xs, ta, h * (1.0 - sg), &ts);
        sw_series_state(&ts, 1.0, &xs);
        if (p->stuck) {
            xs.th_m = th_m;
            xs.w_m = 0.0;
        }
    }
    /* A second reversal within the same remainder is not resolved: stop at zero. */
    if (!p->stuck && xs.w_m * (double)p->slip_dir < 0.0) {
        xs.w_m = 0.0;
    }
    *x1 = xs;
}

/* Held through substep j but beyond stiction at its end: breakaway instant
 * from the series of the held motor, slip from there (cf. resolve_breakaway). */
SIM_COLD static void resolve_breakaway_swing(sim_plant_t *p, const sw_tick_t *tk,
                                             const sw_npoly_t *np, const sim_x_t *x0, double t0,
                                             sim_x_t *x1)
{
    const double h = p->h_s;
    sw_series_t ts;
    sw_series(p, tk, np, true, 0.0, x0, t0, h, &ts);
    sw_brk_ctx_t ctx = {p, tk, &ts, t0, h, 1.0};
    double d;
    const double net1 = sw_brk_fn(&ctx, 1.0, &d) + p->stiction_nm; /* side = +1: the net torque */
    ctx.side = net1 > 0.0 ? 1.0 : -1.0;
    const double g0 = sw_brk_fn(&ctx, 0.0, &d);
    const double g1 = sw_brk_fn(&ctx, 1.0, &d);
    double sg = 1.0;
    if (g1 > 0.0) {
        sg = g0 < 0.0 ? sw_root(sw_brk_fn, &ctx, g0, g1) : 0.0;
    }
    sim_x_t xs;
    sw_series_state(&ts, sg, &xs);
    xs.th_m = x0->th_m;
    xs.w_m = 0.0;
    p->stuck = false;
    p->slip_dir = ctx.side > 0.0 ? 1 : -1;
    if (sg < 1.0) {
        const double ta = t0 + sg * h;
        sw_series(p, tk, np, false, friction(p), &xs, ta, h * (1.0 - sg), &ts);
        sw_series_state(&ts, 1.0, &xs);
    }
    if (xs.w_m * (double)p->slip_dir < 0.0) {
        xs.w_m = 0.0; /* turned back within the remainder: stop, decide next substep */
    }
    *x1 = xs;
}

/* After substep j from x0 (cf. end_substep). */
static void end_substep_swing(sim_plant_t *p, const sw_tick_t *tk, const sw_npoly_t *np,
                              const double v[SIM_SW_ROW], const sim_x_t *x0, uint32_t j,
                              sim_x_t *x1)
{
    const sim_plant_cfg_t *c = &p->cfg;
    const double t0 = (double)j * p->h_s;
    if (c->coulomb_nm <= 0.0) {
        return;
    }
    if (p->stuck) {
        const double tau_end =
            p->torque_per_amp_nm * (tk->i_cmd + tk->di * p->decay[2u * j + 2u]);
        const double net_end =
            tau_end - c->load_torque_nm - c->stiffness_nm_rad * (x1->th_m - x1->th_h);
        if (fabs(net_end) > p->stiction_nm) {
            resolve_breakaway_swing(p, tk, np, x0, t0, x1);
        }
        return;
    }
    if (x1->w_m * (double)p->slip_dir <= 0.0) {
        if (x0->w_m * (double)p->slip_dir > 0.0) {
            resolve_reversal_swing(p, tk, np, v, t0, x1);
        } else {
            x1->w_m = 0.0; /* broke away but did not move: decide again next substep */
        }
    }
}

/* One substep j of the swinging joint's substep loop (a tick with a friction
 * event the whole-tick path does not take): the substep transition, with
 * the tick's gravity correction (its own collocation when the tick's did
 * not settle), events from the dense output or the substep's series. */
SIM_COLD static void substep_swing(sim_plant_t *p, const sw_tick_t *tk, sim_x_t *x, uint32_t j)
{
    const sim_plant_cfg_t *c = &p->cfg;
    update_stick(p, x, p->torque_per_amp_nm * (tk->i_cmd + tk->di * p->decay[2u * j]), 0.0);
    const sim_x_t x0 = *x;
    double v[SIM_SW_ROW] = {x0.th_m,
                             x0.w_m,
                             x0.th_h,
                             x0.w_h,
                             tk->u_m - friction(p),
                             tk->u_e * p->decay[2u * j],
                             c->human.torque_nm};
    const sim_swing_zoh_t *z = p->stuck ? &p->swing_stuck : &p->swing_slip;
    const double t0 = (double)j * p->h_s;
    const sw_npoly_t *np = &tk->np;
    sw_npoly_t np_sub;
    if (tk->nodes_ok) {
        /* the whole tick's gravity correction (from its event-free
         * trajectory: an event inside the tick moves th_h by < 1e-8 rad
         * before the tick ends, the correction by N'(th) times that) */
        for (int i = 0; i < 4; ++i) {
            v[SIM_SW_N0 + i] = sw_npoly_at(np, t0 + sw_node[i] * p->h_s);
        }
        x->th_m = sw_dot(z->sub.end[0], v);
        x->w_m = sw_dot(z->sub.end[1], v);
        x->th_h = sw_dot(z->sub.end[2], v);
        x->w_h = sw_dot(z->sub.end[3], v);
    } else { /* the substep's own collocation */
        (void)swing_span(p, &z->sub, tk->ref, NULL, SW_SLOW_ROUNDS, v, x);
        sw_npoly(p, v, t0, p->h_s, &np_sub);
        np = &np_sub;
    }
    if (p->stuck) {
        x->th_m = x0.th_m;
        x->w_m = 0.0;
    }
    end_substep_swing(p, tk, np, v, &x0, j, x);
}

/* A velocity reversal of the slipping motor found by tick_swing_reversals. */
typedef struct {
    uint32_t j;  /* the substep it is in */
    double du;   /* the step of motor torque there: -F_c (dir_new - dir) */
    double r[4]; /* the unit step response at the end of substep j */
} sw_event_t;

/*
 * Add du * (unit step response of event e) at the end of substep jb >= e->j
 * to out[r0..r1]: with m = jb - e->j whole substeps after its own, the
 * response is Phi(m h) r + R(m h), and Phi(m h), R(m h) are the state and
 * U_MC columns of the slipping boundary table (composition of LTI steps).
 */
static void sw_event_add(const sim_swing_zoh_t *z, const sw_event_t *e, uint32_t jb, int r0,
                         int r1, double out[4])
{
    const uint32_t m = jb - e->j;
    for (int r = r0; r <= r1; ++r) {
        double s = e->r[r];
        if (m > 0u) {
            const uint32_t b = m - 1u;
            const double *row = z->bnd[r][b];
            s = row[SIM_SW_TH_M] * e->r[0] + row[SIM_SW_W_M] * e->r[1] +
                row[SIM_SW_TH_H] * e->r[2] + row[SIM_SW_W_H] * e->r[3] + row[SIM_SW_U_MC];
        }
        out[r] += e->du * s;
    }
}



/* The gravity correction at the nodes of substep j, from the tick's node values. */
static inline void sw_sub_nodes(const sim_plant_t *p, uint32_t j, const double *n_tick,
                                double *out)
{
    const double(*m)[4] = p->swing_subn[j];
    for (int i = 0; i < 4; ++i) {
        out[i] = m[i][0] * n_tick[0] + m[i][1] * n_tick[1] + m[i][2] * n_tick[2] +
                 m[i][3] * n_tick[3];
    }
}

/* w_m at the end of substep j of the event-free tick, exact, computed once. */
static inline double sw_w_hyp(const sim_swing_zoh_t *z, const double v[SIM_SW_ROW], uint32_t j,
                              double w_ex[])
{
    if (isnan(w_ex[j])) {
        w_ex[j] = sw_dot(z->bnd[1][j], v);
    }
    return w_ex[j];
}

/* The slipping tick's boundary values: the screen's estimate w_est[j] of
 * w_m, good to within margin, and the exact values as far as computed
 * (NAN otherwise). */
typedef struct {
    double w_est[SIM_PLANT_MAX_SUBSTEPS];
    double w_ex[SIM_PLANT_MAX_SUBSTEPS];
    double margin;
} sw_bnd_t;

/*
 * The motor stuck at the turning point tp inside substep j (the rest of the
 * superposed tick is void): held from there, as the substep loop would go
 * on -- the rest of substep j from its Taylor series, then whole held
 * substeps (the held table, the tick's gravity correction at their nodes),
 * with the stick test at each boundary.  Where the motor would break away
 * it stops and leaves the tick to the substep loop from that substep
 * (tk->j_start, tk->x_start; the plant is then held, as the loop expects)
 * and returns false.
 */
SIM_COLD static bool tick_swing_held_rest(sim_plant_t *p, sw_tick_t *tk, const double v[SIM_SW_ROW],
                                 const sw_turn_t *tp, uint32_t j, sim_x_t *x)
{
    const sim_plant_cfg_t *c = &p->cfg;
    const uint32_t n_sub = c->substeps;
    const double h = p->h_s;
    const double k = c->stiffness_nm_rad;
    const double fs = p->stiction_nm;
    const double th_m = tp->th_h + tp->defl;
    sim_x_t xs = {th_m, 0.0, tp->th_h, tp->w_h};
    if (!p->stuck) {
        p->stick_events++;
    }
    p->stuck = true;
    sw_npoly_t np;
    sw_npoly(p, v, 0.0, c->tick_s, &np);
    if (tp->frac < 1.0) {
        const double t_e = ((double)j + tp->frac) * h;
        sw_series_t ts;
        sw_series(p, tk, &np, true, 0.0, &xs, t_e, h * (1.0 - tp->frac), &ts);
        sw_series_state(&ts, 1.0, &xs);
        xs.th_m = th_m;
        xs.w_m = 0.0;
    }
    const sim_swing_span_t *sub = &p->swing_stuck.sub;
    for (uint32_t b = j + 1u; b < n_sub; ++b) {
        const double net0 = p->torque_per_amp_nm * (tk->i_cmd + tk->di * p->decay[2u * b]) -
                            c->load_torque_nm - k * (th_m - xs.th_h);
        double u[SIM_SW_ROW] = {th_m, 0.0, xs.th_h, xs.w_h, 0.0, 0.0, c->human.torque_nm};
        sw_sub_nodes(p, b, &v[SIM_SW_N0], &u[SIM_SW_N0]);
        u[SIM_SW_ROW - 1] = 0.0;
        const double th_h1 = sw_dot(sub->end[2], u);
        const double w_h1 = sw_dot(sub->end[3], u);
        const double net1 = p->torque_per_amp_nm * (tk->i_cmd + tk->di * p->decay[2u * b + 2u]) -
                            c->load_torque_nm - k * (th_m - th_h1);
        if (fabs(net0) > fs || fabs(net1) > fs) {
            tk->j_start = b; /* it breaks away in or at the start of substep b */
            tk->x_start = xs;
            return false;
        }
        xs.th_h = th_h1;
        xs.w_h = w_h1;
    }
    *x = xs;
    return true;
}

/*
 * Velocity reversals of a slipping motor within the tick, by superposition:
 * the model is linear between friction events and a reversal slip -> slip
 * only changes the friction, a step of -F_c (dir_new - dir) at the turning
 * point t_e.  So x(s) = x_hyp(s) + sum_e du_e R(s - t_e), x_hyp the
 * event-free tick of the tables and R the unit step response.  A turning
 * point is located in its substep from the superposed state at the
 * substep's start: the exact dense output swing_fine (SIM_SW_FINE points)
 * brackets it, a cubic Hermite through the two points around it (values
 * and accelerations) gives the instant, and another through the spring
 * deflection decides stick or slip there.  Over h / SIM_SW_FINE the
 * Hermite is good to ~1e-10 rad/s even just after a 5 A current step,
 * which moves t_e by ~1e-12 s.  The boundary checks use the screen's
 * estimates where they are clear by its margin, exact values elsewhere.
 * When the motor sticks at a turning point, tick_swing_held_rest goes on.
 * Returns false, state untouched, on anything else (a second reversal
 * inside one substep, a start from rest that does not move, more than
 * SW_MAX_EVENTS): the substep loop takes the tick.
 */
static bool tick_swing_reversals(sim_plant_t *p, sw_tick_t *tk, const double v[SIM_SW_ROW],
                                 const sim_x_t *x_hyp, sw_bnd_t *bd, uint32_t j_first,
                                 sim_x_t *x)
{
    const sim_plant_cfg_t *c = &p->cfg;
    const uint32_t n_sub = c->substeps;
    const double fc = c->coulomb_nm;
    const double k = c->stiffness_nm_rad;
    const sim_swing_zoh_t *z = &p->swing_slip;
    sw_event_t ev[SW_MAX_EVENTS];
    int n_ev = 0;
    double dir = (double)p->slip_dir;
    for (uint32_t j = j_first; j < n_sub; ++j) {
        /* after a single reversal: its step -F_c (dir_new - dir) = -2 F_c dir_new
         * slows the new motion by 2 F_c R_w(s - t_e), R_w positive and
         * increasing (checked at init): at most 2 F_c R_w((j - j_e + 1) h) */
        if (n_ev == 1 && p->swing_step_mono &&
            bd->w_est[j] * dir - 2.0 * fc * p->swing_step_w[j - ev[0].j] > bd->margin) {
            continue; /* clear */
        }
        double ev_w[4] = {0.0, 0.0, 0.0, 0.0};
        for (int e = 0; e < n_ev; ++e) {
            sw_event_add(z, &ev[e], j, 1, 1, ev_w);
        }
        if ((bd->w_est[j] + ev_w[1]) * dir > bd->margin) {
            continue; /* clear */
        }
        double w = sw_w_hyp(z, v, j, bd->w_ex) + ev_w[1];
        if (w * dir > 0.0) {
            continue;
        }
        if (n_ev == SW_MAX_EVENTS) {
            return false;
        }
        /* the superposed state at the start of substep j */
        double xa[4];
        if (j == j_first) {
            xa[0] = tk->x_start.th_m;
            xa[1] = tk->x_start.w_m;
            xa[2] = tk->x_start.th_h;
            xa[3] = tk->x_start.w_h;
        } else {
            xa[0] = sw_bnd(z, 0, j - 1u, v);
            xa[1] = sw_w_hyp(z, v, j - 1u, bd->w_ex);
            xa[2] = sw_bnd(z, 2, j - 1u, v);
            xa[3] = sw_bnd(z, 3, j - 1u, v);
            for (int e = 0; e < n_ev; ++e) {
                sw_event_add(z, &ev[e], j - 1u, 0, 3, xa);
            }
        }
        if (!(xa[1] * dir > 0.0)) {
            return false; /* started from rest and did not move: the substep loop decides */
        }
        const double u_mc = tk->u_m - fc * dir;
        const double e0 = tk->u_e * p->decay[2u * j];
        double u[SIM_SW_ROW] = {xa[0], xa[1], xa[2], xa[3], u_mc, e0, c->human.torque_nm};
        sw_sub_nodes(p, j, &v[SIM_SW_N0], &u[SIM_SW_N0]);
        u[SIM_SW_ROW - 1] = 0.0;
        sw_turn_t tp;
        sw_turning_point(p, tk, u, dir, w, false, &tp);
        const double net = tp.tau_m - c->load_torque_nm - k * tp.defl;
        if (fabs(net) <= p->stiction_nm) { /* it sticks: the rest of the tick held */
            sw_turning_point(p, tk, u, dir, w, true, &tp);
            return tick_swing_held_rest(p, tk, v, &tp, j, x);
        }
        const double dir_new = net > 0.0 ? 1.0 : -1.0;
        if (dir_new == dir) {
            return false;
        }
        sw_event_t *ev_new = &ev[n_ev];
        ev_new->j = j;
        ev_new->du = -fc * (dir_new - dir);
        const double sg = 1.0 - tp.frac; /* (t_end - t_e) / h */
        {
            const double *top = p->swing_step[p->swing_step_deg];
            double rr[4] = {top[0], top[1], top[2], top[3]};
            for (int m = p->swing_step_deg - 1; m >= 0; --m) {
                const double *cm_ = p->swing_step[m];
                for (int r = 0; r < 4; ++r) { /* four independent chains */
                    rr[r] = rr[r] * sg + cm_[r];
                }
            }
            for (int r = 0; r < 4; ++r) {
                ev_new->r[r] = rr[r];
            }
        }
        w += ev_new->du * ev_new->r[1];
        ++n_ev;
        dir = dir_new;
        if (!(w * dir > 0.0)) {
            return false; /* turned back again inside the substep */
        }
    }
    double s[4] = {x_hyp->th_m, x_hyp->w_m, x_hyp->th_h, x_hyp->w_h};
    for (int e = 0; e < n_ev; ++e) {
        sw_event_add(z, &ev[e], n_sub - 1u, 0, 3, s);
    }
    *x = (sim_x_t){s[0], s[1], s[2], s[3]};
    p->stuck = false;
    p->slip_dir = dir > 0.0 ? 1 : -1;
    return true;
}

/*
 * The whole tick at once (the analogue of tick_exact_fast), the stick or
 * slip decision of the tick start already made: accepted when the substep
 * loop would see no friction event at the substep boundaries -- a held
 * motor stays within stiction at every boundary, a slipping one keeps the
 * sign of its velocity -- or only reversals tick_swing_reversals takes.
 * Returns false, state untouched, when the substep loop must run instead
 * (then tk->j_start, tk->x_start say where it may start).
 */
static bool tick_swing_whole(sim_plant_t *p, sw_tick_t *tk, sim_x_t *x)
{
    const sim_plant_cfg_t *c = &p->cfg;
    const uint32_t n_sub = c->substeps;
    const bool held = p->stuck;
    const sim_swing_zoh_t *z = held ? &p->swing_stuck : &p->swing_slip;
    double v[SIM_SW_ROW] = {x->th_m, x->w_m,        x->th_h,           x->w_h,
                             tk->u_m - friction(p), tk->u_e, c->human.torque_nm};
    sim_x_t x1;
    tk->j_start = 0u;
    tk->x_start = *x;
    if (!swing_span(p, &z->tick, tk->ref, tk->guess, SW_FAST_ROUNDS, v, &x1)) {
        return false;
    }
    tk->nodes_ok = true;
    for (int i = 0; i < 4; ++i) {
        tk->nodes[i] = v[SIM_SW_N0 + i];
    }
    if (c->coulomb_nm <= 0.0) {
        *x = x1;
        return true;
    }
    const double k = c->stiffness_nm_rad;
    if (held) {
        double th_b[SIM_PLANT_MAX_SUBSTEPS];
        for (uint32_t j = 0; j < n_sub; ++j) {
            th_b[j] = sw_dot(z->bnd[2][j], v);
        }
        for (uint32_t j = 0; j < n_sub; ++j) {
            const double net = p->torque_per_amp_nm * (tk->i_cmd + tk->di * p->decay[2u * j + 2u]) -
                               c->load_torque_nm - k * (x->th_m - th_b[j]);
            if (fabs(net) > p->stiction_nm) {
                if (j > 0u) { /* held until substep j: the substep loop starts there */
                    tk->j_start = j;
                    tk->x_start.th_h = th_b[j - 1u];
                    tk->x_start.w_h = sw_dot(z->bnd[3][j - 1u], v);
                }
                return false;
            }
        }
        x->th_h = x1.th_h; /* the motor stays where it is held */
        x->w_h = x1.w_h;
        return true;
    }
    const double dir = (double)p->slip_dir;
    /*
     * Screen of the boundary checks.  w_m = S + u_e psi, psi the response
     * to the decaying torque (tabulated) and S the rest, which has no fast
     * input: |S - chord| <= L^2 / 8 max|S''|, S'' = -(C_M S' + k (S - w_h,S)) / I_M,
     * taken as twice its larger end value (S'' changes by a fraction
     * (rate L)^2 / 8 ~ 1e-2 over the tick).  Boundaries the screen clears
     * with that margin need no exact value.
     */
    const double cm = c->damping_nms_rad;
    const double u_mc = v[SIM_SW_U_MC];
    const double u_e = tk->u_e;
    const double s_end = x1.w_m - u_e * p->swing_psi_end[0];
    const double ds0 = (u_mc - cm * x->w_m - k * (x->th_m - x->th_h)) * p->inv_inertia;
    const double dds0 = -(cm * ds0 + k * (x->w_m - x->w_h)) * p->inv_inertia;
    const double ds1 =
        (u_mc - cm * s_end - k * (x1.th_m - x1.th_h - u_e * p->swing_psi_end[1])) * p->inv_inertia;
    const double dds1 =
        -(cm * ds1 + k * (s_end - (x1.w_h - u_e * p->swing_psi_end[2]))) * p->inv_inertia;
    const double len = c->tick_s;
    const double dds_max = fabs(dds0) > fabs(dds1) ? fabs(dds0) : fabs(dds1);
    sw_bnd_t bd;
    bd.margin = 0.25 * len * len * dds_max + 1e-12 * (fabs(x->w_m) + fabs(s_end)) + 1e-15;
    const double w0 = x->w_m;
    const double chord = (s_end - w0) * p->swing_inv_sub;
    /* first a bound of the estimates over all boundaries: the chord is
     * linear, and 0 <= psi_j <= psi_max (checked at init) */
    const double c1 = (w0 + chord) * dir;
    const double cn = s_end * dir;
    const double ue = u_e * dir;
    const double lower =
        (c1 < cn ? c1 : cn) + (p->swing_psi_pos ? (ue < 0.0 ? ue : 0.0) * p->swing_psi_max : -(double)INFINITY);
    if (lower > bd.margin) {
        *x = x1;
        return true;
    }
    double w_min = INFINITY;
    double w_lin = w0;
    for (uint32_t j = 0; j < n_sub; ++j) {
        w_lin += chord;
        const double w = w_lin + u_e * p->swing_psi[j];
        bd.w_est[j] = w;
        const double wd = w * dir;
        w_min = wd < w_min ? wd : w_min;
    }
    if (w_min > bd.margin) {
        *x = x1;
        return true;
    }
    for (uint32_t j = 0; j < n_sub; ++j) {
        bd.w_ex[j] = NAN;
    }
    for (uint32_t j = 0; j < n_sub; ++j) {
        if (bd.w_est[j] * dir > bd.margin || sw_w_hyp(z, v, j, bd.w_ex) * dir > 0.0) {
            continue;
        }
        if (j > 0u) { /* exact up to substep j: the substep loop can start there */
            tk->j_start = j;
            tk->x_start = (sim_x_t){sw_dot(z->bnd[0][j - 1u], v), sw_w_hyp(z, v, j - 1u, bd.w_ex),
                                    sw_dot(z->bnd[2][j - 1u], v), sw_dot(z->bnd[3][j - 1u], v)};
        }
        return p->swing_superpose && tick_swing_reversals(p, tk, v, &x1, &bd, j, x);
    }
    *x = x1;
    return true;
}

/* One tick of the swinging joint with the exact integrator. */
static void step_swing(sim_plant_t *p, double i_cmd, sim_x_t *x)
{
    const sim_plant_cfg_t *c = &p->cfg;
    sw_tick_t tk; /* field by field: clearing the whole struct costs more than the tick */
    tk.i_cmd = i_cmd;
    tk.di = p->current_a - i_cmd;
    tk.u_m = p->torque_per_amp_nm * i_cmd - c->load_torque_nm;
    tk.u_e = p->torque_per_amp_nm * tk.di;
    /* the gravity series' reference: kept while th_h stays within 1.5e-2
     * of it (the nodes of a tick then within ~3e-2), else made anew here
     * (sine and cosine from libm: no drift) */
    if (c->human.mgl_nm > 0.0 &&
        !(p->swing_gref_ok && fabs(x->th_h - p->swing_gref.th) <= 1.5e-2)) {
        sw_ref_set(&p->swing_gref, x->th_h, sin(x->th_h), cos(x->th_h));
        p->swing_gref_ok = true;
    }
    tk.ref = &p->swing_gref;
    /* prediction of the gravity correction at the nodes: the last tick's
     * cubic, extrapolated (only when this tick continues it) */
    tk.guess = NULL;
    tk.nodes_ok = false;
    if (p->swing_nodes_ok && x->th_h == p->swing_th_end) {
        const double *q = p->swing_nodes;
        for (int i = 0; i < 3; ++i) {
            const double *e = p->swing_extrap[i];
            tk.guess_n[i] = e[0] * q[0] + e[1] * q[1] + e[2] * q[2] + e[3] * q[3];
        }
        tk.guess = tk.guess_n;
    }
    /* the stick or slip decision substep 0 makes first (it repeats it, same
     * result; moving with friction: just the direction) */
    if (c->coulomb_nm > 0.0 && x->w_m != 0.0) {
        p->stuck = false;
        p->slip_dir = x->w_m > 0.0 ? 1 : -1;
    } else {
        update_stick(p, x, p->torque_per_amp_nm * (i_cmd + tk.di * p->decay[0]), 0.0);
    }
    if (!tick_swing_whole(p, &tk, x)) {
        if (tk.nodes_ok) { /* the event-free tick's gravity correction, for the substeps */
            double v[SIM_SW_ROW] = {0.0};
            for (int i = 0; i < 4; ++i) {
                v[SIM_SW_N0 + i] = tk.nodes[i];
            }
            sw_npoly(p, v, 0.0, c->tick_s, &tk.np);
        }
        *x = tk.x_start;
        for (uint32_t j = tk.j_start; j < c->substeps; ++j) {
            substep_swing(p, &tk, x, j);
        }
    }
    p->swing_nodes_ok = tk.nodes_ok;
    if (tk.nodes_ok) {
        memcpy(p->swing_nodes, tk.nodes, sizeof p->swing_nodes);
    }
    p->swing_th_end = x->th_h;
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
        fill_tick_inputs(p, i_cmd, &in);
        if (!tick_exact_fast(p, &in, &x)) {
            fill_exact_inputs(p, &in);
            for (uint32_t j = 0; j < c->substeps; ++j) {
                substep_exact(p, &x, &in, j);
            }
        }
    } else if (p->swing_exact) {
        step_swing(p, i_cmd, &x);
    } else {
        fill_tick_inputs(p, i_cmd, &in);
        for (uint32_t j = 0; j < c->substeps; ++j) {
            substep_rk4(p, &x, &in, j);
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
}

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
