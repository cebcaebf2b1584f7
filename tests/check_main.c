/* The one Check main of every test binary: see check_main.h. */
#include "check_main.h"

#include <stdio.h>
#include <string.h>

__attribute__((weak)) int firas_test_args(int argc, char **argv,
                                          const char **only_case)
{
  if (argc > 2) {
    fprintf(stderr, "usage: %s [TEST_CASE]\n", argv[0]);
    return 2;
  }
  if (argc == 2) {
    for (const firas_tcase_t *c = firas_tcases; c->suite; c++)
      if (!strcmp(c->tcase, argv[1])) {
        *only_case = argv[1];
        return -1;
      }
    fprintf(stderr, "%s: no test case '%s'; the cases:", argv[0], argv[1]);
    for (const firas_tcase_t *c = firas_tcases; c->suite; c++)
      fprintf(stderr, " %s", c->tcase);
    fputc('\n', stderr);
    return 2;
  }
  return -1;
}

static TCase *make_case(const firas_tcase_t *c)
{
  TCase *tc = tcase_create(c->tcase);
  if (c->timeout_s > 0)
    tcase_set_timeout(tc, c->timeout_s);
  if (c->setup || c->teardown)
    tcase_add_checked_fixture(tc, c->setup, c->teardown);
  for (int k = 0; k < FIRAS_MAX_TESTS_PER_CASE && c->tests[k].test; k++) {
    const firas_test_t *t = &c->tests[k];
    if (t->loop_hi > t->loop_lo)
      tcase_add_loop_test(tc, *t->test, t->loop_lo, t->loop_hi);
    else
      tcase_add_test(tc, *t->test);
  }
  return tc;
}

int main(int argc, char **argv)
{
  const char *only_case = NULL;
  int rc = firas_test_args(argc, argv, &only_case);
  if (rc >= 0)
    return rc;
  SRunner *sr = NULL;
  for (const firas_tcase_t *c = firas_tcases; c->suite; c++) {
    int first = 1; /* the first case of its suite creates the suite */
    for (const firas_tcase_t *p = firas_tcases; p < c; p++)
      if (!strcmp(p->suite, c->suite))
        first = 0;
    if (!first)
      continue;
    Suite *s = suite_create(c->suite);
    for (const firas_tcase_t *d = c; d->suite; d++)
      if (!strcmp(d->suite, c->suite))
        suite_add_tcase(s, make_case(d));
    if (!sr)
      sr = srunner_create(s);
    else
      srunner_add_suite(sr, s);
  }
  if (!sr) {
    fprintf(stderr, "%s: no test case defined\n", argv[0]);
    return 2;
  }
  srunner_run(sr, NULL, only_case, CK_ENV);
  int failed = srunner_ntests_failed(sr), ran = srunner_ntests_run(sr);
  srunner_free(sr);
  if (ran == 0) { /* a misspelt CK_RUN_SUITE or case must not pass */
    fprintf(stderr, "%s: no test ran\n", argv[0]);
    return 1;
  }
  return failed ? 1 : 0;
}
