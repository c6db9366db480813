// SPDX-License-Identifier: Apache-2.0
/*
 * sim_p4.c - P4, transparency while the joint moves (a knee swing), and the
 * stability verdict of P5 and P6 (a zero-torque hold, P4 and a friction-free
 * ring-down).
 */
#include <math.h>
#include <stddef.h>
#include <stdlib.h>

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

int sim_p4_run_rows(const sim_params_t *prm, sim_p4_result_t *res, FILE *csv)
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

int sim_p4_run(const sim_params_t *base, sim_p4_result_t *res, FILE *csv)
{
    if (base == NULL || res == NULL) {
        return FJA_ERR_NULL;
    }
    sim_params_t knee;
    sim_params_for_class(base, SIM_CLASS_KNEE, &knee);
    int rc = sim_p4_run_rows(&knee, res, csv);
    /* The full row with each class's design; the knee's is the row above. */
    for (size_t i = 0; i < SIM_EFFORT_CLASSES && rc == FJA_OK; ++i) {
        const sim_joint_class_t c = sim_effort_class(i);
        res->class_rms_full[i] = res->rms_full;
        res->class_effort_full[i] = res->effort_full;
        res->class_health_full[i] = res->health_full;
        if (c != SIM_CLASS_KNEE) {
            sim_params_t prm;
            sim_params_for_class(base, c, &prm);
            sim_health_start(&res->class_health_full[i]);
            rc = run_row(&prm, SIM_CONTROL_FULL, &res->class_rms_full[i],
                         &res->class_effort_full[i], &res->class_health_full[i], NULL);
        }
    }
    return rc;
}

int sim_ring_down_run(const sim_params_t *base, sim_ring_down_t *rd, sim_health_t *health)
{
    if (base == NULL || rd == NULL || health == NULL) {
        return FJA_ERR_NULL;
    }
    *rd = (sim_ring_down_t){.settle_s = NAN,
                            .tail_nm = NAN,
                            .offset_nm = NAN,
                            .floor_offset_nm = NAN,
                            .floor_tail_nm = NAN};
    /* Friction can hide a loop that rings (a motor in stiction holds
     * still): the same plant without F_c and d_0. */
    sim_params_t prm = *base;
    prm.plant_coulomb_nm = 0.0;
    prm.plant_load_torque_nm = 0.0;
    const sim_human_t ground = {.kind = SIM_HUMAN_GROUNDED,
                                .theta0_rad = sim_params_ground_angle_rad(&prm)};
    sim_loop_t l;
    int rc = sim_loop_init(&l, &prm, &ground);
    if (rc == FJA_OK) {
        rc = sim_loop_enable(&l, SIM_CONTROL_FULL, FJA_MODE_TORQUE);
    }
    if (rc == FJA_OK) {
        rc = sim_loop_set_torque(&l, 0.0);
    }
    if (rc != FJA_OK) {
        return rc;
    }
    const uint64_t n_settle = sim_ticks_for(&l, prm.stable_ringdown_settle_s);
    const uint64_t n_win = sim_ticks_for(&l, prm.stable_ringdown_window_s);
    const uint64_t n_within = sim_ticks_for(&l, prm.stable_ringdown_within_s);
    const double step = prm.stable_ringdown_step_nm;
    sim_sample_t s;
    for (uint64_t n = 0; n < n_settle; ++n) {
        sim_loop_tick(&l, &s);
        sim_health_add(health, &s);
    }
    rc = sim_loop_set_torque(&l, step);
    if (rc != FJA_OK || n_win == 0u) {
        return rc;
    }
    /* host only: the window's e, and the ideal loop's (sim_ring_down_t) */
    double *err = malloc(2u * (size_t)n_win * sizeof *err);
    if (err == NULL) {
        return FJA_ERR_SIM_IO; /* out of memory, as fja_sim reports it */
    }
    double *ideal = err + n_win;
    const double k_true = l.plant.cfg.stiffness_nm_rad;
    const double k_nom = (double)l.app_cfg.ctrl.design.stiffness_nm_rad;
    double sum = 0.0;
    double sum_ideal = 0.0;
    uint64_t n_sum = 0u;
    for (uint64_t n = 0; n < n_win; ++n) {
        sim_loop_tick(&l, &s);
        sim_health_add(health, &s);
        err[n] = s.tau_a_nm - step;
        /* the readings' deflection error at this tick's latch (s is the
         * plant at the latch; the controller's tau_a is k_nom times the
         * deflection it read) */
        const double eps = (double)fja_app_telemetry(&l.app)->ctrl.tau_a_nm / k_nom -
                           (s.theta_m_rad - s.theta_h_rad);
        ideal[n] = (k_true / k_nom - 1.0) * step - k_true * eps;
        if (n >= n_within) {
            sum += err[n];
            sum_ideal += ideal[n];
            n_sum++;
        }
    }
    rd->offset_nm = n_sum > 0u ? sum / (double)n_sum : (double)NAN;
    rd->floor_offset_nm = n_sum > 0u ? sum_ideal / (double)n_sum : (double)NAN;
    /* the band is about tau_des, or with stable_ringdown_about_final about
     * the response's own settled value (a static gain error is no ringing) */
    const double ref = prm.stable_ringdown_about_final != 0u ? rd->offset_nm : 0.0;
    /* Settled from the sample after the last one outside the band; the
     * first sample (the state the step has not yet acted on) is outside. */
    uint64_t settled_at = 0u;
    bool outside = true;
    const double ref_ideal = prm.stable_ringdown_about_final != 0u ? rd->floor_offset_nm : 0.0;
    double tail = 0.0;
    double tail_ideal = 0.0;
    for (uint64_t n = 0; n < n_win; ++n) {
        const double e = fabs(err[n] - ref);
        outside = !(e < prm.stable_ringdown_band_nm); /* NAN is outside */
        if (outside) {
            settled_at = n + 1u;
        }
        if (n >= n_within) {
            tail = (isnan(e) || isnan(tail)) ? (double)NAN : fmax(tail, e);
            const double ei = fabs(ideal[n] - ref_ideal);
            tail_ideal = (isnan(ei) || isnan(tail_ideal)) ? (double)NAN : fmax(tail_ideal, ei);
        }
    }
    free(err);
    rd->tail_nm = tail;
    rd->floor_tail_nm = tail_ideal;
    if (!outside) {
        rd->settle_s = (double)settled_at * l.plant.cfg.tick_s;
    }
    return FJA_OK;
}

