// SPDX-License-Identifier: Apache-2.0
/*
 * fja_stm32_flash.c - the STM32F405 flash as a HAL flash part (see fja_stm32_flash.h).
 */
#include "fja_stm32_flash.h"

#include <stdbool.h>
#include <stddef.h>

#define WORD 4u

static void hook(const fja_stm32_flash_t *f)
{
    if (f->cfg.reg_hook != NULL) {
        f->cfg.reg_hook(f->cfg.hook_arg);
    }
}

static void store32(const fja_stm32_flash_t *f, uintptr_t addr, uint32_t value)
{
    if (f->cfg.bus_write32 != NULL) {
        f->cfg.bus_write32(f->cfg.hook_arg, addr, value);
    } else {
        *(volatile uint32_t *)addr = value;
    }
}

static uint32_t load32(uintptr_t addr)
{
    return *(const volatile uint32_t *)addr;
}

/* Wait until BSY clears; false when it did not within wait_loops. */
static bool wait_idle(const fja_stm32_flash_t *f)
{
    for (uint32_t i = 0u; i < f->cfg.wait_loops; i++) {
        hook(f);
        if ((f->cfg.regs->SR & STM32_FLASH_SR_BSY) == 0u) {
            return true;
        }
    }
    return false;
}

static void clear_errors(const fja_stm32_flash_t *f)
{
    f->cfg.regs->SR = STM32_FLASH_SR_ERRORS | STM32_FLASH_SR_EOP; /* rc_w1 */
    hook(f);
}

static void lock(const fja_stm32_flash_t *f)
{
    stm32_flash_t *r = f->cfg.regs;
    r->CR = (r->CR & ~(STM32_FLASH_CR_PG | STM32_FLASH_CR_SER | STM32_FLASH_CR_SNB_MASK)) |
            STM32_FLASH_CR_LOCK;
    hook(f);
}

/* Keys only while locked: a key written to an unlocked CR is a wrong
 * sequence (bus error, locked until reset). */
static bool unlock(const fja_stm32_flash_t *f)
{
    stm32_flash_t *r = f->cfg.regs;
    if ((r->CR & STM32_FLASH_CR_LOCK) != 0u) {
        r->KEYR = STM32_FLASH_KEY1;
        hook(f);
        r->KEYR = STM32_FLASH_KEY2;
        hook(f);
    }
    return (r->CR & STM32_FLASH_CR_LOCK) == 0u;
}

/* The data cache may hold bytes of the sector from before the operation. */
static void flush_dcache(const fja_stm32_flash_t *f)
{
    stm32_flash_t *r = f->cfg.regs;
    const uint32_t acr = r->ACR;
    if ((acr & STM32_FLASH_ACR_DCEN) != 0u) {
        r->ACR = acr & ~STM32_FLASH_ACR_DCEN;
        r->ACR = (acr & ~STM32_FLASH_ACR_DCEN) | STM32_FLASH_ACR_DCRST;
        r->ACR = acr & ~STM32_FLASH_ACR_DCEN;
        r->ACR = acr;
        hook(f);
    }
}

/* The common start: idle, no stale flags, unlocked.  False: locked again. */
static bool begin(fja_stm32_flash_t *f)
{
    if (!wait_idle(f)) {
        return false;
    }
    clear_errors(f);
    if (!unlock(f)) {
        return false;
    }
    return true;
}

/* An operation failed: note SR, clear its flags, lock. */
static int fail(fja_stm32_flash_t *f)
{
    f->errors++;
    f->last_sr = f->cfg.regs->SR & (STM32_FLASH_SR_ERRORS | STM32_FLASH_SR_BSY);
    clear_errors(f);
    lock(f);
    return FJA_ERR_HAL_IO;
}

static bool in_page(const fja_stm32_flash_t *f, uint32_t page, uint32_t offset, uint32_t len)
{
    return page < f->cfg.sector_count && offset <= f->cfg.sector_size &&
           len <= f->cfg.sector_size - offset;
}

static uintptr_t addr_of(const fja_stm32_flash_t *f, uint32_t page, uint32_t offset)
{
    return f->cfg.base + (uintptr_t)page * f->cfg.sector_size + offset;
}

