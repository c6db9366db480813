// SPDX-License-Identifier: Apache-2.0
/*
 * fja_can_proto.c - encode and decode the frames of fja_can_proto.h.
 *
 * Byte order is fixed by shifts, not by the host's endianness, and floats
 * travel through memcpy so no pointer is type-punned.
 */
#include "fja_can_proto.h"

#include <math.h>
#include <stdbool.h>
#include <stddef.h>
#include <string.h>

/* ---- little-endian fields ---------------------------------------------- */

static void put_u16(uint8_t *p, uint16_t v)
{
    p[0] = (uint8_t)(v & 0xFFu);
    p[1] = (uint8_t)(v >> 8);
}

static uint16_t get_u16(const uint8_t *p)
{
    return (uint16_t)((uint16_t)p[0] | (uint16_t)((uint16_t)p[1] << 8));
}

static void put_i16(uint8_t *p, int16_t v)
{
    put_u16(p, (uint16_t)v);
}

static int16_t get_i16(const uint8_t *p)
{
    return (int16_t)get_u16(p);
}

static void put_f32(uint8_t *p, float v)
{
    uint32_t u;
    memcpy(&u, &v, sizeof u);
    p[0] = (uint8_t)(u & 0xFFu);
    p[1] = (uint8_t)((u >> 8) & 0xFFu);
    p[2] = (uint8_t)((u >> 16) & 0xFFu);
    p[3] = (uint8_t)(u >> 24);
}

static uint32_t get_u32(const uint8_t *p)
{
    return (uint32_t)p[0] | ((uint32_t)p[1] << 8) | ((uint32_t)p[2] << 16) | ((uint32_t)p[3] << 24);
}

/* binary32 with all exponent bits set is an infinity or a NaN.  Tested on
 * the wire bits rather than with isfinite(), which a -ffinite-math-only
 * build would be free to fold to true. */
static bool f32_bits_finite(uint32_t u)
{
    return (u & 0x7F800000u) != 0x7F800000u;
}

static float f32_from_bits(uint32_t u)
{
    float v;
    memcpy(&v, &u, sizeof v);
    return v;
}

/*
 * x / lsb rounded to the nearest integer (half away from zero), if it lies
 * in [lo, hi].  The bounds are checked on the float before the conversion,
 * because converting an out-of-range float to an integer is undefined.
 */
static bool to_fixed(float x, float inv_lsb, int32_t lo, int32_t hi, int32_t *out)
{
    float r = x * inv_lsb;
    r = (r >= 0.0f) ? r + 0.5f : r - 0.5f;
    if (!(r > (float)lo - 1.0f && r < (float)hi + 1.0f)) {
        return false;
    }
    *out = (int32_t)r; /* truncation after the +-0.5 is the rounding */
    return true;
}

/*
 * x / lsb (x times inv_lsb) rounded half away from zero, saturated to
 * +-INT16_MAX (INT16_MIN is reserved for "not available", na, which a
 * non-finite x gives).  The usual case, a finite value in range, is the
 * first test; NaN and infinities fail it too and are sorted out after.
 */
static int16_t sat_field(float x, float inv_lsb, int16_t na)
{
    const float r = x * inv_lsb;
    if (fabsf(r) < 32767.0f) {
        return (int16_t)((r >= 0.0f) ? r + 0.5f : r - 0.5f);
    }
    if (!isfinite(x)) {
        return na;
    }
    return r > 0.0f ? INT16_MAX : -INT16_MAX;
}

/* Saturating torque field of STATUS. */
static int16_t torque_field(float tau_nm)
{
    return sat_field(tau_nm, 1.0f / FJA_CAN_TORQUE_LSB_NM, FJA_CAN_TORQUE_NA);
}

/* Saturating current field of IDENT_LOG, 1 mA. */
static int16_t current_field(float i_a)
{
    return sat_field(i_a, 1.0f / FJA_CAN_IDENT_CURRENT_LSB_A, FJA_CAN_CURRENT_NA);
}

static void put_u32(uint8_t *p, uint32_t u)
{
    p[0] = (uint8_t)(u & 0xFFu);
    p[1] = (uint8_t)((u >> 8) & 0xFFu);
    p[2] = (uint8_t)((u >> 16) & 0xFFu);
    p[3] = (uint8_t)(u >> 24);
}

/* The int32 whose two's-complement bits are u (portable). */
static int32_t i32_of_bits(uint32_t u)
{
    return u <= (uint32_t)INT32_MAX ? (int32_t)u : (int32_t)(u - 0x80000000u) + INT32_MIN;
}

