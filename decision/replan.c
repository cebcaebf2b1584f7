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
  return (replan_options_t){.time_limit_s = 2.0, .margin_m = 0.01,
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

/* The options for this start: opt's, loosened when the start lies within
 * the margin (replan.h); 0 if the start cannot be planned from. */
static int start_options(replan_t *r, const double *q, const replan_options_t *opt,
                         firas_planner_options_t *po, replan_result_t *out)
{
  int valid = 0;
  double c = -INFINITY, room = INFINITY;
  firas_planner_options_t zero = *po;
  zero.margin_m = 0, zero.joint_margin = 0;
  if (firas_planner_state_valid(r->planner, q, &zero, &valid, &c) != FIRAS_OK || !valid)
    return 0;
  for (int j = 0; j < r->n; j++)
    room = fmin(room, fmin(q[j] - r->lower[j], r->upper[j] - q[j]));
  out->start_clearance_m = c;
  if (!(c > 0) || !(room > 0))
    return 0;
  po->joint_margin = fmin(po->joint_margin, 0.5 * room);
  /* the planner needs margin + sweep at the start, sweep = step/2 x lever */
  const double lever = fmax(firas_planner_lever(r->planner), 1e-9);
  if (isfinite(c) && c < opt->margin_m + 0.5 * po->step * lever) {
    po->margin_m = fmin(opt->margin_m, 0.5 * c);
    po->step = fmin(po->step, 0.5 * c / lever); /* sweep <= c / 4 */
  }
  return 1;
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
      !(o.via_spacing_m > 0) || o.seed == 0)
    return FIRAS_ERR_INVALID_ARG;
  firas_status_t st = firas_planner_set_objects(r->planner, objects, num_objects);
  if (st != FIRAS_OK)
    return st;
  firas_planner_options_t po = firas_planner_options_default();
  po.time_limit_s = o.time_limit_s, po.margin_m = o.margin_m;
  po.goal_tolerance_m = GOAL_TOLERANCE_M, po.seed = o.seed + r->calls++;
  if (!start_options(r, q_start, &o, &po, out)) {
    out->outcome = REPLAN_START_INVALID;
    snprintf(out->detail, sizeof out->detail, "the start touches an object "
             "(clearance %.1f mm) or a joint limit", out->start_clearance_m * 1e3);
    return FIRAS_OK;
  }
  static firas_plan_result_t p; /* ~9 kB; a replanner is for one thread */
  st = firas_planner_plan(r->planner, q_start, goal, &po, &p);
  if (st != FIRAS_OK && st != FIRAS_ERR_SIZE)
    return st;
  out->planning_time_s = p.planning_time_s;
  out->margin_m = po.margin_m;
  out->num_waypoints = p.num_waypoints;
  if (p.outcome != FIRAS_PLAN_FOUND) {
    out->outcome = p.outcome == FIRAS_PLAN_START_INVALID ? REPLAN_START_INVALID
                                                         : REPLAN_NO_PATH;
    snprintf(out->detail, sizeof out->detail, "planner: %s in %.2f s (%d goal "
             "configurations, margin %.1f mm)", firas_plan_outcome_name(p.outcome),
             p.planning_time_s, p.goal_samples, po.margin_m * 1e3);
    return FIRAS_OK;
  }
  to_via(r, &p, o.via_spacing_m, out);
  out->outcome = REPLAN_FOUND;
  snprintf(out->detail, sizeof out->detail, "planned in %.2f s: %d waypoints, %d "
           "via-points, margin %.1f mm", p.planning_time_s, p.num_waypoints,
           out->num_via, po.margin_m * 1e3);
  return FIRAS_OK;
}
