/* firas-decision's logic without a bus (decision/mission_node.c), driven
 * with synthetic ACTION_STATUS messages: the actions it sends (ids, op
 * contents, utime, publication cadence), acknowledgement, DONE, LOCKED,
 * FAILED, silence, stale action_ids, the wall timeout, a signal; judged
 * from the actions it hands out and the lines it writes. */
#include "check_main.h"
#include <math.h>
#include <stdio.h>
#include <string.h>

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

static mission_node_t *mission(double wall_timeout_s)
{
  char err[FIRAS_ERR_LEN];
  ck_assert_msg(firas_scenario_load(FIRAS_TEST_DATA_DIR "/plan_ops.json", &sc, err,
                                    sizeof err) == FIRAS_OK, "%s", err);
  memset(g_out, 0, sizeof g_out);
  memset(g_log, 0, sizeof g_log);
  out = fmemopen(g_out, sizeof g_out, "w");
  lg = fmemopen(g_log, sizeof g_log, "w");
  ck_assert_ptr_nonnull(out);
  ck_assert_ptr_nonnull(lg);
  mission_node_t *nd = NULL;
  ck_assert_int_eq(mission_node_create(&sc, wall_timeout_s, 0, out, lg, &nd), FIRAS_OK);
  return nd;
}

static void close_streams(void)
{
  fclose(out);
  fclose(lg);
}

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
                             .num_holding = holding >= 0, .holding = hold};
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
static void expect_action_of_op(mission_node_t *nd, int k)
{
  const firas_action_t *a = mission_node_action(nd);
  ck_assert_int_eq(a->action_id, k + 1);
  double lo[FIRAS_MAX_JOINTS], hi[FIRAS_MAX_JOINTS];
  for (int j = 0; j < sc.num_joints; j++) lo[j] = sc.joints[j].lower, hi[j] = sc.joints[j].upper;
  static firas_plan_op_t back;
  char why[200] = "";
  ck_assert_msg(firas_action_to_op(a, sc.num_joints, lo, hi, &back, why, sizeof why) ==
                FIRAS_OK, "%s", why);
  ck_assert_msg(memcmp(&back, &sc.plan[k], sizeof back) == 0, "action %d is not op %d", k + 1, k);
}

START_TEST(every_op_done_in_order)
{
  mission_node_t *nd = mission(100);
  ck_assert_int_eq(mission_node_poll(nd, 0, 0), MISSION_PUBLISH);
  expect_action_of_op(nd, 0);
  ck_assert_int_eq(mission_node_action(nd)->utime, 0); /* no sim time seen yet */
  /* every 50 ms until a status carries the action, then every 250 ms */
  ck_assert_int_eq(mission_node_poll(nd, 49 * MS, 0), 0);
  ck_assert_int_eq(mission_node_poll(nd, 50 * MS, 0), MISSION_PUBLISH);
  status(nd, 0, FIRAS_ACTION_STATUS_T_STATE_IDLE, NONE, 400000); /* strategic idle */
  ck_assert_int_eq(mission_node_poll(nd, 100 * MS, 0), MISSION_PUBLISH);
  ck_assert_int_eq(mission_node_action(nd)->utime, 400000); /* the latest sim time */
  status(nd, 1, RUNNING, NONE, 500000); /* the ack */
  ck_assert_int_eq(mission_node_poll(nd, 150 * MS, 0), MISSION_PUBLISH);
  ck_assert_int_eq(mission_node_poll(nd, 399 * MS, 0), 0);
  ck_assert_int_eq(mission_node_poll(nd, 400 * MS, 0), MISSION_PUBLISH);
  const int8_t kinds[2] = {FIRAS_UNLOCK_ATTEMPT_T_KIND_GAIN_WEIGHTING,
                           FIRAS_UNLOCK_ATTEMPT_T_KIND_INTERMEDIATE_POINT};
  status_full(nd, 1, UNLOCKING, NONE, 2000000, 0.05, kinds, 1, -1);
  status_full(nd, 1, DONE, REACHED, 3200000, 0.0011, kinds, 2, -1);
  /* op 2 at once, with the latest sim time */
  ck_assert_int_eq(mission_node_poll(nd, 401 * MS, 0), MISSION_PUBLISH);
  expect_action_of_op(nd, 1);
  ck_assert_int_eq(mission_node_action(nd)->utime, 3200000);
  status(nd, 1, DONE, REACHED, 3300000); /* the old action again: ignored */
  ck_assert_int_eq(mission_node_poll(nd, 420 * MS, 0), 0);
  status(nd, 2, DONE, REACHED, 5000000);
  ck_assert_int_eq(mission_node_poll(nd, 430 * MS, 0), MISSION_PUBLISH);
  expect_action_of_op(nd, 2);
  status(nd, 3, RUNNING, NONE, 5100000);
  status(nd, 3, DONE, HELD, 7500000);
  ck_assert_int_eq(mission_node_poll(nd, 500 * MS, 0), MISSION_DONE);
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
      "mission DONE: 3/3 ops\n");
  ck_assert_str_eq(g_log, "");
  mission_node_destroy(nd);
}
END_TEST

