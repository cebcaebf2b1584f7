/*
 * firas-execution: the paper's execution level as a process. Answers every
 * ARM_STATE with one ARM_COMMAND from the current EXEC_TASK (none before the
 * first task) and publishes EXEC_STATUS. The logic is in exec.c; this file
 * parses flags and moves bytes. A task's field is set up off the tick, on
 * the thread of task_worker.c: the ARM_STATE path only collects a finished
 * set-up, never waits for one (except with --lockstep).
 */
#include <lcm/lcm.h>
#include <stdio.h>
#include <stdlib.h>

#include "exec.h"
#include "firas/guard.h"
#include "firas/proc.h"
#include "task_worker.h"

#define PROG "firas-execution"

static const char usage[] =
    "usage: firas-execution --scenario FILE [--prefix P] [--lcm-url URL]\n"
    "                       [--status-every N] [--lockstep] [--rt-priority N]\n"
    "                       [--cpu N] [--world-ahead S] [--ignore-world] [--help]\n"
    "  --scenario FILE    scenario JSON (the arm model, dt, efforts)\n"
    "  --prefix P         channel prefix (default none)\n"
    "  --lcm-url URL      LCM provider (default $LCM_DEFAULT_URL)\n"
    "  --status-every N   EXEC_STATUS every N states (default 10), and\n"
    "                     on every change of state\n"
    "  --lockstep         the plant runs --lockstep (./firas run passes it):\n"
    "                     a state waits for the set-up of a task that\n"
    "                     arrived before it, so a task starts at the first\n"
    "                     state after it arrived and the run is reproducible;\n"
    "                     without it, a task starts at the first state after\n"
    "                     its set-up finished and no state ever waits\n"
    "  --world-ahead S    WORLD extrapolated to each state by at most S s (0.05)\n"
    "  --ignore-world     objects stay where the task put them (tests)\n"
    FIRAS_PROC_REALTIME_USAGE
    "  --version          the firas version\n";

typedef struct {
  lcm_t *lcm;
  exec_node_t *node;
  task_worker_t *worker; /* sets tasks up off the tick */
  int lockstep;          /* --lockstep: a state waits for a set-up */
  int wait_world;        /* ... and for WORLD, when the scenario's world evolves */
  const firas_channels_t *ch;
  unsigned char buf[4096]; /* encode buffer: publishing never allocates */
} app_t;

static void publish(app_t *a, int mask)
{
  if (mask & EXEC_SEND_COMMAND) {
    int len = firas_arm_command_t_encode(a->buf, 0, sizeof a->buf,
                                         exec_node_command(a->node));
    if (len > 0)
      lcm_publish(a->lcm, a->ch->arm_command, a->buf, len);
  }
  if (mask & EXEC_SEND_STATUS) {
    int len = firas_exec_status_t_encode(a->buf, 0, sizeof a->buf,
                                         exec_node_status(a->node));
    if (len > 0)
      lcm_publish(a->lcm, a->ch->exec_status, a->buf, len);
  }
}

/* A state answered: a finished set-up collected, the command published. */
static void answer(app_t *a, firas_status_t rc, const exec_arm_state_t *st)
{
  if (task_worker_collect(a->worker, a->lockstep) == EXEC_TASK_ACCEPTED) {
    char line[400]; /* one line per task that starts */
    exec_describe_task(exec_node_task(a->node), line, sizeof line);
    fprintf(stderr, PROG ": %s\n", line);
  }
  publish(a, exec_on_state(a->node, rc, st));
}

static void on_state(const lcm_recv_buf_t *rbuf, const char *channel,
                     void *user)
{
  (void)channel;
  app_t *a = user;
  exec_arm_state_t st;
  firas_status_t rc =
      firas_arm_state_decode_fixed(rbuf->data, (int)rbuf->data_size, &st);
  if (!(a->wait_world && exec_hold(a->node, rc, &st, firas_wall_ns())))
    answer(a, rc, &st); /* else once WORLD catches up (release_held) */
}

/* Lockstep: the state held for WORLD, when it is to be answered. */
static void release_held(app_t *a)
{
  firas_status_t rc;
  const exec_arm_state_t *st = exec_release(a->node, firas_wall_ns(), &rc);
  if (st)
    answer(a, rc, st);
}

static void on_world(const lcm_recv_buf_t *rbuf, const char *channel, void *a)
{
  static firas_poses_msg_t w; /* fixed storage: nothing allocates */
  (void)channel;
  exec_on_world(((app_t *)a)->node,
                firas_world_decode_fixed(rbuf->data, (int)rbuf->data_size, &w), &w);
  release_held(a);
}

