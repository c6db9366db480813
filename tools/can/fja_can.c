// SPDX-License-Identifier: Apache-2.0
/*
 * fja_can.c - the host tool: command and watch joints over SocketCAN with
 * the project's own frame encoders and decoders (fja_can_proto.h,
 * fja_can_version.h).
 *
 *   fja_can [--iface IF] [--timeout-ms T] COMMAND ...
 *     scan                         which node ids answer, with their version
 *     status NODE [--watch] [--count N]   decoded STATUS frames
 *     mode NODE disabled|zero|torque|impedance
 *     torque NODE TAU_NM
 *     impedance NODE SETPOINT_RAD STIFFNESS_NM_RAD DAMPING_NMS [OFFSET_NM]
 *     clear NODE                   CLEAR_FAULT
 *     stop                         SET_MODE DISABLED to every node (broadcast)
 *     heartbeat NODE [--period-ms P] [--duration-s S]
 *                                  HEARTBEAT every P ms (default 20) until S s pass
 *                                  (default: until SIGINT/SIGTERM): keeps the node's
 *                                  mode alive under its command watchdog (100 ms by
 *                                  default); run it beside the other commands
 *     capture --duration-s S --out FILE.csv [NODE]
 *                                  STATUS, STATE, IDENT_LOG and FAULT to CSV, with the
 *                                  count of frames lost; each FAULT is printed too
 *     arm NODE                     ARM_IDENT (grounded joint; START_IDENT must follow
 *                                  within the node's arming window, 2 s by default)
 *     ident NODE --out PARAMS [--duration-s S] [--amplitude-a A] [--kind prbs|chirp]
 *                                  identification: ARM_IDENT, START_IDENT, its log
 *                                  captured, fja_ident_fit run on it, the parameter
 *                                  file written
 *     calibrate NODE [SPEED_RAD_S [REVOLUTIONS]] [--out FILE]
 *                                  joint-encoder calibration of a bench joint with
 *                                  NOTHING attached: ARM_IDENT, START_CAL, HEARTBEATs
 *                                  while it runs (about 4 min at the defaults), then
 *                                  the outcome and the fitted coefficients; they are
 *                                  staged: `params NODE save` stores them; --out
 *                                  writes them as a parameter file (joint_cal.*)
 *     params NODE get INDEX | set INDEX VALUE | save | dump [FILE] | restore | load FILE
 *                                  the node's staged parameters (fja_params.h): INDEX
 *                                  is a number or a name (as dump prints them); save
 *                                  stores them in flash, restore stages the defaults;
 *                                  dump FILE writes the record's as `name = value`
 *                                  lines, load FILE stages a file's (checked whole
 *                                  first; older file names load with a warning)
 *
 * A node's command watchdog latches a fault when no command comes for its
 * timeout (fja_node: 100 ticks by default): a mode or setpoint set here is
 * held only while `heartbeat` runs (ident sends its own heartbeats).
 * A command (mode, torque, impedance, clear) is sent once and confirmed by
 * the node's next STATUS frame; an ERROR frame from that node in the
 * meantime is reported.  A params command waits for its PARAM_VALUE answer
 * instead (a save's answer comes when the flash write is done: give it
 * --timeout-ms).  Exit codes (can_util.h): 0 done, 1 failure, 2
 * usage, 3 no such interface, 4 interface down, 5 node silent (timeout), 6
 * bus-off or error-passive, 7 the node answered with an ERROR frame.
 */
#define _POSIX_C_SOURCE 200809L

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "can_util.h"
#include "fja_can_cli.h"
#include "fja_can_proto.h"
#include "fja_can_version.h"
#include "fja_params.h"
#include "fja_math.h"

static const char *k_prog = "fja_can";

typedef struct {
    fja_hal_sc_t sc;
    fja_hal_can_t port;
    int timeout_ms;
} tool_t;

static void usage(FILE *out)
{
    fputs("usage: fja_can [--iface IF] [--timeout-ms T] COMMAND ...\n"
          "  scan | status NODE [--watch] [--count N] | mode NODE disabled|zero|torque|impedance\n"
          "  torque NODE TAU_NM | impedance NODE SETPOINT_RAD STIFFNESS DAMPING [OFFSET_NM]\n"
          "  clear NODE | stop | capture --duration-s S --out FILE.csv [NODE]\n"
          "  heartbeat NODE [--period-ms P] [--duration-s S]   (holds a mode: run beside)\n"
          "  arm NODE | ident NODE --out PARAMS [--duration-s S] [--amplitude-a A]\n"
          "    [--kind prbs|chirp]   (ident sends ARM_IDENT, then START_IDENT)\n"
          "  calibrate NODE [SPEED_RAD_S [REVOLUTIONS]] [--out FILE]   (joint-encoder\n"
          "    calibration: bench joint, nothing attached; the result is staged, params NODE\n"
          "    save stores it; --out FILE writes it as a parameter file)\n"
          "  params NODE get INDEX | params NODE set INDEX VALUE | params NODE save\n"
          "  params NODE dump [FILE] | params NODE restore | params NODE load FILE\n"
          "    (INDEX: number or name, see dump; save stores the staged parameters in\n"
          "    flash, restore stages the defaults; dump FILE writes name = value lines,\n"
          "    load FILE stages them, older file names warned)\n"
          "exit: 0 ok, 1 failure, 2 usage, 3 no such interface, 4 interface down,\n"
          "      5 node silent, 6 bus-off/error-passive, 7 ERROR frame answered\n",
          out);
}

static const char *mode_name(int m)
{
    static const char *const names[] = {"DISABLED", "ZERO_TORQUE", "TORQUE", "IMPEDANCE"};
    return m >= 0 && m < 4 ? names[m] : "?";
}

static void flag_names(char *buf, size_t len, uint8_t bits, const char *const *names, size_t n)
{
    buf[0] = '\0';
    size_t used = 0;
    for (size_t i = 0; i < n; ++i) {
        if ((bits & (1u << i)) != 0u) {
            used += (size_t)snprintf(buf + used, len - used, "%s%s", used > 0 ? "," : "", names[i]);
        }
    }
    if (used == 0u) {
        snprintf(buf, len, "none");
    }
}

