// SPDX-License-Identifier: Apache-2.0
/*
 * fja_ctrl.h - torque controller of one flexible joint actuator (series
 * elastic actuator), after Kong, Bae and Tomizuka, "Impedance compensation of
 * flexible joint actuator for ideal force mode control".
 *
 * Signals (all at the output side of the gearbox):
 *   theta_m_rad  motor angle            (motor encoder / gear ratio)
 *   theta_h_rad  joint (human) angle    (joint encoder)
 *   tau_a_nm     spring torque k (theta_m - theta_h), positive drives the
 *                joint positive; this is the torque the actuator produces
 *   tau_m_nm     motor torque command at the output, i = tau_m / (N K_t)
 *
 * Algorithm, once per tick (fig. 6 of the paper):
 *   1. desired torque: from the mode (zero, torque, impedance), blended
 *      after a mode change so the output has no step: along a smootherstep
 *      (zero slope and curvature at both ends) from the torque the last
 *      tick used (while DISABLED: the spring's own), over cfg.blend_s or
 *      longer, so that the motor's acceleration the change asks for, I_M
 *      times 10/sqrt(3) |d| / (k T^2) for a change of d, stays within 5 % of
 *      the torque limit (a 5 N m change: 104 ms, 30 N m: 254 ms with the
 *      reference actuator); a change small enough that a linear ramp's
 *      start already keeps within that share ramps linearly; cfg.blend_s =
 *      0: no blend.  An entry into an active mode after DISABLED ticks
 *      (enable, or resume after a fault) also puts the torque path of steps
 *      3-4 where it would be had it held the blend's starting torque all
 *      along, so the first commands are those of the running loop on the
 *      same motion (the joint-angle path and the DOB do not depend on the
 *      mode and are left as they are);
 *   2. desired motor angle  theta_des = theta_h + tau_des / k     (sec. 2.3)
 *   3. feedforward P_F = P_n,closed^-1 P_R                         (18)
 *      realised as  theta_ref = P_R theta_des   (the reference model) and
 *                   tau_ff    = P_n^-1 theta_ref (the nominal inverse),
 *      P_R applied to the two terms of theta_des with its own corner each
 *      (fja_design.h says why),
 *      which is the same transfer as P_F feeding the PD loop because
 *      C P_n,closed^-1 = P_n^-1 + C;
 *   4. LQ-optimal PD  tau_pd = K_P (theta_ref - theta_m) + K_D d/dt(...)
 *      with [K_D K_P] from the Riccati equation (9)-(12);
 *   5. DOB on the motor angle only (13)-(17): the equivalent input
 *      disturbance d = P_n^-1 theta_m - u_applied is estimated through Q and
 *      subtracted; u_applied is the command after saturation, so the
 *      observer cannot wind up;
 *   6. limits: the command is clipped to the torque (current) limit (status
 *      flag); a deflection, velocity or sensor violation latches a fault
 *      and the output drops to zero current.
 *
 * Alignment (before step 1, good readings only): every step takes both
 * angles to be of one instant.  When cfg.motor_age_us and cfg.joint_age_us
 * differ by a = |motor - joint| us, the older angle x is carried to the
 * newer one's instant along its own last step,
 *     x_aligned[n] = x[n] + (a / T) (x[n] - x[n-1]),
 * x[n-1] the older encoder's reading of the last tick (as read; a first
 * good tick, or one after a bad reading, takes a step of zero).  This is
 * exact for a constant velocity and off by (a (a + T) / 2) times the
 * acceleration otherwise; it multiplies that encoder's quantisation steps
 * by up to 1 + a / T.  Every later use (the deflection, the filters, the
 * limits, tau_a_nm) sees the aligned angle.  Equal ages cost one byte's
 * test.
 *
 * Discretisation: P_n is the exact zero-order-hold model of
 * 1/(I_M s^2 + C_M s + k) at the tick.  Its numerator B(z) is never
 * inverted: P_R and Q both carry B(z)/B(1) as a factor, times a low-pass
 * whose numerator is chosen so that 1 - P_R and 1 - Q have a double zero at
 * z = 1.  So the whole loop follows a joint moving at constant velocity with
 * zero steady error (no velocity-proportional lag), which is what makes the
 * zero-torque damping vanish (Table I).
 *
 * Instances: the caller owns fja_ctrl_t and its configuration; there are no
 * globals, so one instance per joint runs side by side.
 *
 * Who may call: fja_ctrl_init / fja_ctrl_reset from thread context (init
 * solves the design; a few microseconds); fja_ctrl_step from the control
 * interrupt: it never fails, never blocks, has no loop that depends on data,
 * and costs a few hundred floating-point operations.
 */
