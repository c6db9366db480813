// SPDX-License-Identifier: Apache-2.0
/*
 * fja_co_nmt.c - NMT master commands and error-control frames (fja_co_nmt.h).
 */
#include "fja_co_nmt.h"

#include <stddef.h>

#include "fja_err.h"

int fja_co_nmt_command(fja_co_frame_t *tx, fja_co_nmt_cmd_t cmd, uint8_t node_id)
{
    if (tx == NULL) {
        return FJA_ERR_NULL;
    }
    switch (cmd) {
    case FJA_CO_NMT_START:
    case FJA_CO_NMT_STOP:
    case FJA_CO_NMT_PRE_OPERATIONAL:
    case FJA_CO_NMT_RESET_NODE:
    case FJA_CO_NMT_RESET_COMM:
        break;
    default:
        return FJA_ERR_RANGE;
    }
    if (node_id > FJA_CO_NODE_ID_MAX) {
        return FJA_ERR_RANGE;
    }
    fja_co_frame_clear(tx, FJA_CO_NMT_ID, 2u);
    tx->data[0] = (uint8_t)cmd;
    tx->data[1] = node_id;
    return FJA_OK;
}

int fja_co_nmt_parse_ec(const fja_co_frame_t *rx, uint8_t node_id, fja_co_nmt_state_t *state)
{
    if (rx == NULL || state == NULL) {
        return FJA_ERR_NULL;
    }
    if (node_id == 0u || node_id > FJA_CO_NODE_ID_MAX || rx->rtr ||
        rx->id != FJA_CO_NMT_EC_BASE + node_id) {
        return FJA_ERR_RANGE;
    }
    if (rx->dlc != 1u) {
        return FJA_ERR_CO_PROTOCOL;
    }
    switch (rx->data[0]) {
    case FJA_CO_NMT_BOOTUP:
    case FJA_CO_NMT_STOPPED:
    case FJA_CO_NMT_OPERATIONAL:
    case FJA_CO_NMT_PREOPERATIONAL:
        *state = (fja_co_nmt_state_t)rx->data[0];
        return FJA_OK;
    default:
        return FJA_ERR_CO_PROTOCOL;
    }
}

const char *fja_co_nmt_state_name(fja_co_nmt_state_t state)
{
    switch (state) {
    case FJA_CO_NMT_BOOTUP:
        return "boot-up";
    case FJA_CO_NMT_STOPPED:
        return "stopped";
    case FJA_CO_NMT_OPERATIONAL:
        return "operational";
    case FJA_CO_NMT_PREOPERATIONAL:
        return "pre-operational";
    case FJA_CO_NMT_UNKNOWN:
        return "unknown";
    default:
        return "invalid";
    }
}
