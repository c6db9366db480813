// SPDX-License-Identifier: Apache-2.0
/*
 * fja_design_classes.cpp - a design per joint class (fja_design_classes.hpp).
 *
 * Each point of the grid is the shared default design (class_designs = 0)
 * with the point's joint-angle path; the simulator's own protocol code
 * (fja_sim_core) runs P1's full row, P4 and the four swinging cases of P3
 * on it, so that the figures are those fja_sim prints for that design.
 */
#include "fja_design_classes.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <iterator>
#include <string>
#include <vector>

#include "fja_design_analysis.hpp"
#include "fja_design_model.hpp"

extern "C" {
#include "fja_defaults.h"
#include "fja_err.h"
#include "sim_params.h"
#include "sim_protocols.h"
}

namespace fjad
{
namespace
{

/* The stated grids (README.md, "A design per joint class"). */
const double k_orders[] = {2.0, 3.0};
const double k_taps[] = {7.0, 8.0};
const double k_hz[] = {10.0, 15.0, 18.0, 20.0, 22.0, 25.0, 30.0, 40.0, 54.0, 62.0, 70.0, 80.0};
const double k_extra_poles[] = {1.0, 2.0};
const double k_extra_hz[] = {45.0, 60.0, 80.0, 150.0};
/* A fine joint encoder: its steps are 32 times smaller than the 14-bit one's,
 * so the low corners that hid those steps are left out (they only add lag
 * and a2) and two higher ones come in; the shared default (54 Hz, one pole
 * at 150 Hz) is a point of it. */
const double k_fine_hz[] = {20.0, 30.0, 40.0, 54.0, 70.0, 80.0, 100.0, 120.0};
const double k_fine_extra_hz[] = {60.0, 80.0, 150.0};
/* Stage 2 (README.md): Q's corner around the shared 40 Hz (below 25 Hz the
 * DOB's estimate lags the friction it cancels; the design refuses corners
 * above a third of Nyquist, 167 Hz, and above 50 Hz Q passes more of the
 * motor encoder's steps), and R over a factor of 16 around the shared
 * 1e-7 (the PD loop's corner moves as R^-1/4: about 17 to 34 Hz). */
const std::vector<double> k_stage2_q_hz = {25.0, 32.0, 40.0, 50.0};
const std::vector<double> k_stage2_r_scale = {0.25, 0.5, 1.0, 2.0, 4.0};

/* The swinging cases of P3, in this order in ClassPoint::p3. */
const char *const k_cases[4] = {"ankle_f", "knee_f", "knee_m", "hip_m"};

/* The case of that name among cases[0..n), or nullptr. */
const sim_case_t *find_case(const sim_case_t *cases, size_t n, const char *name)
{
    for (size_t i = 0; i < n; ++i) {
        if (std::strcmp(cases[i].name, name) == 0) {
            return &cases[i];
        }
    }
    return nullptr;
}

int set_num(sim_params_t *p, const char *key, double v)
{
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.9g", v);
    return sim_params_set(p, key, buf, nullptr, 0u);
}

int point_params(const sim_params_t *base, const ClassPoint &pt, sim_params_t &prm)
{
    prm = *base;
    if (sim_params_set(&prm, "class_designs", "0", nullptr, 0u) != FJA_OK ||
        set_num(&prm, "ctrl.design.ph_order", pt.ph_order) != FJA_OK ||
        set_num(&prm, "ctrl.design.ph_taps", pt.ph_taps) != FJA_OK ||
        set_num(&prm, "ctrl.design.ph_hz", pt.ph_hz) != FJA_OK ||
        set_num(&prm, "ctrl.design.ph_extra_poles", pt.ph_extra_poles) != FJA_OK ||
        set_num(&prm, "ctrl.design.ph_extra_hz", pt.ph_extra_hz) != FJA_OK) {
        return FJA_ERR_RANGE;
    }
    if ((std::isfinite(pt.q_hz) && set_num(&prm, "ctrl.design.q_hz", pt.q_hz) != FJA_OK) ||
        (std::isfinite(pt.lq_r) && set_num(&prm, "ctrl.design.lq_r", pt.lq_r) != FJA_OK)) {
        return FJA_ERR_RANGE;
    }
    return FJA_OK;
}

std::vector<size_t> class_cases(sim_joint_class_t c);

/* The design tool's linear margins of the point (the report's figures) on
 * the cases class c's design runs: the grounded bench (P1, P2, P4 to P6)
 * and the class's P3 cases; ran false when the tool or the device refuses
 * the design. */
void run_margins(const sim_params_t *base, ClassPoint &pt, sim_joint_class_t c)
{
    pt.margins = Margins{};
    sim_params_t prm;
    if (point_params(base, pt, prm) != FJA_OK) {
        return;
    }
    try {
        const Setup su = setup_from_params(prm);
        fja_design_t dev;
        if (fja_design_solve(&su.dev_cfg, &dev) != FJA_OK) {
            return;
        }
        const Design d = design_solve(design_cfg_from(su.dev_cfg));
        std::vector<double> grid(SIM_P3_MAX_POINTS);
        grid.resize(sim_p3_grid(&prm, grid.data()));
        Margins m;
        m.ran = true;
        m.stable = true;
        m.delay_ticks = 8;
        m.current_tau_s = 1.0;
        std::vector<std::string> names = {"grounded"};
        for (size_t k : class_cases(c)) {
            names.push_back(k_cases[k]);
        }
        for (size_t i = 0; i < su.cases.size(); ++i) {
            if (std::find(names.begin(), names.end(), su.cases[i].name) == names.end()) {
                continue;
            }
            const CaseResult r = analyse_case(d, su.plants[i], su.cases[i], su.tau_max_nm,
                                              prm.p3_amplitude_nm, grid);
            m.stable = m.stable && r.stable;
            m.delay_ticks = std::min(m.delay_ticks, r.delay_margin_ticks);
            m.current_tau_s = std::min(m.current_tau_s, r.current_tau_max_s);
        }
        pt.margins = m;
    } catch (const std::exception &) {
        pt.margins = Margins{};
    }
}

int run_point(const sim_params_t *base, ClassPoint &pt)
{
    sim_params_t prm;
    if (point_params(base, pt, prm) != FJA_OK) {
        return FJA_ERR_RANGE;
    }
    static sim_p1_row_t p1; /* large; one run at a time */
    int rc = sim_p1_run_row(&prm, SIM_CONTROL_FULL, &p1);
    if (rc != FJA_OK) {
        return rc;
    }
    pt.p1_cmd_rms = p1.effort.cmd_rms_nm;
    pt.p1_clip = p1.effort.clip_frac;
    pt.a1 = p1.a1;
    pt.a2 = p1.a2;
    pt.a3 = p1.a3;
    pt.a2_worst = p1.a2_worst;
    pt.a3_worst = p1.a3_worst;
    pt.floor_a3 = p1.floor_a3;
    pt.floor_a3_worst = p1.floor_a3_worst;
    bool fault = p1.health.fault != 0u;
    static sim_p4_result_t p4; /* large; one run at a time */
    rc = sim_p4_run_rows(&prm, &p4, nullptr);
    if (rc != FJA_OK) {
        return rc;
    }
    pt.p4_cmd_rms = p4.effort_full.cmd_rms_nm;
    pt.p4_clip = p4.effort_full.clip_frac;
    pt.p4_ratio = p4.rms_full / p4.rms_none;
    fault = fault || p4.health_full.fault != 0u;
    sim_case_t cases[SIM_P3_CASES];
    const size_t n = sim_p3_cases(&prm, cases);
    for (size_t k = 0; k < 4u; ++k) {
        const sim_case_t *c = find_case(cases, n, k_cases[k]);
        static sim_p3_case_t out;
        if (c == nullptr || sim_p3_run_case(&prm, c, &out) != FJA_OK) {
            return FJA_ERR_RANGE;
        }
        pt.p3[k] = {out.max_gain_db_8hz, out.max_lag_deg_8hz, out.peak_db};
        fault = fault || out.health.fault != 0u;
    }
    /* On a fine encoder, P5's one undeclared tick (delay+1) runs these cases
     * too: a class's design that faults on its cases there is not stable. */
    if (pt.fine) {
        sim_params_t late = prm;
        late.delay_ticks += 1u;
        for (size_t k = 0; k < 4u; ++k) {
            const sim_case_t *c = find_case(cases, n, k_cases[k]);
            static sim_p3_case_t out;
            if (c == nullptr || sim_p3_run_case(&late, c, &out) != FJA_OK) {
                return FJA_ERR_RANGE;
            }
            pt.late_fault[k] = out.health.fault != 0u;
        }
    }
    pt.fault = fault;
    return FJA_OK;
}

/* The P3 cases of a class (indices into ClassPoint::p3). */
std::vector<size_t> class_cases(sim_joint_class_t c)
{
    switch (c) {
    case SIM_CLASS_ANKLE:
        return {0u};
    case SIM_CLASS_KNEE:
        return {1u, 2u};
    case SIM_CLASS_HIP:
        return {3u};
    default:
        return {};
    }
}

} // namespace

bool Margins::ok() const
{
    return ran && stable && delay_ticks >= 1 && current_tau_s >= k_margin_current_tau_s;
}

double ClassPoint::noise() const
{
    return p1_cmd_rms > p4_cmd_rms ? p1_cmd_rms : p4_cmd_rms;
}

double ClassPoint::lag(sim_joint_class_t c) const
{
    double lag = 0.0;
    for (size_t k : class_cases(c)) {
        lag = p3[k].lag_deg > lag ? p3[k].lag_deg : lag;
    }
    return lag;
}

bool ClassPoint::meets(sim_joint_class_t c) const
{
    if (fault || !(p1_clip <= 0.0) || !(p4_clip <= 0.0) || !std::isfinite(noise())) {
        return false;
    }
    if (fine) {
        return meets_fine(c);
    }
    /* The class's P3 targets: within 1 dB and 10 degrees to 8 Hz.  The knee's
     * design also carries P1, P2, P4, P5 and P6 (docs/protocols.md), so its
     * cases keep the grounded-like targets (0.5 dB, 5 degrees, peak 1 dB) and
     * its P1 and P4 rows their targets. */
    const bool knee = c == SIM_CLASS_KNEE;
    for (size_t k : class_cases(c)) {
        const double gain_db = knee ? 0.5 : 1.0, lag_deg = knee ? 5.0 : 10.0;
        if (!(std::fabs(p3[k].gain_db) <= gain_db && p3[k].lag_deg <= lag_deg) ||
            (knee && !(p3[k].peak_db <= 1.0))) {
            return false;
        }
    }
    if (knee) {
        return p4_ratio <= 0.01 && std::fabs(a1) <= 1.3e-3 && std::fabs(a2) <= 1.5e-4 &&
               std::fabs(a3) <= std::fabs(floor_a3) + 2e-5 && a2_worst <= 3e-4 &&
               a3_worst <= floor_a3_worst + 5e-5;
    }
    return !class_cases(c).empty();
}

bool ClassPoint::meets_fine(sim_joint_class_t c) const
{
    /* The 19-bit targets (docs/protocols.md) a joint-angle path can meet:
     * P1's command <= 1.5 N m, mean |a2| and worst |a3| <= 5e-5, the class's
     * P3 cases within 1 dB and its lag (the knee, which also carries P4's
     * ratio: 5 degrees and a 1 dB peak, as at 14 bits), and no fault on
     * them with one undeclared tick (P5's delay+1).  P4's command <=
     * 1.5 N m is not among them: its floor with ideal encoders is 2.26 N m. */
    if (!(p1_cmd_rms <= 1.5) || !(std::fabs(a2) <= 5e-5) || !(std::fabs(a3_worst) <= 5e-5)) {
        return false;
    }
    const bool knee = c == SIM_CLASS_KNEE;
    for (size_t k : class_cases(c)) {
        const double lag_deg = knee ? 5.0 : 10.0;
        if (!(std::fabs(p3[k].gain_db) <= 1.0 && p3[k].lag_deg <= lag_deg) ||
            (knee && !(p3[k].peak_db <= 1.0)) || late_fault[k]) {
            return false;
        }
    }
    return !class_cases(c).empty() && (!knee || p4_ratio <= 0.01);
}

std::vector<ClassPoint> class_grid(bool fine)
{
    std::vector<ClassPoint> g;
    const std::vector<double> hzs =
        fine ? std::vector<double>(std::begin(k_fine_hz), std::end(k_fine_hz))
             : std::vector<double>(std::begin(k_hz), std::end(k_hz));
    const std::vector<double> ehzs =
        fine ? std::vector<double>(std::begin(k_fine_extra_hz), std::end(k_fine_extra_hz))
             : std::vector<double>(std::begin(k_extra_hz), std::end(k_extra_hz));
    for (double o : k_orders)
        for (double t : k_taps)
            for (double hz : hzs)
                for (double ep : k_extra_poles)
                    for (double ehz : ehzs) {
                        ClassPoint p;
                        p.fine = fine;
                        p.ph_order = o;
                        p.ph_taps = t;
                        p.ph_hz = hz;
                        p.ph_extra_poles = ep;
                        p.ph_extra_hz = ehz;
                        g.push_back(p);
                    }
    return g;
}

std::vector<ClassPoint> class_table_points(bool fine)
{
    const sim_joint_class_t classes[3] = {SIM_CLASS_ANKLE, SIM_CLASS_KNEE, SIM_CLASS_HIP};
    std::vector<ClassPoint> g;
    for (sim_joint_class_t c : classes) {
        fja_ctrl_cfg_t cfg;
        const int rc = fine ? fja_ctrl_cfg_default_class_fine(&cfg, (unsigned)c)
                            : fja_ctrl_cfg_default_class(&cfg, (unsigned)c);
        if (rc != FJA_OK) {
            return {};
        }
        ClassPoint p; /* the path only: q_hz and lq_r stay the configuration's */
        p.fine = fine;
        p.ph_order = cfg.design.ph_order;
        p.ph_taps = cfg.design.ph_taps;
        p.ph_hz = cfg.design.ph_hz;
        p.ph_extra_poles = cfg.design.ph_extra_poles;
        p.ph_extra_hz = cfg.design.ph_extra_hz;
        g.push_back(p);
    }
    return g;
}

int run_class_grid(const sim_params_t *base, std::vector<ClassPoint> &grid, FILE *progress)
{
    size_t i = 0u;
    for (ClassPoint &p : grid) {
        const int rc = run_point(base, p);
        p.ran = rc == FJA_OK;
        if (progress != nullptr && (++i % 40u == 0u || i == grid.size())) {
            std::fprintf(progress, "fja_design: %zu of %zu design points\n", i, grid.size());
        }
    }
    return FJA_OK;
}

int choose_class(const std::vector<ClassPoint> &grid, sim_joint_class_t c)
{
    int best = -1;
    for (size_t i = 0; i < grid.size(); ++i) {
        const ClassPoint &p = grid[i];
        if (p.ran && p.meets(c) && (best < 0 || p.noise() < grid[(size_t)best].noise())) {
            best = (int)i;
        }
    }
    return best;
}

const std::vector<double> &class_stage2_q_hz()
{
    return k_stage2_q_hz;
}

const std::vector<double> &class_stage2_r_scale()
{
    return k_stage2_r_scale;
}

std::vector<ClassPoint> class_stage2_grid(const ClassPoint &s1, double q0, double r0)
{
    std::vector<ClassPoint> g;
    ClassPoint centre = s1;
    centre.q_hz = q0;
    centre.lq_r = r0;
    g.push_back(centre);
    for (double q : k_stage2_q_hz) {
        for (double rs : k_stage2_r_scale) {
            if (q == q0 && rs == 1.0) {
                continue; /* stage 1's point, element 0 */
            }
            ClassPoint p; /* the point without stage 1's figures */
            p.ph_order = s1.ph_order;
            p.ph_taps = s1.ph_taps;
            p.ph_hz = s1.ph_hz;
            p.ph_extra_poles = s1.ph_extra_poles;
            p.ph_extra_hz = s1.ph_extra_hz;
            p.fine = s1.fine;
            p.q_hz = q;
            p.lq_r = r0 * rs;
            g.push_back(p);
        }
    }
    return g;
}

int run_class_stage2(const sim_params_t *base, std::vector<ClassPoint> &grid, sim_joint_class_t c,
                     FILE *progress)
{
    for (size_t i = 0; i < grid.size(); ++i) {
        ClassPoint &p = grid[i];
        if (i > 0u) {
            p.ran = run_point(base, p) == FJA_OK;
        }
        run_margins(base, p, c);
        if (progress != nullptr && ((i + 1u) % 10u == 0u || i + 1u == grid.size())) {
            std::fprintf(progress, "fja_design: stage 2, %zu of %zu points\n", i + 1u, grid.size());
        }
    }
    return FJA_OK;
}

int choose_class_stage2(const std::vector<ClassPoint> &grid, sim_joint_class_t c)
{
    int best = -1;
    for (size_t i = 0; i < grid.size(); ++i) {
        const ClassPoint &p = grid[i];
        if (p.ran && p.meets(c) && p.margins.ok() &&
            (best < 0 || p.noise() < grid[(size_t)best].noise())) {
            best = (int)i;
        }
    }
    return best;
}

std::vector<size_t> class_frontier(const std::vector<ClassPoint> &grid, sim_joint_class_t c)
{
    /* Pareto set of (noise, lag): no other point has both less or equal,
     * one of them less.  Points with a fault or at the current limit are
     * left out: their figures are not a design's. */
    std::vector<size_t> f;
    for (size_t i = 0; i < grid.size(); ++i) {
        const ClassPoint &p = grid[i];
        if (!p.ran || p.fault || p.p1_clip > 0.0 || p.p4_clip > 0.0) {
            continue;
        }
        bool dominated = false;
        for (size_t j = 0; j < grid.size() && !dominated; ++j) {
            const ClassPoint &q = grid[j];
            if (j == i || !q.ran || q.fault || q.p1_clip > 0.0 || q.p4_clip > 0.0) {
                continue;
            }
            dominated = q.noise() <= p.noise() && q.lag(c) <= p.lag(c) &&
                        (q.noise() < p.noise() || q.lag(c) < p.lag(c));
        }
        if (!dominated) {
            f.push_back(i);
        }
    }
    return f;
}

} // namespace fjad
