// SPDX-License-Identifier: Apache-2.0
/*
 * fja_board_pil.c - the board side of the PIL images' link on USART1 (see
 * fja_board_pil.h).
 */
#include "fja_board_pil.h"

#include "fja_board_clock.h"
#include "fja_board_hw.h"
#include "fja_pil402_link.h"
#include "fja_pil_link.h"

/* Bytes the main loop has not taken yet; a byte that finds the ring full is
 * dropped.  The host sends one DOWN frame and waits for the answer
 * (lock-step), so one frame of either link must fit. */
#define RX_LEN 512u
_Static_assert(RX_LEN >= FJA_PIL_DOWN_MAX && RX_LEN >= FJA_PIL402_MAX_LEN,
               "the ring holds one DOWN frame");
static volatile uint8_t rx_ring[RX_LEN];
static volatile uint32_t rx_head, rx_tail;

void fja_board_pil_boot(void)
{
    fja_board_pins_init();
    fja_board_cycles_init();
    fja_board_usart_init(FJA_BOARD_APB2_HZ, 115200u);
    fja_board_tick_timer_init(FJA_BOARD_TIM_APB1_HZ, 1000u);
}

void fja_board_pil_listen(void)
{
    fja_board_irq_enable(STM32_IRQ_TIM4, FJA_BOARD_PRIO_TICK);
    STM32_USART1->CR1 |= STM32_USART_CR1_RXNEIE;
    fja_board_irq_enable(STM32_IRQ_USART1, FJA_BOARD_PRIO_USART);
}

void fja_board_pil_send(const uint8_t *p, size_t n)
{
    for (size_t i = 0u; i < n; i++) {
        fja_board_usart_put(p[i]);
    }
}

void USART1_IRQHandler(void);
void USART1_IRQHandler(void)
{
    int c;
    while ((c = fja_board_usart_get()) >= 0) {
        if (rx_head - rx_tail < RX_LEN) {
            rx_ring[rx_head % RX_LEN] = (uint8_t)c;
            rx_head = rx_head + 1u;
        }
    }
}

uint8_t fja_board_pil_next(void)
{
    for (;;) {
        __asm__ volatile("cpsid i" ::: "memory");
        if (rx_head != rx_tail) {
            __asm__ volatile("cpsie i" ::: "memory");
            break;
        }
        __asm__ volatile("wfi\n\tcpsie i" ::: "memory"); /* wakes on the pending interrupt */
    }
    const uint8_t c = rx_ring[rx_tail % RX_LEN];
    rx_tail = rx_tail + 1u;
    return c;
}
