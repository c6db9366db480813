// SPDX-License-Identifier: Apache-2.0
/*
 * vd402.c - NMT slave, heartbeat and EMCY producers, PDOs, the CiA 402
 * device state machine and CST of the virtual drive (vd402.h).
 */
#include "vd402.h"

#include "fja_co_402.h"
#include "fja_err.h"
#include "fja_co_emcy.h"
#include "fja_co_nmt.h"
#include "fja_co_sdo.h"
#include "vd402_od.h"

#define PDO_INVALID        0x80000000u
#define EMCY_COMMUNICATION 0x8100u /* communication, generic: NMT left operational */
#define EMCY_PDO_LENGTH    0x8210u /* PDO not processed due to length error */

static void send_events(vd402_t *d, vd402_out_t *out);

void vd402_cfg_default(vd402_cfg_t *cfg, uint8_t node_id)
{
    *cfg = (vd402_cfg_t){
        .node_id = node_id,
        .vendor_id = 0x00000000u, /* no CiA vendor id: a virtual device */
        .product_code = 0x00000402u,
        .revision = 0x00010000u,
        .serial = 0x00000001u,
        .device_name = "fja virtual CiA 402 drive",
        .rated_torque_mnm = 181u, /* 3 A x 0.0603 N m/A, the plant's motor */
        .rated_current_ma = 3000u,
        .max_torque_permille = 3000u,
        .max_current_permille = 2000u, /* 6 A, the plant's power stage */
        .overcurrent_ms = 500u,
    };
}

void vd402__emit(vd402_out_t *out, const fja_co_frame_t *f)
{
    if (out->n < VD402_MAX_OUT) {
        out->frame[out->n++] = *f;
    } else {
        out->dropped++;
    }
}

static void out_clear(vd402_out_t *out)
{
    out->n = 0u;
    out->dropped = 0u;
}

uint16_t vd402_statusword(vd402_state_t s, bool limit_active, bool follows)
{
    static const uint16_t k_sw[] = {
        [VD402_NOT_READY] = 0x0000u,
        [VD402_SWITCH_ON_DISABLED] = 0x0040u,
        [VD402_READY_TO_SWITCH_ON] = 0x0031u,
        [VD402_SWITCHED_ON] = 0x0033u,
        [VD402_OPERATION_ENABLED] = 0x0037u,
        [VD402_QUICK_STOP_ACTIVE] = 0x0017u,
        [VD402_FAULT_REACTION_ACTIVE] = 0x001Fu,
        [VD402_FAULT] = 0x0008u,
    };
    uint16_t sw = (unsigned)s <= (unsigned)VD402_FAULT ? k_sw[s] : 0u;
    sw |= 0x0200u; /* remote: the controlword is obeyed */
    if (limit_active) {
        sw |= 0x0800u;
    }
    if (follows) {
        sw |= 0x1000u;
    }
    return sw;
}

const char *vd402_state_name(vd402_state_t s)
{
    static const char *const k_names[] = {
        "not ready to switch on", "switch on disabled", "ready to switch on",    "switched on",
        "operation enabled",      "quick stop active",  "fault reaction active", "fault"};
    return (unsigned)s <= (unsigned)VD402_FAULT ? k_names[s] : "invalid";
}

static void refresh_statusword(vd402_t *d)
{
    const bool follows = d->state == VD402_OPERATION_ENABLED && d->mode == VD402_MODE_CST;
    d->statusword = vd402_statusword(d->state, d->limit_active, follows);
}

static void emcy(vd402_t *d, uint16_t code, uint8_t reg, vd402_out_t *out)
{
    if ((d->nmt != VD402_NMT_PREOPERATIONAL && d->nmt != VD402_NMT_OPERATIONAL) ||
        (d->emcy_cob_id & PDO_INVALID) != 0u) {
        return;
    }
    fja_co_frame_t f;
    fja_co_frame_clear(&f, d->emcy_cob_id & 0x7FFu, 8u);
    fja_co_put_u16(f.data, code);
    f.data[2] = reg;
    vd402__emit(out, &f);
}

