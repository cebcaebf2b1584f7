/* firas-decision's logic without a bus (decision/mission_node.c), driven
 * with synthetic ACTION_STATUS messages and a stand-in replanner: the
 * actions it sends (ids, op contents, utime, publication cadence),
 * acknowledgement, DONE, LOCKED (a replan, NO_PATH), FAILED (a resend,
 * never), the retry budget, the failure policies (stop, skip, hold),
 * MISSION_STATUS, the journal a restart resumes from, silence, stale
 * action_ids, the wall timeout, a signal; judged from the actions and
 * statuses it hands out and the lines it writes. */
#include "check_main.h"
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include "firas/action.h"
#include "firas/bus.h"
#include "firas_unlock_attempt_t.h"
#include "mission_node.h"

#ifndef FIRAS_TEST_DATA_DIR
#error "FIRAS_TEST_DATA_DIR must name tests/data"
#endif

#define MS 1000000LL /* ns */

static firas_scenario_t sc; /* plan_ops.json: move (attitude, via), path, hold */
static char g_out[4096], g_log[4096];
static FILE *out, *lg;

/* The stand-in planner: `g_plan` as its answer, the calls counted. */
static replan_result_t g_plan;
static int g_replans;
static double g_replan_q0, g_replan_goal[3];
static firas_status_t fake_replan(void *user, const double *q, const double goal[3],
                                  replan_result_t *r)
{
  ck_assert_ptr_eq(user, &g_plan);
  g_replans++;
  g_replan_q0 = q[0];
  memcpy(g_replan_goal, goal, sizeof g_replan_goal);
  *r = g_plan;
  return FIRAS_OK;
}

static void load(void)
{
  char err[FIRAS_ERR_LEN];
  ck_assert_msg(firas_scenario_load(FIRAS_TEST_DATA_DIR "/plan_ops.json", &sc, err,
                                    sizeof err) == FIRAS_OK, "%s", err);
}

static mission_node_t *create(double wall_timeout_s, const char *journal)
{
  memset(g_out, 0, sizeof g_out);
  memset(g_log, 0, sizeof g_log);
  out = fmemopen(g_out, sizeof g_out, "w");
  lg = fmemopen(g_log, sizeof g_log, "w");
  ck_assert_ptr_nonnull(out);
  ck_assert_ptr_nonnull(lg);
  mission_options_t o = mission_options_default();
  o.wall_timeout_s = wall_timeout_s, o.out = out, o.log = lg;
  o.replan = fake_replan, o.replan_user = &g_plan, o.journal = journal;
  g_replans = 0;
  mission_node_t *nd = NULL;
  ck_assert_int_eq(mission_node_create(&sc, &o, &nd), FIRAS_OK);
  return nd;
}

static mission_node_t *mission(double wall_timeout_s)
{
  load();
  return create(wall_timeout_s, NULL);
}

static void close_streams(void)
{
  fclose(out);
  fclose(lg);
}

#define STRAT_ID 0x57a7 /* the one strategic instance of these tests */

/* A status of action `id`; attempts: `kinds`, n of them; one holding object. */
static void status_full(mission_node_t *nd, int64_t id, int8_t state, int8_t reason,
                        int64_t utime, double distance, const int8_t *kinds, int n,
                        int holding)
{
  firas_unlock_attempt_t att[8];
  memset(att, 0, sizeof att);
  for (int i = 0; i < n; i++) att[i].kind = kinds[i];
  int32_t hold[1] = {holding};
  char detail[] = "as the strategic level says";
  firas_action_status_t m = {.utime = utime, .action_id = id, .state = state,
                             .reason = reason, .detail = detail,
                             .distance = distance, .num_stages = 1,
                             .num_attempts = n, .attempts = att,
                             .num_holding = holding >= 0, .holding = hold,
                             .instance_id = STRAT_ID,
                             .action_holder_id = mission_node_instance_id(nd)};
  mission_node_on_status(nd, &m);
  mission_node_waited(nd, 0);
}

static void status(mission_node_t *nd, int64_t id, int8_t state, int8_t reason,
                   int64_t utime)
{
  status_full(nd, id, state, reason, utime, 0.0011, NULL, 0, -1);
}

enum {
  RUNNING = FIRAS_ACTION_STATUS_T_STATE_RUNNING,
  UNLOCKING = FIRAS_ACTION_STATUS_T_STATE_UNLOCKING,
  DONE = FIRAS_ACTION_STATUS_T_STATE_DONE,
  LOCKED = FIRAS_ACTION_STATUS_T_STATE_LOCKED,
  FAILED = FIRAS_ACTION_STATUS_T_STATE_FAILED,
  NONE = FIRAS_ACTION_STATUS_T_REASON_NONE,
  REACHED = FIRAS_ACTION_STATUS_T_REASON_GOAL_REACHED,
  HELD = FIRAS_ACTION_STATUS_T_REASON_HELD
};

