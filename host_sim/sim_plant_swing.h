/*
 * sim_plant_swing.h - the swinging joint's exact integrator, shared by
 * sim_plant_swing_*.c and sim_plant.c (not an API).
 */
#ifndef SIM_PLANT_SWING_H
#define SIM_PLANT_SWING_H

#include <string.h>

#include "sim_plant_internal.h"

#define SW_AUG  11
#define SW_TOL_RAD 1e-15 /* the gravity fixed point: distance of the nodes from it, rad */
#define SW_Z_E  4
#define SW_Z_CM 5
#define SW_Z_CH 6
#define SW_Z_Y0 7

/* Lobatto nodes of the gravity correction, as fractions of the span. */
extern const double plant_sw_node[4];

/* ---- swinging joint, exact integrator: per tick and per substep -------- */

/* Rounds of the gravity fixed point: the whole-tick path gives up after
 * SW_FAST_ROUNDS (the substep loop, 100 times better conditioned, takes
 * over); the substep loop stops at SW_SLOW_ROUNDS whatever happens. */
#define SW_FAST_ROUNDS 6
#define SW_SLOW_ROUNDS 40
#define SW_MAX_EVENTS  4 /* velocity reversals per tick by superposition */

typedef sim_swing_ref_t sw_ref_t;


static inline double th_minus_sin(const sw_ref_t *r, double th)
{
    const double d = th - r->th;
    const double ad = fabs(d);
    const double *t = r->t;
    if (ad <= 1e-2) { /* degree 7 by Estrin's scheme (short dependency chains) */
        const double d2 = d * d;
        const double d4 = d2 * d2;
        const double lo = (t[0] + d * t[1]) + d2 * (t[2] + d * t[3]);
        const double hi = (t[4] + d * t[5]) + d2 * (t[6] + d * t[7]);
        return lo + d4 * hi;
    }
    if (ad <= 3e-2) { /* degree 9 */
        const double d2 = d * d;
        const double d4 = d2 * d2;
        const double lo = (t[0] + d * t[1]) + d2 * (t[2] + d * t[3]);
        const double hi = (t[4] + d * t[5]) + d2 * (t[6] + d * t[7]);
        return lo + d4 * (hi + d4 * (t[8] + d * t[9]));
    }
    if (ad <= 0.1) {
        double q = t[11];
        for (int k = 10; k >= 0; --k) {
            q = q * d + t[k];
        }
        return q;
    }
    return th - sin(th);
}


/* The gravity correction over a span as a cubic, n(s) = sum_m cn[m] ((s - s0) / len)^m. */
typedef struct {
    double cn[4];
    double s0;
    double len;
    double inv_len;
} sw_npoly_t;

/* Inputs of one tick of the swinging joint. */
typedef struct {
    double i_cmd;          /* current command (after the clamp) */
    double di;             /* actual current at the tick start minus i_cmd */
    double u_m;            /* N K_t i_cmd - d_0: the constant motor-side torque, friction apart */
    double u_e;            /* N K_t di: the decaying part at the tick start */
    const sw_ref_t *ref;   /* the gravity series' reference */
    const double *guess;   /* predicted gravity correction at nodes 1..3, or NULL */
    double guess_n[3];     /* storage of the prediction */
    bool nodes_ok;         /* the whole tick's collocation settled: */
    double nodes[4];       /* its gravity correction at the nodes */
    sw_npoly_t np;         /* the same as a cubic (made when needed) */
    uint32_t j_start;      /* the substep loop can start at this substep, */
    sim_x_t x_start;       /* from this state (the event-free tick is exact before it) */
} sw_tick_t;


/*
 * Dot products of the transition rows with the column vector v.  With GCC
 * or Clang the columns go in pairs through their generic vector extension
 * (SSE2 / NEON on the hosts of interest); otherwise plain loops.  The two
 * give the same result up to the order of the additions.
 */
#if defined(__GNUC__)
#define SW_VEC 1
typedef double sw_v2_t __attribute__((vector_size(16)));

static inline sw_v2_t sw_ld2(const double *a)
{
    sw_v2_t r;
    memcpy(&r, a, sizeof r);
    return r;
}
#else
#define SW_VEC 0
#endif

/* The pair v[k], v[k + 1] from two scalar loads: v is usually written just
 * before as scalars, and a 16-byte load of two 8-byte stores would stall
 * store forwarding. */
#if SW_VEC
static inline sw_v2_t sw_pair(const double *v)
{
    const sw_v2_t r = {v[0], v[1]};
    return r;
}
#endif

