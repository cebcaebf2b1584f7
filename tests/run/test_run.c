/* Judges a whole run from its lcm-logger file: what crossed the bus,
 * evaluated with the model. Usage: test_run SCENARIO RUN.lcmlog
 * [--energy-tol J] [--expect-limit JOINT] (see energy_never_increases and
 * joints_strictly_inside_limits). */
#include "check_main.h"
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "firas/log.h"
#include "firas/metrics.h"
#include "run_fixture.h"

static const char *scenario_path, *log_path;
static double energy_tol = -1;
static const char *expect_limit;
static firas_scenario_t sc;
static firas_log_t *lg;
static firas_model_t *model;
static firas_data_t *data;
static firas_run_metrics_t m;

static const run_fixture_t fixture = {&sc, &lg, &model, &data, &m};

static void setup(void) { run_fixture_open(&fixture, scenario_path, log_path); }
static void teardown(void) { run_fixture_close(&fixture); }

START_TEST(log_is_complete)
{
  ck_assert_int_gt(m.num_states, 100);
  ck_assert_int_eq(lg->num_undecoded, 0);
  ck_assert_int_eq(m.first_tick, 0);
  ck_assert_msg(m.tick_gaps == 0, "%d ticks missing from the log", m.tick_gaps);
  /* One command per state, except the last state(s) before shutdown. */
  ck_assert_int_ge(lg->num_commands, m.num_states - 5);
}
END_TEST

START_TEST(every_goal_reached_and_at_rest)
{
  /* With strategic (ACTION_STATUS in the log): per op, over its tasks;
   * else one task per op. The figures are the same, from ARM_STATE. */
  int n = m.num_ops > 0 ? m.num_ops : m.num_tasks;
  ck_assert_int_eq(n, sc.num_ops);
  for (int i = 0; i < n; i++) {
    const firas_task_metrics_t *t = m.num_ops > 0 ? &m.ops[i].fig : &m.tasks[i];
    const firas_plan_op_t *op = &sc.plan[i];
    if (m.num_ops > 0) {
      ck_assert_int_eq(m.ops[i].plan_op, i);
      ck_assert_int_eq(m.ops[i].last_status->state, FIRAS_ACTION_STATUS_T_STATE_DONE);
    }
    for (int k = 0; k < 3; k++)
      ck_assert_double_eq(t->goal[k], op->goal[k]);
    ck_assert_msg(t->final_distance <= op->tolerance,
                  "task %d ends %.2f mm from its goal (tolerance %.2f mm)", i,
                  1e3 * t->final_distance, 1e3 * op->tolerance);
    ck_assert_msg(t->final_speed <= op->rest_speed, "task %d: tool still moving at %.4f m/s",
                  i, t->final_speed);
    ck_assert_msg(t->time_to_tolerance_s >= 0 && t->time_to_tolerance_s <= op->timeout_s,
                  "task %d: reached after %.3f s (timeout %.3f s)", i,
                  t->time_to_tolerance_s, op->timeout_s);
  }
}
END_TEST

START_TEST(plant_saw_no_fault)
{
  ck_assert_int_eq(m.watchdog_ticks, 0);
  ck_assert_int_eq(m.commands_dropped, 0);
}
END_TEST

START_TEST(commands_finite_and_within_effort)
{
  for (int i = 0; i < lg->num_commands; i++) {
    const firas_arm_command_t *c = &lg->commands[i];
    ck_assert_int_eq(c->num_joints, sc.num_joints);
    for (int j = 0; j < c->num_joints; j++) {
      ck_assert(isfinite(c->tau[j]));
      ck_assert_double_le(fabs(c->tau[j]), sc.joints[j].effort);
    }
  }
  ck_assert_double_le(m.max_effort_ratio, 1.0);
}
END_TEST

/* Every joint strictly inside its limits on every tick; or, with
 * --expect-limit NAME (a run without the barrier), that joint on its stop. */
START_TEST(joints_strictly_inside_limits)
{
  for (int j = 0; j < sc.num_joints; j++) {
    double margin = INFINITY;
    for (int k = 0; k < lg->num_states; k++) {
      const double q = lg->states[k].q[j];
      margin = fmin(margin, fmin(q - sc.joints[j].lower, sc.joints[j].upper - q));
    }
    if (expect_limit && !strcmp(expect_limit, sc.joints[j].name))
      ck_assert_msg(margin <= 1e-3, "joint %s never reached its limit (margin %g)",
                    sc.joints[j].name, margin);
    else
      ck_assert_msg(margin > 0, "joint %s reached its limit (margin %g)",
                    sc.joints[j].name, margin);
  }
}
END_TEST

/* The plant's own collision detection is the judge of avoidance. */
START_TEST(no_contact_ever)
{
  ck_assert_msg(m.contact_ticks == 0,
                "%d states with link-object contacts (deepest %.2f mm)", m.contact_ticks,
                1e3 * m.max_penetration);
  if (sc.num_objects > 0)
    ck_assert_msg(m.min_distance > 0, "a link touched an object: true distance %.2f mm",
                  1e3 * m.min_distance);
}
END_TEST

/* Lyapunov: without saturation T + V_a never increases. Semi-implicit Euler
 * at dt is not exactly energy-consistent; the tolerance per tick is relative
 * to the run's starting energy. */
START_TEST(energy_never_increases)
{
  /* T + V_a is the Lyapunov function of the closed loop of paper section I;
   * obstacles and barriers add their potentials to it (checked on the
   * control law itself in tests/execution/test_control_field.c). */
  if (sc.num_objects > 0 || sc.control.eta_q > 0) {
    printf("energy: T + V_a alone is not the Lyapunov function with obstacles or barriers\n");
    return;
  }
  for (int i = 0; i < m.num_tasks; i++) {
    const firas_task_metrics_t *t = &m.tasks[i];
    double tol = energy_tol >= 0 ? energy_tol : 1e-6 * t->energy_start;
    ck_assert_msg(t->max_energy_rise <= tol,
                  "task %d: T + V_a rose by %.3g J in one tick (tolerance %.3g J, H0 %.3g J)",
                  i, t->max_energy_rise, tol, t->energy_start);
  }
}
END_TEST

int firas_test_args(int argc, char **argv, const char **only_case)
{
  (void)only_case;
  if (argc < 3) {
    fprintf(stderr, "usage: test_run SCENARIO RUN.lcmlog [--energy-tol J] [--expect-limit JOINT]\n");
    return 2;
  }
  scenario_path = argv[1];
  log_path = argv[2];
  for (int i = 3; i + 1 < argc; i += 2)
    if (!strcmp(argv[i], "--energy-tol"))
      energy_tol = atof(argv[i + 1]);
    else if (!strcmp(argv[i], "--expect-limit"))
      expect_limit = argv[i + 1];
    else {
      fprintf(stderr, "test_run: unknown option %s\n", argv[i]);
      return 2;
    }
  return -1;
}

const firas_tcase_t firas_tcases[] = {
    {"run", "from_log", 60, setup, teardown,
     {FIRAS_TEST(log_is_complete), FIRAS_TEST(every_goal_reached_and_at_rest),
      FIRAS_TEST(plant_saw_no_fault), FIRAS_TEST(commands_finite_and_within_effort),
      FIRAS_TEST(joints_strictly_inside_limits), FIRAS_TEST(no_contact_ever),
      FIRAS_TEST(energy_never_increases)}},
    {NULL}};
