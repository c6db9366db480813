// SPDX-License-Identifier: Apache-2.0
/*
 * fja_vdrive.c - a virtual dual-encoder drive on SocketCAN, backed by the
 * project's plant simulator (host_sim).
 *
 *   fja_vdrive --iface can1 [--node N] [--clock realtime|lockstep]
 *              [--profile drive-link|cia402]
 *              [--human grounded|free|velocity:W|position:A:F] [--duration-s S]
 *              [--watchdog-ticks N] [--delay-ticks D] [--timeout-ms T]
 *              [--protocol p1|p3 [--in-process]] [--set KEY=VALUE ...]
 *
 * It is the drive side of the drive link (hal/drive/fja_drive_link.h):
 * it sends START, then each tick latches both encoders of the simulated
 * actuator and sends them in an ENC frame, takes the controller's CUR
 * answer and applies it to the plant, and runs the drive's watchdog.
 * Underneath it is host_sim's closed loop (sim_loop.h) with the firmware
 * replaced by the link (sim_remote_t), so the plant, the sampling and the
 * delay line are the in-process simulator's own code.
 *
 * Delay.  The plant takes each CUR --delay-ticks D ticks after the ENC it
 * answers (plus a ctrl.design.delay_ticks given with --set: the delay the
 * in-process firmware would declare), through the simulator's delay line;
 * START declares that sum.  Each CUR goes down the line with its tick, and
 * each ENC reports (APPLIED, fja_drive_link.h) the tick of the CUR that
 * came out of it for the last tick: what the plant really took, D + 1 once
 * the line has filled, none after a missed CUR or under the watchdog.
 *
 * Clocks.  realtime: a tick every 1 ms of CLOCK_MONOTONIC (absolute
 * sleeps); the CUR that answers tick n, if it arrives before tick n + 1
 * starts, is applied over [t_n, t_n+1] (the simulated power stage takes it
 * at the tick; its arrival time within the tick is not modelled); a tick
 * without one holds the last current, and watchdog_ticks such ticks in a
 * row zero the current and latch the WATCHDOG fault, reported in every ENC
 * until a valid CUR with ENABLE clear.  --tick-us slows the real-time
 * clock (wall period per tick; the plant still advances 1 ms per tick),
 * declared in START, for emulators that cannot keep 1 kHz (QEMU TCG); a
 * tick started more than a period late is started at once and counted
 * (behind_ticks), not made up in a burst.  lockstep: tick n + 1 starts only
 * once the CUR for tick n has arrived, so a run is deterministic; no CUR
 * within --timeout-ms is the watchdog (message, exit 5).
 *
 * Real time: its output goes through a writer thread and its memory is
 * locked (mlockall) when permitted (rt_log.h; it prints what it got); the
 * scheduling is the caller's (the tests run it under chrt -f 70).
 *
 * The plant is the simulator's (host_sim/sim_params.h), any key of which
 * --set gives; a bad key or value is a usage error (exit 2) with the
 * simulator's message.  Among them the joint encoder's periodic error,
 * enc_err_h1_counts .. enc_err_h8_counts (|A| <= 50 counts) and
 * enc_err_h*_phase_deg, which the joint-encoder calibration measures.
 * --human free is the calibration's bench: a bare output link (the
 * cal_link_* keys, no gravity) at rest, nothing attached (sim_cal.h).
 *
 * Protocols (lock-step).  --protocol p1 runs P1's full row (ten
 * velocities), --protocol p3 P3's grounded case on the grid of the p3_*
 * keys, with the controller on the bus (fja_node), sending the setpoints
 * as command frames to the node before the tick's ENC; each run starts
 * with a START, which re-initialises the node's joint.  --in-process runs
 * the same with the firmware in this process (no CAN), for comparison.
 * As the protocols' host it sends a HEARTBEAT every 10 ticks, before the
 * tick's ENC (the node's command watchdog is on by default).
 * Every figure is printed with 17 significant digits, so two outputs are
 * equal exactly when the runs were bit-identical.
 *
 * Profiles.  drive-link (the default) is all of the above.  cia402 is a
 * CiA 402 drive in cyclic synchronous torque mode instead (vd402.h, the
 * object dictionary of docs/cia402.eds), node 1..127, ticking the plant on
 * each SYNC a master sends (vdrive_cia402.c); --human, --set and
 * --duration-s (a number of 1 ms SYNC ticks) apply; the drive-link options
 * (--clock, --watchdog-ticks, --delay-ticks, --tick-us, --timeout-ms) and
 * --protocol are refused.  For tests of a master's fault handling it
 * misbehaves on request (times S in seconds of SYNCs received, 1000 per
 * second): --product-code N (another identity), --max-current-permille N
 * (0x6073's default: the drive-side current limit), --refuse-sdo INDEX (SDO
 * downloads to INDEX aborted with 0x06090030), --cut-tpdo1 DLC@S (TPDO1 of
 * DLC bytes from S on), --fault CODE@S[:silent] (the drive faults with EMCY
 * CODE at S; silent: its EMCY frames not sent), --mute-heartbeat S (no
 * heartbeat from S on).
 *
 * Exit: 0 done, 1 failure, 2 usage, 3 no such interface, 4 interface
 * down, 5 the controller went silent (lock-step), 7 the node answered a
 * command with an ERROR frame.
 */
