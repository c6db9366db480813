// SPDX-License-Identifier: Apache-2.0
/*
 * vd402_od.h - the object dictionary of the virtual CiA 402 drive (vd402.h):
 * one constant table of entries, each naming where its value lives in the
 * vd402_t, and the checked read and write every path (SDO, PDO) goes through.
 *
 * Writes are refused with CiA 301 abort codes (fja_co_sdo.h):
 *   object not in the table            FJA_CO_SDO_ABORT_NO_OBJECT
 *   subindex not in the table          FJA_CO_SDO_ABORT_NO_SUBINDEX
 *   ro or const                         FJA_CO_SDO_ABORT_READ_ONLY
 *   a value the object does not accept  FJA_CO_SDO_ABORT_VALUE_RANGE
 *   a mapping entry of another object, of another length, or not mappable
 *                                       FJA_CO_SDO_ABORT_NOT_MAPPABLE
 *   a mapping of more than 64 bits      FJA_CO_SDO_ABORT_MAP_LENGTH
 *   a mapping or mapping entry written outside pre-operational, while the
 *   PDO is valid, or (entries) while sub 0 is not 0
 *                                       FJA_CO_SDO_ABORT_DEVICE_STATE
 * Reads of a wo entry (0x2001) are refused with FJA_CO_SDO_ABORT_WRITE_ONLY.
 */
#ifndef VD402_OD_H
#define VD402_OD_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "vd402.h"

#ifdef __cplusplus
extern "C" {
#endif

/** CiA 301 data types (the EDS DataType codes). */
#define VD402_T_I8     0x0002u
#define VD402_T_I16    0x0003u
#define VD402_T_I32    0x0004u
#define VD402_T_U8     0x0005u
#define VD402_T_U16    0x0006u
#define VD402_T_U32    0x0007u
#define VD402_T_STRING 0x0009u

/** Access types (the EDS AccessType). */
typedef enum {
    VD402_RO = 0, /**< read only, the device changes it */
    VD402_CONST,  /**< read only, never changes */
    VD402_RW,
    VD402_RWW, /**< read-write, written by RPDO (mappable to an RPDO) */
    VD402_WO
} vd402_access_t;

/** Object types (the EDS ObjectType). */
#define VD402_OBJ_VAR    0x7u
#define VD402_OBJ_ARRAY  0x8u
#define VD402_OBJ_RECORD 0x9u

/** Entry flags. */
#define VD402_F_PDO  0x01u /**< PDO mapping allowed (TPDO for ro, RPDO for rww) */
#define VD402_F_LIVE 0x02u /**< a process value: no default in the EDS */

/** One entry of the object dictionary. */
typedef struct {
    uint16_t index;
    uint8_t sub;
    uint8_t object_type; /**< of the object it belongs to */
    uint16_t type;       /**< VD402_T_* */
    uint8_t access;      /**< vd402_access_t */
    uint8_t flags;       /**< VD402_F_* */
    uint16_t offset;     /**< where the value lives in vd402_t */
    const char *name;
} vd402_entry_t;

/** The table, in index then subindex order, and its length. */
extern const vd402_entry_t vd402_od[];
extern const size_t vd402_od_len;

/** Find an entry; *abort gets NO_OBJECT or NO_SUBINDEX when there is none. */
const vd402_entry_t *vd402_od_find(uint16_t index, uint8_t sub, uint32_t *abort);

/** Size of an entry's value in bytes (a string: its present length). */
uint32_t vd402_od_size(const vd402_t *d, const vd402_entry_t *e);

/** Size of an entry's type in bits (0 for a string). */
uint32_t vd402_od_bits(const vd402_entry_t *e);

/**
 * Read an entry into buf (little-endian; a string without terminator).
 * @return 0 or an abort code; *len the bytes written (cap >= VD402_STRING_MAX)
 */
uint32_t vd402_od_read(const vd402_t *d, const vd402_entry_t *e, uint8_t *buf, uint32_t *len);

/**
 * Write len bytes to an entry through every check of the header comment
 * (from_pdo: an RPDO writes it, so access and state checks are skipped
 * but the value checks are not).  Side effects (the state machine on a
 * controlword, the heartbeat period) happen here.
 * @return 0 or an abort code (the value is then unchanged)
 */
uint32_t vd402_od_write(vd402_t *d, const vd402_entry_t *e, const uint8_t *buf, uint32_t len,
                        bool from_pdo, vd402_out_t *out);

/** The value of a numeric entry as 32 bits (sign-extended). */
uint32_t vd402_od_get(const vd402_t *d, const vd402_entry_t *e);

/** Restore the defaults: the communication objects (0x1000..0x1FFF), and with
 *  profile also 0x2000..0x6FFF. */
void vd402_od_defaults(vd402_t *d, bool profile);

/* Inside the core (vd402.c), for the write side effects. */
void vd402__controlword(vd402_t *d, vd402_out_t *out);
void vd402__heartbeat(vd402_t *d);
void vd402__inject(vd402_t *d, vd402_out_t *out);
void vd402__emit(vd402_out_t *out, const fja_co_frame_t *f);
/* The SDO server (vd402_sdo.c): one request on 0x600 + n, its answer into out. */
void vd402__sdo(vd402_t *d, const fja_co_frame_t *rx, vd402_out_t *out);

#ifdef __cplusplus
}
#endif

#endif /* VD402_OD_H */
