/* firas-strategic's bytes (strategic_bus.h). */
#include "strategic_bus.h"

#include <stdio.h>

#define PROG "firas-strategic"


/* Every message through its guarded decoder (firas/guard.h): a refused one
 * is counted and logged, never handed to the node. */
static void on_action(const lcm_recv_buf_t *rbuf, const char *channel,
                      void *user)
{
  strategic_app_t *a = user;
  firas_action_t m;
  char why[256];
  if (firas_action_decode_guarded(rbuf->data, (int)rbuf->data_size, &m, why,
                                  sizeof why) != FIRAS_OK) {
    firas_drop(&a->drops, "%s: %s", channel, why);
    return;
  }
  /* lockstep: it arrives before the next sync status, which waits for it;
   * a foreign one (another decision, a replayed log) answers nothing */
  if (strategic_on_action(a->node, &m))
    strat_lockstep_on_action(&a->ls, &m);
  firas_action_t_decode_cleanup(&m);
}

static void on_state(const lcm_recv_buf_t *rbuf, const char *channel, void *user)
{
  strategic_app_t *a = user;
  firas_arm_state_fixed_t st;
  firas_status_t rc =
      firas_arm_state_decode_fixed(rbuf->data, (int)rbuf->data_size, &st);
  if (a->ls.on)
    return; /* lockstep: the sync status carries the state */
  if (rc == FIRAS_OK)
    strategic_on_state(a->node, &st);
  else
    firas_drop(&a->drops, "%s: not an arm_state_t of at most %d joints (%s)",
               channel, FIRAS_MAX_JOINTS, firas_strerror(rc));
}

static void on_status(const lcm_recv_buf_t *rbuf, const char *channel,
                      void *user)
{
  strategic_app_t *a = user;
  firas_exec_status_t m;
  char why[256];
  if (firas_exec_status_decode_guarded(rbuf->data, (int)rbuf->data_size, &m,
                                       why, sizeof why) != FIRAS_OK) {
    firas_drop(&a->drops, "%s: %s", channel, why);
    return;
  }
  if (a->ls.on)
    strat_lockstep_on_status(&a->ls, rbuf->data, (int)rbuf->data_size, &m);
  else
    strategic_on_exec_status(a->node, &m);
  firas_exec_status_t_decode_cleanup(&m);
}

/* WORLD: taken at once, or in lockstep with an evolving world kept for the
 * step of its tick (lockstep.h). */
static void on_world(const lcm_recv_buf_t *rbuf, const char *channel, void *user)
{
  static firas_poses_msg_t w; /* fixed storage: nothing allocates */
  strategic_app_t *a = user;
  const firas_status_t rc = firas_world_decode_fixed(rbuf->data, (int)rbuf->data_size, &w);
  if (!(a->ls.wait_world ? strat_lockstep_on_world(&a->ls, rc, &w)
                         : strategic_on_world(a->node, rc, &w)))
    firas_drop(&a->drops, "%s: not a WORLD of the scenario's objects", channel);
}

firas_status_t strategic_bus_run(const firas_proc_t *p, strategic_app_t *a)
{
  const char *chs[4] = {p->ch.action, p->ch.arm_state, p->ch.exec_status, p->ch.world};
  const lcm_msg_handler_t hs[4] = {on_action, on_state, on_status, on_world};
  for (int k = 0; k < 4; k++) /* as lcm_subscribe without --key */
    (void)firas_mac_subscribe(&a->subs[k], a->lcm, &p->key, chs[k], hs[k], a,
                              firas_mac_bad_to_drops, &a->drops);
  firas_proc_signals(0);
  for (;;) {
    int stopping = firas_proc_stopping();
    int send = a->ls.on && !stopping ? (strat_lockstep_poll(&a->ls), 0)
                                     : strategic_poll(a->node, firas_wall_ns(), stopping);
    int rc = 0; /* a lost message is sent again */
    if (send & STRATEGIC_SEND_TASK)
      FIRAS_MAC_PUBLISH(firas_exec_task_t, a->lcm, &p->key, p->ch.exec_task,
                        strategic_task(a->node), &a->out, rc);
    if (send & STRATEGIC_SEND_STATUS)
      FIRAS_MAC_PUBLISH(firas_action_status_t, a->lcm, &p->key, p->ch.action_status,
                        strategic_status(a->node), &a->out, rc);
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

