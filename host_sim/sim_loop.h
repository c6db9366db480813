// SPDX-License-Identifier: Apache-2.0
/*
 * sim_loop.h - one closed loop: the plant, the simulator HAL and the real
 * firmware application step (fja_app_step), ticked at 1 kHz.
 *
 * One tick (sim_loop_tick), in the order of docs/protocols.md's timing row:
 *   1. sample: the plant's true state at t_n (true spring torque
 *      k (th_m - th_h) is what the protocols report as tau_A and tau_r);
 *   2. fja_hal_sim_latch: both encoders latched at t_n, quantised;
 *   3. fja_app_step: the firmware reads them, runs the controller, writes the
 *      current command through the HAL; the frames it sent (telemetry) are
 *      dropped unless keep_tx is set, so a test can read them from the HAL;
 *   4. under the cia402 actuation (prm->actuation), the command becomes the
 *      drive's target torque: x = i K_t 10^6 / cia402_rated_torque_mnm per
 *      mille, quantised by fja_quant (the code hal/cia402 sends with; reset
 *      while the fault output is active, as the drive leaves operation
 *      enabled) and back to the current i_q = q 0x6076 / (K_t 10^6);
 *   5. the command enters a delay line of delay_ticks ticks (0: none; the
 *      cia402 actuation's synchronous PDO is one of them), and the plant
 *      integrates [t_n, t_n+1] with it held (zero-order hold).
 *
 * Setpoints go through fja_app_command(), the entry the CAN protocol uses.
 *
 * Firmware configuration: fja_app_cfg_default(), with the encoder
 * resolutions set to the plant's (the firmware is configured for the
 * sensors fitted) and the ctrl_* overrides of sim_params_t applied.  The
 * command timeout stays off: the simulator commands once per experiment.
 *
 * Remote firmware (prm->remote, sim_remote_t): the same loop with the
 * firmware elsewhere, e.g. fja_node over CAN with fja_vdrive holding the
 * plant.  sim_loop_init calls start (a fresh firmware), the setpoints go
 * through command, and step 3 becomes tick: the latched readings go out,
 * the answer (current, enable, status and fault bits) comes back and is
 * applied as the simulator HAL applies fja_app_step's writes (its tag goes
 * through the delay line beside it, back to applied).  Everything
 * else (sampling, the delay line, the plant) is the same code, so a remote
 * firmware that computes what fja_app_step computes gives the same run,
 * bit for bit.
 *
 * Observer (prm->observer, sim_observer_t): a program that watches every
 * tick of the protocols' own runs (tools/bench/frozen_probe.c) without
 * re-doing the loop.  It is called when a run starts, after each latch
 * (where it may change the latched readings: a fault injected) and after
 * each firmware step; a run it leaves alone is the same, bit for bit.
 *
 * sim_loop_t holds pointers into itself (app -> app_cfg, backend -> plant,
 * hal -> backend):
 * initialise it where it will stay and never copy it.
 */
#ifndef SIM_LOOP_H
#define SIM_LOOP_H

#include <stdbool.h>
#include <stdint.h>

#include "fja_app.h"
#include "fja_hal_sim.h"
#include "fja_quant.h"
#include "fja_err.h"
#include "sim_params.h"
#include "sim_plant.h"

