// SPDX-License-Identifier: Apache-2.0
/*
 * test_co_402.c - the CiA 402 power state machine of fja_co_402.h: the
 * statusword decoded for every state, the controlword the master sends for
 * every transition it makes, the faults it names, the fault reset only on
 * CLEAR_FAULT and the quick stop.  Statuswords are as drives report them
 * (bit 9 remote, bit 4 voltage enabled, bit 7 warning where noted).
 */
#include "co_test_util.h"

#include "fja_co_402.h"
#include "fja_err.h"

/* Recorded statuswords. */
#define SW_NOT_READY      0x0000u
#define SW_SOD            0x0250u
#define SW_READY          0x0231u
#define SW_SWITCHED_ON    0x0233u
#define SW_ENABLED        0x0237u
#define SW_QUICK_STOP     0x0217u
#define SW_FAULT_REACTION 0x021Fu
#define SW_FAULT          0x0218u

#define TIMEOUT_MS 100u

static fja_co_402_master_t master(fja_co_402_state_t hold)
{
    fja_co_402_master_t m;
    const fja_co_402_cfg_t cfg = {.hold = hold, .transition_timeout_ms = TIMEOUT_MS};
    assert_int_equal(fja_co_402_init(&m, &cfg), FJA_OK);
    return m;
}

static fja_co_402_out_t step(fja_co_402_master_t *m, uint16_t sw)
{
    fja_co_402_out_t out;
    memset(&out, 0xAA, sizeof out);
    fja_co_402_step(m, sw, 1u, &out);
    return out;
}

/* Bring a fresh master (goal ENABLE) to operation enabled. */
static void enable(fja_co_402_master_t *m)
{
    assert_int_equal(fja_co_402_set_goal(m, FJA_CO_402_GOAL_ENABLE), FJA_OK);
    assert_int_equal(step(m, SW_SOD).controlword, 0x06);
    assert_int_equal(step(m, SW_READY).controlword, 0x07);
    assert_int_equal(step(m, SW_SWITCHED_ON).controlword, 0x0F);
    fja_co_402_out_t o = step(m, SW_ENABLED);
    assert_int_equal(o.controlword, 0x0F);
    assert_true(o.enabled);
}

/* ---- statusword --------------------------------------------------------------------------- */

static void test_402_statusword_decodes_every_state(void **state)
{
    (void)state;
    static const struct {
        uint16_t sw;
        fja_co_402_state_t st;
    } table[] = {
        {0x0000u, FJA_CO_402_NOT_READY},
        {0x0010u, FJA_CO_402_NOT_READY},
        {0x0250u, FJA_CO_402_SWITCH_ON_DISABLED},
        {0x0040u, FJA_CO_402_SWITCH_ON_DISABLED},
        {0x0270u, FJA_CO_402_SWITCH_ON_DISABLED}, /* bit 5 is not in its mask */
        {0x0231u, FJA_CO_402_READY_TO_SWITCH_ON},
        {0x0221u, FJA_CO_402_READY_TO_SWITCH_ON},
        {0x02B1u, FJA_CO_402_READY_TO_SWITCH_ON}, /* with warning */
        {0x0233u, FJA_CO_402_SWITCHED_ON},
        {0x0237u, FJA_CO_402_OPERATION_ENABLED},
        {0x1637u, FJA_CO_402_OPERATION_ENABLED}, /* target reached, mode bits */
        {0x0217u, FJA_CO_402_QUICK_STOP_ACTIVE},
        {0x0007u, FJA_CO_402_QUICK_STOP_ACTIVE},
        {0x021Fu, FJA_CO_402_FAULT_REACTION_ACTIVE},
        {0x023Fu, FJA_CO_402_FAULT_REACTION_ACTIVE},
        {0x0218u, FJA_CO_402_FAULT},
        {0x0008u, FJA_CO_402_FAULT},
        {0x0238u, FJA_CO_402_FAULT},
        {0x0001u, FJA_CO_402_INVALID},
        {0x0061u, FJA_CO_402_INVALID}, /* switch on disabled and ready together */
        {0x0047u, FJA_CO_402_INVALID},
        {0x0003u, FJA_CO_402_INVALID},
    };
    for (size_t i = 0; i < sizeof table / sizeof table[0]; ++i) {
        assert_int_equal(fja_co_402_decode(table[i].sw), table[i].st);
    }
    assert_string_equal(fja_co_402_state_name(FJA_CO_402_NOT_READY), "not ready to switch on");
    assert_string_equal(fja_co_402_state_name(FJA_CO_402_SWITCH_ON_DISABLED), "switch on disabled");
    assert_string_equal(fja_co_402_state_name(FJA_CO_402_READY_TO_SWITCH_ON), "ready to switch on");
    assert_string_equal(fja_co_402_state_name(FJA_CO_402_SWITCHED_ON), "switched on");
    assert_string_equal(fja_co_402_state_name(FJA_CO_402_OPERATION_ENABLED), "operation enabled");
    assert_string_equal(fja_co_402_state_name(FJA_CO_402_QUICK_STOP_ACTIVE), "quick stop active");
    assert_string_equal(fja_co_402_state_name(FJA_CO_402_FAULT_REACTION_ACTIVE),
                        "fault reaction active");
    assert_string_equal(fja_co_402_state_name(FJA_CO_402_FAULT), "fault");
}

