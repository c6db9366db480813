// SPDX-License-Identifier: Apache-2.0
/*
 * test_stm32_biss.c - the BiSS-C joint encoder of the STM32F405 board
 * (hal/stm32f405/fja_stm32_biss.c, and its use in fja_hal_stm32_sense.c)
 * against a register model of the SPI and a model of the sensor.
 *
 * The SPI model keeps what the real peripheral keeps apart: a transmit
 * buffer (TXE), the shift register, a receive buffer (RXNE) and the overrun
 * flag.  A word written while the shift register is idle starts shifting;
 * one written while it shifts waits in the buffer.  Each wait the driver
 * makes ends the word in the shift register: the sensor's next 16 bits
 * arrive in the receive buffer (OVR if the last word was not read), and the
 * buffered word, if any, starts.  A word ending with nothing buffered is a
 * gap in the MA clock.
 *
 * The sensor model writes a BiSS-C frame: idle ones, Ack zeros, Start,
 * CDS, the position MSB first, nE, nW and the CRC, which this file computes
 * by polynomial long division (not by the driver's shift register).
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "fja_hal_stm32_sense.h"
#include "fja_stm32_biss.h"

#define BITS 19u /* the reference joint encoder: 524 288 counts per revolution */

/* ---- the sensor -------------------------------------------------------- */

static uint16_t sl[FJA_BISS_WORDS_MAX]; /* what SL carries during the next request */

/* x^6 + x + 1, coefficients from x^6 down to x^0. */
static const uint8_t poly[7] = {1, 0, 0, 0, 0, 1, 1};

/* The CRC the sensor sends for bits[0..n-1]: the remainder of the bits
 * times x^6 divided by the polynomial, inverted. */
static unsigned ref_crc(const uint8_t *bits, unsigned n)
{
    uint8_t m[80] = {0};
    memcpy(m, bits, n);
    for (unsigned i = 0u; i < n; i++) {
        if (m[i] != 0u) {
            for (unsigned j = 0u; j < 7u; j++) {
                m[i + j] ^= poly[j];
            }
        }
    }
    unsigned r = 0u;
    for (unsigned j = 0u; j < 6u; j++) {
        r = (r << 1) | m[n + j];
    }
    return ~r & 0x3Fu;
}

typedef struct {
    uint32_t pos;
    unsigned bits;
    bool n_e, n_w; /* active low: true is no error / no warning */
    unsigned lead; /* idle ones before Ack (>= 1) */
    unsigned ack;  /* Ack zeros (>= 1) */
    int flip[2];   /* frame bits to invert after the CRC is made (-1: none);
                      0 is the first position bit */
    unsigned busy; /* zeros at the very start: the sensor still in its timeout */
} frame_t;

static frame_t frame(uint32_t pos)
{
    return (frame_t){.pos = pos,
                     .bits = BITS,
                     .n_e = true,
                     .n_w = true,
                     .lead = 1u,
                     .ack = 1u,
                     .flip = {-1, -1}};
}

/* Number of CRC-covered bits plus the CRC itself. */
static unsigned covered(unsigned bits)
{
    return bits + 2u + 6u;
}

static void put(uint16_t *w, unsigned k, unsigned b)
{
    if (b != 0u) {
        w[k / 16u] = (uint16_t)(w[k / 16u] | (0x8000u >> (k % 16u)));
    }
}

static void encode(const frame_t *f, uint16_t *w)
{
    uint8_t d[40] = {0};
    for (unsigned i = 0u; i < f->bits; i++) {
        d[i] = (uint8_t)((f->pos >> (f->bits - 1u - i)) & 1u);
    }
    d[f->bits] = f->n_e ? 1u : 0u;
    d[f->bits + 1u] = f->n_w ? 1u : 0u;
    const unsigned crc = ref_crc(d, f->bits + 2u);
    for (unsigned j = 0u; j < 6u; j++) {
        d[f->bits + 2u + j] = (uint8_t)((crc >> (5u - j)) & 1u);
    }
    for (unsigned q = 0u; q < 2u; q++) {
        if (f->flip[q] >= 0) {
            d[f->flip[q]] ^= 1u;
        }
    }
    memset(w, 0, FJA_BISS_WORDS_MAX * sizeof w[0]);
    unsigned k = f->busy;
    for (unsigned i = 0u; i < f->lead; i++) {
        put(w, k++, 1u);
    }
    k += f->ack;   /* Ack: zeros */
    put(w, k, 1u); /* Start */
    k += 2u;       /* and CDS = 0 */
    for (unsigned i = 0u; i < covered(f->bits); i++) {
        put(w, k++, d[i]);
    }
    /* then the timeout: zeros */
}

