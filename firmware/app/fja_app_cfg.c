// SPDX-License-Identifier: Apache-2.0
/*
 * fja_app_cfg.c - the application's configuration and init (see fja_app.h):
 * the defaults, a joint class's design, the checks, and fja_app_init.
 *
 * None of it runs in the control tick but on a command that replaces the
 * configuration (PARAM default) or a parameter save's check; so on the MCU
 * it is built for size with the other boot code (firmware/CMakeLists.txt).
 */
#include "fja_app.h"

#include <math.h>
#include <stddef.h>
#include <string.h>

#include "fja_app_internal.h"
#include "fja_can_proto.h"
#include "fja_compiler.h"
#include "fja_defaults.h"
#include "fja_math.h"

void fja_app_cfg_default(fja_app_cfg_t *cfg)
{
    if (cfg == NULL) {
        return;
    }
    memset(cfg, 0, sizeof *cfg);
    /* the class it names carries its design: the grounded bench's, for the
     * 14-bit joint encoder below (what fja_app_cfg_set_class mounts); in
     * place, since PARAM_RESTORE runs this in the tick */
    (void)fja_ctrl_cfg_default_class(&cfg->ctrl, (unsigned)FJA_JOINT_GROUNDED); /* a valid class */
    cfg->motor_enc = (fja_enc_cfg_t){
        .modulus = FJA_ENC_MODULUS_MAX, /* free-running 32-bit quadrature counter */
        .counts_per_rev = 409600.0f,    /* 4096 per motor rev through 100:1 */
        .direction = 1,
        .zero_counts = 0,
    };
    cfg->joint_enc = (fja_enc_cfg_t){
        .modulus = 16384u, /* 14-bit absolute */
        .counts_per_rev = 16384.0f,
        .direction = 1,
        .zero_counts = 0,
    };
    cfg->stale_ticks = 3u;
    /* the stuck-value checks off: the simulated encoders have no noise
     * (the board turns the joint's on, fja_board_params.c) */
    cfg->motor_stuck_readings = 0u;
    cfg->joint_stuck_readings = 0u;
    cfg->can_node_id = 1u;
    cfg->telemetry_div = 10u;
    cfg->command_timeout_ticks = 100u;
    cfg->joint_speed_max_rad_s = 30.0f;
    cfg->dob_max_nm = 35.0f;
    cfg->deadline_miss_limit = 3u;
    cfg->arm_window_ticks = 2000u;
    cfg->joint_grounded = false;
    cfg->state_div = 0u;
    cfg->state_reply = false;
    /* The encoders against the model: docs/safety.md says how each bound was chosen. */
    cfg->sensor_mon = (fja_sensor_mon_cfg_t){
        .joint_frozen_nm = 5.0f,
        .motor_frozen_nm = 12.0f,
        .motor_frozen_ticks = 5u,
        .disagree_nm = 30.0f,
        .disagree_rel = 0.3f,
        .disagree_hz = 1.0f,
        .activity_rel = 1.5f,
    };
    /* A loop ringing against the current limit: docs/safety.md, "Oscillation". */
    cfg->osc_mon = (fja_osc_mon_cfg_t){
        .episodes = 4u,
        .half_period_max_ticks = 30u,
        .ref_band_nm = 0.5f,
    };
    cfg->joint_class = (uint8_t)FJA_JOINT_GROUNDED;
}

int fja_app_cfg_set_class(fja_app_cfg_t *cfg, unsigned joint_class)
{
    if (cfg == NULL) {
        return FJA_ERR_NULL;
    }
    /* A fine joint encoder's steps are smaller: its classes have designs of
     * their own (docs/controller.md, "A design per joint"). */
    fja_ctrl_cfg_t ctrl;
    const int err = cfg->joint_enc.counts_per_rev >= FJA_JOINT_CLASS_FINE_COUNTS
                        ? fja_ctrl_cfg_default_class_fine(&ctrl, joint_class)
                        : fja_ctrl_cfg_default_class(&ctrl, joint_class);
    if (err != FJA_OK) {
        return err;
    }
    cfg->ctrl.design = ctrl.design;
    cfg->joint_class = (uint8_t)joint_class;
    return FJA_OK;
}

/* ---- init ------------------------------------------------------------------ */

