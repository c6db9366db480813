// SPDX-License-Identifier: Apache-2.0
/*
 * test_bus_load.c - the worst-case bus load of can_bus_load.h: the frame
 * lengths against hand counts, and three joints on one 1 Mbit/s bus at
 * 1 kHz (drive link both ways, 100 Hz STATUS) within 80 %.
 */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "can_bus_load.h"
#include "fja_drive_link.h"

static void test_classical_frame_lengths_match_hand_counts(void **state)
{
    (void)state;
    /* 8 bytes: 34 + 64 = 98 stuffed bits, 24 stuff bits, 13 fixed. */
    assert_int_equal(cbl_classical_bits(8u), 135u);
    assert_int_equal(cbl_classical_bits(5u), 105u);
    assert_int_equal(cbl_classical_bits(4u), 95u);
    assert_int_equal(cbl_classical_bits(0u), 55u);
}

static void test_fd_frame_is_shorter_than_classical_at_a_faster_data_rate(void **state)
{
    (void)state;
    /* 8 bytes at 1/5 Mbit/s: 34 nominal bits, 5 + 64 + 17 + 27 = 113 data bits. */
    assert_true(fabs(cbl_fd_time_s(8u, 1e-6, 0.2e-6) - (34e-6 + 113 * 0.2e-6)) < 1e-12);
    /* At equal rates FD is longer than classical (its CRC and stuff count). */
    assert_true(cbl_fd_time_s(8u, 1e-6, 1e-6) > cbl_classical_bits(8u) * 1e-6);
}

static void test_three_joints_fit_a_1_mbit_bus_within_80_percent(void **state)
{
    (void)state;
    const cbl_load_t l = cbl_joints_load(3u, 1000.0, 100.0, 0.0);
    /* 3 x (135 + 105 + 135 / 10) us per ms */
    assert_true(fabs(l.classical - 3.0 * (135.0 + 105.0 + 13.5) / 1000.0) < 1e-9);
    assert_true(l.classical <= 0.80);
    assert_true(l.fd_5m < l.fd_2m && l.fd_2m < l.classical);
    /* four would not fit */
    assert_true(cbl_joints_load(4u, 1000.0, 100.0, 0.0).classical > 0.80);
    /* the drive-link frames are the sizes the load assumes */
    assert_int_equal(FJA_DL_ENC_DLC, 8u);
    assert_int_equal(FJA_DL_CUR_DLC, 5u);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_classical_frame_lengths_match_hand_counts),
        cmocka_unit_test(test_fd_frame_is_shorter_than_classical_at_a_faster_data_rate),
        cmocka_unit_test(test_three_joints_fit_a_1_mbit_bus_within_80_percent),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
