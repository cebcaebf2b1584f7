/* firas-summary: the one-screen summary of a run, its summary.json and the
 * per-state series the plots draw, computed from the run's log with the
 * model (tools/metrics.c). */
#include <cJSON.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "firas/bus.h"
#include "firas/log.h"
#include "firas/metrics.h"
#include "firas/proc.h"
#include "firas/stall.h"
#include "summary_mission.h"

static const char usage[] =
    "usage: firas-summary [--scenario FILE] --log RUN.lcmlog [--prefix P] [--json OUT]\n"
    "                     [--series OUT]\n"
    "Prints the outcome and figures of a run, computed from its log;\n"
    "--json also writes them to OUT, --series writes them with every\n"
    "state's figures (what ./firas plot draws). The scenario is FILE,\n"
    "else the one the log carries (SCENARIO). With strategic (the log has\n"
    "ACTION_STATUS), the figures and the verdict are per operation of the\n"
    "plan: exit 0 if every op has its segment, ends within its tolerance\n"
    "(the tool from ARM_STATE) and strategic said DONE. Without, per task:\n"
    "exit 0 if there is one task per op, each reached with the arm at rest.\n"
    "With decision (the log has MISSION_STATUS), its last one must also say\n"
    "DONE: it names the op that failed and why (summary.json's \"mission\").\n"
    "1 if not, 2 on bad input. The last line is the verdict in words (also\n"
    "summary.json's \"verdict\"): done, or failed and what held the arm at a\n"
    "stall (an object pushing back on a PSP, a joint barrier, saturated\n"
    "torques), then \", degraded: ...\" with the plant's watchdog ticks,\n"
    "dropped commands, deadline misses and foreign commands (another\n"
    "controller's or run's, dropped by the plant) when there were any\n"
    "(\"degraded\").\n";

typedef struct {
  const char *scenario, *log, *prefix, *json, *series;
  int exit_now; /* --help or --version was printed */
} options_t;

/* The run: its scenario, log, model and figures. */
typedef struct {
  firas_scenario_t sc;
  firas_log_t *log;
  firas_model_t *model;
  firas_data_t *data;
  firas_run_metrics_t m;
  char why[512]; /* the first op (or task) not done: why it stalled ("": no stall) */
} run_t;

/* FIRAS_OK: parsed (o->exit_now after --help/--version); else one line said. */
static firas_status_t parse(int argc, char **argv, options_t *o)
{
  *o = (options_t){0};
  const firas_flag_t flags[] = {
      {.name = "log", .kind = FIRAS_FLAG_STRING, .out = &o->log},
      {.name = "json", .kind = FIRAS_FLAG_STRING, .out = &o->json},
      {.name = "series", .kind = FIRAS_FLAG_STRING, .out = &o->series},
      {0}};
  const firas_proc_spec_t spec = {
      .program = "firas-summary", .usage = usage, .flags = flags,
      .common = FIRAS_PROC_SCENARIO | FIRAS_PROC_PREFIX};
  firas_proc_t p;
  firas_status_t st = firas_proc_parse(&spec, argc, argv, &p);
  if (st != FIRAS_OK)
    return st;
  o->scenario = p.scenario, o->prefix = p.prefix, o->exit_now = p.exit_now;
  if (!o->log && !o->exit_now) {
    fprintf(stderr, "firas-summary: --log RUN.lcmlog is required (see --help)\n");
    return FIRAS_ERR_INVALID_ARG;
  }
  return FIRAS_OK;
}

/* The scenario: the file given, else the log's. One line on failure. */
static firas_status_t load_scenario(const options_t *o, run_t *r)
{
  char err[FIRAS_ERR_LEN];
  firas_status_t st;
  if (o->scenario) {
    st = firas_scenario_load(o->scenario, &r->sc, err, sizeof err);
  } else if (r->log->scenario_json) {
    char source[FIRAS_ERR_LEN];
    snprintf(source, sizeof source, "%s (%sSCENARIO)", o->log, o->prefix);
    st = firas_scenario_parse(r->log->scenario_json, source, &r->sc, err, sizeof err);
  } else {
    snprintf(err, sizeof err, "firas-summary: %s: no %sSCENARIO message in the log "
             "(give --scenario FILE)", o->log, o->prefix);
    st = FIRAS_ERR_SCENARIO;
  }
  if (st != FIRAS_OK)
    fprintf(stderr, "%s\n", err);
  return st;
}