/* row . v over columns 0..7 (the state, the inputs and n_0). */
static inline double sw_dot8(const double *row, const double *v)
{
#if SW_VEC
    sw_v2_t a = sw_ld2(row) * sw_pair(v);
    sw_v2_t b = sw_ld2(row + 2) * sw_pair(v + 2);
    a += sw_ld2(row + 4) * sw_pair(v + 4);
    b += sw_ld2(row + 6) * sw_pair(v + 6);
    a += b;
    return a[0] + a[1];
#else
    double s = 0.0;
    for (int k = 0; k < 8; ++k) {
        s += row[k] * v[k];
    }
    return s;
#endif
}

/* row . v over a padded row (SIM_SW_ROW columns, the last zero). */
static inline double sw_dot(const double *row, const double *v)
{
#if SW_VEC
    sw_v2_t a = sw_ld2(row) * sw_pair(v);
    sw_v2_t b = sw_ld2(row + 2) * sw_pair(v + 2);
    a += sw_ld2(row + 4) * sw_pair(v + 4);
    b += sw_ld2(row + 6) * sw_pair(v + 6);
    a += sw_ld2(row + 8) * sw_pair(v + 8);
    b += sw_ld2(row + 10) * sw_pair(v + 10);
    a += b;
    return a[0] + a[1];
#else
    double s = 0.0;
    for (int k = 0; k < (int)SIM_SW_ROW; ++k) {
        s += row[k] * v[k];
    }
    return s;
#endif
}
/* Output r (0..3) at the end of substep j (from the tick start): table row times v. */
static inline double sw_bnd(const sim_swing_zoh_t *z, int r, uint32_t j, const double v[SIM_SW_ROW])
{
    return sw_dot(z->bnd[r][j], v);
}

/* The local Taylor series of a substep (sw_series). */
typedef struct {
    double c[SIM_SW_SERIES_MAX + 1][4]; /* [th_m, w_m, th_h, w_h] by power of sg */
    int deg;
} sw_series_t;

/* A function whose root sw_root finds: g and its derivative dg at sg. */
typedef double (*sw_fn_t)(const void *ctx, double sg, double *dg);

/* Context of sw_brk_fn. */
typedef struct {
    const sim_plant_t *p;
    const sw_tick_t *tk;
    const sw_series_t *ts;
    double a;    /* start of the span, tick time */
    double len;  /* its length */
    double side; /* sign of the net torque at the end */
} sw_brk_ctx_t;

/* A turning point of the slipping motor inside a substep. */
typedef struct {
    double frac;  /* (t_e - substep start) / h */
    double defl;  /* th_m - th_h there */
    double tau_m; /* motor torque there */
    double th_h;  /* (full only) */
    double w_h;   /* (full only) */
} sw_turn_t;

/* Shared between the swinging joint's files (see each definition). */
void plant_compute_swing_zoh(sim_plant_t *p, bool held, sim_swing_zoh_t *z);
double plant_swing_rate_bound(const sim_plant_t *p);
void plant_compute_swing_series(sim_plant_t *p);
void plant_sw_ref_set(sw_ref_t *r, double th, double s, double c);
bool plant_swing_span(const sim_plant_t *p, const sim_swing_span_t *sp, const sw_ref_t *ref,
                       const double *guess, int max_rounds, double v[SIM_SW_ROW], sim_x_t *x1);
void plant_sw_npoly(const sim_plant_t *p, const double v[SIM_SW_ROW], double s0, double len,
                     sw_npoly_t *np);
double plant_sw_npoly_at(const sw_npoly_t *np, double s);
void plant_sw_series(const sim_plant_t *p, const sw_tick_t *tk, const sw_npoly_t *np, bool held,
                      double fric, const sim_x_t *x, double a, double len, sw_series_t *ts);
void plant_sw_series_state(const sw_series_t *ts, double sg, sim_x_t *x);
double plant_sw_root(sw_fn_t eval, const void *ctx, double g0, double g1);
double plant_sw_reversal_sg(const sw_series_t *ts, double dir);
double plant_sw_brk_fn(const void *ctx, double sg, double *dg);
void plant_sw_turning_point(const sim_plant_t *p, const sw_tick_t *tk, const double u[SIM_SW_ROW],
                             double dir, double w_end, bool full, sw_turn_t *tp);
void plant_step_swing(sim_plant_t *p, double i_cmd, sim_x_t *x);

#endif /* SIM_PLANT_SWING_H */
