/* firas-bench: the measuring parts of the benchmark (tools/bench.sh runs
 * them and prints the table; its --help says what every line means).
 *   firas-bench control SCENARIO [TICKS]   execution tick compute time
 *   firas-bench field SCENARIO [TICKS]     the same among 10 primitives x 30
 *                                          PSPs, interleaved with the bare
 *                                          tick, and the ratio (one pass, and
 *                                          the least of 3); the field's
 *                                          set-up time
 *   firas-bench kernels SCENARIO [CALLS]   model/ against Orocos KDL
 *   firas-bench distance [CALLS]           exact distance, cold and warm
 *   firas-bench pong [SECONDS]             answers every PING with a PONG
 *   firas-bench ping [SECONDS]             round trips per second to pong
 *   firas-bench floor [S [DT_MS]]          the machine's own wake-up misses
 *                                          at the plant's priority
 *   firas-bench tasks SCENARIO [PERIOD_MS [S]]  EXEC_TASKs of 10 objects
 *                                          every period (tools/bench_realtime.c)
 *   firas-bench watch [SECONDS] [PREFIX]   ARM_STATE rate and the plant's
 *                                          deadline misses over a window
 *   firas-bench activeset RUN.lcmlog [PASSES]  a run's ticks replayed
 *                                          with the strategic level's active
 *                                          set and with the whole field, and
 *                                          the ratio
 * LCM URL from --lcm-url or LCM_DEFAULT_URL: run inside tools/netns.sh.
 * Exit: 0 measured, 2 bad arguments, scenario or log, 1 the bus failed. */
#include <errno.h>
#include <lcm/lcm.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "bench_realtime.h"
#include "firas/bus.h"
#include "firas/control.h"
#include "firas/kdl_kernels.h"
#include "firas/log.h"
#include "firas/model.h"
#include "firas/proc.h"
#include "firas/task.h"
#include "firas/task_control.h"
#include "firas/world.h"
#include "firas_arm_state_t.h"

static int cmp_i64(const void *a, const void *b)
{
  int64_t x = *(const int64_t *)a, y = *(const int64_t *)b;
  return (x > y) - (x < y);
}

/* Sorts ns[0..n) and gives its median and 99th percentile. */
static void stats(int64_t *ns, int n, int64_t *med, int64_t *p99)
{
  qsort(ns, (size_t)n, sizeof *ns, cmp_i64);
  *med = ns[n / 2];
  *p99 = ns[(int)(0.99 * n)];
}

static firas_status_t load(const char *path, firas_scenario_t *sc)
{
  char err[FIRAS_ERR_LEN];
  firas_status_t st = firas_scenario_load(path, sc, err, sizeof err);
  if (st != FIRAS_OK)
    fprintf(stderr, "firas-bench: %s\n", err);
  return st;
}

/* A positive count from an optional argument. */
static int count_arg(char **a, int n, int i, int dflt)
{
  int v = n > i ? atoi(a[i]) : dflt;
  return v > 0 ? v : dflt;
}

/* A random state within the joint limits, as a run has: no cache is warm
 * for free. */
static void random_state(const firas_scenario_t *sc, double *q, double *qd)
{
  for (int i = 0; i < sc->num_joints; i++) {
    const firas_joint_spec_t *j = &sc->joints[i];
    q[i] = j->lower + (j->upper - j->lower) * drand48();
    if (qd)
      qd[i] = j->velocity * (drand48() - 0.5);
  }
}

/* ------------------------------------------------------------ ticks */

typedef struct {
  firas_model_t *model;
  firas_control_t *ctl;
  firas_control_task_t task;
} arm_t;

static void arm_destroy(arm_t *a)
{
  firas_control_destroy(a->ctl);
  firas_model_destroy(a->model);
}

/* The controller of sc's arm with the task of its plan's first goal. */
static firas_status_t arm_create(const firas_scenario_t *sc, arm_t *a)
{
  memset(a, 0, sizeof *a);
  firas_control_options_t opt = firas_control_options_from_scenario(sc);
  opt.log = NULL;
  if (firas_model_create(sc, &a->model) != FIRAS_OK ||
      firas_control_create(a->model, &opt, &a->ctl) != FIRAS_OK) {
    fprintf(stderr, "firas-bench: cannot build the controller for %s\n", sc->name);
    arm_destroy(a);
    return FIRAS_ERR_INVALID_ARG;
  }
  a->task.xi1 = sc->control.xi1;
  a->task.xi2 = sc->control.xi2;
  memcpy(a->task.goal, sc->plan[0].goal, sizeof a->task.goal);
  memcpy(a->task.kp, sc->control.kp, sizeof a->task.kp);
  return FIRAS_OK;
}

/* Times `ticks` ticks at random states from seed into ns. */
static void time_ticks(const firas_scenario_t *sc, arm_t *a, long seed,
                       int64_t *ns, int ticks)
{
  double q[FIRAS_MAX_JOINTS], qd[FIRAS_MAX_JOINTS], tau[FIRAS_MAX_JOINTS];
  srand48(seed);
  for (int k = 0; k < ticks; k++) {
    random_state(sc, q, qd);
    int64_t t0 = firas_wall_ns();
    firas_control_step(a->ctl, &a->task, q, qd, tau, NULL);
    ns[k] = firas_wall_ns() - t0;
  }
}

static firas_status_t cmd_control(const firas_proc_t *p, char **a, int n)
{
  (void)p;
  static firas_scenario_t sc;
  arm_t arm;
  firas_status_t st = load(a[1], &sc);
  if (st != FIRAS_OK || (st = arm_create(&sc, &arm)) != FIRAS_OK)
    return st;
  int ticks = count_arg(a, n, 2, 20000);
  int64_t *ns = malloc((size_t)ticks * sizeof *ns), med, p99;
  if (!ns)
    return FIRAS_ERR_NOMEM;
  time_ticks(&sc, &arm, 7, ns, ticks);
  stats(ns, ticks, &med, &p99);
  printf("tick %s: %d joints, median %lld ns, p99 %lld ns\n", sc.name,
         sc.num_joints, (long long)med, (long long)p99);
  free(ns);
  arm_destroy(&arm);
  return FIRAS_OK;
}

