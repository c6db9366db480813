// SPDX-License-Identifier: Apache-2.0
/*
 * test_vd402.c - the virtual CiA 402 drive (tools/vdrive/vd402.c): NMT slave,
 * heartbeat, EMCY, PDO mapping, SYNC latching and the one-cycle application
 * of the target torque, every device state transition, quick stop and the
 * drive-side current limit.
 */
#include "fja_co_emcy.h"
#include "vd402_test_util.h"

/* A SYNC with the encoders at motor, joint; the TPDOs in g_out. */
static void sync_at(int32_t motor, int32_t joint)
{
    const fja_co_frame_t s = {.id = 0x080, .dlc = 0};
    assert_int_equal(offer(&s), VD402_EV_SYNC);
    vd402_sync(&g_d, motor, joint, &g_out);
}

static void rpdo(uint16_t cw, int16_t torque)
{
    offer(CO_PFRAME(0x200 + NODE, (uint8_t)cw, (uint8_t)(cw >> 8), (uint8_t)torque,
                    (uint8_t)((uint16_t)torque >> 8)));
    assert_int_equal(g_out.n, 0);
}

/* The statusword TPDO2 carried in g_out: it must be there (it changed), of
 * 2 bytes, before TPDO1 when that is there too. */
static uint16_t tpdo2_statusword(void)
{
    for (uint8_t i = 0; i < g_out.n; ++i) {
        assert_int_not_equal(g_out.frame[i].id, 0x180 + NODE);
        if (g_out.frame[i].id == 0x280 + NODE) {
            assert_int_equal(g_out.frame[i].dlc, 2);
            return fja_co_get_u16(g_out.frame[i].data);
        }
    }
    fail_msg("no TPDO2 among %u frames", (unsigned)g_out.n);
    return 0u;
}

/* --- NMT and heartbeat --- */

static void test_vd402_ignores_everything_before_boot(void **state)
{
    (void)state;
    vd402_cfg_t cfg;
    vd402_cfg_default(&cfg, NODE);
    assert_int_equal(vd402_init(&g_d, &cfg), 0);
    assert_int_equal(g_d.nmt, VD402_NMT_INIT);
    offer(CO_PFRAME(SDO_REQ, 0x40, 0x00, 0x10, 0x00, 0, 0, 0, 0));
    assert_int_equal(g_out.n, 0);
    assert_int_equal(drive_state(), VD402_NOT_READY);
    assert_int_equal(g_d.statusword & 0x4Fu, 0x00u);
}

static void test_vd402_init_refuses_bad_configuration(void **state)
{
    (void)state;
    vd402_cfg_t cfg;
    vd402_cfg_default(&cfg, 0u);
    assert_int_equal(vd402_init(&g_d, &cfg), FJA_ERR_RANGE);
    vd402_cfg_default(&cfg, 128u);
    assert_int_equal(vd402_init(&g_d, &cfg), FJA_ERR_RANGE);
    vd402_cfg_default(&cfg, 1u);
    cfg.device_name = "";
    assert_int_equal(vd402_init(&g_d, &cfg), FJA_ERR_RANGE);
    vd402_cfg_default(&cfg, 1u);
    cfg.rated_torque_mnm = 0u;
    assert_int_equal(vd402_init(&g_d, &cfg), FJA_ERR_RANGE);
    assert_int_equal(vd402_init(NULL, &cfg), FJA_ERR_NULL);
}

static void test_vd402_boots_to_preoperational_and_follows_nmt(void **state)
{
    (void)state;
    drive_boot();
    assert_int_equal(g_d.nmt, VD402_NMT_PREOPERATIONAL);
    assert_int_equal(drive_state(), VD402_SWITCH_ON_DISABLED); /* transition 1 */
    nmt(FJA_CO_NMT_START, 6u);                                 /* another node */
    assert_int_equal(g_d.nmt, VD402_NMT_PREOPERATIONAL);
    nmt(FJA_CO_NMT_START, NODE);
    assert_int_equal(g_d.nmt, VD402_NMT_OPERATIONAL);
    nmt(FJA_CO_NMT_STOP, 0u); /* every node */
    assert_int_equal(g_d.nmt, VD402_NMT_STOPPED);
    nmt(FJA_CO_NMT_START, NODE);
    assert_int_equal(g_d.nmt, VD402_NMT_OPERATIONAL);
    nmt(FJA_CO_NMT_PRE_OPERATIONAL, NODE);
    assert_int_equal(g_d.nmt, VD402_NMT_PREOPERATIONAL);
}

