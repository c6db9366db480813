// SPDX-License-Identifier: Apache-2.0
/*
 * fja_ident.c - identification excitation generator (see fja_ident.h).
 */
#include "fja_ident.h"

#include <math.h>
#include <stddef.h>

#include "fja_math.h"

/*
 * Feedback taps of a maximal-length Fibonacci LFSR per order (bit numbers
 * counted from 1, as in Xilinx XAPP052 "Efficient Shift Registers, LFSR
 * Counters, and Long Pseudo-Random Sequence Generators", table 3).  The
 * unit test checks the period 2^n - 1 of every order up to 20.
 */
#define T1(a) (1u << ((a)-1u))
static const uint32_t k_taps[FJA_IDENT_PRBS_ORDER_MAX + 1u] = {
    [3] = T1(3) | T1(2),
    [4] = T1(4) | T1(3),
    [5] = T1(5) | T1(3),
    [6] = T1(6) | T1(5),
    [7] = T1(7) | T1(6),
    [8] = T1(8) | T1(6) | T1(5) | T1(4),
    [9] = T1(9) | T1(5),
    [10] = T1(10) | T1(7),
    [11] = T1(11) | T1(9),
    [12] = T1(12) | T1(6) | T1(4) | T1(1),
    [13] = T1(13) | T1(4) | T1(3) | T1(1),
    [14] = T1(14) | T1(5) | T1(3) | T1(1),
    [15] = T1(15) | T1(14),
    [16] = T1(16) | T1(15) | T1(13) | T1(4),
    [17] = T1(17) | T1(14),
    [18] = T1(18) | T1(11),
    [19] = T1(19) | T1(6) | T1(2) | T1(1),
    [20] = T1(20) | T1(17),
    [21] = T1(21) | T1(19),
    [22] = T1(22) | T1(21),
    [23] = T1(23) | T1(18),
    [24] = T1(24) | T1(23) | T1(22) | T1(17),
    [25] = T1(25) | T1(22),
    [26] = T1(26) | T1(6) | T1(2) | T1(1),
    [27] = T1(27) | T1(5) | T1(2) | T1(1),
    [28] = T1(28) | T1(25),
    [29] = T1(29) | T1(27),
    [30] = T1(30) | T1(6) | T1(4) | T1(1),
    [31] = T1(31) | T1(28),
};
#undef T1

static bool finite_f(float x)
{
    return isfinite(x) != 0;
}

/* Parity of a 32-bit word, without a data-dependent loop. */
static uint32_t parity32(uint32_t x)
{
    x ^= x >> 16;
    x ^= x >> 8;
    x ^= x >> 4;
    x ^= x >> 2;
    x ^= x >> 1;
    return x & 1u;
}

/* Shift the register once; the level follows the bit shifted in. */
static void lfsr_advance(fja_ident_t *g)
{
    const uint32_t fb = parity32(g->lfsr & g->taps);
    g->lfsr = ((g->lfsr << 1) | fb) & g->mask;
    g->level = fb != 0u ? 1.0f : -1.0f;
}

static void start(fja_ident_t *g)
{
    const fja_ident_cfg_t *cfg = g->cfg;
    g->tick = 0u;
    g->done = false;
    g->phase = 0.0f;
    g->f_hz = cfg->chirp_f0_hz;
    g->level = 1.0f;
    g->hold_left = 0u;
    if (cfg->kind == FJA_IDENT_PRBS) {
        g->lfsr = cfg->prbs_seed & g->mask;
    }
}

