// SPDX-License-Identifier: Apache-2.0
/*
 * fja_board.h - the control tick of the board, around fja_app_step.
 *
 * One tick, called from the 1 kHz timer interrupt with the cycle counter
 * read at interrupt entry:
 *   1. fja_app_step through a guarded sensing/actuation part (below);
 *   2. the tick measures its own duration, from interrupt entry to the end
 *      of the step, on a free-running cycle counter, against the budget of
 *      one tick.  A tick over budget is a missed deadline: counted, and
 *      scored in a leaky bucket (+1000 per miss, -1 per tick on time); at
 *      more than (overrun_limit - 1) x 1000, i.e. overrun_limit misses
 *      within about a second, the board latches an overrun fault;
 *   3. the watchdog is refreshed: the tick reaches this point only when
 *      the step completed, so a step that hangs (or an interrupt that stops)
 *      lets the IWDG reset the MCU.
 *
 * The guard.  The application sees the board's sensing/actuation part
 * through a wrapper: readings and the part's named faults (fja_hal_sense.h,
 * fault, when the part has it) pass through; once the overrun fault is
 * latched every current write puts 0 A on the amplifier, drives the
 * enable line to its fault state and returns FJA_ERR_HAL_IO, which latches
 * FJA_FAULT_BIT_EXTERNAL in the application (fja_app.h: a failed current write),
 * so the fault shows in STATUS frames.  Only a reset clears the overrun
 * latch: a board that misses its deadlines is not fit to drive a person's
 * joint.
 *
 * Step hooks (fja_board_set_step_hooks, optional; a constant table, as the
 * HAL's parts are): a board whose sensing
 * and actuation is a CAN exchange (the CiA 402 image, fja_board_cia402.h)
 * runs its part of the exchange inside the tick, on its measured time:
 * before_step ahead of fja_app_step (returning false skips the step, the
 * deadline and watchdog still run), after_step behind it.  Without hooks
 * the tick is the three steps above.
 *
 * No hardware includes: the cycle counter and the watchdog come as
 * functions, so this runs in the host unit tests as well.
 */
#ifndef FJA_BOARD_H
#define FJA_BOARD_H

#include <stdbool.h>
#include <stdint.h>

#include "fja_app.h"
#include "fja_hal.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    uint32_t (*cycles)(void *arg); /**< free-running 32-bit cycle counter */
    void *cycles_arg;
    uint32_t budget_cycles;              /**< one tick, > 0 */
    void (*watchdog_refresh)(void *arg); /**< may be NULL (no watchdog) */
    void *watchdog_arg;
    uint16_t overrun_limit; /**< misses within ~1 s that latch the fault, >= 1 */
} fja_board_cfg_t;

/** The step hooks; either may be NULL. */
typedef struct fja_board_step_hooks {
    bool (*before_step)(void *arg); /**< ahead of the step; false: no step */
    void (*after_step)(void *arg);  /**< behind the step */
} fja_board_step_hooks_t;

typedef struct {
    fja_board_cfg_t cfg;
    fja_app_t *app;
    fja_hal_sense_t inner;               /* the board's real sensing/actuation part */
    fja_hal_t hal;                       /* what the application sees: guard + CAN + clock */
    const fja_board_step_hooks_t *hooks; /**< NULL, or the step hooks (see above) */
    void *step_arg;
    bool overrun_fault;
    uint32_t score;
    uint32_t overruns; /**< missed deadlines since init */
    /* The last three fields, in this order: tools/pil/board_run.py reads
     * ticks and last_cycles at the end of the instance. */
    uint32_t ticks;
    uint32_t last_cycles; /**< duration of the last tick */
    uint32_t max_cycles;  /**< longest tick since init */
} fja_board_t;

/** Bind the board around an initialised application and the board's HAL parts.
 *  Returns 0 or FJA_ERR_HAL_ARG.
 *  @retval FJA_OK bound
 *  @retval FJA_ERR_HAL_ARG a NULL argument or sensing part, no cycles(), a zero budget_cycles or
 * overrun_limit
 */
int fja_board_init(fja_board_t *b, const fja_board_cfg_t *cfg, fja_app_t *app, const fja_hal_t *hw);

/** Set (or clear, with NULL) the step hooks of an initialised board (see above);
 *  call before the tick interrupt is enabled.  hooks must outlive the board. */
void fja_board_set_step_hooks(fja_board_t *b, const fja_board_step_hooks_t *hooks, void *arg);

/** One tick (interrupt context); t_entry is cfg.cycles() read at interrupt entry. */
void fja_board_tick(fja_board_t *b, uint32_t t_entry);

/**
 * The CAN receive interrupt's urgent-frame test (fja_bxcan_cfg_t.urgent):
 * a stop (SET_MODE DISABLED) for the node of the fja_app_cfg_t at app_cfg,
 * or for the broadcast node (fja_can_is_stop).  The stop then overtakes
 * whatever waits in the receive ring, full or not, and acts on the next
 * tick.  Interrupt context.
 */
bool fja_board_can_urgent(const fja_hal_can_frame_t *f, void *app_cfg);

#ifdef __cplusplus
}
#endif

#endif /* FJA_BOARD_H */
