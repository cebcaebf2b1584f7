/*
 * A stand-in for firas-strategic, for firas-decision's bus tests: on
 * PREFIX+ACTION it reads each action with the codec (as strategic does)
 * and prints one line per message received, "action ID op OP utime U
 * ok|bad: WHY", so the test judges what crossed the bus. For each new
 * action_id it answers on PREFIX+ACTION_STATUS: RUNNING at once, then,
 * after HOLD_MS of wall time, DONE (or LOCKED for action LOCK_ID, or
 * FAILED BAD_ACTION if the codec rejected it). It exits after RUN_MS.
 *
 * usage: fake_strategic SCENARIO PREFIX LOCK_ID HOLD_MS RUN_MS
 */
#include <lcm/lcm.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "firas/action.h"
#include "firas/bus.h"
#include "firas_action_status_t.h"
#include "firas_unlock_attempt_t.h"

static firas_scenario_t sc;
static double lo[FIRAS_MAX_JOINTS], hi[FIRAS_MAX_JOINTS];
static char ch_status[FIRAS_CHANNEL_MAX];
static int64_t lock_id, hold_ns;

static struct {
  int64_t id, since_ns, utime;
  int bad, answered;
  char why[200];
  int64_t holder; /* the decision instance whose action it answers */
} cur;

static void publish(lcm_t *lcm, int8_t state, int8_t reason, const char *detail)
{
  firas_unlock_attempt_t att[2];
  memset(att, 0, sizeof att);
  att[0].kind = FIRAS_UNLOCK_ATTEMPT_T_KIND_GAIN_WEIGHTING;
  att[1].kind = FIRAS_UNLOCK_ATTEMPT_T_KIND_INTERMEDIATE_POINT;
  int32_t holding[1] = {0};
  firas_action_status_t m = {
      .utime = cur.utime + 1000000, .action_id = cur.id, .state = state,
      .reason = reason, .detail = (char *)detail, .distance = 0.0011,
      .num_stages = 1, .num_attempts = cur.id == lock_id ? 2 : 0, .attempts = att,
      .num_holding = cur.id == lock_id, .holding = holding,
      .instance_id = 0x57a7, .action_holder_id = cur.holder};
  firas_action_status_t_publish(lcm, ch_status, &m);
}

static void on_action(const lcm_recv_buf_t *rbuf, const char *channel,
                      const firas_action_t *msg, void *user)
{
  (void)rbuf;
  (void)channel;
  static firas_plan_op_t op;
  char why[200] = "";
  firas_status_t st =
      firas_action_to_op(msg, sc.num_joints, lo, hi, &op, why, sizeof why);
  printf("action %lld op %d utime %lld %s%s\n", (long long)msg->action_id,
         (int)msg->op, (long long)msg->utime, st == FIRAS_OK ? "ok" : "bad: ", why);
  fflush(stdout);
  if (msg->action_id <= cur.id)
    return; /* a republication */
  cur.id = msg->action_id;
  cur.holder = msg->instance_id;
  cur.since_ns = firas_wall_ns();
  cur.utime = msg->utime;
  cur.bad = st != FIRAS_OK;
  cur.answered = 0;
  snprintf(cur.why, sizeof cur.why, "%s", why);
  publish(user, FIRAS_ACTION_STATUS_T_STATE_RUNNING, FIRAS_ACTION_STATUS_T_REASON_NONE,
          "running");
}

static void answer(lcm_t *lcm)
{
  if (cur.id == 0 || cur.answered || firas_wall_ns() - cur.since_ns < hold_ns)
    return;
  cur.answered = 1;
  if (cur.bad)
    publish(lcm, FIRAS_ACTION_STATUS_T_STATE_FAILED,
            FIRAS_ACTION_STATUS_T_REASON_BAD_ACTION, cur.why);
  else if (cur.id == lock_id)
    publish(lcm, FIRAS_ACTION_STATUS_T_STATE_LOCKED,
            FIRAS_ACTION_STATUS_T_REASON_STALLED_UNRESOLVED, "held by the wall");
  else
    publish(lcm, FIRAS_ACTION_STATUS_T_STATE_DONE,
            FIRAS_ACTION_STATUS_T_REASON_GOAL_REACHED, "goal reached");
}

int main(int argc, char **argv)
{
  char err[FIRAS_ERR_LEN], ch_action[FIRAS_CHANNEL_MAX];
  if (argc != 6) {
    fprintf(stderr, "usage: fake_strategic SCENARIO PREFIX LOCK_ID HOLD_MS RUN_MS\n");
    return 2;
  }
  if (firas_scenario_load(argv[1], &sc, err, sizeof err) != FIRAS_OK) {
    fprintf(stderr, "fake_strategic: %s\n", err);
    return 2;
  }
  for (int j = 0; j < sc.num_joints; j++)
    lo[j] = sc.joints[j].lower, hi[j] = sc.joints[j].upper;
  firas_channel_name(ch_action, sizeof ch_action, argv[2], FIRAS_CH_ACTION);
  firas_channel_name(ch_status, sizeof ch_status, argv[2], FIRAS_CH_ACTION_STATUS);
  lock_id = atoll(argv[3]);
  hold_ns = atoll(argv[4]) * 1000000LL;
  const int64_t end = firas_wall_ns() + atoll(argv[5]) * 1000000LL;
  lcm_t *lcm = lcm_create(NULL);
  if (!lcm)
    return 1;
  firas_action_t_subscribe(lcm, ch_action, on_action, lcm);
  while (firas_wall_ns() < end) {
    lcm_handle_timeout(lcm, 10);
    answer(lcm);
  }
  lcm_destroy(lcm);
  return 0;
}