/* The action handed out carries op k exactly (the codec reads it back). */
static void expect_action_of_op_id(mission_node_t *nd, int k, int64_t id)
{
  const firas_action_t *a = mission_node_action(nd);
  ck_assert_int_eq(a->action_id, id);
  double lo[FIRAS_MAX_JOINTS], hi[FIRAS_MAX_JOINTS];
  for (int j = 0; j < sc.num_joints; j++) lo[j] = sc.joints[j].lower, hi[j] = sc.joints[j].upper;
  static firas_plan_op_t back;
  char why[200] = "";
  ck_assert_msg(firas_action_to_op(a, sc.num_joints, lo, hi, &back, why, sizeof why) ==
                FIRAS_OK, "%s", why);
  back.retries = sc.plan[k].retries; /* decision's own: not in an ACTION */
  ck_assert_msg(memcmp(&back, &sc.plan[k], sizeof back) == 0, "action %d is not op %d", k + 1, k);
}

/* What poll asks, without the MISSION_STATUS bit; *status_asked gets it. */
static int poll_at(mission_node_t *nd, int64_t t, int stopping, int *status_asked)
{
  int a = mission_node_poll(nd, t, stopping);
  if (status_asked)
    *status_asked = (a & MISSION_PUBLISH_STATUS) != 0;
  return a & ~MISSION_PUBLISH_STATUS;
}
#define POLL(nd, t) poll_at(nd, t, 0, NULL)

static const firas_mission_status_t *st(mission_node_t *nd)
{
  return mission_node_status(nd);
}

static void expect_action_of_op(mission_node_t *nd, int k)
{
  expect_action_of_op_id(nd, k, (k + 1) * 1000 + 1);
}

