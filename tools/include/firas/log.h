/**
 * @file log.h
 * @brief Reads an lcm-logger file of a firas run into decoded messages.
 *
 * Used by the summary tool and by the tests that judge a run from what
 * crossed the bus. Messages are kept in log order, per channel, decoded by
 * lcm-gen's decoders (which allocate each message's arrays while the log
 * loads). A loaded log is plain data owned by the caller; the functions
 * that read it allocate nothing and return pointers into it, valid until
 * firas_log_destroy().
 */
#ifndef FIRAS_LOG_H
#define FIRAS_LOG_H

#include <stdint.h>

#include "firas/status.h"
#include "firas_action_status_t.h"
#include "firas_action_t.h"
#include "firas_arm_command_t.h"
#include "firas_arm_state_t.h"
#include "firas_exec_status_t.h"
#include "firas_exec_task_t.h"
#include "firas_objects_t.h"
#include "firas_world_t.h"
#include "firas_mission_status_t.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
  firas_arm_state_t *states;     int num_states;
  int64_t *state_wall_us;        /**< lcm-logger's receive time of each state, us */
  firas_arm_command_t *commands; int num_commands;
  int64_t *command_wall_us;      /**< receive time of each command, us */
  firas_exec_task_t *tasks;      int num_tasks;
  firas_exec_status_t *statuses; int num_statuses;
  firas_action_t *actions;       int num_actions;          /**< ACTION (decision) */
  int64_t *action_wall_us;       /**< receive time of each action, us */
  firas_action_status_t *action_statuses; int num_action_statuses; /**< ACTION_STATUS (strategic) */
  firas_objects_t *objects;      int num_objects_msgs;     /**< OBJECTS (plant: true poses) */
  firas_world_t *worlds;         int num_worlds;           /**< WORLD (decision) */
  int64_t *action_status_wall_us;/**< receive time of each, us */
  firas_mission_status_t *mission_statuses; int num_mission_statuses; /**< MISSION_STATUS (decision) */
  int64_t *mission_status_wall_us; /**< receive time of each, us */
  char *scenario_json;  /**< the scenario's text of the last SCENARIO message
                             (NUL-terminated), NULL if there is none */
  char *scenario_path;  /**< the file it was read from, as published; NULL likewise */
  int num_events;    /**< every event in the file, any channel */
  int num_undecoded; /**< events on our channels that failed to decode */
  int num_foreign;   /**< ARM_STATEs of another plant while the one followed
                          was alive (a replayed log's), and ARM_COMMANDs of
                          another run or of a controller that never held
                          the arm, upper levels' messages of another run,
                          and MISSION_STATUSes of another run or
                          decision instance: left out of states / commands
                          / mission_statuses (see firas_log_load) */
} firas_log_t;

/**
 * Whether path can be an LCM log: a regular file, empty or starting with
 * LCM's event marker. Reads 4 bytes; does not allocate.
 * @param why      receives one line on failure (may be NULL)
 * @return FIRAS_OK; FIRAS_ERR_IO (cannot be read, not a regular file, not
 *         an LCM log); FIRAS_ERR_INVALID_ARG (NULL path)
 */
firas_status_t firas_log_check(const char *path, char *why, size_t why_len);

/**
 * Loads every firas message on the channels named with `prefix` (NULL or
 * "" for none): ARM_STATE, ARM_COMMAND, EXEC_TASK, EXEC_STATUS, ACTION,
 * ACTION_STATUS, MISSION_STATUS, OBJECTS, WORLD and SCENARIO. Allocates the whole log.
 * @param path  an lcm-logger file
 * @param out   receives the log, owned by the caller (firas_log_destroy);
 *              NULL on error
 * @return FIRAS_OK; FIRAS_ERR_INVALID_ARG (NULL path or out, a prefix too
 *         long for a channel name); FIRAS_ERR_IO (cannot open, or not a
 *         log: firas_log_check says why);
 *         FIRAS_ERR_NOMEM. A message that does not decode is counted in
 *         num_undecoded, not an error.
 * The arm's traffic is the run's own only: the plant of the first
 * ARM_STATE is followed, one of another run id only if its first state in
 * the log came after the followed one's last (a restarted plant: the log
 * is read twice, so this is known, where a live receiver must guess it
 * from 200 ms of silence; a replayed log's states interleave with the live
 * plant's and are never followed, however long the live one paused),
 * and ARM_COMMANDs of that run from a controller some state names as the
 * holder (all of the run's if none does); the rest (a replayed log's, an
 * intruder's, a refused controller's) is counted in num_foreign.
 * EXEC_TASK, EXEC_STATUS, ACTION and ACTION_STATUS of another run_id than
 * the followed plant's (0 kept: the sender had heard none) likewise, and
 * EXEC_TASKs and ACTIONs of an instance that no EXEC_STATUS or
 * ACTION_STATUS of the run names as its holder (task_holder_id,
 * action_holder_id; all kept if none names one): a replayed log's first
 * ACTIONs name no run, and are its decision's, not the run's.
 * MISSION_STATUS likewise (the run's verdict): only those of the run
 * followed and of one decision instance (the first, another only after
 * 1 s of its silence in the logger's time, FIRAS_HOLDER_SILENT_NS), as the
 * plant's --end-after; those of a decision of no run yet (run_id 0) only
 * while no decision of the run was heard (mission_of_the_run, log.c).
 */
firas_status_t firas_log_load(const char *path, const char *prefix,
                              firas_log_t **out);

/** Frees the log and every message in it. NULL is a no-op. */
void firas_log_destroy(firas_log_t *log);

/** The task with this id (the last one logged), or NULL. log must not be NULL. */
const firas_exec_task_t *firas_log_task(const firas_log_t *log, int64_t task_id);

/** The action with this id (the last one logged: ACTION is republished), or
 *  NULL. log must not be NULL. */
const firas_action_t *firas_log_action(const firas_log_t *log, int64_t action_id);

/** The mission's last word: the MISSION_STATUS with the highest sequence
 *  (a restarted decision goes on counting from its journal), the last
 *  logged among equals; NULL if the log has none. log must not be NULL. */
const firas_mission_status_t *firas_log_mission(const firas_log_t *log);

/**
 * The command answering state tick `tick` (the last one logged), or NULL.
 * Commands are searched from *hint (an index kept by the caller, may be NULL)
 * so that a scan in tick order stays linear. log must not be NULL.
 */
const firas_arm_command_t *firas_log_command_for(const firas_log_t *log,
                                                 int64_t tick, int *hint);

/**
 * 1 if state k has the tick of state k - 1 (the waiting state 0, republished
 * until control starts: a run's states count it once), else 0 (also for k
 * out of range). log must not be NULL.
 */
int firas_log_state_repeats(const firas_log_t *log, int k);

#ifdef __cplusplus
}
#endif
#endif
