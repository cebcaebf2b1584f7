/*
 * firas-certify: whether a scenario's plan has a collision-free solution
 * at all, op by op, by the global planner (decision/planner.h: OMPL's
 * RRTConnect in joint space on model/'s geometry). Each move op is planned
 * from the previous op's goal configuration (the first from initial.q);
 * the randomized suites (tools/random_scenes.py) run only the scenes it
 * certifies.
 */
#include <cJSON.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "firas/model.h"
#include "firas/planner.h"
#include "firas/proc.h"
#include "firas/scenario.h"

static const char usage[] =
    "usage: firas-certify [--time S] [--seed N] [--margin M] [--json OUT] SCENARIO\n"
    "Certifies every move op of SCENARIO's plan in order, each from the\n"
    "previous op's goal configuration (the first from initial.q): a\n"
    "joint-space path on which every link capsule stays M clear of every\n"
    "object and every joint inside its limits (decision/planner.h).\n"
    "One line per op: certified or not (and why), the path's joint-space\n"
    "length, the planning time.\n"
    "  --time S    planning time limit per op, s (default 2)\n"
    "  --seed N    the planner's seed, 1..4294967295 (default 1)\n"
    "  --margin M  clearance, m (default 0.01)\n"
    "  --json OUT  also write the result to OUT: per op, the path's\n"
    "              waypoints and its sweep (the link origins and the tool\n"
    "              point at 16 states evenly along the path, world, m)\n"
    "Exit status: 0 every op certified, 1 some op not, 2 bad input.\n";

static cJSON *vec(const double *v, int n) { return cJSON_CreateDoubleArray(v, n); }

#define SWEEP_STATES 16

/* The arm's axis points (link origins, then the tool) at SWEEP_STATES
 * states evenly along the path's joint-space length: where the arm goes. */
static cJSON *sweep_json(const firas_model_t *m, firas_data_t *d, const firas_plan_result_t *r)
{
  cJSON *a = cJSON_CreateArray();
  double seg[FIRAS_PLANNER_MAX_WAYPOINTS] = {0}, total = 0;
  int n = r->num_joints, w = 0;
  for (int i = 0; i + 1 < r->num_waypoints; i++) {
    for (int j = 0; j < n; j++)
      seg[i] += (r->q[i + 1][j] - r->q[i][j]) * (r->q[i + 1][j] - r->q[i][j]);
    total += seg[i] = sqrt(seg[i]);
  }
  for (int s = 0; s < SWEEP_STATES && r->num_waypoints >= 2; s++) {
    double at = total * s / (SWEEP_STATES - 1), q[FIRAS_MAX_JOINTS], x[3];
    while (w + 2 < r->num_waypoints && at > seg[w])
      at -= seg[w++];
    double t = seg[w] > 0 ? fmin(1.0, at / seg[w]) : 0.0;
    for (int j = 0; j < n; j++)
      q[j] = r->q[w][j] + t * (r->q[w + 1][j] - r->q[w][j]);
    firas_fk(m, d, q);
    cJSON *pts = cJSON_CreateArray();
    for (int i = 0; i < n; i++) {
      firas_link_pose(m, d, i, NULL, x);
      cJSON_AddItemToArray(pts, vec(x, 3));
    }
    firas_tool(m, d, x, NULL);
    cJSON_AddItemToArray(pts, vec(x, 3));
    cJSON_AddItemToArray(a, pts);
  }
  return a;
}

/* One op's line and JSON entry. */
static cJSON *report(int k, const firas_plan_op_t *op, const firas_plan_result_t *r,
                     const firas_planner_options_t *o, const firas_model_t *m, firas_data_t *d)
{
  const char *what[] = {"", "the start is not clear by the margin",
                        "no valid goal configuration", "no path to any goal configuration"};
  printf("op %d move -> [%.3f %.3f %.3f]: ", k + 1, op->goal[0], op->goal[1], op->goal[2]);
  if (r->outcome == FIRAS_PLAN_FOUND)
    printf("certified, path %.3f in joint space, %d waypoints, planned in %.3f s\n",
           r->length, r->num_waypoints, r->planning_time_s);
  else
    printf("NOT certified (%s: %s, %d goal configurations, %.1f s limit), %.3f s\n",
           firas_plan_outcome_name(r->outcome), what[r->outcome], r->goal_samples,
           o->time_limit_s, r->planning_time_s);
  cJSON *j = cJSON_CreateObject();
  cJSON_AddNumberToObject(j, "op", k);
  cJSON_AddItemToObject(j, "goal", vec(op->goal, 3));
  cJSON_AddBoolToObject(j, "certified", r->outcome == FIRAS_PLAN_FOUND);
  cJSON_AddStringToObject(j, "outcome", firas_plan_outcome_name(r->outcome));
  cJSON_AddNumberToObject(j, "length", r->length);
  cJSON_AddNumberToObject(j, "planning_time_s", r->planning_time_s);
  cJSON_AddNumberToObject(j, "goal_samples", r->goal_samples);
  cJSON *w = cJSON_AddArrayToObject(j, "waypoints");
  for (int i = 0; i < r->num_waypoints; i++)
    cJSON_AddItemToArray(w, vec(r->q[i], r->num_joints));
  if (r->outcome == FIRAS_PLAN_FOUND) {
    cJSON_AddItemToObject(j, "q_goal", vec(r->q_goal, r->num_joints));
    cJSON_AddItemToObject(j, "sweep", sweep_json(m, d, r));
  }
  return j;
}

