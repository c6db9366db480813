// SPDX-License-Identifier: Apache-2.0
/*
 * fja_co_hb.h - heartbeat producer for this node and heartbeat consumer for a
 * remote node (the drive) (CiA 301, section 7.2.8.3.2.2; objects 0x1017 and
 * 0x1016).  The frames are those of fja_co_nmt.h: id 0x700 + node, DLC 1,
 * the NMT state.  Node guarding is not implemented.
 *
 * Producer: the caller sets this node's NMT state and calls the step with the
 * time elapsed since the last call; a heartbeat is due every period_ms.  The
 * phase is kept (the remainder carries over), and a late call sends one
 * frame, never a backlog.  The boot-up frame is built on its own, once, when
 * the node has initialised.
 *
 * Consumer: watches one node.  Monitoring starts at the first heartbeat
 * received (CiA 301); a boot-up frame reports FJA_CO_HB_EV_BOOTUP and stops
 * monitoring until the next heartbeat, because a node that has just booted
 * produces heartbeats only once its 0x1017 is set.  No heartbeat for more
 * than time_ms while monitoring reports FJA_CO_HB_EV_TIMEOUT once, and the
 * node is then "lost" until its next heartbeat (FJA_CO_HB_EV_STATE).
 *
 * All calls are constant time, never block, and may be called from the tick
 * interrupt; an instance belongs to one caller.
 */
#ifndef FJA_CO_HB_H
#define FJA_CO_HB_H

#include <stdbool.h>
#include <stdint.h>

#include "fja_co_frame.h"
#include "fja_co_nmt.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Heartbeat producer configuration (0x1017). */
typedef struct {
    uint8_t node_id;    /**< this node, 1..127 */
    uint16_t period_ms; /**< producer heartbeat time; 0 = no heartbeat */
} fja_co_hb_producer_cfg_t;

/** Heartbeat producer state (caller-owned). */
typedef struct {
    fja_co_hb_producer_cfg_t cfg;
    fja_co_nmt_state_t state; /**< the state sent, set with fja_co_hb_producer_set_state */
    uint32_t since_ms;        /**< time since the last heartbeat */
} fja_co_hb_producer_t;

/**
 * @retval FJA_OK        ready; state pre-operational, first heartbeat one period after init
 * @retval FJA_ERR_NULL  p or cfg is NULL
 * @retval FJA_ERR_RANGE node_id is 0 or above 127
 */
int fja_co_hb_producer_init(fja_co_hb_producer_t *p, const fja_co_hb_producer_cfg_t *cfg);

/**
 * Set the NMT state the heartbeats carry.
 * @retval FJA_OK        set
 * @retval FJA_ERR_NULL  p is NULL
 * @retval FJA_ERR_RANGE not stopped, operational or pre-operational (state kept)
 */
int fja_co_hb_producer_set_state(fja_co_hb_producer_t *p, fja_co_nmt_state_t state);

/** Build this node's boot-up frame (0x700 + node, [0x00]).  p and tx must not be NULL. */
void fja_co_hb_producer_bootup(const fja_co_hb_producer_t *p, fja_co_frame_t *tx);

/**
 * Advance by elapsed_ms; returns true and fills *tx when a heartbeat is due.
 * Never fails (NULL pointers return false).
 */
bool fja_co_hb_producer_step(fja_co_hb_producer_t *p, uint32_t elapsed_ms, fja_co_frame_t *tx);

/** Heartbeat consumer configuration (one entry of 0x1016). */
typedef struct {
    uint8_t node_id;  /**< the node watched, 1..127 */
    uint16_t time_ms; /**< consumer heartbeat time, 1..65535 (longer than the producer's) */
} fja_co_hb_consumer_cfg_t;

/** Events, as bits of the value the consumer calls return. */
#define FJA_CO_HB_EV_BOOTUP  0x01u /**< a boot-up frame arrived (the node has (re)started) */
#define FJA_CO_HB_EV_STATE   0x02u /**< the node's NMT state changed (or it came back) */
#define FJA_CO_HB_EV_TIMEOUT 0x04u /**< no heartbeat for more than time_ms */
#define FJA_CO_HB_EV_INVALID 0x08u /**< a frame on the node's id of wrong length or state */

/** Heartbeat consumer state (caller-owned). */
typedef struct {
    fja_co_hb_consumer_cfg_t cfg;
    fja_co_nmt_state_t state; /**< last state received; FJA_CO_NMT_UNKNOWN before any */
    bool monitoring;          /**< a heartbeat has arrived since init or boot-up */
    bool lost;                /**< timed out, no heartbeat since */
    uint32_t since_ms;        /**< time since the last heartbeat */
} fja_co_hb_consumer_t;

/**
 * @retval FJA_OK        ready, not monitoring, state FJA_CO_NMT_UNKNOWN
 * @retval FJA_ERR_NULL  c or cfg is NULL
 * @retval FJA_ERR_RANGE node_id is 0 or above 127, or time_ms is 0
 */
int fja_co_hb_consumer_init(fja_co_hb_consumer_t *c, const fja_co_hb_consumer_cfg_t *cfg);

/**
 * Offer a received frame; frames of other identifiers are ignored (0).
 * @return FJA_CO_HB_EV_* bits: BOOTUP, STATE, INVALID (an invalid frame changes nothing)
 */
uint32_t fja_co_hb_consumer_on_frame(fja_co_hb_consumer_t *c, const fja_co_frame_t *rx);

/**
 * Advance by elapsed_ms.
 * @return FJA_CO_HB_EV_TIMEOUT on the call where the heartbeat is found missing, else 0
 */
uint32_t fja_co_hb_consumer_step(fja_co_hb_consumer_t *c, uint32_t elapsed_ms);

#ifdef __cplusplus
}
#endif

#endif /* FJA_CO_HB_H */
