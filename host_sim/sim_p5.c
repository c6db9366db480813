// SPDX-License-Identifier: Apache-2.0
/*
 * sim_p5.c - P5, robustness: P1 (full), P3, the stability verdict (the
 * hold, P4 and the ring-down) against a perturbed plant, one undeclared
 * tick of delay, slow undeclared current loops, a slow current loop that
 * the configuration declares, and sensor noise; and the supervision cases:
 * two undeclared ticks, which the oscillation check must catch.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fja_math.h"
#include "sim_proto_util.h"
#include "sim_protocols.h"

size_t sim_p5_perturbations(const sim_params_t *prm, sim_p5_perturbation_t out[SIM_P5_MAX_RUNS])
{
    size_t n = 0u;
    out[n++] = (sim_p5_perturbation_t){.name = "nominal"};
    const struct {
        const char *sym;
        double frac;
        int which;
    } axes[4] = {{"I_M", prm->p5_inertia_frac, 0},
                 {"C_M", prm->p5_damping_frac, 1},
                 {"F_c", prm->p5_coulomb_frac, 2},
                 {"k", prm->p5_stiffness_frac, 3}};
    for (size_t a = 0; a < 4u; ++a) {
        for (int sign = 1; sign >= -1; sign -= 2) {
            sim_p5_perturbation_t *p = &out[n++];
            *p = (sim_p5_perturbation_t){.d_delay = 0u};
            const double d = (double)sign * axes[a].frac;
            (void)snprintf(p->name, sizeof p->name, "%s%+.0f%%", axes[a].sym, 100.0 * d);
            p->d_inertia = axes[a].which == 0 ? d : 0.0;
            p->d_damping = axes[a].which == 1 ? d : 0.0;
            p->d_coulomb = axes[a].which == 2 ? d : 0.0;
            p->d_stiffness = axes[a].which == 3 ? d : 0.0;
        }
    }
    /* 9 runs so far; at most 8 delays, 3 lags and the noise run follow */
    for (uint32_t d = 1u; d <= prm->p5_delay_ticks; ++d) {
        sim_p5_perturbation_t *p = &out[n++];
        *p = (sim_p5_perturbation_t){.d_delay = d};
        (void)snprintf(p->name, sizeof p->name, "delay+%u", (unsigned)d);
    }
    const double lags[2] = {prm->p5_current_tau_1_s, prm->p5_current_tau_2_s};
    for (size_t i = 0; i < 2u; ++i) {
        if (lags[i] > 0.0) {
            sim_p5_perturbation_t *p = &out[n++];
            *p = (sim_p5_perturbation_t){.current_tau_s = lags[i]};
            (void)snprintf(p->name, sizeof p->name, "i_lag %gms", 1e3 * lags[i]);
        }
    }
    /* the slow loop that identification found: declared, the design knows it */
    if (prm->p5_current_tau_declared_s > 0.0) {
        sim_p5_perturbation_t *p = &out[n++];
        *p = (sim_p5_perturbation_t){.current_tau_s = prm->p5_current_tau_declared_s,
                                     .declared = true};
        (void)snprintf(p->name, sizeof p->name, "i_lag %gms declared",
                       1e3 * prm->p5_current_tau_declared_s);
    }
    if (prm->p5_noise_seeds > 0u) {
        sim_p5_perturbation_t *p = &out[n++];
        *p = (sim_p5_perturbation_t){.noise = true};
        (void)snprintf(p->name, sizeof p->name, "noise x%u", (unsigned)prm->p5_noise_seeds);
    }
    return n;
}

/* One plant: P1 full, P3 (all cases or grounded), the hold and P4. */
static int run_plant(const sim_params_t *prm, sim_p5_run_t *run)
{
    sim_p1_row_t row;
    int rc = sim_p1_run_row(prm, SIM_CONTROL_FULL, &row);
    if (rc != FJA_OK) {
        return rc;
    }
    run->a2 = row.a2;
    run->a3 = row.a3;
    run->a2_worst = row.a2_worst;
    run->a3_worst = row.a3_worst;
    run->cmd_rms_nm = row.effort.cmd_rms_nm;
    sim_health_merge(&run->health, &row.health);
    sim_case_t cases[SIM_P3_CASES];
    const size_t n_all = sim_p3_cases(prm, cases);
    const size_t n_cases = prm->p5_all_cases != 0u ? n_all : 1u; /* case 0 is grounded */
    for (size_t i = 0; i < n_cases; ++i) {
        sim_p3_case_t pc;
        rc = sim_p3_run_case(prm, &cases[i], &pc);
        if (rc != FJA_OK) {
            return rc;
        }
        run->bw_case_hz[i] = pc.bw_3db_hz;
        run->max_gain_db_8hz_case[i] = pc.max_gain_db_8hz;
        run->max_lag_deg_8hz_case[i] = pc.max_lag_deg_8hz;
        if (i == 0u) {
            run->bw_beyond_grid = pc.bw_beyond_grid;
        }
        sim_health_merge(&run->health, &pc.health);
    }
    run->bw_3db_hz = run->bw_case_hz[0];
    rc = sim_stability_run(prm, &run->stab);
    if (rc != FJA_OK) {
        return rc;
    }
    sim_health_merge(&run->stab.health, &run->health);
    sim_stability_judge(prm, &run->stab);
    run->health = run->stab.health;
    run->stable = run->stab.stable;
    run->p4_ratio = run->p4_ratio_worst = run->stab.p4_ratio;
    return FJA_OK;
}

