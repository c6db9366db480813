// SPDX-License-Identifier: Apache-2.0
/*
 * sim_proto_util.h - helpers shared by the protocol modules (internal to
 * host_sim; not part of the fja_sim_core interface).
 */
#ifndef SIM_PROTO_UTIL_H
#define SIM_PROTO_UTIL_H

#include <stdbool.h>
#include <stdint.h>
#include <stdio.h>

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

/** Averages over the window of sim_run_zero_torque_window (0 when it is empty). */
typedef struct {
    double tau_a_mean;              /**< mean of tau_A */
    double tau_a_mean_sq;           /**< mean of tau_A^2 */
    double tau_a_ac_rms;            /**< RMS of tau_A about its mean */
    double read_err_mean_rad;       /**< mean of the joint reading's quantisation error */
    double motor_read_err_mean_rad; /**< mean of the motor reading's quantisation error */
    sim_effort_t effort;            /**< the motor torque command over the window */
} sim_window_t;

/** Whether the tick of s was at the current limit (see sim_protocols.h). */
bool sim_sample_at_limit(const sim_loop_t *l, const sim_sample_t *s);

/**
 * The run P1 and P4 share: the joint follows the ideal source `human` from
 * steady motion, the firmware is in zero-torque mode with `control`; after
 * discard_s, the samples of the next average_s are averaged into *w.  With
 * csv set, each sample of the window is written as
 * `control,t_s,theta_h_rad,tau_a_nm,cmd_nm`.
 * @retval FJA_OK *w filled
 * @retval FJA_ERR_NULL prm or human is NULL
 * @retval FJA_ERR_RANGE a plant or delay parameter out of range
 * @retval FJA_ERR_SIM_FIRMWARE the firmware refused its configuration or a command
 */
int sim_run_zero_torque_window(const sim_params_t *prm, sim_control_t control,
                               const sim_human_t *human, double discard_s, double average_s,
                               FILE *csv, sim_window_t *w, sim_health_t *health);

#endif /* SIM_PROTO_UTIL_H */