static void test_402_controlword_commands(void **state)
{
    (void)state;
    assert_int_equal(FJA_CO_402_CW_SHUTDOWN, 0x06);
    assert_int_equal(FJA_CO_402_CW_SWITCH_ON, 0x07);
    assert_int_equal(FJA_CO_402_CW_ENABLE_OPERATION, 0x0F);
    assert_int_equal(FJA_CO_402_CW_DISABLE_VOLTAGE, 0x00);
    assert_int_equal(FJA_CO_402_CW_QUICK_STOP, 0x02);
    assert_int_equal(FJA_CO_402_CW_DISABLE_OPERATION, 0x07);
    assert_int_equal(FJA_CO_402_CW_FAULT_RESET, 0x80);
}

/* ---- configuration ----------------------------------------------------------------------- */

static void test_402_init_and_goal_reject_bad_values(void **state)
{
    (void)state;
    fja_co_402_master_t m;
    fja_co_402_cfg_t cfg = {.hold = FJA_CO_402_OPERATION_ENABLED, .transition_timeout_ms = 1u};
    assert_int_equal(fja_co_402_init(&m, &cfg), FJA_ERR_RANGE);
    cfg.hold = FJA_CO_402_FAULT;
    assert_int_equal(fja_co_402_init(&m, &cfg), FJA_ERR_RANGE);
    cfg.hold = FJA_CO_402_READY_TO_SWITCH_ON;
    cfg.transition_timeout_ms = 0u;
    assert_int_equal(fja_co_402_init(&m, &cfg), FJA_ERR_RANGE);
    assert_int_equal(fja_co_402_init(NULL, &cfg), FJA_ERR_NULL);
    m = master(FJA_CO_402_READY_TO_SWITCH_ON);
    assert_int_equal(fja_co_402_set_goal(&m, (fja_co_402_goal_t)9), FJA_ERR_RANGE);
    assert_int_equal(m.goal, FJA_CO_402_GOAL_DISABLE);
}

/* ---- every transition the master commands --------------------------------------------------- */

