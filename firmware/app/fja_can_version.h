// SPDX-License-Identifier: Apache-2.0
/*
 * fja_can_version.h - the version query of the command protocol (29-bit
 * identifiers: FJA_CAN_CMD_PREFIX plus the low 11 bits below).
 *
 *  function  id (low 11)    dir    DLC  payload
 *  --------  ------------  -----  ---  ------------------------------------
 *  0x0B      0x2C0 + node  host>  0    GET_VERSION  (node 0: every node)
 *  0x13      0x4C0 + node  >host  4    VERSION      [0] major [1] minor [2] patch
 *                                                   [3] drive-link version, 0 while
 *                                                       no drive has started the link
 *
 * Answered by the program that serves a joint (fja_node); the firmware
 * application (fja_app) treats GET_VERSION as another device's frame and
 * stays silent.  Pure functions, as fja_can_proto.h.
 */
#ifndef FJA_CAN_VERSION_H
#define FJA_CAN_VERSION_H

#include <stdbool.h>
#include <stdint.h>

#include "fja_hal_can.h"

#ifdef __cplusplus
extern "C" {
#endif

enum { FJA_CAN_FN_GET_VERSION = 0x0B, FJA_CAN_FN_VERSION = 0x13 };

/** VERSION byte 3 while no drive has started the link (no START and no ENC seen). */
#define FJA_CAN_VERSION_NO_LINK 0u

typedef struct {
    uint8_t major, minor, patch;
    uint8_t link_version; /**< the drive link's version (fja_dl_version_reported), or
                               FJA_CAN_VERSION_NO_LINK */
} fja_can_version_t;

/** Whether frame is a GET_VERSION for node (its own id or broadcast). */
bool fja_can_is_get_version(const fja_hal_can_frame_t *frame, uint8_t node);

/**
 * GET_VERSION to node (0..63); 0 or FJA_ERR_CAN_NODE / NULL.
 * @retval FJA_OK encoded
 * @retval FJA_ERR_NULL frame is NULL
 * @retval FJA_ERR_CAN_NODE node > 63
 */
int fja_can_encode_get_version(uint8_t node, fja_hal_can_frame_t *frame);

/**
 * VERSION from node (1..63); 0 or FJA_ERR_CAN_NODE / NULL.
 * @retval FJA_OK encoded
 * @retval FJA_ERR_NULL v or frame is NULL
 * @retval FJA_ERR_CAN_NODE node 0 or > 63
 */
int fja_can_encode_version(uint8_t node, const fja_can_version_t *v, fja_hal_can_frame_t *frame);

/**
 * Decode a VERSION (any node); 0, or FJA_ERR_NULL / EXTENDED / RTR / FUNCTION / DLC.
 * @retval FJA_OK decoded (node may be NULL)
 * @retval FJA_ERR_NULL frame or v is NULL
 * @retval FJA_ERR_CAN_EXTENDED not an identifier of this protocol
 * @retval FJA_ERR_CAN_RTR a remote request
 * @retval FJA_ERR_CAN_FUNCTION not a VERSION
 * @retval FJA_ERR_CAN_DLC DLC not 4
 */
int fja_can_decode_version(const fja_hal_can_frame_t *frame, uint8_t *node, fja_can_version_t *v);

#ifdef __cplusplus
}
#endif

#endif /* FJA_CAN_VERSION_H */