static void set_torque_zero(vd402_t *d)
{
    d->applied_x1000 = 0;
    d->torque_actual = 0;
    d->at_limit_ms = 0u;
    d->limit_active = false;
}

static void fault(vd402_t *d, uint16_t code, uint8_t reg, vd402_out_t *out)
{
    if (d->state == VD402_FAULT_REACTION_ACTIVE || d->state == VD402_FAULT) {
        return;
    }
    d->state = VD402_FAULT_REACTION_ACTIVE; /* transition 13 */
    set_torque_zero(d);
    d->error_code = code;
    d->error_register = (uint8_t)(d->error_register | reg | FJA_CO_ERRREG_GENERIC);
    refresh_statusword(d);
    emcy(d, code, d->error_register, out);
}

void vd402__inject(vd402_t *d, vd402_out_t *out)
{
    if (d->inject_fault != 0u) {
        fault(d, d->inject_fault, FJA_CO_ERRREG_MANUFACTURER, out);
    }
    d->inject_fault = 0u;
}

static bool qs_ends_disabled(const vd402_t *d)
{
    return d->quick_stop_option >= 0 && d->quick_stop_option <= 4;
}

/* The controlword decides the next state (CiA 402 device commands). */
void vd402__controlword(vd402_t *d, vd402_out_t *out)
{
    const uint16_t cw = d->controlword;
    const bool reset_bit = (cw & FJA_CO_402_CW_FAULT_RESET) != 0u;
    const bool rising = reset_bit && d->cw_edge_armed;
    d->cw_edge_armed = !reset_bit;
    const bool shutdown = (cw & 0x87u) == FJA_CO_402_CW_SHUTDOWN;
    const bool switch_on = (cw & 0x8Fu) == FJA_CO_402_CW_SWITCH_ON;
    const bool enable = (cw & 0x8Fu) == FJA_CO_402_CW_ENABLE_OPERATION;
    const bool disable_voltage = (cw & 0x82u) == FJA_CO_402_CW_DISABLE_VOLTAGE;
    const bool quick_stop = (cw & 0x86u) == FJA_CO_402_CW_QUICK_STOP;
    vd402_state_t s = d->state;
    if (s == VD402_FAULT) {
        if (rising) { /* transition 15 */
            s = VD402_SWITCH_ON_DISABLED;
            d->error_code = 0u;
            d->error_register = 0u;
            d->state = s;
            emcy(d, FJA_CO_EMCY_RESET, 0u, out);
        }
    } else if (reset_bit || s == VD402_NOT_READY || s == VD402_FAULT_REACTION_ACTIVE) {
        /* bit 7 set: a fault reset command, nothing else */
    } else if (s == VD402_SWITCH_ON_DISABLED) {
        if (shutdown) {
            s = VD402_READY_TO_SWITCH_ON; /* 2 */
        }
    } else if (s == VD402_READY_TO_SWITCH_ON) {
        if (switch_on) {
            s = VD402_SWITCHED_ON; /* 3 */
        } else if (enable) {
            s = VD402_OPERATION_ENABLED; /* 3 then 4 */
        } else if (disable_voltage || quick_stop) {
            s = VD402_SWITCH_ON_DISABLED; /* 7 */
        }
    } else if (s == VD402_SWITCHED_ON) {
        if (enable) {
            s = VD402_OPERATION_ENABLED; /* 4 */
        } else if (shutdown) {
            s = VD402_READY_TO_SWITCH_ON; /* 6 */
        } else if (disable_voltage || quick_stop) {
            s = VD402_SWITCH_ON_DISABLED; /* 10 */
        }
    } else if (s == VD402_OPERATION_ENABLED) {
        if (switch_on) {
            s = VD402_SWITCHED_ON; /* 5 */
        } else if (shutdown) {
            s = VD402_READY_TO_SWITCH_ON; /* 8 */
        } else if (disable_voltage) {
            s = VD402_SWITCH_ON_DISABLED; /* 9 */
        } else if (quick_stop) {
            s = d->quick_stop_option == 0 ? VD402_SWITCH_ON_DISABLED : VD402_QUICK_STOP_ACTIVE;
        }
    } else if (s == VD402_QUICK_STOP_ACTIVE) {
        if (disable_voltage) {
            s = VD402_SWITCH_ON_DISABLED; /* 12 */
        } else if (enable && !qs_ends_disabled(d)) {
            s = VD402_OPERATION_ENABLED; /* 16 */
        }
    }
    if (s != d->state) {
        const bool ramping = s == VD402_QUICK_STOP_ACTIVE;
        d->state = s;
        if (!ramping && s != VD402_OPERATION_ENABLED) {
            set_torque_zero(d);
        }
    }
    refresh_statusword(d);
}

