/* firas-decision's bytes (mission_bus.h). */
#include "mission_bus.h"

#include <stdint.h>
#include <time.h>

#include "firas/guard.h"

/* Through the guarded decoder (firas/guard.h): a refused status is counted
 * and logged, never handed to the node. Lockstep: a sync status is taken
 * once (answered in mission_bus_run once the node has it); the last one
 * again gets its answer again (strategic's copy was lost). */
void mission_bus_on_status(const lcm_recv_buf_t *rbuf, const char *channel,
                           void *user)
{
  mission_app_t *a = user;
  firas_action_status_t m;
  char why[256];
  if (firas_action_status_decode_guarded(rbuf->data, (int)rbuf->data_size, &m,
                                         why, sizeof why) != FIRAS_OK) {
    firas_drop(&a->drops, "%s: %s", channel, why);
    return;
  }
  mission_lockstep_t *ls = &a->ls;
  int take = 1;
  if (ls->on && m.sync_tick >= 0) {
    if (m.sync_tick == ls->done || m.sync_tick == ls->due)
      take = 0, ls->due = m.sync_tick; /* answered (again) at the next turn */
    else if (m.sync_tick < ls->done && m.sync_tick > 0)
      take = 0; /* older */
    else
      ls->due = m.sync_tick;
  }
  if (take)
    mission_node_on_status(a->node, &m);
  firas_action_status_t_decode_cleanup(&m);
}

/* MISSION_STATUS or ACTION out, signed with --key (firas/mac.h). */
#define SEND(type, ch, msg)                                                   \
  do {                                                                        \
    int rc_;                                                                  \
    FIRAS_MAC_PUBLISH(type, lcm, &p->key, ch, msg, &app->out, rc_);           \
    (void)rc_;                                                                \
  } while (0)

static void pause_20ms(void)
{
  (void)nanosleep(&(struct timespec){0, 20000000L}, NULL);
}

/* The last word said 4 times more, 20 ms apart: on a lossy bus the run's
 * end (the plant's --end-after) and its log hang on it; then, in lockstep,
 * strategic let go (it waits for us no more). */
static void finish(const firas_proc_t *p, lcm_t *lcm, mission_app_t *app)
{
  for (int k = 0; k < 4 && !firas_proc_stopping(); k++) {
    pause_20ms();
    SEND(firas_mission_status_t, p->ch.mission_status, mission_node_status(app->node));
  }
  for (int k = 0; app->ls.on && k < 5 && !firas_proc_stopping(); k++) {
    SEND(firas_action_t, p->ch.action, mission_node_answer(app->node, INT64_MAX));
    pause_20ms();
  }
}

/* Lockstep, the mission over: the levels below still wait for the WORLD of
 * every tick until the plant stops (--end-after), so WORLD is served until
 * the plant has been silent for WORLD_PLANT_GONE_NS (or we are stopped). */
#define WORLD_PLANT_GONE_NS 1000000000LL
static void serve_world(const firas_proc_t *p, lcm_t *lcm, mission_app_t *app)
{
  while (app->ls.on && !firas_proc_stopping() &&
         firas_wall_ns() - app->world.heard_ns < WORLD_PLANT_GONE_NS) {
    world_bus_poll(&app->world);
    if (firas_proc_handle(p, lcm, 10, NULL) != FIRAS_OK)
      return;
  }
}

void mission_bus_run(const firas_proc_t *p, lcm_t *lcm, mission_app_t *app)
{
  mission_node_t *node = app->node;
  mission_lockstep_t *ls = &app->ls;
  for (;;) {
    world_bus_poll(&app->world);
    int a = mission_node_poll(node, firas_wall_ns(), firas_proc_stopping());
    if (a & MISSION_PUBLISH_STATUS)
      SEND(firas_mission_status_t, p->ch.mission_status, mission_node_status(node));
    if (a & MISSION_DONE) {
      finish(p, lcm, app);
      serve_world(p, lcm, app);
      return;
    }
    if (ls->on && ls->due >= 0) { /* the node took it (waited): its answer */
      SEND(firas_action_t, p->ch.action, mission_node_answer(node, ls->due));
      ls->done = ls->due, ls->due = -1;
    } else if (!ls->on && (a & MISSION_PUBLISH)) {
      SEND(firas_action_t, p->ch.action, mission_node_action(node));
    }
    firas_status_t st = firas_proc_handle(p, lcm, 10, NULL);
    mission_node_waited(node, st != FIRAS_OK);
  }
}
