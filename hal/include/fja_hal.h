// SPDX-License-Identifier: Apache-2.0
/*
 * fja_hal.h - the contract between the actuator firmware and the world.
 *
 * The hardware comes in three parts that real hardware really separates,
 * each a const table of functions plus the backend's context (Zephyr's
 * device-API shape), composed at run time:
 *
 *   fja_hal_sense.h  sensing and actuation: the two encoders (each reading
 *                    with its latch time), the current command, the
 *                    driver enable line (fault output)
 *   fja_hal_can.h    a CAN port: send, receive, bus state and error counters
 *   fja_hal_clock.h  a monotonic microsecond clock
 *
 * A program binds one of each into an fja_hal_t and hands it to the
 * application step (firmware/app/fja_app.h).  So the simulated plant can be
 * combined with a real SocketCAN command port, or a SocketCAN drive with a
 * second interface for commands.  Backends, one folder each:
 *
 *   hal/sim        the host plant simulator (host_sim/): all three parts
 *   hal/fake       a recording fake for unit tests: all three parts
 *   hal/socketcan  Linux: a SocketCAN CAN port and a CLOCK_MONOTONIC clock
 *   hal/drive      sensing and actuation over the drive link
 *                  (hal/drive/fja_drive_link.h) through any bound CAN port
 *   hal/cia402     sensing and actuation over a CANopen CiA 402 drive
 *                  through any bound CAN port
 *
 * Nothing in firmware/ knows which backend a part comes from: it calls the
 * inline dispatchers below.  A part whose api is NULL is absent: its
 * functions return FJA_ERR_HAL_NOT_READY (reads mark the encoders invalid,
 * the clock reads 0).
 *
 * Calling rules: every function is non-blocking, bounded in time and safe
 * to call from the 1 kHz control interrupt.  None allocates memory.
 * Return codes: 0 on success or one of the negative fja_err_t values.
 */
#ifndef FJA_HAL_H
#define FJA_HAL_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "fja_err.h"
#include "fja_hal_can.h"
#include "fja_hal_clock.h"
#include "fja_hal_sense.h"

