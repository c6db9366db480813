// SPDX-License-Identifier: Apache-2.0
/*
 * fja_flash_model.h - a host model of a page flash behind fja_hal_flash.h,
 * with power cuts.
 *
 * The caller provides the memory (page_count * page_size bytes; no
 * allocation).  Erase sets a page to 0xFF byte by byte, in address order;
 * program ANDs the new bytes into the old ones, in address order, and
 * refuses a misaligned range.  Every byte erased or programmed costs one
 * unit of the power budget: when it runs out the power is cut there, the
 * byte being written is torn (an erase leaves it as it was, a program
 * clears only the new zero bits of its low nibble), the call returns
 * FJA_ERR_HAL_IO and every later erase or program fails until
 * fja_flash_model_power_on.  Reads work while the power is off (the test
 * reads what a reboot would find).  A budget of FJA_FLASH_MODEL_NO_CUT
 * never cuts.
 */
#ifndef FJA_FLASH_MODEL_H
#define FJA_FLASH_MODEL_H

#include <stdbool.h>
#include <stdint.h>

#include "fja_hal_flash.h"

#ifdef __cplusplus
extern "C" {
#endif

#define FJA_FLASH_MODEL_NO_CUT UINT64_MAX

typedef struct {
    uint8_t *mem;
    fja_hal_flash_geometry_t geo;
    uint64_t budget; /**< bytes of work left before the cut */
    bool off;        /**< the power was cut */
    uint32_t erases;
    uint32_t programmed_bytes;
} fja_flash_model_t;

/**
 * Bind mem (page_count * page_size bytes, erased to 0xFF here); 0 or FJA_ERR_HAL_ARG.
 * @retval FJA_OK bound, no cut
 * @retval FJA_ERR_HAL_ARG m or mem NULL, no pages, a word size not 1, 2, 4 or 8, or a page size not
 * a multiple of it
 */
int fja_flash_model_init(fja_flash_model_t *m, uint8_t *mem, uint32_t page_size,
                         uint32_t page_count, uint32_t word_size);

/** Power on (a reboot) with a new budget. */
void fja_flash_model_power_on(fja_flash_model_t *m, uint64_t budget);

/** The part, bound to m. */
fja_hal_flash_t fja_flash_model_part(fja_flash_model_t *m);

#ifdef __cplusplus
}
#endif

#endif /* FJA_FLASH_MODEL_H */
