// SPDX-License-Identifier: Apache-2.0
/*
 * sim_report.c - text, JSON and CSV output of the protocol results.
 */
#include "sim_report.h"

#include <math.h>
#include <string.h>

#include "fja_fault.h"

/* Paper, Table I: none, PD, proposed. */
static const double k_paper_p1[3][3] = {
    {-1.509, 0.9572, 0.1414}, {-9.534e-2, 1.040e-1, 1.614e-2}, {1.311e-2, 1.464e-3, -2.941e-4}};

static void json_num(FILE *out, double v)
{
    if (isfinite(v)) {
        fprintf(out, "%.9g", v);
    } else {
        fputs("null", out);
    }
}

static void json_key_num(FILE *out, const char *key, double v, bool comma)
{
    fprintf(out, "\"%s\": ", key);
    json_num(out, v);
    if (comma) {
        fputs(", ", out);
    }
}

/* A JSON array of n objects {"<kx>": x[i], "<ky>": y[i]}. */
static void json_pairs(FILE *out, const char *kx, const double *x, const char *ky, const double *y,
                       size_t n)
{
    fputc('[', out);
    for (size_t i = 0; i < n; ++i) {
        fputs(i ? ", {" : "{", out);
        json_key_num(out, kx, x[i], true);
        json_key_num(out, ky, y[i], false);
        fputc('}', out);
    }
    fputc(']', out);
}

/* "key": {"ankle": v[0], "knee": v[1], "hip": v[2]}, and a comma. */
static void json_by_class(FILE *out, const char *key, const double v[SIM_EFFORT_CLASSES])
{
    fprintf(out, "\"%s\": {", key);
    for (size_t i = 0; i < SIM_EFFORT_CLASSES; ++i) {
        fprintf(out, "%s\"%s\": ", i ? ", " : "", sim_joint_class_name(sim_effort_class(i)));
        json_num(out, v[i]);
    }
    fputs("}, ", out);
}

/* The opening of every protocol's object. */
static void json_open(FILE *out, const char *protocol, const sim_params_t *prm)
{
    fprintf(out, "{\"protocol\": \"%s\", \"reference\": \"%s\", ", protocol,
            sim_params_reference_name(prm));
    if (prm->actuation != SIM_ACTUATION_IDEAL) { /* an extra key, only when set */
        fprintf(out, "\"actuation\": \"%s\", ", sim_actuation_name(prm->actuation));
    }
}

/* ---- text ---- */

