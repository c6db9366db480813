// SPDX-License-Identifier: Apache-2.0
/*
 * fja_design.h - the controller design, computed on the device at init from
 * physical parameters and cut-off frequencies (no desktop tool needed).
 *
 * LQ-optimal PD (9)-(12).  State x = [theta_dot, theta] of the nominal model
 * (8); output matrix C = [0 1] (the motor angle is penalised, which is the
 * reading of (9)-(10) that gives a controller able to hold a position):
 *     A = [-C_M/I_M  -k/I_M; 1  0],  B = [1/I_M; 0],
 *     0 = A'P + PA - P B R^-1 B'P + C'C,   [K_D K_P] = R^-1 B'P.
 * For this 2x2 structure the stabilising solution has a closed form,
 * evaluated in cancellation-free float32:
 *     beta  = sqrt(b^2 + 1/(R I^2)),    b = k/I,  a = C_M/I
 *     alpha = sqrt(a^2 + 2 (beta - b))
 *     K_P = I (beta - b),  K_D = I (alpha - a)
 *     p12 = R I K_P,  p11 = R I K_D,  p22 = b p11 + a p12 + p11 p12 / (R I^2)
 * so the closed loop is I s^2 + (C_M + K_D) s + (k + K_P) with
 * poles s^2 + alpha s + beta.
 *
 * Filters: the ZOH model of P_n, the reference model P_R and the DOB filter Q
 * (fja_filter.h), from their corner frequencies.
 *
 * Who may call: thread context, at init.  Bounded: no iteration.
 */
#ifndef FJA_DESIGN_H
#define FJA_DESIGN_H

#include "fja_filter.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Design parameters; units in the names. */
typedef struct {
    float inertia_kgm2;     /**< I_M (reflected to the output), > 0 */
    float damping_nms_rad;  /**< C_M, >= 0 */
    float stiffness_nm_rad; /**< k, > 0 */
    float lq_r;             /**< R, input weight in (10), > 0 */
    /* P_R acts on theta_des = theta_h + tau_des / k.  It is realised as two
     * filters of the same form, one per term, because the terms differ in
     * noise by orders of magnitude: the joint angle carries the 14-bit
     * encoder's quantisation, which the nominal inverse (~ I s^2) would
     * amplify, while the setpoint is exact.  pr_* shapes the torque path
     * (Z_tau on a grounded joint), ph_* the joint-angle path (impedance). */
    uint8_t pr_order;       /**< zero-lag order, torque path: 2 (ramps) or 3 (parabolas) */
    uint8_t pr_taps;        /**< numerator taps, order .. FJA_ZL_MAX_TAPS (0: = order) */
    float pr_hz;            /**< corner, torque path, > 0 */
    float pr_zeta;          /**< pole damping, >= 1 (real poles) */
    uint8_t pr_extra_poles; /**< roll-off poles, 0..2 */
    float pr_extra_hz;      /**< their corner, > 0 when used */
    uint8_t ph_order;       /**< the same five for the joint-angle path */
    uint8_t ph_taps;
    float ph_hz;
    float ph_zeta;
    uint8_t ph_extra_poles;
    float ph_extra_hz;
    uint8_t q_order;       /**< Q zero-lag order: 2 or 3 */
    uint8_t q_taps;        /**< Q numerator taps, order .. FJA_ZL_MAX_TAPS (0: = order) */
    float q_hz;            /**< DOB filter Q corner, > 0 */
    float q_zeta;          /**< Q pole damping, >= 1 */
    uint8_t q_extra_poles; /**< Q roll-off poles, 0..2 */
    float q_extra_hz;      /**< their corner, > 0 when used */
    float period_s;        /**< control period, > 0 */
    /* Declared transport delay (docs/protocols.md's timing row): the command is
     * applied delay_ticks ticks after the encoders it was computed from
     * were latched (a drive reached over a bus).  The DOB then compares the
     * motor angle with the command that really acted over the last tick
     * (delay_ticks + 1 ticks old), so that on the nominal plant its
     * estimate no longer feeds the command back: a DOB that compares with
     * the newest command closes a loop with the delay inside it (two
     * undeclared ticks ring near 54 Hz). */
    uint8_t delay_ticks; /**< declared transport delay, 0 .. FJA_DESIGN_MAX_DELAY */
    /* Declared current-loop time constant: the torque that acts is the held
     * command through the first-order lag 1 / (tau s + 1).  The DOB then
     * compares the motor angle with that torque (fja_lag_t below), not with
     * the held command, and the torque path's reference is P_R's output
     * through the same lag (what the motor does under that feedforward, so
     * the PD does not fight the lag); the joint-angle path is unchanged.
     * 0: an ideal current loop, the design without it (bit for bit).
     * Finite (FJA_ERR_NONFINITE), 0 ..
     * FJA_DESIGN_MAX_CURRENT_TAU_S (FJA_ERR_RANGE); FJA_ERR_DESIGN when the
     * lag's pole nearly meets a real pole of the nominal model (only an
     * over-damped one, C_M^2 > 2 k I_M, can: det(I + tau A) < 1/2). */
    float current_tau_s; /**< declared current-loop time constant, s */
} fja_design_cfg_t;

