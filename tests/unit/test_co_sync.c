// SPDX-License-Identifier: Apache-2.0
/*
 * test_co_sync.c - SYNC producer and consumer of fja_co_sync.h.
 */
#include "co_test_util.h"

#include "fja_co_sync.h"
#include "fja_err.h"

static void test_sync_producer_without_counter_every_tick(void **state)
{
    (void)state;
    fja_co_sync_producer_t p;
    const fja_co_sync_producer_cfg_t cfg = {.cob_id = 0x080u, .period_ticks = 1u, .overflow = 0u};
    assert_int_equal(fja_co_sync_producer_init(&p, &cfg), FJA_OK);
    for (int i = 0; i < 5; ++i) {
        fja_co_frame_t tx;
        memset(&tx, 0xAA, sizeof tx);
        assert_true(fja_co_sync_producer_step(&p, &tx));
        assert_int_equal(tx.id, 0x080u);
        assert_false(tx.rtr);
        assert_int_equal(tx.dlc, 0);
    }
}

static void test_sync_producer_counter_wraps_after_overflow(void **state)
{
    (void)state;
    fja_co_sync_producer_t p;
    const fja_co_sync_producer_cfg_t cfg = {.cob_id = 0x080u, .period_ticks = 1u, .overflow = 3u};
    assert_int_equal(fja_co_sync_producer_init(&p, &cfg), FJA_OK);
    const uint8_t want[] = {1, 2, 3, 1, 2, 3, 1};
    for (size_t i = 0; i < sizeof want; ++i) {
        fja_co_frame_t tx;
        assert_true(fja_co_sync_producer_step(&p, &tx));
        assert_co_frame(tx, 0x080, want[i]);
    }
}

static void test_sync_producer_period_in_ticks(void **state)
{
    (void)state;
    fja_co_sync_producer_t p;
    const fja_co_sync_producer_cfg_t cfg = {.cob_id = 0x081u, .period_ticks = 4u, .overflow = 0u};
    assert_int_equal(fja_co_sync_producer_init(&p, &cfg), FJA_OK);
    /* SYNC on ticks 0, 4, 8. */
    for (int tick = 0; tick < 10; ++tick) {
        fja_co_frame_t tx;
        assert_int_equal(fja_co_sync_producer_step(&p, &tx), tick % 4 == 0);
        if (tick % 4 == 0) {
            assert_int_equal(tx.id, 0x081u);
        }
    }
}

static void test_sync_producer_rejects_bad_configuration(void **state)
{
    (void)state;
    fja_co_sync_producer_t p;
    fja_co_sync_producer_cfg_t cfg = {.cob_id = 0x800u, .period_ticks = 1u, .overflow = 0u};
    assert_int_equal(fja_co_sync_producer_init(&p, &cfg), FJA_ERR_RANGE);
    cfg.cob_id = 0x080u;
    cfg.period_ticks = 0u;
    assert_int_equal(fja_co_sync_producer_init(&p, &cfg), FJA_ERR_RANGE);
    cfg.period_ticks = 1u;
    cfg.overflow = 1u;
    assert_int_equal(fja_co_sync_producer_init(&p, &cfg), FJA_ERR_RANGE);
    cfg.overflow = 241u;
    assert_int_equal(fja_co_sync_producer_init(&p, &cfg), FJA_ERR_RANGE);
    cfg.overflow = 240u;
    assert_int_equal(fja_co_sync_producer_init(&p, &cfg), FJA_OK);
    assert_int_equal(fja_co_sync_producer_init(NULL, &cfg), FJA_ERR_NULL);
}

