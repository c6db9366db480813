// SPDX-License-Identifier: Apache-2.0
/*
 * frozen_probe.c - the figures of docs/safety.md's argument for why a
 * frozen 14-bit joint reading is not caught within 20 ms at 0.2 rad/s, nor
 * within 100 ms at a joint held still under a 5 N m command, without false
 * trips; and the figures of its "Reading noise" paragraph.  Not a test: it
 * prints figures ("FIG ..." lines) and fails (exit 1, "PROBE FAILED ...")
 * only when it cannot produce them (a run that did not run, a freeze not
 * applied, a hooked run that differs from the simulator's own run).
 *
 *   fja_frozen_probe        (the reference actuator, 14-bit joint encoder)
 *
 * Every run is the simulator's (sim_loop.h: the real fja_app_step on the
 * plant), the reference configuration "default", each case with its own
 * class's design as P3 runs it (sim_params_for_class), P1, P2, P4, P5's
 * hold and ring-down with the knee class's, as fja_sim runs them.
 *
 * The check's figure.  fja_sensor_mon.h's JOINT_FROZEN check judges
 *   dr = |r_fast - r_ref|,
 * r_fast the residual r = d - k Q theta_h through the 60 Hz low-pass
 * (fja_sensor_mon_t.r_fast_nm), r_ref its value on the tick the joint count
 * last changed (r_ref_nm), on "judged" ticks: the monitor armed and past
 * its first armed tick (have_prev), the window opened on a motor that had
 * stepped one way for 30 ticks (steady_ref) and at most 20 ticks since the
 * count changed (joint_seen <= FJA_SENSOR_MON_JOINT_WINDOW_TICKS); it trips
 * on dr > joint_frozen_nm (5) + activity_rel (1.5) x act_ref.  The margin
 * figure peak_joint_nm is the largest dr - 1.5 act_ref of the judged ticks
 * (not dr itself): both are printed, and the probe checks on every tick
 * that its own maximum of dr - 1.5 act_ref equals peak_joint_nm.
 *
 * 1. Frozen at 0.2 rad/s ("FIG slow ..."): the joint an ideal velocity
 *    source at 0.2 rad/s, zero-torque mode, 500 ticks, then the joint
 *    reading frozen (value held, sample counter moving) for 20 ticks; with
 *    the shared design (as test_sensor_frozen) and each swinging class's;
 *    and the same runs with the reading sound ("sound").  Printed: dr on
 *    the 20th tick from the freeze, and over the judged ticks among those
 *    20 the largest dr, the largest dr - 1.5 act_ref and the bound.
 * 2. The runs' judged windows ("FIG p5 ...", "FIG P1" .. "FIG P6", "FIG
 *    drive ..."): P5's list (sim_p5_perturbations: nominal, I_M, C_M,
 *    F_c +-30 %, k +-10 %, one undeclared tick, the 1 and 1.5 ms
 *    undeclared current lags, the declared 2 ms lag, the noise run over 8
 *    seeds), each run by sim_p5_run_one (P1's full row, P3's five cases,
 *    the hold, P4 and the ring-down); P1, P2, P3, P4 and P6 as fja_sim runs
 *    them; each P3 case driven as P3 drives it at its hardest (10 N m at
 *    8 Hz, 3 s, its class's design) and the joint moved at 4 rad/s (zero
 *    torque, the knee's design), as test_supervision_margins drives them;
 *    the calibration run and an identification ("FIG calibration run",
 *    "FIG identification"), as test_sensor_frozen runs them.
 *    The firmware is observed on every tick: the largest dr on judged
 *    ticks and the largest dr - 1.5 act_ref (peak_joint_nm), and the other
 *    two checks' margins (peak_motor_nm, peak_disagree_nm: the largest
 *    over the run's loops).  "Stable" is P5's verdict; the summary lines
 *    take P5's stable runs, and every run above but P5's unstable ones.
 *    The probe checks that its P5 runs give sim_p5_run's verdicts and
 *    figures bit for bit, and the observed P2 and P6 the unobserved
 *    runs' figures.
 * 3. Held still ("FIG held ..."): a check that would judge a standing
 *    joint count with no window: on every tick where the monitor is armed
 *    past its first tick, dr as above (the change of r_fast since the joint
 *    count last changed, however long ago), gated by the motor's travel:
 *    the span (largest minus smallest) of the motor count over the last 21
 *    ticks (this one and the 20 before) at most 200 counts, at most 20
 *    counts, or no gate (a tick with fewer than 21 counts known passes only
 *    the no-gate figure).  For each swinging human case (ankle_f, knee_f,
 *    knee_m, hip_m, its class's design) at rest in torque mode at 0 N m for
 *    1000 ticks, the joint reading frozen, 10 ticks, then a 5 N m command:
 *    the largest of each figure over the 100 ticks from the command
 *    ("frozen": what the check would have to see); the same run with the
 *    reading sound ("sound"); and the largest over every tick of each run
 *    of 2 (the "held:" figures: what the check must not trip on).
 * 4. The grounded joint's standing count ("FIG stand ..."): on every tick
 *    of every run whose joint is grounded (P2 at its places; P3's grounded
 *    case; P5's grounded runs: its P3 grounded case, the hold and the
 *    ring-down of each plant), the runs of ticks with one joint count
 *    (a stand), each with the span of the motor count and of the measured
 *    spring torque (fja_app telemetry ctrl.tau_a_nm) over it: among the
 *    stands whose motor span exceeds 650 counts, the longest (ticks, and
 *    its torque span) and the largest torque span (N m, and its ticks);
 *    for P2, P3, P5's noise-free runs and P5's noise run.
 * 5. Reading noise ("FIG noise ..."): as test_noise_tolerance's hold rows
 *    (white noise of 2e-4 rad std on the joint angle and P5's 2e-5 rad on
 *    the motor's, seeds 1..4, each case at zero torque for 3 s from the
 *    enable, the window its last 2.5 s, up to any fault): the grounded case
 *    with the shared default design (grounded.ctrl.design.ph_* set to the
 *    shared path's) and each class on its own case; and noise-free (the
 *    motor's 2e-5 rad alone).  Per row: the motor command's AC RMS at the
 *    output (the root of the mean of the seeds' variances), the fraction of
 *    the window's ticks at the current limit (the worst seed's); the
 *    command's spectrum (the seeds' mean power in bins of 0.4 Hz, the
 *    window's mean removed): the band holding its middle half (the
 *    frequencies below which 25 % and 75 % of the AC power lie) and the
 *    peak (the 5 Hz band, [5j, 5j + 5), of most power: its middle); runs at
 *    the limit (consecutive ticks at it with one sign of the command): how
 *    many last 2 ticks or more, the longest, and how many such runs start
 *    within 30 ticks of the start of one of the other sign before them.
 */
