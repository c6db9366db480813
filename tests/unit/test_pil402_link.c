// SPDX-License-Identifier: Apache-2.0
/*
 * test_pil402_link.c - the CiA 402 PIL link (hal/pil/fja_pil402_link.c) and
 * its bus port (fja_hal_pil402.c): frames of both formats survive the round
 * trip through the byte-wise receiver, a corrupted or over-long frame is
 * refused, and the port keeps the 11-bit frames it sends for the UP frame.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "fja_hal_pil402.h"
#include "fja_pil402_link.h"

static size_t feed_all(fja_pil402_rx_t *rx, const uint8_t *p, size_t n, unsigned *frames)
{
    size_t at = 0u;
    *frames = 0u;
    for (size_t i = 0u; i < n; i++) {
        if (fja_pil402_rx_feed(rx, p[i])) {
            (*frames)++;
            at = i + 1u;
        }
    }
    return at;
}

static void test_pil402_down_round_trip_keeps_both_formats(void **state)
{
    (void)state;
    fja_pil402_down_t d = {.kind = FJA_PIL402_TICK, .n = 2u};
    d.frame[0] = (fja_hal_can_frame_t){
        .id = 0x1ABCDE01u, .extended = true, .dlc = 8u, .data = {1, 2, 3, 4, 5, 6, 7, 8}};
    d.frame[1] = (fja_hal_can_frame_t){.id = 0x185u, .dlc = 8u, .data = {9, 8, 7, 6, 5, 4, 3, 2}};
    uint8_t buf[FJA_PIL402_MAX_LEN];
    const size_t n = fja_pil402_encode_down(&d, buf);
    assert_int_equal(n, FJA_PIL402_DOWN_HEAD + 2u * FJA_PIL402_FRAME_LEN + 1u);
    fja_pil402_rx_t rx;
    fja_pil402_rx_init(&rx, FJA_PIL402_SYNC_DOWN);
    uint8_t noisy[FJA_PIL402_MAX_LEN + 3u] = {0x00, 0x5B, 0x17};
    memcpy(noisy + 3, buf, n);
    unsigned frames;
    assert_int_equal(feed_all(&rx, noisy, n + 3u, &frames), n + 3u);
    assert_int_equal(frames, 1u);
    fja_pil402_down_t out;
    assert_true(fja_pil402_decode_down(rx.buf, rx.need, &out));
    assert_int_equal(out.kind, FJA_PIL402_TICK);
    assert_int_equal(out.n, 2u);
    assert_true(out.frame[0].extended);
    assert_int_equal(out.frame[0].id, 0x1ABCDE01u);
    assert_false(out.frame[1].extended);
    assert_int_equal(out.frame[1].id, 0x185u);
    assert_memory_equal(out.frame[1].data, d.frame[1].data, 8u);
}

static void test_pil402_up_round_trip_keeps_the_figures(void **state)
{
    (void)state;
    fja_pil402_up_t u = {.flags = FJA_PIL402_UP_FAULT_OUTPUT,
                         .phase = 2u,
                         .fault_cause = 1u,
                         .status = 0x12345678u,
                         .fault = 0x80000001u,
                         .tick_instr = 2345u,
                         .ticks = 77u,
                         .current_a = -1.25f,
                         .n = 1u};
    u.frame[0] = (fja_hal_can_frame_t){.id = 0x080u, .dlc = 0u};
    uint8_t buf[FJA_PIL402_MAX_LEN];
    const size_t n = fja_pil402_encode_up(&u, buf);
    assert_int_equal(n, FJA_PIL402_UP_HEAD + FJA_PIL402_FRAME_LEN + 1u);
    fja_pil402_rx_t rx;
    fja_pil402_rx_init(&rx, FJA_PIL402_SYNC_UP);
    unsigned frames;
    (void)feed_all(&rx, buf, n, &frames);
    assert_int_equal(frames, 1u);
    fja_pil402_up_t out;
    assert_true(fja_pil402_decode_up(rx.buf, rx.need, &out));
    assert_int_equal(out.status, u.status);
    assert_int_equal(out.fault, u.fault);
    assert_int_equal(out.ticks, 77u);
    assert_int_equal(out.phase, 2u);
    assert_int_equal(out.fault_cause, 1u);
    assert_float_equal(out.current_a, -1.25f, 0.0f);
    assert_int_equal(out.n, 1u);
    assert_int_equal(out.frame[0].id, 0x080u);
}

static void test_pil402_corrupted_frame_is_refused(void **state)
{
    (void)state;
    fja_pil402_down_t d = {.kind = FJA_PIL402_SETUP, .n = 1u};
    d.frame[0] = (fja_hal_can_frame_t){.id = 0x705u, .dlc = 1u, .data = {0x7F}};
    uint8_t buf[FJA_PIL402_MAX_LEN];
    const size_t n = fja_pil402_encode_down(&d, buf);
    buf[5] ^= 0x01u;
    fja_pil402_rx_t rx;
    fja_pil402_rx_init(&rx, FJA_PIL402_SYNC_DOWN);
    unsigned frames;
    (void)feed_all(&rx, buf, n, &frames);
    assert_int_equal(frames, 0u);
    assert_int_equal(rx.crc_errors, 1u);
    fja_pil402_down_t out;
    assert_false(fja_pil402_decode_down(buf, n, &out));
}

static void test_pil402_what_cannot_be_carried_is_not_encoded(void **state)
{
    (void)state;
    uint8_t buf[FJA_PIL402_MAX_LEN];
    fja_pil402_down_t d = {.kind = FJA_PIL402_TICK, .n = FJA_PIL402_MAX_FRAMES + 1u};
    assert_int_equal(fja_pil402_encode_down(&d, buf), 0u);
    d = (fja_pil402_down_t){.kind = 3u};
    assert_int_equal(fja_pil402_encode_down(&d, buf), 0u);
    d = (fja_pil402_down_t){.kind = FJA_PIL402_TICK, .n = 1u};
    d.frame[0] = (fja_hal_can_frame_t){.id = 0x800u}; /* not an 11-bit identifier */
    assert_int_equal(fja_pil402_encode_down(&d, buf), 0u);
    d.frame[0] = (fja_hal_can_frame_t){.id = 0x181u, .rtr = true};
    assert_int_equal(fja_pil402_encode_down(&d, buf), 0u);
    /* a count byte over the maximum: dropped by the receiver */
    fja_pil402_rx_t rx;
    fja_pil402_rx_init(&rx, FJA_PIL402_SYNC_DOWN);
    const uint8_t bad[] = {FJA_PIL402_SYNC_DOWN, 0u, FJA_PIL402_MAX_FRAMES + 1u};
    unsigned frames;
    (void)feed_all(&rx, bad, sizeof bad, &frames);
    assert_int_equal(frames, 0u);
    assert_int_equal(rx.crc_errors, 1u);
}

