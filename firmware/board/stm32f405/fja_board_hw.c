// SPDX-License-Identifier: Apache-2.0
/*
 * fja_board_hw.c - pins, timers, watchdog, USART and interrupts of the board
 * (see fja_board_hw.h and docs/board.md).
 */
#include "fja_board_hw.h"

#include <stddef.h>

#include "fja_board_clock.h"

volatile uint32_t fja_board_fail_reason;
volatile int32_t fja_board_fail_code;
fja_board_t *volatile fja_board_active;

#define EN_PORT STM32_GPIOB
#define EN_PIN  0u

void fja_board_park(fja_board_fail_t reason, int32_t code)
{
    __asm__ volatile("cpsid i" ::: "memory");
    fja_board_fail_reason = (uint32_t)reason;
    fja_board_fail_code = code;
    /* Amplifier off: enable line low (it also has an external pull-down for
     * the time the MCU is in reset), PWM at its 0 A set value left as is. */
    STM32_RCC->AHB1ENR |= STM32_RCC_AHB1ENR_GPIOBEN;
    EN_PORT->BSRR = 1u << (EN_PIN + 16u);
    EN_PORT->MODER =
        (EN_PORT->MODER & ~(3u << (2u * EN_PIN))) | (STM32_GPIO_MODE_OUT << (2u * EN_PIN));
    for (;;) {
        __asm__ volatile("wfi");
    }
}

static void pin_mode(stm32_gpio_t *g, unsigned pin, uint32_t mode, uint32_t af)
{
    g->MODER = (g->MODER & ~(3u << (2u * pin))) | (mode << (2u * pin));
    g->OSPEEDR |= 2u << (2u * pin); /* fast */
    if (mode == STM32_GPIO_MODE_AF) {
        volatile uint32_t *afr = &g->AFR[pin / 8u];
        const unsigned sh = 4u * (pin % 8u);
        *afr = (*afr & ~(0xFu << sh)) | (af << sh);
    }
}

void fja_board_pins_init(void)
{
    stm32_rcc_t *rcc = STM32_RCC;
    rcc->AHB1ENR |=
        STM32_RCC_AHB1ENR_GPIOAEN | STM32_RCC_AHB1ENR_GPIOBEN | STM32_RCC_AHB1ENR_GPIOCEN;
    rcc->APB1ENR |= STM32_RCC_APB1ENR_TIM2EN | STM32_RCC_APB1ENR_TIM3EN | STM32_RCC_APB1ENR_TIM4EN |
                    STM32_RCC_APB1ENR_TIM5EN | STM32_RCC_APB1ENR_CAN1EN;
    rcc->APB2ENR |=
        STM32_RCC_APB2ENR_TIM1EN | STM32_RCC_APB2ENR_SPI1EN | STM32_RCC_APB2ENR_USART1EN;
    stm32_gpio_t *a = STM32_GPIOA, *b = STM32_GPIOB;
    stm32_gpio_t *c = (stm32_gpio_t *)STM32_GPIOC_BASE;
    /* Enable line first, low: amplifier off. */
    b->BSRR = 1u << (EN_PIN + 16u);
    pin_mode(b, EN_PIN, STM32_GPIO_MODE_OUT, 0u);
    /* SPI1 to the joint encoder: PA5 SCK, PA6 MISO, PA7 MOSI (AF5), PA4 chip select. */
    a->BSRR = 1u << 4;
    pin_mode(a, 4u, STM32_GPIO_MODE_OUT, 0u);
    pin_mode(a, 5u, STM32_GPIO_MODE_AF, 5u);
    pin_mode(a, 6u, STM32_GPIO_MODE_AF, 5u);
    pin_mode(a, 7u, STM32_GPIO_MODE_AF, 5u);
    /* TIM1 CH1 PWM set value: PA8 (AF1). */
    pin_mode(a, 8u, STM32_GPIO_MODE_AF, 1u);
    /* USART1: PA9 TX, PA10 RX (AF7). */
    pin_mode(a, 9u, STM32_GPIO_MODE_AF, 7u);
    pin_mode(a, 10u, STM32_GPIO_MODE_AF, 7u);
    /* Motor quadrature: TIM3 CH1/CH2 on PC6/PC7 (AF2). */
    pin_mode(c, 6u, STM32_GPIO_MODE_AF, 2u);
    pin_mode(c, 7u, STM32_GPIO_MODE_AF, 2u);
    /* bxCAN1: PB8 RX, PB9 TX (AF9). */
    pin_mode(b, 8u, STM32_GPIO_MODE_AF, 9u);
    pin_mode(b, 9u, STM32_GPIO_MODE_AF, 9u);
}

void fja_board_cycles_init(void)
{
    stm32_tim_t *t = STM32_TIM5;
    t->CR1 = 0u;
    t->PSC = 0u;
    t->ARR = 0xFFFFFFFFu;
    t->CNT = 0u;
    t->EGR = STM32_TIM_EGR_UG;
    t->SR = 0u;
    t->CR1 = STM32_TIM_CR1_CEN;
}

uint32_t fja_board_cycles(void *arg)
{
    (void)arg;
    return STM32_TIM5->CNT;
}

void fja_board_tick_timer_init(uint32_t tim_clk_hz, uint32_t tick_us)
{
    stm32_tim_t *t = STM32_TIM4;
    t->CR1 = 0u;
    t->PSC = tim_clk_hz / 1000000u - 1u;
    t->ARR = tick_us - 1u;
    t->CNT = 0u;
    t->EGR = STM32_TIM_EGR_UG;
    t->SR = 0u;
    t->DIER = STM32_TIM_DIER_UIE;
}

