// SPDX-License-Identifier: Apache-2.0
/*
 * test_file_flash.c - the file behind fja_node --params (tools/node/
 * file_flash.h) behaves as a flash: created erased, erase to 0xFF, program
 * only clears bits, misaligned or out-of-page ranges refused, a file of
 * another size refused, contents kept across a close and reopen.
 */
#define _POSIX_C_SOURCE 200809L

#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <cmocka.h>

#include "file_flash.h"

static char path[64];
static file_flash_t ff;
static fja_hal_flash_t part;

static int setup(void **state)
{
    (void)state;
    snprintf(path, sizeof path, "/tmp/fja_file_flash_XXXXXX");
    const int fd = mkstemp(path);
    if (fd < 0) {
        return -1;
    }
    (void)close(fd);
    if (file_flash_open(&ff, path, 64u, 4u) != FJA_OK) {
        return -1;
    }
    part = file_flash_part(&ff);
    return 0;
}

static int teardown(void **state)
{
    (void)state;
    file_flash_close(&ff);
    (void)unlink(path);
    return 0;
}

static void test_file_flash_is_created_erased(void **state)
{
    (void)state;
    uint8_t b[64];
    for (uint32_t p = 0; p < 4u; ++p) {
        assert_int_equal(part.api->read(part.ctx, p, 0u, b, sizeof b), FJA_OK);
        for (size_t i = 0; i < sizeof b; ++i) {
            assert_int_equal(b[i], 0xFFu);
        }
    }
    fja_hal_flash_geometry_t g;
    assert_int_equal(part.api->geometry(part.ctx, &g), FJA_OK);
    assert_int_equal(g.page_size, 64u);
    assert_int_equal(g.page_count, 4u);
    assert_int_equal(g.word_size, 4u);
}

static void test_file_flash_program_clears_bits_and_erase_sets_them(void **state)
{
    (void)state;
    const uint8_t a[4] = {0x0Fu, 0xF0u, 0x3Cu, 0xFFu};
    const uint8_t b[4] = {0xFFu, 0x0Fu, 0xF0u, 0x00u};
    assert_int_equal(part.api->program(part.ctx, 2u, 8u, a, 4u), FJA_OK);
    assert_int_equal(part.api->program(part.ctx, 2u, 8u, b, 4u), FJA_OK);
    uint8_t got[4];
    assert_int_equal(part.api->read(part.ctx, 2u, 8u, got, 4u), FJA_OK);
    for (size_t i = 0; i < 4u; ++i) {
        assert_int_equal(got[i], a[i] & b[i]);
    }
    file_flash_close(&ff); /* kept across a reopen */
    assert_int_equal(file_flash_open(&ff, path, 64u, 4u), FJA_OK);
    assert_int_equal(part.api->read(part.ctx, 2u, 8u, got, 4u), FJA_OK);
    assert_int_equal(got[0], 0x0Fu);
    assert_int_equal(got[2], 0x30u);
    assert_int_equal(part.api->erase(part.ctx, 2u), FJA_OK);
    assert_int_equal(part.api->read(part.ctx, 2u, 8u, got, 4u), FJA_OK);
    assert_int_equal(got[0], 0xFFu);
    assert_int_equal(got[3], 0xFFu);
}

static void test_file_flash_refuses_bad_ranges_and_a_foreign_file(void **state)
{
    (void)state;
    const uint8_t z[4] = {0u, 0u, 0u, 0u};
    assert_int_equal(part.api->program(part.ctx, 0u, 2u, z, 4u), FJA_ERR_HAL_ARG);
    assert_int_equal(part.api->program(part.ctx, 0u, 0u, z, 3u), FJA_ERR_HAL_ARG);
    assert_int_equal(part.api->program(part.ctx, 0u, 62u, z, 4u), FJA_ERR_HAL_ARG);
    assert_int_equal(part.api->program(part.ctx, 4u, 0u, z, 4u), FJA_ERR_HAL_ARG);
    assert_int_equal(part.api->erase(part.ctx, 4u), FJA_ERR_HAL_ARG);
    uint8_t b[4];
    assert_int_equal(part.api->read(part.ctx, 3u, 61u, b, 4u), FJA_ERR_HAL_ARG);
    file_flash_close(&ff);
    static file_flash_t other;
    assert_int_equal(file_flash_open(&other, path, 128u, 4u), FJA_ERR_HAL_IO); /* 256 bytes */
    assert_non_null(strstr(other.last_error, "not a parameter file"));
    assert_int_equal(file_flash_open(&ff, path, 64u, 4u), FJA_OK);
    assert_int_equal(file_flash_open(&other, "/nonexistent-dir/x", 64u, 4u), FJA_ERR_HAL_IO);
}

int main(void)
{
#define T(f) cmocka_unit_test_setup_teardown(f, setup, teardown)
    const struct CMUnitTest tests[] = {
        T(test_file_flash_is_created_erased),
        T(test_file_flash_program_clears_bits_and_erase_sets_them),
        T(test_file_flash_refuses_bad_ranges_and_a_foreign_file),
    };
#undef T
    return cmocka_run_group_tests(tests, NULL, NULL);
}
