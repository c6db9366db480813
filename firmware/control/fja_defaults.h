// SPDX-License-Identifier: Apache-2.0
/*
 * fja_defaults.h - the reference actuator of docs/protocols.md and the tuned
 * controller for it.  One place for the numbers; the simulator and the
 * application start from here and override what a parameter file sets.
 */
#ifndef FJA_DEFAULTS_H
#define FJA_DEFAULTS_H

#include "fja_ctrl.h"

#ifdef __cplusplus
extern "C" {
#endif

/**
 * The joint an actuator is mounted on (fja_app_cfg_t.joint_class, the
 * stored parameter joint_class).  Each class has its own default design:
 * the heavier the joint the more the joint-angle path of P_R may filter the
 * joint encoder's steps before the lag shows (docs/controller.md, "A design
 * per joint").
 */
typedef enum {
    FJA_JOINT_GROUNDED = 0, /**< a grounded test bench: the joint held, the quietest path */
    FJA_JOINT_ANKLE = 1,    /**< an ankle: the lightest joint */
    FJA_JOINT_KNEE = 2,     /**< a knee */
    FJA_JOINT_HIP = 3,      /**< a hip: the whole leg swings from it */
    FJA_JOINT_CLASS_COUNT = 4
} fja_joint_class_t;

/** Fill cfg with the reference actuator and the shared design, the one of no class
 *  (fja_app_cfg_default carries the grounded class's instead). */
void fja_ctrl_cfg_default(fja_ctrl_cfg_t *cfg);

/**
 * Fill cfg with the reference actuator and joint class joint_class's default
 * design: fja_ctrl_cfg_default with that class's joint-angle path
 * (ctrl.design.ph_*) and Q corner and LQ weight (q_hz, lq_r) for the 14-bit
 * joint encoder, as the design tool's two stages chose them (tools/design,
 * `fja_design --choose-classes`).  Thread context; bounded.
 * @retval FJA_OK filled
 * @retval FJA_ERR_NULL cfg is NULL
 * @retval FJA_ERR_RANGE joint_class >= FJA_JOINT_CLASS_COUNT (cfg unchanged)
 */
int fja_ctrl_cfg_default_class(fja_ctrl_cfg_t *cfg, unsigned joint_class);

/**
 * As fja_ctrl_cfg_default_class, with the class's design for a joint encoder
 * of 2^18 counts per revolution or more (the 19-bit reference configuration;
 * `fja_design --reference hires --choose-classes`, on the 19-bit targets).
 * Same returns; thread context; bounded.
 * @retval FJA_OK filled
 * @retval FJA_ERR_NULL cfg is NULL
 * @retval FJA_ERR_RANGE joint_class >= FJA_JOINT_CLASS_COUNT (cfg unchanged)
 */
int fja_ctrl_cfg_default_class_fine(fja_ctrl_cfg_t *cfg, unsigned joint_class);

#ifdef __cplusplus
}
#endif

#endif /* FJA_DEFAULTS_H */