/* The field of the "field" benchmark: ten primitives of every kind around
 * the arm's start, beyond its reach of the start pose, and the scenario's
 * automatic PSPs (or its first 30). */
static void bench_field(const firas_scenario_t *sc, firas_field_t *f)
{
  static const firas_prim_type_t types[] = {FIRAS_PRIM_BOX, FIRAS_PRIM_CYLINDER,
                                            FIRAS_PRIM_CONE, FIRAS_PRIM_SPHERE,
                                            FIRAS_PRIM_BOX};
  firas_field_from_scenario(sc, f);
  f->num_objects = 10;
  for (int i = 0; i < 10; i++) {
    firas_object_spec_t *o = &f->objects[i];
    memset(o, 0, sizeof *o);
    snprintf(o->name, sizeof o->name, "o%d", i);
    o->num_primitives = 1;
    firas_prim_spec_t *p = &o->primitives[0];
    p->type = types[i % 5];
    const double a = 2 * 3.14159265358979 * i / 10;
    p->pose.xyz[0] = 0.9 * cos(a);
    p->pose.xyz[1] = 0.9 * sin(a);
    p->pose.xyz[2] = 0.3 + 0.05 * i;
    p->size[0] = p->size[1] = p->size[2] = 0.06;
    o->eta = 0.002;
    o->influence = 0.6; /* wide: every PSP feels most objects */
  }
  if (f->num_psps > 30)
    f->num_psps = 30;
}

/* The field of the "field-random" lines: ten primitives of random type
 * (box, cylinder, cone, sphere, ellipsoid, superquadric), size 3-15 cm,
 * pose and orientation, 0.3-1 m from the arm's base (a user's clutter
 * within its reach), the influence of the shipped clutter scenario, and
 * the same PSPs as bench_field's. Seeded: the same scene every run. */
static void random_field(const firas_scenario_t *sc, firas_field_t *f)
{
  firas_field_from_scenario(sc, f);
  f->num_objects = 10;
  srand48(2026);
  for (int i = 0; i < 10; i++) {
    firas_object_spec_t *o = &f->objects[i];
    memset(o, 0, sizeof *o);
    snprintf(o->name, sizeof o->name, "r%d", i);
    o->num_primitives = 1;
    firas_prim_spec_t *p = &o->primitives[0];
    p->type = (firas_prim_type_t)(lrand48() % 6);
    const double a = 2 * 3.14159265358979 * drand48(), r = 0.3 + 0.7 * drand48();
    p->pose.xyz[0] = r * cos(a);
    p->pose.xyz[1] = r * sin(a);
    p->pose.xyz[2] = 0.8 * drand48();
    for (int k = 0; k < 3; k++) {
      p->pose.rpy[k] = 3.14159265358979 * (2 * drand48() - 1);
      p->size[k] = 0.03 + 0.12 * drand48();
      p->exponents[k] = 2 + 6 * drand48(); /* read for superquadrics only */
    }
    if (p->type == FIRAS_PRIM_SPHERE)
      p->size[1] = p->size[2] = p->size[0];
    o->eta = 0.002;     /* bench_field's */
    o->influence = 0.1; /* scenarios/clutter.json's (ram.json has no objects) */
  }
  if (f->num_psps > 30)
    f->num_psps = 30;
}

/* Times firas_control_set_field(field) (the set-up a task with objects
 * costs the thread that applies it): the median of `reps` calls, ns. */
static int64_t time_setup(arm_t *a, const firas_field_t *field, int reps)
{
  int64_t ns[16];
  reps = reps > 16 ? 16 : reps;
  for (int k = 0; k < reps; k++) {
    int64_t t0 = firas_wall_ns();
    if (firas_control_set_field(a->ctl, field) != FIRAS_OK)
      return -1;
    ns[k] = firas_wall_ns() - t0;
  }
  int64_t med, p99;
  stats(ns, reps, &med, &p99);
  return med;
}

/* Per sample, the least of `passes` passes into least[] (ns[p * ticks + k]:
 * sample k of pass p). */
static void least_of(const int64_t *ns, int ticks, int passes, int64_t *least)
{
  for (int k = 0; k < ticks; k++) {
    least[k] = ns[k];
    for (int p = 1; p < passes; p++)
      if (ns[(size_t)p * ticks + k] < least[k])
        least[k] = ns[(size_t)p * ticks + k];
  }
}

/* One "field" line: the tick among obstacles (ns1) against the bare tick
 * (ns0), median, p99 and their ratios. Sorts both. */
static void print_field(const char *label, const firas_scenario_t *sc,
                        const firas_field_t *field, int64_t *ns0, int64_t *ns1, int ticks)
{
  int64_t med0, p990, med1, p991;
  stats(ns0, ticks, &med0, &p990);
  stats(ns1, ticks, &med1, &p991);
  printf("%s %s: %d primitives x %d PSPs, median %lld ns, p99 %lld ns, "
         "p99/median %.2f; bare median %lld ns, p99 %lld ns; field/bare median %.2f\n",
         label, sc->name, field->num_objects, field->num_psps, (long long)med1,
         (long long)p991, (double)p991 / (double)med1, (long long)med0,
         (long long)p990, (double)med1 / (double)med0);
}

/* Passes over each batch of states for the "field-least" line: a tick the
 * scheduler preempted in one pass has its cost in another. */
#define FIELD_PASSES 3