static int fl_geometry(void *ctx, fja_hal_flash_geometry_t *g)
{
    const fja_stm32_flash_t *f = ctx;
    if (f == NULL || g == NULL) {
        return FJA_ERR_HAL_ARG;
    }
    *g = (fja_hal_flash_geometry_t){
        .page_size = f->cfg.sector_size, .page_count = f->cfg.sector_count, .word_size = WORD};
    return FJA_OK;
}

static int fl_read(void *ctx, uint32_t page, uint32_t offset, void *buf, uint32_t len)
{
    const fja_stm32_flash_t *f = ctx;
    if (f == NULL || buf == NULL || !in_page(f, page, offset, len)) {
        return FJA_ERR_HAL_ARG;
    }
    const volatile uint8_t *src = (const volatile uint8_t *)addr_of(f, page, offset);
    uint8_t *dst = buf;
    for (uint32_t i = 0u; i < len; i++) {
        dst[i] = src[i];
    }
    return FJA_OK;
}

static int fl_erase(void *ctx, uint32_t page)
{
    fja_stm32_flash_t *f = ctx;
    if (f == NULL || page >= f->cfg.sector_count) {
        return FJA_ERR_HAL_ARG;
    }
    if (!begin(f)) {
        return fail(f);
    }
    stm32_flash_t *r = f->cfg.regs;
    r->CR = STM32_FLASH_CR_SER | STM32_FLASH_CR_SNB(f->cfg.first_sector + page) |
            STM32_FLASH_CR_PSIZE_X32;
    r->CR |= STM32_FLASH_CR_STRT;
    hook(f);
    /* On the target the core stalls here until the erase ends. */
    if (!wait_idle(f) || (r->SR & STM32_FLASH_SR_ERRORS) != 0u) {
        return fail(f);
    }
    lock(f);
    flush_dcache(f);
    f->erases++;
    return FJA_OK;
}

static uint32_t bytes32(const uint8_t *p)
{
    return (uint32_t)p[0] | ((uint32_t)p[1] << 8) | ((uint32_t)p[2] << 16) | ((uint32_t)p[3] << 24);
}

static int fl_program(void *ctx, uint32_t page, uint32_t offset, const void *data, uint32_t len)
{
    fja_stm32_flash_t *f = ctx;
    if (f == NULL || data == NULL || !in_page(f, page, offset, len) || offset % WORD != 0u ||
        len % WORD != 0u) {
        return FJA_ERR_HAL_ARG;
    }
    if (!begin(f)) {
        return fail(f);
    }
    stm32_flash_t *r = f->cfg.regs;
    r->CR = STM32_FLASH_CR_PSIZE_X32;
    r->CR |= STM32_FLASH_CR_PG;
    hook(f);
    const uint8_t *d = data;
    bool verify_ok = true;
    for (uint32_t i = 0u; i < len; i += WORD) {
        const uintptr_t a = addr_of(f, page, offset + i);
        const uint32_t w = bytes32(&d[i]); /* little-endian, as the core stores it */
        const uint32_t expect = load32(a) & w;
        store32(f, a, w);
        if (!wait_idle(f) || (r->SR & STM32_FLASH_SR_ERRORS) != 0u) {
            return fail(f);
        }
        f->words++;
        verify_ok = verify_ok && load32(a) == expect;
    }
    lock(f);
    flush_dcache(f);
    if (!verify_ok) {
        f->errors++;
        return FJA_ERR_HAL_IO;
    }
    return FJA_OK;
}

static const fja_hal_flash_api_t stm32_flash_api = {
    .geometry = fl_geometry,
    .read = fl_read,
    .erase = fl_erase,
    .program = fl_program,
};

int fja_stm32_flash_init(fja_stm32_flash_t *f, const fja_stm32_flash_cfg_t *cfg)
{
    if (f == NULL || cfg == NULL || cfg->regs == NULL || cfg->base == 0u ||
        cfg->sector_count == 0u || cfg->first_sector >= STM32_FLASH_SECTORS ||
        cfg->sector_count > STM32_FLASH_SECTORS - cfg->first_sector || cfg->sector_size == 0u ||
        cfg->sector_size % WORD != 0u || cfg->wait_loops == 0u) {
        return FJA_ERR_HAL_ARG;
    }
    *f = (fja_stm32_flash_t){.cfg = *cfg};
    return FJA_OK;
}

fja_hal_flash_t fja_stm32_flash_part(fja_stm32_flash_t *f)
{
    return (fja_hal_flash_t){.api = &stm32_flash_api, .ctx = f};
}
