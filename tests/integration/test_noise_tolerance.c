// SPDX-License-Identifier: Apache-2.0
/*
 * test_noise_tolerance.c - how much white reading noise on the 14-bit joint
 * encoder each joint class's design tolerates (docs/results.md, "Reading
 * noise each class tolerates").
 *
 * Each class's design runs its own case at zero torque ("hold": the
 * grounded bench held, P3's grounded joint; the ankle, the knees and the
 * hip free under gravity, P3's ankle_f, knee_f, knee_m, hip_m), the same
 * case tracking 1 N m at 1 Hz ("sine", mode TORQUE), and for the swinging
 * classes P1's slow drive ("drive", the joint an ideal velocity source at
 * 0.5 rad/s, zero torque); 3 s from the enable, the window the last 2.5 s.  Joint noise 0 to 4e-4
 * rad std (a count is 3.83e-4 rad), motor noise 2e-5 rad (P5's), TOL_SEEDS seeds.  Per run: the
 * motor command's AC RMS at the output over the window (the ticks before any fault), the fraction
 * of the window's ticks at the current limit, and the first fault cause latched and when (from the
 * enable).  Prints one row per class, case and noise ("NOISETOL ...").
 *
 * Checks:
 *   - the grounded class, 4e-4 rad of joint noise (1.04 counts), grounded
 *     hold: no fault, no tick at the current limit, and the command's RMS
 *     at most GROUNDED_RMS_MAX_NM, the project's command-noise target for
 *     P1 and P4 (docs/results.md: <= 3 N m).  Measured 1.75 N m (the motor
 *     encoder's 2e-5 rad alone gives 1.61); the shared default design
 *     (order 3, 54 Hz) gives 25.1 N m and 29 % of the ticks at the limit;
 *   - each class whose design this file pins (grounded, knee, hip) runs its
 *     own case clean, no fault and no tick at the limit, in every run kind
 *     over the whole range, as docs/results.md states.  The ankle's rows are
 *     printed, not checked here: at 1e-4 rad its design is already at the
 *     limit now and then (its table, docs/results.md).
 * Arguments: KEY=VALUE settings for every run (fja_sim's keys, e.g.
 * grounded.ctrl.design.ph_hz=54), and case=NAME for that case's rows alone.
 */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include <cmocka.h>

#include "fja_fault.h"
#include "fja_math.h"
#include "sim_loop.h"
#include "sim_params.h"
#include "sim_protocols.h"

#define TOL_SEEDS           4u
#define TOL_RUN_S           3.0 /**< each run from the enable */
#define TOL_DISCARD_S       0.5 /**< the window is the rest */
#define TOL_DRIVE_RAD_S     0.5
#define TOL_MOTOR_NOISE_RAD 2.0e-5
#define TOL_LEVELS          5u
static const double k_levels[TOL_LEVELS] = {0.0, 1.0e-4, 2.0e-4, 3.0e-4, 4.0e-4};

#define TOL_SINE_NM 1.0
#define TOL_SINE_HZ 1.0

typedef enum { RUN_HOLD = 0, RUN_SINE = 1, RUN_DRIVE = 2 } run_kind_t;
static const char *const k_kind_names[] = {"hold", "sine", "drive"};

/* Settings from the command line (KEY=VALUE, as fja_sim's --set), applied to every run. */
#define TOL_MAX_SETS 16
static const char *g_sets[TOL_MAX_SETS];
static int g_n_sets;
static const char *g_only_case; /* case=NAME on the command line: the table for that case alone */

/** One class's case at one noise level, over the seeds. */
typedef struct {
    double cmd_rms_nm;    /**< sqrt of the mean over seeds of the window's command variance */
    double cmd_rms_worst; /**< the worst seed's */
    double clip_frac;     /**< the worst seed's fraction of window ticks at the limit */
    unsigned faulted;     /**< seeds that latched a fault */
    uint32_t cause;       /**< the first cause of the earliest trip, FJA_FAULT_NONE: none */
    double trip_s;        /**< the earliest trip, from the enable; NAN: none */
} tol_row_t;

