// SPDX-License-Identifier: Apache-2.0
/*
 * pil_record.c - the parameter record a board stores for a given joint
 * encoder, for the cost report's runs of the board image (cost_report.py
 * --joint): the board's defaults (fja_board_params) with joint_enc.modulus
 * and joint_enc.counts_per_rev set to 2^bits, as the simulator's hires
 * reference sets them (host_sim/sim_loop.c), encoded as fja_params_save
 * would store it (sequence 1).  The image then boots on it unmodified: the
 * cost report writes it into the emulated parameter sector before the
 * core starts (tools/pil/board_run.py).
 *
 *   fja_pil_record --joint-bits N --out FILE
 *
 * N: 14 (the AS5047P) or FJA_BISS_POS_BITS_MIN..MAX (BiSS-C).  The record
 * is decoded again and checked (fja_params_decode runs fja_app_init's
 * checks on it); exit 0 when it is written, 1 otherwise.
 */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fja_board_params.h"
#include "fja_params.h"

int main(int argc, char **argv)
{
    long bits = -1;
    const char *out = NULL;
    for (int i = 1; i + 1 < argc; i += 2) {
        if (strcmp(argv[i], "--joint-bits") == 0) {
            bits = strtol(argv[i + 1], NULL, 10);
        } else if (strcmp(argv[i], "--out") == 0) {
            out = argv[i + 1];
        }
    }
    if (bits < 8 || bits > 32 || out == NULL || argc != 5) {
        fprintf(stderr, "usage: fja_pil_record --joint-bits 8..32 --out FILE\n");
        return 1;
    }
    fja_app_cfg_t cfg;
    fja_board_params(&cfg);
    const uint64_t m = UINT64_C(1) << bits;
    cfg.joint_enc.modulus = m;
    cfg.joint_enc.counts_per_rev = (float)m;
    uint8_t rec[FJA_PARAMS_RECORD];
    const int n = fja_params_encode(&cfg, 1u, rec, sizeof rec);
    fja_app_cfg_t back;
    uint32_t seq = 0u;
    if (n != (int)FJA_PARAMS_RECORD || fja_params_decode(rec, sizeof rec, &back, &seq) != FJA_OK) {
        fprintf(stderr, "fja_pil_record: the configuration with a %ld-bit joint is refused\n",
                bits);
        return 1;
    }
    FILE *f = fopen(out, "wb");
    if (f == NULL || fwrite(rec, 1, sizeof rec, f) != sizeof rec || fclose(f) != 0) {
        fprintf(stderr, "fja_pil_record: cannot write %s\n", out);
        return 1;
    }
    return 0;
}
