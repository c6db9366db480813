// SPDX-License-Identifier: Apache-2.0
/*
 * test_sensor_frozen.c - the encoders against the plant model
 * (firmware/control/fja_sensor_mon.h) in closed loop: the real application
 * step on the simulated actuator, an encoder value frozen while its sample
 * counter moves (the staleness check passes), and the tick it is caught.
 * Rows print as
 *   FROZEN <case> cause <name> after <n> ms, peak torque error <e> N m
 * (docs/safety.md's rows), the peak being the largest |true spring torque -
 * what the firmware measures| between the freeze and the zero current.
 * Then the same with the joint encoder's reading noise on and the
 * stuck-value check on (JOINT_STUCK, the board's bound
 * FJA_APP_STUCK_JOINT_READINGS): rows
 *   STUCK <reference> <case> cause <name> after <n> ms
 * Then the runs that must not trip: P6, the calibration run and an
 * identification, noise-free and with that noise and check (P1-P5 and the
 * human cases: test_supervision_margins).  Then why the 14-bit joint's
 * bound is not shorter where the joint moves: two gates measured against
 * the frozen reading and 600 s healthy runs (rows GATE ...).  Last the
 * motor encoder with reading noise and its stuck-value check on
 * (MOTOR_STUCK): a frozen motor reading caught at the bound (rows STUCK
 * <reference> motor ...), and with that noise P1-P4, P6, the human cases,
 * the calibration run and an identification latching no fault, P5's runs
 * what they latch with the check off.
 */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>

#include <cmocka.h>

#include "sim_cal.h"
#include "sim_ident.h"
#include "sim_loop.h"
#include "sim_params.h"
#include "sim_protocols.h"
#include "sim_test_runs.h"
#include "fja_math.h"

typedef enum { FREEZE_NONE = 0, FREEZE_JOINT = 1, FREEZE_MOTOR = 2 } freeze_t;

typedef struct {
    sim_loop_t loop;
    sim_observer_t obs;
    freeze_t freeze;
    uint32_t frozen_raw;
    double peak_err_nm; /* since the freeze, while current flows */
} rig_t;

/* The rig's observer (sim_loop.h): the frozen value in place of the
 * latched one, and the torque error measured after each step. */
static void rig_latched(void *ctx, sim_loop_t *l)
{
    const rig_t *r = ctx;
    if (r->freeze == FREEZE_JOINT) {
        l->backend.joint.raw = r->frozen_raw;
    } else if (r->freeze == FREEZE_MOTOR) {
        l->backend.motor.raw = r->frozen_raw;
    }
}

static void rig_stepped(void *ctx, const sim_loop_t *l)
{
    rig_t *r = ctx;
    if (r->freeze != FREEZE_NONE && l->backend.current_cmd_a != 0.0f) {
        const fja_app_telemetry_t *tel = fja_app_telemetry(&l->app);
        const double err = fabs(sim_plant_spring_torque_nm(&l->plant) - (double)tel->ctrl.tau_a_nm);
        if (err > r->peak_err_nm) {
            r->peak_err_nm = err;
        }
    }
}

static rig_t *new_rig_with(const sim_params_t *prm, const sim_human_t *h)
{
    rig_t *r = calloc(1u, sizeof *r);
    assert_non_null(r);
    r->obs = (sim_observer_t){.latched = rig_latched, .stepped = rig_stepped, .ctx = r};
    sim_params_t own = *prm;
    own.observer = &r->obs;
    assert_int_equal(sim_loop_init(&r->loop, &own, h), FJA_OK);
    return r;
}

/* A rig on one of P3's cases, with that case's class's design: the
 * firmware of an actuator mounted on that joint. */
static rig_t *new_case_rig(const sim_params_t *prm, const sim_case_t *c)
{
    sim_params_t own;
    sim_params_for_class(prm, c->cls, &own);
    return new_rig_with(&own, &c->human);
}

static rig_t *new_rig(const sim_human_t *h)
{
    sim_params_t prm;
    sim_params_default(&prm);
    return new_rig_with(&prm, h);
}

/* One tick: sim_loop_tick, the freeze applied by the rig's observer. */
static void tick(rig_t *r)
{
    sim_loop_tick(&r->loop, NULL);
}

static const fja_app_telemetry_t *tel_of(const rig_t *r)
{
    return fja_app_telemetry(&r->loop.app);
}

static void start_freeze(rig_t *r, freeze_t which)
{
    fja_hal_sim_latch(&r->loop.backend);
    r->frozen_raw = which == FREEZE_JOINT ? r->loop.backend.joint.raw : r->loop.backend.motor.raw;
    r->freeze = which;
    r->peak_err_nm = 0.0;
}

/* Ticks from the first frozen tick to the latching one (1: that same
 * tick), or 0 when nothing latched within max_ticks. */
static uint32_t ticks_to_latch(rig_t *r, uint32_t max_ticks)
{
    for (uint32_t n = 1u; n <= max_ticks; ++n) {
        tick(r);
        if (tel_of(r)->fault_code != FJA_FAULT_NONE) {
            return n;
        }
    }
    return 0u;
}

