/* The ACTION codec (action.h): plan operation <-> message, and the
 * message's checks. Every count is judged before the array it counts is
 * read, so a hostile count never makes the reader touch memory. */
#include "firas/action.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "codec_reason.h"
#include "firas/bus.h"

#define PI 3.14159265358979323846
#define UNIT_TOL 1e-6

static double norm3(const double v[3])
{
  return sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
}

/* The reason's "what = v, expected finite > 0 (unit)" for a scalar. */
#define NEED_POSITIVE(v, name, unit)                                           \
  do {                                                                         \
    if (!pos_finite(v))                                                        \
      return reason(code_of(v), why, len, "%s = %g, expected finite > 0 (%s)", \
                    name, (v), unit);                                          \
  } while (0)

/* A vec3 named `name` must be finite. */
#define NEED_FINITE3(v, fmt, ...)                                              \
  do {                                                                         \
    if (!firas_all_finite((v), 3))                                             \
      return reason(FIRAS_ERR_NONFINITE, why, len,                             \
                    fmt " [%g %g %g], expected finite", __VA_ARGS__, (v)[0],   \
                    (v)[1], (v)[2]);                                           \
  } while (0)

/* ---- operation -> message */

static int any_posture(const firas_plan_op_t *op)
{
  for (int i = 0; i < op->num_via; i++)
    if (op->via[i].has_q)
      return 1;
  return 0;
}

static void path_to_msg(const firas_plan_op_t *op, firas_action_storage_t *st,
                        firas_action_t *m)
{
  for (int k = 0; k < op->num_path; k++) {
    memcpy(st->path[k], op->path[k], sizeof st->path[k]);
    st->path_tolerance[k] = op->path_tolerance[k];
  }
  for (int k = 0; k < FIRAS_MAX_PATH; k++)
    st->path_rows[k] = st->path[k];
  m->num_path = op->num_path;
  m->path = st->path_rows;
  m->path_tolerance = st->path_tolerance;
}

static void via_to_msg(const firas_plan_op_t *op, int n,
                       firas_action_storage_t *st, firas_action_t *m)
{
  const int posture = any_posture(op);
  for (int i = 0; i < op->num_via; i++) {
    memcpy(st->via[i], op->via[i].point, sizeof st->via[i]);
    st->via_has_posture[i] = (int8_t)(op->via[i].has_q != 0);
    memcpy(st->via_posture[i], op->via[i].q, sizeof(double) * (size_t)n);
  }
  for (int i = 0; i < FIRAS_MAX_VIA; i++) {
    st->via_rows[i] = st->via[i];
    st->via_posture_rows[i] = st->via_posture[i];
  }
  m->num_via = op->num_via;
  m->via = st->via_rows;
  m->via_has_posture = st->via_has_posture;
  m->num_joints = posture ? n : 0;
  m->via_posture = st->via_posture_rows;
  m->posture_gain = op->posture_gain;
}

firas_status_t firas_action_from_op(const firas_plan_op_t *op, int64_t action_id,
                                    int num_joints,
                                    firas_action_storage_t *storage,
                                    firas_action_t *msg)
{
  if (!op || !storage || !msg || action_id <= 0 ||
      !in_range(num_joints, 1, FIRAS_MAX_JOINTS) ||
      !in_range(op->op, FIRAS_OP_MOVE, FIRAS_OP_HOLD) ||
      !in_range(op->attitude.kind, FIRAS_ATTITUDE_NONE, FIRAS_ATTITUDE_FRAME) ||
      !in_range(op->num_path, 0, FIRAS_MAX_PATH) ||
      !in_range(op->num_via, 0, FIRAS_MAX_VIA))
    return FIRAS_ERR_INVALID_ARG;
  const int64_t utime = msg->utime;
  memset(msg, 0, sizeof *msg);
  msg->utime = utime;
  msg->action_id = action_id;
  msg->op = (int8_t)(FIRAS_ACTION_T_OP_MOVE + (op->op - FIRAS_OP_MOVE));
  memcpy(msg->goal, op->goal, sizeof msg->goal);
  msg->tolerance = op->tolerance;
  msg->rest_speed = op->rest_speed;
  msg->timeout_s = op->timeout_s;
  path_to_msg(op, storage, msg);
  msg->hold_s = op->hold_s;
  const firas_attitude_spec_t *a = &op->attitude;
  msg->attitude = (int8_t)(FIRAS_ACTION_T_ATTITUDE_NONE + a->kind);
  memcpy(msg->tool_axis, a->tool_axis, sizeof msg->tool_axis);
  memcpy(msg->direction, a->direction, sizeof msg->direction);
  memcpy(msg->attitude_rpy, a->rpy, sizeof msg->attitude_rpy);
  msg->attitude_angle = a->angle;
  msg->attitude_gain = a->gain;
  via_to_msg(op, num_joints, storage, msg);
  msg->unlock_attempts = op->unlock_attempts;
  msg->unlock_time_s = op->unlock_time_s;
  return FIRAS_OK;
}

