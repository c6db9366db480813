// SPDX-License-Identifier: Apache-2.0
// ident_fit.cpp - see ident_fit.hpp for the method.
#include "ident_fit.hpp"
#include "fja_math.h"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <istream>
#include <ostream>
#include <sstream>
#include <stdexcept>

namespace fja_ident
{

namespace
{

constexpr int kKernelPower = 6; // g = (1 - u^2)^6

std::string trim(const std::string &s)
{
    const auto b = s.find_first_not_of(" \t\r\n");
    if (b == std::string::npos) {
        return "";
    }
    const auto e = s.find_last_not_of(" \t\r\n");
    return s.substr(b, e - b + 1);
}

double parse_double(const std::string &s, const std::string &where)
{
    std::size_t used = 0;
    double v = 0.0;
    try {
        v = std::stod(s, &used);
    } catch (const std::exception &) {
        throw std::runtime_error(where + ": '" + s + "' is not a number");
    }
    if (trim(s.substr(used)) != "" || !std::isfinite(v)) {
        throw std::runtime_error(where + ": '" + s + "' is not a finite number");
    }
    return v;
}

// Kernel and its derivatives at tau (half-width L), unnormalised.
double g0(double tau, double L)
{
    const double u = tau / L;
    if (std::fabs(u) >= 1.0) {
        return 0.0;
    }
    return std::pow(1.0 - u * u, kKernelPower);
}

double g1(double tau, double L)
{
    const double u = tau / L;
    if (std::fabs(u) >= 1.0) {
        return 0.0;
    }
    const double m = kKernelPower;
    return m * std::pow(1.0 - u * u, m - 1) * (-2.0 * u) / L;
}

double g2(double tau, double L)
{
    const double u = tau / L;
    if (std::fabs(u) >= 1.0) {
        return 0.0;
    }
    const double m = kKernelPower;
    const double w = 1.0 - u * u;
    return (m * (m - 1) * std::pow(w, m - 2) * 4.0 * u * u - 2.0 * m * std::pow(w, m - 1)) /
           (L * L);
}

// Composite Simpson of f over [a, b] with n (even) intervals.
template <typename F> double simpson(F f, double a, double b, int n)
{
    const double h = (b - a) / n;
    double s = f(a) + f(b);
    for (int j = 1; j < n; ++j) {
        s += f(a + j * h) * ((j % 2) != 0 ? 4.0 : 2.0);
    }
    return s * h / 3.0;
}

} // namespace

const char *param_name(Param p)
{
    switch (p) {
    case I_M:
        return "I_M";
    case C_M:
        return "C_M";
    case F_C:
        return "F_c";
    case D_0:
        return "d_0";
    case K:
        return "k";
    default:
        return "?";
    }
}

const char *param_unit(Param p)
{
    switch (p) {
    case I_M:
        return "kg m^2";
    case C_M:
        return "N m s/rad";
    case F_C:
        return "N m";
    case D_0:
        return "N m";
    case K:
        return "N m/rad";
    default:
        return "";
    }
}

Log read_csv(std::istream &in, const std::string &name)
{
    Log log;
    std::string line;
    int lineno = 0;
    bool header = false;
    int col_t = -1, col_m = -1, col_h = -1, col_i = -1, col_f = -1;
    std::size_t ncols = 0;
    while (std::getline(in, line)) {
        ++lineno;
        const std::string where = name + ":" + std::to_string(lineno);
        const std::string s = trim(line);
        if (s.empty()) {
            continue;
        }
        if (s[0] == '#') {
            const auto eq = s.find('=');
            if (eq != std::string::npos) {
                log.meta[trim(s.substr(1, eq - 1))] = trim(s.substr(eq + 1));
            }
            continue;
        }
        std::vector<std::string> f;
        std::stringstream ss(s);
        std::string cell;
        while (std::getline(ss, cell, ',')) {
            f.push_back(trim(cell));
        }
        if (!header) {
            for (std::size_t c = 0; c < f.size(); ++c) {
                const int ci = static_cast<int>(c);
                if (f[c] == "t_s")
                    col_t = ci;
                if (f[c] == "theta_m_rad")
                    col_m = ci;
                if (f[c] == "theta_h_rad")
                    col_h = ci;
                if (f[c] == "current_cmd_a")
                    col_i = ci;
                if (f[c] == "fault")
                    col_f = ci;
            }
            if (col_t < 0 || col_m < 0 || col_h < 0 || col_i < 0) {
                throw std::runtime_error(
                    where + ": header must name t_s, theta_m_rad, theta_h_rad, current_cmd_a");
            }
            ncols = f.size();
            header = true;
            continue;
        }
        if (f.size() != ncols) {
            throw std::runtime_error(where + ": expected " + std::to_string(ncols) +
                                     " columns, found " + std::to_string(f.size()));
        }
        log.t_s.push_back(parse_double(f[static_cast<std::size_t>(col_t)], where));
        log.theta_m_rad.push_back(parse_double(f[static_cast<std::size_t>(col_m)], where));
        log.theta_h_rad.push_back(parse_double(f[static_cast<std::size_t>(col_h)], where));
        log.current_cmd_a.push_back(parse_double(f[static_cast<std::size_t>(col_i)], where));
        double fault = 0.0;
        if (col_f >= 0) {
            fault = parse_double(f[static_cast<std::size_t>(col_f)], where);
            if (!(fault >= 0.0 && fault <= 4294967295.0 && fault == std::floor(fault))) {
                throw std::runtime_error(where + ": fault is not a bit mask");
            }
        }
        log.fault.push_back(static_cast<std::uint32_t>(fault));
    }
    if (!header) {
        throw std::runtime_error(name + ": no header line");
    }
    return log;
}

std::size_t first_faulted_row(const Log &log)
{
    for (std::size_t n = 0; n < log.fault.size(); ++n) {
        if (log.fault[n] != 0u) {
            return n;
        }
    }
    return log.t_s.size();
}

std::size_t faulted_rows(const Log &log)
{
    std::size_t k = 0;
    for (const std::uint32_t f : log.fault) {
        k += f != 0u ? 1u : 0u;
    }
    return k;
}

void truncate(Log &log, std::size_t n)
{
    for (auto *v : {&log.t_s, &log.theta_m_rad, &log.theta_h_rad, &log.current_cmd_a}) {
        v->resize(std::min(n, v->size()));
    }
    log.fault.resize(std::min(n, log.fault.size()));
}

Log read_csv_file(const std::string &path)
{
    std::ifstream in(path);
    if (!in) {
        throw std::runtime_error(path + ": cannot open");
    }
    return read_csv(in, path);
}

void Options::from_meta(const Log &log)
{
    auto get = [&](const char *key, double &dst) {
        const auto it = log.meta.find(key);
        if (it != log.meta.end()) {
            dst = parse_double(it->second, std::string("log key ") + key);
        }
    };
    get("gear_ratio", gear_ratio);
    get("torque_constant_nm_a", torque_constant_nm_a);
    double d = delay_ticks;
    get("delay_ticks", d);
    delay_ticks = static_cast<unsigned>(std::lround(std::max(0.0, d)));
}

namespace
{

// Everything of the regression that does not depend on T_i: the sampled
// kernels, the delayed command, the rows kept and their left-hand sides.
struct Regression {
    double T = 0.0;              // tick, s
    double L = 0.0;              // kernel half-width, s
    double c = 0.0;              // 1 / kernel area
    int W = 0;                   // kernel half-width, ticks
    std::vector<double> u;       // command held over each tick, after the delay
    std::vector<std::size_t> at; // the log row of each regression row
    Eigen::MatrixXd X;           // the rows (I_M, C_M, F_c, d_0, k)
};

Regression build_regression(const Log &log, const Options &opt)
{
    const std::size_t n = log.t_s.size();
    const int W = static_cast<int>(opt.kernel_half_ticks);
    if (W < 3 || W > 1000) {
        throw std::runtime_error("kernel half-width must be 3..1000 ticks");
    }
    if (!(opt.gear_ratio > 0.0) || !(opt.torque_constant_nm_a > 0.0) ||
        !(opt.current_tau_s >= 0.0) || !(opt.velocity_min_rad_s >= 0.0) ||
        !(opt.current_tau_max_s > 0.0 && opt.current_tau_max_s <= 1.0)) {
        throw std::runtime_error("gear ratio and torque constant must be > 0, T_i >= 0, the "
                                 "T_i search bound in (0, 1] s");
    }
    if (n < static_cast<std::size_t>(20 * W + 20)) {
        throw std::runtime_error("log too short: " + std::to_string(n) + " samples");
    }
    const double T = (log.t_s.back() - log.t_s.front()) / static_cast<double>(n - 1);
    for (std::size_t j = 1; j < n; ++j) {
        if (std::fabs(log.t_s[j] - log.t_s[j - 1] - T) > 0.01 * T) {
            throw std::runtime_error("log not uniformly sampled at row " + std::to_string(j));
        }
    }
    Regression g;
    g.T = T;
    g.W = W;
    g.L = W * T;
    const double L = g.L;

    // Kernels: index d + W for offset d = n - m in [-W, W] ticks.
    const double area = simpson([&](double s) { return g0(s, L); }, -L, L, 4096);
    const double c = 1.0 / area;
    g.c = c;
    std::vector<double> k0(2 * W + 1), k1(2 * W + 1), k2(2 * W + 1);
    for (int d = -W; d <= W; ++d) {
        const double tau = d * T;
        k0[static_cast<std::size_t>(d + W)] = c * g0(tau, L) * T;
        k1[static_cast<std::size_t>(d + W)] = c * g1(tau, L) * T;
        k2[static_cast<std::size_t>(d + W)] = c * g2(tau, L) * T;
    }
    // Sampling correction.  A sum over samples differs from the integral by
    // the kernel's spectrum at multiples of the sampling rate (Poisson
    // summation); at low frequency that error is a constant times the
    // signal, and for the g'' kernel it is multiplied by (2 pi / T)^2, so it
    // reads as a stiffness error of I_M times it (-0.028 N m/rad of 200 at
    // 12 ticks, 3.6 % at 6).  Imposing the continuous kernels' moments on the
    // sampled ones removes it: sum k0 = 1, sum k1 tau = -1, sum k2 = 0,
    // sum k2 tau^2 / 2 = 1.
    {
        double s0 = 0.0, m1 = 0.0;
        for (int d = -W; d <= W; ++d) {
            s0 += k0[static_cast<std::size_t>(d + W)];
            m1 += k1[static_cast<std::size_t>(d + W)] * d * T;
        }
        double s2 = 0.0;
        for (int d = -W; d <= W; ++d) {
            const auto idx = static_cast<std::size_t>(d + W);
            k0[idx] /= s0;
            k1[idx] *= -1.0 / m1;
            s2 += k2[idx];
        }
        double m2 = 0.0;
        for (int d = -W; d <= W; ++d) {
            const auto idx = static_cast<std::size_t>(d + W);
            k2[idx] -= s2 * k0[idx];
            m2 += k2[idx] * 0.5 * (d * T) * (d * T);
        }
        for (double &v : k2) {
            v /= m2;
        }
    }

    // The command held over each tick, after the delay.
    g.u.assign(n, 0.0);
    for (std::size_t j = 0; j < n; ++j) {
        g.u[j] = j >= opt.delay_ticks ? log.current_cmd_a[j - opt.delay_ticks] : 0.0;
    }

    // Local velocity (central difference over +-2 ticks) for the sgn term.
    std::vector<int> sgn(n, 0); // +1 / -1 when clearly moving, 0 otherwise
    for (std::size_t m = 2; m + 2 < n; ++m) {
        const double v = (log.theta_m_rad[m + 2] - log.theta_m_rad[m - 2]) / (4.0 * T);
        if (std::fabs(v) >= opt.velocity_min_rad_s && v != 0.0) {
            sgn[m] = v > 0.0 ? 1 : -1;
        }
    }
    std::vector<int> pos(n + 1, 0), neg(n + 1, 0); // prefix counts
    for (std::size_t m = 0; m < n; ++m) {
        pos[m + 1] = pos[m] + (sgn[m] > 0 ? 1 : 0);
        neg[m + 1] = neg[m] + (sgn[m] < 0 ? 1 : 0);
    }

    const int guard = W + 3;
    std::vector<std::array<double, N_PARAMS>> rows;
    for (std::size_t r = static_cast<std::size_t>(guard);
         r + static_cast<std::size_t>(guard) + 1 < n; ++r) {
        const std::size_t lo = r - static_cast<std::size_t>(guard);
        const std::size_t hi = r + static_cast<std::size_t>(guard) + 1; // exclusive
        const int span = static_cast<int>(hi - lo);
        int s = 0;
        if (pos[hi] - pos[lo] == span) {
            s = 1;
        } else if (neg[hi] - neg[lo] == span) {
            s = -1;
        } else {
            continue;
        }
        double f0 = 0.0, f1 = 0.0, f2 = 0.0;
        for (int d = -W; d <= W; ++d) {
            const std::size_t m = static_cast<std::size_t>(static_cast<long>(r) - d);
            const auto kd = static_cast<std::size_t>(d + W);
            const double th = log.theta_m_rad[m];
            f0 += k0[kd] * (th - log.theta_h_rad[m]);
            f1 += k1[kd] * th;
            f2 += k2[kd] * th;
        }
        rows.push_back({f2, f1, static_cast<double>(s), 1.0, f0});
        g.at.push_back(r);
    }
    const std::size_t nr = rows.size();
    if (nr < 50 * N_PARAMS) {
        throw std::runtime_error("only " + std::to_string(nr) +
                                 " rows away from zero velocity: the excitation is too poor");
    }
    g.X.resize(static_cast<Eigen::Index>(nr), N_PARAMS);
    for (std::size_t r = 0; r < nr; ++r) {
        for (int p = 0; p < N_PARAMS; ++p) {
            g.X(static_cast<Eigen::Index>(r), p) = rows[r][static_cast<std::size_t>(p)];
        }
    }
    return g;
}

// The right-hand side N K_t (g*i)(t_n) of every row for a current loop of
// T_i.  The convolution with the current is exact for the ZOH-plus-lag
// current: offset d = n - j in [-W, W + 1]; the tick j covers
// tau = d T - sigma, sigma in [0, T].
Eigen::VectorXd current_side(const Regression &g, double Ti, double NKt)
{
    const int W = g.W;
    const double T = g.T, L = g.L, c = g.c;
    std::vector<double> kg(2 * W + 2), ke(2 * W + 2);
    for (int d = -W; d <= W + 1; ++d) {
        const auto idx = static_cast<std::size_t>(d + W);
        kg[idx] = c * simpson([&](double s) { return g0(d * T - s, L); }, 0.0, T, 256);
        ke[idx] = Ti > 0.0
                      ? c * simpson([&](double s) { return g0(d * T - s, L) * std::exp(-s / Ti); },
                                    0.0, T, 256)
                      : 0.0;
    }
    // Actual current at each tick start.
    const std::size_t n = g.u.size();
    std::vector<double> i0(n + 1, 0.0);
    const double decay = Ti > 0.0 ? std::exp(-T / Ti) : 0.0;
    for (std::size_t j = 0; j < n; ++j) {
        i0[j + 1] = g.u[j] + (i0[j] - g.u[j]) * decay;
    }
    Eigen::VectorXd y(static_cast<Eigen::Index>(g.at.size()));
    for (std::size_t q = 0; q < g.at.size(); ++q) {
        const std::size_t r = g.at[q];
        double gi = 0.0;
        for (int d = -W; d <= W + 1; ++d) {
            const std::size_t j = static_cast<std::size_t>(static_cast<long>(r) - d);
            const auto kd = static_cast<std::size_t>(d + W);
            gi += kg[kd] * g.u[j] + ke[kd] * (i0[j] - g.u[j]);
        }
        y(static_cast<Eigen::Index>(q)) = NKt * gi;
    }
    return y;
}

} // namespace

Result fit(const Log &log, const Options &opt)
{
    const Regression g = build_regression(log, opt);
    const Eigen::MatrixXd &X = g.X;
    const std::size_t nr = g.at.size();
    const double NKt = opt.gear_ratio * opt.torque_constant_nm_a;

    // Column scaling keeps the problem well conditioned (I ~ 0.1, k ~ 200).
    Eigen::VectorXd scale = X.colwise().norm().transpose();
    for (int p = 0; p < N_PARAMS; ++p) {
        if (!(scale(p) > 0.0)) {
            throw std::runtime_error(std::string("regressor of ") +
                                     param_name(static_cast<Param>(p)) +
                                     " is zero: the excitation is too poor");
        }
    }
    const Eigen::MatrixXd Xs = X * scale.cwiseInverse().asDiagonal();
    Eigen::JacobiSVD<Eigen::MatrixXd> svd(Xs, Eigen::ComputeThinU | Eigen::ComputeThinV);
    const Eigen::VectorXd sv = svd.singularValues();
    if (!(sv(N_PARAMS - 1) > 1.0e-8 * sv(0))) {
        throw std::runtime_error("the regression is singular: the excitation is too poor");
    }

    // The current-loop time constant: the regressors do not depend on it,
    // only the right-hand side does, so for each T_i the linear fit is one
    // projection, and T_i is the minimiser of the residual sum of squares
    // (variable projection).  A coarse scan (0 and log-spaced points up to
    // the bound) brackets the minimum, a golden-section search refines it.
    double Ti = opt.current_tau_s;
    if (opt.fit_current_tau) {
        auto rss = [&](double t) {
            const Eigen::VectorXd yt = current_side(g, t, NKt);
            return (yt - Xs * svd.solve(yt)).squaredNorm();
        };
        const double t_max = opt.current_tau_max_s;
        const double t_min = 1.0e-3 * t_max;
        constexpr int kScan = 31;
        std::array<double, kScan + 1> ts{};
        std::array<double, kScan + 1> fs{};
        ts[0] = 0.0;
        for (int q = 0; q < kScan; ++q) {
            ts[static_cast<std::size_t>(q + 1)] =
                t_min * std::pow(t_max / t_min, static_cast<double>(q) / (kScan - 1));
        }
        std::size_t best = 0;
        for (std::size_t q = 0; q < ts.size(); ++q) {
            fs[q] = rss(ts[q]);
            if (fs[q] < fs[best]) {
                best = q;
            }
        }
        if (best + 1 == ts.size()) {
            throw std::runtime_error("the current-loop time constant is at the search bound (" +
                                     std::to_string(t_max) +
                                     " s): not identified (--current-tau fixes it)");
        }
        double a = best == 0 ? 0.0 : ts[best - 1];
        double b = ts[best + 1];
        const double phi = 0.5 * (std::sqrt(5.0) - 1.0);
        double x1 = b - phi * (b - a), x2 = a + phi * (b - a);
        double f1 = rss(x1), f2 = rss(x2);
        while (b - a > 1.0e-4 * b) {
            if (f1 < f2) {
                b = x2;
                x2 = x1;
                f2 = f1;
                x1 = b - phi * (b - a);
                f1 = rss(x1);
            } else {
                a = x1;
                x1 = x2;
                f1 = f2;
                x2 = a + phi * (b - a);
                f2 = rss(x2);
            }
        }
        Ti = 0.5 * (a + b);
    }

    const Eigen::VectorXd y = current_side(g, Ti, NKt);
    const Eigen::VectorXd bs = svd.solve(y);
    const Eigen::VectorXd b = bs.cwiseQuotient(scale);
    const Eigen::VectorXd e = y - X * b;

    // Newey-West covariance in the scaled coordinates.
    const int W = g.W;
    const std::vector<std::size_t> &at = g.at;
    const Eigen::MatrixXd V = svd.matrixV();
    const Eigen::VectorXd inv_s2 = sv.cwiseProduct(sv).cwiseInverse();
    const Eigen::MatrixXd XtX_inv = V * inv_s2.asDiagonal() * V.transpose();
    const std::size_t lag = static_cast<std::size_t>(2 * W + 1);
    Eigen::MatrixXd S = Eigen::MatrixXd::Zero(N_PARAMS, N_PARAMS);
    for (std::size_t r = 0; r < nr; ++r) {
        const Eigen::VectorXd xr = Xs.row(static_cast<Eigen::Index>(r)).transpose();
        const double er = e(static_cast<Eigen::Index>(r));
        S += er * er * xr * xr.transpose();
        for (std::size_t q = r + 1; q < nr && at[q] - at[r] <= lag; ++q) {
            const double w =
                1.0 - static_cast<double>(at[q] - at[r]) / static_cast<double>(lag + 1);
            const Eigen::VectorXd xq = Xs.row(static_cast<Eigen::Index>(q)).transpose();
            const Eigen::MatrixXd xxt = xr * xq.transpose();
            S += w * er * e(static_cast<Eigen::Index>(q)) * (xxt + xxt.transpose());
        }
    }
    const Eigen::MatrixXd cov_s = XtX_inv * S * XtX_inv;

    Result res;
    for (int p = 0; p < N_PARAMS; ++p) {
        res.value[static_cast<std::size_t>(p)] = b(p);
        res.ci95[static_cast<std::size_t>(p)] =
            1.96 * std::sqrt(std::max(0.0, cov_s(p, p))) / scale(p);
    }
    res.rows = nr;
    res.samples = log.t_s.size();
    res.rms_residual_nm = std::sqrt(e.squaredNorm() / static_cast<double>(nr));
    double th_h_mean = 0.0;
    for (double v : log.theta_h_rad) {
        th_h_mean += v;
    }
    res.theta_h_mean_rad = th_h_mean / static_cast<double>(log.t_s.size());
    res.current_tau_s = Ti;
    res.current_tau_fitted = opt.fit_current_tau;
    return res;
}

void print_report(std::ostream &out, const Result &r, const Options &opt)
{
    out << "fja_ident_fit: grounded-joint identification, " << r.rows << " of " << r.samples
        << " samples used (kernel half-width " << opt.kernel_half_ticks
        << " ticks, |velocity| >= " << opt.velocity_min_rad_s << " rad/s)\n";
    out << "  known: N = " << opt.gear_ratio << ", K_t = " << opt.torque_constant_nm_a
        << " N m/A, delay " << opt.delay_ticks << " ticks\n";
    out << "  current loop T_i = " << std::setprecision(6) << r.current_tau_s << " s"
        << (r.current_tau_fitted ? " (fitted)" : " (given)") << "\n";
    for (int p = 0; p < N_PARAMS; ++p) {
        const auto i = static_cast<std::size_t>(p);
        const double rel = r.value[i] != 0.0 ? 100.0 * r.ci95[i] / std::fabs(r.value[i]) : 0.0;
        out << "  " << std::left << std::setw(4) << param_name(static_cast<Param>(p)) << " = "
            << std::right << std::setw(12) << std::setprecision(6) << r.value[i] << "  +- "
            << std::setw(10) << std::setprecision(3) << r.ci95[i] << " (95 %, "
            << std::setprecision(2) << rel << " %)  " << param_unit(static_cast<Param>(p))
            << (p == D_0 ? "  (nuisance: also absorbs k times any motor-encoder zero offset)" : "")
            << "\n";
    }
    const double wn = std::sqrt(r.value[K] / r.value[I_M]);
    out << std::setprecision(6) << "  natural frequency sqrt(k / I_M) = " << wn / FJA_TWO_PI
        << " Hz, damping ratio " << r.value[C_M] / (2.0 * std::sqrt(r.value[K] * r.value[I_M]))
        << "; rms residual " << std::setprecision(3) << r.rms_residual_nm << " N m\n";
}

void write_params(std::ostream &out, const Result &r, const std::string &source)
{
    out << std::setprecision(9);
    out << "# fja_ident_fit: identified from " << source << " (" << r.rows
        << " regression rows); 95 % half-widths after each value\n";
    out << "# controller design: the firmware's parameters (fja_node --params, fja_can params "
           "load, fja_sim --params)\n";
    out << "ctrl.design.inertia_kgm2 = " << r.value[I_M] << "  # +- " << r.ci95[I_M] << "\n";
    out << "ctrl.design.damping_nms_rad = " << r.value[C_M] << "  # +- " << r.ci95[C_M] << "\n";
    out << "ctrl.design.stiffness_nm_rad = " << r.value[K] << "  # +- " << r.ci95[K] << "\n";
    out << "ctrl.design.current_tau_s = " << r.current_tau_s
        << (r.current_tau_fitted ? "  # fitted" : "  # given, not fitted") << "\n";
    out << "# plant side, the simulator's plant_* keys (not firmware parameters; uncomment "
           "to simulate this actuator)\n";
    out << "# plant_coulomb_nm = " << r.value[F_C] << "  # +- " << r.ci95[F_C] << "\n";
    out << "# plant_load_torque_nm = " << r.value[D_0] << "  # +- " << r.ci95[D_0] << "\n";
    out << "# plant_inertia_kgm2 = " << r.value[I_M] << "\n";
    out << "# plant_damping_nms_rad = " << r.value[C_M] << "\n";
    out << "# plant_stiffness_nm_rad = " << r.value[K] << "\n";
}

} // namespace fja_ident
