/*
 * sim_protocols.h - the evaluation protocols P1-P5 of docs/protocols.md, run
 * against the plant with the real firmware (sim_loop.h).
 *
 * Measured signals: tau_A and tau_r = -tau_A are the plant's TRUE spring
 * torque k (th_m - th_h) at each tick (the firmware's own estimate, from the
 * quantised encoders, is not used for the figures).  Each run starts a fresh
 * plant and firmware instance.
 *
 * P1 impedance (Table I): desired torque zero (mode ZERO_TORQUE; row "none"
 *    stays DISABLED).  The joint is an ideal velocity source at
 *    omega = +-0.1, +-0.2, +-0.5, +-1, +-2 rad/s from th_h = 0, and the plant
 *    starts in steady motion: motor at omega, deflection at the passive
 *    equilibrium -(d_0 + C_M omega + F_c sgn omega) / k for "none" and zero
 *    (the ideal) for the controlled rows.  Discard p1_discard_s, average
 *    tau_r over p1_average_s, fit a1 + a2 sgn + a3 omega.
 * P2 linearity (Fig. 8): grounded joint, mode TORQUE, structure FULL;
 *    p2_preroll_s at 0 N m (settling from power-up), then holds at
 *    -20, -15, ..., +20 N m of p2_hold_s each; tau_A averaged over the last
 *    p2_average_s of each hold; line fit (slope, offset, R^2) and the largest
 *    deviation from tau_A = tau_des.
 * P3 frequency response (Fig. 9): mode TORQUE, structure FULL, desired torque
 *    A sin(2 pi f t) from t = 0.  Grid: n = ceil(ppo log2(f_max/f_min)) + 1
 *    log-spaced points (at least ppo per octave).  Window: M = max(min
 *    periods, ceil(f min_window_s)) whole periods of N = round(M / (f T))
 *    ticks; f is then moved to M / (N T) (a relative change below 1/(2N))
 *    so the window holds exactly M periods of the sampled sine.  Settle
 *    p3_settle_s, then the single-bin DFT of tau_A against tau_des.
 *    Cases: grounded, ankle_f, knee_f, knee_m (docs/protocols.md), the human
 *    joints starting at rest at th_h = 0 and swinging under gravity.
 *    Per case: max |gain dB| and max lag up to 8 Hz, -3 dB bandwidth
 *    (sim_bw_3db_hz), peak gain, the first frequency whose window saw the
 *    current limit (status TORQUE_CLIPPED or |i| at the plant limit), and
 *    the physical estimate sqrt(tau_max k / (I_M A)) / (2 pi).
 * P4 transparency: zero torque, joint an ideal position source
 *    th_h = A sin(2 pi f t); plant starts moving with the joint (as P1);
 *    discard p4_discard_s, RMS of tau_A over p4_average_s; rows none, full.
 * P5 robustness: P1 (full row) and P3 (grounded; all cases with
 *    p5_all_cases = 1) with the plant's I_M, C_M, F_c off by +-p5_*_frac, k
 *    by +-p5_stiffness_frac, and p5_delay_ticks extra command delay, one
 *    at a time, plus the nominal run.  The perturbations add to any perturb_*
 *    already set.  A run is stable when no fault latched, every tau_A sample
 *    was finite and |tau_A| < stable_tau_bound_nm throughout.
 *
 * Every function returns SIM_OK or a sim_err_t (SIM_ERR_FIRMWARE: the
 * firmware refused its configuration or a command).  A latched fault during
 * a run is not an error: it is reported in the result's health.
 */
#ifndef SIM_PROTOCOLS_H
#define SIM_PROTOCOLS_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include "sim_err.h"
#include "sim_loop.h"
#include "sim_params.h"
#include "sim_plant.h"