/* ---- message -> operation, judged */

static firas_status_t header_to_op(const firas_action_t *m, firas_plan_op_t *o,
                                   char *why, size_t len)
{
  if (m->utime < 0)
    return reason(FIRAS_ERR_INVALID_ARG, why, len, "utime %lld, expected >= 0 (us)",
                  (long long)m->utime);
  if (m->action_id <= 0)
    return reason(FIRAS_ERR_INVALID_ARG, why, len, "action_id %lld, expected > 0",
                  (long long)m->action_id);
  if (!in_range(m->op, FIRAS_ACTION_T_OP_MOVE, FIRAS_ACTION_T_OP_HOLD))
    return reason(FIRAS_ERR_INVALID_ARG, why, len,
                  "op %d, expected 1 (MOVE), 2 (PATH) or 3 (HOLD)", (int)m->op);
  o->op = (firas_op_type_t)(FIRAS_OP_MOVE + (m->op - FIRAS_ACTION_T_OP_MOVE));
  NEED_FINITE3(m->goal, "%s", "goal");
  NEED_POSITIVE(m->tolerance, "tolerance", "m");
  NEED_POSITIVE(m->rest_speed, "rest_speed", "m/s");
  NEED_POSITIVE(m->timeout_s, "timeout_s", "sim s");
  memcpy(o->goal, m->goal, sizeof o->goal);
  o->tolerance = m->tolerance;
  o->rest_speed = m->rest_speed;
  o->timeout_s = m->timeout_s;
  return FIRAS_OK;
}

static const char *op_name(int op)
{
  return op == FIRAS_ACTION_T_OP_PATH ? "PATH"
         : op == FIRAS_ACTION_T_OP_HOLD ? "HOLD" : "MOVE";
}

/* PATH: 1..FIRAS_MAX_PATH points ending at goal; the others none. */
static firas_status_t path_to_op(const firas_action_t *m, firas_plan_op_t *o,
                                 char *why, size_t len)
{
  const int is_path = m->op == FIRAS_ACTION_T_OP_PATH;
  if (!is_path) {
    if (m->num_path != 0)
      return reason(FIRAS_ERR_INVALID_ARG, why, len,
                    "num_path %d, expected 0 (%s)", (int)m->num_path,
                    op_name(m->op));
    return FIRAS_OK;
  }
  if (!in_range(m->num_path, 1, FIRAS_MAX_PATH))
    return reason(FIRAS_ERR_INVALID_ARG, why, len, "num_path %d, expected 1..%d (PATH)",
                  (int)m->num_path, FIRAS_MAX_PATH);
  if (!m->path || !m->path_tolerance)
    return reason(FIRAS_ERR_INVALID_ARG, why, len, "num_path %d with %s NULL",
                  (int)m->num_path, !m->path ? "path" : "path_tolerance");
  for (int k = 0; k < m->num_path; k++) {
    if (!m->path[k])
      return reason(FIRAS_ERR_INVALID_ARG, why, len, "path[%d] NULL", k);
    NEED_FINITE3(m->path[k], "path[%d]", k);
    const double t = m->path_tolerance[k];
    if (!pos_finite(t))
      return reason(code_of(t), why, len,
                    "path_tolerance[%d] = %g, expected finite > 0 (m)", k, t);
    memcpy(o->path[k], m->path[k], sizeof o->path[k]);
    o->path_tolerance[k] = t;
  }
  const int last = m->num_path - 1;
  if (memcmp(m->goal, o->path[last], sizeof m->goal) != 0)
    return reason(FIRAS_ERR_INVALID_ARG, why, len,
                  "goal [%g %g %g], expected path[%d] [%g %g %g] (the last point)",
                  m->goal[0], m->goal[1], m->goal[2], last, o->path[last][0],
                  o->path[last][1], o->path[last][2]);
  o->num_path = m->num_path;
  return FIRAS_OK;
}

