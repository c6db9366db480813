// SPDX-License-Identifier: Apache-2.0
/*
 * test_p2.c - P2, linearity of the generated torque on a grounded joint
 * (Fig. 8), at the four places within a joint count of docs/protocols.md,
 * through sim_p2_run (once, in the group setup).
 *
 * Targets, the worst of the four places:
 *   slope 1 +- 1e-3; |offset| <= 0.04 N m (the half-count floor is
 *   k pi / 16384 = 0.038 N m: a grounded joint's angle is known only to
 *   within a count); max deviation from tau_A = tau_des <= 0.05 N m;
 *   R^2 >= 0.99999.  No fault.
 * The hires reference (19-bit joint encoder) holds the joint at the same
 * fractions of its own, 32 times finer count and meets the same targets;
 * its half-count floor is k pi / 524288 = 1.2e-3 N m (printed beside the
 * offset).
 */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>

#include <cmocka.h>

#include "fja_math.h"
#include "sim_protocols.h"
#include "sim_test_util.h"

static void print_places(const char *what, const sim_p2_result_t *r)
{
    for (size_t j = 0; j < r->n_places; ++j) {
        const sim_p2_place_t *pl = &r->places[j];
        printf("  %s at %.3f counts: slope %.7f  offset % .4e  max_dev %.4e  R^2 %.8f\n", what,
               pl->place_counts, pl->slope, pl->offset, pl->max_dev, pl->r2);
    }
}

static int setup(void **state)
{
    sim_params_t prm;
    sim_params_default(&prm);
    sim_params_t hires = prm;
    sim_p2_result_t *r = calloc(2u, sizeof *r); /* default, hires */
    if (r == NULL || sim_params_set_reference(&hires, "hires", NULL, 0u) != FJA_OK ||
        sim_p2_run(&prm, &r[0]) != FJA_OK || sim_p2_run(&hires, &r[1]) != FJA_OK) {
        free(r);
        return -1;
    }
    print_places("default", &r[0]);
    print_places("hires", &r[1]);
    printf("  hires worst offset %.4e N m, its half-count floor k pi / 524288 = %.4e N m\n",
           r[1].offset, 200.0 * FJA_PI / 524288.0);
    *state = r;
    return 0;
}

static void test_p2_hires_meets_the_same_targets(void **state)
{
    const sim_p2_result_t *r = &((const sim_p2_result_t *)*state)[1];
    EXPECT_NO_FAULT("P2 hires", r->health.fault);
    EXPECT_ABS_LE("hires worst slope - 1", r->slope - 1.0, 1e-3);
    EXPECT_ABS_LE("hires worst offset [N m]", r->offset, 0.04);
    EXPECT_LE("hires worst max_dev [N m]", r->max_dev, 0.05);
    EXPECT_GE("hires worst R^2", r->r2, 0.99999);
    expect_done();
}

static const sim_p2_result_t *result(void **state)
{
    const sim_p2_result_t *r = *state;
    EXPECT_NO_FAULT("P2", r->health.fault);
    return r;
}

static void test_p2_slope_is_one(void **state)
{
    const sim_p2_result_t *r = result(state);
    EXPECT_ABS_LE("worst slope - 1", r->slope - 1.0, 1e-3);
    expect_done();
}

static void test_p2_offset_is_within_the_half_count_floor(void **state)
{
    const sim_p2_result_t *r = result(state);
    EXPECT_ABS_LE("worst offset [N m]", r->offset, 0.04);
    expect_done();
}

static void test_p2_deviation_from_the_desired_torque_is_small(void **state)
{
    const sim_p2_result_t *r = result(state);
    EXPECT_LE("worst max_dev [N m]", r->max_dev, 0.05);
    expect_done();
}

static void test_p2_torque_is_linear_in_the_desired_torque(void **state)
{
    const sim_p2_result_t *r = result(state);
    EXPECT_GE("worst R^2", r->r2, 0.99999);
    expect_done();
}

int main(int argc, char **argv)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_p2_slope_is_one),
        cmocka_unit_test(test_p2_offset_is_within_the_half_count_floor),
        cmocka_unit_test(test_p2_deviation_from_the_desired_torque_is_small),
        cmocka_unit_test(test_p2_torque_is_linear_in_the_desired_torque),
        cmocka_unit_test(test_p2_hires_meets_the_same_targets),
    };
    return RUN_PROTOCOL_TESTS(tests, argc, argv, setup, free_state_);
}
