// SPDX-License-Identifier: Apache-2.0
/*
 * fja_app_sup.c - the application's supervision (see fja_app.h,
 * "Supervision"): the fault latch with its codes, counters and FAULT
 * events, the deadline check, the bus state, the measured transport delay
 * against the declared one, the encoder faults and the
 * plausibility of the two encoders, and the checks on the controller's
 * output (its own faults, the DOB bound, a non-finite command).
 * It owns app->sup and the supervision fields of app->tel, raises faults
 * in the controller, and queues FAULT frames; it never calls the HAL.
 */
#include <math.h>
#include <stddef.h>

#include "fja_app.h"
#include "fja_app_internal.h"
#include "fja_can_proto.h"

void fja_app_trip(fja_app_t *app, fja_fault_t code, float value)
{
    fja_app_telemetry_t *tel = &app->tel;
    app->sup.tripped_this_tick = true; /* latched already or not: a pending clear waits */
    if (code == FJA_FAULT_DOB && !app->sup.dob_jam) {
        app->sup.dob_jam = true;
        app->sup.dob_jam_count = fja_enc_count(&app->motor);
    }
    fja_ctrl_raise_fault(&app->ctrl, fja_fault_bit(code)); /* the table's bit */
    const uint32_t bit = 1u << (uint32_t)code;
    if ((tel->fault_causes & bit) != 0u) {
        return; /* latched already: one event per latching */
    }
    tel->fault_causes |= bit;
    tel->fault_count[code]++;
    if (tel->fault_code == FJA_FAULT_NONE) {
        tel->fault_code = code;
        tel->fault_tick = tel->ticks;
        tel->fault_value = value;
    }
    fja_app_io_t *io = &app->io;
    if (io->fault_count >= FJA_APP_FAULT_QUEUE) {
        tel->fault_lost++; /* the older events stay */
        return;
    }
    io->faults[(io->fault_head + io->fault_count) % FJA_APP_FAULT_QUEUE] =
        (fja_app_fault_event_t){.code = (uint8_t)code, .tick = tel->ticks, .value = value};
    io->fault_count++;
}

void fja_app_sup_clear(fja_app_t *app)
{
    app->sup.dob_jam = false;
    app->sup.model = (uint8_t)FJA_SENSOR_MON_OK;
    app->tel.fault_causes = 0u;
    app->tel.fault_code = FJA_FAULT_NONE;
    app->tel.fault_tick = 0u;
    app->tel.fault_value = 0.0f;
}

static uint32_t popcount32(uint32_t v)
{
    v = v - ((v >> 1) & 0x55555555u);
    v = (v & 0x33333333u) + ((v >> 2) & 0x33333333u);
    v = (v + (v >> 4)) & 0x0F0F0F0Fu;
    return (v * 0x01010101u) >> 24;
}

void fja_app_sup_init(fja_app_sup_t *sup, uint32_t period_us)
{
    sup->period_us = period_us;
}

void fja_app_sup_skip_interval(fja_app_sup_t *sup)
{
    sup->have_time = false;
}

void fja_app_sup_timing(fja_app_t *app, uint64_t now_us)
{
    fja_app_sup_t *sup = &app->sup;
    if (sup->have_time && now_us < sup->prev_time_us) {
        /* A monotonic clock never goes back: the clock, not the tick, is
         * at fault, and no interval of it can be trusted. */
        const uint64_t back_us = sup->prev_time_us - now_us;
        /* through 32 bits: the core converts those to float in hardware */
        const float v =
            back_us > (uint64_t)INT32_MAX ? (float)INT32_MIN : -(float)(uint32_t)back_us;
        app->tel.deadline_misses++;
        sup->miss_history = (sup->miss_history << 1) | 1u;
        fja_app_trip(app, FJA_FAULT_CLOCK_BACK, v);
    } else if (sup->have_time) {
        const uint64_t dt_us = now_us - sup->prev_time_us;
        /* In 32 bits while the interval is below 2^31 us (period_us <= 1e6,
         * so 2 dt and 3 p fit); a longer one is late in any case. */
        bool miss = true;
        uint32_t dt32 = UINT32_MAX;
        if ((dt_us >> 31) == 0u) {
            const uint32_t p = sup->period_us;
            dt32 = (uint32_t)dt_us;
            miss = (2u * dt32 > 3u * p) || (2u * dt32 < p);
        } else if (dt_us <= UINT32_MAX) {
            dt32 = (uint32_t)dt_us;
        }
        app->tel.last_interval_us = dt32;
        sup->miss_history = (sup->miss_history << 1) | (miss ? 1u : 0u);
        if (miss) {
            app->tel.deadline_misses++;
        }
        const uint8_t limit = app->cfg->deadline_miss_limit;
        /* One interval that swallowed `limit` whole ticks is more than the
         * deadline check lets pass in its window: a jump of the clock (or
         * a stall), a fault on this tick. */
        if (limit != 0u && dt_us >= (uint64_t)(limit + 1u) * sup->period_us) {
            fja_app_trip(app, FJA_FAULT_CLOCK_JUMP,
                         (float)(dt_us > UINT32_MAX ? UINT32_MAX : (uint32_t)dt_us));
        }
        /* popcount >= limit >= 1 needs a bit set: most ticks skip the count */
        if (limit != 0u && sup->miss_history != 0u && popcount32(sup->miss_history) >= limit) {
            fja_app_trip(app, FJA_FAULT_DEADLINE, (float)app->tel.last_interval_us);
        }
    }
    sup->prev_time_us = now_us;
    sup->have_time = true;
}

