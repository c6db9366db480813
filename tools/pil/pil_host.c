// SPDX-License-Identifier: Apache-2.0
/*
 * pil_host.c - the host side the processor-in-the-loop runners share (see
 * pil_host.h).
 */
#define _POSIX_C_SOURCE 200809L
#include "pil_host.h"

#include <errno.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <sys/wait.h>
#include <unistd.h>

#include "sim_protocols.h"

void pil_host_fail(pil_host_t *h, const char *what)
{
    if (!h->failed) {
        h->failed = true;
        snprintf(h->why, sizeof h->why, "%s", what);
        fprintf(stderr, "%s: %s\n", h->prog, what);
    }
}

/* ---- QEMU ---------------------------------------------------------------- */

bool pil_host_start_qemu(pil_host_t *h, const char *qemu, const char *image, unsigned shift)
{
    char dir[] = "/tmp/fja_pil.XXXXXX";
    if (mkdtemp(dir) == NULL) {
        pil_host_fail(h, "mkdtemp failed");
        return false;
    }
    char path[sizeof dir + 16];
    snprintf(path, sizeof path, "%s/link", dir);
    const int ls = socket(AF_UNIX, SOCK_STREAM, 0);
    struct sockaddr_un sa = {.sun_family = AF_UNIX};
    snprintf(sa.sun_path, sizeof sa.sun_path, "%s", path);
    if (ls < 0 || bind(ls, (struct sockaddr *)&sa, sizeof sa) != 0 || listen(ls, 1) != 0) {
        pil_host_fail(h, "cannot listen on the link socket");
        return false;
    }
    char chardev[sizeof path + 48];
    snprintf(chardev, sizeof chardev, "socket,id=pil,path=%s", path);
    char icount[32];
    snprintf(icount, sizeof icount, "shift=%u,align=off,sleep=off", shift);
    h->qemu = fork();
    if (h->qemu == 0) {
        execlp(qemu, qemu, "-M", "netduinoplus2", "-display", "none", "-monitor", "none", "-icount",
               icount, "-chardev", chardev, "-serial", "chardev:pil", "-kernel", image,
               (char *)NULL);
        fprintf(stderr, "%s: cannot run %s: %s\n", h->prog, qemu, strerror(errno));
        _exit(127);
    }
    if (h->qemu < 0) {
        pil_host_fail(h, "fork failed");
        return false;
    }
    h->fd = accept(ls, NULL, NULL);
    close(ls);
    unlink(path);
    rmdir(dir);
    if (h->fd < 0) {
        pil_host_fail(h, "QEMU did not connect to the link socket");
        return false;
    }
    return true;
}

void pil_host_stop_qemu(pil_host_t *h)
{
    if (h->fd >= 0) {
        close(h->fd);
        h->fd = -1;
    }
    if (h->qemu > 0) {
        kill(h->qemu, SIGTERM);
        (void)waitpid(h->qemu, NULL, 0);
        h->qemu = 0;
    }
}

/* ---- the link ----------------------------------------------------------- */

bool pil_host_send(pil_host_t *h, const uint8_t *p, size_t n)
{
    while (n > 0u) {
        const ssize_t w = write(h->fd, p, n);
        if (w < 0 && errno == EINTR) {
            continue;
        }
        if (w <= 0) {
            pil_host_fail(h, "write to the QEMU socket failed");
            return false;
        }
        p += w;
        n -= (size_t)w;
    }
    return true;
}

bool pil_host_receive(pil_host_t *h, pil_host_rx_t (*feed)(void *rx, uint8_t byte), void *rx,
                      const uint32_t *crc_errors)
{
    for (;;) {
        uint8_t in[256];
        const ssize_t r = read(h->fd, in, sizeof in);
        if (r < 0 && errno == EINTR) {
            continue;
        }
        if (r <= 0) {
            pil_host_fail(h, "the firmware stopped answering (QEMU socket closed)");
            return false;
        }
        for (ssize_t i = 0; i < r; i++) {
            const pil_host_rx_t s = feed(rx, in[i]);
            if (s == PIL_HOST_RX_MORE) {
                continue;
            }
            if (i + 1 != r) {
                pil_host_fail(h, "bytes after an UP frame: the link is out of step");
                return false;
            }
            if (s == PIL_HOST_RX_MALFORMED) {
                pil_host_fail(h, "malformed UP frame");
                return false;
            }
            return true;
        }
        if (*crc_errors != 0u) {
            pil_host_fail(h, "UP frame with a bad CRC");
            return false;
        }
    }
}