static float torque_value(int16_t raw)
{
    if (raw == FJA_CAN_TORQUE_NA) {
        return NAN;
    }
    return (float)raw * FJA_CAN_TORQUE_LSB_NM;
}

static void frame_start(fja_hal_can_frame_t *f, uint32_t function, uint8_t node, uint8_t dlc)
{
    /* An initialiser, not memset: newlib-nano's memset goes byte by byte,
     * and this runs for every frame of every tick. */
    *f = (fja_hal_can_frame_t){.id = fja_can_cmd_id(function, node), .extended = true, .dlc = dlc};
}

/* Every field of a command zero: a copy of a zero command, which GCC makes
 * with a few multiple-register loads and stores (`fja_cmd_t c = {0}` is a
 * call of newlib-nano's byte-wise memset, once per received frame). */
static const fja_cmd_t cmd_zero;

static void cmd_clear(fja_cmd_t *c)
{
    *c = cmd_zero;
}

/* The check shared by every decoder: an identifier of this protocol. */
static int check_frame(const fja_hal_can_frame_t *f)
{
    return fja_can_is_proto_id(f) ? FJA_OK : FJA_ERR_CAN_EXTENDED;
}

/* 1 + the DLC of each command function; 0 for every other code (replies,
 * drive-link frames, unassigned): one table look-up per received frame
 * instead of two switches. */
static const uint8_t command_dlc_plus1[32] = {
    [FJA_CAN_FN_SET_MODE] = 1u + 1u,      [FJA_CAN_FN_SET_TORQUE] = 1u + 4u,
    [FJA_CAN_FN_SET_IMPEDANCE] = 1u + 8u, [FJA_CAN_FN_CLEAR_FAULT] = 1u + 0u,
    [FJA_CAN_FN_SET_STRUCTURE] = 1u + 1u, [FJA_CAN_FN_STOP_IDENT] = 1u + 0u,
    [FJA_CAN_FN_START_IDENT] = 1u + 8u,   [FJA_CAN_FN_HEARTBEAT] = 1u + 0u,
    [FJA_CAN_FN_ARM_IDENT] = 1u + 2u,     [FJA_CAN_FN_PARAM_READ] = 1u + 2u,
    [FJA_CAN_FN_PARAM_WRITE] = 1u + 6u,   [FJA_CAN_FN_PARAM_CMD] = 1u + 1u,
    [FJA_CAN_FN_START_CAL] = 1u + 5u,
};

/* ---- public --------------------------------------------------------------- */

/* An identifier of at most 29 bits with the prefix, in one test: the
 * prefix has no bit above 29, so the mask takes those bits too. */
_Static_assert((FJA_CAN_CMD_PREFIX & ~FJA_CAN_EXT_ID_MAX) == 0u, "a 29-bit prefix");

bool fja_can_is_proto_id(const fja_hal_can_frame_t *frame)
{
    return frame != NULL && frame->extended &&
           (frame->id & (FJA_CAN_PREFIX_MASK | ~FJA_CAN_EXT_ID_MAX)) == FJA_CAN_CMD_PREFIX;
}

uint8_t fja_can_function_of(const fja_hal_can_frame_t *frame)
{
    if (frame == NULL || check_frame(frame) != FJA_OK) {
        return FJA_CAN_FN_NONE;
    }
    return (uint8_t)((frame->id >> 6) & 0x1Fu);
}

/* The payload checks of a command frame of the right DLC (RANGE,
 * NONFINITE), all made before anything is written. */
static int check_payload(uint32_t fn, const uint8_t *d, uint8_t my_node)
{
    switch (fn) {
    case FJA_CAN_FN_SET_MODE:
        return d[0] < (uint8_t)FJA_MODE_COUNT_ ? FJA_OK : FJA_ERR_RANGE;
    case FJA_CAN_FN_SET_TORQUE:
    case FJA_CAN_FN_START_CAL:
        return f32_bits_finite(get_u32(d)) ? FJA_OK : FJA_ERR_NONFINITE;
    case FJA_CAN_FN_ARM_IDENT:
        /* The key and this node's own id: a frame that arms by accident
         * (a stray DLC-2 frame, one meant for another node) is refused. */
        return (d[0] == FJA_CAN_ARM_KEY && d[1] == my_node) ? FJA_OK : FJA_ERR_RANGE;
    case FJA_CAN_FN_PARAM_CMD:
        return (d[0] >= 1u && d[0] <= 3u) ? FJA_OK : FJA_ERR_RANGE;
    case FJA_CAN_FN_START_IDENT:
        return d[0] < (uint8_t)FJA_IDENT_KIND_COUNT_ ? FJA_OK : FJA_ERR_RANGE;
    case FJA_CAN_FN_SET_STRUCTURE:
        return d[0] < (uint8_t)FJA_STRUCT_COUNT_ ? FJA_OK : FJA_ERR_RANGE;
    default: /* every bit pattern is valid */
        return FJA_OK;
    }
}

