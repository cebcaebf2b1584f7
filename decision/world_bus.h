/*
 * firas-decision's world representation on the bus: OBJECTS in (decoded
 * without allocating, checked by world_model.c), WORLD out on every new
 * observation and at least every WORLD_PERIOD_NS (world_bus_poll). The
 * bytes only; the logic is world_model.c's. For decision/main.c.
 */
#ifndef FIRAS_DECISION_WORLD_BUS_H
#define FIRAS_DECISION_WORLD_BUS_H

#include <lcm/lcm.h>

#include "firas/bus.h"
#include "firas/proc.h"
#include "world_model.h"

typedef struct {
  lcm_t *lcm;
  const char *channel;       /* WORLD's */
  firas_drop_log_t *drops;   /* refused OBJECTS are counted and logged here */
  world_model_t model;
  const firas_mac_key_t *key; /* --key (key->on 0: none) */
  firas_mac_sub_t sub;        /* OBJECTS, through the MAC check */
  int64_t heard_ns;           /* wall time of the last OBJECTS heard (0: none) */
  unsigned char buf[FIRAS_POSES_MSG_MAX_BYTES + FIRAS_MAC_TRAILER_BYTES];
} world_bus_t;

/* Subscribes OBJECTS on ch (lcm, key and drops borrowed, outlive wb) for a
 * scenario of num_objects; WORLD signed and OBJECTS checked with key when
 * key->on (firas/mac.h). FIRAS_OK or FIRAS_ERR_LCM. */
firas_status_t world_bus_start(world_bus_t *wb, lcm_t *lcm, const firas_mac_key_t *key,
                               const firas_channels_t *ch, int num_objects,
                               firas_drop_log_t *drops);

/* Between waits: WORLD again when it is due without a new observation. */
void world_bus_poll(world_bus_t *wb);

/* Unsubscribes. */
void world_bus_stop(world_bus_t *wb);

#endif
