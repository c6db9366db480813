// SPDX-License-Identifier: Apache-2.0
/*
 * fja_hal_stm32_sense.h - HAL sensing/actuation and clock parts on the
 * STM32F405 board (pin map and clock tree: docs/board.md).
 *
 * Motor encoder: quadrature on TIM3 in encoder mode 3 (x4), a 16-bit counter
 * extended in software to the 32-bit free-running count the application
 * expects (modulus 2^32): each read adds the signed 16-bit difference since
 * the last, exact while the motor moves less than 32 767 counts per tick.
 * seq advances on every read (the counter is always current); valid is
 * always true (a quadrature counter cannot tell a bad reading).
 *
 * Joint encoder: AS5047P-style 14-bit absolute encoder on SPI1 (mode 1,
 * 16-bit frames, 5.25 MHz).  The sensor answers each command in the next
 * frame, so one read is two frames: READ ANGLECOM (0xFFFF), then NOP
 * (0xC000) whose answer is the angle sampled at the first frame.  The
 * answer is valid when its even parity (bit 15 over bits 0..14) holds and
 * the error flag (bit 14) is clear; raw is bits 0..13.  seq advances only
 * on a valid frame, so a sensor that keeps answering badly is also stale.
 * A frame that does not complete within cfg.spi_wait_loops marks the
 * reading invalid and read_encoders returns FJA_ERR_HAL_IO.
 *
 * Or (cfg.joint_kind = FJA_STM32_JOINT_BISS_C): a BiSS-C absolute encoder
 * (fja_stm32_biss.h) of cfg.biss_pos_bits single-turn bits on the same SPI1
 * pins through RS-422 transceivers (SCK to MA, SL to MISO), SPI mode 3,
 * 16-bit frames, 2.625 MHz; chip select is driven low for the request as
 * for the AS5047P (a transceiver enable, or unconnected).  One read is one
 * request of fja_biss_words(bits) words (3 at 19 bits, 18.3 us on the
 * wire).  valid when the CRC holds, nE is high and nW is high (or low with
 * cfg.biss_accept_warning); raw is the position, 0 .. 2^bits - 1.  Error,
 * warning, CRC, stale (the sensor still busy at the request), no Ack and
 * no Start each mark the reading invalid, count in biss_counts[status],
 * and keep raw at the last valid position; seq advances only on a valid
 * reading.  A word that does not come within cfg.spi_wait_loops, or a
 * receiver overrun, marks it invalid and read_encoders returns
 * FJA_ERR_HAL_IO.  The application's joint_enc.modulus must be 2^bits.
 *
 * Or (FJA_STM32_JOINT_NONE): no joint encoder is read; every joint reading
 * is invalid (the motor's is read as usual, and read_encoders returns 0):
 * the board's choice when its configuration names no encoder it can read,
 * so that the application latches ENC_JOINT with the drive off and CAN
 * stays up to correct it.
 *
 * latch_us: the clock part's time when the first SPI frame started (both
 * encoders are read within a few microseconds of it).
 *
 * Current command: PWM set value to the external current amplifier on TIM1
 * CH1, 20 kHz, duty 50 % = 0 A, 10 % / 90 % = -/+ cfg.current_full_scale_a
 * (the amplifier's scaling); clamped there.  A non-finite value gives 0 A
 * and FJA_ERR_HAL_ARG.  Enable line (the fault output): a GPIO high enables
 * the amplifier; set_fault_output(true) drives it low.
 *
 * Clock part: TIM2, 32-bit, counting microseconds (PSC = 83 at the 84 MHz
 * APB1 timer clock), extended to 64 bits in software; call it at least once
 * per 71 minutes (the tick does, every millisecond).  Same context rules as
 * the tick: call it from one context only.
 *
 * All register blocks come from the configuration, so the parts run against
 * register models on the host; cfg.reg_hook (NULL on the target) is called
 * after every SPI data write and read and in each SPI wait (the operation
 * says which: fja_stm32_spi_op_t), for such a model.
 */
#ifndef FJA_HAL_STM32_SENSE_H
#define FJA_HAL_STM32_SENSE_H

#include <stdbool.h>
#include <stdint.h>

#include "fja_hal.h"
#include "fja_stm32_biss.h"
#include "stm32f405_regs.h"