#include <math.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fja_app.h"
#include "fja_enc.h"
#include "fja_fault.h"
#include "fja_math.h"
#include "fja_sensor_mon.h"
#include "sim_cal.h"
#include "sim_ident.h"
#include "sim_loop.h"
#include "sim_params.h"
#include "sim_proto_util.h"
#include "sim_protocols.h"

#define GATE_TICKS   20u  /**< the motor's travel is judged over this many ticks back */
#define GATE_WIDE    200  /**< motor counts */
#define GATE_NARROW  20   /**< motor counts */
#define STAND_MOTOR  650  /**< a stand counts when the motor moved more than this, counts */
#define HELD_TICKS   100u /**< ticks from the 5 N m command */
#define FREEZE_LEAD  10u  /**< ticks the freeze comes before the command */
#define SLOW_RAD_S   0.2
#define SLOW_SETTLE  500u
#define HELD_SETTLE  1000u
#define NOISE_SEEDS  4u
#define NOISE_RUN_S  3.0
#define NOISE_DROP_S 0.5
#define NOISE_JOINT  2.0e-4
#define NOISE_MOTOR  2.0e-5
#define NOISE_MAX_N  4096u
#define CHAIN_TICKS  30u
#define PEAK_BAND_HZ 5.0

static unsigned g_failures;

static void fail(const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    fputs("PROBE FAILED: ", stdout);
    vprintf(fmt, ap);
    fputs("\n", stdout);
    va_end(ap);
    g_failures++;
}

static float max_f(float a, float b)
{
    return b > a ? b : a;
}

static const char *fault_of(const fja_app_t *app)
{
    const fja_fault_t f = fja_app_telemetry(app)->fault_code;
    return f == FJA_FAULT_NONE ? "none" : fja_fault_name((int)f);
}

/* ---- what the firmware shows on each tick ---- */

typedef struct {
    float wide, narrow, none; /* largest dr under each motor gate */
} held_t;

typedef struct {
    uint64_t longest;   /* ticks of the longest qualifying stand */
    float longest_tau;  /* its torque span, N m */
    float max_tau;      /* the largest torque span of a qualifying stand, N m */
    uint64_t max_ticks; /* its ticks */
    uint64_t stands;    /* qualifying stands */
} stand_t;

typedef struct {
    uint64_t ticks;      /* ticks observed */
    uint64_t judged;     /* judged ticks */
    float judged_dr;     /* largest dr on them */
    float judged_marg;   /* largest dr - activity_rel act_ref on them */
    held_t held;         /* the held-still figures */
    stand_t stand;       /* grounded runs only */
    uint64_t g_ticks;    /* ticks of grounded runs */
    uint64_t mismatch;   /* ticks where peak_joint_nm differed from the probe's */
    float peak_motor;    /* the largest peak_motor_nm (MOTOR_FROZEN's figure) */
    float peak_disagree; /* the largest peak_disagree_nm (ENC_DISAGREE's figure) */
} acc_t;

typedef struct {
    int64_t hist[GATE_TICKS + 1u];
    uint32_t n_hist, pos;
    float my_peak;
    bool in_stand;
    int64_t stand_jc, m_min, m_max;
    float tau_min, tau_max;
    uint64_t stand_len;
    bool grounded;
} track_t;

static void stand_close(track_t *t, acc_t *a)
{
    if (!t->in_stand) {
        return;
    }
    t->in_stand = false;
    if (t->m_max - t->m_min <= STAND_MOTOR) {
        return;
    }
    const float dtau = t->tau_max - t->tau_min;
    stand_t *s = &a->stand;
    s->stands++;
    if (t->stand_len > s->longest) {
        s->longest = t->stand_len;
        s->longest_tau = dtau;
    }
    if (dtau > s->max_tau) {
        s->max_tau = dtau;
        s->max_ticks = t->stand_len;
    }
}

static void observe(const sim_loop_t *l, track_t *t, acc_t *a)
{
    const fja_sensor_mon_t *m = fja_app_sensor_mon(&l->app);
    const fja_app_telemetry_t *tel = fja_app_telemetry(&l->app);
    const int64_t mc = fja_enc_count(fja_app_motor_enc(&l->app));
    const int64_t jc = fja_enc_count(fja_app_joint_enc(&l->app));
    a->ticks++;
    t->hist[t->pos] = mc;
    t->pos = (t->pos + 1u) % (GATE_TICKS + 1u);
    if (t->n_hist < GATE_TICKS + 1u) {
        t->n_hist++;
    }
    int64_t span = INT64_MAX;
    if (t->n_hist == GATE_TICKS + 1u) {
        int64_t lo = t->hist[0], hi = t->hist[0];
        for (uint32_t i = 1u; i <= GATE_TICKS; ++i) {
            lo = t->hist[i] < lo ? t->hist[i] : lo;
            hi = t->hist[i] > hi ? t->hist[i] : hi;
        }
        span = hi - lo;
    }
    if (m->have_prev) {
        const float dr = fabsf(m->r_fast_nm - m->r_ref_nm);
        if (m->steady_ref && m->joint_seen <= FJA_SENSOR_MON_JOINT_WINDOW_TICKS) {
            const float marg = dr - l->app_cfg.sensor_mon.activity_rel * m->act_ref_nm;
            a->judged++;
            a->judged_dr = max_f(a->judged_dr, dr);
            a->judged_marg = max_f(a->judged_marg, marg);
            t->my_peak = max_f(t->my_peak, marg);
        }
        a->held.none = max_f(a->held.none, dr);
        if (span <= GATE_WIDE) {
            a->held.wide = max_f(a->held.wide, dr);
        }
        if (span <= GATE_NARROW) {
            a->held.narrow = max_f(a->held.narrow, dr);
        }
    }
    if (t->my_peak != m->peak_joint_nm) {
        a->mismatch++;
    }
    a->peak_motor = max_f(a->peak_motor, m->peak_motor_nm);
    a->peak_disagree = max_f(a->peak_disagree, m->peak_disagree_nm);
    if (t->grounded) {
        a->g_ticks++;
        const float tau = tel->ctrl.tau_a_nm;
        if (t->in_stand && jc == t->stand_jc) {
            t->stand_len++;
            t->m_min = mc < t->m_min ? mc : t->m_min;
            t->m_max = mc > t->m_max ? mc : t->m_max;
            t->tau_min = tau < t->tau_min ? tau : t->tau_min;
            t->tau_max = tau > t->tau_max ? tau : t->tau_max;
        } else {
            stand_close(t, a);
            t->in_stand = true;
            t->stand_jc = jc;
            t->stand_len = 1u;
            t->m_min = t->m_max = mc;
            t->tau_min = t->tau_max = tau;
        }
    }
}

