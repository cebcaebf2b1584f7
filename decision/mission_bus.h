/*
 * firas-decision's bytes: ACTION_STATUS in (guarded decode), ACTION and
 * MISSION_STATUS out, and --lockstep (docs/lockstep.md): every sync
 * ACTION_STATUS of strategic answered once, after the node has taken it,
 * with the ACTION in force stamped answers_tick = its sync_tick; the
 * mission's end said (MISSION_STATUS, 5 times) before the last word
 * (an ACTION stamped INT64_MAX, 5 times) lets strategic run on without us,
 * so that the plant hears the end while it waits. For decision/main.c.
 */
#ifndef FIRAS_DECISION_MISSION_BUS_H
#define FIRAS_DECISION_MISSION_BUS_H

#include <lcm/lcm.h>

#include "firas/bus.h"
#include "firas/mac.h"
#include "firas/proc.h"
#include "mission_node.h"
#include "world_bus.h"

typedef struct {
  int on;       /* --lockstep */
  int64_t done; /* sync_tick of the last status answered (-1: none) */
  int64_t due;  /* a newer sync status taken, to be answered (-1: none) */
} mission_lockstep_t;

typedef struct {
  mission_node_t *node;
  const firas_scenario_t *sc;
  void *replan;            /* replan_t, for main.c's hook */
  firas_drop_log_t drops;  /* messages that could not be decoded */
  world_bus_t world;       /* OBJECTS in, WORLD out */
  mission_lockstep_t ls;
  firas_mac_buf_t out;     /* what we publish, signed with --key */
} mission_app_t;

/* ACTION_STATUS's handler (lcm_subscribe with the app as user). */
void mission_bus_on_status(const lcm_recv_buf_t *rbuf, const char *channel,
                           void *user);

/* The mission on the bus until it is over (the node's MISSION_DONE). */
void mission_bus_run(const firas_proc_t *p, lcm_t *lcm, mission_app_t *app);

#endif
