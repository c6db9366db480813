/*
 * fja_app.c - the application step (see fja_app.h).
 */
#include "fja_app.h"

#include <math.h>
#include <stddef.h>
#include <string.h>

#include "fja_can_proto.h"
#include "fja_defaults.h"

#define PI_F        3.14159265358979f
#define MODULUS_MAX (UINT64_C(1) << 32) /* raw readings are uint32_t */

void fja_app_cfg_default(fja_app_cfg_t *cfg)
{
    if (cfg == NULL) {
        return;
    }
    memset(cfg, 0, sizeof *cfg);
    fja_ctrl_cfg_default(&cfg->ctrl);
    cfg->motor_enc = (fja_app_encoder_cfg_t){
        .modulus = MODULUS_MAX,      /* free-running 32-bit quadrature counter */
        .counts_per_rev = 409600.0f, /* 4096 per motor rev through 100:1 */
        .direction = 1,
        .zero_counts = 0,
    };
    cfg->joint_enc = (fja_app_encoder_cfg_t){
        .modulus = 16384u, /* 14-bit absolute */
        .counts_per_rev = 16384.0f,
        .direction = 1,
        .zero_counts = 0,
    };
    cfg->stale_ticks = 3u;
    cfg->can_node_id = 1u;
    cfg->telemetry_div = 10u;
    cfg->command_timeout_ticks = 0u;
}

/* ---- encoders --------------------------------------------------------------- */

static int check_encoder_cfg(const fja_app_encoder_cfg_t *e)
{
    if (e->modulus < 2u || e->modulus > MODULUS_MAX) {
        return FJA_ERR_RANGE;
    }
    if (!isfinite(e->counts_per_rev)) {
        return FJA_ERR_NONFINITE;
    }
    if (!(e->counts_per_rev > 0.0f)) {
        return FJA_ERR_RANGE;
    }
    if (e->direction != 1 && e->direction != -1) {
        return FJA_ERR_RANGE;
    }
    return FJA_OK;
}

static void encoder_init(fja_app_enc_t *s, const fja_app_encoder_cfg_t *e)
{
    memset(s, 0, sizeof *s);
    s->modulus = e->modulus;
    const int64_t m = (int64_t)e->modulus;
    s->zero = (uint64_t)((((int64_t)e->zero_counts % m) + m) % m);
    s->half_count_rad = (float)e->direction * PI_F / e->counts_per_rev;
}

/*
 * (a - b) modulo m, as the representative in [-(m/2), m - m/2 - 1]:
 * the shortest way round from b to a.  a, b < m.  No division, so it is
 * cheap on the target for any modulus.
 */
static int64_t wrap_delta(uint64_t a, uint64_t b, uint64_t m)
{
    const uint64_t d = (a >= b) ? a - b : a + m - b; /* in [0, m) */
    return (d >= m - m / 2u) ? (int64_t)d - (int64_t)m : (int64_t)d;
}

/* Middle of the count: (count + 1/2) 2 pi / cpr = (2 count + 1) pi / cpr. */
static float count_to_angle(const fja_app_enc_t *s)
{
    return (float)(2 * s->count + 1) * s->half_count_rad;
}

/*
 * Take one reading; returns true when it is good, which updates the count
 * and the angle.  A bad reading leaves the unwrapping state alone, so the
 * next good one continues from the last good raw value.
 */
static bool encoder_update(fja_app_enc_t *s, const fja_hal_encoder_t *r, uint16_t stale_ticks)
{
    if (!r->valid || (uint64_t)r->raw >= s->modulus) {
        return false;
    }
    if (!s->have_prev) {
        s->count = wrap_delta(r->raw, s->zero, s->modulus);
        s->have_prev = true;
        s->stale = 0u;
    } else {
        if (r->seq == s->seq_prev) {
            if (s->stale < UINT16_MAX) {
                s->stale++;
            }
            if (s->stale >= stale_ticks) {
                return false;
            }
        } else {
            s->stale = 0u;
        }
        s->count += wrap_delta(r->raw, s->raw_prev, s->modulus);
    }
    s->raw_prev = r->raw;
    s->seq_prev = r->seq;
    s->angle_rad = count_to_angle(s);
    return true;
}