static void run_start(sim_p5_run_t *run, const char *name)
{
    *run = (sim_p5_run_t){.a2 = NAN, .a3 = NAN, .bw_3db_hz = NAN, .n_seeds = 1u};
    /* Bounded: a longer name is cut, never overrun. */
    (void)snprintf(run->perturbation, sizeof run->perturbation, "%.*s",
                   (int)(sizeof run->perturbation - 1u), name);
    sim_health_start(&run->health);
    for (size_t i = 0; i < SIM_P3_CASES; ++i) {
        run->bw_case_hz[i] = NAN;
        run->max_gain_db_8hz_case[i] = NAN;
        run->max_lag_deg_8hz_case[i] = NAN;
    }
}

/* The noise run: the mean of each figure over the seeds; worst of the
 * worst figures; the lowest bandwidth; stable only if every seed is. */
static int run_noise(const sim_params_t *base, sim_p5_run_t *run)
{
    sim_params_t prm = *base;
    prm.noise_motor_rad = base->p5_noise_motor_rad;
    prm.noise_joint_rad = base->p5_noise_joint_rad;
    const uint32_t n = base->p5_noise_seeds;
    run->n_seeds = n;
    run->stable = true;
    run->a2 = run->a3 = run->cmd_rms_nm = run->p4_ratio = 0.0;
    run->a2_worst = run->a3_worst = run->p4_ratio_worst = 0.0;
    run->stab = (sim_stability_t){.stable = true};
    sim_health_start(&run->stab.health);
    for (uint32_t k = 0; k < n; ++k) {
        prm.noise_seed = base->noise_seed + 1u + k;
        sim_p5_run_t one;
        run_start(&one, run->perturbation);
        const int rc = run_plant(&prm, &one);
        if (rc != FJA_OK) {
            return rc;
        }
        const double inv = 1.0 / (double)n;
        run->a2 += one.a2 * inv;
        run->a3 += one.a3 * inv;
        run->cmd_rms_nm += one.cmd_rms_nm * inv;
        run->p4_ratio += one.p4_ratio * inv;
        run->a2_worst = fmax(run->a2_worst, one.a2_worst);
        run->a3_worst = fmax(run->a3_worst, one.a3_worst);
        run->p4_ratio_worst = fmax(run->p4_ratio_worst, one.p4_ratio);
        for (size_t i = 0; i < SIM_P3_CASES; ++i) {
            run->bw_case_hz[i] =
                k == 0u ? one.bw_case_hz[i] : fmin(run->bw_case_hz[i], one.bw_case_hz[i]);
            run->max_gain_db_8hz_case[i] =
                k == 0u ? one.max_gain_db_8hz_case[i]
                        : fmax(run->max_gain_db_8hz_case[i], one.max_gain_db_8hz_case[i]);
            run->max_lag_deg_8hz_case[i] =
                k == 0u ? one.max_lag_deg_8hz_case[i]
                        : fmax(run->max_lag_deg_8hz_case[i], one.max_lag_deg_8hz_case[i]);
        }
        run->bw_beyond_grid =
            k == 0u ? one.bw_beyond_grid : run->bw_beyond_grid && one.bw_beyond_grid;
        run->stable = run->stable && one.stable;
        sim_health_merge(&run->stab.health, &one.stab.health);
        run->stab.hold_ac_rms_nm = fmax(run->stab.hold_ac_rms_nm, one.stab.hold_ac_rms_nm);
        run->stab.hold_clip_ticks += one.stab.hold_clip_ticks;
        run->stab.hold_fault |= one.stab.hold_fault;
        run->stab.ring_down_fault |= one.stab.ring_down_fault;
        run->stab.p4_clip_frac = fmax(run->stab.p4_clip_frac, one.stab.p4_clip_frac);
        run->stab.p4_cmd_rms_nm = fmax(run->stab.p4_cmd_rms_nm, one.stab.p4_cmd_rms_nm);
        /* the slowest seed's ring-down; one that never settles (NAN) is the worst */
        const bool never = isnan(one.stab.ring_down_s) || (k > 0u && isnan(run->stab.ring_down_s));
        run->stab.ring_down_s = never
                                    ? (double)NAN
                                    : (k == 0u ? one.stab.ring_down_s
                                               : fmax(run->stab.ring_down_s, one.stab.ring_down_s));
        run->stab.ring_down_tail_nm =
            k == 0u ? one.stab.ring_down_tail_nm
                    : fmax(run->stab.ring_down_tail_nm, one.stab.ring_down_tail_nm);
        run->stab.ring_down_offset_nm =
            k == 0u || fabs(one.stab.ring_down_offset_nm) > fabs(run->stab.ring_down_offset_nm)
                ? one.stab.ring_down_offset_nm
                : run->stab.ring_down_offset_nm;
        /* the floor: the worst seed's as well */
        run->stab.ring_down_floor_tail_nm =
            k == 0u ? one.stab.ring_down_floor_tail_nm
                    : fmax(run->stab.ring_down_floor_tail_nm, one.stab.ring_down_floor_tail_nm);
        run->stab.ring_down_floor_offset_nm =
            k == 0u || fabs(one.stab.ring_down_floor_offset_nm) >
                           fabs(run->stab.ring_down_floor_offset_nm)
                ? one.stab.ring_down_floor_offset_nm
                : run->stab.ring_down_floor_offset_nm;
    }
    run->bw_3db_hz = run->bw_case_hz[0];
    run->stab.p4_ratio = run->p4_ratio_worst;
    run->stab.stable = run->stable;
    run->health = run->stab.health;
    return FJA_OK;
}

