/* The execution process's logic without a bus (execution/exec.h): the
 * message checks, task handling, the IDLE/MOVING/REACHED/STALLED/FAULT
 * machine, no allocation per state (the allocation-free ARM_STATE decoder
 * is the bus library's: tests/lcmtypes/test_bus.c).
 * Linked with --wrap=malloc/calloc/realloc to count allocations. */
#include "check_main.h"
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "exec.h"
#include "firas/task.h"
#include "firas_arm_state_t.h"

extern long alloc_counter; /* tests/alloc_counter.c (linked with --wrap) */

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
  ck_assert_int_eq(exec_node_create(model, &o, 10, getenv("EXEC_TEST_LOG") ? stderr : NULL, &node), FIRAS_OK);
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
  s.min_distance = 1e9;
  s.closest_link = s.closest_object = -1;
  for (int j = 0; j < sc.num_joints; j++)
    s.q[j] = sc.q0[j];
  return s;
}

static double g_rho_q[FIRAS_MAX_JOINTS];

/* A valid task without objects (the field's scalars filled). */
static firas_exec_task_t task(int64_t id)
{
  firas_exec_task_t t;
  memset(&t, 0, sizeof t);
  for (int j = 0; j < FIRAS_MAX_JOINTS; j++)
    g_rho_q[j] = 0.2;
  t.potential = FIRAS_EXEC_TASK_T_POTENTIAL_PAPER;
  t.approach_speed = 0.25;
  t.eta_q = 0.01;
  t.num_joints = sc.num_joints;
  t.rho_q = g_rho_q;
  t.task_id = id;
  t.instance_id = 0x5eed; /* one strategic instance (exec_task_t.lcm) */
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
  ck_assert_int_eq(exec_on_task(node, &t), EXEC_TASK_ACCEPTED);
  ck_assert_int_eq(exec_on_task(node, &t), EXEC_TASK_REPEAT);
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
  /* the same state again (a lockstep plant resending it, its command
   * lost): answered again with the same command, the law not stepped: a
   * task pending meanwhile starts only at the next new state */
  double tau29[FIRAS_MAX_JOINTS];
  memcpy(tau29, exec_node_command(node)->tau, sizeof(double) * sc.num_joints);
  firas_exec_task_t t2 = task(2);
  ck_assert_int_eq(exec_on_task(node, &t2), EXEC_TASK_ACCEPTED);
  exec_arm_state_t s = state_at(29);
  ck_assert_int_eq(exec_on_state(node, 0, &s), EXEC_SEND_COMMAND);
  ck_assert_int_eq(exec_node_command(node)->tick, 29);
  ck_assert_int_eq(exec_node_command(node)->task_id, 1);
  ck_assert_int_eq(memcmp(exec_node_command(node)->tau, tau29,
                          sizeof(double) * sc.num_joints), 0);
  s = state_at(30);
  ck_assert(exec_on_state(node, 0, &s) & EXEC_SEND_COMMAND);
  ck_assert_int_eq(exec_node_command(node)->task_id, 2);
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
    ck_assert_int_eq((expr), EXEC_TASK_DROPPED);                             \
    ck_assert_int_eq(dropped(), ++d);                                        \
  } while (0)
  s = state_at(11);
  s.num_joints = 3;
  EXPECT_DROP(exec_on_state(node, 0, &s));
  s = state_at(11);
  s.num_joints = 40;
  EXPECT_DROP(exec_on_state(node, FIRAS_ERR_SIZE, &s));
  EXPECT_DROP(exec_on_state(node, FIRAS_ERR_INVALID_ARG, &s));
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
  s = state_at(11); /* the plant's ground truth must be finite too */
  s.min_distance = NAN;
  EXPECT_DROP(exec_on_state(node, 0, &s));
  s = state_at(11);
  s.max_penetration = INFINITY;
  EXPECT_DROP(exec_on_state(node, 0, &s));
  s = state_at(11);
  s.num_contacts = -1;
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
  ck_assert_int_eq(exec_on_task(node, &b), EXEC_TASK_ACCEPTED);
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
  const long allocs0 = alloc_counter;
  for (int k = 1; k < 500; k++) {
    s = state_at(k);
    s.q[0] += 1e-4 * k;
    exec_on_state(node, 0, &s);
  }
  const long allocs = alloc_counter - allocs0;
  ck_assert_int_eq(allocs, 0);
  teardown();
}
END_TEST

