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
 * Cost: about half a second of one core per point (384 points); on the
 * 19-bit grid about 1.3 s (192 points).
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

struct ClassPoint {
    /* the point: ctrl_ph_* keys */
    double ph_order = 3.0, ph_taps = 7.0, ph_hz = 54.0, ph_extra_poles = 1.0, ph_extra_hz = 150.0;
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

/** Run every point on base's plant; progress (may be NULL) gets a line now and then. */
int run_class_grid(const sim_params_t *base, std::vector<ClassPoint> &grid, FILE *progress);

/** Index of class c's chosen point (the least noise among the points that
 * meet its targets), or -1 when none does. */
int choose_class(const std::vector<ClassPoint> &grid, sim_joint_class_t c);

/** Indices of the points on class c's frontier of noise against lag. */
std::vector<size_t> class_frontier(const std::vector<ClassPoint> &grid, sim_joint_class_t c);

} // namespace fjad

#endif /* FJA_DESIGN_CLASSES_HPP */
