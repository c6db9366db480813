// SPDX-License-Identifier: Apache-2.0
/*
 * test_hal_sim.c - the simulator's HAL backend (hal/sim/fja_hal_sim.h):
 * latched encoder readings and their sequence numbers, the current command
 * and its rejection of non-finite values, the fault output, time, the CAN
 * rings, and fault injection.
 */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "fja_hal_sim.h"
#include "fja_math.h"

typedef struct {
    sim_plant_t plant;
    fja_hal_sim_t backend; /* the simulated hardware */
    fja_hal_t hal;         /* its three parts, bound for the application */
} fixture_t;

static int setup(void **state)
{
    static fixture_t f; /* test fixture, one test at a time */
    sim_plant_cfg_t c;
    sim_plant_cfg_default(&c);
    c.human.theta0_rad = 2.0 * FJA_PI * 10.5 / 16384.0; /* middle of joint count 10 */
    if (sim_plant_init(&f.plant, &c) != FJA_OK ||
        fja_hal_sim_init(&f.backend, &f.plant, 1000u) != FJA_OK) {
        return -1;
    }
    fja_hal_sim_bind(&f.backend, &f.hal);
    *state = &f;
    return 0;
}

static void test_encoders_read_the_latched_counts_with_a_moving_seq(void **state)
{
    fixture_t *f = *state;
    fja_hal_encoder_t m, j;
    assert_int_equal(fja_hal_read_encoders(&f->hal, &m, &j), FJA_OK);
    assert_int_equal(j.raw, 10u);
    assert_int_equal(m.raw, 262u); /* floor(10.5 * 25) */
    assert_true(m.valid && j.valid);
    const uint16_t seq0 = m.seq;
    sim_plant_set_motor(&f->plant, -1e-9, 0.0);
    /* Not latched yet: the reading is the one of the last tick. */
    assert_int_equal(fja_hal_read_encoders(&f->hal, &m, &j), FJA_OK);
    assert_int_equal(m.raw, 262u);
    fja_hal_sim_latch(&f->backend);
    assert_int_equal(fja_hal_read_encoders(&f->hal, &m, &j), FJA_OK);
    assert_int_equal(m.raw, 0xFFFFFFFFu);
    assert_int_equal(m.seq, (uint16_t)(seq0 + 1u));
    assert_int_equal(j.seq, (uint16_t)(seq0 + 1u));
    assert_true(fja_hal_time_us(&f->hal) == 1000u);
    /* Both readings carry the time of the latch that took them. */
    assert_true(m.latch_us == 1000u && j.latch_us == 1000u);
    fja_hal_sim_latch(&f->backend);
    assert_int_equal(fja_hal_read_encoders(&f->hal, &m, &j), FJA_OK);
    assert_true(m.latch_us == 2000u && j.latch_us == 2000u);
}

static void test_can_status_is_error_active_until_a_test_sets_it(void **state)
{
    fixture_t *f = *state;
    fja_hal_can_status_t st;
    assert_int_equal(fja_hal_can_status(&f->hal, &st), FJA_OK);
    assert_int_equal(st.state, FJA_HAL_CAN_ERROR_ACTIVE);
    assert_int_equal(st.tx_errors, 0u);
    const fja_hal_can_status_t off = {
        .state = FJA_HAL_CAN_BUS_OFF, .tx_errors = 256u, .rx_errors = 3u};
    fja_hal_sim_set_can_status(&f->backend, &off);
    assert_int_equal(fja_hal_can_status(&f->hal, &st), FJA_OK);
    assert_int_equal(st.state, FJA_HAL_CAN_BUS_OFF);
    assert_int_equal(st.tx_errors, 256u);
    assert_int_equal(st.rx_errors, 3u);
}

static void test_current_command_is_stored_and_non_finite_is_zero(void **state)
{
    fixture_t *f = *state;
    assert_int_equal(fja_hal_set_current(&f->hal, 2.5f), FJA_OK);
    assert_true(fja_hal_sim_applied_current(&f->backend) == 2.5f);
    assert_int_equal(fja_hal_set_current(&f->hal, NAN), FJA_ERR_HAL_ARG);
    assert_true(fja_hal_sim_applied_current(&f->backend) == 0.0f);
    assert_int_equal(fja_hal_set_current(&f->hal, INFINITY), FJA_ERR_HAL_ARG);
    assert_int_equal(f->backend.set_current_rejected, 2u);
    assert_int_equal(fja_hal_set_current(NULL, 1.0f), FJA_ERR_HAL_ARG);
}

