// SPDX-License-Identifier: Apache-2.0
// ident_fit.hpp - least-squares identification of the motor side of the
// actuator from a grounded-joint log (host_sim/sim_ident.h writes one;
// a board's IDENT log has the same columns).
//
// Model (docs/protocols.md; joint locked, th_h constant):
//
//   I th'' + C th' + F_c sgn(th') + d_0 + k (th - th_h) = N K_t i(t)
//
// with i(t) the ACTUAL current: the logged command u_n, held over
// [t_n, t_n+1) (zero-order hold) after delay_ticks ticks, through the
// first-order current loop  T_i i' = u - i  (i(0) = 0).  T_i is fitted
// (fit_current_tau, the default) or given (current_tau_s).
//
// Method: the whole equation is filtered by a smooth, symmetric kernel g of
// half-width L = kernel_half_ticks * T (a zero-phase filter over the whole
// log),
//
//   g(tau) = (1 - (tau/L)^2)^6 for |tau| < L, 0 outside, normalised to unit area,
//
// and since (g*th)'' = g''*th, the derivatives are never taken of the data:
//
//   I (g''*th)(t_n) + C (g'*th)(t_n) + F_c (g*sgn th')(t_n) + d_0
//     + k (g*(th - th_h))(t_n) = N K_t (g*i)(t_n)
//
// is exact for the model, a linear regression in (I, C, F_c, d_0, k).
// The convolutions with th are sums over the samples (the kernel and its
// first five derivatives vanish at +-L).  A sampled sum still differs from
// the integral by the kernel's spectrum at the sampling rate (Poisson
// summation), which for the g'' kernel is multiplied by (2 pi / T)^2 and
// reads as a stiffness error of about I_M times it (3.6 % of k at a 6-tick
// kernel, 0.014 % at 12); the sampled kernels are therefore corrected to
// the continuous kernels' moments (sum g = 1, sum g' tau = -1, sum g'' = 0,
// sum g'' tau^2 / 2 = 1), which removes it.  The convolution with the
// current is evaluated exactly for the
// ZOH-plus-lag current (per tick: u_j times the integral of g over the
// tick, plus (i_j - u_j) times that of g e^{-s/T_i}).  So neither the
// differentiation nor the current-loop lag biases the fit.
//
// The sgn term: (g*sgn th')(t_n) = sgn th' only if the motor does not stop
// or reverse within the kernel's support.  Rows where a local velocity
// estimate (central difference over +-2 ticks) falls below
// velocity_min_rad_s, or changes sign, anywhere within L + 3 ticks of t_n
// are left out.
//
// T_i: the regressors do not depend on it, only the right-hand side
// (g*i) does, so for each T_i the fit of the five is one linear projection
// and T_i is the minimiser of the residual sum of squares over [0,
// current_tau_max_s] (variable projection): a scan of 0 and 31 log-spaced
// points from current_tau_max_s / 1000 brackets it, a golden-section search
// refines it to 1e-4 relative.  A minimum at the bound is refused.  No
// interval is given for T_i.
//
// Confidence intervals: the rows overlap (each uses 2L of data), so the
// residuals are correlated; the covariance of the estimate is the
// heteroscedasticity-and-autocorrelation-consistent (Newey-West, Bartlett
// weights, lag 2 kernel_half_ticks + 1) sandwich
// (X'X)^-1 S (X'X)^-1; the 95 % interval is +-1.96 sigma.
#ifndef FJA_IDENT_FIT_HPP
#define FJA_IDENT_FIT_HPP

#include <array>
#include <cstdint>
#include <iosfwd>
#include <map>
#include <string>
#include <vector>

namespace fja_ident
{

// One grounded-joint log.
struct Log {
    std::vector<double> t_s;
    std::vector<double> theta_m_rad;
    std::vector<double> theta_h_rad;
    std::vector<double> current_cmd_a;
    std::vector<std::uint32_t> fault;        // latched fault bits (0 if no fault column)
    std::map<std::string, std::string> meta; // the "# key = value" lines
};

// The first row with a fault bit set (the log's length if none), how many
// rows have one, and the log cut to its first n rows.
std::size_t first_faulted_row(const Log &log);
std::size_t faulted_rows(const Log &log);
void truncate(Log &log, std::size_t n);

// Read the CSV of sim_ident_write_csv.  Throws std::runtime_error naming
// the line on a malformed file.
Log read_csv(std::istream &in, const std::string &name);
Log read_csv_file(const std::string &path);

struct Options {
    double gear_ratio = 100.0;            // N
    double torque_constant_nm_a = 0.0603; // K_t at the motor
    bool fit_current_tau = true;          // fit T_i; false: T_i = current_tau_s
    double current_tau_s = 2.0e-4;        // T_i when not fitted; 0: ideal current loop
    double current_tau_max_s = 0.01;      // the fit's search bound for T_i
    unsigned delay_ticks = 0;             // extra command delay
    unsigned kernel_half_ticks = 12;      // L / T
    double velocity_min_rad_s = 0.05;     // rows near zero velocity are left out
    // Take gear_ratio, torque_constant_nm_a and delay_ticks from the log's
    // comment lines where present (before the command line).  T_i is not
    // read from the log: it is what the fit finds.
    void from_meta(const Log &log);
};

enum Param { I_M = 0, C_M = 1, F_C = 2, D_0 = 3, K = 4, N_PARAMS = 5 };

struct Result {
    std::array<double, N_PARAMS> value{};
    std::array<double, N_PARAMS> ci95{}; // half-width of the 95 % interval
    std::size_t rows = 0;                // regression rows used
    std::size_t samples = 0;             // log length
    double rms_residual_nm = 0.0;
    double theta_h_mean_rad = 0.0;
    double current_tau_s = 0.0;      // T_i used: fitted, or as given
    bool current_tau_fitted = false; // true when current_tau_s is the fit's
};

const char *param_name(Param p);
const char *param_unit(Param p);

// Fit; throws std::runtime_error when the log is too short, not uniformly
// sampled, or the excitation leaves the regression singular.
Result fit(const Log &log, const Options &opt);

// The readable report.
void print_report(std::ostream &out, const Result &r, const Options &opt);

// The parameter file (fja_sim --params): the controller keys (with
// ctrl.design.current_tau_s, the current loop declared in the design), and the
// plant-side figures as comments.
void write_params(std::ostream &out, const Result &r, const std::string &source);

} // namespace fja_ident

#endif // FJA_IDENT_FIT_HPP