static void test_vd402_reset_communication_restores_comm_objects_only(void **state)
{
    (void)state;
    drive_boot();
    assert_int_equal(write_exp(0x1017, 0, 50, 2), 0u);
    assert_int_equal(write_exp(0x6072, 0, 900, 2), 0u);
    nmt(FJA_CO_NMT_START, NODE);
    nmt(FJA_CO_NMT_RESET_COMM, NODE);
    assert_int_equal(g_out.n, 1);
    assert_co_frame(g_out.frame[0], 0x700 + NODE, 0x00);
    assert_int_equal(g_d.nmt, VD402_NMT_PREOPERATIONAL);
    assert_int_equal(read_exp(0x1017, 0), 0u);
    assert_int_equal(read_exp(0x6072, 0), 900u);
}

static void test_vd402_reset_node_restores_every_object(void **state)
{
    (void)state;
    drive_boot();
    assert_int_equal(write_exp(0x6072, 0, 900, 2), 0u);
    to_operation_enabled();
    nmt(FJA_CO_NMT_RESET_NODE, 0u);
    assert_int_equal(g_out.n, 1);
    assert_co_frame(g_out.frame[0], 0x700 + NODE, 0x00);
    assert_int_equal(read_exp(0x6072, 0), 3000u);
    assert_int_equal(drive_state(), VD402_SWITCH_ON_DISABLED);
    assert_int_equal(read_exp(0x6061, 0), 0u);
}

static void test_vd402_heartbeat_every_period_with_the_nmt_state(void **state)
{
    (void)state;
    drive_boot();
    step(1000);
    assert_int_equal(g_out.n, 0); /* 0x1017 = 0: none */
    assert_int_equal(write_exp(0x1017, 0, 100, 2), 0u);
    for (int i = 0; i < 99; ++i) {
        step(1);
        assert_int_equal(g_out.n, 0);
    }
    step(1);
    assert_int_equal(g_out.n, 1);
    assert_co_frame(g_out.frame[0], 0x700 + NODE, 0x7F);
    nmt(FJA_CO_NMT_START, NODE);
    step(99);
    assert_int_equal(g_out.n, 0);
    step(1);
    assert_co_frame(g_out.frame[0], 0x700 + NODE, 0x05);
    nmt(FJA_CO_NMT_STOP, NODE);
    step(100);
    assert_co_frame(g_out.frame[0], 0x700 + NODE, 0x04);
}

/* --- CiA 402 device state machine --- */

static void test_vd402_every_device_transition(void **state)
{
    (void)state;
    drive_boot();
    assert_int_equal(g_d.statusword, 0x0240u);
    controlword(FJA_CO_402_CW_SHUTDOWN); /* 2 */
    assert_int_equal(drive_state(), VD402_READY_TO_SWITCH_ON);
    assert_int_equal(g_d.statusword, 0x0231u);
    controlword(FJA_CO_402_CW_SWITCH_ON); /* 3 */
    assert_int_equal(drive_state(), VD402_SWITCHED_ON);
    assert_int_equal(g_d.statusword, 0x0233u);
    controlword(FJA_CO_402_CW_ENABLE_OPERATION); /* 4 */
    assert_int_equal(drive_state(), VD402_OPERATION_ENABLED);
    assert_int_equal(g_d.statusword, 0x0237u);    /* mode 0: not following */
    controlword(FJA_CO_402_CW_DISABLE_OPERATION); /* 5 */
    assert_int_equal(drive_state(), VD402_SWITCHED_ON);
    controlword(FJA_CO_402_CW_SHUTDOWN); /* 6 */
    assert_int_equal(drive_state(), VD402_READY_TO_SWITCH_ON);
    controlword(FJA_CO_402_CW_DISABLE_VOLTAGE); /* 7 */
    assert_int_equal(drive_state(), VD402_SWITCH_ON_DISABLED);
    controlword(FJA_CO_402_CW_SHUTDOWN);
    controlword(FJA_CO_402_CW_QUICK_STOP); /* 7 by quick stop */
    assert_int_equal(drive_state(), VD402_SWITCH_ON_DISABLED);
    controlword(FJA_CO_402_CW_SHUTDOWN);
    controlword(FJA_CO_402_CW_ENABLE_OPERATION); /* 3 then 4 */
    assert_int_equal(drive_state(), VD402_OPERATION_ENABLED);
    controlword(FJA_CO_402_CW_SHUTDOWN); /* 8 */
    assert_int_equal(drive_state(), VD402_READY_TO_SWITCH_ON);
    controlword(FJA_CO_402_CW_ENABLE_OPERATION);
    controlword(FJA_CO_402_CW_DISABLE_VOLTAGE); /* 9 */
    assert_int_equal(drive_state(), VD402_SWITCH_ON_DISABLED);
    controlword(FJA_CO_402_CW_SHUTDOWN);
    controlword(FJA_CO_402_CW_SWITCH_ON);
    controlword(FJA_CO_402_CW_DISABLE_VOLTAGE); /* 10 */
    assert_int_equal(drive_state(), VD402_SWITCH_ON_DISABLED);
    controlword(FJA_CO_402_CW_SHUTDOWN);
    controlword(FJA_CO_402_CW_SWITCH_ON);
    controlword(FJA_CO_402_CW_QUICK_STOP); /* 10 by quick stop */
    assert_int_equal(drive_state(), VD402_SWITCH_ON_DISABLED);
    controlword(FJA_CO_402_CW_SHUTDOWN);
    controlword(FJA_CO_402_CW_ENABLE_OPERATION);
    controlword(FJA_CO_402_CW_QUICK_STOP); /* 11 */
    assert_int_equal(drive_state(), VD402_QUICK_STOP_ACTIVE);
    assert_int_equal(g_d.statusword, 0x0217u);
    controlword(FJA_CO_402_CW_DISABLE_VOLTAGE); /* 12 */
    assert_int_equal(drive_state(), VD402_SWITCH_ON_DISABLED);
    /* invalid commands change nothing */
    controlword(FJA_CO_402_CW_SWITCH_ON); /* switch on from switch on disabled */
    assert_int_equal(drive_state(), VD402_SWITCH_ON_DISABLED);
    controlword(FJA_CO_402_CW_ENABLE_OPERATION);
    assert_int_equal(drive_state(), VD402_SWITCH_ON_DISABLED);
}