static void test_pil402_port_keeps_standard_frames_and_counts_extended(void **state)
{
    (void)state;
    static fja_hal_pil402_t p;
    fja_hal_pil402_init(&p);
    const fja_hal_can_t port = fja_hal_pil402_port(&p);
    const fja_hal_can_frame_t sync = {.id = 0x080u};
    const fja_hal_can_frame_t tel = {.id = 0x10000001u, .extended = true, .dlc = 8u};
    for (unsigned i = 0u; i < FJA_PIL402_MAX_FRAMES; i++) {
        assert_int_equal(port.api->send(port.ctx, &sync), FJA_OK);
    }
    assert_int_equal(port.api->send(port.ctx, &tel), FJA_OK);
    assert_int_equal(port.api->send(port.ctx, &sync), FJA_ERR_HAL_FULL);
    static fja_pil402_up_t up;
    up = (fja_pil402_up_t){0};
    fja_hal_pil402_take(&p, &up);
    assert_int_equal(up.n, FJA_PIL402_MAX_FRAMES);
    assert_true((up.flags & FJA_PIL402_UP_DROPPED) != 0u);
    assert_int_equal(p.tx_extended, 1u);
    up = (fja_pil402_up_t){0};
    fja_hal_pil402_take(&p, &up);
    assert_int_equal(up.n, 0u);
    assert_int_equal(up.flags, 0u);
    /* receive: a DOWN frame's frames in order */
    static fja_pil402_down_t d;
    d = (fja_pil402_down_t){.kind = FJA_PIL402_TICK, .n = 2u};
    d.frame[0] = (fja_hal_can_frame_t){.id = 0x185u, .dlc = 8u};
    d.frame[1] = (fja_hal_can_frame_t){.id = 0x285u, .dlc = 2u};
    fja_hal_pil402_load(&p, &d);
    fja_hal_can_frame_t f;
    assert_int_equal(port.api->receive(port.ctx, &f), FJA_OK);
    assert_int_equal(f.id, 0x185u);
    assert_int_equal(port.api->receive(port.ctx, &f), FJA_OK);
    assert_int_equal(f.id, 0x285u);
    assert_int_equal(port.api->receive(port.ctx, &f), FJA_ERR_HAL_EMPTY);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_pil402_down_round_trip_keeps_both_formats),
        cmocka_unit_test(test_pil402_up_round_trip_keeps_the_figures),
        cmocka_unit_test(test_pil402_corrupted_frame_is_refused),
        cmocka_unit_test(test_pil402_what_cannot_be_carried_is_not_encoded),
        cmocka_unit_test(test_pil402_port_keeps_standard_frames_and_counts_extended),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
