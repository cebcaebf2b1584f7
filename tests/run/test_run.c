/* Judges a whole run from its lcm-logger file: what crossed the bus,
 * evaluated with the model. Usage: test_run SCENARIO RUN.lcmlog
 * [--energy-tol J] [--expect-limit JOINT] (see energy_never_increases and
 * joints_strictly_inside_limits) [--expect-replan 1] [--expect-no-path 1]
 * (replan_followed, no_path_and_held). */
#include "check_main.h"
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "firas/bus.h"
#include "firas/log.h"
#include "firas/metrics.h"
#include "run_fixture.h"

static const char *scenario_path, *log_path;
static double energy_tol = -1;
static const char *expect_limit;
static const char *expect_locked; /* --expect-locked OBJECT: the run of the
                                     execution level alone, held by OBJECT */
static int locked_short;          /* --expect-short OBJECT: locked as above,
                                     but held off a clear goal: short of it
                                     by more than its tolerance, less than
                                     5 cm (the goal-aware repulsion off) */
static int locked_inside;         /* --expect-locked-inside OBJECT: and the
                                     tool stalled within OBJECT's box */
static int expect_replan;         /* --expect-replan 1: a lock handed up,
                                     replanned, its via-points followed */
static int expect_no_path;        /* --expect-no-path 1: NO_PATH, the arm held */
RUN_FIXTURE_DEFINE(1)

START_TEST(log_is_complete)
{
  ck_assert_int_gt(m.num_states, 100);
  ck_assert_int_eq(lg->num_undecoded, 0);
  ck_assert_int_eq(m.first_tick, 0);
  ck_assert_msg(m.tick_gaps == 0, "%d ticks missing from the log", m.tick_gaps);
  /* One command per state, except the last state(s) before shutdown. */
  ck_assert_int_ge(lg->num_commands, m.num_states - 5);
}
END_TEST

static int object_index(const char *name)
{
  for (int i = 0; i < sc.num_objects; i++)
    if (!strcmp(sc.objects[i].name, name))
      return i;
  ck_abort_msg("no object \"%s\" in the scenario", name);
  return -1;
}

/* The tool at state k, world frame. */
static void tool_at(int k, double x[3])
{
  firas_fk(model, data, lg->states[k].q);
  firas_tool(model, data, x, NULL);
}

static double dist3(const double a[3], const double b[3])
{
  return sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
              (a[2] - b[2]) * (a[2] - b[2]));
}

/* --expect-locked OBJECT: the first op ends LOCKED, held by OBJECT, the tool
 * held short of the goal; --expect-locked-inside OBJECT: and within
 * OBJECT's box (its primitives, boxes without rotation: e.g. inside a U). */
static void locked_by(const char *name)
{
  int i = object_index(name);
  ck_assert_int_ge(m.num_ops, 1);
  const firas_op_metrics_t *o = &m.ops[0];
  const firas_action_status_t *st = o->last_status;
  ck_assert_int_eq(st->state, FIRAS_ACTION_STATUS_T_STATE_LOCKED);
  ck_assert_int_eq(st->reason, FIRAS_ACTION_STATUS_T_REASON_STALLED_UNRESOLVED);
  int held = 0;
  for (int k = 0; k < st->num_holding; k++)
    held |= st->holding[k] == i;
  ck_assert_msg(held, "the lock is not reported as held by \"%s\"", name);
  if (locked_short)
    ck_assert_msg(!o->reached && o->fig.final_distance > sc.plan[0].tolerance &&
                      o->fig.final_distance < 0.05,
                  "expected to end short of the goal (tolerance %.1f mm, < 50 mm), "
                  "ended %.1f mm from it", 1e3 * sc.plan[0].tolerance,
                  1e3 * o->fig.final_distance);
  else
    ck_assert_msg(!o->reached && o->fig.final_distance > 0.05,
                  "the execution level alone got %.1f mm from the goal",
                  1e3 * o->fig.final_distance);
  /* held: at rest or creeping (a lock is also no progress for a while) */
  ck_assert_double_lt(o->fig.final_speed, 5 * sc.plan[0].rest_speed);
  printf("locked by %s at [%.3f %.3f %.3f], %.1f mm from the goal\n", name,
         o->fig.end[0], o->fig.end[1], o->fig.end[2], 1e3 * o->fig.final_distance);
  if (!locked_inside)
    return;
  double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
  for (int p = 0; p < sc.objects[i].num_primitives; p++) {
    const firas_prim_spec_t *pr = &sc.objects[i].primitives[p];
    ck_assert(pr->type == FIRAS_PRIM_BOX && pr->pose.rpy[0] == 0 &&
              pr->pose.rpy[1] == 0 && pr->pose.rpy[2] == 0);
    for (int k = 0; k < 3; k++) {
      lo[k] = fmin(lo[k], pr->pose.xyz[k] - pr->size[k]);
      hi[k] = fmax(hi[k], pr->pose.xyz[k] + pr->size[k]);
    }
  }
  for (int k = 0; k < 3; k++)
    ck_assert_msg(o->fig.end[k] > lo[k] && o->fig.end[k] < hi[k],
                  "the tool stalled at [%.3f %.3f %.3f], outside \"%s\"'s box",
                  o->fig.end[0], o->fig.end[1], o->fig.end[2], name);
}

