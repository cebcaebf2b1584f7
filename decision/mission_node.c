/* firas-decision's logic (mission_node.h): no LCM here. */
#include "mission_node.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "firas/action.h"
#include "firas/bus.h"
#include "firas_unlock_attempt_t.h"

#define FIRST_REPUBLISH_NS 50000000LL /* until a status carries the action */
#define REPUBLISH_NS 250000000LL      /* then */
#define SILENT_NOTE_NS 2000000000LL   /* a log line after this much silence */
#define KINDS_KEPT 16                 /* attempt kinds named in a line */
#define HOLDING_KEPT 8                /* holding objects named in a line */
#define DETAIL_LEN 256

/* What the latest status of the current action said (no pointers). */
typedef struct {
  int seen;                 /* a status carried the action_id */
  int fresh;                /* new since the node looked */
  int64_t utime;
  int8_t state, reason;
  char detail[DETAIL_LEN];
  double distance;
  int32_t num_attempts;
  int8_t kinds[KINDS_KEPT];
  int32_t num_holding;
  int32_t holding[HOLDING_KEPT];
} seen_t;

struct mission_node {
  const firas_scenario_t *sc;
  FILE *out, *log;
  int64_t wall_end;
  int op;                   /* current op; sc->num_ops once over */
  int done, failed;
  int64_t latest_utime;     /* the latest sim time of any status, us */
  firas_action_t action;
  firas_action_storage_t storage;
  seen_t s;
  int64_t next_pub;
  int64_t op_start_ns;      /* wall time of the op's first poll (-1: none yet) */
  int silence_noted;
};

void mission_node_on_status(mission_node_t *nd, const firas_action_status_t *m)
{
  if (m->utime > nd->latest_utime)
    nd->latest_utime = m->utime;
  if (nd->done || m->action_id != nd->action.action_id)
    return;
  seen_t *s = &nd->s;
  s->seen = s->fresh = 1;
  s->utime = m->utime;
  s->state = m->state;
  s->reason = m->reason;
  snprintf(s->detail, sizeof s->detail, "%s", m->detail ? m->detail : "");
  for (char *c = s->detail; *c; c++) /* one line, whatever the sender wrote */
    if ((unsigned char)*c < 0x20)
      *c = ' ';
  s->distance = m->distance;
  s->num_attempts = m->attempts && m->num_attempts > 0 ? m->num_attempts : 0;
  for (int i = 0; i < s->num_attempts && i < KINDS_KEPT; i++)
    s->kinds[i] = m->attempts[i].kind;
  s->num_holding = m->holding && m->num_holding > 0 ? m->num_holding : 0;
  for (int i = 0; i < s->num_holding && i < HOLDING_KEPT; i++)
    s->holding[i] = m->holding[i];
}

/* The action of op nd->op (id op + 1); 0 on success. */
static int start_op(mission_node_t *nd)
{
  const firas_plan_op_t *op = &nd->sc->plan[nd->op];
  if (firas_action_from_op(op, nd->op + 1, nd->sc->num_joints, &nd->storage,
                           &nd->action) != FIRAS_OK)
    return -1;
  memset(&nd->s, 0, sizeof nd->s);
  nd->next_pub = 0;
  nd->op_start_ns = -1;
  nd->silence_noted = 0;
  return 0;
}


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

/* "op 2/3 path goal [x y z] (4 points)" */
static void op_text(const mission_node_t *nd, char *buf, size_t n)
{
  static const char *const names[] = {"move", "path", "hold"};
  const firas_plan_op_t *op = &nd->sc->plan[nd->op];
  int k = snprintf(buf, n, "op %d/%d %s goal [%g %g %g]", nd->op + 1,
                   nd->sc->num_ops, names[op->op], op->goal[0], op->goal[1],
                   op->goal[2]);
  if (k < 0 || (size_t)k >= n)
    return;
  if (op->op == FIRAS_OP_PATH)
    snprintf(buf + k, n - (size_t)k, " (%d point%s)", op->num_path,
             op->num_path == 1 ? "" : "s");
  else if (op->op == FIRAS_OP_HOLD)
    snprintf(buf + k, n - (size_t)k, " for %g s", op->hold_s);
}

/* The op's line; outcome NULL: the state and reason of its last status. */
static void report(const mission_node_t *nd, const char *outcome)
{
  const seen_t *s = &nd->s;
  char what[160], tail[512], state[64];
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
}

