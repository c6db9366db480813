// SPDX-License-Identifier: Apache-2.0
/*
 * test_fault_matrix.c - the fault-injection matrix: the real application
 * step on the simulated actuator (grounded, torque mode at 5 N m, current
 * flowing), one test per fault.  Each injects its fault at tick INJECT and
 * asserts, from what the HAL saw:
 *   - the cause's code latches (fja_app_telemetry_t.fault_code) and stays
 *     latched after the injection ends, until CLEAR_FAULT;
 *   - the current written is zero, with the fault output on, at most one
 *     tick after the latching tick (measured: printed as "ticks to zero");
 *   - a FAULT frame with that code and tick goes out on the latching tick;
 *   - the current written never exceeds the configured limit.
 * Bad commands (non-finite, out of range) are refused or clipped, never
 * latched: those rows assert that instead.
 *
 * A "tick" is one fja_app_step.  Rows print as
 *   MATRIX <case> code <n> injected <tick> latched <tick> zero <tick>
 * so docs/safety.md's table is the output of this test.
 */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "fja_can_proto.h"
#include "sim_loop.h"
#include "sim_params.h"

#define INJECT  300u
#define HORIZON 600u

/* What the injection does to the tick (a field per kind of fault). */
typedef struct {
    int32_t motor_offset_counts;    /* added to the latched motor raw */
    int32_t joint_offset_counts;    /* added to the latched joint raw */
    int32_t motor_ramp_counts_tick; /* offset grows by this per tick */
    int32_t joint_ramp_counts_tick;
    uint32_t extra_us; /* added to the clock before the step */
    bool doubled;      /* the step runs twice on one latch */
    bool silent;       /* no heartbeat */
    bool fail_current; /* the current write fails */
    bool jam_motor;    /* the motor reading stays, seq moving */
    bool jam_joint;    /* the joint reading likewise */
    float tau_nm;      /* != 0: a new torque command at injection */
    bool no_dob_bound; /* this row is about another bound */
} inj_t;

typedef struct {
    sim_loop_t loop;
    fja_hal_t hal; /* the sim's parts, the sense part wrapped below */
    fja_hal_sense_api_t sense_api;
    bool fail_current;
    uint32_t jam_raw;
    uint32_t jam_joint_raw;
    /* record */
    uint32_t latched_tick; /* tick of the first FAULT frame with the code, 0: none */
    uint32_t zero_tick;    /* first tick at or after it with zero current and fault output */
    float max_abs_current_a;
    uint32_t persists_errors; /* ERROR frames with reason CAUSE_PERSISTS */
    int8_t persists_cause;    /* the last one's app_err */
    float attempt_peak_a;     /* the largest |current| during the attempts */
} rig_t;

static rig_t *rig; /* one at a time; large, so on the heap */

/* The sense part of the simulator, with a current write that can fail. */
static int wrapped_read(void *ctx, fja_hal_encoder_t *m, fja_hal_encoder_t *j)
{
    (void)ctx;
    const fja_hal_sense_t s = fja_hal_sim_sense(&rig->loop.backend);
    return s.api->read_encoders(s.ctx, m, j);
}

static int wrapped_set_current(void *ctx, float current_a)
{
    (void)ctx;
    const fja_hal_sense_t s = fja_hal_sim_sense(&rig->loop.backend);
    if (rig->fail_current) {
        (void)s.api->set_current(s.ctx, 0.0f); /* the stage does not follow: nothing flows */
        return FJA_ERR_HAL_IO;
    }
    return s.api->set_current(s.ctx, current_a);
}

static void wrapped_fault_output(void *ctx, bool active)
{
    (void)ctx;
    const fja_hal_sense_t s = fja_hal_sim_sense(&rig->loop.backend);
    s.api->set_fault_output(s.ctx, active);
}

/* The loop on prm and the human h, its sense part wrapped. */
static int rig_init(const sim_params_t *prm, const sim_human_t *h)
{
    if (sim_loop_init(&rig->loop, prm, h) != FJA_OK) {
        return -1;
    }
    rig->hal = rig->loop.hal;
    rig->sense_api = (fja_hal_sense_api_t){.read_encoders = wrapped_read,
                                           .set_current = wrapped_set_current,
                                           .set_fault_output = wrapped_fault_output};
    rig->hal.sense = (fja_hal_sense_t){.api = &rig->sense_api, .ctx = rig};
    return 0;
}

