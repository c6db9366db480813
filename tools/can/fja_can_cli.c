// SPDX-License-Identifier: Apache-2.0
/*
 * fja_can_cli.c - fja_can's parameter table, value text and argument
 * parsing (fja_can_cli.h).  The table is fja_params_table.h's, the one the
 * firmware's record is built from, with names; tests/unit/test_fja_can_cli.c
 * checks every entry against the firmware's own fja_params_set (which member
 * each index writes).
 */
#include "fja_can_cli.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "can_util.h"
#include "fja_can_proto.h"
#include "fja_params.h"

#include "fja_params_table.h"
#include "fja_math.h"

#define MEMBER_SIZE(m) ((uint8_t)sizeof(((fja_app_cfg_t *)0)->m))
/* fja_params_table.h's types as fja_can reads them. */
#define FJC_TYPE_F32  FJC_T_F32
#define FJC_TYPE_U8   FJC_T_UINT
#define FJC_TYPE_U16  FJC_T_UINT
#define FJC_TYPE_I8   FJC_T_INT
#define FJC_TYPE_I32  FJC_T_INT
#define FJC_TYPE_MOD  FJC_T_MOD
#define FJC_TYPE_BOOL FJC_T_BOOL
#define ROW(t, m)     {0u, #m, FJC_TYPE_##t, (uint16_t)offsetof(fja_app_cfg_t, m), MEMBER_SIZE(m)},
#define RO(i, n)                   \
    {                              \
        (i), (n), FJC_T_RO, 0u, 0u \
    }
#define FC(code, n) RO(FJA_PARAMS_INDEX_FAULT_COUNT + (code), "fault_count." n)

/* Indices 0.. of the record are the position in this table; the read-only
 * entries carry their own. */
static const fjc_param_t table[] = {
    FJA_PARAMS_TABLE(ROW)
#define FAULT_ROW(name, code, bit, str, value) FC(FJA_FAULT_##name, str),
        FJA_FAULT_LIST(FAULT_ROW)
#undef FAULT_ROW
            RO(FJA_PARAMS_INDEX_BOOT, "boot"),
    RO(FJA_PARAMS_INDEX_WARNINGS, "warnings"),
    RO(FJA_PARAMS_INDEX_CAL_STATE, "cal_state"),
    RO(FJA_PARAMS_INDEX_RX_DROPPED, "rx_dropped"),
    RO(FJA_PARAMS_INDEX_FAULT_LOST, "fault_lost"),
    RO(FJA_PARAMS_INDEX_CLIP_TORQUE, "clip_torque"),
    RO(FJA_PARAMS_INDEX_CLIP_TAU, "clip_tau_des"),
    RO(FJA_PARAMS_INDEX_CLIP_IMP, "clip_imp"),
    RO(FJA_PARAMS_INDEX_MOTOR_REPEATS, "peak_motor_repeats"),
    RO(FJA_PARAMS_INDEX_JOINT_REPEATS, "peak_joint_repeats"),
};

#define TABLE_LEN (sizeof table / sizeof table[0])
/* One per cause of the table, counted from it (the codes need not be contiguous). */
#define CAUSE_ONE(name, code, bit, str, value) +1u
#define N_CAUSES                               (0u FJA_FAULT_LIST(CAUSE_ONE))
_Static_assert(TABLE_LEN == FJA_PARAMS_COUNT + N_CAUSES + 10u,
               "the record's parameters, a counter per cause and 10 read-only");

/* The record's entries get their index from their position. */
static fjc_param_t indexed[TABLE_LEN];
static bool indexed_done;

const fjc_param_t *fjc_params(size_t *count)
{
    if (!indexed_done) {
        for (size_t i = 0; i < TABLE_LEN; ++i) {
            indexed[i] = table[i];
            if (i < FJA_PARAMS_COUNT) {
                indexed[i].index = (uint16_t)i;
            }
        }
        indexed_done = true;
    }
    if (count != NULL) {
        *count = TABLE_LEN;
    }
    return indexed;
}

