// SPDX-License-Identifier: Apache-2.0
/*
 * rt_log.h - a real-time loop's process: output that never waits on its
 * file, a priority, and memory that never faults.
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
 *
 * A page fault stalls a loop the same way: a page of the program or of a
 * library touched for the first time (a rarely taken branch, a stack
 * grown) is read from its file, which on a 9p share or a busy disk takes
 * milliseconds.  cu_realtime locks every page in memory (mlockall, present
 * and future) after detaching the output, and sets SCHED_FIFO when asked.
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

/**
 * Prepare the process for its loop: cu_log_detach, then SCHED_FIFO at prio
 * (1..99; 0 leaves the scheduling as it is, set by chrt, say), then
 * mlockall(MCL_CURRENT | MCL_FUTURE).  Prints one line per step on stdout,
 * "PROG: output: ...", "PROG: real-time: ..." (not for prio 0) and
 * "PROG: memory: ...", saying what it got and, where a step was refused,
 * why; a refused step is not an error: the loop runs, with the stalls that
 * step would have prevented.
 * @retval FJA_OK every step taken (the codes: fja_err.h)
 * @retval FJA_ERR_TOOL_SYSTEM a step refused (its line says which)
 */
int cu_realtime(const char *prog, unsigned prio);

#ifdef __cplusplus
}
#endif

#endif /* RT_LOG_H */