void sim_report_p1_text(FILE *out, const sim_p1_result_t *r)
{
    const sim_p1_row_t *full = &r->rows[2];
    fprintf(out,
            "P1 impedance at zero desired torque (Table I): tau_r = a1 + a2 sgn(w) + a3 w,\n"
            "   mean over %zu start phases within a joint count (worst: largest |.|)\n",
            full->n_phases);
    fputs("  control   a1 [N m]      a2 [N m]      a3 [N m s/rad]  a2 worst    a3 worst   |"
          "  paper a1     paper a2     paper a3\n",
          out);
    for (size_t i = 0; i < 3u; ++i) {
        const sim_p1_row_t *row = &r->rows[i];
        fprintf(
            out, "  %-8s % .4e  % .4e  % .4e    %.3e   %.3e  | % .4e  % .4e  % .4e  fault 0x%x\n",
            sim_control_name(row->control), row->a1, row->a2, row->a3, row->a2_worst, row->a3_worst,
            k_paper_p1[i][0], k_paper_p1[i][1], k_paper_p1[i][2], (unsigned)row->health.fault);
    }
    fprintf(out,
            "  %-8s % .4e  % .4e  % .4e    %.3e   %.3e  | the joint reading's own mean error,\n",
            "floor", full->floor_a1, full->floor_a2, full->floor_a3, full->floor_a2_worst,
            full->floor_a3_worst);
    fputs("                                                                               | "
          "-k <th_read - th_h>: a motor that followed the reading exactly shows this row\n",
          out);
    const sim_p1_fit_t *mf = &full->motor_floor, *own = &full->own;
    fprintf(
        out,
        "  %-8s % .4e  % .4e  % .4e    %.3e   %.3e  | the motor reading's, k <th_m,read - th_m>\n",
        "mfloor", mf->a1, mf->a2, mf->a3, mf->a2_worst, mf->a3_worst);
    fprintf(out,
            "  %-8s % .4e  % .4e  % .4e    %.3e   %.3e  | full less both floors, per phase: "
            "the controller's own part\n",
            "own", own->a1, own->a2, own->a3, own->a2_worst, own->a3_worst);
    fprintf(out,
            "  full controller's motor torque command: AC RMS %.3f N m (worst window %.3f N m), "
            "at the current limit %.4f %% of the ticks\n",
            full->effort.cmd_rms_nm, full->effort.cmd_rms_worst_nm, 100.0 * full->effort.clip_frac);
    fputs("  the same with each class's design:", out);
    for (size_t i = 0; i < SIM_EFFORT_CLASSES; ++i) {
        fprintf(out, "  %s %.3f N m (%.4f %% at the limit)",
                sim_joint_class_name(sim_effort_class(i)), r->class_effort[i].cmd_rms_nm,
                100.0 * r->class_effort[i].clip_frac);
    }
    fputc('\n', out);
    fputs("  mean tau_r [N m] per omega [rad/s] (mean over the phases):\n   omega  ", out);
    for (size_t k = 0; k < SIM_P1_POINTS; ++k) {
        fprintf(out, " % 10.2f", r->rows[0].omega_rad_s[k]);
    }
    fputc('\n', out);
    for (size_t i = 0; i < 6u; ++i) {
        static const char *const extra[3] = {"floor", "mfloor", "own"};
        const double *const extra_tau[3] = {full->floor_tau_r_nm, mf->tau_r_nm, own->tau_r_nm};
        const double *tau = i >= 3u ? extra_tau[i - 3u] : r->rows[i].tau_r_nm;
        fprintf(out, "   %-6s ", i >= 3u ? extra[i - 3u] : sim_control_name(r->rows[i].control));
        for (size_t k = 0; k < SIM_P1_POINTS; ++k) {
            fprintf(out, " % 10.3e", tau[k]);
        }
        fputc('\n', out);
    }
}

void sim_report_p2_text(FILE *out, const sim_p2_result_t *r)
{
    fprintf(out,
            "P2 linearity, grounded joint (Fig. 8): tau_A against tau_des, at %zu places "
            "within a joint count\n",
            r->n_places);
    for (size_t j = 0; j < r->n_places; ++j) {
        const sim_p2_place_t *pl = &r->places[j];
        fprintf(out,
                "  at %6.3f counts: slope %.6f  offset % .3e N m  max_dev %.3e N m  R^2 %.7f\n",
                pl->place_counts, pl->slope, pl->offset, pl->max_dev, pl->r2);
    }
    fprintf(out,
            "  worst:           slope %.6f  offset % .3e N m  max_dev %.3e N m  R^2 %.7f  "
            "fault 0x%x\n",
            r->slope, r->offset, r->max_dev, r->r2, (unsigned)r->health.fault);
    fputs("  tau_des:", out);
    for (size_t i = 0; i < SIM_P2_HOLDS; ++i) {
        fprintf(out, " % 9.1f", r->tau_des_nm[i]);
    }
    fputs("\n  tau_A:  ", out);
    for (size_t i = 0; i < SIM_P2_HOLDS; ++i) {
        fprintf(out, " % 9.4f", r->tau_a_nm[i]);
    }
    fputs("   (the place of the largest max_dev)\n"
          "  paper: 'linearity achieved and the bias removed' (no figures given)\n",
          out);
}

static void p3_case_text(FILE *out, const sim_p3_case_t *c)
{
    fprintf(out, "  %-9s %-8s % 8.3f  % 8.2f  %7.2f%s  % 7.2f  ", c->name,
            sim_joint_class_name(c->cls), c->max_gain_db_8hz, c->max_lag_deg_8hz, c->bw_3db_hz,
            c->bw_beyond_grid ? "+" : " ", c->peak_db);
    if (isnan(c->sat_limit_hz)) {
        fputs("   none ", out);
    } else {
        fprintf(out, "%7.2f", c->sat_limit_hz);
    }
    fprintf(out, "  %7.2f   fault 0x%x\n", c->sat_formula_hz, (unsigned)c->health.fault);
}

static void p3_header_text(FILE *out)
{
    fputs("  case      class     |g|<=8Hz  lag<=8Hz   bw-3dB    peak    sat_lim  sat_formula\n"
          "                      [dB]      [deg]      [Hz]      [dB]    [Hz]     [Hz]\n",
          out);
}

