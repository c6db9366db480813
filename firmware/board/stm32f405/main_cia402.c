// SPDX-License-Identifier: Apache-2.0
/*
 * main_cia402.c - the board image with a CiA 402 drive in place of the
 * local encoders and PWM (fja_board_cia402.h, docs/cia402.md).
 *
 * Boot as main_board.c (clock tree, pins, the application's configuration
 * from flash sectors 1 and 2, else the board's defaults and a latched
 * PARAMS fault), then: the drive configuration linked into the image
 * (fja_board_drive_cfg.h, eds2cfg.py's binary, its CRC and mapping checked
 * by fja_hal_cia402_cfg_parse; a refused one parks the board with
 * FJA_BOARD_FAIL_SENSE and the reason's negative number), the
 * application's encoders and declared delay set for the drive
 * (fja_board_cia402_app_cfg), the application, hal/cia402 on bxCAN1 at
 * 1 Mbit/s, the board tick with the step hooks, the drive's start-up
 * (NMT reset communication, identity check, PDO mapping by SDO, NMT start:
 * one SDO step per tick), the watchdog, then the 1 kHz TIM4 interrupt.
 *
 * One bus (CAN1, PB8/PB9 as on the board image) carries both protocols
 * under the identifier plan: the command protocol in 29-bit frames
 * (filters for this node and the broadcast node, as main_board.c), CANopen
 * in 11-bit ones (a filter for every 11-bit identifier of the drive's node:
 * EMCY, TPDOs, SDO answers, heartbeat).  The transmit mailboxes go out in
 * request order (MCR.TXFP), so that the RPDO of a tick leaves before the
 * SYNC that applies it.  TIM1, TIM3, SPI1 and the enable line PB0 are not
 * driven (PB0 stays low: no local amplifier is enabled).
 *
 * The parameter save window (fja_board_params.h) masks the tick, so no SYNC
 * goes out during an erase: its drive_off sends one RPDO with the power
 * state machine's goal DISABLE and the target torque 0, and a SYNC that
 * applies it, before the window opens.
 */
#include <stddef.h>

#include "fja_app.h"
#include "fja_board.h"
#include "fja_board_boot.h"
#include "fja_board_cia402.h"
#include "fja_board_clock.h"
#include "fja_board_drive_cfg.h"
#include "fja_board_hw.h"
#include "fja_board_params.h"
#include "fja_bxcan.h"
#include "fja_can_proto.h"
#include "fja_hal_cia402_cfg.h"
#include "fja_params.h"
#include "fja_stm32_flash.h"

static fja_app_cfg_t app_cfg;
static fja_app_t app;
static fja_bxcan_t can;
static fja_board_cia402_t drive;
static fja_board_t board;
static fja_stm32_flash_t flash;
static fja_params_store_t store;
static fja_app_cfg_t staged;
static fja_hal_cia402_cfg_t dcfg;
static fja_bxcan_cfg_t ccfg;

/* The save window's power stage: the drive, disabled by one RPDO and the
 * SYNC that applies it (the tick is masked during the save). */
static void drive_off(void *arg)
{
    fja_board_cia402_t *b = arg;
    const fja_hal_sense_t s = fja_hal_cia402_sense(&b->part);
    (void)s.api->set_current(s.ctx, 0.0f);
    s.api->set_fault_output(s.ctx, true);
    if (fja_hal_cia402_phase(&b->part) == FJA_HAL_CIA402_RUNNING) {
        (void)fja_hal_cia402_send_rpdo(&b->part);
        (void)fja_hal_cia402_sync(&b->part, b->cycles * (uint64_t)b->part.cfg.sync_period_us);
    }
}

void CAN1_RX0_IRQHandler(void);
void CAN1_RX0_IRQHandler(void)
{
    fja_bxcan_rx_isr(&can);
}

void CAN1_SCE_IRQHandler(void);
void CAN1_SCE_IRQHandler(void)
{
    fja_bxcan_sce_isr(&can);
}

int main(void)
{
    fja_board_boot();
    const fja_params_boot_t boot = fja_board_boot_params(&flash, &store, &app_cfg);

    fja_hal_cia402_cfg_err_t why = FJA_HAL_CIA402_CFG_OK;
    if (fja_hal_cia402_cfg_parse(fja_board_drive_cfg, sizeof fja_board_drive_cfg, &dcfg, &why) !=
        FJA_OK) {
        fja_board_park(FJA_BOARD_FAIL_SENSE, -(int32_t)why);
    }
    fja_board_cia402_app_cfg(&app_cfg, &dcfg, app_cfg.can_node_id);

    /* the controller's configuration, static and set field by field: off
     * the thread stack, whose deepest path is this function's boot */
    ccfg.regs = STM32_CAN1;
    ccfg.pclk_hz = FJA_BOARD_APB1_HZ;
    ccfg.bitrate_bps = FJA_BOARD_CAN_BPS;
    /* the command protocol (29-bit) for this node and the broadcast node;
     * CANopen (11-bit): every function code of the drive's node */
    ccfg.filters[0] = (fja_bxcan_filter_t){.id = FJA_CAN_CMD_PREFIX | app_cfg.can_node_id,
                                           .mask = FJA_CAN_PREFIX_MASK | FJA_CAN_NODE_MASK,
                                           .extended = true};
    ccfg.filters[1] = (fja_bxcan_filter_t){.id = FJA_CAN_CMD_PREFIX | FJA_CAN_NODE_BROADCAST,
                                           .mask = FJA_CAN_PREFIX_MASK | FJA_CAN_NODE_MASK,
                                           .extended = true};
    ccfg.filters[2] = (fja_bxcan_filter_t){.id = dcfg.node_id, .mask = 0x07Fu, .extended = false};
    ccfg.n_filters = 3u;
    ccfg.wait_loops = 100000u;
    ccfg.urgent = fja_board_can_urgent;
    ccfg.urgent_arg = &app_cfg;
    int rc = fja_bxcan_init(&can, &ccfg);
    if (rc == FJA_OK) {
        /* transmit in request order: the RPDO before the SYNC */
        STM32_CAN1->MCR |= STM32_CAN_MCR_TXFP;
        rc = fja_bxcan_restart(&can);
    }
    if (rc != FJA_OK) {
        fja_board_park(FJA_BOARD_FAIL_CAN, rc);
    }
    fja_hal_t bus;
    fja_bxcan_bind(&can, &bus.can);
    rc = fja_board_cia402_init(&drive, &dcfg, bus.can, app_cfg.can_node_id);
    if (rc != FJA_OK) {
        fja_board_park(FJA_BOARD_FAIL_SENSE, rc);
    }
    rc = fja_app_init(&app, &app_cfg);
    if (rc != 0) {
        fja_board_park(FJA_BOARD_FAIL_APP, rc);
    }
    fja_board_cia402_attach(&drive, &app);

    fja_board_bind_tick(&board, &app, &drive.hal, true);
    fja_board_set_step_hooks(&board, &fja_board_cia402_hooks, &drive);
    fja_board_boot_attach(&app, &board, boot, &store, &staged);
    const fja_board_save_ops_t save_ops = fja_board_save_ops(drive_off, &drive);
    (void)fja_board_cia402_start(&drive); /* a refused send shows as phase FAILED */
    fja_board_start_tick();
    for (;;) {
        if (!fja_board_params_service(&app, &save_ops)) {
            __asm__ volatile("wfi");
        }
    }
}
