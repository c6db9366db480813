// SPDX-License-Identifier: Apache-2.0
/*
 * fja_ctrl.c - the per-tick torque controller (see fja_ctrl.h).
 */
#include "fja_ctrl.h"

#include <math.h>
#include <stddef.h>

#include "fja_compiler.h"

/*
 * The blend's share of the torque limit for the motor's own acceleration:
 * a blend of the desired torque by d N m moves the motor by d / k along
 * the smootherstep profile, whose largest acceleration is
 * FJA_BLEND_ACCEL_PEAK d / (k T^2); T is the longer of cfg.blend_s and the
 * time that keeps I_M times it within this share.
 */
#define FJA_BLEND_TORQUE_SHARE 0.05f
/* 10 / sqrt(3): the largest |s''(w)| of s(w) = 6w^5 - 15w^4 + 10w^3 on [0, 1] */
#define FJA_BLEND_ACCEL_PEAK 5.7735027f

static float clampf(float x, float lim, bool *clipped)
{
    if (x > lim) {
        *clipped = true;
        return lim;
    }
    if (x < -lim) {
        *clipped = true;
        return -lim;
    }
    return x;
}

/* The command computed `age` ticks before the newest one (age 0: u[n-1]). */
static float command_aged(const fja_ctrl_t *c, uint8_t age)
{
    /* (u_pos - age) modulo n without a division: u_pos < n, age < n */
    const unsigned n = FJA_DESIGN_MAX_DELAY + 1u;
    const unsigned i = c->u_pos + n - age;
    return c->u_hist_nm[i >= n ? i - n : i];
}

static void start_blend(fja_ctrl_t *c)
{
    c->blend_from_nm = c->tau_des_prev_nm;
    c->blend_t_s = 0.0f;
    c->blend_len_s = -1.0f; /* sized by the next step, from its target */
}

/* The blend's length for a change of d_nm (see FJA_BLEND_TORQUE_SHARE);
 * 0: cfg.blend_s is 0, no blend. */
static float blend_length_s(const fja_ctrl_t *c, float d_nm)
{
    const float t0 = c->cfg->blend_s;
    if (!(t0 > 0.0f)) {
        return 0.0f;
    }
    const float need = FJA_BLEND_ACCEL_PEAK * c->cfg->design.inertia_kgm2 * fabsf(d_nm) /
                       (c->cfg->design.stiffness_nm_rad * FJA_BLEND_TORQUE_SHARE * c->tau_max_nm);
    return need > t0 * t0 ? sqrtf(need) : t0;
}

/* Smootherstep: 0 at w = 0, 1 at w = 1, first and second derivatives zero at both. */
static float smootherstep(float w)
{
    return w * w * w * (w * (w * 6.0f - 15.0f) + 10.0f);
}

/*
 * The entry into an active mode after DISABLED steps, from fja_ctrl_set_mode
 * between two steps: the loop is put where it would be had it held the
 * blend's starting torque all along.  While DISABLED the torque path of the
 * reference followed the measured spring torque, the joint encoder's counts
 * and all (mode_target_nm), and its nominal inverse would carry that
 * history into the first commands; the same history sits in the declared
 * lag's reference states and in the PD error of the last step.  Only the
 * torque path is touched: the joint-angle path, the DOB and the velocity
 * estimate do not depend on the mode, so they already hold what the moving
 * plant needs (the DOB took the zero command as applied).  Out of line: it
 * runs once per entry, never in the tick's control step.
 */
FJA_NOINLINE static void enter(fja_ctrl_t *c)
{
    const fja_design_t *d = &c->design;
    /* the path's last input, tau_des / k of the last step: the blend's start */
    const float ref_rad = c->pr_st.x_prev;
    fja_zl_reset(&c->pr_st, ref_rad);
    c->ref_lag_w[0] = 0.0f;
    c->ref_lag_w[1] = 0.0f;
    if (c->structure != FJA_STRUCT_PD_ONLY) {
        /* the last step's error against that reference, so that the
         * derivative sees the joint's motion and not the restart */
        c->err_prev_rad = ref_rad + fja_zl_out(&d->plant, &c->ph_st) - c->theta_m_prev_rad;
    }
}

