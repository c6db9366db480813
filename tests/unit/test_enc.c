// SPDX-License-Identifier: Apache-2.0
/*
 * test_enc.c - the encoder front end (fja_enc.h) on its own: configuration
 * checks, the first reading's reference, unwrapping across the modulus both
 * ways and at the half-modulus boundary, the angle at the middle of the
 * count, bad readings (invalid, out of range, stale) that change nothing,
 * and recovery from them.
 */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "fja_ctrl.h" /* fja_err_t */
#include "fja_enc.h"
#include "fja_math.h"

static const fja_enc_cfg_t JOINT = {
    .modulus = 16384u, .counts_per_rev = 16384.0f, .direction = 1, .zero_counts = 0};
static const fja_enc_cfg_t MOTOR = {
    .modulus = FJA_ENC_MODULUS_MAX, .counts_per_rev = 409600.0f, .direction = 1, .zero_counts = 0};

static fja_hal_encoder_t rd(uint32_t raw, uint16_t seq)
{
    fja_hal_encoder_t r;
    memset(&r, 0, sizeof r);
    r.raw = raw;
    r.seq = seq;
    r.valid = true;
    return r;
}

static fja_enc_t make(const fja_enc_cfg_t *c)
{
    fja_enc_t e;
    assert_int_equal(fja_enc_init(&e, c), FJA_OK);
    return e;
}

static void assert_angle(float got, double want)
{
    const double tol = fabs(want) * 4.0e-7 + 1e-12;
    if (fabs((double)got - want) > tol) {
        fail_msg("angle %.9g, want %.9g", (double)got, want);
    }
}

/* Every figure the accessors give but the reason is a's as b's, bit for bit. */
static void assert_same_readings(const fja_enc_t *a, const fja_enc_t *b)
{
    assert_int_equal(fja_enc_count(a), fja_enc_count(b));
    const float angle[2] = {fja_enc_angle_rad(a), fja_enc_angle_rad(b)};
    const float corr[2] = {fja_enc_corr_rad(a), fja_enc_corr_rad(b)};
    assert_memory_equal(&angle[0], &angle[1], sizeof angle[0]);
    assert_memory_equal(&corr[0], &corr[1], sizeof corr[0]);
    assert_int_equal(fja_enc_same_readings(a), fja_enc_same_readings(b));
}

static void test_enc_check_cfg_refuses_each_bad_field(void **state)
{
    (void)state;
    fja_enc_cfg_t c = JOINT;
    assert_int_equal(fja_enc_check_cfg(&c), FJA_OK);
    c.modulus = 1u;
    assert_int_equal(fja_enc_check_cfg(&c), FJA_ERR_RANGE);
    c = JOINT;
    c.modulus = FJA_ENC_MODULUS_MAX + 1u;
    assert_int_equal(fja_enc_check_cfg(&c), FJA_ERR_RANGE);
    c = JOINT;
    c.counts_per_rev = NAN;
    assert_int_equal(fja_enc_check_cfg(&c), FJA_ERR_NONFINITE);
    c.counts_per_rev = 0.0f;
    assert_int_equal(fja_enc_check_cfg(&c), FJA_ERR_RANGE);
    c = JOINT;
    c.direction = 0;
    assert_int_equal(fja_enc_check_cfg(&c), FJA_ERR_RANGE);
    assert_int_equal(fja_enc_check_cfg(NULL), FJA_ERR_NULL);
}

static void test_enc_init_leaves_the_instance_alone_on_error(void **state)
{
    (void)state;
    fja_enc_t e;
    memset(&e, 0xA5, sizeof e);
    fja_enc_t before = e;
    fja_enc_cfg_t c = JOINT;
    c.direction = 2;
    assert_int_equal(fja_enc_init(&e, &c), FJA_ERR_RANGE);
    assert_memory_equal(&e, &before, sizeof e);
    assert_int_equal(fja_enc_init(NULL, &JOINT), FJA_ERR_NULL);
}