static void print_status(uint8_t node, const fja_can_status_t *st)
{
    static const char *const sn[] = {
        "TORQUE_CLIPPED", "TAU_DES_CLIPPED", "INPUT_REJECTED", "IMP_CLIPPED",
        "BLENDING",       "FAULTED",         "WARN",           "IDENT"};
    static const char *const fn[] = {"DEFLECTION", "VELOCITY", "SENSOR", "EXTERNAL",
                                     "bit4",       "bit5",     "bit6",   "bit7"};
    char s[160], f[96];
    flag_names(s, sizeof s, st->status, sn, 8);
    flag_names(f, sizeof f, st->fault, fn, 8);
    printf("node %u: mode %s, faults %s, status %s, tau_a %.2f N m, tau_des %.2f N m, counter %u\n",
           (unsigned)node, mode_name((int)st->mode), f, s, (double)st->tau_a_nm,
           (double)st->tau_des_nm, (unsigned)st->counter);
    fflush(stdout);
}

/* Refuse to talk on a bus the controller is off (or passive on). */
static int check_bus(tool_t *t)
{
    fja_hal_can_status_t st;
    if (t->port.api->status(t->port.ctx, &st) != FJA_OK) {
        fprintf(stderr, "%s: %s\n", k_prog, t->sc.last_error);
        return CU_EXIT_FAIL;
    }
    if (st.state == FJA_HAL_CAN_STOPPED) {
        fprintf(stderr, "%s: %s: interface is down\n", k_prog, t->sc.ifname);
        return CU_EXIT_DOWN;
    }
    if (st.state == FJA_HAL_CAN_BUS_OFF || st.state == FJA_HAL_CAN_ERROR_PASSIVE) {
        fprintf(stderr,
                "%s: %s: controller is %s (tx errors %u, rx errors %u): no node can be "
                "reached\n",
                k_prog, t->sc.ifname, fja_hal_can_state_name(st.state), (unsigned)st.tx_errors,
                (unsigned)st.rx_errors);
        return CU_EXIT_BUS_OFF;
    }
    return 0;
}

static int send(tool_t *t, const fja_hal_can_frame_t *f)
{
    const int rc = t->port.api->send(t->port.ctx, f);
    if (rc == FJA_OK) {
        return 0;
    }
    fprintf(stderr, "%s: send failed: %s\n", k_prog,
            rc == FJA_ERR_HAL_FULL ? "transmit queue full (is anything acknowledging frames?)"
                                   : t->sc.last_error);
    const int bus = check_bus(t);
    return bus != 0 ? bus : CU_EXIT_FAIL;
}

/* A reply the caller waits for: true when f is it (decoded into ctx). */
typedef bool (*reply_match_t)(const fja_hal_can_frame_t *f, uint8_t node, void *ctx);

/* Wait for node's reply `what` (and catch its ERROR frames).  0, or an exit code. */
static int wait_reply(tool_t *t, uint8_t node, int timeout_ms, const char *what,
                      reply_match_t match, void *ctx)
{
    const uint64_t end = fja_hal_sc_now_us() + (uint64_t)timeout_ms * 1000u;
    for (;;) {
        const uint64_t now = fja_hal_sc_now_us();
        if (now >= end || cu_stopping()) {
            if (!cu_stopping()) {
                fprintf(stderr, "%s: node %u is silent: no %s within %d ms\n", k_prog,
                        (unsigned)node, what, timeout_ms);
            }
            const int bus = check_bus(t);
            return bus != 0 ? bus : CU_EXIT_SILENT;
        }
        fja_hal_can_frame_t f;
        const int rc = cu_wait(&t->sc, &f, (int)((end - now) / 1000u) + 1);
        if (rc < 0) {
            fprintf(stderr, "%s: %s\n", k_prog, t->sc.last_error);
            const int bus = check_bus(t);
            return bus != 0 ? bus : CU_EXIT_FAIL;
        }
        if (rc == 0) {
            continue;
        }
        uint8_t from = 0u;
        fja_can_error_info_t e;
        if (fja_can_decode_error(&f, &from, &e) == FJA_OK && from == node) {
            fprintf(stderr, "%s: node %u answered with an ERROR frame: %s (function 0x%02X", k_prog,
                    (unsigned)node, fja_err_name(fja_can_reason_err(e.reason)),
                    (unsigned)e.function);
            if (e.reason == FJA_CAN_REASON_REJECTED) {
                fprintf(stderr, ", application error %d: %s", (int)e.app_err,
                        fja_err_name(e.app_err));
            } else if (e.reason == FJA_CAN_REASON_CAUSE_PERSISTS) {
                fprintf(stderr, ", cause %d: %s", (int)e.app_err, fja_fault_name(e.app_err));
            }
            fprintf(stderr, ")\n");
            return CU_EXIT_ERROR_FRAME;
        }
        if (match(&f, node, ctx)) {
            return 0;
        }
    }
}

static bool match_status(const fja_hal_can_frame_t *f, uint8_t node, void *ctx)
{
    uint8_t from = 0u;
    return fja_can_decode_status(f, &from, ctx) == FJA_OK && from == node;
}

/* Wait for node's STATUS (and catch its ERROR frames).  0 with *st, or an exit code. */
static int wait_status(tool_t *t, uint8_t node, int timeout_ms, fja_can_status_t *st)
{
    return wait_reply(t, node, timeout_ms, "STATUS", match_status, st);
}

static bool parse_node(const char *s, uint32_t *node)
{
    if (!cu_parse_u32(s, 1u, 63u, node)) {
        fprintf(stderr, "%s: node id '%s' is not 1..63\n", k_prog, s != NULL ? s : "");
        return false;
    }
    return true;
}

/* Send an encoded command and confirm it with the node's next STATUS. */
static int command_frame(tool_t *t, uint8_t node, const fja_hal_can_frame_t *f)
{
    int rc = check_bus(t);
    if (rc == 0) {
        rc = send(t, f);
    }
    if (rc != 0) {
        return rc;
    }
    /* The STATUS after the command shows its effect (the first may have
     * been on its way already: take two). */
    fja_can_status_t st;
    rc = wait_status(t, node, t->timeout_ms, &st);
    if (rc == 0) {
        rc = wait_status(t, node, t->timeout_ms, &st);
    }
    if (rc == 0) {
        print_status(node, &st);
    }
    return rc;
}

static int encode_failed(int erc)
{
    fprintf(stderr, "%s: the command cannot be sent: %s\n", k_prog, fja_err_name(erc));
    return CU_EXIT_USAGE;
}

/* Send a command and confirm it with the node's next STATUS. */
static int command(tool_t *t, uint8_t node, const fja_cmd_t *cmd)
{
    fja_hal_can_frame_t f;
    const int erc = fja_can_encode_cmd(node, cmd, &f);
    return erc != FJA_OK ? encode_failed(erc) : command_frame(t, node, &f);
}

/* ---- params ---------------------------------------------------------------- */