int fja_ctrl_set_mode(fja_ctrl_t *c, fja_mode_t mode)
{
    if (c == NULL) {
        return FJA_ERR_NULL;
    }
    if ((unsigned)mode >= (unsigned)FJA_MODE_COUNT_) {
        return FJA_ERR_RANGE;
    }
    if (c->fault != 0u && mode != FJA_MODE_DISABLED) {
        return FJA_ERR_STATE;
    }
    if (mode != c->mode) {
        /* Only after a step: before the first one every filter starts in
         * steady state at the first pose anyway. */
        if (c->mode == FJA_MODE_DISABLED && c->have_prev) {
            enter(c);
        }
        c->mode = mode;
        start_blend(c);
    }
    return FJA_OK;
}

int fja_ctrl_set_structure(fja_ctrl_t *c, fja_structure_t s)
{
    if (c == NULL) {
        return FJA_ERR_NULL;
    }
    if ((unsigned)s >= (unsigned)FJA_STRUCT_COUNT_) {
        return FJA_ERR_RANGE;
    }
    if (s != c->structure) {
        c->structure = s;
        c->err_valid = false; /* the PD error changes meaning: no derivative kick */
        start_blend(c);
    }
    return FJA_OK;
}

int fja_ctrl_set_setpoint(fja_ctrl_t *c, const fja_ctrl_setpoint_t *sp)
{
    if (c == NULL || sp == NULL) {
        return FJA_ERR_NULL;
    }
    if (!isfinite(sp->tau_des_nm) || !isfinite(sp->imp_setpoint_rad) ||
        !isfinite(sp->imp_stiffness_nm_rad) || !isfinite(sp->imp_damping_nms) ||
        !isfinite(sp->imp_tau_offset_nm)) {
        c->pending_status |= FJA_STATUS_INPUT_REJECTED;
        return FJA_ERR_NONFINITE;
    }
    if (sp->imp_stiffness_nm_rad < 0.0f || sp->imp_damping_nms < 0.0f) {
        c->pending_status |= FJA_STATUS_INPUT_REJECTED;
        return FJA_ERR_RANGE;
    }
    /* Field by field, not through a copy on the stack: this runs for every
     * SET_TORQUE frame. */
    float stiffness = sp->imp_stiffness_nm_rad;
    float damping = sp->imp_damping_nms;
    if (stiffness > c->cfg->imp_stiffness_max_nm_rad) {
        stiffness = c->cfg->imp_stiffness_max_nm_rad;
        c->pending_status |= FJA_STATUS_IMP_CLIPPED;
    }
    if (damping > c->cfg->imp_damping_max_nms) {
        damping = c->cfg->imp_damping_max_nms;
        c->pending_status |= FJA_STATUS_IMP_CLIPPED;
    }
    c->sp.tau_des_nm = sp->tau_des_nm;
    c->sp.imp_setpoint_rad = sp->imp_setpoint_rad;
    c->sp.imp_tau_offset_nm = sp->imp_tau_offset_nm;
    c->sp.imp_stiffness_nm_rad = stiffness;
    c->sp.imp_damping_nms = damping;
    return FJA_OK;
}

int fja_ctrl_set_torque(fja_ctrl_t *c, float tau_des_nm)
{
    if (c == NULL) {
        return FJA_ERR_NULL;
    }
    if (!isfinite(tau_des_nm)) {
        c->pending_status |= FJA_STATUS_INPUT_REJECTED;
        return FJA_ERR_NONFINITE;
    }
    c->sp.tau_des_nm = tau_des_nm;
    return FJA_OK;
}

void fja_ctrl_raise_fault(fja_ctrl_t *c, uint32_t fault_bits)
{
    if (c != NULL && fault_bits != 0u) {
        c->fault |= fault_bits;
    }
}

int fja_ctrl_clear_fault(fja_ctrl_t *c)
{
    if (c == NULL) {
        return FJA_ERR_NULL;
    }
    c->fault = 0u;
    if (c->mode != FJA_MODE_DISABLED) {
        c->mode = FJA_MODE_DISABLED;
        start_blend(c);
    }
    return FJA_OK;
}

/* The torque the mode asks for, before blending and limiting. */
static float mode_target_nm(const fja_ctrl_t *c, float theta_h, float tau_a)
{
    switch (c->mode) {
    case FJA_MODE_ZERO_TORQUE:
        return 0.0f;
    case FJA_MODE_TORQUE:
        return c->sp.tau_des_nm;
    case FJA_MODE_IMPEDANCE:
        return c->sp.imp_stiffness_nm_rad * (c->sp.imp_setpoint_rad - theta_h) -
               c->sp.imp_damping_nms * c->omega_h_rad_s + c->sp.imp_tau_offset_nm;
    case FJA_MODE_DISABLED:
    default:
        /* Track what the spring holds now, so enabling starts from it. */
        return tau_a;
    }
}

