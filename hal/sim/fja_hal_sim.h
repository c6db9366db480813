// SPDX-License-Identifier: Apache-2.0
/*
 * fja_hal_sim.h - the HAL backend of the host plant simulator.
 *
 * Provides all three parts of fja_hal.h (sensing/actuation, a CAN port, a
 * clock) against a sim_plant_t (host_sim/plant/sim_plant.h), for closed-loop runs
 * of the real application step on the host.  Each part can also be bound
 * alone (fja_hal_sim_sense() etc.), e.g. the simulated plant with a real
 * SocketCAN command port.  One tick of the simulation loop is:
 *
 *   fja_hal_sim_latch(sim);              encoders latched, seq++, time += tick
 *   fja_app_step(app, &hal);             the firmware, through the bound parts
 *   i = fja_hal_sim_applied_current(sim);
 *   sim_plant_step(plant, i);            plant integrates one tick (ZOH)
 *
 * State (all in fja_hal_sim_t, owned by the caller, no allocation):
 *   - the plant pointer, the latched encoder readings and their seq;
 *   - the last commanded current (fja_hal_set_current) and the fault output;
 *     while the fault output is active the applied current is zero, as a
 *     driver-disable line would make it;
 *   - time in microseconds, advanced by tick_us at every latch;
 *   - two CAN rings of FJA_HAL_SIM_CAN_QUEUE_LEN frames: rx (a test injects,
 *     the firmware receives) and tx (the firmware sends, a test takes);
 *   - fault injection for tests: an encoder reported invalid, an encoder
 *     frozen (raw and seq stop moving), the whole readout failing (IO), and
 *     the CAN port's reported bus state (fja_hal_sim_set_can_status).
 *
 * The sensing part measures no transport delay (its delay query is NULL):
 * the delay the simulator applies (sim_loop.h's delay line, P5's undeclared
 * ticks among them) is the plant's, which nothing in the firmware sees, as
 * on a drive that reports none.
 *
 * The HAL functions themselves are cheap and never block.  The sim-side
 * functions below are for the host loop and tests only (thread context).
 */
#ifndef FJA_HAL_SIM_H
#define FJA_HAL_SIM_H

#include <stdbool.h>
#include <stdint.h>

#include "fja_hal.h"
#include "sim_plant.h"

#ifdef __cplusplus
extern "C" {
#endif

#define FJA_HAL_SIM_CAN_QUEUE_LEN 32u

/** Which encoder a fault injection refers to. */
typedef enum { FJA_HAL_SIM_ENC_MOTOR = 0, FJA_HAL_SIM_ENC_JOINT = 1 } fja_hal_sim_enc_t;

/** Injected encoder behaviour. */
typedef enum {
    FJA_HAL_SIM_ENC_OK = 0,      /**< normal: latched plant reading, valid */
    FJA_HAL_SIM_ENC_INVALID = 1, /**< reading delivered with valid = false */
    FJA_HAL_SIM_ENC_FROZEN = 2   /**< raw and seq stop at their last values (stale) */
} fja_hal_sim_enc_fault_t;

/** A ring of CAN frames. */
typedef struct {
    fja_hal_can_frame_t frames[FJA_HAL_SIM_CAN_QUEUE_LEN];
    uint32_t head;    /**< index of the oldest frame */
    uint32_t count;   /**< frames waiting */
    uint32_t dropped; /**< frames refused because the ring was full */
} fja_hal_sim_queue_t;

/** The simulator's HAL context (all three parts share it). */
typedef struct fja_hal_sim {
    sim_plant_t *plant;
    bool ready;
    uint32_t tick_us;
    uint64_t time_us;
    fja_hal_encoder_t motor; /**< latched at the last fja_hal_sim_latch */
    fja_hal_encoder_t joint;
    fja_hal_sim_enc_fault_t motor_fault;
    fja_hal_sim_enc_fault_t joint_fault;
    bool read_error;     /**< fja_hal_read_encoders returns FJA_ERR_HAL_IO */
    float current_cmd_a; /**< last fja_hal_set_current (0 after a rejected value) */
    uint32_t set_current_calls;
    uint32_t set_current_rejected;
    bool fault_output;
    fja_hal_sim_queue_t rx;
    fja_hal_sim_queue_t tx;
    fja_hal_can_status_t can_status; /**< what the CAN part reports (tests set it) */
} fja_hal_sim_t;

/**
 * Bind the HAL to a plant; tick_us > 0 is the control period.  Latches the
 * encoders once (seq 0) so a reading is available before the first tick.
 * Returns FJA_OK or FJA_ERR_HAL_ARG.
 * @retval FJA_OK bound, encoders latched
 * @retval FJA_ERR_HAL_ARG sim or plant is NULL, or tick_us is 0
 */
int fja_hal_sim_init(fja_hal_sim_t *sim, sim_plant_t *plant, uint32_t tick_us);

/**
 * Tick boundary: advance time, latch both encoders from the plant's present
 * state at that time (latch_us), advance seq (unless frozen).  Call once per tick, before
 * fja_app_step.
 */
void fja_hal_sim_latch(fja_hal_sim_t *sim);

/** The three parts of this backend, bound to sim. */
fja_hal_sense_t fja_hal_sim_sense(fja_hal_sim_t *sim);
fja_hal_can_t fja_hal_sim_can(fja_hal_sim_t *sim);
fja_hal_clock_t fja_hal_sim_clock(fja_hal_sim_t *sim);

/** Bind all three parts of sim into *hal. */
void fja_hal_sim_bind(fja_hal_sim_t *sim, fja_hal_t *hal);

/** Set the bus state and counters the CAN part reports (default: error-active, 0). */
void fja_hal_sim_set_can_status(fja_hal_sim_t *sim, const fja_hal_can_status_t *status);

/** Current the power stage applies now: the command, or 0 while the fault output is active. */
float fja_hal_sim_applied_current(const fja_hal_sim_t *sim);

/**
 * Put a frame in the receive ring (as if it came off the bus); FJA_ERR_HAL_FULL when full.
 * @retval FJA_OK queued
 * @retval FJA_ERR_HAL_ARG sim or frame is NULL, or not a valid frame (dlc above 8, id too long)
 * @retval FJA_ERR_HAL_FULL the receive ring is full
 */
int fja_hal_sim_inject_rx(fja_hal_sim_t *sim, const fja_hal_can_frame_t *frame);

/**
 * Take the oldest frame the firmware sent; FJA_ERR_HAL_EMPTY when none.
 * @retval FJA_OK *frame holds it
 * @retval FJA_ERR_HAL_ARG sim or frame is NULL
 * @retval FJA_ERR_HAL_EMPTY no frame waits
 */
int fja_hal_sim_take_tx(fja_hal_sim_t *sim, fja_hal_can_frame_t *frame);

/** Drop every frame waiting in the transmit ring; returns how many. */
uint32_t fja_hal_sim_drain_tx(fja_hal_sim_t *sim);

/** Inject (or clear, with FJA_HAL_SIM_ENC_OK) an encoder fault. */
void fja_hal_sim_set_encoder_fault(fja_hal_sim_t *sim, fja_hal_sim_enc_t which,
                                   fja_hal_sim_enc_fault_t fault);

/** Make fja_hal_read_encoders fail with FJA_ERR_HAL_IO (or stop failing). */
void fja_hal_sim_set_read_error(fja_hal_sim_t *sim, bool fail);

#ifdef __cplusplus
}
#endif

#endif /* FJA_HAL_SIM_H */