static void test_402_master_command_for_every_state_and_goal(void **state)
{
    (void)state;
    /* Columns: goal ENABLE, DISABLE holding ready (default), DISABLE holding switched on,
     * DISABLE holding switch on disabled, QUICK_STOP.  CiA 402 transition numbers in the
     * comments. */
    static const struct {
        uint16_t sw;
        uint16_t cw[5];
    } table[] = {
        {SW_NOT_READY, {0x00, 0x00, 0x00, 0x00, 0x00}},
        {SW_SOD, {0x06 /* 2 */, 0x06 /* 2 */, 0x06 /* 2 */, 0x00, 0x02}},
        {SW_READY, {0x07 /* 3 */, 0x06, 0x07 /* 3 */, 0x00 /* 7 */, 0x02 /* 7 */}},
        {SW_SWITCHED_ON, {0x0F /* 4 */, 0x06 /* 6 */, 0x07, 0x00 /* 10 */, 0x02 /* 10 */}},
        {SW_ENABLED, {0x0F, 0x06 /* 8 */, 0x07 /* 5 */, 0x00 /* 9 */, 0x02 /* 11 */}},
        {SW_QUICK_STOP, {0x00 /* 12 */, 0x00 /* 12 */, 0x00, 0x00, 0x02}},
    };
    const fja_co_402_state_t hold[5] = {
        FJA_CO_402_READY_TO_SWITCH_ON, FJA_CO_402_READY_TO_SWITCH_ON, FJA_CO_402_SWITCHED_ON,
        FJA_CO_402_SWITCH_ON_DISABLED, FJA_CO_402_READY_TO_SWITCH_ON};
    const fja_co_402_goal_t goal[5] = {FJA_CO_402_GOAL_ENABLE, FJA_CO_402_GOAL_DISABLE,
                                       FJA_CO_402_GOAL_DISABLE, FJA_CO_402_GOAL_DISABLE,
                                       FJA_CO_402_GOAL_QUICK_STOP};
    for (size_t r = 0; r < sizeof table / sizeof table[0]; ++r) {
        for (size_t c = 0; c < 5u; ++c) {
            fja_co_402_master_t m = master(hold[c]);
            assert_int_equal(fja_co_402_set_goal(&m, goal[c]), FJA_OK);
            fja_co_402_out_t o = step(&m, table[r].sw);
            if (o.controlword != table[r].cw[c]) {
                fail_msg("sw 0x%04X column %zu: controlword 0x%02X, want 0x%02X", table[r].sw, c,
                         o.controlword, table[r].cw[c]);
            }
            assert_int_equal(o.fault, FJA_CO_402_FAULT_NONE);
            assert_false(o.fault_event);
            assert_int_equal(o.enabled, goal[c] == FJA_CO_402_GOAL_ENABLE && r == 4u);
        }
    }
}

static void test_402_enable_from_switch_on_disabled(void **state)
{
    (void)state;
    fja_co_402_master_t m = master(FJA_CO_402_READY_TO_SWITCH_ON);
    /* Before ENABLE the master holds ready to switch on. */
    fja_co_402_out_t o = step(&m, SW_SOD);
    assert_int_equal(o.controlword, 0x06);
    o = step(&m, SW_READY);
    assert_int_equal(o.controlword, 0x06);
    assert_false(o.enabled);
    assert_int_equal(fja_co_402_set_goal(&m, FJA_CO_402_GOAL_ENABLE), FJA_OK);
    o = step(&m, SW_READY);
    assert_int_equal(o.controlword, 0x07);
    assert_false(o.enabled);
    /* The drive may take several cycles per transition. */
    o = step(&m, SW_READY);
    assert_int_equal(o.controlword, 0x07);
    o = step(&m, SW_SWITCHED_ON);
    assert_int_equal(o.controlword, 0x0F);
    assert_false(o.enabled);
    o = step(&m, SW_ENABLED);
    assert_int_equal(o.controlword, 0x0F);
    assert_true(o.enabled);
    assert_int_equal(o.state, FJA_CO_402_OPERATION_ENABLED);
    /* Staying enabled for long is no timeout. */
    for (int i = 0; i < 1000; ++i) {
        o = step(&m, SW_ENABLED);
        assert_true(o.enabled);
        assert_int_equal(o.fault, FJA_CO_402_FAULT_NONE);
    }
}

static void test_402_disable_leaves_operation_enabled_without_fault(void **state)
{
    (void)state;
    fja_co_402_master_t m = master(FJA_CO_402_READY_TO_SWITCH_ON);
    enable(&m);
    assert_int_equal(fja_co_402_set_goal(&m, FJA_CO_402_GOAL_DISABLE), FJA_OK);
    fja_co_402_out_t o = step(&m, SW_ENABLED);
    assert_int_equal(o.controlword, 0x06); /* shutdown: transition 8 */
    assert_false(o.enabled);
    o = step(&m, SW_READY);
    assert_int_equal(o.controlword, 0x06);
    assert_int_equal(o.fault, FJA_CO_402_FAULT_NONE);
    /* Enable again. */
    assert_int_equal(fja_co_402_set_goal(&m, FJA_CO_402_GOAL_ENABLE), FJA_OK);
    assert_int_equal(step(&m, SW_READY).controlword, 0x07);
}

