// SPDX-License-Identifier: Apache-2.0
/*
 * fja_co_sync.c - SYNC producer and consumer (fja_co_sync.h).
 */
#include "fja_co_sync.h"

#include <stddef.h>

#include "fja_err.h"

#define SYNC_OVERFLOW_MAX 240u

static bool overflow_valid(uint8_t overflow)
{
    return overflow == 0u || (overflow >= 2u && overflow <= SYNC_OVERFLOW_MAX);
}

int fja_co_sync_producer_init(fja_co_sync_producer_t *p, const fja_co_sync_producer_cfg_t *cfg)
{
    if (p == NULL || cfg == NULL) {
        return FJA_ERR_NULL;
    }
    if (cfg->cob_id > 0x7FFu || cfg->period_ticks == 0u || !overflow_valid(cfg->overflow)) {
        return FJA_ERR_RANGE;
    }
    p->cfg = *cfg;
    p->ticks = 0u;
    p->counter = 1u;
    p->started = false;
    return FJA_OK;
}

bool fja_co_sync_producer_step(fja_co_sync_producer_t *p, fja_co_frame_t *tx)
{
    if (p == NULL || tx == NULL) {
        return false;
    }
    if (p->started) {
        p->ticks++;
        if (p->ticks < p->cfg.period_ticks) {
            return false;
        }
    }
    p->started = true;
    p->ticks = 0u;
    if (p->cfg.overflow == 0u) {
        fja_co_frame_clear(tx, p->cfg.cob_id, 0u);
        return true;
    }
    fja_co_frame_clear(tx, p->cfg.cob_id, 1u);
    tx->data[0] = p->counter;
    p->counter = (p->counter >= p->cfg.overflow) ? 1u : (uint8_t)(p->counter + 1u);
    return true;
}

int fja_co_sync_consumer_init(fja_co_sync_consumer_t *c, const fja_co_sync_consumer_cfg_t *cfg)
{
    if (c == NULL || cfg == NULL) {
        return FJA_ERR_NULL;
    }
    if (cfg->cob_id > 0x7FFu || !overflow_valid(cfg->overflow)) {
        return FJA_ERR_RANGE;
    }
    c->cfg = *cfg;
    c->counter = 0u;
    c->seen = false;
    c->lost = false;
    c->since_ms = 0u;
    return FJA_OK;
}

uint32_t fja_co_sync_consumer_on_frame(fja_co_sync_consumer_t *c, const fja_co_frame_t *rx,
                                       uint8_t *counter)
{
    if (c == NULL || rx == NULL || rx->rtr || rx->id != c->cfg.cob_id) {
        return 0u;
    }
    uint32_t ev = FJA_CO_SYNC_EV_SYNC;
    uint8_t got = 0u;
    uint8_t want_dlc = (uint8_t)((c->cfg.overflow == 0u) ? 0u : 1u);
    if (rx->dlc != want_dlc) {
        ev |= FJA_CO_SYNC_EV_LENGTH;
    } else if (want_dlc == 1u) {
        got = rx->data[0];
        if (got == 0u || got > c->cfg.overflow) {
            ev |= FJA_CO_SYNC_EV_COUNTER;
        } else if (c->counter != 0u) {
            uint8_t next = (c->counter >= c->cfg.overflow) ? 1u : (uint8_t)(c->counter + 1u);
            if (got != next) {
                ev |= FJA_CO_SYNC_EV_COUNTER;
            }
        }
        c->counter = got;
    }
    if (counter != NULL) {
        *counter = got;
    }
    c->seen = true;
    c->lost = false;
    c->since_ms = 0u;
    return ev;
}

uint32_t fja_co_sync_consumer_step(fja_co_sync_consumer_t *c, uint32_t elapsed_ms)
{
    if (c == NULL || c->cfg.timeout_ms == 0u || !c->seen || c->lost) {
        return 0u;
    }
    c->since_ms = (c->since_ms > UINT32_MAX - elapsed_ms) ? UINT32_MAX : c->since_ms + elapsed_ms;
    if (c->since_ms > c->cfg.timeout_ms) {
        c->lost = true;
        return FJA_CO_SYNC_EV_TIMEOUT;
    }
    return 0u;
}
