/*
 * sim_plant_swing_tick.c - swinging joint, exact integrator: events, the whole tick and the substep loop.
 */
#include "sim_plant_swing.h"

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
        plant_sw_turning_point(p, tk, v, (double)p->slip_dir, x1->w_m, true, &tp);
        sg = tp.frac;
        xs = (sim_x_t){tp.th_h + tp.defl, 0.0, tp.th_h, tp.w_h};
        tau_m = tp.tau_m;
    } else { /* substeps too long for the dense output: the substep's series */
        const sim_x_t x0 = {v[SIM_SW_TH_M], v[SIM_SW_W_M], v[SIM_SW_TH_H], v[SIM_SW_W_H]};
        sw_series_t ts;
        plant_sw_series(p, tk, np, false, plant_friction(p), &x0, t0, h, &ts);
        sg = plant_sw_reversal_sg(&ts, (double)p->slip_dir);
        plant_sw_series_state(&ts, sg, &xs);
        xs.w_m = 0.0;
        const double tau = p->cfg.current_tau_s;
        tau_m = p->torque_per_amp_nm *
                (tk->i_cmd + (tau > 0.0 ? tk->di * exp(-(t0 + sg * h) / tau) : 0.0));
    }
    const double ta = t0 + sg * h;
    plant_update_stick(p, &xs, tau_m, 0.0);
    if (sg < 1.0) {
        const double th_m = xs.th_m;
        sw_series_t ts;
        plant_sw_series(p, tk, np, p->stuck, plant_friction(p), &xs, ta, h * (1.0 - sg), &ts);
        plant_sw_series_state(&ts, 1.0, &xs);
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
    plant_sw_series(p, tk, np, true, 0.0, x0, t0, h, &ts);
    sw_brk_ctx_t ctx = {p, tk, &ts, t0, h, 1.0};
    double d;
    const double net1 = plant_sw_brk_fn(&ctx, 1.0, &d) + p->stiction_nm; /* side = +1: the net torque */
    ctx.side = net1 > 0.0 ? 1.0 : -1.0;
    const double g0 = plant_sw_brk_fn(&ctx, 0.0, &d);
    const double g1 = plant_sw_brk_fn(&ctx, 1.0, &d);
    double sg = 1.0;
    if (g1 > 0.0) {
        sg = g0 < 0.0 ? plant_sw_root(plant_sw_brk_fn, &ctx, g0, g1) : 0.0;
    }
    sim_x_t xs;
    plant_sw_series_state(&ts, sg, &xs);
    xs.th_m = x0->th_m;
    xs.w_m = 0.0;
    p->stuck = false;
    p->slip_dir = ctx.side > 0.0 ? 1 : -1;
    if (sg < 1.0) {
        const double ta = t0 + sg * h;
        plant_sw_series(p, tk, np, false, plant_friction(p), &xs, ta, h * (1.0 - sg), &ts);
        plant_sw_series_state(&ts, 1.0, &xs);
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
    plant_update_stick(p, x, p->torque_per_amp_nm * (tk->i_cmd + tk->di * p->decay[2u * j]), 0.0);
    const sim_x_t x0 = *x;
    double v[SIM_SW_ROW] = {x0.th_m,
                             x0.w_m,
                             x0.th_h,
                             x0.w_h,
                             tk->u_m - plant_friction(p),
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
            v[SIM_SW_N0 + i] = plant_sw_npoly_at(np, t0 + plant_sw_node[i] * p->h_s);
        }
        x->th_m = sw_dot(z->sub.end[0], v);
        x->w_m = sw_dot(z->sub.end[1], v);
        x->th_h = sw_dot(z->sub.end[2], v);
        x->w_h = sw_dot(z->sub.end[3], v);
    } else { /* the substep's own collocation */
        (void)plant_swing_span(p, &z->sub, tk->ref, NULL, SW_SLOW_ROUNDS, v, x);
        plant_sw_npoly(p, v, t0, p->h_s, &np_sub);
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
    plant_sw_npoly(p, v, 0.0, c->tick_s, &np);
    if (tp->frac < 1.0) {
        const double t_e = ((double)j + tp->frac) * h;
        sw_series_t ts;
        plant_sw_series(p, tk, &np, true, 0.0, &xs, t_e, h * (1.0 - tp->frac), &ts);
        plant_sw_series_state(&ts, 1.0, &xs);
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
        plant_sw_turning_point(p, tk, u, dir, w, false, &tp);
        const double net = tp.tau_m - c->load_torque_nm - k * tp.defl;
        if (fabs(net) <= p->stiction_nm) { /* it sticks: the rest of the tick held */
            plant_sw_turning_point(p, tk, u, dir, w, true, &tp);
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
                             tk->u_m - plant_friction(p), tk->u_e, c->human.torque_nm};
    sim_x_t x1;
    tk->j_start = 0u;
    tk->x_start = *x;
    if (!plant_swing_span(p, &z->tick, tk->ref, tk->guess, SW_FAST_ROUNDS, v, &x1)) {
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
void plant_step_swing(sim_plant_t *p, double i_cmd, sim_x_t *x)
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
        plant_sw_ref_set(&p->swing_gref, x->th_h, sin(x->th_h), cos(x->th_h));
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
        plant_update_stick(p, x, p->torque_per_amp_nm * (i_cmd + tk.di * p->decay[0]), 0.0);
    }
    if (!tick_swing_whole(p, &tk, x)) {
        if (tk.nodes_ok) { /* the event-free tick's gravity correction, for the substeps */
            double v[SIM_SW_ROW] = {0.0};
            for (int i = 0; i < 4; ++i) {
                v[SIM_SW_N0 + i] = tk.nodes[i];
            }
            plant_sw_npoly(p, v, 0.0, c->tick_s, &tk.np);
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
