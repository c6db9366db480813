// SPDX-License-Identifier: Apache-2.0
/*
 * fja_design_classes.hpp - a design per joint class: a search over a stated
 * grid of the joint-angle path of P_R (order, numerator taps, corner,
 * roll-off poles and their corner), each point run through the simulator's
 * protocol code (P1's full row, P4, P3's four swinging cases), and for each
 * class the point that meets the class's targets with the least command
 * noise (the larger of P1's cmd_rms and P4's cmd_rms_full).
 *
 * A class's targets (ClassPoint::meets): no fault and no tick at the
 * current limit in P1 or P4; its P3 cases (ankle: ankle_f; knee: knee_f and
 * knee_m; hip: hip_m) within 1 dB and 10 degrees up to 8 Hz.  The knee's
 * design also runs P1, P2, P4, P5 and P6, so the knee keeps its cases
 * within 0.5 dB, 5 degrees and a 1 dB peak, P4's ratio at most 1 %, and
 * P1's means and worst phases within their targets.  The grid runs on the
 * given configuration's joint encoder (the 14-bit reference by default): the
 * designs are for that encoder's steps.  On a joint encoder of 2^18 counts
 * or more (`--reference hires`) the grid has higher corners (192 points)
 * and the targets are the 19-bit ones for every class: no fault or clip,
 * P1's cmd_rms <= 1.5 N m, mean |a2| and worst |a3| <= 5e-5, the class's P3
 * cases within 1 dB and 10 degrees (the knee: 5 degrees, a 1 dB peak and
 * P4's ratio at most 1 %) and without a fault with one undeclared tick
 * (P5's delay+1 runs them).  The grounded bench is not among the
 * classes: a held joint does not move, so its P3 case does not depend on
 * the joint-angle path, which carries only the reading's noise
 * (fja_defaults.c gives it the quietest grid point run on a held joint; docs/results.md,
 * "Reading noise each class tolerates").
 *
 * Stage 2: around each class's stage-1 point, Q's corner and the LQ
 * weight R on a stated grid (class_stage2_grid: q_hz 25, 32, 40, 50 Hz
 * times R at 0.25, 0.5, 1, 2, 4 times the configuration's, 20 points with
 * stage 1's own), the same runs, targets and figure of merit, and besides
 * the design tool's linear margins on the grounded bench and the class's
 * cases (Margins::ok: stable, one undeclared tick and an undeclared 1.5 ms
 * current loop, P5's list): Q and R move the margins, which the joint-angle
 * path does not.  The quietest point that meets both is the class's design.
 *
 * Cost: about half a second of one core per point (384 points); on the
 * 19-bit grid about 1.3 s (192 points); stage 2 about a second a point
 * (57 new points).
 */
#ifndef FJA_DESIGN_CLASSES_HPP
#define FJA_DESIGN_CLASSES_HPP

#include <cmath>
#include <cstddef>
#include <cstdio>
#include <vector>

extern "C" {
#include "sim_params.h"
}

namespace fjad
{

struct ClassCase {
    double gain_db = NAN; /**< largest |gain| to 8 Hz */
    double lag_deg = NAN; /**< largest lag to 8 Hz */
    double peak_db = NAN;
};

/** The design tool's linear margins on the grounded bench and a class's cases
 * (fja_design_analysis.hpp's CaseResult, the worst case). */
struct Margins {
    bool ran = false;
    bool stable = false;        /**< every case's closed loop */
    int delay_ticks = -1;       /**< fewest undeclared ticks a case stays stable with */
    double current_tau_s = 0.0; /**< smallest undeclared current-loop lag a case tolerates */
    /** Stable with one undeclared tick and an undeclared 1.5 ms current
     * loop (P5's list). */
    bool ok() const;
};

/** The smallest undeclared current loop Margins::ok asks for, s. */
constexpr double k_margin_current_tau_s = 1.5e-3;

struct ClassPoint {
    /* the point: ctrl_ph_* keys */
    double ph_order = 3.0, ph_taps = 7.0, ph_hz = 54.0, ph_extra_poles = 1.0, ph_extra_hz = 150.0;
    /* stage 2: ctrl.design.q_hz and ctrl.design.lq_r; NAN keeps the
     * configuration's */
    double q_hz = NAN, lq_r = NAN;
    Margins margins; /**< stage 2 only */
    /** The targets: false the 14-bit ones, true the 19-bit ones (a joint
     * encoder of 2^18 counts or more). */
    bool fine = false;
    /* its figures */
    bool ran = false;
    bool fault = false;
    double p1_cmd_rms = NAN, p1_clip = NAN;
    double a1 = NAN, a2 = NAN, a3 = NAN, a2_worst = NAN, a3_worst = NAN;
    double floor_a3 = NAN, floor_a3_worst = NAN;
    double p4_cmd_rms = NAN, p4_clip = NAN, p4_ratio = NAN;
    ClassCase p3[4]; /**< ankle_f, knee_f, knee_m, hip_m */
    bool late_fault[4] = {false, false, false,
                          false}; /**< fine: a fault with one undeclared tick */