/* ---- counts and figures --------------------------------------------------- */

void pil_host_count(pil_host_t *h, uint32_t tick_instr)
{
    h->ticks++;
    h->instr_sum += tick_instr;
    if (tick_instr < h->instr_min) {
        h->instr_min = tick_instr;
    }
    if (tick_instr > h->instr_max) {
        h->instr_max = tick_instr;
    }
}

static void reset_counts(pil_host_t *h)
{
    h->ticks = 0u;
    h->instr_sum = 0u;
    h->instr_min = UINT32_MAX;
    h->instr_max = 0u;
}

static void print_counts(const pil_host_t *h, const char *name)
{
    if (h->ticks > 0u) {
        printf("  %s: %llu PIL ticks; instructions per tick (%s) min %u mean %.0f max %u\n", name,
               (unsigned long long)h->ticks, h->instr_span, h->instr_min,
               (double)h->instr_sum / (double)h->ticks, h->instr_max);
    }
}

void pil_host_figure(pil_host_t *h, const char *what, double host, double pil, double floor_)
{
    bool ok;
    if (h->tol_rel < 0.0) {
        /* the same computation: equal bit for bit, both NaN included */
        ok = memcmp(&host, &pil, sizeof host) == 0;
        printf("  %-30s in-process %-24.17g PIL %-24.17g %s\n", what, host, pil,
               ok ? "identical" : "DIFFERS");
    } else {
        /* relative, with a floor for figures near zero */
        const double d = fabs(pil - host);
        const double lim = h->tol_rel * fmax(fabs(host), floor_);
        ok = isfinite(host) && isfinite(pil) && d <= lim;
        printf("  %-28s in-process %14.7g   PIL %14.7g   |diff| %9.3g  (limit %8.3g) %s\n", what,
               host, pil, d, lim, ok ? "ok" : "DIFFERS");
    }
    if (!ok) {
        h->mismatches++;
    }
}

void pil_host_count_figure(pil_host_t *h, const char *what, unsigned long host, unsigned long pil)
{
    const bool ok = host == pil;
    printf("  %-30s in-process %-24lu PIL %-24lu %s\n", what, host, pil,
           ok ? "identical" : "DIFFERS");
    if (!ok) {
        h->mismatches++;
    }
}

/* ---- the protocols ------------------------------------------------------ */

static void use_host(pil_host_t *h, sim_params_t *prm)
{
    h->use(h, prm, false);
}

static void use_pil(pil_host_t *h, sim_params_t *prm)
{
    h->use(h, prm, true);
    reset_counts(h);
}

void pil_host_p1(pil_host_t *h, sim_params_t *prm)
{
    printf("P1 (full controller, zero torque, velocity source)%s\n", h->over);
    static sim_p1_row_t host, pil;
    use_host(h, prm);
    const int rc_host = sim_p1_run_row(prm, SIM_CONTROL_FULL, &host);
    use_pil(h, prm);
    const int rc_pil = sim_p1_run_row(prm, SIM_CONTROL_FULL, &pil);
    use_host(h, prm);
    if (rc_host != 0 || rc_pil != 0) {
        pil_host_fail(h, "P1 run failed");
    }
    for (unsigned i = 0u; i < SIM_P1_POINTS; i++) {
        char name[64];
        snprintf(name, sizeof name, "tau_r at %+.3f rad/s [N m]", host.omega_rad_s[i]);
        pil_host_figure(h, name, host.tau_r_nm[i], pil.tau_r_nm[i], 1.0e-4);
    }
    pil_host_figure(h, "a1 [N m]", host.a1, pil.a1, 1.0e-5);
    pil_host_figure(h, "a2 [N m]", host.a2, pil.a2, 1.0e-5);
    pil_host_figure(h, "a3 [N m s/rad]", host.a3, pil.a3, 1.0e-5);
    print_counts(h, "P1");
}

