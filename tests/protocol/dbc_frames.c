// SPDX-License-Identifier: Apache-2.0
/*
 * dbc_frames.c - what the C code puts on the wire, for the checkers of
 * tests/protocol:
 *
 *   (no argument)  every frame of the two protocols, encoded by the
 *                  project's own C encoders with known field values
 *                  (check_dbc.py, check_frame_table.py):
 *                      NAME ID DLC HEXDATA field=value ...
 *                  The values are what a DBC decoder must read back.
 *   --values       the enumerated fields' wire values, each taken from the
 *                  bytes an encoder writes for a C enum constant, named by
 *                  the constant without its prefix (check_dbc.py against
 *                  the DBC's VAL_ tables):
 *                      VAL MESSAGE SIGNAL VALUE NAME
 *                      SPAN MESSAGE SIGNAL   (its range is exactly the values')
 *                      CANERR CODE wire|internal NAME   (every fja_can_err_t)
 *   --params       the parameter record (fja_params_table.h) with each
 *                  parameter's default and the interval around it that
 *                  fja_app_check_cfg accepts, the others at their defaults
 *                  (params_doc.py):
 *                      COUNT N
 *                      PARAM INDEX NAME TYPE DEFAULT MIN MAX [ONLY v,v..]
 *                  values as record bits in hex; ONLY when the accepted
 *                  values of an 8-bit field do not form one interval.
 */
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include "fja_can_proto.h"
#include "fja_can_version.h"
#include "fja_drive_link.h"
#include "fja_params.h"
#include "fja_params_table.h"

static void put(const char *name, const fja_hal_can_frame_t *f, const char *fields)
{
    printf(f->extended ? "%s %08X %u " : "%s %03X %u ", name, (unsigned)f->id, (unsigned)f->dlc);
    for (unsigned i = 0; i < f->dlc; ++i) {
        printf("%02X", f->data[i]);
    }
    printf("%s %s\n", f->dlc == 0u ? "-" : "", fields);
}

