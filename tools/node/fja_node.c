// SPDX-License-Identifier: Apache-2.0
/*
 * fja_node.c - the application as a Linux process: one or more joints,
 * each with its own dual-encoder drive on the drive link and its own node
 * id, on one SocketCAN interface.
 *
 *   fja_node --iface can0 [--joint N ...] [--telemetry-div N] [--state-div N]
 *            [--state-reply 0|1] [--command-timeout-ticks N] [--timeout-ticks N] [--duration-s S]
 *            [--rt-priority P] [--flash FILE] [--params FILE ...]
 *            [--drive cia402:IFACE:NODE ...] [--drive-config FILE ...] [--drive-lockstep]
 *            [--drive-window-us US] [--drive-sync producer|consumer]
 *
 * CiA 402 drives (--drive cia402:IFACE:NODE, one per --joint, in the same
 * order; then every joint has one): the joint is served by a CANopen drive
 * of node id NODE (1..127) in cyclic synchronous torque mode on interface
 * IFACE (hal/cia402, docs/cia402.md).  This program serves each drive on a
 * socket of its own; IFACE may be --iface's: the identifier plan
 * (docs/can-protocol.md) lets the command protocol share a bus with CANopen
 * devices, SYNC is not a command.  --drive-sync producer (the default): this
 * program is the time master of each drive bus, so the drives' interfaces
 * differ from each other (one SYNC producer per bus): every 1 ms (absolute
 * deadlines, clock_nanosleep TIMER_ABSTIME) it sends SYNC on each drive bus,
 * waits up to 500 us (--drive-window-us, 100..900) for the TPDOs of that
 * SYNC, steps each joint and sends its RPDO.  --drive-sync consumer: another
 * node of the bus (one joint) produces SYNC; each SYNC received is a tick:
 * this program waits up to --drive-window-us after it for the drive's TPDOs,
 * steps the joint and sends its RPDO; its own 1 ms clock runs the timers,
 * and a SYNC missing for 3 periods latches the drive fault "SYNC lost" (zero
 * command; the joint then steps every 1 ms without a reading until SYNC comes
 * back).  Either way it sends NMT commands only to its own drives, by node id,
 * never to all nodes.  A producer that receives a SYNC counts it
 * (syncs_foreign at exit: a second producer on the bus).  At start each drive
 * is reset, its identity checked and it is configured by SDO; a failure is named and ends the
 * program (exit 1).  A latched drive fault is printed with its cause; CLEAR_FAULT clears it.
 * --drive-config FILE (one per --drive, in the same order, or none) gives a drive's configuration
 * from its EDS: the binary form tools/canopen/eds2cfg.py writes (fja_hal_cia402_cfg.h), checked
 * (length, magic, version, size, CRC, mapping, ranges), its node id that of --drive and its SYNC
 * period this program's tick; a refusal names the file and the reason and ends the program (exit 1)
 * before any bus is opened.  Without it the configuration is that of the virtual drive (fja_vdrive
 * --profile cia402: identity 0/0x402/0x10000, 0x6076 181 mN m, 0.0603 N m/A, 4096 counts x 100:1
 * motor, 16384 counts joint, heartbeat 10 ms watched at 30 ms, statusword keep-alive 100 ms);
 * --timeout-ticks does not apply.  --drive-lockstep (tests: fja_vdrive --profile cia402
 * --clock lockstep --protocol ...) takes the time from the drives instead
 * of the clock: each cycle sends SYNC, waits for every drive's TPDO1 (10 s at
 * most, room for the next run's drive to start on a loaded machine), takes the commands the host
 * sent before it, steps and sends the RPDOs, and the next cycle follows at once; the supervision
 * timers run on wall time; a drive's boot-up frame restarts its joint afresh (a new run of a
 * protocol), configuration included.
 *
 * Command watchdog: on by default, 100 ticks (the application's default):
 * a host keeps a mode alive with HEARTBEAT (fja_can heartbeat), and a
 * torque or impedance command followed by silence latches the WATCHDOG
 * fault (code 6: zero current, FAULT frame).  --command-timeout-ticks 0
 * turns it off, explicitly: the program says so and every STATUS carries
 * WARN.
 *
 * Parameter store (--flash FILE): each joint's configuration is stored in FILE
 * as the firmware stores it in flash (fja_params.h: A/B records, CRC,
 * newest valid wins), FILE behaving as a flash (file_flash.h: page erase,
 * word program, fsync); joint N uses pages 2N and 2N + 1.  At start the
 * newest valid record is loaded; without one the joint runs on the
 * defaults (with --telemetry-div, --state-div, --state-reply and
 * --command-timeout-ticks applied) and
 * latches the PARAMS fault until CLEAR_FAULT.  A stored record is used as
 * stored (those options then apply to the defaults only), except its
 * node id, which --joint gives.  PARAM_READ / WRITE / SAVE over CAN
 * (fja_can params) work on it; a save runs between steps, only with the
 * joint DISABLED, and takes effect at the next start of this program.
 * Without --flash the PARAM_* commands other than the counters' reads
 * are refused (no store).
 *
 * Parameter files (--params FILE: one for every joint, or one per --joint
 * in order): `name = value` lines of the parameter names
 * (docs/parameters.md; fja_can params dump, fja_ident_fit --out and
 * fja_can calibrate --out write them; old names load with a warning),
 * applied at start to the joint's configuration (the stored record, or the
 * defaults) as PARAM_WRITEs would be: each value through fja_params_set's
 * checks of its field, then the whole configuration through
 * fja_app_check_cfg.  A value or a configuration refused ends the program
 * (exit 1) before any bus is opened, naming the file, the parameter and the
 * reason.  The values are in effect from the first tick; they are stored
 * only by a PARAM_SAVE (with --flash).  --params given a flash image (a NUL
 * or a byte above 0x7F in its first 4 KiB) is taken as --flash, with a
 * warning: that spelling is deprecated.
 *
 * Each joint's tick starts when its drive's ENC frame arrives: the frame is
 * read, fja_app_step runs (commands that arrived before it are applied in
 * its step 3), and the CUR answer goes out.  A drive that has sent no ENC
 * for --timeout-ticks ticks (default 2; ticks of the period its START
 * declared, 1 ms on a real drive) is a fault: the joint
 * steps without a reading, so the application latches its sensor fault
 * (zero current, fault output), and keeps stepping every tick (STATUS keeps
 * reporting) until frames come back.  A drive that declared the lock-step
 * clock in its START frame waits for the controller, so its deadline is
 * off.  An ENC that arrives before the previous one was answered is an
 * overrun, counted and reported at exit.  A CUR the bus refuses (transmit
 * queue full) is sent again, unchanged, 500 us after each refusal until the
 * bus takes it, a newer ENC or a START comes (the old answer is then
 * dropped, never sent late), or 200 retries are spent
 * (fja_hal_drive.h); every refusal is counted (cur_send_errors), and the
 * exit line gives cur_retried and cur_dropped.
 *
 * Frames for a joint's node id or the broadcast id that are not drive
 * link frames go to that joint's receive ring (node_joint.h: an
 * acceptance filter); the application takes its commands from there and
 * stays silent on the rest.
 * GET_VERSION (fja_can_version.h) is answered here.  Data frames (not
 * remote requests) on one of a joint's transmit identifiers (FAULT, ERROR,
 * STATUS, IDENT_LOG, VERSION, PARAM_VALUE, STATE of its node id, or a CUR
 * for its drive) that differ from what this process last sent there, 3 on
 * one identifier within 100 ticks of each other, are a node id conflict:
 * the joint latches the NODE_CONFLICT fault while such frames keep coming
 * (node_joint.h) and the message names it.  A single such frame is not.
 *
 * Real time: SCHED_FIFO at --rt-priority (default 80) and mlockall when
 * permitted; it says which it got.  The bus state is checked every 100 ms
 * and every change is reported (bus-off, error-passive, interface down).
 *
 * Exit: 0 after --duration-s or SIGINT/SIGTERM, 2 usage, 3 no such
 * interface, 4 interface down, 1 other failure.
 */
