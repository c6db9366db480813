// SPDX-License-Identifier: Apache-2.0
/*
 * test_sim_plant.c - the plant model alone (host_sim/plant/sim_plant.h), against
 * closed-form solutions: free vibration of the motor on the spring, steady
 * state under a constant torque, energy of the lossless swinging joint,
 * stick and breakaway, encoder quantisation and wrap, the current lag and
 * limit, seeded noise, and the exact integrator against RK4 (the ideal
 * sources and the grounded joint, and the swinging joints).
 */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "fja_math.h"
#include "sim_plant.h"
#include "sim_protocols.h"

#define ASSERT_NEAR(a, b, tol)                                                           \
    do {                                                                                 \
        const double a_ = (a), b_ = (b), t_ = (tol);                                     \
        if (!(fabs(a_ - b_) <= t_)) {                                                    \
            fail_msg("%s = %.12g, expected %s = %.12g within %.3g", #a, a_, #b, b_, t_); \
        }                                                                                \
    } while (0)

/* Reference actuator with the losses and the load removed. */
static sim_plant_cfg_t lossless(sim_integrator_t integ)
{
    sim_plant_cfg_t c;
    sim_plant_cfg_default(&c);
    c.damping_nms_rad = 0.0;
    c.coulomb_nm = 0.0;
    c.load_torque_nm = 0.0;
    c.integrator = integ;
    return c;
}

static void init_ok(sim_plant_t *p, const sim_plant_cfg_t *c)
{
    assert_int_equal(sim_plant_init(p, c), FJA_OK);
}

/* Damped free vibration th(t) = th0 e^{-z wn t} (cos wd t + z / sqrt(1 - z^2) sin wd t). */
static void check_free_vibration(sim_integrator_t integ, double damping)
{
    sim_plant_cfg_t c = lossless(integ);
    c.damping_nms_rad = damping;
    sim_plant_t p;
    init_ok(&p, &c);
    const double th0 = 0.01;
    sim_plant_set_motor(&p, th0, 0.0);
    const double wn = sqrt(c.stiffness_nm_rad / c.inertia_kgm2);
    const double z = damping / (2.0 * sqrt(c.stiffness_nm_rad * c.inertia_kgm2));
    const double wd = wn * sqrt(1.0 - z * z);
    double max_err = 0.0;
    for (int n = 1; n <= 2000; ++n) {
        sim_plant_step(&p, 0.0);
        const double t = (double)n * c.tick_s;
        const double ref =
            th0 * exp(-z * wn * t) * (cos(wd * t) + z / sqrt(1.0 - z * z) * sin(wd * t));
        max_err = fmax(max_err, fabs(p.theta_m_rad - ref));
    }
    if (!(max_err < 1e-10)) {
        fail_msg("free vibration: max error %.3g rad (integrator %d, C_M %.3g)", max_err,
                 (int)integ, damping);
    }
}

static void test_plant_motor_on_spring_rings_at_sqrt_k_over_i(void **state)
{
    (void)state;
    check_free_vibration(SIM_INTEGRATOR_EXACT, 0.0);
    check_free_vibration(SIM_INTEGRATOR_RK4, 0.0);
}

static void test_plant_damped_vibration_matches_closed_form(void **state)
{
    (void)state;
    check_free_vibration(SIM_INTEGRATOR_EXACT, 0.1414);
    check_free_vibration(SIM_INTEGRATOR_RK4, 0.1414);
    check_free_vibration(SIM_INTEGRATOR_EXACT, 2.0);
}

static void test_plant_constant_torque_settles_at_static_deflection(void **state)
{
    (void)state;
    for (int integ = 0; integ < 2; ++integ) {
        sim_plant_cfg_t c = lossless((sim_integrator_t)integ);
        c.damping_nms_rad = 5.0; /* zeta about 0.5: settles in well under a second */
        c.load_torque_nm = -1.509;
        sim_plant_t p;
        init_ok(&p, &c);
        for (int n = 0; n < 3000; ++n) {
            sim_plant_step(&p, 1.0);
        }
        const double tau_m = c.gear_ratio * c.torque_constant_nm_a * 1.0;
        ASSERT_NEAR(sim_plant_spring_torque_nm(&p), tau_m - c.load_torque_nm, 1e-9);
        ASSERT_NEAR(p.current_a, 1.0, 1e-12);
    }
}

static void test_plant_lossless_swing_conserves_energy(void **state)
{
    (void)state;
    sim_plant_cfg_t c = lossless(SIM_INTEGRATOR_EXACT);
    c.human = (sim_human_t){.kind = SIM_HUMAN_SWING, .inertia_kgm2 = 0.376, .mgl_nm = 10.5};
    sim_plant_t p;
    init_ok(&p, &c);
    sim_plant_set_human(&p, 0.8, 0.0); /* large swing: sin(0.8) is far from 0.8 */
    const double e0 = sim_plant_energy_j(&p);
    double max_rel = 0.0;
    for (int n = 0; n < 5000; ++n) {
        sim_plant_step(&p, 0.0);
        max_rel = fmax(max_rel, fabs(sim_plant_energy_j(&p) - e0) / e0);
    }
    if (!(max_rel < 1e-9)) {
        fail_msg("energy drift %.3g relative", max_rel);
    }
    assert_true(fabs(p.theta_h_rad) < 0.81);
}

static void test_plant_sticks_while_net_torque_is_below_stiction(void **state)
{
    (void)state;
    sim_plant_cfg_t c;
    sim_plant_cfg_default(&c);
    c.load_torque_nm = -0.5; /* |d_0| < F_c: friction holds the motor */
    sim_plant_t p;
    init_ok(&p, &c);
    for (int n = 0; n < 1000; ++n) {
        sim_plant_step(&p, 0.0);
    }
    assert_true(p.stuck);
    assert_true(p.theta_m_rad == 0.0);
    assert_true(p.omega_m_rad_s == 0.0);
}

static void test_plant_breaks_away_and_stops_within_the_friction_band(void **state)
{
    (void)state;
    for (int integ = 0; integ < 2; ++integ) {
        sim_plant_cfg_t c;
        sim_plant_cfg_default(&c); /* d_0 = -1.509 exceeds F_c = 0.957 */
        c.integrator = (sim_integrator_t)integ;
        sim_plant_t p;
        init_ok(&p, &c);
        sim_plant_step(&p, 0.0);
        assert_false(p.stuck);
        assert_true(p.omega_m_rad_s > 0.0);
        for (int n = 0; n < 3000; ++n) {
            sim_plant_step(&p, 0.0);
        }
        /* Coulomb friction takes 4 F_c / k off the amplitude per cycle: it stops. */
        assert_true(p.stuck);
        assert_true(p.omega_m_rad_s == 0.0);
        const double net = -c.load_torque_nm - sim_plant_spring_torque_nm(&p);
        assert_true(fabs(net) <= c.coulomb_nm);
        assert_true(p.stick_events >= 1u);
    }
}

static void test_plant_sliding_at_constant_velocity_gives_the_no_control_row(void **state)
{
    (void)state;
    const double omegas[4] = {-2.0, -0.1, 0.1, 2.0};
    for (int integ = 0; integ < 2; ++integ) {
        for (int i = 0; i < 4; ++i) {
            sim_plant_cfg_t c;
            sim_plant_cfg_default(&c);
            c.integrator = (sim_integrator_t)integ;
            const double w = omegas[i];
            c.human = (sim_human_t){.kind = SIM_HUMAN_VELOCITY, .velocity_rad_s = w};
            sim_plant_t p;
            init_ok(&p, &c);
            const double tau_r =
                c.load_torque_nm + c.damping_nms_rad * w + c.coulomb_nm * (w > 0.0 ? 1.0 : -1.0);
            sim_plant_set_motor(&p, -tau_r / c.stiffness_nm_rad, w);
            for (int n = 0; n < 1000; ++n) {
                sim_plant_step(&p, 0.0);
                ASSERT_NEAR(-sim_plant_spring_torque_nm(&p), tau_r, 1e-9);
            }
        }
    }
}

static void test_encoders_truncate_and_wrap(void **state)
{
    (void)state;
    sim_plant_cfg_t c;
    sim_plant_cfg_default(&c);
    c.human.theta0_rad = -1e-9;
    sim_plant_t p;
    init_ok(&p, &c);
    uint32_t m = 0;
    uint32_t j = 0;
    sim_plant_set_motor(&p, -1e-9, 0.0);
    sim_plant_encoders(&p, &m, &j);
    assert_int_equal(m, 0xFFFFFFFFu); /* count -1 of the free-running counter */
    assert_int_equal(j, 16383u);      /* 14-bit absolute: -1 mod 16384 */
    sim_plant_set_motor(&p, 2.0 * FJA_PI * 5.7 / 409600.0, 0.0);
    sim_plant_encoders(&p, &m, &j);
    assert_int_equal(m, 5u);
    sim_plant_set_motor(&p, -2.0 * FJA_PI * 5.3 / 409600.0, 0.0);
    sim_plant_encoders(&p, &m, &j);
    assert_int_equal(m, (uint32_t)(0u - 6u));

    sim_plant_cfg_t g = c;
    g.human.theta0_rad = 2.0 * FJA_PI + 2.0 * FJA_PI * 100.7 / 16384.0; /* more than a turn */
    init_ok(&p, &g);
    sim_plant_encoders(&p, &m, &j);
    assert_int_equal(j, 100u);
    assert_int_equal(m, 409600u + 2517u); /* floor(100.7 * 25) */
}

static void test_joint_reading_error_is_centre_of_count_minus_angle(void **state)
{
    (void)state;
    const double cnt = 2.0 * FJA_PI / 16384.0;
    const struct {
        double counts; /* true angle in counts */
        double err;    /* expected error in counts */
    } cases[] = {{0.25, 0.25},   {0.75, -0.25}, {0.5, 0.0},
                 {-0.25, -0.25}, {-1.9, 0.4},   {16384.0 + 100.3, 0.2}};
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; ++i) {
        sim_plant_cfg_t c;
        sim_plant_cfg_default(&c);
        c.human.theta0_rad = cases[i].counts * cnt;
        sim_plant_t p;
        init_ok(&p, &c);
        const double e = sim_plant_joint_reading_error_rad(&p) / cnt;
        assert_true(fabs(e - cases[i].err) < 1e-6);
    }
}

