// SPDX-License-Identifier: Apache-2.0
/*
 * test_sensor_drift.c - an encoder reading that leaves the truth while its
 * value still moves and its sample counter runs (the stuck-value and
 * frozen checks pass), in closed loop: the real application step on the
 * simulated actuator, the reading fault injected in the plant's encoder
 * (sim_plant_set_reading_fault).  Two kinds: a reading that drifts (0.05,
 * 0.2 and 1 joint count per tick) and one that jumps by a constant offset
 * (a slipped magnet: 0.01, 0.05 and 0.1 rad), on the joint encoder and on
 * the motor encoder, on the grounded joint at 5 N m and on P3's swinging
 * knee (knee_m) at 0 N m, swung by a 1 s torque sine before the fault.
 * Rows print as
 *   DRIFT <case> <fault> cause <name> after <n> ms, torque error <e> N m,
 *   current <i> A (before: ...)
 * (docs/safety.md's table, "Drifting and slipped readings"): the largest
 * |true spring torque - desired torque| and |current command| from the
 * fault's first tick to the latch, and the error and the joint's swing over
 * the 0.5 s before the fault.  Each row is asserted: its cause, the latest
 * tick it latches on, the error bound (the measured figures rounded up).
 * Then the two model checks that stop a drift here, each turned off: the
 * drift runs on to another cause, later and at a larger error.
 */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "sim_loop.h"
#include "sim_params.h"
#include "sim_protocols.h"
#include "fja_math.h"

/** One reading fault. */
typedef struct {
    const char *name;
    bool joint;          /* the joint encoder (else the motor's) */
    double offset_rad;   /* at the first faulty reading */
    double drift_counts; /* per tick, in joint counts */
} fault_t;

/** What a run measured. */
typedef struct {
    fja_fault_t cause;
    uint32_t ticks;   /* from the fault's first tick to the latch (1: that tick); 0: none */
    double err_nm;    /* largest |tau_A - tau_des| over them */
    double current_a; /* largest |current command| over them */
    double err0_nm;   /* the same error over the 0.5 s before the fault */
    double swing_rad; /* half the joint's range over them */
} outcome_t;

typedef enum { CASE_GROUNDED = 0, CASE_KNEE = 1 } case_t;

static const char *const k_case_names[] = {"grounded, 5 N m", "knee_m swinging, 0 N m"};

/* The fault's angle per joint count. */
static double count_rad(const sim_params_t *prm)
{
    return FJA_TWO_PI / (double)prm->plant_joint_counts_per_rev;
}

/* Case c with fault f for at most max_ticks after 1.5 s of lead-in (the
 * knee: 1 s of a 4 N m sine at 0.8 Hz, near the shank's natural
 * frequency, then 0.5 s at 0 N m); mon, when not NULL, replaces the
 * default sensor_mon bounds (a check turned off). */
