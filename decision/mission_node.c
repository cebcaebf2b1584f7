/* firas-decision's logic (mission_node.h): no LCM here. The lines and the
 * MISSION_STATUS are written by mission_report.c, the journal by
 * mission_journal.c. */
#include "mission_internal.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "firas/action.h"
#include "firas/bus.h"

#define FIRST_REPUBLISH_NS 50000000LL /* until a status carries the action */
#define REPUBLISH_NS 250000000LL      /* then */
#define STATUS_PERIOD_NS 250000000LL /* MISSION_STATUS at least this often: a
                                      restarted decision is known within 1 s of
                                      the old one's silence (FIRAS_HOLDER_SILENT_NS) */
#define SILENT_NOTE_NS 2000000000LL   /* a log line after this much silence */
#define HOLD_TIMEOUT_MARGIN_S 10.0    /* the hold policy's HOLD: timeout - hold_s */
#define HOLD_TOLERANCE_MIN_M 0.01     /* ... and its tolerance at least */

mission_options_t mission_options_default(void)
{
  return (mission_options_t){.wall_timeout_s = 300, .out = stdout, .log = stderr};
}

int64_t mission_action_id(const mission_node_t *nd, int op, int attempt) /* attempt 1, 2, ...; 999: hold */
{
  return nd->id_base + (int64_t)(op + 1) * MISSION_IDS_PER_OP + attempt;
}


/* The binding (mission_node.h): 1 when m is addressed to us (our action's
 * holder is us) and of the strategic instance we follow; else counted. */
static int status_bound(mission_node_t *nd, const firas_action_status_t *m)
{
  if (m->action_holder_id != nd->instance_id) {
    nd->foreign++;
    if (m->action_holder_id != 0 && nd->refused_since_ns < 0)
      nd->refused_since_ns = nd->now_ns, nd->refused_by = m->action_holder_id;
    return 0;
  }
  nd->refused_since_ns = -1;
  const int64_t before = nd->strategic.holder_id;
  int took_over;
  if (!firas_holder_take(&nd->strategic, m->instance_id, nd->now_ns, FIRAS_HOLDER_SILENT_NS,
                         &took_over)) {
    nd->foreign++; /* a second strategic that took our action too */
    return 0;
  }
  if (took_over) /* the first is no news */
    fprintf(nd->log, "firas-decision: ACTION_STATUS from strategic %llx (%s %llx)\n",
            (unsigned long long)m->instance_id, "silent:", (unsigned long long)before);
  nd->run_id = m->run_id;
  return 1;
}

int64_t mission_node_instance_id(const mission_node_t *nd)
{
  return nd->instance_id;
}

void mission_node_on_status(mission_node_t *nd, const firas_action_status_t *m)
{
  if (!status_bound(nd, m))
    return;
  if (m->utime > nd->latest_utime)
    nd->latest_utime = m->utime;
  if (nd->done || m->action_id != nd->action.action_id)
    return;
  seen_t *s = &nd->s;
  if (!s->seen && nd->op < nd->sc->num_ops && nd->op_start[nd->op] < 0)
    nd->op_start[nd->op] = m->utime, nd->changed = 1;
  s->seen = s->fresh = 1;
  s->utime = m->utime;
  s->state = m->state;
  s->reason = m->reason;
  snprintf(s->detail, sizeof s->detail, "%s", m->detail ? m->detail : "");
  for (char *c = s->detail; *c; c++) /* one line, whatever the sender wrote */
    if ((unsigned char)*c < 0x20)
      *c = ' ';
  s->distance = m->distance;
  memcpy(s->tool, m->tool, sizeof s->tool);
  s->path_index = m->path_index;
  s->num_q = m->q && m->num_joints == nd->sc->num_joints ? m->num_joints : 0;
  if (s->num_q)
    memcpy(s->q, m->q, (size_t)s->num_q * sizeof *s->q);
  s->num_attempts = m->attempts && m->num_attempts > 0 ? m->num_attempts : 0;
  for (int i = 0; i < s->num_attempts && i < KINDS_KEPT; i++)
    s->kinds[i] = m->attempts[i].kind;
  s->num_holding = m->holding && m->num_holding > 0 ? m->num_holding : 0;
  for (int i = 0; i < s->num_holding && i < HOLDING_KEPT; i++)
    s->holding[i] = m->holding[i];
}