typedef struct {
    uint8_t op;     /* FJA_CAN_PARAM_OP_* awaited */
    uint16_t index; /* its index (FJA_CAN_PARAM_NO_INDEX for PARAM_CMD) */
    fja_can_param_value_t pv;
} param_wait_t;

static bool match_param_value(const fja_hal_can_frame_t *f, uint8_t node, void *ctx)
{
    param_wait_t *w = ctx;
    uint8_t from = 0u;
    fja_can_param_value_t pv;
    if (fja_can_decode_param_value(f, &from, &pv) != FJA_OK || from != node || pv.op != w->op ||
        pv.index != w->index) {
        return false;
    }
    w->pv = pv;
    return true;
}

/* Send one PARAM_* command and wait for its PARAM_VALUE: 0 with *pv, or an exit code. */
static int param_exchange(tool_t *t, uint8_t node, const fja_cmd_t *cmd, fja_can_param_value_t *pv)
{
    fja_hal_can_frame_t f;
    const int erc = fja_can_encode_cmd(node, cmd, &f);
    if (erc != FJA_OK) {
        return encode_failed(erc);
    }
    param_wait_t w = {.index = FJA_CAN_PARAM_NO_INDEX};
    switch (cmd->kind) {
    case FJA_CMD_PARAM_READ:
        w.op = FJA_CAN_PARAM_OP_READ;
        w.index = cmd->param_index;
        break;
    case FJA_CMD_PARAM_WRITE:
        w.op = FJA_CAN_PARAM_OP_WRITE;
        w.index = cmd->param_index;
        break;
    case FJA_CMD_PARAM_SAVE:
        w.op = FJA_CAN_PARAM_OP_SAVE;
        break;
    default:
        w.op = FJA_CAN_PARAM_OP_RESTORE;
        break;
    }
    int rc = check_bus(t);
    rc = rc != 0 ? rc : send(t, &f);
    rc = rc != 0 ? rc : wait_reply(t, node, t->timeout_ms, "PARAM_VALUE", match_param_value, &w);
    if (rc != 0) {
        return rc;
    }
    if (w.pv.result != 0) {
        fprintf(stderr, "%s: node %u: parameter %s failed with code %d: %s\n", k_prog,
                (unsigned)node, cmd->kind == FJA_CMD_PARAM_SAVE ? "save" : "command",
                (int)w.pv.result, fja_err_name(w.pv.result));
        return CU_EXIT_FAIL;
    }
    *pv = w.pv;
    return 0;
}

static void print_param(const fjc_param_t *p, uint32_t bits)
{
    char buf[48];
    fjc_param_format(p, bits, buf, sizeof buf);
    printf("%-6u %-34s %s\n", (unsigned)p->index, p->name, buf);
}

static int cmd_params(tool_t *t, const fjc_params_req_t *req)
{
    fja_can_param_value_t pv;
    int rc = 0;
    switch (req->op) {
    case FJC_PARAMS_GET:
    case FJC_PARAMS_SET:
        rc = param_exchange(t, req->node, &req->cmd, &pv);
        if (rc == 0) {
            print_param(req->param, req->op == FJC_PARAMS_GET ? pv.value : req->cmd.param_value);
        }
        return rc;
    case FJC_PARAMS_SAVE:
        rc = param_exchange(t, req->node, &req->cmd, &pv);
        if (rc == 0) {
            printf("node %u: staged parameters saved to flash (in effect at the next boot)\n",
                   (unsigned)req->node);
        }
        return rc;
    case FJC_PARAMS_RESTORE:
        rc = param_exchange(t, req->node, &req->cmd, &pv);
        if (rc == 0) {
            printf("node %u: staged parameters set to the defaults (params save stores them)\n",
                   (unsigned)req->node);
        }
        return rc;
    case FJC_PARAMS_LOAD: {
        /* The whole file is read and checked before the first write. */
        static fjc_file_value_t vals[FJA_PARAMS_COUNT];
        size_t n = 0;
        char err[256];
        if (fjc_params_read_file(req->path, vals, FJA_PARAMS_COUNT, &n, stderr, err, sizeof err) !=
            0) {
            fprintf(stderr, "%s: params load: %s\n", k_prog, err);
            return CU_EXIT_USAGE;
        }
        for (size_t i = 0; i < n && rc == 0; ++i) {
            fja_cmd_t c = req->cmd;
            c.param_index = vals[i].param->index;
            c.param_value = vals[i].bits;
            rc = param_exchange(t, req->node, &c, &pv);
            if (rc != 0) {
                fprintf(stderr, "%s: params load: %s not written\n", k_prog, vals[i].param->name);
            }
        }
        if (rc == 0) {
            printf("node %u: %zu parameters of %s staged (params save stores them)\n",
                   (unsigned)req->node, n, req->path);
        }
        return rc;
    }
    default: { /* dump: every index, one question at a time */
        /* A refused index (a node without a parameter store refuses the
         * record's, and still answers the counters) is listed and skipped;
         * the exit code then says an ERROR frame came.  Anything else stops.
         * With a FILE, the record's parameters go there too, as `name =
         * value` lines (params load reads them back). */
        size_t n = 0;
        const fjc_param_t *all = fjc_params(&n);
        int refused = 0;
        static uint32_t record[FJA_PARAMS_COUNT];
        for (size_t i = 0; i < n && rc == 0; ++i) {
            fja_cmd_t c = req->cmd;
            c.param_index = all[i].index;
            rc = param_exchange(t, req->node, &c, &pv);
            if (rc == 0) {
                print_param(&all[i], pv.value);
                if (all[i].index < FJA_PARAMS_COUNT) {
                    record[all[i].index] = pv.value;
                }
            } else if (rc == CU_EXIT_ERROR_FRAME) {
                printf("%-6u %-34s (refused)\n", (unsigned)all[i].index, all[i].name);
                refused = rc;
                rc = 0;
            }
        }
        if (rc == 0 && refused == 0 && req->path != NULL) {
            char header[96];
            snprintf(header, sizeof header, "fja parameters of node %u, fja_can params dump",
                     (unsigned)req->node);
            if (fjc_params_write_file(req->path, record, header) != 0) {
                fprintf(stderr, "%s: %s: cannot be written\n", k_prog, req->path);
                return CU_EXIT_FAIL;
            }
            printf("node %u: %u parameters written to %s\n", (unsigned)req->node,
                   (unsigned)FJA_PARAMS_COUNT, req->path);
        } else if (refused != 0 && req->path != NULL) {
            fprintf(stderr, "%s: %s not written: the node refused some parameters\n", k_prog,
                    req->path);
        }
        return rc != 0 ? rc : refused;
    }
    }
}