void sim_report_p3_text(FILE *out, const sim_p3_result_t *r)
{
    fputs("P3 frequency response of tau_A / tau_des (Fig. 9; paper: 'proper up to about 10 Hz')\n",
          out);
    p3_header_text(out);
    for (size_t i = 0; i < r->n_cases; ++i) {
        p3_case_text(out, &r->cases[i]);
    }
    fputs("  ('+' after the bandwidth: gain never fell below -3 dB on the grid)\n", out);
}

void sim_report_p4_text(FILE *out, const sim_p4_result_t *r)
{
    fputs("P4 transparency, joint following 0.5 rad sin(2 pi 1 Hz t): RMS of tau_A\n", out);
    fprintf(out, "  none %.4e N m   full %.4e N m   ratio %.3e   fault 0x%x/0x%x\n", r->rms_none,
            r->rms_full, r->rms_none > 0.0 ? r->rms_full / r->rms_none : (double)NAN,
            (unsigned)r->health_none.fault, (unsigned)r->health_full.fault);
    fprintf(out,
            "  full controller's motor torque command: AC RMS %.3f N m, at the current limit "
            "%.4f %% of the ticks\n",
            r->effort_full.cmd_rms_nm, 100.0 * r->effort_full.clip_frac);
    fputs("  the same with each class's design:", out);
    for (size_t i = 0; i < SIM_EFFORT_CLASSES; ++i) {
        fprintf(out, "  %s %.3f N m (%.4f %% at the limit)",
                sim_joint_class_name(sim_effort_class(i)), r->class_effort_full[i].cmd_rms_nm,
                100.0 * r->class_effort_full[i].clip_frac);
    }
    fputc('\n', out);
}

static void stability_text(FILE *out, const sim_stability_t *st)
{
    fprintf(out, "%-3s hold %.3g N m%s  P4 clip %.2f %%  ", st->stable ? "yes" : "NO",
            st->hold_ac_rms_nm, st->hold_clip_ticks > 0u ? " clipped" : "",
            100.0 * st->p4_clip_frac);
    if (isnan(st->ring_down_s)) {
        fputs("ring-down never ", out);
    } else {
        fprintf(out, "ring-down %.3f s ", st->ring_down_s);
    }
    fprintf(out, "fault 0x%x  max|tau| %.3g", (unsigned)st->health.fault,
            st->health.max_abs_tau_nm);
}

void sim_report_p5_text(FILE *out, const sim_p5_result_t *r, const sim_params_t *prm)
{
    fputs("P5 robustness: P1 (full), P3, the stability verdict (a zero-torque hold, P4, the "
          "ring-down) with a perturbed plant\n",
          out);
    fputs("  perturbation        a2 [N m]     a3 [N m s/rad]  cmd_rms  P4 ratio  bw grounded  "
          "bw ankle/knee_f/knee_m/hip_m [Hz]  stable\n",
          out);
    for (size_t i = 0; i < r->n_runs; ++i) {
        const sim_p5_run_t *run = &r->runs[i];
        fprintf(out,
                "  %-18s % .3e  % .3e     %6.2f  %7.3f %%  %7.2f%s    %6.2f %6.2f %6.2f %6.2f  ",
                run->perturbation, run->a2, run->a3, run->cmd_rms_nm, 100.0 * run->p4_ratio,
                run->bw_3db_hz, run->bw_beyond_grid ? "+" : " ", run->bw_case_hz[1],
                run->bw_case_hz[2], run->bw_case_hz[3], run->bw_case_hz[4]);
        stability_text(out, &run->stab);
        fputc('\n', out);
        if (run->n_seeds > 1u) {
            fprintf(out, "  %-18s worst seed: |a2| %.3e  |a3| %.3e  P4 ratio %.3f %%\n", "",
                    run->a2_worst, run->a3_worst, 100.0 * run->p4_ratio_worst);
        }
    }
    fprintf(
        out,
        "  (stable: no fault, tau_A finite and below %.3g N m, zero-torque hold on the grounded "
        "joint:\n   AC RMS of tau_A over its last %.3g s <= %.3g N m with no tick at the "
        "current limit, P4 at the limit <= %.3g %%;\n   ring-down without F_c and d_0: a "
        "%.3g N m step, |tau_A - tau_des| below %.3g N m within %.3g s and to the end of a "
        "%.3g s window;\n   noise: mean over the seeds, stable if "
        "every seed is; '+': bandwidth beyond the grid)\n",
        prm->stable_tau_bound_nm, prm->stable_hold_window_s, prm->stable_ring_rms_nm,
        100.0 * prm->stable_p4_clip_frac, prm->stable_ringdown_step_nm,
        prm->stable_ringdown_band_nm, prm->stable_ringdown_within_s, prm->stable_ringdown_window_s);
    fputs("  supervision, with undeclared ticks of delay: the first cause latched, and when\n",
          out);
    for (size_t c = 0; c < SIM_SUP_CASES; ++c) {
        const sim_sup_result_t *sup = &r->supervision[c];
        fprintf(out, "  %-18s +%u ticks: ", sup->name, (unsigned)sup->undeclared_ticks);
        if (sup->first_cause == 0u) {
            fputs("nothing latched\n", out);
        } else {
            fprintf(out, "%u %s after %.3f s (value %.3g), current %s after it\n",
                    (unsigned)sup->first_cause, fja_fault_name((int)sup->first_cause), sup->trip_s,
                    sup->fault_value, sup->nonzero_after_trip == 0u ? "zero" : "NOT zero");
        }
    }
}

