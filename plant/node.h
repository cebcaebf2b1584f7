/*
 * The plant process's logic without the bus: command intake (validation,
 * the zero-order hold), the lockstep and real-time stepping loops, the
 * watchdog, and what is published when. Internal to plant/ and its tests.
 *
 * The bus stays at the edge: the stepping loops wait for traffic between
 * steps, so the node calls out through plant_io_t (wait for traffic until
 * a wall time; publish encoded bytes on a channel) and main.c implements
 * it on LCM, handing every ARM_COMMAND to plant_node_on_command(). A test
 * can drive the node with an io of its own.
 */
#ifndef FIRAS_PLANT_NODE_H
#define FIRAS_PLANT_NODE_H

#include <stdint.h>
#include <stdio.h>

#include "firas/bus.h"
#include "firas/scenario.h"
#include "firas/status.h"

#define PLANT_NODE_PROG "firas-plant"
/* lockstep: the state waiting for its command (state 0 before the first
 * one) is offered again every 20 ms of wall time until it comes: a lost
 * state or command costs 20 ms, never a brake */
#define PLANT_RESEND_NS 20000000LL
/* lockstep: a controller silent this long (wall time) ends the run */
#define PLANT_DEFAULT_SILENCE_S 5.0
#define PLANT_SCENARIO_PERIOD_NS 1000000000LL /* SCENARIO every 1 s (wall) */
/* ... and at the next state after a SCENARIO_REQUEST, at most every 50 ms */
#define PLANT_SCENARIO_ANSWER_GAP_NS 50000000LL
#define PLANT_SCENARIO_MAX_BYTES (4 << 20)    /* largest scenario file */
/* OBJECTS: every tick while an object moves, appears or disappears (the
 * sensor adds no delay to the world's latency), else every 10 ms of sim
 * time (a level that starts late learns the world within 10 ms). */
#define PLANT_OBJECTS_QUIET_S 0.010
#define PLANT_DEFAULT_WATCHDOG_S 0.020

/* What the node needs from the bus. */
typedef struct {
  void *ctx;
  /* Dispatches traffic (each ARM_COMMAND to plant_node_on_command) for at
   * most timeout_ns. Returns 1 when it handled something or was
   * interrupted, 0 when the time passed quietly, -1 on a failure (logged). */
  int (*wait)(void *ctx, int64_t timeout_ns);
  /* Publishes len bytes on channel. 0, or -1 on a failure. */
  int (*publish)(void *ctx, const char *channel, const void *buf, int len);
  /* 1 once the process was asked to stop (a signal). */
  int (*stopping)(void);
} plant_io_t;

typedef struct {
  const char *scenario_path; /* published on SCENARIO with the file's text */
  int lockstep;              /* 1: step only on the answer to the last state */
  double watchdog_s;         /* real time: <= 0: the scenario's sim.watchdog,
                                else 20 ms (lockstep never brakes) */
  double silence_s;          /* lockstep: wall time without the command
                                awaited, once control began, that ends the
                                run (<= 0: PLANT_DEFAULT_SILENCE_S) */
  double duration_s;         /* <= 0: run until stopped */
  double end_after_s;        /* > 0: exit this long (sim time) after the
                                mission's end heard on MISSION_STATUS; <= 0:
                                MISSION_STATUS is not listened to */
} plant_node_options_t;

typedef struct plant_node plant_node_t;

/*
 * Builds the plant for sc (borrowed: must outlive the node), reads the
 * scenario file once and sizes every buffer: nothing allocates after this.
 * Logs one line to log on failure. Returns FIRAS_OK; FIRAS_ERR_IO (the file
 * cannot be read, is over 4 MiB or holds a NUL byte); the plant's
 * FIRAS_ERR_INVALID_ARG (geometry refused) or FIRAS_ERR_NOMEM.
 */
firas_status_t plant_node_create(const firas_scenario_t *sc,
                                 const plant_node_options_t *opt,
                                 const firas_channels_t *ch,
                                 const plant_io_t *io, FILE *log,
                                 plant_node_t **out);