#define _POSIX_C_SOURCE 200809L

#include <errno.h>
#include <math.h>
#include <poll.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "can_util.h"
#include "rt_log.h"
#include "fja_can_proto.h"
#include "fja_drive_link.h"
#include "fja_hal_cia402_cfg.h"
#include "fja_hal_socketcan.h"
#include "sim_cal.h"
#include "sim_loop.h"
#include "sim_params.h"
#include "sim_proto_util.h"
#include "sim_protocols.h"
#include "vdrive_cia402.h"

static const char *k_prog = "fja_vdrive";

#define HEARTBEAT_TICKS 10u /* a protocol run's HEARTBEAT period, in drive ticks */

typedef struct {
    fja_hal_sc_t sc;
    fja_hal_can_t port;
    uint8_t node;
    bool lockstep;
    bool host; /* running a protocol: the host too, so it sends HEARTBEAT */
    uint8_t watchdog_ticks;
    uint8_t delay_ticks;
    int timeout_ms;
    uint32_t tick_us;
    uint64_t next_us;         /* real time: start of the next tick */
    uint8_t seq;              /* of the ENC sent last */
    bool watchdog;            /* latched */
    uint32_t missing;         /* consecutive ticks without a valid CUR */
    sim_remote_answer_t held; /* the command applied (held between CURs) */
    uint32_t status, fault;   /* from the node's last STATUS */
    uint32_t applied_tag;     /* the tick whose CUR the plant took last (0: none) */
    uint64_t applied_tick;    /* the tick it took it in */
    /* counters */
    uint64_t ticks, cur_ok, cur_late, cur_bad, cur_dup, watchdog_trips, send_errors, foreign_enc;
    uint64_t behind_ticks; /* real time: ticks started late by more than a period */
    bool send_failing;
} vdrive_t;

static void vlog(const vdrive_t *v, const char *fmt, const char *a, uint64_t b)
{
    printf("%s: node %u: ", k_prog, (unsigned)v->node);
    printf(fmt, a, (unsigned long long)b);
    printf("\n");
    fflush(stdout);
}

static int send_frame(vdrive_t *v, const fja_hal_can_frame_t *f)
{
    int rc = v->port.api->send(v->port.ctx, f);
    /* Lock-step has no deadline: a full transmit queue is waited out
     * (up to 100 ms) rather than losing a frame the run depends on. */
    for (int tries = 0; v->lockstep && rc == FJA_ERR_HAL_FULL && tries < 1000; ++tries) {
        struct timespec ts = {.tv_sec = 0, .tv_nsec = 100000};
        nanosleep(&ts, NULL);
        rc = v->port.api->send(v->port.ctx, f);
    }
    if (rc != FJA_OK) {
        v->send_errors++;
        if (!v->send_failing) {
            vlog(v, "send failed: %s (tick %llu)",
                 rc == FJA_ERR_HAL_FULL ? "transmit queue full" : v->sc.last_error, v->ticks);
        }
        v->send_failing = true;
    } else if (v->send_failing) {
        vlog(v, "%ssending again (tick %llu)", "", v->ticks);
        v->send_failing = false;
    }
    return rc;
}

static int vd_start(void *ctx)
{
    vdrive_t *v = ctx;
    const fja_dl_start_t st = {.watchdog_ticks = v->watchdog_ticks,
                               .delay_ticks = v->delay_ticks,
                               .lockstep = v->lockstep,
                               .tick_us = (uint16_t)v->tick_us};
    fja_hal_can_frame_t f;
    const int rc = fja_dl_encode_start(v->node, &st, &f);
    if (rc != FJA_OK) {
        return rc;
    }
    v->seq = 0u;
    v->watchdog = false;
    v->missing = 0u;
    v->held = (sim_remote_answer_t){.current_a = 0.0f, .enable = true};
    v->status = 0u;
    v->fault = 0u;
    v->applied_tag = 0u;
    return send_frame(v, &f);
}

static int vd_command(void *ctx, const fja_cmd_t *cmd)
{
    vdrive_t *v = ctx;
    fja_hal_can_frame_t f;
    const int rc = fja_can_encode_cmd(v->node, cmd, &f);
    if (rc != FJA_OK) {
        fprintf(stderr, "%s: cannot encode a command: %s\n", k_prog, fja_err_name(rc));
        return rc;
    }
    return send_frame(v, &f);
}

