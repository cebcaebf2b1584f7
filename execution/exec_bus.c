/* firas-execution's bytes (exec_bus.h). */
#include "exec_bus.h"

#include <stdio.h>
#include <stdlib.h>

#include "firas/guard.h"

#define PROG "firas-execution"


/* The len bytes encoded in a->buf out on channel, with their MAC after
 * them in the same buffer when there is a key. */
static void send(exec_bus_t *a, const char *channel, int len)
{
  if (len > 0)
    len = firas_mac_sign(a->key, channel, a->buf, len, (int)sizeof a->buf);
  if (len > 0)
    lcm_publish(a->lcm, channel, a->buf, (unsigned)len);
}

static void publish(exec_bus_t *a, int mask)
{
  const int room = (int)sizeof a->buf - (a->key->on ? FIRAS_MAC_TRAILER_BYTES : 0);
  if (mask & EXEC_SEND_COMMAND)
    send(a, a->ch->arm_command,
         firas_arm_command_t_encode(a->buf, 0, room, exec_node_command(a->node)));
  if (mask & EXEC_SEND_STATUS)
    send(a, a->ch->exec_status,
         firas_exec_status_t_encode(a->buf, 0, room, exec_node_status(a->node)));
}

static void on_bad(void *node, const char *channel, const char *why)
{
  exec_on_bad_message(node, channel, why);
}

/* A state answered: a finished set-up collected, the command published. */
static void answer(exec_bus_t *a, firas_status_t rc, const exec_arm_state_t *st)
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
  exec_bus_t *a = user;
  exec_arm_state_t st;
  firas_status_t rc =
      firas_arm_state_decode_fixed(rbuf->data, (int)rbuf->data_size, &st);
  if (!(a->wait_world && exec_hold(a->node, rc, &st, firas_wall_ns())))
    answer(a, rc, &st); /* else once WORLD catches up (release_held) */
}

/* Lockstep: the state held for WORLD, when it is to be answered. */
static void release_held(exec_bus_t *a)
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
  exec_on_world(((exec_bus_t *)a)->node,
                firas_world_decode_fixed(rbuf->data, (int)rbuf->data_size, &w), &w);
  release_held(a);
}

static void on_task(const lcm_recv_buf_t *rbuf, const char *channel,
                    void *user)
{
  exec_bus_t *a = user;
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

firas_status_t exec_bus_run(const firas_proc_t *p, const firas_scenario_t *sc,
                            exec_bus_t *a)
{
  firas_status_t st = firas_proc_lcm(p, &a->lcm);
  if (st != FIRAS_OK)
    return st;
  a->key = &p->key;
  const char *chs[3] = {p->ch.arm_state, p->ch.exec_task, p->ch.world};
  const lcm_msg_handler_t hs[3] = {on_state, on_task, on_world};
  for (int k = 0; k < 3; k++) /* as lcm_subscribe without --key */
    (void)firas_mac_subscribe(&a->subs[k], a->lcm, a->key, chs[k], hs[k], a, on_bad, a->node);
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

