// SPDX-License-Identifier: Apache-2.0
/*
 * fja_cal.h - the joint encoder's periodic-error calibration: applying it in
 * the angle conversion, and measuring it against the motor encoder.
 *
 * The error model.  A real joint encoder reads its disc with a periodic
 * error (eccentricity: 1 per revolution; disc tilt and ellipticity: 2; the
 * read head's and the magnet's harmonics above).  As a function of the
 * disc angle th = 2 pi raw / modulus (raw: the encoder's own reading), the
 * reading's error in counts (reading minus truth, in the direction of
 * increasing raw counts) is
 *     e(th) = sum_{k=1..8} cos_counts[k-1] cos(k th) + sin_counts[k-1] sin(k th).
 * Its mean (k = 0) is not part of it: a constant offset is the joint zero's
 * business (fja_enc_cfg_t.zero_counts).
 *
 * Application (fja_cal_t, used by fja_enc.h).  At init the sum is
 * tabulated at FJA_CAL_TABLE_N + 1 points of the revolution (int16, scaled
 * to the largest |e|), each harmonic pre-scaled by 1 / (1 - (k h)^2 / 12),
 * h = 2 pi / FJA_CAL_TABLE_N, so that the piecewise-linear interpolant has
 * the harmonic's own mean gain over a cell (plain linear interpolation
 * loses (k h)^2 / 12 of it: 3e-3 of the 8th harmonic).  Each tick,
 * fja_cal_error_counts interpolates linearly between the two entries about
 * the reading: two loads, two conversions, a multiply-add: no sin or cos.
 * The encoder front end subtracts it, as a fraction of a count, from the
 * angle of the count's centre (fja_enc.h) and reports how much it
 * subtracted, which the exact deflection adds back (fja_defl.h), so the
 * deflection stays formed from whole counts plus one small correction.
 *
 * Measurement (fja_cal_acc_t).  During a slow rotation of a joint with
 * nothing attached, the spring carries no torque to speak of, so the motor
 * angle (25 times finer, and its own errors repeat at the motor's
 * revolution, 100 times per joint revolution) is the joint's true angle:
 * each tick's joint reading minus the motor angle, in joint counts, is the
 * joint encoder's error at the reading (plus a constant deflection, which
 * falls into the mean).  Samples are averaged in FJA_CAL_BINS bins of the
 * revolution (the joint count's quantisation averages out within a bin);
 * the fit is the DFT of the bin means at harmonics 1..8, each divided by
 * the bin's own averaging gain sin(k pi / B) / (k pi / B).  A run is
 * refused when a bin has fewer than FJA_CAL_MIN_SAMPLES samples (the
 * revolution was not covered), when a sample strays more than
 * FJA_CAL_MAX_DEV_COUNTS from the first (too much deflection: something is
 * attached, or the joint is held), or when the fit is not an error this
 * model holds (a harmonic above FJA_CAL_MAX_COUNTS, or bin means further
 * than FJA_CAL_MAX_RESIDUAL_COUNTS RMS from the fitted curve).  A load
 * that pulls with the joint angle (gravity on an attached link) is a
 * first-harmonic deflection that this cannot tell from eccentricity: the
 * procedure requires nothing attached (docs/controller.md, "Joint-encoder calibration").
 *
 * No globals, no allocation, float32.  fja_cal_error_counts and
 * fja_cal_acc_add are interrupt-safe and constant-time; fja_cal_init
 * (FJA_CAL_TABLE_N + 1 points x 8 harmonics of sinf and cosf) and
 * fja_cal_acc_fit (FJA_CAL_BINS x 8) are for init, or for the tick that
 * ends a run (a few thousand operations, once).
 */
#ifndef FJA_CAL_H
#define FJA_CAL_H

#include <stdbool.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/** Harmonics of the joint angle per revolution (1 .. 8). */
#define FJA_CAL_HARMONICS 8u
/** Largest |coefficient|, joint counts. */
#define FJA_CAL_MAX_COUNTS 50.0f
/** Intervals of the correction table over one revolution. */
#define FJA_CAL_TABLE_N 256u
/** Bins of the measurement over one revolution. */
#define FJA_CAL_BINS 64u
/** A measurement bin needs at least this many samples. */
#define FJA_CAL_MIN_SAMPLES 20u
/** Largest distance of a sample from the run's first, joint counts. */
#define FJA_CAL_MAX_DEV_COUNTS 128.0f
/** Largest RMS of the bin means about the fitted curve, joint counts. */
#define FJA_CAL_MAX_RESIDUAL_COUNTS 1.0f

/** The calibration: the error's coefficients (see the header comment), joint counts. */
typedef struct {
    float cos_counts[FJA_CAL_HARMONICS]; /**< of cos(k th), k = 1 .. 8 */
    float sin_counts[FJA_CAL_HARMONICS]; /**< of sin(k th) */
} fja_cal_cfg_t;

/**
 * (float)m for 0 <= m <= 2^32 without the soft-float 64-bit conversion
 * (__aeabi_ul2f, which the tick path must not reach).
 */
static inline float fja_cal_u64_to_float(uint64_t m)
{
    return m > UINT32_MAX ? 4294967296.0f : (float)(uint32_t)m;
}