void plant_node_destroy(plant_node_t *node); /* NULL is a no-op */

/* An ARM_COMMAND's bytes: decoded without allocating, checked (size,
 * finite), bound (below), tick-checked, then pending for the next step;
 * else counted (commands_dropped), logged.
 * The binding: the node draws a run id at creation (firas_random_id) and
 * publishes it, the holder's instance id and foreign_commands in every
 * ARM_STATE. A command of another run_id, or with instance_id 0, is
 * foreign; so is one of another instance than the holder's, unless the arm
 * is braked and the holder's last valid command is at least the watchdog
 * time old (then the newcomer takes the arm over, logged). The first valid
 * command's instance is granted the arm. A foreign command is dropped,
 * counted in foreign_commands (not commands_dropped), logged (rate-limited)
 * and flagged with FAULT_FOREIGN in the next state. */
void plant_node_on_command(plant_node_t *node, const void *buf, int len);

/* This run's id (never 0), what every ARM_STATE carries. */
int64_t plant_node_run_id(const plant_node_t *node);

/* A SCENARIO_REQUEST's bytes (scenario_request_t, checked by its guard;
 * a malformed one is counted and logged): SCENARIO goes out with the next
 * state, at most PLANT_SCENARIO_ANSWER_GAP_NS after the previous one, so
 * a process that joined late need not wait for the periodic one. Does not
 * allocate. */
void plant_node_on_scenario_request(plant_node_t *node, const void *buf, int len);

/* A MISSION_STATUS's bytes (with end_after_s > 0): once the mission has
 * ended (DONE, FAILED or HELD), the run stops end_after_s of sim time after
 * the mission's end (firas_mission_end_decode_fixed). Only this run's
 * (run_id ours) and of one decision instance (firas_holder_take: the first
 * heard, another after FIRAS_HOLDER_SILENT_NS of its silence): a replayed
 * log's DONE or a refused second decision's FAILED ends nothing (counted,
 * a line per 50). A decision that heard no status yet (run_id 0: a live
 * one starting, or a replayed one's first seconds) never takes the
 * binding, so a replay cannot hold it off the run's own decision; its end
 * (a decision that never reached strategic) counts only while no decision
 * of this run has been heard. So that a run's
 * length is a fixed sim time whatever the wall clock. Heard only after that
 * time: one line, and the run stops at the next step. Does not allocate. */
void plant_node_on_mission(plant_node_t *node, const void *buf, int len);

/** A message of channel refused before it reached an intake (its MAC,
 *  firas/mac.h): counted and logged as the intake counts a bad one (an
 *  ARM_COMMAND in commands_dropped; the others in their drop logs). Does
 *  not allocate. */
void plant_node_on_bad_message(plant_node_t *node, const char *channel, const char *why);

/* Runs until stopped, --duration or the mission's end plus end_after_s.
 * Lockstep: a step only on the command answering the last state, which is
 * offered again every PLANT_RESEND_NS until it comes (counted, and a second
 * answer to it counted apart as a duplicate); no brake, since sim time
 * waits; silence_s without it (after the first command) ends the run:
 * one line, FIRAS_ERR_TIMEOUT. Real time: one step per dt on an
 * absolute deadline (traffic handled until it, then clock_nanosleep
 * TIMER_ABSTIME on CLOCK_MONOTONIC); a wake-up more than dt late is a
 * deadline miss (counted, published in ARM_STATE) and re-anchors the
 * deadline at now: no burst of steps to catch up. Nothing allocates and
 * nothing writes a file in the loop but the log (give it a stream that
 * does not block: firas_proc_realtime's stderr). Logs the start line and, on success,
 * the stop line and the ground-truth costs. Returns FIRAS_OK;
 * FIRAS_ERR_UNSTABLE (the state exploded: nothing was published for it);
 * FIRAS_ERR_TIMEOUT (lockstep: the controller fell silent);
 * FIRAS_ERR_LCM (waiting or publishing failed); the plant's other step
 * errors. */
firas_status_t plant_node_run(plant_node_t *node);

#endif
