// SPDX-License-Identifier: Apache-2.0
/*
 * fja_hal_cia402.c - sensing and actuation over a CiA 402 drive in CST
 * (see fja_hal_cia402.h).
 */
#include "fja_hal_cia402.h"

#include <string.h>

#include "fja_co_emcy.h"
#include "fja_co_nmt.h"
#include "fja_co_sync.h"
#include "fja_fault.h"
#include "fja_hal_link.h"
#include "fja_math.h"

#define PDO_NOT_VALID 0x80000000u

/* Kinds of start-up steps. */
enum {
    OP_RESET_COMM = 1, /* NMT reset communication, then wait for the boot-up frame */
    OP_CHECK,          /* upload, compare with value (len bytes) */
    OP_WRITE,          /* download value (len bytes) */
    OP_START           /* NMT start: RUNNING */
};

static void add_op(fja_hal_cia402_t *d, uint8_t kind, uint16_t index, uint8_t sub, uint32_t value,
                   uint8_t len)
{
    if (d->n_ops < FJA_HAL_CIA402_MAX_OPS) {
        d->ops[d->n_ops++] = (fja_hal_cia402_op_t){
            .kind = kind, .index = index, .subindex = sub, .value = value, .len = len};
    }
}

/* The standard mapping procedure for one PDO: not valid, transmission type,
 * mapping cleared, entries, count, valid. */
static void add_pdo(fja_hal_cia402_t *d, uint16_t comm, uint16_t map, uint32_t cob_id,
                    uint8_t trans, uint16_t event_ms, const uint32_t *entries, uint8_t n)
{
    add_op(d, OP_WRITE, comm, 1u, cob_id | PDO_NOT_VALID, 4u);
    add_op(d, OP_WRITE, comm, 2u, trans, 1u);
    if (event_ms != 0u) {
        add_op(d, OP_WRITE, comm, 5u, event_ms, 2u);
    }
    add_op(d, OP_WRITE, map, 0u, 0u, 1u);
    for (uint8_t i = 0; i < n; ++i) {
        add_op(d, OP_WRITE, map, (uint8_t)(i + 1u), entries[i], 4u);
    }
    add_op(d, OP_WRITE, map, 0u, n, 1u);
    add_op(d, OP_WRITE, comm, 1u, cob_id, 4u);
}

static void build_ops(fja_hal_cia402_t *d)
{
    const fja_hal_cia402_cfg_t *c = &d->cfg;
    const uint32_t n = c->node_id;
    static const uint32_t k_rpdo1[] = {0x60400010u, 0x60710010u};
    static const uint32_t k_tpdo1[] = {0x60640020u, 0x60E40120u};
    static const uint32_t k_tpdo2[] = {0x60410010u};
    d->n_ops = 0u;
    add_op(d, OP_RESET_COMM, 0u, 0u, 0u, 0u);
    add_op(d, OP_CHECK, 0x1018u, 1u, c->vendor_id, 4u);
    add_op(d, OP_CHECK, 0x1018u, 2u, c->product_code, 4u);
    add_op(d, OP_CHECK, 0x1018u, 3u, c->revision, 4u);
    add_op(d, OP_CHECK, 0x6076u, 0u, c->rated_torque_mnm, 4u);
    add_pdo(d, 0x1400u, 0x1600u, 0x200u + n, 1u, 0u, k_rpdo1, 2u);
    add_pdo(d, 0x1800u, 0x1A00u, 0x180u + n, 1u, 0u, k_tpdo1, 2u);
    add_pdo(d, 0x1801u, 0x1A01u, 0x280u + n, FJA_HAL_CIA402_TPDO2_TRANS, c->status_event_ms,
            k_tpdo2, 1u);
    add_op(d, OP_WRITE, 0x1006u, 0u, c->sync_period_us, 4u);
    add_op(d, OP_WRITE, 0x1017u, 0u, c->heartbeat_producer_ms, 2u);
    add_op(d, OP_WRITE, 0x6060u, 0u, (uint32_t)FJA_HAL_CIA402_MODE_CST, 1u);
    add_op(d, OP_CHECK, 0x6061u, 0u, (uint32_t)FJA_HAL_CIA402_MODE_CST, 1u);
    add_op(d, OP_WRITE, 0x6072u, 0u, c->max_torque_permille, 2u);
    add_op(d, OP_START, 0u, 0u, 0u, 0u);
}

static bool finite_pos(float x)
{
    return x > 0.0f && x < 3.0e38f;
}

