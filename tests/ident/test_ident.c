// SPDX-License-Identifier: Apache-2.0
/*
 * test_ident.c - the identification excitation generator (firmware/control/fja_ident.h).
 *
 * The references are computed here from the definitions: the LFSR period by
 * counting, the sequence length from duration / period.
 */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "fja_ident.h"
#include "fja_math.h"

static fja_ident_cfg_t prbs_cfg(void)
{
    return (fja_ident_cfg_t){
        .kind = FJA_IDENT_PRBS,
        .period_s = 1.0e-3f,
        .current_limit_a = 6.0f,
        .amplitude_a = 1.0f,
        .bias_a = 0.0f,
        .duration_s = 2.0f,
        .prbs_order = 11u,
        .prbs_hold_ticks = 25u,
        .prbs_seed = 1u,
        .chirp_f0_hz = 0.0f,
        .chirp_f1_hz = 0.0f,
    };
}

static fja_ident_cfg_t chirp_cfg(void)
{
    fja_ident_cfg_t c = prbs_cfg();
    c.kind = FJA_IDENT_CHIRP;
    c.chirp_f0_hz = 1.0f;
    c.chirp_f1_hz = 40.0f;
    return c;
}

/* Run a whole sequence; returns the largest |i| and checks the bound on every tick. */
static float run_and_check_bound(const fja_ident_cfg_t *cfg, uint32_t extra_ticks)
{
    fja_ident_t g;
    assert_int_equal(fja_ident_init(&g, cfg), FJA_OK);
    const float bound = fabsf(cfg->bias_a) + cfg->amplitude_a;
    float peak = 0.0f;
    const uint32_t n = fja_ident_length_ticks(&g) + extra_ticks;
    for (uint32_t k = 0u; k < n; k++) {
        const float i = fja_ident_step(&g);
        assert_true(isfinite(i));
        assert_true(fabsf(i) <= bound);
        assert_true(fabsf(i) <= FJA_IDENT_MAX_FRACTION * cfg->current_limit_a);
        if (fabsf(i) > peak) {
            peak = fabsf(i);
        }
    }
    return peak;
}

static void test_ident_prbs_never_exceeds_its_amplitude_bound(void **state)
{
    (void)state;
    static const float biases[] = {0.0f, 0.7f, -0.7f, 2.0f};
    for (size_t b = 0; b < sizeof biases / sizeof biases[0]; b++) {
        fja_ident_cfg_t c = prbs_cfg();
        c.bias_a = biases[b];
        c.amplitude_a = 3.0f - fabsf(biases[b]); /* exactly at 50 % of the limit */
        c.prbs_hold_ticks = 1u;
        const float peak = run_and_check_bound(&c, 100u);
        assert_float_equal(peak, 3.0f, 1e-6f);
    }
}

static void test_ident_chirp_never_exceeds_its_amplitude_bound(void **state)
{
    (void)state;
    fja_ident_cfg_t c = chirp_cfg();
    c.amplitude_a = 2.5f;
    c.bias_a = -0.5f;
    c.chirp_f1_hz = 500.0f; /* up to Nyquist: the worst case for rounding */
    c.duration_s = 10.0f;
    const float peak = run_and_check_bound(&c, 100u);
    assert_true(peak > 2.9f);
}

static void test_ident_ends_after_its_duration_with_zero_current(void **state)
{
    (void)state;
    const fja_ident_cfg_t cfgs[2] = {prbs_cfg(), chirp_cfg()};
    for (size_t j = 0; j < 2; j++) {
        fja_ident_t g;
        assert_int_equal(fja_ident_init(&g, &cfgs[j]), FJA_OK);
        assert_int_equal(fja_ident_length_ticks(&g), 2000u);
        uint32_t nonzero = 0u;
        for (uint32_t k = 0u; k < 2000u; k++) {
            assert_false(fja_ident_done(&g));
            nonzero += fja_ident_step(&g) != 0.0f ? 1u : 0u;
        }
        assert_true(nonzero > 1900u);
        assert_true(fja_ident_done(&g));
        for (uint32_t k = 0u; k < 5000u; k++) {
            assert_true(fja_ident_step(&g) == 0.0f);
        }
        assert_true(fja_ident_done(&g));
    }
}

