/* The strategic level without a bus: its geometry (openings of voids), the
 * active set, the unlocking candidates, and the node driven through its
 * calls (tasks, locks, attempts, LOCKED, DONE, a restart's task_ids). */
#include "check_main.h"
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "active_set.h"
#include "firas/bus.h"
#include "firas/action.h"
#include "node_internal.h"
#include "unlock.h"

static firas_scenario_t sc;
static strat_world_t world;

/* Theta 4 with its PSPs (placed for theta4_enclosure's objects), its
 * objects replaced by the test's. */
static void load(void)
{
  char err[FIRAS_ERR_LEN];
  ck_assert_int_eq(firas_scenario_load(FIRAS_SCENARIO_DIR "/theta4_enclosure.json",
                                       &sc, err, sizeof err), FIRAS_OK);
  sc.num_objects = 0;
}

static firas_object_spec_t *add_box(const double c[3], const double h[3])
{
  firas_object_spec_t *o = &sc.objects[sc.num_objects++];
  memset(o, 0, sizeof *o);
  snprintf(o->name, sizeof o->name, "box%d", sc.num_objects - 1);
  o->num_primitives = 1;
  o->primitives[0].type = FIRAS_PRIM_BOX;
  memcpy(o->primitives[0].pose.xyz, c, 3 * sizeof *c);
  memcpy(o->primitives[0].size, h, 3 * sizeof *h);
  o->eta = 0.002;
  o->influence = 0.12;
  return o;
}

static void add_void(firas_object_spec_t *o, const double c[3], const double h[3])
{
  firas_prim_spec_t *v = &o->voids[o->num_voids++];
  memset(v, 0, sizeof *v);
  v->type = FIRAS_PRIM_BOX;
  memcpy(v->pose.xyz, c, 3 * sizeof *c);
  memcpy(v->size, h, 3 * sizeof *h);
}

START_TEST(opening_of_a_void)
{
  load();
  /* an open box: the void pokes out through the top face */
  firas_object_spec_t *o = add_box((double[]){0.9, 0, 0.3}, (double[]){0.2, 0.3, 0.15});
  add_void(o, (double[]){0.9, 0, 0.4}, (double[]){0.16, 0.26, 0.15});
  /* a closed one: the void inside */
  o = add_box((double[]){-0.9, 0, 0.3}, (double[]){0.2, 0.3, 0.15});
  add_void(o, (double[]){-0.9, 0, 0.3}, (double[]){0.16, 0.26, 0.1});
  ck_assert_int_eq(strat_world_build(&sc, &world), FIRAS_OK);
  const strat_opening_t *op = &world.opening[0][0];
  ck_assert_int_eq(op->found, 1);
  ck_assert_double_gt(op->normal[2], 0.99);
  ck_assert_double_eq_tol(op->centre[0], 0.9, 1e-3);
  ck_assert(op->centre[2] > 0.44 && op->centre[2] < 0.56);
  ck_assert_int_eq(world.opening[1][0].found, 0);
  /* the box around the true shape, and a point in the void */
  ck_assert_double_eq_tol(world.lo[0][0], 0.7, 1e-9);
  ck_assert_double_eq_tol(world.hi[0][2], 0.45, 1e-9);
  ck_assert_int_eq(strat_void_containing(&world, 0, (double[]){0.9, 0, 0.35}), 0);
  ck_assert_int_eq(strat_void_containing(&world, 0, (double[]){0.9, 0, 0.7}), -1);
}
END_TEST

static firas_model_t *model;
static firas_data_t *data;

static void arm_at(const double *q, firas_capsule_t caps[FIRAS_MAX_JOINTS],
                   double tool[3])
{
  if (!model) {
    ck_assert_int_eq(firas_model_create(&sc, &model), FIRAS_OK);
    ck_assert_int_eq(firas_data_create(model, &data), FIRAS_OK);
  }
  ck_assert_int_eq(firas_fk(model, data, q), FIRAS_OK);
  strat_arm_capsules(model, data, &sc, caps);
  firas_tool(model, data, tool, NULL);
}

