// SPDX-License-Identifier: Apache-2.0
/*
 * test_drive_link.c - the drive link of fja_drive_link.h: byte layouts
 * against hand-written frames, every rejection, round trips.
 */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "fja_drive_link.h"

#define NODE 3u

/* A drive-link frame: low, the low 11 bits of its identifier. */
static fja_hal_can_frame_t raw(uint32_t low, uint8_t dlc, const uint8_t *data)
{
    fja_hal_can_frame_t f;
    memset(&f, 0, sizeof f);
    f.id = FJA_DL_PREFIX | low;
    f.extended = true;
    f.dlc = dlc;
    memcpy(f.data, data, dlc);
    return f;
}

static void test_dl_enc_layout_matches_the_table(void **state)
{
    (void)state;
    const fja_dl_enc_t e = {.motor_raw = 0x89ABCDEFu,
                            .joint_raw = 0x3FFEu,
                            .seq = 200u,
                            .motor_valid = true,
                            .joint_valid = false,
                            .watchdog_fault = true};
    fja_hal_can_frame_t f;
    assert_int_equal(fja_dl_encode_enc(NODE, &e, &f), FJA_OK);
    const uint8_t want[] = {0xEF, 0xCD, 0xAB, 0x89, 0xFE, 0x3F, 200, 0x05};
    assert_int_equal(f.id, 0x16000183u);
    assert_true(f.extended);
    assert_false(f.rtr);
    assert_int_equal(f.dlc, 8);
    assert_memory_equal(f.data, want, 8);
    fja_dl_enc_t back;
    assert_int_equal(fja_dl_decode_enc(&f, NODE, &back), FJA_OK);
    assert_int_equal(back.motor_raw, e.motor_raw);
    assert_int_equal(back.joint_raw, e.joint_raw);
    assert_int_equal(back.seq, 200);
    assert_true(back.motor_valid);
    assert_false(back.joint_valid);
    assert_true(back.watchdog_fault);
}

/* APPLIED, bits 3..7 of byte 7: 0 none, A = delay + 1 for delays 0..30. */
static void test_dl_enc_applied_field_carries_the_delay_exactly(void **state)
{
    (void)state;
    fja_hal_can_frame_t f;
    fja_dl_enc_t back;
    for (uint8_t age = 0u; age <= FJA_DL_AGE_MAX; ++age) {
        const fja_dl_enc_t e = {.seq = 9u, .motor_valid = true, .applied = true, .age_ticks = age};
        assert_int_equal(fja_dl_encode_enc(NODE, &e, &f), FJA_OK);
        assert_int_equal(f.data[7], (uint8_t)(((age + 1u) << 3) | 0x01u));
        memset(&back, 0xA5, sizeof back);
        assert_int_equal(fja_dl_decode_enc(&f, NODE, &back), FJA_OK);
        assert_true(back.applied);
        assert_int_equal(back.age_ticks, age);
        assert_true(back.motor_valid);
        assert_false(back.joint_valid);
    }
    /* none applied: the field is 0, whatever age the struct holds */
    assert_int_equal(
        fja_dl_encode_enc(NODE, &(fja_dl_enc_t){.applied = false, .age_ticks = 5u}, &f), FJA_OK);
    assert_int_equal(f.data[7], 0x00);
    assert_int_equal(fja_dl_decode_enc(&f, NODE, &back), FJA_OK);
    assert_false(back.applied);
    assert_int_equal(back.age_ticks, 0);
    /* hand-written: 0x08 is A = 1, a delay of 0; 0xFF every flag and A = 31 (30 ticks) */
    const uint8_t d0[8] = {0, 0, 0, 0, 0, 0, 1, 0x08};
    assert_int_equal(fja_dl_decode_enc((fja_hal_can_frame_t[]){raw(0x183u, 8, d0)}, NODE, &back),
                     FJA_OK);
    assert_true(back.applied);
    assert_int_equal(back.age_ticks, 0);
    const uint8_t d30[8] = {0, 0, 0, 0, 0, 0, 1, 0xFF};
    assert_int_equal(fja_dl_decode_enc((fja_hal_can_frame_t[]){raw(0x183u, 8, d30)}, NODE, &back),
                     FJA_OK);
    assert_true(back.applied && back.watchdog_fault && back.motor_valid && back.joint_valid);
    assert_int_equal(back.age_ticks, 30);
    /* a delay the field cannot carry is refused, the frame untouched */
    memset(&f, 0x5A, sizeof f);
    const fja_hal_can_frame_t before = f;
    assert_int_equal(
        fja_dl_encode_enc(NODE, &(fja_dl_enc_t){.applied = true, .age_ticks = 31u}, &f),
        FJA_ERR_RANGE);
    assert_memory_equal(&f, &before, sizeof f);
}