static void test_ident_abort_returns_zero_at_once(void **state)
{
    (void)state;
    fja_ident_cfg_t c = prbs_cfg();
    c.bias_a = 1.0f;
    fja_ident_t g;
    assert_int_equal(fja_ident_init(&g, &c), FJA_OK);
    (void)fja_ident_step(&g);
    fja_ident_abort(&g);
    assert_true(fja_ident_done(&g));
    assert_true(fja_ident_step(&g) == 0.0f);
    /* NULL and uninitialised instances command nothing. */
    assert_true(fja_ident_step(NULL) == 0.0f);
    assert_true(fja_ident_done(NULL));
    fja_ident_t blank;
    memset(&blank, 0, sizeof blank);
    assert_true(fja_ident_step(&blank) == 0.0f);
}

static void expect_reject(const fja_ident_cfg_t *c, int code)
{
    fja_ident_t g;
    memset(&g, 0x5a, sizeof g);
    fja_ident_t before;
    memcpy(&before, &g, sizeof g);
    assert_int_equal(fja_ident_init(&g, c), code);
    assert_memory_equal(&g, &before, sizeof g); /* untouched on error */
}

static void test_ident_rejects_bad_parameters(void **state)
{
    (void)state;
    fja_ident_t g;
    const fja_ident_cfg_t ok = prbs_cfg();
    assert_int_equal(fja_ident_init(NULL, &ok), FJA_ERR_NULL);
    assert_int_equal(fja_ident_init(&g, NULL), FJA_ERR_NULL);

    fja_ident_cfg_t c;
    float *const floats[] = {&c.period_s, &c.current_limit_a, &c.amplitude_a, &c.bias_a,
                             &c.duration_s};
    for (size_t f = 0; f < sizeof floats / sizeof floats[0]; f++) {
        c = ok;
        *floats[f] = NAN;
        expect_reject(&c, FJA_ERR_NONFINITE);
        c = ok;
        *floats[f] = INFINITY;
        expect_reject(&c, FJA_ERR_NONFINITE);
    }
    c = chirp_cfg();
    c.chirp_f0_hz = NAN;
    expect_reject(&c, FJA_ERR_NONFINITE);
    c = chirp_cfg();
    c.chirp_f1_hz = INFINITY;
    expect_reject(&c, FJA_ERR_NONFINITE);

    struct {
        const char *what;
        fja_ident_cfg_t c;
    } bad[24];
    size_t nb = 0;
#define BAD(field, value)                   \
    do {                                    \
        bad[nb].c = ok;                     \
        bad[nb].c.field = (value);          \
        bad[nb].what = #field " = " #value; \
        nb++;                               \
    } while (0)
    BAD(amplitude_a, 3.01f); /* above 50 % of 6 A */
    BAD(amplitude_a, 0.0f);
    BAD(amplitude_a, -1.0f);
    BAD(bias_a, 2.5f); /* 2.5 + 1 > 3 */
    BAD(bias_a, -2.5f);
    BAD(current_limit_a, 0.0f);
    BAD(current_limit_a, 1.9f); /* 1 A is then above 50 % */
    BAD(duration_s, 0.0f);
    BAD(duration_s, -1.0f);
    BAD(duration_s, 0.0004f); /* less than one tick */
    BAD(duration_s, 3601.0f);
    BAD(period_s, 0.0f);
    BAD(period_s, 0.2f);
    BAD(prbs_order, 2u);
    BAD(prbs_order, 32u);
    BAD(prbs_hold_ticks, 0u);
    BAD(prbs_seed, 0u);
    BAD(prbs_seed, 0x800u); /* low 11 bits all zero */
    BAD(kind, (fja_ident_kind_t)7);
#undef BAD
    for (size_t j = 0; j < nb; j++) {
        print_message("rejects %s\n", bad[j].what);
        expect_reject(&bad[j].c, FJA_ERR_RANGE);
    }
    const fja_ident_cfg_t cok = chirp_cfg();
    c = cok;
    c.chirp_f0_hz = 40.0f; /* f0 == f1 */
    expect_reject(&c, FJA_ERR_RANGE);
    c = cok;
    c.chirp_f1_hz = 500.1f; /* above Nyquist at 1 kHz */
    expect_reject(&c, FJA_ERR_RANGE);
    c = cok;
    c.chirp_f0_hz = -1.0f;
    expect_reject(&c, FJA_ERR_RANGE);
    /* The edges are accepted. */
    c = ok;
    c.amplitude_a = 2.0f;
    c.bias_a = -1.0f;
    assert_int_equal(fja_ident_init(&g, &c), FJA_OK);
    c = cok;
    c.chirp_f1_hz = 500.0f;
    assert_int_equal(fja_ident_init(&g, &c), FJA_OK);
}