const fjc_param_t *fjc_param_by_index(uint32_t index)
{
    size_t n = 0;
    const fjc_param_t *t = fjc_params(&n);
    for (size_t i = 0; i < n; ++i) {
        if (t[i].index == index) {
            return &t[i];
        }
    }
    return NULL;
}

const fjc_param_t *fjc_param_lookup(const char *text)
{
    if (text == NULL) {
        return NULL;
    }
    uint32_t index = 0;
    if (cu_parse_u32(text, 0u, 0xFFFFu, &index)) {
        return fjc_param_by_index(index);
    }
    size_t n = 0;
    const fjc_param_t *t = fjc_params(&n);
    for (size_t i = 0; i < n; ++i) {
        if (strcmp(t[i].name, text) == 0) {
            return &t[i];
        }
    }
    return NULL;
}

void fjc_param_format(const fjc_param_t *p, uint32_t bits, char *buf, size_t len)
{
    if (p == NULL) {
        snprintf(buf, len, "0x%08X", (unsigned)bits);
        return;
    }
    switch (p->type) {
    case FJC_T_F32: {
        float f;
        memcpy(&f, &bits, sizeof f);
        snprintf(buf, len, "%.9g", (double)f);
        break;
    }
    case FJC_T_INT:
        snprintf(buf, len, "%ld", (long)(int32_t)bits);
        break;
    case FJC_T_MOD:
        snprintf(buf, len, "%llu", (unsigned long long)bits + 1ull);
        break;
    default:
        snprintf(buf, len, "%lu", (unsigned long)bits);
        break;
    }
}

/* An integer in [lo, hi] (decimal, or for non-negative values also 0x...). */
static bool parse_int(const char *text, double lo, double hi, double *out)
{
    uint32_t u = 0;
    if (lo >= 0.0 && hi <= 4294967295.0 && cu_parse_u32(text, (uint32_t)lo, (uint32_t)hi, &u)) {
        *out = u;
        return true;
    }
    double v = 0.0;
    if (!cu_parse_f64(text, lo, hi, &v) || floor(v) != v) {
        return false;
    }
    *out = v;
    return true;
}

bool fjc_param_parse(const fjc_param_t *p, const char *text, uint32_t *bits)
{
    if (p == NULL || text == NULL || bits == NULL) {
        return false;
    }
    double v = 0.0;
    switch (p->type) {
    case FJC_T_F32: {
        if (!cu_parse_f64(text, -3.4028234663852886e38, 3.4028234663852886e38, &v)) {
            return false;
        }
        const float f = (float)v;
        memcpy(bits, &f, sizeof f);
        return true;
    }
    case FJC_T_UINT: {
        const double hi = p->size == 1u ? 255.0 : p->size == 2u ? 65535.0 : 4294967295.0;
        if (!parse_int(text, 0.0, hi, &v)) {
            return false;
        }
        *bits = (uint32_t)v;
        return true;
    }
    case FJC_T_INT: {
        const double lim = p->size == 1u ? 128.0 : 2147483648.0;
        if (!parse_int(text, -lim, lim - 1.0, &v)) {
            return false;
        }
        *bits = (uint32_t)(int32_t)v;
        return true;
    }
    case FJC_T_MOD:
        if (!parse_int(text, 2.0, 4294967296.0, &v)) {
            return false;
        }
        *bits = (uint32_t)(v - 1.0);
        return true;
    case FJC_T_BOOL:
        if (!parse_int(text, 0.0, 1.0, &v)) {
            return false;
        }
        *bits = (uint32_t)v;
        return true;
    default: /* read only */
        return false;
    }
}

