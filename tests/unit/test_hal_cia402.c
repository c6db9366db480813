// SPDX-License-Identifier: Apache-2.0
/*
 * test_hal_cia402.c - the CiA 402 sensing/actuation part (hal/cia402/)
 * against the virtual drive's core (tools/vdrive/vd402*.c), in process: the
 * test carries every frame between the two (no OS), gives the drive its
 * encoder counts at each SYNC, and reads back the torque the drive applies.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "fja_co_emcy.h"
#include "fja_err.h"
#include "fja_fault.h"
#include "fja_hal_cia402.h"
#include "vd402_test_util.h"

static vd402_test_queue_t g_q; /* frames the part sent, not yet carried */
static fja_hal_cia402_t g_p;   /* the part */
static fja_hal_cia402_cfg_t g_cfg;
static int32_t g_motor_counts, g_joint_counts; /* what the drive latches at SYNC */
static uint32_t g_drop_id; /* a drive > part identifier the bus loses (0: none) */
static uint32_t g_cut_id;  /* a drive > part identifier cut to g_cut_dlc on its way (0: none) */
static uint8_t g_cut_dlc;
static fja_hal_can_frame_t g_inject; /* a frame to the part after the SYNC's (id 0: none) */
static uint64_t g_now_us;

/* The downloads the part asked for, in order. */
typedef struct {
    uint16_t index;
    uint8_t sub;
    uint32_t value;
} req_t;
static req_t g_req[64];
static unsigned g_n_req;
/* Replace the value of a download to this object on its way (0: none). */
static uint16_t g_mangle_index;
static uint32_t g_mangle_value;

static const fja_hal_can_api_t k_port = {.send = vd402_test_q_send};

/* The drive's frames to the part. */
static void to_part(const vd402_out_t *o)
{
    for (uint8_t i = 0; i < o->n; ++i) {
        fja_hal_can_frame_t h = {.id = o->frame[i].id, .dlc = o->frame[i].dlc};
        memcpy(h.data, o->frame[i].data, 8u);
        if (g_drop_id != 0u && h.id == g_drop_id) {
            continue;
        }
        if (g_cut_id != 0u && h.id == g_cut_id) {
            h.dlc = g_cut_dlc;
        }
        (void)fja_hal_cia402_on_frame(&g_p, &h);
    }
}

/* The part's downloads logged (and one mangled) on their way to the drive. */
static void see_tx(fja_co_frame_t *f)
{
    if (f->id == SDO_REQ && (f->data[0] & 0xE0u) == 0x20u) {
        const uint16_t index = fja_co_get_u16(&f->data[1]);
        if (g_n_req < 64u) {
            g_req[g_n_req++] =
                (req_t){.index = index, .sub = f->data[3], .value = fja_co_get_u32(&f->data[4])};
        }
        if (g_mangle_index != 0u && index == g_mangle_index) {
            fja_co_put_u32(&f->data[4], g_mangle_value);
        }
    }
}

static const vd402_test_pump_t k_pump = {
    .see_tx = see_tx, .deliver = to_part, .motor = &g_motor_counts, .joint = &g_joint_counts};

static void pump_once(void)
{
    vd402_test_pump_once(&g_q, &k_pump);
}

static void pump(void)
{
    vd402_test_pump(&g_q, &k_pump);
}

/* The configuration the tests use: the virtual drive's identity, a motor of
 * 0.1 N m/A rated at 200 mN m (1 A = 500 per mille), 4096-count motor
 * encoder (reversed) behind 100:1, a 16384-count joint encoder. */
static void cfg_default(fja_hal_cia402_cfg_t *c)
{
    vd402_cfg_t dc;
    vd402_cfg_default(&dc, NODE);
    *c = (fja_hal_cia402_cfg_t){.node_id = NODE,
                                .vendor_id = dc.vendor_id,
                                .product_code = dc.product_code,
                                .revision = dc.revision,
                                .motor_cpr = 4096u,
                                .motor_sign = -1,
                                .joint_cpr = 16384u,
                                .joint_sign = 1,
                                .gear_ratio = 100.0f,
                                .rated_torque_mnm = 200u,
                                .torque_constant_nm_per_a = 0.1f,
                                .max_torque_permille = 3000u,
                                .sync_period_us = 1000u,
                                .heartbeat_producer_ms = 10u,
                                .heartbeat_consumer_ms = 30u,
                                .status_event_ms = 100u,
                                .sdo_timeout_ms = 50u,
                                .boot_timeout_ms = 100u,
                                .transition_timeout_ms = 50u};
}

/* A drive of rated torque 200 mN m, booted; the part initialised, not started. */
static void setup_with(const fja_hal_cia402_cfg_t *c)
{
    vd402_cfg_t dc;
    vd402_cfg_default(&dc, NODE);
    dc.rated_torque_mnm = 200u;
    drive_boot_cfg(&dc);
    g_q.n = 0u;
    g_n_req = 0u;
    g_drop_id = 0u;
    g_cut_id = 0u;
    g_inject.id = 0u;
    g_mangle_index = 0u;
    g_motor_counts = 0;
    g_joint_counts = 0;
    g_now_us = 0u;
    g_cfg = *c;
    assert_int_equal(
        fja_hal_cia402_init(&g_p, &g_cfg, (fja_hal_can_t){.api = &k_port, .ctx = &g_q}), FJA_OK);
}

static void start_up_as(bool sync_consumer)
{
    fja_hal_cia402_cfg_t c;
    cfg_default(&c);
    c.sync_consumer = sync_consumer;
    setup_with(&c);
    assert_int_equal(fja_hal_cia402_start(&g_p), FJA_OK);
    pump();
    assert_int_equal(fja_hal_cia402_phase(&g_p), FJA_HAL_CIA402_RUNNING);
}

static void start_up(void)
{
    start_up_as(false);
}

typedef struct {
    fja_hal_encoder_t motor, joint;
    int set_rc;
    bool named;                  /* the part named a fault right after the reading */
    fja_hal_sense_fault_t fault; /* which (cause 0 when none) */
} tick_t;

/* Another node's SYNC on the bus: to the part (a consumer) and the drive,
 * then the drive's TPDOs of it. */
static void bus_sync(void)
{
    const fja_hal_can_frame_t sync = {.id = 0x080u, .dlc = 0u};
    assert_int_equal(fja_hal_cia402_on_frame(&g_p, &sync), FJA_HAL_CIA402_FRAME_SYNC);
    const fja_co_frame_t f = {.id = 0x080u, .dlc = 0u};
    assert_true((vd402_on_frame(&g_d, &f, &g_out) & VD402_EV_SYNC) != 0u);
    to_part(&g_out);
    vd402_sync(&g_d, g_motor_counts, g_joint_counts, &g_out);
    to_part(&g_out);
}

