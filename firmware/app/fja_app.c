// SPDX-License-Identifier: Apache-2.0
/*
 * fja_app.c - the application step (see fja_app.h): the tick that ties the
 * encoder front ends (fja_enc.c), the command handling (fja_app_cmd.c), the
 * supervision (fja_app_sup.c), the controller and the outputs together.  The
 * configuration and init are in fja_app_cfg.c.
 *
 * The tick's edges are here and nowhere else: read_inputs takes every input
 * through the HAL at its start (clock, bus state, encoders, received
 * frames), and write_drive and send_outbox write every output at its end
 * (current, fault line, the frames the parts queued, in queueing order).
 * In between the parts take and return data.
 */
#include "fja_app.h"

#include <math.h>
#include <stddef.h>
#include <string.h>

#include "fja_app_internal.h"
#include "fja_compiler.h"
#include "fja_can_proto.h"
#include "fja_defaults.h"
#include "fja_math.h"
#include "fja_params.h"

/* ---- the tick's edges: the only HAL calls ---------------------------------- */

/* Output edge: send the queued frames in order; a refused frame is counted
 * (can_tx_dropped, and hal_errors unless the queue was merely full). */
static void send_outbox(fja_app_t *app, fja_hal_t *hal)
{
    fja_app_io_t *io = &app->io;
    /* FAULT events first, oldest first; the first refused one and those
     * after it wait for the next tick (FJA_APP_FAULT_QUEUE). */
    while (io->fault_count != 0u) {
        const fja_app_fault_event_t *e = &io->faults[io->fault_head];
        const fja_can_fault_t ev = {.code = e->code, .tick = e->tick, .value = e->value};
        fja_hal_can_frame_t f;
        if (fja_can_encode_fault(app->cfg->can_node_id, &ev, &f) != FJA_OK ||
            fja_hal_can_send(hal, &f) != FJA_OK) {
            break;
        }
        io->fault_head = (io->fault_head + 1u) % FJA_APP_FAULT_QUEUE;
        io->fault_count--;
    }
    const uint32_t n = io->tx_count;
    io->tx_count = 0u;
    const uint32_t status_slot = io->status_slot;
    io->status_slot = UINT32_MAX;
    for (uint32_t i = 0; i < n; ++i) {
        const int rc = fja_hal_can_send(hal, &io->tx[i]);
        if (rc == FJA_OK && i == status_slot) {
            /* The STATUS frame carried the sticky bits and the bus-error
             * warning: held no longer (the warning while the port is still
             * degraded stays). */
            io->status_sticky = 0u;
            if (!app->sup.bus_errors) {
                app->tel.warnings &= ~(uint32_t)FJA_APP_WARN_BUS_ERRORS;
            }
        }
        if (rc == FJA_ERR_HAL_FULL) {
            app->tel.can_tx_dropped++;
        } else if (rc != FJA_OK) {
            app->tel.can_tx_dropped++;
            app->tel.hal_errors++;
        }
    }
}

/* What the tick reads at its start, besides the frames (app->io.rx): the
 * parts the HAL fills (their addresses go to it), and the rest. */
typedef struct {
    fja_hal_can_status_t can;
    fja_hal_encoder_t motor;
    fja_hal_encoder_t joint;
    fja_hal_sense_fault_t sense_fault;
    uint8_t delay_ticks;
} tick_readings_t;

typedef struct {
    uint64_t now_us;
    bool can_ok;      /* r.can was read */
    bool readout_ok;  /* the encoders were read */
    bool sense_fault; /* the sensing part names a fault (r.sense_fault) */
    bool delay_known; /* the sensing part measured the delay (r.delay_ticks) */
} tick_inputs_t;

/* Input edge: the clock, the bus state, both encoders, the sensing part's
 * named fault and measured delay, and at most
 * FJA_APP_MAX_RX_PER_TICK waiting frames.  A failed readout marks both
 * readings invalid (HAL contract); force it here too rather than trust the
 * backend. */