START_TEST(locked_ends_the_mission)
{
  mission_node_t *nd = mission(100);
  ck_assert_int_eq(mission_node_poll(nd, 0, 0), MISSION_PUBLISH);
  status(nd, 1, DONE, REACHED, 1000000);
  ck_assert_int_eq(mission_node_poll(nd, 10 * MS, 0), MISSION_PUBLISH);
  const int8_t kinds[3] = {FIRAS_UNLOCK_ATTEMPT_T_KIND_GAIN_WEIGHTING,
                           FIRAS_UNLOCK_ATTEMPT_T_KIND_INTERMEDIATE_POINT, 9};
  status_full(nd, 2, LOCKED, FIRAS_ACTION_STATUS_T_REASON_STALLED_UNRESOLVED, 4000000,
              0.2345, kinds, 3, 17);
  ck_assert_int_eq(mission_node_poll(nd, 20 * MS, 0), MISSION_DONE);
  ck_assert_int_eq(mission_node_failed(nd), 1);
  close_streams();
  const char *second = strchr(g_out, '\n') + 1;
  ck_assert_str_eq(second,
      "op 2/3 path goal [0.3 0.3 0.5] (2 points): LOCKED STALLED_UNRESOLVED \"as the "
      "strategic level says\" at sim 4.000 s, distance 234 mm, 3 unlocking attempts "
      "(GAIN_WEIGHTING, INTERMEDIATE_POINT, ?), held by object 17\n"
      "mission FAILED at op 2/3: LOCKED STALLED_UNRESOLVED\n");
  mission_node_destroy(nd);
}
END_TEST

START_TEST(failed_ends_the_mission)
{
  mission_node_t *nd = mission(100);
  status(nd, 1, FAILED, FIRAS_ACTION_STATUS_T_REASON_BAD_ACTION, 0);
  ck_assert_int_eq(mission_node_poll(nd, 0, 0), MISSION_DONE);
  ck_assert_int_eq(mission_node_failed(nd), 1);
  /* nothing after the end */
  status(nd, 2, DONE, REACHED, 0);
  ck_assert_int_eq(mission_node_poll(nd, 1 * MS, 0), MISSION_DONE);
  close_streams();
  ck_assert_msg(strstr(g_out, "op 1/3 move goal [0.5 0 0.4]: FAILED BAD_ACTION") == g_out,
                "%s", g_out);
  ck_assert_msg(strstr(g_out, "\nmission FAILED at op 1/3: FAILED BAD_ACTION\n") != NULL,
                "%s", g_out);
  ck_assert_ptr_null(strstr(g_out, "op 2/3"));
  mission_node_destroy(nd);
}
END_TEST

START_TEST(silent_strategic_then_wall_timeout)
{
  mission_node_t *nd = mission(5);
  int published = 0;
  for (int64_t t = 0; t <= 5000 * MS; t += 10 * MS)
    published += mission_node_poll(nd, t, 0) == MISSION_PUBLISH;
  ck_assert_int_eq(published, 101); /* every 50 ms: nobody acknowledged */
  fflush(lg);
  ck_assert_str_eq(g_log, "firas-decision: no status for action 1 after 2 s (is "
                   "firas-strategic running?)\n");
  ck_assert_int_eq(mission_node_poll(nd, 5000 * MS + 1, 0), MISSION_DONE);
  ck_assert_int_eq(mission_node_failed(nd), 1);
  close_streams();
  ck_assert_str_eq(g_out, "op 1/3 move goal [0.5 0 0.4]: WALL_TIMEOUT, no status for "
                   "action 1 (is firas-strategic running?)\n"
                   "mission FAILED at op 1/3: WALL_TIMEOUT\n");
  mission_node_destroy(nd);
}
END_TEST

