// SPDX-License-Identifier: Apache-2.0
/*
 * fja_pil402.c - processor-in-the-loop runs of the CiA 402 board image: the
 * firmware (fja_stm32f405_pil402.elf: the application and hal/cia402 on the
 * MCU) on QEMU's emulated STM32F405 (netduinoplus2, -icount: deterministic)
 * against the virtual CiA 402 drive (tools/vdrive's vd402) and the plant
 * simulator on the host, the board's CAN bus carried over the emulated
 * USART1 (hal/pil/fja_pil402_link.h), one lock-step exchange per tick.
 *
 *   fja_pil402 --qemu qemu-system-arm --image fja_stm32f405_pil402.elf
 *              [--shift N] (--p1 | --p3 | --p4)... [--short]
 *
 *   --p1     P1, full controller, all ten velocities and the fit
 *   --p3     P3 on the grounded joint, 2, 4, 8 and 16 Hz
 *   --p4     P4, both rows
 *   --short  shorter windows (P1 0.2 s settle + 0.2 s average per velocity,
 *            P3 0.2 s settle and a 0.25 s / 2-period window, P4 1 s + 1 s):
 *            the same comparison in fewer ticks (ctest -L pil)
 *
 * Each protocol runs twice with the same parameters: in process (fja_vdrive
 * --in-process's remote, vdrive_cia402_inproc_remote: the Linux node's
 * joint, node_joint.c, and the same drive core, the frames carried in
 * memory) and PIL (this file's remote: the same drive core here, the
 * firmware's composition fja_board_cia402.c on the MCU).  Both read the
 * drive configuration linked into the image (fja_board_drive_cfg.h) and
 * run the application configuration fja_board_cia402_pil_params gives.
 * The figures are printed side by side and must be equal, bit for bit: the
 * MCU and the host run the same C on the same float32 arithmetic (hard
 * single-precision FPU, round to nearest; the host's x86-64 SSE scalar
 * float, no contraction across statements), the drive and the plant are
 * the same host code, and the frames reach each side in the same order.
 * The exit status is 0 only then, with no exchange failed.
 *
 * Per tick (sim_remote_t.tick, with the readings the plant latched at t_n):
 * the MCU's frames of its last tick (RPDO of command n-1, then SYNC n) go
 * to the drive; before the SYNC, the drive's communication clock advances
 * by 1 ms (its heartbeat, its statusword keep-alive), as at the end of an
 * in-process tick; the SYNC latches the readings and applies command n-1
 * (vdrive_cia402_on_sync, whose current goes to the plant).  A DOWN frame
 * carries the protocol's commands, the host's HEARTBEAT and the drive's
 * frames to the MCU, whose tick steps the application on that cycle,
 * sends RPDO n and SYNC n+1, and answers with them and its figures.
 */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <math.h>
#include <signal.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <sys/wait.h>
#include <unistd.h>

#include "fja_app.h"
#include "fja_board_cia402.h"
#include "fja_board_drive_cfg.h"
#include "fja_can_proto.h"
#include "fja_co_frame.h"
#include "fja_co_sync.h"
#include "fja_hal_cia402_cfg.h"
#include "fja_pil402_link.h"
#include "node_joint.h"
#include "sim_params.h"
#include "sim_protocols.h"
#include "vd402.h"
#include "vdrive_cia402.h"

#define CMD_NODE 1u
#define QMAX     64u

typedef struct {
    fja_hal_can_frame_t f[QMAX];
    unsigned n;
} queue_t;

typedef struct {
    int fd;
    pid_t qemu;
    fja_hal_cia402_cfg_t dcfg;
    vd402_t d;
    queue_t held;   /* the MCU's 11-bit frames, not yet given to the drive */
    queue_t to_mcu; /* the drive's frames for the next DOWN */
    queue_t cmds;   /* command frames for the next DOWN */
    bool comm_due;  /* a tick ended: the drive's clock advances before the next SYNC */
    uint64_t ticks, instr_sum;
    uint32_t instr_min, instr_max, mcu_ticks;
    uint8_t last_phase, last_cause;
    bool failed;
    char why[200];
} pil_t;

