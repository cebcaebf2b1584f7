/**
 * @file bus.h
 * @brief What every process of the bus shares about the messages: channel
 *        names, the exec state names, the no-allocation decoders of the
 *        fixed-layout messages (ARM_STATE, ARM_COMMAND). The EXEC_TASK codec
 *        is firas/task.h; the process skeleton firas/proc.h; the guard every
 *        lcm-gen decode goes through, firas/guard.h.
 *
 * Nothing here allocates; every function is thread-safe on distinct
 * arguments.
 */
#ifndef FIRAS_BUS_H
#define FIRAS_BUS_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include "firas/motion.h"   /* firas_object_poses_t */
#include "firas/scenario.h" /* FIRAS_MAX_JOINTS */
#include "firas/status.h"

#ifdef __cplusplus
extern "C" {
#endif

#define FIRAS_CH_ARM_STATE   "ARM_STATE"
#define FIRAS_CH_ARM_COMMAND "ARM_COMMAND"
#define FIRAS_CH_EXEC_TASK   "EXEC_TASK"
#define FIRAS_CH_EXEC_STATUS "EXEC_STATUS"
#define FIRAS_CH_SCENARIO    "SCENARIO"
#define FIRAS_CH_ACTION      "ACTION"
#define FIRAS_CH_ACTION_STATUS "ACTION_STATUS"
#define FIRAS_CH_OBJECTS     "OBJECTS"
#define FIRAS_CH_WORLD       "WORLD"
#define FIRAS_CH_MISSION_STATUS "MISSION_STATUS"
#define FIRAS_CH_SCENARIO_REQUEST "SCENARIO_REQUEST"

/** Longest channel name (prefix included) the processes accept. */
#define FIRAS_CHANNEL_MAX 128

/**
 * Writes prefix + base into out (prefix NULL: none). Does not allocate.
 * @return FIRAS_OK; FIRAS_ERR_INVALID_ARG if out is NULL, out_len is 0 or
 *         the name does not fit in out_len bytes (out is then empty).
 */
firas_status_t firas_channel_name(char *out, size_t out_len,
                                  const char *prefix, const char *base);

/** 1 if all n values are finite (n == 0 gives 1), else 0. */
int firas_all_finite(const double *v, int n);

/** Every channel of a run, built once from its prefix. */
typedef struct {
  char arm_state[FIRAS_CHANNEL_MAX];
  char arm_command[FIRAS_CHANNEL_MAX];
  char exec_task[FIRAS_CHANNEL_MAX];
  char exec_status[FIRAS_CHANNEL_MAX];
  char scenario[FIRAS_CHANNEL_MAX];
  char action[FIRAS_CHANNEL_MAX];
  char action_status[FIRAS_CHANNEL_MAX];
  char objects[FIRAS_CHANNEL_MAX];
  char world[FIRAS_CHANNEL_MAX];
  char mission_status[FIRAS_CHANNEL_MAX];
  char scenario_request[FIRAS_CHANNEL_MAX];
} firas_channels_t;

/**
 * Fills out with prefix + each base name above (prefix NULL: none).
 * Does not allocate.
 * @return FIRAS_OK; FIRAS_ERR_INVALID_ARG if out is NULL or a name would
 *         be FIRAS_CHANNEL_MAX characters or more (out is then all empty).
 */
firas_status_t firas_channels_make(firas_channels_t *out, const char *prefix);

/**
 * Name of an exec_status_t state (FIRAS_EXEC_STATUS_T_IDLE .. _FAULT):
 * "IDLE", "MOVING", "REACHED", "STALLED", "FAULT", "NOT_IN_CONTROL"; "?" for any other
 * value. A static string, never NULL.
 */
const char *firas_exec_state_name(int state);

/** Names of an action_status_t state ("IDLE", "RUNNING", "UNLOCKING",
 *  "DONE", "LOCKED", "FAILED") and reason ("NONE", "GOAL_REACHED", ...,
 *  as the constants without REASON_); "?" for any other value. Static
 *  strings, never NULL. */
const char *firas_action_state_name(int state);
const char *firas_action_reason_name(int reason);

/** Names of an action_t op ("MOVE", "PATH", "HOLD"), an unlock_attempt_t
 *  kind ("GAIN_WEIGHTING", "INTERMEDIATE_POINT") and outcome ("RUNNING",
 *  "FREED", "STALLED", "TIMEOUT", "ABORTED"): the constants without their
 *  prefix; "?" for any other value. Static strings, never NULL. */
const char *firas_action_op_name(int op);
const char *firas_unlock_kind_name(int kind);
const char *firas_unlock_outcome_name(int outcome);

/** Names of a mission_status_t outcome ("RUNNING", "DONE", "FAILED",
 *  "HELD", "HOLDING"), policy ("stop", "skip", "hold": the scenario's
 *  words), op state ("PENDING", "RUNNING", "DONE", "FAILED") and reason
 *  (action_status_t's names, then "NO_PATH", "START_INVALID",
 *  "PLANNER_ERROR", "WALL_TIMEOUT", "STOPPED", "LCM_ERROR"); "?" for any
 *  other value. Static strings, never NULL. */
const char *firas_mission_outcome_name(int outcome);
const char *firas_mission_policy_name(int policy);
const char *firas_mission_op_state_name(int state);
const char *firas_mission_reason_name(int reason);

/*
 * No-allocation decoders of the fixed-layout messages. lcm-gen's
 * firas_<type>_decode mallocs every array, sized by the sender's count; a
 * control tick must not allocate, and must not trust that count. These read
 * the same bytes (LCM's big-endian layout, fingerprint first) into fixed
 * storage of FIRAS_MAX_JOINTS. They do not judge values (a NaN decodes as
 * NaN): the receiver does. Bytes after the message are ignored, as lcm-gen
 * does. tests/lcmtypes/test_bus.c checks them against lcm-gen's own decoder.
 */

/** Sentinels of fields a failed decode did not reach. */
#define FIRAS_DECODE_NO_TICK INT64_MIN
#define FIRAS_DECODE_NO_JOINTS INT32_MIN

/** A firas_arm_state_t (arm_state_t.lcm: units there) in fixed storage. */
typedef struct {
  int64_t utime, tick;
  int32_t num_joints;
  double q[FIRAS_MAX_JOINTS], qd[FIRAS_MAX_JOINTS], tau[FIRAS_MAX_JOINTS];
  int32_t faults;
  int64_t commands_applied, commands_dropped, deadline_misses;
  int32_t num_contacts;
  double max_penetration, min_distance;
  int32_t closest_link, closest_object;
  int64_t run_id, holder_id, foreign_commands;
} firas_arm_state_fixed_t;

/** A firas_arm_command_t (arm_command_t.lcm: units there) in fixed storage. */
typedef struct {
  int64_t utime, tick;
  int32_t num_joints;
  double tau[FIRAS_MAX_JOINTS];
  int64_t task_id;
  int64_t run_id, instance_id;
} firas_arm_command_fixed_t;

/**
 * Decodes len bytes at buf (one LCM-encoded message, as a subscription
 * hands it) into out. Never allocates. Fields are written in message
 * order, so on failure those before the point of failure are set and
 * tick / num_joints hold FIRAS_DECODE_NO_TICK / FIRAS_DECODE_NO_JOINTS if
 * not reached (a receiver can still name the tick in its log line).
 * @return FIRAS_OK;
 *         FIRAS_ERR_INVALID_ARG: buf or out NULL, len < 0, or the first 8
 *           bytes are not this type's fingerprint;
 *         FIRAS_ERR_SIZE: len shorter than the message (truncated), or
 *           num_joints outside 0..FIRAS_MAX_JOINTS (then num_joints is set
 *           and nothing after it is read).
 */
firas_status_t firas_arm_state_decode_fixed(const void *buf, int len,
                                            firas_arm_state_fixed_t *out);
/** The same for a firas_arm_command_t. */
firas_status_t firas_arm_command_decode_fixed(const void *buf, int len,
                                              firas_arm_command_fixed_t *out);

/** An OBJECTS (objects_t.lcm) or WORLD (world_t.lcm) message in fixed
 *  storage: the observation's utime and tick, WORLD's version (0 in
 *  OBJECTS) and the poses (firas/motion.h; present as 0 or 1 as sent). */
typedef struct {
  int64_t utime, tick, version;
  firas_object_poses_t poses;
} firas_poses_msg_t;

/**
 * No-allocation decoders of OBJECTS and WORLD, as the two above (values
 * not judged). FIRAS_ERR_SIZE also for num_objects outside
 * 0..FIRAS_MAX_OBJECTS (poses.num_objects then holds it).
 */
firas_status_t firas_objects_decode_fixed(const void *buf, int len,
                                          firas_poses_msg_t *out);
firas_status_t firas_world_decode_fixed(const void *buf, int len,
                                        firas_poses_msg_t *out);

/** What firas_mission_end_decode_fixed reads of a MISSION_STATUS. */
typedef struct {
  int8_t outcome;      /* OUTCOME_* */
  int64_t end_utime;   /* the sim time the mission ended, us: the latest
                          op_end_utime (the message's utime if no op ended,
                          or if the outcome is HELD: the hold after the
                          failed op ended then, and no op's end says so) */
  int64_t run_id;      /* the run its decision follows (0: none yet) */
  int64_t instance_id; /* its decision's instance id */
} firas_mission_end_t;

/**
 * The end of a mission from a MISSION_STATUS (mission_status_t.lcm), read
 * without allocating (the guard's checks first: firas_mission_status_guard)
 * into *out. Values not judged beyond the layout.
 * @return FIRAS_OK; the guard's codes (FIRAS_ERR_INVALID_ARG: a NULL
 *         pointer, another type's fingerprint, a malformed message).
 */
firas_status_t firas_mission_end_decode_fixed(const void *buf, int len, firas_mission_end_t *out);

/**
 * Encodes m as an OBJECTS (version ignored) or a WORLD message into buf
 * (cap bytes; FIRAS_POSES_MSG_MAX_BYTES always fit). Never allocates.
 * @return the length, or -1 (NULL, num_objects out of range, cap too small).
 */
int firas_objects_encode_fixed(const firas_poses_msg_t *m, void *buf, int cap);
int firas_world_encode_fixed(const firas_poses_msg_t *m, void *buf, int cap);
#define FIRAS_POSES_MSG_MAX_BYTES (64 + FIRAS_MAX_OBJECTS * (1 + 13 * 8))

/**
 * The log of dropped messages. Zero it, set program and log (NULL: count
 * only). One rule for every process: at most one line a second of wall
 * time; the drops in between are counted and named in the next line:
 *   "PROGRAM: dropped: WHY (N in all)"
 *   "PROGRAM: dropped: WHY (K more dropped since the last line; N in all)"
 */
typedef struct {
  const char *program;
  FILE *log;
  int64_t dropped;  /**< messages dropped in all */
  int64_t unlogged; /**< of them, dropped since the last line */
  int64_t last_ns;  /**< wall time of the last line (0: none yet) */
} firas_drop_log_t;

/** Counts one dropped message and logs WHY (printf format) if a line is
 *  due. Never allocates. The line is an fprintf to log: on a real-time
 *  tick, give a log that does not wait on a file (the stderr of a process
 *  after firas_proc_realtime, firas/proc.h: a preallocated ring written
 *  out by a thread of normal priority). */
void firas_drop(firas_drop_log_t *d, const char *fmt, ...)
    __attribute__((format(printf, 2, 3)));

/** Monotonic wall clock, ns. */
int64_t firas_wall_ns(void);

/** A random id (getrandom(2), 8 bytes), never 0: the plant's run id, a
 *  controller's instance id (arm_state_t.lcm, arm_command_t.lcm). Does not
 *  allocate. @return FIRAS_OK; FIRAS_ERR_INVALID_ARG (out NULL);
 *  FIRAS_ERR_IO (the kernel gave no random bytes: errno says why). */
firas_status_t firas_random_id(int64_t *out);

/** The plant a receiver of ARM_STATE follows: its run id and when its
 *  last state came. Zero-initialise. */
typedef struct {
  int have;
  int64_t run_id, seen;
} firas_run_follow_t;

/** The plant's silence (wall time) after which a state of another run id
 *  is a restarted plant, not a foreign one (a replayed log's): well above
 *  its slowest republication (20 ms while a lockstep plant waits). */
#define FIRAS_PLANT_GONE_NS 200000000LL

/**
 * Whether a state of run_id, arriving at time now (any clock; gone in its
 * unit), is of the plant f follows: 1 and f updated if it is the followed
 * run, or the first, or another once the followed one has published nothing
 * for `gone` (then *restarted, if not NULL, is set to 1: forget the old
 * tick sequence); 0 if another run's while the followed plant is alive.
 * Does not allocate.
 */
int firas_run_follow(firas_run_follow_t *f, int64_t run_id, int64_t now, int64_t gone,
                     int *restarted);

/** The binding one level up (docs/architecture.md): the one sender
 *  instance a level takes a message kind from (EXEC_TASK at execution,
 *  ACTION at strategic, ACTION_STATUS at decision, MISSION_STATUS at the
 *  plant's --end-after and in a log). Zero-initialise. */
typedef struct {
  int64_t holder_id; /* the instance taken from (0: none yet) */
  int64_t seen;      /* when its last message came (the caller's clock) */
} firas_holder_t;

/** The holder's silence (wall time) after which another instance takes
 *  over: four of its senders' republications (every 250 ms: EXEC_TASK,
 *  ACTION, ACTION_STATUS, MISSION_STATUS). */
#define FIRAS_HOLDER_SILENT_NS 1000000000LL

/**
 * Whether a message of instance_id (never 0), arriving at time now (any
 * clock; silent in its unit), is to be taken: 1 if h holds none (the first
 * valid sender takes it), or instance_id holds it, or the holder has sent
 * nothing for `silent` (a takeover: *took_over, if not NULL, is set to 1);
 * h is then updated. 0 (h unchanged): another instance while the holder is
 * live, or instance_id 0. Never races a live holder. Does not allocate.
 */
int firas_holder_take(firas_holder_t *h, int64_t instance_id, int64_t now, int64_t silent,
                      int *took_over);

#ifdef __cplusplus
}
#endif
#endif
