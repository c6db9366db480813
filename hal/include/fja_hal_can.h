// SPDX-License-Identifier: Apache-2.0
/*
 * fja_hal_can.h - HAL part: a CAN port.
 *
 * One classical CAN controller and its bus: send, receive, and the bus
 * state with the error counters (ISO 11898-1 fault confinement).  On the
 * MCU it is bxCAN behind an interrupt-fed receive queue; on Linux a
 * SocketCAN raw socket; on the host a pair of rings.  A program may bind
 * several ports (a command bus and a drive bus).
 *
 * Same shape and calling rules as fja_hal_sense.h: a const function table
 * plus a context, non-blocking, bounded, interrupt-safe, no allocation.
 */
#ifndef FJA_HAL_CAN_H
#define FJA_HAL_CAN_H

#include <stdbool.h>
#include <stdint.h>

#include "fja_err.h"

#ifdef __cplusplus
extern "C" {
#endif

/** A classical CAN frame (11-bit or 29-bit identifier, up to 8 data bytes). */
typedef struct {
    uint32_t id;   /**< identifier, without flag bits */
    bool extended; /**< 29-bit identifier */
    bool rtr;      /**< remote transmission request */
    uint8_t dlc;   /**< data length code, 0..8 */
    uint8_t data[8];
} fja_hal_can_frame_t;

/** Fault-confinement state of the controller on its bus. */
typedef enum {
    FJA_HAL_CAN_ERROR_ACTIVE = 0,  /**< both error counters below 96: normal */
    FJA_HAL_CAN_ERROR_WARNING = 1, /**< a counter at 96 or more */
    FJA_HAL_CAN_ERROR_PASSIVE = 2, /**< a counter at 128 or more: may not signal errors */
    FJA_HAL_CAN_BUS_OFF = 3,       /**< transmit counter past 255: off the bus */
    FJA_HAL_CAN_STOPPED = 4        /**< the interface is down or not started */
} fja_hal_can_state_t;

/** Bus state and counters. */
typedef struct {
    fja_hal_can_state_t state;
    uint16_t tx_errors;   /**< transmit error counter (TEC) */
    uint16_t rx_errors;   /**< receive error counter (REC) */
    uint32_t rx_overruns; /**< frames lost because the receive queue was full */
} fja_hal_can_status_t;

typedef struct {
    /**
     * Queue one frame for transmission.
     * @retval FJA_OK queued
     * @retval FJA_ERR_HAL_ARG not a valid frame (dlc above 8, id too long)
     * @retval FJA_ERR_HAL_FULL the queue is full, frame dropped
     * @retval FJA_ERR_HAL_NOT_READY the port is not open
     * @retval FJA_ERR_HAL_IO the controller or the bus reported an error
     */
    int (*send)(void *ctx, const fja_hal_can_frame_t *frame);
    /**
     * Take one received frame.
     * @retval FJA_OK *frame holds it
     * @retval FJA_ERR_HAL_EMPTY none is waiting
     * @retval FJA_ERR_HAL_NOT_READY the port is not open
     * @retval FJA_ERR_HAL_IO the controller or the bus reported an error
     */
    int (*receive)(void *ctx, fja_hal_can_frame_t *frame);
    /**
     * The bus state and counters.
     * @retval FJA_OK *status filled
     * @retval FJA_ERR_HAL_IO they cannot be read
     */
    int (*status)(void *ctx, fja_hal_can_status_t *status);
} fja_hal_can_api_t;

/** A bound CAN port. */
typedef struct {
    const fja_hal_can_api_t *api;
    void *ctx;
} fja_hal_can_t;

#ifdef __cplusplus
}
#endif

#endif /* FJA_HAL_CAN_H */
