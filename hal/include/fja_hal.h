/*
 * fja_hal.h - the one contract between the actuator firmware and the world.
 *
 * The application step (firmware/app/fja_app.h) needs exactly this from the
 * hardware: the two encoders, the motor current command, a monotonic time
 * base, CAN send/receive and a fault output.  Each backend implements every
 * function below in one file and is built as its own static library:
 *
 *   hal/sim   the host plant simulator (host_sim/), for closed-loop tests
 *   hal/fake  a recording fake for unit tests of the application step
 *   (later)   the MCU peripherals, and Linux SocketCAN
 *
 * The backend is chosen at link time (CMake cache variable FJA_HAL_BACKEND);
 * nothing outside hal/ tests which backend is present.
 *
 * Context: every function takes the backend's own context, so several joints
 * run side by side.  The context type is defined by each backend; the
 * firmware only ever holds a pointer to it.
 *
 * Calling rules: all functions are non-blocking, bounded in time and safe to
 * call from the 1 kHz control interrupt.  None allocates memory.
 *
 * Return codes: 0 on success or one of the negative fja_hal_err_t values.
 */
#ifndef FJA_HAL_H
#define FJA_HAL_H

#include <stdbool.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/** Every code a HAL function may return. */
typedef enum {
    FJA_HAL_OK = 0,
    FJA_HAL_ERR_ARG = -1,     /**< a NULL pointer or a value out of range */
    FJA_HAL_ERR_EMPTY = -2,   /**< hal_can_receive: no frame waiting */
    FJA_HAL_ERR_FULL = -3,    /**< hal_can_send: transmit queue full, frame dropped */
    FJA_HAL_ERR_IO = -4,      /**< the peripheral or the bus reported an error */
    FJA_HAL_ERR_NOT_READY = -5 /**< the backend was not initialised */
} fja_hal_err_t;

/** Backend context; each backend defines the struct. */
typedef struct fja_hal fja_hal_t;

/**
 * One encoder reading, latched at the start of the control tick.
 *
 * raw: the counter as the encoder delivers it, in [0, modulus) where the
 *      modulus is a property of the encoder (fja_app_cfg_t says it: 2^32 for
 *      the motor's free-running quadrature counter, 16384 for the 14-bit
 *      absolute joint encoder).  The application unwraps it.
 * seq: incremented by the backend each time the encoder delivers a new
 *      sample.  A seq that stops moving means a stale encoder.
 * valid: false when the backend knows the reading is bad (CRC error, magnet
 *      out of range, bus error).  The application faults on it.
 */
typedef struct {
    uint32_t raw;
    uint16_t seq;
    bool valid;
} fja_hal_encoder_t;

/** A classical CAN frame (11-bit or 29-bit identifier, up to 8 data bytes). */
typedef struct {
    uint32_t id;      /**< identifier, without flag bits */
    bool extended;    /**< 29-bit identifier */
    bool rtr;         /**< remote transmission request */
    uint8_t dlc;      /**< data length code, 0..8 */
    uint8_t data[8];
} fja_hal_can_frame_t;

/**
 * Read both encoders as latched at this tick.  Returns FJA_HAL_OK, or
 * FJA_HAL_ERR_IO when the readout itself failed (both readings are then
 * marked invalid).  Cost: a few register reads.
 */
int fja_hal_read_encoders(fja_hal_t *hal, fja_hal_encoder_t *motor, fja_hal_encoder_t *joint);

/**
 * Command the motor current in amperes (motor side, positive drives the
 * output angle positive).  The value is applied when the step ends and held
 * until the next call (zero-order hold).  The backend clamps to its own
 * hardware limit; the firmware has already clamped to its configured limit.
 * A non-finite value is rejected with FJA_HAL_ERR_ARG and the backend applies
 * zero current.
 */
int fja_hal_set_current(fja_hal_t *hal, float current_a);

/** Monotonic time in microseconds since the backend started.  Wraps after 584 000 years. */
uint64_t fja_hal_time_us(fja_hal_t *hal);

/** Queue one frame for transmission; FJA_HAL_ERR_FULL when the queue is full. */
int fja_hal_can_send(fja_hal_t *hal, const fja_hal_can_frame_t *frame);

/** Take one received frame, or FJA_HAL_ERR_EMPTY when none is waiting. */
int fja_hal_can_receive(fja_hal_t *hal, fja_hal_can_frame_t *frame);

/**
 * Drive the fault output (a driver-disable line and an indicator on the MCU).
 * active = true disables the power stage independently of the current
 * command.
 */
void fja_hal_set_fault_output(fja_hal_t *hal, bool active);

#ifdef __cplusplus
}
#endif

#endif /* FJA_HAL_H */