static int cmd_scan(tool_t *t)
{
    int rc = check_bus(t);
    fja_hal_can_frame_t f;
    (void)fja_can_encode_get_version(FJA_CAN_NODE_BROADCAST, &f);
    if (rc == 0) {
        rc = send(t, &f);
    }
    if (rc != 0) {
        return rc;
    }
    bool seen[64] = {false};
    unsigned found = 0;
    const uint64_t end = fja_hal_sc_now_us() + (uint64_t)t->timeout_ms * 1000u;
    while (!cu_stopping()) {
        const uint64_t now = fja_hal_sc_now_us();
        if (now >= end) {
            break;
        }
        const int w = cu_wait(&t->sc, &f, (int)((end - now) / 1000u) + 1);
        if (w < 0) {
            fprintf(stderr, "%s: %s\n", k_prog, t->sc.last_error);
            return CU_EXIT_FAIL;
        }
        uint8_t node = 0u;
        fja_can_version_t v;
        if (w == 1 && fja_can_decode_version(&f, &node, &v) == FJA_OK && node >= 1u &&
            !seen[node]) {
            seen[node] = true;
            found++;
            printf("node %u: firmware %u.%u.%u, drive link %u\n", (unsigned)node, (unsigned)v.major,
                   (unsigned)v.minor, (unsigned)v.patch, (unsigned)v.link_version);
        }
    }
    if (found == 0u) {
        fprintf(stderr, "%s: no node answered on %s within %d ms\n", k_prog, t->sc.ifname,
                t->timeout_ms);
        return CU_EXIT_SILENT;
    }
    return 0;
}

static int cmd_status(tool_t *t, uint8_t node, bool watch, uint32_t count)
{
    const int rc = check_bus(t);
    if (rc != 0) {
        return rc;
    }
    uint32_t n = 0;
    do {
        fja_can_status_t st;
        const int w = wait_status(t, node, t->timeout_ms, &st);
        if (w != 0) {
            return cu_stopping() ? 0 : w;
        }
        print_status(node, &st);
        ++n;
    } while (watch && !cu_stopping() && (count == 0u || n < count));
    return 0;
}

typedef struct {
    uint32_t status, ident, faults, state, lost;
    bool have_counter[64];
    uint8_t counter[64];
    bool have_state[64];
    uint8_t state_counter[64]; /* STATE's own, 4 bits */
} capture_stats_t;

/* A fault code's name, as the fault_count.<name> parameters spell it. */
static const char *fault_name(uint8_t code)
{
    return fja_fault_name(code);
}

#define HEARTBEAT_MS 20u /* the default period: five per 100 ms command timeout */

/* Send HEARTBEAT to node when *next_us has come; the next one period_ms later. */
static void heartbeat_due(tool_t *t, uint8_t node, uint64_t *next_us, uint32_t period_ms,
                          bool *failing)
{
    const uint64_t now = fja_hal_sc_now_us();
    if (node == 0u || now < *next_us) {
        return;
    }
    *next_us = now + (uint64_t)period_ms * 1000u;
    fja_hal_can_frame_t f;
    (void)fja_can_encode_cmd(node, &(fja_cmd_t){.kind = FJA_CMD_HEARTBEAT}, &f);
    const int rc = t->port.api->send(t->port.ctx, &f);
    if (rc != FJA_OK && !*failing) {
        fprintf(stderr, "%s: heartbeat to node %u: send failed (%s); retrying\n", k_prog,
                (unsigned)node, rc == FJA_ERR_HAL_FULL ? "transmit queue full" : t->sc.last_error);
    } else if (rc == FJA_OK && *failing) {
        fprintf(stderr, "%s: heartbeat to node %u: sending again\n", k_prog, (unsigned)node);
    }
    *failing = rc != FJA_OK;
}

/* Capture STATUS, STATE, IDENT_LOG and FAULT of node (0: all) to out for
 * duration_s, sending HEARTBEAT to hb_node (0: none) meanwhile. */
