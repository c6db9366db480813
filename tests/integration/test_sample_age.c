// SPDX-License-Identifier: Apache-2.0
/*
 * test_sample_age.c - one encoder latched older than the other: the
 * plant's motor encoder reads its angle 500 us and 1000 us before the tick
 * (plant_motor_age_us), undeclared and declared (ctrl.motor_age_us), in P1
 * and P4 as fja_sim runs them (the knee class's design; sim_p1_run,
 * sim_p4_run), against the same protocols with both encoders at the tick.
 *
 * Undeclared, the motor angle trails by omega a, which the controller
 * reads as a spring torque k omega a and holds: P1's damping coefficient
 * a3 becomes -k a (-0.1 and -0.2 N m s/rad with k = 200 N m/rad; within
 * 10 % here), and P4's residual torque grows more than fivefold.  Declared,
 * the controller carries the motor angle to the joint's instant
 * (fja_ctrl.h, "Alignment") and the figures return to those with both at
 * the tick within these margins:
 *   - P1 mean |a2| and |a3|, and worst-phase |a3|: at most 5e-5 (N m,
 *     N m s/rad) above their values with both at the tick (these move by
 *     a few 1e-5 with any change of the loop, as the encoders' steps fall
 *     differently over the windows; smaller is no failure);
 *   - P4 rms_full: within 10 %;
 *   - the command noise grows with the age (the older reading leaves the
 *     loop a shorter margin near its crossover, and the motor encoder's
 *     steps are extrapolated): P1 cmd_rms within 1.25 (500 us) and 1.6
 *     (1000 us) times, P4 cmd_rms_full within 1.1 and 1.3 times; no
 *     clipping, no fault.
 */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>

#include <cmocka.h>

#include "sim_protocols.h"
#include "sim_test_util.h"

/* The runs: both at the tick, then each age undeclared and declared. */
enum { AT_TICK = 0, U500 = 1, D500 = 2, U1000 = 3, D1000 = 4, RUNS = 5 };

typedef struct {
    sim_p1_result_t p1[RUNS];
    sim_p4_result_t p4[RUNS];
} age_runs_t;

static const char *const k_name[RUNS] = {"both at the tick", "500 us undeclared", "500 us declared",
                                         "1000 us undeclared", "1000 us declared"};

static const sim_p1_row_t *full(const sim_p1_result_t *r)
{
    return &r->rows[SIM_CONTROL_FULL];
}

static int setup(void **state)
{
    age_runs_t *r = calloc(1u, sizeof *r);
    if (r == NULL) {
        return -1;
    }
    const unsigned age_us[RUNS] = {0u, 500u, 500u, 1000u, 1000u};
    const unsigned declared_us[RUNS] = {0u, 0u, 500u, 0u, 1000u};
    for (size_t i = 0; i < RUNS; ++i) {
        sim_params_t prm;
        sim_params_default(&prm);
        prm.plant_motor_age_us = age_us[i];
        prm.ctrl_motor_age_us = declared_us[i];
        if (sim_p1_run(&prm, &r->p1[i]) != FJA_OK || sim_p4_run(&prm, &r->p4[i], NULL) != FJA_OK) {
            free(r);
            return -1;
        }
        const sim_p1_row_t *f = full(&r->p1[i]);
        printf("  %-18s P1 a2 %+.3e a3 %+.3e a3_worst %.3e cmd_rms %.3f N m | P4 rms_full %.4f "
               "N m cmd_rms_full %.3f N m\n",
               k_name[i], f->a2, f->a3, f->a3_worst, f->effort.cmd_rms_nm, r->p4[i].rms_full,
               r->p4[i].effort_full.cmd_rms_nm);
    }
    *state = r;
    return 0;
}

static int teardown(void **state)
{
    free(*state);
    return 0;
}

static void expect_healthy(const age_runs_t *r, size_t i)
{
    char what[64];
    (void)snprintf(what, sizeof what, "P1 full, %s", k_name[i]);
    EXPECT_NO_FAULT(what, full(&r->p1[i])->health.fault);
    (void)snprintf(what, sizeof what, "P4 full, %s", k_name[i]);
    EXPECT_NO_FAULT(what, r->p4[i].health_full.fault);
}