void vd402__heartbeat(vd402_t *d)
{
    const fja_co_hb_producer_cfg_t hc = {.node_id = d->cfg.node_id, .period_ms = d->heartbeat_ms};
    (void)fja_co_hb_producer_init(&d->hb, &hc);
    if (d->nmt != VD402_NMT_INIT) {
        (void)fja_co_hb_producer_set_state(&d->hb, (fja_co_nmt_state_t)d->nmt);
    }
}

static void set_nmt(vd402_t *d, vd402_nmt_t s)
{
    d->nmt = s;
    (void)fja_co_hb_producer_set_state(&d->hb, (fja_co_nmt_state_t)s);
    if (s != VD402_NMT_OPERATIONAL) {
        d->rpdo_pending = false;
    }
    for (uint32_t i = 0; i < VD402_N_TPDO; ++i) {
        d->tpdo[i].sent = false; /* an event-driven TPDO goes out on entering operational */
    }
}

int vd402_init(vd402_t *d, const vd402_cfg_t *cfg)
{
    if (d == NULL || cfg == NULL) {
        return FJA_ERR_NULL;
    }
    uint32_t name_len = 0u;
    while (cfg->device_name != NULL && name_len <= VD402_STRING_MAX &&
           cfg->device_name[name_len] != '\0') {
        ++name_len;
    }
    if (cfg->node_id == 0u || cfg->node_id > FJA_CO_NODE_ID_MAX || name_len == 0u ||
        name_len > VD402_STRING_MAX || cfg->rated_torque_mnm == 0u || cfg->rated_current_ma == 0u ||
        cfg->overcurrent_ms == 0u) {
        return FJA_ERR_RANGE;
    }
    *d = (vd402_t){
        .cfg = *cfg, .nmt = VD402_NMT_INIT, .state = VD402_NOT_READY, .cw_edge_armed = true};
    vd402_od_defaults(d, true);
    vd402__heartbeat(d);
    refresh_statusword(d);
    return 0;
}

void vd402_boot(vd402_t *d, vd402_out_t *out)
{
    out_clear(out);
    if (d->state == VD402_NOT_READY) {
        d->state = VD402_SWITCH_ON_DISABLED; /* transition 1: initialised */
        refresh_statusword(d);
    }
    d->sdo.phase = 0u;
    set_nmt(d, VD402_NMT_PREOPERATIONAL);
    d->hb.since_ms = 0u;
    fja_co_frame_t f;
    fja_co_hb_producer_bootup(&d->hb, &f);
    vd402__emit(out, &f);
}

/* Leaving operational with the power stage on is a fault (CiA 402 0x6007 = 1). */
static void leave_operational(vd402_t *d, vd402_out_t *out)
{
    if (d->nmt == VD402_NMT_OPERATIONAL &&
        (d->state == VD402_OPERATION_ENABLED || d->state == VD402_QUICK_STOP_ACTIVE)) {
        fault(d, EMCY_COMMUNICATION, FJA_CO_ERRREG_COMMUNICATION, out);
    }
}

