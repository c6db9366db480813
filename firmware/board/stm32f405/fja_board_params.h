/*
 * fja_board_params.h - where the board's parameters live.
 *
 * The application's configuration (fja_app_cfg_t: the controller's design
 * inputs, encoder scaling, CAN node id, timeouts) is built at boot from the
 * firmware's defaults (firmware/control/fja_defaults.c, the reference
 * actuator: compiled into flash) with the board's choices below applied.
 * A different actuator changes fja_defaults.c or this function and is
 * re-flashed.
 */
#ifndef FJA_BOARD_PARAMS_H
#define FJA_BOARD_PARAMS_H

#include <stdbool.h>

#include "fja_app.h"

#define FJA_BOARD_CAN_BPS          1000000u
#define FJA_BOARD_AMP_FULL_SCALE_A 10.0f /* amplifier current at 90 % PWM duty */

/** The board's configuration: defaults, node 1, command timeout 100 ms on the bus. */
void fja_board_params(fja_app_cfg_t *cfg);

/**
 * The PIL and cost variants': the defaults, as the simulator's loop runs them
 * (host_sim/sim_loop.c), with joint_grounded as the run says (the simulated
 * bench: identification may be armed on a held joint).
 */
void fja_board_params_pil(fja_app_cfg_t *cfg, bool joint_grounded);

#endif /* FJA_BOARD_PARAMS_H */
