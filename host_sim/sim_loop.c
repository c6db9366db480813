// SPDX-License-Identifier: Apache-2.0
/*
 * sim_loop.c - plant + simulator HAL + firmware application step (see sim_loop.h).
 */
#include "sim_loop.h"

#include <math.h>
#include <stddef.h>

#include "fja_defaults.h"

static void override_f(float *dst, double v)
{
    if (!isnan(v)) {
        *dst = (float)v;
    }
}

/* An integer-valued override (filter order, pole count); false when v is
 * set but not a whole number that fits. */
static bool override_u8(uint8_t *dst, double v)
{
    if (isnan(v)) {
        return true;
    }
    if (!(v >= 0.0 && v <= 255.0) || v != floor(v)) {
        return false;
    }
    *dst = (uint8_t)v;
    return true;
}

_Static_assert(FJA_CAL_HARMONICS == SIM_PLANT_ENC_HARMONICS, "one harmonic count");
_Static_assert((int)SIM_CLASS_GROUNDED == (int)FJA_JOINT_GROUNDED &&
                   (int)SIM_CLASS_ANKLE == (int)FJA_JOINT_ANKLE &&
                   (int)SIM_CLASS_KNEE == (int)FJA_JOINT_KNEE &&
                   (int)SIM_CLASS_HIP == (int)FJA_JOINT_HIP &&
                   (int)SIM_CLASS_COUNT == (int)FJA_JOINT_CLASS_COUNT,
               "the simulator's joint classes are the firmware's");

int sim_loop_app_cfg(const sim_params_t *prm, fja_app_cfg_t *cfg)
{
    fja_app_cfg_default(cfg);
    /* outside a class the shared default design (sim_params.h); the default
     * configuration carries the grounded bench's */
    fja_ctrl_cfg_default(&cfg->ctrl);
    cfg->motor_enc.counts_per_rev = (float)prm->plant_motor_counts_per_rev;
    cfg->joint_enc.counts_per_rev = (float)prm->plant_joint_counts_per_rev;
    cfg->joint_enc.modulus = prm->plant_joint_counts_per_rev;
    /* the class's firmware design (for this joint encoder), then the keys on top */
    if (prm->class_designs != 0u && (unsigned)prm->design_class < SIM_CLASS_COUNT &&
        fja_app_cfg_set_class(cfg, (unsigned)prm->design_class) != FJA_OK) {
        return FJA_ERR_RANGE;
    }
    fja_design_cfg_t *d = &cfg->ctrl.design;
    override_f(&d->inertia_kgm2, prm->ctrl_inertia_kgm2);
    override_f(&d->damping_nms_rad, prm->ctrl_damping_nms_rad);
    override_f(&d->stiffness_nm_rad, prm->ctrl_stiffness_nm_rad);
    override_f(&d->lq_r, prm->ctrl_lq_r);
    override_f(&d->pr_hz, prm->ctrl_pr_hz);
    override_f(&d->pr_zeta, prm->ctrl_pr_zeta);
    override_f(&d->q_hz, prm->ctrl_q_hz);
    override_f(&d->q_zeta, prm->ctrl_q_zeta);
    override_f(&d->ph_hz, prm->ctrl_ph_hz);
    override_f(&d->ph_zeta, prm->ctrl_ph_zeta);
    override_f(&d->pr_extra_hz, prm->ctrl_pr_extra_hz);
    override_f(&d->ph_extra_hz, prm->ctrl_ph_extra_hz);
    override_f(&d->q_extra_hz, prm->ctrl_q_extra_hz);
    override_f(&cfg->ctrl.blend_s, prm->ctrl_blend_s);
    override_f(&cfg->ctrl.joint_fuse_hz, prm->ctrl_joint_fuse_hz);
    override_f(&d->current_tau_s, prm->ctrl_current_tau_s);
    /* ctrl_delay_ticks <= 4 (sim_params), + 1 under cia402; the design refuses
     * more than FJA_DESIGN_MAX_DELAY */
    d->delay_ticks = (uint8_t)sim_params_declared_delay(prm);
    /* the sample ages the configuration declares (the plant's own are
     * plant_*_age_us); 0 .. 2000 us, which the controller accepts */
    cfg->ctrl.motor_age_us = (uint16_t)prm->ctrl_motor_age_us;
    cfg->ctrl.joint_age_us = (uint16_t)prm->ctrl_joint_age_us;
    /* the stuck-value checks (0 .. FJA_APP_STUCK_MAX_READINGS, sim_params) */
    cfg->motor_stuck_readings = (uint16_t)prm->motor_stuck_readings;
    cfg->joint_stuck_readings = (uint16_t)prm->joint_stuck_readings;
    /* The joint-encoder calibration: a given one (protocol CAL's fit), or
     * with cal_oracle the plant's true error, else none. */
    if (prm->fw_cal_given || prm->cal_oracle != 0u) {
        double cc[SIM_PLANT_ENC_HARMONICS];
        double sc[SIM_PLANT_ENC_HARMONICS];
        if (prm->fw_cal_given) {
            for (size_t k = 0; k < SIM_PLANT_ENC_HARMONICS; ++k) {
                cc[k] = prm->fw_cal_cos_counts[k];
                sc[k] = prm->fw_cal_sin_counts[k];
            }
        } else {
            const sim_human_t none = {.kind = SIM_HUMAN_GROUNDED};
            sim_plant_cfg_t pc;
            sim_params_plant_cfg(prm, &none, &pc);
            sim_plant_joint_err_reading_coeffs(&pc, cc, sc);
        }
        for (size_t k = 0; k < FJA_CAL_HARMONICS; ++k) {
            cfg->joint_cal.cos_counts[k] = (float)cc[k];
            cfg->joint_cal.sin_counts[k] = (float)sc[k];
        }
    }
    const bool whole = override_u8(&d->pr_order, prm->ctrl_pr_order) &&
                       override_u8(&d->ph_order, prm->ctrl_ph_order) &&
                       override_u8(&d->q_order, prm->ctrl_q_order) &&
                       override_u8(&d->pr_taps, prm->ctrl_pr_taps) &&
                       override_u8(&d->ph_taps, prm->ctrl_ph_taps) &&
                       override_u8(&d->q_taps, prm->ctrl_q_taps) &&
                       override_u8(&d->pr_extra_poles, prm->ctrl_pr_extra_poles) &&
                       override_u8(&d->ph_extra_poles, prm->ctrl_ph_extra_poles) &&
                       override_u8(&d->q_extra_poles, prm->ctrl_q_extra_poles);
    return whole ? FJA_OK : FJA_ERR_RANGE;
}

