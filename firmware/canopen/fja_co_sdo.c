// SPDX-License-Identifier: Apache-2.0
/*
 * fja_co_sdo.c - SDO client, expedited and segmented (fja_co_sdo.h).
 */
#include "fja_co_sdo.h"

#include "fja_err.h"

/* Command specifiers, in bits 7..5 of byte 0. */
#define CS_MASK     0xE0u
#define CCS_DL_SEG  0x00u
#define CCS_DL_INIT 0x20u
#define CCS_UL_INIT 0x40u
#define CCS_UL_SEG  0x60u
#define SCS_UL_SEG  0x00u
#define SCS_DL_SEG  0x20u
#define SCS_UL_INIT 0x40u
#define SCS_DL_INIT 0x60u
#define CS_ABORT    0x80u

#define BIT_T 0x10u /* toggle, segments */
#define BIT_E 0x02u /* expedited, initiate */
#define BIT_S 0x01u /* size indicated, initiate */
#define BIT_C 0x01u /* no more segments, segments */

/* What answer the client waits for. */
enum { PH_NONE = 0, PH_DL_INIT, PH_DL_SEG, PH_UL_INIT, PH_UL_SEG };

typedef struct {
    uint32_t code;
    const char *name;
} abort_name_t;

/* CiA 301, table "SDO abort codes", in its order. */
static const abort_name_t abort_names[] = {
    {0x05030000u, "toggle bit not alternated"},
    {0x05040000u, "SDO protocol timed out"},
    {0x05040001u, "client/server command specifier not valid or unknown"},
    {0x05040002u, "invalid block size (block mode only)"},
    {0x05040003u, "invalid sequence number (block mode only)"},
    {0x05040004u, "CRC error (block mode only)"},
    {0x05040005u, "out of memory"},
    {0x06010000u, "unsupported access to an object"},
    {0x06010001u, "attempt to read a write only object"},
    {0x06010002u, "attempt to write a read only object"},
    {0x06020000u, "object does not exist in the object dictionary"},
    {0x06040041u, "object cannot be mapped to the PDO"},
    {0x06040042u, "the number and length of the objects to be mapped would exceed PDO length"},
    {0x06040043u, "general parameter incompatibility reason"},
    {0x06040047u, "general internal incompatibility in the device"},
    {0x06060000u, "access failed due to a hardware error"},
    {0x06070010u, "data type does not match, length of service parameter does not match"},
    {0x06070012u, "data type does not match, length of service parameter too high"},
    {0x06070013u, "data type does not match, length of service parameter too low"},
    {0x06090011u, "sub-index does not exist"},
    {0x06090030u, "invalid value for parameter (download only)"},
    {0x06090031u, "value of parameter written too high (download only)"},
    {0x06090032u, "value of parameter written too low (download only)"},
    {0x06090036u, "maximum value is less than minimum value"},
    {0x060A0023u, "resource not available: SDO connection"},
    {0x08000000u, "general error"},
    {0x08000020u, "data cannot be transferred or stored to the application"},
    {0x08000021u, "data cannot be transferred or stored to the application because of local "
                  "control"},
    {0x08000022u, "data cannot be transferred or stored to the application because of the "
                  "present device state"},
    {0x08000023u, "object dictionary dynamic generation fails or no object dictionary is "
                  "present"},
    {0x08000024u, "no data available"},
};

const char *fja_co_sdo_abort_name(uint32_t code)
{
    for (size_t i = 0; i < sizeof abort_names / sizeof abort_names[0]; ++i) {
        if (abort_names[i].code == code) {
            return abort_names[i].name;
        }
    }
    return "unknown abort code";
}

int fja_co_sdo_init(fja_co_sdo_t *s, const fja_co_sdo_cfg_t *cfg)
{
    if (s == NULL || cfg == NULL) {
        return FJA_ERR_NULL;
    }
    if (cfg->node_id == 0u || cfg->node_id > FJA_CO_NODE_ID_MAX || cfg->timeout_ms == 0u) {
        return FJA_ERR_RANGE;
    }
    *s = (fja_co_sdo_t){0};
    s->cfg = *cfg;
    s->status = FJA_CO_SDO_IDLE;
    s->result = FJA_ERR_STATE;
    return FJA_OK;
}

