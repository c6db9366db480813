// SPDX-License-Identifier: Apache-2.0
/*
 * sim_p1.c - P1, impedance at zero desired torque (Table I, Fig. 7), over
 * the start phases within one joint count.
 */
#include <math.h>
#include <stddef.h>

#include "sim_analysis.h"
#include "sim_proto_util.h"
#include "sim_protocols.h"
#include "fja_math.h"

static const double k_velocities[SIM_P1_POINTS] = {-2.0, -1.0, -0.5, -0.2, -0.1,
                                                   0.1,  0.2,  0.5,  1.0,  2.0};

sim_joint_class_t sim_effort_class(size_t i)
{
    static const sim_joint_class_t k_classes[SIM_EFFORT_CLASSES] = {SIM_CLASS_ANKLE, SIM_CLASS_KNEE,
                                                                    SIM_CLASS_HIP};
    return i < SIM_EFFORT_CLASSES ? k_classes[i] : SIM_CLASS_COUNT;
}

double sim_p1_velocity(size_t i)
{
    return i < SIM_P1_POINTS ? k_velocities[i] : 0.0;
}

/* Mean resistive torque at one velocity from theta0, the part of it the
 * joint reading's own error would give a motor that followed the reading
 * (-k times the mean reading error over the same window), and the part the
 * motor reading's error gives (+k times its mean error). */
static int run_velocity(const sim_params_t *prm, sim_control_t control, double theta0, double omega,
                        double *tau_r_mean, double *floor_tau_r, double *motor_floor_tau_r,
                        sim_effort_t *effort, sim_health_t *health)
{
    const sim_human_t human = {
        .kind = SIM_HUMAN_VELOCITY, .theta0_rad = theta0, .velocity_rad_s = omega};
    sim_window_t w;
    const int rc = sim_run_zero_torque_window(prm, control, &human, prm->p1_discard_s,
                                              prm->p1_average_s, NULL, &w, health);
    if (rc != FJA_OK) {
        return rc;
    }
    *tau_r_mean = -w.tau_a_mean;
    const double k = prm->plant_stiffness_nm_rad * (1.0 + prm->perturb_stiffness);
    *floor_tau_r = -k * w.read_err_mean_rad;
    *motor_floor_tau_r = k * w.motor_read_err_mean_rad;
    sim_effort_merge(effort, &w.effort);
    return FJA_OK;
}

/* The fit a1 + a2 sgn(w) + a3 w of tau over the ten velocities; a failed
 * fit leaves NAN, which no target accepts. */
static int fit(const double tau[SIM_P1_POINTS], double a[3])
{
    const int rc = sim_fit_impedance(k_velocities, tau, SIM_P1_POINTS, a);
    if (rc != FJA_OK) {
        a[0] = a[1] = a[2] = NAN;
    }
    return rc;
}

/* Mean and worst magnitude of a[.][k] over n fits. */
static void summarise(const double (*a)[3], size_t n, double mean[3], double *a2_worst,
                      double *a3_worst)
{
    mean[0] = mean[1] = mean[2] = 0.0;
    *a2_worst = *a3_worst = 0.0;
    for (size_t j = 0; j < n; ++j) {
        for (size_t k = 0; k < 3u; ++k) {
            mean[k] += a[j][k] / (double)n;
        }
        *a2_worst = fmax(*a2_worst, fabs(a[j][1]));
        *a3_worst = fmax(*a3_worst, fabs(a[j][2]));
        if (!isfinite(a[j][1]) || !isfinite(a[j][2])) {
            *a2_worst = *a3_worst = NAN;
        }
    }
}

static void summarise_fit(const double (*a)[3], size_t n, sim_p1_fit_t *f)
{
    double m[3];
    summarise(a, n, m, &f->a2_worst, &f->a3_worst);
    f->a1 = m[0];
    f->a2 = m[1];
    f->a3 = m[2];
}

