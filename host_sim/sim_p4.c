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
    sim_window_t w;
    const int rc = sim_run_zero_torque_window(prm, control, &human, prm->p4_discard_s,
                                              prm->p4_average_s, csv, &w, health);
    if (rc != SIM_OK) {
        return rc;
    }
    *rms = sqrt(w.tau_a_mean_sq);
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
