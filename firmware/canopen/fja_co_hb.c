// SPDX-License-Identifier: Apache-2.0
/*
 * fja_co_hb.c - heartbeat producer and consumer (fja_co_hb.h).
 */
#include "fja_co_hb.h"

#include <stddef.h>

#include "fja_err.h"

/* Time accumulators saturate instead of wrapping: a very late call must still
 * read as "late". */
static uint32_t add_sat(uint32_t a, uint32_t b)
{
    return (a > UINT32_MAX - b) ? UINT32_MAX : a + b;
}

int fja_co_hb_producer_init(fja_co_hb_producer_t *p, const fja_co_hb_producer_cfg_t *cfg)
{
    if (p == NULL || cfg == NULL) {
        return FJA_ERR_NULL;
    }
    if (cfg->node_id == 0u || cfg->node_id > FJA_CO_NODE_ID_MAX) {
        return FJA_ERR_RANGE;
    }
    p->cfg = *cfg;
    p->state = FJA_CO_NMT_PREOPERATIONAL;
    p->since_ms = 0u;
    return FJA_OK;
}

int fja_co_hb_producer_set_state(fja_co_hb_producer_t *p, fja_co_nmt_state_t state)
{
    if (p == NULL) {
        return FJA_ERR_NULL;
    }
    if (state != FJA_CO_NMT_STOPPED && state != FJA_CO_NMT_OPERATIONAL &&
        state != FJA_CO_NMT_PREOPERATIONAL) {
        return FJA_ERR_RANGE;
    }
    p->state = state;
    return FJA_OK;
}

void fja_co_hb_producer_bootup(const fja_co_hb_producer_t *p, fja_co_frame_t *tx)
{
    fja_co_frame_clear(tx, FJA_CO_NMT_EC_BASE + p->cfg.node_id, 1u);
    tx->data[0] = (uint8_t)FJA_CO_NMT_BOOTUP;
}

bool fja_co_hb_producer_step(fja_co_hb_producer_t *p, uint32_t elapsed_ms, fja_co_frame_t *tx)
{
    if (p == NULL || tx == NULL || p->cfg.period_ms == 0u) {
        return false;
    }
    p->since_ms = add_sat(p->since_ms, elapsed_ms);
    if (p->since_ms < p->cfg.period_ms) {
        return false;
    }
    p->since_ms -= p->cfg.period_ms;
    if (p->since_ms >= p->cfg.period_ms) {
        p->since_ms = 0u; /* more than a period late: one frame, restart the phase */
    }
    fja_co_frame_clear(tx, FJA_CO_NMT_EC_BASE + p->cfg.node_id, 1u);
    tx->data[0] = (uint8_t)p->state;
    return true;
}

int fja_co_hb_consumer_init(fja_co_hb_consumer_t *c, const fja_co_hb_consumer_cfg_t *cfg)
{
    if (c == NULL || cfg == NULL) {
        return FJA_ERR_NULL;
    }
    if (cfg->node_id == 0u || cfg->node_id > FJA_CO_NODE_ID_MAX || cfg->time_ms == 0u) {
        return FJA_ERR_RANGE;
    }
    c->cfg = *cfg;
    c->state = FJA_CO_NMT_UNKNOWN;
    c->monitoring = false;
    c->lost = false;
    c->since_ms = 0u;
    return FJA_OK;
}

uint32_t fja_co_hb_consumer_on_frame(fja_co_hb_consumer_t *c, const fja_co_frame_t *rx)
{
    if (c == NULL || rx == NULL) {
        return 0u;
    }
    fja_co_nmt_state_t st;
    int rc = fja_co_nmt_parse_ec(rx, c->cfg.node_id, &st);
    if (rc == FJA_ERR_CO_PROTOCOL) {
        return FJA_CO_HB_EV_INVALID;
    }
    if (rc != FJA_OK) {
        return 0u;
    }
    uint32_t ev = 0u;
    if (st == FJA_CO_NMT_BOOTUP) {
        ev |= FJA_CO_HB_EV_BOOTUP;
        if (c->state != st) {
            ev |= FJA_CO_HB_EV_STATE;
        }
        c->state = st;
        c->monitoring = false;
        c->lost = false;
        c->since_ms = 0u;
        return ev;
    }
    if (c->state != st || c->lost) {
        ev |= FJA_CO_HB_EV_STATE;
    }
    c->state = st;
    c->monitoring = true;
    c->lost = false;
    c->since_ms = 0u;
    return ev;
}

uint32_t fja_co_hb_consumer_step(fja_co_hb_consumer_t *c, uint32_t elapsed_ms)
{
    if (c == NULL || !c->monitoring || c->lost) {
        return 0u;
    }
    c->since_ms = add_sat(c->since_ms, elapsed_ms);
    if (c->since_ms > c->cfg.time_ms) {
        c->lost = true;
        return FJA_CO_HB_EV_TIMEOUT;
    }
    return 0u;
}
