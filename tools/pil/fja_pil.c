// SPDX-License-Identifier: Apache-2.0
/*
 * fja_pil.c - processor-in-the-loop runs: the host's plant simulator
 * (host_sim) against the firmware image running on QEMU's emulated STM32F405
 * (netduinoplus2, -icount: deterministic), one lock-step exchange per tick
 * over the emulated USART1 (hal/pil/fja_pil_link.h).
 *
 *   fja_pil --qemu qemu-system-arm --image fja_stm32f405_pil.elf [--shift N]
 *           [--p1] [--p3] [--p4] [--short] [--tol-rel X]
 *
 *   --p1     P1, full controller, all ten velocities
 *   --p3     P3, grounded joint, 1, 2, 4 and 8 Hz (with --short: 2, 4, 8 Hz)
 *   --p4     P4, both rows
 *   --short  shorter windows (P1 0.5 s settle + 0.5 s average per velocity,
 *            P3 0.5 s settle and a 0.5 s / 4-period window, P4 1 s + 2 s):
 *            the same comparison in about a fifth of the ticks (ctest -L pil)
 *
 * Each protocol runs twice with the same parameters: in-process (the host's
 * own build of fja_app_step, as fja_sim runs it) and PIL, and the figures
 * are printed side by side with their difference.  The exit status is 0
 * only when every PIL figure agrees with the in-process one within the
 * tolerance (see docs/board.md, processor-in-the-loop, for why the two can differ at
 * all) and no exchange failed.
 *
 * How: this program is linked with --wrap for fja_app_init, fja_app_command
 * and fja_app_step, so the protocols' own code (sim_p1.c, sim_p3.c, sim_p4.c)
 * runs unchanged.  In PIL mode the wrappers pass each accepted command on as
 * the CAN frame the protocol defines (fja_can_proto.h), to be received by
 * the firmware at the start of its next tick, exactly where an in-process
 * command takes effect; each step sends the encoder readings latched by the
 * simulator's HAL and applies the current the firmware answers with.  The
 * host's own fja_app instance still validates the commands (a command the
 * host refuses is not sent) but never steps.
 */
#define _POSIX_C_SOURCE 200809L
#include <signal.h>
#include <stdbool.h>
#include <stdio.h>
#include <string.h>

#include "fja_app.h"
#include "fja_board_params.h"
#include "fja_can_proto.h"
#include "fja_pil_link.h"
#include "pil_host.h"
#include "sim_params.h"
#include "sim_protocols.h"

/* ---- the link ----------------------------------------------------------- */

typedef struct {
    pil_host_t h;
    bool remote;
    fja_hal_can_frame_t pending[FJA_PIL_MAX_CAN];
    unsigned n_pending;
} pil_t;

static pil_t g = {.h = PIL_HOST_INIT};

static void fail(const char *what)
{
    pil_host_fail(&g.h, what);
}

/* This link's receiver for pil_host_receive: one UP frame, decoded into *u. */
typedef struct {
    fja_pil_rx_t rx;
    fja_pil_up_t *u;
} up_rx_t;

static pil_host_rx_t feed_up(void *arg, uint8_t byte)
{
    up_rx_t *r = arg;
    if (!fja_pil_rx_feed(&r->rx, byte)) {
        return PIL_HOST_RX_MORE;
    }
    return fja_pil_decode_up(r->rx.buf, r->rx.need, r->u) ? PIL_HOST_RX_FRAME
                                                          : PIL_HOST_RX_MALFORMED;
}

static bool receive_up(fja_pil_up_t *u)
{
    up_rx_t r = {.u = u};
    fja_pil_rx_init(&r.rx, FJA_PIL_SYNC_UP);
    return pil_host_receive(&g.h, feed_up, &r, &r.rx.crc_errors);
}

static bool exchange(const fja_pil_down_t *d, fja_pil_up_t *u)
{
    if (g.h.failed) {
        return false;
    }
    uint8_t buf[FJA_PIL_DOWN_MAX];
    const size_t n = fja_pil_encode_down(d, buf);
    if (n == 0u) {
        fail("a DOWN frame could not be encoded");
        return false;
    }
    return pil_host_send(&g.h, buf, n) && receive_up(u);
}

/* ---- the wrapped application entries ------------------------------------ */

int __real_fja_app_init(fja_app_t *app, const fja_app_cfg_t *cfg);
int __wrap_fja_app_init(fja_app_t *app, const fja_app_cfg_t *cfg);
int __real_fja_app_command(fja_app_t *app, const fja_cmd_t *cmd);
int __wrap_fja_app_command(fja_app_t *app, const fja_cmd_t *cmd);
void __real_fja_app_step(fja_app_t *app, fja_hal_t *hal);
void __wrap_fja_app_step(fja_app_t *app, fja_hal_t *hal);

