// SPDX-License-Identifier: Apache-2.0
/*
 * node_joint.h - one joint served by fja_node: the application, its drive
 * on the drive link, and a command port fed from the shared bus.
 *
 * The program reads every frame off the bus and hands it to each joint
 * (node_joint_frame): the joint's drive link frames go to its drive part
 * (hal/drive); command-protocol frames (29-bit) for its node id or the broadcast id, which may
 * be commands, into its receive ring, from which fja_app_step takes them
 * (an acceptance filter, as a CAN controller's: other nodes' and other
 * drives' traffic never reaches the application).  When the drive's ENC frame has arrived,
 * node_joint_step runs fja_app_step and answers with the CUR frame.  No
 * Linux include: the benchmark runs it against a counting port.
 *
 * The composed HAL of a joint: sensing from the drive part, the CAN port a
 * ring (receive) in front of the bus port (send), the program's clock.
 *
 * Stop first.  A stop for the joint (SET_MODE DISABLED to its node or the
 * broadcast node, fja_can_is_stop) supersedes every frame still waiting in
 * its ring: those are dropped, and the stop is the next frame the
 * application takes, so it acts on the next step however many frames came
 * before it (nothing sent before a stop acts after it).  Frames a full
 * ring refuses and frames a stop supersedes are counted in rx.dropped and
 * reported as the port's rx_overruns (fja_app_telemetry_t.can_rx_dropped,
 * PARAM_READ FJA_PARAMS_INDEX_RX_DROPPED).
 */
#ifndef NODE_JOINT_H
#define NODE_JOINT_H

#include <stdbool.h>
#include <stdint.h>

#include "fja_app.h"
#include "fja_hal.h"
#include "fja_hal_cia402.h"
#include "fja_hal_drive.h"