int fja_can_decode_cmd(const fja_hal_can_frame_t *frame, uint8_t my_node, fja_cmd_t *cmd)
{
    if (frame == NULL || cmd == NULL) {
        return FJA_ERR_NULL;
    }
    if (my_node == FJA_CAN_NODE_BROADCAST || my_node > FJA_CAN_NODE_MAX) {
        return FJA_ERR_CAN_NODE;
    }
    /* What is not one of this joint's commands is other devices' traffic
     * (a 29-bit frame, CANopen NMT, another node, a reply or drive-link
     * frame, an unassigned function): none of this node's business, so it
     * is reported as NODE, which the application drops silently. */
    if (check_frame(frame) != FJA_OK) {
        return FJA_ERR_CAN_NODE;
    }
    const uint32_t node = frame->id & 0x3Fu;
    if (node != my_node && node != FJA_CAN_NODE_BROADCAST) {
        return FJA_ERR_CAN_NODE;
    }
    const uint32_t fn = (frame->id >> 6) & 0x1Fu;
    const uint8_t dlc_plus1 = command_dlc_plus1[fn];
    if (dlc_plus1 == 0u) {
        return FJA_ERR_CAN_NODE;
    }
    if (frame->rtr) {
        return FJA_ERR_CAN_RTR;
    }
    const uint8_t dlc_want = (uint8_t)(dlc_plus1 - 1u);
    if (frame->dlc != dlc_want) {
        return FJA_ERR_CAN_DLC;
    }

    const uint8_t *d = frame->data;
    const int prc = check_payload(fn, d, my_node);
    if (prc != FJA_OK) {
        return prc; /* *cmd untouched */
    }
    /* Nothing can fail from here: the command is written in place, not
     * built in a copy of the whole fja_cmd_t per frame. */
    fja_cmd_t *c = cmd;
    cmd_clear(c);
    switch (fn) {
    case FJA_CAN_FN_SET_MODE:
        c->kind = FJA_CMD_SET_MODE;
        c->mode = (fja_mode_t)d[0];
        break;
    case FJA_CAN_FN_SET_TORQUE:
        c->kind = FJA_CMD_SET_TORQUE;
        c->tau_des_nm = f32_from_bits(get_u32(d));
        break;
    case FJA_CAN_FN_SET_IMPEDANCE:
        /* Fixed point: every bit pattern is a finite, in-range value, and
         * the unsigned gains cannot be negative. */
        c->kind = FJA_CMD_SET_IMPEDANCE;
        c->imp_setpoint_rad = (float)get_i16(&d[0]) * FJA_CAN_IMP_SETPOINT_LSB_RAD;
        c->imp_stiffness_nm_rad = (float)get_u16(&d[2]) * FJA_CAN_IMP_STIFFNESS_LSB_NM_RAD;
        c->imp_damping_nms = (float)get_u16(&d[4]) * FJA_CAN_IMP_DAMPING_LSB_NMS;
        c->imp_tau_offset_nm = (float)get_i16(&d[6]) * FJA_CAN_TORQUE_LSB_NM;
        break;
    case FJA_CAN_FN_CLEAR_FAULT:
        c->kind = FJA_CMD_CLEAR_FAULT;
        break;
    case FJA_CAN_FN_STOP_IDENT:
        c->kind = FJA_CMD_STOP_IDENT;
        break;
    case FJA_CAN_FN_HEARTBEAT:
        c->kind = FJA_CMD_HEARTBEAT;
        break;
    case FJA_CAN_FN_ARM_IDENT:
        c->kind = FJA_CMD_ARM_IDENT;
        break;
    case FJA_CAN_FN_PARAM_READ:
        c->kind = FJA_CMD_PARAM_READ;
        c->param_index = get_u16(d);
        break;
    case FJA_CAN_FN_PARAM_WRITE:
        c->kind = FJA_CMD_PARAM_WRITE;
        c->param_index = get_u16(d);
        c->param_value = get_u32(&d[2]);
        break;
    case FJA_CAN_FN_PARAM_CMD:
        c->kind = d[0] == 1u   ? FJA_CMD_PARAM_SAVE
                  : d[0] == 2u ? FJA_CMD_PARAM_RESTORE
                               : FJA_CMD_PARAM_REVERT; /* 3 (check_payload) */
        break;
    case FJA_CAN_FN_START_CAL:
        /* The speed as float32 (0: default); the application judges the
         * ranges of both. */
        c->kind = FJA_CMD_START_CAL;
        c->cal_speed_rad_s = f32_from_bits(get_u32(d));
        c->cal_revolutions = d[4];
        break;
    case FJA_CAN_FN_START_IDENT:
        /* Fixed point again: every value is finite; the application judges
         * the range (amplitude 0, duration 0 or too long: REJECTED). */
        c->kind = FJA_CMD_START_IDENT;
        c->ident_kind = (fja_ident_kind_t)d[0];
        /* Divided, not multiplied by the LSB (1e-3f is not exact): n mA
         * decodes to the float nearest n / 1000, the same float a host
         * gets from the literal, so the application's 50 % rule judges the
         * value the frame was made from. */
        c->ident_amplitude_a = (float)get_u16(&d[1]) / FJA_CAN_IDENT_COUNTS_PER_A;
        c->ident_duration_s = (float)get_u16(&d[3]) * FJA_CAN_IDENT_DURATION_LSB_S;
        c->ident_bias_a = (float)get_i16(&d[5]) / FJA_CAN_IDENT_COUNTS_PER_A;
        if (c->ident_kind == FJA_IDENT_PRBS) {
            c->ident_prbs_hold_ticks = d[7]; /* 0: the application's default */
        } else if (d[7] != 0u) {
            c->ident_chirp_f0_hz = FJA_APP_IDENT_CHIRP_F0_HZ;
            c->ident_chirp_f1_hz = (float)d[7];
        }
        break;
    default: /* FJA_CAN_FN_SET_STRUCTURE */
        c->kind = FJA_CMD_SET_STRUCTURE;
        c->structure = (fja_structure_t)d[0];
        break;
    }
    return FJA_OK;
}

