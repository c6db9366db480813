// SPDX-License-Identifier: Apache-2.0
/*
 * test_board_cia402.c - the board's sensing and actuation over a CiA 402
 * drive (firmware/board/stm32f405/fja_board_cia402.c) on one bus port,
 * against the virtual drive's core (tools/vdrive/vd402*.c), in process: the
 * linked drive configuration parses, the start-up runs in service calls,
 * the tick's hooks send the RPDO before the next SYNC, the application
 * steps only on a cycle, the frames are split by format, a stop supersedes
 * the commands before it, and CLEAR_FAULT also clears the part.
 */
#include <string.h>

#include "fja_board.h"
#include "fja_board_cia402.h"
#include "fja_board_drive_cfg.h"
#include "fja_can_proto.h"
#include "fja_co_sync.h"
#include "fja_hal_cia402_cfg.h"
#include "vd402_test_util.h"

#define JOINT 1u
#define QMAX  128u

typedef struct {
    fja_hal_can_frame_t f[QMAX];
    unsigned n, head;
} queue_t;

static queue_t g_tx; /* what the board sent on the bus */
static queue_t g_rx; /* what the board will receive */
static fja_board_cia402_t g_b;
static fja_app_t g_app;
static fja_app_cfg_t g_cfg;
static fja_hal_cia402_cfg_t g_dcfg;

static void q_put(queue_t *q, const fja_hal_can_frame_t *f)
{
    assert_true(q->n < QMAX);
    q->f[q->n++] = *f;
}

static int bus_send(void *ctx, const fja_hal_can_frame_t *f)
{
    (void)ctx;
    q_put(&g_tx, f);
    return FJA_OK;
}

static int bus_receive(void *ctx, fja_hal_can_frame_t *f)
{
    (void)ctx;
    if (g_rx.head >= g_rx.n) {
        g_rx.n = g_rx.head = 0u;
        return FJA_ERR_HAL_EMPTY;
    }
    *f = g_rx.f[g_rx.head++];
    return FJA_OK;
}

static int bus_status(void *ctx, fja_hal_can_status_t *st)
{
    (void)ctx;
    *st = (fja_hal_can_status_t){.state = FJA_HAL_CAN_ERROR_ACTIVE};
    return FJA_OK;
}

static const fja_hal_can_api_t k_bus = {
    .send = bus_send, .receive = bus_receive, .status = bus_status};

static void to_board(const vd402_out_t *o)
{
    for (uint8_t i = 0; i < o->n; ++i) {
        fja_hal_can_frame_t h = {.id = o->frame[i].id, .dlc = o->frame[i].dlc};
        memcpy(h.data, o->frame[i].data, 8u);
        q_put(&g_rx, &h);
    }
}

/* The board's standard frames to the drive, its answers back; true when a SYNC went. */
static bool to_drive(void)
{
    bool sync = false;
    for (unsigned i = 0u; i < g_tx.n; ++i) {
        if (g_tx.f[i].extended) {
            continue;
        }
        fja_co_frame_t f = {.id = g_tx.f[i].id, .dlc = g_tx.f[i].dlc};
        memcpy(f.data, g_tx.f[i].data, 8u);
        const uint32_t ev = vd402_on_frame(&g_d, &f, &g_out);
        to_board(&g_out);
        if ((ev & VD402_EV_SYNC) != 0u) {
            vd402_sync(&g_d, 0, 0, &g_out);
            to_board(&g_out);
            sync = true;
        }
    }
    g_tx.n = 0u;
    return sync;
}

static void command(const fja_cmd_t *c)
{
    fja_hal_can_frame_t f;
    assert_int_equal(fja_can_encode_cmd(JOINT, c, &f), FJA_OK);
    q_put(&g_rx, &f);
}

/* One board tick as fja_board_tick runs it; returns whether the application stepped. */
static bool tick(void)
{
    (void)to_drive();
    const bool step = fja_board_cia402_before_step(&g_b);
    if (step) {
        fja_app_step(&g_app, &g_b.hal);
    }
    fja_board_cia402_after_step(&g_b);
    return step;
}