static void test_sample_age_undeclared_reads_as_damping(void **state)
{
    const age_runs_t *r = *state;
    const double k = 200.0; /* the reference spring, N m/rad */
    const struct {
        size_t run;
        double age_s;
    } c[2] = {{U500, 0.5e-3}, {U1000, 1.0e-3}};
    for (size_t i = 0; i < 2u; ++i) {
        const double a3 = full(&r->p1[c[i].run])->a3;
        char what[64];
        (void)snprintf(what, sizeof what, "P1 a3, %s [N m s/rad]", k_name[c[i].run]);
        EXPECT_REL(what, a3, -k * c[i].age_s, 0.1);
        (void)snprintf(what, sizeof what, "P4 rms_full, %s / both at the tick", k_name[c[i].run]);
        EXPECT_GE(what, r->p4[c[i].run].rms_full / r->p4[AT_TICK].rms_full, 5.0);
        expect_healthy(r, c[i].run);
    }
    expect_done();
}

static void test_sample_age_declared_returns_the_figures(void **state)
{
    const age_runs_t *r = *state;
    const sim_p1_row_t *ref = full(&r->p1[AT_TICK]);
    const struct {
        size_t run;
        double p1_cmd, p4_cmd; /* the command-noise margins of the header */
    } c[2] = {{D500, 1.25, 1.1}, {D1000, 1.6, 1.3}};
    for (size_t i = 0; i < 2u; ++i) {
        const sim_p1_row_t *f = full(&r->p1[c[i].run]);
        const sim_p4_result_t *p4 = &r->p4[c[i].run];
        char what[96];
        (void)snprintf(what, sizeof what, "P1 |a2| - |a2| at the tick, %s [N m]", k_name[c[i].run]);
        EXPECT_LE(what, fabs(f->a2) - fabs(ref->a2), 5e-5);
        (void)snprintf(what, sizeof what, "P1 |a3| - |a3| at the tick, %s [N m s/rad]",
                       k_name[c[i].run]);
        EXPECT_LE(what, fabs(f->a3) - fabs(ref->a3), 5e-5);
        (void)snprintf(what, sizeof what, "P1 a3_worst - a3_worst at the tick, %s",
                       k_name[c[i].run]);
        EXPECT_LE(what, f->a3_worst - ref->a3_worst, 5e-5);
        (void)snprintf(what, sizeof what, "P4 rms_full, %s [N m]", k_name[c[i].run]);
        EXPECT_REL(what, p4->rms_full, r->p4[AT_TICK].rms_full, 0.1);
        (void)snprintf(what, sizeof what, "P1 cmd_rms / at the tick, %s", k_name[c[i].run]);
        EXPECT_LE(what, f->effort.cmd_rms_nm / ref->effort.cmd_rms_nm, c[i].p1_cmd);
        (void)snprintf(what, sizeof what, "P4 cmd_rms_full / at the tick, %s", k_name[c[i].run]);
        EXPECT_LE(what, p4->effort_full.cmd_rms_nm / r->p4[AT_TICK].effort_full.cmd_rms_nm,
                  c[i].p4_cmd);
        (void)snprintf(what, sizeof what, "P1 clip_frac, %s", k_name[c[i].run]);
        EXPECT_ABS_LE(what, f->effort.clip_frac, 0.0);
        (void)snprintf(what, sizeof what, "P4 clip_frac_full, %s", k_name[c[i].run]);
        EXPECT_ABS_LE(what, p4->effort_full.clip_frac, 0.0);
        expect_healthy(r, c[i].run);
    }
    expect_done();
}

int main(int argc, char **argv)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_sample_age_undeclared_reads_as_damping),
        cmocka_unit_test(test_sample_age_declared_returns_the_figures),
    };
    return RUN_PROTOCOL_TESTS(tests, argc, argv, setup, teardown);
}