/* ---- tasks with a field of forces */
static firas_primitive_msg_t g_prims[2];
static firas_object_msg_t g_objs[2];
static firas_psp_t g_psps[3];
static int32_t g_ids[2] = {0, 1}; /* the objects' scenario indices */

/* task(id) plus a sphere (R 0.1) at `c` and a box, the tool and two link
 * PSPs. */
static firas_exec_task_t field_task(int64_t id, const double c[3])
{
  firas_exec_task_t t = task(id);
  memset(g_prims, 0, sizeof g_prims);
  g_prims[0].type = FIRAS_PRIMITIVE_MSG_T_TYPE_SPHERE;
  memcpy(g_prims[0].xyz, c, sizeof g_prims[0].xyz);
  g_prims[0].size[0] = g_prims[0].size[1] = g_prims[0].size[2] = 0.1;
  g_prims[1].type = FIRAS_PRIMITIVE_MSG_T_TYPE_BOX;
  g_prims[1].xyz[0] = -0.8;
  g_prims[1].xyz[2] = 0.3;
  g_prims[1].size[0] = g_prims[1].size[1] = g_prims[1].size[2] = 0.1;
  for (int i = 0; i < 2; i++) {
    memset(&g_objs[i], 0, sizeof g_objs[i]);
    g_objs[i].num_primitives = 1;
    g_objs[i].primitives = &g_prims[i];
    g_objs[i].eta = 0.01;
    g_objs[i].influence = 0.1;
  }
  t.num_objects = 2;
  t.objects = g_objs;
  t.object_ids = g_ids;
  memset(g_psps, 0, sizeof g_psps);
  g_psps[0].link = sc.num_joints - 1;
  memcpy(g_psps[0].point, sc.tool, sizeof g_psps[0].point);
  g_psps[1].link = 1;
  g_psps[1].point[2] = 0.2;
  g_psps[1].radius = 0.035;
  g_psps[2].link = 3;
  g_psps[2].point[2] = 0.1;
  g_psps[2].radius = 0.025;
  t.num_psps = 3;
  t.psps = g_psps;
  return t;
}

static void psp_pos(const double *q, int k, double p[3])
{
  firas_data_t *data;
  firas_data_create(model, &data);
  firas_fk(model, data, q);
  firas_point_position(model, data, g_psps[k].link, g_psps[k].point, p);
  firas_data_destroy(data);
}

START_TEST(bad_field_tasks_dropped)
{
  setup();
  const double c[3] = {2, 0, 2};
  firas_exec_task_t good = field_task(1, c);
  int64_t d = 0, id = 1;
  static firas_object_msg_t objs2[2];
  static firas_primitive_msg_t prim2;
  static firas_psp_t psp2[3];
  static double rho2[FIRAS_MAX_JOINTS];
#define BAD_TASK(mod)                                                          do {                                                                           firas_exec_task_t b = field_task(++id, c);                                   memcpy(objs2, g_objs, sizeof objs2);                                         prim2 = g_prims[0];                                                          objs2[0].primitives = &prim2;                                                memcpy(psp2, g_psps, sizeof psp2);                                           memcpy(rho2, g_rho_q, sizeof rho2);                                          b.objects = objs2;                                                           b.psps = psp2;                                                               b.rho_q = rho2;                                                              mod;                                                                         ck_assert_msg(exec_on_task(node, &b) == EXEC_TASK_DROPPED, "accepted: %s", #mod);           ck_assert_int_eq(dropped(), ++d);                                          } while (0)
  BAD_TASK(b.potential = 2);
  BAD_TASK(b.potential = -1);
  BAD_TASK(b.num_objects = FIRAS_MAX_OBJECTS + 1);
  BAD_TASK(b.num_objects = -1);
  BAD_TASK(b.num_psps = FIRAS_MAX_PSPS + 1);
  BAD_TASK(b.approach_speed = 0);
  BAD_TASK(b.approach_speed = NAN);
  BAD_TASK(b.approach_speed = INFINITY);
  BAD_TASK(b.eta_q = -0.1);
  BAD_TASK(b.eta_q = NAN);
  BAD_TASK(b.num_joints = sc.num_joints - 1);
  BAD_TASK(rho2[1] = 0);
  BAD_TASK(rho2[3] = NAN);
  BAD_TASK(psp2[0].link = sc.num_joints);
  BAD_TASK(psp2[1].link = -1);
  BAD_TASK(psp2[2].radius = -0.01);
  BAD_TASK(psp2[2].point[0] = NAN);
  BAD_TASK(objs2[0].num_primitives = 0);
  BAD_TASK(objs2[0].num_primitives = FIRAS_MAX_OBJECT_PRIMS + 1);
  BAD_TASK(objs2[1].num_voids = -1);
  BAD_TASK(objs2[1].eta = 0);
  BAD_TASK(objs2[1].influence = -1);
  BAD_TASK(objs2[0].influence = INFINITY);
  BAD_TASK(prim2.type = 6);
  BAD_TASK(prim2.type = -1);
  BAD_TASK(prim2.size[1] = 0);
  BAD_TASK(prim2.size[2] = NAN);
  BAD_TASK(prim2.xyz[0] = INFINITY);
  BAD_TASK(prim2.rpy[2] = NAN);
  BAD_TASK(prim2.exponents[0] = NAN);
  BAD_TASK(prim2.type = FIRAS_PRIMITIVE_MSG_T_TYPE_SUPERQUADRIC;
           prim2.exponents[0] = prim2.exponents[1] = prim2.exponents[2] = 1.5);
#undef BAD_TASK
  /* the good one (a later id) is accepted and acts */
  good.task_id = ++id;
  ck_assert_int_eq(exec_on_task(node, &good), EXEC_TASK_ACCEPTED);
  exec_arm_state_t s = state_at(0);
  ck_assert(exec_on_state(node, 0, &s) & EXEC_SEND_COMMAND);
  ck_assert_int_eq(exec_node_command(node)->task_id, id);
  ck_assert_int_eq(exec_node_status(node)->num_objects, 2);
  ck_assert_int_eq(dropped(), d);
  teardown();
}
END_TEST