/* A request frame to the server, with the transfer's multiplexer. */
static void request(const fja_co_sdo_t *s, uint8_t cmd, fja_co_frame_t *tx)
{
    fja_co_frame_clear(tx, FJA_CO_SDO_TX_BASE + s->cfg.node_id, 8u);
    tx->data[0] = cmd;
    fja_co_put_u16(&tx->data[1], s->index);
    tx->data[3] = s->subindex;
}

static void finish(fja_co_sdo_t *s, int result, uint32_t abort_code)
{
    s->status = (result == FJA_OK) ? FJA_CO_SDO_DONE : FJA_CO_SDO_FAILED;
    s->phase = PH_NONE;
    s->result = result;
    s->abort_code = abort_code;
}

/* End the transfer and write the client's abort frame. */
static bool client_abort(fja_co_sdo_t *s, int result, uint32_t code, fja_co_frame_t *tx)
{
    request(s, CS_ABORT, tx);
    fja_co_put_u32(&tx->data[4], code);
    finish(s, result, code);
    return true;
}

static void begin(fja_co_sdo_t *s, bool upload, uint16_t index, uint8_t subindex)
{
    s->status = FJA_CO_SDO_BUSY;
    s->upload = upload;
    s->index = index;
    s->subindex = subindex;
    s->pos = 0u;
    s->size_indicated = 0u;
    s->size_known = false;
    s->toggle = 0u;
    s->since_ms = 0u;
    s->result = FJA_ERR_STATE;
    s->abort_code = 0u;
}

/* Write the next download segment (at most 7 bytes) and count it as sent. */
static void download_segment(fja_co_sdo_t *s, fja_co_frame_t *tx)
{
    size_t left = s->len - s->pos;
    uint8_t n = (uint8_t)(left > 7u ? 7u : left);
    bool last = (left <= 7u);
    uint8_t cmd =
        (uint8_t)(CCS_DL_SEG | (s->toggle ? BIT_T : 0u) | ((7u - n) << 1) | (last ? BIT_C : 0u));
    fja_co_frame_clear(tx, FJA_CO_SDO_TX_BASE + s->cfg.node_id, 8u);
    tx->data[0] = cmd;
    for (uint8_t i = 0; i < n; ++i) {
        tx->data[1u + i] = s->tx_data[s->pos + i];
    }
    s->pos += n;
    s->phase = PH_DL_SEG;
    s->since_ms = 0u;
}

static void upload_segment_request(fja_co_sdo_t *s, fja_co_frame_t *tx)
{
    fja_co_frame_clear(tx, FJA_CO_SDO_TX_BASE + s->cfg.node_id, 8u);
    tx->data[0] = (uint8_t)(CCS_UL_SEG | (s->toggle ? BIT_T : 0u));
    s->phase = PH_UL_SEG;
    s->since_ms = 0u;
}

int fja_co_sdo_download_start(fja_co_sdo_t *s, uint16_t index, uint8_t subindex,
                              const uint8_t *data, size_t len, fja_co_sdo_mode_t mode,
                              fja_co_frame_t *tx)
{
    if (s == NULL || tx == NULL || (data == NULL && len > 0u)) {
        return FJA_ERR_NULL;
    }
    if (s->status == FJA_CO_SDO_BUSY) {
        return FJA_ERR_CO_BUSY;
    }
    if (len == 0u || (mode != FJA_CO_SDO_AUTO && mode != FJA_CO_SDO_SEGMENTED)) {
        return FJA_ERR_RANGE;
    }
#if SIZE_MAX > UINT32_MAX
    /* The size indication is 32 bits (only where size_t is wider). */
    if (len > UINT32_MAX) {
        return FJA_ERR_RANGE;
    }
#endif
    begin(s, false, index, subindex);
    s->tx_data = data;
    s->rx_data = NULL;
    s->len = len;
    s->phase = PH_DL_INIT;
    if (mode == FJA_CO_SDO_AUTO && len <= 4u) {
        request(s, (uint8_t)(CCS_DL_INIT | ((4u - len) << 2) | BIT_E | BIT_S), tx);
        for (size_t i = 0; i < len; ++i) {
            tx->data[4u + i] = data[i];
        }
        s->pos = len; /* all data travel in the initiate request */
    } else {
        request(s, (uint8_t)(CCS_DL_INIT | BIT_S), tx);
        fja_co_put_u32(&tx->data[4], (uint32_t)len);
    }
    return FJA_OK;
}

