// SPDX-License-Identifier: Apache-2.0
/*
 * fja_hal_drive.h - HAL backend: sensing and actuation over the drive link.
 *
 * The controller's side of hal/drive/fja_drive_link.h.  A sensing /
 * actuation part (fja_hal_sense.h) whose encoder readings come from the
 * drive's ENC frames and whose current goes back in a CUR frame through any
 * bound CAN port (SocketCAN on Linux, bxCAN on an MCU).  No operating
 * system or hardware include: the program feeds it the frames it receives.
 *
 * One tick of a program that serves a joint through a drive:
 *
 *   rc = fja_hal_drive_on_frame(&drv, &frame, now_us);  for every frame received
 *   if (rc == FJA_HAL_DRIVE_TICK) {                     an ENC frame: tick due
 *       fja_app_step(&app, &hal);                       reads ENC, writes current
 *       fja_hal_drive_send_cur(&drv);                   answers its seq
 *   }
 *   rc == FJA_HAL_DRIVE_START: the drive (re)started: fja_app_init again.
 *
 * Readings.  read_encoders delivers the last ENC frame's raw counts and
 * validity bits once; a read with no new ENC frame since the last one (the
 * program stepped because a frame was missing) delivers both encoders
 * invalid with their seq unchanged, so the application latches a sensor
 * fault.  seq is the frame's 8-bit sequence number unwrapped to 16 bits;
 * latch_us is the frame's arrival time (the drive latched it a bus transfer
 * earlier).  A joint raw value is at most 16 bits.
 *
 * Current.  set_current stores the value for send_cur; it refuses it
 * (stores 0 and returns FJA_ERR_HAL_IO: the application latches
 * FJA_FAULT_BIT_EXTERNAL) while the drive reports its watchdog fault, or after
 * fja_hal_drive_raise_conflict;
 * a non-finite value is refused (FJA_ERR_HAL_ARG) and 0 stored
 * (hal/common/fja_hal_link.h, shared with hal/cia402).
 * set_fault_output stores the ENABLE bit of the next CUR (clear = active).
 * Retry.  A CUR the port refuses (its transmit queue full: ENOBUFS, EAGAIN) is
 * kept, counted in cur_send_errors, and fja_hal_drive_retry_cur sends the
 * same frame again, at most FJA_HAL_DRIVE_CUR_RETRIES times (each failure
 * counted in cur_send_errors).  A lock-step drive waits for that answer, so
 * a refused CUR dropped would stall it.  The kept CUR answers the last ENC
 * only: the next valid ENC or START drops it (a newer answer is then due),
 * as do the retries running out or a send_cur of a newer answer; each CUR
 * so never sent is counted in cur_dropped.  A stale CUR is never sent.
 * Delay.  The delay query (fja_hal_sense_api_t.delay) reports the
 * APPLIED field of the ENC that read_encoders delivered at this tick: the
 * ticks from the latch that the CUR the drive applied last answered to the
 * latch before this one.  Not known on a read without a new ENC, when the
 * drive applied no CUR in that interval, and from a version-1 drive (which
 * does not report it).
 * The part names no faults of its own (fja_hal_sense_api_t.fault is NULL):
 * the drive link carries no cause, so a lost link shows as invalid readings
 * (ENC_MOTOR, ENC_JOINT) and the drive's watchdog fault as a refused current
 * (CURRENT_WRITE).
 *
 * State in fja_hal_drive_t, owned by the caller; no allocation, no
 * globals; every function bounded and interrupt-safe.
 */
#ifndef FJA_HAL_DRIVE_H
#define FJA_HAL_DRIVE_H

#include <stdbool.h>
#include <stdint.h>

#include "fja_drive_link.h"
#include "fja_hal.h"