static firas_status_t load(const options_t *o, run_t *r)
{
  /* A scenario file is checked first, the log's once the log is read. */
  firas_status_t st = o->scenario ? load_scenario(o, r) : FIRAS_OK;
  if (st != FIRAS_OK)
    return st;
  char why[160];
  if ((st = firas_log_check(o->log, why, sizeof why)) != FIRAS_OK) {
    fprintf(stderr, "firas-summary: %s: %s\n", o->log, why);
    return st;
  }
  if ((st = firas_log_load(o->log, o->prefix, &r->log)) != FIRAS_OK) {
    fprintf(stderr, "firas-summary: %s: %s\n", o->log, firas_strerror(st));
    return st;
  }
  if (!o->scenario && (st = load_scenario(o, r)) != FIRAS_OK)
    return st;
  if ((st = firas_model_create(&r->sc, &r->model)) != FIRAS_OK ||
      (st = firas_data_create(r->model, &r->data)) != FIRAS_OK ||
      (st = firas_run_metrics(&r->sc, r->model, r->data, r->log, &r->m)) != FIRAS_OK)
    fprintf(stderr, "firas-summary: %s: %s%s%s\n", o->log, firas_strerror(st),
            r->m.error ? ": " : "", r->m.error ? r->m.error : "");
  return st;
}

/* Reached: within tolerance and at rest, at the end of the task's segment. */
static int task_reached(const firas_task_metrics_t *t, const firas_exec_task_t *task)
{
  return task && t->final_distance <= task->tolerance && t->final_speed <= task->rest_speed;
}

static int have_min_distance(const run_t *r)
{
  const firas_run_metrics_t *m = &r->m;
  return m->min_distance_object >= 0 && m->min_distance_object < r->sc.num_objects &&
         m->min_distance_link >= 0 && m->min_distance_link < r->sc.num_joints;
}

static void print_task(const firas_task_metrics_t *t, int ok)
{
  char t0[24], t1[24];
  printf("  task %lld -> [%.3f %.3f %.3f]: %s, final error %.2f mm, speed %.4f m/s,\n"
         "    time to tolerance %s, settled %s, path %.3f m / straight %.3f m"
         " (x%.3f), overshoot %.1f mm, deviation %.1f mm\n",
         (long long)t->task_id, t->goal[0], t->goal[1], t->goal[2],
         ok ? "REACHED" : "NOT REACHED", 1e3 * t->final_distance, t->final_speed,
         summary_time(t0, sizeof t0, t->time_to_tolerance_s),
         summary_time(t1, sizeof t1, t->settling_time_s), t->path_length, t->straight,
         t->straight > 0 ? t->path_length / t->straight : 0, 1e3 * t->overshoot,
         1e3 * t->max_deviation);
}

/* "    why it stalled: ..." (execution said STALLED, or `locked`: strategic
 * judged the lock), else "    at its end: ..." below an op or a task not
 * done, from tasks first..last up to `until` (us); the first of them kept
 * for the verdict. */
static void print_cause(run_t *r, int64_t first, int64_t last, int64_t until, int locked,
                        cJSON *o)
{
  char cause[sizeof r->why - 16];
  int found = 0;
  if (first <= 0 ||
      firas_stall_cause(&r->sc, r->log, first, last, until, &found, cause, sizeof cause) != FIRAS_OK)
    found = 0;
  if (!found) {
    cJSON_AddNullToObject(o, "stall_cause");
    return;
  }
  const char *what = found == 1 || locked ? "stalled" : "at its end";
  printf("    %s: %s\n", found == 1 || locked ? "why it stalled" : what, cause);
  cJSON_AddStringToObject(o, "stall_cause", cause);
  if (!r->why[0])
    snprintf(r->why, sizeof r->why, "%s: %s", what, cause);
}

