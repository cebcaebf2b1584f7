/* firas-plan's logic without a bus, driven directly through its calls:
 * publication cadence, outcomes and their lines. */
#include "check_main.h"
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "firas/bus.h"
#include "firas_arm_command_t.h"
#include "plan_node.h"

static firas_scenario_t sc;

static void load(void)
{
  char err[FIRAS_ERR_LEN];
  ck_assert_int_eq(firas_scenario_load(FIRAS_SCENARIO_DIR "/theta4.json", &sc,
                                       err, sizeof err), FIRAS_OK);
}

/* ---- plan node ---------------------------------------------------------- */

static char g_out[4096];

static plan_node_t *plan(FILE **out)
{
  load();
  *out = fmemopen(g_out, sizeof g_out, "w");
  ck_assert_ptr_nonnull(*out);
  plan_node_t *nd = NULL;
  ck_assert_int_eq(plan_node_create(&sc, 10.0, 0, *out, stderr, &nd), FIRAS_OK);
  return nd;
}

static void status(plan_node_t *nd, int64_t id, int8_t state, int64_t utime)
{
  double cl[1] = {0.5};
  int32_t psp[1] = {0};
  firas_exec_status_t m = {.utime = utime, .task_id = id, .state = state,
                           .distance = 0.25, .speed = 0.5, .num_objects = 1,
                           .clearance = cl, .closest_psp = psp};
  plan_node_on_status(nd, &m);
  plan_node_waited(nd, 0);
}

START_TEST(plan_node_reached)
{
  FILE *out;
  plan_node_t *nd = plan(&out);
  ck_assert_int_eq(plan_node_poll(nd, 0, 0), PLAN_PUBLISH);
  ck_assert_int_eq(plan_node_task(nd)->task_id, 1);
  ck_assert(plan_node_task(nd)->goal[0] == sc.plan[0].goal[0]);
  ck_assert_int_eq(plan_node_task(nd)->num_joints, sc.num_joints);
  /* every 50 ms until a status carries the task, then every 250 ms */
  ck_assert_int_eq(plan_node_poll(nd, 49000000, 0), 0);
  ck_assert_int_eq(plan_node_poll(nd, 50000000, 0), PLAN_PUBLISH);
  status(nd, 7, FIRAS_EXEC_STATUS_T_REACHED, 1000); /* another task: ignored */
  status(nd, 1, FIRAS_EXEC_STATUS_T_MOVING, 1000);
  ck_assert_int_eq(plan_node_poll(nd, 100000000, 0), PLAN_PUBLISH);
  ck_assert_int_eq(plan_node_poll(nd, 349000000, 0), 0);
  status(nd, 1, FIRAS_EXEC_STATUS_T_REACHED, 2001000);
  ck_assert_int_eq(plan_node_poll(nd, 350000000, 0), PLAN_DONE);
  ck_assert_int_eq(plan_node_failed(nd), 0);
  fclose(out);
  ck_assert_str_eq(g_out,
                   "op 1/1 move goal [0.7 0 0.5]: REACHED at sim 2.001 s (2.000 s "
                   "after start), distance 0.25 m, speed 0.5 m/s, last state "
                   "REACHED, min clearance 0.5 m (object 0, the controller's "
                   "figure)\n");
  plan_node_destroy(nd);
}
END_TEST

START_TEST(plan_node_failures)
{
  FILE *out;
  plan_node_t *nd = plan(&out);
  status(nd, 1, FIRAS_EXEC_STATUS_T_MOVING, 0);
  status(nd, 1, FIRAS_EXEC_STATUS_T_MOVING, (int64_t)(sc.plan[0].timeout_s * 1e6) + 1);
  ck_assert_int_eq(plan_node_poll(nd, 0, 0), PLAN_DONE);
  ck_assert_int_eq(plan_node_failed(nd), 1);
  fclose(out);
  ck_assert_ptr_nonnull(strstr(g_out, ": TIMEOUT at sim"));
  plan_node_destroy(nd);

  nd = plan(&out);
  ck_assert_int_eq(plan_node_poll(nd, 10000000001LL, 0), PLAN_DONE);
  fclose(out);
  ck_assert_str_eq(g_out, "op 1/1 move goal [0.7 0 0.5]: WALL_TIMEOUT, no status "
                          "for task 1 (is firas-execution running?)\n");
  ck_assert_int_eq(plan_node_failed(nd), 1);
  plan_node_destroy(nd);

  nd = plan(&out);
  ck_assert_int_eq(plan_node_poll(nd, 0, 1), PLAN_DONE);
  fclose(out);
  ck_assert_ptr_nonnull(strstr(g_out, ": INTERRUPTED, no status"));
  plan_node_destroy(nd);

  nd = plan(&out);
  status(nd, 1, FIRAS_EXEC_STATUS_T_STALLED, 5000);
  fclose(out);
  ck_assert_ptr_nonnull(strstr(g_out, ": STALLED at sim 0.005 s"));
  ck_assert_int_eq(plan_node_failed(nd), 1);
  plan_node_destroy(nd);

  nd = plan(&out);
  plan_node_waited(nd, 1);
  fclose(out);
  ck_assert_ptr_nonnull(strstr(g_out, ": LCM_ERROR, no status"));
  plan_node_destroy(nd);
}
END_TEST

const firas_tcase_t firas_tcases[] = {
    {"plan_node", "plan_node", 60, NULL, NULL,
     {FIRAS_TEST(plan_node_reached), FIRAS_TEST(plan_node_failures)}},
    {NULL}};
