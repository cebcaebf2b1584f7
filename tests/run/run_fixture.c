#include "run_fixture.h"

#include <check.h>

void run_fixture_open(const run_fixture_t *f, const char *scenario_path,
                      const char *log_path)
{
  char err[FIRAS_ERR_LEN];
  ck_assert_msg(firas_scenario_load(scenario_path, f->sc, err, sizeof err) == FIRAS_OK,
                "%s", err);
  ck_assert_int_eq(firas_log_load(log_path, "", f->lg), FIRAS_OK);
  ck_assert_int_eq(firas_model_create(f->sc, f->model), FIRAS_OK);
  ck_assert_int_eq(firas_data_create(*f->model, f->data), FIRAS_OK);
  if (f->m)
    ck_assert_int_eq(firas_run_metrics(f->sc, *f->model, *f->data, *f->lg, f->m), FIRAS_OK);
}

void run_fixture_close(const run_fixture_t *f)
{
  firas_data_destroy(*f->data);
  firas_model_destroy(*f->model);
  firas_log_destroy(*f->lg);
}