#define _GNU_SOURCE

#include <errno.h>
#include <poll.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "can_util.h"
#include "rt_log.h"
#include "fja_app.h"
#include "fja_can_cli.h"
#include "fja_can_proto.h"
#include "fja_can_version.h"
#include "fja_drive_link.h"
#include "fja_co_emcy.h"
#include "fja_co_nmt.h"
#include "fja_hal_cia402.h"
#include "fja_hal_cia402_cfg.h"
#include "fja_hal_socketcan.h"
#include "fja_params.h"
#include "file_flash.h"
#include "node_joint.h"

#define MAX_JOINTS   8
#define TICK_US      1000u
#define PARAMS_PAGE  1024u /* bytes per page of the parameter file (a record is 216) */
#define PARAMS_PAGES 128u  /* two per node id 0..63 */
/* A CUR the bus refused is sent again this long after each refusal (the
 * transmit queue drains meanwhile), FJA_HAL_DRIVE_CUR_RETRIES times at most:
 * within the 1 ms tick of a real-time drive, and for 100 ms at least to a
 * lock-step drive (which waits 2 s). */
#define CUR_RETRY_US 500u

static const char *k_prog = "fja_node";
/* --drive-window-us: how long after SYNC a cycle's TPDO1 is waited for */
static uint32_t g_drive_window_us = TICK_US / 2u;

static void usage(FILE *out)
{
    fputs("usage: fja_node --iface IF [--joint N ...] [--telemetry-div N] [--state-div N]\n"
          "                [--state-reply 0|1] [--command-timeout-ticks N] [--timeout-ticks N] "
          "[--duration-s S]\n"
          "                [--rt-priority P] [--flash FILE] [--params FILE ...]\n"
          "                [--drive cia402:IFACE:NODE ...] [--drive-config FILE ...]\n"
          "                [--drive-lockstep] [--drive-window-us US]\n"
          "                [--drive-sync producer|consumer]\n"
          "  --state-div N              STATE frame every N ticks (default 0 = off)\n"
          "  --state-reply 0|1          STATE after each SET_TORQUE / SET_IMPEDANCE (default 0)\n"
          "  --command-timeout-ticks N  command watchdog (default 100; 0 = off, STATUS WARN)\n"
          "  --flash FILE               parameter store (flash image) in FILE (created erased\n"
          "                             if missing)\n"
          "  --params FILE              parameter file (name = value lines) applied at start,\n"
          "                             checked as PARAM_WRITEs; one for all, or one per --joint\n"
          "  --drive cia402:IFACE:NODE  the joint's drive: CiA 402 node NODE on IFACE (one per\n"
          "                             --joint, in order; IFACE may be --iface's)\n"
          "  --drive-config FILE        that drive's configuration from its EDS (eds2cfg.py -o;\n"
          "                             one per --drive, in order)\n"
          "  --drive-lockstep           each cycle waits for the drives' TPDO1 (tests)\n"
          "  --drive-window-us US       wait for a cycle's TPDO1 this long after SYNC\n"
          "                             (100..900, default 500)\n"
          "  --drive-sync producer|consumer  this program sends SYNC on each drive bus (default),\n"
          "                             or ticks on the SYNC another node sends\n",
          out);
}

/* The drive's declared tick period (1 ms until its START says otherwise). */
static uint64_t tick_of(const node_joint_t *j)
{
    return j->drv.start.tick_us != 0u ? j->drv.start.tick_us : TICK_US;
}

static void answer_version(fja_hal_can_t bus, node_joint_t *j, const fja_hal_can_frame_t *f)
{
    if (!fja_can_is_get_version(f, j->node)) {
        return;
    }
    const fja_can_version_t v = {.major = FJA_VERSION_MAJOR,
                                 .minor = FJA_VERSION_MINOR,
                                 .patch = FJA_VERSION_PATCH,
                                 .link_version = fja_dl_version_reported(j->drv.started)};
    fja_hal_can_frame_t out;
    if (fja_can_encode_version(j->node, &v, &out) == FJA_OK) {
        (void)bus.api->send(bus.ctx, &out);
        node_joint_sent(j, &out);
    }
}

/* --drive cia402:IFACE:NODE */
typedef struct {
    char iface[32];
    uint32_t node;
} drive_spec_t;

static bool parse_drive(const char *v, drive_spec_t *d)
{
    static const char k_kind[] = "cia402:";
    if (strncmp(v, k_kind, sizeof k_kind - 1u) != 0) {
        return false;
    }
    const char *name = v + sizeof k_kind - 1u;
    const char *colon = strrchr(name, ':');
    if (colon == NULL || colon == name || (size_t)(colon - name) >= sizeof d->iface) {
        return false;
    }
    memcpy(d->iface, name, (size_t)(colon - name));
    d->iface[colon - name] = '\0';
    return cu_parse_u32(colon + 1, 1u, 127u, &d->node);
}

/* The virtual drive's configuration (fja_vdrive --profile cia402). */
static void drive_cfg_default(fja_hal_cia402_cfg_t *c, uint32_t node)
{
    *c = (fja_hal_cia402_cfg_t){.node_id = (uint8_t)node,
                                .vendor_id = 0x00000000u,
                                .product_code = 0x00000402u,
                                .revision = 0x00010000u,
                                .motor_cpr = 4096u,
                                .motor_sign = 1,
                                .joint_cpr = 16384u,
                                .joint_sign = 1,
                                .gear_ratio = 100.0f,
                                .rated_torque_mnm = 181u,
                                .torque_constant_nm_per_a = 0.0603f,
                                .max_torque_permille = 3000u,
                                .sync_period_us = TICK_US,
                                .heartbeat_producer_ms = 10u,
                                .heartbeat_consumer_ms = 30u,
                                .status_event_ms = 100u,
                                .sdo_timeout_ms = 100u,
                                .boot_timeout_ms = 1000u,
                                .transition_timeout_ms = 100u};
}

/* A drive's configuration from the file eds2cfg.py wrote; 0, or a message and CU_EXIT_FAIL. */
static int drive_cfg_file(const char *path, uint32_t node, fja_hal_cia402_cfg_t *c)
{
    uint8_t buf[FJA_HAL_CIA402_CFG_FILE_SIZE + 1u];
    FILE *f = fopen(path, "rb");
    if (f == NULL) {
        fprintf(stderr, "%s: --drive-config %s: %s\n", k_prog, path, strerror(errno));
        return CU_EXIT_FAIL;
    }
    const size_t n = fread(buf, 1u, sizeof buf, f);
    const bool read_error = ferror(f) != 0;
    (void)fclose(f);
    if (read_error) {
        fprintf(stderr, "%s: --drive-config %s: read error\n", k_prog, path);
        return CU_EXIT_FAIL;
    }
    fja_hal_cia402_cfg_err_t why = FJA_HAL_CIA402_CFG_OK;
    fja_hal_cia402_cfg_t parsed;
    if (fja_hal_cia402_cfg_parse(buf, n, &parsed, &why) != FJA_OK) {
        fprintf(stderr, "%s: --drive-config %s: refused: %s\n", k_prog, path,
                fja_hal_cia402_cfg_err_name(why));
        return CU_EXIT_FAIL;
    }
    if (parsed.node_id != node) {
        fprintf(stderr,
                "%s: --drive-config %s: refused: it configures drive node %u, --drive gives %u\n",
                k_prog, path, (unsigned)parsed.node_id, (unsigned)node);
        return CU_EXIT_FAIL;
    }
    if (parsed.sync_period_us != TICK_US) {
        fprintf(stderr,
                "%s: --drive-config %s: refused: SYNC period %u us, this program ticks every "
                "%u us\n",
                k_prog, path, (unsigned)parsed.sync_period_us, (unsigned)TICK_US);
        return CU_EXIT_FAIL;
    }
    *c = parsed;
    printf("%s: drive %u: configuration from %s: identity 0x%08X/0x%08X/0x%08X, rated torque "
           "%u mN m\n",
           k_prog, (unsigned)node, path, (unsigned)c->vendor_id, (unsigned)c->product_code,
           (unsigned)c->revision, (unsigned)c->rated_torque_mnm);
    return 0;
}

