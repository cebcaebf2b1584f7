/*
 * firas-plan's logic without the bus: the scenario's plan as one EXEC_TASK
 * per op, when to publish it, and each op's outcome from the EXEC_STATUS
 * messages that carry its task_id. Internal to strategic/ and its tests;
 * main.c moves the bytes.
 *
 * Per op: the task is to be published at once, then every 50 ms of wall
 * time until a status carries its task_id, then every 250 ms (so that a
 * restarted execution picks it up). The op ends REACHED (next op), STALLED,
 * TIMEOUT (the op's sim-time timeout, from its first status), WALL_TIMEOUT
 * (the whole plan's wall time), INTERRUPTED (a signal) or LCM_ERROR; one
 * line per outcome on the node's output. Any outcome but REACHED ends the
 * plan, failed.
 */
#ifndef FIRAS_STRATEGIC_PLAN_NODE_H
#define FIRAS_STRATEGIC_PLAN_NODE_H

#include <stdint.h>
#include <stdio.h>

#include "firas/scenario.h"
#include "firas/status.h"
#include "firas_exec_status_t.h"
#include "firas_exec_task_t.h"

typedef struct plan_node plan_node_t;

/* sc is borrowed (outlives the node); outcome lines go to out, the rest to
 * log. The plan's wall clock starts at start_ns (ns, firas_wall_ns()) and
 * ends wall_timeout_s later. Allocates the node (plan_node_destroy frees).
 * Returns FIRAS_OK, FIRAS_ERR_INVALID_ARG (NULL, timeout <= 0) or
 * FIRAS_ERR_NOMEM. */
firas_status_t plan_node_create(const firas_scenario_t *sc,
                                double wall_timeout_s, int64_t start_ns,
                                FILE *out, FILE *log, plan_node_t **node);
void plan_node_destroy(plan_node_t *node); /* NULL is a no-op */

/* What plan_node_poll asks of the caller. */
enum { PLAN_PUBLISH = 1, PLAN_DONE = 2 };

/* Before each wait for traffic, at wall time now_ns: ends the op on a
 * signal (stopping) or the wall timeout. Returns PLAN_DONE (the plan is
 * over), PLAN_PUBLISH (publish plan_node_task() now) or 0. */
int plan_node_poll(plan_node_t *node, int64_t now_ns, int stopping);

/* An EXEC_STATUS (borrowed for the call; its arrays are not kept). */
void plan_node_on_status(plan_node_t *node, const firas_exec_status_t *msg);

/* After each wait: lcm_failed ends the op LCM_ERROR; otherwise a new status
 * of the op's task may end it (REACHED, STALLED, TIMEOUT). */
void plan_node_waited(plan_node_t *node, int lcm_failed);

/* The current op's task (arrays in the node's storage). */
const firas_exec_task_t *plan_node_task(const plan_node_t *node);

/* Once PLAN_DONE: 0 if every op was reached, 1 if the plan failed. */
int plan_node_failed(const plan_node_t *node);

#endif