static tick_inputs_t read_inputs(fja_app_t *app, fja_hal_t *hal, tick_readings_t *r)
{
    tick_inputs_t in;
    in.now_us = fja_hal_time_us(hal);
    in.can_ok = fja_hal_can_status(hal, &r->can) == FJA_OK;
    if (!in.can_ok) {
        app->tel.hal_errors++;
    }
    r->motor = (fja_hal_encoder_t){0}; /* initialisers, not newlib-nano's byte-wise memset */
    r->joint = (fja_hal_encoder_t){0};
    in.readout_ok = fja_hal_read_encoders(hal, &r->motor, &r->joint) == FJA_OK;
    if (!in.readout_ok) {
        app->tel.hal_errors++;
        r->motor.valid = false;
        r->joint.valid = false;
    }
    in.sense_fault = fja_hal_sense_fault(hal, &r->sense_fault);
    in.delay_known = fja_hal_sense_delay(hal, &r->delay_ticks);
    fja_app_io_t *io = &app->io;
    uint32_t n = 0u;
    while (n < FJA_APP_MAX_RX_PER_TICK) {
        const int rc = fja_hal_can_receive(hal, &io->rx[n]);
        if (rc == FJA_ERR_HAL_EMPTY) {
            break;
        }
        if (rc != FJA_OK) {
            app->tel.hal_errors++;
            break;
        }
        n++;
    }
    io->rx_count = n;
    return in;
}

/* Output edge: the current and the fault line.  A refused current latches
 * CURRENT_WRITE; returns whether the fault line is on. */
static bool write_drive(fja_app_t *app, fja_hal_t *hal, float current_a, bool fault_active,
                        fja_ctrl_out_t *out)
{
    const int rc_current = fja_hal_set_current(hal, current_a);
    if (rc_current != FJA_OK) {
        app->tel.hal_errors++;
        /* The power stage may not follow the command: latch, and disable it
         * now rather than at the next tick. */
        fja_app_trip(app, FJA_FAULT_CURRENT_WRITE, (float)rc_current);
        out->fault |= FJA_FAULT_BIT_EXTERNAL;
        out->status |= FJA_STATUS_FAULTED;
        fault_active = true;
    }
    fja_hal_set_fault_output(hal, fault_active);
    return fault_active;
}

void fja_app_params_status(fja_app_t *app, fja_hal_t *hal, int boot)
{
    if (app == NULL || app->cfg == NULL || boot == 0) {
        return;
    }
    app->params.boot_status = boot;
    app->tel.warnings |=
        fja_params_boot_loaded(boot) ? FJA_APP_WARN_PARAMS_FALLBACK : FJA_APP_WARN_PARAMS_DEFAULT;
    fja_app_trip(app, FJA_FAULT_PARAMS, (float)boot);
    if (hal != NULL) {
        send_outbox(app, hal);
    } else {
        app->io.tx_count = 0u; /* no port: the FAULT frame is not sent */
    }
}

const fja_app_telemetry_t *fja_app_telemetry(const fja_app_t *app)
{
    return (app == NULL) ? NULL : &app->tel;
}

const fja_ctrl_t *fja_app_ctrl(const fja_app_t *app)
{
    return &app->ctrl;
}

const fja_ctrl_setpoint_t *fja_app_setpoint(const fja_app_t *app)
{
    return &app->cmd.sp;
}

uint32_t fja_app_period_us(const fja_app_t *app)
{
    return app->sup.period_us;
}

uint32_t fja_app_arm_ticks_left(const fja_app_t *app)
{
    return app->cmd.arm_left;
}

bool fja_app_joint_cal_active(const fja_app_t *app)
{
    return app->joint_cal.active;
}

const fja_enc_t *fja_app_motor_enc(const fja_app_t *app)
{
    return &app->motor;
}

