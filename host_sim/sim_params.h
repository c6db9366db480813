// SPDX-License-Identifier: Apache-2.0
/*
 * sim_params.h - every setting of the simulation runner, from defaults, a
 * plain-text parameter file and the command line.
 *
 * File format: one `key = value` per line; `#` starts a comment (to the end
 * of the line); blank lines are ignored; keys are case-sensitive.  Integer
 * keys take a decimal integer, the others a floating-point number.  Each key
 * is listed, with its unit, range and default, by sim_params_print_help
 * (`fja_sim --help`) and in the table of sim_params.c.  An unknown key, a
 * value that does not parse, a non-finite value or one outside its range is
 * rejected with a message naming the key (and the file and line); so is a
 * key given twice in one file (naming both lines).
 *
 * Groups of keys:
 *   plant_*      the true plant (defaults: the reference actuator of
 *                docs/protocols.md); the controller is NOT changed by these
 *   perturb_*    relative errors of the plant against the controller's
 *                nominal values: plant I_M = plant_inertia (1 + perturb_inertia)
 *   delay_ticks  extra transport delay of the current command, in ticks,
 *                that the controller's configuration does not declare
 *   ctrl_delay_ticks  transport delay declared in the configuration; the
 *                plant applies ctrl_delay_ticks + delay_ticks
 *   actuation    how the command reaches the plant: 0 (ideal, the default)
 *                the current as computed; 1 (cia402) through a CiA 402 drive
 *                in cyclic synchronous torque mode: the command quantised to
 *                whole per mille of cia402_rated_torque_mnm (0x6076) by the
 *                shared error-feedback quantiser (fja_quant.h),
 *                clipped to cia402_max_torque_permille (0x6072), and applied
 *                one tick later (the synchronous RPDO applies at the next
 *                SYNC), a delay the configuration declares: the declared
 *                delay is ctrl_delay_ticks + 1 (sim_params_declared_delay)
 *   plant_motor_age_us, plant_joint_age_us  the plant's encoders latch
 *                that long before the tick (0..2000 us); ctrl_motor_age_us,
 *                ctrl_joint_age_us are the ages the configuration declares
 *                (0 by default), which the controller aligns
 *   ctrl_current_tau_s  current-loop time constant declared in the
 *                configuration (unset: the firmware default); the plant's
 *                own is plant_current_tau_s, whatever is declared
 *   noise_*      Gaussian noise (std dev, rad) on the latched encoder angles
 *   enc_err_*    periodic error of the joint encoder, harmonics 1..8
 *   cal_*        the firmware's joint-encoder calibration (oracle, and the
 *                calibration run of protocol CAL)
 *   ground_*     where the grounded joint is held
 *   human_*      the swinging human joints of P3 (ankle_f, knee_f, knee_m,
 *                hip_m: inertia, damping, m g l) and their constant muscle torque
 *   p1_ .. p6_   protocol settings (docs/protocols.md values by default)
 *   ctrl_*       overrides of the firmware's default controller design
 *                (fja_ctrl_cfg_default); "unset" keeps the firmware value
 *   class_designs  1 (the default): each joint class's runs start from the
 *                firmware's design for that class (fja_ctrl_cfg_default_class,
 *                the firmware's joint_class parameter); 0: every class
 *                starts from the shared default design (fja_ctrl_cfg_default)
 *   <class>_ctrl_*  the design of one joint class (grounded, ankle, knee,
 *                hip): e.g. ankle_ctrl_ph_taps overrides ctrl_ph_taps for
 *                the runs of the ankle class; "unset" (the default) keeps
 *                the shared ctrl_* value, and where that is unset too, the
 *                class's firmware design (class_designs).  Every optional
 *                ctrl_* key has one such key per class (sim_params_for_class).
 *                A run outside any class (design_class SIM_CLASS_COUNT)
 *                starts from the shared default design.
 *
 * Names: a key that is a firmware parameter (the ctrl_* keys, and the
 * calibration joint_cal.cos_counts[K], joint_cal.sin_counts[K], K 0..7) is
 * spelt as firmware/app/fja_params_table.h names it, the name CAN and
 * fja_can use: ctrl.design.ph_taps, ctrl.blend_s; a class override is
 * <class>.NAME (ankle.ctrl.design.ph_taps).  The member names of this
 * struct (ctrl_ph_taps, ankle_ctrl_ph_taps) are the old names: they still
 * load, with a warning.  The other keys (plant_*, perturb_*, p1_* .. p6_*,
 * ...) are the simulator's own, and have no dot; --help, --dump-params and
 * the messages use each key's one name.  The group list below gives the
 * member names.
 *
 * Reference configurations (sim_params_set_reference, fja_sim --reference):
 * "default" is the reference actuator with the 14-bit joint encoder
 * (16,384 counts per revolution), "hires" the same actuator with the 19-bit
 * one (524,288 counts per revolution).  They differ only in
 * plant_joint_counts_per_rev; every angle given in joint counts (P1's start
 * phases, P2's places, ground_offset_counts) is in counts of the configured
 * encoder.
 */