static void print_row(const char *name, const rig_t *r, uint32_t n)
{
    const fja_app_telemetry_t *tel = tel_of(r);
    printf("FROZEN %-34s cause %-13s after %3u ms, peak torque error %.2f N m\n", name,
           fja_fault_name((int)tel->fault_code), n, r->peak_err_nm);
}

/* A joint moving at v, zero-torque mode (the wearer walks); the joint
 * reading freezes.  Returns the ticks to the latch (0: none in 2 s); *r
 * keeps the rig for the caller's checks. */
static uint32_t frozen_joint_moving(double v_rad_s, rig_t **out)
{
    const sim_human_t h = {.kind = SIM_HUMAN_VELOCITY, .velocity_rad_s = v_rad_s};
    rig_t *r = new_rig(&h);
    assert_int_equal(sim_loop_enable(&r->loop, SIM_CONTROL_FULL, FJA_MODE_ZERO_TORQUE), FJA_OK);
    for (uint32_t n = 0; n < 500u; ++n) {
        tick(r);
    }
    assert_int_equal(tel_of(r)->fault_causes, 0u);
    start_freeze(r, FREEZE_JOINT);
    const uint32_t n = ticks_to_latch(r, 2000u);
    char name[64];
    (void)snprintf(name, sizeof name, "joint at %.1f rad/s", v_rad_s);
    print_row(name, r, n);
    *out = r;
    return n;
}

/* The current is zero with the fault output on once a cause latched. */
static void assert_safe(const rig_t *r)
{
    assert_true(r->loop.backend.current_cmd_a == 0.0f);
    assert_true(r->loop.backend.fault_output);
}

/* With the default bounds (set by the runs that must not trip) the frozen
 * joint is caught, by whichever check sees it first; the row says which
 * and when. */
static void test_frozen_joint_at_1_rad_s_is_caught_within_20_ms(void **state)
{
    (void)state;
    rig_t *r = NULL;
    const uint32_t n = frozen_joint_moving(1.0, &r);
    assert_int_equal(tel_of(r)->fault_code, FJA_FAULT_JOINT_FROZEN);
    assert_true(n >= 1u && n <= 20u);
    assert_safe(r);
    free(r);
}

static void test_frozen_joint_at_0_2_rad_s_is_caught(void **state)
{
    (void)state;
    rig_t *r = NULL;
    const uint32_t n = frozen_joint_moving(0.2, &r);
    assert_true(n >= 1u);
    assert_safe(r);
    free(r);
}

/* A swinging human joint at rest, torque mode at 0 N m; the reading
 * freezes, then a 5 N m command moves the motor and, through the person's
 * compliance, the joint.  Printed with the tick it is caught (0: not in
 * 2 s); either a cause latched, with zero current, or the torque error the
 * frozen reading leaves stays below the DOB bound. */
static void test_frozen_joint_held_still_then_torque_step(void **state)
{
    (void)state;
    sim_params_t prm;
    sim_params_default(&prm);
    sim_case_t cases[SIM_P3_CASES];
    const size_t nc = sim_p3_cases(&prm, cases);
    for (size_t i = 0; i < nc; ++i) {
        if (cases[i].human.kind != SIM_HUMAN_SWING) {
            continue;
        }
        rig_t *r = new_case_rig(&prm, &cases[i]);
        assert_int_equal(sim_loop_enable(&r->loop, SIM_CONTROL_FULL, FJA_MODE_TORQUE), FJA_OK);
        for (uint32_t n = 0; n < 1000u; ++n) {
            tick(r);
        }
        assert_int_equal(tel_of(r)->fault_causes, 0u);
        start_freeze(r, FREEZE_JOINT);
        for (uint32_t n = 0; n < 10u; ++n) {
            tick(r);
        }
        assert_int_equal(tel_of(r)->fault_causes, 0u);
        assert_int_equal(fja_app_command(&r->loop.app, &(fja_cmd_t){.kind = FJA_CMD_SET_TORQUE,
                                                                    .tau_des_nm = 5.0f}),
                         FJA_OK);
        const uint32_t n = ticks_to_latch(r, 2000u);
        char name[64];
        (void)snprintf(name, sizeof name, "%s still, 5 N m step", cases[i].name);
        print_row(name, r, n);
        if (n >= 1u) {
            assert_safe(r);
        } else {
            assert_true(r->peak_err_nm < (double)r->loop.app_cfg.dob_max_nm);
        }
        free(r);
    }
}

/* A grounded joint: the frozen value is the true one, nothing is wrong
 * (no torque error) and nothing may trip, through torque steps. */
static void test_frozen_joint_on_a_grounded_joint_is_not_a_fault(void **state)
{
    (void)state;
    sim_params_t prm;
    sim_params_default(&prm);
    const sim_human_t ground = {.kind = SIM_HUMAN_GROUNDED,
                                .theta0_rad = sim_params_ground_angle_rad(&prm)};
    rig_t *r = new_rig(&ground);
    assert_int_equal(sim_loop_enable(&r->loop, SIM_CONTROL_FULL, FJA_MODE_TORQUE), FJA_OK);
    for (uint32_t n = 0; n < 500u; ++n) {
        tick(r);
    }
    start_freeze(r, FREEZE_JOINT);
    const float steps[] = {5.0f, -5.0f, 10.0f, 0.0f};
    for (size_t k = 0; k < sizeof steps / sizeof steps[0]; ++k) {
        assert_int_equal(fja_app_command(&r->loop.app, &(fja_cmd_t){.kind = FJA_CMD_SET_TORQUE,
                                                                    .tau_des_nm = steps[k]}),
                         FJA_OK);
        assert_int_equal(ticks_to_latch(r, 500u), 0u);
    }
    printf("FROZEN %-34s no fault: the reading is the true angle, peak torque error %.2f N m\n",
           "grounded joint, torque steps", r->peak_err_nm);
    assert_true(r->peak_err_nm < 0.5);
    free(r);
}

