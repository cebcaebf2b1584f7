/*
 * The one Check main of every test binary (tests/check_main.c). A test
 * file defines its table of test cases and, if it takes arguments, a
 * parser; check_main.c builds the suites, runs them and maps the result to
 * the exit status (0 all passed, 1 a test failed or no test ran, 2 bad
 * arguments).
 *
 * Selecting what runs: CK_RUN_SUITE / CK_RUN_CASE (Check's own), or a
 * first argument naming a test case (the default argument parser).
 */
#ifndef FIRAS_TESTS_CHECK_MAIN_H
#define FIRAS_TESTS_CHECK_MAIN_H

#include <check.h>

#ifdef __cplusplus
extern "C" {
#endif

/* One test: run once (loop_hi == loop_lo == 0) or for i in [loop_lo, loop_hi). */
typedef struct {
  const TTest *const *test; /* the address of START_TEST's pointer */
  int loop_lo, loop_hi;
} firas_test_t;

#define FIRAS_TEST(t) {&t, 0, 0}
#define FIRAS_TEST_LOOP(t, lo, hi) {&t, lo, hi}
#define FIRAS_MAX_TESTS_PER_CASE 24

/* One Check test case, in the suite named `suite` (several cases may share
 * one suite; suites run in the order they first appear). */
typedef struct {
  const char *suite;
  const char *tcase;
  int timeout_s;            /* 0: Check's default (4 s) */
  void (*setup)(void);      /* checked fixture, or NULL */
  void (*teardown)(void);
  firas_test_t tests[FIRAS_MAX_TESTS_PER_CASE]; /* ends at the first {NULL} */
} firas_tcase_t;

/* Every test file defines its cases, the table ended by an entry whose
 * suite is NULL. */
extern const firas_tcase_t firas_tcases[];

/*
 * The test file's argument parser. Returns -1 to run the tests, else the
 * exit status (2: usage). *only_case may be set to one test case's name.
 * A weak default accepts no argument, or one naming a test case.
 */
int firas_test_args(int argc, char **argv, const char **only_case);

#ifdef __cplusplus
}
#endif
#endif
