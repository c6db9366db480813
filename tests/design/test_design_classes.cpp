// SPDX-License-Identifier: Apache-2.0
/*
 * test_design_classes.cpp - stage 2 of the per-class design search
 * (fja_design_classes.hpp): Q's corner and the LQ weight around stage 1's
 * point.
 *
 *   grid     class_stage2_grid holds stage 1's point first, with its
 *            figures, and every stated (q_hz, R) pair exactly once, the
 *            others not yet run;
 *   choice   on made-up figures, choose_class_stage2 never returns a point
 *            that misses a class target, was not run, or is short of the
 *            margins, returns the quietest of those that qualify, and so is
 *            no noisier than stage 1's point when that one qualifies; a
 *            grid where none qualifies gives -1;
 *   random   the same properties on 2000 random grids (a fixed LCG);
 *   run      one real stage 2 on the shared default: element 0 is not run
 *            again (its figures stay stage 1's), the others are, every
 *            point gets the tool's margins, and the shared default keeps
 *            them (one undeclared tick, 1.5 ms undeclared current loop).
 */
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <vector>

#include "fja_design_classes.hpp"

extern "C" {
#include "sim_params.h"
}

namespace
{
int failures = 0;

void expect(bool ok, const char *what)
{
    if (!ok) {
        std::fprintf(stderr, "FAIL: %s\n", what);
        ++failures;
    }
}

/* A point that meets every class's 14-bit targets and keeps the margins. */
fjad::ClassPoint good(double noise)
{
    fjad::ClassPoint p;
    p.ran = true;
    p.fault = false;
    p.p1_cmd_rms = noise;
    p.p4_cmd_rms = noise * 0.5;
    p.p1_clip = 0.0;
    p.p4_clip = 0.0;
    p.p4_ratio = 0.005;
    p.a1 = 1e-4;
    p.a2 = 1e-5;
    p.a3 = 1e-5;
    p.floor_a3 = 1e-5;
    p.a2_worst = 1e-4;
    p.a3_worst = 1e-4;
    p.floor_a3_worst = 1e-4;
    for (fjad::ClassCase &k : p.p3) {
        k = {0.2, 3.0, 0.3};
    }
    p.margins.ran = true;
    p.margins.stable = true;
    p.margins.delay_ticks = 1;
    p.margins.current_tau_s = 1.8e-3;
    return p;
}

bool qualifies(const fjad::ClassPoint &p, sim_joint_class_t c)
{
    return p.ran && p.meets(c) && p.margins.ok();
}

void test_grid()
{
    fjad::ClassPoint s1 = good(4.0);
    s1.ph_hz = 22.0;
    s1.ph_extra_poles = 2.0;
    const std::vector<fjad::ClassPoint> g = fjad::class_stage2_grid(s1, 40.0, 1e-7);
    const std::vector<double> &qs = fjad::class_stage2_q_hz();
    const std::vector<double> &rs = fjad::class_stage2_r_scale();
    expect(g.size() == qs.size() * rs.size(), "grid: one point per (q_hz, R) pair");
    expect(!g.empty() && g[0].q_hz == 40.0 && g[0].lq_r == 1e-7 && g[0].ran &&
               g[0].noise() == s1.noise(),
           "grid: element 0 is stage 1's point with its figures");
    for (double q : qs) {
        for (double r : rs) {
            int n = 0;
            for (const fjad::ClassPoint &p : g) {
                n += (p.q_hz == q && std::fabs(p.lq_r - 1e-7 * r) <= 1e-20) ? 1 : 0;
            }
            expect(n == 1, "grid: each pair exactly once");
        }
    }
    for (size_t i = 1; i < g.size(); ++i) {
        expect(!g[i].ran && g[i].ph_hz == 22.0 && g[i].ph_extra_poles == 2.0,
               "grid: the others keep stage 1's path and are not yet run");
    }
}

void test_choice()
{
    std::vector<fjad::ClassPoint> g;
    g.push_back(good(5.0)); /* 0: stage 1's point */
    fjad::ClassPoint p = good(3.0);
    p.p3[0].lag_deg = 11.0; /* 1: the ankle's lag target missed */
    g.push_back(p);
    p = good(2.0);
    p.margins.delay_ticks = 0; /* 2: no undeclared tick */
    g.push_back(p);
    p = good(2.5);
    p.margins.current_tau_s = 1.4e-3; /* 3: short of 1.5 ms */
    g.push_back(p);
    p = good(1.0);
    p.ran = false; /* 4: not run */
    g.push_back(p);
    p = good(0.5);
    p.p4_clip = 1e-3; /* 5: at the current limit */
    g.push_back(p);
    p = good(1.5);
    p.margins.stable = false; /* 6: unstable on a case */
    g.push_back(p);
    g.push_back(good(4.0)); /* 7: the quietest that qualifies */
    const int best = fjad::choose_class_stage2(g, SIM_CLASS_ANKLE);
    expect(best == 7, "choice: the quietest point that qualifies");
    expect(best >= 0 && g[(size_t)best].noise() <= g[0].noise(),
           "choice: no noisier than stage 1's");

    /* the knee also carries P4's ratio; point 1's lag is the ankle's case */
    g[7].p4_ratio = 0.02;
    expect(fjad::choose_class_stage2(g, SIM_CLASS_KNEE) == 1,
           "choice: the knee refuses a P4 ratio above 1 %, not the ankle's lag");
    expect(fjad::choose_class_stage2(g, SIM_CLASS_ANKLE) == 7,
           "choice: the ankle does not look at P4's ratio");

    g[0].margins.current_tau_s = 1.0e-3;
    g[7].p3[0].gain_db = 1.5;
    expect(fjad::choose_class_stage2(g, SIM_CLASS_ANKLE) == -1, "choice: none qualifies");
}

void test_random()
{
    uint32_t s = 12345u;
    auto u = [&s]() {
        s = s * 1664525u + 1013904223u;
        return (double)(s >> 8) / 16777216.0;
    };
    const sim_joint_class_t cls[3] = {SIM_CLASS_ANKLE, SIM_CLASS_KNEE, SIM_CLASS_HIP};
    for (int t = 0; t < 2000; ++t) {
        std::vector<fjad::ClassPoint> g;
        for (int i = 0; i < 20; ++i) {
            fjad::ClassPoint p = good(0.5 + 10.0 * u());
            p.ran = u() > 0.05;
            p.fault = u() < 0.05;
            p.p1_clip = u() < 0.1 ? 1e-3 : 0.0;
            p.p4_ratio = 0.02 * u();
            for (fjad::ClassCase &k : p.p3) {
                k = {1.2 * u() - 0.1, 12.0 * u(), 1.5 * u()};
            }
            p.margins.stable = u() > 0.1;
            p.margins.delay_ticks = u() < 0.2 ? 0 : 1;
            p.margins.current_tau_s = 1e-3 + 1e-3 * u();
            g.push_back(p);
        }
        const sim_joint_class_t c = cls[t % 3];
        const int best = fjad::choose_class_stage2(g, c);
        bool any = false;
        for (const fjad::ClassPoint &p : g) {
            any = any || qualifies(p, c);
        }
        expect(any == (best >= 0), "random: a choice exactly when a point qualifies");
        if (best < 0) {
            continue;
        }
        expect(qualifies(g[(size_t)best], c), "random: the choice meets every target");
        for (const fjad::ClassPoint &p : g) {
            if (qualifies(p, c) && p.noise() < g[(size_t)best].noise()) {
                expect(false, "random: a quieter point qualifies");
            }
        }
        if (qualifies(g[0], c)) {
            expect(g[(size_t)best].noise() <= g[0].noise(), "random: no noisier than stage 1");
        }
    }
}

void test_run()
{
    sim_params_t prm;
    sim_params_default(&prm);
    std::vector<fjad::ClassPoint> s1(1); /* the shared default's path */
    fjad::run_class_grid(&prm, s1, nullptr);
    expect(s1[0].ran, "run: stage 1's point ran");
    std::vector<fjad::ClassPoint> g = fjad::class_stage2_grid(s1[0], 40.0, 1e-7);
    g.resize(2u); /* stage 1's point and one other: seconds, not a minute */
    fjad::run_class_stage2(&prm, g, SIM_CLASS_KNEE, nullptr);
    expect(g[0].noise() == s1[0].noise() && g[0].p3[0].lag_deg == s1[0].p3[0].lag_deg,
           "run: stage 1's point keeps its figures");
    expect(g[1].ran && std::isfinite(g[1].noise()) && g[1].noise() != g[0].noise(),
           "run: the other point is run on its own design");
    expect(g[0].margins.ran && g[1].margins.ran, "run: every point has the margins");
    expect(g[0].margins.ok(), "run: the shared default keeps the margins");
    std::printf("run: stage 1 noise %.4f N m, margins %d ticks %.3f ms; (q %g, R %g) noise "
                "%.4f N m, margins %d ticks %.3f ms\n",
                g[0].noise(), g[0].margins.delay_ticks, g[0].margins.current_tau_s * 1e3, g[1].q_hz,
                g[1].lq_r, g[1].noise(), g[1].margins.delay_ticks,
                g[1].margins.current_tau_s * 1e3);
}

} // namespace

int main()
{
    test_grid();
    test_choice();
    test_random();
    test_run();
    if (failures != 0) {
        std::fprintf(stderr, "%d failure(s)\n", failures);
        return 1;
    }
    std::printf("ok\n");
    return 0;
}
