// SPDX-License-Identifier: Apache-2.0
/*
 * fja_hal_socketcan.c - the SocketCAN CAN port and the CLOCK_MONOTONIC
 * clock (see fja_hal_socketcan.h).  The only file that includes Linux
 * headers.  Every system call is checked and its failure named.
 */
#include "fja_hal_socketcan.h"

#include <errno.h>
#include <libsocketcan.h>
#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/netlink.h>
#include <linux/can/raw.h>
#include <net/if_arp.h>
#include <net/if.h>
#include <stdio.h>
#include <string.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <sys/uio.h>
#include <time.h>
#include <unistd.h>

static int fail(fja_hal_sc_t *sc, int code, const char *what)
{
    sc->last_errno = errno;
    snprintf(sc->last_error, sizeof sc->last_error, "%s: %s: %s", sc->ifname, what,
             strerror(errno));
    if (sc->fd >= 0) {
        close(sc->fd);
        sc->fd = -1;
    }
    return code;
}

static void say(char *msg, size_t len, const char *fmt, const char *ifname, const char *why)
{
    if (msg != NULL && len > 0u) {
        snprintf(msg, len, fmt, ifname, why);
    }
}

/* Interface flags and hardware type through an ioctl on a throwaway socket. */
static int iface_info(const char *ifname, short *flags, unsigned short *hwtype, int *err)
{
    const int s = socket(PF_CAN, SOCK_RAW | SOCK_CLOEXEC, CAN_RAW);
    if (s < 0) {
        *err = errno;
        return -1;
    }
    struct ifreq ifr;
    memset(&ifr, 0, sizeof ifr);
    strncpy(ifr.ifr_name, ifname, IFNAMSIZ - 1);
    int rc = ioctl(s, SIOCGIFFLAGS, &ifr);
    if (rc == 0) {
        *flags = ifr.ifr_flags;
        rc = ioctl(s, SIOCGIFHWADDR, &ifr);
        *hwtype = ifr.ifr_hwaddr.sa_family;
    }
    *err = errno;
    close(s);
    return rc;
}

int fja_hal_sc_check_iface(const char *ifname, char *msg, size_t msg_len)
{
    if (ifname == NULL || ifname[0] == '\0' || strlen(ifname) >= IFNAMSIZ) {
        say(msg, msg_len, "%s%s", "", "empty or too long an interface name");
        return FJA_ERR_HAL_SC_NAME;
    }
    if (if_nametoindex(ifname) == 0u) {
        say(msg, msg_len, "%s: %s", ifname, "no such interface");
        return FJA_ERR_HAL_SC_NO_IFACE;
    }
    short flags = 0;
    unsigned short hw = 0;
    int err = 0;
    if (iface_info(ifname, &flags, &hw, &err) != 0) {
        say(msg, msg_len, "%s: cannot read the interface flags: %s", ifname, strerror(err));
        return FJA_ERR_HAL_SC_SOCKET;
    }
    if (hw != ARPHRD_CAN) {
        say(msg, msg_len, "%s: %s", ifname, "not a CAN interface");
        return FJA_ERR_HAL_SC_NOT_CAN;
    }
    if ((flags & IFF_UP) == 0) {
        say(msg, msg_len, "%s: %s", ifname, "interface is down (ip link set it up)");
        return FJA_ERR_HAL_SC_DOWN;
    }
    return FJA_OK;
}

int fja_hal_sc_open(fja_hal_sc_t *sc, const char *ifname)
{
    if (sc == NULL) {
        return FJA_ERR_HAL_SC_NAME;
    }
    memset(sc, 0, sizeof *sc);
    sc->fd = -1;
    sc->err_state = FJA_HAL_CAN_ERROR_ACTIVE;
    const int rc = fja_hal_sc_check_iface(ifname, sc->last_error, sizeof sc->last_error);
    if (rc != FJA_OK) {
        return rc;
    }
    strncpy(sc->ifname, ifname, sizeof sc->ifname - 1u);
    sc->ifindex = (int)if_nametoindex(ifname);

    sc->fd = socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW);
    if (sc->fd < 0) {
        return fail(sc, FJA_ERR_HAL_SC_SOCKET, "socket(PF_CAN, SOCK_RAW, CAN_RAW)");
    }
    const can_err_mask_t err_mask =
        CAN_ERR_TX_TIMEOUT | CAN_ERR_CRTL | CAN_ERR_BUSOFF | CAN_ERR_RESTARTED | CAN_ERR_ACK;
    if (setsockopt(sc->fd, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &err_mask, sizeof err_mask) != 0) {
        return fail(sc, FJA_ERR_HAL_SC_SOCKET, "setsockopt(CAN_RAW_ERR_FILTER)");
    }
    const int one = 1;
    if (setsockopt(sc->fd, SOL_SOCKET, SO_RXQ_OVFL, &one, sizeof one) != 0) {
        return fail(sc, FJA_ERR_HAL_SC_SOCKET, "setsockopt(SO_RXQ_OVFL)");
    }
    struct sockaddr_can addr;
    memset(&addr, 0, sizeof addr);
    addr.can_family = AF_CAN;
    addr.can_ifindex = sc->ifindex;
    if (bind(sc->fd, (struct sockaddr *)&addr, sizeof addr) != 0) {
        return fail(sc, FJA_ERR_HAL_SC_SOCKET, "bind");
    }
    return FJA_OK;
}

