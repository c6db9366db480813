// SPDX-License-Identifier: Apache-2.0
/*
 * fja_hal_pil.h - HAL sensing/actuation and CAN parts of the
 * processor-in-the-loop board variant (and of the cost-report image).
 *
 * The firmware on the emulated STM32F405 does not read real encoders or
 * drive a real amplifier: each tick, the board's link code stores what the
 * host sent (fja_hal_pil_load: encoder readings, command frames) and, after
 * the tick, sends what the application commanded.  The CAN part's receive
 * side is the same interrupt-safe ring as the bxCAN driver's; what the
 * application sends is counted and dropped (the host reads the controller's
 * figures from the link instead).  Bus state: error-active.
 *
 * No hardware includes: the same file builds for the host (its unit test).
 */
#ifndef FJA_HAL_PIL_H
#define FJA_HAL_PIL_H

#include <stdbool.h>
#include <stdint.h>

#include "fja_can_ring.h"
#include "fja_hal.h"
#include "fja_pil_link.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    fja_hal_encoder_t motor;
    fja_hal_encoder_t joint;
    uint64_t time_us;
    uint32_t tick_us;
    float current_a;
    bool current_rejected;
    bool fault_output;
    fja_can_ring_t rx;
    uint32_t tx_frames;
} fja_hal_pil_t;

void fja_hal_pil_init(fja_hal_pil_t *p, uint32_t tick_us);

/** A tick's inputs: the readings (latched now) and the frames (into the ring). */
void fja_hal_pil_load(fja_hal_pil_t *p, const fja_pil_down_t *d);

/** Bind the sensing/actuation and CAN parts (and a clock reading the tick time). */
void fja_hal_pil_bind(fja_hal_pil_t *p, fja_hal_t *hal);

#ifdef __cplusplus
}
#endif

#endif /* FJA_HAL_PIL_H */