/* The lines `label` and `label`-least for `field` (see cmd_field). */
static firas_status_t field_lines(const char *label, const firas_scenario_t *sc,
                                  const firas_field_t *field, int ticks)
{
  arm_t bare, obst;
  firas_status_t st = arm_create(sc, &bare);
  if (st != FIRAS_OK || (st = arm_create(sc, &obst)) != FIRAS_OK)
    return st;
  char why[FIRAS_ERR_LEN] = "";
  if (firas_field_check(field, sc->num_joints, why, sizeof why) != FIRAS_OK ||
      firas_control_set_field(obst.ctl, field) != FIRAS_OK) {
    fprintf(stderr, "firas-bench: the %s benchmark field was refused: %s\n", label, why);
    arm_destroy(&bare);
    arm_destroy(&obst);
    return FIRAS_ERR_INVALID_ARG;
  }
  const int batch = 100;
  const size_t all = (size_t)FIELD_PASSES * ticks;
  int64_t *ns0 = malloc(2 * (all + ticks) * sizeof *ns0), *ns1 = ns0 + all;
  int64_t *least0 = ns1 + all, *least1 = least0 + ticks;
  if (!ns0)
    return FIRAS_ERR_NOMEM;
  for (int b = 0; b < ticks; b += batch)
    for (int p = 0; p < FIELD_PASSES; p++) {
      time_ticks(sc, &bare, b, ns0 + (size_t)p * ticks + b, batch);
      time_ticks(sc, &obst, b, ns1 + (size_t)p * ticks + b, batch);
    }
  least_of(ns0, ticks, FIELD_PASSES, least0);
  least_of(ns1, ticks, FIELD_PASSES, least1);
  char least[64];
  snprintf(least, sizeof least, "%s-least", label);
  print_field(label, sc, field, ns0, ns1, ticks);
  print_field(least, sc, field, least0, least1, ticks);
  free(ns0);
  arm_destroy(&bare);
  arm_destroy(&obst);
  return FIRAS_OK;
}

/* The bare tick and the tick among the field's obstacles, in alternating
 * batches over the same states (both see the same machine), and their
 * ratio: each batch FIELD_PASSES times, the first pass's wall times (what
 * one tick costs on this machine as loaded now, preemption included) and
 * per state the least of the passes (the tick's own cost: what issue 11's
 * goal is judged on); the field's set-up time. */
static firas_status_t cmd_field(const firas_proc_t *p, char **a, int n)
{
  (void)p;
  static firas_scenario_t sc;
  static firas_field_t field, scattered;
  arm_t obst;
  firas_status_t st = load(a[1], &sc);
  if (st != FIRAS_OK || (st = arm_create(&sc, &obst)) != FIRAS_OK)
    return st;
  bench_field(&sc, &field);
  int64_t setup = time_setup(&obst, &field, 9);
  arm_destroy(&obst);
  if (setup < 0) {
    fprintf(stderr, "firas-bench: the benchmark field was refused\n");
    return FIRAS_ERR_INVALID_ARG;
  }
  const int batch = 100, want = count_arg(a, n, 2, 5000);
  const int ticks = want < batch ? batch : want / batch * batch;
  random_field(&sc, &scattered);
  if ((st = field_lines("field", &sc, &field, ticks)) != FIRAS_OK ||
      (st = field_lines("field-random", &sc, &scattered, ticks)) != FIRAS_OK)
    return st;
  printf("setup %s: set_field of %d primitives x %d PSPs on the calling thread "
         "%lld ns, %lld ns per primitive\n", sc.name, field.num_objects,
         field.num_psps, (long long)setup, (long long)(setup / field.num_objects));
  return FIRAS_OK;
}

/* ------------------------------------------ the active set, replayed */

/* The largest torque difference (N.m or N) between the replay with the
 * logged tasks and the logged ARM_COMMAND still taken as the same law: the
 * law's only state is the exact distance's warm start (exact to ~1e-9 m),
 * so the two agree to rounding. */
#define ACTIVESET_TAU_TOL 1e-6

/* A run's ticks replayed through the control law twice: (a) with the
 * field of the EXEC_TASK each ARM_COMMAND names (the active set as the
 * strategic level chose it), (b) with the scenario's whole field. */
typedef struct {
  const firas_log_t *log;
  const firas_scenario_t *sc;
  firas_control_t *active, *full;
  firas_control_task_t task;  /* the current task's goal and gains */
  int64_t task_id;            /* whose field `active` holds (0: none) */
  int active_objects, active_psps, full_objects, full_psps;
  int pass, passes;           /* this pass over the log, of how many */
  int ticks, tasks, skipped;  /* per pass: ticks replayed, tasks used, ticks
                                 without their task in the log */
  double sum_objects, sum_psps;
  double max_dtau, max_dtau_full; /* largest |tau - ARM_COMMAND's|, each field */
  int64_t *ns_active, *ns_full; /* per tick, the least over the passes */
} replay_t;

/* The scenario: --scenario FILE, else the log's SCENARIO message. */
static firas_status_t replay_scenario(const firas_proc_t *p, const char *path,
                                      const firas_log_t *log, firas_scenario_t *sc)
{
  if (p->scenario)
    return load(p->scenario, sc);
  char err[FIRAS_ERR_LEN], source[FIRAS_ERR_LEN];
  firas_status_t st = FIRAS_ERR_SCENARIO;
  snprintf(source, sizeof source, "%s (%sSCENARIO)", path, p->prefix);
  if (!log->scenario_json)
    snprintf(err, sizeof err, "%s: no %sSCENARIO message in the log (give "
             "--scenario FILE)", path, p->prefix);
  else
    st = firas_scenario_parse(log->scenario_json, source, sc, err, sizeof err);
  if (st != FIRAS_OK)
    fprintf(stderr, "firas-bench: %s\n", err);
  return st;
}

/* Makes task `id`'s field current in r->active, its header (attitude and
 * posture included) r->task (not timed: execution prepares a field off
 * the tick). 0 when the log lacks that task; -1 when its field is
 * refused. */
static int replay_use_task(replay_t *r, int64_t id)
{
  static firas_field_t field;
  const firas_exec_task_t *t = firas_log_task(r->log, id);
  if (!t)
    return 0;
  char why[200] = "";
  if (firas_task_to_field(t, r->sc->num_joints, &field, why, sizeof why) != FIRAS_OK ||
      firas_control_set_field(r->active, &field) != FIRAS_OK) {
    fprintf(stderr, "firas-bench: EXEC_TASK %lld: field refused%s%s\n",
            (long long)id, why[0] ? ": " : "", why);
    return -1;
  }
  firas_control_task_from_msg(t, &r->task); /* judged by execution, logged */
  r->task_id = id;
  r->active_objects = field.num_objects;
  r->active_psps = field.num_psps;
  r->tasks++;
  return 1;
}