/* The last action (segment) carrying plan op j, or -1. */
static int last_action_of(int j)
{
  int last = -1;
  for (int i = 0; i < m.num_ops; i++)
    if (m.ops[i].plan_op == j)
      last = i;
  return last;
}

START_TEST(every_goal_reached_and_at_rest)
{
  if (expect_locked) {
    locked_by(expect_locked);
    return;
  }
  if (expect_no_path)
    return; /* no_path_and_held */
  /* With strategic (ACTION_STATUS in the log): per op, over its tasks, the
   * last action of each op (a retry or replan sends another); else one
   * task per op. The figures are the same, from ARM_STATE. */
  if (m.num_ops == 0)
    ck_assert_int_eq(m.num_tasks, sc.num_ops);
  for (int i = 0; i < sc.num_ops; i++) {
    int a = m.num_ops > 0 ? last_action_of(i) : i;
    ck_assert_msg(a >= 0, "no action carried op %d", i);
    const firas_task_metrics_t *t = m.num_ops > 0 ? &m.ops[a].fig : &m.tasks[i];
    const firas_plan_op_t *op = &sc.plan[i];
    if (m.num_ops > 0)
      ck_assert_int_eq(m.ops[a].last_status->state, FIRAS_ACTION_STATUS_T_STATE_DONE);
    for (int k = 0; k < 3; k++)
      ck_assert_double_eq(t->goal[k], op->goal[k]);
    ck_assert_msg(t->final_distance <= op->tolerance,
                  "task %d ends %.2f mm from its goal (tolerance %.2f mm)", i,
                  1e3 * t->final_distance, 1e3 * op->tolerance);
    ck_assert_msg(t->final_speed <= op->rest_speed, "task %d: tool still moving at %.4f m/s",
                  i, t->final_speed);
    ck_assert_msg(t->time_to_tolerance_s >= 0 && t->time_to_tolerance_s <= op->timeout_s,
                  "task %d: reached after %.3f s (timeout %.3f s)", i,
                  t->time_to_tolerance_s, op->timeout_s);
  }
}
END_TEST

START_TEST(plant_saw_no_fault)
{
  ck_assert_int_eq(m.watchdog_ticks, 0);
  ck_assert_int_eq(m.commands_dropped, 0);
}
END_TEST

START_TEST(commands_finite_and_within_effort)
{
  for (int i = 0; i < lg->num_commands; i++) {
    const firas_arm_command_t *c = &lg->commands[i];
    ck_assert_int_eq(c->num_joints, sc.num_joints);
    for (int j = 0; j < c->num_joints; j++) {
      ck_assert(isfinite(c->tau[j]));
      ck_assert_double_le(fabs(c->tau[j]), sc.joints[j].effort);
    }
  }
  ck_assert_double_le(m.max_effort_ratio, 1.0);
}
END_TEST

/* States [*first, *last) of op i's segment (with strategic). */
static void op_states(int i, int *first, int *last)
{
  int64_t from = m.ops[i].start_utime;
  int64_t to = i + 1 < m.num_ops ? m.ops[i + 1].start_utime : INT64_MAX;
  *first = *last = 0;
  while (*first < lg->num_states && lg->states[*first].utime < from)
    (*first)++;
  *last = *first;
  while (*last < lg->num_states && lg->states[*last].utime < to)
    (*last)++;
}

/* A PATH op's points are passed in order, each within its tolerance (the
 * tool from ARM_STATE). */