static pil_t g = {.fd = -1, .instr_min = UINT32_MAX};

static void fail(const char *what)
{
    if (!g.failed) {
        g.failed = true;
        snprintf(g.why, sizeof g.why, "%s", what);
        fprintf(stderr, "fja_pil402: %s\n", what);
    }
}

static void q_put(queue_t *q, const fja_hal_can_frame_t *f)
{
    if (q->n >= QMAX) {
        fail("a frame queue overflowed");
        return;
    }
    q->f[q->n++] = *f;
}

/* ---- the link ----------------------------------------------------------- */

static bool send_all(const uint8_t *p, size_t n)
{
    while (n > 0u) {
        const ssize_t w = write(g.fd, p, n);
        if (w < 0 && errno == EINTR) {
            continue;
        }
        if (w <= 0) {
            fail("write to the QEMU socket failed");
            return false;
        }
        p += w;
        n -= (size_t)w;
    }
    return true;
}

static bool receive_up(fja_pil402_up_t *u)
{
    static fja_pil402_rx_t rx;
    fja_pil402_rx_init(&rx, FJA_PIL402_SYNC_UP);
    for (;;) {
        uint8_t in[256];
        const ssize_t r = read(g.fd, in, sizeof in);
        if (r < 0 && errno == EINTR) {
            continue;
        }
        if (r <= 0) {
            fail("the firmware stopped answering (QEMU socket closed)");
            return false;
        }
        for (ssize_t i = 0; i < r; i++) {
            if (fja_pil402_rx_feed(&rx, in[i])) {
                if (i + 1 != r) {
                    fail("bytes after an UP frame: the link is out of step");
                    return false;
                }
                if (!fja_pil402_decode_up(rx.buf, rx.need, u)) {
                    fail("malformed UP frame");
                    return false;
                }
                return true;
            }
        }
        if (rx.crc_errors != 0u) {
            fail("UP frame with a bad CRC");
            return false;
        }
    }
}

/* One exchange: kind, the command frames then the drive's; the answer's
 * 11-bit frames into held. */
static bool exchange(uint8_t kind, fja_pil402_up_t *u)
{
    if (g.failed) {
        return false;
    }
    static fja_pil402_down_t d;
    d = (fja_pil402_down_t){.kind = kind};
    if (g.cmds.n + g.to_mcu.n > FJA_PIL402_MAX_FRAMES) {
        fail("more frames in one tick than the link carries");
        return false;
    }
    for (unsigned i = 0u; i < g.cmds.n; i++) {
        d.frame[d.n++] = g.cmds.f[i];
    }
    for (unsigned i = 0u; i < g.to_mcu.n; i++) {
        d.frame[d.n++] = g.to_mcu.f[i];
    }
    g.cmds.n = 0u;
    g.to_mcu.n = 0u;
    static uint8_t buf[FJA_PIL402_MAX_LEN];
    const size_t n = fja_pil402_encode_down(&d, buf);
    if (n == 0u) {
        fail("a DOWN frame could not be encoded");
        return false;
    }
    if (!send_all(buf, n) || !receive_up(u)) {
        return false;
    }
    if ((u->flags & FJA_PIL402_UP_DROPPED) != 0u) {
        fail("the firmware dropped a frame it sent (more than the link carries)");
        return false;
    }
    for (unsigned i = 0u; i < u->n; i++) {
        q_put(&g.held, &u->frame[i]);
    }
    g.last_phase = u->phase;
    g.last_cause = u->fault_cause;
    return true;
}

/* ---- the drive ------------------------------------------------------------ */

static void drive_out(const vd402_out_t *o)
{
    for (uint8_t i = 0; i < o->n; ++i) {
        fja_hal_can_frame_t h = {.id = o->frame[i].id, .dlc = o->frame[i].dlc};
        memcpy(h.data, o->frame[i].data, sizeof h.data);
        q_put(&g.to_mcu, &h);
    }
    if (o->dropped != 0u) {
        fail("the drive dropped a frame");
    }
}

static void step_comm(void)
{
    vd402_out_t o;
    vd402_step_comm(&g.d, 1u, &o);
    drive_out(&o);
    g.comm_due = false;
}

