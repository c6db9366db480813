// SPDX-License-Identifier: Apache-2.0
/*
 * file_flash.h - a HAL flash part (fja_hal_flash.h) backed by a file, for
 * fja_node's parameter store (--params FILE).
 *
 * The file is page_count pages of page_size bytes and behaves as the
 * flash does: erase writes 0xFF over a page; program ANDs the new bytes
 * into the old ones (a bit returns to 1 only by an erase), offset and
 * length multiples of the 4-byte word.  Every erase and program is
 * followed by fsync, so a save that returned has reached the disk; a
 * process killed mid-save leaves a torn record, which the store's CRC
 * refuses (firmware/app/fja_params.h: the old copy stands).  A missing
 * file is created erased; a file of another size is refused (it is not
 * this layout).  Linux (POSIX) only; errors are FJA_ERR_HAL_IO with the
 * reason in last_error.
 */
#ifndef FILE_FLASH_H
#define FILE_FLASH_H

#include <stdint.h>

#include "fja_hal_flash.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    int fd;
    fja_hal_flash_geometry_t geo;
    char last_error[160];
} file_flash_t;

/**
 * Open (or create, erased) path as page_count pages of page_size bytes.
 * Returns 0, FJA_ERR_HAL_ARG (geometry), or FJA_ERR_HAL_IO (open, size,
 * write; f->last_error says which).
 * @retval FJA_OK open, its size the geometry's
 * @retval FJA_ERR_HAL_ARG f or path NULL, or a geometry the file cannot hold (page size 0 or not
 * whole words, no pages)
 * @retval FJA_ERR_HAL_IO open, fstat, the erase or fsync failed, or the file has another size
 */
int file_flash_open(file_flash_t *f, const char *path, uint32_t page_size, uint32_t page_count);

/** Close the file. */
void file_flash_close(file_flash_t *f);

/** The part, bound to f. */
fja_hal_flash_t file_flash_part(file_flash_t *f);

#ifdef __cplusplus
}
#endif

#endif /* FILE_FLASH_H */