/* The motor's: the centre of the motor count its encoder gives now minus the
 * motor angle, in the motor encoder's own counts; the joint's is apart. */
static void test_motor_reading_error_is_centre_of_count_minus_angle(void **state)
{
    (void)state;
    const double cnt = 2.0 * FJA_PI / 409600.0;
    const struct {
        double counts; /* true motor angle in motor counts */
        double err;    /* expected error in counts */
    } cases[] = {{0.25, 0.25},
                 {0.75, -0.25},
                 {0.5, 0.0},
                 {-0.25, -0.25},
                 {-1.9, 0.4},
                 {409600.0 * 3.0 + 100.3, 0.2},
                 {-409600.0 * 2.0 - 7.6, 0.1}};
    sim_plant_cfg_t c;
    sim_plant_cfg_default(&c);
    c.human.theta0_rad = 0.25 * 2.0 * FJA_PI / 16384.0; /* a quarter joint count */
    sim_plant_t p;
    init_ok(&p, &c);
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; ++i) {
        sim_plant_set_motor(&p, cases[i].counts * cnt, 0.0);
        const double e = sim_plant_motor_reading_error_rad(&p) / cnt;
        assert_true(fabs(e - cases[i].err) < 1e-6);
        /* the joint reading's error is its own: the joint did not move */
        ASSERT_NEAR(sim_plant_joint_reading_error_rad(&p) / (2.0 * FJA_PI / 16384.0), 0.25, 1e-6);
    }
    /* another resolution: the error stays within half of its count */
    c.motor_counts_per_rev = 26214400u;
    init_ok(&p, &c);
    const double fine = 2.0 * FJA_PI / 26214400.0;
    sim_plant_set_motor(&p, 12345.9 * fine, 0.0);
    ASSERT_NEAR(sim_plant_motor_reading_error_rad(&p) / fine, -0.4, 1e-6);
}