/*
 * A first tick (since fja_ctrl_reset) without good angles: fja_ctrl_step has
 * latched FJA_FAULT_BIT_SENSOR.  There is no pose to start the filters at, so
 * none is stepped (the first good tick's fja_zl_restart_before_step relies
 * on it): zero current, DISABLED, the fault reported.
 */
/* The step's outputs, from the command u (after limits) and the state. */
static inline void write_out(const fja_ctrl_t *c, float u, float tau_a, float tau_des,
                             uint32_t status, fja_ctrl_out_t *out)
{
    out->tau_m_nm = u;
    out->current_a = u / c->nm_per_a;
    out->tau_a_nm = tau_a;
    out->tau_des_nm = tau_des;
    out->dob_nm = c->dob_nm;
    out->status = status;
    out->fault = c->fault;
    out->mode = c->mode;
}

static void first_tick_without_angles(fja_ctrl_t *c, uint32_t status, fja_ctrl_out_t *out)
{
    if (c->mode != FJA_MODE_DISABLED) {
        c->mode = FJA_MODE_DISABLED;
        start_blend(c);
    }
    const float tau_a =
        c->cfg->design.stiffness_nm_rad * (c->theta_m_prev_rad - c->theta_h_prev_rad);
    write_out(c, 0.0f, tau_a, c->tau_des_prev_nm, status | FJA_STATUS_FAULTED, out);
}

/* Alignment (fja_ctrl.h): the older encoder's good angle, as read, carried
 * to the newer one's instant along its own last step.  Inlined: out of line,
 * the call would keep the angles in callee-saved registers on every step,
 * even with equal ages, when there is nothing to align. */
static float align_older(fja_ctrl_t *c, float now)
{
    const float step = c->align_prev_ok ? now - c->align_prev_rad : 0.0f;
    c->align_prev_rad = now;
    c->align_prev_ok = true;
    return now + c->align_ratio * step;
}