#ifdef __cplusplus
extern "C" {
#endif

#define SIM_P1_POINTS     10u
#define SIM_P2_HOLDS      9u
#define SIM_P3_MAX_POINTS 256u
#define SIM_P3_CASES      4u
#define SIM_P5_MAX_RUNS   10u

/** How a run went, for the stability verdict. */
typedef struct {
    uint32_t fault;        /**< OR of the latched fault bits seen */
    double max_abs_tau_nm; /**< largest |tau_A| seen */
    bool finite;           /**< every tau_A sample finite */
} sim_health_t;

/** Whether h is stable against bound_nm (see P5 above). */
bool sim_health_stable(const sim_health_t *h, double bound_nm);

/* ---- P1 ---- */
typedef struct {
    sim_control_t control;
    double omega_rad_s[SIM_P1_POINTS];
    double tau_r_nm[SIM_P1_POINTS]; /**< mean resistive torque -tau_A */
    double a1, a2, a3;
    /* The encoder floor: -k times the mean error of the joint reading over
     * each window, and its fit.  A motor that followed the reading exactly
     * (any controller whose joint path is a linear filter of unit DC gain)
     * would show this row: it is the joint encoder's, not the controller's. */
    double floor_tau_r_nm[SIM_P1_POINTS];
    double floor_a1, floor_a2, floor_a3;
    sim_health_t health;
} sim_p1_row_t;

typedef struct {
    sim_p1_row_t rows[3]; /**< none, pd, full */
} sim_p1_result_t;

/** The i-th of the ten P1 velocities (rad/s, ascending), i < SIM_P1_POINTS. */
double sim_p1_velocity(size_t i);

int sim_p1_run_row(const sim_params_t *prm, sim_control_t control, sim_p1_row_t *row);
int sim_p1_run(const sim_params_t *prm, sim_p1_result_t *res);

/* ---- P2 ---- */
typedef struct {
    double tau_des_nm[SIM_P2_HOLDS];
    double tau_a_nm[SIM_P2_HOLDS]; /**< mean over the end of the hold */
    double slope, offset, max_dev, r2;
    sim_health_t health;
} sim_p2_result_t;

int sim_p2_run(const sim_params_t *prm, sim_p2_result_t *res);

/* ---- P3 ---- */
typedef struct {
    const char *name; /**< grounded, ankle_f, knee_f, knee_m */
    sim_human_t human;
} sim_case_t;

/** Fill the four cases of docs/protocols.md for prm; returns SIM_P3_CASES. */
size_t sim_p3_cases(const sim_params_t *prm, sim_case_t cases[SIM_P3_CASES]);

/** Fill the nominal frequency grid; returns the number of points. */
size_t sim_p3_grid(const sim_params_t *prm, double f_hz[SIM_P3_MAX_POINTS]);

typedef struct {
    double f_hz; /**< frequency actually used */
    double gain_db;
    double phase_deg;    /**< unwrapped along the grid */
    double tau_a_amp_nm; /**< amplitude of tau_A at f */
    bool clipped;        /**< the current limit was reached in the window */
} sim_p3_point_t;

typedef struct {
    const char *name;
    size_t n_points;
    sim_p3_point_t points[SIM_P3_MAX_POINTS];
    double max_gain_db_8hz; /**< largest |gain dB| for f <= 8 Hz */
    double max_lag_deg_8hz; /**< largest -phase for f <= 8 Hz */
    double bw_3db_hz;
    bool bw_beyond_grid; /**< the gain never fell below -3 dB (bw >= f_max) */
    double peak_db;
    double sat_limit_hz;   /**< NAN when the limit was never reached */
    double sat_formula_hz; /**< sqrt(tau_max k / (I_M A)) / (2 pi) */
    sim_health_t health;
} sim_p3_case_t;

typedef struct {
    size_t n_cases;
    sim_p3_case_t cases[SIM_P3_CASES];
} sim_p3_result_t;

int sim_p3_run_case(const sim_params_t *prm, const sim_case_t *c, sim_p3_case_t *out);
int sim_p3_run(const sim_params_t *prm, sim_p3_result_t *res);

/* ---- P4 ---- */
typedef struct {
    double rms_none;
    double rms_full;
    sim_health_t health_none;
    sim_health_t health_full;
} sim_p4_result_t;

/** csv may be NULL; else rows "control,t_s,theta_h_rad,tau_a_nm" of the RMS windows. */
int sim_p4_run(const sim_params_t *prm, sim_p4_result_t *res, FILE *csv);

/* ---- P5 ---- */
typedef struct {
    char perturbation[24];
    bool stable;
    double a2, a3;
    double bw_3db_hz;                /**< grounded */
    bool bw_beyond_grid;             /**< grounded gain never fell below -3 dB on the grid */
    double bw_case_hz[SIM_P3_CASES]; /**< per case (NAN when not run) */
    sim_health_t health;
} sim_p5_run_t;

typedef struct {
    size_t n_runs;
    sim_p5_run_t runs[SIM_P5_MAX_RUNS]; /**< runs[0] is the nominal plant */
} sim_p5_result_t;

int sim_p5_run(const sim_params_t *prm, sim_p5_result_t *res);

#ifdef __cplusplus
}
#endif

#endif /* SIM_PROTOCOLS_H */