/* ---- the hook: the simulator's own runs, observed on every tick ----
 *
 * sim_loop.h's observer, set in the runs' parameters: sim_loop_init calls
 * hook_started with each new loop, and sim_loop_tick calls hook_stepped
 * after each firmware step.  The runs are the simulator's own, unchanged
 * (checked against the unobserved runs below). */

typedef struct {
    sim_observer_t obs;
    acc_t *acc;
    track_t track;
    const sim_loop_t *cur;
    unsigned errors;
} hook_t;

static void hook_flush(hook_t *h)
{
    if (h->acc != NULL) {
        stand_close(&h->track, h->acc);
    }
}

static void hook_started(void *ctx, const sim_loop_t *l)
{
    hook_t *h = ctx;
    hook_flush(h);
    h->cur = l;
    h->track = (track_t){.grounded = l->plant.cfg.human.kind == SIM_HUMAN_GROUNDED};
}

static void hook_stepped(void *ctx, const sim_loop_t *l)
{
    hook_t *h = ctx;
    if (l != h->cur || l->remote != NULL) {
        h->errors++; /* a loop that did not start observed, or a firmware elsewhere */
        return;
    }
    observe(l, &h->track, h->acc);
}

static hook_t g_hook = {.obs = {.started = hook_started, .stepped = hook_stepped, .ctx = &g_hook}};

/* Observe the runs that follow into acc (NULL: stop observing). */
static void hook_into(acc_t *acc)
{
    hook_flush(&g_hook);
    g_hook.track = (track_t){.my_peak = 0.0f};
    g_hook.acc = acc;
}

static void default_params(sim_params_t *prm)
{
    sim_params_default(prm);
    if (sim_params_set_reference(prm, "default", NULL, 0u) != FJA_OK) {
        fail("reference default refused");
    }
}

/* ---- 1 and 3: a loop of our own, with the joint reading frozen ---- */

typedef struct {
    sim_loop_t loop;
    sim_observer_t obs;
    bool frozen;
    uint32_t raw;
} rig_t;

/* The rig's observer: the joint reading held once frozen (value held, the
 * sample counter moving). */
static void rig_latched(void *ctx, sim_loop_t *l)
{
    const rig_t *r = ctx;
    if (r->frozen) {
        l->backend.joint.raw = r->raw;
    }
}

static void rig_tick(rig_t *r)
{
    sim_loop_tick(&r->loop, NULL);
}

static void rig_freeze(rig_t *r)
{
    fja_hal_sim_latch(&r->loop.backend);
    r->raw = r->loop.backend.joint.raw;
    r->frozen = true;
}

static rig_t *rig_new(const sim_params_t *prm, const sim_human_t *h, fja_mode_t mode)
{
    rig_t *r = calloc(1u, sizeof *r);
    if (r == NULL) {
        fail("a rig did not start");
        return NULL;
    }
    r->obs = (sim_observer_t){.latched = rig_latched, .ctx = r};
    sim_params_t own = *prm;
    own.observer = &r->obs;
    if (sim_loop_init(&r->loop, &own, h) != FJA_OK ||
        sim_loop_enable(&r->loop, SIM_CONTROL_FULL, mode) != FJA_OK) {
        fail("a rig did not start");
        free(r);
        return NULL;
    }
    return r;
}

static double counts_of(const sim_loop_t *l, double rad)
{
    return rad * (double)l->plant.cfg.joint_counts_per_rev / FJA_TWO_PI;
}

static void slow_freeze(const char *label, const sim_params_t *prm, bool frozen)
{
    const sim_human_t h = {.kind = SIM_HUMAN_VELOCITY, .velocity_rad_s = SLOW_RAD_S};
    rig_t *r = rig_new(prm, &h, FJA_MODE_ZERO_TORQUE);
    if (r == NULL) {
        return;
    }
    for (uint32_t n = 0; n < SLOW_SETTLE; ++n) {
        rig_tick(r);
    }
    const fja_app_t *app = &r->loop.app;
    if (fja_app_telemetry(app)->fault_causes != 0u) {
        fail("slow %s: a fault before the freeze", label);
    }
    if (frozen) {
        rig_freeze(r);
    }
    const int64_t jc0 = fja_enc_count(fja_app_joint_enc(app));
    const double th0 = r->loop.plant.theta_h_rad;
    const fja_sensor_mon_cfg_t *mc = &r->loop.app_cfg.sensor_mon;
    float judged_dr = 0.0f, judged_marg = 0.0f, bound = 0.0f, dr20 = NAN;
    unsigned judged = 0u;
    uint16_t seen_first = 0u;
    for (uint32_t n = 1u; n <= FJA_SENSOR_MON_JOINT_WINDOW_TICKS; ++n) {
        rig_tick(r);
        const fja_sensor_mon_t *m = fja_app_sensor_mon(app);
        const float dr = fabsf(m->r_fast_nm - m->r_ref_nm);
        if (n == 1u) {
            seen_first = m->joint_seen;
        }
        if (m->have_prev && m->steady_ref && m->joint_seen <= FJA_SENSOR_MON_JOINT_WINDOW_TICKS) {
            judged++;
            judged_dr = max_f(judged_dr, dr);
            judged_marg = max_f(judged_marg, dr - mc->activity_rel * m->act_ref_nm);
            bound = max_f(bound, mc->joint_frozen_nm + mc->activity_rel * m->act_ref_nm);
        }
        dr20 = dr;
    }
    const double moved = counts_of(&r->loop, r->loop.plant.theta_h_rad - th0);
    if (fabs(moved) < 2.0 || (frozen && fja_enc_count(fja_app_joint_enc(app)) != jc0)) {
        fail("slow %s: the freeze did not hold (reading moved, or the joint moved %.1f counts)",
             label, moved);
    }
    printf("FIG slow %-8s %-6s 0.2 rad/s: dr %.2f N m on the 20th tick from the freeze "
           "(k v t = %.2f N m); judged ticks %u of 20 (count's age %u on the first); on them "
           "largest dr %.2f N m, largest dr - 1.5 act_ref %.2f N m, bound up to %.2f N m; "
           "joint moved %.1f counts; fault %s\n",
           label, frozen ? "frozen" : "sound", (double)dr20,
           (double)r->loop.app_cfg.ctrl.design.stiffness_nm_rad * SLOW_RAD_S * 0.02, judged,
           (unsigned)seen_first, (double)judged_dr, (double)judged_marg, (double)bound, moved,
           fault_of(app));
    free(r);
}

