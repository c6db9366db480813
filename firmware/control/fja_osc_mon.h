// SPDX-License-Identifier: Apache-2.0
/*
 * fja_osc_mon.h - a loop that oscillates: against the current limit, or
 * growing below it.
 *
 * A loop whose delay or current lag exceeds what its design declares rings
 * near its crossover (about 50 Hz for the reference design with two
 * undeclared ticks) and grows until the motor command saturates, one way,
 * then the other, every half period.  Friction can hide the ringing in the
 * spring torque (a motor in stiction holds still), and bounded states and
 * the other checks may let it run; the command's saturation does not.
 *
 * The check, each tick while armed (fja_osc_mon_in_t.armed):
 *   an episode is a run of at least FJA_OSC_MON_MIN_WIDTH consecutive ticks
 *   at the current limit with one sign (the quantisation's spikes reach the
 *   limit for single ticks, and so does the first tick after a step);
 *   consecutive episodes of alternating sign, each starting at most
 *   half_period_max_ticks after the previous one and with the desired
 *   torque within ref_band_nm of its value at the previous one, form a
 *   chain (a desired torque that itself swings fast, as P3 drives above
 *   35 Hz, saturates the command by right, and moves by twice its
 *   amplitude from one half period to the next: the chain restarts);
 *   a chain of `episodes` episodes is an OSCILLATION.  Each episode must
 *   fall in its own half wave of the command (a run of one sign of
 *   tau_m), and the chain's half waves must follow each other, each
 *   lasting FJA_OSC_MON_LOBE_MIN_TICKS or more: a half wave that ends
 *   sooner, or without an episode, restarts the chain.  Ringing swings
 *   the command from one limit to the other once per half period;
 *   joint-encoder noise that a design passes to the command at 100-170 Hz
 *   reaches the limit in half waves of 2 to 4 ticks, with half waves
 *   between them that do not (docs/safety.md, "Reading noise").
 * A chain that begins within FJA_OSC_MON_SETTLE_TICKS of arming (an
 * enable's transient) needs FJA_OSC_MON_EARLY_EXTRA episodes more.
 *
 * The growth, each armed tick as well: before the ringing reaches the
 * limit it grows by a fixed factor every half period (about 1.8 for the
 * reference design with two undeclared ticks), where a stable loop's
 * transient decays and noise has no order.  The command less its own
 * low-pass (h = tau_m - LPF(tau_m), FJA_OSC_MON_HPF_ALPHA per tick, about
 * 10 Hz at 1 kHz, so that a slow swing's command does not hide the sign)
 * is cut into lobes, maximal runs of one sign of h; a lobe counts when it
 * lasts FJA_OSC_MON_LOBE_MIN_TICKS to half_period_max_ticks ticks.
 * Consecutive counted lobes whose peaks |h| each reach
 * FJA_OSC_MON_GROWTH times the previous one's, the previous at least the
 * floor, with the desired torque within a range of ref_band_nm, and of
 * the floor where that is smaller, over the whole chain, form a growing
 * chain (a desired torque that moves by more than the floor explains lobes
 * of the floor's size: the onset of a small sine is such a chain); one of
 * FJA_OSC_MON_GROW_LOBES lobes is an OSCILLATION as well, latched in the
 * last lobe as soon as its peak has grown enough and it has lasted
 * FJA_OSC_MON_LOBE_MIN_TICKS.  Noise's lobes last a tick or three; a loop
 * that follows a swinging desired torque moves it beyond the band, or its
 * lobes last longer than half_period_max_ticks.  The floor follows the
 * joint encoder's resolution: FJA_OSC_MON_GROW_FLOOR_NM_RAD times one
 * joint count (rad), because the joint encoder's staircase, through the
 * joint-angle path, makes slow lobes of a size that scales with its count
 * which may by chance grow for a few lobes.
 * Disarmed, both checks restart from the next armed tick.
 *
 * What it does not see: an oscillation that neither grows nor reaches the
 * current limit (docs/safety.md, "Oscillation").
 *
 * Instances: the caller owns the configuration and the state; no globals,
 * no allocation.  fja_osc_mon_step is for the control interrupt: a few
 * dozen comparisons, two multiplications and a low-pass, no loop, never
 * fails.
 */
#ifndef FJA_OSC_MON_H
#define FJA_OSC_MON_H

#include <stdbool.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/** Ticks at the limit with one sign that make an episode. */
#define FJA_OSC_MON_MIN_WIDTH 2u

/** The transient of an enable (the mode blend's 50 ms) may touch the limit
 * both ways four times with one tick of undeclared delay and still die
 * away: a chain whose first episode comes within this many armed ticks
 * needs FJA_OSC_MON_EARLY_EXTRA more episodes. */
#define FJA_OSC_MON_SETTLE_TICKS 50u
#define FJA_OSC_MON_EARLY_EXTRA  2u

/** The growth check (docs/safety.md, "Oscillation", says how they were
 * chosen): lobes in a growing chain that trip, the least growth of a lobe's
 * peak over the previous one's, the shortest lobe that counts, the least
 * peak a chain grows from per radian of one joint count (N m/rad: 0.96 N m
 * at 19 bits; 31 N m at 14 bits, near the reference current limit of
 * 36 N m, where only lobes that swing from one limit to the other can
 * grow from it and the check at the limit acts first), and the low-pass's
 * coefficient per tick. */
