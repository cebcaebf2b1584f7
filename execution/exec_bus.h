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

/* --upper-lockstep (docs/lockstep.md): a task strategic stamped with the
 * sync tick it answers, waiting for its tick (answers_tick + the period). */
#define EXEC_SYNC_QUEUE 4
typedef struct {
  int64_t at;          /* the tick it starts at */
  firas_exec_task_t *t; /* owned */
} exec_queued_t;

typedef struct {
  int on;                  /* --upper-lockstep */
  firas_run_follow_t run;  /* the plant run the ticks below belong to (a
                              replayed log's states are not) */
  int64_t sent;            /* tick of the last sync status sent (-1: none) */
  int64_t reply;           /* highest answers_tick heard (-1: none) */
  int64_t sent_ns, said_ns; /* wall time it last went out; of the last wait line */
  int held;                /* 1: `state` waits for the answer to `sent` */
  exec_arm_state_t state;
  firas_status_t rc;
  int nq;
  exec_queued_t q[EXEC_SYNC_QUEUE];
  int len;                 /* the sync status's bytes, sent again while late */
  unsigned char buf[4096];
} exec_sync_t;

typedef struct {
  lcm_t *lcm;
  exec_node_t *node;
  task_worker_t *worker; /* sets tasks up off the tick */
  int lockstep;          /* --lockstep: a state waits for a set-up */
  int wait_world;        /* ... and for WORLD, when the scenario's world evolves */
  int64_t world_said_ns; /* wall time of the last line while WORLD is late (0: none) */
  exec_sync_t sync;      /* --upper-lockstep: tasks at the ticks strategic stamps */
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
