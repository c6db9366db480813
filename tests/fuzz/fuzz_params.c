// SPDX-License-Identifier: Apache-2.0
/*
 * fuzz_params.c - libFuzzer target: the parameter record decoder
 * (fja_params_decode).  The first byte says whether to patch the CRC of
 * the rest (so that the fuzzer reaches the value checks, not only the
 * CRC); the rest is the record.  Invariants: a record of the current
 * version that decodes encodes back to the same bytes (an older one, to a
 * current record of the same configuration), and its configuration
 * initialises an application; one that does not decode leaves the output
 * untouched.  Seeds: default_record (version 1, migrated), default_record_v2.
 */
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "fja_params.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (size < 1u || size > 4096u) {
        return 0;
    }
    static uint8_t rec[4096];
    const size_t len = size - 1u;
    memcpy(rec, &data[1], len);
    if ((data[0] & 1u) != 0u && len >= FJA_PARAMS_RECORD) {
        uint32_t crc = fja_params_crc32(0u, rec, 12u);
        crc = fja_params_crc32(crc, &rec[FJA_PARAMS_HEADER], 4u * FJA_PARAMS_COUNT);
        rec[12] = (uint8_t)(crc & 0xFFu);
        rec[13] = (uint8_t)((crc >> 8) & 0xFFu);
        rec[14] = (uint8_t)((crc >> 16) & 0xFFu);
        rec[15] = (uint8_t)(crc >> 24);
    }
    static fja_app_cfg_t cfg;
    static fja_app_cfg_t untouched;
    memset(&cfg, 0x5A, sizeof cfg);
    memcpy(&untouched, &cfg, sizeof cfg);
    uint32_t seq = 0xDEADBEEFu;
    const int rc = fja_params_decode(rec, len, &cfg, &seq);
    if (rc != FJA_OK) {
        if (memcmp(&cfg, &untouched, sizeof cfg) != 0 || seq != 0xDEADBEEFu) {
            abort();
        }
        return 0;
    }
    /* A record of this version encodes back to itself; an older one (a
     * migrated version 1) encodes to a current record that decodes to the
     * same configuration and sequence. */
    uint8_t again[FJA_PARAMS_RECORD];
    if (fja_params_encode(&cfg, seq, again, sizeof again) != (int)FJA_PARAMS_RECORD) {
        abort();
    }
    if ((rec[4] | (rec[5] << 8)) == (int)FJA_PARAMS_VERSION) {
        if (memcmp(again, rec, FJA_PARAMS_RECORD) != 0) {
            abort();
        }
    } else {
        static fja_app_cfg_t migrated;
        uint32_t seq2 = 0u;
        uint8_t twice[FJA_PARAMS_RECORD];
        if (fja_params_decode(again, sizeof again, &migrated, &seq2) != FJA_OK || seq2 != seq ||
            fja_params_encode(&migrated, seq2, twice, sizeof twice) != (int)FJA_PARAMS_RECORD ||
            memcmp(twice, again, FJA_PARAMS_RECORD) != 0) {
            abort();
        }
    }
    static fja_app_t app;
    if (fja_app_init(&app, &cfg) != FJA_OK) {
        abort();
    }
    return 0;
}
