// SPDX-License-Identifier: Apache-2.0
/*
 * fja_app_internal.h - what the application's own files share (fja_app.c,
 * fja_app_sup.c, fja_app_cmd.c, fja_app_cal.c); not part of the API.  Every
 * function here runs in the control interrupt's context, on an initialised
 * instance.  None of them calls the HAL: they take the tick's inputs as
 * data and queue the frames they want sent in the instance's outbox, which
 * fja_app.c sends at the end of the tick.
 */
#ifndef FJA_APP_INTERNAL_H
#define FJA_APP_INTERNAL_H

#include <stdbool.h>

#include "fja_app.h"
#include "fja_can_proto.h"

/** An identification is running (the generator drives the current). */
bool fja_app_ident_running(const fja_app_t *app);

/** End a running identification, recording how; no-op when none runs. */
void fja_app_end_ident(fja_app_t *app, fja_app_ident_state_t how);

/**
 * The outbox's next free frame to encode into, or NULL when it is full (the
 * frame is then counted in can_tx_dropped, as one the HAL's queue refuses);
 * fja_app_outbox_commit queues it.
 */
static inline fja_hal_can_frame_t *fja_app_outbox_slot(fja_app_t *app)
{
    if (app->io.tx_count >= FJA_APP_OUTBOX_FRAMES) {
        app->tel.can_tx_dropped++;
        return NULL;
    }
    return &app->io.tx[app->io.tx_count];
}

static inline void fja_app_outbox_commit(fja_app_t *app)
{
    app->io.tx_count++;
}

/**
 * The tick's commands: the command watchdog's count, the received frames
 * (rx[0 .. n - 1], each applied and answered), the watchdog's check and the
 * ARM_IDENT window's count.
 */
void fja_app_cmd_tick(fja_app_t *app, const fja_hal_can_frame_t *rx, uint32_t n);

/** Queue a PARAM_VALUE answer. */
void fja_app_queue_param_value(fja_app_t *app, const fja_can_param_value_t *pv);

/* ---- joint-encoder calibration (fja_app_cal.c) ---- */

/**
 * The configuration's joint_cal against its joint encoder: 0 or a fja_err_t.
 * @retval FJA_OK the calibration fits the joint encoder
 * @retval FJA_ERR_NONFINITE a coefficient is NaN or infinite
 * @retval FJA_ERR_RANGE a coefficient above FJA_CAL_MAX_COUNTS, or a non-zero table on an encoder
 * whose modulus is not its counts per revolution
 */
int fja_app_check_joint_cal(const fja_app_cfg_t *cfg);

/**
 * An ARM_IDENT window is open for a start: the joint is a bench joint, the
 * controller DISABLED without a fault, nothing runs, and the joint has not
 * moved since the arming (START_IDENT and START_CAL).
 */
bool fja_app_armed(const fja_app_t *app);

/** A calibration run is in progress. */
bool fja_app_cal_running(const fja_app_t *app);

/**
 * START_CAL (see fja_app.h): 0 or a fja_err_t, state unchanged on error.
 * @retval FJA_OK the run started
 * @retval FJA_ERR_STATE no ARM_IDENT window is open (fja_app_armed)
 * @retval FJA_ERR_NONFINITE the speed is NaN or infinite
 * @retval FJA_ERR_RANGE speed or revolutions out of range, or a joint encoder the run cannot
 * measure
 */
int fja_app_start_cal(fja_app_t *app, const fja_cmd_t *cmd);

/** End a running calibration, recording how (STOPPED, ABORTED); no-op when none runs. */
void fja_app_end_cal(fja_app_t *app, fja_cal_state_t how);

/**
 * Before the controller's step: this tick's set point, and the sample of
 * this tick's readings (joint raw reading; both good) when measuring.
 */
void fja_app_cal_before_ctrl(fja_app_t *app, uint32_t joint_raw, bool sensors_ok);

/** After it: abort on a fault; at the end, the fit. */
void fja_app_cal_after_ctrl(fja_app_t *app, const fja_ctrl_out_t *out);

/* ---- supervision (fja_app_sup.c) ---- */

/**
 * Latch a cause: the controller's matching fault bit (zero current from its
 * next step; the caller zeroes this tick's output when the step has run),
 * and, the first time since the last clear, the counter, the first-cause
 * record and a queued FAULT frame.
 */
void fja_app_trip(fja_app_t *app, fja_fault_t code, float value);

/** Forget the latched causes (CLEAR_FAULT); the counters stay. */
void fja_app_sup_clear(fja_app_t *app);

/** Supervision's state at init: the tick period for the deadline check. */
void fja_app_sup_init(fja_app_sup_t *sup, uint32_t period_us);

/** The next interval is not a tick's (the core may have stalled): do not check it. */
void fja_app_sup_skip_interval(fja_app_sup_t *sup);

/** The interval since the previous step, from the clock read at the tick's start. */
void fja_app_sup_timing(fja_app_t *app, uint64_t now_us);

/**
 * The CAN port's state as read at the tick's start (NULL: it could not be
 * read): bus-off or stopped is a fault.
 */
void fja_app_sup_bus(fja_app_t *app, const fja_hal_can_status_t *st);

/**
 * The first persistent condition present, as the cause it names, or
 * FJA_FAULT_NONE: the bus bus-off, stopped or error-passive (BUS_OFF),
 * another device's frames since the last step (NODE_CONFLICT), a
 * deadline miss within the last 32 intervals (DEADLINE), the sensing
 * part's named fault this tick (its cause), a bad motor or
 * joint reading this tick (ENC_MOTOR, ENC_JOINT), a model cause's frozen
 * reading or disagreement at rest (JOINT_FROZEN, MOTOR_FROZEN,
 * ENC_DISAGREE), a stuck-value run (MOTOR_STUCK, JOINT_STUCK), a motor
 * that has not moved since the DOB latched (DOB), a parameter save
 * pending (PARAMS).
 */
fja_fault_t fja_app_sup_persisting(const fja_app_t *app);

/**
 * After this tick's input checks: carry out a CLEAR_FAULT taken in an
 * earlier tick, if no cause tripped in this one and none persists.
 */
void fja_app_sup_pending_clear(fja_app_t *app);

/** Latch NODE_CONFLICT when fja_app_node_conflict reported one since the last step. */
void fja_app_sup_conflict(fja_app_t *app);

/**
 * The fault the sensing part named at this tick's input edge: latched as its
 * cause (a code that is no cause: SENSOR, value the code), kept for
 * fja_app_sup_persisting.
 */
void fja_app_sup_sense(fja_app_t *app, const fja_hal_sense_fault_t *fault);

/**
 * A transport delay the sensing part measured at this tick against the
 * declared one: DELAY_MISMATCH on the FJA_APP_DELAY_MISMATCH_TICKS-th
 * consecutive mismatch, kept for fja_app_sup_persisting.
 */
void fja_app_sup_delay(fja_app_t *app, uint8_t measured_ticks);

/** Encoder faults, then the joint-jump and deflection-rate bounds. */
void fja_app_sup_encoders(fja_app_t *app, bool readout_ok, bool motor_ok, bool joint_ok);

/**
 * After the controller's step: its own new faults as causes, a non-finite
 * command, the DOB bound (with the controller's structure); out is made to
 * show what latched.
 */
void fja_app_sup_ctrl(fja_app_t *app, fja_ctrl_out_t *out, uint32_t fault_before,
                      fja_structure_t structure);

#endif /* FJA_APP_INTERNAL_H */
