// SPDX-License-Identifier: Apache-2.0
/*
 * can_util.c - see can_util.h.
 */
#define _POSIX_C_SOURCE 200809L

#include "can_util.h"

#include <errno.h>
#include <math.h>
#include <poll.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

int cu_open(fja_hal_sc_t *sc, const char *ifname, const char *prog)
{
    const int rc = fja_hal_sc_open(sc, ifname);
    if (rc == FJA_OK) {
        return 0;
    }
    fprintf(stderr, "%s: %s\n", prog, sc->last_error);
    switch (rc) {
    case FJA_ERR_HAL_SC_NO_IFACE:
    case FJA_ERR_HAL_SC_NOT_CAN:
    case FJA_ERR_HAL_SC_NAME:
        return CU_EXIT_NO_IFACE;
    case FJA_ERR_HAL_SC_DOWN:
        return CU_EXIT_DOWN;
    default:
        return CU_EXIT_FAIL;
    }
}

int cu_wait(fja_hal_sc_t *sc, fja_hal_can_frame_t *f, int timeout_ms)
{
    const fja_hal_can_t port = fja_hal_sc_port(sc);
    const uint64_t end = fja_hal_sc_now_us() + (uint64_t)(timeout_ms > 0 ? timeout_ms : 0) * 1000u;
    for (;;) {
        const int rc = port.api->receive(port.ctx, f);
        if (rc == FJA_OK) {
            return 1;
        }
        if (rc != FJA_ERR_HAL_EMPTY) {
            return rc;
        }
        const uint64_t now = fja_hal_sc_now_us();
        if (now >= end) {
            return 0;
        }
        struct pollfd p = {.fd = fja_hal_sc_fd(sc), .events = POLLIN};
        const int left_ms = (int)((end - now + 999u) / 1000u);
        if (poll(&p, 1, left_ms) < 0 && errno != EINTR) {
            snprintf(sc->last_error, sizeof sc->last_error, "%s: poll: %s", sc->ifname,
                     strerror(errno));
            return FJA_ERR_HAL_IO;
        }
        if ((p.revents & (POLLERR | POLLHUP | POLLNVAL)) != 0) {
            /* The next receive names the error. */
            const int rc2 = port.api->receive(port.ctx, f);
            return rc2 == FJA_OK ? 1 : (rc2 == FJA_ERR_HAL_EMPTY ? FJA_ERR_HAL_IO : rc2);
        }
    }
}

bool cu_parse_u32(const char *s, uint32_t lo, uint32_t hi, uint32_t *out)
{
    if (s == NULL || *s == '\0') {
        return false;
    }
    char *end = NULL;
    errno = 0;
    const unsigned long long v = strtoull(s, &end, 0);
    if (errno != 0 || *end != '\0' || s[0] == '-' || v < lo || v > hi) {
        return false;
    }
    *out = (uint32_t)v;
    return true;
}

bool cu_parse_f64(const char *s, double lo, double hi, double *out)
{
    if (s == NULL || *s == '\0') {
        return false;
    }
    char *end = NULL;
    errno = 0;
    const double v = strtod(s, &end);
    if (errno != 0 || *end != '\0' || !isfinite(v) || v < lo || v > hi) {
        return false;
    }
    *out = v;
    return true;
}

void cu_frame_text(const fja_hal_can_frame_t *f, char *buf, uint32_t len)
{
    int n = snprintf(buf, len, f->extended ? "%08X#" : "%03X#", (unsigned)f->id);
    if (f->rtr) {
        snprintf(buf + n, len - (uint32_t)n, "R");
        return;
    }
    for (uint8_t i = 0; i < f->dlc && n + 3 < (int)len; ++i) {
        n += snprintf(buf + n, len - (uint32_t)n, "%02X", f->data[i]);
    }
}

static volatile sig_atomic_t g_stop;

static void on_signal(int sig)
{
    (void)sig;
    g_stop = 1;
}

void cu_catch_signals(void)
{
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal;
    (void)sigaction(SIGINT, &sa, NULL);
    (void)sigaction(SIGTERM, &sa, NULL);
}

bool cu_stopping(void)
{
    return g_stop != 0;
}
