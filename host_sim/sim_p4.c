/*
 * sim_p4.c - P4, transparency while the joint moves (a knee swing).
 */
#include <math.h>
#include <stddef.h>

#include "sim_proto_util.h"
#include "sim_protocols.h"

static int run_row(const sim_params_t *prm, sim_control_t control, double *rms,
                   sim_health_t *health, FILE *csv)
{
    const sim_human_t human = {.kind = SIM_HUMAN_POSITION,
                               .theta0_rad = 0.0,
                               .amplitude_rad = prm->p4_amplitude_rad,
                               .freq_hz = prm->p4_freq_hz};
    sim_loop_t l;
    int rc = sim_loop_init(&l, prm, &human);
    if (rc != SIM_OK) {
        return rc;
    }
    sim_start_steady_motion(&l, control, sim_plant_source_theta_rad(&human, 0.0),
                            sim_plant_source_omega_rad_s(&human, 0.0));
    rc = sim_loop_enable(&l, control, FJA_MODE_ZERO_TORQUE);
    if (rc != SIM_OK) {
        return rc;
    }
    const uint64_t n_discard = sim_ticks_for(&l, prm->p4_discard_s);
    const uint64_t n_avg = sim_ticks_for(&l, prm->p4_average_s);
    double sum_sq = 0.0;
    sim_sample_t s;
    for (uint64_t n = 0; n < n_discard + n_avg; ++n) {
        sim_loop_tick(&l, &s);
        sim_health_add(health, &s);
        if (n >= n_discard) {
            sum_sq += s.tau_a_nm * s.tau_a_nm;
            if (csv != NULL) {
                fprintf(csv, "%s,%.6f,%.9g,%.9g\n", sim_control_name(control), s.t_s, s.theta_h_rad,
                        s.tau_a_nm);
            }
        }
    }
    *rms = n_avg > 0u ? sqrt(sum_sq / (double)n_avg) : 0.0;
    return SIM_OK;
}

int sim_p4_run(const sim_params_t *prm, sim_p4_result_t *res, FILE *csv)
{
    if (prm == NULL || res == NULL) {
        return SIM_ERR_NULL;
    }
    *res = (sim_p4_result_t){0};
    sim_health_start(&res->health_none);
    sim_health_start(&res->health_full);
    if (csv != NULL) {
        fputs("control,t_s,theta_h_rad,tau_a_nm\n", csv);
    }
    int rc = run_row(prm, SIM_CONTROL_NONE, &res->rms_none, &res->health_none, csv);
    if (rc == SIM_OK) {
        rc = run_row(prm, SIM_CONTROL_FULL, &res->rms_full, &res->health_full, csv);
    }
    return rc;
}
