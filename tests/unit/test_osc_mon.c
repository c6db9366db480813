// SPDX-License-Identifier: Apache-2.0
/*
 * test_osc_mon.c - the oscillation check (fja_osc_mon.h): what makes an
 * episode and a chain, what breaks one, the enable's transient, the
 * growing chain below the limit and what is none, the configuration's
 * checks, and that a disarmed check restarts.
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

/* One joint count of the 19-bit and of the 14-bit encoder (the growth
 * check's floor: 0.96 and 30.7 N m). */
static const float k_count_19bit_rad = 6.2831853f / 524288.0f;
static const float k_count_14bit_rad = 6.2831853f / 16384.0f;

/* What the check is fed, tick n from 0: half periods of half_period ticks,
 * of one sign or alternating; in each, `width` ticks at the current limit
 * (36 N m) and the rest at amp_nm (width 0: a half sine of peak amp_nm),
 * amp_nm growing by `growth` every half period; the desired torque moves
 * by tau_des_step_nm every half period. */
typedef struct {
    uint32_t half_period;
    uint32_t width;
    bool alternate;
    float amp_nm;
    float growth;
    float tau_des_step_nm;
} wave_t;

/* The one episode loop: feed w for n_ticks armed ticks; returns the tick
 * (from 0) of the first trip, -1 if none; *hp the FAULT value on a trip. */
static int drive(fja_osc_mon_t *m, const wave_t *w, uint32_t n_ticks, float *hp)
{
    float amp = w->amp_nm;
    for (uint32_t n = 0; n < n_ticks; ++n) {
        const uint32_t half = n / w->half_period;
        const uint32_t phase = n % w->half_period;
        if (n > 0u && phase == 0u) {
            amp *= w->growth;
        }
        const float sign = (w->alternate && (half % 2u) != 0u) ? -1.0f : 1.0f;
        const bool lim = phase < w->width;
        const float shape = w->width > 0u
                                ? 1.0f
                                : sinf(3.14159265f * ((float)phase + 0.5f) / (float)w->half_period);
        const fja_osc_mon_in_t in = {.armed = true,
                                     .at_limit = lim,
                                     .tau_m_nm = sign * (lim ? 36.0f : amp * shape),
                                     .tau_des_nm = w->tau_des_step_nm * (float)half};
        if (fja_osc_mon_step(m, &in, hp)) {
            return (int)n;
        }
    }
    return -1;
}

/* A square wave at the limit: half_period ticks each way, `width` of them at it. */
static int square(fja_osc_mon_t *m, uint32_t half_period, uint32_t width, uint32_t n_ticks,
                  float tau_des_step, float *hp)
{
    const wave_t w = {.half_period = half_period,
                      .width = width,
                      .alternate = true,
                      .amp_nm = 5.0f,
                      .growth = 1.0f,
                      .tau_des_step_nm = tau_des_step};
    return drive(m, &w, n_ticks, hp);
}

/* Quiet ticks: a steady command of 1 N m, never at the limit. */
static int quiet(fja_osc_mon_t *m, uint32_t n_ticks, float *hp)
{
    const wave_t w = {.half_period = 1u, .amp_nm = 1.0f, .growth = 1.0f};
    return drive(m, &w, n_ticks, hp);
}

/* Half sines that alternate and grow by `growth` every half period of 9 ticks from 1.5 N m. */
static int ringing(fja_osc_mon_t *m, float growth, uint32_t n_ticks, float *hp)
{
    const wave_t w = {.half_period = 9u, .alternate = true, .amp_nm = 1.5f, .growth = growth};
    return drive(m, &w, n_ticks, hp);
}

/* Initialise on the 19-bit count (the growth check needs no settling:
 * a stable transient decays). */
static void fresh(fja_osc_mon_t *m)
{
    assert_int_equal(fja_osc_mon_init(m, &k_cfg, k_count_19bit_rad), FJA_OK);
}

/* Initialise (19-bit count) and pass the enable's transient (FJA_OSC_MON_SETTLE_TICKS quiet ticks).
 */
static void settled(fja_osc_mon_t *m)
{
    assert_int_equal(fja_osc_mon_init(m, &k_cfg, k_count_19bit_rad), FJA_OK);
    float hp = 0.0f;
    assert_int_equal(quiet(m, FJA_OSC_MON_SETTLE_TICKS, &hp), -1);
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
    assert_int_equal(fja_osc_mon_init(&m, &k_cfg, k_count_19bit_rad), FJA_OK);
    float hp = 0.0f;
    assert_int_equal(square(&m, 9u, 1u, 2000u, 0.0f, &hp), -1);
    assert_int_equal(m.peak_count, 0u);
}

