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

#endif