static outcome_t run(case_t c, const fault_t *f, uint32_t max_ticks,
                     const fja_sensor_mon_cfg_t *mon)
{
    sim_params_t base;
    sim_params_default(&base);
    sim_case_t cases[SIM_P3_CASES];
    const size_t nc = sim_p3_cases(&base, cases);
    const sim_case_t *pc = NULL;
    for (size_t i = 0; i < nc; ++i) {
        if (strcmp(cases[i].name, c == CASE_GROUNDED ? "grounded" : "knee_m") == 0) {
            pc = &cases[i];
        }
    }
    assert_non_null(pc);
    const sim_human_t *h = &pc->human;
    sim_params_t prm; /* with the design of the case's class, as P3 runs it */
    sim_params_for_class(&base, pc->cls, &prm);
    sim_loop_t *l = calloc(1u, sizeof *l);
    assert_non_null(l);
    assert_int_equal(sim_loop_init(l, &prm, h), FJA_OK);
    if (mon != NULL) {
        l->app_cfg.sensor_mon = *mon;
        assert_int_equal(fja_app_init(&l->app, &l->app_cfg), 0);
    }
    assert_int_equal(sim_loop_enable(l, SIM_CONTROL_FULL, FJA_MODE_TORQUE), FJA_OK);
    outcome_t o = {.cause = FJA_FAULT_NONE};
    const double tau_des = c == CASE_GROUNDED ? 5.0 : 0.0;
    assert_int_equal(sim_loop_set_torque(l, tau_des), FJA_OK);
    sim_sample_t s;
    double lo = 0.0;
    double hi = 0.0;
    for (uint32_t n = 0; n < 1500u; ++n) {
        double des = tau_des;
        if (c == CASE_KNEE) {
            /* swing the shank near its natural frequency, then let it swing */
            des = n < 1000u ? 4.0 * sin(FJA_TWO_PI * 0.8 * (double)n * 1.0e-3) : 0.0;
            assert_int_equal(sim_loop_set_torque(l, des), FJA_OK);
        }
        sim_loop_tick(l, &s);
        if (n == 1000u) {
            lo = s.theta_h_rad;
            hi = s.theta_h_rad;
        }
        if (n >= 1000u) {
            o.err0_nm = fmax(o.err0_nm, fabs(s.tau_a_nm - des));
            lo = fmin(lo, s.theta_h_rad);
            hi = fmax(hi, s.theta_h_rad);
        }
    }
    o.swing_rad = 0.5 * (hi - lo);
    assert_int_equal(fja_app_telemetry(&l->app)->fault_causes, 0u);
    sim_plant_set_reading_fault(&l->plant, f->joint, f->offset_rad,
                                f->drift_counts * count_rad(&prm));
    for (uint32_t n = 1u; n <= max_ticks; ++n) {
        sim_loop_tick(l, &s);
        o.err_nm = fmax(o.err_nm, fabs(s.tau_a_nm - tau_des));
        o.current_a = fmax(o.current_a, fabs(s.current_cmd_a));
        const fja_app_telemetry_t *tel = fja_app_telemetry(&l->app);
        if (tel->fault_code != FJA_FAULT_NONE) {
            o.cause = tel->fault_code;
            o.ticks = n;
            assert_true(l->backend.current_cmd_a == 0.0f);
            assert_true(l->backend.fault_output);
            break;
        }
    }
    free(l);
    return o;
}

static void print_row(case_t c, const fault_t *f, const outcome_t *o)
{
    printf("DRIFT %-22s %-27s cause %-15s after %5u ms, torque error %5.1f N m, current %4.2f A "
           "(before: error %.1f N m, joint swing %.2f rad)\n",
           k_case_names[c], f->name, fja_fault_name((int)o->cause), o->ticks, o->err_nm,
           o->current_a, o->err0_nm, o->swing_rad);
}

/* The faults and what stops each (the default bounds): the cause, the
 * latest tick it may latch on and the largest torque error before it, the
 * measured figures rounded up (the simulator is deterministic).  max_ms 0:
 * nothing latches in 20 s, and the error stays below max_err_nm. */
typedef struct {
    case_t c;
    fault_t f;
    fja_fault_t cause;
    uint32_t max_ms;
    double max_err_nm;
} row_t;

