/* The execution process's logic without a bus (execution/exec.h): the
 * allocation-free ARM_STATE decoder, message checks, task handling, the
 * IDLE/MOVING/REACHED/STALLED/FAULT machine, no allocation per state.
 * Linked with --wrap=malloc/calloc/realloc to count allocations. */
#include <check.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "exec.h"
#include "firas_arm_state_t.h"

static int g_count_allocs;
static long g_allocs;
void *__real_malloc(size_t n);
void *__real_calloc(size_t a, size_t b);
void *__real_realloc(void *p, size_t n);
void *__wrap_malloc(size_t n)
{
  g_allocs += g_count_allocs;
  return __real_malloc(n);
}
void *__wrap_calloc(size_t a, size_t b)
{
  g_allocs += g_count_allocs;
  return __real_calloc(a, b);
}
void *__wrap_realloc(void *p, size_t n)
{
  g_allocs += g_count_allocs;
  return __real_realloc(p, n);
}

static firas_scenario_t sc;
static firas_model_t *model;
static exec_node_t *node;

static void setup(void)
{
  char path[512], err[FIRAS_ERR_LEN];
  snprintf(path, sizeof path, "%s/theta4.json", FIRAS_SCENARIO_DIR);
  ck_assert_int_eq(firas_scenario_load(path, &sc, err, sizeof err), FIRAS_OK);
  ck_assert_int_eq(firas_model_create(&sc, &model), FIRAS_OK);
  firas_control_options_t o = firas_control_options_from_scenario(&sc);
  ck_assert_int_eq(exec_node_create(model, &o, 10, NULL, &node), FIRAS_OK);
}

static void teardown(void)
{
  exec_node_destroy(node);
  firas_model_destroy(model);
  node = NULL;
  model = NULL;
}

static exec_arm_state_t state_at(int64_t tick)
{
  exec_arm_state_t s;
  memset(&s, 0, sizeof s);
  s.tick = tick;
  s.utime = tick * 1000;
  s.num_joints = sc.num_joints;
  for (int j = 0; j < sc.num_joints; j++)
    s.q[j] = sc.q0[j];
  return s;
}

static firas_exec_task_t task(int64_t id)
{
  firas_exec_task_t t;
  memset(&t, 0, sizeof t);
  t.task_id = id;
  memcpy(t.goal, sc.plan[0].goal, sizeof t.goal);
  memcpy(t.kp, sc.control.kp, sizeof t.kp);
  t.xi1 = sc.control.xi1;
  t.xi2 = sc.control.xi2;
  t.tolerance = 0.005;
  t.rest_speed = 0.01;
  t.stall_time_s = 0.5;
  return t;
}

static int64_t dropped(void) { return exec_node_status(node)->messages_dropped; }

START_TEST(decoder_matches_lcm_gen)
{
  double q[4] = {0.1, -0.2, 0.3, 1e300}, qd[4] = {1, 2, 3, 4},
         tau[4] = {-1, -2, -3, NAN};
  firas_arm_state_t m = {123456, 789, 4, q, qd, tau, 3, 11, 22, 33};
  unsigned char buf[1024];
  int len = firas_arm_state_t_encode(buf, 0, sizeof buf, &m);
  ck_assert_int_gt(len, 0);
  exec_arm_state_t s;
  g_allocs = 0;
  g_count_allocs = 1;
  int rc = exec_decode_arm_state(buf, len, &s);
  g_count_allocs = 0;
  ck_assert_int_eq(rc, 0);
  ck_assert_int_eq(g_allocs, 0);
  ck_assert_int_eq(s.utime, 123456);
  ck_assert_int_eq(s.tick, 789);
  ck_assert_int_eq(s.num_joints, 4);
  for (int j = 0; j < 3; j++) {
    ck_assert_double_eq(s.q[j], q[j]);
    ck_assert_double_eq(s.qd[j], qd[j]);
    ck_assert_double_eq(s.tau[j], tau[j]);
  }
  ck_assert(isnan(s.tau[3]));
  ck_assert_int_eq(s.faults, 3);
  ck_assert_int_eq(s.commands_applied, 11);
  ck_assert_int_eq(s.commands_dropped, 22);
  ck_assert_int_eq(s.deadline_misses, 33);
  /* truncated anywhere: rejected */
  for (int l = 0; l < len; l++)
    ck_assert_int_eq(exec_decode_arm_state(buf, l, &s), -1);
  /* another type: fingerprint mismatch */
  firas_exec_task_t t;
  memset(&t, 0, sizeof t);
  int tl = firas_exec_task_t_encode(buf, 0, sizeof buf, &t);
  ck_assert_int_eq(exec_decode_arm_state(buf, tl, &s), -1);
  /* too many joints for fixed storage */
  double big[40] = {0};
  firas_arm_state_t m2 = {1, 1, 40, big, big, big, 0, 0, 0, 0};
  len = firas_arm_state_t_encode(buf, 0, sizeof buf, &m2);
  ck_assert_int_eq(exec_decode_arm_state(buf, len, &s), -2);
}
END_TEST

