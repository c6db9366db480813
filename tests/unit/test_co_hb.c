// SPDX-License-Identifier: Apache-2.0
/*
 * test_co_hb.c - heartbeat producer and consumer of fja_co_hb.h.
 */
#include "co_test_util.h"

#include "fja_co_hb.h"
#include "fja_err.h"

static void test_hb_producer_sends_bootup_then_heartbeats(void **state)
{
    (void)state;
    fja_co_hb_producer_t p;
    const fja_co_hb_producer_cfg_t cfg = {.node_id = 0x21u, .period_ms = 10u};
    assert_int_equal(fja_co_hb_producer_init(&p, &cfg), FJA_OK);
    fja_co_frame_t tx;
    fja_co_hb_producer_bootup(&p, &tx);
    assert_co_frame(tx, 0x721, 0x00);
    for (int ms = 1; ms < 10; ++ms) {
        assert_false(fja_co_hb_producer_step(&p, 1u, &tx));
    }
    assert_true(fja_co_hb_producer_step(&p, 1u, &tx));
    assert_co_frame(tx, 0x721, 0x7F);
    assert_int_equal(fja_co_hb_producer_set_state(&p, FJA_CO_NMT_OPERATIONAL), FJA_OK);
    assert_false(fja_co_hb_producer_step(&p, 9u, &tx));
    assert_true(fja_co_hb_producer_step(&p, 1u, &tx));
    assert_co_frame(tx, 0x721, 0x05);
    assert_int_equal(fja_co_hb_producer_set_state(&p, FJA_CO_NMT_STOPPED), FJA_OK);
    assert_true(fja_co_hb_producer_step(&p, 10u, &tx));
    assert_co_frame(tx, 0x721, 0x04);
}

static void test_hb_producer_keeps_phase_and_sends_no_backlog(void **state)
{
    (void)state;
    fja_co_hb_producer_t p;
    const fja_co_hb_producer_cfg_t cfg = {.node_id = 1u, .period_ms = 10u};
    assert_int_equal(fja_co_hb_producer_init(&p, &cfg), FJA_OK);
    fja_co_frame_t tx;
    /* 7 + 7 ms: one frame at 14, 4 ms of the next period already gone. */
    assert_false(fja_co_hb_producer_step(&p, 7u, &tx));
    assert_true(fja_co_hb_producer_step(&p, 7u, &tx));
    assert_false(fja_co_hb_producer_step(&p, 5u, &tx));
    assert_true(fja_co_hb_producer_step(&p, 1u, &tx));
    /* A call 55 ms late: one frame, not five. */
    assert_true(fja_co_hb_producer_step(&p, 55u, &tx));
    assert_false(fja_co_hb_producer_step(&p, 9u, &tx));
    assert_true(fja_co_hb_producer_step(&p, 1u, &tx));
}

static void test_hb_producer_off_and_bad_configuration(void **state)
{
    (void)state;
    fja_co_hb_producer_t p;
    fja_co_hb_producer_cfg_t cfg = {.node_id = 1u, .period_ms = 0u};
    assert_int_equal(fja_co_hb_producer_init(&p, &cfg), FJA_OK);
    fja_co_frame_t tx;
    assert_false(fja_co_hb_producer_step(&p, 60000u, &tx));
    cfg.node_id = 0u;
    assert_int_equal(fja_co_hb_producer_init(&p, &cfg), FJA_ERR_RANGE);
    cfg.node_id = 128u;
    assert_int_equal(fja_co_hb_producer_init(&p, &cfg), FJA_ERR_RANGE);
    cfg.node_id = 1u;
    assert_int_equal(fja_co_hb_producer_init(&p, &cfg), FJA_OK);
    assert_int_equal(fja_co_hb_producer_set_state(&p, FJA_CO_NMT_BOOTUP), FJA_ERR_RANGE);
    assert_int_equal(p.state, FJA_CO_NMT_PREOPERATIONAL); /* kept */
}

static fja_co_hb_consumer_t consumer(uint16_t time_ms)
{
    fja_co_hb_consumer_t c;
    const fja_co_hb_consumer_cfg_t cfg = {.node_id = 5u, .time_ms = time_ms};
    assert_int_equal(fja_co_hb_consumer_init(&c, &cfg), FJA_OK);
    return c;
}

