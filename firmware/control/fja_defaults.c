// SPDX-License-Identifier: Apache-2.0
/*
 * fja_defaults.c - reference actuator (docs/protocols.md) and default tuning.
 */
#include "fja_defaults.h"

#include <stddef.h>

void fja_ctrl_cfg_default(fja_ctrl_cfg_t *cfg)
{
    *cfg = (fja_ctrl_cfg_t){
        .design =
            {
                .inertia_kgm2 = 0.134f,     /* RE40-class rotor through 100:1 */
                .damping_nms_rad = 0.1414f, /* Table I, no-control a3 */
                .stiffness_nm_rad = 200.0f,
                .lq_r = 1.0e-7f, /* PD closed loop near 24 Hz */
                /* torque path: exact setpoint, so no roll-off poles; a wide
                 * pair keeps the zero-lag overshoot under 1 dB */
                .pr_order = 2u,
                .pr_taps = 0u, /* as many as the order */
                .pr_hz = 70.0f,
                .pr_zeta = 3.0f,
                .pr_extra_poles = 0u,
                .pr_extra_hz = 200.0f,
                /* joint-angle path: order 3, so that no inertia is left
                 * over (1 - X ~ s^3: the ankle keeps its gain to 8 Hz); the
                 * 14-bit encoder's steps pass through the nominal inverse,
                 * so the corner is low and the lead is spread over seven
                 * numerator taps (fewer taps: larger, alternating ones that
                 * saturate the current on every count; more: the ankle
                 * lags).  Seven at 54 Hz: docs/results.md */
                .ph_order = 3u,
                .ph_taps = 7u,
                .ph_hz = 54.0f,
                .ph_zeta = 1.0f,
                .ph_extra_poles = 1u,
                .ph_extra_hz = 150.0f,
                .q_order = 2u,
                .q_taps = 0u,
                .q_hz = 40.0f,
                .q_zeta = 1.0f,
                .q_extra_poles = 2u,
                .q_extra_hz = 150.0f,
                .period_s = 1.0e-3f,
                .delay_ticks = 0u,        /* a drive on the board: no transport delay */
                .current_tau_s = 0.2e-3f, /* the reference drive's current loop */
            },
        .gear_ratio = 100.0f,
        .torque_constant_nm_a = 0.0603f,
        .current_max_a = 6.0f,
        .tau_des_max_nm = 30.0f,
        .deflection_max_rad = 0.25f, /* 50 N m of spring torque */
        .velocity_max_rad_s = 12.0f, /* about 11 500 rpm at the motor */
        .imp_stiffness_max_nm_rad = 100.0f,
        .imp_damping_max_nms = 5.0f,
        .blend_s = 0.05f,
        .velocity_filter_hz = 20.0f,
        .joint_fuse_hz = 0.0f,
        .motor_age_us = 0u, /* both encoders latched at the tick */
        .joint_age_us = 0u,
    };
}

/* The design of each class: the joint-angle path (fja_design_cfg_t's ph_*
 * members) as `fja_design --choose-classes` chose it: over its stated grid,
 * the design with the least P1 / P4 command noise whose P3 cases of the
 * class meet the class's targets (docs/controller.md, "A design per joint");
 * and Q's corner and the LQ weight (q_hz, lq_r) as its second stage chose
 * them around that path (`--choose-classes --stage1-from-table`; the shared
 * 40 Hz and 1e-7 where it kept them, and for the grounded bench, which it
 * does not search).  tests/design/test_design_class_table.cpp runs that
 * stage and checks q_hz and lq_r here against its choice.  Floats first:
 * 24 bytes a class. */
typedef struct {
    float hz;
    float zeta;
    float extra_hz;
    float q_hz;
    float lq_r;
    uint8_t order;
    uint8_t taps;
    uint8_t extra_poles;
} class_design_t;