/* One logged tick through both fields, each step timed; the active
 * replay's torques against the command's. */
static firas_status_t replay_tick(replay_t *r, const firas_arm_state_t *s,
                                  const firas_arm_command_t *c)
{
  double tau_a[FIRAS_MAX_JOINTS], tau_f[FIRAS_MAX_JOINTS];
  const int n = r->sc->num_joints;
  int64_t t0 = firas_wall_ns();
  firas_status_t st = firas_control_step(r->active, &r->task, s->q, s->qd, tau_a, NULL);
  int64_t t1 = firas_wall_ns();
  if (st == FIRAS_OK)
    st = firas_control_step(r->full, &r->task, s->q, s->qd, tau_f, NULL);
  int64_t t2 = firas_wall_ns();
  if (st != FIRAS_OK) {
    fprintf(stderr, "firas-bench: tick %lld: the control law failed (%s)\n",
            (long long)s->tick, firas_strerror(st));
    return st;
  }
  int64_t *a = &r->ns_active[r->ticks], *f = &r->ns_full[r->ticks];
  *a = r->pass == 0 || t1 - t0 < *a ? t1 - t0 : *a;
  *f = r->pass == 0 || t2 - t1 < *f ? t2 - t1 : *f;
  r->ticks++;
  r->sum_objects += r->active_objects;
  r->sum_psps += r->active_psps;
  for (int j = 0; j < n && j < c->num_joints; j++) {
    r->max_dtau = fmax(r->max_dtau, fabs(tau_a[j] - c->tau[j]));
    r->max_dtau_full = fmax(r->max_dtau_full, fabs(tau_f[j] - c->tau[j]));
  }
  return FIRAS_OK;
}

/* Every state of the log that a command with a task answered, in order:
 * one pass. */
static firas_status_t replay_pass(replay_t *r)
{
  int hint = 0;
  r->ticks = r->tasks = r->skipped = 0;
  r->sum_objects = r->sum_psps = 0;
  r->task_id = 0; /* each pass applies its tasks again */
  for (int k = 0; k < r->log->num_states; k++) {
    const firas_arm_state_t *s = &r->log->states[k];
    if (firas_log_state_repeats(r->log, k) || s->num_joints != r->sc->num_joints)
      continue;
    const firas_arm_command_t *c = firas_log_command_for(r->log, s->tick, &hint);
    if (!c || c->task_id <= 0)
      continue;
    int used = c->task_id == r->task_id ? 1 : replay_use_task(r, c->task_id);
    if (used < 0)
      return FIRAS_ERR_INVALID_ARG;
    if (used == 0) {
      r->skipped++;
      continue;
    }
    firas_status_t st = replay_tick(r, s, c);
    if (st != FIRAS_OK)
      return st;
  }
  return FIRAS_OK;
}

/* r->passes passes: the time of each tick is the least of its passes (a
 * tick the scheduler preempted in one pass has its cost in another; the
 * run's execution level runs at real-time priority). */
static firas_status_t replay_all(replay_t *r)
{
  firas_status_t st = FIRAS_OK;
  for (r->pass = 0; r->pass < r->passes && st == FIRAS_OK; r->pass++)
    st = replay_pass(r);
  return st;
}

static void replay_destroy(replay_t *r)
{
  firas_control_destroy(r->active);
  firas_control_destroy(r->full);
  free(r->ns_active);
}

/* Two controllers of sc's arm, options as firas-execution's: `active`
 * without a field yet, `full` with the scenario's whole field. */
static firas_status_t replay_create(replay_t *r, const firas_model_t *model,
                                    const firas_scenario_t *sc,
                                    const firas_log_t *log, int passes)
{
  static firas_field_t whole;
  memset(r, 0, sizeof *r);
  r->log = log;
  r->sc = sc;
  r->passes = passes;
  firas_control_options_t opt = firas_control_options_from_scenario(sc);
  opt.log = NULL;
  firas_status_t st = firas_control_create(model, &opt, &r->active);
  if (st == FIRAS_OK)
    st = firas_control_create(model, &opt, &r->full);
  if (st == FIRAS_OK && (st = firas_field_from_scenario(sc, &whole)) == FIRAS_OK)
    st = firas_control_set_field(r->full, &whole);
  if (st != FIRAS_OK) {
    fprintf(stderr, "firas-bench: %s: cannot build the controllers (%s)\n", sc->name,
            firas_strerror(st));
    return st;
  }
  r->full_objects = whole.num_objects;
  r->full_psps = whole.num_psps;
  r->ns_active = malloc(2 * (size_t)(log->num_states + 1) * sizeof *r->ns_active);
  r->ns_full = r->ns_active + log->num_states + 1;
  return r->ns_active ? FIRAS_OK : FIRAS_ERR_NOMEM;
}

/* The replay's line (tools/bench.sh --help says what it means). */
static void replay_print(replay_t *r)
{
  int64_t ma, pa, mf, pf;
  stats(r->ns_active, r->ticks, &ma, &pa);
  stats(r->ns_full, r->ticks, &mf, &pf);
  printf("activeset %s: %d ticks (least of %d passes), %d tasks, %d skipped; active %.1f objects x %.1f "
         "PSPs: median %.2f us, p99 %.2f us; full %d objects x %d PSPs: median %.2f us, "
         "p99 %.2f us; full/active median %.2f, p99 %.2f; torques against ARM_COMMAND: "
         "largest difference %.2g N.m%s (full field: %.2g N.m)\n",
         r->sc->name, r->ticks, r->passes, r->tasks, r->skipped, r->sum_objects / r->ticks,
         r->sum_psps / r->ticks, ma * 1e-3, pa * 1e-3, r->full_objects, r->full_psps,
         mf * 1e-3, pf * 1e-3, (double)mf / (double)ma, (double)pf / (double)pa,
         r->max_dtau, r->max_dtau > ACTIVESET_TAU_TOL ? " MISMATCH" : "",
         r->max_dtau_full);
}

