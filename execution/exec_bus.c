/* firas-execution's bytes (exec_bus.h). */
#include "exec_bus.h"

#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "firas/guard.h"

#define PROG "firas-execution"
#define SYNC_RESEND_NS 5000000LL /* a round trip takes well under 1 ms */
#define SYNC_SAY_NS 1000000000LL  /* a line per second while strategic is late */


/* The len bytes encoded in a->buf out on channel, with their MAC after
 * them in the same buffer when there is a key; the bytes sent (<= 0: none). */
static int send(exec_bus_t *a, const char *channel, int len)
{
  if (len > 0)
    len = firas_mac_sign(a->key, channel, a->buf, len, (int)sizeof a->buf);
  if (len > 0)
    lcm_publish(a->lcm, channel, a->buf, (unsigned)len);
  return len;
}

static void publish(exec_bus_t *a, int mask)
{
  const int room = (int)sizeof a->buf - (a->key->on ? FIRAS_MAC_TRAILER_BYTES : 0);
  if (mask & EXEC_SEND_COMMAND)
    (void)send(a, a->ch->arm_command,
               firas_arm_command_t_encode(a->buf, 0, room, exec_node_command(a->node)));
  if (mask & EXEC_SEND_STATUS) {
    const firas_exec_status_t *s = exec_node_status(a->node);
    int len = send(a, a->ch->exec_status, firas_exec_status_t_encode(a->buf, 0, room, s));
    if (len > 0 && a->sync.on && s->sync) { /* its answer is waited for */
      exec_sync_t *y = &a->sync; /* the bytes as sent (signed): sent again as they are */
      memcpy(y->buf, a->buf, (size_t)len);
      y->len = len, y->sent = s->tick, y->sent_ns = y->said_ns = firas_wall_ns();
    }
  }
}

static void on_bad(void *node, const char *channel, const char *why)
{
  exec_on_bad_message(node, channel, why);
}

/* ---- --upper-lockstep: every task at the tick strategic stamps ---------- */

static void sync_forget(exec_sync_t *y)
{
  for (int i = 0; i < y->nq; i++)
    firas_exec_task_t_destroy(y->q[i].t);
  y->nq = 0, y->sent = y->reply = -1, y->held = 0;
}

/* 1: the state of `tick` may be answered: the answer to the last sync
 * status sent is held, or that status is less than a period old. */
static int sync_ready(const exec_bus_t *a, int64_t tick)
{
  const exec_sync_t *y = &a->sync;
  return !y->on || y->sent < 0 || tick < y->sent + exec_sync_every(a->node) ||
         y->reply >= y->sent;
}

/* A queued task admitted now, at its tick: set up by the worker (waited for). */
static void sync_admit(exec_bus_t *a, firas_exec_task_t *t)
{
  if (exec_task_admit(a->node, t) == EXEC_TASK_PREPARE)
    task_worker_submit(a->worker, t); /* the worker owns t now */
  else
    firas_exec_task_t_destroy(t);
}

/* Before the state of `tick`: the tasks due by then, in order. */
static void sync_due(exec_bus_t *a, int64_t tick)
{
  exec_sync_t *y = &a->sync;
  int k = 0;
  for (int i = 0; i < y->nq; i++) {
    if (y->q[i].at <= tick)
      sync_admit(a, y->q[i].t);
    else
      y->q[k++] = y->q[i];
  }
  y->nq = k;
}

/* A stamped task (answers_tick >= 0): its answer counted, the task kept for
 * answers_tick + period, or for the next state while none ran yet (task_id
 * 0: strategic had no task for it). */
static void sync_on_task(exec_bus_t *a, firas_exec_task_t *t)
{
  exec_sync_t *y = &a->sync;
  if (t->answers_tick > y->reply && t->answers_tick <= y->sent)
    y->reply = t->answers_tick;
  int dup = t->task_id <= 0;
  for (int i = 0; i < y->nq && !dup; i++)
    dup = y->q[i].t->task_id >= t->task_id;
  if (dup) {
    firas_exec_task_t_destroy(t); /* its answer again (a republish) */
    return;
  }
  if (y->nq == EXEC_SYNC_QUEUE) { /* never in lockstep: a confused sender */
    fprintf(stderr, PROG ": --upper-lockstep: more than %d tasks waiting for "
            "their tick: task %lld starts now\n", EXEC_SYNC_QUEUE,
            (long long)y->q[0].t->task_id);
    sync_admit(a, y->q[0].t);
    memmove(y->q, y->q + 1, sizeof y->q[0] * (EXEC_SYNC_QUEUE - 1));
    y->nq--;
  }
  /* No task yet: the plant waits at its first state for our first command
   * (sim time does not move), so the first task starts at that state */
  const int first = exec_node_task(a->node) == NULL && task_worker_in_flight(a->worker) == 0;
  y->q[y->nq++] = (exec_queued_t){first ? INT64_MIN : t->answers_tick + exec_sync_every(a->node), t};
}

