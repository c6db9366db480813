/*
 * sim_plant.c - flexible joint actuator plant (see sim_plant.h).
 */
#include "sim_plant.h"

#include <math.h>
#include <stddef.h>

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

void sim_plant_step(sim_plant_t *p, double current_cmd_a)
{
    const sim_plant_cfg_t *c = &p->cfg;
    const double lim = c->current_limit_a;
    const double i_cmd = isfinite(current_cmd_a) ? fmin(fmax(current_cmd_a, -lim), lim) : 0.0;
    sim_tick_in_t in;
    fill_tick_inputs(p, i_cmd, &in);
    sim_x_t x = {p->theta_m_rad, p->omega_m_rad_s, p->theta_h_rad, p->omega_h_rad_s};
    if (p->exact) {
        if (!tick_exact_fast(p, &in, &x)) {
            fill_exact_inputs(p, &in);
            for (uint32_t j = 0; j < c->substeps; ++j) {
                substep_exact(p, &x, &in, j);
            }
        }
    } else {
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
