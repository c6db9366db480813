// SPDX-License-Identifier: Apache-2.0
/*
 * test_sim_params.c - the simulator's parameter keys: defaults, the
 * `key = value` file format, and the rejection of unknown keys, unparsable,
 * non-finite and out-of-range values with a message that names the key and
 * the line.
 */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include <cmocka.h>

#include "sim_loop.h"
#include "sim_params.h"
#include "fja_math.h"

static int load_text(sim_params_t *p, const char *text, char *err, size_t len)
{
    FILE *f = tmpfile();
    assert_non_null(f);
    fputs(text, f);
    rewind(f);
    const int rc = sim_params_load_stream(p, f, "test.params", err, len);
    fclose(f);
    return rc;
}

static void assert_contains(const char *haystack, const char *needle)
{
    if (strstr(haystack, needle) == NULL) {
        fail_msg("message '%s' does not contain '%s'", haystack, needle);
    }
}

static void test_defaults_are_the_reference_actuator_and_validate(void **state)
{
    (void)state;
    sim_params_t p;
    sim_params_default(&p);
    assert_true(p.plant_inertia_kgm2 == 0.134);
    assert_true(p.plant_load_torque_nm == -1.509);
    assert_true(p.plant_stiffness_nm_rad == 200.0);
    assert_int_equal(p.plant_motor_counts_per_rev, 409600u);
    assert_int_equal(p.plant_joint_counts_per_rev, 16384u);
    assert_true(isnan(p.ctrl_lq_r));
    char err[256] = "";
    assert_int_equal(sim_params_validate(&p, err, sizeof err), FJA_OK);
}

static void test_file_sets_keys_and_ignores_comments_and_blank_lines(void **state)
{
    (void)state;
    sim_params_t p;
    sim_params_default(&p);
    char err[256] = "";
    const char *text = "# a comment\n"
                       "\n"
                       "  perturb_inertia = 0.3   # trailing comment\n"
                       "delay_ticks=2\n"
                       "noise_seed = 18446744073709551615\n"
                       "ctrl_q_hz = 25\n"
                       "ctrl_pr_hz = 30\n";
    assert_int_equal(load_text(&p, text, err, sizeof err), FJA_OK);
    assert_true(p.perturb_inertia == 0.3);
    assert_int_equal(p.delay_ticks, 2u);
    assert_true(p.noise_seed == UINT64_MAX);
    assert_true(p.ctrl_q_hz == 25.0);
    assert_true(p.ctrl_pr_hz == 30.0);
    /* a later file may unset what an earlier one set */
    assert_int_equal(load_text(&p, "ctrl_q_hz = unset\n", err, sizeof err), FJA_OK);
    assert_true(isnan(p.ctrl_q_hz));
}

static void test_key_given_twice_in_one_file_names_both_lines(void **state)
{
    (void)state;
    sim_params_t p;
    sim_params_default(&p);
    char err[256] = "";
    const char *text = "delay_ticks = 1\n"
                       "# the same key again\n"
                       "perturb_inertia = 0.1\n"
                       "delay_ticks = 3\n";
    assert_int_equal(load_text(&p, text, err, sizeof err), FJA_ERR_SIM_SYNTAX);
    assert_non_null(strstr(err, ":4: key 'delay_ticks' given again (first at line 1)"));
    assert_int_equal(p.delay_ticks, 1u); /* the second value was not taken */
}

static void test_unknown_key_is_rejected_with_its_name_and_line(void **state)
{
    (void)state;
    sim_params_t p;
    sim_params_default(&p);
    char err[256] = "";
    assert_int_equal(load_text(&p, "delay_ticks = 1\n\nplant_inertia = 0.2\n", err, sizeof err),
                     FJA_ERR_SIM_SYNTAX);
    assert_contains(err, "test.params:3:");
    assert_contains(err, "plant_inertia");
    assert_int_equal(p.delay_ticks, 1u); /* lines before the bad one stay applied */
}

