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

/** Fill cfg with the reference actuator and the default tuning. */
void fja_ctrl_cfg_default(fja_ctrl_cfg_t *cfg);

#ifdef __cplusplus
}
#endif

#endif /* FJA_DEFAULTS_H */
