// SPDX-License-Identifier: Apache-2.0
/*
 * test_osc_mon.c - the oscillation check (fja_osc_mon.h): what makes an
 * episode and a chain, what breaks one, the enable's transient, the
 * configuration's checks, and that a disarmed check restarts.
 */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "fja_err.h"
#include "fja_osc_mon.h"

static const fja_osc_mon_cfg_t k_cfg = {
    .episodes = 4u, .half_period_max_ticks = 30u, .ref_band_nm = 0.5f};

/* One tick; returns the verdict, *hp the FAULT value on a trip. */
static bool tick(fja_osc_mon_t *m, bool armed, float tau_m, bool at_limit, float tau_des, float *hp)
{
    const fja_osc_mon_in_t in = {
        .armed = armed, .at_limit = at_limit, .tau_m_nm = tau_m, .tau_des_nm = tau_des};
    return fja_osc_mon_step(m, &in, hp);
}

/* A square wave at the limit: half_period ticks each way, `width` of them
 * at the limit; returns the tick (from 0) of the first trip, -1 if none. */
static int square(fja_osc_mon_t *m, uint32_t half_period, uint32_t width, uint32_t n_ticks,
                  float tau_des_step, float *hp)
{
    for (uint32_t n = 0; n < n_ticks; ++n) {
        const uint32_t half = n / half_period;
        const float sign = (half % 2u) == 0u ? 1.0f : -1.0f;
        const bool lim = (n % half_period) < width;
        if (tick(m, true, sign * (lim ? 36.0f : 5.0f), lim, tau_des_step * (float)half, hp)) {
            return (int)n;
        }
    }
    return -1;
}

/* Initialise and pass the enable's transient (FJA_OSC_MON_SETTLE_TICKS quiet ticks). */
static void settled(fja_osc_mon_t *m)
{
    assert_int_equal(fja_osc_mon_init(m, &k_cfg), FJA_OK);
    float hp = 0.0f;
    for (uint32_t n = 0; n < FJA_OSC_MON_SETTLE_TICKS; ++n) {
        assert_false(tick(m, true, 1.0f, false, 0.0f, &hp));
    }
}

static void test_osc_mon_a_square_wave_at_the_limit_trips_on_the_fourth_episode(void **state)
{
    (void)state;
    fja_osc_mon_t m;
    settled(&m);
    float hp = 0.0f;
    /* episodes qualify at ticks 1, 10, 19, 28 (the second tick at the limit) */
    assert_int_equal(square(&m, 9u, 3u, 200u, 0.0f, &hp), 28);
    assert_true(fabsf(hp - 9.0f) < 1e-6f);
    assert_int_equal(m.peak_count, 4u);
}

static void test_osc_mon_single_tick_spikes_never_count(void **state)
{
    (void)state;
    fja_osc_mon_t m;
    assert_int_equal(fja_osc_mon_init(&m, &k_cfg), FJA_OK);
    float hp = 0.0f;
    assert_int_equal(square(&m, 9u, 1u, 2000u, 0.0f, &hp), -1);
    assert_int_equal(m.peak_count, 0u);
}

static void test_osc_mon_a_slow_swing_is_no_chain(void **state)
{
    (void)state;
    fja_osc_mon_t m;
    assert_int_equal(fja_osc_mon_init(&m, &k_cfg), FJA_OK);
    float hp = 0.0f;
    /* 31 ticks between episodes: one past the bound */
    assert_int_equal(square(&m, 31u, 5u, 2000u, 0.0f, &hp), -1);
    assert_int_equal(m.peak_count, 1u);
    /* 30: within it */
    assert_int_equal(fja_osc_mon_init(&m, &k_cfg), FJA_OK);
    assert_true(square(&m, 30u, 5u, 2000u, 0.0f, &hp) > 0);
}

static void test_osc_mon_same_sign_episodes_are_no_chain(void **state)
{
    (void)state;
    fja_osc_mon_t m;
    assert_int_equal(fja_osc_mon_init(&m, &k_cfg), FJA_OK);
    float hp = 0.0f;
    for (uint32_t n = 0; n < 1000u; ++n) {
        const bool lim = (n % 8u) < 3u;
        assert_false(tick(&m, true, lim ? 36.0f : 2.0f, lim, 0.0f, &hp));
    }
    assert_int_equal(m.peak_count, 1u);
}

static void test_osc_mon_a_desired_torque_that_swings_restarts_the_chain(void **state)
{
    (void)state;
    fja_osc_mon_t m;
    assert_int_equal(fja_osc_mon_init(&m, &k_cfg), FJA_OK);
    float hp = 0.0f;
    /* the desired torque moves 0.6 N m a half period: beyond the band */
    assert_int_equal(square(&m, 9u, 3u, 2000u, 0.6f, &hp), -1);
    assert_int_equal(m.peak_count, 1u);
    /* 0.4 N m: within it */
    settled(&m);
    assert_int_equal(square(&m, 9u, 3u, 2000u, 0.4f, &hp), 28);
}