static void test_enc_first_reading_is_taken_within_half_a_turn_of_zero(void **state)
{
    (void)state;
    fja_enc_cfg_t c = JOINT;
    c.zero_counts = -16384 + 1000; /* the same as 1000 modulo the modulus */
    fja_enc_t e = make(&c);
    fja_hal_encoder_t r = rd(1000u + 8191u, 1u);
    assert_true(fja_enc_step(&e, &r, 3u));
    assert_int_equal(fja_enc_count(&e), 8191);
    e = make(&c);
    r = rd(1000u + 8192u, 1u);
    assert_true(fja_enc_step(&e, &r, 3u));
    assert_int_equal(fja_enc_count(&e), -8192);
    assert_angle(fja_enc_angle_rad(&e), (-8192.0 + 0.5) * 2.0 * FJA_PI / 16384.0);
}

static void test_enc_unwraps_the_32_bit_counter_both_ways(void **state)
{
    (void)state;
    fja_enc_t e = make(&MOTOR);
    fja_hal_encoder_t r = rd(0xFFFFFFF0u, 1u);
    assert_true(fja_enc_step(&e, &r, 3u));
    assert_int_equal(fja_enc_count(&e), -16);
    r = rd(0x10u, 2u);
    assert_true(fja_enc_step(&e, &r, 3u));
    assert_int_equal(fja_enc_count(&e), 16);
    r = rd(0xFFFFFFF0u, 3u);
    assert_true(fja_enc_step(&e, &r, 3u));
    assert_int_equal(fja_enc_count(&e), -16);
}

/* The shortest way round in 64-bit arithmetic, as the representative in
 * [-(m/2), m - m/2 - 1]: the reference the unwrapping must match. */
static int64_t ref_delta(uint64_t a, uint64_t b, uint64_t m)
{
    const uint64_t d = (a + m - b) % m;
    return d >= m - m / 2u ? (int64_t)d - (int64_t)m : (int64_t)d;
}

static void test_enc_unwrapping_matches_64_bit_arithmetic_for_any_modulus(void **state)
{
    (void)state;
    /* even and odd, small, 2^31 + 1 (half above 2^30), 2^32 - 1, 2^32 */
    const uint64_t moduli[] = {
        2u, 3u, 16384u, 16385u, 0x80000001u, 0xFFFFFFFFu, FJA_ENC_MODULUS_MAX};
    for (size_t k = 0; k < sizeof moduli / sizeof moduli[0]; ++k) {
        const uint64_t m = moduli[k];
        fja_enc_cfg_t c = MOTOR;
        c.modulus = m;
        c.zero_counts = -7;
        fja_enc_t e = make(&c);
        const uint64_t zero = (uint64_t)((-7 % (int64_t)m + (int64_t)m) % (int64_t)m);
        uint32_t x = 0x9E3779B9u; /* xorshift32 */
        uint64_t prev = 0u;
        int64_t want = 0;
        for (uint16_t i = 1u; i <= 2000u; ++i) {
            x ^= x << 13;
            x ^= x >> 17;
            x ^= x << 5;
            /* every third reading next to the half-turn boundary or wrapping */
            uint64_t raw = (uint64_t)x % m;
            if (i % 3u == 0u) {
                raw = (prev + m / 2u + (uint64_t)(x & 3u) - 1u) % m;
            }
            want = (i == 1u) ? ref_delta(raw, zero, m) : want + ref_delta(raw, prev, m);
            fja_hal_encoder_t r = rd((uint32_t)raw, i);
            assert_true(fja_enc_step(&e, &r, 3u));
            if (fja_enc_count(&e) != want) {
                fail_msg("modulus %llu step %u: count %lld, want %lld", (unsigned long long)m,
                         (unsigned)i, (long long)fja_enc_count(&e), (long long)want);
            }
            prev = raw;
        }
        fja_hal_encoder_t r = rd((uint32_t)(m - 1u), 2001u); /* the largest reading: taken */
        assert_true(fja_enc_step(&e, &r, 3u));
        if (m <= UINT32_MAX) {
            r = rd((uint32_t)m, 2002u); /* the modulus itself: out of range */
            assert_false(fja_enc_step(&e, &r, 3u));
            assert_int_equal(fja_enc_bad_reason(&e), FJA_ENC_BAD_RANGE);
        }
    }
}

