/* firas-plant: the ODE arm on the LCM bus. The logic is in node.c; this
 * file parses flags and moves bytes between LCM and the node. */
#include <errno.h>
#include <math.h>
#include <poll.h>
#include <stdio.h>
#include <string.h>

#include "firas/proc.h"
#include "node.h"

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
    "                     (real time only: not with --lockstep)\n"
    FIRAS_PROC_KEY_USAGE
    "  --help             this text\n"
    "  --version          the firas version\n"
    "Exit status: 0 done, 2 bad flag or scenario, 3 simulation became "
    "unstable, 1 other runtime error.\n";

typedef struct {
  const firas_proc_t *proc;
  lcm_t *lcm;
  plant_node_t *node;
  firas_mac_buf_t signed_buf; /* with --key: a message and its MAC */
} edge_t;

/* plant_io_t on LCM: wait on the socket, handle what arrived. */
static int edge_wait(void *ctx, int64_t timeout_ns)
{
  edge_t *e = ctx;
  struct pollfd pfd = {.fd = lcm_get_fileno(e->lcm), .events = POLLIN};
  struct timespec ts = {timeout_ns / 1000000000LL, timeout_ns % 1000000000LL};
  int rc = ppoll(&pfd, 1, &ts, NULL);
  if (rc < 0 && errno == EINTR)
    return 1;
  if (rc < 0) {
    fprintf(stderr, PROG ": waiting for LCM traffic failed: %s\n",
            strerror(errno));
    return -1;
  }
  if (rc == 0)
    return 0;
  if (lcm_handle(e->lcm) != 0) {
    fprintf(stderr, PROG ": lcm_handle failed\n");
    return -1;
  }
  return 1;
}

static int edge_publish(void *ctx, const char *channel, const void *buf,
                        int len)
{
  edge_t *e = ctx;
  return firas_mac_publish(e->lcm, &e->proc->key, channel, buf, len, &e->signed_buf) == 0
             ? 0 : -1;
}

/* Every subscription: its bytes to one of the node's intakes. */
typedef struct {
  edge_t *e;
  void (*intake)(plant_node_t *node, const void *buf, int len);
} route_t;

static void on_message(const lcm_recv_buf_t *rbuf, const char *channel,
                       void *user)
{
  (void)channel;
  const route_t *r = user;
  r->intake(r->e->node, rbuf->data, (int)rbuf->data_size);
}

static void on_bad(void *node, const char *channel, const char *why)
{
  plant_node_on_bad_message(node, channel, why);
}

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
  if (!opt.lockstep) /* before the node copies stderr: its lines off the tick */
    (void)firas_proc_realtime(&p); /* refused: one warning line, go on */
  static edge_t e;
  e.proc = &p;
  const plant_io_t io = {.ctx = &e, .wait = edge_wait,
                         .publish = edge_publish,
                         .stopping = firas_proc_stopping};
  if ((st = plant_node_create(&sc, &opt, &p.ch, &io, stderr, &e.node)))
    return firas_proc_exit_code(st);
  if ((st = firas_proc_lcm(&p, &e.lcm)) != FIRAS_OK) {
    plant_node_destroy(e.node);
    return firas_proc_exit_code(st);
  }
  /* MISSION_STATUS only when it ends the run (--end-after) */
  static route_t routes[3] = {{&e, plant_node_on_command},
                              {&e, plant_node_on_scenario_request},
                              {&e, plant_node_on_mission}};
  const char *channels[3] = {p.ch.arm_command, p.ch.scenario_request,
                             opt.end_after_s > 0 ? p.ch.mission_status : NULL};
  static firas_mac_sub_t subs[3]; /* through the MAC check with --key */
  for (int k = 0; k < 3; k++)
    if (channels[k])
      (void)firas_mac_subscribe(&subs[k], e.lcm, &p.key, channels[k], on_message, &routes[k],
                                on_bad, e.node); /* as lcm_subscribe */
  firas_proc_signals(0);
  st = plant_node_run(e.node);
  for (int k = 0; k < 3; k++)
    if (subs[k].sub)
      lcm_unsubscribe(e.lcm, subs[k].sub);
  lcm_destroy(e.lcm);
  firas_mac_buf_free(&e.signed_buf);
  plant_node_destroy(e.node);
  return firas_proc_exit_code(st);
}