bool fja_can_is_stop(const fja_hal_can_frame_t *frame, uint8_t my_node)
{
    if (fja_can_function_of(frame) != FJA_CAN_FN_SET_MODE) {
        return false; /* the flood's frames end here */
    }
    fja_cmd_t cmd;
    return fja_can_decode_cmd(frame, my_node, &cmd) == FJA_OK && cmd.kind == FJA_CMD_SET_MODE &&
           cmd.mode == FJA_MODE_DISABLED;
}

int fja_can_encode_cmd(uint8_t node, const fja_cmd_t *cmd, fja_hal_can_frame_t *frame)
{
    if (cmd == NULL || frame == NULL) {
        return FJA_ERR_NULL;
    }
    if (node > FJA_CAN_NODE_MAX) {
        return FJA_ERR_CAN_NODE;
    }
    fja_hal_can_frame_t f;
    switch (cmd->kind) {
    case FJA_CMD_SET_MODE:
        if ((unsigned)cmd->mode >= (unsigned)FJA_MODE_COUNT_) {
            return FJA_ERR_RANGE;
        }
        frame_start(&f, FJA_CAN_FN_SET_MODE, node, 1u);
        f.data[0] = (uint8_t)cmd->mode;
        break;
    case FJA_CMD_SET_TORQUE:
        if (!isfinite(cmd->tau_des_nm)) {
            return FJA_ERR_NONFINITE;
        }
        frame_start(&f, FJA_CAN_FN_SET_TORQUE, node, 4u);
        put_f32(f.data, cmd->tau_des_nm);
        break;
    case FJA_CMD_SET_IMPEDANCE: {
        if (!isfinite(cmd->imp_setpoint_rad) || !isfinite(cmd->imp_stiffness_nm_rad) ||
            !isfinite(cmd->imp_damping_nms) || !isfinite(cmd->imp_tau_offset_nm)) {
            return FJA_ERR_NONFINITE;
        }
        int32_t sp, k, b, off;
        if (!to_fixed(cmd->imp_setpoint_rad, 1.0f / FJA_CAN_IMP_SETPOINT_LSB_RAD, INT16_MIN,
                      INT16_MAX, &sp) ||
            !to_fixed(cmd->imp_stiffness_nm_rad, 1.0f / FJA_CAN_IMP_STIFFNESS_LSB_NM_RAD, 0,
                      UINT16_MAX, &k) ||
            !to_fixed(cmd->imp_damping_nms, 1.0f / FJA_CAN_IMP_DAMPING_LSB_NMS, 0, UINT16_MAX,
                      &b) ||
            !to_fixed(cmd->imp_tau_offset_nm, 1.0f / FJA_CAN_TORQUE_LSB_NM, INT16_MIN, INT16_MAX,
                      &off)) {
            return FJA_ERR_RANGE;
        }
        frame_start(&f, FJA_CAN_FN_SET_IMPEDANCE, node, 8u);
        put_i16(&f.data[0], (int16_t)sp);
        put_u16(&f.data[2], (uint16_t)k);
        put_u16(&f.data[4], (uint16_t)b);
        put_i16(&f.data[6], (int16_t)off);
        break;
    }
    case FJA_CMD_CLEAR_FAULT:
        frame_start(&f, FJA_CAN_FN_CLEAR_FAULT, node, 0u);
        break;
    case FJA_CMD_SET_STRUCTURE:
        if ((unsigned)cmd->structure >= (unsigned)FJA_STRUCT_COUNT_) {
            return FJA_ERR_RANGE;
        }
        frame_start(&f, FJA_CAN_FN_SET_STRUCTURE, node, 1u);
        f.data[0] = (uint8_t)cmd->structure;
        break;
    case FJA_CMD_STOP_IDENT:
        frame_start(&f, FJA_CAN_FN_STOP_IDENT, node, 0u);
        break;
    case FJA_CMD_HEARTBEAT:
        frame_start(&f, FJA_CAN_FN_HEARTBEAT, node, 0u);
        break;
    case FJA_CMD_ARM_IDENT:
        frame_start(&f, FJA_CAN_FN_ARM_IDENT, node, 2u);
        f.data[0] = FJA_CAN_ARM_KEY;
        f.data[1] = node;
        break;
    case FJA_CMD_START_CAL:
        if (!isfinite(cmd->cal_speed_rad_s)) {
            return FJA_ERR_NONFINITE;
        }
        frame_start(&f, FJA_CAN_FN_START_CAL, node, 5u);
        put_f32(f.data, cmd->cal_speed_rad_s);
        f.data[4] = cmd->cal_revolutions;
        break;
    case FJA_CMD_PARAM_READ:
        frame_start(&f, FJA_CAN_FN_PARAM_READ, node, 2u);
        put_u16(f.data, cmd->param_index);
        break;
    case FJA_CMD_PARAM_WRITE:
        frame_start(&f, FJA_CAN_FN_PARAM_WRITE, node, 6u);
        put_u16(f.data, cmd->param_index);
        put_u32(&f.data[2], cmd->param_value);
        break;
    case FJA_CMD_PARAM_SAVE:
    case FJA_CMD_PARAM_RESTORE:
    case FJA_CMD_PARAM_REVERT:
        frame_start(&f, FJA_CAN_FN_PARAM_CMD, node, 1u);
        f.data[0] = (uint8_t)(cmd->kind == FJA_CMD_PARAM_SAVE      ? 1u
                              : cmd->kind == FJA_CMD_PARAM_RESTORE ? 2u
                                                                   : 3u);
        break;
    case FJA_CMD_START_IDENT: {
        if (!isfinite(cmd->ident_amplitude_a) || !isfinite(cmd->ident_duration_s) ||
            !isfinite(cmd->ident_bias_a) || !isfinite(cmd->ident_chirp_f0_hz) ||
            !isfinite(cmd->ident_chirp_f1_hz)) {
            return FJA_ERR_NONFINITE;
        }
        if ((unsigned)cmd->ident_kind >= (unsigned)FJA_IDENT_KIND_COUNT_) {
            return FJA_ERR_RANGE;
        }
        int32_t amp, dur, bias, shape;
        if (!to_fixed(cmd->ident_amplitude_a, FJA_CAN_IDENT_COUNTS_PER_A, 0, UINT16_MAX, &amp) ||
            !to_fixed(cmd->ident_duration_s, 1.0f / FJA_CAN_IDENT_DURATION_LSB_S, 0, UINT16_MAX,
                      &dur) ||
            !to_fixed(cmd->ident_bias_a, FJA_CAN_IDENT_COUNTS_PER_A, INT16_MIN, INT16_MAX, &bias)) {
            return FJA_ERR_RANGE;
        }
        if (cmd->ident_kind == FJA_IDENT_PRBS) {
            if ((cmd->ident_prbs_order != 0u &&
                 cmd->ident_prbs_order != FJA_APP_IDENT_PRBS_ORDER) ||
                (cmd->ident_prbs_seed != 0u && cmd->ident_prbs_seed != FJA_APP_IDENT_PRBS_SEED) ||
                cmd->ident_prbs_hold_ticks > 255u) {
                return FJA_ERR_RANGE;
            }
            shape = (int32_t)cmd->ident_prbs_hold_ticks;
        } else if (cmd->ident_chirp_f0_hz == 0.0f && cmd->ident_chirp_f1_hz == 0.0f) {
            shape = 0; /* the default band */
        } else {
            if (cmd->ident_chirp_f0_hz != FJA_APP_IDENT_CHIRP_F0_HZ ||
                !to_fixed(cmd->ident_chirp_f1_hz, 1.0f, 1, 255, &shape)) {
                return FJA_ERR_RANGE;
            }
        }
        frame_start(&f, FJA_CAN_FN_START_IDENT, node, 8u);
        f.data[0] = (uint8_t)cmd->ident_kind;
        put_u16(&f.data[1], (uint16_t)amp);
        put_u16(&f.data[3], (uint16_t)dur);
        put_i16(&f.data[5], (int16_t)bias);
        f.data[7] = (uint8_t)shape;
        break;
    }
    default:
        return FJA_ERR_RANGE;
    }
    *frame = f;
    return FJA_OK;
}