static void slow_section(void)
{
    sim_params_t base, prm;
    default_params(&base);
    for (int f = 1; f >= 0; --f) {
        slow_freeze("shared", &base, f != 0);
        const sim_joint_class_t cls[] = {SIM_CLASS_ANKLE, SIM_CLASS_KNEE, SIM_CLASS_HIP};
        for (size_t i = 0; i < sizeof cls / sizeof cls[0]; ++i) {
            sim_params_for_class(&base, cls[i], &prm);
            slow_freeze(sim_joint_class_name(cls[i]), &prm, f != 0);
        }
    }
}

/* One human case at rest, 5 N m after the freeze (frozen) or without. */
static held_t held_case(const sim_case_t *c, bool frozen, const sim_params_t *base, double *moved,
                        const char **fault)
{
    held_t out = {0};
    sim_params_t prm;
    sim_params_for_class(base, c->cls, &prm);
    rig_t *r = rig_new(&prm, &c->human, FJA_MODE_TORQUE);
    if (r == NULL) {
        return out;
    }
    track_t t = {.my_peak = 0.0f};
    acc_t discard = {0};
    for (uint32_t n = 0; n < HELD_SETTLE; ++n) {
        rig_tick(r);
        observe(&r->loop, &t, &discard);
    }
    const fja_app_t *app = &r->loop.app;
    if (fja_app_telemetry(app)->fault_causes != 0u) {
        fail("held %s: a fault before the command", c->name);
    }
    if (frozen) {
        rig_freeze(r);
    }
    const int64_t jc0 = fja_enc_count(fja_app_joint_enc(app));
    for (uint32_t n = 0; n < FREEZE_LEAD; ++n) {
        rig_tick(r);
        observe(&r->loop, &t, &discard);
    }
    const double th0 = r->loop.plant.theta_h_rad;
    if (fja_app_command(&r->loop.app,
                        &(fja_cmd_t){.kind = FJA_CMD_SET_TORQUE, .tau_des_nm = 5.0f}) != FJA_OK) {
        fail("held %s: the command was refused", c->name);
    }
    acc_t a = {0};
    for (uint32_t n = 0; n < HELD_TICKS; ++n) {
        rig_tick(r);
        observe(&r->loop, &t, &a);
    }
    *moved = counts_of(&r->loop, r->loop.plant.theta_h_rad - th0);
    *fault = fault_of(app);
    if (frozen && fja_enc_count(fja_app_joint_enc(app)) != jc0) {
        fail("held %s: the frozen reading moved", c->name);
    }
    if (a.ticks != HELD_TICKS) {
        fail("held %s: %llu ticks observed", c->name, (unsigned long long)a.ticks);
    }
    out = a.held;
    free(r);
    return out;
}

static void held_section(void)
{
    sim_params_t base;
    default_params(&base);
    sim_case_t cases[SIM_P3_CASES];
    const size_t n = sim_p3_cases(&base, cases);
    size_t swinging = 0u;
    for (size_t i = 0; i < n; ++i) {
        if (cases[i].human.kind != SIM_HUMAN_SWING) {
            continue;
        }
        swinging++;
        for (int f = 1; f >= 0; --f) {
            double moved = 0.0;
            const char *fault = "";
            const held_t h = held_case(&cases[i], f != 0, &base, &moved, &fault);
            printf("FIG held %-8s %-6s (%s design) 100 ms from the 5 N m command: dr at motor "
                   "span <= %d counts %.2f, <= %d counts %.2f, no gate %.2f N m; joint moved "
                   "%.2f counts; fault %s\n",
                   cases[i].name, f != 0 ? "frozen" : "sound", sim_joint_class_name(cases[i].cls),
                   GATE_WIDE, (double)h.wide, GATE_NARROW, (double)h.narrow, (double)h.none, moved,
                   fault);
        }
    }
    if (swinging != 4u) {
        fail("held: %zu swinging cases, not 4", swinging);
    }
}

/* One observed run's figures on a line. */
static void acc_print(const char *what, const char *verdict, uint32_t fault, const acc_t *a)
{
    printf("FIG %-26s %-8s fault 0x%x: judged %llu ticks, largest dr %.2f N m, largest dr - 1.5 "
           "act_ref %.2f N m (peak_joint_nm); held: dr at motor span <= %d counts %.2f, <= %d "
           "counts %.2f, no gate %.2f N m; peak_motor_nm %.2f, peak_disagree_nm %.2f N m\n",
           what, verdict, (unsigned)fault, (unsigned long long)a->judged, (double)a->judged_dr,
           (double)a->judged_marg, GATE_WIDE, (double)a->held.wide, GATE_NARROW,
           (double)a->held.narrow, (double)a->held.none, (double)a->peak_motor,
           (double)a->peak_disagree);
    if (a->ticks == 0u || a->mismatch != 0u) {
        fail("%s: %llu ticks, %llu peak mismatches", what, (unsigned long long)a->ticks,
             (unsigned long long)a->mismatch);
    }
}