static void test_enc_a_step_of_half_the_modulus_is_taken_backwards(void **state)
{
    (void)state;
    fja_enc_t e = make(&JOINT);
    fja_hal_encoder_t r = rd(0u, 1u);
    assert_true(fja_enc_step(&e, &r, 3u));
    r = rd(8191u, 2u); /* just under half: forward */
    assert_true(fja_enc_step(&e, &r, 3u));
    assert_int_equal(fja_enc_count(&e), 8191);
    r = rd(16383u, 3u); /* +8192 is exactly half: the shortest way is taken as -8192 */
    assert_true(fja_enc_step(&e, &r, 3u));
    assert_int_equal(fja_enc_count(&e), 8191 - 8192);
}

static void test_enc_returning_to_a_count_returns_bit_for_bit_to_its_angle(void **state)
{
    (void)state;
    fja_enc_t e = make(&JOINT);
    fja_hal_encoder_t r = rd(123u, 1u);
    assert_true(fja_enc_step(&e, &r, 3u));
    const float a0 = fja_enc_angle_rad(&e);
    uint32_t raw = 123u;
    for (uint16_t s = 2u; s < 200u; ++s) { /* 198 steps of 5001: 60 turns, and back */
        raw = (raw + 5001u) % 16384u;
        r = rd(raw, s);
        assert_true(fja_enc_step(&e, &r, 3u));
    }
    for (uint16_t s = 200u; s < 398u; ++s) {
        raw = (raw + 16384u - 5001u) % 16384u;
        r = rd(raw, s);
        assert_true(fja_enc_step(&e, &r, 3u));
    }
    assert_int_equal(raw, 123u);
    assert_int_equal(fja_enc_count(&e), 123);
    const float a1 = fja_enc_angle_rad(&e);
    assert_memory_equal(&a0, &a1, sizeof a0);
}

static void test_enc_negative_direction_negates_the_angle(void **state)
{
    (void)state;
    fja_enc_cfg_t c = MOTOR;
    c.direction = -1;
    fja_enc_t e = make(&c);
    fja_hal_encoder_t r = rd(10u, 1u);
    assert_true(fja_enc_step(&e, &r, 3u));
    assert_angle(fja_enc_angle_rad(&e), -(10.5) * 2.0 * FJA_PI / 409600.0);
}

static void test_enc_invalid_and_out_of_range_readings_change_nothing(void **state)
{
    (void)state;
    fja_enc_t e = make(&JOINT);
    fja_hal_encoder_t r = rd(100u, 1u);
    assert_true(fja_enc_step(&e, &r, 3u));
    fja_enc_t good = e; /* a twin that never sees the bad readings */
    r = rd(9000u, 2u);
    r.valid = false;
    assert_false(fja_enc_step(&e, &r, 3u));
    assert_int_equal(fja_enc_bad_reason(&e), FJA_ENC_BAD_INVALID);
    assert_same_readings(&e, &good); /* the reason is the one thing that changes */
    r = rd(16384u, 3u);              /* not below the modulus */
    assert_false(fja_enc_step(&e, &r, 3u));
    assert_int_equal(fja_enc_bad_reason(&e), FJA_ENC_BAD_RANGE);
    assert_same_readings(&e, &good);
    /* Both take the last good reading again (a repeat, stale 1 of 3, which
     * every part of the state bears on) and end byte for byte alike: the
     * bad readings left no trace but the reason, which a good one clears. */
    r = rd(100u, 1u);
    assert_true(fja_enc_step(&e, &r, 3u));
    assert_true(fja_enc_step(&good, &r, 3u));
    assert_memory_equal(&e, &good, sizeof e);
    /* The next good reading continues from the last good raw value. */
    r = rd(90u, 4u);
    assert_true(fja_enc_step(&e, &r, 3u));
    assert_int_equal(fja_enc_count(&e), 90);
}

