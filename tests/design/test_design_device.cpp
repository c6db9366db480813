// SPDX-License-Identifier: Apache-2.0
/*
 * test_design_device.cpp - the device's float32 design (firmware/control,
 * fja_design_solve on the configuration the simulator builds) against the
 * design tool's double design, and the tool's general Riccati solver:
 *   - K_P, K_D and the Riccati solution p11, p12, p22 within 1e-4 relative;
 *   - the ZOH model: Phi - I, Gamma, B(z) and the small A(z) terms e1, e2
 *     within 1e-4 relative;
 *   - the zero-lag filters P_R (torque path), P_R (joint path) and Q:
 *     frequency responses X(e^{jwT}) from 0 to 500 Hz (0.25 Hz steps)
 *     within 1e-3 absolute (complex difference); Q P_n^-1 = A G_Q / B(1)
 *     within 1e-3 relative (its magnitude grows like I_M w^2);
 *   - the Riccati solver: residual of the tool's solution (relative
 *     < 1e-12), the device's solution put into the same residual (float32
 *     level), and two textbook problems with known or checkable answers.
 * Several parameter sets: the defaults, order-3 filters with other corners,
 * and another actuator.  Every figure is printed.
 */
#include <cmath>
#include <cstdio>
#include <string>

#include "fja_design_analysis.hpp"
#include "fja_design_model.hpp"

extern "C" {
#include "fja_design.h"
#include "fja_filter.h"
#include "sim_params.h"
#include "fja_math.h"
}

