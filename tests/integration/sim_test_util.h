// SPDX-License-Identifier: Apache-2.0
/*
 * sim_test_util.h - assertions shared by the closed-loop protocol tests.
 *
 * Every check prints the measured figure beside its limit, so a failing
 * run says by how much it missed.  The limits are the targets of the
 * issues; they are written out in each test, never computed from the run.
 */
#ifndef SIM_TEST_UTIL_H
#define SIM_TEST_UTIL_H

#include <math.h>
#include <stdarg.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* cmocka.h (fail_msg) must be included before this header. */

/*
 * Two kinds of check.  A TARGET check is a target of an issue; a HARD check
 * is everything else a run must satisfy: no fault, a finite figure, and the
 * BOUND of a target that is known to be short (a regression limit, written
 * out in the test: for example the encoder floor plus a margin).
 *
 * Normally every check must pass.  With --shortfall (the ctest entries of
 * targets listed as short in tests/integration/CMakeLists.txt), an entry
 * passes only if at least one TARGET check missed, every HARD check passed
 * and at least one BOUND was checked: it fails on a regression beyond the
 * bound, on a fault, and on the day its target is met (then take it off the
 * list).
 */
/* |value| <= limit */
#define EXPECT_ABS_LE(what, value, limit)                                                        \
    expect_true_(EXPECT_TARGET_, fabs(value) <= (limit), "%s = %.6g, |.| must be <= %.6g", what, \
                 (double)(value), (double)(limit))

/* value <= limit */
#define EXPECT_LE(what, value, limit)                                                    \
    expect_true_(EXPECT_TARGET_, (value) <= (limit), "%s = %.6g, must be <= %.6g", what, \
                 (double)(value), (double)(limit))

/* value >= limit */
#define EXPECT_GE(what, value, limit)                                                    \
    expect_true_(EXPECT_TARGET_, (value) >= (limit), "%s = %.6g, must be >= %.6g", what, \
                 (double)(value), (double)(limit))

/* |value - ref| <= rel |ref| */
#define EXPECT_REL(what, value, ref, rel)                                            \
    expect_true_(EXPECT_TARGET_, fabs((value) - (ref)) <= (rel)*fabs(ref),           \
                 "%s = %.6g, must be within %.3g %% of %.6g", what, (double)(value), \
                 100.0 * (double)(rel), (double)(ref))

/* A hard check: no latched fault. */
#define EXPECT_NO_FAULT(what, fault_bits)                                                  \
    expect_true_(EXPECT_HARD_, (fault_bits) == 0u, "%s: fault bits 0x%x, must be 0", what, \
                 (unsigned)(fault_bits))

/* A hard check: an enumerated result is the one wanted (printed by name). */
#define EXPECT_STATE(what, got, want, name_of)                                            \
    expect_true_(EXPECT_HARD_, (got) == (want), "%s: %s, must be %s", what, name_of(got), \
                 name_of(want))

/* The bound of a short target: value finite and value <= bound (hard). */
#define BOUND_LE(what, value, bound)                                                    \
    expect_true_(EXPECT_BOUND_, isfinite((double)(value)) && (value) <= (bound),        \
                 "bound: %s = %.6g, must be finite and <= %.6g", what, (double)(value), \
                 (double)(bound))

/* The bound of a short target: value finite and value >= bound (hard). */
#define BOUND_GE(what, value, bound)                                                    \
    expect_true_(EXPECT_BOUND_, isfinite((double)(value)) && (value) >= (bound),        \
                 "bound: %s = %.6g, must be finite and >= %.6g", what, (double)(value), \
                 (double)(bound))

typedef enum { EXPECT_TARGET_, EXPECT_HARD_, EXPECT_BOUND_ } expect_kind_t;

/* Prints every check; records a failure without stopping, so that one run
 * reports all its misses.  Call expect_done() at the end of the test. */
static bool expect_shortfall_mode_;
static unsigned expect_target_missed_, expect_hard_missed_, expect_bounds_;

__attribute__((format(printf, 3, 4))) static void expect_true_(expect_kind_t kind, bool ok,
                                                               const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    fputs(ok ? "  ok    " : "  MISS  ", stdout);
    vprintf(fmt, ap);
    fputc('\n', stdout);
    va_end(ap);
    if (kind == EXPECT_BOUND_) {
        expect_bounds_++;
    }
    if (!ok) {
        if (kind == EXPECT_TARGET_) {
            expect_target_missed_++;
        } else {
            expect_hard_missed_++;
        }
    }
}

static void expect_done(void)
{
    const unsigned target = expect_target_missed_, hard = expect_hard_missed_,
                   bounds = expect_bounds_;
    expect_target_missed_ = expect_hard_missed_ = expect_bounds_ = 0u;
    (void)fflush(stdout); /* cmocka reports on stderr: keep the order */
    if (!expect_shortfall_mode_) {
        if (target + hard > 0u) {
            fail_msg("at least one figure missed its target (MISS lines above)");
        }
        return;
    }
    if (hard > 0u) {
        fail_msg("shortfall entry: a hard check or the bound of the short target failed "
                 "(MISS lines above): a regression");
    }
    if (bounds == 0u) {
        fail_msg("shortfall entry without a bound: the test must bound its figure");
    }
    if (target == 0u) {
        fail_msg("shortfall entry meets its target: take it off the SHORTFALL list in "
                 "tests/integration/CMakeLists.txt");
    }
    printf("  SHORTFALL: the target is missed, the figure is within its bound\n");
}

