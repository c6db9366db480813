// SPDX-License-Identifier: Apache-2.0
/*
 * sim_p3.c - P3, frequency response of tau_A against tau_des (Fig. 9).
 */
#include <math.h>
#include <stddef.h>
#include <stdio.h>

#include "sim_analysis.h"
#include "sim_proto_util.h"
#include "sim_protocols.h"

#include "fja_math.h"

#define HUMAN_MOTION_HZ 8.0

size_t sim_p3_cases(const sim_params_t *prm, sim_case_t cases[SIM_P3_CASES])
{
    /* the human joints are parameters (sim_params.h, human_*) */
    const double tau_h = prm->human_torque_nm;
    cases[0] =
        (sim_case_t){"grounded",
                     {.kind = SIM_HUMAN_GROUNDED, .theta0_rad = sim_params_ground_angle_rad(prm)},
                     SIM_CLASS_GROUNDED};
    cases[1] = (sim_case_t){"ankle_f",
                            {.kind = SIM_HUMAN_SWING,
                             .inertia_kgm2 = prm->human_ankle_f_inertia_kgm2,
                             .damping_nms_rad = prm->human_ankle_f_damping_nms_rad,
                             .mgl_nm = prm->human_ankle_f_mgl_nm,
                             .torque_nm = tau_h},
                            SIM_CLASS_ANKLE};
    cases[2] = (sim_case_t){"knee_f",
                            {.kind = SIM_HUMAN_SWING,
                             .inertia_kgm2 = prm->human_knee_f_inertia_kgm2,
                             .damping_nms_rad = prm->human_knee_f_damping_nms_rad,
                             .mgl_nm = prm->human_knee_f_mgl_nm,
                             .torque_nm = tau_h},
                            SIM_CLASS_KNEE};
    cases[3] = (sim_case_t){"knee_m",
                            {.kind = SIM_HUMAN_SWING,
                             .inertia_kgm2 = prm->human_knee_m_inertia_kgm2,
                             .damping_nms_rad = prm->human_knee_m_damping_nms_rad,
                             .mgl_nm = prm->human_knee_m_mgl_nm,
                             .torque_nm = tau_h},
                            SIM_CLASS_KNEE};
    cases[4] = (sim_case_t){"hip_m",
                            {.kind = SIM_HUMAN_SWING,
                             .inertia_kgm2 = prm->human_hip_m_inertia_kgm2,
                             .damping_nms_rad = prm->human_hip_m_damping_nms_rad,
                             .mgl_nm = prm->human_hip_m_mgl_nm,
                             .torque_nm = tau_h},
                            SIM_CLASS_HIP};
    return SIM_P3_CASES;
}

size_t sim_p3_grid(const sim_params_t *prm, double f_hz[SIM_P3_MAX_POINTS])
{
    const double octaves = log2(prm->p3_f_max_hz / prm->p3_f_min_hz);
    size_t intervals = (size_t)ceil((double)prm->p3_points_per_octave * octaves - 1e-9);
    if (intervals + 1u > SIM_P3_MAX_POINTS) {
        intervals = SIM_P3_MAX_POINTS - 1u; /* sim_params_validate prevents this */
    }
    if (intervals == 0u) {
        f_hz[0] = prm->p3_f_min_hz;
        return 1u;
    }
    const double ratio = prm->p3_f_max_hz / prm->p3_f_min_hz;
    for (size_t i = 0; i <= intervals; ++i) {
        f_hz[i] = prm->p3_f_min_hz * pow(ratio, (double)i / (double)intervals);
    }
    return intervals + 1u;
}

