/*
 * firas-execution's bytes: ARM_STATE in (decoded without allocating),
 * EXEC_TASK in (guarded decode, set up on task_worker.c's thread), WORLD in
 * (lockstep: a state held until WORLD catches up, exec_hold), ARM_COMMAND
 * and EXEC_STATUS out from a preallocated buffer. The logic is exec.c's;
 * the flags are main.c's. For execution/main.c.
 */
#ifndef FIRAS_EXECUTION_EXEC_BUS_H
#define FIRAS_EXECUTION_EXEC_BUS_H

#include <lcm/lcm.h>

#include "exec.h"
#include "firas/proc.h"
#include "task_worker.h"

typedef struct {
  lcm_t *lcm;
  exec_node_t *node;
  task_worker_t *worker; /* sets tasks up off the tick */
  int lockstep;          /* --lockstep: a state waits for a set-up */
  int wait_world;        /* ... and for WORLD, when the scenario's world evolves */
  const firas_channels_t *ch;
  unsigned char buf[4096]; /* encode buffer: publishing never allocates */
  const firas_mac_key_t *key; /* --key (key->on 0: none), set by exec_bus_run */
  firas_mac_sub_t subs[3];    /* ARM_STATE, EXEC_TASK, WORLD (firas/mac.h) */
} exec_bus_t;

/* The node (a->node, a->lockstep, a->wait_world, a->ch set by the caller)
 * on the bus until a signal: opens LCM, starts the task worker, stops both.
 * FIRAS_OK, or the LCM / worker failure. */
firas_status_t exec_bus_run(const firas_proc_t *p, const firas_scenario_t *sc,
                            exec_bus_t *a);

#endif
