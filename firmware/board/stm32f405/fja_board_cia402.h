// SPDX-License-Identifier: Apache-2.0
/*
 * fja_board_cia402.h - the board's sensing and actuation over a CiA 402
 * drive (hal/cia402) instead of the local encoders and PWM: the composition
 * that the CiA 402 image (main_cia402.c) and its PIL variant
 * (main_pil402.c) run, in place of tools/node's joint on Linux.
 *
 * One CAN port carries both protocols (the identifier plan of
 * docs/can-protocol.md): the command protocol in 29-bit frames, CANopen in
 * 11-bit frames.  Every tick, before the application's step
 * (fja_board_cia402_before_step, a fja_board.h step hook) the frames that
 * came in since the last tick are taken off the port in arrival order:
 * standard frames go to the drive part (fja_hal_cia402_on_frame), extended
 * ones into the application's own receive ring, with two rules of the
 * Linux node's joint (tools/node/node_joint.h): a CLEAR_FAULT for this node
 * (or the broadcast node) also clears the part's latched fault, and a stop
 * (fja_can_is_stop) supersedes what waits before it.
 *
 * The tick, with the exchange on the bus (this node is the SYNC producer):
 *
 *   TIM4 tick n:  take frames (TPDO1/TPDO2 of SYNC n-1, heartbeats, commands)
 *                 fja_app_step on that cycle's reading
 *                 allow_enable(mode != DISABLED), RPDO1 (command n)
 *                 fja_hal_cia402_step(1 ms), SYNC n    -> the drive applies
 *                                                         command n, latches
 *   (the drive answers with TPDO1/TPDO2 during the rest of the period)
 *
 * The application's frames of a tick go out first (its step sends them),
 * and at most FJA_BOARD_CIA402_APP_FRAMES of them: bxCAN has three
 * transmit mailboxes and no queue behind them, and the RPDO1 and the SYNC
 * of the tick need two.  A further frame of the application is refused
 * FULL, as a full port refuses it: the application keeps a FAULT event and
 * the STATUS bits for its next tick and counts the refusal
 * (can_tx_dropped; app_refused here).  The share assumes the mailboxes
 * empty at the tick's start: the last tick's three frames take at most
 * about 450 us at 1 Mbit/s.
 *
 * The bus sees SYNC, TPDOs, RPDO, SYNC, ... as in the Linux node's tick;
 * only the point where the MCU's tick starts is drawn after the TPDOs
 * instead of before the SYNC, so no tick waits for a frame.  The reading is
 * latched at SYNC n-1 and its command applied at SYNC n: one tick of
 * transport delay, fja_hal_cia402_delay_ticks(), declared to the controller
 * by fja_board_cia402_app_cfg.  The RPDO must leave before the SYNC: the
 * image puts the bxCAN transmit mailboxes in FIFO order (MCR.TXFP).
 *
 * The application steps only on a tick whose cycle began with a SYNC while
 * the part is RUNNING (during the start-up it does not step, as on the
 * Linux node), and on every tick once the start-up FAILED (its readings
 * invalid, its current refused: the application latches its faults and
 * reports them over CAN).  The application's clock is cycles stepped times
 * the SYNC period: this node is the time master.
 *
 * No hardware include, no allocation: builds for the host and the target.
 */
#ifndef FJA_BOARD_CIA402_H
#define FJA_BOARD_CIA402_H

#include <stdbool.h>
#include <stdint.h>

#include "fja_app.h"
#include "fja_board.h"
#include "fja_can_ring.h"
#include "fja_hal.h"
#include "fja_hal_cia402.h"