void pil_host_p3(pil_host_t *h, const sim_params_t *prm, double f_min_hz, double f_max_hz)
{
    printf("P3 (grounded joint, 1 N m sine)%s\n", h->over);
    sim_params_t q = *prm;
    q.p3_f_min_hz = f_min_hz;
    q.p3_f_max_hz = f_max_hz;
    q.p3_points_per_octave = 1u;
    sim_case_t cases[SIM_P3_CASES];
    (void)sim_p3_cases(&q, cases);
    static sim_p3_case_t host, pil;
    use_host(h, &q);
    const int rc_host = sim_p3_run_case(&q, &cases[0], &host);
    use_pil(h, &q);
    const int rc_pil = sim_p3_run_case(&q, &cases[0], &pil);
    use_host(h, &q);
    if (rc_host != 0 || rc_pil != 0 || host.n_points != pil.n_points) {
        pil_host_fail(h, "P3 run failed");
    }
    for (size_t i = 0u; i < host.n_points && i < pil.n_points; i++) {
        char name[64];
        snprintf(name, sizeof name, "gain at %.2f Hz [dB]", host.points[i].f_hz);
        pil_host_figure(h, name, host.points[i].gain_db, pil.points[i].gain_db, 0.1);
        snprintf(name, sizeof name, "phase at %.2f Hz [deg]", host.points[i].f_hz);
        pil_host_figure(h, name, host.points[i].phase_deg, pil.points[i].phase_deg, 1.0);
        if (h->exact_counts) {
            snprintf(name, sizeof name, "clipped at %.2f Hz", host.points[i].f_hz);
            pil_host_count_figure(h, name, host.points[i].clipped, pil.points[i].clipped);
        }
    }
    print_counts(h, "P3");
}

void pil_host_p4(pil_host_t *h, sim_params_t *prm)
{
    printf("P4 (knee swing, zero torque)%s\n", h->over);
    static sim_p4_result_t host, pil;
    use_host(h, prm);
    const int rc_host = sim_p4_run_rows(prm, &host, NULL);
    use_pil(h, prm);
    const int rc_pil = sim_p4_run_rows(prm, &pil, NULL);
    use_host(h, prm);
    if (rc_host != 0 || rc_pil != 0) {
        pil_host_fail(h, "P4 run failed");
    }
    pil_host_figure(h, "RMS torque, full [N m]", host.rms_full, pil.rms_full, host.rms_full);
    pil_host_figure(h, "RMS torque, none [N m]", host.rms_none, pil.rms_none, host.rms_none);
    if (h->exact_counts) {
        pil_host_count_figure(h, "faults seen, full", host.health_full.fault,
                              pil.health_full.fault);
        pil_host_count_figure(h, "faults seen, none", host.health_none.fault,
                              pil.health_none.fault);
    }
    print_counts(h, "P4");
}

int pil_host_finish(pil_host_t *h)
{
    pil_host_stop_qemu(h);
    if (h->failed) {
        printf("FAIL: %s\n", h->why);
        return 1;
    }
    printf("%s: %d figure(s) %s\n", h->mismatches == 0 ? "PASS" : "FAIL", h->mismatches,
           h->tol_rel < 0.0 ? "differ" : "outside the tolerance");
    return h->mismatches == 0 ? 0 : 1;
}

/* ---- the command line ------------------------------------------------------ */

bool pil_host_parse(int argc, char **argv, bool tol, pil_host_args_t *a)
{
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--qemu") == 0 && i + 1 < argc) {
            a->qemu = argv[++i];
        } else if (strcmp(argv[i], "--image") == 0 && i + 1 < argc) {
            a->image = argv[++i];
        } else if (strcmp(argv[i], "--shift") == 0 && i + 1 < argc) {
            a->shift = (unsigned)strtoul(argv[++i], NULL, 10);
        } else if (strcmp(argv[i], "--p1") == 0) {
            a->p1 = true;
        } else if (strcmp(argv[i], "--p3") == 0) {
            a->p3 = true;
        } else if (strcmp(argv[i], "--p4") == 0) {
            a->p4 = true;
        } else if (strcmp(argv[i], "--short") == 0) {
            a->quick = true;
        } else if (tol && strcmp(argv[i], "--tol-rel") == 0 && i + 1 < argc) {
            a->tol_rel = strtod(argv[++i], NULL);
        } else {
            return false;
        }
    }
    return a->image != NULL && (a->p1 || a->p3 || a->p4) && (!tol || a->tol_rel >= 0.0);
}