/* One frequency: fresh plant and firmware, settle, DFT over whole periods. */
static int run_point(const sim_params_t *prm, const sim_case_t *c, double f_nom, sim_p3_point_t *pt,
                     sim_health_t *health)
{
    sim_loop_t l;
    int rc = sim_loop_init(&l, prm, &c->human);
    if (rc == FJA_OK) {
        rc = sim_loop_enable(&l, SIM_CONTROL_FULL, FJA_MODE_TORQUE);
    }
    if (rc != FJA_OK) {
        return rc;
    }
    const double tick = l.plant.cfg.tick_s;
    const double periods = fmax((double)prm->p3_min_periods, ceil(f_nom * prm->p3_min_window_s));
    const uint64_t n_win = (uint64_t)llround(periods / (f_nom * tick));
    const double f = periods / ((double)n_win * tick);
    const uint64_t n_settle = sim_ticks_for(&l, prm->p3_settle_s);
    const double amp = prm->p3_amplitude_nm;
    const double i_lim = l.plant.cfg.current_limit_a;
    const double w = FJA_TWO_PI * f;
    sim_dft_t dft;
    sim_dft_start(&dft, f);
    bool clipped = false;
    sim_sample_t s;
    for (uint64_t n = 0; n < n_settle + n_win; ++n) {
        const double t = (double)n * tick;
        const double tau_des = amp * sin(w * t);
        rc = sim_loop_set_torque(&l, tau_des);
        if (rc != FJA_OK) {
            return rc;
        }
        sim_loop_tick(&l, &s);
        sim_health_add(health, &s);
        if (n >= n_settle) {
            sim_dft_add(&dft, t - (double)n_settle * tick, s.tau_a_nm, tau_des);
            clipped = clipped || (s.status & FJA_STATUS_TORQUE_CLIPPED) != 0u ||
                      fabs(s.current_applied_a) >= i_lim;
        }
    }
    pt->f_hz = f;
    sim_dft_result(&dft, &pt->gain_db, &pt->phase_deg);
    pt->tau_a_amp_nm = sim_dft_out_amplitude(&dft);
    pt->clipped = clipped;
    return FJA_OK;
}

static void summarise(const sim_params_t *prm, const sim_plant_cfg_t *pc, sim_p3_case_t *out)
{
    double f[SIM_P3_MAX_POINTS];
    double g[SIM_P3_MAX_POINTS];
    double ph[SIM_P3_MAX_POINTS];
    const size_t n = out->n_points;
    for (size_t i = 0; i < n; ++i) {
        ph[i] = out->points[i].phase_deg;
    }
    sim_unwrap_deg(ph, n);
    out->max_gain_db_8hz = 0.0;
    out->max_lag_deg_8hz = -INFINITY;
    out->peak_db = -INFINITY;
    out->sat_limit_hz = NAN;
    for (size_t i = 0; i < n; ++i) {
        sim_p3_point_t *p = &out->points[i];
        p->phase_deg = ph[i];
        f[i] = p->f_hz;
        g[i] = p->gain_db;
        if (p->f_hz <= HUMAN_MOTION_HZ * (1.0 + 1e-9)) {
            out->max_gain_db_8hz = fmax(out->max_gain_db_8hz, fabs(p->gain_db));
            out->max_lag_deg_8hz = fmax(out->max_lag_deg_8hz, -p->phase_deg);
        }
        out->peak_db = fmax(out->peak_db, p->gain_db);
        if (p->clipped && isnan(out->sat_limit_hz)) {
            out->sat_limit_hz = p->f_hz;
        }
    }
    out->bw_3db_hz = sim_bw_3db_hz(f, g, n, &out->bw_beyond_grid);
    const double tau_max = pc->gear_ratio * pc->torque_constant_nm_a * pc->current_limit_a;
    out->sat_formula_hz =
        sqrt(tau_max * pc->stiffness_nm_rad / (pc->inertia_kgm2 * prm->p3_amplitude_nm)) /
        (FJA_TWO_PI);
}

int sim_p3_run_case(const sim_params_t *base, const sim_case_t *c, sim_p3_case_t *out)
{
    if (base == NULL || c == NULL || out == NULL) {
        return FJA_ERR_NULL;
    }
    sim_params_t class_prm;
    sim_params_for_class(base, c->cls, &class_prm);
    const sim_params_t *prm = &class_prm;
    *out = (sim_p3_case_t){.n_points = 0u, .cls = c->cls};
    (void)snprintf(out->name, sizeof out->name, "%s", c->name);
    sim_health_start(&out->health);
    double f_nom[SIM_P3_MAX_POINTS];
    out->n_points = sim_p3_grid(prm, f_nom);
    for (size_t i = 0; i < out->n_points; ++i) {
        const int rc = run_point(prm, c, f_nom[i], &out->points[i], &out->health);
        if (rc != FJA_OK) {
            return rc;
        }
    }
    sim_plant_cfg_t pc;
    sim_params_plant_cfg(prm, &c->human, &pc);
    summarise(prm, &pc, out);
    return FJA_OK;
}

int sim_p3_run(const sim_params_t *prm, sim_p3_result_t *res)
{
    if (prm == NULL || res == NULL) {
        return FJA_ERR_NULL;
    }
    sim_case_t cases[SIM_P3_CASES];
    res->n_cases = sim_p3_cases(prm, cases);
    for (size_t i = 0; i < res->n_cases; ++i) {
        const int rc = sim_p3_run_case(prm, &cases[i], &res->cases[i]);
        if (rc != FJA_OK) {
            return rc;
        }
    }
    return FJA_OK;
}