void sim_report_p6_text(FILE *out, const sim_p6_result_t *r)
{
    fputs("P6 declared transport delay: P3 (grounded, male knee), P4, stability verdict of P5\n",
          out);
    for (size_t i = 0; i < r->n_runs; ++i) {
        const sim_p6_run_t *run = &r->runs[i];
        fprintf(out, " d = %u ticks: P4 ratio %.3f %%, stable ", (unsigned)run->delay_ticks,
                100.0 * run->p4_ratio);
        stability_text(out, &run->stab);
        fputc('\n', out);
        p3_header_text(out);
        for (size_t k = 0; k < SIM_P6_CASES; ++k) {
            p3_case_text(out, &run->cases[k]);
        }
    }
}

/* ---- JSON ---- */

static void json_effort(FILE *out, const char *suffix, const sim_effort_t *e)
{
    char key[48];
    (void)snprintf(key, sizeof key, "cmd_rms%s", suffix);
    json_key_num(out, key, e->cmd_rms_nm, true);
    (void)snprintf(key, sizeof key, "cmd_rms_worst%s", suffix);
    json_key_num(out, key, e->cmd_rms_worst_nm, true);
    (void)snprintf(key, sizeof key, "clip_frac%s", suffix);
    json_key_num(out, key, e->clip_frac, false);
}

/* "key": {a1, a2, a3, a2_worst, a3_worst, points}, and a comma. */
static void json_p1_fit(FILE *out, const char *key, const double *omega, const sim_p1_fit_t *f)
{
    fprintf(out, "\"%s\": {", key);
    json_key_num(out, "a1", f->a1, true);
    json_key_num(out, "a2", f->a2, true);
    json_key_num(out, "a3", f->a3, true);
    json_key_num(out, "a2_worst", f->a2_worst, true);
    json_key_num(out, "a3_worst", f->a3_worst, true);
    fputs("\"points\": ", out);
    json_pairs(out, "omega", omega, "tau_r", f->tau_r_nm, SIM_P1_POINTS);
    fputs("}, ", out);
}

