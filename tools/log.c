#include "firas/log.h"

#include <errno.h>
#include <lcm/eventlog.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "firas/bus.h"
#include "firas/guard.h"

/* A growable array of decoded messages of one type. */
static int grow(void **arr, int cap, size_t size)
{
  void *na = realloc(*arr, (size_t)cap * size);
  if (!na)
    return -1;
  *arr = na;
  return 0;
}

/* Decodes ev into arr[num] (growing arr, and wall[] when given) with the
 * guarded decoder dec (firas/guard.h): a log is input like any other. */
#define APPEND(log, arr, wall, num, cap, type, dec, ev)                        \
  do {                                                                         \
    if ((num) == (cap)) {                                                      \
      int nc = (cap) ? 2 * (cap) : 1024;                                       \
      if (grow((void **)&(log)->arr, nc, sizeof(type)) ||                      \
          (wall && grow((void **)wall, nc, sizeof(int64_t))))                  \
        goto nomem;                                                            \
      (cap) = nc;                                                              \
    }                                                                          \
    if (dec((ev)->data, (ev)->datalen, &(log)->arr[num], NULL, 0)) {          \
      (log)->num_undecoded++;                                                  \
    } else {                                                                   \
      if (wall)                                                                \
        (*(int64_t **)(wall))[num] = (ev)->timestamp;                          \
      (num)++;                                                                 \
    }                                                                          \
  } while (0)

/* The upper levels' messages of another run than the one followed (a
 * replayed log's; run_id 0: the sender had heard no run yet, kept): the
 * one just appended to arr is taken back, freed, counted in num_foreign. */
#define DROP_FOREIGN(log, arr, num, cleanup, run)                              \
  do {                                                                         \
    if ((num) > 0 && (log)->arr[(num)-1].run_id != 0 && (run).have &&          \
        (log)->arr[(num)-1].run_id != (run).run_id) {                          \
      cleanup(&(log)->arr[--(num)]);                                           \
      (log)->num_foreign++;                                                    \
    }                                                                          \
  } while (0)

/* The run a log follows (of_the_run, below); its commands, then only
 * those of a controller that held the arm (keep_holders). */
#define LOG_MAX_HOLDERS 64

/* Each plant's span in the log: its run id, its first and last ARM_STATE
 * (the logger's time). A log is read whole, so whether a plant was gone
 * when another run's state came is known, not guessed from a silence: a
 * lockstep plant or the logger stalled for longer than a live receiver's
 * FIRAS_PLANT_GONE_NS would otherwise hand the run to a replay. */
#define LOG_MAX_RUNS 64
typedef struct {
  int n;
  struct {
    int64_t run_id, first, last;
  } r[LOG_MAX_RUNS];
} log_runs_t;

/* The index of run_id's span in runs, -1 if none. */
static int run_span(const log_runs_t *runs, int64_t run_id)
{
  for (int k = 0; k < runs->n; k++)
    if (runs->r[k].run_id == run_id)
      return k;
  return -1;
}

/* The spans of the plants of the log at path (its ARM_STATEs on channel
 * arm_state); past LOG_MAX_RUNS plants, the later ones have none. */
static firas_status_t read_runs(const char *path, const char *arm_state, log_runs_t *runs)
{
  lcm_eventlog_t *el = lcm_eventlog_create(path, "r");
  if (!el)
    return FIRAS_ERR_IO;
  runs->n = 0;
  lcm_eventlog_event_t *ev;
  while ((ev = lcm_eventlog_read_next_event(el)) != NULL) {
    firas_arm_state_fixed_t s;
    if (!strcmp(ev->channel, arm_state) &&
        firas_arm_state_decode_fixed(ev->data, ev->datalen, &s) == FIRAS_OK) {
      int k = run_span(runs, s.run_id);
      if (k < 0 && runs->n < LOG_MAX_RUNS) {
        k = runs->n++;
        runs->r[k].run_id = s.run_id, runs->r[k].first = ev->timestamp;
      }
      if (k >= 0)
        runs->r[k].last = ev->timestamp;
    }
    lcm_eventlog_free_event(ev);
  }
  lcm_eventlog_destroy(el);
  return FIRAS_OK;
}

