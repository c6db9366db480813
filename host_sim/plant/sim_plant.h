// SPDX-License-Identifier: Apache-2.0
/*
 * sim_plant.h - the flexible joint actuator and the human joint it drives,
 * in double precision, for closed-loop simulation on the host.
 *
 * Model (docs/protocols.md, equation (1) of the paper with sin(theta_H) kept), all
 * at the output side of the gearbox:
 *
 *   motor  I_M th_m'' + C_M th_m' + F(th_m') + d_0 + k (th_m - th_h) = tau_m
 *   joint  I_H th_h'' + C_H th_h' + m g l sin(th_h) = k (th_m - th_h) + tau_H
 *
 *   tau_m = N K_t i,   T_i i' = sat(i_cmd) - i   (current loop, |i| <= i_max)
 *
 * d_0 is a constant load torque on the motor, subtracted like friction: with
 * zero current and the joint driven at a constant omega the resistive torque
 * is tau_r = -k (th_m - th_h) = d_0 + C_M omega + F_c sgn(omega), which with
 * d_0 = -1.509 N m gives the paper's No Control row of Table I.
 *
 * Friction F: Coulomb friction F_c sgn(th_m') with stiction F_s = r F_c
 * (r = stiction_ratio >= 1), as a Karnopp-style stick/slip model with an
 * explicit stick state, so the motor can really stop:
 *   - slipping: F = F_c dir, dir = sgn(th_m') held over each RK4 substep;
 *   - a velocity that changes sign inside a substep is set to exactly zero
 *     at the end of that substep (the turning point, to within one substep);
 *   - at rest (th_m' == 0) the net non-friction torque
 *         T = tau_m - d_0 - k (th_m - th_h)
 *     is compared with F_s at the start of every substep: |T| <= F_s keeps
 *     the motor stuck (th_m frozen, th_m' = 0, friction = T exactly);
 *     otherwise it breaks away with dir = sgn(T).
 *   No smoothing velocity scale is involved, so there is no stiff friction
 *   slope for the integrator, and a stopped motor has no creep.  With
 *   F_c = 0 the stick logic is off altogether (pure viscous motor).
 *
 * Human side (sim_human_t): grounded (th_h held at a fixed angle), a joint
 * swinging under gravity and the spring (the equation above), an ideal
 * velocity source th_h = th_0 + omega t, or an ideal position source
 * th_h = th_0 + A sin(2 pi f t).  The sources are not affected by the spring.
 *
 * Integration: one call of sim_plant_step advances one control tick with the
 * current command held constant (zero-order hold), in cfg.substeps fixed
 * substeps h = tick / substeps; the friction and stick logic above acts at
 * the substep boundaries.  Within the tick the current follows its lag
 * exactly (linear, constant input): i(t) = i_c + (i_0 - i_c) exp(-t / T_i).
 * The mechanics:
 *   - SIM_INTEGRATOR_RK4: classical RK4 on [th_m, w_m, th_h, w_h] for every
 *     human case (the reference method);
 *   - SIM_INTEGRATOR_EXACT (default): for the grounded joint and the two
 *     ideal sources the slipping motor is linear between friction events,
 *         I_M th'' + C_M th' + k th = u(s),
 *         u(s) = N K_t i(s) - d_0 - F_c dir + k th_h(s),
 *     with every term of u a constant, exp(-s/T_i), a ramp s, or
 *     cos / sin(2 pi f s) over the substep; so each substep is advanced with
 *     its exact transition  x(h) = Phi x(0) + sum_k Gamma_k u_k,  Phi and
 *     Gamma_k computed once at init by integrating the linear model over h
 *     with 256 RK4 steps (exact to rounding).
 *     The swinging joint (sim_plant_swing.c): with the gravity linearised
 *     about 0 and the rest of it, n = mgl (th_h - sin th_h), taken as the
 *     cubic through its values at the four Lobatto nodes of the tick
 *     (found by fixed-point iteration, Lobatto IIIA collocation of order 6),
 *     the model is linear with known inputs; the tick and one substep are
 *     tables of its response, made at init by RK4 at 256 steps per
 *     substep.  A tick without a friction event at its substep ends is one
 *     table look-up; from the first substep with an event on, substep by
 *     substep, the event located inside its substep on the state's Taylor
 *     series.  Exact for the linear part, order 6 for the gravity.
 *   Both agree to ~1e-10 relative (tests/integration/test_sim_plant.c); for
 *   the swinging joint exact and RK4 at 64 substeps to ~1e-11 rad.
 *
 * Encoders: latched by sim_plant_encoders at the present time (call it at the
 * tick, before the step).  Angle plus optional Gaussian noise, then
 * truncating quantisation count = floor(angle * cpr / 2 pi).  The motor
 * counter is free-running: raw = count mod 2^32.  The joint encoder is
 * absolute: raw = count mod cpr_joint (14 bit: 16384).  The joint encoder
 * may have a periodic error (eccentricity, disc and read-head harmonics):
 * it quantises th_h + e(th_h) 2 pi / cpr_joint with
 *     e(th) = sum_k joint_err_counts[k-1] sin(k th + joint_err_phase_rad[k-1])
 * in counts, k = 1 .. SIM_PLANT_ENC_HARMONICS (th_h = 0 is raw count 0, so
 * th is the angle of the encoder's disc).  As coefficients of the reading's
 * error, e = sum_k c_k cos(k th) + s_k sin(k th) with c_k = A_k sin(phi_k),
 * s_k = A_k cos(phi_k) (sim_plant_joint_err_coeffs: what an exact
 * calibration holds).
 *
 * Sample age: by default both encoders latch the present state.  With
 * cfg.motor_age_s (cfg.joint_age_s) > 0 the motor (joint) encoder latches
 * its angle of that long before, up to two ticks: what a transport that
 * latches one encoder earlier than the other delivers.  The past angle is
 * the cubic through the angle and velocity at the two ends of the tick that
 * holds that instant (kept for the last two ticks); a prescribed joint
 * (grounded, the sources) is taken at that instant exactly.  The cubic's
 * error within a tick is of order T^4 / 384 times the angle's fourth
 * derivative: for the reference actuator a small fraction of a motor count.
 *
 * All state is in the caller's sim_plant_t; no globals, no allocation.
 */
