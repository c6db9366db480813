// SPDX-License-Identifier: Apache-2.0
/*
 * test_ctrl.c - the per-tick controller: modes, limits, faults, bad input,
 * and the closed-loop properties that define it (DOB rejects a load torque,
 * zero torque follows a moving joint without lag), on a small plant written
 * here: the motor on the spring, integrated by RK4 with a held command.
 */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include <cmocka.h>

#include "fja_ctrl.h"
#include "fja_defaults.h"
#include "fja_math.h"

#define T_TICK 1.0e-3

/* Motor side of equation (1) with a constant load torque; the joint angle is
 * imposed (grounded or a velocity source).  No friction, no quantisation:
 * the properties tested here are those of the linear design. */
typedef struct {
    double th, om;  /* motor angle and speed at the output */
    double load_nm; /* constant torque opposing the motor */
    double inertia, damping, stiffness;
    double lag_s;      /* current-loop time constant (0: the held command acts) */
    double v_nm;       /* the torque acting, through that lag */
    double th_sub[11]; /* the last tick's motor angle at its substep boundaries, 0.1 ms apart */
} plant_t;

static void plant_init(plant_t *p, double load_nm)
{
    *p = (plant_t){.th = 0.0,
                   .om = 0.0,
                   .load_nm = load_nm,
                   .inertia = 0.134,
                   .damping = 0.1414,
                   .stiffness = 200.0};
}

/* The torque acting at time t of the tick with the command tau held: the
 * first-order current lag solved exactly. */
static double plant_torque(const plant_t *p, double tau, double t)
{
    return p->lag_s > 0.0 ? tau + (p->v_nm - tau) * exp(-t / p->lag_s) : tau;
}

static double plant_acc(const plant_t *p, double th, double om, double tau, double th_h)
{
    return (tau - p->damping * om - p->load_nm - p->stiffness * (th - th_h)) / p->inertia;
}

/* Advance one tick; the joint angle moves at omega_h from th_h0. */
static void plant_tick(plant_t *p, double tau, double th_h0, double omega_h)
{
    const int sub = 10;
    const double h = T_TICK / sub;
    for (int i = 0; i < sub; ++i) {
        p->th_sub[i] = p->th;
        const double t0 = i * h;
        const double u0 = plant_torque(p, tau, t0);
        const double um = plant_torque(p, tau, t0 + 0.5 * h);
        const double u1 = plant_torque(p, tau, t0 + h);
        const double a1 = plant_acc(p, p->th, p->om, u0, th_h0 + omega_h * t0);
        const double a2 = plant_acc(p, p->th + 0.5 * h * p->om, p->om + 0.5 * h * a1, um,
                                    th_h0 + omega_h * (t0 + 0.5 * h));
        const double a3 = plant_acc(p, p->th + 0.5 * h * (p->om + 0.5 * h * a1),
                                    p->om + 0.5 * h * a2, um, th_h0 + omega_h * (t0 + 0.5 * h));
        const double a4 = plant_acc(p, p->th + h * (p->om + 0.5 * h * a2), p->om + h * a3, u1,
                                    th_h0 + omega_h * (t0 + h));
        p->th += h * p->om + h * h / 6.0 * (a1 + a2 + a3);
        p->om += h / 6.0 * (a1 + 2.0 * a2 + 2.0 * a3 + a4);
    }
    p->th_sub[sub] = p->th;
    p->v_nm = plant_torque(p, tau, T_TICK);
}

typedef struct {
    fja_ctrl_cfg_t cfg;
    fja_ctrl_t ctrl;
} fixture_t;

static int setup(void **state)
{
    static fixture_t f;
    fja_ctrl_cfg_default(&f.cfg);
    if (fja_ctrl_init(&f.ctrl, &f.cfg) != FJA_OK) {
        return -1;
    }
    *state = &f;
    return 0;
}

static fja_ctrl_out_t step(fja_ctrl_t *c, float th_m, float th_h)
{
    const fja_ctrl_in_t in = {.theta_m_rad = th_m, .theta_h_rad = th_h, .sensors_ok = true};
    fja_ctrl_out_t out;
    fja_ctrl_step(c, &in, &out);
    return out;
}

static void set_torque(fja_ctrl_t *c, float tau_nm)
{
    const fja_ctrl_setpoint_t sp = {.tau_des_nm = tau_nm};
    assert_int_equal(fja_ctrl_set_setpoint(c, &sp), FJA_OK);
}

/* Run the closed loop for n ticks on a grounded joint; returns the last output. */
static fja_ctrl_out_t run_grounded(fja_ctrl_t *c, plant_t *p, int n)
{
    fja_ctrl_out_t out = {0};
    for (int i = 0; i < n; ++i) {
        out = step(c, (float)p->th, 0.0f);
        plant_tick(p, (double)out.tau_m_nm, 0.0, 0.0);
    }
    return out;
}

/* fja_ctrl_init's result, which fja_ctrl_check_cfg must give for the same
 * configuration without an instance. */
static int init_checked(fja_ctrl_t *c, const fja_ctrl_cfg_t *cfg)
{
    const int rc = fja_ctrl_init(c, cfg);
    assert_int_equal(fja_ctrl_check_cfg(cfg), rc);
    return rc;
}