/* One control tick of 1 ms as a program runs it: the drive's clock, SYNC and
 * the TPDOs (a producer sends the SYNC; a consumer gets another node's),
 * the application's reads and writes, the RPDO, the part's step. */
static tick_t tick(float current_a, bool fault_output)
{
    tick_t t;
    vd402_step(&g_d, 1u, &g_out);
    to_part(&g_out);
    g_now_us += 1000u;
    if (g_cfg.sync_consumer) {
        assert_int_equal(fja_hal_cia402_sync(&g_p, g_now_us), FJA_ERR_STATE);
        assert_int_equal(g_q.n, 0); /* a consumer sends no SYNC */
        bus_sync();
    } else {
        assert_int_equal(fja_hal_cia402_sync(&g_p, g_now_us), FJA_OK);
    }
    pump();
    if (g_inject.id != 0u) {
        (void)fja_hal_cia402_on_frame(&g_p, &g_inject);
    }
    const fja_hal_sense_t s = fja_hal_cia402_sense(&g_p);
    assert_int_equal(s.api->read_encoders(s.ctx, &t.motor, &t.joint), FJA_OK);
    t.fault = (fja_hal_sense_fault_t){.cause = 0u};
    t.named = s.api->fault(s.ctx, &t.fault);
    s.api->set_fault_output(s.ctx, fault_output);
    t.set_rc = s.api->set_current(s.ctx, current_a);
    assert_int_equal(fja_hal_cia402_send_rpdo(&g_p), FJA_OK);
    pump();
    (void)fja_hal_cia402_step(&g_p, 1u);
    return t;
}

/* The tick named cause with value. */
static void assert_named(const tick_t *t, fja_fault_t cause, float value)
{
    assert_true(t->named);
    assert_int_equal(t->fault.cause, cause);
    assert_float_equal(t->fault.value, value, 0.0f);
}

/* Ticks with the enable line inactive until the drive is operation enabled. */
static void enable(void)
{
    int n = 0;
    while (drive_state() != VD402_OPERATION_ENABLED && n < 20) {
        (void)tick(0.0f, false);
        ++n;
    }
    assert_int_equal(drive_state(), VD402_OPERATION_ENABLED);
    (void)tick(0.0f, false); /* the part sees the statusword of operation enabled */
}

/* Where the sequence of downloads (index, sub, value) begins in the log, or -1. */
static int find_seq(const req_t *want, unsigned n)
{
    for (unsigned i = 0; i + n <= g_n_req; ++i) {
        bool all = true;
        for (unsigned k = 0; k < n && all; ++k) {
            all = g_req[i + k].index == want[k].index && g_req[i + k].sub == want[k].sub &&
                  g_req[i + k].value == want[k].value;
        }
        if (all) {
            return (int)i;
        }
    }
    return -1;
}

static void test_hal_cia402_start_up_configures_and_starts_the_drive(void **state)
{
    (void)state;
    start_up();
    assert_int_equal(fja_hal_cia402_error(&g_p).err, FJA_HAL_CIA402_ERR_NONE);
    assert_int_equal(g_d.nmt, VD402_NMT_OPERATIONAL);
    assert_int_equal(g_d.mode_display, VD402_MODE_CST);
    assert_int_equal(g_d.cycle_period_us, 1000);
    assert_int_equal(g_d.heartbeat_ms, 10);
    assert_int_equal(g_d.max_torque, 3000);
    assert_int_equal(g_d.rpdo.cob_id, 0x200u + NODE);
    assert_int_equal(g_d.rpdo.trans, 1);
    assert_int_equal(g_d.rpdo.n_map, 2);
    assert_int_equal(g_d.rpdo.map[0], 0x60400010u);
    assert_int_equal(g_d.rpdo.map[1], 0x60710010u);
    assert_int_equal(g_d.tpdo[0].cob_id, 0x180u + NODE);
    assert_int_equal(g_d.tpdo[0].trans, 1);
    assert_int_equal(g_d.tpdo[0].n_map, 2);
    assert_int_equal(g_d.tpdo[0].map[0], 0x60640020u);
    assert_int_equal(g_d.tpdo[0].map[1], 0x60E40120u);
    assert_int_equal(g_d.tpdo[1].cob_id, 0x280u + NODE);
    assert_int_equal(g_d.tpdo[1].trans, 255);
    assert_int_equal(g_d.tpdo[1].event_ms, 100);
    assert_int_equal(g_d.tpdo[1].n_map, 1);
    assert_int_equal(g_d.tpdo[1].map[0], 0x60410010u);
    /* the standard mapping procedure, in this order */
    const req_t tpdo1[] = {
        {0x1800, 1, 0x80000180u + NODE}, {0x1800, 2, 1u},          {0x1A00, 0, 0u},
        {0x1A00, 1, 0x60640020u},        {0x1A00, 2, 0x60E40120u}, {0x1A00, 0, 2u},
        {0x1800, 1, 0x180u + NODE}};
    assert_true(find_seq(tpdo1, 7u) >= 0);
    const req_t tpdo2[] = {{0x1801, 1, 0x80000280u + NODE},
                           {0x1801, 2, 255u},
                           {0x1801, 5, 100u},
                           {0x1A01, 0, 0u},
                           {0x1A01, 1, 0x60410010u},
                           {0x1A01, 0, 1u},
                           {0x1801, 1, 0x280u + NODE}};
    assert_true(find_seq(tpdo2, 7u) >= 0);
    const req_t rpdo1[] = {
        {0x1400, 1, 0x80000200u + NODE}, {0x1400, 2, 1u},          {0x1600, 0, 0u},
        {0x1600, 1, 0x60400010u},        {0x1600, 2, 0x60710010u}, {0x1600, 0, 2u},
        {0x1400, 1, 0x200u + NODE}};
    assert_true(find_seq(rpdo1, 7u) >= 0);
    assert_int_equal(fja_hal_cia402_delay_ticks(), 1);
}

