#include "firas/bus.h"

#include "firas_action_status_t.h"
#include "firas_action_t.h"
#include "firas_unlock_attempt_t.h"
#include "firas_exec_status_t.h"
#include "firas_mission_status_t.h"

#include <errno.h>
#include <math.h>
#include <sys/random.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>
#include <time.h>

firas_status_t firas_channel_name(char *out, size_t out_len,
                                  const char *prefix, const char *base)
{
  if (!out || out_len == 0)
    return FIRAS_ERR_INVALID_ARG;
  int n = snprintf(out, out_len, "%s%s", prefix ? prefix : "", base);
  if (n < 0 || (size_t)n >= out_len) {
    out[0] = '\0';
    return FIRAS_ERR_INVALID_ARG;
  }
  return FIRAS_OK;
}

int firas_all_finite(const double *v, int n)
{
  for (int i = 0; i < n; i++)
    if (!isfinite(v[i]))
      return 0;
  return 1;
}

int64_t firas_wall_ns(void)
{
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (int64_t)ts.tv_sec * 1000000000LL + ts.tv_nsec;
}

firas_status_t firas_random_id(int64_t *out)
{
  if (!out)
    return FIRAS_ERR_INVALID_ARG;
  for (int tries = 0; tries < 8; tries++) {
    uint64_t v = 0;
    ssize_t n = getrandom(&v, sizeof v, 0);
    if (n < 0 && errno == EINTR)
      continue;
    if (n != (ssize_t)sizeof v)
      return FIRAS_ERR_IO;
    if (v != 0) {
      memcpy(out, &v, sizeof *out);
      return FIRAS_OK;
    }
  }
  return FIRAS_ERR_IO;
}

int firas_run_follow(firas_run_follow_t *f, int64_t run_id, int64_t now, int64_t gone,
                     int *restarted)
{
  if (restarted)
    *restarted = 0;
  if (f->have && run_id != f->run_id) {
    if (now - f->seen < gone)
      return 0;
    if (restarted)
      *restarted = 1;
  }
  *f = (firas_run_follow_t){1, run_id, now};
  return 1;
}

int firas_holder_take(firas_holder_t *h, int64_t instance_id, int64_t now, int64_t silent,
                      int *took_over)
{
  if (took_over)
    *took_over = 0;
  if (instance_id == 0)
    return 0;
  if (h->holder_id != 0 && instance_id != h->holder_id) {
    if (now - h->seen < silent)
      return 0;
    if (took_over)
      *took_over = 1;
  }
  *h = (firas_holder_t){instance_id, now};
  return 1;
}

firas_status_t firas_channels_make(firas_channels_t *out, const char *prefix)
{
  if (!out)
    return FIRAS_ERR_INVALID_ARG;
  if (firas_channel_name(out->arm_state, sizeof out->arm_state, prefix,
                         FIRAS_CH_ARM_STATE) ||
      firas_channel_name(out->arm_command, sizeof out->arm_command, prefix,
                         FIRAS_CH_ARM_COMMAND) ||
      firas_channel_name(out->exec_task, sizeof out->exec_task, prefix,
                         FIRAS_CH_EXEC_TASK) ||
      firas_channel_name(out->exec_status, sizeof out->exec_status, prefix,
                         FIRAS_CH_EXEC_STATUS) ||
      firas_channel_name(out->scenario, sizeof out->scenario, prefix,
                         FIRAS_CH_SCENARIO) ||
      firas_channel_name(out->action, sizeof out->action, prefix,
                         FIRAS_CH_ACTION) ||
      firas_channel_name(out->action_status, sizeof out->action_status,
                         prefix, FIRAS_CH_ACTION_STATUS) ||
      firas_channel_name(out->objects, sizeof out->objects, prefix,
                         FIRAS_CH_OBJECTS) ||
      firas_channel_name(out->world, sizeof out->world, prefix,
                         FIRAS_CH_WORLD) ||
      firas_channel_name(out->mission_status, sizeof out->mission_status,
                         prefix, FIRAS_CH_MISSION_STATUS) ||
      firas_channel_name(out->scenario_request, sizeof out->scenario_request,
                         prefix, FIRAS_CH_SCENARIO_REQUEST)) {
    memset(out, 0, sizeof *out);
    return FIRAS_ERR_INVALID_ARG;
  }
  return FIRAS_OK;
}