bool fjc_params_args(int argc, char **argv, fjc_params_req_t *req, char *err, size_t errlen)
{
    static const char *const ops[] = {"get", "set", "save", "dump", "restore", "load"};
    static const int nargs[] = {3, 4, 2, 2, 2, 3};
    *req = (fjc_params_req_t){0};
    uint32_t node = 0;
    if (argc < 2 || !cu_parse_u32(argv[0], 1u, 63u, &node)) {
        snprintf(err, errlen, "params NODE get|set|save|dump|restore|load (NODE 1..63)");
        return false;
    }
    int op = -1;
    for (int k = 0; k < 6; ++k) {
        op = strcmp(argv[1], ops[k]) == 0 ? k : op;
    }
    if (op < 0 || (argc != nargs[op] && !(op == FJC_PARAMS_DUMP && argc == 3))) {
        snprintf(err, errlen,
                 "params NODE get INDEX | set INDEX VALUE | save | dump [FILE] | restore | "
                 "load FILE");
        return false;
    }
    req->node = (uint8_t)node;
    req->op = (fjc_params_op_t)op;
    switch (req->op) {
    case FJC_PARAMS_GET:
    case FJC_PARAMS_SET:
        req->param = fjc_param_lookup(argv[2]);
        if (req->param == NULL) {
            snprintf(err, errlen, "params: '%s' is not a parameter index or name (see dump)",
                     argv[2]);
            return false;
        }
        req->cmd.param_index = req->param->index;
        if (req->op == FJC_PARAMS_GET) {
            req->cmd.kind = FJA_CMD_PARAM_READ;
            return true;
        }
        req->cmd.kind = FJA_CMD_PARAM_WRITE;
        if (req->param->type == FJC_T_RO) {
            snprintf(err, errlen, "params: %s is read only", req->param->name);
            return false;
        }
        if (!fjc_param_parse(req->param, argv[3], &req->cmd.param_value)) {
            snprintf(err, errlen, "params: '%s' is not a value of %s (%s)", argv[3],
                     req->param->name,
                     req->param->type == FJC_T_F32    ? "a finite number"
                     : req->param->type == FJC_T_BOOL ? "0 or 1"
                     : req->param->type == FJC_T_MOD  ? "an integer 2..4294967296"
                                                      : "an integer the field can hold");
            return false;
        }
        return true;
    case FJC_PARAMS_SAVE:
        req->cmd.kind = FJA_CMD_PARAM_SAVE;
        return true;
    case FJC_PARAMS_RESTORE:
        req->cmd.kind = FJA_CMD_PARAM_RESTORE;
        return true;
    case FJC_PARAMS_LOAD:
        req->path = argv[2];
        req->cmd.kind = FJA_CMD_PARAM_WRITE;
        return true;
    default: /* dump */
        req->path = argc == 3 ? argv[2] : NULL;
        req->cmd.kind = FJA_CMD_PARAM_READ;
        return true;
    }
}

/* The older file name of a CAN name (see fja_can_cli.h), in buf. */
static void old_name_of(const char *can_name, char *buf, size_t len)
{
    static const char design[] = "ctrl.design.";
    static const char ctrl[] = "ctrl.";
    const char *rest = can_name;
    size_t o = 0;
    if (strncmp(can_name, design, sizeof design - 1u) == 0) {
        rest = can_name + sizeof design - 1u;
        o = (size_t)snprintf(buf, len, "ctrl_");
    } else if (strncmp(can_name, ctrl, sizeof ctrl - 1u) == 0) {
        rest = can_name + sizeof ctrl - 1u;
        o = (size_t)snprintf(buf, len, "ctrl_");
    }
    for (; *rest != '\0' && o + 1u < len; ++rest) {
        buf[o++] = *rest == '.' ? '_' : *rest;
    }
    buf[o < len ? o : len - 1u] = '\0';
}

const fjc_param_t *fjc_param_of_file_name(const char *name, bool *old)
{
    if (name == NULL) {
        return NULL;
    }
    size_t n = 0;
    const fjc_param_t *t = fjc_params(&n);
    for (size_t i = 0; i < n; ++i) {
        if (t[i].type != FJC_T_RO && strcmp(t[i].name, name) == 0) {
            if (old != NULL) {
                *old = false;
            }
            return &t[i];
        }
    }
    for (size_t i = 0; i < n; ++i) {
        char buf[64];
        old_name_of(t[i].name, buf, sizeof buf);
        if (t[i].type != FJC_T_RO && strcmp(buf, name) == 0 && strcmp(buf, t[i].name) != 0) {
            if (old != NULL) {
                *old = true;
            }
            return &t[i];
        }
    }
    return NULL;
}