static void test_hal_cia402_refuses_another_identity(void **state)
{
    (void)state;
    fja_hal_cia402_cfg_t c;
    cfg_default(&c);
    c.product_code = 0x00000403u;
    setup_with(&c);
    assert_int_equal(fja_hal_cia402_start(&g_p), FJA_OK);
    pump();
    assert_int_equal(fja_hal_cia402_phase(&g_p), FJA_HAL_CIA402_FAILED);
    const fja_hal_cia402_error_t e = fja_hal_cia402_error(&g_p);
    assert_int_equal(e.err, FJA_HAL_CIA402_ERR_IDENTITY);
    assert_int_equal(e.index, 0x1018);
    assert_int_equal(e.subindex, 2);
    assert_int_equal(e.expected, 0x403u);
    assert_int_equal(e.got, 0x402u);
    assert_string_equal(fja_hal_cia402_error_name(e.err),
                        "identity 0x1018 differs from the configuration");
    /* nothing configured, nothing started */
    assert_int_equal(g_n_req, 0);
    assert_int_equal(g_d.nmt, VD402_NMT_PREOPERATIONAL);
    assert_int_equal(fja_hal_cia402_sync(&g_p, 0u), FJA_ERR_STATE);
    const fja_hal_sense_t s = fja_hal_cia402_sense(&g_p);
    assert_int_equal(s.api->set_current(s.ctx, 1.0f), FJA_ERR_HAL_IO);
}

static void test_hal_cia402_refuses_another_rated_torque(void **state)
{
    (void)state;
    fja_hal_cia402_cfg_t c;
    cfg_default(&c);
    c.rated_torque_mnm = 181u;
    setup_with(&c);
    assert_int_equal(fja_hal_cia402_start(&g_p), FJA_OK);
    pump();
    const fja_hal_cia402_error_t e = fja_hal_cia402_error(&g_p);
    assert_int_equal(e.err, FJA_HAL_CIA402_ERR_RATED_TORQUE);
    assert_int_equal(e.expected, 181u);
    assert_int_equal(e.got, 200u);
    assert_int_equal(g_d.nmt, VD402_NMT_PREOPERATIONAL);
}

static void test_hal_cia402_reports_an_sdo_abort_by_name(void **state)
{
    (void)state;
    fja_hal_cia402_cfg_t c;
    cfg_default(&c);
    setup_with(&c);
    /* the mode on its way becomes 9, which the drive lacks */
    g_mangle_index = 0x6060u;
    g_mangle_value = 9u;
    assert_int_equal(fja_hal_cia402_start(&g_p), FJA_OK);
    pump();
    assert_int_equal(fja_hal_cia402_phase(&g_p), FJA_HAL_CIA402_FAILED);
    const fja_hal_cia402_error_t e = fja_hal_cia402_error(&g_p);
    assert_int_equal(e.err, FJA_HAL_CIA402_ERR_SDO);
    assert_int_equal(e.result, FJA_ERR_CO_ABORT);
    assert_int_equal(e.index, 0x6060);
    assert_int_equal(e.abort_code, FJA_CO_SDO_ABORT_VALUE_RANGE);
    assert_string_equal(fja_co_sdo_abort_name(e.abort_code),
                        fja_co_sdo_abort_name(FJA_CO_SDO_ABORT_VALUE_RANGE));
    assert_string_not_equal(fja_co_sdo_abort_name(e.abort_code), "unknown abort code");
    assert_int_equal(g_d.nmt, VD402_NMT_PREOPERATIONAL);
}

static void test_hal_cia402_boot_up_missing_fails_in_time(void **state)
{
    (void)state;
    fja_hal_cia402_cfg_t c;
    cfg_default(&c);
    setup_with(&c);
    g_drop_id = 0x700u + NODE;
    assert_int_equal(fja_hal_cia402_start(&g_p), FJA_OK);
    pump();
    int ms = 0;
    while (fja_hal_cia402_step(&g_p, 1u) == FJA_HAL_CIA402_STARTING && ms < 1000) {
        ++ms;
    }
    assert_int_equal(fja_hal_cia402_error(&g_p).err, FJA_HAL_CIA402_ERR_BOOT_TIMEOUT);
    assert_int_equal(ms + 1, 100); /* failed on the step that reaches boot_timeout_ms */
}

static void test_hal_cia402_sdo_without_answer_times_out_by_name(void **state)
{
    (void)state;
    fja_hal_cia402_cfg_t c;
    cfg_default(&c);
    setup_with(&c);
    g_drop_id = SDO_RSP;
    assert_int_equal(fja_hal_cia402_start(&g_p), FJA_OK);
    pump();
    int ms = 0;
    while (fja_hal_cia402_step(&g_p, 1u) == FJA_HAL_CIA402_STARTING && ms < 1000) {
        pump();
        ++ms;
    }
    const fja_hal_cia402_error_t e = fja_hal_cia402_error(&g_p);
    assert_int_equal(e.err, FJA_HAL_CIA402_ERR_SDO);
    assert_int_equal(e.result, FJA_ERR_CO_TIMEOUT);
    assert_int_equal(e.abort_code, FJA_CO_SDO_ABORT_TIMEOUT);
    assert_int_equal(e.index, 0x1018);
    assert_int_equal(e.subindex, 1);
    assert_int_equal(ms + 1, 50); /* failed on the step that reaches sdo_timeout_ms */
}

static void test_hal_cia402_encoders_in_radians_with_signs_and_gear(void **state)
{
    (void)state;
    start_up();
    g_motor_counts = 102400; /* a quarter output turn of the motor, sign -1 */
    g_joint_counts = 4096;   /* a quarter turn of the joint */
    const tick_t t = tick(0.0f, true);
    assert_true(t.motor.valid);
    assert_true(t.joint.valid);
    assert_int_equal(t.motor.raw, (uint32_t)-102400);
    assert_int_equal(t.joint.raw, 4096u);
    assert_int_equal(t.motor.latch_us, g_now_us);
    assert_float_equal(fja_hal_cia402_motor_rad(&g_cfg, (int32_t)t.motor.raw), -1.5707963f, 1e-6f);
    assert_float_equal(fja_hal_cia402_joint_rad(&g_cfg, (int32_t)t.joint.raw), 1.5707963f, 1e-6f);
    /* the conversions take signed counts; 1000 output turns and a quarter */
    assert_float_equal(fja_hal_cia402_motor_rad(&g_cfg, 409600 * 1000 + 102400),
                       1000.0f * 6.2831853f + 1.5707963f, 1e-3f);
    assert_float_equal(fja_hal_cia402_motor_rad(&g_cfg, -409600 * 1000 - 102400),
                       -(1000.0f * 6.2831853f + 1.5707963f), 1e-3f);
    /* a new sample each cycle */
    const tick_t u = tick(0.0f, true);
    assert_int_equal(u.motor.seq, (uint16_t)(t.motor.seq + 1u));
    /* the joint reads as a single-turn encoder: modulo its 16384 counts */
    g_joint_counts = -1;
    assert_int_equal(tick(0.0f, true).joint.raw, 16383u);
    g_joint_counts = 16384 * 3 + 5;
    assert_int_equal(tick(0.0f, true).joint.raw, 5u);
}