bool fja_hal_cia402_cfg_valid(const fja_hal_cia402_cfg_t *cfg)
{
    if (cfg == NULL) {
        return false;
    }
    return cfg->node_id >= 1u && cfg->node_id <= FJA_CO_NODE_ID_MAX && cfg->motor_cpr > 0u &&
           cfg->joint_cpr > 0u && (cfg->motor_sign == 1 || cfg->motor_sign == -1) &&
           (cfg->joint_sign == 1 || cfg->joint_sign == -1) && finite_pos(cfg->gear_ratio) &&
           cfg->rated_torque_mnm > 0u && finite_pos(cfg->torque_constant_nm_per_a) &&
           cfg->max_torque_permille >= 1u && cfg->max_torque_permille <= 32767u &&
           cfg->sync_period_us > 0u && cfg->heartbeat_producer_ms > 0u &&
           cfg->heartbeat_consumer_ms > cfg->heartbeat_producer_ms && cfg->status_event_ms > 0u &&
           cfg->sdo_timeout_ms > 0u && cfg->boot_timeout_ms > 0u && cfg->transition_timeout_ms > 0u;
}

int fja_hal_cia402_init(fja_hal_cia402_t *d, const fja_hal_cia402_cfg_t *cfg, fja_hal_can_t port)
{
    if (d == NULL || !fja_hal_cia402_cfg_valid(cfg)) {
        return FJA_ERR_HAL_ARG;
    }
    memset(d, 0, sizeof *d);
    d->cfg = *cfg;
    d->port = port;
    const fja_co_sdo_cfg_t sc = {.node_id = cfg->node_id, .timeout_ms = cfg->sdo_timeout_ms};
    const fja_co_hb_consumer_cfg_t hc = {.node_id = cfg->node_id,
                                         .time_ms = cfg->heartbeat_consumer_ms};
    const fja_co_402_cfg_t mc = {.hold = FJA_CO_402_READY_TO_SWITCH_ON,
                                 .transition_timeout_ms = cfg->transition_timeout_ms};
    const fja_quant_cfg_t qc = {.limit = cfg->max_torque_permille};
    /* SYNC_LOST_PERIODS periods, rounded up to whole ms (the step's unit) */
    const uint64_t lost_us = (uint64_t)FJA_HAL_CIA402_SYNC_LOST_PERIODS * cfg->sync_period_us;
    const fja_co_sync_consumer_cfg_t yc = {.cob_id = FJA_CO_SYNC_ID,
                                           .overflow = 0u,
                                           .timeout_ms = (uint32_t)((lost_us + 999u) / 1000u)};
    if (fja_co_sdo_init(&d->sdo, &sc) != FJA_OK || fja_co_hb_consumer_init(&d->hb, &hc) != FJA_OK ||
        fja_co_402_init(&d->sm, &mc) != FJA_OK || fja_quant_init(&d->quant, &qc) != FJA_OK ||
        fja_co_sync_consumer_init(&d->sync_rx, &yc) != FJA_OK) {
        return FJA_ERR_HAL_ARG; /* ranges checked above: not reached */
    }
    d->fault_output = true;
    d->allow_enable = true;
    d->phase = FJA_HAL_CIA402_IDLE;
    build_ops(d);
    return FJA_OK;
}

static int send(fja_hal_cia402_t *d, const fja_co_frame_t *f)
{
    fja_hal_can_frame_t h = {.id = f->id, .extended = false, .rtr = false, .dlc = f->dlc};
    memcpy(h.data, f->data, sizeof h.data);
    int rc = FJA_ERR_HAL_NOT_READY;
    if (d->port.api != NULL && d->port.api->send != NULL) {
        rc = d->port.api->send(d->port.ctx, &h);
    }
    if (rc != FJA_OK) {
        d->send_errors++;
        d->last_send_rc = rc;
    }
    return rc;
}

static void fail(fja_hal_cia402_t *d, fja_hal_cia402_err_t err, uint32_t expected, uint32_t got,
                 int result)
{
    const fja_hal_cia402_op_t *op = &d->ops[d->op];
    d->error = (fja_hal_cia402_error_t){.err = err,
                                        .index = op->index,
                                        .subindex = op->subindex,
                                        .expected = expected,
                                        .got = got,
                                        .abort_code = fja_co_sdo_abort_code(&d->sdo),
                                        .result = result};
    if (err != FJA_HAL_CIA402_ERR_SDO) {
        d->error.abort_code = 0u;
    }
    d->phase = FJA_HAL_CIA402_FAILED;
}

