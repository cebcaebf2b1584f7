/* The ACTION codec (lcmtypes/include/firas/action.h): every kind of plan
 * operation, as the scenario loader reads it, survives op -> message ->
 * LCM bytes -> message -> op bit for bit; every kind of bad message is
 * rejected with its reason; hostile counts are rejected before any array
 * is read; nothing allocates. Linked with --wrap=malloc/calloc/realloc to
 * count allocations. */
#include "check_main.h"
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include "firas/action.h"

#ifndef FIRAS_TEST_DATA_DIR
#error "FIRAS_TEST_DATA_DIR must name tests/data"
#endif

extern long alloc_counter; /* tests/alloc_counter.c (linked with --wrap) */

static firas_scenario_t g_sc; /* tests/data/plan_ops.json: ram, one op of each kind */
static firas_action_storage_t g_store;
static firas_plan_op_t g_out;
static double g_lo[FIRAS_MAX_JOINTS], g_hi[FIRAS_MAX_JOINTS];

static void load(void)
{
  char err[FIRAS_ERR_LEN];
  ck_assert_msg(firas_scenario_load(FIRAS_TEST_DATA_DIR "/plan_ops.json", &g_sc,
                                    err, sizeof err) == FIRAS_OK, "%s", err);
  for (int j = 0; j < g_sc.num_joints; j++) {
    g_lo[j] = g_sc.joints[j].lower;
    g_hi[j] = g_sc.joints[j].upper;
  }
}

/* msg -> LCM bytes -> msg -> op; returns to_op's status (why: its reason). */
static firas_status_t through_the_wire(const firas_action_t *msg,
                                       firas_plan_op_t *out, char *why, size_t len)
{
  static char buf[1 << 16];
  const int n = firas_action_t_encoded_size(msg);
  ck_assert_int_le(n, (int)sizeof buf);
  ck_assert_int_eq(firas_action_t_encode(buf, 0, n, msg), n);
  firas_action_t back;
  ck_assert_int_eq(firas_action_t_decode(buf, 0, n, &back), n);
  firas_status_t st = firas_action_to_op(&back, g_sc.num_joints, g_lo, g_hi, out,
                                         why, len);
  firas_action_t_decode_cleanup(&back);
  return st;
}

START_TEST(round_trip_every_op_kind)
{
  load();
  ck_assert_int_eq(g_sc.num_ops, 3);
  /* what the file gives: the kinds and their optional parts */
  ck_assert_int_eq(g_sc.plan[0].op, FIRAS_OP_MOVE);
  ck_assert_int_eq(g_sc.plan[0].attitude.kind, FIRAS_ATTITUDE_AXIS);
  ck_assert_int_eq(g_sc.plan[0].num_via, 2);
  ck_assert_int_eq(g_sc.plan[0].via[1].has_q, 1);
  ck_assert_int_eq(g_sc.plan[1].op, FIRAS_OP_PATH);
  ck_assert_int_eq(g_sc.plan[1].num_path, 2);
  ck_assert_int_eq(g_sc.plan[2].op, FIRAS_OP_HOLD);
  ck_assert_int_eq(g_sc.plan[2].via[0].has_q, 1);
  for (int k = 0; k < g_sc.num_ops; k++) {
    const firas_plan_op_t *op = &g_sc.plan[k];
    firas_action_t msg;
    memset(&msg, 0, sizeof msg);
    msg.utime = 123456789;
    ck_assert_int_eq(firas_action_from_op(op, k + 1, g_sc.num_joints, &g_store, &msg),
                     FIRAS_OK);
    ck_assert_int_eq(msg.utime, 123456789); /* kept */
    ck_assert_int_eq(msg.action_id, k + 1);
    static const int codes[] = {FIRAS_ACTION_T_OP_MOVE, FIRAS_ACTION_T_OP_PATH,
                                FIRAS_ACTION_T_OP_HOLD};
    ck_assert_int_eq(msg.op, codes[k]);
    ck_assert_int_eq(msg.num_joints, k == 1 ? 0 : g_sc.num_joints);
    char why[200] = "";
    firas_status_t st = through_the_wire(&msg, &g_out, why, sizeof why);
    ck_assert_msg(st == FIRAS_OK, "op %d rejected: %s", k, why);
    g_out.retries = op->retries; /* decision's own budget: not in an ACTION */
    ck_assert_msg(memcmp(op, &g_out, sizeof *op) == 0, "op %d differs", k);
  }
  /* a frame attitude (no file op has one) */
  firas_plan_op_t op = g_sc.plan[2];
  memset(&op.attitude, 0, sizeof op.attitude);
  op.attitude.kind = FIRAS_ATTITUDE_FRAME;
  op.attitude.rpy[0] = 0.1, op.attitude.rpy[1] = -0.2, op.attitude.rpy[2] = 3;
  op.attitude.angle = 0.05, op.attitude.gain = 7;
  firas_action_t msg;
  memset(&msg, 0, sizeof msg);
  ck_assert_int_eq(firas_action_from_op(&op, 9, g_sc.num_joints, &g_store, &msg), FIRAS_OK);
  ck_assert_int_eq(through_the_wire(&msg, &g_out, NULL, 0), FIRAS_OK);
  g_out.retries = op.retries;
  ck_assert(memcmp(&op, &g_out, sizeof op) == 0);
}
END_TEST

