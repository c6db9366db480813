// SPDX-License-Identifier: Apache-2.0
/*
 * pil_host.h - the host side the processor-in-the-loop runners share
 * (fja_pil.c: the board image; fja_pil402.c: the CiA 402 image).
 *
 *   - QEMU: the image on netduinoplus2 with -icount shift=N (deterministic),
 *     its USART1 on a Unix socket this program listens on;
 *   - the link: the bytes of one DOWN frame out, the bytes of one UP frame
 *     in through the runner's own receiver (the two links frame alike:
 *     sync byte, length, CRC; their frames differ);
 *   - a figure: compared and printed, in-process against PIL, either within
 *     a relative tolerance or bit for bit;
 *   - the drivers of P1, P3 and P4: each protocol run twice with the same
 *     parameters, in process and PIL (the runner's use() chooses which),
 *     and every figure compared;
 *   - the instructions per tick that the image reports, min / mean / max.
 *
 * One pil_host_t a program, statically allocated; not thread-safe.  The
 * first failure is kept (pil_host_fail) and ends the run's exchanges.
 */
#ifndef FJA_PIL_HOST_H
#define FJA_PIL_HOST_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include <sys/types.h>

#include "sim_params.h"

/** What a runner's receiver says of one byte (pil_host_receive). */
typedef enum {
    PIL_HOST_RX_MORE = 0,     /**< no complete frame yet */
    PIL_HOST_RX_FRAME = 1,    /**< a complete frame, decoded */
    PIL_HOST_RX_MALFORMED = 2 /**< a complete frame whose contents do not decode */
} pil_host_rx_t;

typedef struct pil_host pil_host_t;

struct pil_host {
    /* set by the runner */
    const char *prog;       /**< the messages' prefix, "fja_pil" */
    const char *instr_span; /**< what the per-tick count spans, for the print */
    const char *over;       /**< appended to each protocol's title: "" or " over CiA 402" */
    double tol_rel;    /**< >= 0: |pil - host| <= tol_rel * max(|host|, floor); < 0: bit for bit */
    bool exact_counts; /**< also compare P3's clip counts and P4's faults seen */
    /** Before a run: pil false for the in-process run, true for the PIL run. */
    void (*use)(pil_host_t *h, sim_params_t *prm, bool pil);
    /* kept here */
    int fd;
    pid_t qemu;
    bool failed;
    char why[200];
    int mismatches;
    uint64_t ticks, instr_sum;
    uint32_t instr_min, instr_max;
};

/** A pil_host_t before its start: no socket, no QEMU, counts clear. */
#define PIL_HOST_INIT                     \
    {                                     \
        .fd = -1, .instr_min = UINT32_MAX \
    }

/** Keep the first failure (printed to stderr with the prefix); later ones are dropped. */
void pil_host_fail(pil_host_t *h, const char *what);

/** Start QEMU on image with the link's socket connected; false (and the failure kept) if not. */
bool pil_host_start_qemu(pil_host_t *h, const char *qemu, const char *image, unsigned shift);

/** Close the link and end QEMU (SIGTERM, reaped); safe when either never started. */
void pil_host_stop_qemu(pil_host_t *h);

/** Write all n bytes to the link; false (failure kept) when the socket fails. */
bool pil_host_send(pil_host_t *h, const uint8_t *p, size_t n);

/**
 * Read the link until feed(rx, byte) answers PIL_HOST_RX_FRAME; false (failure
 * kept) when the socket closes, bytes follow the frame in the same read (the
 * link is out of step), the frame is malformed, or *crc_errors (the
 * receiver's count of dropped frames) is non-zero after a read.
 */
bool pil_host_receive(pil_host_t *h, pil_host_rx_t (*feed)(void *rx, uint8_t byte), void *rx,
                      const uint32_t *crc_errors);

/** Count one PIL tick of tick_instr instructions. */
void pil_host_count(pil_host_t *h, uint32_t tick_instr);

/** Compare a figure (tol_rel, floor_: see above; floor_ unused bit for bit) and print it. */
void pil_host_figure(pil_host_t *h, const char *what, double host, double pil, double floor_);

/** Compare a count, which must be equal, and print it. */
void pil_host_count_figure(pil_host_t *h, const char *what, unsigned long host, unsigned long pil);

/** P1, full controller: the ten velocities' tau_r and the fit a1..a3. */
void pil_host_p1(pil_host_t *h, sim_params_t *prm);

/** P3 on the grounded joint, one point an octave from f_min_hz to f_max_hz. */
void pil_host_p3(pil_host_t *h, const sim_params_t *prm, double f_min_hz, double f_max_hz);

/** P4, both rows: the RMS torques. */
void pil_host_p4(pil_host_t *h, sim_params_t *prm);

/** Stop QEMU and print the verdict; the exit status, 0 only with no failure and no mismatch. */
int pil_host_finish(pil_host_t *h);

/** The command line the runners share; tol_rel only when tol is true. */
typedef struct {
    const char *qemu, *image;
    unsigned shift;
    bool p1, p3, p4, quick;
    double tol_rel;
} pil_host_args_t;

/** Parse argv into a (its defaults as given); false on a usage error. */
bool pil_host_parse(int argc, char **argv, bool tol, pil_host_args_t *a);

#endif /* FJA_PIL_HOST_H */
