// SPDX-License-Identifier: Apache-2.0
/*
 * fja_sensor_mon.h - consistency of the two encoders with the plant model:
 * a joint or motor encoder whose value freezes (while its sample counter
 * still moves, so the staleness check passes), and the two encoders
 * disagreeing with the spring model.
 *
 * The model is the motor side of the paper's plant (sec. 2, the nominal
 * P_n of the DOB, (13)-(17)):
 *   I_M theta_m'' + C_M theta_m' + k (theta_m - theta_h) = u + d,
 * so the DOB's estimate of the equivalent disturbance holds the spring's
 * pull towards the joint, k theta_h, plus friction and model error.  The
 * residual
 *   r = dob_nm - k Q theta_h,meas,
 * with the joint angle through the DOB's own filter Q (so that the joint's
 * acceleration, which Q lags in the estimate, cancels), is then the spring
 * torque the motor's motion implies minus the one the encoders measure,
 * plus friction and model error.  A joint encoder stuck while the joint
 * moves at v makes r grow as k v t (after Q's lag, about 10 ms).
 *
 * Three checks, each tick while armed (fja_sensor_mon_in_t.armed):
 *   JOINT_FROZEN  within FJA_SENSOR_MON_JOINT_WINDOW_TICKS of the joint
 *                 count's last change (the reference tick), the count has
 *                 not changed again, the motor had stepped one way on each
 *                 of the FJA_SENSOR_MON_SETTLE_TICKS ticks before the
 *                 reference (Coulomb friction constant, its last change
 *                 through Q), and |r_f - r_f,ref| > joint_frozen_nm +
 *                 activity_rel act_ref, r_f being r through a first-order
 *                 low-pass at FJA_SENSOR_MON_FAST_HZ and act_ref the
 *                 residual's recent activity at the reference (the held
 *                 peak of |r_f - LPF(r)|: where the model fits poorly, as
 *                 with an undeclared delay or current lag, the bound
 *                 widens).  A joint that moves with the motor counts every
 *                 few ticks and restarts the window; a frozen one leaves
 *                 it open while r grows as k v t;
 *   MOTOR_FROZEN  the motor count has not changed for motor_frozen_ticks
 *                 or more consecutive ticks, the joint count has changed
 *                 within the last motor_frozen_ticks ticks, and the mean of u_prev - k (theta_m -
 *                 theta_h) over them exceeds motor_frozen_nm in magnitude
 *                 (a mean net torque larger than friction holds a real
 *                 rotor still for no tick; with both counts still the model
 *                 cannot say which encoder froze, and JOINT_FROZEN or
 *                 ENC_DISAGREE answers);
 *   ENC_DISAGREE  |LPF(r)| > disagree_nm + disagree_rel |LPF(tau_meas)|,
 *                 first-order low-passes of corner disagree_hz: the
 *                 steady part of the residual, where the inertia term has
 *                 gone and a stiffness error leaves a part proportional to
 *                 the spring torque.
 * Disarmed, every check restarts from the next armed tick.
 *
 * How the default bounds were chosen: docs/safety.md.
 *
 * Instances: the caller owns the configuration and the state; no globals,
 * no allocation.  fja_sensor_mon_step is for the control interrupt: a few
 * dozen single-precision operations, no loop, never fails.
 */
#ifndef FJA_SENSOR_MON_H
#define FJA_SENSOR_MON_H

#include <stdbool.h>
#include <stdint.h>

#include "fja_design.h"
#include "fja_filter.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Ticks of motion in one direction after which a change of friction has
 * passed the DOB's Q (its step response settles in about 20 ms at 40 Hz). */
#define FJA_SENSOR_MON_SETTLE_TICKS 30u

/** The JOINT_FROZEN check looks at most this many ticks past the joint
 * count's last change (the detection target, 20 ms at 1 kHz): the model's
 * error grows with the time over which the motor's motion changes. */
#define FJA_SENSOR_MON_JOINT_WINDOW_TICKS 20u

/** Per-tick decay of the held peak of |r_f - LPF(r)| (the residual's
 * activity): a time constant of about 0.5 s at 1 kHz. */
#define FJA_SENSOR_MON_ACTIVITY_DECAY 0.998f

/** Corner of the light low-pass on the residual that the JOINT_FROZEN check
 * judges (the command's tick-to-tick chatter out, about 3 ms of lag). */
#define FJA_SENSOR_MON_FAST_HZ 60.0f

/** Configuration (may live in flash); checked by fja_sensor_mon_init. */
typedef struct {
    float joint_frozen_nm;       /**< JOINT_FROZEN bound on |r - r_ref|, N m, > 0 */
    float motor_frozen_nm;       /**< MOTOR_FROZEN bound on |mean u - tau_meas|, N m, > 0 */
    uint16_t motor_frozen_ticks; /**< MOTOR_FROZEN after this many still ticks, >= 1 */
    float disagree_nm;           /**< ENC_DISAGREE bound on |LPF(r)|, N m, > 0 */
    float disagree_rel;          /**< and its part per N m of |LPF(tau_meas)|, >= 0 */
    float disagree_hz;           /**< corner of both low-passes, Hz, > 0, <= 0.25 / period */
    float activity_rel;          /**< JOINT_FROZEN and ENC_DISAGREE bounds widen by this times the
                                      residual's recent activity, >= 0 */
} fja_sensor_mon_cfg_t;

