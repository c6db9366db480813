// SPDX-License-Identifier: Apache-2.0
/*
 * test_p5.c - P5, robustness (docs/protocols.md): P1 (full, eight phases),
 * P3 on every case (hip_m included), and the stability verdict (a
 * zero-torque hold on the grounded joint, P4 and the friction-free
 * ring-down), with the plant's I_M, C_M, F_c off by +-30 %, k by +-10 %,
 * one tick of undeclared transport delay, undeclared current-loop time
 * constants of 1 ms and 1.5 ms, a 2 ms current loop declared in the
 * configuration, and sensor noise (2e-5 rad motor, 1e-4 rad joint, eight
 * seeds), through sim_p5_run (once, in the fixture entry; shared), on the
 * default reference and on the hires one (19-bit joint encoder).  Two
 * undeclared ticks are no P5 run: they are P5's supervision cases
 * (sim_p5_supervision_case), which must latch OSCILLATION first within
 * 100 ms and zero the current.
 *
 * Targets:
 *   every run stable (no fault, bounded, the hold's AC RMS <= 0.05 N m with
 *     no tick at the current limit, P4 at the limit on at most 1 % of the
 *     ticks, and the ring-down: without F_c and d_0, |tau_A - tau_des|
 *     below 0.05 N m within 0.5 s of a 1 N m step and to the end of the
 *     1.5 s window); with sensor noise (mean over the eight seeds) P1
 *     |a2| <= 5e-4 N m, |a3| <= 2e-4 N m s/rad and P4 <= 1.5 %;
 *   19-bit: every run stable, with the bounds of the 14-bit runs;
 *   the first targets, on the runs of the original protocol (nominal, the parameter errors and
 *     one tick of delay): |a2| <= 1.5e-3 N m, |a3| <= 3e-4 N m s/rad (10x
 *     the P1 targets) and grounded bandwidth >= 20 Hz.
 */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "fja_fault.h"
#include "sim_protocols.h"
#include "sim_test_util.h"

#define P1_FULL_A2_NM  1.5e-4
#define P1_FULL_A3_NMS 3e-5

/* The default reference (14-bit joint encoder), then the hires one (19-bit). */
typedef struct {
    sim_p5_result_t def;
    sim_p5_result_t hires;
} p5_both_t;

static int run_p5(void *buf)
{
    p5_both_t *b = buf;
    sim_params_t prm;
    sim_params_default(&prm);
    sim_params_t hires = prm;
    if (sim_params_set_reference(&hires, "hires", NULL, 0u) != FJA_OK) {
        return -1;
    }
    return sim_p5_run(&prm, &b->def) == FJA_OK && sim_p5_run(&hires, &b->hires) == FJA_OK ? 0 : -1;
}

static void print_runs(const char *ref, const sim_p5_result_t *r)
{
    printf("  %s:\n", ref);
    for (size_t i = 0; i < r->n_runs; ++i) {
        const sim_p5_run_t *run = &r->runs[i];
        printf("  %-18s stable %d  a2 % .4e  a3 % .4e  bw %.2f Hz  P4 %.3f %%  hold %.4f N m "
               "(%llu clipped)  P4 clip %.4f  ring-down %.3f s (tail %.4f, offset % .4f N m)  "
               "fault 0x%x  max|tau| %.3g\n",
               run->perturbation, run->stable, run->a2, run->a3, run->bw_3db_hz,
               100.0 * run->p4_ratio, run->stab.hold_ac_rms_nm,
               (unsigned long long)run->stab.hold_clip_ticks, run->stab.p4_clip_frac,
               run->stab.ring_down_s, run->stab.ring_down_tail_nm, run->stab.ring_down_offset_nm,
               (unsigned)run->health.fault, run->health.max_abs_tau_nm);
    }
    for (size_t c = 0; c < SIM_SUP_CASES; ++c) {
        const sim_sup_result_t *sup = &r->supervision[c];
        printf("  supervision %-18s +%u ticks: first cause %u after %.3f s, value %.3g, "
               "%u ticks of current after it\n",
               sup->name, (unsigned)sup->undeclared_ticks, (unsigned)sup->first_cause, sup->trip_s,
               sup->fault_value, (unsigned)sup->nonzero_after_trip);
    }
}

