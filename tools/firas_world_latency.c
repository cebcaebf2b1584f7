/*
 * firas-world-latency: how far execution's field lags behind the moving
 * world in a run's log (world_latency.h): one line of figures; with
 * --max-age N, exit 1 when the largest age is over N ticks.
 * Exit: 0 ok, 1 over the bound or no sample, 2 usage or unreadable log.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "firas/proc.h"
#include "firas/world_latency.h"

static const char usage[] =
    "usage: firas-world-latency [--dt S] [--ahead S] [--max-age TICKS] RUN.lcmlog\n"
    "How far the execution level's field lags behind the moving world in a\n"
    "run's log: one line (observation age in ticks, field pose error).\n"
    "  --dt S           the plant's tick (default 0.001 s)\n"
    "  --ahead S        execution's extrapolation bound (default 0.05 s; 0: none)\n"
    "  --max-age TICKS  exit 1 when the largest age is over TICKS\n"
    "Exit: 0 ok, 1 over --max-age or no sample, 2 bad input or unreadable log.\n";

int main(int argc, char **argv)
{
  double dt = 0.001, ahead = 0.05, max_age = -1;
  const firas_flag_t flags[] = {
      {.name = "dt", .kind = FIRAS_FLAG_DOUBLE, .out = &dt, .min = 0, .max = HUGE_VAL,
       .min_exclusive = 1, .expected = "a tick in seconds > 0"},
      {.name = "ahead", .kind = FIRAS_FLAG_DOUBLE, .out = &ahead, .min = 0, .max = HUGE_VAL,
       .expected = "seconds >= 0"},
      {.name = "max-age", .kind = FIRAS_FLAG_DOUBLE, .out = &max_age, .min = 0,
       .max = HUGE_VAL, .expected = "ticks >= 0"},
      {0}};
  const firas_proc_spec_t spec = {.program = "firas-world-latency", .usage = usage,
                                  .flags = flags, .min_args = 1, .max_args = 1,
                                  .args_name = "RUN.lcmlog"};
  firas_proc_t p;
  if (firas_proc_parse(&spec, argc, argv, &p) != FIRAS_OK)
    return 2;
  if (p.exit_now)
    return 0;
  const char *path = p.args[0];
  firas_log_t *log = NULL;
  firas_world_latency_t w;
  if (firas_log_load(path, NULL, &log) != FIRAS_OK ||
      firas_world_latency(log, dt, ahead, &w) != FIRAS_OK) {
    fprintf(stderr, "firas-world-latency: %s: cannot read the log\n", path);
    firas_log_destroy(log);
    return 2;
  }
  printf("world latency: %d EXEC_STATUS while objects move (%d without a WORLD, %d of "
         "an unlogged one); observation age median %.1f ticks, p95 %.0f, max %.0f; "
         "field pose error median %.3f mm, max %.3f mm\n",
         w.samples, w.moving_statuses_without_world, w.unmatched, w.age_median, w.age_p95,
         w.age_max,
         w.error_median_m * 1e3, w.error_max_m * 1e3);
  firas_log_destroy(log);
  if (w.samples == 0 || (max_age >= 0 && w.age_max > max_age))
    return 1;
  return 0;
}