/* The MCU's frames to the drive, in order; a SYNC is answered with the
 * readings (when motor is not NULL).  True when a SYNC was among them. */
static bool to_drive(const fja_hal_encoder_t *motor, const fja_hal_encoder_t *joint,
                     sim_remote_answer_t *ans)
{
    bool sync = false;
    queue_t q = g.held;
    g.held.n = 0u;
    for (unsigned i = 0u; i < q.n; i++) {
        if (q.f[i].extended) {
            continue;
        }
        fja_co_frame_t f = {.id = q.f[i].id, .dlc = q.f[i].dlc};
        memcpy(f.data, q.f[i].data, sizeof f.data);
        if (f.id == FJA_CO_SYNC_ID && g.comm_due) {
            step_comm(); /* the end of the last tick, before this SYNC */
        }
        vd402_out_t o;
        const uint32_t ev = vd402_on_frame(&g.d, &f, &o);
        drive_out(&o);
        if ((ev & VD402_EV_SYNC) != 0u && motor != NULL) {
            vd402_out_t tpdo, other;
            vdrive_cia402_on_sync(&g.d, motor, joint, &tpdo, &other, ans);
            drive_out(&tpdo);
            drive_out(&other);
            sync = true;
        }
    }
    return sync;
}

/* ---- the PIL remote (sim_remote_t) ---------------------------------------- */

static int pil_start(void *ctx)
{
    (void)ctx;
    vd402_cfg_t c;
    vd402_cfg_default(&c, g.dcfg.node_id);
    if (vd402_init(&g.d, &c) != 0) {
        fail("the drive refused its configuration");
        return FJA_ERR_HAL_ARG;
    }
    vd402_out_t o;
    vd402_boot(&g.d, &o); /* heard by nobody: the firmware starts next */
    g.held.n = g.to_mcu.n = g.cmds.n = 0u;
    g.comm_due = false;
    fja_pil402_up_t u;
    if (!exchange(FJA_PIL402_RESET, &u) || u.ticks != 0u) {
        fail("the firmware did not reset");
        return FJA_ERR_STATE;
    }
    /* the start-up: every step answered at once, as in process */
    for (int guard = 0; guard < 1000; ++guard) {
        (void)to_drive(NULL, NULL, NULL);
        if (!exchange(FJA_PIL402_SETUP, &u)) {
            return FJA_ERR_STATE;
        }
        if (u.phase == FJA_HAL_CIA402_RUNNING) {
            return 0;
        }
        if (u.phase == FJA_HAL_CIA402_FAILED) {
            fail("the drive's start-up failed on the MCU");
            return FJA_ERR_STATE;
        }
    }
    fail("the drive's start-up did not end");
    return FJA_ERR_STATE;
}

static int pil_command(void *ctx, const fja_cmd_t *cmd)
{
    (void)ctx;
    fja_hal_can_frame_t f;
    const int rc = fja_can_encode_cmd(CMD_NODE, cmd, &f);
    if (rc == FJA_OK) {
        q_put(&g.cmds, &f);
    }
    return rc;
}

static int pil_tick(void *ctx, const fja_hal_encoder_t *motor, const fja_hal_encoder_t *joint,
                    sim_remote_answer_t *ans)
{
    (void)ctx;
    *ans = (sim_remote_answer_t){.current_a = 0.0f, .enable = false};
    fja_hal_can_frame_t hb;
    if (fja_can_encode_cmd(CMD_NODE, &(fja_cmd_t){.kind = FJA_CMD_HEARTBEAT}, &hb) == FJA_OK) {
        q_put(&g.cmds, &hb);
    }
    const bool sync = to_drive(motor, joint, ans);
    if (g.comm_due) {
        step_comm(); /* no SYNC came: the drive's clock still runs */
    }
    fja_pil402_up_t u;
    if (!exchange(FJA_PIL402_TICK, &u)) {
        *ans = (sim_remote_answer_t){.current_a = 0.0f, .enable = false};
        return FJA_ERR_STATE;
    }
    g.comm_due = true;
    ans->status = u.status;
    ans->fault = u.fault;
    g.ticks++;
    g.mcu_ticks = u.ticks;
    g.instr_sum += u.tick_instr;
    g.instr_min = u.tick_instr < g.instr_min ? u.tick_instr : g.instr_min;
    g.instr_max = u.tick_instr > g.instr_max ? u.tick_instr : g.instr_max;
    return sync ? 0 : FJA_ERR_STATE;
}

