// SPDX-License-Identifier: Apache-2.0
/*
 * fja_pil402_link.h - the processor-in-the-loop link of the CiA 402 image:
 * the board's CAN bus carried over a serial line (QEMU chardev to a Unix
 * socket), one exchange per control tick, lock-step.
 *
 * On this link the firmware reads no encoder: hal/cia402 runs on the MCU,
 * and the host (tools/pil/fja_pil402.c) runs the virtual drive and the
 * plant.  What the link carries are CAN frames, in the order the bus would
 * carry them: down, every frame the board's controller would have received
 * since the last exchange (commands in 29-bit frames, the drive's CANopen
 * frames in 11-bit ones); up, every 11-bit frame the firmware sent (SYNC,
 * RPDO, NMT, SDO requests; its 29-bit frames, telemetry for a host, are
 * only counted).
 *
 * DOWN (host -> firmware), little-endian:
 *   [0] 0xA6  [1] kind: 0 TICK (run one control tick), 1 RESET
 *   (re-initialise the application and the drive part and begin the
 *   drive's start-up; no tick), 2 SETUP (a start-up exchange: the frames
 *   are taken and the part advanced by 0 ms; no tick)
 *   [2] n frames (0..FJA_PIL402_MAX_FRAMES), then n x FJA_PIL402_FRAME_LEN
 *   bytes: id u32 (bit 31: extended, 29-bit; bits 30..29 zero), dlc u8,
 *   8 data bytes; then CRC-8.
 * UP (firmware -> host), one per DOWN, and one (ticks 0) when the firmware
 * is ready, before any DOWN:
 *   [0] 0x5B  [1] flags: bit 0 fault output, bit 1 board overrun fault,
 *   bit 2 the current write was refused, bit 3 a frame to send up was
 *   dropped (more than FJA_PIL402_MAX_FRAMES)
 *   [2] the part's phase (fja_hal_cia402_phase_t)  [3] its fault cause
 *   (fja_hal_cia402_fault_cause_t)  [4..7] controller status u32
 *   [8..11] controller fault u32  [12..15] instructions of the tick
 *   [16..19] ticks since reset u32  [20..23] current float32 bits
 *   [24] n frames, then n frames as in DOWN; then CRC-8.
 * CRC-8: fja_pil_crc8 (polynomial 0x07, initial 0) over every byte before it.
 *
 * The codec is shared by both ends (pure C, no allocation).
 */
#ifndef FJA_PIL402_LINK_H
#define FJA_PIL402_LINK_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "fja_hal_can.h"

#ifdef __cplusplus
extern "C" {
#endif

#define FJA_PIL402_SYNC_DOWN  0xA6u
#define FJA_PIL402_SYNC_UP    0x5Bu
#define FJA_PIL402_MAX_FRAMES 16u
#define FJA_PIL402_FRAME_LEN  13u
#define FJA_PIL402_DOWN_HEAD  3u
#define FJA_PIL402_UP_HEAD    25u
#define FJA_PIL402_MAX_LEN    (FJA_PIL402_UP_HEAD + FJA_PIL402_MAX_FRAMES * FJA_PIL402_FRAME_LEN + 1u)

typedef enum { FJA_PIL402_TICK = 0, FJA_PIL402_RESET = 1, FJA_PIL402_SETUP = 2 } fja_pil402_kind_t;

#define FJA_PIL402_UP_FAULT_OUTPUT  0x01u
#define FJA_PIL402_UP_OVERRUN_FAULT 0x02u
#define FJA_PIL402_UP_CURRENT_BAD   0x04u
#define FJA_PIL402_UP_DROPPED       0x08u

typedef struct {
    uint8_t kind; /* fja_pil402_kind_t */
    uint8_t n;
    fja_hal_can_frame_t frame[FJA_PIL402_MAX_FRAMES]; /* data frames only */
} fja_pil402_down_t;

typedef struct {
    uint8_t flags; /* FJA_PIL402_UP_* */
    uint8_t phase;
    uint8_t fault_cause;
    uint32_t status;
    uint32_t fault;
    uint32_t tick_instr;
    uint32_t ticks;
    float current_a;
    uint8_t n;
    fja_hal_can_frame_t frame[FJA_PIL402_MAX_FRAMES];
} fja_pil402_up_t;

/** Encode; the length, or 0 when the frame cannot be encoded (kind, count, a remote or
 *  malformed CAN frame). */
size_t fja_pil402_encode_down(const fja_pil402_down_t *d, uint8_t out[FJA_PIL402_MAX_LEN]);
size_t fja_pil402_encode_up(const fja_pil402_up_t *u, uint8_t out[FJA_PIL402_MAX_LEN]);

/** Byte-wise receiver of either direction: sync byte, length from the count, CRC. */
typedef struct {
    uint8_t sync;
    uint8_t buf[FJA_PIL402_MAX_LEN];
    size_t len;
    size_t need;         /* the frame's length once its count byte is in; 0 before */
    uint32_t crc_errors; /* frames dropped for a bad CRC or count */
} fja_pil402_rx_t;

void fja_pil402_rx_init(fja_pil402_rx_t *rx, uint8_t sync);

/** Feed one byte; true when buf[0..need) now holds a complete, checked frame. */
bool fja_pil402_rx_feed(fja_pil402_rx_t *rx, uint8_t byte);

/** Decode a complete frame from fja_pil402_rx_feed; false on a malformed one. */
bool fja_pil402_decode_down(const uint8_t *p, size_t n, fja_pil402_down_t *d);
bool fja_pil402_decode_up(const uint8_t *p, size_t n, fja_pil402_up_t *u);

#ifdef __cplusplus
}
#endif

#endif /* FJA_PIL402_LINK_H */