static void test_402_disable_holding_switched_on_uses_disable_operation(void **state)
{
    (void)state;
    fja_co_402_master_t m = master(FJA_CO_402_SWITCHED_ON);
    enable(&m);
    assert_int_equal(fja_co_402_set_goal(&m, FJA_CO_402_GOAL_DISABLE), FJA_OK);
    fja_co_402_out_t o = step(&m, SW_ENABLED);
    assert_int_equal(o.controlword, 0x07); /* disable operation: transition 5 */
    assert_false(o.enabled);
    o = step(&m, SW_SWITCHED_ON);
    assert_int_equal(o.controlword, 0x07);
    assert_int_equal(o.fault, FJA_CO_402_FAULT_NONE);
}

static void test_402_quick_stop_on_request(void **state)
{
    (void)state;
    fja_co_402_master_t m = master(FJA_CO_402_READY_TO_SWITCH_ON);
    enable(&m);
    assert_int_equal(fja_co_402_set_goal(&m, FJA_CO_402_GOAL_QUICK_STOP), FJA_OK);
    fja_co_402_out_t o = step(&m, SW_ENABLED);
    assert_int_equal(o.controlword, 0x02); /* transition 11 */
    assert_false(o.enabled);
    o = step(&m, SW_QUICK_STOP);
    assert_int_equal(o.controlword, 0x02); /* held while the drive stops */
    assert_int_equal(o.fault, FJA_CO_402_FAULT_NONE);
    /* The drive ends the quick stop in switch on disabled (transition 12). */
    o = step(&m, SW_SOD);
    assert_int_equal(o.controlword, 0x02);
    assert_int_equal(o.fault, FJA_CO_402_FAULT_NONE);
    /* ENABLE again climbs from switch on disabled. */
    assert_int_equal(fja_co_402_set_goal(&m, FJA_CO_402_GOAL_ENABLE), FJA_OK);
    assert_int_equal(step(&m, SW_SOD).controlword, 0x06);
}

static void test_402_enable_from_quick_stop_active_goes_through_disable_voltage(void **state)
{
    (void)state;
    fja_co_402_master_t m = master(FJA_CO_402_READY_TO_SWITCH_ON);
    assert_int_equal(fja_co_402_set_goal(&m, FJA_CO_402_GOAL_ENABLE), FJA_OK);
    fja_co_402_out_t o = step(&m, SW_QUICK_STOP);
    assert_int_equal(o.controlword, 0x00);
    assert_int_equal(o.fault, FJA_CO_402_FAULT_NONE); /* it was never enabled */
    assert_int_equal(step(&m, SW_SOD).controlword, 0x06);
}

/* ---- unexpected exits from operation enabled ---------------------------------------------- */

static void test_402_unexpected_quick_stop_is_a_named_fault(void **state)
{
    (void)state;
    fja_co_402_master_t m = master(FJA_CO_402_READY_TO_SWITCH_ON);
    enable(&m);
    fja_co_402_out_t o = step(&m, SW_QUICK_STOP);
    assert_true(o.fault_event);
    assert_int_equal(o.fault, FJA_CO_402_FAULT_QUICK_STOP);
    assert_string_equal(fja_co_402_fault_name(o.fault),
                        "drive left operation enabled: quick stop active");
    assert_false(o.enabled);
    assert_int_equal(o.controlword, 0x00);
    o = step(&m, SW_SOD);
    assert_false(o.fault_event); /* reported once */
    assert_int_equal(o.fault, FJA_CO_402_FAULT_QUICK_STOP);
    assert_int_equal(o.controlword, 0x06);
    /* Latched: ENABLE is refused until CLEAR_FAULT. */
    assert_int_equal(fja_co_402_set_goal(&m, FJA_CO_402_GOAL_ENABLE), FJA_ERR_STATE);
    assert_int_equal(step(&m, SW_READY).controlword, 0x06);
    assert_int_equal(fja_co_402_clear_fault(&m), FJA_OK);
    o = step(&m, SW_READY);
    assert_int_equal(o.fault, FJA_CO_402_FAULT_NONE);
    assert_int_equal(o.controlword, 0x06); /* goal DISABLE: no re-enable on its own */
    assert_int_equal(fja_co_402_set_goal(&m, FJA_CO_402_GOAL_ENABLE), FJA_OK);
    assert_int_equal(step(&m, SW_READY).controlword, 0x07);
}