/* One received frame.  Returns 1 when it was the CUR answering this tick. */
static int take_frame(vdrive_t *v, const fja_hal_can_frame_t *f, fja_dl_cur_t *cur)
{
    uint8_t node = 0u;
    const uint8_t kind = fja_dl_kind(f, &node);
    if (kind == FJA_DL_FN_CUR && node == v->node) {
        fja_dl_cur_t c;
        const int rc = fja_dl_decode_cur(f, v->node, &c);
        if (rc != FJA_OK) {
            v->cur_bad++;
            return 0;
        }
        if (c.seq != (v->seq & FJA_DL_CUR_SEQ_MASK)) {
            v->cur_late++;
            return 0;
        }
        *cur = c;
        return 1;
    }
    if (kind == FJA_DL_FN_ENC && node == v->node) {
        if (v->foreign_enc++ == 0u) {
            vlog(v, "%snode id conflict: another drive sends ENC frames as node %llu", "", v->node);
        }
        return 0;
    }
    fja_can_status_t st;
    uint8_t from = 0u;
    if (fja_can_decode_status(f, &from, &st) == FJA_OK && from == v->node) {
        v->status = st.status & (uint8_t)~FJA_CAN_STATUS_IDENT;
        v->fault = st.fault;
        return 0;
    }
    fja_can_error_info_t e;
    if (fja_can_decode_error(f, &from, &e) == FJA_OK && from == v->node) {
        fprintf(stderr, "%s: node %u answered with an ERROR frame: %s (function 0x%02X)\n", k_prog,
                (unsigned)from, fja_err_name(fja_can_reason_err(e.reason)), (unsigned)e.function);
        if (v->lockstep) {
            exit(CU_EXIT_ERROR_FRAME);
        }
    }
    return 0;
}

/* Apply a valid CUR (watchdog rules of fja_drive_link.h). */
static void accept_cur(vdrive_t *v, const fja_dl_cur_t *c)
{
    v->cur_ok++;
    v->missing = 0u;
    if (v->watchdog) {
        if (!c->enable) {
            v->watchdog = false;
            vlog(v, "%swatchdog fault cleared by the controller (tick %llu)", "", v->ticks);
        }
        v->held = (sim_remote_answer_t){.current_a = 0.0f, .enable = false};
        return;
    }
    v->held.current_a = c->current_a;
    v->held.enable = c->enable;
}

static void miss_tick(vdrive_t *v)
{
    if (v->watchdog) {
        return;
    }
    if (++v->missing >= v->watchdog_ticks) {
        v->watchdog = true;
        v->watchdog_trips++;
        v->held = (sim_remote_answer_t){.current_a = 0.0f, .enable = false};
        printf("%s: node %u: watchdog: no valid command for %u ticks (tick %llu): current zero, "
               "fault latched\n",
               k_prog, (unsigned)v->node, (unsigned)v->missing, (unsigned long long)v->ticks);
        fflush(stdout);
    }
}

/* The delay line's output for this tick's plant step (sim_remote_t.applied). */
static void vd_applied(void *ctx, uint32_t tag)
{
    vdrive_t *v = ctx;
    v->applied_tag = tag;
    v->applied_tick = v->ticks;
}

