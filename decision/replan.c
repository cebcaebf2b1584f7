/* The decision level's global replanning (replan.h): firas_planner's path
 * as ACTION via-points. */
#include "replan.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "firas/model.h"
#include "firas/planner.h"

#define SAMPLES_PER_SEGMENT 16 /* tool path length of a joint segment */
#define GOAL_TOLERANCE_M 0.002
#define ESCAPE_SAMPLES 64 /* per radius */
#define ESCAPE_CHECKS 16  /* states checked along the escape segment */

struct replan {
  int n;
  double lower[FIRAS_MAX_JOINTS], upper[FIRAS_MAX_JOINTS];
  firas_planner_t *planner;
  firas_model_t *model;
  firas_data_t *data;
  uint32_t calls;
};

replan_options_t replan_options_default(void)
{
  return (replan_options_t){.time_limit_s = 2.0, .margin_m = 0.05, .min_margin_m = 0.01,
                            .via_spacing_m = 0.08, .seed = 1};
}

const char *replan_outcome_name(replan_outcome_t outcome)
{
  switch (outcome) {
  case REPLAN_FOUND: return "found";
  case REPLAN_NO_PATH: return "no_path";
  case REPLAN_START_INVALID: return "start_invalid";
  }
  return "unknown";
}

firas_status_t replan_create(const firas_scenario_t *sc, replan_t **out)
{
  if (!out)
    return FIRAS_ERR_INVALID_ARG;
  *out = NULL;
  if (!sc)
    return FIRAS_ERR_INVALID_ARG;
  replan_t *r = calloc(1, sizeof *r);
  if (!r)
    return FIRAS_ERR_NOMEM;
  r->n = sc->num_joints;
  for (int j = 0; j < r->n && j < FIRAS_MAX_JOINTS; j++)
    r->lower[j] = sc->joints[j].lower, r->upper[j] = sc->joints[j].upper;
  firas_status_t st = firas_planner_create(sc, &r->planner);
  if (st == FIRAS_OK)
    st = firas_model_create(sc, &r->model);
  if (st == FIRAS_OK)
    st = firas_data_create(r->model, &r->data);
  if (st != FIRAS_OK) {
    replan_destroy(r);
    return st;
  }
  *out = r;
  return FIRAS_OK;
}

void replan_destroy(replan_t *r)
{
  if (!r)
    return;
  firas_planner_destroy(r->planner);
  firas_data_destroy(r->data);
  firas_model_destroy(r->model);
  free(r);
}

static void tool_at(replan_t *r, const double *q, double x[3])
{
  firas_fk(r->model, r->data, q);
  firas_tool(r->model, r->data, x, NULL);
}

static double dist3(const double a[3], const double b[3])
{
  return sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
              (a[2] - b[2]) * (a[2] - b[2]));
}

/* q = a + t (b - a) */
static void lerp(int n, const double *a, const double *b, double t, double *q)
{
  for (int j = 0; j < n; j++)
    q[j] = a[j] + t * (b[j] - a[j]);
}

/* The tool path's length along joint segment a -> b, m. */
static double segment_length(replan_t *r, const double *a, const double *b)
{
  double q[FIRAS_MAX_JOINTS], x0[3], x1[3], len = 0;
  tool_at(r, a, x0);
  for (int s = 1; s <= SAMPLES_PER_SEGMENT; s++) {
    lerp(r->n, a, b, (double)s / SAMPLES_PER_SEGMENT, q);
    tool_at(r, q, x1);
    len += dist3(x0, x1);
    memcpy(x0, x1, sizeof x0);
  }
  return len;
}

/* The plan's waypoints after the start as via-points, each segment cut in
 * pieces at most `spacing` long (the spacing grows until they fit). */
static void to_via(replan_t *r, const firas_plan_result_t *p, double spacing,
                   replan_result_t *out)
{
  double len[FIRAS_PLANNER_MAX_WAYPOINTS];
  for (int k = 1; k < p->num_waypoints; k++)
    len[k] = segment_length(r, p->q[k - 1], p->q[k]);
  int pieces[FIRAS_PLANNER_MAX_WAYPOINTS], total;
  for (;; spacing *= 1.25) {
    total = 0;
    for (int k = 1; k < p->num_waypoints; k++)
      total += pieces[k] = len[k] > spacing ? (int)ceil(len[k] / spacing) : 1;
    if (total <= FIRAS_MAX_VIA || spacing > 1e3)
      break;
  }
  out->num_via = 0;
  for (int k = 1; k < p->num_waypoints; k++)
    for (int i = 1; i <= pieces[k] && out->num_via < FIRAS_MAX_VIA; i++) {
      double *q = out->posture[out->num_via];
      lerp(r->n, p->q[k - 1], p->q[k], (double)i / pieces[k], q);
      tool_at(r, q, out->via[out->num_via++]);
    }
}

