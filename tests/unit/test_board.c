// SPDX-License-Identifier: Apache-2.0
/*
 * test_board.c - the board's control tick (firmware/board/stm32f405/
 * fja_board.c: deadline, overrun fault, guard, watchdog) on the recording
 * HAL fake, and the clock tree (fja_board_clock.c) against an RCC model:
 * QEMU's netduinoplus2 does not model the RCC, so this is where the HSE
 * fault and the PLL settings are proven; and where the board's parameters
 * come from at boot and the window a save runs in (fja_board_params.c), on
 * the host flash model.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "fja_board.h"
#include "fja_board_clock.h"
#include "fja_board_joint.h"
#include "fja_board_params.h"
#include "fja_defaults.h"
#include "fja_flash_model.h"
#include "fja_hal_fake.h"

/* ---- the tick -------------------------------------------------------------- */

static uint32_t cycle_now;
static uint32_t step_cost; /* cycles one tick takes */
static uint32_t refreshes;

static uint32_t cycles(void *arg)
{
    (void)arg;
    return cycle_now + step_cost;
}

static void refresh(void *arg)
{
    (void)arg;
    refreshes++;
}

typedef struct {
    fja_app_cfg_t cfg;
    fja_app_t app;
    fja_hal_fake_t fake;
    fja_hal_t hw;
    fja_board_t board;
} rig_t;

static rig_t r;

static void tick(void)
{
    (void)fja_app_command(&r.app, &(fja_cmd_t){.kind = FJA_CMD_HEARTBEAT});
    fja_hal_fake_set_encoders(&r.fake, r.fake.motor.raw, r.fake.joint.raw);
    fja_board_tick(&r.board, cycle_now);
    cycle_now += 84000u;
}

static int setup(void **state)
{
    (void)state;
    memset(&r, 0, sizeof r);
    cycle_now = 0xFFFF0000u; /* the counter wraps during the run */
    step_cost = 1000u;
    refreshes = 0u;
    fja_app_cfg_default(&r.cfg);
    /* The fake's encoders stand still whatever the current: the DOB's
     * plausibility bound is raised out of reach so that only the board's
     * own faults appear here. */
    r.cfg.dob_max_nm = 1.0e6f;
    assert_int_equal(fja_app_init(&r.app, &r.cfg), 0);
    fja_hal_fake_init(&r.fake);
    fja_hal_fake_bind(&r.fake, &r.hw);
    const fja_board_cfg_t bc = {.cycles = cycles,
                                .budget_cycles = 84000u,
                                .watchdog_refresh = refresh,
                                .overrun_limit = 3u};
    assert_int_equal(fja_board_init(&r.board, &bc, &r.app, &r.hw), FJA_OK);
    assert_int_equal(fja_app_command(&r.app, &(fja_cmd_t){.kind = FJA_CMD_SET_MODE,
                                                          .mode = FJA_MODE_ZERO_TORQUE}),
                     0);
    return 0;
}

static void test_ticks_on_time_refresh_the_watchdog_and_count_nothing(void **state)
{
    (void)state;
    for (int i = 0; i < 100; i++) {
        tick();
    }
    assert_int_equal(refreshes, 100u);
    assert_int_equal(fja_app_telemetry(&r.app)->fault_code, FJA_FAULT_NONE);
    assert_int_equal(r.board.overruns, 0u);
    assert_false(r.board.overrun_fault);
    assert_int_equal(r.board.last_cycles, 1000u);
    assert_false(r.fake.last_fault_output);
}

static void test_isolated_misses_are_counted_but_do_not_fault(void **state)
{
    (void)state;
    for (int i = 0; i < 5000; i++) {
        step_cost = (i % 1500 == 0) ? 90000u : 1000u; /* one miss every 1.5 s */
        tick();
    }
    assert_int_equal(r.board.overruns, 4u);
    assert_false(r.board.overrun_fault);
    assert_int_equal(r.board.max_cycles, 90000u);
}