static char *trim(char *s)
{
    while (*s == ' ' || *s == '\t') {
        ++s;
    }
    size_t k = strlen(s);
    while (k > 0u &&
           (s[k - 1u] == ' ' || s[k - 1u] == '\t' || s[k - 1u] == '\r' || s[k - 1u] == '\n')) {
        s[--k] = '\0';
    }
    return s;
}

int fjc_params_read_file(const char *path, fjc_file_value_t *out, size_t cap, size_t *n, FILE *warn,
                         char *err, size_t errlen)
{
    FILE *f = path != NULL ? fopen(path, "r") : NULL;
    if (f == NULL) {
        snprintf(err, errlen, "%s: cannot be read", path != NULL ? path : "(null)");
        return FJA_ERR_TOOL_SYSTEM;
    }
    size_t count = 0;
    unsigned line_no = 0;
    char line[256];
    int rc = FJA_OK;
    while (rc == 0 && fgets(line, sizeof line, f) != NULL) {
        ++line_no;
        char *hash = strchr(line, '#');
        if (hash != NULL) {
            *hash = '\0';
        }
        char *text = trim(line);
        if (*text == '\0' || strstr(text, "(refused)") != NULL) {
            continue;
        }
        char *name = NULL;
        char *value = NULL;
        const fjc_param_t *p = NULL;
        bool old = false;
        char *eq = strchr(text, '=');
        if (eq != NULL) {
            *eq = '\0';
            name = trim(text);
            value = trim(eq + 1);
            p = fjc_param_of_file_name(name, &old);
            if (p == NULL) {
                snprintf(err, errlen, "%s:%u: '%s' is not a parameter", path, line_no, name);
                rc = FJA_ERR_TOOL_SYNTAX;
                break;
            }
        } else { /* INDEX NAME VALUE, as dump prints it */
            char *idx = strtok(text, " \t");
            name = strtok(NULL, " \t");
            value = strtok(NULL, " \t");
            uint32_t index = 0;
            if (idx == NULL || name == NULL || value == NULL || strtok(NULL, " \t") != NULL ||
                !cu_parse_u32(idx, 0u, 0xFFFFu, &index)) {
                snprintf(err, errlen, "%s:%u: not 'name = value' nor 'INDEX NAME VALUE'", path,
                         line_no);
                rc = FJA_ERR_TOOL_SYNTAX;
                break;
            }
            const fjc_param_t *q = fjc_param_lookup(name);
            if (q == NULL || q->index != index) {
                snprintf(err, errlen, "%s:%u: %s %s: not a parameter of that index", path, line_no,
                         idx, name);
                rc = FJA_ERR_TOOL_SYNTAX;
                break;
            }
            if (q->type == FJC_T_RO) {
                continue; /* a counter a dump lists: nothing to load */
            }
            p = q;
        }
        uint32_t bits = 0;
        if (!fjc_param_parse(p, value, &bits)) {
            snprintf(err, errlen, "%s:%u: '%s' is not a value of %s", path, line_no, value,
                     p->name);
            rc = FJA_ERR_TOOL_SYNTAX;
            break;
        }
        for (size_t k = 0; k < count; ++k) {
            if (out[k].param == p) {
                snprintf(err, errlen, "%s:%u: %s is given twice", path, line_no, p->name);
                rc = FJA_ERR_TOOL_SYNTAX;
            }
        }
        if (rc == 0 && count >= cap) {
            snprintf(err, errlen, "%s:%u: more than %zu parameters", path, line_no, cap);
            rc = FJA_ERR_TOOL_SYNTAX;
        }
        if (rc != 0) {
            break;
        }
        if (old && warn != NULL) {
            fprintf(warn, "%s:%u: warning: %s is the old name of %s: loaded as %s\n", path, line_no,
                    name, p->name, p->name);
        }
        out[count].param = p;
        out[count].bits = bits;
        ++count;
    }
    if (rc == 0 && ferror(f)) {
        snprintf(err, errlen, "%s: read error", path);
        rc = FJA_ERR_TOOL_SYSTEM;
    }
    fclose(f);
    if (rc == 0 && n != NULL) {
        *n = count;
    }
    return rc;
}

