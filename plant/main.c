/* firas-plant: the ODE arm on the LCM bus. The logic is in node.c, the
 * bytes between LCM and the node in plant_bus.c; this file parses flags. */
#include <math.h>

#include "firas/proc.h"
#include "plant_bus.h"

#define PROG PLANT_NODE_PROG

static const char usage[] =
    "usage: " PROG " --scenario FILE [options]\n"
    "Simulates the scenario's arm (ODE) among its objects on the LCM bus: "
    "publishes ARM_STATE every step (with link-object contacts\n"
    "and distances), SCENARIO (the file's text) at start, every second and "
    "on a SCENARIO_REQUEST,\napplies ARM_COMMAND torques.\n"
    "  --scenario FILE    scenario JSON (required)\n"
    FIRAS_PROC_PACKAGE_PATH_USAGE
    "  --lockstep         step only when the command answering the last state "
    "arrives (deterministic)\n"
    "                     default: real time, one step per dt of wall time, "
    "zero-order hold\n"
    "  --prefix P         channel prefix (P + ARM_STATE, P + ARM_COMMAND, P + "
    "SCENARIO)\n"
    "  --lcm-url URL      LCM provider URL (default: $LCM_DEFAULT_URL or LCM's "
    "default)\n"
    "  --watchdog-ms MS   real time: brake after MS ms of wall time without a valid "
    "command (default: scenario sim.watchdog)\n"
    "  --silence-limit S  lockstep (which never brakes: sim time waits, the "
    "state is offered again\n"
    "                     every 20 ms): end the run (exit 1) after S s of wall "
    "time without its command (default 5)\n"
    "  --duration S       exit 0 after S seconds of sim time (default: until "
    "SIGINT/SIGTERM)\n"
    "  --end-after S      exit 0 S seconds of sim time after the mission's end "
    "(MISSION_STATUS)\n"
    FIRAS_PROC_REALTIME_USAGE
    "                     (with --lockstep: --cpu only, which keeps the loop\n"
    "                     on one CPU when execution has the same --cpu: no\n"
    "                     idle CPU to wake per message, docs/performance.md)\n"
    FIRAS_PROC_KEY_USAGE
    "  --help             this text\n"
    "  --version          the firas version\n"
    "Exit status: 0 done, 2 bad flag or scenario, 3 simulation became "
    "unstable, 1 other runtime error.\n";

int main(int argc, char **argv)
{
  plant_node_options_t opt = {.watchdog_s = -1, .silence_s = -1, .duration_s = -1,
                              .end_after_s = -1};
  double watchdog_ms = -1;
  const firas_flag_t flags[] = {
      {.name = "lockstep", .kind = FIRAS_FLAG_SWITCH, .out = &opt.lockstep,
       .value = 1},
#define POSITIVE(flag, where)                                                  \
  {.name = flag, .kind = FIRAS_FLAG_DOUBLE, .out = where, .min = 0,            \
   .max = HUGE_VAL, .min_exclusive = 1, .expected = "a positive number"}
      POSITIVE("watchdog-ms", &watchdog_ms),
      POSITIVE("silence-limit", &opt.silence_s),
      POSITIVE("duration", &opt.duration_s),
      POSITIVE("end-after", &opt.end_after_s),
#undef POSITIVE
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
  if (watchdog_ms > 0)
    opt.watchdog_s = watchdog_ms * 1e-3;
  opt.scenario_path = p.scenario;
  firas_proc_t rt = p; /* lockstep has no deadline: the CPU, no priority */
  if (opt.lockstep)
    rt.rt_priority = 0;
  /* before the node copies stderr (its lines off the tick); refused: one
     warning line, go on */
  (void)firas_proc_realtime(&rt);
  static plant_bus_t e;
  const plant_io_t io = plant_bus_io(&e, &p);
  if ((st = plant_node_create(&sc, &opt, &p.ch, &io, stderr, &e.node)))
    return firas_proc_exit_code(st);
  st = plant_bus_run(&e, opt.end_after_s > 0); /* MISSION_STATUS: --end-after */
  plant_node_destroy(e.node);
  return firas_proc_exit_code(st);
}