/* The largest of each figure over the runs folded in, and which run. */
typedef struct {
    acc_t a;
    const char *judged, *marg, *wide, *narrow, *none, *motor, *disagree;
} best_t;

static void best_fold(best_t *b, const acc_t *a, const char *who)
{
#define TAKE(field, name)                           \
    if (a->field > b->a.field || b->name == NULL) { \
        b->a.field = a->field;                      \
        b->name = who;                              \
    }
    TAKE(judged_dr, judged)
    TAKE(judged_marg, marg)
    TAKE(held.wide, wide)
    TAKE(held.narrow, narrow)
    TAKE(held.none, none)
    TAKE(peak_motor, motor)
    TAKE(peak_disagree, disagree)
#undef TAKE
}

static void best_print(const char *what, const best_t *b)
{
    printf("FIG %s: largest judged dr %.2f N m (%s), largest dr - 1.5 act_ref %.2f N m (%s); "
           "held: motor span <= %d counts %.2f N m (%s), <= %d counts %.2f N m (%s), no gate "
           "%.2f N m (%s); peak_motor_nm %.2f (%s), peak_disagree_nm %.2f N m (%s)\n",
           what, (double)b->a.judged_dr, b->judged, (double)b->a.judged_marg, b->marg, GATE_WIDE,
           (double)b->a.held.wide, b->wide, GATE_NARROW, (double)b->a.held.narrow, b->narrow,
           (double)b->a.held.none, b->none, (double)b->a.peak_motor, b->motor,
           (double)b->a.peak_disagree, b->disagree);
}

static best_t g_must_not_trip; /* every run but P5's unstable ones */

/* ---- 2, 3 and 4: P5 as sim_p5_run runs it, observed ---- */

static bool same_d(double a, double b)
{
    return (isnan(a) && isnan(b)) || a == b;
}

static void p5_section(void)
{
    sim_params_t base;
    default_params(&base);
    /* the simulator's own run, unobserved, to compare with */
    static sim_p5_result_t ref;
    if (sim_p5_run(&base, &ref) != FJA_OK) {
        fail("sim_p5_run failed");
        return;
    }
    sim_params_t knee;
    sim_params_for_class(&base, SIM_CLASS_KNEE, &knee);
    knee.observer = &g_hook.obs;
    sim_p5_perturbation_t perts[SIM_P5_MAX_RUNS];
    const size_t n = sim_p5_perturbations(&knee, perts);
    if (n != ref.n_runs) {
        fail("p5: %zu runs, sim_p5_run %zu", n, ref.n_runs);
        return;
    }
    best_t best = {.judged = NULL};
    static char names[SIM_P5_MAX_RUNS][40];
    static acc_t noise_acc;
    acc_t clean_stand = {0};
    for (size_t i = 0; i < n; ++i) {
        const sim_p5_perturbation_t *p = &perts[i];
        (void)snprintf(names[i], sizeof names[i], "P5 %s", p->name);
        acc_t a = {0};
        hook_into(&a);
        static sim_p5_run_t run;
        const bool ok = sim_p5_run_one(&knee, p, &run) == FJA_OK;
        hook_into(NULL);
        const sim_p5_run_t *r = &ref.runs[i];
        if (!ok || strcmp(r->perturbation, run.perturbation) != 0 || run.stable != r->stable ||
            run.health.fault != r->health.fault ||
            !same_d(run.stab.hold_ac_rms_nm, r->stab.hold_ac_rms_nm)) {
            fail("p5 %s: the observed run differs from sim_p5_run's", p->name);
        }
        if (!(same_d(run.a2, r->a2) && same_d(run.a3, r->a3) &&
              same_d(run.cmd_rms_nm, r->cmd_rms_nm) && same_d(run.p4_ratio, r->p4_ratio) &&
              same_d(run.stab.ring_down_tail_nm, r->stab.ring_down_tail_nm) &&
              same_d(run.bw_case_hz[0], r->bw_case_hz[0]) &&
              same_d(run.bw_case_hz[4], r->bw_case_hz[4]))) {
            fail("p5 %s: the observed run's figures differ from sim_p5_run's", p->name);
        }
        if (a.judged == 0u || a.g_ticks == 0u) {
            fail("p5 %s: %llu judged, %llu grounded ticks", p->name, (unsigned long long)a.judged,
                 (unsigned long long)a.g_ticks);
        }
        char what[48];
        (void)snprintf(what, sizeof what, "p5 %s", p->name);
        acc_print(what, run.stable ? "stable" : "unstable", run.health.fault, &a);
        if (p->noise) {
            noise_acc = a;
        } else {
            stand_t *s = &clean_stand.stand, *o = &a.stand;
            if (o->longest > s->longest) {
                s->longest = o->longest;
                s->longest_tau = o->longest_tau;
            }
            if (o->max_tau > s->max_tau) {
                s->max_tau = o->max_tau;
                s->max_ticks = o->max_ticks;
            }
            s->stands += o->stands;
        }
        if (!run.stable) {
            continue;
        }
        best_fold(&best, &a, names[i]);
        best_fold(&g_must_not_trip, &a, names[i]);
    }
    best_print("p5 stable runs", &best);
    printf("FIG stand P5 noise-free runs: %llu stands with the motor moved > %d counts; longest "
           "%llu ticks (torque span %.2f N m); largest torque span %.2f N m (%llu ticks)\n",
           (unsigned long long)clean_stand.stand.stands, STAND_MOTOR,
           (unsigned long long)clean_stand.stand.longest, (double)clean_stand.stand.longest_tau,
           (double)clean_stand.stand.max_tau, (unsigned long long)clean_stand.stand.max_ticks);
    printf("FIG stand P5 noise run: %llu stands with the motor moved > %d counts; longest %llu "
           "ticks (torque span %.2f N m); largest torque span %.2f N m (%llu ticks)\n",
           (unsigned long long)noise_acc.stand.stands, STAND_MOTOR,
           (unsigned long long)noise_acc.stand.longest, (double)noise_acc.stand.longest_tau,
           (double)noise_acc.stand.max_tau, (unsigned long long)noise_acc.stand.max_ticks);
    if (clean_stand.stand.stands == 0u) {
        fail("stand: no qualifying stand in P5's grounded runs");
    }
}

