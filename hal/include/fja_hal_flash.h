// SPDX-License-Identifier: Apache-2.0
/*
 * fja_hal_flash.h - HAL part: non-volatile storage in erasable pages.
 *
 * What the parameter store (firmware/app/fja_params.h) needs of a flash:
 * pages that erase to 0xFF as a whole, and words that program by clearing
 * bits (a programmed bit returns to 1 only by an erase).  On the STM32F405
 * a page is a flash sector; on the host it is the flash model of
 * hal/fake/fja_flash_model.h, which can cut the power at any byte.
 *
 * Shape: as every HAL part, a const table of functions (may live in flash)
 * and the backend's context, bound in fja_hal_flash_t.  Thread context
 * only: an erase takes milliseconds to seconds and must never run in the
 * control interrupt.  Return codes are fja_err_t.  No allocation.
 */
#ifndef FJA_HAL_FLASH_H
#define FJA_HAL_FLASH_H

#include <stdint.h>

#include "fja_err.h"

#ifdef __cplusplus
extern "C" {
#endif

/** The pages this part offers (page numbers 0 .. page_count - 1). */
typedef struct {
    uint32_t page_size;  /**< bytes per page, a multiple of word_size */
    uint32_t page_count; /**< pages offered to the store (e.g. 2: A and B) */
    uint32_t word_size;  /**< program unit in bytes: 1, 2, 4 or 8 */
} fja_hal_flash_geometry_t;

typedef struct {
    /**
     * The geometry.
     * @retval FJA_OK always
     */
    int (*geometry)(void *ctx, fja_hal_flash_geometry_t *geometry);
    /**
     * Read len bytes at offset of page.
     * @retval FJA_OK read
     * @retval FJA_ERR_HAL_ARG past the page end, or a NULL buffer
     */
    int (*read)(void *ctx, uint32_t page, uint32_t offset, void *buf, uint32_t len);
    /**
     * Erase a page to 0xFF.
     * @retval FJA_OK erased
     * @retval FJA_ERR_HAL_ARG no such page
     * @retval FJA_ERR_HAL_IO it did not complete
     */
    int (*erase)(void *ctx, uint32_t page);
    /**
     * Program len bytes at offset (both multiples of word_size); each bit
     * becomes old AND new.  FJA_ERR_HAL_ARG for a misaligned or out-of-page
     * range, FJA_ERR_HAL_IO when it did not complete (a part of the range
     * may be programmed, a word partly).
     * @retval FJA_OK programmed
     * @retval FJA_ERR_HAL_ARG misaligned or out-of-page range
     * @retval FJA_ERR_HAL_IO it did not complete
     */
    int (*program)(void *ctx, uint32_t page, uint32_t offset, const void *data, uint32_t len);
} fja_hal_flash_api_t;

/** A bound flash part. */
typedef struct {
    const fja_hal_flash_api_t *api;
    void *ctx;
} fja_hal_flash_t;

#ifdef __cplusplus
}
#endif

#endif /* FJA_HAL_FLASH_H */
