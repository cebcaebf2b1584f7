/* firas-plan's logic (plan_node.h): no LCM here. */
#include "plan_node.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "firas/bus.h"
#include "firas/task.h"

#define FIRST_REPUBLISH_NS 50000000LL  /* until a status carries the task */
#define REPUBLISH_NS 250000000LL       /* then */

typedef struct {
  int64_t task_id;       /* the task we wait on */
  int seen;              /* a status carried task_id */
  int64_t first_utime;   /* utime of that first status, us */
  firas_exec_status_t last; /* without its arrays */
  int fresh;             /* last is new since the node looked */
  double min_clearance;  /* smallest clearance over the task's statuses, m */
  int min_object;        /* its object (-1: none) */
  int penetration;       /* a status reported a penetration */
} wait_t;

struct plan_node {
  const firas_scenario_t *sc;
  FILE *out, *log;
  int64_t wall_end;
  int op;          /* current op; sc->num_ops once over */
  int done, failed;
  firas_exec_task_t task;
  firas_field_t field;
  firas_task_storage_t storage;
  wait_t w;
  int64_t next_pub;
};

void plan_node_on_status(plan_node_t *nd, const firas_exec_status_t *msg)
{
  wait_t *w = &nd->w;
  if (nd->done || msg->task_id != w->task_id)
    return;
  if (!w->seen) {
    w->seen = 1;
    w->first_utime = msg->utime;
  }
  w->last = *msg;
  /* the arrays are lcm's, valid only during this call */
  w->last.clearance = NULL;
  w->last.closest_psp = NULL;
  for (int i = 0; i < msg->num_objects; i++)
    if (msg->clearance[i] < w->min_clearance) {
      w->min_clearance = msg->clearance[i];
      w->min_object = i;
    }
  w->penetration |= msg->penetration != 0;
  w->fresh = 1;
}

/* The scenario's field of forces into the task (arrays in the node). */
static firas_status_t fill_field(plan_node_t *nd)
{
  firas_status_t st = firas_field_from_scenario(nd->sc, &nd->field);
  if (st != FIRAS_OK)
    return st;
  return firas_task_from_field(&nd->field, nd->sc->num_joints, &nd->storage,
                               &nd->task);
}

/* The task of op nd->op; the previous op's last status gives its utime. */
static void start_op(plan_node_t *nd)
{
  const firas_scenario_t *sc = nd->sc;
  const firas_plan_op_t *op = &sc->plan[nd->op];
  firas_exec_task_t *t = &nd->task;
  memset(t, 0, sizeof *t);
  t->task_id = nd->op + 1;
  memcpy(t->goal, op->goal, sizeof t->goal);
  memcpy(t->kp, sc->control.kp, sizeof t->kp);
  t->xi1 = sc->control.xi1;
  t->xi2 = sc->control.xi2;
  t->tolerance = op->tolerance;
  t->rest_speed = op->rest_speed;
  t->stall_time_s = sc->control.stall_time_s;
  t->utime = nd->w.seen ? nd->w.last.utime : 0;
  if (fill_field(nd) != FIRAS_OK) { /* the loader bounds the counts */
    fprintf(nd->log, "firas-plan: the scenario's field does not fit a task\n");
    nd->failed = nd->done = 1;
    return;
  }
  memset(&nd->w, 0, sizeof nd->w);
  nd->w.task_id = t->task_id;
  nd->w.min_clearance = INFINITY;
  nd->w.min_object = -1;
  nd->next_pub = 0;
}

static void report(const plan_node_t *nd, const char *outcome)
{
  const firas_plan_op_t *op = &nd->sc->plan[nd->op];
  const wait_t *w = &nd->w;
  int i = nd->op, n = nd->sc->num_ops;
  if (w->seen) {
    char field[160] = "";
    if (w->min_object >= 0)
      snprintf(field, sizeof field,
               ", min clearance %.4g m (object %d, the controller's "
               "figure)%s",
               w->min_clearance, w->min_object,
               w->penetration ? ", PENETRATION reported" : "");
    fprintf(nd->out,
            "op %d/%d move goal [%g %g %g]: %s at sim %.3f s (%.3f s after "
            "start), distance %.4g m, speed %.3g m/s, last state %s%s\n",
            i + 1, n, op->goal[0], op->goal[1], op->goal[2], outcome,
            w->last.utime * 1e-6, (w->last.utime - w->first_utime) * 1e-6,
            w->last.distance, w->last.speed,
            firas_exec_state_name(w->last.state), field);
  } else
    fprintf(nd->out,
            "op %d/%d move goal [%g %g %g]: %s, no status for task %lld "
            "(is firas-execution running?)\n",
            i + 1, n, op->goal[0], op->goal[1], op->goal[2], outcome,
            (long long)nd->task.task_id);
  fflush(nd->out);
}

/* The op ends: its line, then the next op or the end of the plan. */
static void finish(plan_node_t *nd, const char *outcome)
{
  report(nd, outcome);
  if (strcmp(outcome, "REACHED") != 0) {
    nd->failed = nd->done = 1;
    return;
  }
  if (++nd->op >= nd->sc->num_ops) {
    nd->done = 1;
    return;
  }
  start_op(nd);
}

int plan_node_poll(plan_node_t *nd, int64_t now_ns, int stopping)
{
  if (!nd->done && stopping)
    finish(nd, "INTERRUPTED");
  else if (!nd->done && now_ns > nd->wall_end)
    finish(nd, "WALL_TIMEOUT");
  if (nd->done)
    return PLAN_DONE;
  if (now_ns < nd->next_pub)
    return 0;
  nd->next_pub = now_ns + (nd->w.seen ? REPUBLISH_NS : FIRST_REPUBLISH_NS);
  return PLAN_PUBLISH;
}

void plan_node_waited(plan_node_t *nd, int lcm_failed)
{
  if (nd->done)
    return;
  if (lcm_failed) {
    finish(nd, "LCM_ERROR");
    return;
  }
  if (!nd->w.fresh)
    return;
  nd->w.fresh = 0;
  const firas_exec_status_t *last = &nd->w.last;
  const double timeout_s = nd->sc->plan[nd->op].timeout_s;
  if (last->state == FIRAS_EXEC_STATUS_T_REACHED)
    finish(nd, "REACHED");
  else if (last->state == FIRAS_EXEC_STATUS_T_STALLED)
    finish(nd, "STALLED");
  else if ((double)(last->utime - nd->w.first_utime) > timeout_s * 1e6)
    finish(nd, "TIMEOUT");
}

firas_status_t plan_node_create(const firas_scenario_t *sc,
                                double wall_timeout_s, int64_t start_ns,
                                FILE *out, FILE *log, plan_node_t **node)
{
  if (!node)
    return FIRAS_ERR_INVALID_ARG;
  *node = NULL;
  if (!sc || !out || !log || !(wall_timeout_s > 0))
    return FIRAS_ERR_INVALID_ARG;
  plan_node_t *nd = calloc(1, sizeof *nd);
  if (!nd)
    return FIRAS_ERR_NOMEM;
  nd->sc = sc;
  nd->out = out;
  nd->log = log;
  nd->wall_end = start_ns + (int64_t)(wall_timeout_s * 1e9);
  if (sc->num_ops > 0)
    start_op(nd);
  else
    nd->done = 1;
  *node = nd;
  return FIRAS_OK;
}

void plan_node_destroy(plan_node_t *node) { free(node); }

const firas_exec_task_t *plan_node_task(const plan_node_t *node)
{
  return &node->task;
}

int plan_node_failed(const plan_node_t *node) { return node->failed; }
