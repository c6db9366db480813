/*
 * fja_app_internal.h - what the application's own files share (fja_app.c,
 * fja_app_cmd.c); not part of the API.  Every function here runs in the
 * control interrupt's context, on an initialised instance.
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

/** Send one frame; a refused frame is counted (can_tx_dropped, hal_errors). */
void fja_app_send_frame(fja_app_t *app, fja_hal_t *hal, const fja_hal_can_frame_t *f);

/** Take at most FJA_APP_MAX_RX_PER_TICK waiting frames and apply them. */
void fja_app_receive_frames(fja_app_t *app, fja_hal_t *hal);

/** Send a PARAM_VALUE answer. */
void fja_app_send_param_value(fja_app_t *app, fja_hal_t *hal, const fja_can_param_value_t *pv);

/* ---- joint-encoder calibration (fja_app_cal.c) ---- */

/** The configuration's joint_cal against its joint encoder: 0 or a fja_err_t. */
int fja_app_check_joint_cal(const fja_app_cfg_t *cfg);

/**
 * An ARM_IDENT window is open for a start: the joint is a bench joint, the
 * controller DISABLED without a fault, nothing runs, and the joint has not
 * moved since the arming (START_IDENT and START_CAL).
 */
bool fja_app_armed(const fja_app_t *app);

/** A calibration run is in progress. */
bool fja_app_cal_running(const fja_app_t *app);

/** START_CAL (see fja_app.h): 0 or a fja_err_t, state unchanged on error. */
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
 * record and a FAULT frame.
 */
void fja_app_trip(fja_app_t *app, fja_hal_t *hal, fja_fault_t code, float value);

/** Forget the latched causes (CLEAR_FAULT); the counters stay. */
void fja_app_sup_clear(fja_app_t *app);

/** The interval since the previous step, from the HAL clock. */
void fja_app_sup_timing(fja_app_t *app, fja_hal_t *hal);

/** The CAN port's state: bus-off or stopped is a fault. */
void fja_app_sup_bus(fja_app_t *app, fja_hal_t *hal);

/** Encoder faults, then the joint-jump and deflection-rate bounds. */
void fja_app_sup_encoders(fja_app_t *app, fja_hal_t *hal, bool readout_ok, bool motor_ok,
                          bool joint_ok);

/**
 * After the controller's step: its own new faults as causes, a non-finite
 * command, the DOB bound; out is made to show what latched.
 */
void fja_app_sup_ctrl(fja_app_t *app, fja_hal_t *hal, fja_ctrl_out_t *out, uint32_t fault_before);

#endif /* FJA_APP_INTERNAL_H */
