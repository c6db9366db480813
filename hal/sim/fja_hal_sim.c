// SPDX-License-Identifier: Apache-2.0
/*
 * fja_hal_sim.c - HAL backend of the host plant simulator (see fja_hal_sim.h).
 */
#include "fja_hal_sim.h"

#include <math.h>
#include <stddef.h>

static void queue_clear(fja_hal_sim_queue_t *q)
{
    q->head = 0u;
    q->count = 0u;
    q->dropped = 0u;
}

static int queue_push(fja_hal_sim_queue_t *q, const fja_hal_can_frame_t *f)
{
    if (q->count >= FJA_HAL_SIM_CAN_QUEUE_LEN) {
        q->dropped++;
        return FJA_ERR_HAL_FULL;
    }
    q->frames[(q->head + q->count) % FJA_HAL_SIM_CAN_QUEUE_LEN] = *f;
    q->count++;
    return FJA_OK;
}

static int queue_pop(fja_hal_sim_queue_t *q, fja_hal_can_frame_t *f)
{
    if (q->count == 0u) {
        return FJA_ERR_HAL_EMPTY;
    }
    *f = q->frames[q->head];
    q->head = (q->head + 1u) % FJA_HAL_SIM_CAN_QUEUE_LEN;
    q->count--;
    return FJA_OK;
}

static bool frame_ok(const fja_hal_can_frame_t *f)
{
    const uint32_t id_max = f->extended ? 0x1FFFFFFFu : 0x7FFu;
    return f->dlc <= 8u && f->id <= id_max;
}

int fja_hal_sim_init(fja_hal_sim_t *hal, sim_plant_t *plant, uint32_t tick_us)
{
    if (hal == NULL || plant == NULL || tick_us == 0u) {
        return FJA_ERR_HAL_ARG;
    }
    *hal = (fja_hal_sim_t){.plant = plant, .tick_us = tick_us};
    hal->can_status = (fja_hal_can_status_t){.state = FJA_HAL_CAN_ERROR_ACTIVE};
    queue_clear(&hal->rx);
    queue_clear(&hal->tx);
    uint32_t m_raw;
    uint32_t j_raw;
    sim_plant_encoders(plant, &m_raw, &j_raw);
    hal->motor = (fja_hal_encoder_t){.raw = m_raw, .seq = 0u, .valid = true};
    hal->joint = (fja_hal_encoder_t){.raw = j_raw, .seq = 0u, .valid = true};
    hal->ready = true;
    return FJA_OK;
}

static void latch_one(fja_hal_encoder_t *e, fja_hal_sim_enc_fault_t fault, uint32_t raw,
                      uint64_t time_us)
{
    if (fault == FJA_HAL_SIM_ENC_FROZEN) {
        return; /* raw, seq and latch time keep their last values */
    }
    e->raw = raw;
    e->latch_us = time_us;
    e->seq = (uint16_t)(e->seq + 1u);
    e->valid = (fault != FJA_HAL_SIM_ENC_INVALID);
}

void fja_hal_sim_latch(fja_hal_sim_t *hal)
{
    uint32_t m_raw;
    uint32_t j_raw;
    /* Always draw the plant's reading, so noise sequences do not depend on faults. */
    sim_plant_encoders(hal->plant, &m_raw, &j_raw);
    hal->time_us += hal->tick_us;
    latch_one(&hal->motor, hal->motor_fault, m_raw, hal->time_us);
    latch_one(&hal->joint, hal->joint_fault, j_raw, hal->time_us);
}

float fja_hal_sim_applied_current(const fja_hal_sim_t *hal)
{
    return hal->fault_output ? 0.0f : hal->current_cmd_a;
}

int fja_hal_sim_inject_rx(fja_hal_sim_t *hal, const fja_hal_can_frame_t *frame)
{
    if (hal == NULL || frame == NULL || !frame_ok(frame)) {
        return FJA_ERR_HAL_ARG;
    }
    return queue_push(&hal->rx, frame);
}

int fja_hal_sim_take_tx(fja_hal_sim_t *hal, fja_hal_can_frame_t *frame)
{
    if (hal == NULL || frame == NULL) {
        return FJA_ERR_HAL_ARG;
    }
    return queue_pop(&hal->tx, frame);
}

uint32_t fja_hal_sim_drain_tx(fja_hal_sim_t *hal)
{
    const uint32_t n = hal->tx.count;
    hal->tx.head = 0u;
    hal->tx.count = 0u;
    return n;
}

