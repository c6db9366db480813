/*
 * sim_p5.c - P5, robustness: P1 (full) and P3 against a perturbed plant.
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "sim_proto_util.h"
#include "sim_protocols.h"

typedef struct {
    char name[24];
    double d_inertia, d_damping, d_coulomb, d_stiffness;
    uint32_t d_delay;
} perturbation_t;

static size_t build_perturbations(const sim_params_t *prm, perturbation_t out[SIM_P5_MAX_RUNS])
{
    size_t n = 0u;
    out[n++] = (perturbation_t){.name = "nominal"};
    const struct {
        const char *sym;
        double frac;
        int which;
    } axes[4] = {{"I_M", prm->p5_inertia_frac, 0},
                 {"C_M", prm->p5_damping_frac, 1},
                 {"F_c", prm->p5_coulomb_frac, 2},
                 {"k", prm->p5_stiffness_frac, 3}};
    for (size_t a = 0; a < 4u; ++a) {
        for (int sign = 1; sign >= -1; sign -= 2) {
            perturbation_t *p = &out[n++];
            *p = (perturbation_t){.d_delay = 0u};
            const double d = (double)sign * axes[a].frac;
            (void)snprintf(p->name, sizeof p->name, "%s%+.0f%%", axes[a].sym, 100.0 * d);
            p->d_inertia = axes[a].which == 0 ? d : 0.0;
            p->d_damping = axes[a].which == 1 ? d : 0.0;
            p->d_coulomb = axes[a].which == 2 ? d : 0.0;
            p->d_stiffness = axes[a].which == 3 ? d : 0.0;
        }
    }
    perturbation_t *p = &out[n++];
    *p = (perturbation_t){.d_delay = 0u};
    (void)snprintf(p->name, sizeof p->name, "delay+%u", (unsigned)prm->p5_delay_ticks);
    p->d_delay = prm->p5_delay_ticks;
    return n;
}

static int run_one(const sim_params_t *base, const perturbation_t *pert, sim_p5_run_t *run)
{
    sim_params_t prm = *base;
    prm.perturb_inertia += pert->d_inertia;
    prm.perturb_damping += pert->d_damping;
    prm.perturb_coulomb += pert->d_coulomb;
    prm.perturb_stiffness += pert->d_stiffness;
    prm.delay_ticks += pert->d_delay;
    *run = (sim_p5_run_t){.a2 = NAN, .a3 = NAN, .bw_3db_hz = NAN};
    (void)snprintf(run->perturbation, sizeof run->perturbation, "%s", pert->name);
    sim_health_start(&run->health);
    for (size_t i = 0; i < SIM_P3_CASES; ++i) {
        run->bw_case_hz[i] = NAN;
    }
    sim_p1_row_t row;
    int rc = sim_p1_run_row(&prm, SIM_CONTROL_FULL, &row);
    if (rc != SIM_OK) {
        return rc;
    }
    run->a2 = row.a2;
    run->a3 = row.a3;
    sim_health_merge(&run->health, &row.health);
    sim_case_t cases[SIM_P3_CASES];
    const size_t n_all = sim_p3_cases(&prm, cases);
    const size_t n_cases = prm.p5_all_cases != 0u ? n_all : 1u; /* case 0 is grounded */
    for (size_t i = 0; i < n_cases; ++i) {
        sim_p3_case_t pc;
        rc = sim_p3_run_case(&prm, &cases[i], &pc);
        if (rc != SIM_OK) {
            return rc;
        }
        run->bw_case_hz[i] = pc.bw_3db_hz;
        if (i == 0u) {
            run->bw_beyond_grid = pc.bw_beyond_grid;
        }
        sim_health_merge(&run->health, &pc.health);
    }
    run->bw_3db_hz = run->bw_case_hz[0];
    run->stable = sim_health_stable(&run->health, prm.stable_tau_bound_nm);
    return SIM_OK;
}

int sim_p5_run(const sim_params_t *prm, sim_p5_result_t *res)
{
    if (prm == NULL || res == NULL) {
        return SIM_ERR_NULL;
    }
    perturbation_t perts[SIM_P5_MAX_RUNS];
    res->n_runs = build_perturbations(prm, perts);
    for (size_t i = 0; i < res->n_runs; ++i) {
        const int rc = run_one(prm, &perts[i], &res->runs[i]);
        if (rc != SIM_OK) {
            return rc;
        }
    }
    return SIM_OK;
}
