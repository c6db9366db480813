// SPDX-License-Identifier: Apache-2.0
/*
 * fja_hal_sense.h - HAL part: sensing and actuation.
 *
 * What the power stage and its sensors give the controller: the two
 * encoders (motor and joint), the motor current command, and the driver's
 * enable line, which the firmware drives as a fault output.  On the MCU
 * these are timers, SPI and a DAC/PWM on one board; over CAN they are a
 * dual-encoder drive reached through the drive link; on the host they are
 * the plant simulator or a recording fake.
 *
 * Shape: a const table of functions (fja_hal_sense_api_t, one per backend,
 * may live in flash) and the backend's context, bound together in
 * fja_hal_sense_t.  Every function takes the context first.  All functions
 * are non-blocking, bounded and safe from the 1 kHz control interrupt; none
 * allocates.  Return codes are fja_err_t.
 */
#ifndef FJA_HAL_SENSE_H
#define FJA_HAL_SENSE_H

#include <stdbool.h>
#include <stdint.h>

#include "fja_err.h"

#ifdef __cplusplus
extern "C" {
#endif

/**
 * One encoder reading, latched at the start of the control tick.
 *
 * raw: the counter as the encoder delivers it, in [0, modulus) where the
 *      modulus is a property of the encoder (fja_app_cfg_t says it: 2^32 for
 *      the motor's free-running quadrature counter, 16384 for the 14-bit
 *      absolute joint encoder).  The application unwraps it.
 * seq: incremented by the backend each time the encoder delivers a new
 *      sample.  A seq that stops moving means a stale encoder.
 * valid: false when the backend knows the reading is bad (CRC or parity
 *      error, magnet out of range, bus error).  The application faults on it.
 * latch_us: when the sample was latched, on the clock part's time base
 *      (fja_hal_clock.h), so a latency from latch to command can be seen.
 *      A backend whose sample comes from elsewhere (a drive over CAN)
 *      reports the time its frame arrived.
 *
 * Sample age.  The controller takes both readings of a tick to be of one
 * instant.  Where a transport latches the two encoders at different
 * instants, the difference is declared, not measured per tick: each
 * encoder's age before the tick's instant, in us, is a parameter of the
 * controller's configuration (ctrl.motor_age_us, ctrl.joint_age_us:
 * fja_ctrl.h, docs/parameters.md), 0 by default, and fja_ctrl_step
 * carries the older angle to the newer one's instant.  A program that
 * composes a part whose ages are fixed by its transport writes them into
 * the configuration before fja_app_init, as it writes the transport delay
 * (ctrl.design.delay_ticks); for a part that cannot know them (a drive
 * whose two encoders latch at instants its datasheet gives) the stored
 * parameters stand.  The parts here:
 *   - the board (hal/stm32f405): both read one after the other at the
 *     start of the tick, a few us apart: 0 and 0;
 *   - the drive link (hal/drive): the drive latches both encoders of one
 *     ENC frame at once: equal ages, 0 and 0 (tools/node writes them);
 *   - CiA 402 (hal/cia402): both positions travel in TPDO1, latched by the
 *     drive at the SYNC that opens the tick: 0 and 0
 *     (fja_hal_cia402_sample_ages; tools/node writes them);
 *   - the simulator (hal/sim): both at the tick, unless the plant is told
 *     to latch one older (host_sim's plant_motor_age_us,
 *     plant_joint_age_us), the case the parameters are there for.
 */
typedef struct {
    uint32_t raw;
    uint16_t seq;
    bool valid;
    uint64_t latch_us;
} fja_hal_encoder_t;

/**
 * A fault the sensing part names itself (fja_hal_sense_api_t.fault): what a
 * part that reaches its power stage over a link knows better than "the
 * readings are invalid" or "the current was refused", such as a drive's own
 * emergency or its link's loss.
 *
 * cause: a fault cause code of firmware/common/fja_fault.h (the FAULT
 *        frame's byte 0), in practice the drive causes FJA_FAULT_DRIVE_*
 *        (20..23); the application latches exactly that cause.  A code
 *        that is no cause there is latched as FJA_FAULT_SENSOR with the
 *        code as its value.
 * value: the FAULT frame's value for that cause, as fja_fault.h's table
 *        defines it (for example an EMCY's code << 8 | error register).
 */
typedef struct {
    uint8_t cause;
    float value;
} fja_hal_sense_fault_t;

typedef struct {
    /**
     * Both encoders as latched at this tick.  FJA_OK, or FJA_ERR_HAL_IO
     * when the readout itself failed (both readings are then marked
     * invalid).  Cost: a few register reads or a copy.
     * @retval FJA_OK read (each reading has its own valid flag)
     * @retval FJA_ERR_HAL_IO the readout failed, both marked invalid
     */
    int (*read_encoders)(void *ctx, fja_hal_encoder_t *motor, fja_hal_encoder_t *joint);
    /**
     * Motor current in amperes (motor side, positive drives the output angle
     * positive), applied when the step ends and held until the next call
     * (zero-order hold).  The backend clamps to its own hardware limit; the
     * firmware has already clamped to its configured limit.  A non-finite
     * value is rejected with FJA_ERR_HAL_ARG and the backend applies zero.
     * @retval FJA_OK commanded
     * @retval FJA_ERR_HAL_ARG not finite: zero applied
     * @retval FJA_ERR_HAL_IO the driver or its link failed
     */
    int (*set_current)(void *ctx, float current_a);
    /**
     * The driver's enable line, driven as a fault output: active = true
     * disables the power stage independently of the current command.
     */
    void (*set_fault_output)(void *ctx, bool active);
    /**
     * Optional: NULL for a part that names no faults of its own (its
     * problems show as invalid readings or a refused current).  The fault
     * that stands at this tick, if any: true and *fault filled while one
     * stands (latched in the part until its own clear, or found in this
     * tick's reading), false and *fault untouched while none does.  The
     * application calls it once per tick, right after read_encoders, and
     * latches fault->cause on that tick with zero current (fja_app.h,
     * "Supervision"); while the part keeps reporting it, CLEAR_FAULT does
     * not clear it.  When several stand the part reports one (its first).
     * Cost: a copy.
     */
    bool (*fault)(void *ctx, fja_hal_sense_fault_t *fault);
    /**
     * Optional: NULL for a part whose transport delay is not measured.
     * The transport delay of the current command as measured at this
     * tick, in ticks: a command computed from the readings latched at tick
     * n took effect at tick n + *ticks (0: within the tick of the readings
     * it answered).  True and *ticks filled when this tick's reading says
     * it (a link that reports which latch the command it applied answered,
     * or a protocol that fixes the delay), false and *ticks untouched when
     * it is not known at this tick (nothing was applied since the previous
     * latch, no new reading).  The application calls it once per tick,
     * after read_encoders, and compares it with the delay its design
     * declares (ctrl.design.delay_ticks): a mismatch on
     * FJA_APP_DELAY_MISMATCH_TICKS consecutive known ticks latches
     * DELAY_MISMATCH (fja_app.h, "Supervision").  The board leaves it NULL
     * (its current is written in the tick that computed it: zero by
     * construction), and so does the simulator (its delay is the one the
     * plant models, measured by nothing).  Cost: a copy.
     */
    bool (*delay)(void *ctx, uint8_t *ticks);
} fja_hal_sense_api_t;

/** A bound sensing/actuation part: its functions and its context. */
typedef struct {
    const fja_hal_sense_api_t *api;
    void *ctx;
} fja_hal_sense_t;

#ifdef __cplusplus
}
#endif

#endif /* FJA_HAL_SENSE_H */