static void base_params(sim_params_t *prm, double joint_noise_rad, uint64_t seed)
{
    sim_params_default(prm);
    assert_int_equal(sim_params_set_reference(prm, "default", NULL, 0u), FJA_OK);
    prm->noise_joint_rad = joint_noise_rad;
    prm->noise_motor_rad = TOL_MOTOR_NOISE_RAD;
    prm->noise_seed = seed;
    for (int i = 0; i < g_n_sets; ++i) {
        char key[96];
        const char *eq = strchr(g_sets[i], '=');
        assert_non_null(eq);
        const size_t n = (size_t)(eq - g_sets[i]);
        assert_true(n < sizeof key);
        memcpy(key, g_sets[i], n);
        key[n] = '\0';
        assert_int_equal(sim_params_set(prm, key, eq + 1, NULL, 0u), FJA_OK);
    }
}

static const sim_case_t *case_named(const sim_case_t *cases, size_t n, const char *name)
{
    for (size_t i = 0; i < n; ++i) {
        if (strcmp(cases[i].name, name) == 0) {
            return &cases[i];
        }
    }
    return NULL;
}

/* One run: the design of case `name`'s class on that case at zero torque
 * (RUN_HOLD) or tracking TOL_SINE_NM at TOL_SINE_HZ (RUN_SINE, mode TORQUE),
 * or on P1's slow drive at zero torque (RUN_DRIVE).  var: the window's
 * command variance. */
static void run_one(double noise, uint64_t seed, const char *name, run_kind_t kind, double *var,
                    double *clip_frac, uint32_t *cause, double *trip_s)
{
    sim_params_t base, prm;
    base_params(&base, noise, seed);
    sim_case_t cases[SIM_P3_CASES];
    const size_t n = sim_p3_cases(&base, cases);
    const sim_case_t *c = case_named(cases, n, name);
    assert_non_null(c);
    sim_params_for_class(&base, c->cls, &prm);
    sim_human_t human = c->human;
    if (kind == RUN_DRIVE) {
        human = (sim_human_t){.kind = SIM_HUMAN_VELOCITY, .velocity_rad_s = TOL_DRIVE_RAD_S};
    }
    static sim_loop_t l;
    assert_int_equal(sim_loop_init(&l, &prm, &human), FJA_OK);
    if (kind == RUN_DRIVE) {
        sim_plant_set_motor(&l.plant, 0.0, TOL_DRIVE_RAD_S); /* steady motion, as P1 */
    }
    assert_int_equal(sim_loop_enable(&l, SIM_CONTROL_FULL,
                                     kind == RUN_SINE ? FJA_MODE_TORQUE : FJA_MODE_ZERO_TORQUE),
                     FJA_OK);
    const double tick_s = l.plant.cfg.tick_s;
    const uint64_t n_all = (uint64_t)llround(TOL_RUN_S / tick_s);
    const uint64_t n_discard = (uint64_t)llround(TOL_DISCARD_S / tick_s);
    const double nm_per_a = l.plant.cfg.gear_ratio * l.plant.cfg.torque_constant_nm_a;
    const uint64_t onset = fja_app_telemetry(&l.app)->ticks;
    double ref = 0.0, sum = 0.0, sum_sq = 0.0;
    uint64_t m = 0u, clip = 0u;
    *cause = FJA_FAULT_NONE;
    *trip_s = NAN;
    for (uint64_t k = 0; k < n_all; ++k) {
        if (kind == RUN_SINE) {
            const double t = tick_s * (double)k;
            assert_int_equal(
                sim_loop_set_torque(&l, TOL_SINE_NM * sin(FJA_TWO_PI * TOL_SINE_HZ * t)), FJA_OK);
        }
        sim_sample_t s;
        sim_loop_tick(&l, &s);
        const fja_app_telemetry_t *tel = fja_app_telemetry(&l.app);
        if (tel->fault_code != FJA_FAULT_NONE) {
            *cause = (uint32_t)tel->fault_code;
            *trip_s = (double)(tel->fault_tick - onset) * tick_s;
            break; /* the window is the ticks before the fault */
        }
        if (k < n_discard) {
            continue;
        }
        const double cmd = s.current_cmd_a * nm_per_a;
        if (m == 0u) {
            ref = cmd;
        }
        sum += cmd - ref;
        sum_sq += (cmd - ref) * (cmd - ref);
        m++;
        const bool at_limit = (s.status & FJA_STATUS_TORQUE_CLIPPED) != 0u ||
                              fabs(s.current_applied_a) >= l.plant.cfg.current_limit_a;
        clip += at_limit ? 1u : 0u;
    }
    const double mean = m > 0u ? sum / (double)m : 0.0;
    *var = m > 0u ? fmax(sum_sq / (double)m - mean * mean, 0.0) : (double)NAN;
    *clip_frac = m > 0u ? (double)clip / (double)m : (double)NAN;
}