START_TEST(every_op_done_in_order)
{
  mission_node_t *nd = mission(100);
  int asked;
  ck_assert_int_eq(poll_at(nd, 0, 0, &asked), MISSION_PUBLISH);
  ck_assert(asked); /* the first MISSION_STATUS at once */
  ck_assert_int_eq(st(nd)->outcome, FIRAS_MISSION_STATUS_T_OUTCOME_RUNNING);
  ck_assert_int_eq(st(nd)->current_op, 0);
  ck_assert_int_eq(st(nd)->num_ops, 3);
  ck_assert_int_eq(st(nd)->op_state[0], FIRAS_MISSION_STATUS_T_OP_RUNNING);
  ck_assert_int_eq(st(nd)->op_state[1], FIRAS_MISSION_STATUS_T_OP_PENDING);
  ck_assert_int_eq(st(nd)->op_start_utime[0], -1);
  expect_action_of_op(nd, 0);
  ck_assert_int_eq(mission_node_action(nd)->utime, 0); /* no sim time seen yet */
  /* every 50 ms until a status carries the action, then every 250 ms */
  ck_assert_int_eq(poll_at(nd, 49 * MS, 0, &asked), 0);
  ck_assert(!asked); /* no change: the status waits for its second */
  ck_assert_int_eq(POLL(nd, 50 * MS), MISSION_PUBLISH);
  status(nd, 0, FIRAS_ACTION_STATUS_T_STATE_IDLE, NONE, 400000); /* strategic idle */
  ck_assert_int_eq(POLL(nd, 100 * MS), MISSION_PUBLISH);
  ck_assert_int_eq(mission_node_action(nd)->utime, 400000); /* the latest sim time */
  status(nd, 1001, RUNNING, NONE, 500000); /* the ack */
  ck_assert_int_eq(poll_at(nd, 150 * MS, 0, &asked), MISSION_PUBLISH);
  ck_assert(asked); /* a change: op 1 started at sim 0.5 s */
  ck_assert_int_eq(st(nd)->op_start_utime[0], 500000);
  ck_assert_int_eq(POLL(nd, 399 * MS), 0);
  ck_assert_int_eq(POLL(nd, 400 * MS), MISSION_PUBLISH);
  const int8_t kinds[2] = {FIRAS_UNLOCK_ATTEMPT_T_KIND_GAIN_WEIGHTING,
                           FIRAS_UNLOCK_ATTEMPT_T_KIND_INTERMEDIATE_POINT};
  status_full(nd, 1001, UNLOCKING, NONE, 2000000, 0.05, kinds, 1, -1);
  status_full(nd, 1001, DONE, REACHED, 3200000, 0.0011, kinds, 2, -1);
  /* op 2 at once, with the latest sim time */
  ck_assert_int_eq(POLL(nd, 401 * MS), MISSION_PUBLISH);
  ck_assert_int_eq(st(nd)->op_state[0], FIRAS_MISSION_STATUS_T_OP_DONE);
  ck_assert_int_eq(st(nd)->op_reason[0], REACHED);
  ck_assert_int_eq(st(nd)->op_end_utime[0], 3200000);
  ck_assert_int_eq(st(nd)->current_op, 1);
  ck_assert_int_eq(st(nd)->action_id, 2001);
  expect_action_of_op(nd, 1);
  ck_assert_int_eq(mission_node_action(nd)->utime, 3200000);
  status(nd, 1001, DONE, REACHED, 3300000); /* the old action again: ignored */
  ck_assert_int_eq(POLL(nd, 420 * MS), 0);
  /* the status every second even without a change */
  ck_assert_int_eq(poll_at(nd, 1402 * MS, 0, &asked) & ~MISSION_PUBLISH, 0);
  ck_assert(asked);
  status(nd, 2001, DONE, REACHED, 5000000);
  ck_assert_int_eq(POLL(nd, 1430 * MS), MISSION_PUBLISH);
  expect_action_of_op(nd, 2);
  status(nd, 3001, RUNNING, NONE, 5100000);
  status(nd, 3001, DONE, HELD, 7500000);
  ck_assert_int_eq(poll_at(nd, 1500 * MS, 0, &asked), MISSION_DONE);
  ck_assert(asked); /* the last status, once the mission is over */
  ck_assert_int_eq(st(nd)->outcome, FIRAS_MISSION_STATUS_T_OUTCOME_DONE);
  ck_assert_int_eq(st(nd)->current_op, -1);
  ck_assert_int_eq(st(nd)->failed_op, -1);
  ck_assert_int_eq(st(nd)->op_attempts[2], 1);
  ck_assert_int_eq(mission_node_failed(nd), 0);
  close_streams();
  ck_assert_str_eq(g_out,
      "op 1/3 move goal [0.5 0 0.4]: DONE GOAL_REACHED \"as the strategic level says\" "
      "at sim 3.200 s, distance 1.1 mm, 2 unlocking attempts (GAIN_WEIGHTING, "
      "INTERMEDIATE_POINT)\n"
      "op 2/3 path goal [0.3 0.3 0.5] (2 points): DONE GOAL_REACHED \"as the strategic "
      "level says\" at sim 5.000 s, distance 1.1 mm, no unlocking attempt\n"
      "op 3/3 hold goal [0.3 0.3 0.5] for 2 s: DONE HELD \"as the strategic level says\" "
      "at sim 7.500 s, distance 1.1 mm, no unlocking attempt\n"
      "mission DONE: 3/3 ops, 0 replans\n");
  ck_assert_str_eq(g_log, "");
  mission_node_destroy(nd);
}
END_TEST

/* A LOCKED status with the lock's q (q[0] = 0.7), the tool and the next
 * route point path_index. */
static void locked_at(mission_node_t *nd, int64_t id, int64_t utime, int path_index)
{
  double q[FIRAS_MAX_JOINTS] = {0.7, 0.1, 0.2, 0.3, 0.4, 0.5};
  int32_t hold[1] = {0};
  char detail[] = "held";
  firas_action_status_t m = {.utime = utime, .action_id = id, .state = LOCKED,
                             .reason = FIRAS_ACTION_STATUS_T_REASON_STALLED_UNRESOLVED,
                             .detail = detail, .distance = 0.2, .tool = {0.1, 0.2, 0.3},
                             .num_joints = sc.num_joints, .q = q, .num_holding = 1,
                             .holding = hold, .path_index = path_index,
                             .instance_id = STRAT_ID,
                             .action_holder_id = mission_node_instance_id(nd)};
  mission_node_on_status(nd, &m);
  mission_node_waited(nd, 0);
}

static void locked(mission_node_t *nd, int64_t id, int64_t utime)
{
  locked_at(nd, id, utime, 0);
}

static void plan_found(int num_via)
{
  memset(&g_plan, 0, sizeof g_plan);
  g_plan.outcome = REPLAN_FOUND;
  g_plan.num_via = num_via;
  for (int i = 0; i < num_via; i++) {
    g_plan.via[i][0] = 0.1 * i, g_plan.via[i][1] = 0.2, g_plan.via[i][2] = 0.3;
    for (int j = 0; j < sc.num_joints; j++) g_plan.posture[i][j] = 0.01 * (i + j);
  }
  snprintf(g_plan.detail, sizeof g_plan.detail, "planned");
}

