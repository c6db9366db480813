// SPDX-License-Identifier: Apache-2.0
/*
 * fja_hal_pil.c - sensing/actuation and CAN parts fed by the PIL link (see the header).
 */
#include "fja_hal_pil.h"

#include <math.h>
#include <stddef.h>

void fja_hal_pil_init(fja_hal_pil_t *p, uint32_t tick_us)
{
    *p = (fja_hal_pil_t){.tick_us = tick_us, .fault_output = true};
    fja_can_ring_reset(&p->rx);
}

void fja_hal_pil_load(fja_hal_pil_t *p, const fja_pil_down_t *d)
{
    p->time_us += p->tick_us;
    p->motor = (fja_hal_encoder_t){.raw = d->motor_raw,
                                   .seq = d->motor_seq,
                                   .valid = (d->flags & FJA_PIL_DOWN_MOTOR_VALID) != 0u,
                                   .latch_us = p->time_us};
    p->joint = (fja_hal_encoder_t){.raw = d->joint_raw,
                                   .seq = d->joint_seq,
                                   .valid = (d->flags & FJA_PIL_DOWN_JOINT_VALID) != 0u,
                                   .latch_us = p->time_us};
    for (unsigned i = 0u; i < d->n_can && i < FJA_PIL_MAX_CAN; i++) {
        (void)fja_can_ring_push(&p->rx, &d->can[i]);
    }
}

static int read_encoders(void *ctx, fja_hal_encoder_t *motor, fja_hal_encoder_t *joint)
{
    const fja_hal_pil_t *p = ctx;
    *motor = p->motor;
    *joint = p->joint;
    return FJA_OK;
}

static int set_current(void *ctx, float current_a)
{
    fja_hal_pil_t *p = ctx;
    if (!isfinite(current_a)) {
        p->current_a = 0.0f;
        p->current_rejected = true;
        return FJA_ERR_HAL_ARG;
    }
    p->current_a = current_a;
    p->current_rejected = false;
    return FJA_OK;
}

static void set_fault_output(void *ctx, bool active)
{
    fja_hal_pil_t *p = ctx;
    p->fault_output = active;
}

static int can_send(void *ctx, const fja_hal_can_frame_t *frame)
{
    fja_hal_pil_t *p = ctx;
    (void)frame;
    p->tx_frames++;
    return FJA_OK;
}

static int can_receive(void *ctx, fja_hal_can_frame_t *frame)
{
    fja_hal_pil_t *p = ctx;
    return fja_can_ring_pop(&p->rx, frame) ? FJA_OK : FJA_ERR_HAL_EMPTY;
}

static int can_status(void *ctx, fja_hal_can_status_t *st)
{
    const fja_hal_pil_t *p = ctx;
    *st = (fja_hal_can_status_t){.state = FJA_HAL_CAN_ERROR_ACTIVE, .rx_overruns = p->rx.overruns};
    return FJA_OK;
}

static uint64_t now_us(void *ctx)
{
    const fja_hal_pil_t *p = ctx;
    return p->time_us;
}

static const fja_hal_sense_api_t pil_sense = {
    .read_encoders = read_encoders,
    .set_current = set_current,
    .set_fault_output = set_fault_output,
};
static const fja_hal_can_api_t pil_can = {
    .send = can_send,
    .receive = can_receive,
    .status = can_status,
};
static const fja_hal_clock_api_t pil_clock = {.now_us = now_us};

void fja_hal_pil_bind(fja_hal_pil_t *p, fja_hal_t *hal)
{
    hal->sense = (fja_hal_sense_t){.api = &pil_sense, .ctx = p};
    hal->can = (fja_hal_can_t){.api = &pil_can, .ctx = p};
    hal->clock = (fja_hal_clock_t){.api = &pil_clock, .ctx = p};
}
