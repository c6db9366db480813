// SPDX-License-Identifier: Apache-2.0
/*
 * fja_hal_link.h - the current command of a sensing/actuation part that
 * passes it on over a link (hal/drive, hal/cia402).
 *
 * Such a part does not apply the current itself: set_current stores it for
 * the frame that carries it to the drive (the drive link's CUR, the CiA 402
 * RPDO1).  What the stored value must be is the same for every such part,
 * and the one function below decides it: a value that is not finite is
 * refused and zero stored; a value the part cannot pass on now is refused
 * and zero stored (a refused command is never sent); any other is stored.
 *
 * Pure and bounded: no state of its own, no allocation, interrupt-safe.
 */
#ifndef FJA_HAL_LINK_H
#define FJA_HAL_LINK_H

#include <stdbool.h>

#include "fja_err.h"

#ifdef __cplusplus
extern "C" {
#endif

/**
 * Store current_a (A) in *stored, as set_current of a link part does
 * (fja_hal_sense.h).  The finite check looks at the bits, so it holds
 * under -ffast-math too.
 * @retval FJA_OK          current_a stored
 * @retval FJA_ERR_HAL_ARG current_a not finite (or stored NULL): 0 stored
 * @retval FJA_ERR_HAL_IO  refuse: the part cannot pass a current on now, 0 stored
 */
int fja_hal_link_current(float *stored, float current_a, bool refuse);

/** Whether x is finite (neither infinite nor NaN), by its bits. */
bool fja_hal_link_finite(float x);

#ifdef __cplusplus
}
#endif

#endif /* FJA_HAL_LINK_H */