static void test_non_finite_values_are_rejected(void **state)
{
    (void)state;
    const char *bad[] = {"nan", "inf", "-inf", "1e999"};
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; ++i) {
        sim_params_t p;
        sim_params_default(&p);
        char err[256] = "";
        assert_int_equal(sim_params_set(&p, "plant_damping_nms_rad", bad[i], err, sizeof err),
                         FJA_ERR_RANGE);
        assert_contains(err, "plant_damping_nms_rad");
        assert_true(p.plant_damping_nms_rad == 0.1414);
    }
}

static void test_out_of_range_values_are_rejected(void **state)
{
    (void)state;
    sim_params_t p;
    sim_params_default(&p);
    char err[256] = "";
    assert_int_equal(sim_params_set(&p, "plant_inertia_kgm2", "0", err, sizeof err),
                     FJA_ERR_RANGE); /* open lower bound */
    assert_contains(err, "(0,");
    assert_int_equal(sim_params_set(&p, "perturb_stiffness", "-0.95", err, sizeof err),
                     FJA_ERR_RANGE);
    assert_int_equal(sim_params_set(&p, "plant_substeps", "0", err, sizeof err), FJA_ERR_RANGE);
    assert_int_equal(sim_params_set(&p, "plant_substeps", "65", err, sizeof err), FJA_ERR_RANGE);
    assert_int_equal(load_text(&p, "p5_all_cases = 2\n", err, sizeof err), FJA_ERR_RANGE);
    assert_contains(err, "test.params:1:");
    assert_contains(err, "p5_all_cases");
}

static void test_malformed_values_and_lines_are_rejected(void **state)
{
    (void)state;
    sim_params_t p;
    sim_params_default(&p);
    char err[256] = "";
    assert_int_equal(sim_params_set(&p, "perturb_inertia", "0.3x", err, sizeof err),
                     FJA_ERR_SIM_SYNTAX);
    assert_int_equal(sim_params_set(&p, "delay_ticks", "1.5", err, sizeof err), FJA_ERR_SIM_SYNTAX);
    assert_int_equal(sim_params_set(&p, "delay_ticks", "-1", err, sizeof err), FJA_ERR_SIM_SYNTAX);
    assert_int_equal(sim_params_set(&p, "delay_ticks", "", err, sizeof err), FJA_ERR_SIM_SYNTAX);
    assert_int_equal(sim_params_set(&p, "plant_coulomb_nm", "unset", err, sizeof err),
                     FJA_ERR_SIM_SYNTAX); /* only ctrl_* keys can be unset */
    assert_int_equal(load_text(&p, "perturb_inertia 0.3\n", err, sizeof err), FJA_ERR_SIM_SYNTAX);
    assert_contains(err, "test.params:1:");
}

static void test_cross_checks_catch_an_inverted_frequency_range(void **state)
{
    (void)state;
    sim_params_t p;
    sim_params_default(&p);
    char err[256] = "";
    assert_int_equal(sim_params_set(&p, "p3_f_min_hz", "60", err, sizeof err), FJA_OK);
    assert_int_equal(sim_params_validate(&p, err, sizeof err), FJA_ERR_RANGE);
    assert_contains(err, "p3_f_min_hz");
}

static void test_perturbations_scale_the_plant_not_the_rest(void **state)
{
    (void)state;
    sim_params_t p;
    sim_params_default(&p);
    p.perturb_inertia = 0.3;
    p.perturb_stiffness = -0.1;
    const sim_human_t h = {.kind = SIM_HUMAN_GROUNDED};
    sim_plant_cfg_t c;
    sim_params_plant_cfg(&p, &h, &c);
    assert_true(fabs(c.inertia_kgm2 - 0.134 * 1.3) < 1e-15);
    assert_true(fabs(c.stiffness_nm_rad - 180.0) < 1e-12);
    assert_true(c.coulomb_nm == 0.957);
    assert_true(c.load_torque_nm == -1.509);
}