static int frames(void)
{
    fja_hal_can_frame_t f;
    int bad = 0;
    bad |=
        fja_can_encode_cmd(1, &(fja_cmd_t){.kind = FJA_CMD_SET_MODE, .mode = FJA_MODE_TORQUE}, &f);
    put("SET_MODE", &f, "mode=2");
    bad |=
        fja_can_encode_cmd(1, &(fja_cmd_t){.kind = FJA_CMD_SET_TORQUE, .tau_des_nm = -3.75f}, &f);
    put("SET_TORQUE", &f, "tau_des=-3.75");
    bad |= fja_can_encode_cmd(1,
                              &(fja_cmd_t){.kind = FJA_CMD_SET_IMPEDANCE,
                                           .imp_setpoint_rad = -0.5f,
                                           .imp_stiffness_nm_rad = 120.25f,
                                           .imp_damping_nms = 1.5f,
                                           .imp_tau_offset_nm = -2.5f},
                              &f);
    put("SET_IMPEDANCE", &f, "setpoint=-0.5 stiffness=120.25 damping=1.5 tau_offset=-2.5");
    bad |= fja_can_encode_cmd(1, &(fja_cmd_t){.kind = FJA_CMD_CLEAR_FAULT}, &f);
    put("CLEAR_FAULT", &f, "");
    bad |= fja_can_encode_cmd(
        1, &(fja_cmd_t){.kind = FJA_CMD_SET_STRUCTURE, .structure = FJA_STRUCT_NO_DOB}, &f);
    put("SET_STRUCTURE", &f, "structure=2");
    bad |= fja_can_encode_cmd(1, &(fja_cmd_t){.kind = FJA_CMD_STOP_IDENT}, &f);
    put("STOP_IDENT", &f, "");
    bad |= fja_can_encode_cmd(1,
                              &(fja_cmd_t){.kind = FJA_CMD_START_IDENT,
                                           .ident_kind = FJA_IDENT_PRBS,
                                           .ident_amplitude_a = 1.5f,
                                           .ident_duration_s = 20.0f,
                                           .ident_bias_a = -0.25f,
                                           .ident_prbs_hold_ticks = 30u},
                              &f);
    put("START_IDENT", &f, "kind=0 amplitude=1.5 duration=20 bias=-0.25 hold_or_f1=30");
    bad |= fja_can_encode_cmd(1, &(fja_cmd_t){.kind = FJA_CMD_HEARTBEAT}, &f);
    put("HEARTBEAT", &f, "");
    bad |= fja_can_encode_cmd(1, &(fja_cmd_t){.kind = FJA_CMD_ARM_IDENT}, &f);
    put("ARM_IDENT", &f, "key=165 node=1");
    bad |= fja_can_encode_cmd(
        1,
        &(fja_cmd_t){.kind = FJA_CMD_START_CAL, .cal_speed_rad_s = -0.125f, .cal_revolutions = 3u},
        &f);
    put("START_CAL", &f, "speed=-0.125 revolutions=3");
    bad |=
        fja_can_encode_cmd(1, &(fja_cmd_t){.kind = FJA_CMD_PARAM_READ, .param_index = 0x201u}, &f);
    put("PARAM_READ", &f, "index=513");
    bad |= fja_can_encode_cmd(
        1,
        &(fja_cmd_t){.kind = FJA_CMD_PARAM_WRITE, .param_index = 42u, .param_value = 0xC0DE0007u},
        &f);
    put("PARAM_WRITE", &f, "index=42 value=3235774471");
    bad |= fja_can_encode_cmd(1, &(fja_cmd_t){.kind = FJA_CMD_PARAM_RESTORE}, &f);
    put("PARAM_CMD", &f, "op=2");
    bad |= fja_can_encode_get_version(1, &f);
    put("GET_VERSION", &f, "");
    bad |= fja_can_encode_error(1,
                                &(fja_can_error_info_t){.reason = FJA_CAN_REASON_REJECTED,
                                                        .function = FJA_CAN_FN_SET_MODE,
                                                        .app_err = -5,
                                                        .reject_count = 17},
                                &f);
    put("ERROR", &f, "reason=9 function=1 app_err=-5 reject_count=17");
    bad |= fja_can_encode_status(1,
                                 &(fja_can_status_t){.mode = FJA_MODE_IMPEDANCE,
                                                     .status = 0x21,
                                                     .fault = 0x0C,
                                                     .counter = 200,
                                                     .tau_a_nm = -12.34f,
                                                     .tau_des_nm = 5.67f},
                                 &f);
    put("STATUS", &f, "mode=3 status=33 fault=12 counter=200 tau_a=-12.34 tau_des=5.67");
    bad |= fja_can_encode_ident_log(
        1, &(fja_can_ident_log_t){.motor_count = -123456, .joint_count = -321, .current_a = 2.345f},
        &f);
    put("IDENT_LOG", &f, "motor_count=-123456 joint_count=-321 current=2.345");
    bad |= fja_can_encode_state(1,
                                &(fja_can_state_t){.angle_rad = -1.2345f,
                                                   .velocity_rad_s = 12.345f,
                                                   .tau_a_nm = -45.67f,
                                                   .current_a = -3.21f,
                                                   .counter = 9},
                                &f);
    put("STATE", &f, "angle=-1.2345 velocity=12.345 tau_a=-45.67 current=-3.21 counter=9");
    bad |= fja_can_encode_fault(
        1, &(fja_can_fault_t){.code = FJA_FAULT_JOINT_JUMP, .tick = 0x00ABCDEFu, .value = -41.5f},
        &f);
    put("FAULT", &f, "code=7 tick=11259375 value=-41.5");
    bad |= fja_can_encode_param_value(
        1,
        &(fja_can_param_value_t){
            .index = 0x106u, .op = FJA_CAN_PARAM_OP_READ, .result = -8, .value = 0x87654321u},
        &f);
    put("PARAM_VALUE", &f, "index=262 op=1 result=-8 value=2271560481");
    bad |=
        fja_can_encode_version(1, &(fja_can_version_t){0, 1, 0, fja_dl_version_reported(true)}, &f);
    put("VERSION", &f, "major=0 minor=1 patch=0 link_version=2");
    bad |= fja_dl_encode_enc(1,
                             &(fja_dl_enc_t){.motor_raw = 4000000000u,
                                             .joint_raw = 16383u,
                                             .seq = 77u,
                                             .motor_valid = true,
                                             .joint_valid = false,
                                             .watchdog_fault = true,
                                             .applied = true,
                                             .age_ticks = 2u},
                             &f);
    put("DRIVE_ENC", &f,
        "motor_raw=4000000000 joint_raw=16383 seq=77 motor_valid=1 joint_valid=0 watchdog=1 "
        "applied=3");
    bad |=
        fja_dl_encode_cur(1, &(fja_dl_cur_t){.current_a = -7.125f, .seq = 99u, .enable = true}, &f);
    put("DRIVE_CUR", &f, "current=-7.125 seq=99 enable=1");
    bad |= fja_dl_encode_start(
        1,
        &(fja_dl_start_t){
            .watchdog_ticks = 3u, .delay_ticks = 1u, .lockstep = true, .tick_us = 40000u},
        &f);
    put("DRIVE_START", &f, "version=2 watchdog_ticks=3 delay_ticks=1 lockstep=1 tick_us=40000");
    return bad != 0 ? 1 : 0;
}