/* Plans the ops in order; *all: every op certified. FIRAS_OK or the
 * planner's error (one line said). */
static firas_status_t certify(const firas_scenario_t *sc, const firas_planner_options_t *o,
                              cJSON *ops, int *all)
{
  firas_planner_t *pl = NULL;
  firas_model_t *m = NULL;
  firas_data_t *d = NULL;
  firas_status_t st = firas_planner_create(sc, &pl);
  if (st == FIRAS_OK && (st = firas_model_create(sc, &m)) == FIRAS_OK)
    st = firas_data_create(m, &d);
  static firas_plan_result_t r;
  double q[FIRAS_MAX_JOINTS];
  memcpy(q, sc->q0, sizeof q);
  *all = 1;
  for (int k = 0; st == FIRAS_OK && k < sc->num_ops && *all; k++) {
    if (sc->plan[k].op != FIRAS_OP_MOVE)
      continue; /* only moves until the loader reads the other ops */
    st = firas_planner_plan(pl, q, sc->plan[k].goal, o, &r);
    if (st != FIRAS_OK)
      break;
    cJSON_AddItemToArray(ops, report(k, &sc->plan[k], &r, o, m, d));
    *all = r.outcome == FIRAS_PLAN_FOUND;
    memcpy(q, r.q_goal, sizeof(double) * sc->num_joints);
  }
  if (st != FIRAS_OK)
    fprintf(stderr, "firas-certify: %s: %s\n", sc->name, firas_strerror(st));
  firas_planner_destroy(pl);
  firas_data_destroy(d);
  firas_model_destroy(m);
  return st;
}

static int write_json(const char *path, const cJSON *root)
{
  char *text = cJSON_Print(root);
  FILE *f = text ? fopen(path, "w") : NULL;
  int ok = f && fputs(text, f) >= 0;
  if (f && fclose(f) != 0)
    ok = 0;
  free(text);
  if (!ok)
    fprintf(stderr, "firas-certify: cannot write %s\n", path);
  return ok;
}

int main(int argc, char **argv)
{
  firas_planner_options_t o = firas_planner_options_default();
  long seed = o.seed;
  const char *json = NULL;
  const firas_flag_t flags[] = {
      {.name = "time", .kind = FIRAS_FLAG_DOUBLE, .out = &o.time_limit_s, .min = 0,
       .max = 3600, .min_exclusive = 1, .expected = "seconds in (0, 3600]"},
      {.name = "seed", .kind = FIRAS_FLAG_INT, .out = &seed, .min = 1, .max = 4294967295.0,
       .expected = "a whole number in 1..4294967295"},
      {.name = "margin", .kind = FIRAS_FLAG_DOUBLE, .out = &o.margin_m, .min = 0, .max = 1,
       .expected = "metres in [0, 1]"},
      {.name = "json", .kind = FIRAS_FLAG_STRING, .out = &json},
      {0}};
  const firas_proc_spec_t spec = {.program = "firas-certify", .usage = usage, .flags = flags,
                                  .min_args = 1, .max_args = 1, .args_name = "SCENARIO"};
  firas_proc_t p;
  firas_status_t st = firas_proc_parse(&spec, argc, argv, &p);
  if (st != FIRAS_OK || p.exit_now)
    return firas_proc_exit_code(st);
  o.seed = (uint32_t)seed;
  static firas_scenario_t sc;
  char err[FIRAS_ERR_LEN];
  if (firas_scenario_load(p.args[0], &sc, err, sizeof err) != FIRAS_OK) {
    fprintf(stderr, "firas-certify: %s\n", err);
    return 2;
  }
  cJSON *root = cJSON_CreateObject();
  cJSON_AddStringToObject(root, "scenario", p.args[0]);
  cJSON_AddNumberToObject(root, "seed", o.seed);
  cJSON_AddNumberToObject(root, "time_limit_s", o.time_limit_s);
  cJSON_AddNumberToObject(root, "margin_m", o.margin_m);
  int all = 0;
  st = certify(&sc, &o, cJSON_AddArrayToObject(root, "ops"), &all);
  cJSON_AddBoolToObject(root, "certified", st == FIRAS_OK && all);
  int rc = st != FIRAS_OK ? 2 : all ? 0 : 1;
  if (st == FIRAS_OK && json && !write_json(json, root))
    rc = 2;
  cJSON_Delete(root);
  return rc;
}