/* ---- the SPI ----------------------------------------------------------- */

static stm32_spi_t spi;
static bool shifting, buffered, rx_full, ovr, dead, hold_off;
static unsigned shift_word, next_word, ovr_reads;
static uint16_t rx_word;
static unsigned gaps;           /* words that ended with nothing queued */
static unsigned words_done;     /* words shifted in all */
static unsigned writes_on_full; /* writes while TXE was clear: a driver error */
static unsigned waits;          /* polls that found a flag clear */

static void update_sr(void)
{
    spi.SR = (buffered ? 0u : STM32_SPI_SR_TXE) | (rx_full ? STM32_SPI_SR_RXNE : 0u) |
             (ovr ? STM32_SPI_SR_OVR : 0u);
    spi.DR = rx_word;
}

static void start_next(void)
{
    shifting = true;
    shift_word = next_word++;
}

static void end_word(void)
{
    const uint16_t in = shift_word < FJA_BISS_WORDS_MAX ? sl[shift_word] : 0u;
    if (rx_full) {
        ovr = true; /* the new word is lost; DR keeps the old one */
        ovr_reads = 0u;
    } else {
        rx_word = in;
        rx_full = true;
    }
    words_done++;
    shifting = false;
    if (buffered) {
        buffered = false;
        start_next();
    } else {
        gaps++;
    }
}

static void spi_model(void *arg, fja_stm32_spi_op_t op)
{
    (void)arg;
    if (dead) {
        spi.SR = 0u;
        return;
    }
    switch (op) {
    case FJA_STM32_SPI_WROTE_DR:
        if (buffered) {
            writes_on_full++;
        } else if (!shifting) {
            start_next();
        } else {
            buffered = true;
        }
        break;
    case FJA_STM32_SPI_READ_DR:
        rx_full = false;
        if (ovr && ++ovr_reads >= 2u) {
            /* OVR clears on a DR read followed by an SR read; the model
             * cannot see SR reads, so it takes the second DR read after
             * the overrun as the end of that sequence. */
            ovr = false;
        }
        break;
    case FJA_STM32_SPI_WAIT:
        waits++;
        if (shifting) {
            end_word();
            if (hold_off && shifting) { /* the CPU held off for a whole word */
                hold_off = false;
                end_word();
            }
        }
        break;
    }
    update_sr();
}

/* ---- the sensing part -------------------------------------------------- */

static stm32_tim_t enc, pwm, clk;
static stm32_gpio_t porta, portb;
static fja_stm32_sense_t s;
static fja_hal_sense_t part;
static fja_stm32_clock_t c;

static fja_stm32_sense_cfg_t cfg_biss(void)
{
    return (fja_stm32_sense_cfg_t){.enc_tim = &enc,
                                   .spi = &spi,
                                   .cs_port = &porta,
                                   .cs_pin = 4u,
                                   .pwm_tim = &pwm,
                                   .pwm_period = 8400u,
                                   .en_port = &portb,
                                   .en_pin = 0u,
                                   .current_full_scale_a = 10.0f,
                                   .spi_wait_loops = 20u,
                                   .clock = &c,
                                   .joint_kind = FJA_STM32_JOINT_BISS_C,
                                   .biss_pos_bits = BITS,
                                   .reg_hook = spi_model};
}

