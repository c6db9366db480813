// SPDX-License-Identifier: Apache-2.0
/*
 * fja_app.h - the application step that the 1 kHz control interrupt calls.
 *
 * One tick, in order:
 *   0. read every input through the HAL: the clock, the CAN port's state,
 *      both encoders, and at most FJA_APP_MAX_RX_PER_TICK waiting frames;
 *   1. pass each encoder reading to its front end (fja_enc.h), which
 *      unwraps the raw counter and rejects an invalid reading, or one whose
 *      sequence number has not moved for cfg.stale_ticks ticks (stale), as
 *      a sensor fault;
 *   2. the front end converts counts to angles at the output, at the middle
 *      of the count (fja_enc.h states the unwrapping and the conversion);
 *   3. decode every frame taken (fja_can_proto.h), validate it and apply it
 *      through fja_app_command(); queue an error frame naming the reason
 *      when a frame is rejected;
 *   4. run the controller (firmware/control/fja_ctrl.h);
 *   5. write the motor current (the identification generator's while one
 *      runs, see below) and the fault output; queue IDENT_LOG while
 *      identifying, and telemetry every cfg.telemetry_div ticks; then send
 *      every frame queued in the tick (FAULT events, replies, these), in
 *      the order queued.
 * Between 0 and 5 nothing calls the HAL: supervision, commands and the
 * calibration take the inputs as data and queue the frames they want sent
 * (an outbox of FJA_APP_OUTBOX_FRAMES in the instance).
 *
 * Files: fja_enc.c (the encoder front end), fja_app_sup.c (supervision),
 * fja_app_cmd.c (commands, the received frames, the start and end of an
 * identification), fja_app_cal.c (the joint-encoder calibration run),
 * fja_app.c (configuration, init, and the tick that ties them, with its
 * two edges: the only HAL calls).  Each owns one part of fja_app_t.
 *
 * Sensor faults.  A reading is bad when the HAL readout failed, when the
 * backend marks it invalid, when its raw value is not below the modulus, or
 * when its seq has been unchanged for cfg.stale_ticks consecutive ticks.
 * A bad reading latches FJA_FAULT_BIT_SENSOR in the controller (zero current,
 * fault output on) and is never fed to it: the controller gets that
 * encoder's last good angle with sensors_ok = false.  The unwrapping resumes
 * from the last good raw value.  FJA_CMD_CLEAR_FAULT is refused while a
 * reading is bad (see Supervision).
 *
 * Commands.  fja_app_command() is the single entry for the CAN frames and
 * for the host simulator.  Each accepted command (HEARTBEAT included)
 * restarts the command watchdog: with cfg.command_timeout_ticks = T > 0
 * (default 100, 100 ms), T consecutive ticks without an accepted command
 * while the controller is in an active mode (not DISABLED), or while an
 * identification runs, latch FJA_FAULT_WATCHDOG.  T = 0 turns it off,
 * and that stands as FJA_APP_WARN_WATCHDOG_OFF in every STATUS frame.
 *
 * Supervision (fja_app_sup.c).  Every cause has its own code
 * (fja_fault_t), latched on the tick it is detected, with zero current
 * and the fault output on in that same tick (the controller's matching
 * fault bit: SENSOR for the encoders, EXTERNAL for the application's own
 * causes); one FAULT event per cause is queued on its latching tick and
 * sent, retried until the port takes it (FJA_APP_FAULT_QUEUE), the
 * first cause since the last clear is kept with its tick and value, and a
 * counter per cause counts latchings since init.  CLEAR_FAULT is refused
 * (FJA_ERR_CAN_CAUSE_PERSISTS; on CAN an ERROR frame, reason
 * CAUSE_PERSISTS, app_err the fja_fault_t of the cause) while a persistent
 * condition is present: the bus bus-off, stopped or error-passive
 * (BUS_OFF), another device's frames (NODE_CONFLICT), a deadline miss
 * within the last 32 intervals (DEADLINE), a fault the sensing part names
 * on this tick (its cause, e.g. DRIVE_EMCY), a measured transport delay
 * other than the declared one (DELAY_MISMATCH: the last one the part
 * measured), a bad motor or joint reading on
 * this tick (ENC_MOTOR, ENC_JOINT), an encoder whose value still stands
 * (JOINT_STUCK, MOTOR_STUCK: its run of unchanged readings at or above
 * its bound), a reading the model found frozen that has not changed
 * since (JOINT_FROZEN, MOTOR_FROZEN), after a model cause the spring
 * torque measured with no current above cfg.sensor_mon.disagree_nm
 * (ENC_DISAGREE), a motor that has not moved by more
 * than 2 counts since DOB latched (DOB: held, jammed), a parameter save
 * pending (PARAMS).  Taken, it clears the causes and the controller on
 * the next tick, after that tick's input checks, if none tripped and none
 * persists; until then the controller's fault stays latched, so a
 * SET_MODE in the same tick is refused and no current flows.  The
 * checks, each tick:
 *   - deadline: the interval since the previous step, from the HAL clock,
 *     more than 50 % off the period (late, or a doubled step) is a miss;
 *     cfg.deadline_miss_limit misses within the last 32 intervals latch
 *     DEADLINE (0 = off, FJA_APP_WARN_DEADLINE_OFF);
 *   - clock: a clock read earlier than at the previous tick latches
 *     CLOCK_BACK (always checked), and one interval of at least
 *     deadline_miss_limit + 1 periods latches CLOCK_JUMP (with the
 *     deadline check on), both on that tick, value the interval in us;
 *   - bus: a CAN port bus-off or stopped latches BUS_OFF; error-warning
 *     or error-passive raises FJA_APP_WARN_BUS_ERRORS (no fault), and the
 *     port's count of dropped receive frames is kept (can_rx_dropped);
 *   - the sensing part's own fault (fja_hal_sense.h, fault: a drive's
 *     EMCY, heartbeat, state, or process data, DRIVE_*): latched as the
 *     cause it names with its value, on the tick the part reports it and
 *     before the encoder checks (so it is the first cause when it explains
 *     invalid readings, which latch ENC_MOTOR / ENC_JOINT after it);
 *   - transport delay: the sensing part's measured delay (fja_hal_sense.h,
 *     delay), where it measures one, differing from ctrl.design.delay_ticks
 *     on FJA_APP_DELAY_MISMATCH_TICKS consecutive ticks that it is known
 *     latches DELAY_MISMATCH, value the measured delay (a tick on which it
 *     is not known neither counts nor resets the run; one that matches
 *     resets it);
 *   - encoders: a bad reading latches ENC_MOTOR / ENC_JOINT (value: why);
 *   - stuck encoders: with cfg.joint_stuck_readings = N > 0, the N-th
 *     fresh joint reading in a row with one identical raw value
 *     (fja_enc_same_readings) latches JOINT_STUCK, value the readings
 *     unchanged; cfg.motor_stuck_readings likewise MOTOR_STUCK (any state:
 *     the value of a part with noise moves whether current flows or not);
 *   - joint jump: over the n ticks since the last tick with both readings
 *     good, |delta theta_h| > joint_speed_max_rad_s n T + one count latches
 *     JOINT_JUMP;
 *   - deflection rate: |delta (theta_m - theta_h)| > (joint_speed_max_rad_s
 *     + ctrl.velocity_max_rad_s) n T + one count of each latches
 *     DEFLECTION_RATE (what both encoders can move);
 *   - DOB: |dob_nm - k theta_h| > dob_max_nm latches DOB, in an active mode
 *     with the FULL structure once both encoders have been good for
 *     FJA_APP_DOB_SETTLE_TICKS (the estimate includes the spring's pull
 *     k theta_h; the rest is friction, load and model error);
 *   - the controller's own faults (DEFLECTION, VELOCITY, SENSOR) and a
 *     non-finite command become causes with their codes;
 *   - a failed current write (the part refused the command) latches
 *     CURRENT_WRITE, value the fja_err_t;
 *   - fja_app_params_status: booting on anything but the record last
 *     saved (defaults, a fallback, a migrated record) latches PARAMS;
 *   - fja_app_node_conflict: another device sending this node's frames
 *     latches NODE_CONFLICT on the next step;
 *   - the encoders against the plant model (fja_sensor_mon.h, bounds
 *     cfg.sensor_mon): JOINT_FROZEN, MOTOR_FROZEN, ENC_DISAGREE, while
 *     current may flow (an active mode or an identification) with the FULL
 *     structure, no fault latched, both readings good and the DOB settled
 *     as for the DOB bound.
 * How the default bounds were chosen: docs/safety.md.
 *
 * CAN (step 3).  A frame for another node is ordinary bus traffic: dropped
 * silently and counted in can_rx_ignored.  A frame for this node (or the
 * broadcast node 0) that does not decode, or whose command the application
 * refuses, changes nothing, is counted in can_rx_rejected and is answered
 * by an ERROR frame naming the reason (fja_can_reason_t).  A STATUS frame goes
 * out every cfg.telemetry_div ticks.  A transmit queue that is full drops
 * the frame (can_tx_dropped); it is not a fault.  FAULT events are the
 * exception: they wait and are retried (FJA_APP_FAULT_QUEUE).
 *
 * Identification (IDENT).  FJA_CMD_START_IDENT starts the excitation of
 * firmware/control/fja_ident.h on a GROUNDED joint (never with a person on
 * it).  It is accepted only on a joint configured as grounded
 * (cfg.joint_grounded), after an ARM_IDENT within cfg.arm_window_ticks (one
 * start per arming), with the joint moved by at most
 * FJA_APP_ARM_STILL_COUNTS since the arming, never from the broadcast node
 * (both frames: FJA_ERR_CAN_BROADCAST), and only while the controller is
 * DISABLED, no fault is latched and no identification runs (else
 * FJA_ERR_STATE); its parameters
 * go through fja_ident_init with the tick period and the current limit of
 * cfg.ctrl, so |bias| + amplitude <= 50 % of cfg.ctrl.current_max_a (else
 * FJA_ERR_RANGE / FJA_ERR_NONFINITE, state unchanged).  While it runs,
 * every tick still reads and checks the encoders and runs the controller
 * (DISABLED: its deflection, velocity and sensor faults stay active,
 * computed from the real encoders), but the current written to the HAL is
 * the generator's, and the controller is told that command
 * (fja_ctrl_note_applied) so that its DOB keeps tracking the real plant
 * input.  Any latched fault (controller limit, sensor, command timeout,
 * failed current write) aborts it and the current is zero in the same
 * tick.  It ends by itself after its duration (the last tick carries the
 * last sample; the next is the controller's zero), on FJA_CMD_STOP_IDENT,
 * and on SET_MODE DISABLED (the bus-wide stop); a SET_MODE to an active
 * mode is refused with FJA_ERR_STATE while it runs.  The command timeout
 * (when configured) is armed while it runs, as in an active mode.  Every
 * tick that started with the identification running sends one IDENT_LOG
 * frame (fja_can_proto.h: low bits of both counts, the current written)
 * and fills the ident_* fields of the telemetry with the same figures.
 * While it runs fja_app_t points into itself (the generator at its
 * configuration): do not copy an instance.
 *
 * Joint-encoder calibration (fja_cal.h, fja_app_cal.c).  FJA_CMD_START_CAL
 * measures the joint encoder's periodic error against the motor encoder
 * during one slow revolution of a joint with NOTHING attached.  It is armed
 * and refused exactly as START_IDENT (cfg.joint_grounded: a bench joint,
 * never with a person on it; an ARM_IDENT within cfg.arm_window_ticks, one
 * start per arming, the joint still since the arming, never from the
 * broadcast node; DISABLED, no fault, no identification or calibration
 * running: FJA_ERR_STATE), and it needs the exact deflection path
 * (fja_defl.h) and a joint encoder whose modulus is its counts per
 * revolution (FJA_ERR_RANGE), |cal_speed_rad_s| (0: default) within
 * [FJA_APP_CAL_SPEED_MIN_RAD_S, FJA_APP_CAL_SPEED_MAX_RAD_S] (FJA_ERR_RANGE,
 * FJA_ERR_NONFINITE), and cal_revolutions at most
 * FJA_APP_CAL_REVOLUTIONS_MAX (FJA_ERR_RANGE).  The run is the controller in IMPEDANCE mode (a
 * virtual spring FJA_APP_CAL_STIFFNESS_NM_RAD and damper
 * FJA_APP_CAL_DAMPING_NMS) whose set point, from the joint's angle at the
 * start, holds FJA_APP_CAL_HOLD_S, ramps at the speed through
 * FJA_APP_CAL_LEAD_RAD, cal_revolutions revolutions (measured) and
 * FJA_APP_CAL_LEAD_RAD again, and holds FJA_APP_CAL_HOLD_S; about 1,011 s
 * (17 minutes) at the default speed and revolutions, which the restated
 * calibration targets need (4 revolutions, 257 s, leave the fit's error
 * about 1.5 times as large: docs/results.md).
 * Every measured tick with both readings good adds the joint reading
 * minus the motor angle, from the two counts, to the measurement
 * (fja_cal_acc_add).  At the end the mode returns to DISABLED and the fit
 * (fja_cal_acc_fit) decides: FJA_CAL_DONE (the coefficients in
 * fja_app_cal_result and, with a parameter store attached and no save
 * pending, written to the staged configuration's joint_cal: a PARAM_SAVE
 * stores them and they apply from the next boot) or a refusal.  Any
 * latched fault aborts it (FJA_CAL_ABORTED, zero current that tick, mode
 * DISABLED); SET_MODE DISABLED stops it (FJA_CAL_STOPPED); any other
 * SET_MODE is refused while it runs; the command timeout applies (the
 * mode is active).  Progress and outcome: tel.cal_*.
 *
 * HAL failures.  A failed current write latches FJA_FAULT_BIT_EXTERNAL and
 * turns the fault output on the same tick; any HAL error other than an
 * empty receive queue is counted in hal_errors.
 *
 * The application owns one controller instance; several fja_app_t run side
 * by side (one per joint), each with its own HAL context.  No globals, no
 * allocation.  fja_app_step is interrupt-safe and bounded: at most
 * FJA_APP_MAX_RX_PER_TICK frames are taken per tick; its cost is that of
 * fja_ctrl_step plus two 64-bit integer-to-float conversions, one table
 * interpolation with a joint calibration, one fja_cal_acc_add while
 * calibrating (and fja_cal_acc_fit on the run's last tick), one
 * fja_ident_step while identifying, and at most FJA_APP_MAX_RX_PER_TICK + 2
 * frame decodes or encodes besides the ERROR replies.  (fja_app_command's
 * START_IDENT runs fja_ident_init twice: a few dozen operations.)
 */