static void test_init_rejects_bad_configuration(void **state)
{
    fixture_t *f = *state;
    fja_ctrl_t c;
    fja_ctrl_cfg_t cfg = f->cfg;
    cfg.current_max_a = -1.0f;
    assert_int_equal(init_checked(&c, &cfg), FJA_ERR_RANGE);
    cfg = f->cfg;
    cfg.tau_des_max_nm = NAN;
    assert_int_equal(init_checked(&c, &cfg), FJA_ERR_NONFINITE);
    cfg = f->cfg;
    cfg.imp_stiffness_max_nm_rad = 2.0f * cfg.design.stiffness_nm_rad; /* not passive */
    assert_int_equal(init_checked(&c, &cfg), FJA_ERR_RANGE);
    cfg = f->cfg;
    cfg.design.lq_r = 0.0f;
    assert_int_equal(init_checked(&c, &cfg), FJA_ERR_RANGE);
    cfg = f->cfg;
    cfg.joint_fuse_hz = -1.0f;
    assert_int_equal(init_checked(&c, &cfg), FJA_ERR_RANGE);
    cfg.joint_fuse_hz = 0.26f / cfg.design.period_s; /* beyond a quarter of the tick rate */
    assert_int_equal(init_checked(&c, &cfg), FJA_ERR_RANGE);
    cfg.joint_fuse_hz = NAN;
    assert_int_equal(init_checked(&c, &cfg), FJA_ERR_NONFINITE);
    cfg = f->cfg;
    cfg.design.current_tau_s = -1e-4f;
    assert_int_equal(init_checked(&c, &cfg), FJA_ERR_RANGE);
    cfg.design.current_tau_s = NAN;
    assert_int_equal(init_checked(&c, &cfg), FJA_ERR_NONFINITE);
    cfg = f->cfg;
    cfg.motor_age_us = FJA_CTRL_AGE_MAX_US + 1u;
    assert_int_equal(init_checked(&c, &cfg), FJA_ERR_RANGE);
    cfg.motor_age_us = 0u;
    cfg.joint_age_us = FJA_CTRL_AGE_MAX_US + 1u;
    assert_int_equal(init_checked(&c, &cfg), FJA_ERR_RANGE);
    cfg.joint_age_us = FJA_CTRL_AGE_MAX_US; /* two periods: the most it extrapolates */
    assert_int_equal(init_checked(&c, &cfg), FJA_OK);
    cfg.design.period_s = 0.5e-3f; /* the same ages are four periods apart */
    assert_int_equal(init_checked(&c, &cfg), FJA_ERR_RANGE);
    cfg.motor_age_us = FJA_CTRL_AGE_MAX_US - 1000u; /* two periods again */
    assert_int_equal(init_checked(&c, &cfg), FJA_OK);
    assert_int_equal(fja_ctrl_init(NULL, &cfg), FJA_ERR_NULL);
    assert_int_equal(fja_ctrl_check_cfg(NULL), FJA_ERR_NULL);
    assert_int_equal(init_checked(&c, &f->cfg), FJA_OK);
}

static void test_disabled_mode_commands_zero_current(void **state)
{
    fixture_t *f = *state;
    for (int i = 0; i < 20; ++i) {
        const fja_ctrl_out_t out = step(&f->ctrl, 0.01f * (float)i, 0.0f);
        assert_true(out.tau_m_nm == 0.0f);
        assert_true(out.current_a == 0.0f);
        assert_int_equal(out.mode, FJA_MODE_DISABLED);
    }
}

/* In DISABLED the controller assumes a zero command for its DOB; an
 * application that drives the motor itself (identification) tells it the
 * applied torque, and the DOB then estimates the true disturbance (the load)
 * instead of reading the whole drive torque as one. */
static void test_note_applied_keeps_the_dob_on_the_real_plant_input(void **state)
{
    fixture_t *f = *state;
    static fja_ctrl_t blind;
    assert_int_equal(fja_ctrl_init(&blind, &f->cfg), FJA_OK);
    plant_t p;
    plant_t q;
    plant_init(&p, 1.5);
    plant_init(&q, 1.5);
    fja_ctrl_out_t out = {0};
    fja_ctrl_out_t out_blind = {0};
    for (int i = 0; i < 1000; ++i) {
        out = step(&f->ctrl, (float)p.th, 0.0f);
        out_blind = step(&blind, (float)q.th, 0.0f);
        assert_true(out.tau_m_nm == 0.0f);
        fja_ctrl_note_applied(&f->ctrl, 5.0f);
        plant_tick(&p, 5.0, 0.0, 0.0);
        plant_tick(&q, 5.0, 0.0, 0.0);
    }
    assert_int_equal(out.mode, FJA_MODE_DISABLED);
    assert_true(fabs(fabs((double)out.dob_nm) - 1.5) < 0.02);       /* the load */
    assert_true(fabs(fabs((double)out_blind.dob_nm) - 3.5) < 0.02); /* drive minus load */

    /* Bounded to the torque limit; NaN and a latched fault mean nothing applied. */
    const float tau_max = f->cfg.gear_ratio * f->cfg.torque_constant_nm_a * f->cfg.current_max_a;
    fja_ctrl_note_applied(&f->ctrl, 1.0e6f);
    assert_true(fja_ctrl_applied_nm(&f->ctrl) == tau_max);
    fja_ctrl_note_applied(&f->ctrl, NAN);
    assert_true(fja_ctrl_applied_nm(&f->ctrl) == 0.0f);
    fja_ctrl_raise_fault(&f->ctrl, FJA_FAULT_BIT_EXTERNAL);
    fja_ctrl_note_applied(&f->ctrl, 2.0f);
    assert_true(fja_ctrl_applied_nm(&f->ctrl) == 0.0f);
    assert_int_equal(fja_ctrl_fault(&f->ctrl), FJA_FAULT_BIT_EXTERNAL);
    assert_int_equal(fja_ctrl_mode(&f->ctrl), FJA_MODE_DISABLED);
    fja_ctrl_note_applied(NULL, 1.0f); /* no effect, no crash */
    assert_int_equal(fja_ctrl_fault(NULL), 0);
    assert_int_equal(fja_ctrl_mode(NULL), FJA_MODE_DISABLED);
}

static void test_dob_rejects_constant_load_torque(void **state)
{
    fixture_t *f = *state;
    plant_t p;
    plant_init(&p, 1.5);
    set_torque(&f->ctrl, 5.0f);
    assert_int_equal(fja_ctrl_set_mode(&f->ctrl, FJA_MODE_TORQUE), FJA_OK);
    run_grounded(&f->ctrl, &p, 1000);
    const double tau_a = p.stiffness * p.th;
    assert_true(fabs(tau_a - 5.0) < 1e-4);
}

/* A drive that applies each command two ticks late, declared in the
 * configuration: the DOB compares the motor angle with the command that
 * really acted, so the loop settles at the desired torque with the load
 * rejected, and does not ring (last 200 ticks within 1e-3 N m).  With the
 * same delay undeclared the DOB's estimate feeds the command back through
 * the delay, and this loop rings: the test checks that too. */
static double delayed_loop_worst_dev(bool declared)
{
    fja_ctrl_cfg_t cfg;
    fja_ctrl_cfg_default(&cfg);
    cfg.design.delay_ticks = declared ? 2u : 0u;
    fja_ctrl_t c;
    assert_int_equal(fja_ctrl_init(&c, &cfg), FJA_OK);
    plant_t p;
    plant_init(&p, 1.5);
    set_torque(&c, 5.0f);
    assert_int_equal(fja_ctrl_set_mode(&c, FJA_MODE_TORQUE), FJA_OK);
    double line[2] = {0.0, 0.0}; /* commands in flight */
    double worst = 0.0;
    for (int i = 0; i < 3000; ++i) {
        const fja_ctrl_out_t out = step(&c, (float)p.th, 0.0f);
        const double applied = line[1];
        line[1] = line[0];
        line[0] = (double)out.tau_m_nm;
        plant_tick(&p, applied, 0.0, 0.0);
        if (i >= 2800) {
            worst = fmax(worst, fabs(p.stiffness * p.th - 5.0));
        }
    }
    return worst;
}