static int setup(void **state)
{
    (void)state;
    memset(&enc, 0, sizeof enc);
    memset(&pwm, 0, sizeof pwm);
    memset(&clk, 0, sizeof clk);
    memset(&spi, 0, sizeof spi);
    memset(sl, 0, sizeof sl);
    shifting = buffered = rx_full = ovr = dead = hold_off = false;
    shift_word = next_word = ovr_reads = 0u;
    rx_word = 0u;
    gaps = words_done = writes_on_full = waits = 0u;
    update_sr();
    fja_stm32_clock_init(&c, &clk, 84000000u);
    const fja_stm32_sense_cfg_t cfg = cfg_biss();
    assert_int_equal(fja_stm32_sense_init(&s, &cfg), FJA_OK);
    fja_stm32_sense_bind(&s, &part);
    return 0;
}

/* One read with the sensor answering f. */
static int read_with(const frame_t *f, fja_hal_encoder_t *j)
{
    encode(f, sl);
    next_word = 0u; /* the sensor starts its frame at the request's first clock */
    fja_hal_encoder_t m;
    return part.api->read_encoders(part.ctx, &m, j);
}

static fja_biss_status_t decode(const frame_t *f, uint32_t *pos)
{
    uint16_t w[FJA_BISS_WORDS_MAX];
    encode(f, w);
    return fja_biss_decode(w, fja_biss_words(f->bits), f->bits, pos);
}

/* ---- tests ------------------------------------------------------------- */

static void test_biss_crc_is_the_remainder_of_x6_x_1_inverted(void **state)
{
    (void)state;
    uint64_t x = 0x9E3779B97F4A7C15ull;
    for (unsigned t = 0u; t < 2000u; t++) {
        x ^= x << 13;
        x ^= x >> 7;
        x ^= x << 17;
        const unsigned n = 1u + (unsigned)(x % 40u);
        uint8_t bits[40];
        for (unsigned i = 0u; i < n; i++) {
            bits[i] = (uint8_t)((x >> (n - 1u - i)) & 1u);
        }
        const uint64_t data = n == 64u ? x : (x & ((1ull << n) - 1u));
        assert_int_equal(fja_biss_crc6(data, n), ref_crc(bits, n));
    }
    assert_int_equal(fja_biss_crc6(0u, 21u), 0x3Fu); /* zero data: remainder 0, inverted */
}

static void test_biss_init_sets_mode_3_and_checks_the_bits(void **state)
{
    (void)state;
    assert_int_equal(spi.CR1 & (STM32_SPI_CR1_CPOL | STM32_SPI_CR1_CPHA),
                     STM32_SPI_CR1_CPOL | STM32_SPI_CR1_CPHA);
    assert_int_equal(spi.CR1 & STM32_SPI_CR1_BR(7u), STM32_SPI_CR1_BR(4u)); /* /32 */
    assert_true(spi.CR1 & STM32_SPI_CR1_DFF);
    assert_true(spi.CR1 & STM32_SPI_CR1_MSTR);
    assert_true(spi.CR1 & STM32_SPI_CR1_SPE);
    assert_int_equal(fja_biss_words(BITS), 3u);

    fja_stm32_sense_t t;
    fja_stm32_sense_cfg_t cfg = cfg_biss();
    cfg.biss_pos_bits = FJA_BISS_POS_BITS_MIN - 1u;
    assert_int_equal(fja_stm32_sense_init(&t, &cfg), FJA_ERR_HAL_ARG);
    cfg.biss_pos_bits = FJA_BISS_POS_BITS_MAX + 1u;
    assert_int_equal(fja_stm32_sense_init(&t, &cfg), FJA_ERR_HAL_ARG);
    cfg = cfg_biss();
    cfg.joint_kind = FJA_STM32_JOINT_KIND_COUNT_;
    assert_int_equal(fja_stm32_sense_init(&t, &cfg), FJA_ERR_HAL_ARG);
}

