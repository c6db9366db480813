// SPDX-License-Identifier: Apache-2.0
/*
 * fja_board_pil.h - the board side of the PIL images' link on USART1
 * (main_pil.c, main_pil402.c; target only): the start-up the two share,
 * a frame out, and the bytes in, which the USART1 interrupt (in
 * fja_board_pil.c) moves into a ring that the main loop takes them from.
 * While the main loop waits the core sleeps (WFI), so QEMU's I/O thread
 * delivers the next byte at once instead of when a busy-polling vCPU next
 * yields.  Thread context, except the interrupt.
 */
#ifndef FJA_BOARD_PIL_H
#define FJA_BOARD_PIL_H

#include <stddef.h>
#include <stdint.h>

/** Pins, cycle counter, USART1 at 115200 Bd, the 1 kHz tick timer (not started:
 *  the host's frames set the pace, each pends the tick). */
void fja_board_pil_boot(void);

/** The tick interrupt and, below it, USART1's receive interrupt on (fja_board_hw.h). */
void fja_board_pil_listen(void);

/** Send n bytes on USART1, waiting for each. */
void fja_board_pil_send(const uint8_t *p, size_t n);

/** The next byte USART1 received, waiting (WFI) until one comes. */
uint8_t fja_board_pil_next(void);

#endif /* FJA_BOARD_PIL_H */