/* Limits, obstacles and the plant's counters, below the tasks. */
static void print_run(const run_t *r)
{
  const firas_run_metrics_t *m = &r->m;
  if (m->min_limit_joint >= 0) {
    const firas_joint_spec_t *j = &r->sc.joints[m->min_limit_joint];
    printf("  limits: closest approach %.4f %s (joint %s); peak torque %.0f%% of effort\n",
           m->min_limit_margin, j->type == FIRAS_JOINT_PRISMATIC ? "m" : "rad", j->name,
           100 * m->max_effort_ratio);
  }
  if (r->sc.num_objects > 0) {
    printf("  obstacles (plant's collision detection): %d states in contact (max %d points, "
           "deepest %.2f mm); closest approach %.1f mm",
           m->contact_ticks, m->max_contacts, 1e3 * m->max_penetration, 1e3 * m->min_distance);
    if (have_min_distance(r))
      printf(" (link %s to %s at %.3f s)", r->sc.joints[m->min_distance_link].name,
             r->sc.objects[m->min_distance_object].name, m->min_distance_time_s);
    printf("\n");
  }
  printf("  plant: %d watchdog ticks, %lld commands dropped, %lld deadline misses, %d tick gaps, "
         "%lld foreign commands, %d states offered again\n",
         m->watchdog_ticks, (long long)m->commands_dropped, (long long)m->deadline_misses,
         m->tick_gaps, (long long)m->foreign_commands, m->states_again);
}

static cJSON *vec3(const double v[3]) { return cJSON_CreateDoubleArray(v, 3); }

/* A segment's figures (a task's or an operation's), summary.json's keys. */
static void add_figures(cJSON *o, const firas_task_metrics_t *t)
{
  cJSON_AddItemToObject(o, "start", vec3(t->start));
  cJSON_AddItemToObject(o, "end", vec3(t->end));
  cJSON_AddNumberToObject(o, "final_distance_m", t->final_distance);
  cJSON_AddNumberToObject(o, "final_speed_mps", t->final_speed);
  summary_time_json(o, "time_to_tolerance_s", t->time_to_tolerance_s);
  summary_time_json(o, "settling_time_s", t->settling_time_s);
  cJSON_AddNumberToObject(o, "path_length_m", t->path_length);
  cJSON_AddNumberToObject(o, "straight_m", t->straight);
  cJSON_AddNumberToObject(o, "overshoot_m", t->overshoot);
  cJSON_AddNumberToObject(o, "max_deviation_m", t->max_deviation);
  cJSON_AddNumberToObject(o, "max_energy_rise_J", t->max_energy_rise);
  cJSON_AddNumberToObject(o, "saturated_ticks", t->saturated_ticks);
}

static cJSON *task_json(const firas_task_metrics_t *t, int ok)
{
  cJSON *o = cJSON_CreateObject();
  cJSON_AddNumberToObject(o, "task_id", (double)t->task_id);
  cJSON_AddBoolToObject(o, "reached", ok);
  cJSON_AddItemToObject(o, "goal", vec3(t->goal));
  add_figures(o, t);
  return o;
}

/* The run's figures in summary.json's keys. */
static void run_json(const run_t *r, int all_reached, cJSON *root)
{
  const firas_run_metrics_t *m = &r->m;
  cJSON_AddStringToObject(root, "scenario", r->sc.name);
  cJSON_AddStringToObject(root, "outcome", all_reached ? "done" : "failed");
  cJSON_AddNumberToObject(root, "states", m->num_states);
  cJSON_AddNumberToObject(root, "sim_time_s", m->sim_time_s);
  cJSON_AddNumberToObject(root, "tick_gaps", m->tick_gaps);
  cJSON_AddNumberToObject(root, "states_again", m->states_again);
  cJSON_AddNumberToObject(root, "watchdog_ticks", m->watchdog_ticks);
  cJSON_AddNumberToObject(root, "commands_dropped", (double)m->commands_dropped);
  cJSON_AddNumberToObject(root, "foreign_commands", (double)m->foreign_commands);
  cJSON_AddNumberToObject(root, "deadline_misses", (double)m->deadline_misses);
  cJSON_AddNumberToObject(root, "min_limit_margin", m->min_limit_margin);
  cJSON_AddNumberToObject(root, "max_effort_ratio", m->max_effort_ratio);
  cJSON_AddNumberToObject(root, "contact_ticks", m->contact_ticks);
  cJSON_AddNumberToObject(root, "max_contacts", m->max_contacts);
  cJSON_AddNumberToObject(root, "max_penetration_m", m->max_penetration);
  if (have_min_distance(r)) {
    cJSON_AddNumberToObject(root, "min_distance_m", m->min_distance);
    cJSON_AddStringToObject(root, "min_distance_link", r->sc.joints[m->min_distance_link].name);
    cJSON_AddStringToObject(root, "min_distance_object",
                            r->sc.objects[m->min_distance_object].name);
  }
  cJSON_AddNumberToObject(root, "min_limit_joint", m->min_limit_joint);
}

