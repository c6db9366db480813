/*
 * fja_board_params.c - the board's configuration (see fja_board_params.h).
 */
#include "fja_board_params.h"

void fja_board_params(fja_app_cfg_t *cfg)
{
    fja_app_cfg_default(cfg);
    cfg->can_node_id = 1u;
    cfg->command_timeout_ticks = 100u; /* the default too: a host must send HEARTBEAT */
}

void fja_board_params_pil(fja_app_cfg_t *cfg, bool joint_grounded)
{
    fja_app_cfg_default(cfg);
    cfg->joint_grounded = joint_grounded;
}