void fja_hal_sc_close(fja_hal_sc_t *sc)
{
    if (sc != NULL && sc->fd >= 0) {
        close(sc->fd);
        sc->fd = -1;
    }
}

int fja_hal_sc_set_filters(fja_hal_sc_t *sc, const fja_hal_sc_filter_t *f, size_t n)
{
    if (sc == NULL || f == NULL || n == 0u || n > FJA_HAL_SC_MAX_FILTERS) {
        return FJA_ERR_HAL_ARG;
    }
    struct can_filter rf[FJA_HAL_SC_MAX_FILTERS];
    for (size_t i = 0; i < n; ++i) {
        const canid_t m = f[i].extended ? CAN_EFF_MASK : CAN_SFF_MASK;
        rf[i].can_id = (f[i].extended ? CAN_EFF_FLAG : 0u) | (f[i].id & m);
        rf[i].can_mask = CAN_EFF_FLAG | (f[i].mask & m);
    }
    if (setsockopt(sc->fd, SOL_CAN_RAW, CAN_RAW_FILTER, rf, (socklen_t)(n * sizeof rf[0])) != 0) {
        sc->last_errno = errno;
        snprintf(sc->last_error, sizeof sc->last_error, "%s: setsockopt(CAN_RAW_FILTER): %s",
                 sc->ifname, strerror(errno));
        return FJA_ERR_HAL_SC_SOCKET;
    }
    return FJA_OK;
}

int fja_hal_sc_fd(const fja_hal_sc_t *sc)
{
    return sc != NULL ? sc->fd : -1;
}

static void note(fja_hal_sc_t *sc, const char *what)
{
    sc->last_errno = errno;
    snprintf(sc->last_error, sizeof sc->last_error, "%s: %s: %s", sc->ifname, what,
             strerror(errno));
}

static int sc_send(void *ctx, const fja_hal_can_frame_t *frame)
{
    fja_hal_sc_t *sc = ctx;
    if (sc->fd < 0 || frame->dlc > 8u) {
        return sc->fd < 0 ? FJA_ERR_HAL_NOT_READY : FJA_ERR_HAL_ARG;
    }
    struct can_frame cf;
    memset(&cf, 0, sizeof cf);
    cf.can_id =
        frame->extended ? ((frame->id & CAN_EFF_MASK) | CAN_EFF_FLAG) : (frame->id & CAN_SFF_MASK);
    if (frame->rtr) {
        cf.can_id |= CAN_RTR_FLAG;
    }
    cf.len = frame->dlc;
    memcpy(cf.data, frame->data, frame->dlc);
    const ssize_t n = write(sc->fd, &cf, sizeof cf);
    if (n == (ssize_t)sizeof cf) {
        return FJA_OK;
    }
    if (n < 0 && (errno == ENOBUFS || errno == EAGAIN)) {
        return FJA_ERR_HAL_FULL;
    }
    note(sc, n < 0 ? "write" : "short write");
    return FJA_ERR_HAL_IO;
}

/* Bus state from a kernel error frame. */
static void take_error_frame(fja_hal_sc_t *sc, const struct can_frame *cf)
{
    sc->error_frames++;
    if ((cf->can_id & CAN_ERR_BUSOFF) != 0u) {
        sc->err_state = FJA_HAL_CAN_BUS_OFF;
    } else if ((cf->can_id & CAN_ERR_RESTARTED) != 0u) {
        sc->err_state = FJA_HAL_CAN_ERROR_ACTIVE;
    } else if ((cf->can_id & CAN_ERR_CRTL) != 0u) {
        const uint8_t c = cf->data[1];
        if ((c & (CAN_ERR_CRTL_RX_PASSIVE | CAN_ERR_CRTL_TX_PASSIVE)) != 0u) {
            sc->err_state = FJA_HAL_CAN_ERROR_PASSIVE;
        } else if ((c & (CAN_ERR_CRTL_RX_WARNING | CAN_ERR_CRTL_TX_WARNING)) != 0u) {
            sc->err_state = FJA_HAL_CAN_ERROR_WARNING;
        } else if ((c & CAN_ERR_CRTL_ACTIVE) != 0u) {
            sc->err_state = FJA_HAL_CAN_ERROR_ACTIVE;
        }
    }
}

