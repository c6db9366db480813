// SPDX-License-Identifier: Apache-2.0
/*
 * sim_test_runs.h - protocol runs shared by the supervision tests.
 * cmocka.h and sim_protocols.h must be included before this header.
 */
#ifndef SIM_TEST_RUNS_H
#define SIM_TEST_RUNS_H

#include <stddef.h>
#include <stdint.h>

/* The joint encoder's noise in the supervision tests' noisy runs, 14-bit
 * then 19-bit, and the stuck bound the check runs with (docs/safety.md,
 * "Stuck encoders").  The simulated loop takes joint noise up to about
 * 2e-4 rad (at 3e-4 rad it latches OSCILLATION, on either encoder).  On the
 * 19-bit encoder 1e-4 rad (P5's noise-run figure) is 8.3 counts rms, and
 * the board's bound (FJA_APP_STUCK_JOINT_READINGS) holds.  On the 14-bit
 * one 2e-4 rad is 0.52 counts, too little noise for that bound: a healthy
 * still joint repeats a value up to 39 times in 10 h of such noise; 48 is
 * that with a margin, and it is 48 ms. */
static const double sim_test_joint_noise_rad[] = {2.0e-4, 1.0e-4};
static const uint16_t sim_test_joint_stuck_bound[] = {48u, FJA_APP_STUCK_JOINT_READINGS};

/* P1 (its three rows), P2, P3 (every case) and P4 (both structures) on prm:
 * no run latches any of the fault bits in mask. */
static inline void sim_test_p1_to_p4_latch_no(const sim_params_t *prm, uint32_t mask)
{
    sim_params_t p = *prm;
    static sim_p1_result_t p1;
    static sim_p2_result_t p2;
    static sim_p3_result_t p3;
    static sim_p4_result_t p4;
    assert_int_equal(sim_p1_run(&p, &p1), FJA_OK);
    for (size_t i = 0; i < 3u; ++i) {
        assert_int_equal(p1.rows[i].health.fault & mask, 0u);
    }
    assert_int_equal(sim_p2_run(&p, &p2), FJA_OK);
    assert_int_equal(p2.health.fault & mask, 0u);
    assert_int_equal(sim_p3_run(&p, &p3), FJA_OK);
    for (size_t i = 0; i < p3.n_cases; ++i) {
        assert_int_equal(p3.cases[i].health.fault & mask, 0u);
    }
    assert_int_equal(sim_p4_run(&p, &p4, NULL), FJA_OK);
    assert_int_equal(p4.health_none.fault & mask, 0u);
    assert_int_equal(p4.health_full.fault & mask, 0u);
}

#endif /* SIM_TEST_RUNS_H */
