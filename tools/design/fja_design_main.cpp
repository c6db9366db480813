// SPDX-License-Identifier: Apache-2.0
/*
 * fja_design_main.cpp - the design report (README.md in this folder).
 *
 *   fja_design [--params FILE] [--set KEY=VALUE] [--KEY VALUE] [--json]
 *              [--sweep N] [--responses] [--class NAME] [--choose-classes]
 *              [--stage1-from-table] [--help]
 *
 * Exit status: 0 every case stable and (17) holds; 3 every case stable but
 * (17) fails for one at least (stability then rests on the exact test
 * alone); 4 a case is unstable; 1 no design (the device or the tool refuses
 * the parameters); 2 bad arguments or parameters.
 */
#include <cmath>
#include <cstdio>
#include <cstring>
#include <sstream>
#include <string>
#include <vector>

#include "fja_design_analysis.hpp"
#include "fja_design_classes.hpp"
#include "fja_design_model.hpp"

extern "C" {
#include "fja_defaults.h"
#include "fja_design.h"
#include "fja_err.h"
#include "sim_loop.h"
#include "sim_params.h"
#include "sim_protocols.h"
#include "fja_math.h"
}

namespace
{

using fjad::cd;

struct Args {
    sim_params_t prm;
    bool json = false;
    bool responses = false;
    bool choose_classes = false;
    bool stage1_from_table = false;
    int design_class = -1; /* --class: SIM_CLASS_*, -1 the shared design */
    int sweep = 13;
};

void usage(FILE *out)
{
    std::fputs(
        "usage: fja_design [--params FILE] [--set KEY=VALUE] [--KEY VALUE] [--json] [--sweep N]\n"
        "                  [--reference default|hires] [--responses] [--class NAME]\n"
        "                  [--choose-classes [--stage1-from-table]]\n"
        "\n"
        "Design report of the torque controller for one parameter set (the simulator's\n"
        "file format: 'key = value' lines, '#' comments; `fja_sim --help` lists the keys).\n"
        "ctrl_* keys set the controller's design, plant_* (and perturb_*, delay_ticks) the\n"
        "true plant the loop is analysed on.\n"
        "\n"
        "  --params FILE  read parameters\n"
        "  --reference R  reference configuration, as for fja_sim: default (14-bit joint\n"
        "                 encoder) or hires (19-bit, 524288 counts/rev); in command-line order\n"
        "  --set K=V      set one parameter; --K V and --K=V also work\n"
        "  --json         one JSON object instead of the text report\n"
        "  --sweep N      points of the I_H sweep (Fig. 5), default 13, 0 to skip\n"
        "  --responses    instead of the report: CSV reference responses of the filters\n"
        "                 (filter,f_hz,re,im for pr, ph, q, and q_pn_inv = Q P_n^-1), 0..500 Hz\n"
        "  --class NAME   analyse joint class NAME's design (grounded, ankle, knee, hip: the\n"
        "                 firmware's design for it, then the ctrl_* and NAME_ctrl_* keys)\n"
        "  --choose-classes  instead of the report: run the simulator's P1, P3 and P4 on a\n"
        "                 grid of joint-angle paths and print, per class, the design that\n"
        "                 meets the class's targets with the least command noise and the\n"
        "                 frontier of noise against lag (README.md; minutes of one core);\n"
        "                 with --reference hires the 19-bit grid and targets; then stage 2:\n"
        "                 around each class's point, Q's corner and the LQ weight R on a\n"
        "                 grid of 20, and the quietest that also keeps the linear margins\n"
        "  --stage1-from-table  with --choose-classes: stage 1's points are the firmware's\n"
        "                 class designs (fja_ctrl_cfg_default_class), not the grid's\n"
        "\n"
        "exit: 0 stable and (17) holds for every case; 3 stable but (17) fails somewhere;\n"
        "4 a case is unstable; 1 no design; 2 usage error (unknown option, missing or bad\n"
        "value, bad parameter file).\n",
        out);
}

int set_kv(sim_params_t *p, const std::string &key, const std::string &val)
{
    std::string k = key;
    for (char &c : k) {
        if (c == '-')
            c = '_';
    }
    char err[320];
    if (sim_params_set(p, k.c_str(), val.c_str(), err, sizeof err) != FJA_OK) {
        std::fprintf(stderr, "fja_design: %s\n", err);
        return 2;
    }
    return 0;
}

/* 0 run, 1 help printed, 2 error */
int parse(int argc, char **argv, Args &a)
{
    sim_params_default(&a.prm);
    for (int i = 1; i < argc; ++i) {
        const std::string s = argv[i];
        if (s == "--help" || s == "-h") {
            usage(stdout);
            return 1;
        }
        if (s == "--json") {
            a.json = true;
            continue;
        }
        if (s == "--responses") {
            a.responses = true;
            continue;
        }
        if (s == "--choose-classes") {
            a.choose_classes = true;
            continue;
        }
        if (s == "--stage1-from-table") {
            a.stage1_from_table = true;
            continue;
        }
        if (s == "--class") {
            a.design_class = -2;
            for (int c = 0; c < (int)SIM_CLASS_COUNT; ++c) {
                if (i + 1 < argc &&
                    std::strcmp(argv[i + 1], sim_joint_class_name((sim_joint_class_t)c)) == 0) {
                    a.design_class = c;
                }
            }
            if (a.design_class < 0) {
                std::fprintf(stderr, "fja_design: --class takes grounded, ankle, knee or hip\n");
                return 2;
            }
            ++i;
            continue;
        }
        const bool has_next = i + 1 < argc;
        if (s == "--params" || s == "--sweep" || s == "--set" || s == "--reference") {
            if (!has_next) {
                std::fprintf(stderr, "fja_design: %s needs a value\n", s.c_str());
                return 2;
            }
            const std::string v = argv[++i];
            if (s == "--params") {
                char err[400];
                if (sim_params_load_file(&a.prm, v.c_str(), err, sizeof err) != FJA_OK) {
                    std::fprintf(stderr, "fja_design: %s\n", err);
                    return 2;
                }
            } else if (s == "--reference") {
                char err[200];
                if (sim_params_set_reference(&a.prm, v.c_str(), err, sizeof err) != FJA_OK) {
                    std::fprintf(stderr, "fja_design: %s\n", err);
                    return 2;
                }
            } else if (s == "--sweep") {
                char *end = nullptr;
                const long n = std::strtol(v.c_str(), &end, 10);
                if (end == v.c_str() || *end != '\0' || n < 0 || n > 1000 || n == 1) {
                    std::fprintf(stderr, "fja_design: --sweep takes 0 or 2..1000\n");
                    return 2;
                }
                a.sweep = static_cast<int>(n);
            } else {
                const size_t eq = v.find('=');
                if (eq == std::string::npos ||
                    set_kv(&a.prm, v.substr(0, eq), v.substr(eq + 1)) != 0) {
                    if (eq == std::string::npos) {
                        std::fprintf(stderr, "fja_design: --set takes KEY=VALUE\n");
                    }
                    return 2;
                }
            }
            continue;
        }
        if (s.rfind("--", 0) == 0 && s.size() > 2) {
            const std::string kv = s.substr(2);
            const size_t eq = kv.find('=');
            if (eq != std::string::npos) {
                if (set_kv(&a.prm, kv.substr(0, eq), kv.substr(eq + 1)) != 0)
                    return 2;
                continue;
            }
            if (!has_next) {
                std::string k = kv;
                for (char &c : k) {
                    c = c == '-' ? '_' : c;
                }
                std::fprintf(stderr,
                             sim_params_has_key(k.c_str())
                                 ? "fja_design: option %s needs a value\n"
                                 : "fja_design: unknown option '%s' (try --help)\n",
                             s.c_str());
                return 2;
            }
            if (set_kv(&a.prm, kv, argv[++i]) != 0)
                return 2;
            continue;
        }
        std::fprintf(stderr, "fja_design: unexpected argument '%s' (try --help)\n", s.c_str());
        return 2;
    }
    char err[320];
    if (sim_params_validate(&a.prm, err, sizeof err) != FJA_OK) {
        std::fprintf(stderr, "fja_design: %s\n", err);
        return 2;
    }
    return 0;
}

/* ---- a small JSON writer ---- */
std::string num(double v)
{
    if (!std::isfinite(v))
        return "null";
    char b[40];
    std::snprintf(b, sizeof b, "%.10g", v);
    return b;
}

std::string arr(const std::vector<double> &v)
{
    std::string s = "[";
    for (size_t i = 0; i < v.size(); ++i)
        s += (i ? ", " : "") + num(v[i]);
    return s + "]";
}

std::string carr(const std::vector<cd> &v)
{
    std::string s = "[";
    for (size_t i = 0; i < v.size(); ++i) {
        s += (i ? ", " : "") + std::string("[") + num(v[i].real()) + ", " + num(v[i].imag()) + "]";
    }
    return s + "]";
}

std::string str(const std::string &v)
{
    std::string s = "\"";
    for (char c : v) {
        if (c == '"' || c == '\\')
            s += '\\';
        s += c;
    }
    return s + "\"";
}

std::string filter_json(const fjad::Zoh2 &m, const fjad::ZlFilter &f, double T)
{
    std::ostringstream o;
    o << "{\"order\": " << f.spec.order << ", \"taps\": " << f.c.size()
      << ", \"hz\": " << num(f.spec.hz) << ", \"zeta\": " << num(f.spec.zeta)
      << ", \"extra_poles\": " << f.spec.n_extra << ", \"extra_hz\": " << num(f.spec.extra_hz)
      << ", \"poles\": " << arr(f.p) << ", \"c\": " << arr(f.c) << ", \"den\": " << arr(f.den)
      << ", \"h\": " << arr(f.h) << ", \"x_num\": " << arr(fjad::poly_mul(m.Bn(), f.C()));
    const double fs[] = {1.0, 8.0, 50.0};
    o << ", \"response\": [";
    for (size_t i = 0; i < 3; ++i) {
        const cd x = fjad::zl_response(m, f, fs[i], T);
        o << (i ? ", " : "") << "{\"f\": " << num(fs[i]) << ", \"re\": " << num(x.real())
          << ", \"im\": " << num(x.imag()) << "}";
    }
    o << "]}";
    return o.str();
}

std::string point_json(const fjad::ClassPoint &p)
{
    std::ostringstream o;
    o << "{\"ph_order\": " << num(p.ph_order) << ", \"ph_taps\": " << num(p.ph_taps)
      << ", \"ph_hz\": " << num(p.ph_hz) << ", \"ph_extra_poles\": " << num(p.ph_extra_poles)
      << ", \"ph_extra_hz\": " << num(p.ph_extra_hz) << ", \"q_hz\": " << num(p.q_hz)
      << ", \"lq_r\": " << num(p.lq_r) << ", \"ran\": " << (p.ran ? "true" : "false")
      << ", \"fault\": " << (p.fault ? "true" : "false")
      << ", \"p1_cmd_rms\": " << num(p.p1_cmd_rms) << ", \"p1_clip_frac\": " << num(p.p1_clip)
      << ", \"p4_cmd_rms_full\": " << num(p.p4_cmd_rms)
      << ", \"p4_clip_frac_full\": " << num(p.p4_clip) << ", \"p4_ratio\": " << num(p.p4_ratio)
      << ", \"a1\": " << num(p.a1) << ", \"a2\": " << num(p.a2) << ", \"a3\": " << num(p.a3)
      << ", \"a2_worst\": " << num(p.a2_worst) << ", \"a3_worst\": " << num(p.a3_worst)
      << ", \"noise\": " << num(p.noise()) << ", \"targets\": \"" << (p.fine ? "19-bit" : "14-bit")
      << "\", \"cases\": {";
    const char *names[4] = {"ankle_f", "knee_f", "knee_m", "hip_m"};
    for (size_t k = 0; k < 4u; ++k) {
        o << (k ? ", " : "") << "\"" << names[k]
          << "\": {\"max_gain_db_8hz\": " << num(p.p3[k].gain_db)
          << ", \"max_lag_deg_8hz\": " << num(p.p3[k].lag_deg)
          << ", \"peak_db\": " << num(p.p3[k].peak_db) << ", \"fault_one_late_tick\": "
          << (!p.fine           ? "null"
              : p.late_fault[k] ? "true"
                                : "false")
          << "}"; /* run at 19 bits only */
    }
    o << "}";
    if (p.margins.ran) {
        o << ", \"margins\": {\"stable\": " << (p.margins.stable ? "true" : "false")
          << ", \"delay_ticks\": " << p.margins.delay_ticks
          << ", \"current_tau_max_s\": " << num(p.margins.current_tau_s)
          << ", \"ok\": " << (p.margins.ok() ? "true" : "false") << "}";
    }
    o << "}";
    return o.str();
}

/* Stage 2 of class c around its stage-1 point: its JSON object (json) or
 * its readable lines. */
void class_stage2(const sim_params_t &prm, sim_joint_class_t c, const fjad::ClassPoint &s1,
                  bool json, std::ostringstream &o)
{
    fja_app_cfg_t app;
    if (sim_loop_app_cfg(&prm, &app) != FJA_OK) {
        o << (json ? "null" : "  stage 2: the configuration is refused\n");
        return;
    }
    const double q0 = (double)app.ctrl.design.q_hz, r0 = (double)app.ctrl.design.lq_r;
    std::vector<fjad::ClassPoint> g = fjad::class_stage2_grid(s1, q0, r0);
    fjad::run_class_stage2(&prm, g, c, stderr);
    const int best = fjad::choose_class_stage2(g, c);
    if (json) {
        o << "{\"q_hz\": [";
        const std::vector<double> &qs = fjad::class_stage2_q_hz();
        for (size_t i = 0; i < qs.size(); ++i) {
            o << (i ? ", " : "") << num(qs[i]);
        }
        o << "], \"lq_r_scale\": [";
        const std::vector<double> &rs = fjad::class_stage2_r_scale();
        for (size_t i = 0; i < rs.size(); ++i) {
            o << (i ? ", " : "") << num(rs[i]);
        }
        o << "], \"lq_r_base\": " << num(r0) << ", \"q_hz_base\": " << num(q0)
          << ", \"margin_current_tau_s\": " << num(fjad::k_margin_current_tau_s)
          << ", \"stage1_margins_ok\": " << (g[0].margins.ok() ? "true" : "false")
          << ", \"chosen\": " << (best >= 0 ? point_json(g[(size_t)best]) : "null")
          << ", \"chosen_is_stage1\": " << (best == 0 ? "true" : "false") << ", \"points\": [";
        for (size_t i = 0; i < g.size(); ++i) {
            o << (i ? ", " : "") << "{\"meets\": " << (g[i].meets(c) ? "true" : "false")
              << ", \"lag_deg\": " << num(g[i].lag(c)) << ", \"point\": " << point_json(g[i])
              << "}";
        }
        o << "]}";
        return;
    }
    char b[256];
    if (best < 0) {
        o << "  stage 2: no point meets the targets and keeps the margins\n";
    } else {
        const fjad::ClassPoint &p = g[(size_t)best];
        std::snprintf(b, sizeof b,
                      "  stage 2: q_hz %g, lq_r %g%s: P1 cmd_rms %.3f N m, P4 cmd_rms_full "
                      "%.3f N m, lag %.2f deg\n",
                      p.q_hz, p.lq_r, best == 0 ? " (stage 1's)" : "", p.p1_cmd_rms, p.p4_cmd_rms,
                      p.lag(c));
        o << b;
    }
    o << "  stage 2 points (q_hz, lq_r, noise N m, lag deg, meets, margins: delay ticks, "
         "current ms):\n";
    for (const fjad::ClassPoint &p : g) {
        std::snprintf(b, sizeof b, "    %4g %8.3g %7.3f %7.2f %s %d %6.3f %s\n", p.q_hz, p.lq_r,
                      p.noise(), p.lag(c), p.meets(c) ? "yes" : "no ", p.margins.delay_ticks,
                      p.margins.current_tau_s * 1e3, p.margins.ok() ? "ok" : "short");
        o << b;
    }
}

/* --choose-classes: 0 every class but the grounded bench has a design, 1 not. */
int choose_classes(const sim_params_t &prm, bool json, bool from_table)
{
    const bool fine = (double)prm.plant_joint_counts_per_rev >= fjad::k_class_fine_counts;
    const sim_joint_class_t classes[3] = {SIM_CLASS_ANKLE, SIM_CLASS_KNEE, SIM_CLASS_HIP};
    std::vector<fjad::ClassPoint> grid;
    if (from_table) {
        /* stage 1's points: the firmware's class designs, one per class */
        grid = fjad::class_table_points(fine);
        if (grid.size() != 3u) {
            return 1;
        }
    } else {
        grid = fjad::class_grid(fine);
    }
    fjad::run_class_grid(&prm, grid, stderr);
    bool all = true;
    int chosen[3];
    for (size_t k = 0; k < 3u; ++k) {
        /* from the table, class k's stage-1 point is its own entry */
        chosen[k] = from_table ? (int)k : fjad::choose_class(grid, classes[k]);
    }
    if (json) {
        for (const fjad::ClassPoint &p : grid) {
            std::printf("{\"tool\": \"fja_design\", \"mode\": \"choose_classes\", \"point\": %s}\n",
                        point_json(p).c_str());
        }
    }
    for (size_t k = 0; k < 3u; ++k) {
        const sim_joint_class_t c = classes[k];
        const int best = chosen[k];
        const std::vector<size_t> front = fjad::class_frontier(grid, c);
        all = all && best >= 0 && grid[(size_t)best].meets(c);
        if (json) {
            std::ostringstream o;
            o << "{\"tool\": \"fja_design\", \"mode\": \"choose_classes\", \"class\": \""
              << sim_joint_class_name(c) << "\", \"points\": " << grid.size()
              << ", \"stage1_from\": \"" << (from_table ? "table" : "grid") << "\""
              << ", \"chosen\": " << (best >= 0 ? point_json(grid[(size_t)best]) : "null")
              << ", \"chosen_meets\": "
              << (best >= 0 && grid[(size_t)best].meets(c) ? "true" : "false")
              << ", \"frontier\": [";
            for (size_t i = 0; i < front.size(); ++i) {
                o << (i ? ", " : "") << "{\"noise\": " << num(grid[front[i]].noise())
                  << ", \"lag_deg\": " << num(grid[front[i]].lag(c))
                  << ", \"meets\": " << (grid[front[i]].meets(c) ? "true" : "false")
                  << ", \"point\": " << point_json(grid[front[i]]) << "}";
            }
            o << "], \"stage2\": ";
            if (best >= 0) {
                class_stage2(prm, c, grid[(size_t)best], true, o);
            } else {
                o << "null";
            }
            o << "}";
            std::printf("%s\n", o.str().c_str());
            continue;
        }
        std::printf("class %s: ", sim_joint_class_name(c));
        if (best < 0) {
            std::printf("no point of the %zu meets its targets\n", grid.size());
        } else {
            const fjad::ClassPoint &p = grid[(size_t)best];
            std::printf("ph_order %g, ph_taps %g, ph_hz %g, ph_extra_poles %g, ph_extra_hz %g: "
                        "P1 cmd_rms %.3f N m, P4 cmd_rms_full %.3f N m, lag %.2f deg%s\n",
                        p.ph_order, p.ph_taps, p.ph_hz, p.ph_extra_poles, p.ph_extra_hz,
                        p.p1_cmd_rms, p.p4_cmd_rms, p.lag(c),
                        p.meets(c) ? "" : " (misses its targets)");
            std::ostringstream o;
            class_stage2(prm, c, p, false, o);
            std::fputs(o.str().c_str(), stdout);
        }
        std::printf("  frontier (noise N m, lag deg, meets the targets):\n");
        for (size_t i : front) {
            const fjad::ClassPoint &p = grid[i];
            std::printf("    %7.3f %7.2f %s  (order %g, taps %g, %g Hz, %g poles at %g Hz)\n",
                        p.noise(), p.lag(c), p.meets(c) ? "yes" : "no ", p.ph_order, p.ph_taps,
                        p.ph_hz, p.ph_extra_poles, p.ph_extra_hz);
        }
    }
    std::printf(json ? ""
                     : "class grounded: the shared default design (a held joint's reading "
                       "does not move)\n");
    return all ? 0 : 1;
}

std::vector<cd> top(const std::vector<cd> &v, size_t n)
{
    return std::vector<cd>(v.begin(), v.begin() + static_cast<long>(std::min(n, v.size())));
}

} // namespace