static void test_hal_cia402_command_reaches_the_drive_one_sync_later(void **state)
{
    (void)state;
    start_up();
    /* enable line active: the drive stays in the hold state, no torque */
    for (int i = 0; i < 5; ++i) {
        (void)tick(0.5f, true);
    }
    assert_int_equal(drive_state(), VD402_READY_TO_SWITCH_ON);
    assert_int_equal(vd402_torque_permille(&g_d), 0);
    enable();
    tick_t t = tick(0.5f, false); /* 0.5 A x 0.1 N m/A = 50 mN m = 250 per mille */
    assert_int_equal(t.set_rc, FJA_OK);
    assert_int_equal(g_p.last_permille, 250);
    assert_int_equal(vd402_torque_permille(&g_d), 0); /* sent, not yet applied */
    t = tick(-0.2f, false);
    assert_int_equal(vd402_torque_permille(&g_d), 250); /* applied at this SYNC */
    assert_int_equal(g_p.last_permille, -100);
    t = tick(0.0f, false);
    assert_int_equal(vd402_torque_permille(&g_d), -100);
    /* the enable line disables: the drive leaves operation enabled, no fault */
    for (int i = 0; i < 4; ++i) {
        t = tick(0.5f, true);
    }
    assert_int_equal(drive_state(), VD402_READY_TO_SWITCH_ON);
    assert_int_equal(vd402_torque_permille(&g_d), 0);
    assert_int_equal(fja_hal_cia402_fault(&g_p).cause, FJA_HAL_CIA402_FAULT_NONE);
    assert_true(t.motor.valid);
    /* not allowed (the application DISABLED): held with the enable line inactive too */
    fja_hal_cia402_allow_enable(&g_p, false);
    for (int i = 0; i < 6; ++i) {
        t = tick(0.5f, false);
    }
    assert_int_equal(drive_state(), VD402_READY_TO_SWITCH_ON);
    assert_int_equal(g_p.last_permille, 0);
    fja_hal_cia402_allow_enable(&g_p, true);
    for (int i = 0; i < 6; ++i) {
        t = tick(0.5f, false);
    }
    assert_int_equal(drive_state(), VD402_OPERATION_ENABLED);
    assert_int_equal(vd402_torque_permille(&g_d), 250);
}

static void test_hal_cia402_fractional_command_is_exact_on_average_at_the_drive(void **state)
{
    (void)state;
    start_up();
    enable();
    /* 0.0007 A = 0.35 per mille: the drive must see 0s and 1s averaging 0.35 */
    long sum = 0;
    const int n = 200;
    (void)tick(0.0007f, false);
    for (int i = 0; i < n; ++i) {
        (void)tick(0.0007f, false);
        const int16_t tq = vd402_torque_permille(&g_d);
        assert_true(tq == 0 || tq == 1);
        sum += tq;
    }
    assert_true(fabs((double)sum / n - 0.35) <= 1.0 / n);
}

static void test_hal_cia402_tpdo_of_wrong_length_invalidates_the_reading(void **state)
{
    (void)state;
    start_up();
    const tick_t good = tick(0.0f, true);
    assert_true(good.motor.valid);
    assert_false(good.named); /* a good reading names nothing */
    g_cut_id = 0x180u + NODE; /* TPDO1 of 6 bytes */
    g_cut_dlc = 6u;
    const tick_t t = tick(0.0f, true);
    assert_false(t.motor.valid);
    assert_false(t.joint.valid);
    assert_int_equal(g_p.tpdo_bad, 1);
    /* named on that tick: DRIVE_PDO, DLC 6 << 8 | TPDO1 << 4 | LENGTH */
    assert_named(&t, FJA_FAULT_DRIVE_PDO, (float)(0x600 | 0x10 | FJA_FAULT_PDO_LENGTH));
    assert_int_equal(g_p.fault.cause, FJA_HAL_CIA402_FAULT_NONE); /* of the tick, not latched */
    g_cut_id = 0u;
    const tick_t u = tick(0.0f, true);
    assert_true(u.motor.valid);
    assert_false(u.named);
    assert_int_equal(u.motor.seq, (uint16_t)(t.motor.seq + 1u)); /* the bad cycle not counted */
    /* a TPDO2 of 3 bytes: this reading invalid, and the statusword unknown until a good one */
    g_inject = (fja_hal_can_frame_t){.id = 0x280u + NODE, .dlc = 3u, .data = {0x37, 0x02, 0}};
    tick_t v = tick(0.0f, true);
    assert_false(v.motor.valid);
    assert_named(&v, FJA_FAULT_DRIVE_PDO, (float)(0x300 | 0x20 | FJA_FAULT_PDO_LENGTH));
    g_inject.id = 0u;
    assert_int_equal(g_p.tpdo_bad, 2);
    v = tick(0.0f, true);
    assert_false(v.motor.valid);
    assert_named(&v, FJA_FAULT_DRIVE_PDO, (float)(0x300 | 0x20 | FJA_FAULT_PDO_LENGTH));
    g_inject = (fja_hal_can_frame_t){.id = 0x280u + NODE, .dlc = 2u, .data = {0x40, 0x02}};
    assert_true(tick(0.0f, true).motor.valid);
    g_inject.id = 0u;
    assert_false(tick(0.0f, true).named);
    /* a TPDO missing altogether: TPDO1 << 4 | MISSING */
    g_drop_id = 0x180u + NODE;
    v = tick(0.0f, true);
    assert_false(v.joint.valid);
    assert_named(&v, FJA_FAULT_DRIVE_PDO, (float)(0x10 | FJA_FAULT_PDO_MISSING));
    g_drop_id = 0u;
    /* a read without a SYNC since the last read: TPDO1 missing too */
    fja_hal_encoder_t m, j;
    const fja_hal_sense_t s = fja_hal_cia402_sense(&g_p);
    assert_int_equal(s.api->read_encoders(s.ctx, &m, &j), FJA_OK);
    assert_false(m.valid);
    fja_hal_sense_fault_t f = {.cause = 0u};
    assert_true(s.api->fault(s.ctx, &f));
    assert_int_equal(f.cause, FJA_FAULT_DRIVE_PDO);
    assert_float_equal(f.value, (float)(0x10 | FJA_FAULT_PDO_MISSING), 0.0f);
}

