// SPDX-License-Identifier: Apache-2.0
/*
 * sim_proto_util.c - helpers shared by the protocol modules.
 */
#include "sim_proto_util.h"

#include <math.h>

uint64_t sim_ticks_for(const sim_loop_t *l, double duration_s)
{
    const double n = duration_s / l->plant.cfg.tick_s;
    return n > 0.0 ? (uint64_t)llround(n) : 0u;
}

void sim_health_start(sim_health_t *h)
{
    *h = (sim_health_t){.fault = 0u, .max_abs_tau_nm = 0.0, .finite = true};
}

void sim_health_add(sim_health_t *h, const sim_sample_t *s)
{
    h->fault |= s->fault;
    if (!isfinite(s->tau_a_nm)) {
        h->finite = false;
        return;
    }
    h->max_abs_tau_nm = fmax(h->max_abs_tau_nm, fabs(s->tau_a_nm));
}

void sim_health_merge(sim_health_t *a, const sim_health_t *b)
{
    a->fault |= b->fault;
    a->finite = a->finite && b->finite;
    a->max_abs_tau_nm = fmax(a->max_abs_tau_nm, b->max_abs_tau_nm);
}

bool sim_health_stable(const sim_health_t *h, double bound_nm)
{
    return h->fault == 0u && h->finite && h->max_abs_tau_nm < bound_nm;
}

void sim_start_steady_motion(sim_loop_t *l, sim_control_t control, double theta_h_rad,
                             double omega_rad_s)
{
    const sim_plant_cfg_t *c = &l->plant.cfg;
    double defl = 0.0;
    if (control == SIM_CONTROL_NONE) {
        const double s = (omega_rad_s > 0.0) - (omega_rad_s < 0.0);
        defl = -(c->load_torque_nm + c->damping_nms_rad * omega_rad_s + c->coulomb_nm * s) /
               c->stiffness_nm_rad;
    }
    sim_plant_set_motor(&l->plant, theta_h_rad + defl, omega_rad_s);
}

void sim_effort_start(sim_effort_t *e)
{
    *e = (sim_effort_t){.cmd_rms_nm = 0.0};
}

void sim_effort_merge(sim_effort_t *a, const sim_effort_t *b)
{
    a->ticks += b->ticks;
    a->clip_ticks += b->clip_ticks;
    a->var_sum += b->var_sum;
    a->cmd_rms_worst_nm = fmax(a->cmd_rms_worst_nm, b->cmd_rms_worst_nm);
    const double inv = a->ticks > 0u ? 1.0 / (double)a->ticks : 0.0;
    a->cmd_rms_nm = sqrt(a->var_sum * inv);
    a->clip_frac = (double)a->clip_ticks * inv;
}

bool sim_sample_at_limit(const sim_loop_t *l, const sim_sample_t *s)
{
    return (s->status & FJA_STATUS_TORQUE_CLIPPED) != 0u ||
           fabs(s->current_applied_a) >= l->plant.cfg.current_limit_a;
}

/* Sums about a reference value (the window's first sample), so that the
 * variance of a signal with a large mean does not cancel. */
typedef struct {
    double ref, sum, sum_sq;
    uint64_t n;
} shifted_sum_t;

static void shifted_add(shifted_sum_t *a, double x)
{
    if (a->n == 0u) {
        a->ref = x;
    }
    const double d = x - a->ref;
    a->sum += d;
    a->sum_sq += d * d;
    a->n++;
}

static double shifted_var(const shifted_sum_t *a)
{
    if (a->n == 0u) {
        return 0.0;
    }
    const double m = a->sum / (double)a->n;
    return fmax(a->sum_sq / (double)a->n - m * m, 0.0);
}

int sim_run_zero_torque_window(const sim_params_t *prm, sim_control_t control,
                               const sim_human_t *human, double discard_s, double average_s,
                               FILE *csv, sim_window_t *w, sim_health_t *health)
{
    sim_loop_t l;
    int rc = sim_loop_init(&l, prm, human);
    if (rc != FJA_OK) {
        return rc;
    }
    sim_start_steady_motion(&l, control, sim_plant_source_theta_rad(human, 0.0),
                            sim_plant_source_omega_rad_s(human, 0.0));
    rc = sim_loop_enable(&l, control, FJA_MODE_ZERO_TORQUE);
    if (rc != FJA_OK) {
        return rc;
    }
    const uint64_t n_discard = sim_ticks_for(&l, discard_s);
    const uint64_t n_avg = sim_ticks_for(&l, average_s);
    /* motor torque at the output per ampere */
    const double nm_per_a = l.plant.cfg.gear_ratio * l.plant.cfg.torque_constant_nm_a;
    double sum = 0.0, sum_sq = 0.0, sum_err = 0.0, sum_err_m = 0.0;
    shifted_sum_t tau = {0}, cmd = {0};
    uint64_t clip = 0u;
    sim_sample_t s;
    for (uint64_t n = 0; n < n_discard + n_avg; ++n) {
        /* the reading the firmware is about to latch, at the sample's instant */
        const double read_err = n >= n_discard ? sim_plant_joint_reading_error_rad(&l.plant) : 0.0;
        const double read_err_m =
            n >= n_discard ? sim_plant_motor_reading_error_rad(&l.plant) : 0.0;
        sim_loop_tick(&l, &s);
        sim_health_add(health, &s);
        if (n >= n_discard) {
            const double cmd_nm = s.current_cmd_a * nm_per_a;
            sum += s.tau_a_nm;
            sum_sq += s.tau_a_nm * s.tau_a_nm;
            sum_err += read_err;
            sum_err_m += read_err_m;
            shifted_add(&tau, s.tau_a_nm);
            shifted_add(&cmd, cmd_nm);
            clip += sim_sample_at_limit(&l, &s) ? 1u : 0u;
            if (csv != NULL) {
                fprintf(csv, "%s,%.6f,%.9g,%.9g,%.9g\n", sim_control_name(control), s.t_s,
                        s.theta_h_rad, s.tau_a_nm, cmd_nm);
            }
        }
    }
    const double inv = n_avg > 0u ? 1.0 / (double)n_avg : 0.0;
    *w = (sim_window_t){.tau_a_mean = sum * inv,
                        .tau_a_mean_sq = sum_sq * inv,
                        .tau_a_ac_rms = sqrt(shifted_var(&tau)),
                        .read_err_mean_rad = sum_err * inv,
                        .motor_read_err_mean_rad = sum_err_m * inv};
    const double var = shifted_var(&cmd);
    const sim_effort_t one = {.cmd_rms_worst_nm = sqrt(var),
                              .clip_ticks = clip,
                              .ticks = n_avg,
                              .var_sum = var * (double)n_avg};
    sim_effort_start(&w->effort);
    sim_effort_merge(&w->effort, &one);
    return FJA_OK;
}
