// SPDX-License-Identifier: Apache-2.0
/*
 * test_p3.c - P3, frequency response of tau_A to tau_des (Fig. 9), through
 * sim_p3_run; all five cases run once in the group setup, on the default
 * reference (14-bit joint encoder) and on the hires one (19-bit).
 *
 * Targets (issues), up to 8 Hz (human motion):
 *   grounded, knee_f, knee_m: |gain| <= 0.5 dB, lag <= 5 deg, peak <= +1 dB;
 *   ankle_f:                  |gain| <= 1 dB,   lag <= 10 deg;
 *   hip_m:                    |gain| <= 1 dB,   lag <= 10 deg (the hip
 *                             class's P3 target);
 *   grounded:                 -3 dB bandwidth >= 30 Hz;
 *   hires, every case:        |gain| <= 1 dB (the 19-bit target);
 * each case names the class whose design it ran (grounded, ankle, knee,
 * knee, hip), and no latched fault in any run.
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

typedef struct {
    sim_p3_result_t def;   /**< default reference: 14-bit joint encoder */
    sim_p3_result_t hires; /**< hires reference: 19-bit */
} p3_runs_t;

static int run_p3(void *buf)
{
    p3_runs_t *r = buf;
    sim_params_t prm;
    sim_params_default(&prm);
    sim_params_t hires = prm;
    if (sim_params_set_reference(&hires, "hires", NULL, 0u) != FJA_OK) {
        return -1;
    }
    return sim_p3_run(&prm, &r->def) == FJA_OK && sim_p3_run(&hires, &r->hires) == FJA_OK ? 0 : -1;
}

static int run_all(void **state)
{
    p3_runs_t *r = calloc(1u, sizeof *r);
    if (r == NULL || cached_run_(r, sizeof *r, run_p3) != 0) {
        free(r);
        return -1;
    }
    *state = r;
    return 0;
}

static const sim_p3_case_t *find_case_in(const sim_p3_result_t *r, const char *name)
{
    for (size_t i = 0; i < r->n_cases; ++i) {
        if (strcmp(r->cases[i].name, name) == 0) {
            const sim_p3_case_t *c = &r->cases[i];
            printf("  %s: |gain| %.4f dB, lag %.3f deg (<= 8 Hz), peak %.3f dB, bw %.2f Hz%s\n",
                   c->name, c->max_gain_db_8hz, c->max_lag_deg_8hz, c->peak_db, c->bw_3db_hz,
                   c->bw_beyond_grid ? " (beyond the grid)" : "");
            return c;
        }
    }
    fail_msg("no case %s", name);
    return NULL;
}

static const sim_p3_case_t *find_case(void **state, const char *name)
{
    return find_case_in(&((const p3_runs_t *)*state)->def, name);
}

static void check_flat(const sim_p3_case_t *c, double gain_db, double lag_deg, bool check_peak)
{
    EXPECT_LE("max |gain| up to 8 Hz [dB]", c->max_gain_db_8hz, gain_db);
    EXPECT_LE("max lag up to 8 Hz [deg]", c->max_lag_deg_8hz, lag_deg);
    if (check_peak) {
        EXPECT_LE("peak gain [dB]", c->peak_db, 1.0);
    }
    EXPECT_NO_FAULT(c->name, c->health.fault);
}

static void test_p3_grounded_is_flat_to_8hz(void **state)
{
    check_flat(find_case(state, "grounded"), 0.5, 5.0, true);
    expect_done();
}

static void test_p3_grounded_bandwidth_is_at_least_30hz(void **state)
{
    EXPECT_GE("bw_3db_hz", find_case(state, "grounded")->bw_3db_hz, 30.0);
    expect_done();
}

static void test_p3_female_ankle_gain_is_within_1db_to_8hz(void **state)
{
    const sim_p3_case_t *c = find_case(state, "ankle_f");
    EXPECT_LE("max |gain| up to 8 Hz [dB]", c->max_gain_db_8hz, 1.0);
    EXPECT_NO_FAULT(c->name, c->health.fault);
    expect_done();
}

static void test_p3_female_ankle_lags_at_most_10deg_to_8hz(void **state)
{
    const sim_p3_case_t *c = find_case(state, "ankle_f");
    EXPECT_LE("max lag up to 8 Hz [deg]", c->max_lag_deg_8hz, 10.0);
    EXPECT_NO_FAULT(c->name, c->health.fault);
    expect_done();
}

