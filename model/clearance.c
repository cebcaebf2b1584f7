/*
 * Capsule-object clearance (world.h: firas_capsules_clearance): the one
 * implementation behind the plant's ground truth (min_distance) and the
 * scenario loader's start-pose check.
 *
 * The clearance of a capsule from an object is the smallest, over the
 * capsule's axis, of the object's signed true distance minus the radius
 * (the capsule's surface distance is its axis distance minus its radius).
 * A true distance is 1-Lipschitz, so on an axis interval [a, b] with end
 * values da, db the minimum is at least (da + db - (b - a)) / 2. Branch and
 * bound on that: each (capsule, object) pair gets a lower bound from its
 * midpoint (d_mid - L / 2) and the pairs are visited from the most
 * promising one; a pair's axis is sampled coarsely (COARSE_M apart) and
 * every interval whose bound is below the best so far is halved until it
 * is at most `spacing` long. The result is never more than half the spacing
 * above the true minimum over all axes (the guarantee of sampling every
 * `spacing`, at a fraction of the evaluations); a golden-section search
 * around the best point then refines it (exact where the distance is
 * unimodal there, as it is near a convex primitive).
 */
#include <math.h>
#include <string.h>

#include "firas/world.h"

#define COARSE_M 0.04
#define STACK 128
#define GOLDEN_STEPS 16

typedef struct {
  double a[3], u[3], len, r;
} axis_t;

typedef struct {
  double lo, hi, dlo, dhi;
} interval_t;

typedef struct {
  double bound;
  int cap, obj;
} pair_t;

/* The search's state: the inputs and the best point so far. */
typedef struct {
  const firas_object_t *objs;
  axis_t ax[FIRAS_MAX_CLEARANCE_CAPSULES];
  double spacing;
  double best, best_t;
  int best_cap, best_obj;
  int64_t evals;
} search_t;

/* Clearance of capsule `cap`'s sphere at axis parameter t (m from a). */
static double surf_dist(search_t *s, int cap, int obj, double t)
{
  const axis_t *x = &s->ax[cap];
  double p[3] = {x->a[0] + t * x->u[0], x->a[1] + t * x->u[1],
                 x->a[2] + t * x->u[2]};
  s->evals++;
  return firas_object_distance(&s->objs[obj], p, NULL) - x->r;
}

static void set_axis(axis_t *x, const firas_capsule_t *c)
{
  const double *b = c->b;
  memcpy(x->a, c->a, sizeof x->a);
  x->len = sqrt((b[0] - x->a[0]) * (b[0] - x->a[0]) +
                (b[1] - x->a[1]) * (b[1] - x->a[1]) +
                (b[2] - x->a[2]) * (b[2] - x->a[2]));
  for (int k = 0; k < 3; k++)
    x->u[k] = x->len > 0 ? (b[k] - x->a[k]) / x->len : 0.0;
  x->r = c->radius;
}

/* Every pair with its lower bound, sorted by it (insertion sort: stable). */
static int sorted_pairs(search_t *s, int num_caps, int num_objs,
                        pair_t *pairs)
{
  int np = 0;
  for (int i = 0; i < num_caps; i++) {
    const axis_t *x = &s->ax[i];
    for (int j = 0; j < num_objs; j++) {
      double dm = surf_dist(s, i, j, 0.5 * x->len);
      pair_t pr = {isfinite(dm) ? dm - 0.5 * x->len : -INFINITY, i, j};
      int k = np++;
      while (k > 0 && pairs[k - 1].bound > pr.bound) {
        pairs[k] = pairs[k - 1];
        k--;
      }
      pairs[k] = pr;
    }
  }
  return np;
}

static void consider(search_t *s, int cap, int obj, double t, double d)
{
  if (!(d >= s->best)) { /* NaN counts as the worst */
    s->best = d, s->best_t = t;
    s->best_cap = cap, s->best_obj = obj;
  }
}