/* The periodic error moves the quantised reading by e(th_h) counts, and an
 * out-of-range or non-finite amplitude is refused. */
static void test_joint_encoder_error_shifts_the_reading_by_its_harmonics(void **state)
{
    (void)state;
    sim_plant_cfg_t c;
    sim_plant_cfg_default(&c);
    c.joint_err_counts[0] = 3.0;
    c.joint_err_phase_rad[0] = 0.5;
    c.joint_err_counts[7] = -0.3;
    c.joint_err_phase_rad[7] = 2.0;
    const double cnt = 2.0 * FJA_PI / 16384.0;
    const double angles_counts[] = {0.5, 1000.25, 5000.75, 12000.5, -300.5};
    for (size_t i = 0; i < sizeof angles_counts / sizeof angles_counts[0]; ++i) {
        const double th = angles_counts[i] * cnt;
        c.human.theta0_rad = th;
        sim_plant_t p;
        init_ok(&p, &c);
        uint32_t m;
        uint32_t j;
        sim_plant_encoders(&p, &m, &j);
        const double e = 3.0 * sin(th + 0.5) - 0.3 * sin(8.0 * th + 2.0);
        ASSERT_NEAR(sim_plant_joint_err_counts(&c, th), e, 1e-12);
        const double expect = fmod(floor(angles_counts[i] + e) + 16384.0, 16384.0);
        assert_int_equal(j, (uint32_t)expect);
    }
    double cc[SIM_PLANT_ENC_HARMONICS];
    double sc[SIM_PLANT_ENC_HARMONICS];
    sim_plant_joint_err_coeffs(&c, cc, sc);
    ASSERT_NEAR(cc[0], 3.0 * sin(0.5), 1e-15);
    ASSERT_NEAR(sc[0], 3.0 * cos(0.5), 1e-15);
    ASSERT_NEAR(cc[1], 0.0, 0.0);
    sim_plant_t p;
    c.joint_err_counts[3] = 50.5;
    assert_int_equal(sim_plant_init(&p, &c), FJA_ERR_RANGE);
    c.joint_err_counts[3] = NAN;
    assert_int_equal(sim_plant_init(&p, &c), FJA_ERR_RANGE);
}