static void test_vd402_statusword_decodes_as_the_master_reads_it(void **state)
{
    (void)state;
    static const struct {
        vd402_state_t s;
        fja_co_402_state_t m;
    } k_map[] = {
        {VD402_NOT_READY, FJA_CO_402_NOT_READY},
        {VD402_SWITCH_ON_DISABLED, FJA_CO_402_SWITCH_ON_DISABLED},
        {VD402_READY_TO_SWITCH_ON, FJA_CO_402_READY_TO_SWITCH_ON},
        {VD402_SWITCHED_ON, FJA_CO_402_SWITCHED_ON},
        {VD402_OPERATION_ENABLED, FJA_CO_402_OPERATION_ENABLED},
        {VD402_QUICK_STOP_ACTIVE, FJA_CO_402_QUICK_STOP_ACTIVE},
        {VD402_FAULT_REACTION_ACTIVE, FJA_CO_402_FAULT_REACTION_ACTIVE},
        {VD402_FAULT, FJA_CO_402_FAULT},
    };
    for (size_t i = 0; i < sizeof k_map / sizeof k_map[0]; ++i) {
        for (int flags = 0; flags < 4; ++flags) {
            const uint16_t sw = vd402_statusword(k_map[i].s, (flags & 1) != 0, (flags & 2) != 0);
            assert_int_equal(fja_co_402_decode(sw), k_map[i].m);
        }
    }
}

static void test_vd402_fault_reaction_fault_and_reset_on_rising_edge(void **state)
{
    (void)state;
    drive_boot();
    to_operation_enabled();
    assert_int_equal(write_exp(0x2001, 0, 0x5530, 2), 0u); /* 13 */
    assert_int_equal(drive_state(), VD402_FAULT_REACTION_ACTIVE);
    assert_int_equal(vd402_torque_permille(&g_d), 0);
    step(1); /* 14 */
    assert_int_equal(drive_state(), VD402_FAULT);
    assert_int_equal(g_d.statusword & 0x4Fu, 0x08u);
    controlword(FJA_CO_402_CW_ENABLE_OPERATION); /* not a reset */
    assert_int_equal(drive_state(), VD402_FAULT);
    controlword(FJA_CO_402_CW_FAULT_RESET); /* 15: rising edge */
    assert_int_equal(drive_state(), VD402_SWITCH_ON_DISABLED);
    assert_int_equal(read_exp(0x1001, 0), 0u);
    assert_int_equal(read_exp(0x603F, 0), 0u);
    /* bit 7 held: a second fault is not reset until bit 7 falls and rises again */
    assert_int_equal(write_exp(0x2001, 0, 0x5530, 2), 0u);
    step(1);
    controlword(FJA_CO_402_CW_FAULT_RESET);
    assert_int_equal(drive_state(), VD402_FAULT);
    controlword(0x0000);
    controlword(FJA_CO_402_CW_FAULT_RESET);
    assert_int_equal(drive_state(), VD402_SWITCH_ON_DISABLED);
    /* with bit 7 set a state command does nothing */
    controlword(0x0086);
    assert_int_equal(drive_state(), VD402_SWITCH_ON_DISABLED);
}