#ifdef __cplusplus
extern "C" {
#endif

/** The application's frames a tick sends at most: bxCAN's three transmit
 * mailboxes, less RPDO1 and SYNC (see the header comment). */
#define FJA_BOARD_CIA402_APP_FRAMES 1u

typedef struct {
    fja_hal_cia402_t part;
    fja_hal_can_t bus;    /**< the board's CAN port: both protocols */
    fja_can_ring_t cmd;   /**< command-protocol frames for the application */
    fja_hal_t hal;        /**< what the application sees: part, command port, clock */
    fja_app_t *app;       /**< for the enable rule (its mode) */
    uint8_t node;         /**< the command protocol's node id */
    uint64_t cycles;      /**< cycles stepped since init: the application's time */
    bool stepped;         /**< the current tick stepped the application on a cycle */
    uint32_t cmd_dropped; /**< command frames a full ring refused or a stop superseded */
    uint32_t drive_frames, other_frames; /**< standard frames taken / not the drive's */
    uint8_t app_frames;                  /**< the application's frames sent this tick */
    uint32_t app_refused;                /**< the application's frames refused beyond its share */
} fja_board_cia402_t;

/**
 * The application's configuration for a drive of dcfg (as the Linux node's
 * joint sets it): motor encoder modulus 2^32 with motor_cpr x gear_ratio
 * counts per output revolution, joint encoder modulus and counts joint_cpr,
 * both direction +1 (the part applies the signs), the zero offsets kept,
 * the declared delay fja_hal_cia402_delay_ticks(), can_node_id = node,
 * the joint's stuck-value check off (joint_stuck_readings 0: the drive's
 * positions, whose noise the board does not know).
 */
void fja_board_cia402_app_cfg(fja_app_cfg_t *cfg, const fja_hal_cia402_cfg_t *dcfg, uint8_t node);

/**
 * The PIL variant's application configuration before
 * fja_board_cia402_app_cfg: the firmware's defaults with telemetry every 10
 * ticks and a command watchdog of 100 ticks, the options the Linux node's
 * joint runs with (fja_vdrive --in-process builds the same).
 */
void fja_board_cia402_pil_params(fja_app_cfg_t *cfg);

/**
 * Bind the part (dcfg, on bus) and the application's HAL in *b; the part
 * IDLE.  Initialise the application on fja_board_cia402_app_cfg's
 * configuration and give it b->hal, then fja_board_cia402_attach and
 * fja_board_cia402_start.  FJA_OK or FJA_ERR_HAL_ARG (NULL, dcfg refused).
 * b holds pointers into itself: do not copy it.
 * @retval FJA_OK bound, the part IDLE
 * @retval FJA_ERR_HAL_ARG b, dcfg or a port function NULL, or dcfg refused (fja_hal_cia402_init)
 */
int fja_board_cia402_init(fja_board_cia402_t *b, const fja_hal_cia402_cfg_t *dcfg,
                          fja_hal_can_t bus, uint8_t node);

/** The application the enable rule reads (its mode). */
void fja_board_cia402_attach(fja_board_cia402_t *b, fja_app_t *app);

/**
 * Begin the drive's start-up (NMT reset communication out).  The part's result.
 * @retval FJA_OK the NMT reset communication is out
 * @retval FJA_ERR_HAL_FULL the bus port's send failed: queue full (the part FAILED)
 * @retval FJA_ERR_HAL_NOT_READY the bus port's send failed: not open (the part FAILED)
 * @retval FJA_ERR_HAL_IO the bus port's send failed: a controller or bus error (the part FAILED)
 */
int fja_board_cia402_start(fja_board_cia402_t *b);

/** Take every frame waiting on the bus port (see the header comment). */
void fja_board_cia402_take_frames(fja_board_cia402_t *b);

/**
 * Step hook before fja_app_step (arg: the fja_board_cia402_t): take the
 * frames; true when the application is to step (a cycle open while
 * RUNNING, or FAILED).  Interrupt context (the tick).
 */
bool fja_board_cia402_before_step(void *arg);

/**
 * Step hook after fja_app_step: the enable rule and RPDO1 when the tick
 * stepped on a cycle, the part's timers by one SYNC period, then SYNC of
 * the next cycle while RUNNING.  Interrupt context (the tick).
 */
void fja_board_cia402_after_step(void *arg);

/** The two above as the board's step hooks (fja_board_set_step_hooks). */
extern const fja_board_step_hooks_t fja_board_cia402_hooks;

/**
 * Outside the ticks (the PIL's start-up exchanges): take the frames,
 * advance the part by elapsed_ms and, once it is RUNNING with no cycle
 * open, send the first SYNC.  Returns the phase.
 */
fja_hal_cia402_phase_t fja_board_cia402_service(fja_board_cia402_t *b, uint32_t elapsed_ms);

#ifdef __cplusplus
}
#endif

#endif /* FJA_BOARD_CIA402_H */