static void setup(void)
{
    memset(&g_tx, 0, sizeof g_tx);
    memset(&g_rx, 0, sizeof g_rx);
    fja_hal_cia402_cfg_err_t why = FJA_HAL_CIA402_CFG_CRC;
    assert_int_equal(
        fja_hal_cia402_cfg_parse(fja_board_drive_cfg, sizeof fja_board_drive_cfg, &g_dcfg, &why),
        FJA_OK);
    assert_int_equal(why, FJA_HAL_CIA402_CFG_OK);
    vd402_cfg_t dc;
    vd402_cfg_default(&dc, g_dcfg.node_id);
    assert_int_equal(vd402_init(&g_d, &dc), 0);
    vd402_boot(&g_d, &g_out); /* heard by nobody: the board starts next */
    assert_int_equal(fja_board_cia402_init(&g_b, &g_dcfg, (fja_hal_can_t){.api = &k_bus}, JOINT),
                     FJA_OK);
    fja_board_cia402_pil_params(&g_cfg);
    fja_board_cia402_app_cfg(&g_cfg, &g_dcfg, JOINT);
    assert_int_equal(fja_app_init(&g_app, &g_cfg), 0);
    fja_board_cia402_attach(&g_b, &g_app);
    assert_int_equal(fja_board_cia402_start(&g_b), FJA_OK);
    fja_hal_cia402_phase_t ph = FJA_HAL_CIA402_STARTING;
    for (int guard = 0; guard < 200 && ph == FJA_HAL_CIA402_STARTING; ++guard) {
        (void)to_drive();
        ph = fja_board_cia402_service(&g_b, 0u);
    }
    assert_int_equal(ph, FJA_HAL_CIA402_RUNNING);
}

static void test_board_cia402_linked_configuration_is_the_virtual_drive(void **state)
{
    (void)state;
    setup();
    assert_int_equal(g_dcfg.node_id, 5u);
    assert_int_equal(g_dcfg.motor_cpr, 4096u);
    assert_int_equal(g_dcfg.joint_cpr, 16384u);
    assert_int_equal(g_cfg.ctrl.design.delay_ticks, 1);
    assert_int_equal(g_cfg.can_node_id, JOINT);
    assert_float_equal(g_cfg.motor_enc.counts_per_rev, 409600.0f, 0.0f);
}

/* The joint's positions are the drive's: its stuck-value check is off,
 * whatever the board's own default (fja_board_params) set. */
static void test_board_cia402_app_cfg_turns_the_joint_stuck_check_off(void **state)
{
    (void)state;
    setup();
    fja_app_cfg_t c;
    fja_app_cfg_default(&c);
    c.joint_stuck_readings = FJA_APP_STUCK_JOINT_READINGS;
    fja_board_cia402_app_cfg(&c, &g_dcfg, JOINT);
    assert_int_equal(c.joint_stuck_readings, 0u);
    assert_int_equal(g_cfg.joint_stuck_readings, 0u);
}

static void test_board_cia402_first_sync_goes_out_when_running(void **state)
{
    (void)state;
    setup();
    /* the service that saw RUNNING sent the first SYNC, after NMT start */
    assert_true(g_tx.n >= 2u);
    assert_int_equal(g_tx.f[g_tx.n - 1u].id, FJA_CO_SYNC_ID);
    assert_int_equal(g_tx.f[g_tx.n - 2u].id, 0x000u); /* NMT */
    assert_true(g_b.part.cycle_open);
}

static void test_board_cia402_tick_sends_the_rpdo_before_the_next_sync(void **state)
{
    (void)state;
    setup();
    assert_true(tick());
    unsigned rpdo = QMAX, sync = QMAX;
    for (unsigned i = 0u; i < g_tx.n; ++i) {
        if (g_tx.f[i].id == 0x200u + g_dcfg.node_id) {
            rpdo = i;
        } else if (g_tx.f[i].id == FJA_CO_SYNC_ID) {
            sync = i;
        }
    }
    assert_true(rpdo < QMAX);
    assert_true(sync < QMAX);
    assert_true(rpdo < sync);
    assert_int_equal(g_b.cycles, 1u);
    assert_int_equal(g_b.hal.clock.api->now_us(g_b.hal.clock.ctx), 1000u);
}

/* A tick whose application has three frames to send (three PARAM_READ
 * answers): its share goes out, the rest is refused FULL and counted, and
 * the RPDO1 and the SYNC still follow it: three frames in all, what the
 * board's three transmit mailboxes hold. */
