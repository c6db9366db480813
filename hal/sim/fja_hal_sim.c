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
        return FJA_HAL_ERR_FULL;
    }
    q->frames[(q->head + q->count) % FJA_HAL_SIM_CAN_QUEUE_LEN] = *f;
    q->count++;
    return FJA_HAL_OK;
}

static int queue_pop(fja_hal_sim_queue_t *q, fja_hal_can_frame_t *f)
{
    if (q->count == 0u) {
        return FJA_HAL_ERR_EMPTY;
    }
    *f = q->frames[q->head];
    q->head = (q->head + 1u) % FJA_HAL_SIM_CAN_QUEUE_LEN;
    q->count--;
    return FJA_HAL_OK;
}

static bool frame_ok(const fja_hal_can_frame_t *f)
{
    const uint32_t id_max = f->extended ? 0x1FFFFFFFu : 0x7FFu;
    return f->dlc <= 8u && f->id <= id_max;
}

int fja_hal_sim_init(fja_hal_t *hal, sim_plant_t *plant, uint32_t tick_us)
{
    if (hal == NULL || plant == NULL || tick_us == 0u) {
        return FJA_HAL_ERR_ARG;
    }
    *hal = (struct fja_hal){.plant = plant, .tick_us = tick_us};
    queue_clear(&hal->rx);
    queue_clear(&hal->tx);
    uint32_t m_raw;
    uint32_t j_raw;
    sim_plant_encoders(plant, &m_raw, &j_raw);
    hal->motor = (fja_hal_encoder_t){.raw = m_raw, .seq = 0u, .valid = true};
    hal->joint = (fja_hal_encoder_t){.raw = j_raw, .seq = 0u, .valid = true};
    hal->ready = true;
    return FJA_HAL_OK;
}

static void latch_one(fja_hal_encoder_t *e, fja_hal_sim_enc_fault_t fault, uint32_t raw)
{
    if (fault == FJA_HAL_SIM_ENC_FROZEN) {
        return; /* raw and seq keep their last values */
    }
    e->raw = raw;
    e->seq = (uint16_t)(e->seq + 1u);
    e->valid = (fault != FJA_HAL_SIM_ENC_INVALID);
}

void fja_hal_sim_latch(fja_hal_t *hal)
{
    uint32_t m_raw;
    uint32_t j_raw;
    /* Always draw the plant's reading, so noise sequences do not depend on faults. */
    sim_plant_encoders(hal->plant, &m_raw, &j_raw);
    latch_one(&hal->motor, hal->motor_fault, m_raw);
    latch_one(&hal->joint, hal->joint_fault, j_raw);
    hal->time_us += hal->tick_us;
}

float fja_hal_sim_applied_current(const fja_hal_t *hal)
{
    return hal->fault_output ? 0.0f : hal->current_cmd_a;
}

int fja_hal_sim_inject_rx(fja_hal_t *hal, const fja_hal_can_frame_t *frame)
{
    if (hal == NULL || frame == NULL || !frame_ok(frame)) {
        return FJA_HAL_ERR_ARG;
    }
    return queue_push(&hal->rx, frame);
}

int fja_hal_sim_take_tx(fja_hal_t *hal, fja_hal_can_frame_t *frame)
{
    if (hal == NULL || frame == NULL) {
        return FJA_HAL_ERR_ARG;
    }
    return queue_pop(&hal->tx, frame);
}

uint32_t fja_hal_sim_drain_tx(fja_hal_t *hal)
{
    const uint32_t n = hal->tx.count;
    hal->tx.head = 0u;
    hal->tx.count = 0u;
    return n;
}

void fja_hal_sim_set_encoder_fault(fja_hal_t *hal, fja_hal_sim_enc_t which,
                                   fja_hal_sim_enc_fault_t fault)
{
    if (which == FJA_HAL_SIM_ENC_MOTOR) {
        hal->motor_fault = fault;
    } else {
        hal->joint_fault = fault;
    }
}

void fja_hal_sim_set_read_error(fja_hal_t *hal, bool fail)
{
    hal->read_error = fail;
}

/* ---- fja_hal.h ---------------------------------------------------------- */

int fja_hal_read_encoders(fja_hal_t *hal, fja_hal_encoder_t *motor, fja_hal_encoder_t *joint)
{
    if (hal == NULL || motor == NULL || joint == NULL) {
        return FJA_HAL_ERR_ARG;
    }
    if (!hal->ready) {
        return FJA_HAL_ERR_NOT_READY;
    }
    *motor = hal->motor;
    *joint = hal->joint;
    if (hal->read_error) {
        motor->valid = false;
        joint->valid = false;
        return FJA_HAL_ERR_IO;
    }
    return FJA_HAL_OK;
}

int fja_hal_set_current(fja_hal_t *hal, float current_a)
{
    if (hal == NULL) {
        return FJA_HAL_ERR_ARG;
    }
    if (!hal->ready) {
        return FJA_HAL_ERR_NOT_READY;
    }
    hal->set_current_calls++;
    if (!isfinite(current_a)) {
        hal->current_cmd_a = 0.0f;
        hal->set_current_rejected++;
        return FJA_HAL_ERR_ARG;
    }
    /* The hardware limit is the plant's own clamp (sim_plant_step). */
    hal->current_cmd_a = current_a;
    return FJA_HAL_OK;
}

uint64_t fja_hal_time_us(fja_hal_t *hal)
{
    return hal == NULL ? 0u : hal->time_us;
}

int fja_hal_can_send(fja_hal_t *hal, const fja_hal_can_frame_t *frame)
{
    if (hal == NULL || frame == NULL || !frame_ok(frame)) {
        return FJA_HAL_ERR_ARG;
    }
    if (!hal->ready) {
        return FJA_HAL_ERR_NOT_READY;
    }
    return queue_push(&hal->tx, frame);
}

int fja_hal_can_receive(fja_hal_t *hal, fja_hal_can_frame_t *frame)
{
    if (hal == NULL || frame == NULL) {
        return FJA_HAL_ERR_ARG;
    }
    if (!hal->ready) {
        return FJA_HAL_ERR_NOT_READY;
    }
    return queue_pop(&hal->rx, frame);
}

void fja_hal_set_fault_output(fja_hal_t *hal, bool active)
{
    if (hal != NULL) {
        hal->fault_output = active;
    }
}