/* Send the request of the running step (or finish). */
static void begin_op(fja_hal_cia402_t *d)
{
    if (d->op >= d->n_ops) {
        d->phase = FJA_HAL_CIA402_RUNNING;
        return;
    }
    const fja_hal_cia402_op_t *op = &d->ops[d->op];
    fja_co_frame_t f;
    int rc = FJA_OK;
    d->op_ms = 0u;
    d->op_started = true;
    switch (op->kind) {
    case OP_RESET_COMM:
        (void)fja_co_nmt_command(&f, FJA_CO_NMT_RESET_COMM, d->cfg.node_id);
        rc = send(d, &f);
        break;
    case OP_START:
        (void)fja_co_nmt_command(&f, FJA_CO_NMT_START, d->cfg.node_id);
        rc = send(d, &f);
        if (rc == FJA_OK) {
            d->op++;
            d->phase = FJA_HAL_CIA402_RUNNING;
            d->run_ms = 0u;
            d->nmt_ok = false;
            d->have_sw = false;
            d->sw_bad_dlc = 0u;
            d->sw_ms = 0u;
            /* SYNC supervision begins with the first SYNC after NMT start:
             * before it the drive applies no RPDO, so there is no command
             * to zero */
            const fja_co_sync_consumer_cfg_t yc = d->sync_rx.cfg;
            (void)fja_co_sync_consumer_init(&d->sync_rx, &yc);
        }
        break;
    case OP_CHECK:
        memset(d->up_buf, 0, sizeof d->up_buf);
        rc = fja_co_sdo_upload_start(&d->sdo, op->index, op->subindex, d->up_buf, sizeof d->up_buf,
                                     &f);
        if (rc == FJA_OK) {
            rc = send(d, &f);
        }
        break;
    case OP_WRITE:
    default:
        fja_co_put_u32(d->down_buf, op->value);
        rc = fja_co_sdo_download_start(&d->sdo, op->index, op->subindex, d->down_buf, op->len,
                                       FJA_CO_SDO_AUTO, &f);
        if (rc == FJA_OK) {
            rc = send(d, &f);
        }
        break;
    }
    if (rc != FJA_OK) {
        fail(d, FJA_HAL_CIA402_ERR_SEND, 0u, 0u, rc);
    }
}

int fja_hal_cia402_start(fja_hal_cia402_t *d)
{
    if (d == NULL) {
        return FJA_ERR_HAL_ARG;
    }
    d->phase = FJA_HAL_CIA402_STARTING;
    d->error = (fja_hal_cia402_error_t){.err = FJA_HAL_CIA402_ERR_NONE};
    d->op = 0u;
    d->cycle_open = false;
    d->reached_enabled = false;
    d->fault = (fja_hal_cia402_fault_t){.cause = FJA_HAL_CIA402_FAULT_NONE};
    const fja_co_hb_consumer_cfg_t hc = d->hb.cfg;
    (void)fja_co_hb_consumer_init(&d->hb, &hc);
    const fja_co_402_cfg_t mc = d->sm.cfg;
    (void)fja_co_402_init(&d->sm, &mc);
    d->controlword = 0u;
    fja_quant_reset(&d->quant);
    begin_op(d);
    return d->phase == FJA_HAL_CIA402_FAILED ? d->error.result : FJA_OK;
}

/* The running SDO step has ended: check it and go on. */
static void sdo_done(fja_hal_cia402_t *d)
{
    const fja_hal_cia402_op_t *op = &d->ops[d->op];
    const int rc = fja_co_sdo_result(&d->sdo);
    if (rc != FJA_OK) {
        fail(d, FJA_HAL_CIA402_ERR_SDO, 0u, 0u, rc);
        return;
    }
    if (op->kind == OP_CHECK) {
        uint32_t got = fja_co_get_u32(d->up_buf);
        uint32_t want = op->value;
        if (op->len < 4u) {
            const uint32_t mask = (1u << (8u * op->len)) - 1u;
            got &= mask;
            want &= mask;
        }
        if (got != want || fja_co_sdo_size(&d->sdo) != op->len) {
            const fja_hal_cia402_err_t e = op->index == 0x1018u   ? FJA_HAL_CIA402_ERR_IDENTITY
                                           : op->index == 0x6076u ? FJA_HAL_CIA402_ERR_RATED_TORQUE
                                                                  : FJA_HAL_CIA402_ERR_MODE;
            fail(d, e, want, got, FJA_OK);
            return;
        }
    }
    d->op++;
    begin_op(d);
}

/* count times sign, without the overflow of -INT32_MIN */
static int32_t signed_count(uint32_t raw, int8_t sign)
{
    return (int32_t)(sign < 0 ? 0u - raw : raw);
}

static void latch(fja_hal_cia402_t *d, fja_hal_cia402_fault_t f)
{
    if (d->fault.cause == FJA_HAL_CIA402_FAULT_NONE) {
        d->fault = f;
    }
}

/* A SYNC received.  Consumer: the start of a tick's exchange, as
 * fja_hal_cia402_sync is for the producer.  Producer: a second SYNC producer
 * on the bus, counted. */