static int run_all(void **state)
{
    p5_both_t *b = calloc(1u, sizeof *b);
    if (b == NULL || cached_run_(b, sizeof *b, run_p5) != 0) {
        free(b);
        return -1;
    }
    print_runs("default (14-bit joint encoder)", &b->def);
    print_runs("hires (19-bit joint encoder)", &b->hires);
    *state = b;
    return 0;
}

/* The tests below read the default reference's result; the hires entries name theirs. */
static const sim_p5_result_t *def_result(void **state)
{
    return &((const p5_both_t *)*state)->def;
}

/* The runs of P5: nominal, the parameter errors, one tick of delay. */
static bool in_issue1_protocol(const sim_p5_run_t *run)
{
    const char *p = run->perturbation;
    if (strncmp(p, "delay+", 6) == 0) {
        return strcmp(p, "delay+1") == 0;
    }
    return strncmp(p, "i_lag", 5) != 0 && strncmp(p, "noise", 5) != 0;
}

static const sim_p5_run_t *noise_run(void **state)
{
    const sim_p5_result_t *r = def_result(state);
    for (size_t i = 0; i < r->n_runs; ++i) {
        if (r->runs[i].n_seeds > 1u) {
            return &r->runs[i];
        }
    }
    fail_msg("no noise run");
    return NULL;
}

/* The list of the revised P5, in its order. */
static const char *const k_runs[] = {"nominal",
                                     "I_M+30%",
                                     "I_M-30%",
                                     "C_M+30%",
                                     "C_M-30%",
                                     "F_c+30%",
                                     "F_c-30%",
                                     "k+10%",
                                     "k-10%",
                                     "delay+1",
                                     "i_lag 1ms",
                                     "i_lag 1.5ms",
                                     "i_lag 2ms declared",
                                     "noise x8"};

static bool is_stiffness_run(const sim_p5_run_t *run)
{
    return strncmp(run->perturbation, "k+", 2) == 0 || strncmp(run->perturbation, "k-", 2) == 0;
}

/*
 * Known short on the present controller, for measured reasons:
 *  - sensor noise: the hold clips (8 ticks over the seeds) and the
 *    ring-down's |tau_A - tau_des| has noise peaks above 0.05 N m to the
 *    end of the window (0.12 N m worst seed);
 *  - k off by +-10 %: the ring-down settles to a static error of
 *    +-0.100 N m, the stiffness error itself (the torque is the measured
 *    deflection times the nominal k), twice the 0.05 N m band about
 *    tau_des; it does not ring (tail less that offset <= 0.003 N m) and
 *    every other part of the verdict passes.
 * Every other run must stay stable and must not fault.
 */
static bool known_short(const sim_p5_run_t *run)
{
    return run->n_seeds > 1u || is_stiffness_run(run);
}

/* The bounds of a k+-10 % run: only the static error misses the band. */
static void stiffness_run_bounds(const sim_p5_run_t *run)
{
    char what[96];
    const sim_stability_t *st = &run->stab;
    EXPECT_NO_FAULT(run->perturbation, run->health.fault);
    (void)snprintf(what, sizeof what, "%s: ring-down static error |offset| [N m]",
                   run->perturbation);
    BOUND_LE(what, fabs(st->ring_down_offset_nm), 0.105);
    (void)snprintf(what, sizeof what, "%s: ring-down tail less |offset| [N m]", run->perturbation);
    BOUND_LE(what, st->ring_down_tail_nm - fabs(st->ring_down_offset_nm), 0.01);
    (void)snprintf(what, sizeof what, "%s: hold AC RMS [N m]", run->perturbation);
    BOUND_LE(what, st->hold_ac_rms_nm, 0.05);
    (void)snprintf(what, sizeof what, "%s: hold ticks at the limit", run->perturbation);
    BOUND_LE(what, (double)st->hold_clip_ticks, 0.0);
    (void)snprintf(what, sizeof what, "%s: P4 ticks at the limit (fraction)", run->perturbation);
    BOUND_LE(what, st->p4_clip_frac, 0.01);
}

