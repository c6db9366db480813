/*
 * vdrive_cia402.h - fja_vdrive --profile cia402: the virtual CiA 402 drive
 * (vd402.h) on SocketCAN, in front of the plant simulator.
 */
#ifndef VDRIVE_CIA402_H
#define VDRIVE_CIA402_H

#include <stdint.h>

#include "sim_loop.h"
#include "sim_params.h"

/**
 * Run the drive as node node_id (1..127) on iface until a signal, or for
 * n_syncs SYNCs (0: no limit).  Returns the process exit code (CU_EXIT_*).
 */
int vdrive_cia402_run(const char *prog, const char *iface, uint8_t node_id, sim_params_t *prm,
                      const sim_human_t *human, uint64_t n_syncs);

#endif /* VDRIVE_CIA402_H */
