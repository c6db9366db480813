// SPDX-License-Identifier: Apache-2.0
/*
 * fja_board_boot.c - the boot the flashed images share (see fja_board_boot.h).
 */
#include "fja_board_boot.h"

#include <stddef.h>

#include "fja_board_clock.h"
#include "fja_board_hw.h"
#include "fja_compiler.h"

/* Linker-script symbols (stm32f405.ld): the parameter sectors. */
extern const uint32_t _fja_params_start[], _fja_params_end[];

void NMI_Handler(void);
void NMI_Handler(void)
{
    /* The clock security system: the crystal stopped, the core runs on the
     * HSI.  Acknowledge and park. */
    STM32_RCC->CIR = STM32_RCC_CIR_CSSC;
    fja_board_park(FJA_BOARD_FAIL_HSE_LOST, 0);
}

void fja_board_boot(void)
{
    const fja_board_clock_cfg_t clk = {
        .rcc = STM32_RCC, .flash = STM32_FLASHIF, .pwr = STM32_PWR, .wait_loops = 200000u};
    const int crc = fja_board_clock_init(&clk);
    if (crc == FJA_ERR_BOARD_CLK_HSE) {
        fja_board_park(FJA_BOARD_FAIL_HSE, crc);
    } else if (crc != FJA_OK) {
        fja_board_park(FJA_BOARD_FAIL_PLL, crc);
    }
    fja_board_pins_init();
    fja_board_cycles_init();
}

FJA_NOINLINE fja_params_boot_t fja_board_boot_params(fja_stm32_flash_t *flash,
                                                     fja_params_store_t *store, fja_app_cfg_t *cfg)
{
    /* A program or an erase waits on BSY for at most this many polls: the
     * poll loop may run from the ART cache while an erase proceeds, so it
     * must outlast the 16 KiB erase (datasheet: up to 0.5 s at x32, 3.3 V);
     * 24e6 polls of at least 8 cycles are at least 1.1 s at 168 MHz, within
     * the save window's watchdog (at least 2.8 s). */
    const fja_stm32_flash_cfg_t fcfg = {
        .regs = STM32_FLASHIF,
        .base = (uintptr_t)_fja_params_start,
        .first_sector = 1u,
        .sector_count = 2u,
        .sector_size = STM32_FLASH_SECTOR_16K,
        .wait_loops = 24000000u,
    };
    const bool flash_ok =
        fja_stm32_flash_init(flash, &fcfg) == FJA_OK &&
        (uintptr_t)_fja_params_end - (uintptr_t)_fja_params_start == 2u * STM32_FLASH_SECTOR_16K;
    return flash_ok ? fja_board_params_load(store, fja_stm32_flash_part(flash), cfg)
                    : fja_board_params_load(store, (fja_hal_flash_t){0}, cfg);
}

void fja_board_boot_attach(fja_app_t *app, fja_board_t *board, fja_params_boot_t boot,
                           fja_params_store_t *store, fja_app_cfg_t *staged)
{
    fja_app_params_status(app, &board->hal, (int)boot); /* FAULT frame when on defaults */
    const int prc = store->flash.api != NULL ? fja_app_attach_params(app, store, staged) : FJA_OK;
    if (prc != FJA_OK) {
        fja_board_park(FJA_BOARD_FAIL_APP, prc);
    }
}

fja_board_save_ops_t fja_board_save_ops(void (*drive_off)(void *arg), void *arg)
{
    return (fja_board_save_ops_t){.tick_mask = fja_board_tick_mask,
                                  .drive_off = drive_off,
                                  .watchdog_window = fja_board_watchdog_window,
                                  .arg = arg};
}

void fja_board_start_tick(void)
{
    fja_board_watchdog_start();
    fja_board_tick_timer_init(FJA_BOARD_TIM_APB1_HZ, 1000u);
    fja_board_irq_enable(STM32_IRQ_CAN1_RX0, FJA_BOARD_PRIO_CAN_RX0);
    fja_board_irq_enable(STM32_IRQ_CAN1_SCE, FJA_BOARD_PRIO_CAN_SCE);
    fja_board_irq_enable(STM32_IRQ_TIM4, FJA_BOARD_PRIO_TICK);
    fja_board_tick_timer_start();
}