int main(int argc, char **argv)
{
    Args a;
    const int pr = parse(argc, argv, a);
    if (pr != 0)
        return pr == 1 ? 0 : 2;
    if (a.choose_classes)
        return choose_classes(a.prm, a.json, a.stage1_from_table);
    if (a.design_class >= 0)
        sim_params_for_class(&a.prm, (sim_joint_class_t)a.design_class, &a.prm);

    const fjad::Setup su = fjad::setup_from_params(a.prm);
    fja_design_t dev;
    const int dev_rc = fja_design_solve(&su.dev_cfg, &dev);
    fjad::Design d;
    try {
        d = fjad::design_solve(fjad::design_cfg_from(su.dev_cfg));
    } catch (const std::exception &e) {
        if (a.json) {
            std::printf("{\"tool\": \"fja_design\", \"verdict\": \"no_design\", \"reason\": %s}\n",
                        str(e.what()).c_str());
        } else {
            std::printf("VERDICT: NO DESIGN - %s\n", e.what());
        }
        return 1;
    }
    const double T = d.cfg.period_s;

    if (a.responses) {
        /* Reference data for the filter unit tests, from the double design. */
        std::printf("filter,f_hz,re,im\n");
        const struct {
            const char *name;
            const fjad::ZlFilter *f;
        } fl[] = {{"pr", &d.pr}, {"ph", &d.ph}, {"q", &d.q}};
        for (const auto &e : fl) {
            for (int i = 0; i <= 100; ++i) {
                const double f = 5.0 * i;
                const cd x = fjad::zl_response(d.plant, *e.f, f, T);
                std::printf("%s,%.17g,%.17g,%.17g\n", e.name, f, x.real(), x.imag());
            }
        }
        for (int i = 0; i <= 100; ++i) {
            const double f = 5.0 * i;
            const cd x = fjad::zl_inverse_response(d.plant, d.q, f, T);
            std::printf("q_pn_inv,%.17g,%.17g,%.17g\n", f, x.real(), x.imag());
        }
        return 0;
    }

    std::vector<double> grid(SIM_P3_MAX_POINTS);
    grid.resize(sim_p3_grid(&a.prm, grid.data()));
    std::vector<fjad::CaseResult> res;
    for (size_t i = 0; i < su.cases.size(); ++i) {
        res.push_back(fjad::analyse_case(d, su.plants[i], su.cases[i], su.tau_max_nm,
                                         a.prm.p3_amplitude_nm, grid));
        if (a.prm.actuation == SIM_ACTUATION_CIA402) {
            const fjad::Loop l =
                fjad::build_loop(d, su.plants[i], su.cases[i], fjad::Structure::Full);
            const double lsb = fjad::cia402_lsb_nm(a.prm);
            res.back().quant_tau_rms_nm = fjad::quant_tau_rms(l, lsb, true);
            res.back().quant_tau_rms_round_nm = fjad::quant_tau_rms(l, lsb, false);
        }
    }
    const fjad::JointPathResult jp = fjad::analyse_joint_path(d, su.plants[0]);
    std::vector<fjad::SweepPoint> sweep;
    if (a.sweep > 0) {
        /* C_H and m g l of knee_f held, I_H swept: alpha(s) -> 1 as I_H grows */
        sweep = fjad::sweep_inertia(d, su.plants[0], su.cases[2], 1e-3, 1e3, a.sweep);
    }

    /* verdict */
    bool all_stable = jp.stable, all_17 = true;
    std::string reason;
    if (dev_rc != 0) {
        const char *why = fja_err_name(dev_rc);
        reason += "the device's fja_design_solve refuses these parameters (" +
                  std::to_string(dev_rc) + ", " + why +
                  "), so the firmware would not start; the figures are the tool's "
                  "design of them; ";
    }
    for (const fjad::CaseResult &r : res) {
        if (!r.stable) {
            all_stable = false;
            reason += "case " + r.name +
                      " is UNSTABLE: closed-loop pole |z| = " + num(r.max_pole_mag) + " >= 1; ";
        }
        if (!(r.qdelta_inf < 1.0) || !r.pd_loop_stable) {
            all_17 = false;
            reason += "case " + r.name + " fails (17): ||Q Delta||_inf = " + num(r.qdelta_inf) +
                      " at " + num(r.qdelta_f_hz) + " Hz" +
                      (r.pd_loop_stable ? "" : " (and the PD loop alone is unstable)") + "; ";
        }
    }
    if (!jp.stable) {
        reason += "the joint-angle path (theta_h prescribed) is UNSTABLE; ";
    }
    std::string verdict = "ok";
    int rc = 0;
    if (dev_rc != 0) {
        verdict = "device_refuses";
        rc = 1;
    } else if (!all_stable) {
        verdict = "unstable";
        rc = 4;
    } else if (!all_17) {
        verdict = "stable_but_17_fails";
        rc = 3;
    }
    if (reason.empty()) {
        reason = "every case stable (exact test) and (17) holds with margin";
    } else {
        reason.erase(reason.size() - 2); /* the last "; " */
    }

    const double dkp =
        dev_rc == 0 ? std::fabs(static_cast<double>(dev.kp_nm_rad) / d.kp - 1.0) : NAN;
    const double dkd =
        dev_rc == 0 ? std::fabs(static_cast<double>(dev.kd_nms_rad) / d.kd - 1.0) : NAN;

    if (a.json) {
        std::ostringstream o;
        o << "{\"tool\": \"fja_design\", \"reference\": " << str(sim_params_reference_name(&a.prm))
          << ", \"verdict\": " << str(verdict) << ", \"reason\": " << str(reason)
          << ", \"note_17\": "
          << str("(17) is sufficient, not necessary: with the PD loop on the true plant stable it "
                 "guarantees stability; the exact test is max_pole_mag < 1")
          << ", \"period_s\": " << num(T);
        o << ", \"nominal\": {\"inertia\": " << num(d.cfg.inertia)
          << ", \"damping\": " << num(d.cfg.damping) << ", \"stiffness\": " << num(d.cfg.stiffness)
          << ", \"lq_r\": " << num(d.cfg.lq_r) << "}";
        o << ", \"lq\": {\"kp\": " << num(d.kp) << ", \"kd\": " << num(d.kd)
          << ", \"p\": " << arr({d.lq.P(0, 0), d.lq.P(0, 1), d.lq.P(1, 1)})
          << ", \"residual_rel\": " << num(d.lq.residual_rel)
          << ", \"newton_steps\": " << d.lq.newton_steps << ", \"closed_loop_poles\": "
          << carr({d.lq.closed_loop_eigs(0), d.lq.closed_loop_eigs(1)})
          << ", \"device_kp_rel_err\": " << num(dkp) << ", \"device_kd_rel_err\": " << num(dkd)
          << "}";
        o << ", \"plant_zoh\": {\"a\": " << arr(d.plant.A()) << ", \"e1\": " << num(d.plant.e1)
          << ", \"e2\": " << num(d.plant.e2) << ", \"b\": " << arr({0.0, d.plant.b1, d.plant.b2})
          << ", \"b_sum\": " << num(d.plant.b_sum) << "}";
        o << ", \"filters\": {\"pr\": " << filter_json(d.plant, d.pr, T)
          << ", \"ph\": " << filter_json(d.plant, d.ph, T)
          << ", \"q\": " << filter_json(d.plant, d.q, T) << ", \"q_pn_inv\": {\"num\": "
          << arr(fjad::poly_scale(fjad::poly_mul(d.plant.A(), d.q.C()), 1.0 / d.plant.b_sum))
          << ", \"den\": " << arr(d.q.den) << "}}";
        o << ", \"cases\": [";
        for (size_t i = 0; i < res.size(); ++i) {
            const fjad::CaseResult &r = res[i];
            o << (i ? ", " : "") << "{\"case\": " << str(r.name)
              << ", \"stable\": " << (r.stable ? "true" : "false")
              << ", \"max_pole_mag\": " << num(r.max_pole_mag)
              << ", \"poles_top\": " << carr(top(r.poles, 6))
              << ", \"pd_loop_stable\": " << (r.pd_loop_stable ? "true" : "false")
              << ", \"qdelta_inf\": " << num(r.qdelta_inf)
              << ", \"qdelta_f_hz\": " << num(r.qdelta_f_hz)
              << ", \"margin_17\": " << num(1.0 - r.qdelta_inf)
              << ", \"delay_margin_ticks\": " << r.delay_margin_ticks
              << ", \"current_tau_max_s\": " << num(r.current_tau_max_s)
              << ", \"max_gain_db_8hz\": " << num(r.max_gain_db_8hz)
              << ", \"max_lag_deg_8hz\": " << num(r.max_lag_deg_8hz)
              << ", \"gain_db_8hz\": " << num(r.gain_db_8hz)
              << ", \"phase_deg_8hz\": " << num(r.phase_deg_8hz)
              << ", \"bw_3db_hz\": " << num(r.bw_3db_hz)
              << ", \"bw_beyond_nyquist\": " << (r.bw_beyond ? "true" : "false")
              << ", \"peak_db\": " << num(r.peak_db) << ", \"peak_hz\": " << num(r.peak_hz)
              << ", \"zd_max_8hz\": " << num(r.zd_max_8hz)
              << ", \"sat_formula_hz\": " << num(r.sat_formula_hz)
              << ", \"sat_pred_hz\": " << num(r.sat_pred_hz);
            if (!std::isnan(r.quant_tau_rms_nm)) { /* cia402 only: new keys */
                o << ", \"quant_tau_rms_nm\": " << num(r.quant_tau_rms_nm)
                  << ", \"quant_tau_rms_round_nm\": " << num(r.quant_tau_rms_round_nm);
            }
            o << ", \"points\": [";
            for (size_t j = 0; j < r.points.size(); ++j) {
                const fjad::FreqPoint &p = r.points[j];
                o << (j ? ", " : "") << "{\"f\": " << num(p.f_hz)
                  << ", \"gain_db\": " << num(p.gain_db) << ", \"phase_deg\": " << num(p.phase_deg)
                  << ", \"zd_mag\": " << num(p.zd_mag)
                  << ", \"zd_phase_deg\": " << num(p.zd_phase_deg) << "}";
            }
            o << "]}";
        }
        o << "], \"joint_path\": {\"stable\": " << (jp.stable ? "true" : "false")
          << ", \"max_pole_mag\": " << num(jp.max_pole_mag)
          << ", \"zh_max_8hz\": " << num(jp.zh_max_8hz) << ", \"zh_1hz\": [" << num(jp.zh_1hz_re)
          << ", " << num(jp.zh_1hz_im) << "], \"damping_equiv_nms\": " << num(jp.damping_equiv_nms)
          << "}";
        o << ", \"sweep\": [";
        for (size_t i = 0; i < sweep.size(); ++i) {
            o << (i ? ", " : "") << "{\"ih\": " << num(sweep[i].ih)
              << ", \"poles\": " << carr(sweep[i].pz.poles)
              << ", \"zeros\": " << carr(sweep[i].pz.zeros)
              << ", \"max_pole_mag\": " << num(sweep[i].max_pole_mag)
              << ", \"qdelta_inf\": " << num(sweep[i].qdelta_inf) << "}";
        }
        o << "]}";
        std::printf("%s\n", o.str().c_str());
        return rc;
    }

    std::printf("fja_design: design report (double precision; device = firmware float32 design)\n");
    std::printf("reference configuration: %s (joint encoder %u counts per revolution)\n\n",
                sim_params_reference_name(&a.prm),
                static_cast<unsigned>(a.prm.plant_joint_counts_per_rev));
    std::printf(
        "Nominal model P_n (8): I_M = %g kg m^2, C_M = %g N m s/rad, k = %g N m/rad, T = %g s\n",
        d.cfg.inertia, d.cfg.damping, d.cfg.stiffness, T);
    std::printf("LQ PD (9)-(12), R = %g, Hamiltonian eigenvectors + %d Newton-Kleinman steps:\n",
                d.cfg.lq_r, d.lq.newton_steps);
    std::printf("  K_P = %.9g N m/rad   K_D = %.9g N m s/rad   (device: rel. err %.2e, %.2e)\n",
                d.kp, d.kd, dkp, dkd);
    std::printf("  P = [%.6e %.6e; . %.6e]   residual (rel) %.2e\n", d.lq.P(0, 0), d.lq.P(0, 1),
                d.lq.P(1, 1), d.lq.residual_rel);
    const cd s1 = d.lq.closed_loop_eigs(0);
    std::printf("  PD closed loop poles %.2f %+.2fj rad/s (|s| = %.2f Hz)\n", s1.real(),
                std::fabs(s1.imag()), std::abs(s1) / FJA_TWO_PI);
    std::printf("ZOH model: A(z) = 1 %+.12f z^-1 %+.12f z^-2 (e1 = %.6e, e2 = %.6e)\n", d.plant.a1,
                d.plant.a2, d.plant.e1, d.plant.e2);
    std::printf("           B(z) = %.9e z^-1 + %.9e z^-2, B(1) = %.9e\n", d.plant.b1, d.plant.b2,
                d.plant.b_sum);
    const struct {
        const char *name;
        const fjad::ZlFilter *f;
    } fl[] = {{"P_R torque path (pr)", &d.pr}, {"P_R joint path (ph)", &d.ph}, {"Q (q)", &d.q}};
    for (const auto &e : fl) {
        const fjad::ZlFilter &f = *e.f;
        std::printf("%s: order %d, %zu numerator taps, %g Hz, zeta %g, %d extra poles at %g Hz\n",
                    e.name, f.spec.order, f.c.size(), f.spec.hz, f.spec.zeta, f.spec.n_extra,
                    f.spec.extra_hz);
        std::printf("  poles");
        for (double p : f.p)
            std::printf(" %.9f", p);
        std::printf("\n  G num c =");
        for (double c : f.c)
            std::printf(" %.9g", c);
        std::printf("\n  G den  =");
        for (double x : f.den)
            std::printf(" %.9g", x);
        std::printf("\n  X(8 Hz) = %s, X(50 Hz) = %s\n",
                    (num(std::abs(fjad::zl_response(d.plant, f, 8.0, T))) + " /_ " +
                     num(std::arg(fjad::zl_response(d.plant, f, 8.0, T)) * (180.0 / FJA_PI)))
                        .c_str(),
                    (num(std::abs(fjad::zl_response(d.plant, f, 50.0, T))) + " /_ " +
                     num(std::arg(fjad::zl_response(d.plant, f, 50.0, T)) * (180.0 / FJA_PI)))
                        .c_str());
    }
    {
        const fjad::Poly qn =
            fjad::poly_scale(fjad::poly_mul(d.plant.A(), d.q.C()), 1.0 / d.plant.b_sum);
        std::printf("Q P_n^-1 = (A(z) G_Q(z) / B(1)): num =");
        for (double x : qn)
            std::printf(" %.9g", x);
        std::printf("  / G_Q den; |.|(8 Hz) = %.6g N m/rad\n",
                    std::abs(fjad::zl_inverse_response(d.plant, d.q, 8.0, T)));
    }
    std::printf("Declared: transport delay %u ticks, current-loop time constant %g s",
                d.cfg.delay_ticks, d.cfg.current_tau_s);
    if (!d.lag_b3.empty()) {
        std::printf(" (a = %.9g; the torque that acts: B3(z)/B(1) =", d.lag_a);
        for (size_t j = 1; j < d.lag_b3.size(); ++j)
            std::printf(" %.9g z^-%zu", d.lag_b3[j], j);
        std::printf(", over (1 - a z^-1) A(z))");
    }
    std::printf("\n");
    std::printf("\nTrue plant: I_M = %g, C_M = %g, k = %g, current lag %g s, extra delay %u ticks; "
                "torque limit %.4g N m\n",
                su.plants[0].inertia, su.plants[0].damping, su.plants[0].stiffness,
                su.plants[0].current_tau_s, su.plants[0].delay_ticks, su.tau_max_nm);
    std::printf(
        "\nPer case, Z_tau = tau_A/tau_des of the complete discrete loop (tau_A at the tick):\n");
    std::printf("  case      max|z|     stable ||QDelta||inf (at Hz)  (17)   |g|<=8Hz lag<=8Hz  "
                "bw-3dB   peak(at Hz)     |Zd|<=8Hz sat_pred sat_formula\n");
    std::printf("                                                           [dB]     [deg]     "
                "[Hz]     [dB]            [Nm/Nm]   [Hz]     [Hz]\n");
    for (const fjad::CaseResult &r : res) {
        std::printf("  %-9s %.6f  %-6s %8.4f (%6.1f)     %-5s  %7.3f  %7.2f  %7.2f%s %6.2f (%5.1f) "
                    " %8.4f  %7.2f  %7.2f\n",
                    r.name.c_str(), r.max_pole_mag, r.stable ? "yes" : "NO", r.qdelta_inf,
                    r.qdelta_f_hz, (r.qdelta_inf < 1.0 && r.pd_loop_stable) ? "holds" : "FAILS",
                    r.max_gain_db_8hz, r.max_lag_deg_8hz, r.bw_3db_hz, r.bw_beyond ? "+" : " ",
                    r.peak_db, r.peak_hz, r.zd_max_8hz, r.sat_pred_hz, r.sat_formula_hz);
    }
    std::printf("\nMargins per case (linear loop): extra undeclared delay and the slowest current "
                "loop that stay stable\n");
    for (const fjad::CaseResult &r : res) {
        std::printf(
            "  %-9s undeclared delay: %s%d ticks   current-loop time constant: up to %s%.3g ms\n",
            r.name.c_str(), r.delay_margin_ticks >= 8 ? ">= " : "", r.delay_margin_ticks,
            r.current_tau_max_s >= 20e-3 ? ">= " : "", 1e3 * r.current_tau_max_s);
    }
    std::printf(
        "  (Linear: the bandwidth ignores the current limit; sat_pred is where the command for a\n"
        "   %g N m sine first reaches the %.4g N m limit, sat_formula sqrt(tau_max k/(I_M "
        "A))/2pi.)\n",
        a.prm.p3_amplitude_nm, su.tau_max_nm);
    if (a.prm.actuation == SIM_ACTUATION_CIA402) {
        std::printf(
            "\nCiA 402 per-mille command: one unit is %.4g N m at the output; predicted RMS "
            "of tau_A\nfrom its quantisation (error feedback; plain rounding would give):\n",
            fjad::cia402_lsb_nm(a.prm));
        for (const fjad::CaseResult &r : res) {
            std::printf("  %-9s %.3g N m   (rounding %.3g N m)\n", r.name.c_str(),
                        r.quant_tau_rms_nm, r.quant_tau_rms_round_nm);
        }
    }
    std::printf(
        "  ('+': gain never below -3 dB up to Nyquist.  (17) is SUFFICIENT, not necessary: it\n"
        "   needs the PD loop on the true plant stable and then guarantees stability; the\n"
        "   exact test is max|z| of the complete closed loop < 1.  margin = 1 - ||Q Delta||.)\n");
    for (const fjad::CaseResult &r : res) {
        std::printf("  %-9s largest poles:", r.name.c_str());
        for (const cd &p : top(r.poles, 4)) {
            std::printf(" %.6f%+.6fj", p.real(), p.imag());
        }
        std::printf("\n");
    }
    std::printf(
        "\nJoint-angle path (theta_h prescribed, tau_des = 0): Z_H max up to 8 Hz %.4g N m/rad, "
        "Z_H(1 Hz) = %.4g %+.4gj, felt damping at 0.5 Hz %.4g N m s/rad, max|z| %.6f\n",
        jp.zh_max_8hz, jp.zh_1hz_re, jp.zh_1hz_im, jp.damping_equiv_nms, jp.max_pole_mag);
    if (!sweep.empty()) {
        std::printf(
            "\nI_H sweep (Fig. 5; C_H = %g, m g l = %g held): open loop tau_M -> E (continuous)\n",
            su.cases[2].damping, su.cases[2].mgl);
        std::printf("  I_H [kg m^2]  lightly damped pole pair        zero pair                   "
                    "max|z| closed  ||QDelta||\n");
        for (const fjad::SweepPoint &p : sweep) {
            /* the pole pair nearest the zeros: the weakly damped pair of Fig. 5 */
            cd pz = p.pz.poles.empty() ? cd() : p.pz.poles.back();
            cd zz = p.pz.zeros.empty() ? cd() : p.pz.zeros.back();
            if (!p.pz.zeros.empty()) {
                double best = 1e300;
                for (const cd &q : p.pz.poles) {
                    if (std::abs(q - zz) < best && q.imag() >= 0) {
                        best = std::abs(q - zz);
                        pz = q;
                    }
                }
            }
            std::printf("  %10.4g    %10.4f %+10.4fj          %10.4f %+10.4fj     %.9f    %.4f\n",
                        p.ih, pz.real(), pz.imag(), zz.real(), zz.imag(), p.max_pole_mag,
                        p.qdelta_inf);
        }
    }
    std::printf("\nVERDICT: %s - %s\n", verdict.c_str(), reason.c_str());
    return rc;
}
