/* The mission's lines on the node's output and its MISSION_STATUS. */
#include "mission_internal.h"

#include <stdio.h>
#include <string.h>

#include "firas/bus.h"

/* ", 2 unlocking attempts (gain weighting, intermediate point)" and, when
 * the status names them, ", held by \"wall\"" into buf. */
static void attempts_text(const mission_node_t *nd, char *buf, size_t n)
{
  const seen_t *s = &nd->s;
  size_t k = 0;
  if (s->num_attempts == 0)
    k += (size_t)snprintf(buf, n, ", no unlocking attempt");
  else
    k += (size_t)snprintf(buf, n, ", %d unlocking attempt%s (", (int)s->num_attempts,
                          s->num_attempts == 1 ? "" : "s");
  for (int i = 0; i < s->num_attempts && i < KINDS_KEPT && k < n; i++)
    k += (size_t)snprintf(buf + k, n - k, "%s%s", i ? ", " : "", firas_unlock_kind_name(s->kinds[i]));
  if (s->num_attempts > KINDS_KEPT && k < n)
    k += (size_t)snprintf(buf + k, n - k, ", ...");
  if (s->num_attempts > 0 && k < n)
    k += (size_t)snprintf(buf + k, n - k, ")");
  for (int i = 0; i < s->num_holding && i < HOLDING_KEPT && k < n; i++) {
    const int o = s->holding[i];
    const char *pre = i ? ", " : ", held by ";
    if (o >= 0 && o < nd->sc->num_objects)
      k += (size_t)snprintf(buf + k, n - k, "%s\"%s\"", pre, nd->sc->objects[o].name);
    else
      k += (size_t)snprintf(buf + k, n - k, "%sobject %d", pre, o);
  }
}

/* "op 2/3 path goal [x y z] (4 points)"; the hold policy's "hold after op 2/3 ..." */
static void op_text(const mission_node_t *nd, char *buf, size_t n)
{
  static const char *const names[] = {"move", "path", "hold"};
  const firas_plan_op_t *op = nd->holding ? &nd->work : &nd->sc->plan[nd->op];
  int k = snprintf(buf, n, "%sop %d/%d %s goal [%g %g %g]", nd->holding ? "hold after " : "",
                   nd->op + 1, nd->sc->num_ops, names[op->op], op->goal[0], op->goal[1],
                   op->goal[2]);
  if (k < 0 || (size_t)k >= n)
    return;
  if (op->op == FIRAS_OP_PATH)
    snprintf(buf + k, n - (size_t)k, " (%d point%s)", op->num_path,
             op->num_path == 1 ? "" : "s");
  else if (op->op == FIRAS_OP_HOLD)
    snprintf(buf + k, n - (size_t)k, " for %g s", op->hold_s);
}

void mission_report_action(mission_node_t *nd, const char *outcome)
{
  const seen_t *s = &nd->s;
  char what[160], tail[512], state[96];
  op_text(nd, what, sizeof what);
  if (!s->seen) {
    fprintf(nd->out, "%s: %s, no status for action %lld (is firas-strategic "
            "running?)\n", what, outcome, (long long)nd->action.action_id);
  } else {
    attempts_text(nd, tail, sizeof tail);
    if (outcome)
      snprintf(state, sizeof state, "%s (last state %s %s)", outcome,
               firas_action_state_name(s->state), firas_action_reason_name(s->reason));
    else
      snprintf(state, sizeof state, "%s %s", firas_action_state_name(s->state),
               firas_action_reason_name(s->reason));
    fprintf(nd->out, "%s: %s%s%s%s at sim %.3f s, distance %.3g mm%s\n", what, state,
            s->detail[0] ? " \"" : "", s->detail, s->detail[0] ? "\"" : "",
            s->utime * 1e-6, s->distance * 1e3, tail);
  }
  snprintf(nd->detail, sizeof nd->detail, "%s: %s", what,
           s->seen ? firas_action_state_name(s->state) : outcome ? outcome : "");
  fflush(nd->out);
}

void mission_report_failure(mission_node_t *nd, int8_t reason, const char *why)
{
  const int k = nd->op;
  fprintf(nd->out, "op %d/%d FAILED %s (%s) after %d action%s, %d replan%s; policy %s\n",
          k + 1, nd->sc->num_ops, firas_mission_reason_name(reason), why,
          (int)nd->op_attempts[k], nd->op_attempts[k] == 1 ? "" : "s",
          (int)nd->op_replans[k], nd->op_replans[k] == 1 ? "" : "s",
          firas_mission_policy_name(nd->sc->mission.on_failure + 1));
  snprintf(nd->detail, sizeof nd->detail, "op %d/%d FAILED %s: %s", k + 1,
           nd->sc->num_ops, firas_mission_reason_name(reason), why);
  fflush(nd->out);
}

void mission_report_mission(mission_node_t *nd)
{
  const int n = nd->sc->num_ops;
  int done = 0;
  for (int k = 0; k < n; k++)
    done += nd->op_state[k] == FIRAS_MISSION_STATUS_T_OP_DONE;
  if (nd->outcome == FIRAS_MISSION_STATUS_T_OUTCOME_DONE) {
    fprintf(nd->out, "mission DONE: %d/%d ops, %d replan%s\n", n, n, nd->replans,
            nd->replans == 1 ? "" : "s");
  } else {
    const int f = nd->failed_op >= 0 ? nd->failed_op : nd->op < n ? nd->op : n - 1;
    fprintf(nd->out, "mission %s at op %d/%d: %s (%d/%d ops done, %d replan%s)\n",
            firas_mission_outcome_name(nd->outcome), f + 1, n,
            firas_mission_reason_name(nd->op_reason[f]), done, n, nd->replans,
            nd->replans == 1 ? "" : "s");
  }
  fflush(nd->out);
}

void mission_fill_status(mission_node_t *nd)
{
  firas_mission_status_t *m = &nd->status;
  m->utime = nd->latest_utime;
  m->sequence = nd->sequence;
  m->outcome = nd->outcome;
  m->policy = (int8_t)(nd->sc->mission.on_failure + 1); /* STOP = 1, ... */
  m->current_op = nd->done ? -1 : nd->op;
  m->action_id = nd->done ? 0 : nd->action.action_id;
  m->replans = nd->replans;
  m->failed_op = nd->failed_op;
  m->detail = nd->detail;
  m->num_ops = nd->sc->num_ops;
  m->op_state = nd->op_state;
  m->op_reason = nd->op_reason;
  m->op_attempts = nd->op_attempts;
  m->op_replans = nd->op_replans;
  m->op_start_utime = nd->op_start;
  m->op_end_utime = nd->op_end;
  m->run_id = nd->run_id;
  m->instance_id = nd->instance_id;
  m->foreign_messages = nd->foreign;
}
