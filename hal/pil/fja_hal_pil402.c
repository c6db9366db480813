// SPDX-License-Identifier: Apache-2.0
/*
 * fja_hal_pil402.c - the CiA 402 PIL variant's CAN port (see the header).
 */
#include "fja_hal_pil402.h"

#include <stddef.h>
#include <string.h>

void fja_hal_pil402_init(fja_hal_pil402_t *p)
{
    memset(p, 0, sizeof *p);
    fja_can_ring_reset(&p->rx);
}

void fja_hal_pil402_load(fja_hal_pil402_t *p, const fja_pil402_down_t *d)
{
    for (unsigned i = 0u; i < d->n && i < FJA_PIL402_MAX_FRAMES; i++) {
        (void)fja_can_ring_push(&p->rx, &d->frame[i]); /* a full ring counts it */
    }
}

void fja_hal_pil402_take(fja_hal_pil402_t *p, fja_pil402_up_t *up)
{
    up->n = p->n_tx;
    memcpy(up->frame, p->tx, sizeof up->frame);
    if (p->tx_dropped) {
        up->flags |= FJA_PIL402_UP_DROPPED;
    }
    p->n_tx = 0u;
    p->tx_dropped = false;
}

static int send(void *ctx, const fja_hal_can_frame_t *frame)
{
    fja_hal_pil402_t *p = ctx;
    if (frame->extended) {
        p->tx_extended++;
        return FJA_OK;
    }
    if (p->n_tx >= FJA_PIL402_MAX_FRAMES) {
        p->tx_dropped = true;
        p->tx_dropped_total++;
        return FJA_ERR_HAL_FULL;
    }
    p->tx[p->n_tx++] = *frame;
    return FJA_OK;
}

static int receive(void *ctx, fja_hal_can_frame_t *frame)
{
    fja_hal_pil402_t *p = ctx;
    return fja_can_ring_pop(&p->rx, frame) ? FJA_OK : FJA_ERR_HAL_EMPTY;
}

static int status(void *ctx, fja_hal_can_status_t *st)
{
    const fja_hal_pil402_t *p = ctx;
    *st = (fja_hal_can_status_t){.state = FJA_HAL_CAN_ERROR_ACTIVE, .rx_overruns = p->rx.overruns};
    return FJA_OK;
}

static const fja_hal_can_api_t k_api = {.send = send, .receive = receive, .status = status};

fja_hal_can_t fja_hal_pil402_port(fja_hal_pil402_t *p)
{
    return (fja_hal_can_t){.api = &k_api, .ctx = p};
}
