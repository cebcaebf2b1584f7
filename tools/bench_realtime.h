/* firas-bench tasks (tools/bench_tasks.c). */
#ifndef FIRAS_TOOLS_BENCH_TASKS_H
#define FIRAS_TOOLS_BENCH_TASKS_H

#include "firas/proc.h"

/* tasks SCENARIO [PERIOD_MS [S]]: a[1] the scenario, a[2] the period
 * (100 ms), a[3] the duration (10 s). Publishes an EXEC_TASK of 10
 * objects every period on p's bus and prefix, hears EXEC_STATUS
 * meanwhile, and prints 'SENT STARTED OBJECTS PSPS' (STARTED: distinct
 * task ids of its own that execution reported running). FIRAS_OK when
 * every task was published. */
firas_status_t bench_tasks(const firas_proc_t *p, char **a, int n);

#endif