static void nmt_command(vd402_t *d, const fja_co_frame_t *rx, vd402_out_t *out)
{
    if (rx->dlc != 2u || (rx->data[1] != 0u && rx->data[1] != d->cfg.node_id)) {
        return;
    }
    switch (rx->data[0]) {
    case FJA_CO_NMT_START:
        set_nmt(d, VD402_NMT_OPERATIONAL);
        break;
    case FJA_CO_NMT_STOP:
        leave_operational(d, out);
        set_nmt(d, VD402_NMT_STOPPED);
        break;
    case FJA_CO_NMT_PRE_OPERATIONAL:
        leave_operational(d, out);
        set_nmt(d, VD402_NMT_PREOPERATIONAL);
        break;
    case FJA_CO_NMT_RESET_NODE: {
        const vd402_cfg_t cfg = d->cfg;
        (void)vd402_init(d, &cfg);
        vd402_out_t boot;
        vd402_boot(d, &boot);
        vd402__emit(out, &boot.frame[0]);
        break;
    }
    case FJA_CO_NMT_RESET_COMM: {
        leave_operational(d, out);
        vd402_od_defaults(d, false);
        d->rpdo_pending = false;
        d->sync_count = 0u;
        vd402__heartbeat(d);
        vd402_out_t boot;
        vd402_boot(d, &boot);
        vd402__emit(out, &boot.frame[0]);
        break;
    }
    default:
        break;
    }
}

static uint32_t mapped_bytes(const vd402_pdo_t *p)
{
    uint32_t bits = 0u;
    for (uint32_t i = 0; i < p->n_map; ++i) {
        bits += p->map[i] & 0xFFu;
    }
    return bits / 8u;
}

static void apply_rpdo(vd402_t *d, vd402_out_t *out)
{
    uint32_t pos = 0u;
    for (uint32_t i = 0; i < d->rpdo.n_map; ++i) {
        const uint32_t m = d->rpdo.map[i];
        const uint32_t n = (m & 0xFFu) / 8u;
        const vd402_entry_t *e = vd402_od_find((uint16_t)(m >> 16), (uint8_t)(m >> 8), NULL);
        if (e != NULL && pos + n <= 8u) {
            /* a value the object refuses (a mode other than CST) is not applied */
            (void)vd402_od_write(d, e, &d->rpdo_buf[pos], n, true, out);
        }
        pos += n;
    }
    d->rpdo_rx++;
}

static void take_rpdo(vd402_t *d, const fja_co_frame_t *rx, vd402_out_t *out)
{
    if (rx->dlc < mapped_bytes(&d->rpdo)) {
        d->rpdo_bad++;
        emcy(d, EMCY_PDO_LENGTH, (uint8_t)(d->error_register | FJA_CO_ERRREG_COMMUNICATION), out);
        return;
    }
    for (uint32_t i = 0; i < 8u; ++i) {
        d->rpdo_buf[i] = rx->data[i];
    }
    if (d->rpdo.trans <= 240u) {
        d->rpdo_pending = true; /* synchronous: actualised at the next SYNC */
    } else {
        apply_rpdo(d, out); /* event-driven (254, 255): at once */
    }
}

uint32_t vd402_on_frame(vd402_t *d, const fja_co_frame_t *rx, vd402_out_t *out)
{
    out_clear(out);
    if (d == NULL || rx == NULL || rx->rtr || d->nmt == VD402_NMT_INIT) {
        return 0u;
    }
    if (rx->id == FJA_CO_NMT_ID) {
        nmt_command(d, rx, out);
    } else if (d->nmt == VD402_NMT_STOPPED) {
        return 0u; /* stopped: NMT (and the heartbeat) only */
    } else if (rx->id == (d->sync_cob_id & 0x7FFu)) {
        return VD402_EV_SYNC;
    } else if (rx->id == FJA_CO_SDO_TX_BASE + d->cfg.node_id) {
        vd402__sdo(d, rx, out);
    } else if (d->nmt == VD402_NMT_OPERATIONAL && (d->rpdo.cob_id & PDO_INVALID) == 0u &&
               rx->id == (d->rpdo.cob_id & 0x7FFu)) {
        take_rpdo(d, rx, out);
    }
    send_events(d, out); /* an NMT start, a controlword by SDO, a fault injected */
    return 0u;
}

