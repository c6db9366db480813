// SPDX-License-Identifier: Apache-2.0
/*
 * sim_analysis.h - the numerical analysis the protocols need: least-squares
 * fits, the single-bin DFT and the -3 dB crossing of a frequency response.
 *
 * Impedance fit (paper (28)): f(omega) = a1 + a2 sgn(omega) + a3 omega by
 * least squares, solved from the 3x3 normal equations by Gaussian
 * elimination with partial pivoting.
 *
 * Line fit: y = slope x + offset by least squares; R^2 = 1 - SS_res / SS_tot.
 *
 * Single-bin DFT: X = sum_n x[n] exp(-j w t_n), accumulated for the output
 * and the reference; the gain and phase of the output against the reference
 * are X_out / X_ref.  Over a whole number of periods of the sampled sine the
 * bin is orthogonal to DC and to the harmonics.
 *
 * Pure functions of their arguments; no state, no allocation.
 */
#ifndef SIM_ANALYSIS_H
#define SIM_ANALYSIS_H

#include <stdbool.h>
#include <stddef.h>

#include "fja_err.h"

#ifdef __cplusplus
extern "C" {
#endif

/**
 * Fit a1 + a2 sgn(w) + a3 w to n >= 3 points (with both signs of w present).
 * Returns FJA_OK, or FJA_ERR_RANGE when the normal equations are singular.
 * @retval FJA_OK a[] written
 * @retval FJA_ERR_RANGE n < 3, or the normal equations are singular
 */
int sim_fit_impedance(const double *omega, const double *tau, size_t n, double a[3]);

/**
 * Fit y = slope x + offset to n >= 2 points; r2 may be NULL.  FJA_ERR_RANGE if x is constant.
 * @retval FJA_OK slope, offset (and r2) written
 * @retval FJA_ERR_RANGE n < 2, or x is constant
 */
int sim_fit_line(const double *x, const double *y, size_t n, double *slope, double *offset,
                 double *r2);

/** Running single-bin DFT of an output against a reference. */
typedef struct {
    double w_rad_s;
    double out_re, out_im;
    double ref_re, ref_im;
    size_t n;
} sim_dft_t;

void sim_dft_start(sim_dft_t *d, double f_hz);

/** Add one sample taken at time t_s (relative to the window start). */
void sim_dft_add(sim_dft_t *d, double t_s, double out, double ref);

/** Gain (dB) and phase (deg, in (-180, 180]) of out against ref. */
void sim_dft_result(const sim_dft_t *d, double *gain_db, double *phase_deg);

/** Amplitude of the output at the bin (2 |X_out| / n). */
double sim_dft_out_amplitude(const sim_dft_t *d);

/**
 * First frequency where gain_db falls below -3 dB, interpolated linearly in
 * (log f, gain dB) between that point and the one before.  Returns the
 * frequency, or f[n-1] with *beyond = true when the gain never falls below
 * -3 dB on the grid.
 */
double sim_bw_3db_hz(const double *f_hz, const double *gain_db, size_t n, bool *beyond);

/** Unwrap phase_deg[i] in place so that neighbours differ by at most 180 deg. */
void sim_unwrap_deg(double *phase_deg, size_t n);

#ifdef __cplusplus
}
#endif

#endif /* SIM_ANALYSIS_H */