int sim_p5_run_one(const sim_params_t *base, const sim_p5_perturbation_t *pert, sim_p5_run_t *run)
{
    if (base == NULL || pert == NULL || run == NULL) {
        return FJA_ERR_NULL;
    }
    sim_params_t prm = *base;
    prm.perturb_inertia += pert->d_inertia;
    prm.perturb_damping += pert->d_damping;
    prm.perturb_coulomb += pert->d_coulomb;
    prm.perturb_stiffness += pert->d_stiffness;
    prm.delay_ticks += pert->d_delay;
    if (pert->current_tau_s > 0.0) {
        prm.plant_current_tau_s = pert->current_tau_s;
    }
    if (pert->declared) {
        prm.ctrl_current_tau_s = pert->current_tau_s;
    }
    run_start(run, pert->name);
    return pert->noise ? run_noise(&prm, run) : run_plant(&prm, run);
}

static const char *const k_sup_names[SIM_SUP_CASES] = {"ring_down", "ring_down_friction",
                                                       "knee_swing", "knee_m"};

/* The plant, the human and the mode of supervision case c. */
static void sup_setup(const sim_params_t *knee, sim_sup_case_t c, sim_params_t *prm, sim_human_t *h)
{
    *prm = *knee;
    *h = (sim_human_t){.kind = SIM_HUMAN_GROUNDED};
    if (c == SIM_SUP_RING_DOWN) {
        prm->plant_coulomb_nm = 0.0;
        prm->plant_load_torque_nm = 0.0;
    }
    if (c == SIM_SUP_RING_DOWN || c == SIM_SUP_RING_DOWN_FRICTION) {
        h->theta0_rad = sim_params_ground_angle_rad(prm);
    } else if (c == SIM_SUP_KNEE_SWING) {
        *h = (sim_human_t){.kind = SIM_HUMAN_POSITION,
                           .amplitude_rad = prm->p4_amplitude_rad,
                           .freq_hz = prm->p4_freq_hz};
    } else {
        sim_case_t cases[SIM_P3_CASES];
        (void)sim_p3_cases(prm, cases);
        *h = cases[3].human; /* knee_m */
    }
}