static void test_joint_encoder_error_keys_are_bounded_and_reach_the_plant(void **state)
{
    (void)state;
    sim_params_t p;
    sim_params_default(&p);
    char err[256] = "";
    assert_int_equal(sim_params_set(&p, "enc_err_h3_counts", "50.5", err, sizeof err),
                     FJA_ERR_RANGE);
    assert_contains(err, "enc_err_h3_counts");
    assert_int_equal(sim_params_set(&p, "enc_err_h8_counts", "nan", err, sizeof err),
                     FJA_ERR_RANGE);
    assert_int_equal(sim_params_set(&p, "enc_err_h9_counts", "1", err, sizeof err),
                     FJA_ERR_SIM_SYNTAX);
    assert_int_equal(sim_params_set(&p, "enc_err_h2_counts", "-1.5", err, sizeof err), FJA_OK);
    assert_int_equal(sim_params_set(&p, "enc_err_h2_phase_deg", "90", err, sizeof err), FJA_OK);
    const sim_human_t h = {.kind = SIM_HUMAN_GROUNDED};
    sim_plant_cfg_t c;
    sim_params_plant_cfg(&p, &h, &c);
    assert_true(c.joint_err_counts[1] == -1.5);
    assert_true(fabs(c.joint_err_phase_rad[1] - FJA_PI / 2.0) < 1e-15);
    for (size_t k = 0; k < SIM_PLANT_ENC_HARMONICS; ++k) {
        if (k != 1u) {
            assert_true(c.joint_err_counts[k] == 0.0);
        }
    }
}

static void test_help_and_dump_list_every_key(void **state)
{
    (void)state;
    FILE *f = tmpfile();
    assert_non_null(f);
    sim_params_t p;
    sim_params_default(&p);
    sim_params_dump(&p, f);
    rewind(f);
    /* A dump reads back as a parameter file. */
    sim_params_t q;
    sim_params_default(&q);
    q.delay_ticks = 7u;
    char err[256] = "";
    assert_int_equal(sim_params_load_stream(&q, f, "dump", err, sizeof err), FJA_OK);
    assert_int_equal(q.delay_ticks, 0u);
    fclose(f);
    assert_true(sim_params_has_key("stable_tau_bound_nm"));
    assert_false(sim_params_has_key("no_such_key"));
}

/* One name per parameter: a firmware parameter is keyed by its CAN name
 * (fja_params_table.h); its old spelling loads as the same key. */
static void test_firmware_parameters_take_their_can_names_and_old_names_still_load(void **state)
{
    (void)state;
    sim_params_t p;
    sim_params_default(&p);
    char err[256] = "";
    assert_int_equal(sim_params_set(&p, "ctrl.design.ph_taps", "8", err, sizeof err), FJA_OK);
    assert_true(p.ctrl_ph_taps == 8.0);
    assert_int_equal(sim_params_set(&p, "ctrl_ph_taps", "7", err, sizeof err), FJA_OK);
    assert_true(p.ctrl_ph_taps == 7.0);
    assert_int_equal(sim_params_set(&p, "ctrl.blend_s", "0.25", err, sizeof err), FJA_OK);
    assert_true(p.ctrl_blend_s == 0.25);
    assert_int_equal(sim_params_set(&p, "ctrl.design.delay_ticks", "2", err, sizeof err), FJA_OK);
    assert_int_equal(p.ctrl_delay_ticks, 2u);
    assert_string_equal(sim_params_key_name("ctrl_blend_s"), "ctrl.blend_s");
    assert_string_equal(sim_params_key_name("ctrl_delay_ticks"), "ctrl.design.delay_ticks");
    assert_string_equal(sim_params_key_name("ctrl.design.q_hz"), "ctrl.design.q_hz");
    assert_string_equal(sim_params_key_name("plant_coulomb_nm"), "plant_coulomb_nm");
    assert_null(sim_params_key_name("ctrl.q_hz")); /* not a name the table gives */
    assert_int_equal(sim_params_set(&p, "ctrl.q_hz", "20", err, sizeof err), FJA_ERR_SIM_SYNTAX);
    assert_contains(err, "unknown key 'ctrl.q_hz'");

    /* a key and its old name are one key in a file */
    sim_params_t q;
    sim_params_default(&q);
    assert_int_equal(load_text(&q, "ctrl.design.q_hz = 20\nctrl_q_hz = 20\n", err, sizeof err),
                     FJA_ERR_SIM_SYNTAX);
    assert_contains(err, ":2: key 'ctrl_q_hz' given again (first at line 1)");

    /* a class's design: <class>.NAME */
    sim_params_default(&q);
    assert_int_equal(load_text(&q, "ankle.ctrl.design.ph_taps = 8\n", err, sizeof err), FJA_OK);
    sim_params_t a;
    sim_params_for_class(&q, SIM_CLASS_ANKLE, &a);
    assert_true(a.ctrl_ph_taps == 8.0);
    assert_int_equal(sim_params_set(&q, "ankle.ctrl.design.current_tau_s", "0", err, sizeof err),
                     FJA_ERR_SIM_SYNTAX); /* the actuator's, not a class's */

    /* the dump spells every firmware parameter by its name */
    FILE *f = tmpfile();
    assert_non_null(f);
    sim_params_dump(&q, f);
    rewind(f);
    char line[160];
    bool class_line = false;
    while (fgets(line, sizeof line, f) != NULL) {
        if (strncmp(line, "ctrl_", 5) == 0 || strstr(line, "_ctrl_") != NULL) {
            fail_msg("the dump writes an old name: %s", line);
        }
        class_line = class_line || strcmp(line, "ankle.ctrl.design.ph_taps = 8\n") == 0;
    }
    fclose(f);
    assert_true(class_line);
}