static void test_vd402_emcy_on_fault_and_on_its_reset(void **state)
{
    (void)state;
    drive_boot();
    to_operation_enabled();
    offer(CO_PFRAME(SDO_REQ, 0x2B, 0x01, 0x20, 0x00, 0x30, 0x55, 0x00, 0x00));
    assert_int_equal(g_out.n, 2);
    assert_co_frame(g_out.frame[0], 0x080 + NODE, 0x30, 0x55, 0x81, 0, 0, 0, 0, 0);
    fja_co_emcy_t e;
    assert_int_equal(fja_co_emcy_decode(&g_out.frame[0], NODE, &e), 0);
    assert_int_equal(e.code, 0x5530u);
    assert_int_equal(g_out.frame[1].id, SDO_RSP);
    assert_int_equal(read_exp(0x1001, 0), 0x81u);
    assert_int_equal(read_exp(0x603F, 0), 0x5530u);
    step(1);
    offer(CO_PFRAME(SDO_REQ, 0x2B, 0x40, 0x60, 0x00, 0x80, 0x00, 0x00, 0x00));
    assert_int_equal(g_out.n, 2);
    assert_co_frame(g_out.frame[0], 0x080 + NODE, 0, 0, 0, 0, 0, 0, 0, 0);
}

static void test_vd402_quick_stop_ramps_then_switch_on_disabled(void **state)
{
    (void)state;
    drive_boot();
    to_operation_enabled();
    assert_int_equal(write_exp(0x6071, 0, 500, 2), 0u);
    step(1);
    assert_int_equal(vd402_torque_permille(&g_d), 500);
    controlword(FJA_CO_402_CW_QUICK_STOP); /* 11 */
    assert_int_equal(drive_state(), VD402_QUICK_STOP_ACTIVE);
    assert_int_equal(vd402_torque_permille(&g_d), 500); /* ramps, no step */
    step(20); /* 0x6087 = 10000 per mille/s: 200 in 20 ms */
    assert_int_equal(vd402_torque_permille(&g_d), 300);
    assert_int_equal(drive_state(), VD402_QUICK_STOP_ACTIVE);
    step(29);
    assert_int_equal(vd402_torque_permille(&g_d), 10);
    step(1); /* zero: 12 per 0x605A = 2 */
    assert_int_equal(vd402_torque_permille(&g_d), 0);
    assert_int_equal(drive_state(), VD402_SWITCH_ON_DISABLED);
}

static void test_vd402_quick_stop_option_5_stays_and_reenables(void **state)
{
    (void)state;
    drive_boot();
    assert_int_equal(write_exp(0x605A, 0, 5, 2), 0u);
    to_operation_enabled();
    assert_int_equal(write_exp(0x6071, 0, (uint16_t)-100, 2), 0u);
    step(1);
    controlword(FJA_CO_402_CW_QUICK_STOP);
    step(5);
    assert_int_equal(vd402_torque_permille(&g_d), -50);
    step(100);
    assert_int_equal(vd402_torque_permille(&g_d), 0);
    assert_int_equal(drive_state(), VD402_QUICK_STOP_ACTIVE);
    controlword(FJA_CO_402_CW_ENABLE_OPERATION); /* 16 */
    assert_int_equal(drive_state(), VD402_OPERATION_ENABLED);
    step(1);
    assert_int_equal(vd402_torque_permille(&g_d), -100);
}

static void test_vd402_quick_stop_option_0_cuts_the_torque(void **state)
{
    (void)state;
    drive_boot();
    assert_int_equal(write_exp(0x605A, 0, 0, 2), 0u);
    to_operation_enabled();
    assert_int_equal(write_exp(0x6071, 0, 700, 2), 0u);
    step(1);
    controlword(FJA_CO_402_CW_QUICK_STOP);
    assert_int_equal(drive_state(), VD402_SWITCH_ON_DISABLED);
    assert_int_equal(vd402_torque_permille(&g_d), 0);
}

