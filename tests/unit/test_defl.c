// SPDX-License-Identifier: Apache-2.0
/*
 * test_defl.c - the exact spring deflection (fja_defl.h): formed in whole
 * counts it is exactly zero where the two readings agree, at any angle,
 * while the difference of the two float32 angles is not; it follows the
 * directions; a 24-bit joint encoder is exact too; counts per revolution
 * that are not whole numbers fall back to the motor's own angle.
 */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "fja_ctrl.h" /* fja_err_t */
#include "fja_defl.h"
#include "fja_enc.h"
#include "fja_math.h"

static const fja_enc_cfg_t JOINT = {
    .modulus = 16384u, .counts_per_rev = 16384.0f, .direction = 1, .zero_counts = 0};
static const fja_enc_cfg_t MOTOR = {
    .modulus = FJA_ENC_MODULUS_MAX, .counts_per_rev = 409600.0f, .direction = 1, .zero_counts = 0};

/* An encoder whose first (good) reading is raw. */
static fja_enc_t at(const fja_enc_cfg_t *c, uint32_t raw)
{
    fja_enc_t e;
    assert_int_equal(fja_enc_init(&e, c), FJA_OK);
    fja_hal_encoder_t r;
    memset(&r, 0, sizeof r);
    r.raw = raw;
    r.seq = 1u;
    r.valid = true;
    assert_true(fja_enc_step(&e, &r, 3u));
    return e;
}

static void test_defl_is_exactly_zero_where_the_readings_agree(void **state)
{
    (void)state;
    fja_defl_t d;
    fja_defl_init(&d, &MOTOR, &JOINT);
    assert_true(d.exact);
    /* joint count c (up to 3 rad); motor count 25 c + 12: the middle of the
     * joint count is the middle of this motor count.  The exact path gives
     * a deflection of exactly zero at every one; the difference of the two
     * float32 angles does not (the rounding the exact path removes). */
    unsigned rounded = 0u;
    for (uint32_t c = 0; c < 8000u; c += 7u) {
        const fja_enc_t j = at(&JOINT, c);
        const fja_enc_t m = at(&MOTOR, 25u * c + 12u);
        assert_true(fja_defl_motor_angle(&d, &m, &j) - fja_enc_angle_rad(&j) == 0.0f);
        rounded += fja_enc_angle_rad(&m) - fja_enc_angle_rad(&j) != 0.0f ? 1u : 0u;
    }
    assert_true(rounded > 100u);
}

static void test_defl_gives_the_deflection_of_the_counts(void **state)
{
    (void)state;
    fja_defl_t d;
    fja_defl_init(&d, &MOTOR, &JOINT);
    const fja_enc_t j = at(&JOINT, 7000u);
    const fja_enc_t m = at(&MOTOR, 25u * 7000u + 12u + 40u); /* 40 motor counts ahead */
    const double want = 40.0 * 2.0 * FJA_PI / 409600.0;
    const double got = (double)(fja_defl_motor_angle(&d, &m, &j) - fja_enc_angle_rad(&j));
    assert_true(fabs(got - want) <= 1e-6 * want + 3e-7); /* one rounding of the sum at 2.7 rad */
}

static void test_defl_follows_the_directions(void **state)
{
    (void)state;
    fja_enc_cfg_t mc = MOTOR, jc = JOINT;
    mc.direction = -1;
    jc.direction = -1;
    fja_defl_t d;
    fja_defl_init(&d, &mc, &jc);
    assert_true(d.exact);
    const fja_enc_t j = at(&jc, 100u);
    const fja_enc_t m = at(&mc, 25u * 100u + 12u + 4u);
    const double want = -4.0 * 2.0 * FJA_PI / 409600.0;
    const double got = (double)(fja_defl_motor_angle(&d, &m, &j) - fja_enc_angle_rad(&j));
    assert_true(fabs(got - want) <= 1e-6 * fabs(want) + 1e-9);
}

static void test_defl_is_exact_with_a_24_bit_joint_encoder(void **state)
{
    (void)state;
    fja_enc_cfg_t jc = JOINT;
    jc.modulus = 16777216u;
    jc.counts_per_rev = 16777216.0f;
    fja_defl_t d;
    fja_defl_init(&d, &MOTOR, &jc);
    assert_true(d.exact);
    /* L = 25 * 2^24, multipliers 1024 and 25: joint count 512 and motor
     * count 12 differ by (2 * 12 + 1) 1024 - (2 * 512 + 1) 25 = -25 units
     * of pi / L (a small angle, so that the sum rounds finely) */
    const fja_enc_t j = at(&jc, 512u);
    const fja_enc_t m = at(&MOTOR, 12u);
    const double want = -25.0 * FJA_PI / (25.0 * 16777216.0);
    const double got = (double)(fja_defl_motor_angle(&d, &m, &j) - fja_enc_angle_rad(&j));
    assert_true(fabs(got - want) <= 1e-5 * fabs(want));
}

static void test_defl_falls_back_to_the_motor_angle(void **state)
{
    (void)state;
    fja_enc_cfg_t mc = MOTOR;
    mc.counts_per_rev = 409600.5f;
    fja_defl_t d;
    fja_defl_init(&d, &mc, &JOINT);
    assert_false(d.exact);
    const fja_enc_t j = at(&JOINT, 7000u);
    const fja_enc_t m = at(&mc, 25u * 7000u + 12u);
    assert_true(fja_defl_motor_angle(&d, &m, &j) == fja_enc_angle_rad(&m));
}

/* The exact path holds while both counts lie strictly within +-2^30 (the
 * numerator then fits int64); at 2^30 either way it is refused. */
static void test_defl_numerator_refuses_counts_from_2_30_on(void **state)
{
    (void)state;
    fja_defl_t d;
    fja_defl_init(&d, &MOTOR, &JOINT);
    const fja_enc_t j = at(&JOINT, 0u);
    const uint32_t lim = 1u << 30;
    const struct {
        uint32_t raw;
        int64_t count;
        bool ok;
    } cases[] = {
        {lim - 1u, (int64_t)lim - 1, true},
        {lim, (int64_t)lim, false},
        {0u - (lim - 1u), -((int64_t)lim - 1), true},
        {0u - lim, -(int64_t)lim, false},
    };
    for (size_t i = 0u; i < sizeof cases / sizeof cases[0]; i++) {
        const fja_enc_t m = at(&MOTOR, cases[i].raw);
        assert_true(fja_enc_count(&m) == cases[i].count);
        int64_t num = 0;
        assert_int_equal(fja_defl_numerator(&d, &m, &j, &num), cases[i].ok);
        if (cases[i].ok) {
            assert_true(num == (2 * cases[i].count + 1) * d.mult_m - d.mult_h);
        }
        /* the same limit on the joint's count (a joint at the motor's
         * count, with the motor at zero) */
        int64_t num2 = 0;
        const fja_enc_t m0 = at(&MOTOR, 0u);
        assert_int_equal(fja_defl_numerator(&d, &m0, &m, &num2), cases[i].ok);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_defl_is_exactly_zero_where_the_readings_agree),
        cmocka_unit_test(test_defl_gives_the_deflection_of_the_counts),
        cmocka_unit_test(test_defl_follows_the_directions),
        cmocka_unit_test(test_defl_is_exact_with_a_24_bit_joint_encoder),
        cmocka_unit_test(test_defl_falls_back_to_the_motor_angle),
        cmocka_unit_test(test_defl_numerator_refuses_counts_from_2_30_on),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