#ifdef __cplusplus
extern "C" {
#endif

#define FJA_AS5047P_CMD_READ_ANGLE 0xFFFFu /* read, ANGLECOM 0x3FFF, parity */
#define FJA_AS5047P_CMD_NOP        0xC000u /* read, address 0, parity */

/** Decode an AS5047P answer: true (and *angle, 0..16383) when parity and error flag are good. */
bool fja_as5047p_decode(uint16_t frame, uint16_t *angle);

/** Microsecond clock on a 32-bit timer (the clock part). */
typedef struct {
    stm32_tim_t *tim; /**< STM32_TIM2 on the board */
    uint32_t last;
    uint64_t high;
} fja_stm32_clock_t;

/** Start the timer (PSC = timer_clk_hz / 1 MHz - 1) and zero the extension. */
void fja_stm32_clock_init(fja_stm32_clock_t *c, stm32_tim_t *tim, uint32_t timer_clk_hz);
void fja_stm32_clock_bind(fja_stm32_clock_t *c, fja_hal_clock_t *part);
uint64_t fja_stm32_clock_now_us(fja_stm32_clock_t *c);

/** The joint encoder on SPI1. */
typedef enum {
    FJA_STM32_JOINT_AS5047P = 0, /**< 14-bit AS5047P (the default) */
    FJA_STM32_JOINT_BISS_C = 1,  /**< BiSS-C absolute encoder, biss_pos_bits bits */
    FJA_STM32_JOINT_NONE = 2,    /**< none read: every joint reading invalid */
    FJA_STM32_JOINT_KIND_COUNT_ = 3
} fja_stm32_joint_kind_t;

typedef struct {
    stm32_tim_t *enc_tim;              /**< STM32_TIM3: motor quadrature (encoder mode) */
    stm32_spi_t *spi;                  /**< STM32_SPI1: joint encoder */
    stm32_gpio_t *cs_port;             /**< STM32_GPIOA: chip select */
    uint8_t cs_pin;                    /**< 4 */
    stm32_tim_t *pwm_tim;              /**< STM32_TIM1: current set value, CH1 */
    uint32_t pwm_period;               /**< ARR + 1 of the PWM timer (8 400 at 168 MHz, 20 kHz) */
    stm32_gpio_t *en_port;             /**< STM32_GPIOB: amplifier enable */
    uint8_t en_pin;                    /**< 0 */
    float current_full_scale_a;        /**< amplifier current at 90 % duty, > 0 */
    uint32_t spi_wait_loops;           /**< bound of each SPI wait, > 0 */
    fja_stm32_clock_t *clock;          /**< latch times; may be NULL (latch_us = 0) */
    fja_stm32_joint_kind_t joint_kind; /**< the joint encoder; 0: AS5047P */
    uint8_t biss_pos_bits;    /**< BiSS-C: position bits, FJA_BISS_POS_BITS_MIN..MAX (19) */
    bool biss_accept_warning; /**< BiSS-C: a position with nW low is valid (counted) */
    fja_stm32_spi_hook_t reg_hook;
    void *hook_arg;
} fja_stm32_sense_cfg_t;

typedef struct {
    fja_stm32_sense_cfg_t cfg;
    uint16_t enc_last;  /* last 16-bit counter value */
    uint32_t motor_raw; /* extended 32-bit count */
    uint16_t motor_seq;
    uint16_t joint_seq;
    uint32_t joint_last; /* last valid angle */
    uint32_t spi_errors; /* readings not valid, or not completed */
    uint32_t biss_words;
    uint16_t biss_rx[FJA_BISS_WORDS_MAX];         /* the last request's words */
    uint32_t biss_pos;                            /* the last decoded position */
    uint32_t biss_counts[FJA_BISS_STATUS_COUNT_]; /* BiSS-C verdicts, by fja_biss_status_t */
    fja_biss_status_t biss_last;                  /* the last BiSS-C verdict */
    float current_a;                              /* last applied set value */
    bool fault_output;
} fja_stm32_sense_t;

/**
 * Configure the encoder timer (encoder mode 3, input filter), SPI1 (master,
 * 16 bit, software chip select; AS5047P: mode 1, /16; BiSS-C: mode 3, /32),
 * the PWM timer at 0 A with its output enabled, and the enable line in the
 * fault state (amplifier off): the application turns it on.  GPIO modes
 * and clocks are the board's (firmware/board/stm32f405).  Returns 0 or
 * FJA_ERR_HAL_ARG (also for an unknown joint_kind, or BiSS-C bits out of
 * range).
 * @retval FJA_OK configured, the amplifier off
 * @retval FJA_ERR_HAL_ARG s, cfg or a peripheral NULL, a pin, the PWM period or the full scale out
 * of range, an unknown joint_kind, BiSS-C bits out of range
 */
int fja_stm32_sense_init(fja_stm32_sense_t *s, const fja_stm32_sense_cfg_t *cfg);
void fja_stm32_sense_bind(fja_stm32_sense_t *s, fja_hal_sense_t *part);

/** PWM compare value for a current (clamped), the mapping set_current uses. */
uint32_t fja_stm32_pwm_compare(const fja_stm32_sense_cfg_t *cfg, float current_a);

#ifdef __cplusplus
}
#endif

#endif /* FJA_HAL_STM32_SENSE_H */