static void test_hal_cia402_statusword_lost_latches_a_named_fault(void **state)
{
    (void)state;
    start_up();
    enable();
    for (int i = 0; i < 150; ++i) { /* the keep-alive holds it: no fault */
        assert_true(tick(0.0f, false).motor.valid);
    }
    assert_int_equal(g_p.fault.cause, FJA_HAL_CIA402_FAULT_NONE);
    g_drop_id = 0x280u + NODE;
    const uint32_t age = g_p.sw_ms; /* since the last statusword */
    uint32_t n = 0u;
    while (g_p.fault.cause == FJA_HAL_CIA402_FAULT_NONE && n < 1000u) {
        const tick_t t = tick(0.0f, false);
        ++n;
        assert_true(t.motor.valid || g_p.fault.cause != FJA_HAL_CIA402_FAULT_NONE);
    }
    /* latched at the step where more than 2 x 100 ms have passed since the last one */
    assert_int_equal(g_p.fault.cause, FJA_HAL_CIA402_FAULT_STATUS_LOST);
    assert_int_equal(n, 201u - age);
    assert_string_equal(fja_hal_cia402_fault_name(g_p.fault.cause), "drive statusword lost");
    const tick_t t = tick(1.0f, false);
    assert_false(t.motor.valid);
    assert_int_equal(t.set_rc, FJA_ERR_HAL_IO);
    assert_int_equal(g_p.last_permille, 0);
    /* named: its process data object missing, TPDO2 << 4 | MISSING */
    assert_named(&t, FJA_FAULT_DRIVE_PDO, (float)(0x20 | FJA_FAULT_PDO_MISSING));
}

static void test_hal_cia402_emcy_over_current_latches_a_named_fault(void **state)
{
    (void)state;
    start_up();
    enable();
    /* 5 A = 2500 per mille, above the drive's current limit 0x6073 = 2000 */
    tick_t t;
    int n = 0;
    do {
        t = tick(5.0f, false);
        ++n;
    } while (fja_hal_cia402_fault(&g_p).cause == FJA_HAL_CIA402_FAULT_NONE && n < 1000);
    assert_true(n > 500 && n < 520);
    const fja_hal_cia402_fault_t f = fja_hal_cia402_fault(&g_p);
    assert_int_equal(f.cause, FJA_HAL_CIA402_FAULT_EMCY);
    assert_int_equal(f.emcy_code, FJA_CO_EMCY_OVER_CURRENT);
    assert_int_equal(f.emcy_register, FJA_CO_ERRREG_GENERIC | FJA_CO_ERRREG_CURRENT);
    assert_string_equal(fja_hal_cia402_fault_name(f.cause), "drive emergency");
    t = tick(5.0f, false);
    assert_int_equal(t.set_rc, FJA_ERR_HAL_IO); /* a current, with a fault latched */
    assert_int_equal(g_p.last_permille, 0);
    /* named as DRIVE_EMCY, value the code << 8 | the error register */
    const uint32_t want = ((uint32_t)FJA_CO_EMCY_OVER_CURRENT << 8) |
                          (uint32_t)(FJA_CO_ERRREG_GENERIC | FJA_CO_ERRREG_CURRENT);
    assert_named(&t, FJA_FAULT_DRIVE_EMCY, (float)want);
    assert_int_equal((uint32_t)t.fault.value, 0x231003u); /* exact in float32 */
    /* latched: still there many ticks later, until the explicit clear; the
     * zero that a faulted application commands is taken (no write failure) */
    for (int i = 0; i < 10; ++i) {
        t = tick(0.0f, true);
        assert_int_equal(t.set_rc, FJA_OK);
        assert_named(&t, FJA_FAULT_DRIVE_EMCY, (float)want);
    }
    assert_int_equal(fja_hal_cia402_fault(&g_p).cause, FJA_HAL_CIA402_FAULT_EMCY);
    assert_int_equal(drive_state(), VD402_FAULT);
    assert_int_equal(fja_hal_cia402_clear_fault(&g_p), FJA_OK);
    for (int i = 0; i < 6; ++i) {
        t = tick(0.0f, true);
    }
    assert_int_equal(fja_hal_cia402_fault(&g_p).cause, FJA_HAL_CIA402_FAULT_NONE);
    assert_int_equal(drive_state(), VD402_READY_TO_SWITCH_ON);
    assert_int_equal(t.set_rc, FJA_OK);
    assert_false(t.named); /* cleared, and the reading good */
}

static void test_hal_cia402_heartbeat_lost_is_a_fault(void **state)
{
    (void)state;
    start_up();
    for (int i = 0; i < 50; ++i) {
        (void)tick(0.0f, true);
    }
    assert_int_equal(fja_hal_cia402_fault(&g_p).cause, FJA_HAL_CIA402_FAULT_NONE);
    g_drop_id = 0x700u + NODE;
    int n = 0;
    while (fja_hal_cia402_fault(&g_p).cause == FJA_HAL_CIA402_FAULT_NONE && n < 100) {
        (void)tick(0.0f, true);
        ++n;
    }
    /* the last heartbeat came at most 10 ms before the loss, 30 ms of consumer time */
    assert_true(n > 20 && n <= 31);
    assert_int_equal(fja_hal_cia402_fault(&g_p).cause, FJA_HAL_CIA402_FAULT_HEARTBEAT_LOST);
    /* named DRIVE_HEARTBEAT, value -1: no heartbeat at all */
    tick_t t = tick(0.0f, true);
    assert_named(&t, FJA_FAULT_DRIVE_HEARTBEAT, -1.0f);
    /* a clear with the heartbeat still missing latches it again */
    assert_int_equal(fja_hal_cia402_clear_fault(&g_p), FJA_OK);
    t = tick(0.0f, true);
    assert_int_equal(fja_hal_cia402_fault(&g_p).cause, FJA_HAL_CIA402_FAULT_HEARTBEAT_LOST);
    t = tick(0.0f, true);
    assert_named(&t, FJA_FAULT_DRIVE_HEARTBEAT, -1.0f);
}

static void test_hal_cia402_nmt_stop_of_the_drive_is_a_fault(void **state)
{
    (void)state;
    start_up();
    for (int i = 0; i < 20; ++i) {
        (void)tick(0.0f, true);
    }
    nmt(FJA_CO_NMT_STOP, NODE);   /* another master, or the bench */
    assert_int_equal(g_out.n, 0); /* not enabled: no EMCY */
    const tick_t t = tick(0.0f, true);
    assert_false(t.motor.valid); /* stopped: no TPDOs */
    assert_named(&t, FJA_FAULT_DRIVE_PDO, (float)(0x10 | FJA_FAULT_PDO_MISSING)); /* that tick */
    int n = 0;
    while (fja_hal_cia402_fault(&g_p).cause == FJA_HAL_CIA402_FAULT_NONE && n < 20) {
        (void)tick(0.0f, true);
        ++n;
    }
    const fja_hal_cia402_fault_t f = fja_hal_cia402_fault(&g_p);
    assert_int_equal(f.cause, FJA_HAL_CIA402_FAULT_NMT_STATE);
    assert_int_equal(f.nmt, FJA_CO_NMT_STOPPED);
    assert_true(n <= 10); /* the next heartbeat */
    /* latched, named DRIVE_HEARTBEAT with the state its heartbeat reports */
    const tick_t u = tick(0.0f, true);
    assert_named(&u, FJA_FAULT_DRIVE_HEARTBEAT, (float)FJA_CO_NMT_STOPPED);
}