static void test_declared_delay_keeps_the_dob_on_the_applied_command(void **state)
{
    (void)state;
    assert_true(delayed_loop_worst_dev(true) < 1e-3);
    assert_true(delayed_loop_worst_dev(false) > 1e-2);
}

/* A current loop of time constant lag_s in the plant, declared_s in the
 * configuration.  Zero torque for 0.5 s (the DOB settles on the load), then
 * a 5 N m step.  Returns the largest |DOB estimate + load| over the step's
 * first 0.5 s (on the nominal plant with the lag declared, the estimate is
 * the load alone) and, in *ring, the largest torque error of the last 0.2 s. */
static double lagged_loop(double lag_s, float declared_s, double *ring)
{
    fja_ctrl_cfg_t cfg;
    fja_ctrl_cfg_default(&cfg);
    cfg.design.current_tau_s = declared_s;
    fja_ctrl_t c;
    assert_int_equal(fja_ctrl_init(&c, &cfg), FJA_OK);
    plant_t p;
    plant_init(&p, 1.5);
    p.lag_s = lag_s;
    assert_int_equal(fja_ctrl_set_mode(&c, FJA_MODE_ZERO_TORQUE), FJA_OK);
    double dob_dev = 0.0;
    *ring = 0.0;
    for (int i = 0; i < 2000; ++i) {
        if (i == 500) {
            set_torque(&c, 5.0f);
            assert_int_equal(fja_ctrl_set_mode(&c, FJA_MODE_TORQUE), FJA_OK);
        }
        const fja_ctrl_out_t out = step(&c, (float)p.th, 0.0f);
        plant_tick(&p, (double)out.tau_m_nm, 0.0, 0.0);
        if (i >= 500 && i < 1000) {
            dob_dev = fmax(dob_dev, fabs((double)out.dob_nm + p.load_nm));
        }
        if (i >= 1800) {
            *ring = fmax(*ring, fabs(p.stiffness * p.th - 5.0));
        }
    }
    return dob_dev;
}

/* The DOB compares the motor angle with the torque that acted through the
 * declared current lag: with the plant's lag declared, its estimate during
 * a torque step stays on the load (the model is exact up to float32 and the
 * test plant's RK4), where an undeclared lag of the same size shows up in
 * it as a disturbance, 50 times larger.  A 2 ms current loop, beyond the
 * undeclared design's margin (the design tool: 1.6 ms), rings undeclared
 * and settles declared. */
static void test_declared_current_lag_keeps_the_dob_on_the_torque_that_acted(void **state)
{
    (void)state;
    double ring_decl = 0.0, ring_undecl = 0.0;
    const double dev_decl = lagged_loop(1.0e-3, 1.0e-3f, &ring_decl);
    const double dev_undecl = lagged_loop(1.0e-3, 0.0f, &ring_undecl);
    print_message("1 ms lag: |dob + load| during the step %.3g declared, %.3g undeclared\n",
                  dev_decl, dev_undecl);
    assert_true(dev_decl < 2e-3);
    assert_true(dev_undecl > 50.0 * dev_decl);
    assert_true(ring_decl < 1e-3 && ring_undecl < 1e-3); /* both settle at 1 ms */
    (void)lagged_loop(2.0e-3, 2.0e-3f, &ring_decl);
    (void)lagged_loop(2.0e-3, 0.0f, &ring_undecl);
    print_message("2 ms lag: torque error of the last 0.2 s %.3g declared, %.3g undeclared\n",
                  ring_decl, ring_undecl);
    assert_true(ring_decl < 1e-3);
    assert_true(!(ring_undecl < 1e-2)); /* rings (or diverges: NaN counts) */
}

/* With no lag declared (current_tau_s = 0) the DOB is exactly
 * the one without the lag term, bit for bit: Q P_n^-1 theta_m less Q's
 * delayed output on the command of the tick before, rebuilt here from the
 * filter primitives of fja_filter.h.  With a lag declared the same rebuild
 * no longer matches, so the comparison can tell them apart. */
static int dob_mismatches(float declared_s)
{
    fja_ctrl_cfg_t cfg;
    fja_ctrl_cfg_default(&cfg);
    cfg.design.current_tau_s = declared_s;
    fja_ctrl_t c;
    assert_int_equal(fja_ctrl_init(&c, &cfg), FJA_OK);
    assert_int_equal(fja_ctrl_design(&c)->lag.on != 0u, declared_s > 0.0f);
    plant_t p;
    plant_init(&p, 1.5);
    p.lag_s = 0.2e-3;
    fja_zl_state_t meas, cmd;
    float u_prev = 0.0f;
    int mismatches = 0;
    assert_int_equal(fja_ctrl_set_mode(&c, FJA_MODE_TORQUE), FJA_OK);
    for (int i = 0; i < 600; ++i) {
        set_torque(&c, (i / 100) % 2 == 0 ? 3.0f : -2.0f);
        const float th_m = (float)p.th;
        const fja_ctrl_out_t out = step(&c, th_m, 0.0f);
        if (i == 0) {
            fja_zl_reset(&meas, th_m);
            fja_zl_reset(&cmd, 0.0f);
        }
        fja_zl_step2(&fja_ctrl_design(&c)->q, &meas, th_m, &cmd, u_prev);
        const float ref = fja_zl_out_inverse(&fja_ctrl_design(&c)->plant, &meas) -
                          fja_zl_out_delayed(&fja_ctrl_design(&c)->plant, &cmd);
        mismatches += (out.dob_nm != ref);
        u_prev = out.tau_m_nm;
        plant_tick(&p, (double)out.tau_m_nm, 0.0, 0.0);
    }
    return mismatches;
}

static void test_zero_current_tau_is_the_dob_without_the_lag_bit_for_bit(void **state)
{
    (void)state;
    assert_int_equal(dob_mismatches(0.0f), 0);
    assert_true(dob_mismatches(0.2e-3f) > 100);
}