/* ---- per operation (strategic ran: ACTION_STATUS in the log) ---------- */


static cJSON *attempt_json(const firas_unlock_attempt_t *a)
{
  cJSON *o = cJSON_CreateObject();
  cJSON_AddStringToObject(o, "kind", firas_unlock_kind_name(a->kind));
  cJSON_AddStringToObject(o, "outcome", firas_unlock_outcome_name(a->outcome));
  cJSON_AddNumberToObject(o, "task_id", (double)a->task_id);
  cJSON_AddNumberToObject(o, "object", a->object);
  cJSON_AddNumberToObject(o, "start_s", (double)a->start_utime * 1e-6);
  cJSON_AddNumberToObject(o, "end_s", (double)a->end_utime * 1e-6);
  cJSON_AddItemToObject(o, "kp", vec3(a->kp));
  cJSON_AddItemToObject(o, "point", vec3(a->point));
  cJSON_AddNumberToObject(o, "distance_before_m", a->distance_before);
  cJSON_AddNumberToObject(o, "distance_after_m", a->distance_after);
  return o;
}

/* What strategic said at the end of the op (its last ACTION_STATUS). */
static void strategic_json(const run_t *r, const firas_action_status_t *st, cJSON *o)
{
  cJSON_AddStringToObject(o, "strategic_state", firas_action_state_name(st->state));
  cJSON_AddStringToObject(o, "strategic_reason", firas_action_reason_name(st->reason));
  cJSON_AddStringToObject(o, "strategic_detail", st->detail ? st->detail : "");
  cJSON_AddNumberToObject(o, "strategic_distance_m", st->distance);
  cJSON_AddNumberToObject(o, "num_attempts", st->num_attempts);
  cJSON *att = cJSON_AddArrayToObject(o, "attempts");
  for (int i = 0; i < st->num_attempts; i++)
    cJSON_AddItemToArray(att, attempt_json(&st->attempts[i]));
  cJSON_AddNumberToObject(o, "num_active", st->num_active);
  cJSON *act = cJSON_AddArrayToObject(o, "active");
  for (int i = 0; i < st->num_active; i++) {
    int k = st->active[i];
    cJSON_AddItemToArray(act, k >= 0 && k < r->sc.num_objects
                                  ? cJSON_CreateString(r->sc.objects[k].name)
                                  : cJSON_CreateNumber(k));
  }
  cJSON_AddNumberToObject(o, "num_active_psps", st->num_active_psps);
}

static cJSON *op_json(const run_t *r, const firas_op_metrics_t *om)
{
  const firas_task_metrics_t *f = &om->fig;
  cJSON *o = cJSON_CreateObject();
  cJSON_AddNumberToObject(o, "action_id", (double)om->action_id);
  cJSON_AddNumberToObject(o, "plan_op", om->plan_op);
  cJSON_AddStringToObject(o, "op", om->action ? firas_action_op_name(om->action->op) : "?");
  cJSON_AddBoolToObject(o, "reached", om->reached);
  cJSON_AddItemToObject(o, "goal", vec3(f->goal));
  cJSON_AddNumberToObject(o, "tolerance_m", om->tolerance);
  cJSON_AddNumberToObject(o, "start_s", (double)om->start_utime * 1e-6);
  cJSON_AddNumberToObject(o, "states", om->num_states);
  add_figures(o, f);
  cJSON_AddNumberToObject(o, "tasks", om->num_tasks);
  cJSON_AddNumberToObject(o, "first_task_id", (double)om->first_task_id);
  cJSON_AddNumberToObject(o, "last_task_id", (double)om->last_task_id);
  strategic_json(r, om->last_status, o);
  return o;
}