static void test_current_follows_a_first_order_lag_and_is_clamped(void **state)
{
    (void)state;
    sim_plant_cfg_t c;
    sim_plant_cfg_default(&c);
    sim_plant_t p;
    init_ok(&p, &c);
    sim_plant_step(&p, 1.0);
    ASSERT_NEAR(p.current_a, 1.0 - exp(-c.tick_s / c.current_tau_s), 1e-12);
    sim_plant_step(&p, 100.0);
    ASSERT_NEAR(p.current_cmd_a, c.current_limit_a, 0.0);
    for (int n = 0; n < 20; ++n) {
        sim_plant_step(&p, -100.0);
    }
    ASSERT_NEAR(p.current_a, -c.current_limit_a, 1e-9);
    sim_plant_step(&p, NAN);
    ASSERT_NEAR(p.current_cmd_a, 0.0, 0.0);
}

static void test_noise_is_seeded_and_has_the_set_spread(void **state)
{
    (void)state;
    sim_plant_cfg_t c;
    sim_plant_cfg_default(&c);
    c.human.theta0_rad = 0.1;
    c.joint_noise_rad = 1e-3; /* about 2.6 joint counts */
    c.noise_seed = 42u;
    sim_plant_t a;
    sim_plant_t b;
    init_ok(&a, &c);
    init_ok(&b, &c);
    c.noise_seed = 43u;
    sim_plant_t d;
    init_ok(&d, &c);
    const double lsb = 2.0 * FJA_PI / 16384.0;
    double sum = 0.0;
    double sum_sq = 0.0;
    int differ = 0;
    const int n = 20000;
    for (int i = 0; i < n; ++i) {
        uint32_t ma, ja, mb, jb, md, jd;
        sim_plant_encoders(&a, &ma, &ja);
        sim_plant_encoders(&b, &mb, &jb);
        sim_plant_encoders(&d, &md, &jd);
        assert_int_equal(ja, jb);
        differ += (ja != jd);
        const double e = ((double)ja + 0.5) * lsb - 0.1;
        sum += e;
        sum_sq += e * e;
    }
    assert_true(differ > n / 2);
    const double mean = sum / n;
    const double sd = sqrt(sum_sq / n - mean * mean);
    /* quantisation adds lsb^2 / 12 to the variance */
    ASSERT_NEAR(sd, sqrt(1e-6 + lsb * lsb / 12.0), 0.05 * 1e-3);
    ASSERT_NEAR(mean, 0.0, 5e-5);
}

