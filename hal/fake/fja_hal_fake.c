/*
 * fja_hal_fake.c - the recording fake backend (see fja_hal_fake.h).
 */
#include "fja_hal_fake.h"

#include <math.h>
#include <string.h>

void fja_hal_fake_init(fja_hal_t *hal)
{
    if (hal == NULL) {
        return;
    }
    memset(hal, 0, sizeof *hal);
    hal->motor.valid = true;
    hal->joint.valid = true;
    hal->ready = true;
}

void fja_hal_fake_set_encoders(fja_hal_t *hal, uint32_t motor_raw, uint32_t joint_raw)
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

int fja_hal_fake_queue_rx(fja_hal_t *hal, const fja_hal_can_frame_t *frame)
{
    if (hal == NULL || frame == NULL) {
        return FJA_HAL_ERR_ARG;
    }
    if (hal->rx_count >= FJA_HAL_FAKE_RX_MAX) {
        return FJA_HAL_ERR_FULL;
    }
    hal->rx[(hal->rx_head + hal->rx_count) % FJA_HAL_FAKE_RX_MAX] = *frame;
    hal->rx_count++;
    return FJA_HAL_OK;
}

void fja_hal_fake_clear_tx(fja_hal_t *hal)
{
    if (hal == NULL) {
        return;
    }
    hal->tx_count = 0;
    hal->tx_dropped = 0;
}

const fja_hal_can_frame_t *fja_hal_fake_tx(const fja_hal_t *hal, uint32_t i)
{
    if (hal == NULL || i >= hal->tx_count || i >= FJA_HAL_FAKE_TX_MAX) {
        return NULL;
    }
    return &hal->tx[i];
}

/* ---- fja_hal.h ------------------------------------------------------------ */

int fja_hal_read_encoders(fja_hal_t *hal, fja_hal_encoder_t *motor, fja_hal_encoder_t *joint)
{
    if (hal == NULL || motor == NULL || joint == NULL) {
        return FJA_HAL_ERR_ARG;
    }
    if (!hal->ready) {
        return FJA_HAL_ERR_NOT_READY;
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
    int rc = FJA_HAL_OK;
    float applied = current_a;
    if (!isfinite(current_a)) {
        hal->current_rejected++;
        applied = 0.0f;
        rc = FJA_HAL_ERR_ARG;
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

uint64_t fja_hal_time_us(fja_hal_t *hal)
{
    if (hal == NULL) {
        return 0u;
    }
    hal->time_calls++;
    return hal->time_us;
}

int fja_hal_can_send(fja_hal_t *hal, const fja_hal_can_frame_t *frame)
{
    if (hal == NULL || frame == NULL || frame->dlc > 8u) {
        return FJA_HAL_ERR_ARG;
    }
    if (!hal->ready) {
        return FJA_HAL_ERR_NOT_READY;
    }
    if (hal->send_rc != 0) {
        hal->tx_dropped++;
        return hal->send_rc;
    }
    if (hal->tx_count < FJA_HAL_FAKE_TX_MAX) {
        hal->tx[hal->tx_count] = *frame;
    }
    hal->tx_count++;
    return FJA_HAL_OK;
}

int fja_hal_can_receive(fja_hal_t *hal, fja_hal_can_frame_t *frame)
{
    if (hal == NULL || frame == NULL) {
        return FJA_HAL_ERR_ARG;
    }
    if (!hal->ready) {
        return FJA_HAL_ERR_NOT_READY;
    }
    hal->receive_calls++;
    if (hal->receive_rc != 0) {
        return hal->receive_rc;
    }
    if (hal->rx_count == 0u) {
        return FJA_HAL_ERR_EMPTY;
    }
    *frame = hal->rx[hal->rx_head];
    hal->rx_head = (hal->rx_head + 1u) % FJA_HAL_FAKE_RX_MAX;
    hal->rx_count--;
    return FJA_HAL_OK;
}

void fja_hal_set_fault_output(fja_hal_t *hal, bool active)
{
    if (hal == NULL) {
        return;
    }
    if (hal->fault_output_calls < FJA_HAL_FAKE_LOG_MAX) {
        hal->fault_output[hal->fault_output_calls] = active;
    }
    hal->fault_output_calls++;
    hal->last_fault_output = active;
}