static void test_hal_cia402_nmt_stop_while_enabled_is_a_fault(void **state)
{
    (void)state;
    start_up();
    enable();
    (void)tick(0.1f, false);
    nmt(FJA_CO_NMT_STOP, NODE);
    to_part(&g_out); /* the drive's EMCY of leaving operational while enabled */
    const tick_t t = tick(0.1f, false);
    assert_false(t.motor.valid);
    assert_int_equal(t.set_rc, FJA_ERR_HAL_IO);
    const fja_hal_cia402_fault_t f = fja_hal_cia402_fault(&g_p);
    assert_int_equal(f.cause, FJA_HAL_CIA402_FAULT_EMCY);
    assert_int_equal(f.emcy_code & 0xFF00u, 0x8100u); /* communication */
    assert_int_equal(vd402_torque_permille(&g_d), 0);
    assert_int_equal(g_p.last_permille, 0);
}

static void test_hal_cia402_drive_entering_fault_is_a_fault(void **state)
{
    (void)state;
    start_up();
    enable();
    /* the EMCY of the fault is lost on the bus: the statusword alone must do */
    g_drop_id = 0x080u + NODE;
    offer(CO_PFRAME(SDO_REQ, 0x2B, 0x01, 0x20, 0x00, 0x00, 0x50, 0x00, 0x00)); /* 0x2001 = 0x5000 */
    to_part(&g_out);
    /* the first cycle that shows it: reading invalid, zero sent, fault latched */
    const tick_t t = tick(0.2f, false);
    assert_false(t.motor.valid); /* statusword no longer operation enabled */
    assert_int_equal(g_p.last_permille, 0);
    /* named on the tick of that reading: DRIVE_STATE, value the statusword */
    const uint16_t sw = g_p.statusword;
    assert_int_not_equal(fja_co_402_decode(sw), FJA_CO_402_OPERATION_ENABLED);
    assert_named(&t, FJA_FAULT_DRIVE_STATE, (float)sw);
    const fja_hal_cia402_fault_t f = fja_hal_cia402_fault(&g_p);
    assert_int_equal(f.cause, FJA_HAL_CIA402_FAULT_DRIVE_STATE);
    assert_true(f.sm_fault == FJA_CO_402_FAULT_DRIVE);
    assert_int_equal(f.statusword, sw);
    const tick_t u = tick(0.2f, false);
    assert_int_equal(u.set_rc, FJA_ERR_HAL_IO);
    assert_named(&u, FJA_FAULT_DRIVE_STATE, (float)sw); /* latched: the statusword that showed it */
    assert_int_equal(g_p.last_permille, 0);
    /* with the EMCY delivered, the fault is named by it */
    start_up();
    enable();
    offer(CO_PFRAME(SDO_REQ, 0x2B, 0x01, 0x20, 0x00, 0x00, 0x50, 0x00, 0x00));
    to_part(&g_out);
    (void)tick(0.2f, false);
    assert_int_equal(fja_hal_cia402_fault(&g_p).cause, FJA_HAL_CIA402_FAULT_EMCY);
    assert_int_equal(fja_hal_cia402_fault(&g_p).emcy_code, 0x5000);
    const tick_t v = tick(0.0f, false);
    assert_true(v.named);
    assert_int_equal(v.fault.cause, FJA_FAULT_DRIVE_EMCY);
    assert_int_equal((uint32_t)v.fault.value >> 8, 0x5000u);
}

static void test_hal_cia402_latched_faults_map_to_named_causes(void **state)
{
    (void)state;
    const fja_hal_cia402_fault_t reboot = {.cause = FJA_HAL_CIA402_FAULT_REBOOT};
    fja_hal_sense_fault_t s = fja_hal_cia402_fault_as_cause(&reboot);
    assert_int_equal(s.cause, FJA_FAULT_DRIVE_HEARTBEAT);
    assert_float_equal(s.value, 0.0f, 0.0f); /* the boot-up state */
    const fja_hal_cia402_fault_t pre = {.cause = FJA_HAL_CIA402_FAULT_NMT_STATE,
                                        .nmt = FJA_CO_NMT_PREOPERATIONAL};
    s = fja_hal_cia402_fault_as_cause(&pre);
    assert_int_equal(s.cause, FJA_FAULT_DRIVE_HEARTBEAT);
    assert_float_equal(s.value, 127.0f, 0.0f);
    /* the largest EMCY value stays exact */
    const fja_hal_cia402_fault_t e = {
        .cause = FJA_HAL_CIA402_FAULT_EMCY, .emcy_code = 0xFFFFu, .emcy_register = 0xFFu};
    s = fja_hal_cia402_fault_as_cause(&e);
    assert_int_equal(s.cause, FJA_FAULT_DRIVE_EMCY);
    assert_int_equal((uint32_t)s.value, 0xFFFFFFu);
    const fja_hal_cia402_fault_t none = {.cause = FJA_HAL_CIA402_FAULT_NONE};
    assert_int_equal(fja_hal_cia402_fault_as_cause(&none).cause, 0);
    assert_int_equal(fja_hal_cia402_fault_as_cause(NULL).cause, 0);
}

static void test_hal_cia402_zero_current_is_taken_while_a_current_is_refused(void **state)
{
    (void)state;
    fja_hal_cia402_cfg_t c;
    cfg_default(&c);
    setup_with(&c); /* not started */
    const fja_hal_sense_t s = fja_hal_cia402_sense(&g_p);
    assert_int_equal(s.api->set_current(s.ctx, 0.0f), FJA_OK);
    assert_int_equal(s.api->set_current(s.ctx, 0.5f), FJA_ERR_HAL_IO);
    assert_float_equal(g_p.current_a, 0.0f, 0.0f);
    /* not RUNNING: the invalid readings name nothing */
    fja_hal_encoder_t m, j;
    assert_int_equal(s.api->read_encoders(s.ctx, &m, &j), FJA_OK);
    assert_false(m.valid);
    fja_hal_sense_fault_t f = {.cause = 0u};
    assert_false(s.api->fault(s.ctx, &f));
    assert_int_equal(f.cause, 0);
    /* running, enabled: a current is taken; a NaN is refused with zero stored */
    start_up();
    enable();
    assert_int_equal(s.api->set_current(s.ctx, 0.5f), FJA_OK);
    assert_float_equal(g_p.current_a, 0.5f, 0.0f);
    assert_int_equal(s.api->set_current(s.ctx, NAN), FJA_ERR_HAL_ARG);
    assert_float_equal(g_p.current_a, 0.0f, 0.0f);
}

