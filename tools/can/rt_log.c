// SPDX-License-Identifier: Apache-2.0
/* rt_log.c - see rt_log.h. */
#define _GNU_SOURCE
#include "rt_log.h"

#include "fja_err.h"

#include <errno.h>
#include <fcntl.h>
#include <pthread.h>
#include <sched.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>
#include <unistd.h>

#define RT_LOG_PIPE_BYTES  (1 << 20)
#define RT_LOG_STACK_BYTES (64 * 1024) /* locked with the rest under mlockall */

typedef struct {
    int target;  /* the stream's file, moved off fd 1 or 2 */
    int read_fd; /* the pipe's end the writer reads */
    pthread_t thread;
    bool running;
} rt_stream_t;

static rt_stream_t streams[2];

static void *writer(void *arg)
{
    rt_stream_t *s = arg;
    char buf[4096];
    for (;;) {
        const ssize_t n = read(s->read_fd, buf, sizeof buf);
        if (n == 0) {
            break; /* every write end closed: drained */
        }
        if (n < 0) {
            if (errno == EINTR) {
                continue;
            }
            break;
        }
        for (ssize_t off = 0; off < n;) {
            const ssize_t w = write(s->target, buf + off, (size_t)(n - off));
            if (w < 0 && errno == EINTR) {
                continue;
            }
            if (w <= 0) {
                off = n; /* the file refuses: as without the pipe, the output is lost */
                continue;
            }
            off += w;
        }
    }
    return NULL;
}

/* Back to the files: closing the pipes' write ends lets the writers drain and end. */
static void reattach(void)
{
    (void)fflush(stdout);
    (void)fflush(stderr);
    for (int i = 0; i < 2; ++i) {
        rt_stream_t *s = &streams[i];
        if (!s->running) {
            continue;
        }
        (void)dup2(s->target, i + 1); /* closes fd i + 1, the last write end */
        (void)pthread_join(s->thread, NULL);
        (void)close(s->read_fd);
        (void)close(s->target);
        s->running = false;
    }
}

/* One stream (fd 1 or 2) behind a pipe and its writer. */
static int detach_one(int fd, rt_stream_t *s)
{
    int p[2];
    if (pipe2(p, O_CLOEXEC) != 0) {
        return FJA_ERR_TOOL_SYSTEM;
    }
    (void)fcntl(p[1], F_SETPIPE_SZ, RT_LOG_PIPE_BYTES); /* a smaller pipe still works */
    s->target = fcntl(fd, F_DUPFD_CLOEXEC, 3);
    s->read_fd = p[0];
    pthread_attr_t attr;
    struct sched_param sp = {.sched_priority = 0};
    bool ok = s->target >= 0 && pthread_attr_init(&attr) == 0;
    if (ok) {
        ok = pthread_attr_setinheritsched(&attr, PTHREAD_EXPLICIT_SCHED) == 0 &&
             pthread_attr_setschedpolicy(&attr, SCHED_OTHER) == 0 &&
             pthread_attr_setschedparam(&attr, &sp) == 0 &&
             pthread_attr_setstacksize(&attr, RT_LOG_STACK_BYTES) == 0 &&
             pthread_create(&s->thread, &attr, writer, s) == 0;
        (void)pthread_attr_destroy(&attr);
    }
    if (!ok) {
        const int e = errno;
        if (s->target >= 0) {
            (void)close(s->target);
        }
        (void)close(p[0]);
        (void)close(p[1]);
        errno = e;
        return FJA_ERR_TOOL_SYSTEM;
    }
    s->running = true;
    (void)dup2(p[1], fd);
    (void)close(p[1]);
    return FJA_OK;
}

int cu_log_detach(void)
{
    static bool registered;
    if (streams[0].running) {
        return FJA_OK;
    }
    if (!registered) {
        if (atexit(reattach) != 0) {
            return FJA_ERR_TOOL_SYSTEM;
        }
        registered = true;
    }
    (void)fflush(stdout);
    (void)fflush(stderr);
    if (detach_one(STDOUT_FILENO, &streams[0]) != 0) {
        return FJA_ERR_TOOL_SYSTEM;
    }
    if (detach_one(STDERR_FILENO, &streams[1]) != 0) {
        const int e = errno;
        reattach();
        errno = e;
        return FJA_ERR_TOOL_SYSTEM;
    }
    return FJA_OK;
}

int cu_realtime(const char *prog, unsigned prio)
{
    int rc = FJA_OK;
    /* The loop's messages must not wait on the log file. */
    if (cu_log_detach() == FJA_OK) {
        printf("%s: output: through a writer thread (the loop never waits on the log)\n", prog);
    } else {
        printf("%s: output: written from the loop (%s): a slow log file delays ticks\n", prog,
               strerror(errno));
        rc = FJA_ERR_TOOL_SYSTEM;
    }
    if (prio != 0u) {
        const struct sched_param sp = {.sched_priority = (int)prio};
        if (sched_setscheduler(0, SCHED_FIFO, &sp) == 0) {
            printf("%s: real-time: SCHED_FIFO priority %u\n", prog, prio);
        } else {
            printf("%s: real-time: SCHED_FIFO not permitted (%s): running SCHED_OTHER\n", prog,
                   strerror(errno));
            rc = FJA_ERR_TOOL_SYSTEM;
        }
    }
    /* After the writers exist: their stacks are locked too. */
    if (mlockall(MCL_CURRENT | MCL_FUTURE) == 0) {
        printf("%s: memory: locked (mlockall)\n", prog);
    } else {
        printf("%s: memory: mlockall not permitted (%s): pages may fault\n", prog, strerror(errno));
        rc = FJA_ERR_TOOL_SYSTEM;
    }
    return rc;
}
