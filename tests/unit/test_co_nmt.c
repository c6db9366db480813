// SPDX-License-Identifier: Apache-2.0
/*
 * test_co_nmt.c - NMT master commands and error-control frames of
 * fja_co_nmt.h against recorded frames.
 */
#include "co_test_util.h"

#include "fja_co_nmt.h"
#include "fja_err.h"

static void test_nmt_commands_match_the_recorded_frames(void **state)
{
    (void)state;
    fja_co_frame_t tx;
    assert_int_equal(fja_co_nmt_command(&tx, FJA_CO_NMT_START, 5u), FJA_OK);
    assert_co_frame(tx, 0x000, 0x01, 0x05);
    assert_int_equal(fja_co_nmt_command(&tx, FJA_CO_NMT_STOP, 5u), FJA_OK);
    assert_co_frame(tx, 0x000, 0x02, 0x05);
    assert_int_equal(fja_co_nmt_command(&tx, FJA_CO_NMT_PRE_OPERATIONAL, 127u), FJA_OK);
    assert_co_frame(tx, 0x000, 0x80, 0x7F);
    assert_int_equal(fja_co_nmt_command(&tx, FJA_CO_NMT_RESET_NODE, 1u), FJA_OK);
    assert_co_frame(tx, 0x000, 0x81, 0x01);
    assert_int_equal(fja_co_nmt_command(&tx, FJA_CO_NMT_RESET_COMM, 0u), FJA_OK);
    assert_co_frame(tx, 0x000, 0x82, 0x00); /* every node */
}

static void test_nmt_command_rejects_bad_arguments(void **state)
{
    (void)state;
    fja_co_frame_t tx = CO_FRAME(0x123, 0xEE);
    assert_int_equal(fja_co_nmt_command(&tx, FJA_CO_NMT_START, 128u), FJA_ERR_RANGE);
    assert_int_equal(fja_co_nmt_command(&tx, (fja_co_nmt_cmd_t)0x03, 1u), FJA_ERR_RANGE);
    assert_int_equal(fja_co_nmt_command(&tx, (fja_co_nmt_cmd_t)0x83, 1u), FJA_ERR_RANGE);
    assert_co_frame(tx, 0x123, 0xEE); /* untouched */
    assert_int_equal(fja_co_nmt_command(NULL, FJA_CO_NMT_START, 1u), FJA_ERR_NULL);
}

static void test_nmt_bootup_frame_is_detected(void **state)
{
    (void)state;
    fja_co_nmt_state_t st = FJA_CO_NMT_UNKNOWN;
    assert_int_equal(fja_co_nmt_parse_ec(CO_PFRAME(0x705, 0x00), 5u, &st), FJA_OK);
    assert_int_equal(st, FJA_CO_NMT_BOOTUP);
    assert_string_equal(fja_co_nmt_state_name(st), "boot-up");
}

static void test_nmt_heartbeat_states_are_read(void **state)
{
    (void)state;
    fja_co_nmt_state_t st;
    assert_int_equal(fja_co_nmt_parse_ec(CO_PFRAME(0x705, 0x7F), 5u, &st), FJA_OK);
    assert_int_equal(st, FJA_CO_NMT_PREOPERATIONAL);
    assert_int_equal(fja_co_nmt_parse_ec(CO_PFRAME(0x705, 0x05), 5u, &st), FJA_OK);
    assert_int_equal(st, FJA_CO_NMT_OPERATIONAL);
    assert_int_equal(fja_co_nmt_parse_ec(CO_PFRAME(0x705, 0x04), 5u, &st), FJA_OK);
    assert_int_equal(st, FJA_CO_NMT_STOPPED);
    assert_string_equal(fja_co_nmt_state_name(FJA_CO_NMT_PREOPERATIONAL), "pre-operational");
    assert_string_equal(fja_co_nmt_state_name(FJA_CO_NMT_OPERATIONAL), "operational");
    assert_string_equal(fja_co_nmt_state_name(FJA_CO_NMT_STOPPED), "stopped");
    assert_string_equal(fja_co_nmt_state_name((fja_co_nmt_state_t)0x33), "invalid");
}

static void test_nmt_error_control_rejects_other_frames(void **state)
{
    (void)state;
    fja_co_nmt_state_t st = FJA_CO_NMT_UNKNOWN;
    /* Another node, an SDO answer, RTR: not this node's error control. */
    assert_int_equal(fja_co_nmt_parse_ec(CO_PFRAME(0x706, 0x05), 5u, &st), FJA_ERR_RANGE);
    assert_int_equal(fja_co_nmt_parse_ec(CO_PFRAME(0x585, 0x05), 5u, &st), FJA_ERR_RANGE);
    fja_co_frame_t rtr = CO_FRAME(0x705, 0x05);
    rtr.rtr = true;
    assert_int_equal(fja_co_nmt_parse_ec(&rtr, 5u, &st), FJA_ERR_RANGE);
    assert_int_equal(fja_co_nmt_parse_ec(CO_PFRAME(0x700, 0x05), 0u, &st), FJA_ERR_RANGE);
    /* This node, but the wrong length or a state that does not exist. */
    assert_int_equal(fja_co_nmt_parse_ec(CO_PFRAME(0x705, 0x05, 0x00), 5u, &st),
                     FJA_ERR_CO_PROTOCOL);
    assert_int_equal(fja_co_nmt_parse_ec(CO_PFRAME(0x705, 0x85), 5u, &st), FJA_ERR_CO_PROTOCOL);
    assert_int_equal(fja_co_nmt_parse_ec(CO_PFRAME(0x705, 0x01), 5u, &st), FJA_ERR_CO_PROTOCOL);
    assert_int_equal(st, FJA_CO_NMT_UNKNOWN); /* untouched */
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_nmt_commands_match_the_recorded_frames),
        cmocka_unit_test(test_nmt_command_rejects_bad_arguments),
        cmocka_unit_test(test_nmt_bootup_frame_is_detected),
        cmocka_unit_test(test_nmt_heartbeat_states_are_read),
        cmocka_unit_test(test_nmt_error_control_rejects_other_frames),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