static void test_osc_mon_disarmed_restarts(void **state)
{
    (void)state;
    fja_osc_mon_t m;
    settled(&m);
    float hp = 0.0f;
    assert_int_equal(square(&m, 9u, 3u, 27u, 0.0f, &hp), -1); /* three episodes */
    assert_int_equal(m.count, 3u);
    assert_false(tick(&m, false, 36.0f, true, 0.0f, &hp));
    assert_int_equal(m.count, 0u);
    /* a square wave right after the re-arming is an enable's transient: it
     * takes two episodes more (the sixth qualifies at tick 1 + 5 x 9) */
    assert_int_equal(square(&m, 9u, 3u, 200u, 0.0f, &hp), 46);
    /* settled, four again */
    settled(&m);
    assert_int_equal(square(&m, 9u, 3u, 200u, 0.0f, &hp), 28);
}

static void test_osc_mon_a_chain_of_the_enable_needs_two_episodes_more(void **state)
{
    (void)state;
    fja_osc_mon_t m;
    assert_int_equal(fja_osc_mon_init(&m, &k_cfg), FJA_OK);
    float hp = 0.0f;
    /* five episodes from the first armed tick, then quiet: no trip */
    assert_int_equal(square(&m, 9u, 3u, 45u, 0.0f, &hp), -1);
    assert_int_equal(m.peak_count, 5u);
    for (uint32_t n = 0; n < 100u; ++n) {
        assert_false(tick(&m, true, 1.0f, false, 0.0f, &hp));
    }
    /* a chain that begins after the settling trips on its fourth */
    assert_int_equal(square(&m, 9u, 3u, 200u, 0.0f, &hp), 28);
}

static void test_osc_mon_off_never_trips(void **state)
{
    (void)state;
    const fja_osc_mon_cfg_t off = {.episodes = 0u};
    fja_osc_mon_t m;
    assert_int_equal(fja_osc_mon_init(&m, &off), FJA_OK);
    float hp = 0.0f;
    assert_int_equal(square(&m, 9u, 3u, 2000u, 0.0f, &hp), -1);
}

static void test_osc_mon_configuration_is_checked(void **state)
{
    (void)state;
    fja_osc_mon_t m = {.peak_count = 7u};
    assert_int_equal(fja_osc_mon_check_cfg(NULL), FJA_ERR_NULL);
    assert_int_equal(fja_osc_mon_init(NULL, &k_cfg), FJA_ERR_NULL);
    fja_osc_mon_cfg_t c = k_cfg;
    c.episodes = 1u;
    assert_int_equal(fja_osc_mon_init(&m, &c), FJA_ERR_RANGE);
    c.episodes = 65u;
    assert_int_equal(fja_osc_mon_check_cfg(&c), FJA_ERR_RANGE);
    c = k_cfg;
    c.half_period_max_ticks = 1u;
    assert_int_equal(fja_osc_mon_check_cfg(&c), FJA_ERR_RANGE);
    c = k_cfg;
    c.ref_band_nm = 0.0f;
    assert_int_equal(fja_osc_mon_check_cfg(&c), FJA_ERR_RANGE);
    c.ref_band_nm = NAN;
    assert_int_equal(fja_osc_mon_check_cfg(&c), FJA_ERR_NONFINITE);
    assert_int_equal(m.peak_count, 7u); /* refused: untouched */
    /* a NULL argument to the step is no trip */
    assert_int_equal(fja_osc_mon_init(&m, &k_cfg), FJA_OK);
    float hp = 0.0f;
    assert_false(fja_osc_mon_step(&m, NULL, &hp));
    assert_false(fja_osc_mon_step(NULL, NULL, &hp));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_osc_mon_a_square_wave_at_the_limit_trips_on_the_fourth_episode),
        cmocka_unit_test(test_osc_mon_single_tick_spikes_never_count),
        cmocka_unit_test(test_osc_mon_a_slow_swing_is_no_chain),
        cmocka_unit_test(test_osc_mon_same_sign_episodes_are_no_chain),
        cmocka_unit_test(test_osc_mon_a_desired_torque_that_swings_restarts_the_chain),
        cmocka_unit_test(test_osc_mon_disarmed_restarts),
        cmocka_unit_test(test_osc_mon_a_chain_of_the_enable_needs_two_episodes_more),
        cmocka_unit_test(test_osc_mon_off_never_trips),
        cmocka_unit_test(test_osc_mon_configuration_is_checked),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