static void test_dl_cur_layout_carries_the_float_bit_for_bit(void **state)
{
    (void)state;
    const fja_dl_cur_t c = {.current_a = -1.5f, .seq = 135u, .enable = true};
    fja_hal_can_frame_t f;
    assert_int_equal(fja_dl_encode_cur(NODE, &c, &f), FJA_OK);
    const uint8_t want[] = {0x00, 0x00, 0xC0, 0xBF, 0x87}; /* seq 135 mod 128 = 7, ENABLE */
    assert_int_equal(f.id, 0x160001C3u);
    assert_int_equal(f.dlc, 5);
    assert_memory_equal(f.data, want, 5);
    const float odd = 0.1234567f; /* a value with all mantissa bits in use */
    fja_dl_cur_t back;
    assert_int_equal(fja_dl_encode_cur(NODE, &(fja_dl_cur_t){.current_a = odd}, &f), FJA_OK);
    assert_int_equal(fja_dl_decode_cur(&f, NODE, &back), FJA_OK);
    assert_memory_equal(&back.current_a, &odd, sizeof odd);
    assert_false(back.enable);
    assert_int_equal(fja_dl_decode_cur((fja_hal_can_frame_t[]){raw(0x1C3u, 5, want)}, NODE, &back),
                     FJA_OK);
    assert_int_equal(back.seq, 7);
    assert_true(back.enable);
}

static void test_dl_start_layout_and_range(void **state)
{
    (void)state;
    const fja_dl_start_t s = {
        .watchdog_ticks = 3u, .delay_ticks = 1u, .lockstep = true, .tick_us = 1000u};
    fja_hal_can_frame_t f;
    assert_int_equal(fja_dl_encode_start(NODE, &s, &f), FJA_OK);
    const uint8_t want[] = {2, 3, 1, 1, 0xE8, 0x03}; /* version 2 */
    assert_int_equal(f.id, 0x16000283u);
    assert_int_equal(f.dlc, 6);
    assert_memory_equal(f.data, want, 6);
    fja_dl_start_t back;
    assert_int_equal(fja_dl_decode_start(&f, NODE, &back), FJA_OK);
    assert_int_equal(back.version, 2);
    assert_int_equal(back.watchdog_ticks, 3);
    assert_int_equal(back.delay_ticks, 1);
    assert_true(back.lockstep);
    assert_int_equal(back.tick_us, 1000);

    assert_int_equal(
        fja_dl_encode_start(NODE, &(fja_dl_start_t){.watchdog_ticks = 0u, .tick_us = 1000u}, &f),
        FJA_ERR_RANGE);
    assert_int_equal(
        fja_dl_encode_start(
            NODE, &(fja_dl_start_t){.watchdog_ticks = 1u, .delay_ticks = 101u, .tick_us = 1000u},
            &f),
        FJA_ERR_RANGE);
    assert_int_equal(
        fja_dl_encode_start(NODE, &(fja_dl_start_t){.watchdog_ticks = 1u, .tick_us = 99u}, &f),
        FJA_ERR_RANGE);
    const uint8_t v1[] = {1, 3, 2, 0, 0xE8, 0x03}; /* a version-1 drive is still understood */
    f = raw(0x283u, 6, v1);
    assert_int_equal(fja_dl_decode_start(&f, NODE, &back), FJA_OK);
    assert_int_equal(back.version, 1);
    assert_int_equal(back.delay_ticks, 2);
    const uint8_t v3[] = {3, 3, 0, 0, 0xE8, 0x03};
    f = raw(0x283u, 6, v3);
    assert_int_equal(fja_dl_decode_start(&f, NODE, &back), FJA_ERR_RANGE);
    const uint8_t v0[] = {0, 3, 0, 0, 0xE8, 0x03};
    f = raw(0x283u, 6, v0);
    assert_int_equal(fja_dl_decode_start(&f, NODE, &back), FJA_ERR_RANGE);
    const uint8_t wd0[] = {1, 0, 0, 0, 0xE8, 0x03};
    f = raw(0x283u, 6, wd0);
    assert_int_equal(fja_dl_decode_start(&f, NODE, &back), FJA_ERR_RANGE);
    const uint8_t slow[] = {1, 3, 0, 0, 0x61, 0xEA}; /* 60001 us */
    f = raw(0x283u, 6, slow);
    assert_int_equal(fja_dl_decode_start(&f, NODE, &back), FJA_ERR_RANGE);
    f = raw(0x283u, 4, want);
    assert_int_equal(fja_dl_decode_start(&f, NODE, &back), FJA_ERR_DL_FORMAT);
}