static void test_enc_a_reading_before_the_first_good_one_sets_nothing(void **state)
{
    (void)state;
    fja_enc_t e = make(&JOINT);
    fja_hal_encoder_t r = rd(500u, 1u);
    r.valid = false;
    assert_false(fja_enc_step(&e, &r, 3u));
    assert_int_equal(fja_enc_count(&e), 0);
    assert_true(fja_enc_angle_rad(&e) == 0.0f);
    r = rd(700u, 1u);
    assert_true(fja_enc_step(&e, &r, 3u));
    assert_int_equal(fja_enc_count(&e), 700);
}

static void test_enc_unchanged_seq_goes_stale_after_stale_ticks_and_recovers(void **state)
{
    (void)state;
    fja_enc_t e = make(&JOINT);
    fja_hal_encoder_t r = rd(100u, 7u);
    assert_true(fja_enc_step(&e, &r, 3u));
    assert_true(fja_enc_step(&e, &r, 3u));  /* unchanged once */
    assert_true(fja_enc_step(&e, &r, 3u));  /* twice */
    assert_false(fja_enc_step(&e, &r, 3u)); /* the third unchanged tick is stale */
    assert_int_equal(fja_enc_bad_reason(&e), FJA_ENC_BAD_STALE);
    r = rd(120u, 7u); /* a new raw value under the old seq is still stale */
    assert_false(fja_enc_step(&e, &r, 3u));
    assert_int_equal(fja_enc_count(&e), 100);
    r = rd(120u, 8u);
    assert_true(fja_enc_step(&e, &r, 3u));
    assert_int_equal(fja_enc_count(&e), 120);
    assert_true(fja_enc_step(&e, &r, 3u)); /* the count of unchanged ticks restarted */
    assert_int_equal(fja_enc_bad_reason(&e), FJA_ENC_GOOD);
}

static void test_enc_stale_ticks_of_one_refuses_any_repeat(void **state)
{
    (void)state;
    fja_enc_t e = make(&JOINT);
    fja_hal_encoder_t r = rd(1u, 1u);
    assert_true(fja_enc_step(&e, &r, 1u));
    assert_false(fja_enc_step(&e, &r, 1u));
}

/* The run of unchanged values: a fresh sample (seq moved) with the last
 * good raw value adds one, another raw value ends it, the same sample
 * again and a bad reading leave it. */
static void test_enc_counts_fresh_readings_that_repeat_the_value(void **state)
{
    (void)state;
    fja_enc_t e = make(&JOINT);
    fja_hal_encoder_t r = rd(500u, 1u);
    assert_true(fja_enc_step(&e, &r, 3u));
    assert_int_equal(fja_enc_same_readings(&e), 0u); /* the first reading repeats nothing */
    for (uint16_t k = 1u; k <= 5u; ++k) {
        r = rd(500u, (uint16_t)(1u + k));
        assert_true(fja_enc_step(&e, &r, 3u));
        assert_int_equal(fja_enc_same_readings(&e), k);
    }
    assert_true(fja_enc_step(&e, &r, 3u)); /* the same sample again (seq 6): not counted */
    assert_int_equal(fja_enc_same_readings(&e), 5u);
    r = rd(500u, 7u);
    r.valid = false;
    assert_false(fja_enc_step(&e, &r, 3u)); /* a bad reading leaves the run */
    assert_int_equal(fja_enc_same_readings(&e), 5u);
    r = rd(500u, 8u);
    assert_true(fja_enc_step(&e, &r, 3u));
    assert_int_equal(fja_enc_same_readings(&e), 6u);
    r = rd(501u, 9u); /* one count of noise ends it */
    assert_true(fja_enc_step(&e, &r, 3u));
    assert_int_equal(fja_enc_same_readings(&e), 0u);
    r = rd(501u, 10u);
    assert_true(fja_enc_step(&e, &r, 3u));
    assert_int_equal(fja_enc_same_readings(&e), 1u);
}

