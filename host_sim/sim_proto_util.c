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

int sim_run_zero_torque_window(const sim_params_t *prm, sim_control_t control,
                               const sim_human_t *human, double discard_s, double average_s,
                               FILE *csv, sim_window_t *w, sim_health_t *health)
{
    sim_loop_t l;
    int rc = sim_loop_init(&l, prm, human);
    if (rc != SIM_OK) {
        return rc;
    }
    sim_start_steady_motion(&l, control, sim_plant_source_theta_rad(human, 0.0),
                            sim_plant_source_omega_rad_s(human, 0.0));
    rc = sim_loop_enable(&l, control, FJA_MODE_ZERO_TORQUE);
    if (rc != SIM_OK) {
        return rc;
    }
    const uint64_t n_discard = sim_ticks_for(&l, discard_s);
    const uint64_t n_avg = sim_ticks_for(&l, average_s);
    double sum = 0.0, sum_sq = 0.0, sum_err = 0.0;
    sim_sample_t s;
    for (uint64_t n = 0; n < n_discard + n_avg; ++n) {
        /* the reading the firmware is about to latch, at the sample's instant */
        const double read_err = n >= n_discard ? sim_plant_joint_reading_error_rad(&l.plant) : 0.0;
        sim_loop_tick(&l, &s);
        sim_health_add(health, &s);
        if (n >= n_discard) {
            sum += s.tau_a_nm;
            sum_sq += s.tau_a_nm * s.tau_a_nm;
            sum_err += read_err;
            if (csv != NULL) {
                fprintf(csv, "%s,%.6f,%.9g,%.9g\n", sim_control_name(control), s.t_s,
                        s.theta_h_rad, s.tau_a_nm);
            }
        }
    }
    const double inv = n_avg > 0u ? 1.0 / (double)n_avg : 0.0;
    *w = (sim_window_t){
        .tau_a_mean = sum * inv, .tau_a_mean_sq = sum_sq * inv, .read_err_mean_rad = sum_err * inv};
    return SIM_OK;
}