static void test_without_dob_the_load_torque_remains_as_error(void **state)
{
    fixture_t *f = *state;
    plant_t p;
    plant_init(&p, 1.5);
    set_torque(&f->ctrl, 5.0f);
    assert_int_equal(fja_ctrl_set_structure(&f->ctrl, FJA_STRUCT_NO_DOB), FJA_OK);
    assert_int_equal(fja_ctrl_set_mode(&f->ctrl, FJA_MODE_TORQUE), FJA_OK);
    run_grounded(&f->ctrl, &p, 1000);
    /* PD alone leaves k d / (k + K_P) */
    const double kp = (double)fja_ctrl_design(&f->ctrl)->kp_nm_rad;
    const double expect = 5.0 - 1.5 * p.stiffness / (p.stiffness + kp);
    assert_true(fabs(p.stiffness * p.th - expect) < 1e-3);
}

static void test_zero_torque_follows_a_moving_joint_without_lag(void **state)
{
    fixture_t *f = *state;
    plant_t p;
    plant_init(&p, -1.0);
    const double omega = 1.5;
    p.om = omega;
    assert_int_equal(fja_ctrl_set_mode(&f->ctrl, FJA_MODE_ZERO_TORQUE), FJA_OK);
    double sum = 0.0;
    int n = 0;
    for (int i = 0; i < 3000; ++i) {
        const double th_h = omega * i * T_TICK;
        const fja_ctrl_out_t out = step(&f->ctrl, (float)p.th, (float)th_h);
        plant_tick(&p, (double)out.tau_m_nm, th_h, omega);
        if (i >= 2000) {
            sum += p.stiffness * (p.th - omega * (i + 1) * T_TICK);
            ++n;
        }
    }
    /* a plain low-pass reference would leave ~ k 2/w_R omega = 1.6 N m;
     * a ZOH half-tick lag k T/2 omega = 0.15 N m */
    assert_true(fabs(sum / n) < 1e-4);
}

/*
 * Zero torque on a joint at constant speed, one encoder's reading taken
 * age_us before the tick (a multiple of 0.1 ms up to 1 ms: the plant's own
 * angle at that substep boundary; the joint's from its constant speed),
 * with declared_us declared for it; motor_old says which encoder is old.
 * Returns the mean spring torque over the last second.
 */
static double aged_follow(bool motor_old, unsigned age_us, uint16_t declared_us)
{
    fja_ctrl_cfg_t cfg;
    fja_ctrl_cfg_default(&cfg);
    if (motor_old) {
        cfg.motor_age_us = declared_us;
    } else {
        cfg.joint_age_us = declared_us;
    }
    fja_ctrl_t c;
    assert_int_equal(fja_ctrl_init(&c, &cfg), FJA_OK);
    assert_int_equal(fja_ctrl_set_mode(&c, FJA_MODE_ZERO_TORQUE), FJA_OK);
    plant_t p;
    plant_init(&p, -1.0);
    const double omega = 1.5;
    const double age_s = (double)age_us * 1.0e-6;
    p.om = omega;
    double th_m_read = motor_old ? p.th - omega * age_s : p.th; /* in steady motion before */
    double sum = 0.0;
    int n = 0;
    for (int i = 0; i < 3000; ++i) {
        const double th_h = omega * i * T_TICK;
        const double th_h_read = motor_old ? th_h : th_h - omega * age_s;
        const fja_ctrl_out_t out = step(&c, (float)th_m_read, (float)th_h_read);
        plant_tick(&p, (double)out.tau_m_nm, th_h, omega);
        th_m_read = motor_old ? p.th_sub[10u - age_us / 100u] : p.th;
        if (i >= 2000) {
            sum += p.stiffness * (p.th - omega * (i + 1) * T_TICK);
            ++n;
        }
    }
    return sum / n;
}

/* An encoder read older than the other shows the speed as a spring torque,
 * k omega a (0.15 N m at 1.5 rad/s and 0.5 ms), which the controller then
 * holds; declared, the older angle is carried to the newer one's instant
 * and the joint is followed as with both read at the tick (the bound of
 * test_zero_torque_follows_a_moving_joint_without_lag). */
static void test_declared_sample_age_aligns_the_two_angles(void **state)
{
    (void)state;
    const double k_omega_a = 200.0 * 1.5 * 0.5e-3;
    assert_true(fabs(aged_follow(true, 0u, 0u)) < 1e-4);
    const double undeclared_m = aged_follow(true, 500u, 0u);
    assert_true(fabs(undeclared_m - k_omega_a) < 0.1 * k_omega_a);
    assert_true(fabs(aged_follow(true, 500u, 500u)) < 1e-4);
    assert_true(fabs(aged_follow(true, 1000u, 1000u)) < 1e-4);
    const double undeclared_h = aged_follow(false, 500u, 0u);
    assert_true(fabs(undeclared_h + k_omega_a) < 0.1 * k_omega_a);
    assert_true(fabs(aged_follow(false, 500u, 500u)) < 1e-4);
    /* declared wrong (half of it): half the error is left */
    const double half = aged_follow(true, 1000u, 500u);
    assert_true(fabs(half - k_omega_a) < 0.1 * k_omega_a);
}

/* Equal ages are one instant: the step is bit for bit that of zero ages. */
static void test_equal_sample_ages_change_nothing(void **state)
{
    (void)state;
    fja_ctrl_cfg_t a;
    fja_ctrl_cfg_default(&a);
    fja_ctrl_cfg_t b = a;
    b.motor_age_us = 700u;
    b.joint_age_us = 700u;
    fja_ctrl_t ca;
    fja_ctrl_t cb;
    assert_int_equal(fja_ctrl_init(&ca, &a), FJA_OK);
    assert_int_equal(fja_ctrl_init(&cb, &b), FJA_OK);
    assert_int_equal(fja_ctrl_set_mode(&ca, FJA_MODE_ZERO_TORQUE), FJA_OK);
    assert_int_equal(fja_ctrl_set_mode(&cb, FJA_MODE_ZERO_TORQUE), FJA_OK);
    for (int i = 0; i < 500; ++i) {
        const float th_h = 0.3f * sinf(0.02f * (float)i);
        const float th_m = th_h + 0.01f * cosf(0.05f * (float)i);
        const fja_ctrl_out_t oa = step(&ca, th_m, th_h);
        const fja_ctrl_out_t ob = step(&cb, th_m, th_h);
        assert_memory_equal(&oa, &ob, sizeof oa);
    }
}

/* The older angle's step is one tick's: after a bad reading the next good
 * one is not extrapolated along the gap, and from the tick after it is. */