static void test_dl_decoders_reject_malformed_frames_and_leave_output_alone(void **state)
{
    (void)state;
    const uint8_t d[8] = {0};
    fja_dl_enc_t e;
    memset(&e, 0xA5, sizeof e);
    const fja_dl_enc_t poison = e;
    fja_hal_can_frame_t f = raw(0x183u, 7, d);
    assert_int_equal(fja_dl_decode_enc(&f, NODE, &e), FJA_ERR_DL_FORMAT);
    f = raw(0x183u, 8, d);
    f.rtr = true;
    assert_int_equal(fja_dl_decode_enc(&f, NODE, &e), FJA_ERR_DL_FORMAT);
    f = raw(0x184u, 8, d);
    assert_int_equal(fja_dl_decode_enc(&f, NODE, &e), FJA_ERR_CAN_NODE);
    f = raw(0x183u, 8, d);
    f.extended = false;
    assert_int_equal(fja_dl_decode_enc(&f, NODE, &e), FJA_ERR_DL_NOT_LINK);
    f.id = 0x183u; /* CANopen TPDO1 of node 3 */
    assert_int_equal(fja_dl_decode_enc(&f, NODE, &e), FJA_ERR_DL_NOT_LINK);
    f = raw(0x1C3u, 6, d); /* a CUR is not an ENC */
    assert_int_equal(fja_dl_decode_enc(&f, NODE, &e), FJA_ERR_DL_NOT_LINK);
    assert_int_equal(fja_dl_decode_enc((fja_hal_can_frame_t[]){raw(0x183u, 8, d)}, 0u, &e),
                     FJA_ERR_CAN_NODE);
    assert_memory_equal(&e, &poison, sizeof e);

    fja_dl_cur_t c;
    memset(&c, 0xA5, sizeof c);
    const fja_dl_cur_t cpoison = c;
    const uint8_t nan_cur[] = {0x00, 0x00, 0xC0, 0x7F, 0x81, 0};
    f = raw(0x1C3u, 5, nan_cur);
    assert_int_equal(fja_dl_decode_cur(&f, NODE, &c), FJA_ERR_NONFINITE);
    const uint8_t inf_cur[] = {0x00, 0x00, 0x80, 0xFF, 0x81, 0};
    f = raw(0x1C3u, 5, inf_cur);
    assert_int_equal(fja_dl_decode_cur(&f, NODE, &c), FJA_ERR_NONFINITE);
    f = raw(0x1C3u, 6, nan_cur); /* a sixth byte: not a CUR */
    assert_int_equal(fja_dl_decode_cur(&f, NODE, &c), FJA_ERR_DL_FORMAT);
    f = raw(0x1C3u, 4, nan_cur);
    assert_int_equal(fja_dl_decode_cur(&f, NODE, &c), FJA_ERR_DL_FORMAT);
    assert_memory_equal(&c, &cpoison, sizeof c);
    assert_int_equal(fja_dl_encode_cur(NODE, &(fja_dl_cur_t){.current_a = NAN}, &f),
                     FJA_ERR_NONFINITE);
}

