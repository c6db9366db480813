// SPDX-License-Identifier: Apache-2.0
/*
 * fja_bxcan.h - HAL CAN part (fja_hal_can.h) on the STM32F405's bxCAN (CAN1).
 *
 * Reception.  The caller's acceptance filters (cfg.filters: id and mask of
 * data frames, standard or extended, one 32-bit mask-mode bank each, all
 * into FIFO 0) decide what the hardware keeps; this driver knows no
 * protocol.  The board sets them to the command-protocol frames (29-bit) of
 * its node and of the broadcast node.  Every other frame on the bus (the
 * other joints' traffic, CANopen's 11-bit frames) is dropped by the
 * hardware and costs the CPU nothing.  The
 * FIFO-0 interrupt (fja_bxcan_rx_isr, from CAN1_RX0) empties the 3-deep
 * hardware FIFO into a 32-frame ring (fja_can_ring.h), which the control
 * tick drains through receive().  Frames lost because the ring was full,
 * and FIFO overruns the hardware reports (FOVR0), are both counted in
 * fja_hal_can_status_t.rx_overruns.
 *
 * Urgent frames.  When cfg.urgent is set, the interrupt asks it about every
 * frame; one it calls urgent (the board: a stop for its node or the
 * broadcast, fja_can_is_stop) goes into a lane of FJA_BXCAN_URGENT_LEN
 * frames beside the ring, so a full ring cannot drop it, and receive()
 * returns it before anything in the ring.  An urgent frame supersedes the
 * frames received before it: when receive() returns it, those still in
 * the ring are dropped (counted in rx_overruns too), so that nothing sent
 * before a stop (a SET_MODE to an active mode) acts after it.  The ring
 * keeps the frames received after it, in order.  A lane that is full
 * (urgent frames faster than the tick takes them) sends the next into the
 * ring like any other frame.
 *
 * Transmission: into any of the three mailboxes that is empty, lowest id
 * first on the bus (TXFP = 0); none empty: FJA_ERR_HAL_FULL; bus-off:
 * FJA_ERR_HAL_IO.
 *
 * Bus state: from ESR (BOFF, EPVF, EWGF, TEC, REC).  Bus-off recovery is
 * automatic (MCR.ABOM): the controller rejoins after 128 x 11 recessive
 * bits, as ISO 11898-1 allows; fja_bxcan_restart() forces the same through
 * initialisation mode.
 *
 * Bit timing (fja_bxcan_timing): from the APB1 clock, the bit rate and a
 * sample point, the prescaler and segments that give the exact bit rate
 * with 8..25 time quanta per bit and the sample point nearest the wish.
 * At 42 MHz: 1 Mbit/s = prescaler 3, 14 tq (1 + 11 + 2), sample point
 * 85.7 %; 500 kbit/s = prescaler 6, same segments.
 *
 * Every busy-wait on the peripheral (entering or leaving initialisation
 * or sleep mode) is bounded by cfg.wait_loops and ends in FJA_ERR_HAL_IO.
 * cfg.reg_hook, when not NULL, is called after each register write that
 * the hardware answers (mode requests, FIFO release, transmit request) and
 * in every wait: it lets a register-level model on the host react
 * (tests/unit/test_bxcan.c).  On the target it is NULL.
 */
#ifndef FJA_BXCAN_H
#define FJA_BXCAN_H

#include <stdbool.h>
#include <stdint.h>

#include "fja_can_ring.h"
#include "fja_hal_can.h"
#include "stm32f405_regs.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Bit timing of bxCAN: BTR's fields, in their natural units. */
typedef struct {
    uint16_t prescaler; /**< BRP + 1, 1..1024 */
    uint8_t bs1_tq;     /**< TS1 + 1, 1..16 (propagation + phase 1) */
    uint8_t bs2_tq;     /**< TS2 + 1, 1..8 */
    uint8_t sjw_tq;     /**< SJW + 1, 1..4 */
} fja_bxcan_timing_t;

/**
 * Prescaler and segments for bitrate_bps from pclk_hz with the sample point
 * nearest sample_permille (e.g. 875).  Returns 0, or FJA_ERR_HAL_ARG when no
 * setting gives the bit rate exactly (or an argument is 0 or NULL).
 * @retval FJA_OK *t set
 * @retval FJA_ERR_HAL_ARG t NULL, an argument 0, or no setting gives the bit rate exactly
 */
int fja_bxcan_timing(uint32_t pclk_hz, uint32_t bitrate_bps, uint16_t sample_permille,
                     fja_bxcan_timing_t *t);

