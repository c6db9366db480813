// SPDX-License-Identifier: Apache-2.0
/*
 * test_fja_can_cli.c - fja_can's parts that need no CAN interface: its
 * parameter table against the firmware's own record (which member each
 * index writes, through fja_params_set), the value text both ways, the
 * `params` arguments to the frame the firmware decodes, and `ident`'s
 * ARM_IDENT before START_IDENT.
 */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include <cmocka.h>

#include "fja_can_cli.h"
#include "fja_can_proto.h"
#include "fja_params.h"
#include "fja_math.h"

static uint32_t f32_bits(float f)
{
    uint32_t u;
    memcpy(&u, &f, sizeof u);
    return u;
}

/* Record bits other than b that the member still holds and that the
 * firmware's write takes (within the field's own range, fja_params_set):
 * the first of a few neighbours of b that it accepts. */
static uint32_t other_bits(const fjc_param_t *p, uint16_t index, uint32_t b)
{
    uint32_t cand[3];
    switch (p->type) {
    case FJC_T_F32: {
        float f;
        memcpy(&f, &b, sizeof f);
        cand[0] = f32_bits(f + 1.0f);
        cand[1] = f32_bits(f * 0.5f);
        cand[2] = f32_bits(f + 1.0e-3f);
        break;
    }
    case FJC_T_INT:
        cand[0] = (uint32_t)((int32_t)b > 0 ? (int32_t)b - 1 : (int32_t)b + 1);
        cand[1] = (uint32_t)((int32_t)b + 1);
        cand[2] = (uint32_t)(-(int32_t)b);
        break;
    default:
        cand[0] = b ^ 1u;
        cand[1] = b + 1u;
        cand[2] = b - 1u;
        break;
    }
    for (size_t k = 0; k < 3u; ++k) {
        fja_app_cfg_t probe;
        fja_app_cfg_default(&probe);
        if (cand[k] != b && fja_params_set(&probe, index, cand[k]) == 0) {
            return cand[k];
        }
    }
    fail_msg("index %u (%s): no other value the write takes", (unsigned)index, p->name);
    return b;
}

static void test_every_record_index_names_the_member_the_firmware_writes(void **state)
{
    (void)state;
    size_t n = 0;
    const fjc_param_t *t = fjc_params(&n);
    assert_true(n > FJA_PARAMS_COUNT);
    for (uint16_t i = 0; i < FJA_PARAMS_COUNT; ++i) {
        const fjc_param_t *p = &t[i];
        assert_int_equal(p->index, i);
        assert_ptr_equal(fjc_param_by_index(i), p);
        assert_ptr_equal(fjc_param_lookup(p->name), p);
        assert_true(p->type != FJC_T_RO && p->size > 0u);
        fja_app_cfg_t a;
        fja_app_cfg_t b;
        memset(&a, 0, sizeof a);
        fja_app_cfg_default(&a);
        memcpy(&b, &a, sizeof b);
        uint32_t bits = 0;
        assert_int_equal(fja_params_get(&a, i, &bits), 0);
        const uint32_t nb = other_bits(p, i, bits);
        assert_int_equal(fja_params_set(&b, i, nb), 0);
        /* The bytes the firmware changed lie inside the member the table names. */
        const uint8_t *pa = (const uint8_t *)&a;
        const uint8_t *pb = (const uint8_t *)&b;
        unsigned changed = 0;
        for (size_t k = 0; k < sizeof a; ++k) {
            if (pa[k] != pb[k]) {
                ++changed;
                if (k < p->offset || k >= (size_t)p->offset + p->size) {
                    fail_msg("index %u (%s): byte %zu changed, outside the member", (unsigned)i,
                             p->name, k);
                }
            }
        }
        assert_true(changed > 0u);
        /* The value's text reads back to the same bits, as the firmware holds them. */
        char text[48];
        fjc_param_format(p, nb, text, sizeof text);
        uint32_t parsed = 0;
        if (!fjc_param_parse(p, text, &parsed)) {
            fail_msg("index %u (%s): '%s' does not parse", (unsigned)i, p->name, text);
        }
        assert_int_equal(parsed, nb);
        uint32_t back = 0;
        assert_int_equal(fja_params_get(&b, i, &back), 0);
        assert_int_equal(back, nb);
    }
}

