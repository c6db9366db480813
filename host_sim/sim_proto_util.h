/*
 * sim_proto_util.h - helpers shared by the protocol modules (internal to
 * host_sim; not part of the fja_sim_core interface).
 */
#ifndef SIM_PROTO_UTIL_H
#define SIM_PROTO_UTIL_H

#include <stdint.h>

#include "sim_loop.h"
#include "sim_protocols.h"

/** Whole ticks in duration_s at the plant's tick (rounded to nearest). */
uint64_t sim_ticks_for(const sim_loop_t *l, double duration_s);

/** Start a health record. */
void sim_health_start(sim_health_t *h);

/** Fold one sample into a health record. */
void sim_health_add(sim_health_t *h, const sim_sample_t *s);

/** Fold record b into a. */
void sim_health_merge(sim_health_t *a, const sim_health_t *b);

/**
 * Put the plant in steady motion with the joint: motor velocity omega, and
 * the passive deflection (no control) or zero deflection (controlled).
 */
void sim_start_steady_motion(sim_loop_t *l, sim_control_t control, double theta_h_rad,
                             double omega_rad_s);

#endif /* SIM_PROTO_UTIL_H */