static void test_alignment_restarts_after_a_bad_reading(void **state)
{
    (void)state;
    fja_ctrl_cfg_t cfg;
    fja_ctrl_cfg_default(&cfg);
    cfg.motor_age_us = 1000u; /* one period: the motor carried one more step */
    fja_ctrl_t c;
    assert_int_equal(fja_ctrl_init(&c, &cfg), FJA_OK);
    const float k = cfg.design.stiffness_nm_rad;
    fja_ctrl_out_t out = step(&c, 0.010f, 0.0f); /* first tick: no step yet */
    assert_float_equal(out.tau_a_nm, k * 0.010f, 1e-4f);
    out = step(&c, 0.011f, 0.0f); /* +1 mrad: carried to 12 mrad */
    assert_float_equal(out.tau_a_nm, k * 0.012f, 1e-4f);
    const fja_ctrl_in_t bad = {.theta_m_rad = 0.5f, .theta_h_rad = 0.0f, .sensors_ok = false};
    fja_ctrl_step(&c, &bad, &out);
    out = step(&c, 0.014f, 0.0f); /* after the gap: taken as read */
    assert_float_equal(out.tau_a_nm, k * 0.014f, 1e-4f);
    out = step(&c, 0.015f, 0.0f);
    assert_float_equal(out.tau_a_nm, k * 0.016f, 1e-4f);
}

/* Zero torque on a joint at constant speed read through a 14-bit encoder:
 * returns the AC RMS of the motor command over the last second, and the
 * mean spring torque there in *tau_mean. */
static double quantised_joint_cmd_rms(float ph_hz, float fuse_hz, uint8_t ph_taps, double *tau_mean)
{
    static fja_ctrl_cfg_t cfg;
    static fja_ctrl_t c;
    fja_ctrl_cfg_default(&cfg);
    cfg.design.ph_hz = ph_hz;
    cfg.joint_fuse_hz = fuse_hz;
    if (ph_taps != 0u) {
        cfg.design.ph_taps = ph_taps;
    }
    assert_int_equal(fja_ctrl_init(&c, &cfg), FJA_OK);
    assert_int_equal(fja_ctrl_set_mode(&c, FJA_MODE_ZERO_TORQUE), FJA_OK);
    plant_t p;
    plant_init(&p, 0.0);
    const double omega = 0.5;
    const double q = FJA_TWO_PI / 16384.0;
    p.om = omega;
    double sum = 0.0, sum2 = 0.0, tau = 0.0;
    int n = 0;
    for (int i = 0; i < 3000; ++i) {
        const double th_h = omega * i * T_TICK;
        const double reading = q * (floor(th_h / q) + 0.5);
        const fja_ctrl_out_t out = step(&c, (float)p.th, (float)reading);
        plant_tick(&p, (double)out.tau_m_nm, th_h, omega);
        if (i >= 2000) {
            sum += (double)out.tau_m_nm;
            sum2 += (double)out.tau_m_nm * (double)out.tau_m_nm;
            tau += p.stiffness * (p.th - omega * (i + 1) * T_TICK);
            ++n;
        }
    }
    *tau_mean = tau / n;
    const double mean = sum / n;
    return sqrt(sum2 / n - mean * mean);
}

/* One joint path against another on the quantised joint (both at ph_hz):
 * the second's command RMS must be below max_ratio times the first's, and
 * both must still follow the joint: the spring torque's mean stays at the
 * quantisation floor (a count is k q = 0.077 N m). */
static void assert_quieter(const char *what, float ph_hz, float fuse_a_hz, uint8_t taps_a,
                           float fuse_b_hz, uint8_t taps_b, double max_ratio)
{
    double tau_a, tau_b;
    const double a = quantised_joint_cmd_rms(ph_hz, fuse_a_hz, taps_a, &tau_a);
    const double b = quantised_joint_cmd_rms(ph_hz, fuse_b_hz, taps_b, &tau_b);
    print_message("%s cmd_rms %.3f -> %.3f N m; mean tau %.2e / %.2e N m\n", what, a, b, tau_a,
                  tau_b);
    assert_true(b < max_ratio * a);
    assert_true(fabs(tau_a) < 0.02);
    assert_true(fabs(tau_b) < 0.02);
}

static void test_quiet_joint_path_cuts_the_staircase_noise(void **state)
{
    (void)state;
    /* The motor encoder carries the fast part: the joint path's quieter
     * corner removes the staircase the joint encoder's steps leave. */
    assert_quieter("QUIET, fuse off -> 120 Hz:", 30.0f, 0.0f, 0u, 120.0f, 0u, 0.75);
}

static void test_joint_path_taps_cut_the_staircase_noise(void **state)
{
    (void)state;
    /* The lead spread over eight taps instead of six: smaller alternating
     * coefficients on the staircase. */
    assert_quieter("TAPS, 6 -> 8:", 50.0f, 0.0f, 6u, 0.0f, 8u, 0.9);
}

static void test_motor_command_is_clipped_to_the_current_limit(void **state)
{
    fixture_t *f = *state;
    plant_t p;
    plant_init(&p, 0.0);
    set_torque(&f->ctrl, 25.0f);
    f->cfg.blend_s = 0.0f; /* a step, so the feedforward asks for more than the limit */
    assert_int_equal(fja_ctrl_set_mode(&f->ctrl, FJA_MODE_TORQUE), FJA_OK); /* blend restarts */
    bool seen = false;
    const float lim = f->cfg.gear_ratio * f->cfg.torque_constant_nm_a * f->cfg.current_max_a;
    for (int i = 0; i < 50; ++i) {
        const fja_ctrl_out_t out = run_grounded(&f->ctrl, &p, 1);
        assert_true(fabsf(out.tau_m_nm) <= lim);
        assert_true(fabsf(out.current_a) <= f->cfg.current_max_a * (1.0f + 1e-6f));
        seen = seen || (out.status & FJA_STATUS_TORQUE_CLIPPED) != 0u;
    }
    assert_true(seen);
    fja_ctrl_cfg_default(&f->cfg);
}

static void test_desired_torque_is_clipped_with_a_flag(void **state)
{
    fixture_t *f = *state;
    set_torque(&f->ctrl, 1000.0f);
    assert_int_equal(fja_ctrl_set_mode(&f->ctrl, FJA_MODE_TORQUE), FJA_OK);
    fja_ctrl_out_t out = {0};
    for (int i = 0; i < 300; ++i) { /* a 30 N m blend lasts 254 ms (fja_ctrl.h) */
        out = step(&f->ctrl, 0.0f, 0.0f);
    }
    assert_true(out.status & FJA_STATUS_TAU_DES_CLIPPED);
    assert_float_equal(out.tau_des_nm, f->cfg.tau_des_max_nm, 1e-4f);
}

/* After refused set points: in TORQUE the first step reports the refusal
 * and the controller settles on the last good torque, without a fault. */