int __wrap_fja_app_init(fja_app_t *app, const fja_app_cfg_t *cfg)
{
    const int rc = __real_fja_app_init(app, cfg);
    if (rc != 0 || !g.remote) {
        return rc;
    }
    /* The image boots with fja_board_params_pil (the firmware's defaults and
     * the grounded flag, which the RESET frame carries): a run that needs any
     * other configuration cannot run in PIL. */
    fja_app_cfg_t fw;
    fja_board_params_pil(&fw, cfg->joint_grounded);
    if (memcmp(cfg, &fw, sizeof fw) != 0) {
        fail("the run's firmware configuration differs from the PIL image's");
    }
    g.n_pending = 0u;
    fja_pil_down_t d = {.flags = (uint8_t)(FJA_PIL_DOWN_RESET |
                                           (cfg->joint_grounded ? FJA_PIL_DOWN_GROUNDED : 0u))};
    fja_pil_up_t u;
    if (exchange(&d, &u) && u.ticks != 0u) {
        fail("the firmware did not reset");
    }
    return rc;
}

int __wrap_fja_app_command(fja_app_t *app, const fja_cmd_t *cmd)
{
    const int rc = __real_fja_app_command(app, cmd);
    if (rc != 0 || !g.remote) {
        return rc;
    }
    if (g.n_pending >= FJA_PIL_MAX_CAN) {
        fail("more commands in one tick than the link carries");
        return rc;
    }
    if (fja_can_encode_cmd(app->cfg->can_node_id, cmd, &g.pending[g.n_pending]) != 0) {
        fail("a command has no CAN frame");
        return rc;
    }
    g.n_pending++;
    return rc;
}

void __wrap_fja_app_step(fja_app_t *app, fja_hal_t *hal)
{
    if (!g.remote) {
        __real_fja_app_step(app, hal);
        return;
    }
    fja_hal_encoder_t m, j;
    const int rc = fja_hal_read_encoders(hal, &m, &j);
    fja_pil_down_t d = {
        .flags = (uint8_t)((rc == 0 && m.valid ? FJA_PIL_DOWN_MOTOR_VALID : 0u) |
                           (rc == 0 && j.valid ? FJA_PIL_DOWN_JOINT_VALID : 0u)),
        .motor_raw = m.raw,
        .joint_raw = j.raw,
        .motor_seq = m.seq,
        .joint_seq = j.seq,
        .n_can = (uint8_t)g.n_pending,
    };
    memcpy(d.can, g.pending, sizeof d.can);
    g.n_pending = 0u;
    fja_pil_up_t u = {.current_a = 0.0f, .flags = FJA_PIL_UP_FAULT_OUTPUT};
    if (!exchange(&d, &u)) {
        u = (fja_pil_up_t){.current_a = 0.0f, .flags = FJA_PIL_UP_FAULT_OUTPUT};
    }
    (void)fja_hal_set_current(hal, u.current_a);
    fja_hal_set_fault_output(hal, (u.flags & FJA_PIL_UP_FAULT_OUTPUT) != 0u);
    /* What the protocols read of the application: the controller's flags. */
    app->tel.ctrl.status = u.status;
    app->tel.ctrl.fault = u.fault;
    app->tel.current_cmd_a = u.current_a;
    app->tel.ticks = u.ticks;
    pil_host_count(&g.h, u.tick_instr);
}

/* ---- the runs ----------------------------------------------------------- */

/* In process the wrappers pass every call to the application; PIL they
 * carry it over the link. */
static void use(pil_host_t *h, sim_params_t *prm, bool pil)
{
    (void)h;
    (void)prm;
    g.remote = pil;
}

static int usage(void)
{
    fprintf(stderr, "usage: fja_pil --qemu PROG --image ELF [--shift N] [--p1] [--p3] [--p4] "
                    "[--short] [--tol-rel X]\n");
    return 2;
}

int main(int argc, char **argv)
{
    pil_host_args_t a = {.qemu = "qemu-system-arm", .tol_rel = 1e-3};
    if (!pil_host_parse(argc, argv, true, &a)) {
        return usage();
    }
    g.h.prog = "fja_pil";
    g.h.instr_span = "interrupt entry to end of step";
    g.h.over = "";
    g.h.tol_rel = a.tol_rel;
    g.h.use = use;
    signal(SIGPIPE, SIG_IGN);
    fja_pil_up_t hello;
    if (!pil_host_start_qemu(&g.h, a.qemu, a.image, a.shift) || !receive_up(&hello) ||
        hello.ticks != 0u) {
        fail("the firmware did not say hello");
        pil_host_stop_qemu(&g.h);
        return 1;
    }
    printf("fja_pil: %s on %s -M netduinoplus2 -icount shift=%u; relative tolerance %g\n", a.image,
           a.qemu, a.shift, a.tol_rel);

    sim_params_t prm;
    sim_params_default(&prm);
    /* The PIL image holds one design, the shared one of no class
     * (fja_board_params_pil): every joint class runs it here, so the host
     * and the image step the same configuration (checked at each reset). */
    prm.class_designs = 0u;
    if (a.quick) {
        prm.p1_discard_s = 0.5;
        prm.p1_average_s = 0.5;
        prm.p3_settle_s = 0.5;
        prm.p3_min_window_s = 0.5;
        prm.p3_min_periods = 4u;
        prm.p4_discard_s = 1.0;
        prm.p4_average_s = 2.0;
    }
    if (a.p1) {
        pil_host_p1(&g.h, &prm);
    }
    if (a.p3) {
        /* P3 on the grounded joint, octaves up to 8 Hz. */
        pil_host_p3(&g.h, &prm, a.quick ? 2.0 : 1.0, 8.0);
    }
    if (a.p4) {
        pil_host_p4(&g.h, &prm);
    }
    return pil_host_finish(&g.h);
}