/* Status: per object the smallest clearance over the ticks since the
 * previous status and its PSP; penetration and the limit margin likewise;
 * reset after each status. */
START_TEST(field_status_over_interval)
{
  setup(); /* status every 10 states */
  double tool[3];
  tool_at_q0(tool);
  /* joint 0 (about y through the origin) swings the tool along (z, -x):
   * the sphere's centre 0.35 m ahead of it that way */
  const double rr = hypot(tool[0], tool[2]);
  double c[3] = {tool[0] + 0.35 * tool[2] / rr, tool[1], tool[2] - 0.35 * tool[0] / rr};
  firas_exec_task_t t = field_task(1, c);
  ck_assert_int_eq(exec_on_task(node, &t), EXEC_TASK_ACCEPTED);
  /* ticks 0..9: the arm (as the plant says) moves the tool toward the sphere
   * and back; the smallest clearance is at tick 4 */
  double expect = 1e9;
  int got_status = 0;
  for (int k = 0; k < 30; k++) {
    exec_arm_state_t s = state_at(k);
    const int ph = k % 10;
    const double dq = 0.04 * (ph <= 4 ? ph : 8 - ph); /* peaks at ph 4 */
    s.q[0] += dq;
    if (k >= 20 && ph == 6)
      s.q[0] += 0.25; /* tick 26: the tool goes into the sphere */
    double p[3];
    psp_pos(s.q, 0, p);
    double cl = sqrt((p[0] - c[0]) * (p[0] - c[0]) + (p[1] - c[1]) * (p[1] - c[1]) +
                     (p[2] - c[2]) * (p[2] - c[2])) - 0.1;
    if (cl < expect)
      expect = cl;
    int out = exec_on_state(node, 0, &s);
    if ((out & EXEC_SEND_STATUS) && k == 0)
      expect = 1e9; /* the task change's status closed tick 0 */
    else if (out & EXEC_SEND_STATUS) {
      const firas_exec_status_t *st = exec_node_status(node);
      ck_assert_int_eq(st->num_objects, 2);
      /* the tool (PSP 0, radius 0) is the closest to the sphere */
      ck_assert_msg(fabs(st->clearance[0] - expect) < 1e-9, "tick %d: %g vs %g", k,
                    st->clearance[0], expect);
      ck_assert_int_eq(st->closest_psp[0], 0);
      ck_assert(st->clearance[1] > 0 && st->clearance[1] < 1e9);
      ck_assert_int_eq(st->penetration, k == 29);
      ck_assert(st->min_limit_margin > 0 && st->min_limit_margin < 3);
      got_status++;
      expect = 1e9;
    }
  }
  ck_assert_int_ge(got_status, 2);
  teardown();
}
END_TEST

/* ---- the evolving world */