static void print_op(const run_t *r, const firas_op_metrics_t *om)
{
  const firas_task_metrics_t *f = &om->fig;
  const firas_action_status_t *st = om->last_status;
  char t0[24], t1[24];
  printf("  action %lld (%s, plan op %d) -> [%.3f %.3f %.3f] within %.1f mm: %s, final error "
         "%.2f mm, speed %.4f m/s,\n    time to tolerance %s, settled %s, path %.3f m / "
         "straight %.3f m, overshoot %.1f mm, deviation %.1f mm, %d saturated ticks, %d tasks\n",
         (long long)om->action_id, om->action ? firas_action_op_name(om->action->op) : "no ACTION logged",
         om->plan_op + 1, f->goal[0], f->goal[1], f->goal[2], 1e3 * om->tolerance,
         om->num_states == 0 ? "NO STATE" : om->reached ? "REACHED" : "NOT REACHED",
         1e3 * f->final_distance, f->final_speed, summary_time(t0, sizeof t0, f->time_to_tolerance_s),
         summary_time(t1, sizeof t1, f->settling_time_s),
         f->path_length, f->straight, 1e3 * f->overshoot, 1e3 * f->max_deviation,
         f->saturated_ticks, om->num_tasks);
  printf("    strategic: %s (%s) \"%s\"; active set %d objects", firas_action_state_name(st->state),
         firas_action_reason_name(st->reason), st->detail ? st->detail : "", st->num_active);
  for (int i = 0; i < st->num_active; i++) {
    int k = st->active[i];
    printf("%s%s", i ? ", " : " (", k >= 0 && k < r->sc.num_objects ? r->sc.objects[k].name : "?");
  }
  printf("%s, %d PSPs; %d unlocking attempts", st->num_active ? ")" : "", st->num_active_psps,
         st->num_attempts);
  for (int i = 0; i < st->num_attempts; i++)
    printf("%s %s -> %s", i ? "," : ":", firas_unlock_kind_name(st->attempts[i].kind),
           firas_unlock_outcome_name(st->attempts[i].outcome));
  printf("\n");
}

/* Per op: every op of the plan has a segment (its last action's), reached
 * (ground truth) and DONE by strategic; no action outside the plan. */
static int summarise_ops(run_t *r, cJSON *ops)
{
  const firas_run_metrics_t *m = &r->m;
  printf("run %s: %d states (%.3f s sim), %d actions for %d planned ops, %d tasks\n",
         r->sc.name, m->num_states, m->sim_time_s, m->num_ops, r->sc.num_ops, m->num_tasks);
  int done = 1;
  for (int i = 0; i < m->num_ops; i++) {
    const firas_op_metrics_t *om = &m->ops[i];
    print_op(r, om);
    cJSON *oj = op_json(r, om);
    cJSON_AddItemToArray(ops, oj);
    const firas_action_status_t *as = om->last_status;
    if (as->state != FIRAS_ACTION_STATUS_T_STATE_DONE)
      print_cause(r, om->first_task_id, om->last_task_id, as->utime,
                  as->state == FIRAS_ACTION_STATUS_T_STATE_LOCKED, oj);
    else
      cJSON_AddNullToObject(oj, "stall_cause");
    if (m->ops[i].plan_op < 0) {
      printf("    action %lld carries none of the plan's ops\n", (long long)m->ops[i].action_id);
      done = 0;
    }
  }
  for (int j = 0; j < r->sc.num_ops; j++) {
    const firas_op_metrics_t *last = NULL;
    for (int i = 0; i < m->num_ops; i++)
      if (m->ops[i].plan_op == j)
        last = &m->ops[i];
    int ok = last && last->num_states > 0 && last->reached &&
             last->last_status->state == FIRAS_ACTION_STATUS_T_STATE_DONE;
    if (!last)
      printf("  plan op %d: no action carried it\n", j + 1);
    done &= ok;
  }
  return done;
}

/* Every task's figures into `tasks` (printed if `print`); 1 if each was
 * reached at rest. */