/* The comparison above sees a one-ulp change anywhere: it can fail. */
START_TEST(round_trip_sees_one_ulp)
{
  load();
  for (int which = 0; which < 4; which++) {
    const firas_plan_op_t *op = &g_sc.plan[which == 1 ? 1 : 0];
    firas_action_t msg;
    memset(&msg, 0, sizeof msg);
    ck_assert_int_eq(firas_action_from_op(op, 1, g_sc.num_joints, &g_store, &msg),
                     FIRAS_OK);
    if (which == 0)
      g_store.via_posture[1][5] = nextafter(g_store.via_posture[1][5], 1);
    else if (which == 1)
      g_store.path_tolerance[0] = nextafter(g_store.path_tolerance[0], 1);
    else if (which == 2)
      msg.attitude_gain = nextafter(msg.attitude_gain, 10);
    else
      msg.unlock_time_s = nextafter(msg.unlock_time_s, 100);
    char why[200] = "";
    ck_assert_msg(through_the_wire(&msg, &g_out, why, sizeof why) == FIRAS_OK, "%s", why);
    ck_assert_msg(memcmp(op, &g_out, sizeof *op) != 0, "change %d unseen", which);
  }
}
END_TEST

/* ---- bad messages: one fault each, its status and its reason */
#define N 6
static double m_path[3][3] = {{0.4, 0.2, 0.4}, {0.35, 0.25, 0.45}, {0.3, 0.3, 0.5}};
static double m_path_tol[3] = {0.02, 0.02, 0.005};
static double *m_path_rows[3];
static double m_via[2][3] = {{0.45, 0.1, 0.5}, {0.5, 0.05, 0.45}};
static int8_t m_has[2] = {0, 1};
static double m_posture[2][N] = {{0}, {0.2, 0.5, -0.1, 1.0, 0.3, -0.2}};
static double *m_via_rows[2], *m_posture_rows[2];

/* A valid action of kind `op` with an axis attitude, and for MOVE two via
 * points, the second with a posture. The arrays are rebuilt each time. */
static firas_action_t good_action(int op)
{
  static const double path0[3][3] = {{0.4, 0.2, 0.4}, {0.35, 0.25, 0.45}, {0.3, 0.3, 0.5}};
  memcpy(m_path, path0, sizeof m_path);
  m_path_tol[0] = m_path_tol[1] = 0.02, m_path_tol[2] = 0.005;
  m_via[0][0] = 0.45, m_via[1][0] = 0.5;
  m_has[0] = 0, m_has[1] = 1;
  const double q[N] = {0.2, 0.5, -0.1, 1.0, 0.3, -0.2};
  memcpy(m_posture[1], q, sizeof q);
  for (int i = 0; i < 3; i++) m_path_rows[i] = m_path[i];
  for (int i = 0; i < 2; i++) m_via_rows[i] = m_via[i], m_posture_rows[i] = m_posture[i];
  firas_action_t a;
  memset(&a, 0, sizeof a);
  a.utime = 5000000;
  a.action_id = 4;
  a.op = (int8_t)op;
  a.goal[0] = 0.3, a.goal[1] = 0.3, a.goal[2] = 0.5;
  a.tolerance = 0.005, a.rest_speed = 0.002, a.timeout_s = 10;
  a.attitude = FIRAS_ACTION_T_ATTITUDE_AXIS;
  a.tool_axis[2] = 1, a.direction[2] = -1;
  a.attitude_angle = 0.087, a.attitude_gain = 2;
  a.unlock_attempts = 6, a.unlock_time_s = 30;
  if (op == FIRAS_ACTION_T_OP_PATH) {
    a.num_path = 3;
    a.path = m_path_rows;
    a.path_tolerance = m_path_tol;
  } else if (op == FIRAS_ACTION_T_OP_HOLD) {
    a.hold_s = 2;
  } else {
    a.num_via = 2;
    a.via = m_via_rows;
    a.via_has_posture = m_has;
    a.num_joints = N;
    a.via_posture = m_posture_rows;
    a.posture_gain = 4;
  }
  return a;
}

