/*
 * firas-strategic: the strategic level (paper II.3, III). Turns each ACTION
 * of the decision level into EXEC_TASKs for the execution level and
 * reports ACTION_STATUS; the logic (route, stages, active set, locks and
 * unlocking) is node.c / action.c, the bytes strategic_bus.c; this file
 * parses flags.
 * Runs until a signal. Exit: 0 stopped, 1 the bus failed, 2 usage error.
 */
#include <stdio.h>

#include "firas/motion.h"
#include "firas/proc.h"
#include "strategic_bus.h"

#define PROG "firas-strategic"

static const char usage[] =
    "usage: firas-strategic --scenario FILE [--prefix P] [--lcm-url URL]\n"
    "                       [--no-unlock] [--full-field] [--lockstep] [--help]\n"
    "  --scenario FILE  scenario JSON: the arm, its gains, the objects\n"
    FIRAS_PROC_PACKAGE_PATH_USAGE
    "  --prefix P       channel prefix (default none)\n"
    "  --lcm-url URL    LCM provider (default $LCM_DEFAULT_URL)\n"
    "  --no-unlock      no unlocking: a lock goes up as LOCKED at once\n"
    "                   (the execution level alone, for comparison)\n"
    "  --full-field     every object and PSP of the scenario in every task\n"
    "                   (no active set, no staging), for comparison\n"
    "  --lockstep       steps on execution's sync statuses only, on sim time,\n"
    "                   each once decision answered the last (docs/lockstep.md)\n"
    FIRAS_PROC_KEY_USAGE
    "  --version        the firas version\n"
    "Listens to ACTION, ARM_STATE, EXEC_STATUS, WORLD; sends EXEC_TASK and\n"
    "ACTION_STATUS. What it decides goes to stderr, one line each.\n"
    "exit status: 0 stopped by a signal, 1 the bus failed, 2 usage error\n";

int main(int argc, char **argv)
{
  strategic_options_t opt = strategic_options_default();
  int no_unlock = 0, lockstep = 0;
  const firas_flag_t flags[] = {
      {.name = "no-unlock", .kind = FIRAS_FLAG_SWITCH, .out = &no_unlock, .value = 1},
      {.name = "full-field", .kind = FIRAS_FLAG_SWITCH, .out = &opt.full_field, .value = 1},
      {.name = "lockstep", .kind = FIRAS_FLAG_SWITCH, .out = &lockstep, .value = 1},
      {0}};
  const firas_proc_spec_t spec = {
      .program = PROG, .usage = usage, .flags = flags,
      .common = FIRAS_PROC_SCENARIO_REQUIRED | FIRAS_PROC_BUS | FIRAS_PROC_KEY};
  firas_proc_t p;
  static firas_scenario_t sc; /* large: keep it off the stack */
  firas_status_t st = firas_proc_start(&spec, argc, argv, &p, &sc);
  if (st != FIRAS_OK || p.exit_now)
    return firas_proc_exit_code(st);
  opt.unlock = !no_unlock;
  static strategic_app_t a; /* large (the lockstep buffer) */
  a = (strategic_app_t){.ch = &p.ch, .drops = {.program = PROG, .log = stderr}};
  if ((st = strategic_node_create(&sc, &opt, stderr, &a.node)) != FIRAS_OK) {
    fprintf(stderr, PROG ": %s: %s\n", p.scenario, firas_strerror(st));
    return 1;
  }
  if ((st = firas_proc_lcm(&p, &a.lcm)) == FIRAS_OK) {
    strat_lockstep_init(&a.ls, lockstep, a.node, a.lcm, &p.ch, &p.key, &a.out);
    a.ls.wait_world = lockstep && firas_scenario_evolves(&sc); /* docs/lockstep.md */
    fprintf(stderr, PROG ": %s, %d objects, channels %s*%s%s\n", sc.name,
            sc.num_objects, p.prefix, opt.unlock ? "" : ", no unlocking",
            opt.full_field ? ", full field" : "");
    st = strategic_bus_run(&p, &a);
    lcm_destroy(a.lcm);
  }
  firas_mac_buf_free(&a.out);
  strategic_node_destroy(a.node);
  return st == FIRAS_OK ? 0 : firas_proc_exit_code(st);
}
