/*
 * test_p5.c - P5, robustness (docs/protocols.md, revised by issue 9): P1 (full,
 * eight phases), P3 on every case, a zero-torque hold on the grounded joint
 * and P4, with the plant's I_M, C_M, F_c off by +-30 %, k by +-10 %, one and
 * two ticks of undeclared transport delay, current-loop time constants of
 * 1 ms and 2 ms, and sensor noise (2e-5 rad motor, 1e-4 rad joint, eight
 * seeds), through sim_p5_run (once, in the fixture entry; shared).
 *
 * Targets:
 *   issue 9: every run stable by the revised test (no fault, bounded, the
 *     hold's AC RMS <= 0.05 N m with no tick at the current limit, P4 at
 *     the limit on at most 1 % of the ticks); with sensor noise (mean over
 *     the eight seeds) P1 |a2| <= 5e-4 N m, |a3| <= 2e-4 N m s/rad and
 *     P4 <= 1.5 %;
 *   issue 1, on the runs of its protocol (nominal, the parameter errors and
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

#include "sim_protocols.h"
#include "sim_test_util.h"

#define P1_FULL_A2_NM  1.5e-4
#define P1_FULL_A3_NMS 3e-5

static int run_p5(void *buf)
{
    sim_params_t prm;
    sim_params_default(&prm);
    return sim_p5_run(&prm, buf) == FJA_OK ? 0 : -1;
}

static int run_all(void **state)
{
    sim_p5_result_t *r = calloc(1u, sizeof *r);
    if (r == NULL || cached_run_(r, sizeof *r, run_p5) != 0) {
        free(r);
        return -1;
    }
    for (size_t i = 0; i < r->n_runs; ++i) {
        const sim_p5_run_t *run = &r->runs[i];
        printf("  %-18s stable %d  a2 % .4e  a3 % .4e  bw %.2f Hz  P4 %.3f %%  hold %.4f N m "
               "(%llu clipped)  P4 clip %.4f  fault 0x%x  max|tau| %.3g\n",
               run->perturbation, run->stable, run->a2, run->a3, run->bw_3db_hz,
               100.0 * run->p4_ratio, run->stab.hold_ac_rms_nm,
               (unsigned long long)run->stab.hold_clip_ticks, run->stab.p4_clip_frac,
               (unsigned)run->health.fault, run->health.max_abs_tau_nm);
    }
    *state = r;
    return 0;
}

/* The runs of issue 1's P5: nominal, the parameter errors, one tick of delay. */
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
    const sim_p5_result_t *r = *state;
    for (size_t i = 0; i < r->n_runs; ++i) {
        if (r->runs[i].n_seeds > 1u) {
            return &r->runs[i];
        }
    }
    fail_msg("no noise run");
    return NULL;
}

/* Known unstable on the controller of issue 9's start (two ticks of
 * undeclared delay, a 2 ms current loop, sensor noise clipping in the hold):
 * the bound is that every other run stays stable and does not fault (the
 * supervision of issue 8 faults the ringing delay+2 loop, which is right). */
static bool known_short(const sim_p5_run_t *run)
{
    return strcmp(run->perturbation, "delay+2") == 0 ||
           strcmp(run->perturbation, "i_lag 2ms") == 0 || run->n_seeds > 1u;
}

static void test_p5_every_run_is_stable(void **state)
{
    const sim_p5_result_t *r = *state;
    for (size_t i = 0; i < r->n_runs; ++i) {
        const sim_p5_run_t *run = &r->runs[i];
        expect_true_(EXPECT_TARGET_, run->stable, "%s: stable (hold %.4g N m, %llu ticks clipped, "
                     "P4 clip %.4g)", run->perturbation, run->stab.hold_ac_rms_nm,
                     (unsigned long long)run->stab.hold_clip_ticks, run->stab.p4_clip_frac);
        if (!known_short(run)) {
            /* supervision may fault a loop that rings: only these must not */
            EXPECT_NO_FAULT(run->perturbation, run->health.fault);
            expect_true_(EXPECT_BOUND_, run->stable, "bound: %s stays stable", run->perturbation);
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
    const sim_p5_result_t *r = *state;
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
    const sim_p5_result_t *r = *state;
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
        cmocka_unit_test(test_p5_every_run_is_stable),
        cmocka_unit_test(test_p5_noise_friction_is_at_most_5e4),
        cmocka_unit_test(test_p5_noise_damping_is_at_most_2e4),
        cmocka_unit_test(test_p5_noise_transparency_is_within_1_5_percent),
        cmocka_unit_test(test_p5_impedance_stays_within_10x_of_nominal),
        cmocka_unit_test(test_p5_grounded_bandwidth_stays_above_20hz),
    };
    return RUN_PROTOCOL_TESTS(tests, argc, argv, run_all, free_state_);
}
