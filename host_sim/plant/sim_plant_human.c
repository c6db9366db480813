// SPDX-License-Identifier: Apache-2.0
/*
 * sim_plant_human.c - the prescribed human joint: grounded, velocity and position sources.
 */
#include "sim_plant_internal.h"

double sim_plant_source_theta_rad(const sim_human_t *h, double t_s)
{
    switch (h->kind) {
    case SIM_HUMAN_VELOCITY:
        return h->theta0_rad + h->velocity_rad_s * t_s;
    case SIM_HUMAN_POSITION:
        return h->theta0_rad + h->amplitude_rad * sin(FJA_TWO_PI * h->freq_hz * t_s);
    case SIM_HUMAN_GROUNDED:
    case SIM_HUMAN_SWING:
    default:
        return h->theta0_rad;
    }
}

double sim_plant_source_omega_rad_s(const sim_human_t *h, double t_s)
{
    switch (h->kind) {
    case SIM_HUMAN_VELOCITY:
        return h->velocity_rad_s;
    case SIM_HUMAN_POSITION: {
        const double w = FJA_TWO_PI * h->freq_hz;
        return h->amplitude_rad * w * cos(w * t_s);
    }
    case SIM_HUMAN_GROUNDED:
    case SIM_HUMAN_SWING:
    default:
        return 0.0;
    }
}