#ifdef __cplusplus
extern "C" {
#endif

/** One joint's hardware: the three parts, bound by the program. */
typedef struct {
    fja_hal_sense_t sense;
    fja_hal_can_t can;
    fja_hal_clock_t clock;
} fja_hal_t;

/**
 * Read both encoders (fja_hal_sense_api_t.read_encoders).
 * @retval FJA_OK both read (each still has its own valid flag)
 * @retval FJA_ERR_HAL_ARG hal, motor or joint is NULL
 * @retval FJA_ERR_HAL_NOT_READY no sensing part (both marked invalid)
 * @retval FJA_ERR_HAL_IO the backend's readout failed
 */
static inline int fja_hal_read_encoders(const fja_hal_t *hal, fja_hal_encoder_t *motor,
                                        fja_hal_encoder_t *joint)
{
    if (hal == NULL || motor == NULL || joint == NULL) {
        return FJA_ERR_HAL_ARG;
    }
    if (hal->sense.api == NULL) {
        motor->valid = false;
        joint->valid = false;
        return FJA_ERR_HAL_NOT_READY;
    }
    return hal->sense.api->read_encoders(hal->sense.ctx, motor, joint);
}

/**
 * Command the motor current (fja_hal_sense_api_t.set_current).
 * @retval FJA_OK commanded
 * @retval FJA_ERR_HAL_ARG hal is NULL, or the backend refused the value
 * @retval FJA_ERR_HAL_NOT_READY no sensing part
 * @retval FJA_ERR_HAL_IO the driver or the link failed
 */
static inline int fja_hal_set_current(const fja_hal_t *hal, float current_a)
{
    if (hal == NULL) {
        return FJA_ERR_HAL_ARG;
    }
    if (hal->sense.api == NULL) {
        return FJA_ERR_HAL_NOT_READY;
    }
    return hal->sense.api->set_current(hal->sense.ctx, current_a);
}

/** Drive the fault output (fja_hal_sense_api_t.set_fault_output). */
static inline void fja_hal_set_fault_output(const fja_hal_t *hal, bool active)
{
    if (hal != NULL && hal->sense.api != NULL) {
        hal->sense.api->set_fault_output(hal->sense.ctx, active);
    }
}

/**
 * The fault the sensing part names at this tick (fja_hal_sense_api_t.fault).
 * true and *fault filled while one stands; false when none does, or the part
 * names none (no sensing part, or its fault is NULL), or hal or fault is NULL.
 */
static inline bool fja_hal_sense_fault(const fja_hal_t *hal, fja_hal_sense_fault_t *fault)
{
    if (hal == NULL || fault == NULL || hal->sense.api == NULL || hal->sense.api->fault == NULL) {
        return false;
    }
    return hal->sense.api->fault(hal->sense.ctx, fault);
}

/**
 * The transport delay the sensing part measured at this tick, in ticks
 * (fja_hal_sense_api_t.delay).  true and *ticks filled when known; false
 * when not known at this tick, or the part measures none (no sensing part,
 * or its delay is NULL), or hal or ticks is NULL.
 */
static inline bool fja_hal_sense_delay(const fja_hal_t *hal, uint8_t *ticks)
{
    if (hal == NULL || ticks == NULL || hal->sense.api == NULL || hal->sense.api->delay == NULL) {
        return false;
    }
    return hal->sense.api->delay(hal->sense.ctx, ticks);
}

/** Monotonic time in microseconds (fja_hal_clock_api_t.now_us); 0 without a clock. */
static inline uint64_t fja_hal_time_us(const fja_hal_t *hal)
{
    if (hal == NULL || hal->clock.api == NULL) {
        return 0u;
    }
    return hal->clock.api->now_us(hal->clock.ctx);
}

/**
 * Queue one frame (fja_hal_can_api_t.send).
 * @retval FJA_OK queued
 * @retval FJA_ERR_HAL_ARG hal or frame is NULL, or the frame is not valid
 * @retval FJA_ERR_HAL_NOT_READY no CAN part, or the port is not open
 * @retval FJA_ERR_HAL_FULL transmit queue full, frame dropped
 * @retval FJA_ERR_HAL_IO the controller or the bus reported an error
 */
static inline int fja_hal_can_send(const fja_hal_t *hal, const fja_hal_can_frame_t *frame)
{
    if (hal == NULL || frame == NULL) {
        return FJA_ERR_HAL_ARG;
    }
    if (hal->can.api == NULL) {
        return FJA_ERR_HAL_NOT_READY;
    }
    return hal->can.api->send(hal->can.ctx, frame);
}

/**
 * Take one received frame (fja_hal_can_api_t.receive).
 * @retval FJA_OK *frame holds it
 * @retval FJA_ERR_HAL_ARG hal or frame is NULL
 * @retval FJA_ERR_HAL_NOT_READY no CAN part, or the port is not open
 * @retval FJA_ERR_HAL_EMPTY no frame waiting
 * @retval FJA_ERR_HAL_IO the controller or the bus reported an error
 */
static inline int fja_hal_can_receive(const fja_hal_t *hal, fja_hal_can_frame_t *frame)
{
    if (hal == NULL || frame == NULL) {
        return FJA_ERR_HAL_ARG;
    }
    if (hal->can.api == NULL) {
        return FJA_ERR_HAL_NOT_READY;
    }
    return hal->can.api->receive(hal->can.ctx, frame);
}

/**
 * Bus state and error counters (fja_hal_can_api_t.status).
 * @retval FJA_OK *status filled
 * @retval FJA_ERR_HAL_ARG hal or status is NULL
 * @retval FJA_ERR_HAL_NOT_READY no CAN part (state STOPPED)
 */
static inline int fja_hal_can_status(const fja_hal_t *hal, fja_hal_can_status_t *status)
{
    if (hal == NULL || status == NULL) {
        return FJA_ERR_HAL_ARG;
    }
    if (hal->can.api == NULL) {
        status->state = FJA_HAL_CAN_STOPPED;
        return FJA_ERR_HAL_NOT_READY;
    }
    return hal->can.api->status(hal->can.ctx, status);
}

#ifdef __cplusplus
}
#endif

#endif /* FJA_HAL_H */