#ifdef __cplusplus
extern "C" {
#endif

#define NODE_JOINT_RING 32u

/**
 * Transmit functions whose last frame the joint keeps (STATUS, ERROR,
 * IDENT_LOG, VERSION, FAULT, PARAM_VALUE, STATE): every command-protocol
 * identifier a joint sends on.
 */
#define NODE_JOINT_TX_FNS 7u

/** Identifiers whose foreign frames are counted: the transmit functions and the drive's CUR. */
#define NODE_JOINT_EVIDENCE_IDS (NODE_JOINT_TX_FNS + 1u)

/**
 * Node id conflict.  A foreign frame is a data frame (never a remote
 * request) on one of this node's transmit identifiers (the
 * NODE_JOINT_TX_FNS functions with its node id, or a CUR for its drive)
 * whose content differs from the last frame this node sent on it.  Own
 * frames are not looped back to the program's socket, so an identical
 * frame is taken as an echo and ignored, as is every remote request.
 *
 * Evidence that another device transmits this node's frames is
 * NODE_JOINT_CONFLICT_FRAMES foreign frames on one identifier, each within
 * NODE_JOINT_CONFLICT_QUIET steps of the one before: a device that sends
 * as this node repeats itself (a second node's STATUS every 10 ms, its CUR
 * every tick), while a single frame put on the identifier by a bus
 * analyser, a test tool or a CANopen master's probe does not.  A second
 * node is so declared within 2 of its periods (20 ms at the default STATUS
 * rate; 2 ticks by its CURs).
 *
 * While there is evidence, every step reports it (fja_app_node_conflict):
 * the application latches FJA_FAULT_NODE_CONFLICT (value: the identifier)
 * and a CLEAR_FAULT holds for at most one step.  The evidence stops after
 * NODE_JOINT_CONFLICT_QUIET steps without a foreign frame; from then on
 * CLEAR_FAULT and SET_MODE work again.
 */
#define NODE_JOINT_CONFLICT_QUIET 100u
/** Foreign frames on one identifier that make evidence (see above). */
#define NODE_JOINT_CONFLICT_FRAMES 3u

/** What a frame meant to a joint. */
typedef enum {
    NODE_JOINT_NONE = 0,     /**< queued (possible command) or not this joint's */
    NODE_JOINT_TICK = 1,     /**< its ENC: a step is due */
    NODE_JOINT_START = 2,    /**< its drive (re)started: the application was re-initialised */
    NODE_JOINT_CONFLICT = 3, /**< another device sends this node's frames (first after quiet) */
    NODE_JOINT_BAD = 4       /**< its ENC/START did not decode (counted, ignored) */
} node_joint_event_t;

typedef struct {
    fja_hal_can_frame_t frames[NODE_JOINT_RING];
    uint32_t head, count, dropped;
} node_ring_t;

typedef struct {
    uint8_t node;
    fja_app_cfg_t cfg;
    fja_app_t app;
    fja_hal_drive_t drv;
    node_ring_t rx;
    fja_hal_can_t bus; /**< the program's bus port: sends go straight there */
    fja_hal_t hal;
    bool conflict;          /**< evidence of a node id conflict in the last QUIET steps */
    uint32_t conflict_id;   /**< the identifier of the last foreign frame */
    uint64_t conflict_step; /**< steps at the last foreign frame that was evidence */
    uint8_t foreign_n[NODE_JOINT_EVIDENCE_IDS];     /**< foreign frames in a row, per identifier */
    uint64_t foreign_step[NODE_JOINT_EVIDENCE_IDS]; /**< steps at the last one */
    fja_hal_can_frame_t sent[NODE_JOINT_TX_FNS]; /**< the last frame sent per transmit function */
    bool sent_valid[NODE_JOINT_TX_FNS];
    bool armed;            /**< an ENC came since the last START: the deadline runs */
    uint64_t last_enc_us;  /**< arrival of the last ENC */
    fja_hal_clock_t clock; /**< the program's clock (CLOCK_MONOTONIC) */
    uint64_t drive_ticks;  /**< drive ticks since the last START (from ENC seq): its time */
    uint16_t drive_seq16;  /**< the drive's seq at the last ENC */
    uint64_t steps;
    uint64_t deadline_steps; /**< steps run because no ENC came within the deadline */
    int init_err;
    struct fja_params_store *store; /**< node_joint_use_params, or NULL */
    int params_boot;                /**< its fja_params_boot_t */
    fja_app_cfg_t staged;           /**< what PARAM_WRITE edits */
    bool cia402;                    /**< served by a CiA 402 drive (node_joint_init_cia402) */
    fja_hal_cia402_t cia;           /**< its part, when cia402 */
} node_joint_t;

/**
 * Set up joint j for node id (1..63) with cfg (can_node_id is set to node),
 * sending through bus and timing with clock.  Returns 0 or the fja_err_t of
 * fja_app_init.  j holds pointers into itself: do not copy it.
 * @retval FJA_OK ready
 * @retval FJA_ERR_HAL_ARG node outside 1..63 (fja_hal_drive_init)
 * @retval FJA_ERR_RANGE fja_app_init: a value of cfg outside its range
 * @retval FJA_ERR_NONFINITE fja_app_init: a value of cfg is NaN or infinite
 * @retval FJA_ERR_DESIGN fja_app_init: no stable design for cfg.ctrl
 */
int node_joint_init(node_joint_t *j, uint8_t node, const fja_app_cfg_t *cfg, fja_hal_can_t bus,
                    fja_hal_clock_t clock);

/**
 * Give the joint a parameter store (fja_params.h) and what its load found
 * (fja_params_boot_t): attached now and again after every drive START
 * (fja_app_init starts the application afresh, as a reboot would), each
 * time with fja_app_params_status (a boot on defaults latches the PARAMS
 * fault and sends its FAULT frame).  The program runs pending saves with
 * fja_app_service between steps.  Returns 0 or the fja_err_t of
 * fja_app_attach_params.
 * @retval FJA_OK attached; also when store is NULL or j's set-up failed (nothing attached)
 * @retval FJA_ERR_STATE j was never set up (node_joint_init)
 */
int node_joint_use_params(node_joint_t *j, struct fja_params_store *store, int boot);

/** Hand one bus frame to the joint (see the header comment). */
node_joint_event_t node_joint_frame(node_joint_t *j, const fja_hal_can_frame_t *f, uint64_t now_us);

/**
 * Note a frame the program sent for the joint itself (not through the
 * joint's port, e.g. its VERSION answer), so that its echo is not taken
 * as another device's.
 */
void node_joint_sent(node_joint_t *j, const fja_hal_can_frame_t *frame);

/** Whether an ENC waits to be answered. */
bool node_joint_pending(const node_joint_t *j);

/**
 * One application step and the CUR answer; returns the send's fja_err_t.
 * @retval FJA_OK the CUR is sent
 * @retval FJA_ERR_HAL_FULL the bus refused it: queue full (kept for a retry)
 * @retval FJA_ERR_HAL_NOT_READY the bus refused it: not open (kept for a retry)
 * @retval FJA_ERR_HAL_IO the bus refused it: a controller or bus error (kept for a retry)
 */
int node_joint_step(node_joint_t *j);

/**
 * The joint's part of one pass of the program's loop: node_joint_step when
 * an ENC waits; otherwise, when its last CUR was refused by the bus, one
 * retry of that CUR (fja_hal_drive_retry_cur: never after a newer ENC, at
 * most FJA_HAL_DRIVE_CUR_RETRIES).  The send's fja_err_t, or
 * FJA_ERR_HAL_EMPTY when nothing was due.
 * @retval FJA_OK a CUR (new or retried) is sent
 * @retval FJA_ERR_HAL_EMPTY nothing was due
 * @retval FJA_ERR_HAL_FULL the bus refused it: queue full
 * @retval FJA_ERR_HAL_NOT_READY the bus refused it: not open
 * @retval FJA_ERR_HAL_IO the bus refused it: a controller or bus error
 */
int node_joint_answer(node_joint_t *j);

/**
 * A step without an ENC (the drive missed its deadline): the application
 * reads both encoders invalid and latches a sensor fault; no CUR is sent.
 */
void node_joint_step_missed(node_joint_t *j);

/**
 * Set up joint j for node id (1..63) served by a CiA 402 drive (hal/cia402)
 * reached through drive_port, instead of the drive link.  The application's
 * encoders are set from dcfg (motor: modulus 2^32, cpr_motor N counts per
 * output revolution; joint: modulus and counts cpr_joint; both direction +1,
 * the part applies the signs; the joint calibration off) and its declared
 * delay is fja_hal_cia402_delay_ticks().  The drive's start-up begins at
 * once.  A SYNC producer (dcfg->sync_consumer false) is the time master:
 * the program calls node_joint_cia402_sync at the start of each tick, hands
 * the drive's frames to node_joint_drive_frame, and ends the tick with
 * node_joint_cia402_finish.  A SYNC consumer's tick is the SYNC another node
 * sends: node_joint_drive_frame opens the cycle (it returns true for the
 * SYNC), the program waits for the drive's TPDO1 of it and ends the tick with
 * node_joint_cia402_finish(j, 0); on its own 1 ms clock it calls
 * node_joint_cia402_idle, SYNC or not.
 * A CLEAR_FAULT for the joint also clears the part's latched fault; the
 * drive is enabled only while the application's mode is not DISABLED (and
 * its enable line inactive).
 * Returns 0, the part's or fja_app_init's fja_err_t.
 * @retval FJA_OK ready, the drive's start-up begun
 * @retval FJA_ERR_HAL_ARG dcfg refused (fja_hal_cia402_init)
 * @retval FJA_ERR_RANGE fja_app_init: a value of the configuration outside its range
 * @retval FJA_ERR_NONFINITE fja_app_init: a value of the configuration is NaN or infinite
 * @retval FJA_ERR_DESIGN fja_app_init: no stable design for the configuration
 * @retval FJA_ERR_HAL_FULL the drive port refused the first frame: queue full
 * @retval FJA_ERR_HAL_NOT_READY the drive port refused the first frame: not open
 * @retval FJA_ERR_HAL_IO the drive port refused the first frame: a controller or bus error
 */
int node_joint_init_cia402(node_joint_t *j, uint8_t node, const fja_app_cfg_t *cfg,
                           fja_hal_can_t bus, fja_hal_clock_t clock,
                           const fja_hal_cia402_cfg_t *dcfg, fja_hal_can_t drive_port);

/** A frame from the drive's bus (CiA 402 joints).  True when it is a SYNC that
 *  opened a SYNC consumer's cycle. */
bool node_joint_drive_frame(node_joint_t *j, const fja_hal_can_frame_t *f);

/** Start of a tick (CiA 402 joints): SYNC when the drive runs, nothing for a SYNC
 *  consumer.  The part's fja_err_t.
 *  @retval FJA_OK SYNC sent, or none due (not RUNNING, a SYNC consumer, not a CiA 402 joint)
 *  @retval FJA_ERR_HAL_FULL the drive port refused it: queue full
 *  @retval FJA_ERR_HAL_NOT_READY the drive port refused it: not open
 *  @retval FJA_ERR_HAL_IO the drive port refused it: a controller or bus error
 */
int node_joint_cia402_sync(node_joint_t *j, uint64_t now_us);

/**
 * End of a tick (CiA 402 joints): while the drive runs and this tick began
 * with a SYNC (node_joint_cia402_sync), one application step on the
 * cycle's reading and the RPDO; then the part's timers by tick_ms.
 * Returns the part's phase.
 */
fja_hal_cia402_phase_t node_joint_cia402_finish(node_joint_t *j, uint32_t tick_ms);

/**
 * A SYNC consumer's own clock (CiA 402 joints), every elapsed_ms: the part's
 * timers (SYNC, heartbeat and statusword supervision, the start-up).  While
 * the SYNC stays lost (FJA_HAL_CIA402_FAULT_SYNC_LOST latched and no SYNC
 * since) each call is also a step without a reading and an RPDO1 of zero
 * torque: the application latches its fault and keeps reporting, and the
 * first SYNC back applies zero.  Returns the part's phase.
 */
fja_hal_cia402_phase_t node_joint_cia402_idle(node_joint_t *j, uint32_t elapsed_ms);

#ifdef __cplusplus
}
#endif

#endif /* NODE_JOINT_H */