void sim_report_p1_json(FILE *out, const sim_p1_result_t *r, const sim_params_t *prm)
{
    json_open(out, "P1", prm);
    fputs("\"rows\": [", out);
    for (size_t i = 0; i < 3u; ++i) {
        const sim_p1_row_t *row = &r->rows[i];
        fprintf(out, "%s{\"control\": \"%s\", ", i ? ", " : "", sim_control_name(row->control));
        json_key_num(out, "a1", row->a1, true);
        json_key_num(out, "a2", row->a2, true);
        json_key_num(out, "a3", row->a3, true);
        json_key_num(out, "a2_worst", row->a2_worst, true);
        json_key_num(out, "a3_worst", row->a3_worst, true);
        json_effort(out, "", &row->effort);
        fprintf(out, ", \"fault\": %u, \"phases\": [", (unsigned)row->health.fault);
        for (size_t j = 0; j < row->n_phases; ++j) {
            fputs(j ? ", {" : "{", out);
            json_key_num(out, "theta0", row->theta0_rad[j], true);
            json_key_num(out, "a1", row->phase_a[j][0], true);
            json_key_num(out, "a2", row->phase_a[j][1], true);
            json_key_num(out, "a3", row->phase_a[j][2], false);
            fputc('}', out);
        }
        fputs("], \"points\": ", out);
        json_pairs(out, "omega", row->omega_rad_s, "tau_r", row->tau_r_nm, SIM_P1_POINTS);
        fputc('}', out);
    }
    const sim_p1_row_t *full = &r->rows[2];
    sim_p1_fit_t floor = {.a1 = full->floor_a1,
                          .a2 = full->floor_a2,
                          .a3 = full->floor_a3,
                          .a2_worst = full->floor_a2_worst,
                          .a3_worst = full->floor_a3_worst};
    memcpy(floor.tau_r_nm, full->floor_tau_r_nm, sizeof floor.tau_r_nm);
    fputs("], ", out);
    json_p1_fit(out, "encoder_floor", full->omega_rad_s, &floor);
    json_p1_fit(out, "motor_encoder_floor", full->omega_rad_s, &full->motor_floor);
    json_p1_fit(out, "controller_own", full->omega_rad_s, &full->own);
    double by_class[2][SIM_EFFORT_CLASSES];
    for (size_t i = 0; i < SIM_EFFORT_CLASSES; ++i) {
        by_class[0][i] = r->class_effort[i].cmd_rms_nm;
        by_class[1][i] = r->class_effort[i].clip_frac;
    }
    json_by_class(out, "cmd_rms_by_class", by_class[0]);
    json_by_class(out, "clip_frac_by_class", by_class[1]);
    json_effort(out, "", &full->effort);
    fputs("}\n", out);
}

void sim_report_p2_json(FILE *out, const sim_p2_result_t *r, const sim_params_t *prm)
{
    json_open(out, "P2", prm);
    json_key_num(out, "slope", r->slope, true);
    json_key_num(out, "offset", r->offset, true);
    json_key_num(out, "max_dev", r->max_dev, true);
    json_key_num(out, "r2", r->r2, true);
    fprintf(out, "\"fault\": %u, \"places\": [", (unsigned)r->health.fault);
    for (size_t j = 0; j < r->n_places; ++j) {
        const sim_p2_place_t *pl = &r->places[j];
        fputs(j ? ", {" : "{", out);
        json_key_num(out, "place_counts", pl->place_counts, true);
        json_key_num(out, "slope", pl->slope, true);
        json_key_num(out, "offset", pl->offset, true);
        json_key_num(out, "max_dev", pl->max_dev, true);
        json_key_num(out, "r2", pl->r2, true);
        fputs("\"holds\": ", out);
        json_pairs(out, "tau_des", pl->tau_des_nm, "tau_a", pl->tau_a_nm, SIM_P2_HOLDS);
        fputc('}', out);
    }
    fputs("], \"holds\": ", out);
    json_pairs(out, "tau_des", r->tau_des_nm, "tau_a", r->tau_a_nm, SIM_P2_HOLDS);
    fputs("}\n", out);
}

static void p3_case_json(FILE *out, const sim_p3_case_t *c)
{
    fprintf(out, "{\"case\": \"%s\", \"class\": \"%s\", ", c->name, sim_joint_class_name(c->cls));
    json_key_num(out, "max_gain_db_8hz", c->max_gain_db_8hz, true);
    json_key_num(out, "max_lag_deg_8hz", c->max_lag_deg_8hz, true);
    json_key_num(out, "bw_3db_hz", c->bw_3db_hz, true);
    fprintf(out, "\"bw_3db_beyond_grid\": %s, ", c->bw_beyond_grid ? "true" : "false");
    json_key_num(out, "peak_db", c->peak_db, true);
    json_key_num(out, "sat_limit_hz", c->sat_limit_hz, true);
    json_key_num(out, "sat_formula_hz", c->sat_formula_hz, true);
    fprintf(out, "\"fault\": %u, \"points\": [", (unsigned)c->health.fault);
    for (size_t i = 0; i < c->n_points; ++i) {
        const sim_p3_point_t *p = &c->points[i];
        fputs(i ? ", {" : "{", out);
        json_key_num(out, "f", p->f_hz, true);
        json_key_num(out, "gain_db", p->gain_db, true);
        json_key_num(out, "phase_deg", p->phase_deg, true);
        json_key_num(out, "tau_a_amp", p->tau_a_amp_nm, true);
        fprintf(out, "\"clipped\": %s}", p->clipped ? "true" : "false");
    }
    fputs("]}", out);
}