/* firas-bench activeset RUN.lcmlog [PASSES] [--scenario FILE] [--prefix P]. */
static firas_status_t cmd_activeset(const firas_proc_t *p, char **a, int n)
{
  static firas_scenario_t sc;
  firas_log_t *log = NULL;
  firas_model_t *model = NULL;
  replay_t r = {0};
  firas_status_t st = firas_log_load(a[1], p->prefix, &log);
  if (st != FIRAS_OK) {
    fprintf(stderr, "firas-bench: %s: %s\n", a[1], firas_strerror(st));
    return st;
  }
  if ((st = replay_scenario(p, a[1], log, &sc)) == FIRAS_OK &&
      (st = firas_model_create(&sc, &model)) == FIRAS_OK &&
      (st = replay_create(&r, model, &sc, log, count_arg(a, n, 2, 3))) == FIRAS_OK &&
      (st = replay_all(&r)) == FIRAS_OK && r.ticks == 0) {
    fprintf(stderr, "firas-bench: %s: no %sARM_STATE answered by an ARM_COMMAND of "
            "a logged task\n", a[1], p->prefix);
    st = FIRAS_ERR_INVALID_ARG;
  }
  if (st == FIRAS_OK)
    replay_print(&r);
  replay_destroy(&r);
  firas_model_destroy(model);
  firas_log_destroy(log);
  return st;
}

/* ------------------------------------------------------- model vs KDL */

typedef struct {
  const firas_model_t *model;
  firas_data_t *data;
  firas_kdl_t *kdl;
  int n;
  double out[6 * FIRAS_MAX_JOINTS * FIRAS_MAX_JOINTS];
} kctx_t;

/* Every kernel starts from q and does all it needs (firas: firas_fk
 * first, as KDL's solvers run their own recursion). */
typedef firas_status_t (*kernel_fn)(kctx_t *c, const double *q);

static firas_status_t m_fk(kctx_t *c, const double *q)
{
  return firas_fk(c->model, c->data, q);
}

static firas_status_t m_tool_jacobian(kctx_t *c, const double *q)
{
  double x[3];
  firas_status_t st = firas_fk(c->model, c->data, q);
  if (st == FIRAS_OK)
    st = firas_tool(c->model, c->data, x, c->out);
  if (st == FIRAS_OK)
    st = firas_link_angular_jacobian(c->model, c->data, c->n - 1, c->out + 3 * c->n);
  return st;
}

static firas_status_t m_link_jacobians(kctx_t *c, const double *q)
{
  static const double origin[3] = {0, 0, 0};
  firas_status_t st = firas_fk(c->model, c->data, q);
  for (int i = 0; i < c->n && st == FIRAS_OK; i++) {
    st = firas_point_jacobian(c->model, c->data, i, origin, c->out);
    if (st == FIRAS_OK)
      st = firas_link_angular_jacobian(c->model, c->data, i, c->out + 3 * c->n);
  }
  return st;
}

static firas_status_t m_gravity(kctx_t *c, const double *q)
{
  firas_status_t st = firas_fk(c->model, c->data, q);
  return st == FIRAS_OK ? firas_gravity_torque(c->model, c->data, c->out) : st;
}

static firas_status_t m_mass(kctx_t *c, const double *q)
{
  firas_status_t st = firas_fk(c->model, c->data, q);
  return st == FIRAS_OK ? firas_mass_matrix(c->model, c->data, c->out) : st;
}

static firas_status_t k_fk(kctx_t *c, const double *q) { return firas_kdl_fk(c->kdl, q); }
static firas_status_t k_tool_jacobian(kctx_t *c, const double *q)
{
  return firas_kdl_tool_jacobian(c->kdl, q);
}
static firas_status_t k_link_jacobians(kctx_t *c, const double *q)
{
  return firas_kdl_link_jacobians(c->kdl, q);
}
static firas_status_t k_gravity(kctx_t *c, const double *q)
{
  return firas_kdl_gravity(c->kdl, q, c->out);
}
static firas_status_t k_mass(kctx_t *c, const double *q)
{
  return firas_kdl_mass(c->kdl, q, c->out);
}

static const struct {
  const char *name;
  kernel_fn firas, kdl;
} kernels[] = {
    {"fk (every link frame)", m_fk, k_fk},
    {"tool Jacobian (6 x n)", m_tool_jacobian, k_tool_jacobian},
    {"every link Jacobian (6 x n each)", m_link_jacobians, k_link_jacobians},
    {"gravity torques", m_gravity, k_gravity},
    {"mass matrix", m_mass, k_mass},
};

enum { KERNEL_QS = 64, KERNEL_ROUNDS = 11 };

/* ns per call of f over `calls` calls cycling through qs; -1 if it fails. */
static double time_kernel(kernel_fn f, kctx_t *c, const double *qs, int calls)
{
  int64_t t0 = firas_wall_ns();
  for (int k = 0; k < calls; k++)
    if (f(c, qs + (k % KERNEL_QS) * FIRAS_MAX_JOINTS) != FIRAS_OK)
      return -1;
  return (double)(firas_wall_ns() - t0) / calls;
}

/* One kernel: firas and KDL in alternating rounds, the median of each. */
static firas_status_t kernel_line(const firas_scenario_t *sc, int i, kctx_t *c,
                                  const double *qs, int calls)
{
  int64_t f[KERNEL_ROUNDS], k[KERNEL_ROUNDS], mf, mk, unused;
  const int per_round = calls / KERNEL_ROUNDS + 1;
  for (int r = 0; r < KERNEL_ROUNDS; r++) {
    f[r] = (int64_t)(1000 * time_kernel(kernels[i].firas, c, qs, per_round));
    k[r] = (int64_t)(1000 * time_kernel(kernels[i].kdl, c, qs, per_round));
    if (f[r] < 0 || k[r] < 0) {
      fprintf(stderr, "firas-bench: kernel %s failed\n", kernels[i].name);
      return FIRAS_ERR_INVALID_ARG;
    }
  }
  stats(f, KERNEL_ROUNDS, &mf, &unused);
  stats(k, KERNEL_ROUNDS, &mk, &unused);
  printf("kdl %s %s: firas %.0f ns, KDL %.0f ns, firas/KDL %.2f\n", sc->name,
         kernels[i].name, mf / 1000.0, mk / 1000.0, mk > 0 ? (double)mf / mk : 0.0);
  return FIRAS_OK;
}

