// SPDX-License-Identifier: Apache-2.0
/*
 * fja_enc.h - the encoder front end: one encoder's raw counter to an angle.
 *
 * One instance per encoder (the application runs two: motor and joint).
 * Each tick, fja_enc_step takes the HAL's reading (fja_hal_sense.h) and
 *   1. rejects it as bad when the backend marks it invalid, when its raw
 *      value is not below the modulus, or when its seq has been unchanged
 *      for stale_ticks consecutive ticks (stale);
 *   2. unwraps a good raw counter into a 64-bit count;
 *   3. converts the count to an angle at the output, at the middle of the
 *      count (a truncating encoder otherwise biases the angle by half a
 *      count).
 *
 * Unwrapping.  Each raw reading lies in [0, modulus).  The first good
 * reading sets the count to the integer nearest to it modulo the modulus in
 * [-modulus/2, modulus/2) about zero_counts: for the absolute joint encoder
 * that is the joint's position within +-half a turn of its zero; for the
 * free-running motor counter it is the counter read as a signed number
 * about zero_counts (aligning the incremental counter with the spring's
 * rest position is the board's calibration, through zero_counts).  Every
 * later good reading adds the modular difference to the previous raw value,
 * taken in the same signed range, to the count, so the count is exact for
 * any number of turns as long as the encoder moves less than half its
 * modulus per tick.
 *
 * Angle.  angle = direction * (count + 1/2) * 2 pi / counts_per_rev,
 * evaluated in float32 from the integer count each tick as
 * (float)(2 count + 1) * (direction pi / counts_per_rev): nothing is
 * accumulated in floating point, so the angle carries one rounding of the
 * count and one of the product whatever the history, and returning to a
 * count returns bit-for-bit to its angle.
 *
 * Calibration (optional, fja_enc_set_cal; the joint encoder's periodic
 * error, fja_cal.h).  With a calibration attached the angle is that of the
 * count's centre minus the error at the reading,
 *     angle = direction * (count + 1/2 - e(raw)) * 2 pi / counts_per_rev,
 * formed as the uncorrected angle minus corr_rad = e(raw) * direction *
 * 2 pi / counts_per_rev, and corr_rad is kept (fja_enc_corr_rad) so that
 * the exact deflection (fja_defl.h) can add it back to a difference formed
 * from whole counts.  The calibration is a function of the raw reading over
 * one revolution of the modulus, so it applies to an absolute encoder whose
 * modulus is its counts per revolution.
 *
 * Unchanged value.  A good reading whose seq moved (a fresh sample) and
 * whose raw value equals the last good one adds one to a run
 * (fja_enc_same_readings); one with another raw value ends it; a reading
 * with the same seq (the same sample again) and a bad reading leave it.
 * A part with reading noise of a count or more rarely repeats a value for
 * long, a frozen one (a failed sensor or link) does for ever: the
 * application compares the run with a bound (fja_app.h, JOINT_STUCK).
 *
 * A bad reading changes nothing but the staleness counter: the count, the
 * angle and the unwrapping reference stay those of the last good reading,
 * so the next good one continues from the last good raw value.
 *
 * No globals, no allocation.  fja_enc_step is interrupt-safe; its cost is
 * a few 64-bit integer operations, one compare and counter for the run of
 * unchanged values, and one integer-to-float conversion,
 * plus with a calibration one table interpolation (fja_cal_error_counts).
 */
#ifndef FJA_ENC_H
#define FJA_ENC_H

#include <stdbool.h>
#include <stdint.h>

#include "fja_cal.h"
#include "fja_hal_sense.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Largest modulus: raw readings are uint32_t. */
#define FJA_ENC_MODULUS_MAX (UINT64_C(1) << 32)

/** One encoder: raw counter modulus, counts per output revolution, sign, zero. */
typedef struct {
    uint64_t modulus;     /**< raw counter wraps at this value (2^32 or 16384), 2..2^32 */
    float counts_per_rev; /**< counts per output revolution, > 0, finite */
    int8_t direction;     /**< +1 or -1: sign of the angle for increasing counts */
    int32_t zero_counts;  /**< count that reads as angle 0 (taken modulo the modulus) */
} fja_enc_cfg_t;

