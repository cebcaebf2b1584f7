/*
 * firas-world-latency: how far execution's field lags behind the moving
 * world in a run's log (world_latency.h): one line of figures; with
 * --max-age N, exit 1 when the largest age is over N ticks.
 * Exit: 0 ok, 1 over the bound or no sample, 2 usage or unreadable log.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "firas/world_latency.h"

int main(int argc, char **argv)
{
  double dt = 0.001, ahead = 0.05, max_age = -1;
  const char *path = NULL;
  for (int i = 1; i < argc; i++) {
    if (!strcmp(argv[i], "--dt") && i + 1 < argc)
      dt = atof(argv[++i]);
    else if (!strcmp(argv[i], "--ahead") && i + 1 < argc)
      ahead = atof(argv[++i]);
    else if (!strcmp(argv[i], "--max-age") && i + 1 < argc)
      max_age = atof(argv[++i]);
    else if (argv[i][0] != '-' && !path)
      path = argv[i];
    else {
      fprintf(stderr, "usage: firas-world-latency RUN.lcmlog [--dt S] [--ahead S] "
                      "[--max-age TICKS]\n");
      return 2;
    }
  }
  firas_log_t *log = NULL;
  firas_world_latency_t w;
  if (!path || firas_log_load(path, NULL, &log) != FIRAS_OK ||
      firas_world_latency(log, dt, ahead, &w) != FIRAS_OK) {
    fprintf(stderr, "firas-world-latency: %s: cannot read the log\n", path ? path : "(none)");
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