void fja_app_node_conflict(fja_app_t *app, uint32_t id)
{
    if (app != NULL) {
        app->sup.conflict_seen = true;
        app->sup.conflict_id = id;
    }
}

void fja_app_sup_conflict(fja_app_t *app)
{
    if (app->sup.conflict_seen) {
        app->sup.conflict_seen = false;
        fja_app_trip(app, FJA_FAULT_NODE_CONFLICT, (float)app->sup.conflict_id);
    }
}

void fja_app_sup_bus(fja_app_t *app, const fja_hal_can_status_t *st)
{
    app->sup.bus_state = (uint8_t)(st != NULL ? st->state : FJA_HAL_CAN_ERROR_ACTIVE);
    if (st == NULL) {
        return; /* no state to judge; the watchdog covers a port that hears nothing */
    }
    app->tel.can_rx_dropped = st->rx_overruns;
    /* Error-warning and error-passive: the bus is degraded but this node
     * still takes part; a warning, held until a STATUS frame has shown it. */
    app->sup.bus_errors =
        st->state == FJA_HAL_CAN_ERROR_WARNING || st->state == FJA_HAL_CAN_ERROR_PASSIVE;
    if (app->sup.bus_errors) {
        app->tel.warnings |= FJA_APP_WARN_BUS_ERRORS;
    }
    if (st->state == FJA_HAL_CAN_BUS_OFF || st->state == FJA_HAL_CAN_STOPPED) {
        fja_app_trip(app, FJA_FAULT_BUS_OFF, (float)st->tx_errors);
    }
}

void fja_app_sup_sense(fja_app_t *app, const fja_hal_sense_fault_t *fault)
{
    if (fault->cause > (uint8_t)FJA_FAULT_NONE && fault->cause < (uint8_t)FJA_FAULT_COUNT_) {
        app->sup.sense_cause = fault->cause;
        fja_app_trip(app, (fja_fault_t)fault->cause, fault->value);
    } else {
        /* not a cause of the table: the part is wrong, its readings too */
        app->sup.sense_cause = (uint8_t)FJA_FAULT_SENSOR;
        fja_app_trip(app, FJA_FAULT_SENSOR, (float)fault->cause);
    }
}

void fja_app_sup_delay(fja_app_t *app, uint8_t measured_ticks)
{
    fja_app_sup_t *sup = &app->sup;
    app->tel.delay_measured_ticks = measured_ticks;
    sup->delay_mismatch = measured_ticks != app->cfg->ctrl.design.delay_ticks;
    if (!sup->delay_mismatch) {
        sup->delay_run = 0u;
        return;
    }
    if (sup->delay_run < FJA_APP_DELAY_MISMATCH_TICKS) {
        sup->delay_run++;
    }
    if (sup->delay_run >= FJA_APP_DELAY_MISMATCH_TICKS) {
        fja_app_trip(app, FJA_FAULT_DELAY_MISMATCH, (float)measured_ticks);
    }
}

/* rad per tick of one count of an encoder (signed like the angle). */
static float rad_per_count(const fja_enc_t *e)
{
    return 2.0f * e->half_count_rad;
}

