/* What an action that ended LOCKED or FAILED leads to (mission_node.h's
 * table): a global replan, the same action again, or the mission's
 * failure policy. */
#include "mission_internal.h"

#include <stdio.h>
#include <string.h>

#include "firas/bus.h"

/* The reasons a resend may cure: a timeout (a fresh one, from where the
 * arm is), an execution level that was silent or a strategic level that
 * was stopped (restarted meanwhile, they pick the action up), an attitude
 * lost (the attitude potential pulls it back at the start). */
static int resend_cures(int8_t reason)
{
  switch (reason) {
  case FIRAS_ACTION_STATUS_T_REASON_TIMEOUT:
  case FIRAS_ACTION_STATUS_T_REASON_EXECUTION_SILENT:
  case FIRAS_ACTION_STATUS_T_REASON_ATTITUDE_LOST:
  case FIRAS_ACTION_STATUS_T_REASON_INTERRUPTED: return 1;
  default: return 0; /* BAD_ACTION, PLANT_FAULT, ...: never */
  }
}

/* The next ACTION for the op, nd->work as it is now. */
static void send_next(mission_node_t *nd, const char *what)
{
  const int k = nd->op;
  const int n = ++nd->op_attempts[k];
  snprintf(nd->detail, sizeof nd->detail, "op %d/%d: %s (action %lld)", k + 1,
           nd->sc->num_ops, what, (long long)mission_action_id(nd, k, n));
  fprintf(nd->out, "op %d/%d: retry %d of %d: %s\n", k + 1, nd->sc->num_ops, n - 1,
          nd->sc->plan[k].retries, what);
  if (mission_send(nd, mission_action_id(nd, k, n)) != 0)
    mission_fail_op(nd, FIRAS_MISSION_STATUS_T_REASON_BAD_ACTION,
                    "the retry does not fit an ACTION");
}

/* The tool goal of a replan and the op's points it keeps: PATH keeps its
 * points from strategic's path_index on (counted after the action's
 * via-points) and the plan leads to the first of them; the others, to
 * their goal. */
static const double *replan_target(mission_node_t *nd)
{
  firas_plan_op_t *w = &nd->work;
  if (w->op != FIRAS_OP_PATH)
    return w->goal;
  int from = nd->s.path_index - w->num_via;
  from = from < 0 ? 0 : from >= w->num_path ? w->num_path - 1 : from;
  memmove(w->path, w->path + from, (size_t)(w->num_path - from) * sizeof w->path[0]);
  memmove(w->path_tolerance, w->path_tolerance + from,
          (size_t)(w->num_path - from) * sizeof w->path_tolerance[0]);
  w->num_path -= from;
  w->path_tolerance[w->num_path - 1] = w->tolerance;
  return w->path[0];
}

static int8_t replan_reason(replan_outcome_t o)
{
  return o == REPLAN_START_INVALID ? FIRAS_MISSION_STATUS_T_REASON_START_INVALID
                                   : FIRAS_MISSION_STATUS_T_REASON_NO_PATH;
}

/* LOCKED: plan from the lock's q to the target; the via-points go down. */
static void replan(mission_node_t *nd)
{
  static replan_result_t r; /* ~2 kB; one node per process */
  const seen_t *s = &nd->s;
  if (!nd->opt.replan) {
    mission_fail_op(nd, s->reason, "replanning is off");
    return;
  }
  if (s->num_q != nd->sc->num_joints) {
    mission_fail_op(nd, FIRAS_MISSION_STATUS_T_REASON_START_INVALID,
                    "the LOCKED status carries no joint configuration");
    return;
  }
  const double *target = replan_target(nd);
  firas_status_t st = nd->opt.replan(nd->opt.replan_user, s->q, target, &r);
  nd->replans++;
  nd->op_replans[nd->op]++;
  nd->changed = 1;
  if (st != FIRAS_OK) {
    mission_fail_op(nd, FIRAS_MISSION_STATUS_T_REASON_PLANNER_ERROR, firas_strerror(st));
    return;
  }
  if (r.outcome != REPLAN_FOUND) {
    mission_fail_op(nd, replan_reason(r.outcome), r.detail);
    return;
  }
  firas_plan_op_t *w = &nd->work;
  w->num_via = r.num_via;
  for (int i = 0; i < r.num_via; i++) {
    memcpy(w->via[i].point, r.via[i], sizeof w->via[i].point);
    memcpy(w->via[i].q, r.posture[i], sizeof w->via[i].q);
    w->via[i].has_q = 1;
  }
  w->posture_gain = nd->sc->mission.posture_gain;
  char what[DETAIL_LEN];
  snprintf(what, sizeof what, "replan %d: %s", nd->op_replans[nd->op], r.detail);
  send_next(nd, what);
}

void mission_retry(mission_node_t *nd)
{
  const seen_t *s = &nd->s;
  const int k = nd->op;
  const int left = nd->op_attempts[k] <= nd->sc->plan[k].retries;
  const int locked = s->state == FIRAS_ACTION_STATUS_T_STATE_LOCKED;
  if (!locked && !resend_cures(s->reason)) {
    mission_fail_op(nd, s->reason, "never retried");
    return;
  }
  if (!left) {
    mission_fail_op(nd, s->reason, "no retry left");
    return;
  }
  if (locked) {
    replan(nd);
    return;
  }
  char what[96];
  snprintf(what, sizeof what, "the same action again after %s",
           firas_action_reason_name(s->reason));
  send_next(nd, what);
}