/** Largest declared transport delay, ticks. */
#define FJA_DESIGN_MAX_DELAY 4u
/** Largest declared current-loop time constant, s (ten ticks at 1 kHz). */
#define FJA_DESIGN_MAX_CURRENT_TAU_S 0.01f

/**
 * The declared current-loop lag in the DOB.  With the command held over a
 * tick and the torque lagging it by 1 / (tau s + 1), the exact ZOH model of
 * the nominal plant is (a = exp(-T / tau))
 *     P_L(z) = [(1 - a z^-1) B(z) - (1 - z^-1) N(z)] / [(1 - a z^-1) A(z)],
 *     N(z) = n1 z^-1 + n2 z^-2,  [n1 n2] from phi = int_0^T e^{A (T-s)} b e^{-s/tau} ds
 *          = tau (I + tau A)^-1 (Phi - a I) b:  n1 = phi_theta,
 *            n2 = Phi21 phi_omega - Phi11 phi_theta,
 * so Q P_L P_n^-1 = [B/B(1)] G - G (1 - z^-1) N / ((1 - a z^-1) B(1)): the
 * DOB's command term less nu1 w[n] + nu2 w[n-1] with
 *     w[n] = a w[n-1] + g[n] - g[n-1],  nu_i = n_i / B(1),
 * g the state of Q's G on the (aged) command.  The torque path's reference
 * P_L P_n^-1 P_R x is likewise [B/B(1)] G_R x less nu1 w[n-1] + nu2 w[n-2]
 * (w on G_R's state; one tick later, as fja_zl_out is).  Causal: B(z) is
 * never inverted.  At low frequency the term is a delay of tau.
 */
typedef struct {
    uint8_t on; /**< 0: no declared lag (current_tau_s = 0) */
    float a;    /**< exp(-T / tau) */
    float nu1;  /**< n1 / B(1) */
    float nu2;  /**< n2 / B(1) */
} fja_lag_t;

/** Everything derived from the parameters. */
typedef struct {
    float kp_nm_rad;    /**< K_P */
    float kd_nms_rad;   /**< K_D */
    float riccati_p[3]; /**< p11, p12, p22 of the Riccati solution */
    fja_zoh2_t plant;   /**< ZOH model of P_n */
    fja_zl_coef_t pr;   /**< reference model P_R, torque path */
    fja_zl_coef_t ph;   /**< reference model P_R, joint-angle path */
    fja_zl_coef_t q;    /**< DOB filter Q */
    fja_lag_t lag;      /**< the declared current-loop lag in the DOB */
} fja_design_t;

/**
 * LQ gains of the nominal model for weight r.  Returns 0, FJA_ERR_RANGE or
 * FJA_ERR_NONFINITE.  p may be NULL.
 * @retval FJA_OK *kp, *kd (and p) written
 * @retval FJA_ERR_NULL kp or kd is NULL
 * @retval FJA_ERR_NONFINITE an argument is NaN or infinite
 * @retval FJA_ERR_RANGE inertia, stiffness or r not > 0, damping < 0, or 1 / (r inertia^2)
 * overflows
 * @retval FJA_ERR_DESIGN the gains are not finite and positive
 */
int fja_lq_pd_gains(float inertia, float damping, float stiffness, float r, float *kp, float *kd,
                    float p[3]);

/**
 * The DOB's lag term for the ZOH model m of the nominal plant (inertia,
 * damping, stiffness, period as m was made) and tau_s >= 0 (0: off).
 * Returns 0, FJA_ERR_NONFINITE, FJA_ERR_RANGE or FJA_ERR_DESIGN (see
 * fja_design_cfg_t.current_tau_s); lag untouched on error.
 * @retval FJA_OK *lag written (off for tau_s 0)
 * @retval FJA_ERR_NULL m or lag is NULL
 * @retval FJA_ERR_NONFINITE tau_s is NaN or infinite
 * @retval FJA_ERR_RANGE tau_s < 0 or above FJA_DESIGN_MAX_CURRENT_TAU_S
 * @retval FJA_ERR_DESIGN the lag is too long for the plant, or its terms are not finite
 */
int fja_lag_design(const fja_zoh2_t *m, float inertia, float damping, float stiffness,
                   float period_s, float tau_s, fja_lag_t *lag);

/** Validate cfg and compute the whole design into d (on error d is left
 * partly written: pass a scratch design, as fja_ctrl_init does).
 * @retval FJA_OK solved
 * @retval FJA_ERR_NULL cfg or d is NULL
 * @retval FJA_ERR_NONFINITE a parameter is NaN or infinite
 * @retval FJA_ERR_RANGE a parameter outside its documented range
 * @retval FJA_ERR_DESIGN no stable design for these parameters
 */
int fja_design_solve(const fja_design_cfg_t *cfg, fja_design_t *d);

#ifdef __cplusplus
}
#endif

#endif /* FJA_DESIGN_H */