static void test_init_rejects_bad_parameters(void **state)
{
    (void)state;
    sim_plant_cfg_t good;
    sim_plant_cfg_default(&good);
    sim_plant_t p;
    assert_int_equal(sim_plant_init(NULL, &good), FJA_ERR_NULL);
    sim_plant_cfg_t c = good;
    c.inertia_kgm2 = -1.0;
    assert_int_equal(sim_plant_init(&p, &c), FJA_ERR_RANGE);
    c = good;
    c.substeps = 0u;
    assert_int_equal(sim_plant_init(&p, &c), FJA_ERR_RANGE);
    c = good;
    c.substeps = SIM_PLANT_MAX_SUBSTEPS + 1u;
    assert_int_equal(sim_plant_init(&p, &c), FJA_ERR_RANGE);
    c = good;
    c.stiffness_nm_rad = NAN;
    assert_int_equal(sim_plant_init(&p, &c), FJA_ERR_RANGE);
    c = good;
    c.stiction_ratio = 0.9;
    assert_int_equal(sim_plant_init(&p, &c), FJA_ERR_RANGE);
    c = good;
    c.human = (sim_human_t){.kind = SIM_HUMAN_SWING, .inertia_kgm2 = 0.0};
    assert_int_equal(sim_plant_init(&p, &c), FJA_ERR_RANGE);
    c = good;
    c.motor_age_s = 2.0 * c.tick_s + 1e-9; /* more than two ticks of history */
    assert_int_equal(sim_plant_init(&p, &c), FJA_ERR_RANGE);
    c = good;
    c.joint_age_s = -1e-6;
    assert_int_equal(sim_plant_init(&p, &c), FJA_ERR_RANGE);
    c.joint_age_s = 2.0 * c.tick_s;
    assert_int_equal(sim_plant_init(&p, &c), FJA_OK);
}

/* A motor reading in counts of a free-running counter, as a signed angle. */
static double motor_angle(uint32_t raw, uint32_t cpr)
{
    return (double)(int32_t)raw * (2.0 * FJA_PI / (double)cpr);
}

/* The sample age: a motor encoder latched 0.5 ms old reads the plant's angle
 * of 0.5 ms before, which a twin plant stepped in half ticks with the same
 * held command passes through; to a tenth of the reference motor count
 * (1.5e-6 rad; 1.8e-7 measured) under a 5 Hz current of 1 A and a joint at
 * 1 rad/s, where the present angle is up to 2.7e-3 rad away.  A joint latched old reads the
 * velocity source at that instant. */
static void test_sample_age_reads_the_angle_of_that_instant(void **state)
{
    (void)state;
    sim_plant_cfg_t c;
    sim_plant_cfg_default(&c);
    c.motor_counts_per_rev = 2147483648u; /* a fine counter: the angle to 3e-9 rad */
    c.human = (sim_human_t){.kind = SIM_HUMAN_VELOCITY, .velocity_rad_s = 1.0};
    sim_plant_cfg_t half = c;
    half.tick_s = 0.5e-3;
    half.substeps = 5u; /* the same 0.1 ms substep */
    c.motor_age_s = 0.5e-3;
    c.joint_age_s = 0.3e-3;
    sim_plant_t a;
    sim_plant_t b;
    init_ok(&a, &c);
    init_ok(&b, &half);
    double max_d = 0.0;
    double max_present = 0.0;
    double max_joint = 0.0;
    double th_mid = b.theta_m_rad;
    for (int n = 0; n < 400; ++n) {
        if (n > 2) { /* after the history's start */
            uint32_t m = 0u;
            uint32_t j = 0u;
            sim_plant_encoders(&a, &m, &j);
            max_d = fmax(max_d, fabs(motor_angle(m, c.motor_counts_per_rev) - th_mid));
            max_present = fmax(max_present, fabs(a.theta_m_rad - th_mid));
            const double th_j = (double)j * (2.0 * FJA_PI / (double)c.joint_counts_per_rev);
            const double src = sim_plant_source_theta_rad(&c.human, a.t_s - c.joint_age_s);
            max_joint = fmax(max_joint, fabs(th_j - (src - fmod(src, 2.0 * FJA_PI / 16384.0))));
        }
        const double i = sin(2.0 * FJA_PI * 5.0 * (double)n * c.tick_s);
        sim_plant_step(&a, i);
        sim_plant_step(&b, i);
        th_mid = b.theta_m_rad;
        sim_plant_step(&b, i);
    }
    if (!(max_d < 1.5e-6 && max_present > 2e-4 && max_joint < 1e-12)) {
        fail_msg("aged motor reading off by %.3g rad (the present angle: %.3g rad), the joint's "
                 "by %.3g rad",
                 max_d, max_present, max_joint);
    }
}