START_TEST(silent_before_a_task_then_answers_every_state)
{
  setup();
  for (int k = 0; k < 25; k++) {
    exec_arm_state_t s = state_at(0); /* a waiting lockstep plant repeats */
    s.faults = FIRAS_ARM_STATE_T_FAULT_WAITING;
    int out = exec_on_state(node, 0, &s);
    ck_assert_int_eq(out & EXEC_SEND_COMMAND, 0);
    if (out & EXEC_SEND_STATUS)
      ck_assert_int_eq(exec_node_status(node)->state, FIRAS_EXEC_STATUS_T_IDLE);
  }
  firas_exec_task_t t = task(1);
  ck_assert_int_eq(exec_on_task(node, &t), 0);
  ck_assert_int_eq(exec_on_task(node, &t), 1); /* repeat: no-op */
  for (int k = 0; k < 30; k++) {
    exec_arm_state_t s = state_at(k);
    if (k == 0)
      s.faults = FIRAS_ARM_STATE_T_FAULT_WAITING;
    int out = exec_on_state(node, 0, &s);
    ck_assert(out & EXEC_SEND_COMMAND);
    const firas_arm_command_t *c = exec_node_command(node);
    ck_assert_int_eq(c->tick, k);
    ck_assert_int_eq(c->utime, k * 1000);
    ck_assert_int_eq(c->task_id, 1);
    ck_assert_int_eq(c->num_joints, sc.num_joints);
    for (int j = 0; j < sc.num_joints; j++)
      ck_assert(fabs(c->tau[j]) <= sc.joints[j].effort);
    if (k == 0) { /* task change: status at once, MOVING (WAITING is no fault) */
      ck_assert(out & EXEC_SEND_STATUS);
      ck_assert_int_eq(exec_node_status(node)->state, FIRAS_EXEC_STATUS_T_MOVING);
      ck_assert_int_eq(exec_node_status(node)->task_id, 1);
    }
  }
  /* the same tick again (a lockstep plant resending): answered again */
  exec_arm_state_t s = state_at(29);
  ck_assert(exec_on_state(node, 0, &s) & EXEC_SEND_COMMAND);
  ck_assert_int_eq(dropped(), 0);
  teardown();
}
END_TEST

