// SPDX-License-Identifier: Apache-2.0
/*
 * sim_cal.c - protocol CAL, the joint-encoder calibration (sim_cal.h).
 */
#include "sim_cal.h"

#include <math.h>
#include <stddef.h>
#include <stdlib.h>

#include "fja_app.h"
#include "sim_loop.h"
#include "sim_protocols.h"

const char *sim_cal_case_name(sim_cal_case_t c)
{
    static const char *const names[SIM_CAL_CASES] = {"ideal", "uncalibrated", "oracle",
                                                     "calibrated"};
    return (unsigned)c < (unsigned)SIM_CAL_CASES ? names[c] : "?";
}

const char *sim_cal_state_name(int state)
{
    static const char *const names[] = {
        "idle",         "running", "done",   "rejected_coverage", "rejected_deflection",
        "rejected_fit", "stopped", "aborted"};
    return (state >= 0 && state < (int)(sizeof names / sizeof names[0])) ? names[state] : "?";
}

sim_human_t sim_cal_bench_link(const sim_params_t *prm)
{
    return (sim_human_t){.kind = SIM_HUMAN_SWING,
                         .theta0_rad = CAL_START_RAD,
                         .inertia_kgm2 = prm->cal_link_inertia_kgm2,
                         .damping_nms_rad = prm->cal_link_damping_nms_rad,
                         .mgl_nm = 0.0};
}

int sim_cal_procedure(const sim_params_t *prm, sim_cal_result_t *res)
{
    if (prm == NULL || res == NULL) {
        return FJA_ERR_NULL;
    }
    if (prm->remote != NULL) {
        return FJA_ERR_RANGE;
    }
    const sim_human_t link = sim_cal_bench_link(prm);
    static sim_loop_t l; /* large; the protocol is not reentrant */
    int rc = sim_loop_init(&l, prm, &link);
    if (rc != FJA_OK) {
        return rc;
    }
    sim_plant_set_motor(&l.plant, CAL_START_RAD, 0.0);
    sim_plant_joint_err_reading_coeffs(&l.plant.cfg, res->true_cos, res->true_sin);
    sim_sample_t s;
    for (int n = 0; n < 50; ++n) {
        sim_loop_tick(&l, &s);
    }
    const fja_cmd_t arm = {.kind = FJA_CMD_ARM_IDENT};
    const fja_cmd_t start = {.kind = FJA_CMD_START_CAL,
                             .cal_speed_rad_s = (float)prm->cal_speed_rad_s,
                             .cal_revolutions = (uint8_t)prm->cal_revolutions};
    if (fja_app_command(&l.app, &arm) != 0 || fja_app_command(&l.app, &start) != 0) {
        return FJA_ERR_SIM_FIRMWARE;
    }
    const fja_app_telemetry_t *tel = fja_app_telemetry(&l.app);
    const uint64_t limit = (uint64_t)tel->cal_length_ticks + 10u;
    const double t0 = sim_loop_time_s(&l);
    res->max_abs_tau_nm = 0.0;
    for (uint64_t n = 0; n < limit && tel->cal_state == FJA_CAL_RUNNING; ++n) {
        sim_loop_tick(&l, &s);
        res->max_abs_tau_nm = fmax(res->max_abs_tau_nm, fabs(s.tau_a_nm));
    }
    res->duration_s = sim_loop_time_s(&l) - t0;
    res->state = (int)tel->cal_state;
    res->residual_counts = tel->cal_residual_counts;
    res->max_dev_counts = tel->cal_max_dev_counts;
    fja_cal_cfg_t fit;
    res->coef_err_max_counts = NAN;
    if (fja_app_cal_result(&l.app, &fit) == 0) {
        res->coef_err_max_counts = 0.0;
        for (size_t k = 0; k < SIM_PLANT_ENC_HARMONICS; ++k) {
            res->fit_cos[k] = fit.cos_counts[k];
            res->fit_sin[k] = fit.sin_counts[k];
            res->coef_err_max_counts =
                fmax(res->coef_err_max_counts, fmax(fabs(res->fit_cos[k] - res->true_cos[k]),
                                                    fabs(res->fit_sin[k] - res->true_sin[k])));
        }
    }
    return FJA_OK;
}

void sim_cal_default_error(sim_params_t *prm)
{
    /* A 14-bit magnetic encoder a little off-centre: eccentricity 3 counts,
     * ellipticity 1.5, and smaller 4th and 8th harmonics of the magnet and
     * the read head: the few counts the issue names. */
    prm->enc_err_h1_counts = 3.0;
    prm->enc_err_h1_phase_deg = 30.0;
    prm->enc_err_h2_counts = 1.5;
    prm->enc_err_h2_phase_deg = 100.0;
    prm->enc_err_h4_counts = 0.7;
    prm->enc_err_h4_phase_deg = 200.0;
    prm->enc_err_h8_counts = 0.3;
    prm->enc_err_h8_phase_deg = 300.0;
}