/** Instance (RAM); read it through the accessors below. */
typedef struct {
    /* The modulus m (2..2^32) in 32-bit words, so that the tick unwraps
     * without 64-bit compares: m - 1, m modulo 2^32 (0 for 2^32), and
     * m - m/2, from which on a difference counts as negative. */
    uint32_t raw_max;     /* m - 1: the largest raw reading */
    uint32_t mod32;       /* m mod 2^32 */
    uint32_t neg_from;    /* m - m/2 */
    uint32_t zero;        /* zero_counts reduced to [0, m) */
    float half_count_rad; /* direction * pi / counts_per_rev */
    int64_t count;        /* unwrapped count about zero */
    uint32_t raw_prev;    /* last good raw reading */
    uint16_t seq_prev;
    uint16_t stale;       /* consecutive ticks with an unchanged seq */
    uint16_t same;        /* fresh good readings in a row with raw == raw_prev (saturates) */
    bool have_prev;       /* a good reading has set the reference */
    float angle_rad;      /* angle of the last good reading */
    float corr_rad;       /* the calibration's part of it (0 without one) */
    const fja_cal_t *cal; /* periodic-error correction, or NULL */
    uint8_t bad;          /* fja_enc_bad_t of the last reading */
} fja_enc_t;

/** Why the last reading was bad (fja_enc_bad_reason). */
typedef enum {
    FJA_ENC_GOOD = 0,
    FJA_ENC_BAD_INVALID = 1, /**< the backend marked it invalid (or the readout failed) */
    FJA_ENC_BAD_RANGE = 2,   /**< raw value not below the modulus */
    FJA_ENC_BAD_STALE = 3    /**< seq unchanged for stale_ticks ticks */
} fja_enc_bad_t;

/**
 * Check an encoder configuration: 0, FJA_ERR_NULL, FJA_ERR_RANGE (modulus
 * outside 2..2^32, counts_per_rev <= 0, direction not +-1) or
 * FJA_ERR_NONFINITE (counts_per_rev).  (Codes of fja_err_t, fja_ctrl.h.)
 * @retval FJA_OK valid
 * @retval FJA_ERR_NULL cfg is NULL
 * @retval FJA_ERR_NONFINITE counts_per_rev is NaN or infinite
 * @retval FJA_ERR_RANGE modulus outside 2..2^32, counts_per_rev <= 0 or direction not +-1
 */
int fja_enc_check_cfg(const fja_enc_cfg_t *cfg);

/**
 * Check cfg and initialise: no reference reading yet, count 0, angle 0.
 * Returns as fja_enc_check_cfg; *enc is untouched on error.  The
 * configuration is copied: it need not outlive the instance.
 * @retval FJA_OK initialised
 * @retval FJA_ERR_NULL enc or cfg is NULL
 * @retval FJA_ERR_NONFINITE counts_per_rev is NaN or infinite
 * @retval FJA_ERR_RANGE modulus outside 2..2^32, counts_per_rev <= 0 or direction not +-1
 */
int fja_enc_init(fja_enc_t *enc, const fja_enc_cfg_t *cfg);

/**
 * Take this tick's reading; returns true when it is good (count and angle
 * updated), false when it is bad (see the header comment; nothing but the
 * staleness counter changes).  stale_ticks >= 1: the reading is stale when
 * its seq has been unchanged for that many consecutive ticks.  Interrupt
 * context.
 */
bool fja_enc_step(fja_enc_t *enc, const fja_hal_encoder_t *reading, uint16_t stale_ticks);

/**
 * Attach a periodic-error correction (fja_cal.h; NULL or an inactive one:
 * none) from the next reading on.  cal must outlive the instance.  Thread
 * context, or with the tick masked.
 */
void fja_enc_set_cal(fja_enc_t *enc, const fja_cal_t *cal);

/** The calibration's correction subtracted from the last good angle [rad] (0 without one). */
static inline float fja_enc_corr_rad(const fja_enc_t *enc)
{
    return enc->corr_rad;
}

/** Unwrapped count about zero_counts of the last good reading. */
static inline int64_t fja_enc_count(const fja_enc_t *enc)
{
    return enc->count;
}

/** Fresh good readings in a row whose raw value equals the one before
 * (saturates at UINT16_MAX; see the header comment, "Unchanged value"). */
static inline uint16_t fja_enc_same_readings(const fja_enc_t *enc)
{
    return enc->same;
}

/** Why the last reading was bad, FJA_ENC_GOOD when it was good. */
static inline fja_enc_bad_t fja_enc_bad_reason(const fja_enc_t *enc)
{
    return (fja_enc_bad_t)enc->bad;
}

/** Angle of the last good reading [rad] (0 before the first). */
static inline float fja_enc_angle_rad(const fja_enc_t *enc)
{
    return enc->angle_rad;
}

/**
 * (float)v without the soft-float library: exact-as-(float) within +-2^31,
 * one extra rounding beyond (see fja_enc.c).  Interrupt-safe, no loop.
 */
float fja_enc_count_to_float(int64_t v);

#ifdef __cplusplus
}
#endif

#endif /* FJA_ENC_H */