static void test_ident_is_deterministic_and_reset_repeats_it(void **state)
{
    (void)state;
    const fja_ident_cfg_t cfgs[2] = {prbs_cfg(), chirp_cfg()};
    for (size_t j = 0; j < 2; j++) {
        fja_ident_t a;
        fja_ident_t b;
        assert_int_equal(fja_ident_init(&a, &cfgs[j]), FJA_OK);
        assert_int_equal(fja_ident_init(&b, &cfgs[j]), FJA_OK);
        float first[300];
        for (int k = 0; k < 300; k++) {
            first[k] = fja_ident_step(&a);
            assert_true(first[k] == fja_ident_step(&b)); /* side by side, bit for bit */
        }
        fja_ident_reset(&a);
        for (int k = 0; k < 300; k++) {
            assert_true(first[k] == fja_ident_step(&a));
        }
    }
    /* Another seed gives another sequence. */
    fja_ident_cfg_t c2 = prbs_cfg();
    c2.prbs_seed = 12345u;
    c2.prbs_hold_ticks = 1u;
    fja_ident_cfg_t c1 = prbs_cfg();
    c1.prbs_hold_ticks = 1u;
    fja_ident_t g1;
    fja_ident_t g2;
    assert_int_equal(fja_ident_init(&g1, &c1), FJA_OK);
    assert_int_equal(fja_ident_init(&g2, &c2), FJA_OK);
    int differ = 0;
    for (int k = 0; k < 100; k++) {
        differ += fja_ident_step(&g1) != fja_ident_step(&g2);
    }
    assert_true(differ > 10);
}

/* Every order's taps give the maximal period 2^n - 1 and a balanced sequence. */
static void test_ident_prbs_is_maximal_length(void **state)
{
    (void)state;
    for (uint8_t order = FJA_IDENT_PRBS_ORDER_MIN; order <= 20u; order++) {
        fja_ident_cfg_t c = prbs_cfg();
        c.prbs_order = order;
        c.prbs_hold_ticks = 1u;
        c.amplitude_a = 1.0f;
        c.duration_s = 3000.0f; /* longer than 2^20 ticks */
        fja_ident_t g;
        assert_int_equal(fja_ident_init(&g, &c), FJA_OK);
        const uint32_t period = (1u << order) - 1u;
        const uint32_t start = fja_ident_prbs_register(&g);
        uint32_t ones = 0u;
        uint32_t first_return = 0u;
        for (uint32_t k = 1u; k <= period; k++) {
            ones += fja_ident_step(&g) > 0.0f ? 1u : 0u;
            if (fja_ident_prbs_register(&g) == start && first_return == 0u) {
                first_return = k;
            }
        }
        if (first_return != period) {
            fail_msg("order %u: register returns after %u steps, not %u", (unsigned)order,
                     (unsigned)first_return, (unsigned)period);
        }
        assert_int_equal(ones, 1u << (order - 1u)); /* one more +1 than -1 */
    }
}

