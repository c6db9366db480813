// SPDX-License-Identifier: Apache-2.0
/*
 * fja_board_drive_cfg.h - the drive configuration linked into the CiA 402
 * board image: tools/canopen/eds2cfg.py's binary form
 * (fja_hal_cia402_cfg.h) of docs/cia402.eds, made at build time with the
 * options of FJA_BOARD_DRIVE_CFG_ARGS (firmware/board/stm32f405/
 * CMakeLists.txt), and read at boot with fja_hal_cia402_cfg_parse (its
 * CRC, mapping and ranges checked).
 */
#ifndef FJA_BOARD_DRIVE_CFG_H
#define FJA_BOARD_DRIVE_CFG_H

#include <stdint.h>

#include "fja_hal_cia402_cfg.h"

#ifdef __cplusplus
extern "C" {
#endif

extern const uint8_t fja_board_drive_cfg[FJA_HAL_CIA402_CFG_FILE_SIZE];

#ifdef __cplusplus
}
#endif

#endif /* FJA_BOARD_DRIVE_CFG_H */