#ifndef FJA_APP_H
#define FJA_APP_H

#include <stdbool.h>
#include <stdint.h>

#include "fja_cal.h"
#include "fja_ctrl.h"
#include "fja_defl.h"
#include "fja_enc.h"
#include "fja_hal.h"
#include "fja_ident.h"
#include "fja_osc_mon.h"
#include "fja_sensor_mon.h"

#ifdef __cplusplus
extern "C" {
#endif

#define FJA_APP_MAX_RX_PER_TICK 4u

/** START_IDENT: how far (counts) the joint may have moved since ARM_IDENT. */
#define FJA_APP_ARM_STILL_COUNTS 2

/** The DOB bound applies after this many consecutive good ticks (Q settles in ~16 ms). */
#define FJA_APP_DOB_SETTLE_TICKS 50u

/**
 * The controller's status bits that report a one-tick event (a clip, a
 * refused input): a STATUS frame carries each that was set on any tick
 * since the previous STATUS frame the port took (sticky until sent), so that a host
 * polling at the telemetry rate sees every one.  The clips are also
 * counted (fja_app_telemetry_t.*_clip_ticks, PARAM_READ
 * FJA_PARAMS_INDEX_CLIP_*).
 */
#define FJA_APP_STICKY_STATUS                                                     \
    ((uint32_t)FJA_STATUS_TORQUE_CLIPPED | (uint32_t)FJA_STATUS_TAU_DES_CLIPPED | \
     (uint32_t)FJA_STATUS_INPUT_REJECTED | (uint32_t)FJA_STATUS_IMP_CLIPPED)

/** Application configuration (may live in flash; must outlive the instance). */
typedef struct {
    fja_ctrl_cfg_t ctrl;
    fja_enc_cfg_t motor_enc;
    fja_enc_cfg_t joint_enc;
    uint16_t stale_ticks;          /**< sensor fault when seq is unchanged this long, >= 1 */
    uint16_t motor_stuck_readings; /**< MOTOR_STUCK on this many fresh readings in a row with one
                                        raw value, 0 = off (the default: a quadrature counter has
                                        no noise), <= FJA_APP_STUCK_MAX_READINGS */
    uint16_t
        joint_stuck_readings;       /**< JOINT_STUCK likewise for the joint encoder, 0 = off (the
                                         default; the board's AS5047P: FJA_APP_STUCK_JOINT_READINGS) */
    uint8_t can_node_id;            /**< 1..63 (fja_can_proto.h) */
    uint16_t telemetry_div;         /**< send telemetry every N ticks, 0 = never */
    uint16_t command_timeout_ticks; /**< command watchdog: fault when no command arrives this long
                                       in an active mode or while identifying (default 100);
                                       0 = off, reported as FJA_APP_WARN_WATCHDOG_OFF */
    /* Supervision (see "Supervision" above). */
    float joint_speed_max_rad_s; /**< joint-jump and deflection-rate bound, > 0, finite */
    float dob_max_nm;            /**< |DOB estimate| bound, > 0, finite */
    uint8_t deadline_miss_limit; /**< DEADLINE fault when this many of the last 32 tick intervals
                                      were off by more than 50 %; 1..32, 0 = off
                                      (FJA_APP_WARN_DEADLINE_OFF) */
    uint16_t arm_window_ticks;   /**< START_IDENT must follow ARM_IDENT within this, >= 1 */
    bool joint_grounded;         /**< the joint is on a test bench (no person): identification and
                                      the joint-encoder calibration may be armed */
    fja_cal_cfg_t joint_cal;     /**< the joint encoder's periodic error (fja_cal.h; all zero:
                                      none); non-zero needs joint_enc.modulus ==
                                      joint_enc.counts_per_rev */
    uint16_t state_div;          /**< send STATE (fja_can_proto.h) every N ticks, 1 = every tick,
                                      0 = never (the default) */
    bool state_reply;            /**< answer each accepted SET_TORQUE / SET_IMPEDANCE with STATE
                                      at the end of the tick (one frame when state_div is due too) */
    fja_sensor_mon_cfg_t sensor_mon; /**< the encoders against the model (fja_sensor_mon.h) */
    fja_osc_mon_cfg_t osc_mon;       /**< the loop against oscillation (fja_osc_mon.h) */
    uint8_t joint_class;             /**< the joint the actuator is mounted on, fja_joint_class_t
                                          (fja_defaults.h): 0 grounded bench (the default), 1 ankle,
                                          2 knee, 3 hip; < FJA_JOINT_CLASS_COUNT.  It names the class
                                          whose design ctrl.design holds (fja_app_cfg_set_class) */
} fja_app_cfg_t;

/* Fault causes: fja_fault_t, the table of firmware/common/fja_fault.h
 * (FAULT frame byte 0, the counters of fja_app_telemetry_t, the controller
 * bit each latches; "value" there is what the FAULT frame carries). */

/** Warnings (STATUS byte 1 bit 6 while any is set; fja_app_telemetry_t.warnings). */
enum {
    FJA_APP_WARN_WATCHDOG_OFF = 1u << 0,   /**< command_timeout_ticks is 0 */
    FJA_APP_WARN_DEADLINE_OFF = 1u << 1,   /**< deadline_miss_limit is 0 */
    FJA_APP_WARN_PARAMS_DEFAULT = 1u << 2, /**< running on defaults, not stored parameters */
    FJA_APP_WARN_BUS_ERRORS = 1u << 3,     /**< the CAN port was error-warning or error-passive
                                                (a counter at 96 or more) on a tick since the
                                                last STATUS frame */
    FJA_APP_WARN_PARAMS_FALLBACK = 1u << 4 /**< running on a record that is not simply the last
                                                one saved: the other page was corrupt, or the
                                                record was of an older version (boot status
                                                FALLBACK, MIGRATED) */
};

/**
 * Fill cfg with the reference actuator of docs/protocols.md: the motor counter
 * (modulus 2^32, 409 600 counts per output rev), the 14-bit joint encoder
 * (16 384 counts), both +1 and zero at count 0; stale after 3 ticks; node 1;
 * telemetry every 10 ticks (100 Hz); command timeout off (the simulator
 * commands once per experiment; on a real bus set it, e.g. 100 ticks); joint
 * class 0, the grounded bench, and its design (fja_app_cfg_set_class).
 */
void fja_app_cfg_default(fja_app_cfg_t *cfg);

/** Joint-encoder counts per revolution from which the classes take their
 * designs for a fine encoder (2^18: the 19-bit reference configuration and
 * finer; fja_ctrl_cfg_default_class_fine). */
#define FJA_JOINT_CLASS_FINE_COUNTS 262144.0f

/**
 * Mount cfg on joint class joint_class (fja_joint_class_t): set
 * cfg->joint_class and replace cfg->ctrl.design by that class's default
 * design (fja_ctrl_cfg_default_class) for the 14-bit class of joint encoder;
 * with cfg->joint_enc.counts_per_rev >= FJA_JOINT_CLASS_FINE_COUNTS by its
 * design for a fine encoder (fja_ctrl_cfg_default_class_fine).  Set the joint
 * encoder first.  Every other member is kept.  Returns
 * FJA_OK, FJA_ERR_NULL, or FJA_ERR_RANGE for a class >= FJA_JOINT_CLASS_COUNT
 * (cfg unchanged).  Thread context, before fja_app_init.
 * @retval FJA_OK mounted
 * @retval FJA_ERR_NULL cfg is NULL
 * @retval FJA_ERR_RANGE joint_class >= FJA_JOINT_CLASS_COUNT (cfg unchanged)
 */
int fja_app_cfg_set_class(fja_app_cfg_t *cfg, unsigned joint_class);

/** A command, from CAN or from the simulator; the one entry both use. */
typedef enum {
    FJA_CMD_SET_MODE = 1,      /**< arg: mode */
    FJA_CMD_SET_TORQUE = 2,    /**< arg: tau_des_nm */
    FJA_CMD_SET_IMPEDANCE = 3, /**< arg: setpoint, stiffness, damping */
    FJA_CMD_CLEAR_FAULT = 4,
    FJA_CMD_SET_STRUCTURE = 5,  /**< arg: structure (comparison rows) */
    FJA_CMD_START_IDENT = 6,    /**< arg: ident_* (grounded joint only; see the header comment) */
    FJA_CMD_STOP_IDENT = 7,     /**< end an identification now (no-op when none runs) */
    FJA_CMD_HEARTBEAT = 8,      /**< restarts the command watchdog, changes nothing else */
    FJA_CMD_ARM_IDENT = 9,      /**< allow one START_IDENT within cfg.arm_window_ticks */
    FJA_CMD_PARAM_READ = 10,    /**< param_index: read a staged parameter or a counter */
    FJA_CMD_PARAM_WRITE = 11,   /**< param_index, param_value: write a staged parameter */
    FJA_CMD_PARAM_SAVE = 12,    /**< store the staged configuration (done by fja_app_service);
                                     only in DISABLED with no identification (FJA_ERR_STATE) */
    FJA_CMD_PARAM_RESTORE = 13, /**< staged configuration := defaults */
    FJA_CMD_PARAM_REVERT = 14,  /**< staged configuration := the running one */
    FJA_CMD_START_CAL = 15      /**< arg: cal_speed_rad_s (bench joint, nothing attached;
                                     see "Joint-encoder calibration" above) */
} fja_cmd_kind_t;

/** Defaults of START_IDENT for the fields given as 0. */
#define FJA_APP_IDENT_PRBS_ORDER      11u
#define FJA_APP_IDENT_PRBS_HOLD_TICKS 25u
#define FJA_APP_IDENT_PRBS_SEED       1u
#define FJA_APP_IDENT_CHIRP_F0_HZ     0.5f
#define FJA_APP_IDENT_CHIRP_F1_HZ     40.0f

/** START_CAL: the rotation speed for cal_speed_rad_s = 0, and the bounds of |speed|. */
#define FJA_APP_CAL_SPEED_RAD_S     0.1f
#define FJA_APP_CAL_SPEED_MIN_RAD_S 0.01f
#define FJA_APP_CAL_SPEED_MAX_RAD_S 1.0f
/** START_CAL: measured revolutions for cal_revolutions = 0, and the largest. */
#define FJA_APP_CAL_REVOLUTIONS     16u
#define FJA_APP_CAL_REVOLUTIONS_MAX 16u
/** START_CAL: the virtual spring and damper that turn the joint. */
#define FJA_APP_CAL_STIFFNESS_NM_RAD 10.0f
#define FJA_APP_CAL_DAMPING_NMS      0.5f
/** START_CAL: hold before and after the rotation, s; set-point travel before and after the
 * measured revolution, rad. */
#define FJA_APP_CAL_HOLD_S   0.5f
#define FJA_APP_CAL_LEAD_RAD 0.25f

typedef struct {
    fja_cmd_kind_t kind;
    fja_mode_t mode;
    fja_structure_t structure;
    float tau_des_nm;
    float imp_setpoint_rad;
    float imp_stiffness_nm_rad;
    float imp_damping_nms;
    float imp_tau_offset_nm; /**< IMPEDANCE: torque added to the virtual spring */
    /* START_IDENT: the fja_ident_cfg_t fields; period and current limit come
     * from cfg.ctrl.  A field marked "0: default" takes FJA_APP_IDENT_*. */
    /* START_IDENT's and START_CAL's arguments share their bytes (one command
     * has one kind): fja_cmd_t is zeroed per decoded frame on the tick. */
    union {
        struct {
            fja_ident_kind_t ident_kind; /**< FJA_IDENT_PRBS or FJA_IDENT_CHIRP */
            float ident_amplitude_a;  /**< > 0; |bias| + amplitude <= 50 % of the current limit */
            float ident_duration_s;   /**< one tick .. 3600 s */
            float ident_bias_a;       /**< constant offset (0: none) */
            uint8_t ident_prbs_order; /**< PRBS register bits 3..31 (0: default 11) */
            uint16_t ident_prbs_hold_ticks; /**< PRBS ticks per bit (0: default 25) */
            uint32_t ident_prbs_seed;       /**< PRBS initial register (0: default 1) */
            float ident_chirp_f0_hz;        /**< CHIRP start; with f1 = 0 it must be 0 too */
            float ident_chirp_f1_hz;        /**< CHIRP end, <= Nyquist (0: the band 0.5..40 Hz) */
        };
        struct {
            float cal_speed_rad_s;   /**< START_CAL: rotation speed, sign = direction, 0:
                                          default (FJA_APP_CAL_SPEED_RAD_S); |.| in
                                          [0.01, 1] rad/s */
            uint8_t cal_revolutions; /**< START_CAL: revolutions measured, 0: default
                                          (FJA_APP_CAL_REVOLUTIONS), at most 16 */
        };
    };
    uint16_t param_index; /**< PARAM_READ / PARAM_WRITE (fja_params.h indices) */
    uint32_t param_value; /**< PARAM_WRITE: the record bits; PARAM_READ: the answer */
} fja_cmd_t;

/** Where an identification stands (telemetry). */
typedef enum {
    FJA_APP_IDENT_IDLE = 0,      /**< none since init */
    FJA_APP_IDENT_RUNNING = 1,   /**< the generator drives the current */
    FJA_APP_IDENT_COMPLETED = 2, /**< the last one ran its whole duration */
    FJA_APP_IDENT_STOPPED = 3,   /**< the last one was stopped by STOP_IDENT or SET_MODE DISABLED */
    FJA_APP_IDENT_ABORTED = 4    /**< the last one was aborted by a fault */
} fja_app_ident_state_t;

/**
 * Consecutive ticks with a measured transport delay other than the declared
 * one that latch DELAY_MISMATCH.  A drive that applies a late CUR reports
 * an odd delay on the one tick it applied it (a drive-link drive ignores a
 * CUR that comes after the next ENC, so it reports none on that tick): one
 * late frame, or two in a row, do not trip; a real mismatch reports on every
 * tick and trips within 3 ms of the drive's first report.
 */
#define FJA_APP_DELAY_MISMATCH_TICKS 3u
/** fja_app_telemetry_t.delay_measured_ticks while no delay was measured. */
#define FJA_APP_DELAY_UNKNOWN 0xFFu

/** Largest joint_stuck_readings / motor_stuck_readings (10 s at 1 kHz). */
#define FJA_APP_STUCK_MAX_READINGS 10000u
/**
 * The board's joint_stuck_readings (its AS5047P): 16 readings, 16 ms at
 * 1 kHz, inside the 20 ms a frozen joint must be caught in at any speed.
 * It needs reading noise of 2 counts rms or more: a healthy reading then
 * repeats with a probability of 0.14 or less, 16 times in a row about
 * 2e-14 per tick; the AS504x class's 0.06 deg rms is 2.7 counts at 14 bits
 * (docs/safety.md, "Stuck encoders", with the figures for less noise).
 */
#define FJA_APP_STUCK_JOINT_READINGS 16u

/** Counters and last tick's figures (telemetry). */
typedef struct {
    fja_ctrl_out_t ctrl; /**< last controller output */
    float theta_m_rad;   /**< motor angle fed to the controller (last good) */
    float theta_h_rad;   /**< joint angle fed to the controller (last good) */
    int64_t motor_count; /**< unwrapped motor count about zero_counts */
    int64_t joint_count; /**< unwrapped joint count about zero_counts */
    bool sensors_ok;     /**< both readings were good this tick */
    uint32_t ticks;
    uint32_t sensor_bad_ticks;   /**< ticks with at least one bad reading */
    uint32_t can_rx_ok;          /**< command frames applied */
    uint32_t can_rx_rejected;    /**< frames for this node rejected (ERROR frame sent) */
    uint32_t can_rx_ignored;     /**< frames for other nodes */
    uint32_t can_tx_dropped;     /**< frames the transmit queue refused */
    uint32_t can_rx_dropped;     /**< frames the receive queue dropped when full (the port's
                                      rx_overruns, as read at the tick's start) */
    int32_t last_reject_reason;  /**< fja_can_reason_t of the last rejected frame */
    int32_t last_reject_app_err; /**< fja_err_t when that reason was FJA_CAN_REASON_REJECTED */
    uint32_t hal_errors;
    float current_cmd_a; /**< current written to the HAL this tick (0 when faulted) */
    /* Identification (also updated when START_IDENT / STOP_IDENT is accepted). */
    fja_app_ident_state_t ident_state;
    bool ident_logged;           /**< this tick was an IDENT tick (an IDENT_LOG frame was due) */
    float ident_current_a;       /**< the IDENT tick's current written (current_cmd_a), else 0 */
    uint32_t ident_tick;         /**< IDENT ticks run so far in the present/last sequence */
    uint32_t ident_length_ticks; /**< length of the present/last sequence */
    /* Supervision. */
    uint32_t fault_causes;  /**< latched causes, bit (1 << fja_fault_t) */
    fja_fault_t fault_code; /**< first cause latched since the last clear, NONE if none */
    uint32_t fault_tick;    /**< ticks at which it latched */
    float fault_value;      /**< its value (see fja_fault_t) */
    uint32_t fault_count[FJA_FAULT_COUNT_]; /**< latchings per cause since init */
    uint32_t warnings;                      /**< FJA_APP_WARN_* */
    uint32_t fault_lost;              /**< FAULT events dropped because their queue was full */
    uint32_t deadline_misses;         /**< tick intervals off by more than 50 % since init */
    uint32_t last_interval_us;        /**< time since the previous step */
    float peak_joint_rate_rad_s;      /**< largest joint-jump figure since init (margins) */
    float peak_deflection_rate_rad_s; /**< largest deflection-rate figure since init */
    float peak_dob_nm;                /**< largest |DOB estimate - k theta_h| checked since init */
    uint16_t peak_motor_repeats;      /**< longest run of unchanged motor readings since init
                                           (fja_enc_same_readings: the stuck check's margin) */
    uint16_t peak_joint_repeats;      /**< likewise for the joint encoder */
    uint8_t delay_measured_ticks;     /**< the sensing part's last measured transport delay,
                                           FJA_APP_DELAY_UNKNOWN while none was measured */
    /* Clipping by the loop itself (set points beyond the limits are refused instead). */
    uint32_t torque_clip_ticks;  /**< ticks with FJA_STATUS_TORQUE_CLIPPED since init */
    uint32_t tau_des_clip_ticks; /**< ticks with FJA_STATUS_TAU_DES_CLIPPED since init */
    uint32_t imp_clip_ticks;     /**< ticks with FJA_STATUS_IMP_CLIPPED since init */
    /* Joint-encoder calibration (fja_app_cal_result has the coefficients). */
    fja_cal_state_t cal_state; /**< where the last START_CAL stands */
    uint32_t cal_tick;         /**< ticks of the present/last run so far */
    uint32_t cal_length_ticks; /**< its planned length */
    float cal_residual_counts; /**< RMS of the bin means about the fit (FJA_CAL_DONE/REJ_FIT) */
    float cal_max_dev_counts;  /**< largest sample's distance from the first */
    bool cal_staged;           /**< the result was written to the staged configuration */
} fja_app_telemetry_t;

struct fja_params_store;

/**
 * The frames one tick may queue besides FAULT events, sent at its end in
 * queueing order: one reply per received frame, IDENT_LOG, the PARAM_SAVE
 * answer, STATUS and STATE: 8 frames, 128 B of the instance.
 */
#define FJA_APP_OUTBOX_FRAMES (FJA_APP_MAX_RX_PER_TICK + 4u)

/**
 * FAULT events waiting to be sent.  Every latching queues one; at the end
 * of each tick the queue is sent first, oldest first, until the port
 * refuses one (its transmit queue full, or the bus off), and what is left
 * is retried on the next tick: an event raised while the bus is off goes
 * out after the recovery.  A latching that finds the queue full is counted
 * in fault_lost (FJA_PARAMS_INDEX_FAULT_LOST) and its event dropped (the
 * older events are kept: the first cause is the one that matters).  Each
 * cause latches at most once between two CLEAR_FAULTs, so 16 hold every
 * cause of FJA_FAULT_LIST once.
 */
#define FJA_APP_FAULT_QUEUE 16u

/** A FAULT event as queued (fja_can_fault_t's fields). */
typedef struct {
    uint8_t code;  /**< fja_fault_t */
    uint32_t tick; /**< the tick it latched */
    float value;   /**< its figure */
} fja_app_fault_event_t;

/*
 * The instance's parts.  Each is written by the file named, and by another
 * file only where its comment names the field (the others may read it);
 * fja_app_init (fja_app_cfg.c) sets every part's first state.  fja_app.c
 * alone calls the HAL, at the edges of the tick.
 */

/** Supervision's own state (fja_app_sup.c; fja_app.c clears tripped_this_tick
 * and sense_cause at the start of a tick, fja_app_cmd.c sets clear_pending
 * on a CLEAR_FAULT). */
typedef struct {
    uint64_t prev_time_us; /**< clock at the previous step */
    uint32_t miss_history; /**< bit i: the interval i ticks ago was off by more than 50 % */
    bool have_time;
    int64_t prev_motor_count; /**< counts of the previous tick with both readings good */
    int64_t prev_joint_count;
    uint32_t ticks_since_good; /**< ticks since that tick */
    bool have_prev_counts;
    float motor_rate_rad_s; /**< motor speed from the last two good ticks (FAULT value) */
    uint32_t period_us;     /**< the tick, for the deadline check */
    uint16_t dob_settle;    /**< consecutive ticks with both readings good (saturates) */
    bool bus_errors;        /**< the port was error-warning or error-passive this tick */
    bool conflict_seen;     /**< fja_app_node_conflict since the last step */
    uint32_t conflict_id;   /**< its identifier */
    /* What CLEAR_FAULT re-checks (fja_app_sup_persisting): */
    uint8_t bus_state;      /**< fja_hal_can_state_t read this tick (ERROR_ACTIVE if unread) */
    uint8_t sense_cause;    /**< the sensing part's named fault this tick, 0 for none */
    bool delay_mismatch;    /**< the last delay the part measured is not the declared one */
    uint8_t delay_run;      /**< consecutive known ticks with a mismatched delay (saturates) */
    bool motor_ok;          /**< the motor reading was good this tick */
    bool joint_ok;          /**< the joint reading was good this tick */
    bool motor_stuck;       /**< the motor's run of unchanged readings is at its bound */
    bool joint_stuck;       /**< the joint's likewise */
    bool dob_jam;           /**< DOB latched: the motor must move before a clear */
    int64_t dob_jam_count;  /**< the motor count when it latched */
    uint8_t model;          /**< the model's cause latched (fja_sensor_mon_verdict_t) while
                                 the reading it found frozen stands, DISAGREE once it moves
                                 or for ENC_DISAGREE; 0 for none */
    int64_t model_m_count;  /**< the motor count when it latched */
    int64_t model_j_count;  /**< the joint count likewise */
    bool clear_pending;     /**< CLEAR_FAULT taken: clear on the next tick if nothing persists */
    bool tripped_this_tick; /**< a cause tripped (or tripped again) in this tick */
    fja_sensor_mon_t mon;   /**< the encoders against the model (its peak_* are the margins) */
    fja_osc_mon_t osc;      /**< the loop against oscillation (its peak_count is the margin) */
} fja_app_sup_t;

/** Command state (fja_app_cmd.c; fja_app_cal.c sets the set point of its run,
 * sp, and spends the arming, arm_left). */
typedef struct {
    fja_ctrl_setpoint_t sp;    /**< last setpoint the controller accepted */
    fja_structure_t structure; /**< the controller's structure (the DOB bound applies to FULL) */
    uint32_t since_command;    /**< ticks since the last accepted command (saturates) */
    uint32_t arm_left;         /**< ticks left of an ARM_IDENT window, 0 = not armed */
    int64_t arm_joint_count;   /**< joint count when armed (START_IDENT needs it still) */
} fja_app_cmd_state_t;

/** The parameter store's link (fja_app_cmd.c; fja_app.c records the boot
 * status, boot_status, and clears save_done when the step replies). */
typedef struct {
    struct fja_params_store *store; /**< parameter store (fja_app_attach_params), or NULL */
    fja_app_cfg_t *staged;          /**< the configuration PARAM_WRITE edits */
    int boot_status;                /**< fja_params_boot_t given to fja_app_params_status */
    volatile bool save_pending;     /**< PARAM_SAVE accepted, fja_app_service to run it */
    volatile bool save_done;        /**< fja_app_service ran it; the step replies */
    int save_result;
} fja_app_params_link_t;

/** An identification (started and ended by fja_app_cmd.c, stepped by fja_app.c);
 *  it shares its memory with a calibration run (fja_app_t). */
typedef struct {
    fja_ident_cfg_t cfg;   /**< the running identification's configuration */
    fja_ident_cfg_t trial; /**< a requested one, checked here, not on the tick's stack;
                                zero between commands */
    fja_ident_t gen;       /**< its generator (points at cfg) */
} fja_app_ident_run_t;

/** A joint-encoder calibration run (fja_app_cal.c); its accepted fit is kept
 *  aside (fja_app_t.cal_result), since the run's memory is shared. */
typedef struct {
    float theta0_rad;    /**< set point at the start */
    float step_rad;      /**< set-point travel per tick, signed */
    float err_scale;     /**< deflection numerator to joint counts: -1 / (2 mult_h) */
    uint32_t ramp_start; /**< run ticks: the ramp starts, the measurement starts, */
    uint32_t meas_start; /**<   ends, the ramp ends */
    uint32_t meas_end;
    uint32_t ramp_end;
    fja_cal_acc_t acc; /**< the run's measurement */
} fja_app_cal_run_t;

/** The tick's CAN frames (fja_app.c; fja_app_cmd.c sets state_due, the STATE
 * reply to a set point): taken at its start, queued to send at its end. */
typedef struct {
    fja_hal_can_frame_t rx[FJA_APP_MAX_RX_PER_TICK]; /**< frames taken this tick */
    uint32_t rx_count;
    fja_hal_can_frame_t tx[FJA_APP_OUTBOX_FRAMES]; /**< the outbox, in queueing order */
    uint32_t tx_count;
    uint16_t telemetry_countdown;
    uint8_t telemetry_counter;
    uint32_t status_sticky; /**< FJA_APP_STICKY_STATUS bits seen since the last STATUS frame
                                 the port took */
    uint32_t status_slot;   /**< the outbox index of this tick's STATUS, UINT32_MAX: none */
    fja_app_fault_event_t faults[FJA_APP_FAULT_QUEUE]; /**< FAULT events to send, a ring */
    uint32_t fault_head;                               /**< the oldest */
    uint32_t fault_count;
    uint16_t state_countdown;
    uint8_t state_counter; /**< STATE frames queued, mod 16 on the wire */
    bool state_due;        /**< a SET_TORQUE / SET_IMPEDANCE was taken (cfg.state_reply) */
} fja_app_io_t;

/** Instance (RAM); treat as opaque (the accessors below read it). */
typedef struct {
    const fja_app_cfg_t *cfg;
    fja_ctrl_t ctrl;
    fja_enc_t motor; /**< encoder front ends (fja_enc.h) */
    fja_enc_t joint;
    fja_defl_t defl; /**< exact deflection from the two counts (fja_defl.h) */
    fja_app_sup_t sup;
    fja_app_cmd_state_t cmd;
    fja_app_params_link_t params;
    fja_app_telemetry_t tel; /**< each part fills its own fields */
    /* Last, the large parts: the fields above, which the tick reads, stay
     * within the short immediate offsets of the target's float loads, so
     * each is one load from the instance's base. */
    fja_cal_cfg_t cal_result; /**< the last accepted calibration fit (fja_app_cal.c) */
    /* An identification and a calibration run never run together: each
     * start requires the other idle (fja_app_armed) and the state field of
     * each (tel.ident_state, tel.cal_state) says which one the memory
     * holds; neither run's memory is read after its run ends. */
    union {
        fja_app_ident_run_t ident;
        fja_app_cal_run_t cal;
    };
    fja_cal_t joint_cal; /**< the joint encoder's correction table (cfg.joint_cal) */
    fja_app_io_t io;
} fja_app_t;

/**
 * Validate cfg (and, through fja_ctrl_init, the controller's) and
 * initialise: mode DISABLED, structure FULL, zero setpoints, no reference
 * reading yet.  Returns 0, FJA_ERR_NULL, FJA_ERR_RANGE (modulus outside
 * 2..2^32, counts_per_rev <= 0, direction not +-1, node id outside 1..63,
 * stale_ticks 0), FJA_ERR_NONFINITE (counts_per_rev), or the controller's
 * error; *app is untouched on error.  Thread context (solves the design).
 * @retval FJA_OK initialised
 * @retval FJA_ERR_NULL app or cfg is NULL
 * @retval FJA_ERR_RANGE a value outside its range (see above)
 * @retval FJA_ERR_NONFINITE a value is NaN or infinite
 * @retval FJA_ERR_DESIGN the controller has no stable design for cfg.ctrl
 */
int fja_app_init(fja_app_t *app, const fja_app_cfg_t *cfg);

/**
 * The checks of fja_app_init alone (the controller's design included), with
 * no instance: 0 or its error.  For validating a stored configuration
 * without a whole fja_app_t on the stack (fja_params_decode).  Thread
 * context.
 * @retval FJA_OK fja_app_init would accept cfg
 * @retval FJA_ERR_NULL cfg is NULL
 * @retval FJA_ERR_RANGE a value outside its range, as fja_app_init
 * @retval FJA_ERR_NONFINITE a value is NaN or infinite
 * @retval FJA_ERR_DESIGN the controller has no stable design for cfg.ctrl
 */
int fja_app_check_cfg(const fja_app_cfg_t *cfg);

/**
 * One control tick (interrupt context; see the header comment).  Never
 * fails.  With app NULL or not initialised it commands zero current and the
 * fault output on hal, if hal is not NULL.
 */
void fja_app_step(fja_app_t *app, fja_hal_t *hal);

/**
 * Apply a command; returns 0 or a fja_err_t, state unchanged on error:
 * FJA_ERR_NULL, FJA_ERR_STATE (app not initialised; a mode other than
 * DISABLED while a fault is latched; START_IDENT unless DISABLED, fault-free
 * and not identifying; an active mode while identifying), FJA_ERR_RANGE
 * (unknown kind, mode or structure; negative stiffness or damping; an
 * identification parameter fja_ident_init refuses), FJA_ERR_NONFINITE (a
 * NaN or infinite value).  Call it from the control interrupt or with it masked:
 * it is not reentrant with fja_app_step on the same instance.
 * @retval FJA_OK applied
 * @retval FJA_ERR_NULL app or cmd is NULL
 * @retval FJA_ERR_STATE not allowed now (see above)
 * @retval FJA_ERR_RANGE a value out of range (see above)
 * @retval FJA_ERR_NONFINITE a NaN or infinite value
 * @retval FJA_ERR_CAN_CAUSE_PERSISTS CLEAR_FAULT while a latched fault's cause is still present
 */
int fja_app_command(fja_app_t *app, const fja_cmd_t *cmd);

/**
 * Tell the application what the parameter store found at boot
 * (fja_params_boot_t of fja_params.h, 0 = stored).  Anything but a stored
 * record latches FJA_FAULT_PARAMS (value: the boot code; its FAULT frame
 * goes out through hal when it is not NULL, else with the first step) and
 * sets a warning that stays: FJA_APP_WARN_PARAMS_DEFAULT on defaults,
 * FJA_APP_WARN_PARAMS_FALLBACK on a record loaded beside a corrupt page or
 * migrated from an older version.  A joint that is not on the record last
 * saved does not drive until a host has seen that and sent CLEAR_FAULT.
 * Call after fja_app_init, before the first step.
 */
void fja_app_params_status(fja_app_t *app, fja_hal_t *hal, int boot);

/**
 * Evidence, found outside the application, that another device transmits
 * this node's frames: a data frame on identifier id that this node did not
 * send.  The next fja_app_step latches FJA_FAULT_NODE_CONFLICT (value: id, as
 * a float32: exact up to 2^24, so callers pass the low 11 bits, fja_can_id;
 * zero current, fault output on).  The caller reports it before every step
 * while the evidence lasts, so a CLEAR_FAULT holds only once it has stopped
 * (the cause latches again on the next step).
 */
void fja_app_node_conflict(fja_app_t *app, uint32_t id);

/**
 * Give the application its parameter store and a configuration to stage
 * edits in (both owned by the caller, outliving app); *staged starts as a
 * copy of the running configuration.  PARAM_* commands are refused
 * (FJA_ERR_STATE) without it.  Edits apply at the next boot: the running
 * configuration never changes under the controller.  Thread context.
 * @retval FJA_OK attached
 * @retval FJA_ERR_NULL app, store or staged is NULL
 * @retval FJA_ERR_STATE app not initialised
 */
int fja_app_attach_params(fja_app_t *app, struct fja_params_store *store, fja_app_cfg_t *staged);

/**
 * Read a parameter by index (fja_params.h): the staged configuration's
 * 0 .. FJA_PARAMS_COUNT - 1 (FJA_ERR_STATE without a store), the fault
 * counters, the boot status and the warnings.  0 or FJA_ERR_RANGE / NULL.
 * @retval FJA_OK *value set
 * @retval FJA_ERR_NULL app or value is NULL
 * @retval FJA_ERR_RANGE no such index
 * @retval FJA_ERR_STATE a record index without a store
 */
int fja_app_param_read(const fja_app_t *app, uint16_t index, uint32_t *value);

/**
 * Thread context (the main loop): run a pending PARAM_SAVE (flash erase and
 * program: milliseconds to seconds, never in the control interrupt).  The
 * next fja_app_step sends its PARAM_VALUE answer.  Returns true when it ran
 * one.  PARAM_SAVE is accepted only in DISABLED with no identification
 * running, and while it is pending SET_MODE to an active mode, ARM_IDENT and
 * START_IDENT are refused (FJA_ERR_STATE): on a single-bank flash (the
 * STM32F405) an erase stalls every instruction fetch, the control interrupt's
 * too, so the drive must be off for its whole length.  The interval after a
 * save is not checked against the deadline (the core may have stalled).  It must not run
 * concurrently with itself; it may run between or during ticks (it touches only the staged
 * configuration and the store, which the step does not, and the two flags).
 */
bool fja_app_service(fja_app_t *app);

/** A PARAM_SAVE waits for fja_app_service (a board prepares the flash
 *  window before calling it: firmware/board/stm32f405/fja_board_params.h). */
bool fja_app_save_pending(const fja_app_t *app);

/**
 * The last accepted calibration run's coefficients: 0 with *out set,
 * FJA_ERR_STATE when no run has been accepted since init, FJA_ERR_NULL.
 * @retval FJA_OK *out set
 * @retval FJA_ERR_NULL app or out is NULL
 * @retval FJA_ERR_STATE no run accepted since init
 */
int fja_app_cal_result(const fja_app_t *app, fja_cal_cfg_t *out);

/** Last tick's telemetry. */
const fja_app_telemetry_t *fja_app_telemetry(const fja_app_t *app);

/*
 * Read-only views of the instance, for tests and diagnostics (any context;
 * app must not be NULL).  The controller's own accessors (fja_ctrl.h) apply
 * to fja_app_ctrl's result.
 */

/** The application's controller. */
const fja_ctrl_t *fja_app_ctrl(const fja_app_t *app);

/** The set point the application last gave the controller. */
const fja_ctrl_setpoint_t *fja_app_setpoint(const fja_app_t *app);

/** The tick period, us (cfg.ctrl.design.period_s, rounded), that the deadline check uses. */
uint32_t fja_app_period_us(const fja_app_t *app);

/** Ticks left of an ARM_IDENT window; 0: not armed. */
uint32_t fja_app_arm_ticks_left(const fja_app_t *app);

/** A joint-encoder correction (cfg.joint_cal, non-zero) is applied to the joint readings. */
bool fja_app_joint_cal_active(const fja_app_t *app);

/*
 * The application's parts, read-only (as above: any context, app not NULL).
 */

/** The motor encoder's front end; fja_enc.h's accessors apply to it. */
const fja_enc_t *fja_app_motor_enc(const fja_app_t *app);

/** The joint encoder's front end (its readings corrected while
 *  fja_app_joint_cal_active); fja_enc.h's accessors apply to it. */
const fja_enc_t *fja_app_joint_enc(const fja_app_t *app);

/** The encoders-against-the-model monitor; its peak_* fields are the
 *  check's margins since init (docs/safety.md). */
const fja_sensor_mon_t *fja_app_sensor_mon(const fja_app_t *app);

/** The oscillation monitor; its peak_count and peak_grow are the check's
 *  margins since init (docs/safety.md). */
const fja_osc_mon_t *fja_app_osc_mon(const fja_app_t *app);

/** FAULT events queued and not yet taken by the port, 0 ..
 *  FJA_APP_FAULT_QUEUE (see FJA_APP_FAULT_QUEUE). */
uint32_t fja_app_faults_queued(const fja_app_t *app);

#ifdef __cplusplus
}
#endif

#endif /* FJA_APP_H */