START_TEST(path_points_passed_in_order)
{
  for (int i = 0; i < m.num_ops; i++) {
    if (m.ops[i].plan_op < 0 || expect_locked)
      continue; /* an action outside the plan (the hold policy's) */
    const firas_plan_op_t *op = &sc.plan[m.ops[i].plan_op];
    if (op->op != FIRAS_OP_PATH)
      continue;
    int first, last, next = 0;
    op_states(i, &first, &last);
    for (int k = first; k < last && next < op->num_path; k++) {
      double x[3];
      tool_at(k, x);
      double tol = next == op->num_path - 1 ? op->tolerance : op->path_tolerance[next];
      if (dist3(x, op->path[next]) <= tol)
        next++;
    }
    ck_assert_msg(next == op->num_path, "op %d: path point %d [%.3f %.3f %.3f] never "
                  "passed (after the %d before it)", i, next, op->path[next][0],
                  op->path[next][1], op->path[next][2], next);
    printf("op %d: the %d path points passed in order\n", i, op->num_path);
  }
}
END_TEST

/* An op's attitude, once within its angle, stays within it (the tool
 * frame from ARM_STATE). */
START_TEST(attitude_kept)
{
  for (int i = 0; i < m.num_ops; i++) {
    if (m.ops[i].plan_op < 0)
      continue;
    const firas_attitude_spec_t *a = &sc.plan[m.ops[i].plan_op].attitude;
    if (a->kind == FIRAS_ATTITUDE_NONE)
      continue;
    int first, last, settled = 0;
    double worst = 0;
    op_states(i, &first, &last);
    for (int k = first; k < last; k++) {
      double R[9], err;
      firas_fk(model, data, lg->states[k].q);
      firas_link_pose(model, data, sc.num_joints - 1, R, NULL);
      if (a->kind == FIRAS_ATTITUDE_AXIS) {
        double c = 0;
        for (int r = 0; r < 3; r++)
          c += (R[3 * r] * a->tool_axis[0] + R[3 * r + 1] * a->tool_axis[1] +
                R[3 * r + 2] * a->tool_axis[2]) * a->direction[r];
        err = acos(fmax(-1, fmin(1, c)));
      } else {
        double Rd[9], tr = 0;
        firas_rpy_to_matrix(a->rpy, Rd);
        for (int k2 = 0; k2 < 9; k2++)
          tr += Rd[k2] * R[k2]; /* trace(Rd' R) */
        err = acos(fmax(-1, fmin(1, 0.5 * (tr - 1))));
      }
      if (err <= a->angle)
        settled = 1;
      else
        ck_assert_msg(!settled, "op %d: attitude %.2f deg off at tick %lld (allowed "
                      "%.2f deg)", i, err * 180 / M_PI, (long long)lg->states[k].tick,
                      a->angle * 180 / M_PI);
      if (settled)
        worst = fmax(worst, err);
    }
    ck_assert_msg(settled, "op %d: the attitude never came within its angle", i);
    printf("op %d: attitude within %.2f deg (allowed %.2f deg)\n", i,
           worst * 180 / M_PI, a->angle * 180 / M_PI);
  }
}
END_TEST

/* Every joint strictly inside its limits on every tick; or, with
 * --expect-limit NAME (a run without the barrier), that joint on its stop. */
START_TEST(joints_strictly_inside_limits)
{
  for (int j = 0; j < sc.num_joints; j++) {
    double margin = INFINITY;
    for (int k = 0; k < lg->num_states; k++) {
      const double q = lg->states[k].q[j];
      margin = fmin(margin, fmin(q - sc.joints[j].lower, sc.joints[j].upper - q));
    }
    if (expect_limit && !strcmp(expect_limit, sc.joints[j].name))
      ck_assert_msg(margin <= 1e-3, "joint %s never reached its limit (margin %g)",
                    sc.joints[j].name, margin);
    else
      ck_assert_msg(margin > 0, "joint %s reached its limit (margin %g)",
                    sc.joints[j].name, margin);
  }
}
END_TEST

/* The plant's own collision detection is the judge of avoidance. */
START_TEST(no_contact_ever)
{
  ck_assert_msg(m.contact_ticks == 0,
                "%d states with link-object contacts (deepest %.2f mm)", m.contact_ticks,
                1e3 * m.max_penetration);
  if (sc.num_objects > 0)
    ck_assert_msg(m.min_distance > 0, "a link touched an object: true distance %.2f mm",
                  1e3 * m.min_distance);
}
END_TEST

/* Lyapunov: without saturation T + V_a never increases. Semi-implicit Euler
 * at dt is not exactly energy-consistent; the tolerance per tick is relative
 * to the run's starting energy. */