/* 1 when the ARM_STATE or ARM_COMMAND event ev is of the run followed: the
 * first plant's, then another's only if it began after the followed one's
 * last state (a restarted plant); a plant whose states interleave with the
 * followed one's (a replayed log's) never is. */
static int of_the_run(firas_run_follow_t *f, const log_runs_t *runs,
                      const lcm_eventlog_event_t *ev, int is_state)
{
  if (is_state) {
    firas_arm_state_fixed_t s;
    if (firas_arm_state_decode_fixed(ev->data, ev->datalen, &s) != FIRAS_OK)
      return 1; /* APPEND counts it as undecoded */
    if (f->have && s.run_id != f->run_id) {
      const int a = run_span(runs, f->run_id), b = run_span(runs, s.run_id);
      if (a < 0 || b < 0 || runs->r[b].first <= runs->r[a].last)
        return 0;
    }
    *f = (firas_run_follow_t){1, s.run_id, ev->timestamp};
    return 1;
  }
  firas_arm_command_fixed_t c;
  if (firas_arm_command_decode_fixed(ev->data, ev->datalen, &c) != FIRAS_OK)
    return 1;
  return !f->have || c.run_id == f->run_id;
}

/* The decision whose MISSION_STATUS is the run's, and whether it ended
 * the mission (DONE, FAILED, HELD: the mission is over, nobody takes over). */
typedef struct {
  firas_holder_t holder;
  int over;
} mission_holder_t;

/* 1 when the MISSION_STATUS event ev is of the run followed and of one
 * decision instance (the first, another after FIRAS_HOLDER_SILENT_NS of
 * its silence, in the logger's time, unless the holder ended the mission),
 * as the plant's --end-after takes it: a replayed log's DONE, a refused
 * second decision's FAILED (before or after the first's end) are not the
 * run's; a decision restarted mid-mission is. A decision of no run yet
 * (run_id 0: starting, never addressed, or a replayed one's first
 * seconds) never takes the binding: its statuses are the run's only while
 * no decision of the run was heard (a mission that never reached
 * strategic), and its end then ends it. */
static int mission_of_the_run(const firas_run_follow_t *f, mission_holder_t *m,
                              const lcm_eventlog_event_t *ev)
{
  firas_mission_end_t e;
  if (firas_mission_end_decode_fixed(ev->data, ev->datalen, &e) != FIRAS_OK)
    return 1; /* APPEND counts it as undecoded */
  if (e.run_id != 0 && f->have && e.run_id != f->run_id)
    return 0;
  if (m->over && e.instance_id != m->holder.holder_id)
    return 0;
  if (e.run_id == 0 ? m->holder.holder_id != 0
                    : !firas_holder_take(&m->holder, e.instance_id, ev->timestamp,
                                         FIRAS_HOLDER_SILENT_NS / 1000, NULL))
    return 0;
  const int ends = e.outcome == FIRAS_MISSION_STATUS_T_OUTCOME_DONE ||
                   e.outcome == FIRAS_MISSION_STATUS_T_OUTCOME_FAILED ||
                   e.outcome == FIRAS_MISSION_STATUS_T_OUTCOME_HELD;
  if (ends && e.run_id == 0) /* the only decision there was: nobody takes over */
    m->holder = (firas_holder_t){e.instance_id, ev->timestamp};
  m->over |= ends;
  return 1;
}

/* The instances some kept message names as the holder of a level. */
typedef struct {
  int64_t id[LOG_MAX_HOLDERS];
  int n;
} holders_t;

static int named(const holders_t *h, int64_t id)
{
  for (int k = 0; k < h->n; k++)
    if (h->id[k] == id)
      return 1;
  return 0;
}

static void note_holder(holders_t *h, int64_t id)
{
  if (id != 0 && !named(h, id) && h->n < LOG_MAX_HOLDERS)
    h->id[h->n++] = id;
}

/* Leaves out of arr (and its receive times, wall, if not NULL) the
 * messages of every instance h does not name (counted in num_foreign);
 * all of them kept if h names none (a log from before the binding). */