START_TEST(stale_action_ids_ignored)
{
  mission_node_t *nd = mission(100);
  ck_assert_int_eq(mission_node_poll(nd, 0, 0), MISSION_PUBLISH);
  /* statuses of other actions (a previous run's, a future id) change nothing */
  status(nd, 7, DONE, REACHED, 100000);
  status(nd, 2, FAILED, FIRAS_ACTION_STATUS_T_REASON_TIMEOUT, 200000);
  status(nd, -1, LOCKED, NONE, 300000);
  ck_assert_int_eq(mission_node_poll(nd, 50 * MS, 0), MISSION_PUBLISH); /* no ack yet */
  ck_assert_int_eq(mission_node_action(nd)->action_id, 1);
  ck_assert_int_eq(mission_node_action(nd)->utime, 300000); /* but sim time is sim time */
  status(nd, 1, RUNNING, NONE, 400000);
  ck_assert_int_eq(mission_node_poll(nd, 100 * MS, 0), MISSION_PUBLISH);
  ck_assert_int_eq(mission_node_poll(nd, 340 * MS, 0), 0); /* acknowledged: 250 ms */
  close_streams();
  ck_assert_str_eq(g_out, "");
  mission_node_destroy(nd);
}
END_TEST

START_TEST(wall_timeout_while_running_and_signal)
{
  mission_node_t *nd = mission(1);
  status(nd, 1, UNLOCKING, NONE, 800000);
  ck_assert_int_eq(mission_node_poll(nd, 999 * MS, 0), MISSION_PUBLISH);
  ck_assert_int_eq(mission_node_poll(nd, 1001 * MS, 0), MISSION_DONE);
  close_streams();
  ck_assert_str_eq(g_out, "op 1/3 move goal [0.5 0 0.4]: WALL_TIMEOUT (last state "
                   "UNLOCKING NONE) \"as the strategic level says\" at sim 0.800 s, "
                   "distance 1.1 mm, no unlocking attempt\n"
                   "mission FAILED at op 1/3: WALL_TIMEOUT\n");
  mission_node_destroy(nd);

  nd = mission(100);
  status(nd, 1, DONE, REACHED, 1000);
  ck_assert_int_eq(mission_node_poll(nd, 10 * MS, 1), MISSION_DONE);
  ck_assert_int_eq(mission_node_failed(nd), 1);
  mission_node_waited(nd, 1); /* nothing after the end */
  close_streams();
  ck_assert_msg(strstr(g_out, "op 2/3 path goal [0.3 0.3 0.5] (2 points): INTERRUPTED, "
                       "no status for action 2") != NULL, "%s", g_out);
  mission_node_destroy(nd);

  nd = mission(100);
  mission_node_waited(nd, 1);
  ck_assert_int_eq(mission_node_poll(nd, 0, 0), MISSION_DONE);
  close_streams();
  ck_assert_msg(strstr(g_out, "mission FAILED at op 1/3: LCM_ERROR\n") != NULL, "%s", g_out);
  mission_node_destroy(nd);
}
END_TEST

START_TEST(create_rejects)
{
  mission_node_t *nd = mission(100);
  mission_node_destroy(nd);
  close_streams();
  FILE *f = fopen("/dev/null", "w");
  ck_assert_int_eq(mission_node_create(&sc, 0, 0, f, f, &nd), FIRAS_ERR_INVALID_ARG);
  ck_assert_ptr_null(nd);
  ck_assert_int_eq(mission_node_create(NULL, 1, 0, f, f, &nd), FIRAS_ERR_INVALID_ARG);
  ck_assert_int_eq(mission_node_create(&sc, 1, 0, NULL, f, &nd), FIRAS_ERR_INVALID_ARG);
  ck_assert_int_eq(mission_node_create(&sc, 1, 0, f, f, NULL), FIRAS_ERR_INVALID_ARG);
  sc.plan[2].num_via = FIRAS_MAX_VIA + 1; /* an op that does not fit an ACTION */
  ck_assert_int_eq(mission_node_create(&sc, 1, 0, f, f, &nd), FIRAS_ERR_INVALID_ARG);
  ck_assert_ptr_null(nd);
  mission_node_destroy(NULL);
  fclose(f);
}
END_TEST

const firas_tcase_t firas_tcases[] = {
    {"decision", "mission_node", 0, NULL, NULL,
     {FIRAS_TEST(every_op_done_in_order), FIRAS_TEST(locked_ends_the_mission),
      FIRAS_TEST(failed_ends_the_mission), FIRAS_TEST(silent_strategic_then_wall_timeout),
      FIRAS_TEST(stale_action_ids_ignored), FIRAS_TEST(wall_timeout_while_running_and_signal),
      FIRAS_TEST(create_rejects)}},
    {NULL}};
