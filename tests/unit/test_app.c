// SPDX-License-Identifier: Apache-2.0
/*
 * test_app.c - the application step (fja_app.h) with the real controller,
 * against the recording HAL fake (hal/fake): encoder unwrapping and angle
 * conversion, sensor faults, commands and their validation, the CAN path
 * with every rejection reason, the command timeout, telemetry, outputs and
 * the independence of two instances.
 */
#include <float.h>
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include <cmocka.h>

#include "fja_app.h"
#include "fja_can_proto.h"
#include "fja_defaults.h"
#include "fja_hal_fake.h"
#include "fja_params.h"
#include "fja_ident.h"
#include "fja_math.h"

#define MOTOR_CPR 409600.0
#define JOINT_CPR 16384.0

/* Fixture: one joint.  Static because the fake's logs are large. */
static fja_app_cfg_t cfg;
static fja_app_t app;
static fja_hal_fake_t fake; /* what the hardware reports and what the code did */
static fja_hal_t hal;       /* its three parts, as the application sees them */
/* The fixture's host sends a HEARTBEAT before every tick, as a host holding
 * a mode does; the watchdog tests turn it off. */
static bool heartbeat;

static void beat(void)
{
    if (heartbeat) {
        assert_int_equal(fja_app_command(&app, &(fja_cmd_t){.kind = FJA_CMD_HEARTBEAT}), FJA_OK);
    }
}

/* A fresh fake, bound into hal. */
static void fake_reset(void)
{
    fja_hal_fake_init(&fake);
    fja_hal_fake_bind(&fake, &hal);
}

static int setup(void **state)
{
    (void)state;
    fja_app_cfg_default(&cfg);
    cfg.joint_grounded = true; /* the identification tests run on a bench */
    /* The fake's encoders stand still whatever current flows: to the DOB a
     * jammed motor, whose estimate reaches the torque limit and trips the
     * DOB bound (tested in test_fault_matrix.c against the plant).  These
     * tests are about other things.  So, for the same reason, are the
     * model's encoder checks (tested in test_sensor_frozen.c). */
    cfg.dob_max_nm = 1000.0f;
    cfg.sensor_mon.joint_frozen_nm = 1.0e6f;
    cfg.sensor_mon.motor_frozen_nm = 1.0e6f;
    cfg.sensor_mon.disagree_nm = 1.0e6f;
    heartbeat = true;
    fake_reset();
    return fja_app_init(&app, &cfg) == FJA_OK ? 0 : -1;
}

static void reinit(void)
{
    assert_int_equal(fja_app_init(&app, &cfg), FJA_OK);
}

/* One tick with fresh samples at the given raw values. */
static void tick_at(uint32_t motor_raw, uint32_t joint_raw)
{
    fja_hal_fake_set_encoders(&fake, motor_raw, joint_raw);
    beat();
    fja_app_step(&app, &hal);
}

/* n ticks with fresh samples (both seqs move); raw and valid stay as set. */
static void ticks(uint32_t n)
{
    for (uint32_t i = 0; i < n; ++i) {
        fake.motor.seq++;
        fake.joint.seq++;
        beat();
        fja_app_step(&app, &hal);
    }
}

static const fja_app_telemetry_t *tel(void)
{
    return fja_app_telemetry(&app);
}

static double angle(int64_t count, double cpr, int dir)
{
    return dir * ((double)count + 0.5) * 2.0 * FJA_PI / cpr;
}

static void assert_angle(float got, double want)
{
    /* float32 of the exact value: one rounding of the count, one of the
     * product, and the float pi/cpr constant: a few ulp. */
    const double tol = fabs(want) * 4.0e-7 + 1e-12;
    if (fabs((double)got - want) > tol) {
        fail_msg("angle %.9g, want %.9g", (double)got, want);
    }
}

/* A START_IDENT is armed first, as a host must (ARM_IDENT). */
static void command_ok(fja_cmd_t c)
{
    if (c.kind == FJA_CMD_START_IDENT) {
        assert_int_equal(fja_app_command(&app, &(fja_cmd_t){.kind = FJA_CMD_ARM_IDENT}), FJA_OK);
    }
    assert_int_equal(fja_app_command(&app, &c), FJA_OK);
}

static void queue_cmd(fja_hal_fake_t *h, uint8_t node, fja_cmd_t c)
{
    fja_hal_can_frame_t f;
    if (c.kind == FJA_CMD_START_IDENT) { /* armed first, as a host must */
        const fja_cmd_t arm = {.kind = FJA_CMD_ARM_IDENT};
        assert_int_equal(fja_can_encode_cmd(node, &arm, &f), FJA_OK);
        assert_int_equal(fja_hal_fake_queue_rx(h, &f), FJA_OK);
    }
    assert_int_equal(fja_can_encode_cmd(node, &c, &f), FJA_OK);
    assert_int_equal(fja_hal_fake_queue_rx(h, &f), FJA_OK);
}

static void queue_frame(const fja_hal_can_frame_t *f)
{
    assert_int_equal(fja_hal_fake_queue_rx(&fake, f), FJA_OK);
}

static fja_hal_can_frame_t raw_frame(uint32_t function, uint32_t node, uint8_t dlc)
{
    fja_hal_can_frame_t f;
    memset(&f, 0, sizeof f);
    f.id = fja_can_cmd_id(function, node);
    f.extended = true;
    f.dlc = dlc;
    return f;
}

/* Recorded tx frames with this function code. */
static uint32_t count_tx(const fja_hal_fake_t *h, uint32_t function)
{
    uint32_t n = 0;
    for (uint32_t i = 0; fja_hal_fake_tx(h, i) != NULL; ++i) {
        if (fja_can_function_of(fja_hal_fake_tx(h, i)) == function) {
            n++;
        }
    }
    return n;
}

static const fja_hal_can_frame_t *last_tx(const fja_hal_fake_t *h, uint32_t function)
{
    const fja_hal_can_frame_t *found = NULL;
    for (uint32_t i = 0; fja_hal_fake_tx(h, i) != NULL; ++i) {
        if (fja_can_function_of(fja_hal_fake_tx(h, i)) == function) {
            found = fja_hal_fake_tx(h, i);
        }
    }
    return found;
}

/* Torque mode at 4 N m, settled, current flowing. */
static void run_torque_mode(void)
{
    ticks(1);
    command_ok((fja_cmd_t){.kind = FJA_CMD_SET_TORQUE, .tau_des_nm = 4.0f});
    command_ok((fja_cmd_t){.kind = FJA_CMD_SET_MODE, .mode = FJA_MODE_TORQUE});
    ticks(300); /* the blend lasts longer the larger its step (fja_ctrl.h) */
    assert_int_equal(tel()->ctrl.fault, 0);
    assert_int_equal(tel()->ctrl.mode, FJA_MODE_TORQUE);
    assert_float_equal(tel()->ctrl.tau_des_nm, 4.0f, 1e-5f);
    assert_true(fabsf(fake.last_current_a) > 0.0f);
    assert_false(fake.last_fault_output);
}

static void assert_faulted_safe(uint32_t fault_bit)
{
    assert_true((tel()->ctrl.fault & fault_bit) != 0u);
    assert_true(fake.last_current_a == 0.0f);
    assert_true(fake.last_fault_output);
    assert_int_equal(tel()->ctrl.mode, FJA_MODE_DISABLED);
}

/* ---- init -------------------------------------------------------------------- */

static void test_app_init_accepts_the_reference_configuration(void **state)
{
    (void)state;
    assert_int_equal(cfg.motor_enc.modulus, UINT64_C(1) << 32);
    assert_float_equal(cfg.motor_enc.counts_per_rev, 409600.0f, 0.0f);
    assert_int_equal(cfg.joint_enc.modulus, 16384u);
    assert_int_equal(cfg.can_node_id, 1);
    assert_float_equal(cfg.ctrl.torque_constant_nm_a, 0.0603f, 0.0f);
    assert_float_equal(cfg.ctrl.current_max_a, 6.0f, 0.0f);
    assert_int_equal(fja_app_init(&app, &cfg), FJA_OK);
    assert_int_equal(tel()->ctrl.mode, FJA_MODE_DISABLED);
    assert_int_equal(tel()->ticks, 0);
}

/* The default configuration (a joint on a blank store) carries the design of
 * the class it names: the grounded bench's, which fja_app_cfg_set_class
 * mounts, not the shared default's. */
static void test_app_default_configuration_carries_the_design_of_its_class(void **state)
{
    (void)state;
    fja_app_cfg_t d;
    fja_app_cfg_default(&d);
    assert_int_equal(d.joint_class, FJA_JOINT_GROUNDED);
    fja_app_cfg_t m = d;
    assert_int_equal(fja_app_cfg_set_class(&m, d.joint_class), FJA_OK);
    const fja_design_cfg_t *a = &d.ctrl.design;
    const fja_design_cfg_t *b = &m.ctrl.design;
    assert_int_equal(a->ph_order, b->ph_order);
    assert_int_equal(a->ph_taps, b->ph_taps);
    assert_int_equal(a->ph_extra_poles, b->ph_extra_poles);
    assert_true(a->ph_hz == b->ph_hz && a->ph_zeta == b->ph_zeta &&
                a->ph_extra_hz == b->ph_extra_hz);
    assert_true(a->q_hz == b->q_hz && a->lq_r == b->lq_r);
    assert_true(a->pr_hz == b->pr_hz && a->inertia_kgm2 == b->inertia_kgm2);
    /* and that design is not the shared one (docs/controller.md) */
    fja_ctrl_cfg_t shared;
    fja_ctrl_cfg_default(&shared);
    assert_true(a->ph_order != shared.design.ph_order || a->ph_hz != shared.design.ph_hz);
}

static void test_app_init_rejects_bad_configuration_and_leaves_app_untouched(void **state)
{
    (void)state;
    static fja_app_t before;
    size_t n = 0;
#define CASE(body, err)                                  \
    do {                                                 \
        fja_app_cfg_t c;                                 \
        fja_app_cfg_default(&c);                         \
        body;                                            \
        memcpy(&before, &app, sizeof app);               \
        assert_int_equal(fja_app_init(&app, &c), (err)); \
        assert_memory_equal(&before, &app, sizeof app);  \
        n++;                                             \
    } while (0)
    CASE(c.motor_enc.modulus = 1u, FJA_ERR_RANGE);
    CASE(c.joint_enc.modulus = (UINT64_C(1) << 32) + 1u, FJA_ERR_RANGE);
    CASE(c.joint_enc.counts_per_rev = 0.0f, FJA_ERR_RANGE);
    CASE(c.motor_enc.counts_per_rev = -409600.0f, FJA_ERR_RANGE);
    CASE(c.motor_enc.counts_per_rev = NAN, FJA_ERR_NONFINITE);
    CASE(c.joint_enc.counts_per_rev = INFINITY, FJA_ERR_NONFINITE);
    CASE(c.motor_enc.direction = 0, FJA_ERR_RANGE);
    CASE(c.joint_enc.direction = 2, FJA_ERR_RANGE);
    CASE(c.can_node_id = 0u, FJA_ERR_RANGE);
    CASE(c.can_node_id = 64u, FJA_ERR_RANGE);
    CASE(c.stale_ticks = 0u, FJA_ERR_RANGE);
    CASE(c.ctrl.gear_ratio = -1.0f, FJA_ERR_RANGE); /* the controller's own check */
#undef CASE
    assert_int_equal(n, 12);
    assert_int_equal(fja_app_init(NULL, &cfg), FJA_ERR_NULL);
    assert_int_equal(fja_app_init(&app, NULL), FJA_ERR_NULL);
}

static void test_app_init_accepts_smallest_modulus_and_negative_zero(void **state)
{
    (void)state;
    cfg.joint_enc.modulus = 2u;
    cfg.joint_enc.counts_per_rev = 2.0f;
    cfg.motor_enc.zero_counts = -5; /* same as 2^32 - 5 */
    reinit();
    tick_at(UINT32_MAX - 4u, 1u);
    assert_int_equal(tel()->motor_count, 0);
    assert_int_equal(tel()->joint_count, -1); /* 1 - 0 in [-1, 0] */
}

/* ---- unwrapping and angles ------------------------------------------------------ */

static void test_app_first_reading_sets_reference_at_middle_of_count(void **state)
{
    (void)state;
    tick_at(0u, 0u);
    assert_int_equal(tel()->motor_count, 0);
    assert_int_equal(tel()->joint_count, 0);
    assert_angle(tel()->theta_m_rad, FJA_PI / MOTOR_CPR);
    assert_angle(tel()->theta_h_rad, FJA_PI / JOINT_CPR);
    assert_true(tel()->sensors_ok);
}

static void test_app_count_just_below_zero_reads_minus_half_a_count(void **state)
{
    (void)state;
    cfg.joint_enc.zero_counts = 100;
    reinit();
    tick_at(UINT32_MAX, 99u);
    assert_int_equal(tel()->motor_count, -1);
    assert_int_equal(tel()->joint_count, -1);
    assert_angle(tel()->theta_m_rad, -FJA_PI / MOTOR_CPR);
    assert_angle(tel()->theta_h_rad, -FJA_PI / JOINT_CPR);
}

static void test_app_maps_absolute_joint_position_to_signed_half_turn_around_zero(void **state)
{
    (void)state;
    cfg.joint_enc.zero_counts = 1000;
    reinit();
    tick_at(0u, 1000u + 8191u);
    assert_int_equal(tel()->joint_count, 8191);
    assert_angle(tel()->theta_h_rad, angle(8191, JOINT_CPR, 1));

    fake_reset();
    reinit();
    tick_at(0u, 1000u + 8192u);
    assert_int_equal(tel()->joint_count, -8192);
    assert_angle(tel()->theta_h_rad, angle(-8192, JOINT_CPR, 1));

    fake_reset();
    reinit();
    tick_at(0u, 500u); /* wraps below zero_counts */
    assert_int_equal(tel()->joint_count, -500);
}

static void test_app_negative_direction_flips_the_angle(void **state)
{
    (void)state;
    cfg.joint_enc.direction = -1;
    cfg.motor_enc.direction = -1;
    reinit();
    tick_at(1u, 1u);
    assert_angle(tel()->theta_m_rad, angle(1, MOTOR_CPR, -1));
    assert_angle(tel()->theta_h_rad, angle(1, JOINT_CPR, -1));
}

static void test_app_unwraps_motor_counter_forward_across_2_32(void **state)
{
    (void)state;
    tick_at(0xFFFFFF00u, 0u);
    assert_int_equal(tel()->motor_count, -256);
    tick_at(0x00000100u, 0u);
    assert_int_equal(tel()->motor_count, 256);
    assert_angle(tel()->theta_m_rad, angle(256, MOTOR_CPR, 1));
}

static void test_app_unwraps_motor_counter_backward_across_2_32(void **state)
{
    (void)state;
    tick_at(0x00000100u, 0u);
    tick_at(0xFFFFFF00u, 0u);
    assert_int_equal(tel()->motor_count, -256);
    assert_angle(tel()->theta_m_rad, angle(-256, MOTOR_CPR, 1));
}

static void test_app_unwraps_motor_counter_beyond_one_counter_period(void **state)
{
    (void)state;
    /* 2^32 counts is 10 486 output turns; go three counter periods round. */
    uint32_t raw = 0u;
    int64_t want = 0;
    tick_at(raw, 0u);
    for (int i = 0; i < 12; ++i) {
        raw += 0x40000000u; /* a quarter of the modulus per tick */
        want += 0x40000000;
        tick_at(raw, 0u);
        assert_int_equal(tel()->motor_count, want);
    }
    assert_int_equal(tel()->motor_count, INT64_C(3) << 32);
}

static void test_app_unwraps_joint_encoder_across_16384_for_several_turns_both_ways(void **state)
{
    (void)state;
    uint32_t raw = 16000u;
    tick_at(0u, raw);
    const int64_t start = tel()->joint_count;
    const float start_angle = tel()->theta_h_rad;
    assert_int_equal(start, -384);
    int64_t want = start;
    for (int i = 0; i < 20; ++i) { /* +60 000 counts: 3.7 turns */
        raw = (raw + 3000u) % 16384u;
        want += 3000;
        tick_at(0u, raw);
        assert_int_equal(tel()->joint_count, want);
        assert_angle(tel()->theta_h_rad, angle(want, JOINT_CPR, 1));
    }
    for (int i = 0; i < 20; ++i) {
        raw = (raw + 16384u - 3000u) % 16384u;
        want -= 3000;
        tick_at(0u, raw);
        assert_int_equal(tel()->joint_count, want);
    }
    assert_int_equal(tel()->joint_count, start);
    assert_true(tel()->theta_h_rad == start_angle); /* bit for bit */
}

static void test_app_angle_comes_from_the_count_so_it_does_not_drift(void **state)
{
    (void)state;
    uint32_t raw = 12345u;
    tick_at(raw, 0u);
    const float start_angle = tel()->theta_m_rad;
    for (int i = 0; i < 1000; ++i) {
        raw += 1000003u;
        tick_at(raw, 0u);
    }
    const int64_t far = tel()->motor_count;
    assert_int_equal(far, 12345 + INT64_C(1000) * 1000003);
    assert_angle(tel()->theta_m_rad, angle(far, MOTOR_CPR, 1));
    for (int i = 0; i < 1000; ++i) {
        raw -= 1000003u;
        tick_at(raw, 0u);
    }
    assert_int_equal(tel()->motor_count, 12345);
    assert_true(tel()->theta_m_rad == start_angle);
}

/* ---- sensor faults --------------------------------------------------------------- */