int fja_co_sdo_upload_start(fja_co_sdo_t *s, uint16_t index, uint8_t subindex, uint8_t *buf,
                            size_t cap, fja_co_frame_t *tx)
{
    if (s == NULL || buf == NULL || tx == NULL) {
        return FJA_ERR_NULL;
    }
    if (s->status == FJA_CO_SDO_BUSY) {
        return FJA_ERR_CO_BUSY;
    }
    if (cap == 0u) {
        return FJA_ERR_RANGE;
    }
    begin(s, true, index, subindex);
    s->tx_data = NULL;
    s->rx_data = buf;
    s->len = cap;
    s->phase = PH_UL_INIT;
    request(s, CCS_UL_INIT, tx);
    return FJA_OK;
}

static bool same_mux(const fja_co_sdo_t *s, const fja_co_frame_t *rx)
{
    return fja_co_get_u16(&rx->data[1]) == s->index && rx->data[3] == s->subindex;
}

static bool on_upload_init(fja_co_sdo_t *s, const fja_co_frame_t *rx, fja_co_frame_t *tx)
{
    uint8_t cmd = rx->data[0];
    if (cmd & BIT_E) {
        size_t n = (cmd & BIT_S) ? 4u - ((cmd >> 2) & 3u) : 4u;
        if (n > s->len) {
            return client_abort(s, FJA_ERR_CO_OVERFLOW, FJA_CO_SDO_ABORT_OUT_OF_MEMORY, tx);
        }
        for (size_t i = 0; i < n; ++i) {
            s->rx_data[i] = rx->data[4u + i];
        }
        s->pos = n;
        finish(s, FJA_OK, 0u);
        return false;
    }
    if (cmd & BIT_S) {
        s->size_indicated = fja_co_get_u32(&rx->data[4]);
        s->size_known = true;
        if ((uint64_t)s->size_indicated > (uint64_t)s->len) {
            return client_abort(s, FJA_ERR_CO_OVERFLOW, FJA_CO_SDO_ABORT_OUT_OF_MEMORY, tx);
        }
    }
    s->toggle = 0u;
    upload_segment_request(s, tx);
    return true;
}

static bool on_upload_segment(fja_co_sdo_t *s, const fja_co_frame_t *rx, fja_co_frame_t *tx)
{
    uint8_t cmd = rx->data[0];
    size_t n = 7u - ((cmd >> 1) & 7u);
    if (s->pos + n > s->len) {
        return client_abort(s, FJA_ERR_CO_OVERFLOW, FJA_CO_SDO_ABORT_OUT_OF_MEMORY, tx);
    }
    if (s->size_known && (uint64_t)(s->pos + n) > (uint64_t)s->size_indicated) {
        return client_abort(s, FJA_ERR_CO_PROTOCOL, FJA_CO_SDO_ABORT_LENGTH, tx);
    }
    for (size_t i = 0; i < n; ++i) {
        s->rx_data[s->pos + i] = rx->data[1u + i];
    }
    s->pos += n;
    if (cmd & BIT_C) {
        if (s->size_known && (uint64_t)s->pos != (uint64_t)s->size_indicated) {
            return client_abort(s, FJA_ERR_CO_PROTOCOL, FJA_CO_SDO_ABORT_LENGTH, tx);
        }
        finish(s, FJA_OK, 0u);
        return false;
    }
    s->toggle ^= 1u;
    upload_segment_request(s, tx);
    return true;
}