int sim_loop_init(sim_loop_t *l, const sim_params_t *prm, const sim_human_t *human)
{
    if (l == NULL || prm == NULL || human == NULL) {
        return FJA_ERR_NULL;
    }
    /* the plant applies the declared delay and any undeclared one */
    const uint32_t delay = prm->delay_ticks + sim_params_declared_delay(prm);
    if (prm->delay_ticks > SIM_LOOP_MAX_DELAY || delay > SIM_LOOP_MAX_DELAY ||
        prm->actuation > SIM_ACTUATION_CIA402) {
        return FJA_ERR_RANGE;
    }
    *l = (sim_loop_t){.delay_ticks = delay};
    if (prm->actuation == SIM_ACTUATION_CIA402) {
        const double ppa = prm->plant_torque_constant_nm_a * 1.0e6 / prm->cia402_rated_torque_mnm;
        const fja_quant_cfg_t qc = {.limit = (uint16_t)prm->cia402_max_torque_permille};
        if (!(ppa > 0.0 && isfinite(ppa)) || prm->cia402_max_torque_permille > 32767u ||
            fja_quant_init(&l->quant, &qc) != FJA_OK) {
            return FJA_ERR_RANGE;
        }
        l->cia402 = true;
        l->permille_per_amp = (float)ppa;
    }
    sim_plant_cfg_t pc;
    sim_params_plant_cfg(prm, human, &pc);
    int rc = sim_plant_init(&l->plant, &pc);
    if (rc != FJA_OK) {
        return rc;
    }
    const double tick_us = pc.tick_s * 1.0e6;
    if (fja_hal_sim_init(&l->backend, &l->plant, (uint32_t)lround(tick_us)) != FJA_OK) {
        return FJA_ERR_RANGE;
    }
    fja_hal_sim_bind(&l->backend, &l->hal);
    rc = sim_loop_app_cfg(prm, &l->app_cfg);
    if (rc != FJA_OK) {
        return rc;
    }
    /* The simulated bench: identification may be armed on a held joint, and
     * the joint-encoder calibration on a bare link (swinging, no m g l). */
    l->app_cfg.joint_grounded = (human->kind == SIM_HUMAN_GROUNDED) ||
                                (human->kind == SIM_HUMAN_SWING && human->mgl_nm == 0.0);
    l->remote = prm->remote;
    if (l->remote != NULL) {
        rc = l->remote->start(l->remote->ctx);
        if (rc != 0) {
            l->fw_err = rc;
            return FJA_ERR_SIM_FIRMWARE;
        }
    }
    rc = fja_app_init(&l->app, &l->app_cfg);
    if (rc != 0) {
        l->fw_err = rc;
        return FJA_ERR_SIM_FIRMWARE;
    }
    l->observer = prm->observer;
    if (l->observer != NULL && l->observer->started != NULL) {
        l->observer->started(l->observer->ctx, l);
    }
    return FJA_OK;
}

static int command(sim_loop_t *l, const fja_cmd_t *cmd)
{
    const int rc =
        l->remote != NULL ? l->remote->command(l->remote->ctx, cmd) : fja_app_command(&l->app, cmd);
    if (rc != 0) {
        l->fw_err = rc;
        return FJA_ERR_SIM_FIRMWARE;
    }
    return FJA_OK;
}

