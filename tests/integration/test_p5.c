/*
 * test_p5.c - P5, robustness: P1 (full) and P3 grounded with the plant's
 * I_M, C_M, F_c off by +-30 %, k by +-10 %, and one extra tick of command
 * delay, through sim_p5_run (all runs once, in the group setup).
 *
 * Targets (issues), for every run:
 *   stable: no latched fault, tau_A finite and below stable_tau_bound_nm;
 *   a2 and a3 within 10x of the nominal full-controller values, read as
 *   10x the P1 full-controller targets: |a2| <= 1.5e-3 N m,
 *   |a3| <= 3e-4 N m s/rad (the paper's proposed row is 1.464e-3 and
 *   -2.941e-4: a perturbed plant must still do as well as the paper);
 *   grounded -3 dB bandwidth >= 20 Hz.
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

#define P1_FULL_A2_NM  1.5e-4
#define P1_FULL_A3_NMS 3e-5

static int run_all(void **state)
{
    sim_params_t prm;
    sim_params_default(&prm);
    sim_p5_result_t *r = calloc(1u, sizeof *r);
    if (r == NULL || sim_p5_run(&prm, r) != SIM_OK) {
        free(r);
        return -1;
    }
    for (size_t i = 0; i < r->n_runs; ++i) {
        const sim_p5_run_t *run = &r->runs[i];
        printf("  %-12s stable %d  a2 % .4e  a3 % .4e  bw %.2f Hz  fault 0x%x  max|tau| %.3g\n",
               run->perturbation, run->stable, run->a2, run->a3, run->bw_3db_hz,
               (unsigned)run->health.fault, run->health.max_abs_tau_nm);
    }
    *state = r;
    return 0;
}

static int free_all(void **state)
{
    free(*state);
    return 0;
}

static void test_p5_every_run_is_stable(void **state)
{
    const sim_p5_result_t *r = *state;
    for (size_t i = 0; i < r->n_runs; ++i) {
        expect_true_(r->runs[i].stable, "%s: stable", r->runs[i].perturbation);
    }
    expect_done();
}

static void test_p5_impedance_stays_within_10x_of_nominal(void **state)
{
    const sim_p5_result_t *r = *state;
    for (size_t i = 0; i < r->n_runs; ++i) {
        const sim_p5_run_t *run = &r->runs[i];
        expect_true_(fabs(run->a2) <= 10.0 * P1_FULL_A2_NM, "%s: |a2| = %.4g <= %.4g",
                     run->perturbation, fabs(run->a2), 10.0 * P1_FULL_A2_NM);
        expect_true_(fabs(run->a3) <= 10.0 * P1_FULL_A3_NMS, "%s: |a3| = %.4g <= %.4g",
                     run->perturbation, fabs(run->a3), 10.0 * P1_FULL_A3_NMS);
    }
    expect_done();
}

static void test_p5_grounded_bandwidth_stays_above_20hz(void **state)
{
    const sim_p5_result_t *r = *state;
    for (size_t i = 0; i < r->n_runs; ++i) {
        expect_true_(r->runs[i].bw_3db_hz >= 20.0, "%s: bw %.3g Hz >= 20", r->runs[i].perturbation,
                     r->runs[i].bw_3db_hz);
    }
    expect_done();
}

int main(int argc, char **argv)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_p5_every_run_is_stable),
        cmocka_unit_test(test_p5_impedance_stays_within_10x_of_nominal),
        cmocka_unit_test(test_p5_grounded_bandwidth_stays_above_20hz),
    };
    return RUN_PROTOCOL_TESTS(tests, argc, argv, run_all, free_all);
}