int fja_can_encode_status(uint8_t node, const fja_can_status_t *st, fja_hal_can_frame_t *frame)
{
    if (st == NULL || frame == NULL) {
        return FJA_ERR_NULL;
    }
    if (node == FJA_CAN_NODE_BROADCAST || node > FJA_CAN_NODE_MAX) {
        return FJA_ERR_CAN_NODE;
    }
    frame_start(frame, FJA_CAN_FN_STATUS, node, 8u);
    frame->data[0] = (uint8_t)st->mode;
    frame->data[1] = st->status;
    frame->data[2] = st->fault;
    frame->data[3] = st->counter;
    put_i16(&frame->data[4], torque_field(st->tau_a_nm));
    put_i16(&frame->data[6], torque_field(st->tau_des_nm));
    return FJA_OK;
}

/* Shared front of the reply decoders. */
static int check_reply(const fja_hal_can_frame_t *frame, uint32_t function, uint8_t dlc,
                       uint8_t *node)
{
    int rc = check_frame(frame);
    if (rc != FJA_OK) {
        return rc;
    }
    if (frame->rtr) {
        return FJA_ERR_CAN_RTR;
    }
    if (((frame->id >> 6) & 0x1Fu) != function) {
        return FJA_ERR_CAN_FUNCTION;
    }
    if (frame->dlc != dlc) {
        return FJA_ERR_CAN_DLC;
    }
    if (node != NULL) {
        *node = (uint8_t)(frame->id & 0x3Fu);
    }
    return FJA_OK;
}

