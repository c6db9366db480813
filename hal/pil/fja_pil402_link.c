// SPDX-License-Identifier: Apache-2.0
/*
 * fja_pil402_link.c - the CiA 402 PIL link's codec (see fja_pil402_link.h).
 */
#include "fja_pil402_link.h"

#include <string.h>

#include "fja_pil_link.h"

static void put32(uint8_t *p, uint32_t v)
{
    p[0] = (uint8_t)v;
    p[1] = (uint8_t)(v >> 8);
    p[2] = (uint8_t)(v >> 16);
    p[3] = (uint8_t)(v >> 24);
}

static uint32_t get32(const uint8_t *p)
{
    return (uint32_t)p[0] | (uint32_t)p[1] << 8 | (uint32_t)p[2] << 16 | (uint32_t)p[3] << 24;
}

static bool put_frames(uint8_t *out, uint8_t n, const fja_hal_can_frame_t *fr)
{
    for (unsigned i = 0u; i < n; i++) {
        const fja_hal_can_frame_t *f = &fr[i];
        if (f->rtr || f->id > (f->extended ? 0x1FFFFFFFu : 0x7FFu) || f->dlc > 8u) {
            return false;
        }
        uint8_t *q = out + (size_t)i * FJA_PIL402_FRAME_LEN;
        put32(q, f->id | (f->extended ? 0x80000000u : 0u));
        q[4] = f->dlc;
        memcpy(q + 5, f->data, 8u);
    }
    return true;
}

static bool get_frames(const uint8_t *in, uint8_t n, fja_hal_can_frame_t *fr)
{
    for (unsigned i = 0u; i < n; i++) {
        const uint8_t *q = in + (size_t)i * FJA_PIL402_FRAME_LEN;
        const uint32_t id = get32(q);
        const bool ext = (id & 0x80000000u) != 0u;
        const uint32_t raw = id & 0x7FFFFFFFu;
        if (raw > (ext ? 0x1FFFFFFFu : 0x7FFu) || q[4] > 8u) {
            return false;
        }
        fr[i] = (fja_hal_can_frame_t){.id = raw, .extended = ext, .dlc = q[4]};
        memcpy(fr[i].data, q + 5, 8u);
    }
    return true;
}

size_t fja_pil402_encode_down(const fja_pil402_down_t *d, uint8_t out[FJA_PIL402_MAX_LEN])
{
    if (d->kind > FJA_PIL402_SETUP || d->n > FJA_PIL402_MAX_FRAMES) {
        return 0u;
    }
    out[0] = FJA_PIL402_SYNC_DOWN;
    out[1] = d->kind;
    out[2] = d->n;
    if (!put_frames(out + FJA_PIL402_DOWN_HEAD, d->n, d->frame)) {
        return 0u;
    }
    const size_t n = FJA_PIL402_DOWN_HEAD + (size_t)d->n * FJA_PIL402_FRAME_LEN;
    out[n] = fja_pil_crc8(out, n);
    return n + 1u;
}

size_t fja_pil402_encode_up(const fja_pil402_up_t *u, uint8_t out[FJA_PIL402_MAX_LEN])
{
    if (u->n > FJA_PIL402_MAX_FRAMES) {
        return 0u;
    }
    uint32_t bits;
    memcpy(&bits, &u->current_a, sizeof bits);
    out[0] = FJA_PIL402_SYNC_UP;
    out[1] = u->flags;
    out[2] = u->phase;
    out[3] = u->fault_cause;
    put32(out + 4, u->status);
    put32(out + 8, u->fault);
    put32(out + 12, u->tick_instr);
    put32(out + 16, u->ticks);
    put32(out + 20, bits);
    out[24] = u->n;
    if (!put_frames(out + FJA_PIL402_UP_HEAD, u->n, u->frame)) {
        return 0u;
    }
    const size_t n = FJA_PIL402_UP_HEAD + (size_t)u->n * FJA_PIL402_FRAME_LEN;
    out[n] = fja_pil_crc8(out, n);
    return n + 1u;
}

void fja_pil402_rx_init(fja_pil402_rx_t *rx, uint8_t sync)
{
    memset(rx, 0, sizeof *rx);
    rx->sync = sync;
}

bool fja_pil402_rx_feed(fja_pil402_rx_t *rx, uint8_t byte)
{
    if (rx->len == 0u && byte != rx->sync) {
        return false; /* hunting for the sync byte */
    }
    rx->buf[rx->len++] = byte;
    const size_t head =
        rx->sync == FJA_PIL402_SYNC_DOWN ? FJA_PIL402_DOWN_HEAD : FJA_PIL402_UP_HEAD;
    if (rx->len == head) {
        const uint8_t n = rx->buf[head - 1u];
        if (n > FJA_PIL402_MAX_FRAMES) {
            rx->crc_errors++;
            rx->len = 0u;
            return false;
        }
        rx->need = head + (size_t)n * FJA_PIL402_FRAME_LEN + 1u;
    }
    if (rx->len < head || rx->len < rx->need) {
        return false;
    }
    const size_t n = rx->need;
    rx->len = 0u;
    if (fja_pil_crc8(rx->buf, n - 1u) != rx->buf[n - 1u]) {
        rx->crc_errors++;
        return false;
    }
    return true;
}

bool fja_pil402_decode_down(const uint8_t *p, size_t n, fja_pil402_down_t *d)
{
    if (n < FJA_PIL402_DOWN_HEAD + 1u || p[0] != FJA_PIL402_SYNC_DOWN || p[1] > FJA_PIL402_SETUP ||
        p[2] > FJA_PIL402_MAX_FRAMES ||
        n != FJA_PIL402_DOWN_HEAD + (size_t)p[2] * FJA_PIL402_FRAME_LEN + 1u ||
        fja_pil_crc8(p, n - 1u) != p[n - 1u]) {
        return false;
    }
    d->kind = p[1];
    d->n = p[2];
    return get_frames(p + FJA_PIL402_DOWN_HEAD, d->n, d->frame);
}

bool fja_pil402_decode_up(const uint8_t *p, size_t n, fja_pil402_up_t *u)
{
    if (n < FJA_PIL402_UP_HEAD + 1u || p[0] != FJA_PIL402_SYNC_UP ||
        p[24] > FJA_PIL402_MAX_FRAMES ||
        n != FJA_PIL402_UP_HEAD + (size_t)p[24] * FJA_PIL402_FRAME_LEN + 1u ||
        fja_pil_crc8(p, n - 1u) != p[n - 1u]) {
        return false;
    }
    const uint32_t bits = get32(p + 20);
    *u = (fja_pil402_up_t){.flags = p[1],
                           .phase = p[2],
                           .fault_cause = p[3],
                           .status = get32(p + 4),
                           .fault = get32(p + 8),
                           .tick_instr = get32(p + 12),
                           .ticks = get32(p + 16),
                           .n = p[24]};
    memcpy(&u->current_a, &bits, sizeof bits);
    return get_frames(p + FJA_PIL402_UP_HEAD, u->n, u->frame);
}