START_TEST(active_set_selects_and_keeps)
{
  load();
  add_box((double[]){-1.5, 0, -1.5}, (double[]){0.05, 0.05, 0.05}); /* far */
  add_box((double[]){0.9, 0, 0.3}, (double[]){0.05, 0.05, 0.05});   /* on the route */
  add_box((double[]){0.45, 0, 0.3}, (double[]){0.05, 0.2, 0.05});   /* beside link 0 */
  ck_assert_int_eq(strat_world_build(&sc, &world), FIRAS_OK);
  firas_capsule_t caps[FIRAS_MAX_JOINTS];
  double tool[3], route[1][3] = {{0.9, 0, 0.1}};
  arm_at(sc.q0, caps, tool);
  int use_voids[FIRAS_MAX_OBJECTS] = {0};
  strat_active_t a;
  memset(&a, 0, sizeof a);
  ck_assert_int_eq(strat_active_update(&world, &sc, caps, tool,
                                       (const double(*)[3])route, 1, use_voids,
                                       0.15, 0, &a), 1);
  ck_assert_int_eq(a.object[0], 0);
  ck_assert_int_eq(a.object[1], 1);
  ck_assert_int_eq(a.link[sc.num_joints - 1], 1); /* by the route */
  /* the third: in when some link is within influence + margin of it */
  double c2 = INFINITY;
  for (int l = 0; l < sc.num_joints; l++)
    c2 = fmin(c2, strat_capsule_clearance(&caps[l], &world.solid[2]));
  ck_assert_int_eq(a.object[2], c2 <= 0.12 + 0.15);
  /* unchanged inputs: no change */
  ck_assert_int_eq(strat_active_update(&world, &sc, caps, tool,
                                       (const double(*)[3])route, 1, use_voids,
                                       0.15, 0, &a), 0);
  /* without a route nothing is near the tool's object: it leaves */
  ck_assert_int_eq(strat_active_update(&world, &sc, caps, tool, NULL, 0,
                                       use_voids, 0.15, 0, &a), 1);
  ck_assert_int_eq(a.object[1], 0);
  /* full: every object and every link */
  strat_active_update(&world, &sc, caps, tool, NULL, 0, use_voids, 0.15, 1, &a);
  ck_assert_int_eq(a.num_objects, 3);
  ck_assert_int_eq(a.num_links, sc.num_joints);
}
END_TEST

START_TEST(active_set_hysteresis)
{
  load();
  firas_capsule_t caps[FIRAS_MAX_JOINTS];
  double tool[3];
  arm_at(sc.q0, caps, tool);
  /* a small box straight above the tool, 0.3 m away: within 0.12 + 0.2 */
  add_box((double[]){tool[0], 0, tool[2] + 0.3 + 0.05}, (double[]){0.05, 0.2, 0.05});
  ck_assert_int_eq(strat_world_build(&sc, &world), FIRAS_OK);
  int use_voids[FIRAS_MAX_OBJECTS] = {0};
  strat_active_t a;
  memset(&a, 0, sizeof a);
  strat_active_update(&world, &sc, caps, tool, NULL, 0, use_voids, 0.2, 0, &a);
  ck_assert_int_eq(a.object[0], 1);
  /* a margin of 0.12 would not let it in (0.3 > 0.24), but keeps it (0.3 <= 0.3) */
  ck_assert_int_eq(strat_active_update(&world, &sc, caps, tool, NULL, 0,
                                       use_voids, 0.12, 0, &a), 0);
  ck_assert_int_eq(a.object[0], 1);
  memset(&a, 0, sizeof a);
  strat_active_update(&world, &sc, caps, tool, NULL, 0, use_voids, 0.12, 0, &a);
  ck_assert_int_eq(a.object[0], 0);
}
END_TEST

/* The evolving world: WORLD moves the geometry (boxes, ball, openings,
 * clearances), an absent object is never active, a moving one enters
 * earlier by what it travels before the next selection. */