/* A state answered: a finished set-up collected, the command published. */
static void answer(exec_bus_t *a, firas_status_t rc, const exec_arm_state_t *st)
{
  if (a->sync.on && rc == FIRAS_OK)
    sync_due(a, st->tick);
  if (task_worker_collect(a->worker, a->lockstep) == EXEC_TASK_ACCEPTED) {
    char line[400]; /* one line per task that starts */
    exec_describe_task(exec_node_task(a->node), line, sizeof line);
    fprintf(stderr, PROG ": %s\n", line);
  }
  publish(a, exec_on_state(a->node, rc, st));
}

/* Past the wait for strategic: the wait for WORLD, then the answer. */
static void answer_when_world(exec_bus_t *a, firas_status_t rc, const exec_arm_state_t *st)
{
  if (!(a->wait_world && exec_hold(a->node, rc, st)))
    answer(a, rc, st); /* else once WORLD catches up (release_held) */
}

/* --upper-lockstep: the state held for strategic's answer, answered once it
 * came; while it is late, the sync status again every SYNC_RESEND_NS. */
static void sync_release(exec_bus_t *a)
{
  exec_sync_t *y = &a->sync;
  if (!y->held)
    return;
  if (sync_ready(a, y->state.tick)) {
    y->held = 0;
    answer_when_world(a, y->rc, &y->state);
    return;
  }
  const int64_t now = firas_wall_ns();
  if (now - y->sent_ns >= SYNC_RESEND_NS) {
    lcm_publish(a->lcm, a->ch->exec_status, y->buf, y->len);
    y->sent_ns = now;
  }
  if (now - y->said_ns >= SYNC_SAY_NS) {
    fprintf(stderr, PROG ": --upper-lockstep: state %lld waits for strategic's "
            "answer to the status of tick %lld\n", (long long)y->state.tick,
            (long long)y->sent);
    y->said_ns = now;
  }
}

static void on_state(const lcm_recv_buf_t *rbuf, const char *channel,
                     void *user)
{
  (void)channel;
  exec_bus_t *a = user;
  exec_arm_state_t st;
  firas_status_t rc =
      firas_arm_state_decode_fixed(rbuf->data, (int)rbuf->data_size, &st);
  exec_sync_t *y = &a->sync;
  if (y->on && rc == FIRAS_OK) {
    int restarted = 0;
    if (!firas_run_follow(&y->run, st.run_id, firas_wall_ns(), FIRAS_PLANT_GONE_NS,
                          &restarted)) {
      answer_when_world(a, rc, &st); /* another run's (a replay): the node drops it */
      return;
    }
    if (restarted || st.tick < y->sent)
      sync_forget(y); /* a restarted plant: its own ticks */
    if (y->held)
      return; /* the plant offers it again: it is waiting already */
    if (!sync_ready(a, st.tick)) {
      y->state = st, y->rc = rc, y->held = 1;
      return;
    }
  }
  answer_when_world(a, rc, &st);
}

/* Lockstep: the state held for WORLD, answered once the WORLD of its tick
 * came; while it is late, a line a second (decision republishes WORLD when
 * the plant offers the state again, and every 100 ms). */
static void release_held(exec_bus_t *a)
{
  firas_status_t rc;
  const exec_arm_state_t *st = exec_release(a->node, &rc);
  if (st) {
    a->world_said_ns = 0;
    answer(a, rc, st);
    return;
  }
  const int64_t tick = exec_held_tick(a->node), now = firas_wall_ns();
  if (tick < 0)
    return;
  if (a->world_said_ns == 0)
    a->world_said_ns = now;
  else if (now - a->world_said_ns >= SYNC_SAY_NS) {
    fprintf(stderr, PROG ": lockstep: state %lld waits for decision's WORLD of its "
            "tick\n", (long long)tick);
    a->world_said_ns = now;
  }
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
  if (a->sync.on && t->answers_tick >= 0) {
    sync_on_task(a, t); /* admitted at its tick (answer) */
    sync_release(a);
    return;
  }
  sync_admit(a, t);
}

firas_status_t exec_bus_run(const firas_proc_t *p, const firas_scenario_t *sc,
                            exec_bus_t *a)
{
  firas_status_t st = firas_proc_lcm(p, &a->lcm);
  if (st != FIRAS_OK)
    return st;
  a->sync.sent = a->sync.reply = -1, a->sync.nq = a->sync.held = 0;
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
    sync_release(a); /* strategic's answer late: the status again */
    release_held(a); /* WORLD late: a line a second */
  }
  sync_forget(&a->sync);
  task_worker_stop(a->worker);
  lcm_destroy(a->lcm);
  return st;
}

