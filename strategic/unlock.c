/* The unlocking candidates (unlock.h; the why is in docs/strategic.md). */
#include "unlock.h"

#include <math.h>
#include <string.h>

#include "firas_unlock_attempt_t.h"

/* Gain weighting: the axis the holding object pushes along is weakened,
 * the others strengthened. */
#define GAIN_LOW 0.1
#define GAIN_HIGH 2.0
/* An axis the tool cannot move along (a planar arm's normal) is no use. */
#define AXIS_MOVABLE 0.3

static double dot3(const double a[3], const double b[3])
{
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

static double norm3(const double a[3]) { return sqrt(dot3(a, a)); }

static void unit3(double a[3])
{
  double n = norm3(a);
  if (n > 0)
    for (int k = 0; k < 3; k++)
      a[k] /= n;
}

static void cross3(const double a[3], const double b[3], double c[3])
{
  c[0] = a[1] * b[2] - a[2] * b[1];
  c[1] = a[2] * b[0] - a[0] * b[2];
  c[2] = a[0] * b[1] - a[1] * b[0];
}

static int gain_plans(const strat_lock_t *lk, const double kp[3],
                      strat_plan_t *out, int max)
{
  if (max > 2)
    max = 2;
  int order[3] = {0, 1, 2}, n = 0;
  /* axes by how much the push is along them, strongest first */
  for (int i = 0; i < 3; i++)
    for (int j = i + 1; j < 3; j++)
      if (fabs(lk->normal[order[j]]) > fabs(lk->normal[order[i]])) {
        int t = order[i];
        order[i] = order[j];
        order[j] = t;
      }
  for (int r = 0; r < 3 && n < max; r++) {
    int ax = order[r];
    if (lk->planar && fabs(lk->plane_normal[ax]) > 1 - AXIS_MOVABLE)
      continue;
    if (fabs(lk->normal[ax]) < 0.2)
      continue; /* the object does not push along it */
    strat_plan_t *p = &out[n++];
    memset(p, 0, sizeof *p);
    p->kind = FIRAS_UNLOCK_ATTEMPT_T_KIND_GAIN_WEIGHTING;
    for (int k = 0; k < 3; k++)
      p->kp[k] = kp[k] * (k == ax ? GAIN_LOW : GAIN_HIGH);
    p->object = lk->object;
  }
  return n;
}

/* A point is fit to aim at when it is outside every object by clearance and
 * within the arm's reach. */
static int point_ok(const strat_world_t *w, const strat_lock_t *lk,
                    const double x[3])
{
  double r[3];
  for (int k = 0; k < 3; k++)
    r[k] = x[k] - lk->base[k];
  if (norm3(r) > lk->reach)
    return 0;
  for (int i = 0; i < w->num_objects; i++)
    if (firas_object_distance(&w->with_voids[i], x, NULL) <
        lk->tool_radius + 0.5 * lk->clearance)
      return 0;
  return 1;
}

/* Support of the box [lo, hi] in unit direction u from its centre, m. */
static double support(const strat_lock_t *lk, const double u[3])
{
  double s = 0;
  for (int k = 0; k < 3; k++)
    s += 0.5 * (lk->hi[k] - lk->lo[k]) * fabs(u[k]);
  return s;
}

/* Intermediate points round the side d of the lock's box: back out in
 * front of it if the tool is beside it, the front corner on that side, the
 * far corner (or abreast of the goal if nearer). */
static int side_plan(const strat_world_t *w, const strat_lock_t *lk,
                     const double e[3], const double d[3], strat_plan_t *p)
{
  double C[3], t[3], g[3];
  for (int k = 0; k < 3; k++) {
    C[k] = 0.5 * (lk->lo[k] + lk->hi[k]);
    t[k] = lk->tool[k] - C[k];
    g[k] = lk->goal[k] - C[k];
  }
  double he = support(lk, e), hd = support(lk, d), c = lk->clearance;
  double td = dot3(t, d), te = dot3(t, e), ge = dot3(g, e);
  double front = -(he + c), side = hd + c, far = fmin(he + c, ge);
  memset(p, 0, sizeof *p);
  p->kind = FIRAS_UNLOCK_ATTEMPT_T_KIND_INTERMEDIATE_POINT;
  p->object = lk->object;
  double pts[3][2] = {{td, front}, {side, front}, {side, far}};
  int first = te < front + 0.5 * c ? 1 : 0; /* already in front */
  for (int s = first; s < 3; s++) {
    double *x = p->points[p->num_points];
    for (int k = 0; k < 3; k++)
      x[k] = C[k] + pts[s][0] * d[k] + pts[s][1] * e[k];
    if (!point_ok(w, lk, x))
      return 0;
    p->num_points++;
  }
  return 1;
}

static double plan_length(const strat_lock_t *lk, const strat_plan_t *p)
{
  double len = 0;
  const double *from = lk->tool;
  for (int s = 0; s <= p->num_points; s++) {
    const double *to = s < p->num_points ? p->points[s] : lk->goal;
    double v[3] = {to[0] - from[0], to[1] - from[1], to[2] - from[2]};
    len += norm3(v);
    from = to;
  }
  return len;
}

static int point_plans(const strat_world_t *w, const strat_lock_t *lk,
                       const double kp[3], strat_plan_t *out, int max)
{
  if (lk->object < 0 || max <= 0)
    return 0;
  double e[3] = {lk->goal[0] - lk->tool[0], lk->goal[1] - lk->tool[1],
                 lk->goal[2] - lk->tool[2]};
  if (!(norm3(e) > 1e-9))
    return 0;
  unit3(e);
  double sides[4][3], u[3], v[3];
  int ns = 0;
  if (lk->planar) {
    cross3(lk->plane_normal, e, u);
    unit3(u);
    for (int k = 0; k < 3; k++) {
      sides[0][k] = u[k];
      sides[1][k] = -u[k];
    }
    ns = 2;
  } else {
    /* above first (world z), then beside */
    double z[3] = {0, 0, 1};
    double ez = dot3(e, z);
    for (int k = 0; k < 3; k++)
      u[k] = z[k] - ez * e[k];
    if (norm3(u) < 1e-3)
      u[0] = 1, u[1] = u[2] = 0;
    unit3(u);
    cross3(e, u, v);
    for (int k = 0; k < 3; k++) {
      sides[0][k] = u[k];
      sides[1][k] = v[k];
      sides[2][k] = -v[k];
      sides[3][k] = -u[k];
    }
    ns = 4;
  }
  strat_plan_t cand[4];
  int nc = 0;
  for (int s = 0; s < ns; s++)
    if (side_plan(w, lk, e, sides[s], &cand[nc])) {
      memcpy(cand[nc].kp, kp, sizeof cand[nc].kp);
      nc++;
    }
  /* shortest detour first */
  for (int a = 0; a < nc; a++)
    for (int b = a + 1; b < nc; b++)
      if (plan_length(lk, &cand[b]) < plan_length(lk, &cand[a])) {
        strat_plan_t t = cand[a];
        cand[a] = cand[b];
        cand[b] = t;
      }
  int n = nc < max ? nc : max;
  memcpy(out, cand, n * sizeof *out);
  return n;
}

int strat_unlock_plans(const strat_world_t *w, const strat_lock_t *lock,
                       const double kp[3], int gain_plans_max,
                       strat_plan_t *out, int max)
{
  if (!w || !lock || !kp || !out || max <= 0)
    return 0;
  int n = gain_plans(lock, kp, out, gain_plans_max < max ? gain_plans_max : max);
  return n + point_plans(w, lock, kp, out + n, max - n);
}

/* Gap between two boxes (0 when they overlap), m. */
static double box_gap(const double alo[3], const double ahi[3],
                      const double blo[3], const double bhi[3])
{
  double g2 = 0;
  for (int k = 0; k < 3; k++) {
    double g = fmax(0, fmax(blo[k] - ahi[k], alo[k] - bhi[k]));
    g2 += g * g;
  }
  return sqrt(g2);
}

void strat_cluster_box(const strat_world_t *w, int i, double gap,
                       double lo[3], double hi[3])
{
  int in[FIRAS_MAX_OBJECTS] = {0};
  in[i] = 1;
  memcpy(lo, w->lo[i], 3 * sizeof *lo);
  memcpy(hi, w->hi[i], 3 * sizeof *hi);
  for (int grown = 1; grown;) {
    grown = 0;
    for (int j = 0; j < w->num_objects; j++) {
      if (in[j] || box_gap(lo, hi, w->lo[j], w->hi[j]) > gap)
        continue;
      in[j] = grown = 1;
      for (int k = 0; k < 3; k++) {
        lo[k] = fmin(lo[k], w->lo[j][k]);
        hi[k] = fmax(hi[k], w->hi[j][k]);
      }
    }
  }
}
