// fja_ident_fit - fit I_M, C_M, F_c, k (and d_0) from a grounded-joint
// identification log (ident_fit.hpp gives the method).
//
//   fja_ident_fit LOG.csv [--out PARAMS] [--gear-ratio N] [--kt NM_PER_A]
//                 [--current-tau S] [--delay TICKS] [--kernel TICKS] [--vmin RAD_S]
//
// N, K_t, T_i and the delay come from the log's comment lines when present,
// else from the defaults of the reference actuator; the options override both.
// Exit status: 0 done, 1 the fit or a file failed, 2 bad arguments.
#include <cstdlib>
#include <cstring>
#include <exception>
#include <fstream>
#include <iostream>
#include <string>

#include "ident_fit.hpp"

namespace {

void usage(std::ostream &out)
{
    out << "usage: fja_ident_fit LOG.csv [--out PARAMS] [--gear-ratio N] [--kt NM_PER_A]\n"
           "                     [--current-tau S] [--delay TICKS] [--kernel TICKS] [--vmin RAD_S]\n"
           "Fits I th'' + C th' + F_c sgn(th') + d_0 + k (th - th_h) = N K_t i to a\n"
           "grounded-joint log; prints each parameter with its 95 % interval and\n"
           "writes a parameter file (ctrl_* keys) with --out.\n";
}

bool number(const char *s, double &v)
{
    char *end = nullptr;
    v = std::strtod(s, &end);
    return end != s && *end == '\0';
}

}  // namespace

int main(int argc, char **argv)
{
    std::string log_path;
    std::string out_path;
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
        if (i + 1 >= argc) {
            std::cerr << "fja_ident_fit: " << a << " needs a value\n";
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
        const fja_ident::Log log = fja_ident::read_csv_file(log_path);
        fja_ident::Options opt;
        opt.from_meta(log);
        if (ov[0].set) opt.gear_ratio = ov[0].value;
        if (ov[1].set) opt.torque_constant_nm_a = ov[1].value;
        if (ov[2].set) opt.current_tau_s = ov[2].value;
        if (ov[3].set) opt.delay_ticks = static_cast<unsigned>(ov[3].value < 0 ? 0 : ov[3].value);
        if (ov[4].set) opt.kernel_half_ticks = static_cast<unsigned>(ov[4].value < 0 ? 0 : ov[4].value);
        if (ov[5].set) opt.velocity_min_rad_s = ov[5].value;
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