const fja_enc_t *fja_app_joint_enc(const fja_app_t *app)
{
    return &app->joint;
}

const fja_sensor_mon_t *fja_app_sensor_mon(const fja_app_t *app)
{
    return &app->sup.mon;
}

const fja_osc_mon_t *fja_app_osc_mon(const fja_app_t *app)
{
    return &app->sup.osc;
}

uint32_t fja_app_faults_queued(const fja_app_t *app)
{
    return app->io.fault_count;
}

/* ---- the tick --------------------------------------------------------------- */

static void queue_status(fja_app_t *app)
{
    const fja_ctrl_out_t *o = &app->tel.ctrl;
    /* The event bits of every tick since the last STATUS the port took. */
    const uint32_t bits = o->status | app->io.status_sticky;
    const fja_can_status_t st = {
        .mode = o->mode,
        .status = (uint8_t)((bits & 0x3Fu) | (app->tel.warnings != 0u ? FJA_CAN_STATUS_WARN : 0u) |
                            (fja_app_ident_running(app) ? FJA_CAN_STATUS_IDENT : 0u)),
        .fault = (uint8_t)(o->fault & 0xFFu),
        .counter = app->io.telemetry_counter,
        .tau_a_nm = o->tau_a_nm,
        .tau_des_nm = o->tau_des_nm,
    };
    app->io.telemetry_counter++;
    fja_hal_can_frame_t *f = fja_app_outbox_slot(app);
    if (f != NULL && fja_can_encode_status(app->cfg->can_node_id, &st, f) == FJA_OK) {
        /* Cleared once the port has taken the frame (send_outbox): a STATUS
         * the port refuses leaves them for the next. */
        app->io.status_slot = app->io.tx_count;
        fja_app_outbox_commit(app);
    }
}

/* The joint's state of this tick (fja_can_proto.h STATE). */
static void queue_state(fja_app_t *app)
{
    const fja_app_telemetry_t *tel = &app->tel;
    const fja_can_state_t st = {
        .angle_rad = tel->theta_h_rad,
        .velocity_rad_s = app->ctrl.omega_h_rad_s, /* the velocity the controller uses */
        .tau_a_nm = tel->ctrl.tau_a_nm,
        .current_a = tel->current_cmd_a,
        .counter = app->io.state_counter,
    };
    app->io.state_counter++;
    fja_hal_can_frame_t *f = fja_app_outbox_slot(app);
    if (f != NULL && fja_can_encode_state(app->cfg->can_node_id, &st, f) == FJA_OK) {
        fja_app_outbox_commit(app);
    }
}

/* Low 32 / 16 bits of a count, as the signed value of those bits (the
 * conversion of an out-of-range value to a signed type is not portable). */
static int32_t low32(int64_t v)
{
    const uint32_t u = (uint32_t)((uint64_t)v & 0xFFFFFFFFu);
    return u <= (uint32_t)INT32_MAX ? (int32_t)u : (int32_t)(u - 0x80000000u) + INT32_MIN;
}

static int16_t low16(int64_t v)
{
    const uint16_t u = (uint16_t)((uint64_t)v & 0xFFFFu);
    if (u <= (uint16_t)INT16_MAX) {
        return (int16_t)u;
    }
    return (int16_t)((int32_t)u - 65536);
}

static void queue_ident_log(fja_app_t *app)
{
    const fja_can_ident_log_t lg = {
        .motor_count = low32(app->tel.motor_count),
        .joint_count = low16(app->tel.joint_count),
        .current_a = app->tel.ident_current_a,
    };
    fja_hal_can_frame_t *f = fja_app_outbox_slot(app);
    if (f != NULL && fja_can_encode_ident_log(app->cfg->can_node_id, &lg, f) == FJA_OK) {
        fja_app_outbox_commit(app);
    }
}

