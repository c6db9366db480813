// SPDX-License-Identifier: Apache-2.0
/*
 * test_ankle_ringing.c - the ankle class's design on the free female ankle
 * (P3's ankle_f: I_H 0.0089 kg m^2, swinging under gravity) at zero
 * torque, with nothing undeclared, with one undeclared tick (P5's
 * delay+1) and with the undeclared 1 ms and 1.5 ms current loops (P5's
 * i_lag runs).  P5 runs these plants on P3's cases, but P3 measures only the
 * gain and lag of the sine's fundamental, and P5's hold is on the grounded
 * joint; this entry holds the free ankle.
 *
 * The hold is P5's (stable_hold_s, the AC RMS of tau_A over its last
 * stable_hold_window_s), and so is the target: at most stable_ring_rms_nm
 * (0.05 N m), no tick at the current limit, no fault.  Nominal, the ankle
 * meets it (0.006 N m).  One tick late, or with either slow loop, it does
 * not: the loop rings near 77 Hz (67 Hz with the 1.5 ms loop), the command
 * swinging 18.5 N m RMS (10.5 and 12.5 N m with the loops) and touching
 * the current limit, and nothing latches (docs/results.md, P5, "The free
 * ankle").  No joint-angle path of the design tool's 14-bit grid that
 * keeps the ankle's 1 dB and 10 degrees is quiet there; those three
 * entries are shortfalls,
 * bounded by the measured figure plus a margin.  The ringing is the 14-bit
 * joint encoder's steps through Coulomb friction, not a loop that has lost
 * its stability: one tick late without Coulomb friction and d_0 the same
 * design is quiet, on the 14-bit encoder and on ideal ones (checked here).
 * Prints each hold ("ANKLE ...").
 */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>

#include <cmocka.h>

#include "fja_math.h"
#include "sim_loop.h"
#include "sim_protocols.h"
#include "sim_proto_util.h"
#include "sim_test_util.h"

typedef struct {
    double tau_ac_rms_nm; /**< AC RMS of tau_A over the hold's window */
    double cmd_ac_rms_nm; /**< AC RMS of the motor torque command there */
    uint64_t limit_ticks; /**< ticks of the window at the current limit */
    uint32_t fault;       /**< latched fault bits over the whole hold */
    double peak_hz;       /**< the command's largest line over the window, 1 to 499 Hz */
} hold_t;

#define WINDOW_MAX 10000u

/* The frequency of the largest line of x[0..n) (its mean removed), on a
 * 0.25 Hz grid from 1 Hz to below Nyquist: where the loop rings. */
static double peak_line_hz(const double *x, size_t n, double tick_s)
{
    double mean = 0.0;
    for (size_t i = 0; i < n; ++i) {
        mean += x[i] / (double)n;
    }
    double best = -1.0, best_hz = NAN;
    for (double f = 1.0; f < 0.5 / tick_s - 1.0; f += 0.25) {
        double c = 0.0, s = 0.0;
        for (size_t i = 0; i < n; ++i) {
            const double ph = FJA_TWO_PI * f * tick_s * (double)i;
            c += (x[i] - mean) * cos(ph);
            s += (x[i] - mean) * sin(ph);
        }
        if (c * c + s * s > best) {
            best = c * c + s * s;
            best_hz = f;
        }
    }
    return best_hz;
}