/* The firmware's joint-encoder calibration, joint_cal.cos_counts[K] and
 * joint_cal.sin_counts[K], what a calibration writes: it replaces the oracle's. */
static void test_calibration_keys_give_the_firmware_its_calibration(void **state)
{
    (void)state;
    sim_params_t p;
    sim_params_default(&p);
    assert_false(p.fw_cal_given);
    char err[256] = "";
    assert_int_equal(sim_params_set(&p, "joint_cal.cos_counts[0]", "1e3", err, sizeof err),
                     FJA_ERR_RANGE);
    assert_contains(err, "joint_cal.cos_counts[0]");
    assert_false(p.fw_cal_given); /* the bad value was not taken */
    assert_int_equal(sim_params_set(&p, "joint_cal.cos_counts[8]", "1", err, sizeof err),
                     FJA_ERR_SIM_SYNTAX);
    assert_int_equal(sim_params_set(&p, "joint_cal.sin_counts[]", "1", err, sizeof err),
                     FJA_ERR_SIM_SYNTAX);
    assert_int_equal(load_text(&p,
                               "joint_cal.sin_counts[3] = -1.25\njoint_cal.cos_counts[7] = 0.5\n",
                               err, sizeof err),
                     FJA_OK);
    assert_true(p.fw_cal_given);
    assert_true(p.fw_cal_sin_counts[3] == -1.25 && p.fw_cal_cos_counts[7] == 0.5);
    assert_true(p.fw_cal_cos_counts[0] == 0.0);
    sim_params_t q;
    sim_params_default(&q);
    assert_int_equal(load_text(&q, "joint_cal.sin_counts[3] = 1\njoint_cal.sin_counts[3] = 2\n",
                               err, sizeof err),
                     FJA_ERR_SIM_SYNTAX);
    assert_contains(err, "given again");
    /* the dump carries it, and reads back */
    FILE *f = tmpfile();
    assert_non_null(f);
    sim_params_dump(&p, f);
    rewind(f);
    sim_params_default(&q);
    assert_int_equal(sim_params_load_stream(&q, f, "dump", err, sizeof err), FJA_OK);
    fclose(f);
    assert_true(q.fw_cal_given && q.fw_cal_sin_counts[3] == -1.25 && q.fw_cal_cos_counts[7] == 0.5);
}

/* The hip case's I_H and m g l, worked by hand from Winter's fractions
 * (sim_params.c, whole_leg_male): 2.98 kg m^2 and 49.8 N m. */
static void test_hip_case_is_the_whole_leg_from_winters_fractions(void **state)
{
    (void)state;
    sim_params_t p;
    sim_params_default(&p);
    assert_true(fabs(p.human_hip_m_inertia_kgm2 - 2.9805) < 1e-3);
    assert_true(fabs(p.human_hip_m_mgl_nm - 49.773) < 1e-2);
    assert_true(p.human_hip_m_damping_nms_rad == 0.5);
    /* heavier and longer than the male knee case (shank and foot) */
    assert_true(p.human_hip_m_inertia_kgm2 > p.human_knee_m_inertia_kgm2);
    assert_true(p.human_hip_m_mgl_nm > p.human_knee_m_mgl_nm);
}