int fja_can_decode_status(const fja_hal_can_frame_t *frame, uint8_t *node, fja_can_status_t *st)
{
    if (frame == NULL || st == NULL) {
        return FJA_ERR_NULL;
    }
    int rc = check_reply(frame, FJA_CAN_FN_STATUS, 8u, node);
    if (rc != FJA_OK) {
        return rc;
    }
    st->mode = (fja_mode_t)frame->data[0];
    st->status = frame->data[1];
    st->fault = frame->data[2];
    st->counter = frame->data[3];
    st->tau_a_nm = torque_value(get_i16(&frame->data[4]));
    st->tau_des_nm = torque_value(get_i16(&frame->data[6]));
    return FJA_OK;
}

int fja_can_encode_error(uint8_t node, const fja_can_error_info_t *e, fja_hal_can_frame_t *frame)
{
    if (e == NULL || frame == NULL) {
        return FJA_ERR_NULL;
    }
    if (node == FJA_CAN_NODE_BROADCAST || node > FJA_CAN_NODE_MAX) {
        return FJA_ERR_CAN_NODE;
    }
    frame_start(frame, FJA_CAN_FN_ERROR, node, 4u);
    /* On the wire the reason is the positive code, so a bus dump reads 06
     * for "wrong DLC" rather than FA. */
    frame->data[0] = (uint8_t)(-(int)e->reason);
    frame->data[1] = e->function;
    frame->data[2] = (uint8_t)e->app_err;
    frame->data[3] = e->reject_count;
    return FJA_OK;
}

