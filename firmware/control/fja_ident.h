// SPDX-License-Identifier: Apache-2.0
/*
 * fja_ident.h - excitation generator for the identification of the motor
 * side of the actuator (I_M, C_M, F_c, k, d_0; tools/ident fits them).
 *
 * Meant for a GROUNDED joint only: the joint (output) is locked to the
 * frame, so the motor equation is
 *
 *   I_M th'' + C_M th' + F_c sgn(th') + d_0 + k (th - th_h) = N K_t i
 *
 * with th_h constant, and the spring alone holds the motor.  Never run it
 * with a person on the joint.
 *
 * Sequence, one value per control tick n = 0, 1, ..., n_ticks - 1
 * (n_ticks = round(duration_s / period_s)):
 *
 *   PRBS   i_n = bias_a + amplitude_a * b_n,  b_n = +1 / -1
 *          b_n is the output of a maximal-length Fibonacci LFSR of
 *          prbs_order bits (period 2^order - 1 bits), each bit held for
 *          prbs_hold_ticks ticks.  Feedback: the XOR of the taps of a
 *          primitive polynomial of that order (table in fja_ident.c,
 *          Xilinx XAPP052); state s -> (s << 1 | fb) & (2^order - 1);
 *          b_n = +1 when the bit shifted in is 1.  prbs_seed (its low
 *          order bits, nonzero) is the initial state.
 *   CHIRP  i_n = bias_a + amplitude_a * sin(2 pi phi_n), a linear sweep
 *          from chirp_f0_hz to chirp_f1_hz over the duration:
 *          phi_{n+1} = phi_n + f_n period_s (mod 1),
 *          f_n = f0 + (f1 - f0) n / n_ticks, phi_0 = 0.  The phase is
 *          accumulated modulo 1 in float, so a long sweep keeps its
 *          resolution.
 *
 * After n_ticks (or after fja_ident_abort) the generator is done: it
 * returns exactly 0 A forever and fja_ident_done() is true.
 *
 * Bounds.  fja_ident_init accepts only
 *   |bias_a| + amplitude_a <= FJA_IDENT_MAX_FRACTION * current_limit_a
 * (50 % of the drive's current limit), and fja_ident_step clips its result
 * to that bound (|bias| + amplitude) in any case, so the value returned is
 * never above it, whatever the float rounding.
 *
 * How the application uses it (the IDENT use).  With the joint locked, the
 * application keeps running fja_app_step as usual with the controller in
 * FJA_MODE_DISABLED, so the encoders are read and checked and the
 * controller's deflection, velocity and sensor limits stay active; but the
 * current written to the drive is fja_ident_step()'s value instead of the
 * controller's zero, and it drops to zero (and the generator is aborted)
 * the tick a controller fault latches.  Every tick it logs the time, the
 * motor and joint angles as the firmware read them, and the command.  This
 * is the application's IDENT operation (firmware/app/fja_app.h,
 * FJA_CMD_START_IDENT / FJA_CMD_STOP_IDENT, CAN frames START_IDENT,
 * STOP_IDENT and IDENT_LOG); the host simulator runs it through the
 * application (host_sim/sim_ident.h, tools/ident/fja_ident_run).
 *
 * Instances: the caller owns fja_ident_t and its configuration (which must
 * outlive it); no globals, no allocation.  fja_ident_init / fja_ident_reset
 * from thread context; fja_ident_step from the control interrupt: it never
 * fails, never blocks, has no data-dependent loop, and costs a handful of
 * integer operations (PRBS) or one sinf (CHIRP).
 */
#ifndef FJA_IDENT_H
#define FJA_IDENT_H

#include <stdbool.h>
#include <stdint.h>

#include "fja_err.h"