static void test_p3_female_knee_is_flat_to_8hz(void **state)
{
    check_flat(find_case(state, "knee_f"), 0.5, 5.0, true);
    expect_done();
}

static void test_p3_male_knee_is_flat_to_8hz(void **state)
{
    check_flat(find_case(state, "knee_m"), 0.5, 5.0, true);
    expect_done();
}

static void test_p3_male_hip_is_within_1db_and_10deg_to_8hz(void **state)
{
    const sim_p3_case_t *c = find_case(state, "hip_m");
    EXPECT_LE("max |gain| up to 8 Hz [dB]", c->max_gain_db_8hz, 1.0);
    EXPECT_LE("max lag up to 8 Hz [deg]", c->max_lag_deg_8hz, 10.0);
    expect_true_(EXPECT_HARD_,
                 isfinite(c->bw_3db_hz) && isfinite(c->peak_db) && isfinite(c->sat_formula_hz),
                 "hip_m: bw %.4g Hz, peak %.4g dB, sat_formula %.4g Hz finite", c->bw_3db_hz,
                 c->peak_db, c->sat_formula_hz);
    EXPECT_NO_FAULT(c->name, c->health.fault);
    expect_done();
}

static void test_p3_every_case_names_its_class(void **state)
{
    static const struct {
        const char *name;
        sim_joint_class_t cls;
    } k_expected[] = {{"grounded", SIM_CLASS_GROUNDED},
                      {"ankle_f", SIM_CLASS_ANKLE},
                      {"knee_f", SIM_CLASS_KNEE},
                      {"knee_m", SIM_CLASS_KNEE},
                      {"hip_m", SIM_CLASS_HIP}};
    const p3_runs_t *r = *state;
    const size_t n = sizeof k_expected / sizeof k_expected[0];
    expect_true_(EXPECT_HARD_, r->def.n_cases == n, "P3 ran %zu cases, expected %zu",
                 r->def.n_cases, n);
    for (size_t i = 0; i < n && i < r->def.n_cases; ++i) {
        const sim_p3_case_t *c = &r->def.cases[i];
        expect_true_(EXPECT_HARD_,
                     strcmp(c->name, k_expected[i].name) == 0 && c->cls == k_expected[i].cls,
                     "case %zu: %s of class %s, expected %s of class %s", i, c->name,
                     sim_joint_class_name(c->cls), k_expected[i].name,
                     sim_joint_class_name(k_expected[i].cls));
    }
    expect_done();
}

static void test_p3_hires_every_case_is_within_1db_to_8hz(void **state)
{
    const p3_runs_t *r = *state;
    expect_true_(EXPECT_HARD_, r->hires.n_cases == SIM_P3_CASES, "hires P3 ran %zu cases",
                 r->hires.n_cases);
    for (size_t i = 0; i < r->hires.n_cases; ++i) {
        const sim_p3_case_t *c = find_case_in(&r->hires, r->hires.cases[i].name);
        EXPECT_LE(c->name, c->max_gain_db_8hz, 1.0);
        expect_true_(EXPECT_HARD_, isfinite(c->max_lag_deg_8hz) && isfinite(c->bw_3db_hz),
                     "hires %s: lag %.4g deg, bw %.4g Hz finite", c->name, c->max_lag_deg_8hz,
                     c->bw_3db_hz);
        EXPECT_NO_FAULT(c->name, c->health.fault);
    }
    expect_done();
}

int main(int argc, char **argv)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_p3_male_hip_is_within_1db_and_10deg_to_8hz),
        cmocka_unit_test(test_p3_every_case_names_its_class),
        cmocka_unit_test(test_p3_hires_every_case_is_within_1db_to_8hz),
        cmocka_unit_test(test_p3_grounded_is_flat_to_8hz),
        cmocka_unit_test(test_p3_grounded_bandwidth_is_at_least_30hz),
        cmocka_unit_test(test_p3_female_ankle_gain_is_within_1db_to_8hz),
        cmocka_unit_test(test_p3_female_ankle_lags_at_most_10deg_to_8hz),
        cmocka_unit_test(test_p3_female_knee_is_flat_to_8hz),
        cmocka_unit_test(test_p3_male_knee_is_flat_to_8hz),
    };
    return RUN_PROTOCOL_TESTS(tests, argc, argv, run_all, free_state_);
}