static int tasks_json(run_t *r, cJSON *tasks, int print)
{
  int all_reached = 1;
  for (int i = 0; i < r->m.num_tasks; i++) {
    const firas_task_metrics_t *t = &r->m.tasks[i];
    int ok = task_reached(t, firas_log_task(r->log, t->task_id));
    all_reached &= ok;
    if (print)
      print_task(t, ok);
    cJSON *tj = task_json(t, ok);
    cJSON_AddItemToArray(tasks, tj);
    if (print && !ok)
      print_cause(r, t->task_id, t->task_id, INT64_MAX, 0, tj);
  }
  return all_reached;
}

/* The plant's counters that say a run was degraded, as "N watchdog ticks,
 * M dropped commands" (those not 0) into buf; 1 if any. */
static int degraded(const firas_run_metrics_t *m, char *buf, size_t n)
{
  const long long v[] = {m->watchdog_ticks, (long long)m->commands_dropped,
                         (long long)m->deadline_misses, (long long)m->foreign_commands};
  const char *what[] = {"watchdog tick", "dropped command", "deadline miss",
                        "foreign command"};
  const char *plural[] = {"s", "s", "es", "s"};
  size_t used = 0;
  buf[0] = '\0';
  for (int k = 0; k < 4; k++)
    if (v[k] > 0 && used < n)
      used += (size_t)snprintf(buf + used, n - used, "%s%lld %s%s", used ? ", " : "", v[k],
                               what[k], v[k] == 1 ? "" : plural[k]);
  return used > 0;
}

/* The run's verdict in one line ("done", "failed: CAUSE", either with ",
 * degraded: COUNTS"), printed last and in summary.json ("verdict",
 * "degraded"). */
static void verdict(const run_t *r, int all_reached, cJSON *root)
{
  char counts[160], tail[sizeof r->why + 200], line[sizeof tail + 8];
  int deg = degraded(&r->m, counts, sizeof counts);
  snprintf(tail, sizeof tail, "%s%s%s%s", !all_reached && r->why[0] ? ": " : "",
           all_reached ? "" : r->why, deg ? ", degraded: " : "", deg ? counts : "");
  snprintf(line, sizeof line, "%s%s", all_reached ? "done" : "failed", tail);
  printf("outcome: %s%s\n", all_reached ? "plan done" : "plan NOT done", tail);
  cJSON_AddStringToObject(root, "verdict", line);
  cJSON_AddBoolToObject(root, "degraded", deg);
}

/* Prints the summary and builds summary.json; *all_reached: the verdict,
 * per op with strategic (ACTION_STATUS in the log), else one task per op,
 * each reached. */
static cJSON *summarise(run_t *r, int *all_reached)
{
  const firas_run_metrics_t *m = &r->m;
  cJSON *root = cJSON_CreateObject(), *tasks = cJSON_AddArrayToObject(root, "tasks");
  cJSON *ops = cJSON_AddArrayToObject(root, "ops");
  int by_ops = r->log->num_action_statuses > 0;
  const firas_mission_status_t *mission = firas_log_mission(r->log);
  cJSON_AddStringToObject(root, "judged_by", mission ? "mission" : by_ops ? "ops" : "tasks");
  if (by_ops) {
    *all_reached = summarise_ops(r, ops);
    tasks_json(r, tasks, 0);
  } else {
    printf("run %s: %d states (%.3f s sim), %d tasks of %d planned\n", r->sc.name,
           m->num_states, m->sim_time_s, m->num_tasks, r->sc.num_ops);
    *all_reached = tasks_json(r, tasks, 1) && m->num_tasks == r->sc.num_ops;
  }
  print_run(r);
  if (mission)
    *all_reached = summary_mission(&r->sc, mission, root) && *all_reached;
  verdict(r, *all_reached, root);
  run_json(r, *all_reached, root);
  return root;
}

static firas_status_t write_json(const char *path, const cJSON *root)
{
  char *text = cJSON_Print(root);
  FILE *f = text ? fopen(path, "w") : NULL;
  int ok = f && fputs(text, f) >= 0 && fputc('\n', f) >= 0;
  if (f && fclose(f) != 0)
    ok = 0;
  free(text);
  if (!ok)
    fprintf(stderr, "firas-summary: cannot write %s\n", path);
  return ok ? FIRAS_OK : FIRAS_ERR_IO;
}

/* ---- the series: every state's figures, for the plots ------------------ */

