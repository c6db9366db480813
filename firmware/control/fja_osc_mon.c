// SPDX-License-Identifier: Apache-2.0
/*
 * fja_osc_mon.c - a loop that oscillates against the current limit
 * (fja_osc_mon.h).
 */
#include "fja_osc_mon.h"

#include <math.h>
#include <stddef.h>

#include "fja_err.h"

int fja_osc_mon_check_cfg(const fja_osc_mon_cfg_t *cfg)
{
    if (cfg == NULL) {
        return FJA_ERR_NULL;
    }
    if (!isfinite(cfg->ref_band_nm)) {
        return FJA_ERR_NONFINITE;
    }
    if (cfg->episodes == 0u) {
        return FJA_OK; /* off: the other fields are not used */
    }
    if (cfg->episodes < 2u || cfg->episodes > 64u || cfg->half_period_max_ticks < 2u ||
        !(cfg->ref_band_nm > 0.0f)) {
        return FJA_ERR_RANGE;
    }
    return FJA_OK;
}

int fja_osc_mon_init(fja_osc_mon_t *m, const fja_osc_mon_cfg_t *cfg)
{
    if (m == NULL) {
        return FJA_ERR_NULL;
    }
    const int err = fja_osc_mon_check_cfg(cfg);
    if (err != FJA_OK) {
        return err;
    }
    *m = (fja_osc_mon_t){.cfg = cfg};
    return FJA_OK;
}

static void restart(fja_osc_mon_t *m)
{
    m->run_sign = 0;
    m->run_len = 0u;
    m->count = 0u;
}

bool fja_osc_mon_step(fja_osc_mon_t *m, const fja_osc_mon_in_t *in, float *half_period_ticks)
{
    if (m == NULL || in == NULL || half_period_ticks == NULL || m->cfg == NULL ||
        m->cfg->episodes == 0u) {
        return false;
    }
    const fja_osc_mon_cfg_t *c = m->cfg;
    if (!in->armed) {
        restart(m);
        m->armed_ticks = 0u;
        return false;
    }
    if (m->armed_ticks < FJA_OSC_MON_SETTLE_TICKS) {
        m->armed_ticks++;
    }
    if (m->since < UINT16_MAX) {
        m->since++;
    }
    if (m->count > 0u) {
        m->chain_ticks++;
        if (m->since > c->half_period_max_ticks) {
            m->count = 0u; /* the next episode is late: the chain ends */
        }
    }
    if (!in->at_limit) {
        m->run_sign = 0;
        m->run_len = 0u;
        return false;
    }
    const int8_t sign = in->tau_m_nm >= 0.0f ? (int8_t)1 : (int8_t)-1;
    if (sign != m->run_sign) {
        m->run_sign = sign;
        m->run_len = 0u;
    }
    if (m->run_len < UINT16_MAX) {
        m->run_len++;
    }
    if (m->run_len != FJA_OSC_MON_MIN_WIDTH) {
        return false; /* not yet an episode, or one already counted */
    }
    /* a desired torque that moved since the last episode drives the swing */
    if (m->count > 0u && sign != m->last_sign &&
        fabsf(in->tau_des_nm - m->tau_ref_nm) <= c->ref_band_nm) {
        m->count++;
    } else {
        m->count = 1u; /* a new chain starts here */
        m->chain_ticks = 0u;
        m->chain_early = m->armed_ticks < FJA_OSC_MON_SETTLE_TICKS;
    }
    m->tau_ref_nm = in->tau_des_nm;
    m->last_sign = sign;
    m->since = 0u;
    if (m->count > m->peak_count) {
        m->peak_count = m->count;
    }
    const uint32_t need = (uint32_t)c->episodes + (m->chain_early ? FJA_OSC_MON_EARLY_EXTRA : 0u);
    if (m->count < need) {
        return false;
    }
    *half_period_ticks = (float)m->chain_ticks / (float)(m->count - 1u);
    m->count = 0u;
    return true;
}