static int capture(tool_t *t, uint8_t node_filter, double duration_s, FILE *out,
                   capture_stats_t *cs, FILE *ident_csv, double motor_cpr, double joint_cpr,
                   uint8_t hb_node)
{
    uint64_t hb_next = 0u;
    bool hb_failing = false;
    memset(cs, 0, sizeof *cs);
    if (out != NULL) {
        fprintf(out, "t_s,node,frame,mode,status,fault,counter,tau_a_nm,tau_des_nm,"
                     "motor_count,joint_count,current_a,angle_rad,velocity_rad_s\n");
    }
    const uint32_t drops0 = t->sc.rx_dropped;
    const uint64_t t0 = fja_hal_sc_now_us();
    const uint64_t end = t0 + (uint64_t)(duration_s * 1e6);
    int64_t motor = 0, joint = 0;
    bool have_ident = false;
    int32_t m_prev = 0;
    int16_t j_prev = 0;
    uint32_t ident_ticks = 0;
    while (!cu_stopping()) {
        heartbeat_due(t, hb_node, &hb_next, HEARTBEAT_MS, &hb_failing);
        const uint64_t now = fja_hal_sc_now_us();
        if (now >= end) {
            break;
        }
        uint64_t until = end;
        if (hb_node != 0u && hb_next < until) {
            until = hb_next > now ? hb_next : now;
        }
        fja_hal_can_frame_t f;
        const int w = cu_wait(&t->sc, &f, (int)((until - now) / 1000u) + 1);
        if (w < 0) {
            fprintf(stderr, "%s: %s\n", k_prog, t->sc.last_error);
            const int bus = check_bus(t);
            return bus != 0 ? bus : CU_EXIT_FAIL;
        }
        if (w == 0) {
            continue;
        }
        const double ts = (double)(fja_hal_sc_now_us() - t0) * 1e-6;
        uint8_t node = 0u;
        fja_can_status_t st;
        fja_can_ident_log_t lg;
        fja_can_fault_t ev;
        fja_can_state_t sj;
        if (fja_can_decode_state(&f, &node, &sj) == FJA_OK &&
            (node_filter == 0u || node == node_filter)) {
            cs->state++;
            if (cs->have_state[node]) {
                cs->lost += (uint8_t)(sj.counter - cs->state_counter[node] - 1u) & 0x0Fu;
            }
            cs->have_state[node] = true;
            cs->state_counter[node] = sj.counter;
            if (out != NULL) {
                fprintf(out, "%.6f,%u,STATE,,,,%u,%.2f,,,,%.2f,%.4f,%.3f\n", ts, (unsigned)node,
                        (unsigned)sj.counter, (double)sj.tau_a_nm, (double)sj.current_a,
                        (double)sj.angle_rad, (double)sj.velocity_rad_s);
            }
        } else if (fja_can_decode_fault(&f, &node, &ev) == FJA_OK &&
                   (node_filter == 0u || node == node_filter)) {
            cs->faults++;
            char what[64];
            fjc_fault_value_format(ev.code, ev.value, what, sizeof what);
            printf("node %u: FAULT code %u (%s) at tick %u, value %.6g%s%s%s\n", (unsigned)node,
                   (unsigned)ev.code, fault_name(ev.code), (unsigned)ev.tick, (double)ev.value,
                   what[0] != '\0' ? " (" : "", what, what[0] != '\0' ? ")" : "");
            fflush(stdout);
            if (out != NULL) {
                fprintf(out, "%.6f,%u,FAULT,,,%u,%u,,,,,%.6g,,\n", ts, (unsigned)node,
                        (unsigned)ev.code, (unsigned)ev.tick, (double)ev.value);
            }
        } else if (fja_can_decode_status(&f, &node, &st) == FJA_OK &&
                   (node_filter == 0u || node == node_filter)) {
            cs->status++;
            if (cs->have_counter[node]) {
                cs->lost += (uint8_t)(st.counter - cs->counter[node] - 1u);
            }
            cs->have_counter[node] = true;
            cs->counter[node] = st.counter;
            if (out != NULL) {
                fprintf(out, "%.6f,%u,STATUS,%d,%u,%u,%u,%.2f,%.2f,,,,,\n", ts, (unsigned)node,
                        (int)st.mode, (unsigned)st.status, (unsigned)st.fault, (unsigned)st.counter,
                        (double)st.tau_a_nm, (double)st.tau_des_nm);
            }
        } else if (fja_can_decode_ident_log(&f, &node, &lg) == FJA_OK &&
                   (node_filter == 0u || node == node_filter)) {
            cs->ident++;
            /* Unwrap the low bits (fja_can_proto.h: less than half their range per tick). */
            if (have_ident) {
                motor += (int32_t)((uint32_t)lg.motor_count - (uint32_t)m_prev);
                joint += (int16_t)(uint16_t)((uint16_t)lg.joint_count - (uint16_t)j_prev);
            } else {
                motor = lg.motor_count;
                joint = lg.joint_count;
            }
            have_ident = true;
            m_prev = lg.motor_count;
            j_prev = lg.joint_count;
            if (out != NULL) {
                fprintf(out, "%.6f,%u,IDENT_LOG,,,,,,,%lld,%lld,%.3f,,\n", ts, (unsigned)node,
                        (long long)motor, (long long)joint, (double)lg.current_a);
            }
            if (ident_csv != NULL) {
                fprintf(ident_csv, "%.6f,%.12g,%.12g,%.6g,0\n", (double)ident_ticks * 1e-3,
                        ((double)motor + 0.5) * FJA_TWO_PI / motor_cpr,
                        ((double)joint + 0.5) * FJA_TWO_PI / joint_cpr, (double)lg.current_a);
                ident_ticks++;
            }
        }
    }
    cs->lost += t->sc.rx_dropped - drops0;
    return 0;
}

static int cmd_capture(tool_t *t, int argc, char **argv)
{
    double duration = 0.0;
    const char *path = NULL;
    uint32_t node = 0u;
    for (int i = 0; i < argc; ++i) {
        if (strcmp(argv[i], "--duration-s") == 0 && i + 1 < argc &&
            cu_parse_f64(argv[i + 1], 0.001, 1.0e6, &duration)) {
            ++i;
        } else if (strcmp(argv[i], "--out") == 0 && i + 1 < argc) {
            path = argv[++i];
        } else if (!parse_node(argv[i], &node)) {
            return CU_EXIT_USAGE;
        }
    }
    if (duration <= 0.0 || path == NULL) {
        fprintf(stderr, "%s: capture needs --duration-s S (> 0) and --out FILE\n", k_prog);
        return CU_EXIT_USAGE;
    }
    int rc = check_bus(t);
    if (rc != 0) {
        return rc;
    }
    FILE *out = fopen(path, "w");
    if (out == NULL) {
        fprintf(stderr, "%s: %s: %s\n", k_prog, path, strerror(errno));
        return CU_EXIT_FAIL;
    }
    capture_stats_t cs;
    rc = capture(t, (uint8_t)node, duration, out, &cs, NULL, 1.0, 1.0, 0u);
    if (fclose(out) != 0 && rc == 0) {
        fprintf(stderr, "%s: %s: %s\n", k_prog, path, strerror(errno));
        rc = CU_EXIT_FAIL;
    }
    printf("captured %u STATUS, %u STATE, %u IDENT_LOG and %u FAULT frames in %.3f s to %s; "
           "lost %u\n",
           (unsigned)cs.status, (unsigned)cs.state, (unsigned)cs.ident, (unsigned)cs.faults,
           duration, path, (unsigned)cs.lost);
    if (rc == 0 && cs.status + cs.state + cs.ident == 0u) {
        fprintf(stderr, "%s: no STATUS, STATE or IDENT_LOG frame arrived\n", k_prog);
        rc = CU_EXIT_SILENT;
    }
    return rc;
}

/* heartbeat NODE [--period-ms P] [--duration-s S] */
static int cmd_heartbeat(tool_t *t, int argc, char **argv)
{
    uint32_t node = 0u, period_ms = HEARTBEAT_MS;
    double duration = 0.0;
    if (argc < 1 || !parse_node(argv[0], &node)) {
        return CU_EXIT_USAGE;
    }
    for (int i = 1; i < argc; ++i) {
        const char *v = i + 1 < argc ? argv[i + 1] : NULL;
        bool ok = v != NULL;
        if (ok && strcmp(argv[i], "--period-ms") == 0) {
            ok = cu_parse_u32(v, 1u, 60000u, &period_ms);
        } else if (ok && strcmp(argv[i], "--duration-s") == 0) {
            ok = cu_parse_f64(v, 0.001, 1.0e7, &duration);
        } else {
            ok = false;
        }
        if (!ok) {
            fprintf(stderr, "%s: heartbeat: bad or incomplete option '%s'\n", k_prog, argv[i]);
            return CU_EXIT_USAGE;
        }
        ++i;
    }
    const int rc = check_bus(t);
    if (rc != 0) {
        return rc;
    }
    printf("heartbeat to node %u every %u ms%s\n", (unsigned)node, (unsigned)period_ms,
           duration > 0.0 ? "" : " until stopped");
    fflush(stdout);
    const uint64_t t0 = fja_hal_sc_now_us();
    uint64_t next = t0;
    bool failing = false;
    uint64_t sent = 0u;
    while (!cu_stopping() && (duration <= 0.0 || fja_hal_sc_now_us() - t0 < duration * 1e6)) {
        const uint64_t before = next;
        heartbeat_due(t, (uint8_t)node, &next, period_ms, &failing);
        sent += (next != before && !failing) ? 1u : 0u;
        const uint64_t now = fja_hal_sc_now_us();
        if (next > now) {
            const uint64_t dt = next - now;
            struct timespec ts = {.tv_sec = (time_t)(dt / 1000000u),
                                  .tv_nsec = (long)(dt % 1000000u) * 1000L};
            nanosleep(&ts, NULL); /* a signal ends it early: the loop checks */
        }
    }
    printf("heartbeat to node %u: %llu sent\n", (unsigned)node, (unsigned long long)sent);
    return 0;
}