static void put_num(FILE *f, double x)
{
  if (isfinite(x))
    fprintf(f, "%.17g", x);
  else
    fputs("null", f);
}

static void put_vec(FILE *f, const double *v, int n)
{
  fputc('[', f);
  for (int i = 0; i < n; i++) {
    if (i)
      fputc(',', f);
    put_num(f, v[i]);
  }
  fputc(']', f);
}

/* The distinct states (firas_log_state_repeats), in order. */
typedef struct {
  const firas_arm_state_t **s;
  firas_state_figures_t *fig;
  int n;
} states_t;

static firas_status_t collect_states(const run_t *r, states_t *out)
{
  const firas_log_t *log = r->log;
  out->n = 0;
  out->s = malloc((size_t)(log->num_states + 1) * sizeof *out->s);
  out->fig = malloc((size_t)(log->num_states + 1) * sizeof *out->fig);
  if (!out->s || !out->fig)
    return FIRAS_ERR_NOMEM;
  for (int k = 0; k < log->num_states; k++) {
    if (firas_log_state_repeats(log, k))
      continue;
    out->s[out->n] = &log->states[k];
    firas_status_t st = firas_state_figures(&r->sc, r->model, r->data, &log->states[k],
                                            &out->fig[out->n]);
    if (st != FIRAS_OK)
      return st;
    out->n++;
  }
  return FIRAS_OK;
}

/* "key": [one value per state], the value written by put(f, states, k). */
static void put_column(FILE *f, const char *key, const states_t *st, int nj,
                       void (*put)(FILE *, const states_t *, int, int))
{
  fprintf(f, ",\n  \"%s\": [", key);
  for (int k = 0; k < st->n; k++) {
    if (k)
      fputc(',', f);
    put(f, st, k, nj);
  }
  fputc(']', f);
}

static void put_t(FILE *f, const states_t *st, int k, int nj)
{
  (void)nj;
  put_num(f, (double)st->s[k]->utime * 1e-6);
}
static void put_tick(FILE *f, const states_t *st, int k, int nj)
{
  (void)nj;
  fprintf(f, "%lld", (long long)st->s[k]->tick);
}
static void put_q(FILE *f, const states_t *st, int k, int nj) { put_vec(f, st->s[k]->q, nj); }
static void put_tau(FILE *f, const states_t *st, int k, int nj) { put_vec(f, st->s[k]->tau, nj); }
static void put_tool(FILE *f, const states_t *st, int k, int nj)
{
  (void)nj;
  put_vec(f, st->fig[k].tool, 3);
}
static void put_margin(FILE *f, const states_t *st, int k, int nj)
{
  put_vec(f, st->fig[k].limit_margin, nj);
}
static void put_links(FILE *f, const states_t *st, int k, int nj)
{
  fputc('[', f);
  for (int i = 0; i < nj; i++) {
    double seg[6];
    memcpy(seg, st->fig[k].link_start[i], sizeof seg / 2);
    memcpy(seg + 3, st->fig[k].link_tip[i], sizeof seg / 2);
    fputs(i ? "," : "", f);
    put_vec(f, seg, 6);
  }
  fputc(']', f);
}
static void put_contacts(FILE *f, const states_t *st, int k, int nj)
{
  (void)nj;
  fprintf(f, "%d", st->s[k]->num_contacts);
}
static void put_penetration(FILE *f, const states_t *st, int k, int nj)
{
  (void)nj;
  put_num(f, st->s[k]->max_penetration);
}
/* null: no object (as in the summary: closest_object < 0). */
static void put_distance(FILE *f, const states_t *st, int k, int nj)
{
  (void)nj;
  put_num(f, st->s[k]->closest_object >= 0 ? st->s[k]->min_distance : NAN);
}

