// SPDX-License-Identifier: Apache-2.0
/*
 * fja_defl.h - the motor angle formed from the spring deflection in whole
 * counts, so that theta_m - theta_h carries no float32 cancellation.
 *
 * The two encoders' angles are (2 c + 1) pi / cpr with their own scale
 * constants; pi / 409600 and pi / 16384 round differently in float32 (by
 * 2.4e-8 relative), so theta_m - theta_h formed from the two angles has an
 * error proportional to the angle (1.4e-5 N m s/rad of P1's a3 on the
 * reference actuator).  When both counts per revolution are whole numbers
 * with a least common multiple L up to 2^31 (FJA_DEFL_MAX_L), and both
 * counts are within +-2^30 (2,600 output turns of the motor encoder), the
 * deflection is formed
 * exactly in integers,
 *     delta = [dir_m (2 c_m + 1) (L / cpr_m) - dir_h (2 c_h + 1) (L / cpr_h)] * pi / L,
 * rounded once (relative to the deflection, not to the angle), and the
 * motor angle handed to the controller is theta_h + delta.  With a joint
 * calibration (fja_enc.h, fja_cal.h) theta_h is the corrected joint angle,
 * theta_h(count) - corr, and delta is the integer part plus corr: the motor
 * angle is the motor encoder's own, as it should be.  Otherwise the
 * motor encoder's own angle is used.  409,600 = 25 x 16,384 gives L =
 * 409,600; a 24-bit joint encoder gives L = 25 x 2^24.
 *
 * Pure functions, no state beyond the instance; interrupt-safe, a few
 * 64-bit integer operations.
 */
#ifndef FJA_DEFL_H
#define FJA_DEFL_H

#include <stdbool.h>
#include <stdint.h>

#include "fja_enc.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Largest least common multiple of the two counts per revolution. */
#define FJA_DEFL_MAX_L (UINT64_C(1) << 31)

/** Precomputed multipliers (RAM or flash). */
typedef struct {
    bool exact;      /**< the integer path applies */
    int64_t mult_m;  /**< dir_m L / cpr_m */
    int64_t mult_h;  /**< dir_h L / cpr_h */
    float scale_rad; /**< pi / L */
} fja_defl_t;

/** Set up from the two encoder configurations (already checked); never fails. */
void fja_defl_init(fja_defl_t *d, const fja_enc_cfg_t *motor, const fja_enc_cfg_t *joint);

/**
 * The deflection's integer numerator num = dir_m (2 c_m + 1) (L / cpr_m) -
 * dir_h (2 c_h + 1) (L / cpr_h), in units of pi / L, of the two
 * encoders' last good counts: true with *num set when the exact path
 * applies (and the counts are in its range), else false.
 */
bool fja_defl_numerator(const fja_defl_t *d, const fja_enc_t *motor, const fja_enc_t *joint,
                        int64_t *num);

/** Motor angle for the controller: theta_h + exact deflection, or the motor's own angle. */
float fja_defl_motor_angle(const fja_defl_t *d, const fja_enc_t *motor, const fja_enc_t *joint);

#ifdef __cplusplus
}
#endif

#endif /* FJA_DEFL_H */