/* The motor reading freezes while the wearer moves the joint at 0.2 rad/s. */
static void test_frozen_motor_is_caught(void **state)
{
    (void)state;
    const sim_human_t h = {.kind = SIM_HUMAN_VELOCITY, .velocity_rad_s = 0.2};
    rig_t *r = new_rig(&h);
    assert_int_equal(sim_loop_enable(&r->loop, SIM_CONTROL_FULL, FJA_MODE_ZERO_TORQUE), FJA_OK);
    for (uint32_t n = 0; n < 500u; ++n) {
        tick(r);
    }
    start_freeze(r, FREEZE_MOTOR);
    const uint32_t n = ticks_to_latch(r, 2000u);
    print_row("motor, joint at 0.2 rad/s", r, n);
    assert_true(n >= 1u);
    assert_safe(r);
    free(r);
}

/* ---- the stuck-value check, the joint encoder with reading noise ---- */

/* Both joint encoders: the default 14-bit one and the 19-bit one. */
static const char *const k_references[] = {"default", "hires"};

/* The noise and the stuck bound of these runs: sim_test_runs.h. */

static void noisy_params(sim_params_t *prm, size_t reference)
{
    sim_params_default(prm);
    assert_int_equal(sim_params_set_reference(prm, k_references[reference], NULL, 0u), FJA_OK);
    prm->noise_joint_rad = sim_test_joint_noise_rad[reference];
    prm->p5_noise_joint_rad = sim_test_joint_noise_rad[reference];
    prm->joint_stuck_readings = sim_test_joint_stuck_bound[reference];
}

/* The joint moving at v (zero-torque mode) freezes; ticks to the latch. */
static uint32_t stuck_joint_moving(size_t reference, double v_rad_s)
{
    sim_params_t prm;
    noisy_params(&prm, reference);
    const sim_human_t h = {.kind = SIM_HUMAN_VELOCITY, .velocity_rad_s = v_rad_s};
    rig_t *r = new_rig_with(&prm, &h);
    assert_int_equal(sim_loop_enable(&r->loop, SIM_CONTROL_FULL, FJA_MODE_ZERO_TORQUE), FJA_OK);
    for (uint32_t n = 0; n < 500u; ++n) {
        tick(r);
    }
    assert_int_equal(tel_of(r)->fault_causes, 0u);
    start_freeze(r, FREEZE_JOINT);
    const uint32_t n = ticks_to_latch(r, 2000u);
    printf("STUCK %-7s bound %2u, joint at %.1f rad/s%-12s cause %-13s after %3u ms\n",
           k_references[reference], (unsigned)sim_test_joint_stuck_bound[reference], v_rad_s, "",
           fja_fault_name((int)tel_of(r)->fault_code), n);
    assert_true(tel_of(r)->fault_code == FJA_FAULT_JOINT_STUCK ||
                tel_of(r)->fault_code == FJA_FAULT_JOINT_FROZEN);
    assert_safe(r);
    free(r);
    return n;
}

static void test_stuck_joint_at_1_and_0_2_rad_s_is_caught(void **state)
{
    (void)state;
    /* the 19-bit encoder at the board's bound: within 20 ms at both speeds */
    uint32_t fast = stuck_joint_moving(1u, 1.0);
    assert_true(fast >= 1u && fast <= 20u);
    uint32_t slow = stuck_joint_moving(1u, 0.2);
    assert_true(slow >= 1u && slow <= 20u);
    /* the 14-bit one: the model's JOINT_FROZEN within 20 ms at 1 rad/s; at
     * 0.2 rad/s JOINT_STUCK once its bound of 48 readings stands (give or
     * take one: the first frozen value may differ from the last reading) */
    fast = stuck_joint_moving(0u, 1.0);
    assert_true(fast >= 1u && fast <= 20u);
    slow = stuck_joint_moving(0u, 0.2);
    assert_true(slow > 20u && slow <= sim_test_joint_stuck_bound[0] + 2u);
}

/* A joint held still (grounded; a swinging link at rest) in torque mode;
 * the reading freezes as a 5 N m command moves the motor.  Caught within
 * 100 ms, by JOINT_STUCK: the model has nothing to see on the grounded joint. */