START_TEST(bad_states_dropped_and_counted)
{
  setup();
  firas_exec_task_t t = task(1);
  exec_on_task(node, &t);
  exec_arm_state_t s = state_at(10);
  ck_assert(exec_on_state(node, 0, &s) & EXEC_SEND_COMMAND);
  int64_t d = 0;
#define EXPECT_DROP(expr)                                                    \
  do {                                                                       \
    ck_assert_int_eq((expr) & EXEC_SEND_COMMAND, 0);                         \
    ck_assert_int_eq(dropped(), ++d);                                        \
  } while (0)
#define EXPECT_TASK_DROP(expr)                                               \
  do {                                                                       \
    ck_assert_int_eq((expr), -1);                                            \
    ck_assert_int_eq(dropped(), ++d);                                        \
  } while (0)
  s = state_at(11);
  s.num_joints = 3;
  EXPECT_DROP(exec_on_state(node, 0, &s));
  s = state_at(11);
  s.num_joints = 40;
  EXPECT_DROP(exec_on_state(node, -2, &s));
  EXPECT_DROP(exec_on_state(node, -1, &s));
  s = state_at(11);
  s.q[1] = NAN;
  EXPECT_DROP(exec_on_state(node, 0, &s));
  s = state_at(11);
  s.qd[3] = INFINITY;
  EXPECT_DROP(exec_on_state(node, 0, &s));
  s = state_at(11);
  s.tau[0] = NAN;
  EXPECT_DROP(exec_on_state(node, 0, &s));
  s = state_at(9); /* tick going backwards */
  EXPECT_DROP(exec_on_state(node, 0, &s));
  s = state_at(11);
  s.utime = 9000; /* utime going backwards */
  EXPECT_DROP(exec_on_state(node, 0, &s));
  s = state_at(-1);
  EXPECT_DROP(exec_on_state(node, 0, &s));
  /* the next good state is answered */
  s = state_at(11);
  ck_assert(exec_on_state(node, 0, &s) & EXEC_SEND_COMMAND);
  ck_assert_int_eq(exec_node_command(node)->tick, 11);

  /* bad tasks */
  firas_exec_task_t b = task(5);
  b.kp[1] = -1;
  EXPECT_TASK_DROP(exec_on_task(node, &b));
  b = task(5);
  b.xi2 = NAN;
  EXPECT_TASK_DROP(exec_on_task(node, &b));
  b = task(5);
  b.goal[2] = INFINITY;
  EXPECT_TASK_DROP(exec_on_task(node, &b));
  b = task(5);
  b.tolerance = 0;
  EXPECT_TASK_DROP(exec_on_task(node, &b));
  b = task(5);
  b.rest_speed = -1;
  EXPECT_TASK_DROP(exec_on_task(node, &b));
  b = task(5);
  b.stall_time_s = 0;
  EXPECT_TASK_DROP(exec_on_task(node, &b));
  b = task(0);
  EXPECT_TASK_DROP(exec_on_task(node, &b));
  b = task(3);
  ck_assert_int_eq(exec_on_task(node, &b), 0);
  b = task(2); /* backwards */
  EXPECT_TASK_DROP(exec_on_task(node, &b));
  /* task 3 replaced task 1 at the next state */
  s = state_at(12);
  ck_assert(exec_on_state(node, 0, &s) & EXEC_SEND_STATUS);
  ck_assert_int_eq(exec_node_command(node)->task_id, 3);
  ck_assert_int_eq(exec_node_status(node)->messages_dropped, d);
  exec_on_bad_message(node, "EXEC_TASK", "test");
  ck_assert_int_eq(dropped(), d + 1);
  teardown();
}
END_TEST

/* Tool position at sc.q0. */
static void tool_at_q0(double x[3])
{
  firas_data_t *data;
  firas_data_create(model, &data);
  firas_fk(model, data, sc.q0);
  firas_tool(model, data, x, NULL);
  firas_data_destroy(data);
}

START_TEST(reached_with_hysteresis)
{
  setup();
  firas_exec_task_t t = task(1);
  tool_at_q0(t.goal);
  exec_on_task(node, &t);
  exec_arm_state_t s = state_at(0);
  exec_on_state(node, 0, &s);
  ck_assert_int_eq(exec_node_status(node)->state, FIRAS_EXEC_STATUS_T_REACHED);
  ck_assert_double_eq_tol(exec_node_status(node)->distance, 0, 1e-12);
  /* 1.2 tolerance away: still REACHED (hysteresis) */
  t = task(2);
  tool_at_q0(t.goal);
  t.goal[0] += 1.2 * t.tolerance;
  exec_on_task(node, &t);
  s = state_at(1);
  exec_on_state(node, 0, &s); /* new task: MOVING first, then judged */
  ck_assert_int_eq(exec_node_status(node)->state, FIRAS_EXEC_STATUS_T_MOVING);
  t = task(3);
  tool_at_q0(t.goal);
  exec_on_task(node, &t);
  s = state_at(2);
  exec_on_state(node, 0, &s);
  ck_assert_int_eq(exec_node_status(node)->state, FIRAS_EXEC_STATUS_T_REACHED);
  /* moving fast at the goal: MOVING */
  s = state_at(3);
  for (int j = 0; j < sc.num_joints; j++)
    s.qd[j] = 0.5;
  int out = exec_on_state(node, 0, &s);
  ck_assert(out & EXEC_SEND_STATUS); /* change: published at once */
  ck_assert_int_eq(exec_node_status(node)->state, FIRAS_EXEC_STATUS_T_MOVING);
  teardown();
}
END_TEST