/* The run saturates rather than wrapping to 0 (a frozen part stays caught). */
static void test_enc_run_of_unchanged_values_saturates(void **state)
{
    (void)state;
    fja_enc_t e = make(&MOTOR);
    fja_hal_encoder_t r = rd(7u, 0u);
    assert_true(fja_enc_step(&e, &r, 3u));
    for (uint32_t k = 1u; k <= 70000u; ++k) {
        r.seq = (uint16_t)k;
        assert_true(fja_enc_step(&e, &r, 3u));
    }
    assert_int_equal(fja_enc_same_readings(&e), UINT16_MAX);
}

static void test_enc_two_instances_are_independent(void **state)
{
    (void)state;
    fja_enc_t a = make(&JOINT);
    fja_enc_t b = make(&JOINT);
    fja_hal_encoder_t r = rd(10u, 1u);
    assert_true(fja_enc_step(&a, &r, 3u));
    r = rd(20u, 1u);
    assert_true(fja_enc_step(&b, &r, 3u));
    assert_int_equal(fja_enc_count(&a), 10);
    assert_int_equal(fja_enc_count(&b), 20);
}

/* The 64-bit count to float without the soft-float helper: the same float as
 * the plain conversion within +-2^31, within one extra rounding beyond. */
static void test_enc_count_to_float_matches_the_plain_conversion(void **state)
{
    (void)state;
    const int64_t exact[] = {0,      1,         -1,        16777217,  -16777217,
                             409601, INT32_MAX, INT32_MIN, 123456789, -987654321};
    for (size_t i = 0u; i < sizeof exact / sizeof exact[0]; i++) {
        assert_true(fja_enc_count_to_float(exact[i]) == (float)exact[i]);
    }
    const int64_t big[] = {(int64_t)INT32_MAX + 1, (int64_t)INT32_MIN - 1, 1099511627777LL,
                           -1099511627777LL,       4294967295LL * 3,       -4294967297LL * 5};
    for (size_t i = 0u; i < sizeof big / sizeof big[0]; i++) {
        const float ref = (float)big[i];
        const float got = fja_enc_count_to_float(big[i]);
        assert_true(fabsf(got - ref) <= fabsf(ref) * 2.0f * 1.1920929e-7f);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_enc_check_cfg_refuses_each_bad_field),
        cmocka_unit_test(test_enc_init_leaves_the_instance_alone_on_error),
        cmocka_unit_test(test_enc_first_reading_is_taken_within_half_a_turn_of_zero),
        cmocka_unit_test(test_enc_unwraps_the_32_bit_counter_both_ways),
        cmocka_unit_test(test_enc_unwrapping_matches_64_bit_arithmetic_for_any_modulus),
        cmocka_unit_test(test_enc_a_step_of_half_the_modulus_is_taken_backwards),
        cmocka_unit_test(test_enc_returning_to_a_count_returns_bit_for_bit_to_its_angle),
        cmocka_unit_test(test_enc_negative_direction_negates_the_angle),
        cmocka_unit_test(test_enc_invalid_and_out_of_range_readings_change_nothing),
        cmocka_unit_test(test_enc_a_reading_before_the_first_good_one_sets_nothing),
        cmocka_unit_test(test_enc_unchanged_seq_goes_stale_after_stale_ticks_and_recovers),
        cmocka_unit_test(test_enc_stale_ticks_of_one_refuses_any_repeat),
        cmocka_unit_test(test_enc_counts_fresh_readings_that_repeat_the_value),
        cmocka_unit_test(test_enc_run_of_unchanged_values_saturates),
        cmocka_unit_test(test_enc_two_instances_are_independent),
        cmocka_unit_test(test_enc_count_to_float_matches_the_plain_conversion),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