/* ---- --values ---------------------------------------------------------------- */

typedef struct {
    long value;
    const char *name;
} named_t;

/* A C constant and its name without the prefix. */
#define NAMED(c, prefix)                    \
    {                                       \
        (long)(c), #c + sizeof(prefix) - 1u \
    }
#define COUNT(a) (sizeof(a) / sizeof((a)[0]))

static const named_t k_modes[] = {
    NAMED(FJA_MODE_DISABLED, "FJA_MODE_"),
    NAMED(FJA_MODE_ZERO_TORQUE, "FJA_MODE_"),
    NAMED(FJA_MODE_TORQUE, "FJA_MODE_"),
    NAMED(FJA_MODE_IMPEDANCE, "FJA_MODE_"),
};
_Static_assert(COUNT(k_modes) == FJA_MODE_COUNT_, "a mode is missing here");

static const named_t k_structs[] = {
    NAMED(FJA_STRUCT_FULL, "FJA_STRUCT_"),
    NAMED(FJA_STRUCT_PD_ONLY, "FJA_STRUCT_"),
    NAMED(FJA_STRUCT_NO_DOB, "FJA_STRUCT_"),
};
_Static_assert(COUNT(k_structs) == FJA_STRUCT_COUNT_, "a structure is missing here");

static const named_t k_kinds[] = {
    NAMED(FJA_IDENT_PRBS, "FJA_IDENT_"),
    NAMED(FJA_IDENT_CHIRP, "FJA_IDENT_"),
};
_Static_assert(COUNT(k_kinds) == FJA_IDENT_KIND_COUNT_, "an excitation is missing here");

/* FAULT frames carry every cause of fja_fault.h's table. */
#define FAULT_ROW(name, code, bit, str, value) {FJA_FAULT_##name, #name},
static const named_t k_faults[] = {FJA_FAULT_LIST(FAULT_ROW)};
#undef FAULT_ROW
_Static_assert(COUNT(k_faults) == FJA_FAULT_COUNT_ - 1, "a fault cause is missing here");

/* The ERROR reasons a joint sends: fja_can_proto.h's wire table. */
#define REASON_ROW(name, value, err) {FJA_CAN_REASON_##name, #name},
static const named_t k_reasons[] = {FJA_CAN_REASON_LIST(REASON_ROW)};
#undef REASON_ROW