static int on_sync(fja_hal_cia402_t *d, const fja_co_frame_t *f)
{
    if (!d->cfg.sync_consumer) {
        d->syncs_foreign++;
        return FJA_HAL_CIA402_FRAME_OTHER;
    }
    const uint32_t ev = fja_co_sync_consumer_on_frame(&d->sync_rx, f, NULL);
    if ((ev & FJA_CO_SYNC_EV_SYNC) == 0u || d->phase != FJA_HAL_CIA402_RUNNING) {
        return FJA_HAL_CIA402_FRAME_TAKEN;
    }
    if ((ev & FJA_CO_SYNC_EV_LENGTH) != 0u) {
        d->sync_bad++;
    }
    if (d->cycle_open) {
        d->sync_overruns++; /* the previous cycle was never stepped */
    }
    d->syncs++;
    d->cycle_open = true;
    d->got_tpdo1 = false;
    d->bad_tpdo = false;
    /* the latch instant in the producer's time base: SYNCs received times the period */
    d->sync_us = (uint64_t)d->syncs * d->cfg.sync_period_us;
    return FJA_HAL_CIA402_FRAME_SYNC;
}

static void on_hb(fja_hal_cia402_t *d, const fja_co_frame_t *f)
{
    const uint32_t ev = fja_co_hb_consumer_on_frame(&d->hb, f);
    if ((ev & FJA_CO_HB_EV_BOOTUP) == 0u) {
        return;
    }
    if (d->phase == FJA_HAL_CIA402_STARTING && d->op < d->n_ops &&
        d->ops[d->op].kind == OP_RESET_COMM) {
        d->op++;
        begin_op(d);
    } else if (d->phase == FJA_HAL_CIA402_RUNNING) {
        latch(d, (fja_hal_cia402_fault_t){.cause = FJA_HAL_CIA402_FAULT_REBOOT});
    }
}

int fja_hal_cia402_on_frame(fja_hal_cia402_t *d, const fja_hal_can_frame_t *frame)
{
    if (d == NULL || frame == NULL || frame->extended || frame->rtr || frame->dlc > 8u) {
        return FJA_HAL_CIA402_FRAME_OTHER;
    }
    fja_co_frame_t f = {.id = frame->id, .rtr = false, .dlc = frame->dlc};
    memcpy(f.data, frame->data, sizeof f.data);
    const uint32_t n = d->cfg.node_id;
    if (f.id == FJA_CO_SYNC_ID) {
        return on_sync(d, &f);
    }
    if (f.id == FJA_CO_SDO_RX_BASE + n) {
        if (d->phase == FJA_HAL_CIA402_STARTING && fja_co_sdo_status(&d->sdo) == FJA_CO_SDO_BUSY) {
            fja_co_frame_t tx;
            if (fja_co_sdo_on_frame(&d->sdo, &f, &tx)) {
                (void)send(d, &tx);
            }
            if (fja_co_sdo_status(&d->sdo) != FJA_CO_SDO_BUSY) {
                sdo_done(d);
            }
        }
        return FJA_HAL_CIA402_FRAME_TAKEN;
    }
    if (f.id == FJA_CO_NMT_EC_BASE + n) {
        on_hb(d, &f);
        return FJA_HAL_CIA402_FRAME_TAKEN;
    }
    if (f.id == FJA_CO_EMCY_BASE + n) {
        fja_co_emcy_t e;
        if (fja_co_emcy_decode(&f, (uint8_t)n, &e) == FJA_OK && !fja_co_emcy_is_reset(&e)) {
            d->emcys++;
            latch(d, (fja_hal_cia402_fault_t){.cause = FJA_HAL_CIA402_FAULT_EMCY,
                                              .emcy_code = e.code,
                                              .emcy_register = e.error_register});
        }
        return FJA_HAL_CIA402_FRAME_TAKEN;
    }
    if (f.id == 0x280u + n) {
        /* TPDO2, the statusword: event-driven, taken at any time while running */
        if (d->phase != FJA_HAL_CIA402_RUNNING) {
            d->tpdo_late++;
        } else if (f.dlc != FJA_HAL_CIA402_TPDO2_DLC) {
            d->tpdo_bad++;
            d->bad_tpdo = d->bad_tpdo || d->cycle_open; /* this cycle's reading, if one is open */
            d->have_sw = false;                         /* unknown until a good one */
            d->sw_bad_dlc = (uint8_t)(f.dlc + 1u);
        } else {
            d->statusword = fja_co_get_u16(f.data);
            d->have_sw = true;
            d->sw_bad_dlc = 0u;
            d->sw_ms = 0u;
        }
        return FJA_HAL_CIA402_FRAME_TAKEN;
    }
    if (f.id == 0x180u + n) {
        if (d->phase != FJA_HAL_CIA402_RUNNING || !d->cycle_open) {
            d->tpdo_late++; /* outside a cycle: not this tick's sample */
        } else if (f.dlc != FJA_HAL_CIA402_TPDO1_DLC) {
            d->bad_tpdo = true;
            d->tpdo1_bad_dlc = (uint8_t)(f.dlc + 1u);
            d->tpdo_bad++;
        } else {
            d->motor_count = signed_count(fja_co_get_u32(f.data), d->cfg.motor_sign);
            d->joint_count = signed_count(fja_co_get_u32(&f.data[4]), d->cfg.joint_sign);
            d->got_tpdo1 = true;
        }
        return FJA_HAL_CIA402_FRAME_TAKEN;
    }
    return FJA_HAL_CIA402_FRAME_OTHER;
}

