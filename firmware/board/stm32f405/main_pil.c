// SPDX-License-Identifier: Apache-2.0
/*
 * main_pil.c - the processor-in-the-loop variant of the board image, for
 * QEMU's netduinoplus2 (an STM32F405).
 *
 * The same application, configuration path, board tick (fja_board.c: guard,
 * deadline, watchdog call) and TIM4 tick interrupt as the board image; what
 * differs is where the inputs come from.  The sensing/actuation and CAN parts
 * are fed by the PIL link on USART1 (hal/pil/fja_pil_link.h): for every DOWN
 * frame the main loop loads the readings and command frames, pends the TIM4
 * interrupt (so the tick runs in the same handler, on the same stack, as on
 * the board) and answers with an UP frame.
 *
 * What QEMU 7.2 does not model, and this variant therefore skips: the RCC
 * (its registers read as zero, so the HSE would never be ready: the clock
 * tree is proven by tests/unit/test_board.c against a register model
 * instead), bxCAN, timer encoder mode, the SPI sensor, and the IWDG (writes
 * are ignored).  The tick timer is not started: the host's frames set the
 * pace, lock-step.
 */
#include <stddef.h>

#include "fja_app.h"
#include "fja_board.h"
#include "fja_board_hw.h"
#include "fja_board_pil.h"
#include "fja_board_params.h"
#include "fja_hal_pil.h"
#include "fja_pil_link.h"

static fja_app_cfg_t app_cfg;
static fja_app_t app;
static fja_hal_pil_t pil;
static fja_board_t board;
static fja_pil_rx_t rx;

static void start(bool grounded)
{
    fja_board_active = NULL;
    fja_board_params_pil(&app_cfg, grounded);
    const int rc = fja_app_init(&app, &app_cfg);
    if (rc != 0) {
        fja_board_park(FJA_BOARD_FAIL_APP, rc);
    }
    fja_hal_pil_init(&pil, 1000u);
    fja_hal_t hw;
    fja_hal_pil_bind(&pil, &hw);
    fja_board_bind_tick(&board, &app, &hw, true);
}

static void reply(void)
{
    const fja_app_telemetry_t *tel = fja_app_telemetry(&app);
    fja_pil_up_t up = {
        .flags = (uint8_t)((pil.fault_output ? FJA_PIL_UP_FAULT_OUTPUT : 0u) |
                           (board.overrun_fault ? FJA_PIL_UP_OVERRUN_FAULT : 0u) |
                           (pil.current_rejected ? FJA_PIL_UP_CURRENT_BAD : 0u)),
        .current_a = pil.current_a,
        .status = tel->ctrl.status,
        .fault = tel->ctrl.fault,
        .tick_instr = board.last_cycles,
        .ticks = board.ticks,
    };
    uint8_t buf[FJA_PIL_UP_LEN];
    const size_t n = fja_pil_encode_up(&up, buf);
    fja_board_pil_send(buf, n);
}

int main(void)
{
    fja_board_pil_boot();
    fja_pil_rx_init(&rx, FJA_PIL_SYNC_DOWN);
    start(false);
    fja_board_pil_listen();
    /* Hello: the host sends nothing before this frame (QEMU drops bytes that
     * arrive before the receiver is enabled). */
    reply();
    for (;;) {
        if (!fja_pil_rx_feed(&rx, fja_board_pil_next())) {
            continue;
        }
        fja_pil_down_t d;
        if (!fja_pil_decode_down(rx.buf, rx.need, &d)) {
            continue;
        }
        if ((d.flags & FJA_PIL_DOWN_RESET) != 0u) {
            start((d.flags & FJA_PIL_DOWN_GROUNDED) != 0u);
        } else {
            fja_hal_pil_load(&pil, &d);
            fja_board_irq_pend(STM32_IRQ_TIM4); /* the tick runs here, in the handler */
        }
        reply();
    }
}