/* Run the same command through the exact integrator and fine RK4; largest
 * difference of the motor angle. */
static double exact_vs_rk4(const sim_human_t *h, double amp_a, double f_hz)
{
    sim_plant_cfg_t c;
    sim_plant_cfg_default(&c);
    c.human = *h;
    sim_plant_t e;
    sim_plant_t r;
    c.integrator = SIM_INTEGRATOR_EXACT;
    init_ok(&e, &c);
    /* RK4's error on the 0.2 ms current lag is ~1e-8 rad at 10 substeps;
     * at 40 it is below 1e-10, so the comparison tests the exact path. */
    c.integrator = SIM_INTEGRATOR_RK4;
    c.substeps = 40u;
    init_ok(&r, &c);
    double max_d = 0.0;
    for (int n = 0; n < 2000; ++n) {
        const double i = amp_a * sin(2.0 * FJA_PI * f_hz * (double)n * c.tick_s) + 0.1;
        sim_plant_step(&e, i);
        sim_plant_step(&r, i);
        max_d = fmax(max_d, fabs(e.theta_m_rad - r.theta_m_rad));
    }
    return max_d;
}

static void test_exact_integrator_matches_rk4(void **state)
{
    (void)state;
    const sim_human_t ground = {.kind = SIM_HUMAN_GROUNDED, .theta0_rad = 1e-4};
    const sim_human_t vel = {.kind = SIM_HUMAN_VELOCITY, .velocity_rad_s = 0.3};
    const sim_human_t pos = {.kind = SIM_HUMAN_POSITION, .amplitude_rad = 0.5, .freq_hz = 1.0};
    /* Small currents: the motor sticks and slips; large: it swings. */
    const double d1 = exact_vs_rk4(&ground, 0.3, 2.0);
    const double d2 = exact_vs_rk4(&ground, 3.0, 17.0);
    const double d3 = exact_vs_rk4(&vel, 1.0, 5.0);
    const double d4 = exact_vs_rk4(&pos, 1.0, 3.0);
    if (!(d1 < 1e-9 && d2 < 1e-9 && d3 < 1e-9 && d4 < 1e-9)) {
        fail_msg("exact vs RK4: %.3g %.3g %.3g %.3g rad", d1, d2, d3, d4);
    }
}

/* The P3 swinging joints, from the default parameter set (P3's cases 1..3,
 * without the constant muscle torque); set by load_joints. */
static sim_human_t ankle_f, knee_f, knee_m;

static int load_joints(void **state)
{
    (void)state;
    sim_params_t prm;
    sim_params_default(&prm);
    sim_case_t cases[SIM_P3_CASES];
    (void)sim_p3_cases(&prm, cases);
    sim_human_t *out[3] = {&ankle_f, &knee_f, &knee_m};
    for (size_t i = 0; i < 3; ++i) {
        if (cases[i + 1u].human.kind != SIM_HUMAN_SWING) {
            return -1;
        }
        *out[i] = cases[i + 1u].human;
        out[i]->torque_nm = 0.0;
    }
    return 0;
}

/*
 * The swinging joint through the exact integrator (substeps_e) and RK4 at
 * 64 substeps, the same current command: i = amp sin(2 pi f t) + bias, plus
 * (steps) a +-0.8 A step every 13th tick, like the controller's; largest
 * difference of the two angles over 5000 ticks.
 */