START_TEST(active_set_follows_the_world)
{
  load();
  firas_capsule_t caps[FIRAS_MAX_JOINTS];
  double tool[3];
  arm_at(sc.q0, caps, tool);
  /* 0.5 m above the tool: out of the set (0.12 + 0.15 < 0.5) */
  add_box((double[]){tool[0], 0, tool[2] + 0.5 + 0.05}, (double[]){0.05, 0.2, 0.05});
  ck_assert_int_eq(strat_world_build(&sc, &world), FIRAS_OK);
  int use_voids[FIRAS_MAX_OBJECTS] = {0};
  strat_active_t a;
  memset(&a, 0, sizeof a);
  strat_active_update(&world, &sc, caps, tool, NULL, 0, use_voids, 0.15, 0, &a);
  ck_assert_int_eq(a.object[0], 0);
  const double c0 = world.centre[0][2], clear0 = strat_capsule_clearance(&caps[3], &world.solid[0]);
  /* moved 0.3 m down: in */
  static firas_object_poses_t p;
  memset(&p, 0, sizeof p);
  p.num_objects = 1;
  p.present[0] = 1;
  p.quaternion[0][0] = 1;
  p.displacement[0][2] = -0.3;
  ck_assert_int_eq(strat_world_move(&world, &p, 0.1), 0);
  ck_assert_double_eq_tol(world.centre[0][2], c0 - 0.3, 1e-12);
  ck_assert_double_eq_tol(strat_capsule_clearance(&caps[3], &world.solid[0]), clear0 - 0.3, 1e-3);
  ck_assert_int_eq(strat_active_update(&world, &sc, caps, tool, NULL, 0, use_voids, 0.15, 0, &a), 1);
  ck_assert_int_eq(a.object[0], 1);
  /* gone: never active */
  p.present[0] = 0;
  ck_assert_int_eq(strat_world_move(&world, &p, 0.1), 1);
  ck_assert_int_eq(strat_active_update(&world, &sc, caps, tool, NULL, 0, use_voids, 0.15, 0, &a), 1);
  ck_assert_int_eq(a.object[0], 0);
  /* back where it was at first, present, still: out; coming down at 2 m/s
   * over a 0.15 s horizon (0.3 m of travel): in */
  p.present[0] = 1;
  p.displacement[0][2] = 0;
  ck_assert_int_eq(strat_world_move(&world, &p, 0.15), 1);
  ck_assert_double_eq_tol(world.centre[0][2], c0, 1e-12);
  strat_active_update(&world, &sc, caps, tool, NULL, 0, use_voids, 0.15, 0, &a);
  ck_assert_int_eq(a.object[0], 0);
  p.velocity[0][2] = -2.0;
  strat_world_move(&world, &p, 0.15);
  ck_assert_double_eq_tol(world.travel[0], 0.3, 1e-12);
  strat_active_update(&world, &sc, caps, tool, NULL, 0, use_voids, 0.15, 0, &a);
  ck_assert_int_eq(a.object[0], 1);
  /* a count that is not the scenario's: nothing done */
  p.num_objects = 2;
  p.displacement[0][2] = -1;
  ck_assert_int_eq(strat_world_move(&world, &p, 0.15), 0);
  ck_assert_double_eq_tol(world.centre[0][2], c0, 1e-12);
}
END_TEST

START_TEST(unlock_plans_for_a_wall)
{
  load();
  add_box((double[]){0.9, 0, 0.5}, (double[]){0.2, 0.3, 0.02}); /* a plate */
  ck_assert_int_eq(strat_world_build(&sc, &world), FIRAS_OK);
  firas_capsule_t caps[FIRAS_MAX_JOINTS];
  double tool[3];
  arm_at(sc.q0, caps, tool);
  strat_lock_t lk = {.tool = {0.9, 0, 0.66}, .goal = {0.9, 0, 0.25},
                     .object = 0, .normal = {0, 0, 1}, .clearance = 0.165,
                     .reach = 1.2, .tool_radius = 0.025};
  strat_cluster_box(&world, 0, 0.33, lk.lo, lk.hi);
  ck_assert_int_eq(firas_tool_plane(model, data, &lk.planar, lk.plane_normal), FIRAS_OK);
  ck_assert_int_eq(lk.planar, 1);
  ck_assert_double_gt(fabs(lk.plane_normal[1]), 0.999);
  strat_plan_t p[STRAT_MAX_PLANS];
  const double kp[3] = {60, 60, 60};
  int n = strat_unlock_plans(&world, &lk, kp, 2, p, STRAT_MAX_PLANS);
  ck_assert_int_ge(n, 2);
  /* the paper's order: gain weighting first (z, the push, weakened) */
  ck_assert_int_eq(p[0].kind, FIRAS_UNLOCK_ATTEMPT_T_KIND_GAIN_WEIGHTING);
  ck_assert(p[0].kp[2] < kp[2] && p[0].kp[0] > kp[0]);
  int ip = 0;
  for (int i = 0; i < n; i++) {
    if (p[i].kind != FIRAS_UNLOCK_ATTEMPT_T_KIND_INTERMEDIATE_POINT)
      continue;
    ip++;
    ck_assert_int_eq(p[i].object, 0);
    for (int k = 0; k < p[i].num_points; k++) {
      const double *x = p[i].points[k];
      ck_assert_double_eq_tol(x[1], 0, 1e-12); /* in the arm's plane */
      ck_assert_double_gt(firas_object_distance(&world.solid[0], x, NULL), 0.1);
      ck_assert_double_le(hypot(x[0], x[2]), lk.reach);
    }
    /* around the near end of the plate (x < 0.7), not the far one */
    ck_assert_double_lt(p[i].points[p[i].num_points - 1][0], 0.7);
  }
  ck_assert_int_eq(ip, 1); /* the far side is out of reach */
}
END_TEST