static void test_biss_good_frames_at_several_positions_are_valid(void **state)
{
    (void)state;
    const uint32_t pos[] = {0u, 1u, 0x2AAAAu, 0x55555u, 262144u, 524287u, 123457u};
    uint16_t seq = 0u;
    for (unsigned i = 0u; i < sizeof pos / sizeof pos[0]; i++) {
        frame_t f = frame(pos[i]);
        f.lead = 1u + i % 3u; /* the Ack where line delay and processing put it */
        f.ack = 1u + i % 4u;
        clk.CNT = 1000u * i;
        fja_hal_encoder_t j;
        assert_int_equal(read_with(&f, &j), FJA_OK);
        assert_true(j.valid);
        assert_int_equal(j.raw, pos[i]);
        assert_int_equal(j.seq, ++seq);
        assert_int_equal(j.latch_us, 1000u * i);
        assert_int_equal(s.biss_last, FJA_BISS_OK);
    }
    assert_int_equal(s.biss_counts[FJA_BISS_OK], 7u);
    assert_int_equal(s.spi_errors, 0u);
}

static void test_biss_request_is_one_burst_without_gaps(void **state)
{
    (void)state;
    fja_hal_encoder_t j;
    frame_t f = frame(4242u);
    for (unsigned r = 0u; r < 3u; r++) {
        assert_int_equal(read_with(&f, &j), FJA_OK);
        assert_true(j.valid);
    }
    assert_int_equal(words_done, 3u * 3u); /* three words per request */
    assert_int_equal(gaps, 3u);            /* MA stops only after each request's last word */
    assert_int_equal(writes_on_full, 0u);
    assert_int_equal(porta.BSRR, 1u << 4); /* chip select released */
}

static void test_biss_every_single_and_double_bit_error_is_caught(void **state)
{
    (void)state;
    const unsigned n = covered(BITS);
    unsigned caught = 0u;
    for (unsigned a = 0u; a < n; a++) {
        frame_t f = frame(0x4B1D3u);
        f.flip[0] = (int)a;
        uint32_t p = 7u;
        assert_int_equal(decode(&f, &p), FJA_BISS_CRC);
        assert_int_equal(p, 7u); /* untouched */
        caught++;
        for (unsigned b = a + 1u; b < n; b++) {
            f.flip[1] = (int)b;
            assert_int_equal(decode(&f, &p), FJA_BISS_CRC);
            caught++;
        }
        f.flip[1] = -1;
    }
    assert_int_equal(caught, n + n * (n - 1u) / 2u);

    /* Through the part: an invalid reading keeps the last good angle. */
    fja_hal_encoder_t j;
    frame_t good = frame(1000u);
    assert_int_equal(read_with(&good, &j), FJA_OK);
    frame_t bad = frame(2000u);
    bad.flip[0] = 3;
    assert_int_equal(read_with(&bad, &j), FJA_OK);
    assert_false(j.valid);
    assert_int_equal(j.raw, 1000u);
    assert_int_equal(j.seq, 1u);
    assert_int_equal(s.biss_counts[FJA_BISS_CRC], 1u);
    assert_int_equal(s.spi_errors, 1u);
}

static void test_biss_error_bit_marks_the_reading_invalid(void **state)
{
    (void)state;
    fja_hal_encoder_t j;
    frame_t f = frame(300000u);
    assert_int_equal(read_with(&f, &j), FJA_OK);
    f = frame(300001u);
    f.n_e = false;
    assert_int_equal(read_with(&f, &j), FJA_OK);
    assert_false(j.valid);
    assert_int_equal(j.raw, 300000u);
    assert_int_equal(s.biss_last, FJA_BISS_ERROR);
    f.n_w = false; /* both low: the error decides */
    assert_int_equal(read_with(&f, &j), FJA_OK);
    assert_false(j.valid);
    assert_int_equal(s.biss_counts[FJA_BISS_ERROR], 2u);
    assert_int_equal(s.biss_counts[FJA_BISS_WARNING], 0u);
}

static void test_biss_warning_bit_is_invalid_unless_accepted(void **state)
{
    (void)state;
    fja_hal_encoder_t j;
    frame_t f = frame(77777u);
    f.n_w = false;
    assert_int_equal(read_with(&f, &j), FJA_OK);
    assert_false(j.valid);
    assert_int_equal(s.biss_last, FJA_BISS_WARNING);
    assert_int_equal(j.seq, 0u);

    fja_stm32_sense_cfg_t cfg = cfg_biss();
    cfg.biss_accept_warning = true;
    assert_int_equal(fja_stm32_sense_init(&s, &cfg), FJA_OK);
    assert_int_equal(read_with(&f, &j), FJA_OK);
    assert_true(j.valid);
    assert_int_equal(j.raw, 77777u);
    assert_int_equal(s.biss_counts[FJA_BISS_WARNING], 1u);
}

