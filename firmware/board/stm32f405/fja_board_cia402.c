// SPDX-License-Identifier: Apache-2.0
/*
 * fja_board_cia402.c - the board's sensing and actuation over a CiA 402
 * drive (see fja_board_cia402.h).
 */
#include "fja_board_cia402.h"

#include <stddef.h>

#include "fja_can_proto.h"

/* The application's receive side: the command ring; sends and the bus
 * state are the board's port's, sends within the tick's share
 * (FJA_BOARD_CIA402_APP_FRAMES): a further one is refused FULL, as a port
 * whose queue is full refuses it, so that the RPDO1 and SYNC sent after the
 * step find room. */
static int cmd_send(void *ctx, const fja_hal_can_frame_t *frame)
{
    fja_board_cia402_t *b = ctx;
    if (b->app_frames >= FJA_BOARD_CIA402_APP_FRAMES) {
        b->app_refused++;
        return FJA_ERR_HAL_FULL;
    }
    const int rc = b->bus.api->send(b->bus.ctx, frame);
    if (rc == FJA_OK) {
        b->app_frames++;
    }
    return rc;
}

static int cmd_receive(void *ctx, fja_hal_can_frame_t *frame)
{
    fja_board_cia402_t *b = ctx;
    return fja_can_ring_pop(&b->cmd, frame) ? FJA_OK : FJA_ERR_HAL_EMPTY;
}

static int cmd_status(void *ctx, fja_hal_can_status_t *status)
{
    const fja_board_cia402_t *b = ctx;
    const int rc = b->bus.api->status(b->bus.ctx, status);
    status->rx_overruns += b->cmd_dropped + b->cmd.overruns;
    return rc;
}

static const fja_hal_can_api_t k_cmd_api = {
    .send = cmd_send, .receive = cmd_receive, .status = cmd_status};

static uint64_t cycle_now_us(void *ctx)
{
    const fja_board_cia402_t *b = ctx;
    return b->cycles * (uint64_t)b->part.cfg.sync_period_us;
}

static const fja_hal_clock_api_t k_clock_api = {.now_us = cycle_now_us};

void fja_board_cia402_app_cfg(fja_app_cfg_t *cfg, const fja_hal_cia402_cfg_t *dcfg, uint8_t node)
{
    cfg->can_node_id = node;
    cfg->motor_enc = (fja_enc_cfg_t){.modulus = FJA_ENC_MODULUS_MAX,
                                     .counts_per_rev = (float)dcfg->motor_cpr * dcfg->gear_ratio,
                                     .direction = 1,
                                     .zero_counts = cfg->motor_enc.zero_counts};
    cfg->joint_enc = (fja_enc_cfg_t){.modulus = dcfg->joint_cpr,
                                     .counts_per_rev = (float)dcfg->joint_cpr,
                                     .direction = 1,
                                     .zero_counts = cfg->joint_enc.zero_counts};
    cfg->ctrl.design.delay_ticks = (uint8_t)fja_hal_cia402_delay_ticks();
    /* the drive's position values, not the board's AS5047P: whether they
     * carry reading noise is the drive's (docs/safety.md, "Stuck encoders") */
    cfg->joint_stuck_readings = 0u;
}

void fja_board_cia402_pil_params(fja_app_cfg_t *cfg)
{
    fja_app_cfg_default(cfg);
    cfg->telemetry_div = 10u;
    cfg->command_timeout_ticks = 100u;
}

int fja_board_cia402_init(fja_board_cia402_t *b, const fja_hal_cia402_cfg_t *dcfg,
                          fja_hal_can_t bus, uint8_t node)
{
    if (b == NULL || dcfg == NULL || bus.api == NULL || bus.api->send == NULL ||
        bus.api->receive == NULL || bus.api->status == NULL) {
        return FJA_ERR_HAL_ARG;
    }
    *b = (fja_board_cia402_t){.bus = bus, .node = node};
    fja_can_ring_reset(&b->cmd);
    const int rc = fja_hal_cia402_init(&b->part, dcfg, bus);
    if (rc != FJA_OK) {
        return rc;
    }
    b->hal.sense = fja_hal_cia402_sense(&b->part);
    b->hal.can = (fja_hal_can_t){.api = &k_cmd_api, .ctx = b};
    b->hal.clock = (fja_hal_clock_t){.api = &k_clock_api, .ctx = b};
    return FJA_OK;
}