START_TEST(unlock_goes_round_a_cluster)
{
  load();
  add_box((double[]){0.9, 0, 0.5}, (double[]){0.1, 0.3, 0.02});
  add_box((double[]){0.62, 0, 0.5}, (double[]){0.1, 0.3, 0.02}); /* 8 cm apart */
  add_box((double[]){-0.8, 0, 0.5}, (double[]){0.1, 0.3, 0.02}); /* far */
  ck_assert_int_eq(strat_world_build(&sc, &world), FIRAS_OK);
  double lo[3], hi[3];
  strat_cluster_box(&world, 0, 0.33, lo, hi);
  ck_assert_double_eq_tol(lo[0], 0.52, 1e-9);
  ck_assert_double_eq_tol(hi[0], 1.0, 1e-9);
  strat_cluster_box(&world, 0, 0.05, lo, hi); /* a gap the tool can pass */
  ck_assert_double_eq_tol(lo[0], 0.8, 1e-9);
  firas_capsule_t caps[FIRAS_MAX_JOINTS];
  double tool[3];
  arm_at(sc.q0, caps, tool);
  strat_lock_t lk = {.tool = {0.9, 0, 0.66}, .goal = {0.9, 0, 0.25},
                     .object = 0, .normal = {0, 0, 1}, .clearance = 0.165,
                     .reach = 1.2, .tool_radius = 0.025};
  strat_cluster_box(&world, 0, 0.33, lk.lo, lk.hi);
  ck_assert_int_eq(firas_tool_plane(model, data, &lk.planar, lk.plane_normal), FIRAS_OK);
  strat_plan_t p[STRAT_MAX_PLANS];
  int n = strat_unlock_plans(&world, &lk, (double[]){60, 60, 60}, 0, p, STRAT_MAX_PLANS);
  ck_assert_int_ge(n, 1);
  for (int i = 0; i < n; i++) {
    ck_assert_int_eq(p[i].kind, FIRAS_UNLOCK_ATTEMPT_T_KIND_INTERMEDIATE_POINT);
    /* round the pair's near end, not into the gap between them */
    ck_assert_double_lt(p[i].points[p[i].num_points - 1][0], 0.52 - 0.1);
  }
}
END_TEST

/* ---- the node ------------------------------------------------------------ */

static strategic_node_t *nd;
static int64_t wall;

static void state(int64_t utime)
{
  firas_arm_state_fixed_t s;
  memset(&s, 0, sizeof s);
  s.utime = utime;
  s.tick = utime / 1000;
  s.num_joints = sc.num_joints;
  memcpy(s.q, sc.q0, sc.num_joints * sizeof *s.q);
  strategic_on_state(nd, &s);
}

static int poll_at(int64_t utime)
{
  state(utime);
  wall += 10000000;
  return strategic_poll(nd, wall, 0);
}

static void exec_status(int64_t utime, int8_t st, double clearance)
{
  const firas_exec_task_t *t = strategic_task(nd);
  double cl[FIRAS_MAX_OBJECTS];
  int32_t psp[FIRAS_MAX_OBJECTS];
  for (int i = 0; i < t->num_objects; i++) {
    cl[i] = clearance;
    psp[i] = 0;
  }
  firas_exec_status_t m = {.utime = utime, .task_id = t->task_id, .state = st,
                           .distance = 0.3, .num_objects = t->num_objects,
                           .clearance = cl, .closest_psp = psp};
  strategic_on_exec_status(nd, &m);
}

static void node(const strategic_options_t *opt)
{
  strategic_node_destroy(nd);
  nd = NULL;
  ck_assert_int_eq(strategic_node_create(&sc, opt, NULL, &nd), FIRAS_OK);
  wall = 0;
}

static firas_plan_op_t move_op(const double goal[3])
{
  firas_plan_op_t op;
  memset(&op, 0, sizeof op);
  op.op = FIRAS_OP_MOVE;
  memcpy(op.goal, goal, sizeof op.goal);
  op.tolerance = 0.005;
  op.rest_speed = 0.01;
  op.timeout_s = 60;
  op.unlock_attempts = 3;
  op.unlock_time_s = 30;
  return op;
}