/* HOLD: 0 < hold_s < timeout_s; the others 0. */
static firas_status_t hold_to_op(const firas_action_t *m, firas_plan_op_t *o,
                                 char *why, size_t len)
{
  if (m->op != FIRAS_ACTION_T_OP_HOLD) {
    if (m->hold_s != 0)
      return reason(code_of(m->hold_s), why, len, "hold_s = %g, expected 0 (%s)",
                    m->hold_s, op_name(m->op));
    return FIRAS_OK;
  }
  if (!pos_finite(m->hold_s) || !(m->hold_s < m->timeout_s))
    return reason(code_of(m->hold_s), why, len,
                  "hold_s = %g, expected finite > 0 and < timeout_s %g (HOLD)",
                  m->hold_s, m->timeout_s);
  o->hold_s = m->hold_s;
  return FIRAS_OK;
}

/* A unit vector within UNIT_TOL. */
static firas_status_t need_unit(const double v[3], const char *name, char *why,
                                size_t len)
{
  NEED_FINITE3(v, "%s", name);
  const double n = norm3(v);
  if (!(fabs(n - 1) <= UNIT_TOL))
    return reason(FIRAS_ERR_INVALID_ARG, why, len,
                  "%s [%g %g %g] of length %.9g, expected a unit vector", name,
                  v[0], v[1], v[2], n);
  return FIRAS_OK;
}

static firas_status_t attitude_to_op(const firas_action_t *m,
                                     firas_attitude_spec_t *a, char *why,
                                     size_t len)
{
  firas_status_t st;
  if (!in_range(m->attitude, FIRAS_ACTION_T_ATTITUDE_NONE,
                FIRAS_ACTION_T_ATTITUDE_FRAME))
    return reason(FIRAS_ERR_INVALID_ARG, why, len,
                  "attitude %d, expected 0 (NONE), 1 (AXIS) or 2 (FRAME)",
                  (int)m->attitude);
  if (m->attitude == FIRAS_ACTION_T_ATTITUDE_NONE) {
    if (m->attitude_angle != 0 || m->attitude_gain != 0)
      return reason(code_of(m->attitude_angle + m->attitude_gain), why, len,
                    "attitude_angle %g attitude_gain %g, expected 0 (attitude NONE)",
                    m->attitude_angle, m->attitude_gain);
    return FIRAS_OK;
  }
  if (m->attitude == FIRAS_ACTION_T_ATTITUDE_AXIS) {
    if ((st = need_unit(m->tool_axis, "tool_axis", why, len)) != FIRAS_OK ||
        (st = need_unit(m->direction, "direction", why, len)) != FIRAS_OK)
      return st;
    memcpy(a->tool_axis, m->tool_axis, sizeof a->tool_axis);
    memcpy(a->direction, m->direction, sizeof a->direction);
    a->kind = FIRAS_ATTITUDE_AXIS;
  } else {
    NEED_FINITE3(m->attitude_rpy, "%s", "attitude_rpy");
    memcpy(a->rpy, m->attitude_rpy, sizeof a->rpy);
    a->kind = FIRAS_ATTITUDE_FRAME;
  }
  if (!pos_finite(m->attitude_angle) || !(m->attitude_angle <= PI))
    return reason(code_of(m->attitude_angle), why, len,
                  "attitude_angle = %g, expected finite in (0, pi] (rad)",
                  m->attitude_angle);
  NEED_POSITIVE(m->attitude_gain, "attitude_gain", "N.m/rad");
  a->angle = m->attitude_angle;
  a->gain = m->attitude_gain;
  return FIRAS_OK;
}

/* One via's posture: the arm's joints, strictly inside the limits. */
static firas_status_t posture_to_op(const firas_action_t *m, int i, int n,
                                    const double *lo, const double *hi,
                                    double *q, char *why, size_t len)
{
  if (!m->via_posture || !m->via_posture[i])
    return reason(FIRAS_ERR_INVALID_ARG, why, len, "via_posture[%d] NULL", i);
  for (int j = 0; j < n; j++) {
    const double v = m->via_posture[i][j];
    if (!(isfinite(v) && v > lo[j] && v < hi[j]))
      return reason(code_of(v), why, len,
                    "via_posture[%d][%d] = %g, expected finite, strictly inside "
                    "(%g, %g)", i, j, v, lo[j], hi[j]);
    q[j] = v;
  }
  return FIRAS_OK;
}