static void test_402_unexpected_drop_to_a_lower_state_is_a_named_fault(void **state)
{
    (void)state;
    const uint16_t lower[4] = {SW_SWITCHED_ON, SW_READY, SW_SOD, SW_NOT_READY};
    for (int i = 0; i < 4; ++i) {
        fja_co_402_master_t m = master(FJA_CO_402_READY_TO_SWITCH_ON);
        enable(&m);
        fja_co_402_out_t o = step(&m, lower[i]);
        assert_true(o.fault_event);
        assert_int_equal(o.fault, FJA_CO_402_FAULT_LEFT_ENABLED);
        assert_string_equal(fja_co_402_fault_name(o.fault), "drive left operation enabled");
        assert_false(o.enabled);
        assert_int_not_equal(o.controlword, 0x0F);
    }
}

static void test_402_invalid_statusword_is_a_named_fault(void **state)
{
    (void)state;
    fja_co_402_master_t m = master(FJA_CO_402_READY_TO_SWITCH_ON);
    enable(&m);
    fja_co_402_out_t o = step(&m, 0x0061u);
    assert_true(o.fault_event);
    assert_int_equal(o.fault, FJA_CO_402_FAULT_STATUSWORD);
    assert_int_equal(o.controlword, 0x00);
    assert_false(o.enabled);
    /* Also when not enabled. */
    m = master(FJA_CO_402_READY_TO_SWITCH_ON);
    o = step(&m, 0x0001u);
    assert_int_equal(o.fault, FJA_CO_402_FAULT_STATUSWORD);
    assert_string_equal(fja_co_402_fault_name(o.fault), "invalid statusword");
}

/* ---- drive fault and fault reset ---------------------------------------------------------- */

static void test_402_drive_fault_while_enabled_and_reset_only_on_clear_fault(void **state)
{
    (void)state;
    fja_co_402_master_t m = master(FJA_CO_402_READY_TO_SWITCH_ON);
    enable(&m);
    /* Transition 13: fault reaction active. */
    fja_co_402_out_t o = step(&m, SW_FAULT_REACTION);
    assert_true(o.fault_event);
    assert_int_equal(o.fault, FJA_CO_402_FAULT_DRIVE);
    assert_string_equal(fja_co_402_fault_name(o.fault), "drive in fault");
    assert_int_equal(o.state, FJA_CO_402_FAULT_REACTION_ACTIVE);
    assert_int_equal(o.controlword, 0x00);
    assert_false(o.enabled);
    /* Transition 14: fault.  No fault reset, however long it stays. */
    for (int i = 0; i < 1000; ++i) {
        o = step(&m, SW_FAULT);
        assert_int_equal(o.controlword, 0x00);
        assert_false(o.fault_event);
        assert_int_equal(o.fault, FJA_CO_402_FAULT_DRIVE);
    }
    assert_int_equal(fja_co_402_set_goal(&m, FJA_CO_402_GOAL_ENABLE), FJA_ERR_STATE);
    /* CLEAR_FAULT: the rising edge of bit 7 (the step before it had bit 7 clear). */
    assert_int_equal(fja_co_402_clear_fault(&m), FJA_OK);
    o = step(&m, SW_FAULT);
    assert_int_equal(o.controlword, 0x80);
    assert_int_equal(o.fault, FJA_CO_402_FAULT_DRIVE); /* until the drive leaves fault */
    o = step(&m, SW_FAULT);
    assert_int_equal(o.controlword, 0x80); /* held */
    /* Transition 15: switch on disabled. */
    o = step(&m, SW_SOD);
    assert_int_equal(o.fault, FJA_CO_402_FAULT_NONE);
    assert_false(o.fault_event);
    assert_int_equal(o.controlword, 0x06); /* bit 7 dropped, goal DISABLE */
    assert_false(o.enabled);
    /* And enable again. */
    assert_int_equal(fja_co_402_set_goal(&m, FJA_CO_402_GOAL_ENABLE), FJA_OK);
    assert_int_equal(step(&m, SW_SOD).controlword, 0x06);
    assert_int_equal(step(&m, SW_READY).controlword, 0x07);
    assert_int_equal(step(&m, SW_SWITCHED_ON).controlword, 0x0F);
    assert_true(step(&m, SW_ENABLED).enabled);
}