START_TEST(stalled_after_grace_and_stall_time)
{
  setup();
  firas_exec_task_t t = task(1);
  t.goal[0] = 5; /* unreachable: stays where the test says */
  exec_on_task(node, &t);
  const int64_t stall_ticks =
      (int64_t)((EXEC_STALL_GRACE_S + t.stall_time_s) * 1000);
  int64_t stalled_at = -1;
  for (int64_t k = 0; k < 2000 && stalled_at < 0; k++) {
    exec_arm_state_t s = state_at(k); /* at rest every tick */
    exec_on_state(node, 0, &s);
    if (exec_node_status(node)->state == FIRAS_EXEC_STATUS_T_STALLED)
      stalled_at = k;
  }
  /* not at t = 0: after the grace period plus stall_time_s of sim time */
  ck_assert_int_eq(stalled_at, stall_ticks);
  /* moving again: MOVING; slow again: STALLED only after stall_time_s */
  exec_arm_state_t s = state_at(stalled_at + 1);
  for (int j = 0; j < sc.num_joints; j++)
    s.qd[j] = 0.5;
  exec_on_state(node, 0, &s);
  ck_assert_int_eq(exec_node_status(node)->state, FIRAS_EXEC_STATUS_T_MOVING);
  int64_t k0 = stalled_at + 1, k = k0;
  do {
    s = state_at(++k);
    exec_on_state(node, 0, &s);
  } while (exec_node_status(node)->state != FIRAS_EXEC_STATUS_T_STALLED &&
           k < k0 + 5000);
  ck_assert_int_eq(k - k0, (int64_t)(t.stall_time_s * 1000));
  teardown();
}
END_TEST

START_TEST(fault_while_plant_flags_it)
{
  setup();
  firas_exec_task_t t = task(1);
  exec_on_task(node, &t);
  exec_arm_state_t s = state_at(0);
  exec_on_state(node, 0, &s);
  s = state_at(1);
  s.faults = FIRAS_ARM_STATE_T_FAULT_WATCHDOG;
  int out = exec_on_state(node, 0, &s);
  ck_assert(out & EXEC_SEND_COMMAND); /* commands let the plant resume */
  ck_assert(out & EXEC_SEND_STATUS);
  ck_assert_int_eq(exec_node_status(node)->state, FIRAS_EXEC_STATUS_T_FAULT);
  /* a long fault at rest is no stall */
  for (int k = 2; k < 2000; k++) {
    s = state_at(k);
    s.faults = FIRAS_ARM_STATE_T_FAULT_WATCHDOG;
    exec_on_state(node, 0, &s);
    ck_assert_int_eq(exec_node_status(node)->state, FIRAS_EXEC_STATUS_T_FAULT);
  }
  s = state_at(2000);
  exec_on_state(node, 0, &s);
  ck_assert_int_eq(exec_node_status(node)->state, FIRAS_EXEC_STATUS_T_MOVING);
  teardown();
}
END_TEST

START_TEST(status_every_n_states)
{
  setup();
  firas_exec_task_t t = task(1);
  t.goal[0] = 5;
  exec_on_task(node, &t);
  int nstatus = 0;
  for (int k = 0; k < 100; k++) {
    exec_arm_state_t s = state_at(k);
    for (int j = 0; j < sc.num_joints; j++)
      s.qd[j] = 0.5; /* keeps MOVING */
    if (exec_on_state(node, 0, &s) & EXEC_SEND_STATUS)
      nstatus++;
  }
  ck_assert_int_eq(nstatus, 11); /* 10 periodic + the task change */
  teardown();
}
END_TEST

START_TEST(no_allocation_per_state)
{
  setup();
  firas_exec_task_t t = task(1);
  exec_on_task(node, &t);
  exec_arm_state_t s = state_at(0);
  exec_on_state(node, 0, &s);
  g_allocs = 0;
  g_count_allocs = 1;
  for (int k = 1; k < 500; k++) {
    s = state_at(k);
    s.q[0] += 1e-4 * k;
    exec_on_state(node, 0, &s);
  }
  g_count_allocs = 0;
  ck_assert_int_eq(g_allocs, 0);
  teardown();
}
END_TEST

int main(void)
{
  Suite *s = suite_create("exec");
  TCase *tc = tcase_create("node");
  tcase_add_test(tc, decoder_matches_lcm_gen);
  tcase_add_test(tc, silent_before_a_task_then_answers_every_state);
  tcase_add_test(tc, bad_states_dropped_and_counted);
  tcase_add_test(tc, reached_with_hysteresis);
  tcase_add_test(tc, stalled_after_grace_and_stall_time);
  tcase_add_test(tc, fault_while_plant_flags_it);
  tcase_add_test(tc, status_every_n_states);
  tcase_add_test(tc, no_allocation_per_state);
  suite_add_tcase(s, tc);
  SRunner *sr = srunner_create(s);
  srunner_run_all(sr, CK_NORMAL);
  int failed = srunner_ntests_failed(sr);
  srunner_free(sr);
  return failed ? 1 : 0;
}
