// SPDX-License-Identifier: Apache-2.0
/*
 * fja_quant.c - error-feedback quantiser (see fja_quant.h).
 */
#include "fja_quant.h"

#include <stddef.h>
#include <string.h>

#include "fja_err.h"

static bool is_finite(float x)
{
    uint32_t u;
    memcpy(&u, &x, sizeof u);
    return (u & 0x7F800000u) != 0x7F800000u;
}

static float clipf(float x, float lim)
{
    return x > lim ? lim : (x < -lim ? -lim : x);
}

int fja_quant_init(fja_quant_t *q, const fja_quant_cfg_t *cfg)
{
    if (q == NULL || cfg == NULL) {
        return FJA_ERR_NULL;
    }
    if (cfg->limit == 0u || cfg->limit > FJA_QUANT_LIMIT_MAX) {
        return FJA_ERR_RANGE;
    }
    *q = (fja_quant_t){.cfg = *cfg};
    return FJA_OK;
}

void fja_quant_reset(fja_quant_t *q)
{
    if (q != NULL) {
        q->residual = 0;
        q->clipped = false;
    }
}

/* Nearest integer of v / 2^16, halves away from zero. */
static int64_t div_one_nearest(int64_t v)
{
    const int64_t half = FJA_QUANT_ONE / 2;
    return v >= 0 ? (v + half) / FJA_QUANT_ONE : -((-v + half) / FJA_QUANT_ONE);
}

int fja_quant_step(fja_quant_t *q, float x, int16_t *out)
{
    if (q == NULL || out == NULL) {
        return FJA_ERR_NULL;
    }
    if (!is_finite(x)) {
        *out = 0;
        return FJA_ERR_NONFINITE;
    }
    const int64_t lim = (int64_t)q->cfg.limit;
    const float xc = clipf(x, (float)lim);
    /* |xc| <= 32767: xc * 2^16 is exact in float32 and fits an int32 */
    const float x_fx_f = xc * (float)FJA_QUANT_ONE;
    /* through int32 (one VCVT on the target; a float to int64 conversion is a
     * double-precision library call there) */
    const int64_t x_fx =
        x_fx_f >= 0.0f ? (int64_t)(int32_t)(x_fx_f + 0.5f) : -(int64_t)(int32_t)(-x_fx_f + 0.5f);
    const int64_t u = x_fx + q->residual;
    int64_t o = div_one_nearest(u);
    o = o > lim ? lim : (o < -lim ? -lim : o);
    int64_t r = u - o * FJA_QUANT_ONE;
    const int64_t rmax = FJA_QUANT_ONE / 2;
    r = r > rmax ? rmax : (r < -rmax ? -rmax : r);
    q->residual = (int32_t)r;
    q->clipped = xc != x;
    *out = (int16_t)o;
    return FJA_OK;
}

int16_t fja_quant_round(float x, uint16_t limit)
{
    if (!(x == x)) {
        return 0;
    }
    const float lim = (float)(limit > FJA_QUANT_LIMIT_MAX ? FJA_QUANT_LIMIT_MAX : limit);
    const float xc = clipf(x, lim);
    return (int16_t)(xc >= 0.0f ? (int32_t)(xc + 0.5f) : -(int32_t)(-xc + 0.5f));
}