static void test_stuck_joint_held_still_under_a_torque_step_is_caught_within_100_ms(void **state)
{
    (void)state;
    for (size_t ref = 0; ref < 2u; ++ref) {
        sim_params_t prm;
        noisy_params(&prm, ref);
        sim_case_t cases[SIM_P3_CASES];
        const size_t nc = sim_p3_cases(&prm, cases);
        for (size_t i = 0; i < nc; ++i) {
            if (cases[i].human.kind != SIM_HUMAN_GROUNDED &&
                cases[i].human.kind != SIM_HUMAN_SWING) {
                continue;
            }
            rig_t *r = new_case_rig(&prm, &cases[i]);
            assert_int_equal(sim_loop_enable(&r->loop, SIM_CONTROL_FULL, FJA_MODE_TORQUE), FJA_OK);
            for (uint32_t n = 0; n < 1000u; ++n) {
                tick(r);
            }
            assert_int_equal(tel_of(r)->fault_causes, 0u);
            const int64_t motor_before = fja_enc_count(fja_app_motor_enc(&r->loop.app));
            start_freeze(r, FREEZE_JOINT);
            assert_int_equal(fja_app_command(&r->loop.app, &(fja_cmd_t){.kind = FJA_CMD_SET_TORQUE,
                                                                        .tau_des_nm = 5.0f}),
                             FJA_OK);
            const uint32_t n = ticks_to_latch(r, 2000u);
            const int64_t moved = fja_enc_count(fja_app_motor_enc(&r->loop.app)) - motor_before;
            printf("STUCK %-7s bound %2u, %-8s still, 5 N m step cause %-13s after %3u ms (motor "
                   "moved %lld counts)\n",
                   k_references[ref], (unsigned)sim_test_joint_stuck_bound[ref], cases[i].name,
                   fja_fault_name((int)tel_of(r)->fault_code), n, (long long)moved);
            assert_int_equal(tel_of(r)->fault_code, FJA_FAULT_JOINT_STUCK);
            assert_true(n >= 1u && n <= 100u);
            assert_true(moved != 0);
            assert_safe(r);
            free(r);
        }
    }
}

/* ---- runs that must not trip (P1-P5, the human cases: test_supervision_margins) ---- */

/* The runs below: noise-free (the stuck-value checks off, the default),
 * with the reference's joint noise and the joint's check on
 * (noisy_params), or with the motor noise and the motor's check on
 * (motor_noisy_params, below). */
typedef enum { NOISE_OFF = 0, NOISE_JOINT = 1, NOISE_MOTOR = 2 } noise_t;

static void motor_noisy_params(sim_params_t *prm, size_t reference);

static void run_params(sim_params_t *prm, size_t reference, noise_t noise)
{
    if (noise == NOISE_JOINT) {
        noisy_params(prm, reference);
    } else if (noise == NOISE_MOTOR) {
        motor_noisy_params(prm, reference);
    } else {
        sim_params_default(prm);
        assert_int_equal(sim_params_set_reference(prm, k_references[reference], NULL, 0u), FJA_OK);
    }
}

static const char *noise_name(noise_t noise)
{
    return noise == NOISE_JOINT   ? "noise on, stuck check on"
           : noise == NOISE_MOTOR ? "motor noise on, motor check on"
                                  : "noise-free";
}

static void p6_latches_no_fault(size_t reference, noise_t noisy)
{
    sim_params_t prm;
    run_params(&prm, reference, noisy);
    static sim_p6_result_t p6;
    assert_int_equal(sim_p6_run(&prm, &p6), FJA_OK);
    for (size_t i = 0; i < p6.n_runs; ++i) {
        for (size_t c = 0; c < SIM_P6_CASES; ++c) {
            printf("P6 %s %s delay %u %s stable %d fault %u\n", k_references[reference],
                   noise_name(noisy), p6.runs[i].delay_ticks, p6.runs[i].cases[c].name,
                   (int)p6.runs[i].stable, (unsigned)p6.runs[i].cases[c].health.fault);
            if (p6.runs[i].stable) {
                assert_int_equal(p6.runs[i].cases[c].health.fault, 0u);
            }
            /* JOINT_STUCK latches the SENSOR bit: never, stable or not (a
             * run that the noise makes ring latches OSCILLATION, EXTERNAL) */
            assert_int_equal(p6.runs[i].cases[c].health.fault & FJA_FAULT_BIT_SENSOR, 0u);
        }
    }
}

static void test_p6_stable_runs_latch_no_fault(void **state)
{
    (void)state;
    p6_latches_no_fault(0u, NOISE_OFF);
}

/* P6 with the joint noise and the stuck-value check, both encoders. */
static void test_p6_stable_runs_latch_no_fault_with_noise(void **state)
{
    (void)state;
    p6_latches_no_fault(0u, NOISE_JOINT);
    p6_latches_no_fault(1u, NOISE_JOINT);
}

/* P6 with the motor noise and the motor's check, both encoders. */
static void test_p6_stable_runs_latch_no_fault_with_motor_noise(void **state)
{
    (void)state;
    p6_latches_no_fault(0u, NOISE_MOTOR);
    p6_latches_no_fault(1u, NOISE_MOTOR);
}

static void calibration_run(const sim_params_t *base, const char *name, sim_cal_result_t *res)
{
    sim_params_t prm = *base;
    sim_cal_default_error(&prm);
    assert_int_equal(sim_cal_procedure(&prm, res), FJA_OK);
    printf("CAL %s: state %s after %.1f s\n", name, sim_cal_state_name(res->state),
           res->duration_s);
}