static tol_row_t run_row(double noise, const char *name, run_kind_t kind)
{
    tol_row_t r = {.cause = FJA_FAULT_NONE, .trip_s = NAN};
    double var_sum = 0.0;
    unsigned n_var = 0u;
    for (uint64_t seed = 1u; seed <= TOL_SEEDS; ++seed) {
        double var, clip, trip;
        uint32_t cause;
        run_one(noise, seed, name, kind, &var, &clip, &cause, &trip);
        if (isfinite(var)) {
            var_sum += var;
            n_var++;
            r.cmd_rms_worst = fmax(r.cmd_rms_worst, sqrt(var));
            r.clip_frac = fmax(r.clip_frac, clip);
        }
        if (cause != FJA_FAULT_NONE) {
            r.faulted++;
            if (isnan(r.trip_s) || trip < r.trip_s) {
                r.trip_s = trip;
                r.cause = cause;
            }
        }
    }
    r.cmd_rms_nm = n_var > 0u ? sqrt(var_sum / (double)n_var) : (double)NAN;
    return r;
}

static bool clean(const tol_row_t *r)
{
    return r->faulted == 0u && r->clip_frac <= 0.0;
}

static void print_row(const char *name, run_kind_t kind, double noise, const tol_row_t *r)
{
    printf("NOISETOL %-8s %-5s joint %.0e rad (%.2f counts): cmd_rms %7.3f N m (worst seed "
           "%7.3f), at limit %6.2f %%, faults %u of %u",
           name, k_kind_names[kind], noise, noise / (FJA_TWO_PI / 16384.0), r->cmd_rms_nm,
           r->cmd_rms_worst, 100.0 * r->clip_frac, r->faulted, TOL_SEEDS);
    if (r->faulted > 0u) {
        printf(" (first %s after %.3f s)", fja_fault_name((int)r->cause), r->trip_s);
    }
    printf("\n");
}

/** The grounded hold's command bound at 4e-4 rad (header comment), N m. */
#define GROUNDED_RMS_MAX_NM 3.0

static void test_grounded_class_holds_a_count_of_joint_noise(void **state)
{
    (void)state;
    const tol_row_t r = run_row(4.0e-4, "grounded", RUN_HOLD);
    print_row("grounded", RUN_HOLD, 4.0e-4, &r);
    assert_int_equal(r.faulted, 0u);
    assert_true(r.clip_frac <= 0.0);
    assert_true(r.cmd_rms_worst <= GROUNDED_RMS_MAX_NM);
}

static void test_noise_tolerance_table(void **state)
{
    (void)state;
    static const char *const names[] = {"grounded", "ankle_f", "knee_f", "knee_m", "hip_m"};
    for (size_t i = 0; i < sizeof names / sizeof names[0]; ++i) {
        for (int kind = RUN_HOLD; kind <= RUN_DRIVE; ++kind) {
            if ((kind == RUN_DRIVE && strcmp(names[i], "grounded") == 0) ||
                (g_only_case != NULL && strcmp(names[i], g_only_case) != 0)) {
                continue; /* a held joint is not driven */
            }
            for (size_t j = 0; j < TOL_LEVELS; ++j) {
                const tol_row_t r = run_row(k_levels[j], names[i], (run_kind_t)kind);
                print_row(names[i], (run_kind_t)kind, k_levels[j], &r);
                if (strcmp(names[i], "ankle_f") != 0) {
                    assert_true(clean(&r)); /* docs/results.md: clean to 4e-4 rad */
                }
            }
        }
    }
}

int main(int argc, char **argv)
{
    for (int i = 1; i < argc; ++i) {
        if (strncmp(argv[i], "case=", 5u) == 0) {
            g_only_case = argv[i] + 5;
        } else if (g_n_sets < TOL_MAX_SETS) {
            g_sets[g_n_sets++] = argv[i];
        }
    }
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_grounded_class_holds_a_count_of_joint_noise),
        cmocka_unit_test(test_noise_tolerance_table),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
