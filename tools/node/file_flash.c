// SPDX-License-Identifier: Apache-2.0
/*
 * file_flash.c - a file as a page flash (see file_flash.h).
 */
#define _POSIX_C_SOURCE 200809L

#include "file_flash.h"

#include <errno.h>
#include <fcntl.h>
#include <stdbool.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#define WORD 4u

static int io_error(file_flash_t *f, const char *what)
{
    snprintf(f->last_error, sizeof f->last_error, "%s: %s", what, strerror(errno));
    return FJA_ERR_HAL_IO;
}

static bool full_pwrite(int fd, const uint8_t *p, size_t n, off_t at)
{
    while (n > 0u) {
        const ssize_t w = pwrite(fd, p, n, at);
        if (w < 0 && errno == EINTR) {
            continue;
        }
        if (w <= 0) {
            return false;
        }
        p += w;
        n -= (size_t)w;
        at += w;
    }
    return true;
}

static bool full_pread(int fd, uint8_t *p, size_t n, off_t at)
{
    while (n > 0u) {
        const ssize_t r = pread(fd, p, n, at);
        if (r < 0 && errno == EINTR) {
            continue;
        }
        if (r <= 0) {
            return false;
        }
        p += r;
        n -= (size_t)r;
        at += r;
    }
    return true;
}

static bool in_page(const file_flash_t *f, uint32_t page, uint32_t offset, uint32_t len)
{
    return page < f->geo.page_count && offset <= f->geo.page_size &&
           len <= f->geo.page_size - offset;
}

static off_t at(const file_flash_t *f, uint32_t page, uint32_t offset)
{
    return (off_t)page * (off_t)f->geo.page_size + (off_t)offset;
}

static int ff_geometry(void *ctx, fja_hal_flash_geometry_t *g)
{
    const file_flash_t *f = ctx;
    if (f == NULL || g == NULL) {
        return FJA_ERR_HAL_ARG;
    }
    *g = f->geo;
    return FJA_OK;
}

static int ff_read(void *ctx, uint32_t page, uint32_t offset, void *buf, uint32_t len)
{
    file_flash_t *f = ctx;
    if (f == NULL || buf == NULL || !in_page(f, page, offset, len)) {
        return FJA_ERR_HAL_ARG;
    }
    return full_pread(f->fd, buf, len, at(f, page, offset)) ? FJA_OK : io_error(f, "read");
}

static int ff_erase(void *ctx, uint32_t page)
{
    file_flash_t *f = ctx;
    if (f == NULL || page >= f->geo.page_count) {
        return FJA_ERR_HAL_ARG;
    }
    uint8_t ff[256];
    memset(ff, 0xFF, sizeof ff);
    for (uint32_t o = 0u; o < f->geo.page_size; o += (uint32_t)sizeof ff) {
        const uint32_t n = f->geo.page_size - o < sizeof ff ? f->geo.page_size - o : sizeof ff;
        if (!full_pwrite(f->fd, ff, n, at(f, page, o))) {
            return io_error(f, "erase");
        }
    }
    return fsync(f->fd) == 0 ? FJA_OK : io_error(f, "fsync after erase");
}

static int ff_program(void *ctx, uint32_t page, uint32_t offset, const void *data, uint32_t len)
{
    file_flash_t *f = ctx;
    if (f == NULL || data == NULL || !in_page(f, page, offset, len) || offset % WORD != 0u ||
        len % WORD != 0u) {
        return FJA_ERR_HAL_ARG;
    }
    const uint8_t *d = data;
    uint8_t buf[256];
    for (uint32_t o = 0u; o < len; o += (uint32_t)sizeof buf) {
        const uint32_t n = len - o < sizeof buf ? len - o : (uint32_t)sizeof buf;
        if (!full_pread(f->fd, buf, n, at(f, page, offset + o))) {
            return io_error(f, "program (read)");
        }
        for (uint32_t i = 0u; i < n; i++) {
            buf[i] &= d[o + i]; /* a programmed bit only clears */
        }
        if (!full_pwrite(f->fd, buf, n, at(f, page, offset + o))) {
            return io_error(f, "program");
        }
    }
    return fsync(f->fd) == 0 ? FJA_OK : io_error(f, "fsync after program");
}

static const fja_hal_flash_api_t file_flash_api = {
    .geometry = ff_geometry,
    .read = ff_read,
    .erase = ff_erase,
    .program = ff_program,
};

int file_flash_open(file_flash_t *f, const char *path, uint32_t page_size, uint32_t page_count)
{
    if (f == NULL || path == NULL || page_size == 0u || page_size % WORD != 0u ||
        page_count == 0u) {
        return FJA_ERR_HAL_ARG;
    }
    memset(f, 0, sizeof *f);
    f->fd = -1;
    f->geo = (fja_hal_flash_geometry_t){
        .page_size = page_size, .page_count = page_count, .word_size = WORD};
    const off_t size = (off_t)page_size * (off_t)page_count;
    f->fd = open(path, O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (f->fd < 0) {
        return io_error(f, path);
    }
    struct stat st;
    if (fstat(f->fd, &st) != 0) {
        return io_error(f, path);
    }
    if (st.st_size == 0) {
        /* Erased in one pass and one fsync (an fsync per page costs seconds
         * on a slow file system). */
        uint8_t ff[4096];
        memset(ff, 0xFF, sizeof ff);
        for (off_t o = 0; o < size; o += (off_t)sizeof ff) {
            const size_t n = size - o < (off_t)sizeof ff ? (size_t)(size - o) : sizeof ff;
            if (!full_pwrite(f->fd, ff, n, o)) {
                return io_error(f, path);
            }
        }
        if (fsync(f->fd) != 0) {
            return io_error(f, path);
        }
    } else if (st.st_size != size) {
        snprintf(f->last_error, sizeof f->last_error,
                 "%s: %lld bytes, not the %lld of %u pages of %u bytes: not a parameter file", path,
                 (long long)st.st_size, (long long)size, (unsigned)page_count, (unsigned)page_size);
        (void)close(f->fd);
        f->fd = -1;
        return FJA_ERR_HAL_IO;
    }
    return FJA_OK;
}

void file_flash_close(file_flash_t *f)
{
    if (f != NULL && f->fd >= 0) {
        (void)close(f->fd);
        f->fd = -1;
    }
}

fja_hal_flash_t file_flash_part(file_flash_t *f)
{
    return (fja_hal_flash_t){.api = &file_flash_api, .ctx = f};
}