static void test_app_stale_motor_encoder_faults_and_commands_zero_current(void **state)
{
    (void)state;
    run_torque_mode();
    /* Only the joint delivers new samples from now on. */
    for (uint16_t i = 1; i < cfg.stale_ticks; ++i) {
        fake.joint.seq++;
        fja_app_step(&app, &hal);
        assert_int_equal(tel()->ctrl.fault, 0);
    }
    fake.joint.seq++;
    fja_app_step(&app, &hal);
    assert_faulted_safe(FJA_FAULT_BIT_SENSOR);
    assert_false(tel()->sensors_ok);
}

static void test_app_stale_joint_encoder_faults_and_commands_zero_current(void **state)
{
    (void)state;
    run_torque_mode();
    for (uint16_t i = 0; i < cfg.stale_ticks; ++i) {
        fake.motor.seq++;
        fja_app_step(&app, &hal);
    }
    assert_faulted_safe(FJA_FAULT_BIT_SENSOR);
}

static void test_app_stale_limit_of_one_faults_on_first_repeated_seq(void **state)
{
    (void)state;
    cfg.stale_ticks = 1u;
    reinit();
    ticks(5);
    assert_int_equal(tel()->ctrl.fault, 0);
    fja_app_step(&app, &hal); /* same seq as last tick */
    assert_true((tel()->ctrl.fault & FJA_FAULT_BIT_SENSOR) != 0u);
}

static void test_app_invalid_encoder_faults_and_keeps_last_good_angle(void **state)
{
    (void)state;
    tick_at(1000u, 200u);
    run_torque_mode();
    const float good_m = tel()->theta_m_rad;
    const float good_h = tel()->theta_h_rad;

    fake.motor.raw = 123456789u; /* garbage that must not enter */
    fake.motor.seq++;
    fake.motor.valid = false;
    fake.joint.seq++;
    fja_app_step(&app, &hal);
    assert_faulted_safe(FJA_FAULT_BIT_SENSOR);
    assert_true(tel()->theta_m_rad == good_m);
    assert_true(tel()->theta_h_rad == good_h);
    assert_int_equal(tel()->motor_count, 1000);
    assert_int_equal(tel()->sensor_bad_ticks, 1);

    /* Unwrapping resumes from the last good raw value. */
    tick_at(1010u, 200u);
    assert_int_equal(tel()->motor_count, 1010);
    assert_true(tel()->sensors_ok);
}

static void test_app_invalid_joint_encoder_faults(void **state)
{
    (void)state;
    run_torque_mode();
    fake.motor.seq++;
    fake.joint.seq++;
    fake.joint.valid = false;
    fja_app_step(&app, &hal);
    assert_faulted_safe(FJA_FAULT_BIT_SENSOR);
}

static void test_app_reading_outside_the_modulus_is_a_sensor_fault(void **state)
{
    (void)state;
    run_torque_mode();
    const int64_t before = tel()->joint_count;
    tick_at(fake.motor.raw, 16384u);
    assert_faulted_safe(FJA_FAULT_BIT_SENSOR);
    assert_int_equal(tel()->joint_count, before);
}

static void test_app_failed_encoder_readout_faults_and_counts_hal_error(void **state)
{
    (void)state;
    run_torque_mode();
    const float good_m = tel()->theta_m_rad;
    fake.read_rc = FJA_ERR_HAL_IO;
    fja_app_step(&app, &hal);
    assert_faulted_safe(FJA_FAULT_BIT_SENSOR);
    assert_int_equal(tel()->hal_errors, 1);
    assert_true(tel()->theta_m_rad == good_m);
}

static void test_app_invalid_first_reading_faults_without_setting_reference(void **state)
{
    (void)state;
    fake.motor.valid = false;
    fake.motor.raw = 777u;
    fja_app_step(&app, &hal);
    assert_true((tel()->ctrl.fault & FJA_FAULT_BIT_SENSOR) != 0u);
    assert_true(fake.last_current_a == 0.0f);
    tick_at(5u, 0u); /* the first good reading is the reference */
    assert_int_equal(tel()->motor_count, 5);
}

static void test_app_sensor_fault_clears_only_once_the_encoder_is_fresh_again(void **state)
{
    (void)state;
    run_torque_mode();
    for (uint16_t i = 0; i < cfg.stale_ticks; ++i) {
        fake.joint.seq++;
        fja_app_step(&app, &hal);
    }
    assert_faulted_safe(FJA_FAULT_BIT_SENSOR);

    /* Clearing while the motor encoder is still stale: refused, the cause named. */
    assert_int_equal(fja_app_command(&app, &(fja_cmd_t){.kind = FJA_CMD_CLEAR_FAULT}),
                     FJA_ERR_CAN_CAUSE_PERSISTS);
    fake.joint.seq++;
    fja_app_step(&app, &hal);
    assert_faulted_safe(FJA_FAULT_BIT_SENSOR);

    ticks(1); /* fresh samples again */
    command_ok((fja_cmd_t){.kind = FJA_CMD_CLEAR_FAULT});
    /* Taken; it clears on the next tick's checks, so a SET_MODE now is refused. */
    assert_int_equal(
        fja_app_command(&app, &(fja_cmd_t){.kind = FJA_CMD_SET_MODE, .mode = FJA_MODE_TORQUE}),
        FJA_ERR_STATE);
    ticks(1);
    assert_int_equal(tel()->ctrl.fault, 0);
    assert_false(fake.last_fault_output);
    command_ok((fja_cmd_t){.kind = FJA_CMD_SET_MODE, .mode = FJA_MODE_TORQUE});
}

/* A joint value that stands while its seq moves: JOINT_STUCK on the
 * joint_stuck_readings-th fresh repeat (value: the repeats), in any state;
 * CLEAR_FAULT refused while it stands, taken once the value moves. */
static void test_app_joint_value_that_stands_latches_joint_stuck(void **state)
{
    (void)state;
    cfg.joint_stuck_readings = 16u;
    reinit();
    tick_at(0u, 300u);
    for (uint32_t k = 1u; k < 16u; ++k) {
        tick_at(k, 300u); /* the motor moves, the joint value stands */
        assert_int_equal(tel()->fault_code, FJA_FAULT_NONE);
    }
    tick_at(16u, 300u);
    assert_int_equal(tel()->fault_code, FJA_FAULT_JOINT_STUCK);
    assert_true(tel()->fault_value == 16.0f);
    assert_faulted_safe(FJA_FAULT_BIT_SENSOR);
    assert_int_equal(tel()->fault_count[FJA_FAULT_JOINT_STUCK], 1u);
    tick_at(17u, 300u);
    assert_int_equal(tel()->peak_joint_repeats, 17u);
    assert_int_equal(tel()->peak_motor_repeats, 0u);
    assert_int_equal(fja_app_command(&app, &(fja_cmd_t){.kind = FJA_CMD_CLEAR_FAULT}),
                     FJA_ERR_CAN_CAUSE_PERSISTS);
    tick_at(18u, 301u); /* a count of noise: the value moves */
    command_ok((fja_cmd_t){.kind = FJA_CMD_CLEAR_FAULT});
    tick_at(19u, 300u);
    assert_int_equal(tel()->ctrl.fault, 0u);
    assert_int_equal(tel()->fault_code, FJA_FAULT_NONE);
    assert_int_equal(tel()->fault_count[FJA_FAULT_JOINT_STUCK], 1u);
}

/* The motor's bound likewise, MOTOR_STUCK; 0 (the default) is off. */
static void test_app_motor_value_that_stands_latches_motor_stuck_and_0_is_off(void **state)
{
    (void)state;
    assert_int_equal(cfg.motor_stuck_readings, 0u);
    assert_int_equal(cfg.joint_stuck_readings, 0u);
    for (uint32_t k = 0u; k < 2000u; ++k) {
        tick_at(40u, 300u); /* both stand, both checks off */
    }
    assert_int_equal(tel()->fault_code, FJA_FAULT_NONE);
    /* the runs are measured all the same (the margins) */
    assert_int_equal(tel()->peak_motor_repeats, 1999u);
    assert_int_equal(tel()->peak_joint_repeats, 1999u);
    tick_at(41u, 300u); /* the motor moves: its run ends, the joint's goes on */
    uint32_t v = 0u;
    assert_int_equal(fja_app_param_read(&app, FJA_PARAMS_INDEX_MOTOR_REPEATS, &v), FJA_OK);
    assert_int_equal(v, 1999u);
    assert_int_equal(fja_app_param_read(&app, FJA_PARAMS_INDEX_JOINT_REPEATS, &v), FJA_OK);
    assert_int_equal(v, 2000u);
    cfg.motor_stuck_readings = 5u;
    reinit();
    for (uint32_t k = 0u; k < 5u; ++k) {
        tick_at(40u, 300u + k);
        assert_int_equal(tel()->fault_code, FJA_FAULT_NONE);
    }
    tick_at(40u, 305u); /* the 5th repeat of the motor's value */
    assert_int_equal(tel()->fault_code, FJA_FAULT_MOTOR_STUCK);
    assert_true(tel()->fault_value == 5.0f);
    assert_faulted_safe(FJA_FAULT_BIT_SENSOR);
    assert_int_equal(fja_app_command(&app, &(fja_cmd_t){.kind = FJA_CMD_CLEAR_FAULT}),
                     FJA_ERR_CAN_CAUSE_PERSISTS);
}

/* CLEAR_FAULT through CAN on a tick at these readings: refused naming
 * `named`, or taken (named 0; the clear then holds on the next tick). */
static void clear_at(uint32_t motor_raw, uint32_t joint_raw, fja_fault_t named)
{
    const uint32_t rejected = tel()->can_rx_rejected;
    queue_cmd(&fake, 1, (fja_cmd_t){.kind = FJA_CMD_CLEAR_FAULT});
    tick_at(motor_raw, joint_raw);
    if (named == FJA_FAULT_NONE) {
        assert_int_equal(tel()->can_rx_rejected, rejected);
        tick_at(motor_raw, joint_raw);
        assert_int_equal(tel()->fault_causes, 0u);
        assert_int_equal(tel()->ctrl.fault, 0u);
    } else {
        assert_int_equal(tel()->can_rx_rejected, rejected + 1u);
        assert_int_equal(tel()->last_reject_reason, FJA_CAN_REASON_CAUSE_PERSISTS);
        assert_int_equal(tel()->last_reject_app_err, (int)named);
        assert_true(tel()->fault_causes != 0u);
    }
}

/* JOINT_FROZEN (its bound lowered to 0.1 N m: the fake has no plant, the
 * motor runs at 10 counts a tick, the joint with it, then the joint's
 * value stands): CLEAR_FAULT refused while the joint's value is the one
 * of the latch, however long; taken once it has moved, even back to that
 * value (it was alive).  On the shared design, which the bound and the
 * ramp were sized on: with the grounded class's 10 Hz joint-angle path the
 * latch does not come within the 400 ticks the test waits. */
static void test_app_clear_refused_while_a_frozen_joint_value_stands(void **state)
{
    (void)state;
    fja_ctrl_cfg_default(&cfg.ctrl);
    cfg.sensor_mon.joint_frozen_nm = 0.1f;
    reinit();
    tick_at(0u, 0u);
    command_ok((fja_cmd_t){.kind = FJA_CMD_SET_MODE, .mode = FJA_MODE_TORQUE});
    uint32_t n = 1u;
    for (; n < 400u; ++n) {
        tick_at(10u * n, (10u * n) / 25u); /* 409600 / 16384 = 25 motor counts a joint count */
    }
    assert_int_equal(tel()->fault_causes, 0u);
    const uint32_t j = (10u * n) / 25u;
    for (; n < 800u && tel()->fault_code == FJA_FAULT_NONE; ++n) {
        tick_at(10u * n, j);
    }
    assert_int_equal(tel()->fault_code, FJA_FAULT_JOINT_FROZEN);
    const uint32_t m = 10u * n;
    tick_at(m, j);
    assert_faulted_safe(FJA_FAULT_BIT_SENSOR);
    for (uint32_t k = 0u; k < 1000u; ++k) {
        tick_at(m, j);
    }
    clear_at(m, j, FJA_FAULT_JOINT_FROZEN);
    clear_at(m, j, FJA_FAULT_JOINT_FROZEN);
    tick_at(m, j + 1u); /* a count: the reading is alive */
    tick_at(m, j);
    clear_at(m, j, FJA_FAULT_NONE);
}

/* MOTOR_FROZEN likewise (its bound lowered to 1 N m): the joint runs at a
 * count a tick, the motor with it, then the motor's value stands. */
static void test_app_clear_refused_while_a_frozen_motor_value_stands(void **state)
{
    (void)state;
    cfg.sensor_mon.motor_frozen_nm = 1.0f;
    reinit();
    tick_at(0u, 0u);
    command_ok((fja_cmd_t){.kind = FJA_CMD_SET_MODE, .mode = FJA_MODE_TORQUE});
    uint32_t n = 1u;
    for (; n < 400u; ++n) {
        tick_at(25u * n, n);
    }
    assert_int_equal(tel()->fault_causes, 0u);
    const uint32_t m = 25u * n;
    for (; n < 800u && tel()->fault_code == FJA_FAULT_NONE; ++n) {
        tick_at(m, n);
    }
    assert_int_equal(tel()->fault_code, FJA_FAULT_MOTOR_FROZEN);
    const uint32_t j = n; /* the joint stops: a count off the motor's, 0.4 N m */
    tick_at(m, j);
    assert_faulted_safe(FJA_FAULT_BIT_SENSOR);
    for (uint32_t k = 0u; k < 1000u; ++k) {
        tick_at(m, j);
    }
    clear_at(m, j, FJA_FAULT_MOTOR_FROZEN);
    tick_at(m + 1u, j);
    clear_at(m + 1u, j, FJA_FAULT_NONE);
}

/* ENC_DISAGREE (its bound 10 N m; the fake's readings stand, the current
 * cannot move them): CLEAR_FAULT refused while the spring torque the
 * encoders measure with no current is above the bound, taken below it. */
static void test_app_clear_refused_while_the_encoders_disagree_at_rest(void **state)
{
    (void)state;
    cfg.sensor_mon.disagree_nm = 10.0f;
    reinit();
    tick_at(0u, 300u);
    const float per_count = tel()->ctrl.tau_a_nm / 300.5f; /* k 2 pi / 16384, negative */
    command_ok((fja_cmd_t){.kind = FJA_CMD_SET_MODE, .mode = FJA_MODE_TORQUE});
    for (uint32_t n = 0u; n < 200u && tel()->fault_code == FJA_FAULT_NONE; ++n) {
        tick_at(0u, 300u);
    }
    assert_int_equal(tel()->fault_code, FJA_FAULT_ENC_DISAGREE);
    tick_at(0u, 300u);
    assert_faulted_safe(FJA_FAULT_BIT_SENSOR);
    clear_at(0u, 300u, FJA_FAULT_ENC_DISAGREE); /* 23 N m with no current */
    /* the joint reading towards the motor's, 20 counts a tick (no jump) */
    for (uint32_t j = 280u; j >= 140u; j -= 20u) {
        tick_at(0u, j);
    }
    assert_true(fabsf(tel()->ctrl.tau_a_nm) > 10.0f); /* 140.5 counts: 10.8 N m */
    assert_float_equal(tel()->ctrl.tau_a_nm, per_count * 140.5f, 1e-3f);
    clear_at(0u, 140u, FJA_FAULT_ENC_DISAGREE);
    tick_at(0u, 125u);
    assert_true(fabsf(tel()->ctrl.tau_a_nm) < 10.0f); /* 125.5 counts: 9.6 N m */
    clear_at(0u, 125u, FJA_FAULT_NONE);
}

/* A bound beyond FJA_APP_STUCK_MAX_READINGS is refused at init. */
static void test_app_stuck_bound_beyond_its_maximum_is_refused(void **state)
{
    (void)state;
    cfg.joint_stuck_readings = FJA_APP_STUCK_MAX_READINGS + 1u;
    assert_int_equal(fja_app_check_cfg(&cfg), FJA_ERR_RANGE);
    cfg.joint_stuck_readings = FJA_APP_STUCK_MAX_READINGS;
    cfg.motor_stuck_readings = FJA_APP_STUCK_MAX_READINGS + 1u;
    assert_int_equal(fja_app_check_cfg(&cfg), FJA_ERR_RANGE);
    cfg.motor_stuck_readings = FJA_APP_STUCK_MAX_READINGS;
    assert_int_equal(fja_app_check_cfg(&cfg), FJA_OK);
}

/* ---- commands ---------------------------------------------------------------------- */

static void test_app_rejects_non_finite_torque_and_keeps_last_good(void **state)
{
    (void)state;
    run_torque_mode();
    command_ok((fja_cmd_t){.kind = FJA_CMD_SET_TORQUE, .tau_des_nm = 3.0f});
    fja_cmd_t bad = {.kind = FJA_CMD_SET_TORQUE, .tau_des_nm = NAN};
    assert_int_equal(fja_app_command(&app, &bad), FJA_ERR_NONFINITE);
    bad.tau_des_nm = -INFINITY;
    assert_int_equal(fja_app_command(&app, &bad), FJA_ERR_NONFINITE);
    assert_true(fja_app_setpoint(&app)->tau_des_nm == 3.0f);
    ticks(20);
    assert_float_equal(tel()->ctrl.tau_des_nm, 3.0f, 1e-5f);
    assert_int_equal(tel()->ctrl.fault, 0);
}

/* A torque beyond the configured |tau_des| limit is refused, not clipped:
 * the last good one stays applied. */