static void test_p5_runs_are_the_revised_list(void **state)
{
    const sim_p5_result_t *r = def_result(state);
    const size_t n = sizeof k_runs / sizeof k_runs[0];
    expect_true_(EXPECT_HARD_, r->n_runs == n, "P5 ran %zu runs, the list has %zu", r->n_runs, n);
    for (size_t i = 0; i < r->n_runs && i < n; ++i) {
        expect_true_(EXPECT_HARD_, strcmp(r->runs[i].perturbation, k_runs[i]) == 0,
                     "run %zu is '%s', the list's is '%s'", i, r->runs[i].perturbation, k_runs[i]);
    }
    expect_done();
}

static void every_run_is_stable(const sim_p5_result_t *r)
{
    for (size_t i = 0; i < r->n_runs; ++i) {
        const sim_p5_run_t *run = &r->runs[i];
        expect_true_(EXPECT_TARGET_, run->stable,
                     "%s: stable (hold %.4g N m, %llu ticks clipped, "
                     "P4 clip %.4g, ring-down %.4g s)",
                     run->perturbation, run->stab.hold_ac_rms_nm,
                     (unsigned long long)run->stab.hold_clip_ticks, run->stab.p4_clip_frac,
                     run->stab.ring_down_s);
        if (is_stiffness_run(run)) {
            stiffness_run_bounds(run);
        } else if (run->n_seeds > 1u) {
            /* short for the noise peaks of its ring-down only: no seed
             * latches a fault, the hold and P4 keep their limits, and the
             * worst seed's tail is no larger than an ideal loop's on the
             * same readings (ring_down_floor_tail_nm, docs/results.md) */
            EXPECT_NO_FAULT(run->perturbation, run->health.fault);
            char what[96];
            (void)snprintf(what, sizeof what, "%s: hold AC RMS [N m]", run->perturbation);
            BOUND_LE(what, run->stab.hold_ac_rms_nm, 0.05);
            (void)snprintf(what, sizeof what, "%s: hold ticks at the limit", run->perturbation);
            BOUND_LE(what, (double)run->stab.hold_clip_ticks, 0.0);
            (void)snprintf(what, sizeof what, "%s: P4 ticks at the limit (fraction)",
                           run->perturbation);
            BOUND_LE(what, run->stab.p4_clip_frac, 0.01);
            (void)snprintf(what, sizeof what, "%s: ring-down tail [N m]", run->perturbation);
            BOUND_LE(what, run->stab.ring_down_tail_nm, run->stab.ring_down_floor_tail_nm);
        } else if (!known_short(run)) {
            /* supervision may fault a loop that rings: only these must not */
            EXPECT_NO_FAULT(run->perturbation, run->health.fault);
            expect_true_(EXPECT_BOUND_, run->stable, "bound: %s stays stable", run->perturbation);
        }
    }
    expect_done();
}

static void test_p5_every_run_is_stable(void **state)
{
    every_run_is_stable(def_result(state));
}

/* The 19-bit target: every run stable, the same list and bounds. */
static void test_p5_hires_every_run_is_stable(void **state)
{
    every_run_is_stable(&((const p5_both_t *)*state)->hires);
}

/* Two undeclared ticks: the supervision latches OSCILLATION first, within
 * 100 ms of the onset, and the current stays zero from then on. */
static void supervision_targets(const sim_p5_result_t *r, const char *ref)
{
    for (size_t c = 0; c < SIM_SUP_CASES; ++c) {
        const sim_sup_result_t *sup = &r->supervision[c];
        char what[96];
        expect_true_(EXPECT_HARD_, sup->undeclared_ticks == 2u, "%s: %u undeclared ticks",
                     sup->name, (unsigned)sup->undeclared_ticks);
        expect_true_(EXPECT_HARD_, sup->first_cause == FJA_FAULT_OSCILLATION,
                     "%s%s: first cause %u, OSCILLATION is %u", ref, sup->name,
                     (unsigned)sup->first_cause, (unsigned)FJA_FAULT_OSCILLATION);
        (void)snprintf(what, sizeof what, "%s%s: latched after the onset [s] (nan: never)", ref,
                       sup->name);
        EXPECT_LE(what, sup->trip_s, 0.1);
        (void)snprintf(what, sizeof what, "%s%s: ticks of current after the latching", ref,
                       sup->name);
        expect_true_(EXPECT_HARD_, sup->nonzero_after_trip == 0u, "%s: %u", what,
                     (unsigned)sup->nonzero_after_trip);
    }
    expect_done();
}