int fja_can_decode_error(const fja_hal_can_frame_t *frame, uint8_t *node, fja_can_error_info_t *e)
{
    if (frame == NULL || e == NULL) {
        return FJA_ERR_NULL;
    }
    int rc = check_reply(frame, FJA_CAN_FN_ERROR, 4u, node);
    if (rc != FJA_OK) {
        return rc;
    }
    e->reason = (int8_t)(-(int)frame->data[0]);
    e->function = frame->data[1];
    e->app_err = (int8_t)frame->data[2];
    e->reject_count = frame->data[3];
    return FJA_OK;
}

int fja_can_encode_ident_log(uint8_t node, const fja_can_ident_log_t *lg,
                             fja_hal_can_frame_t *frame)
{
    if (lg == NULL || frame == NULL) {
        return FJA_ERR_NULL;
    }
    if (node == FJA_CAN_NODE_BROADCAST || node > FJA_CAN_NODE_MAX) {
        return FJA_ERR_CAN_NODE;
    }
    frame_start(frame, FJA_CAN_FN_IDENT_LOG, node, 8u);
    put_u32(&frame->data[0], (uint32_t)lg->motor_count);
    put_i16(&frame->data[4], lg->joint_count);
    put_i16(&frame->data[6], current_field(lg->current_a));
    return FJA_OK;
}

int fja_can_decode_ident_log(const fja_hal_can_frame_t *frame, uint8_t *node,
                             fja_can_ident_log_t *lg)
{
    if (frame == NULL || lg == NULL) {
        return FJA_ERR_NULL;
    }
    int rc = check_reply(frame, FJA_CAN_FN_IDENT_LOG, 8u, node);
    if (rc != FJA_OK) {
        return rc;
    }
    lg->motor_count = i32_of_bits(get_u32(&frame->data[0]));
    lg->joint_count = get_i16(&frame->data[4]);
    const int16_t i_raw = get_i16(&frame->data[6]);
    lg->current_a = i_raw == FJA_CAN_CURRENT_NA ? NAN : (float)i_raw * FJA_CAN_IDENT_CURRENT_LSB_A;
    return FJA_OK;
}

/* The 12-bit current field of STATE: as sat_field, to +-2047, NA -2048. */
static int32_t state_current_field(float i_a)
{
    const float r = i_a * (1.0f / FJA_CAN_STATE_CURRENT_LSB_A);
    if (fabsf(r) < (float)FJA_CAN_STATE_CURRENT_MAX) {
        return (int32_t)((r >= 0.0f) ? r + 0.5f : r - 0.5f);
    }
    if (!isfinite(i_a)) {
        return FJA_CAN_STATE_CURRENT_NA;
    }
    return r > 0.0f ? FJA_CAN_STATE_CURRENT_MAX : -FJA_CAN_STATE_CURRENT_MAX;
}

int fja_can_encode_state(uint8_t node, const fja_can_state_t *st, fja_hal_can_frame_t *frame)
{
    if (st == NULL || frame == NULL) {
        return FJA_ERR_NULL;
    }
    if (node == FJA_CAN_NODE_BROADCAST || node > FJA_CAN_NODE_MAX) {
        return FJA_ERR_CAN_NODE;
    }
    frame_start(frame, FJA_CAN_FN_STATE, node, 8u);
    put_i16(&frame->data[0],
            sat_field(st->angle_rad, 1.0f / FJA_CAN_STATE_ANGLE_LSB_RAD, INT16_MIN));
    put_i16(&frame->data[2],
            sat_field(st->velocity_rad_s, 1.0f / FJA_CAN_STATE_VELOCITY_LSB_RAD_S, INT16_MIN));
    put_i16(&frame->data[4], torque_field(st->tau_a_nm));
    /* bits 48..59 the current (two's complement, 12 bits), 60..63 the counter */
    const uint32_t cur = (uint32_t)state_current_field(st->current_a) & 0xFFFu;
    put_u16(&frame->data[6], (uint16_t)(cur | ((uint32_t)(st->counter & 0x0Fu) << 12)));
    return FJA_OK;
}

static float fixed_value(int16_t raw, float lsb)
{
    return raw == INT16_MIN ? NAN : (float)raw * lsb;
}

