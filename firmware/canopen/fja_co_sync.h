// SPDX-License-Identifier: Apache-2.0
/*
 * fja_co_sync.h - SYNC producer and consumer (CiA 301, section 7.2.5; objects
 * 0x1005 COB-ID SYNC, 0x1019 synchronous counter overflow value).
 *
 * The SYNC frame: id 0x080 (0x1005), DLC 0, or DLC 1 with a counter byte
 * when the overflow value is 2..240: the counter starts at 1, counts up by
 * one per SYNC and after the overflow value starts again at 1.
 *
 * Producer: this node is the time master and sends SYNC on its control tick:
 * one step per tick, a SYNC every period_ticks ticks, the first on the first
 * step.
 *
 * Consumer (where another master produces SYNC): offer it every received
 * frame; a SYNC reports FJA_CO_SYNC_EV_SYNC and, with a counter, the counter.
 * A SYNC of the wrong length (CiA 301 EMCY class 0x8240), or whose counter
 * does not follow the last one, is reported but still counts as a SYNC.
 * With timeout_ms > 0, no SYNC for more than timeout_ms after the first one
 * reports FJA_CO_SYNC_EV_TIMEOUT once.
 *
 * Constant time, never blocking, callable from the tick interrupt; an
 * instance belongs to one caller.
 */
#ifndef FJA_CO_SYNC_H
#define FJA_CO_SYNC_H

#include <stdbool.h>
#include <stdint.h>

#include "fja_co_frame.h"

#ifdef __cplusplus
extern "C" {
#endif

#define FJA_CO_SYNC_ID 0x080u /**< the default COB-ID of SYNC */

/** SYNC producer configuration. */
typedef struct {
    uint32_t cob_id;       /**< 11-bit identifier, normally FJA_CO_SYNC_ID */
    uint16_t period_ticks; /**< a SYNC every this many steps, 1..65535 */
    uint8_t overflow;      /**< 0 = no counter byte, 2..240 = counter overflow value */
} fja_co_sync_producer_cfg_t;

/** SYNC producer state (caller-owned). */
typedef struct {
    fja_co_sync_producer_cfg_t cfg;
    uint16_t ticks;  /**< steps since the last SYNC */
    uint8_t counter; /**< the counter the next SYNC carries (1..overflow) */
    bool started;
} fja_co_sync_producer_t;

/**
 * @retval FJA_OK        ready; the first step sends a SYNC (counter 1)
 * @retval FJA_ERR_NULL  p or cfg is NULL
 * @retval FJA_ERR_RANGE cob_id above 0x7FF, period_ticks 0, or overflow 1 or above 240
 */
int fja_co_sync_producer_init(fja_co_sync_producer_t *p, const fja_co_sync_producer_cfg_t *cfg);

/** One control tick; returns true and fills *tx when a SYNC is to be sent. */
bool fja_co_sync_producer_step(fja_co_sync_producer_t *p, fja_co_frame_t *tx);

/** SYNC consumer configuration. */
typedef struct {
    uint32_t cob_id;     /**< 11-bit identifier, normally FJA_CO_SYNC_ID */
    uint8_t overflow;    /**< 0 = SYNC carries no counter, 2..240 = it carries one */
    uint32_t timeout_ms; /**< 0 = no SYNC watchdog */
} fja_co_sync_consumer_cfg_t;

#define FJA_CO_SYNC_EV_SYNC    0x01u /**< a SYNC was received */
#define FJA_CO_SYNC_EV_LENGTH  0x02u /**< ... of a length the configuration does not expect */
#define FJA_CO_SYNC_EV_COUNTER 0x04u /**< ... whose counter does not follow the last one */
#define FJA_CO_SYNC_EV_TIMEOUT 0x08u /**< no SYNC for more than timeout_ms */

/** SYNC consumer state (caller-owned). */
typedef struct {
    fja_co_sync_consumer_cfg_t cfg;
    uint8_t counter;   /**< last counter received; 0 before any */
    bool seen;         /**< a SYNC has arrived since init */
    bool lost;         /**< timed out, no SYNC since */
    uint32_t since_ms; /**< time since the last SYNC */
} fja_co_sync_consumer_t;

/**
 * @retval FJA_OK        ready
 * @retval FJA_ERR_NULL  c or cfg is NULL
 * @retval FJA_ERR_RANGE cob_id above 0x7FF, or overflow 1 or above 240
 */
int fja_co_sync_consumer_init(fja_co_sync_consumer_t *c, const fja_co_sync_consumer_cfg_t *cfg);

/**
 * Offer a received frame; other identifiers and RTR frames return 0.
 * @param counter when not NULL, receives the counter byte (0 when the SYNC has none)
 * @return FJA_CO_SYNC_EV_SYNC, with _LENGTH and _COUNTER where they apply
 */
uint32_t fja_co_sync_consumer_on_frame(fja_co_sync_consumer_t *c, const fja_co_frame_t *rx,
                                       uint8_t *counter);

/** Advance by elapsed_ms; FJA_CO_SYNC_EV_TIMEOUT on the call the SYNC is found missing. */
uint32_t fja_co_sync_consumer_step(fja_co_sync_consumer_t *c, uint32_t elapsed_ms);

#ifdef __cplusplus
}
#endif

#endif /* FJA_CO_SYNC_H */