#define KEEP_NAMED(log, arr, num, wall, cleanup, h)                            \
  do {                                                                         \
    if ((h).n == 0)                                                            \
      break;                                                                   \
    int kept_ = 0;                                                             \
    for (int i_ = 0; i_ < (num); i_++) {                                       \
      if (!named(&(h), (log)->arr[i_].instance_id)) {                          \
        cleanup(&(log)->arr[i_]);                                              \
        (log)->num_foreign++;                                                  \
        continue;                                                              \
      }                                                                        \
      (log)->arr[kept_] = (log)->arr[i_];                                      \
      if (wall)                                                                \
        (*(int64_t **)(wall))[kept_] = (*(int64_t **)(wall))[i_];              \
      kept_++;                                                                 \
    }                                                                          \
    (num) = kept_;                                                             \
  } while (0)

/* Only the holders' messages, down the chain: the commands and
 * EXEC_STATUSes of the controllers the kept states name (not an
 * intruder's, a refused execution's); the tasks and ACTION_STATUSes of the
 * strategic instances those EXEC_STATUSes name (not a refused strategic's
 * NOT_IN_CONTROL about the same action); the actions of the decisions
 * those ACTION_STATUSes name (not a replayed log's first ones, which name
 * no run: their sender had heard none). Holders are named only by
 * messages of a followed plant's run. */
static void keep_holders(firas_log_t *log)
{
  holders_t runs = {0}, arm = {0}, tasks = {0}, actions = {0}; /* runs: the followed plants' */
  for (int i = 0; i < log->num_states; i++) {
    note_holder(&runs, log->states[i].run_id);
    note_holder(&arm, log->states[i].holder_id);
  }
  KEEP_NAMED(log, commands, log->num_commands, &log->command_wall_us,
             firas_arm_command_t_decode_cleanup, arm);
  KEEP_NAMED(log, statuses, log->num_statuses, (int64_t **)NULL,
             firas_exec_status_t_decode_cleanup, arm);
  for (int i = 0; i < log->num_statuses; i++)
    if (named(&runs, log->statuses[i].run_id))
      note_holder(&tasks, log->statuses[i].task_holder_id);
  KEEP_NAMED(log, tasks, log->num_tasks, (int64_t **)NULL, firas_exec_task_t_decode_cleanup,
             tasks);
  KEEP_NAMED(log, action_statuses, log->num_action_statuses, &log->action_status_wall_us,
             firas_action_status_t_decode_cleanup, tasks);
  for (int i = 0; i < log->num_action_statuses; i++)
    if (named(&runs, log->action_statuses[i].run_id))
      note_holder(&actions, log->action_statuses[i].action_holder_id);
  KEEP_NAMED(log, actions, log->num_actions, &log->action_wall_us, firas_action_t_decode_cleanup,
             actions);
}

/* Keeps the scenario of a SCENARIO event (the last one wins). */
static int keep_scenario(firas_log_t *log, const lcm_eventlog_event_t *ev)
{
  firas_scenario_msg_t m;
  if (firas_scenario_msg_decode_guarded(ev->data, ev->datalen, &m, NULL, 0)) {
    log->num_undecoded++;
    return 0;
  }
  char *json = strdup(m.json), *path = strdup(m.path);
  firas_scenario_msg_t_decode_cleanup(&m);
  if (!json || !path) {
    free(json);
    free(path);
    return -1;
  }
  free(log->scenario_json);
  free(log->scenario_path);
  log->scenario_json = json;
  log->scenario_path = path;
  return 0;
}

firas_status_t firas_log_check(const char *path, char *why, size_t why_len)
{
  char tmp[8];
  if (why == NULL || why_len == 0)
    why = tmp, why_len = sizeof tmp;
  struct stat sb;
  if (path == NULL) {
    snprintf(why, why_len, "no path");
    return FIRAS_ERR_INVALID_ARG;
  }
  if (stat(path, &sb) != 0) {
    snprintf(why, why_len, "%s", strerror(errno));
    return FIRAS_ERR_IO;
  }
  if (!S_ISREG(sb.st_mode)) {
    snprintf(why, why_len, "not a regular file (an LCM log is one)");
    return FIRAS_ERR_IO;
  }
  FILE *f = fopen(path, "rb");
  if (f == NULL) {
    snprintf(why, why_len, "%s", strerror(errno));
    return FIRAS_ERR_IO;
  }
  unsigned char m[4];
  size_t got = fread(m, 1, sizeof m, f);
  fclose(f);
  /* Every event of an LCM log starts with the magic 0xEDA1DA01 (big-endian). */
  if (got != 0 && (got < 4 || m[0] != 0xED || m[1] != 0xA1 || m[2] != 0xDA || m[3] != 0x01)) {
    snprintf(why, why_len, "not an LCM log (its first bytes are not LCM's event marker)");
    return FIRAS_ERR_IO;
  }
  return FIRAS_OK;
}