static void test_p5_two_undeclared_ticks_latch_oscillation_within_100ms(void **state)
{
    supervision_targets(def_result(state), "");
}

static void test_p5_hires_two_undeclared_ticks_latch_oscillation_within_100ms(void **state)
{
    supervision_targets(&((const p5_both_t *)*state)->hires, "hires ");
}

static void test_p5_ring_down_settles_within_half_a_second(void **state)
{
    const sim_p5_result_t *r = def_result(state);
    for (size_t i = 0; i < r->n_runs; ++i) {
        const sim_p5_run_t *run = &r->runs[i];
        char what[96];
        (void)snprintf(what, sizeof what, "%s: ring-down settling time [s] (nan: never)",
                       run->perturbation);
        EXPECT_LE(what, run->stab.ring_down_s, 0.5);
        if (is_stiffness_run(run)) {
            stiffness_run_bounds(run);
        } else if (run->n_seeds > 1u) {
            /* noise peaks: the worst seed's tail, which this check prints
             * (ctest -R p5.ring_down -V), plus a margin */
            (void)snprintf(what, sizeof what, "%s: ring-down tail [N m]", run->perturbation);
            BOUND_LE(what, run->stab.ring_down_tail_nm, 0.2);
        } else {
            BOUND_LE(what, run->stab.ring_down_s, 0.5);
        }
    }
    expect_done();
}

/* The floor of the runs that miss the ring-down, on both encoders: what an
 * ideal loop (its measured torque equal to tau_des at every tick) would
 * leave on the same readings.  k +-10 %: the static error is the floor's,
 * (k_true / k_nom - 1) times the 1 N m step to within the readings' mean
 * error; the loop adds nothing to it.  Noise: the ideal loop's own tail is
 * beyond the 0.05 N m band. */
static void ring_down_floors(const sim_p5_result_t *r, const char *ref)
{
    for (size_t i = 0; i < r->n_runs; ++i) {
        const sim_p5_run_t *run = &r->runs[i];
        const sim_stability_t *st = &run->stab;
        char what[112];
        if (is_stiffness_run(run)) {
            const double d_k = run->perturbation[1] == '+' ? 0.1 : -0.1;
            printf("%s%s: offset %.6f, floor offset %.6f, (k_true/k_nom - 1) x step %.6f N m\n",
                   ref, run->perturbation, st->ring_down_offset_nm, st->ring_down_floor_offset_nm,
                   d_k);
            (void)snprintf(what, sizeof what, "%s%s: |offset - floor offset| [N m]", ref,
                           run->perturbation);
            EXPECT_ABS_LE(what, st->ring_down_offset_nm - st->ring_down_floor_offset_nm, 2e-5);
            (void)snprintf(what, sizeof what, "%s%s: |floor offset - (k_true/k_nom - 1) step|", ref,
                           run->perturbation);
            EXPECT_ABS_LE(what, st->ring_down_floor_offset_nm - d_k, 5e-4);
        } else if (run->n_seeds > 1u) {
            printf("%s%s: tail %.4f, floor tail %.4f N m (worst seeds)\n", ref, run->perturbation,
                   st->ring_down_tail_nm, st->ring_down_floor_tail_nm);
            (void)snprintf(what, sizeof what, "%s%s: floor tail [N m]", ref, run->perturbation);
            EXPECT_GE(what, st->ring_down_floor_tail_nm, 0.05);
        }
    }
}