/* The fja_ident_fit beside this program's build (tools/ident), else from PATH. */
static void fit_path(const char *argv0, char *buf, size_t len)
{
    const char *slash = strrchr(argv0, '/');
    if (slash != NULL) {
        snprintf(buf, len, "%.*s/../ident/fja_ident_fit", (int)(slash - argv0), argv0);
        if (access(buf, X_OK) == 0) {
            return;
        }
    }
    snprintf(buf, len, "fja_ident_fit");
}

static int cmd_ident(tool_t *t, const char *argv0, int argc, char **argv)
{
    uint32_t node = 0u;
    double duration = 20.0, amplitude = 1.0;
    const char *out_path = NULL;
    fja_ident_kind_t kind = FJA_IDENT_PRBS;
    if (argc < 1 || !parse_node(argv[0], &node)) {
        return CU_EXIT_USAGE;
    }
    for (int i = 1; i < argc; ++i) {
        const char *v = i + 1 < argc ? argv[i + 1] : NULL;
        bool ok = v != NULL;
        if (ok && strcmp(argv[i], "--duration-s") == 0) {
            ok = cu_parse_f64(v, 0.1, 3600.0, &duration);
        } else if (ok && strcmp(argv[i], "--amplitude-a") == 0) {
            ok = cu_parse_f64(v, 0.001, 30.0, &amplitude);
        } else if (ok && strcmp(argv[i], "--out") == 0) {
            out_path = v;
        } else if (ok && strcmp(argv[i], "--kind") == 0) {
            ok = strcmp(v, "prbs") == 0 || strcmp(v, "chirp") == 0;
            kind = strcmp(v, "chirp") == 0 ? FJA_IDENT_CHIRP : FJA_IDENT_PRBS;
        } else {
            ok = false;
        }
        if (!ok) {
            fprintf(stderr, "%s: ident: bad or incomplete option '%s'\n", k_prog, argv[i]);
            return CU_EXIT_USAGE;
        }
        ++i;
    }
    if (out_path == NULL) {
        fprintf(stderr, "%s: ident needs --out PARAMS\n", k_prog);
        return CU_EXIT_USAGE;
    }
    char log_path[512];
    snprintf(log_path, sizeof log_path, "%s.log.csv", out_path);
    FILE *log = fopen(log_path, "w");
    if (log == NULL) {
        fprintf(stderr, "%s: %s: %s\n", k_prog, log_path, strerror(errno));
        return CU_EXIT_FAIL;
    }
    /* The firmware's own figures of the reference actuator (fja_app_cfg_default),
     * which fja_ident_fit reads from the log's comment lines. */
    fja_app_cfg_t acfg;
    fja_app_cfg_default(&acfg);
    fprintf(log,
            "# fja_ident log: grounded joint, captured over CAN by fja_can (IDENT_LOG)\n"
            "# gear_ratio = %.9g\n# torque_constant_nm_a = %.9g\n# period_s = %.9g\n"
            "t_s,theta_m_rad,theta_h_rad,current_cmd_a,fault\n",
            (double)acfg.ctrl.gear_ratio, (double)acfg.ctrl.torque_constant_nm_a,
            (double)acfg.ctrl.design.period_s);
    const fja_cmd_t start = {.kind = FJA_CMD_START_IDENT,
                             .ident_kind = kind,
                             .ident_amplitude_a = (float)amplitude,
                             .ident_duration_s = (float)duration};
    /* The node refuses START_IDENT without an ARM_IDENT just before it. */
    fja_hal_can_frame_t frames[2];
    const int erc = fjc_ident_frames((uint8_t)node, &start, frames);
    int rc = erc != FJA_OK ? encode_failed(erc) : command_frame(t, (uint8_t)node, &frames[0]);
    if (rc == 0) {
        rc = command_frame(t, (uint8_t)node, &frames[1]);
    }
    capture_stats_t cs;
    if (rc == 0) {
        /* With heartbeats: the identification would stop on the command watchdog. */
        rc = capture(t, (uint8_t)node, duration + 0.5, NULL, &cs, log,
                     (double)acfg.motor_enc.counts_per_rev, (double)acfg.joint_enc.counts_per_rev,
                     (uint8_t)node);
    }
    fclose(log);
    if (rc != 0) {
        return rc;
    }
    printf("identification: %u IDENT_LOG frames, lost %u; log %s\n", (unsigned)cs.ident,
           (unsigned)cs.lost, log_path);
    if (cs.ident == 0u) {
        fprintf(stderr, "%s: no IDENT_LOG frame arrived\n", k_prog);
        return CU_EXIT_SILENT;
    }
    if (cs.lost > 0u) {
        fprintf(stderr, "%s: %u frames were lost: the log has gaps, refusing to fit it\n", k_prog,
                (unsigned)cs.lost);
        return CU_EXIT_FAIL;
    }
    char fit[512];
    fit_path(argv0, fit, sizeof fit);
    fflush(stdout);
    const pid_t pid = fork();
    if (pid == 0) {
        execlp(fit, fit, log_path, "--out", out_path, (char *)NULL);
        fprintf(stderr, "%s: cannot run %s: %s\n", k_prog, fit, strerror(errno));
        _exit(127);
    }
    int status = 0;
    if (pid < 0 || waitpid(pid, &status, 0) < 0 || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
        fprintf(stderr, "%s: fja_ident_fit failed on %s\n", k_prog, log_path);
        return CU_EXIT_FAIL;
    }
    printf("parameter file %s written\n", out_path);
    return 0;
}

/* ---- calibrate ------------------------------------------------------------- */

