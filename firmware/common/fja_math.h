/*
 * fja_math.h - the mathematical constants of the project, defined once.
 *
 * The float forms (suffix _F) are for the firmware (float32 on the
 * target); the double forms for the host simulator and tools.  Both are
 * the correctly rounded values of pi and 2 pi in their type.
 */
#ifndef FJA_MATH_H
#define FJA_MATH_H

#define FJA_PI       3.14159265358979323846264338328
#define FJA_TWO_PI   6.28318530717958647692528676656
#define FJA_PI_F     3.14159265358979323846f
#define FJA_TWO_PI_F 6.28318530717958647692f

#endif /* FJA_MATH_H */
