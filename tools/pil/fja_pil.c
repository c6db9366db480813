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
#include "fja_board_params.h"
#include "fja_can_proto.h"
#include "fja_pil_link.h"
#include "sim_params.h"
#include "sim_protocols.h"

/* ---- the link ----------------------------------------------------------- */

typedef struct {
    bool remote;
    int fd;
    pid_t qemu;
    fja_hal_can_frame_t pending[FJA_PIL_MAX_CAN];
    unsigned n_pending;
    uint16_t seq;
    uint64_t ticks;
    uint64_t instr_sum;
    uint32_t instr_min, instr_max;
    bool failed;
    char why[160];
} pil_t;

static pil_t g = {.fd = -1, .instr_min = UINT32_MAX};

static void fail(const char *what)
{
    if (!g.failed) {
        g.failed = true;
        snprintf(g.why, sizeof g.why, "%s", what);
        fprintf(stderr, "fja_pil: %s\n", what);
    }
}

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

static bool receive_up(fja_pil_up_t *u)
{
    fja_pil_rx_t rx;
    fja_pil_rx_init(&rx, FJA_PIL_SYNC_UP);
    for (;;) {
        uint8_t in[64];
        const ssize_t r = read(g.fd, in, sizeof in);
        if (r < 0 && errno == EINTR) {
            continue;
        }
        if (r <= 0) {
            fail("the firmware stopped answering (QEMU socket closed)");
            return false;
        }
        for (ssize_t i = 0; i < r; i++) {
            if (fja_pil_rx_feed(&rx, in[i])) {
                if (i + 1 != r) {
                    fail("bytes after an UP frame: the link is out of step");
                    return false;
                }
                if (!fja_pil_decode_up(rx.buf, rx.need, u)) {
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

static bool exchange(const fja_pil_down_t *d, fja_pil_up_t *u)
{
    if (g.failed) {
        return false;
    }
    uint8_t buf[FJA_PIL_DOWN_MAX];
    const size_t n = fja_pil_encode_down(d, buf);
    if (n == 0u) {
        fail("a DOWN frame could not be encoded");
        return false;
    }
    return send_all(buf, n) && receive_up(u);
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
    g.seq = 0u;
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
    g.ticks++;
    g.instr_sum += u.tick_instr;
    if (u.tick_instr < g.instr_min) {
        g.instr_min = u.tick_instr;
    }
    if (u.tick_instr > g.instr_max) {
        g.instr_max = u.tick_instr;
    }
}

/* ---- QEMU ---------------------------------------------------------------- */

static bool start_qemu(const char *qemu, const char *image, unsigned shift)
{
    char dir[] = "/tmp/fja_pil.XXXXXX";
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
        fprintf(stderr, "fja_pil: cannot run %s: %s\n", qemu, strerror(errno));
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
    fja_pil_up_t hello;
    if (!receive_up(&hello) || hello.ticks != 0u) {
        fail("the firmware did not say hello");
        return false;
    }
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

static double tol_rel = 1e-3;
static int mismatches;

/* |pil - host| <= tol_rel * max(|host|, floor): relative, with a floor for
 * figures near zero. */
static void compare(const char *what, double host, double pil, double floor_)
{
    const double d = fabs(pil - host);
    const double lim = tol_rel * fmax(fabs(host), floor_);
    const bool ok = isfinite(host) && isfinite(pil) && d <= lim;
    printf("  %-28s in-process %14.7g   PIL %14.7g   |diff| %9.3g  (limit %8.3g) %s\n", what, host,
           pil, d, lim, ok ? "ok" : "DIFFERS");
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
        printf("  %s: %llu PIL ticks; instructions per tick (interrupt entry to end of step) "
               "min %u mean %.0f max %u\n",
               name, (unsigned long long)g.ticks, g.instr_min,
               (double)g.instr_sum / (double)g.ticks, g.instr_max);
    }
}

static int usage(void)
{
    fprintf(stderr, "usage: fja_pil --qemu PROG --image ELF [--shift N] [--p1] [--p3] [--p4] "
                    "[--short] [--tol-rel X]\n");
    return 2;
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
        } else if (strcmp(argv[i], "--short") == 0) {
            quick = true;
        } else if (strcmp(argv[i], "--p3") == 0) {
            p3 = true;
        } else if (strcmp(argv[i], "--p4") == 0) {
            p4 = true;
        } else if (strcmp(argv[i], "--tol-rel") == 0 && i + 1 < argc) {
            tol_rel = strtod(argv[++i], NULL);
        } else {
            return usage();
        }
    }
    if (image == NULL || (!p1 && !p3 && !p4) || !(tol_rel >= 0.0)) {
        return usage();
    }
    signal(SIGPIPE, SIG_IGN);
    if (!start_qemu(qemu, image, shift)) {
        stop_qemu();
        return 1;
    }
    printf("fja_pil: %s on %s -M netduinoplus2 -icount shift=%u; relative tolerance %g\n", image,
           qemu, shift, tol_rel);

    sim_params_t prm;
    sim_params_default(&prm);
    /* The PIL image holds one design, the grounded bench's shared default
     * (fja_board_params_pil): every joint class runs it here, so the host
     * and the image step the same configuration (checked at each reset). */
    prm.class_designs = 0u;
    if (quick) {
        prm.p1_discard_s = 0.5;
        prm.p1_average_s = 0.5;
        prm.p3_settle_s = 0.5;
        prm.p3_min_window_s = 0.5;
        prm.p3_min_periods = 4u;
        prm.p4_discard_s = 1.0;
        prm.p4_average_s = 2.0;
    }
    int rc_host = 0, rc_pil = 0;

    if (p1) {
        printf("P1 (full controller, zero torque, velocity source)\n");
        sim_p1_row_t host, pil;
        rc_host = sim_p1_run_row(&prm, SIM_CONTROL_FULL, &host);
        (void)host;
        g.remote = true;
        reset_counts();
        rc_pil = sim_p1_run_row(&prm, SIM_CONTROL_FULL, &pil);
        g.remote = false;
        if (rc_host != 0 || rc_pil != 0) {
            fail("P1 run failed");
        }
        for (unsigned i = 0u; i < SIM_P1_POINTS; i++) {
            char name[64];
            snprintf(name, sizeof name, "tau_r at %+.3f rad/s [N m]", host.omega_rad_s[i]);
            compare(name, host.tau_r_nm[i], pil.tau_r_nm[i], 1.0e-4);
        }
        compare("a1 [N m]", host.a1, pil.a1, 1.0e-5);
        compare("a2 [N m]", host.a2, pil.a2, 1.0e-5);
        compare("a3 [N m s/rad]", host.a3, pil.a3, 1.0e-5);
        print_counts("P1");
    }
    if (p3) {
        /* P3 on the grounded joint, octaves up to 8 Hz. */
        printf("P3 (grounded joint, 1 N m sine)\n");
        sim_params_t q = prm;
        q.p3_f_min_hz = quick ? 2.0 : 1.0;
        q.p3_f_max_hz = 8.0;
        q.p3_points_per_octave = 1u;
        sim_case_t cases[SIM_P3_CASES];
        (void)sim_p3_cases(&q, cases);
        static sim_p3_case_t host, pil;
        rc_host = sim_p3_run_case(&q, &cases[0], &host);
        g.remote = true;
        reset_counts();
        rc_pil = sim_p3_run_case(&q, &cases[0], &pil);
        g.remote = false;
        if (rc_host != 0 || rc_pil != 0 || host.n_points != pil.n_points) {
            fail("P3 run failed");
        }
        for (size_t i = 0u; i < host.n_points && i < pil.n_points; i++) {
            char name[64];
            snprintf(name, sizeof name, "gain at %.2f Hz [dB]", host.points[i].f_hz);
            compare(name, host.points[i].gain_db, pil.points[i].gain_db, 0.1);
            snprintf(name, sizeof name, "phase at %.2f Hz [deg]", host.points[i].f_hz);
            compare(name, host.points[i].phase_deg, pil.points[i].phase_deg, 1.0);
        }
        print_counts("P3");
    }
    if (p4) {
        printf("P4 (knee swing, zero torque)\n");
        sim_p4_result_t host, pil;
        rc_host = sim_p4_run_rows(&prm, &host, NULL);
        g.remote = true;
        reset_counts();
        rc_pil = sim_p4_run_rows(&prm, &pil, NULL);
        g.remote = false;
        if (rc_host != 0 || rc_pil != 0) {
            fail("P4 run failed");
        }
        compare("RMS torque, full [N m]", host.rms_full, pil.rms_full, host.rms_full);
        compare("RMS torque, none [N m]", host.rms_none, pil.rms_none, host.rms_none);
        print_counts("P4");
    }
    stop_qemu();
    if (g.failed) {
        printf("FAIL: %s\n", g.why);
        return 1;
    }
    printf("%s: %d figure(s) outside the tolerance\n", mismatches == 0 ? "PASS" : "FAIL",
           mismatches);
    return mismatches == 0 ? 0 : 1;
}
