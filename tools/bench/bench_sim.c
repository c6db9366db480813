// SPDX-License-Identifier: Apache-2.0
/*
 * bench_sim.c - speed of the closed-loop simulation: the plant (the exact
 * integrator by default, plant_substeps per tick) plus the real firmware
 * application step, ticked for a fixed simulated time.  Prints simulated
 * seconds per wall-clock second (target >= 2000 on one core), then one JSON
 * line.  Not a test.
 *
 *   bench_sim [--seconds S] [--case grounded|ankle_f|knee_f|knee_m] [--substeps N]
 *             [--integrator exact|rk4] [--repeat N]
 *
 * Each case runs N times (default 5) from a fresh start; the figure is the
 * fastest run (the least disturbed by other load on a shared machine), the
 * median is printed beside it.  Every run must give the same checksum (the
 * simulation is deterministic), or the program fails.
 *
 * The workload is P3's: mode TORQUE, structure FULL, desired torque
 * 1 N m sin(2 pi 5 Hz t), a new setpoint through fja_app_command every tick.
 */
#define _POSIX_C_SOURCE 200809L

#include <math.h>
#include <stdbool.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "sim_loop.h"
#include "sim_protocols.h"

#include "fja_math.h"

typedef struct {
    double seconds;
    const char *case_name;
    long substeps;
    uint32_t integrator; /* plant_integrator: 0 exact, 1 RK4 */
    long repeat;
} bench_opts_t;

#define BENCH_MAX_REPEAT 50