/** The BTR value of a timing (normal mode, no loop-back, no silent mode). */
uint32_t fja_bxcan_btr(const fja_bxcan_timing_t *t);

/** Sample point of a timing, in per mille of the bit. */
uint32_t fja_bxcan_sample_permille(const fja_bxcan_timing_t *t);

/** Most acceptance filters one instance sets (CAN1's banks 0..13). */
#define FJA_BXCAN_MAX_FILTERS 14u

/** One acceptance filter: a data frame of the filter's format (standard
 * when `extended` is false, extended when true) with identifier `id_rx`
 * passes when ((id_rx ^ id) & mask) == 0; a frame of the other format and
 * remote frames never. */
typedef struct {
    uint32_t id;   /**< identifier, 0..0x7FF (standard) or 0..0x1FFFFFFF (extended) */
    uint32_t mask; /**< the identifier bits that must match, in the same range */
    bool extended; /**< the format the filter takes */
} fja_bxcan_filter_t;

typedef struct {
    stm32_can_t *regs; /**< STM32_CAN1 on the target, a model on the host */
    uint32_t pclk_hz;  /**< APB1 clock, 42 MHz on the board */
    uint32_t bitrate_bps;
    fja_bxcan_filter_t filters[FJA_BXCAN_MAX_FILTERS]; /**< the first n_filters are used */
    uint8_t n_filters;                                 /**< 1..FJA_BXCAN_MAX_FILTERS */
    uint32_t wait_loops;                               /**< bound of every busy-wait, > 0 */
    void (*reg_hook)(void *arg); /**< NULL on the target (see the header comment) */
    void *hook_arg;
    /** NULL: no urgent frames.  Else called in the receive interrupt for
     *  every frame; true puts it in the urgent lane (see the header comment).
     *  Must be bounded and interrupt-safe. */
    bool (*urgent)(const fja_hal_can_frame_t *f, void *arg);
    void *urgent_arg;
} fja_bxcan_cfg_t;

/** Urgent frames waiting at most (a power of two). */
#define FJA_BXCAN_URGENT_LEN 4u

/** An urgent frame, and the ring's push count when it came (what it supersedes). */
typedef struct {
    fja_hal_can_frame_t frame;
    uint32_t ring_mark;
} fja_bxcan_urgent_t;

typedef struct {
    fja_bxcan_cfg_t cfg;
    fja_bxcan_timing_t timing;
    fja_can_ring_t rx;
    fja_bxcan_urgent_t lane[FJA_BXCAN_URGENT_LEN];
    volatile uint32_t lane_head;     /* written by the interrupt only */
    volatile uint32_t lane_tail;     /* written by receive() only */
    volatile uint32_t rx_superseded; /* written by receive() only: ring frames an urgent one
                                        dropped */
    volatile uint32_t fifo_overruns; /* FOVR0 events reported by the hardware */
    volatile uint32_t bus_off_events;
    bool started;
} fja_bxcan_t;

/**
 * Reset the controller, set bit timing, filters, automatic bus-off
 * recovery and the FIFO-0 interrupt enables, and join the bus.  Returns 0,
 * FJA_ERR_HAL_ARG (cfg, filters, bit rate), or FJA_ERR_HAL_IO (the
 * controller did not acknowledge a mode change within cfg.wait_loops).
 * Thread context, interrupts of CAN1 not yet enabled in the NVIC.
 * @retval FJA_OK on the bus
 * @retval FJA_ERR_HAL_ARG c, cfg or regs NULL, wait_loops 0, filters out of range, or no timing for
 * the bit rate
 * @retval FJA_ERR_HAL_IO the controller did not acknowledge a mode change within cfg.wait_loops
 */
int fja_bxcan_init(fja_bxcan_t *c, const fja_bxcan_cfg_t *cfg);

/** CAN1_RX0 interrupt: move every frame of FIFO 0 into the ring (an urgent one into its lane). */
void fja_bxcan_rx_isr(fja_bxcan_t *c);

/** CAN1_SCE interrupt: count bus-off entries, acknowledge the error interrupt. */
void fja_bxcan_sce_isr(fja_bxcan_t *c);

/**
 * Leave and re-enter normal mode (bus-off recovery by software); 0 or FJA_ERR_HAL_IO.
 * @retval FJA_OK back in normal mode
 * @retval FJA_ERR_HAL_IO the controller did not acknowledge a mode change within cfg.wait_loops
 */
int fja_bxcan_restart(fja_bxcan_t *c);

/** Bind the CAN part. */
void fja_bxcan_bind(fja_bxcan_t *c, fja_hal_can_t *part);

#ifdef __cplusplus
}
#endif

#endif /* FJA_BXCAN_H */