#ifndef FJA_CTRL_H
#define FJA_CTRL_H

#include <stdbool.h>
#include <stdint.h>

#include "fja_design.h"
#include "fja_err.h"   /* fja_err_t, re-exported */
#include "fja_fault.h" /* FJA_FAULT_BIT_*, re-exported */
#include "fja_filter.h"

#ifdef __cplusplus
extern "C" {
#endif

/**
 * Operating modes.  Every change is bumpless (blended: step 1 of the header
 * comment); an entry from DISABLED starts from the running loop's command.
 */
typedef enum {
    FJA_MODE_DISABLED = 0,    /**< zero current; observers keep tracking */
    FJA_MODE_ZERO_TORQUE = 1, /**< transparent: follow the human, tau_des = 0 */
    FJA_MODE_TORQUE = 2,      /**< produce tau_des */
    FJA_MODE_IMPEDANCE = 3,   /**< virtual spring and damper about a set point */
    FJA_MODE_COUNT_ = 4
} fja_mode_t;

/**
 * Control structure; FULL is the product.  PD_ONLY is fig. 4 (PD on the
 * deflection error, no feedforward, no DOB); NO_DOB is PD plus feedforward.
 * The two reduced structures exist for the paper's comparison rows.
 */
typedef enum {
    FJA_STRUCT_FULL = 0,
    FJA_STRUCT_PD_ONLY = 1,
    FJA_STRUCT_NO_DOB = 2,
    FJA_STRUCT_COUNT_ = 3
} fja_structure_t;

/** Status flags: informational, the output is still produced. */
enum {
    FJA_STATUS_TORQUE_CLIPPED = 1u << 0,  /**< motor command hit the current limit */
    FJA_STATUS_TAU_DES_CLIPPED = 1u << 1, /**< desired torque hit cfg.tau_des_max_nm */
    FJA_STATUS_INPUT_REJECTED = 1u << 2,  /**< a non-finite setpoint was ignored, last good kept */
    FJA_STATUS_IMP_CLIPPED = 1u << 3,     /**< impedance gains were bounded for passivity */
    FJA_STATUS_BLENDING = 1u << 4,        /**< a mode change is being blended */
    FJA_STATUS_FAULTED = 1u << 5          /**< a fault is latched (see fault bits) */
};

/* Fault bits: FJA_FAULT_BIT_* of fja_fault.h (the table of fault causes). */

/** Configuration: may live in flash; validated by fja_ctrl_init. */
typedef struct {
    fja_design_cfg_t design;        /**< physical model, weights, cut-offs, period */
    float gear_ratio;               /**< N, motor rev per output rev, > 0 */
    float torque_constant_nm_a;     /**< K_t at the motor, > 0 */
    float current_max_a;            /**< |i| limit, > 0; sets the torque limit N K_t i_max */
    float tau_des_max_nm;           /**< |tau_des| limit, > 0 */
    float deflection_max_rad;       /**< fault above this spring deflection, > 0 */
    float velocity_max_rad_s;       /**< fault above this motor speed, > 0 */
    float imp_stiffness_max_nm_rad; /**< rendered stiffness bound, 0 < . <= k (passivity) */
    float imp_damping_max_nms;      /**< rendered damping bound, >= 0 */
    float blend_s;                  /**< shortest mode-change blend time, >= 0 (0: none) */
    float velocity_filter_hz;       /**< joint velocity estimate cut-off (impedance damping), > 0 */
    /**
     * Quiet joint-angle path: > 0 feeds the joint-angle path of P_R with
     * theta_m - LPF(theta_m - theta_h), a first-order low-pass of this
     * corner on the deflection, so that the fast part of the joint's motion
     * comes from the 25 times finer motor encoder; 0: the joint encoder
     * alone (the default).  At most 0.25 / period.  The trade-off (command
     * noise against transparency and delay robustness) is measured in the
     * docs/controller.md; it is off by default because it narrows the margin to
     * undeclared delay and current-loop lag.
     */
    float joint_fuse_hz;
    /**
     * Sample ages, us, each 0..FJA_CTRL_AGE_MAX_US: how long before the
     * tick's instant each encoder latched the sample the tick gets (0: at
     * the tick, the default; fja_hal_sense.h, "Sample age", says who fills
     * them in).  When they differ the step aligns the two angles (see
     * "Alignment" below); their difference is at most two periods.  The
     * part they share is a latency like any other, not compensated here.
     */
    uint16_t motor_age_us;
    uint16_t joint_age_us;
} fja_ctrl_cfg_t;

/** Largest sample age of either encoder, us (fja_ctrl_cfg_t.motor_age_us). */
#define FJA_CTRL_AGE_MAX_US 2000u

/** Per-tick inputs. */
typedef struct {
    float theta_m_rad; /**< motor angle at the output */
    float theta_h_rad; /**< joint angle */
    bool sensors_ok;   /**< false: the application saw a bad or stale encoder */
} fja_ctrl_in_t;

/** Per-tick outputs. */
typedef struct {
    float tau_m_nm;   /**< motor torque command at the output (after limits) */
    float current_a;  /**< tau_m / (N K_t) */
    float tau_a_nm;   /**< measured spring torque k (theta_m - theta_h) */
    float tau_des_nm; /**< desired torque actually used this tick */
    float dob_nm;     /**< DOB disturbance estimate (diagnostic) */
    uint32_t status;  /**< FJA_STATUS_* */
    uint32_t fault;   /**< FJA_FAULT_BIT_* (latched) */
    fja_mode_t mode;
} fja_ctrl_out_t;

/** Setpoints; written by the application from CAN or the simulator. */
typedef struct {
    float tau_des_nm;           /**< TORQUE mode */
    float imp_setpoint_rad;     /**< IMPEDANCE mode: spring rest angle of the joint */
    float imp_stiffness_nm_rad; /**< IMPEDANCE mode: K_v */
    float imp_damping_nms;      /**< IMPEDANCE mode: B_v */
    float imp_tau_offset_nm;    /**< IMPEDANCE mode: added torque */
} fja_ctrl_setpoint_t;

/** Instance state (RAM).  Treat as opaque. */
typedef struct {
    const fja_ctrl_cfg_t *cfg;
    fja_design_t design;
    float nm_per_a;     /* N K_t: output torque per motor ampere */
    float tau_max_nm;   /* N K_t i_max */
    float step_max_rad; /* velocity_max_rad_s * period: a larger motor step faults */
    float vel_alpha;    /* joint velocity low-pass coefficient */
    fja_structure_t structure;
    fja_mode_t mode;
    fja_ctrl_setpoint_t sp;   /* last good setpoint */
    float blend_from_nm;      /* desired torque when the blend started */
    float blend_t_s;          /* time since; >= blend_len_s: not blending */
    float blend_len_s;        /* this blend's length (< 0: sized by the next step) */
    bool blend_smooth;        /* this blend follows the smootherstep (else linear) */
    float tau_des_prev_nm;    /* desired torque used last tick */
    fja_zl_state_t pr_st;     /* P_R on tau_des / k (gives theta_ref and tau_ff) */
    fja_zl_state_t ph_st;     /* P_R on theta_h */
    fja_zl_state_t q_meas_st; /* Q on theta_m (gives Q P_n^-1 theta_m) */
    fja_zl_state_t q_cmd_st;  /* Q on the applied command */
    float q_lag_w;            /* declared current lag, DOB: w[n-1] of fja_lag_t */
    float ref_lag_w[2];       /* and the torque path's reference: w[n-1], w[n-2] */
    float u_prev_nm;          /* command applied last tick (after saturation) */
    float u_hist_nm[FJA_DESIGN_MAX_DELAY + 1u]; /* the last commands, u_hist_nm[u_pos] newest */
    uint8_t u_pos;
    float dob_nm;       /* disturbance estimate */
    float err_prev_rad; /* PD error last tick */
    bool err_valid;
    float theta_m_prev_rad; /* last good angles */
    float theta_h_prev_rad;
    float omega_h_rad_s; /* filtered joint velocity */
    float fuse_alpha;    /* quiet joint path: low-pass coefficient (0: off) */
    float defl_lp_rad;   /* quiet joint path: low-passed deflection */
    bool have_prev;
    bool fuse_on;            /* fuse_alpha > 0 (quiet joint path on) */
    bool align_on;           /* the sample ages differ (Alignment) */
    bool align_motor;        /* the motor's sample is the older */
    bool align_prev_ok;      /* align_prev_rad is the last tick's reading */
    float align_ratio;       /* age difference / period */
    float align_prev_rad;    /* the older encoder's last good angle, as read */
    uint32_t fault;          /* latched FJA_FAULT_BIT_* */
    uint32_t pending_status; /* status raised between ticks (setpoint rejected) */
} fja_ctrl_t;

/**
 * Validate cfg, solve the design, clear state.  Mode DISABLED, structure FULL.
 * @retval FJA_OK ready
 * @retval FJA_ERR_NULL c or cfg is NULL
 * @retval FJA_ERR_NONFINITE a parameter is NaN or infinite
 * @retval FJA_ERR_RANGE a parameter outside its documented range
 * @retval FJA_ERR_DESIGN no stable design for these parameters
 */
int fja_ctrl_init(fja_ctrl_t *c, const fja_ctrl_cfg_t *cfg);

/**
 * The checks of fja_ctrl_init alone: the result it would return for cfg,
 * with no instance written (the design is solved and discarded).  Thread
 * context; the stack of one design, not of a whole fja_ctrl_t.
 * @retval FJA_OK fja_ctrl_init would accept cfg
 * @retval FJA_ERR_NULL cfg is NULL
 * @retval FJA_ERR_NONFINITE a parameter is NaN or infinite
 * @retval FJA_ERR_RANGE a parameter outside its documented range
 * @retval FJA_ERR_DESIGN no stable design for these parameters
 */
int fja_ctrl_check_cfg(const fja_ctrl_cfg_t *cfg);

/** Clear filter state and faults; keeps cfg and design.  Mode DISABLED. */
void fja_ctrl_reset(fja_ctrl_t *c);

/**
 * Change mode; bumpless.  From DISABLED, after a step, into an active mode:
 * also the entry of step 1 of the header comment, done here once per entry
 * so that fja_ctrl_step carries none of it.
 * @retval FJA_OK changed
 * @retval FJA_ERR_NULL c is NULL
 * @retval FJA_ERR_RANGE not a mode
 * @retval FJA_ERR_STATE a fault is latched (any mode but DISABLED)
 */
int fja_ctrl_set_mode(fja_ctrl_t *c, fja_mode_t mode);

/**
 * Select the control structure (comparison rows); bumpless like a mode change.
 * @retval FJA_OK selected
 * @retval FJA_ERR_NULL c is NULL
 * @retval FJA_ERR_RANGE not a structure
 */
int fja_ctrl_set_structure(fja_ctrl_t *c, fja_structure_t s);

/**
 * Update setpoints.  Rejects (FJA_ERR_NONFINITE / FJA_ERR_RANGE, state
 * unchanged) a non-finite value or a negative stiffness or damping; bounds
 * stiffness and damping to the configured maxima (status IMP_CLIPPED).
 * @retval FJA_OK taken (perhaps bounded)
 * @retval FJA_ERR_NULL c or sp is NULL
 * @retval FJA_ERR_NONFINITE a value is NaN or infinite
 * @retval FJA_ERR_RANGE a negative stiffness or damping
 */
int fja_ctrl_set_setpoint(fja_ctrl_t *c, const fja_ctrl_setpoint_t *sp);

/**
 * Update the torque set point alone (the other set points unchanged): the
 * same as fja_ctrl_set_setpoint with only tau_des_nm changed, without
 * re-checking the rest.  Rejects a non-finite value (FJA_ERR_NONFINITE,
 * status INPUT_REJECTED, state unchanged).
 * @retval FJA_OK taken
 * @retval FJA_ERR_NULL c is NULL
 * @retval FJA_ERR_NONFINITE tau_des_nm is NaN or infinite
 */
int fja_ctrl_set_torque(fja_ctrl_t *c, float tau_des_nm);

/** Latch fault_bits (FJA_FAULT_BIT_*, e.g. fja_fault_bit of a cause); zero current. */
void fja_ctrl_raise_fault(fja_ctrl_t *c, uint32_t fault_bits);

/**
 * Clear latched faults; mode becomes DISABLED.
 * @retval FJA_OK cleared
 * @retval FJA_ERR_NULL c is NULL
 */
int fja_ctrl_clear_fault(fja_ctrl_t *c);

/** One control tick; see the header comment.  Never fails. */
void fja_ctrl_step(fja_ctrl_t *c, const fja_ctrl_in_t *in, fja_ctrl_out_t *out);

/**
 * Tell the controller which motor torque (at the output, N m) was actually
 * applied after its last step, when the application wrote a command other
 * than out->tau_m_nm (the identification current, fja_app.h).  The next
 * step's DOB takes it as u_applied, so the observer keeps tracking the real
 * plant input instead of the zero it assumes in DISABLED.  The value is
 * bounded to the torque limit; a non-finite value, or any value while a
 * fault is latched (zero current), is taken as 0.  Call it after
 * fja_ctrl_step and before the next one (interrupt context; a store).
 * Before the first step with good angles since fja_ctrl_init or
 * fja_ctrl_reset it has no effect: no command was computed to apply.
 */
void fja_ctrl_note_applied(fja_ctrl_t *c, float tau_nm);

/** Present mode (after the last command or step); DISABLED for c NULL. */
fja_mode_t fja_ctrl_mode(const fja_ctrl_t *c);

/** Latched FJA_FAULT_BIT_* bits; 0 for c NULL. */
uint32_t fja_ctrl_fault(const fja_ctrl_t *c);

/*
 * Read-only views of the instance, for tests and diagnostics (any context;
 * c must not be NULL and initialised).
 */

/** The structure in force (fja_ctrl_set_structure). */
fja_structure_t fja_ctrl_structure(const fja_ctrl_t *c);

/** The last good set point (fja_ctrl_set_setpoint, fja_ctrl_set_torque). */
const fja_ctrl_setpoint_t *fja_ctrl_setpoint(const fja_ctrl_t *c);

/** The solved design (gains, filters, plant model) the controller runs. */
const fja_design_t *fja_ctrl_design(const fja_ctrl_t *c);

/**
 * The motor torque at the output, N m, that the observer takes as applied
 * last tick: the step's saturated command, or what fja_ctrl_note_applied
 * gave it.
 */
float fja_ctrl_applied_nm(const fja_ctrl_t *c);

/**
 * The desired torque, N m, that the last step carried and a mode change
 * blends from (while DISABLED: the spring's own torque).
 */
float fja_ctrl_tau_des_used_nm(const fja_ctrl_t *c);

/** The DOB's disturbance estimate, N m, as the last step left it. */
float fja_ctrl_dob_nm(const fja_ctrl_t *c);

/**
 * The angles, rad, of the last step with good readings, as it took them
 * (theta_m_rad, theta_h_rad of its fja_ctrl_in_t); zero before the first.
 * A second instance stepped on them sees what this one saw.
 */
void fja_ctrl_last_angles(const fja_ctrl_t *c, float *theta_m_rad, float *theta_h_rad);

/**
 * Every value in the states of the four filters (P_R on the desired torque
 * and on theta_h, Q on theta_m and on the applied command) is finite: no
 * bad sample has entered one.
 */
bool fja_ctrl_filters_finite(const fja_ctrl_t *c);

/**
 * The filtered joint velocity, rad/s, as the last step left it: the
 * velocity IMPEDANCE mode damps and a STATE frame carries (0 after
 * fja_ctrl_init and fja_ctrl_reset).
 */
float fja_ctrl_joint_velocity_rad_s(const fja_ctrl_t *c);

#ifdef __cplusplus
}
#endif

#endif /* FJA_CTRL_H */