START_TEST(node_locks_after_its_attempts)
{
  load();
  add_box((double[]){0.9, 0, 0.5}, (double[]){0.2, 0.3, 0.02});
  node(NULL);
  nd->action_id = 1;
  firas_plan_op_t op = move_op((double[]){0.9, 0, 0.25});
  strat_action_start(nd, &op);
  int send = poll_at(1000);
  ck_assert(send & STRATEGIC_SEND_TASK);
  ck_assert(send & STRATEGIC_SEND_STATUS);
  const firas_exec_task_t *t = strategic_task(nd);
  ck_assert_int_eq(t->task_id, 1);
  ck_assert_double_eq(t->goal[2], 0.25);
  ck_assert_int_eq(t->num_objects, 1); /* the plate is on the route */
  ck_assert_int_gt(t->num_psps, 0);
  ck_assert_double_gt(sc.control.goal_radius, 0);
  ck_assert_double_eq(t->goal_radius, sc.control.goal_radius); /* aims at the goal */
  ck_assert_int_eq(strategic_status(nd)->state, FIRAS_ACTION_STATUS_T_STATE_RUNNING);
  int64_t u = 1000;
  int seen_gain = 0, seen_point = 0;
  for (int k = 0; k < 10 && nd->running; k++) {
    u += 500000;
    exec_status(u, FIRAS_EXEC_STATUS_T_STALLED, 0.05);
    poll_at(u);
    if (nd->running) {
      ck_assert_int_eq(strategic_status(nd)->state,
                       FIRAS_ACTION_STATUS_T_STATE_UNLOCKING);
      const firas_unlock_attempt_t *a = &nd->attempts[nd->num_attempts - 1];
      seen_gain |= a->kind == FIRAS_UNLOCK_ATTEMPT_T_KIND_GAIN_WEIGHTING;
      seen_point |= a->kind == FIRAS_UNLOCK_ATTEMPT_T_KIND_INTERMEDIATE_POINT;
      /* the task carries what the attempt tries */
      ck_assert(memcmp(strategic_task(nd)->kp, a->kp, sizeof a->kp) == 0);
      /* the goal-aware repulsion only round the goal itself, never round
       * a detour point (gain weighting aims at the goal) */
      ck_assert_double_eq(strategic_task(nd)->goal_radius,
                          a->kind == FIRAS_UNLOCK_ATTEMPT_T_KIND_INTERMEDIATE_POINT
                              ? 0
                              : sc.control.goal_radius);
    }
  }
  ck_assert(seen_gain && seen_point);
  const firas_action_status_t *s = strategic_status(nd);
  ck_assert_int_eq(s->state, FIRAS_ACTION_STATUS_T_STATE_LOCKED);
  ck_assert_int_eq(s->reason, FIRAS_ACTION_STATUS_T_REASON_STALLED_UNRESOLVED);
  ck_assert_int_eq(s->num_attempts, 3); /* the budget */
  for (int i = 0; i < s->num_attempts; i++)
    ck_assert_int_ne(s->attempts[i].outcome, FIRAS_UNLOCK_ATTEMPT_T_OUTCOME_RUNNING);
  ck_assert_int_eq(s->num_holding, 1);
  ck_assert_int_eq(s->holding[0], 0);
  ck_assert_int_eq(s->num_joints, sc.num_joints);
  ck_assert_ptr_nonnull(strstr(s->detail, "after 3 unlocking attempt"));
}
END_TEST

/* Within goal_radius of the goal, execution's STALLED is no lock while
 * the no-progress window runs (the goal-aware final approach creeps,
 * docs/goal_near_objects.md); with goal_radius 0 it is one at once; and
 * no progress for the window is a lock either way. */