#define F_NONE FJA_FAULT_NONE /* nothing in 20 s */
static const row_t k_rows[] = {
    {CASE_GROUNDED,
     {"joint drift 0.05 count/tick", true, 0.0, 0.05},
     FJA_FAULT_MOTOR_FROZEN,
     8450u,
     32.5},
    {CASE_GROUNDED,
     {"joint drift 0.2 count/tick", true, 0.0, 0.2},
     FJA_FAULT_MOTOR_FROZEN,
     2220u,
     33.0},
    {CASE_GROUNDED,
     {"joint drift 1 count/tick", true, 0.0, 1.0},
     FJA_FAULT_MOTOR_FROZEN,
     470u,
     34.5},
    {CASE_GROUNDED, {"joint offset 0.01 rad", true, 0.01, 0.0}, F_NONE, 0u, 3.0},
    {CASE_GROUNDED, {"joint offset 0.025 rad", true, 0.025, 0.0}, F_NONE, 0u, 7.0},
    {CASE_GROUNDED, {"joint offset 0.05 rad", true, 0.05, 0.0}, FJA_FAULT_JOINT_JUMP, 1u, 0.5},
    {CASE_GROUNDED, {"joint offset 0.1 rad", true, 0.1, 0.0}, FJA_FAULT_JOINT_JUMP, 1u, 0.5},
    {CASE_GROUNDED,
     {"motor drift 0.05 count/tick", false, 0.0, 0.05},
     FJA_FAULT_ENC_DISAGREE,
     8140u,
     31.5},
    {CASE_GROUNDED, {"motor drift 0.2 count/tick", false, 0.0, 0.2}, FJA_FAULT_DOB, 2150u, 33.0},
    {CASE_GROUNDED, {"motor drift 1 count/tick", false, 0.0, 1.0}, FJA_FAULT_DOB, 440u, 33.0},
    {CASE_GROUNDED, {"motor offset 0.01 rad", false, 0.01, 0.0}, FJA_FAULT_DOB, 1u, 0.5},
    {CASE_GROUNDED,
     {"motor offset 0.05 rad", false, 0.05, 0.0},
     FJA_FAULT_DEFLECTION_RATE,
     1u,
     0.5},
    {CASE_GROUNDED, {"motor offset 0.1 rad", false, 0.1, 0.0}, FJA_FAULT_DEFLECTION_RATE, 1u, 0.5},
    {CASE_KNEE, {"joint drift 0.05 count/tick", true, 0.0, 0.05}, FJA_FAULT_VELOCITY, 4700u, 18.5},
    {CASE_KNEE, {"joint drift 0.2 count/tick", true, 0.0, 0.2}, FJA_FAULT_VELOCITY, 1640u, 25.0},
    {CASE_KNEE, {"joint drift 1 count/tick", true, 0.0, 1.0}, FJA_FAULT_DOB, 490u, 33.5},
    {CASE_KNEE, {"joint offset 0.01 rad", true, 0.01, 0.0}, F_NONE, 0u, 3.0},
    {CASE_KNEE, {"joint offset 0.025 rad", true, 0.025, 0.0}, F_NONE, 0u, 6.0},
    {CASE_KNEE, {"joint offset 0.05 rad", true, 0.05, 0.0}, FJA_FAULT_JOINT_JUMP, 1u, 0.5},
    {CASE_KNEE, {"joint offset 0.1 rad", true, 0.1, 0.0}, FJA_FAULT_JOINT_JUMP, 1u, 0.5},
    {CASE_KNEE, {"motor drift 0.05 count/tick", false, 0.0, 0.05}, FJA_FAULT_VELOCITY, 4500u, 17.5},
    {CASE_KNEE, {"motor drift 0.2 count/tick", false, 0.0, 0.2}, FJA_FAULT_VELOCITY, 1330u, 20.5},
    {CASE_KNEE, {"motor drift 1 count/tick", false, 0.0, 1.0}, FJA_FAULT_DOB, 450u, 30.0},
    {CASE_KNEE, {"motor offset 0.01 rad", false, 0.01, 0.0}, FJA_FAULT_VELOCITY, 1u, 0.5},
    {CASE_KNEE, {"motor offset 0.05 rad", false, 0.05, 0.0}, FJA_FAULT_DEFLECTION_RATE, 1u, 0.5},
    {CASE_KNEE, {"motor offset 0.1 rad", false, 0.1, 0.0}, FJA_FAULT_DEFLECTION_RATE, 1u, 0.5},
};