void fja_board_cia402_attach(fja_board_cia402_t *b, fja_app_t *app)
{
    b->app = app;
}

int fja_board_cia402_start(fja_board_cia402_t *b)
{
    return fja_hal_cia402_start(&b->part);
}

static void command_frame(fja_board_cia402_t *b, const fja_hal_can_frame_t *f)
{
    if (!fja_can_is_proto_id(f)) {
        return;
    }
    const uint32_t to = f->id & FJA_CAN_NODE_MASK;
    if (to != b->node && to != FJA_CAN_NODE_BROADCAST) {
        return; /* the acceptance filter a controller applies */
    }
    if (!f->rtr && fja_can_function_of(f) == FJA_CAN_FN_CLEAR_FAULT) {
        (void)fja_hal_cia402_clear_fault(&b->part);
    }
    if (fja_can_is_stop(f, b->node)) {
        /* a stop supersedes what waits before it */
        b->cmd_dropped += fja_can_ring_drop_before(&b->cmd, fja_can_ring_pushed(&b->cmd));
    }
    (void)fja_can_ring_push(&b->cmd, f); /* a full ring counts it in overruns */
}

void fja_board_cia402_take_frames(fja_board_cia402_t *b)
{
    fja_hal_can_frame_t f;
    /* bounded: one ring's worth and the controller's FIFO per tick */
    for (unsigned n = 0u; n < FJA_CAN_RING_LEN + 8u; n++) {
        if (b->bus.api->receive(b->bus.ctx, &f) != FJA_OK) {
            break;
        }
        if (f.extended) {
            command_frame(b, &f);
        } else if (fja_hal_cia402_on_frame(&b->part, &f) == FJA_HAL_CIA402_FRAME_TAKEN) {
            b->drive_frames++;
        } else {
            b->other_frames++;
        }
    }
}

bool fja_board_cia402_before_step(void *arg)
{
    fja_board_cia402_t *b = arg;
    b->app_frames = 0u; /* the last tick's frames have left (header comment) */
    fja_board_cia402_take_frames(b);
    const fja_hal_cia402_phase_t ph = fja_hal_cia402_phase(&b->part);
    b->stepped = ph == FJA_HAL_CIA402_RUNNING && b->part.cycle_open;
    if (b->stepped) {
        b->cycles++;
    }
    return b->stepped || ph == FJA_HAL_CIA402_FAILED;
}

static void next_sync(fja_board_cia402_t *b)
{
    if (fja_hal_cia402_phase(&b->part) == FJA_HAL_CIA402_RUNNING && !b->part.cycle_open) {
        (void)fja_hal_cia402_sync(&b->part,
                                  (b->cycles + 1u) * (uint64_t)b->part.cfg.sync_period_us);
    }
}

void fja_board_cia402_after_step(void *arg)
{
    fja_board_cia402_t *b = arg;
    if (b->stepped) {
        /* DISABLED means the drive is not in operation enabled */
        const bool run =
            b->app != NULL && fja_app_telemetry(b->app)->ctrl.mode != FJA_MODE_DISABLED;
        fja_hal_cia402_allow_enable(&b->part, run);
        (void)fja_hal_cia402_send_rpdo(&b->part);
        b->stepped = false;
    }
    const uint32_t ms = b->part.cfg.sync_period_us / 1000u;
    (void)fja_hal_cia402_step(&b->part, ms == 0u ? 1u : ms);
    next_sync(b);
}

const fja_board_step_hooks_t fja_board_cia402_hooks = {
    .before_step = fja_board_cia402_before_step,
    .after_step = fja_board_cia402_after_step,
};

fja_hal_cia402_phase_t fja_board_cia402_service(fja_board_cia402_t *b, uint32_t elapsed_ms)
{
    fja_board_cia402_take_frames(b);
    const fja_hal_cia402_phase_t ph = fja_hal_cia402_step(&b->part, elapsed_ms);
    next_sync(b);
    return ph;
}