static void test_repeated_misses_latch_the_fault_and_zero_the_current(void **state)
{
    (void)state;
    for (int i = 0; i < 10; i++) {
        tick();
    }
    step_cost = 90000u;
    tick();
    tick();
    assert_false(r.board.overrun_fault);
    tick(); /* the third miss in a row */
    assert_true(r.board.overrun_fault);
    assert_true(r.fake.last_fault_output);
    assert_true(r.fake.last_current_a == 0.0f);
    /* The application learns it through the failed current write. */
    step_cost = 1000u;
    tick();
    assert_true(fja_app_telemetry(&r.app)->ctrl.fault & FJA_FAULT_BIT_EXTERNAL);
    assert_true(r.fake.last_fault_output);
    /* A clear-fault command does not clear the board's latch. */
    (void)fja_app_command(&r.app, &(fja_cmd_t){.kind = FJA_CMD_CLEAR_FAULT});
    for (int i = 0; i < 2000; i++) {
        tick();
    }
    assert_true(r.board.overrun_fault);
    assert_true(r.fake.last_fault_output);
    assert_true(r.fake.last_current_a == 0.0f);
    assert_int_equal(refreshes, 2014u); /* the steps still complete */
}

static void test_the_guard_passes_the_parts_named_fault_through(void **state)
{
    (void)state;
    for (int i = 0; i < 5; i++) {
        tick();
    }
    assert_int_equal(fja_app_telemetry(&r.app)->fault_code, FJA_FAULT_NONE);
    r.fake.sense_fault_on = true;
    r.fake.sense_fault =
        (fja_hal_sense_fault_t){.cause = (uint8_t)FJA_FAULT_DRIVE_STATE, .value = 520.0f};
    tick();
    assert_int_equal(fja_app_telemetry(&r.app)->fault_code, FJA_FAULT_DRIVE_STATE);
    assert_float_equal(fja_app_telemetry(&r.app)->fault_value, 520.0f, 0.0f);
    assert_true(r.fake.last_fault_output);
    assert_true(r.fake.last_current_a == 0.0f);
    /* a part without the query: the guard asks nothing */
    static fja_hal_sense_api_t bare;
    bare = *r.hw.sense.api;
    bare.fault = NULL;
    r.hw.sense.api = &bare;
    fja_board_t b2;
    const fja_board_cfg_t bc = {.cycles = cycles,
                                .budget_cycles = 84000u,
                                .watchdog_refresh = refresh,
                                .overrun_limit = 3u};
    assert_int_equal(fja_board_init(&b2, &bc, &r.app, &r.hw), FJA_OK);
    assert_null(b2.hal.sense.api->fault);
    assert_non_null(r.board.hal.sense.api->fault);
}

static void test_board_init_rejects_bad_configuration(void **state)
{
    (void)state;
    fja_board_t b;
    fja_board_cfg_t bc = {.cycles = cycles, .budget_cycles = 0u, .overrun_limit = 3u};
    assert_int_equal(fja_board_init(&b, &bc, &r.app, &r.hw), FJA_ERR_HAL_ARG);
    bc.budget_cycles = 1u;
    bc.overrun_limit = 0u;
    assert_int_equal(fja_board_init(&b, &bc, &r.app, &r.hw), FJA_ERR_HAL_ARG);
    bc.overrun_limit = 1u;
    bc.cycles = NULL;
    assert_int_equal(fja_board_init(&b, &bc, &r.app, &r.hw), FJA_ERR_HAL_ARG);
}

/* ---- the clock tree against an RCC model ---------------------------------- */

typedef struct {
    stm32_rcc_t rcc;
    stm32_flash_t flash;
    stm32_pwr_t pwr;
    bool crystal; /* the HSE oscillates */
    bool pll_locks;
} clk_model_t;

static clk_model_t cm;

static void clk_hook(void *arg)
{
    clk_model_t *x = arg;
    if ((x->rcc.CR & STM32_RCC_CR_HSEON) && x->crystal) {
        x->rcc.CR |= STM32_RCC_CR_HSERDY;
    }
    if ((x->rcc.CR & STM32_RCC_CR_PLLON) && x->pll_locks) {
        x->rcc.CR |= STM32_RCC_CR_PLLRDY;
    }
    x->rcc.CFGR = (x->rcc.CFGR & ~STM32_RCC_CFGR_SWS_MASK) | ((x->rcc.CFGR & 3u) << 2);
}