static void test_known_indices_and_read_only_entries(void **state)
{
    (void)state;
    assert_string_equal(fjc_param_by_index(FJA_PARAMS_INDEX_JOINT_ZERO)->name,
                        "joint_enc.zero_counts");
    assert_string_equal(fjc_param_by_index(FJA_PARAMS_INDEX_NODE_ID)->name, "can_node_id");
    assert_string_equal(fjc_param_by_index(FJA_PARAMS_INDEX_BOOT)->name, "boot");
    assert_string_equal(fjc_param_by_index(FJA_PARAMS_INDEX_WARNINGS)->name, "warnings");
    const fjc_param_t *wd =
        fjc_param_by_index(FJA_PARAMS_INDEX_FAULT_COUNT + (uint32_t)FJA_FAULT_WATCHDOG);
    assert_non_null(wd);
    assert_string_equal(wd->name, "fault_count.watchdog");
    assert_int_equal(wd->type, FJC_T_RO);
    assert_ptr_equal(fjc_param_lookup("0x106"), wd);
    assert_null(fjc_param_by_index(FJA_PARAMS_COUNT));
    assert_null(fjc_param_lookup("ctrl.no_such_gain"));
    assert_null(fjc_param_lookup("-1"));
    uint32_t bits = 0;
    assert_false(fjc_param_parse(wd, "0", &bits));
    /* fja_can calibrate reads the fit as cos_counts[0] + k and sin_counts[0] + k. */
    const fjc_param_t *c0 = fjc_param_lookup("joint_cal.cos_counts[0]");
    const fjc_param_t *s0 = fjc_param_lookup("joint_cal.sin_counts[0]");
    assert_non_null(c0);
    assert_non_null(s0);
    for (uint32_t k = 0; k < FJA_CAL_HARMONICS; ++k) {
        char name[40];
        (void)snprintf(name, sizeof name, "joint_cal.cos_counts[%u]", (unsigned)k);
        assert_ptr_equal(fjc_param_by_index(c0->index + k), fjc_param_lookup(name));
        (void)snprintf(name, sizeof name, "joint_cal.sin_counts[%u]", (unsigned)k);
        assert_ptr_equal(fjc_param_by_index(s0->index + k), fjc_param_lookup(name));
    }
}

/* Parse argv, encode the command, decode it as the node does: the same command. */
static void check_frame(int argc, char **argv, uint32_t id, uint8_t dlc, const uint8_t *data)
{
    fjc_params_req_t req;
    char err[160];
    if (!fjc_params_args(argc, argv, &req, err, sizeof err)) {
        fail_msg("refused: %s", err);
    }
    fja_hal_can_frame_t f;
    assert_int_equal(fja_can_encode_cmd(req.node, &req.cmd, &f), 0);
    assert_int_equal(f.id, FJA_CAN_CMD_PREFIX | id); /* id: the low 11 bits */
    assert_true(f.extended);
    assert_int_equal(f.dlc, dlc);
    assert_memory_equal(f.data, data, dlc);
    fja_cmd_t back;
    assert_int_equal(fja_can_decode_cmd(&f, req.node, &back), 0);
    assert_int_equal(back.kind, req.cmd.kind);
    assert_int_equal(back.param_index, req.cmd.param_index);
    assert_int_equal(back.param_value, req.cmd.param_value);
}

