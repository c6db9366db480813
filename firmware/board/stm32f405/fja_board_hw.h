// SPDX-License-Identifier: Apache-2.0
/*
 * fja_board_hw.h - the board's peripherals outside the HAL parts (target
 * only): pins, the tick timer, the cycle counter, the watchdog, the safe
 * park, and the shared tick interrupt.  Pin map and clock tree:
 * docs/board.md.
 */
#ifndef FJA_BOARD_HW_H
#define FJA_BOARD_HW_H

#include <stdbool.h>
#include <stdint.h>

#include "fja_board.h"
#include "stm32f405_regs.h"

/** Why the board parked in its safe state (fja_board_fail_reason, kept in RAM). */
typedef enum {
    FJA_BOARD_FAIL_NONE = 0,
    FJA_BOARD_FAIL_HSE = 1,      /**< the 8 MHz crystal did not start */
    FJA_BOARD_FAIL_PLL = 2,      /**< the PLL did not lock or SYSCLK did not switch */
    FJA_BOARD_FAIL_HSE_LOST = 3, /**< clock security system: the crystal stopped later */
    FJA_BOARD_FAIL_APP = 4,      /**< fja_app_init refused the configuration */
    FJA_BOARD_FAIL_CAN = 5,      /**< bxCAN did not leave initialisation mode */
    FJA_BOARD_FAIL_HARDFAULT = 6,
    FJA_BOARD_FAIL_SENSE = 7
} fja_board_fail_t;

extern volatile uint32_t fja_board_fail_reason;
extern volatile int32_t fja_board_fail_code;

/** Enable line low, interrupts off, the reason kept; never returns. */
void fja_board_park(fja_board_fail_t reason, int32_t code) __attribute__((noreturn));

/** GPIO clocks and alternate functions of the pin map. */
void fja_board_pins_init(void);

/** TIM5 free-running at PSC = 0 (the cycle counter; 84 MHz on the board,
 *  one count per instruction under QEMU -icount shift=0). */
void fja_board_cycles_init(void);
uint32_t fja_board_cycles(void *arg);

/** TIM4 update interrupt every tick_us microseconds, from a timer clock of tim_clk_hz. */
void fja_board_tick_timer_init(uint32_t tim_clk_hz, uint32_t tick_us);
void fja_board_tick_timer_start(void);

/** IWDG: about 10 ms (LSI 32 kHz / 8, reload 40), frozen while the core is halted. */
void fja_board_watchdog_start(void);
void fja_board_watchdog_refresh(void *arg);

/** The watchdog over a flash save (fja_board_params.h): save true sets about
 *  4 s (at least 2.8 s at the LSI's highest 47 kHz), false the 10 ms again;
 *  either way it is refreshed. */
void fja_board_watchdog_window(void *arg, bool save);

/** Mask the TIM4 control tick; unmasking drops a tick that came due meanwhile. */
void fja_board_tick_mask(void *arg, bool masked);

/** USART1 (PA9 TX, PA10 RX): the PIL link. */
void fja_board_usart_init(uint32_t pclk_hz, uint32_t baud);
void fja_board_usart_put(uint8_t byte);
int fja_board_usart_get(void); /* -1 when nothing waits */
void fja_board_usart_write(const char *s);

/*
 * Interrupt priorities (NVIC: 4 bits, 0 the highest; PRIGROUP 0 from reset,
 * so all four bits preempt).  The CAN interrupts and the tick share one
 * level, so none preempts another and the interrupt stack is the deepest of
 * them alone, not their sum.  A frame that completes while a tick runs waits
 * in bxCAN's 3-deep receive FIFO 0 until the tick returns.  The shortest
 * frame at 1 Mbit/s takes 47 us on the bus, so a tick would have to last
 * 141 us for a fourth frame to overrun the FIFO; the longest tick is at
 * most 48 us (docs/compute.md), and an overrun would be counted
 * (rx_overruns, read as rx_dropped).  A stop taken off the FIFO goes into
 * the urgent lane, which the next tick reads first, as it did when the
 * receive interrupt preempted the tick.  Of interrupts pending together the
 * lowest number goes first: CAN1 RX0 (20), SCE (22), then TIM4 (30).
 * tools/pil/cost_report.py reads these lines for its stack bound and checks
 * them against the NVIC of the running image.
 */
#define FJA_BOARD_PRIO_CAN_RX0 2u
#define FJA_BOARD_PRIO_CAN_SCE 2u
#define FJA_BOARD_PRIO_TICK    2u
/** The PIL link's receive interrupt (PIL images), below the tick. */
#define FJA_BOARD_PRIO_USART 3u

/** Enable interrupt irq at priority (0 .. 15, one of the above). */
void fja_board_irq_enable(int irq, uint8_t priority);
void fja_board_irq_pend(int irq);

/**
 * Bind the board tick around app and the board's parts (fja_board_init: TIM5
 * cycles, a budget of one 1 ms tick, fault after 3 misses, the IWDG refreshed
 * when watchdog is true) and make it the one the TIM4 interrupt ticks; parks
 * the board on failure.
 */
void fja_board_bind_tick(fja_board_t *b, fja_app_t *app, const fja_hal_t *hw, bool watchdog);

/** The board the TIM4 interrupt ticks (set before the interrupt is enabled). */
extern fja_board_t *volatile fja_board_active;

#endif /* FJA_BOARD_HW_H */
