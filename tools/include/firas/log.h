/**
 * @file log.h
 * @brief Reads an lcm-logger file of a firas run into decoded messages.
 *
 * Used by the summary tool and by the tests that judge a run from what
 * crossed the bus. Messages are kept in log order, per channel.
 */
#ifndef FIRAS_LOG_H
#define FIRAS_LOG_H

#include <stdint.h>

#include "firas/status.h"
#include "firas_arm_command_t.h"
#include "firas_arm_state_t.h"
#include "firas_exec_status_t.h"
#include "firas_exec_task_t.h"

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
  int num_events;    /**< every event in the file, any channel */
  int num_undecoded; /**< events on our channels that failed to decode */
} firas_log_t;

/**
 * Loads every firas message on the channels named with `prefix` (NULL or
 * "" for none). *out is owned by the caller (firas_log_destroy).
 * @return FIRAS_OK, FIRAS_ERR_IO (cannot open), FIRAS_ERR_NOMEM
 */
firas_status_t firas_log_load(const char *path, const char *prefix,
                              firas_log_t **out);
void firas_log_destroy(firas_log_t *log); /**< NULL is a no-op */

/** The task with this id (the last one logged), or NULL. */
const firas_exec_task_t *firas_log_task(const firas_log_t *log, int64_t task_id);

/**
 * The command answering state tick `tick` (the last one logged), or NULL.
 * Commands are searched from *hint (an index kept by the caller, may be NULL)
 * so that a scan in tick order stays linear.
 */
const firas_arm_command_t *firas_log_command_for(const firas_log_t *log,
                                                 int64_t tick, int *hint);

#ifdef __cplusplus
}
#endif
#endif