/* The fault in the plant's encoder, caught by its cause within its time,
 * the torque error before the latch below its bound (the rows above); and
 * for every drift, the latch before the true torque is off by the DOB
 * bound (35 N m), at most the current limit flowing. */
static void test_drifting_and_slipped_readings_are_stopped(void **state)
{
    (void)state;
    fja_app_cfg_t d;
    fja_app_cfg_default(&d);
    for (size_t i = 0; i < sizeof k_rows / sizeof k_rows[0]; ++i) {
        const row_t *w = &k_rows[i];
        const outcome_t o = run(w->c, &w->f, 20000u, NULL);
        print_row(w->c, &w->f, &o);
        assert_int_equal(o.cause, w->cause);
        if (w->max_ms == 0u) {
            assert_int_equal(o.ticks, 0u);
        } else {
            assert_true(o.ticks >= 1u && o.ticks <= w->max_ms);
        }
        assert_true(o.err_nm <= w->max_err_nm);
        if (w->f.drift_counts != 0.0) {
            assert_true(o.err_nm < (double)d.dob_max_nm);
        }
    }
}

/* The sensor_mon bounds with one check off (its bound out of reach). */
static fja_sensor_mon_cfg_t mon_without(fja_fault_t check)
{
    fja_app_cfg_t d;
    fja_app_cfg_default(&d);
    fja_sensor_mon_cfg_t m = d.sensor_mon;
    if (check == FJA_FAULT_ENC_DISAGREE) {
        m.disagree_nm = 1.0e6f;
    } else {
        m.motor_frozen_nm = 1.0e6f;
    }
    return m;
}

/* Row i with check off: another cause, later, after an error at least as
 * large (larger when more_error: where the error has not already reached
 * what the current limit allows). */
static void later_without(size_t i, fja_fault_t check, bool more_error)
{
    const row_t *w = &k_rows[i];
    assert_int_equal(w->cause, check);
    const outcome_t on = run(w->c, &w->f, 20000u, NULL);
    const fja_sensor_mon_cfg_t m = mon_without(check);
    const outcome_t off = run(w->c, &w->f, 20000u, &m);
    printf("DRIFT %-22s %-27s with %s off: cause %-15s after %5u ms, torque error %5.1f N m\n",
           k_case_names[w->c], w->f.name, fja_fault_name((int)check),
           fja_fault_name((int)off.cause), off.ticks, off.err_nm);
    assert_int_equal(on.cause, check);
    assert_true(off.cause != check);
    assert_true(off.ticks == 0u || off.ticks > on.ticks);
    assert_true(more_error ? off.err_nm > on.err_nm : off.err_nm >= on.err_nm);
}

static size_t row_of(case_t c, const char *name)
{
    for (size_t i = 0; i < sizeof k_rows / sizeof k_rows[0]; ++i) {
        if (k_rows[i].c == c && strcmp(k_rows[i].f.name, name) == 0) {
            return i;
        }
    }
    fail();
    return 0u;
}

/* The model's checks earn their place: without MOTOR_FROZEN the slow joint
 * drift on the grounded joint runs on to ENC_DISAGREE (8.7 s against
 * 8.3 s; the grounded class's slow joint path lets the error reach what
 * the current limit allows, 31.8 N m, before either); without ENC_DISAGREE
 * the slow motor drift runs on to the DOB bound (8.4 s, 32.2 N m against
 * 8.0 s, 30.6 N m). */
static void test_each_model_check_is_what_stops_its_drift(void **state)
{
    (void)state;
    later_without(row_of(CASE_GROUNDED, "joint drift 0.05 count/tick"), FJA_FAULT_MOTOR_FROZEN,
                  false);
    later_without(row_of(CASE_GROUNDED, "motor drift 0.05 count/tick"), FJA_FAULT_ENC_DISAGREE,
                  true);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_drifting_and_slipped_readings_are_stopped),
        cmocka_unit_test(test_each_model_check_is_what_stops_its_drift),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