/* The via-points, their postures, num_joints and posture_gain. */
static firas_status_t via_to_op(const firas_action_t *m, int n, const double *lo,
                                const double *hi, firas_plan_op_t *o, char *why,
                                size_t len)
{
  if (!in_range(m->num_via, 0, FIRAS_MAX_VIA))
    return reason(FIRAS_ERR_INVALID_ARG, why, len, "num_via %d, expected 0..%d",
                  (int)m->num_via, FIRAS_MAX_VIA);
  if (m->num_via > 0 && (!m->via || !m->via_has_posture))
    return reason(FIRAS_ERR_INVALID_ARG, why, len, "num_via %d with %s NULL",
                  (int)m->num_via, !m->via ? "via" : "via_has_posture");
  int posture = 0;
  for (int i = 0; i < m->num_via; i++) {
    if (!m->via[i])
      return reason(FIRAS_ERR_INVALID_ARG, why, len, "via[%d] NULL", i);
    NEED_FINITE3(m->via[i], "via[%d]", i);
    if (!in_range(m->via_has_posture[i], 0, 1))
      return reason(FIRAS_ERR_INVALID_ARG, why, len,
                    "via_has_posture[%d] %d, expected 0 or 1", i,
                    (int)m->via_has_posture[i]);
    memcpy(o->via[i].point, m->via[i], sizeof o->via[i].point);
    posture |= m->via_has_posture[i];
  }
  if (m->num_joints != (posture ? n : 0))
    return reason(FIRAS_ERR_INVALID_ARG, why, len, "num_joints %d, expected %d (%s)",
                  (int)m->num_joints, posture ? n : 0,
                  posture ? "the arm's, a posture is given" : "no posture given");
  if (!posture) {
    if (m->posture_gain != 0)
      return reason(code_of(m->posture_gain), why, len,
                    "posture_gain = %g, expected 0 (no posture given)",
                    m->posture_gain);
  } else {
    if (!lo || !hi)
      return reason(FIRAS_ERR_INVALID_ARG, why, len,
                    "a posture is given, no joint limits to judge it");
    NEED_POSITIVE(m->posture_gain, "posture_gain", "N.m/rad or N/m");
    for (int i = 0; i < m->num_via; i++) {
      if (!m->via_has_posture[i])
        continue;
      firas_status_t st = posture_to_op(m, i, n, lo, hi, o->via[i].q, why, len);
      if (st != FIRAS_OK)
        return st;
      o->via[i].has_q = 1;
    }
    o->posture_gain = m->posture_gain;
  }
  o->num_via = m->num_via;
  return FIRAS_OK;
}

firas_status_t firas_action_to_op(const firas_action_t *msg, int num_joints,
                                  const double *lower, const double *upper,
                                  firas_plan_op_t *out, char *why, size_t len)
{
  if (!msg || !out || !in_range(num_joints, 1, FIRAS_MAX_JOINTS))
    return reason(FIRAS_ERR_INVALID_ARG, why, len, "no message, operation or arm");
  memset(out, 0, sizeof *out);
  firas_status_t st;
  if ((st = header_to_op(msg, out, why, len)) != FIRAS_OK ||
      (st = path_to_op(msg, out, why, len)) != FIRAS_OK ||
      (st = hold_to_op(msg, out, why, len)) != FIRAS_OK ||
      (st = attitude_to_op(msg, &out->attitude, why, len)) != FIRAS_OK ||
      (st = via_to_op(msg, num_joints, lower, upper, out, why, len)) != FIRAS_OK)
    return st;
  if (msg->unlock_attempts < 0)
    return reason(FIRAS_ERR_INVALID_ARG, why, len, "unlock_attempts %d, expected >= 0",
                  (int)msg->unlock_attempts);
  if (!(isfinite(msg->unlock_time_s) && msg->unlock_time_s >= 0))
    return reason(code_of(msg->unlock_time_s), why, len,
                  "unlock_time_s = %g, expected finite >= 0 (sim s)",
                  msg->unlock_time_s);
  out->unlock_attempts = msg->unlock_attempts;
  out->unlock_time_s = msg->unlock_time_s;
  return FIRAS_OK;
}
