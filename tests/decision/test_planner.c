/*
 * The global planner (decision/planner.h): a scene with a free path is
 * certified and its path, waypoints and every state between them, keeps
 * the margin from every object and the joint margin from every limit
 * (checked here with model/'s functions, not the planner's); a goal walled
 * in is refused within the time limit; the same call in a fresh process
 * gives the same path; bad inputs get their codes.
 *
 * usage: test_planner [paths|inputs]   (no argument: all)
 */
#include "check_main.h"
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include "firas/model.h"
#include "firas/planner.h"
#include "firas/scenario.h"
#include "firas/world.h"

#ifndef FIRAS_SCENARIO_DIR
#error "FIRAS_SCENARIO_DIR must name the scenarios/ directory"
#endif

static firas_scenario_t sc;
static firas_plan_result_t res;

static void load(const char *name)
{
  char path[512], err[FIRAS_ERR_LEN];
  snprintf(path, sizeof path, "%s/%s", FIRAS_SCENARIO_DIR, name);
  ck_assert_msg(firas_scenario_load(path, &sc, err, sizeof err) == FIRAS_OK, "%s", err);
}

/* The smallest capsule-object clearance at q, by model/ alone, at a fine
 * spacing (never below the truth); the limit margin in *lim. */
static double clearance(const firas_model_t *m, firas_data_t *d, const firas_object_t *objs,
                        const double *q, double *lim)
{
  firas_capsule_t caps[FIRAS_MAX_JOINTS];
  ck_assert_int_eq(firas_fk(m, d, q), FIRAS_OK);
  *lim = INFINITY;
  for (int i = 0; i < sc.num_joints; i++) {
    firas_link_pose(m, d, i, NULL, caps[i].a);
    firas_point_position(m, d, i, sc.joints[i].tip, caps[i].b);
    caps[i].radius = sc.joints[i].radius;
    *lim = fmin(*lim, fmin(q[i] - sc.joints[i].lower, sc.joints[i].upper - q[i]));
  }
  firas_clearance_t c;
  ck_assert_int_eq(firas_capsules_clearance(caps, sc.num_joints, objs, sc.num_objects,
                                            0.001, &c), FIRAS_OK);
  return c.distance;
}

/* Every waypoint and every state 1 mrad apart between them: clear by the
 * margin, inside the limits by the joint margin; the tool at the goal. */
static void check_path(const firas_plan_result_t *r, const double goal[3],
                       const firas_planner_options_t *o)
{
  firas_model_t *m;
  firas_data_t *d;
  static firas_object_t objs[FIRAS_MAX_OBJECTS];
  ck_assert_int_eq(firas_model_create(&sc, &m), FIRAS_OK);
  ck_assert_int_eq(firas_data_create(m, &d), FIRAS_OK);
  for (int k = 0; k < sc.num_objects; k++)
    ck_assert_int_eq(firas_object_init(&sc.objects[k], &objs[k]), FIRAS_OK);
  int n = sc.num_joints, states = 0;
  double worst = INFINITY, worst_lim = INFINITY;
  for (int w = 0; w + 1 < r->num_waypoints; w++) {
    double seg = 0;
    for (int j = 0; j < n; j++)
      seg += (r->q[w + 1][j] - r->q[w][j]) * (r->q[w + 1][j] - r->q[w][j]);
    int steps = (int)ceil(sqrt(seg) / 0.001);
    for (int s = 0; s <= steps; s++) {
      double q[FIRAS_MAX_JOINTS], lim, t = (double)s / steps;
      for (int j = 0; j < n; j++)
        q[j] = r->q[w][j] + t * (r->q[w + 1][j] - r->q[w][j]);
      worst = fmin(worst, clearance(m, d, objs, q, &lim));
      worst_lim = fmin(worst_lim, lim);
      states++;
    }
  }
  ck_assert_msg(worst >= o->margin_m, "the path comes %.4f m from an object over %d states, "
                "expected >= %.4f", worst, states, o->margin_m);
  ck_assert_msg(worst_lim >= o->joint_margin - 1e-12, "limit margin %.4f", worst_lim);
  double x[3];
  firas_fk(m, d, r->q_goal);
  firas_tool(m, d, x, NULL);
  double e = sqrt((x[0] - goal[0]) * (x[0] - goal[0]) + (x[1] - goal[1]) * (x[1] - goal[1]) +
                  (x[2] - goal[2]) * (x[2] - goal[2]));
  ck_assert_msg(e <= o->goal_tolerance_m, "tool %.4f m from the goal", e);
  firas_data_destroy(d);
  firas_model_destroy(m);
}

static void plan(const double *q, const double goal[3], const firas_planner_options_t *o)
{
  firas_planner_t *p;
  ck_assert_int_eq(firas_planner_create(&sc, &p), FIRAS_OK);
  ck_assert_int_eq(firas_planner_plan(p, q, goal, o, &res), FIRAS_OK);
  firas_planner_destroy(p);
}