/* ---- the in-process remote, with the application's flags ------------------ */

/* vdrive_cia402_inproc_remote's answer carries the drive's current only; the
 * application's status and fault bits are its joint's (the first member of
 * the remote's context is the node_joint_t, vdrive_cia402_inproc.c), given
 * here as the PIL remote gives the MCU's, so that both runs report them. */
static sim_remote_t inner;

static int ip_start(void *ctx)
{
    (void)ctx;
    return inner.start(inner.ctx);
}

static int ip_command(void *ctx, const fja_cmd_t *cmd)
{
    (void)ctx;
    return inner.command(inner.ctx, cmd);
}

static int ip_tick(void *ctx, const fja_hal_encoder_t *motor, const fja_hal_encoder_t *joint,
                   sim_remote_answer_t *ans)
{
    (void)ctx;
    const int rc = inner.tick(inner.ctx, motor, joint, ans);
    const node_joint_t *j = inner.ctx;
    ans->status = fja_app_telemetry(&j->app)->ctrl.status;
    ans->fault = fja_app_telemetry(&j->app)->ctrl.fault;
    return rc;
}

/* ---- QEMU ---------------------------------------------------------------- */

static bool start_qemu(const char *qemu, const char *image, unsigned shift)
{
    char dir[] = "/tmp/fja_pil402.XXXXXX";
    if (mkdtemp(dir) == NULL) {
        fail("mkdtemp failed");
        return false;
    }
    char path[sizeof dir + 16];
    snprintf(path, sizeof path, "%s/link", dir);
    const int ls = socket(AF_UNIX, SOCK_STREAM, 0);
    struct sockaddr_un sa = {.sun_family = AF_UNIX};
    snprintf(sa.sun_path, sizeof sa.sun_path, "%s", path);
    if (ls < 0 || bind(ls, (struct sockaddr *)&sa, sizeof sa) != 0 || listen(ls, 1) != 0) {
        fail("cannot listen on the link socket");
        return false;
    }
    char chardev[sizeof path + 48];
    snprintf(chardev, sizeof chardev, "socket,id=pil,path=%s", path);
    char icount[32];
    snprintf(icount, sizeof icount, "shift=%u,align=off,sleep=off", shift);
    g.qemu = fork();
    if (g.qemu == 0) {
        execlp(qemu, qemu, "-M", "netduinoplus2", "-display", "none", "-monitor", "none", "-icount",
               icount, "-chardev", chardev, "-serial", "chardev:pil", "-kernel", image,
               (char *)NULL);
        fprintf(stderr, "fja_pil402: cannot run %s: %s\n", qemu, strerror(errno));
        _exit(127);
    }
    if (g.qemu < 0) {
        fail("fork failed");
        return false;
    }
    g.fd = accept(ls, NULL, NULL);
    close(ls);
    unlink(path);
    rmdir(dir);
    if (g.fd < 0) {
        fail("QEMU did not connect to the link socket");
        return false;
    }
    fja_pil402_up_t hello;
    if (!receive_up(&hello) || hello.ticks != 0u) {
        fail("the firmware did not say hello");
        return false;
    }
    g.held.n = 0u; /* the hello's frames: a start-up that the host's RESET begins again */
    return true;
}

static void stop_qemu(void)
{
    if (g.fd >= 0) {
        close(g.fd);
    }
    if (g.qemu > 0) {
        kill(g.qemu, SIGTERM);
        (void)waitpid(g.qemu, NULL, 0);
    }
}

/* ---- comparison ----------------------------------------------------------- */

static int mismatches;

/* Equal bit for bit (both NaN counts as equal: the same computation). */
static void same(const char *what, double host, double pil)
{
    const bool ok = memcmp(&host, &pil, sizeof host) == 0;
    printf("  %-30s in-process %-24.17g PIL %-24.17g %s\n", what, host, pil,
           ok ? "identical" : "DIFFERS");
    if (!ok) {
        mismatches++;
    }
}