/*
 * A protocol's results, shared by the ctest entries of one executable: with
 * --cache FILE, an entry reads the result the fixture entry (--fill) wrote
 * there; without the option, or when the file does not hold a result of this
 * size, it runs the protocol itself.  The file is a plain copy of the result
 * struct, read back by the same executable.
 */
static const char *protocol_cache_path_;
static bool protocol_cache_fill_;

#define PROTOCOL_CACHE_MAGIC 0x46ae9c01u

__attribute__((unused)) static int cached_run_(void *buf, size_t size, int (*run)(void *buf))
{
    if (protocol_cache_path_ != NULL && !protocol_cache_fill_) {
        FILE *f = fopen(protocol_cache_path_, "rb");
        if (f != NULL) {
            unsigned magic = 0u;
            size_t stored = 0u;
            const bool ok = fread(&magic, sizeof magic, 1u, f) == 1u &&
                            fread(&stored, sizeof stored, 1u, f) == 1u &&
                            magic == PROTOCOL_CACHE_MAGIC && stored == size &&
                            fread(buf, size, 1u, f) == 1u;
            (void)fclose(f);
            if (ok) {
                printf("  (results read from %s)\n", protocol_cache_path_);
                return 0;
            }
        }
    }
    const int rc = run(buf);
    if (rc != 0 || protocol_cache_path_ == NULL || !protocol_cache_fill_) {
        return rc;
    }
    FILE *f = fopen(protocol_cache_path_, "wb");
    if (f == NULL) {
        fprintf(stderr, "cannot write %s\n", protocol_cache_path_);
        return -1;
    }
    const unsigned magic = PROTOCOL_CACHE_MAGIC;
    const bool ok = fwrite(&magic, sizeof magic, 1u, f) == 1u &&
                    fwrite(&size, sizeof size, 1u, f) == 1u && fwrite(buf, size, 1u, f) == 1u;
    return (fclose(f) == 0 && ok) ? 0 : -1;
}

/* The group teardown of a setup that calloc'ed its results into *state. */
__attribute__((unused)) static int free_state_(void **state)
{
    free(*state);
    *state = NULL;
    return 0;
}

/*
 * Run the group, or only the test named on the command line (ctest gives
 * each target its own entry that way).  Options: --shortfall (see above),
 * --cache FILE, and --fill (run the group's setup, which fills the cache,
 * and no test).  A name that is not in the group is an error, so a typo
 * cannot turn into a test that runs nothing and passes.
 */
static int run_protocol_tests_(const char *group, const struct CMUnitTest *tests, size_t n,
                               int argc, char **argv, CMFixtureFunction setup,
                               CMFixtureFunction teardown)
{
    const char *name = NULL;
    for (int i = 1; i < argc; ++i) {
        if (strcmp(argv[i], "--shortfall") == 0) {
            expect_shortfall_mode_ = true;
        } else if (strcmp(argv[i], "--fill") == 0) {
            protocol_cache_fill_ = true;
        } else if (strcmp(argv[i], "--cache") == 0 && i + 1 < argc) {
            protocol_cache_path_ = argv[++i];
        } else if (name == NULL && argv[i][0] != '-') {
            name = argv[i];
        } else {
            fprintf(stderr, "usage: %s [--shortfall] [--cache FILE [--fill]] [test name]\n",
                    argv[0]);
            return 2;
        }
    }
    if (protocol_cache_fill_) {
        if (protocol_cache_path_ == NULL || setup == NULL) {
            fprintf(stderr, "%s: --fill needs --cache FILE and a group setup\n", argv[0]);
            return 2;
        }
        void *state = NULL;
        const int rc = setup(&state);
        if (rc == 0 && teardown != NULL) {
            (void)teardown(&state);
        }
        return rc == 0 ? 0 : 1;
    }
    if (name != NULL) {
        bool found = false;
        for (size_t i = 0; i < n; ++i) {
            found = found || strcmp(tests[i].name, name) == 0;
        }
        if (!found) {
            fprintf(stderr, "%s: no test named '%s' in %s\n", argv[0], name, group);
            return 2;
        }
        cmocka_set_test_filter(name);
    }
    return _cmocka_run_group_tests(group, tests, n, setup, teardown);
}

#define RUN_PROTOCOL_TESTS(tests, argc, argv, setup, teardown)                                \
    run_protocol_tests_(#tests, tests, sizeof(tests) / sizeof((tests)[0]), argc, argv, setup, \
                        teardown)

#endif /* SIM_TEST_UTIL_H */
