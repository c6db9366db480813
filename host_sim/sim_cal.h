// SPDX-License-Identifier: Apache-2.0
/*
 * sim_cal.h - protocol CAL: the firmware's joint-encoder calibration run
 * (fja_app.h, "Joint-encoder calibration") against a plant whose joint
 * encoder has the periodic error of the enc_err_* keys, then P1 (full row)
 * and P4 with and without the fitted calibration.
 *
 * The run: a bare output link (SIM_HUMAN_SWING, cal_link_inertia_kgm2,
 * cal_link_damping_nms_rad, no gravity: the simulated bench with nothing
 * attached) starting at rest at CAL_START_RAD; 50 ticks DISABLED so both
 * encoders are read, then ARM_IDENT and START_CAL at cal_speed_rad_s
 * through fja_app_command, ticked until the run ends.  The fit is read
 * with fja_app_cal_result and compared with the plant's true coefficients
 * (sim_plant_joint_err_coeffs).
 *
 * The comparison, each a fresh firmware (a reboot after the SAVE): the
 * error-free encoder (enc_err_* zero), the encoder with its error and no
 * calibration, with the oracle calibration (the plant's true
 * coefficients), and with the fitted one.  Figures: P1's full row (a1, a2,
 * a3 means, a2_worst, a3_worst, cmd_rms) and P4's rms_full and
 * cmd_rms_full.  The ratio of a calibrated figure to the error-free one is
 * formed for |a2|, a2_worst, a3_worst and P4 rms_full (the figures the
 * targets bound); |a1| and |a3|, means over the phases that are
 * near zero for an ideal encoder, are reported beside their absolute
 * targets instead.
 *
 * In process only (the firmware's calibration state is read directly):
 * FJA_ERR_RANGE with prm->remote set.
 */
#ifndef SIM_CAL_H
#define SIM_CAL_H

#include <stdio.h>

#include "fja_err.h"
#include "sim_params.h"
#include "sim_plant.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Where the calibration run's link starts, rad (any angle will do; not a round one). */
#define CAL_START_RAD 0.3

/**
 * The calibration bench: a bare output link (SIM_HUMAN_SWING with the
 * cal_link_* keys, no gravity) at rest at CAL_START_RAD.  Protocol CAL runs
 * on it, and so does fja_vdrive --human free.
 */
sim_human_t sim_cal_bench_link(const sim_params_t *prm);

/** The encoder cases of the comparison. */
typedef enum {
    SIM_CAL_IDEAL = 0,  /**< no error */
    SIM_CAL_UNCAL = 1,  /**< the error, no calibration */
    SIM_CAL_ORACLE = 2, /**< the error, the plant's true coefficients */
    SIM_CAL_FITTED = 3, /**< the error, the run's fit */
    SIM_CAL_CASES = 4
} sim_cal_case_t;

typedef struct {
    double a1, a2, a3, a2_worst, a3_worst, cmd_rms;
    double floor_a3; /**< P1's encoder floor: a3, mean over the phases (test_p1's target) */
    double p4_rms_full, p4_cmd_rms_full;
    uint32_t fault; /**< faults latched in any of the runs */
} sim_cal_figures_t;

typedef struct {
    /* the calibration run */
    int state;              /**< fja_cal_state_t at its end */
    double duration_s;      /**< simulated time of the run */
    double residual_counts; /**< RMS of the bin means about the fit */
    double max_dev_counts;  /**< largest sample's distance from the first */
    double max_abs_tau_nm;  /**< largest |true spring torque| during the run */
    double true_cos[SIM_PLANT_ENC_HARMONICS], true_sin[SIM_PLANT_ENC_HARMONICS];
    double fit_cos[SIM_PLANT_ENC_HARMONICS], fit_sin[SIM_PLANT_ENC_HARMONICS];
    double coef_err_max_counts; /**< largest |fit - true| of any coefficient */
    /* the comparison */
    sim_cal_figures_t fig[SIM_CAL_CASES];
    double ratio_a2, ratio_a2_worst, ratio_a3_worst, ratio_p4; /**< fitted / ideal */
    double ratio_worst;                                        /**< the largest of the four */
} sim_cal_result_t;

/** Name of a case: "ideal", "uncalibrated", "oracle", "calibrated". */
const char *sim_cal_case_name(sim_cal_case_t c);

/** Name of a fja_cal_state_t: "done", "rejected_coverage", ... */
const char *sim_cal_state_name(int state);

/**
 * The calibration run alone (see the header comment): fills the run's part
 * of *res.  FJA_OK (whatever the run's outcome: res->state), or a fja_err_t.
 * @retval FJA_OK the run ended (its outcome in res->state)
 * @retval FJA_ERR_NULL prm or res is NULL
 * @retval FJA_ERR_RANGE a remote firmware (prm->remote), or the plant or delay parameters
 * @retval FJA_ERR_SIM_FIRMWARE the firmware refused its configuration, ARM_IDENT or START_CAL
 */
int sim_cal_procedure(const sim_params_t *prm, sim_cal_result_t *res);

/** The error the CAL protocol runs with unless given (docs/controller.md, "Joint-encoder
 * calibration"). */
void sim_cal_default_error(sim_params_t *prm);

/**
 * The whole protocol: the run, then the comparison (skipped, NAN, if the run was refused).
 * @retval FJA_OK the run and, when it was accepted, the comparison ran
 * @retval FJA_ERR_NULL prm or res is NULL
 * @retval FJA_ERR_RANGE as sim_cal_procedure, or a P1 or P4 parameter of a comparison run
 * @retval FJA_ERR_SIM_FIRMWARE the firmware refused a configuration or a command
 * @retval FJA_ERR_SIM_IO out of memory for a comparison run
 */
int sim_cal_run(const sim_params_t *prm, sim_cal_result_t *res);

/* Its reports: sim_report.h. */

#ifdef __cplusplus
}
#endif

#endif /* SIM_CAL_H */
