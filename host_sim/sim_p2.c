// SPDX-License-Identifier: Apache-2.0
/*
 * sim_p2.c - P2, linearity of the generated torque on a grounded joint (Fig. 8).
 */
#include <math.h>
#include <stdbool.h>
#include <stddef.h>

#include "sim_analysis.h"
#include "sim_proto_util.h"
#include "sim_protocols.h"

/* Hold one desired torque; mean tau_A over the last n_avg ticks. */
static int hold(sim_loop_t *l, double tau_des, uint64_t n_hold, uint64_t n_avg, double *mean,
                sim_health_t *health)
{
    const int rc = sim_loop_set_torque(l, tau_des);
    if (rc != FJA_OK) {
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
    return FJA_OK;
}

static void summarise(sim_p2_place_t *pl)
{
    double slope = NAN;
    double offset = NAN;
    double r2 = NAN;
    if (sim_fit_line(pl->tau_des_nm, pl->tau_a_nm, SIM_P2_HOLDS, &slope, &offset, &r2) != FJA_OK) {
        slope = offset = r2 = NAN;
    }
    pl->slope = slope;
    pl->offset = offset;
    pl->r2 = r2;
    pl->max_dev = 0.0;
    for (size_t i = 0; i < SIM_P2_HOLDS; ++i) {
        pl->max_dev = fmax(pl->max_dev, fabs(pl->tau_a_nm[i] - pl->tau_des_nm[i]));
    }
}

/* One place: power up on the grounded joint, preroll, the nine holds. */
static int run_place(const sim_params_t *prm, double place_counts, sim_p2_place_t *pl,
                     sim_health_t *health)
{
    *pl = (sim_p2_place_t){.place_counts = place_counts};
    sim_params_t at = *prm;
    at.ground_offset_counts = place_counts;
    const sim_human_t human = {.kind = SIM_HUMAN_GROUNDED,
                               .theta0_rad = sim_params_ground_angle_rad(&at)};
    sim_loop_t l;
    int rc = sim_loop_init(&l, prm, &human);
    if (rc == FJA_OK) {
        rc = sim_loop_enable(&l, SIM_CONTROL_FULL, FJA_MODE_TORQUE);
    }
    if (rc != FJA_OK) {
        return rc;
    }
    const uint64_t n_hold = sim_ticks_for(&l, prm->p2_hold_s);
    const uint64_t n_avg = sim_ticks_for(&l, prm->p2_average_s);
    double ignored;
    rc = hold(&l, 0.0, sim_ticks_for(&l, prm->p2_preroll_s), 0u, &ignored, health);
    for (size_t i = 0; i < SIM_P2_HOLDS && rc == FJA_OK; ++i) {
        pl->tau_des_nm[i] = -20.0 + 5.0 * (double)i;
        rc = hold(&l, pl->tau_des_nm[i], n_hold, n_avg, &pl->tau_a_nm[i], health);
    }
    if (rc == FJA_OK) {
        summarise(pl);
    }
    return rc;
}

/* a is worse than b (NAN is worst); larger_is_worse selects the order. */
static bool worse(double a, double b, bool larger_is_worse)
{
    if (isnan(a)) {
        return true;
    }
    return larger_is_worse ? a > b : a < b;
}

int sim_p2_run(const sim_params_t *base, sim_p2_result_t *res)
{
    if (base == NULL || res == NULL) {
        return FJA_ERR_NULL;
    }
    sim_params_t knee; /* P2 runs with the knee class's design */
    sim_params_for_class(base, SIM_CLASS_KNEE, &knee);
    const sim_params_t *prm = &knee;
    *res = (sim_p2_result_t){.n_places = prm->p2_places};
    if (res->n_places == 0u || res->n_places > SIM_P2_MAX_PLACES) {
        return FJA_ERR_RANGE;
    }
    sim_health_start(&res->health);
    /* the count that holds ground_offset_counts, and places within it */
    const double edge = floor(prm->ground_offset_counts);
    size_t worst_dev = 0u;
    for (size_t j = 0; j < res->n_places; ++j) {
        const double place = edge + (2.0 * (double)j + 1.0) / (2.0 * (double)res->n_places);
        sim_p2_place_t *pl = &res->places[j];
        const int rc = run_place(prm, place, pl, &res->health);
        if (rc != FJA_OK) {
            return rc;
        }
        if (j == 0u) {
            res->slope = pl->slope;
            res->offset = pl->offset;
            res->max_dev = pl->max_dev;
            res->r2 = pl->r2;
            continue;
        }
        if (worse(fabs(pl->slope - 1.0), fabs(res->slope - 1.0), true)) {
            res->slope = pl->slope;
        }
        if (worse(fabs(pl->offset), fabs(res->offset), true)) {
            res->offset = pl->offset;
        }
        if (worse(pl->max_dev, res->max_dev, true)) {
            res->max_dev = pl->max_dev;
            worst_dev = j;
        }
        if (worse(pl->r2, res->r2, false)) {
            res->r2 = pl->r2;
        }
    }
    for (size_t i = 0; i < SIM_P2_HOLDS; ++i) {
        res->tau_des_nm[i] = res->places[worst_dev].tau_des_nm[i];
        res->tau_a_nm[i] = res->places[worst_dev].tau_a_nm[i];
    }
    return FJA_OK;
}