int fjc_params_write_file(const char *path, const uint32_t *bits, const char *header)
{
    FILE *f = path != NULL && bits != NULL ? fopen(path, "w") : NULL;
    if (f == NULL) {
        return FJA_ERR_TOOL_SYSTEM;
    }
    if (header != NULL) {
        fprintf(f, "# %s\n", header);
    }
    for (uint32_t i = 0; i < FJA_PARAMS_COUNT; ++i) {
        const fjc_param_t *p = fjc_param_by_index(i);
        char buf[48];
        fjc_param_format(p, bits[i], buf, sizeof buf);
        fprintf(f, "%s = %s\n", p->name, buf);
    }
    const bool bad = ferror(f) != 0;
    return (fclose(f) != 0 || bad) ? FJA_ERR_TOOL_SYSTEM : FJA_OK;
}

int fjc_cal_write_file(const char *path, const uint32_t cos_bits[FJA_CAL_HARMONICS],
                       const uint32_t sin_bits[FJA_CAL_HARMONICS], const char *header)
{
    const fjc_param_t *pc = fjc_param_lookup("joint_cal.cos_counts[0]");
    const fjc_param_t *ps = fjc_param_lookup("joint_cal.sin_counts[0]");
    FILE *f = path != NULL && cos_bits != NULL && sin_bits != NULL && pc != NULL && ps != NULL
                  ? fopen(path, "w")
                  : NULL;
    if (f == NULL) {
        return FJA_ERR_TOOL_SYSTEM;
    }
    if (header != NULL) {
        fprintf(f, "# %s\n", header);
    }
    for (uint32_t w = 0; w < 2u; ++w) {
        for (uint16_t k = 0; k < FJA_CAL_HARMONICS; ++k) {
            const fjc_param_t *p = fjc_param_by_index((uint32_t)(w == 0u ? pc : ps)->index + k);
            char buf[48];
            fjc_param_format(p, (w == 0u ? cos_bits : sin_bits)[k], buf, sizeof buf);
            fprintf(f, "%s = %s\n", p->name, buf);
        }
    }
    const bool bad = ferror(f) != 0;
    return (fclose(f) != 0 || bad) ? FJA_ERR_TOOL_SYSTEM : FJA_OK;
}

int fjc_ident_frames(uint8_t node, const fja_cmd_t *start, fja_hal_can_frame_t frames[2])
{
    if (start == NULL || frames == NULL ||
        (start->kind != FJA_CMD_START_IDENT && start->kind != FJA_CMD_START_CAL)) {
        return FJA_ERR_NULL;
    }
    if (node == FJA_CAN_NODE_BROADCAST) {
        return FJA_ERR_CAN_NODE; /* identification is never broadcast */
    }
    fja_hal_can_frame_t f[2];
    int rc = fja_can_encode_cmd(node, &(fja_cmd_t){.kind = FJA_CMD_ARM_IDENT}, &f[0]);
    if (rc == FJA_OK) {
        rc = fja_can_encode_cmd(node, start, &f[1]);
    }
    if (rc == FJA_OK) {
        frames[0] = f[0];
        frames[1] = f[1];
    }
    return rc;
}