static void test_hal_cia402_rpdo_carries_the_error_feedback_sequence(void **state)
{
    (void)state;
    start_up();
    enable();
    /* 0.3 per mille (0.6 mA x 0.1 N m/A = 0.06 mN m of 200): rounding would
     * send 0 for ever; the shared quantiser (fja_quant.h) sends 3 in 10 */
    fja_quant_t ref;
    assert_int_equal(fja_quant_init(&ref, &(fja_quant_cfg_t){.limit = g_p.cfg.max_torque_permille}),
                     FJA_OK);
    long sum = 0;
    for (int i = 0; i < 10; ++i) {
        (void)tick(0.0006f, false);
        int16_t want = 0;
        assert_int_equal(
            fja_quant_step(&ref, fja_hal_cia402_current_to_permille(&g_p.cfg, 0.0006f), &want),
            FJA_OK);
        assert_int_equal(g_p.last_permille, want);
        sum += g_p.last_permille;
    }
    assert_int_equal(sum, 3);
    /* clipped to 0x6072 */
    (void)tick(1.0e4f, false);
    assert_int_equal(g_p.last_permille, (int16_t)g_p.cfg.max_torque_permille);
}

/* The NMT commands the part sent (in the log of g_q's frames). */
static unsigned g_nmt_seen, g_nmt_not_own;
static void count_nmt(void)
{
    for (unsigned i = 0; i < g_q.n; ++i) {
        if (g_q.f[i].id == 0x000u) {
            g_nmt_seen++;
            g_nmt_not_own += g_q.f[i].dlc != 2u || g_q.f[i].data[1] != NODE ? 1u : 0u;
        }
    }
}

static void test_hal_cia402_sync_consumer_starts_its_own_drive_only(void **state)
{
    (void)state;
    fja_hal_cia402_cfg_t c;
    cfg_default(&c);
    c.sync_consumer = true;
    setup_with(&c);
    g_nmt_seen = 0u;
    g_nmt_not_own = 0u;
    assert_int_equal(fja_hal_cia402_start(&g_p), FJA_OK);
    for (int guard = 0; guard < 200 && g_q.n > 0u; ++guard) {
        count_nmt(); /* before pump() carries and clears them */
        pump_once();
    }
    assert_int_equal(fja_hal_cia402_phase(&g_p), FJA_HAL_CIA402_RUNNING);
    assert_int_equal(g_nmt_seen, 2); /* reset communication, start */
    assert_int_equal(g_nmt_not_own, 0);
    assert_int_equal(g_d.nmt, VD402_NMT_OPERATIONAL);
}

static void test_hal_cia402_sync_consumer_ticks_on_the_bus_sync(void **state)
{
    (void)state;
    start_up_as(true);
    g_motor_counts = -4096;
    g_joint_counts = 100;
    enable(); /* every tick: the SYNC another node sent (asserted in tick) */
    tick_t t = tick(0.5f, false);
    assert_true(t.motor.valid && t.joint.valid);
    assert_int_equal((int32_t)t.motor.raw, 4096); /* motor_sign -1 */
    assert_int_equal(t.joint.raw, 100u);
    /* latched at the SYNC: the count of SYNCs received times the period */
    assert_int_equal(t.motor.latch_us, (uint64_t)g_p.syncs * 1000u);
    assert_int_equal(g_p.last_permille, 250);
    t = tick(0.0f, false);
    assert_int_equal(vd402_torque_permille(&g_d), 250); /* applied at the next SYNC */
    assert_int_equal(g_p.sync_overruns, 0);
    assert_int_equal(g_p.syncs_foreign, 0);
    /* a second SYNC before the cycle was stepped: an overrun, the new cycle open */
    const fja_hal_can_frame_t sync = {.id = 0x080u, .dlc = 0u};
    assert_int_equal(fja_hal_cia402_on_frame(&g_p, &sync), FJA_HAL_CIA402_FRAME_SYNC);
    assert_int_equal(fja_hal_cia402_on_frame(&g_p, &sync), FJA_HAL_CIA402_FRAME_SYNC);
    assert_int_equal(g_p.sync_overruns, 1);
    /* a SYNC of a wrong length is counted, and still a SYNC */
    const fja_hal_can_frame_t sync3 = {.id = 0x080u, .dlc = 3u};
    assert_int_equal(fja_hal_cia402_on_frame(&g_p, &sync3), FJA_HAL_CIA402_FRAME_SYNC);
    assert_int_equal(g_p.sync_bad, 1);
}

static void test_hal_cia402_producer_counts_a_second_sync_producer(void **state)
{
    (void)state;
    start_up();
    const fja_hal_can_frame_t sync = {.id = 0x080u, .dlc = 0u};
    assert_int_equal(fja_hal_cia402_on_frame(&g_p, &sync), FJA_HAL_CIA402_FRAME_OTHER);
    assert_int_equal(g_p.syncs_foreign, 1);
    assert_int_equal(fja_hal_cia402_fault(&g_p).cause, FJA_HAL_CIA402_FAULT_NONE);
}

/* A consumer's tick on its own clock with no SYNC on the bus: the timers and,
 * once SYNC_LOST is latched, the application's step (no reading) and RPDO1. */
static tick_t tick_no_sync(float current_a)
{
    tick_t t = {.set_rc = FJA_OK};
    vd402_step(&g_d, 1u, &g_out);
    to_part(&g_out);
    (void)fja_hal_cia402_step(&g_p, 1u);
    if (fja_hal_cia402_fault(&g_p).cause == FJA_HAL_CIA402_FAULT_SYNC_LOST) {
        const fja_hal_sense_t s = fja_hal_cia402_sense(&g_p);
        assert_int_equal(s.api->read_encoders(s.ctx, &t.motor, &t.joint), FJA_OK);
        t.set_rc = s.api->set_current(s.ctx, current_a);
        assert_int_equal(fja_hal_cia402_send_rpdo(&g_p), FJA_OK);
        pump();
    }
    return t;
}