static void test_app_refuses_torque_beyond_limit_and_keeps_last_good(void **state)
{
    (void)state;
    run_torque_mode();
    command_ok((fja_cmd_t){.kind = FJA_CMD_SET_TORQUE, .tau_des_nm = 3.0f});
    const float lim = cfg.ctrl.tau_des_max_nm;
    const float bad[] = {1.0e6f, FLT_MAX, -FLT_MAX, nextafterf(lim, INFINITY),
                         -nextafterf(lim, INFINITY)};
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; ++i) {
        const fja_cmd_t c = {.kind = FJA_CMD_SET_TORQUE, .tau_des_nm = bad[i]};
        assert_int_equal(fja_app_command(&app, &c), FJA_ERR_RANGE);
    }
    assert_true(fja_app_setpoint(&app)->tau_des_nm == 3.0f);
    ticks(20);
    assert_float_equal(tel()->ctrl.tau_des_nm, 3.0f, 1e-5f);
    assert_int_equal(tel()->ctrl.status & FJA_STATUS_TAU_DES_CLIPPED, 0);
    /* The limit itself is a torque the joint takes. */
    command_ok((fja_cmd_t){.kind = FJA_CMD_SET_TORQUE, .tau_des_nm = -lim});
    assert_true(fja_app_setpoint(&app)->tau_des_nm == -lim);
}

/* SET_IMPEDANCE beyond the configured stiffness, damping or offset bound
 * is refused with the application state unchanged; at the bounds it is
 * taken. */
static void test_app_refuses_impedance_beyond_bounds_with_state_unchanged(void **state)
{
    (void)state;
    run_torque_mode();
    const fja_ctrl_cfg_t *cc = &cfg.ctrl;
    const fja_cmd_t good = {.kind = FJA_CMD_SET_IMPEDANCE,
                            .imp_setpoint_rad = 0.1f,
                            .imp_stiffness_nm_rad = cc->imp_stiffness_max_nm_rad,
                            .imp_damping_nms = cc->imp_damping_max_nms,
                            .imp_tau_offset_nm = -cc->tau_des_max_nm};
    command_ok(good);
    static fja_app_t before;
    fja_cmd_t bad[4];
    for (size_t i = 0; i < 4u; ++i) {
        bad[i] = good;
    }
    bad[0].imp_stiffness_nm_rad = nextafterf(cc->imp_stiffness_max_nm_rad, INFINITY);
    bad[1].imp_damping_nms = nextafterf(cc->imp_damping_max_nms, INFINITY);
    bad[2].imp_tau_offset_nm = -327.68f; /* the wire's most negative offset */
    bad[3].imp_tau_offset_nm = nextafterf(cc->tau_des_max_nm, INFINITY);
    for (size_t i = 0; i < 4u; ++i) {
        memcpy(&before, &app, sizeof app);
        assert_int_equal(fja_app_command(&app, &bad[i]), FJA_ERR_RANGE);
        assert_memory_equal(&before, &app, sizeof app);
    }
    assert_true(fja_app_setpoint(&app)->imp_tau_offset_nm == -cc->tau_des_max_nm);
}

/* ---- joint-encoder calibration (START_CAL) ---- */

static int start_cal(float speed, uint8_t revs)
{
    return fja_app_command(
        &app,
        &(fja_cmd_t){.kind = FJA_CMD_START_CAL, .cal_speed_rad_s = speed, .cal_revolutions = revs});
}

static void test_app_cal_is_armed_like_identification(void **state)
{
    (void)state;
    tick_at(1000u, 40u);
    assert_int_equal(start_cal(0.0f, 0u), FJA_ERR_STATE); /* not armed */
    assert_int_equal(tel()->cal_state, FJA_CAL_IDLE);
    cfg.joint_grounded = false; /* a worn joint: never */
    reinit();
    tick_at(1000u, 40u);
    assert_int_equal(fja_app_command(&app, &(fja_cmd_t){.kind = FJA_CMD_ARM_IDENT}), FJA_ERR_STATE);
    assert_int_equal(start_cal(0.0f, 0u), FJA_ERR_STATE);
    cfg.joint_grounded = true;
    reinit();
    tick_at(1000u, 40u);
    assert_int_equal(fja_app_command(&app, &(fja_cmd_t){.kind = FJA_CMD_ARM_IDENT}), FJA_OK);
    assert_int_equal(start_cal(NAN, 0u), FJA_ERR_NONFINITE);
    assert_int_equal(start_cal(0.005f, 0u), FJA_ERR_RANGE);
    assert_int_equal(start_cal(-1.5f, 0u), FJA_ERR_RANGE);
    assert_int_equal(start_cal(0.0f, 17u), FJA_ERR_RANGE);
    assert_int_equal(tel()->cal_state, FJA_CAL_IDLE); /* refusals changed nothing */
    assert_int_equal(fja_ctrl_mode(fja_app_ctrl(&app)), FJA_MODE_DISABLED);
    assert_int_equal(start_cal(-0.5f, 1u), FJA_OK);
    assert_int_equal(tel()->cal_state, FJA_CAL_RUNNING);
    assert_int_equal(fja_ctrl_mode(fja_app_ctrl(&app)), FJA_MODE_IMPEDANCE);
    /* one start per arming; no other mode while it runs; DISABLED stops it */
    assert_int_equal(start_cal(0.0f, 0u), FJA_ERR_STATE);
    assert_int_equal(
        fja_app_command(&app, &(fja_cmd_t){.kind = FJA_CMD_SET_MODE, .mode = FJA_MODE_TORQUE}),
        FJA_ERR_STATE);
    ticks(10u);
    assert_int_equal(tel()->cal_tick, 10u);
    assert_int_equal(
        fja_app_command(&app, &(fja_cmd_t){.kind = FJA_CMD_SET_MODE, .mode = FJA_MODE_DISABLED}),
        FJA_OK);
    assert_int_equal(tel()->cal_state, FJA_CAL_STOPPED);
    fja_cal_cfg_t out;
    assert_int_equal(fja_app_cal_result(&app, &out), FJA_ERR_STATE);
}

/* A joint that does not turn (the fake's encoders stand still) never covers
 * the revolution: the run ends refused, DISABLED, nothing staged. */
static void test_app_cal_of_a_joint_that_does_not_turn_is_refused(void **state)
{
    (void)state;
    tick_at(1000u, 40u);
    assert_int_equal(fja_app_command(&app, &(fja_cmd_t){.kind = FJA_CMD_ARM_IDENT}), FJA_OK);
    assert_int_equal(start_cal(1.0f, 1u), FJA_OK);
    const uint32_t n = tel()->cal_length_ticks;
    assert_true(n > 6283u && n < 9000u); /* hold, lead, 2 pi at 1 rad/s, lead, hold */
    float sp_mid = 0.0f;
    for (uint32_t i = 0; i < n && tel()->cal_state == FJA_CAL_RUNNING; ++i) {
        ticks(1u);
        if (i == n / 2u) {
            sp_mid = fja_app_setpoint(&app)->imp_setpoint_rad;
        }
    }
    assert_true(sp_mid > 2.0f && sp_mid < 4.5f); /* the set point ramped forward */
    assert_int_equal(tel()->cal_state, FJA_CAL_REJ_COVERAGE);
    assert_int_equal(fja_ctrl_mode(fja_app_ctrl(&app)), FJA_MODE_DISABLED);
    assert_false(tel()->cal_staged);
    uint32_t v = 99u;
    assert_int_equal(fja_app_param_read(&app, FJA_PARAMS_INDEX_CAL_STATE, &v), FJA_OK);
    assert_int_equal(v, (uint32_t)FJA_CAL_REJ_COVERAGE);
}

/* A fault latched during the run aborts it with zero current that tick. */
static void test_app_cal_aborts_on_a_fault(void **state)
{
    (void)state;
    tick_at(1000u, 40u);
    assert_int_equal(fja_app_command(&app, &(fja_cmd_t){.kind = FJA_CMD_ARM_IDENT}), FJA_OK);
    assert_int_equal(start_cal(0.0f, 0u), FJA_OK);
    ticks(5u);
    fake.joint.valid = false;
    ticks(1u);
    assert_int_equal(tel()->cal_state, FJA_CAL_ABORTED);
    assert_true(tel()->current_cmd_a == 0.0f);
    assert_int_equal(fja_ctrl_mode(fja_app_ctrl(&app)), FJA_MODE_DISABLED);
}

/* The configuration's calibration: refused when bad, or when the joint
 * encoder's modulus is not one revolution. */
static void test_app_init_checks_the_joint_calibration(void **state)
{
    (void)state;
    static fja_app_t other;
    cfg.joint_cal.cos_counts[2] = 51.0f;
    assert_int_equal(fja_app_init(&other, &cfg), FJA_ERR_RANGE);
    cfg.joint_cal.cos_counts[2] = INFINITY;
    assert_int_equal(fja_app_init(&other, &cfg), FJA_ERR_NONFINITE);
    cfg.joint_cal.cos_counts[2] = 2.0f;
    cfg.joint_enc.counts_per_rev = 8192.0f; /* two revolutions per modulus */
    assert_int_equal(fja_app_init(&other, &cfg), FJA_ERR_RANGE);
    cfg.joint_enc.counts_per_rev = 16384.0f;
    assert_int_equal(fja_app_init(&other, &cfg), FJA_OK);
    assert_true(fja_app_joint_cal_active(&other));
}

static void test_app_rejects_bad_commands_with_state_unchanged(void **state)
{
    (void)state;
    run_torque_mode();
    static fja_app_t before;
    const fja_cmd_t bad[] = {
        {.kind = FJA_CMD_SET_MODE, .mode = FJA_MODE_COUNT_},
        {.kind = FJA_CMD_SET_STRUCTURE, .structure = FJA_STRUCT_COUNT_},
        {.kind = (fja_cmd_kind_t)0},
        {.kind = (fja_cmd_kind_t)99},
        {.kind = FJA_CMD_SET_IMPEDANCE, .imp_stiffness_nm_rad = -1.0f},
        {.kind = FJA_CMD_SET_IMPEDANCE, .imp_damping_nms = -0.1f},
        {.kind = FJA_CMD_SET_IMPEDANCE, .imp_setpoint_rad = NAN},
        {.kind = FJA_CMD_SET_IMPEDANCE, .imp_tau_offset_nm = INFINITY},
    };
    const int want[] = {FJA_ERR_RANGE, FJA_ERR_RANGE, FJA_ERR_RANGE,     FJA_ERR_RANGE,
                        FJA_ERR_RANGE, FJA_ERR_RANGE, FJA_ERR_NONFINITE, FJA_ERR_NONFINITE};
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; ++i) {
        memcpy(&before, &app, sizeof app);
        assert_int_equal(fja_app_command(&app, &bad[i]), want[i]);
        assert_memory_equal(&before, &app, sizeof app);
    }
    assert_int_equal(fja_app_command(&app, NULL), FJA_ERR_NULL);
    assert_int_equal(fja_app_command(NULL, &bad[0]), FJA_ERR_NULL);
}

/* ---- bumpless enable and resume -------------------------------------------- */

/* A grounded joint (joint encoder at rest) with the motor side simulated here
 * from the current the application writes: I_M th'' = N K_t i - C_M th' -
 * k th, in 20 substeps a tick, the motor counter quantised as the
 * configuration's. */
typedef struct {
    double th_rad;
    double w_rad_s;
} motor_side_t;

static void motor_side_tick(motor_side_t *m)
{
    const fja_design_cfg_t *d = &cfg.ctrl.design;
    const double tau = (double)fake.last_current_a * (double)cfg.ctrl.gear_ratio *
                       (double)cfg.ctrl.torque_constant_nm_a;
    const double h = (double)d->period_s / 20.0;
    for (int s = 0; s < 20; ++s) {
        const double a = (tau - (double)d->damping_nms_rad * m->w_rad_s -
                          (double)d->stiffness_nm_rad * m->th_rad) /
                         (double)d->inertia_kgm2;
        m->w_rad_s += a * h;
        m->th_rad += m->w_rad_s * h;
    }
}

static void plant_tick(motor_side_t *m)
{
    const double c = floor(m->th_rad / (2.0 * FJA_PI) * MOTOR_CPR);
    fja_hal_fake_set_encoders(&fake, (uint32_t)(int64_t)c, 0u);
    beat();
    fja_app_step(&app, &hal);
    motor_side_tick(m);
}

/* Largest |i| of the first 50 ticks after the SET_MODE, and of 50 ticks of
 * steady running (250 .. 300). */
static void kick_of(motor_side_t *m, fja_mode_t mode, float *peak_a, float *steady_a)
{
    assert_int_equal(fja_app_command(&app, &(fja_cmd_t){.kind = FJA_CMD_SET_MODE, .mode = mode}),
                     FJA_OK);
    *peak_a = 0.0f;
    *steady_a = 0.0f;
    for (uint32_t n = 0; n < 300u; ++n) {
        plant_tick(m);
        const float i = fabsf(fake.last_current_a);
        float *slot = n < 50u ? peak_a : n >= 250u ? steady_a : NULL;
        if (slot != NULL && i > *slot) {
            *slot = i;
        }
    }
    assert_int_equal(tel()->fault_causes, 0u);
}

/* Every mode and structure, entered from DISABLED and again after a fault
 * (bus-off for a tick, 20 s DISABLED, CLEAR_FAULT): no tick of the first
 * 50 ms above the steady current plus 10 % of the limit.  The motor starts
 * at rest (frictionless here, it would ring on the spring otherwise). */
static void test_app_enable_and_resume_start_from_what_the_plant_needs(void **state)
{
    (void)state;
    const struct {
        fja_mode_t mode;
        float tau_nm;
    } cases[] = {{FJA_MODE_ZERO_TORQUE, 0.0f},
                 {FJA_MODE_TORQUE, 5.0f},
                 {FJA_MODE_TORQUE, -5.0f},
                 {FJA_MODE_TORQUE, 1.0f},
                 {FJA_MODE_IMPEDANCE, 0.0f}};
    const float allowance_a = 0.1f * cfg.ctrl.current_max_a;
    for (int s = 0; s < FJA_STRUCT_COUNT_; ++s) {
        for (size_t c = 0; c < sizeof cases / sizeof cases[0]; ++c) {
            reinit();
            fake_reset();
            motor_side_t m = {.th_rad = 0.0};
            command_ok((fja_cmd_t){.kind = FJA_CMD_SET_STRUCTURE, .structure = s});
            command_ok((fja_cmd_t){.kind = FJA_CMD_SET_TORQUE, .tau_des_nm = cases[c].tau_nm});
            command_ok((fja_cmd_t){.kind = FJA_CMD_SET_IMPEDANCE,
                                   .imp_stiffness_nm_rad = 50.0f,
                                   .imp_damping_nms = 0.5f,
                                   .imp_setpoint_rad = 0.02f});
            for (uint32_t n = 0; n < 100u; ++n) {
                plant_tick(&m);
            }
            float peak = 0.0f, steady = 0.0f;
            kick_of(&m, cases[c].mode, &peak, &steady);
            printf("KICK app structure %d mode %d tau %5.1f enable: peak %.3f A steady %.3f A\n", s,
                   (int)cases[c].mode, (double)cases[c].tau_nm, (double)peak, (double)steady);
            assert_true(peak <= steady + allowance_a);
            /* a fault, the bus back, CLEAR_FAULT, some ticks DISABLED, resume */
            fake.can_status.state = FJA_HAL_CAN_BUS_OFF;
            plant_tick(&m);
            fake.can_status.state = FJA_HAL_CAN_ERROR_ACTIVE;
            assert_true(tel()->fault_causes != 0u);
            /* The motor rings on the spring after the fault (no friction
             * here, damping ratio 0.014): 20 s let it come to rest first.
             * A resume while the joint moves is bounded against a twin
             * loop in tests/integration/test_enable_kick.c. */
            for (uint32_t n = 0; n < 20000u; ++n) {
                plant_tick(&m);
            }
            command_ok((fja_cmd_t){.kind = FJA_CMD_CLEAR_FAULT});
            plant_tick(&m);
            kick_of(&m, cases[c].mode, &peak, &steady);
            printf("KICK app structure %d mode %d tau %5.1f resume: peak %.3f A steady %.3f A\n", s,
                   (int)cases[c].mode, (double)cases[c].tau_nm, (double)peak, (double)steady);
            assert_true(peak <= steady + allowance_a);
        }
    }
}

/* ---- the clock ---------------------------------------------------------------- */

/* The tick with its clock read at now_us (the fake adds nothing). */
static void tick_clock_at(uint64_t now_us)
{
    fake.time_us = now_us;
    fake.time_step_us = 0u;
    fake.motor.seq++;
    fake.joint.seq++;
    beat();
    fja_app_step(&app, &hal);
}

static const fja_hal_can_frame_t *fault_frame_of(uint8_t code, fja_can_fault_t *ev)
{
    for (uint32_t i = 0; i < fake.tx_count && i < FJA_HAL_FAKE_TX_MAX; ++i) {
        if (fja_can_decode_fault(&fake.tx[i], NULL, ev) == FJA_OK && ev->code == code) {
            return &fake.tx[i];
        }
    }
    return NULL;
}