static void sleep_until_us(uint64_t t_us)
{
    const struct timespec ts = {.tv_sec = (time_t)(t_us / 1000000u),
                                .tv_nsec = (long)(t_us % 1000000u) * 1000L};
    while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, NULL) == EINTR && !cu_stopping()) {
    }
}

/* The drive bus's waiting frames to joint j; true when one was a SYNC that
 * opened a consumer's cycle. */
static bool drain_drive(fja_hal_sc_t *dsc, node_joint_t *j)
{
    const fja_hal_can_t port = fja_hal_sc_port(dsc);
    fja_hal_can_frame_t f;
    bool sync = false;
    while (port.api->receive(port.ctx, &f) == FJA_OK) {
        sync = node_joint_drive_frame(j, &f) || sync;
    }
    return sync;
}

/* Whether every running drive has sent TPDO1 of this SYNC (an event-driven
 * TPDO2 of the same SYNC comes before it). */
static bool all_tpdos(const node_joint_t *joints, size_t n)
{
    for (size_t k = 0; k < n; ++k) {
        const fja_hal_cia402_t *c = &joints[k].cia;
        if (c->phase == FJA_HAL_CIA402_RUNNING && c->cycle_open && !c->got_tpdo1 && !c->bad_tpdo) {
            return false;
        }
    }
    return true;
}

/* Sleep until a frame on one of the n drive buses (or on cmd, when not NULL:
 * the command bus) or for dt_us at most. */
static void poll_buses(fja_hal_sc_t *drive_sc, size_t n, fja_hal_sc_t *cmd, uint64_t dt_us)
{
    struct pollfd p[MAX_JOINTS + 1];
    for (size_t k = 0; k < n; ++k) {
        p[k] = (struct pollfd){.fd = fja_hal_sc_fd(&drive_sc[k]), .events = POLLIN};
    }
    nfds_t np = (nfds_t)n;
    if (cmd != NULL) {
        p[np++] = (struct pollfd){.fd = fja_hal_sc_fd(cmd), .events = POLLIN};
    }
    const struct timespec ts = {.tv_sec = (time_t)(dt_us / 1000000u),
                                .tv_nsec = (long)(dt_us % 1000000u) * 1000L};
    (void)ppoll(p, np, &ts, NULL);
}

/* The TPDOs of the SYNC just sent or seen: the drive buses' frames to their
 * joints until every running drive's TPDO1 is in, or until wait_end. */
static void wait_tpdos(fja_hal_sc_t *drive_sc, node_joint_t *joints, size_t n, uint64_t wait_end)
{
    for (;;) {
        for (size_t k = 0; k < n; ++k) {
            (void)drain_drive(&drive_sc[k], &joints[k]);
        }
        const uint64_t now = fja_hal_sc_now_us();
        if (all_tpdos(joints, n) || now >= wait_end) {
            return;
        }
        poll_buses(drive_sc, n, NULL, wait_end - now);
    }
}

static void report_fault(const node_joint_t *j, const fja_hal_cia402_fault_t *f)
{
    printf("%s: joint %u: drive %u fault: %s", k_prog, (unsigned)j->node,
           (unsigned)j->cia.cfg.node_id, fja_hal_cia402_fault_name(f->cause));
    if (f->cause == FJA_HAL_CIA402_FAULT_EMCY) {
        printf(" 0x%04X (%s), error register 0x%02X", (unsigned)f->emcy_code,
               fja_co_emcy_name(f->emcy_code), (unsigned)f->emcy_register);
    } else if (f->cause == FJA_HAL_CIA402_FAULT_NMT_STATE) {
        printf(" (%s)", fja_co_nmt_state_name(f->nmt));
    } else if (f->cause == FJA_HAL_CIA402_FAULT_DRIVE_STATE) {
        printf(" (%s)", fja_co_402_fault_name(f->sm_fault));
    } else if (f->cause == FJA_HAL_CIA402_FAULT_SYNC_LOST) {
        printf(" (none for %u ms, after %u SYNCs)", (unsigned)j->cia.sync_rx.since_ms,
               (unsigned)j->cia.syncs);
    }
    printf(": current zero until CLEAR_FAULT\n");
}

static void report_start_error(const node_joint_t *j)
{
    const fja_hal_cia402_error_t e = fja_hal_cia402_error(&j->cia);
    fprintf(stderr, "%s: joint %u: drive %u start-up failed: %s", k_prog, (unsigned)j->node,
            (unsigned)j->cia.cfg.node_id, fja_hal_cia402_error_name(e.err));
    if (e.index != 0u) {
        fprintf(stderr, " at 0x%04X:%u", (unsigned)e.index, (unsigned)e.subindex);
    }
    if (e.err == FJA_HAL_CIA402_ERR_SDO) {
        fprintf(stderr, ": abort 0x%08X (%s), %s", (unsigned)e.abort_code,
                fja_co_sdo_abort_name(e.abort_code), fja_err_name(e.result));
    } else if (e.err == FJA_HAL_CIA402_ERR_IDENTITY || e.err == FJA_HAL_CIA402_ERR_MODE ||
               e.err == FJA_HAL_CIA402_ERR_RATED_TORQUE) {
        fprintf(stderr, ": expected 0x%08X, read 0x%08X", (unsigned)e.expected, (unsigned)e.got);
    } else if (e.err == FJA_HAL_CIA402_ERR_SEND) {
        fprintf(stderr, ": %s", fja_err_name(e.result));
    }
    fprintf(stderr, "\n");
}

/* Carry the command bus's waiting frames to every joint, printing a node id
 * conflict when conflicts is true; the count of frames. */
static uint64_t drain_commands(fja_hal_can_t bus, node_joint_t *joints, size_t n, uint64_t now,
                               bool conflicts)
{
    uint64_t frames = 0;
    fja_hal_can_frame_t f;
    while (bus.api->receive(bus.ctx, &f) == FJA_OK) {
        frames++;
        for (size_t k = 0; k < n; ++k) {
            answer_version(bus, &joints[k], &f);
            if (node_joint_frame(&joints[k], &f, now) == NODE_JOINT_CONFLICT && conflicts) {
                printf("%s: joint %u: node id conflict: another controller uses node id %u "
                       "(frame 0x%03X)\n",
                       k_prog, (unsigned)joints[k].node, (unsigned)joints[k].node, (unsigned)f.id);
            }
        }
    }
    return frames;
}

/* After a joint's step or timers: report what changed (the phase, the drive's
 * fault, a parameter save).  -1 when the start-up failed. */
static int report_changes(node_joint_t *j, fja_hal_cia402_phase_t ph, fja_hal_cia402_phase_t *phase,
                          fja_hal_cia402_fault_cause_t *fault, fja_params_store_t *store,
                          file_flash_t *pfile)
{
    if (ph != *phase) {
        *phase = ph;
        if (ph == FJA_HAL_CIA402_RUNNING) {
            printf("%s: joint %u: drive %u configured (identity checked, CST, PDOs "
                   "synchronous) and started\n",
                   k_prog, (unsigned)j->node, (unsigned)j->cia.cfg.node_id);
        } else if (ph == FJA_HAL_CIA402_FAILED) {
            report_start_error(j);
            return -1;
        }
    }
    const fja_hal_cia402_fault_t fl = fja_hal_cia402_fault(&j->cia);
    if (fl.cause != *fault) {
        if (fl.cause != FJA_HAL_CIA402_FAULT_NONE) {
            report_fault(j, &fl);
        } else {
            printf("%s: joint %u: drive fault cleared\n", k_prog, (unsigned)j->node);
        }
        *fault = fl.cause;
    }
    const uint32_t seq = store->seq;
    pfile->last_error[0] = '\0';
    if (fja_app_service(&j->app)) {
        printf("%s: joint %u: parameter save %s\n", k_prog, (unsigned)j->node,
               store->seq != seq ? "stored (in effect at the next start)" : "refused or failed");
    }
    return 0;
}