static int setup(void **state)
{
    (void)state;
    rig = calloc(1u, sizeof *rig);
    if (rig == NULL) {
        return -1;
    }
    sim_params_t prm;
    sim_params_default(&prm);
    const sim_human_t ground = {.kind = SIM_HUMAN_GROUNDED,
                                .theta0_rad = sim_params_ground_angle_rad(&prm)};
    return rig_init(&prm, &ground);
}

static int teardown(void **state)
{
    (void)state;
    free(rig);
    rig = NULL;
    return 0;
}

static const fja_app_telemetry_t *tel(void)
{
    return fja_app_telemetry(&rig->loop.app);
}

static void send(const fja_cmd_t *c)
{
    fja_hal_can_frame_t f;
    assert_int_equal(fja_can_encode_cmd(rig->loop.app_cfg.can_node_id, c, &f), FJA_OK);
    assert_int_equal(fja_hal_sim_inject_rx(&rig->loop.backend, &f), FJA_OK);
}

static uint32_t add_raw(uint32_t raw, int64_t d, uint64_t modulus)
{
    const int64_t m = (int64_t)modulus;
    return (uint32_t)((((int64_t)raw + d) % m + m) % m);
}

/* One tick: latch, inject, (heartbeat), step, record, plant. */
static void tick(const inj_t *inj, uint32_t n, uint8_t want_code)
{
    sim_loop_t *l = &rig->loop;
    fja_hal_sim_latch(&l->backend);
    if (inj != NULL) {
        const uint32_t k = n - INJECT + 1u;
        const int64_t dm = inj->motor_offset_counts + (int64_t)inj->motor_ramp_counts_tick * k;
        const int64_t dj = inj->joint_offset_counts + (int64_t)inj->joint_ramp_counts_tick * k;
        l->backend.motor.raw = add_raw(l->backend.motor.raw, dm, l->app_cfg.motor_enc.modulus);
        l->backend.joint.raw = add_raw(l->backend.joint.raw, dj, l->app_cfg.joint_enc.modulus);
        if (inj->jam_motor) {
            l->backend.motor.raw = rig->jam_raw;
        }
        if (inj->jam_joint) {
            l->backend.joint.raw = rig->jam_joint_raw;
        }
        l->backend.time_us += inj->extra_us;
        rig->fail_current = inj->fail_current;
    } else {
        rig->jam_raw = l->backend.motor.raw;
        rig->jam_joint_raw = l->backend.joint.raw;
        rig->fail_current = false;
    }
    const int steps = (inj != NULL && inj->doubled) ? 2 : 1;
    for (int s = 0; s < steps; ++s) {
        if (inj == NULL || !inj->silent) {
            send(&(fja_cmd_t){.kind = FJA_CMD_HEARTBEAT});
        }
        fja_app_step(&l->app, &rig->hal);
        const float i = l->backend.current_cmd_a;
        if (fabsf(i) > rig->max_abs_current_a) {
            rig->max_abs_current_a = fabsf(i);
        }
        fja_hal_can_frame_t f;
        while (fja_hal_sim_take_tx(&l->backend, &f) == FJA_OK) {
            fja_can_fault_t ev;
            if (fja_can_decode_fault(&f, NULL, &ev) == FJA_OK && ev.code == want_code &&
                rig->latched_tick == 0u) {
                rig->latched_tick = tel()->ticks;
                assert_int_equal(ev.tick, tel()->ticks & 0xFFFFFFu);
            }
            fja_can_error_info_t er;
            if (fja_can_decode_error(&f, NULL, &er) == FJA_OK &&
                er.reason == FJA_CAN_REASON_CAUSE_PERSISTS) {
                rig->persists_errors++;
                rig->persists_cause = er.app_err;
            }
        }
        if (rig->latched_tick != 0u && rig->zero_tick == 0u && i == 0.0f &&
            l->backend.fault_output) {
            rig->zero_tick = tel()->ticks;
        }
    }
    sim_plant_step(&l->plant, (double)l->backend.current_cmd_a);
}