int fja_ident_init(fja_ident_t *g, const fja_ident_cfg_t *cfg)
{
    if (g == NULL || cfg == NULL) {
        return FJA_ERR_NULL;
    }
    if (!finite_f(cfg->period_s) || !finite_f(cfg->current_limit_a) ||
        !finite_f(cfg->amplitude_a) || !finite_f(cfg->bias_a) || !finite_f(cfg->duration_s)) {
        return FJA_ERR_NONFINITE;
    }
    if (cfg->kind == FJA_IDENT_CHIRP &&
        (!finite_f(cfg->chirp_f0_hz) || !finite_f(cfg->chirp_f1_hz))) {
        return FJA_ERR_NONFINITE;
    }
    if ((unsigned)cfg->kind >= (unsigned)FJA_IDENT_KIND_COUNT_) {
        return FJA_ERR_RANGE;
    }
    if (!(cfg->period_s >= 1.0e-5f && cfg->period_s <= 0.1f)) {
        return FJA_ERR_RANGE;
    }
    if (!(cfg->current_limit_a > 0.0f) || !(cfg->amplitude_a > 0.0f)) {
        return FJA_ERR_RANGE;
    }
    const float bound = fabsf(cfg->bias_a) + cfg->amplitude_a;
    if (!(bound <= FJA_IDENT_MAX_FRACTION * cfg->current_limit_a)) {
        return FJA_ERR_RANGE;
    }
    if (!(cfg->duration_s > 0.0f && cfg->duration_s <= FJA_IDENT_MAX_DURATION_S)) {
        return FJA_ERR_RANGE;
    }
    const float ticks_f = cfg->duration_s / cfg->period_s + 0.5f;
    if (!(ticks_f >= 1.0f)) {
        return FJA_ERR_RANGE; /* shorter than one tick */
    }
    /* duration <= 3600 s and period >= 1e-5 s: ticks_f <= 3.6e8 fits. */
    const uint32_t n_ticks = (uint32_t)ticks_f;

    uint32_t mask = 0u;
    uint32_t taps = 0u;
    float df = 0.0f;
    if (cfg->kind == FJA_IDENT_PRBS) {
        if (cfg->prbs_order < FJA_IDENT_PRBS_ORDER_MIN ||
            cfg->prbs_order > FJA_IDENT_PRBS_ORDER_MAX || cfg->prbs_hold_ticks == 0u) {
            return FJA_ERR_RANGE;
        }
        mask = (uint32_t)((1ull << cfg->prbs_order) - 1ull);
        taps = k_taps[cfg->prbs_order];
        if ((cfg->prbs_seed & mask) == 0u) {
            return FJA_ERR_RANGE; /* the all-zero state never leaves itself */
        }
    } else {
        /* f1 at most Nyquist, tested as f1 T <= 1/2 so that 500 Hz at
         * 1e-3f s (not exactly 1 ms in float) is accepted. */
        if (!(cfg->chirp_f0_hz >= 0.0f && cfg->chirp_f0_hz < cfg->chirp_f1_hz &&
              cfg->chirp_f1_hz * cfg->period_s <= 0.5f)) {
            return FJA_ERR_RANGE;
        }
        df = (cfg->chirp_f1_hz - cfg->chirp_f0_hz) / (float)n_ticks;
    }

    *g = (fja_ident_t){
        .cfg = cfg,
        .n_ticks = n_ticks,
        .mask = mask,
        .taps = taps,
        .df_hz = df,
        .bound_a = bound,
    };
    start(g);
    return FJA_OK;
}

void fja_ident_reset(fja_ident_t *g)
{
    if (g == NULL || g->cfg == NULL) {
        return;
    }
    start(g);
}

float fja_ident_step(fja_ident_t *g)
{
    if (g == NULL || g->cfg == NULL || g->done) {
        return 0.0f;
    }
    const fja_ident_cfg_t *cfg = g->cfg;
    float x;
    if (cfg->kind == FJA_IDENT_PRBS) {
        if (g->hold_left == 0u) {
            lfsr_advance(g);
            g->hold_left = cfg->prbs_hold_ticks;
        }
        g->hold_left--;
        x = g->level;
    } else {
        x = fja_sin_turn(g->phase);
        /* f * period <= 0.5 (validated), so one wrap keeps phase in [0, 1). */
        g->phase += g->f_hz * cfg->period_s;
        if (g->phase >= 1.0f) {
            g->phase -= 1.0f;
        }
        g->f_hz = cfg->chirp_f0_hz + g->df_hz * (float)(g->tick + 1u);
    }
    float i = cfg->bias_a + cfg->amplitude_a * x;
    /* Defence in depth: the bound holds whatever the rounding above. */
    if (i > g->bound_a) {
        i = g->bound_a;
    } else if (i < -g->bound_a) {
        i = -g->bound_a;
    }
    g->tick++;
    if (g->tick >= g->n_ticks) {
        g->done = true;
    }
    return i;
}

bool fja_ident_done(const fja_ident_t *g)
{
    return g == NULL || g->cfg == NULL || g->done;
}

void fja_ident_abort(fja_ident_t *g)
{
    if (g != NULL) {
        g->done = true;
    }
}

uint32_t fja_ident_length_ticks(const fja_ident_t *g)
{
    return g == NULL ? 0u : g->n_ticks;
}

uint32_t fja_ident_prbs_register(const fja_ident_t *g)
{
    return g == NULL ? 0u : g->lfsr;
}