static void test_osc_mon_a_slow_swing_is_no_chain(void **state)
{
    (void)state;
    fja_osc_mon_t m;
    assert_int_equal(fja_osc_mon_init(&m, &k_cfg, k_count_19bit_rad), FJA_OK);
    float hp = 0.0f;
    /* 31 ticks between episodes: one past the bound */
    assert_int_equal(square(&m, 31u, 5u, 2000u, 0.0f, &hp), -1);
    assert_int_equal(m.peak_count, 1u);
    /* 30: within it */
    assert_int_equal(fja_osc_mon_init(&m, &k_cfg, k_count_19bit_rad), FJA_OK);
    assert_true(square(&m, 30u, 5u, 2000u, 0.0f, &hp) > 0);
}

static void test_osc_mon_same_sign_episodes_are_no_chain(void **state)
{
    (void)state;
    fja_osc_mon_t m;
    assert_int_equal(fja_osc_mon_init(&m, &k_cfg, k_count_19bit_rad), FJA_OK);
    float hp = 0.0f;
    const wave_t one_way = {.half_period = 8u, .width = 3u, .amp_nm = 2.0f, .growth = 1.0f};
    assert_int_equal(drive(&m, &one_way, 1000u, &hp), -1);
    assert_int_equal(m.peak_count, 1u);
}

static void test_osc_mon_a_desired_torque_that_swings_restarts_the_chain(void **state)
{
    (void)state;
    fja_osc_mon_t m;
    assert_int_equal(fja_osc_mon_init(&m, &k_cfg, k_count_19bit_rad), FJA_OK);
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
    const fja_osc_mon_in_t disarmed = {.armed = false, .at_limit = true, .tau_m_nm = 36.0f};
    assert_false(fja_osc_mon_step(&m, &disarmed, &hp));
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
    assert_int_equal(fja_osc_mon_init(&m, &k_cfg, k_count_19bit_rad), FJA_OK);
    float hp = 0.0f;
    /* five episodes from the first armed tick, then quiet: no trip */
    assert_int_equal(square(&m, 9u, 3u, 45u, 0.0f, &hp), -1);
    assert_int_equal(m.peak_count, 5u);
    assert_int_equal(quiet(&m, 100u, &hp), -1);
    /* a chain that begins after the settling trips on its fourth */
    assert_int_equal(square(&m, 9u, 3u, 200u, 0.0f, &hp), 28);
}

static void test_osc_mon_off_never_trips(void **state)
{
    (void)state;
    const fja_osc_mon_cfg_t off = {.episodes = 0u};
    fja_osc_mon_t m;
    assert_int_equal(fja_osc_mon_init(&m, &off, k_count_19bit_rad), FJA_OK);
    float hp = 0.0f;
    assert_int_equal(square(&m, 9u, 3u, 2000u, 0.0f, &hp), -1);
}

static void test_osc_mon_configuration_is_checked(void **state)
{
    (void)state;
    fja_osc_mon_t m = {.peak_count = 7u};
    assert_int_equal(fja_osc_mon_check_cfg(NULL), FJA_ERR_NULL);
    assert_int_equal(fja_osc_mon_init(NULL, &k_cfg, k_count_19bit_rad), FJA_ERR_NULL);
    fja_osc_mon_cfg_t c = k_cfg;
    c.episodes = 1u;
    assert_int_equal(fja_osc_mon_init(&m, &c, k_count_19bit_rad), FJA_ERR_RANGE);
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
    c = k_cfg;
    assert_int_equal(fja_osc_mon_init(&m, &c, 0.0f), FJA_ERR_RANGE);
    assert_int_equal(fja_osc_mon_init(&m, &c, -k_count_19bit_rad), FJA_ERR_RANGE);
    assert_int_equal(fja_osc_mon_init(&m, &c, NAN), FJA_ERR_NONFINITE);
    assert_int_equal(m.peak_count, 7u); /* refused: untouched */
    /* a NULL argument to the step is no trip */
    assert_int_equal(fja_osc_mon_init(&m, &k_cfg, k_count_19bit_rad), FJA_OK);
    float hp = 0.0f;
    assert_false(fja_osc_mon_step(&m, NULL, &hp));
    assert_false(fja_osc_mon_step(NULL, NULL, &hp));
}