void fja_ctrl_step(fja_ctrl_t *c, const fja_ctrl_in_t *in, fja_ctrl_out_t *out)
{
    const fja_ctrl_cfg_t *cfg = c->cfg;
    const fja_design_t *d = &c->design;
    const float period = cfg->design.period_s;
    const float k = cfg->design.stiffness_nm_rad;
    uint32_t status = c->pending_status;
    c->pending_status = 0u;

    /* Sensors: a bad reading never enters a filter; the last good one is used. */
    const bool finite_in = isfinite(in->theta_m_rad) && isfinite(in->theta_h_rad);
    const bool sensors_ok = in->sensors_ok && finite_in;
    float th_m = c->theta_m_prev_rad;
    float th_h = c->theta_h_prev_rad;
    if (sensors_ok) {
        th_m = in->theta_m_rad;
        th_h = in->theta_h_rad;
        if (c->align_on) { /* the sample ages differ */
            if (c->align_motor) {
                th_m = align_older(c, th_m);
            } else {
                th_h = align_older(c, th_h);
            }
        }
    } else {
        c->fault |= FJA_FAULT_BIT_SENSOR;
        c->align_prev_ok = false; /* the next good reading's step is not one tick's */
    }
    if (!c->have_prev) {
        if (!sensors_ok) {
            first_tick_without_angles(c, status, out);
            return;
        }
        /* First good tick: start every filter in steady state at the
         * present pose.  None has been stepped since fja_ctrl_reset (a first
         * tick without good angles returns above), so their H parts, the
         * DOB's command state and the declared lag's states are still zero,
         * and only their inputs move. */
        fja_zl_restart_before_step(&c->pr_st, th_m - th_h);
        fja_zl_restart_before_step(&c->ph_st, th_h);
        c->defl_lp_rad = th_m - th_h;
        fja_zl_restart_before_step(&c->q_meas_st, th_m);
        /* The command history is still zero too (fja_ctrl_note_applied
         * writes it only after a good tick): the DOB starts at its own
         * steady estimate, zero command applied. */
        c->theta_m_prev_rad = th_m;
        c->theta_h_prev_rad = th_h;
        c->tau_des_prev_nm = k * (th_m - th_h);
        c->have_prev = true;
    }
    const float tau_a = k * (th_m - th_h);
    const float step_m = th_m - c->theta_m_prev_rad;
    const float vel_h = (th_h - c->theta_h_prev_rad) / period;
    c->omega_h_rad_s += c->vel_alpha * (vel_h - c->omega_h_rad_s);
    c->theta_m_prev_rad = th_m;
    c->theta_h_prev_rad = th_h;

    if (sensors_ok) {
        if (fabsf(th_m - th_h) > cfg->deflection_max_rad) {
            c->fault |= FJA_FAULT_BIT_DEFLECTION;
        }
        if (fabsf(step_m) > c->step_max_rad) { /* the velocity limit, over a tick */
            c->fault |= FJA_FAULT_BIT_VELOCITY;
        }
    }
    if (c->fault != 0u && c->mode != FJA_MODE_DISABLED) {
        c->mode = FJA_MODE_DISABLED;
        start_blend(c);
    }
    const bool active = (c->mode != FJA_MODE_DISABLED);

    /* Desired torque: mode target, limited, then blended after a change. */
    bool clipped = false;
    float target = mode_target_nm(c, th_h, tau_a);
    if (active) {
        target = clampf(target, cfg->tau_des_max_nm, &clipped);
        if (clipped) {
            status |= FJA_STATUS_TAU_DES_CLIPPED;
        }
    }
    if (c->blend_len_s < 0.0f) {
        const float d_nm = target - c->blend_from_nm;
        c->blend_len_s = blend_length_s(c, d_nm);
        /* A linear ramp starts its motion within a tick: d / (k T) of
         * speed, I_M d / (k T period) of torque.  Where that is within the
         * share too, the ramp is as gentle and stays linear. */
        c->blend_smooth = c->cfg->design.inertia_kgm2 * fabsf(d_nm) >
                          FJA_BLEND_TORQUE_SHARE * c->tau_max_nm * k * c->blend_len_s * period;
    }
    float tau_des = target;
    if (c->blend_t_s < c->blend_len_s) {
        c->blend_t_s += period;
        const float r = c->blend_t_s / c->blend_len_s;
        const float w = r >= 1.0f ? 1.0f : c->blend_smooth ? smootherstep(r) : r;
        tau_des = c->blend_from_nm + w * (target - c->blend_from_nm);
        status |= FJA_STATUS_BLENDING;
    }
    c->tau_des_prev_nm = tau_des;

    /* Step 2-3: desired motor angle, reference model and nominal inverse. */
    const float theta_des = th_h + tau_des / k;
    fja_zl_step(&d->pr, &c->pr_st, tau_des / k);
    float th_h_path = th_h;
    if (c->fuse_on) {
        /* Quiet joint path (cfg.joint_fuse_hz): the motor angle less the
         * slow part of the deflection. */
        c->defl_lp_rad += c->fuse_alpha * ((th_m - th_h) - c->defl_lp_rad);
        th_h_path = th_m - c->defl_lp_rad;
    }
    fja_zl_step(&d->ph, &c->ph_st, th_h_path);
    float theta_ref = fja_zl_out(&d->plant, &c->pr_st) + fja_zl_out(&d->plant, &c->ph_st);
    const float tau_ff =
        fja_zl_out_inverse(&d->plant, &c->pr_st) + fja_zl_out_inverse(&d->plant, &c->ph_st);

    /* Step 5: DOB, from the motor angle and the torque that acted over the
     * last tick: the command computed 1 + delay_ticks ticks ago, through
     * the declared current lag (fja_lag_t). */
    const uint8_t delay = cfg->design.delay_ticks;
    fja_zl_step2(&d->q, &c->q_meas_st, th_m, &c->q_cmd_st, command_aged(c, delay));
    float q_cmd = fja_zl_out_delayed(&d->plant, &c->q_cmd_st);
    if (d->lag.on != 0u) {
        /* One test of the flag for both paths, as it runs every tick: the
         * torque path's reference, as the motor follows it through the lag,
         * and the DOB's command. */
        theta_ref -= d->lag.nu1 * c->ref_lag_w[0] + d->lag.nu2 * c->ref_lag_w[1];
        c->ref_lag_w[1] = c->ref_lag_w[0];
        c->ref_lag_w[0] = d->lag.a * c->ref_lag_w[0] + (c->pr_st.g[0] - c->pr_st.g[1]);
        const float w = d->lag.a * c->q_lag_w + (c->q_cmd_st.g[0] - c->q_cmd_st.g[1]);
        q_cmd -= d->lag.nu1 * w + d->lag.nu2 * c->q_lag_w;
        c->q_lag_w = w;
    }
    c->dob_nm = fja_zl_out_inverse(&d->plant, &c->q_meas_st) - q_cmd;

    /* Step 4: PD, and the structure's sum. */
    float u;
    float err;
    if (c->structure == FJA_STRUCT_PD_ONLY) {
        err = theta_des - th_m;
    } else {
        err = theta_ref - th_m;
    }
    const float derr = c->err_valid ? (err - c->err_prev_rad) / period : 0.0f;
    c->err_prev_rad = err;
    c->err_valid = true;
    const float tau_pd = d->kp_nm_rad * err + d->kd_nms_rad * derr;
    switch (c->structure) {
    case FJA_STRUCT_PD_ONLY:
        u = tau_pd;
        break;
    case FJA_STRUCT_NO_DOB:
        u = tau_ff + tau_pd;
        break;
    case FJA_STRUCT_FULL:
    default:
        u = tau_ff + tau_pd - c->dob_nm;
        break;
    }

    /* Step 6: limits. */
    clipped = false;
    u = clampf(u, c->tau_max_nm, &clipped);
    if (clipped) {
        status |= FJA_STATUS_TORQUE_CLIPPED;
    }
    if (!isfinite(u)) {
        /* Cannot happen with finite inputs and a validated design; if it
         * does, fail safe rather than pass NaN to the current loop. */
        c->fault |= FJA_FAULT_BIT_SENSOR;
        u = 0.0f;
    }
    if (!active || c->fault != 0u) {
        u = 0.0f;
    }
    c->u_prev_nm = u;
    c->u_pos = (uint8_t)(c->u_pos >= FJA_DESIGN_MAX_DELAY ? 0u : c->u_pos + 1u);
    c->u_hist_nm[c->u_pos] = u;
    if (c->fault != 0u) {
        status |= FJA_STATUS_FAULTED;
    }

    write_out(c, u, tau_a, tau_des, status, out);
}