static firas_poses_msg_t world_at(int64_t tick, int64_t version, const double d0[3],
                                  const double v0[3], int present0)
{
  firas_poses_msg_t w;
  memset(&w, 0, sizeof w);
  w.tick = tick, w.utime = tick * 1000, w.version = version;
  w.poses.num_objects = 2;
  for (int i = 0; i < 2; i++)
    w.poses.present[i] = 1, w.poses.quaternion[i][0] = 1;
  w.poses.present[0] = present0;
  memcpy(w.poses.displacement[0], d0, sizeof w.poses.displacement[0]);
  memcpy(w.poses.velocity[0], v0, sizeof w.poses.velocity[0]);
  return w;
}

/* The tool's clearance from the sphere (R 0.1) centred at c + d. */
static double tool_clearance(const double c[3], const double d[3])
{
  double tool[3], s = 0;
  tool_at_q0(tool);
  for (int i = 0; i < 3; i++)
    s += (tool[i] - c[i] - d[i]) * (tool[i] - c[i] - d[i]);
  return sqrt(s) - 0.1;
}

/* WORLD moves the task's object rigidly (by its object_id), extrapolated
 * with its velocity to each state (bounded), takes an absent one out, is
 * refused when older; EXEC_STATUS names the WORLD it used; the world left
 * alone with follow off; nothing allocates. */
START_TEST(world_moves_the_field)
{
  setup();
  exec_node_destroy(node);
  firas_control_options_t o = firas_control_options_from_scenario(&sc);
  ck_assert_int_eq(exec_node_create(model, &o, 1, NULL, &node), FIRAS_OK);
  double tool[3];
  tool_at_q0(tool);
  const double c[3] = {tool[0] + 0.5, tool[1], tool[2]}, zero[3] = {0, 0, 0};
  firas_exec_task_t t = field_task(1, c);
  ck_assert_int_eq(exec_on_task(node, &t), EXEC_TASK_ACCEPTED);
  exec_arm_state_t s = state_at(0);
  exec_on_state(node, 0, &s);
  const firas_exec_status_t *st = exec_node_status(node);
  ck_assert(fabs(st->clearance[0] - tool_clearance(c, zero)) < 1e-9);
  ck_assert_int_eq(st->world_version, 0);
  /* WORLD: the sphere 0.2 m nearer, still */
  const double d1[3] = {-0.2, 0, 0}, v1[3] = {-1.0, 0, 0};
  firas_poses_msg_t w = world_at(0, 1, d1, zero, 1);
  ck_assert_int_eq(exec_on_world(node, FIRAS_OK, &w), 1);
  s = state_at(1);
  exec_on_state(node, 0, &s);
  ck_assert(fabs(st->clearance[0] - tool_clearance(c, d1)) < 1e-9);
  ck_assert_int_eq(st->world_version, 1);
  ck_assert_int_eq(st->world_tick, 0);
  /* moving at 1 m/s toward the tool, observed at tick 2, used at tick 12:
   * extrapolated by 10 ms */
  w = world_at(2, 2, d1, v1, 1);
  ck_assert_int_eq(exec_on_world(node, FIRAS_OK, &w), 1);
  s = state_at(12);
  exec_on_state(node, 0, &s);
  const double d2[3] = {-0.21, 0, 0};
  ck_assert_msg(fabs(st->clearance[0] - tool_clearance(c, d2)) < 1e-9, "%g vs %g",
                st->clearance[0], tool_clearance(c, d2));
  /* ... by at most EXEC_WORLD_AHEAD_MAX_S */
  s = state_at(2 + 1000);
  exec_on_state(node, 0, &s);
  const double d3[3] = {-0.2 - EXEC_WORLD_AHEAD_MAX_S, 0, 0};
  ck_assert(fabs(st->clearance[0] - tool_clearance(c, d3)) < 1e-9);
  /* an older WORLD is refused, the field stays */
  const int64_t d0 = dropped();
  w = world_at(1, 3, zero, zero, 1);
  ck_assert_int_eq(exec_on_world(node, FIRAS_OK, &w), 0);
  s = state_at(1003); /* a new state: a repeated one changes nothing */
  exec_on_state(node, 0, &s);
  ck_assert_int_eq(dropped(), d0 + 1);
  ck_assert(fabs(st->clearance[0] - tool_clearance(c, d3)) < 1e-9);
  w = world_at(1003, 3, d1, zero, 1);
  w.poses.velocity[1][2] = NAN;
  ck_assert_int_eq(exec_on_world(node, FIRAS_OK, &w), 0);
  /* absent: out of the field */
  w = world_at(1003, 3, d1, zero, 0);
  ck_assert_int_eq(exec_on_world(node, FIRAS_OK, &w), 1);
  s = state_at(1004);
  exec_on_state(node, 0, &s);
  ck_assert(st->clearance[0] == FIRAS_CONTROL_FAR);
  ck_assert(st->clearance[1] < FIRAS_CONTROL_FAR);
  const long allocs0 = alloc_counter; /* (Check's asserts allocate: none below) */
  for (int k = 1005; k < 1200; k++) {
    s = state_at(k);
    exec_on_state(node, 0, &s);
    if (k % 7 == 0) { /* a WORLD now and then: the sphere back, moving */
      w = world_at(k, 4 + k, d1, v1, 1);
      exec_on_world(node, FIRAS_OK, &w);
    }
  }
  ck_assert_int_eq(alloc_counter - allocs0, 0);
  /* lockstep's wait: the state of tick t answered with the WORLD of tick t
   * exactly (moving or not), however long it takes: no wall-clock cap */
  w = world_at(2000, 5000, d1, v1, 1);
  exec_on_world(node, FIRAS_OK, &w);
  ck_assert_int_eq(exec_world_behind(node, 2000), 0);
  ck_assert_int_eq(exec_world_behind(node, 2001), 1);
  w = world_at(2010, 5001, d1, zero, 1); /* still: the same rule */
  exec_on_world(node, FIRAS_OK, &w);
  ck_assert_int_eq(exec_world_behind(node, 2010), 0);
  ck_assert_int_eq(exec_world_behind(node, 2011), 1);
  firas_status_t rc = FIRAS_ERR_IO;
  s = state_at(2030);
  ck_assert_int_eq(exec_held_tick(node), -1);
  ck_assert_int_eq(exec_hold(node, FIRAS_OK, &s), 1);
  ck_assert_int_eq(exec_hold(node, FIRAS_OK, &s), 1); /* offered again */
  ck_assert_int_eq(exec_held_tick(node), 2030);
  ck_assert_ptr_null(exec_release(node, &rc));
  w = world_at(2029, 5002, d1, v1, 1); /* not yet its tick */
  exec_on_world(node, FIRAS_OK, &w);
  ck_assert_ptr_null(exec_release(node, &rc));
  w = world_at(2030, 5003, d1, v1, 1);
  exec_on_world(node, FIRAS_OK, &w);
  const exec_arm_state_t *h = exec_release(node, &rc);
  ck_assert_ptr_nonnull(h);
  ck_assert_int_eq(h->tick, 2030);
  ck_assert_int_eq(rc, FIRAS_OK);
  ck_assert_ptr_null(exec_release(node, &rc)); /* nothing held */
  ck_assert_int_eq(exec_hold(node, FIRAS_OK, &s), 0); /* its WORLD in: at once */
  s = state_at(2031);
  ck_assert_int_eq(exec_hold(node, FIRAS_ERR_SIZE, &s), 0); /* undecodable: at once */
  /* follow off: the task's geometry again at the next task */
  exec_set_world_options(node, 0, 0);
  ck_assert_int_eq(exec_world_behind(node, 100000), 0); /* ignored: never waits */
  t = field_task(2, c);
  ck_assert_int_eq(exec_on_task(node, &t), EXEC_TASK_ACCEPTED);
  s = state_at(1300);
  exec_on_state(node, 0, &s);
  ck_assert(fabs(st->clearance[0] - tool_clearance(c, zero)) < 1e-9);
  teardown();
}
END_TEST