const char *firas_exec_state_name(int state)
{
  switch (state) {
  case FIRAS_EXEC_STATUS_T_IDLE: return "IDLE";
  case FIRAS_EXEC_STATUS_T_MOVING: return "MOVING";
  case FIRAS_EXEC_STATUS_T_REACHED: return "REACHED";
  case FIRAS_EXEC_STATUS_T_STALLED: return "STALLED";
  case FIRAS_EXEC_STATUS_T_FAULT: return "FAULT";
  case FIRAS_EXEC_STATUS_T_NOT_IN_CONTROL: return "NOT_IN_CONTROL";
  default: return "?";
  }
}

const char *firas_action_state_name(int state)
{
  switch (state) {
  case FIRAS_ACTION_STATUS_T_STATE_IDLE: return "IDLE";
  case FIRAS_ACTION_STATUS_T_STATE_RUNNING: return "RUNNING";
  case FIRAS_ACTION_STATUS_T_STATE_UNLOCKING: return "UNLOCKING";
  case FIRAS_ACTION_STATUS_T_STATE_DONE: return "DONE";
  case FIRAS_ACTION_STATUS_T_STATE_LOCKED: return "LOCKED";
  case FIRAS_ACTION_STATUS_T_STATE_FAILED: return "FAILED";
  default: return "?";
  }
}

const char *firas_action_reason_name(int reason)
{
  switch (reason) {
  case FIRAS_ACTION_STATUS_T_REASON_NONE: return "NONE";
  case FIRAS_ACTION_STATUS_T_REASON_GOAL_REACHED: return "GOAL_REACHED";
  case FIRAS_ACTION_STATUS_T_REASON_HELD: return "HELD";
  case FIRAS_ACTION_STATUS_T_REASON_STALLED_UNRESOLVED: return "STALLED_UNRESOLVED";
  case FIRAS_ACTION_STATUS_T_REASON_TIMEOUT: return "TIMEOUT";
  case FIRAS_ACTION_STATUS_T_REASON_EXECUTION_SILENT: return "EXECUTION_SILENT";
  case FIRAS_ACTION_STATUS_T_REASON_PLANT_FAULT: return "PLANT_FAULT";
  case FIRAS_ACTION_STATUS_T_REASON_BAD_ACTION: return "BAD_ACTION";
  case FIRAS_ACTION_STATUS_T_REASON_ATTITUDE_LOST: return "ATTITUDE_LOST";
  case FIRAS_ACTION_STATUS_T_REASON_INTERRUPTED: return "INTERRUPTED";
  case FIRAS_ACTION_STATUS_T_REASON_SUPERSEDED: return "SUPERSEDED";
  case FIRAS_ACTION_STATUS_T_REASON_NOT_IN_CONTROL: return "NOT_IN_CONTROL";
  default: return "?";
  }
}

const char *firas_action_op_name(int op)
{
  switch (op) {
  case FIRAS_ACTION_T_OP_MOVE: return "MOVE";
  case FIRAS_ACTION_T_OP_PATH: return "PATH";
  case FIRAS_ACTION_T_OP_HOLD: return "HOLD";
  default: return "?";
  }
}

const char *firas_unlock_kind_name(int kind)
{
  switch (kind) {
  case FIRAS_UNLOCK_ATTEMPT_T_KIND_GAIN_WEIGHTING: return "GAIN_WEIGHTING";
  case FIRAS_UNLOCK_ATTEMPT_T_KIND_INTERMEDIATE_POINT: return "INTERMEDIATE_POINT";
  default: return "?";
  }
}

