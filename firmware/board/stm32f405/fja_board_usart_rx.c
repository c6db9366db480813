// SPDX-License-Identifier: Apache-2.0
/*
 * fja_board_usart_rx.c - the PIL images' receive side of USART1 (see
 * fja_board_hw.h, fja_board_usart_next): the USART1 interrupt moves the
 * received bytes into a ring, the main loop takes them.  While it waits the
 * core sleeps (WFI), so QEMU's I/O thread delivers the next byte at once
 * instead of when a busy-polling vCPU next yields.
 */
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

uint8_t fja_board_usart_next(void)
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
