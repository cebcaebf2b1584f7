/* Why the arm stalled (stall.h): the causes at the last STALLED status. */
#include "firas/stall.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

/* Appends to out (bounded), "; " before every cause but the first. */
typedef struct {
  char *out;
  size_t len, used;
  int causes;
} text_t;

static void say(text_t *t, int cause, const char *fmt, ...)
{
  if (t->used + 1 >= t->len)
    return;
  if (cause && t->causes++)
    t->used += (size_t)snprintf(t->out + t->used, t->len - t->used, "; ");
  if (t->used + 1 >= t->len)
    return;
  va_list ap;
  va_start(ap, fmt);
  int n = vsnprintf(t->out + t->used, t->len - t->used, fmt, ap);
  va_end(ap);
  if (n > 0)
    t->used = t->used + (size_t)n < t->len ? t->used + (size_t)n : t->len - 1;
}

/* The last STALLED status of the tasks up to `until` (*stalled 1), else
 * their last status up to it (*stalled 2), else NULL (*stalled 0). */
static const firas_exec_status_t *last_stall(const firas_log_t *log, int64_t first,
                                             int64_t last, int64_t until, int *stalled)
{
  const firas_exec_status_t *latest = NULL;
  for (int k = log->num_statuses - 1; k >= 0; k--) {
    const firas_exec_status_t *s = &log->statuses[k];
    int in = ((first == 0 && last == 0) || (s->task_id >= first && s->task_id <= last)) &&
             s->utime <= until;
    if (in && s->state == FIRAS_EXEC_STATUS_T_STALLED) {
      *stalled = 1;
      return s;
    }
    if (in && !latest)
      latest = s;
  }
  *stalled = latest ? 2 : 0;
  return latest;
}

/* The state of that tick (the last logged), or NULL. */
static const firas_arm_state_t *state_at(const firas_log_t *log, int64_t tick)
{
  for (int k = log->num_states - 1; k >= 0; k--)
    if (log->states[k].tick == tick)
      return &log->states[k];
  return NULL;
}

/* The nearest object inside its influence, and the PSP it pushes on. */
static void objects(const firas_scenario_t *sc, const firas_exec_task_t *task,
                    const firas_exec_status_t *st, text_t *t)
{
  int best = -1;
  for (int k = 0; k < st->num_objects && k < task->num_objects; k++)
    if (st->clearance[k] < task->objects[k].influence &&
        (best < 0 || st->clearance[k] < st->clearance[best]))
      best = k;
  if (best < 0)
    return;
  const int id = task->object_ids[best], psp = st->closest_psp[best];
  const int link = psp >= 0 && psp < task->num_psps ? task->psps[psp].link : -1;
  char name[FIRAS_NAME_LEN + 16];
  if (id >= 0 && id < sc->num_objects)
    snprintf(name, sizeof name, "\"%s\"", sc->objects[id].name);
  else
    snprintf(name, sizeof name, "%d of the task", best);
  say(t, 1, "object %s pushes back on PSP %d", name, psp);
  if (link >= 0 && link < sc->num_joints)
    say(t, 0, " (link \"%s\")", sc->joints[link].name);
  say(t, 0, ", clearance %.1f mm", 1e3 * st->clearance[best]);
}

/* Joints inside their limit barrier (q within rho_q of a limit). */
static void barriers(const firas_scenario_t *sc, const firas_exec_task_t *task,
                     const firas_arm_state_t *s, text_t *t)
{
  if (!(task->eta_q > 0))
    return;
  for (int j = 0; j < s->num_joints && j < sc->num_joints && j < task->num_joints; j++) {
    const firas_joint_spec_t *js = &sc->joints[j];
    const double lo = s->q[j] - js->lower, hi = js->upper - s->q[j];
    if (fmin(lo, hi) < task->rho_q[j])
      say(t, 1, "joint \"%s\" in its %s limit barrier (%.4g %s from the limit)", js->name,
          lo < hi ? "lower" : "upper", fmin(lo, hi),
          js->type == FIRAS_JOINT_PRISMATIC ? "m" : "rad");
  }
}

/* Joints whose applied torque is at its effort limit. */
static void saturation(const firas_scenario_t *sc, const firas_arm_state_t *s, text_t *t)
{
  int any = 0;
  for (int j = 0; j < s->num_joints && j < sc->num_joints; j++)
    if (fabs(s->tau[j]) >= sc->joints[j].effort * (1 - 1e-9)) {
      if (!any++)
        say(t, 1, "torque at its effort limit on");
      say(t, 0, "%s joint \"%s\"", any > 1 ? "," : "", sc->joints[j].name);
    }
}

firas_status_t firas_stall_cause(const firas_scenario_t *sc, const firas_log_t *log,
                                 int64_t first_task_id, int64_t last_task_id,
                                 int64_t until_utime, int *stalled, char *out,
                                 size_t out_len)
{
  if (!sc || !log || !stalled || !out || out_len == 0)
    return FIRAS_ERR_INVALID_ARG;
  out[0] = '\0';
  const firas_exec_status_t *st =
      last_stall(log, first_task_id, last_task_id, until_utime, stalled);
  if (!st)
    return FIRAS_OK;
  text_t t = {out, out_len, 0, 0};
  const firas_exec_task_t *task = firas_log_task(log, st->task_id);
  const firas_arm_state_t *s = state_at(log, st->tick);
  if (task)
    objects(sc, task, st, &t);
  if (task && s)
    barriers(sc, task, s, &t);
  if (s)
    saturation(sc, s, &t);
  if (t.causes == 0)
    say(&t, 0, "nothing pushes back: no object within its influence, no joint in a "
               "limit barrier, no torque at its effort limit");
  return FIRAS_OK;
}