static void test_hb_consumer_bootup_then_heartbeats(void **state)
{
    (void)state;
    fja_co_hb_consumer_t c = consumer(50u);
    assert_int_equal(c.state, FJA_CO_NMT_UNKNOWN);
    assert_int_equal(fja_co_hb_consumer_on_frame(&c, CO_PFRAME(0x705, 0x00)),
                     FJA_CO_HB_EV_BOOTUP | FJA_CO_HB_EV_STATE);
    assert_int_equal(c.state, FJA_CO_NMT_BOOTUP);
    /* After boot-up, no heartbeat is expected until the first one. */
    assert_int_equal(fja_co_hb_consumer_step(&c, 1000u), 0u);
    assert_int_equal(fja_co_hb_consumer_on_frame(&c, CO_PFRAME(0x705, 0x7F)), FJA_CO_HB_EV_STATE);
    assert_int_equal(c.state, FJA_CO_NMT_PREOPERATIONAL);
    assert_int_equal(fja_co_hb_consumer_on_frame(&c, CO_PFRAME(0x705, 0x7F)), 0u);
    assert_int_equal(fja_co_hb_consumer_on_frame(&c, CO_PFRAME(0x705, 0x05)), FJA_CO_HB_EV_STATE);
    assert_int_equal(c.state, FJA_CO_NMT_OPERATIONAL);
    /* The node reboots while operational. */
    assert_int_equal(fja_co_hb_consumer_on_frame(&c, CO_PFRAME(0x705, 0x00)),
                     FJA_CO_HB_EV_BOOTUP | FJA_CO_HB_EV_STATE);
}

static void test_hb_consumer_timeout_after_time_ms(void **state)
{
    (void)state;
    fja_co_hb_consumer_t c = consumer(50u);
    fja_co_hb_consumer_on_frame(&c, CO_PFRAME(0x705, 0x05));
    for (int ms = 0; ms < 50; ++ms) {
        assert_int_equal(fja_co_hb_consumer_step(&c, 1u), 0u);
    }
    assert_int_equal(fja_co_hb_consumer_step(&c, 1u), FJA_CO_HB_EV_TIMEOUT);
    assert_int_equal(fja_co_hb_consumer_step(&c, 1u), 0u); /* reported once */
    assert_true(c.lost);
    /* It comes back: a state event even though the state is unchanged. */
    assert_int_equal(fja_co_hb_consumer_on_frame(&c, CO_PFRAME(0x705, 0x05)), FJA_CO_HB_EV_STATE);
    assert_false(c.lost);
    assert_int_equal(fja_co_hb_consumer_step(&c, 50u), 0u);
    assert_int_equal(fja_co_hb_consumer_step(&c, 1u), FJA_CO_HB_EV_TIMEOUT);
}

static void test_hb_consumer_heartbeats_in_time_never_time_out(void **state)
{
    (void)state;
    fja_co_hb_consumer_t c = consumer(50u);
    for (int i = 0; i < 100; ++i) {
        fja_co_hb_consumer_on_frame(&c, CO_PFRAME(0x705, 0x05));
        assert_int_equal(fja_co_hb_consumer_step(&c, 49u), 0u);
    }
}

static void test_hb_consumer_ignores_other_frames_and_flags_bad_ones(void **state)
{
    (void)state;
    fja_co_hb_consumer_t c = consumer(50u);
    assert_int_equal(fja_co_hb_consumer_on_frame(&c, CO_PFRAME(0x706, 0x05)), 0u);
    assert_int_equal(fja_co_hb_consumer_on_frame(&c, CO_PFRAME(0x705, 0x05, 0x00)),
                     FJA_CO_HB_EV_INVALID);
    assert_int_equal(fja_co_hb_consumer_on_frame(&c, CO_PFRAME(0x705, 0x42)), FJA_CO_HB_EV_INVALID);
    assert_int_equal(c.state, FJA_CO_NMT_UNKNOWN);
    assert_false(c.monitoring);
    fja_co_hb_consumer_cfg_t cfg = {.node_id = 5u, .time_ms = 0u};
    assert_int_equal(fja_co_hb_consumer_init(&c, &cfg), FJA_ERR_RANGE);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_hb_producer_sends_bootup_then_heartbeats),
        cmocka_unit_test(test_hb_producer_keeps_phase_and_sends_no_backlog),
        cmocka_unit_test(test_hb_producer_off_and_bad_configuration),
        cmocka_unit_test(test_hb_consumer_bootup_then_heartbeats),
        cmocka_unit_test(test_hb_consumer_timeout_after_time_ms),
        cmocka_unit_test(test_hb_consumer_heartbeats_in_time_never_time_out),
        cmocka_unit_test(test_hb_consumer_ignores_other_frames_and_flags_bad_ones),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