/* ---- 4: P2 and P3's grounded case ---- */

static void stand_print(const char *what, const acc_t *a)
{
    printf("FIG stand %s: %llu stands with the motor moved > %d counts; longest %llu ticks "
           "(torque span %.2f N m); largest torque span %.2f N m (%llu ticks)\n",
           what, (unsigned long long)a->stand.stands, STAND_MOTOR,
           (unsigned long long)a->stand.longest, (double)a->stand.longest_tau,
           (double)a->stand.max_tau, (unsigned long long)a->stand.max_ticks);
    if (a->g_ticks == 0u || a->stand.stands == 0u) {
        fail("stand %s: no grounded tick or no qualifying stand", what);
    }
}

/* The human cases driven as P3 drives them at its hardest (10 N m at
 * 8 Hz, 3 s, mode TORQUE) and a joint moved at 4 rad/s (zero torque),
 * observed: as test_supervision_margins, with each case's class design
 * (the joint at 4 rad/s with the knee's). */
static void drive_run(const char *name, const sim_params_t *prm, const sim_human_t *h, bool torque)
{
    static acc_t a;
    a = (acc_t){.ticks = 0u};
    hook_into(&a);
    static sim_loop_t l;
    if (sim_loop_init(&l, prm, h) != FJA_OK ||
        sim_loop_enable(&l, SIM_CONTROL_FULL, torque ? FJA_MODE_TORQUE : FJA_MODE_ZERO_TORQUE) !=
            FJA_OK) {
        fail("drive %s did not start", name);
        hook_into(NULL);
        return;
    }
    for (uint32_t n = 0; n < 3000u; ++n) {
        if (torque &&
            sim_loop_set_torque(&l, 10.0 * sin(FJA_TWO_PI * 8.0 * 1.0e-3 * (double)n)) != FJA_OK) {
            fail("drive %s: a command refused", name);
        }
        sim_loop_tick(&l, NULL);
    }
    hook_into(NULL);
    char what[48];
    (void)snprintf(what, sizeof what, "drive %s", name);
    acc_print(what, "-", fja_app_telemetry(&l.app)->fault_causes, &a);
    best_fold(&g_must_not_trip, &a, name);
}

static void protocol_section(void)
{
    sim_params_t prm;
    default_params(&prm);
    prm.observer = &g_hook.obs;
    static acc_t a1, a2, a3, a4, a6;
    static sim_p1_result_t p1;
    static sim_p2_result_t p2;
    static sim_p3_result_t p3;
    static sim_p4_result_t p4;
    static sim_p6_result_t p6;
    uint32_t fault = 0u;
    hook_into(&a1);
    if (sim_p1_run(&prm, &p1) != FJA_OK) {
        fail("P1 did not run");
    }
    hook_into(NULL);
    for (size_t i = 0; i < 3u; ++i) {
        fault |= p1.rows[i].health.fault;
    }
    for (size_t i = 0; i < SIM_EFFORT_CLASSES; ++i) {
        fault |= p1.class_health[i].fault;
    }
    acc_print("P1", "-", fault, &a1);
    best_fold(&g_must_not_trip, &a1, "P1");
    hook_into(&a2);
    if (sim_p2_run(&prm, &p2) != FJA_OK) {
        fail("P2 did not run");
    }
    hook_into(NULL);
    acc_print("P2", "-", p2.health.fault, &a2);
    {
        /* P2 and P6 unobserved: the observed runs must give the same figures */
        sim_params_t plain = prm;
        plain.observer = NULL;
        static sim_p2_result_t q2;
        if (sim_p2_run(&plain, &q2) != FJA_OK || q2.slope != p2.slope || q2.offset != p2.offset ||
            q2.max_dev != p2.max_dev) {
            fail("P2: the observed run differs from the simulator's");
        }
    }
    best_fold(&g_must_not_trip, &a2, "P2");
    hook_into(&a3);
    if (sim_p3_run(&prm, &p3) != FJA_OK || p3.n_cases != SIM_P3_CASES) {
        fail("P3 did not run");
    }
    hook_into(NULL);
    fault = 0u;
    for (size_t i = 0; i < p3.n_cases; ++i) {
        fault |= p3.cases[i].health.fault;
    }
    acc_print("P3", "-", fault, &a3);
    best_fold(&g_must_not_trip, &a3, "P3");
    hook_into(&a4);
    if (sim_p4_run(&prm, &p4, NULL) != FJA_OK) {
        fail("P4 did not run");
    }
    hook_into(NULL);
    fault = p4.health_none.fault | p4.health_full.fault;
    for (size_t i = 0; i < SIM_EFFORT_CLASSES; ++i) {
        fault |= p4.class_health_full[i].fault;
    }
    acc_print("P4", "-", fault, &a4);
    best_fold(&g_must_not_trip, &a4, "P4");
    hook_into(&a6);
    if (sim_p6_run(&prm, &p6) != FJA_OK || p6.n_runs == 0u) {
        fail("P6 did not run");
    }
    hook_into(NULL);
    fault = 0u;
    for (size_t i = 0; i < p6.n_runs; ++i) {
        fault |= p6.runs[i].stab.health.fault;
        for (size_t k = 0; k < SIM_P6_CASES; ++k) {
            fault |= p6.runs[i].cases[k].health.fault;
        }
    }
    acc_print("P6", "-", fault, &a6);
    {
        sim_params_t plain = prm;
        plain.observer = NULL;
        static sim_p6_result_t q6;
        if (sim_p6_run(&plain, &q6) != FJA_OK || q6.n_runs != p6.n_runs) {
            fail("P6: the unobserved run did not run");
        }
        for (size_t i = 0; i < q6.n_runs && i < p6.n_runs; ++i) {
            if (q6.runs[i].stable != p6.runs[i].stable ||
                !same_d(q6.runs[i].p4_ratio, p6.runs[i].p4_ratio) ||
                !same_d(q6.runs[i].stab.hold_ac_rms_nm, p6.runs[i].stab.hold_ac_rms_nm) ||
                !same_d(q6.runs[i].cases[1].bw_3db_hz, p6.runs[i].cases[1].bw_3db_hz)) {
                fail("P6 d = %u: the observed run differs from the simulator's",
                     (unsigned)p6.runs[i].delay_ticks);
            }
        }
    }
    best_fold(&g_must_not_trip, &a6, "P6");
    stand_print("P2", &a2);
    stand_print("P3 grounded", &a3);
    sim_case_t cases[SIM_P3_CASES];
    const size_t n = sim_p3_cases(&prm, cases);
    for (size_t i = 0; i < n; ++i) {
        sim_params_t c;
        sim_params_for_class(&prm, cases[i].cls, &c);
        drive_run(cases[i].name, &c, &cases[i].human, true);
    }
    sim_params_t knee;
    sim_params_for_class(&prm, SIM_CLASS_KNEE, &knee);
    const sim_human_t fast = {.kind = SIM_HUMAN_VELOCITY, .velocity_rad_s = 4.0};
    drive_run("velocity 4 rad/s", &knee, &fast, false);
    if (g_hook.errors != 0u) {
        fail("hook: %u errors", g_hook.errors);
    }
}

