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
#include <string.h>

/* cmocka.h (fail_msg) must be included before this header. */

/* |value| <= limit */
#define EXPECT_ABS_LE(what, value, limit)                                                         \
    expect_true_(fabs(value) <= (limit), "%s = %.6g, |.| must be <= %.6g", what, (double)(value), \
                 (double)(limit))

/* value <= limit */
#define EXPECT_LE(what, value, limit)                                                     \
    expect_true_((value) <= (limit), "%s = %.6g, must be <= %.6g", what, (double)(value), \
                 (double)(limit))

/* value >= limit */
#define EXPECT_GE(what, value, limit)                                                     \
    expect_true_((value) >= (limit), "%s = %.6g, must be >= %.6g", what, (double)(value), \
                 (double)(limit))

/* |value - ref| <= rel |ref| */
#define EXPECT_REL(what, value, ref, rel)                                            \
    expect_true_(fabs((value) - (ref)) <= (rel)*fabs(ref),                           \
                 "%s = %.6g, must be within %.3g %% of %.6g", what, (double)(value), \
                 100.0 * (double)(rel), (double)(ref))

/* Prints every check; records a failure without stopping, so that one run
 * reports all its misses.  Call expect_done() at the end of the test. */
static bool expect_failed_;

__attribute__((format(printf, 2, 3))) static void expect_true_(bool ok, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    fputs(ok ? "  ok    " : "  MISS  ", stdout);
    vprintf(fmt, ap);
    fputc('\n', stdout);
    va_end(ap);
    if (!ok) {
        expect_failed_ = true;
    }
}

static void expect_done(void)
{
    const bool failed = expect_failed_;
    expect_failed_ = false;
    (void)fflush(stdout); /* cmocka reports on stderr: keep the order */
    if (failed) {
        fail_msg("at least one figure missed its target (MISS lines above)");
    }
}

/*
 * Run the group, or only the test named by argv[1] (ctest gives each target
 * its own entry that way).  A name that is not in the group is an error, so
 * a typo cannot turn into a test that runs nothing and passes.
 */
static int run_protocol_tests_(const char *group, const struct CMUnitTest *tests, size_t n,
                               int argc, char **argv, CMFixtureFunction setup,
                               CMFixtureFunction teardown)
{
    if (argc > 2) {
        fprintf(stderr, "usage: %s [test name]\n", argv[0]);
        return 2;
    }
    if (argc == 2) {
        bool found = false;
        for (size_t i = 0; i < n; ++i) {
            found = found || strcmp(tests[i].name, argv[1]) == 0;
        }
        if (!found) {
            fprintf(stderr, "%s: no test named '%s' in %s\n", argv[0], argv[1], group);
            return 2;
        }
        cmocka_set_test_filter(argv[1]);
    }
    return _cmocka_run_group_tests(group, tests, n, setup, teardown);
}

#define RUN_PROTOCOL_TESTS(tests, argc, argv, setup, teardown)                                  \
    run_protocol_tests_(#tests, tests, sizeof(tests) / sizeof((tests)[0]), argc, argv, setup, \
                        teardown)

#endif /* SIM_TEST_UTIL_H */