/* P5's zero-torque hold, on the free ankle with the ankle class's design. */
static hold_t hold(const char *what, const sim_params_t *base)
{
    sim_params_t prm;
    sim_params_for_class(base, SIM_CLASS_ANKLE, &prm);
    sim_case_t cases[SIM_P3_CASES];
    (void)sim_p3_cases(&prm, cases);
    assert_string_equal(cases[1].name, "ankle_f");
    sim_loop_t *l = malloc(sizeof *l); /* large */
    assert_non_null(l);
    assert_int_equal(sim_loop_init(l, &prm, &cases[1].human), FJA_OK);
    assert_int_equal(sim_loop_enable(l, SIM_CONTROL_FULL, FJA_MODE_ZERO_TORQUE), FJA_OK);
    const uint64_t n_all = sim_ticks_for(l, prm.stable_hold_s);
    const uint64_t n_win = sim_ticks_for(l, prm.stable_hold_window_s);
    assert_true(n_win > 0u && n_win <= n_all && n_win <= WINDOW_MAX);
    double *cmd = malloc(n_win * sizeof *cmd);
    assert_non_null(cmd);
    const double nkt = l->plant.cfg.gear_ratio * l->plant.cfg.torque_constant_nm_a;
    double st = 0.0, stt = 0.0, sc = 0.0, scc = 0.0;
    hold_t h = {.limit_ticks = 0u};
    sim_health_t health;
    sim_health_start(&health);
    for (uint64_t n = 0; n < n_all; ++n) {
        sim_sample_t s;
        sim_loop_tick(l, &s);
        sim_health_add(&health, &s);
        if (n >= n_all - n_win) {
            const double c = s.current_cmd_a * nkt;
            st += s.tau_a_nm;
            stt += s.tau_a_nm * s.tau_a_nm;
            sc += c;
            scc += c * c;
            cmd[n - (n_all - n_win)] = c;
            h.limit_ticks += sim_sample_at_limit(l, &s) ? 1u : 0u;
        }
    }
    h.peak_hz = peak_line_hz(cmd, (size_t)n_win, l->plant.cfg.tick_s);
    free(cmd);
    free(l);
    const double inv = 1.0 / (double)n_win;
    h.tau_ac_rms_nm = sqrt(fmax(0.0, stt * inv - (st * inv) * (st * inv)));
    h.cmd_ac_rms_nm = sqrt(fmax(0.0, scc * inv - (sc * inv) * (sc * inv)));
    h.fault = health.fault;
    printf("ANKLE %-28s tau_A AC RMS %.4f N m, command AC RMS %.3f N m, %llu ticks at the limit, "
           "fault 0x%x; the command's largest line at %.2f Hz\n",
           what, h.tau_ac_rms_nm, h.cmd_ac_rms_nm, (unsigned long long)h.limit_ticks,
           (unsigned)h.fault, h.peak_hz);
    return h;
}

/* P5's stability limit of the hold (stable_ring_rms_nm), written out. */
#define HOLD_RING_RMS_NM 0.05

static void expect_quiet(const char *what, const hold_t *h)
{
    EXPECT_NO_FAULT(what, h->fault);
    EXPECT_LE("free ankle hold: tau_A AC RMS [N m]", h->tau_ac_rms_nm, HOLD_RING_RMS_NM);
    expect_true_(EXPECT_TARGET_, h->limit_ticks == 0u,
                 "free ankle hold: ticks at the current limit = %llu, must be 0",
                 (unsigned long long)h->limit_ticks);
}

static void test_ankle_ringing_free_ankle_hold_is_quiet(void **state)
{
    (void)state;
    sim_params_t prm;
    sim_params_default(&prm);
    const hold_t h = hold("nominal", &prm);
    expect_quiet("nominal", &h);
    expect_done();
}

static void test_ankle_ringing_free_ankle_hold_one_late_tick_is_quiet(void **state)
{
    (void)state;
    sim_params_t prm;
    sim_params_default(&prm);
    prm.delay_ticks += 1u;
    const hold_t h = hold("one undeclared tick", &prm);
    expect_quiet("one undeclared tick", &h);
    /* the bounds: measured 0.116 N m and 18.5 N m */
    BOUND_LE("one undeclared tick: tau_A AC RMS [N m]", h.tau_ac_rms_nm, 0.15);
    BOUND_LE("one undeclared tick: command AC RMS [N m]", h.cmd_ac_rms_nm, 24.0);
    expect_done();
}

static void test_ankle_ringing_free_ankle_hold_1ms_loop_is_quiet(void **state)
{
    (void)state;
    sim_params_t prm;
    sim_params_default(&prm);
    prm.plant_current_tau_s = 1.0e-3;
    const hold_t h = hold("undeclared 1 ms loop", &prm);
    expect_quiet("undeclared 1 ms loop", &h);
    /* the bounds: measured 0.058 N m and 10.5 N m */
    BOUND_LE("1 ms loop: tau_A AC RMS [N m]", h.tau_ac_rms_nm, 0.08);
    BOUND_LE("1 ms loop: command AC RMS [N m]", h.cmd_ac_rms_nm, 14.0);
    expect_done();
}

