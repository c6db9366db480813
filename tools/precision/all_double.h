// SPDX-License-Identifier: Apache-2.0
/*
 * all_double.h - forced include (-include) of the precision experiment
 * (p1_precision.sh): every `float` of the project becomes a `double`.
 *
 * The system headers are included first, so their float functions keep
 * their float prototypes (sqrtf, expm1f are then called on doubles
 * converted to float: the design at init keeps float accuracy in those
 * few calls; the per-tick arithmetic is all double).  For a host build of
 * the simulator only: never for the target, never with -Werror (the
 * macro makes every f-suffixed literal a promotion).
 */
#ifndef FJA_ALL_DOUBLE_H
#define FJA_ALL_DOUBLE_H

#include <float.h>
#include <math.h>
#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define float double

#endif /* FJA_ALL_DOUBLE_H */