static void test_hal_cia402_sync_lost_zeroes_the_command_at_the_3rd_missing_sync(void **state)
{
    (void)state;
    start_up_as(true);
    /* no SYNC yet after NMT start: the drive applies nothing, nothing to supervise */
    for (int i = 0; i < 20; ++i) {
        (void)tick_no_sync(0.5f);
    }
    assert_int_equal(fja_hal_cia402_fault(&g_p).cause, FJA_HAL_CIA402_FAULT_NONE);
    enable();
    (void)tick(0.5f, false);
    (void)tick(0.5f, false);
    assert_int_equal(vd402_torque_permille(&g_d), 250);
    /* the producer goes silent: the 1st and 2nd ticks without SYNC keep the command
     * (the tick of the last SYNC stepped 1 ms already) */
    for (int k = 1; k <= 2; ++k) {
        const tick_t t = tick_no_sync(0.5f);
        assert_int_equal(fja_hal_cia402_fault(&g_p).cause, FJA_HAL_CIA402_FAULT_NONE);
        assert_int_equal(t.set_rc, FJA_OK);
    }
    const uint32_t rpdos = g_p.rpdos;
    /* the 3rd: SYNC_LOST, the current refused, an RPDO1 of zero torque out */
    tick_t t = tick_no_sync(0.5f);
    assert_int_equal(fja_hal_cia402_fault(&g_p).cause, FJA_HAL_CIA402_FAULT_SYNC_LOST);
    assert_string_equal(fja_hal_cia402_fault_name(FJA_HAL_CIA402_FAULT_SYNC_LOST), "SYNC lost");
    assert_int_equal(t.set_rc, FJA_ERR_HAL_IO);
    assert_false(t.motor.valid);
    assert_int_equal(g_p.rpdos, rpdos + 1u);
    assert_int_equal(g_p.last_permille, 0);
    /* the RPDO the drive holds: zero torque, to be applied at the next SYNC;
     * until then it keeps the torque of the last SYNC (a synchronous RPDO) */
    assert_true(g_d.rpdo_pending);
    assert_int_equal(fja_co_get_u16(&g_d.rpdo_buf[2]), 0);
    assert_int_equal(vd402_torque_permille(&g_d), 250);
    /* the SYNC comes back: the drive applies zero; the fault stays latched */
    for (int i = 0; i < 3; ++i) {
        t = tick(0.5f, false);
        assert_int_equal(t.set_rc, FJA_ERR_HAL_IO);
        assert_int_equal(vd402_torque_permille(&g_d), 0);
    }
    assert_int_equal(fja_hal_cia402_fault(&g_p).cause, FJA_HAL_CIA402_FAULT_SYNC_LOST);
    /* CLEAR_FAULT with the SYNC back clears it */
    assert_int_equal(fja_hal_cia402_clear_fault(&g_p), FJA_OK);
    (void)tick(0.0f, false);
    assert_int_equal(fja_hal_cia402_fault(&g_p).cause, FJA_HAL_CIA402_FAULT_NONE);
}

static void test_hal_cia402_current_to_permille_and_bad_input(void **state)
{
    (void)state;
    fja_hal_cia402_cfg_t c;
    cfg_default(&c);
    assert_float_equal(fja_hal_cia402_current_to_permille(&c, 1.0f), 500.0f, 1e-3f);
    assert_float_equal(fja_hal_cia402_current_to_permille(&c, -0.002f), -1.0f, 1e-4f);
    fja_hal_cia402_t p;
    const fja_hal_can_t port = {.api = &k_port, .ctx = &g_q};
    assert_int_equal(fja_hal_cia402_init(&p, NULL, port), FJA_ERR_HAL_ARG);
    fja_hal_cia402_cfg_t b = c;
    b.heartbeat_consumer_ms = b.heartbeat_producer_ms;
    assert_int_equal(fja_hal_cia402_init(&p, &b, port), FJA_ERR_HAL_ARG);
    b = c;
    b.motor_sign = 0;
    assert_int_equal(fja_hal_cia402_init(&p, &b, port), FJA_ERR_HAL_ARG);
    b = c;
    b.gear_ratio = NAN;
    assert_int_equal(fja_hal_cia402_init(&p, &b, port), FJA_ERR_HAL_ARG);
    b = c;
    b.node_id = 128u;
    assert_int_equal(fja_hal_cia402_init(&p, &b, port), FJA_ERR_HAL_ARG);
    /* a non-finite current is refused and zero sent */
    start_up();
    enable();
    const fja_hal_sense_t s = fja_hal_cia402_sense(&g_p);
    assert_int_equal(s.api->set_current(s.ctx, INFINITY), FJA_ERR_HAL_ARG);
    assert_int_equal(fja_hal_cia402_send_rpdo(&g_p), FJA_OK);
    assert_int_equal(g_p.last_permille, 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_hal_cia402_start_up_configures_and_starts_the_drive),
        cmocka_unit_test(test_hal_cia402_refuses_another_identity),
        cmocka_unit_test(test_hal_cia402_refuses_another_rated_torque),
        cmocka_unit_test(test_hal_cia402_reports_an_sdo_abort_by_name),
        cmocka_unit_test(test_hal_cia402_boot_up_missing_fails_in_time),
        cmocka_unit_test(test_hal_cia402_sdo_without_answer_times_out_by_name),
        cmocka_unit_test(test_hal_cia402_encoders_in_radians_with_signs_and_gear),
        cmocka_unit_test(test_hal_cia402_command_reaches_the_drive_one_sync_later),
        cmocka_unit_test(test_hal_cia402_fractional_command_is_exact_on_average_at_the_drive),
        cmocka_unit_test(test_hal_cia402_tpdo_of_wrong_length_invalidates_the_reading),
        cmocka_unit_test(test_hal_cia402_latched_faults_map_to_named_causes),
        cmocka_unit_test(test_hal_cia402_zero_current_is_taken_while_a_current_is_refused),
        cmocka_unit_test(test_hal_cia402_statusword_lost_latches_a_named_fault),
        cmocka_unit_test(test_hal_cia402_emcy_over_current_latches_a_named_fault),
        cmocka_unit_test(test_hal_cia402_heartbeat_lost_is_a_fault),
        cmocka_unit_test(test_hal_cia402_nmt_stop_of_the_drive_is_a_fault),
        cmocka_unit_test(test_hal_cia402_nmt_stop_while_enabled_is_a_fault),
        cmocka_unit_test(test_hal_cia402_drive_entering_fault_is_a_fault),
        cmocka_unit_test(test_hal_cia402_rpdo_carries_the_error_feedback_sequence),
        cmocka_unit_test(test_hal_cia402_sync_consumer_starts_its_own_drive_only),
        cmocka_unit_test(test_hal_cia402_sync_consumer_ticks_on_the_bus_sync),
        cmocka_unit_test(test_hal_cia402_producer_counts_a_second_sync_producer),
        cmocka_unit_test(test_hal_cia402_sync_lost_zeroes_the_command_at_the_3rd_missing_sync),
        cmocka_unit_test(test_hal_cia402_current_to_permille_and_bad_input),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
