/*
 * sim_p2.c - P2, linearity of the generated torque on a grounded joint (Fig. 8).
 */
#include <math.h>
#include <stddef.h>

#include "sim_analysis.h"
#include "sim_proto_util.h"
#include "sim_protocols.h"

/* Hold one desired torque; mean tau_A over the last n_avg ticks. */
static int hold(sim_loop_t *l, double tau_des, uint64_t n_hold, uint64_t n_avg, double *mean,
                sim_health_t *health)
{
    const int rc = sim_loop_set_torque(l, tau_des);
    if (rc != SIM_OK) {
        return rc;
    }
    double sum = 0.0;
    sim_sample_t s;
    for (uint64_t n = 0; n < n_hold; ++n) {
        sim_loop_tick(l, &s);
        sim_health_add(health, &s);
        if (n + n_avg >= n_hold) {
            sum += s.tau_a_nm;
        }
    }
    *mean = n_avg > 0u ? sum / (double)n_avg : 0.0;
    return SIM_OK;
}

static void summarise(sim_p2_result_t *res)
{
    double slope = NAN;
    double offset = NAN;
    double r2 = NAN;
    if (sim_fit_line(res->tau_des_nm, res->tau_a_nm, SIM_P2_HOLDS, &slope, &offset, &r2) !=
        SIM_OK) {
        slope = offset = r2 = NAN;
    }
    res->slope = slope;
    res->offset = offset;
    res->r2 = r2;
    res->max_dev = 0.0;
    for (size_t i = 0; i < SIM_P2_HOLDS; ++i) {
        res->max_dev = fmax(res->max_dev, fabs(res->tau_a_nm[i] - res->tau_des_nm[i]));
    }
}

int sim_p2_run(const sim_params_t *prm, sim_p2_result_t *res)
{
    if (prm == NULL || res == NULL) {
        return SIM_ERR_NULL;
    }
    *res = (sim_p2_result_t){0};
    sim_health_start(&res->health);
    const sim_human_t human = {.kind = SIM_HUMAN_GROUNDED,
                               .theta0_rad = sim_params_ground_angle_rad(prm)};
    sim_loop_t l;
    int rc = sim_loop_init(&l, prm, &human);
    if (rc == SIM_OK) {
        rc = sim_loop_enable(&l, SIM_CONTROL_FULL, FJA_MODE_TORQUE);
    }
    if (rc != SIM_OK) {
        return rc;
    }
    const uint64_t n_hold = sim_ticks_for(&l, prm->p2_hold_s);
    const uint64_t n_avg = sim_ticks_for(&l, prm->p2_average_s);
    double ignored;
    rc = hold(&l, 0.0, sim_ticks_for(&l, prm->p2_preroll_s), 0u, &ignored, &res->health);
    for (size_t i = 0; i < SIM_P2_HOLDS && rc == SIM_OK; ++i) {
        res->tau_des_nm[i] = -20.0 + 5.0 * (double)i;
        rc = hold(&l, res->tau_des_nm[i], n_hold, n_avg, &res->tau_a_nm[i], &res->health);
    }
    if (rc != SIM_OK) {
        return rc;
    }
    summarise(res);
    return SIM_OK;
}
