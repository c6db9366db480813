// SPDX-License-Identifier: Apache-2.0
/*
 * main_board.c - the flashed image of the reference board.
 *
 * Boot: clock tree (HSE -> 168 MHz; a crystal that does not start parks
 * the board, fja_board_fail_reason = FJA_BOARD_FAIL_HSE), pins, the
 * configuration from flash sectors 1 and 2 (fja_board_params.h: the newest
 * valid A/B record, else the board's defaults and a latched PARAMS fault),
 * the application, the HAL parts (TIM3 + SPI1 encoders, the joint's
 * AS5047P or BiSS-C as joint_enc.modulus says,
 * TIM1 PWM current set value, PB0 enable line, bxCAN at 1 Mbit/s, TIM2
 * microsecond clock), the board tick, the watchdog, then the 1 kHz TIM4
 * interrupt.  CAN1 RX0, its error interrupt and the tick share one
 * priority, none preempting another (fja_board_hw.h).  Thread mode sleeps,
 * and runs a pending PARAM_SAVE in the save window of
 * fja_board_params_service (tick masked, drive off, watchdog stretched).
 */
#include <stddef.h>

#include "fja_app.h"
#include "fja_board.h"
#include "fja_board_boot.h"
#include "fja_board_clock.h"
#include "fja_board_hw.h"
#include "fja_board_joint.h"
#include "fja_board_params.h"
#include "fja_can_proto.h"
#include "fja_compiler.h"
#include "fja_bxcan.h"
#include "fja_hal_stm32_sense.h"
#include "fja_params.h"
#include "fja_stm32_flash.h"

static fja_app_cfg_t app_cfg;
static fja_app_t app;
static fja_bxcan_t can;
static fja_stm32_sense_t sense;
static fja_stm32_clock_t clock_us;
static fja_board_t board;
static fja_stm32_flash_t flash;
static fja_params_store_t store;
static fja_app_cfg_t staged;

/* The save window's power stage: the board's own sensing/actuation part,
 * under the guard (fja_board.h). */
static void drive_off(void *arg)
{
    const fja_hal_sense_t *s = arg;
    (void)s->api->set_current(s->ctx, 0.0f);
    s->api->set_fault_output(s->ctx, true);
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

/* The HAL parts on the application's configuration, and the board tick
 * over them; its locals (the parts' configurations, the bxCAN filter
 * table) live only while it runs. */
static FJA_NOINLINE void start_parts(void)
{
    fja_hal_t hw;
    fja_stm32_clock_init(&clock_us, STM32_TIM2, FJA_BOARD_TIM_APB1_HZ);
    fja_stm32_clock_bind(&clock_us, &hw.clock);
    fja_stm32_sense_cfg_t scfg = {
        .enc_tim = STM32_TIM3,
        .spi = STM32_SPI1,
        .cs_port = STM32_GPIOA,
        .cs_pin = 4u,
        .pwm_tim = STM32_TIM1,
        .pwm_period = FJA_BOARD_TIM_APB2_HZ / 20000u,
        .en_port = STM32_GPIOB,
        .en_pin = 0u,
        .current_full_scale_a = FJA_BOARD_AMP_FULL_SCALE_A,
        .spi_wait_loops = 1000u,
        .clock = &clock_us,
    };
    /* The joint encoder follows the configuration's joint_enc.modulus; one
     * the board cannot read leaves every joint reading invalid, so the
     * application faults and a host can correct the parameter over CAN. */
    (void)fja_board_joint_encoder(&app_cfg.joint_enc, &scfg);
    const int src = fja_stm32_sense_init(&sense, &scfg);
    if (src != FJA_OK) {
        fja_board_park(FJA_BOARD_FAIL_SENSE, src);
    }
    fja_stm32_sense_bind(&sense, &hw.sense);
    const fja_bxcan_cfg_t ccfg = {.regs = STM32_CAN1,
                                  .pclk_hz = FJA_BOARD_APB1_HZ,
                                  .bitrate_bps = FJA_BOARD_CAN_BPS,
                                  /* this node's command-protocol frames and the broadcast node's,
                                   * any function (fja_can_proto.h, 29-bit); CANopen's 11-bit
                                   * traffic and the drive link never reach the ring */
                                  .filters = {{.id = FJA_CAN_CMD_PREFIX | app_cfg.can_node_id,
                                               .mask = FJA_CAN_PREFIX_MASK | FJA_CAN_NODE_MASK,
                                               .extended = true},
                                              {.id = FJA_CAN_CMD_PREFIX | FJA_CAN_NODE_BROADCAST,
                                               .mask = FJA_CAN_PREFIX_MASK | FJA_CAN_NODE_MASK,
                                               .extended = true}},
                                  .n_filters = 2u,
                                  .wait_loops = 100000u,
                                  /* a stop overtakes a full receive ring (fja_bxcan.h) */
                                  .urgent = fja_board_can_urgent,
                                  .urgent_arg = &app_cfg};
    const int brc = fja_bxcan_init(&can, &ccfg);
    if (brc != FJA_OK) {
        fja_board_park(FJA_BOARD_FAIL_CAN, brc);
    }
    fja_bxcan_bind(&can, &hw.can);
    fja_board_bind_tick(&board, &app, &hw, true);
}

int main(void)
{
    fja_board_boot();
    const fja_params_boot_t boot = fja_board_boot_params(&flash, &store, &app_cfg);
    const int arc = fja_app_init(&app, &app_cfg);
    if (arc != 0) {
        fja_board_park(FJA_BOARD_FAIL_APP, arc);
    }
    start_parts();
    fja_board_boot_attach(&app, &board, boot, &store, &staged);
    const fja_board_save_ops_t save_ops = fja_board_save_ops(drive_off, &board.inner);
    fja_board_start_tick();
    for (;;) {
        if (!fja_board_params_service(&app, &save_ops)) {
            __asm__ volatile("wfi"); /* a SAVE accepted meanwhile waits for the next tick */
        }
    }
}