/* Clip *t to +-lim; true when it was clipped. */
static bool clip(int32_t *t, int32_t lim)
{
    if (*t > lim) {
        *t = lim;
        return true;
    }
    if (*t < -lim) {
        *t = -lim;
        return true;
    }
    return false;
}

static void update_torque(vd402_t *d, uint32_t elapsed_ms, vd402_out_t *out)
{
    if (d->state == VD402_OPERATION_ENABLED && d->mode == VD402_MODE_CST) {
        int32_t t = d->target_torque;
        const bool at_max = clip(&t, (int32_t)d->max_torque);
        const bool at_current = clip(&t, (int32_t)d->max_current);
        d->applied_x1000 = t * 1000;
        d->limit_active = at_max || at_current;
        if (at_current) {
            d->at_limit_ms = d->at_limit_ms + elapsed_ms < d->at_limit_ms
                                 ? UINT32_MAX
                                 : d->at_limit_ms + elapsed_ms;
            if (d->at_limit_ms > d->cfg.overcurrent_ms) {
                fault(d, FJA_CO_EMCY_OVER_CURRENT, FJA_CO_ERRREG_CURRENT, out);
                return;
            }
        } else {
            d->at_limit_ms = 0u;
        }
    } else if (d->state == VD402_QUICK_STOP_ACTIVE) {
        /* torque_slope per mille per second x ms = thousandths of a per mille */
        const uint64_t step =
            d->torque_slope == 0u ? UINT64_MAX : (uint64_t)d->torque_slope * elapsed_ms;
        const int32_t a = d->applied_x1000;
        const uint64_t mag = (uint64_t)(a < 0 ? -(int64_t)a : (int64_t)a);
        d->applied_x1000 = mag <= step ? 0 : (a < 0 ? a + (int32_t)step : a - (int32_t)step);
        d->limit_active = false;
        if (d->applied_x1000 == 0 && qs_ends_disabled(d)) {
            d->state = VD402_SWITCH_ON_DISABLED; /* 12: stopped, per 0x605A */
        }
    } else if (d->state != VD402_OPERATION_ENABLED || d->mode != VD402_MODE_CST) {
        set_torque_zero(d);
    }
    d->torque_actual = (int16_t)(d->applied_x1000 / 1000);
    refresh_statusword(d);
}

static void compose_tpdo(const vd402_t *d, const vd402_pdo_t *p, fja_co_frame_t *f)
{
    fja_co_frame_clear(f, p->cob_id & 0x7FFu, 0u);
    uint32_t pos = 0u;
    for (uint32_t i = 0; i < p->n_map; ++i) {
        const uint32_t m = p->map[i];
        const uint32_t n = (m & 0xFFu) / 8u;
        const vd402_entry_t *e = vd402_od_find((uint16_t)(m >> 16), (uint8_t)(m >> 8), NULL);
        const uint32_t v = e != NULL ? vd402_od_get(d, e) : 0u;
        for (uint32_t b = 0; b < n && pos < 8u; ++b) {
            f->data[pos++] = (uint8_t)(v >> (8u * b));
        }
    }
    f->dlc = (uint8_t)pos;
}

static void emit_tpdo(vd402_t *d, vd402_pdo_t *p, const fja_co_frame_t *f, vd402_out_t *out)
{
    vd402__emit(out, f);
    p->sent = true;
    p->last_dlc = f->dlc;
    for (uint32_t b = 0; b < 8u; ++b) {
        p->last[b] = f->data[b];
    }
    p->timer_ms = 0u;
    d->tpdo_tx++;
}

static bool tpdo_active(const vd402_t *d, const vd402_pdo_t *p)
{
    return d->nmt == VD402_NMT_OPERATIONAL && (p->cob_id & PDO_INVALID) == 0u;
}

static bool is_event(const vd402_pdo_t *p)
{
    return p->trans == 254u || p->trans == 255u;
}