int fja_can_decode_state(const fja_hal_can_frame_t *frame, uint8_t *node, fja_can_state_t *st)
{
    if (frame == NULL || st == NULL) {
        return FJA_ERR_NULL;
    }
    const int rc = check_reply(frame, FJA_CAN_FN_STATE, 8u, node);
    if (rc != FJA_OK) {
        return rc;
    }
    st->angle_rad = fixed_value(get_i16(&frame->data[0]), FJA_CAN_STATE_ANGLE_LSB_RAD);
    st->velocity_rad_s = fixed_value(get_i16(&frame->data[2]), FJA_CAN_STATE_VELOCITY_LSB_RAD_S);
    st->tau_a_nm = torque_value(get_i16(&frame->data[4]));
    const uint16_t w = get_u16(&frame->data[6]);
    const int32_t cur = (w & 0x800u) != 0u ? (int32_t)(w & 0xFFFu) - 4096 : (int32_t)(w & 0xFFFu);
    st->current_a =
        cur == FJA_CAN_STATE_CURRENT_NA ? NAN : (float)cur * FJA_CAN_STATE_CURRENT_LSB_A;
    st->counter = (uint8_t)(w >> 12);
    return FJA_OK;
}

fja_can_reason_t fja_can_reason_of(int err)
{
    switch (err) {
#define FJA_CAN_REASON_X_(name, value, code) \
    case (code):                             \
        return FJA_CAN_REASON_##name;
        FJA_CAN_REASON_LIST(FJA_CAN_REASON_X_)
#undef FJA_CAN_REASON_X_
    default:
        return FJA_CAN_REASON_NONE;
    }
}

int fja_can_reason_err(int reason)
{
    switch (reason) {
#define FJA_CAN_REASON_X_(name, value, code) \
    case (value):                            \
        return (code);
        FJA_CAN_REASON_LIST(FJA_CAN_REASON_X_)
#undef FJA_CAN_REASON_X_
    default:
        return FJA_ERR_RANGE;
    }
}

int fja_can_encode_fault(uint8_t node, const fja_can_fault_t *ev, fja_hal_can_frame_t *frame)
{
    if (ev == NULL || frame == NULL) {
        return FJA_ERR_NULL;
    }
    if (node == FJA_CAN_NODE_BROADCAST || node > FJA_CAN_NODE_MAX) {
        return FJA_ERR_CAN_NODE;
    }
    frame_start(frame, FJA_CAN_FN_FAULT, node, 8u);
    frame->data[0] = ev->code;
    frame->data[1] = (uint8_t)(ev->tick & 0xFFu);
    frame->data[2] = (uint8_t)((ev->tick >> 8) & 0xFFu);
    frame->data[3] = (uint8_t)((ev->tick >> 16) & 0xFFu);
    put_f32(&frame->data[4], ev->value);
    return FJA_OK;
}

int fja_can_decode_fault(const fja_hal_can_frame_t *frame, uint8_t *node, fja_can_fault_t *ev)
{
    if (frame == NULL || ev == NULL) {
        return FJA_ERR_NULL;
    }
    const int rc = check_reply(frame, FJA_CAN_FN_FAULT, 8u, node);
    if (rc != FJA_OK) {
        return rc;
    }
    ev->code = frame->data[0];
    ev->tick = (uint32_t)frame->data[1] | ((uint32_t)frame->data[2] << 8) |
               ((uint32_t)frame->data[3] << 16);
    ev->value = f32_from_bits(get_u32(&frame->data[4]));
    return FJA_OK;
}

int fja_can_encode_param_value(uint8_t node, const fja_can_param_value_t *pv,
                               fja_hal_can_frame_t *frame)
{
    if (pv == NULL || frame == NULL) {
        return FJA_ERR_NULL;
    }
    if (node == FJA_CAN_NODE_BROADCAST || node > FJA_CAN_NODE_MAX) {
        return FJA_ERR_CAN_NODE;
    }
    frame_start(frame, FJA_CAN_FN_PARAM_VALUE, node, 8u);
    put_u16(frame->data, pv->index);
    frame->data[2] = pv->op;
    frame->data[3] = (uint8_t)pv->result;
    put_u32(&frame->data[4], pv->value);
    return FJA_OK;
}

int fja_can_decode_param_value(const fja_hal_can_frame_t *frame, uint8_t *node,
                               fja_can_param_value_t *pv)
{
    if (frame == NULL || pv == NULL) {
        return FJA_ERR_NULL;
    }
    const int rc = check_reply(frame, FJA_CAN_FN_PARAM_VALUE, 8u, node);
    if (rc != FJA_OK) {
        return rc;
    }
    pv->index = get_u16(frame->data);
    pv->op = frame->data[2];
    pv->result = (int8_t)frame->data[3];
    pv->value = get_u32(&frame->data[4]);
    return FJA_OK;
}