START_TEST(energy_never_increases)
{
  /* T + V_a is the Lyapunov function of the closed loop of paper section I;
   * obstacles and barriers add their potentials to it (checked on the
   * control law itself in tests/execution/test_control_field.c). */
  if (sc.num_objects > 0 || sc.control.eta_q > 0) {
    printf("energy: T + V_a alone is not the Lyapunov function with obstacles or barriers\n");
    return;
  }
  for (int i = 0; i < m.num_tasks; i++) {
    const firas_task_metrics_t *t = &m.tasks[i];
    double tol = energy_tol >= 0 ? energy_tol : 1e-6 * t->energy_start;
    ck_assert_msg(t->max_energy_rise <= tol,
                  "task %d: T + V_a rose by %.3g J in one tick (tolerance %.3g J, H0 %.3g J)",
                  i, t->max_energy_rise, tol, t->energy_start);
  }
}
END_TEST

/* With decision (MISSION_STATUS in the log): its last word agrees with
 * the ground truth: an op it calls DONE ends within its tolerance (the
 * tool from ARM_STATE, its last action's segment), and the mission is
 * DONE only if every op is. */
START_TEST(mission_status_agrees)
{
  const firas_mission_status_t *ms = firas_log_mission(lg);
  if (!ms || m.num_ops == 0) {
    printf("mission: no MISSION_STATUS in the log\n");
    return;
  }
  ck_assert_int_eq(ms->num_ops, sc.num_ops);
  int all = 1;
  for (int j = 0; j < sc.num_ops; j++) {
    int a = last_action_of(j);
    int reached = a >= 0 && m.ops[a].reached;
    int done = ms->op_state[j] == FIRAS_MISSION_STATUS_T_OP_DONE;
    ck_assert_msg(!done || reached, "MISSION_STATUS says op %d DONE; the log's arm "
                  "ends %.1f mm from its goal", j + 1, a >= 0 ? 1e3 * m.ops[a].fig.final_distance : -1.0);
    all &= done;
  }
  ck_assert_int_eq(ms->outcome == FIRAS_MISSION_STATUS_T_OUTCOME_DONE, all);
  if (!expect_locked && !expect_no_path)
    ck_assert_msg(all, "mission %s, op %d failed: %s", firas_mission_outcome_name(ms->outcome),
                  ms->failed_op + 1, ms->detail);
  printf("mission: %s, %d replan(s), %d MISSION_STATUS messages\n",
         firas_mission_outcome_name(ms->outcome), (int)ms->replans, lg->num_mission_statuses);
}
END_TEST

/* --expect-replan: op 1's first action ended LOCKED after strategic's own
 * attempts; the next action of the op (id + 1) carries via-points, each
 * with a posture; the tool (ARM_STATE) passes near every via-point in
 * order within 5 cm in that action's segment; the goal is reached (above). */
START_TEST(replan_followed)
{
  if (!expect_replan)
    return;
  ck_assert_int_ge(m.num_ops, 2);
  const firas_op_metrics_t *o = &m.ops[0], *r = &m.ops[1];
  ck_assert_int_eq(o->last_status->state, FIRAS_ACTION_STATUS_T_STATE_LOCKED);
  ck_assert_int_ge(o->last_status->num_attempts, 1);
  ck_assert_int_eq(r->action_id, o->action_id + 1);
  ck_assert_int_eq(r->plan_op, o->plan_op);
  const firas_action_t *a = r->action;
  ck_assert_ptr_nonnull(a);
  ck_assert_int_ge(a->num_via, 1);
  for (int v = 0; v < a->num_via; v++)
    ck_assert_int_eq(a->via_has_posture[v], 1);
  int first, last, next = 0;
  double closest = INFINITY, worst = 0;
  op_states(1, &first, &last);
  for (int k = first; k < last && next < a->num_via; k++) {
    double x[3];
    tool_at(k, x);
    double d = dist3(x, a->via[next]);
    closest = fmin(closest, d);
    if (closest <= 0.05 && (d > closest || k + 1 == last)) {
      worst = fmax(worst, closest); /* within 5 cm and past its nearest */
      next++, closest = INFINITY;
    }
  }
  ck_assert_msg(next == a->num_via, "via-point %d of %d [%.3f %.3f %.3f] never passed "
                "within 5 cm (closest %.1f mm)", next + 1, a->num_via, a->via[next][0],
                a->via[next][1], a->via[next][2], 1e3 * closest);
  printf("replanned: %d unlocking attempts, then LOCKED; action %lld with %d via-points, "
         "each passed within %.1f mm\n", o->last_status->num_attempts,
         (long long)r->action_id, a->num_via, 1e3 * worst);
}
END_TEST