/* What the CiA 402 loops last reported of each joint (report_changes). */
typedef struct {
    fja_hal_cia402_phase_t phase[MAX_JOINTS];
    fja_hal_cia402_fault_cause_t fault[MAX_JOINTS];
} reported_t;

static void reported_init(reported_t *r, const node_joint_t *joints, size_t n)
{
    for (size_t k = 0; k < n; ++k) {
        r->phase[k] = fja_hal_cia402_phase(&joints[k].cia);
        r->fault[k] = FJA_HAL_CIA402_FAULT_NONE;
    }
}

/* Every joint's step, RPDO and timers (node_joint_cia402_finish), or its
 * timers alone when idle (node_joint_cia402_idle), elapsed_ms on; then what
 * changed reported.  -1 when a start-up failed. */
static int finish_joints(node_joint_t *joints, size_t n, bool idle, uint32_t elapsed_ms,
                         reported_t *r, fja_params_store_t *stores, file_flash_t *pfile)
{
    for (size_t k = 0; k < n; ++k) {
        const fja_hal_cia402_phase_t ph = idle ? node_joint_cia402_idle(&joints[k], elapsed_ms)
                                               : node_joint_cia402_finish(&joints[k], elapsed_ms);
        if (report_changes(&joints[k], ph, &r->phase[k], &r->fault[k], &stores[k], pfile) != 0) {
            return -1;
        }
    }
    return 0;
}

/* The counters at exit, one line per joint, then its SYNC figures. */
static void print_counters(const node_joint_t *joints, size_t n)
{
    for (size_t k = 0; k < n; ++k) {
        const node_joint_t *j = &joints[k];
        const fja_hal_cia402_t *c = &j->cia;
        const fja_app_telemetry_t *t = fja_app_telemetry(&j->app);
        printf("node joint %u drive %u steps %llu syncs %u rpdos %u tpdo_bad %u cycles_invalid "
               "%u emcys %u send_errors %u mode %d fault 0x%02X drive_fault %s\n",
               (unsigned)j->node, (unsigned)c->cfg.node_id, (unsigned long long)j->steps,
               (unsigned)c->syncs, (unsigned)c->rpdos, (unsigned)c->tpdo_bad,
               (unsigned)c->cycles_invalid, (unsigned)c->emcys, (unsigned)c->send_errors,
               (int)t->ctrl.mode, (unsigned)t->ctrl.fault,
               fja_hal_cia402_fault_name(c->fault.cause));
        printf("node joint %u drive %u sync %s sync_overruns %u sync_bad %u syncs_foreign %u "
               "missed_steps %llu\n",
               (unsigned)j->node, (unsigned)c->cfg.node_id,
               c->cfg.sync_consumer ? "consumer" : "producer", (unsigned)c->sync_overruns,
               (unsigned)c->sync_bad, (unsigned)c->syncs_foreign,
               (unsigned long long)j->deadline_steps);
    }
}

/* --drive-lockstep: the cycle waits for the drives instead of the clock (see
 * the header comment).  Joint k restarts when its drive reboots. */
static int run_cia402_lockstep(fja_hal_can_t bus, fja_hal_sc_t *drive_sc, node_joint_t *joints,
                               const fja_app_cfg_t *cfgs, const fja_hal_cia402_cfg_t *dcfgs,
                               size_t n, double duration_s)
{
    const uint64_t t0 = fja_hal_sc_now_us();
    uint64_t last = t0, cycles = 0, restarts = 0, waits_timed_out = 0;
    while (!cu_stopping() &&
           (duration_s <= 0.0 || fja_hal_sc_now_us() - t0 < (uint64_t)(duration_s * 1e6))) {
        bool all_running = true;
        for (size_t k = 0; k < n; ++k) {
            all_running =
                all_running && fja_hal_cia402_phase(&joints[k].cia) == FJA_HAL_CIA402_RUNNING;
        }
        if (all_running) {
            for (size_t k = 0; k < n; ++k) {
                /* the latch time: the joint's own ticks, as the in-process run counts them */
                (void)node_joint_cia402_sync(&joints[k], (joints[k].drive_ticks + 1u) * TICK_US);
            }
        }
        /* the cycle's TPDO1 of every drive (or, starting, any frame), 10 s at most:
         * between two runs the next drive process must start (exec) within it */
        const uint64_t wait_end = fja_hal_sc_now_us() + (all_running ? 10000000u : 1000u);
        for (;;) {
            for (size_t k = 0; k < n; ++k) {
                (void)drain_drive(&drive_sc[k], &joints[k]);
            }
            const uint64_t now = fja_hal_sc_now_us();
            bool reboot = false;
            for (size_t k = 0; k < n; ++k) {
                reboot = reboot ||
                         fja_hal_cia402_fault(&joints[k].cia).cause == FJA_HAL_CIA402_FAULT_REBOOT;
            }
            if (cu_stopping()) {
                break; /* a signal ends the run: not a wait timed out */
            }
            if ((all_running && all_tpdos(joints, n)) || now >= wait_end || reboot) {
                waits_timed_out +=
                    all_running && now >= wait_end && !all_tpdos(joints, n) ? 1u : 0u;
                break;
            }
            poll_buses(drive_sc, n, NULL, wait_end - now);
        }
        /* the host sends a tick's commands before the drive answers its SYNC */
        (void)drain_commands(bus, joints, n, cycles * TICK_US, false);
        const uint64_t now = fja_hal_sc_now_us();
        const uint32_t wall_ms = (uint32_t)((now - last) / 1000u);
        last += (uint64_t)wall_ms * 1000u;
        for (size_t k = 0; k < n; ++k) {
            node_joint_t *j = &joints[k];
            if (fja_hal_cia402_fault(&j->cia).cause == FJA_HAL_CIA402_FAULT_REBOOT) {
                /* the drive started afresh (a new run): so does the joint */
                const uint8_t node = j->node;
                const fja_hal_can_t port = fja_hal_sc_port(&drive_sc[k]);
                const int rc = node_joint_init_cia402(j, node, &cfgs[k], bus, fja_hal_sc_clock(),
                                                      &dcfgs[k], port);
                restarts++;
                if (rc != 0) {
                    fprintf(stderr, "%s: joint %u: restart failed (%s)\n", k_prog, (unsigned)node,
                            fja_err_name(rc));
                    return CU_EXIT_FAIL;
                }
                continue;
            }
            /* the timers on wall time: the drive's heartbeat is its wall clock's */
            const fja_hal_cia402_phase_t ph =
                node_joint_cia402_finish(j, all_running ? 0u : wall_ms);
            if (all_running) {
                (void)fja_hal_cia402_step(&j->cia, wall_ms);
            }
            if (ph == FJA_HAL_CIA402_FAILED) {
                report_start_error(j);
                return CU_EXIT_FAIL;
            }
        }
        cycles += all_running ? 1u : 0u;
        fflush(stdout);
    }
    for (size_t k = 0; k < n; ++k) {
        const node_joint_t *j = &joints[k];
        printf("node joint %u drive %u lockstep steps %llu tpdo_bad %u cycles_invalid %u "
               "drive_fault %s\n",
               (unsigned)j->node, (unsigned)j->cia.cfg.node_id, (unsigned long long)j->steps,
               (unsigned)j->cia.tpdo_bad, (unsigned)j->cia.cycles_invalid,
               fja_hal_cia402_fault_name(j->cia.fault.cause));
    }
    printf("node lockstep cycles %llu restarts %llu waits_timed_out %llu\n",
           (unsigned long long)cycles, (unsigned long long)restarts,
           (unsigned long long)waits_timed_out);
    return 0;
}

