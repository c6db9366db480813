// SPDX-License-Identifier: Apache-2.0
/*
 * sim_ident.h - the identification experiment on the simulated actuator:
 * the application's IDENT use of firmware/control/fja_ident.h, simulated.
 *
 * The joint is grounded (held at sim_params_ground_angle_rad).  The
 * experiment is the firmware's own IDENT operation (firmware/app/fja_app.h):
 * the run sends FJA_CMD_START_IDENT through fja_app_command (the entry the
 * CAN frame START_IDENT uses), then ticks the closed loop (sim_loop_tick):
 *   1. fja_hal_sim_latch: both encoders latched at t_n, quantised (plus the
 *      noise_* options);
 *   2. fja_app_step: the real application reads them (mid-count angles,
 *      sensor checks), runs the controller in FJA_MODE_DISABLED (its
 *      deflection, velocity and sensor limits active) and writes the
 *      generator's current to the HAL; a fault aborts the identification
 *      and gives zero current in the same tick; the generator's end gives
 *      zero current (DISABLED) from the next tick;
 *   3. the current written goes through the delay line (delay_ticks) and the
 *      plant integrates the tick with it held (zero-order hold).
 * The log row of the tick is read from the application's telemetry: t_n,
 * the motor and joint angles the firmware read at t_n, the current it
 * wrote (current_cmd_a; the IDENT_LOG frame carries the same figures,
 * quantised to counts and 1 mA), and the latched faults.  The run lasts the
 * sequence's length plus the tail, whatever ends the identification.
 *
 * CSV (sim_ident_write_csv): comment lines `# key = value` give the
 * experiment (gear_ratio, torque_constant_nm_a, period_s, the excitation, and
 * plant_current_tau_s: the simulated plant's current loop, which
 * tools/ident/fja_ident_fit does not read but fits), then the header
 *   t_s,theta_m_rad,theta_h_rad,current_cmd_a,fault
 * and one row per tick.  tools/ident/fja_ident_fit reads it.
 *
 * Host only, thread context; no globals.
 */
#ifndef SIM_IDENT_H
#define SIM_IDENT_H

#include <stdint.h>
#include <stdio.h>

#include "fja_ident.h"
#include "fja_err.h"
#include "sim_params.h"

#ifdef __cplusplus
extern "C" {
#endif

/** One logged tick. */
typedef struct {
    double t_s;
    float theta_m_rad;   /**< motor angle as the firmware read it */
    float theta_h_rad;   /**< joint angle as the firmware read it */
    float current_cmd_a; /**< generator output sent to the drive at this tick */
    uint32_t fault;      /**< latched controller faults (FJA_FAULT_BIT_*) */
} sim_ident_sample_t;

/** Called once per tick with its row; return nonzero to stop the run. */
typedef int (*sim_ident_sink_t)(void *user, const sim_ident_sample_t *s);

typedef struct {
    uint32_t ticks; /**< rows produced */
    uint32_t fault; /**< faults latched during the run (0: clean) */
    double max_abs_current_a;
    double max_abs_deflection_rad; /**< true |th_m - th_h| of the plant */
} sim_ident_result_t;

/**
 * Run the experiment: the generator's whole sequence plus tail_s seconds of
 * zero current (ringing out), one sink call per tick (sink may be NULL).
 * icfg's period_s and current_limit_a must be the firmware's (the
 * application uses its own; sim_ident_cfg_default gives them), its other
 * fields become the START_IDENT command.  Returns FJA_OK, FJA_ERR_NULL,
 * FJA_ERR_RANGE (tail_s, plant, period or current limit), or
 * FJA_ERR_SIM_FIRMWARE (fja_app_init or the START_IDENT command refused, e.g.
 * an amplitude above 50 % of the limit); a sink that stopped the run gives
 * FJA_ERR_SIM_IO.  A fault during the run is not
 * an error: it is reported in res->fault, and the log stops being excited.
 * @retval FJA_OK the run completed (a fault during it is in res->fault)
 * @retval FJA_ERR_NULL prm, icfg or res is NULL
 * @retval FJA_ERR_RANGE tail_s, plant, delay, period or current limit
 * @retval FJA_ERR_SIM_FIRMWARE fja_app_init or the START_IDENT command refused
 * @retval FJA_ERR_SIM_IO the sink stopped the run
 */
int sim_ident_run(const sim_params_t *prm, const fja_ident_cfg_t *icfg, double tail_s,
                  sim_ident_sink_t sink, void *user, sim_ident_result_t *res);

/**
 * The same run, written to out as CSV (see the header comment).  Returns as
 * sim_ident_run; FJA_ERR_SIM_IO when writing fails.
 * @retval FJA_OK the run completed and its rows are written
 * @retval FJA_ERR_NULL prm, icfg, out or res is NULL
 * @retval FJA_ERR_RANGE as sim_ident_run
 * @retval FJA_ERR_SIM_FIRMWARE as sim_ident_run
 * @retval FJA_ERR_SIM_IO writing failed
 */
int sim_ident_write_csv(const sim_params_t *prm, const fja_ident_cfg_t *icfg, double tail_s,
                        FILE *out, sim_ident_result_t *res);

/**
 * The excitation the identification test and fja_ident_run use by default:
 * PRBS, order 11, 25 ticks per bit, 1.0 A (17 % of the 6 A limit), no
 * bias, 20 s, seed 1, period from the firmware default (1 ms).
 */
void sim_ident_cfg_default(fja_ident_cfg_t *cfg);

#ifdef __cplusplus
}
#endif

#endif /* SIM_IDENT_H */