static void test_app_clock_stepping_back_once_is_a_fault_on_that_tick(void **state)
{
    (void)state;
    run_torque_mode();
    const uint64_t t0 = fake.time_us;
    tick_clock_at(t0 + 1000u);
    assert_int_equal(tel()->fault_causes, 0u);
    const uint32_t tick = tel()->ticks + 1u;
    tick_clock_at(t0 + 1000u - 1000u); /* one step back of 1 ms */
    assert_int_equal(tel()->fault_code, FJA_FAULT_CLOCK_BACK);
    assert_int_equal(tel()->fault_tick, tick);
    assert_float_equal(tel()->fault_value, -1000.0f, 0.0f);
    assert_faulted_safe(FJA_FAULT_BIT_EXTERNAL);
    fja_can_fault_t ev;
    assert_non_null(fault_frame_of((uint8_t)FJA_FAULT_CLOCK_BACK, &ev));
    assert_float_equal(ev.value, -1000.0f, 0.0f);
}

static void test_app_clock_jump_beyond_the_deadline_is_a_fault_on_that_tick(void **state)
{
    (void)state;
    run_torque_mode();
    const uint64_t t0 = fake.time_us;
    tick_clock_at(t0 + 1000u);
    const uint32_t tick = tel()->ticks + 1u;
    tick_clock_at(t0 + 1000u + 1000000u); /* +1 s */
    assert_int_equal(tel()->fault_code, FJA_FAULT_CLOCK_JUMP);
    assert_int_equal(tel()->fault_tick, tick);
    assert_float_equal(tel()->fault_value, 1.0e6f, 0.0f);
    assert_faulted_safe(FJA_FAULT_BIT_EXTERNAL);
    fja_can_fault_t ev;
    assert_non_null(fault_frame_of((uint8_t)FJA_FAULT_CLOCK_JUMP, &ev));
    /* The bound: deadline_miss_limit + 1 = 4 periods trips, just below does not. */
    reinit();
    fake_reset();
    run_torque_mode();
    uint64_t t = fake.time_us;
    tick_clock_at(t += 1000u);
    tick_clock_at(t += 3999u);
    assert_true((tel()->fault_causes & (1u << FJA_FAULT_CLOCK_JUMP)) == 0u);
    tick_clock_at(t += 4000u);
    assert_true((tel()->fault_causes & (1u << FJA_FAULT_CLOCK_JUMP)) != 0u);
}

/* Jitter of up to +-40 % on every tick, 2000 ticks: neither clock fault, nor
 * any other. */
static void test_app_clock_jitter_trips_nothing(void **state)
{
    (void)state;
    run_torque_mode();
    uint64_t t = fake.time_us;
    uint32_t x = 12345u;
    for (int n = 0; n < 2000; ++n) {
        x = x * 1103515245u + 12345u;
        const int32_t jitter = (int32_t)((x >> 16) % 801u) - 400; /* -400 .. 400 us */
        t += (uint64_t)(1000 + jitter);
        tick_clock_at(t);
    }
    assert_int_equal(tel()->fault_causes, 0u);
    assert_int_equal(tel()->ctrl.mode, FJA_MODE_TORQUE);
}

static void test_app_refuses_to_leave_disabled_while_a_fault_is_latched(void **state)
{
    (void)state;
    run_torque_mode();
    fake.read_rc = FJA_ERR_HAL_IO;
    fja_app_step(&app, &hal);
    fake.read_rc = 0;
    ticks(1);
    const fja_cmd_t torque = {.kind = FJA_CMD_SET_MODE, .mode = FJA_MODE_TORQUE};
    assert_int_equal(fja_app_command(&app, &torque), FJA_ERR_STATE);
    command_ok((fja_cmd_t){.kind = FJA_CMD_SET_MODE, .mode = FJA_MODE_DISABLED});
}

static void test_app_command_before_init_is_refused(void **state)
{
    (void)state;
    static fja_app_t blank;
    memset(&blank, 0, sizeof blank);
    const fja_cmd_t c = {.kind = FJA_CMD_CLEAR_FAULT};
    assert_int_equal(fja_app_command(&blank, &c), FJA_ERR_STATE);
}

/* ---- CAN: rejected frames ------------------------------------------------------------- */

/*
 * In torque mode at 4 N m, feed one frame: it must be rejected for `reason`
 * with an ERROR frame naming it and the function `fn`, and change nothing.
 */
static void expect_frame_rejected(const fja_hal_can_frame_t *f, int reason, uint8_t fn)
{
    run_torque_mode();
    fja_hal_fake_clear_tx(&fake);
    const fja_ctrl_setpoint_t sp = *fja_app_setpoint(&app);
    const fja_structure_t structure = fja_ctrl_structure(fja_app_ctrl(&app));
    queue_frame(f);
    ticks(1);
    assert_int_equal(tel()->can_rx_rejected, 1);
    assert_int_equal(tel()->can_rx_ok, 0);
    assert_int_equal(tel()->last_reject_reason, reason);
    assert_int_equal(count_tx(&fake, FJA_CAN_FN_ERROR), 1);

    const fja_hal_can_frame_t *e = last_tx(&fake, FJA_CAN_FN_ERROR);
    assert_int_equal(e->id, FJA_CAN_CMD_PREFIX + 0x400u + cfg.can_node_id);
    fja_can_error_info_t info;
    assert_int_equal(fja_can_decode_error(e, NULL, &info), FJA_OK);
    assert_int_equal(info.reason, reason);
    assert_int_equal(info.function, fn);
    assert_int_equal(info.reject_count, 1);

    assert_memory_equal(fja_app_setpoint(&app), &sp, sizeof sp);
    assert_int_equal(fja_ctrl_structure(fja_app_ctrl(&app)), structure);
    assert_int_equal(tel()->ctrl.mode, FJA_MODE_TORQUE);
    assert_int_equal(tel()->ctrl.fault, 0);
    ticks(10);
    assert_float_equal(tel()->ctrl.tau_des_nm, 4.0f, 1e-5f);
}

/* The application error of the last ERROR frame sent. */
static int last_tx_error_app_err(void)
{
    fja_can_error_info_t info;
    assert_int_equal(fja_can_decode_error(last_tx(&fake, FJA_CAN_FN_ERROR), NULL, &info), FJA_OK);
    return info.app_err;
}

static void test_app_rejects_frame_with_wrong_dlc_and_keeps_torque(void **state)
{
    (void)state;
    fja_hal_can_frame_t f = raw_frame(FJA_CAN_FN_SET_TORQUE, 1, 3);
    f.data[2] = 0x20; /* would be a plausible torque with one more byte */
    expect_frame_rejected(&f, FJA_CAN_REASON_DLC, FJA_CAN_FN_SET_TORQUE);
}

/* In torque mode at 4 N m, feed one frame of another device's traffic: no
 * ERROR frame, nothing changes, it is counted as ignored. */
static void expect_frame_ignored(const fja_hal_can_frame_t *f)
{
    run_torque_mode();
    fja_hal_fake_clear_tx(&fake);
    const uint32_t ignored = tel()->can_rx_ignored;
    queue_frame(f);
    ticks(1);
    assert_int_equal(tel()->can_rx_ignored, ignored + 1u);
    assert_int_equal(tel()->can_rx_rejected, 0);
    assert_int_equal(count_tx(&fake, FJA_CAN_FN_ERROR), 0);
    assert_true(fja_app_setpoint(&app)->tau_des_nm == 4.0f);
    assert_int_equal(tel()->ctrl.mode, FJA_MODE_TORQUE);
}

static void test_app_stays_silent_on_standard_frame(void **state)
{
    (void)state;
    fja_hal_can_frame_t f = raw_frame(FJA_CAN_FN_SET_TORQUE, 1, 4);
    f.extended = false;
    f.id = fja_can_id(FJA_CAN_FN_SET_TORQUE, 1); /* 0x081: a CANopen EMCY */
    expect_frame_ignored(&f);
}

static void test_app_stays_silent_on_canopen_nmt(void **state)
{
    (void)state;
    fja_hal_can_frame_t f = raw_frame(0x00, 0, 2);
    f.extended = false;
    f.id = 0x000u;
    f.data[0] = 0x81; /* NMT reset node, all nodes */
    expect_frame_ignored(&f);
}

/* SYNC (0x080, no data) and a SYNC with a counter (1 byte) are the low
 * 11 bits of a broadcast SET_TORQUE: never a command, never an ERROR. */
static void test_app_stays_silent_on_canopen_sync(void **state)
{
    (void)state;
    fja_hal_can_frame_t f = raw_frame(FJA_CAN_FN_SET_TORQUE, 0, 0);
    f.extended = false;
    f.id = 0x080u;
    expect_frame_ignored(&f);
    f.dlc = 1u;
    expect_frame_ignored(&f);
}

static void test_app_rejects_remote_request_and_keeps_torque(void **state)
{
    (void)state;
    fja_hal_can_frame_t f = raw_frame(FJA_CAN_FN_SET_TORQUE, 1, 4);
    f.rtr = true;
    expect_frame_rejected(&f, FJA_CAN_REASON_RTR, FJA_CAN_FN_SET_TORQUE);
}

static void test_app_stays_silent_on_drive_link_and_unassigned_functions(void **state)
{
    (void)state;
    const uint32_t fns[] = {0x06, 0x07, 0x0A, 0x0F};
    for (size_t i = 0; i < sizeof fns / sizeof fns[0]; ++i) {
        const fja_hal_can_frame_t f = raw_frame(fns[i], 1, 4);
        expect_frame_ignored(&f);
    }
}

/* Over CAN the refusal is an ERROR frame with reason RANGE. */
static void test_app_rejects_torque_frame_beyond_limit_and_keeps_torque(void **state)
{
    (void)state;
    fja_hal_can_frame_t f;
    const fja_cmd_t c = {.kind = FJA_CMD_SET_TORQUE, .tau_des_nm = 1.0e6f};
    assert_int_equal(fja_can_encode_cmd(cfg.can_node_id, &c, &f), FJA_OK);
    expect_frame_rejected(&f, FJA_CAN_REASON_RANGE, FJA_CAN_FN_SET_TORQUE);
    assert_int_equal(last_tx_error_app_err(), FJA_OK); /* the reason names it */
}

static void test_app_rejects_impedance_frame_beyond_bounds_and_keeps_torque(void **state)
{
    (void)state;
    fja_hal_can_frame_t f;
    const fja_cmd_t c = {.kind = FJA_CMD_SET_IMPEDANCE, .imp_tau_offset_nm = -327.68f};
    assert_int_equal(fja_can_encode_cmd(cfg.can_node_id, &c, &f), FJA_OK);
    expect_frame_rejected(&f, FJA_CAN_REASON_RANGE, FJA_CAN_FN_SET_IMPEDANCE);
    assert_int_equal(last_tx_error_app_err(), FJA_OK); /* the reason names it */
}

static void test_app_rejects_nan_torque_frame_and_keeps_torque(void **state)
{
    (void)state;
    fja_hal_can_frame_t f = raw_frame(FJA_CAN_FN_SET_TORQUE, 1, 4);
    const uint8_t nan_le[] = {0x01, 0x00, 0xC0, 0x7F};
    memcpy(f.data, nan_le, 4);
    expect_frame_rejected(&f, FJA_CAN_REASON_NONFINITE, FJA_CAN_FN_SET_TORQUE);
}

static void test_app_rejects_mode_out_of_range_and_keeps_mode(void **state)
{
    (void)state;
    fja_hal_can_frame_t f = raw_frame(FJA_CAN_FN_SET_MODE, 1, 1);
    f.data[0] = 4;
    expect_frame_rejected(&f, FJA_CAN_REASON_RANGE, FJA_CAN_FN_SET_MODE);
}

static void test_app_rejects_structure_out_of_range_and_keeps_structure(void **state)
{
    (void)state;
    fja_hal_can_frame_t f = raw_frame(FJA_CAN_FN_SET_STRUCTURE, 1, 1);
    f.data[0] = 3;
    expect_frame_rejected(&f, FJA_CAN_REASON_RANGE, FJA_CAN_FN_SET_STRUCTURE);
}

static void test_app_answers_mode_change_while_faulted_with_rejected_error(void **state)
{
    (void)state;
    ticks(1);
    fake.set_current_rc = FJA_ERR_HAL_IO; /* a refused current write latches a fault */
    ticks(1);
    fake.set_current_rc = 0;
    fja_hal_fake_clear_tx(&fake);
    queue_cmd(&fake, 1, (fja_cmd_t){.kind = FJA_CMD_SET_MODE, .mode = FJA_MODE_TORQUE});
    ticks(1);
    assert_int_equal(tel()->can_rx_rejected, 1);
    assert_int_equal(tel()->last_reject_reason, FJA_CAN_REASON_REJECTED);
    assert_int_equal(tel()->last_reject_app_err, FJA_ERR_STATE);
    fja_can_error_info_t info;
    assert_int_equal(fja_can_decode_error(last_tx(&fake, FJA_CAN_FN_ERROR), NULL, &info), FJA_OK);
    assert_int_equal(info.reason, FJA_CAN_REASON_REJECTED);
    assert_int_equal(info.app_err, FJA_ERR_STATE);
    assert_int_equal(info.function, FJA_CAN_FN_SET_MODE);
    assert_int_equal(tel()->ctrl.mode, FJA_MODE_DISABLED);
}

static void test_app_ignores_frame_for_another_node_without_reply(void **state)
{
    (void)state;
    run_torque_mode();
    fja_hal_fake_clear_tx(&fake);
    queue_cmd(&fake, 2, (fja_cmd_t){.kind = FJA_CMD_SET_TORQUE, .tau_des_nm = -9.0f});
    fja_hal_can_frame_t junk = raw_frame(0x1E, 3, 8); /* someone else's protocol */
    queue_frame(&junk);
    ticks(1);
    assert_int_equal(tel()->can_rx_ignored, 2);
    assert_int_equal(tel()->can_rx_rejected, 0);
    assert_int_equal(count_tx(&fake, FJA_CAN_FN_ERROR), 0);
    assert_true(fja_app_setpoint(&app)->tau_des_nm == 4.0f);
}

/* ---- CAN: applied frames ---------------------------------------------------------------- */

static void test_app_applies_mode_and_torque_frames(void **state)
{
    (void)state;
    ticks(1);
    queue_cmd(&fake, 1, (fja_cmd_t){.kind = FJA_CMD_SET_TORQUE, .tau_des_nm = 7.5f});
    queue_cmd(&fake, 1, (fja_cmd_t){.kind = FJA_CMD_SET_MODE, .mode = FJA_MODE_TORQUE});
    ticks(300); /* past the blend (fja_ctrl.h) */
    assert_int_equal(tel()->can_rx_ok, 2);
    assert_int_equal(tel()->can_rx_rejected, 0);
    assert_int_equal(tel()->ctrl.mode, FJA_MODE_TORQUE);
    assert_float_equal(tel()->ctrl.tau_des_nm, 7.5f, 1e-5f);
    assert_int_equal(count_tx(&fake, FJA_CAN_FN_ERROR), 0);
}

static void test_app_applies_broadcast_disable_frame(void **state)
{
    (void)state;
    run_torque_mode();
    queue_cmd(&fake, FJA_CAN_NODE_BROADCAST,
              (fja_cmd_t){.kind = FJA_CMD_SET_MODE, .mode = FJA_MODE_DISABLED});
    ticks(1);
    assert_int_equal(tel()->ctrl.mode, FJA_MODE_DISABLED);
    ticks(100);
    assert_true(fake.last_current_a == 0.0f);
}

static void test_app_applies_impedance_frame(void **state)
{
    (void)state;
    ticks(1);
    queue_cmd(&fake, 1,
              (fja_cmd_t){.kind = FJA_CMD_SET_IMPEDANCE,
                          .imp_setpoint_rad = 0.25f,
                          .imp_stiffness_nm_rad = 40.0f,
                          .imp_damping_nms = 1.5f,
                          .imp_tau_offset_nm = -2.0f});
    queue_cmd(&fake, 1, (fja_cmd_t){.kind = FJA_CMD_SET_MODE, .mode = FJA_MODE_IMPEDANCE});
    ticks(300); /* past the blend (fja_ctrl.h) */
    assert_int_equal(tel()->can_rx_ok, 2);
    assert_float_equal(fja_app_setpoint(&app)->imp_setpoint_rad, 0.25f, 1e-4f);
    assert_float_equal(fja_app_setpoint(&app)->imp_stiffness_nm_rad, 40.0f, 1e-3f);
    assert_float_equal(fja_app_setpoint(&app)->imp_damping_nms, 1.5f, 1e-3f);
    assert_float_equal(fja_app_setpoint(&app)->imp_tau_offset_nm, -2.0f, 1e-3f);
    assert_int_equal(tel()->ctrl.mode, FJA_MODE_IMPEDANCE);
    /* The joint stands at ~0: K (0.25 - theta_h) - 2 = 8 N m. */
    assert_float_equal(tel()->ctrl.tau_des_nm, 8.0f, 0.02f);
}

static void test_app_applies_structure_frame(void **state)
{
    (void)state;
    ticks(1);
    queue_cmd(&fake, 1,
              (fja_cmd_t){.kind = FJA_CMD_SET_STRUCTURE, .structure = FJA_STRUCT_PD_ONLY});
    ticks(1);
    assert_int_equal(tel()->can_rx_ok, 1);
    assert_int_equal(fja_ctrl_structure(fja_app_ctrl(&app)), FJA_STRUCT_PD_ONLY);
}

