/* What the tests judging a run from its log all load: the scenario, the
 * log, the model and a workspace, and (if m is not NULL) the run's figures.
 * Check assertions: use in a checked fixture. */
#ifndef FIRAS_TESTS_RUN_FIXTURE_H
#define FIRAS_TESTS_RUN_FIXTURE_H

#include "firas/log.h"
#include "firas/metrics.h"

typedef struct {
  firas_scenario_t *sc;
  firas_log_t **lg;
  firas_model_t **model;
  firas_data_t **data;
  firas_run_metrics_t *m; /* may be NULL */
} run_fixture_t;

void run_fixture_open(const run_fixture_t *f, const char *scenario_path,
                      const char *log_path);
void run_fixture_close(const run_fixture_t *f);

/* The file-scope state of a test that judges one run, and its checked
 * fixture: sc, lg, model, data and m (the run's figures, computed only
 * when with_metrics is 1), loaded by setup() from scenario_path and
 * log_path (the test's own statics, declared before) and freed by
 * teardown(). */
#define RUN_FIXTURE_DEFINE(with_metrics)                                          \
  static firas_scenario_t sc;                                                    \
  static firas_log_t *lg;                                                        \
  static firas_model_t *model;                                                   \
  static firas_data_t *data;                                                     \
  static firas_run_metrics_t m;                                                  \
  static const run_fixture_t fixture = {&sc, &lg, &model, &data,                 \
                                        (with_metrics) ? &m : NULL};             \
  static void setup(void) { run_fixture_open(&fixture, scenario_path, log_path); } \
  static void teardown(void) { run_fixture_close(&fixture); }

#endif