void fja_app_sup_encoders(fja_app_t *app, bool readout_ok, bool motor_ok, bool joint_ok)
{
    const fja_app_cfg_t *cfg = app->cfg;
    fja_app_sup_t *sup = &app->sup;
    sup->motor_ok = motor_ok;
    sup->joint_ok = joint_ok;
    if (!motor_ok) {
        fja_app_trip(app, FJA_FAULT_ENC_MOTOR,
                     readout_ok ? (float)fja_enc_bad_reason(&app->motor) : 4.0f);
    }
    if (!joint_ok) {
        fja_app_trip(app, FJA_FAULT_ENC_JOINT,
                     readout_ok ? (float)fja_enc_bad_reason(&app->joint) : 4.0f);
    }
    /* A value that stands while seq moves: a part with noise does not. */
    const uint16_t m_same = fja_enc_same_readings(&app->motor);
    const uint16_t j_same = fja_enc_same_readings(&app->joint);
    sup->motor_stuck = cfg->motor_stuck_readings != 0u && m_same >= cfg->motor_stuck_readings;
    sup->joint_stuck = cfg->joint_stuck_readings != 0u && j_same >= cfg->joint_stuck_readings;
    if (m_same > app->tel.peak_motor_repeats) {
        app->tel.peak_motor_repeats = m_same;
    }
    if (j_same > app->tel.peak_joint_repeats) {
        app->tel.peak_joint_repeats = j_same;
    }
    if (sup->motor_stuck) {
        fja_app_trip(app, FJA_FAULT_MOTOR_STUCK, (float)m_same);
    }
    if (sup->joint_stuck) {
        fja_app_trip(app, FJA_FAULT_JOINT_STUCK, (float)j_same);
    }
    if (sup->ticks_since_good < UINT32_MAX) {
        sup->ticks_since_good++;
    }
    if (!(motor_ok && joint_ok)) {
        sup->dob_settle = 0u;
        return;
    }
    if (sup->dob_settle < FJA_APP_DOB_SETTLE_TICKS) {
        sup->dob_settle++;
    }
    const int64_t m = fja_enc_count(&app->motor);
    const int64_t j = fja_enc_count(&app->joint);
    /* A reading the model found frozen that moves again is alive. */
    if ((sup->model == (uint8_t)FJA_SENSOR_MON_JOINT_FROZEN && j != sup->model_j_count) ||
        (sup->model == (uint8_t)FJA_SENSOR_MON_MOTOR_FROZEN && m != sup->model_m_count)) {
        sup->model = (uint8_t)FJA_SENSOR_MON_DISAGREE;
    }
    if (sup->have_prev_counts) {
        /* Over n ticks since the last tick with both readings good, the
         * joint moves at most joint_speed_max n T, plus one count of
         * quantisation; the deflection changes at most by what both
         * encoders may move (the motor bounded by the controller's
         * velocity limit). */
        const float t_s = (float)sup->ticks_since_good * cfg->ctrl.design.period_s;
        const float qj = fabsf(rad_per_count(&app->joint));
        const float qm = fabsf(rad_per_count(&app->motor));
        const float dj =
            fja_enc_count_to_float(j - sup->prev_joint_count) * rad_per_count(&app->joint);
        const float dm =
            fja_enc_count_to_float(m - sup->prev_motor_count) * rad_per_count(&app->motor);
        const float ddefl = dm - dj;
        const float j_rate = fabsf(dj) / t_s;
        sup->motor_rate_rad_s = dm / t_s;
        const float d_rate = fabsf(ddefl) / t_s;
        if (j_rate > app->tel.peak_joint_rate_rad_s) {
            app->tel.peak_joint_rate_rad_s = j_rate;
        }
        if (d_rate > app->tel.peak_deflection_rate_rad_s) {
            app->tel.peak_deflection_rate_rad_s = d_rate;
        }
        if (fabsf(dj) > cfg->joint_speed_max_rad_s * t_s + qj) {
            fja_app_trip(app, FJA_FAULT_JOINT_JUMP, j_rate);
        }
        if (fabsf(ddefl) >
            (cfg->joint_speed_max_rad_s + cfg->ctrl.velocity_max_rad_s) * t_s + qj + qm) {
            fja_app_trip(app, FJA_FAULT_DEFLECTION_RATE, d_rate);
        }
    }
    sup->prev_motor_count = m;
    sup->prev_joint_count = j;
    sup->ticks_since_good = 0u;
    sup->have_prev_counts = true;
}