static void test_params_arguments_build_the_frames_the_node_decodes(void **state)
{
    (void)state;
    char *get[] = {"2", "get", "42"};
    check_frame(3, get, 0x502u, 2u, (const uint8_t[]){0x2A, 0x00});
    char *get_name[] = {"2", "get", "warnings"};
    check_frame(3, get_name, 0x502u, 2u, (const uint8_t[]){0x01, 0x02});
    const uint32_t b = f32_bits(7.5f);
    const uint16_t imax = fjc_param_lookup("ctrl.current_max_a")->index;
    char *set_f[] = {"1", "set", "ctrl.current_max_a", "7.5"};
    check_frame(4, set_f, 0x541u, 6u,
                (const uint8_t[]){(uint8_t)imax, 0x00, (uint8_t)b, (uint8_t)(b >> 8),
                                  (uint8_t)(b >> 16), (uint8_t)(b >> 24)});
    char *set_i8[] = {"1", "set", "joint_enc.direction", "-1"};
    check_frame(4, set_i8, 0x541u, 6u,
                (const uint8_t[]){(uint8_t)fjc_param_lookup("joint_enc.direction")->index, 0x00,
                                  0xFF, 0xFF, 0xFF, 0xFF});
    char *set_mod[] = {"1", "set", "motor_enc.modulus", "4294967296"};
    check_frame(4, set_mod, 0x541u, 6u,
                (const uint8_t[]){(uint8_t)fjc_param_lookup("motor_enc.modulus")->index, 0x00, 0xFF,
                                  0xFF, 0xFF, 0xFF});
    char *save[] = {"63", "save"};
    check_frame(2, save, 0x5BFu, 1u, (const uint8_t[]){1});
    char *restore[] = {"1", "restore"};
    check_frame(2, restore, 0x581u, 1u, (const uint8_t[]){2});
    char *dump[] = {"1", "dump"};
    fjc_params_req_t req;
    char err[160];
    assert_true(fjc_params_args(2, dump, &req, err, sizeof err));
    assert_int_equal(req.op, FJC_PARAMS_DUMP);
    assert_int_equal(req.cmd.kind, FJA_CMD_PARAM_READ);
}

static void test_params_arguments_refused_with_a_reason(void **state)
{
    (void)state;
    static char *bad[][4] = {
        {"0", "get", "1", NULL},                     /* broadcast: never */
        {"64", "get", "1", NULL},                    /* node out of range */
        {"1", "get", NULL, NULL},                    /* no index */
        {"1", "get", NULL, NULL},                    /* past the record: set below */
        {"1", "frob", NULL, NULL},                   /* no such operation */
        {"1", "save", "now", NULL},                  /* extra argument */
        {"1", "set", "42", NULL},                    /* no value */
        {"1", "set", "42", "256"},                   /* uint8 */
        {"1", "set", "42", "-1"},                    /* unsigned */
        {"1", "set", "42", "1.5"},                   /* integer */
        {"1", "set", "joint_enc.direction", "-129"}, /* int8 */
        {"1", "set", "ctrl.gear_ratio", "nan"},      /* not finite */
        {"1", "set", "ctrl.gear_ratio", "1e39"},     /* beyond float32 */
        {"1", "set", "ctrl.gear_ratio", "7x"},       /* not a number */
        {"1", "set", "joint_grounded", "2"},         /* bool */
        {"1", "set", "motor_enc.modulus", "1"},      /* modulus >= 2 */
        {"1", "set", "warnings", "0"},               /* read only */
        {"1", "set", "fault_count.watchdog", "0"},   /* read only */
    };
    static char past[12];
    (void)snprintf(past, sizeof past, "%u", (unsigned)FJA_PARAMS_COUNT);
    bad[3][2] = past;
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; ++i) {
        int argc = 0;
        while (argc < 4 && bad[i][argc] != NULL) {
            ++argc;
        }
        fjc_params_req_t req;
        char err[160] = "";
        if (fjc_params_args(argc, bad[i], &req, err, sizeof err)) {
            fail_msg("case %zu accepted", i);
        }
        assert_true(strlen(err) > 0u);
    }
}

/* calibrate NODE [SPEED [REVOLUTIONS]]: ARM_IDENT then START_CAL to the
 * node, with the firmware's own bounds on the arguments. */