void fja_hal_sim_set_encoder_fault(fja_hal_sim_t *hal, fja_hal_sim_enc_t which,
                                   fja_hal_sim_enc_fault_t fault)
{
    if (which == FJA_HAL_SIM_ENC_MOTOR) {
        hal->motor_fault = fault;
    } else {
        hal->joint_fault = fault;
    }
}

void fja_hal_sim_set_read_error(fja_hal_sim_t *hal, bool fail)
{
    hal->read_error = fail;
}

void fja_hal_sim_set_can_status(fja_hal_sim_t *hal, const fja_hal_can_status_t *status)
{
    hal->can_status = *status;
}

/* ---- the three parts (fja_hal_sense.h, fja_hal_can.h, fja_hal_clock.h) ---- */

static int sim_read_encoders(void *ctx, fja_hal_encoder_t *motor, fja_hal_encoder_t *joint)
{
    fja_hal_sim_t *hal = ctx;
    if (hal == NULL || motor == NULL || joint == NULL) {
        return FJA_ERR_HAL_ARG;
    }
    if (!hal->ready) {
        return FJA_ERR_HAL_NOT_READY;
    }
    *motor = hal->motor;
    *joint = hal->joint;
    if (hal->read_error) {
        motor->valid = false;
        joint->valid = false;
        return FJA_ERR_HAL_IO;
    }
    return FJA_OK;
}

static int sim_set_current(void *ctx, float current_a)
{
    fja_hal_sim_t *hal = ctx;
    if (hal == NULL) {
        return FJA_ERR_HAL_ARG;
    }
    if (!hal->ready) {
        return FJA_ERR_HAL_NOT_READY;
    }
    hal->set_current_calls++;
    if (!isfinite(current_a)) {
        hal->current_cmd_a = 0.0f;
        hal->set_current_rejected++;
        return FJA_ERR_HAL_ARG;
    }
    /* The hardware limit is the plant's own clamp (sim_plant_step). */
    hal->current_cmd_a = current_a;
    return FJA_OK;
}

static uint64_t sim_now_us(void *ctx)
{
    const fja_hal_sim_t *hal = ctx;
    return hal == NULL ? 0u : hal->time_us;
}

static int sim_can_send(void *ctx, const fja_hal_can_frame_t *frame)
{
    fja_hal_sim_t *hal = ctx;
    if (hal == NULL || frame == NULL || !frame_ok(frame)) {
        return FJA_ERR_HAL_ARG;
    }
    if (!hal->ready) {
        return FJA_ERR_HAL_NOT_READY;
    }
    return queue_push(&hal->tx, frame);
}

static int sim_can_receive(void *ctx, fja_hal_can_frame_t *frame)
{
    fja_hal_sim_t *hal = ctx;
    if (hal == NULL || frame == NULL) {
        return FJA_ERR_HAL_ARG;
    }
    if (!hal->ready) {
        return FJA_ERR_HAL_NOT_READY;
    }
    return queue_pop(&hal->rx, frame);
}

static void sim_set_fault_output(void *ctx, bool active)
{
    fja_hal_sim_t *hal = ctx;
    if (hal != NULL) {
        hal->fault_output = active;
    }
}

static int sim_can_status(void *ctx, fja_hal_can_status_t *status)
{
    const fja_hal_sim_t *hal = ctx;
    if (hal == NULL || status == NULL) {
        return FJA_ERR_HAL_ARG;
    }
    *status = hal->can_status;
    return FJA_OK;
}

static const fja_hal_sense_api_t sense_api = {
    .read_encoders = sim_read_encoders,
    .set_current = sim_set_current,
    .set_fault_output = sim_set_fault_output,
};
static const fja_hal_can_api_t can_api = {
    .send = sim_can_send,
    .receive = sim_can_receive,
    .status = sim_can_status,
};
static const fja_hal_clock_api_t clock_api = {.now_us = sim_now_us};

fja_hal_sense_t fja_hal_sim_sense(fja_hal_sim_t *sim)
{
    return (fja_hal_sense_t){.api = &sense_api, .ctx = sim};
}

fja_hal_can_t fja_hal_sim_can(fja_hal_sim_t *sim)
{
    return (fja_hal_can_t){.api = &can_api, .ctx = sim};
}

fja_hal_clock_t fja_hal_sim_clock(fja_hal_sim_t *sim)
{
    return (fja_hal_clock_t){.api = &clock_api, .ctx = sim};
}

void fja_hal_sim_bind(fja_hal_sim_t *sim, fja_hal_t *hal)
{
    *hal = (fja_hal_t){
        .sense = fja_hal_sim_sense(sim),
        .can = fja_hal_sim_can(sim),
        .clock = fja_hal_sim_clock(sim),
    };
}