static void test_fault_output_disables_the_power_stage(void **state)
{
    fixture_t *f = *state;
    assert_int_equal(fja_hal_set_current(&f->hal, 3.0f), FJA_OK);
    fja_hal_set_fault_output(&f->hal, true);
    assert_true(fja_hal_sim_applied_current(&f->backend) == 0.0f);
    fja_hal_set_fault_output(&f->hal, false);
    assert_true(fja_hal_sim_applied_current(&f->backend) == 3.0f);
}

static void test_can_rings_are_fifo_and_report_full_and_empty(void **state)
{
    fixture_t *f = *state;
    fja_hal_can_frame_t fr = {.id = 0x101, .dlc = 2, .data = {1, 2}};
    fja_hal_can_frame_t got;
    assert_int_equal(fja_hal_can_receive(&f->hal, &got), FJA_ERR_HAL_EMPTY);
    for (uint32_t i = 0; i < FJA_HAL_SIM_CAN_QUEUE_LEN; ++i) {
        fr.data[0] = (uint8_t)i;
        assert_int_equal(fja_hal_sim_inject_rx(&f->backend, &fr), FJA_OK);
    }
    assert_int_equal(fja_hal_sim_inject_rx(&f->backend, &fr), FJA_ERR_HAL_FULL);
    for (uint32_t i = 0; i < FJA_HAL_SIM_CAN_QUEUE_LEN; ++i) {
        assert_int_equal(fja_hal_can_receive(&f->hal, &got), FJA_OK);
        assert_int_equal(got.data[0], i);
    }
    assert_int_equal(fja_hal_can_receive(&f->hal, &got), FJA_ERR_HAL_EMPTY);

    assert_int_equal(fja_hal_can_send(&f->hal, &fr), FJA_OK);
    assert_int_equal(fja_hal_sim_take_tx(&f->backend, &got), FJA_OK);
    assert_int_equal(got.id, 0x101u);
    assert_int_equal(fja_hal_sim_take_tx(&f->backend, &got), FJA_ERR_HAL_EMPTY);

    fja_hal_can_frame_t bad = {.id = 0x800, .dlc = 1};
    assert_int_equal(fja_hal_can_send(&f->hal, &bad), FJA_ERR_HAL_ARG);
    bad = (fja_hal_can_frame_t){.id = 1, .dlc = 9};
    assert_int_equal(fja_hal_sim_inject_rx(&f->backend, &bad), FJA_ERR_HAL_ARG);
}

static void test_injected_encoder_faults(void **state)
{
    fixture_t *f = *state;
    fja_hal_encoder_t m, j;
    fja_hal_sim_set_encoder_fault(&f->backend, FJA_HAL_SIM_ENC_JOINT, FJA_HAL_SIM_ENC_INVALID);
    fja_hal_sim_latch(&f->backend);
    assert_int_equal(fja_hal_read_encoders(&f->hal, &m, &j), FJA_OK);
    assert_true(m.valid);
    assert_false(j.valid);

    fja_hal_sim_set_encoder_fault(&f->backend, FJA_HAL_SIM_ENC_JOINT, FJA_HAL_SIM_ENC_OK);
    fja_hal_sim_set_encoder_fault(&f->backend, FJA_HAL_SIM_ENC_MOTOR, FJA_HAL_SIM_ENC_FROZEN);
    fja_hal_sim_latch(&f->backend);
    assert_int_equal(fja_hal_read_encoders(&f->hal, &m, &j), FJA_OK);
    const uint16_t seq = m.seq;
    const uint32_t raw = m.raw;
    sim_plant_set_motor(&f->plant, 1.0, 0.0);
    fja_hal_sim_latch(&f->backend);
    assert_int_equal(fja_hal_read_encoders(&f->hal, &m, &j), FJA_OK);
    assert_int_equal(m.seq, seq);
    assert_int_equal(m.raw, raw);
    assert_true(m.latch_us < j.latch_us); /* a frozen reading keeps its old latch time */
    assert_true(j.valid);

    fja_hal_sim_set_read_error(&f->backend, true);
    assert_int_equal(fja_hal_read_encoders(&f->hal, &m, &j), FJA_ERR_HAL_IO);
    assert_false(m.valid || j.valid);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup(test_encoders_read_the_latched_counts_with_a_moving_seq, setup),
        cmocka_unit_test_setup(test_current_command_is_stored_and_non_finite_is_zero, setup),
        cmocka_unit_test_setup(test_fault_output_disables_the_power_stage, setup),
        cmocka_unit_test_setup(test_can_rings_are_fifo_and_report_full_and_empty, setup),
        cmocka_unit_test_setup(test_injected_encoder_faults, setup),
        cmocka_unit_test_setup(test_can_status_is_error_active_until_a_test_sets_it, setup),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
