/*
 * sim_proto_util.c - helpers shared by the protocol modules.
 */
#include "sim_proto_util.h"

#include <math.h>

uint64_t sim_ticks_for(const sim_loop_t *l, double duration_s)
{
    const double n = duration_s / l->plant.cfg.tick_s;
    return n > 0.0 ? (uint64_t)llround(n) : 0u;
}

void sim_health_start(sim_health_t *h)
{
    *h = (sim_health_t){.fault = 0u, .max_abs_tau_nm = 0.0, .finite = true};
}

void sim_health_add(sim_health_t *h, const sim_sample_t *s)
{
    h->fault |= s->fault;
    if (!isfinite(s->tau_a_nm)) {
        h->finite = false;
        return;
    }
    h->max_abs_tau_nm = fmax(h->max_abs_tau_nm, fabs(s->tau_a_nm));
}

void sim_health_merge(sim_health_t *a, const sim_health_t *b)
{
    a->fault |= b->fault;
    a->finite = a->finite && b->finite;
    a->max_abs_tau_nm = fmax(a->max_abs_tau_nm, b->max_abs_tau_nm);
}

bool sim_health_stable(const sim_health_t *h, double bound_nm)
{
    return h->fault == 0u && h->finite && h->max_abs_tau_nm < bound_nm;
}

void sim_start_steady_motion(sim_loop_t *l, sim_control_t control, double theta_h_rad,
                             double omega_rad_s)
{
    const sim_plant_cfg_t *c = &l->plant.cfg;
    double defl = 0.0;
    if (control == SIM_CONTROL_NONE) {
        const double s = (omega_rad_s > 0.0) - (omega_rad_s < 0.0);
        defl = -(c->load_torque_nm + c->damping_nms_rad * omega_rad_s + c->coulomb_nm * s) /
               c->stiffness_nm_rad;
    }
    sim_plant_set_motor(&l->plant, theta_h_rad + defl, omega_rad_s);
}
