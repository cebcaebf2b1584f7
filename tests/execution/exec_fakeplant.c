/* A tiny fake plant against a running firas-execution (on a private bus,
 * see execution_smoke.sh): checks that execution stays silent before a
 * task, then answers every ARM_STATE exactly once with its tick/utime, and
 * drops bad states (wrong size, NaN, tick or utime going backwards) without
 * answering them, counting them in EXEC_STATUS.messages_dropped.
 * usage: exec_fakeplant SCENARIO PREFIX; exit 0 when all holds. */
#include <lcm/lcm.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "firas/bus.h"
#include "firas/scenario.h"
#include "firas_arm_command_t.h"
#include "firas_arm_state_t.h"
#include "firas_exec_status_t.h"
#include "firas_exec_task_t.h"

#define TICKS 300

static int cmd_count[TICKS + 1];
static long cmd_total, cmd_bad_tick;
static firas_exec_status_t last_status;
static long statuses;
static int failures;

#define CHECK(cond, ...)                                                     \
  do {                                                                       \
    if (!(cond)) {                                                           \
      fprintf(stderr, "exec_fakeplant: FAIL %s:%d: ", __FILE__, __LINE__);   \
      fprintf(stderr, __VA_ARGS__);                                          \
      fputc('\n', stderr);                                                   \
      failures++;                                                            \
    }                                                                        \
  } while (0)

static void on_cmd(const lcm_recv_buf_t *rb, const char *ch,
                   const firas_arm_command_t *m, void *u)
{
  (void)rb;
  (void)ch;
  (void)u;
  cmd_total++;
  if (m->tick < 0 || m->tick > TICKS || m->utime != m->tick * 1000) {
    cmd_bad_tick++;
    return;
  }
  cmd_count[m->tick]++;
}

static void on_status(const lcm_recv_buf_t *rb, const char *ch,
                      const firas_exec_status_t *m, void *u)
{
  (void)rb;
  (void)ch;
  (void)u;
  last_status = *m;
  last_status.clearance = NULL; /* lcm's, valid during the call only */
  last_status.closest_psp = NULL;
  statuses++;
}

static firas_scenario_t sc;
static lcm_t *lcm;
static char ch_state[FIRAS_CHANNEL_MAX];

static void send_state(int64_t tick, int64_t utime, int nj, int faults,
                       double nan_at)
{
  double q[FIRAS_MAX_JOINTS + 4] = {0}, qd[FIRAS_MAX_JOINTS + 4] = {0},
         tau[FIRAS_MAX_JOINTS + 4] = {0};
  for (int j = 0; j < sc.num_joints; j++)
    q[j] = sc.q0[j];
  if (nan_at >= 0)
    q[(int)nan_at] = NAN;
  firas_arm_state_t s = {.utime = utime, .tick = tick, .num_joints = nj, .q = q,
                         .qd = qd, .tau = tau, .faults = faults,
                         .min_distance = 1e9, .closest_link = -1,
                         .closest_object = -1};
  firas_arm_state_t_publish(lcm, ch_state, &s);
}

/* Handles messages for ms milliseconds of wall time. */
static void pump(int ms)
{
  int64_t end = firas_wall_ns() + (int64_t)ms * 1000000;
  while (firas_wall_ns() < end)
    lcm_handle_timeout(lcm, 1);
}

/* Handles messages until a command for tick arrives (or timeout_ms). */
static int wait_cmd(int64_t tick, int timeout_ms)
{
  int64_t end = firas_wall_ns() + (int64_t)timeout_ms * 1000000;
  while (cmd_count[tick] == 0 && firas_wall_ns() < end)
    lcm_handle_timeout(lcm, 5);
  return cmd_count[tick] > 0;
}

