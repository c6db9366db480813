// SPDX-License-Identifier: Apache-2.0
/*
 * fja_flash_model.c - host flash model with power cuts (see fja_flash_model.h).
 */
#include "fja_flash_model.h"

#include <stddef.h>
#include <string.h>

int fja_flash_model_init(fja_flash_model_t *m, uint8_t *mem, uint32_t page_size,
                         uint32_t page_count, uint32_t word_size)
{
    if (m == NULL || mem == NULL || page_count == 0u ||
        (word_size != 1u && word_size != 2u && word_size != 4u && word_size != 8u) ||
        page_size == 0u || page_size % word_size != 0u) {
        return FJA_ERR_HAL_ARG;
    }
    *m = (fja_flash_model_t){
        .mem = mem,
        .geo = {.page_size = page_size, .page_count = page_count, .word_size = word_size},
        .budget = FJA_FLASH_MODEL_NO_CUT};
    memset(mem, 0xFF, (size_t)page_size * page_count);
    return FJA_OK;
}

void fja_flash_model_power_on(fja_flash_model_t *m, uint64_t budget)
{
    m->off = false;
    m->budget = budget;
}

static bool in_page(const fja_flash_model_t *m, uint32_t page, uint32_t offset, uint32_t len)
{
    return page < m->geo.page_count && offset <= m->geo.page_size &&
           len <= m->geo.page_size - offset;
}

/* One byte of work; false when the power is cut at this byte. */
static bool spend(fja_flash_model_t *m)
{
    if (m->off) {
        return false;
    }
    if (m->budget == 0u) {
        m->off = true;
        return false;
    }
    if (m->budget != FJA_FLASH_MODEL_NO_CUT) {
        m->budget--;
    }
    return true;
}

static int model_geometry(void *ctx, fja_hal_flash_geometry_t *g)
{
    const fja_flash_model_t *m = ctx;
    if (m == NULL || g == NULL) {
        return FJA_ERR_HAL_ARG;
    }
    *g = m->geo;
    return FJA_OK;
}

static int model_read(void *ctx, uint32_t page, uint32_t offset, void *buf, uint32_t len)
{
    const fja_flash_model_t *m = ctx;
    if (m == NULL || buf == NULL || !in_page(m, page, offset, len)) {
        return FJA_ERR_HAL_ARG;
    }
    memcpy(buf, &m->mem[(size_t)page * m->geo.page_size + offset], len);
    return FJA_OK;
}

static int model_erase(void *ctx, uint32_t page)
{
    fja_flash_model_t *m = ctx;
    if (m == NULL || page >= m->geo.page_count) {
        return FJA_ERR_HAL_ARG;
    }
    uint8_t *p = &m->mem[(size_t)page * m->geo.page_size];
    for (uint32_t i = 0; i < m->geo.page_size; ++i) {
        if (!spend(m)) {
            return FJA_ERR_HAL_IO; /* the rest of the page keeps its old bytes */
        }
        p[i] = 0xFFu;
    }
    m->erases++;
    return FJA_OK;
}

static int model_program(void *ctx, uint32_t page, uint32_t offset, const void *data, uint32_t len)
{
    fja_flash_model_t *m = ctx;
    if (m == NULL || data == NULL || !in_page(m, page, offset, len) ||
        offset % m->geo.word_size != 0u || len % m->geo.word_size != 0u) {
        return FJA_ERR_HAL_ARG;
    }
    uint8_t *p = &m->mem[(size_t)page * m->geo.page_size + offset];
    const uint8_t *d = data;
    for (uint32_t i = 0; i < len; ++i) {
        const bool was_off = m->off;
        if (!spend(m)) {
            if (!was_off) {
                p[i] &= (uint8_t)(d[i] | 0xF0u); /* torn: only the low nibble's zeros */
            }
            return FJA_ERR_HAL_IO;
        }
        p[i] &= d[i];
        m->programmed_bytes++;
    }
    return FJA_OK;
}

static const fja_hal_flash_api_t model_api = {
    .geometry = model_geometry,
    .read = model_read,
    .erase = model_erase,
    .program = model_program,
};

fja_hal_flash_t fja_flash_model_part(fja_flash_model_t *m)
{
    return (fja_hal_flash_t){.api = &model_api, .ctx = m};
}
