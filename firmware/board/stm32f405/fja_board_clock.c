// SPDX-License-Identifier: Apache-2.0
/*
 * fja_board_clock.c - HSE -> PLL -> 168 MHz (see fja_board_clock.h).
 */
#include "fja_board_clock.h"

#include <stdbool.h>
#include <stddef.h>

static bool wait_set(const fja_board_clock_cfg_t *c, volatile uint32_t *reg, uint32_t mask,
                     uint32_t want)
{
    for (uint32_t i = 0u; i < c->wait_loops; i++) {
        if (c->reg_hook != NULL) {
            c->reg_hook(c->hook_arg);
        }
        if ((*reg & mask) == want) {
            return true;
        }
    }
    return false;
}

int fja_board_clock_init(const fja_board_clock_cfg_t *c)
{
    stm32_rcc_t *rcc = c->rcc;
    rcc->CR |= STM32_RCC_CR_HSEON;
    if (!wait_set(c, &rcc->CR, STM32_RCC_CR_HSERDY, STM32_RCC_CR_HSERDY)) {
        rcc->CR &= ~STM32_RCC_CR_HSEON;
        return FJA_ERR_BOARD_CLK_HSE;
    }
    /* Voltage scale 1 (the reset value, set again in case a boot loader
     * changed it): needed above 144 MHz. */
    rcc->APB1ENR |= STM32_RCC_APB1ENR_PWREN;
    c->pwr->CR |= STM32_PWR_CR_VOS;

    rcc->PLLCFGR = FJA_BOARD_PLLCFGR;
    rcc->CR |= STM32_RCC_CR_PLLON;
    if (!wait_set(c, &rcc->CR, STM32_RCC_CR_PLLRDY, STM32_RCC_CR_PLLRDY)) {
        rcc->CR &= ~(STM32_RCC_CR_PLLON | STM32_RCC_CR_HSEON);
        return FJA_ERR_BOARD_CLK_PLL;
    }
    /* Flash wait states before the clock goes up. */
    c->flash->ACR = STM32_FLASH_ACR_LATENCY(5u) | STM32_FLASH_ACR_PRFTEN | STM32_FLASH_ACR_ICEN |
                    STM32_FLASH_ACR_DCEN;
    if (!wait_set(c, &c->flash->ACR, STM32_FLASH_ACR_LATENCY_MASK, 5u)) {
        return FJA_ERR_BOARD_CLK_SWITCH;
    }
    rcc->CFGR = STM32_RCC_CFGR_HPRE_DIV1 | STM32_RCC_CFGR_PPRE1_DIV4 | STM32_RCC_CFGR_PPRE2_DIV2 |
                STM32_RCC_CFGR_SW_PLL;
    if (!wait_set(c, &rcc->CFGR, STM32_RCC_CFGR_SWS_MASK, STM32_RCC_CFGR_SWS_PLL)) {
        return FJA_ERR_BOARD_CLK_SWITCH;
    }
    /* Clock security system: an HSE that fails later raises an NMI and the
     * hardware falls back to the HSI; the NMI handler parks the board. */
    rcc->CR |= STM32_RCC_CR_CSSON;
    return FJA_OK;
}