/* Noise-free, with the joint noise and with the motor noise: the run is
 * done, and with either noise the run with the check on ends as the one
 * with it off, at the same time. */
static void calibration_latches_no_fault(noise_t noisy)
{
    for (size_t r = 0; r < 2u; ++r) {
        sim_params_t prm;
        run_params(&prm, r, noisy);
        static sim_cal_result_t res;
        char name[64];
        (void)snprintf(name, sizeof name, "%s %s", k_references[r], noise_name(noisy));
        calibration_run(&prm, name, &res);
        assert_int_equal(res.state, FJA_CAL_DONE);
        if (noisy == NOISE_OFF) {
            continue;
        }
        static sim_cal_result_t off;
        prm.joint_stuck_readings = 0u;
        prm.motor_stuck_readings = 0u;
        (void)snprintf(name, sizeof name, "%s %s, check off", k_references[r],
                       noisy == NOISE_JOINT ? "noise on" : "motor noise on");
        calibration_run(&prm, name, &off);
        assert_int_equal(res.state, off.state);
        assert_true(res.duration_s == off.duration_s);
    }
}

static void test_calibration_run_latches_no_fault(void **state)
{
    (void)state;
    calibration_latches_no_fault(NOISE_OFF);
}

static void test_calibration_run_latches_no_fault_with_noise(void **state)
{
    (void)state;
    calibration_latches_no_fault(NOISE_JOINT);
}

static void test_calibration_run_latches_no_fault_with_motor_noise(void **state)
{
    (void)state;
    calibration_latches_no_fault(NOISE_MOTOR);
}

static void identification_latches_no_fault(noise_t noisy)
{
    for (size_t r = 0; r < 2u; ++r) {
        sim_params_t prm;
        run_params(&prm, r, noisy);
        fja_ident_cfg_t icfg;
        sim_ident_cfg_default(&icfg);
        sim_ident_result_t res;
        assert_int_equal(sim_ident_run(&prm, &icfg, 0.5, NULL, NULL, &res), FJA_OK);
        printf("IDENT %s %s: %u ticks, fault %u, max |i| %.2f A\n", k_references[r],
               noise_name(noisy), res.ticks, (unsigned)res.fault, res.max_abs_current_a);
        assert_true(res.ticks > 1000u);
        assert_int_equal(res.fault, 0u);
    }
}

static void test_identification_latches_no_fault(void **state)
{
    (void)state;
    identification_latches_no_fault(NOISE_OFF);
}

static void test_identification_latches_no_fault_with_noise(void **state)
{
    (void)state;
    identification_latches_no_fault(NOISE_JOINT);
}

static void test_identification_latches_no_fault_with_motor_noise(void **state)
{
    (void)state;
    identification_latches_no_fault(NOISE_MOTOR);
}

/* ---- why the 14-bit joint's bound is not shorter where the joint moves ---- */

/* A shorter bound where the joint "must be moving" needs evidence of that
 * motion while the joint reading stands.  Two gates measured here, each
 * against the frozen reading at 0.2 rad/s and against healthy runs with
 * the 14-bit encoder's noise (docs/safety.md, "Stuck encoders"):
 *   - the motor has moved by k_gate_motor_counts or more since the value
 *     stood (a still joint under a moving motor means a changing
 *     deflection);
 *   - the controller's filtered joint velocity (20 Hz) was
 *     k_gate_rad_s or more when the value stood (the joint was moving). */
static const int64_t k_gate_motor_counts = 200; /* 8 joint counts */
static const float k_gate_rad_s = 0.15f;

typedef struct {
    uint32_t ticks;       /* run before the first fault, or all of it */
    uint16_t longest;     /* longest run of unchanged joint readings */
    uint16_t motor_gated; /* ... among those with the motor moved by the gate */
    uint16_t vel_gated;   /* ... among those begun at the velocity gate */
} runs_t;

/* n ticks of case h on prm, torque mode, tau_des = amp sin(2 pi 8 Hz t),
 * up to the first fault when to_fault (a prescribed joint's readings do
 * not depend on the loop, so its figures hold past a fault). */
static runs_t healthy_runs(const sim_params_t *prm, const sim_human_t *h, double amp_nm, uint32_t n,
                           bool to_fault)
{
    rig_t *r = new_rig_with(prm, h);
    sim_loop_t *l = &r->loop;
    assert_int_equal(sim_loop_enable(l, SIM_CONTROL_FULL, FJA_MODE_TORQUE), FJA_OK);
    runs_t o = {0};
    int64_t m_start = 0;
    int64_t travel = 0;
    float w_start = 0.0f;
    for (; o.ticks < n && !(to_fault && tel_of(r)->fault_causes != 0u); ++o.ticks) {
        const double t = (double)o.ticks * 1.0e-3;
        assert_int_equal(sim_loop_set_torque(l, amp_nm * sin(FJA_TWO_PI * 8.0 * t)), FJA_OK);
        /* the velocity as it stood before this tick's reading */
        const float w = fja_ctrl_joint_velocity_rad_s(fja_app_ctrl(&l->app));
        sim_loop_tick(l, NULL);
        const uint16_t same = fja_enc_same_readings(fja_app_joint_enc(&l->app));
        const int64_t m = fja_enc_count(fja_app_motor_enc(&l->app));
        if (same == 1u) {
            m_start = m;
            travel = 0;
            w_start = w;
        }
        if (same == 0u) {
            continue;
        }
        const int64_t d = m > m_start ? m - m_start : m_start - m;
        travel = d > travel ? d : travel;
        o.longest = same > o.longest ? same : o.longest;
        if (travel >= k_gate_motor_counts && same > o.motor_gated) {
            o.motor_gated = same;
        }
        if (fabsf(w_start) >= k_gate_rad_s && same > o.vel_gated) {
            o.vel_gated = same;
        }
    }
    free(r);
    return o;
}