void sim_report_p3_json(FILE *out, const sim_p3_result_t *r, const sim_params_t *prm)
{
    json_open(out, "P3", prm);
    fputs("\"cases\": [", out);
    for (size_t i = 0; i < r->n_cases; ++i) {
        if (i) {
            fputs(", ", out);
        }
        p3_case_json(out, &r->cases[i]);
    }
    fputs("]}\n", out);
}

void sim_report_p4_json(FILE *out, const sim_p4_result_t *r, const sim_params_t *prm)
{
    json_open(out, "P4", prm);
    json_key_num(out, "rms_none", r->rms_none, true);
    json_key_num(out, "rms_full", r->rms_full, true);
    double by_class[3][SIM_EFFORT_CLASSES];
    for (size_t i = 0; i < SIM_EFFORT_CLASSES; ++i) {
        by_class[0][i] = r->class_effort_full[i].cmd_rms_nm;
        by_class[1][i] = r->class_effort_full[i].clip_frac;
        by_class[2][i] = r->class_rms_full[i];
    }
    json_by_class(out, "cmd_rms_full_by_class", by_class[0]);
    json_by_class(out, "clip_frac_full_by_class", by_class[1]);
    json_by_class(out, "rms_full_by_class", by_class[2]);
    json_effort(out, "_full", &r->effort_full);
    fprintf(out, ", \"fault_none\": %u, \"fault_full\": %u}\n", (unsigned)r->health_none.fault,
            (unsigned)r->health_full.fault);
}

static void json_stability(FILE *out, const sim_stability_t *st)
{
    fprintf(out, "\"stable\": %s, \"fault\": %u, ", st->stable ? "true" : "false",
            (unsigned)st->health.fault);
    json_key_num(out, "max_abs_tau", st->health.max_abs_tau_nm, true);
    json_key_num(out, "hold_ac_rms", st->hold_ac_rms_nm, true);
    fprintf(out, "\"hold_clip_ticks\": %llu, ", (unsigned long long)st->hold_clip_ticks);
    json_key_num(out, "p4_clip_frac", st->p4_clip_frac, true);
    json_key_num(out, "ring_down_s", st->ring_down_s, true);
    json_key_num(out, "ring_down_tail", st->ring_down_tail_nm, true);
    json_key_num(out, "ring_down_offset", st->ring_down_offset_nm, true);
    json_key_num(out, "ring_down_floor_offset", st->ring_down_floor_offset_nm, true);
    json_key_num(out, "ring_down_floor_tail", st->ring_down_floor_tail_nm, true);
    json_key_num(out, "p4_cmd_rms", st->p4_cmd_rms_nm, false);
}