static double swing_vs_rk4(const sim_human_t *h, double amp_a, double f_hz, double bias_a,
                           bool steps, uint32_t substeps_e, uint64_t *stick_events)
{
    sim_plant_cfg_t c;
    sim_plant_cfg_default(&c);
    c.human = *h;
    static sim_plant_t e;
    static sim_plant_t r;
    c.substeps = substeps_e;
    init_ok(&e, &c);
    c.integrator = SIM_INTEGRATOR_RK4;
    c.substeps = 64u;
    init_ok(&r, &c);
    double max_d = 0.0;
    for (int n = 0; n < 5000; ++n) {
        double i = amp_a * sin(2.0 * FJA_PI * f_hz * (double)n * c.tick_s) + bias_a;
        if (steps && n % 13 == 0) {
            i += n % 26 == 0 ? -0.8 : 0.8;
        }
        sim_plant_step(&e, i);
        sim_plant_step(&r, i);
        max_d = fmax(
            max_d, fmax(fabs(e.theta_m_rad - r.theta_m_rad), fabs(e.theta_h_rad - r.theta_h_rad)));
    }
    *stick_events = e.stick_events;
    assert_int_equal(e.stick_events, r.stick_events);
    return max_d;
}

/*
 * The swinging joints with their default 10 substeps against RK4 at 64
 * (RK4 at 10 is ~1e-8 off: its 0.1 ms step resolves the 0.2 ms current lag
 * only so far), under torques of the size of P3's and a few times it, with
 * the motor reversing, sticking and breaking away.  Agreement ~1e-11 rad,
 * the RK4 reference's own error (RK4 at 32 vs 64 substeps differs as much).
 */
static void test_swing_exact_matches_fine_rk4(void **state)
{
    (void)state;
    struct {
        const sim_human_t *h;
        double amp, f, bias;
    } runs[] = {
        {&knee_f, 0.17, 5.0, 0.0},  /* 1 N m at 5 Hz, the bench's */
        {&knee_f, 1.0, 5.0, 0.1},   /* a few times that */
        {&knee_f, 3.0, 17.0, 0.1},  /* near the current limit, fast */
        {&knee_f, 3.0, 1.0, 0.0},   /* a large swing: th_h to 2.3 rad */
        {&knee_m, 1.0, 5.0, 0.1},   /* */
        {&ankle_f, 0.17, 5.0, 0.0}, /* the ankle tips over: th_h to 1.5 rad */
        {&ankle_f, 0.5, 2.0, -0.2}, /* */
        {&ankle_f, 0.3, 0.7, -0.25},
    };
    double worst = 0.0;
    uint64_t sticks = 0;
    for (size_t k = 0; k < sizeof runs / sizeof runs[0]; ++k) {
        uint64_t st = 0;
        const double d =
            swing_vs_rk4(runs[k].h, runs[k].amp, runs[k].f, runs[k].bias, false, 10u, &st);
        if (!(d < 1e-9)) {
            fail_msg("swing run %zu: exact (10 substeps) vs RK4 (64): %.3g rad", k, d);
        }
        worst = fmax(worst, d);
        sticks += st;
    }
    assert_true(sticks > 0u); /* the friction events were exercised */
    print_message("swing, exact (10 substeps) vs RK4 (64): largest difference %.2g rad\n", worst);
}

/*
 * Current steps like the controller's (reversals inside the tick, at a
 * current step): friction events are placed at the substep boundaries, so
 * the comparison is at the same 64 substeps for both (at 10 substeps the
 * events fall differently, by ~5e-9 rad, for every integrator alike).
 */
static void test_swing_exact_matches_rk4_under_current_steps(void **state)
{
    (void)state;
    const sim_human_t *hs[3] = {&knee_f, &knee_m, &ankle_f};
    double worst = 0.0;
    for (int k = 0; k < 3; ++k) {
        uint64_t st = 0;
        const double d = swing_vs_rk4(hs[k], 1.0, 5.0, 0.1, true, 64u, &st);
        if (!(d < 1e-9)) {
            fail_msg("swing %d with current steps: exact vs RK4 (64 substeps): %.3g rad", k, d);
        }
        assert_true(st > 0u);
        worst = fmax(worst, d);
    }
    print_message("swing with current steps, exact vs RK4 (64 substeps): largest %.2g rad\n",
                  worst);
}

