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
#include <signal.h>
#include <stdbool.h>
#include <stdio.h>
#include <string.h>

#include "fja_app.h"
#include "fja_board_cia402.h"
#include "fja_board_drive_cfg.h"
#include "fja_can_proto.h"
#include "fja_co_frame.h"
#include "fja_co_sync.h"
#include "fja_hal_cia402_cfg.h"
#include "fja_pil402_link.h"
#include "node_joint.h"
#include "pil_host.h"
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
    pil_host_t h;
    fja_hal_cia402_cfg_t dcfg;
    vd402_t d;
    queue_t held;   /* the MCU's 11-bit frames, not yet given to the drive */
    queue_t to_mcu; /* the drive's frames for the next DOWN */
    queue_t cmds;   /* command frames for the next DOWN */
    bool comm_due;  /* a tick ended: the drive's clock advances before the next SYNC */
    uint32_t mcu_ticks;
    uint8_t last_phase, last_cause;
} pil_t;

static pil_t g = {.h = PIL_HOST_INIT};

static void fail(const char *what)
{
    pil_host_fail(&g.h, what);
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

/* This link's receiver for pil_host_receive: one UP frame, decoded into *u. */
typedef struct {
    fja_pil402_rx_t rx;
    fja_pil402_up_t *u;
} up_rx_t;

static pil_host_rx_t feed_up(void *arg, uint8_t byte)
{
    up_rx_t *r = arg;
    if (!fja_pil402_rx_feed(&r->rx, byte)) {
        return PIL_HOST_RX_MORE;
    }
    return fja_pil402_decode_up(r->rx.buf, r->rx.need, r->u) ? PIL_HOST_RX_FRAME
                                                             : PIL_HOST_RX_MALFORMED;
}

static bool receive_up(fja_pil402_up_t *u)
{
    static up_rx_t r;
    r.u = u;
    fja_pil402_rx_init(&r.rx, FJA_PIL402_SYNC_UP);
    return pil_host_receive(&g.h, feed_up, &r, &r.rx.crc_errors);
}

/* One exchange: kind, the command frames then the drive's; the answer's
 * 11-bit frames into held. */
static bool exchange(uint8_t kind, fja_pil402_up_t *u)
{
    if (g.h.failed) {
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
    if (!pil_host_send(&g.h, buf, n) || !receive_up(u)) {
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
    g.mcu_ticks = u.ticks;
    pil_host_count(&g.h, u.tick_instr);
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

/* ---- the runs ----------------------------------------------------------- */

static sim_remote_t host_remote, pil_remote;

static void use(pil_host_t *h, sim_params_t *prm, bool pil)
{
    (void)h;
    prm->remote = pil ? &pil_remote : &host_remote;
}

static int usage(void)
{
    fprintf(stderr, "usage: fja_pil402 --qemu PROG --image ELF [--shift N] [--p1] [--p3] [--p4] "
                    "[--short]\n");
    return 2;
}

int main(int argc, char **argv)
{
    pil_host_args_t a = {.qemu = "qemu-system-arm"};
    if (!pil_host_parse(argc, argv, false, &a)) {
        return usage();
    }
    g.h.prog = "fja_pil402";
    g.h.instr_span = "interrupt entry to the SYNC out";
    g.h.over = " over CiA 402";
    g.h.tol_rel = -1.0; /* bit for bit */
    g.h.exact_counts = true;
    g.h.use = use;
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
    static fja_pil402_up_t hello;
    if (!pil_host_start_qemu(&g.h, a.qemu, a.image, a.shift) || !receive_up(&hello) ||
        hello.ticks != 0u) {
        fail("the firmware did not say hello");
        pil_host_stop_qemu(&g.h);
        return 1;
    }
    /* the hello's frames: a start-up that the host's RESET begins again */
    g.held.n = 0u;
    printf("fja_pil402: %s on %s -M netduinoplus2 -icount shift=%u; drive node %u; figures "
           "must be bit-identical\n",
           a.image, a.qemu, a.shift, (unsigned)g.dcfg.node_id);

    sim_params_t prm;
    sim_params_default(&prm);
    if (a.quick) {
        prm.p1_discard_s = 0.2;
        prm.p1_average_s = 0.2;
        prm.p3_settle_s = 0.2;
        prm.p3_min_window_s = 0.25;
        prm.p3_min_periods = 2u;
        prm.p4_discard_s = 1.0;
        prm.p4_average_s = 1.0;
    }
    if (a.p1) {
        pil_host_p1(&g.h, &prm);
    }
    if (a.p3) {
        pil_host_p3(&g.h, &prm, 2.0, 16.0);
    }
    if (a.p4) {
        pil_host_p4(&g.h, &prm);
    }
    printf("  MCU ticks of the last run %u; drive part phase %u, fault cause %u\n", g.mcu_ticks,
           (unsigned)g.last_phase, (unsigned)g.last_cause);
    return pil_host_finish(&g.h);
}