/* Figures of the run beyond summary.json's, for ./firas results. */
static void put_figures(FILE *f, const run_t *r)
{
  const firas_run_metrics_t *m = &r->m;
  fputs(",\n  \"figures\": {\"sim_time_s\": ", f);
  put_num(f, m->num_states ? m->last_state_time_s : NAN);
  fputs(", \"min_psp_clearance_m\": ", f);
  put_num(f, m->min_psp_clearance);
  fputs(", \"min_true_distance_m\": ", f);
  put_num(f, m->min_distance_object >= 0 ? m->min_distance : NAN);
  fprintf(f, ", \"contact_states\": %d, \"max_penetration_m\": ", m->contact_ticks);
  put_num(f, m->max_penetration);
  fputs(", \"min_limit_margin\": ", f);
  put_num(f, m->min_limit_margin);
  fprintf(f, ", \"min_limit_joint\": \"%s\", \"joint_min_margin\": ",
          m->min_limit_joint >= 0 ? r->sc.joints[m->min_limit_joint].name : "");
  put_vec(f, m->joint_min_margin, r->sc.num_joints);
  fprintf(f, ", \"final_state\": %d, \"final_distance_m\": ", m->final_state);
  put_num(f, m->final_distance);
  fputc('}', f);
}

/* The arm at the scenario's q0: world joint axes and tool (the plots' views). */
static firas_status_t put_arm(FILE *f, const run_t *r)
{
  double axes[3 * FIRAS_MAX_JOINTS], tool[3];
  firas_status_t st = firas_joint_axes(&r->sc, r->model, r->data, r->sc.q0, axes);
  if (st == FIRAS_OK)
    st = firas_tool(r->model, r->data, tool, NULL);
  if (st != FIRAS_OK)
    return st;
  fputs(",\n  \"q0_joint_axes\": [", f);
  for (int i = 0; i < r->sc.num_joints; i++) {
    fputs(i ? "," : "", f);
    put_vec(f, axes + 3 * i, 3);
  }
  fputs("],\n  \"q0_tool\": ", f);
  put_vec(f, tool, 3);
  return FIRAS_OK;
}

static firas_status_t put_series(FILE *f, const run_t *r, const cJSON *summary,
                                 const states_t *st)
{
  const int nj = r->sc.num_joints;
  char *text = cJSON_PrintUnformatted(summary);
  if (!text)
    return FIRAS_ERR_NOMEM;
  fprintf(f, "{\"summary\": %s", text);
  free(text);
  put_figures(f, r);
  firas_status_t s = put_arm(f, r);
  if (s != FIRAS_OK)
    return s;
  put_column(f, "t", st, nj, put_t);
  put_column(f, "tick", st, nj, put_tick);
  put_column(f, "q", st, nj, put_q);
  put_column(f, "tau", st, nj, put_tau);
  put_column(f, "tool", st, nj, put_tool);
  put_column(f, "links", st, nj, put_links);
  put_column(f, "limit_margin", st, nj, put_margin);
  put_column(f, "num_contacts", st, nj, put_contacts);
  put_column(f, "max_penetration", st, nj, put_penetration);
  put_column(f, "min_distance", st, nj, put_distance);
  fputs("\n}\n", f);
  return FIRAS_OK;
}

static firas_status_t write_series(const char *path, const run_t *r, const cJSON *summary)
{
  states_t st = {0};
  firas_status_t s = collect_states(r, &st);
  FILE *f = s == FIRAS_OK ? fopen(path, "w") : NULL;
  if (f) {
    s = put_series(f, r, summary, &st);
    if (fclose(f) != 0 && s == FIRAS_OK)
      s = FIRAS_ERR_IO;
  } else if (s == FIRAS_OK) {
    s = FIRAS_ERR_IO;
  }
  free(st.s);
  free(st.fig);
  if (s != FIRAS_OK)
    fprintf(stderr, "firas-summary: cannot write %s: %s\n", path, firas_strerror(s));
  return s;
}

int main(int argc, char **argv)
{
  options_t o;
  firas_status_t st = parse(argc, argv, &o);
  if (st != FIRAS_OK || o.exit_now)
    return firas_proc_exit_code(st);
  static run_t r;
  int rc = 2, all_reached = 0;
  if (load(&o, &r) == FIRAS_OK) {
    cJSON *root = summarise(&r, &all_reached);
    rc = all_reached ? 0 : 1;
    if (o.json && write_json(o.json, root) != FIRAS_OK)
      rc = 2;
    if (o.series && write_series(o.series, &r, root) != FIRAS_OK)
      rc = 2;
    cJSON_Delete(root);
  }
  firas_data_destroy(r.data);
  firas_model_destroy(r.model);
  firas_log_destroy(r.log);
  return rc;
}