bool fja_co_sdo_on_frame(fja_co_sdo_t *s, const fja_co_frame_t *rx, fja_co_frame_t *tx)
{
    if (s == NULL || rx == NULL || tx == NULL || s->status != FJA_CO_SDO_BUSY || rx->rtr ||
        rx->id != FJA_CO_SDO_RX_BASE + s->cfg.node_id) {
        return false;
    }
    if (rx->dlc != 8u) {
        return client_abort(s, FJA_ERR_CO_PROTOCOL, FJA_CO_SDO_ABORT_GENERAL, tx);
    }
    uint8_t cmd = rx->data[0];
    uint8_t cs = (uint8_t)(cmd & CS_MASK);
    if (cs == CS_ABORT) {
        finish(s, FJA_ERR_CO_ABORT, fja_co_get_u32(&rx->data[4]));
        return false;
    }
    uint8_t t = (cmd & BIT_T) ? 1u : 0u;
    switch (s->phase) {
    case PH_DL_INIT:
        if (cs != SCS_DL_INIT) {
            break;
        }
        if (!same_mux(s, rx)) {
            return client_abort(s, FJA_ERR_CO_PROTOCOL, FJA_CO_SDO_ABORT_GENERAL, tx);
        }
        if (s->pos == s->len) { /* expedited: the data went with the request */
            finish(s, FJA_OK, 0u);
            return false;
        }
        s->toggle = 0u;
        download_segment(s, tx);
        return true;
    case PH_DL_SEG:
        if (cs != SCS_DL_SEG) {
            break;
        }
        if (t != s->toggle) {
            return client_abort(s, FJA_ERR_CO_PROTOCOL, FJA_CO_SDO_ABORT_TOGGLE, tx);
        }
        if (s->pos == s->len) {
            finish(s, FJA_OK, 0u);
            return false;
        }
        s->toggle ^= 1u;
        download_segment(s, tx);
        return true;
    case PH_UL_INIT:
        if (cs != SCS_UL_INIT) {
            break;
        }
        if (!same_mux(s, rx)) {
            return client_abort(s, FJA_ERR_CO_PROTOCOL, FJA_CO_SDO_ABORT_GENERAL, tx);
        }
        return on_upload_init(s, rx, tx);
    case PH_UL_SEG:
        if (cs != SCS_UL_SEG) {
            break;
        }
        if (t != s->toggle) {
            return client_abort(s, FJA_ERR_CO_PROTOCOL, FJA_CO_SDO_ABORT_TOGGLE, tx);
        }
        return on_upload_segment(s, rx, tx);
    default:
        break;
    }
    return client_abort(s, FJA_ERR_CO_PROTOCOL, FJA_CO_SDO_ABORT_COMMAND, tx);
}

bool fja_co_sdo_step(fja_co_sdo_t *s, uint32_t elapsed_ms, fja_co_frame_t *tx)
{
    if (s == NULL || tx == NULL || s->status != FJA_CO_SDO_BUSY) {
        return false;
    }
    s->since_ms = (s->since_ms > UINT32_MAX - elapsed_ms) ? UINT32_MAX : s->since_ms + elapsed_ms;
    if (s->since_ms < s->cfg.timeout_ms) {
        return false;
    }
    return client_abort(s, FJA_ERR_CO_TIMEOUT, FJA_CO_SDO_ABORT_TIMEOUT, tx);
}

bool fja_co_sdo_abort(fja_co_sdo_t *s, uint32_t code, fja_co_frame_t *tx)
{
    if (s == NULL || tx == NULL || s->status != FJA_CO_SDO_BUSY) {
        return false;
    }
    return client_abort(s, FJA_ERR_CO_ABORT, code, tx);
}

fja_co_sdo_status_t fja_co_sdo_status(const fja_co_sdo_t *s)
{
    return (s == NULL) ? FJA_CO_SDO_IDLE : s->status;
}

int fja_co_sdo_result(const fja_co_sdo_t *s)
{
    if (s == NULL) {
        return FJA_ERR_NULL;
    }
    if (s->status == FJA_CO_SDO_DONE || s->status == FJA_CO_SDO_FAILED) {
        return s->result;
    }
    return FJA_ERR_STATE;
}

uint32_t fja_co_sdo_abort_code(const fja_co_sdo_t *s)
{
    return (s == NULL) ? 0u : s->abort_code;
}

size_t fja_co_sdo_size(const fja_co_sdo_t *s)
{
    return (s == NULL) ? 0u : s->pos;
}