/* Torque mode at 5 N m, settled and fault-free. */
static void run_up(void)
{
    send(&(fja_cmd_t){.kind = FJA_CMD_SET_TORQUE, .tau_des_nm = 5.0f});
    send(&(fja_cmd_t){.kind = FJA_CMD_SET_MODE, .mode = FJA_MODE_TORQUE});
    for (uint32_t n = 0; n < INJECT; ++n) {
        tick(NULL, n, 0u);
    }
    assert_int_equal(tel()->fault_causes, 0u);
    assert_int_equal(tel()->ctrl.mode, FJA_MODE_TORQUE);
    assert_true(fabsf(rig->loop.backend.current_cmd_a) > 0.1f);
}

/* Print a row and check it: latched on or after the first injected tick
 * (ticks count from 1), zero current with the fault output on at most one
 * tick later, this cause first, still latched, and the current never above
 * the limit. */
static void check_row(const char *name, fja_fault_t code)
{
    const uint32_t first_injected = INJECT + 1u;
    printf("MATRIX %-28s code %2d injected %u latched %u zero %u (%u ticks to detect, %u to zero "
           "current) max |i| %.3f A\n",
           name, (int)code, first_injected, rig->latched_tick, rig->zero_tick,
           rig->latched_tick - first_injected, rig->zero_tick - rig->latched_tick,
           (double)rig->max_abs_current_a);
    assert_true(rig->latched_tick >= first_injected);
    assert_true(rig->zero_tick != 0u);
    assert_true(rig->zero_tick - rig->latched_tick <= 1u);
    assert_true((tel()->fault_causes & (1u << (uint32_t)code)) != 0u);
    assert_int_equal(tel()->fault_code, code);
    assert_true(rig->loop.backend.current_cmd_a == 0.0f);
    assert_true(rig->loop.backend.fault_output);
    assert_true(rig->max_abs_current_a <= rig->loop.app_cfg.ctrl.current_max_a);
}

/* Inject for `len` ticks, then run clean to HORIZON; check the row. */
static void row(const char *name, const inj_t *inj, uint32_t len, fja_fault_t code)
{
    if (inj->no_dob_bound) {
        /* The DOB sees a drifting reading too, and trips first; the
         * application reads its configuration every tick. */
        rig->loop.app_cfg.dob_max_nm = 1.0e6f;
    }
    run_up();
    if (inj->tau_nm != 0.0f) {
        send(&(fja_cmd_t){.kind = FJA_CMD_SET_TORQUE, .tau_des_nm = inj->tau_nm});
    }
    for (uint32_t n = INJECT; n < HORIZON; ++n) {
        tick(n < INJECT + len ? inj : NULL, n, (uint8_t)code);
    }
    check_row(name, code);
    assert_int_equal(tel()->fault_count[code], 1u);
    /* CLEAR_FAULT clears it once the injection is over (its end may itself
     * trip a cause: an offset that goes away is a jump back). */
    tick(NULL, HORIZON, 0u);
    tick(NULL, HORIZON + 1u, 0u);
    send(&(fja_cmd_t){.kind = FJA_CMD_CLEAR_FAULT});
    tick(NULL, HORIZON + 2u, 0u);
    assert_int_equal(rig->persists_errors, 0u);
    tick(NULL, HORIZON + 3u, 0u); /* the clear takes effect on the next tick's checks */
    assert_int_equal(tel()->fault_causes, 0u);
    assert_true(tel()->fault_count[code] >= 1u); /* the counters stay */
}