static int vd_tick(void *ctx, const fja_hal_encoder_t *motor, const fja_hal_encoder_t *joint,
                   sim_remote_answer_t *ans)
{
    vdrive_t *v = ctx;
    v->ticks++;
    v->seq = (uint8_t)(v->seq + 1u);
    /* The protocols set a mode once and hold it: as their host, keep the
     * node's command watchdog (100 ticks by default) fed, as the in-process
     * loop does every tick.  HEARTBEAT changes nothing else, so the run
     * stays bit-identical to the in-process one. */
    if (v->host && v->ticks % HEARTBEAT_TICKS == 1u) {
        (void)vd_command(v, &(fja_cmd_t){.kind = FJA_CMD_HEARTBEAT});
    }
    /* APPLIED: over the last tick (ticks - 1) the plant took the CUR that
     * answered tick applied_tag, from the delay line itself. */
    const uint64_t age = v->applied_tick - v->applied_tag;
    const bool applied = v->applied_tag != 0u && v->applied_tick + 1u == v->ticks &&
                         v->applied_tick >= v->applied_tag && age <= FJA_DL_AGE_MAX;
    const fja_dl_enc_t enc = {.motor_raw = motor->raw,
                              .joint_raw = (uint16_t)joint->raw,
                              .seq = v->seq,
                              .motor_valid = motor->valid,
                              .joint_valid = joint->valid,
                              .watchdog_fault = v->watchdog,
                              .applied = applied,
                              .age_ticks = applied ? (uint8_t)age : 0u};
    fja_hal_can_frame_t f;
    (void)fja_dl_encode_enc(v->node, &enc, &f);
    (void)send_frame(v, &f);

    bool got = false;
    fja_dl_cur_t cur;
    if (v->lockstep) {
        const uint64_t end = fja_hal_sc_now_us() + (uint64_t)v->timeout_ms * 1000u;
        while (!got && !cu_stopping()) {
            const uint64_t now = fja_hal_sc_now_us();
            if (now >= end) {
                fprintf(stderr,
                        "%s: node %u: watchdog: no CUR for tick %llu within %d ms: the controller "
                        "is silent\n",
                        k_prog, (unsigned)v->node, (unsigned long long)v->ticks, v->timeout_ms);
                exit(CU_EXIT_SILENT);
            }
            const int rc = cu_wait(&v->sc, &f, (int)((end - now) / 1000u) + 1);
            if (rc < 0) {
                fprintf(stderr, "%s: %s\n", k_prog, v->sc.last_error);
                exit(CU_EXIT_FAIL);
            }
            if (rc == 1 && take_frame(v, &f, &cur) == 1) {
                got = true;
            }
        }
        /* The STATUS of this tick was sent before its CUR: take what else waits. */
        while (cu_wait(&v->sc, &f, 0) == 1) {
            (void)take_frame(v, &f, &cur);
        }
    } else {
        v->next_us += v->tick_us;
        const uint64_t start = fja_hal_sc_now_us();
        if (start > v->next_us + v->tick_us) {
            /* More than a tick behind (the machine stalled us): start the
             * next tick now rather than firing a burst of ENC frames. */
            v->behind_ticks++;
            v->next_us = start;
        }
        for (;;) {
            /* Whatever waits first, then sleep until a frame or the tick's end. */
            const uint64_t now = fja_hal_sc_now_us();
            /* Poll in whole milliseconds that never pass the deadline; the
             * last fraction is slept with an absolute deadline, so ticks keep
             * their period instead of drifting by the poll's rounding. */
            const uint64_t left_us = now >= v->next_us || cu_stopping() ? 0u : v->next_us - now;
            if (left_us > 0u && left_us < 1000u) {
                const struct timespec dl = {.tv_sec = (time_t)(v->next_us / 1000000u),
                                            .tv_nsec = (long)(v->next_us % 1000000u) * 1000L};
                (void)clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &dl, NULL);
            }
            const int rc = cu_wait(&v->sc, &f, (int)(left_us / 1000u));
            if (rc == 1) {
                fja_dl_cur_t c;
                if (take_frame(v, &f, &c) == 1) {
                    if (got) {
                        v->cur_dup++; /* two controllers answer: a node id conflict */
                        if (v->cur_dup == 1u) {
                            vlog(v, "%snode id conflict: two CUR frames answer tick %llu", "",
                                 v->ticks);
                        }
                    }
                    cur = c;
                    got = true;
                }
                continue;
            }
            if (rc < 0) {
                /* The interface went down: the watchdog will act. */
                struct timespec ts = {.tv_sec = 0, .tv_nsec = 200000};
                nanosleep(&ts, NULL);
            }
            if (fja_hal_sc_now_us() >= v->next_us || cu_stopping()) {
                break;
            }
        }
    }
    /* a CUR taken while the watchdog holds zero is not applied */
    const bool takes = got && !v->watchdog;
    if (got) {
        accept_cur(v, &cur);
    } else {
        miss_tick(v);
    }
    *ans = v->held;
    if (v->watchdog) {
        *ans = (sim_remote_answer_t){.current_a = 0.0f, .enable = false};
    }
    /* This tick's CUR, labelled with its tick, goes down the delay line. */
    ans->tag = takes ? (uint32_t)v->ticks : 0u;
    ans->status = v->status;
    ans->fault = v->fault;
    return 0;
}

/* "N@S" or "N@S:silent" (silent allowed only when *silent is not NULL). */
static bool parse_at(const char *v, uint32_t hi, uint32_t *n, uint64_t *at_syncs, bool *silent)
{
    char buf[64];
    const size_t len = strlen(v);
    const char *amp = strchr(v, '@');
    if (amp == NULL || len >= sizeof buf) {
        return false;
    }
    memcpy(buf, v, len + 1u);
    buf[amp - v] = '\0';
    char *when = &buf[amp - v + 1];
    char *colon = strchr(when, ':');
    if (colon != NULL) {
        if (silent == NULL || strcmp(colon, ":silent") != 0) {
            return false;
        }
        *colon = '\0';
        *silent = true;
    }
    double s = 0.0;
    if (!cu_parse_u32(buf, 1u, hi, n) || !cu_parse_f64(when, 0.0, 1.0e6, &s)) {
        return false;
    }
    *at_syncs = (uint64_t)llround(s * 1000.0);
    return true;
}

static void print_p1(const sim_p1_row_t *row);
static void print_p3(const sim_p3_case_t *c);

