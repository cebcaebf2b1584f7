/* Judges the log a `./firas run` left behind, from what crossed the bus:
 * the file reads to its last byte (no torn event), every tick from 0 to
 * the last is there with its command, the execution reported on the task.
 * usage: test_ux_log SCENARIO RUN.lcmlog done|interrupted
 *   done         the plan ran to its end: every op's task ends REACHED
 *   interrupted  stopped mid-run: the last status is not REACHED for the
 *                last op (it really was mid-run), the log still complete */
#include "check_main.h"
#include <lcm/eventlog.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "firas/log.h"
#include "firas/metrics.h"
#include "run_fixture.h"

static const char *scenario_path, *log_path;
static int interrupted;
RUN_FIXTURE_DEFINE(1)

/* The recorder was stopped cleanly: reading event after event ends exactly
 * at the end of the file (a torn last event would stop the reader early). */
START_TEST(file_reads_to_its_end)
{
  struct stat st;
  ck_assert_int_eq(stat(log_path, &st), 0);
  ck_assert_int_gt(st.st_size, 0);
  lcm_eventlog_t *el = lcm_eventlog_create(log_path, "r");
  ck_assert_ptr_nonnull(el);
  lcm_eventlog_event_t *ev;
  int n = 0;
  while ((ev = lcm_eventlog_read_next_event(el)) != NULL) {
    n++;
    lcm_eventlog_free_event(ev);
  }
  long end = ftell(el->f);
  lcm_eventlog_destroy(el);
  ck_assert_int_eq(n, lg->num_events);
  ck_assert_msg(end == (long)st.st_size, "the log's events end at byte %ld of %lld",
                end, (long long)st.st_size);
}
END_TEST

START_TEST(every_tick_and_its_command)
{
  ck_assert_int_gt(m.num_states, 500);
  ck_assert_int_eq(lg->num_undecoded, 0);
  ck_assert_int_eq(m.first_tick, 0);
  ck_assert_msg(m.tick_gaps == 0, "%d ticks missing from the log", m.tick_gaps);
  int hint = 0, missing = 0;
  for (int i = 0; i < lg->num_states; i++) {
    const firas_arm_state_t *s = &lg->states[i];
    if (s->faults & FIRAS_ARM_STATE_T_FAULT_WAITING)
      continue;
    if (!firas_log_command_for(lg, s->tick, &hint))
      missing++;
  }
  /* The last state or two may be sent after the controller stopped. */
  ck_assert_msg(missing <= 3, "%d states without their command in the log", missing);
}
END_TEST

START_TEST(execution_reported_the_task)
{
  ck_assert_int_ge(lg->num_tasks, 1);
  ck_assert_int_gt(lg->num_statuses, 10);
  const firas_exec_status_t *last = &lg->statuses[lg->num_statuses - 1];
  if (interrupted) {
    /* Stopped mid-run: the plan was not over. */
    ck_assert_msg(!(last->task_id == sc.num_ops && last->state == FIRAS_EXEC_STATUS_T_REACHED),
                  "the run was over before the interrupt (task %lld REACHED)",
                  (long long)last->task_id);
  } else {
    ck_assert_int_eq(last->task_id, sc.num_ops);
    ck_assert_int_eq(last->state, FIRAS_EXEC_STATUS_T_REACHED);
  }
}
END_TEST

int firas_test_args(int argc, char **argv, const char **only_case)
{
  (void)only_case;
  if (argc != 4 || (strcmp(argv[3], "done") && strcmp(argv[3], "interrupted"))) {
    fprintf(stderr, "usage: test_ux_log SCENARIO RUN.lcmlog done|interrupted\n");
    return 2;
  }
  scenario_path = argv[1];
  log_path = argv[2];
  interrupted = !strcmp(argv[3], "interrupted");
  return -1;
}

const firas_tcase_t firas_tcases[] = {
    {"ux_log", "from_log", 60, setup, teardown,
     {FIRAS_TEST(file_reads_to_its_end), FIRAS_TEST(every_tick_and_its_command),
      FIRAS_TEST(execution_reported_the_task)}},
    {NULL}};