int sim_stability_run(const sim_params_t *base, sim_stability_t *stab)
{
    if (base == NULL || stab == NULL) {
        return FJA_ERR_NULL;
    }
    sim_params_t knee;
    sim_params_for_class(base, SIM_CLASS_KNEE, &knee);
    const sim_params_t *prm = &knee;
    *stab = (sim_stability_t){.p4_ratio = NAN,
                              .ring_down_s = NAN,
                              .ring_down_tail_nm = NAN,
                              .ring_down_offset_nm = NAN,
                              .ring_down_floor_offset_nm = NAN,
                              .ring_down_floor_tail_nm = NAN};
    sim_health_start(&stab->health);
    const sim_human_t ground = {.kind = SIM_HUMAN_GROUNDED,
                                .theta0_rad = sim_params_ground_angle_rad(prm)};
    sim_window_t w;
    sim_health_t hold_health;
    sim_health_start(&hold_health);
    int rc = sim_run_zero_torque_window(prm, SIM_CONTROL_FULL, &ground,
                                        prm->stable_hold_s - prm->stable_hold_window_s,
                                        prm->stable_hold_window_s, NULL, &w, &hold_health);
    if (rc != FJA_OK) {
        return rc;
    }
    stab->hold_fault = hold_health.fault;
    sim_health_merge(&stab->health, &hold_health);
    stab->hold_ac_rms_nm = w.tau_a_ac_rms;
    stab->hold_clip_ticks = w.effort.clip_ticks;
    sim_p4_result_t p4;
    rc = sim_p4_run_rows(prm, &p4, NULL);
    if (rc != FJA_OK) {
        return rc;
    }
    sim_ring_down_t rd;
    sim_health_t rd_health;
    sim_health_start(&rd_health);
    rc = sim_ring_down_run(prm, &rd, &rd_health);
    if (rc != FJA_OK) {
        return rc;
    }
    stab->ring_down_fault = rd_health.fault;
    sim_health_merge(&stab->health, &rd_health);
    stab->ring_down_s = rd.settle_s;
    stab->ring_down_tail_nm = rd.tail_nm;
    stab->ring_down_offset_nm = rd.offset_nm;
    stab->ring_down_floor_offset_nm = rd.floor_offset_nm;
    stab->ring_down_floor_tail_nm = rd.floor_tail_nm;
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
                   stab->p4_clip_frac <= prm->stable_p4_clip_frac &&
                   stab->ring_down_s <= prm->stable_ringdown_within_s;
}