/** The correction table (RAM, ~530 bytes). */
typedef struct {
    bool active;      /**< some coefficient is non-zero */
    float idx_scale;  /**< FJA_CAL_TABLE_N / modulus */
    float lsb_counts; /**< counts per table unit */
    int16_t table[FJA_CAL_TABLE_N + 1u];
} fja_cal_t;

/**
 * Check a calibration: 0, FJA_ERR_NULL, FJA_ERR_NONFINITE (a coefficient)
 * or FJA_ERR_RANGE (|coefficient| > FJA_CAL_MAX_COUNTS).
 * @retval FJA_OK valid
 * @retval FJA_ERR_NULL cfg is NULL
 * @retval FJA_ERR_NONFINITE a coefficient is NaN or infinite
 * @retval FJA_ERR_RANGE |coefficient| > FJA_CAL_MAX_COUNTS
 */
int fja_cal_check_cfg(const fja_cal_cfg_t *cfg);

/** Whether every coefficient is zero (no calibration). */
bool fja_cal_cfg_is_zero(const fja_cal_cfg_t *cfg);

/**
 * Check cfg and build the table for an encoder whose raw reading runs over
 * [0, modulus) once per revolution (modulus 2 .. 2^32).  Returns as
 * fja_cal_check_cfg, or FJA_ERR_RANGE for the modulus; *cal is untouched on
 * error.  Thread context (sinf, cosf).
 * @retval FJA_OK built (inactive when every coefficient is zero)
 * @retval FJA_ERR_NULL cal or cfg is NULL
 * @retval FJA_ERR_NONFINITE a coefficient is NaN or infinite
 * @retval FJA_ERR_RANGE |coefficient| > FJA_CAL_MAX_COUNTS, or modulus outside 2 .. 2^32
 */
int fja_cal_init(fja_cal_t *cal, const fja_cal_cfg_t *cfg, uint64_t modulus);

/**
 * The error at raw reading raw (< modulus), evaluated at the count's centre
 * raw + 1/2, counts; 0 when not active.  Interrupt-safe.
 */
static inline float fja_cal_error_counts(const fja_cal_t *cal, uint32_t raw)
{
    const float x = ((float)raw + 0.5f) * cal->idx_scale;
    uint32_t i = (uint32_t)x;
    if (i >= FJA_CAL_TABLE_N) {
        i = FJA_CAL_TABLE_N - 1u; /* rounding at the top of the range */
    }
    const float f = x - (float)i;
    const float a = (float)cal->table[i];
    const float b = (float)cal->table[i + 1u];
    return (a + f * (b - a)) * cal->lsb_counts;
}

/** Where a measurement stands, and why it was refused (fja_cal_acc_fit). */
typedef enum {
    FJA_CAL_IDLE = 0,           /**< none since init */
    FJA_CAL_RUNNING = 1,        /**< rotating and collecting */
    FJA_CAL_DONE = 2,           /**< fitted and accepted */
    FJA_CAL_REJ_COVERAGE = 3,   /**< a bin had too few samples: the revolution was not covered */
    FJA_CAL_REJ_DEFLECTION = 4, /**< a sample strayed too far: something attached or held */
    FJA_CAL_REJ_FIT = 5,        /**< a harmonic too large, or the residual too large */
    FJA_CAL_STOPPED = 6,        /**< stopped by a command */
    FJA_CAL_ABORTED = 7         /**< a fault latched during the run */
} fja_cal_state_t;

/** A measurement in progress (RAM, ~720 bytes). */
typedef struct {
    float bin_scale;  /**< FJA_CAL_BINS / modulus */
    float ref_counts; /**< the first sample */
    bool have_ref;
    bool strayed;         /**< some sample was further than FJA_CAL_MAX_DEV_COUNTS from ref */
    float max_dev_counts; /**< largest |sample - ref| */
    float bin_ref[FJA_CAL_BINS]; /**< each bin's first sample - ref (keeps the sums small) */
    float sum[FJA_CAL_BINS];     /**< sum of (sample - ref - bin_ref) per bin */
    uint16_t n[FJA_CAL_BINS];    /**< samples per bin; a full bin takes no more (its mean is
                                      settled: a revolution at 0.1 rad/s gives about 1000) */
    fja_cal_cfg_t fit;           /**< the fit being formed (here, not on the tick's stack) */
} fja_cal_acc_t;

/** Start a measurement for an encoder of the given modulus (2 .. 2^32). */
void fja_cal_acc_start(fja_cal_acc_t *acc, uint64_t modulus);

/**
 * One sample: the joint encoder's raw reading and its error against the
 * motor, err_counts = reading - motor angle, in joint counts.  Interrupt-safe.
 */
void fja_cal_acc_add(fja_cal_acc_t *acc, uint32_t raw, float err_counts);

/**
 * Fit harmonics 1..8 to a finished measurement: FJA_CAL_DONE with *out set,
 * or the refusal (FJA_CAL_REJ_*; *out untouched).  *residual_rms_counts
 * (may be NULL) is the RMS of the bin means about the fitted curve, when
 * every bin was covered.  It uses the measurement up (its arrays hold the
 * bin means and the fitted curve afterwards).  Interrupt-safe: no sin or
 * cos (rotations), about 3,000 float operations, no large locals.
 */
fja_cal_state_t fja_cal_acc_fit(fja_cal_acc_t *acc, fja_cal_cfg_t *out, float *residual_rms_counts);

#ifdef __cplusplus
}
#endif

#endif /* FJA_CAL_H */