/* The 14-bit joint encoder's (the reference actuator).  The grounded bench's
 * joint does not move, so its path need only follow the joint's slow drift
 * and should pass as little of the reading's noise as it can: the quietest
 * of the design grid's points on a held joint (order 2, 10 Hz, two poles at
 * 45 Hz).  The shared path, built to follow a moving joint, passes enough
 * noise to put a held joint at the current limit under 4e-4 rad of joint
 * noise; this one keeps it off (docs/results.md, "Reading noise each class
 * tolerates", has the measured tick fractions).  Q's corner and the LQ
 * weight are the design tool's second stage around each path: the hip's
 * differ from the shared values, the ankle's and the knee's do not (the
 * grounded bench is not searched: the shared values). */
static const class_design_t k_class_ph[FJA_JOINT_CLASS_COUNT] = {
    [FJA_JOINT_GROUNDED] = {10.0f, 1.0f, 45.0f, 40.0f, 1.0e-7f, 2u, 8u, 2u},
    [FJA_JOINT_ANKLE] = {80.0f, 1.0f, 60.0f, 40.0f, 1.0e-7f, 3u, 8u, 1u},
    [FJA_JOINT_KNEE] = {22.0f, 1.0f, 45.0f, 40.0f, 1.0e-7f, 3u, 8u, 2u},
    [FJA_JOINT_HIP] = {20.0f, 1.0f, 45.0f, 32.0f, 4.0e-7f, 2u, 8u, 2u},
};

/* A joint encoder of 2^18 counts or more (the 19-bit reference
 * configuration): `fja_design --reference hires --choose-classes` on the
 * 19-bit targets, then P5 (which the tool does not run): per class the
 * quietest of its points that keeps P5 as the shared design keeps it, no
 * fault in the noise run (docs/results.md, "Command noise per joint
 * class").  The second stage keeps the shared q_hz and lq_r for every
 * class: each quieter point misses a 19-bit target or a margin. */
static const class_design_t k_class_ph_fine[FJA_JOINT_CLASS_COUNT] = {
    /* the shared default */
    [FJA_JOINT_GROUNDED] = {54.0f, 1.0f, 150.0f, 40.0f, 1.0e-7f, 3u, 7u, 1u},
    [FJA_JOINT_ANKLE] = {70.0f, 1.0f, 80.0f, 40.0f, 1.0e-7f, 3u, 8u, 1u},
    [FJA_JOINT_KNEE] = {30.0f, 1.0f, 150.0f, 40.0f, 1.0e-7f, 3u, 8u, 1u},
    [FJA_JOINT_HIP] = {30.0f, 1.0f, 150.0f, 40.0f, 1.0e-7f, 3u, 8u, 1u},
};

static int default_class(fja_ctrl_cfg_t *cfg, unsigned joint_class, const class_design_t *table)
{
    if (cfg == NULL) {
        return FJA_ERR_NULL;
    }
    if (joint_class >= (unsigned)FJA_JOINT_CLASS_COUNT) {
        return FJA_ERR_RANGE;
    }
    fja_ctrl_cfg_default(cfg);
    const class_design_t *d = &table[joint_class];
    cfg->design.ph_order = d->order;
    cfg->design.ph_taps = d->taps;
    cfg->design.ph_hz = d->hz;
    cfg->design.ph_zeta = d->zeta;
    cfg->design.ph_extra_poles = d->extra_poles;
    cfg->design.ph_extra_hz = d->extra_hz;
    cfg->design.q_hz = d->q_hz;
    cfg->design.lq_r = d->lq_r;
    return FJA_OK;
}

int fja_ctrl_cfg_default_class(fja_ctrl_cfg_t *cfg, unsigned joint_class)
{
    return default_class(cfg, joint_class, k_class_ph);
}

int fja_ctrl_cfg_default_class_fine(fja_ctrl_cfg_t *cfg, unsigned joint_class)
{
    return default_class(cfg, joint_class, k_class_ph_fine);
}
