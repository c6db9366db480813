/*
 * sim_plant_swing_span.c - swinging joint, exact integrator: one span with its gravity collocation.
 */
#include "sim_plant_swing.h"

/*
 * Gravity reference: th_r, sin th_r, cos th_r, and the Taylor coefficients
 * of th - sin th about th_r,
 *   th - sin th = sum_k t_k d^k, d = th - th_r,
 *   t_0 = th_r - sin th_r, t_1 = 1 - cos th_r, t_k = -sin^(k)(th_r) / k!,
 * free of cancellation for small angles.  Truncated by |d|: degree 7 to
 * 1e-2, 9 to 3e-2, 11 to 0.1 (remainders below 3e-21); libm beyond.
 */
void plant_sw_ref_set(sw_ref_t *r, double th, double s, double c)
{
    r->th = th;
    r->s = s;
    r->c = c;
    r->t[0] = th - s;
    r->t[1] = 1.0 - c;
    r->t[2] = s * (1.0 / 2.0);
    r->t[3] = c * (1.0 / 6.0);
    r->t[4] = s * (-1.0 / 24.0);
    r->t[5] = c * (-1.0 / 120.0);
    r->t[6] = s * (1.0 / 720.0);
    r->t[7] = c * (1.0 / 5040.0);
    r->t[8] = s * (-1.0 / 40320.0);
    r->t[9] = c * (-1.0 / 362880.0);
    r->t[10] = s * (1.0 / 3628800.0);
    r->t[11] = c * (1.0 / 39916800.0);
}


/*
 * Advance over one span: v holds the state and the inputs (columns
 * SIM_SW_TH_M .. SIM_SW_U_HC); the gravity corrections n_0 .. n_3 at the
 * nodes are found here and left in v.  n_0 is exact (th_h at the start);
 * th_h at nodes 1..3 is linear in n_1..n_3 with coefficients of about
 * L^2 / (2 I_H), so the fixed point n_i = mgl (th_i - sin th_i) contracts
 * by at most sp->rho per round (2 mgl L^2 / I_H or so: below 3e-4 for the
 * P3 joints over a tick).  It stops when the contraction bound puts the
 * nodes within SW_TOL_RAD of the fixed point, or when the observed rate of
 * contraction does; with the last tick's cubic extrapolated as the start
 * (guess) one round is typical.  Returns false when it did not stop within
 * max_rounds (the result is then the last iterate).
 */
bool plant_swing_span(const sim_plant_t *p, const sim_swing_span_t *sp, const sw_ref_t *ref,
                       const double *guess, int max_rounds, double v[SIM_SW_ROW], sim_x_t *x1)
{
    const double mgl = p->cfg.human.mgl_nm;
    bool settled = true;
    const double th0 = v[SIM_SW_TH_H];
    const double n0 = mgl > 0.0 ? mgl * th_minus_sin(ref, th0) : 0.0;
    v[SIM_SW_N0] = n0;
    /* the end state without n_1..n_3, while the gravity is being solved */
    double e8[4];
    for (int r = 0; r < 4; ++r) {
        e8[r] = sw_dot8(sp->end[r], v);
    }
    double n[3] = {n0, n0, n0};
    if (mgl > 0.0) {
        const double *r[3] = {sp->th_node[0], sp->th_node[1], sp->end[SIM_SW_TH_H]};
        const double a[3] = {sw_dot8(r[0], v), sw_dot8(r[1], v), e8[SIM_SW_TH_H]};
        double th[3];
        if (guess != NULL) {
            n[0] = guess[0];
            n[1] = guess[1];
            n[2] = guess[2];
        }
        for (int i = 0; i < 3; ++i) {
            th[i] = a[i] + r[i][SIM_SW_N0 + 1] * n[0] + r[i][SIM_SW_N0 + 2] * n[1] +
                    r[i][SIM_SW_N0 + 3] * n[2];
        }
        /* n -> mgl (th(n) - sin th(n)) is a contraction with constant rho
         * = 2 mgl gsum: after a round that changed n by at most dn, the
         * nodes are within gsum rho / (1 - rho) dn of the fixed point */
        const double tol = SW_TOL_RAD * (1.0 + 0.1 * fabs(th0));
        const double tol_dn = sp->tol_dn * (1.0 + 0.1 * fabs(th0));
        double prev = 0.0;
        settled = false;
        for (int round = 0; round < max_rounds && !settled; ++round) {
            double dn = 0.0;
            for (int i = 0; i < 3; ++i) {
                const double ni = mgl * th_minus_sin(ref, th[i]);
                const double d = fabs(ni - n[i]);
                dn = d > dn ? d : dn;
                n[i] = ni;
            }
            settled = dn <= tol_dn ||
                      (prev > 0.0 && dn < 0.1 * prev && dn * dn * sp->gsum <= tol * prev);
            prev = dn;
            if (!settled) {
                for (int i = 0; i < 3; ++i) {
                    th[i] = a[i] + r[i][SIM_SW_N0 + 1] * n[0] + r[i][SIM_SW_N0 + 2] * n[1] +
                            r[i][SIM_SW_N0 + 3] * n[2];
                }
            }
        }
    } else {
        n[0] = n[1] = n[2] = 0.0;
    }
    v[SIM_SW_N0 + 1] = n[0];
    v[SIM_SW_N0 + 2] = n[1];
    v[SIM_SW_N0 + 3] = n[2];
    double x[4];
    for (int r = 0; r < 4; ++r) {
        const double *row = sp->end[r];
        x[r] = e8[r] + (row[SIM_SW_N0 + 1] * n[0] + row[SIM_SW_N0 + 2] * n[1] +
                        row[SIM_SW_N0 + 3] * n[2]);
    }
    *x1 = (sim_x_t){x[0], x[1], x[2], x[3]};
    return settled;
}

/* The gravity correction of a span [s0, s0 + len] as a cubic, from its node values in v. */
void plant_sw_npoly(const sim_plant_t *p, const double v[SIM_SW_ROW], double s0, double len,
                     sw_npoly_t *np)
{
    for (int m = 0; m < 4; ++m) {
        double s = 0.0;
        for (int i = 0; i < 4; ++i) {
            s += p->swing_lag[i][m] * v[SIM_SW_N0 + i];
        }
        np->cn[m] = s;
    }
    np->s0 = s0;
    np->len = len;
    np->inv_len = 1.0 / len;
}

double plant_sw_npoly_at(const sw_npoly_t *np, double s)
{
    const double y = (s - np->s0) * np->inv_len;
    return np->cn[0] + y * (np->cn[1] + y * (np->cn[2] + y * np->cn[3]));
}
