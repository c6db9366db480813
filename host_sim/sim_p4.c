/*
 * sim_p4.c - P4, transparency while the joint moves (a knee swing), and the
 * stability verdict of P5 and P6 (a zero-torque hold and P4).
 */
#include <math.h>
#include <stddef.h>

#include "sim_proto_util.h"
#include "sim_protocols.h"

static int run_row(const sim_params_t *prm, sim_control_t control, double *rms,
                   sim_effort_t *effort, sim_health_t *health, FILE *csv)
{
    const sim_human_t human = {.kind = SIM_HUMAN_POSITION,
                               .theta0_rad = 0.0,
                               .amplitude_rad = prm->p4_amplitude_rad,
                               .freq_hz = prm->p4_freq_hz};
    sim_window_t w;
    const int rc = sim_run_zero_torque_window(prm, control, &human, prm->p4_discard_s,
                                              prm->p4_average_s, csv, &w, health);
    if (rc != FJA_OK) {
        return rc;
    }
    *rms = sqrt(w.tau_a_mean_sq);
    *effort = w.effort;
    return FJA_OK;
}

int sim_p4_run(const sim_params_t *prm, sim_p4_result_t *res, FILE *csv)
{
    if (prm == NULL || res == NULL) {
        return FJA_ERR_NULL;
    }
    *res = (sim_p4_result_t){0};
    sim_health_start(&res->health_none);
    sim_health_start(&res->health_full);
    if (csv != NULL) {
        fputs("control,t_s,theta_h_rad,tau_a_nm,cmd_nm\n", csv);
    }
    sim_effort_t effort_none;
    int rc = run_row(prm, SIM_CONTROL_NONE, &res->rms_none, &effort_none, &res->health_none, csv);
    if (rc == FJA_OK) {
        rc = run_row(prm, SIM_CONTROL_FULL, &res->rms_full, &res->effort_full, &res->health_full,
                     csv);
    }
    return rc;
}

int sim_stability_run(const sim_params_t *prm, sim_stability_t *stab)
{
    if (prm == NULL || stab == NULL) {
        return FJA_ERR_NULL;
    }
    *stab = (sim_stability_t){.p4_ratio = NAN};
    sim_health_start(&stab->health);
    const sim_human_t ground = {.kind = SIM_HUMAN_GROUNDED,
                                .theta0_rad = sim_params_ground_angle_rad(prm)};
    sim_window_t w;
    int rc = sim_run_zero_torque_window(prm, SIM_CONTROL_FULL, &ground,
                                        prm->stable_hold_s - prm->stable_hold_window_s,
                                        prm->stable_hold_window_s, NULL, &w, &stab->health);
    if (rc != FJA_OK) {
        return rc;
    }
    stab->hold_ac_rms_nm = w.tau_a_ac_rms;
    stab->hold_clip_ticks = w.effort.clip_ticks;
    sim_p4_result_t p4;
    rc = sim_p4_run(prm, &p4, NULL);
    if (rc != FJA_OK) {
        return rc;
    }
    sim_health_merge(&stab->health, &p4.health_full);
    stab->p4_ratio = p4.rms_none > 0.0 ? p4.rms_full / p4.rms_none : (double)NAN;
    stab->p4_clip_frac = p4.effort_full.clip_frac;
    stab->p4_cmd_rms_nm = p4.effort_full.cmd_rms_nm;
    return FJA_OK;
}

void sim_stability_judge(const sim_params_t *prm, sim_stability_t *stab)
{
    /* the comparisons are written so that NAN fails them */
    stab->stable = sim_health_stable(&stab->health, prm->stable_tau_bound_nm) &&
                   stab->hold_ac_rms_nm <= prm->stable_ring_rms_nm && stab->hold_clip_ticks == 0u &&
                   stab->p4_clip_frac <= prm->stable_p4_clip_frac;
}
