// SPDX-License-Identifier: Apache-2.0
/*
 * fja_hal_pil402.h - the CAN port of the CiA 402 PIL variant: the board's
 * one bus, carried by the link of fja_pil402_link.h.
 *
 * Receive: the frames of a DOWN frame (fja_hal_pil402_load) wait in an
 * interrupt-safe ring, as the bxCAN driver's receive ring, in their order.
 * Send: a standard (11-bit) frame is kept for the next UP frame
 * (fja_hal_pil402_take), in order, at most FJA_PIL402_MAX_FRAMES (more are
 * dropped, counted and flagged); an extended (29-bit) frame, the
 * application's telemetry, is counted only.  Bus state: error-active.
 *
 * No hardware includes: the same file builds for the host (its unit test).
 */
#ifndef FJA_HAL_PIL402_H
#define FJA_HAL_PIL402_H

#include <stdbool.h>
#include <stdint.h>

#include "fja_can_ring.h"
#include "fja_hal_can.h"
#include "fja_pil402_link.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    fja_can_ring_t rx;
    fja_hal_can_frame_t tx[FJA_PIL402_MAX_FRAMES];
    uint8_t n_tx;
    bool tx_dropped; /**< a standard frame did not fit since the last take */
    uint32_t tx_dropped_total;
    uint32_t tx_extended; /**< extended frames sent (counted, not carried) */
} fja_hal_pil402_t;

void fja_hal_pil402_init(fja_hal_pil402_t *p);

/** A DOWN frame's CAN frames, into the receive ring. */
void fja_hal_pil402_load(fja_hal_pil402_t *p, const fja_pil402_down_t *d);

/** Move the kept frames into up (n, frame; FJA_PIL402_UP_DROPPED into flags) and clear. */
void fja_hal_pil402_take(fja_hal_pil402_t *p, fja_pil402_up_t *up);

/** The port bound to p. */
fja_hal_can_t fja_hal_pil402_port(fja_hal_pil402_t *p);

#ifdef __cplusplus
}
#endif

#endif /* FJA_HAL_PIL402_H */