/* The op ends: its line, then the next op or the end of the mission. */
static void finish(mission_node_t *nd, const char *outcome, int ok)
{
  report(nd, outcome);
  const int n = nd->sc->num_ops;
  if (!ok) {
    char why[64];
    if (outcome)
      snprintf(why, sizeof why, "%s", outcome);
    else
      snprintf(why, sizeof why, "%s %s", firas_action_state_name(nd->s.state),
               firas_action_reason_name(nd->s.reason));
    fprintf(nd->out, "mission FAILED at op %d/%d: %s\n", nd->op + 1, n, why);
    nd->failed = nd->done = 1;
  } else if (++nd->op >= n) {
    fprintf(nd->out, "mission DONE: %d/%d ops\n", n, n);
    nd->done = 1;
  } else if (start_op(nd) != 0) {
    fprintf(nd->log, "firas-decision: plan[%d] does not fit an ACTION\n", nd->op);
    nd->failed = nd->done = 1;
  }
  fflush(nd->out);
}

int mission_node_poll(mission_node_t *nd, int64_t now_ns, int stopping)
{
  if (!nd->done && stopping)
    finish(nd, "INTERRUPTED", 0);
  else if (!nd->done && now_ns > nd->wall_end)
    finish(nd, "WALL_TIMEOUT", 0);
  if (nd->done)
    return MISSION_DONE;
  if (nd->op_start_ns < 0)
    nd->op_start_ns = now_ns;
  if (!nd->s.seen && !nd->silence_noted && now_ns - nd->op_start_ns >= SILENT_NOTE_NS) {
    fprintf(nd->log, "firas-decision: no status for action %lld after %.0f s "
            "(is firas-strategic running?)\n", (long long)nd->action.action_id,
            SILENT_NOTE_NS * 1e-9);
    nd->silence_noted = 1;
  }
  if (now_ns < nd->next_pub)
    return 0;
  nd->next_pub = now_ns + (nd->s.seen ? REPUBLISH_NS : FIRST_REPUBLISH_NS);
  nd->action.utime = nd->latest_utime;
  return MISSION_PUBLISH;
}

void mission_node_waited(mission_node_t *nd, int lcm_failed)
{
  if (nd->done)
    return;
  if (lcm_failed) {
    finish(nd, "LCM_ERROR", 0);
    return;
  }
  if (!nd->s.fresh)
    return;
  nd->s.fresh = 0;
  switch (nd->s.state) {
  case FIRAS_ACTION_STATUS_T_STATE_DONE: finish(nd, NULL, 1); break;
  case FIRAS_ACTION_STATUS_T_STATE_LOCKED:
  case FIRAS_ACTION_STATUS_T_STATE_FAILED: finish(nd, NULL, 0); break;
  default: break; /* IDLE, RUNNING, UNLOCKING: it goes on */
  }
}

firas_status_t mission_node_create(const firas_scenario_t *sc,
                                   double wall_timeout_s, int64_t start_ns,
                                   FILE *out, FILE *log, mission_node_t **node)
{
  if (!node)
    return FIRAS_ERR_INVALID_ARG;
  *node = NULL;
  if (!sc || !out || !log || !(wall_timeout_s > 0) || sc->num_ops < 1 ||
      sc->num_ops > FIRAS_MAX_PLAN)
    return FIRAS_ERR_INVALID_ARG;
  mission_node_t *nd = calloc(1, sizeof *nd);
  if (!nd)
    return FIRAS_ERR_NOMEM;
  nd->sc = sc;
  nd->out = out;
  nd->log = log;
  nd->wall_end = start_ns + (int64_t)(fmin(wall_timeout_s, 1e9) * 1e9);
  /* every op must fit before the mission starts */
  for (nd->op = 0; nd->op < sc->num_ops; nd->op++)
    if (start_op(nd) != 0) {
      free(nd);
      return FIRAS_ERR_INVALID_ARG;
    }
  nd->op = 0;
  start_op(nd);
  *node = nd;
  return FIRAS_OK;
}

void mission_node_destroy(mission_node_t *node) { free(node); }

const firas_action_t *mission_node_action(const mission_node_t *node)
{
  return &node->action;
}

int mission_node_failed(const mission_node_t *node) { return node->failed; }