#ifndef SIM_PARAMS_H
#define SIM_PARAMS_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include "fja_err.h"
#include "sim_plant.h"

#ifdef __cplusplus
extern "C" {
#endif

struct sim_remote;   /* sim_loop.h */
struct sim_observer; /* sim_loop.h */

/** The joint an actuator is mounted on; each class may carry its own design. */
typedef enum {
    SIM_CLASS_GROUNDED = 0, /**< the grounded bench (the paper's Case 2) */
    SIM_CLASS_ANKLE = 1,
    SIM_CLASS_KNEE = 2,
    SIM_CLASS_HIP = 3,
    SIM_CLASS_COUNT = 4
} sim_joint_class_t;

/** Slots of per-class design overrides: at least the optional ctrl_* keys. */
#define SIM_PARAMS_CTRL_SLOTS 32u

/** Values of the key actuation. */
#define SIM_ACTUATION_IDEAL  0u /* the current command as computed, at once */
#define SIM_ACTUATION_CIA402 1u /* per mille of 0x6076, error feedback, one tick later */

/** The reference drive's 0x6076 (docs/cia402.eds, fja_vdrive): 3 A x 0.0603 N m/A. */
#define SIM_CIA402_RATED_TORQUE_MNM 181.0
/** Its 0x6072, per mille. */
#define SIM_CIA402_MAX_TORQUE_PERMILLE 3000u

/** Joint-encoder counts per revolution of the two reference configurations. */
#define SIM_JOINT_COUNTS_DEFAULT 16384u  /* 14-bit */
#define SIM_JOINT_COUNTS_HIRES   524288u /* 19-bit */

typedef struct {
    /* the true plant */
    double plant_inertia_kgm2;
    double plant_damping_nms_rad;
    double plant_coulomb_nm;
    double plant_stiction_ratio;
    double plant_load_torque_nm;
    double plant_stiffness_nm_rad;
    double plant_gear_ratio;
    double plant_torque_constant_nm_a;
    double plant_current_limit_a;
    double plant_current_tau_s;
    uint32_t plant_motor_counts_per_rev;
    uint32_t plant_joint_counts_per_rev;
    uint32_t plant_substeps;
    uint32_t plant_integrator;   /* sim_integrator_t: 0 exact where linear, 1 RK4 */
    uint32_t plant_motor_age_us; /* the motor encoder latches this long before the tick */
    uint32_t plant_joint_age_us; /* the joint encoder likewise (sim_plant.h, "Sample age") */
    /* perturbations and delay */
    double perturb_inertia;
    double perturb_damping;
    double perturb_coulomb;
    double perturb_stiffness;
    uint32_t delay_ticks;       /* undeclared: the controller does not know of it */
    uint32_t ctrl_delay_ticks;  /* declared in the configuration; the plant applies it too */
    uint32_t ctrl_motor_age_us; /* sample ages declared in the configuration (ctrl.motor_age_us, */
    uint32_t ctrl_joint_age_us; /* ctrl.joint_age_us); the plant's are plant_*_age_us */
    /* actuation (SIM_ACTUATION_*) and the CiA 402 drive's units */
    uint32_t actuation;
    double cia402_rated_torque_mnm;      /* 0x6076, motor side, mN m */
    uint32_t cia402_max_torque_permille; /* 0x6072 */
    /* sensor noise */
    double noise_motor_rad;
    double noise_joint_rad;
    uint64_t noise_seed;
    /* the firmware's stuck-value bounds (motor_stuck_readings, joint_stuck_readings) */
    uint32_t motor_stuck_readings;
    uint32_t joint_stuck_readings;
    /* periodic joint-encoder error (sim_plant.h "Encoders"): amplitude of
     * harmonic k in joint counts and its phase in degrees */
    double enc_err_h1_counts, enc_err_h2_counts, enc_err_h3_counts, enc_err_h4_counts;
    double enc_err_h5_counts, enc_err_h6_counts, enc_err_h7_counts, enc_err_h8_counts;
    double enc_err_h1_phase_deg, enc_err_h2_phase_deg, enc_err_h3_phase_deg, enc_err_h4_phase_deg;
    double enc_err_h5_phase_deg, enc_err_h6_phase_deg, enc_err_h7_phase_deg, enc_err_h8_phase_deg;
    /* joint-encoder calibration of the firmware (docs/controller.md, "Joint-encoder calibration")
     */
    uint32_t cal_oracle;          /* 1: the firmware is given the simulator's true error */
    double cal_speed_rad_s;       /* the calibration run's rotation speed (protocol CAL) */
    uint32_t cal_revolutions;     /* its measured revolutions (0: the firmware's default) */
    double cal_link_inertia_kgm2; /* the bare output link of the calibration run */
    double cal_link_damping_nms_rad;
    /* not keys: a calibration for the firmware (the CAL protocol's fitted
     * one); used when fw_cal_given, else cal_oracle decides */
    bool fw_cal_given;
    double fw_cal_cos_counts[SIM_PLANT_ENC_HARMONICS];
    double fw_cal_sin_counts[SIM_PLANT_ENC_HARMONICS];
    /* human side */
    double ground_offset_counts;
    double human_torque_nm;
    /* the swinging human joints of P3 (docs/protocols.md): I_H, C_H, m g l */
    double human_ankle_f_inertia_kgm2;
    double human_ankle_f_damping_nms_rad;
    double human_ankle_f_mgl_nm;
    double human_knee_f_inertia_kgm2;
    double human_knee_f_damping_nms_rad;
    double human_knee_f_mgl_nm;
    double human_knee_m_inertia_kgm2;
    double human_knee_m_damping_nms_rad;
    double human_knee_m_mgl_nm;
    double human_hip_m_inertia_kgm2;
    double human_hip_m_damping_nms_rad;
    double human_hip_m_mgl_nm;
    /* P1 */
    uint32_t p1_phases;
    double p1_discard_s;
    double p1_average_s;
    /* P2 */
    double p2_preroll_s;
    double p2_hold_s;
    double p2_average_s;
    uint32_t p2_places;
    /* P3 */
    double p3_amplitude_nm;
    double p3_f_min_hz;
    double p3_f_max_hz;
    uint32_t p3_points_per_octave;
    double p3_settle_s;
    uint32_t p3_min_periods;
    double p3_min_window_s;
    /* P4 */
    double p4_amplitude_rad;
    double p4_freq_hz;
    double p4_discard_s;
    double p4_average_s;
    /* P5 */
    double p5_inertia_frac;
    double p5_damping_frac;
    double p5_coulomb_frac;
    double p5_stiffness_frac;
    uint32_t p5_delay_ticks;
    uint32_t p5_supervision_ticks;
    uint32_t p5_all_cases;
    double p5_current_tau_1_s;
    double p5_current_tau_2_s;
    double p5_current_tau_declared_s;
    double p5_noise_motor_rad;
    double p5_noise_joint_rad;
    uint32_t p5_noise_seeds;
    /* P6 */
    uint32_t p6_max_delay_ticks;
    /* stability verdict (P5, P6, and the flags printed by every protocol) */
    double stable_tau_bound_nm;
    double stable_hold_s;
    double stable_hold_window_s;
    double stable_ring_rms_nm;
    double stable_p4_clip_frac;
    double stable_ringdown_step_nm;
    double stable_ringdown_settle_s;
    double stable_ringdown_band_nm;
    double stable_ringdown_within_s;
    double stable_ringdown_window_s;
    uint32_t stable_ringdown_about_final;
    /* controller overrides; NAN = keep the firmware default */
    double ctrl_inertia_kgm2;
    double ctrl_damping_nms_rad;
    double ctrl_stiffness_nm_rad;
    double ctrl_lq_r;
    double ctrl_pr_hz;
    double ctrl_pr_zeta;
    double ctrl_q_hz;
    double ctrl_q_zeta;
    double ctrl_ph_hz;
    double ctrl_ph_zeta;
    double ctrl_pr_order;
    double ctrl_pr_taps;
    double ctrl_pr_extra_poles;
    double ctrl_pr_extra_hz;
    double ctrl_ph_order;
    double ctrl_ph_taps;
    double ctrl_ph_extra_poles;
    double ctrl_ph_extra_hz;
    double ctrl_q_order;
    double ctrl_q_taps;
    double ctrl_q_extra_poles;
    double ctrl_q_extra_hz;
    double ctrl_blend_s;
    double ctrl_joint_fuse_hz;
    double ctrl_current_tau_s; /* declared current-loop lag; the plant's is plant_current_tau_s */
    /* 1: each class's runs start from the firmware's design for that class
     * (fja_ctrl_cfg_default_class); 0: every class from the shared default
     * (fja_ctrl_cfg_default).  The ctrl_* and <class>_ctrl_* keys apply on top. */
    uint32_t class_designs;
    /* per-class design: class_ctrl[class][slot] overrides the slot-th
     * optional ctrl_* key (table order) for that class; NAN = shared */
    double class_ctrl[SIM_CLASS_COUNT][SIM_PARAMS_CTRL_SLOTS];
    /* not keys: set by sim_params_for_class.  Once a class is applied the
     * ctrl_* fields hold that class's design and shared_ctrl the shared one
     * (so that another class can be applied from it); design_class names
     * the class (SIM_CLASS_COUNT: none applied, the shared design). */
    bool class_applied;
    sim_joint_class_t design_class;
    double shared_ctrl[SIM_PARAMS_CTRL_SLOTS];
    /* not a key: when set, every run's firmware is elsewhere (sim_loop.h,
     * sim_remote_t; fja_vdrive over CAN); NULL runs it in process */
    const struct sim_remote *remote;
    /* not a key: when set, called on every run's start and ticks (sim_loop.h,
     * sim_observer_t; a bench program's figures); NULL: none */
    const struct sim_observer *observer;
} sim_params_t;

/** The defaults (reference actuator, docs/protocols.md protocols). */
void sim_params_default(sim_params_t *p);

/**
 * Set one key from its text value.  Returns FJA_OK, or FJA_ERR_SIM_SYNTAX
 * (unknown key, unparsable value) / FJA_ERR_RANGE (non-finite or out of
 * range) with a message in err (which may be NULL).  p is unchanged on error.
 * A key's old name (see "Names" above) is set as the key, with the line
 * "warning: OLD is the old name of NEW: loaded as NEW" on stderr (from a
 * file, "FILE:LINE: " before it).
 * @retval FJA_OK set
 * @retval FJA_ERR_NULL p, key or value is NULL
 * @retval FJA_ERR_SIM_SYNTAX unknown key, missing or unparsable value
 * @retval FJA_ERR_RANGE non-finite or out of range
 */
int sim_params_set(sim_params_t *p, const char *key, const char *value, char *err, size_t err_len);

/** Whether key names a parameter (by its name or its old name). */
bool sim_params_has_key(const char *key);

/** The one name of the table key that key (a name or an old name) names;
 *  NULL for a class key, a calibration key or no key. */
const char *sim_params_key_name(const char *key);

/**
 * Read `key = value` lines from a stream; name is used in messages
 * ("name:line: ...").  Stops at the first bad line; the keys before it stay
 * applied.  Returns FJA_OK, FJA_ERR_SIM_SYNTAX or FJA_ERR_RANGE.
 * @retval FJA_OK every line applied
 * @retval FJA_ERR_NULL p, in or name is NULL
 * @retval FJA_ERR_SIM_SYNTAX a line that does not parse, a key given twice, a line too long
 * @retval FJA_ERR_RANGE a value non-finite or out of range
 * @retval FJA_ERR_SIM_IO the stream reported a read error
 */
int sim_params_load_stream(sim_params_t *p, FILE *in, const char *name, char *err, size_t err_len);

/**
 * Open path and load it; FJA_ERR_SIM_IO when it cannot be opened.
 * @retval FJA_OK every line applied
 * @retval FJA_ERR_NULL p or path is NULL
 * @retval FJA_ERR_SIM_IO path cannot be opened or read
 * @retval FJA_ERR_SIM_SYNTAX a line that does not parse, as sim_params_load_stream
 * @retval FJA_ERR_RANGE a value non-finite or out of range
 */
int sim_params_load_file(sim_params_t *p, const char *path, char *err, size_t err_len);

/**
 * Checks across keys (e.g. p3_f_min_hz < p3_f_max_hz).
 * @retval FJA_OK consistent
 * @retval FJA_ERR_RANGE two keys disagree (a message in err, which may be NULL)
 */
int sim_params_validate(const sim_params_t *p, char *err, size_t err_len);

/** List every key with its unit, range, default and meaning. */
void sim_params_print_help(FILE *out);

/** Write the present values in parameter-file format. */
void sim_params_dump(const sim_params_t *p, FILE *out);

/**
 * The true plant for a protocol run: the plant_* values with the perturb_*
 * factors applied, noise and substeps from p, and the given human side.
 */
void sim_params_plant_cfg(const sim_params_t *p, const sim_human_t *human, sim_plant_cfg_t *cfg);

/**
 * The transport delay the configuration declares, ticks: ctrl_delay_ticks,
 * plus the synchronous PDO's tick under the cia402 actuation.
 */
uint32_t sim_params_declared_delay(const sim_params_t *p);

/** "ideal" or "cia402" ("?" out of range). */
const char *sim_actuation_name(uint32_t actuation);

/** The grounded joint's angle: ground_offset_counts joint counts. */
double sim_params_ground_angle_rad(const sim_params_t *p);

/** "grounded", "ankle", "knee", "hip" ("?" out of range). */
const char *sim_joint_class_name(sim_joint_class_t c);

/**
 * The parameters of a run with class c's design: *out = *p with each design
 * key (the optional ctrl_* keys but ctrl_current_tau_s) set to c's override
 * (<class>_ctrl_*) where one is given, else to the shared value.  Applying
 * another class to the result starts again from the shared design.  out may
 * be p.
 */
void sim_params_for_class(const sim_params_t *p, sim_joint_class_t c, sim_params_t *out);

/** How many keys a class may override (<= SIM_PARAMS_CTRL_SLOTS). */
size_t sim_params_design_keys(void);

/**
 * Apply a reference configuration: "default" (14-bit joint encoder) or
 * "hires" (19-bit).  Returns FJA_OK, or FJA_ERR_SIM_SYNTAX with a message in err
 * (which may be NULL) for any other name; p is unchanged on error.
 * @retval FJA_OK applied
 * @retval FJA_ERR_SIM_SYNTAX name is NULL or not "default" or "hires"
 */
int sim_params_set_reference(sim_params_t *p, const char *name, char *err, size_t err_len);

/**
 * The reference configuration p is on: "default" or "hires" by its joint
 * encoder's counts per revolution, "custom" for any other encoder.
 */
const char *sim_params_reference_name(const sim_params_t *p);

#ifdef __cplusplus
}
#endif

#endif /* SIM_PARAMS_H */