fja_hal_cia402_phase_t fja_hal_cia402_step(fja_hal_cia402_t *d, uint32_t elapsed_ms)
{
    if (d == NULL) {
        return FJA_HAL_CIA402_FAILED;
    }
    if (d->phase == FJA_HAL_CIA402_STARTING && d->op < d->n_ops) {
        const fja_hal_cia402_op_t *op = &d->ops[d->op];
        if (op->kind == OP_RESET_COMM) {
            d->op_ms += elapsed_ms;
            if (d->op_ms >= d->cfg.boot_timeout_ms) {
                fail(d, FJA_HAL_CIA402_ERR_BOOT_TIMEOUT, 0u, 0u, FJA_OK);
            }
        } else if (op->kind == OP_CHECK || op->kind == OP_WRITE) {
            fja_co_frame_t tx;
            if (fja_co_sdo_step(&d->sdo, elapsed_ms, &tx)) {
                (void)send(d, &tx);
                sdo_done(d);
            }
        }
    } else if (d->phase == FJA_HAL_CIA402_RUNNING) {
        d->run_ms = d->run_ms > UINT32_MAX - elapsed_ms ? UINT32_MAX : d->run_ms + elapsed_ms;
        const uint32_t ev = fja_co_hb_consumer_step(&d->hb, elapsed_ms);
        const bool never =
            !d->hb.monitoring && !d->hb.lost && d->run_ms > d->cfg.heartbeat_consumer_ms;
        if ((ev & FJA_CO_HB_EV_TIMEOUT) != 0u || d->hb.lost || never) {
            latch(d, (fja_hal_cia402_fault_t){.cause = FJA_HAL_CIA402_FAULT_HEARTBEAT_LOST});
        }
        d->sw_ms = d->sw_ms > UINT32_MAX - elapsed_ms ? UINT32_MAX : d->sw_ms + elapsed_ms;
        if (d->sw_ms > 2u * (uint32_t)d->cfg.status_event_ms) {
            d->have_sw = false;
            latch(d, (fja_hal_cia402_fault_t){.cause = FJA_HAL_CIA402_FAULT_STATUS_LOST});
        }
        if (d->cfg.sync_consumer &&
            ((fja_co_sync_consumer_step(&d->sync_rx, elapsed_ms) & FJA_CO_SYNC_EV_TIMEOUT) != 0u ||
             d->sync_rx.lost)) {
            latch(d, (fja_hal_cia402_fault_t){.cause = FJA_HAL_CIA402_FAULT_SYNC_LOST});
        }
        if (d->hb.monitoring && d->hb.state == FJA_CO_NMT_OPERATIONAL) {
            d->nmt_ok = true;
        }
        /* Heartbeats of the start-up said pre-operational: a state other than
         * operational is a fault once operational was seen, or when it is not
         * seen within the consumer time of NMT start. */
        const bool late = !d->nmt_ok && d->run_ms > d->cfg.heartbeat_consumer_ms;
        if (d->hb.monitoring && d->hb.state != FJA_CO_NMT_OPERATIONAL && (d->nmt_ok || late)) {
            latch(d, (fja_hal_cia402_fault_t){.cause = FJA_HAL_CIA402_FAULT_NMT_STATE,
                                              .nmt = d->hb.state});
        }
    }
    return d->phase;
}

int fja_hal_cia402_sync(fja_hal_cia402_t *d, uint64_t now_us)
{
    if (d == NULL) {
        return FJA_ERR_HAL_ARG;
    }
    if (d->phase != FJA_HAL_CIA402_RUNNING || d->cfg.sync_consumer) {
        return FJA_ERR_STATE;
    }
    fja_co_frame_t f;
    fja_co_frame_clear(&f, FJA_CO_SYNC_ID, 0u);
    d->cycle_open = true;
    d->got_tpdo1 = false;
    d->bad_tpdo = false;
    d->tpdo1_bad_dlc = 0u;
    d->sync_us = now_us;
    const int rc = send(d, &f);
    if (rc == FJA_OK) {
        d->syncs++;
    }
    return rc;
}

static fja_hal_sense_fault_t pdo_fault(uint32_t pdo, uint32_t what, uint32_t dlc)
{
    return (fja_hal_sense_fault_t){.cause = (uint8_t)FJA_FAULT_DRIVE_PDO,
                                   .value = fja_fault_pdo_value(pdo, what, dlc)};
}