static void test_vd402_no_torque_outside_operation_enabled_or_cst(void **state)
{
    (void)state;
    drive_boot();
    controlword(FJA_CO_402_CW_SHUTDOWN);
    controlword(FJA_CO_402_CW_ENABLE_OPERATION);
    assert_int_equal(write_exp(0x6071, 0, 400, 2), 0u);
    step(1);
    assert_int_equal(vd402_torque_permille(&g_d), 0); /* mode 0 */
    assert_int_equal(write_exp(0x6060, 0, 10, 1), 0u);
    step(1);
    assert_int_equal(vd402_torque_permille(&g_d), 400);
    assert_int_equal(g_d.statusword, 0x1237u); /* bit 12: follows the command */
    assert_int_equal(read_exp(0x6077, 0), 400u);
    controlword(FJA_CO_402_CW_DISABLE_OPERATION);
    assert_int_equal(vd402_torque_permille(&g_d), 0);
}

static void test_vd402_max_torque_clips_without_fault(void **state)
{
    (void)state;
    drive_boot();
    assert_int_equal(write_exp(0x6072, 0, 1000, 2), 0u);
    to_operation_enabled();
    assert_int_equal(write_exp(0x6071, 0, (uint16_t)-1500, 2), 0u);
    for (int i = 0; i < 2000; ++i) {
        step(1);
    }
    assert_int_equal(vd402_torque_permille(&g_d), -1000);
    assert_int_equal(drive_state(), VD402_OPERATION_ENABLED);
    assert_true((g_d.statusword & 0x0800u) != 0u);
}

static void test_vd402_current_limit_held_too_long_is_over_current(void **state)
{
    (void)state;
    drive_boot();
    to_operation_enabled();
    assert_int_equal(write_exp(0x6071, 0, 2500, 2), 0u);
    for (int i = 0; i < 500; ++i) {
        step(1);
        assert_int_equal(g_out.n, 0);
    }
    assert_int_equal(vd402_torque_permille(&g_d), 2000); /* 0x6073 */
    assert_true((g_d.statusword & 0x0800u) != 0u);
    assert_int_equal(drive_state(), VD402_OPERATION_ENABLED);
    step(1); /* 501 ms at the limit */
    assert_int_equal(g_out.n, 1);
    assert_co_frame(g_out.frame[0], 0x080 + NODE, 0x10, 0x23, 0x03, 0, 0, 0, 0, 0);
    assert_int_equal(drive_state(), VD402_FAULT_REACTION_ACTIVE);
    assert_int_equal(vd402_torque_permille(&g_d), 0);
    step(1);
    assert_int_equal(drive_state(), VD402_FAULT);
    assert_int_equal(read_exp(0x603F, 0), 0x2310u);
}

static void test_vd402_current_limit_timer_restarts_below_the_limit(void **state)
{
    (void)state;
    drive_boot();
    to_operation_enabled();
    for (int k = 0; k < 4; ++k) {
        assert_int_equal(write_exp(0x6071, 0, 2500, 2), 0u);
        for (int i = 0; i < 400; ++i) {
            step(1);
        }
        assert_int_equal(write_exp(0x6071, 0, 2000, 2), 0u); /* at, not above, the limit */
        step(1);
    }
    assert_int_equal(drive_state(), VD402_OPERATION_ENABLED);
}

static void test_vd402_nmt_stop_while_enabled_is_a_fault(void **state)
{
    (void)state;
    drive_boot();
    nmt(FJA_CO_NMT_START, NODE);
    to_operation_enabled();
    nmt(FJA_CO_NMT_STOP, NODE);
    assert_int_equal(g_out.n, 1);
    assert_co_frame(g_out.frame[0], 0x080 + NODE, 0x00, 0x81, 0x11, 0, 0, 0, 0, 0);
    assert_int_equal(drive_state(), VD402_FAULT_REACTION_ACTIVE);
    assert_int_equal(g_d.nmt, VD402_NMT_STOPPED);
}

/* --- PDOs and SYNC --- */

static void test_vd402_no_pdo_before_operational(void **state)
{
    (void)state;
    drive_boot();
    sync_at(1, 2);
    assert_int_equal(g_out.n, 0);
    assert_int_equal(read_exp(0x6064, 0), 1u); /* latched all the same */
    rpdo(FJA_CO_402_CW_SHUTDOWN, 0);
    sync_at(1, 2);
    assert_int_equal(drive_state(), VD402_SWITCH_ON_DISABLED);
}

static void test_vd402_sync_latches_both_encoders_into_the_tpdos(void **state)
{
    (void)state;
    drive_boot();
    nmt(FJA_CO_NMT_START, NODE);
    sync_at(-123456, 9876); /* the statusword unchanged: TPDO1 alone */
    assert_int_equal(g_out.n, 1);
    assert_co_frame(g_out.frame[0], 0x180 + NODE, 0xC0, 0x1D, 0xFE, 0xFF, 0x94, 0x26, 0x00, 0x00);
    sync_at(7, -8);
    assert_int_equal(g_out.n, 1);
    assert_co_frame(g_out.frame[0], 0x180 + NODE, 0x07, 0x00, 0x00, 0x00, 0xF8, 0xFF, 0xFF, 0xFF);
}