    /** The command noise: the larger of P1 cmd_rms and P4 cmd_rms_full, N m. */
    double noise() const;
    /** The class's lag: the largest of its P3 cases' lag to 8 Hz, degrees. */
    double lag(sim_joint_class_t c) const;
    /** Whether the point meets class c's targets (the header comment). */
    bool meets(sim_joint_class_t c) const;
    /** meets() on the 19-bit targets (fine). */
    bool meets_fine(sim_joint_class_t c) const;
};

/** The joint-encoder counts per revolution from which the grid and the
 * targets are the 19-bit ones (FJA_JOINT_CLASS_FINE_COUNTS). */
constexpr double k_class_fine_counts = 262144.0;

/** The stated grid (README.md): the 14-bit one, or with fine the 19-bit one. */
std::vector<ClassPoint> class_grid(bool fine);

/** Stage 1's points from the firmware's class designs (`--stage1-from-table`):
 * the joint-angle path of fja_ctrl_cfg_default_class (with fine
 * fja_ctrl_cfg_default_class_fine) for the ankle, the knee and the hip, in
 * that order, not yet run; empty when the firmware refuses a class. */
std::vector<ClassPoint> class_table_points(bool fine);

/**
 * Run every point on base's plant; progress (may be NULL) gets a line now and then.
 * @retval FJA_OK always: a point whose runs fail is kept with ran false
 */
int run_class_grid(const sim_params_t *base, std::vector<ClassPoint> &grid, FILE *progress);

/** Index of class c's chosen point (the least noise among the points that
 * meet its targets), or -1 when none does. */
int choose_class(const std::vector<ClassPoint> &grid, sim_joint_class_t c);

/** Stage 2's grid around stage 1's point s1 (q0, r0: the configuration's
 * Q corner and LQ weight): element 0 is s1 itself with q0 and r0 filled
 * in (its figures kept), then the other 19 points, not yet run. */
std::vector<ClassPoint> class_stage2_grid(const ClassPoint &s1, double q0, double r0);

/** Run stage 2's grid for class c: every point but element 0 through the
 * simulator, and every point's margins on the grounded bench and c's cases.
 * @retval FJA_OK always: a point whose runs fail is kept with ran false
 */
int run_class_stage2(const sim_params_t *base, std::vector<ClassPoint> &grid, sim_joint_class_t c,
                     FILE *progress);

/** Index of stage 2's choice for class c: the least noise among the points
 * that meet its targets and whose margins are ok, or -1 when none does. */
int choose_class_stage2(const std::vector<ClassPoint> &grid, sim_joint_class_t c);

/** The stated stage-2 factors (README.md): Q corners in Hz, R multipliers. */
const std::vector<double> &class_stage2_q_hz();
const std::vector<double> &class_stage2_r_scale();

/** Indices of the points on class c's frontier of noise against lag. */
std::vector<size_t> class_frontier(const std::vector<ClassPoint> &grid, sim_joint_class_t c);

} // namespace fjad

#endif /* FJA_DESIGN_CLASSES_HPP */