/* What is wrong with the cycle's reading, or cause 0: TPDO1 of this SYNC
 * with its length, no TPDO of a wrong length, a statusword known and, once
 * the drive got there, operation enabled.  The wrong length first (it
 * names the cause of a missing one), TPDO1 before TPDO2. */
static fja_hal_sense_fault_t cycle_fault(const fja_hal_cia402_t *d)
{
    if (!d->cycle_open) {
        return pdo_fault(1u, FJA_FAULT_PDO_MISSING, 0u); /* no SYNC since the last reading */
    }
    if (d->tpdo1_bad_dlc != 0u) {
        return pdo_fault(1u, FJA_FAULT_PDO_LENGTH, d->tpdo1_bad_dlc - 1u);
    }
    if (d->sw_bad_dlc != 0u) {
        return pdo_fault(2u, FJA_FAULT_PDO_LENGTH, d->sw_bad_dlc - 1u);
    }
    if (!d->got_tpdo1) {
        return pdo_fault(1u, FJA_FAULT_PDO_MISSING, 0u);
    }
    if (!d->have_sw) {
        return pdo_fault(2u, FJA_FAULT_PDO_MISSING, 0u);
    }
    if (d->reached_enabled && fja_co_402_decode(d->statusword) != FJA_CO_402_OPERATION_ENABLED) {
        return (fja_hal_sense_fault_t){.cause = (uint8_t)FJA_FAULT_DRIVE_STATE,
                                       .value = (float)d->statusword};
    }
    return (fja_hal_sense_fault_t){.cause = 0u};
}

/* Take the cycle's reading: whether it is valid; what is wrong with it in
 * d->reading_fault. */
static bool take_cycle(fja_hal_cia402_t *d)
{
    d->reading_fault = cycle_fault(d);
    d->cycle_open = false;
    return d->reading_fault.cause == 0u;
}

int fja_hal_cia402_send_rpdo(fja_hal_cia402_t *d)
{
    if (d == NULL) {
        return FJA_ERR_HAL_ARG;
    }
    if (d->phase != FJA_HAL_CIA402_RUNNING) {
        return FJA_ERR_STATE;
    }
    if (d->cycle_open) {
        (void)take_cycle(d); /* nobody read this cycle: its statusword still steps */
    }
    const bool faulted = d->fault.cause != FJA_HAL_CIA402_FAULT_NONE;
    const fja_co_402_goal_t goal = (faulted || d->fault_output || !d->allow_enable)
                                       ? FJA_CO_402_GOAL_DISABLE
                                       : FJA_CO_402_GOAL_ENABLE;
    (void)fja_co_402_set_goal(&d->sm, goal); /* ENABLE refused while the master holds a fault */
    if (goal != FJA_CO_402_GOAL_ENABLE) {
        d->reached_enabled = false;
    }
    bool enabled = false;
    if (d->have_sw) {
        /* the last statusword: TPDO2 comes only when it changes */
        fja_co_402_out_t o;
        const uint32_t ms = d->cfg.sync_period_us / 1000u;
        fja_co_402_step(&d->sm, d->statusword, ms == 0u ? 1u : ms, &o);
        d->controlword = o.controlword;
        enabled = o.enabled;
        if (o.enabled) {
            d->reached_enabled = true;
        }
        if (o.fault_event) {
            latch(d, (fja_hal_cia402_fault_t){.cause = FJA_HAL_CIA402_FAULT_DRIVE_STATE,
                                              .sm_fault = o.fault,
                                              .statusword = d->statusword});
            d->reached_enabled = false;
        }
    }
    int16_t permille = 0;
    if (enabled && goal == FJA_CO_402_GOAL_ENABLE && d->fault.cause == FJA_HAL_CIA402_FAULT_NONE) {
        /* current_a is finite (set_current refuses the rest); a refusal sends 0 */
        (void)fja_quant_step(&d->quant, fja_hal_cia402_current_to_permille(&d->cfg, d->current_a),
                             &permille);
    } else {
        fja_quant_reset(&d->quant);
    }
    d->last_permille = permille;
    fja_co_frame_t f;
    fja_co_frame_clear(&f, 0x200u + d->cfg.node_id, FJA_HAL_CIA402_RPDO1_DLC);
    fja_co_put_u16(f.data, d->controlword);
    fja_co_put_u16(&f.data[2], (uint16_t)permille);
    const int rc = send(d, &f);
    if (rc == FJA_OK) {
        d->rpdos++;
    }
    return rc;
}

void fja_hal_cia402_allow_enable(fja_hal_cia402_t *d, bool allow)
{
    if (d != NULL) {
        d->allow_enable = allow;
    }
}

int fja_hal_cia402_clear_fault(fja_hal_cia402_t *d)
{
    if (d == NULL) {
        return FJA_ERR_HAL_ARG;
    }
    d->fault = (fja_hal_cia402_fault_t){.cause = FJA_HAL_CIA402_FAULT_NONE};
    (void)fja_co_402_clear_fault(&d->sm);
    return FJA_OK;
}

