// SPDX-License-Identifier: Apache-2.0
/*
 * fuzz_sim_params.c - libFuzzer target: the simulator's parameter-file
 * parser (host_sim/sim_params.c, sim_params_load_stream, then
 * sim_params_validate).  Invariants: no crash or undefined behaviour, and
 * the error message is a terminated string within its buffer.
 */
#define _POSIX_C_SOURCE 200809L /* fmemopen */
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sim_params.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (size == 0u || size > 65536u) {
        return 0;
    }
    FILE *f = fmemopen((void *)(uintptr_t)data, size, "r");
    if (f == NULL) {
        return 0;
    }
    static sim_params_t p;
    sim_params_default(&p);
    char err[256];
    memset(err, 0x7F, sizeof err);
    const int rc = sim_params_load_stream(&p, f, "fuzz", err, sizeof err);
    fclose(f);
    if (rc != 0 && memchr(err, '\0', sizeof err) == NULL) {
        abort();
    }
    if (rc == 0) {
        memset(err, 0x7F, sizeof err);
        if (sim_params_validate(&p, err, sizeof err) != 0 &&
            memchr(err, '\0', sizeof err) == NULL) {
            abort();
        }
    }
    return 0;
}
