/*
 * firas-execution: the paper's execution level as a process. Answers every
 * ARM_STATE with one ARM_COMMAND from the current EXEC_TASK (none before the
 * first task) and publishes EXEC_STATUS. The logic is in exec.c, the bytes
 * in exec_bus.c; this file parses flags. A task's field is set up off the
 * tick, on the thread of task_worker.c: the ARM_STATE path only collects a
 * finished set-up, never waits for one (except with --lockstep).
 */
#include <stdio.h>

#include "exec_bus.h"
#include "firas/proc.h"

#define PROG "firas-execution"

static const char usage[] =
    "usage: firas-execution --scenario FILE [--prefix P] [--lcm-url URL]\n"
    "                       [--status-every N] [--lockstep] [--rt-priority N]\n"
    "                       [--cpu N] [--world-ahead S] [--ignore-world]\n"
    "                       [--upper-lockstep] [--help]\n"
    "  --scenario FILE    scenario JSON (the arm model, dt, efforts)\n"
    FIRAS_PROC_PACKAGE_PATH_USAGE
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
    "  --upper-lockstep   with --lockstep and a firas-strategic --lockstep (./firas\n"
    "                     run passes both): the status of every tick that is a\n"
    "                     multiple of --status-every is a sync status; the state\n"
    "                     a period later waits for strategic's answer to it (the\n"
    "                     status sent again every 5 ms while it is late), and a\n"
    "                     task starts exactly a period after the status it\n"
    "                     answers (docs/lockstep.md)\n"
    "  --world-ahead S    WORLD extrapolated to each state by at most S s (0.05)\n"
    "  --ignore-world     objects stay where the task put them (tests)\n"
    FIRAS_PROC_REALTIME_USAGE
    FIRAS_PROC_KEY_USAGE
    "  --version          the firas version\n";

int main(int argc, char **argv)
{
  long status_every = 10;
  double world_ahead = EXEC_WORLD_AHEAD_MAX_S;
  int ignore_world = 0;
  static exec_bus_t a;
  const firas_flag_t flags[] = {
      {.name = "status-every", .kind = FIRAS_FLAG_INT, .out = &status_every,
       .min = 1, .max = 1000000, .expected = "an integer >= 1"},
      {.name = "lockstep", .kind = FIRAS_FLAG_SWITCH, .out = &a.lockstep,
       .value = 1},
      {.name = "upper-lockstep", .kind = FIRAS_FLAG_SWITCH, .out = &a.sync.on,
       .value = 1},
      {.name = "world-ahead", .kind = FIRAS_FLAG_DOUBLE, .out = &world_ahead,
       .min = 0, .max = 1, .expected = "seconds in [0, 1]"},
      {.name = "ignore-world", .kind = FIRAS_FLAG_SWITCH, .out = &ignore_world,
       .value = 1},
      {0}};
  const firas_proc_spec_t spec = {
      .program = PROG, .usage = usage, .flags = flags,
      .common = FIRAS_PROC_SCENARIO_REQUIRED | FIRAS_PROC_BUS |
                FIRAS_PROC_REALTIME | FIRAS_PROC_KEY};
  firas_proc_t p;
  static firas_scenario_t sc; /* large: keep it off the stack */
  firas_status_t st = firas_proc_start(&spec, argc, argv, &p, &sc);
  if (st != FIRAS_OK || p.exit_now)
    return firas_proc_exit_code(st);
  if (a.sync.on && !a.lockstep) {
    fprintf(stderr, PROG ": --upper-lockstep needs --lockstep\n");
    return 2;
  }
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
  if (st == FIRAS_OK) {
    exec_set_world_options(a.node, !ignore_world, world_ahead);
    exec_set_sync(a.node, a.sync.on);
  }
  a.wait_world = a.lockstep && firas_scenario_evolves(&sc); /* else nothing to wait for */
  if (st != FIRAS_OK)
    fprintf(stderr, PROG ": %s: %s\n", p.scenario, firas_strerror(st));
  else
    st = exec_bus_run(&p, &sc, &a);
  exec_node_destroy(a.node);
  firas_model_destroy(model);
  return st == FIRAS_OK ? 0 : 1; /* past the flags and file: a failure */
}