static void test_calibrate_arguments_and_frames(void **state)
{
    (void)state;
    static char *ok_args[] = {"3", "-0.25", "2"};
    uint8_t node = 0u;
    fja_cmd_t start;
    char err[160] = "";
    assert_true(fjc_cal_args(3, ok_args, &node, &start, err, sizeof err));
    assert_int_equal(node, 3u);
    assert_int_equal(start.kind, FJA_CMD_START_CAL);
    assert_true(start.cal_speed_rad_s == -0.25f);
    assert_int_equal(start.cal_revolutions, 2u);
    /* 2 holds of 0.5 s, 2 leads of 0.25 rad and 2 revolutions at 0.25 rad/s */
    assert_true(fabs(fjc_cal_duration_s(&start) - (1.0 + (0.5 + 2.0 * FJA_TWO_PI) / 0.25)) < 1e-6);
    fja_hal_can_frame_t f[2];
    assert_int_equal(fjc_ident_frames(node, &start, f), FJA_OK);
    fja_cmd_t d;
    assert_int_equal(fja_can_decode_cmd(&f[0], 3u, &d), FJA_OK);
    assert_int_equal(d.kind, FJA_CMD_ARM_IDENT);
    assert_int_equal(fja_can_decode_cmd(&f[1], 3u, &d), FJA_OK);
    assert_int_equal(d.kind, FJA_CMD_START_CAL);
    assert_int_equal(fjc_ident_frames(0u, &start, f), FJA_ERR_CAN_NODE); /* never broadcast */
    static char *defaults[] = {"1"};
    assert_true(fjc_cal_args(1, defaults, &node, &start, err, sizeof err));
    assert_true(start.cal_speed_rad_s == 0.0f && start.cal_revolutions == 0u);
    static char *bad[][3] = {{"0", NULL, NULL},  {"64", NULL, NULL}, {"1", "0.001", NULL},
                             {"1", "1.5", NULL}, {"1", "nan", NULL}, {"1", "0.1", "17"},
                             {"1", "0.1", "-1"}};
    const int argcs[] = {1, 1, 2, 2, 2, 3, 3};
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; ++i) {
        err[0] = '\0';
        if (fjc_cal_args(argcs[i], bad[i], &node, &start, err, sizeof err)) {
            fail_msg("case %zu accepted", i);
        }
        assert_true(strlen(err) > 0u);
    }
    assert_string_equal(fjc_cal_state_name(2u), "done");
}

static void test_ident_sends_arm_ident_then_start_ident_addressed(void **state)
{
    (void)state;
    const fja_cmd_t start = {.kind = FJA_CMD_START_IDENT,
                             .ident_kind = FJA_IDENT_PRBS,
                             .ident_amplitude_a = 1.0f,
                             .ident_duration_s = 20.0f};
    fja_hal_can_frame_t f[2];
    assert_int_equal(fjc_ident_frames(3u, &start, f), 0);
    fja_cmd_t c;
    assert_int_equal(fja_can_decode_cmd(&f[0], 3u, &c), 0);
    assert_int_equal(c.kind, FJA_CMD_ARM_IDENT);
    assert_int_equal(f[0].id, 0x16000B43u);
    assert_true(f[0].extended);
    assert_int_equal(fja_can_decode_cmd(&f[1], 3u, &c), 0);
    assert_int_equal(c.kind, FJA_CMD_START_IDENT);
    assert_true(fabsf(c.ident_amplitude_a - 1.0f) < 1e-6f);
    /* Another node does not take them as its own. */
    assert_int_equal(fja_can_decode_cmd(&f[0], 4u, &c), FJA_ERR_CAN_NODE);
    /* Never broadcast, and only a START_IDENT. */
    assert_int_equal(fjc_ident_frames(0u, &start, f), FJA_ERR_CAN_NODE);
    assert_int_not_equal(fjc_ident_frames(3u, &(fja_cmd_t){.kind = FJA_CMD_HEARTBEAT}, f), 0);
}

/* A record, to a parameter file and back: every parameter's bits, a
 * configuration the firmware accepts with the values a real one has (the
 * defaults, a calibration, odd floats), and the same record bytes. */
