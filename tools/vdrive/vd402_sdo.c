// SPDX-License-Identifier: Apache-2.0
/*
 * vd402_sdo.c - the SDO server of the virtual CiA 402 drive: expedited and
 * segmented upload and download (CiA 301 section 7.2.4; the frame layout is
 * in fja_co_sdo.h).
 *
 * The server answers every request (DLC 8; shorter frames are ignored) on
 * 0x580 + n.  It aborts with:
 *   a segment whose toggle bit does not alternate     0x05030000
 *   a command specifier it does not serve (block transfers, a segment
 *   while no segmented transfer runs)                 0x05040001
 *   more data than announced, or than the object holds 0x06070012
 *   a last segment short of the size announced         0x06070010
 *   what vd402_od_read and vd402_od_write refuse       their code
 * An abort from the client ends the transfer silently.  A new initiate
 * while a segmented transfer runs ends the old one and starts the new.
 */
#include "fja_co_sdo.h"
#include "vd402_od.h"

enum { IDLE = 0, DOWNLOAD, UPLOAD };

static void answer(vd402_t *d, vd402_out_t *out, uint8_t cmd, const uint8_t *data, uint32_t n)
{
    fja_co_frame_t f;
    fja_co_frame_clear(&f, FJA_CO_SDO_RX_BASE + d->cfg.node_id, 8u);
    f.data[0] = cmd;
    for (uint32_t i = 0; i < n && i < 7u; ++i) {
        f.data[1u + i] = data[i];
    }
    vd402__emit(out, &f);
}

static void mux(vd402_t *d, uint8_t *p)
{
    fja_co_put_u16(p, d->sdo.index);
    p[2] = d->sdo.sub;
}

static void abort_tx(vd402_t *d, vd402_out_t *out, uint16_t index, uint8_t sub, uint32_t code)
{
    uint8_t b[7];
    fja_co_put_u16(b, index);
    b[2] = sub;
    fja_co_put_u32(b + 3, code);
    answer(d, out, 0x80u, b, 7u);
    d->sdo.phase = IDLE;
}

static void initiate_download(vd402_t *d, const fja_co_frame_t *rx, vd402_out_t *out)
{
    const uint8_t c = rx->data[0];
    const uint16_t index = fja_co_get_u16(&rx->data[1]);
    const uint8_t sub = rx->data[3];
    uint32_t abort = 0u;
    d->sdo.phase = IDLE;
    const vd402_entry_t *e = vd402_od_find(index, sub, &abort);
    if (e == NULL) {
        abort_tx(d, out, index, sub, abort);
        return;
    }
    if (e->access == VD402_RO || e->access == VD402_CONST) {
        abort_tx(d, out, index, sub, FJA_CO_SDO_ABORT_READ_ONLY);
        return;
    }
    const bool expedited = (c & 0x02u) != 0u;
    const bool sized = (c & 0x01u) != 0u;
    if (expedited) {
        uint32_t len = sized ? 4u - ((c >> 2) & 0x3u) : 4u;
        if (!sized && e->type != VD402_T_STRING) {
            len = vd402_od_bits(e) / 8u; /* unspecified size: the object's */
        }
        abort = vd402_od_write(d, e, &rx->data[4], len, false, out);
        if (abort != 0u) {
            abort_tx(d, out, index, sub, abort);
            return;
        }
        uint8_t b[3] = {(uint8_t)index, (uint8_t)(index >> 8), sub};
        answer(d, out, 0x60u, b, 3u);
        return;
    }
    const uint32_t size = fja_co_get_u32(&rx->data[4]);
    const uint32_t cap = e->type == VD402_T_STRING ? VD402_STRING_MAX : vd402_od_bits(e) / 8u;
    if (sized && size > cap) {
        abort_tx(d, out, index, sub, FJA_CO_SDO_ABORT_LENGTH_HIGH);
        return;
    }
    if (sized && e->type != VD402_T_STRING && size < cap) {
        abort_tx(d, out, index, sub, FJA_CO_SDO_ABORT_LENGTH_LOW);
        return;
    }
    d->sdo = (vd402_sdo_t){.phase = DOWNLOAD,
                           .index = index,
                           .sub = sub,
                           .toggle = 0u,
                           .size_known = sized,
                           .size = size,
                           .pos = 0u,
                           .len = cap};
    uint8_t b[3];
    mux(d, b);
    answer(d, out, 0x60u, b, 3u);
}

