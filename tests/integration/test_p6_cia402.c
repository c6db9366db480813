// SPDX-License-Identifier: Apache-2.0
/*
 * test_p6_cia402.c - P6 under the cia402 actuation (sim_params.h): the
 * command reaches the plant as the CiA 402 target torque, quantised to whole
 * per mille of the rated torque 0x6076 (181 mN m, docs/cia402.eds) by the
 * shared error-feedback quantiser, and the synchronous PDO is the first of
 * the d = 1, 2, 3 ticks declared in the configuration and applied by the
 * plant.  The runs and the targets are test_p6.c's; this file builds it with
 * P6_CIA402 defined.
 */
#define P6_CIA402 1
#include "test_p6.c"
