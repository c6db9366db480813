// SPDX-License-Identifier: Apache-2.0
/*
 * can_util.h - what the CAN programs (fja_can, fja_node, fja_vdrive) share:
 * opening an interface with a clear message, waiting for a frame, parsing
 * numbers from the command line, and the exit codes.
 */
#ifndef CAN_UTIL_H
#define CAN_UTIL_H

#include <stdbool.h>
#include <stdint.h>

#include "fja_hal_socketcan.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Exit codes of the CAN programs. */
enum {
    CU_EXIT_OK = 0,
    CU_EXIT_FAIL = 1,       /**< anything else that failed (message says what) */
    CU_EXIT_USAGE = 2,      /**< bad arguments */
    CU_EXIT_NO_IFACE = 3,   /**< no such interface (or not a CAN interface) */
    CU_EXIT_DOWN = 4,       /**< the interface is down */
    CU_EXIT_SILENT = 5,     /**< the node did not answer in time */
    CU_EXIT_BUS_OFF = 6,    /**< the controller is bus-off (or error-passive: see message) */
    CU_EXIT_ERROR_FRAME = 7 /**< the node answered with an ERROR frame */
};

/**
 * Open ifname; on failure print "prog: <reason>" on stderr and return the
 * exit code for it (CU_EXIT_NO_IFACE, CU_EXIT_DOWN, CU_EXIT_FAIL); 0 when open.
 */
int cu_open(fja_hal_sc_t *sc, const char *ifname, const char *prog);

/**
 * Wait up to timeout_ms for one frame: 1 and *f filled, 0 on timeout, or a
 * negative fja_err_t (the message in sc->last_error).
 * @retval 1 *f holds a frame
 * @retval 0 timeout_ms passed with none
 * @retval FJA_ERR_HAL_NOT_READY the port is not open
 * @retval FJA_ERR_HAL_IO poll or the socket reported an error
 */
int cu_wait(fja_hal_sc_t *sc, fja_hal_can_frame_t *f, int timeout_ms);

/** Decimal integer in [lo, hi]; false on anything else. */
bool cu_parse_u32(const char *s, uint32_t lo, uint32_t hi, uint32_t *out);

/** Finite number in [lo, hi]; false on anything else. */
bool cu_parse_f64(const char *s, double lo, double hi, double *out);

/** Catch SIGINT and SIGTERM: from then on cu_stopping() turns true when one arrives. */
void cu_catch_signals(void);

/** Whether SIGINT or SIGTERM has arrived since cu_catch_signals. */
bool cu_stopping(void);

/** "123#DEADBEEF"-style text of a frame, as candump prints it. */
void cu_frame_text(const fja_hal_can_frame_t *f, char *buf, uint32_t len);

#ifdef __cplusplus
}
#endif

#endif /* CAN_UTIL_H */