static void test_class_keys_override_one_class_and_default_to_the_shared_design(void **state)
{
    (void)state;
    sim_params_t p;
    sim_params_default(&p);
    char err[256] = "";
    assert_true(sim_params_design_keys() <= SIM_PARAMS_CTRL_SLOTS);
    assert_true(sim_params_design_keys() >= 24u);
    assert_int_equal(load_text(&p, "ctrl_ph_hz = 40\nankle_ctrl_ph_taps = 8\nhip_ctrl_q_hz = 20\n",
                               err, sizeof err),
                     FJA_OK);
    sim_params_t a, k, h;
    sim_params_for_class(&p, SIM_CLASS_ANKLE, &a);
    sim_params_for_class(&p, SIM_CLASS_KNEE, &k);
    sim_params_for_class(&a, SIM_CLASS_HIP, &h); /* from another class: starts from the shared */
    assert_true(a.ctrl_ph_taps == 8.0 && a.ctrl_ph_hz == 40.0 && isnan(a.ctrl_q_hz));
    assert_true(isnan(k.ctrl_ph_taps) && k.ctrl_ph_hz == 40.0 && isnan(k.ctrl_q_hz));
    assert_true(isnan(h.ctrl_ph_taps) && h.ctrl_ph_hz == 40.0 && h.ctrl_q_hz == 20.0);
    assert_int_equal(h.design_class, SIM_CLASS_HIP);
    /* checked like the shared key, named in full */
    assert_int_equal(sim_params_set(&p, "knee_ctrl_ph_taps", "9", err, sizeof err), FJA_ERR_RANGE);
    assert_contains(err, "knee_ctrl_ph_taps");
    sim_params_for_class(&p, SIM_CLASS_KNEE, &k);
    assert_true(isnan(k.ctrl_ph_taps)); /* the bad value was not taken */
    assert_int_equal(sim_params_set(&p, "elbow_ctrl_ph_taps", "8", err, sizeof err),
                     FJA_ERR_SIM_SYNTAX);
    /* the declared current lag is the actuator's, not a class's */
    assert_false(sim_params_has_key("ankle_ctrl_current_tau_s"));
    assert_true(sim_params_has_key("grounded_ctrl_lq_r"));
    /* a class key given twice in one file names both lines */
    sim_params_t q;
    sim_params_default(&q);
    assert_int_equal(
        load_text(&q, "ankle_ctrl_ph_taps = 8\nankle_ctrl_ph_taps = 7\n", err, sizeof err),
        FJA_ERR_SIM_SYNTAX);
    assert_contains(err, ":2: key 'ankle_ctrl_ph_taps' given again (first at line 1)");
    /* a dump carries the overrides and reads back */
    FILE *f = tmpfile();
    assert_non_null(f);
    sim_params_dump(&p, f);
    rewind(f);
    sim_params_t r;
    sim_params_default(&r);
    assert_int_equal(sim_params_load_stream(&r, f, "dump", err, sizeof err), FJA_OK);
    fclose(f);
    sim_params_t ra;
    sim_params_for_class(&r, SIM_CLASS_ANKLE, &ra);
    assert_true(ra.ctrl_ph_taps == 8.0);
}

static void test_reference_names_the_joint_encoder(void **state)
{
    (void)state;
    sim_params_t p;
    sim_params_default(&p);
    char err[128] = "";
    assert_string_equal(sim_params_reference_name(&p), "default");
    assert_int_equal(sim_params_set_reference(&p, "hires", err, sizeof err), FJA_OK);
    assert_int_equal(p.plant_joint_counts_per_rev, 524288u);
    assert_string_equal(sim_params_reference_name(&p), "hires");
    assert_true(fabs(sim_params_ground_angle_rad(&p) - 0.5 * 6.283185307179586 / 524288.0) < 1e-15);
    assert_int_equal(sim_params_set_reference(&p, "ultra", err, sizeof err), FJA_ERR_SIM_SYNTAX);
    assert_contains(err, "ultra");
    assert_int_equal(p.plant_joint_counts_per_rev, 524288u); /* kept */
    assert_int_equal(sim_params_set_reference(&p, "default", err, sizeof err), FJA_OK);
    assert_int_equal(p.plant_joint_counts_per_rev, 16384u);
    p.plant_joint_counts_per_rev = 1u << 20;
    assert_string_equal(sim_params_reference_name(&p), "custom");
}