static int clk_setup(void **state)
{
    (void)state;
    memset(&cm, 0, sizeof cm);
    cm.rcc.CR = STM32_RCC_CR_RESET;
    cm.rcc.PLLCFGR = STM32_RCC_PLLCFGR_RESET;
    cm.pwr.CR = STM32_PWR_CR_RESET;
    cm.crystal = true;
    cm.pll_locks = true;
    return 0;
}

static fja_board_clock_cfg_t clk_cfg(void)
{
    return (fja_board_clock_cfg_t){.rcc = &cm.rcc,
                                   .flash = &cm.flash,
                                   .pwr = &cm.pwr,
                                   .wait_loops = 50u,
                                   .reg_hook = clk_hook,
                                   .hook_arg = &cm};
}

static void test_clock_tree_gives_168_42_84_mhz(void **state)
{
    (void)state;
    const fja_board_clock_cfg_t c = clk_cfg();
    assert_int_equal(fja_board_clock_init(&c), FJA_OK);
    const uint32_t p = cm.rcc.PLLCFGR;
    const uint32_t pllm = p & 0x3Fu, plln = (p >> 6) & 0x1FFu;
    const uint32_t pllp = 2u * (((p >> 16) & 3u) + 1u), pllq = (p >> 24) & 0xFu;
    assert_true(p & STM32_RCC_PLLCFGR_PLLSRC_HSE);
    const uint32_t vco_in = FJA_BOARD_HSE_HZ / pllm;
    assert_in_range(vco_in, 1000000u, 2000000u); /* RM0090: 1..2 MHz advised */
    assert_in_range(vco_in * plln, 100000000u, 432000000u);
    assert_int_equal(vco_in * plln / pllp, FJA_BOARD_SYSCLK_HZ);
    assert_int_equal(vco_in * plln / pllq, 48000000u);
    const uint32_t ppre1 = (cm.rcc.CFGR >> 10) & 7u, ppre2 = (cm.rcc.CFGR >> 13) & 7u;
    assert_int_equal(FJA_BOARD_SYSCLK_HZ >> (ppre1 - 3u), FJA_BOARD_APB1_HZ); /* 0b101: /4 */
    assert_int_equal(FJA_BOARD_SYSCLK_HZ >> (ppre2 - 3u), FJA_BOARD_APB2_HZ); /* 0b100: /2 */
    assert_int_equal((cm.rcc.CFGR >> 4) & 0xFu, 0u);                          /* AHB /1 */
    assert_int_equal(cm.flash.ACR & 7u, 5u); /* 5 wait states at 168 MHz, 3.3 V */
    assert_int_equal(cm.rcc.CFGR & STM32_RCC_CFGR_SWS_MASK, STM32_RCC_CFGR_SWS_PLL);
    assert_true(cm.rcc.CR & STM32_RCC_CR_CSSON);
    assert_true(cm.pwr.CR & STM32_PWR_CR_VOS);
}

static void test_a_crystal_that_does_not_start_is_the_hse_fault(void **state)
{
    (void)state;
    cm.crystal = false;
    const fja_board_clock_cfg_t c = clk_cfg();
    assert_int_equal(fja_board_clock_init(&c), FJA_ERR_BOARD_CLK_HSE);
    assert_false(cm.rcc.CR & STM32_RCC_CR_HSEON); /* switched off again */
    assert_int_equal(cm.rcc.CFGR & 3u, 0u);       /* SYSCLK stays on the HSI */
    assert_int_equal(cm.rcc.PLLCFGR, STM32_RCC_PLLCFGR_RESET);
}

static void test_a_pll_that_does_not_lock_is_reported(void **state)
{
    (void)state;
    cm.pll_locks = false;
    const fja_board_clock_cfg_t c = clk_cfg();
    assert_int_equal(fja_board_clock_init(&c), FJA_ERR_BOARD_CLK_PLL);
    assert_int_equal(cm.rcc.CFGR & 3u, 0u);
}