static void test_ident_prbs_holds_each_bit_for_its_ticks(void **state)
{
    (void)state;
    fja_ident_cfg_t c = prbs_cfg();
    c.prbs_hold_ticks = 7u;
    fja_ident_t g;
    assert_int_equal(fja_ident_init(&g, &c), FJA_OK);
    for (int bit = 0; bit < 100; bit++) {
        const float v = fja_ident_step(&g);
        assert_true(v == 1.0f || v == -1.0f);
        for (int k = 1; k < 7; k++) {
            assert_true(fja_ident_step(&g) == v);
        }
    }
}

/* The chirp's local frequency, from its zero crossings, follows the sweep. */
static void test_ident_chirp_sweeps_from_f0_to_f1(void **state)
{
    (void)state;
    fja_ident_cfg_t c = chirp_cfg();
    c.duration_s = 20.0f;
    fja_ident_t g;
    assert_int_equal(fja_ident_init(&g, &c), FJA_OK);
    const uint32_t n = fja_ident_length_ticks(&g);
    float prev = fja_ident_step(&g);
    uint32_t crossings_first = 0u;
    uint32_t crossings_last = 0u;
    for (uint32_t k = 1u; k < n; k++) {
        const float v = fja_ident_step(&g);
        if ((prev < 0.0f) != (v < 0.0f)) {
            if (k < 2000u) {
                crossings_first++;
            } else if (k >= n - 2000u) {
                crossings_last++;
            }
        }
        prev = v;
    }
    /* Mean frequency over the first and last 2 s: f0 + 0.05 df and f1 - 0.05 df. */
    const double df = 39.0;
    const double f_first = crossings_first / 4.0;
    const double f_last = crossings_last / 4.0;
    assert_true(fabs(f_first - (1.0 + 0.05 * df)) < 0.5);
    assert_true(fabs(f_last - (40.0 - 0.05 * df)) < 0.5);
}

/* The chirp's sine: within 2e-7 of sin(2 pi p) over the turn, bounded by 1. */
static void test_sin_turn_matches_the_sine_over_a_turn(void **state)
{
    (void)state;
    double worst = 0.0;
    for (uint32_t k = 0u; k < 400000u; ++k) {
        const float p = (float)k / 400000.0f;
        const float v = fja_sin_turn(p);
        assert_true(v >= -1.0f && v <= 1.0f);
        const double e = fabs((double)v - sin(FJA_TWO_PI * (double)p));
        worst = e > worst ? e : worst;
    }
    /* the quarter-turn boundaries, where the branch changes */
    for (uint32_t q = 0u; q < 4u; ++q) {
        const float b = 0.125f + 0.25f * (float)q;
        const float around[3] = {nextafterf(b, 0.0f), b, nextafterf(b, 1.0f)};
        for (size_t i = 0u; i < 3u; ++i) {
            const float p = around[i];
            const double e = fabs((double)fja_sin_turn(p) - sin(FJA_TWO_PI * (double)p));
            worst = e > worst ? e : worst;
        }
    }
    assert_true(worst < 2e-7);
    assert_true(fja_sin_turn(0.25f) == 1.0f && fja_sin_turn(0.75f) == -1.0f);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_ident_prbs_never_exceeds_its_amplitude_bound),
        cmocka_unit_test(test_ident_chirp_never_exceeds_its_amplitude_bound),
        cmocka_unit_test(test_ident_ends_after_its_duration_with_zero_current),
        cmocka_unit_test(test_ident_abort_returns_zero_at_once),
        cmocka_unit_test(test_ident_rejects_bad_parameters),
        cmocka_unit_test(test_ident_is_deterministic_and_reset_repeats_it),
        cmocka_unit_test(test_ident_prbs_is_maximal_length),
        cmocka_unit_test(test_ident_prbs_holds_each_bit_for_its_ticks),
        cmocka_unit_test(test_ident_chirp_sweeps_from_f0_to_f1),
        cmocka_unit_test(test_sin_turn_matches_the_sine_over_a_turn),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