void fja_ctrl_note_applied(fja_ctrl_t *c, float tau_nm)
{
    if (c == NULL || c->cfg == NULL || !c->have_prev) {
        return; /* no good tick yet: nothing was computed to apply */
    }
    float u = tau_nm;
    if (!isfinite(u) || c->fault != 0u) {
        u = 0.0f;
    }
    bool clipped = false;
    c->u_prev_nm = clampf(u, c->tau_max_nm, &clipped);
    c->u_hist_nm[c->u_pos] = c->u_prev_nm;
}

fja_mode_t fja_ctrl_mode(const fja_ctrl_t *c)
{
    return c == NULL ? FJA_MODE_DISABLED : c->mode;
}

uint32_t fja_ctrl_fault(const fja_ctrl_t *c)
{
    return c == NULL ? 0u : c->fault;
}

fja_structure_t fja_ctrl_structure(const fja_ctrl_t *c)
{
    return c->structure;
}

const fja_ctrl_setpoint_t *fja_ctrl_setpoint(const fja_ctrl_t *c)
{
    return &c->sp;
}

const fja_design_t *fja_ctrl_design(const fja_ctrl_t *c)
{
    return &c->design;
}

float fja_ctrl_applied_nm(const fja_ctrl_t *c)
{
    return c->u_prev_nm;
}

float fja_ctrl_tau_des_used_nm(const fja_ctrl_t *c)
{
    return c->tau_des_prev_nm;
}

float fja_ctrl_dob_nm(const fja_ctrl_t *c)
{
    return c->dob_nm;
}

float fja_ctrl_joint_velocity_rad_s(const fja_ctrl_t *c)
{
    return c->omega_h_rad_s;
}

void fja_ctrl_last_angles(const fja_ctrl_t *c, float *theta_m_rad, float *theta_h_rad)
{
    *theta_m_rad = c->theta_m_prev_rad;
    *theta_h_rad = c->theta_h_prev_rad;
}

static bool zl_state_finite(const fja_zl_state_t *st)
{
    bool ok = isfinite(st->x_prev);
    for (size_t i = 0; i < FJA_ZL_H_TAPS; ++i) {
        ok = ok && isfinite(st->s[i]);
    }
    for (size_t i = 0; i < 3u; ++i) {
        ok = ok && isfinite(st->g[i]);
    }
    return ok;
}

bool fja_ctrl_filters_finite(const fja_ctrl_t *c)
{
    return zl_state_finite(&c->pr_st) && zl_state_finite(&c->ph_st) &&
           zl_state_finite(&c->q_meas_st) && zl_state_finite(&c->q_cmd_st);
}
