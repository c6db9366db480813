// SPDX-License-Identifier: Apache-2.0
/*
 * fja_drive_link.h - the drive link: the frames between a controller and a
 * dual-encoder drive (classical CAN, 29-bit ids, beside fja_can_proto.h).
 *
 * The drive is the time master.  Each tick it latches both encoders and
 * sends them in one ENC frame with a sequence number; the controller runs
 * its step on that reading and answers with one CUR frame carrying the
 * current for that sequence number.  The drive applies a CUR as soon as it
 * arrives, or, when it has declared a delay of D ticks (START frame), at
 * the tick D after the one it answers, and reports in each ENC how old the
 * reading was that the CUR it applied last answered (below).  Its own
 * watchdog: no valid CUR for
 * watchdog_ticks consecutive ticks means zero current and a latched
 * WATCHDOG fault, reported in every later ENC frame; the drive clears it
 * only on a valid CUR whose ENABLE bit is clear (the controller has seen
 * the fault and holds its own output off), so it never resumes on its own.
 *
 * Identifiers are extended (29-bit) and use the command protocol's scheme
 * for their low 11 bits, function << 6 | node, with three of its
 * unassigned function codes, under the drive link's own prefix:
 *
 *     id = FJA_DL_PREFIX | function << 6 | node     FJA_DL_PREFIX = 0x16000000
 *
 * The base identifier (bits 28..18) 0x580 is the command protocol's, bits
 * 17..11 are 0000000 where the command protocol has 0000001, so a drive-link
 * frame wins arbitration over every command-protocol frame, and loses to the
 * CANopen PDOs and SYNC (identifier plan: docs/can-protocol.md).  A drive's
 * node id is the node id of the joint it serves (1..63): joint 3's drive
 * sends ENC on 0x16000183 and listens for CUR on 0x160001C3.  All fields
 * little-endian.
 *
 *  function  id (low 11)   dir      DLC  payload
 *  --------  ------------  -------  ---  ----------------------------------------
 *  0x06      0x180 + node  drive>   8    ENC    [0..3] motor counter raw, uint32
 *                                                [4..5] joint encoder raw, uint16
 *                                                [6] sequence number, uint8 (wraps)
 *                                                [7] flags: bit 0 motor valid,
 *                                                    bit 1 joint valid, bit 2 WATCHDOG
 *                                                    fault latched (current is zero),
 *                                                    bits 3..7 APPLIED (below)
 *  0x07      0x1C0 + node  >drive   5    CUR    [0..3] current, float32, A (motor side)
 *                                                [4] bits 0..6: sequence number of the
 *                                                    ENC answered, mod 128; bit 7
 *                                                    ENABLE (power stage on; clear =
 *                                                    the controller's fault output)
 *  0x0A      0x280 + node  drive>   6    START  [0] link version (2; 1 accepted)
 *                                                [1] watchdog_ticks, 1..255
 *                                                [2] declared delay D, ticks, 0..100
 *                                                [3] flags: bit 0 LOCKSTEP (the drive
 *                                                    waits for each CUR), bits 1..7 zero
 *                                                [4..5] tick period, uint16, us,
 *                                                    100..60000 (1000: 1 kHz)
 *
 * APPLIED (version 2): what the drive applied between the previous latch
 * n - 1 and this latch n.  A = bits 3..7 of byte 7:
 *
 *     A = 0       no CUR was applied in that interval (none arrived, the
 *                 watchdog holds zero, or the CUR applied answered an ENC
 *                 more than FJA_DL_AGE_MAX ticks before latch n - 1)
 *     A = 1..31   the last CUR applied in it answered the ENC of latch
 *                 n - A: it took effect A - 1 ticks after the latch it
 *                 answered, its transport delay in ticks (0..30)
 *
 * A drive that applies each CUR at the tick D after the ENC it answers
 * reports A = D + 1 on every tick that a CUR reached it in time, whatever
 * it declared in START: the controller compares it with the delay its
 * design declares (fja_hal_sense.h, delay).  A version-1 drive sends
 * bits 3..7 zero, which reads as "none applied": its delay is not known.
 *
 * START is sent once when the drive starts (and again whenever it restarts
 * its tick count): the controller starts that joint afresh (its encoders
 * are unwrapped from the next reading, the application is re-initialised:
 * mode DISABLED).  The first ENC after START carries sequence number 1.
 * The tick period is the drive's wall-clock period: the controller's
 * missing-frame deadline counts in it.  A real drive declares 1000 us (the
 * controller's design period); a virtual drive slowed down for an emulator
 * declares its slower period (its plant still advances 1 ms per tick).
 *
 * Bus load (docs/can-protocol.md): ENC 160 bits and CUR 130 bits worst
 * case, so one joint's drive link takes 29 % of a 1 Mbit/s bus at 1 kHz.
 *
 * Validity.  A frame with the right id but another DLC, an RTR, a non-zero
 * reserved bit, a non-finite current, or (START) a version, watchdog or
 * delay out of range does not decode; the receiver ignores it and counts
 * it.  The drive link never answers with an ERROR frame: its frames are
 * not commands of the command protocol, and a command-protocol node stays
 * silent on them (fja_can_proto.h).  A CUR whose sequence number is not
 * that of the drive's latest ENC (compared mod 128) is late (the controller overran): the
 * drive ignores it and counts it.
 *
 * The joint field carries encoders of up to 16 bits (modulus <= 65536);
 * the motor field a 32-bit free-running counter.
 *
 * Everything here is a pure function of its arguments (no state, no HAL
 * calls), bounded and safe in interrupt context, on the MCU and the host.
 */
