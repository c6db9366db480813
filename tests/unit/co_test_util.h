// SPDX-License-Identifier: Apache-2.0
/*
 * co_test_util.h - frame helpers shared by the tests of firmware/canopen/.
 */
#ifndef CO_TEST_UTIL_H
#define CO_TEST_UTIL_H

#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "fja_co_frame.h"

/* A frame from its identifier and bytes: F(0x585, 0x60, 0x17, 0x10, 0x00, ...). */
#define CO_FRAME(id_, ...) \
    co_frame((id_), (const uint8_t[]){__VA_ARGS__}, (uint8_t)sizeof((const uint8_t[]){__VA_ARGS__}))

/* The same, as a pointer to a frame that lives until the end of the enclosing block. */
#define CO_PFRAME(id_, ...)                                                    \
    co_frame_fill(&(fja_co_frame_t){0}, (id_), (const uint8_t[]){__VA_ARGS__}, \
                  (uint8_t)sizeof((const uint8_t[]){__VA_ARGS__}))

static inline fja_co_frame_t co_frame(uint32_t id, const uint8_t *data, uint8_t dlc)
{
    fja_co_frame_t f;
    memset(&f, 0, sizeof f);
    f.id = id;
    f.dlc = dlc;
    memcpy(f.data, data, dlc);
    return f;
}

static inline fja_co_frame_t *co_frame_fill(fja_co_frame_t *f, uint32_t id, const uint8_t *data,
                                            uint8_t dlc)
{
    *f = co_frame(id, data, dlc);
    return f;
}

/* The frame a part wrote must be exactly this one (id, no RTR, DLC, bytes, zero padding). */
#define assert_co_frame(got_, id_, ...)                             \
    co_assert_frame(&(got_), (id_), (const uint8_t[]){__VA_ARGS__}, \
                    (uint8_t)sizeof((const uint8_t[]){__VA_ARGS__}))

static inline void co_assert_frame(const fja_co_frame_t *got, uint32_t id, const uint8_t *data,
                                   uint8_t dlc)
{
    assert_int_equal(got->id, id);
    assert_false(got->rtr);
    assert_int_equal(got->dlc, dlc);
    if (dlc > 0u) {
        assert_memory_equal(got->data, data, dlc);
    }
    for (unsigned i = dlc; i < 8u; ++i) {
        assert_int_equal(got->data[i], 0);
    }
}

#endif /* CO_TEST_UTIL_H */
