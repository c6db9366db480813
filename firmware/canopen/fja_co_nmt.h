// SPDX-License-Identifier: Apache-2.0
/*
 * fja_co_nmt.h - NMT master commands and the error-control frames (CiA 301,
 * sections 7.2.8.3.1 and 7.2.8.3.2).
 *
 * NMT command (master to nodes): id 0x000, DLC 2,
 *   [0] command specifier: 0x01 start (operational), 0x02 stop,
 *       0x80 enter pre-operational, 0x81 reset node, 0x82 reset communication
 *   [1] node id, 1..127, or 0 for every node.
 * Error control (node to master): id 0x700 + node, DLC 1,
 *   [0] NMT state: 0x00 boot-up (the node has just initialised),
 *       0x04 stopped, 0x05 operational, 0x7F pre-operational.
 *
 * Pure functions: any context, constant time.
 */
#ifndef FJA_CO_NMT_H
#define FJA_CO_NMT_H

#include <stdbool.h>
#include <stdint.h>

#include "fja_co_frame.h"

#ifdef __cplusplus
extern "C" {
#endif

#define FJA_CO_NMT_ID      0x000u /**< identifier of NMT commands */
#define FJA_CO_NMT_EC_BASE 0x700u /**< error control (heartbeat, boot-up): 0x700 + node */

/** NMT command specifiers. */
typedef enum {
    FJA_CO_NMT_START = 0x01,           /**< enter operational */
    FJA_CO_NMT_STOP = 0x02,            /**< enter stopped */
    FJA_CO_NMT_PRE_OPERATIONAL = 0x80, /**< enter pre-operational */
    FJA_CO_NMT_RESET_NODE = 0x81,      /**< reset the application and communication */
    FJA_CO_NMT_RESET_COMM = 0x82       /**< reset communication */
} fja_co_nmt_cmd_t;

/** NMT states as an error-control frame carries them. */
typedef enum {
    FJA_CO_NMT_BOOTUP = 0x00, /**< boot-up: the node has just initialised */
    FJA_CO_NMT_STOPPED = 0x04,
    FJA_CO_NMT_OPERATIONAL = 0x05,
    FJA_CO_NMT_PREOPERATIONAL = 0x7F,
    FJA_CO_NMT_UNKNOWN = 0xFF /**< nothing received yet (not on the bus) */
} fja_co_nmt_state_t;

/**
 * Build an NMT command frame.
 * @param node_id 0 (every node) or 1..127
 * @retval FJA_OK        *tx holds the frame
 * @retval FJA_ERR_NULL  tx is NULL
 * @retval FJA_ERR_RANGE cmd is not a command specifier or node_id > 127 (*tx untouched)
 */
int fja_co_nmt_command(fja_co_frame_t *tx, fja_co_nmt_cmd_t cmd, uint8_t node_id);

/**
 * Read an error-control frame of node node_id (1..127).
 * @param state the state it carries (FJA_CO_NMT_BOOTUP for a boot-up frame)
 * @retval FJA_OK              *state set
 * @retval FJA_ERR_NULL        rx or state is NULL
 * @retval FJA_ERR_RANGE       not that node's error-control frame (other id, or RTR)
 * @retval FJA_ERR_CO_PROTOCOL that node's frame, but DLC is not 1 or the state byte is
 *                             not one of the four states (*state untouched)
 */
int fja_co_nmt_parse_ec(const fja_co_frame_t *rx, uint8_t node_id, fja_co_nmt_state_t *state);

/** Name of an NMT state ("boot-up", "stopped", ...); "invalid" for another value. */
const char *fja_co_nmt_state_name(fja_co_nmt_state_t state);

#ifdef __cplusplus
}
#endif

#endif /* FJA_CO_NMT_H */