static void same_u(const char *what, unsigned long host, unsigned long pil)
{
    const bool ok = host == pil;
    printf("  %-30s in-process %-24lu PIL %-24lu %s\n", what, host, pil,
           ok ? "identical" : "DIFFERS");
    if (!ok) {
        mismatches++;
    }
}

static void reset_counts(void)
{
    g.ticks = 0u;
    g.instr_sum = 0u;
    g.instr_min = UINT32_MAX;
    g.instr_max = 0u;
}

static void print_counts(const char *name)
{
    if (g.ticks > 0u) {
        printf("  %s: %llu PIL ticks; instructions per tick (interrupt entry to the SYNC out) "
               "min %u mean %.0f max %u\n",
               name, (unsigned long long)g.ticks, g.instr_min,
               (double)g.instr_sum / (double)g.ticks, g.instr_max);
    }
}

static int usage(void)
{
    fprintf(stderr, "usage: fja_pil402 --qemu PROG --image ELF [--shift N] [--p1] [--p3] [--p4] "
                    "[--short]\n");
    return 2;
}

static sim_remote_t host_remote, pil_remote;

static void use(sim_params_t *prm, bool pil)
{
    prm->remote = pil ? &pil_remote : &host_remote;
    if (pil) {
        reset_counts();
    }
}

