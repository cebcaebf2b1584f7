/* firas-bench tasks and floor: the real-time measurements
 * (tools/bench_realtime.c). */
#ifndef FIRAS_TOOLS_BENCH_REALTIME_H
#define FIRAS_TOOLS_BENCH_REALTIME_H

#include "firas/proc.h"

/* tasks SCENARIO [PERIOD_MS [S]]: a[1] the scenario, a[2] the period
 * (100 ms), a[3] the duration (10 s). Publishes an EXEC_TASK of 10
 * objects every period on p's bus and prefix, hears EXEC_STATUS
 * meanwhile, and prints 'SENT STARTED OBJECTS PSPS' (STARTED: distinct
 * task ids of its own that execution reported running). FIRAS_OK when
 * every task was published. */
firas_status_t bench_tasks(const firas_proc_t *p, char **a, int n);

/* floor [S] [DT_MS]: the platform's floor under the plant's deadline
 * misses: with the plant's real-time set-up (firas_proc_realtime of p's
 * --rt-priority, default SCHED_FIFO 40, mlockall), a loop that only sleeps
 * to its next deadline every DT_MS (1) for S s (10), counting a miss as the
 * plant does (woken more than one period late; the deadline then
 * re-anchored). Prints 'MISSES TICKS WORST_US'. */
firas_status_t bench_floor(const firas_proc_t *p, char **a, int n);

#endif