#ifdef __cplusplus
extern "C" {
#endif

#define SIM_LOOP_MAX_DELAY 100u

/** Which controller a protocol row runs. */
typedef enum {
    SIM_CONTROL_NONE = 0, /**< mode DISABLED: zero current (the "no control" rows) */
    SIM_CONTROL_PD = 1,   /**< FJA_STRUCT_PD_ONLY (fig. 4) */
    SIM_CONTROL_FULL = 2  /**< FJA_STRUCT_FULL (fig. 6) */
} sim_control_t;

/** What one tick saw, at t_n (before the plant moved on). */
typedef struct {
    double t_s;
    double tau_a_nm;          /**< true spring torque k (th_m - th_h) of the plant */
    double theta_m_rad;       /**< true motor angle */
    double theta_h_rad;       /**< true joint angle */
    double current_cmd_a;     /**< current the firmware commanded at this tick */
    double current_sent_a;    /**< that command as the drive takes it (cia402: quantised) */
    double current_applied_a; /**< current that entered the plant (after the delay line) */
    uint32_t status;          /**< controller status flags (FJA_STATUS_*) of this tick */
    uint32_t fault;           /**< latched controller faults (FJA_FAULT_BIT_*) */
} sim_sample_t;

/** What a remote firmware answered for one tick. */
typedef struct {
    float current_a; /**< the current it wrote */
    bool enable;     /**< false: its fault output is active */
    uint32_t status; /**< FJA_STATUS_* of the tick */
    uint32_t fault;  /**< latched FJA_FAULT_BIT_* */
    uint32_t tag;    /**< the remote's label of this answer, carried with it through the
                          delay line to `applied` (0: none) */
} sim_remote_answer_t;

/** A firmware elsewhere (see the header comment).  Each function returns 0 or a negative code. */
typedef struct sim_remote {
    int (*start)(void *ctx);
    int (*command)(void *ctx, const fja_cmd_t *cmd);
    int (*tick)(void *ctx, const fja_hal_encoder_t *motor, const fja_hal_encoder_t *joint,
                sim_remote_answer_t *ans);
    /** Optional (NULL: not called): after each tick's delay line, the tag of the answer whose
     * current enters the plant for this tick (0 while the line still holds its start). */
    void (*applied)(void *ctx, uint32_t tag);
    void *ctx;
} sim_remote_t;

struct sim_loop;

/** Watches a run tick by tick (see the header comment); NULL members are not called. */
typedef struct sim_observer {
    /** sim_loop_init, once the firmware has started: a new run on l. */
    void (*started)(void *ctx, const struct sim_loop *l);
    /** Each tick, after both encoders are latched and before the firmware reads them
     * (l->backend.motor, l->backend.joint may be changed). */
    void (*latched)(void *ctx, struct sim_loop *l);
    /** Each tick, after the firmware's step (in process: l->app has stepped; with a
     * remote, l->remote_ans holds its answer) and before the plant moves on. */
    void (*stepped)(void *ctx, const struct sim_loop *l);
    void *ctx;
} sim_observer_t;

typedef struct sim_loop {
    sim_plant_t plant;
    fja_hal_sim_t backend; /* the simulated hardware */
    fja_hal_t hal;         /* its three parts, bound for the application */
    fja_app_cfg_t app_cfg;
    fja_app_t app;
    float delay_line[SIM_LOOP_MAX_DELAY];
    uint32_t tag_line[SIM_LOOP_MAX_DELAY]; /**< the remote answers' tags beside delay_line */
    uint32_t delay_ticks;
    uint32_t delay_pos;
    bool cia402;            /**< the cia402 actuation (see the header comment) */
    fja_quant_t quant;      /**< its quantiser, per mille */
    float permille_per_amp; /**< K_t 10^6 / 0x6076 */
    uint64_t ticks;
    bool keep_tx; /**< leave the firmware's frames in the HAL's tx ring (tests read them) */
    int fw_err;   /**< fja_err_t of the last failed firmware call, 0 if none */
    const sim_remote_t *remote;     /**< prm->remote: the firmware elsewhere, or NULL */
    sim_remote_answer_t remote_ans; /**< its last answer */
    const sim_observer_t *observer; /**< prm->observer, or NULL */
} sim_loop_t;

/**
 * Build the firmware configuration a run uses (see the header comment).
 * Returns FJA_OK, or FJA_ERR_RANGE when an integer override (a filter order
 * or pole count) is not a whole number.
 * @retval FJA_OK *cfg built
 * @retval FJA_ERR_RANGE an integer override is not a whole number, or the class cannot be mounted
 */
int sim_loop_app_cfg(const sim_params_t *prm, fja_app_cfg_t *cfg);

/**
 * Initialise plant (from prm and human), HAL and firmware.  Returns FJA_OK,
 * FJA_ERR_RANGE (plant parameters, delay) or FJA_ERR_SIM_FIRMWARE (fja_app_init
 * refused; its code in l->fw_err).
 * @retval FJA_OK ready
 * @retval FJA_ERR_NULL l, prm or human is NULL
 * @retval FJA_ERR_RANGE plant parameters, delay, actuation or its CiA 402 scaling
 * @retval FJA_ERR_SIM_FIRMWARE fja_app_init (or the remote firmware's start) refused; its code in
 * l->fw_err
 */
int sim_loop_init(sim_loop_t *l, const sim_params_t *prm, const sim_human_t *human);

/**
 * Select the controller and mode through fja_app_command: NONE keeps mode
 * DISABLED; PD and FULL set the structure, then the mode.  Returns FJA_OK or
 * FJA_ERR_SIM_FIRMWARE.
 * @retval FJA_OK selected
 * @retval FJA_ERR_SIM_FIRMWARE the firmware refused a command; its code in l->fw_err
 */
int sim_loop_enable(sim_loop_t *l, sim_control_t control, fja_mode_t mode);

/**
 * Send FJA_CMD_SET_TORQUE.  Returns FJA_OK or FJA_ERR_SIM_FIRMWARE.
 * @retval FJA_OK sent
 * @retval FJA_ERR_SIM_FIRMWARE the firmware refused it; its code in l->fw_err
 */
int sim_loop_set_torque(sim_loop_t *l, double tau_des_nm);

/** One tick (see the header comment); s may be NULL. */
void sim_loop_tick(sim_loop_t *l, sim_sample_t *s);

/** Present simulated time, s. */
double sim_loop_time_s(const sim_loop_t *l);

/** Name of a control row: "none", "pd", "full". */
const char *sim_control_name(sim_control_t c);

#ifdef __cplusplus
}
#endif

#endif /* SIM_LOOP_H */
