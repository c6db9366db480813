// SPDX-License-Identifier: Apache-2.0
/*
 * test_co_emcy.c - EMCY decoding and error-code names of fja_co_emcy.h.
 */
#include "co_test_util.h"

#include "fja_co_emcy.h"
#include "fja_err.h"

static void test_emcy_over_current_frame_is_decoded(void **state)
{
    (void)state;
    /* Node 5: continuous over current, error register current + generic. */
    fja_co_emcy_t e;
    assert_int_equal(fja_co_emcy_decode(
                         CO_PFRAME(0x085, 0x10, 0x23, 0x03, 0xDE, 0xAD, 0xBE, 0xEF, 0x01), 5u, &e),
                     FJA_OK);
    assert_int_equal(e.node_id, 5);
    assert_int_equal(e.code, 0x2310);
    assert_int_equal(e.error_register, 0x03);
    const uint8_t ms[5] = {0xDE, 0xAD, 0xBE, 0xEF, 0x01};
    assert_memory_equal(e.manufacturer, ms, 5);
    assert_false(fja_co_emcy_is_reset(&e));
    assert_string_equal(fja_co_emcy_name(e.code), "continuous over current");
    assert_int_equal(fja_co_emcy_fault_value(&e), 0x05032310u);
}

static void test_emcy_error_reset_frame(void **state)
{
    (void)state;
    fja_co_emcy_t e;
    assert_int_equal(fja_co_emcy_decode(CO_PFRAME(0x0FF, 0, 0, 0, 0, 0, 0, 0, 0), 127u, &e),
                     FJA_OK);
    assert_true(fja_co_emcy_is_reset(&e));
    assert_string_equal(fja_co_emcy_name(0x0000), "error reset or no error");
}

static void test_emcy_rejects_other_frames(void **state)
{
    (void)state;
    fja_co_emcy_t e;
    memset(&e, 0x5A, sizeof e);
    fja_co_emcy_t before = e;
    /* SYNC (0x080) is no EMCY; another node's; RTR. */
    assert_int_equal(fja_co_emcy_decode(CO_PFRAME(0x080, 0x10, 0x23, 0, 0, 0, 0, 0, 0), 0u, &e),
                     FJA_ERR_RANGE);
    assert_int_equal(fja_co_emcy_decode(CO_PFRAME(0x086, 0x10, 0x23, 0, 0, 0, 0, 0, 0), 5u, &e),
                     FJA_ERR_RANGE);
    fja_co_frame_t rtr = CO_FRAME(0x085, 0x10, 0x23, 0, 0, 0, 0, 0, 0);
    rtr.rtr = true;
    assert_int_equal(fja_co_emcy_decode(&rtr, 5u, &e), FJA_ERR_RANGE);
    /* The right id, a short frame. */
    assert_int_equal(fja_co_emcy_decode(CO_PFRAME(0x085, 0x10, 0x23, 0x03), 5u, &e),
                     FJA_ERR_CO_PROTOCOL);
    assert_memory_equal(&e, &before, sizeof e); /* untouched */
    assert_int_equal(fja_co_emcy_decode(NULL, 5u, &e), FJA_ERR_NULL);
}

static void test_emcy_named_codes(void **state)
{
    (void)state;
    assert_string_equal(fja_co_emcy_name(0x1000), "generic error");
    assert_string_equal(fja_co_emcy_name(0x2310), "continuous over current");
    assert_string_equal(fja_co_emcy_name(0x7300), "sensor");
    assert_string_equal(fja_co_emcy_name(0x8110), "CAN overrun (objects lost)");
    assert_string_equal(fja_co_emcy_name(0x8130), "life guard error or heartbeat error");
    assert_string_equal(fja_co_emcy_name(0x8611), "following error");
    assert_string_equal(fja_co_emcy_name(0xFF00), "device specific");
    assert_string_equal(fja_co_emcy_name(0x3210), "DC link over-voltage");
    assert_string_equal(fja_co_emcy_name(0x4310), "excess temperature drive");
}

static void test_emcy_codes_without_a_name_get_their_class(void **state)
{
    (void)state;
    assert_string_equal(fja_co_emcy_name(0x0012), "error reset or no error");
    assert_string_equal(fja_co_emcy_name(0x1234), "generic error");
    assert_string_equal(fja_co_emcy_name(0x2000), "current");
    assert_string_equal(fja_co_emcy_name(0x2110), "current, device input side");
    assert_string_equal(fja_co_emcy_name(0x2399), "current, device output side");
    assert_string_equal(fja_co_emcy_name(0x3000), "voltage");
    assert_string_equal(fja_co_emcy_name(0x3100), "mains voltage");
    assert_string_equal(fja_co_emcy_name(0x4000), "temperature");
    assert_string_equal(fja_co_emcy_name(0x4200), "device temperature");
    assert_string_equal(fja_co_emcy_name(0x5000), "device hardware");
    assert_string_equal(fja_co_emcy_name(0x6000), "device software");
    assert_string_equal(fja_co_emcy_name(0x6100), "internal software");
    assert_string_equal(fja_co_emcy_name(0x7000), "additional modules");
    assert_string_equal(fja_co_emcy_name(0x7301), "additional modules");
    assert_string_equal(fja_co_emcy_name(0x8000), "monitoring");
    assert_string_equal(fja_co_emcy_name(0x8100), "communication");
    assert_string_equal(fja_co_emcy_name(0x8200), "protocol error");
    assert_string_equal(fja_co_emcy_name(0x8600), "positioning controller");
    assert_string_equal(fja_co_emcy_name(0x9000), "external error");
    assert_string_equal(fja_co_emcy_name(0xF000), "additional functions");
    assert_string_equal(fja_co_emcy_name(0xFF42), "device specific");
    assert_string_equal(fja_co_emcy_name(0xA000), "unassigned");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_emcy_over_current_frame_is_decoded),
        cmocka_unit_test(test_emcy_error_reset_frame),
        cmocka_unit_test(test_emcy_rejects_other_frames),
        cmocka_unit_test(test_emcy_named_codes),
        cmocka_unit_test(test_emcy_codes_without_a_name_get_their_class),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