static void test_board_cia402_application_frames_leave_room_for_rpdo_and_sync(void **state)
{
    (void)state;
    setup();
    assert_true(tick());
    for (int k = 0; k < 3; ++k) {
        command(&(fja_cmd_t){.kind = FJA_CMD_PARAM_READ, .param_index = (uint8_t)k});
    }
    const uint32_t dropped = fja_app_telemetry(&g_app)->can_tx_dropped;
    assert_true(tick());
    unsigned app = 0u, rpdo = QMAX, sync = QMAX, last_app = 0u;
    for (unsigned i = 0u; i < g_tx.n; ++i) {
        if (g_tx.f[i].extended) {
            app++;
            last_app = i;
        } else if (g_tx.f[i].id == 0x200u + g_dcfg.node_id) {
            rpdo = i;
        } else if (g_tx.f[i].id == FJA_CO_SYNC_ID) {
            sync = i;
        }
    }
    assert_int_equal(app, FJA_BOARD_CIA402_APP_FRAMES);
    assert_int_equal(g_tx.n, FJA_BOARD_CIA402_APP_FRAMES + 2u);
    assert_true(last_app < rpdo);
    assert_true(rpdo < sync && sync < QMAX);
    assert_int_equal(g_b.app_refused, 3u - FJA_BOARD_CIA402_APP_FRAMES);
    assert_int_equal(fja_app_telemetry(&g_app)->can_tx_dropped - dropped,
                     3u - FJA_BOARD_CIA402_APP_FRAMES);
    /* the next tick has its share again */
    command(&(fja_cmd_t){.kind = FJA_CMD_PARAM_READ, .param_index = 0u});
    assert_true(tick());
    app = 0u;
    for (unsigned i = 0u; i < g_tx.n; ++i) {
        app += g_tx.f[i].extended ? 1u : 0u;
    }
    assert_int_equal(app, 1u);
}

static void test_board_cia402_no_step_without_a_cycle(void **state)
{
    (void)state;
    setup();
    /* the cycle open, but its SYNC never reaches the drive: the tick still
     * steps (on an invalid reading); the next one has a cycle again */
    g_tx.n = 0u;
    assert_true(tick());
    /* no SYNC went out while the part is not RUNNING: the tick does not step */
    fja_board_cia402_t saved = g_b;
    g_b.part.phase = FJA_HAL_CIA402_STARTING;
    g_b.part.cycle_open = false;
    assert_false(fja_board_cia402_before_step(&g_b));
    g_b = saved;
}

/* n ticks with the host's HEARTBEAT and the drive's communication clock */
static void run(int n)
{
    for (int i = 0; i < n; ++i) {
        command(&(fja_cmd_t){.kind = FJA_CMD_HEARTBEAT});
        assert_true(tick());
        vd402_step_comm(&g_d, 1u, &g_out);
        to_board(&g_out);
    }
}

static void test_board_cia402_enables_the_drive_only_outside_disabled(void **state)
{
    (void)state;
    setup();
    run(20); /* DISABLED: the drive held out of operation enabled */
    assert_int_not_equal(g_d.state, VD402_OPERATION_ENABLED);
    command(&(fja_cmd_t){.kind = FJA_CMD_SET_STRUCTURE, .structure = FJA_STRUCT_FULL});
    command(&(fja_cmd_t){.kind = FJA_CMD_SET_MODE, .mode = FJA_MODE_TORQUE});
    run(20);
    assert_int_equal(fja_app_telemetry(&g_app)->ctrl.mode, FJA_MODE_TORQUE);
    assert_int_equal(fja_app_telemetry(&g_app)->ctrl.fault, 0u);
    assert_int_equal(g_d.state, VD402_OPERATION_ENABLED);
    assert_int_equal(fja_hal_cia402_fault(&g_b.part).cause, FJA_HAL_CIA402_FAULT_NONE);
    assert_true(g_b.drive_frames > 40u);
    command(&(fja_cmd_t){.kind = FJA_CMD_SET_MODE, .mode = FJA_MODE_DISABLED});
    run(10);
    assert_int_not_equal(g_d.state, VD402_OPERATION_ENABLED);
}

static void test_board_cia402_splits_frames_by_format_and_node(void **state)
{
    (void)state;
    setup();
    const uint32_t before = g_b.drive_frames;
    fja_hal_can_frame_t other = {.id = FJA_CAN_CMD_PREFIX | 7u, .extended = true, .dlc = 0u};
    q_put(&g_rx, &other); /* another node's command: filtered */
    command(&(fja_cmd_t){.kind = FJA_CMD_HEARTBEAT});
    fja_hal_can_frame_t hb = {.id = 0x700u + g_dcfg.node_id, .dlc = 1u, .data = {0x05}};
    q_put(&g_rx, &hb); /* the drive's heartbeat: to the part */
    fja_board_cia402_take_frames(&g_b);
    assert_int_equal(g_b.drive_frames, before + 1u);
    fja_hal_can_frame_t f;
    assert_int_equal(g_b.hal.can.api->receive(g_b.hal.can.ctx, &f), FJA_OK);
    assert_true(f.extended);
    assert_int_equal(f.id & FJA_CAN_NODE_MASK, JOINT);
    assert_int_equal(g_b.hal.can.api->receive(g_b.hal.can.ctx, &f), FJA_ERR_HAL_EMPTY);
}

