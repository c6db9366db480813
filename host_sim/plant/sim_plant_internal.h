// SPDX-License-Identifier: Apache-2.0
/*
 * sim_plant_internal.h - what the files of the plant model share (not an
 * API: only host_sim/plant/sim_plant*.c include it).  The model and the public
 * calls are in sim_plant.h; the files are
 *   sim_plant.c           init, the set calls, the tick (sim_plant_step)
 *   sim_plant_cfg.c       the default configuration and its checks
 *   sim_plant_human.c     the prescribed human joint (grounded, sources)
 *   sim_plant_motor.c     motor + current loop: exact substep transitions
 *   sim_plant_friction.c  stick / slip, reversal and breakaway events
 *   sim_plant_rk4.c       the RK4 integrator (the reference method)
 *   sim_plant_swing.c     the swinging joint's exact integrator (the tick)
 *   sim_plant_swing_init.c   its tables, made at init
 *   sim_plant_encoders.c  the two encoders
 */
#ifndef SIM_PLANT_INTERNAL_H
#define SIM_PLANT_INTERNAL_H

#include <math.h>
#include <stddef.h>
#include <stdbool.h>
#include <stdint.h>

#include "sim_plant.h"

#include "fja_math.h"

/* The event handlers run a few times per reversal of the motion; keeping
 * them out of line keeps the per-substep path small (host code only). */
#if defined(__GNUC__)
#define SIM_COLD __attribute__((noinline, cold))
#else
#define SIM_COLD
#endif

/* Mechanical state integrated by RK4. */
typedef struct {
    double th_m, w_m, th_h, w_h;
} sim_x_t;

#define N_HALF (2u * SIM_PLANT_MAX_SUBSTEPS + 1u)

/* Per-tick inputs, at the 2 S + 1 half-substep points m (time m h / 2), and
 * for the exact transition per substep j (profile amplitudes, N m). */
typedef struct {
    double tau_m[N_HALF];                                 /* motor torque */
    double th_src[N_HALF];                                /* prescribed joint angle */
    double u[SIM_PLANT_MAX_SUBSTEPS][SIM_PROFILE_COUNT_]; /* exact: inputs without friction */
    double i_cmd; /* current command of the tick (after the clamp) */
    double di;    /* actual current at the tick start minus i_cmd */
} sim_tick_in_t;

/* Motor torque at local time t of the tick (the lag solved exactly). */
static inline double tau_m_at(const sim_plant_t *p, const sim_tick_in_t *in, double t_local)
{
    const double tau = p->cfg.current_tau_s;
    const double decay = tau > 0.0 ? exp(-t_local / tau) : 0.0;
    return p->torque_per_amp_nm * (in->i_cmd + in->di * decay);
}

/* Joint angle at local time t when it is prescribed (not SWING). */
static inline double th_src_at(const sim_plant_t *p, double t_local)
{
    return sim_plant_source_theta_rad(&p->cfg.human, p->t_s + t_local);
}

/* Shared between the files of the plant (see each definition). */
int plant_check_cfg(const sim_plant_cfg_t *c);
void plant_compute_zoh(sim_plant_t *p);
void plant_substep_exact(sim_plant_t *p, sim_x_t *x, const sim_tick_in_t *in, uint32_t j);
void plant_fill_exact_inputs(const sim_plant_t *p, sim_tick_in_t *in);
void plant_fill_tick_inputs(const sim_plant_t *p, double i_cmd, sim_tick_in_t *in);
bool plant_tick_exact_fast(sim_plant_t *p, const sim_tick_in_t *in, sim_x_t *x);
void plant_rk4_span(const sim_plant_t *p, const sim_tick_in_t *in, sim_x_t *x, double t0, double dt,
                    double fric);
void plant_substep_rk4(sim_plant_t *p, sim_x_t *x, const sim_tick_in_t *in, uint32_t j);
void plant_update_stick(sim_plant_t *p, const sim_x_t *x, double tau_m, double th_src);
double plant_friction(const sim_plant_t *p);
void plant_end_substep(sim_plant_t *p, const sim_tick_in_t *in, const sim_x_t *x0, uint32_t j,
                       sim_x_t *x1);
#define PLANT_SW_SERIES_MAX 40 /* highest degree of the swinging joint's event series */

/** Tables of the swinging joint's exact integrator; false when its
 *  conditions do not hold for cfg (then RK4 integrates the joint). */
bool plant_swing_init(sim_plant_t *p);
/** One tick of the swinging joint, exact integrator, from x (in place). */
void plant_step_swing(sim_plant_t *p, double i_cmd, sim_x_t *x);

#endif /* SIM_PLANT_INTERNAL_H */
