// SPDX-License-Identifier: Apache-2.0
/*
 * rt_log.h - output of a real-time loop that never waits on its file.
 *
 * fja_node and fja_vdrive print from inside their 1 ms loops (a fault, a
 * refused command, a bus state).  A write to a log file can stall for
 * milliseconds: a disk, a terminal, a network or 9p share.  Stalled there,
 * the drive sends its encoder frame late and the node's deadline trips.
 *
 * cu_log_detach puts a pipe between stdout/stderr and their files and starts
 * one writer thread per stream, at normal (SCHED_OTHER) priority, that
 * empties each pipe into the file.  A printf in the loop then costs a copy
 * into the pipe (1 MiB where the kernel allows it, its default 64 KiB
 * otherwise).  Nothing is dropped: the loop waits only when the pipe is full,
 * that is when the file has taken nothing for that much output.  At exit
 * (return from main or exit()) both pipes are drained and the writers
 * joined; output written in the last instant before a crash can be lost.
 */
#ifndef RT_LOG_H
#define RT_LOG_H

#ifdef __cplusplus
extern "C" {
#endif

/**
 * Detach stdout and stderr from their files, as above; their stdio
 * buffering stays what it was.  Call before the loop (before or after SCHED_FIFO: the
 * writers are created with SCHED_OTHER explicitly).
 * @retval FJA_OK detached (the codes: fja_err.h)
 * @retval FJA_ERR_TOOL_SYSTEM not detached (no pipe or thread): the streams
 *         are unchanged and still work, with the waits on the file as
 *         before; errno says why
 */
int cu_log_detach(void);

#ifdef __cplusplus
}
#endif

#endif /* RT_LOG_H */
