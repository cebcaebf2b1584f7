/*
 * The strategic level's logic without the bus (paper II.3, III): one
 * ACTION at a time into EXEC_TASKs, and its ACTION_STATUS. Internal to
 * strategic/ and its tests; main.c moves the bytes.
 *
 * Per action (docs/strategic.md tells the whole story):
 *  - the route: the decision level's via-points (each with its optional
 *    joint posture), then PATH's points or the goal; for an object with
 *    voids that the action enters or leaves, stages in front of it
 *    (approach outside, through the opening, inside: theta_p whole, then
 *    theta_p - sum theta_v); the attractive point is the next point of the
 *    route (on PATH and via segments, a point lookahead_m ahead of the tool
 *    along the segment, clamped to the segment's end);
 *  - the active set (active_set.h), re-selected every reselect_s of sim
 *    time: a new EXEC_TASK when it changes;
 *  - a lock: EXEC_STATUS STALLED, or the remaining route length not
 *    improving by lock_progress_m (or a tenth of what remains to the
 *    tolerance, if less) in lock_window_s of sim time (slow oscillations);
 *  - unlocking (unlock.h): gain weighting first, then intermediate points,
 *    within the action's budget of attempts and sim time; each attempt in
 *    ACTION_STATUS; what it cannot resolve ends LOCKED with the lock's data;
 *  - DONE when execution reports REACHED at the goal (HOLD: REACHED held
 *    for hold_s); FAILED on the action's timeout, a plant fault (FAULT for
 *    FAULT_HOLD_S of sim time), execution silent (silent_wall_s of wall
 *    time without a status of our task), a lost attitude, a bad action, a
 *    signal.
 * Tasks: published at once, every 50 ms of wall time until a status
 * carries the task_id, then every 250 ms (a restarted execution picks it
 * up). ACTION_STATUS: on every change of state and every status_wall_s.
 *
 * The binding one level up (docs/architecture.md): the node draws its
 * instance id at creation (firas_random_id); every EXEC_TASK carries it
 * and the run id of the plant followed (ARM_STATE, firas_run_follow), and
 * its task_ids start at 1 (execution knows a new instance as new). ACTION
 * is taken only from one decision instance (firas_holder_take: the first,
 * another once the holder sent none for FIRAS_HOLDER_SILENT_NS, clocked by
 * strategic_poll's now_ns; a new holder's action replaces the current one
 * whatever its id); an ACTION or EXEC_STATUS of another run id is dropped;
 * both counted in ACTION_STATUS foreign_messages. An EXEC_STATUS naming
 * another strategic as task_holder_id is no word on our task; named so for
 * STRAT_REFUSED_NS of wall time, the action ends FAILED NOT_IN_CONTROL.
 */
#ifndef FIRAS_STRATEGIC_NODE_H
#define FIRAS_STRATEGIC_NODE_H

#include <stdint.h>
#include <stdio.h>

#include "firas/bus.h"
#include "firas/scenario.h"
#include "firas/status.h"
#include "firas_action_status_t.h"
#include "firas_action_t.h"
#include "firas_exec_status_t.h"
#include "firas_exec_task_t.h"

typedef struct {
  double reselect_s;       /* sim s between two selections of the active set */
  double margin_m;         /* the active set's margin beyond the influence, m */
  double lock_window_s;    /* sim s without progress that make a lock */
  double lock_progress_m;  /* progress that counts, m */
  double silent_wall_s;    /* wall s without a status of our task: EXECUTION_SILENT */
  double status_wall_s;    /* wall s between two ACTION_STATUS */
  double via_tolerance_m;  /* a via-point is passed within it, m */
  double detour_tolerance_m; /* an intermediate or staging point likewise, m */
  double lookahead_m;      /* the attractive point ahead of the tool on a segment, m */
  int unlock;              /* 0: no unlocking (a lock goes up at once) */
  int full_field;          /* 1: every object and PSP as the scenario gives
                              them (no active set, no staging) */
} strategic_options_t;

