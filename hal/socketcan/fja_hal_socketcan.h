// SPDX-License-Identifier: Apache-2.0
/*
 * fja_hal_socketcan.h - HAL backend: a CAN port and a clock on Linux.
 *
 * The CAN port (fja_hal_can.h) over a SocketCAN raw socket, non-blocking;
 * the clock (fja_hal_clock.h) over CLOCK_MONOTONIC.  Every Linux include of
 * the project sits in fja_hal_socketcan.c; this header needs none, so the
 * programs that use it (tools/node, tools/vdrive, tools/can) stay plain C.
 *
 * Opening checks, in order, and says which failed (FJA_ERR_HAL_SC_* and a
 * message naming the interface and the errno text): the name (NAME), that
 * the interface exists (NO_IFACE), that it is a CAN interface (NOT_CAN),
 * that it is up (DOWN), the socket, its options and the bind (SOCKET).
 *
 * The port receives every frame on the interface except its own (the
 * kernel's loopback delivers a frame one socket sends to the others on the
 * same host, as the bus delivers it to the other nodes), and the kernel's
 * error frames, which it does not hand on: it keeps from them the bus state
 * (warning, passive, bus-off, restarted) and counts them.  send: FULL when
 * the transmit queue is full (ENOBUFS / EAGAIN), IO when the interface went
 * down or off the bus (the message in last_error).  receive: EMPTY when
 * nothing waits, IO when the interface went down.  status: the state and
 * error counters from the kernel's netlink data (libsocketcan:
 * can_get_state, can_get_berr_counter); STOPPED while the interface is
 * down; an interface without CAN netlink data (vcan) reports error-active
 * with zero counters while it is up; rx_overruns counts the frames the
 * socket's receive queue dropped (SO_RXQ_OVFL).
 *
 * The functions of the bound parts never block and do not allocate; status
 * does a netlink round trip (call it from the program's loop, not per frame).
 */
#ifndef FJA_HAL_SOCKETCAN_H
#define FJA_HAL_SOCKETCAN_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "fja_hal.h"

#ifdef __cplusplus
extern "C" {
#endif

/*
 * Failures of opening or configuring an interface (fja_err.h):
 * FJA_ERR_HAL_SC_NAME (empty or too long an interface name),
 * FJA_ERR_HAL_SC_NO_IFACE (no such interface), FJA_ERR_HAL_SC_NOT_CAN (the
 * interface is not a CAN interface), FJA_ERR_HAL_SC_DOWN (the interface is
 * down: ip link set IF up), FJA_ERR_HAL_SC_SOCKET (socket, setsockopt or
 * bind failed, see the message), FJA_ERR_HAL_SC_PERM (not permitted:
 * setting the bit rate needs CAP_NET_ADMIN), FJA_ERR_HAL_SC_NETLINK
 * (libsocketcan could not read or set the interface).
 */

typedef struct {
    int fd;
    int ifindex;
    char ifname[16];
    fja_hal_can_state_t err_state; /**< from the last error frames */
    uint32_t error_frames;         /**< error frames seen */
    uint32_t rx_dropped;           /**< the kernel's drop count (SO_RXQ_OVFL), last seen */
    int last_errno;                /**< errno of the last failed system call, 0 if none */
    char last_error[160];          /**< what failed last, in words */
} fja_hal_sc_t;

/**
 * Open ifname (see the header comment).  Returns FJA_OK or a
 * FJA_ERR_HAL_SC_* code; the message is in sc->last_error either way it fails.
 * sc->fd is -1 on failure.
 * @retval FJA_OK open and bound
 * @retval FJA_ERR_HAL_SC_NAME sc is NULL, or ifname NULL, empty or too long
 * @retval FJA_ERR_HAL_SC_NO_IFACE no such interface
 * @retval FJA_ERR_HAL_SC_NOT_CAN not a CAN interface
 * @retval FJA_ERR_HAL_SC_DOWN the interface is down
 * @retval FJA_ERR_HAL_SC_SOCKET its flags could not be read, or socket, setsockopt or bind failed
 */
int fja_hal_sc_open(fja_hal_sc_t *sc, const char *ifname);

/** Close the socket (safe on a port that failed to open). */
void fja_hal_sc_close(fja_hal_sc_t *sc);

/** The bound CAN port. */
fja_hal_can_t fja_hal_sc_port(fja_hal_sc_t *sc);

/** A CLOCK_MONOTONIC clock part (microseconds; no context). */
fja_hal_clock_t fja_hal_sc_clock(void);

/** CLOCK_MONOTONIC now, in microseconds. */
uint64_t fja_hal_sc_now_us(void);

/** The descriptor to poll for frames. */
int fja_hal_sc_fd(const fja_hal_sc_t *sc);

/** An acceptance filter: a frame of the format `extended` passes when
 *  (its id & mask) == (id & mask); remote frames pass as data frames do. */
typedef struct {
    uint32_t id;
    uint32_t mask;
    bool extended;
} fja_hal_sc_filter_t;

#define FJA_HAL_SC_MAX_FILTERS 8u

/**
 * Replace the open socket's acceptance filters by f[0..n-1] (CAN_RAW_FILTER,
 * the kernel's): from then only the frames that pass one of them are
 * received (error frames as before).  A bus shared by many devices then
 * wakes this program only for its own traffic.
 * @retval FJA_OK
 * @retval FJA_ERR_HAL_ARG      sc or f NULL, n 0 or above FJA_HAL_SC_MAX_FILTERS
 * @retval FJA_ERR_HAL_SC_SOCKET setsockopt failed (sc->last_error); the port stays
 *                               open with its filters as before
 */
int fja_hal_sc_set_filters(fja_hal_sc_t *sc, const fja_hal_sc_filter_t *f, size_t n);

/**
 * Whether ifname exists, is a CAN interface and is up, without opening it;
 * msg (may be NULL) gets the reason.
 * @retval FJA_OK it exists, is CAN and is up
 * @retval FJA_ERR_HAL_SC_NAME ifname NULL, empty or too long
 * @retval FJA_ERR_HAL_SC_NO_IFACE no such interface
 * @retval FJA_ERR_HAL_SC_SOCKET its flags could not be read
 * @retval FJA_ERR_HAL_SC_NOT_CAN not a CAN interface
 * @retval FJA_ERR_HAL_SC_DOWN the interface is down
 */
int fja_hal_sc_check_iface(const char *ifname, char *msg, size_t msg_len);

/** Words for a fja_hal_can_state_t ("error-active", "bus-off", ...). */
const char *fja_hal_can_state_name(fja_hal_can_state_t s);

#ifdef __cplusplus
}
#endif

#endif /* FJA_HAL_SOCKETCAN_H */
