// SPDX-License-Identifier: Apache-2.0
/*
 * vdrive_cia402.h - fja_vdrive --profile cia402: the virtual CiA 402 drive
 * (vd402.h) on SocketCAN, in front of the plant simulator.
 */
#ifndef VDRIVE_CIA402_H
#define VDRIVE_CIA402_H

#include <stdint.h>

#include "sim_loop.h"
#include "sim_params.h"
#include "vd402.h"

/**
 * One SYNC between the drive core and the plant (pure; what the profile does
 * at each SYNC): latch the encoders and actualise the RPDO (vd402_sync, the
 * TPDOs into *tpdo), advance the drive clock by 1 ms (its frames into
 * *other), and give the plant the current of the torque applied, per mille
 * of 0x6075, with the power stage enabled in operation enabled and quick
 * stop active only.
 */
void vdrive_cia402_on_sync(vd402_t *d, const fja_hal_encoder_t *motor,
                           const fja_hal_encoder_t *joint, vd402_out_t *tpdo, vd402_out_t *other,
                           sim_remote_answer_t *ans);

/**
 * Run the drive as node node_id (1..127) on iface until a signal, or for
 * n_syncs SYNCs (0: no limit).  Returns the process exit code (CU_EXIT_*).
 */
int vdrive_cia402_run(const char *prog, const char *iface, uint8_t node_id, sim_params_t *prm,
                      const sim_human_t *human, uint64_t n_syncs);

#endif /* VDRIVE_CIA402_H */