static void test_vd402_statusword_tpdo_on_change_and_as_keep_alive(void **state)
{
    (void)state;
    drive_boot();
    assert_int_equal(write_exp(0x6060, 0, 10, 1), 0u);
    assert_int_equal(read_exp(0x1801, 2), 255u);
    assert_int_equal(read_exp(0x1801, 5), 100u);
    nmt(FJA_CO_NMT_START, NODE); /* sent on entering operational */
    assert_int_equal(g_out.n, 1);
    assert_co_frame(g_out.frame[0], 0x280 + NODE, 0x40, 0x02);
    for (int i = 0; i < 99; ++i) {
        sync_at(0, 0);
        assert_int_equal(g_out.n, 1); /* TPDO1 only */
        step(1);
        assert_int_equal(g_out.n, 0);
    }
    step(1); /* 100 ms unchanged: the keep-alive */
    assert_int_equal(g_out.n, 1);
    assert_co_frame(g_out.frame[0], 0x280 + NODE, 0x40, 0x02);
    rpdo(FJA_CO_402_CW_SHUTDOWN, 0);
    sync_at(3, 4); /* changed at this SYNC: TPDO2 first, then TPDO1 */
    assert_int_equal(g_out.n, 2);
    assert_co_frame(g_out.frame[0], 0x280 + NODE, 0x31, 0x02);
    assert_co_frame(g_out.frame[1], 0x180 + NODE, 0x03, 0x00, 0x00, 0x00, 0x04, 0x00, 0x00, 0x00);
    step(99);
    assert_int_equal(g_out.n, 0); /* the timer restarted at the change */
    /* a statusword changed by SDO goes out with the answer */
    assert_int_equal(write_exp(0x6040, 0, FJA_CO_402_CW_SWITCH_ON, 2), 0u);
    assert_int_equal(g_out.n, 2);
    assert_co_frame(g_out.frame[1], 0x280 + NODE, 0x33, 0x02);
    /* event timer 0: no keep-alive */
    nmt(FJA_CO_NMT_PRE_OPERATIONAL, NODE);
    assert_int_equal(write_exp(0x1801, 5, 0, 2), 0u);
    nmt(FJA_CO_NMT_START, NODE);
    assert_int_equal(g_out.n, 1);
    step(10000);
    assert_int_equal(g_out.n, 0);
    /* stopped: no keep-alive either */
    nmt(FJA_CO_NMT_PRE_OPERATIONAL, NODE);
    assert_int_equal(write_exp(0x1801, 5, 10, 2), 0u);
    nmt(FJA_CO_NMT_START, NODE);
    assert_int_equal(g_out.n, 1);
    nmt(FJA_CO_NMT_STOP, NODE);
    step(100);
    assert_int_equal(g_out.n, 0);
}

static void test_vd402_target_torque_applies_at_the_next_sync(void **state)
{
    (void)state;
    drive_boot();
    assert_int_equal(write_exp(0x6060, 0, 10, 1), 0u);
    nmt(FJA_CO_NMT_START, NODE);
    rpdo(FJA_CO_402_CW_SHUTDOWN, 0);
    assert_int_equal(drive_state(), VD402_SWITCH_ON_DISABLED); /* not yet */
    sync_at(0, 0);
    assert_int_equal(fja_co_402_decode(tpdo2_statusword()), FJA_CO_402_READY_TO_SWITCH_ON);
    rpdo(FJA_CO_402_CW_ENABLE_OPERATION, 0);
    sync_at(0, 0);
    assert_int_equal(fja_co_402_decode(tpdo2_statusword()), FJA_CO_402_OPERATION_ENABLED);
    rpdo(FJA_CO_402_CW_ENABLE_OPERATION, 321);
    step(1);
    assert_int_equal(vd402_torque_permille(&g_d), 0); /* received, not yet applied */
    sync_at(0, 0);
    assert_int_equal(vd402_torque_permille(&g_d), 321);
    rpdo(FJA_CO_402_CW_ENABLE_OPERATION, -42);
    rpdo(FJA_CO_402_CW_ENABLE_OPERATION, -43); /* the last one before the SYNC counts */
    assert_int_equal(vd402_torque_permille(&g_d), 321);
    sync_at(0, 0);
    assert_int_equal(vd402_torque_permille(&g_d), -43);
    sync_at(0, 0); /* no RPDO: the last value is kept */
    assert_int_equal(vd402_torque_permille(&g_d), -43);
    assert_int_equal(g_d.rpdo_rx, 4u);
}