/* Exact distance cost per call, cold (firas_primitive_distance) and warm
 * (firas_primitive_distance_warm, the hint of the previous call), for an
 * ellipsoid and a superquadric, on a point walking 1 mm per call outside
 * them (as a PSP moves between ticks). Prints per shape: name, median and
 * p99 ns cold, median and p99 ns warm, the share of calls warm started. */
static firas_status_t cmd_distance(const firas_proc_t *p, char **a, int n)
{
  (void)p;
  const int calls = count_arg(a, n, 1, 20000);
  static const firas_prim_spec_t shapes[] = {
      {FIRAS_PRIM_ELLIPSOID, {{0.4, -0.2, 0.3}, {0.3, -0.5, 1.1}}, {0.3, 0.15, 0.1}, {0}},
      {FIRAS_PRIM_SUPERQUADRIC, {{0.4, -0.2, 0.3}, {0.3, -0.5, 1.1}}, {0.25, 0.2, 0.15},
       {2.5, 4, 8}}};
  int64_t *ns[2] = {malloc((size_t)calls * sizeof(int64_t)),
                    malloc((size_t)calls * sizeof(int64_t))};
  for (int s = 0; s < 2 && ns[0] && ns[1]; s++) {
    firas_primitive_t P;
    firas_primitive_init(&shapes[s], &P);
    firas_distance_hint_t h = {{0, 0, 0}, 0};
    double x[3] = {0.9, 0.3, 0.5}, g[3], sink = 0;
    int warm = 0;
    srand48(11);
    for (int k = 0; k < calls; k++) {
      for (int i = 0; i < 3; i++)
        x[i] += 1e-3 * (2 * drand48() - 1);
      int64_t t0 = firas_wall_ns();
      sink += firas_primitive_distance(&P, x, g);
      int64_t t1 = firas_wall_ns();
      sink -= firas_primitive_distance_warm(&P, x, g, &h);
      ns[1][k] = firas_wall_ns() - t1;
      ns[0][k] = t1 - t0;
      warm += h.valid == 2;
    }
    for (int m = 0; m < 2; m++)
      qsort(ns[m], (size_t)calls, sizeof(int64_t), cmp_i64);
    printf("%s %lld %lld %lld %lld %.3f%s\n", s ? "superquadric" : "ellipsoid",
           (long long)ns[0][calls / 2], (long long)ns[0][(int)(0.99 * calls)],
           (long long)ns[1][calls / 2], (long long)ns[1][(int)(0.99 * calls)],
           (double)warm / calls, fabs(sink) < 1e-6 * calls ? "" : " MISMATCH");
  }
  free(ns[0]);
  free(ns[1]);
  return FIRAS_OK;
}

static firas_status_t cmd_kernels(const firas_proc_t *p, char **a, int n)
{
  (void)p;
  static firas_scenario_t sc;
  static kctx_t c;
  static double qs[KERNEL_QS * FIRAS_MAX_JOINTS];
  firas_model_t *model = NULL;
  firas_status_t st = load(a[1], &sc);
  if (st != FIRAS_OK)
    return st;
  if ((st = firas_model_create(&sc, &model)) != FIRAS_OK ||
      (st = firas_data_create(model, &c.data)) != FIRAS_OK ||
      (st = firas_kdl_create(&sc, &c.kdl)) != FIRAS_OK)
    fprintf(stderr, "firas-bench: cannot build the models of %s\n", sc.name);
  c.model = model;
  c.n = sc.num_joints;
  srand48(11);
  for (int k = 0; k < KERNEL_QS; k++)
    random_state(&sc, qs + k * FIRAS_MAX_JOINTS, NULL);
  const int calls = count_arg(a, n, 2, 200000);
  const int num = (int)(sizeof kernels / sizeof kernels[0]);
  for (int i = 0; i < num && st == FIRAS_OK; i++)
    st = kernel_line(&sc, i, &c, qs, calls);
  firas_kdl_destroy(c.kdl);
  firas_data_destroy(c.data);
  firas_model_destroy(model);
  return st;
}

/* -------------------------------------------------------- the bus */

/* Ping-pong carries an ARM_STATE-sized message (6 joints) each way. */
typedef struct {
  lcm_t *lcm;
  int64_t count;
  int64_t last_tick;
} pp_t;

static void on_ping(const lcm_recv_buf_t *rbuf, const char *ch,
                    const firas_arm_state_t *msg, void *user)
{
  (void)rbuf;
  (void)ch;
  pp_t *pp = user;
  firas_arm_state_t_publish(pp->lcm, "PONG", msg);
}

static void on_pong(const lcm_recv_buf_t *rbuf, const char *ch,
                    const firas_arm_state_t *msg, void *user)
{
  (void)rbuf;
  (void)ch;
  pp_t *pp = user;
  pp->last_tick = msg->tick;
  pp->count++;
}

static firas_status_t cmd_pong(const firas_proc_t *p, char **a, int n)
{
  pp_t pp = {0};
  if (firas_proc_lcm(p, &pp.lcm) != FIRAS_OK)
    return FIRAS_ERR_LCM;
  const double seconds = n > 1 ? atof(a[1]) : 30;
  firas_arm_state_t_subscribe(pp.lcm, "PING", on_ping, &pp);
  int64_t end = firas_wall_ns() + (int64_t)(seconds * 1e9);
  while (firas_wall_ns() < end)
    lcm_handle_timeout(pp.lcm, 100);
  lcm_destroy(pp.lcm);
  return FIRAS_OK;
}