/* ---- the parameters: boot and the save window ------------------------------ */

#define PPAGE 1024u
static uint8_t pmem[2u * PPAGE];
static fja_flash_model_t pmodel;

typedef struct {
    char op;         /* 'M' mask, 'U' unmask, 'D' drive off, 'W' watchdog long, 'w' short */
    uint32_t erases; /* the flash's erases when it happened */
} save_log_t;
static save_log_t save_log[8];
static unsigned save_n;

static void log_op(char op)
{
    assert_true(save_n < 8u);
    save_log[save_n++] = (save_log_t){.op = op, .erases = pmodel.erases};
}
static void op_mask(void *arg, bool masked)
{
    (void)arg;
    log_op(masked ? 'M' : 'U');
}
static void op_drive_off(void *arg)
{
    (void)arg;
    log_op('D');
}
static void op_watchdog(void *arg, bool save)
{
    (void)arg;
    log_op(save ? 'W' : 'w');
}

static void test_board_params_boot_on_defaults_then_on_the_stored_record(void **state)
{
    (void)state;
    assert_int_equal(fja_flash_model_init(&pmodel, pmem, PPAGE, 2u, 4u), FJA_OK);
    static fja_params_store_t st;
    static fja_app_cfg_t cfg;
    assert_int_equal(fja_board_params_load(&st, fja_flash_model_part(&pmodel), &cfg),
                     FJA_PARAMS_BOOT_DEFAULTS_BLANK);
    fja_app_cfg_t def;
    fja_board_params(&def);
    assert_int_equal(cfg.can_node_id, 1u); /* the board's defaults, not the firmware's */
    assert_int_equal(cfg.command_timeout_ticks, 100u);
    assert_memory_equal(&cfg, &def, sizeof cfg);
    cfg.can_node_id = 9u;
    assert_int_equal(fja_params_save(&st, &cfg), FJA_OK);
    static fja_app_cfg_t again;
    assert_int_equal(fja_board_params_load(&st, fja_flash_model_part(&pmodel), &again),
                     FJA_PARAMS_BOOT_STORED);
    assert_int_equal(again.can_node_id, 9u);
    /* A part the store refuses: defaults, reported as corrupt, store unbound. */
    assert_int_equal(fja_board_params_load(&st, (fja_hal_flash_t){0}, &again),
                     FJA_PARAMS_BOOT_DEFAULTS_CORRUPT);
    assert_null(st.flash.api);
    assert_int_equal(again.can_node_id, 1u);
}

/* The board's joint encoder has reading noise: its stuck-value check is on
 * (docs/safety.md, "Stuck encoders"); the quadrature motor counter's is
 * off, and so are both of the PIL image, whose plant has no noise. */
static void test_board_params_turn_the_joint_stuck_check_on(void **state)
{
    (void)state;
    fja_app_cfg_t cfg;
    fja_board_params(&cfg);
    assert_int_equal(cfg.joint_stuck_readings, FJA_APP_STUCK_JOINT_READINGS);
    assert_int_equal(cfg.motor_stuck_readings, 0u);
    assert_int_equal(fja_app_check_cfg(&cfg), FJA_OK);
    fja_board_params_pil(&cfg, true);
    assert_int_equal(cfg.joint_stuck_readings, 0u);
    assert_int_equal(cfg.motor_stuck_readings, 0u);
    /* the PIL image steps the simulator's design of no class, the shared one */
    fja_ctrl_cfg_t shared;
    memset(&shared, 0, sizeof shared); /* its padding, as in a zeroed configuration */
    fja_ctrl_cfg_default(&shared);
    assert_memory_equal(&cfg.ctrl, &shared, sizeof shared);
}

