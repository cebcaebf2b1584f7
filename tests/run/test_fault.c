/* Judges a run in which the execution process was killed and restarted,
 * from its lcm-logger file (receive times are the logger's wall clock).
 * usage: test_fault SCENARIO RUN.lcmlog WATCHDOG_MS */
#include "check_main.h"
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "firas/log.h"
#include "firas/metrics.h"
#include "run_fixture.h"

static const char *scenario_path, *log_path;
static double watchdog_ms;
static firas_scenario_t sc;
static firas_log_t *lg;
static firas_model_t *model;
static firas_data_t *data;
static int64_t kill_us, restart_us; /* last command before, first after the gap */

static const run_fixture_t fixture = {&sc, &lg, &model, &data, NULL};

static void setup(void)
{
  run_fixture_open(&fixture, scenario_path, log_path);
  int64_t widest = 0;
  for (int i = 1; i < lg->num_commands; i++) {
    int64_t gap = lg->command_wall_us[i] - lg->command_wall_us[i - 1];
    if (gap > widest) {
      widest = gap;
      kill_us = lg->command_wall_us[i - 1];
      restart_us = lg->command_wall_us[i];
    }
  }
  ck_assert_msg(widest > 200000, "no gap in the commands: was execution killed? (%lld us)",
                (long long)widest);
}

static void teardown(void) { run_fixture_close(&fixture); }

static double tool_speed(const firas_arm_state_t *s)
{
  const int n = s->num_joints;
  double x[3], J[3 * FIRAS_MAX_JOINTS], v2 = 0;
  firas_fk(model, data, s->q);
  firas_tool(model, data, x, J);
  for (int r = 0; r < 3; r++) {
    double v = 0;
    for (int c = 0; c < n; c++)
      v += J[r * n + c] * s->qd[c];
    v2 += v * v;
  }
  return sqrt(v2);
}

START_TEST(plant_brakes_within_watchdog_time)
{
  int first_fault = -1;
  for (int i = 0; i < lg->num_states; i++) {
    const firas_arm_state_t *s = &lg->states[i];
    int64_t t = lg->state_wall_us[i];
    if (t <= kill_us && !(s->faults & FIRAS_ARM_STATE_T_FAULT_WAITING))
      ck_assert_msg(!(s->faults & FIRAS_ARM_STATE_T_FAULT_WATCHDOG),
                    "watchdog fault before execution was killed (tick %lld)",
                    (long long)s->tick);
    if (t > kill_us && (s->faults & FIRAS_ARM_STATE_T_FAULT_WATCHDOG)) {
      first_fault = i;
      break;
    }
  }
  ck_assert_msg(first_fault >= 0, "the plant never flagged the watchdog");
  double reaction_ms = (double)(lg->state_wall_us[first_fault] - kill_us) * 1e-3;
  /* The flag is raised at the watchdog time; a few ms for scheduling and
   * the logger's own receive time on a loaded 2-core machine. */
  ck_assert_msg(reaction_ms <= watchdog_ms + 15.0,
                "braking flagged %.1f ms after the last command (watchdog %.0f ms)",
                reaction_ms, watchdog_ms);
  printf("braking flagged %.1f ms after the last command\n", reaction_ms);
}
END_TEST

START_TEST(plant_keeps_publishing_and_holds_the_arm)
{
  int in_gap = 0;
  const firas_arm_state_t *last = NULL;
  for (int i = 0; i < lg->num_states; i++) {
    int64_t t = lg->state_wall_us[i];
    if (t > kill_us + 1000 * (int64_t)watchdog_ms + 20000 && t < restart_us) {
      in_gap++;
      last = &lg->states[i];
      ck_assert(last->faults & FIRAS_ARM_STATE_T_FAULT_WATCHDOG);
      for (int j = 0; j < last->num_joints; j++)
        ck_assert(fabs(last->tau[j]) <= sc.joints[j].effort);
    }
  }
  double gap_s = (double)(restart_us - kill_us) * 1e-6;
  ck_assert_msg(in_gap > 0.5 * gap_s / sc.sim.dt_s - 50,
                "only %d states while braking for %.2f s", in_gap, gap_s);
  ck_assert_msg(tool_speed(last) < 0.01, "arm not held: tool at %.4f m/s when control resumed",
                tool_speed(last));
}
END_TEST

START_TEST(restarted_execution_resumes_to_the_goal)
{
  int resumed = 0;
  for (int i = 0; i < lg->num_states; i++)
    if (lg->state_wall_us[i] > restart_us && lg->states[i].faults == 0)
      resumed = 1;
  ck_assert_msg(resumed, "the watchdog flag never cleared after the restart");
  static firas_run_metrics_t m;
  ck_assert_int_eq(firas_run_metrics(&sc, model, data, lg, &m), FIRAS_OK);
  ck_assert_int_ge(m.num_tasks, 1);
  const firas_task_metrics_t *t = &m.tasks[m.num_tasks - 1];
  ck_assert_msg(t->final_distance <= sc.plan[sc.num_ops - 1].tolerance,
                "ended %.2f mm from the goal", 1e3 * t->final_distance);
}
END_TEST

int firas_test_args(int argc, char **argv, const char **only_case)
{
  (void)only_case;
  if (argc != 4) {
    fprintf(stderr, "usage: test_fault SCENARIO RUN.lcmlog WATCHDOG_MS\n");
    return 2;
  }
  scenario_path = argv[1];
  log_path = argv[2];
  watchdog_ms = atof(argv[3]);
  return -1;
}

const firas_tcase_t firas_tcases[] = {
    {"fault", "kill_execution", 0, setup, teardown,
     {FIRAS_TEST(plant_brakes_within_watchdog_time),
      FIRAS_TEST(plant_keeps_publishing_and_holds_the_arm),
      FIRAS_TEST(restarted_execution_resumes_to_the_goal)}},
    {NULL}};