/* The frozen reading at 0.2 rad/s passes the velocity gate, not the motor
 * gate: the zero-torque loop follows the frozen reading and stops the motor
 * within a few ticks.  Healthy runs pass either gate with long runs: the
 * grounded joint under P3's drive (the motor moves, the joint stands) and
 * a zero-torque joint swung at 1.5 Hz (reversals entered at the gate's
 * velocity, as the filtered velocity lags), 600 s each.  So neither gate
 * gives 20 readings, and the 14-bit bound stays 48. */
static void test_no_gate_gives_the_14_bit_joint_20_ms(void **state)
{
    (void)state;
    sim_params_t prm;
    noisy_params(&prm, 0u);
    prm.joint_stuck_readings = 0u; /* the runs' figures, not the check */
    /* the frozen reading: the motor's travel and the velocity at the freeze */
    const sim_human_t h = {.kind = SIM_HUMAN_VELOCITY, .velocity_rad_s = 0.2};
    rig_t *r = new_rig_with(&prm, &h);
    assert_int_equal(sim_loop_enable(&r->loop, SIM_CONTROL_FULL, FJA_MODE_ZERO_TORQUE), FJA_OK);
    for (uint32_t n = 0; n < 500u; ++n) {
        tick(r);
    }
    const float w_freeze = fja_ctrl_joint_velocity_rad_s(fja_app_ctrl(&r->loop.app));
    const int64_t m0 = fja_enc_count(fja_app_motor_enc(&r->loop.app));
    start_freeze(r, FREEZE_JOINT);
    int64_t travel = 0;
    for (uint32_t n = 0; n < 20u; ++n) {
        tick(r);
        const int64_t d = fja_enc_count(fja_app_motor_enc(&r->loop.app)) - m0;
        travel = d > travel ? d : (-d > travel ? -d : travel);
    }
    printf("GATE frozen joint at 0.2 rad/s: velocity %.3f rad/s at the freeze, motor travel "
           "%lld counts in 20 ms (a motor at 0.2 rad/s: %.0f)\n",
           (double)w_freeze, (long long)travel,
           0.2 * 0.02 * prm.plant_motor_counts_per_rev / FJA_TWO_PI);
    free(r);
    assert_true(w_freeze >= k_gate_rad_s);
    assert_true(travel < k_gate_motor_counts);
    /* healthy runs, 600 s each (to the first fault) */
    const sim_human_t ground = {.kind = SIM_HUMAN_GROUNDED,
                                .theta0_rad = sim_params_ground_angle_rad(&prm)};
    const runs_t g = healthy_runs(&prm, &ground, 10.0, 600000u, true);
    printf("GATE grounded, 10 N m at 8 Hz, %u ms: longest run %u, with the motor moved %lld "
           "counts %u, begun at %.2f rad/s %u\n",
           g.ticks, (unsigned)g.longest, (long long)k_gate_motor_counts, (unsigned)g.motor_gated,
           (double)k_gate_rad_s, (unsigned)g.vel_gated);
    const sim_human_t swing = {.kind = SIM_HUMAN_POSITION, .amplitude_rad = 0.1, .freq_hz = 1.5};
    const runs_t s = healthy_runs(&prm, &swing, 0.0, 600000u, false);
    printf("GATE joint swung 0.1 rad at 1.5 Hz, 0 N m, %u ms: longest run %u, with the motor "
           "moved %lld counts %u, begun at %.2f rad/s %u\n",
           s.ticks, (unsigned)s.longest, (long long)k_gate_motor_counts, (unsigned)s.motor_gated,
           (double)k_gate_rad_s, (unsigned)s.vel_gated);
    /* either gate at 20: a healthy run at or above it (the motor gate), or
     * inside the margin of two the supervision's figures keep (the velocity
     * gate: twice its longest run reaches 20) */
    assert_true(g.motor_gated >= 20u);
    assert_true(2u * s.vel_gated >= 20u);
}

/* ---- the stuck-value check, the motor encoder with reading noise ---- */

/* The motor encoder's noise in these runs and the bound.  The board's
 * quadrature counter has no reading noise (a count changes only when the
 * shaft crosses an edge), so a still motor repeats its value for ever and
 * the check is off there; it is for a motor encoder read as a value (an
 * absolute or SPI part).  2e-5 rad is P5's noise-run figure, 1.30 counts
 * of 2 pi / 409600: a healthy still reading repeats up to 12-14 times in
 * 10 h of such noise (docs/safety.md, "Stuck encoders"), the most likely
 * value coming with p = 0.30 per reading at most; 24 is that figure with a
 * margin of 10 readings, p^24 about 3e-13 per tick. */
