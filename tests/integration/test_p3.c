/*
 * test_p3.c - P3, frequency response of tau_A to tau_des (Fig. 9), through
 * sim_p3_run; all four cases run once in the group setup.
 *
 * Targets (issues), up to 8 Hz (human motion):
 *   grounded, knee_f, knee_m: |gain| <= 0.5 dB, lag <= 5 deg, peak <= +1 dB;
 *   ankle_f:                  |gain| <= 1 dB,   lag <= 10 deg;
 *   grounded:                 -3 dB bandwidth >= 30 Hz;
 * and no latched fault in any run.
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

static int run_p3(void *buf)
{
    sim_params_t prm;
    sim_params_default(&prm);
    return sim_p3_run(&prm, buf) == FJA_OK ? 0 : -1;
}

static int run_all(void **state)
{
    sim_p3_result_t *r = calloc(1u, sizeof *r);
    if (r == NULL || cached_run_(r, sizeof *r, run_p3) != 0) {
        free(r);
        return -1;
    }
    *state = r;
    return 0;
}

static const sim_p3_case_t *find_case(void **state, const char *name)
{
    const sim_p3_result_t *r = *state;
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

int main(int argc, char **argv)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_p3_grounded_is_flat_to_8hz),
        cmocka_unit_test(test_p3_grounded_bandwidth_is_at_least_30hz),
        cmocka_unit_test(test_p3_female_ankle_gain_is_within_1db_to_8hz),
        cmocka_unit_test(test_p3_female_ankle_lags_at_most_10deg_to_8hz),
        cmocka_unit_test(test_p3_female_knee_is_flat_to_8hz),
        cmocka_unit_test(test_p3_male_knee_is_flat_to_8hz),
    };
    return RUN_PROTOCOL_TESTS(tests, argc, argv, run_all, free_state_);
}