static void test_vd402_event_driven_rpdo_applies_at_once(void **state)
{
    (void)state;
    drive_boot();
    assert_int_equal(write_exp(0x1400, 2, 255, 1), 0u);
    assert_int_equal(write_exp(0x6060, 0, 10, 1), 0u);
    nmt(FJA_CO_NMT_START, NODE);
    offer(CO_PFRAME(0x200 + NODE, (uint8_t)FJA_CO_402_CW_SHUTDOWN, 0x00, 0x00, 0x00));
    assert_int_equal(drive_state(), VD402_READY_TO_SWITCH_ON);
    assert_int_equal(g_out.n, 1); /* the new statusword at once */
    assert_int_equal(fja_co_402_decode(tpdo2_statusword()), FJA_CO_402_READY_TO_SWITCH_ON);
}

static void test_vd402_short_rpdo_is_dropped_with_emcy(void **state)
{
    (void)state;
    drive_boot();
    nmt(FJA_CO_NMT_START, NODE);
    offer(CO_PFRAME(0x200 + NODE, 0x06, 0x00, 0x10));
    assert_int_equal(g_out.n, 1);
    assert_co_frame(g_out.frame[0], 0x080 + NODE, 0x10, 0x82, 0x10, 0, 0, 0, 0, 0);
    sync_at(0, 0);
    assert_int_equal(drive_state(), VD402_SWITCH_ON_DISABLED);
    assert_int_equal(g_d.rpdo_bad, 1u);
}

static void test_vd402_tpdo_mapping_reconfigured_by_the_standard_procedure(void **state)
{
    (void)state;
    drive_boot();
    /* a valid PDO's mapping cannot change */
    assert_int_equal(write_exp(0x1A00, 0, 0, 1), FJA_CO_SDO_ABORT_DEVICE_STATE);
    assert_int_equal(write_exp(0x1800, 1, 0x80000185u, 4), 0u); /* 1: not valid */
    assert_int_equal(write_exp(0x1A00, 1, 0x60770010u, 4), FJA_CO_SDO_ABORT_DEVICE_STATE);
    assert_int_equal(write_exp(0x1A00, 0, 0, 1), 0u);           /* 2: sub 0 = 0 */
    assert_int_equal(write_exp(0x1A00, 1, 0x60410010u, 4), 0u); /* 3: entries */
    assert_int_equal(write_exp(0x1A00, 2, 0x60640020u, 4), 0u);
    assert_int_equal(write_exp(0x1A00, 3, 0x60E40120u, 4), 0u);
    assert_int_equal(write_exp(0x1A00, 0, 3, 1), FJA_CO_SDO_ABORT_MAP_LENGTH); /* 80 bits */
    assert_int_equal(read_exp(0x1A00, 0), 0u);
    assert_int_equal(write_exp(0x1A00, 3, 0x60770010u, 4), 0u);
    assert_int_equal(write_exp(0x1A00, 0, 3, 1), 0u);      /* 4: sub 0 = 3, 64 bits */
    assert_int_equal(write_exp(0x1800, 1, 0x185u, 4), 0u); /* 5: valid again */
    assert_int_equal(write_exp(0x1801, 2, 2, 1), 0u);      /* TPDO2 every 2nd SYNC */
    nmt(FJA_CO_NMT_START, NODE);
    assert_int_equal(g_out.n, 0); /* no event-driven TPDO left */
    /* in operational the mapping is refused */
    assert_int_equal(write_exp(0x1A01, 0, 0, 1), FJA_CO_SDO_ABORT_DEVICE_STATE);
    sync_at(0x01020304, 5);
    assert_int_equal(g_out.n, 1);
    assert_co_frame(g_out.frame[0], 0x180 + NODE, 0x40, 0x02, 0x04, 0x03, 0x02, 0x01, 0x00, 0x00);
    sync_at(0, 6);
    assert_int_equal(g_out.n, 2);
    assert_co_frame(g_out.frame[1], 0x280 + NODE, 0x40, 0x02);
}