START_TEST(locked_is_replanned_as_via_points)
{
  load();
  mission_node_t *nd = create(100, NULL);
  plan_found(3);
  POLL(nd, 0);
  locked(nd, 1001, 4000000);
  ck_assert_int_eq(g_replans, 1);
  ck_assert_double_eq(g_replan_q0, 0.7);                 /* from the lock's q */
  ck_assert_double_eq(g_replan_goal[0], sc.plan[0].goal[0]); /* to the op's goal */
  ck_assert_int_eq(POLL(nd, 1 * MS), MISSION_PUBLISH);   /* at once */
  const firas_action_t *a = mission_node_action(nd);
  ck_assert_int_eq(a->action_id, 1002); /* op 1, its second action */
  ck_assert_int_eq(a->num_via, 3);      /* the plan's, not the op's own */
  ck_assert_double_eq(a->via[2][0], 0.2);
  ck_assert_int_eq(a->via_has_posture[1], 1);
  ck_assert_int_eq(a->num_joints, sc.num_joints);
  ck_assert_double_eq(a->via_posture[2][5], 0.07);
  ck_assert_double_eq(a->posture_gain, sc.mission.posture_gain);
  ck_assert_double_eq(a->goal[0], sc.plan[0].goal[0]);
  ck_assert_int_eq(st(nd)->replans, 1);
  ck_assert_int_eq(st(nd)->op_replans[0], 1);
  ck_assert_int_eq(st(nd)->op_attempts[0], 2);
  ck_assert_int_eq(st(nd)->op_state[0], FIRAS_MISSION_STATUS_T_OP_RUNNING);
  status(nd, 1001, DONE, REACHED, 4100000); /* the old id: ignored */
  ck_assert_int_eq(st(nd)->current_op, 0);
  status(nd, 1002, DONE, REACHED, 9000000);
  POLL(nd, 2 * MS);
  ck_assert_int_eq(st(nd)->op_state[0], FIRAS_MISSION_STATUS_T_OP_DONE);
  ck_assert_int_eq(mission_node_action(nd)->action_id, 2001);
  close_streams();
  ck_assert_msg(strstr(g_out, "op 1/3 move goal [0.5 0 0.4]: LOCKED STALLED_UNRESOLVED "
                              "\"held\" at sim 4.000 s, distance 200 mm, no unlocking "
                              "attempt, held by object 0\n"
                              "op 1/3: retry 1 of 2: replan 1: planned\n") == g_out,
                "%s", g_out);
  mission_node_destroy(nd);
}
END_TEST

/* A PATH op locked past its first point: the replan aims at the points
 * not yet passed (strategic's path_index), the goal unchanged. */
START_TEST(path_replanned_from_its_next_point)
{
  load();
  mission_node_t *nd = create(100, NULL);
  plan_found(2);
  POLL(nd, 0);
  status(nd, 1001, DONE, REACHED, 100);
  POLL(nd, 1 * MS);
  ck_assert_int_eq(sc.plan[1].num_path, 2);
  locked_at(nd, 2001, 200, 1); /* the first point passed */
  ck_assert_int_eq(g_replans, 1);
  const firas_action_t *a = mission_node_action(nd);
  ck_assert_int_eq(a->action_id, 2002);
  ck_assert_int_eq(a->op, FIRAS_ACTION_T_OP_PATH);
  ck_assert_int_eq(a->num_path, 1);
  ck_assert_double_eq(a->path[0][0], sc.plan[1].path[1][0]);
  ck_assert_double_eq(a->goal[1], sc.plan[1].goal[1]);
  ck_assert_double_eq(g_replan_goal[0], sc.plan[1].path[1][0]); /* the next point */
  ck_assert_int_eq(a->num_via, 2);
  /* locked before the first point: all points kept, planned to the first */
  locked_at(nd, 2002, 300, 2); /* path_index counts the 2 via-points first */
  ck_assert_int_eq(mission_node_action(nd)->action_id, 2003);
  ck_assert_int_eq(mission_node_action(nd)->num_path, 1);
  close_streams();
  mission_node_destroy(nd);
  load();
  nd = create(100, NULL);
  plan_found(2);
  POLL(nd, 0);
  status(nd, 1001, DONE, REACHED, 100);
  POLL(nd, 1 * MS);
  locked_at(nd, 2001, 200, 0);
  ck_assert_int_eq(mission_node_action(nd)->num_path, 2);
  ck_assert_double_eq(g_replan_goal[0], sc.plan[1].path[0][0]);
  ck_assert_double_eq(g_replan_goal[2], sc.plan[1].path[0][2]);
  close_streams();
  mission_node_destroy(nd);
}
END_TEST

