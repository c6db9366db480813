// SPDX-License-Identifier: Apache-2.0
/*
 * fja_math.h - the mathematical constants of the project, defined once.
 *
 * The float forms (suffix _F) are for the firmware (float32 on the
 * target); the double forms for the host simulator and tools.  Both are
 * the correctly rounded values of pi and 2 pi in their type.
 *
 * fja_sin_turn is the sine of a phase given in turns, for the firmware's
 * tick (the identification chirp): no library call, no range reduction
 * beyond quarter turns, bounded time.
 */
#ifndef FJA_MATH_H
#define FJA_MATH_H

#define FJA_PI       3.14159265358979323846264338328
#define FJA_TWO_PI   6.28318530717958647692528676656
#define FJA_PI_F     3.14159265358979323846f
#define FJA_TWO_PI_F 6.28318530717958647692f

#include <stdint.h>

/*
 * sin(2 pi p) for 0 <= p < 2^22 (in turns).  The phase is split exactly
 * into quarter turns n and a remainder r in [-1/2, 1/2) of a quarter turn
 * (t = 4 p and t - n are exact in float), and sin or cos of x = r pi / 2,
 * |x| <= pi / 4, is a Taylor polynomial: truncation under 3e-8, and the
 * result within 2e-7 of the exact sine of the float phase (unit test).
 * newlib's sinf(2 pi p) rounds its argument first (3.7e-7 rad at 6 rad) and
 * reaches a 416-byte stack frame in its general range reduction.
 */
static inline float fja_sin_turn(float p)
{
    const float t = 4.0f * p;
    const uint32_t n = (uint32_t)(t + 0.5f);
    const float x = (t - (float)n) * (FJA_PI_F / 2.0f);
    const float x2 = x * x;
    float v;
    if ((n & 1u) != 0u) {
        v = 1.0f + x2 * (-1.0f / 2.0f +
                         x2 * (1.0f / 24.0f + x2 * (-1.0f / 720.0f + x2 * (1.0f / 40320.0f))));
    } else {
        v = x *
            (1.0f + x2 * (-1.0f / 6.0f +
                          x2 * (1.0f / 120.0f + x2 * (-1.0f / 5040.0f + x2 * (1.0f / 362880.0f)))));
    }
    return (n & 2u) != 0u ? -v : v;
}

#endif /* FJA_MATH_H */
