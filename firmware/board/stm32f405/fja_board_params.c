// SPDX-License-Identifier: Apache-2.0
/*
 * fja_board_params.c - the board's configuration and its store (see fja_board_params.h).
 */
#include "fja_board_params.h"

#include "fja_defaults.h"

#include <stddef.h>

void fja_board_params(fja_app_cfg_t *cfg)
{
    fja_app_cfg_default(cfg);
    cfg->can_node_id = 1u;
    cfg->command_timeout_ticks = 100u; /* the default too: a host must send HEARTBEAT */
    /* the AS5047P's reading noise makes a standing value a fault
     * (docs/safety.md, "Stuck encoders"); the quadrature counter has none */
    cfg->joint_stuck_readings = FJA_APP_STUCK_JOINT_READINGS;
}

fja_params_boot_t fja_board_params_load(fja_params_store_t *st, fja_hal_flash_t flash,
                                        fja_app_cfg_t *cfg)
{
    if (fja_params_store_init(st, flash, 0u, 1u) != FJA_OK) {
        *st = (fja_params_store_t){.newest_page = -1};
        fja_board_params(cfg);
        return FJA_PARAMS_BOOT_DEFAULTS_CORRUPT;
    }
    const fja_params_boot_t boot = fja_params_load(st, cfg);
    if (!fja_params_boot_loaded(boot)) {
        fja_board_params(cfg);
    }
    return boot;
}

bool fja_board_params_service(fja_app_t *app, const fja_board_save_ops_t *ops)
{
    if (!fja_app_save_pending(app)) {
        return false;
    }
    ops->tick_mask(ops->arg, true);
    ops->drive_off(ops->arg);
    ops->watchdog_window(ops->arg, true);
    (void)fja_app_service(app); /* the answer goes out with the next tick */
    ops->watchdog_window(ops->arg, false);
    ops->tick_mask(ops->arg, false);
    return true;
}

void fja_board_params_pil(fja_app_cfg_t *cfg, bool joint_grounded)
{
    fja_app_cfg_default(cfg);
    /* outside a class the simulator runs the shared design (sim_loop.c) */
    fja_ctrl_cfg_default(&cfg->ctrl);
    cfg->joint_grounded = joint_grounded;
}
