/* The figures and the verdict per operation of the plan (tools/metrics.c,
 * firas-summary), from synthetic lcm-logger logs written here: Theta 4
 * moved along a known q(t), a plan of two MOVEs, the ACTION and
 * ACTION_STATUS strategic and decision would send, several EXEC_TASKs per
 * op (an intermediate point, an unlocking attempt with other gains, the
 * goal), and the commands carrying them. Op 1 ends on its goal; op 2 ends
 * 5 cm short of it (or on it, or short of it while strategic says DONE;
 * or action 2 retries op 1 and op 2 never runs).
 * The same log without ACTION/ACTION_STATUS is judged per task, as before.
 *
 * usage: test_tools_ops FIRAS_SUMMARY THETA4.json */
#include "check_main.h"
#include <cJSON.h>
#include <lcm/eventlog.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include "firas/action.h"
#include "firas/bus.h"
#include "firas/log.h"
#include "firas/metrics.h"
#include "firas_mission_status_t.h"
#include "firas_scenario_msg_t.h"

static const char *summary_bin, *theta4_path;

#define DT_US 1000
#define END_US 3000000         /* last state, us */
#define OP2_US 1500000         /* op 2's first ACTION_STATUS */
#define TASK4_US 1550000       /* strategic's first task of op 2 */
static const int sat_from = 2000, sat_n = 10; /* ticks of op 2 whose command saturates */

typedef enum { V_MIXED, V_LIE, V_DONE, V_TASKS, V_RETRY } variant_t;

/* q(t): q0 -> qa (reached at 1.2 s) -> qb (reached at 2.7 s), cosine blends. */
static const double dqa[4] = {0.3, -0.2, 0.2, 0.1}, dqb[4] = {-0.4, 0.3, -0.1, 0.2};

static double blend(double t, double t0, double t1)
{
  if (t <= t0)
    return 0;
  if (t >= t1)
    return 1;
  return 0.5 - 0.5 * cos(M_PI * (t - t0) / (t1 - t0));
}

static void q_at(const firas_scenario_t *sc, double t, double q[4], double qd[4])
{
  double a = blend(t, 0, 1.2), b = blend(t, 1.5, 2.7);
  double da = a > 0 && a < 1 ? 0.5 * M_PI / 1.2 * sin(M_PI * t / 1.2) : 0;
  double db = b > 0 && b < 1 ? 0.5 * M_PI / 1.2 * sin(M_PI * (t - 1.5) / 1.2) : 0;
  for (int j = 0; j < 4; j++) {
    q[j] = sc->q0[j] + a * dqa[j] + b * dqb[j];
    qd[j] = da * dqa[j] + db * dqb[j];
  }
}

/* ---- writing a log ------------------------------------------------------ */

static lcm_eventlog_t *g_log;

static void write_event(int64_t utime, const char *ch, const void *data, int len)
{
  lcm_eventlog_event_t ev = {.timestamp = 1700000000000000LL + utime,
                             .channellen = (int32_t)strlen(ch), .datalen = len,
                             .channel = (char *)ch, .data = (void *)data};
  ck_assert_int_eq(lcm_eventlog_write_event(g_log, &ev), 0);
}