#ifndef FJA_DRIVE_LINK_H
#define FJA_DRIVE_LINK_H

#include <stdbool.h>
#include <stdint.h>

#include "fja_hal_can.h"

#ifdef __cplusplus
extern "C" {
#endif

/** The prefix of every drive-link identifier (bits 28..11). */
#define FJA_DL_PREFIX 0x16000000u
/** The bits of a 29-bit identifier that hold the prefix. */
#define FJA_DL_PREFIX_MASK 0x1FFFF800u

/** Function codes (bits 10..6 of the identifier). */
enum { FJA_DL_FN_ENC = 0x06, FJA_DL_FN_CUR = 0x07, FJA_DL_FN_START = 0x0A };

#define FJA_DL_ENC_DLC   8u
#define FJA_DL_CUR_DLC   5u
#define FJA_DL_START_DLC 6u

/** The link version this code sends in START; decoding also accepts version 1
 * (whose ENC frames report no APPLIED field: the delay is then not known). */
#define FJA_DL_VERSION     2u
#define FJA_DL_VERSION_MIN 1u

/** The drive-link version a node reports (VERSION byte 3): FJA_DL_VERSION once
 * a drive has started the link (a START or an ENC seen), else 0, "no link". */
static inline uint8_t fja_dl_version_reported(bool link_started)
{
    return link_started ? (uint8_t)FJA_DL_VERSION : 0u;
}
#define FJA_DL_MAX_DELAY         100u /**< largest declared delay, ticks */
#define FJA_DL_MIN_TICK_US       100u
#define FJA_DL_MAX_TICK_US       60000u
#define FJA_DL_ENC_MOTOR_OK      0x01u
#define FJA_DL_ENC_JOINT_OK      0x02u
#define FJA_DL_ENC_WATCHDOG      0x04u
#define FJA_DL_ENC_APPLIED_SHIFT 3u
#define FJA_DL_ENC_APPLIED_MASK  0xF8u /**< bits 3..7: A, the APPLIED field */
#define FJA_DL_AGE_MAX           30u   /**< the largest delay A can report, ticks */
#define FJA_DL_CUR_ENABLE        0x80u
#define FJA_DL_CUR_SEQ_MASK      0x7Fu
#define FJA_DL_START_LOCKSTEP    0x01u

/*
 * Return codes (fja_err.h): FJA_OK, FJA_ERR_NULL (a NULL pointer argument),
 * FJA_ERR_DL_NOT_LINK (not a drive-link frame of this kind: a standard frame,
 * another prefix, another function), FJA_ERR_CAN_NODE (another node on decode, a node outside
 * 1..63 on encode), FJA_ERR_DL_FORMAT (RTR, wrong DLC, or a reserved bit
 * set), FJA_ERR_NONFINITE (CUR: the current is NaN or infinite),
 * FJA_ERR_RANGE (START: version, watchdog, delay or tick out of range;
 * encode: a field that does not fit, an ENC age above FJA_DL_AGE_MAX).
 */

/** ENC: both encoders as the drive latched them. */
typedef struct {
    uint32_t motor_raw;
    uint16_t joint_raw;
    uint8_t seq;
    bool motor_valid;
    bool joint_valid;
    bool watchdog_fault; /**< the drive's watchdog fault is latched: its current is zero */
    bool applied;        /**< APPLIED: a CUR was applied since the previous latch (A > 0) */
    uint8_t age_ticks;   /**< then its delay: ticks from the latch it answered to the
                              previous latch, 0..FJA_DL_AGE_MAX (A - 1); else 0 */
} fja_dl_enc_t;

/** CUR: the controller's answer to one ENC. */
typedef struct {
    float current_a;
    uint8_t seq; /**< sequence number of the ENC answered (sent and decoded mod 128) */
    bool enable; /**< false: the controller's fault output is active */
} fja_dl_cur_t;

/** START: the drive (re)starts its tick count. */
typedef struct {
    uint8_t version;        /**< decode: the link version, 1..2; encode sends FJA_DL_VERSION */
    uint8_t watchdog_ticks; /**< 1..255 */
    uint8_t delay_ticks;    /**< 0..FJA_DL_MAX_DELAY */
    bool lockstep;
    uint16_t tick_us; /**< FJA_DL_MIN_TICK_US..FJA_DL_MAX_TICK_US */
} fja_dl_start_t;

/** Which drive-link frame a frame is, and from/to which node: FJA_DL_FN_* or 0 (none). */
uint8_t fja_dl_kind(const fja_hal_can_frame_t *frame, uint8_t *node);

/**
 * ENC for node (1..63).
 * @retval FJA_OK encoded
 * @retval FJA_ERR_NULL enc or frame is NULL
 * @retval FJA_ERR_CAN_NODE node 0 or > 63
 * @retval FJA_ERR_RANGE applied with age_ticks > FJA_DL_AGE_MAX
 */
int fja_dl_encode_enc(uint8_t node, const fja_dl_enc_t *enc, fja_hal_can_frame_t *frame);

/**
 * CUR for node (1..63).
 * @retval FJA_OK encoded
 * @retval FJA_ERR_NULL cur or frame is NULL
 * @retval FJA_ERR_CAN_NODE node 0 or > 63
 * @retval FJA_ERR_NONFINITE current_a is NaN or infinite
 */
int fja_dl_encode_cur(uint8_t node, const fja_dl_cur_t *cur, fja_hal_can_frame_t *frame);

/**
 * START for node (1..63), with this side's FJA_DL_VERSION.
 * @retval FJA_OK encoded
 * @retval FJA_ERR_NULL st or frame is NULL
 * @retval FJA_ERR_CAN_NODE node 0 or > 63
 * @retval FJA_ERR_RANGE watchdog_ticks, delay_ticks or tick_us out of range
 */
int fja_dl_encode_start(uint8_t node, const fja_dl_start_t *st, fja_hal_can_frame_t *frame);

/*
 * Decoders for node (1..63).  Checks in this order: NULL, 11-bit id and the
 * function (NOT_LINK), node (NODE), RTR / DLC / reserved bits (FORMAT),
 * then the values (NONFINITE, RANGE).  0 and *out filled, or a negative
 * fja_err_t with *out untouched.
 */

/**
 * Decode an ENC for node (every bit of its payload has a meaning).
 * @retval FJA_OK *enc filled
 * @retval FJA_ERR_NULL frame or enc is NULL
 * @retval FJA_ERR_DL_NOT_LINK not an ENC of the drive link
 * @retval FJA_ERR_CAN_NODE node 0 or > 63, or the frame is another node's
 * @retval FJA_ERR_DL_FORMAT RTR or wrong DLC
 */
int fja_dl_decode_enc(const fja_hal_can_frame_t *frame, uint8_t node, fja_dl_enc_t *enc);

/**
 * Decode a CUR for node.
 * @retval FJA_OK *cur filled
 * @retval FJA_ERR_NULL frame or cur is NULL
 * @retval FJA_ERR_DL_NOT_LINK not a CUR of the drive link
 * @retval FJA_ERR_CAN_NODE node 0 or > 63, or the frame is another node's
 * @retval FJA_ERR_DL_FORMAT RTR or wrong DLC
 * @retval FJA_ERR_NONFINITE the current is NaN or infinite
 */
int fja_dl_decode_cur(const fja_hal_can_frame_t *frame, uint8_t node, fja_dl_cur_t *cur);

/**
 * Decode a START for node.
 * @retval FJA_OK *st filled
 * @retval FJA_ERR_NULL frame or st is NULL
 * @retval FJA_ERR_DL_NOT_LINK not a START of the drive link
 * @retval FJA_ERR_CAN_NODE node 0 or > 63, or the frame is another node's
 * @retval FJA_ERR_DL_FORMAT RTR, wrong DLC or a reserved flag bit set
 * @retval FJA_ERR_RANGE a version this side does not speak, or a value out of range
 */
int fja_dl_decode_start(const fja_hal_can_frame_t *frame, uint8_t node, fja_dl_start_t *st);

/** Short name of a fja_err_t, "unknown" for other values. */
const char *fja_dl_err_name(int err);

#ifdef __cplusplus
}
#endif

#endif /* FJA_DRIVE_LINK_H */