fja_hal_cia402_phase_t fja_hal_cia402_phase(const fja_hal_cia402_t *d)
{
    return d == NULL ? FJA_HAL_CIA402_FAILED : d->phase;
}

fja_hal_cia402_error_t fja_hal_cia402_error(const fja_hal_cia402_t *d)
{
    if (d == NULL) {
        return (fja_hal_cia402_error_t){.err = FJA_HAL_CIA402_ERR_NONE};
    }
    return d->error;
}

fja_hal_cia402_fault_t fja_hal_cia402_fault(const fja_hal_cia402_t *d)
{
    if (d == NULL) {
        return (fja_hal_cia402_fault_t){.cause = FJA_HAL_CIA402_FAULT_NONE};
    }
    return d->fault;
}

const char *fja_hal_cia402_error_name(fja_hal_cia402_err_t err)
{
    switch (err) {
    case FJA_HAL_CIA402_ERR_NONE:
        return "none";
    case FJA_HAL_CIA402_ERR_BOOT_TIMEOUT:
        return "no boot-up after reset communication";
    case FJA_HAL_CIA402_ERR_IDENTITY:
        return "identity 0x1018 differs from the configuration";
    case FJA_HAL_CIA402_ERR_SDO:
        return "SDO transfer failed";
    case FJA_HAL_CIA402_ERR_MODE:
        return "0x6061 does not show cyclic synchronous torque";
    case FJA_HAL_CIA402_ERR_SEND:
        return "the CAN port refused a frame";
    case FJA_HAL_CIA402_ERR_RATED_TORQUE:
        return "rated torque 0x6076 differs from the configuration";
    default:
        return "invalid";
    }
}

const char *fja_hal_cia402_fault_name(fja_hal_cia402_fault_cause_t cause)
{
    switch (cause) {
    case FJA_HAL_CIA402_FAULT_NONE:
        return "none";
    case FJA_HAL_CIA402_FAULT_EMCY:
        return "drive emergency";
    case FJA_HAL_CIA402_FAULT_HEARTBEAT_LOST:
        return "drive heartbeat lost";
    case FJA_HAL_CIA402_FAULT_NMT_STATE:
        return "drive not operational";
    case FJA_HAL_CIA402_FAULT_REBOOT:
        return "drive restarted";
    case FJA_HAL_CIA402_FAULT_DRIVE_STATE:
        return "drive state machine fault";
    case FJA_HAL_CIA402_FAULT_STATUS_LOST:
        return "drive statusword lost";
    case FJA_HAL_CIA402_FAULT_SYNC_LOST:
        return "SYNC lost";
    default:
        return "invalid";
    }
}

uint32_t fja_hal_cia402_delay_ticks(void)
{
    return 1u;
}

void fja_hal_cia402_sample_ages(uint16_t *motor_us, uint16_t *joint_us)
{
    /* 0x6064 and 0x60E4:1 of one synchronous TPDO1: sampled at its SYNC */
    *motor_us = 0u;
    *joint_us = 0u;
}

/* counts * 2 pi / per_rev.  Where per_rev is a whole number (integer gear
 * ratios), whole turns are split off in integers so that a large count keeps
 * its fraction (a float holds 24 bits); else in float. */
static float counts_to_rad(int32_t counts, float per_rev)
{
    const int64_t per_rev_i = (int64_t)(per_rev + 0.5f);
    const float off = per_rev - (float)per_rev_i;
    if (per_rev_i > 0 && off > -1.0e-3f && off < 1.0e-3f) {
        const int64_t turns = (int64_t)counts / per_rev_i;
        const int64_t rest = (int64_t)counts - turns * per_rev_i;
        return (float)turns * FJA_TWO_PI_F + (float)rest * (FJA_TWO_PI_F / per_rev);
    }
    return (float)counts * (FJA_TWO_PI_F / per_rev);
}

float fja_hal_cia402_motor_rad(const fja_hal_cia402_cfg_t *cfg, int32_t counts)
{
    return counts_to_rad(counts, (float)cfg->motor_cpr * cfg->gear_ratio);
}

float fja_hal_cia402_joint_rad(const fja_hal_cia402_cfg_t *cfg, int32_t counts)
{
    return counts_to_rad(counts, (float)cfg->joint_cpr);
}

float fja_hal_cia402_current_to_permille(const fja_hal_cia402_cfg_t *cfg, float current_a)
{
    return current_a * cfg->torque_constant_nm_per_a * 1.0e6f / (float)cfg->rated_torque_mnm;
}