/* ---- attitude and posture */
static double g_pq[FIRAS_MAX_JOINTS], g_pk[FIRAS_MAX_JOINTS];

static firas_exec_task_t attitude_task(int64_t id, int kind, double dx, double dy, double dz)
{
  firas_exec_task_t t = task(id);
  t.attitude = (int8_t)kind;
  t.tool_axis[2] = 1;
  const double nd = sqrt(dx * dx + dy * dy + dz * dz);
  t.attitude_direction[0] = dx / nd, t.attitude_direction[1] = dy / nd;
  t.attitude_direction[2] = dz / nd;
  t.attitude_rpy[1] = 1.0;
  t.attitude_gain = 3;
  t.attitude_damping = 0.2;
  return t;
}

/* Theta 4 (planar) holds an axis in its plane only; the reason of a drop
 * is the model's; the status reports the attitude error. */
START_TEST(attitude_judged_against_the_arm)
{
  setup();
  exec_arm_state_t s = state_at(0);
  exec_on_state(node, 0, &s); /* a state first: tasks are judged at its q */
  firas_exec_task_t t = attitude_task(1, FIRAS_EXEC_TASK_T_ATTITUDE_FRAME, 1, 0, 0);
  ck_assert_int_eq(exec_on_task(node, &t), EXEC_TASK_DROPPED);
  ck_assert_int_eq(dropped(), 1);
  t = attitude_task(2, FIRAS_EXEC_TASK_T_ATTITUDE_AXIS, 1, 1, 0); /* leaves the plane */
  ck_assert_int_eq(exec_on_task(node, &t), EXEC_TASK_DROPPED);
  ck_assert_int_eq(dropped(), 2);
  t = attitude_task(2, FIRAS_EXEC_TASK_T_ATTITUDE_AXIS, 1, 0, 0); /* the same id, judged again */
  ck_assert_int_eq(exec_on_task(node, &t), EXEC_TASK_ACCEPTED);
  s = state_at(1);
  ck_assert(exec_on_state(node, 0, &s) & EXEC_SEND_STATUS);
  /* q0's joints sum to 1.4 rad about y: the tool's z is (sin 1.4, 0, cos
   * 1.4), pi/2 - 1.4 from x */
  double sum = 0;
  for (int j = 0; j < sc.num_joints; j++)
    sum += sc.q0[j];
  ck_assert_double_eq_tol(exec_node_status(node)->attitude_error, M_PI / 2 - sum, 1e-9);
  ck_assert_int_eq(exec_node_status(node)->task_id, 2);
  /* a wrong posture count is dropped */
  t = attitude_task(3, FIRAS_EXEC_TASK_T_ATTITUDE_AXIS, 1, 0, 0);
  t.num_posture = sc.num_joints - 1;
  t.posture_q = g_pq;
  t.posture_kq = g_pk;
  ck_assert_int_eq(exec_on_task(node, &t), EXEC_TASK_DROPPED);
  ck_assert_int_eq(dropped(), 3);
  teardown();
}
END_TEST