/* The loop's own clips and refusals: held for the next STATUS, counted. */
static void note_status(fja_app_t *app, uint32_t status)
{
    const uint32_t ev = status & FJA_APP_STICKY_STATUS;
    if (ev == 0u) {
        return; /* the common tick */
    }
    app->io.status_sticky |= ev;
    fja_app_telemetry_t *tel = &app->tel;
    tel->torque_clip_ticks += (ev & FJA_STATUS_TORQUE_CLIPPED) != 0u ? 1u : 0u;
    tel->tau_des_clip_ticks += (ev & FJA_STATUS_TAU_DES_CLIPPED) != 0u ? 1u : 0u;
    tel->imp_clip_ticks += (ev & FJA_STATUS_IMP_CLIPPED) != 0u ? 1u : 0u;
}

void fja_app_step(fja_app_t *app, fja_hal_t *hal)
{
    if (hal == NULL) {
        return;
    }
    if (app == NULL || app->cfg == NULL) {
        /* Programmer error: there is no controller to ask, so go safe. */
        (void)fja_hal_set_current(hal, 0.0f);
        fja_hal_set_fault_output(hal, true);
        return;
    }
    const fja_app_cfg_t *cfg = app->cfg;
    fja_app_telemetry_t *tel = &app->tel;
    tel->ticks++;
    app->sup.tripped_this_tick = false;

    /* The input edge: every HAL read of the tick. */
    tick_readings_t rd;
    const tick_inputs_t inp = read_inputs(app, hal, &rd);

    /* 0. Timing and the bus, before anything depends on them. */
    fja_app_sup_timing(app, inp.now_us);
    fja_app_sup_bus(app, inp.can_ok ? &rd.can : NULL);
    /* The sensing part's own fault, before the readings it may explain. */
    app->sup.sense_cause = 0u;
    if (inp.sense_fault) {
        fja_app_sup_sense(app, &rd.sense_fault);
    }
    if (inp.delay_known) {
        fja_app_sup_delay(app, rd.delay_ticks);
    }

    /* 1-2. Encoders. */
    const bool motor_ok = fja_enc_step(&app->motor, &rd.motor, cfg->stale_ticks);
    const bool joint_ok = fja_enc_step(&app->joint, &rd.joint, cfg->stale_ticks);
    const bool sensors_ok = motor_ok && joint_ok;
    if (!sensors_ok) {
        tel->sensor_bad_ticks++;
    }
    fja_app_sup_encoders(app, inp.readout_ok, motor_ok, joint_ok);
    /* A CLEAR_FAULT of an earlier tick, on this tick's checks. */
    fja_app_sup_pending_clear(app);

    /* 3. Commands: the frames read at the start, the watchdog. */
    fja_app_cmd_tick(app, app->io.rx, app->io.rx_count);
    /* After the commands: a CLEAR_FAULT in this tick does not hold while
     * another device sends this node's frames. */
    fja_app_sup_conflict(app);

    /* 4. Control, on the last good angles when a reading is bad. */
    const bool cal_tick = (tel->cal_state == FJA_CAL_RUNNING); /* no call when none runs */
    if (cal_tick) {
        fja_app_cal_before_ctrl(app, rd.joint.raw, sensors_ok); /* the run's set point, sample */
    }
    const fja_ctrl_in_t in = {
        /* the joint angle plus the deflection formed in whole counts, so
         * theta_m - theta_h carries no rounding of the angle (fja_defl.h) */
        .theta_m_rad = fja_defl_motor_angle(&app->defl, &app->motor, &app->joint),
        .theta_h_rad = fja_enc_angle_rad(&app->joint),
        .sensors_ok = sensors_ok,
    };
    /* The step writes its output straight into the telemetry (nothing reads
     * the last tick's there between here and the end of the step). */
    fja_ctrl_out_t *const out = &tel->ctrl;
    const uint32_t fault_before = fja_ctrl_fault(&app->ctrl);
    fja_ctrl_step(&app->ctrl, &in, out);
    fja_app_sup_ctrl(app, out, fault_before, app->cmd.structure);
    if (cal_tick) {
        fja_app_cal_after_ctrl(app, out);
    }
    note_status(app, out->status);

    /* 5. Outputs.  The controller already gives zero current on a fault;
     * enforcing it here keeps the safe state independent of it. */
    float current_a = out->current_a;
    if (out->fault != 0u || !isfinite(current_a)) {
        current_a = 0.0f;
    }
    bool fault_active = (out->fault != 0u);
    /* Identification: the generator's current replaces the controller's
     * (zero, DISABLED), unless a fault latched this tick or before, which
     * ends it with zero current now. */
    const bool ident_tick = fja_app_ident_running(app);
    if (ident_tick) {
        if (out->fault != 0u) {
            fja_app_end_ident(app, FJA_APP_IDENT_ABORTED);
        } else {
            current_a = fja_ident_step(&app->ident.gen);
            tel->ident_tick++;
        }
    }
    /* The output edge: the drive first, the frames last. */
    fault_active = write_drive(app, hal, current_a, fault_active, out);
    if (fault_active) {
        current_a = 0.0f; /* the drive is disabled: nothing was applied */
    }
    if (ident_tick) {
        if (fault_active) {
            fja_app_end_ident(app, FJA_APP_IDENT_ABORTED);
        } else if (fja_ident_done(&app->ident.gen)) {
            tel->ident_state = FJA_APP_IDENT_COMPLETED; /* this tick had the last sample */
        }
        /* The controller is DISABLED, so its step assumed a zero command for
         * its DOB.  Telling it the applied one keeps the observer on the real
         * plant input: its estimate stays meaningful during the run, and the
         * controller leaves identification with its DOB in the state of the
         * real plant.  Resetting the controller at the end would also do for
         * the DOB, but it would clear a latched fault (which must stay until
         * CLEAR_FAULT) and leave the estimate wrong during the whole run.
         * After the last IDENT tick the controller's own zero is both what
         * it assumes and what is written. */
        fja_ctrl_note_applied(&app->ctrl,
                              current_a * cfg->ctrl.gear_ratio * cfg->ctrl.torque_constant_nm_a);
    }

    tel->theta_m_rad = fja_enc_angle_rad(&app->motor); /* the encoder's own angle */
    tel->theta_h_rad = in.theta_h_rad;
    tel->motor_count = fja_enc_count(&app->motor);
    tel->joint_count = fja_enc_count(&app->joint);
    tel->sensors_ok = sensors_ok;
    tel->current_cmd_a = current_a;
    tel->ident_logged = ident_tick;
    tel->ident_current_a = ident_tick ? current_a : 0.0f;
    if (ident_tick) {
        queue_ident_log(app);
    }

    if (app->params.save_done) {
        app->params.save_done = false;
        const fja_can_param_value_t pv = {.index = FJA_CAN_PARAM_NO_INDEX,
                                          .op = FJA_CAN_PARAM_OP_SAVE,
                                          .result = (int8_t)app->params.save_result};
        fja_app_queue_param_value(app, &pv);
    }

    if (cfg->telemetry_div != 0u) {
        if (app->io.telemetry_countdown <= 1u) {
            app->io.telemetry_countdown = cfg->telemetry_div;
            app->io.status_slot = UINT32_MAX;
            queue_status(app);
        } else {
            app->io.telemetry_countdown--;
        }
    }
    bool state_now = app->io.state_due; /* a set point taken this tick (state_reply) */
    app->io.state_due = false;
    if (cfg->state_div != 0u) {
        if (app->io.state_countdown <= 1u) {
            app->io.state_countdown = cfg->state_div;
            state_now = true;
        } else {
            app->io.state_countdown--;
        }
    }
    if (state_now) {
        queue_state(app);
    }
    send_outbox(app, hal);
}
