// SPDX-License-Identifier: Apache-2.0
/*
 * fja_hal_fake.c - the recording fake backend (see fja_hal_fake.h).
 */
#include "fja_hal_fake.h"

#include <math.h>
#include <string.h>

void fja_hal_fake_init(fja_hal_fake_t *hal)
{
    if (hal == NULL) {
        return;
    }
    memset(hal, 0, sizeof *hal);
    hal->time_step_us = 1000u;
    hal->motor.valid = true;
    hal->joint.valid = true;
    hal->can_status.state = FJA_HAL_CAN_ERROR_ACTIVE;
    hal->ready = true;
}

void fja_hal_fake_set_encoders(fja_hal_fake_t *hal, uint32_t motor_raw, uint32_t joint_raw)
{
    if (hal == NULL) {
        return;
    }
    hal->motor.raw = motor_raw;
    hal->motor.valid = true;
    hal->motor.seq++;
    hal->joint.raw = joint_raw;
    hal->joint.valid = true;
    hal->joint.seq++;
}

int fja_hal_fake_queue_rx(fja_hal_fake_t *hal, const fja_hal_can_frame_t *frame)
{
    if (hal == NULL || frame == NULL) {
        return FJA_ERR_HAL_ARG;
    }
    if (hal->rx_count >= FJA_HAL_FAKE_RX_MAX) {
        return FJA_ERR_HAL_FULL;
    }
    hal->rx[(hal->rx_head + hal->rx_count) % FJA_HAL_FAKE_RX_MAX] = *frame;
    hal->rx_count++;
    return FJA_OK;
}

void fja_hal_fake_clear_tx(fja_hal_fake_t *hal)
{
    if (hal == NULL) {
        return;
    }
    hal->tx_count = 0;
    hal->tx_dropped = 0;
}

const fja_hal_can_frame_t *fja_hal_fake_tx(const fja_hal_fake_t *hal, uint32_t i)
{
    if (hal == NULL || i >= hal->tx_count || i >= FJA_HAL_FAKE_TX_MAX) {
        return NULL;
    }
    return &hal->tx[i];
}

/* ---- the three parts ------------------------------------------------------ */

static int fake_read_encoders(void *ctx, fja_hal_encoder_t *motor, fja_hal_encoder_t *joint)
{
    fja_hal_fake_t *hal = ctx;
    if (hal == NULL || motor == NULL || joint == NULL) {
        return FJA_ERR_HAL_ARG;
    }
    if (!hal->ready) {
        return FJA_ERR_HAL_NOT_READY;
    }
    hal->read_calls++;
    *motor = hal->motor;
    *joint = hal->joint;
    if (hal->read_rc != 0) {
        /* The contract: a failed readout marks both readings invalid. */
        motor->valid = false;
        joint->valid = false;
        return hal->read_rc;
    }
    return FJA_OK;
}

static int fake_set_current(void *ctx, float current_a)
{
    fja_hal_fake_t *hal = ctx;
    if (hal == NULL) {
        return FJA_ERR_HAL_ARG;
    }
    if (!hal->ready) {
        return FJA_ERR_HAL_NOT_READY;
    }
    int rc = FJA_OK;
    float applied = current_a;
    if (!isfinite(current_a)) {
        hal->current_rejected++;
        applied = 0.0f;
        rc = FJA_ERR_HAL_ARG;
    } else if (hal->set_current_rc != 0) {
        applied = 0.0f;
        rc = hal->set_current_rc;
    }
    if (hal->current_calls < FJA_HAL_FAKE_LOG_MAX) {
        hal->current_a[hal->current_calls] = applied;
    }
    hal->current_calls++;
    hal->last_current_a = applied;
    return rc;
}

static uint64_t fake_now_us(void *ctx)
{
    fja_hal_fake_t *hal = ctx;
    if (hal == NULL) {
        return 0u;
    }
    hal->time_calls++;
    const uint64_t now = hal->time_us;
    hal->time_us += hal->time_step_us;
    return now;
}

static int fake_can_send(void *ctx, const fja_hal_can_frame_t *frame)
{
    fja_hal_fake_t *hal = ctx;
    if (hal == NULL || frame == NULL || frame->dlc > 8u) {
        return FJA_ERR_HAL_ARG;
    }
    if (!hal->ready) {
        return FJA_ERR_HAL_NOT_READY;
    }
    if (hal->send_rc != 0) {
        hal->tx_dropped++;
        return hal->send_rc;
    }
    if (hal->tx_count < FJA_HAL_FAKE_TX_MAX) {
        hal->tx[hal->tx_count] = *frame;
    }
    hal->tx_count++;
    return FJA_OK;
}

static int fake_can_receive(void *ctx, fja_hal_can_frame_t *frame)
{
    fja_hal_fake_t *hal = ctx;
    if (hal == NULL || frame == NULL) {
        return FJA_ERR_HAL_ARG;
    }
    if (!hal->ready) {
        return FJA_ERR_HAL_NOT_READY;
    }
    hal->receive_calls++;
    if (hal->receive_rc != 0) {
        return hal->receive_rc;
    }
    if (hal->rx_count == 0u) {
        return FJA_ERR_HAL_EMPTY;
    }
    *frame = hal->rx[hal->rx_head];
    hal->rx_head = (hal->rx_head + 1u) % FJA_HAL_FAKE_RX_MAX;
    hal->rx_count--;
    return FJA_OK;
}

static void fake_set_fault_output(void *ctx, bool active)
{
    fja_hal_fake_t *hal = ctx;
    if (hal == NULL) {
        return;
    }
    if (hal->fault_output_calls < FJA_HAL_FAKE_LOG_MAX) {
        hal->fault_output[hal->fault_output_calls] = active;
    }
    hal->fault_output_calls++;
    hal->last_fault_output = active;
}

static int fake_can_status(void *ctx, fja_hal_can_status_t *status)
{
    fja_hal_fake_t *hal = ctx;
    if (hal == NULL || status == NULL) {
        return FJA_ERR_HAL_ARG;
    }
    hal->status_calls++;
    if (hal->status_rc != 0) {
        return hal->status_rc;
    }
    *status = hal->can_status;
    return FJA_OK;
}

static bool fake_sense_fault(void *ctx, fja_hal_sense_fault_t *fault)
{
    fja_hal_fake_t *hal = ctx;
    if (hal == NULL || fault == NULL) {
        return false;
    }
    hal->sense_fault_calls++;
    hal->sense_fault_after = hal->read_calls;
    if (!hal->sense_fault_on) {
        return false;
    }
    *fault = hal->sense_fault;
    return true;
}

static const fja_hal_sense_api_t sense_api = {
    .read_encoders = fake_read_encoders,
    .set_current = fake_set_current,
    .set_fault_output = fake_set_fault_output,
    .fault = fake_sense_fault,
};
static const fja_hal_can_api_t can_api = {
    .send = fake_can_send,
    .receive = fake_can_receive,
    .status = fake_can_status,
};
static const fja_hal_clock_api_t clock_api = {.now_us = fake_now_us};

void fja_hal_fake_bind(fja_hal_fake_t *fake, fja_hal_t *hal)
{
    *hal = (fja_hal_t){
        .sense = {.api = &sense_api, .ctx = fake},
        .can = {.api = &can_api, .ctx = fake},
        .clock = {.api = &clock_api, .ctx = fake},
    };
}