int main(int argc, char **argv)
{
  if (argc != 3) {
    fprintf(stderr, "usage: exec_fakeplant SCENARIO PREFIX\n");
    return 2;
  }
  char err[FIRAS_ERR_LEN];
  if (firas_scenario_load(argv[1], &sc, err, sizeof err) != FIRAS_OK) {
    fprintf(stderr, "%s\n", err);
    return 2;
  }
  const char *prefix = argv[2];
  char ch_cmd[FIRAS_CHANNEL_MAX], ch_status[FIRAS_CHANNEL_MAX],
      ch_task[FIRAS_CHANNEL_MAX];
  firas_channel_name(ch_state, sizeof ch_state, prefix, FIRAS_CH_ARM_STATE);
  firas_channel_name(ch_cmd, sizeof ch_cmd, prefix, FIRAS_CH_ARM_COMMAND);
  firas_channel_name(ch_status, sizeof ch_status, prefix, FIRAS_CH_EXEC_STATUS);
  firas_channel_name(ch_task, sizeof ch_task, prefix, FIRAS_CH_EXEC_TASK);
  lcm = lcm_create(NULL);
  if (!lcm) {
    fprintf(stderr, "exec_fakeplant: no LCM\n");
    return 1;
  }
  firas_arm_command_t_subscribe(lcm, ch_cmd, on_cmd, NULL);
  firas_exec_status_t_subscribe(lcm, ch_status, on_status, NULL);
  const int n = sc.num_joints;

  /* A: no task yet. A waiting lockstep plant repeats state 0; execution
   * shows it is alive (IDLE status) but sends no command. */
  int sent = 0;
  int64_t end = firas_wall_ns() + 10000000000LL;
  while ((statuses < 3 || sent < 50) && firas_wall_ns() < end) {
    send_state(0, 0, n, FIRAS_ARM_STATE_T_FAULT_WAITING, -1);
    sent++;
    pump(2);
  }
  CHECK(statuses >= 3, "no EXEC_STATUS from firas-execution in 10 s");
  CHECK(last_status.state == FIRAS_EXEC_STATUS_T_IDLE && last_status.task_id == 0,
        "before a task: state %d task %lld, expected IDLE/0",
        last_status.state, (long long)last_status.task_id);
  CHECK(cmd_total == 0, "%ld ARM_COMMANDs before any task (%d states)",
        cmd_total, sent);
  printf("phase A: %d states before a task, %ld commands, %ld statuses\n", sent,
         cmd_total, statuses);

  /* B: a task; state 0 is repeated until it is answered */
  firas_exec_task_t t;
  memset(&t, 0, sizeof t);
  t.task_id = 1;
  t.instance_id = 0x5eed; /* one strategic instance (exec_task_t.lcm) */
  memcpy(t.goal, sc.plan[0].goal, sizeof t.goal);
  memcpy(t.kp, sc.control.kp, sizeof t.kp);
  t.xi1 = sc.control.xi1;
  t.xi2 = sc.control.xi2;
  t.tolerance = sc.plan[0].tolerance;
  t.rest_speed = sc.plan[0].rest_speed;
  t.stall_time_s = sc.control.stall_time_s;
  /* no objects; joint barriers and the approach bound as the scenario says */
  double rho_q[FIRAS_MAX_JOINTS];
  memcpy(rho_q, sc.control.rho_q, sizeof rho_q);
  t.potential = FIRAS_EXEC_TASK_T_POTENTIAL_PAPER;
  t.approach_speed = sc.control.approach_speed;
  t.eta_q = sc.control.eta_q;
  t.num_joints = n;
  t.rho_q = rho_q;
  firas_exec_task_t_publish(lcm, ch_task, &t);
  pump(20);
  end = firas_wall_ns() + 5000000000LL;
  int repeats = 0;
  while (cmd_count[0] == 0 && firas_wall_ns() < end) {
    send_state(0, 0, n, FIRAS_ARM_STATE_T_FAULT_WAITING, -1);
    repeats++;
    wait_cmd(0, 20);
  }
  CHECK(cmd_count[0] > 0, "state 0 never answered after the task");
  pump(20);
  CHECK(cmd_count[0] <= repeats, "%d answers to %d states 0", cmd_count[0],
        repeats);

  /* C: lockstep ticks 1..TICKS, with bad states slipped in */
  int bad = 0;
  for (int k = 1; k <= TICKS; k++) {
    const char *what = NULL;
    if (k == 50) { send_state(k, k * 1000, n - 1, 0, -1); what = "wrong size"; }
    if (k == 100) { send_state(k, k * 1000, n, 0, 1); what = "NaN"; }
    if (k == 150) { send_state(k - 10, (k - 10) * 1000, n, 0, -1); what = "tick backwards"; }
    if (k == 200) { send_state(k, (k - 10) * 1000, n, 0, -1); what = "utime backwards"; }
    if (what) {
      bad++;
      long before = cmd_total;
      pump(30);
      CHECK(cmd_total == before, "tick %d: the %s state was answered", k, what);
    }
    send_state(k, k * 1000, n, 0, -1);
    CHECK(wait_cmd(k, 2000), "tick %d: no command within 2 s", k);
  }
  pump(200);
  for (int k = 1; k <= TICKS; k++)
    CHECK(cmd_count[k] == 1, "tick %d answered %d times", k, cmd_count[k]);
  CHECK(cmd_bad_tick == 0, "%ld commands with a tick/utime never sent", cmd_bad_tick);
  CHECK(last_status.task_id == 1, "last status task %lld",
        (long long)last_status.task_id);
  CHECK(last_status.messages_dropped == bad,
        "messages_dropped %lld, expected %d",
        (long long)last_status.messages_dropped, bad);
  printf("phase C: %d states answered once each, %d bad states dropped "
         "(status says %lld), %ld commands in all\n",
         TICKS, bad, (long long)last_status.messages_dropped, cmd_total);
  lcm_destroy(lcm);
  return failures ? 1 : 0;
}