/* ---- 5: reading noise ---- */

typedef struct {
    double var_sum;
    unsigned n_var;
    double clip_worst;
    double power[NOISE_MAX_N / 2u + 1u];
    unsigned n_spec;
    unsigned runs2, longest, chained;
    unsigned faulted;
    double bin_hz;
    size_t n_bins;
} noise_row_t;

static void noise_seed(const char *name, const char *const *sets, size_t n_sets, double joint_rad,
                       uint64_t seed, noise_row_t *row)
{
    sim_params_t base, prm;
    default_params(&base);
    base.noise_joint_rad = joint_rad;
    base.noise_motor_rad = NOISE_MOTOR;
    base.noise_seed = seed;
    for (size_t i = 0; i < n_sets; ++i) {
        char key[96];
        const char *eq = strchr(sets[i], '=');
        const size_t kn = eq != NULL ? (size_t)(eq - sets[i]) : 0u;
        if (eq == NULL || kn >= sizeof key) {
            fail("noise: bad setting %s", sets[i]);
            return;
        }
        memcpy(key, sets[i], kn);
        key[kn] = '\0';
        if (sim_params_set(&base, key, eq + 1, NULL, 0u) != FJA_OK) {
            fail("noise: setting %s refused", sets[i]);
            return;
        }
    }
    sim_case_t cases[SIM_P3_CASES];
    const size_t nc = sim_p3_cases(&base, cases);
    const sim_case_t *c = NULL;
    for (size_t i = 0; i < nc; ++i) {
        c = strcmp(cases[i].name, name) == 0 ? &cases[i] : c;
    }
    if (c == NULL) {
        fail("noise: no case %s", name);
        return;
    }
    sim_params_for_class(&base, c->cls, &prm);
    static sim_loop_t l;
    if (sim_loop_init(&l, &prm, &c->human) != FJA_OK ||
        sim_loop_enable(&l, SIM_CONTROL_FULL, FJA_MODE_ZERO_TORQUE) != FJA_OK) {
        fail("noise: %s did not start", name);
        return;
    }
    const double tick_s = l.plant.cfg.tick_s;
    const uint64_t n_all = (uint64_t)llround(NOISE_RUN_S / tick_s);
    const uint64_t n_drop = (uint64_t)llround(NOISE_DROP_S / tick_s);
    const double nm_per_a = l.plant.cfg.gear_ratio * l.plant.cfg.torque_constant_nm_a;
    static double cmd[NOISE_MAX_N];
    static signed char lim[NOISE_MAX_N];
    size_t m = 0u;
    for (uint64_t k = 0; k < n_all; ++k) {
        sim_sample_t s;
        sim_loop_tick(&l, &s);
        if (fja_app_telemetry(&l.app)->fault_code != FJA_FAULT_NONE) {
            row->faulted++;
            break;
        }
        if (k < n_drop || m >= NOISE_MAX_N) {
            continue;
        }
        cmd[m] = s.current_cmd_a * nm_per_a;
        const bool at = (s.status & FJA_STATUS_TORQUE_CLIPPED) != 0u ||
                        fabs(s.current_applied_a) >= l.plant.cfg.current_limit_a;
        lim[m] = (signed char)(at ? (cmd[m] > 0.0 ? 1 : -1) : 0);
        m++;
    }
    if (m < 16u) {
        fail("noise: %s window of %zu ticks", name, m);
        return;
    }
    /* variance as test_noise_tolerance forms it (about the first sample) */
    double sum = 0.0, sum_sq = 0.0;
    unsigned clip = 0u;
    for (size_t i = 0; i < m; ++i) {
        sum += cmd[i] - cmd[0];
        sum_sq += (cmd[i] - cmd[0]) * (cmd[i] - cmd[0]);
        clip += lim[i] != 0 ? 1u : 0u;
    }
    const double mean_d = sum / (double)m;
    row->var_sum += fmax(sum_sq / (double)m - mean_d * mean_d, 0.0);
    row->n_var++;
    row->clip_worst = fmax(row->clip_worst, (double)clip / (double)m);
    /* the spectrum of the window, its mean removed */
    const double mean = cmd[0] + mean_d;
    const size_t nb = m / 2u;
    row->n_bins = nb;
    row->bin_hz = 1.0 / ((double)m * tick_s);
    static double cs[NOISE_MAX_N], sn[NOISE_MAX_N];
    for (size_t i = 0; i < m; ++i) {
        cs[i] = cos(FJA_TWO_PI * (double)i / (double)m);
        sn[i] = sin(FJA_TWO_PI * (double)i / (double)m);
    }
    for (size_t b = 1; b <= nb; ++b) {
        double re = 0.0, im = 0.0;
        for (size_t i = 0; i < m; ++i) {
            const size_t ph = (b * i) % m;
            re += (cmd[i] - mean) * cs[ph];
            im -= (cmd[i] - mean) * sn[ph];
        }
        row->power[b] += (re * re + im * im) / (double)NOISE_SEEDS;
    }
    row->n_spec++;
    /* runs at the limit */
    size_t i = 0u;
    long last_start = -1000000;
    int last_sign = 0;
    while (i < m) {
        if (lim[i] == 0) {
            ++i;
            continue;
        }
        const int sg = lim[i];
        size_t j = i;
        while (j < m && lim[j] == sg) {
            ++j;
        }
        const unsigned len = (unsigned)(j - i);
        row->longest = len > row->longest ? len : row->longest;
        if (len >= 2u) {
            row->runs2++;
            if (last_sign == -sg && (long)i - last_start <= (long)CHAIN_TICKS) {
                row->chained++;
            }
            last_start = (long)i;
            last_sign = sg;
        }
        i = j;
    }
}

