// SPDX-License-Identifier: Apache-2.0
/*
 * test_p6.c - P6, declared transport delay (docs/protocols.md): with
 * d = 1, 2, 3 ticks declared in the configuration and applied by the plant,
 * P3 on the grounded joint and the male knee, P4 and the stability verdict
 * of P5, through sim_p6_run (once, in the fixture entry; shared).
 * test_p6_cia402.c builds this file with P6_CIA402 defined: the same runs
 * and targets under the cia402 actuation (sim_params.h), its tests named
 * test_p6_cia402_*.
 *
 * Targets, for every d: stable (the verdict includes the friction-free
 * ring-down: tau_A - tau_des within 0.05 N m of a 1 N m step within 0.5 s,
 * and to the end of the 1.5 s window); grounded and male knee within +-1 dB up to
 * 8 Hz, with a lag up to 8 Hz of at most 5 deg plus the delay's own
 * 360 * 8 Hz * d * 1 ms; grounded -3 dB bandwidth >= 25 Hz; P4 <= 1.5 %.
 */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>

#include <cmocka.h>

#include "sim_protocols.h"
#include "sim_test_util.h"

#ifdef P6_CIA402
#define P6_TEST(what) test_p6_cia402_##what
#define P6_LABEL      "cia402, "
#else
#define P6_TEST(what) test_p6_##what
#define P6_LABEL      ""
#endif
#define P6_STR_(x) #x
#define P6_STR(x)  P6_STR_(x)
/* cmocka_unit_test for a name P6_TEST builds (cmocka's macro would name it "P6_TEST(...)"). */
#define P6_UNIT(what)                                          \
    {                                                          \
        P6_STR(P6_TEST(what)), P6_TEST(what), NULL, NULL, NULL \
    }

static int run_p6(void *buf)
{
    sim_params_t prm;
    sim_params_default(&prm);
#ifdef P6_CIA402
    prm.actuation = SIM_ACTUATION_CIA402;
#endif
    return sim_p6_run(&prm, buf) == FJA_OK ? 0 : -1;
}

static int run_all(void **state)
{
    sim_p6_result_t *r = calloc(1u, sizeof *r);
    if (r == NULL || cached_run_(r, sizeof *r, run_p6) != 0) {
        free(r);
        return -1;
    }
    for (size_t i = 0; i < r->n_runs; ++i) {
        const sim_p6_run_t *run = &r->runs[i];
        printf("  " P6_LABEL
               "d = %u: stable %d  P4 %.3f %%  hold %.4f N m (%llu clipped)  P4 clip %.4f  "
               "ring-down %.3f s (tail %.4f N m)\n",
               (unsigned)run->delay_ticks, run->stable, 100.0 * run->p4_ratio,
               run->stab.hold_ac_rms_nm, (unsigned long long)run->stab.hold_clip_ticks,
               run->stab.p4_clip_frac, run->stab.ring_down_s, run->stab.ring_down_tail_nm);
        for (size_t k = 0; k < SIM_P6_CASES; ++k) {
            const sim_p3_case_t *c = &run->cases[k];
            printf(
                "        %-8s |gain| %.3f dB  lag %.2f deg (<= 8 Hz)  bw %.2f Hz  peak %.2f dB\n",
                c->name, c->max_gain_db_8hz, c->max_lag_deg_8hz, c->bw_3db_hz, c->peak_db);
        }
    }
    *state = r;
    return 0;
}

static const sim_p6_result_t *result(void **state)
{
    const sim_p6_result_t *r = *state;
    if (r->n_runs != 3u) {
        fail_msg("P6 ran %zu delays, expected 3", r->n_runs);
    }
    for (size_t i = 0; i < r->n_runs; ++i) {
        EXPECT_NO_FAULT("P6", r->runs[i].stab.health.fault);
#ifdef P6_CIA402
        if (r->runs[i].delay_ticks != i + 1u) {
            fail_msg("P6 run %zu declared %u ticks, expected %zu (the PDO's and %zu more)", i,
                     (unsigned)r->runs[i].delay_ticks, i + 1u, i);
        }
#endif
    }
    return r;
}

static void P6_TEST(every_declared_delay_is_stable)(void **state)
{
    const sim_p6_result_t *r = result(state);
    for (size_t i = 0; i < r->n_runs; ++i) {
        const sim_p6_run_t *run = &r->runs[i];
        expect_true_(EXPECT_TARGET_, run->stable,
                     "d = %u: stable (hold %.4g N m, %llu ticks clipped, P4 clip %.4g)",
                     (unsigned)run->delay_ticks, run->stab.hold_ac_rms_nm,
                     (unsigned long long)run->stab.hold_clip_ticks, run->stab.p4_clip_frac);
    }
    expect_done();
}

static void P6_TEST(every_ring_down_settles_within_half_a_second)(void **state)
{
    const sim_p6_result_t *r = result(state);
    for (size_t i = 0; i < r->n_runs; ++i) {
        const sim_p6_run_t *run = &r->runs[i];
        char what[64];
        (void)snprintf(what, sizeof what, "d = %u: ring-down settling time [s] (nan: never)",
                       (unsigned)run->delay_ticks);
        EXPECT_LE(what, run->stab.ring_down_s, 0.5);
    }
    expect_done();
}

static void P6_TEST(gain_is_within_1db_to_8hz)(void **state)
{
    const sim_p6_result_t *r = result(state);
    for (size_t i = 0; i < r->n_runs; ++i) {
        for (size_t k = 0; k < SIM_P6_CASES; ++k) {
            const sim_p3_case_t *c = &r->runs[i].cases[k];
            EXPECT_LE(c->name, c->max_gain_db_8hz, 1.0);
        }
    }
    expect_done();
}

static void P6_TEST(lag_is_within_5deg_plus_the_delay_to_8hz)(void **state)
{
    const sim_p6_result_t *r = result(state);
    for (size_t i = 0; i < r->n_runs; ++i) {
        const double allowed = 5.0 + 360.0 * 8.0 * (double)r->runs[i].delay_ticks * 1e-3;
        for (size_t k = 0; k < SIM_P6_CASES; ++k) {
            const sim_p3_case_t *c = &r->runs[i].cases[k];
            EXPECT_LE(c->name, c->max_lag_deg_8hz, allowed);
        }
    }
    expect_done();
}

static void P6_TEST(grounded_bandwidth_is_at_least_25hz)(void **state)
{
    const sim_p6_result_t *r = result(state);
    for (size_t i = 0; i < r->n_runs; ++i) {
        EXPECT_GE("grounded bw_3db_hz", r->runs[i].cases[0].bw_3db_hz, 25.0);
    }
    expect_done();
}

static void P6_TEST(transparency_is_within_1_5_percent)(void **state)
{
    const sim_p6_result_t *r = result(state);
    for (size_t i = 0; i < r->n_runs; ++i) {
        EXPECT_LE("P4 rms_full / rms_none", r->runs[i].p4_ratio, 0.015);
    }
    expect_done();
}

int main(int argc, char **argv)
{
    const struct CMUnitTest tests[] = {
        P6_UNIT(every_declared_delay_is_stable),
        P6_UNIT(every_ring_down_settles_within_half_a_second),
        P6_UNIT(gain_is_within_1db_to_8hz),
        P6_UNIT(lag_is_within_5deg_plus_the_delay_to_8hz),
        P6_UNIT(grounded_bandwidth_is_at_least_25hz),
        P6_UNIT(transparency_is_within_1_5_percent),
    };
    return RUN_PROTOCOL_TESTS(tests, argc, argv, run_all, free_state_);
}