static int read_encoders(void *ctx, fja_hal_encoder_t *motor, fja_hal_encoder_t *joint)
{
    fja_hal_cia402_t *d = ctx;
    d->reading_fault = (fja_hal_sense_fault_t){.cause = 0u}; /* not RUNNING: no PDOs to judge */
    const bool valid = d->phase == FJA_HAL_CIA402_RUNNING && take_cycle(d);
    if (valid) {
        d->seq++;
    } else {
        d->cycles_invalid++;
    }
    *motor = (fja_hal_encoder_t){
        .raw = (uint32_t)d->motor_count, .seq = d->seq, .valid = valid, .latch_us = d->sync_us};
    /* the joint as a single-turn absolute encoder: the count modulo its
     * increments per revolution, in [0, joint_cpr) */
    const int64_t cpr = (int64_t)d->cfg.joint_cpr;
    const int64_t jr = (((int64_t)d->joint_count % cpr) + cpr) % cpr;
    *joint = (fja_hal_encoder_t){
        .raw = (uint32_t)jr, .seq = d->seq, .valid = valid, .latch_us = d->sync_us};
    return FJA_OK;
}

static int set_current(void *ctx, float current_a)
{
    fja_hal_cia402_t *d = ctx;
    /* Zero is what a faulted part sends anyway: only a current is refused. */
    const bool cannot =
        d->phase != FJA_HAL_CIA402_RUNNING || d->fault.cause != FJA_HAL_CIA402_FAULT_NONE;
    return fja_hal_link_current(&d->current_a, current_a, cannot && current_a != 0.0f);
}

fja_hal_sense_fault_t fja_hal_cia402_fault_as_cause(const fja_hal_cia402_fault_t *f)
{
    fja_hal_sense_fault_t s = {.cause = 0u};
    if (f == NULL) {
        return s;
    }
    switch (f->cause) {
    case FJA_HAL_CIA402_FAULT_EMCY:
        s.cause = (uint8_t)FJA_FAULT_DRIVE_EMCY;
        s.value = fja_fault_emcy_value(f->emcy_code, f->emcy_register);
        break;
    case FJA_HAL_CIA402_FAULT_HEARTBEAT_LOST:
        s.cause = (uint8_t)FJA_FAULT_DRIVE_HEARTBEAT;
        s.value = -1.0f; /* none within the consumer time */
        break;
    case FJA_HAL_CIA402_FAULT_NMT_STATE:
        s.cause = (uint8_t)FJA_FAULT_DRIVE_HEARTBEAT;
        s.value = (float)f->nmt;
        break;
    case FJA_HAL_CIA402_FAULT_REBOOT:
        s.cause = (uint8_t)FJA_FAULT_DRIVE_HEARTBEAT;
        s.value = 0.0f; /* the boot-up frame's state */
        break;
    case FJA_HAL_CIA402_FAULT_DRIVE_STATE:
        s.cause = (uint8_t)FJA_FAULT_DRIVE_STATE;
        s.value = (float)f->statusword;
        break;
    case FJA_HAL_CIA402_FAULT_STATUS_LOST:
        s = pdo_fault(2u, FJA_FAULT_PDO_MISSING, 0u);
        break;
    case FJA_HAL_CIA402_FAULT_SYNC_LOST:
        s.cause = (uint8_t)FJA_FAULT_SYNC_LOST;
        s.value = (float)FJA_HAL_CIA402_SYNC_LOST_PERIODS;
        break;
    case FJA_HAL_CIA402_FAULT_NONE:
    default:
        break;
    }
    return s;
}

/* The latched fault first (it stands until cleared), else this tick's reading's. */
static bool sense_fault(void *ctx, fja_hal_sense_fault_t *fault)
{
    const fja_hal_cia402_t *d = ctx;
    if (d->fault.cause != FJA_HAL_CIA402_FAULT_NONE) {
        *fault = fja_hal_cia402_fault_as_cause(&d->fault);
        return true;
    }
    if (d->reading_fault.cause != 0u) {
        *fault = d->reading_fault;
        return true;
    }
    return false;
}

static void set_fault_output(void *ctx, bool active)
{
    fja_hal_cia402_t *d = ctx;
    d->fault_output = active;
}

/* Not measured but fixed by the protocol: a synchronous RPDO takes effect
 * at the SYNC after the one whose TPDOs it answers. */
static bool sense_delay(void *ctx, uint8_t *ticks)
{
    (void)ctx;
    *ticks = (uint8_t)fja_hal_cia402_delay_ticks();
    return true;
}

static const fja_hal_sense_api_t k_cia402_sense = {
    .read_encoders = read_encoders,
    .set_current = set_current,
    .set_fault_output = set_fault_output,
    .fault = sense_fault,
    .delay = sense_delay,
};

fja_hal_sense_t fja_hal_cia402_sense(fja_hal_cia402_t *d)
{
    return (fja_hal_sense_t){.api = &k_cia402_sense, .ctx = d};
}