/* Read one parameter (record bits). */
static int read_param(tool_t *t, uint8_t node, uint16_t index, uint32_t *value)
{
    fja_can_param_value_t pv;
    const fja_cmd_t c = {.kind = FJA_CMD_PARAM_READ, .param_index = index};
    const int rc = param_exchange(t, node, &c, &pv);
    if (rc == 0) {
        *value = pv.value;
    }
    return rc;
}

/* out: the parameter file the coefficients are written to (NULL: none). */
static int cmd_calibrate(tool_t *t, uint8_t node, const fja_cmd_t *start, const char *out)
{
    fja_hal_can_frame_t frames[2];
    const int erc = fjc_ident_frames(node, start, frames);
    int rc = erc != FJA_OK ? encode_failed(erc) : command_frame(t, node, &frames[0]);
    rc = rc != 0 ? rc : command_frame(t, node, &frames[1]);
    if (rc != 0) {
        return rc;
    }
    const double dur = fjc_cal_duration_s(start);
    printf("node %u: calibrating, about %.0f s; Ctrl-C stops the joint\n", (unsigned)node, dur);
    fflush(stdout);
    fja_hal_can_frame_t beat;
    (void)fja_can_encode_cmd(node, &(fja_cmd_t){.kind = FJA_CMD_HEARTBEAT}, &beat);
    const uint64_t t0 = fja_hal_sc_now_us();
    const uint64_t end = t0 + (uint64_t)((dur + 10.0) * 1e6);
    uint64_t next_poll = t0 + 500000u;
    uint32_t state = 1u; /* FJA_CAL_RUNNING */
    while (rc == 0 && state == 1u) {
        if (cu_stopping() || fja_hal_sc_now_us() > end) {
            const bool late = !cu_stopping();
            fja_hal_can_frame_t f;
            (void)fja_can_encode_cmd(
                node, &(fja_cmd_t){.kind = FJA_CMD_SET_MODE, .mode = FJA_MODE_DISABLED}, &f);
            (void)send(t, &f);
            fprintf(stderr, "%s: node %u: calibration %s; sent SET_MODE DISABLED\n", k_prog,
                    (unsigned)node, late ? "did not end in time" : "interrupted");
            return CU_EXIT_FAIL;
        }
        rc = send(t, &beat); /* 50 Hz: the watchdog applies while it runs */
        fja_hal_can_frame_t f;
        (void)cu_wait(&t->sc, &f, 20);
        if (rc == 0 && fja_hal_sc_now_us() >= next_poll) {
            next_poll += 500000u;
            rc = read_param(t, node, FJA_PARAMS_INDEX_CAL_STATE, &state);
        }
    }
    if (rc != 0) {
        return rc;
    }
    printf("node %u: calibration %s\n", (unsigned)node, fjc_cal_state_name(state));
    if (state != 2u) { /* FJA_CAL_DONE */
        return CU_EXIT_FAIL;
    }
    /* The staged coefficients: the record's joint_cal.cos_counts[0..7] and
     * sin_counts[0..7], found by name (they are not the record's last). */
    const fjc_param_t *pc = fjc_param_lookup("joint_cal.cos_counts[0]");
    const fjc_param_t *ps = fjc_param_lookup("joint_cal.sin_counts[0]");
    if (pc == NULL || ps == NULL) {
        fprintf(stderr, "%s: no joint_cal parameters in the table\n", k_prog);
        return CU_EXIT_FAIL;
    }
    printf("  k    cos_counts    sin_counts\n");
    uint32_t cos_bits[FJA_CAL_HARMONICS];
    uint32_t sin_bits[FJA_CAL_HARMONICS];
    for (uint16_t k = 0; k < FJA_CAL_HARMONICS && rc == 0; ++k) {
        uint32_t c = 0u;
        uint32_t s = 0u;
        rc = read_param(t, node, (uint16_t)(pc->index + k), &c);
        rc = rc != 0 ? rc : read_param(t, node, (uint16_t)(ps->index + k), &s);
        float fc;
        float fs;
        memcpy(&fc, &c, sizeof fc);
        memcpy(&fs, &s, sizeof fs);
        if (rc == 0) {
            printf("  %u %13.5f %13.5f\n", (unsigned)(k + 1u), (double)fc, (double)fs);
        }
        cos_bits[k] = c;
        sin_bits[k] = s;
    }
    if (rc == 0 && out != NULL) {
        char header[96];
        (void)snprintf(header, sizeof header,
                       "fja_can calibrate: node %u, joint-encoder calibration", (unsigned)node);
        if (fjc_cal_write_file(out, cos_bits, sin_bits, header) != 0) {
            fprintf(stderr, "%s: %s: cannot be written\n", k_prog, out);
            return CU_EXIT_FAIL;
        }
        printf("calibration written to %s (fja_node --params, fja_can params NODE load)\n", out);
    }
    if (rc == 0) {
        printf("staged; `fja_can params %u save` stores them (in effect at the next boot)\n",
               (unsigned)node);
    }
    return rc;
}

