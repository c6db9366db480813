// SPDX-License-Identifier: Apache-2.0
/*
 * sim_protocols.h - the evaluation protocols P1-P6 of docs/protocols.md, run
 * against the plant with the real firmware (sim_loop.h).
 *
 * Measured signals: tau_A and tau_r = -tau_A are the plant's TRUE spring
 * torque k (th_m - th_h) at each tick (the firmware's own estimate, from the
 * quantised encoders, is not used for the figures).  The motor torque
 * command is the current the firmware commanded, times N K_t of the plant
 * (N m at the output).
 *
 * Joint classes (sim_params.h): each P3 case runs with the design of its
 * class (sim_case_t.cls); P1, P2, P4, P5 and P6 run with the knee class's
 * design; P1 and P4 also run their full row with the ankle's and the hip's
 * design (the knee's is the full row itself) and report each class's
 * effort.  The per-row functions (sim_p1_run_row, sim_p4_run_rows) run the
 * design prm carries, as it is.  A tick is "at the current limit" when the
 * controller clipped its command (FJA_STATUS_TORQUE_CLIPPED) or the current
 * entering the plant is at the plant's limit.  Each run starts a fresh
 * plant and firmware instance.
 *
 * P1 impedance (Table I): desired torque zero (mode ZERO_TORQUE; row "none"
 *    stays DISABLED).  The joint is an ideal velocity source at
 *    omega = +-0.1, +-0.2, +-0.5, +-1, +-2 rad/s, and the plant starts in
 *    steady motion: motor at omega, deflection at the passive equilibrium
 *    -(d_0 + C_M omega + F_c sgn omega) / k for "none" and zero (the ideal)
 *    for the controlled rows.  Discard p1_discard_s, average tau_r over
 *    p1_average_s, fit a1 + a2 sgn + a3 omega.  Every row is run from the
 *    p1_phases start angles theta_0 = (j + 1/2) / p1_phases joint counts
 *    (j = 0 .. p1_phases - 1); a1, a2, a3 are the means of the per-phase
 *    fits, a2_worst and a3_worst the largest magnitudes.  The encoder floor
 *    (the same fit of -k (reading - theta_h)) is reported the same way, and
 *    so are the motor encoder's floor (k (motor reading - theta_m)) and the
 *    controller's own part (tau_r less both floors, fitted per phase).
 *    Effort (every row, the figure is the full row's): cmd_rms is
 *    sqrt of the mean over all windows of the command's variance about the
 *    window's own mean, cmd_rms_worst the largest window's; clip_frac is
 *    the fraction of window ticks at the current limit.
 * P2 linearity (Fig. 8): grounded joint, mode TORQUE, structure FULL;
 *    p2_preroll_s at 0 N m (settling from power-up), then holds at
 *    -20, -15, ..., +20 N m of p2_hold_s each; tau_A averaged over the last
 *    p2_average_s of each hold; line fit (slope, offset, R^2) and the largest
 *    deviation from tau_A = tau_des.  Run at p2_places places within one
 *    joint count, (2 j + 1) / (2 p2_places) of a count above the lower edge
 *    of the count that holds ground_offset_counts; the result is the worst
 *    of each figure (slope farthest from 1, largest |offset|, largest
 *    max_dev, smallest R^2), with every place's figures kept.
 * P3 frequency response (Fig. 9): mode TORQUE, structure FULL, desired torque
 *    A sin(2 pi f t) from t = 0.  Grid: n = ceil(ppo log2(f_max/f_min)) + 1
 *    log-spaced points (at least ppo per octave).  Window: M = max(min
 *    periods, ceil(f min_window_s)) whole periods of N = round(M / (f T))
 *    ticks; f is then moved to M / (N T) (a relative change below 1/(2N))
 *    so the window holds exactly M periods of the sampled sine.  Settle
 *    p3_settle_s, then the single-bin DFT of tau_A against tau_des.
 *    Cases: grounded, ankle_f, knee_f, knee_m, hip_m (docs/protocols.md), the
 *    human joints starting at rest at th_h = 0 and swinging under gravity.
 *    Per case: max |gain dB| and max lag up to 8 Hz, -3 dB bandwidth
 *    (sim_bw_3db_hz), peak gain, the first frequency whose window saw the
 *    current limit, and the physical estimate sqrt(tau_max k / (I_M A)) /
 *    (2 pi).
 * P4 transparency: zero torque, joint an ideal position source
 *    th_h = A sin(2 pi f t); plant starts moving with the joint (as P1);
 *    discard p4_discard_s, RMS of tau_A over p4_average_s; rows none, full;
 *    the full row's command effort as in P1.
 * P5 robustness: P1 (full row, every phase), P3 (every case; grounded only
 *    with p5_all_cases = 0), the stability verdict (hold, P4, ring-down)
 *    with the plant's I_M, C_M, F_c off by +-p5_*_frac and k by
 *    +-p5_stiffness_frac, with 1 .. p5_delay_ticks (1) ticks of undeclared
 *    transport delay, with the undeclared current-loop time constants
 *    p5_current_tau_1_s and p5_current_tau_2_s (1 ms, 1.5 ms), with
 *    p5_current_tau_declared_s (2 ms) in the plant and declared in the
 *    configuration, one at a time, plus the nominal run, and with sensor noise
 *    (p5_noise_motor_rad, p5_noise_joint_rad) over p5_noise_seeds seeds
 *    (seeds noise_seed + 1 ..): its figures are the means over the seeds,
 *    its *_worst the worst seed, and it is stable only if every seed is.
 *    The perturbations add to any perturb_* already set.
 *    Stable (sim_stability_t): no fault latched, every tau_A finite and
 *    |tau_A| < stable_tau_bound_nm throughout, and no ringing: in a
 *    stable_hold_s zero-torque hold on the grounded joint, the AC RMS of
 *    tau_A over its last stable_hold_window_s is at most
 *    stable_ring_rms_nm and no tick is at the current limit, and in P4 at
 *    most stable_p4_clip_frac of the ticks are; and the ring-down
 *    (sim_ring_down_run) settles within stable_ringdown_within_s.
 * P6 declared transport delay: for d = 1 .. p6_max_delay_ticks, the
 *    configuration declares d ticks (ctrl_delay_ticks) and the plant
 *    applies each command d ticks late (plus any undeclared delay_ticks);
 *    P3 for the grounded joint and the male knee, P4 (p4_ratio =
 *    rms_full / rms_none) and the stability verdict of P5.
 *
 * Every function returns FJA_OK or a fja_err_t (FJA_ERR_SIM_FIRMWARE: the
 * firmware refused its configuration or a command).  A latched fault during
 * a run is not an error: it is reported in the result's health.
 */