/* obstacle.json: the joint-space straight line passes through the box. */
START_TEST(test_free_path)
{
  load("obstacle.json");
  firas_planner_options_t o = firas_planner_options_default();
  o.margin_m = 0.05; /* wider than the planner would keep by chance */
  plan(sc.q0, sc.plan[0].goal, &o);
  ck_assert_str_eq(firas_plan_outcome_name(res.outcome), "found");
  ck_assert_int_ge(res.num_waypoints, 3); /* not the straight line */
  for (int j = 0; j < sc.num_joints; j++)
    ck_assert(res.q[0][j] == sc.q0[j]);
  ck_assert(memcmp(res.q[res.num_waypoints - 1], res.q_goal, sc.num_joints * sizeof(double)) == 0);
  ck_assert(res.length > 0 && res.planning_time_s < o.time_limit_s);
  ck_assert_int_eq(res.seed, o.seed);
  check_path(&res, sc.plan[0].goal, &o);
}
END_TEST

/* Lockstep's budget: iterations, not wall time. A wall-time limit far too
 * short to find obstacle.json's path is ignored when max_iterations is set
 * (the search runs its iterations: found, the same path again); a budget
 * of one iteration finds none. */
START_TEST(test_iteration_budget)
{
  load("obstacle.json");
  firas_planner_options_t o = firas_planner_options_default();
  o.margin_m = 0.05;
  o.time_limit_s = 1e-9;
  o.max_iterations = 200000;
  plan(sc.q0, sc.plan[0].goal, &o);
  ck_assert_str_eq(firas_plan_outcome_name(res.outcome), "found");
  const int nw = res.num_waypoints;
  const double last = res.q[nw - 1][0];
  plan(sc.q0, sc.plan[0].goal, &o);
  ck_assert_int_eq(res.num_waypoints, nw);
  ck_assert(res.q[nw - 1][0] == last);
  o.max_iterations = 1;
  o.time_limit_s = 100;
  plan(sc.q0, sc.plan[0].goal, &o);
  ck_assert_str_ne(firas_plan_outcome_name(res.outcome), "found");
}
END_TEST

/* The spatial arm with a wider margin. */
START_TEST(test_free_path_ram)
{
  load("ram_obstacles.json");
  firas_planner_options_t o = firas_planner_options_default();
  o.margin_m = 0.06;
  plan(sc.q0, sc.plan[0].goal, &o);
  ck_assert_str_eq(firas_plan_outcome_name(res.outcome), "found");
  check_path(&res, sc.plan[0].goal, &o);
}
END_TEST

/* Theta 4, its goal inside a closed box (an object with a void): reachable
 * without the box, refused with it, within the time limit. */
START_TEST(test_walled_in)
{
  load("theta4.json");
  const double goal[3] = {0.6, 0, 0.2};
  firas_planner_options_t o = firas_planner_options_default();
  o.time_limit_s = 0.5;
  plan(sc.q0, goal, &o);
  ck_assert_str_eq(firas_plan_outcome_name(res.outcome), "found");
  firas_object_spec_t *ob = &sc.objects[0];
  memset(ob, 0, sizeof *ob);
  snprintf(ob->name, sizeof ob->name, "closed_box");
  ob->num_primitives = ob->num_voids = 1;
  ob->primitives[0] = (firas_prim_spec_t){.type = FIRAS_PRIM_BOX,
                                          .pose = {{0.6, 0, 0.2}, {0, 0, 0}},
                                          .size = {0.15, 0.15, 0.15}};
  ob->voids[0] = ob->primitives[0];
  ob->voids[0].size[0] = ob->voids[0].size[1] = ob->voids[0].size[2] = 0.12;
  ob->eta = 0.002, ob->influence = 0.1;
  sc.num_objects = 1;
  plan(sc.q0, goal, &o);
  ck_assert_msg(res.outcome == FIRAS_PLAN_NO_GOAL || res.outcome == FIRAS_PLAN_NO_PATH,
                "outcome %s", firas_plan_outcome_name(res.outcome));
  ck_assert_int_eq(res.num_waypoints, 0);
  ck_assert_msg(res.planning_time_s < o.time_limit_s + 0.5, "took %.3f s", res.planning_time_s);
  /* It searched for its whole budget, not giving up early (OMPL's clock
   * starts a little before ours: 0.498 s of 0.5 was seen under load). */
  ck_assert_msg(res.planning_time_s >= 0.9 * o.time_limit_s, "gave up after %.3f s",
                res.planning_time_s);
}
END_TEST

/* The path of one call in a fresh process: written to fd. */
static void plan_in_child(int fd)
{
  load("obstacle.json");
  firas_planner_options_t o = firas_planner_options_default();
  o.seed = 7;
  plan(sc.q0, sc.plan[0].goal, &o);
  ssize_t w = write(fd, &res, sizeof res);
  _exit(w == (ssize_t)sizeof res ? 0 : 1);
}