#ifndef SIM_PLANT_H
#define SIM_PLANT_H

#include <stdbool.h>
#include <stdint.h>

#include "fja_err.h"
#include "sim_rng.h"

#ifdef __cplusplus
extern "C" {
#endif

#define SIM_PLANT_MAX_SUBSTEPS 64u
#define SIM_SW_STEP_MAX        16 /**< highest degree of the swinging joint's step response */

/** What the human side of the spring does. */
typedef enum {
    SIM_HUMAN_GROUNDED = 0, /**< th_h held at theta0_rad (paper's Case 2) */
    SIM_HUMAN_SWING = 1,    /**< free joint under gravity, driven by the spring and torque_nm */
    SIM_HUMAN_VELOCITY = 2, /**< th_h = theta0_rad + velocity_rad_s t */
    SIM_HUMAN_POSITION = 3  /**< th_h = theta0_rad + amplitude_rad sin(2 pi freq_hz t) */
} sim_human_kind_t;

/** How the mechanics are integrated (see the header comment). */
typedef enum {
    SIM_INTEGRATOR_EXACT = 0, /**< exact substep transitions where linear, else RK4 */
    SIM_INTEGRATOR_RK4 = 1    /**< RK4 everywhere */
} sim_integrator_t;

/** Inputs of the linear motor model over one substep, by time profile. */
typedef enum {
    SIM_PROFILE_CONST = 0, /**< 1 */
    SIM_PROFILE_EXP = 1,   /**< exp(-s / T_i) */
    SIM_PROFILE_RAMP = 2,  /**< s */
    SIM_PROFILE_COS = 3,   /**< cos(2 pi f s), f of the position source */
    SIM_PROFILE_SIN = 4,   /**< sin(2 pi f s) */
    SIM_PROFILE_COUNT_ = 5
} sim_profile_t;

/** Exact one-substep transition of the slipping motor, x = [th_m, w_m]. */
typedef struct {
    double phi[2][2];
    double gamma[SIM_PROFILE_COUNT_][2]; /**< response to a unit torque of each profile */
} sim_motor_zoh_t;

/**
 * Swinging joint, exact integrator (sim_plant_swing.c): the state at an
 * instant of a span (the tick, or one substep) is a fixed linear
 * combination of these columns, taken at the span start.  The human torque
 * tau_H + n(s) enters as its coefficients of sigma^0 .. sigma^3, sigma =
 * s / span.
 */
typedef enum {
    SIM_SW_TH_M = 0, /**< th_m */
    SIM_SW_W_M = 1,  /**< w_m */
    SIM_SW_TH_H = 2, /**< th_h */
    SIM_SW_W_H = 3,  /**< w_h */
    SIM_SW_U_MC = 4, /**< constant motor torque N K_t i_cmd - d_0 - friction */
    SIM_SW_U_ME = 5, /**< amplitude of the motor torque N K_t (i_0 - i_cmd) exp(-s / T_i) */
    SIM_SW_H0 = 6,   /**< human torque coefficients of sigma^0 .. sigma^3 (6 .. 9) */
    SIM_SW_COLS = 10
} sim_swing_col_t;

/** [th_m, w_m, th_h, w_h] at one instant: sum over the columns of c[col] times the column. */
typedef struct {
    double c[SIM_SW_COLS][4];
} sim_swing_rows_t;

/** Swinging joint, one friction regime (motor slipping, or held by stiction). */
typedef struct {
    sim_swing_rows_t bnd[SIM_PLANT_MAX_SUBSTEPS]; /**< the tick, at the end of substep j */
    sim_swing_rows_t node[2]; /**< the tick, at its two interior Lobatto nodes */
    sim_swing_rows_t sub;     /**< one substep (sigma = s / h) */
    double w_bnd[SIM_SW_COLS][SIM_PLANT_MAX_SUBSTEPS];  /**< w_m of bnd[j], by column */
    double th_bnd[SIM_SW_COLS][SIM_PLANT_MAX_SUBSTEPS]; /**< th_h of bnd[j], by column */
    double th_node[SIM_SW_COLS][3]; /**< th_h at nodes 1, 2 and the tick end, by column */
    double w_chord[SIM_SW_COLS];    /**< largest distance of w_bnd[col][j] from its chord */
    double dth[3][4]; /**< d th_h / d n_j at nodes 1, 2 and the tick end (n_j: node values) */
    double gsum;      /**< largest row sum of |dth| over n_1 .. n_3 */
    double rho;       /**< 2 mgl gsum: contraction bound of the gravity fixed point */
} sim_swing_table_t;

typedef struct {
    sim_human_kind_t kind;
    double theta0_rad;      /**< GROUNDED: the held angle; sources: the offset */
    double inertia_kgm2;    /**< SWING: I_H > 0 */
    double damping_nms_rad; /**< SWING: C_H >= 0 */
    double mgl_nm;          /**< SWING: m g l >= 0 */
    double torque_nm;       /**< SWING: constant human torque tau_H */
    double velocity_rad_s;  /**< VELOCITY: omega */
    double amplitude_rad;   /**< POSITION: A */
    double freq_hz;         /**< POSITION: f >= 0 */
} sim_human_t;

/** Harmonics of the joint encoder's periodic error (1 .. 8 per revolution). */
#define SIM_PLANT_ENC_HARMONICS 8u

/** Largest |amplitude| of one harmonic of that error, joint counts. */
#define SIM_PLANT_ENC_ERR_MAX_COUNTS 50.0

/** Physical parameters of one plant (not changed by sim_plant_step). */
typedef struct {
    double inertia_kgm2;           /**< I_M reflected to the output, > 0 */
    double damping_nms_rad;        /**< C_M >= 0 */
    double coulomb_nm;             /**< F_c >= 0 */
    double stiction_ratio;         /**< F_s / F_c, >= 1 */
    double load_torque_nm;         /**< d_0 (sign as in the equation above) */
    double stiffness_nm_rad;       /**< k > 0 */
    double gear_ratio;             /**< N > 0 */
    double torque_constant_nm_a;   /**< K_t at the motor, > 0 */
    double current_limit_a;        /**< |i| <= this, > 0 */
    double current_tau_s;          /**< T_i >= 0 (0: ideal current loop) */
    uint32_t motor_counts_per_rev; /**< motor encoder counts per OUTPUT rev, >= 2 */
    uint32_t joint_counts_per_rev; /**< joint encoder counts per rev and raw modulus, >= 2 */
    double motor_noise_rad; /**< std dev of Gaussian noise on the latched motor angle, >= 0 */
    double joint_noise_rad; /**< same for the joint angle, >= 0 */
    uint64_t noise_seed;    /**< seed of the noise generator */
    /** Periodic error of the joint encoder (see "Encoders" above): amplitude of
     * harmonic k = 1 .. SIM_PLANT_ENC_HARMONICS, in joint counts, |.| <= 50
     * (all zero: an ideal encoder, and the reading is not touched) */
    double joint_err_counts[SIM_PLANT_ENC_HARMONICS];
    double joint_err_phase_rad[SIM_PLANT_ENC_HARMONICS]; /**< its phase, finite */
    double motor_age_s; /**< the motor encoder latches this long before the present, 0..2 ticks */
    double joint_age_s; /**< the same for the joint encoder (see "Sample age" above) */
    uint32_t substeps;  /**< substeps per tick, 1..SIM_PLANT_MAX_SUBSTEPS */
    sim_integrator_t integrator;
    double tick_s; /**< control period, > 0 */
    sim_human_t human;
} sim_plant_cfg_t;

/** Plant instance; fields may be read by the caller, written only through the API. */
typedef struct {
    sim_plant_cfg_t cfg;
    uint64_t ticks; /**< ticks integrated so far; t = ticks * tick_s */
    double t_s;
    double theta_m_rad, omega_m_rad_s;
    double theta_h_rad, omega_h_rad_s;
    double current_a;      /**< actual motor current */
    double current_cmd_a;  /**< command of the last step, after the clamp */
    bool stuck;            /**< motor held by stiction */
    int8_t slip_dir;       /**< direction of the last slip (+1 / -1) */
    uint64_t stick_events; /**< transitions into the stuck state (diagnostic) */
    /** A reading fault (sim_plant_set_reading_fault): added to each encoder's
     * angle before it is quantised, [0] motor, [1] joint, rad; 0: none */
    double read_offset_rad[2];
    double read_drift_rad[2]; /**< what the offset moves by at each latch, rad */
    sim_rng_t rng;
    /** [th_m, w_m, th_h, w_h] at the end of the last three ticks, [0] the
     * present (kept for the sample ages; before the first ticks, the state
     * carried back at its velocity) */
    double past[3][4];
    /* precomputed at init */
    double h_s; /**< substep */
    double inv_inertia;
    double inv_inertia_h; /**< 1 / I_H (swing) */
    double stiction_nm;
    double torque_per_amp_nm;                       /**< N K_t */
    double decay[2u * SIM_PLANT_MAX_SUBSTEPS + 1u]; /**< exp(-m h / (2 T_i)) */
    bool exact;          /**< the exact substep transition applies to this human case */
    sim_motor_zoh_t zoh; /**< one substep */
    sim_motor_zoh_t zoh_tick[SIM_PLANT_MAX_SUBSTEPS]; /**< tick start to the end of substep j */
    bool swing_exact;          /**< SWING with SIM_INTEGRATOR_EXACT (and its conditions met) */
    double swing_lag[4][4];    /**< Lagrange polynomials of the nodes: coefficient of sigma^k */
    double swing_extrap[3][4]; /**< the same at 1 + node 1..3 (the last tick's cubic carried on) */
    bool swing_nodes_ok;       /**< swing_nodes hold the last tick's gravity correction */
    double swing_nodes[4];     /**< the gravity correction at the last tick's nodes */
    double swing_th_end;       /**< th_h at the end of the last tick */
    int swing_series_deg;      /**< degree of the event series over a substep */
    /** slipping motor: response to a unit motor torque from rest, coefficients of (s / h)^k */
    double swing_step[SIM_SW_STEP_MAX + 1][4];
    int swing_step_deg;
    sim_swing_table_t swing_slip; /**< motor slipping */
    sim_swing_table_t swing_held; /**< motor held (only with F_c > 0) */
} sim_plant_t;

/** The reference actuator of docs/protocols.md, grounded at angle 0, no noise, 10 substeps. */
void sim_plant_cfg_default(sim_plant_cfg_t *cfg);

/**
 * Validate cfg and start the plant at rest: th_m = th_h = their value at
 * t = 0, zero current.  Returns FJA_OK, FJA_ERR_NULL or FJA_ERR_RANGE.
 * @retval FJA_OK started
 * @retval FJA_ERR_NULL p or cfg is NULL
 * @retval FJA_ERR_RANGE a parameter outside its range, NaN or infinite
 */
int sim_plant_init(sim_plant_t *p, const sim_plant_cfg_t *cfg);

/** Set the motor state (e.g. steady motion at the start of a run). */
void sim_plant_set_motor(sim_plant_t *p, double theta_m_rad, double omega_m_rad_s);

/** Set the human state; only meaningful for SIM_HUMAN_SWING (others are prescribed). */
void sim_plant_set_human(sim_plant_t *p, double theta_h_rad, double omega_h_rad_s);

/** Set the actual current (e.g. to start in steady state); clamped to the limit. */
void sim_plant_set_current(sim_plant_t *p, double current_a);

/**
 * Advance one tick with current command current_cmd_a held (ZOH).  A
 * non-finite command applies zero; the command is clamped to the limit.
 */
void sim_plant_step(sim_plant_t *p, double current_cmd_a);

/** Latch both encoders now (quantised raw counters; draws noise if enabled). */
void sim_plant_encoders(sim_plant_t *p, uint32_t *motor_raw, uint32_t *joint_raw);

/**
 * Inject a reading fault for tests: from the next latch on, the motor's
 * (joint false) or the joint's (joint true) reading is the true angle plus
 * offset_rad (a slipped magnet or disc), and that offset moves by
 * drift_rad_per_tick at every latch after (a reading that drifts away from
 * the truth).  Both 0 clear it.  The sample counter moves as before.
 */
void sim_plant_set_reading_fault(sim_plant_t *p, bool joint, double offset_rad,
                                 double drift_rad_per_tick);

/**
 * The error of the joint angle the firmware forms from the count the joint
 * encoder gives now, centre of the count (fja_app's conversion) minus the
 * true angle, in rad, noise and the periodic error left out (the floor of
 * an ideal encoder of the same resolution): within +- half a count.
 */
double sim_plant_joint_reading_error_rad(const sim_plant_t *p);

/**
 * The same for the motor encoder: the centre of the count it gives now
 * (fja_app's conversion, zero_counts 0) minus the true motor angle at the
 * output, in rad, noise left out: within +- half a motor count.
 */
double sim_plant_motor_reading_error_rad(const sim_plant_t *p);

/**
 * The joint encoder's periodic error as cosine and sine coefficients per
 * harmonic, in counts (see "Encoders" above): cos_counts[k-1], sin_counts[k-1].
 */
void sim_plant_joint_err_coeffs(const sim_plant_cfg_t *cfg, double *cos_counts, double *sin_counts);

/**
 * The same error as a function of the angle the encoder READS, phi = th +
 * e(th) 2 pi / cpr (what a calibration applied to the reading must hold;
 * it differs from sim_plant_joint_err_coeffs by terms of order e e', a few
 * thousandths of a count for errors of a few counts).
 */
void sim_plant_joint_err_reading_coeffs(const sim_plant_cfg_t *cfg, double *cos_counts,
                                        double *sin_counts);

/** The joint encoder's periodic error at the disc angle th_rad, counts. */
double sim_plant_joint_err_counts(const sim_plant_cfg_t *cfg, double th_rad);

/** True spring torque k (th_m - th_h) now, N m. */
double sim_plant_spring_torque_nm(const sim_plant_t *p);

/** Human joint angle prescribed by the cfg at time t (sources / grounded only). */
double sim_plant_source_theta_rad(const sim_human_t *h, double t_s);

/** Human joint velocity prescribed at time t (sources / grounded only). */
double sim_plant_source_omega_rad_s(const sim_human_t *h, double t_s);

/** Total mechanical energy (kinetic + spring + gravity), J; for tests. */
double sim_plant_energy_j(const sim_plant_t *p);

#ifdef __cplusplus
}
#endif

#endif /* SIM_PLANT_H */