/* Branch and bound on one pair's axis. */
static void search_pair(search_t *s, int i, int j)
{
  const axis_t *x = &s->ax[i];
  interval_t stack[STACK];
  /* the number of coarse samples, capped before the conversion (an axis
   * of 1e22 m would overflow an int: the scenario fuzzer found one) */
  const double segments = ceil(x->len / COARSE_M);
  const int n = segments > STACK / 2 ? STACK / 2 : segments > 0 ? (int)segments : 0;
  int top = 0;
  double tprev = 0, dprev = surf_dist(s, i, j, 0);
  for (int k = 0; k <= n; k++) {
    double tk = n > 0 ? x->len * k / n : 0.0;
    double dk = k == 0 ? dprev : surf_dist(s, i, j, tk);
    consider(s, i, j, tk, dk);
    if (k > 0)
      stack[top++] = (interval_t){tprev, tk, dprev, dk};
    tprev = tk, dprev = dk;
  }
  while (top > 0) {
    interval_t v = stack[--top];
    double w = v.hi - v.lo;
    if (w <= s->spacing || 0.5 * (v.dlo + v.dhi - w) >= s->best)
      continue;
    double tm = 0.5 * (v.lo + v.hi);
    double dm = surf_dist(s, i, j, tm);
    consider(s, i, j, tm, dm);
    /* cannot happen: the depth is at most log2(COARSE_M / spacing) + n */
    if (top + 2 > STACK)
      continue;
    stack[top++] = (interval_t){v.lo, tm, v.dlo, dm};
    stack[top++] = (interval_t){tm, v.hi, dm, v.dhi};
  }
}

/* Golden-section search within one spacing of the best point; returns the
 * axis parameter of the refined point. */
static double refine(search_t *s)
{
  const double g = 0.5 * (sqrt(5.0) - 1.0), h = s->spacing;
  const axis_t *x = &s->ax[s->best_cap];
  int i = s->best_cap, j = s->best_obj;
  double lo = fmax(0.0, s->best_t - h), hi = fmin(x->len, s->best_t + h);
  double x1 = hi - g * (hi - lo), x2 = lo + g * (hi - lo);
  double f1 = surf_dist(s, i, j, x1);
  double f2 = surf_dist(s, i, j, x2);
  for (int it = 0; it < GOLDEN_STEPS; it++) {
    if (f1 < f2) {
      hi = x2, x2 = x1, f2 = f1;
      x1 = hi - g * (hi - lo);
      f1 = surf_dist(s, i, j, x1);
    } else {
      lo = x1, x1 = x2, f1 = f2;
      x2 = lo + g * (hi - lo);
      f2 = surf_dist(s, i, j, x2);
    }
  }
  double t = s->best_t, f = fmin(f1, f2);
  if (f < s->best)
    t = f1 < f2 ? x1 : x2;
  s->best = fmin(s->best, f);
  return t;
}

firas_status_t firas_capsules_clearance(const firas_capsule_t *caps,
                                        int num_caps,
                                        const firas_object_t *objs,
                                        int num_objs, double spacing_m,
                                        firas_clearance_t *out)
{
  if (!out)
    return FIRAS_ERR_INVALID_ARG;
  *out = (firas_clearance_t){INFINITY, -1, -1, {0, 0, 0}, 0};
  if (num_caps < 0 || num_objs < 0 || (num_caps > 0 && !caps) ||
      (num_objs > 0 && !objs) || !(spacing_m > 0))
    return FIRAS_ERR_INVALID_ARG;
  if (num_caps > FIRAS_MAX_CLEARANCE_CAPSULES || num_objs > FIRAS_MAX_OBJECTS)
    return FIRAS_ERR_SIZE;
  search_t s = {.objs = objs, .spacing = spacing_m, .best = INFINITY,
                .best_t = 0, .best_cap = -1, .best_obj = -1, .evals = 0};
  pair_t pairs[FIRAS_MAX_CLEARANCE_CAPSULES * FIRAS_MAX_OBJECTS];
  for (int i = 0; i < num_caps; i++)
    set_axis(&s.ax[i], &caps[i]);
  int np = sorted_pairs(&s, num_caps, num_objs, pairs);
  for (int q = 0; q < np; q++) {
    if (pairs[q].bound >= s.best)
      break; /* sorted: no other pair can do better */
    search_pair(&s, pairs[q].cap, pairs[q].obj);
  }
  double t = s.best_t;
  if (s.best_cap >= 0 && s.ax[s.best_cap].len > 0 && isfinite(s.best))
    t = refine(&s);
  out->distance = s.best;
  out->capsule = s.best_cap;
  out->object = s.best_obj;
  out->evals = s.evals;
  if (s.best_cap >= 0)
    for (int k = 0; k < 3; k++)
      out->point[k] = s.ax[s.best_cap].a[k] + t * s.ax[s.best_cap].u[k];
  return FIRAS_OK;
}