int main(int argc, char **argv)
{
    tool_t t = {.timeout_ms = 500};
    const char *iface = "can0";
    int i = 1;
    for (; i < argc && argv[i][0] == '-'; ++i) {
        if (strcmp(argv[i], "--help") == 0 || strcmp(argv[i], "-h") == 0) {
            usage(stdout);
            return 0;
        }
        uint32_t ms = 0;
        if (strcmp(argv[i], "--iface") == 0 && i + 1 < argc) {
            iface = argv[++i];
        } else if (strcmp(argv[i], "--timeout-ms") == 0 && i + 1 < argc &&
                   cu_parse_u32(argv[i + 1], 1u, 600000u, &ms)) {
            t.timeout_ms = (int)ms;
            ++i;
        } else {
            fprintf(stderr, "%s: bad option '%s'\n", k_prog, argv[i]);
            usage(stderr);
            return CU_EXIT_USAGE;
        }
    }
    if (i >= argc) {
        usage(stderr);
        return CU_EXIT_USAGE;
    }
    const char *cmd = argv[i++];
    const int nargs = argc - i;
    char **args = argv + i;
    static const char *const known[] = {"scan",   "status",    "mode",     "torque", "impedance",
                                        "clear",  "stop",      "capture",  "ident",  "arm",
                                        "params", "heartbeat", "calibrate"};
    bool is_known = false;
    for (size_t k = 0; k < sizeof known / sizeof known[0]; ++k) {
        is_known = is_known || strcmp(cmd, known[k]) == 0;
    }
    if (!is_known) {
        fprintf(stderr, "%s: unknown command '%s'\n", k_prog, cmd);
        usage(stderr);
        return CU_EXIT_USAGE;
    }
    /* params, calibrate: arguments checked before the interface is opened. */
    fja_cmd_t cal_start;
    uint8_t cal_node = 0u;
    const char *cal_out = NULL;
    if (strcmp(cmd, "calibrate") == 0) {
        char err[160];
        char *cal_args[3];
        int n_cal = 0;
        for (int k = 0; k < nargs; ++k) {
            if (strcmp(args[k], "--out") == 0 && k + 1 < nargs && cal_out == NULL) {
                cal_out = args[++k];
            } else if (n_cal < 3) {
                cal_args[n_cal++] = args[k];
            } else {
                n_cal = 4; /* too many: fjc_cal_args says so */
                break;
            }
        }
        if (n_cal > 3 || (nargs > 0 && strcmp(args[nargs - 1], "--out") == 0 && cal_out == NULL)) {
            fprintf(stderr, "%s: calibrate NODE [SPEED_RAD_S [REVOLUTIONS]] [--out FILE]\n",
                    k_prog);
            return CU_EXIT_USAGE;
        }
        if (!fjc_cal_args(n_cal, cal_args, &cal_node, &cal_start, err, sizeof err)) {
            fprintf(stderr, "%s: %s\n", k_prog, err);
            return CU_EXIT_USAGE;
        }
    }
    fjc_params_req_t preq;
    if (strcmp(cmd, "params") == 0) {
        char err[160];
        if (!fjc_params_args(nargs, args, &preq, err, sizeof err)) {
            fprintf(stderr, "%s: %s\n", k_prog, err);
            return CU_EXIT_USAGE;
        }
    }
    int rc = cu_open(&t.sc, iface, k_prog);
    if (rc != 0) {
        return rc;
    }
    t.port = fja_hal_sc_port(&t.sc);
    cu_catch_signals();

    uint32_t node = 0u;
    if (strcmp(cmd, "params") == 0) {
        rc = cmd_params(&t, &preq);
    } else if (strcmp(cmd, "calibrate") == 0) {
        rc = cmd_calibrate(&t, cal_node, &cal_start, cal_out);
    } else if (strcmp(cmd, "scan") == 0) {
        rc = cmd_scan(&t);
    } else if (strcmp(cmd, "stop") == 0) {
        fja_hal_can_frame_t f;
        (void)fja_can_encode_cmd(FJA_CAN_NODE_BROADCAST,
                                 &(fja_cmd_t){.kind = FJA_CMD_SET_MODE, .mode = FJA_MODE_DISABLED},
                                 &f);
        rc = check_bus(&t);
        rc = rc != 0 ? rc : send(&t, &f);
        if (rc == 0) {
            printf("sent SET_MODE DISABLED to every node (broadcast)\n");
        }
    } else if (strcmp(cmd, "capture") == 0) {
        rc = cmd_capture(&t, nargs, args);
    } else if (strcmp(cmd, "heartbeat") == 0) {
        rc = cmd_heartbeat(&t, nargs, args);
    } else if (strcmp(cmd, "ident") == 0) {
        rc = cmd_ident(&t, argv[0], nargs, args);
    } else if (nargs < 1 || !parse_node(args[0], &node)) {
        rc = CU_EXIT_USAGE;
    } else if (strcmp(cmd, "status") == 0) {
        bool watch = false;
        uint32_t count = 0;
        rc = 0;
        for (int k = 1; k < nargs && rc == 0; ++k) {
            if (strcmp(args[k], "--watch") == 0) {
                watch = true;
            } else if (strcmp(args[k], "--count") == 0 && k + 1 < nargs &&
                       cu_parse_u32(args[k + 1], 1u, 1000000u, &count)) {
                watch = true;
                ++k;
            } else {
                fprintf(stderr, "%s: status: bad option '%s'\n", k_prog, args[k]);
                rc = CU_EXIT_USAGE;
            }
        }
        rc = rc != 0 ? rc : cmd_status(&t, (uint8_t)node, watch, count);
    } else if (strcmp(cmd, "clear") == 0) {
        rc = command(&t, (uint8_t)node, &(fja_cmd_t){.kind = FJA_CMD_CLEAR_FAULT});
    } else if (strcmp(cmd, "arm") == 0) {
        if (nargs != 1) {
            fprintf(stderr, "%s: arm NODE (nothing else)\n", k_prog);
            rc = CU_EXIT_USAGE;
        } else {
            rc = command(&t, (uint8_t)node, &(fja_cmd_t){.kind = FJA_CMD_ARM_IDENT});
        }
    } else if (strcmp(cmd, "mode") == 0) {
        static const char *const modes[] = {"disabled", "zero", "torque", "impedance"};
        int m = -1;
        for (int k = 0; nargs >= 2 && k < 4; ++k) {
            m = strcmp(args[1], modes[k]) == 0 ? k : m;
        }
        if (m < 0) {
            fprintf(stderr, "%s: mode must be disabled, zero, torque or impedance\n", k_prog);
            rc = CU_EXIT_USAGE;
        } else {
            rc = command(&t, (uint8_t)node,
                         &(fja_cmd_t){.kind = FJA_CMD_SET_MODE, .mode = (fja_mode_t)m});
        }
    } else if (strcmp(cmd, "torque") == 0) {
        double tau = 0.0;
        if (nargs != 2 || !cu_parse_f64(args[1], -1000.0, 1000.0, &tau)) {
            fprintf(stderr, "%s: torque NODE TAU_NM (a finite number)\n", k_prog);
            rc = CU_EXIT_USAGE;
        } else {
            rc = command(&t, (uint8_t)node,
                         &(fja_cmd_t){.kind = FJA_CMD_SET_TORQUE, .tau_des_nm = (float)tau});
        }
    } else { /* impedance */
        double v[4] = {0.0, 0.0, 0.0, 0.0};
        bool ok = nargs == 4 || nargs == 5;
        for (int k = 1; ok && k < nargs; ++k) {
            ok = cu_parse_f64(args[k], -1000.0, 1000.0, &v[k - 1]);
        }
        if (!ok) {
            fprintf(stderr, "%s: impedance NODE SETPOINT_RAD STIFFNESS DAMPING [OFFSET_NM]\n",
                    k_prog);
            rc = CU_EXIT_USAGE;
        } else {
            rc = command(&t, (uint8_t)node,
                         &(fja_cmd_t){.kind = FJA_CMD_SET_IMPEDANCE,
                                      .imp_setpoint_rad = (float)v[0],
                                      .imp_stiffness_nm_rad = (float)v[1],
                                      .imp_damping_nms = (float)v[2],
                                      .imp_tau_offset_nm = (float)v[3]});
        }
    }
    fja_hal_sc_close(&t.sc);
    return rc;
}