static void assert_refusal_reported_and_torque_kept(fja_ctrl_t *c, float tau_nm)
{
    assert_int_equal(fja_ctrl_set_mode(c, FJA_MODE_TORQUE), FJA_OK);
    fja_ctrl_out_t out = step(c, 0.0f, 0.0f);
    assert_true(out.status & FJA_STATUS_INPUT_REJECTED);
    for (int i = 0; i < 100; ++i) {
        out = step(c, 0.0f, 0.0f);
    }
    assert_float_equal(out.tau_des_nm, tau_nm, 1e-5f);
    assert_int_equal(out.fault, 0u);
}

static void test_non_finite_setpoint_is_rejected_and_last_good_kept(void **state)
{
    fixture_t *f = *state;
    set_torque(&f->ctrl, 3.0f);
    const fja_ctrl_setpoint_t bad = {.tau_des_nm = NAN};
    assert_int_equal(fja_ctrl_set_setpoint(&f->ctrl, &bad), FJA_ERR_NONFINITE);
    const fja_ctrl_setpoint_t bad2 = {.tau_des_nm = 1.0f, .imp_damping_nms = INFINITY};
    assert_int_equal(fja_ctrl_set_setpoint(&f->ctrl, &bad2), FJA_ERR_NONFINITE);
    assert_refusal_reported_and_torque_kept(&f->ctrl, 3.0f);
}

/* fja_ctrl_set_torque: the torque alone, the impedance set points kept;
 * a non-finite torque is refused with the last good one kept. */
static void test_set_torque_changes_the_torque_alone_and_refuses_non_finite(void **state)
{
    fixture_t *f = *state;
    const fja_ctrl_setpoint_t sp = {.tau_des_nm = 1.0f,
                                    .imp_setpoint_rad = 0.2f,
                                    .imp_stiffness_nm_rad = 5.0f,
                                    .imp_damping_nms = 0.1f,
                                    .imp_tau_offset_nm = 0.5f};
    assert_int_equal(fja_ctrl_set_setpoint(&f->ctrl, &sp), FJA_OK);
    assert_int_equal(fja_ctrl_set_torque(&f->ctrl, 2.5f), FJA_OK);
    assert_true(fja_ctrl_setpoint(&f->ctrl)->tau_des_nm == 2.5f &&
                fja_ctrl_setpoint(&f->ctrl)->imp_setpoint_rad == 0.2f);
    assert_true(fja_ctrl_setpoint(&f->ctrl)->imp_stiffness_nm_rad == 5.0f &&
                fja_ctrl_setpoint(&f->ctrl)->imp_damping_nms == 0.1f);
    assert_true(fja_ctrl_setpoint(&f->ctrl)->imp_tau_offset_nm == 0.5f);
    assert_int_equal(fja_ctrl_set_torque(&f->ctrl, NAN), FJA_ERR_NONFINITE);
    assert_int_equal(fja_ctrl_set_torque(&f->ctrl, -INFINITY), FJA_ERR_NONFINITE);
    assert_int_equal(fja_ctrl_set_torque(NULL, 1.0f), FJA_ERR_NULL);
    assert_true(fja_ctrl_setpoint(&f->ctrl)->tau_des_nm == 2.5f);
    assert_refusal_reported_and_torque_kept(&f->ctrl, 2.5f);
}

static void test_non_finite_angle_faults_and_keeps_state_finite(void **state)
{
    fixture_t *f = *state;
    plant_t p;
    plant_init(&p, 0.0);
    set_torque(&f->ctrl, 2.0f);
    assert_int_equal(fja_ctrl_set_mode(&f->ctrl, FJA_MODE_TORQUE), FJA_OK);
    run_grounded(&f->ctrl, &p, 200);
    fja_ctrl_out_t out = step(&f->ctrl, NAN, 0.0f);
    assert_true(out.fault & FJA_FAULT_BIT_SENSOR);
    assert_true(out.tau_m_nm == 0.0f);
    assert_int_equal(out.mode, FJA_MODE_DISABLED);
    /* the bad sample never entered a filter */
    assert_true(isfinite(fja_ctrl_dob_nm(&f->ctrl)));
    assert_true(fja_ctrl_filters_finite(&f->ctrl));
    assert_int_equal(fja_ctrl_set_mode(&f->ctrl, FJA_MODE_TORQUE), FJA_ERR_STATE);
    out = step(&f->ctrl, (float)p.th, 0.0f);
    assert_true(out.fault & FJA_FAULT_BIT_SENSOR); /* latched */
    assert_int_equal(fja_ctrl_clear_fault(&f->ctrl), FJA_OK);
    out = step(&f->ctrl, (float)p.th, 0.0f);
    assert_int_equal(out.fault, 0u);
    assert_int_equal(out.mode, FJA_MODE_DISABLED);
}

static void test_flagged_bad_encoder_faults(void **state)
{
    fixture_t *f = *state;
    const fja_ctrl_in_t in = {.theta_m_rad = 0.0f, .theta_h_rad = 0.0f, .sensors_ok = false};
    fja_ctrl_out_t out;
    fja_ctrl_step(&f->ctrl, &in, &out);
    assert_true(out.fault & FJA_FAULT_BIT_SENSOR);
    assert_true(out.current_a == 0.0f);
}

static void test_excess_deflection_latches_a_fault_and_drops_current(void **state)
{
    fixture_t *f = *state;
    assert_int_equal(fja_ctrl_set_mode(&f->ctrl, FJA_MODE_ZERO_TORQUE), FJA_OK);
    step(&f->ctrl, 0.0f, 0.0f);
    const float too_far = f->cfg.deflection_max_rad * 1.01f;
    fja_ctrl_out_t out = step(&f->ctrl, too_far, 0.0f);
    assert_true(out.fault & FJA_FAULT_BIT_DEFLECTION);
    assert_true(out.tau_m_nm == 0.0f);
    out = step(&f->ctrl, 0.0f, 0.0f);
    assert_true(out.fault & FJA_FAULT_BIT_DEFLECTION);
    assert_true(out.status & FJA_STATUS_FAULTED);
}

static void test_excess_velocity_latches_a_fault(void **state)
{
    fixture_t *f = *state;
    assert_int_equal(fja_ctrl_set_mode(&f->ctrl, FJA_MODE_ZERO_TORQUE), FJA_OK);
    step(&f->ctrl, 0.0f, 0.0f);
    const float jump = f->cfg.velocity_max_rad_s * 1.1f * (float)T_TICK;
    const fja_ctrl_out_t out = step(&f->ctrl, jump, jump);
    assert_true(out.fault & FJA_FAULT_BIT_VELOCITY);
    assert_true(out.tau_m_nm == 0.0f);
}