static void test_app_clear_fault_frame_clears_a_latched_fault(void **state)
{
    (void)state;
    ticks(1);
    fake.set_current_rc = FJA_ERR_HAL_IO; /* a refused current write latches a fault */
    ticks(1);
    fake.set_current_rc = 0;
    assert_true(fake.last_fault_output);
    queue_cmd(&fake, 1, (fja_cmd_t){.kind = FJA_CMD_CLEAR_FAULT});
    ticks(1);
    assert_int_equal(tel()->can_rx_ok, 1);
    ticks(1); /* cleared on the tick after, on its fresh checks */
    assert_int_equal(tel()->ctrl.fault, 0);
    assert_false(fake.last_fault_output);
}

static void test_app_takes_at_most_four_frames_per_tick(void **state)
{
    (void)state;
    ticks(1);
    for (int i = 1; i <= 6; ++i) {
        queue_cmd(&fake, 1, (fja_cmd_t){.kind = FJA_CMD_SET_TORQUE, .tau_des_nm = (float)i});
    }
    ticks(1);
    assert_int_equal(tel()->can_rx_ok, FJA_APP_MAX_RX_PER_TICK);
    assert_int_equal(fake.rx_count, 6 - FJA_APP_MAX_RX_PER_TICK);
    assert_true(fja_app_setpoint(&app)->tau_des_nm == 4.0f);
    ticks(1);
    assert_int_equal(fake.rx_count, 0);
    assert_true(fja_app_setpoint(&app)->tau_des_nm == 6.0f);
}

static void test_app_counts_receive_error_and_stops_reading(void **state)
{
    (void)state;
    queue_cmd(&fake, 1, (fja_cmd_t){.kind = FJA_CMD_CLEAR_FAULT});
    fake.receive_rc = FJA_ERR_HAL_IO;
    ticks(1);
    assert_int_equal(tel()->hal_errors, 1);
    assert_int_equal(fake.receive_calls, 1);
    assert_int_equal(fake.rx_count, 1);
}

/* ---- command timeout ----------------------------------------------------------------- */

static void test_app_command_timeout_faults_an_active_mode(void **state)
{
    (void)state;
    cfg.command_timeout_ticks = 10u;
    heartbeat = false;
    reinit();
    queue_cmd(&fake, 1, (fja_cmd_t){.kind = FJA_CMD_SET_MODE, .mode = FJA_MODE_ZERO_TORQUE});
    ticks(1);
    assert_int_equal(tel()->ctrl.mode, FJA_MODE_ZERO_TORQUE);
    ticks(9);
    assert_int_equal(tel()->ctrl.fault, 0);
    assert_false(fake.last_fault_output);
    ticks(1); /* the tenth tick without a command */
    assert_faulted_safe(FJA_FAULT_BIT_EXTERNAL);
}

static void test_app_command_frames_keep_the_timeout_from_expiring(void **state)
{
    (void)state;
    cfg.command_timeout_ticks = 10u;
    heartbeat = false;
    reinit();
    queue_cmd(&fake, 1, (fja_cmd_t){.kind = FJA_CMD_SET_MODE, .mode = FJA_MODE_TORQUE});
    for (int i = 0; i < 50; ++i) {
        queue_cmd(&fake, 1, (fja_cmd_t){.kind = FJA_CMD_SET_TORQUE, .tau_des_nm = 2.0f});
        ticks(9);
    }
    assert_int_equal(tel()->ctrl.fault, 0);
    assert_int_equal(tel()->ctrl.mode, FJA_MODE_TORQUE);
}

static void test_app_rejected_frames_do_not_restart_the_timeout(void **state)
{
    (void)state;
    cfg.command_timeout_ticks = 10u;
    heartbeat = false;
    reinit();
    queue_cmd(&fake, 1, (fja_cmd_t){.kind = FJA_CMD_SET_MODE, .mode = FJA_MODE_TORQUE});
    ticks(1);
    for (int i = 0; i < 10; ++i) {
        const fja_hal_can_frame_t bad = raw_frame(FJA_CAN_FN_SET_TORQUE, 1, 2);
        queue_frame(&bad);
        ticks(1);
    }
    assert_faulted_safe(FJA_FAULT_BIT_EXTERNAL);
}

static void test_app_command_timeout_is_not_armed_while_disabled(void **state)
{
    (void)state;
    cfg.command_timeout_ticks = 10u;
    heartbeat = false;
    reinit();
    ticks(1000);
    assert_int_equal(tel()->ctrl.fault, 0);
}

static void test_app_command_watchdog_is_on_by_default_at_100_ticks(void **state)
{
    (void)state;
    assert_int_equal(cfg.command_timeout_ticks, 100u);
    assert_int_equal(tel()->warnings, 0u);
    run_torque_mode(); /* its commands, then heartbeats */
    heartbeat = false;
    fja_hal_fake_clear_tx(&fake);
    /* The last heartbeat came with the last tick: that tick is the first
     * of the 100. */
    ticks(98);
    assert_int_equal(tel()->fault_causes, 0u);
    ticks(1);
    assert_int_equal(tel()->fault_code, FJA_FAULT_WATCHDOG);
    assert_true(tel()->fault_value == 100.0f);
    assert_faulted_safe(FJA_FAULT_BIT_EXTERNAL);
    fja_can_fault_t ev;
    assert_int_equal(fja_can_decode_fault(last_tx(&fake, FJA_CAN_FN_FAULT), NULL, &ev), FJA_OK);
    assert_int_equal(ev.code, FJA_FAULT_WATCHDOG);
    assert_int_equal(ev.tick, tel()->ticks);
    assert_int_equal(tel()->fault_count[FJA_FAULT_WATCHDOG], 1u);
    /* A HEARTBEAT frame is a command like any other. */
    command_ok((fja_cmd_t){.kind = FJA_CMD_CLEAR_FAULT});
    heartbeat = true;
    ticks(1);
    assert_int_equal(tel()->fault_causes, 0u);
    run_torque_mode();
    heartbeat = false;
    for (int i = 0; i < 10; ++i) {
        ticks(90);
        queue_cmd(&fake, 1, (fja_cmd_t){.kind = FJA_CMD_HEARTBEAT});
    }
    assert_int_equal(tel()->fault_causes, 0u);
    assert_int_equal(tel()->fault_count[FJA_FAULT_WATCHDOG], 1u);
}

static void test_app_command_timeout_of_zero_is_off_with_a_status_warning(void **state)
{
    (void)state;
    cfg.command_timeout_ticks = 0u;
    heartbeat = false;
    reinit();
    assert_int_equal(tel()->warnings, FJA_APP_WARN_WATCHDOG_OFF);
    run_torque_mode();
    ticks(2000);
    assert_int_equal(tel()->ctrl.fault, 0);
    assert_int_equal(tel()->ctrl.mode, FJA_MODE_TORQUE);
    fja_can_status_t st;
    assert_int_equal(fja_can_decode_status(last_tx(&fake, FJA_CAN_FN_STATUS), NULL, &st), FJA_OK);
    assert_true((st.status & FJA_CAN_STATUS_WARN) != 0u);
}

/* ---- outputs and telemetry -------------------------------------------------------------- */

static void test_app_writes_current_and_fault_output_once_per_tick(void **state)
{
    (void)state;
    ticks(25);
    assert_int_equal(fake.current_calls, 25);
    assert_int_equal(fake.fault_output_calls, 25);
    assert_int_equal(fake.read_calls, 25);
    for (uint32_t i = 0; i < 25; ++i) {
        assert_true(fake.current_a[i] == 0.0f); /* DISABLED */
        assert_false(fake.fault_output[i]);
    }
}

static void test_app_drives_fault_output_only_while_faulted(void **state)
{
    (void)state;
    ticks(10);
    fake.joint.valid = false;
    ticks(5);
    fake.joint.valid = true;
    ticks(5);
    command_ok((fja_cmd_t){.kind = FJA_CMD_CLEAR_FAULT});
    ticks(10);
    assert_int_equal(fake.fault_output_calls, 30);
    for (uint32_t i = 0; i < 30; ++i) {
        const bool want = (i >= 10 && i < 20);
        assert_int_equal(fake.fault_output[i], want);
    }
}

static void test_app_follows_the_controller_current_in_torque_mode(void **state)
{
    (void)state;
    run_torque_mode();
    assert_true(fake.last_current_a == tel()->ctrl.current_a);
    assert_true(fabsf(fake.last_current_a) <= cfg.ctrl.current_max_a + 1e-4f);
}

static void
test_app_failed_current_write_latches_fault_and_drives_fault_output_at_once(void **state)
{
    (void)state;
    run_torque_mode();
    fake.set_current_rc = FJA_ERR_HAL_IO;
    ticks(1);
    assert_true(fake.last_fault_output);
    assert_true((tel()->ctrl.fault & FJA_FAULT_BIT_EXTERNAL) != 0u);
    assert_int_equal(tel()->hal_errors, 1);
    fake.set_current_rc = 0;
    ticks(1);
    assert_faulted_safe(FJA_FAULT_BIT_EXTERNAL);
}

/* ---- the sensing part's named faults ------------------------------------------ */

static void test_app_drive_fault_named_by_the_part_latches_that_cause_on_its_tick(void **state)
{
    (void)state;
    run_torque_mode();
    fja_hal_fake_clear_tx(&fake);
    const uint32_t tick = tel()->ticks + 1u;
    fake.sense_fault_on = true;
    fake.sense_fault =
        (fja_hal_sense_fault_t){.cause = (uint8_t)FJA_FAULT_DRIVE_EMCY, .value = (float)0x231003};
    ticks(1);
    /* that tick: the cause the part named, its value, zero current, fault line on */
    assert_int_equal(tel()->fault_code, FJA_FAULT_DRIVE_EMCY);
    assert_int_equal(tel()->fault_tick, tick);
    assert_float_equal(tel()->fault_value, (float)0x231003, 0.0f);
    assert_int_equal(tel()->fault_count[FJA_FAULT_DRIVE_EMCY], 1);
    assert_faulted_safe(FJA_FAULT_BIT_EXTERNAL);
    /* the zero was written and taken: no write failure, no encoder fault */
    assert_int_equal(tel()->fault_causes, 1u << FJA_FAULT_DRIVE_EMCY);
    fja_can_fault_t ev;
    assert_non_null(fault_frame_of((uint8_t)FJA_FAULT_DRIVE_EMCY, &ev));
    assert_int_equal(ev.tick, tick & 0xFFFFFFu);
    assert_int_equal((uint32_t)ev.value, 0x231003u);
    /* asked once per tick, right after the encoders were read */
    assert_int_equal(fake.sense_fault_calls, tel()->ticks);
    assert_int_equal(fake.sense_fault_after, fake.read_calls);
    /* one event per latching while the part keeps naming it */
    ticks(5);
    assert_int_equal(count_tx(&fake, FJA_CAN_FN_FAULT), 1);
    assert_int_equal(tel()->fault_count[FJA_FAULT_DRIVE_EMCY], 1);
}

static void test_app_drive_fault_persists_while_the_part_names_it(void **state)
{
    (void)state;
    run_torque_mode();
    fake.sense_fault_on = true;
    fake.sense_fault =
        (fja_hal_sense_fault_t){.cause = (uint8_t)FJA_FAULT_DRIVE_HEARTBEAT, .value = -1.0f};
    ticks(2);
    assert_int_equal(tel()->fault_code, FJA_FAULT_DRIVE_HEARTBEAT);
    assert_float_equal(tel()->fault_value, -1.0f, 0.0f);
    assert_int_equal(fja_app_command(&app, &(fja_cmd_t){.kind = FJA_CMD_CLEAR_FAULT}),
                     FJA_ERR_CAN_CAUSE_PERSISTS);
    ticks(2);
    assert_faulted_safe(FJA_FAULT_BIT_EXTERNAL);
    fake.sense_fault_on = false; /* the drive's heartbeat back, its fault cleared */
    ticks(1);
    command_ok((fja_cmd_t){.kind = FJA_CMD_CLEAR_FAULT});
    ticks(1);
    assert_int_equal(tel()->ctrl.fault, 0u);
    assert_int_equal(tel()->fault_code, FJA_FAULT_NONE);
}

static void test_app_drive_pdo_fault_comes_before_the_encoder_faults_it_explains(void **state)
{
    (void)state;
    run_torque_mode();
    fja_hal_fake_clear_tx(&fake);
    fake.sense_fault_on = true;
    fake.sense_fault =
        (fja_hal_sense_fault_t){.cause = (uint8_t)FJA_FAULT_DRIVE_PDO, .value = (float)0x612};
    fake.motor.valid = false;
    fake.joint.valid = false;
    ticks(1);
    assert_int_equal(tel()->fault_code, FJA_FAULT_DRIVE_PDO);
    assert_float_equal(tel()->fault_value, (float)0x612, 0.0f);
    assert_true((tel()->fault_causes & (1u << FJA_FAULT_ENC_MOTOR)) != 0u);
    assert_faulted_safe(FJA_FAULT_BIT_SENSOR);
    /* the drive's cause is the first FAULT frame of the tick */
    fja_can_fault_t ev;
    assert_int_equal(fja_can_decode_fault(&fake.tx[0], NULL, &ev), FJA_OK);
    assert_int_equal(ev.code, FJA_FAULT_DRIVE_PDO);
}

static void test_app_sensing_part_naming_no_cause_latches_sensor(void **state)
{
    (void)state;
    run_torque_mode();
    fake.sense_fault_on = true;
    fake.sense_fault = (fja_hal_sense_fault_t){.cause = 200u, .value = 1.0f};
    ticks(1);
    assert_int_equal(tel()->fault_code, FJA_FAULT_SENSOR);
    assert_float_equal(tel()->fault_value, 200.0f, 0.0f);
    assert_faulted_safe(FJA_FAULT_BIT_SENSOR);
}

static void test_app_sends_status_every_telemetry_div_ticks(void **state)
{
    (void)state;
    cfg.telemetry_div = 5u;
    reinit();
    ticks(4);
    assert_int_equal(count_tx(&fake, FJA_CAN_FN_STATUS), 0);
    ticks(16);
    assert_int_equal(count_tx(&fake, FJA_CAN_FN_STATUS), 4);
    for (uint32_t i = 0; i < 4; ++i) {
        const fja_hal_can_frame_t *f = fja_hal_fake_tx(&fake, i);
        assert_int_equal(f->id, FJA_CAN_CMD_PREFIX + 0x440u + 1u);
        fja_can_status_t st;
        assert_int_equal(fja_can_decode_status(f, NULL, &st), FJA_OK);
        assert_int_equal(st.counter, i);
        assert_int_equal(st.mode, FJA_MODE_DISABLED);
    }
}

static void test_app_status_frame_reports_mode_fault_and_torque(void **state)
{
    (void)state;
    run_torque_mode();
    fja_hal_fake_clear_tx(&fake);
    ticks(cfg.telemetry_div);
    fja_can_status_t st;
    assert_int_equal(fja_can_decode_status(last_tx(&fake, FJA_CAN_FN_STATUS), NULL, &st), FJA_OK);
    assert_int_equal(st.mode, FJA_MODE_TORQUE);
    assert_int_equal(st.fault, 0);
    assert_float_equal(st.tau_des_nm, 4.0f, 0.005f);
    assert_float_equal(st.tau_a_nm, tel()->ctrl.tau_a_nm, 0.005f);

    fake.joint.valid = false;
    fja_hal_fake_clear_tx(&fake);
    ticks(cfg.telemetry_div);
    assert_int_equal(fja_can_decode_status(last_tx(&fake, FJA_CAN_FN_STATUS), NULL, &st), FJA_OK);
    assert_int_equal(st.fault, FJA_FAULT_BIT_SENSOR);
    assert_true((st.status & FJA_STATUS_FAULTED) != 0u);
}

/* A clip by the loop itself that lasts a few ticks between two STATUS
 * frames is carried by the next STATUS (sticky), counted, and gone from the
 * one after. */
static void test_app_clip_bits_are_sticky_until_the_next_status(void **state)
{
    (void)state;
    cfg.telemetry_div = 10u;
    reinit();
    ticks(10); /* STATUS on tick 10 */
    command_ok((fja_cmd_t){.kind = FJA_CMD_SET_MODE, .mode = FJA_MODE_IMPEDANCE});
    /* 100 N m/rad towards 1 rad asks 100 N m of a 30 N m limit. */
    command_ok((fja_cmd_t){.kind = FJA_CMD_SET_IMPEDANCE,
                           .imp_setpoint_rad = 1.0f,
                           .imp_stiffness_nm_rad = cfg.ctrl.imp_stiffness_max_nm_rad});
    fja_hal_fake_clear_tx(&fake);
    ticks(3);
    const uint32_t clipped = tel()->tau_des_clip_ticks;
    assert_true(clipped >= 1u && clipped <= 3u);
    command_ok((fja_cmd_t){.kind = FJA_CMD_SET_IMPEDANCE,
                           .imp_setpoint_rad = 0.0f,
                           .imp_stiffness_nm_rad = cfg.ctrl.imp_stiffness_max_nm_rad});
    ticks(6); /* tick 19: none clipped now */
    assert_true((tel()->ctrl.status & FJA_STATUS_TAU_DES_CLIPPED) == 0u);
    assert_int_equal(count_tx(&fake, FJA_CAN_FN_STATUS), 0);
    ticks(1); /* tick 20: STATUS */
    assert_true((tel()->ctrl.status & FJA_STATUS_TAU_DES_CLIPPED) == 0u);
    fja_can_status_t st;
    assert_int_equal(fja_can_decode_status(last_tx(&fake, FJA_CAN_FN_STATUS), NULL, &st), FJA_OK);
    assert_true((st.status & FJA_STATUS_TAU_DES_CLIPPED) != 0u);
    assert_int_equal(tel()->tau_des_clip_ticks, clipped);
    uint32_t v = 0u;
    assert_int_equal(fja_app_param_read(&app, FJA_PARAMS_INDEX_CLIP_TAU, &v), FJA_OK);
    assert_int_equal(v, clipped);
    fja_hal_fake_clear_tx(&fake);
    ticks(10);
    assert_int_equal(fja_can_decode_status(last_tx(&fake, FJA_CAN_FN_STATUS), NULL, &st), FJA_OK);
    assert_true((st.status & FJA_STATUS_TAU_DES_CLIPPED) == 0u);
}