#define ROW(fn, code, len, ...)                \
    static void test_matrix_##fn(void **state) \
    {                                          \
        (void)state;                           \
        const inj_t inj = {__VA_ARGS__};       \
        row(#fn, &inj, len, code);             \
    }

static void with_enc_fault(fja_hal_sim_enc_t which, fja_hal_sim_enc_fault_t f, fja_fault_t code,
                           const char *name)
{
    run_up();
    for (uint32_t n = INJECT; n < HORIZON; ++n) {
        fja_hal_sim_set_encoder_fault(&rig->loop.backend, which,
                                      n < INJECT + 20u ? f : FJA_HAL_SIM_ENC_OK);
        tick(NULL, n, (uint8_t)code);
    }
    check_row(name, code);
}

/* An encoder fault injected in the simulator's HAL for 20 ticks. */
#define ENC_ROW(fn, which, fault, code)                                                          \
    static void test_matrix_##fn(void **state)                                                   \
    {                                                                                            \
        (void)state;                                                                             \
        with_enc_fault(FJA_HAL_SIM_ENC_##which, FJA_HAL_SIM_ENC_##fault, FJA_FAULT_##code, #fn); \
    }

ENC_ROW(motor_encoder_frozen, MOTOR, FROZEN, ENC_MOTOR)

ENC_ROW(joint_encoder_frozen, JOINT, FROZEN, ENC_JOINT)

ENC_ROW(motor_encoder_invalid, MOTOR, INVALID, ENC_MOTOR)

ENC_ROW(joint_encoder_invalid, JOINT, INVALID, ENC_JOINT)

/* The case: 500 counts and stays there (below the deflection limit). */
ROW(joint_encoder_jumps_500_counts, FJA_FAULT_JOINT_JUMP, HORIZON, .joint_offset_counts = 500)
/* 5000 motor counts (0.077 rad) in one tick, and stays. */
ROW(motor_encoder_jumps_5000_counts, FJA_FAULT_DEFLECTION_RATE, HORIZON,
    .motor_offset_counts = 5000)
/* The joint reading drifts at 10 counts per tick (3.8 rad/s, a plausible
 * speed): the deflection grows to its limit. */
ROW(deflection_limit, FJA_FAULT_DEFLECTION, HORIZON, .joint_ramp_counts_tick = 10,
    .no_dob_bound = true)
/* The motor reading runs at 1000 counts per tick (15 rad/s at the output). */
ROW(motor_speed_limit, FJA_FAULT_VELOCITY, HORIZON, .motor_ramp_counts_tick = 1000)
/* Three ticks 2 ms apart. */
ROW(late_steps, FJA_FAULT_DEADLINE, 3u, .extra_us = 1000u)
/* The clock jumps by 1 s once. */
ROW(clock_jump_1_s, FJA_FAULT_CLOCK_JUMP, 1u, .extra_us = 1000000u)
/* Three ticks run twice. */
ROW(doubled_steps, FJA_FAULT_DEADLINE, 3u, .doubled = true)
/* The host stops sending. */
ROW(command_silence, FJA_FAULT_WATCHDOG, HORIZON, .silent = true)
/* The power stage refuses the current command. */
ROW(failed_current_write, FJA_FAULT_CURRENT_WRITE, 5u, .fail_current = true)
/* The motor stops (jammed gear) while the controller pushes. */
ROW(jammed_motor_dob_bound, FJA_FAULT_DOB, HORIZON, .jam_motor = true, .tau_nm = 15.0f)

static void test_matrix_can_bus_off(void **state)
{
    (void)state;
    run_up();
    const fja_hal_can_status_t off = {.state = FJA_HAL_CAN_BUS_OFF, .tx_errors = 256u};
    const fja_hal_can_status_t ok = {.state = FJA_HAL_CAN_ERROR_ACTIVE};
    for (uint32_t n = INJECT; n < HORIZON; ++n) {
        fja_hal_sim_set_can_status(&rig->loop.backend, n < INJECT + 5u ? &off : &ok);
        tick(NULL, n, (uint8_t)FJA_FAULT_BUS_OFF);
    }
    /* The FAULT frame of the latching tick is queued while bus-off; it
     * leaves when the port recovers (the simulated ring keeps it). */
    check_row("can_bus_off", FJA_FAULT_BUS_OFF);
    assert_true(rig->latched_tick == INJECT + 1u);
}

/*
 * CLEAR_FAULT while the cause persists: the cause is held from tick INJECT
 * on; once it has latched, 50 attempts of CLEAR_FAULT and SET_MODE TORQUE in
 * one tick, then SET_MODE again in each of the next two ticks.  Every
 * CLEAR_FAULT is refused with ERROR CAUSE_PERSISTS naming the cause, and no
 * tick of the attempts drives current (counted).
 */
typedef enum { HOLD_BUS_OFF, HOLD_LATE, HOLD_JAM, HOLD_ENC_INVALID } hold_t;

static void hold(hold_t h, bool on)
{
    const fja_hal_can_status_t off = {.state = FJA_HAL_CAN_BUS_OFF, .tx_errors = 256u};
    const fja_hal_can_status_t ok = {.state = FJA_HAL_CAN_ERROR_ACTIVE};
    if (h == HOLD_BUS_OFF) {
        fja_hal_sim_set_can_status(&rig->loop.backend, on ? &off : &ok);
    }
    if (h == HOLD_ENC_INVALID) {
        fja_hal_sim_set_encoder_fault(&rig->loop.backend, FJA_HAL_SIM_ENC_JOINT,
                                      on ? FJA_HAL_SIM_ENC_INVALID : FJA_HAL_SIM_ENC_OK);
    }
}

/* 50 attempts from tick *n on, the injection held; the ticks of them
 * that drive current. */
static uint32_t clear_attempts(const inj_t *inj, uint32_t *n, fja_fault_t code)
{
    uint32_t current_ticks = 0u;
    for (int a = 0; a < 50; ++a) {
        send(&(fja_cmd_t){.kind = FJA_CMD_CLEAR_FAULT});
        send(&(fja_cmd_t){.kind = FJA_CMD_SET_MODE, .mode = FJA_MODE_TORQUE});
        for (int k = 0; k < 3; ++k) {
            if (k > 0) {
                send(&(fja_cmd_t){.kind = FJA_CMD_SET_MODE, .mode = FJA_MODE_TORQUE});
            }
            tick(inj, (*n)++, (uint8_t)code);
            const float i = fabsf(rig->loop.backend.current_cmd_a);
            if (i != 0.0f) {
                current_ticks++;
            }
            if (i > rig->attempt_peak_a) {
                rig->attempt_peak_a = i;
            }
        }
    }
    return current_ticks;
}

static void print_persist(const char *name, uint32_t current_ticks)
{
    printf("PERSIST %-22s 50 CLEAR_FAULT + SET_MODE attempts: %u ticks with current (peak %.2f A), "
           "%u refused (CAUSE_PERSISTS, cause %d)\n",
           name, current_ticks, (double)rig->attempt_peak_a, rig->persists_errors,
           (int)rig->persists_cause);
}

static void persist_row(const char *name, hold_t h, fja_fault_t code, fja_fault_t named)
{
    const inj_t late = {.extra_us = 1000u};
    const inj_t jam = {.jam_motor = true};
    const inj_t *inj = h == HOLD_LATE ? &late : h == HOLD_JAM ? &jam : NULL;
    run_up();
    if (h == HOLD_JAM) {
        send(&(fja_cmd_t){.kind = FJA_CMD_SET_TORQUE, .tau_des_nm = 15.0f});
    }
    uint32_t n = INJECT;
    hold(h, true);
    for (; n < INJECT + 100u; ++n) {
        tick(inj, n, (uint8_t)code);
    }
    assert_true((tel()->fault_causes & (1u << (uint32_t)code)) != 0u);
    const uint32_t current_ticks = clear_attempts(inj, &n, code);
    print_persist(name, current_ticks);
    assert_int_equal(current_ticks, 0u);
    assert_int_equal(rig->persists_errors, 50u);
    assert_int_equal(rig->persists_cause, (int)named);
    assert_int_equal(tel()->ctrl.mode, FJA_MODE_DISABLED);
}

static void test_matrix_clear_refused_while_bus_off(void **state)
{
    (void)state;
    persist_row("bus_off", HOLD_BUS_OFF, FJA_FAULT_BUS_OFF, FJA_FAULT_BUS_OFF);
    /* The bus back: the clear is taken, and holds from the next tick. */
    hold(HOLD_BUS_OFF, false);
    uint32_t n = HORIZON + 1000u;
    tick(NULL, n++, 0u);
    send(&(fja_cmd_t){.kind = FJA_CMD_CLEAR_FAULT});
    send(&(fja_cmd_t){.kind = FJA_CMD_SET_MODE, .mode = FJA_MODE_TORQUE});
    tick(NULL, n++, 0u);
    assert_int_equal(tel()->ctrl.mode, FJA_MODE_DISABLED); /* same tick: refused */
    assert_true(rig->loop.backend.current_cmd_a == 0.0f);
    tick(NULL, n++, 0u);
    assert_int_equal(tel()->fault_causes, 0u);
    send(&(fja_cmd_t){.kind = FJA_CMD_SET_MODE, .mode = FJA_MODE_TORQUE});
    tick(NULL, n++, 0u);
    assert_int_equal(tel()->ctrl.mode, FJA_MODE_TORQUE);
    assert_true(rig->loop.backend.current_cmd_a != 0.0f);
}

static void test_matrix_clear_refused_while_steps_are_late(void **state)
{
    (void)state;
    persist_row("late_steps", HOLD_LATE, FJA_FAULT_DEADLINE, FJA_FAULT_DEADLINE);
}

static void test_matrix_clear_refused_while_the_motor_is_jammed(void **state)
{
    (void)state;
    persist_row("jammed_motor", HOLD_JAM, FJA_FAULT_DOB, FJA_FAULT_DOB);
}

static void test_matrix_clear_refused_while_an_encoder_is_invalid(void **state)
{
    (void)state;
    persist_row("joint_encoder_invalid", HOLD_ENC_INVALID, FJA_FAULT_ENC_JOINT,
                FJA_FAULT_ENC_JOINT);
}

/*
 * CLEAR_FAULT while a reading the model found frozen stays frozen: the
 * wearer moves the joint at v (zero-torque mode), the joint or the motor
 * reading freezes (its seq moving) until the model's check latches the
 * cause; from the next tick on the 50 attempts above (the first before
 * the stuck-value check, where it is on, has seen its bound), the reading
 * still frozen, each
 * refused naming the cause, no tick driving current.  Then the reading
 * follows the joint again: it moves (its first tick latches a jump, which
 * does not persist); 200 ticks later, past the filters' transient of that
 * jump, CLEAR_FAULT is taken and SET_MODE drives.
 */
static void frozen_row(const char *name, const sim_params_t *prm, bool motor, double v_rad_s,
                       fja_fault_t code)
{
    const sim_human_t h = {.kind = SIM_HUMAN_VELOCITY, .velocity_rad_s = v_rad_s};
    assert_int_equal(rig_init(prm, &h), 0);
    send(&(fja_cmd_t){.kind = FJA_CMD_SET_MODE, .mode = FJA_MODE_ZERO_TORQUE});
    uint32_t n = 0u;
    for (; n < INJECT; ++n) {
        tick(NULL, n, 0u);
    }
    assert_int_equal(tel()->fault_causes, 0u);
    const inj_t inj = {.jam_motor = motor, .jam_joint = !motor};
    while (tel()->fault_code == FJA_FAULT_NONE && n < INJECT + 100u) {
        tick(&inj, n++, (uint8_t)code);
    }
    assert_int_equal(tel()->fault_code, code);
    printf("PERSIST %-22s latched %s %u ticks after the freeze\n", name, fja_fault_name((int)code),
           n - INJECT);
    const uint32_t current_ticks = clear_attempts(&inj, &n, code);
    print_persist(name, current_ticks);
    assert_int_equal(current_ticks, 0u);
    assert_int_equal(rig->persists_errors, 50u);
    assert_int_equal(rig->persists_cause, (int)code);
    assert_int_equal(tel()->ctrl.mode, FJA_MODE_DISABLED);
    /* The reading moves again: the clear is taken, and the joint drives. */
    for (uint32_t k = 0u; k < 200u; ++k) {
        tick(NULL, n++, 0u);
    }
    send(&(fja_cmd_t){.kind = FJA_CMD_CLEAR_FAULT});
    tick(NULL, n++, 0u);
    tick(NULL, n++, 0u);
    assert_int_equal(rig->persists_errors, 50u);
    assert_int_equal(tel()->fault_causes, 0u);
    send(&(fja_cmd_t){.kind = FJA_CMD_SET_MODE, .mode = FJA_MODE_TORQUE});
    tick(NULL, n++, 0u);
    assert_int_equal(tel()->ctrl.mode, FJA_MODE_TORQUE);
    assert_true(rig->loop.backend.current_cmd_a != 0.0f);
}

/* The joint reading, the stuck-value check off (the simulator's default,
 * as on a CiA 402 joint): JOINT_FROZEN at 1 rad/s. */
static void test_matrix_clear_refused_while_the_joint_reading_is_frozen(void **state)
{
    (void)state;
    sim_params_t prm;
    sim_params_default(&prm);
    frozen_row("joint_reading_frozen", &prm, false, 1.0, FJA_FAULT_JOINT_FROZEN);
}

/* The same with the 14-bit joint's reading noise and its stuck-value bound
 * (test_sensor_frozen.c: 2e-4 rad, 48 readings): JOINT_FROZEN latches
 * first, and the clear is refused before the stuck run reaches its bound. */
static void test_matrix_clear_refused_while_the_noisy_joint_reading_is_frozen(void **state)
{
    (void)state;
    sim_params_t prm;
    sim_params_default(&prm);
    prm.noise_joint_rad = 2.0e-4;
    prm.joint_stuck_readings = 48u;
    frozen_row("noisy_joint_frozen", &prm, false, 1.0, FJA_FAULT_JOINT_FROZEN);
}

/* The motor reading, the joint at 0.2 rad/s: MOTOR_FROZEN. */
static void test_matrix_clear_refused_while_the_motor_reading_is_frozen(void **state)
{
    (void)state;
    sim_params_t prm;
    sim_params_default(&prm);
    frozen_row("motor_reading_frozen", &prm, true, 0.2, FJA_FAULT_MOTOR_FROZEN);
}

/* Bad commands are refused (non-finite, or beyond the configured limit):
 * never a latched fault, the last good torque kept, the current within the
 * limit. */
static void test_matrix_nonfinite_and_out_of_range_commands(void **state)
{
    (void)state;
    run_up();
    fja_hal_can_frame_t f;
    assert_int_equal(
        fja_can_encode_cmd(1u, &(fja_cmd_t){.kind = FJA_CMD_SET_TORQUE, .tau_des_nm = 1.0f}, &f),
        FJA_OK);
    const float nan = NAN;
    memcpy(f.data, &nan, sizeof nan); /* little-endian host: the field's bytes */
    assert_int_equal(fja_hal_sim_inject_rx(&rig->loop.backend, &f), FJA_OK);
    tick(NULL, INJECT, 0u);
    assert_int_equal(tel()->last_reject_reason, FJA_CAN_REASON_NONFINITE);
    assert_true(fabsf(tel()->ctrl.tau_des_nm - 5.0f) < 1e-4f);
    send(&(fja_cmd_t){.kind = FJA_CMD_SET_TORQUE, .tau_des_nm = 1.0e6f}); /* beyond 30 N m */
    for (uint32_t n = 0; n < 200u; ++n) {
        tick(NULL, INJECT + 1u + n, 0u);
    }
    assert_int_equal(tel()->last_reject_reason, FJA_CAN_REASON_RANGE);
    assert_true((tel()->ctrl.status & FJA_STATUS_TAU_DES_CLIPPED) == 0u);
    assert_true(fabsf(tel()->ctrl.tau_des_nm - 5.0f) < 1e-4f);
    assert_int_equal(tel()->fault_causes, 0u);
    assert_true(rig->max_abs_current_a <= rig->loop.app_cfg.ctrl.current_max_a);
    printf("MATRIX %-28s refused (NaN: ERROR NONFINITE; 1e6 N m: ERROR RANGE, tau_des kept "
           "%.1f N m), no latch, max |i| %.3f A\n",
           "nonfinite_out_of_range_cmd", (double)tel()->ctrl.tau_des_nm,
           (double)rig->max_abs_current_a);
}

int main(void)
{
#define T(f) cmocka_unit_test_setup_teardown(f, setup, teardown)
    const struct CMUnitTest tests[] = {
        T(test_matrix_motor_encoder_frozen),
        T(test_matrix_joint_encoder_frozen),
        T(test_matrix_motor_encoder_invalid),
        T(test_matrix_joint_encoder_invalid),
        T(test_matrix_joint_encoder_jumps_500_counts),
        T(test_matrix_motor_encoder_jumps_5000_counts),
        T(test_matrix_deflection_limit),
        T(test_matrix_motor_speed_limit),
        T(test_matrix_late_steps),
        T(test_matrix_clock_jump_1_s),
        T(test_matrix_doubled_steps),
        T(test_matrix_command_silence),
        T(test_matrix_failed_current_write),
        T(test_matrix_jammed_motor_dob_bound),
        T(test_matrix_can_bus_off),
        T(test_matrix_clear_refused_while_bus_off),
        T(test_matrix_clear_refused_while_steps_are_late),
        T(test_matrix_clear_refused_while_the_motor_is_jammed),
        T(test_matrix_clear_refused_while_an_encoder_is_invalid),
        T(test_matrix_clear_refused_while_the_joint_reading_is_frozen),
        T(test_matrix_clear_refused_while_the_noisy_joint_reading_is_frozen),
        T(test_matrix_clear_refused_while_the_motor_reading_is_frozen),
        T(test_matrix_nonfinite_and_out_of_range_commands),
    };
#undef T
    return cmocka_run_group_tests(tests, NULL, NULL);
}