static void test_cia402_actuation_keys_are_checked_and_off_by_default(void **state)
{
    (void)state;
    sim_params_t p;
    sim_params_default(&p);
    assert_int_equal(p.actuation, SIM_ACTUATION_IDEAL);
    assert_true(p.cia402_rated_torque_mnm == 181.0); /* docs/cia402.eds 0x6076 = 0xB5 */
    assert_int_equal(p.cia402_max_torque_permille, 3000u);
    assert_int_equal(sim_params_declared_delay(&p), 0u);
    assert_int_equal(sim_params_set(&p, "actuation", "2", NULL, 0), FJA_ERR_RANGE);
    assert_int_equal(sim_params_set(&p, "cia402_rated_torque_mnm", "0", NULL, 0), FJA_ERR_RANGE);
    assert_int_equal(sim_params_set(&p, "cia402_max_torque_permille", "0", NULL, 0), FJA_ERR_RANGE);
    assert_int_equal(sim_params_set(&p, "cia402_max_torque_permille", "32768", NULL, 0),
                     FJA_ERR_RANGE);
    assert_int_equal(p.actuation, SIM_ACTUATION_IDEAL); /* unchanged on error */
    assert_int_equal(sim_params_set(&p, "actuation", "1", NULL, 0), FJA_OK);
    assert_int_equal(sim_params_set(&p, "ctrl_delay_ticks", "2", NULL, 0), FJA_OK);
    assert_int_equal(sim_params_declared_delay(&p), 3u); /* the PDO's tick on top */
    assert_string_equal(sim_actuation_name(p.actuation), "cia402");
    assert_string_equal(sim_actuation_name(SIM_ACTUATION_IDEAL), "ideal");
    assert_int_equal(sim_params_validate(&p, NULL, 0), FJA_OK);
}

/* The sample ages: the plant's keys (its own names, us) and the declared
 * ones (the firmware's names), checked, and each where it belongs: the
 * plant latches with the first, the configuration declares the second. */
static void test_sample_age_keys_reach_the_plant_and_the_configuration(void **state)
{
    (void)state;
    sim_params_t p;
    sim_params_default(&p);
    assert_int_equal(p.plant_motor_age_us, 0u);
    assert_int_equal(p.ctrl_motor_age_us, 0u);
    char err[256] = "";
    assert_int_equal(sim_params_set(&p, "plant_motor_age_us", "2001", err, sizeof err),
                     FJA_ERR_RANGE);
    assert_contains(err, "plant_motor_age_us");
    assert_int_equal(sim_params_set(&p, "ctrl.joint_age_us", "2001", NULL, 0), FJA_ERR_RANGE);
    assert_int_equal(p.ctrl_joint_age_us, 0u); /* unchanged on error */
    assert_int_equal(sim_params_set(&p, "plant_motor_age_us", "500", NULL, 0), FJA_OK);
    assert_int_equal(sim_params_set(&p, "plant_joint_age_us", "100", NULL, 0), FJA_OK);
    assert_int_equal(sim_params_set(&p, "ctrl.motor_age_us", "400", NULL, 0), FJA_OK);
    assert_int_equal(sim_params_set(&p, "ctrl.joint_age_us", "100", NULL, 0), FJA_OK);
    assert_string_equal(sim_params_key_name("ctrl_motor_age_us"), "ctrl.motor_age_us");
    assert_string_equal(sim_params_key_name("plant_joint_age_us"), "plant_joint_age_us");
    sim_plant_cfg_t pc;
    const sim_human_t grounded = {.kind = SIM_HUMAN_GROUNDED};
    sim_params_plant_cfg(&p, &grounded, &pc);
    assert_true(fabs(pc.motor_age_s - 500e-6) < 1e-12);
    assert_true(fabs(pc.joint_age_s - 100e-6) < 1e-12);
    fja_app_cfg_t cfg;
    assert_int_equal(sim_loop_app_cfg(&p, &cfg), FJA_OK);
    assert_int_equal(cfg.ctrl.motor_age_us, 400u);
    assert_int_equal(cfg.ctrl.joint_age_us, 100u);
    assert_int_equal(fja_app_check_cfg(&cfg), FJA_OK);
}