/* ---- init and commands ---------------------------------------------------- */

int fja_app_init(fja_app_t *app, const fja_app_cfg_t *cfg)
{
    if (app == NULL || cfg == NULL) {
        return FJA_ERR_NULL;
    }
    int err = check_encoder_cfg(&cfg->motor_enc);
    if (err == FJA_OK) {
        err = check_encoder_cfg(&cfg->joint_enc);
    }
    if (err != FJA_OK) {
        return err;
    }
    if (cfg->can_node_id < 1u || cfg->can_node_id > FJA_CAN_NODE_MAX || cfg->stale_ticks < 1u) {
        return FJA_ERR_RANGE;
    }
    /* Initialise the controller aside, so that *app stays untouched if its
     * configuration is refused.  (Copying is safe: fja_ctrl_t points only at
     * its configuration, never into itself.) */
    fja_ctrl_t ctrl;
    err = fja_ctrl_init(&ctrl, &cfg->ctrl);
    if (err != FJA_OK) {
        return err;
    }
    memset(app, 0, sizeof *app);
    app->cfg = cfg;
    app->ctrl = ctrl;
    encoder_init(&app->motor, &cfg->motor_enc);
    encoder_init(&app->joint, &cfg->joint_enc);
    app->telemetry_countdown = cfg->telemetry_div;
    app->tel.last_reject_reason = FJA_CAN_OK;
    app->tel.ctrl.mode = FJA_MODE_DISABLED;
    return FJA_OK;
}

/* ---- identification -------------------------------------------------------- */

static bool ident_running(const fja_app_t *app)
{
    return app->tel.ident_state == FJA_APP_IDENT_RUNNING;
}

/* The generator's configuration for a START_IDENT: the command's fields,
 * zero meaning the default, with the controller's tick and current limit
 * (so fja_ident_init applies its 50 %-of-the-limit rule to this drive). */
static void ident_cfg_of(const fja_app_cfg_t *cfg, const fja_cmd_t *cmd, fja_ident_cfg_t *ic)
{
    *ic = (fja_ident_cfg_t){
        .kind = cmd->ident_kind,
        .period_s = cfg->ctrl.design.period_s,
        .current_limit_a = cfg->ctrl.current_max_a,
        .amplitude_a = cmd->ident_amplitude_a,
        .bias_a = cmd->ident_bias_a,
        .duration_s = cmd->ident_duration_s,
        .prbs_order =
            cmd->ident_prbs_order != 0u ? cmd->ident_prbs_order : (uint8_t)FJA_APP_IDENT_PRBS_ORDER,
        .prbs_hold_ticks = cmd->ident_prbs_hold_ticks != 0u
                               ? cmd->ident_prbs_hold_ticks
                               : (uint16_t)FJA_APP_IDENT_PRBS_HOLD_TICKS,
        .prbs_seed = cmd->ident_prbs_seed != 0u ? cmd->ident_prbs_seed : FJA_APP_IDENT_PRBS_SEED,
        .chirp_f0_hz = cmd->ident_chirp_f0_hz,
        .chirp_f1_hz = cmd->ident_chirp_f1_hz,
    };
    /* f1 = 0 is never valid (f1 > f0 >= 0): it selects the default band,
     * and only with f0 = 0 too, so that a half-given band is refused. */
    if (cmd->ident_chirp_f1_hz == 0.0f && cmd->ident_chirp_f0_hz == 0.0f) {
        ic->chirp_f0_hz = FJA_APP_IDENT_CHIRP_F0_HZ;
        ic->chirp_f1_hz = FJA_APP_IDENT_CHIRP_F1_HZ;
    }
}

static int start_ident(fja_app_t *app, const fja_cmd_t *cmd)
{
    if (fja_ctrl_mode(&app->ctrl) != FJA_MODE_DISABLED || fja_ctrl_fault(&app->ctrl) != 0u ||
        ident_running(app)) {
        return FJA_ERR_STATE;
    }
    /* Validate on copies: fja_ident_init leaves its instance alone on error,
     * but the configuration it would point at lives in *app. */
    fja_ident_cfg_t ic;
    ident_cfg_of(app->cfg, cmd, &ic);
    fja_ident_t probe;
    const int err = fja_ident_init(&probe, &ic);
    if (err != FJA_OK) {
        return err;
    }
    app->ident_cfg = ic;
    (void)fja_ident_init(&app->ident, &app->ident_cfg); /* same values: cannot fail */
    app->tel.ident_state = FJA_APP_IDENT_RUNNING;
    app->tel.ident_tick = 0u;
    app->tel.ident_length_ticks = fja_ident_length_ticks(&app->ident);
    return FJA_OK;
}

