// SPDX-License-Identifier: Apache-2.0
/*
 * sim_report.h - printing the protocol results: a readable table with the
 * paper's figures beside ours, one JSON object per protocol per line (keys
 * of docs/protocols.md, plus extra keys), and CSV for plotting.
 *
 * JSON: numbers with 9 significant digits; a non-finite number is written as
 * null (e.g. sat_limit_hz when the current limit was never reached).  Extra
 * keys: "stable"/"fault" per row or case, "bw_3db_beyond_grid" (the gain
 * never fell below -3 dB on the grid, so bw_3db_hz is the grid's top),
 * "sat_formula_hz", per-point "clipped" and "tau_a_amp", P2 "holds" and
 * "places" (each place's figures), P1 per-row "phases" (each phase's fit),
 * "cmd_rms"/"cmd_rms_worst"/"clip_frac" on every P1 row, P5 "a2_worst",
 * "a3_worst", "cmd_rms", "p4_ratio", the hold's "hold_ac_rms" and
 * "hold_clip_ticks", "p4_clip_frac", "ring_down_tail" (largest
 * |tau_A - tau_des| after stable_ringdown_within_s), and per-case 8 Hz
 * figures; P1 "clip_frac_by_class", P4 "rms_full_by_class" and
 * "clip_frac_full_by_class".
 *
 * Every JSON object carries "reference": "default", "hires" or "custom"
 * (sim_params_reference_name of the parameters it ran with).  The
 * ring-down's "ring_down_s" (P5 runs, P6 runs) is null when tau_A - tau_des
 * never settled within the window.
 */
#ifndef SIM_REPORT_H
#define SIM_REPORT_H

#include <stdio.h>

#include "sim_cal.h"
#include "sim_params.h"
#include "sim_protocols.h"

#ifdef __cplusplus
extern "C" {
#endif

void sim_report_p1_text(FILE *out, const sim_p1_result_t *r);
void sim_report_p2_text(FILE *out, const sim_p2_result_t *r);
void sim_report_p3_text(FILE *out, const sim_p3_result_t *r);
void sim_report_p4_text(FILE *out, const sim_p4_result_t *r);
void sim_report_p5_text(FILE *out, const sim_p5_result_t *r, const sim_params_t *prm);
void sim_report_p6_text(FILE *out, const sim_p6_result_t *r);

void sim_report_p1_json(FILE *out, const sim_p1_result_t *r, const sim_params_t *prm);
/** Protocol CAL (sim_cal.h): a table, or one JSON object with the keys of docs/protocols.md. */
void sim_report_cal_text(FILE *out, const sim_cal_result_t *r);
void sim_report_cal_json(FILE *out, const sim_cal_result_t *r, const sim_params_t *prm);
void sim_report_p2_json(FILE *out, const sim_p2_result_t *r, const sim_params_t *prm);
void sim_report_p3_json(FILE *out, const sim_p3_result_t *r, const sim_params_t *prm);
void sim_report_p4_json(FILE *out, const sim_p4_result_t *r, const sim_params_t *prm);
void sim_report_p5_json(FILE *out, const sim_p5_result_t *r, const sim_params_t *prm);
void sim_report_p6_json(FILE *out, const sim_p6_result_t *r, const sim_params_t *prm);

/** CSV: control,omega_rad_s,tau_r_nm (one line per row and velocity). */
void sim_report_p1_csv(FILE *out, const sim_p1_result_t *r);
/** CSV: tau_des_nm,tau_a_nm. */
void sim_report_p2_csv(FILE *out, const sim_p2_result_t *r);
/** CSV: f_hz,gain_db,phase_deg,tau_a_amp_nm,clipped for one case. */
void sim_report_p3_csv(FILE *out, const sim_p3_case_t *c);

#ifdef __cplusplus
}
#endif

#endif /* SIM_REPORT_H */
