/* What holds the arm at a stall (tools/stall.c), from a log built here in
 * memory: Theta 4 of scenarios/trap.json (object "u") stalled in task 2,
 * one cause at a time (an object inside its influence, a joint in its
 * limit barrier, a torque at its effort), then all three, then none; the
 * stall found in the tasks asked for only.
 * usage: test_stall TRAP.json */
#include "check_main.h"
#include <stdio.h>
#include <string.h>

#include "firas/log.h"
#include "firas/stall.h"

static const char *trap_path;
static firas_scenario_t sc;

/* The log: task 2 with object "u" (influence 0.05 m) and 5 PSPs, the
 * barrier on (eta_q, rho_q 0.3); statuses of task 1 (MOVING) and task 2
 * (MOVING, then STALLED at tick 900); the state of tick 900. */
static firas_object_msg_t objects[1];
static firas_psp_t psps[5];
static int32_t object_ids[1] = {0};
static double rho_q[4] = {0.3, 0.3, 0.3, 0.3};
static firas_exec_task_t tasks[2];
static double clearance[3][1];
static int32_t closest[3][1];
static firas_exec_status_t statuses[3];
static double q[4], qd[4], tau[4];
static firas_arm_state_t state;
static firas_log_t lg;

static void build(double c, double q1, double tau0)
{
  char err[FIRAS_ERR_LEN];
  ck_assert_msg(firas_scenario_load(trap_path, &sc, err, sizeof err) == FIRAS_OK, "%s", err);
  memset(&lg, 0, sizeof lg);
  objects[0] = (firas_object_msg_t){.eta = 1, .influence = 0.05};
  for (int k = 0; k < 5; k++)
    psps[k] = (firas_psp_t){.link = k % 4, .radius = 0.03};
  for (int t = 0; t < 2; t++)
    tasks[t] = (firas_exec_task_t){.task_id = t + 1, .num_objects = 1, .objects = objects,
                                   .num_psps = 5, .psps = psps, .eta_q = 0.05,
                                   .num_joints = 4, .rho_q = rho_q, .object_ids = object_ids};
  const int8_t st[3] = {FIRAS_EXEC_STATUS_T_MOVING, FIRAS_EXEC_STATUS_T_MOVING,
                        FIRAS_EXEC_STATUS_T_STALLED};
  for (int k = 0; k < 3; k++) {
    clearance[k][0] = k == 2 ? c : 0.2;
    closest[k][0] = 3;
    statuses[k] = (firas_exec_status_t){.utime = 300000 * (k + 1), .tick = 300 * (k + 1),
                                        .task_id = k ? 2 : 1, .state = st[k],
                                        .num_objects = 1, .clearance = clearance[k],
                                        .closest_psp = closest[k]};
  }
  memcpy(q, sc.q0, sizeof q);
  q[1] = q1;
  memset(tau, 0, sizeof tau);
  tau[0] = tau0;
  state = (firas_arm_state_t){.utime = 900000, .tick = 900, .num_joints = 4, .q = q, .qd = qd,
                              .tau = tau};
  lg.tasks = tasks, lg.num_tasks = 2;
  lg.statuses = statuses, lg.num_statuses = 3;
  lg.states = &state, lg.num_states = 1;
}

static const char *cause(int64_t first, int64_t last, int64_t until, int *found)
{
  static char out[512];
  ck_assert_int_eq(firas_stall_cause(&sc, &lg, first, last, until, found, out, sizeof out),
                   FIRAS_OK);
  return out;
}

START_TEST(stall_object)
{
  int found;
  build(0.01, 0.5, 1.0);
  const char *c = cause(2, 2, INT64_MAX, &found);
  ck_assert_int_eq(found, 1);
  ck_assert_str_eq(c, "object \"u\" pushes back on PSP 3 (link \"j4\"), clearance 10.0 mm");
}
END_TEST

START_TEST(stall_barrier_and_saturation)
{
  int found;
  build(0.2, 2.6 - 0.1, -80);
  ck_assert_str_eq(cause(2, 2, INT64_MAX, &found),
                   "joint \"j2\" in its upper limit barrier (0.1 rad from the limit); "
                   "torque at its effort limit on joint \"j1\"");
  build(0.01, -2.6 + 0.05, 80);
  ck_assert_str_eq(cause(1, 2, INT64_MAX, &found),
                   "object \"u\" pushes back on PSP 3 (link \"j4\"), clearance 10.0 mm; "
                   "joint \"j2\" in its lower limit barrier (0.05 rad from the limit); "
                   "torque at its effort limit on joint \"j1\"");
}
END_TEST

START_TEST(stall_none_and_scope)
{
  int found;
  build(0.2, 0.5, 1.0);
  ck_assert_str_eq(cause(2, 2, INT64_MAX, &found),
                   "nothing pushes back: no object within its influence, no joint in a "
                   "limit barrier, no torque at its effort limit");
  ck_assert_int_eq(found, 1);
  /* task 1 never stalled: its last status (MOVING) is judged */
  build(0.01, 0.5, 1.0);
  cause(1, 1, INT64_MAX, &found);
  ck_assert_int_eq(found, 2);
  /* up to 0.6 s: the STALLED status at 0.9 s is not yet there */
  cause(2, 2, 600000, &found);
  ck_assert_int_eq(found, 2);
  /* no status of task 3 */
  ck_assert_str_eq(cause(3, 3, INT64_MAX, &found), "");
  ck_assert_int_eq(found, 0);
}
END_TEST

int firas_test_args(int argc, char **argv, const char **only_case)
{
  (void)only_case;
  if (argc != 2) {
    fprintf(stderr, "usage: test_stall TRAP.json\n");
    return 2;
  }
  trap_path = argv[1];
  return -1;
}

const firas_tcase_t firas_tcases[] = {
    {"stall", "stall", 30, NULL, NULL,
     {FIRAS_TEST(stall_object), FIRAS_TEST(stall_barrier_and_saturation),
      FIRAS_TEST(stall_none_and_scope)}},
    {NULL}};
