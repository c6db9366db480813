// SPDX-License-Identifier: Apache-2.0
/*
 * test_hal_link.c - the current command of the link parts
 * (hal/common/fja_hal_link.h), and hal/drive's set_current through it.
 */
#include <float.h>
#include <math.h>
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <string.h>

#include <cmocka.h>

#include "fja_hal_drive.h"
#include "fja_hal_link.h"

static void test_hal_link_finite_is_decided_by_the_bits(void **state)
{
    (void)state;
    assert_true(fja_hal_link_finite(0.0f));
    assert_true(fja_hal_link_finite(-0.0f));
    assert_true(fja_hal_link_finite(FLT_MAX));
    assert_true(fja_hal_link_finite(-FLT_MAX));
    assert_true(fja_hal_link_finite(FLT_MIN / 2.0f)); /* subnormal */
    assert_false(fja_hal_link_finite(INFINITY));
    assert_false(fja_hal_link_finite(-INFINITY));
    assert_false(fja_hal_link_finite(NAN));
}

static void test_hal_link_current_stores_refuses_and_zeroes(void **state)
{
    (void)state;
    float stored = 7.0f;
    assert_int_equal(fja_hal_link_current(&stored, 1.5f, false), FJA_OK);
    assert_float_equal(stored, 1.5f, 0.0f);
    assert_int_equal(fja_hal_link_current(&stored, NAN, false), FJA_ERR_HAL_ARG);
    assert_float_equal(stored, 0.0f, 0.0f);
    stored = 7.0f;
    assert_int_equal(fja_hal_link_current(&stored, -INFINITY, true), FJA_ERR_HAL_ARG);
    assert_float_equal(stored, 0.0f, 0.0f); /* not finite wins over refused */
    stored = 7.0f;
    assert_int_equal(fja_hal_link_current(&stored, 2.0f, true), FJA_ERR_HAL_IO);
    assert_float_equal(stored, 0.0f, 0.0f); /* a refused command is not passed on */
    assert_int_equal(fja_hal_link_current(NULL, 1.0f, false), FJA_ERR_HAL_ARG);
}

static void test_hal_drive_set_current_goes_through_the_shared_check(void **state)
{
    (void)state;
    fja_hal_drive_t d;
    assert_int_equal(fja_hal_drive_init(&d, 3u, (fja_hal_can_t){0}), FJA_OK);
    const fja_hal_sense_t s = fja_hal_drive_sense(&d);
    assert_null(s.api->fault); /* the drive link names no faults */
    assert_int_equal(s.api->set_current(s.ctx, 0.25f), FJA_OK);
    assert_float_equal(d.current_a, 0.25f, 0.0f);
    assert_int_equal(s.api->set_current(s.ctx, NAN), FJA_ERR_HAL_ARG);
    assert_float_equal(d.current_a, 0.0f, 0.0f);
    fja_hal_drive_raise_conflict(&d);
    assert_int_equal(s.api->set_current(s.ctx, 0.25f), FJA_ERR_HAL_IO);
    assert_float_equal(d.current_a, 0.0f, 0.0f);
    assert_int_equal(s.api->set_current(s.ctx, 0.0f), FJA_ERR_HAL_IO); /* as before: any value */
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_hal_link_finite_is_decided_by_the_bits),
        cmocka_unit_test(test_hal_link_current_stores_refuses_and_zeroes),
        cmocka_unit_test(test_hal_drive_set_current_goes_through_the_shared_check),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
