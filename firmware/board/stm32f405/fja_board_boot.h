// SPDX-License-Identifier: Apache-2.0
/*
 * fja_board_boot.h - the boot the flashed images share (main_board.c,
 * main_cia402.c; target only), in its order:
 *
 *   1. fja_board_boot: the clock tree (HSE -> 168 MHz; a crystal that does
 *      not start parks the board with FJA_BOARD_FAIL_HSE, a PLL that does
 *      not lock with FJA_BOARD_FAIL_PLL), the pins, the cycle counter;
 *   2. fja_board_boot_params: the application's configuration from flash
 *      sectors 1 and 2 (fja_board_params.h: the newest valid A/B record,
 *      else the board's defaults);
 *   3. the image's own parts, the application and the board tick;
 *   4. fja_board_boot_attach: the PARAMS status (a latched fault and its
 *      FAULT frame when on defaults) and the parameter store attached for
 *      PARAM_SAVE;
 *   5. fja_board_start_tick: the watchdog, the 1 kHz TIM4 tick and the
 *      interrupt priorities (CAN1 RX0, its error interrupt and the tick on
 *      one level, none preempting another: fja_board_hw.h), the tick timer
 *      started.
 *
 * The save window's operations (fja_board_save_ops) are the board's tick
 * mask and watchdog window around the image's own drive_off.  This file
 * also holds the NMI handler: the clock security system, which the clock
 * tree turns on, parks the board with FJA_BOARD_FAIL_HSE_LOST.
 *
 * Thread context, before the tick starts; each step parks the board on a
 * failure (fja_board_hw.h), so none returns an error.
 */
#ifndef FJA_BOARD_BOOT_H
#define FJA_BOARD_BOOT_H

#include "fja_app.h"
#include "fja_board.h"
#include "fja_board_params.h"
#include "fja_params.h"
#include "fja_stm32_flash.h"

/** Step 1: clock tree, pins, cycle counter; parks on a clock failure. */
void fja_board_boot(void);

/**
 * Step 2: bind flash to the parameter sectors (stm32f405.ld) and store to
 * it, and load *cfg (fja_board_params_load; a flash that does not bind
 * leaves store unbound and cfg on the defaults).  Its own frame, apart
 * from the caller's set-up locals: the boot's deepest path (a record
 * decoded under a trial design) runs below it.
 */
fja_params_boot_t fja_board_boot_params(fja_stm32_flash_t *flash, fja_params_store_t *store,
                                        fja_app_cfg_t *cfg);

/** Step 4: report boot to app through board's HAL and attach a bound store
 *  (staged: the application's copy under edit); parks when refused. */
void fja_board_boot_attach(fja_app_t *app, fja_board_t *board, fja_params_boot_t boot,
                           fja_params_store_t *store, fja_app_cfg_t *staged);

/** The save window's operations (fja_board_params_service) around drive_off(arg). */
fja_board_save_ops_t fja_board_save_ops(void (*drive_off)(void *arg), void *arg);

/** Step 5: watchdog, tick timer and interrupt priorities; the tick runs from here on. */
void fja_board_start_tick(void);

#endif /* FJA_BOARD_BOOT_H */
