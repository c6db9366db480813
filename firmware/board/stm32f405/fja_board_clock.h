// SPDX-License-Identifier: Apache-2.0
/*
 * fja_board_clock.h - the clock tree of the board (docs/board.md):
 *
 *   HSE 8 MHz crystal -> PLL: /M 8 = 1 MHz, xN 336 = 336 MHz VCO,
 *   /P 2 = SYSCLK 168 MHz, /Q 7 = 48 MHz (USB/SDIO, unused)
 *   AHB /1 = 168 MHz (core, FPU, DMA); APB1 /4 = 42 MHz (bxCAN, TIM2-5
 *   clocked at 2 x 42 = 84 MHz); APB2 /2 = 84 MHz (SPI1, USART1; TIM1 at 168 MHz)
 *   Flash: 5 wait states (2.7-3.6 V, 150-168 MHz), prefetch, I- and D-cache.
 *
 * Every wait (HSE ready, PLL lock, clock switch) is bounded; a crystal that
 * does not start is reported as FJA_ERR_BOARD_CLK_HSE, and the board then
 * parks in its safe state (fja_board_hw.h) instead of running the control
 * loop on a wrong clock.  reg_hook (NULL on the target) lets a register
 * model react on the host (tests/unit/test_board.c).
 */
#ifndef FJA_BOARD_CLOCK_H
#define FJA_BOARD_CLOCK_H

#include <stdint.h>

#include "fja_err.h"
#include "stm32f405_regs.h"

#ifdef __cplusplus
extern "C" {
#endif

#define FJA_BOARD_HSE_HZ      8000000u
#define FJA_BOARD_SYSCLK_HZ   168000000u
#define FJA_BOARD_APB1_HZ     42000000u
#define FJA_BOARD_APB2_HZ     84000000u
#define FJA_BOARD_TIM_APB1_HZ 84000000u /* TIM2-5: twice APB1 since APB1 is divided */
#define FJA_BOARD_TIM_APB2_HZ 168000000u

/** The PLLCFGR value of the tree above. */
#define FJA_BOARD_PLLCFGR                                                                     \
    (STM32_RCC_PLLCFGR_PLLM(8u) | STM32_RCC_PLLCFGR_PLLN(336u) | STM32_RCC_PLLCFGR_PLLP(2u) | \
     STM32_RCC_PLLCFGR_PLLSRC_HSE | STM32_RCC_PLLCFGR_PLLQ(7u))

/* Failures of the clock bring-up (fja_err.h): FJA_ERR_BOARD_CLK_HSE (the
 * crystal did not start, HSERDY), FJA_ERR_BOARD_CLK_PLL (the PLL did not
 * lock, PLLRDY), FJA_ERR_BOARD_CLK_SWITCH (SYSCLK did not switch to the
 * PLL, SWS). */

typedef struct {
    stm32_rcc_t *rcc;
    stm32_flash_t *flash;
    stm32_pwr_t *pwr;
    uint32_t wait_loops; /**< bound of each wait; the HSE needs up to ~2 ms */
    void (*reg_hook)(void *arg);
    void *hook_arg;
} fja_board_clock_cfg_t;

/**
 * Set up the tree; on error SYSCLK stays on the 16 MHz HSI.
 * @retval FJA_OK SYSCLK runs on the PLL
 * @retval FJA_ERR_BOARD_CLK_HSE the crystal did not start within wait_loops
 * @retval FJA_ERR_BOARD_CLK_PLL the PLL did not lock
 * @retval FJA_ERR_BOARD_CLK_SWITCH the flash wait states or the switch to the PLL did not take
 */
int fja_board_clock_init(const fja_board_clock_cfg_t *cfg);

#ifdef __cplusplus
}
#endif

#endif /* FJA_BOARD_CLOCK_H */