namespace
{
int failures = 0;

void check(bool ok, const std::string &what)
{
    if (!ok) {
        std::printf("  FAIL: %s\n", what.c_str());
        ++failures;
    }
}

double rel(double dev, double ref)
{
    return std::fabs(dev - ref) / std::fabs(ref);
}

double f64(float x)
{
    return static_cast<double>(x);
}

/* Device X P_n^-1 in double from its float coefficients: A(z) G(z) / B(1). */
fjad::cd device_inverse(const fja_zoh2_t &m, const fja_zl_coef_t &c, double f_hz, double T)
{
    const fjad::cd zi = std::exp(fjad::cd(0.0, -FJA_TWO_PI * f_hz * T));
    const fjad::Poly A = {1.0, f64(m.e1) - 2.0, 1.0 + f64(m.e2)};
    fjad::Poly C;
    for (int j = 0; j < c.n_taps; ++j)
        C.push_back(f64(c.c[j]));
    fjad::Poly den;
    for (int j = 0; j <= c.n_poles; ++j)
        den.push_back(f64(c.den[j]));
    return fjad::poly_eval(fjad::poly_mul(A, C), zi) / (fjad::poly_eval(den, zi) * f64(m.b_sum));
}

void compare(const char *label, const fja_design_cfg_t &cfg)
{
    std::printf("[%s]\n", label);
    fja_design_t dev;
    const int rc = fja_design_solve(&cfg, &dev);
    check(rc == 0, "device design solves");
    if (rc != 0)
        return;
    const fjad::Design d = fjad::design_solve(fjad::design_cfg_from(cfg));
    const double T = d.cfg.period_s;

    const double ekp = rel(f64(dev.kp_nm_rad), d.kp), ekd = rel(f64(dev.kd_nms_rad), d.kd);
    const double ep11 = rel(f64(dev.riccati_p[0]), d.lq.P(0, 0));
    const double ep12 = rel(f64(dev.riccati_p[1]), d.lq.P(0, 1));
    const double ep22 = rel(f64(dev.riccati_p[2]), d.lq.P(1, 1));
    std::printf("  K_P %.9g (rel err %.2e), K_D %.9g (rel err %.2e); P rel err %.2e %.2e %.2e\n",
                d.kp, ekp, d.kd, ekd, ep11, ep12, ep22);
    check(ekp <= 1e-4 && ekd <= 1e-4, "gains within 1e-4 relative");
    check(ep11 <= 1e-4 && ep12 <= 1e-4 && ep22 <= 1e-4, "Riccati solution within 1e-4 relative");
    std::printf("  Riccati residual (rel) %.2e after %d Newton-Kleinman steps\n", d.lq.residual_rel,
                d.lq.newton_steps);
    check(d.lq.residual_rel < 1e-12, "tool Riccati residual < 1e-12");
    {
        Eigen::MatrixXd P(2, 2), A(2, 2), B(2, 1), Q(2, 2), R(1, 1);
        P << f64(dev.riccati_p[0]), f64(dev.riccati_p[1]), f64(dev.riccati_p[1]),
            f64(dev.riccati_p[2]);
        A = d.A;
        B = d.Bm.col(0);
        Q << 0, 0, 0, 1;
        R << d.cfg.lq_r;
        const double res = fjad::care_residual(A, B, Q, R, P);
        const double scale = fjad::care_residual(A, B, Q, R, Eigen::MatrixXd::Zero(2, 2)) +
                             (A.transpose() * d.lq.P).norm() * 2.0 +
                             (d.lq.P * B * B.transpose() * d.lq.P / d.cfg.lq_r).norm();
        std::printf("  device P in the residual: %.2e (rel %.2e)\n", res, res / scale);
        check(res / scale < 1e-4, "device Riccati solution satisfies (11) to float32 level");
    }

    float pm[4], g[2];
    fja_zoh2_phi_gamma(cfg.inertia_kgm2, cfg.damping_nms_rad, cfg.stiffness_nm_rad, cfg.period_s,
                       pm, g);
    double ez = 0.0;
    const double phi_m[4] = {d.plant.phi(0, 0) - 1.0, d.plant.phi(0, 1), d.plant.phi(1, 0),
                             d.plant.phi(1, 1) - 1.0};
    for (int i = 0; i < 4; ++i)
        ez = std::fmax(ez, rel(f64(pm[i]), phi_m[i]));
    ez = std::fmax(ez, rel(f64(g[0]), d.plant.gamma(0)));
    ez = std::fmax(ez, rel(f64(g[1]), d.plant.gamma(1)));
    const double eb =
        std::fmax(std::fmax(rel(f64(dev.plant.b1), d.plant.b1), rel(f64(dev.plant.b2), d.plant.b2)),
                  rel(f64(dev.plant.b_sum), d.plant.b_sum));
    const double ee =
        std::fmax(rel(f64(dev.plant.e1), d.plant.e1), rel(f64(dev.plant.e2), d.plant.e2));
    std::printf("  ZOH: Phi - I, Gamma rel err %.2e; B(z) %.2e; e1, e2 %.2e\n", ez, eb, ee);
    check(ez <= 1e-4 && eb <= 1e-4 && ee <= 1e-4, "ZOH model within 1e-4 relative");

    const struct {
        const char *name;
        const fja_zl_coef_t *dc;
        const fjad::ZlFilter *tf;
    } fl[] = {{"pr", &dev.pr, &d.pr}, {"ph", &dev.ph, &d.ph}, {"q", &dev.q, &d.q}};
    for (const auto &e : fl) {
        double emax = 0.0, fmax_at = 0.0, einv = 0.0, ec = 0.0;
        for (int i = 0; i <= 2000; ++i) {
            const double f = 0.25 * i;
            float re = 0.0f, im = 0.0f;
            fja_zl_response(&dev.plant, e.dc, static_cast<float>(f), cfg.period_s, &re, &im);
            const fjad::cd x = fjad::zl_response(d.plant, *e.tf, f, T);
            const double err = std::abs(fjad::cd(f64(re), f64(im)) - x);
            if (err > emax) {
                emax = err;
                fmax_at = f;
            }
            const fjad::cd xi = fjad::zl_inverse_response(d.plant, *e.tf, f, T);
            einv = std::fmax(einv,
                             std::abs(device_inverse(dev.plant, *e.dc, f, T) - xi) / std::abs(xi));
        }
        check(static_cast<size_t>(e.dc->n_taps) == e.tf->c.size(),
              std::string(e.name) + " numerator has the tool's number of taps");
        for (size_t j = 0; j < e.tf->c.size(); ++j)
            ec = std::fmax(ec, std::fabs(f64(e.dc->c[j]) - e.tf->c[j]));
        std::printf("  %-2s: |X_dev - X_tool| max %.2e (at %.2f Hz); X P_n^-1 rel err max %.2e; "
                    "|c_dev - c_tool| max %.2e\n",
                    e.name, emax, fmax_at, einv, ec);
        check(emax <= 1e-3, std::string(e.name) + " response within 1e-3, 0..500 Hz");
        check(einv <= 1e-3, std::string(e.name) + " X P_n^-1 within 1e-3 relative, 0..500 Hz");
    }

    /* The declared current lag: the device's closed form (a, nu1, nu2)
     * rebuilds the numerator of the exact ZOH model of P_n / (tau s + 1),
     * (1 - a z^-1) B/B(1) - (1 - z^-1)(nu1 z^-1 + nu2 z^-2), which the tool
     * finds from the 3-state model's impulse response. */
    check((dev.lag.on != 0u) == !d.lag_b3.empty(), "lag declared on both sides or neither");
    if (dev.lag.on != 0u && !d.lag_b3.empty()) {
        const double a = f64(dev.lag.a), n1 = f64(dev.lag.nu1), n2 = f64(dev.lag.nu2);
        const double b1 = f64(dev.plant.beta1), b2 = f64(dev.plant.beta2);
        const double b3[4] = {0.0, b1 - n1, b2 - a * b1 + n1 - n2, -a * b2 + n2};
        /* the scale is that of the coefficients the device stores and sums
         * (B3 is their difference: at long lags b1 - nu1 cancels 30 times) */
        const double scale = std::fmax(std::fmax(std::fabs(b1), std::fabs(b2)),
                                       std::fmax(std::fabs(n1), std::fabs(n2)));
        double eb3 = 0.0;
        for (int j = 0; j < 4; ++j) {
            eb3 = std::fmax(eb3, std::fabs(b3[j] - d.lag_b3[static_cast<size_t>(j)]));
        }
        const double ea = std::fabs(a - d.lag_a) / std::fmax(d.lag_a, 1e-30);
        /* at low frequency the lag is a delay of about tau */
        const double tau_eq = T * (n1 + n2) / (1.0 - a);
        std::printf("  lag tau %.3g s: a %.9g (rel err %.2e); B3/B(1) %.6g %.6g %.6g, "
                    "max err %.2e of %.3g; DC delay %.4g s\n",
                    d.cfg.current_tau_s, d.lag_a, ea, d.lag_b3[1], d.lag_b3[2], d.lag_b3[3], eb3,
                    scale, tau_eq);
        check(ea <= 1e-5 || std::fabs(a - d.lag_a) < 1e-30, "lag pole within 1e-5 relative");
        check(eb3 <= 1e-5 * scale, "lag numerator within 1e-5 of the largest stored coefficient");
        check(std::fabs(tau_eq - d.cfg.current_tau_s) <= 1e-3 * d.cfg.current_tau_s,
              "the lag is a delay of tau at DC (within 0.1 %)");
    }
}

/* The loop assembly and (17) against transfer-function algebra:
 *  - grounded: Z_tau of the state-space loop equals the closed form of the
 *    device's structure, k P (P_n^-1 + C) X_R / k_n / (1 - Q + Q P/P_n + P C)
 *    (u (1 - Q) = tau_ff + C (theta_ref - theta_m) - Q P_n^-1 theta_m), with
 *    no current-loop lag declared (the declared lag's numerator is checked
 *    above);
 *  - the discrete Delta_closed agrees with the continuous (15) at low
 *    frequency (0.2 .. 2 Hz, within 1 %) for each swinging case. */
void loop_algebra()
{
    std::printf("[loop assembly and Delta_closed]\n");
    sim_params_t prm;
    sim_params_default(&prm);
    prm.ctrl_current_tau_s = 0.0;
    const fjad::Setup su = fjad::setup_from_params(prm);
    const fjad::Design d = fjad::design_solve(fjad::design_cfg_from(su.dev_cfg));
    const double T = d.cfg.period_s;
    const fjad::Loop l = fjad::build_loop(d, su.plants[0], su.cases[0], fjad::Structure::Full);
    double emax = 0.0;
    for (int i = 0; i <= 100; ++i) {
        const double f = 0.1 * std::pow(4990.0, i / 100.0);
        const fjad::cd zi = std::exp(fjad::cd(0.0, -FJA_TWO_PI * f * T));
        const fjad::cd P = fjad::plant_response(su.plants[0], su.cases[0], f, T);
        const fjad::cd Pn = fjad::nominal_response(d, f);
        const fjad::cd C = fjad::poly_eval(d.pd(), zi);
        const fjad::cd Q = fjad::zl_response(d.plant, d.q, f, T);
        const fjad::cd XR = fjad::zl_response(d.plant, d.pr, f, T);
        const fjad::cd z = su.plants[0].stiffness * P * (1.0 / Pn + C) * XR / d.cfg.stiffness /
                           (1.0 - Q + Q * P / Pn + P * C);
        emax = std::fmax(emax, std::abs(z - fjad::loop_z_tau(l, f)) / std::abs(z));
    }
    std::printf("  grounded Z_tau, state space vs closed form: max rel diff %.2e (0.1 .. 499 Hz)\n",
                emax);
    check(emax < 1e-9, "state-space loop equals the closed form");
    for (size_t c = 1; c < su.cases.size(); ++c) {
        const fjad::Human &h = su.cases[c];
        fjad::TruePlant tp = su.plants[c];
        tp.current_tau_s = 0.0;
        double e = 0.0;
        for (double f = 0.2; f <= 2.0001; f += 0.1) {
            const fjad::cd s(0.0, FJA_TWO_PI * f);
            const fjad::cd n = h.inertia * s * s + h.damping * s + h.mgl;
            const fjad::cd al = n / (n + tp.stiffness);
            const fjad::cd dc =
                (1.0 - al) * tp.stiffness /
                (tp.inertia * s * s + tp.damping * s + al * tp.stiffness + d.kp + d.kd * s);
            e = std::fmax(e, std::abs(fjad::delta_closed(d, tp, h, f) - dc) / std::abs(dc));
        }
        std::printf(
            "  %-8s discrete Delta_closed vs continuous (15), 0.2 .. 2 Hz: max rel diff %.2e\n",
            h.name.c_str(), e);
        check(e < 0.01, h.name + ": Delta_closed agrees with (15) at low frequency");
    }
}

void riccati_textbook()
{
    std::printf("[Riccati solver, textbook problems]\n");
    /* double integrator, Q = I, R = 1: P = [sqrt3 1; 1 sqrt3] */
    Eigen::MatrixXd A(2, 2), B(2, 1), Q = Eigen::MatrixXd::Identity(2, 2), R(1, 1);
    A << 0, 1, 0, 0;
    B << 0, 1;
    R << 1;
    const fjad::CareResult r = fjad::care_solve(A, B, Q, R);
    Eigen::MatrixXd P(2, 2);
    P << std::sqrt(3.0), 1, 1, std::sqrt(3.0);
    const double e = (r.P - P).norm() / P.norm();
    std::printf("  double integrator: |P - P_exact|/|P| = %.2e, residual %.2e\n", e,
                r.residual_abs);
    check(e < 1e-12, "double integrator solution");
    /* an unstable 4-state, 2-input plant: residual, symmetry, stabilising */
    Eigen::MatrixXd A4(4, 4), B4(4, 2), Q4 = Eigen::MatrixXd::Identity(4, 4), R4(2, 2);
    A4 << 0.5, 1, 0, -0.2, -1, 0.3, 2, 0, 0, 0.1, -0.4, 1, 1.5, 0, 0, 0.2;
    B4 << 1, 0, 0, 0.5, 0.2, 1, 0, 0.3;
    R4 << 2, 0.1, 0.1, 0.5;
    const fjad::CareResult r4 = fjad::care_solve(A4, B4, Q4, R4);
    double maxre = -1e300;
    for (Eigen::Index i = 0; i < 4; ++i)
        maxre = std::fmax(maxre, r4.closed_loop_eigs(i).real());
    const double asym = (r4.P - r4.P.transpose()).norm();
    const double mineig =
        Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(r4.P).eigenvalues().minCoeff();
    std::printf("  4-state unstable plant: residual (rel) %.2e, asymmetry %.1e, min eig(P) %.3g, "
                "max Re eig(A - BK) %.3g\n",
                r4.residual_rel, asym, mineig, maxre);
    check(r4.residual_rel < 1e-12 && asym == 0.0 && mineig > 0.0 && maxre < 0.0,
          "4-state problem: residual, P = P' > 0, stabilising");
}
} // namespace

