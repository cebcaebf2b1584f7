/* The field's lag behind the world, from a run's log (world_latency.h). */
#include "firas/world_latency.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static int cmp_double(const void *a, const void *b)
{
  const double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

/* The median of v[0..n) (sorted in place); *p95 (may be NULL) its 95th
 * percentile (nearest rank). */
static double median(double *v, int n, double *p95)
{
  if (p95)
    *p95 = 0;
  if (n == 0)
    return 0;
  qsort(v, (size_t)n, sizeof *v, cmp_double);
  if (p95)
    *p95 = v[(int)ceil(0.95 * n) - 1];
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

/* The last message of ticks[0..n) (nondecreasing) with tick <= k, or -1. */
#define LAST_AT_OR_BEFORE(arr, n, k)                                              \
  ({                                                                              \
    int lo_ = 0, hi_ = (n) - 1, at_ = -1;                                         \
    while (lo_ <= hi_) {                                                          \
      int mid_ = (lo_ + hi_) / 2;                                                 \
      if ((arr)[mid_].tick <= (k)) at_ = mid_, lo_ = mid_ + 1; else hi_ = mid_ - 1; \
    }                                                                             \
    at_;                                                                          \
  })

static int moving(const firas_objects_t *o)
{
  for (int i = 0; i < o->num_objects; i++)
    if (o->present[i] && (o->velocity[i][0] != 0 || o->velocity[i][1] != 0 ||
                          o->velocity[i][2] != 0))
      return 1;
  return 0;
}

/* The WORLD of version v observed at tick w (the last such), or NULL. */
static const firas_world_t *world_of(const firas_log_t *log, int64_t v, int64_t w)
{
  int at = LAST_AT_OR_BEFORE(log->worlds, log->num_worlds, w);
  for (int j = at; j >= 0 && log->worlds[j].tick == w; j--)
    if (log->worlds[j].version == v)
      return &log->worlds[j];
  return NULL;
}

/* The largest |applied - true| over the objects present in both, m. */
static double pose_error(const firas_world_t *W, const firas_objects_t *truth, double ahead)
{
  double worst = 0;
  for (int i = 0; i < truth->num_objects && i < W->num_objects; i++) {
    if (!truth->present[i] || !W->present[i])
      continue;
    double s = 0;
    for (int a = 0; a < 3; a++) {
      const double e = W->displacement[i][a] + ahead * W->velocity[i][a] -
                       truth->displacement[i][a];
      s += e * e;
    }
    worst = fmax(worst, sqrt(s));
  }
  return worst;
}

firas_status_t firas_world_latency(const firas_log_t *log, double dt_s, double ahead_max_s,
                                   firas_world_latency_t *out)
{
  if (!log || !out || !(dt_s > 0))
    return FIRAS_ERR_INVALID_ARG;
  memset(out, 0, sizeof *out);
  const int n = log->num_statuses;
  double *age = malloc(sizeof(double) * (size_t)(n + 1));
  double *err = malloc(sizeof(double) * (size_t)(n + 1));
  if (!age || !err) {
    free(age);
    free(err);
    return FIRAS_ERR_NOMEM;
  }
  int ns = 0, ne = 0;
  for (int k = 0; k < n; k++) {
    const firas_exec_status_t *st = &log->statuses[k];
    const int at = LAST_AT_OR_BEFORE(log->objects, log->num_objects_msgs, st->tick);
    if (at < 0 || !moving(&log->objects[at]))
      continue;
    if (st->world_version <= 0) {
      out->moving_statuses_without_world++;
      continue;
    }
    age[ns++] = (double)(st->tick - st->world_tick);
    const firas_world_t *W = world_of(log, st->world_version, st->world_tick);
    if (!W) {
      out->unmatched++;
      continue;
    }
    double ahead = (double)(st->utime - W->utime) * 1e-6;
    ahead = ahead < 0 ? 0 : (ahead > ahead_max_s ? ahead_max_s : ahead);
    err[ne++] = pose_error(W, &log->objects[at], ahead);
  }
  out->samples = ns;
  for (int i = 0; i < ns; i++)
    out->age_max = fmax(out->age_max, age[i]);
  for (int i = 0; i < ne; i++)
    out->error_max_m = fmax(out->error_max_m, err[i]);
  out->age_median = median(age, ns, &out->age_p95);
  out->error_median_m = median(err, ne, NULL);
  free(age);
  free(err);
  return FIRAS_OK;
}