#ifdef __cplusplus
extern "C" {
#endif

/** What fja_hal_drive_on_frame made of a frame (>= 0), or an fja_err_t (< 0). */
enum {
    FJA_HAL_DRIVE_OTHER = 0,      /**< not this drive's ENC or START (left to the caller) */
    FJA_HAL_DRIVE_TICK = 1,       /**< a valid ENC frame: step the joint */
    FJA_HAL_DRIVE_START = 2,      /**< a valid START: re-initialise the joint */
    FJA_HAL_DRIVE_FOREIGN_CUR = 3 /**< a CUR for this drive from another controller: conflict */
};

/** Sends of a refused CUR at most after the first (fja_hal_drive_retry_cur). */
#define FJA_HAL_DRIVE_CUR_RETRIES 200u

typedef struct {
    uint8_t node;         /**< the drive's (and the joint's) node id, 1..63 */
    fja_hal_can_t port;   /**< where CUR frames go */
    fja_dl_enc_t enc;     /**< last valid ENC */
    fja_dl_start_t start; /**< last START (lockstep, delay, watchdog) */
    bool started;         /**< a START or an ENC has been seen */
    bool fresh;           /**< enc not yet read by read_encoders */
    bool delay_known;     /**< the reading of this tick reports the delay (enc.age_ticks) */
    bool pending;         /**< an ENC arrived that has not been answered */
    uint16_t seq16;       /**< enc.seq unwrapped */
    uint8_t seq_prev;
    uint64_t enc_arrival_us;
    float current_a; /**< last set_current (0 after a refused value) */
    bool fault_output;
    bool conflict; /**< another controller answers this drive */
    /* counters */
    uint32_t enc_ok;            /**< valid ENC frames */
    uint32_t frames_bad;        /**< ENC / START frames for this drive that did not decode */
    uint32_t overruns;          /**< an ENC arrived before the previous one was answered */
    uint32_t missed_reads;      /**< reads with no new ENC (deadline steps) */
    uint32_t cur_sent;          /**< CUR frames the port took, retries included */
    uint32_t cur_send_errors;   /**< sends the port refused, retries included */
    uint32_t cur_retried;       /**< CUR frames the port took on a retry */
    uint32_t cur_dropped;       /**< refused CUR frames never sent (see the header comment) */
    int last_send_rc;           /**< fja_err_t of the last failed send */
    fja_hal_can_frame_t unsent; /**< the refused CUR, while unsent_tries != 0 */
    uint8_t unsent_tries;       /**< retries left for it; 0: none waits */
} fja_hal_drive_t;

/**
 * Initialise for drive node (1..63) answering through port.  FJA_OK or FJA_ERR_HAL_ARG.
 * @retval FJA_OK ready
 * @retval FJA_ERR_HAL_ARG d is NULL or node outside 1..63
 */
int fja_hal_drive_init(fja_hal_drive_t *d, uint8_t node, fja_hal_can_t port);

/**
 * Take one received frame; now_us on the program's clock.  Returns one of
 * the FJA_HAL_DRIVE_* values, or a negative fja_err_t for an ENC/START
 * of this drive that did not decode (ignored and counted in frames_bad).
 * An ENC that finds the previous one unanswered counts an overrun.
 * @retval >=0 one of the FJA_HAL_DRIVE_* values (OTHER for a NULL d or frame)
 * @retval FJA_ERR_DL_FORMAT an ENC or START of this drive with RTR, a wrong DLC or a reserved bit
 * set
 * @retval FJA_ERR_RANGE a START with a version or a value out of range
 */
int fja_hal_drive_on_frame(fja_hal_drive_t *d, const fja_hal_can_frame_t *frame, uint64_t now_us);

/**
 * Send the CUR frame that answers the last ENC; the port's fja_err_t.  A
 * refused one is kept for fja_hal_drive_retry_cur.
 * @retval FJA_OK the port took it
 * @retval FJA_ERR_HAL_ARG d is NULL
 * @retval FJA_ERR_HAL_FULL the port refused it: queue full (kept for a retry)
 * @retval FJA_ERR_HAL_NOT_READY the port refused it: not open (kept for a retry)
 * @retval FJA_ERR_HAL_IO the port refused it: a controller or bus error (kept for a retry)
 */
int fja_hal_drive_send_cur(fja_hal_drive_t *d);

/** Whether a refused CUR waits for fja_hal_drive_retry_cur. */
bool fja_hal_drive_cur_unsent(const fja_hal_drive_t *d);

/**
 * Send the refused CUR again, unchanged: FJA_OK when the port took it,
 * FJA_ERR_HAL_EMPTY when none waits, or the port's fja_err_t (it still
 * waits while retries are left; after the last one it is dropped).
 * @retval FJA_OK the port took it
 * @retval FJA_ERR_HAL_EMPTY no refused CUR waits (or d is NULL)
 * @retval FJA_ERR_HAL_FULL the port refused it again: queue full
 * @retval FJA_ERR_HAL_NOT_READY the port refused it again: not open
 * @retval FJA_ERR_HAL_IO the port refused it again: a controller or bus error
 */
int fja_hal_drive_retry_cur(fja_hal_drive_t *d);

/** From now on refuse currents (node id conflict found by the program). */
void fja_hal_drive_raise_conflict(fja_hal_drive_t *d);

/** The sensing / actuation part bound to d. */
fja_hal_sense_t fja_hal_drive_sense(fja_hal_drive_t *d);

#ifdef __cplusplus
}
#endif

#endif /* FJA_HAL_DRIVE_H */