/* The protocols over CiA 402 (lock-step over CAN, or in process). */
static int run_cia402_protocol(sim_params_t *prm, const char *protocol, bool in_process,
                               const char *iface, const char *cmd_iface, uint8_t node,
                               const char *drive_cfg, bool lockstep)
{
    sim_remote_t remote;
    if (prm->delay_ticks != 0u) {
        fprintf(stderr,
                "%s: --profile cia402: the delay is the drive's (1 tick), not "
                "--delay-ticks\n",
                k_prog);
        return CU_EXIT_USAGE;
    }
    if (in_process) {
        uint8_t buf[FJA_HAL_CIA402_CFG_FILE_SIZE + 1u];
        FILE *f = drive_cfg != NULL ? fopen(drive_cfg, "rb") : NULL;
        if (f == NULL) {
            fprintf(stderr,
                    "%s: --in-process --profile cia402 needs --drive-config FILE (the "
                    "node's, eds2cfg.py -o)\n",
                    k_prog);
            return CU_EXIT_USAGE;
        }
        const size_t n = fread(buf, 1u, sizeof buf, f);
        (void)fclose(f);
        fja_hal_cia402_cfg_t dcfg;
        fja_hal_cia402_cfg_err_t why = FJA_HAL_CIA402_CFG_OK;
        if (fja_hal_cia402_cfg_parse(buf, n, &dcfg, &why) != FJA_OK) {
            fprintf(stderr, "%s: --drive-config %s: refused: %s\n", k_prog, drive_cfg,
                    fja_hal_cia402_cfg_err_name(why));
            return CU_EXIT_FAIL;
        }
        /* fja_node's joint 1 with its default options */
        fja_app_cfg_t acfg;
        fja_app_cfg_default(&acfg);
        acfg.telemetry_div = 10u;
        acfg.command_timeout_ticks = 100u;
        vdrive_cia402_inproc_remote(&remote, 1u, &acfg, &dcfg);
    } else {
        if (!lockstep || iface == NULL || cmd_iface == NULL) {
            fprintf(stderr,
                    "%s: --profile cia402 --protocol needs --clock lockstep, --iface and "
                    "--command-iface (or --in-process)\n",
                    k_prog);
            return CU_EXIT_USAGE;
        }
        const int rc = vdrive_cia402_bus_remote(k_prog, iface, cmd_iface, node, 1u, &remote);
        if (rc != 0) {
            return rc;
        }
    }
    prm->remote = &remote;
    cu_catch_signals();
    int rc;
    if (strcmp(protocol, "p1") == 0) {
        static sim_p1_row_t row;
        rc = sim_p1_run_row(prm, SIM_CONTROL_FULL, &row);
        if (rc == FJA_OK) {
            print_p1(&row);
        }
    } else {
        sim_case_t cases[SIM_P3_CASES];
        (void)sim_p3_cases(prm, cases);
        static sim_p3_case_t out;
        rc = sim_p3_run_case(prm, &cases[0], &out);
        if (rc == FJA_OK) {
            print_p3(&out);
        }
    }
    if (rc != FJA_OK) {
        fprintf(stderr, "%s: the run failed (%d: %s)\n", k_prog, rc, fja_err_name(rc));
        return CU_EXIT_FAIL;
    }
    return 0;
}

static void usage(FILE *out)
{
    fputs("usage: fja_vdrive --iface IF [--node N] [--clock realtime|lockstep]\n"
          "                  [--profile drive-link|cia402]\n"
          "                  [--human grounded|free|velocity:W|position:A:F] [--duration-s S]\n"
          "                  [--watchdog-ticks N] [--delay-ticks D] [--timeout-ms T]\n"
          "                  [--tick-us US]\n"
          "                  [--protocol p1|p3 [--in-process]] [--set KEY=VALUE ...]\n"
          "  --human free     a bare output link, nothing attached (cal_link_* keys, no\n"
          "                   gravity): the bench of the joint-encoder calibration\n"
          "  --set KEY=VALUE  a simulator parameter (host_sim/sim_params.h), e.g. the joint\n"
          "                   encoder's periodic error: enc_err_hK_counts=A (K 1..8,\n"
          "                   |A| <= 50 counts) and enc_err_hK_phase_deg=P\n"
          "  --profile cia402 a CiA 402 drive in CST mode (docs/cia402.eds), node 1..127,\n"
          "                   the plant ticking once per SYNC; --human, --set and\n"
          "                   --duration-s (in SYNC ticks of 1 ms) apply; tests of a\n"
          "                   master: --product-code N, --max-current-permille N,\n"
          "                   --refuse-sdo INDEX, --cut-tpdo1 DLC@S, --fault CODE@S[:silent],\n"
          "                   --mute-heartbeat S (S in seconds of SYNCs)\n",
          out);
}