/* xorshift32: the escape's samples, reproducible from the call's seed. */
static double uniform(uint32_t *x)
{
  *x ^= *x << 13, *x ^= *x >> 17, *x ^= *x << 5;
  return (*x >> 8) * (1.0 / 16777216.0);
}

/* Whether q is valid with margin m (and joint margin jm). */
static int valid_with(replan_t *r, const double *q, double m, double jm, double *c)
{
  firas_planner_options_t o = firas_planner_options_default();
  o.margin_m = m, o.joint_margin = jm;
  int valid = 0;
  return firas_planner_state_valid(r->planner, q, &o, &valid, c) == FIRAS_OK && valid;
}

/* A start within the margin: a configuration near q that is valid with
 * the whole margin (+ sweep), whose straight segment from q keeps half of
 * q's clearance c; random samples at growing joint-space radii, the first
 * radius that has one, its clearest. 1 and *esc if found. */
static int escape(replan_t *r, const double *q, double c, const firas_planner_options_t *po,
                  double need, double *esc)
{
  static const double radii[] = {0.05, 0.1, 0.2, 0.4};
  uint32_t x = po->seed * 2654435761u | 1u;
  double best = -INFINITY, cand[FIRAS_MAX_JOINTS], seg[FIRAS_MAX_JOINTS], cc;
  for (size_t k = 0; k < sizeof radii / sizeof radii[0] && best < need; k++)
    for (int i = 0; i < ESCAPE_SAMPLES; i++) {
      for (int j = 0; j < r->n; j++)
        cand[j] = q[j] + radii[k] * (2 * uniform(&x) - 1);
      if (!valid_with(r, cand, need, po->joint_margin, &cc) || cc <= best)
        continue;
      int ok = 1;
      for (int s = 1; s < ESCAPE_CHECKS && ok; s++) {
        lerp(r->n, q, cand, (double)s / ESCAPE_CHECKS, seg);
        ok = valid_with(r, seg, 0.5 * c, 0, NULL);
      }
      if (ok)
        best = cc, memcpy(esc, cand, (size_t)r->n * sizeof *esc);
    }
  return best >= need;
}

/* The start's clearance and room to the limits; 0 if it cannot be planned
 * from at all (touching, outside the limits). */
static int start_room(replan_t *r, const double *q, replan_result_t *out, double *room)
{
  double c = -INFINITY;
  if (!valid_with(r, q, 0, 0, &c))
    return 0;
  *room = INFINITY;
  for (int j = 0; j < r->n; j++)
    *room = fmin(*room, fmin(q[j] - r->lower[j], r->upper[j] - q[j]));
  out->start_clearance_m = c;
  return c > 0 && *room > 0;
}

/* The start the plan leaves from (q, or an escape from it: *escaped) and
 * the options (loosened only when no escape is found); 0 if the start
 * cannot be planned from. */
static int plan_start(replan_t *r, const double *q, firas_planner_options_t *po,
                      replan_result_t *out, double *start, int *escaped)
{
  double room;
  *escaped = 0;
  memcpy(start, q, (size_t)r->n * sizeof *start);
  if (!start_room(r, q, out, &room))
    return 0;
  const double c = out->start_clearance_m;
  const double lever = fmax(firas_planner_lever(r->planner), 1e-9);
  const double need = po->margin_m + 0.5 * po->step * lever; /* margin + sweep */
  if (room < po->joint_margin || !(c >= need)) {
    if (room >= po->joint_margin && escape(r, q, c, po, need, start)) {
      *escaped = 1;
      return 1;
    }
    po->joint_margin = fmin(po->joint_margin, 0.5 * room);
    if (isfinite(c) && c < need) {
      po->margin_m = fmin(po->margin_m, 0.5 * c);
      po->step = fmin(po->step, 0.5 * c / lever); /* sweep <= c / 4 */
    }
  }
  return 1;
}

