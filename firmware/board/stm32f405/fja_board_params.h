// SPDX-License-Identifier: Apache-2.0
/*
 * fja_board_params.h - where the board's parameters live, and how a save
 * runs on it.
 *
 * Where.  The application's configuration (fja_app_cfg_t: the controller's
 * design inputs, encoder calibration, CAN node id, timeouts) is stored as
 * A/B records (firmware/app/fja_params.h) in flash sectors 1 and 2 of the
 * STM32F405 (16 KiB each at 0x08004000 and 0x08008000), which the linker
 * script (stm32f405.ld) keeps out of the image: the vector table alone in
 * sector 0, the code from sector 3 on.  At boot fja_board_params_load takes
 * the newest valid record; when neither sector holds one it takes the
 * board's defaults (fja_board_params: the firmware's defaults,
 * firmware/control/fja_defaults.c, node 1, command timeout 100 ms) and the
 * application latches FJA_FAULT_PARAMS until a host clears it
 * (fja_app_params_status).  PARAM_WRITE / PARAM_SAVE over CAN edit and store
 * it; a stored configuration applies at the next boot.
 *
 * How a save runs.  The F405's flash is a single bank: while a sector
 * erases (up to ~0.5 s for 16 KiB) every instruction fetch from flash
 * stalls, the 1 kHz control interrupt's included, so a drive left on would
 * hold its last current for that long.  Therefore (a) the application
 * accepts PARAM_SAVE only in DISABLED with no identification, and keeps
 * the drive off while the save is pending (fja_app.h); (b)
 * fja_board_params_service, from the main loop, masks the control tick,
 * puts 0 A on the amplifier with its enable line off, stretches the
 * watchdog over the save (the tick that refreshes it cannot run), runs
 * fja_app_service (erase + program + read-back), restores the watchdog and
 * unmasks the tick (a tick that came due during the save is dropped, so
 * the next one comes on the timer's period); the application does not
 * check the one interval that spans the save against its deadline, and the
 * board's own overrun check never sees it (the tick was masked, not late).
 * CAN frames that arrive during an erase may be lost (the 3-deep hardware
 * FIFO overruns; counted as rx_overruns): the host waits for the save's
 * PARAM_VALUE answer before sending more.
 *
 * The PIL and cost variants (QEMU's netduinoplus2 has no FLASH interface:
 * its flash is a ROM) run on compiled-in defaults: fja_board_params_pil.
 */
#ifndef FJA_BOARD_PARAMS_H
#define FJA_BOARD_PARAMS_H

#include <stdbool.h>

#include "fja_app.h"
#include "fja_hal_flash.h"
#include "fja_params.h"

#define FJA_BOARD_CAN_BPS          1000000u
#define FJA_BOARD_AMP_FULL_SCALE_A 10.0f /* amplifier current at 90 % PWM duty */

/** The board's defaults: the firmware's defaults, node 1, command timeout 100 ms on the bus. */
void fja_board_params(fja_app_cfg_t *cfg);

/**
 * Boot: bind st to pages 0 (A) and 1 (B) of flash and load the newest valid
 * record into *cfg, else the board's defaults (fja_board_params).  Returns
 * the fja_params_boot_t for fja_app_params_status; a flash part the store
 * refuses (geometry) reads as DEFAULTS_CORRUPT and leaves st unbound
 * (st->flash.api == NULL: do not attach it).
 */
fja_params_boot_t fja_board_params_load(fja_params_store_t *st, fja_hal_flash_t flash,
                                        fja_app_cfg_t *cfg);

/** What the board does around a save (see the header comment). */
typedef struct {
    void (*tick_mask)(void *arg, bool masked); /**< true: mask; false: drop a due tick, unmask */
    void (*drive_off)(void *arg); /**< 0 A and the enable line off, on the power stage */
    void (*watchdog_window)(void *arg,
                            bool save); /**< true: long timeout; false: the tick's again */
    void *arg;
} fja_board_save_ops_t;

/**
 * Main loop, thread context: when a PARAM_SAVE is pending, run it inside
 * the save window above and return true; else return false at once.
 */
bool fja_board_params_service(fja_app_t *app, const fja_board_save_ops_t *ops);

/**
 * The PIL variant's: the defaults as the simulator's loop runs them outside a
 * joint class (host_sim/sim_loop.c: the shared design, fja_ctrl_cfg_default,
 * where the board's defaults carry the grounded class's), with
 * joint_grounded as the run says (the simulated bench: identification may
 * be armed on a held joint).  No flash.
 */
void fja_board_params_pil(fja_app_cfg_t *cfg, bool joint_grounded);

#endif /* FJA_BOARD_PARAMS_H */
