/* Judges a run in which the decision level was killed mid-mission and
 * restarted, then the strategic level, from its lcm-logger file (receive
 * times are the logger's wall clock, us since the epoch, as are the times
 * given). usage: test_mission_fault SCENARIO RUN.lcmlog DECISION_KILL_US
 * DECISION_RESTART_US STRATEGIC_KILL_US STRATEGIC_RESTART_US */
#include "check_main.h"
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "firas/bus.h"
#include "firas/log.h"
#include "firas/metrics.h"
#include "run_fixture.h"

#define QUIET_US 100000 /* a message already on its way at the kill */

static const char *scenario_path, *log_path;
static int64_t dkill, drestart, skill, srestart;
RUN_FIXTURE_DEFINE(1)

/* Messages received in (from, to) among n with receive times wall[]. */
static int received_between(const int64_t *wall, int n, int64_t from, int64_t to)
{
  int k = 0;
  for (int i = 0; i < n; i++)
    k += wall[i] > from && wall[i] < to;
  return k;
}

/* The log shows the faults: nothing from decision (ACTION, MISSION_STATUS)
 * while it was dead, nothing from strategic (ACTION_STATUS) while it was;
 * both spoke before and after. */
START_TEST(the_log_shows_each_fault)
{
  ck_assert_int_eq(received_between(lg->action_wall_us, lg->num_actions, dkill + QUIET_US,
                                    drestart), 0);
  ck_assert_int_eq(received_between(lg->mission_status_wall_us, lg->num_mission_statuses,
                                    dkill + QUIET_US, drestart), 0);
  ck_assert_int_gt(received_between(lg->action_wall_us, lg->num_actions, 0, dkill), 0);
  ck_assert_int_gt(received_between(lg->action_wall_us, lg->num_actions, drestart, INT64_MAX), 0);
  ck_assert_int_eq(received_between(lg->action_status_wall_us, lg->num_action_statuses,
                                    skill + QUIET_US, srestart), 0);
  ck_assert_int_gt(received_between(lg->action_status_wall_us, lg->num_action_statuses,
                                    srestart, INT64_MAX), 0);
  printf("decision dead %.2f s, strategic dead %.2f s\n", (drestart - dkill) * 1e-6,
         (srestart - skill) * 1e-6);
}
END_TEST

/* The restarted decision resumed: its first ACTION is the one in force at
 * the kill (same id), its MISSION_STATUS goes on counting (sequence) with
 * the ops already done still done, and no action id ever goes back (the
 * mission was not started again). */
START_TEST(decision_resumed_the_mission)
{
  int before = -1, after = -1;
  for (int i = 0; i < lg->num_actions; i++) {
    if (lg->action_wall_us[i] <= dkill)
      before = i;
    else if (lg->action_wall_us[i] >= drestart && after < 0)
      after = i;
    if (i > 0)
      ck_assert_int_ge(lg->actions[i].action_id, lg->actions[i - 1].action_id);
  }
  ck_assert(before >= 0 && after >= 0);
  ck_assert_int_eq(lg->actions[after].action_id, lg->actions[before].action_id);
  const firas_mission_status_t *last_before = NULL, *first_after = NULL;
  for (int i = 0; i < lg->num_mission_statuses; i++) {
    if (lg->mission_status_wall_us[i] <= dkill)
      last_before = &lg->mission_statuses[i];
    else if (lg->mission_status_wall_us[i] >= drestart && !first_after)
      first_after = &lg->mission_statuses[i];
  }
  ck_assert(last_before && first_after);
  ck_assert_int_gt(first_after->sequence, last_before->sequence);
  ck_assert_int_ge(first_after->current_op, last_before->current_op);
  for (int k = 0; k < sc.num_ops; k++)
    if (last_before->op_state[k] == FIRAS_MISSION_STATUS_T_OP_DONE)
      ck_assert_int_eq(first_after->op_state[k], FIRAS_MISSION_STATUS_T_OP_DONE);
  printf("resumed at op %d, action %lld (sequence %lld -> %lld)\n",
         (int)first_after->current_op + 1, (long long)lg->actions[after].action_id,
         (long long)last_before->sequence, (long long)first_after->sequence);
}
END_TEST

/* The mission completed: MISSION_STATUS DONE, and every op's last action
 * ended within its tolerance (the tool from ARM_STATE). */
START_TEST(the_mission_completed)
{
  const firas_mission_status_t *ms = firas_log_mission(lg);
  ck_assert_ptr_nonnull(ms);
  ck_assert_int_eq(ms->outcome, FIRAS_MISSION_STATUS_T_OUTCOME_DONE);
  for (int j = 0; j < sc.num_ops; j++) {
    int last = -1;
    for (int i = 0; i < m.num_ops; i++)
      if (m.ops[i].plan_op == j)
        last = i;
    ck_assert_msg(last >= 0, "no action carried op %d", j + 1);
    ck_assert_msg(m.ops[last].reached, "op %d ended %.2f mm from its goal", j + 1,
                  1e3 * m.ops[last].fig.final_distance);
  }
}
END_TEST

/* No contact, no joint beyond its limits, no watchdog braking, all along. */
START_TEST(no_contact_no_limit_no_brake)
{
  int started = 0;
  for (int i = 0; i < lg->num_states; i++) {
    const firas_arm_state_t *s = &lg->states[i];
    ck_assert_int_eq(s->num_contacts, 0);
    for (int j = 0; j < sc.num_joints; j++)
      ck_assert_msg(s->q[j] > sc.joints[j].lower && s->q[j] < sc.joints[j].upper,
                    "joint %d at its limit at tick %lld", j, (long long)s->tick);
    started |= !(s->faults & FIRAS_ARM_STATE_T_FAULT_WAITING);
    if (started)
      ck_assert_msg(!(s->faults & FIRAS_ARM_STATE_T_FAULT_WATCHDOG),
                    "the plant braked at tick %lld", (long long)s->tick);
  }
  ck_assert_int_eq(m.contact_ticks, 0);
}
END_TEST

int firas_test_args(int argc, char **argv, const char **only_case)
{
  (void)only_case;
  if (argc != 7) {
    fprintf(stderr, "usage: test_mission_fault SCENARIO RUN.lcmlog DECISION_KILL_US "
                    "DECISION_RESTART_US STRATEGIC_KILL_US STRATEGIC_RESTART_US\n");
    return 2;
  }
  scenario_path = argv[1];
  log_path = argv[2];
  dkill = atoll(argv[3]), drestart = atoll(argv[4]);
  skill = atoll(argv[5]), srestart = atoll(argv[6]);
  return -1;
}

const firas_tcase_t firas_tcases[] = {
    {"fault", "kill_decision", 0, setup, teardown,
     {FIRAS_TEST(the_log_shows_each_fault), FIRAS_TEST(decision_resumed_the_mission),
      FIRAS_TEST(the_mission_completed), FIRAS_TEST(no_contact_no_limit_no_brake)}},
    {NULL}};