static firas_status_t cmd_ping(const firas_proc_t *p, char **a, int n)
{
  pp_t pp = {0};
  if (firas_proc_lcm(p, &pp.lcm) != FIRAS_OK)
    return FIRAS_ERR_LCM;
  const double seconds = n > 1 ? atof(a[1]) : 3;
  double v[6] = {0};
  firas_arm_state_t msg = {.num_joints = 6, .q = v, .qd = v, .tau = v};
  firas_arm_state_t_subscribe(pp.lcm, "PONG", on_pong, &pp);
  /* Wait for the pong process to answer before timing. */
  int64_t give_up = firas_wall_ns() + 5000000000LL;
  while (pp.count == 0 && firas_wall_ns() < give_up) {
    firas_arm_state_t_publish(pp.lcm, "PING", &msg);
    lcm_handle_timeout(pp.lcm, 50);
  }
  if (pp.count == 0) {
    fprintf(stderr, "firas-bench: no pong\n");
    lcm_destroy(pp.lcm);
    return FIRAS_ERR_LCM;
  }
  pp.count = 0;
  int64_t t0 = firas_wall_ns(), end = t0 + (int64_t)(seconds * 1e9);
  while (firas_wall_ns() < end) {
    msg.tick++;
    firas_arm_state_t_publish(pp.lcm, "PING", &msg);
    while (pp.last_tick != msg.tick)
      if (lcm_handle_timeout(pp.lcm, 100) <= 0)
        break; /* a lost datagram: send the next one */
  }
  printf("%.0f\n", (double)pp.count / ((double)(firas_wall_ns() - t0) * 1e-9));
  lcm_destroy(pp.lcm);
  return FIRAS_OK;
}

/* One ARM_STATE as the watch heard it: its tick, its deadline misses, when. */
typedef struct {
  int64_t tick, ns, misses;
  int seen;
} watch_t;

static void on_state(const lcm_recv_buf_t *rbuf, const char *ch,
                     const firas_arm_state_t *msg, void *user)
{
  (void)rbuf;
  (void)ch;
  watch_t *w = user;
  if (msg->faults & FIRAS_ARM_STATE_T_FAULT_WAITING)
    return; /* lockstep, not started yet */
  if (w->seen)
    return;
  w->tick = msg->tick;
  w->ns = firas_wall_ns();
  w->misses = msg->deadline_misses;
  w->seen = 1;
}

/* The first ARM_STATE past the lockstep wait heard on a bus joined only
 * for it (into w): the watch must not be a listener of the loop it
 * measures, as every process on the bus wakes for every message. */
static firas_status_t watch_sample(const firas_proc_t *p, const char *ch, watch_t *w)
{
  lcm_t *lcm = NULL;
  if (firas_proc_lcm(p, &lcm) != FIRAS_OK)
    return FIRAS_ERR_LCM;
  *w = (watch_t){0};
  firas_arm_state_t_subscribe(lcm, ch, on_state, w);
  const int64_t give_up = firas_wall_ns() + 10000000000LL;
  while (!w->seen && firas_wall_ns() < give_up)
    lcm_handle_timeout(lcm, 100);
  lcm_destroy(lcm);
  if (w->seen)
    return FIRAS_OK;
  fprintf(stderr, "firas-bench: no ARM_STATE on %s\n", ch);
  return FIRAS_ERR_LCM;
}

/* The plant's rate and misses between two states sampled `seconds` apart,
 * off the bus in between. */
static firas_status_t cmd_watch(const firas_proc_t *p, char **a, int n)
{
  char *end = NULL;
  const double seconds = n > 1 ? strtod(a[1], &end) : 3;
  if (n > 1 && (end == a[1] || *end || !(seconds > 0 && seconds < 86400))) {
    fprintf(stderr, "firas-bench: watch: S '%s': expected seconds > 0\n", a[1]);
    return FIRAS_ERR_INVALID_ARG;
  }
  firas_channels_t chs;
  if (firas_channels_make(&chs, n > 2 ? a[2] : p->prefix) != FIRAS_OK) {
    fprintf(stderr, "firas-bench: PREFIX: too long\n");
    return FIRAS_ERR_INVALID_ARG;
  }
  watch_t w0, w1;
  firas_status_t st = watch_sample(p, chs.arm_state, &w0);
  if (st != FIRAS_OK)
    return st;
  const struct timespec nap = {(time_t)seconds,
                               (long)((seconds - (double)(time_t)seconds) * 1e9)};
  while (nanosleep(&nap, NULL) != 0 && errno == EINTR)
    ; /* (a signal: the run is being stopped; the sample below says so) */
  if ((st = watch_sample(p, chs.arm_state, &w1)) != FIRAS_OK)
    return st;
  if (w1.tick <= w0.tick) {
    fprintf(stderr, "firas-bench: the plant did not step in %g s\n", seconds);
    return FIRAS_ERR_LCM;
  }
  printf("%.0f %lld %lld\n",
         (double)(w1.tick - w0.tick) / ((double)(w1.ns - w0.ns) * 1e-9),
         (long long)(w1.misses - w0.misses), (long long)(w1.tick - w0.tick));
  return FIRAS_OK;
}

/* ------------------------------------------------------ the commands */