static void expect_bad(const char *what, const firas_action_t *a,
                       firas_status_t code, const char *reason)
{
  char why[200] = "";
  firas_status_t st = firas_action_to_op(a, N, g_lo, g_hi, &g_out, why, sizeof why);
  ck_assert_msg(st == code, "%s: status %d, expected %d (%s)", what, st, code, why);
  ck_assert_msg(strcmp(why, reason) == 0, "%s: reason \"%s\", expected \"%s\"", what,
                why, reason);
  ck_assert_msg(strchr(why, '\n') == NULL, "%s: not one line", what);
}

START_TEST(every_bad_message_rejected_with_its_reason)
{
  load();
  ck_assert_int_eq(g_sc.num_joints, N);
  const int MOVE = FIRAS_ACTION_T_OP_MOVE, PATH = FIRAS_ACTION_T_OP_PATH,
            HOLD = FIRAS_ACTION_T_OP_HOLD;
  for (int op = MOVE; op <= HOLD; op++) {
    firas_action_t a = good_action(op);
    char why[200] = "";
    ck_assert_msg(firas_action_to_op(&a, N, g_lo, g_hi, &g_out, why, sizeof why) == FIRAS_OK,
                  "good op %d: %s", op, why);
  }
  const firas_status_t I = FIRAS_ERR_INVALID_ARG, F = FIRAS_ERR_NONFINITE;
  firas_action_t a;
#define BAD(kind, mod, code, reason)                                           \
  do {                                                                         \
    a = good_action(kind);                                                     \
    mod;                                                                       \
    expect_bad(#kind ": " #mod, &a, code, reason);                             \
  } while (0)
  /* the header */
  BAD(MOVE, a.utime = -1, I, "utime -1, expected >= 0 (us)");
  BAD(MOVE, a.action_id = 0, I, "action_id 0, expected > 0");
  BAD(MOVE, a.action_id = -3, I, "action_id -3, expected > 0");
  BAD(MOVE, a.op = 0, I, "op 0, expected 1 (MOVE), 2 (PATH) or 3 (HOLD)");
  BAD(MOVE, a.op = 4, I, "op 4, expected 1 (MOVE), 2 (PATH) or 3 (HOLD)");
  BAD(MOVE, a.goal[1] = NAN, F, "goal [0.3 nan 0.5], expected finite");
  BAD(MOVE, a.tolerance = 0, I, "tolerance = 0, expected finite > 0 (m)");
  BAD(MOVE, a.tolerance = INFINITY, F, "tolerance = inf, expected finite > 0 (m)");
  BAD(MOVE, a.rest_speed = -1, I, "rest_speed = -1, expected finite > 0 (m/s)");
  BAD(MOVE, a.timeout_s = NAN, F, "timeout_s = nan, expected finite > 0 (sim s)");
  /* each op's own fields */
  BAD(MOVE, a.num_path = 1; a.path = m_path_rows; a.path_tolerance = m_path_tol, I,
      "num_path 1, expected 0 (MOVE)");
  BAD(HOLD, a.num_path = 3, I, "num_path 3, expected 0 (HOLD)");
  BAD(PATH, a.num_path = 0, I, "num_path 0, expected 1..32 (PATH)");
  BAD(PATH, a.num_path = FIRAS_MAX_PATH + 1, I, "num_path 33, expected 1..32 (PATH)");
  BAD(PATH, a.path = NULL, I, "num_path 3 with path NULL");
  BAD(PATH, a.path_tolerance = NULL, I, "num_path 3 with path_tolerance NULL");
  BAD(PATH, m_path_rows[1] = NULL, I, "path[1] NULL");
  BAD(PATH, m_path[1][2] = INFINITY, F, "path[1] [0.35 0.25 inf], expected finite");
  BAD(PATH, m_path_tol[2] = 0, I, "path_tolerance[2] = 0, expected finite > 0 (m)");
  BAD(PATH, m_path_tol[0] = NAN, F, "path_tolerance[0] = nan, expected finite > 0 (m)");
  BAD(PATH, a.goal[2] = nextafter(0.5, 1), I,
      "goal [0.3 0.3 0.5], expected path[2] [0.3 0.3 0.5] (the last point)");
  BAD(PATH, a.num_path = 2, I,
      "goal [0.3 0.3 0.5], expected path[1] [0.35 0.25 0.45] (the last point)");
  BAD(MOVE, a.hold_s = 1, I, "hold_s = 1, expected 0 (MOVE)");
  BAD(PATH, a.hold_s = NAN, F, "hold_s = nan, expected 0 (PATH)");
  BAD(HOLD, a.hold_s = 0, I, "hold_s = 0, expected finite > 0 and < timeout_s 10 (HOLD)");
  BAD(HOLD, a.hold_s = 10, I, "hold_s = 10, expected finite > 0 and < timeout_s 10 (HOLD)");
  BAD(HOLD, a.hold_s = INFINITY, F,
      "hold_s = inf, expected finite > 0 and < timeout_s 10 (HOLD)");
  /* the attitude */
  BAD(MOVE, a.attitude = 3, I, "attitude 3, expected 0 (NONE), 1 (AXIS) or 2 (FRAME)");
  BAD(MOVE, a.attitude = -1, I, "attitude -1, expected 0 (NONE), 1 (AXIS) or 2 (FRAME)");
  BAD(MOVE, a.attitude = FIRAS_ACTION_T_ATTITUDE_NONE, I,
      "attitude_angle 0.087 attitude_gain 2, expected 0 (attitude NONE)");
  BAD(MOVE, a.tool_axis[2] = 2, I,
      "tool_axis [0 0 2] of length 2, expected a unit vector");
  BAD(MOVE, a.direction[0] = 0.01, I,
      "direction [0.01 0 -1] of length 1.00005, expected a unit vector");
  BAD(MOVE, a.direction[1] = NAN, F, "direction [0 nan -1], expected finite");
  BAD(MOVE, a.attitude = FIRAS_ACTION_T_ATTITUDE_FRAME; a.attitude_rpy[1] = INFINITY, F,
      "attitude_rpy [0 inf 0], expected finite");
  BAD(MOVE, a.attitude_angle = 0, I, "attitude_angle = 0, expected finite in (0, pi] (rad)");
  BAD(HOLD, a.attitude_angle = 3.2, I,
      "attitude_angle = 3.2, expected finite in (0, pi] (rad)");
  BAD(MOVE, a.attitude_gain = -2, I, "attitude_gain = -2, expected finite > 0 (N.m/rad)");
  /* the via-points and their postures */
  BAD(MOVE, a.num_via = FIRAS_MAX_VIA + 1, I, "num_via 17, expected 0..16");
  BAD(MOVE, a.via = NULL, I, "num_via 2 with via NULL");
  BAD(MOVE, a.via_has_posture = NULL, I, "num_via 2 with via_has_posture NULL");
  BAD(MOVE, m_via_rows[0] = NULL, I, "via[0] NULL");
  BAD(MOVE, m_via[1][0] = NAN, F, "via[1] [nan 0.05 0.45], expected finite");
  BAD(MOVE, m_has[0] = 2, I, "via_has_posture[0] 2, expected 0 or 1");
  BAD(MOVE, a.num_joints = N - 1, I, "num_joints 5, expected 6 (the arm's, a posture is given)");
  BAD(MOVE, m_has[1] = 0, I, "num_joints 6, expected 0 (no posture given)");
  BAD(MOVE, m_has[1] = 0; a.num_joints = 0, I,
      "posture_gain = 4, expected 0 (no posture given)");
  BAD(MOVE, a.posture_gain = 0, I, "posture_gain = 0, expected finite > 0 (N.m/rad or N/m)");
  BAD(MOVE, a.via_posture = NULL, I, "via_posture[1] NULL");
  BAD(MOVE, m_posture_rows[1] = NULL, I, "via_posture[1] NULL");
  BAD(MOVE, m_posture[1][3] = 2.5, I,
      "via_posture[1][3] = 2.5, expected finite, strictly inside (-2.5, 2.5)");
  BAD(MOVE, m_posture[1][0] = NAN, F,
      "via_posture[1][0] = nan, expected finite, strictly inside (-2.8, 2.8)");
  /* the unlocking budget */
  BAD(HOLD, a.unlock_attempts = -1, I, "unlock_attempts -1, expected >= 0");
  BAD(PATH, a.unlock_time_s = -0.5, I, "unlock_time_s = -0.5, expected finite >= 0 (sim s)");
  BAD(MOVE, a.unlock_time_s = NAN, F, "unlock_time_s = nan, expected finite >= 0 (sim s)");
#undef BAD
  /* no reason wanted: the same verdict; no limits with a posture */
  a = good_action(MOVE);
  m_posture[1][3] = 2.5;
  ck_assert_int_eq(firas_action_to_op(&a, N, g_lo, g_hi, &g_out, NULL, 0), I);
  a = good_action(MOVE);
  char why[200];
  ck_assert_int_eq(firas_action_to_op(&a, N, NULL, NULL, &g_out, why, sizeof why), I);
  ck_assert_str_eq(why, "a posture is given, no joint limits to judge it");
  a = good_action(HOLD); /* no posture: no limits needed */
  ck_assert_int_eq(firas_action_to_op(&a, N, NULL, NULL, &g_out, NULL, 0), FIRAS_OK);
  ck_assert_int_eq(firas_action_to_op(NULL, N, g_lo, g_hi, &g_out, NULL, 0), I);
  ck_assert_int_eq(firas_action_to_op(&a, N, g_lo, g_hi, NULL, NULL, 0), I);
  ck_assert_int_eq(firas_action_to_op(&a, 0, g_lo, g_hi, &g_out, why, sizeof why), I);
  ck_assert_str_eq(why, "no message, operation or arm");
  ck_assert_int_eq(firas_action_to_op(&a, FIRAS_MAX_JOINTS + 1, g_lo, g_hi, &g_out, NULL, 0), I);
}
END_TEST

/* Counts no sender could mean, with NULL arrays: the reader must judge the
 * count first (a read through NULL would crash the test). */
START_TEST(hostile_counts_rejected_untouched)
{
  load();
  static const struct {
    int op;
    int32_t num_path, num_via, num_joints;
    const char *reason;
  } cases[] = {
      {FIRAS_ACTION_T_OP_PATH, INT32_MAX, 0, 0, "num_path 2147483647, expected 1..32 (PATH)"},
      {FIRAS_ACTION_T_OP_PATH, -1, 0, 0, "num_path -1, expected 1..32 (PATH)"},
      {FIRAS_ACTION_T_OP_PATH, INT32_MIN, 0, 0, "num_path -2147483648, expected 1..32 (PATH)"},
      {FIRAS_ACTION_T_OP_MOVE, INT32_MAX, 0, 0, "num_path 2147483647, expected 0 (MOVE)"},
      {FIRAS_ACTION_T_OP_HOLD, -7, 0, 0, "num_path -7, expected 0 (HOLD)"},
      {FIRAS_ACTION_T_OP_PATH, 2, 0, 0, "num_path 2 with path NULL"},
      {FIRAS_ACTION_T_OP_MOVE, 0, INT32_MAX, 0, "num_via 2147483647, expected 0..16"},
      {FIRAS_ACTION_T_OP_MOVE, 0, -1, 0, "num_via -1, expected 0..16"},
      {FIRAS_ACTION_T_OP_MOVE, 0, 5, 0, "num_via 5 with via NULL"},
      {FIRAS_ACTION_T_OP_MOVE, 0, 0, INT32_MAX, "num_joints 2147483647, expected 0 (no posture given)"},
      {FIRAS_ACTION_T_OP_MOVE, 0, 0, -1, "num_joints -1, expected 0 (no posture given)"},
  };
  for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
    firas_action_t a = good_action(cases[i].op);
    a.num_path = cases[i].num_path;
    a.num_via = cases[i].num_via;
    a.num_joints = cases[i].num_joints;
    a.path = NULL, a.path_tolerance = NULL;
    a.via = NULL, a.via_has_posture = NULL, a.via_posture = NULL;
    a.posture_gain = 0;
    char why[200] = "";
    firas_status_t st = firas_action_to_op(&a, N, g_lo, g_hi, &g_out, why, sizeof why);
    ck_assert_msg(st == FIRAS_ERR_INVALID_ARG, "case %zu: status %d (%s)", i, st, why);
    ck_assert_msg(strcmp(why, cases[i].reason) == 0, "case %zu: \"%s\", expected \"%s\"",
                  i, why, cases[i].reason);
  }
  /* a posture with a hostile num_joints: never read */
  firas_action_t a = good_action(FIRAS_ACTION_T_OP_MOVE);
  a.num_joints = INT32_MAX;
  a.via_posture = NULL;
  char why[200] = "";
  ck_assert_int_eq(firas_action_to_op(&a, N, g_lo, g_hi, &g_out, why, sizeof why),
                   FIRAS_ERR_INVALID_ARG);
  ck_assert_str_eq(why, "num_joints 2147483647, expected 6 (the arm's, a posture is given)");
}
END_TEST