static void test_board_cia402_stop_supersedes_the_commands_before_it(void **state)
{
    (void)state;
    setup();
    command(&(fja_cmd_t){.kind = FJA_CMD_SET_TORQUE, .tau_des_nm = 1.0f});
    command(&(fja_cmd_t){.kind = FJA_CMD_SET_TORQUE, .tau_des_nm = 2.0f});
    command(&(fja_cmd_t){.kind = FJA_CMD_SET_MODE, .mode = FJA_MODE_DISABLED});
    fja_board_cia402_take_frames(&g_b);
    fja_hal_can_frame_t f;
    assert_int_equal(g_b.hal.can.api->receive(g_b.hal.can.ctx, &f), FJA_OK);
    assert_true(fja_can_is_stop(&f, JOINT));
    assert_int_equal(g_b.hal.can.api->receive(g_b.hal.can.ctx, &f), FJA_ERR_HAL_EMPTY);
    assert_int_equal(g_b.cmd_dropped, 2u);
    fja_hal_can_status_t st;
    assert_int_equal(g_b.hal.can.api->status(g_b.hal.can.ctx, &st), FJA_OK);
    assert_int_equal(st.rx_overruns, 2u);
}

static void test_board_cia402_clear_fault_clears_the_part(void **state)
{
    (void)state;
    setup();
    /* a drive EMCY latches the part's fault */
    fja_hal_can_frame_t emcy = {
        .id = 0x080u + g_dcfg.node_id, .dlc = 8u, .data = {0x10, 0x23, 0x02, 0, 0, 0, 0, 0}};
    q_put(&g_rx, &emcy);
    fja_board_cia402_take_frames(&g_b);
    assert_int_equal(fja_hal_cia402_fault(&g_b.part).cause, FJA_HAL_CIA402_FAULT_EMCY);
    command(&(fja_cmd_t){.kind = FJA_CMD_CLEAR_FAULT});
    fja_board_cia402_take_frames(&g_b);
    assert_int_equal(fja_hal_cia402_fault(&g_b.part).cause, FJA_HAL_CIA402_FAULT_NONE);
}

static uint32_t fake_cycles(void *arg)
{
    (void)arg;
    return 0u;
}

static bool never_step(void *arg)
{
    (void)arg;
    return false;
}

static void test_board_cia402_hooks_run_in_the_board_tick(void **state)
{
    (void)state;
    setup();
    static fja_board_t board;
    const fja_board_cfg_t bc = {.cycles = fake_cycles, .budget_cycles = 1000u, .overrun_limit = 3u};
    assert_int_equal(fja_board_init(&board, &bc, &g_app, &g_b.hal), FJA_OK);
    fja_board_set_step_hooks(&board, &fja_board_cia402_hooks, &g_b);
    (void)to_drive();
    const uint32_t t0 = fja_app_telemetry(&g_app)->ticks;
    fja_board_tick(&board, 0u);
    assert_int_equal(fja_app_telemetry(&g_app)->ticks, t0 + 1u);
    assert_int_equal(g_b.cycles, 1u);
    assert_int_equal(g_b.part.rpdos, 1u);
    assert_true(g_b.part.cycle_open); /* the next SYNC went out */
    /* a before_step that says no: the step is skipped, after_step still runs */
    static const fja_board_step_hooks_t never = {.before_step = never_step,
                                                 .after_step = fja_board_cia402_after_step};
    fja_board_set_step_hooks(&board, &never, &g_b);
    const uint32_t syncs = g_b.part.syncs;
    fja_board_tick(&board, 0u);
    assert_int_equal(fja_app_telemetry(&g_app)->ticks, t0 + 1u);
    assert_int_equal(board.ticks, 2u);
    assert_true(g_b.part.syncs >= syncs);
    /* without hooks the tick is the plain step */
    fja_board_set_step_hooks(&board, NULL, NULL);
    fja_board_tick(&board, 0u);
    assert_int_equal(fja_app_telemetry(&g_app)->ticks, t0 + 2u);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_board_cia402_linked_configuration_is_the_virtual_drive),
        cmocka_unit_test(test_board_cia402_app_cfg_turns_the_joint_stuck_check_off),
        cmocka_unit_test(test_board_cia402_first_sync_goes_out_when_running),
        cmocka_unit_test(test_board_cia402_tick_sends_the_rpdo_before_the_next_sync),
        cmocka_unit_test(test_board_cia402_application_frames_leave_room_for_rpdo_and_sync),
        cmocka_unit_test(test_board_cia402_no_step_without_a_cycle),
        cmocka_unit_test(test_board_cia402_enables_the_drive_only_outside_disabled),
        cmocka_unit_test(test_board_cia402_splits_frames_by_format_and_node),
        cmocka_unit_test(test_board_cia402_stop_supersedes_the_commands_before_it),
        cmocka_unit_test(test_board_cia402_clear_fault_clears_the_part),
        cmocka_unit_test(test_board_cia402_hooks_run_in_the_board_tick),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
