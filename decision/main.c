/*
 * firas-decision: the mission, one level above strategic (docs/decision.md):
 * the scenario's plan as one ACTION at a time, retries, the failure
 * policy, global replanning of the locks strategic hands up (among the
 * objects as the world has them), MISSION_STATUS, the journal it resumes
 * from, and the world representation (OBJECTS in, WORLD out). The logic is
 * in mission_node.c, replan.c and world_model.c; this file parses flags
 * and moves bytes. One line per action's
 * end and one for the mission on stdout.
 * Exit: 0 every op done, 1 the mission failed, 2 usage error.
 */
#include <lcm/lcm.h>
#include <math.h>
#include <stdio.h>
#include <sys/resource.h>

#include "firas/guard.h"
#include "firas/proc.h"
#include "mission_bus.h"
#include "mission_node.h"
#include "replan.h"
#include "world_bus.h"

static const char usage[] =
    "usage: firas-decision --scenario FILE [--prefix P] [--lcm-url URL]\n"
    "                      [--wall-timeout S] [--journal FILE] [--no-replan]\n"
    "                      [--lockstep] [--help]\n"
    "  --scenario FILE    scenario JSON: its plan is the mission\n"
    FIRAS_PROC_PACKAGE_PATH_USAGE
    "  --prefix P         channel prefix (default none)\n"
    "  --lcm-url URL      LCM provider (default $LCM_DEFAULT_URL)\n"
    "  --wall-timeout S   give up after S s of wall time (default 300)\n"
    "  --journal FILE     write the mission's state there after every change;\n"
    "                     resume from it if it exists (a restart)\n"
    "  --no-replan        a lock strategic hands up fails its op (no global\n"
    "                     replanning: the levels below alone, for comparison)\n"
    "  --lockstep         with strategic's --lockstep (./firas run passes it):\n"
    "                     answers each of its sync statuses, after taking it,\n"
    "                     with the ACTION stamped with its tick, and only then\n"
    "                     (docs/lockstep.md)\n"
    FIRAS_PROC_KEY_USAGE
    "  --version          the firas version\n"
    "exit status: 0 every op done, 1 the mission failed, 2 usage error\n";

/* Lockstep: the planner's budget in RRTConnect iterations, not wall time
 * (a loaded machine must not cut a search short): mission.plan_time_s
 * times this nominal rate (of the order this machine's searches run at). */
#define PLAN_ITERATIONS_PER_S 5000.0

/* The replan hook: the planner among the objects as the world has them at
 * the call (a snapshot: the plan does not foresee motions). */
static firas_status_t replan(void *user, const double *q, const double goal[3],
                             replan_result_t *out)
{
  const mission_app_t *a = user;
  static firas_object_spec_t now[FIRAS_MAX_OBJECTS];
  int n = world_model_objects(&a->world.model, a->sc->objects, a->sc->num_objects, now, NULL);
  if (n < 0)
    return FIRAS_ERR_INVALID_ARG;
  replan_options_t o = replan_options_default();
  o.time_limit_s = a->sc->mission.plan_time_s;
  o.margin_m = a->sc->mission.plan_margin_m;
  o.min_margin_m = fmin(o.min_margin_m, o.margin_m);
  o.seed = a->sc->mission.plan_seed;
  if (a->ls.on)
    o.max_iterations = (unsigned)fmin(ceil(o.time_limit_s * PLAN_ITERATIONS_PER_S), 1e9);
  return replan_plan((replan_t *)a->replan, now, n, q, goal, &o, out);
}

int main(int argc, char **argv)
{
  mission_options_t o = mission_options_default();
  int no_replan = 0, lockstep = 0;
  const firas_flag_t flags[] = {
      {.name = "wall-timeout", .kind = FIRAS_FLAG_DOUBLE, .out = &o.wall_timeout_s,
       .min = 0, .max = HUGE_VAL, .min_exclusive = 1, .expected = "seconds > 0"},
      {.name = "journal", .kind = FIRAS_FLAG_STRING, .out = &o.journal},
      {.name = "no-replan", .kind = FIRAS_FLAG_SWITCH, .out = &no_replan, .value = 1},
      {.name = "lockstep", .kind = FIRAS_FLAG_SWITCH, .out = &lockstep, .value = 1},
      {0}};
  const firas_proc_spec_t spec = {
      .program = "firas-decision", .usage = usage, .flags = flags,
      .common = FIRAS_PROC_SCENARIO_REQUIRED | FIRAS_PROC_BUS | FIRAS_PROC_KEY};
  firas_proc_t p;
  static firas_scenario_t sc; /* large: keep it off the stack */
  firas_status_t st = firas_proc_start(&spec, argc, argv, &p, &sc);
  if (st != FIRAS_OK || p.exit_now)
    return firas_proc_exit_code(st);
  static mission_app_t a; /* large (the WORLD buffer) */
  a = (mission_app_t){.sc = &sc, .drops = {.program = "firas-decision", .log = stderr},
                      .ls = {.on = lockstep, .done = -1, .due = -1}};
  replan_t *rp = NULL;
  if ((st = replan_create(&sc, &rp)) != FIRAS_OK) {
    fprintf(stderr, "firas-decision: the global planner: %s\n", firas_strerror(st));
    return firas_proc_exit_code(st);
  }
  lcm_t *lcm = NULL;
  if ((st = firas_proc_lcm(&p, &lcm)) != FIRAS_OK) {
    replan_destroy(rp);
    return firas_proc_exit_code(st);
  }
  /* The mission's wall clock starts now, as the bus opens. */
  o.start_ns = firas_wall_ns();
  a.replan = rp;
  o.replan = no_replan ? NULL : replan, o.replan_user = &a;
  st = mission_node_create(&sc, &o, &a.node);
  if (st != FIRAS_OK) {
    fprintf(stderr, "firas-decision: the plan does not fit ACTION messages, or the "
            "journal is not this plan's\n");
    lcm_destroy(lcm);
    replan_destroy(rp);
    return firas_proc_exit_code(st);
  }
  static firas_mac_sub_t sub; /* as lcm_subscribe without --key */
  (void)firas_mac_subscribe(&sub, lcm, &p.key, p.ch.action_status, mission_bus_on_status, &a,
                            firas_mac_bad_to_drops, &a.drops);
  (void)world_bus_start(&a.world, lcm, &p.key, &p.ch, sc.num_objects, &a.drops);
  /* A replan takes a core for seconds: the control loop comes first (best effort). */
  (void)setpriority(PRIO_PROCESS, 0, 19);
  firas_proc_signals(0);
  mission_bus_run(&p, lcm, &a);
  int failed = mission_node_failed(a.node);
  world_bus_stop(&a.world);
  lcm_unsubscribe(lcm, sub.sub);
  lcm_destroy(lcm);
  firas_mac_buf_free(&a.out);
  mission_node_destroy(a.node);
  replan_destroy(rp);
  return failed ? 1 : 0;
}
