// SPDX-License-Identifier: Apache-2.0
/*
 * sim_analysis.c - fits, DFT and bandwidth (see sim_analysis.h).
 */
#include "sim_analysis.h"

#include <math.h>

#include "fja_math.h"

static double sgn(double x)
{
    return (x > 0.0) - (x < 0.0);
}

/* Solve the 3x3 system m x = b in place; FJA_ERR_RANGE when singular. */
static int solve3(double m[3][3], double b[3], double x[3])
{
    double scale = 0.0;
    for (int r = 0; r < 3; ++r) {
        for (int c = 0; c < 3; ++c) {
            scale = fmax(scale, fabs(m[r][c]));
        }
    }
    for (int col = 0; col < 3; ++col) {
        int piv = col;
        for (int r = col + 1; r < 3; ++r) {
            if (fabs(m[r][col]) > fabs(m[piv][col])) {
                piv = r;
            }
        }
        if (!(fabs(m[piv][col]) > 1e-12 * scale)) {
            return FJA_ERR_RANGE;
        }
        for (int c = 0; c < 3; ++c) {
            const double t = m[col][c];
            m[col][c] = m[piv][c];
            m[piv][c] = t;
        }
        const double tb = b[col];
        b[col] = b[piv];
        b[piv] = tb;
        for (int r = col + 1; r < 3; ++r) {
            const double f = m[r][col] / m[col][col];
            for (int c = col; c < 3; ++c) {
                m[r][c] -= f * m[col][c];
            }
            b[r] -= f * b[col];
        }
    }
    for (int r = 2; r >= 0; --r) {
        double s = b[r];
        for (int c = r + 1; c < 3; ++c) {
            s -= m[r][c] * x[c];
        }
        x[r] = s / m[r][r];
    }
    return FJA_OK;
}

int sim_fit_impedance(const double *omega, const double *tau, size_t n, double a[3])
{
    if (n < 3u) {
        return FJA_ERR_RANGE;
    }
    double m[3][3] = {{0.0}};
    double b[3] = {0.0};
    for (size_t i = 0; i < n; ++i) {
        const double phi[3] = {1.0, sgn(omega[i]), omega[i]};
        for (int r = 0; r < 3; ++r) {
            for (int c = 0; c < 3; ++c) {
                m[r][c] += phi[r] * phi[c];
            }
            b[r] += phi[r] * tau[i];
        }
    }
    /* The regressors have very different scales only if omega does: fine
     * for the protocol's 0.1 .. 2 rad/s; partial pivoting covers the rest. */
    return solve3(m, b, a);
}

int sim_fit_line(const double *x, const double *y, size_t n, double *slope, double *offset,
                 double *r2)
{
    if (n < 2u) {
        return FJA_ERR_RANGE;
    }
    double mx = 0.0;
    double my = 0.0;
    for (size_t i = 0; i < n; ++i) {
        mx += x[i];
        my += y[i];
    }
    mx /= (double)n;
    my /= (double)n;
    double sxx = 0.0;
    double sxy = 0.0;
    double syy = 0.0;
    for (size_t i = 0; i < n; ++i) {
        sxx += (x[i] - mx) * (x[i] - mx);
        sxy += (x[i] - mx) * (y[i] - my);
        syy += (y[i] - my) * (y[i] - my);
    }
    if (!(sxx > 0.0)) {
        return FJA_ERR_RANGE;
    }
    *slope = sxy / sxx;
    *offset = my - *slope * mx;
    if (r2 != NULL) {
        double ss_res = 0.0;
        for (size_t i = 0; i < n; ++i) {
            const double e = y[i] - (*slope * x[i] + *offset);
            ss_res += e * e;
        }
        *r2 = syy > 0.0 ? 1.0 - ss_res / syy : 1.0;
    }
    return FJA_OK;
}

void sim_dft_start(sim_dft_t *d, double f_hz)
{
    *d = (sim_dft_t){.w_rad_s = FJA_TWO_PI * f_hz};
}

void sim_dft_add(sim_dft_t *d, double t_s, double out, double ref)
{
    const double c = cos(d->w_rad_s * t_s);
    const double s = sin(d->w_rad_s * t_s);
    d->out_re += out * c;
    d->out_im -= out * s;
    d->ref_re += ref * c;
    d->ref_im -= ref * s;
    d->n++;
}

void sim_dft_result(const sim_dft_t *d, double *gain_db, double *phase_deg)
{
    /* out / ref as complex numbers */
    const double den = d->ref_re * d->ref_re + d->ref_im * d->ref_im;
    const double re = (d->out_re * d->ref_re + d->out_im * d->ref_im) / den;
    const double im = (d->out_im * d->ref_re - d->out_re * d->ref_im) / den;
    *gain_db = 20.0 * log10(hypot(re, im));
    *phase_deg = atan2(im, re) * 180.0 / FJA_PI;
}

double sim_dft_out_amplitude(const sim_dft_t *d)
{
    return d->n > 0u ? 2.0 * hypot(d->out_re, d->out_im) / (double)d->n : 0.0;
}

double sim_bw_3db_hz(const double *f_hz, const double *gain_db, size_t n, bool *beyond)
{
    *beyond = false;
    for (size_t i = 0; i < n; ++i) {
        if (gain_db[i] < -3.0) {
            if (i == 0u) {
                return f_hz[0];
            }
            const double g0 = gain_db[i - 1u];
            const double g1 = gain_db[i];
            const double l0 = log(f_hz[i - 1u]);
            const double l1 = log(f_hz[i]);
            const double frac = (-3.0 - g0) / (g1 - g0);
            return exp(l0 + frac * (l1 - l0));
        }
    }
    *beyond = true;
    return n > 0u ? f_hz[n - 1u] : (double)NAN;
}

void sim_unwrap_deg(double *phase_deg, size_t n)
{
    for (size_t i = 1; i < n; ++i) {
        while (phase_deg[i] - phase_deg[i - 1u] > 180.0) {
            phase_deg[i] -= 360.0;
        }
        while (phase_deg[i] - phase_deg[i - 1u] < -180.0) {
            phase_deg[i] += 360.0;
        }
    }
}