static void on_task(const lcm_recv_buf_t *rbuf, const char *channel,
                    void *user)
{
  app_t *a = user;
  /* Tasks are rare: the guarded decoder allocates their arrays here (never
   * on the per-tick ARM_STATE path); the worker frees them when done. */
  firas_exec_task_t *t = malloc(sizeof *t);
  char why[256];
  if (!t)
    return; /* out of memory: as if lost on the bus (it is sent again) */
  if (firas_exec_task_decode_guarded(rbuf->data, (int)rbuf->data_size, t,
                                     why, sizeof why) != FIRAS_OK) {
    exec_on_bad_message(a->node, channel, why);
    free(t);
    return;
  }
  if (exec_task_admit(a->node, t) == EXEC_TASK_PREPARE)
    task_worker_submit(a->worker, t); /* the worker owns t now */
  else
    firas_exec_task_t_destroy(t);
}

/* The node on the bus until a signal. */
static firas_status_t run(const firas_proc_t *p, const firas_scenario_t *sc,
                          app_t *a)
{
  firas_status_t st = firas_proc_lcm(p, &a->lcm);
  if (st != FIRAS_OK)
    return st;
  lcm_subscribe(a->lcm, p->ch.arm_state, on_state, a);
  lcm_subscribe(a->lcm, p->ch.exec_task, on_task, a);
  lcm_subscribe(a->lcm, p->ch.world, on_world, a);
  if ((st = task_worker_start(a->node, &a->worker)) != FIRAS_OK) {
    lcm_destroy(a->lcm);
    return st;
  }
  firas_proc_signals(0);
  fprintf(stderr, PROG ": %s, %d joints, dt %g s, channels %s*\n", sc->name,
          sc->num_joints, sc->sim.dt_s, p->prefix);
  while (st == FIRAS_OK && !firas_proc_stopping()) {
    st = firas_proc_handle(p, a->lcm, 2, NULL);
    release_held(a); /* a state held for WORLD too long */
  }
  task_worker_stop(a->worker);
  lcm_destroy(a->lcm);
  return st;
}

int main(int argc, char **argv)
{
  long status_every = 10;
  double world_ahead = EXEC_WORLD_AHEAD_MAX_S;
  int ignore_world = 0;
  static app_t a;
  const firas_flag_t flags[] = {
      {.name = "status-every", .kind = FIRAS_FLAG_INT, .out = &status_every,
       .min = 1, .max = 1000000, .expected = "an integer >= 1"},
      {.name = "lockstep", .kind = FIRAS_FLAG_SWITCH, .out = &a.lockstep,
       .value = 1},
      {.name = "world-ahead", .kind = FIRAS_FLAG_DOUBLE, .out = &world_ahead,
       .min = 0, .max = 1, .expected = "seconds in [0, 1]"},
      {.name = "ignore-world", .kind = FIRAS_FLAG_SWITCH, .out = &ignore_world,
       .value = 1},
      {0}};
  const firas_proc_spec_t spec = {
      .program = PROG, .usage = usage, .flags = flags,
      .common = FIRAS_PROC_SCENARIO_REQUIRED | FIRAS_PROC_BUS |
                FIRAS_PROC_REALTIME};
  firas_proc_t p;
  static firas_scenario_t sc; /* large: keep it off the stack */
  firas_status_t st = firas_proc_start(&spec, argc, argv, &p, &sc);
  if (st != FIRAS_OK || p.exit_now)
    return firas_proc_exit_code(st);
  (void)firas_proc_realtime(&p); /* answers the plant: always; before the
                                    node copies stderr; refused: a warning */
  firas_model_t *model = NULL;
  if ((st = firas_model_create(&sc, &model)) != FIRAS_OK) {
    fprintf(stderr, PROG ": %s: cannot build the model: %s\n", p.scenario,
            firas_strerror(st));
    return 1;
  }
  a.ch = &p.ch;
  firas_control_options_t copt = firas_control_options_from_scenario(&sc);
  st = exec_node_create(model, &copt, (int)status_every, stderr, &a.node);
  if (st == FIRAS_OK)
    exec_set_world_options(a.node, !ignore_world, world_ahead);
  for (int i = 0; i < sc.num_objects; i++) /* a still world: nothing to wait for */
    a.wait_world |= a.lockstep && firas_object_evolves(&sc.objects[i]);
  if (st != FIRAS_OK)
    fprintf(stderr, PROG ": %s: %s\n", p.scenario, firas_strerror(st));
  else
    st = run(&p, &sc, &a);
  exec_node_destroy(a.node);
  firas_model_destroy(model);
  return st == FIRAS_OK ? 0 : 1; /* past the flags and file: a failure */
}