static void test_p5_ring_down_floors_explain_the_short_runs(void **state)
{
    ring_down_floors(def_result(state), "");
    ring_down_floors(&((const p5_both_t *)*state)->hires, "hires ");
    expect_done();
}

/* "Every case of P3": the five cases ran on every plant, hip_m included. */
static void test_p5_every_case_of_p3_ran(void **state)
{
    const sim_p5_result_t *r = def_result(state);
    for (size_t i = 0; i < r->n_runs; ++i) {
        const sim_p5_run_t *run = &r->runs[i];
        for (size_t k = 0; k < SIM_P3_CASES; ++k) {
            const bool ok = isfinite(run->bw_case_hz[k]) &&
                            isfinite(run->max_gain_db_8hz_case[k]) &&
                            isfinite(run->max_lag_deg_8hz_case[k]);
            expect_true_(EXPECT_HARD_, ok,
                         "%s, case %zu: bw %.4g Hz, |gain| %.4g dB, lag %.4g deg, finite",
                         run->perturbation, k, run->bw_case_hz[k], run->max_gain_db_8hz_case[k],
                         run->max_lag_deg_8hz_case[k]);
        }
    }
    expect_done();
}

static void test_p5_noise_friction_is_at_most_5e4(void **state)
{
    const sim_p5_run_t *run = noise_run(state);
    EXPECT_ABS_LE("noise: mean a2 [N m]", run->a2, 5e-4);
    expect_done();
}

static void test_p5_noise_damping_is_at_most_2e4(void **state)
{
    const sim_p5_run_t *run = noise_run(state);
    EXPECT_ABS_LE("noise: mean a3 [N m s/rad]", run->a3, 2e-4);
    expect_done();
}

static void test_p5_noise_transparency_is_within_1_5_percent(void **state)
{
    const sim_p5_run_t *run = noise_run(state);
    EXPECT_LE("noise: mean P4 rms_full / rms_none", run->p4_ratio, 0.015);
    expect_done();
}

static void test_p5_impedance_stays_within_10x_of_nominal(void **state)
{
    const sim_p5_result_t *r = def_result(state);
    for (size_t i = 0; i < r->n_runs; ++i) {
        const sim_p5_run_t *run = &r->runs[i];
        if (!in_issue1_protocol(run)) {
            continue;
        }
        EXPECT_ABS_LE(run->perturbation, run->a2, 10.0 * P1_FULL_A2_NM);
        EXPECT_ABS_LE(run->perturbation, run->a3, 10.0 * P1_FULL_A3_NMS);
    }
    expect_done();
}

static void test_p5_grounded_bandwidth_stays_above_20hz(void **state)
{
    const sim_p5_result_t *r = def_result(state);
    for (size_t i = 0; i < r->n_runs; ++i) {
        if (in_issue1_protocol(&r->runs[i])) {
            EXPECT_GE(r->runs[i].perturbation, r->runs[i].bw_3db_hz, 20.0);
        }
    }
    expect_done();
}

int main(int argc, char **argv)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_p5_runs_are_the_revised_list),
        cmocka_unit_test(test_p5_every_run_is_stable),
        cmocka_unit_test(test_p5_hires_every_run_is_stable),
        cmocka_unit_test(test_p5_two_undeclared_ticks_latch_oscillation_within_100ms),
        cmocka_unit_test(test_p5_hires_two_undeclared_ticks_latch_oscillation_within_100ms),
        cmocka_unit_test(test_p5_ring_down_settles_within_half_a_second),
        cmocka_unit_test(test_p5_ring_down_floors_explain_the_short_runs),
        cmocka_unit_test(test_p5_every_case_of_p3_ran),
        cmocka_unit_test(test_p5_noise_friction_is_at_most_5e4),
        cmocka_unit_test(test_p5_noise_damping_is_at_most_2e4),
        cmocka_unit_test(test_p5_noise_transparency_is_within_1_5_percent),
        cmocka_unit_test(test_p5_impedance_stays_within_10x_of_nominal),
        cmocka_unit_test(test_p5_grounded_bandwidth_stays_above_20hz),
    };
    return RUN_PROTOCOL_TESTS(tests, argc, argv, run_all, free_state_);
}
