// SPDX-License-Identifier: Apache-2.0
/*
 * fja_drive_link.c - encode and decode the frames of fja_drive_link.h.
 *
 * Byte order by shifts; the float through memcpy, finiteness tested on its
 * bits (a -ffinite-math-only build may fold isfinite()).
 */
#include "fja_drive_link.h"

#include <string.h>

#define NODE_MAX 63u

static uint32_t get_u32(const uint8_t *p)
{
    return (uint32_t)p[0] | ((uint32_t)p[1] << 8) | ((uint32_t)p[2] << 16) | ((uint32_t)p[3] << 24);
}

static void put_u32(uint8_t *p, uint32_t u)
{
    p[0] = (uint8_t)(u & 0xFFu);
    p[1] = (uint8_t)((u >> 8) & 0xFFu);
    p[2] = (uint8_t)((u >> 16) & 0xFFu);
    p[3] = (uint8_t)(u >> 24);
}

static void start_frame(fja_hal_can_frame_t *f, uint32_t fn, uint8_t node, uint8_t dlc)
{
    memset(f, 0, sizeof *f);
    f->id = FJA_DL_PREFIX | (fn << 6) | node;
    f->extended = true;
    f->dlc = dlc;
}

uint8_t fja_dl_kind(const fja_hal_can_frame_t *frame, uint8_t *node)
{
    if (frame == NULL || !frame->extended || frame->id > 0x1FFFFFFFu ||
        (frame->id & FJA_DL_PREFIX_MASK) != FJA_DL_PREFIX) {
        return 0u;
    }
    const uint32_t fn = (frame->id >> 6) & 0x1Fu;
    if (fn != FJA_DL_FN_ENC && fn != FJA_DL_FN_CUR && fn != FJA_DL_FN_START) {
        return 0u;
    }
    if (node != NULL) {
        *node = (uint8_t)(frame->id & 0x3Fu);
    }
    return (uint8_t)fn;
}

/* The checks every decoder shares, up to the payload. */
static int check(const fja_hal_can_frame_t *frame, uint8_t node, uint32_t fn, uint8_t dlc)
{
    uint8_t n = 0u;
    if (fja_dl_kind(frame, &n) != fn) {
        return FJA_ERR_DL_NOT_LINK;
    }
    if (node == 0u || node > NODE_MAX || n != node) {
        return FJA_ERR_CAN_NODE;
    }
    if (frame->rtr || frame->dlc != dlc) {
        return FJA_ERR_DL_FORMAT;
    }
    return FJA_OK;
}

int fja_dl_encode_enc(uint8_t node, const fja_dl_enc_t *enc, fja_hal_can_frame_t *frame)
{
    if (enc == NULL || frame == NULL) {
        return FJA_ERR_NULL;
    }
    if (node == 0u || node > NODE_MAX) {
        return FJA_ERR_CAN_NODE;
    }
    if (enc->applied && enc->age_ticks > FJA_DL_AGE_MAX) {
        return FJA_ERR_RANGE;
    }
    const uint8_t a = enc->applied ? (uint8_t)(enc->age_ticks + 1u) : 0u;
    start_frame(frame, FJA_DL_FN_ENC, node, FJA_DL_ENC_DLC);
    put_u32(frame->data, enc->motor_raw);
    frame->data[4] = (uint8_t)(enc->joint_raw & 0xFFu);
    frame->data[5] = (uint8_t)(enc->joint_raw >> 8);
    frame->data[6] = enc->seq;
    frame->data[7] = (uint8_t)((enc->motor_valid ? FJA_DL_ENC_MOTOR_OK : 0u) |
                               (enc->joint_valid ? FJA_DL_ENC_JOINT_OK : 0u) |
                               (enc->watchdog_fault ? FJA_DL_ENC_WATCHDOG : 0u) |
                               (uint8_t)(a << FJA_DL_ENC_APPLIED_SHIFT));
    return FJA_OK;
}

int fja_dl_decode_enc(const fja_hal_can_frame_t *frame, uint8_t node, fja_dl_enc_t *enc)
{
    if (frame == NULL || enc == NULL) {
        return FJA_ERR_NULL;
    }
    const int rc = check(frame, node, FJA_DL_FN_ENC, FJA_DL_ENC_DLC);
    if (rc != FJA_OK) {
        return rc;
    }
    /* every bit of byte 7 has a meaning: the flags and A */
    const uint8_t *d = frame->data;
    const uint8_t a = (uint8_t)((d[7] & FJA_DL_ENC_APPLIED_MASK) >> FJA_DL_ENC_APPLIED_SHIFT);
    enc->motor_raw = get_u32(d);
    enc->joint_raw = (uint16_t)(d[4] | (uint16_t)(d[5] << 8));
    enc->seq = d[6];
    enc->motor_valid = (d[7] & FJA_DL_ENC_MOTOR_OK) != 0u;
    enc->joint_valid = (d[7] & FJA_DL_ENC_JOINT_OK) != 0u;
    enc->watchdog_fault = (d[7] & FJA_DL_ENC_WATCHDOG) != 0u;
    enc->applied = a != 0u;
    enc->age_ticks = a != 0u ? (uint8_t)(a - 1u) : 0u;
    return FJA_OK;
}