/* Every check of fja_app_init but the controller's (fja_ctrl_init). */
static int check_app_fields(const fja_app_cfg_t *cfg)
{
    int err = fja_enc_check_cfg(&cfg->motor_enc);
    if (err == FJA_OK) {
        err = fja_enc_check_cfg(&cfg->joint_enc);
    }
    if (err != FJA_OK) {
        return err;
    }
    if (cfg->can_node_id < 1u || cfg->can_node_id > FJA_CAN_NODE_MAX || cfg->stale_ticks < 1u ||
        cfg->deadline_miss_limit > 32u || cfg->arm_window_ticks < 1u ||
        cfg->motor_stuck_readings > FJA_APP_STUCK_MAX_READINGS ||
        cfg->joint_stuck_readings > FJA_APP_STUCK_MAX_READINGS ||
        cfg->joint_class >= (uint8_t)FJA_JOINT_CLASS_COUNT) {
        return FJA_ERR_RANGE;
    }
    err = fja_app_check_joint_cal(cfg);
    if (err != FJA_OK) {
        return err;
    }
    if (!isfinite(cfg->joint_speed_max_rad_s) || !isfinite(cfg->dob_max_nm)) {
        return FJA_ERR_NONFINITE;
    }
    if (!(cfg->joint_speed_max_rad_s > 0.0f) || !(cfg->dob_max_nm > 0.0f)) {
        return FJA_ERR_RANGE;
    }
    const float period_us = cfg->ctrl.design.period_s * 1.0e6f;
    if (!(period_us >= 1.0f && period_us <= 1.0e6f)) {
        return isfinite(period_us) ? FJA_ERR_RANGE : FJA_ERR_NONFINITE;
    }
    err = fja_sensor_mon_check_cfg(&cfg->sensor_mon, cfg->ctrl.design.period_s);
    if (err != FJA_OK) {
        return err;
    }
    return fja_osc_mon_check_cfg(&cfg->osc_mon);
}

int fja_app_check_cfg(const fja_app_cfg_t *cfg)
{
    if (cfg == NULL) {
        return FJA_ERR_NULL;
    }
    const int err = check_app_fields(cfg);
    if (err != FJA_OK) {
        return err;
    }
    return fja_ctrl_check_cfg(&cfg->ctrl); /* no trial instance on the stack */
}

FJA_NOINLINE int fja_app_init(fja_app_t *app, const fja_app_cfg_t *cfg)
{
    if (app == NULL || cfg == NULL) {
        return FJA_ERR_NULL;
    }
    int err = check_app_fields(cfg);
    if (err != FJA_OK) {
        return err;
    }
    const float period_us = cfg->ctrl.design.period_s * 1.0e6f;
    /* The controller's checks before anything is written, so that *app
     * stays untouched if its configuration is refused (and no trial
     * instance takes the stack). */
    err = fja_ctrl_check_cfg(&cfg->ctrl);
    if (err != FJA_OK) {
        return err;
    }
    memset(app, 0, sizeof *app);
    app->cfg = cfg;
    (void)fja_ctrl_init(&app->ctrl, &cfg->ctrl);      /* checked above */
    (void)fja_enc_init(&app->motor, &cfg->motor_enc); /* checked above */
    (void)fja_enc_init(&app->joint, &cfg->joint_enc);
    fja_defl_init(&app->defl, &cfg->motor_enc, &cfg->joint_enc);
    (void)fja_cal_init(&app->joint_cal, &cfg->joint_cal, cfg->joint_enc.modulus); /* checked */
    fja_enc_set_cal(&app->joint, &app->joint_cal);
    app->io.telemetry_countdown = cfg->telemetry_div;
    app->io.status_slot = UINT32_MAX;
    app->io.state_countdown = cfg->state_div;
    app->tel.last_reject_reason = FJA_CAN_REASON_NONE;
    app->tel.ctrl.mode = FJA_MODE_DISABLED;
    app->tel.delay_measured_ticks = FJA_APP_DELAY_UNKNOWN;
    fja_app_sup_init(&app->sup, (uint32_t)(period_us + 0.5f));
    (void)fja_sensor_mon_init(&app->sup.mon, &cfg->sensor_mon, fja_ctrl_design(&app->ctrl),
                              cfg->ctrl.design.stiffness_nm_rad, cfg->ctrl.design.period_s);
    /* checked above; the growth check's floor follows the joint encoder's count */
    (void)fja_osc_mon_init(&app->sup.osc, &cfg->osc_mon,
                           FJA_TWO_PI_F / cfg->joint_enc.counts_per_rev);
    app->tel.warnings = (cfg->command_timeout_ticks == 0u ? FJA_APP_WARN_WATCHDOG_OFF : 0u) |
                        (cfg->deadline_miss_limit == 0u ? FJA_APP_WARN_DEADLINE_OFF : 0u);
    return FJA_OK;
}