static void test_params_file_round_trips_the_record_bit_for_bit(void **state)
{
    (void)state;
    fja_app_cfg_t c;
    fja_app_cfg_default(&c);
    c.joint_enc.zero_counts = -1234;
    c.joint_cal.cos_counts[2] = 0.1f;
    c.joint_cal.sin_counts[7] = -1.0f / 3.0f;
    c.ctrl.design.inertia_kgm2 = 1.0e-38f * 3.0f; /* a subnormal-neighbourhood value */
    c.ctrl.joint_fuse_hz = 12.3456789f;
    c.state_div = 1u;
    c.state_reply = true;
    uint32_t bits[FJA_PARAMS_COUNT];
    for (uint32_t i = 0; i < FJA_PARAMS_COUNT; ++i) {
        assert_int_equal(fja_params_get(&c, (uint16_t)i, &bits[i]), 0);
    }
    const char *path = "test_fja_can_cli.params";
    assert_int_equal(fjc_params_write_file(path, bits, "a test"), 0);
    fjc_file_value_t vals[FJA_PARAMS_COUNT];
    size_t n = 0;
    char err[256] = "";
    assert_int_equal(fjc_params_read_file(path, vals, FJA_PARAMS_COUNT, &n, NULL, err, sizeof err),
                     0);
    assert_int_equal(n, FJA_PARAMS_COUNT);
    fja_app_cfg_t d;
    fja_app_cfg_default(&d);
    for (size_t k = 0; k < n; ++k) {
        assert_int_equal(vals[k].param->index, k);
        assert_int_equal(vals[k].bits, bits[k]);
        assert_int_equal(fja_params_set(&d, vals[k].param->index, vals[k].bits), 0);
    }
    uint8_t ra[FJA_PARAMS_RECORD];
    uint8_t rb[FJA_PARAMS_RECORD];
    assert_int_equal(fja_params_encode(&c, 1u, ra, sizeof ra), (int)FJA_PARAMS_RECORD);
    assert_int_equal(fja_params_encode(&d, 1u, rb, sizeof rb), (int)FJA_PARAMS_RECORD);
    assert_memory_equal(ra, rb, sizeof ra);
    remove(path);
}

static void write_text(const char *path, const char *text)
{
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    fputs(text, f);
    fclose(f);
}

