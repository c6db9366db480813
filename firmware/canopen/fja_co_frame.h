// SPDX-License-Identifier: Apache-2.0
/*
 * fja_co_frame.h - the CAN frame the CANopen master reads and writes, and the
 * little-endian field helpers every part uses.
 *
 * The master never touches a CAN controller: the caller moves frames between
 * its CAN port and the parts (fja_co_nmt.h, fja_co_sdo.h, fja_co_sync.h,
 * fja_co_hb.h, fja_co_emcy.h).  CANopen (CiA 301) uses 11-bit identifiers
 * only and the struct has no extended flag: the caller drops extended frames
 * before they reach a part.  Remote (RTR) frames are ignored by every part.
 * The fields mirror the HAL's fja_hal_can_frame_t (without its extended
 * flag), so a caller copies id, rtr, dlc and data across.
 *
 * The parts of the master include no OS, HAL or application header, allocate
 * nothing and use no floating point.
 */
#ifndef FJA_CO_FRAME_H
#define FJA_CO_FRAME_H

#include <stdbool.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/** A classical CAN frame with an 11-bit identifier. */
typedef struct {
    uint32_t id;     /**< identifier, 0..0x7FF */
    bool rtr;        /**< remote transmission request (CANopen parts ignore these) */
    uint8_t dlc;     /**< data length code, 0..8 */
    uint8_t data[8]; /**< payload; bytes at dlc and above are zero in frames a part writes */
} fja_co_frame_t;

/** Largest node id of CiA 301 (1..127; 0 addresses every node in NMT). */
#define FJA_CO_NODE_ID_MAX 127u

static inline uint16_t fja_co_get_u16(const uint8_t *p)
{
    return (uint16_t)((unsigned)p[0] | ((unsigned)p[1] << 8));
}

static inline uint32_t fja_co_get_u32(const uint8_t *p)
{
    return (uint32_t)p[0] | ((uint32_t)p[1] << 8) | ((uint32_t)p[2] << 16) | ((uint32_t)p[3] << 24);
}

static inline void fja_co_put_u16(uint8_t *p, uint16_t v)
{
    p[0] = (uint8_t)(v & 0xFFu);
    p[1] = (uint8_t)(v >> 8);
}

static inline void fja_co_put_u32(uint8_t *p, uint32_t v)
{
    p[0] = (uint8_t)(v & 0xFFu);
    p[1] = (uint8_t)((v >> 8) & 0xFFu);
    p[2] = (uint8_t)((v >> 16) & 0xFFu);
    p[3] = (uint8_t)(v >> 24);
}

/** Clear a frame and give it an identifier and a length (data all zero). */
static inline void fja_co_frame_clear(fja_co_frame_t *f, uint32_t id, uint8_t dlc)
{
    f->id = id;
    f->rtr = false;
    f->dlc = dlc;
    for (unsigned i = 0; i < 8u; ++i) {
        f->data[i] = 0u;
    }
}

#ifdef __cplusplus
}
#endif

#endif /* FJA_CO_FRAME_H */