static void end_ident(fja_app_t *app, fja_app_ident_state_t how)
{
    if (ident_running(app)) {
        fja_ident_abort(&app->ident);
        app->tel.ident_state = how;
    }
}

static bool finite_imp(const fja_cmd_t *cmd)
{
    return isfinite(cmd->imp_setpoint_rad) && isfinite(cmd->imp_stiffness_nm_rad) &&
           isfinite(cmd->imp_damping_nms) && isfinite(cmd->imp_tau_offset_nm);
}

int fja_app_command(fja_app_t *app, const fja_cmd_t *cmd)
{
    if (app == NULL || cmd == NULL) {
        return FJA_ERR_NULL;
    }
    if (app->cfg == NULL) {
        return FJA_ERR_STATE;
    }
    /* Validate here as well as in the controller: the application promises
     * "state unchanged on error" whatever the controller does. */
    int err;
    fja_ctrl_setpoint_t sp = app->sp;
    switch (cmd->kind) {
    case FJA_CMD_SET_MODE:
        if ((unsigned)cmd->mode >= (unsigned)FJA_MODE_COUNT_) {
            return FJA_ERR_RANGE;
        }
        if (ident_running(app) && cmd->mode != FJA_MODE_DISABLED) {
            return FJA_ERR_STATE; /* stop the identification first */
        }
        err = fja_ctrl_set_mode(&app->ctrl, cmd->mode);
        if (err == FJA_OK && cmd->mode == FJA_MODE_DISABLED) {
            end_ident(app, FJA_APP_IDENT_STOPPED); /* the bus-wide stop stops it too */
        }
        break;
    case FJA_CMD_SET_TORQUE:
        if (!isfinite(cmd->tau_des_nm)) {
            return FJA_ERR_NONFINITE;
        }
        sp.tau_des_nm = cmd->tau_des_nm;
        err = fja_ctrl_set_setpoint(&app->ctrl, &sp);
        break;
    case FJA_CMD_SET_IMPEDANCE:
        if (!finite_imp(cmd)) {
            return FJA_ERR_NONFINITE;
        }
        if (cmd->imp_stiffness_nm_rad < 0.0f || cmd->imp_damping_nms < 0.0f) {
            return FJA_ERR_RANGE;
        }
        sp.imp_setpoint_rad = cmd->imp_setpoint_rad;
        sp.imp_stiffness_nm_rad = cmd->imp_stiffness_nm_rad;
        sp.imp_damping_nms = cmd->imp_damping_nms;
        sp.imp_tau_offset_nm = cmd->imp_tau_offset_nm;
        err = fja_ctrl_set_setpoint(&app->ctrl, &sp);
        break;
    case FJA_CMD_CLEAR_FAULT:
        err = fja_ctrl_clear_fault(&app->ctrl);
        break;
    case FJA_CMD_SET_STRUCTURE:
        if ((unsigned)cmd->structure >= (unsigned)FJA_STRUCT_COUNT_) {
            return FJA_ERR_RANGE;
        }
        err = fja_ctrl_set_structure(&app->ctrl, cmd->structure);
        break;
    case FJA_CMD_START_IDENT:
        err = start_ident(app, cmd);
        break;
    case FJA_CMD_STOP_IDENT:
        end_ident(app, FJA_APP_IDENT_STOPPED);
        err = FJA_OK;
        break;
    default:
        return FJA_ERR_RANGE;
    }
    if (err != FJA_OK) {
        return err;
    }
    if (cmd->kind == FJA_CMD_SET_TORQUE || cmd->kind == FJA_CMD_SET_IMPEDANCE) {
        app->sp = sp;
    }
    app->since_command = 0u;
    return FJA_OK;
}