/* The action in force becomes nd->work under a new id; 0 on success. */
int mission_send(mission_node_t *nd, int64_t id)
{
  if (firas_action_from_op(&nd->work, id, nd->sc->num_joints, &nd->storage,
                           &nd->action) != FIRAS_OK)
    return -1;
  nd->action.instance_id = nd->instance_id, nd->action.run_id = nd->run_id;
  memset(&nd->s, 0, sizeof nd->s);
  nd->next_pub = 0;
  nd->op_start_ns = -1;
  nd->silence_noted = 0;
  nd->changed = 1;
  return 0;
}

/* Op nd->op's first action; 0 on success. */
static int start_op(mission_node_t *nd)
{
  nd->work = nd->sc->plan[nd->op];
  nd->op_state[nd->op] = FIRAS_MISSION_STATUS_T_OP_RUNNING;
  nd->op_attempts[nd->op] = 1;
  return mission_send(nd, mission_action_id(nd, nd->op, 1));
}

/* The mission is over. */
static void end_mission(mission_node_t *nd, int8_t outcome)
{
  nd->outcome = outcome;
  nd->done = 1;
  nd->changed = 1;
  mission_report_mission(nd);
}

/* The next op, or the end of the mission. */
static void next_op(mission_node_t *nd)
{
  if (++nd->op < nd->sc->num_ops) {
    if (start_op(nd) == 0)
      return;
    fprintf(nd->log, "firas-decision: plan[%d] does not fit an ACTION\n", nd->op);
    nd->failed_op = nd->failed_op < 0 ? nd->op : nd->failed_op;
  }
  end_mission(nd, nd->failed_op < 0 ? FIRAS_MISSION_STATUS_T_OUTCOME_DONE
                                    : FIRAS_MISSION_STATUS_T_OUTCOME_FAILED);
}

/* The hold policy's action: a HOLD at the tool point of the last status. */
static void start_hold(mission_node_t *nd)
{
  const firas_plan_op_t *op = &nd->sc->plan[nd->op];
  memset(&nd->work, 0, sizeof nd->work);
  nd->work.op = FIRAS_OP_HOLD;
  memcpy(nd->work.goal, nd->s.seen ? nd->s.tool : op->goal, sizeof nd->work.goal);
  nd->work.tolerance = fmax(op->tolerance, HOLD_TOLERANCE_MIN_M);
  nd->work.rest_speed = op->rest_speed;
  nd->work.hold_s = nd->sc->mission.hold_s;
  nd->work.timeout_s = nd->sc->mission.hold_s + HOLD_TIMEOUT_MARGIN_S;
  nd->holding = 1;
  nd->outcome = FIRAS_MISSION_STATUS_T_OUTCOME_HOLDING;
  if (mission_send(nd, mission_action_id(nd, nd->op, MISSION_HOLD_ATTEMPT)) != 0)
    end_mission(nd, FIRAS_MISSION_STATUS_T_OUTCOME_FAILED);
}

/* Op nd->op failed for good with `reason`: the mission's policy. */
void mission_fail_op(mission_node_t *nd, int8_t reason, const char *why)
{
  const int k = nd->op;
  nd->op_state[k] = FIRAS_MISSION_STATUS_T_OP_FAILED;
  nd->op_reason[k] = reason;
  nd->op_end[k] = nd->s.seen ? nd->s.utime : nd->latest_utime;
  if (nd->failed_op < 0)
    nd->failed_op = k;
  mission_report_failure(nd, reason, why);
  switch (nd->sc->mission.on_failure) {
  case FIRAS_ON_FAILURE_SKIP: next_op(nd); break;
  case FIRAS_ON_FAILURE_HOLD: start_hold(nd); break;
  default: end_mission(nd, FIRAS_MISSION_STATUS_T_OUTCOME_FAILED); break;
  }
}