#ifdef __cplusplus
extern "C" {
#endif

/** |bias| + amplitude may be at most this fraction of the current limit. */
#define FJA_IDENT_MAX_FRACTION 0.5f
/** Longest sequence accepted, s. */
#define FJA_IDENT_MAX_DURATION_S 3600.0f
/** PRBS orders accepted (register length in bits). */
#define FJA_IDENT_PRBS_ORDER_MIN 3u
#define FJA_IDENT_PRBS_ORDER_MAX 31u

typedef enum {
    FJA_IDENT_PRBS = 0,  /**< maximal-length binary sequence */
    FJA_IDENT_CHIRP = 1, /**< linear frequency sweep */
    FJA_IDENT_KIND_COUNT_ = 2
} fja_ident_kind_t;

/** Configuration; may live in flash; validated by fja_ident_init. */
typedef struct {
    fja_ident_kind_t kind;
    float period_s;        /**< control tick, 1e-5 .. 0.1 s */
    float current_limit_a; /**< the drive's current limit, > 0, finite */
    float amplitude_a;     /**< > 0; |bias_a| + amplitude_a <= 0.5 current_limit_a */
    float bias_a;          /**< constant offset, finite */
    float duration_s;      /**< length of the sequence, at least one tick, <= 3600 s */
    /* PRBS */
    uint8_t prbs_order;       /**< 3 .. 31 */
    uint16_t prbs_hold_ticks; /**< ticks per bit, >= 1 */
    uint32_t prbs_seed;       /**< initial register; its low prbs_order bits must not be 0 */
    /* CHIRP */
    float chirp_f0_hz; /**< start frequency, >= 0 */
    float chirp_f1_hz; /**< end frequency, f0 < f1 <= 0.5 / period_s */
} fja_ident_cfg_t;

/** Instance state (RAM).  Treat as opaque. */
typedef struct {
    const fja_ident_cfg_t *cfg;
    uint32_t n_ticks;   /* length of the sequence */
    uint32_t tick;      /* ticks produced so far */
    uint32_t lfsr;      /* PRBS register */
    uint32_t mask;      /* 2^order - 1 */
    uint32_t taps;      /* feedback tap mask */
    uint16_t hold_left; /* ticks left on the present bit */
    float level;        /* present PRBS level, +1 or -1 */
    float phase;        /* chirp phase in cycles, [0, 1) */
    float f_hz;         /* present chirp frequency */
    float df_hz;        /* chirp frequency increment per tick */
    float bound_a;      /* |bias| + amplitude */
    bool done;
} fja_ident_t;

/**
 * Validate cfg and start the sequence at tick 0.  Returns FJA_OK,
 * FJA_ERR_NULL, FJA_ERR_NONFINITE (a NaN or infinite float) or
 * FJA_ERR_RANGE (any value outside the range given above, an unknown kind,
 * a zero seed).  *g is untouched on error.
 * @retval FJA_OK started at tick 0
 * @retval FJA_ERR_NULL g or cfg is NULL
 * @retval FJA_ERR_NONFINITE a float of cfg is NaN or infinite
 * @retval FJA_ERR_RANGE a value outside its range, an unknown kind, a zero seed
 */
int fja_ident_init(fja_ident_t *g, const fja_ident_cfg_t *cfg);

/** Restart the same sequence from tick 0 (same seed, same phase). */
void fja_ident_reset(fja_ident_t *g);

/**
 * The current command for this tick, A, then advance one tick.  Never
 * above the bound |bias| + amplitude; 0 once done (and for g NULL or not
 * initialised).
 */
float fja_ident_step(fja_ident_t *g);

/** True once the sequence has ended or was aborted. */
bool fja_ident_done(const fja_ident_t *g);

/** End the sequence now: every later step returns 0 A. */
void fja_ident_abort(fja_ident_t *g);

/** Number of ticks of the whole sequence (0 for g NULL). */
uint32_t fja_ident_length_ticks(const fja_ident_t *g);

/** The PRBS shift register as the last step left it (0 for g NULL; diagnostics, tests). */
uint32_t fja_ident_prbs_register(const fja_ident_t *g);

#ifdef __cplusplus
}
#endif

#endif /* FJA_IDENT_H */