static double wall_s(void)
{
    struct timespec ts;
    (void)clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static void usage(FILE *out)
{
    fputs("usage: bench_sim [--seconds S] [--case grounded|ankle_f|knee_f|knee_m] [--substeps N]\n"
          "                 [--integrator exact|rk4] [--repeat N]\n"
          "Speed of the closed-loop simulation (plant + real firmware step), P3's\n"
          "workload; prints simulated seconds per wall second (best and median of\n"
          "the repeats) and one JSON line per case.  Default: grounded and knee_f.\n"
          "Exit status: 0 done; 1 a run failed to initialise or was not\n"
          "deterministic; 2 usage error (unknown option, missing or bad value).\n",
          out);
}

/* Returns 0 to run, 1 after --help, 2 on a usage error. */
static int parse(int argc, char **argv, bench_opts_t *o)
{
    *o = (bench_opts_t){
        .seconds = 2000.0, .case_name = NULL, .substeps = 10, .integrator = 0u, .repeat = 5};
    static const char *const opts[] = {"--seconds", "--case", "--substeps", "--integrator",
                                       "--repeat"};
    for (int i = 1; i < argc; i += 2) {
        if (strcmp(argv[i], "--help") == 0 || strcmp(argv[i], "-h") == 0) {
            usage(stdout);
            return 1;
        }
        bool known = false;
        for (size_t k = 0; k < sizeof opts / sizeof opts[0]; ++k) {
            known = known || strcmp(argv[i], opts[k]) == 0;
        }
        if (!known) {
            fprintf(stderr, "bench_sim: unknown option '%s' (try --help)\n", argv[i]);
            return 2;
        }
        if (i + 1 >= argc) {
            fprintf(stderr, "bench_sim: option %s needs a value\n", argv[i]);
            return 2;
        }
        char *end = NULL;
        if (strcmp(argv[i], "--seconds") == 0) {
            o->seconds = strtod(argv[i + 1], &end);
            if (*end != '\0' || !(o->seconds > 0.0 && o->seconds < 1e6)) {
                fprintf(stderr, "bench_sim: --seconds: bad value '%s'\n", argv[i + 1]);
                return 2;
            }
        } else if (strcmp(argv[i], "--case") == 0) {
            o->case_name = argv[i + 1];
        } else if (strcmp(argv[i], "--substeps") == 0) {
            o->substeps = strtol(argv[i + 1], &end, 10);
            if (*end != '\0' || o->substeps < 1 || o->substeps > (long)SIM_PLANT_MAX_SUBSTEPS) {
                fprintf(stderr, "bench_sim: --substeps: bad value '%s'\n", argv[i + 1]);
                return 2;
            }
        } else if (strcmp(argv[i], "--repeat") == 0) {
            o->repeat = strtol(argv[i + 1], &end, 10);
            if (*end != '\0' || o->repeat < 1 || o->repeat > BENCH_MAX_REPEAT) {
                fprintf(stderr, "bench_sim: --repeat: 1 to %d, not '%s'\n", BENCH_MAX_REPEAT,
                        argv[i + 1]);
                return 2;
            }
        } else if (strcmp(argv[i], "--integrator") == 0) {
            if (strcmp(argv[i + 1], "exact") == 0) {
                o->integrator = 0u;
            } else if (strcmp(argv[i + 1], "rk4") == 0) {
                o->integrator = 1u;
            } else {
                fprintf(stderr, "bench_sim: --integrator: exact or rk4, not '%s'\n", argv[i + 1]);
                return 2;
            }
        }
    }
    return 0;
}

/* One timed run; returns 0, or 1 when the loop does not initialise. */
/* One timed run from a fresh start: wall seconds and the checksum of tau_A;
 * returns 0, or 1 when the loop does not initialise. */
static int timed_run(const bench_opts_t *o, const sim_params_t *prm, const sim_case_t *c,
                     double *elapsed, double *checksum, uint64_t *ticks)
{
    static sim_loop_t loop; /* a program's own state, not library code */
    if (sim_loop_init(&loop, prm, &c->human) != FJA_OK ||
        sim_loop_enable(&loop, SIM_CONTROL_FULL, FJA_MODE_TORQUE) != FJA_OK) {
        fprintf(stderr, "bench_sim: initialisation failed (firmware error %d: %s)\n", loop.fw_err,
                fja_err_name(loop.fw_err));
        return 1;
    }
    const uint64_t n = (uint64_t)llround(o->seconds / loop.plant.cfg.tick_s);
    const double w = FJA_TWO_PI * 5.0;
    double sum = 0.0;
    sim_sample_t s;
    const double t0 = wall_s();
    for (uint64_t k = 0; k < n; ++k) {
        (void)sim_loop_set_torque(&loop, sin(w * (double)k * loop.plant.cfg.tick_s));
        sim_loop_tick(&loop, &s);
        sum += s.tau_a_nm;
    }
    *elapsed = wall_s() - t0;
    *checksum = sum;
    *ticks = n;
    return 0;
}

static int cmp_double(const void *a, const void *b)
{
    const double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static int bench_case(const bench_opts_t *o, const sim_params_t *prm, const sim_case_t *c)
{
    double wall[BENCH_MAX_REPEAT];
    double checksum = 0.0;
    uint64_t ticks = 0u;
    for (long r = 0; r < o->repeat; ++r) {
        double sum = 0.0;
        if (timed_run(o, prm, c, &wall[r], &sum, &ticks) != 0) {
            return 1;
        }
        if (r > 0 && sum != checksum) {
            fprintf(stderr, "bench_sim: %s: run %ld gave checksum %.17g, run 0 %.17g\n", c->name, r,
                    sum, checksum);
            return 1;
        }
        checksum = sum;
    }
    qsort(wall, (size_t)o->repeat, sizeof wall[0], cmp_double);
    const double best = wall[0];
    const double median = wall[o->repeat / 2];
    const double rate = best > 0.0 ? o->seconds / best : (double)INFINITY;
    const double rate_median = median > 0.0 ? o->seconds / median : (double)INFINITY;
    const double ns = ticks > 0u ? 1e9 * best / (double)ticks : 0.0;
    const char *integ = o->integrator != 0u ? "rk4" : "exact";
    printf("bench_sim: %s, %ld substeps, %s: %.1f s simulated in %.3f s wall (best of %ld): "
           "%.0f simulated s per wall s, median %.0f (%.0f ns per tick; target >= 2000)\n",
           c->name, o->substeps, integ, o->seconds, best, o->repeat, rate, rate_median, ns);
    printf("{\"bench\": \"sim\", \"case\": \"%s\", \"substeps\": %ld, \"integrator\": \"%s\", "
           "\"sim_s\": %.3f, \"wall_s\": %.6f, \"sim_s_per_wall_s\": %.1f, "
           "\"median_sim_s_per_wall_s\": %.1f, \"repeats\": %ld, \"ns_per_tick\": %.1f, "
           "\"checksum\": %.9g}\n",
           c->name, o->substeps, integ, o->seconds, best, rate, rate_median, o->repeat, ns,
           checksum);
    return 0;
}

int main(int argc, char **argv)
{
    bench_opts_t o;
    const int prc = parse(argc, argv, &o);
    if (prc != 0) {
        return prc == 1 ? 0 : 2;
    }
    sim_params_t prm;
    sim_params_default(&prm);
    prm.plant_substeps = (uint32_t)o.substeps;
    prm.plant_integrator = o.integrator;
    sim_case_t cases[SIM_P3_CASES];
    const size_t n_cases = sim_p3_cases(&prm, cases);
    int status = 0;
    bool found = false;
    for (size_t i = 0; i < n_cases; ++i) {
        const bool wanted = o.case_name != NULL ? strcmp(cases[i].name, o.case_name) == 0
                                                : (strcmp(cases[i].name, "grounded") == 0 ||
                                                   strcmp(cases[i].name, "knee_f") == 0);
        if (wanted) {
            found = true;
            status |= bench_case(&o, &prm, &cases[i]);
        }
    }
    if (!found) {
        fprintf(stderr, "bench_sim: unknown case '%s'\n", o.case_name);
        return 2;
    }
    return status;
}