/* A STATUS frame the port refuses does not take the sticky bits with it:
 * the next STATUS the port takes carries them. */
static void test_app_clip_bits_stay_when_the_status_frame_is_refused(void **state)
{
    (void)state;
    cfg.telemetry_div = 10u;
    reinit();
    ticks(10);
    command_ok((fja_cmd_t){.kind = FJA_CMD_SET_MODE, .mode = FJA_MODE_IMPEDANCE});
    command_ok((fja_cmd_t){.kind = FJA_CMD_SET_IMPEDANCE,
                           .imp_setpoint_rad = 1.0f,
                           .imp_stiffness_nm_rad = cfg.ctrl.imp_stiffness_max_nm_rad});
    ticks(2);
    assert_true(tel()->tau_des_clip_ticks > 0u);
    command_ok((fja_cmd_t){.kind = FJA_CMD_SET_IMPEDANCE,
                           .imp_setpoint_rad = 0.0f,
                           .imp_stiffness_nm_rad = cfg.ctrl.imp_stiffness_max_nm_rad});
    ticks(7);
    fake.send_rc = FJA_ERR_HAL_FULL;
    ticks(1); /* tick 20: its STATUS refused */
    fake.send_rc = 0;
    fja_hal_fake_clear_tx(&fake);
    ticks(10); /* tick 30 */
    fja_can_status_t st;
    assert_int_equal(fja_can_decode_status(last_tx(&fake, FJA_CAN_FN_STATUS), NULL, &st), FJA_OK);
    assert_true((st.status & FJA_STATUS_TAU_DES_CLIPPED) != 0u);
}

/* A FAULT event raised while the bus is off is refused by the port; it is
 * kept and sent once the port takes frames again, exactly once. */
static void test_app_fault_event_is_retried_until_sent_after_bus_off(void **state)
{
    (void)state;
    cfg.telemetry_div = 0u;
    reinit();
    ticks(2);
    fake.can_status.state = FJA_HAL_CAN_BUS_OFF;
    fake.send_rc = FJA_ERR_HAL_IO;
    ticks(5);
    assert_int_equal(tel()->fault_code, FJA_FAULT_BUS_OFF);
    assert_int_equal(count_tx(&fake, FJA_CAN_FN_FAULT), 0);
    assert_true(fake.tx_dropped >= 5u); /* tried on every tick */
    fake.can_status.state = FJA_HAL_CAN_ERROR_ACTIVE;
    fake.send_rc = 0;
    ticks(1);
    assert_int_equal(count_tx(&fake, FJA_CAN_FN_FAULT), 1);
    fja_can_fault_t ev;
    assert_int_equal(fja_can_decode_fault(last_tx(&fake, FJA_CAN_FN_FAULT), NULL, &ev), FJA_OK);
    assert_int_equal(ev.code, FJA_FAULT_BUS_OFF);
    ticks(5);
    assert_int_equal(count_tx(&fake, FJA_CAN_FN_FAULT), 1);
    assert_int_equal(tel()->fault_lost, 0u);
}

/* More events than the queue holds while nothing can be sent: the oldest
 * are kept and sent in order, the rest counted as lost. */
static void test_app_fault_events_beyond_the_queue_are_counted_lost(void **state)
{
    (void)state;
    cfg.telemetry_div = 0u;
    reinit();
    ticks(1);
    fake.send_rc = FJA_ERR_HAL_FULL;
    const uint32_t extra = 3u;
    for (uint32_t i = 0; i < FJA_APP_FAULT_QUEUE + extra; ++i) {
        fake.joint.valid = false; /* ENC_JOINT latches again after each clear */
        ticks(1);
        fake.joint.valid = true; /* the cause gone: CLEAR_FAULT is taken */
        ticks(1);
        assert_int_equal(fja_app_command(&app, &(fja_cmd_t){.kind = FJA_CMD_CLEAR_FAULT}), FJA_OK);
        ticks(1); /* the clear acts after this tick's checks */
    }
    assert_int_equal(tel()->fault_lost, extra);
    uint32_t v = 0u;
    assert_int_equal(fja_app_param_read(&app, FJA_PARAMS_INDEX_FAULT_LOST, &v), FJA_OK);
    assert_int_equal(v, extra);
    fake.joint.valid = true;
    fake.send_rc = 0;
    ticks(FJA_APP_FAULT_QUEUE); /* the port takes them as fast as they come */
    assert_int_equal(count_tx(&fake, FJA_CAN_FN_FAULT), FJA_APP_FAULT_QUEUE);
    uint32_t prev_tick = 0u;
    for (uint32_t i = 0; fja_hal_fake_tx(&fake, i) != NULL; ++i) {
        fja_can_fault_t ev;
        if (fja_can_decode_fault(fja_hal_fake_tx(&fake, i), NULL, &ev) == FJA_OK) {
            assert_int_equal(ev.code, FJA_FAULT_ENC_JOINT);
            assert_true(ev.tick > prev_tick); /* oldest first */
            prev_tick = ev.tick;
        }
    }
}

/* Error-warning and error-passive raise the bus warning (STATUS WARN); it
 * is held until a STATUS frame has carried it, then drops when the port is
 * error-active again.  No fault: the node still takes part in the bus. */
static void test_app_error_passive_and_warning_raise_the_bus_warning(void **state)
{
    (void)state;
    cfg.telemetry_div = 5u;
    reinit();
    ticks(5);
    fja_can_status_t st;
    assert_int_equal(fja_can_decode_status(last_tx(&fake, FJA_CAN_FN_STATUS), NULL, &st), FJA_OK);
    assert_true((st.status & FJA_CAN_STATUS_WARN) == 0u);
    const fja_hal_can_state_t states[] = {FJA_HAL_CAN_ERROR_WARNING, FJA_HAL_CAN_ERROR_PASSIVE};
    for (size_t k = 0; k < 2u; ++k) {
        fake.can_status.state = states[k];
        ticks(1); /* one tick of it, between two STATUS frames */
        assert_true((tel()->warnings & FJA_APP_WARN_BUS_ERRORS) != 0u);
        fake.can_status.state = FJA_HAL_CAN_ERROR_ACTIVE;
        fja_hal_fake_clear_tx(&fake);
        ticks(4);
        assert_int_equal(fja_can_decode_status(last_tx(&fake, FJA_CAN_FN_STATUS), NULL, &st),
                         FJA_OK);
        assert_true((st.status & FJA_CAN_STATUS_WARN) != 0u);
        assert_int_equal(tel()->fault_causes, 0u);
        ticks(5);
        assert_int_equal(fja_can_decode_status(last_tx(&fake, FJA_CAN_FN_STATUS), NULL, &st),
                         FJA_OK);
        assert_true((st.status & FJA_CAN_STATUS_WARN) == 0u);
        assert_true((tel()->warnings & FJA_APP_WARN_BUS_ERRORS) == 0u);
    }
}

/* Frames the port's receive queue dropped are reported. */
static void test_app_reports_frames_the_receive_queue_dropped(void **state)
{
    (void)state;
    fake.can_status.rx_overruns = 168u;
    ticks(1);
    assert_int_equal(tel()->can_rx_dropped, 168u);
    uint32_t v = 0u;
    assert_int_equal(fja_app_param_read(&app, FJA_PARAMS_INDEX_RX_DROPPED, &v), FJA_OK);
    assert_int_equal(v, 168u);
}

static void test_app_telemetry_div_zero_sends_nothing(void **state)
{
    (void)state;
    cfg.telemetry_div = 0u;
    reinit();
    ticks(100);
    assert_int_equal(fake.tx_count, 0);
}

static void test_app_sends_state_every_state_div_ticks_with_the_joint_figures(void **state)
{
    (void)state;
    cfg.state_div = 1u;
    reinit();
    run_torque_mode(); /* 301 ticks */
    /* then the joint turning, one joint count a tick (0.38 rad/s) with the
     * motor beside it, so that the frame's velocity is not a zero */
    const uint32_t motor_per_joint =
        (uint32_t)(cfg.motor_enc.counts_per_rev / cfg.joint_enc.counts_per_rev);
    for (uint32_t k = 1u; k <= 20u; ++k) {
        tick_at(fake.motor.raw + motor_per_joint, fake.joint.raw + 1u);
    }
    assert_int_equal(tel()->fault_causes, 0u);
    assert_int_equal(count_tx(&fake, FJA_CAN_FN_STATE), 321);
    fja_can_state_t st;
    uint8_t node = 0;
    assert_int_equal(fja_can_decode_state(last_tx(&fake, FJA_CAN_FN_STATE), &node, &st), FJA_OK);
    assert_int_equal(node, cfg.can_node_id);
    assert_int_equal(st.counter, 320u & 0x0Fu); /* the 321st frame */
    assert_float_equal(st.angle_rad, tel()->theta_h_rad, 0.5e-4f);
    assert_true(st.velocity_rad_s > 0.1f);
    assert_float_equal(st.velocity_rad_s, fja_ctrl_joint_velocity_rad_s(fja_app_ctrl(&app)),
                       0.5e-3f);
    assert_float_equal(st.tau_a_nm, tel()->ctrl.tau_a_nm, 0.005f);
    assert_float_equal(st.current_a, tel()->current_cmd_a, 0.005f);
    assert_true(fabsf(st.current_a) > 0.01f);

    cfg.state_div = 7u;
    reinit();
    fja_hal_fake_clear_tx(&fake);
    ticks(6);
    assert_int_equal(count_tx(&fake, FJA_CAN_FN_STATE), 0);
    ticks(15);
    assert_int_equal(count_tx(&fake, FJA_CAN_FN_STATE), 3);
}

static void test_app_state_is_off_by_default_and_answers_set_points_when_asked(void **state)
{
    (void)state;
    fja_hal_fake_clear_tx(&fake);
    queue_cmd(&fake, 1u, (fja_cmd_t){.kind = FJA_CMD_SET_TORQUE, .tau_des_nm = 1.0f});
    ticks(50);
    assert_int_equal(count_tx(&fake, FJA_CAN_FN_STATE), 0);

    cfg.state_reply = true;
    reinit();
    fja_hal_fake_clear_tx(&fake);
    ticks(3);
    assert_int_equal(count_tx(&fake, FJA_CAN_FN_STATE), 0);
    queue_cmd(&fake, 1u, (fja_cmd_t){.kind = FJA_CMD_SET_TORQUE, .tau_des_nm = 1.0f});
    ticks(1);
    assert_int_equal(count_tx(&fake, FJA_CAN_FN_STATE), 1);
    /* two set points in one tick: one STATE; a refused one: none */
    queue_cmd(&fake, 1u, (fja_cmd_t){.kind = FJA_CMD_SET_TORQUE, .tau_des_nm = 2.0f});
    queue_cmd(&fake, 1u, (fja_cmd_t){.kind = FJA_CMD_SET_IMPEDANCE, .imp_stiffness_nm_rad = 10.0f});
    ticks(1);
    assert_int_equal(count_tx(&fake, FJA_CAN_FN_STATE), 2);
    queue_cmd(&fake, 1u, (fja_cmd_t){.kind = FJA_CMD_SET_TORQUE, .tau_des_nm = 1.0e4f});
    ticks(1);
    assert_int_equal(count_tx(&fake, FJA_CAN_FN_ERROR), 1);
    assert_int_equal(count_tx(&fake, FJA_CAN_FN_STATE), 2);
    /* with the stream every tick as well: still one frame per tick */
    cfg.state_div = 1u;
    reinit();
    fja_hal_fake_clear_tx(&fake);
    queue_cmd(&fake, 1u, (fja_cmd_t){.kind = FJA_CMD_SET_TORQUE, .tau_des_nm = 1.0f});
    ticks(2);
    assert_int_equal(count_tx(&fake, FJA_CAN_FN_STATE), 2);
}

static void test_app_counts_frames_the_tx_queue_refuses_without_faulting(void **state)
{
    (void)state;
    fake.send_rc = FJA_ERR_HAL_FULL;
    ticks(30);
    assert_int_equal(tel()->can_tx_dropped, 3);
    assert_int_equal(fake.tx_dropped, 3);
    assert_int_equal(tel()->ctrl.fault, 0);
}

static void test_app_step_without_initialised_app_goes_to_safe_state(void **state)
{
    (void)state;
    static fja_app_t blank;
    memset(&blank, 0, sizeof blank);
    fja_app_step(&blank, &hal);
    assert_int_equal(fake.current_calls, 1);
    assert_true(fake.last_current_a == 0.0f);
    assert_true(fake.last_fault_output);
    fja_app_step(NULL, &hal);
    assert_int_equal(fake.fault_output_calls, 2);
    fja_app_step(&app, NULL); /* nothing to drive; must not crash */
    assert_null(fja_app_telemetry(NULL));
}

/* ---- identification (IDENT) ----------------------------------------------------------- */

/* PRBS, 3 ticks per bit, +-1 A about +0.5 A: never zero, so a zero current
 * can only be the application's. */
static fja_cmd_t ident_prbs(float duration_s)
{
    return (fja_cmd_t){.kind = FJA_CMD_START_IDENT,
                       .ident_kind = FJA_IDENT_PRBS,
                       .ident_amplitude_a = 1.0f,
                       .ident_bias_a = 0.5f,
                       .ident_duration_s = duration_s,
                       .ident_prbs_hold_ticks = 3u};
}

/* The generator the application must reproduce, for the same command. */
static void ident_reference(fja_ident_t *g, fja_ident_cfg_t *gc, const fja_cmd_t *c)
{
    *gc = (fja_ident_cfg_t){
        .kind = c->ident_kind,
        .period_s = cfg.ctrl.design.period_s,
        .current_limit_a = cfg.ctrl.current_max_a,
        .amplitude_a = c->ident_amplitude_a,
        .bias_a = c->ident_bias_a,
        .duration_s = c->ident_duration_s,
        .prbs_order = c->ident_prbs_order != 0u ? c->ident_prbs_order : 11u,
        .prbs_hold_ticks = c->ident_prbs_hold_ticks != 0u ? c->ident_prbs_hold_ticks : 25u,
        .prbs_seed = c->ident_prbs_seed != 0u ? c->ident_prbs_seed : 1u,
        .chirp_f0_hz = c->ident_chirp_f0_hz,
        .chirp_f1_hz = c->ident_chirp_f1_hz,
    };
    assert_int_equal(fja_ident_init(g, gc), FJA_OK);
}

/* Refused for its own reason: armed first where arming is allowed. */
static void expect_ident_refused(const fja_cmd_t *c, int err)
{
    static fja_app_t before;
    (void)fja_app_command(&app, &(fja_cmd_t){.kind = FJA_CMD_ARM_IDENT});
    memcpy(&before, &app, sizeof app);
    assert_int_equal(fja_app_command(&app, c), err);
    assert_memory_equal(&before, &app, sizeof app);
}

static void test_app_ident_is_refused_unless_disabled_and_fault_free(void **state)
{
    (void)state;
    const fja_cmd_t start = ident_prbs(1.0f);
    /* An active mode. */
    run_torque_mode();
    expect_ident_refused(&start, FJA_ERR_STATE);
    /* A latched fault, even once the controller is DISABLED again. */
    fake.joint.valid = false;
    ticks(1);
    fake.joint.valid = true;
    ticks(3);
    assert_int_equal(tel()->ctrl.mode, FJA_MODE_DISABLED);
    assert_true(tel()->ctrl.fault != 0u);
    expect_ident_refused(&start, FJA_ERR_STATE);
    command_ok((fja_cmd_t){.kind = FJA_CMD_CLEAR_FAULT});
    ticks(1);
    command_ok(start);
    assert_int_equal(tel()->ident_state, FJA_APP_IDENT_RUNNING);
    /* Already running: neither a second start nor an active mode. */
    expect_ident_refused(&start, FJA_ERR_STATE);
    const fja_cmd_t torque = {.kind = FJA_CMD_SET_MODE, .mode = FJA_MODE_TORQUE};
    expect_ident_refused(&torque, FJA_ERR_STATE);
    ticks(5);
    assert_int_equal(tel()->ctrl.mode, FJA_MODE_DISABLED);
    assert_int_equal(tel()->ident_state, FJA_APP_IDENT_RUNNING);
}