START_TEST(from_op_rejects_what_does_not_fit)
{
  load();
  firas_plan_op_t op = g_sc.plan[0];
  firas_action_t msg;
  memset(&msg, 0, sizeof msg);
  const firas_status_t I = FIRAS_ERR_INVALID_ARG;
  ck_assert_int_eq(firas_action_from_op(NULL, 1, N, &g_store, &msg), I);
  ck_assert_int_eq(firas_action_from_op(&op, 1, N, NULL, &msg), I);
  ck_assert_int_eq(firas_action_from_op(&op, 1, N, &g_store, NULL), I);
  ck_assert_int_eq(firas_action_from_op(&op, 0, N, &g_store, &msg), I);
  ck_assert_int_eq(firas_action_from_op(&op, 1, 0, &g_store, &msg), I);
  ck_assert_int_eq(firas_action_from_op(&op, 1, FIRAS_MAX_JOINTS + 1, &g_store, &msg), I);
  op.num_path = FIRAS_MAX_PATH + 1;
  ck_assert_int_eq(firas_action_from_op(&op, 1, N, &g_store, &msg), I);
  op.num_path = 0;
  op.num_via = -1;
  ck_assert_int_eq(firas_action_from_op(&op, 1, N, &g_store, &msg), I);
  op.num_via = 0;
  op.op = (firas_op_type_t)3;
  ck_assert_int_eq(firas_action_from_op(&op, 1, N, &g_store, &msg), I);
  op.op = FIRAS_OP_MOVE;
  op.attitude.kind = (firas_attitude_kind_t)3;
  ck_assert_int_eq(firas_action_from_op(&op, 1, N, &g_store, &msg), I);
  ck_assert_int_eq(msg.action_id, 0); /* unchanged */
  ck_assert_ptr_null(msg.via);
}
END_TEST

START_TEST(codec_never_allocates)
{
  load();
  firas_action_t msg;
  memset(&msg, 0, sizeof msg);
  const long a0 = alloc_counter;
  firas_status_t st[6];
  for (int k = 0; k < 3; k++) {
    st[2 * k] = firas_action_from_op(&g_sc.plan[k], 1, N, &g_store, &msg);
    st[2 * k + 1] = firas_action_to_op(&msg, N, g_lo, g_hi, &g_out, NULL, 0);
  }
  const long allocs = alloc_counter - a0;
  for (int k = 0; k < 6; k++)
    ck_assert_int_eq(st[k], FIRAS_OK);
  ck_assert_int_eq(allocs, 0);
}
END_TEST

const firas_tcase_t firas_tcases[] = {
    {"action", "codec", 0, NULL, NULL,
     {FIRAS_TEST(round_trip_every_op_kind), FIRAS_TEST(round_trip_sees_one_ulp),
      FIRAS_TEST(every_bad_message_rejected_with_its_reason),
      FIRAS_TEST(hostile_counts_rejected_untouched),
      FIRAS_TEST(from_op_rejects_what_does_not_fit), FIRAS_TEST(codec_never_allocates)}},
    {NULL}};