static void test_osc_mon_a_growing_ringing_trips_in_its_fourth_lobe(void **state)
{
    (void)state;
    fja_osc_mon_t m;
    fresh(&m);
    float hp = 0.0f;
    /* lobes of 9 ticks from tick 0: 1.5, 2.7, 4.9, 8.7 N m, all below the limit */
    const int n = ringing(&m, 1.8f, 200u, &hp);
    assert_true(n >= 27 && n < 36);
    assert_true(fabsf(hp - 9.0f) < 1.0f); /* the low-pass's start shortens the first lobe */
    assert_int_equal(m.peak_grow, FJA_OSC_MON_GROW_LOBES);
    assert_int_equal(m.peak_count, 0u); /* the limit was never reached */
}

static void test_osc_mon_a_ringing_that_grows_slowly_or_not_is_no_chain(void **state)
{
    (void)state;
    fja_osc_mon_t m;
    float hp = 0.0f;
    /* 1.2 a half period: below FJA_OSC_MON_GROWTH (18 lobes, up to 33 N m, below the limit) */
    fresh(&m);
    assert_int_equal(ringing(&m, 1.2f, 160u, &hp), -1);
    assert_true(m.peak_grow < FJA_OSC_MON_GROW_LOBES);
    /* steady and decaying ringing */
    fresh(&m);
    assert_int_equal(ringing(&m, 1.0f, 2000u, &hp), -1);
    assert_true(m.peak_grow <= 2u); /* the low-pass's start makes the first lobe smaller */
    fresh(&m);
    assert_int_equal(ringing(&m, 0.7f, 2000u, &hp), -1);
    assert_true(m.peak_grow <= 1u);
}

static void test_osc_mon_short_lobes_never_grow_a_chain(void **state)
{
    (void)state;
    fja_osc_mon_t m;
    fresh(&m);
    float hp = 0.0f;
    /* lobes of 4 ticks (FJA_OSC_MON_LOBE_MIN_TICKS is 5) growing 1.5 each: 8 of them */
    const wave_t w = {.half_period = 4u, .alternate = true, .amp_nm = 1.0f, .growth = 1.5f};
    assert_int_equal(drive(&m, &w, 32u, &hp), -1);
    assert_true(m.peak_grow <= 1u); /* one 5-tick lobe where the low-pass shifts a crossing */
}

static void test_osc_mon_the_growth_floor_follows_the_joint_count(void **state)
{
    (void)state;
    fja_osc_mon_t m;
    float hp = 0.0f;
    /* the 19-bit ringing above, on a 14-bit count: its floor of 30.7 N m
     * is above every lobe (1.5 to 28.3 N m over six) */
    assert_int_equal(fja_osc_mon_init(&m, &k_cfg, k_count_14bit_rad), FJA_OK);
    assert_int_equal(quiet(&m, FJA_OSC_MON_SETTLE_TICKS, &hp), -1);
    assert_int_equal(ringing(&m, 1.8f, 54u, &hp), -1);
    assert_true(m.peak_grow <= 1u);
}

static void test_osc_mon_a_desired_torque_that_moves_restarts_the_growth(void **state)
{
    (void)state;
    fja_osc_mon_t m;
    fresh(&m);
    float hp = 0.0f;
    const wave_t w = {.half_period = 9u,
                      .alternate = true,
                      .amp_nm = 1.0f,
                      .growth = 1.8f,
                      .tau_des_step_nm = 0.6f};
    assert_int_equal(drive(&m, &w, 54u, &hp), -1);
    assert_true(m.peak_grow <= 2u); /* no chain spans a move of the desired torque */
}

static void test_osc_mon_lobes_longer_than_the_half_period_bound_never_grow(void **state)
{
    (void)state;
    fja_osc_mon_t m;
    fresh(&m);
    float hp = 0.0f;
    /* 31 ticks a lobe, one past half_period_max_ticks */
    const wave_t w = {.half_period = 31u, .alternate = true, .amp_nm = 1.0f, .growth = 1.8f};
    assert_int_equal(drive(&m, &w, 186u, &hp), -1);
    assert_true(m.peak_grow <= 1u); /* the first, shorter lobe alone */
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
        cmocka_unit_test(test_osc_mon_a_growing_ringing_trips_in_its_fourth_lobe),
        cmocka_unit_test(test_osc_mon_a_ringing_that_grows_slowly_or_not_is_no_chain),
        cmocka_unit_test(test_osc_mon_short_lobes_never_grow_a_chain),
        cmocka_unit_test(test_osc_mon_the_growth_floor_follows_the_joint_count),
        cmocka_unit_test(test_osc_mon_a_desired_torque_that_moves_restarts_the_growth),
        cmocka_unit_test(test_osc_mon_lobes_longer_than_the_half_period_bound_never_grow),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