static void test_impedance_gains_are_bounded_for_passivity(void **state)
{
    fixture_t *f = *state;
    const fja_ctrl_setpoint_t sp = {.imp_setpoint_rad = 0.1f,
                                    .imp_stiffness_nm_rad = 10.0f * f->cfg.design.stiffness_nm_rad,
                                    .imp_damping_nms = 100.0f};
    assert_int_equal(fja_ctrl_set_setpoint(&f->ctrl, &sp), FJA_OK);
    assert_float_equal(fja_ctrl_setpoint(&f->ctrl)->imp_stiffness_nm_rad,
                       f->cfg.imp_stiffness_max_nm_rad, 0.0f);
    assert_float_equal(fja_ctrl_setpoint(&f->ctrl)->imp_damping_nms, f->cfg.imp_damping_max_nms,
                       0.0f);
    assert_int_equal(fja_ctrl_set_mode(&f->ctrl, FJA_MODE_IMPEDANCE), FJA_OK);
    fja_ctrl_out_t out = step(&f->ctrl, 0.0f, 0.0f);
    assert_true(out.status & FJA_STATUS_IMP_CLIPPED);
    for (int i = 0; i < 200; ++i) { /* past the blend (fja_ctrl.h) */
        out = step(&f->ctrl, 0.0f, 0.0f);
    }
    /* joint at rest at 0: a spring of K_max about 0.1 rad */
    assert_float_equal(out.tau_des_nm, 0.1f * f->cfg.imp_stiffness_max_nm_rad, 1e-3f);
    const fja_ctrl_setpoint_t neg = {.imp_stiffness_nm_rad = -1.0f};
    assert_int_equal(fja_ctrl_set_setpoint(&f->ctrl, &neg), FJA_ERR_RANGE);
}

static void test_mode_changes_are_bumpless(void **state)
{
    fixture_t *f = *state;
    plant_t p;
    plant_init(&p, 0.5);
    set_torque(&f->ctrl, 8.0f);
    run_grounded(&f->ctrl, &p, 100); /* disabled: the spring holds the load */
    /* every target below lies within 9 N m of every other and of the
     * starting spring torque, so no tick may move by more than 9 N m over
     * the blend time */
    const fja_mode_t seq[] = {FJA_MODE_TORQUE, FJA_MODE_ZERO_TORQUE, FJA_MODE_IMPEDANCE,
                              FJA_MODE_TORQUE};
    float prev = fja_ctrl_tau_des_used_nm(&f->ctrl);
    const float max_step = 9.0f / f->cfg.blend_s * (float)T_TICK * 1.01f;
    for (size_t m = 0; m < sizeof seq / sizeof seq[0]; ++m) {
        assert_int_equal(fja_ctrl_set_mode(&f->ctrl, seq[m]), FJA_OK);
        for (int i = 0; i < 200; ++i) {
            const fja_ctrl_out_t out = run_grounded(&f->ctrl, &p, 1);
            assert_true(fabsf(out.tau_des_nm - prev) <= max_step);
            prev = out.tau_des_nm;
        }
    }
}

/* A joint swinging through the 14-bit joint encoder's counts, the motor
 * about it through the motor encoder's, at tick i (both quantised). */
static void swinging_angles(int i, float *th_m, float *th_h)
{
    const double t = (double)i * T_TICK;
    const double joint_q = FJA_TWO_PI / 16384.0;
    const double motor_q = FJA_TWO_PI / 409600.0;
    const double h = 0.3 + 0.2 * sin(FJA_TWO_PI * 1.1 * t);
    const double defl = 0.002 + 0.004 * sin(FJA_TWO_PI * 3.0 * t);
    const double h_q = floor(h / joint_q) * joint_q;
    *th_h = (float)h_q;
    *th_m = (float)(h_q + floor(defl / motor_q) * motor_q);
}

/* An entry into an active mode after DISABLED ticks commands what the same
 * controller would had it held the blend's starting torque all along (the
 * twin: same angles, told the same applied command, in TORQUE mode from the
 * start): while DISABLED the torque path followed the measured spring
 * torque, counts and all, and without the entry's restart its nominal
 * inverse put tens of N m into the first commands. */
static void test_entry_after_disabled_ticks_commands_what_a_running_loop_does(void **state)
{
    fixture_t *f = *state;
    const int disabled_ticks = 300;
    const fja_structure_t structures[] = {FJA_STRUCT_FULL, FJA_STRUCT_NO_DOB, FJA_STRUCT_PD_ONLY};
    const fja_mode_t modes[] = {FJA_MODE_ZERO_TORQUE, FJA_MODE_TORQUE};
    for (size_t s = 0; s < 3u; ++s) {
        for (size_t m = 0; m < 2u; ++m) {
            fja_ctrl_t real;
            fja_ctrl_t twin;
            fja_ctrl_t probe; /* the starting torque: the spring's, on the last DISABLED tick */
            assert_int_equal(fja_ctrl_init(&real, &f->cfg), FJA_OK);
            assert_int_equal(fja_ctrl_init(&twin, &f->cfg), FJA_OK);
            assert_int_equal(fja_ctrl_init(&probe, &f->cfg), FJA_OK);
            float th_m;
            float th_h;
            for (int i = 0; i < disabled_ticks; ++i) {
                swinging_angles(i, &th_m, &th_h);
                (void)step(&probe, th_m, th_h);
            }
            const float tau0 = fja_ctrl_tau_des_used_nm(&probe);
            assert_int_equal(fja_ctrl_set_structure(&real, structures[s]), FJA_OK);
            assert_int_equal(fja_ctrl_set_structure(&twin, structures[s]), FJA_OK);
            assert_int_equal(fja_ctrl_set_mode(&twin, FJA_MODE_TORQUE), FJA_OK);
            set_torque(&real, 2.0f);
            float worst = 0.0f;
            for (int i = 0; i < disabled_ticks + 100; ++i) {
                if (i == disabled_ticks) {
                    assert_int_equal(fja_ctrl_set_mode(&real, modes[m]), FJA_OK);
                }
                swinging_angles(i, &th_m, &th_h);
                const fja_ctrl_out_t a = step(&real, th_m, th_h);
                assert_int_equal(
                    fja_ctrl_set_torque(&twin, i < disabled_ticks ? tau0 : a.tau_des_nm), FJA_OK);
                const fja_ctrl_out_t b = step(&twin, th_m, th_h);
                fja_ctrl_note_applied(&twin, a.tau_m_nm);
                if (i >= disabled_ticks) {
                    worst = fmaxf(worst, fabsf(a.tau_m_nm - b.tau_m_nm));
                }
                assert_int_equal(a.fault | b.fault, 0u);
            }
            printf("entry: structure %u mode %u: largest |u - u_twin| %.2e N m\n",
                   (unsigned)structures[s], (unsigned)modes[m], (double)worst);
            assert_true(worst <= 1.0e-3f);
        }
    }
}