START_TEST(node_lets_the_goal_aware_approach_creep)
{
  for (int on = 0; on < 2; on++) {
    load();
    add_box((double[]){0.2, 0, 1.6}, (double[]){0.05, 0.1, 0.05});
    sc.control.goal_radius = on ? 0.1 : 0;
    node(NULL);
    state(1000);
    double tool[3];
    firas_fk(nd->model, nd->data, sc.q0);
    firas_tool(nd->model, nd->data, tool, NULL);
    nd->action_id = 1;
    firas_plan_op_t op = move_op((double[]){tool[0] - 0.05, tool[1], tool[2]});
    strat_action_start(nd, &op);
    poll_at(1000);
    ck_assert_double_eq(strategic_task(nd)->goal_radius, sc.control.goal_radius);
    int64_t u = 1000;
    for (int k = 0; k < 3; k++) { /* 1.5 s of STALLED at the same place */
      u += 500000;
      exec_status(u, FIRAS_EXEC_STATUS_T_STALLED, 0.05);
      poll_at(u);
    }
    if (on)
      ck_assert_int_eq(strategic_status(nd)->state, FIRAS_ACTION_STATUS_T_STATE_RUNNING);
    else /* a lock at once: unlocking, or LOCKED when nothing is left to try */
      ck_assert_int_ne(strategic_status(nd)->state, FIRAS_ACTION_STATUS_T_STATE_RUNNING);
    for (int k = 0; k < 3; k++) { /* past the 2 s window without progress */
      u += 500000;
      exec_status(u, FIRAS_EXEC_STATUS_T_STALLED, 0.05);
      poll_at(u);
    }
    ck_assert_int_ne(strategic_status(nd)->state, FIRAS_ACTION_STATUS_T_STATE_RUNNING);
  }
}
END_TEST

START_TEST(node_done_no_unlock_and_resync)
{
  load();
  add_box((double[]){0.9, 0, 0.5}, (double[]){0.2, 0.3, 0.02});
  strategic_options_t opt = strategic_options_default();
  opt.unlock = 0;
  node(&opt);
  /* a previous strategic level's task 41 is in force in execution: ours
   * start at 1 all the same (ids are per instance, exec_task_t.lcm) */
  firas_exec_status_t old = {.utime = 500, .task_id = 41,
                             .state = FIRAS_EXEC_STATUS_T_MOVING};
  strategic_on_exec_status(nd, &old);
  nd->action_id = 3;
  firas_plan_op_t op = move_op((double[]){0.9, 0, 0.25});
  strat_action_start(nd, &op);
  poll_at(1000);
  ck_assert_int_eq(strategic_task(nd)->task_id, 1);
  ck_assert_int_eq(strategic_task(nd)->instance_id, strategic_instance_id(nd));
  exec_status(2000, FIRAS_EXEC_STATUS_T_STALLED, 0.05);
  poll_at(2000);
  ck_assert_int_eq(strategic_status(nd)->state, FIRAS_ACTION_STATUS_T_STATE_LOCKED);
  ck_assert_int_eq(strategic_status(nd)->num_attempts, 0);
  ck_assert_ptr_nonnull(strstr(strategic_status(nd)->detail, "unlocking is off"));

  node(NULL);
  nd->action_id = 1;
  strat_action_start(nd, &op);
  poll_at(1000);
  exec_status(3000, FIRAS_EXEC_STATUS_T_REACHED, 1.0);
  poll_at(3000);
  ck_assert_int_eq(strategic_status(nd)->state, FIRAS_ACTION_STATUS_T_STATE_DONE);
  ck_assert_int_eq(strategic_status(nd)->reason, FIRAS_ACTION_STATUS_T_REASON_GOAL_REACHED);
  /* the status is republished every status_wall_s, not before */
  ck_assert_int_eq(strategic_poll(nd, wall + 1, 0) & STRATEGIC_SEND_STATUS, 0);
  ck_assert(strategic_poll(nd, wall + 300000000, 0) & STRATEGIC_SEND_STATUS);
}
END_TEST

/* A hold longer than the lock window (2 s) at the goal is no lock: the
 * tool stays put because it is there (a soak's 150 s hold was LOCKED). */
START_TEST(node_holds_past_the_lock_window)
{
  load();
  node(NULL);
  state(1000);
  double tool[3];
  firas_fk(nd->model, nd->data, sc.q0);
  firas_tool(nd->model, nd->data, tool, NULL);
  nd->action_id = 1;
  firas_plan_op_t op = move_op(tool);
  op.op = FIRAS_OP_HOLD;
  op.hold_s = 20;
  op.timeout_s = 40;
  strat_action_start(nd, &op);
  poll_at(1000);
  for (int64_t u = 1000; u < 8000000; u += 250000) {
    exec_status(u, FIRAS_EXEC_STATUS_T_MOVING, 1.0);
    poll_at(u);
  }
  ck_assert_int_eq(strategic_status(nd)->state, FIRAS_ACTION_STATUS_T_STATE_RUNNING);
}
END_TEST