const char *firas_unlock_outcome_name(int outcome)
{
  switch (outcome) {
  case FIRAS_UNLOCK_ATTEMPT_T_OUTCOME_RUNNING: return "RUNNING";
  case FIRAS_UNLOCK_ATTEMPT_T_OUTCOME_FREED: return "FREED";
  case FIRAS_UNLOCK_ATTEMPT_T_OUTCOME_STALLED: return "STALLED";
  case FIRAS_UNLOCK_ATTEMPT_T_OUTCOME_TIMEOUT: return "TIMEOUT";
  case FIRAS_UNLOCK_ATTEMPT_T_OUTCOME_ABORTED: return "ABORTED";
  default: return "?";
  }
}

const char *firas_mission_outcome_name(int outcome)
{
  switch (outcome) {
  case FIRAS_MISSION_STATUS_T_OUTCOME_RUNNING: return "RUNNING";
  case FIRAS_MISSION_STATUS_T_OUTCOME_DONE: return "DONE";
  case FIRAS_MISSION_STATUS_T_OUTCOME_FAILED: return "FAILED";
  case FIRAS_MISSION_STATUS_T_OUTCOME_HELD: return "HELD";
  case FIRAS_MISSION_STATUS_T_OUTCOME_HOLDING: return "HOLDING";
  default: return "?";
  }
}

const char *firas_mission_policy_name(int policy)
{
  switch (policy) {
  case FIRAS_MISSION_STATUS_T_POLICY_STOP: return "stop";
  case FIRAS_MISSION_STATUS_T_POLICY_SKIP: return "skip";
  case FIRAS_MISSION_STATUS_T_POLICY_HOLD: return "hold";
  default: return "?";
  }
}

const char *firas_mission_op_state_name(int state)
{
  switch (state) {
  case FIRAS_MISSION_STATUS_T_OP_PENDING: return "PENDING";
  case FIRAS_MISSION_STATUS_T_OP_RUNNING: return "RUNNING";
  case FIRAS_MISSION_STATUS_T_OP_DONE: return "DONE";
  case FIRAS_MISSION_STATUS_T_OP_FAILED: return "FAILED";
  default: return "?";
  }
}

const char *firas_mission_reason_name(int reason)
{
  switch (reason) {
  case FIRAS_MISSION_STATUS_T_REASON_NO_PATH: return "NO_PATH";
  case FIRAS_MISSION_STATUS_T_REASON_START_INVALID: return "START_INVALID";
  case FIRAS_MISSION_STATUS_T_REASON_PLANNER_ERROR: return "PLANNER_ERROR";
  case FIRAS_MISSION_STATUS_T_REASON_WALL_TIMEOUT: return "WALL_TIMEOUT";
  case FIRAS_MISSION_STATUS_T_REASON_STOPPED: return "STOPPED";
  case FIRAS_MISSION_STATUS_T_REASON_LCM_ERROR: return "LCM_ERROR";
  default: return firas_action_reason_name(reason);
  }
}

void firas_drop(firas_drop_log_t *d, const char *fmt, ...)
{
  d->dropped++;
  if (!d->log)
    return;
  int64_t now = firas_wall_ns();
  if (d->last_ns != 0 && now - d->last_ns < 1000000000LL) {
    d->unlogged++;
    return;
  }
  char line[256];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(line, sizeof line, fmt, ap);
  va_end(ap);
  if (d->unlogged > 0)
    fprintf(d->log,
            "%s: dropped: %s (%lld more dropped since the last line; %lld in "
            "all)\n",
            d->program, line, (long long)d->unlogged, (long long)d->dropped);
  else
    fprintf(d->log, "%s: dropped: %s (%lld in all)\n", d->program, line,
            (long long)d->dropped);
  d->last_ns = now;
  d->unlogged = 0;
}
