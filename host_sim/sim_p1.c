/*
 * sim_p1.c - P1, impedance at zero desired torque (Table I, Fig. 7).
 */
#include <stddef.h>

#include "sim_analysis.h"
#include "sim_proto_util.h"
#include "sim_protocols.h"

static const double k_velocities[SIM_P1_POINTS] = {-2.0, -1.0, -0.5, -0.2, -0.1,
                                                   0.1,  0.2,  0.5,  1.0,  2.0};

double sim_p1_velocity(size_t i)
{
    return i < SIM_P1_POINTS ? k_velocities[i] : 0.0;
}

/* Mean resistive torque at one velocity, and the part of it the joint
 * reading's own error would give a motor that followed the reading:
 * -k times the mean reading error over the same window. */
static int run_velocity(const sim_params_t *prm, sim_control_t control, double omega,
                        double *tau_r_mean, double *floor_tau_r, sim_health_t *health)
{
    const sim_human_t human = {
        .kind = SIM_HUMAN_VELOCITY, .theta0_rad = 0.0, .velocity_rad_s = omega};
    sim_window_t w;
    const int rc = sim_run_zero_torque_window(prm, control, &human, prm->p1_discard_s,
                                              prm->p1_average_s, NULL, &w, health);
    if (rc != SIM_OK) {
        return rc;
    }
    *tau_r_mean = -w.tau_a_mean;
    *floor_tau_r = -prm->plant_stiffness_nm_rad * (1.0 + prm->perturb_stiffness) *
                   w.read_err_mean_rad;
    return SIM_OK;
}

/* The fit a1 + a2 sgn(w) + a3 w of tau over the ten velocities. */
static int fit(const double omega[SIM_P1_POINTS], const double tau[SIM_P1_POINTS], double *a1,
               double *a2, double *a3)
{
    double a[3] = {0.0, 0.0, 0.0}; /* what a failed fit leaves in the row */
    const int rc = sim_fit_impedance(omega, tau, SIM_P1_POINTS, a);
    *a1 = a[0];
    *a2 = a[1];
    *a3 = a[2];
    return rc;
}

int sim_p1_run_row(const sim_params_t *prm, sim_control_t control, sim_p1_row_t *row)
{
    if (prm == NULL || row == NULL) {
        return SIM_ERR_NULL;
    }
    *row = (sim_p1_row_t){.control = control};
    sim_health_start(&row->health);
    for (size_t i = 0; i < SIM_P1_POINTS; ++i) {
        row->omega_rad_s[i] = k_velocities[i];
        const int rc = run_velocity(prm, control, k_velocities[i], &row->tau_r_nm[i],
                                    &row->floor_tau_r_nm[i], &row->health);
        if (rc != SIM_OK) {
            return rc;
        }
    }
    const int rc = fit(row->omega_rad_s, row->tau_r_nm, &row->a1, &row->a2, &row->a3);
    if (rc != SIM_OK) {
        return rc;
    }
    return fit(row->omega_rad_s, row->floor_tau_r_nm, &row->floor_a1, &row->floor_a2,
               &row->floor_a3);
}

int sim_p1_run(const sim_params_t *prm, sim_p1_result_t *res)
{
    if (prm == NULL || res == NULL) {
        return SIM_ERR_NULL;
    }
    const sim_control_t rows[3] = {SIM_CONTROL_NONE, SIM_CONTROL_PD, SIM_CONTROL_FULL};
    for (size_t r = 0; r < 3u; ++r) {
        const int rc = sim_p1_run_row(prm, rows[r], &res->rows[r]);
        if (rc != SIM_OK) {
            return rc;
        }
    }
    return SIM_OK;
}