/* The loop of CiA 402 joints: this program is the time master (see the header comment). */
static int run_cia402(fja_hal_can_t bus, fja_hal_sc_t *sc, fja_hal_sc_t *drive_sc,
                      node_joint_t *joints, fja_params_store_t *stores, file_flash_t *pfile,
                      size_t n, double duration_s)
{
    reported_t rep;
    reported_init(&rep, joints, n);
    const uint64_t t0 = fja_hal_sc_now_us();
    uint64_t t_tick = t0;
    uint64_t ticks = 0, late_ticks = 0, frames = 0;
    while (!cu_stopping() && (duration_s <= 0.0 || t_tick - t0 < (uint64_t)(duration_s * 1e6))) {
        t_tick += TICK_US;
        sleep_until_us(t_tick);
        uint64_t now = fja_hal_sc_now_us();
        if (now > t_tick + TICK_US / 2u) {
            late_ticks++;
        }
        ticks++;
        frames += drain_commands(bus, joints, n, now, true); /* the command bus */
        /* SYNC on each drive bus, then the TPDOs of that SYNC, 500 us at most. */
        for (size_t k = 0; k < n; ++k) {
            (void)drain_drive(&drive_sc[k], &joints[k]);
            (void)node_joint_cia402_sync(&joints[k], now);
        }
        wait_tpdos(drive_sc, joints, n, t_tick + g_drive_window_us);
        /* Step, RPDO, timers; report what changed. */
        if (finish_joints(joints, n, false, TICK_US / 1000u, &rep, stores, pfile) != 0) {
            return CU_EXIT_FAIL;
        }
        fflush(stdout);
    }
    (void)sc;
    print_counters(joints, n);
    printf("node ticks %llu late_ticks %llu frames %llu\n", (unsigned long long)ticks,
           (unsigned long long)late_ticks, (unsigned long long)frames);
    return 0;
}

/* Whether any joint's cycle is open and still waits for its TPDO1. */
static bool any_open(const node_joint_t *joints, size_t n)
{
    for (size_t k = 0; k < n; ++k) {
        if (joints[k].cia.phase == FJA_HAL_CIA402_RUNNING && joints[k].cia.cycle_open) {
            return true;
        }
    }
    return false;
}

/* Whether path holds a flash image rather than a parameter file of names:
 * a NUL or a byte above 0x7F in its first 4 KiB (an erased page is 0xFF).
 * False when it cannot be read. */
static bool is_flash_image(const char *path)
{
    FILE *f = fopen(path, "rb");
    if (f == NULL) {
        return false;
    }
    unsigned char buf[4096];
    const size_t n = fread(buf, 1u, sizeof buf, f);
    (void)fclose(f);
    for (size_t i = 0; i < n; ++i) {
        if (buf[i] == 0u || buf[i] > 0x7Fu) {
            return true;
        }
    }
    return false;
}

/* --drive-sync consumer: each SYNC another node sends is a tick (see the
 * header comment); the timers run on this program's own 1 ms clock. */
static int run_cia402_consumer(fja_hal_can_t bus, fja_hal_sc_t *sc, fja_hal_sc_t *drive_sc,
                               node_joint_t *joints, fja_params_store_t *stores,
                               file_flash_t *pfile, size_t n, double duration_s)
{
    reported_t rep;
    reported_init(&rep, joints, n);
    const uint64_t t0 = fja_hal_sc_now_us();
    uint64_t t_clock = t0; /* the own clock's last 1 ms mark */
    uint64_t cycles = 0, late_cycles = 0, frames = 0, late_ms = 0;
    while (!cu_stopping() &&
           (duration_s <= 0.0 || fja_hal_sc_now_us() - t0 < (uint64_t)(duration_s * 1e6))) {
        /* Sleep until a frame (a SYNC, the command bus) or the own clock's next mark. */
        uint64_t now = fja_hal_sc_now_us();
        const uint64_t mark = t_clock + TICK_US;
        if (mark > now) {
            poll_buses(drive_sc, n, sc, mark - now);
        }
        frames += drain_commands(bus, joints, n, fja_hal_sc_now_us(), false);
        bool sync = false;
        for (size_t k = 0; k < n; ++k) {
            sync = drain_drive(&drive_sc[k], &joints[k]) || sync;
        }
        if (sync) {
            /* the TPDOs of this SYNC, --drive-window-us at most from now */
            wait_tpdos(drive_sc, joints, n, fja_hal_sc_now_us() + g_drive_window_us);
            late_cycles += all_tpdos(joints, n) ? 0u : 1u;
            cycles += any_open(joints, n) ? 1u : 0u;
            /* the commands that came while waiting apply in this step */
            frames += drain_commands(bus, joints, n, fja_hal_sc_now_us(), false);
            if (finish_joints(joints, n, false, 0u, &rep, stores, pfile) != 0) {
                return CU_EXIT_FAIL;
            }
        }
        /* The own clock: the timers, every whole 1 ms passed.  Marks this
         * program slept through are dropped, not caught up: the SYNCs that
         * waited in the socket meanwhile were taken just now, and stepping
         * the time before them after them would read as a lost SYNC. */
        now = fja_hal_sc_now_us();
        if (now >= t_clock + 2u * TICK_US) {
            late_ms += (now - t_clock) / TICK_US - 1u;
            t_clock = now - TICK_US;
        }
        while (now >= t_clock + TICK_US) {
            t_clock += TICK_US;
            if (finish_joints(joints, n, true, TICK_US / 1000u, &rep, stores, pfile) != 0) {
                return CU_EXIT_FAIL;
            }
        }
        fflush(stdout);
    }
    print_counters(joints, n);
    printf("node sync consumer cycles %llu late_cycles %llu clock_ms_dropped %llu frames %llu\n",
           (unsigned long long)cycles, (unsigned long long)late_cycles, (unsigned long long)late_ms,
           (unsigned long long)frames);
    return 0;
}

/* --params FILE: its values applied to *cfg as PARAM_WRITEs (fja_params_set,
 * each field's own checks), then the whole configuration checked
 * (fja_app_check_cfg) with the joint's node id.  0 with *cfg updated, or -1
 * with the reason printed and *cfg as it was. */
static int apply_param_file(const char *path, unsigned node, fja_app_cfg_t *cfg)
{
    static fjc_file_value_t vals[FJA_PARAMS_COUNT];
    size_t n = 0;
    char err[200];
    if (fjc_params_read_file(path, vals, FJA_PARAMS_COUNT, &n, stderr, err, sizeof err) != 0) {
        fprintf(stderr, "%s: --params: %s (a parameter file of names; a flash image is --flash)\n",
                k_prog, err);
        return -1;
    }
    fja_app_cfg_t next = *cfg;
    bool node_id = false;
    for (size_t i = 0; i < n; ++i) {
        const int rc = fja_params_set(&next, vals[i].param->index, vals[i].bits);
        if (rc != FJA_OK) {
            char text[48];
            fjc_param_format(vals[i].param, vals[i].bits, text, sizeof text);
            fprintf(stderr, "%s: --params %s: joint %u: %s = %s refused (%s); nothing applied\n",
                    k_prog, path, node, vals[i].param->name, text, fja_err_name(rc));
            return -1;
        }
        node_id = node_id || strcmp(vals[i].param->name, "can_node_id") == 0;
    }
    next.can_node_id = (uint8_t)node;
    const int rc = fja_app_check_cfg(&next);
    if (rc != FJA_OK) {
        fprintf(stderr,
                "%s: --params %s: joint %u: the configuration with its values is refused (%s: a "
                "bound that couples fields); nothing applied\n",
                k_prog, path, node, fja_err_name(rc));
        return -1;
    }
    *cfg = next;
    printf("%s: joint %u: %zu parameter(s) applied from %s%s\n", k_prog, node, n, path,
           node_id ? "; its can_node_id is replaced by --joint's" : "");
    return 0;
}