START_TEST(node_timeout_silent_fault)
{
  load();
  node(NULL);
  nd->action_id = 1;
  firas_plan_op_t op = move_op((double[]){0.9, 0, 0.25});
  op.timeout_s = 1;
  strat_action_start(nd, &op);
  poll_at(1000);
  exec_status(1000, FIRAS_EXEC_STATUS_T_MOVING, 1.0);
  poll_at(1100000);
  ck_assert_int_eq(strategic_status(nd)->reason, FIRAS_ACTION_STATUS_T_REASON_TIMEOUT);

  node(NULL);
  nd->action_id = 1;
  op.timeout_s = 60;
  strat_action_start(nd, &op);
  poll_at(1000);
  wall += 3000000000LL; /* 3 s of wall time without a status */
  poll_at(2000);
  ck_assert_int_eq(strategic_status(nd)->reason,
                   FIRAS_ACTION_STATUS_T_REASON_EXECUTION_SILENT);

  node(NULL);
  nd->action_id = 1;
  strat_action_start(nd, &op);
  poll_at(1000);
  exec_status(1000, FIRAS_EXEC_STATUS_T_FAULT, 1.0);
  poll_at(1000);
  ck_assert_int_eq(strategic_status(nd)->state, FIRAS_ACTION_STATUS_T_STATE_RUNNING);
  exec_status(600000, FIRAS_EXEC_STATUS_T_FAULT, 1.0);
  poll_at(600000);
  ck_assert_int_eq(strategic_status(nd)->reason, FIRAS_ACTION_STATUS_T_REASON_PLANT_FAULT);
  strategic_node_destroy(nd);
  nd = NULL;
}
END_TEST

START_TEST(node_refuses_an_attitude_the_arm_cannot_hold)
{
  load();
  node(NULL);
  nd->action_id = 1;
  firas_plan_op_t op = move_op((double[]){0.9, 0, 0.25});
  op.attitude.kind = FIRAS_ATTITUDE_FRAME; /* Theta 4 is planar */
  op.attitude.angle = 0.1;
  op.attitude.gain = 5;
  strat_action_start(nd, &op);
  int send = poll_at(1000);
  ck_assert_int_eq(send & STRATEGIC_SEND_TASK, 0);
  const firas_action_status_t *s = strategic_status(nd);
  ck_assert_int_eq(s->state, FIRAS_ACTION_STATUS_T_STATE_FAILED);
  ck_assert_int_eq(s->reason, FIRAS_ACTION_STATUS_T_REASON_BAD_ACTION);
  ck_assert_ptr_nonnull(strstr(s->detail, "FRAME"));
  /* an axis in its plane it can hold */
  node(NULL);
  nd->action_id = 1;
  op.attitude.kind = FIRAS_ATTITUDE_AXIS;
  memcpy(op.attitude.tool_axis, (double[]){0, 0, 1}, 3 * sizeof(double));
  memcpy(op.attitude.direction, (double[]){1, 0, 0}, 3 * sizeof(double));
  strat_action_start(nd, &op);
  ck_assert(poll_at(1000) & STRATEGIC_SEND_TASK);
  ck_assert_int_eq(strategic_task(nd)->attitude, FIRAS_EXEC_TASK_T_ATTITUDE_AXIS);
  ck_assert_double_eq(strategic_task(nd)->attitude_gain, 5);
  ck_assert_int_eq(strategic_status(nd)->state, FIRAS_ACTION_STATUS_T_STATE_RUNNING);
}
END_TEST

/* An ACTION of decision instance `from`, action `id`, run `run`. */
static void action_from(int64_t from, int64_t id, int64_t run)
{
  firas_plan_op_t op = move_op((double[]){0.9, 0, 0.25});
  firas_action_t a;
  static firas_action_storage_t st;
  memset(&a, 0, sizeof a);
  ck_assert_int_eq(firas_action_from_op(&op, id, sc.num_joints, &st, &a), FIRAS_OK);
  a.instance_id = from, a.run_id = run;
  strategic_on_action(nd, &a);
}

/* The binding one level up (node.h): the first decision instance holds
 * strategic; another's ACTION is dropped and counted while the holder is
 * live, and takes over (its ids from 1) after the holder's silence; an
 * ACTION or EXEC_STATUS of another run is dropped and counted; EXEC_STATUS
 * naming another strategic as holder is no word on our task, and for
 * STRAT_REFUSED_NS it ends the action NOT_IN_CONTROL. */
