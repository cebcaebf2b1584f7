/*
 * firas-strategic: the strategic level (paper II.3, III). Turns each ACTION
 * of the decision level into EXEC_TASKs for the execution level and
 * reports ACTION_STATUS; the logic (route, stages, active set, locks and
 * unlocking) is node.c / action.c; this file parses flags and moves bytes.
 * Runs until a signal. Exit: 0 stopped, 1 the bus failed, 2 usage error.
 */
#include <lcm/lcm.h>
#include <stdio.h>

#include "firas/guard.h"
#include "firas/proc.h"
#include "node.h"

#define PROG "firas-strategic"

static const char usage[] =
    "usage: firas-strategic --scenario FILE [--prefix P] [--lcm-url URL]\n"
    "                       [--no-unlock] [--full-field] [--help]\n"
    "  --scenario FILE  scenario JSON: the arm, its gains, the objects\n"
    FIRAS_PROC_PACKAGE_PATH_USAGE
    "  --prefix P       channel prefix (default none)\n"
    "  --lcm-url URL    LCM provider (default $LCM_DEFAULT_URL)\n"
    "  --no-unlock      no unlocking: a lock goes up as LOCKED at once\n"
    "                   (the execution level alone, for comparison)\n"
    "  --full-field     every object and PSP of the scenario in every task\n"
    "                   (no active set, no staging), for comparison\n"
    FIRAS_PROC_KEY_USAGE
    "  --version        the firas version\n"
    "Listens to ACTION, ARM_STATE, EXEC_STATUS, WORLD; sends EXEC_TASK and\n"
    "ACTION_STATUS. What it decides goes to stderr, one line each.\n"
    "exit status: 0 stopped by a signal, 1 the bus failed, 2 usage error\n";

typedef struct {
  strategic_node_t *node;
  const firas_channels_t *ch;
  lcm_t *lcm;
  firas_drop_log_t drops; /* messages that could not be decoded */
  const firas_mac_key_t *key; /* --key (key->on 0: none) */
  firas_mac_sub_t subs[4];    /* through the MAC check (firas/mac.h) */
} app_t;

/* Every message through its guarded decoder (firas/guard.h): a refused one
 * is counted and logged, never handed to the node. */
static void on_action(const lcm_recv_buf_t *rbuf, const char *channel,
                      void *user)
{
  app_t *a = user;
  firas_action_t m;
  char why[256];
  if (firas_action_decode_guarded(rbuf->data, (int)rbuf->data_size, &m, why,
                                  sizeof why) != FIRAS_OK) {
    firas_drop(&a->drops, "%s: %s", channel, why);
    return;
  }
  strategic_on_action(a->node, &m);
  firas_action_t_decode_cleanup(&m);
}

static void on_state(const lcm_recv_buf_t *rbuf, const char *channel, void *user)
{
  app_t *a = user;
  firas_arm_state_fixed_t st;
  firas_status_t rc =
      firas_arm_state_decode_fixed(rbuf->data, (int)rbuf->data_size, &st);
  if (rc == FIRAS_OK)
    strategic_on_state(a->node, &st);
  else
    firas_drop(&a->drops, "%s: not an arm_state_t of at most %d joints (%s)",
               channel, FIRAS_MAX_JOINTS, firas_strerror(rc));
}

static void on_status(const lcm_recv_buf_t *rbuf, const char *channel,
                      void *user)
{
  app_t *a = user;
  firas_exec_status_t m;
  char why[256];
  if (firas_exec_status_decode_guarded(rbuf->data, (int)rbuf->data_size, &m,
                                       why, sizeof why) != FIRAS_OK) {
    firas_drop(&a->drops, "%s: %s", channel, why);
    return;
  }
  strategic_on_exec_status(a->node, &m);
  firas_exec_status_t_decode_cleanup(&m);
}

static void on_world(const lcm_recv_buf_t *rbuf, const char *channel, void *a)
{
  static firas_poses_msg_t w; /* fixed storage: nothing allocates */
  if (!strategic_on_world(((app_t *)a)->node,
                          firas_world_decode_fixed(rbuf->data, (int)rbuf->data_size, &w), &w))
    firas_drop(&((app_t *)a)->drops, "%s: not a WORLD of the scenario's objects", channel);
}

static firas_status_t run(const firas_proc_t *p, app_t *a)
{
  const char *chs[4] = {p->ch.action, p->ch.arm_state, p->ch.exec_status, p->ch.world};
  const lcm_msg_handler_t hs[4] = {on_action, on_state, on_status, on_world};
  a->key = &p->key;
  for (int k = 0; k < 4; k++) /* as lcm_subscribe without --key */
    (void)firas_mac_subscribe(&a->subs[k], a->lcm, a->key, chs[k], hs[k], a,
                              firas_mac_bad_to_drops, &a->drops);
  firas_proc_signals(0);
  for (;;) {
    int stopping = firas_proc_stopping();
    int send = strategic_poll(a->node, firas_wall_ns(), stopping);
    int rc = 0; /* a lost message is sent again */
    if (send & STRATEGIC_SEND_TASK)
      FIRAS_MAC_PUBLISH(firas_exec_task_t, a->lcm, a->key, p->ch.exec_task,
                        strategic_task(a->node), rc);
    if (send & STRATEGIC_SEND_STATUS)
      FIRAS_MAC_PUBLISH(firas_action_status_t, a->lcm, a->key, p->ch.action_status,
                        strategic_status(a->node), rc);
    (void)rc;
    if (stopping)
      return FIRAS_OK;
    /* everything waiting, then one poll (only the latest arm state matters) */
    int handled = 0, timeout_ms = 10, n = 0;
    do {
      firas_status_t st = firas_proc_handle(p, a->lcm, timeout_ms, &handled);
      if (st != FIRAS_OK)
        return st;
      timeout_ms = 0;
    } while (handled && ++n < 1000);
  }
}

int main(int argc, char **argv)
{
  strategic_options_t opt = strategic_options_default();
  int no_unlock = 0;
  const firas_flag_t flags[] = {
      {.name = "no-unlock", .kind = FIRAS_FLAG_SWITCH, .out = &no_unlock, .value = 1},
      {.name = "full-field", .kind = FIRAS_FLAG_SWITCH, .out = &opt.full_field, .value = 1},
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
  app_t a = {.ch = &p.ch, .drops = {.program = PROG, .log = stderr}};
  if ((st = strategic_node_create(&sc, &opt, stderr, &a.node)) != FIRAS_OK) {
    fprintf(stderr, PROG ": %s: %s\n", p.scenario, firas_strerror(st));
    return 1;
  }
  if ((st = firas_proc_lcm(&p, &a.lcm)) == FIRAS_OK) {
    fprintf(stderr, PROG ": %s, %d objects, channels %s*%s%s\n", sc.name,
            sc.num_objects, p.prefix, opt.unlock ? "" : ", no unlocking",
            opt.full_field ? ", full field" : "");
    st = run(&p, &a);
    lcm_destroy(a.lcm);
  }
  strategic_node_destroy(a.node);
  return st == FIRAS_OK ? 0 : firas_proc_exit_code(st);
}