void sim_report_p5_json(FILE *out, const sim_p5_result_t *r, const sim_params_t *prm)
{
    sim_case_t cases[SIM_P3_CASES];
    (void)sim_p3_cases(prm, cases);
    json_open(out, "P5", prm);
    fputs("\"runs\": [", out);
    for (size_t i = 0; i < r->n_runs; ++i) {
        const sim_p5_run_t *run = &r->runs[i];
        fprintf(out, "%s{\"perturbation\": \"%s\", ", i ? ", " : "", run->perturbation);
        json_stability(out, &run->stab);
        fprintf(out, ", \"seeds\": %zu, ", run->n_seeds);
        json_key_num(out, "a2", run->a2, true);
        json_key_num(out, "a3", run->a3, true);
        json_key_num(out, "a2_worst", run->a2_worst, true);
        json_key_num(out, "a3_worst", run->a3_worst, true);
        json_key_num(out, "cmd_rms", run->cmd_rms_nm, true);
        json_key_num(out, "p4_ratio", run->p4_ratio, true);
        json_key_num(out, "p4_ratio_worst", run->p4_ratio_worst, true);
        json_key_num(out, "bw_3db_hz", run->bw_3db_hz, true);
        fprintf(out, "\"bw_3db_beyond_grid\": %s", run->bw_beyond_grid ? "true" : "false");
        if (prm->p5_all_cases != 0u) {
            const struct {
                const char *key;
                const double *v;
            } per_case[3] = {{"bw_3db_hz_cases", run->bw_case_hz},
                             {"max_gain_db_8hz_cases", run->max_gain_db_8hz_case},
                             {"max_lag_deg_8hz_cases", run->max_lag_deg_8hz_case}};
            for (size_t m = 0; m < 3u; ++m) {
                fprintf(out, ", \"%s\": {", per_case[m].key);
                for (size_t k = 0; k < SIM_P3_CASES; ++k) {
                    fprintf(out, "%s\"%s\": ", k ? ", " : "", cases[k].name);
                    json_num(out, per_case[m].v[k]);
                }
                fputc('}', out);
            }
        }
        fputc('}', out);
    }
    fputs("], \"supervision\": [", out);
    for (size_t c = 0; c < SIM_SUP_CASES; ++c) {
        const sim_sup_result_t *sup = &r->supervision[c];
        fprintf(out,
                "%s{\"case\": \"%s\", \"undeclared_ticks\": %u, \"declared_ticks\": %u, "
                "\"cause\": %u, \"cause_name\": \"%s\", \"causes\": %u, ",
                c ? ", " : "", sup->name, (unsigned)sup->undeclared_ticks,
                (unsigned)sup->declared_ticks, (unsigned)sup->first_cause,
                sup->first_cause != 0u ? fja_fault_name((int)sup->first_cause) : "none",
                (unsigned)sup->causes);
        json_key_num(out, "trip_s", sup->trip_s, true);
        json_key_num(out, "fault_value", sup->fault_value, true);
        fprintf(out, "\"current_after_trip_ticks\": %u}", (unsigned)sup->nonzero_after_trip);
    }
    fputs("]}\n", out);
}

void sim_report_p6_json(FILE *out, const sim_p6_result_t *r, const sim_params_t *prm)
{
    json_open(out, "P6", prm);
    fputs("\"runs\": [", out);
    for (size_t i = 0; i < r->n_runs; ++i) {
        const sim_p6_run_t *run = &r->runs[i];
        fprintf(out, "%s{\"delay_ticks\": %u, ", i ? ", " : "", (unsigned)run->delay_ticks);
        json_stability(out, &run->stab);
        fputs(", ", out);
        json_key_num(out, "p4_ratio", run->p4_ratio, true);
        fputs("\"cases\": [", out);
        for (size_t k = 0; k < SIM_P6_CASES; ++k) {
            if (k) {
                fputs(", ", out);
            }
            p3_case_json(out, &run->cases[k]);
        }
        fputs("]}", out);
    }
    fputs("]}\n", out);
}

/* ---- CSV ---- */

void sim_report_p1_csv(FILE *out, const sim_p1_result_t *r)
{
    fputs("control,omega_rad_s,tau_r_nm\n", out);
    for (size_t i = 0; i < 3u; ++i) {
        for (size_t k = 0; k < SIM_P1_POINTS; ++k) {
            fprintf(out, "%s,%.6g,%.9g\n", sim_control_name(r->rows[i].control),
                    r->rows[i].omega_rad_s[k], r->rows[i].tau_r_nm[k]);
        }
    }
}

void sim_report_p2_csv(FILE *out, const sim_p2_result_t *r)
{
    fputs("tau_des_nm,tau_a_nm\n", out);
    for (size_t i = 0; i < SIM_P2_HOLDS; ++i) {
        fprintf(out, "%.6g,%.9g\n", r->tau_des_nm[i], r->tau_a_nm[i]);
    }
}

void sim_report_p3_csv(FILE *out, const sim_p3_case_t *c)
{
    fputs("f_hz,gain_db,phase_deg,tau_a_amp_nm,clipped\n", out);
    for (size_t i = 0; i < c->n_points; ++i) {
        const sim_p3_point_t *p = &c->points[i];
        fprintf(out, "%.9g,%.9g,%.9g,%.9g,%d\n", p->f_hz, p->gain_db, p->phase_deg, p->tau_a_amp_nm,
                p->clipped ? 1 : 0);
    }
}

/* ---- CAL (sim_cal.h) ---- */