START_TEST(no_path_and_the_policies)
{
  /* stop (the default): NO_PATH ends the mission */
  load();
  ck_assert_int_eq(sc.mission.on_failure, FIRAS_ON_FAILURE_STOP);
  mission_node_t *nd = create(100, NULL);
  memset(&g_plan, 0, sizeof g_plan);
  g_plan.outcome = REPLAN_NO_PATH;
  snprintf(g_plan.detail, sizeof g_plan.detail, "planner: no_goal in 2.00 s");
  POLL(nd, 0);
  locked(nd, 1001, 4000000);
  int asked;
  ck_assert_int_eq(poll_at(nd, 1 * MS, 0, &asked), MISSION_DONE);
  ck_assert(asked);
  ck_assert_int_eq(st(nd)->outcome, FIRAS_MISSION_STATUS_T_OUTCOME_FAILED);
  ck_assert_int_eq(st(nd)->op_reason[0], FIRAS_MISSION_STATUS_T_REASON_NO_PATH);
  ck_assert_int_eq(st(nd)->failed_op, 0);
  ck_assert_int_eq(st(nd)->replans, 1);
  ck_assert_int_eq(mission_node_failed(nd), 1);
  close_streams();
  ck_assert_msg(strstr(g_out, "op 1/3 FAILED NO_PATH (planner: no_goal in 2.00 s) after 1 "
                              "action, 1 replan; policy stop\n"
                              "mission FAILED at op 1/3: NO_PATH (0/3 ops done, 1 replan)\n"),
                "%s", g_out);
  mission_node_destroy(nd);

  /* hold: a HOLD where the tool is, then HELD */
  load();
  sc.mission.on_failure = FIRAS_ON_FAILURE_HOLD;
  nd = create(100, NULL);
  POLL(nd, 0);
  locked(nd, 1001, 4000000);
  ck_assert_int_eq(POLL(nd, 1 * MS), MISSION_PUBLISH);
  const firas_action_t *a = mission_node_action(nd);
  ck_assert_int_eq(a->action_id, 1999);
  ck_assert_int_eq(a->op, FIRAS_ACTION_T_OP_HOLD);
  ck_assert_double_eq(a->goal[1], 0.2); /* the tool of the LOCKED status */
  ck_assert_double_eq(a->hold_s, sc.mission.hold_s);
  ck_assert_int_eq(a->num_via, 0);
  ck_assert_int_eq(st(nd)->outcome, FIRAS_MISSION_STATUS_T_OUTCOME_HOLDING);
  status(nd, 1999, DONE, HELD, 7000000);
  ck_assert_int_eq(POLL(nd, 2 * MS), MISSION_DONE);
  ck_assert_int_eq(st(nd)->outcome, FIRAS_MISSION_STATUS_T_OUTCOME_HELD);
  ck_assert_int_eq(st(nd)->op_state[1], FIRAS_MISSION_STATUS_T_OP_PENDING);
  ck_assert_int_eq(mission_node_failed(nd), 1);
  close_streams();
  ck_assert_msg(strstr(g_out, "\nmission HELD at op 1/3: NO_PATH"), "%s", g_out);
  mission_node_destroy(nd);

  /* skip: the next op goes on; the mission fails at the end */
  load();
  sc.mission.on_failure = FIRAS_ON_FAILURE_SKIP;
  nd = create(100, NULL);
  POLL(nd, 0);
  status(nd, 1001, FAILED, FIRAS_ACTION_STATUS_T_REASON_BAD_ACTION, 100);
  ck_assert_int_eq(POLL(nd, 1 * MS), MISSION_PUBLISH);
  ck_assert_int_eq(mission_node_action(nd)->action_id, 2001); /* never retried */
  status(nd, 2001, DONE, REACHED, 200);
  POLL(nd, 2 * MS);
  status(nd, 3001, DONE, HELD, 300);
  ck_assert_int_eq(POLL(nd, 3 * MS), MISSION_DONE);
  ck_assert_int_eq(st(nd)->outcome, FIRAS_MISSION_STATUS_T_OUTCOME_FAILED);
  ck_assert_int_eq(st(nd)->op_state[0], FIRAS_MISSION_STATUS_T_OP_FAILED);
  ck_assert_int_eq(st(nd)->op_reason[0], FIRAS_ACTION_STATUS_T_REASON_BAD_ACTION);
  ck_assert_int_eq(st(nd)->op_state[2], FIRAS_MISSION_STATUS_T_OP_DONE);
  ck_assert_int_eq(g_replans, 0);
  close_streams();
  ck_assert_msg(strstr(g_out, "mission FAILED at op 1/3: BAD_ACTION (2/3 ops done, 0 "
                              "replans)\n"), "%s", g_out);
  mission_node_destroy(nd);
}
END_TEST

