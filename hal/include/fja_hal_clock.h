// SPDX-License-Identifier: Apache-2.0
/*
 * fja_hal_clock.h - HAL part: a monotonic clock.
 *
 * The time base of the encoder latch times and of the application's
 * deadline checks.  On the MCU a free-running timer; on Linux
 * CLOCK_MONOTONIC; in the simulator the simulated time.  Same shape and
 * calling rules as fja_hal_sense.h.
 */
#ifndef FJA_HAL_CLOCK_H
#define FJA_HAL_CLOCK_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    /** Monotonic time in microseconds since the backend started. */
    uint64_t (*now_us)(void *ctx);
} fja_hal_clock_api_t;

/** A bound clock. */
typedef struct {
    const fja_hal_clock_api_t *api;
    void *ctx;
} fja_hal_clock_t;

#ifdef __cplusplus
}
#endif

#endif /* FJA_HAL_CLOCK_H */
