// SPDX-License-Identifier: Apache-2.0
/*
 * test_design_class_table.cpp - the firmware's class designs
 * (fja_defaults.c: fja_ctrl_cfg_default_class, with the argument "hires"
 * fja_ctrl_cfg_default_class_fine on the 19-bit reference) against the
 * design tool's second stage, run as `fja_design --choose-classes
 * --stage1-from-table` runs it:
 *
 *   stage 1  each class's joint-angle path in the table (ankle, knee, hip)
 *            runs through P1, P4 and P3 and meets its class's targets;
 *   stage 2  around it, Q's corner and the LQ weight on the tool's grid
 *            (fja_design_classes.hpp): the point the tool chooses has the
 *            table's q_hz and lq_r, to the float;
 *   grounded the tool does not search the grounded bench: its entry keeps
 *            the shared design's q_hz and lq_r (fja_ctrl_cfg_default).
 *
 * Prints one line per class ("CLASSTABLE ..."): the tool's choice and its
 * figures, and the table's values.  About a minute of one core on the
 * 14-bit reference (60 points), two on the 19-bit one.
 */
#include <cmath>
#include <cstdio>
#include <cstring>
#include <vector>

#include "fja_design_classes.hpp"

extern "C" {
#include "fja_app.h"
#include "fja_defaults.h"
#include "fja_err.h"
#include "sim_loop.h"
#include "sim_params.h"
}

namespace
{
int failures = 0;

void expect(bool ok, const char *what, const char *cls)
{
    if (!ok) {
        std::fprintf(stderr, "FAIL: %s: %s\n", cls, what);
        ++failures;
    }
}

int class_design(bool fine, unsigned c, fja_ctrl_cfg_t *cfg)
{
    return fine ? fja_ctrl_cfg_default_class_fine(cfg, c) : fja_ctrl_cfg_default_class(cfg, c);
}

} // namespace

int main(int argc, char **argv)
{
    const bool fine = argc > 1 && std::strcmp(argv[1], "hires") == 0;
    sim_params_t prm;
    sim_params_default(&prm);
    char err[160];
    if (fine && sim_params_set_reference(&prm, "hires", err, sizeof err) != FJA_OK) {
        std::fprintf(stderr, "FAIL: --reference hires: %s\n", err);
        return 1;
    }
    expect(((double)prm.plant_joint_counts_per_rev >= fjad::k_class_fine_counts) == fine,
           "the joint encoder is the table's", fine ? "hires" : "14-bit");

    /* stage 2's centre: the configuration's Q corner and LQ weight, as the tool takes them */
    fja_app_cfg_t app;
    if (sim_loop_app_cfg(&prm, &app) != FJA_OK) {
        std::fprintf(stderr, "FAIL: the configuration is refused\n");
        return 1;
    }
    const double q0 = (double)app.ctrl.design.q_hz, r0 = (double)app.ctrl.design.lq_r;
    fja_ctrl_cfg_t shared, grounded;
    fja_ctrl_cfg_default(&shared);
    expect(class_design(fine, FJA_JOINT_GROUNDED, &grounded) == FJA_OK &&
               grounded.design.q_hz == shared.design.q_hz &&
               grounded.design.lq_r == shared.design.lq_r,
           "the grounded bench keeps the shared q_hz and lq_r", "grounded");
    std::printf("CLASSTABLE %s grounded table q_hz %g lq_r %g (not searched; shared %g, %g)\n",
                fine ? "hires" : "14-bit", (double)grounded.design.q_hz,
                (double)grounded.design.lq_r, (double)shared.design.q_hz,
                (double)shared.design.lq_r);

    std::vector<fjad::ClassPoint> s1 = fjad::class_table_points(fine);
    if (s1.size() != 3u) {
        std::fprintf(stderr, "FAIL: the firmware refuses a class\n");
        return 1;
    }
    fjad::run_class_grid(&prm, s1, nullptr);
    const sim_joint_class_t classes[3] = {SIM_CLASS_ANKLE, SIM_CLASS_KNEE, SIM_CLASS_HIP};
    for (size_t k = 0; k < 3u; ++k) {
        const sim_joint_class_t c = classes[k];
        const char *name = sim_joint_class_name(c);
        expect(s1[k].ran && s1[k].meets(c), "stage 1: the table's path meets the targets", name);
        std::vector<fjad::ClassPoint> g = fjad::class_stage2_grid(s1[k], q0, r0);
        fjad::run_class_stage2(&prm, g, c, nullptr);
        const int best = fjad::choose_class_stage2(g, c);
        fja_ctrl_cfg_t cfg;
        if (best < 0 || class_design(fine, (unsigned)c, &cfg) != FJA_OK) {
            expect(false, "stage 2: the tool chooses a point", name);
            continue;
        }
        const fjad::ClassPoint &p = g[(size_t)best];
        std::printf("CLASSTABLE %s %s tool q_hz %g lq_r %g%s: noise %.4f N m (P1 %.4f, P4 %.4f), "
                    "lag %.2f deg, margins %d ticks %.3f ms; table q_hz %g lq_r %g\n",
                    fine ? "hires" : "14-bit", name, p.q_hz, p.lq_r,
                    best == 0 ? " (stage 1's)" : "", p.noise(), p.p1_cmd_rms, p.p4_cmd_rms,
                    p.lag(c), p.margins.delay_ticks, p.margins.current_tau_s * 1e3,
                    (double)cfg.design.q_hz, (double)cfg.design.lq_r);
        expect((float)p.q_hz == cfg.design.q_hz, "stage 2: the table's q_hz is the tool's", name);
        expect((float)p.lq_r == cfg.design.lq_r, "stage 2: the table's lq_r is the tool's", name);
    }
    if (failures != 0) {
        std::fprintf(stderr, "%d failure(s)\n", failures);
        return 1;
    }
    std::printf("ok\n");
    return 0;
}