/* A first tick without good angles, and a fja_ctrl_note_applied before any
 * good tick, leave the controller as a fresh one: its first good tick starts
 * every filter at that pose (fja_zl_restart_before_step relies on nothing
 * having been stepped) and the DOB at zero command, bit for bit as without
 * them. */
static void test_ticks_before_the_first_good_angles_leave_no_trace(void **state)
{
    fixture_t *f = *state;
    fja_ctrl_t fresh;
    assert_int_equal(fja_ctrl_init(&fresh, &f->cfg), FJA_OK);
    fja_ctrl_note_applied(&f->ctrl, 5.0f); /* nothing computed yet: ignored */
    const fja_ctrl_in_t bad = {.theta_m_rad = 0.3f, .theta_h_rad = 0.1f, .sensors_ok = false};
    fja_ctrl_out_t out;
    fja_ctrl_step(&f->ctrl, &bad, &out);
    assert_true(out.fault & FJA_FAULT_BIT_SENSOR);
    assert_true(out.status & FJA_STATUS_FAULTED);
    assert_true(out.tau_m_nm == 0.0f && out.current_a == 0.0f);
    assert_int_equal(out.mode, FJA_MODE_DISABLED);
    assert_int_equal(fja_ctrl_clear_fault(&f->ctrl), FJA_OK);
    fja_ctrl_note_applied(&f->ctrl, 5.0f); /* still no good tick: ignored */
    assert_int_equal(fja_ctrl_set_mode(&f->ctrl, FJA_MODE_ZERO_TORQUE), FJA_OK);
    assert_int_equal(fja_ctrl_set_mode(&fresh, FJA_MODE_ZERO_TORQUE), FJA_OK);
    for (int i = 0; i < 200; ++i) {
        const float th_h = 0.4f + 0.002f * (float)i;
        const float th_m = th_h + 0.01f * sinf(0.05f * (float)i);
        const fja_ctrl_out_t a = step(&f->ctrl, th_m, th_h);
        const fja_ctrl_out_t b = step(&fresh, th_m, th_h);
        assert_true(a.tau_m_nm == b.tau_m_nm);
        assert_true(a.dob_nm == b.dob_nm);
        assert_int_equal(a.fault, 0u);
    }
}

static void test_two_instances_do_not_share_state(void **state)
{
    fixture_t *f = *state;
    fja_ctrl_t a, b;
    assert_int_equal(fja_ctrl_init(&a, &f->cfg), FJA_OK);
    assert_int_equal(fja_ctrl_init(&b, &f->cfg), FJA_OK);
    fja_ctrl_t b_alone;
    assert_int_equal(fja_ctrl_init(&b_alone, &f->cfg), FJA_OK);
    set_torque(&a, 4.0f);
    assert_int_equal(fja_ctrl_set_mode(&a, FJA_MODE_TORQUE), FJA_OK);
    assert_int_equal(fja_ctrl_set_mode(&b, FJA_MODE_ZERO_TORQUE), FJA_OK);
    assert_int_equal(fja_ctrl_set_mode(&b_alone, FJA_MODE_ZERO_TORQUE), FJA_OK);
    for (int i = 0; i < 300; ++i) {
        const float th = 0.001f * (float)i;
        step(&a, 0.5f * th, th);
        const fja_ctrl_out_t ob = step(&b, th, 0.2f * th);
        const fja_ctrl_out_t oc = step(&b_alone, th, 0.2f * th);
        assert_true(ob.tau_m_nm == oc.tau_m_nm);
    }
    fja_ctrl_raise_fault(&a, FJA_FAULT_BIT_EXTERNAL);
    assert_int_equal(step(&b, 0.3f, 0.06f).fault, 0u);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup(test_init_rejects_bad_configuration, setup),
        cmocka_unit_test_setup(test_disabled_mode_commands_zero_current, setup),
        cmocka_unit_test(test_declared_delay_keeps_the_dob_on_the_applied_command),
        cmocka_unit_test(test_declared_current_lag_keeps_the_dob_on_the_torque_that_acted),
        cmocka_unit_test(test_zero_current_tau_is_the_dob_without_the_lag_bit_for_bit),
        cmocka_unit_test_setup(test_dob_rejects_constant_load_torque, setup),
        cmocka_unit_test_setup(test_without_dob_the_load_torque_remains_as_error, setup),
        cmocka_unit_test_setup(test_zero_torque_follows_a_moving_joint_without_lag, setup),
        cmocka_unit_test(test_declared_sample_age_aligns_the_two_angles),
        cmocka_unit_test(test_equal_sample_ages_change_nothing),
        cmocka_unit_test(test_alignment_restarts_after_a_bad_reading),
        cmocka_unit_test(test_quiet_joint_path_cuts_the_staircase_noise),
        cmocka_unit_test(test_joint_path_taps_cut_the_staircase_noise),
        cmocka_unit_test_setup(test_motor_command_is_clipped_to_the_current_limit, setup),
        cmocka_unit_test_setup(test_desired_torque_is_clipped_with_a_flag, setup),
        cmocka_unit_test_setup(test_non_finite_setpoint_is_rejected_and_last_good_kept, setup),
        cmocka_unit_test_setup(test_set_torque_changes_the_torque_alone_and_refuses_non_finite,
                               setup),
        cmocka_unit_test_setup(test_non_finite_angle_faults_and_keeps_state_finite, setup),
        cmocka_unit_test_setup(test_flagged_bad_encoder_faults, setup),
        cmocka_unit_test_setup(test_excess_deflection_latches_a_fault_and_drops_current, setup),
        cmocka_unit_test_setup(test_excess_velocity_latches_a_fault, setup),
        cmocka_unit_test_setup(test_impedance_gains_are_bounded_for_passivity, setup),
        cmocka_unit_test_setup(test_mode_changes_are_bumpless, setup),
        cmocka_unit_test_setup(test_entry_after_disabled_ticks_commands_what_a_running_loop_does,
                               setup),
        cmocka_unit_test_setup(test_two_instances_do_not_share_state, setup),
        cmocka_unit_test_setup(test_ticks_before_the_first_good_angles_leave_no_trace, setup),
        cmocka_unit_test_setup(test_note_applied_keeps_the_dob_on_the_real_plant_input, setup),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