/* ERROR byte 2 (the application's refusal) and PARAM_VALUE's result: 0 or
 * an fja_err_t of the common layer; a save's result may also be a code of
 * the parameter store. */
static const named_t k_app_errs[] = {
    NAMED(FJA_OK, "FJA_"),
    NAMED(FJA_ERR_NULL, "FJA_ERR_"),
    NAMED(FJA_ERR_RANGE, "FJA_ERR_"),
    NAMED(FJA_ERR_NONFINITE, "FJA_ERR_"),
    NAMED(FJA_ERR_DESIGN, "FJA_ERR_"),
    NAMED(FJA_ERR_STATE, "FJA_ERR_"),
};
static const named_t k_params_errs[] = {
    NAMED(FJA_ERR_PARAMS_FLASH, "FJA_ERR_"),
    NAMED(FJA_ERR_PARAMS_FORMAT, "FJA_ERR_"),
};

static const named_t k_value_ops[] = {
    NAMED(FJA_CAN_PARAM_OP_READ, "FJA_CAN_PARAM_OP_"),
    NAMED(FJA_CAN_PARAM_OP_WRITE, "FJA_CAN_PARAM_OP_"),
    NAMED(FJA_CAN_PARAM_OP_SAVE, "FJA_CAN_PARAM_OP_"),
    NAMED(FJA_CAN_PARAM_OP_RESTORE, "FJA_CAN_PARAM_OP_"),
    NAMED(FJA_CAN_PARAM_OP_REVERT, "FJA_CAN_PARAM_OP_"),
};

static const named_t k_cmd_ops[] = {
    NAMED(FJA_CMD_PARAM_SAVE, "FJA_CMD_PARAM_"),
    NAMED(FJA_CMD_PARAM_RESTORE, "FJA_CMD_PARAM_"),
    NAMED(FJA_CMD_PARAM_REVERT, "FJA_CMD_PARAM_"),
};

static void val(const char *msg, const char *sig, long wire, const char *name)
{
    printf("VAL %s %s %ld %s\n", msg, sig, wire, name);
}

