/*
 * firas-decision's logic without the bus: the scenario's plan as a mission,
 * one ACTION per op (action_id 1, 2, ... in plan order), when to publish
 * it, and each op's outcome from the ACTION_STATUS messages that carry its
 * action_id. Internal to decision/ and its tests; main.c moves the bytes.
 *
 * Per op: the action is to be published at once, then every 50 ms of wall
 * time until a status carries its action_id, then every 250 ms (so that a
 * restarted strategic level picks it up); its utime is the latest sim time
 * seen in any ACTION_STATUS. Statuses of any other action_id (an earlier
 * op's, stale, or another sender's) are ignored. The op ends when a status
 * of its action says DONE (next op), LOCKED or FAILED (the mission fails:
 * retries and policies are issue 9's), or on WALL_TIMEOUT (the mission's
 * wall time), INTERRUPTED (a signal) or LCM_ERROR; one line per outcome on
 * the node's output, e.g.
 *
 *   op 1/2 move goal [0.3 0 0.5]: DONE GOAL_REACHED at sim 3.200 s,
 *   distance 1.1 mm, 2 unlocking attempts (gain weighting, intermediate point)
 *
 * (one line), then one line for the mission: "mission DONE: 2/2 ops" or
 * "mission FAILED at op 1/2: LOCKED STALLED_UNRESOLVED". After 2 s of wall
 * time without a status of the current action, one line on the log says
 * so (once per op).
 *
 * Allocates only in mission_node_create.
 */
#ifndef FIRAS_DECISION_MISSION_NODE_H
#define FIRAS_DECISION_MISSION_NODE_H

#include <stdint.h>
#include <stdio.h>

#include "firas/scenario.h"
#include "firas/status.h"
#include "firas_action_status_t.h"
#include "firas_action_t.h"

typedef struct mission_node mission_node_t;

/* sc is borrowed (outlives the node); outcome lines go to out, the rest to
 * log. The mission's wall clock starts at start_ns (ns, firas_wall_ns())
 * and ends wall_timeout_s later. Allocates the node (mission_node_destroy
 * frees). Returns FIRAS_OK, FIRAS_ERR_INVALID_ARG (NULL, timeout <= 0, an
 * op that does not fit an ACTION) or FIRAS_ERR_NOMEM. */
firas_status_t mission_node_create(const firas_scenario_t *sc,
                                   double wall_timeout_s, int64_t start_ns,
                                   FILE *out, FILE *log, mission_node_t **node);
void mission_node_destroy(mission_node_t *node); /* NULL is a no-op */

/* What mission_node_poll asks of the caller. */
enum { MISSION_PUBLISH = 1, MISSION_DONE = 2 };

/* Before each wait for traffic, at wall time now_ns: ends the op on a
 * signal (stopping) or the wall timeout. Returns MISSION_DONE (the mission
 * is over), MISSION_PUBLISH (publish mission_node_action() now) or 0. */
int mission_node_poll(mission_node_t *node, int64_t now_ns, int stopping);

/* An ACTION_STATUS (borrowed for the call; nothing of its arrays or its
 * detail string is kept by reference). */
void mission_node_on_status(mission_node_t *node,
                            const firas_action_status_t *msg);

/* After each wait: lcm_failed ends the op LCM_ERROR; otherwise a new status
 * of the op's action may end it (DONE, LOCKED, FAILED). */
void mission_node_waited(mission_node_t *node, int lcm_failed);

/* The current op's action (arrays in the node's storage). */
const firas_action_t *mission_node_action(const mission_node_t *node);

/* Once MISSION_DONE: 0 if every op was done, 1 if the mission failed. */
int mission_node_failed(const mission_node_t *node);

#endif