static const double k_motor_noise_rad = 2.0e-5;
static const uint16_t k_motor_stuck_bound = 24u;

static void motor_noisy_params(sim_params_t *prm, size_t reference)
{
    sim_params_default(prm);
    assert_int_equal(sim_params_set_reference(prm, k_references[reference], NULL, 0u), FJA_OK);
    prm->noise_motor_rad = k_motor_noise_rad;
    prm->p5_noise_motor_rad = k_motor_noise_rad;
    prm->motor_stuck_readings = k_motor_stuck_bound;
}

/* The frozen motor reading on human h with class cls's design in mode,
 * after settle ticks with tau_des; ticks to the latch (0: none in 2 s).
 * The rig is freed. */
static uint32_t stuck_motor(size_t reference, const char *name, const sim_human_t *h,
                            sim_joint_class_t cls, fja_mode_t mode, float tau_des_nm,
                            fja_fault_t *cause)
{
    sim_params_t prm;
    motor_noisy_params(&prm, reference);
    sim_params_for_class(&prm, cls, &prm);
    rig_t *r = new_rig_with(&prm, h);
    assert_int_equal(sim_loop_enable(&r->loop, SIM_CONTROL_FULL, mode), FJA_OK);
    if (mode == FJA_MODE_TORQUE) {
        assert_int_equal(fja_app_command(&r->loop.app, &(fja_cmd_t){.kind = FJA_CMD_SET_TORQUE,
                                                                    .tau_des_nm = tau_des_nm}),
                         FJA_OK);
    }
    for (uint32_t n = 0; n < 1000u; ++n) {
        tick(r);
    }
    assert_int_equal(tel_of(r)->fault_causes, 0u);
    start_freeze(r, FREEZE_MOTOR);
    const uint32_t n = ticks_to_latch(r, 2000u);
    *cause = tel_of(r)->fault_code;
    printf("STUCK %-7s motor bound %2u, %-26s cause %-13s after %3u ms, value %.0f\n",
           k_references[reference], (unsigned)k_motor_stuck_bound, name,
           fja_fault_name((int)*cause), n, (double)tel_of(r)->fault_value);
    if (*cause == FJA_FAULT_MOTOR_STUCK) {
        assert_true(tel_of(r)->fault_value == (float)k_motor_stuck_bound);
    }
    assert_safe(r);
    free(r);
    return n;
}

/* The first frozen reading is a fresh noisy sample the firmware has not
 * seen, equal to the reading before it only by chance; from it on each
 * frozen reading adds one to the run: MOTOR_STUCK on the bound-th frozen
 * reading or the one after.  On the grounded joint at 5 N m nothing moves,
 * the model has nothing to see and MOTOR_STUCK answers so; where the joint
 * can move (P3's swinging cases at rest, 0 N m; a joint at 0.2 rad/s) the
 * loop on the frozen reading moves it and MOTOR_FROZEN may answer first,
 * never later than the bound. */
static void test_stuck_motor_is_caught_at_its_bound(void **state)
{
    (void)state;
    for (size_t ref = 0; ref < 2u; ++ref) {
        sim_params_t prm;
        motor_noisy_params(&prm, ref);
        sim_case_t cases[SIM_P3_CASES];
        const size_t nc = sim_p3_cases(&prm, cases);
        for (size_t i = 0; i < nc; ++i) {
            const bool grounded = cases[i].human.kind == SIM_HUMAN_GROUNDED;
            if (!grounded && cases[i].human.kind != SIM_HUMAN_SWING) {
                continue;
            }
            char name[64];
            (void)snprintf(name, sizeof name, "%s still, %s", cases[i].name,
                           grounded ? "5 N m" : "0 N m");
            fja_fault_t cause = FJA_FAULT_NONE;
            const uint32_t n = stuck_motor(ref, name, &cases[i].human, cases[i].cls,
                                           FJA_MODE_TORQUE, grounded ? 5.0f : 0.0f, &cause);
            if (grounded) {
                assert_int_equal(cause, FJA_FAULT_MOTOR_STUCK);
                assert_true(n >= k_motor_stuck_bound && n <= k_motor_stuck_bound + 1u);
            } else {
                assert_true(cause == FJA_FAULT_MOTOR_STUCK || cause == FJA_FAULT_MOTOR_FROZEN);
                assert_true(n >= 1u && n <= k_motor_stuck_bound + 1u);
            }
        }
        const sim_human_t moving = {.kind = SIM_HUMAN_VELOCITY, .velocity_rad_s = 0.2};
        fja_fault_t cause = FJA_FAULT_NONE;
        const uint32_t n = stuck_motor(ref, "joint at 0.2 rad/s", &moving, SIM_CLASS_KNEE,
                                       FJA_MODE_ZERO_TORQUE, 0.0f, &cause);
        assert_true(cause == FJA_FAULT_MOTOR_STUCK || cause == FJA_FAULT_MOTOR_FROZEN);
        assert_true(n >= 1u && n <= k_motor_stuck_bound + 1u);
    }
}

/* 3 s of P3's hardest drive (10 N m at 8 Hz) on case h: no fault, and the
 * longest run of unchanged motor readings under half the bound. */