/* The mission ends at once (wall timeout, signal, bus): no policy. */
static void abort_mission(mission_node_t *nd, int8_t reason)
{
  mission_report_action(nd, firas_mission_reason_name(reason));
  if (!nd->holding) {
    nd->op_state[nd->op] = FIRAS_MISSION_STATUS_T_OP_FAILED;
    nd->op_reason[nd->op] = reason;
    nd->op_end[nd->op] = nd->latest_utime;
    if (nd->failed_op < 0)
      nd->failed_op = nd->op;
  }
  nd->abort_reason = reason;
  end_mission(nd, FIRAS_MISSION_STATUS_T_OUTCOME_FAILED);
}

/* The action in force ended (its status is in nd->s). */
static void action_ended(mission_node_t *nd)
{
  const seen_t *s = &nd->s;
  mission_report_action(nd, NULL);
  if (nd->holding) {
    end_mission(nd, s->state == FIRAS_ACTION_STATUS_T_STATE_DONE
                        ? FIRAS_MISSION_STATUS_T_OUTCOME_HELD
                        : FIRAS_MISSION_STATUS_T_OUTCOME_FAILED);
  } else if (s->state == FIRAS_ACTION_STATUS_T_STATE_DONE) {
    nd->op_state[nd->op] = FIRAS_MISSION_STATUS_T_OP_DONE;
    nd->op_reason[nd->op] = s->reason;
    nd->op_end[nd->op] = s->utime;
    next_op(nd);
  } else {
    mission_retry(nd); /* mission_retry.c: a replan, a resend, or the policy */
  }
}

/* Refused by strategic for MISSION_REFUSED_NS: the mission ends. */
static void refused(mission_node_t *nd)
{
  char why[160];
  snprintf(why, sizeof why, "not in control: strategic takes decision %llx's actions, "
           "not ours (%llx), for %.3g s of wall time", (unsigned long long)nd->refused_by,
           (unsigned long long)nd->instance_id, MISSION_REFUSED_NS * 1e-9);
  mission_report_failure(nd, FIRAS_MISSION_STATUS_T_REASON_NOT_IN_CONTROL, why);
  abort_mission(nd, FIRAS_MISSION_STATUS_T_REASON_NOT_IN_CONTROL);
}

int mission_node_poll(mission_node_t *nd, int64_t now_ns, int stopping)
{
  int ask = 0;
  nd->now_ns = now_ns;
  if (!nd->done && nd->refused_since_ns >= 0 && now_ns - nd->refused_since_ns > MISSION_REFUSED_NS)
    refused(nd);
  if (!nd->done && stopping)
    abort_mission(nd, FIRAS_MISSION_STATUS_T_REASON_STOPPED);
  else if (!nd->done && now_ns > nd->wall_end)
    abort_mission(nd, FIRAS_MISSION_STATUS_T_REASON_WALL_TIMEOUT);
  if (nd->changed || now_ns >= nd->next_status) {
    if (nd->changed) {
      nd->sequence++;
      mission_journal_write(nd);
    }
    nd->changed = 0;
    nd->next_status = now_ns + STATUS_PERIOD_NS;
    mission_fill_status(nd);
    ask |= MISSION_PUBLISH_STATUS;
  }
  if (nd->done)
    return ask | MISSION_DONE;
  if (nd->op_start_ns < 0)
    nd->op_start_ns = now_ns;
  if (!nd->s.seen && !nd->silence_noted && now_ns - nd->op_start_ns >= SILENT_NOTE_NS) {
    fprintf(nd->log, "firas-decision: no status for action %lld after %.0f s "
            "(is firas-strategic running?)\n", (long long)nd->action.action_id,
            SILENT_NOTE_NS * 1e-9);
    nd->silence_noted = 1;
  }
  if (now_ns < nd->next_pub)
    return ask;
  nd->next_pub = now_ns + (nd->s.seen ? REPUBLISH_NS : FIRST_REPUBLISH_NS);
  nd->action.utime = nd->latest_utime;
  nd->action.instance_id = nd->instance_id;
  nd->action.run_id = nd->run_id;
  nd->action.answers_tick = -1; /* not an answer: real time */
  return ask | MISSION_PUBLISH;
}