int main(int argc, char **argv)
{
    const char *iface = NULL;
    uint32_t nodes[MAX_JOINTS];
    size_t n_joints = 0;
    uint32_t telemetry_div = 10u, cmd_timeout = 100u, timeout_ticks = 2u, prio = 80u;
    uint32_t state_div = 0u, state_reply = 0u;
    double duration_s = 0.0;
    const char *flash_path = NULL;
    const char *texts[MAX_JOINTS]; /* --params: parameter files of names */
    size_t n_texts = 0;
    drive_spec_t drives[MAX_JOINTS];
    size_t n_drives = 0;
    const char *drive_cfgs[MAX_JOINTS];
    size_t n_drive_cfgs = 0;
    bool drive_lockstep = false;
    bool sync_consumer = false;
    for (int i = 1; i < argc; ++i) {
        const char *a = argv[i];
        const char *val = i + 1 < argc ? argv[i + 1] : NULL;
        bool ok = val != NULL;
        if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) {
            usage(stdout);
            return 0;
        } else if (strcmp(a, "--drive-lockstep") == 0) {
            drive_lockstep = true;
            continue;
        } else if (!ok) {
        } else if (strcmp(a, "--iface") == 0) {
            iface = val;
        } else if (strcmp(a, "--joint") == 0) {
            ok = n_joints < MAX_JOINTS && cu_parse_u32(val, 1u, 63u, &nodes[n_joints]);
            for (size_t k = 0; ok && k < n_joints; ++k) {
                ok = nodes[k] != nodes[n_joints];
            }
            n_joints += ok ? 1u : 0u;
        } else if (strcmp(a, "--telemetry-div") == 0) {
            ok = cu_parse_u32(val, 0u, 65535u, &telemetry_div);
        } else if (strcmp(a, "--state-div") == 0) {
            ok = cu_parse_u32(val, 0u, 65535u, &state_div);
        } else if (strcmp(a, "--state-reply") == 0) {
            ok = cu_parse_u32(val, 0u, 1u, &state_reply);
        } else if (strcmp(a, "--command-timeout-ticks") == 0) {
            ok = cu_parse_u32(val, 0u, 65535u, &cmd_timeout);
        } else if (strcmp(a, "--timeout-ticks") == 0) {
            ok = cu_parse_u32(val, 1u, 10000u, &timeout_ticks);
        } else if (strcmp(a, "--duration-s") == 0) {
            ok = cu_parse_f64(val, 0.0, 1.0e7, &duration_s);
        } else if (strcmp(a, "--rt-priority") == 0) {
            ok = cu_parse_u32(val, 1u, 99u, &prio);
        } else if (strcmp(a, "--flash") == 0) {
            flash_path = val;
        } else if (strcmp(a, "--params") == 0) {
            ok = n_texts < MAX_JOINTS;
            if (ok) {
                texts[n_texts++] = val;
            }
        } else if (strcmp(a, "--drive") == 0) {
            ok = n_drives < MAX_JOINTS && parse_drive(val, &drives[n_drives]);
            n_drives += ok ? 1u : 0u;
        } else if (strcmp(a, "--drive-window-us") == 0) {
            ok = cu_parse_u32(val, 100u, TICK_US - 100u, &g_drive_window_us);
        } else if (strcmp(a, "--drive-sync") == 0) {
            ok = strcmp(val, "producer") == 0 || strcmp(val, "consumer") == 0;
            sync_consumer = strcmp(val, "consumer") == 0;
        } else if (strcmp(a, "--drive-config") == 0) {
            ok = n_drive_cfgs < MAX_JOINTS;
            if (ok) {
                drive_cfgs[n_drive_cfgs++] = val;
            }
        } else {
            ok = false;
        }
        if (!ok) {
            fprintf(stderr,
                    "%s: bad or incomplete option '%s%s%s' (joint ids 1..63, distinct; --drive "
                    "cia402:IFACE:NODE, NODE 1..127)\n",
                    k_prog, a, val != NULL ? " " : "", val != NULL ? val : "");
            usage(stderr);
            return CU_EXIT_USAGE;
        }
        ++i;
    }
    if (iface == NULL) {
        fprintf(stderr, "%s: --iface is required\n", k_prog);
        usage(stderr);
        return CU_EXIT_USAGE;
    }
    if (n_joints == 0u) {
        nodes[n_joints++] = 1u;
    }
    if (n_drives != 0u && n_drives != n_joints) {
        fprintf(stderr, "%s: %zu --drive for %zu joint(s): give one per --joint\n", k_prog,
                n_drives, n_joints);
        return CU_EXIT_USAGE;
    }
    /* --params given a flash image: the option's old meaning, kept for a while. */
    for (size_t k = 0; k < n_texts; ++k) {
        if (flash_path == NULL && is_flash_image(texts[k])) {
            fprintf(stderr,
                    "%s: warning: --params %s: a flash image; the option is --flash FILE "
                    "(--params for a flash image is deprecated)\n",
                    k_prog, texts[k]);
            flash_path = texts[k];
            texts[k--] = texts[--n_texts];
        }
    }
    if (n_texts > 1u && n_texts != n_joints) {
        fprintf(stderr, "%s: %zu --params for %zu joint(s): give one for all, or one per --joint\n",
                k_prog, n_texts, n_joints);
        return CU_EXIT_USAGE;
    }
    if (n_drive_cfgs != 0u && n_drive_cfgs != n_drives) {
        fprintf(stderr, "%s: %zu --drive-config for %zu --drive: give one per --drive, or none\n",
                k_prog, n_drive_cfgs, n_drives);
        return CU_EXIT_USAGE;
    }
    if (sync_consumer && drive_lockstep) {
        fprintf(stderr, "%s: --drive-lockstep sends the SYNC: not with --drive-sync consumer\n",
                k_prog);
        return CU_EXIT_USAGE;
    }
    for (size_t k = 0; k < n_drives; ++k) {
        for (size_t m = 0; m < k; ++m) {
            const bool same_bus = strcmp(drives[k].iface, drives[m].iface) == 0;
            const bool same_node = same_bus && drives[k].node == drives[m].node;
            if (same_node || (same_bus && !sync_consumer)) {
                fprintf(stderr, "%s: --drive cia402:%s:%u: %s\n", k_prog, drives[k].iface,
                        (unsigned)drives[k].node,
                        same_node ? "two drives of one bus on one node id"
                                  : "each drive needs an interface of its own (this program "
                                    "produces SYNC on each drive's bus; one producer per bus)");
                return CU_EXIT_USAGE;
            }
        }
    }

    static fja_hal_cia402_cfg_t dcfgs[MAX_JOINTS];
    int rc0 = 0;
    for (size_t k = 0; k < n_drives; ++k) {
        drive_cfg_default(&dcfgs[k], drives[k].node);
        if (n_drive_cfgs != 0u) {
            rc0 = drive_cfg_file(drive_cfgs[k], drives[k].node, &dcfgs[k]);
            if (rc0 != 0) {
                return rc0;
            }
        }
        dcfgs[k].sync_consumer = sync_consumer; /* the bus's choice, not the drive's */
    }
    static file_flash_t pfile;
    if (flash_path != NULL &&
        file_flash_open(&pfile, flash_path, PARAMS_PAGE, PARAMS_PAGES) != FJA_OK) {
        fprintf(stderr, "%s: --flash: %s\n", k_prog, pfile.last_error);
        return CU_EXIT_FAIL;
    }
    /* Each joint's configuration, before any bus is opened: the stored
     * record or the defaults, then its --params file. */
    static fja_params_store_t stores[MAX_JOINTS];
    static fja_app_cfg_t cfgs[MAX_JOINTS];
    fja_params_boot_t boots[MAX_JOINTS];
    fja_app_cfg_t defaults;
    fja_app_cfg_default(&defaults);
    defaults.telemetry_div = (uint16_t)telemetry_div;
    defaults.command_timeout_ticks = (uint16_t)cmd_timeout;
    defaults.state_div = (uint16_t)state_div;
    defaults.state_reply = state_reply != 0u;
    for (size_t k = 0; k < n_joints; ++k) {
        const unsigned node = (unsigned)nodes[k];
        fja_app_cfg_t cfg = defaults;
        fja_params_boot_t boot = FJA_PARAMS_BOOT_STORED;
        if (flash_path != NULL) {
            (void)fja_params_store_init(&stores[k], file_flash_part(&pfile), 2u * node,
                                        2u * node + 1u); /* the file's geometry: cannot fail */
            boot = fja_params_load(&stores[k], &cfg);
            if (fja_params_boot_loaded(boot)) {
                printf("%s: joint %u: parameters: %s record %u (page %d of %s)%s\n", k_prog, node,
                       boot == FJA_PARAMS_BOOT_STORED
                           ? "stored"
                           : (boot == FJA_PARAMS_BOOT_FALLBACK
                                  ? "the other page corrupt, PARAMS fault latched; fallback"
                                  : "older version, PARAMS fault latched; migrated"),
                       (unsigned)stores[k].seq, (int)stores[k].newest_page, flash_path,
                       cfg.can_node_id != node ? "; its node id is replaced by --joint's" : "");
            } else {
                cfg = defaults;
                printf("%s: joint %u: parameters: no valid record in %s (%s): defaults, PARAMS "
                       "fault latched until CLEAR_FAULT\n",
                       k_prog, node, flash_path,
                       boot == FJA_PARAMS_BOOT_DEFAULTS_BLANK ? "blank" : "corrupt");
            }
        }
        if (n_texts != 0u && apply_param_file(texts[n_texts == 1u ? 0u : k], node, &cfg) != 0) {
            if (flash_path != NULL) {
                file_flash_close(&pfile);
            }
            return CU_EXIT_FAIL;
        }
        cfgs[k] = cfg;
        boots[k] = boot;
    }
    static fja_hal_sc_t sc;
    int rc = cu_open(&sc, iface, k_prog);
    if (rc != 0) {
        return rc;
    }
    const fja_hal_can_t bus = fja_hal_sc_port(&sc);
    static fja_hal_sc_t drive_sc[MAX_JOINTS];
    for (size_t k = 0; k < n_drives; ++k) {
        rc = cu_open(&drive_sc[k], drives[k].iface, k_prog);
        if (rc != 0) {
            return rc;
        }
    }
    if (n_drives != 0u) {
        /* The acceptance filters of a controller on a shared bus: the command
         * socket takes the command protocol, each drive socket SYNC and its
         * drive's 11-bit identifiers (function code + node id). */
        const fja_hal_sc_filter_t cmd = {
            .id = FJA_CAN_CMD_PREFIX, .mask = FJA_CAN_PREFIX_MASK, .extended = true};
        bool filtered = fja_hal_sc_set_filters(&sc, &cmd, 1u) == FJA_OK;
        for (size_t k = 0; k < n_drives && filtered; ++k) {
            const fja_hal_sc_filter_t co[] = {{.id = 0x080u, .mask = 0x7FFu},
                                              {.id = drives[k].node, .mask = 0x07Fu}};
            filtered = fja_hal_sc_set_filters(&drive_sc[k], co, 2u) == FJA_OK;
        }
        if (!filtered) {
            fprintf(stderr, "%s: acceptance filters: %s%s\n", k_prog, sc.last_error,
                    drive_sc[0].last_error);
            return CU_EXIT_FAIL;
        }
    }
    static node_joint_t joints[MAX_JOINTS];
    for (size_t k = 0; k < n_joints; ++k) {
        const unsigned node = (unsigned)nodes[k];
        fja_app_cfg_t cfg = cfgs[k];
        const fja_params_boot_t boot = boots[k];
        if (n_drives != 0u) {
            rc = node_joint_init_cia402(&joints[k], (uint8_t)node, &cfg, bus, fja_hal_sc_clock(),
                                        &dcfgs[k], fja_hal_sc_port(&drive_sc[k]));
        } else {
            rc = node_joint_init(&joints[k], (uint8_t)node, &cfg, bus, fja_hal_sc_clock());
        }
        if (rc == 0 && flash_path != NULL) {
            rc = node_joint_use_params(&joints[k], &stores[k], (int)boot);
        }
        if (rc != 0) {
            fprintf(stderr, "%s: joint %u: the application refused its configuration (%d: %s)\n",
                    k_prog, node, rc, fja_err_name(rc));
            return CU_EXIT_FAIL;
        }
        if (joints[k].cfg.command_timeout_ticks == 0u) {
            printf("%s: joint %u: command watchdog OFF (--command-timeout-ticks 0): a host that "
                   "goes silent leaves its last command applied; STATUS reports WARN\n",
                   k_prog, node);
        } else {
            printf("%s: joint %u: command watchdog %u ticks: keep a mode alive with HEARTBEAT\n",
                   k_prog, node, (unsigned)joints[k].cfg.command_timeout_ticks);
        }
    }
    cu_catch_signals();
    (void)cu_realtime(k_prog, (unsigned)prio);
    printf("%s: %s, %zu joint(s):", k_prog, iface, n_joints);
    for (size_t k = 0; k < n_joints; ++k) {
        printf(" %u", (unsigned)nodes[k]);
    }
    if (n_drives != 0u) {
        printf(", CiA 402 drives:");
        for (size_t k = 0; k < n_drives; ++k) {
            printf(" %s:%u", drives[k].iface, (unsigned)drives[k].node);
        }
        if (sync_consumer) {
            printf(", SYNC consumer: a tick on each SYNC received\n");
        } else {
            printf(", SYNC every %u us%s\n", (unsigned)TICK_US,
                   drive_lockstep ? " of the drives' time (lock-step)" : "");
        }
        fflush(stdout);
        if (sync_consumer) {
            rc = run_cia402_consumer(bus, &sc, drive_sc, joints, stores, &pfile, n_joints,
                                     duration_s);
        } else if (drive_lockstep) {
            rc = run_cia402_lockstep(bus, drive_sc, joints, cfgs, dcfgs, n_joints, duration_s);
        } else {
            rc = run_cia402(bus, &sc, drive_sc, joints, stores, &pfile, n_joints, duration_s);
        }
        for (size_t k = 0; k < n_drives; ++k) {
            fja_hal_sc_close(&drive_sc[k]);
        }
        fja_hal_sc_close(&sc);
        if (flash_path != NULL) {
            file_flash_close(&pfile);
        }
        return rc;
    }
    printf(", encoder deadline %u ticks\n", (unsigned)timeout_ticks);
    fflush(stdout);

    const uint64_t t0 = fja_hal_sc_now_us();
    uint64_t next_status_us = t0;
    fja_hal_can_state_t state = FJA_HAL_CAN_ERROR_ACTIVE;
    bool rx_failing = false;
    bool missing[MAX_JOINTS] = {false};
    uint64_t retry_at[MAX_JOINTS] = {0}; /* when a refused CUR is sent again */
    uint64_t frames = 0;
    while (!cu_stopping() &&
           (duration_s <= 0.0 || fja_hal_sc_now_us() - t0 < (uint64_t)(duration_s * 1e6))) {
        /* Sleep until a frame or the nearest deadline. */
        uint64_t now = fja_hal_sc_now_us();
        uint64_t wake = now + 100000u;
        for (size_t k = 0; k < n_joints; ++k) {
            const node_joint_t *j = &joints[k];
            if (fja_hal_drive_cur_unsent(&j->drv)) {
                wake = retry_at[k] < wake ? retry_at[k] : wake;
            }
            if (j->armed && !j->drv.start.lockstep) {
                const uint64_t tick = tick_of(j);
                const uint64_t d = j->last_enc_us + (missing[k] ? tick : timeout_ticks * tick);
                wake = d < wake ? d : wake;
            }
        }
        if (wake > now) {
            const uint64_t dt = wake - now;
            struct timespec ts = {.tv_sec = (time_t)(dt / 1000000u),
                                  .tv_nsec = (long)(dt % 1000000u) * 1000L};
            struct pollfd p = {.fd = fja_hal_sc_fd(&sc), .events = POLLIN};
            (void)ppoll(&p, 1, &ts, NULL);
        }
        /* Everything that waits, in order. */
        fja_hal_can_frame_t f;
        for (;;) {
            rc = bus.api->receive(bus.ctx, &f);
            if (rc != FJA_OK) {
                break;
            }
            rx_failing = false;
            frames++;
            now = fja_hal_sc_now_us();
            for (size_t k = 0; k < n_joints; ++k) {
                node_joint_t *j = &joints[k];
                answer_version(bus, j, &f);
                switch (node_joint_frame(j, &f, now)) {
                case NODE_JOINT_TICK:
                    if (missing[k]) {
                        printf("%s: joint %u: encoder frames again (fault stays latched until "
                               "CLEAR_FAULT)\n",
                               k_prog, (unsigned)j->node);
                        missing[k] = false;
                    }
                    break;
                case NODE_JOINT_START:
                    printf(
                        "%s: joint %u: drive started (%s clock, tick %u us, delay %u, watchdog %u "
                        "ticks): application re-initialised\n",
                        k_prog, (unsigned)j->node,
                        j->drv.start.lockstep ? "lock-step" : "real-time",
                        (unsigned)j->drv.start.tick_us, (unsigned)j->drv.start.delay_ticks,
                        (unsigned)j->drv.start.watchdog_ticks);
                    missing[k] = false;
                    break;
                case NODE_JOINT_CONFLICT:
                    printf("%s: joint %u: node id conflict: another controller uses node id %u "
                           "(frame 0x%03X): joint faulted\n",
                           k_prog, (unsigned)j->node, (unsigned)j->node, (unsigned)f.id);
                    break;
                default:
                    break;
                }
            }
        }
        if (rc != FJA_ERR_HAL_EMPTY && !rx_failing) {
            printf("%s: receive failed: %s\n", k_prog, sc.last_error);
            rx_failing = true;
        }
        /* Answer the joints whose ENC came; send again a CUR the bus refused
         * (a lock-step drive waits for it) unless a newer ENC came since. */
        now = fja_hal_sc_now_us();
        for (size_t k = 0; k < n_joints; ++k) {
            if (!node_joint_pending(&joints[k]) && now < retry_at[k]) {
                continue; /* a refused CUR's retry is not due yet */
            }
            const int arc = node_joint_answer(&joints[k]);
            if (arc != FJA_OK && arc != FJA_ERR_HAL_EMPTY) {
                retry_at[k] = now + CUR_RETRY_US;
            }
            if (arc != FJA_OK && arc != FJA_ERR_HAL_EMPTY && joints[k].drv.cur_send_errors == 1u) {
                printf("%s: joint %u: a CUR frame could not be sent (%s); retried, counted from "
                       "here\n",
                       k_prog, (unsigned)joints[k].node,
                       joints[k].drv.last_send_rc == FJA_ERR_HAL_FULL
                           ? "transmit queue full: raise txqueuelen"
                           : sc.last_error);
            }
        }
        /* Pending parameter saves, between steps (file writes and fsync). */
        for (size_t k = 0; k < n_joints; ++k) {
            const uint32_t seq = stores[k].seq;
            pfile.last_error[0] = '\0';
            if (fja_app_service(&joints[k].app)) {
                if (stores[k].seq != seq) {
                    printf("%s: joint %u: parameters stored as record %u (page %d; in effect at "
                           "the next start)\n",
                           k_prog, (unsigned)joints[k].node, (unsigned)stores[k].seq,
                           (int)stores[k].newest_page);
                } else {
                    printf("%s: joint %u: parameter save refused or failed%s%s\n", k_prog,
                           (unsigned)joints[k].node, pfile.last_error[0] != '\0' ? ": " : "",
                           pfile.last_error);
                }
            }
        }
        /* Deadlines. */
        now = fja_hal_sc_now_us();
        for (size_t k = 0; k < n_joints; ++k) {
            node_joint_t *j = &joints[k];
            if (!j->armed || j->drv.start.lockstep) {
                continue;
            }
            const uint64_t tick = tick_of(j);
            if (!missing[k] && now >= j->last_enc_us + timeout_ticks * tick) {
                missing[k] = true;
                printf("%s: joint %u: no encoder frame for %llu us (deadline %u ticks): sensor "
                       "fault, current zero\n",
                       k_prog, (unsigned)j->node, (unsigned long long)(now - j->last_enc_us),
                       (unsigned)timeout_ticks);
                node_joint_step_missed(j);
                j->last_enc_us = now; /* from here one step per tick */
            } else if (missing[k] && now >= j->last_enc_us + tick) {
                node_joint_step_missed(j);
                j->last_enc_us += tick;
            }
        }
        fflush(stdout);
        if (now >= next_status_us) {
            next_status_us = now + 100000u;
            fja_hal_can_status_t st;
            if (bus.api->status(bus.ctx, &st) != FJA_OK) {
                st.state = FJA_HAL_CAN_STOPPED;
            }
            if (st.state != state) {
                printf("%s: %s: bus state %s (tx errors %u, rx errors %u)\n", k_prog, iface,
                       fja_hal_can_state_name(st.state), (unsigned)st.tx_errors,
                       (unsigned)st.rx_errors);
                state = st.state;
            }
            if (rx_failing) {
                struct timespec ts = {.tv_sec = 0, .tv_nsec = 1000000};
                nanosleep(&ts, NULL); /* a dead interface does not spin the CPU */
            }
        }
    }
    for (size_t k = 0; k < n_joints; ++k) {
        const node_joint_t *j = &joints[k];
        const fja_app_telemetry_t *t = fja_app_telemetry(&j->app);
        printf("node joint %u steps %llu enc_ok %u overruns %u deadline_steps %llu frames_bad %u "
               "cur_sent %u cur_send_errors %u cur_retried %u cur_dropped %u conflict %d mode %d "
               "fault 0x%02X fault_code %u "
               "delay_measured %d can_rx_ok %u can_rx_rejected %u can_rx_ignored %u "
               "ring_dropped %u can_tx_dropped %u\n",
               (unsigned)j->node, (unsigned long long)j->steps, (unsigned)j->drv.enc_ok,
               (unsigned)j->drv.overruns, (unsigned long long)j->deadline_steps,
               (unsigned)j->drv.frames_bad, (unsigned)j->drv.cur_sent,
               (unsigned)j->drv.cur_send_errors, (unsigned)j->drv.cur_retried,
               (unsigned)j->drv.cur_dropped, j->conflict ? 1 : 0, (int)t->ctrl.mode,
               (unsigned)t->ctrl.fault, (unsigned)t->fault_code,
               t->delay_measured_ticks == FJA_APP_DELAY_UNKNOWN ? -1 : (int)t->delay_measured_ticks,
               (unsigned)t->can_rx_ok, (unsigned)t->can_rx_rejected, (unsigned)t->can_rx_ignored,
               (unsigned)j->rx.dropped, (unsigned)t->can_tx_dropped);
    }
    printf("node frames %llu\n", (unsigned long long)frames);
    fja_hal_sc_close(&sc);
    if (flash_path != NULL) {
        file_flash_close(&pfile);
    }
    return 0;
}