static void test_ankle_ringing_free_ankle_hold_1_5ms_loop_is_quiet(void **state)
{
    (void)state;
    sim_params_t prm;
    sim_params_default(&prm);
    prm.plant_current_tau_s = 1.5e-3;
    const hold_t h = hold("undeclared 1.5 ms loop", &prm);
    expect_quiet("undeclared 1.5 ms loop", &h);
    /* the bounds: measured 0.080 N m and 12.5 N m */
    BOUND_LE("1.5 ms loop: tau_A AC RMS [N m]", h.tau_ac_rms_nm, 0.11);
    BOUND_LE("1.5 ms loop: command AC RMS [N m]", h.cmd_ac_rms_nm, 17.0);
    expect_done();
}

/* The cause: the 14-bit steps through Coulomb friction.  One tick late,
 * without F_c and d_0 the 14-bit hold is quiet, and so is the linear loop
 * (ideal encoders as well: nothing sticks, the enable's transient dies
 * away).  On a fine encoder the firmware takes its fine table, so the
 * ankle's 14-bit path is set here as the 14-bit table has it. */
static void test_ankle_ringing_one_late_tick_is_quiet_without_friction(void **state)
{
    (void)state;
    sim_params_t coarse;
    sim_params_default(&coarse);
    sim_params_t ankle;
    sim_params_for_class(&coarse, SIM_CLASS_ANKLE, &ankle);
    fja_app_cfg_t cfg;
    assert_int_equal(sim_loop_app_cfg(&ankle, &cfg), FJA_OK);
    sim_params_t prm;
    sim_params_default(&prm);
    char err[128];
    char v[32];
    const struct {
        const char *key;
        double value;
    } path[] = {{"ankle.ctrl.design.ph_order", (double)cfg.ctrl.design.ph_order},
                {"ankle.ctrl.design.ph_taps", (double)cfg.ctrl.design.ph_taps},
                {"ankle.ctrl.design.ph_hz", (double)cfg.ctrl.design.ph_hz},
                {"ankle.ctrl.design.ph_zeta", (double)cfg.ctrl.design.ph_zeta},
                {"ankle.ctrl.design.ph_extra_poles", (double)cfg.ctrl.design.ph_extra_poles},
                {"ankle.ctrl.design.ph_extra_hz", (double)cfg.ctrl.design.ph_extra_hz}};
    for (size_t i = 0; i < sizeof path / sizeof path[0]; ++i) {
        (void)snprintf(v, sizeof v, "%.9g", path[i].value);
        assert_int_equal(sim_params_set(&prm, path[i].key, v, err, sizeof err), FJA_OK);
    }
    prm.delay_ticks += 1u;
    prm.plant_coulomb_nm = 0.0;
    prm.plant_load_torque_nm = 0.0;
    const hold_t h14 = hold("one tick, no F_c, 14-bit", &prm);
    expect_quiet("one tick, no F_c, 14-bit", &h14);
    prm.plant_joint_counts_per_rev = 16777216u;
    prm.plant_motor_counts_per_rev = 2147483648u;
    const hold_t lin = hold("one tick, no F_c, ideal enc.", &prm);
    expect_quiet("one tick, no F_c, ideal encoders", &lin);
    /* the linear loop's transient has died away */
    EXPECT_LE("one tick, linear loop: tau_A AC RMS [N m]", lin.tau_ac_rms_nm, 1e-4);
    expect_done();
}

int main(int argc, char **argv)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_ankle_ringing_free_ankle_hold_is_quiet),
        cmocka_unit_test(test_ankle_ringing_free_ankle_hold_one_late_tick_is_quiet),
        cmocka_unit_test(test_ankle_ringing_free_ankle_hold_1ms_loop_is_quiet),
        cmocka_unit_test(test_ankle_ringing_free_ankle_hold_1_5ms_loop_is_quiet),
        cmocka_unit_test(test_ankle_ringing_one_late_tick_is_quiet_without_friction),
    };
    return RUN_PROTOCOL_TESTS(tests, argc, argv, NULL, NULL);
}