int main(int argc, char **argv)
{
    const char *qemu = "qemu-system-arm", *image = NULL;
    unsigned shift = 0u;
    bool p1 = false, p3 = false, p4 = false, quick = false;
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--qemu") == 0 && i + 1 < argc) {
            qemu = argv[++i];
        } else if (strcmp(argv[i], "--image") == 0 && i + 1 < argc) {
            image = argv[++i];
        } else if (strcmp(argv[i], "--shift") == 0 && i + 1 < argc) {
            shift = (unsigned)strtoul(argv[++i], NULL, 10);
        } else if (strcmp(argv[i], "--p1") == 0) {
            p1 = true;
        } else if (strcmp(argv[i], "--p3") == 0) {
            p3 = true;
        } else if (strcmp(argv[i], "--p4") == 0) {
            p4 = true;
        } else if (strcmp(argv[i], "--short") == 0) {
            quick = true;
        } else {
            return usage();
        }
    }
    if (image == NULL || (!p1 && !p3 && !p4)) {
        return usage();
    }
    fja_hal_cia402_cfg_err_t why = FJA_HAL_CIA402_CFG_OK;
    if (fja_hal_cia402_cfg_parse(fja_board_drive_cfg, sizeof fja_board_drive_cfg, &g.dcfg, &why) !=
        FJA_OK) {
        fprintf(stderr, "fja_pil402: the linked drive configuration is refused: %s\n",
                fja_hal_cia402_cfg_err_name(why));
        return 1;
    }
    /* the host's run: fja_vdrive --in-process's joint and options */
    fja_app_cfg_t acfg, fw;
    fja_app_cfg_default(&acfg);
    acfg.telemetry_div = 10u;
    acfg.command_timeout_ticks = 100u;
    fja_board_cia402_pil_params(&fw);
    if (memcmp(&acfg, &fw, sizeof fw) != 0) {
        fprintf(stderr, "fja_pil402: the PIL image's configuration is not the in-process run's\n");
        return 1;
    }
    vdrive_cia402_inproc_remote(&inner, CMD_NODE, &acfg, &g.dcfg);
    host_remote = (sim_remote_t){.start = ip_start, .command = ip_command, .tick = ip_tick};
    pil_remote = (sim_remote_t){.start = pil_start, .command = pil_command, .tick = pil_tick};

    signal(SIGPIPE, SIG_IGN);
    if (!start_qemu(qemu, image, shift)) {
        stop_qemu();
        return 1;
    }
    printf("fja_pil402: %s on %s -M netduinoplus2 -icount shift=%u; drive node %u; figures "
           "must be bit-identical\n",
           image, qemu, shift, (unsigned)g.dcfg.node_id);

    sim_params_t prm;
    sim_params_default(&prm);
    if (quick) {
        prm.p1_discard_s = 0.2;
        prm.p1_average_s = 0.2;
        prm.p3_settle_s = 0.2;
        prm.p3_min_window_s = 0.25;
        prm.p3_min_periods = 2u;
        prm.p4_discard_s = 1.0;
        prm.p4_average_s = 1.0;
    }
    int rc_host = 0, rc_pil = 0;
    if (p1) {
        printf("P1 (full controller, zero torque, velocity source) over CiA 402\n");
        static sim_p1_row_t host, pil;
        use(&prm, false);
        rc_host = sim_p1_run_row(&prm, SIM_CONTROL_FULL, &host);
        use(&prm, true);
        rc_pil = sim_p1_run_row(&prm, SIM_CONTROL_FULL, &pil);
        if (rc_host != 0 || rc_pil != 0) {
            fail("P1 run failed");
        }
        for (unsigned i = 0u; i < SIM_P1_POINTS; i++) {
            char name[64];
            snprintf(name, sizeof name, "tau_r at %+.3f rad/s [N m]", host.omega_rad_s[i]);
            same(name, host.tau_r_nm[i], pil.tau_r_nm[i]);
        }
        same("a1 [N m]", host.a1, pil.a1);
        same("a2 [N m]", host.a2, pil.a2);
        same("a3 [N m s/rad]", host.a3, pil.a3);
        print_counts("P1");
    }
    if (p3) {
        printf("P3 (grounded joint, 1 N m sine) over CiA 402\n");
        sim_params_t q = prm;
        q.p3_f_min_hz = 2.0;
        q.p3_f_max_hz = 16.0;
        q.p3_points_per_octave = 1u;
        sim_case_t cases[SIM_P3_CASES];
        (void)sim_p3_cases(&q, cases);
        static sim_p3_case_t host, pil;
        use(&q, false);
        rc_host = sim_p3_run_case(&q, &cases[0], &host);
        use(&q, true);
        rc_pil = sim_p3_run_case(&q, &cases[0], &pil);
        if (rc_host != 0 || rc_pil != 0 || host.n_points != pil.n_points) {
            fail("P3 run failed");
        }
        for (size_t i = 0u; i < host.n_points && i < pil.n_points; i++) {
            char name[64];
            snprintf(name, sizeof name, "gain at %.2f Hz [dB]", host.points[i].f_hz);
            same(name, host.points[i].gain_db, pil.points[i].gain_db);
            snprintf(name, sizeof name, "phase at %.2f Hz [deg]", host.points[i].f_hz);
            same(name, host.points[i].phase_deg, pil.points[i].phase_deg);
            snprintf(name, sizeof name, "clipped at %.2f Hz", host.points[i].f_hz);
            same_u(name, host.points[i].clipped, pil.points[i].clipped);
        }
        print_counts("P3");
    }
    if (p4) {
        printf("P4 (knee swing, zero torque) over CiA 402\n");
        static sim_p4_result_t host, pil;
        use(&prm, false);
        rc_host = sim_p4_run_rows(&prm, &host, NULL);
        use(&prm, true);
        rc_pil = sim_p4_run_rows(&prm, &pil, NULL);
        if (rc_host != 0 || rc_pil != 0) {
            fail("P4 run failed");
        }
        same("RMS torque, full [N m]", host.rms_full, pil.rms_full);
        same("RMS torque, none [N m]", host.rms_none, pil.rms_none);
        same_u("faults seen, full", host.health_full.fault, pil.health_full.fault);
        same_u("faults seen, none", host.health_none.fault, pil.health_none.fault);
        print_counts("P4");
    }
    printf("  MCU ticks of the last run %u; drive part phase %u, fault cause %u\n", g.mcu_ticks,
           (unsigned)g.last_phase, (unsigned)g.last_cause);
    stop_qemu();
    if (g.failed) {
        printf("FAIL: %s\n", g.why);
        return 1;
    }
    printf("%s: %d figure(s) differ\n", mismatches == 0 ? "PASS" : "FAIL", mismatches);
    return mismatches == 0 ? 0 : 1;
}
