// SPDX-License-Identifier: Apache-2.0
/*
 * fja_hal_fake.h - a recording fake of fja_hal.h for unit tests.
 *
 * Provides all three parts (sensing/actuation, CAN port, clock) against one
 * fja_hal_fake_t; fja_hal_fake_bind() composes them into an fja_hal_t.
 *
 * The test sets what the hardware would report (encoder readings, their
 * validity and sequence numbers, received CAN frames, injected return
 * codes) by writing the fields of struct fja_hal or through the helpers
 * below, runs the code under test, and reads back everything the code did:
 * every current command, every transmitted frame and every fault-output
 * call, in order.  Nothing is scripted: the fake never fails a call unless
 * the test set the corresponding *_rc field, and it never checks the
 * caller's behaviour itself.
 *
 * The struct is public so that a test can allocate it statically (no
 * allocation here).  Several contexts are independent: one per joint.
 *
 * Logs hold the first FJA_HAL_FAKE_LOG_MAX calls; the *_calls counters keep
 * counting past that, so a test can tell a full log from a silent code.
 */
#ifndef FJA_HAL_FAKE_H
#define FJA_HAL_FAKE_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "fja_hal.h"

#ifdef __cplusplus
extern "C" {
#endif

#define FJA_HAL_FAKE_LOG_MAX 4096u
#define FJA_HAL_FAKE_TX_MAX  512u
#define FJA_HAL_FAKE_RX_MAX  64u

typedef struct fja_hal_fake {
    bool ready; /**< set by fja_hal_fake_init; NOT_READY otherwise */

    /* What the encoders report (the test writes these). */
    fja_hal_encoder_t motor;
    fja_hal_encoder_t joint;
    int read_rc; /**< != 0: read_encoders returns it, readings invalid */
    uint32_t read_calls;

    /* Current commands (recorded). */
    int set_current_rc; /**< != 0: set_current returns it (and records 0 A applied) */
    float current_a[FJA_HAL_FAKE_LOG_MAX]; /**< current applied per call */
    uint32_t current_calls;
    float last_current_a;      /**< applied by the last call (0 for a rejected value) */
    uint32_t current_rejected; /**< calls with a non-finite value (ERR_ARG) */

    /* The sensing part's named fault (the test sets it): reported by every
     * fault query while sense_fault_on. */
    bool sense_fault_on;
    fja_hal_sense_fault_t sense_fault;
    uint32_t sense_fault_calls; /**< fault queries */
    uint32_t sense_fault_after; /**< read_calls at the last fault query */

    /* Fault output (recorded). */
    bool fault_output[FJA_HAL_FAKE_LOG_MAX];
    uint32_t fault_output_calls;
    bool last_fault_output;

    /* Time (the test sets it).  Each read returns time_us and then adds
     * time_step_us to it (init: 1000, one 1 kHz tick per read; 0 freezes
     * the clock), so code that reads the clock once per tick sees ticks on
     * time unless the test says otherwise. */
    uint64_t time_us;
    uint32_t time_step_us;
    uint32_t time_calls;

    /* Received frames, FIFO (the test queues them). */
    fja_hal_can_frame_t rx[FJA_HAL_FAKE_RX_MAX];
    uint32_t rx_head;
    uint32_t rx_count; /**< frames still waiting */
    int receive_rc;    /**< != 0: can_receive returns it instead of a frame */
    uint32_t receive_calls;

    /* Transmitted frames (recorded). */
    int send_rc; /**< != 0: can_send returns it and drops the frame */
    fja_hal_can_frame_t tx[FJA_HAL_FAKE_TX_MAX];
    uint32_t tx_count;   /**< frames accepted (logged while < FJA_HAL_FAKE_TX_MAX) */
    uint32_t tx_dropped; /**< frames refused because send_rc was set */

    /* Bus state (the test sets it). */
    fja_hal_can_status_t can_status; /**< what the status call reports */
    int status_rc;                   /**< != 0: the status call returns it */
    uint32_t status_calls;
} fja_hal_fake_t;

/** Clear everything; both encoders valid at raw 0, seq 0; bus error-active. */
void fja_hal_fake_init(fja_hal_fake_t *fake);

/** Bind all three parts of fake into *hal. */
void fja_hal_fake_bind(fja_hal_fake_t *fake, fja_hal_t *hal);

/** Report new samples: set both raws, mark them valid and advance both seqs. */
void fja_hal_fake_set_encoders(fja_hal_fake_t *fake, uint32_t motor_raw, uint32_t joint_raw);

/**
 * Queue one received frame; 0 or FJA_ERR_HAL_FULL.
 * @retval FJA_OK queued
 * @retval FJA_ERR_HAL_ARG fake or frame is NULL
 * @retval FJA_ERR_HAL_FULL FJA_HAL_FAKE_RX_MAX frames wait already
 */
int fja_hal_fake_queue_rx(fja_hal_fake_t *fake, const fja_hal_can_frame_t *frame);

/** Forget the recorded tx frames (keeps everything else). */
void fja_hal_fake_clear_tx(fja_hal_fake_t *fake);

/** The i-th recorded tx frame, or NULL past the end of the log. */
const fja_hal_can_frame_t *fja_hal_fake_tx(const fja_hal_fake_t *fake, uint32_t i);

#ifdef __cplusplus
}
#endif

#endif /* FJA_HAL_FAKE_H */