static void test_cia402_actuation_sends_whole_units_one_tick_later(void **state)
{
    (void)state;
    sim_params_t p;
    sim_params_default(&p);
    p.actuation = SIM_ACTUATION_CIA402;
    static sim_loop_t l; /* large, and holds pointers into itself */
    const sim_human_t grounded = {.kind = SIM_HUMAN_GROUNDED,
                                  .theta0_rad = sim_params_ground_angle_rad(&p)};
    assert_int_equal(sim_loop_init(&l, &p, &grounded), FJA_OK);
    assert_int_equal(l.app_cfg.ctrl.design.delay_ticks, 1u); /* declared */
    assert_int_equal(l.delay_ticks, 1u);                     /* and applied */
    assert_int_equal(sim_loop_enable(&l, SIM_CONTROL_FULL, FJA_MODE_TORQUE), FJA_OK);
    assert_int_equal(sim_loop_set_torque(&l, 1.0), FJA_OK);
    /* one unit: 0.181 N m / 1000 at the motor, as a current */
    const double amps_per_unit = 181.0e-6 / p.plant_torque_constant_nm_a;
    double prev_sent = 0.0, sum_cmd = 0.0, sum_sent = 0.0;
    int moved = 0;
    for (int n = 0; n < 3000; ++n) {
        sim_sample_t s;
        sim_loop_tick(&l, &s);
        const double units = s.current_sent_a / amps_per_unit;
        assert_true(fabs(units - round(units)) < 1e-3);
        assert_true(fabs(s.current_sent_a - s.current_cmd_a) <= amps_per_unit * 1.001);
        assert_true(s.current_applied_a == prev_sent); /* the PDO's tick */
        moved += s.current_sent_a != s.current_cmd_a;
        prev_sent = s.current_sent_a;
        sum_cmd += s.current_cmd_a;
        sum_sent += s.current_sent_a;
        assert_int_equal(s.fault, 0u);
    }
    assert_true(moved > 1000); /* the command is quantised, not passed on */
    /* error feedback: the sums differ by the residual, at most half a unit, and
     * the input's fixed point, 2^-17 unit a tick */
    assert_true(fabs(sum_sent - sum_cmd) <= (0.5 + 3000.0 / 131072.0) * amps_per_unit + 1e-6);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_defaults_are_the_reference_actuator_and_validate),
        cmocka_unit_test(test_file_sets_keys_and_ignores_comments_and_blank_lines),
        cmocka_unit_test(test_key_given_twice_in_one_file_names_both_lines),
        cmocka_unit_test(test_unknown_key_is_rejected_with_its_name_and_line),
        cmocka_unit_test(test_non_finite_values_are_rejected),
        cmocka_unit_test(test_out_of_range_values_are_rejected),
        cmocka_unit_test(test_malformed_values_and_lines_are_rejected),
        cmocka_unit_test(test_cross_checks_catch_an_inverted_frequency_range),
        cmocka_unit_test(test_perturbations_scale_the_plant_not_the_rest),
        cmocka_unit_test(test_joint_encoder_error_keys_are_bounded_and_reach_the_plant),
        cmocka_unit_test(test_help_and_dump_list_every_key),
        cmocka_unit_test(test_firmware_parameters_take_their_can_names_and_old_names_still_load),
        cmocka_unit_test(test_calibration_keys_give_the_firmware_its_calibration),
        cmocka_unit_test(test_hip_case_is_the_whole_leg_from_winters_fractions),
        cmocka_unit_test(test_class_keys_override_one_class_and_default_to_the_shared_design),
        cmocka_unit_test(test_reference_names_the_joint_encoder),
        cmocka_unit_test(test_cia402_actuation_keys_are_checked_and_off_by_default),
        cmocka_unit_test(test_cia402_actuation_sends_whole_units_one_tick_later),
        cmocka_unit_test(test_sample_age_keys_reach_the_plant_and_the_configuration),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
