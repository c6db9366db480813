/*
 * sim_ident.c - identification experiment on the simulated actuator (see sim_ident.h).
 */
#include "sim_ident.h"

#include <math.h>
#include <stddef.h>

#include "fja_defaults.h"
#include "sim_loop.h"

void sim_ident_cfg_default(fja_ident_cfg_t *cfg)
{
    fja_ctrl_cfg_t c;
    fja_ctrl_cfg_default(&c);
    *cfg = (fja_ident_cfg_t){
        .kind = FJA_IDENT_PRBS,
        .period_s = c.design.period_s,
        .current_limit_a = c.current_max_a,
        .amplitude_a = 1.0f,
        .bias_a = 0.0f,
        .duration_s = 20.0f,
        .prbs_order = 11u,
        .prbs_hold_ticks = 25u,
        .prbs_seed = 1u,
        .chirp_f0_hz = 0.5f,
        .chirp_f1_hz = 40.0f,
    };
}

int sim_ident_run(const sim_params_t *prm, const fja_ident_cfg_t *icfg, double tail_s,
                  sim_ident_sink_t sink, void *user, sim_ident_result_t *res)
{
    if (prm == NULL || icfg == NULL || res == NULL) {
        return SIM_ERR_NULL;
    }
    if (!isfinite(tail_s) || tail_s < 0.0 || tail_s > 3600.0) {
        return SIM_ERR_RANGE;
    }
    *res = (sim_ident_result_t){0};
    fja_ident_t gen;
    if (fja_ident_init(&gen, icfg) != FJA_OK) {
        return SIM_ERR_FIRMWARE;
    }
    sim_loop_t loop; /* points into itself: never copied */
    const sim_human_t human = {.kind = SIM_HUMAN_GROUNDED,
                               .theta0_rad = sim_params_ground_angle_rad(prm)};
    int rc = sim_loop_init(&loop, prm, &human);
    if (rc != SIM_OK) {
        return rc;
    }
    if (fabs((double)icfg->period_s - loop.plant.cfg.tick_s) > 1.0e-9) {
        return SIM_ERR_RANGE; /* the generator must tick with the loop */
    }
    /* Controller DISABLED (its default): zero output, limits still checked. */
    const uint32_t total =
        fja_ident_length_ticks(&gen) + (uint32_t)lround(tail_s / loop.plant.cfg.tick_s);
    sim_plant_t *p = &loop.plant;
    for (uint32_t n = 0u; n < total; n++) {
        const double t_s = p->t_s;
        fja_hal_sim_latch(&loop.hal);
        fja_app_step(&loop.app, &loop.hal);
        (void)fja_hal_sim_drain_tx(&loop.hal);
        const fja_app_telemetry_t *tel = fja_app_telemetry(&loop.app);
        /* The IDENT hook: the generator's current replaces the controller's,
         * unless a limit of the controller tripped. */
        float i_cmd = fja_ident_step(&gen);
        if (tel->ctrl.fault != 0u || loop.hal.fault_output) {
            fja_ident_abort(&gen);
            i_cmd = 0.0f;
        }
        float i_apply = i_cmd;
        if (loop.delay_ticks > 0u) {
            i_apply = loop.delay_line[loop.delay_pos];
            loop.delay_line[loop.delay_pos] = i_cmd;
            loop.delay_pos = (loop.delay_pos + 1u) % loop.delay_ticks;
        }
        const sim_ident_sample_t s = {.t_s = t_s,
                                      .theta_m_rad = tel->theta_m_rad,
                                      .theta_h_rad = tel->theta_h_rad,
                                      .current_cmd_a = i_cmd,
                                      .fault = tel->ctrl.fault};
        res->fault |= tel->ctrl.fault;
        if (fabs((double)i_cmd) > res->max_abs_current_a) {
            res->max_abs_current_a = fabs((double)i_cmd);
        }
        const double defl = fabs(p->theta_m_rad - p->theta_h_rad);
        if (defl > res->max_abs_deflection_rad) {
            res->max_abs_deflection_rad = defl;
        }
        res->ticks++;
        if (sink != NULL && sink(user, &s) != 0) {
            return SIM_ERR_IO;
        }
        sim_plant_step(p, (double)i_apply);
        loop.ticks++;
    }
    return SIM_OK;
}

static int csv_row(void *user, const sim_ident_sample_t *s)
{
    FILE *out = (FILE *)user;
    return fprintf(out, "%.6f,%.9g,%.9g,%.9g,%u\n", s->t_s, (double)s->theta_m_rad,
                   (double)s->theta_h_rad, (double)s->current_cmd_a, (unsigned)s->fault) < 0;
}

int sim_ident_write_csv(const sim_params_t *prm, const fja_ident_cfg_t *icfg, double tail_s,
                        FILE *out, sim_ident_result_t *res)
{
    if (prm == NULL || icfg == NULL || out == NULL || res == NULL) {
        return SIM_ERR_NULL;
    }
    int bad = 0;
    bad |= fprintf(out, "# fja_ident log: grounded joint, current from fja_ident\n") < 0;
    bad |= fprintf(out, "# gear_ratio = %.9g\n", prm->plant_gear_ratio) < 0;
    bad |= fprintf(out, "# torque_constant_nm_a = %.9g\n", prm->plant_torque_constant_nm_a) < 0;
    bad |= fprintf(out, "# current_tau_s = %.9g\n", prm->plant_current_tau_s) < 0;
    bad |= fprintf(out, "# period_s = %.9g\n", (double)icfg->period_s) < 0;
    bad |= fprintf(out, "# delay_ticks = %u\n", (unsigned)prm->delay_ticks) < 0;
    bad |= fprintf(out, "# excitation = %s\n", icfg->kind == FJA_IDENT_PRBS ? "prbs" : "chirp") < 0;
    bad |= fprintf(out, "# amplitude_a = %.9g\n", (double)icfg->amplitude_a) < 0;
    bad |= fprintf(out, "# bias_a = %.9g\n", (double)icfg->bias_a) < 0;
    bad |= fprintf(out, "# duration_s = %.9g\n", (double)icfg->duration_s) < 0;
    if (icfg->kind == FJA_IDENT_PRBS) {
        bad |= fprintf(out, "# prbs_order = %u\n# prbs_hold_ticks = %u\n# prbs_seed = %u\n",
                       (unsigned)icfg->prbs_order, (unsigned)icfg->prbs_hold_ticks,
                       (unsigned)icfg->prbs_seed) < 0;
    } else {
        bad |= fprintf(out, "# chirp_f0_hz = %.9g\n# chirp_f1_hz = %.9g\n",
                       (double)icfg->chirp_f0_hz, (double)icfg->chirp_f1_hz) < 0;
    }
    bad |= fprintf(out, "# noise_motor_rad = %.9g\n# noise_joint_rad = %.9g\n",
                   prm->noise_motor_rad, prm->noise_joint_rad) < 0;
    bad |= fprintf(out, "t_s,theta_m_rad,theta_h_rad,current_cmd_a,fault\n") < 0;
    if (bad) {
        return SIM_ERR_IO;
    }
    const int rc = sim_ident_run(prm, icfg, tail_s, csv_row, out, res);
    if (rc != SIM_OK) {
        return rc;
    }
    return fflush(out) == 0 && !ferror(out) ? SIM_OK : SIM_ERR_IO;
}