static void child_result(firas_plan_result_t *r)
{
  int fds[2];
  ck_assert_int_eq(pipe(fds), 0);
  pid_t pid = fork();
  ck_assert_int_ge(pid, 0);
  if (pid == 0)
    plan_in_child(fds[1]);
  close(fds[1]);
  size_t got = 0;
  ssize_t k;
  while (got < sizeof *r && (k = read(fds[0], (char *)r + got, sizeof *r - got)) > 0)
    got += (size_t)k;
  close(fds[0]);
  int status;
  waitpid(pid, &status, 0);
  ck_assert(got == sizeof *r && WIFEXITED(status) && WEXITSTATUS(status) == 0);
}

START_TEST(test_deterministic)
{
  static firas_plan_result_t a, b;
  child_result(&a);
  child_result(&b);
  ck_assert_int_eq(a.outcome, FIRAS_PLAN_FOUND);
  ck_assert_int_eq(a.num_waypoints, b.num_waypoints);
  ck_assert(memcmp(a.q, b.q, sizeof a.q) == 0);
  ck_assert_int_eq(a.seed, 7);
}
END_TEST

START_TEST(test_bad_inputs)
{
  load("theta4.json");
  firas_planner_t *p;
  ck_assert_int_eq(firas_planner_create(NULL, &p), FIRAS_ERR_INVALID_ARG);
  ck_assert_ptr_null(p);
  ck_assert_int_eq(firas_planner_create(&sc, NULL), FIRAS_ERR_INVALID_ARG);
  ck_assert_int_eq(firas_planner_create(&sc, &p), FIRAS_OK);
  const double goal[3] = {0.7, 0, 0.5}, nan_goal[3] = {0.7, NAN, 0.5};
  double q[FIRAS_MAX_JOINTS];
  memcpy(q, sc.q0, sizeof q);
  ck_assert_int_eq(firas_planner_plan(NULL, q, goal, NULL, &res), FIRAS_ERR_INVALID_ARG);
  ck_assert_int_eq(firas_planner_plan(p, NULL, goal, NULL, &res), FIRAS_ERR_INVALID_ARG);
  ck_assert_int_eq(firas_planner_plan(p, q, NULL, NULL, &res), FIRAS_ERR_INVALID_ARG);
  ck_assert_int_eq(firas_planner_plan(p, q, goal, NULL, NULL), FIRAS_ERR_INVALID_ARG);
  ck_assert_int_eq(firas_planner_plan(p, q, nan_goal, NULL, &res), FIRAS_ERR_NONFINITE);
  q[2] = INFINITY;
  ck_assert_int_eq(firas_planner_plan(p, q, goal, NULL, &res), FIRAS_ERR_NONFINITE);
  memcpy(q, sc.q0, sizeof q);
  firas_planner_options_t bad[6];
  for (int i = 0; i < 6; i++)
    bad[i] = firas_planner_options_default();
  bad[0].time_limit_s = 0, bad[1].margin_m = -0.01, bad[2].step = 0;
  bad[3].seed = 0, bad[4].joint_margin = 2.6, bad[5].goal_tolerance_m = NAN;
  for (int i = 0; i < 6; i++)
    ck_assert_msg(firas_planner_plan(p, q, goal, &bad[i], &res) == FIRAS_ERR_INVALID_ARG,
                  "options %d accepted", i);
  ck_assert_int_eq(firas_planner_set_objects(p, sc.objects, FIRAS_MAX_OBJECTS + 1),
                   FIRAS_ERR_SIZE);
  ck_assert_int_eq(firas_planner_set_objects(p, NULL, 1), FIRAS_ERR_INVALID_ARG);
  /* Not errors: a start at a limit, a goal out of reach. */
  q[0] = sc.joints[0].upper - 0.001;
  ck_assert_int_eq(firas_planner_plan(p, q, goal, NULL, &res), FIRAS_OK);
  ck_assert_str_eq(firas_plan_outcome_name(res.outcome), "start_invalid");
  firas_planner_options_t o = firas_planner_options_default();
  o.time_limit_s = 0.2;
  const double far[3] = {3, 0, 0};
  ck_assert_int_eq(firas_planner_plan(p, sc.q0, far, &o, &res), FIRAS_OK);
  ck_assert_str_eq(firas_plan_outcome_name(res.outcome), "no_goal");
  ck_assert_str_eq(firas_plan_outcome_name((firas_plan_outcome_t)99), "unknown");
  int valid = -1;
  ck_assert_int_eq(firas_planner_state_valid(p, q, NULL, &valid, NULL), FIRAS_OK);
  ck_assert_int_eq(valid, 0);
  ck_assert_int_eq(firas_planner_state_valid(p, sc.q0, NULL, &valid, NULL), FIRAS_OK);
  ck_assert_int_eq(valid, 1);
  firas_planner_destroy(p);
  firas_planner_destroy(NULL);
}
END_TEST

const firas_tcase_t firas_tcases[] = {
    {"planner", "paths", 60, NULL, NULL,
     {FIRAS_TEST(test_free_path), FIRAS_TEST(test_iteration_budget), FIRAS_TEST(test_free_path_ram), FIRAS_TEST(test_walled_in),
      FIRAS_TEST(test_deterministic)}},
    {"planner", "inputs", 30, NULL, NULL, {FIRAS_TEST(test_bad_inputs)}},
    {NULL}};