void sim_report_cal_text(FILE *out, const sim_cal_result_t *r)
{
    fprintf(out,
            "CAL  joint-encoder calibration: %s after %.1f s, residual %.4f counts RMS, "
            "largest coefficient error %.2e counts, largest |tau_A| %.3f N m\n",
            sim_cal_state_name(r->state), r->duration_s, r->residual_counts, r->coef_err_max_counts,
            r->max_abs_tau_nm);
    fputs("  k   true cos   true sin    fit cos    fit sin  (counts)\n", out);
    for (size_t k = 0; k < SIM_PLANT_ENC_HARMONICS; ++k) {
        fprintf(out, "  %zu %10.5f %10.5f %10.5f %10.5f\n", k + 1u, r->true_cos[k], r->true_sin[k],
                r->fit_cos[k], r->fit_sin[k]);
    }
    fputs("  encoder           a1          a2          a3    a2_worst    a3_worst  cmd_rms"
          "  P4 rms_full\n",
          out);
    for (int c = 0; c < (int)SIM_CAL_CASES; ++c) {
        const sim_cal_figures_t *f = &r->fig[c];
        fprintf(out, "  %-12s %11.3e %11.3e %11.3e %11.3e %11.3e %8.3f %12.5f\n",
                sim_cal_case_name((sim_cal_case_t)c), f->a1, f->a2, f->a3, f->a2_worst, f->a3_worst,
                f->cmd_rms, f->p4_rms_full);
    }
    fprintf(out,
            "  calibrated / ideal: |a2| %.3f, a2_worst %.3f, a3_worst %.3f, P4 %.3f "
            "(target <= 1.5)\n",
            r->ratio_a2, r->ratio_a2_worst, r->ratio_a3_worst, r->ratio_p4);
}

void sim_report_cal_json(FILE *out, const sim_cal_result_t *r, const sim_params_t *prm)
{
    json_open(out, "CAL", prm);
    fprintf(out, "\"state\": \"%s\", ", sim_cal_state_name(r->state));
    json_key_num(out, "duration_s", r->duration_s, true);
    json_key_num(out, "residual_counts", r->residual_counts, true);
    json_key_num(out, "max_dev_counts", r->max_dev_counts, true);
    json_key_num(out, "max_abs_tau_nm", r->max_abs_tau_nm, true);
    json_key_num(out, "coef_err_max_counts", r->coef_err_max_counts, true);
    fputs("\"harmonics\": [", out);
    for (size_t k = 0; k < SIM_PLANT_ENC_HARMONICS; ++k) {
        fprintf(out, "%s{\"k\": %zu, ", k == 0u ? "" : ", ", k + 1u);
        json_key_num(out, "true_cos", r->true_cos[k], true);
        json_key_num(out, "true_sin", r->true_sin[k], true);
        json_key_num(out, "fit_cos", r->fit_cos[k], true);
        json_key_num(out, "fit_sin", r->fit_sin[k], false);
        fputc('}', out);
    }
    fputs("], \"runs\": [", out);
    for (int c = 0; c < (int)SIM_CAL_CASES; ++c) {
        const sim_cal_figures_t *f = &r->fig[c];
        fprintf(out, "%s{\"encoder\": \"%s\", ", c == 0 ? "" : ", ",
                sim_cal_case_name((sim_cal_case_t)c));
        json_key_num(out, "a1", f->a1, true);
        json_key_num(out, "a2", f->a2, true);
        json_key_num(out, "a3", f->a3, true);
        json_key_num(out, "a2_worst", f->a2_worst, true);
        json_key_num(out, "a3_worst", f->a3_worst, true);
        json_key_num(out, "cmd_rms", f->cmd_rms, true);
        json_key_num(out, "p4_rms_full", f->p4_rms_full, true);
        json_key_num(out, "p4_cmd_rms_full", f->p4_cmd_rms_full, true);
        fprintf(out, "\"fault\": %u}", (unsigned)f->fault);
    }
    fputs("], ", out);
    json_key_num(out, "ratio_a2", r->ratio_a2, true);
    json_key_num(out, "ratio_a2_worst", r->ratio_a2_worst, true);
    json_key_num(out, "ratio_a3_worst", r->ratio_a3_worst, true);
    json_key_num(out, "ratio_p4", r->ratio_p4, true);
    json_key_num(out, "ratio_worst", r->ratio_worst, false);
    fputs("}\n", out);
}
