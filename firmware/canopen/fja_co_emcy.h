// SPDX-License-Identifier: Apache-2.0
/*
 * fja_co_emcy.h - EMCY consumer: decoding a node's emergency frames and naming
 * their error codes (CiA 301 section 7.2.7, table of emergency error codes;
 * CiA 402 for the drive-specific codes).
 *
 * The EMCY frame of node n: id 0x080 + n, DLC 8,
 *   [0..1] emergency error code, uint16 little-endian (0x0000: error reset,
 *          the node reports that its errors have cleared)
 *   [2]    error register (object 0x1001)
 *   [3..7] manufacturer-specific error code
 * (0x080 itself, node 0, is SYNC.)
 *
 * Names: a code with a name of its own (0x2310 continuous over current,
 * 0x8130 heartbeat/life guard, ...) gets it; any other code gets the name of
 * its class (its top 8 bits where CiA 301 names a subclass, else its top 4
 * bits).  The returned strings are static.
 *
 * Pure functions: any context, constant time.
 */
#ifndef FJA_CO_EMCY_H
#define FJA_CO_EMCY_H

#include <stdbool.h>
#include <stdint.h>

#include "fja_co_frame.h"

#ifdef __cplusplus
extern "C" {
#endif

#define FJA_CO_EMCY_BASE 0x080u /**< EMCY of node n: 0x080 + n */

/** A few emergency error codes the master reacts to by name. */
#define FJA_CO_EMCY_RESET           0x0000u /**< error reset or no error */
#define FJA_CO_EMCY_GENERIC         0x1000u /**< generic error */
#define FJA_CO_EMCY_OVER_CURRENT    0x2310u /**< continuous over current (CiA 402) */
#define FJA_CO_EMCY_SENSOR          0x7300u /**< sensor */
#define FJA_CO_EMCY_CAN_OVERRUN     0x8110u /**< CAN overrun (objects lost) */
#define FJA_CO_EMCY_HEARTBEAT       0x8130u /**< life guard or heartbeat error */
#define FJA_CO_EMCY_FOLLOWING_ERROR 0x8611u /**< following error (CiA 402) */
#define FJA_CO_EMCY_DEVICE_SPECIFIC 0xFF00u /**< device specific */

/** Error register bits (object 0x1001). */
#define FJA_CO_ERRREG_GENERIC        0x01u
#define FJA_CO_ERRREG_CURRENT        0x02u
#define FJA_CO_ERRREG_VOLTAGE        0x04u
#define FJA_CO_ERRREG_TEMPERATURE    0x08u
#define FJA_CO_ERRREG_COMMUNICATION  0x10u
#define FJA_CO_ERRREG_DEVICE_PROFILE 0x20u
#define FJA_CO_ERRREG_MANUFACTURER   0x80u

/** One decoded emergency. */
typedef struct {
    uint8_t node_id;         /**< the node that sent it, 1..127 */
    uint16_t code;           /**< emergency error code */
    uint8_t error_register;  /**< its object 0x1001 at the time */
    uint8_t manufacturer[5]; /**< manufacturer-specific bytes [3..7] */
} fja_co_emcy_t;

/**
 * Decode an EMCY frame of node node_id (1..127).
 * @retval FJA_OK              *out filled
 * @retval FJA_ERR_NULL        rx or out is NULL
 * @retval FJA_ERR_RANGE       not that node's EMCY (other id, node_id 0 or above 127, RTR)
 * @retval FJA_ERR_CO_PROTOCOL that node's EMCY id but DLC is not 8 (*out untouched)
 */
int fja_co_emcy_decode(const fja_co_frame_t *rx, uint8_t node_id, fja_co_emcy_t *out);

/** True when the emergency reports that the node's errors have cleared (code 0x0000). */
bool fja_co_emcy_is_reset(const fja_co_emcy_t *e);

/**
 * The value a FAULT event carries for this emergency: the error code in bits
 * 0..15, the error register in bits 16..23, the node id in bits 24..31.
 */
uint32_t fja_co_emcy_fault_value(const fja_co_emcy_t *e);

/** The name of an emergency error code: its own where it has one, else its class's. */
const char *fja_co_emcy_name(uint16_t code);

#ifdef __cplusplus
}
#endif

#endif /* FJA_CO_EMCY_H */