static const fja_fault_t model_cause[] = {FJA_FAULT_NONE, FJA_FAULT_JOINT_FROZEN,
                                          FJA_FAULT_MOTOR_FROZEN, FJA_FAULT_ENC_DISAGREE};

/* The encoders against the model (fja_sensor_mon.h): while current may
 * flow and nothing is latched, once the DOB has tracked good readings for
 * FJA_APP_DOB_SETTLE_TICKS (its estimate holds in every structure: it is
 * formed from the applied command). */
static void sup_sensor_mon(fja_app_t *app, const fja_ctrl_out_t *out)
{
    const fja_app_cfg_t *cfg = app->cfg;
    const bool current_flows = out->mode != FJA_MODE_DISABLED || fja_app_ident_running(app);
    const fja_sensor_mon_in_t in = {
        .dob_nm = out->dob_nm,
        .theta_h_rad = fja_enc_angle_rad(&app->joint),
        .tau_meas_nm = out->tau_a_nm,
        /* the current written last tick (0 when it was faulted) */
        .u_prev_nm = app->tel.current_cmd_a * cfg->ctrl.gear_ratio * cfg->ctrl.torque_constant_nm_a,
        .motor_count = fja_enc_count(&app->motor),
        .joint_count = fja_enc_count(&app->joint),
        .armed =
            current_flows && out->fault == 0u && app->sup.dob_settle >= FJA_APP_DOB_SETTLE_TICKS,
    };
    float value = 0.0f;
    const fja_sensor_mon_verdict_t v = fja_sensor_mon_step(&app->sup.mon, &in, &value);
    if (v != FJA_SENSOR_MON_OK) {
        fja_app_trip(app, model_cause[v], value);
        /* armed only while nothing is latched: once per latching */
        app->sup.model = (uint8_t)v;
        app->sup.model_m_count = in.motor_count;
        app->sup.model_j_count = in.joint_count;
    }
}

/* The loop against oscillation (fja_osc_mon.h): in an active mode while
 * nothing is latched (identification drives the current open loop). */
static void sup_osc_mon(fja_app_t *app, const fja_ctrl_out_t *out)
{
    const fja_osc_mon_in_t in = {
        .armed = out->mode != FJA_MODE_DISABLED && out->fault == 0u,
        .at_limit = (out->status & FJA_STATUS_TORQUE_CLIPPED) != 0u,
        .tau_m_nm = out->tau_m_nm,
        .tau_des_nm = out->tau_des_nm,
    };
    float half_period = 0.0f;
    if (fja_osc_mon_step(&app->sup.osc, &in, &half_period)) {
        fja_app_trip(app, FJA_FAULT_OSCILLATION, half_period);
    }
}

void fja_app_sup_ctrl(fja_app_t *app, fja_ctrl_out_t *out, uint32_t fault_before,
                      fja_structure_t structure)
{
    const fja_app_cfg_t *cfg = app->cfg;
    const uint32_t fresh = out->fault & ~fault_before;
    if ((fresh & FJA_FAULT_BIT_DEFLECTION) != 0u) {
        fja_app_trip(app, FJA_FAULT_DEFLECTION, out->tau_a_nm / cfg->ctrl.design.stiffness_nm_rad);
    }
    if ((fresh & FJA_FAULT_BIT_VELOCITY) != 0u) {
        fja_app_trip(app, FJA_FAULT_VELOCITY, app->sup.motor_rate_rad_s);
    }
    if ((fresh & FJA_FAULT_BIT_SENSOR) != 0u) {
        fja_app_trip(app, FJA_FAULT_SENSOR, 0.0f);
    }
    if (out->fault == 0u && !isfinite(out->current_a)) {
        fja_app_trip(app, FJA_FAULT_SENSOR, 0.0f);
    }
    /* The DOB's equivalent disturbance d = P_n^-1 theta_m - u holds the
     * spring's pull towards the joint, k theta_h (P_n springs the motor to
     * zero), besides friction, load and model error: the bound applies to
     * the rest.  It acts on the current only in an active mode with the
     * full structure, and only once the observer has tracked good readings
     * for FJA_APP_DOB_SETTLE_TICKS (its start-up transient is no fault). */
    /* before the DOB bound: a ringing loop also drives the DOB's residual */
    sup_osc_mon(app, out);
    const float dob_rest =
        fabsf(out->dob_nm - cfg->ctrl.design.stiffness_nm_rad * fja_enc_angle_rad(&app->joint));
    const bool dob_acts = out->mode != FJA_MODE_DISABLED && structure == FJA_STRUCT_FULL &&
                          app->sup.dob_settle >= FJA_APP_DOB_SETTLE_TICKS;
    if (dob_acts && isfinite(dob_rest) && dob_rest > app->tel.peak_dob_nm) {
        app->tel.peak_dob_nm = dob_rest;
    }
    if (dob_acts && !(dob_rest <= cfg->dob_max_nm)) {
        fja_app_trip(app, FJA_FAULT_DOB, dob_rest);
    }
    sup_sensor_mon(app, out);
    /* A cause latched after the controller's step: the output of this
     * tick is already the safe one. */
    const uint32_t now = fja_ctrl_fault(&app->ctrl);
    if (now != out->fault) {
        out->fault = now;
        out->status |= FJA_STATUS_FAULTED;
    }
}