int main()
{
    sim_params_t prm;
    sim_params_default(&prm);
    const fjad::Setup su = fjad::setup_from_params(prm);
    compare("defaults (sim_loop_app_cfg)", su.dev_cfg);

    fja_design_cfg_t c3 = su.dev_cfg;
    c3.pr_order = 3u;
    c3.pr_hz = 50.0f;
    c3.pr_zeta = 1.5f;
    c3.pr_extra_poles = 1u;
    c3.pr_extra_hz = 250.0f;
    c3.ph_order = 3u;
    c3.q_order = 3u;
    c3.q_hz = 30.0f;
    c3.q_zeta = 2.0f;
    c3.q_extra_poles = 1u;
    c3.lq_r = 1.0e-6f;
    compare("order-3 filters, other corners, R = 1e-6", c3);

    fja_design_cfg_t cl = su.dev_cfg;
    cl.pr_taps = 5u;
    cl.ph_order = 3u;
    cl.ph_taps = 8u;
    cl.q_order = 3u;
    cl.q_taps = 6u;
    compare("longer numerators (minimum-norm taps)", cl);

    fja_design_cfg_t ca = su.dev_cfg;
    ca.inertia_kgm2 = 0.05f;
    ca.damping_nms_rad = 0.3f;
    ca.stiffness_nm_rad = 120.0f;
    ca.lq_r = 3.0e-8f;
    ca.q_hz = 25.0f;
    compare("another actuator: I 0.05, C 0.3, k 120, R 3e-8", ca);

    /* declared current-loop lags: the reference actuator's 0.2 ms, P5's
     * 1 and 2 ms, the shortest and longest allowed, and another actuator */
    for (const float tau : {2.0e-4f, 1.0e-3f, 2.0e-3f, 1.0e-5f, FJA_DESIGN_MAX_CURRENT_TAU_S}) {
        fja_design_cfg_t cd = su.dev_cfg;
        cd.current_tau_s = tau;
        compare(("declared current lag " + std::to_string(tau) + " s").c_str(), cd);
    }
    ca.current_tau_s = 1.0e-3f;
    compare("another actuator with a declared 1 ms current lag", ca);

    loop_algebra();
    riccati_textbook();
    std::printf("%s\n", failures == 0 ? "all checks passed" : "FAILED");
    return failures == 0 ? 0 : 1;
}
