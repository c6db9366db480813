// SPDX-License-Identifier: Apache-2.0
/*
 * fja_hal_link.c - the current command of a link part (see fja_hal_link.h).
 */
#include "fja_hal_link.h"

#include <stddef.h>
#include <stdint.h>
#include <string.h>

bool fja_hal_link_finite(float x)
{
    uint32_t u;
    memcpy(&u, &x, sizeof u);
    return (u & 0x7F800000u) != 0x7F800000u;
}

int fja_hal_link_current(float *stored, float current_a, bool refuse)
{
    if (stored == NULL) {
        return FJA_ERR_HAL_ARG;
    }
    if (!fja_hal_link_finite(current_a)) {
        *stored = 0.0f;
        return FJA_ERR_HAL_ARG;
    }
    if (refuse) {
        *stored = 0.0f; /* a refused command is not passed on */
        return FJA_ERR_HAL_IO;
    }
    *stored = current_a;
    return FJA_OK;
}