#define WRITE(type, ch, utime, msg)                                            \
  do {                                                                         \
    int n_ = type##_encoded_size(msg);                                         \
    void *b_ = malloc((size_t)n_);                                             \
    ck_assert(b_ && type##_encode(b_, 0, n_, msg) == n_);                      \
    write_event(utime, ch, b_, n_);                                            \
    free(b_);                                                                  \
  } while (0)

/* The tasks: id, from when (us), attractive point, gains. */
typedef struct {
  int64_t id, from_us;
  double goal[3], kp[3];
} task_plan_t;

static void put_task(const firas_scenario_t *sc, const task_plan_t *tp)
{
  double rho[4] = {0.2, 0.2, 0.2, 0.2};
  firas_exec_task_t t = {.utime = tp->from_us, .task_id = tp->id, .xi1 = 2, .xi2 = 30,
                         .tolerance = 0.005, .rest_speed = 0.002, .stall_time_s = 1,
                         .approach_speed = 0.2, .num_joints = sc->num_joints, .rho_q = rho};
  memcpy(t.goal, tp->goal, sizeof t.goal);
  memcpy(t.kp, tp->kp, sizeof t.kp);
  WRITE(firas_exec_task_t, FIRAS_CH_EXEC_TASK, tp->from_us, &t);
}

/* Action `id` carrying plan op `op`. */
static void put_action(const firas_scenario_t *sc, int op, int64_t id, int64_t utime)
{
  static firas_action_storage_t storage;
  firas_action_t a = {.utime = utime};
  ck_assert_int_eq(firas_action_from_op(&sc->plan[op], id, sc->num_joints, &storage, &a),
                   FIRAS_OK);
  WRITE(firas_action_t, FIRAS_CH_ACTION, utime, &a);
}

/* Strategic's status of action `id` at utime u: op 1 unlocks from 0.5 to
 * 0.9 s (gain weighting, freed) and is DONE from 1.3 s; op 2 ends
 * `end2` from 2.9 s. */
static void put_action_status(int64_t u, int64_t id, int end2, const double q[4])
{
  static int32_t active[2] = {0, 1};
  firas_unlock_attempt_t at = {.kind = FIRAS_UNLOCK_ATTEMPT_T_KIND_GAIN_WEIGHTING,
                               .task_id = 2, .start_utime = 500000, .end_utime = 0,
                               .kp = {600, 60, 60}, .point = {0}, .object = 0,
                               .distance_before = 0.2, .distance_after = 0.15,
                               .outcome = FIRAS_UNLOCK_ATTEMPT_T_OUTCOME_RUNNING};
  firas_action_status_t st = {.utime = u, .tick = u / DT_US, .action_id = id,
                              .state = FIRAS_ACTION_STATUS_T_STATE_RUNNING,
                              .detail = "running", .num_stages = 1, .num_active = 2,
                              .active = active, .num_active_psps = 7, .num_joints = 4,
                              .q = (double *)q, .holding = NULL};
  if (id == 1 && u >= 500000) {
    st.num_attempts = 1;
    st.attempts = &at;
    if (u < 900000) {
      st.state = FIRAS_ACTION_STATUS_T_STATE_UNLOCKING;
    } else {
      at.end_utime = 900000;
      at.outcome = FIRAS_UNLOCK_ATTEMPT_T_OUTCOME_FREED;
    }
  }
  if (id == 1 && u >= 1300000) {
    st.state = FIRAS_ACTION_STATUS_T_STATE_DONE;
    st.reason = FIRAS_ACTION_STATUS_T_REASON_GOAL_REACHED;
    st.detail = "goal reached";
  }
  if (id == 2 && u >= 2900000) {
    st.state = (int8_t)end2;
    st.reason = end2 == FIRAS_ACTION_STATUS_T_STATE_DONE
                    ? FIRAS_ACTION_STATUS_T_REASON_GOAL_REACHED
                    : FIRAS_ACTION_STATUS_T_REASON_STALLED_UNRESOLVED;
    st.detail = "the end";
  }
  WRITE(firas_action_status_t, FIRAS_CH_ACTION_STATUS, u, &st);
}

static char tmpdir[32];

static char *slurp(const char *path)
{
  FILE *f = fopen(path, "rb");
  ck_assert_ptr_nonnull(f);
  fseek(f, 0, SEEK_END);
  long n = ftell(f);
  fseek(f, 0, SEEK_SET);
  char *b = malloc((size_t)n + 1);
  ck_assert(b && fread(b, 1, (size_t)n, f) == (size_t)n);
  b[n] = 0;
  fclose(f);
  return b;
}

/* Theta 4 with a plan of two MOVEs to goal1 and goal2 (5 mm), written to
 * DIR/scenario.json and loaded into sc; returns its text. */
static char *write_scenario(const double g1[3], const double g2[3], firas_scenario_t *sc)
{
  char *text = slurp(theta4_path);
  cJSON *root = cJSON_Parse(text);
  free(text);
  ck_assert_ptr_nonnull(root);
  cJSON *plan = cJSON_CreateArray();
  for (int k = 0; k < 2; k++) {
    cJSON *op = cJSON_CreateObject();
    cJSON_AddStringToObject(op, "op", "move");
    cJSON_AddItemToObject(op, "goal", cJSON_CreateDoubleArray(k ? g2 : g1, 3));
    cJSON_AddNumberToObject(op, "tolerance", 0.005);
    cJSON_AddNumberToObject(op, "timeout", 8);
    cJSON_AddItemToArray(plan, op);
  }
  cJSON_ReplaceItemInObject(root, "plan", plan);
  text = cJSON_Print(root);
  cJSON_Delete(root);
  char path[64], err[FIRAS_ERR_LEN];
  snprintf(path, sizeof path, "%s/scenario.json", tmpdir);
  FILE *f = fopen(path, "w");
  ck_assert(f && fputs(text, f) >= 0 && fclose(f) == 0);
  ck_assert_msg(firas_scenario_load(path, sc, err, sizeof err) == FIRAS_OK, "%s", err);
  return text;
}

static firas_scenario_t sc;
static firas_model_t *model;
static firas_data_t *data;
static double x0[3], xa[3], xb[3]; /* the tool at q0, at qa, at qb */
static task_plan_t tasks[5];

static void tool_at(const double *q, double x[3])
{
  ck_assert_int_eq(firas_fk(model, data, q), FIRAS_OK);
  ck_assert_int_eq(firas_tool(model, data, x, NULL), FIRAS_OK);
}

/* The arm's tool points, the scenario of the variant and the task plan. */
static char *prepare(variant_t v)
{
  static firas_scenario_t base;
  char err[FIRAS_ERR_LEN];
  ck_assert_msg(firas_scenario_load(theta4_path, &base, err, sizeof err) == FIRAS_OK, "%s", err);
  firas_model_destroy(model);
  firas_data_destroy(data);
  ck_assert_int_eq(firas_model_create(&base, &model), FIRAS_OK);
  ck_assert_int_eq(firas_data_create(model, &data), FIRAS_OK);
  double q[4], qd[4];
  q_at(&base, 0, q, qd);
  tool_at(q, x0);
  q_at(&base, 1.4, q, qd);
  tool_at(q, xa);
  q_at(&base, 3.0, q, qd);
  tool_at(q, xb);
  double g2[3] = {xb[0] + (v == V_DONE || v == V_TASKS ? 0 : 0.05), xb[1], xb[2]};
  char *text = write_scenario(xa, g2, &sc);
  const double mid[3] = {0.5 * (x0[0] + xa[0]), 0, 0.5 * (x0[2] + xa[2]) + 0.1};
  const double *kp = sc.control.kp;
  task_plan_t t[5] = {
      {1, 0, {mid[0], mid[1], mid[2]}, {kp[0], kp[1], kp[2]}},
      {2, 500000, {xa[0], xa[1], xa[2]}, {10 * kp[0], kp[1], kp[2]}}, /* the attempt */
      {3, 900000, {xa[0], xa[1], xa[2]}, {kp[0], kp[1], kp[2]}},
      {4, TASK4_US, {0.5 * (xa[0] + g2[0]), 0, 0.5 * (xa[2] + g2[2])}, {kp[0], kp[1], kp[2]}},
      {5, 2200000, {g2[0], g2[1], g2[2]}, {kp[0], kp[1], kp[2]}}};
  if (v == V_TASKS) { /* one task per op, each on its op's goal */
    t[0] = (task_plan_t){1, 0, {xa[0], xa[1], xa[2]}, {kp[0], kp[1], kp[2]}};
    t[1] = (task_plan_t){2, OP2_US, {g2[0], g2[1], g2[2]}, {kp[0], kp[1], kp[2]}};
  }
  memcpy(tasks, t, sizeof tasks);
  return text;
}

static int64_t task_at(variant_t v, int64_t u)
{
  int n = v == V_TASKS ? 2 : 5, k = 0;
  while (k + 1 < n && tasks[k + 1].from_us <= u)
    k++;
  return k;
}

/* Writes the variant's log into DIR/run.lcmlog; returns its path. */
static const char *make_log(variant_t v)
{
  static char path[64];
  snprintf(path, sizeof path, "%s/run.lcmlog", tmpdir);
  char *json = prepare(v);
  remove(path);
  g_log = lcm_eventlog_create(path, "w");
  ck_assert_ptr_nonnull(g_log);
  firas_scenario_msg_t sm = {.utime = 0, .name = sc.name, .path = (char *)"scenario.json",
                             .json = json};
  WRITE(firas_scenario_msg_t, FIRAS_CH_SCENARIO, 0, &sm);
  int end2 = v == V_MIXED ? FIRAS_ACTION_STATUS_T_STATE_LOCKED : FIRAS_ACTION_STATUS_T_STATE_DONE;
  int64_t last_task = -1;
  for (int64_t u = 0; u <= END_US; u += DT_US) {
    int64_t tick = u / DT_US;
    double q[4], qd[4], tau[4] = {1, 1, 1, 1};
    q_at(&sc, u * 1e-6, q, qd);
    int k = (int)task_at(v, u);
    if (k != last_task)
      put_task(&sc, &tasks[k]);
    last_task = k;
    if (v != V_TASKS && (u == 0 || u == OP2_US))
      put_action(&sc, u == 0 || v == V_RETRY ? 0 : 1, u == 0 ? 1 : 2, u);
    if (v != V_TASKS && u % 100000 == 0)
      put_action_status(u, u < OP2_US ? 1 : 2, end2, q);
    firas_arm_state_t s = {.utime = u, .tick = tick, .num_joints = 4, .q = q, .qd = qd,
                           .tau = tau, .commands_applied = tick, .min_distance = 1e9,
                           .closest_link = -1, .closest_object = -1};
    WRITE(firas_arm_state_t, FIRAS_CH_ARM_STATE, u, &s);
    if (tick >= sat_from && tick < sat_from + sat_n)
      tau[0] = sc.joints[0].effort;
    firas_arm_command_t c = {.utime = u, .tick = tick, .task_id = tasks[k].id,
                             .num_joints = 4, .tau = tau};
    WRITE(firas_arm_command_t, FIRAS_CH_ARM_COMMAND, u, &c);
  }
  lcm_eventlog_destroy(g_log);
  free(json);
  return path;
}

static firas_log_t *lg;
static firas_run_metrics_t m;

static void metrics_of(variant_t v)
{
  firas_log_destroy(lg);
  ck_assert_int_eq(firas_log_load(make_log(v), NULL, &lg), FIRAS_OK);
  ck_assert_int_eq(lg->num_undecoded, 0);
  ck_assert_int_eq(firas_run_metrics(&sc, model, data, lg, &m), FIRAS_OK);
}

static double dist3(const double a[3], const double b[3])
{
  return sqrt(pow(a[0] - b[0], 2) + pow(a[1] - b[1], 2) + pow(a[2] - b[2], 2));
}

/* Path length and first time within tol of goal over states [t0, t1] (us),
 * recomputed from q(t) here. */
static void expected(int64_t t0, int64_t t1, const double goal[3], double tol,
                     double *path, double *ttt)
{
  double prev[3], x[3], q[4], qd[4];
  *path = 0;
  *ttt = -1;
  for (int64_t u = t0; u <= t1; u += DT_US) {
    q_at(&sc, u * 1e-6, q, qd);
    tool_at(q, x);
    if (u > t0)
      *path += dist3(x, prev);
    if (*ttt < 0 && dist3(x, goal) <= tol)
      *ttt = (u - t0) * 1e-6;
    memcpy(prev, x, sizeof prev);
  }
}

START_TEST(ops_segments_and_figures)
{
  metrics_of(V_MIXED);
  ck_assert_int_eq(lg->num_actions, 2);
  ck_assert_int_eq(m.num_ops, 2);
  const firas_op_metrics_t *o1 = &m.ops[0], *o2 = &m.ops[1];
  ck_assert_int_eq(o1->action_id, 1);
  ck_assert_int_eq(o2->action_id, 2);
  ck_assert_int_eq(o1->plan_op, 0);
  ck_assert_int_eq(o2->plan_op, 1);
  /* Segments: [0, 1.5 s) and [1.5 s, 3 s], every state. */
  ck_assert_int_eq(o1->num_states, OP2_US / DT_US);
  ck_assert_int_eq(o2->num_states, (END_US - OP2_US) / DT_US + 1);
  ck_assert_int_eq(o1->fig.first_tick, 0);
  ck_assert_int_eq(o1->fig.last_tick, OP2_US / DT_US - 1);
  ck_assert_int_eq(o2->fig.first_tick, OP2_US / DT_US);
  /* Tasks: 1, 2, 3 in op 1; 3 (still in force), 4, 5 in op 2. */
  ck_assert_int_eq(m.num_tasks, 5);
  ck_assert_int_eq(o1->num_tasks, 3);
  ck_assert_int_eq(o2->num_tasks, 3);
  ck_assert_int_eq(o2->first_task_id, 3);
  ck_assert_int_eq(o2->last_task_id, 5);
  /* Goals from the ACTIONs, distances from ARM_STATE with the model. */
  ck_assert_double_eq(o1->tolerance, 0.005);
  ck_assert_double_eq_tol(dist3(o1->fig.goal, xa), 0, 1e-15);
  ck_assert_double_eq_tol(dist3(o1->fig.start, x0), 0, 1e-12);
  ck_assert_double_eq_tol(o1->fig.straight, dist3(x0, xa), 1e-12);
  ck_assert_double_le(o1->fig.final_distance, 1e-12);
  ck_assert_double_eq_tol(o2->fig.final_distance, 0.05, 1e-9);
  ck_assert_int_eq(o1->reached, 1);
  ck_assert_int_eq(o2->reached, 0);
  double path, ttt;
  expected(0, OP2_US - DT_US, xa, 0.005, &path, &ttt);
  ck_assert_double_eq_tol(o1->fig.path_length, path, 1e-9);
  ck_assert_double_eq_tol(o1->fig.time_to_tolerance_s, ttt, 1e-9);
  ck_assert_double_gt(ttt, 0.9);
  ck_assert_double_eq_tol(o1->fig.settling_time_s, ttt, 1e-9);
  expected(OP2_US, END_US, o2->fig.goal, 0.005, &path, &ttt);
  ck_assert_double_eq_tol(o2->fig.path_length, path, 1e-9);
  ck_assert_double_eq(o2->fig.time_to_tolerance_s, -1);
  ck_assert_int_eq(o1->fig.saturated_ticks, 0);
  ck_assert_int_eq(o2->fig.saturated_ticks, sat_n);
  /* What strategic said last. */
  ck_assert_int_eq(o1->last_status->state, FIRAS_ACTION_STATUS_T_STATE_DONE);
  ck_assert_int_eq(o1->last_status->num_attempts, 1);
  ck_assert_int_eq(o1->last_status->attempts[0].outcome, FIRAS_UNLOCK_ATTEMPT_T_OUTCOME_FREED);
  ck_assert_int_eq(o2->last_status->state, FIRAS_ACTION_STATUS_T_STATE_LOCKED);
}
END_TEST

/* An op's energy rise counts only steps under one task: the jump of H when
 * the attempt's 10x gain comes in is not a rise of the law's energy. */
START_TEST(ops_energy_within_tasks)
{
  metrics_of(V_MIXED);
  const firas_op_metrics_t *o1 = &m.ops[0];
  /* Tasks 1 and 2 lie inside op 1; task 3 runs on into op 2. */
  for (int i = 0; i < 3; i++)
    ck_assert_int_eq(m.tasks[i].task_id, i + 1);
  double inside = fmax(m.tasks[0].max_energy_rise, m.tasks[1].max_energy_rise);
  ck_assert_double_ge(o1->fig.max_energy_rise, inside);
  ck_assert_double_le(o1->fig.max_energy_rise, fmax(inside, m.tasks[2].max_energy_rise));
  /* H of task 2 at its first state against task 1's at the state before. */
  int64_t u = tasks[1].from_us;
  double q[4], qd[4], x[3], xp[3];
  q_at(&sc, u * 1e-6, q, qd);
  tool_at(q, x);
  q_at(&sc, (u - DT_US) * 1e-6, q, qd);
  tool_at(q, xp);
  double jump = 0;
  for (int i = 0; i < 3; i++)
    jump += 0.5 * tasks[1].kp[i] * pow(x[i] - tasks[1].goal[i], 2) -
            0.5 * tasks[0].kp[i] * pow(xp[i] - tasks[0].goal[i], 2);
  ck_assert_double_gt(jump, 1);
  ck_assert_double_lt(o1->fig.max_energy_rise, 0.1 * jump);
}
END_TEST

/* Runs firas-summary on the log; returns its exit status and its JSON. */
static int summary_of(variant_t v, cJSON **json)
{
  const char *log = make_log(v);
  char cmd[512], out[64];
  snprintf(out, sizeof out, "%s/summary.json", tmpdir);
  remove(out);
  snprintf(cmd, sizeof cmd, "'%s' --log '%s' --json '%s' > '%s/stdout.txt' 2>&1",
           summary_bin, log, out, tmpdir);
  int rc = system(cmd);
  ck_assert(WIFEXITED(rc));
  char *text = slurp(out);
  *json = cJSON_Parse(text);
  free(text);
  ck_assert_ptr_nonnull(*json);
  return WEXITSTATUS(rc);
}

static const char *str(const cJSON *o, const char *key)
{
  const cJSON *it = cJSON_GetObjectItemCaseSensitive(o, key);
  ck_assert_msg(cJSON_IsString(it), "no string \"%s\"", key);
  return it->valuestring;
}

static double num(const cJSON *o, const char *key)
{
  const cJSON *it = cJSON_GetObjectItemCaseSensitive(o, key);
  ck_assert_msg(cJSON_IsNumber(it), "no number \"%s\"", key);
  return it->valuedouble;
}

static int truth(const cJSON *o, const char *key)
{
  const cJSON *it = cJSON_GetObjectItemCaseSensitive(o, key);
  ck_assert_msg(cJSON_IsBool(it), "no bool \"%s\"", key);
  return cJSON_IsTrue(it);
}

START_TEST(summary_per_op)
{
  cJSON *j;
  ck_assert_int_eq(summary_of(V_MIXED, &j), 1);
  ck_assert_str_eq(str(j, "judged_by"), "ops");
  ck_assert_str_eq(str(j, "outcome"), "failed");
  const cJSON *ops = cJSON_GetObjectItem(j, "ops");
  ck_assert_int_eq(cJSON_GetArraySize(ops), 2);
  ck_assert_int_eq(cJSON_GetArraySize(cJSON_GetObjectItem(j, "tasks")), 5);
  const cJSON *o1 = cJSON_GetArrayItem(ops, 0), *o2 = cJSON_GetArrayItem(ops, 1);
  ck_assert(truth(o1, "reached"));
  ck_assert(!truth(o2, "reached"));
  ck_assert_str_eq(str(o1, "op"), "MOVE");
  ck_assert_str_eq(str(o1, "strategic_state"), "DONE");
  ck_assert_str_eq(str(o1, "strategic_reason"), "GOAL_REACHED");
  ck_assert_str_eq(str(o2, "strategic_state"), "LOCKED");
  ck_assert_str_eq(str(o2, "strategic_reason"), "STALLED_UNRESOLVED");
  ck_assert_str_eq(str(o2, "strategic_detail"), "the end");
  ck_assert_int_eq((int)num(o1, "tasks"), 3);
  ck_assert_int_eq((int)num(o1, "num_attempts"), 1);
  ck_assert_int_eq((int)num(o1, "num_active_psps"), 7);
  ck_assert_int_eq((int)num(o2, "saturated_ticks"), sat_n);
  ck_assert_double_eq_tol(num(o2, "final_distance_m"), 0.05, 1e-9);
  const cJSON *a = cJSON_GetArrayItem(cJSON_GetObjectItem(o1, "attempts"), 0);
  ck_assert_str_eq(str(a, "kind"), "GAIN_WEIGHTING");
  ck_assert_str_eq(str(a, "outcome"), "FREED");
  cJSON_Delete(j);
}
END_TEST

/* Ground truth decides: strategic's DONE on an op 5 cm from its goal is
 * not done; both reached and DONE is. */
START_TEST(summary_verdict)
{
  cJSON *j;
  ck_assert_int_eq(summary_of(V_LIE, &j), 1);
  ck_assert_str_eq(str(j, "outcome"), "failed");
  ck_assert_str_eq(str(cJSON_GetArrayItem(cJSON_GetObjectItem(j, "ops"), 1), "strategic_state"),
                   "DONE");
  cJSON_Delete(j);
  ck_assert_int_eq(summary_of(V_DONE, &j), 0);
  ck_assert_str_eq(str(j, "outcome"), "done");
  cJSON_Delete(j);
  /* Action 2 carries op 1 again (a retry): op 2 never ran. */
  ck_assert_int_eq(summary_of(V_RETRY, &j), 1);
  ck_assert_str_eq(str(j, "outcome"), "failed");
  ck_assert_int_eq((int)num(cJSON_GetArrayItem(cJSON_GetObjectItem(j, "ops"), 1), "plan_op"), 0);
  cJSON_Delete(j);
  char path[64];
  snprintf(path, sizeof path, "%s/stdout.txt", tmpdir);
  char *said = slurp(path);
  ck_assert_msg(strstr(said, "plan op 2: no action carried it"), "%s", said);
  free(said);
}
END_TEST

/* No ACTION_STATUS: per task, as before (one task per op, each reached). */
START_TEST(summary_per_task_without_strategic)
{
  metrics_of(V_TASKS);
  ck_assert_int_eq(m.num_ops, 0);
  ck_assert_int_eq(m.num_tasks, 2);
  ck_assert_double_le(m.tasks[0].final_distance, 1e-12);
  cJSON *j;
  ck_assert_int_eq(summary_of(V_TASKS, &j), 0);
  ck_assert_str_eq(str(j, "judged_by"), "tasks");
  ck_assert_str_eq(str(j, "outcome"), "done");
  ck_assert_int_eq(cJSON_GetArraySize(cJSON_GetObjectItem(j, "ops")), 0);
  ck_assert_int_eq(cJSON_GetArraySize(cJSON_GetObjectItem(j, "tasks")), 2);
  ck_assert(truth(cJSON_GetArrayItem(cJSON_GetObjectItem(j, "tasks"), 0), "reached"));
  cJSON_Delete(j);
}
END_TEST

/* A task per state: FIRAS_METRICS_MAX_TASKS of them are counted whole, one
 * more is an error naming the cap, never a truncation. */
START_TEST(task_cap_is_an_error)
{
  prepare(V_MIXED);
  static char path[64];
  snprintf(path, sizeof path, "%s/many.lcmlog", tmpdir);
  for (int extra = 0; extra <= 1; extra++) {
    remove(path);
    g_log = lcm_eventlog_create(path, "w");
    ck_assert_ptr_nonnull(g_log);
    double q[4], qd[4], tau[4] = {0};
    q_at(&sc, 0, q, qd);
    for (int k = 0; k < FIRAS_METRICS_MAX_TASKS + extra; k++) {
      task_plan_t t = {k + 1, k * DT_US, {xa[0], xa[1], xa[2]}, {60, 60, 60}};
      put_task(&sc, &t);
      firas_arm_state_t s = {.utime = k * DT_US, .tick = k, .num_joints = 4, .q = q,
                             .qd = qd, .tau = tau, .closest_object = -1};
      WRITE(firas_arm_state_t, FIRAS_CH_ARM_STATE, k * DT_US, &s);
      firas_arm_command_t c = {.utime = k * DT_US, .tick = k, .task_id = k + 1,
                               .num_joints = 4, .tau = tau};
      WRITE(firas_arm_command_t, FIRAS_CH_ARM_COMMAND, k * DT_US, &c);
    }
    lcm_eventlog_destroy(g_log);
    firas_log_destroy(lg);
    ck_assert_int_eq(firas_log_load(path, NULL, &lg), FIRAS_OK);
    firas_status_t st = firas_run_metrics(&sc, model, data, lg, &m);
    if (!extra) {
      ck_assert_int_eq(st, FIRAS_OK);
      ck_assert_int_eq(m.num_tasks, FIRAS_METRICS_MAX_TASKS);
    } else {
      ck_assert_int_eq(st, FIRAS_ERR_SIZE);
      ck_assert_ptr_nonnull(strstr(m.error, "FIRAS_METRICS_MAX_TASKS"));
      /* firas-summary says so and fails (bad input), with no summary. */
      char cmd[512], err[64];
      snprintf(err, sizeof err, "%s/stderr.txt", tmpdir);
      snprintf(cmd, sizeof cmd, "'%s' --scenario '%s/scenario.json' --log '%s' >/dev/null 2>'%s'",
               summary_bin, tmpdir, path, err);
      int rc = system(cmd);
      ck_assert(WIFEXITED(rc) && WEXITSTATUS(rc) == 2);
      char *said = slurp(err);
      ck_assert_msg(strstr(said, "FIRAS_METRICS_MAX_TASKS"), "stderr: %s", said);
      free(said);
    }
  }
}
END_TEST

static void setup(void)
{
  strcpy(tmpdir, "/tmp/firas-ops.XXXXXX");
  ck_assert_ptr_nonnull(mkdtemp(tmpdir));
}

static void teardown(void)
{
  firas_log_destroy(lg);
  lg = NULL;
  char cmd[96];
  if (getenv("FIRAS_TEST_KEEP")) { /* to look at the last log and summary */
    fprintf(stderr, "test_tools_ops: kept %s\n", tmpdir);
    return;
  }
  snprintf(cmd, sizeof cmd, "rm -rf '%s'", tmpdir);
  if (system(cmd) != 0)
    fprintf(stderr, "test_tools_ops: could not remove %s\n", tmpdir);
}

/* ---- whose MISSION_STATUS is the run's ---------------------------------- */

/* One decision's status every 250 ms (the logger's time = its utime). */
static void put_mission(int64_t u, int64_t instance, int64_t run_id, int8_t outcome)
{
  firas_mission_status_t ms = {.utime = u, .sequence = 1, .outcome = outcome,
                               .current_op = -1, .failed_op = -1, .detail = (char *)"-",
                               .run_id = run_id, .instance_id = instance};
  WRITE(firas_mission_status_t, FIRAS_CH_MISSION_STATUS, u, &ms);
}

/* A decision's statuses from `from` to `to` µs, its last `last` (RUNNING:
 * it dies there), of run run_id (0: it heard none). */
typedef struct {
  int64_t instance, run_id, from, to;
  int8_t last;
} speaker_t;

#define RUN_R 0x77
#define RUNNING FIRAS_MISSION_STATUS_T_OUTCOME_RUNNING

/* The mission the log's reader takes from the decisions' statuses. */
static const firas_mission_status_t *mission_of(const speaker_t *sp, int n)
{
  static char path[64];
  snprintf(path, sizeof path, "%s/mission.lcmlog", tmpdir);
  remove(path);
  g_log = lcm_eventlog_create(path, "w");
  ck_assert_ptr_nonnull(g_log);
  for (int64_t u = 0; u <= 5000000; u += 250000)
    for (int k = 0; k < n; k++)
      if (u >= sp[k].from && u <= sp[k].to)
        put_mission(u + k, sp[k].instance, sp[k].run_id, u == sp[k].to ? sp[k].last : RUNNING);
  lcm_eventlog_destroy(g_log);
  firas_log_destroy(lg);
  ck_assert_int_eq(firas_log_load(path, NULL, &lg), FIRAS_OK);
  const firas_mission_status_t *ms = firas_log_mission(lg);
  ck_assert_ptr_nonnull(ms);
  return ms;
}

/* The decision that holds (the first) stays the run's once it ended the
 * mission, whoever speaks after it (a refused second decision outliving
 * it); one that died mid-mission gives way to its restart after 1 s of
 * silence (FIRAS_HOLDER_SILENT_NS), never to a second one while it lives. */
START_TEST(mission_of_the_holding_decision)
{
  const int8_t done = FIRAS_MISSION_STATUS_T_OUTCOME_DONE;
  const int8_t failed = FIRAS_MISSION_STATUS_T_OUTCOME_FAILED;
  const speaker_t a_done[] = {{0xa, RUN_R, 0, 2000000, done}, {0xb, RUN_R, 1000000, 5000000, failed}};
  const firas_mission_status_t *ms = mission_of(a_done, 2);
  ck_assert_int_eq(ms->instance_id, 0xa);
  ck_assert_int_eq(ms->outcome, done);
  /* A killed at 1 s, restarted as B */
  const speaker_t restart[] = {{0xa, RUN_R, 0, 1000000, RUNNING}, {0xb, RUN_R, 2500000, 5000000, failed}};
  ck_assert_int_eq(mission_of(restart, 2)->instance_id, 0xb);
  /* A alive throughout: B refused */
  const speaker_t rival[] = {{0xa, RUN_R, 0, 5000000, RUNNING}, {0xb, RUN_R, 1000000, 5000000, failed}};
  ck_assert_int_eq(mission_of(rival, 2)->instance_id, 0xa);
}
END_TEST

/* A decision of no run (run_id 0: a replayed log's first seconds, or a
 * second decision never addressed) takes no binding: heard before the
 * run's own, it does not hold that one off (its DONE 0.5 s later is the
 * mission); heard after it, its FAILED is not the run's. Alone (a mission
 * that never reached strategic), its statuses are the mission. */
START_TEST(mission_of_no_run_binds_nothing)
{
  const int8_t done = FIRAS_MISSION_STATUS_T_OUTCOME_DONE;
  const int8_t failed = FIRAS_MISSION_STATUS_T_OUTCOME_FAILED;
  const speaker_t replayed_first[] = {{0xc, 0, 0, 5000000, RUNNING},
                                      {0xa, RUN_R, 250000, 750000, done}};
  const firas_mission_status_t *ms = mission_of(replayed_first, 2);
  ck_assert_int_eq(ms->instance_id, 0xa);
  ck_assert_int_eq(ms->outcome, done);
  const speaker_t second_after[] = {{0xa, RUN_R, 0, 3000000, done}, {0xb, 0, 500000, 4000000, failed}};
  ms = mission_of(second_after, 2);
  ck_assert_int_eq(ms->instance_id, 0xa);
  ck_assert_int_eq(ms->outcome, done);
  const speaker_t alone[] = {{0xd, 0, 0, 3000000, failed}};
  ms = mission_of(alone, 1);
  ck_assert_int_eq(ms->instance_id, 0xd);
  ck_assert_int_eq(ms->outcome, failed);
}
END_TEST

/* ---- whose states and actions are the run's ----------------------------- */

static void put_run_state(int64_t u, int64_t run_id)
{
  double q[4] = {0}, qd[4] = {0}, tau[4] = {0};
  firas_arm_state_t s = {.utime = u, .tick = u / DT_US, .num_joints = 4, .q = q, .qd = qd,
                         .tau = tau, .closest_object = -1, .run_id = run_id,
                         .holder_id = run_id == RUN_R ? 0xc0 : 0xc1};
  WRITE(firas_arm_state_t, FIRAS_CH_ARM_STATE, u, &s);
}

/* The live plant R pauses 300 ms at 0.3 s (a stalled lockstep plant:
 * longer than a live receiver's FIRAS_PLANT_GONE_NS) while a replayed
 * log's plant O speaks from 0.1 s to 1.5 s, outliving R (gone at 1 s); a
 * restarted plant N from 2 s. The log follows R, then N, never O.
 * Decision 0xd (named by R's ACTION_STATUS) and the replayed one 0xe
 * (its first ACTIONs name no run) both send action 1: 0xd's is the run's;
 * of the statuses, only the holders' down the chain: execution 0xc0 (the
 * states' holder), strategic 0x5a (0xc0's task holder), not a refused
 * execution's or strategic's. */
START_TEST(log_follows_the_run_not_a_replay)
{
  static char path[64];
  snprintf(path, sizeof path, "%s/replayed.lcmlog", tmpdir);
  remove(path);
  g_log = lcm_eventlog_create(path, "w");
  ck_assert_ptr_nonnull(g_log);
  prepare(V_MIXED);
  int live = 0, restarted = 0;
  for (int64_t u = 0; u <= 2200000; u += DT_US) {
    if (u <= 1000000 && (u < 300000 || u >= 600000))
      put_run_state(u, RUN_R), live++;
    if (u >= 100000 && u <= 1500000)
      put_run_state(u + 1, 0x0d);
    if (u >= 2000000)
      put_run_state(u, 0x4e), restarted++;
    for (int k = 0; u == 50000 && k < 2; k++) {
      static firas_action_storage_t storage;
      firas_action_t a = {.utime = u};
      ck_assert_int_eq(firas_action_from_op(&sc.plan[0], 1, sc.num_joints, &storage, &a),
                       FIRAS_OK);
      a.instance_id = k ? 0xe : 0xd;
      WRITE(firas_action_t, FIRAS_CH_ACTION, u + k, &a);
    }
    if (u == 60000) /* the refused execution 0xc9 names the refused strategic */
      for (int k = 0; k < 2; k++) {
        firas_exec_status_t es = {.utime = u, .task_id = 1, .state = FIRAS_EXEC_STATUS_T_MOVING,
                                  .run_id = RUN_R, .instance_id = k ? 0xc9 : 0xc0,
                                  .task_holder_id = k ? 0x5b : 0x5a};
        WRITE(firas_exec_status_t, FIRAS_CH_EXEC_STATUS, u + k, &es);
      }
    if (u == 70000) /* the holder strategic 0x5a's word, then the refused 0x5b's */
      for (int k = 0; k < 2; k++) {
        double q[4] = {0};
        firas_action_status_t st = {
            .utime = u, .action_id = 1,
            .state = k ? FIRAS_ACTION_STATUS_T_STATE_FAILED : FIRAS_ACTION_STATUS_T_STATE_RUNNING,
            .reason = k ? FIRAS_ACTION_STATUS_T_REASON_NOT_IN_CONTROL : 0, .detail = (char *)"-",
            .num_stages = 1, .num_joints = 4, .q = q, .run_id = RUN_R,
            .instance_id = k ? 0x5b : 0x5a, .action_holder_id = 0xd};
        WRITE(firas_action_status_t, FIRAS_CH_ACTION_STATUS, u + k, &st);
      }
  }
  lcm_eventlog_destroy(g_log);
  firas_log_destroy(lg);
  ck_assert_int_eq(firas_log_load(path, NULL, &lg), FIRAS_OK);
  ck_assert_int_eq(lg->num_undecoded, 0);
  ck_assert_int_eq(lg->num_states, live + restarted);
  for (int i = 0; i < lg->num_states; i++)
    ck_assert(lg->states[i].run_id != 0x0d);
  ck_assert_int_eq(lg->num_statuses, 1);
  ck_assert_int_eq(lg->statuses[0].instance_id, 0xc0);
  ck_assert_int_eq(lg->num_action_statuses, 1);
  ck_assert_int_eq(lg->action_statuses[0].instance_id, 0x5a);
  ck_assert_int_eq(lg->num_actions, 1);
  ck_assert_int_eq(firas_log_action(lg, 1)->instance_id, 0xd);
}
END_TEST

int firas_test_args(int argc, char **argv, const char **only_case)
{
  (void)only_case;
  if (argc != 3) {
    fprintf(stderr, "usage: test_tools_ops FIRAS_SUMMARY THETA4.json\n");
    return 2;
  }
  summary_bin = argv[1];
  theta4_path = argv[2];
  return -1;
}

const firas_tcase_t firas_tcases[] = {
    {"tools_ops", "metrics", 60, setup, teardown,
     {FIRAS_TEST(ops_segments_and_figures), FIRAS_TEST(ops_energy_within_tasks),
      FIRAS_TEST(task_cap_is_an_error)}},
    {"tools_ops", "summary", 60, setup, teardown,
     {FIRAS_TEST(summary_per_op), FIRAS_TEST(summary_verdict),
      FIRAS_TEST(summary_per_task_without_strategic)}},
    {"tools_ops", "mission", 60, setup, teardown, {FIRAS_TEST(mission_of_the_holding_decision),
                                                   FIRAS_TEST(mission_of_no_run_binds_nothing),
                                                   FIRAS_TEST(log_follows_the_run_not_a_replay)}},
    {NULL}};