int sim_loop_enable(sim_loop_t *l, sim_control_t control, fja_mode_t mode)
{
    if (control == SIM_CONTROL_NONE) {
        return command(l, &(fja_cmd_t){.kind = FJA_CMD_SET_MODE, .mode = FJA_MODE_DISABLED});
    }
    const fja_structure_t s = control == SIM_CONTROL_PD ? FJA_STRUCT_PD_ONLY : FJA_STRUCT_FULL;
    const int rc = command(l, &(fja_cmd_t){.kind = FJA_CMD_SET_STRUCTURE, .structure = s});
    if (rc != FJA_OK) {
        return rc;
    }
    return command(l, &(fja_cmd_t){.kind = FJA_CMD_SET_MODE, .mode = mode});
}

int sim_loop_set_torque(sim_loop_t *l, double tau_des_nm)
{
    return command(l, &(fja_cmd_t){.kind = FJA_CMD_SET_TORQUE, .tau_des_nm = (float)tau_des_nm});
}

void sim_loop_tick(sim_loop_t *l, sim_sample_t *s)
{
    sim_plant_t *p = &l->plant;
    if (s != NULL) {
        s->t_s = p->t_s;
        s->tau_a_nm = sim_plant_spring_torque_nm(p);
        s->theta_m_rad = p->theta_m_rad;
        s->theta_h_rad = p->theta_h_rad;
    }
    fja_hal_sim_latch(&l->backend);
    const sim_observer_t *obs = l->observer;
    if (obs != NULL && obs->latched != NULL) {
        obs->latched(obs->ctx, l);
    }
    if (l->remote != NULL) {
        /* The firmware's writes, as the sim HAL would have taken them.  The
         * remote node's command watchdog is its own configuration
         * (fja_node --cmd-timeout); no heartbeat crosses the bus. */
        sim_remote_answer_t *a = &l->remote_ans;
        if (l->remote->tick(l->remote->ctx, &l->backend.motor, &l->backend.joint, a) != 0) {
            *a = (sim_remote_answer_t){.current_a = 0.0f, .enable = false};
        }
        l->backend.current_cmd_a = a->current_a;
        l->backend.fault_output = !a->enable;
    } else {
        /* The host's heartbeat: the protocols set a mode once and hold it,
         * so without it the command watchdog would stop them. */
        (void)fja_app_command(&l->app, &(fja_cmd_t){.kind = FJA_CMD_HEARTBEAT});
        fja_app_step(&l->app, &l->hal);
    }
    if (obs != NULL && obs->stepped != NULL) {
        obs->stepped(obs->ctx, l);
    }
    if (!l->keep_tx) {
        (void)fja_hal_sim_drain_tx(&l->backend);
    }
    const float i_cmd = fja_hal_sim_applied_current(&l->backend);
    float i_sent = i_cmd;
    if (l->cia402) {
        int16_t q = 0;
        if (l->backend.fault_output) {
            fja_quant_reset(&l->quant); /* the drive is out of operation enabled */
        } else {
            (void)fja_quant_step(&l->quant, i_cmd * l->permille_per_amp, &q);
        }
        i_sent = (float)q / l->permille_per_amp;
    }
    float i_apply = i_sent;
    uint32_t tag = l->remote != NULL ? l->remote_ans.tag : 0u;
    if (l->delay_ticks > 0u) {
        i_apply = l->delay_line[l->delay_pos];
        l->delay_line[l->delay_pos] = i_sent;
        const uint32_t tag_apply = l->tag_line[l->delay_pos];
        l->tag_line[l->delay_pos] = tag;
        tag = tag_apply;
        l->delay_pos = (l->delay_pos + 1u) % l->delay_ticks;
    }
    if (l->remote != NULL && l->remote->applied != NULL) {
        l->remote->applied(l->remote->ctx, tag);
    }
    sim_plant_step(p, (double)i_apply);
    l->ticks++;
    if (s != NULL) {
        const fja_app_telemetry_t *tel = fja_app_telemetry(&l->app);
        s->current_cmd_a = (double)i_cmd;
        s->current_sent_a = (double)i_sent;
        s->current_applied_a = p->current_cmd_a;
        s->status = l->remote != NULL ? l->remote_ans.status : tel->ctrl.status;
        s->fault = l->remote != NULL ? l->remote_ans.fault : tel->ctrl.fault;
    }
}

double sim_loop_time_s(const sim_loop_t *l)
{
    return l->plant.t_s;
}

const char *sim_control_name(sim_control_t c)
{
    switch (c) {
    case SIM_CONTROL_NONE:
        return "none";
    case SIM_CONTROL_PD:
        return "pd";
    case SIM_CONTROL_FULL:
        return "full";
    default:
        return "?";
    }
}