static bool parse_human(const char *s, const sim_params_t *prm, sim_human_t *h)
{
    *h = (sim_human_t){.kind = SIM_HUMAN_GROUNDED, .theta0_rad = sim_params_ground_angle_rad(prm)};
    if (strcmp(s, "grounded") == 0) {
        return true;
    }
    if (strcmp(s, "free") == 0) {
        *h = sim_cal_bench_link(prm);
        return true;
    }
    if (strncmp(s, "velocity:", 9) == 0) {
        h->kind = SIM_HUMAN_VELOCITY;
        h->theta0_rad = 0.0;
        return cu_parse_f64(s + 9, -50.0, 50.0, &h->velocity_rad_s);
    }
    if (strncmp(s, "position:", 9) == 0) {
        char a[32];
        const char *colon = strchr(s + 9, ':');
        if (colon == NULL || (size_t)(colon - (s + 9)) >= sizeof a) {
            return false;
        }
        memcpy(a, s + 9, (size_t)(colon - (s + 9)));
        a[colon - (s + 9)] = '\0';
        h->kind = SIM_HUMAN_POSITION;
        h->theta0_rad = 0.0;
        return cu_parse_f64(a, 0.0, 3.0, &h->amplitude_rad) &&
               cu_parse_f64(colon + 1, 0.0, 100.0, &h->freq_hz);
    }
    return false;
}

static void print_p1(const sim_p1_row_t *row)
{
    for (size_t i = 0; i < SIM_P1_POINTS; ++i) {
        printf("p1 %s omega %.17g tau_r %.17g\n", sim_control_name(row->control),
               row->omega_rad_s[i], row->tau_r_nm[i]);
    }
    printf("p1 %s a1 %.17g a2 %.17g a3 %.17g fault %u\n", sim_control_name(row->control), row->a1,
           row->a2, row->a3, (unsigned)row->health.fault);
}

static void print_p3(const sim_p3_case_t *c)
{
    for (size_t i = 0; i < c->n_points; ++i) {
        const sim_p3_point_t *p = &c->points[i];
        printf("p3 %s f %.17g gain_db %.17g phase_deg %.17g clipped %d\n", c->name, p->f_hz,
               p->gain_db, p->phase_deg, p->clipped ? 1 : 0);
    }
    printf("p3 %s max_gain_db_8hz %.17g max_lag_deg_8hz %.17g peak_db %.17g fault %u\n", c->name,
           c->max_gain_db_8hz, c->max_lag_deg_8hz, c->peak_db, (unsigned)c->health.fault);
}

/* Both loops (drive link, CiA 402) print from the tick: detach the log
 * first (rt_log.h); when that fails the loop still runs, with the waits. */