static void test_vd402_mapping_refuses_what_cannot_be_mapped(void **state)
{
    (void)state;
    drive_boot();
    assert_int_equal(write_exp(0x1800, 1, 0x80000185u, 4), 0u);
    assert_int_equal(write_exp(0x1A00, 0, 0, 1), 0u);
    assert_int_equal(write_exp(0x1A00, 1, 0x60760020u, 4), FJA_CO_SDO_ABORT_NOT_MAPPABLE);
    assert_int_equal(write_exp(0x1A00, 1, 0x60710010u, 4), FJA_CO_SDO_ABORT_NOT_MAPPABLE);
    assert_int_equal(write_exp(0x1A00, 1, 0x60410020u, 4), FJA_CO_SDO_ABORT_NOT_MAPPABLE);
    assert_int_equal(write_exp(0x1A00, 1, 0x70000010u, 4), FJA_CO_SDO_ABORT_NO_OBJECT);
    assert_int_equal(write_exp(0x1A00, 1, 0x60E40220u, 4), FJA_CO_SDO_ABORT_NO_SUBINDEX);
    assert_int_equal(write_exp(0x1A00, 0, 9, 1), FJA_CO_SDO_ABORT_VALUE_RANGE);
    assert_int_equal(write_exp(0x1A00, 0, 3, 1), FJA_CO_SDO_ABORT_NOT_MAPPABLE); /* empty */
    /* an RPDO takes only what it may write */
    assert_int_equal(write_exp(0x1400, 1, 0x80000205u, 4), 0u);
    assert_int_equal(write_exp(0x1600, 0, 0, 1), 0u);
    assert_int_equal(write_exp(0x1600, 1, 0x60410010u, 4), FJA_CO_SDO_ABORT_NOT_MAPPABLE);
    assert_int_equal(write_exp(0x1600, 1, 0x60600008u, 4), 0u);
    /* a valid PDO's identifier changes only through not valid */
    assert_int_equal(write_exp(0x1801, 1, 0x286u, 4), FJA_CO_SDO_ABORT_VALUE_RANGE);
    assert_int_equal(write_exp(0x1801, 2, 0, 1), FJA_CO_SDO_ABORT_VALUE_RANGE);
    assert_int_equal(write_exp(0x1801, 2, 241, 1), FJA_CO_SDO_ABORT_VALUE_RANGE);
    assert_int_equal(write_exp(0x1801, 2, 252, 1), FJA_CO_SDO_ABORT_VALUE_RANGE); /* RTR */
    assert_int_equal(write_exp(0x1801, 2, 254, 1), 0u);
    assert_int_equal(write_exp(0x1801, 3, 10, 2), FJA_CO_SDO_ABORT_NO_SUBINDEX); /* no inhibit */
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_vd402_ignores_everything_before_boot),
        cmocka_unit_test(test_vd402_init_refuses_bad_configuration),
        cmocka_unit_test(test_vd402_boots_to_preoperational_and_follows_nmt),
        cmocka_unit_test(test_vd402_reset_communication_restores_comm_objects_only),
        cmocka_unit_test(test_vd402_reset_node_restores_every_object),
        cmocka_unit_test(test_vd402_heartbeat_every_period_with_the_nmt_state),
        cmocka_unit_test(test_vd402_every_device_transition),
        cmocka_unit_test(test_vd402_statusword_decodes_as_the_master_reads_it),
        cmocka_unit_test(test_vd402_fault_reaction_fault_and_reset_on_rising_edge),
        cmocka_unit_test(test_vd402_emcy_on_fault_and_on_its_reset),
        cmocka_unit_test(test_vd402_quick_stop_ramps_then_switch_on_disabled),
        cmocka_unit_test(test_vd402_quick_stop_option_5_stays_and_reenables),
        cmocka_unit_test(test_vd402_quick_stop_option_0_cuts_the_torque),
        cmocka_unit_test(test_vd402_no_torque_outside_operation_enabled_or_cst),
        cmocka_unit_test(test_vd402_max_torque_clips_without_fault),
        cmocka_unit_test(test_vd402_current_limit_held_too_long_is_over_current),
        cmocka_unit_test(test_vd402_current_limit_timer_restarts_below_the_limit),
        cmocka_unit_test(test_vd402_nmt_stop_while_enabled_is_a_fault),
        cmocka_unit_test(test_vd402_no_pdo_before_operational),
        cmocka_unit_test(test_vd402_sync_latches_both_encoders_into_the_tpdos),
        cmocka_unit_test(test_vd402_statusword_tpdo_on_change_and_as_keep_alive),
        cmocka_unit_test(test_vd402_target_torque_applies_at_the_next_sync),
        cmocka_unit_test(test_vd402_event_driven_rpdo_applies_at_once),
        cmocka_unit_test(test_vd402_short_rpdo_is_dropped_with_emcy),
        cmocka_unit_test(test_vd402_tpdo_mapping_reconfigured_by_the_standard_procedure),
        cmocka_unit_test(test_vd402_mapping_refuses_what_cannot_be_mapped),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