START_TEST(retry_budget_per_reason)
{
  /* TIMEOUT: the same action again under a new id, until the budget (2) ends */
  mission_node_t *nd = mission(100);
  POLL(nd, 0);
  for (int n = 1; n <= 3; n++) {
    ck_assert_int_eq(mission_node_action(nd)->action_id, 1000 + n);
    expect_action_of_op_id(nd, 0, 1000 + n);
    status(nd, 1000 + n, FAILED, FIRAS_ACTION_STATUS_T_REASON_TIMEOUT, n * 100);
    POLL(nd, n * MS);
  }
  ck_assert_int_eq(st(nd)->op_attempts[0], 3);
  ck_assert_int_eq(st(nd)->op_reason[0], FIRAS_ACTION_STATUS_T_REASON_TIMEOUT);
  ck_assert_int_eq(st(nd)->outcome, FIRAS_MISSION_STATUS_T_OUTCOME_FAILED);
  close_streams();
  ck_assert_msg(strstr(g_out, "op 1/3: retry 2 of 2: the same action again after TIMEOUT\n"),
                "%s", g_out);
  ck_assert_msg(strstr(g_out, "op 1/3 FAILED TIMEOUT (no retry left) after 3 actions"),
                "%s", g_out);
  mission_node_destroy(nd);

  /* PLANT_FAULT: never */
  nd = mission(100);
  POLL(nd, 0);
  status(nd, 1001, FAILED, FIRAS_ACTION_STATUS_T_REASON_PLANT_FAULT, 100);
  ck_assert_int_eq(POLL(nd, 1 * MS), MISSION_DONE);
  ck_assert_int_eq(st(nd)->op_attempts[0], 1);
  close_streams();
  mission_node_destroy(nd);

  /* retries 0: a lock is not replanned */
  load();
  sc.plan[0].retries = 0;
  nd = create(100, NULL);
  plan_found(2);
  POLL(nd, 0);
  locked(nd, 1001, 100);
  ck_assert_int_eq(POLL(nd, 1 * MS), MISSION_DONE);
  ck_assert_int_eq(g_replans, 0);
  ck_assert_int_eq(st(nd)->op_reason[0], FIRAS_ACTION_STATUS_T_REASON_STALLED_UNRESOLVED);
  close_streams();
  mission_node_destroy(nd);
}
END_TEST

START_TEST(journal_resumes_a_restart)
{
  char path[] = "/tmp/firas-journal-XXXXXX";
  int fd = mkstemp(path);
  ck_assert_int_ge(fd, 0);
  close(fd);
  unlink(path); /* none yet: a fresh mission */
  load();
  mission_node_t *nd = create(100, path);
  plan_found(4);
  POLL(nd, 0);
  status(nd, 1001, DONE, REACHED, 1000000);
  POLL(nd, 1 * MS);
  locked(nd, 2001, 2000000);
  POLL(nd, 2 * MS); /* the replanned action 2002 is journaled */
  ck_assert_int_eq(mission_node_action(nd)->action_id, 2002);
  mission_node_destroy(nd); /* killed */
  close_streams();

  nd = create(100, path);
  close_streams();
  ck_assert_msg(strstr(g_log, "resumed from ") && strstr(g_log, "op 2/3, action 2002, 1 replan"),
                "%s", g_log);
  const firas_action_t *a = mission_node_action(nd);
  ck_assert_int_eq(a->action_id, 2002); /* the same id: strategic goes on with it */
  ck_assert_int_eq(a->num_via, 4);      /* the same via-points */
  ck_assert_double_eq(a->via[3][0], 0.1 * 3);
  ck_assert_double_eq(a->via_posture[3][5], 0.08);
  ck_assert_int_eq(st(nd)->replans, 0); /* filled at the first poll */
  ck_assert_int_eq(mission_node_poll(nd, 0, 0) & MISSION_PUBLISH_STATUS, MISSION_PUBLISH_STATUS);
  ck_assert_int_eq(st(nd)->replans, 1);
  ck_assert_int_eq(st(nd)->op_state[0], FIRAS_MISSION_STATUS_T_OP_DONE);
  ck_assert_int_eq(st(nd)->op_start_utime[0], 1000000);
  ck_assert_int_eq(st(nd)->op_attempts[1], 2);
  mission_node_destroy(nd);

  /* a journal of another plan is refused */
  sc.num_ops = 2;
  FILE *f = fopen("/dev/null", "w");
  mission_options_t o = mission_options_default();
  o.out = o.log = f, o.journal = path;
  ck_assert_int_eq(mission_node_create(&sc, &o, &nd), FIRAS_ERR_INVALID_ARG);
  ck_assert_ptr_null(nd);
  /* nor is a file that is not a journal */
  f = freopen(path, "w", f);
  fputs("hello\n", f);
  fclose(f);
  load();
  f = fopen("/dev/null", "w");
  o.out = o.log = f;
  ck_assert_int_eq(mission_node_create(&sc, &o, &nd), FIRAS_ERR_INVALID_ARG);
  fclose(f);
  unlink(path);
}
END_TEST