/* A task admitted before any state is judged at the first one. */
START_TEST(attitude_judged_at_the_first_state)
{
  setup();
  firas_exec_task_t t = attitude_task(1, FIRAS_EXEC_TASK_T_ATTITUDE_FRAME, 1, 0, 0);
  ck_assert_int_eq(exec_on_task(node, &t), EXEC_TASK_ACCEPTED);
  exec_arm_state_t s = state_at(0);
  ck_assert_int_eq(exec_on_state(node, 0, &s) & EXEC_SEND_COMMAND, 0);
  ck_assert_int_eq(dropped(), 1);
  ck_assert_int_eq(exec_on_task(node, &t), EXEC_TASK_DROPPED); /* resent: judged again */
  ck_assert_int_eq(dropped(), 2);
  t = attitude_task(2, FIRAS_EXEC_TASK_T_ATTITUDE_AXIS, 0, 0, -1);
  ck_assert_int_eq(exec_on_task(node, &t), EXEC_TASK_ACCEPTED);
  s = state_at(1);
  ck_assert(exec_on_state(node, 0, &s) & EXEC_SEND_COMMAND);
  ck_assert_int_eq(exec_node_command(node)->task_id, 2);
  teardown();
}
END_TEST

/* The attitude and posture reach the law: the node's command is, bit for
 * bit, a controller's given the same task and field. */