static void test_biss_stale_reading_is_invalid_and_no_new_sample(void **state)
{
    (void)state;
    fja_hal_encoder_t j;
    frame_t f = frame(5000u);
    assert_int_equal(read_with(&f, &j), FJA_OK);
    assert_int_equal(j.seq, 1u);
    /* The sensor still in the timeout of an earlier frame: SL low at the
     * request, then a frame that is not this request's sample. */
    f = frame(6000u);
    f.busy = 2u;
    for (unsigned r = 0u; r < 3u; r++) {
        assert_int_equal(read_with(&f, &j), FJA_OK);
        assert_false(j.valid);
        assert_int_equal(j.raw, 5000u);
        assert_int_equal(j.seq, 1u); /* seq stands still: the application sees it stale */
    }
    assert_int_equal(s.biss_counts[FJA_BISS_STALE], 3u);
    uint32_t p = 0u;
    assert_int_equal(decode(&f, &p), FJA_BISS_STALE);
}

static void test_biss_no_ack_and_no_start_are_invalid(void **state)
{
    (void)state;
    fja_hal_encoder_t j;
    memset(sl, 0xFF, sizeof sl); /* SL stuck high: nobody answers */
    fja_hal_encoder_t m;
    next_word = 0u;
    assert_int_equal(part.api->read_encoders(part.ctx, &m, &j), FJA_OK);
    assert_false(j.valid);
    assert_int_equal(s.biss_last, FJA_BISS_NO_ACK);

    frame_t f = frame(1u);
    f.ack = FJA_BISS_LEAD_BITS_MAX; /* Ack too long: the Start comes too late */
    uint32_t p = 0u;
    assert_int_equal(decode(&f, &p), FJA_BISS_NO_START);
    assert_int_equal(read_with(&f, &j), FJA_OK);
    assert_false(j.valid);
    assert_int_equal(s.biss_counts[FJA_BISS_NO_START], 1u);
}

/* Ack and Start each within the first FJA_BISS_LEAD_BITS_MAX samples, and
 * not one later: the edges of the lead room. */
static void test_biss_ack_and_start_at_the_lead_rooms_edges(void **state)
{
    (void)state;
    const unsigned last = FJA_BISS_LEAD_BITS_MAX - 1u; /* the last sample they may take */
    const struct {
        unsigned lead, ack;
        fja_biss_status_t want;
    } cases[] = {
        {1u, last - 1u, FJA_BISS_OK},     /* Start on the last sample */
        {last - 1u, 1u, FJA_BISS_OK},     /* the same after a long lead */
        {1u, last, FJA_BISS_NO_START},    /* Start one sample late */
        {last, 1u, FJA_BISS_NO_START},    /* Ack on the last sample, Start late */
        {last + 1u, 1u, FJA_BISS_NO_ACK}, /* Ack one sample late */
    };
    for (size_t i = 0u; i < sizeof cases / sizeof cases[0]; i++) {
        frame_t f = frame(0x5A5A5u);
        f.lead = cases[i].lead;
        f.ack = cases[i].ack;
        uint32_t p = 7u;
        assert_int_equal(decode(&f, &p), cases[i].want);
        assert_int_equal(p, cases[i].want == FJA_BISS_OK ? 0x5A5A5u : 7u);
    }
}

static void test_biss_timeout_marks_the_reading_invalid(void **state)
{
    (void)state;
    fja_hal_encoder_t j;
    frame_t f = frame(9u);
    assert_int_equal(read_with(&f, &j), FJA_OK);
    dead = true;
    assert_int_equal(read_with(&f, &j), FJA_ERR_HAL_IO);
    assert_false(j.valid);
    assert_int_equal(j.raw, 9u);
    assert_int_equal(j.seq, 1u);
    assert_int_equal(porta.BSRR, 1u << 4); /* chip select released even so */
}

