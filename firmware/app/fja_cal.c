// SPDX-License-Identifier: Apache-2.0
/*
 * fja_cal.c - joint-encoder calibration: the correction table and the
 * measurement's fit (see fja_cal.h).
 */
#include "fja_cal.h"

#include <math.h>
#include <stddef.h>
#include <string.h>

#include "fja_compiler.h"
#include "fja_ctrl.h" /* fja_err_t */
#include "fja_math.h"

int fja_cal_check_cfg(const fja_cal_cfg_t *cfg)
{
    if (cfg == NULL) {
        return FJA_ERR_NULL;
    }
    for (size_t k = 0; k < FJA_CAL_HARMONICS; ++k) {
        if (!isfinite(cfg->cos_counts[k]) || !isfinite(cfg->sin_counts[k])) {
            return FJA_ERR_NONFINITE;
        }
    }
    for (size_t k = 0; k < FJA_CAL_HARMONICS; ++k) {
        if (fabsf(cfg->cos_counts[k]) > FJA_CAL_MAX_COUNTS ||
            fabsf(cfg->sin_counts[k]) > FJA_CAL_MAX_COUNTS) {
            return FJA_ERR_RANGE;
        }
    }
    return FJA_OK;
}

bool fja_cal_cfg_is_zero(const fja_cal_cfg_t *cfg)
{
    for (size_t k = 0; k < FJA_CAL_HARMONICS; ++k) {
        if (cfg->cos_counts[k] != 0.0f || cfg->sin_counts[k] != 0.0f) {
            return false;
        }
    }
    return true;
}

/* sum_k g_k (c_k cos(k th_i) + s_k sin(k th_i)) at th_i = 2 pi i / N; the
 * angle k i is reduced modulo N in integers, so every point is exact. */
static float table_point(const fja_cal_cfg_t *cfg, uint32_t i)
{
    const float h = FJA_TWO_PI_F / (float)FJA_CAL_TABLE_N;
    float v = 0.0f;
    for (uint32_t k = 1u; k <= FJA_CAL_HARMONICS; ++k) {
        const float th = FJA_TWO_PI_F * (float)((k * i) % FJA_CAL_TABLE_N) / (float)FJA_CAL_TABLE_N;
        const float kh = (float)k * h;
        const float gain = 1.0f / (1.0f - kh * kh / 12.0f); /* the interpolant's cell mean */
        v += gain * (cfg->cos_counts[k - 1u] * cosf(th) + cfg->sin_counts[k - 1u] * sinf(th));
    }
    return v;
}

int fja_cal_init(fja_cal_t *cal, const fja_cal_cfg_t *cfg, uint64_t modulus)
{
    if (cal == NULL) {
        return FJA_ERR_NULL;
    }
    const int err = fja_cal_check_cfg(cfg);
    if (err != FJA_OK) {
        return err;
    }
    if (modulus < 2u || modulus > (UINT64_C(1) << 32)) {
        return FJA_ERR_RANGE;
    }
    memset(cal, 0, sizeof *cal);
    cal->idx_scale = (float)FJA_CAL_TABLE_N / fja_cal_u64_to_float(modulus);
    if (fja_cal_cfg_is_zero(cfg)) {
        return FJA_OK; /* inactive: the front end does not call it */
    }
    float peak = 0.0f;
    for (uint32_t i = 0; i < FJA_CAL_TABLE_N; ++i) {
        peak = fmaxf(peak, fabsf(table_point(cfg, i)));
    }
    /* Below a millionth of a count the correction is none: coefficients
     * that cancel everywhere, or denormals, whose peak / 32000 would make
     * the table's scale underflow to zero (found by fuzz_params). */
    if (!(peak > 1.0e-6f)) {
        return FJA_OK;
    }
    cal->lsb_counts = peak / 32000.0f;
    for (uint32_t i = 0; i < FJA_CAL_TABLE_N; ++i) {
        const float q = table_point(cfg, i) / cal->lsb_counts; /* |q| <= 32000 */
        cal->table[i] = (int16_t)(q >= 0.0f ? q + 0.5f : q - 0.5f);
    }
    cal->table[FJA_CAL_TABLE_N] = cal->table[0]; /* the revolution closes */
    cal->active = true;
    return FJA_OK;
}

void fja_cal_acc_start(fja_cal_acc_t *acc, uint64_t modulus)
{
    memset(acc, 0, sizeof *acc);
    acc->bin_scale = (float)FJA_CAL_BINS / fja_cal_u64_to_float(modulus);
}

void fja_cal_acc_add(fja_cal_acc_t *acc, uint32_t raw, float err_counts)
{
    if (!acc->have_ref) {
        acc->ref_counts = err_counts;
        acc->have_ref = true;
    }
    const float d = err_counts - acc->ref_counts;
    const float ad = fabsf(d);
    if (ad > acc->max_dev_counts) {
        acc->max_dev_counts = ad;
    }
    if (!(ad <= FJA_CAL_MAX_DEV_COUNTS)) {
        acc->strayed = true;
        return;
    }
    uint32_t b = (uint32_t)(((float)raw + 0.5f) * acc->bin_scale);
    if (b >= FJA_CAL_BINS) {
        b = FJA_CAL_BINS - 1u;
    }
    if (acc->n[b] == 0u) {
        acc->bin_ref[b] = d;
    }
    if (acc->n[b] < UINT16_MAX) {
        acc->sum[b] += d - acc->bin_ref[b];
        acc->n[b]++;
    }
}