static void test_params_file_takes_old_names_with_a_warning_and_refuses_bad_lines(void **state)
{
    (void)state;
    bool old = true;
    assert_string_equal(fjc_param_of_file_name("ctrl.design.ph_taps", &old)->name,
                        "ctrl.design.ph_taps");
    assert_false(old);
    assert_string_equal(fjc_param_of_file_name("ctrl_ph_taps", &old)->name, "ctrl.design.ph_taps");
    assert_true(old);
    assert_string_equal(fjc_param_of_file_name("ctrl_blend_s", &old)->name, "ctrl.blend_s");
    assert_string_equal(fjc_param_of_file_name("joint_enc_zero_counts", &old)->name,
                        "joint_enc.zero_counts");
    assert_null(fjc_param_of_file_name("plant_coulomb_nm", &old));
    assert_null(fjc_param_of_file_name("boot", &old)); /* read only */

    /* a parameter file in the old names (what fja_ident_fit wrote before it wrote the CAN names) */
    const char *path = "test_fja_can_cli_old.params";
    write_text(path, "# fja_ident_fit: identified from x.csv\n"
                     "ctrl_inertia_kgm2 = 0.000123  # +- 1e-06\n"
                     "ctrl_damping_nms_rad = 0.002  # +- 1e-05\n"
                     "ctrl_stiffness_nm_rad = 198.5  # +- 0.5\n"
                     "# plant_coulomb_nm = 0.01  # +- 0.001\n"
                     "61     state_div                          5\n"
                     "512    boot                               0\n");
    fjc_file_value_t vals[8];
    size_t n = 0;
    char err[256] = "";
    FILE *warn = tmpfile();
    assert_non_null(warn);
    /* index 61 is not state_div: refused, naming the line */
    assert_int_equal(fjc_params_read_file(path, vals, 8, &n, warn, err, sizeof err),
                     FJA_ERR_TOOL_SYNTAX);
    assert_non_null(strstr(err, ":6: 61 state_div"));
    char line[32];
    snprintf(line, sizeof line, "%u     state_div 5\n",
             (unsigned)fjc_param_lookup("state_div")->index);
    write_text(path, "ctrl_inertia_kgm2 = 0.000123  # +- 1e-06\n"
                     "ctrl_damping_nms_rad = 0.002\n"
                     "ctrl_stiffness_nm_rad = 198.5\n"
                     "512    boot                               0\n");
    FILE *f = fopen(path, "a");
    fputs(line, f);
    fclose(f);
    assert_int_equal(fjc_params_read_file(path, vals, 8, &n, warn, err, sizeof err), 0);
    assert_int_equal(n, 4);
    assert_string_equal(vals[0].param->name, "ctrl.design.inertia_kgm2");
    assert_string_equal(vals[2].param->name, "ctrl.design.stiffness_nm_rad");
    assert_string_equal(vals[3].param->name, "state_div");
    assert_int_equal(vals[3].bits, 5u);
    float k;
    memcpy(&k, &vals[2].bits, sizeof k);
    assert_true(k == 198.5f);
    rewind(warn);
    char w[256] = "";
    assert_non_null(fgets(w, sizeof w, warn));
    assert_non_null(strstr(w, "ctrl_inertia_kgm2 is the old name of ctrl.design.inertia_kgm2"));
    fclose(warn);

    /* the same parameter twice (old and new name), a bad value, an unknown name */
    write_text(path, "ctrl.design.ph_taps = 5\nctrl_ph_taps = 5\n");
    assert_int_equal(fjc_params_read_file(path, vals, 8, &n, NULL, err, sizeof err),
                     FJA_ERR_TOOL_SYNTAX);
    assert_non_null(strstr(err, ":2: ctrl.design.ph_taps is given twice"));
    write_text(path, "ctrl.design.ph_taps = 500\n");
    assert_int_equal(fjc_params_read_file(path, vals, 8, &n, NULL, err, sizeof err),
                     FJA_ERR_TOOL_SYNTAX);
    assert_non_null(strstr(err, ":1: '500' is not a value of ctrl.design.ph_taps"));
    write_text(path, "plant_coulomb_nm = 0.1\n");
    assert_int_equal(fjc_params_read_file(path, vals, 8, &n, NULL, err, sizeof err),
                     FJA_ERR_TOOL_SYNTAX);
    assert_non_null(strstr(err, "'plant_coulomb_nm' is not a parameter"));
    remove(path);
    /* a file that is not there: the system refuses it, not the syntax */
    assert_int_equal(fjc_params_read_file(path, vals, 8, &n, NULL, err, sizeof err),
                     FJA_ERR_TOOL_SYSTEM);
}

static void test_drive_fault_values_are_decoded_by_their_packing(void **state)
{
    (void)state;
    char b[64];
    fjc_fault_value_format(FJA_FAULT_DRIVE_EMCY, (float)0x231081, b, sizeof b);
    assert_string_equal(b, "EMCY 0x2310, error register 0x81");
    fjc_fault_value_format(FJA_FAULT_DRIVE_EMCY, (float)0xFFFFFF, b, sizeof b);
    assert_string_equal(b, "EMCY 0xFFFF, error register 0xFF");
    fjc_fault_value_format(FJA_FAULT_DRIVE_HEARTBEAT, -1.0f, b, sizeof b);
    assert_string_equal(b, "no heartbeat");
    fjc_fault_value_format(FJA_FAULT_DRIVE_HEARTBEAT, 4.0f, b, sizeof b);
    assert_string_equal(b, "NMT state 4");
    fjc_fault_value_format(FJA_FAULT_DRIVE_STATE, (float)0x0218, b, sizeof b);
    assert_string_equal(b, "statusword 0x0218");
    fjc_fault_value_format(FJA_FAULT_DRIVE_PDO, (float)0x11, b, sizeof b);
    assert_string_equal(b, "TPDO1 missing");
    fjc_fault_value_format(FJA_FAULT_DRIVE_PDO, (float)0x612, b, sizeof b);
    assert_string_equal(b, "TPDO1 length 6");
    fjc_fault_value_format(FJA_FAULT_DRIVE_PDO, (float)0x21, b, sizeof b);
    assert_string_equal(b, "TPDO2 missing");
    /* not a packing, or another cause: nothing */
    fjc_fault_value_format(FJA_FAULT_DRIVE_EMCY, 1.5f, b, sizeof b);
    assert_string_equal(b, "");
    fjc_fault_value_format(FJA_FAULT_DRIVE_STATE, -3.0f, b, sizeof b);
    assert_string_equal(b, "");
    fjc_fault_value_format(FJA_FAULT_DRIVE_PDO, (float)0x13, b, sizeof b);
    assert_string_equal(b, "");
    fjc_fault_value_format(FJA_FAULT_WATCHDOG, 100.0f, b, sizeof b);
    assert_string_equal(b, "");
    /* a short buffer is cut, terminated */
    char s[8];
    fjc_fault_value_format(FJA_FAULT_DRIVE_EMCY, (float)0x231081, s, sizeof s);
    assert_string_equal(s, "EMCY 0x");
}

