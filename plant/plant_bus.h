/*
 * firas-plant's bytes: plant_io_t (node.h) on LCM, and the subscriptions
 * (ARM_COMMAND, SCENARIO_REQUEST, MISSION_STATUS with --end-after) that
 * hand each message to the node's intake, through the MAC check with
 * --key (firas/mac.h). The logic is node.c's; the flags main.c's.
 */
#ifndef FIRAS_PLANT_BUS_H
#define FIRAS_PLANT_BUS_H

#include <lcm/lcm.h>

#include "firas/mac.h"
#include "firas/proc.h"
#include "node.h"

typedef struct plant_bus plant_bus_t;

/* Every subscription: its bytes to one of the node's intakes. */
typedef struct {
  plant_bus_t *e;
  void (*intake)(plant_node_t *node, const void *buf, int len);
} plant_route_t;

struct plant_bus {
  const firas_proc_t *proc; /* borrowed: channels, key */
  lcm_t *lcm;
  plant_node_t *node;       /* set by the caller before plant_bus_run */
  firas_mac_buf_t signed_buf; /* with --key: a message and its MAC */
  plant_route_t routes[3];
  firas_mac_sub_t subs[3];
};

/* The io the node is created with (its ctx is e; e->proc = p). */
plant_io_t plant_bus_io(plant_bus_t *e, const firas_proc_t *p);

/* Opens LCM, subscribes (MISSION_STATUS only if `mission`: it ends the run,
 * --end-after), runs the node (plant_node_run) until it ends, closes the
 * bus. The node's status, or the LCM failure. */
firas_status_t plant_bus_run(plant_bus_t *e, int mission);

#endif