static void test_board_joint_encoder_follows_the_joint_modulus(void **state)
{
    (void)state;
    fja_app_cfg_t cfg;
    fja_board_params(&cfg);
    fja_stm32_sense_cfg_t scfg = {.joint_kind = FJA_STM32_JOINT_NONE};
    assert_true(fja_board_joint_encoder(&cfg.joint_enc, &scfg)); /* the default: 14 bits */
    assert_int_equal(scfg.joint_kind, FJA_STM32_JOINT_AS5047P);
    cfg.joint_enc.modulus = UINT64_C(1) << 19; /* the 19-bit reference encoder */
    assert_true(fja_board_joint_encoder(&cfg.joint_enc, &scfg));
    assert_int_equal(scfg.joint_kind, FJA_STM32_JOINT_BISS_C);
    assert_int_equal(scfg.biss_pos_bits, 19u);
    cfg.joint_enc.modulus = UINT64_C(1) << 32;
    assert_true(fja_board_joint_encoder(&cfg.joint_enc, &scfg));
    assert_int_equal(scfg.biss_pos_bits, 32u);
    const uint64_t unreadable[] = {100000u, (UINT64_C(1) << 19) + 1u, 1u << 7, 2u};
    for (unsigned i = 0u; i < sizeof unreadable / sizeof unreadable[0]; i++) {
        cfg.joint_enc.modulus = unreadable[i];
        assert_false(fja_board_joint_encoder(&cfg.joint_enc, &scfg));
        assert_int_equal(scfg.joint_kind, FJA_STM32_JOINT_NONE);
    }
}

static void test_board_params_save_runs_masked_with_the_drive_off(void **state)
{
    (void)state;
    assert_int_equal(fja_flash_model_init(&pmodel, pmem, PPAGE, 2u, 4u), FJA_OK);
    static fja_params_store_t st;
    static fja_app_cfg_t staged;
    (void)fja_board_params_load(&st, fja_flash_model_part(&pmodel), &r.cfg);
    assert_int_equal(fja_app_init(&r.app, &r.cfg), FJA_OK);
    assert_int_equal(fja_app_attach_params(&r.app, &st, &staged), FJA_OK);
    const fja_board_save_ops_t ops = {
        .tick_mask = op_mask, .drive_off = op_drive_off, .watchdog_window = op_watchdog};
    save_n = 0u;
    assert_false(fja_board_params_service(&r.app, &ops)); /* nothing pending: nothing done */
    assert_int_equal(save_n, 0u);
    assert_int_equal(fja_app_command(&r.app, &(fja_cmd_t){.kind = FJA_CMD_PARAM_SAVE}), FJA_OK);
    assert_true(fja_board_params_service(&r.app, &ops));
    const char *order = "MDWwU";
    assert_int_equal(save_n, 5u);
    for (unsigned i = 0u; i < save_n; ++i) {
        assert_int_equal(save_log[i].op, order[i]);
        assert_int_equal(save_log[i].erases, i < 3u ? 0u : 1u); /* the erase inside the window */
    }
    assert_false(fja_app_save_pending(&r.app));
    assert_false(fja_board_params_service(&r.app, &ops));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup(test_ticks_on_time_refresh_the_watchdog_and_count_nothing, setup),
        cmocka_unit_test_setup(test_isolated_misses_are_counted_but_do_not_fault, setup),
        cmocka_unit_test_setup(test_repeated_misses_latch_the_fault_and_zero_the_current, setup),
        cmocka_unit_test_setup(test_the_guard_passes_the_parts_named_fault_through, setup),
        cmocka_unit_test_setup(test_board_init_rejects_bad_configuration, setup),
        cmocka_unit_test_setup(test_clock_tree_gives_168_42_84_mhz, clk_setup),
        cmocka_unit_test_setup(test_a_crystal_that_does_not_start_is_the_hse_fault, clk_setup),
        cmocka_unit_test_setup(test_a_pll_that_does_not_lock_is_reported, clk_setup),
        cmocka_unit_test_setup(test_board_params_boot_on_defaults_then_on_the_stored_record, setup),
        cmocka_unit_test_setup(test_board_params_turn_the_joint_stuck_check_on, setup),
        cmocka_unit_test_setup(test_board_joint_encoder_follows_the_joint_modulus, setup),
        cmocka_unit_test_setup(test_board_params_save_runs_masked_with_the_drive_off, setup),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
