/* Judges a run in which the strategic level was killed mid-action and
 * restarted, from its lcm-logger file (receive times are the logger's wall
 * clock, us since the epoch, as are the kill and restart times given).
 * usage: test_strategic_fault SCENARIO RUN.lcmlog KILL_US RESTART_US */
#include "check_main.h"
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "firas/log.h"
#include "firas/metrics.h"
#include "run_fixture.h"

static const char *scenario_path, *log_path;
static int64_t kill_us, restart_us;
RUN_FIXTURE_DEFINE(0)

/* Highest task_id commanded up to wall time t (us). */
static int64_t last_task_before(int64_t t)
{
  int64_t id = 0;
  for (int i = 0; i < lg->num_commands && lg->command_wall_us[i] <= t; i++)
    if (lg->commands[i].task_id > id)
      id = lg->commands[i].task_id;
  return id;
}

START_TEST(execution_kept_the_arm_while_strategic_was_dead)
{
  int started = 0, during = 0;
  for (int i = 0; i < lg->num_states; i++) {
    const firas_arm_state_t *s = &lg->states[i];
    started |= !(s->faults & FIRAS_ARM_STATE_T_FAULT_WAITING);
    if (started)
      ck_assert_msg(!(s->faults & FIRAS_ARM_STATE_T_FAULT_WATCHDOG),
                    "the plant braked at tick %lld", (long long)s->tick);
  }
  /* every command in the gap carries the task in force at the kill */
  int64_t held = last_task_before(kill_us);
  ck_assert_int_gt(held, 0);
  for (int i = 0; i < lg->num_commands; i++) {
    int64_t t = lg->command_wall_us[i];
    if (t > kill_us + 50000 && t < restart_us) {
      during++;
      ck_assert_int_eq(lg->commands[i].task_id, held);
    }
  }
  ck_assert_msg(during > 300, "only %d commands while strategic was dead", during);
}
END_TEST

START_TEST(restarted_strategic_took_over_without_a_jump)
{
  int64_t before = last_task_before(restart_us);
  int first = -1;
  for (int i = 0; i < lg->num_commands && first < 0; i++)
    if (lg->command_wall_us[i] > restart_us && lg->commands[i].task_id != before)
      first = i;
  /* task ids are per strategic instance: the restarted one's start over
   * (tests/run/bind_judge.c takeover checks the instance id itself) */
  ck_assert_msg(first > 100, "no command with a task of the restarted strategic "
                "level (another than %lld)", (long long)before);
  /* the torque step at the hand-over against the steps just before it */
  const int n = sc.num_joints;
  for (int j = 0; j < n; j++) {
    double step = fabs(lg->commands[first].tau[j] - lg->commands[first - 1].tau[j]);
    double usual = 0;
    for (int i = first - 100; i < first; i++)
      usual = fmax(usual, fabs(lg->commands[i].tau[j] - lg->commands[i - 1].tau[j]));
    ck_assert_msg(step <= 3 * usual + 1e-3 * sc.joints[j].effort,
                  "joint %d: torque step %.4g N.m at the hand-over (at most %.4g "
                  "in the 100 commands before)", j, step, usual);
  }
  printf("hand-over at command %d (task %lld after %lld)\n", first,
         (long long)lg->commands[first].task_id, (long long)before);
}
END_TEST

START_TEST(the_action_ended_at_its_goal)
{
  const firas_arm_state_t *s = &lg->states[lg->num_states - 1];
  double x[3];
  firas_fk(model, data, s->q);
  firas_tool(model, data, x, NULL);
  const double *g = sc.plan[sc.num_ops - 1].goal;
  double d = sqrt((x[0] - g[0]) * (x[0] - g[0]) + (x[1] - g[1]) * (x[1] - g[1]) +
                  (x[2] - g[2]) * (x[2] - g[2]));
  ck_assert_msg(d <= sc.plan[sc.num_ops - 1].tolerance, "ended %.2f mm from the goal",
                1e3 * d);
  for (int i = 0; i < lg->num_states; i++)
    ck_assert_int_eq(lg->states[i].num_contacts, 0);
}
END_TEST

int firas_test_args(int argc, char **argv, const char **only_case)
{
  (void)only_case;
  if (argc != 5) {
    fprintf(stderr, "usage: test_strategic_fault SCENARIO RUN.lcmlog KILL_US RESTART_US\n");
    return 2;
  }
  scenario_path = argv[1];
  log_path = argv[2];
  kill_us = atoll(argv[3]);
  restart_us = atoll(argv[4]);
  return -1;
}

const firas_tcase_t firas_tcases[] = {
    {"fault", "kill_strategic", 0, setup, teardown,
     {FIRAS_TEST(execution_kept_the_arm_while_strategic_was_dead),
      FIRAS_TEST(restarted_strategic_took_over_without_a_jump),
      FIRAS_TEST(the_action_ended_at_its_goal)}},
    {NULL}};