int fja_dl_encode_cur(uint8_t node, const fja_dl_cur_t *cur, fja_hal_can_frame_t *frame)
{
    if (cur == NULL || frame == NULL) {
        return FJA_ERR_NULL;
    }
    if (node == 0u || node > NODE_MAX) {
        return FJA_ERR_CAN_NODE;
    }
    uint32_t u;
    memcpy(&u, &cur->current_a, sizeof u);
    if ((u & 0x7F800000u) == 0x7F800000u) {
        return FJA_ERR_NONFINITE;
    }
    start_frame(frame, FJA_DL_FN_CUR, node, FJA_DL_CUR_DLC);
    put_u32(frame->data, u);
    frame->data[4] =
        (uint8_t)((cur->seq & FJA_DL_CUR_SEQ_MASK) | (cur->enable ? FJA_DL_CUR_ENABLE : 0u));
    return FJA_OK;
}

int fja_dl_decode_cur(const fja_hal_can_frame_t *frame, uint8_t node, fja_dl_cur_t *cur)
{
    if (frame == NULL || cur == NULL) {
        return FJA_ERR_NULL;
    }
    const int rc = check(frame, node, FJA_DL_FN_CUR, FJA_DL_CUR_DLC);
    if (rc != FJA_OK) {
        return rc;
    }
    const uint8_t *d = frame->data;
    const uint32_t u = get_u32(d);
    if ((u & 0x7F800000u) == 0x7F800000u) {
        return FJA_ERR_NONFINITE;
    }
    memcpy(&cur->current_a, &u, sizeof u);
    cur->seq = (uint8_t)(d[4] & FJA_DL_CUR_SEQ_MASK);
    cur->enable = (d[4] & FJA_DL_CUR_ENABLE) != 0u;
    return FJA_OK;
}

static bool start_in_range(const fja_dl_start_t *st)
{
    return st->watchdog_ticks >= 1u && st->delay_ticks <= FJA_DL_MAX_DELAY &&
           st->tick_us >= FJA_DL_MIN_TICK_US && st->tick_us <= FJA_DL_MAX_TICK_US;
}

int fja_dl_encode_start(uint8_t node, const fja_dl_start_t *st, fja_hal_can_frame_t *frame)
{
    if (st == NULL || frame == NULL) {
        return FJA_ERR_NULL;
    }
    if (node == 0u || node > NODE_MAX) {
        return FJA_ERR_CAN_NODE;
    }
    if (!start_in_range(st)) {
        return FJA_ERR_RANGE;
    }
    start_frame(frame, FJA_DL_FN_START, node, FJA_DL_START_DLC);
    frame->data[0] = FJA_DL_VERSION;
    frame->data[1] = st->watchdog_ticks;
    frame->data[2] = st->delay_ticks;
    frame->data[3] = st->lockstep ? FJA_DL_START_LOCKSTEP : 0u;
    frame->data[4] = (uint8_t)(st->tick_us & 0xFFu);
    frame->data[5] = (uint8_t)(st->tick_us >> 8);
    return FJA_OK;
}

int fja_dl_decode_start(const fja_hal_can_frame_t *frame, uint8_t node, fja_dl_start_t *st)
{
    if (frame == NULL || st == NULL) {
        return FJA_ERR_NULL;
    }
    const int rc = check(frame, node, FJA_DL_FN_START, FJA_DL_START_DLC);
    if (rc != FJA_OK) {
        return rc;
    }
    const uint8_t *d = frame->data;
    if ((d[3] & (uint8_t)~FJA_DL_START_LOCKSTEP) != 0u) {
        return FJA_ERR_DL_FORMAT;
    }
    const fja_dl_start_t s = {.version = d[0],
                              .watchdog_ticks = d[1],
                              .delay_ticks = d[2],
                              .lockstep = (d[3] & FJA_DL_START_LOCKSTEP) != 0u,
                              .tick_us = (uint16_t)(d[4] | (uint16_t)(d[5] << 8))};
    if (d[0] < FJA_DL_VERSION_MIN || d[0] > FJA_DL_VERSION || !start_in_range(&s)) {
        return FJA_ERR_RANGE;
    }
    *st = s;
    return FJA_OK;
}

const char *fja_dl_err_name(int err)
{
    switch (err) {
    case FJA_OK:
        return "ok";
    case FJA_ERR_NULL:
        return "NULL argument";
    case FJA_ERR_DL_NOT_LINK:
        return "not a drive-link frame of this kind";
    case FJA_ERR_CAN_NODE:
        return "other node";
    case FJA_ERR_DL_FORMAT:
        return "malformed (RTR, DLC or reserved bit)";
    case FJA_ERR_NONFINITE:
        return "non-finite current";
    case FJA_ERR_RANGE:
        return "field out of range";
    default:
        return "unknown";
    }
}
