// SPDX-License-Identifier: Apache-2.0
// fja_ident_fit - fit I_M, C_M, F_c, k (and d_0) from a grounded-joint
// identification log (ident_fit.hpp gives the method).
//
//   fja_ident_fit LOG.csv [--out PARAMS] [--gear-ratio N] [--kt NM_PER_A]
//                 [--current-tau S] [--delay TICKS] [--kernel TICKS] [--vmin RAD_S]
//                 [--skip-faulted]
//
// A log with faulted rows (fault column non-zero: a controller limit
// latched) is refused; with --skip-faulted the fit uses the rows before the
// first faulted one (a latched fault stays set) and says how many it left.
//
// N, K_t and the delay come from the log's comment lines when present,
// else from the defaults of the reference actuator; the options override both.
// The current-loop time constant T_i is fitted, unless --current-tau fixes it;
// the parameter file declares it (ctrl.design.current_tau_s).
// Exit status: 0 done, 1 the fit or a file failed, 2 bad arguments.
#include <cstdlib>
#include <cstring>
#include <exception>
#include <fstream>
#include <iostream>
#include <string>

#include "ident_fit.hpp"

namespace
{

void usage(std::ostream &out)
{
    out << "usage: fja_ident_fit LOG.csv [--out PARAMS] [--gear-ratio N] [--kt NM_PER_A]\n"
           "                     [--current-tau S] [--delay TICKS] [--kernel TICKS] [--vmin "
           "RAD_S]\n"
           "                     [--skip-faulted]\n"
           "Fits I th'' + C th' + F_c sgn(th') + d_0 + k (th - th_h) = N K_t i to a\n"
           "grounded-joint log, with i the command through the current loop\n"
           "T_i i' = u - i (T_i fitted; --current-tau S fixes it instead); prints each\n"
           "parameter with its 95 % interval and writes a parameter file (the firmware's\n"
           "ctrl.design.* names, current_tau_s the loop to declare) with --out.  A log\n"
           "with faulted rows (fault column non-zero) is refused; --skip-faulted fits\n"
           "the rows before the first faulted one instead, with a warning.\n"
           "Exit status: 0 done; 1 the log or the fit failed (unreadable or malformed\n"
           "log, faulted rows, too short or singular), or --out could not be written;\n"
           "2 usage error (unknown option, missing or bad value, no log).\n";
}

bool number(const char *s, double &v)
{
    char *end = nullptr;
    v = std::strtod(s, &end);
    return end != s && *end == '\0';
}

} // namespace

int main(int argc, char **argv)
{
    std::string log_path;
    std::string out_path;
    bool skip_faulted = false;
    struct Override {
        const char *name;
        bool set;
        double value;
    } ov[] = {{"--gear-ratio", false, 0}, {"--kt", false, 0},     {"--current-tau", false, 0},
              {"--delay", false, 0},      {"--kernel", false, 0}, {"--vmin", false, 0}};
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "--help" || a == "-h") {
            usage(std::cout);
            return 0;
        }
        if (a.rfind("--", 0) != 0) {
            if (!log_path.empty()) {
                std::cerr << "fja_ident_fit: more than one log given\n";
                return 2;
            }
            log_path = a;
            continue;
        }
        if (a == "--skip-faulted") {
            skip_faulted = true;
            continue;
        }
        bool takes = a == "--out";
        for (const auto &o : ov) {
            takes = takes || a == o.name;
        }
        if (!takes) {
            std::cerr << "fja_ident_fit: unknown option " << a << " (try --help)\n";
            return 2;
        }
        if (i + 1 >= argc) {
            std::cerr << "fja_ident_fit: option " << a << " needs a value\n";
            return 2;
        }
        const char *v = argv[++i];
        if (a == "--out") {
            out_path = v;
            continue;
        }
        bool known = false;
        for (auto &o : ov) {
            if (a == o.name) {
                known = true;
                if (!number(v, o.value)) {
                    std::cerr << "fja_ident_fit: " << a << ": '" << v << "' is not a number\n";
                    return 2;
                }
                o.set = true;
            }
        }
        if (!known) {
            std::cerr << "fja_ident_fit: unknown option " << a << " (try --help)\n";
            return 2;
        }
    }
    if (log_path.empty()) {
        usage(std::cerr);
        return 2;
    }
    try {
        fja_ident::Log log = fja_ident::read_csv_file(log_path);
        const std::size_t first = fja_ident::first_faulted_row(log);
        if (first < log.t_s.size()) {
            if (!skip_faulted) {
                std::cerr << "fja_ident_fit: " << log_path << ": " << fja_ident::faulted_rows(log)
                          << " of " << log.t_s.size()
                          << " rows are faulted (first at t = " << log.t_s[first]
                          << " s); refusing to fit (--skip-faulted fits the rows before it)\n";
                return 1;
            }
            std::cerr << "fja_ident_fit: warning: " << log_path << ": fitting the " << first
                      << " rows before the first faulted one (t = " << log.t_s[first]
                      << " s), leaving " << log.t_s.size() - first << "\n";
            fja_ident::truncate(log, first);
        }
        fja_ident::Options opt;
        opt.from_meta(log);
        if (ov[0].set)
            opt.gear_ratio = ov[0].value;
        if (ov[1].set)
            opt.torque_constant_nm_a = ov[1].value;
        if (ov[2].set) {
            opt.current_tau_s = ov[2].value;
            opt.fit_current_tau = false;
        }
        if (ov[3].set)
            opt.delay_ticks = static_cast<unsigned>(ov[3].value < 0 ? 0 : ov[3].value);
        if (ov[4].set)
            opt.kernel_half_ticks = static_cast<unsigned>(ov[4].value < 0 ? 0 : ov[4].value);
        if (ov[5].set)
            opt.velocity_min_rad_s = ov[5].value;
        const fja_ident::Result r = fja_ident::fit(log, opt);
        fja_ident::print_report(std::cout, r, opt);
        if (!out_path.empty()) {
            std::ofstream out(out_path);
            fja_ident::write_params(out, r, log_path);
            out.close();
            if (!out) {
                std::cerr << "fja_ident_fit: " << out_path << ": write failed\n";
                return 1;
            }
            std::cout << "  parameter file: " << out_path << "\n";
        }
    } catch (const std::exception &e) {
        std::cerr << "fja_ident_fit: " << e.what() << "\n";
        return 1;
    }
    return 0;
}