firas_status_t firas_log_load(const char *path, const char *prefix,
                              firas_log_t **out)
{
  if (!path || !out)
    return FIRAS_ERR_INVALID_ARG;
  *out = NULL;
  firas_channels_t ch;
  if (firas_channels_make(&ch, prefix) != FIRAS_OK)
    return FIRAS_ERR_INVALID_ARG;
  firas_status_t st = firas_log_check(path, NULL, 0);
  if (st != FIRAS_OK)
    return st;
  log_runs_t runs;
  if ((st = read_runs(path, ch.arm_state, &runs)) != FIRAS_OK)
    return st;
  lcm_eventlog_t *el = lcm_eventlog_create(path, "r");
  if (!el)
    return FIRAS_ERR_IO;
  firas_log_t *log = calloc(1, sizeof *log);
  if (!log) {
    lcm_eventlog_destroy(el);
    return FIRAS_ERR_NOMEM;
  }
  int cap_s = 0, cap_c = 0, cap_t = 0, cap_st = 0, cap_a = 0, cap_as = 0, cap_o = 0, cap_w = 0;
  int cap_ms = 0;
  lcm_eventlog_event_t *ev;
  firas_run_follow_t run = {0};
  mission_holder_t decision = {0};
  while ((ev = lcm_eventlog_read_next_event(el)) != NULL) {
    log->num_events++;
    const int is_state = !strcmp(ev->channel, ch.arm_state);
    if ((is_state || !strcmp(ev->channel, ch.arm_command)) && !of_the_run(&run, &runs, ev, is_state))
      log->num_foreign++;
    else if (!strcmp(ev->channel, ch.mission_status) &&
             !mission_of_the_run(&run, &decision, ev))
      log->num_foreign++;
    else if (is_state)
      APPEND(log, states, &log->state_wall_us, log->num_states, cap_s, firas_arm_state_t,
             firas_arm_state_decode_guarded, ev);
    else if (!strcmp(ev->channel, ch.arm_command))
      APPEND(log, commands, &log->command_wall_us, log->num_commands, cap_c, firas_arm_command_t,
             firas_arm_command_decode_guarded, ev);
    else if (!strcmp(ev->channel, ch.exec_task)) {
      APPEND(log, tasks, (int64_t **)NULL, log->num_tasks, cap_t, firas_exec_task_t,
             firas_exec_task_decode_guarded, ev);
      DROP_FOREIGN(log, tasks, log->num_tasks, firas_exec_task_t_decode_cleanup, run);
    } else if (!strcmp(ev->channel, ch.exec_status)) {
      APPEND(log, statuses, (int64_t **)NULL, log->num_statuses, cap_st, firas_exec_status_t,
             firas_exec_status_decode_guarded, ev);
      DROP_FOREIGN(log, statuses, log->num_statuses, firas_exec_status_t_decode_cleanup, run);
    } else if (!strcmp(ev->channel, ch.action)) {
      APPEND(log, actions, &log->action_wall_us, log->num_actions, cap_a, firas_action_t,
             firas_action_decode_guarded, ev);
      DROP_FOREIGN(log, actions, log->num_actions, firas_action_t_decode_cleanup, run);
    } else if (!strcmp(ev->channel, ch.action_status)) {
      APPEND(log, action_statuses, &log->action_status_wall_us, log->num_action_statuses, cap_as,
             firas_action_status_t, firas_action_status_decode_guarded, ev);
      DROP_FOREIGN(log, action_statuses, log->num_action_statuses,
                   firas_action_status_t_decode_cleanup, run);
    }
    else if (!strcmp(ev->channel, ch.objects))
      APPEND(log, objects, (int64_t **)NULL, log->num_objects_msgs, cap_o, firas_objects_t,
             firas_objects_decode_guarded, ev);
    else if (!strcmp(ev->channel, ch.world))
      APPEND(log, worlds, (int64_t **)NULL, log->num_worlds, cap_w, firas_world_t,
             firas_world_decode_guarded, ev);
    else if (!strcmp(ev->channel, ch.mission_status))
      APPEND(log, mission_statuses, &log->mission_status_wall_us, log->num_mission_statuses, cap_ms,
             firas_mission_status_t, firas_mission_status_decode_guarded, ev);
    else if (!strcmp(ev->channel, ch.scenario) && keep_scenario(log, ev) < 0)
      goto nomem;
    lcm_eventlog_free_event(ev);
  }
  lcm_eventlog_destroy(el);
  keep_holders(log);
  *out = log;
  return FIRAS_OK;
nomem:
  lcm_eventlog_free_event(ev);
  lcm_eventlog_destroy(el);
  firas_log_destroy(log);
  return FIRAS_ERR_NOMEM;
}