/* A motor that has not moved by more than this many counts since the DOB
 * latched is still held: the spring pulls on it with the current gone. */
#define FJA_APP_JAM_STILL_COUNTS 2

fja_fault_t fja_app_sup_persisting(const fja_app_t *app)
{
    const fja_app_sup_t *sup = &app->sup;
    if (sup->bus_state == FJA_HAL_CAN_BUS_OFF || sup->bus_state == FJA_HAL_CAN_STOPPED ||
        sup->bus_state == FJA_HAL_CAN_ERROR_PASSIVE) {
        return FJA_FAULT_BUS_OFF;
    }
    if (sup->conflict_seen) {
        return FJA_FAULT_NODE_CONFLICT;
    }
    if (app->cfg->deadline_miss_limit != 0u && sup->miss_history != 0u) {
        return FJA_FAULT_DEADLINE; /* a miss within the last 32 intervals */
    }
    if (sup->sense_cause != 0u) {
        return (fja_fault_t)sup->sense_cause;
    }
    if (sup->delay_mismatch) {
        return FJA_FAULT_DELAY_MISMATCH;
    }
    if (!sup->motor_ok) {
        return FJA_FAULT_ENC_MOTOR;
    }
    if (!sup->joint_ok) {
        return FJA_FAULT_ENC_JOINT;
    }
    /* The model's cause: the reading it found frozen still at its value of
     * the latch; then (and for ENC_DISAGREE) the spring torque measured
     * with no current beyond the disagreement bound: a free motor's
     * friction holds far less. */
    if (sup->model != (uint8_t)FJA_SENSOR_MON_OK &&
        (sup->model != (uint8_t)FJA_SENSOR_MON_DISAGREE ||
         !(fabsf(app->tel.ctrl.tau_a_nm) <= app->cfg->sensor_mon.disagree_nm))) {
        return model_cause[sup->model];
    }
    if (sup->motor_stuck) {
        return FJA_FAULT_MOTOR_STUCK;
    }
    if (sup->joint_stuck) {
        return FJA_FAULT_JOINT_STUCK;
    }
    if (sup->dob_jam) {
        const int64_t moved = fja_enc_count(&app->motor) - sup->dob_jam_count;
        if (moved <= FJA_APP_JAM_STILL_COUNTS && moved >= -FJA_APP_JAM_STILL_COUNTS) {
            return FJA_FAULT_DOB;
        }
    }
    if (app->params.save_pending) {
        return FJA_FAULT_PARAMS;
    }
    return FJA_FAULT_NONE;
}

void fja_app_sup_pending_clear(fja_app_t *app)
{
    fja_app_sup_t *sup = &app->sup;
    if (!sup->clear_pending) {
        return;
    }
    sup->clear_pending = false;
    /* The checks of this tick ran on its fresh inputs: nothing tripped,
     * nothing persists. */
    if (!sup->tripped_this_tick && fja_app_sup_persisting(app) == FJA_FAULT_NONE) {
        (void)fja_ctrl_clear_fault(&app->ctrl);
        fja_app_sup_clear(app);
    }
}