/* reselect 0.05 s, margin 0.15 m, lock 2 s / 2 mm, silent 2 s, status
 * 0.25 s, via 0.02 m, detour 0.03 m, lookahead 0.1 m, unlock on, active set
 * on. */
strategic_options_t strategic_options_default(void);

typedef struct strategic_node strategic_node_t;

/* sc is borrowed (outlives the node); log lines (what the level decided
 * and why) go to log (NULL: silent). Allocates the node (~2 MB).
 * FIRAS_OK; FIRAS_ERR_INVALID_ARG; FIRAS_ERR_NOMEM; the model's codes. */
firas_status_t strategic_node_create(const firas_scenario_t *sc,
                                     const strategic_options_t *opt,
                                     FILE *log, strategic_node_t **out);
void strategic_node_destroy(strategic_node_t *node); /* NULL: no-op */

/* Inputs (borrowed for the call). strategic_on_action: 1 if the ACTION is
 * of our run and of the decision instance that holds us (taken, or a
 * republication), 0 if dropped as foreign. */
int strategic_on_action(strategic_node_t *node, const firas_action_t *msg);
void strategic_on_state(strategic_node_t *node,
                        const firas_arm_state_fixed_t *state);
void strategic_on_exec_status(strategic_node_t *node,
                              const firas_exec_status_t *msg);
/* A WORLD (decoded without allocating; rc: firas_world_decode_fixed's
 * status). Taken when it has the scenario's object count, finite poses and
 * a tick not older than the last WORLD's (else ignored: returns 0): the
 * geometry follows it (strat_world_move; an object's travel over twice
 * reselect_s, one selection period and the task's set-up), and a presence
 * change forces a selection at the next poll. The tasks keep the
 * scenario's geometry with each object's object_id: execution moves them
 * by WORLD itself. Returns 1 when taken. */
int strategic_on_world(strategic_node_t *node, firas_status_t rc,
                       const firas_poses_msg_t *world);
/* 1 if `world` (rc: its decode status) is one of the scenario's objects
 * with finite displacements and velocities (what strategic_on_world checks
 * before its tick), else 0. */
int strategic_world_valid(const strategic_node_t *node, firas_status_t rc,
                          const firas_poses_msg_t *world);

/* Our instance id; the decision holder's silence before a takeover, ns
 * (FIRAS_HOLDER_SILENT_NS unless set: tests). */
int64_t strategic_instance_id(const strategic_node_t *node);
void strategic_set_holder_silence(strategic_node_t *node, int64_t silent_ns);

/* What strategic_poll asks the caller to publish. */
enum { STRATEGIC_SEND_TASK = 1, STRATEGIC_SEND_STATUS = 2 };

/* After each wait for traffic, at wall time now_ns: the action's progress,
 * the active set, the unlocking. stopping: the process is asked to stop
 * (a running action ends FAILED INTERRUPTED). Returns STRATEGIC_SEND_*. */
int strategic_poll(strategic_node_t *node, int64_t now_ns, int stopping);

/* Lockstep through the levels (--lockstep, docs/lockstep.md): the one step
 * of a sync EXEC_STATUS (msg->sync = 1; its q the state, its utime the
 * clock of every timer, so that nothing here hangs on wall time): the
 * status as strategic_on_exec_status, then strategic_poll. The task (task_id
 * 0 before any) comes out stamped answers_tick = msg->tick and the status
 * sync_tick = msg->tick: publish both. Returns STRATEGIC_SEND_TASK |
 * STRATEGIC_SEND_STATUS. */
int strategic_lockstep_step(strategic_node_t *node, const firas_exec_status_t *msg);

/* The task and status to publish (arrays in the node's storage). */
const firas_exec_task_t *strategic_task(const strategic_node_t *node);
const firas_action_status_t *strategic_status(const strategic_node_t *node);

#endif