/*
 * The exact path under other configurations: an ideal current loop (no
 * decaying current), an odd number of substeps (the Lobatto nodes between
 * the substep ends), a slow current loop, one substep per tick (without
 * friction: with it, one substep is a different model, its events at the
 * tick boundaries); against RK4 at 64 substeps.
 * And a joint so light for its gravity that the gravity fixed point would
 * not contract: the plant says so and integrates it with RK4.
 */
static void test_swing_exact_other_configurations(void **state)
{
    (void)state;
    const struct {
        double tau_s;
        uint32_t substeps;
        bool friction;
    } cfgs[] = {{0.0, 10u, true}, {0.2e-3, 3u, true}, {0.2e-3, 1u, false}, {1e-3, 7u, true}};
    for (size_t k = 0; k < sizeof cfgs / sizeof cfgs[0]; ++k) {
        sim_plant_cfg_t c;
        sim_plant_cfg_default(&c);
        c.human = knee_f;
        c.current_tau_s = cfgs[k].tau_s;
        c.substeps = cfgs[k].substeps;
        if (!cfgs[k].friction) {
            c.coulomb_nm = 0.0;
        }
        static sim_plant_t e;
        static sim_plant_t r;
        init_ok(&e, &c);
        assert_true(e.swing_exact);
        c.integrator = SIM_INTEGRATOR_RK4;
        c.substeps = 64u;
        init_ok(&r, &c);
        double max_d = 0.0;
        for (int n = 0; n < 3000; ++n) {
            const double i = 1.0 * sin(2.0 * FJA_PI * 5.0 * (double)n * c.tick_s) + 0.1;
            sim_plant_step(&e, i);
            sim_plant_step(&r, i);
            max_d = fmax(max_d, fmax(fabs(e.theta_m_rad - r.theta_m_rad),
                                     fabs(e.theta_h_rad - r.theta_h_rad)));
        }
        if (!(max_d < 1e-9)) {
            fail_msg("config %zu: exact vs RK4 (64): %.3g rad", k, max_d);
        }
        assert_true(e.stick_events > 0u || !cfgs[k].friction);
    }
    sim_plant_cfg_t c;
    sim_plant_cfg_default(&c);
    c.human = (sim_human_t){.kind = SIM_HUMAN_SWING, .inertia_kgm2 = 1e-6, .mgl_nm = 10.0};
    sim_plant_t p;
    init_ok(&p, &c);
    assert_false(p.swing_exact);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_plant_motor_on_spring_rings_at_sqrt_k_over_i),
        cmocka_unit_test(test_plant_damped_vibration_matches_closed_form),
        cmocka_unit_test(test_plant_constant_torque_settles_at_static_deflection),
        cmocka_unit_test(test_plant_lossless_swing_conserves_energy),
        cmocka_unit_test(test_plant_sticks_while_net_torque_is_below_stiction),
        cmocka_unit_test(test_plant_breaks_away_and_stops_within_the_friction_band),
        cmocka_unit_test(test_plant_sliding_at_constant_velocity_gives_the_no_control_row),
        cmocka_unit_test(test_encoders_truncate_and_wrap),
        cmocka_unit_test(test_joint_reading_error_is_centre_of_count_minus_angle),
        cmocka_unit_test(test_motor_reading_error_is_centre_of_count_minus_angle),
        cmocka_unit_test(test_joint_encoder_error_shifts_the_reading_by_its_harmonics),
        cmocka_unit_test(test_current_follows_a_first_order_lag_and_is_clamped),
        cmocka_unit_test(test_noise_is_seeded_and_has_the_set_spread),
        cmocka_unit_test(test_init_rejects_bad_parameters),
        cmocka_unit_test(test_exact_integrator_matches_rk4),
        cmocka_unit_test(test_swing_exact_matches_fine_rk4),
        cmocka_unit_test(test_swing_exact_matches_rk4_under_current_steps),
        cmocka_unit_test(test_swing_exact_other_configurations),
        cmocka_unit_test(test_sample_age_reads_the_angle_of_that_instant),
    };
    return cmocka_run_group_tests(tests, load_joints, NULL);
}