static void test_sync_consumer_reads_sync_and_counter(void **state)
{
    (void)state;
    fja_co_sync_consumer_t c;
    const fja_co_sync_consumer_cfg_t cfg = {.cob_id = 0x080u, .overflow = 2u, .timeout_ms = 0u};
    assert_int_equal(fja_co_sync_consumer_init(&c, &cfg), FJA_OK);
    uint8_t n = 0;
    assert_int_equal(fja_co_sync_consumer_on_frame(&c, CO_PFRAME(0x080, 1), &n),
                     FJA_CO_SYNC_EV_SYNC);
    assert_int_equal(n, 1);
    assert_int_equal(fja_co_sync_consumer_on_frame(&c, CO_PFRAME(0x080, 2), &n),
                     FJA_CO_SYNC_EV_SYNC);
    assert_int_equal(fja_co_sync_consumer_on_frame(&c, CO_PFRAME(0x080, 1), &n),
                     FJA_CO_SYNC_EV_SYNC);
    /* A counter that skips, one out of range. */
    assert_int_equal(fja_co_sync_consumer_on_frame(&c, CO_PFRAME(0x080, 1), &n),
                     FJA_CO_SYNC_EV_SYNC | FJA_CO_SYNC_EV_COUNTER);
    assert_int_equal(fja_co_sync_consumer_on_frame(&c, CO_PFRAME(0x080, 3), &n),
                     FJA_CO_SYNC_EV_SYNC | FJA_CO_SYNC_EV_COUNTER);
    /* No counter byte where one is due. */
    assert_int_equal(fja_co_sync_consumer_on_frame(&c, CO_PFRAME(0x080), &n),
                     FJA_CO_SYNC_EV_SYNC | FJA_CO_SYNC_EV_LENGTH);
    assert_int_equal(n, 0);
    /* Not a SYNC: EMCY of node 1, RTR. */
    assert_int_equal(fja_co_sync_consumer_on_frame(&c, CO_PFRAME(0x081, 1), &n), 0u);
    fja_co_frame_t rtr = CO_FRAME(0x080, 1);
    rtr.rtr = true;
    assert_int_equal(fja_co_sync_consumer_on_frame(&c, &rtr, &n), 0u);
}

static void test_sync_consumer_without_counter_flags_a_counter_byte(void **state)
{
    (void)state;
    fja_co_sync_consumer_t c;
    const fja_co_sync_consumer_cfg_t cfg = {.cob_id = 0x080u, .overflow = 0u, .timeout_ms = 0u};
    assert_int_equal(fja_co_sync_consumer_init(&c, &cfg), FJA_OK);
    assert_int_equal(fja_co_sync_consumer_on_frame(&c, CO_PFRAME(0x080), NULL),
                     FJA_CO_SYNC_EV_SYNC);
    assert_int_equal(fja_co_sync_consumer_on_frame(&c, CO_PFRAME(0x080, 7), NULL),
                     FJA_CO_SYNC_EV_SYNC | FJA_CO_SYNC_EV_LENGTH);
}

static void test_sync_consumer_timeout(void **state)
{
    (void)state;
    fja_co_sync_consumer_t c;
    const fja_co_sync_consumer_cfg_t cfg = {.cob_id = 0x080u, .overflow = 0u, .timeout_ms = 3u};
    assert_int_equal(fja_co_sync_consumer_init(&c, &cfg), FJA_OK);
    /* Not armed before the first SYNC. */
    assert_int_equal(fja_co_sync_consumer_step(&c, 100u), 0u);
    fja_co_sync_consumer_on_frame(&c, CO_PFRAME(0x080), NULL);
    assert_int_equal(fja_co_sync_consumer_step(&c, 3u), 0u);
    assert_int_equal(fja_co_sync_consumer_step(&c, 1u), FJA_CO_SYNC_EV_TIMEOUT);
    assert_int_equal(fja_co_sync_consumer_step(&c, 1u), 0u); /* once */
    fja_co_sync_consumer_on_frame(&c, CO_PFRAME(0x080), NULL);
    assert_int_equal(fja_co_sync_consumer_step(&c, 2u), 0u);
    assert_int_equal(fja_co_sync_consumer_step(&c, 2u), FJA_CO_SYNC_EV_TIMEOUT);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_sync_producer_without_counter_every_tick),
        cmocka_unit_test(test_sync_producer_counter_wraps_after_overflow),
        cmocka_unit_test(test_sync_producer_period_in_ticks),
        cmocka_unit_test(test_sync_producer_rejects_bad_configuration),
        cmocka_unit_test(test_sync_consumer_reads_sync_and_counter),
        cmocka_unit_test(test_sync_consumer_without_counter_flags_a_counter_byte),
        cmocka_unit_test(test_sync_consumer_timeout),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