static void test_app_ident_rejects_bad_parameters_with_state_unchanged(void **state)
{
    (void)state;
    ticks(2);
    const fja_cmd_t ok = ident_prbs(1.0f);
    struct {
        fja_cmd_t c;
        int err;
    } bad[16];
    size_t n = 0;
#define BAD(field, value, e)      \
    do {                          \
        bad[n].c = ok;            \
        bad[n].c.field = (value); \
        bad[n].err = (e);         \
        n++;                      \
    } while (0)
    BAD(ident_amplitude_a, 2.51f, FJA_ERR_RANGE); /* 2.51 + 0.5 > 50 % of 6 A */
    BAD(ident_amplitude_a, 0.0f, FJA_ERR_RANGE);
    BAD(ident_amplitude_a, -1.0f, FJA_ERR_RANGE);
    BAD(ident_bias_a, -2.1f, FJA_ERR_RANGE);
    BAD(ident_duration_s, 0.0f, FJA_ERR_RANGE);
    BAD(ident_duration_s, 3601.0f, FJA_ERR_RANGE);
    BAD(ident_duration_s, NAN, FJA_ERR_NONFINITE);
    BAD(ident_amplitude_a, INFINITY, FJA_ERR_NONFINITE);
    BAD(ident_kind, (fja_ident_kind_t)7, FJA_ERR_RANGE);
    BAD(ident_prbs_order, 2u, FJA_ERR_RANGE);
    BAD(ident_prbs_order, 32u, FJA_ERR_RANGE);
#undef BAD
    fja_cmd_t chirp = ok;
    chirp.ident_kind = FJA_IDENT_CHIRP;
    chirp.ident_chirp_f0_hz = 1.0f;
    chirp.ident_chirp_f1_hz = 600.0f; /* above Nyquist */
    bad[n].c = chirp;
    bad[n++].err = FJA_ERR_RANGE;
    chirp.ident_chirp_f1_hz = 0.0f; /* a half-given band */
    bad[n].c = chirp;
    bad[n++].err = FJA_ERR_RANGE;
    for (size_t i = 0; i < n; ++i) {
        expect_ident_refused(&bad[i].c, bad[i].err);
    }
    assert_int_equal(tel()->ident_state, FJA_APP_IDENT_IDLE);
    ticks(10);
    assert_int_equal(fake.tx_count, count_tx(&fake, FJA_CAN_FN_STATUS)); /* no IDENT_LOG */
    for (uint32_t i = 0; i < fake.current_calls; ++i) {
        assert_true(fake.current_a[i] == 0.0f);
    }
    /* The bound is the application's current limit: 50 % of 2 A here. */
    cfg.ctrl.current_max_a = 2.0f;
    reinit();
    fja_cmd_t c = ok;
    c.ident_bias_a = 0.0f;
    c.ident_amplitude_a = 1.01f;
    expect_ident_refused(&c, FJA_ERR_RANGE);
    c.ident_amplitude_a = 1.0f;
    command_ok(c);
}

static void test_app_ident_writes_the_generators_current_within_its_bound(void **state)
{
    (void)state;
    fja_cmd_t cmds[2] = {ident_prbs(0.3f), ident_prbs(0.3f)};
    cmds[1].ident_kind = FJA_IDENT_CHIRP;
    cmds[1].ident_amplitude_a = 2.0f;
    cmds[1].ident_bias_a = -1.0f;
    cmds[1].ident_chirp_f0_hz = 1.0f;
    cmds[1].ident_chirp_f1_hz = 200.0f;
    const float tau_per_a = cfg.ctrl.gear_ratio * cfg.ctrl.torque_constant_nm_a;
    for (size_t k = 0; k < 2; ++k) {
        reinit();
        fake_reset();
        static fja_ident_t ref;
        static fja_ident_cfg_t ref_cfg;
        ident_reference(&ref, &ref_cfg, &cmds[k]);
        const float bound = fabsf(cmds[k].ident_bias_a) + cmds[k].ident_amplitude_a;
        command_ok(cmds[k]);
        assert_int_equal(tel()->ident_length_ticks, 300);
        for (uint32_t n = 0; n < 300u; ++n) {
            ticks(1);
            const float want = fja_ident_step(&ref);
            assert_true(fake.last_current_a == want); /* bit for bit */
            assert_true(fabsf(fake.last_current_a) <= bound);
            assert_true(fabsf(fake.last_current_a) <= 0.5f * cfg.ctrl.current_max_a);
            assert_false(fake.last_fault_output);
            assert_int_equal(tel()->ctrl.mode, FJA_MODE_DISABLED);
            assert_int_equal(tel()->ctrl.fault, 0);
            assert_true(tel()->current_cmd_a == want);
            assert_true(tel()->ident_current_a == want);
            assert_true(tel()->ctrl.current_a == 0.0f); /* the controller's own: DISABLED */
            /* The controller's DOB is told the command actually applied. */
            assert_float_equal(fja_ctrl_applied_nm(fja_app_ctrl(&app)), want * tau_per_a, 1e-6f);
        }
        assert_int_equal(fake.current_calls, 300);
    }
}

static void test_app_ident_deflection_fault_aborts_with_zero_current_the_same_tick(void **state)
{
    (void)state;
    command_ok(ident_prbs(10.0f));
    /* The motor winds the spring up at 3 rad/s (under the velocity limit)
     * against the grounded joint, until the deflection limit trips. */
    uint32_t n = 0;
    uint32_t motor = 0;
    for (;;) {
        motor += 200u;
        tick_at(motor, 0u);
        n++;
        if (tel()->ctrl.fault != 0u) {
            break;
        }
        assert_true(fake.last_current_a != 0.0f);
        assert_int_equal(tel()->ident_state, FJA_APP_IDENT_RUNNING);
        assert_true(n < 200u);
    }
    assert_int_equal(tel()->ctrl.fault, FJA_FAULT_BIT_DEFLECTION);
    assert_true(fake.last_current_a == 0.0f); /* this very tick */
    assert_true(fake.last_fault_output);
    assert_int_equal(tel()->ident_state, FJA_APP_IDENT_ABORTED);
    assert_true(tel()->ident_logged); /* the abort tick is logged, with 0 A */
    assert_true(tel()->ident_current_a == 0.0f);
    assert_true(fja_ctrl_applied_nm(fja_app_ctrl(&app)) == 0.0f);
    const double defl = (motor + 0.5) * 2.0 * FJA_PI / MOTOR_CPR - 0.5 * 2.0 * FJA_PI / JOINT_CPR;
    assert_true(defl > (double)cfg.ctrl.deflection_max_rad);
    fja_hal_fake_clear_tx(&fake);
    ticks(20);
    for (uint32_t i = fake.current_calls - 20u; i < fake.current_calls; ++i) {
        assert_true(fake.current_a[i] == 0.0f);
    }
    assert_int_equal(count_tx(&fake, FJA_CAN_FN_IDENT_LOG), 0);
    assert_int_equal(tel()->ident_state, FJA_APP_IDENT_ABORTED);
}

static void test_app_ident_sensor_fault_and_failed_write_abort_it(void **state)
{
    (void)state;
    command_ok(ident_prbs(10.0f));
    ticks(10);
    fake.motor.valid = false;
    ticks(1);
    assert_true(fake.last_current_a == 0.0f);
    assert_int_equal(tel()->ident_state, FJA_APP_IDENT_ABORTED);
    fake.motor.valid = true;
    ticks(3);
    command_ok((fja_cmd_t){.kind = FJA_CMD_CLEAR_FAULT});
    ticks(1);
    command_ok(ident_prbs(10.0f));
    ticks(10);
    fake.set_current_rc = FJA_ERR_HAL_IO;
    ticks(1);
    assert_true(fake.last_fault_output);
    assert_int_equal(tel()->ident_state, FJA_APP_IDENT_ABORTED);
    assert_true(tel()->current_cmd_a == 0.0f);
    fake.set_current_rc = 0;
    ticks(1);
    assert_faulted_safe(FJA_FAULT_BIT_EXTERNAL);
}

static void test_app_ident_ends_by_itself_and_returns_to_zero_current(void **state)
{
    (void)state;
    ticks(3);
    command_ok(ident_prbs(0.1f));
    ticks(100);
    for (uint32_t i = 3; i < 103u; ++i) {
        assert_true(fake.current_a[i] != 0.0f);
    }
    assert_int_equal(tel()->ident_state, FJA_APP_IDENT_COMPLETED);
    assert_int_equal(tel()->ident_tick, 100);
    assert_true(tel()->ident_logged); /* the last sample's tick */
    fja_hal_fake_clear_tx(&fake);
    ticks(50);
    for (uint32_t i = 103; i < 153u; ++i) {
        assert_true(fake.current_a[i] == 0.0f);
        assert_false(fake.fault_output[i]);
    }
    assert_int_equal(count_tx(&fake, FJA_CAN_FN_IDENT_LOG), 0);
    assert_false(tel()->ident_logged);
    assert_int_equal(tel()->ctrl.mode, FJA_MODE_DISABLED);
    assert_int_equal(tel()->ctrl.fault, 0);
    /* It can be run again, and the controller can be enabled. */
    command_ok(ident_prbs(0.1f));
    ticks(100);
    assert_int_equal(tel()->ident_state, FJA_APP_IDENT_COMPLETED);
    command_ok((fja_cmd_t){.kind = FJA_CMD_SET_MODE, .mode = FJA_MODE_ZERO_TORQUE});
    ticks(10);
    assert_int_equal(tel()->ctrl.mode, FJA_MODE_ZERO_TORQUE);
}

/* An identification and a calibration run share the instance's memory:
 * neither starts while the other runs, and the refusal leaves the running
 * one as it was (the generator's current follows its reference on). */
static void test_app_ident_and_cal_never_run_together(void **state)
{
    (void)state;
    tick_at(1000u, 40u);
    const fja_cmd_t c = ident_prbs(1.0f);
    command_ok(c);
    static fja_ident_t ref;
    static fja_ident_cfg_t ref_cfg;
    ident_reference(&ref, &ref_cfg, &c);
    for (uint32_t n = 0; n < 20u; ++n) {
        if (n == 10u) {
            assert_int_equal(fja_app_command(&app, &(fja_cmd_t){.kind = FJA_CMD_ARM_IDENT}),
                             FJA_ERR_STATE);
            assert_int_equal(start_cal(0.0f, 0u), FJA_ERR_STATE);
            assert_int_equal(tel()->cal_state, FJA_CAL_IDLE);
            assert_int_equal(fja_ctrl_mode(fja_app_ctrl(&app)), FJA_MODE_DISABLED);
        }
        ticks(1u);
        assert_true(tel()->ident_current_a == fja_ident_step(&ref));
    }
    assert_int_equal(tel()->ident_state, FJA_APP_IDENT_RUNNING);
    command_ok((fja_cmd_t){.kind = FJA_CMD_STOP_IDENT});
    /* The other way round: a calibration runs, START_IDENT is refused. */
    assert_int_equal(fja_app_command(&app, &(fja_cmd_t){.kind = FJA_CMD_ARM_IDENT}), FJA_OK);
    assert_int_equal(start_cal(0.5f, 1u), FJA_OK);
    ticks(10u);
    const float sp = fja_app_setpoint(&app)->imp_setpoint_rad;
    const uint32_t length = tel()->cal_length_ticks;
    assert_int_equal(fja_app_command(&app, &(fja_cmd_t){.kind = FJA_CMD_ARM_IDENT}), FJA_ERR_STATE);
    assert_int_equal(fja_app_command(&app, &c), FJA_ERR_STATE);
    assert_int_equal(tel()->ident_state, FJA_APP_IDENT_STOPPED);
    assert_int_equal(tel()->cal_state, FJA_CAL_RUNNING);
    assert_int_equal(tel()->cal_length_ticks, length);
    assert_true(fja_app_setpoint(&app)->imp_setpoint_rad == sp);
    ticks(1u);
    assert_int_equal(tel()->cal_tick, 11u);
    assert_false(tel()->ident_logged);
}

static void test_app_ident_sends_one_log_frame_per_tick_with_counts_and_current(void **state)
{
    (void)state;
    cfg.telemetry_div = 1u; /* a STATUS every tick too, to see the IDENT bit */
    reinit();
    /* The motor just below the 2^32 wrap (count -256 + n) and the joint
     * near its own (count -3): both low words are negative. */
    tick_at(0xFFFFFF00u, 16381u);
    fja_cmd_t c = ident_prbs(0.05f);
    command_ok(c);
    static fja_ident_t ref;
    static fja_ident_cfg_t ref_cfg;
    ident_reference(&ref, &ref_cfg, &c);
    for (uint32_t n = 0; n < 50u; ++n) {
        fja_hal_fake_clear_tx(&fake);
        tick_at(0xFFFFFF00u + 7u * n, 16381u);
        assert_int_equal(count_tx(&fake, FJA_CAN_FN_IDENT_LOG), 1);
        const fja_hal_can_frame_t *f = last_tx(&fake, FJA_CAN_FN_IDENT_LOG);
        assert_int_equal(f->id, FJA_CAN_CMD_PREFIX + 0x480u + cfg.can_node_id);
        uint8_t node = 0;
        fja_can_ident_log_t lg;
        assert_int_equal(fja_can_decode_ident_log(f, &node, &lg), FJA_OK);
        assert_int_equal(node, cfg.can_node_id);
        assert_int_equal(tel()->motor_count, -256 + 7 * (int64_t)n);
        assert_int_equal(lg.motor_count, -256 + 7 * (int32_t)n);
        assert_int_equal(tel()->joint_count, -3);
        assert_int_equal(lg.joint_count, -3);
        const float want = fja_ident_step(&ref);
        assert_true(tel()->ident_current_a == want);
        assert_true(tel()->ident_logged);
        assert_float_equal(lg.current_a, want, 0.5e-3f);
        assert_int_equal(tel()->ident_tick, n + 1u);
        fja_can_status_t st;
        assert_int_equal(fja_can_decode_status(last_tx(&fake, FJA_CAN_FN_STATUS), NULL, &st),
                         FJA_OK);
        assert_int_equal((st.status & FJA_CAN_STATUS_IDENT) != 0u, n + 1u < 50u);
    }
    assert_int_equal(tel()->ident_state, FJA_APP_IDENT_COMPLETED);
    fja_hal_fake_clear_tx(&fake);
    ticks(5);
    assert_int_equal(count_tx(&fake, FJA_CAN_FN_IDENT_LOG), 0);
    assert_int_equal(count_tx(&fake, FJA_CAN_FN_STATUS), 5);
}

static void test_app_stop_ident_stops_it(void **state)
{
    (void)state;
    command_ok(ident_prbs(10.0f));
    ticks(20);
    assert_true(fake.last_current_a != 0.0f);
    command_ok((fja_cmd_t){.kind = FJA_CMD_STOP_IDENT});
    assert_int_equal(tel()->ident_state, FJA_APP_IDENT_STOPPED);
    fja_hal_fake_clear_tx(&fake);
    ticks(10);
    for (uint32_t i = 20; i < 30u; ++i) {
        assert_true(fake.current_a[i] == 0.0f);
    }
    assert_int_equal(count_tx(&fake, FJA_CAN_FN_IDENT_LOG), 0);
    assert_int_equal(tel()->ident_tick, 20);
    command_ok((fja_cmd_t){.kind = FJA_CMD_STOP_IDENT}); /* idle: a no-op, not an error */
    assert_int_equal(tel()->ctrl.fault, 0);
    assert_false(fake.last_fault_output);
}

static void test_app_ident_runs_and_stops_through_can_frames(void **state)
{
    (void)state;
    ticks(1);
    /* Refused through CAN: amplitude above 50 % of the limit. */
    fja_cmd_t big = ident_prbs(1.0f);
    big.ident_amplitude_a = 3.0f;
    queue_cmd(&fake, 1, big);
    ticks(1);
    assert_int_equal(tel()->last_reject_reason, FJA_CAN_REASON_REJECTED);
    assert_int_equal(tel()->last_reject_app_err, FJA_ERR_RANGE);
    fja_can_error_info_t e;
    assert_int_equal(fja_can_decode_error(last_tx(&fake, FJA_CAN_FN_ERROR), NULL, &e), FJA_OK);
    assert_int_equal(e.function, FJA_CAN_FN_START_IDENT);
    assert_int_equal(tel()->ident_state, FJA_APP_IDENT_IDLE);
    /* Accepted: it runs from the tick the frame arrives. */
    queue_cmd(&fake, 1, ident_prbs(1.0f));
    fja_hal_fake_clear_tx(&fake);
    ticks(10);
    assert_int_equal(tel()->can_rx_ok, 3); /* two ARM_IDENT and this START_IDENT */
    assert_int_equal(count_tx(&fake, FJA_CAN_FN_IDENT_LOG), 10);
    assert_true(fake.last_current_a != 0.0f);
    /* STOP_IDENT stops it in the tick it arrives. */
    queue_cmd(&fake, 1, (fja_cmd_t){.kind = FJA_CMD_STOP_IDENT});
    fja_hal_fake_clear_tx(&fake);
    ticks(1);
    assert_true(fake.last_current_a == 0.0f);
    assert_int_equal(count_tx(&fake, FJA_CAN_FN_IDENT_LOG), 0);
    assert_int_equal(tel()->ident_state, FJA_APP_IDENT_STOPPED);
    /* The broadcast SET_MODE DISABLED stops it too. */
    queue_cmd(&fake, 1, ident_prbs(1.0f));
    ticks(5);
    assert_int_equal(tel()->ident_state, FJA_APP_IDENT_RUNNING);
    queue_cmd(&fake, 0, (fja_cmd_t){.kind = FJA_CMD_SET_MODE, .mode = FJA_MODE_DISABLED});
    ticks(1);
    assert_true(fake.last_current_a == 0.0f);
    assert_int_equal(tel()->ident_state, FJA_APP_IDENT_STOPPED);
    assert_int_equal(tel()->ctrl.fault, 0);
}