static int figures(const sim_params_t *prm, sim_cal_figures_t *f)
{
    sim_p1_row_t *row = calloc(1u, sizeof *row);
    if (row == NULL) {
        return FJA_ERR_SIM_IO;
    }
    /* P1 with the knee class's design, as the protocol runs it (sim_p1_run;
     * sim_p4_run takes the knee's design itself). */
    sim_params_t knee;
    sim_params_for_class(prm, SIM_CLASS_KNEE, &knee);
    int rc = sim_p1_run_row(&knee, SIM_CONTROL_FULL, row);
    if (rc == FJA_OK) {
        *f = (sim_cal_figures_t){.a1 = row->a1,
                                 .a2 = row->a2,
                                 .a3 = row->a3,
                                 .a2_worst = row->a2_worst,
                                 .a3_worst = row->a3_worst,
                                 .cmd_rms = row->effort.cmd_rms_nm,
                                 .fault = row->health.fault};
        f->floor_a3 = row->floor_a3;
        sim_p4_result_t p4;
        rc = sim_p4_run(prm, &p4, NULL);
        f->p4_rms_full = p4.rms_full;
        f->p4_cmd_rms_full = p4.effort_full.cmd_rms_nm;
        f->fault |= p4.health_full.fault;
    }
    free(row);
    return rc;
}

static double ratio(double x, double ideal)
{
    return fabs(x) / fabs(ideal);
}

int sim_cal_run(const sim_params_t *prm, sim_cal_result_t *res)
{
    if (prm == NULL || res == NULL) {
        return FJA_ERR_NULL;
    }
    *res = (sim_cal_result_t){0};
    int rc = sim_cal_procedure(prm, res);
    for (int c = 0; c < (int)SIM_CAL_CASES; ++c) {
        res->fig[c] = (sim_cal_figures_t){NAN, NAN, NAN, NAN, NAN, NAN, NAN, NAN, NAN, 0u};
    }
    res->ratio_a2 = res->ratio_a2_worst = res->ratio_a3_worst = res->ratio_p4 = NAN;
    res->ratio_worst = NAN;
    if (rc != FJA_OK) {
        return rc;
    }
    sim_params_t p = *prm;
    p.enc_err_h1_counts = p.enc_err_h2_counts = p.enc_err_h3_counts = p.enc_err_h4_counts = 0.0;
    p.enc_err_h5_counts = p.enc_err_h6_counts = p.enc_err_h7_counts = p.enc_err_h8_counts = 0.0;
    p.cal_oracle = 0u;
    p.fw_cal_given = false;
    rc = figures(&p, &res->fig[SIM_CAL_IDEAL]);
    p = *prm;
    p.cal_oracle = 0u;
    p.fw_cal_given = false;
    if (rc == FJA_OK) {
        rc = figures(&p, &res->fig[SIM_CAL_UNCAL]);
    }
    p.cal_oracle = 1u;
    if (rc == FJA_OK) {
        rc = figures(&p, &res->fig[SIM_CAL_ORACLE]);
    }
    if (rc != FJA_OK || res->state != (int)FJA_CAL_DONE) {
        return rc;
    }
    p.cal_oracle = 0u;
    p.fw_cal_given = true;
    for (size_t k = 0; k < SIM_PLANT_ENC_HARMONICS; ++k) {
        p.fw_cal_cos_counts[k] = res->fit_cos[k];
        p.fw_cal_sin_counts[k] = res->fit_sin[k];
    }
    rc = figures(&p, &res->fig[SIM_CAL_FITTED]);
    const sim_cal_figures_t *i = &res->fig[SIM_CAL_IDEAL];
    const sim_cal_figures_t *f = &res->fig[SIM_CAL_FITTED];
    res->ratio_a2 = ratio(f->a2, i->a2);
    res->ratio_a2_worst = ratio(f->a2_worst, i->a2_worst);
    res->ratio_a3_worst = ratio(f->a3_worst, i->a3_worst);
    res->ratio_p4 = ratio(f->p4_rms_full, i->p4_rms_full);
    res->ratio_worst =
        fmax(fmax(res->ratio_a2, res->ratio_a2_worst), fmax(res->ratio_a3_worst, res->ratio_p4));
    return rc;
}