/* The loop of one supervision case, already initialised and enabled. */
static int sup_watch(sim_loop_t *l, const sim_params_t *prm, sim_sup_case_t c,
                     sim_sup_result_t *out)
{
    const bool step = c == SIM_SUP_RING_DOWN || c == SIM_SUP_RING_DOWN_FRICTION;
    const uint64_t n_settle = step ? sim_ticks_for(l, prm->stable_ringdown_settle_s) : 0u;
    const uint64_t n_all = n_settle + sim_ticks_for(l, prm->stable_ringdown_window_s);
    const double t_s = l->plant.cfg.tick_s;
    uint64_t onset = fja_app_telemetry(&l->app)->ticks;
    for (uint64_t n = 0; n < n_all; ++n) {
        int rc = FJA_OK;
        if (step && n == n_settle) {
            rc = sim_loop_set_torque(l, prm->stable_ringdown_step_nm);
            onset = fja_app_telemetry(&l->app)->ticks;
        } else if (c == SIM_SUP_KNEE_M) {
            rc = sim_loop_set_torque(l, sin(FJA_TWO_PI * 2.0 * t_s * (double)n));
        }
        if (rc != FJA_OK) {
            return rc;
        }
        sim_sample_t s;
        sim_loop_tick(l, &s);
        const fja_app_telemetry_t *tel = fja_app_telemetry(&l->app);
        if (tel->fault_code != FJA_FAULT_NONE && isnan(out->trip_s)) {
            out->first_cause = (uint32_t)tel->fault_code;
            out->trip_s = (double)(tel->fault_tick - onset) * t_s;
            out->fault_value = (double)tel->fault_value;
        }
        if (!isnan(out->trip_s) && s.current_cmd_a != 0.0) {
            out->nonzero_after_trip++;
        }
    }
    out->causes = fja_app_telemetry(&l->app)->fault_causes;
    out->osc_peak_count = fja_app_osc_mon(&l->app)->peak_count;
    out->osc_peak_grow = fja_app_osc_mon(&l->app)->peak_grow;
    return FJA_OK;
}

int sim_p5_supervision_case(const sim_params_t *base, sim_sup_case_t c, uint32_t undeclared,
                            uint32_t declared, sim_sup_result_t *out)
{
    if (base == NULL || out == NULL) {
        return FJA_ERR_NULL;
    }
    if ((unsigned)c >= (unsigned)SIM_SUP_CASES) {
        return FJA_ERR_RANGE;
    }
    sim_params_t knee;
    sim_params_for_class(base, SIM_CLASS_KNEE, &knee);
    knee.delay_ticks = undeclared;
    knee.ctrl_delay_ticks = declared;
    sim_params_t prm;
    sim_human_t h;
    sup_setup(&knee, c, &prm, &h);
    *out = (sim_sup_result_t){.undeclared_ticks = undeclared,
                              .declared_ticks = declared,
                              .trip_s = NAN,
                              .fault_value = NAN};
    (void)snprintf(out->name, sizeof out->name, "%s", k_sup_names[c]);
    sim_loop_t *l = malloc(sizeof *l); /* host only: the loop is large */
    if (l == NULL) {
        return FJA_ERR_SIM_IO;
    }
    int rc = sim_loop_init(l, &prm, &h);
    const bool zero_torque = c == SIM_SUP_KNEE_SWING;
    if (rc == FJA_OK && zero_torque) {
        sim_start_steady_motion(l, SIM_CONTROL_FULL, sim_plant_source_theta_rad(&h, 0.0),
                                sim_plant_source_omega_rad_s(&h, 0.0));
    }
    if (rc == FJA_OK) {
        rc = sim_loop_enable(l, SIM_CONTROL_FULL,
                             zero_torque ? FJA_MODE_ZERO_TORQUE : FJA_MODE_TORQUE);
    }
    if (rc == FJA_OK) {
        rc = sup_watch(l, &prm, c, out);
    }
    free(l);
    return rc;
}

int sim_p5_run(const sim_params_t *base, sim_p5_result_t *res)
{
    if (base == NULL || res == NULL) {
        return FJA_ERR_NULL;
    }
    sim_params_t knee; /* P1, the hold, P4, the ring-down: the knee's design */
    sim_params_for_class(base, SIM_CLASS_KNEE, &knee);
    const sim_params_t *prm = &knee;
    sim_p5_perturbation_t perts[SIM_P5_MAX_RUNS];
    res->n_runs = sim_p5_perturbations(prm, perts);
    for (size_t i = 0; i < res->n_runs; ++i) {
        const int rc = sim_p5_run_one(prm, &perts[i], &res->runs[i]);
        if (rc != FJA_OK) {
            return rc;
        }
    }
    for (size_t c = 0; c < SIM_SUP_CASES; ++c) {
        const int rc = sim_p5_supervision_case(base, (sim_sup_case_t)c, base->p5_supervision_ticks,
                                               base->ctrl_delay_ticks, &res->supervision[c]);
        if (rc != FJA_OK) {
            return rc;
        }
    }
    return FJA_OK;
}
