// SPDX-License-Identifier: Apache-2.0
/*
 * fja_stm32_biss.c - BiSS-C single-cycle data on the STM32F405's SPI (see
 * fja_stm32_biss.h).
 */
#include "fja_stm32_biss.h"

#include <stddef.h>

/* The division by x^6 + x + 1 four bits a step, from the top: the four
 * bits leaving the register, XORed with the data's, each add x + 1 where
 * they leave, f (x + 1) in all, and what that adds does not reach the top
 * within the four steps.  Zeros above the data leave the register at 0, so
 * the data may start on a whole nibble: data has no bit set above n_bits. */
static uint8_t crc6(uint64_t data, uint32_t n_bits)
{
    uint32_t r = 0u;
    for (uint32_t i = (n_bits + 3u) & ~3u; i > 0u;) {
        i -= 4u;
        const uint32_t f = ((r >> 2) ^ (uint32_t)(data >> i)) & 0xFu;
        r = ((r << 4) & 0x3Fu) ^ f ^ (f << 1);
    }
    return (uint8_t)(~r & 0x3Fu);
}

uint8_t fja_biss_crc6(uint64_t data, uint32_t n_bits)
{
    if (n_bits < 64u) {
        data &= ((uint64_t)1u << n_bits) - 1u;
    }
    return crc6(data, n_bits);
}

uint32_t fja_biss_words(uint32_t pos_bits)
{
    return (pos_bits + FJA_BISS_FRAME_BITS + FJA_BISS_LEAD_BITS_MAX + 15u) / 16u;
}

/* Not inlined: the control interrupt's stack bound (docs/compute.md) is
 * its deepest path, and this leaf's own small frame then adds to the
 * caller's frame instead of growing it beside the SPI request's. */
__attribute__((noinline)) fja_biss_status_t fja_biss_decode(const uint16_t *words, uint32_t n_words,
                                                            uint32_t pos_bits, uint32_t *pos)
{
    if (words == NULL || pos == NULL || pos_bits < FJA_BISS_POS_BITS_MIN ||
        pos_bits > FJA_BISS_POS_BITS_MAX || n_words < fja_biss_words(pos_bits) ||
        n_words > FJA_BISS_WORDS_MAX) {
        return FJA_BISS_NO_START;
    }
    /* The request's bits in one word, the first sampled at the top
     * (FJA_BISS_WORDS_MAX words of 16 bits are 64; fja_biss_words is 3 at
     * least). */
    const uint32_t hi = ((uint32_t)words[0] << 16) | words[1];
    const uint32_t lo = ((uint32_t)words[2] << 16) | (n_words > 3u ? words[3] : 0u);
    const uint64_t bits = ((uint64_t)hi << 32) | lo;
    /* The first sample is taken before the sensor can answer: low there
     * means it is still in the timeout of an earlier frame. */
    if ((bits >> 63) == 0u) {
        return FJA_BISS_STALE;
    }
    /* Ack: the first low bit after it; Start: the first high bit after
     * that; each before FJA_BISS_LEAD_BITS_MAX. */
    const uint64_t low = ~bits << 1; /* bit 1 on at the top */
    if (low == 0u) {
        return FJA_BISS_NO_ACK;
    }
    uint32_t k = 1u + (uint32_t)__builtin_clzll(low);
    if (k >= FJA_BISS_LEAD_BITS_MAX) {
        return FJA_BISS_NO_ACK;
    }
    const uint64_t high = bits << k;
    if (high == 0u) {
        return FJA_BISS_NO_START;
    }
    k += (uint32_t)__builtin_clzll(high);
    if (k >= FJA_BISS_LEAD_BITS_MAX) {
        return FJA_BISS_NO_START;
    }
    /* k: Start.  fja_biss_words leaves room for the rest after any Start
     * before FJA_BISS_LEAD_BITS_MAX: Start, CDS, the position, nE, nW and
     * the CRC, at most 2 + 34 + 6 bits from k <= 15. */
    k += 2u; /* Start, CDS */
    const uint32_t n_data = pos_bits + 2u;
    const uint64_t field = (bits << k) >> (64u - (n_data + 6u));
    const uint64_t data = field >> 6;
    if ((uint32_t)(field & 0x3Fu) != crc6(data, n_data)) {
        return FJA_BISS_CRC;
    }
    const bool error = (data & 2u) == 0u;   /* nE */
    const bool warning = (data & 1u) == 0u; /* nW */
    if (error) {
        return FJA_BISS_ERROR;
    }
    *pos = (uint32_t)(data >> 2);
    return warning ? FJA_BISS_WARNING : FJA_BISS_OK;
}

uint32_t fja_stm32_biss_cr1(void)
{
    return STM32_SPI_CR1_CPHA | STM32_SPI_CR1_CPOL | STM32_SPI_CR1_MSTR | STM32_SPI_CR1_BR(4u) |
           STM32_SPI_CR1_SSM | STM32_SPI_CR1_SSI | STM32_SPI_CR1_DFF;
}