START_TEST(attitude_and_posture_carried_to_the_law)
{
  setup();
  firas_exec_task_t t = attitude_task(1, FIRAS_EXEC_TASK_T_ATTITUDE_AXIS, 1, 0, 0.2);
  for (int j = 0; j < sc.num_joints; j++)
    g_pq[j] = 0.1 * j, g_pk[j] = 1.5 + j;
  t.num_posture = sc.num_joints;
  t.posture_q = g_pq;
  t.posture_kq = g_pk;
  ck_assert_int_eq(exec_on_task(node, &t), EXEC_TASK_ACCEPTED);
  exec_arm_state_t s = state_at(0);
  s.qd[1] = 0.3;
  ck_assert(exec_on_state(node, 0, &s) & EXEC_SEND_COMMAND);
  /* the same by hand */
  firas_control_options_t o = firas_control_options_from_scenario(&sc);
  o.log = NULL;
  firas_control_t *c;
  static firas_field_t f;
  ck_assert_int_eq(firas_control_create(model, &o, &c), FIRAS_OK);
  ck_assert_int_eq(firas_task_to_field(&t, sc.num_joints, &f, NULL, 0), FIRAS_OK);
  ck_assert_int_eq(firas_control_set_field(c, &f), FIRAS_OK);
  firas_control_task_t ct;
  memset(&ct, 0, sizeof ct);
  memcpy(ct.goal, t.goal, sizeof ct.goal);
  memcpy(ct.kp, t.kp, sizeof ct.kp);
  ct.xi1 = t.xi1, ct.xi2 = t.xi2;
  ct.attitude = FIRAS_ATTITUDE_AXIS;
  memcpy(ct.tool_axis, t.tool_axis, sizeof ct.tool_axis);
  memcpy(ct.attitude_direction, t.attitude_direction, sizeof ct.attitude_direction);
  ct.attitude_gain = t.attitude_gain, ct.attitude_damping = t.attitude_damping;
  ct.num_posture = sc.num_joints;
  memcpy(ct.posture_q, g_pq, sizeof ct.posture_q);
  memcpy(ct.posture_kq, g_pk, sizeof ct.posture_kq);
  double tau[FIRAS_MAX_JOINTS], plain[FIRAS_MAX_JOINTS];
  firas_control_info_t info;
  ck_assert_int_eq(firas_control_step(c, &ct, s.q, s.qd, tau, &info), FIRAS_OK);
  for (int j = 0; j < sc.num_joints; j++)
    ck_assert_msg(exec_node_command(node)->tau[j] == tau[j], "joint %d: %g vs %g", j,
                  exec_node_command(node)->tau[j], tau[j]);
  ck_assert(info.posture_energy > 0 && info.attitude_energy > 0);
  /* and they matter: without them the torques differ */
  ct.attitude = FIRAS_ATTITUDE_NONE;
  ct.num_posture = 0;
  ck_assert_int_eq(firas_control_step(c, &ct, s.q, s.qd, plain, NULL), FIRAS_OK);
  ck_assert(memcmp(plain, tau, sizeof(double) * sc.num_joints) != 0);
  firas_control_destroy(c);
  teardown();
}
END_TEST

/* The binding: commands carry the state's run id and our instance id;
 * another holder: NOT_IN_CONTROL (commands still go out); FAULT_FOREIGN
 * under our own hold is no fault; another run id is dropped while the
 * plant we follow is alive, and followed from its tick 0 once it is gone
 * (a restarted plant). */
START_TEST(binding_run_and_instance)
{
  setup();
  firas_exec_task_t t = task(1);
  exec_on_task(node, &t);
  const int64_t me = exec_node_instance_id(node), run = 0x7777;
  ck_assert(me != 0);
  exec_arm_state_t s = state_at(0);
  s.run_id = run;
  ck_assert(exec_on_state(node, 0, &s) & EXEC_SEND_COMMAND);
  ck_assert_int_eq(exec_node_command(node)->run_id, run);
  ck_assert_int_eq(exec_node_command(node)->instance_id, me);
  for (int k = 1; k < 50; k++) {
    s = state_at(k);
    s.run_id = run, s.holder_id = me, s.faults = FIRAS_ARM_STATE_T_FAULT_FOREIGN;
    exec_on_state(node, 0, &s);
    ck_assert_int_eq(exec_node_status(node)->state, FIRAS_EXEC_STATUS_T_MOVING);
  }
  s = state_at(50);
  s.run_id = run, s.holder_id = me + 1;
  int out = exec_on_state(node, 0, &s);
  ck_assert(out & EXEC_SEND_COMMAND);
  ck_assert(out & EXEC_SEND_STATUS);
  ck_assert_int_eq(exec_node_status(node)->state, FIRAS_EXEC_STATUS_T_NOT_IN_CONTROL);
  s = state_at(51);
  s.run_id = run, s.holder_id = me;
  exec_on_state(node, 0, &s);
  ck_assert_int_eq(exec_node_status(node)->state, FIRAS_EXEC_STATUS_T_MOVING);
  /* a replayed (or foreign) plant's state while ours is alive: dropped */
  const int64_t d = dropped();
  s = state_at(0);
  s.run_id = run + 1;
  ck_assert_int_eq(exec_on_state(node, 0, &s), 0);
  ck_assert_int_eq(dropped(), d + 1);
  /* ours silent past EXEC_PLANT_GONE_S: a restarted plant, from tick 0 */
  struct timespec gone = {0, (long)(EXEC_PLANT_GONE_S * 1e9) + 50000000L};
  nanosleep(&gone, NULL);
  ck_assert(exec_on_state(node, 0, &s) & EXEC_SEND_COMMAND);
  ck_assert_int_eq(exec_node_command(node)->tick, 0);
  ck_assert_int_eq(exec_node_command(node)->run_id, run + 1);
  s = state_at(1);
  s.run_id = run + 1;
  ck_assert(exec_on_state(node, 0, &s) & EXEC_SEND_COMMAND);
  ck_assert_int_eq(dropped(), d + 1);
  teardown();
}
END_TEST