START_TEST(silent_strategic_then_wall_timeout)
{
  mission_node_t *nd = mission(5);
  int published = 0;
  for (int64_t t = 0; t <= 5000 * MS; t += 10 * MS)
    published += POLL(nd, t) == MISSION_PUBLISH;
  ck_assert_int_eq(published, 101); /* every 50 ms: nobody acknowledged */
  fflush(lg);
  ck_assert_str_eq(g_log, "firas-decision: no status for action 1001 after 2 s (is "
                   "firas-strategic running?)\n");
  ck_assert_int_eq(POLL(nd, 5000 * MS + 1), MISSION_DONE);
  ck_assert_int_eq(mission_node_failed(nd), 1);
  ck_assert_int_eq(st(nd)->op_reason[0], FIRAS_MISSION_STATUS_T_REASON_WALL_TIMEOUT);
  close_streams();
  ck_assert_str_eq(g_out, "op 1/3 move goal [0.5 0 0.4]: WALL_TIMEOUT, no status for "
                   "action 1001 (is firas-strategic running?)\n"
                   "mission FAILED at op 1/3: WALL_TIMEOUT (0/3 ops done, 0 replans)\n");
  mission_node_destroy(nd);
}
END_TEST

/* The binding one level up (mission_node.h): a status addressed to
 * another decision (a replayed log's DONE) or from a second strategic is
 * no word on our action, counted; statuses naming only another decision
 * for MISSION_REFUSED_NS end the mission NOT_IN_CONTROL. */
START_TEST(binding_one_level_up)
{
  mission_node_t *nd = mission(100);
  const int64_t me = mission_node_instance_id(nd);
  ck_assert(me != 0);
  ck_assert_int_eq(POLL(nd, 0), MISSION_PUBLISH);
  ck_assert_int_eq(mission_node_action(nd)->instance_id, me);
  char detail[] = "replayed";
  firas_action_status_t m = {.utime = 100000, .action_id = 1001,
                             .state = DONE, .reason = REACHED, .detail = detail,
                             .num_stages = 1, .instance_id = STRAT_ID,
                             .action_holder_id = me + 1, .run_id = 0x77};
  mission_node_on_status(nd, &m); /* an old run's DONE of the same id */
  mission_node_waited(nd, 0);
  status(nd, 1001, RUNNING, NONE, 150000); /* ours: STRAT_ID holds */
  m.action_holder_id = me, m.instance_id = STRAT_ID + 1; /* a second strategic */
  mission_node_on_status(nd, &m);
  mission_node_waited(nd, 0);
  POLL(nd, 100 * MS); /* the status filled */
  ck_assert_int_eq(st(nd)->outcome, FIRAS_MISSION_STATUS_T_OUTCOME_RUNNING);
  ck_assert_int_eq(st(nd)->op_state[0], FIRAS_MISSION_STATUS_T_OP_RUNNING);
  ck_assert_int_eq(st(nd)->foreign_messages, 2);
  ck_assert_int_eq(st(nd)->instance_id, me);
  /* only another decision's statuses from now on: not in control */
  m.action_holder_id = me + 1;
  for (int k = 2; k < 40 && !(POLL(nd, k * 100 * MS) & MISSION_DONE); k++)
    mission_node_on_status(nd, &m), mission_node_waited(nd, 0);
  ck_assert_int_eq(st(nd)->outcome, FIRAS_MISSION_STATUS_T_OUTCOME_FAILED);
  ck_assert_int_eq(st(nd)->op_reason[0], FIRAS_MISSION_STATUS_T_REASON_NOT_IN_CONTROL);
  close_streams();
  ck_assert_ptr_nonnull(strstr(g_out, "not in control: strategic takes"));
  mission_node_destroy(nd);
}
END_TEST