static void test_calibration_file_loads_back_bit_for_bit_without_a_warning(void **state)
{
    (void)state;
    uint32_t c[FJA_CAL_HARMONICS];
    uint32_t s[FJA_CAL_HARMONICS];
    for (unsigned k = 0; k < FJA_CAL_HARMONICS; ++k) {
        const float fc = 0.1f * (float)(k + 1u) - 0.37f; /* not round in binary */
        const float fs = -1.0f / (float)(k + 3u);
        memcpy(&c[k], &fc, sizeof fc);
        memcpy(&s[k], &fs, sizeof fs);
    }
    const char *path = "test_fja_can_cli_cal.params";
    assert_int_equal(fjc_cal_write_file(path, c, s, "a calibration"), 0);
    fjc_file_value_t vals[2u * FJA_CAL_HARMONICS + 1u];
    size_t n = 0;
    char err[256] = "";
    FILE *warn = tmpfile();
    assert_non_null(warn);
    assert_int_equal(
        fjc_params_read_file(path, vals, sizeof vals / sizeof vals[0], &n, warn, err, sizeof err),
        0);
    assert_int_equal(n, 2u * FJA_CAL_HARMONICS);
    const fjc_param_t *pc = fjc_param_lookup("joint_cal.cos_counts[0]");
    const fjc_param_t *ps = fjc_param_lookup("joint_cal.sin_counts[0]");
    assert_non_null(pc);
    assert_non_null(ps);
    for (unsigned k = 0; k < FJA_CAL_HARMONICS; ++k) {
        assert_int_equal(vals[k].param->index, pc->index + k);
        assert_int_equal(vals[k].bits, c[k]);
        assert_int_equal(vals[FJA_CAL_HARMONICS + k].param->index, ps->index + k);
        assert_int_equal(vals[FJA_CAL_HARMONICS + k].bits, s[k]);
    }
    assert_int_equal(ftell(warn), 0); /* the names are the table's: no old-name warning */
    fclose(warn);
    remove(path);
    assert_int_equal(fjc_cal_write_file("/nonexistent-dir/x.params", c, s, NULL),
                     FJA_ERR_TOOL_SYSTEM);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_every_record_index_names_the_member_the_firmware_writes),
        cmocka_unit_test(test_drive_fault_values_are_decoded_by_their_packing),
        cmocka_unit_test(test_known_indices_and_read_only_entries),
        cmocka_unit_test(test_params_arguments_build_the_frames_the_node_decodes),
        cmocka_unit_test(test_params_arguments_refused_with_a_reason),
        cmocka_unit_test(test_ident_sends_arm_ident_then_start_ident_addressed),
        cmocka_unit_test(test_calibrate_arguments_and_frames),
        cmocka_unit_test(test_params_file_round_trips_the_record_bit_for_bit),
        cmocka_unit_test(test_params_file_takes_old_names_with_a_warning_and_refuses_bad_lines),
        cmocka_unit_test(test_calibration_file_loads_back_bit_for_bit_without_a_warning),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