/** What one tick gives the monitor (after the controller's step). */
typedef struct {
    float dob_nm;        /**< the DOB's estimate of this tick (fja_ctrl_out_t.dob_nm), N m */
    float theta_h_rad;   /**< the joint angle given to the controller (last good) */
    float tau_meas_nm;   /**< k (theta_m - theta_h), the measured spring torque, N m */
    float u_prev_nm;     /**< the motor torque at the output applied over the last tick, N m */
    int64_t motor_count; /**< the unwrapped motor count */
    int64_t joint_count; /**< the unwrapped joint count */
    bool armed;          /**< the checks apply: both readings good, the DOB settled and its
                              estimate valid, current may flow */
} fja_sensor_mon_in_t;

/** A check's verdict. */
typedef enum {
    FJA_SENSOR_MON_OK = 0,
    FJA_SENSOR_MON_JOINT_FROZEN = 1,
    FJA_SENSOR_MON_MOTOR_FROZEN = 2,
    FJA_SENSOR_MON_DISAGREE = 3
} fja_sensor_mon_verdict_t;

/** State (RAM); treat as opaque but for the peak_* margins. */
typedef struct {
    const fja_sensor_mon_cfg_t *cfg;
    const fja_design_t *design; /* the controller's: Q and the plant model */
    float stiffness_nm_rad;
    fja_zl_state_t q_h; /* Q on the joint angle */
    bool have_q;
    float alpha;      /* low-pass coefficient, 1 - exp(-2 pi f T) */
    float alpha_fast; /* the same at FJA_SENSOR_MON_FAST_HZ */
    float r_fast_nm;  /* the residual through that low-pass (the joint check's figure) */
    float r_ref_nm;   /* that figure at the reference tick */
    float act_nm;     /* the residual's recent activity, N m */
    float act_ref_nm; /* that at the reference tick */
    float r_lp_nm;    /* low-passed residual */
    float tau_lp_nm;  /* low-passed measured spring torque */
    int64_t prev_motor_count;
    int64_t prev_joint_count;
    int8_t motor_dir;    /* sign of the motor's last step (0: none) */
    uint16_t motor_run;  /* consecutive ticks the motor stepped in motor_dir (saturates) */
    bool steady_ref;     /* steady at the reference tick: the joint check applies */
    bool have_prev;      /* armed on the last tick: the counts and references hold */
    uint16_t still;      /* consecutive ticks with the motor count unchanged */
    uint16_t joint_seen; /* ticks since the joint count last changed (saturates) */
    float net_sum_nm;    /* sum of u - tau_meas over those ticks */
    /* Margins: the largest figure each check judged since init. */
    float peak_joint_nm;    /**< |r_f - r_f,ref| - activity_rel act_ref in judged windows
                                 (bound joint_frozen_nm) */
    float peak_motor_nm;    /**< |mean of u - tau_meas| over still streaks of
                                 motor_frozen_ticks or longer */
    float peak_disagree_nm; /**< |LPF(r)| - disagree_rel |LPF(tau_meas)| */
} fja_sensor_mon_t;

/**
 * Check cfg and clear state; design the controller's solved design (its Q
 * and plant model; it must outlive s), stiffness_nm_rad its k, period_s the
 * tick (thread context: one expf).
 * @retval FJA_OK ready
 * @retval FJA_ERR_NULL s, cfg or design is NULL
 * @retval FJA_ERR_NONFINITE a bound, k or the period is NaN or infinite
 * @retval FJA_ERR_RANGE a bound outside its range, k or the period not > 0
 */
int fja_sensor_mon_init(fja_sensor_mon_t *s, const fja_sensor_mon_cfg_t *cfg,
                        const fja_design_t *design, float stiffness_nm_rad, float period_s);

/**
 * The checks of fja_sensor_mon_init alone: 0 or its error.
 * @retval FJA_OK valid
 * @retval FJA_ERR_NULL cfg is NULL
 * @retval FJA_ERR_NONFINITE a bound or period_s is NaN or infinite
 * @retval FJA_ERR_RANGE a bound outside its range, or period_s not > 0
 */
int fja_sensor_mon_check_cfg(const fja_sensor_mon_cfg_t *cfg, float period_s);

/** Forget the references and Q's state (the peaks stay). */
void fja_sensor_mon_reset(fja_sensor_mon_t *s);

/**
 * One tick (control interrupt; never fails).  Returns the first check that
 * fails, in the order JOINT_FROZEN, MOTOR_FROZEN, DISAGREE, with its figure
 * in *value_nm (N m: the one the bound judged); FJA_SENSOR_MON_OK and 0 else.
 */
fja_sensor_mon_verdict_t fja_sensor_mon_step(fja_sensor_mon_t *s, const fja_sensor_mon_in_t *in,
                                             float *value_nm);

#ifdef __cplusplus
}
#endif

#endif /* FJA_SENSOR_MON_H */