int main(int argc, char **argv)
{
    sim_params_t prm;
    sim_params_default(&prm);
    const char *iface = NULL;
    const char *protocol = NULL;
    const char *human_s = "grounded";
    bool in_process = false;
    double duration_s = 0.0;
    uint32_t node = 1u, wd = 3u, delay = 0u, timeout_ms = 2000u, tick_us = 1000u;
    bool lockstep = false;
    bool cia402 = false;
    vdrive_cia402_misbehave_t mis = {0};
    bool misbehave = false;
    const char *cmd_iface = NULL;
    const char *drive_cfg = NULL;
    char err[256];
    for (int i = 1; i < argc; ++i) {
        const char *a = argv[i];
        const char *val = i + 1 < argc ? argv[i + 1] : NULL;
        bool ok = true;
        if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) {
            usage(stdout);
            return 0;
        } else if (strcmp(a, "--in-process") == 0) {
            in_process = true;
            continue;
        } else if (val == NULL) {
            ok = false;
        } else if (strcmp(a, "--iface") == 0) {
            iface = val;
        } else if (strcmp(a, "--node") == 0) {
            ok = cu_parse_u32(val, 1u, 127u, &node); /* drive-link: 1..63, checked below */
        } else if (strcmp(a, "--profile") == 0) {
            ok = strcmp(val, "cia402") == 0 || strcmp(val, "drive-link") == 0;
            cia402 = strcmp(val, "cia402") == 0;
        } else if (strcmp(a, "--clock") == 0) {
            ok = strcmp(val, "lockstep") == 0 || strcmp(val, "realtime") == 0;
            lockstep = strcmp(val, "lockstep") == 0;
        } else if (strcmp(a, "--human") == 0) {
            human_s = val;
        } else if (strcmp(a, "--duration-s") == 0) {
            ok = cu_parse_f64(val, 0.0, 1.0e6, &duration_s);
        } else if (strcmp(a, "--watchdog-ticks") == 0) {
            ok = cu_parse_u32(val, 1u, 255u, &wd);
        } else if (strcmp(a, "--delay-ticks") == 0) {
            ok = cu_parse_u32(val, 0u, FJA_DL_MAX_DELAY, &delay);
        } else if (strcmp(a, "--tick-us") == 0) {
            ok = cu_parse_u32(val, FJA_DL_MIN_TICK_US, FJA_DL_MAX_TICK_US, &tick_us);
        } else if (strcmp(a, "--timeout-ms") == 0) {
            ok = cu_parse_u32(val, 1u, 600000u, &timeout_ms);
        } else if (strcmp(a, "--protocol") == 0) {
            protocol = val;
            ok = strcmp(val, "p1") == 0 || strcmp(val, "p3") == 0;
        } else if (strcmp(a, "--command-iface") == 0) {
            cmd_iface = val;
        } else if (strcmp(a, "--drive-config") == 0) {
            drive_cfg = val;
        } else if (strcmp(a, "--product-code") == 0) {
            ok = cu_parse_u32(val, 1u, UINT32_MAX, &mis.product_code);
            misbehave = true;
        } else if (strcmp(a, "--max-current-permille") == 0) {
            uint32_t v = 0u;
            ok = cu_parse_u32(val, 1u, 32767u, &v);
            mis.max_current_permille = (uint16_t)v;
            misbehave = true;
        } else if (strcmp(a, "--refuse-sdo") == 0) {
            uint32_t v = 0u;
            ok = cu_parse_u32(val, 1u, 0xFFFFu, &v);
            mis.refuse_index = (uint16_t)v;
            misbehave = true;
        } else if (strcmp(a, "--cut-tpdo1") == 0) {
            uint32_t v = 0u;
            ok = parse_at(val, 7u, &v, &mis.cut_tpdo1_at, NULL);
            mis.cut_tpdo1_dlc = (uint8_t)v;
            misbehave = true;
        } else if (strcmp(a, "--fault") == 0) {
            uint32_t v = 0u;
            ok = parse_at(val, 0xFFFFu, &v, &mis.fault_at, &mis.fault_silent);
            mis.fault_code = (uint16_t)v;
            misbehave = true;
        } else if (strcmp(a, "--mute-heartbeat") == 0) {
            double sec = 0.0;
            ok = cu_parse_f64(val, 0.001, 1.0e6, &sec);
            mis.mute_heartbeat_at = (uint64_t)llround(sec * 1000.0);
            misbehave = true;
        } else if (strcmp(a, "--set") == 0) {
            char key[64];
            const char *eq = strchr(val, '=');
            ok = eq != NULL && (size_t)(eq - val) < sizeof key;
            if (ok) {
                memcpy(key, val, (size_t)(eq - val));
                key[eq - val] = '\0';
                if (sim_params_set(&prm, key, eq + 1, err, sizeof err) != FJA_OK) {
                    fprintf(stderr, "%s: %s\n", k_prog, err);
                    return CU_EXIT_USAGE;
                }
            }
        } else {
            ok = false;
        }
        if (!ok) {
            fprintf(stderr, "%s: bad or incomplete option '%s%s%s'\n", k_prog, a,
                    val != NULL ? " " : "", val != NULL ? val : "");
            usage(stderr);
            return CU_EXIT_USAGE;
        }
        ++i;
    }
    prm.delay_ticks = delay;
    if (sim_params_validate(&prm, err, sizeof err) != FJA_OK) {
        fprintf(stderr, "%s: %s\n", k_prog, err);
        return CU_EXIT_USAGE;
    }
    if (cia402) {
        sim_human_t h;
        if (protocol != NULL) {
            return run_cia402_protocol(&prm, protocol, in_process, iface, cmd_iface, (uint8_t)node,
                                       drive_cfg, lockstep);
        }
        if (in_process) {
            fprintf(stderr, "%s: --in-process needs --protocol\n", k_prog);
            return CU_EXIT_USAGE;
        }
        if (lockstep || wd != 3u || delay != 0u || tick_us != 1000u || timeout_ms != 2000u) {
            fprintf(stderr,
                    "%s: --clock, --watchdog-ticks, --delay-ticks, --tick-us and "
                    "--timeout-ms are drive-link options (cia402 ticks on SYNC)\n",
                    k_prog);
            return CU_EXIT_USAGE;
        }
        if (iface == NULL || !parse_human(human_s, &prm, &h)) {
            fprintf(stderr, "%s: %s\n", k_prog,
                    iface == NULL ? "--iface is required" : "bad --human");
            return CU_EXIT_USAGE;
        }
        (void)cu_realtime(k_prog, 0u); /* as the drive link's, below */
        cu_catch_signals();
        return vdrive_cia402_run(k_prog, iface, (uint8_t)node, &prm, &h,
                                 (uint64_t)llround(duration_s * 1000.0), &mis);
    }
    if (misbehave) {
        fprintf(stderr,
                "%s: --product-code, --max-current-permille, --refuse-sdo, --cut-tpdo1, --fault "
                "and --mute-heartbeat need --profile cia402\n",
                k_prog);
        return CU_EXIT_USAGE;
    }
    if (node > 63u) {
        fprintf(stderr, "%s: --node %u: the drive link has nodes 1..63\n", k_prog, (unsigned)node);
        return CU_EXIT_USAGE;
    }
    if (protocol != NULL && !lockstep && !in_process) {
        fprintf(stderr, "%s: --protocol needs --clock lockstep (or --in-process)\n", k_prog);
        return CU_EXIT_USAGE;
    }

    static vdrive_t v;
    sim_remote_t remote = {.start = vd_start,
                           .command = vd_command,
                           .tick = vd_tick,
                           .applied = vd_applied,
                           .ctx = &v};
    if (!in_process) {
        if (iface == NULL) {
            fprintf(stderr, "%s: --iface is required\n", k_prog);
            usage(stderr);
            return CU_EXIT_USAGE;
        }
        const int rc = cu_open(&v.sc, iface, k_prog);
        if (rc != 0) {
            return rc;
        }
        v.port = fja_hal_sc_port(&v.sc);
        v.node = (uint8_t)node;
        v.lockstep = lockstep;
        v.watchdog_ticks = (uint8_t)wd;
        /* START declares the delay the plant applies: --delay-ticks and a
         * declared ctrl.design.delay_ticks (--set) alike */
        v.delay_ticks = (uint8_t)(delay + sim_params_declared_delay(&prm));
        v.timeout_ms = (int)timeout_ms;
        v.tick_us = tick_us;
        v.host = protocol != NULL;
        prm.remote = &remote;
        /* Neither a message from the tick loop waiting on the log file nor
         * a page fault may make an ENC frame late (rt_log.h); the priority
         * is the caller's (chrt), as a drive's own would be. */
        (void)cu_realtime(k_prog, 0u);
    }
    cu_catch_signals();

    if (protocol != NULL) {
        int rc;
        if (strcmp(protocol, "p1") == 0) {
            static sim_p1_row_t row;
            rc = sim_p1_run_row(&prm, SIM_CONTROL_FULL, &row);
            if (rc == FJA_OK) {
                print_p1(&row);
            }
        } else {
            sim_case_t cases[SIM_P3_CASES];
            (void)sim_p3_cases(&prm, cases);
            static sim_p3_case_t out;
            rc = sim_p3_run_case(&prm, &cases[0], &out);
            if (rc == FJA_OK) {
                print_p3(&out);
            }
        }
        if (rc != FJA_OK) {
            fprintf(stderr, "%s: the run failed (%d: %s)\n", k_prog, rc, fja_err_name(rc));
            return CU_EXIT_FAIL;
        }
        printf("vdrive ticks %llu cur_late %llu cur_bad %llu\n", (unsigned long long)v.ticks,
               (unsigned long long)v.cur_late, (unsigned long long)v.cur_bad);
        return 0;
    }

    /* Free run: the drive alone; commands come from the bus (fja_can). */
    sim_human_t human;
    if (!parse_human(human_s, &prm, &human)) {
        fprintf(stderr, "%s: bad --human '%s'\n", k_prog, human_s);
        return CU_EXIT_USAGE;
    }
    static sim_loop_t loop;
    v.next_us = fja_hal_sc_now_us();
    if (sim_loop_init(&loop, &prm, &human) != FJA_OK) {
        fprintf(stderr, "%s: cannot start the drive (START not sent: %s)\n", k_prog,
                v.sc.last_error);
        return CU_EXIT_FAIL;
    }
    sim_start_steady_motion(&loop, SIM_CONTROL_FULL, sim_plant_source_theta_rad(&human, 0.0),
                            sim_plant_source_omega_rad_s(&human, 0.0));
    printf("%s: node %u on %s, %s clock, tick %u us, watchdog %u ticks, delay %u ticks\n", k_prog,
           (unsigned)node, iface, lockstep ? "lock-step" : "real-time", (unsigned)tick_us,
           (unsigned)wd, (unsigned)v.delay_ticks);
    fflush(stdout);
    v.next_us = fja_hal_sc_now_us();
    const uint64_t n_ticks = (uint64_t)llround(duration_s * 1000.0);
    sim_sample_t s;
    while (!cu_stopping() && (n_ticks == 0u || loop.ticks < n_ticks)) {
        sim_loop_tick(&loop, &s);
    }
    printf("vdrive node %u ticks %llu behind_ticks %llu cur_ok %llu cur_late %llu cur_bad %llu "
           "cur_dup %llu watchdog_trips %llu watchdog %d send_errors %llu applied_current_a %.6g "
           "tau_a_nm %.6g\n",
           (unsigned)node, (unsigned long long)v.ticks, (unsigned long long)v.behind_ticks,
           (unsigned long long)v.cur_ok, (unsigned long long)v.cur_late,
           (unsigned long long)v.cur_bad, (unsigned long long)v.cur_dup,
           (unsigned long long)v.watchdog_trips, v.watchdog ? 1 : 0,
           (unsigned long long)v.send_errors, (double)fja_hal_sim_applied_current(&loop.backend),
           s.tau_a_nm);
    fja_hal_sc_close(&v.sc);
    return 0;
}