static void test_app_ident_needs_arm_to_the_node_within_the_window(void **state)
{
    (void)state;
    ticks(1);
    const fja_cmd_t start = ident_prbs(1.0f);
    assert_int_equal(fja_app_command(&app, &start), FJA_ERR_STATE); /* not armed */
    assert_int_equal(fja_app_command(&app, &(fja_cmd_t){.kind = FJA_CMD_ARM_IDENT}), FJA_OK);
    ticks(cfg.arm_window_ticks); /* the window runs out */
    assert_int_equal(fja_app_command(&app, &start), FJA_ERR_STATE);
    assert_int_equal(fja_app_command(&app, &(fja_cmd_t){.kind = FJA_CMD_ARM_IDENT}), FJA_OK);
    ticks(cfg.arm_window_ticks - 1u); /* still inside */
    assert_int_equal(fja_app_command(&app, &start), FJA_OK);
    assert_int_equal(tel()->ident_state, FJA_APP_IDENT_RUNNING);
    command_ok((fja_cmd_t){.kind = FJA_CMD_STOP_IDENT});
    /* One start per arming. */
    assert_int_equal(fja_app_command(&app, &start), FJA_ERR_STATE);
    /* Over CAN: the key and the node's own id, or RANGE. */
    fja_hal_can_frame_t f = raw_frame(FJA_CAN_FN_ARM_IDENT, 1u, 2u);
    f.data[0] = FJA_CAN_ARM_KEY;
    f.data[1] = 2u; /* another node's id */
    queue_frame(&f);
    ticks(1);
    assert_int_equal(tel()->last_reject_reason, FJA_CAN_REASON_RANGE);
    assert_int_equal(fja_app_arm_ticks_left(&app), 0u);
}

static void test_app_ident_is_never_armed_or_started_by_broadcast(void **state)
{
    (void)state;
    ticks(1);
    fja_hal_can_frame_t f = raw_frame(FJA_CAN_FN_ARM_IDENT, FJA_CAN_NODE_BROADCAST, 2u);
    f.data[0] = FJA_CAN_ARM_KEY;
    f.data[1] = 1u;
    queue_frame(&f);
    ticks(1);
    assert_int_equal(tel()->last_reject_reason, FJA_CAN_REASON_BROADCAST);
    assert_int_equal(fja_app_arm_ticks_left(&app), 0u);
    /* Armed properly, a broadcast START is still refused. */
    command_ok((fja_cmd_t){.kind = FJA_CMD_ARM_IDENT});
    fja_hal_can_frame_t s;
    const fja_cmd_t start = ident_prbs(1.0f);
    assert_int_equal(fja_can_encode_cmd(FJA_CAN_NODE_BROADCAST, &start, &s), FJA_OK);
    queue_frame(&s);
    ticks(1);
    assert_int_equal(tel()->last_reject_reason, FJA_CAN_REASON_BROADCAST);
    assert_int_equal(tel()->ident_state, FJA_APP_IDENT_IDLE);
    fja_can_error_info_t e;
    assert_int_equal(fja_can_decode_error(last_tx(&fake, FJA_CAN_FN_ERROR), NULL, &e), FJA_OK);
    assert_int_equal(e.reason, FJA_CAN_REASON_BROADCAST);
    assert_int_equal(e.function, FJA_CAN_FN_START_IDENT);
    /* nor a START_CAL (the arming still stands) */
    const fja_cmd_t cal = {.kind = FJA_CMD_START_CAL};
    assert_int_equal(fja_can_encode_cmd(FJA_CAN_NODE_BROADCAST, &cal, &s), FJA_OK);
    queue_frame(&s);
    ticks(1);
    assert_int_equal(tel()->last_reject_reason, FJA_CAN_REASON_BROADCAST);
    assert_int_equal(tel()->cal_state, FJA_CAL_IDLE);
    assert_int_equal(fja_can_decode_error(last_tx(&fake, FJA_CAN_FN_ERROR), NULL, &e), FJA_OK);
    assert_int_equal(e.function, FJA_CAN_FN_START_CAL);
    /* addressed, it starts */
    assert_int_equal(fja_can_encode_cmd(1u, &cal, &s), FJA_OK);
    queue_frame(&s);
    ticks(1);
    assert_int_equal(tel()->cal_state, FJA_CAL_RUNNING);
}

static void test_app_ident_is_refused_on_a_joint_not_configured_grounded_or_moving(void **state)
{
    (void)state;
    cfg.joint_grounded = false; /* a person may wear it */
    reinit();
    ticks(1);
    assert_int_equal(fja_app_command(&app, &(fja_cmd_t){.kind = FJA_CMD_ARM_IDENT}), FJA_ERR_STATE);
    cfg.joint_grounded = true;
    reinit();
    tick_at(0u, 100u);
    assert_int_equal(fja_app_command(&app, &(fja_cmd_t){.kind = FJA_CMD_ARM_IDENT}), FJA_OK);
    tick_at(0u, 100u + FJA_APP_ARM_STILL_COUNTS + 1u); /* the joint moved since */
    const fja_cmd_t start = ident_prbs(1.0f);
    assert_int_equal(fja_app_command(&app, &start), FJA_ERR_STATE);
    tick_at(0u, 100u + FJA_APP_ARM_STILL_COUNTS); /* back within the jitter */
    assert_int_equal(fja_app_command(&app, &start), FJA_OK);
}

/* Exactly 50 % of the limit, and the mA on either side, bias or not: the
 * frame's decoding gives the application the value the API would get. */
static void test_app_ident_limit_is_the_same_through_the_api_and_can(void **state)
{
    (void)state;
    ticks(1);
    const float limits[] = {6.0f, 5.5f, 1.0f, 0.3f};
    for (size_t k = 0; k < sizeof limits / sizeof limits[0]; ++k) {
        cfg.ctrl.current_max_a = limits[k];
        const int32_t half_ma = (int32_t)(limits[k] * 500.0f + 0.5f);
        for (int32_t bias_ma = 0; bias_ma <= 100; bias_ma += 50) {
            for (int32_t d = -3; d <= 3; ++d) {
                reinit();
                ticks(1);
                fja_cmd_t c = ident_prbs(1.0f);
                c.ident_amplitude_a = (float)(half_ma - bias_ma + d) / 1000.0f;
                c.ident_bias_a = (float)bias_ma / 1000.0f;
                assert_int_equal(fja_app_command(&app, &(fja_cmd_t){.kind = FJA_CMD_ARM_IDENT}),
                                 FJA_OK);
                const int api = fja_app_command(&app, &c);
                reinit();
                ticks(1);
                queue_cmd(&fake, 1, c);
                ticks(1);
                const bool can_ok = tel()->ident_state == FJA_APP_IDENT_RUNNING;
                assert_int_equal(api == FJA_OK, can_ok);
                if (d == 0) {
                    assert_int_equal(api, FJA_OK); /* exactly 50 % is accepted */
                }
                if (d > 0) {
                    assert_int_equal(api, FJA_ERR_RANGE);
                }
            }
        }
    }
}

static void test_app_command_timeout_aborts_an_identification(void **state)
{
    (void)state;
    cfg.command_timeout_ticks = 20u;
    heartbeat = false;
    reinit();
    command_ok(ident_prbs(10.0f));
    ticks(19);
    assert_int_equal(tel()->ident_state, FJA_APP_IDENT_RUNNING);
    ticks(1);
    assert_int_equal(tel()->ident_state, FJA_APP_IDENT_ABORTED);
    assert_faulted_safe(FJA_FAULT_BIT_EXTERNAL);
}

/* ---- two joints ----------------------------------------------------------------------- */

static void test_app_two_instances_with_two_fakes_do_not_share_state(void **state)
{
    (void)state;
    static fja_app_cfg_t cfg_b;
    static fja_app_t app_b;
    static fja_hal_fake_t fake_b;
    static fja_hal_t hal_b;
    fja_app_cfg_default(&cfg_b);
    cfg_b.can_node_id = 2u;
    cfg_b.joint_enc.zero_counts = 4096;
    fja_hal_fake_init(&fake_b);
    fja_hal_fake_bind(&fake_b, &hal_b);
    assert_int_equal(fja_app_init(&app_b, &cfg_b), FJA_OK);

    /* Joint A is commanded into torque mode; joint B (spring at rest:
     * 904 joint counts = 22 600 motor counts) loses its joint encoder. */
    queue_cmd(&fake, 1, (fja_cmd_t){.kind = FJA_CMD_SET_TORQUE, .tau_des_nm = 4.0f});
    queue_cmd(&fake, 1, (fja_cmd_t){.kind = FJA_CMD_SET_MODE, .mode = FJA_MODE_TORQUE});
    for (int i = 0; i < 100; ++i) {
        fja_hal_fake_set_encoders(&fake, 1000u, 100u);
        fja_hal_fake_set_encoders(&fake_b, 22600u, 5000u);
        if (i == 50) {
            fake_b.joint.valid = false;
        }
        fja_app_step(&app, &hal);
        fja_app_step(&app_b, &hal_b);
    }
    const fja_app_telemetry_t *ta = fja_app_telemetry(&app);
    const fja_app_telemetry_t *tb = fja_app_telemetry(&app_b);

    assert_int_equal(ta->ctrl.mode, FJA_MODE_TORQUE);
    assert_int_equal(ta->ctrl.fault, 0);
    assert_int_equal(ta->can_rx_ok, 2);
    assert_int_equal(ta->motor_count, 1000);
    assert_int_equal(ta->joint_count, 100);
    assert_false(fake.last_fault_output);
    assert_true(fabsf(fake.last_current_a) > 0.0f);

    assert_int_equal(tb->ctrl.mode, FJA_MODE_DISABLED);
    assert_true((tb->ctrl.fault & FJA_FAULT_BIT_SENSOR) != 0u);
    assert_int_equal(tb->can_rx_ok, 0);
    assert_int_equal(tb->motor_count, 22600);
    assert_int_equal(tb->joint_count, 5000 - 4096);
    assert_true(fake_b.last_fault_output);
    assert_true(fake_b.last_current_a == 0.0f);

    /* Each talks on its own node id. */
    assert_int_equal(last_tx(&fake, FJA_CAN_FN_STATUS)->id, FJA_CAN_CMD_PREFIX + 0x441u);
    assert_int_equal(last_tx(&fake_b, FJA_CAN_FN_STATUS)->id, FJA_CAN_CMD_PREFIX + 0x442u);
}

int main(void)
{
#define T(name) cmocka_unit_test_setup(name, setup)
    const struct CMUnitTest tests[] = {
        T(test_app_init_accepts_the_reference_configuration),
        T(test_app_default_configuration_carries_the_design_of_its_class),
        T(test_app_init_rejects_bad_configuration_and_leaves_app_untouched),
        T(test_app_init_accepts_smallest_modulus_and_negative_zero),
        T(test_app_first_reading_sets_reference_at_middle_of_count),
        T(test_app_count_just_below_zero_reads_minus_half_a_count),
        T(test_app_maps_absolute_joint_position_to_signed_half_turn_around_zero),
        T(test_app_negative_direction_flips_the_angle),
        T(test_app_unwraps_motor_counter_forward_across_2_32),
        T(test_app_unwraps_motor_counter_backward_across_2_32),
        T(test_app_unwraps_motor_counter_beyond_one_counter_period),
        T(test_app_unwraps_joint_encoder_across_16384_for_several_turns_both_ways),
        T(test_app_angle_comes_from_the_count_so_it_does_not_drift),
        T(test_app_stale_motor_encoder_faults_and_commands_zero_current),
        T(test_app_stale_joint_encoder_faults_and_commands_zero_current),
        T(test_app_stale_limit_of_one_faults_on_first_repeated_seq),
        T(test_app_invalid_encoder_faults_and_keeps_last_good_angle),
        T(test_app_invalid_joint_encoder_faults),
        T(test_app_reading_outside_the_modulus_is_a_sensor_fault),
        T(test_app_failed_encoder_readout_faults_and_counts_hal_error),
        T(test_app_invalid_first_reading_faults_without_setting_reference),
        T(test_app_sensor_fault_clears_only_once_the_encoder_is_fresh_again),
        T(test_app_joint_value_that_stands_latches_joint_stuck),
        T(test_app_motor_value_that_stands_latches_motor_stuck_and_0_is_off),
        T(test_app_clear_refused_while_a_frozen_joint_value_stands),
        T(test_app_clear_refused_while_a_frozen_motor_value_stands),
        T(test_app_clear_refused_while_the_encoders_disagree_at_rest),
        T(test_app_stuck_bound_beyond_its_maximum_is_refused),
        T(test_app_rejects_non_finite_torque_and_keeps_last_good),
        T(test_app_refuses_torque_beyond_limit_and_keeps_last_good),
        T(test_app_refuses_impedance_beyond_bounds_with_state_unchanged),
        T(test_app_cal_is_armed_like_identification),
        T(test_app_cal_of_a_joint_that_does_not_turn_is_refused),
        T(test_app_cal_aborts_on_a_fault),
        T(test_app_ident_and_cal_never_run_together),
        T(test_app_init_checks_the_joint_calibration),
        T(test_app_rejects_bad_commands_with_state_unchanged),
        T(test_app_refuses_to_leave_disabled_while_a_fault_is_latched),
        T(test_app_enable_and_resume_start_from_what_the_plant_needs),
        T(test_app_clock_stepping_back_once_is_a_fault_on_that_tick),
        T(test_app_clock_jump_beyond_the_deadline_is_a_fault_on_that_tick),
        T(test_app_clock_jitter_trips_nothing),
        T(test_app_command_before_init_is_refused),
        T(test_app_rejects_frame_with_wrong_dlc_and_keeps_torque),
        T(test_app_stays_silent_on_standard_frame),
        T(test_app_stays_silent_on_canopen_sync),
        T(test_app_stays_silent_on_canopen_nmt),
        T(test_app_rejects_remote_request_and_keeps_torque),
        T(test_app_stays_silent_on_drive_link_and_unassigned_functions),
        T(test_app_rejects_nan_torque_frame_and_keeps_torque),
        T(test_app_rejects_torque_frame_beyond_limit_and_keeps_torque),
        T(test_app_rejects_impedance_frame_beyond_bounds_and_keeps_torque),
        T(test_app_rejects_mode_out_of_range_and_keeps_mode),
        T(test_app_rejects_structure_out_of_range_and_keeps_structure),
        T(test_app_answers_mode_change_while_faulted_with_rejected_error),
        T(test_app_ignores_frame_for_another_node_without_reply),
        T(test_app_applies_mode_and_torque_frames),
        T(test_app_applies_broadcast_disable_frame),
        T(test_app_applies_impedance_frame),
        T(test_app_applies_structure_frame),
        T(test_app_clear_fault_frame_clears_a_latched_fault),
        T(test_app_takes_at_most_four_frames_per_tick),
        T(test_app_counts_receive_error_and_stops_reading),
        T(test_app_command_timeout_faults_an_active_mode),
        T(test_app_command_frames_keep_the_timeout_from_expiring),
        T(test_app_rejected_frames_do_not_restart_the_timeout),
        T(test_app_command_timeout_is_not_armed_while_disabled),
        T(test_app_command_watchdog_is_on_by_default_at_100_ticks),
        T(test_app_command_timeout_of_zero_is_off_with_a_status_warning),
        T(test_app_ident_needs_arm_to_the_node_within_the_window),
        T(test_app_ident_is_never_armed_or_started_by_broadcast),
        T(test_app_ident_is_refused_on_a_joint_not_configured_grounded_or_moving),
        T(test_app_ident_limit_is_the_same_through_the_api_and_can),
        T(test_app_writes_current_and_fault_output_once_per_tick),
        T(test_app_drives_fault_output_only_while_faulted),
        T(test_app_follows_the_controller_current_in_torque_mode),
        T(test_app_failed_current_write_latches_fault_and_drives_fault_output_at_once),
        T(test_app_drive_fault_named_by_the_part_latches_that_cause_on_its_tick),
        T(test_app_drive_fault_persists_while_the_part_names_it),
        T(test_app_drive_pdo_fault_comes_before_the_encoder_faults_it_explains),
        T(test_app_sensing_part_naming_no_cause_latches_sensor),
        T(test_app_sends_status_every_telemetry_div_ticks),
        T(test_app_status_frame_reports_mode_fault_and_torque),
        T(test_app_clip_bits_are_sticky_until_the_next_status),
        T(test_app_clip_bits_stay_when_the_status_frame_is_refused),
        T(test_app_fault_event_is_retried_until_sent_after_bus_off),
        T(test_app_fault_events_beyond_the_queue_are_counted_lost),
        T(test_app_error_passive_and_warning_raise_the_bus_warning),
        T(test_app_reports_frames_the_receive_queue_dropped),
        T(test_app_telemetry_div_zero_sends_nothing),
        T(test_app_sends_state_every_state_div_ticks_with_the_joint_figures),
        T(test_app_state_is_off_by_default_and_answers_set_points_when_asked),
        T(test_app_counts_frames_the_tx_queue_refuses_without_faulting),
        T(test_app_step_without_initialised_app_goes_to_safe_state),
        T(test_app_two_instances_with_two_fakes_do_not_share_state),
        T(test_app_ident_is_refused_unless_disabled_and_fault_free),
        T(test_app_ident_rejects_bad_parameters_with_state_unchanged),
        T(test_app_ident_writes_the_generators_current_within_its_bound),
        T(test_app_ident_deflection_fault_aborts_with_zero_current_the_same_tick),
        T(test_app_ident_sensor_fault_and_failed_write_abort_it),
        T(test_app_ident_ends_by_itself_and_returns_to_zero_current),
        T(test_app_ident_sends_one_log_frame_per_tick_with_counts_and_current),
        T(test_app_stop_ident_stops_it),
        T(test_app_ident_runs_and_stops_through_can_frames),
        T(test_app_command_timeout_aborts_an_identification),
    };
#undef T
    return cmocka_run_group_tests(tests, NULL, NULL);
}
