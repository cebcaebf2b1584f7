/*
 * firas-decision's logic without the bus: the scenario's plan as a
 * mission (docs/decision.md). Internal to decision/ and its tests; main.c
 * moves the bytes.
 *
 * One ACTION at a time. Op k's n-th ACTION (n = 1, 2, ...: the first, then
 * each retry) has action_id (k + 1) * 1000 + n, so an id names its op and
 * attempt and ids only grow; the hold of the "hold" failure policy after
 * op k is (k + 1) * 1000 + 999. An action is published at once, then every
 * 50 ms of wall time until a status carries its action_id, then every
 * 250 ms (a restarted strategic level picks it up); its utime is the
 * latest sim time seen in any ACTION_STATUS. Statuses of any other
 * action_id are ignored.
 *
 * How an op's action ends, and what follows (while the op's retry budget,
 * plan[k].retries, lasts; a retry is one more ACTION for the op):
 *   DONE                       the op is done; the next op
 *   LOCKED STALLED_UNRESOLVED  a global replan (the replan hook) from the
 *                              status's q to the op's goal (PATH: to
 *                              the first point not yet passed, the
 *                              rest kept): the plan's via-points in
 *                              a new ACTION; no path:
 *                              the op fails NO_PATH (or START_INVALID,
 *                              PLANNER_ERROR), never retried
 *   FAILED TIMEOUT, EXECUTION_SILENT, ATTITUDE_LOST, INTERRUPTED
 *                              the same action again under a new id, from
 *                              where the arm is (a fresh timeout)
 *   FAILED BAD_ACTION, PLANT_FAULT (and any other reason)
 *                              never retried: the op fails
 * A failed op leads to the mission's policy (sc->mission.on_failure):
 * stop (the mission FAILED), skip (the next op; FAILED at the end) or
 * hold (a HOLD action at the tool point of the last status, for
 * mission.hold_s, then the mission HELD). WALL_TIMEOUT, a signal (STOPPED)
 * and LCM_ERROR end the mission FAILED at once.
 *
 * MISSION_STATUS (mission_status_t.lcm) is to be published every 250 ms
 * of wall time and on every change (mission_node_poll says when). With a
 * journal file every change is written there first (atomically, the
 * status and the action in force, LCM-encoded); a node created over an
 * existing journal resumes from it (restart: same op, same action id,
 * the same via-points).
 *
 * One line per action's end and one for the mission on `out`, e.g.
 *   op 1/2 move goal [0.3 0 0.5]: DONE GOAL_REACHED at sim 3.200 s,
 *   distance 1.1 mm, 2 unlocking attempts (GAIN_WEIGHTING, INTERMEDIATE_POINT)
 *   mission DONE: 2/2 ops
 * Allocates only in mission_node_create; the replan hook may allocate.
 */
#ifndef FIRAS_DECISION_MISSION_NODE_H
#define FIRAS_DECISION_MISSION_NODE_H

#include <stdint.h>
#include <stdio.h>

#include "firas/scenario.h"
#include "firas/status.h"
#include "firas_action_status_t.h"
#include "firas_action_t.h"
#include "firas_mission_status_t.h"
#include "replan.h"

typedef struct mission_node mission_node_t;

/* The global planner as the node sees it: from q (num_joints values) to
 * the tool goal; fills *out (replan.h). Returns FIRAS_OK with out->outcome
 * set, or an error (the op then fails PLANNER_ERROR). */
typedef firas_status_t (*mission_replan_fn)(void *user, const double *q,
                                            const double goal[3],
                                            replan_result_t *out);

/* Options of mission_node_create; start from mission_options_default(). */
typedef struct {
  double wall_timeout_s;   /* > 0 */
  int64_t start_ns;        /* the mission's wall clock starts here, ns */
  FILE *out, *log;         /* outcome lines; the rest */
  mission_replan_fn replan;/* NULL: a lock is never replanned (the op fails) */
  void *replan_user;
  const char *journal;     /* file to write every change to and resume
                              from (NULL: none) */
} mission_options_t;

mission_options_t mission_options_default(void); /* 300 s, stdout, stderr */

/* sc is borrowed (outlives the node). Allocates the node
 * (mission_node_destroy frees). Returns FIRAS_OK, FIRAS_ERR_INVALID_ARG
 * (NULL, timeout <= 0, an op that does not fit an ACTION, a journal of
 * another plan: one line on opt->log) or FIRAS_ERR_NOMEM. */
firas_status_t mission_node_create(const firas_scenario_t *sc,
                                   const mission_options_t *opt,
                                   mission_node_t **node);
void mission_node_destroy(mission_node_t *node); /* NULL is a no-op */

/* What mission_node_poll asks of the caller (bits). */
enum { MISSION_PUBLISH = 1, MISSION_DONE = 2, MISSION_PUBLISH_STATUS = 4 };

/* Before each wait for traffic, at wall time now_ns: ends the mission on
 * a signal (stopping) or the wall timeout. Returns MISSION_DONE (the
 * mission is over: publish the status once more if asked), and/or
 * MISSION_PUBLISH (publish mission_node_action() now),
 * MISSION_PUBLISH_STATUS (publish mission_node_status() now), or 0. */
int mission_node_poll(mission_node_t *node, int64_t now_ns, int stopping);

/* An ACTION_STATUS (borrowed for the call; nothing of its arrays or its
 * detail string is kept by reference).
 * The binding one level up (docs/architecture.md): the node draws its
 * instance id at creation (firas_random_id); every ACTION and
 * MISSION_STATUS carries it and the run id of the last status taken. A
 * status is taken only when its action_holder_id is us (a replayed log's,
 * another decision's are not: counted in MISSION_STATUS foreign_messages)
 * and from one strategic instance (firas_holder_take over the last poll's
 * now_ns: another after FIRAS_HOLDER_SILENT_NS of its silence). Statuses
 * naming another decision and none naming us for MISSION_REFUSED_NS (2 s
 * of wall time): the mission ends FAILED NOT_IN_CONTROL, with a line
 * naming the holder. A strategic's own NOT_IN_CONTROL is an op's failure
 * reason, never retried. */
void mission_node_on_status(mission_node_t *node,
                            const firas_action_status_t *msg);

/* After each wait: lcm_failed ends the mission LCM_ERROR; otherwise a new
 * status of the action in force may end it (see above). */
void mission_node_waited(mission_node_t *node, int lcm_failed);

/* The action in force (arrays in the node's storage). */
const firas_action_t *mission_node_action(const mission_node_t *node);

/* Lockstep (docs/lockstep.md): the ACTION in force as the answer to the
 * sync ACTION_STATUS of `tick` (answers_tick = tick; INT64_MAX: the last
 * word, the mission is over), utime the latest sim time seen. */
const firas_action_t *mission_node_answer(mission_node_t *node, int64_t tick);

/* The mission's status (arrays in the node's storage); its utime is the
 * latest sim time seen. */
const firas_mission_status_t *mission_node_status(const mission_node_t *node);

/* Our instance id (never 0). */
int64_t mission_node_instance_id(const mission_node_t *node);

/* Once MISSION_DONE: 0 if every op was done, 1 if the mission failed. */
int mission_node_failed(const mission_node_t *node);

#endif