static void noise_row(const char *label, const char *name, const char *const *sets, size_t n_sets,
                      double joint_rad)
{
    static noise_row_t row;
    memset(&row, 0, sizeof row);
    for (uint64_t seed = 1u; seed <= NOISE_SEEDS; ++seed) {
        noise_seed(name, sets, n_sets, joint_rad, seed, &row);
    }
    if (row.n_var != NOISE_SEEDS || row.n_spec != NOISE_SEEDS) {
        fail("noise %s: %u of %u seeds gave a window", label, row.n_var, NOISE_SEEDS);
        return;
    }
    double total = 0.0;
    for (size_t b = 1; b <= row.n_bins; ++b) {
        total += row.power[b];
    }
    double acc = 0.0, f25 = NAN, f75 = NAN;
    for (size_t b = 1; b <= row.n_bins; ++b) {
        acc += row.power[b];
        if (isnan(f25) && acc >= 0.25 * total) {
            f25 = (double)b * row.bin_hz;
        }
        if (isnan(f75) && acc >= 0.75 * total) {
            f75 = (double)b * row.bin_hz;
        }
    }
    double best = -1.0, peak_hz = NAN;
    for (double lo = 0.0; lo < 0.5 / 1.0e-3; lo += PEAK_BAND_HZ) {
        double p = 0.0;
        for (size_t b = 1; b <= row.n_bins; ++b) {
            const double f = (double)b * row.bin_hz;
            p += (f >= lo && f < lo + PEAK_BAND_HZ) ? row.power[b] : 0.0;
        }
        if (p > best) {
            best = p;
            peak_hz = lo + 0.5 * PEAK_BAND_HZ;
        }
    }
    printf("FIG noise %-16s %-8s joint %.0e rad: cmd_rms %.2f N m, at limit %.2f %% of the "
           "ticks (worst seed); half the power %.0f to %.0f Hz, peak %.1f Hz; runs at the limit "
           "of 2 ticks or more %u (longest %u), of them following one of the other sign within "
           "%u ticks %u; faulted seeds %u of %u\n",
           label, name, joint_rad, sqrt(row.var_sum / (double)row.n_var), 100.0 * row.clip_worst,
           f25, f75, peak_hz, row.runs2, row.longest, CHAIN_TICKS, row.chained, row.faulted,
           NOISE_SEEDS);
}

static void noise_section(void)
{
    static const char *const shared[] = {
        "grounded.ctrl.design.ph_order=3",       "grounded.ctrl.design.ph_taps=7",
        "grounded.ctrl.design.ph_hz=54",         "grounded.ctrl.design.ph_zeta=1",
        "grounded.ctrl.design.ph_extra_poles=1", "grounded.ctrl.design.ph_extra_hz=150"};
    static const char *const names[] = {"grounded", "ankle_f", "knee_f", "knee_m", "hip_m"};
    const double levels[2] = {0.0, NOISE_JOINT};
    for (size_t k = 0; k < 2u; ++k) {
        noise_row("shared design", "grounded", shared, sizeof shared / sizeof shared[0], levels[k]);
        for (size_t i = 0; i < sizeof names / sizeof names[0]; ++i) {
            noise_row("class design", names[i], NULL, 0u, levels[k]);
        }
    }
}

/* The commissioning runs, observed: the joint-encoder calibration (the CAL
 * protocol's run, its default error, on the bench link) and an
 * identification (its default excitation, 0.5 s of tail), as
 * test_sensor_frozen runs them. */
static void commissioning_section(void)
{
    sim_params_t prm;
    default_params(&prm);
    sim_cal_default_error(&prm);
    prm.observer = &g_hook.obs;
    static acc_t ac, ai;
    static sim_cal_result_t cal;
    hook_into(&ac);
    if (sim_cal_procedure(&prm, &cal) != FJA_OK || cal.state != FJA_CAL_DONE) {
        fail("the calibration run did not run to its end");
    }
    hook_into(NULL);
    acc_print("calibration run", "-", 0u, &ac);
    best_fold(&g_must_not_trip, &ac, "calibration run");
    default_params(&prm);
    prm.observer = &g_hook.obs;
    fja_ident_cfg_t icfg;
    sim_ident_cfg_default(&icfg);
    static sim_ident_result_t id;
    hook_into(&ai);
    if (sim_ident_run(&prm, &icfg, 0.5, NULL, NULL, &id) != FJA_OK || id.ticks <= 1000u) {
        fail("the identification did not run");
    }
    hook_into(NULL);
    acc_print("identification", "-", id.fault, &ai);
    best_fold(&g_must_not_trip, &ai, "identification");
}

int main(int argc, char **argv)
{
    (void)argv;
    if (argc > 1) {
        fprintf(stderr, "usage: fja_frozen_probe (no arguments; see the header comment)\n");
        return 2;
    }
    slow_section();
    held_section();
    p5_section();
    protocol_section();
    commissioning_section();
    best_print("every run above but P5's unstable ones", &g_must_not_trip);
    noise_section();
    if (g_hook.errors != 0u) {
        fail("hook: %u errors", g_hook.errors);
    }
    if (g_failures != 0u) {
        printf("PROBE FAILED: %u failures\n", g_failures);
        return 1;
    }
    printf("PROBE OK\n");
    return 0;
}