int sim_p1_run_row(const sim_params_t *prm, sim_control_t control, sim_p1_row_t *row)
{
    if (prm == NULL || row == NULL) {
        return FJA_ERR_NULL;
    }
    *row = (sim_p1_row_t){.control = control, .n_phases = prm->p1_phases};
    if (row->n_phases == 0u || row->n_phases > SIM_P1_MAX_PHASES) {
        return FJA_ERR_RANGE;
    }
    sim_health_start(&row->health);
    sim_effort_start(&row->effort);
    const double count_rad = 2.0 * FJA_PI / (double)prm->plant_joint_counts_per_rev;
    double floor_a[SIM_P1_MAX_PHASES][3];
    double motor_floor_a[SIM_P1_MAX_PHASES][3];
    double own_a[SIM_P1_MAX_PHASES][3];
    for (size_t i = 0; i < SIM_P1_POINTS; ++i) {
        row->omega_rad_s[i] = k_velocities[i];
    }
    for (size_t j = 0; j < row->n_phases; ++j) {
        const double theta0 = ((double)j + 0.5) / (double)row->n_phases * count_rad;
        row->theta0_rad[j] = theta0;
        double tau[SIM_P1_POINTS];
        double tau_floor[SIM_P1_POINTS];
        double tau_motor_floor[SIM_P1_POINTS];
        double tau_own[SIM_P1_POINTS];
        for (size_t i = 0; i < SIM_P1_POINTS; ++i) {
            const int rc =
                run_velocity(prm, control, theta0, k_velocities[i], &tau[i], &tau_floor[i],
                             &tau_motor_floor[i], &row->effort, &row->health);
            if (rc != FJA_OK) {
                return rc;
            }
            tau_own[i] = tau[i] - tau_floor[i] - tau_motor_floor[i];
            const double n = (double)row->n_phases;
            row->tau_r_nm[i] += tau[i] / n;
            row->floor_tau_r_nm[i] += tau_floor[i] / n;
            row->motor_floor.tau_r_nm[i] += tau_motor_floor[i] / n;
            row->own.tau_r_nm[i] += tau_own[i] / n;
        }
        int rc = fit(tau, row->phase_a[j]);
        if (rc == FJA_OK) {
            rc = fit(tau_floor, floor_a[j]);
        }
        if (rc == FJA_OK) {
            rc = fit(tau_motor_floor, motor_floor_a[j]);
        }
        if (rc == FJA_OK) {
            rc = fit(tau_own, own_a[j]);
        }
        if (rc != FJA_OK) {
            return rc;
        }
    }
    double m[3];
    summarise((const double(*)[3])row->phase_a, row->n_phases, m, &row->a2_worst, &row->a3_worst);
    row->a1 = m[0];
    row->a2 = m[1];
    row->a3 = m[2];
    summarise((const double(*)[3])floor_a, row->n_phases, m, &row->floor_a2_worst,
              &row->floor_a3_worst);
    row->floor_a1 = m[0];
    row->floor_a2 = m[1];
    row->floor_a3 = m[2];
    summarise_fit((const double(*)[3])motor_floor_a, row->n_phases, &row->motor_floor);
    summarise_fit((const double(*)[3])own_a, row->n_phases, &row->own);
    return FJA_OK;
}

int sim_p1_run(const sim_params_t *base, sim_p1_result_t *res)
{
    if (base == NULL || res == NULL) {
        return FJA_ERR_NULL;
    }
    sim_params_t knee;
    sim_params_for_class(base, SIM_CLASS_KNEE, &knee);
    const sim_control_t rows[3] = {SIM_CONTROL_NONE, SIM_CONTROL_PD, SIM_CONTROL_FULL};
    for (size_t r = 0; r < 3u; ++r) {
        const int rc = sim_p1_run_row(&knee, rows[r], &res->rows[r]);
        if (rc != FJA_OK) {
            return rc;
        }
    }
    /* The full row with each class's design; the knee's is the row above. */
    for (size_t i = 0; i < SIM_EFFORT_CLASSES; ++i) {
        const sim_joint_class_t c = sim_effort_class(i);
        if (c == SIM_CLASS_KNEE) {
            res->class_effort[i] = res->rows[2].effort;
            res->class_health[i] = res->rows[2].health;
            continue;
        }
        sim_params_t prm;
        sim_params_for_class(base, c, &prm);
        sim_p1_row_t row;
        const int rc = sim_p1_run_row(&prm, SIM_CONTROL_FULL, &row);
        res->class_effort[i] = row.effort;
        res->class_health[i] = row.health;
        if (rc != FJA_OK) {
            return rc;
        }
    }
    return FJA_OK;
}