static void test_biss_overrun_is_an_error_and_the_next_request_recovers(void **state)
{
    (void)state;
    fja_hal_encoder_t j;
    frame_t f = frame(111111u);
    hold_off = true; /* one word lost in the middle of the request */
    assert_int_equal(read_with(&f, &j), FJA_ERR_HAL_IO);
    assert_false(j.valid);
    assert_true(waits < 20u); /* reported at once, not left to run into a timeout */
    assert_false(ovr);        /* and the flag cleared */
    assert_int_equal(s.spi_errors, 1u);
    /* What the model left shifting ends before the next request (the
     * sensor's timeout is far shorter than a tick). */
    shifting = buffered = false;
    f = frame(222222u);
    assert_int_equal(read_with(&f, &j), FJA_OK);
    assert_true(j.valid);
    assert_int_equal(j.raw, 222222u);
}

static void test_no_joint_encoder_gives_invalid_readings(void **state)
{
    (void)state;
    fja_stm32_sense_cfg_t cfg = cfg_biss();
    cfg.joint_kind = FJA_STM32_JOINT_NONE;
    assert_int_equal(fja_stm32_sense_init(&s, &cfg), FJA_OK);
    frame_t f = frame(12345u);
    fja_hal_encoder_t j;
    enc.CNT = 321u;
    encode(&f, sl);
    next_word = 0u;
    fja_hal_encoder_t m;
    assert_int_equal(part.api->read_encoders(part.ctx, &m, &j), FJA_OK);
    assert_false(j.valid);
    assert_true(m.valid); /* the motor is read as usual */
    assert_int_equal(m.raw, 321u);
    assert_int_equal(words_done, 0u); /* nothing clocked */
}

static void test_biss_decode_refuses_bad_arguments(void **state)
{
    (void)state;
    uint16_t w[FJA_BISS_WORDS_MAX] = {0};
    uint32_t p = 0u;
    assert_int_equal(fja_biss_decode(NULL, 3u, BITS, &p), FJA_BISS_NO_START);
    assert_int_equal(fja_biss_decode(w, 2u, BITS, &p), FJA_BISS_NO_START); /* too few words */
    assert_int_equal(fja_biss_decode(w, 3u, 7u, &p), FJA_BISS_NO_START);
    assert_int_equal(fja_biss_decode(w, 5u, BITS, &p), FJA_BISS_NO_START);
    /* 24 bits, the longest Ack room: still fits its words */
    frame_t f = frame(0xABCDEFu);
    f.bits = 24u;
    f.lead = 3u;
    f.ack = FJA_BISS_LEAD_BITS_MAX - 4u;
    assert_int_equal(decode(&f, &p), FJA_BISS_OK);
    assert_int_equal(p, 0xABCDEFu);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup(test_biss_crc_is_the_remainder_of_x6_x_1_inverted, setup),
        cmocka_unit_test_setup(test_biss_init_sets_mode_3_and_checks_the_bits, setup),
        cmocka_unit_test_setup(test_biss_good_frames_at_several_positions_are_valid, setup),
        cmocka_unit_test_setup(test_biss_request_is_one_burst_without_gaps, setup),
        cmocka_unit_test_setup(test_biss_every_single_and_double_bit_error_is_caught, setup),
        cmocka_unit_test_setup(test_biss_error_bit_marks_the_reading_invalid, setup),
        cmocka_unit_test_setup(test_biss_warning_bit_is_invalid_unless_accepted, setup),
        cmocka_unit_test_setup(test_biss_stale_reading_is_invalid_and_no_new_sample, setup),
        cmocka_unit_test_setup(test_biss_no_ack_and_no_start_are_invalid, setup),
        cmocka_unit_test_setup(test_biss_ack_and_start_at_the_lead_rooms_edges, setup),
        cmocka_unit_test_setup(test_biss_timeout_marks_the_reading_invalid, setup),
        cmocka_unit_test_setup(test_biss_overrun_is_an_error_and_the_next_request_recovers, setup),
        cmocka_unit_test_setup(test_no_joint_encoder_gives_invalid_readings, setup),
        cmocka_unit_test_setup(test_biss_decode_refuses_bad_arguments, setup),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
