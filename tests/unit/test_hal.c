// SPDX-License-Identifier: Apache-2.0
/*
 * test_hal.c - the composed HAL contract (hal/include/fja_hal.h): the inline
 * dispatchers route each call to its own part and context, and a missing
 * part is a clear error, never a call through NULL.
 */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "fja_hal.h"
#include "fja_hal_fake.h"

static void test_hal_without_parts_reports_not_ready_and_invalid_encoders(void **state)
{
    (void)state;
    const fja_hal_t none = {0};
    fja_hal_encoder_t m = {.valid = true};
    fja_hal_encoder_t j = {.valid = true};
    assert_int_equal(fja_hal_read_encoders(&none, &m, &j), FJA_ERR_HAL_NOT_READY);
    assert_false(m.valid);
    assert_false(j.valid);
    assert_int_equal(fja_hal_set_current(&none, 1.0f), FJA_ERR_HAL_NOT_READY);
    fja_hal_set_fault_output(&none, true); /* must not crash */
    assert_true(fja_hal_time_us(&none) == 0u);
    fja_hal_can_frame_t f = {.id = 1, .dlc = 0};
    assert_int_equal(fja_hal_can_send(&none, &f), FJA_ERR_HAL_NOT_READY);
    assert_int_equal(fja_hal_can_receive(&none, &f), FJA_ERR_HAL_NOT_READY);
    fja_hal_can_status_t st = {.state = FJA_HAL_CAN_ERROR_ACTIVE};
    assert_int_equal(fja_hal_can_status(&none, &st), FJA_ERR_HAL_NOT_READY);
    assert_int_equal(st.state, FJA_HAL_CAN_STOPPED);
    fja_hal_sense_fault_t sf = {.cause = 7u};
    assert_false(fja_hal_sense_fault(&none, &sf));
    assert_int_equal(sf.cause, 7u); /* untouched */
}

/* A sensing part without a fault query names none; one with it, what it says. */
static void test_hal_sense_fault_is_optional(void **state)
{
    (void)state;
    static fja_hal_fake_t a;
    fja_hal_fake_init(&a);
    fja_hal_t h;
    fja_hal_fake_bind(&a, &h);
    fja_hal_sense_fault_t sf = {.cause = 0u};
    assert_false(fja_hal_sense_fault(&h, &sf));
    a.sense_fault_on = true;
    a.sense_fault = (fja_hal_sense_fault_t){.cause = 22u, .value = 8.0f};
    assert_true(fja_hal_sense_fault(&h, &sf));
    assert_int_equal(sf.cause, 22u);
    assert_float_equal(sf.value, 8.0f, 0.0f);
    /* the same part with no fault function */
    fja_hal_sense_api_t bare = *h.sense.api;
    bare.fault = NULL;
    h.sense.api = &bare;
    sf.cause = 0u;
    assert_false(fja_hal_sense_fault(&h, &sf));
    assert_int_equal(sf.cause, 0u);
    assert_false(fja_hal_sense_fault(NULL, &sf));
    assert_false(fja_hal_sense_fault(&h, NULL));
}

static void test_hal_null_arguments_are_rejected(void **state)
{
    (void)state;
    fja_hal_encoder_t m;
    fja_hal_can_frame_t f;
    fja_hal_can_status_t st;
    assert_int_equal(fja_hal_read_encoders(NULL, &m, &m), FJA_ERR_HAL_ARG);
    assert_int_equal(fja_hal_set_current(NULL, 0.0f), FJA_ERR_HAL_ARG);
    assert_int_equal(fja_hal_can_send(NULL, &f), FJA_ERR_HAL_ARG);
    assert_int_equal(fja_hal_can_receive(NULL, &f), FJA_ERR_HAL_ARG);
    assert_int_equal(fja_hal_can_status(NULL, &st), FJA_ERR_HAL_ARG);
    fja_hal_set_fault_output(NULL, true);
    assert_true(fja_hal_time_us(NULL) == 0u);
}

/* Parts of two fakes composed into one HAL: sensing from a, CAN and clock from b. */
static void test_hal_parts_from_two_backends_reach_their_own_context(void **state)
{
    (void)state;
    static fja_hal_fake_t a;
    static fja_hal_fake_t b;
    fja_hal_fake_init(&a);
    fja_hal_fake_init(&b);
    fja_hal_t ha;
    fja_hal_t hb;
    fja_hal_fake_bind(&a, &ha);
    fja_hal_fake_bind(&b, &hb);
    const fja_hal_t mixed = {.sense = ha.sense, .can = hb.can, .clock = hb.clock};

    a.motor.raw = 11u;
    a.joint.raw = 22u;
    a.joint.latch_us = 777u;
    b.time_us = 4242u;
    b.can_status = (fja_hal_can_status_t){.state = FJA_HAL_CAN_BUS_OFF, .tx_errors = 256u};

    fja_hal_encoder_t m;
    fja_hal_encoder_t j;
    assert_int_equal(fja_hal_read_encoders(&mixed, &m, &j), FJA_OK);
    assert_int_equal(m.raw, 11u);
    assert_int_equal(j.raw, 22u);
    assert_true(j.latch_us == 777u);
    assert_int_equal(fja_hal_set_current(&mixed, 1.5f), FJA_OK);
    assert_true(a.last_current_a == 1.5f);
    assert_int_equal(b.current_calls, 0u);

    const fja_hal_can_frame_t f = {.id = 0x123, .dlc = 1, .data = {9}};
    assert_int_equal(fja_hal_can_send(&mixed, &f), FJA_OK);
    assert_int_equal(b.tx_count, 1u);
    assert_int_equal(a.tx_count, 0u);
    assert_true(fja_hal_time_us(&mixed) == 4242u);
    fja_hal_can_status_t st;
    assert_int_equal(fja_hal_can_status(&mixed, &st), FJA_OK);
    assert_int_equal(st.state, FJA_HAL_CAN_BUS_OFF);
    assert_int_equal(st.tx_errors, 256u);
    b.status_rc = FJA_ERR_HAL_IO;
    assert_int_equal(fja_hal_can_status(&mixed, &st), FJA_ERR_HAL_IO);
}

static void test_hal_fake_non_finite_current_applies_zero(void **state)
{
    (void)state;
    static fja_hal_fake_t a;
    fja_hal_fake_init(&a);
    fja_hal_t h;
    fja_hal_fake_bind(&a, &h);
    assert_int_equal(fja_hal_set_current(&h, 2.0f), FJA_OK);
    assert_int_equal(fja_hal_set_current(&h, NAN), FJA_ERR_HAL_ARG);
    assert_true(a.last_current_a == 0.0f);
    assert_int_equal(a.current_rejected, 1u);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_hal_without_parts_reports_not_ready_and_invalid_encoders),
        cmocka_unit_test(test_hal_sense_fault_is_optional),
        cmocka_unit_test(test_hal_null_arguments_are_rejected),
        cmocka_unit_test(test_hal_parts_from_two_backends_reach_their_own_context),
        cmocka_unit_test(test_hal_fake_non_finite_current_applies_zero),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