#define FJA_OSC_MON_GROW_LOBES        4u
#define FJA_OSC_MON_GROWTH            1.3f
#define FJA_OSC_MON_LOBE_MIN_TICKS    5u
#define FJA_OSC_MON_GROW_FLOOR_NM_RAD 8.0e4f
#define FJA_OSC_MON_HPF_ALPHA         0.0625f

/** Configuration (the bounds; docs/safety.md says how they were chosen). */
typedef struct {
    uint8_t episodes; /**< alternating episodes that trip, 2 .. 64; 0: the check is off */
    uint16_t half_period_max_ticks; /**< longest start-to-start gap of two episodes, >= 2 */
    float ref_band_nm;              /**< the desired torque's largest move over a chain, > 0 */
} fja_osc_mon_cfg_t;

/** Per-tick inputs. */
typedef struct {
    bool armed;       /**< current may flow and nothing is latched */
    bool at_limit;    /**< the motor command was clipped at the current limit this tick */
    float tau_m_nm;   /**< the motor command (its sign is the episode's) */
    float tau_des_nm; /**< the desired torque the controller used this tick */
} fja_osc_mon_in_t;

/** State. */
typedef struct {
    const fja_osc_mon_cfg_t *cfg;
    int8_t run_sign;      /**< sign of the present run at the limit, 0: none */
    uint16_t run_len;     /**< its ticks (saturates) */
    int8_t last_sign;     /**< sign of the chain's last episode */
    uint8_t count;        /**< episodes in the chain, 0: no chain */
    uint16_t since;       /**< ticks since the chain's last episode started (saturates) */
    uint32_t chain_ticks; /**< ticks from the chain's first episode to its last */
    float tau_ref_nm;     /**< the desired torque at the chain's first episode */
    uint8_t peak_count;   /**< longest chain seen (the margin: docs/safety.md) */
    uint16_t armed_ticks; /**< armed ticks so far, up to FJA_OSC_MON_SETTLE_TICKS */
    bool chain_early;     /**< the chain began within FJA_OSC_MON_SETTLE_TICKS of arming */
    int8_t half_sign;     /**< sign of the command's present half wave, 0: none */
    uint16_t half_len;    /**< its ticks (saturates) */
    bool half_episode;    /**< an episode began in it */
    /* the growth check */
    float grow_floor_nm;   /**< FJA_OSC_MON_GROW_FLOOR_NM_RAD times one joint count */
    float grow_band_nm;    /**< the desired torque's largest move over a chain: the
                                smaller of ref_band_nm and grow_floor_nm */
    float lp_nm;           /**< the command's low-pass */
    bool lp_started;       /**< lp_nm holds a command (false: the first armed tick sets it) */
    int8_t lobe_sign;      /**< sign of the present lobe, 0: none */
    uint16_t lobe_len;     /**< its ticks (saturates) */
    float lobe_peak_nm;    /**< its largest |h| so far */
    float prev_peak_nm;    /**< the last counted lobe's peak, 0: none */
    float grow_tau_min_nm; /**< the desired torque's least value over the growing chain */
    float grow_tau_max_nm; /**< and its largest */
    uint8_t grow_count;    /**< counted lobes in the growing chain, 0: none */
    uint32_t grow_ticks;   /**< their ticks */
    uint8_t peak_grow;     /**< longest growing chain seen (the margin: docs/safety.md) */
} fja_osc_mon_t;

/**
 * FJA_OK, FJA_ERR_NULL, FJA_ERR_RANGE or FJA_ERR_NONFINITE for cfg.
 * @retval FJA_OK valid (or off: episodes 0)
 * @retval FJA_ERR_NULL cfg is NULL
 * @retval FJA_ERR_NONFINITE ref_band_nm is NaN or infinite
 * @retval FJA_ERR_RANGE episodes outside 2..64, half_period_max_ticks < 2 or ref_band_nm not > 0
 */
int fja_osc_mon_check_cfg(const fja_osc_mon_cfg_t *cfg);

/**
 * Initialise m on cfg for a joint encoder whose count is joint_count_rad
 * (2 pi / counts per revolution; it sets the growth check's floor).
 * Checked first; m untouched on an error.
 * @retval FJA_OK
 * @retval FJA_ERR_NULL m or cfg NULL
 * @retval FJA_ERR_RANGE a bound of cfg out of range, or joint_count_rad not > 0
 * @retval FJA_ERR_NONFINITE cfg->ref_band_nm or joint_count_rad not finite
 */
int fja_osc_mon_init(fja_osc_mon_t *m, const fja_osc_mon_cfg_t *cfg, float joint_count_rad);

/**
 * One tick.  Returns true when the chain at the limit reached
 * cfg->episodes, or the growing chain FJA_OSC_MON_GROW_LOBES lobes (the
 * caller latches OSCILLATION); *half_period_ticks is then the chain's mean
 * half period in ticks (of its ended lobes for the growing chain).  Never fails; a NULL argument
 * returns false.
 */
bool fja_osc_mon_step(fja_osc_mon_t *m, const fja_osc_mon_in_t *in, float *half_period_ticks);

#ifdef __cplusplus
}
#endif

#endif /* FJA_OSC_MON_H */
