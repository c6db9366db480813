// SPDX-License-Identifier: Apache-2.0
/*
 * fja_stm32_flash.h - HAL flash part (fja_hal_flash.h) on the STM32F405's
 * embedded flash, through the FLASH interface registers (RM0090 3.5-3.9).
 *
 * Pages are whole sectors of equal size, consecutive from cfg.first_sector
 * at cfg.base: on the board sectors 1 and 2 (16 KiB each, 0x08004000 and
 * 0x08008000), which the linker script keeps free of code
 * (firmware/board/stm32f405/stm32f405.ld).  Geometry: page_size =
 * cfg.sector_size, page_count = cfg.sector_count, word_size 4.
 *
 *   read     a plain read of the memory-mapped flash (no register access)
 *   erase    unlock, CR = SER | SNB | PSIZE x32, then STRT, wait !BSY,
 *            check SR, lock, flush the data cache (it may hold the old
 *            bytes of the sector)
 *   program  unlock, CR = PG | PSIZE x32, one 32-bit store per word, wait
 *            !BSY after each and check SR; clear PG, lock, flush the data
 *            cache, then read the range back and compare with old AND new
 *
 * Unlocking writes KEY1 then KEY2 to KEYR only while CR.LOCK is set (a key
 * written to an unlocked interface is a wrong sequence, which RM0090 3.5.1
 * answers with a bus error and a CR locked until reset), and checks that
 * LOCK cleared.  CR.LOCK is set again at the end of every operation,
 * successful or not.  Error flags of SR (OPERR WRPERR PGAERR PGPERR PGSERR)
 * are cleared by writing 1, before an operation (left over) and after one
 * (raised by it: FJA_ERR_HAL_IO).  Every busy-wait on BSY is bounded by
 * cfg.wait_loops and ends in FJA_ERR_HAL_IO (the part stays locked).
 *
 * Returns: FJA_OK; FJA_ERR_HAL_ARG (page, range, alignment, NULL);
 * FJA_ERR_HAL_IO (locked until reset, busy for ever, an error flag, or a
 * read-back that differs).
 *
 * Physical fact that binds the caller: the F405 has a single flash bank,
 * so while a sector erases (RM0090 3.6.3; the datasheet gives up to 500 ms
 * for 16 KiB at x32) or a word programs, every instruction fetch and data
 * read from flash stalls, the interrupts included.  Thread context only,
 * with the actuator off and the watchdog stretched
 * (firmware/board/stm32f405/fja_board_params.h says how the board does it).
 *
 * Host testing: cfg.reg_hook is called after every register write the
 * hardware answers and in every wait, and cfg.bus_write32, when not NULL,
 * performs the 32-bit stores into the flash array, so that a register-level
 * model can react (tests/unit/test_stm32_flash.c).  On the target both are
 * NULL (a store is a volatile 32-bit write at the address).
 */
#ifndef FJA_STM32_FLASH_H
#define FJA_STM32_FLASH_H

#include <stdint.h>

#include "fja_hal_flash.h"
#include "stm32f405_regs.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    stm32_flash_t *regs;         /**< STM32_FLASHIF on the target, a model on the host */
    uintptr_t base;              /**< address of the first page's sector */
    uint8_t first_sector;        /**< its sector number (SNB), 0..11 */
    uint8_t sector_count;        /**< pages, >= 1; first_sector + count <= 12 */
    uint32_t sector_size;        /**< bytes per sector, all equal, a multiple of 4 */
    uint32_t wait_loops;         /**< bound of every busy-wait on BSY, > 0 */
    void (*reg_hook)(void *arg); /**< NULL on the target */
    void (*bus_write32)(void *arg, uintptr_t addr, uint32_t value); /**< NULL on the target */
    void *hook_arg;
} fja_stm32_flash_cfg_t;

typedef struct {
    fja_stm32_flash_cfg_t cfg;
    uint32_t erases;  /**< completed sector erases */
    uint32_t words;   /**< words programmed */
    uint32_t errors;  /**< operations that ended in FJA_ERR_HAL_IO */
    uint32_t last_sr; /**< SR (masked to its flags) when the last error was seen */
} fja_stm32_flash_t;

/**
 * Check and keep cfg; 0 or FJA_ERR_HAL_ARG.  No register access.
 * @retval FJA_OK kept
 * @retval FJA_ERR_HAL_ARG f, cfg or regs NULL, no base, sectors outside the part, a sector size 0
 * or not whole words, wait_loops 0
 */
int fja_stm32_flash_init(fja_stm32_flash_t *f, const fja_stm32_flash_cfg_t *cfg);

/** The part, bound to f. */
fja_hal_flash_t fja_stm32_flash_part(fja_stm32_flash_t *f);

#ifdef __cplusplus
}
#endif

#endif /* FJA_STM32_FLASH_H */