static int values(void)
{
    fja_hal_can_frame_t f;
    int bad = 0;
    for (size_t i = 0; i < COUNT(k_modes); ++i) {
        bad |= fja_can_encode_cmd(
            1, &(fja_cmd_t){.kind = FJA_CMD_SET_MODE, .mode = (fja_mode_t)k_modes[i].value}, &f);
        val("SET_MODE", "mode", f.data[0], k_modes[i].name);
        bad |=
            fja_can_encode_status(1, &(fja_can_status_t){.mode = (fja_mode_t)k_modes[i].value}, &f);
        val("STATUS", "mode", f.data[0], k_modes[i].name);
    }
    printf("SPAN SET_MODE mode\nSPAN STATUS mode\n");
    for (size_t i = 0; i < COUNT(k_structs); ++i) {
        bad |= fja_can_encode_cmd(1,
                                  &(fja_cmd_t){.kind = FJA_CMD_SET_STRUCTURE,
                                               .structure = (fja_structure_t)k_structs[i].value},
                                  &f);
        val("SET_STRUCTURE", "structure", f.data[0], k_structs[i].name);
    }
    printf("SPAN SET_STRUCTURE structure\n");
    for (size_t i = 0; i < COUNT(k_kinds); ++i) {
        bad |= fja_can_encode_cmd(1,
                                  &(fja_cmd_t){.kind = FJA_CMD_START_IDENT,
                                               .ident_kind = (fja_ident_kind_t)k_kinds[i].value,
                                               .ident_amplitude_a = 1.0f,
                                               .ident_duration_s = 1.0f,
                                               .ident_prbs_order = FJA_APP_IDENT_PRBS_ORDER,
                                               .ident_prbs_seed = FJA_APP_IDENT_PRBS_SEED,
                                               .ident_chirp_f0_hz = FJA_APP_IDENT_CHIRP_F0_HZ},
                                  &f);
        val("START_IDENT", "kind", f.data[0], k_kinds[i].name);
    }
    printf("SPAN START_IDENT kind\n");
    for (size_t i = 0; i < COUNT(k_cmd_ops); ++i) {
        bad |= fja_can_encode_cmd(1, &(fja_cmd_t){.kind = (fja_cmd_kind_t)k_cmd_ops[i].value}, &f);
        val("PARAM_CMD", "op", f.data[0], k_cmd_ops[i].name);
    }
    printf("SPAN PARAM_CMD op\n");
    for (size_t i = 0; i < COUNT(k_value_ops); ++i) {
        bad |= fja_can_encode_param_value(
            1, &(fja_can_param_value_t){.op = (uint8_t)k_value_ops[i].value}, &f);
        val("PARAM_VALUE", "op", f.data[2], k_value_ops[i].name);
    }
    printf("SPAN PARAM_VALUE op\n");
    for (size_t i = 0; i < COUNT(k_faults); ++i) {
        bad |= fja_can_encode_fault(1, &(fja_can_fault_t){.code = (uint8_t)k_faults[i].value}, &f);
        val("FAULT", "code", f.data[0], k_faults[i].name);
    }
    printf("SPAN FAULT code\n");
    for (size_t i = 0; i < COUNT(k_reasons); ++i) {
        bad |= fja_can_encode_error(
            1, &(fja_can_error_info_t){.reason = (int8_t)k_reasons[i].value}, &f);
        val("ERROR", "reason", f.data[0], k_reasons[i].name);
    }
    printf("SPAN ERROR reason\n");
    for (size_t i = 0; i < COUNT(k_app_errs); ++i) {
        bad |= fja_can_encode_error(1,
                                    &(fja_can_error_info_t){.reason = FJA_CAN_REASON_REJECTED,
                                                            .app_err = (int8_t)k_app_errs[i].value},
                                    &f);
        val("ERROR", "app_err", (int8_t)f.data[2], k_app_errs[i].name);
        bad |= fja_can_encode_param_value(
            1, &(fja_can_param_value_t){.result = (int8_t)k_app_errs[i].value}, &f);
        val("PARAM_VALUE", "result", (int8_t)f.data[3], k_app_errs[i].name);
    }
    for (size_t i = 0; i < COUNT(k_params_errs); ++i) {
        bad |= fja_can_encode_param_value(
            1, &(fja_can_param_value_t){.result = (int8_t)k_params_errs[i].value}, &f);
        val("PARAM_VALUE", "result", (int8_t)f.data[3], k_params_errs[i].name);
    }
    return bad != 0 ? 1 : 0;
}

/* ---- --params ---------------------------------------------------------------- */

typedef enum { T_F32, T_U8, T_U16, T_I8, T_I32, T_MOD, T_BOOL } ptype_t;

typedef struct {
    const char *name;
    const char *type;
    ptype_t t;
} param_t;

#define PARAM_ROW(t, m) {#m, #t, T_##t},
static const param_t k_params[] = {FJA_PARAMS_TABLE(PARAM_ROW)};
_Static_assert(COUNT(k_params) == FJA_PARAMS_COUNT, "fja_params_table.h and FJA_PARAMS_COUNT");

/* The record's 4 bytes of a parameter, as an ordered key and back: the
 * accepted values are searched in this order. */
static int64_t key_of(ptype_t t, uint32_t u)
{
    switch (t) {
    case T_F32:
        /* IEEE-754 bits, ordered: negative floats reversed below the positive. */
        return (u & 0x80000000u) != 0u ? -(int64_t)(u & 0x7FFFFFFFu) : (int64_t)u;
    case T_I8:
    case T_I32:
        return (int64_t)(int32_t)u;
    default:
        return (int64_t)u;
    }
}

static uint32_t bits_of(ptype_t t, int64_t k)
{
    if (t == T_F32 && k < 0) {
        return 0x80000000u | (uint32_t)(-k);
    }
    return (uint32_t)k;
}