static int sc_receive(void *ctx, fja_hal_can_frame_t *frame)
{
    fja_hal_sc_t *sc = ctx;
    if (sc->fd < 0) {
        return FJA_ERR_HAL_NOT_READY;
    }
    /* Error frames are taken here and not handed on: at most a few per
     * call, so the call stays bounded. */
    for (int tries = 0; tries < 8; ++tries) {
        struct can_frame cf;
        char ctrl[CMSG_SPACE(sizeof(uint32_t))];
        struct iovec iov = {.iov_base = &cf, .iov_len = sizeof cf};
        struct msghdr msg = {
            .msg_iov = &iov, .msg_iovlen = 1, .msg_control = ctrl, .msg_controllen = sizeof ctrl};
        const ssize_t n = recvmsg(sc->fd, &msg, MSG_DONTWAIT);
        if (n < 0) {
            if (errno == EAGAIN || errno == EWOULDBLOCK) {
                return FJA_ERR_HAL_EMPTY;
            }
            note(sc, "recvmsg");
            return FJA_ERR_HAL_IO;
        }
        for (struct cmsghdr *c = CMSG_FIRSTHDR(&msg); c != NULL; c = CMSG_NXTHDR(&msg, c)) {
            if (c->cmsg_level == SOL_SOCKET && c->cmsg_type == SO_RXQ_OVFL) {
                memcpy(&sc->rx_dropped, CMSG_DATA(c), sizeof sc->rx_dropped);
            }
        }
        if (n != (ssize_t)sizeof cf) {
            continue; /* not a classical frame (CAN FD is not enabled on the socket) */
        }
        if ((cf.can_id & CAN_ERR_FLAG) != 0u) {
            take_error_frame(sc, &cf);
            continue;
        }
        memset(frame, 0, sizeof *frame);
        frame->extended = (cf.can_id & CAN_EFF_FLAG) != 0u;
        frame->rtr = (cf.can_id & CAN_RTR_FLAG) != 0u;
        frame->id = cf.can_id & (frame->extended ? CAN_EFF_MASK : CAN_SFF_MASK);
        frame->dlc = cf.len <= 8u ? cf.len : 8u;
        memcpy(frame->data, cf.data, frame->dlc);
        return FJA_OK;
    }
    return FJA_ERR_HAL_EMPTY;
}

static int sc_status(void *ctx, fja_hal_can_status_t *st)
{
    fja_hal_sc_t *sc = ctx;
    memset(st, 0, sizeof *st);
    st->rx_overruns = sc->rx_dropped;
    char msg[96];
    const int up = fja_hal_sc_check_iface(sc->ifname, msg, sizeof msg);
    if (up == FJA_ERR_HAL_SC_DOWN) {
        st->state = FJA_HAL_CAN_STOPPED;
        return FJA_OK;
    }
    if (up != FJA_OK) {
        st->state = FJA_HAL_CAN_STOPPED;
        snprintf(sc->last_error, sizeof sc->last_error, "%s", msg);
        return FJA_ERR_HAL_IO;
    }
    int state = 0;
    if (can_get_state(sc->ifname, &state) != 0) {
        /* No CAN netlink data (vcan): up means error-active. */
        st->state = FJA_HAL_CAN_ERROR_ACTIVE;
        return FJA_OK;
    }
    switch (state) {
    case CAN_STATE_ERROR_ACTIVE:
        st->state = FJA_HAL_CAN_ERROR_ACTIVE;
        break;
    case CAN_STATE_ERROR_WARNING:
        st->state = FJA_HAL_CAN_ERROR_WARNING;
        break;
    case CAN_STATE_ERROR_PASSIVE:
        st->state = FJA_HAL_CAN_ERROR_PASSIVE;
        break;
    case CAN_STATE_BUS_OFF:
        st->state = FJA_HAL_CAN_BUS_OFF;
        break;
    default:
        st->state = FJA_HAL_CAN_STOPPED;
        break;
    }
    struct can_berr_counter bc;
    if (can_get_berr_counter(sc->ifname, &bc) == 0) {
        st->tx_errors = bc.txerr;
        st->rx_errors = bc.rxerr;
    }
    return FJA_OK;
}

static const fja_hal_can_api_t k_sc_can = {
    .send = sc_send,
    .receive = sc_receive,
    .status = sc_status,
};

fja_hal_can_t fja_hal_sc_port(fja_hal_sc_t *sc)
{
    return (fja_hal_can_t){.api = &k_sc_can, .ctx = sc};
}

uint64_t fja_hal_sc_now_us(void)
{
    struct timespec ts;
    (void)clock_gettime(CLOCK_MONOTONIC, &ts); /* cannot fail for CLOCK_MONOTONIC */
    return (uint64_t)ts.tv_sec * 1000000u + (uint64_t)ts.tv_nsec / 1000u;
}

static uint64_t clock_now(void *ctx)
{
    (void)ctx;
    return fja_hal_sc_now_us();
}

static const fja_hal_clock_api_t k_sc_clock = {.now_us = clock_now};

fja_hal_clock_t fja_hal_sc_clock(void)
{
    return (fja_hal_clock_t){.api = &k_sc_clock, .ctx = NULL};
}

const char *fja_hal_can_state_name(fja_hal_can_state_t s)
{
    switch (s) {
    case FJA_HAL_CAN_ERROR_ACTIVE:
        return "error-active";
    case FJA_HAL_CAN_ERROR_WARNING:
        return "error-warning";
    case FJA_HAL_CAN_ERROR_PASSIVE:
        return "error-passive";
    case FJA_HAL_CAN_BUS_OFF:
        return "bus-off";
    case FJA_HAL_CAN_STOPPED:
        return "stopped (interface down)";
    default:
        return "unknown";
    }
}