const fja_app_telemetry_t *fja_app_telemetry(const fja_app_t *app)
{
    return (app == NULL) ? NULL : &app->tel;
}

/* ---- the tick --------------------------------------------------------------- */

static void send_frame(fja_app_t *app, fja_hal_t *hal, const fja_hal_can_frame_t *f)
{
    const int rc = fja_hal_can_send(hal, f);
    if (rc == FJA_HAL_ERR_FULL) {
        app->tel.can_tx_dropped++;
    } else if (rc != FJA_HAL_OK) {
        app->tel.can_tx_dropped++;
        app->tel.hal_errors++;
    }
}

static void reject_frame(fja_app_t *app, fja_hal_t *hal, const fja_hal_can_frame_t *f, int reason,
                         int app_err)
{
    app->tel.can_rx_rejected++;
    app->tel.last_reject_reason = reason;
    app->tel.last_reject_app_err = app_err;
    const fja_can_error_info_t e = {
        .reason = (int8_t)reason,
        .function = fja_can_function_of(f),
        .app_err = (int8_t)app_err,
        .reject_count = (uint8_t)(app->tel.can_rx_rejected & 0xFFu),
    };
    fja_hal_can_frame_t reply;
    if (fja_can_encode_error(app->cfg->can_node_id, &e, &reply) == FJA_CAN_OK) {
        send_frame(app, hal, &reply);
    }
}

static void handle_frame(fja_app_t *app, fja_hal_t *hal, const fja_hal_can_frame_t *f)
{
    fja_cmd_t cmd;
    const int rc = fja_can_decode_cmd(f, app->cfg->can_node_id, &cmd);
    if (rc == FJA_CAN_ERR_NODE) {
        app->tel.can_rx_ignored++;
        return;
    }
    if (rc != FJA_CAN_OK) {
        reject_frame(app, hal, f, rc, FJA_OK);
        return;
    }
    const int err = fja_app_command(app, &cmd);
    if (err != FJA_OK) {
        reject_frame(app, hal, f, FJA_CAN_ERR_REJECTED, err);
        return;
    }
    app->tel.can_rx_ok++;
}

static void receive_frames(fja_app_t *app, fja_hal_t *hal)
{
    for (uint32_t n = 0; n < FJA_APP_MAX_RX_PER_TICK; ++n) {
        fja_hal_can_frame_t f;
        const int rc = fja_hal_can_receive(hal, &f);
        if (rc == FJA_HAL_ERR_EMPTY) {
            break;
        }
        if (rc != FJA_HAL_OK) {
            app->tel.hal_errors++;
            break;
        }
        handle_frame(app, hal, &f);
    }
}

