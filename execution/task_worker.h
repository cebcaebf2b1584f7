/*
 * The thread that sets tasks up off the tick (exec.h's exec_task_prepare):
 * the bus's thread hands it each admitted EXEC_TASK and goes on answering
 * ARM_STATE; the worker converts and builds the field while ticks run, and
 * the bus's thread collects the result (exec_task_collect) at a state.
 * Internal to execution/ and its tests.
 *
 * The handoff is a mailbox of one message (a newer one replaces one not
 * yet started: the older could only have been current until the newer) and
 * a semaphore; neither side ever waits on a lock held by the other. The
 * thread is SCHED_OTHER at nice +10 whatever the process's policy, so a
 * set-up takes the CPU the ticks leave.
 */
#ifndef FIRAS_EXECUTION_TASK_WORKER_H
#define FIRAS_EXECUTION_TASK_WORKER_H

#include "exec.h"

typedef struct task_worker task_worker_t;

/* Starts the thread for `node` (borrowed, outlives the worker). Allocates.
 * Returns FIRAS_OK, FIRAS_ERR_INVALID_ARG (NULL), FIRAS_ERR_NOMEM (also:
 * the thread could not be started). */
firas_status_t task_worker_start(exec_node_t *node, task_worker_t **out);

/* Stops the thread (a set-up in progress finishes) and frees what it
 * holds. NULL is a no-op. */
void task_worker_stop(task_worker_t *w);

/* Hands over an admitted task (exec_task_admit returned
 * EXEC_TASK_PREPARE): `task` is a heap-allocated, decoded message that the
 * worker now owns (freed with firas_exec_task_t_destroy). Never blocks. */
void task_worker_submit(task_worker_t *w, firas_exec_task_t *task);

/* Number of tasks handed over whose set-up has not finished yet (the
 * result may still wait for exec_task_collect). Any thread. */
long task_worker_in_flight(const task_worker_t *w);

/* For the thread of exec_on_state, before each state: collects a finished
 * set-up (exec_task_collect). With `wait` (a lockstep plant waits for our
 * answer anyway) it first lets every task handed over finish, so a task
 * starts at the first state after it arrived, exactly as a set-up on the
 * bus's thread would; without, it never blocks. Returns the last
 * collect's result (EXEC_TASK_ACCEPTED when a task is to start). */
exec_task_result_t task_worker_collect(task_worker_t *w, int wait);

#endif
