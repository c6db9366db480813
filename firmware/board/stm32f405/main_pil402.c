// SPDX-License-Identifier: Apache-2.0
/*
 * main_pil402.c - the processor-in-the-loop variant of the CiA 402 board
 * image (main_cia402.c), for QEMU's netduinoplus2 (an STM32F405).
 *
 * The same composition (fja_board_cia402.h: hal/cia402 on the MCU, the
 * tick's step hooks), the same board tick and TIM4 interrupt as the board
 * image, and the drive configuration linked in the same way; what differs
 * is the CAN bus.  QEMU 7.2 has no bxCAN model, so the board's one bus is
 * the PIL link on USART1 (hal/pil/fja_pil402_link.h, fja_hal_pil402.h):
 * for every DOWN frame the main loop loads its CAN frames into the port's
 * receive ring and, for a TICK, pends the TIM4 interrupt (the tick runs in
 * its handler, on its stack, as on the board), then answers with an UP
 * frame carrying the 11-bit frames the firmware sent.  A RESET starts the
 * application and the drive's start-up afresh; the start-up's SDO
 * exchanges run in SETUP frames, before the first tick.
 *
 * The application's configuration is fja_board_cia402_pil_params (QEMU's
 * flash is a ROM: no parameter store), adjusted for the drive by
 * fja_board_cia402_app_cfg.  Skipped as in main_pil.c: the RCC, the IWDG,
 * the tick timer (the host's frames set the pace, lock-step).
 */
#include <stddef.h>

#include "fja_app.h"
#include "fja_board.h"
#include "fja_board_cia402.h"
#include "fja_board_drive_cfg.h"
#include "fja_board_hw.h"
#include "fja_board_pil.h"
#include "fja_hal_cia402_cfg.h"
#include "fja_hal_pil402.h"
#include "fja_pil402_link.h"

/* The command protocol's node id of this joint. */
#define CMD_NODE 1u

static fja_app_cfg_t app_cfg;
static fja_app_t app;
static fja_hal_pil402_t port;
static fja_board_cia402_t drive;
static fja_board_t board;
static fja_pil402_rx_t rx;
static fja_hal_cia402_cfg_t dcfg;

static void start(void)
{
    fja_board_active = NULL;
    fja_hal_pil402_init(&port);
    int rc = fja_board_cia402_init(&drive, &dcfg, fja_hal_pil402_port(&port), CMD_NODE);
    if (rc != FJA_OK) {
        fja_board_park(FJA_BOARD_FAIL_SENSE, rc);
    }
    fja_board_cia402_pil_params(&app_cfg);
    fja_board_cia402_app_cfg(&app_cfg, &dcfg, CMD_NODE);
    rc = fja_app_init(&app, &app_cfg);
    if (rc != 0) {
        fja_board_park(FJA_BOARD_FAIL_APP, rc);
    }
    fja_board_cia402_attach(&drive, &app);
    fja_board_bind_tick(&board, &app, &drive.hal, true);
    fja_board_set_step_hooks(&board, &fja_board_cia402_hooks, &drive);
    (void)fja_board_cia402_start(&drive); /* a refused send shows as phase FAILED */
}

static void reply(void)
{
    const fja_app_telemetry_t *tel = fja_app_telemetry(&app);
    const fja_hal_cia402_t *d = &drive.part;
    static fja_pil402_up_t up;
    up = (fja_pil402_up_t){
        .flags = (uint8_t)((d->fault_output ? FJA_PIL402_UP_FAULT_OUTPUT : 0u) |
                           (board.overrun_fault ? FJA_PIL402_UP_OVERRUN_FAULT : 0u)),
        .phase = (uint8_t)fja_hal_cia402_phase(d),
        .fault_cause = (uint8_t)d->fault.cause,
        .status = tel->ctrl.status,
        .fault = tel->ctrl.fault,
        .tick_instr = board.last_cycles,
        .ticks = board.ticks,
        .current_a = d->current_a,
    };
    fja_hal_pil402_take(&port, &up);
    static uint8_t buf[FJA_PIL402_MAX_LEN];
    const size_t n = fja_pil402_encode_up(&up, buf);
    fja_board_pil_send(buf, n);
}

int main(void)
{
    fja_board_pil_boot();
    fja_hal_cia402_cfg_err_t why = FJA_HAL_CIA402_CFG_OK;
    const int crc =
        fja_hal_cia402_cfg_parse(fja_board_drive_cfg, sizeof fja_board_drive_cfg, &dcfg, &why);
    if (crc != FJA_OK) {
        fja_board_park(FJA_BOARD_FAIL_SENSE, -(int32_t)why);
    }
    fja_pil402_rx_init(&rx, FJA_PIL402_SYNC_DOWN);
    start();
    fja_board_pil_listen();
    /* Hello: the host sends nothing before this frame (main_pil.c). */
    reply();
    static fja_pil402_down_t d;
    for (;;) {
        if (!fja_pil402_rx_feed(&rx, fja_board_pil_next())) {
            continue;
        }
        if (!fja_pil402_decode_down(rx.buf, rx.need, &d)) {
            continue;
        }
        if (d.kind == FJA_PIL402_RESET) {
            start();
        } else if (d.kind == FJA_PIL402_SETUP) {
            fja_hal_pil402_load(&port, &d);
            (void)fja_board_cia402_service(&drive, 0u);
        } else {
            fja_hal_pil402_load(&port, &d);
            fja_board_irq_pend(STM32_IRQ_TIM4); /* the tick runs here, in the handler */
        }
        reply();
    }
}