static void send_status(fja_app_t *app, fja_hal_t *hal)
{
    const fja_ctrl_out_t *o = &app->tel.ctrl;
    const fja_can_status_t st = {
        .mode = o->mode,
        .status = (uint8_t)((o->status & 0x7Fu) | (ident_running(app) ? FJA_CAN_STATUS_IDENT : 0u)),
        .fault = (uint8_t)(o->fault & 0xFFu),
        .counter = app->telemetry_counter,
        .tau_a_nm = o->tau_a_nm,
        .tau_des_nm = o->tau_des_nm,
    };
    app->telemetry_counter++;
    fja_hal_can_frame_t f;
    if (fja_can_encode_status(app->cfg->can_node_id, &st, &f) == FJA_CAN_OK) {
        send_frame(app, hal, &f);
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
    return u <= (uint16_t)INT16_MAX ? (int16_t)u : (int16_t)((int32_t)u - 65536);
}

static void send_ident_log(fja_app_t *app, fja_hal_t *hal)
{
    const fja_can_ident_log_t lg = {
        .motor_count = low32(app->tel.motor_count),
        .joint_count = low16(app->tel.joint_count),
        .current_a = app->tel.ident_current_a,
    };
    fja_hal_can_frame_t f;
    if (fja_can_encode_ident_log(app->cfg->can_node_id, &lg, &f) == FJA_CAN_OK) {
        send_frame(app, hal, &f);
    }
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

    /* 1-2. Encoders.  A failed readout marks both readings invalid (HAL
     * contract); force it here too rather than trust the backend. */
    fja_hal_encoder_t rm;
    fja_hal_encoder_t rj;
    memset(&rm, 0, sizeof rm);
    memset(&rj, 0, sizeof rj);
    if (fja_hal_read_encoders(hal, &rm, &rj) != FJA_HAL_OK) {
        tel->hal_errors++;
        rm.valid = false;
        rj.valid = false;
    }
    const bool motor_ok = encoder_update(&app->motor, &rm, cfg->stale_ticks);
    const bool joint_ok = encoder_update(&app->joint, &rj, cfg->stale_ticks);
    const bool sensors_ok = motor_ok && joint_ok;
    if (!sensors_ok) {
        tel->sensor_bad_ticks++;
        fja_ctrl_raise_fault(&app->ctrl, FJA_FAULT_SENSOR);
    }

    /* 3. Commands.  The timeout counts first, so a command taken this tick
     * restarts it at zero. */
    if (app->since_command < UINT32_MAX) {
        app->since_command++;
    }
    receive_frames(app, hal);
    /* The mode of the last tick's output: one tick late, which a timeout of
     * many ticks does not notice, and it leaves the controller opaque. */
    if (cfg->command_timeout_ticks != 0u && app->since_command >= cfg->command_timeout_ticks &&
        (tel->ctrl.mode != FJA_MODE_DISABLED || ident_running(app))) {
        fja_ctrl_raise_fault(&app->ctrl, FJA_FAULT_EXTERNAL);
    }

    /* 4. Control, on the last good angles when a reading is bad. */
    const fja_ctrl_in_t in = {
        .theta_m_rad = app->motor.angle_rad,
        .theta_h_rad = app->joint.angle_rad,
        .sensors_ok = sensors_ok,
    };
    fja_ctrl_out_t out;
    fja_ctrl_step(&app->ctrl, &in, &out);

    /* 5. Outputs.  The controller already gives zero current on a fault;
     * enforcing it here keeps the safe state independent of it. */
    float current_a = out.current_a;
    if (out.fault != 0u || !isfinite(current_a)) {
        current_a = 0.0f;
    }
    bool fault_active = (out.fault != 0u);
    /* Identification: the generator's current replaces the controller's
     * (zero, DISABLED), unless a fault latched this tick or before, which
     * ends it with zero current now. */
    const bool ident_tick = ident_running(app);
    if (ident_tick) {
        if (out.fault != 0u) {
            end_ident(app, FJA_APP_IDENT_ABORTED);
        } else {
            current_a = fja_ident_step(&app->ident);
            tel->ident_tick++;
        }
    }
    if (fja_hal_set_current(hal, current_a) != FJA_HAL_OK) {
        tel->hal_errors++;
        /* The power stage may not follow the command: latch, and disable it
         * now rather than at the next tick. */
        fja_ctrl_raise_fault(&app->ctrl, FJA_FAULT_EXTERNAL);
        out.fault |= FJA_FAULT_EXTERNAL;
        out.status |= FJA_STATUS_FAULTED;
        fault_active = true;
    }
    fja_hal_set_fault_output(hal, fault_active);
    if (fault_active) {
        current_a = 0.0f; /* the drive is disabled: nothing was applied */
    }
    if (ident_tick) {
        if (fault_active) {
            end_ident(app, FJA_APP_IDENT_ABORTED);
        } else if (fja_ident_done(&app->ident)) {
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

    tel->ctrl = out;
    tel->theta_m_rad = in.theta_m_rad;
    tel->theta_h_rad = in.theta_h_rad;
    tel->motor_count = app->motor.count;
    tel->joint_count = app->joint.count;
    tel->sensors_ok = sensors_ok;
    tel->current_cmd_a = current_a;
    tel->ident_logged = ident_tick;
    tel->ident_current_a = ident_tick ? current_a : 0.0f;
    if (ident_tick) {
        send_ident_log(app, hal);
    }

    if (cfg->telemetry_div != 0u) {
        if (app->telemetry_countdown <= 1u) {
            app->telemetry_countdown = cfg->telemetry_div;
            send_status(app, hal);
        } else {
            app->telemetry_countdown--;
        }
    }
}