static void key_span(ptype_t t, int64_t *lo, int64_t *hi)
{
    switch (t) {
    case T_F32: /* finite floats only */
        *lo = -(int64_t)0x7F7FFFFFu;
        *hi = 0x7F7FFFFF;
        return;
    case T_U8:
        *lo = 0;
        *hi = UINT8_MAX;
        return;
    case T_U16:
        *lo = 0;
        *hi = UINT16_MAX;
        return;
    case T_I8:
        *lo = INT8_MIN;
        *hi = INT8_MAX;
        return;
    case T_I32:
        *lo = INT32_MIN;
        *hi = INT32_MAX;
        return;
    case T_MOD: /* the record holds modulus - 1 */
        *lo = 0;
        *hi = UINT32_MAX;
        return;
    case T_BOOL:
    default:
        *lo = 0;
        *hi = 1;
        return;
    }
}

static bool accepted(const fja_app_cfg_t *def, uint16_t index, ptype_t t, int64_t k)
{
    fja_app_cfg_t cfg = *def;
    return fja_params_set(&cfg, index, bits_of(t, k)) == FJA_OK && fja_app_check_cfg(&cfg) == 0;
}

/* The last accepted key from `from` (accepted) towards `to`, by bisection. */
static int64_t edge(const fja_app_cfg_t *def, uint16_t index, ptype_t t, int64_t from, int64_t to)
{
    if (accepted(def, index, t, to)) {
        return to;
    }
    while (from - to > 1 || to - from > 1) {
        const int64_t mid = from + (to - from) / 2;
        if (accepted(def, index, t, mid)) {
            from = mid;
        } else {
            to = mid;
        }
    }
    return from;
}

static int params(void)
{
    fja_app_cfg_t def;
    fja_app_cfg_default(&def);
    if (fja_app_check_cfg(&def) != 0) {
        fprintf(stderr, "dbc_frames: the default configuration fails its own check\n");
        return 1;
    }
    printf("COUNT %u\n", (unsigned)FJA_PARAMS_COUNT);
    for (uint16_t i = 0; i < FJA_PARAMS_COUNT; ++i) {
        const param_t *p = &k_params[i];
        uint32_t u0;
        if (fja_params_get(&def, i, &u0) != FJA_OK) {
            fprintf(stderr, "dbc_frames: parameter %u has no value\n", (unsigned)i);
            return 1;
        }
        int64_t lo, hi;
        key_span(p->t, &lo, &hi);
        const int64_t k0 = key_of(p->t, u0);
        const int64_t kmin = edge(&def, i, p->t, k0, lo);
        const int64_t kmax = edge(&def, i, p->t, k0, hi);
        printf("PARAM %u %s %s %08X %08X %08X", (unsigned)i, p->name, p->type, (unsigned)u0,
               (unsigned)bits_of(p->t, kmin), (unsigned)bits_of(p->t, kmax));
        if (hi - lo <= 255) {
            /* Small fields: every value, to show an accepted set with holes. */
            bool holes = false;
            for (int64_t k = kmin; k <= kmax; ++k) {
                holes |= !accepted(&def, i, p->t, k);
            }
            if (holes) {
                printf(" ONLY");
                const char *sep = " ";
                for (int64_t k = kmin; k <= kmax; ++k) {
                    if (accepted(&def, i, p->t, k)) {
                        printf("%s%08X", sep, (unsigned)bits_of(p->t, k));
                        sep = ",";
                    }
                }
            }
        }
        printf("\n");
    }
    return 0;
}

int main(int argc, char **argv)
{
    if (argc == 1) {
        return frames();
    }
    if (argc == 2 && strcmp(argv[1], "--values") == 0) {
        return values();
    }
    if (argc == 2 && strcmp(argv[1], "--params") == 0) {
        return params();
    }
    fprintf(stderr, "usage: dbc_frames [--values | --params]\n");
    return 2;
}
