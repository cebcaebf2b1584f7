/*
 * firas-decision: the mission, one level above strategic: sends the
 * scenario's plan as one ACTION per op and follows each through its
 * ACTION_STATUS until DONE (next op), LOCKED or FAILED (the mission fails).
 * The logic (when to publish, each op's outcome) is in mission_node.c;
 * this file parses flags and moves bytes. One line per op outcome and one
 * for the mission on stdout.
 * Exit: 0 every op done, 1 the mission failed, 2 usage error.
 */
#include <lcm/lcm.h>
#include <math.h>
#include <stdio.h>

#include "firas/guard.h"
#include "firas/proc.h"
#include "mission_node.h"
#include "world_model.h"

static const char usage[] =
    "usage: firas-decision --scenario FILE [--prefix P] [--lcm-url URL]\n"
    "                      [--wall-timeout S] [--help]\n"
    "  --scenario FILE    scenario JSON: its plan is the mission\n"
    "  --prefix P         channel prefix (default none)\n"
    "  --lcm-url URL      LCM provider (default $LCM_DEFAULT_URL)\n"
    "  --wall-timeout S   give up after S s of wall time (default 300)\n"
    "  --version          the firas version\n"
    "exit status: 0 every op done, 1 the mission failed, 2 usage error\n";

typedef struct {
  mission_node_t *node;
  firas_drop_log_t drops; /* messages that could not be decoded */
  /* the world representation: OBJECTS in, WORLD out */
  lcm_t *lcm;
  const char *world_channel;
  world_model_t world;
  unsigned char world_buf[FIRAS_POSES_MSG_MAX_BYTES];
} app_t;

static void publish_world(app_t *a)
{
  int len = firas_world_encode_fixed(world_model_world(&a->world), a->world_buf,
                                     (int)sizeof a->world_buf);
  if (len > 0)
    lcm_publish(a->lcm, a->world_channel, a->world_buf, len);
  world_model_published(&a->world, firas_wall_ns());
}

/* OBJECTS, decoded without allocating: a new observation goes out as WORLD. */
static void on_objects(const lcm_recv_buf_t *rbuf, const char *channel, void *user)
{
  app_t *a = user;
  static firas_poses_msg_t m;
  char why[256] = "undecodable";
  world_result_t r = WORLD_REFUSED;
  if (firas_objects_decode_fixed(rbuf->data, (int)rbuf->data_size, &m) == FIRAS_OK)
    r = world_model_on_objects(&a->world, &m, why, sizeof why);
  if (r == WORLD_REFUSED)
    firas_drop(&a->drops, "%s: %s", channel, why);
  else if (r == WORLD_NEW)
    publish_world(a);
}

/* Through the guarded decoder (firas/guard.h): a refused status is counted
 * and logged, never handed to the node. */
static void on_status(const lcm_recv_buf_t *rbuf, const char *channel,
                      void *user)
{
  app_t *a = user;
  firas_action_status_t m;
  char why[256];
  if (firas_action_status_decode_guarded(rbuf->data, (int)rbuf->data_size, &m,
                                         why, sizeof why) != FIRAS_OK) {
    firas_drop(&a->drops, "%s: %s", channel, why);
    return;
  }
  mission_node_on_status(a->node, &m);
  firas_action_status_t_decode_cleanup(&m);
}

/* The mission on the bus until it is over. */
static void run(const firas_proc_t *p, lcm_t *lcm, mission_node_t *node, app_t *app)
{
  for (;;) {
    if (world_model_due(&app->world, firas_wall_ns()))
      publish_world(app);
    int a = mission_node_poll(node, firas_wall_ns(), firas_proc_stopping());
    if (a & MISSION_DONE)
      return;
    if (a & MISSION_PUBLISH)
      firas_action_t_publish(lcm, p->ch.action, mission_node_action(node));
    firas_status_t st = firas_proc_handle(p, lcm, 10, NULL);
    mission_node_waited(node, st != FIRAS_OK);
  }
}

int main(int argc, char **argv)
{
  double wall_timeout = 300;
  const firas_flag_t flags[] = {
      {.name = "wall-timeout", .kind = FIRAS_FLAG_DOUBLE, .out = &wall_timeout,
       .min = 0, .max = HUGE_VAL, .min_exclusive = 1,
       .expected = "seconds > 0"},
      {0}};
  const firas_proc_spec_t spec = {
      .program = "firas-decision", .usage = usage, .flags = flags,
      .common = FIRAS_PROC_SCENARIO_REQUIRED | FIRAS_PROC_BUS};
  firas_proc_t p;
  static firas_scenario_t sc; /* large: keep it off the stack */
  firas_status_t st = firas_proc_start(&spec, argc, argv, &p, &sc);
  if (st != FIRAS_OK || p.exit_now)
    return firas_proc_exit_code(st);
  lcm_t *lcm = NULL;
  if ((st = firas_proc_lcm(&p, &lcm)) != FIRAS_OK)
    return firas_proc_exit_code(st);
  /* The mission's wall clock starts now, as the bus opens. */
  mission_node_t *node = NULL;
  st = mission_node_create(&sc, wall_timeout, firas_wall_ns(), stdout, stderr,
                           &node);
  if (st != FIRAS_OK) {
    fprintf(stderr, "firas-decision: the plan does not fit ACTION messages\n");
    lcm_destroy(lcm);
    return firas_proc_exit_code(st);
  }
  static app_t a;
  a = (app_t){.node = node, .drops = {.program = "firas-decision", .log = stderr},
              .lcm = lcm, .world_channel = p.ch.world};
  world_model_init(&a.world, sc.num_objects);
  lcm_subscription_t *sub =
      lcm_subscribe(lcm, p.ch.action_status, on_status, &a);
  lcm_subscription_t *obj_sub = lcm_subscribe(lcm, p.ch.objects, on_objects, &a);
  firas_proc_signals(0);
  run(&p, lcm, node, &a);
  lcm_unsubscribe(lcm, obj_sub);
  int failed = mission_node_failed(node);
  lcm_unsubscribe(lcm, sub);
  lcm_destroy(lcm);
  mission_node_destroy(node);
  return failed ? 1 : 0;
}