START_TEST(node_binding_one_level_up)
{
  load();
  node(NULL);
  const int64_t run = 0x99, me = strategic_instance_id(nd);
  firas_arm_state_fixed_t s;
  memset(&s, 0, sizeof s);
  s.utime = 1000, s.num_joints = sc.num_joints, s.run_id = run;
  memcpy(s.q, sc.q0, sc.num_joints * sizeof *s.q);
  strategic_on_state(nd, &s); /* the plant followed: run */
  action_from(0xd1, 5, run);
  ck_assert_int_eq(nd->action_id, 5);
  poll_at(1000);
  ck_assert_int_eq(strategic_task(nd)->run_id, run);
  ck_assert_int_eq(strategic_status(nd)->action_holder_id, 0xd1);
  ck_assert_int_eq(strategic_status(nd)->instance_id, me);
  action_from(0xd2, 900, run); /* a second decision: refused, whatever its id */
  ck_assert_int_eq(nd->action_id, 5);
  action_from(0xd1, 6, run + 1); /* the holder's id, a replayed run */
  ck_assert_int_eq(nd->action_id, 5);
  firas_exec_status_t old = {.utime = 900, .task_id = strategic_task(nd)->task_id,
                             .state = FIRAS_EXEC_STATUS_T_REACHED, .run_id = run + 1};
  strategic_on_exec_status(nd, &old); /* a replayed REACHED: no word */
  ck_assert_int_eq(nd->exec_fresh, 0);
  wall += 300000000; /* a status is due */
  poll_at(2000);
  ck_assert_int_eq(strategic_status(nd)->foreign_messages, 3);
  ck_assert_int_eq(strategic_status(nd)->state, FIRAS_ACTION_STATUS_T_STATE_RUNNING);
  /* execution names another strategic: refused, then NOT_IN_CONTROL */
  firas_exec_status_t other = {.utime = 2000, .task_id = strategic_task(nd)->task_id,
                               .state = FIRAS_EXEC_STATUS_T_REACHED, .run_id = run,
                               .task_holder_id = me + 1};
  strategic_on_exec_status(nd, &other);
  ck_assert_int_eq(nd->exec_fresh, 0);
  for (int k = 0; k < 30 && nd->running; k++) {
    wall += 100000000; /* 0.1 s */
    strategic_on_exec_status(nd, &other);
    state(3000 + k);
    strategic_poll(nd, wall, 0);
  }
  ck_assert_int_eq(strategic_status(nd)->state, FIRAS_ACTION_STATUS_T_STATE_FAILED);
  ck_assert_int_eq(strategic_status(nd)->reason, FIRAS_ACTION_STATUS_T_REASON_NOT_IN_CONTROL);
  ck_assert_ptr_nonnull(strstr(strategic_status(nd)->detail, "not in control"));
  /* the holder silent past the silence time: 0xd2 takes over from id 1 */
  wall += FIRAS_HOLDER_SILENT_NS + 1;
  strategic_poll(nd, wall, 0);
  action_from(0xd2, 1, run);
  ck_assert_int_eq(nd->action_id, 1);
  ck_assert(nd->running);
  poll_at(4000);
  ck_assert_int_eq(strategic_status(nd)->action_holder_id, 0xd2);
  ck_assert_int_eq(strategic_status(nd)->state, FIRAS_ACTION_STATUS_T_STATE_RUNNING);
}
END_TEST

const firas_tcase_t firas_tcases[] = {
    {"geometry", "geometry", 60, NULL, NULL,
     {FIRAS_TEST(opening_of_a_void), FIRAS_TEST(active_set_selects_and_keeps),
      FIRAS_TEST(active_set_hysteresis), FIRAS_TEST(active_set_follows_the_world), FIRAS_TEST(unlock_plans_for_a_wall),
      FIRAS_TEST(unlock_goes_round_a_cluster)}},
    {"node", "node", 60, NULL, NULL,
     {FIRAS_TEST(node_locks_after_its_attempts),
      FIRAS_TEST(node_lets_the_goal_aware_approach_creep),
      FIRAS_TEST(node_done_no_unlock_and_resync),
      FIRAS_TEST(node_timeout_silent_fault),
      FIRAS_TEST(node_holds_past_the_lock_window),
      FIRAS_TEST(node_refuses_an_attitude_the_arm_cannot_hold),
      FIRAS_TEST(node_binding_one_level_up)}},
    {NULL}};