START_TEST(stale_action_ids_ignored)
{
  mission_node_t *nd = mission(100);
  ck_assert_int_eq(POLL(nd, 0), MISSION_PUBLISH);
  /* statuses of lower ids (a previous action's, none) change nothing */
  status(nd, 7, DONE, REACHED, 100000);
  status(nd, -1, LOCKED, NONE, 300000);
  ck_assert_int_eq(POLL(nd, 50 * MS), MISSION_PUBLISH); /* no ack yet */
  ck_assert_int_eq(mission_node_action(nd)->action_id, 1001);
  ck_assert_int_eq(mission_node_action(nd)->utime, 300000); /* but sim time is sim time */
  status(nd, 1001, RUNNING, NONE, 400000);
  ck_assert_int_eq(POLL(nd, 100 * MS), MISSION_PUBLISH);
  ck_assert_int_eq(POLL(nd, 340 * MS), 0); /* acknowledged: 250 ms */
  close_streams();
  ck_assert_str_eq(g_out, "");
  mission_node_destroy(nd);
}
END_TEST

START_TEST(wall_timeout_while_running_and_signal)
{
  mission_node_t *nd = mission(1);
  status(nd, 1001, UNLOCKING, NONE, 800000);
  ck_assert_int_eq(POLL(nd, 999 * MS), MISSION_PUBLISH);
  ck_assert_int_eq(POLL(nd, 1001 * MS), MISSION_DONE);
  close_streams();
  ck_assert_str_eq(g_out, "op 1/3 move goal [0.5 0 0.4]: WALL_TIMEOUT (last state "
                   "UNLOCKING NONE) \"as the strategic level says\" at sim 0.800 s, "
                   "distance 1.1 mm, no unlocking attempt\n"
                   "mission FAILED at op 1/3: WALL_TIMEOUT (0/3 ops done, 0 replans)\n");
  mission_node_destroy(nd);

  nd = mission(100);
  status(nd, 1001, DONE, REACHED, 1000);
  ck_assert_int_eq(poll_at(nd, 10 * MS, 1, NULL), MISSION_DONE);
  ck_assert_int_eq(mission_node_failed(nd), 1);
  ck_assert_int_eq(st(nd)->op_reason[1], FIRAS_MISSION_STATUS_T_REASON_STOPPED);
  mission_node_waited(nd, 1); /* nothing after the end */
  close_streams();
  ck_assert_msg(strstr(g_out, "op 2/3 path goal [0.3 0.3 0.5] (2 points): STOPPED, "
                       "no status for action 2001") != NULL, "%s", g_out);
  mission_node_destroy(nd);

  nd = mission(100);
  mission_node_waited(nd, 1);
  ck_assert_int_eq(POLL(nd, 0), MISSION_DONE);
  close_streams();
  ck_assert_msg(strstr(g_out, "mission FAILED at op 1/3: LCM_ERROR") != NULL, "%s", g_out);
  mission_node_destroy(nd);
}
END_TEST

START_TEST(create_rejects)
{
  mission_node_t *nd = mission(100);
  mission_node_destroy(nd);
  close_streams();
  FILE *f = fopen("/dev/null", "w");
  mission_options_t o = mission_options_default();
  o.out = o.log = f;
  o.wall_timeout_s = 0;
  ck_assert_int_eq(mission_node_create(&sc, &o, &nd), FIRAS_ERR_INVALID_ARG);
  ck_assert_ptr_null(nd);
  o.wall_timeout_s = 1;
  ck_assert_int_eq(mission_node_create(NULL, &o, &nd), FIRAS_ERR_INVALID_ARG);
  ck_assert_int_eq(mission_node_create(&sc, NULL, &nd), FIRAS_ERR_INVALID_ARG);
  ck_assert_int_eq(mission_node_create(&sc, &o, NULL), FIRAS_ERR_INVALID_ARG);
  o.out = NULL;
  ck_assert_int_eq(mission_node_create(&sc, &o, &nd), FIRAS_ERR_INVALID_ARG);
  o.out = f;
  sc.plan[2].num_via = FIRAS_MAX_VIA + 1; /* an op that does not fit an ACTION */
  ck_assert_int_eq(mission_node_create(&sc, &o, &nd), FIRAS_ERR_INVALID_ARG);
  ck_assert_ptr_null(nd);
  mission_node_destroy(NULL);
  fclose(f);
}
END_TEST

const firas_tcase_t firas_tcases[] = {
    {"decision", "mission_node", 0, NULL, NULL,
     {FIRAS_TEST(every_op_done_in_order), FIRAS_TEST(locked_is_replanned_as_via_points),
      FIRAS_TEST(path_replanned_from_its_next_point),
      FIRAS_TEST(no_path_and_the_policies), FIRAS_TEST(retry_budget_per_reason),
      FIRAS_TEST(journal_resumes_a_restart), FIRAS_TEST(silent_strategic_then_wall_timeout),
      FIRAS_TEST(stale_action_ids_ignored), FIRAS_TEST(binding_one_level_up), FIRAS_TEST(wall_timeout_while_running_and_signal),
      FIRAS_TEST(create_rejects)}},
    {NULL}};