/* --expect-no-path: op 1 LOCKED, then NO_PATH in MISSION_STATUS, a HOLD
 * action (op 1's hold, id 1999) DONE HELD, during which the tool
 * (ARM_STATE) stays within 1 cm of where it was; the mission HELD. */
START_TEST(no_path_and_held)
{
  if (!expect_no_path)
    return;
  const firas_mission_status_t *ms = firas_log_mission(lg);
  ck_assert_ptr_nonnull(ms);
  ck_assert_int_eq(ms->outcome, FIRAS_MISSION_STATUS_T_OUTCOME_HELD);
  ck_assert_int_eq(ms->failed_op, 0);
  ck_assert_int_eq(ms->op_reason[0], FIRAS_MISSION_STATUS_T_REASON_NO_PATH);
  ck_assert_int_ge(ms->replans, 1);
  ck_assert_int_eq(m.ops[0].last_status->state, FIRAS_ACTION_STATUS_T_STATE_LOCKED);
  int h = m.num_ops - 1;
  ck_assert_int_eq(m.ops[h].action_id, 1999);
  ck_assert_int_eq(m.ops[h].action->op, FIRAS_ACTION_T_OP_HOLD);
  ck_assert_int_eq(m.ops[h].last_status->state, FIRAS_ACTION_STATUS_T_STATE_DONE);
  ck_assert_int_eq(m.ops[h].last_status->reason, FIRAS_ACTION_STATUS_T_REASON_HELD);
  int first, last;
  double x0[3], moved = 0;
  op_states(h, &first, &last);
  ck_assert_int_gt(last, first);
  tool_at(first, x0);
  for (int k = first; k < last; k++) {
    double x[3];
    tool_at(k, x);
    moved = fmax(moved, dist3(x, x0));
  }
  ck_assert_msg(moved < 0.01, "the held arm's tool moved %.1f mm", 1e3 * moved);
  printf("no path: NO_PATH after %d replan(s); held, the tool within %.2f mm\n",
         (int)ms->replans, 1e3 * moved);
}
END_TEST

int firas_test_args(int argc, char **argv, const char **only_case)
{
  (void)only_case;
  if (argc < 3) {
    fprintf(stderr, "usage: test_run SCENARIO RUN.lcmlog [--energy-tol J] [--expect-limit JOINT]\n"
                    "                [--expect-locked OBJECT | --expect-locked-inside OBJECT |\n"
                    "                 --expect-short OBJECT] [--expect-replan 1]\n"
                    "                [--expect-no-path 1]\n");
    return 2;
  }
  scenario_path = argv[1];
  log_path = argv[2];
  for (int i = 3; i + 1 < argc; i += 2)
    if (!strcmp(argv[i], "--energy-tol"))
      energy_tol = atof(argv[i + 1]);
    else if (!strcmp(argv[i], "--expect-limit"))
      expect_limit = argv[i + 1];
    else if (!strcmp(argv[i], "--expect-replan"))
      expect_replan = atoi(argv[i + 1]);
    else if (!strcmp(argv[i], "--expect-no-path"))
      expect_no_path = atoi(argv[i + 1]);
    else if (!strcmp(argv[i], "--expect-locked"))
      expect_locked = argv[i + 1];
    else if (!strcmp(argv[i], "--expect-short")) {
      expect_locked = argv[i + 1];
      locked_short = 1;
    } else if (!strcmp(argv[i], "--expect-locked-inside")) {
      expect_locked = argv[i + 1];
      locked_inside = 1;
    }
    else {
      fprintf(stderr, "test_run: unknown option %s\n", argv[i]);
      return 2;
    }
  return -1;
}

const firas_tcase_t firas_tcases[] = {
    {"run", "from_log", 60, setup, teardown,
     {FIRAS_TEST(log_is_complete), FIRAS_TEST(every_goal_reached_and_at_rest),
      FIRAS_TEST(plant_saw_no_fault), FIRAS_TEST(commands_finite_and_within_effort),
      FIRAS_TEST(joints_strictly_inside_limits), FIRAS_TEST(no_contact_ever),
      FIRAS_TEST(energy_never_increases), FIRAS_TEST(path_points_passed_in_order),
      FIRAS_TEST(attitude_kept), FIRAS_TEST(mission_status_agrees),
      FIRAS_TEST(replan_followed), FIRAS_TEST(no_path_and_held)}},
    {NULL}};
