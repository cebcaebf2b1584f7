/*
 * The decision level's replanning (decision/replan.h) on shipped scenes,
 * with the real planner: from a lock within the margin of the U (trap's
 * execution-level lock) a plan is found from an escape, its via-points
 * are tool points of their postures (the model's FK), the last puts the
 * tool on the goal, the postures lie inside the limits, and the segment
 * from the lock to the first posture keeps clear of the U (model/'s
 * clearance); the objects are the call's, not the scenario's (no
 * objects: a short plan; no_path's closed box around the goal: NO_PATH);
 * a start touching an object is START_INVALID; bad inputs get their codes.
 */
#include "check_main.h"
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "firas/model.h"
#include "firas/world.h"
#include "replan.h"

#ifndef FIRAS_SCENARIO_DIR
#error "FIRAS_SCENARIO_DIR must name the scenarios/ directory"
#endif

static firas_scenario_t sc, other;
static replan_result_t res;

/* trap.json's lock of the execution level alone: 7 mm from the U */
static const double LOCK[4] = {0.63, 0.07, 0.66, 1.50};

static void load(const char *name, firas_scenario_t *s)
{
  char path[512], err[FIRAS_ERR_LEN];
  snprintf(path, sizeof path, "%s/%s", FIRAS_SCENARIO_DIR, name);
  ck_assert_msg(firas_scenario_load(path, s, err, sizeof err) == FIRAS_OK, "%s", err);
}

static double dist3(const double a[3], const double b[3])
{
  return sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
              (a[2] - b[2]) * (a[2] - b[2]));
}

/* The smallest capsule-object clearance at q (model/ alone, 1 mm spacing). */
static double clearance(firas_model_t *m, firas_data_t *d, const double *q)
{
  firas_object_t objs[FIRAS_MAX_OBJECTS];
  for (int k = 0; k < sc.num_objects; k++)
    ck_assert_int_eq(firas_object_init(&sc.objects[k], &objs[k]), FIRAS_OK);
  firas_capsule_t caps[FIRAS_MAX_JOINTS];
  firas_fk(m, d, q);
  for (int i = 0; i < sc.num_joints; i++) {
    firas_link_pose(m, d, i, NULL, caps[i].a);
    firas_point_position(m, d, i, sc.joints[i].tip, caps[i].b);
    caps[i].radius = sc.joints[i].radius;
  }
  firas_clearance_t c;
  ck_assert_int_eq(firas_capsules_clearance(caps, sc.num_joints, objs, sc.num_objects, 0.001,
                                            &c), FIRAS_OK);
  return c.distance;
}

START_TEST(lock_within_margin_escapes_and_plans)
{
  load("trap.json", &sc);
  replan_t *r = NULL;
  ck_assert_int_eq(replan_create(&sc, &r), FIRAS_OK);
  firas_model_t *m = NULL;
  firas_data_t *d = NULL;
  ck_assert_int_eq(firas_model_create(&sc, &m), FIRAS_OK);
  ck_assert_int_eq(firas_data_create(m, &d), FIRAS_OK);
  const double c0 = clearance(m, d, LOCK);
  ck_assert_double_lt(c0, 0.05); /* within the default margin: a lock's */
  ck_assert_double_gt(c0, 0);
  const double *goal = sc.plan[0].goal;
  ck_assert_int_eq(replan_plan(r, sc.objects, sc.num_objects, LOCK, goal, NULL, &res),
                   FIRAS_OK);
  ck_assert_msg(res.outcome == REPLAN_FOUND, "%s", res.detail);
  ck_assert_msg(strstr(res.detail, "from an escape"), "%s", res.detail);
  ck_assert_double_eq(res.margin_m, 0.05); /* the whole margin kept */
  ck_assert_double_eq_tol(res.start_clearance_m, c0, 0.003);
  ck_assert_int_ge(res.num_via, 2);
  ck_assert_int_le(res.num_via, FIRAS_MAX_VIA);
  for (int i = 0; i < res.num_via; i++) {
    double x[3];
    firas_fk(m, d, res.posture[i]);
    firas_tool(m, d, x, NULL);
    ck_assert_double_le(dist3(x, res.via[i]), 1e-9); /* the tool point of its posture */
    for (int j = 0; j < sc.num_joints; j++)
      ck_assert(res.posture[i][j] > sc.joints[j].lower && res.posture[i][j] < sc.joints[j].upper);
    /* on the escape segment at least half the lock's, beyond the margin */
    ck_assert_msg(clearance(m, d, res.posture[i]) >= 0.5 * c0 - 0.002,
                  "via %d: %.1f mm clear", i, 1e3 * clearance(m, d, res.posture[i]));
  }
  ck_assert_double_ge(clearance(m, d, res.posture[res.num_via - 1]), 0.05 - 0.002);
  ck_assert_double_le(dist3(res.via[res.num_via - 1], goal), 0.002);
  /* the escape segment keeps clear (at least half the lock's clearance) */
  for (int s = 0; s <= 50; s++) {
    double q[4];
    for (int j = 0; j < 4; j++)
      q[j] = LOCK[j] + s / 50.0 * (res.posture[0][j] - LOCK[j]);
    ck_assert_double_ge(clearance(m, d, q), 0.5 * c0 - 0.002);
  }
  printf("trap from its lock (%.1f mm clear): %s\n", 1e3 * c0, res.detail);
  firas_data_destroy(d);
  firas_model_destroy(m);
  replan_destroy(r);
}
END_TEST