/* The plan's path from the escape: q_start put in front. */
static void prepend(firas_plan_result_t *p, const double *q, int n)
{
  if (p->num_waypoints >= FIRAS_PLANNER_MAX_WAYPOINTS)
    p->num_waypoints = FIRAS_PLANNER_MAX_WAYPOINTS - 1;
  memmove(p->q[1], p->q[0], (size_t)p->num_waypoints * sizeof p->q[0]);
  memcpy(p->q[0], q, (size_t)n * sizeof *q);
  p->num_waypoints++;
}

/* One search at margin `margin`: out filled as replan_plan says. */
static firas_status_t plan_once(replan_t *r, const double *q_start, const double goal[3],
                                const replan_options_t *o, double margin,
                                replan_result_t *out)
{
  firas_planner_options_t po = firas_planner_options_default();
  po.time_limit_s = o->time_limit_s, po.margin_m = margin;
  po.max_iterations = o->max_iterations;
  po.goal_tolerance_m = GOAL_TOLERANCE_M, po.seed = o->seed + r->calls++;
  double start[FIRAS_MAX_JOINTS];
  int escaped;
  if (!plan_start(r, q_start, &po, out, start, &escaped)) {
    out->outcome = REPLAN_START_INVALID;
    snprintf(out->detail, sizeof out->detail, "the start touches an object "
             "(clearance %.1f mm) or a joint limit", out->start_clearance_m * 1e3);
    return FIRAS_OK;
  }
  static firas_plan_result_t p; /* ~9 kB; a replanner is for one thread */
  firas_status_t st = firas_planner_plan(r->planner, start, goal, &po, &p);
  if (st != FIRAS_OK && st != FIRAS_ERR_SIZE)
    return st;
  out->planning_time_s += p.planning_time_s;
  out->margin_m = po.margin_m;
  out->num_waypoints = p.num_waypoints;
  if (p.outcome != FIRAS_PLAN_FOUND) {
    out->outcome = p.outcome == FIRAS_PLAN_START_INVALID ? REPLAN_START_INVALID
                                                         : REPLAN_NO_PATH;
    snprintf(out->detail, sizeof out->detail, "planner: %s in %.2f s (%d goal "
             "configurations, margin %.1f mm)", firas_plan_outcome_name(p.outcome),
             out->planning_time_s, p.goal_samples, po.margin_m * 1e3);
    return FIRAS_OK;
  }
  if (escaped)
    prepend(&p, q_start, r->n);
  to_via(r, &p, o->via_spacing_m, out);
  out->outcome = REPLAN_FOUND;
  snprintf(out->detail, sizeof out->detail, "planned in %.2f s: %d waypoints, %d "
           "via-points, margin %.1f mm%s", out->planning_time_s, p.num_waypoints,
           out->num_via, po.margin_m * 1e3, escaped ? " (from an escape: the start "
           "was within it)" : "");
  return FIRAS_OK;
}

firas_status_t replan_plan(replan_t *r, const firas_object_spec_t *objects,
                           int num_objects, const double *q_start,
                           const double goal[3], const replan_options_t *opt,
                           replan_result_t *out)
{
  if (!out)
    return FIRAS_ERR_INVALID_ARG;
  memset(out, 0, sizeof *out);
  replan_options_t o = opt ? *opt : replan_options_default();
  if (!r || !q_start || !goal || !(o.time_limit_s > 0) || !(o.margin_m >= 0) ||
      !(o.min_margin_m >= 0) || !(o.via_spacing_m > 0) || o.seed == 0)
    return FIRAS_ERR_INVALID_ARG;
  for (int j = 0; j < r->n; j++)
    if (!isfinite(q_start[j]))
      return FIRAS_ERR_NONFINITE;
  if (!isfinite(goal[0]) || !isfinite(goal[1]) || !isfinite(goal[2]))
    return FIRAS_ERR_NONFINITE;
  firas_status_t st = firas_planner_set_objects(r->planner, objects, num_objects);
  if (st != FIRAS_OK)
    return st;
  st = plan_once(r, q_start, goal, &o, o.margin_m, out);
  /* a goal or a passage narrower than the wide margin: the narrow one */
  if (st == FIRAS_OK && out->outcome == REPLAN_NO_PATH && o.min_margin_m < o.margin_m)
    st = plan_once(r, q_start, goal, &o, o.min_margin_m, out);
  return st;
}