static void test_402_clear_fault_waits_for_fault_reaction_to_end(void **state)
{
    (void)state;
    fja_co_402_master_t m = master(FJA_CO_402_READY_TO_SWITCH_ON);
    fja_co_402_out_t o = step(&m, SW_FAULT_REACTION);
    assert_int_equal(o.fault, FJA_CO_402_FAULT_DRIVE);
    assert_true(o.fault_event); /* reported with no goal ENABLE too */
    assert_int_equal(fja_co_402_clear_fault(&m), FJA_OK);
    /* No reset during fault reaction, however long (no timeout counted). */
    for (unsigned i = 0; i < 2u * TIMEOUT_MS; ++i) {
        o = step(&m, SW_FAULT_REACTION);
        assert_int_equal(o.controlword, 0x00);
    }
    o = step(&m, SW_FAULT);
    assert_int_equal(o.controlword, 0x80);
    assert_int_equal(o.fault, FJA_CO_402_FAULT_DRIVE);
    o = step(&m, SW_SOD);
    assert_int_equal(o.fault, FJA_CO_402_FAULT_NONE);
}

static void test_402_fault_reset_that_does_not_take(void **state)
{
    (void)state;
    fja_co_402_master_t m = master(FJA_CO_402_READY_TO_SWITCH_ON);
    step(&m, SW_FAULT);
    assert_int_equal(fja_co_402_clear_fault(&m), FJA_OK);
    fja_co_402_out_t o;
    for (unsigned i = 1; i < TIMEOUT_MS; ++i) {
        o = step(&m, SW_FAULT);
        assert_int_equal(o.controlword, 0x80);
    }
    o = step(&m, SW_FAULT);
    assert_true(o.fault_event);
    assert_int_equal(o.fault, FJA_CO_402_FAULT_RESET_FAILED);
    assert_string_equal(fja_co_402_fault_name(o.fault), "drive still in fault after fault reset");
    assert_int_equal(o.controlword, 0x00);
    o = step(&m, SW_FAULT);
    assert_int_equal(o.controlword, 0x00); /* no more resets without CLEAR_FAULT */
    /* A second CLEAR_FAULT gives a new rising edge. */
    assert_int_equal(fja_co_402_clear_fault(&m), FJA_OK);
    assert_int_equal(step(&m, SW_FAULT).controlword, 0x80);
    assert_int_equal(step(&m, SW_SOD).fault, FJA_CO_402_FAULT_NONE);
}

static void test_402_clear_fault_without_a_fault_changes_nothing_but_the_goal(void **state)
{
    (void)state;
    fja_co_402_master_t m = master(FJA_CO_402_READY_TO_SWITCH_ON);
    enable(&m);
    assert_int_equal(fja_co_402_clear_fault(&m), FJA_OK);
    fja_co_402_out_t o = step(&m, SW_ENABLED);
    assert_int_equal(o.controlword, 0x06); /* CLEAR_FAULT leaves the goal DISABLE */
    assert_false(o.fault_event);
    assert_int_equal(o.fault, FJA_CO_402_FAULT_NONE);
}

/* ---- timeouts ---------------------------------------------------------------------------- */