void mission_node_waited(mission_node_t *nd, int lcm_failed)
{
  if (nd->done)
    return;
  if (lcm_failed) {
    abort_mission(nd, FIRAS_MISSION_STATUS_T_REASON_LCM_ERROR);
    return;
  }
  if (!nd->s.fresh)
    return;
  nd->s.fresh = 0;
  switch (nd->s.state) {
  case FIRAS_ACTION_STATUS_T_STATE_DONE:
  case FIRAS_ACTION_STATUS_T_STATE_LOCKED:
  case FIRAS_ACTION_STATUS_T_STATE_FAILED: action_ended(nd); break;
  default: break; /* IDLE, RUNNING, UNLOCKING: it goes on */
  }
}

static int check_options(const firas_scenario_t *sc, const mission_options_t *o)
{
  return sc && o && o->out && o->log && o->wall_timeout_s > 0 && sc->num_ops >= 1 &&
         sc->num_ops <= FIRAS_MAX_PLAN;
}

firas_status_t mission_node_create(const firas_scenario_t *sc,
                                   const mission_options_t *opt,
                                   mission_node_t **node)
{
  if (!node)
    return FIRAS_ERR_INVALID_ARG;
  *node = NULL;
  if (!check_options(sc, opt))
    return FIRAS_ERR_INVALID_ARG;
  mission_node_t *nd = calloc(1, sizeof *nd);
  if (!nd)
    return FIRAS_ERR_NOMEM;
  nd->sc = sc;
  nd->opt = *opt;
  nd->out = opt->out, nd->log = opt->log;
  nd->wall_end = opt->start_ns + (int64_t)(fmin(opt->wall_timeout_s, 1e9) * 1e9);
  nd->failed_op = -1;
  nd->refused_since_ns = -1;
  nd->now_ns = opt->start_ns;
  nd->outcome = FIRAS_MISSION_STATUS_T_OUTCOME_RUNNING;
  if (firas_random_id(&nd->instance_id) != FIRAS_OK) {
    free(nd);
    return FIRAS_ERR_IO;
  }
  for (int k = 0; k < sc->num_ops; k++)
    nd->op_start[k] = nd->op_end[k] = -1;
  /* every op must fit before the mission starts */
  for (nd->op = 0; nd->op < sc->num_ops; nd->op++)
    if (start_op(nd) != 0) {
      free(nd);
      return FIRAS_ERR_INVALID_ARG;
    }
  memset(nd->op_state, 0, sizeof nd->op_state);
  memset(nd->op_attempts, 0, sizeof nd->op_attempts);
  nd->op = 0;
  start_op(nd);
  firas_status_t st = mission_journal_resume(nd);
  if (st != FIRAS_OK) {
    free(nd);
    return st;
  }
  *node = nd;
  return FIRAS_OK;
}

void mission_node_destroy(mission_node_t *node) { free(node); }

const firas_action_t *mission_node_action(const mission_node_t *node)
{
  return &node->action;
}

const firas_action_t *mission_node_answer(mission_node_t *nd, int64_t tick)
{
  nd->action.utime = nd->latest_utime;
  nd->action.answers_tick = tick;
  return &nd->action;
}

const firas_mission_status_t *mission_node_status(const mission_node_t *node)
{
  return &node->status;
}

int mission_node_failed(const mission_node_t *node)
{
  return node->outcome != FIRAS_MISSION_STATUS_T_OUTCOME_DONE;
}