bool fjc_cal_args(int argc, char **argv, uint8_t *node, fja_cmd_t *start, char *err, size_t errlen)
{
    uint32_t n = 0u;
    double speed = 0.0;
    uint32_t revs = 0u;
    if (argc < 1 || argc > 3 || !cu_parse_u32(argv[0], 1u, 63u, &n)) {
        (void)snprintf(err, errlen, "calibrate NODE [SPEED_RAD_S [REVOLUTIONS]]: NODE 1..63");
        return false;
    }
    if (argc >= 2 && (!cu_parse_f64(argv[1], -(double)FJA_APP_CAL_SPEED_MAX_RAD_S,
                                    (double)FJA_APP_CAL_SPEED_MAX_RAD_S, &speed) ||
                      (speed != 0.0 && fabs(speed) < (double)FJA_APP_CAL_SPEED_MIN_RAD_S))) {
        (void)snprintf(err, errlen, "calibrate: speed '%s' is not 0 (default) or %g..%g rad/s",
                       argv[1], (double)FJA_APP_CAL_SPEED_MIN_RAD_S,
                       (double)FJA_APP_CAL_SPEED_MAX_RAD_S);
        return false;
    }
    if (argc == 3 && !cu_parse_u32(argv[2], 0u, FJA_APP_CAL_REVOLUTIONS_MAX, &revs)) {
        (void)snprintf(err, errlen, "calibrate: revolutions '%s' is not 0 (default) .. %u", argv[2],
                       (unsigned)FJA_APP_CAL_REVOLUTIONS_MAX);
        return false;
    }
    *node = (uint8_t)n;
    *start = (fja_cmd_t){.kind = FJA_CMD_START_CAL,
                         .cal_speed_rad_s = (float)speed,
                         .cal_revolutions = (uint8_t)revs};
    return true;
}

double fjc_cal_duration_s(const fja_cmd_t *start)
{
    const double v = start->cal_speed_rad_s != 0.0f ? fabs((double)start->cal_speed_rad_s)
                                                    : (double)FJA_APP_CAL_SPEED_RAD_S;
    const double revs = start->cal_revolutions != 0u ? (double)start->cal_revolutions
                                                     : (double)FJA_APP_CAL_REVOLUTIONS;
    return 2.0 * (double)FJA_APP_CAL_HOLD_S +
           (2.0 * (double)FJA_APP_CAL_LEAD_RAD + revs * FJA_TWO_PI) / v;
}

void fjc_fault_value_format(int cause, float value, char *buf, size_t len)
{
    if (buf == NULL || len == 0u) {
        return;
    }
    buf[0] = '\0';
    if (cause == FJA_FAULT_DRIVE_HEARTBEAT && value == -1.0f) {
        (void)snprintf(buf, len, "no heartbeat");
        return;
    }
    /* the others pack unsigned integers below 2^24 */
    if (!(value >= 0.0f && value < 16777216.0f) || value != (float)(uint32_t)value) {
        return;
    }
    const uint32_t v = (uint32_t)value;
    switch (cause) {
    case FJA_FAULT_DRIVE_EMCY:
        (void)snprintf(buf, len, "EMCY 0x%04X, error register 0x%02X", (unsigned)(v >> 8),
                       (unsigned)(v & 0xFFu));
        break;
    case FJA_FAULT_DRIVE_HEARTBEAT:
        (void)snprintf(buf, len, "NMT state %u", (unsigned)v);
        break;
    case FJA_FAULT_DRIVE_STATE:
        if (v <= 0xFFFFu) {
            (void)snprintf(buf, len, "statusword 0x%04X", (unsigned)v);
        }
        break;
    case FJA_FAULT_DRIVE_PDO:
        if ((v & 0xFu) == FJA_FAULT_PDO_MISSING && (v >> 8) == 0u) {
            (void)snprintf(buf, len, "TPDO%u missing", (unsigned)((v >> 4) & 0xFu));
        } else if ((v & 0xFu) == FJA_FAULT_PDO_LENGTH && v <= 0xFFFu) {
            (void)snprintf(buf, len, "TPDO%u length %u", (unsigned)((v >> 4) & 0xFu),
                           (unsigned)(v >> 8));
        }
        break;
    default:
        break;
    }
}

const char *fjc_cal_state_name(uint32_t state)
{
    static const char *const names[] = {"idle",
                                        "running",
                                        "done",
                                        "refused: the revolution was not covered",
                                        "refused: too much deflection (something attached or held)",
                                        "refused: not a periodic error of harmonics 1..8",
                                        "stopped",
                                        "aborted by a fault"};
    return state < sizeof names / sizeof names[0] ? names[state] : "?";
}