START_TEST(the_objects_are_the_calls)
{
  load("trap.json", &sc);
  load("no_path.json", &other);
  replan_t *r = NULL;
  ck_assert_int_eq(replan_create(&sc, &r), FIRAS_OK);
  /* no objects: the U is gone, a short plan straight down */
  ck_assert_int_eq(replan_plan(r, NULL, 0, LOCK, sc.plan[0].goal, NULL, &res), FIRAS_OK);
  ck_assert_msg(res.outcome == REPLAN_FOUND, "%s", res.detail);
  ck_assert_int_le(res.num_via, 6);
  /* a closed box round the goal: no path, whatever the scenario had */
  replan_options_t o = replan_options_default();
  o.time_limit_s = 0.5;
  ck_assert_int_eq(replan_plan(r, other.objects, other.num_objects, sc.q0, other.plan[0].goal,
                               &o, &res), FIRAS_OK);
  ck_assert_int_eq(res.outcome, REPLAN_NO_PATH);
  ck_assert_msg(strstr(res.detail, "no_goal"), "%s", res.detail);
  ck_assert_double_eq(res.margin_m, 0.01); /* the second search, at the narrow margin */
  ck_assert_double_ge(res.planning_time_s, 2 * 0.5 * 0.9);
  /* a start inside an object */
  firas_object_spec_t moved = sc.objects[0];
  for (int p = 0; p < moved.num_primitives; p++)
    moved.primitives[p].pose.xyz[0] -= 0.1;
  ck_assert_int_eq(replan_plan(r, &moved, 1, LOCK, sc.plan[0].goal, NULL, &res), FIRAS_OK);
  ck_assert_msg(res.outcome == REPLAN_START_INVALID, "%s", res.detail);
  replan_destroy(r);
}
END_TEST

START_TEST(bad_inputs)
{
  load("trap.json", &sc);
  replan_t *r = NULL;
  ck_assert_int_eq(replan_create(NULL, &r), FIRAS_ERR_INVALID_ARG);
  ck_assert_int_eq(replan_create(&sc, NULL), FIRAS_ERR_INVALID_ARG);
  ck_assert_int_eq(replan_create(&sc, &r), FIRAS_OK);
  replan_options_t o = replan_options_default();
  const double *g = sc.plan[0].goal;
  ck_assert_int_eq(replan_plan(r, sc.objects, 1, LOCK, g, NULL, NULL), FIRAS_ERR_INVALID_ARG);
  ck_assert_int_eq(replan_plan(NULL, sc.objects, 1, LOCK, g, NULL, &res), FIRAS_ERR_INVALID_ARG);
  ck_assert_int_eq(replan_plan(r, sc.objects, 1, NULL, g, NULL, &res), FIRAS_ERR_INVALID_ARG);
  o.time_limit_s = 0;
  ck_assert_int_eq(replan_plan(r, sc.objects, 1, LOCK, g, &o, &res), FIRAS_ERR_INVALID_ARG);
  o = replan_options_default(), o.via_spacing_m = -1;
  ck_assert_int_eq(replan_plan(r, sc.objects, 1, LOCK, g, &o, &res), FIRAS_ERR_INVALID_ARG);
  ck_assert_int_eq(replan_plan(r, sc.objects, -1, LOCK, g, NULL, &res), FIRAS_ERR_SIZE);
  const double nan_q[4] = {NAN, 0, 0, 0};
  ck_assert_int_eq(replan_plan(r, sc.objects, 1, nan_q, g, NULL, &res), FIRAS_ERR_NONFINITE);
  ck_assert_str_eq(replan_outcome_name(REPLAN_NO_PATH), "no_path");
  replan_destroy(r);
  replan_destroy(NULL);
}
END_TEST

const firas_tcase_t firas_tcases[] = {
    {"decision", "replan", 60, NULL, NULL,
     {FIRAS_TEST(lock_within_margin_escapes_and_plans), FIRAS_TEST(the_objects_are_the_calls),
      FIRAS_TEST(bad_inputs)}},
    {NULL}};