static void motor_noisy_drive(const sim_params_t *prm, const char *name, const sim_human_t *h)
{
    rig_t *r = new_rig_with(prm, h);
    sim_loop_t *l = &r->loop;
    assert_int_equal(sim_loop_enable(l, SIM_CONTROL_FULL, FJA_MODE_TORQUE), FJA_OK);
    for (uint32_t n = 0; n < 3000u; ++n) {
        const double t = (double)n * 1.0e-3;
        assert_int_equal(sim_loop_set_torque(l, 10.0 * sin(FJA_TWO_PI * 8.0 * t)), FJA_OK);
        sim_loop_tick(l, NULL);
    }
    const fja_app_telemetry_t *tel = fja_app_telemetry(&l->app);
    printf("MOTOR NOISE %-16s motor repeats %u of %u, faults 0x%x\n", name,
           (unsigned)tel->peak_motor_repeats, (unsigned)k_motor_stuck_bound,
           (unsigned)tel->fault_causes);
    assert_int_equal(tel->fault_causes, 0u);
    assert_true(2u * tel->peak_motor_repeats < k_motor_stuck_bound);
    free(r);
}

/* With the motor noise and its check on: P1-P4, the human cases driven
 * hard and at 4 rad/s latch no fault, and P5's perturbations (one noise
 * seed) what they latch with the check off, on both joint encoders. */
static void test_protocols_and_human_cases_with_motor_noise_latch_no_fault(void **state)
{
    (void)state;
    for (size_t ref = 0; ref < 2u; ++ref) {
        sim_params_t prm;
        motor_noisy_params(&prm, ref);
        sim_case_t cases[SIM_P3_CASES];
        const size_t nc = sim_p3_cases(&prm, cases);
        sim_params_t c; /* each case on its class's design, the moved joint on the knee's */
        for (size_t i = 0; i < nc; ++i) {
            sim_params_for_class(&prm, cases[i].cls, &c);
            motor_noisy_drive(&c, cases[i].name, &cases[i].human);
        }
        const sim_human_t fast = {.kind = SIM_HUMAN_VELOCITY, .velocity_rad_s = 4.0};
        sim_params_for_class(&prm, SIM_CLASS_KNEE, &c);
        motor_noisy_drive(&c, "velocity 4 rad/s", &fast);
        static sim_p5_result_t p5;
        sim_test_p1_to_p4_latch_no(&prm, UINT32_MAX);
        /* P5: no SENSOR-bit cause, and each run latches what it latches
         * with the check off (one undeclared tick with this noise makes the
         * 14-bit loop latch an EXTERNAL-bit cause either way) */
        prm.p5_noise_seeds = 1u;
        assert_int_equal(sim_p5_run(&prm, &p5), FJA_OK);
        static sim_p5_result_t p5_off;
        sim_params_t off = prm;
        off.motor_stuck_readings = 0u;
        assert_int_equal(sim_p5_run(&off, &p5_off), FJA_OK);
        assert_int_equal(p5.n_runs, p5_off.n_runs);
        for (size_t i = 0; i < p5.n_runs; ++i) {
            printf("P5 %s motor noise %-20s fault 0x%x, check off 0x%x\n", k_references[ref],
                   p5.runs[i].perturbation, (unsigned)p5.runs[i].health.fault,
                   (unsigned)p5_off.runs[i].health.fault);
            assert_int_equal(p5.runs[i].health.fault & FJA_FAULT_BIT_SENSOR, 0u);
            assert_int_equal(p5.runs[i].health.fault, p5_off.runs[i].health.fault);
        }
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_frozen_joint_at_1_rad_s_is_caught_within_20_ms),
        cmocka_unit_test(test_frozen_joint_at_0_2_rad_s_is_caught),
        cmocka_unit_test(test_frozen_joint_held_still_then_torque_step),
        cmocka_unit_test(test_frozen_joint_on_a_grounded_joint_is_not_a_fault),
        cmocka_unit_test(test_frozen_motor_is_caught),
        cmocka_unit_test(test_p6_stable_runs_latch_no_fault),
        cmocka_unit_test(test_calibration_run_latches_no_fault),
        cmocka_unit_test(test_identification_latches_no_fault),
        cmocka_unit_test(test_stuck_joint_at_1_and_0_2_rad_s_is_caught),
        cmocka_unit_test(test_stuck_joint_held_still_under_a_torque_step_is_caught_within_100_ms),
        cmocka_unit_test(test_p6_stable_runs_latch_no_fault_with_noise),
        cmocka_unit_test(test_calibration_run_latches_no_fault_with_noise),
        cmocka_unit_test(test_identification_latches_no_fault_with_noise),
        cmocka_unit_test(test_no_gate_gives_the_14_bit_joint_20_ms),
        cmocka_unit_test(test_stuck_motor_is_caught_at_its_bound),
        cmocka_unit_test(test_protocols_and_human_cases_with_motor_noise_latch_no_fault),
        cmocka_unit_test(test_p6_stable_runs_latch_no_fault_with_motor_noise),
        cmocka_unit_test(test_calibration_run_latches_no_fault_with_motor_noise),
        cmocka_unit_test(test_identification_latches_no_fault_with_motor_noise),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