/* x / sin x and sin x / x for |x| <= 8 pi / 64 (series to x^6: error < 1e-6). */
static float x_over_sin(float x)
{
    const float x2 = x * x;
    return 1.0f + x2 * (1.0f / 6.0f + x2 * (7.0f / 360.0f + x2 * (31.0f / 15120.0f)));
}

static float sin_over_x(float x)
{
    const float x2 = x * x;
    return 1.0f - x2 * (1.0f / 6.0f - x2 * (1.0f / 120.0f - x2 * (1.0f / 5040.0f)));
}

/* cos and sin of pi / 64, the half-bin angle of FJA_CAL_BINS = 64. */
#define COS_HALF_BIN 0.998795456205172f
#define SIN_HALF_BIN 0.049067674327418f
_Static_assert(FJA_CAL_BINS == 64u, "the half-bin rotation is pi / 64");

/*
 * c_k, s_k of the bin means m_b (mean removed) at the bin centres
 * th_b = (2 b + 1) pi / 64, divided by the bin's averaging gain, and (with
 * fit != NULL) the fitted curve's bin means added into fit[].  The angles
 * come from rotations (no sin or cos: this runs in the tick that ends a
 * run); 64 rotations lose about 64 float32 roundings, 4e-6 relative.
 */
static void harmonic(const float *m, uint32_t k, float *ck, float *sk, float *fit)
{
    /* e^{i k pi / 64} by k rotations of pi / 64, and its square: the step */
    float c0 = 1.0f;
    float s0 = 0.0f;
    for (uint32_t j = 0; j < k; ++j) {
        const float c = c0 * COS_HALF_BIN - s0 * SIN_HALF_BIN;
        s0 = s0 * COS_HALF_BIN + c0 * SIN_HALF_BIN;
        c0 = c;
    }
    const float cd = c0 * c0 - s0 * s0;
    const float sd = 2.0f * s0 * c0;
    const float x = (float)k * (FJA_TWO_PI_F / 2.0f) / (float)FJA_CAL_BINS;
    if (fit == NULL) {
        float sc = 0.0f;
        float ss = 0.0f;
        float c = c0;
        float s = s0;
        for (uint32_t b = 0; b < FJA_CAL_BINS; ++b) {
            sc += m[b] * c;
            ss += m[b] * s;
            const float cn = c * cd - s * sd;
            s = s * cd + c * sd;
            c = cn;
        }
        const float g = (2.0f / (float)FJA_CAL_BINS) * x_over_sin(x);
        *ck = sc * g;
        *sk = ss * g;
        return;
    }
    const float att = sin_over_x(x);
    float c = c0;
    float s = s0;
    for (uint32_t b = 0; b < FJA_CAL_BINS; ++b) {
        fit[b] += att * (*ck * c + *sk * s);
        const float cn = c * cd - s * sd;
        s = s * cd + c * sd;
        c = cn;
    }
}

/* Out of line: it runs once, at the end of a calibration, from the control
 * interrupt; inlined by link-time optimisation, its locals sat in the
 * application step's frame on every tick's stack. */
FJA_NOINLINE fja_cal_state_t fja_cal_acc_fit(fja_cal_acc_t *acc, fja_cal_cfg_t *out,
                                             float *residual_rms_counts)
{
    if (acc->strayed) {
        return FJA_CAL_REJ_DEFLECTION;
    }
    /* The bin means, in place of the sums (the measurement is used up), less
     * their mean; then bin_ref holds the fitted curve's bin means. */
    float *mean = acc->sum;
    float *fit = acc->bin_ref;
    float dc = 0.0f;
    for (size_t b = 0; b < FJA_CAL_BINS; ++b) {
        if (acc->n[b] < FJA_CAL_MIN_SAMPLES) {
            return FJA_CAL_REJ_COVERAGE;
        }
    }
    for (size_t b = 0; b < FJA_CAL_BINS; ++b) {
        mean[b] = acc->bin_ref[b] + acc->sum[b] / (float)acc->n[b];
        dc += mean[b];
    }
    dc /= (float)FJA_CAL_BINS;
    for (size_t b = 0; b < FJA_CAL_BINS; ++b) {
        mean[b] -= dc;
        fit[b] = 0.0f;
    }
    fja_cal_cfg_t *const c = &acc->fit;
    for (uint32_t k = 1u; k <= FJA_CAL_HARMONICS; ++k) {
        harmonic(mean, k, &c->cos_counts[k - 1u], &c->sin_counts[k - 1u], NULL);
        harmonic(mean, k, &c->cos_counts[k - 1u], &c->sin_counts[k - 1u], fit);
    }
    float r2 = 0.0f;
    for (uint32_t b = 0; b < FJA_CAL_BINS; ++b) {
        const float r = mean[b] - fit[b];
        r2 += r * r;
    }
    const float rms = sqrtf(r2 / (float)FJA_CAL_BINS);
    if (residual_rms_counts != NULL) {
        *residual_rms_counts = rms;
    }
    if (!(rms <= FJA_CAL_MAX_RESIDUAL_COUNTS) || fja_cal_check_cfg(c) != FJA_OK) {
        return FJA_CAL_REJ_FIT;
    }
    *out = *c;
    return FJA_CAL_DONE;
}