static void test_dl_kind_names_only_link_frames(void **state)
{
    (void)state;
    const uint8_t d[8] = {0};
    uint8_t node = 0;
    assert_int_equal(fja_dl_kind((fja_hal_can_frame_t[]){raw(0x18Au, 8, d)}, &node), FJA_DL_FN_ENC);
    assert_int_equal(node, 10);
    assert_int_equal(fja_dl_kind((fja_hal_can_frame_t[]){raw(0x1C1u, 6, d)}, NULL), FJA_DL_FN_CUR);
    assert_int_equal(fja_dl_kind((fja_hal_can_frame_t[]){raw(0x281u, 4, d)}, NULL),
                     FJA_DL_FN_START);
    assert_int_equal(fja_dl_kind((fja_hal_can_frame_t[]){raw(0x441u, 8, d)}, NULL), 0); /* STATUS */
    fja_hal_can_frame_t x = raw(0x183u, 8, d);
    x.extended = false;
    assert_int_equal(fja_dl_kind(&x, NULL), 0);
    x.id = 0x000u; /* NMT */
    assert_int_equal(fja_dl_kind(&x, NULL), 0);
    x.id = 0x183u; /* TPDO1 of node 3 */
    assert_int_equal(fja_dl_kind(&x, NULL), 0);
    x = raw(0x183u, 8, d);
    x.id ^= 0x800u; /* the command protocol's prefix */
    assert_int_equal(fja_dl_kind(&x, NULL), 0);
    x = raw(0x183u, 8, d);
    x.id |= 0x20000000u; /* above 29 bits */
    assert_int_equal(fja_dl_kind(&x, NULL), 0);
    assert_int_equal(fja_dl_kind(NULL, NULL), 0);
}

static void test_dl_encoders_refuse_bad_nodes_and_nulls(void **state)
{
    (void)state;
    fja_hal_can_frame_t f;
    const fja_dl_enc_t e = {0};
    assert_int_equal(fja_dl_encode_enc(0u, &e, &f), FJA_ERR_CAN_NODE);
    assert_int_equal(fja_dl_encode_enc(64u, &e, &f), FJA_ERR_CAN_NODE);
    assert_int_equal(fja_dl_encode_enc(NODE, NULL, &f), FJA_ERR_NULL);
    assert_int_equal(fja_dl_decode_cur(NULL, NODE, &(fja_dl_cur_t){0}), FJA_ERR_NULL);
    assert_string_equal(fja_dl_err_name(FJA_ERR_NONFINITE), "non-finite current");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_dl_enc_layout_matches_the_table),
        cmocka_unit_test(test_dl_enc_applied_field_carries_the_delay_exactly),
        cmocka_unit_test(test_dl_cur_layout_carries_the_float_bit_for_bit),
        cmocka_unit_test(test_dl_start_layout_and_range),
        cmocka_unit_test(test_dl_decoders_reject_malformed_frames_and_leave_output_alone),
        cmocka_unit_test(test_dl_kind_names_only_link_frames),
        cmocka_unit_test(test_dl_encoders_refuse_bad_nodes_and_nulls),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