static void test_402_enable_timeout(void **state)
{
    (void)state;
    fja_co_402_master_t m = master(FJA_CO_402_READY_TO_SWITCH_ON);
    assert_int_equal(fja_co_402_set_goal(&m, FJA_CO_402_GOAL_ENABLE), FJA_OK);
    fja_co_402_out_t o;
    for (unsigned i = 1; i < TIMEOUT_MS; ++i) {
        o = step(&m, SW_SOD); /* the drive does not follow shutdown */
        assert_int_equal(o.controlword, 0x06);
        assert_int_equal(o.fault, FJA_CO_402_FAULT_NONE);
    }
    o = step(&m, SW_SOD);
    assert_true(o.fault_event);
    assert_int_equal(o.fault, FJA_CO_402_FAULT_ENABLE_TIMEOUT);
    assert_string_equal(fja_co_402_fault_name(o.fault), "operation enabled not reached in time");
    assert_int_equal(m.goal, FJA_CO_402_GOAL_DISABLE);
}

static void test_402_disable_timeout(void **state)
{
    (void)state;
    fja_co_402_master_t m = master(FJA_CO_402_READY_TO_SWITCH_ON);
    enable(&m);
    assert_int_equal(fja_co_402_set_goal(&m, FJA_CO_402_GOAL_DISABLE), FJA_OK);
    fja_co_402_out_t o;
    for (unsigned i = 1; i < TIMEOUT_MS; ++i) {
        o = step(&m, SW_ENABLED); /* the drive ignores shutdown */
        assert_int_equal(o.controlword, 0x06);
        assert_false(o.enabled);
        assert_int_equal(o.fault, FJA_CO_402_FAULT_NONE);
    }
    o = step(&m, SW_ENABLED);
    assert_true(o.fault_event);
    assert_int_equal(o.fault, FJA_CO_402_FAULT_DISABLE_TIMEOUT);
    assert_string_equal(fja_co_402_fault_name(o.fault),
                        "drive still operation enabled after disable");
}

/* ---- against a drive model --------------------------------------------------------------- */

/* A minimal CiA 402 drive for the closed loop below, written from the
 * transition table: it follows the controlword one transition per cycle. */
static fja_co_402_state_t drive_next(fja_co_402_state_t s, uint16_t cw)
{
    const bool fault_reset = (cw & 0x80u) != 0u;
    const unsigned c = cw & 0x0Fu;
    const bool disable_voltage = (c & 0x02u) == 0u;
    const bool quick_stop = (c & 0x06u) == 0x02u;
    const bool shutdown = (c & 0x07u) == 0x06u;
    const bool switch_on = (c & 0x0Fu) == 0x07u || (c & 0x0Fu) == 0x0Fu;
    const bool enable_op = c == 0x0Fu;
    switch (s) {
    case FJA_CO_402_SWITCH_ON_DISABLED:
        return shutdown ? FJA_CO_402_READY_TO_SWITCH_ON : s;
    case FJA_CO_402_READY_TO_SWITCH_ON:
        if (disable_voltage || quick_stop) {
            return FJA_CO_402_SWITCH_ON_DISABLED;
        }
        return switch_on ? FJA_CO_402_SWITCHED_ON : s;
    case FJA_CO_402_SWITCHED_ON:
        if (disable_voltage || quick_stop) {
            return FJA_CO_402_SWITCH_ON_DISABLED;
        }
        if (shutdown) {
            return FJA_CO_402_READY_TO_SWITCH_ON;
        }
        return enable_op ? FJA_CO_402_OPERATION_ENABLED : s;
    case FJA_CO_402_OPERATION_ENABLED:
        if (quick_stop) {
            return FJA_CO_402_QUICK_STOP_ACTIVE;
        }
        if (disable_voltage) {
            return FJA_CO_402_SWITCH_ON_DISABLED;
        }
        if (shutdown) {
            return FJA_CO_402_READY_TO_SWITCH_ON;
        }
        return (c == 0x07u) ? FJA_CO_402_SWITCHED_ON : s;
    case FJA_CO_402_QUICK_STOP_ACTIVE:
        return disable_voltage ? FJA_CO_402_SWITCH_ON_DISABLED : s;
    case FJA_CO_402_FAULT:
        return fault_reset ? FJA_CO_402_SWITCH_ON_DISABLED : s;
    default:
        return s;
    }
}

