/* firas-strategic --lockstep (lockstep.h). */
#include "lockstep.h"

#include <stdio.h>
#include <string.h>

#include "firas/guard.h"

#define PROG "firas-strategic"
#define RESEND_NS 5000000LL /* a round trip takes well under 1 ms */
#define SAY_NS 1000000000LL  /* a line per second while decision is late */

void strat_lockstep_init(strat_lockstep_t *ls, int on, strategic_node_t *node,
                         lcm_t *lcm, const firas_channels_t *ch,
                         const firas_mac_key_t *key, firas_mac_buf_t *out)
{
  ls->on = on, ls->node = node, ls->lcm = lcm, ls->ch = ch, ls->key = key, ls->out = out;
  ls->done = ls->sent = ls->reply = -1;
  ls->final = ls->pending_len = 0;
  ls->sent_ns = ls->said_ns = 0;
  ls->wait_world = 0;
  ls->world_newest = -1;
  ls->world_said_ns = 0;
  for (int i = 0; i < STRAT_WORLD_RING; i++)
    ls->world[i].tick = -1;
}

int strat_lockstep_on_world(strat_lockstep_t *ls, firas_status_t rc,
                            const firas_poses_msg_t *w)
{
  if (!strategic_world_valid(ls->node, rc, w) || w->tick < 0)
    return 0;
  ls->world[w->tick % STRAT_WORLD_RING] = *w;
  if (w->tick > ls->world_newest)
    ls->world_newest = w->tick;
  return 1;
}

/* The WORLD of tick s applied before its step: that very one, or (lost)
 * the newest kept before it. */
static void apply_world(strat_lockstep_t *ls, int64_t s)
{
  const firas_poses_msg_t *best = NULL;
  for (int i = 0; i < STRAT_WORLD_RING; i++) {
    const firas_poses_msg_t *w = &ls->world[i];
    if (w->tick >= 0 && w->tick <= s && (!best || w->tick > best->tick))
      best = w;
  }
  if (!best)
    return;
  if (best->tick != s)
    fprintf(stderr, PROG ": --lockstep: the WORLD of tick %lld was lost: stepped "
            "with tick %lld's\n", (long long)s, (long long)best->tick);
  (void)strategic_on_world(ls->node, FIRAS_OK, best);
}

/* With an evolving world: 1 once a WORLD of sync tick s or newer came
 * (decision sends one per tick, again when the plant offers its state
 * again); else a line a second. */
static int world_ready(strat_lockstep_t *ls, int64_t s)
{
  if (!ls->wait_world || ls->world_newest >= s) {
    ls->world_said_ns = 0;
    return 1;
  }
  const int64_t now = firas_wall_ns();
  if (ls->world_said_ns == 0)
    ls->world_said_ns = now;
  else if (now - ls->world_said_ns >= SAY_NS) {
    fprintf(stderr, PROG ": --lockstep: the status of tick %lld waits for "
            "decision's WORLD of its tick\n", (long long)s);
    ls->world_said_ns = now;
  }
  return 0;
}

void strat_lockstep_on_action(strat_lockstep_t *ls, const firas_action_t *m)
{
  if (!ls->on)
    return;
  if (m->answers_tick == INT64_MAX)
    ls->final = 1;
  else if (m->answers_tick > ls->reply && m->answers_tick <= ls->sent)
    ls->reply = m->answers_tick;
}

static void publish_task(strat_lockstep_t *ls)
{
  int rc;
  FIRAS_MAC_PUBLISH(firas_exec_task_t, ls->lcm, ls->key, ls->ch->exec_task,
                    strategic_task(ls->node), ls->out, rc);
  (void)rc; /* a lost answer is asked for again */
}

static void publish_status(strat_lockstep_t *ls)
{
  int rc;
  FIRAS_MAC_PUBLISH(firas_action_status_t, ls->lcm, ls->key, ls->ch->action_status,
                    strategic_status(ls->node), ls->out, rc);
  (void)rc; /* sent again while decision's answer is late */
}

/* The step of one sync status (its bytes, decoded again), and its answers. */
static void step(strat_lockstep_t *ls, const void *buf, int len)
{
  firas_exec_status_t m;
  char why[256];
  if (firas_exec_status_decode_guarded(buf, len, &m, why, sizeof why) != FIRAS_OK)
    return; /* it was decoded once already: cannot happen */
  if (ls->wait_world)
    apply_world(ls, m.tick);
  (void)strategic_lockstep_step(ls->node, &m);
  ls->done = ls->sent = m.tick;
  ls->sent_ns = ls->said_ns = firas_wall_ns();
  firas_exec_status_t_decode_cleanup(&m);
  publish_task(ls);
  publish_status(ls);
}

void strat_lockstep_poll(strat_lockstep_t *ls)
{
  if (!ls->on || ls->pending_len == 0)
    return;
  if ((ls->final || ls->sent < 0 || ls->reply >= ls->sent) &&
      world_ready(ls, ls->pending_tick)) {
    int len = ls->pending_len;
    ls->pending_len = 0;
    step(ls, ls->pending, len);
    return;
  }
  const int64_t now = firas_wall_ns();
  if (now - ls->sent_ns >= RESEND_NS) {
    publish_status(ls);
    ls->sent_ns = now;
  }
  if (now - ls->said_ns >= SAY_NS) {
    fprintf(stderr, PROG ": --lockstep: waiting for decision's answer to the "
            "status of tick %lld\n", (long long)ls->sent);
    ls->said_ns = now;
  }
}

void strat_lockstep_on_status(strat_lockstep_t *ls, const void *data, int len,
                              const firas_exec_status_t *m)
{
  if (!m->sync || m->state == FIRAS_EXEC_STATUS_T_NOT_IN_CONTROL)
    return;
  if (m->tick == ls->done) {
    /* our answer was lost: execution asks again; or, before any task, the
     * plant waits at its first state for it: once decision answered, that
     * state is stepped again (sim time does not move meanwhile) */
    const int answered = ls->final || ls->reply >= ls->sent;
    if (strategic_task(ls->node)->task_id != 0 || ls->pending_len > 0 || !answered) {
      publish_task(ls);
      if (!answered && firas_wall_ns() - ls->sent_ns >= RESEND_NS) {
        publish_status(ls); /* decision's answer late (or decision not up yet) */
        ls->sent_ns = firas_wall_ns();
      }
      return;
    }
  }
  if (m->tick < ls->done && m->tick > 0)
    return; /* older (a restarted plant's first sync status is tick 0) */
  if (len <= 0 || (size_t)len > sizeof ls->pending)
    return;
  if (m->tick < ls->done) { /* a restarted plant: its ticks from 0 */
    ls->done = ls->sent = ls->reply = ls->world_newest = -1;
    for (int i = 0; i < STRAT_WORLD_RING; i++)
      ls->world[i].tick = -1;
  }
  memcpy(ls->pending, data, (size_t)len);
  ls->pending_len = len;
  ls->pending_tick = m->tick;
  strat_lockstep_poll(ls);
}