/* The binding one level up (exec.h, exec_task_admit): the first strategic
 * instance holds execution; another's tasks are dropped and counted in
 * foreign_messages while the holder is live, whatever their ids; a task of
 * another run is dropped; after the holder's silence, the new instance
 * takes over and its ids start over (task 1 after 7 is new, not older). */
START_TEST(binding_one_level_up)
{
  setup();
  const int64_t run = 0x4242, a = 0xa1, b = 0xb2;
  exec_arm_state_t s = state_at(0);
  s.run_id = run;
  exec_on_state(node, 0, &s); /* the plant followed: run */
  firas_exec_task_t t = task(7);
  t.instance_id = a, t.run_id = run;
  ck_assert_int_eq(exec_on_task(node, &t), EXEC_TASK_ACCEPTED);
  ck_assert_int_eq(exec_node_status(node)->task_holder_id, a);
  ck_assert_int_eq(exec_node_status(node)->instance_id, exec_node_instance_id(node));
  firas_exec_task_t u = task(100); /* a live holder: refused, however high */
  u.instance_id = b, u.run_id = run;
  ck_assert_int_eq(exec_on_task(node, &u), EXEC_TASK_DROPPED);
  ck_assert_int_eq(exec_node_status(node)->foreign_messages, 1);
  ck_assert_int_eq(exec_node_task(node)->task_id, 7);
  ck_assert_int_eq(exec_node_status(node)->task_holder_id, a);
  firas_exec_task_t r = task(8); /* the holder's, but a replayed run's */
  r.instance_id = a, r.run_id = run + 1;
  ck_assert_int_eq(exec_on_task(node, &r), EXEC_TASK_DROPPED);
  ck_assert_int_eq(exec_node_status(node)->foreign_messages, 2);
  ck_assert_int_eq(exec_node_task(node)->task_id, 7);
  s = state_at(1);
  s.run_id = run;
  exec_on_state(node, 0, &s);
  ck_assert_int_eq(exec_node_status(node)->run_id, run);
  ck_assert_int_eq(exec_node_status(node)->foreign_messages, 2);
  ck_assert_int_eq(dropped(), 0); /* not counted as malformed */
  /* the holder silent past the silence time: b takes over from its id 1 */
  exec_set_holder_silence(node, 1000000); /* 1 ms */
  struct timespec quiet = {0, 5000000L};
  nanosleep(&quiet, NULL);
  u.task_id = 1;
  ck_assert_int_eq(exec_on_task(node, &u), EXEC_TASK_ACCEPTED);
  ck_assert_int_eq(exec_node_task(node)->task_id, 1);
  ck_assert_int_eq(exec_node_status(node)->task_holder_id, b);
  t.task_id = 9; /* the old holder back at once: b is live */
  exec_set_holder_silence(node, FIRAS_HOLDER_SILENT_NS);
  ck_assert_int_eq(exec_on_task(node, &t), EXEC_TASK_DROPPED);
  ck_assert_int_eq(exec_node_status(node)->foreign_messages, 3);
  t.instance_id = 0; /* no instance: never taken */
  ck_assert_int_eq(exec_on_task(node, &t), EXEC_TASK_DROPPED);
  teardown();
}
END_TEST

const firas_tcase_t firas_tcases[] = {
    {"exec", "node", 0, NULL, NULL,
     {FIRAS_TEST(silent_before_a_task_then_answers_every_state), FIRAS_TEST(bad_states_dropped_and_counted), FIRAS_TEST(reached_with_hysteresis), FIRAS_TEST(stalled_after_grace_and_stall_time), FIRAS_TEST(fault_while_plant_flags_it), FIRAS_TEST(status_every_n_states), FIRAS_TEST(no_allocation_per_state), FIRAS_TEST(bad_field_tasks_dropped), FIRAS_TEST(field_status_over_interval), FIRAS_TEST(attitude_judged_against_the_arm), FIRAS_TEST(attitude_judged_at_the_first_state), FIRAS_TEST(attitude_and_posture_carried_to_the_law), FIRAS_TEST(world_moves_the_field),
      FIRAS_TEST(binding_run_and_instance), FIRAS_TEST(binding_one_level_up)}},
    {NULL}};