static void download_segment(vd402_t *d, const fja_co_frame_t *rx, vd402_out_t *out)
{
    const uint8_t c = rx->data[0];
    const uint8_t t = (uint8_t)((c >> 4) & 1u);
    if (t != d->sdo.toggle) {
        abort_tx(d, out, d->sdo.index, d->sdo.sub, FJA_CO_SDO_ABORT_TOGGLE);
        return;
    }
    const uint32_t n = 7u - ((c >> 1) & 0x7u);
    if (d->sdo.pos + n > d->sdo.len || (d->sdo.size_known && d->sdo.pos + n > d->sdo.size)) {
        abort_tx(d, out, d->sdo.index, d->sdo.sub, FJA_CO_SDO_ABORT_LENGTH_HIGH);
        return;
    }
    for (uint32_t i = 0; i < n; ++i) {
        d->sdo.buf[d->sdo.pos + i] = rx->data[1u + i];
    }
    d->sdo.pos += n;
    if ((c & 0x01u) != 0u) {
        if (d->sdo.size_known && d->sdo.pos != d->sdo.size) {
            abort_tx(d, out, d->sdo.index, d->sdo.sub, FJA_CO_SDO_ABORT_LENGTH);
            return;
        }
        const vd402_entry_t *e = vd402_od_find(d->sdo.index, d->sdo.sub, NULL);
        const uint32_t abort = e == NULL ? FJA_CO_SDO_ABORT_NO_OBJECT
                                         : vd402_od_write(d, e, d->sdo.buf, d->sdo.pos, false, out);
        if (abort != 0u) {
            abort_tx(d, out, d->sdo.index, d->sdo.sub, abort);
            return;
        }
        d->sdo.phase = IDLE;
    }
    answer(d, out, (uint8_t)(0x20u | (t << 4)), NULL, 0u);
    d->sdo.toggle ^= 1u;
}

static void initiate_upload(vd402_t *d, const fja_co_frame_t *rx, vd402_out_t *out)
{
    const uint16_t index = fja_co_get_u16(&rx->data[1]);
    const uint8_t sub = rx->data[3];
    uint32_t abort = 0u;
    d->sdo.phase = IDLE;
    const vd402_entry_t *e = vd402_od_find(index, sub, &abort);
    if (e == NULL) {
        abort_tx(d, out, index, sub, abort);
        return;
    }
    uint32_t len = 0u;
    abort = vd402_od_read(d, e, d->sdo.buf, &len);
    if (abort != 0u) {
        abort_tx(d, out, index, sub, abort);
        return;
    }
    uint8_t b[7] = {(uint8_t)index, (uint8_t)(index >> 8), sub, 0u, 0u, 0u, 0u};
    if (len >= 1u && len <= 4u) {
        for (uint32_t i = 0; i < len; ++i) {
            b[3u + i] = d->sdo.buf[i];
        }
        answer(d, out, (uint8_t)(0x43u | ((4u - len) << 2)), b, 7u);
        return;
    }
    /* 0 bytes (an empty string) or more than 4: segmented, size indicated */
    d->sdo.phase = UPLOAD;
    d->sdo.index = index;
    d->sdo.sub = sub;
    d->sdo.toggle = 0u;
    d->sdo.pos = 0u;
    d->sdo.len = len;
    fja_co_put_u32(b + 3, len);
    answer(d, out, 0x41u, b, 7u);
}

static void upload_segment(vd402_t *d, const fja_co_frame_t *rx, vd402_out_t *out)
{
    const uint8_t t = (uint8_t)((rx->data[0] >> 4) & 1u);
    if (t != d->sdo.toggle) {
        abort_tx(d, out, d->sdo.index, d->sdo.sub, FJA_CO_SDO_ABORT_TOGGLE);
        return;
    }
    uint32_t n = d->sdo.len - d->sdo.pos;
    if (n > 7u) {
        n = 7u;
    }
    const bool last = d->sdo.pos + n == d->sdo.len;
    answer(d, out, (uint8_t)((t << 4) | ((7u - n) << 1) | (last ? 1u : 0u)),
           &d->sdo.buf[d->sdo.pos], n);
    d->sdo.pos += n;
    d->sdo.toggle ^= 1u;
    if (last) {
        d->sdo.phase = IDLE;
    }
}

void vd402__sdo(vd402_t *d, const fja_co_frame_t *rx, vd402_out_t *out)
{
    if (rx->dlc != 8u) {
        return;
    }
    const uint8_t cs = (uint8_t)(rx->data[0] >> 5);
    switch (cs) {
    case 1u:
        initiate_download(d, rx, out);
        return;
    case 2u:
        initiate_upload(d, rx, out);
        return;
    case 4u:
        d->sdo.phase = IDLE; /* the client aborts: no answer */
        return;
    case 0u:
        if (d->sdo.phase == DOWNLOAD) {
            download_segment(d, rx, out);
            return;
        }
        break;
    case 3u:
        if (d->sdo.phase == UPLOAD) {
            upload_segment(d, rx, out);
            return;
        }
        break;
    default:
        break;
    }
    /* A segment carries no multiplexer: name the transfer's, or none. */
    const bool seg = cs == 0u || cs == 3u;
    const uint16_t index = d->sdo.phase != IDLE ? d->sdo.index
                           : seg                ? 0u
                                                : fja_co_get_u16(&rx->data[1]);
    const uint8_t sub = d->sdo.phase != IDLE ? d->sdo.sub : seg ? 0u : rx->data[3];
    abort_tx(d, out, index, sub, FJA_CO_SDO_ABORT_COMMAND);
}