/* Every event-driven TPDO whose data differ from what it last sent. */
static void send_events(vd402_t *d, vd402_out_t *out)
{
    for (uint32_t i = 0; i < VD402_N_TPDO; ++i) {
        vd402_pdo_t *p = &d->tpdo[i];
        if (!tpdo_active(d, p) || !is_event(p)) {
            continue;
        }
        fja_co_frame_t f;
        compose_tpdo(d, p, &f);
        bool same = p->sent && f.dlc == p->last_dlc;
        for (uint32_t b = 0; same && b < f.dlc; ++b) {
            same = f.data[b] == p->last[b];
        }
        if (!same) {
            emit_tpdo(d, p, &f, out);
        }
    }
}

void vd402_sync(vd402_t *d, int32_t motor_counts, int32_t joint_counts, vd402_out_t *out)
{
    out_clear(out);
    if (d->nmt != VD402_NMT_OPERATIONAL && d->nmt != VD402_NMT_PREOPERATIONAL) {
        return;
    }
    d->sync_rx++;
    if (d->nmt == VD402_NMT_OPERATIONAL && d->rpdo_pending) {
        d->rpdo_pending = false;
        apply_rpdo(d, out);
    }
    update_torque(d, 0u, out);
    d->position = motor_counts;
    d->add_pos = joint_counts;
    if (d->nmt != VD402_NMT_OPERATIONAL) {
        return;
    }
    d->sync_count++;
    send_events(d, out); /* before the synchronous ones: the master has them at the cycle's end */
    for (uint32_t i = 0; i < VD402_N_TPDO; ++i) {
        vd402_pdo_t *p = &d->tpdo[i];
        if (tpdo_active(d, p) && p->trans >= 1u && p->trans <= 240u &&
            d->sync_count % p->trans == 0u) {
            fja_co_frame_t f;
            compose_tpdo(d, p, &f);
            emit_tpdo(d, p, &f, out);
        }
    }
}

static void step_drive(vd402_t *d, uint32_t elapsed_ms, vd402_out_t *out)
{
    if (d->nmt == VD402_NMT_INIT) {
        return;
    }
    if (d->state == VD402_FAULT_REACTION_ACTIVE) {
        d->state = VD402_FAULT; /* 14: the reaction (torque off) is done */
    }
    update_torque(d, elapsed_ms, out);
    send_events(d, out);
}

static void step_comm(vd402_t *d, uint32_t elapsed_ms, vd402_out_t *out)
{
    fja_co_frame_t f;
    if (d->nmt != VD402_NMT_INIT && fja_co_hb_producer_step(&d->hb, elapsed_ms, &f)) {
        vd402__emit(out, &f);
    }
    for (uint32_t i = 0; i < VD402_N_TPDO; ++i) {
        vd402_pdo_t *p = &d->tpdo[i];
        if (!tpdo_active(d, p) || !is_event(p) || !p->sent) {
            continue;
        }
        p->timer_ms = p->timer_ms > UINT32_MAX - elapsed_ms ? UINT32_MAX : p->timer_ms + elapsed_ms;
        if (p->event_ms != 0u && p->timer_ms >= p->event_ms) {
            compose_tpdo(d, p, &f); /* the keep-alive: the data unchanged */
            emit_tpdo(d, p, &f, out);
        }
    }
}

void vd402_step(vd402_t *d, uint32_t elapsed_ms, vd402_out_t *out)
{
    out_clear(out);
    step_drive(d, elapsed_ms, out);
    step_comm(d, elapsed_ms, out);
}

void vd402_step_drive(vd402_t *d, uint32_t elapsed_ms, vd402_out_t *out)
{
    out_clear(out);
    step_drive(d, elapsed_ms, out);
}

void vd402_step_comm(vd402_t *d, uint32_t elapsed_ms, vd402_out_t *out)
{
    out_clear(out);
    step_comm(d, elapsed_ms, out);
}

int16_t vd402_torque_permille(const vd402_t *d)
{
    return d->torque_actual;
}