void firas_log_destroy(firas_log_t *log)
{
  if (!log)
    return;
  for (int i = 0; i < log->num_states; i++)
    firas_arm_state_t_decode_cleanup(&log->states[i]);
  for (int i = 0; i < log->num_commands; i++)
    firas_arm_command_t_decode_cleanup(&log->commands[i]);
  for (int i = 0; i < log->num_tasks; i++)
    firas_exec_task_t_decode_cleanup(&log->tasks[i]);
  for (int i = 0; i < log->num_statuses; i++)
    firas_exec_status_t_decode_cleanup(&log->statuses[i]);
  for (int i = 0; i < log->num_actions; i++)
    firas_action_t_decode_cleanup(&log->actions[i]);
  for (int i = 0; i < log->num_action_statuses; i++)
    firas_action_status_t_decode_cleanup(&log->action_statuses[i]);
  for (int i = 0; i < log->num_objects_msgs; i++)
    firas_objects_t_decode_cleanup(&log->objects[i]);
  for (int i = 0; i < log->num_worlds; i++)
    firas_world_t_decode_cleanup(&log->worlds[i]);
  free(log->objects);
  free(log->worlds);
  free(log->states);
  free(log->state_wall_us);
  free(log->command_wall_us);
  free(log->commands);
  free(log->tasks);
  free(log->statuses);
  free(log->actions);
  free(log->action_statuses);
  for (int i = 0; i < log->num_mission_statuses; i++)
    firas_mission_status_t_decode_cleanup(&log->mission_statuses[i]);
  free(log->mission_statuses);
  free(log->action_wall_us);
  free(log->action_status_wall_us);
  free(log->mission_status_wall_us);
  free(log->scenario_json);
  free(log->scenario_path);
  free(log);
}

const firas_exec_task_t *firas_log_task(const firas_log_t *log, int64_t task_id)
{
  for (int i = log->num_tasks - 1; i >= 0; i--)
    if (log->tasks[i].task_id == task_id)
      return &log->tasks[i];
  return NULL;
}

const firas_action_t *firas_log_action(const firas_log_t *log, int64_t action_id)
{
  for (int i = log->num_actions - 1; i >= 0; i--)
    if (log->actions[i].action_id == action_id)
      return &log->actions[i];
  return NULL;
}

const firas_mission_status_t *firas_log_mission(const firas_log_t *log)
{
  const firas_mission_status_t *best = NULL;
  for (int i = 0; i < log->num_mission_statuses; i++)
    if (!best || log->mission_statuses[i].sequence >= best->sequence)
      best = &log->mission_statuses[i];
  return best;
}

const firas_arm_command_t *firas_log_command_for(const firas_log_t *log,
                                                 int64_t tick, int *hint)
{
  int start = hint ? *hint : 0;
  const firas_arm_command_t *found = NULL;
  for (int i = start; i < log->num_commands; i++) {
    if (log->commands[i].tick == tick) {
      found = &log->commands[i];
      if (hint)
        *hint = i;
    } else if (found && log->commands[i].tick > tick) {
      break;
    }
  }
  return found;
}

int firas_log_state_repeats(const firas_log_t *log, int k)
{
  return k > 0 && k < log->num_states && log->states[k].tick == log->states[k - 1].tick;
}