static uint16_t drive_sw(fja_co_402_state_t s)
{
    switch (s) {
    case FJA_CO_402_SWITCH_ON_DISABLED:
        return SW_SOD;
    case FJA_CO_402_READY_TO_SWITCH_ON:
        return SW_READY;
    case FJA_CO_402_SWITCHED_ON:
        return SW_SWITCHED_ON;
    case FJA_CO_402_OPERATION_ENABLED:
        return SW_ENABLED;
    case FJA_CO_402_QUICK_STOP_ACTIVE:
        return SW_QUICK_STOP;
    case FJA_CO_402_FAULT:
        return SW_FAULT;
    default:
        return SW_NOT_READY;
    }
}

static void test_402_master_and_drive_model_enable_fault_reset_enable(void **state)
{
    (void)state;
    fja_co_402_master_t m = master(FJA_CO_402_READY_TO_SWITCH_ON);
    fja_co_402_state_t drive = FJA_CO_402_SWITCH_ON_DISABLED;
    fja_co_402_out_t o;
    assert_int_equal(fja_co_402_set_goal(&m, FJA_CO_402_GOAL_ENABLE), FJA_OK);
    int cycles = 0;
    do {
        o = step(&m, drive_sw(drive));
        drive = drive_next(drive, o.controlword);
        ++cycles;
    } while (!o.enabled && cycles < 20);
    assert_true(o.enabled);
    assert_int_equal(cycles, 4); /* 2, 3, 4, then read back */
    /* The drive faults. */
    drive = FJA_CO_402_FAULT;
    for (int i = 0; i < 10; ++i) {
        o = step(&m, drive_sw(drive));
        drive = drive_next(drive, o.controlword);
    }
    assert_int_equal(drive, FJA_CO_402_FAULT); /* never reset on its own */
    assert_int_equal(o.fault, FJA_CO_402_FAULT_DRIVE);
    assert_int_equal(fja_co_402_clear_fault(&m), FJA_OK);
    for (int i = 0; i < 4; ++i) {
        o = step(&m, drive_sw(drive));
        drive = drive_next(drive, o.controlword);
    }
    assert_int_equal(o.fault, FJA_CO_402_FAULT_NONE);
    assert_int_equal(drive, FJA_CO_402_READY_TO_SWITCH_ON); /* held there, DISABLE */
    assert_int_equal(fja_co_402_set_goal(&m, FJA_CO_402_GOAL_ENABLE), FJA_OK);
    for (int i = 0; i < 4; ++i) {
        o = step(&m, drive_sw(drive));
        drive = drive_next(drive, o.controlword);
    }
    assert_true(o.enabled);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_402_statusword_decodes_every_state),
        cmocka_unit_test(test_402_controlword_commands),
        cmocka_unit_test(test_402_init_and_goal_reject_bad_values),
        cmocka_unit_test(test_402_master_command_for_every_state_and_goal),
        cmocka_unit_test(test_402_enable_from_switch_on_disabled),
        cmocka_unit_test(test_402_disable_leaves_operation_enabled_without_fault),
        cmocka_unit_test(test_402_disable_holding_switched_on_uses_disable_operation),
        cmocka_unit_test(test_402_quick_stop_on_request),
        cmocka_unit_test(test_402_enable_from_quick_stop_active_goes_through_disable_voltage),
        cmocka_unit_test(test_402_unexpected_quick_stop_is_a_named_fault),
        cmocka_unit_test(test_402_unexpected_drop_to_a_lower_state_is_a_named_fault),
        cmocka_unit_test(test_402_invalid_statusword_is_a_named_fault),
        cmocka_unit_test(test_402_drive_fault_while_enabled_and_reset_only_on_clear_fault),
        cmocka_unit_test(test_402_clear_fault_waits_for_fault_reaction_to_end),
        cmocka_unit_test(test_402_fault_reset_that_does_not_take),
        cmocka_unit_test(test_402_clear_fault_without_a_fault_changes_nothing_but_the_goal),
        cmocka_unit_test(test_402_enable_timeout),
        cmocka_unit_test(test_402_disable_timeout),
        cmocka_unit_test(test_402_master_and_drive_model_enable_fault_reset_enable),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