static const char usage[] =
    "usage: firas-bench [--lcm-url URL] [--scenario FILE] [--prefix P] MEASUREMENT [ARGS]\n"
    "The measuring parts of ./firas bench (tools/bench.sh --help says what its\n"
    "table's lines mean). Times are wall-clock ns on this machine, as loaded.\n"
    "  control SCENARIO [TICKS]  execution tick (firas_control_step at random\n"
    "                            states, no obstacles), default 20000 ticks:\n"
    "                            'tick NAME: N joints, median NS ns, p99 NS ns'\n"
    "  field SCENARIO [TICKS]    the tick among 10 primitives x 30 PSPs and the\n"
    "                            bare tick in alternating batches over the same\n"
    "                            states (5000 each), each batch 3 times: 'field\n"
    "                            NAME: ... median, p99, p99/median; bare median,\n"
    "                            p99; field/bare median' of the first pass (wall\n"
    "                            times, preemption included); 'field-least NAME:\n"
    "                            ...' the same of each state's least of the 3\n"
    "                            passes (the tick's own cost, preemption left out);\n"
    "                            'field-random NAME: ...' and 'field-random-least\n"
    "                            NAME: ...' the same among 10 random primitives\n"
    "                            of the 6 types (3-15 cm, 0.3-1 m from the base,\n"
    "                            influence 0.1 m);\n"
    "                            and 'setup NAME: ...' the median time of\n"
    "                            firas_control_set_field for that field\n"
    "  kernels SCENARIO [CALLS]  model/ against Orocos KDL on the same arm (the\n"
    "                            chain of tests/model), firas and KDL in\n"
    "                            alternating rounds (200000 calls each), each\n"
    "                            from joint values: 'kdl NAME KERNEL: firas NS ns,\n"
    "                            KDL NS ns, firas/KDL RATIO' for every link frame,\n"
    "                            the tool Jacobian, every link Jacobian (KDL: one\n"
    "                            solver call per link), gravity, mass matrix\n"
    "  distance [CALLS]          exact distance per call to an ellipsoid and a\n"
    "                            superquadric, cold and warm started (the last\n"
    "                            call's closest point), on a point walking 1 mm\n"
    "                            per call (20000 calls): 'SHAPE COLD_MED COLD_P99\n"
    "                            WARM_MED WARM_P99 WARM_SHARE' (ns)\n"
    "  pong [S]                  answers every PING with a PONG for S s (30)\n"
    "  ping [S]                  round trips per second to pong over S s (3):\n"
    "                            prints the rate\n"
    "  floor [S [DT_MS]]         the machine's floor under the plant's misses:\n"
    "                            a loop that only sleeps to a deadline every\n"
    "                            DT_MS (1) for S s (10), at the plant's real-time\n"
    "                            set-up (--rt-priority, default SCHED_FIFO 40;\n"
    "                            mlockall), a miss counted as the plant counts\n"
    "                            one (woken a period late): 'MISSES TICKS\n"
    "                            WORST_US' (the worst lateness, us)\n"
    "  tasks SCENARIO [PERIOD_MS [S]]\n"
    "                            an EXEC_TASK every PERIOD_MS (100) for S s (10),\n"
    "                            as one strategic instance: the scenario's first\n"
    "                            op with its objects padded to 10 by costly\n"
    "                            shapes 3 m away (beyond every influence), new\n"
    "                            task ids; EXEC_STATUS heard meanwhile: prints\n"
    "                            'SENT STARTED OBJECTS PSPS' (STARTED: distinct\n"
    "                            task ids of ours execution reported running)\n"
    "  watch [S] [PREFIX]        two ARM_STATEs S s (3) apart, off the bus in\n"
    "                            between (a listener wakes for every message\n"
    "                            of the loop): prints 'RATE MISSES TICKS' (ticks/s,\n"
    "                            the plant's deadline misses and ticks between)\n"
    "  activeset RUN.lcmlog [PASSES]\n"
    "                            a run's logged ARM_STATEs (those an ARM_COMMAND\n"
    "                            of a logged task answered) through\n"
    "                            firas_control_step twice, each step timed: with\n"
    "                            the field of the EXEC_TASK the command names (the\n"
    "                            active set strategic chose) and with the\n"
    "                            scenario's whole field, same goal and gains; a\n"
    "                            tick's time is the least of PASSES passes over\n"
    "                            the log (3: the scheduler's preemptions out):\n"
    "                            'activeset NAME: T ticks (least of N passes), K\n"
    "                            tasks, S skipped (task not in the log); active O\n"
    "                            objects x P PSPs (means over the ticks): median,\n"
    "                            p99 us; full O objects x P PSPs: median, p99 us;\n"
    "                            full/active median, p99; torques against\n"
    "                            ARM_COMMAND: largest difference D N.m (full\n"
    "                            field: D N.m)', the largest torque difference of\n"
    "                            each replay from the logged commands: MISMATCH\n"
    "                            after the first above 1e-6 (the replay is not the\n"
    "                            run's law); the second is small when what the\n"
    "                            active set leaves out exerts no force\n"
    "  --scenario FILE           activeset: the run's scenario (default: the log's\n"
    "                            SCENARIO message)\n"
    FIRAS_PROC_PACKAGE_PATH_USAGE
    "  --prefix P                activeset: the run's channel prefix\n"
    "  --lcm-url URL             the bus (default LCM_DEFAULT_URL)\n"
    "  --help                    this text\n";

typedef firas_status_t (*cmd_fn)(const firas_proc_t *p, char **a, int n);

/* The measurements: name, how many arguments it needs after its name and
 * what they are. */
static const struct {
  const char *name;
  int min_args;
  const char *needs;
  cmd_fn fn;
} cmds[] = {
    {"activeset", 1, "a RUN.lcmlog", cmd_activeset},
    {"control", 1, "a SCENARIO", cmd_control},
    {"distance", 0, "", cmd_distance},
    {"field", 1, "a SCENARIO", cmd_field},
    {"floor", 0, "", bench_floor},
    {"kernels", 1, "a SCENARIO", cmd_kernels},
    {"pong", 0, "", cmd_pong},
    {"ping", 0, "", cmd_ping},
    {"tasks", 1, "a SCENARIO", bench_tasks},
    {"watch", 0, "", cmd_watch},
};

/* The measurement a[0] names, with its arguments after it. */
static firas_status_t run(const firas_proc_t *p, char **a, int n)
{
  for (size_t i = 0; i < sizeof cmds / sizeof cmds[0]; i++) {
    if (strcmp(a[0], cmds[i].name))
      continue;
    if (n - 1 < cmds[i].min_args) {
      fprintf(stderr, "firas-bench: %s needs %s (see --help)\n", a[0], cmds[i].needs);
      return FIRAS_ERR_INVALID_ARG;
    }
    return cmds[i].fn(p, a, n);
  }
  fprintf(stderr, "firas-bench: unknown measurement '%s' (see --help)\n", a[0]);
  return FIRAS_ERR_INVALID_ARG;
}

int main(int argc, char **argv)
{
  const firas_proc_spec_t spec = {
      .program = "firas-bench", .usage = usage, .common = FIRAS_PROC_BUS | FIRAS_PROC_SCENARIO,
      .min_args = 1, .max_args = 4, .args_name = "a measurement"};
  firas_proc_t p;
  firas_status_t st = firas_proc_parse(&spec, argc, argv, &p);
  if (st != FIRAS_OK || p.exit_now)
    return firas_proc_exit_code(st);
  return firas_proc_exit_code(run(&p, p.args, p.num_args));
}