#ifndef SIM_PROTOCOLS_H
#define SIM_PROTOCOLS_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include "fja_err.h"
#include "sim_loop.h"
#include "sim_params.h"
#include "sim_plant.h"

#ifdef __cplusplus
extern "C" {
#endif

#define SIM_P1_POINTS      10u
#define SIM_P1_MAX_PHASES  16u
#define SIM_P2_HOLDS       9u
#define SIM_P2_MAX_PLACES  8u
#define SIM_P3_MAX_POINTS  256u
#define SIM_P3_CASES       5u
#define SIM_P5_MAX_RUNS    24u
#define SIM_P5_MAX_SEEDS   16u
#define SIM_P6_MAX_DELAY   8u
#define SIM_P6_CASES       2u
#define SIM_EFFORT_CLASSES 3u /* ankle, knee, hip: the classes P1 and P4 report effort for */

/** The i-th class of the effort reports (ankle, knee, hip), i < SIM_EFFORT_CLASSES. */
sim_joint_class_t sim_effort_class(size_t i);

/** How a run went, for the stability verdict. */
typedef struct {
    uint32_t fault;        /**< OR of the latched fault bits seen */
    double max_abs_tau_nm; /**< largest |tau_A| seen */
    bool finite;           /**< every tau_A sample finite */
} sim_health_t;

/** Whether h is stable against bound_nm (no fault, finite, bounded). */
bool sim_health_stable(const sim_health_t *h, double bound_nm);

/** The motor torque command over one or more windows (see the header comment). */
typedef struct {
    double cmd_rms_nm;       /**< sqrt(mean over windows of the command's variance) */
    double cmd_rms_worst_nm; /**< largest window's AC RMS */
    double clip_frac;        /**< ticks at the current limit / window ticks */
    uint64_t clip_ticks;
    uint64_t ticks;
    double var_sum; /**< sum over windows of variance x ticks (for merging) */
} sim_effort_t;

/** Start an effort record (all zero). */
void sim_effort_start(sim_effort_t *e);

/** Fold record b into a. */
void sim_effort_merge(sim_effort_t *a, const sim_effort_t *b);

/* ---- P1 ---- */
/** One fitted quantity of a P1 row, over the phases. */
typedef struct {
    double tau_r_nm[SIM_P1_POINTS]; /**< per velocity, mean over the phases */
    double a1, a2, a3;              /**< means of the per-phase fits */
    double a2_worst, a3_worst;      /**< largest |a2|, |a3| over the phases (>= 0) */
} sim_p1_fit_t;

typedef struct {
    sim_control_t control;
    size_t n_phases;
    double theta0_rad[SIM_P1_MAX_PHASES]; /**< start angle of each phase */
    double omega_rad_s[SIM_P1_POINTS];
    double tau_r_nm[SIM_P1_POINTS];       /**< mean resistive torque -tau_A, mean over phases */
    double a1, a2, a3;                    /**< means of the per-phase fits */
    double a2_worst, a3_worst;            /**< largest |a2|, |a3| over the phases (>= 0) */
    double phase_a[SIM_P1_MAX_PHASES][3]; /**< each phase's fit */
    /* The encoder floor: -k times the mean error of the joint reading over
     * each window, and its fit.  A motor that followed the reading exactly
     * (any controller whose joint path is a linear filter of unit DC gain)
     * would show this row: it is the joint encoder's, not the controller's. */
    double floor_tau_r_nm[SIM_P1_POINTS];
    double floor_a1, floor_a2, floor_a3;
    double floor_a2_worst, floor_a3_worst;
    /* The motor encoder's floor: +k times the mean error of the motor
     * reading over each window.  A controller that holds the measured
     * deflection (motor reading - joint reading) at zero on average leaves
     * the true torque k (<e_h> - <e_m>), so tau_r carries -k <e_h> (the
     * floor above) plus k <e_m> (this one).  With a fine joint encoder the
     * 409,600-count motor encoder is the coarser of the two. */
    sim_p1_fit_t motor_floor;
    /* The controller's own part: the same fit of tau_r minus both floors,
     * per phase (what is left for the control law and its arithmetic). */
    sim_p1_fit_t own;
    sim_effort_t effort;
    sim_health_t health;
} sim_p1_row_t;

typedef struct {
    sim_p1_row_t rows[3]; /**< none, pd, full (the knee class's design) */
    /** the full row's effort with each class's design (sim_effort_class(i));
     * the knee's is rows[2]'s, the same run */
    sim_effort_t class_effort[SIM_EFFORT_CLASSES];
    sim_health_t class_health[SIM_EFFORT_CLASSES];
} sim_p1_result_t;

/** The i-th of the ten P1 velocities (rad/s, ascending), i < SIM_P1_POINTS. */
double sim_p1_velocity(size_t i);

/**
 * One row with prm's design as it is (no class applied).
 * @retval FJA_OK run (a latched fault is in its health)
 * @retval FJA_ERR_NULL prm or row is NULL
 * @retval FJA_ERR_RANGE a plant, delay or protocol parameter out of range
 * @retval FJA_ERR_SIM_FIRMWARE the firmware refused its configuration or a command
 */
int sim_p1_run_row(const sim_params_t *prm, sim_control_t control, sim_p1_row_t *row);
/**
 * The three rows with the knee class's design, and the full row's effort per class.
 * @retval FJA_OK run (a latched fault is in its health)
 * @retval FJA_ERR_NULL prm or res is NULL
 * @retval FJA_ERR_RANGE a plant, delay or protocol parameter out of range
 * @retval FJA_ERR_SIM_FIRMWARE the firmware refused its configuration or a command
 */
int sim_p1_run(const sim_params_t *prm, sim_p1_result_t *res);

/* ---- P2 ---- */
typedef struct {
    double place_counts; /**< where the joint is held, in joint counts */
    double tau_des_nm[SIM_P2_HOLDS];
    double tau_a_nm[SIM_P2_HOLDS]; /**< mean over the end of the hold */
    double slope, offset, max_dev, r2;
} sim_p2_place_t;

typedef struct {
    size_t n_places;
    sim_p2_place_t places[SIM_P2_MAX_PLACES];
    /* the worst of each figure over the places */
    double slope, offset, max_dev, r2;
    double tau_des_nm[SIM_P2_HOLDS];
    double tau_a_nm[SIM_P2_HOLDS]; /**< of the place with the largest max_dev */
    sim_health_t health;
} sim_p2_result_t;

/**
 * P2 with the knee class's design: each place's holds, the fit of tau_A
 * against tau_des.
 * @retval FJA_OK run (a latched fault is in res->health)
 * @retval FJA_ERR_NULL prm or res is NULL
 * @retval FJA_ERR_RANGE a P2, plant or delay parameter out of range
 * @retval FJA_ERR_SIM_FIRMWARE the firmware refused its configuration or a command
 */
int sim_p2_run(const sim_params_t *prm, sim_p2_result_t *res);

/* ---- P3 ---- */
typedef struct {
    const char *name; /**< grounded, ankle_f, knee_f, knee_m, hip_m */
    sim_human_t human;
    sim_joint_class_t cls; /**< the class whose design the case runs */
} sim_case_t;

/** Fill the five cases of docs/protocols.md for prm; returns SIM_P3_CASES. */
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
    char name[16];         /**< the case's name (a copy: the result holds no pointers) */
    sim_joint_class_t cls; /**< the class whose design it ran */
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

/**
 * One case, with the design of its class (sim_params_for_class(prm, c->cls)).
 * @retval FJA_OK run (a latched fault is in its health)
 * @retval FJA_ERR_NULL prm, c or out is NULL
 * @retval FJA_ERR_RANGE a plant, delay or protocol parameter out of range
 * @retval FJA_ERR_SIM_FIRMWARE the firmware refused its configuration or a command
 */
int sim_p3_run_case(const sim_params_t *prm, const sim_case_t *c, sim_p3_case_t *out);
/**
 * Every case of P3 (sim_p3_cases), each with the design of its class.
 * @retval FJA_OK run
 * @retval FJA_ERR_NULL prm or res is NULL
 * @retval FJA_ERR_RANGE a plant or delay parameter out of range
 * @retval FJA_ERR_SIM_FIRMWARE the firmware refused its configuration or a command
 */
int sim_p3_run(const sim_params_t *prm, sim_p3_result_t *res);

/* ---- P4 ---- */
typedef struct {
    double rms_none;
    double rms_full;
    sim_effort_t effort_full; /**< cmd_rms_full, clip_frac_full */
    sim_health_t health_none;
    sim_health_t health_full;
    /** the full row with each class's design (sim_effort_class(i)); the
     * knee's is the full row's, the same run */
    double class_rms_full[SIM_EFFORT_CLASSES];
    sim_effort_t class_effort_full[SIM_EFFORT_CLASSES];
    sim_health_t class_health_full[SIM_EFFORT_CLASSES];
} sim_p4_result_t;

/**
 * The rows none and full with the knee class's design, and the full row
 * with each class's.  csv may be NULL; else rows
 * "control,t_s,theta_h_rad,tau_a_nm,cmd_nm" of the knee design's windows.
 * @retval FJA_OK run (a latched fault is in its health)
 * @retval FJA_ERR_NULL prm or res is NULL
 * @retval FJA_ERR_RANGE a plant, delay or protocol parameter out of range
 * @retval FJA_ERR_SIM_FIRMWARE the firmware refused its configuration or a command
 */
int sim_p4_run(const sim_params_t *prm, sim_p4_result_t *res, FILE *csv);

/**
 * The rows none and full with prm's design as it is (no class runs).
 * @retval FJA_OK run (a latched fault is in its health)
 * @retval FJA_ERR_NULL prm or res is NULL
 * @retval FJA_ERR_RANGE a plant, delay or protocol parameter out of range
 * @retval FJA_ERR_SIM_FIRMWARE the firmware refused its configuration or a command
 */
int sim_p4_run_rows(const sim_params_t *prm, sim_p4_result_t *res, FILE *csv);

/* ---- the stability verdict of P5 and P6 ---- */
typedef struct {
    sim_health_t health;      /**< of every run the verdict covers */
    double hold_ac_rms_nm;    /**< AC RMS of tau_A, last part of the grounded zero-torque hold */
    uint64_t hold_clip_ticks; /**< ticks at the current limit in that window */
    double p4_clip_frac;      /**< fraction of P4 (full) ticks at the current limit */
    double p4_ratio;          /**< P4 rms_full / rms_none */
    double p4_cmd_rms_nm;     /**< P4 (full) command AC RMS */
    /** the ring-down: time from the step until |tau_A - tau_des| stays
     * below stable_ringdown_band_nm to the end of the window; NAN when it
     * is still outside the band at the window's end (never settles) */
    double ring_down_s;
    double ring_down_tail_nm;         /**< largest |e - ref| after stable_ringdown_within_s */
    double ring_down_offset_nm;       /**< mean of tau_A - tau_des after stable_ringdown_within_s */
    double ring_down_floor_offset_nm; /**< the ideal loop's offset (sim_ring_down_t) */
    double ring_down_floor_tail_nm;   /**< the ideal loop's tail (sim_ring_down_t) */
    uint32_t hold_fault;              /**< faults latched in the hold alone */
    uint32_t ring_down_fault;         /**< faults latched in the ring-down alone */
    bool stable;
} sim_stability_t;

/**
 * The hold, P4 and the ring-down of the verdict, for prm with the knee
 * class's design; stab->health starts from their own; the caller merges the
 * health of any other run and calls sim_stability_judge.
 * @retval FJA_OK run
 * @retval FJA_ERR_NULL prm or stab is NULL
 * @retval FJA_ERR_RANGE a plant, delay or protocol parameter out of range
 * @retval FJA_ERR_SIM_FIRMWARE the firmware refused its configuration or a command
 * @retval FJA_ERR_SIM_IO out of memory for the ring-down
 */
int sim_stability_run(const sim_params_t *prm, sim_stability_t *stab);

/** What the ring-down saw; e = tau_A - tau_des after the step. */
typedef struct {
    double settle_s;  /**< from the step until |e - ref| < band to the window's end; NAN: never */
    double tail_nm;   /**< largest |e - ref| after stable_ringdown_within_s */
    double offset_nm; /**< mean of e after stable_ringdown_within_s (a static error) */
    /**
     * The floor: what an ideal loop, one whose measured spring torque
     * k_nom (reading_m - reading_h) equals tau_des at every tick, would
     * leave on the same readings: e_ideal = (k_true / k_nom - 1) tau_des -
     * k_true (eps_m - eps_h), eps each reading's error (noise and
     * quantisation) at its latch.  floor_offset_nm is its mean after
     * stable_ringdown_within_s ((k_true / k_nom - 1) times the step plus
     * the readings' mean error through k_true), floor_tail_nm its largest
     * |e_ideal - ref| there (with sensor noise: the noise's own peak
     * through the spring).
     */
    double floor_offset_nm;
    double floor_tail_nm;
} sim_ring_down_t;

/**
 * The ring-down alone, with prm's design as it is: prm's plant without its
 * Coulomb friction and d_0, the grounded joint, stable_ringdown_settle_s at
 * tau_des = 0 (mode TORQUE), then a step to stable_ringdown_step_nm watched
 * for stable_ringdown_window_s.  ref is 0 (the band is about tau_des), or
 * offset_nm with stable_ringdown_about_final.  health gets the run's samples.
 * @retval FJA_OK run
 * @retval FJA_ERR_NULL prm, rd or health is NULL
 * @retval FJA_ERR_RANGE a plant, delay or protocol parameter out of range
 * @retval FJA_ERR_SIM_FIRMWARE the firmware refused its configuration or a command
 * @retval FJA_ERR_SIM_IO out of memory for the window
 */
int sim_ring_down_run(const sim_params_t *prm, sim_ring_down_t *rd, sim_health_t *health);

/** Set stab->stable from its figures and prm's thresholds. */
void sim_stability_judge(const sim_params_t *prm, sim_stability_t *stab);

/* ---- P5 ---- */
typedef struct {
    char perturbation[32];
    bool stable;
    size_t n_seeds;                  /**< 1, or the noise run's seeds */
    double a2, a3;                   /**< P1 full (mean over phases; over seeds for noise) */
    double a2_worst, a3_worst;       /**< worst phase (and seed) */
    double cmd_rms_nm;               /**< P1 full command AC RMS */
    double bw_3db_hz;                /**< grounded */
    bool bw_beyond_grid;             /**< grounded gain never fell below -3 dB on the grid */
    double bw_case_hz[SIM_P3_CASES]; /**< per case (NAN when not run) */
    double max_gain_db_8hz_case[SIM_P3_CASES];
    double max_lag_deg_8hz_case[SIM_P3_CASES];
    double p4_ratio, p4_ratio_worst; /**< P4 rms_full / rms_none (mean, worst seed) */
    sim_stability_t stab;            /**< worst seed's figures for noise */
    sim_health_t health;
} sim_p5_run_t;

/** The supervision cases of P5 (sim_p5_supervision_case). */
typedef enum {
    SIM_SUP_RING_DOWN = 0,          /**< grounded, no F_c or d_0, a step after the settling */
    SIM_SUP_RING_DOWN_FRICTION = 1, /**< the same on the full plant */
    SIM_SUP_KNEE_SWING = 2,         /**< P4's position source, zero torque, from steady motion */
    SIM_SUP_KNEE_M = 3,             /**< the male knee swinging, a 1 N m, 2 Hz torque sine */
    SIM_SUP_CASES = 4
} sim_sup_case_t;

/** What the supervision did in one case. */
typedef struct {
    char name[24]; /**< ring_down, ring_down_friction, knee_swing, knee_m (a copy: no pointers) */
    uint32_t undeclared_ticks;   /**< transport delay the configuration does not declare */
    uint32_t declared_ticks;     /**< transport delay it declares */
    uint32_t first_cause;        /**< fja_fault_t first latched, 0: none */
    uint32_t causes;             /**< every latched cause, bit (1 << code) */
    double trip_s;               /**< from the onset to the latching tick; NAN: none */
    double fault_value;          /**< the first cause's FAULT value */
    uint32_t nonzero_after_trip; /**< ticks from the latching on with a nonzero command */
    uint32_t osc_peak_count;     /**< the oscillation check's longest chain */
    uint32_t osc_peak_grow;      /**< its longest growing chain (fja_osc_mon.h) */
} sim_sup_result_t;

/**
 * One supervision case with the knee class's design and prm's plant: the
 * plant applies undeclared + declared ticks late, the configuration
 * declares `declared`.  Onset: the step (ring-downs: tau_des 0 for
 * stable_ringdown_settle_s, then stable_ringdown_step_nm) or the enable
 * (the swings); watched for stable_ringdown_window_s after it.
 * @retval FJA_OK run
 * @retval FJA_ERR_NULL prm or out is NULL
 * @retval FJA_ERR_RANGE not a case, or a plant or delay parameter out of range
 * @retval FJA_ERR_SIM_FIRMWARE the firmware refused its configuration or a command
 * @retval FJA_ERR_SIM_IO out of memory for the loop
 */
int sim_p5_supervision_case(const sim_params_t *prm, sim_sup_case_t c, uint32_t undeclared,
                            uint32_t declared, sim_sup_result_t *out);

typedef struct {
    size_t n_runs;
    sim_p5_run_t runs[SIM_P5_MAX_RUNS]; /**< runs[0] is the nominal plant */
    /** each supervision case with p5_supervision_ticks undeclared ticks
     * (two by default): OSCILLATION must latch first, within 100 ms */
    sim_sup_result_t supervision[SIM_SUP_CASES];
} sim_p5_result_t;

/** One run of P5's list: how its plant and configuration differ from the nominal ones. */
typedef struct {
    char name[32];                                       /**< as sim_p5_run_t.perturbation */
    double d_inertia, d_damping, d_coulomb, d_stiffness; /**< added to perturb_* (fractions) */
    uint32_t d_delay;     /**< ticks added to the plant's undeclared delay */
    double current_tau_s; /**< > 0: replaces the plant's current-loop time constant */
    bool declared;        /**< current_tau_s is declared in the configuration as well */
    bool noise;           /**< the noise run over p5_noise_seeds seeds */
} sim_p5_perturbation_t;

/** P5's list for prm (sim_p5_run gives it the knee class's parameters), in
 * its order, the nominal plant first; returns the count, at most
 * SIM_P5_MAX_RUNS. */
size_t sim_p5_perturbations(const sim_params_t *prm, sim_p5_perturbation_t out[SIM_P5_MAX_RUNS]);

/**
 * One run of P5's list on prm: P1 full, P3 (every case, or the grounded
 * one, p5_all_cases) and the stability verdict; for the noise run each
 * seed, the figures as sim_p5_run_t says.  sim_p5_run runs each of the
 * list's with the knee class's parameters.
 * @retval FJA_OK run
 * @retval FJA_ERR_NULL an argument is NULL
 * @retval FJA_ERR_RANGE a parameter of the run out of range
 * @retval FJA_ERR_SIM_FIRMWARE the firmware refused its configuration or a command
 * @retval FJA_ERR_SIM_IO out of memory for a run
 */
int sim_p5_run_one(const sim_params_t *prm, const sim_p5_perturbation_t *p, sim_p5_run_t *run);

/**
 * P5: P1, P3 and the stability verdict on the nominal and each perturbed
 * plant, then each supervision case.
 * @retval FJA_OK run
 * @retval FJA_ERR_NULL prm or res is NULL
 * @retval FJA_ERR_RANGE a parameter of a run out of range
 * @retval FJA_ERR_SIM_FIRMWARE the firmware refused its configuration or a command
 * @retval FJA_ERR_SIM_IO out of memory for a run
 */
int sim_p5_run(const sim_params_t *prm, sim_p5_result_t *res);

/* ---- P6 ---- */
typedef struct {
    uint32_t delay_ticks;
    bool stable;
    sim_p3_case_t cases[SIM_P6_CASES]; /**< grounded, knee_m */
    double p4_ratio;
    sim_stability_t stab;
} sim_p6_run_t;

typedef struct {
    size_t n_runs;
    sim_p6_run_t runs[SIM_P6_MAX_DELAY];
} sim_p6_result_t;

/**
 * P6 with the knee class's design: for each declared delay of 1 ..
 * p6_max_delay_ticks ticks, the stability verdict and
 * P3's cases.
 * @retval FJA_OK run
 * @retval FJA_ERR_NULL prm or res is NULL
 * @retval FJA_ERR_RANGE the delay count or a parameter of a run out of range
 * @retval FJA_ERR_SIM_FIRMWARE the firmware refused its configuration or a command
 * @retval FJA_ERR_SIM_IO out of memory for a run
 */
int sim_p6_run(const sim_params_t *prm, sim_p6_result_t *res);

#ifdef __cplusplus
}
#endif

#endif /* SIM_PROTOCOLS_H */