void fja_board_tick_timer_start(void)
{
    STM32_TIM4->CR1 = STM32_TIM_CR1_URS | STM32_TIM_CR1_CEN;
}

/* New prescaler and reload, applied by the refresh that follows once the
 * watchdog's own clock domain has taken them (PVU, RVU clear; bounded). */
static void watchdog_set(uint32_t pr, uint32_t rlr)
{
    stm32_iwdg_t *w = STM32_IWDG;
    w->KR = STM32_IWDG_KEY_UNLOCK;
    w->PR = pr;
    w->RLR = rlr;
    for (uint32_t i = 0u; i < 100000u && (w->SR & (STM32_IWDG_SR_PVU | STM32_IWDG_SR_RVU)) != 0u;
         i++) {
    }
    w->KR = STM32_IWDG_KEY_REFRESH;
}

void fja_board_watchdog_start(void)
{
    STM32_DBGMCU->APB1_FZ |= STM32_DBGMCU_APB1_FZ_IWDG_STOP;
    STM32_IWDG->KR = STM32_IWDG_KEY_START; /* starts the LSI as well */
    watchdog_set(1u, 40u);                 /* /8: 4 kHz, 10 ms */
}

void fja_board_watchdog_window(void *arg, bool save)
{
    (void)arg;
    if (save) {
        watchdog_set(3u, 4095u); /* /32, 4096 counts: 4.1 s at 32 kHz, 2.8 s at the LSI's 47 kHz */
    } else {
        watchdog_set(1u, 40u);
    }
}

void fja_board_tick_mask(void *arg, bool masked)
{
    (void)arg;
    const uint32_t bit = 1u << (STM32_IRQ_TIM4 % 32);
    if (masked) {
        STM32_NVIC->ICER[STM32_IRQ_TIM4 / 32] = bit;
        __asm__ volatile("dsb\n\tisb" ::: "memory");
        return;
    }
    /* A tick that came due while masked is dropped: the next one comes on
     * the timer's period, not at once (which would read as an early tick). */
    STM32_TIM4->SR = ~STM32_TIM_SR_UIF; /* rc_w0 */
    STM32_NVIC->ICPR[STM32_IRQ_TIM4 / 32] = bit;
    STM32_NVIC->ISER[STM32_IRQ_TIM4 / 32] = bit;
}

void fja_board_watchdog_refresh(void *arg)
{
    (void)arg;
    STM32_IWDG->KR = STM32_IWDG_KEY_REFRESH;
}

void fja_board_usart_init(uint32_t pclk_hz, uint32_t baud)
{
    stm32_usart_t *u = STM32_USART1;
    u->CR1 = 0u;
    u->BRR = (pclk_hz + baud / 2u) / baud; /* oversampling by 16: mantissa.fraction */
    u->CR1 = STM32_USART_CR1_UE | STM32_USART_CR1_TE | STM32_USART_CR1_RE;
}

void fja_board_usart_put(uint8_t byte)
{
    stm32_usart_t *u = STM32_USART1;
    while ((u->SR & STM32_USART_SR_TXE) == 0u) {
    }
    u->DR = byte;
}

int fja_board_usart_get(void)
{
    stm32_usart_t *u = STM32_USART1;
    if ((u->SR & STM32_USART_SR_RXNE) == 0u) {
        return -1;
    }
    return (int)(u->DR & 0xFFu);
}

void fja_board_usart_write(const char *s)
{
    while (*s != '\0') {
        fja_board_usart_put((uint8_t)*s++);
    }
}

void fja_board_irq_enable(int irq, uint8_t priority)
{
    STM32_NVIC->IPR[irq] = (uint8_t)(priority << 4); /* 4 priority bits */
    STM32_NVIC->ISER[irq / 32] = 1u << (irq % 32);
}

void fja_board_irq_pend(int irq)
{
    STM32_NVIC->ISPR[irq / 32] = 1u << (irq % 32);
    __asm__ volatile("dsb\n\tisb" ::: "memory");
}

void fja_board_bind_tick(fja_board_t *b, fja_app_t *app, const fja_hal_t *hw, bool watchdog)
{
    fja_board_active = NULL;
    const fja_board_cfg_t cfg = {.cycles = fja_board_cycles,
                                 .budget_cycles = FJA_BOARD_TIM_APB1_HZ / 1000u,
                                 .watchdog_refresh = watchdog ? fja_board_watchdog_refresh : NULL,
                                 .overrun_limit = 3u};
    const int rc = fja_board_init(b, &cfg, app, hw);
    if (rc != FJA_OK) {
        fja_board_park(FJA_BOARD_FAIL_APP, rc);
    }
    fja_board_active = b;
}

/* The control tick: the cycle counter first, so the measured duration
 * includes the entry and the step. */
void TIM4_IRQHandler(void);
void TIM4_IRQHandler(void)
{
    const uint32_t t0 = STM32_TIM5->CNT;
    STM32_TIM4->SR = ~STM32_TIM_SR_UIF; /* rc_w0 */
    fja_board_t *b = fja_board_active;
    if (b != NULL) {
        fja_board_tick(b, t0);
    }
}

void HardFault_Handler(void);
void HardFault_Handler(void)
{
    fja_board_park(FJA_BOARD_FAIL_HARDFAULT, 0);
}
