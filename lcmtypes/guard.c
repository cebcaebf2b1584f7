/* The guard of guard.h: each message's layout as a table, in the field
 * order of its .lcm file, walked over the raw bytes with 64-bit
 * arithmetic. The tables must follow the .lcm files: the guarded decoders
 * check that lcm-gen decodes exactly the bytes the walk covered, and
 * tests/lcmtypes/test_guard.c that a full message of every type walks to
 * lcm-gen's encoded size. */
#include "firas/guard.h"

#include <inttypes.h>
#include <string.h>

#include "codec_reason.h"

typedef enum { K_I8, K_I32, K_I64, K_F64, K_COUNT, K_STR, K_STRUCT } kind_t;

typedef struct layout layout_t;

typedef struct {
  const char *name;
  kind_t kind;
  int fixed;            /* fixed dimension (0: a scalar, 1 element) */
  const char *dim1;     /* an earlier count giving a variable dimension */
  const char *dim2;     /* ... and a second one (NULL: none) */
  int64_t max;          /* K_COUNT: highest count; K_STR: longest length */
  const layout_t *sub;  /* K_STRUCT */
} field_t;

struct layout {
  const char *name;
  const field_t *f;
  int n;
};

#define MAX_FIELDS 48
#define LAYOUT(var, label, fields) \
  static const layout_t var = {label, fields, (int)(sizeof fields / sizeof fields[0])}

/* Shorthands of the tables. */
#define I8(n) {n, K_I8, 0, NULL, NULL, 0, NULL}
#define I32(n) {n, K_I32, 0, NULL, NULL, 0, NULL}
#define I64(n) {n, K_I64, 0, NULL, NULL, 0, NULL}
#define F64(n) {n, K_F64, 0, NULL, NULL, 0, NULL}
#define F64x(n, k) {n, K_F64, k, NULL, NULL, 0, NULL}
#define COUNT(n, mx) {n, K_COUNT, 0, NULL, NULL, mx, NULL}
#define STR(n, mx) {n, K_STR, 0, NULL, NULL, mx, NULL}
#define ARR(n, kind, k, d1, d2, sub) {n, kind, k, d1, d2, 0, sub}

static const field_t primitive_f[] = {I8("type"), F64x("xyz", 3), F64x("rpy", 3),
                                      F64x("size", 3), F64x("exponents", 3)};
LAYOUT(primitive_l, "primitive_msg_t", primitive_f);

static const field_t object_f[] = {
    COUNT("num_primitives", FIRAS_MAX_OBJECT_PRIMS),
    ARR("primitives", K_STRUCT, 0, "num_primitives", NULL, &primitive_l),
    COUNT("num_voids", FIRAS_MAX_OBJECT_PRIMS),
    ARR("voids", K_STRUCT, 0, "num_voids", NULL, &primitive_l),
    F64("eta"), F64("influence")};
LAYOUT(object_l, "object_msg_t", object_f);

static const field_t psp_f[] = {I32("link"), F64x("point", 3), F64("radius")};
LAYOUT(psp_l, "psp_t", psp_f);

static const field_t exec_task_f[] = {
    I64("utime"), I64("task_id"), F64x("goal", 3), F64x("kp", 3), F64("xi1"),
    F64("xi2"), F64("tolerance"), F64("rest_speed"), F64("stall_time_s"),
    I8("potential"),
    COUNT("num_objects", FIRAS_MAX_OBJECTS),
    ARR("objects", K_STRUCT, 0, "num_objects", NULL, &object_l),
    COUNT("num_psps", FIRAS_MAX_PSPS),
    ARR("psps", K_STRUCT, 0, "num_psps", NULL, &psp_l),
    F64("approach_speed"), F64("eta_q"),
    COUNT("num_joints", FIRAS_MAX_JOINTS),
    ARR("rho_q", K_F64, 0, "num_joints", NULL, NULL),
    I8("attitude"), F64x("tool_axis", 3), F64x("attitude_direction", 3),
    F64x("attitude_rpy", 3), F64("attitude_gain"), F64("attitude_damping"),
    COUNT("num_posture", FIRAS_MAX_JOINTS),
    ARR("posture_q", K_F64, 0, "num_posture", NULL, NULL),
    ARR("posture_kq", K_F64, 0, "num_posture", NULL, NULL), F64("goal_radius"),
    ARR("object_ids", K_I32, 0, "num_objects", NULL, NULL),
    I64("instance_id"), I64("run_id"),
    I64("answers_tick")};
LAYOUT(exec_task_l, "exec_task_t", exec_task_f);

static const field_t exec_status_f[] = {
    I64("utime"), I64("tick"), I64("task_id"), I8("state"), F64x("tool", 3),
    F64x("goal", 3), F64("distance"), F64("speed"), F64("kinetic_energy"),
    F64("attraction_energy"), I8("damping_bounded"), F64("damping_scale_min"),
    I32("num_saturated"), I64("messages_dropped"),
    COUNT("num_objects", FIRAS_MAX_OBJECTS),
    ARR("clearance", K_F64, 0, "num_objects", NULL, NULL),
    ARR("closest_psp", K_I32, 0, "num_objects", NULL, NULL),
    I8("penetration"), I8("speed_bounded"), F64("min_limit_margin"),
    F64("attitude_error"), I64("world_version"), I64("world_tick"),
    I64("run_id"), I64("instance_id"), I64("task_holder_id"), I64("foreign_messages"),
    I8("sync"), COUNT("num_joints", FIRAS_MAX_JOINTS),
    ARR("q", K_F64, 0, "num_joints", NULL, NULL)};
LAYOUT(exec_status_l, "exec_status_t", exec_status_f);

static const field_t action_f[] = {
    I64("utime"), I64("action_id"), I8("op"), F64x("goal", 3), F64("tolerance"),
    F64("rest_speed"), F64("timeout_s"),
    COUNT("num_path", FIRAS_MAX_PATH),
    ARR("path", K_F64, 3, "num_path", NULL, NULL),
    ARR("path_tolerance", K_F64, 0, "num_path", NULL, NULL),
    F64("hold_s"), I8("attitude"), F64x("tool_axis", 3), F64x("direction", 3),
    F64x("attitude_rpy", 3), F64("attitude_angle"), F64("attitude_gain"),
    COUNT("num_via", FIRAS_MAX_VIA),
    ARR("via", K_F64, 3, "num_via", NULL, NULL),
    ARR("via_has_posture", K_I8, 0, "num_via", NULL, NULL),
    COUNT("num_joints", FIRAS_MAX_JOINTS),
    ARR("via_posture", K_F64, 0, "num_via", "num_joints", NULL),
    F64("posture_gain"), I32("unlock_attempts"), F64("unlock_time_s"),
    I64("instance_id"), I64("run_id"),
    I64("answers_tick")};
LAYOUT(action_l, "action_t", action_f);

static const field_t attempt_f[] = {
    I8("kind"), I64("task_id"), I64("start_utime"), I64("end_utime"),
    F64x("kp", 3), F64x("point", 3), I32("object"), F64("distance_before"),
    F64("distance_after"), I8("outcome")};
LAYOUT(attempt_l, "unlock_attempt_t", attempt_f);

static const field_t action_status_f[] = {
    I64("utime"), I64("tick"), I64("action_id"), I8("state"), I8("reason"),
    STR("detail", FIRAS_MSG_MAX_DETAIL), I64("task_id"), F64x("tool", 3),
    F64x("target", 3), F64("distance"), I32("stage"), I32("num_stages"),
    I32("path_index"),
    COUNT("num_active", FIRAS_MAX_OBJECTS),
    ARR("active", K_I32, 0, "num_active", NULL, NULL),
    I32("num_active_psps"),
    COUNT("num_attempts", FIRAS_MSG_MAX_ATTEMPTS),
    ARR("attempts", K_STRUCT, 0, "num_attempts", NULL, &attempt_l),
    COUNT("num_joints", FIRAS_MAX_JOINTS),
    ARR("q", K_F64, 0, "num_joints", NULL, NULL),
    COUNT("num_holding", FIRAS_MAX_OBJECTS),
    ARR("holding", K_I32, 0, "num_holding", NULL, NULL),
    I64("run_id"), I64("instance_id"), I64("action_holder_id"), I64("foreign_messages"),
    I64("sync_tick")};
LAYOUT(action_status_l, "action_status_t", action_status_f);

static const field_t mission_status_f[] = {
    I64("utime"), I64("sequence"), I8("outcome"), I8("policy"), I32("current_op"),
    I64("action_id"), I32("replans"), I32("failed_op"), STR("detail", FIRAS_MSG_MAX_DETAIL),
    COUNT("num_ops", FIRAS_MAX_PLAN),
    ARR("op_state", K_I8, 0, "num_ops", NULL, NULL),
    ARR("op_reason", K_I8, 0, "num_ops", NULL, NULL),
    ARR("op_attempts", K_I32, 0, "num_ops", NULL, NULL),
    ARR("op_replans", K_I32, 0, "num_ops", NULL, NULL),
    ARR("op_start_utime", K_I64, 0, "num_ops", NULL, NULL),
    ARR("op_end_utime", K_I64, 0, "num_ops", NULL, NULL),
    I64("run_id"), I64("instance_id"), I64("foreign_messages")};
LAYOUT(mission_status_l, "mission_status_t", mission_status_f);

static const field_t scenario_f[] = {I64("utime"), STR("name", FIRAS_MSG_MAX_NAME),
                                     STR("path", FIRAS_MSG_MAX_NAME),
                                     STR("json", FIRAS_MSG_MAX_TEXT)};
LAYOUT(scenario_l, "scenario_msg_t", scenario_f);

static const field_t scenario_request_f[] = {I64("utime"), STR("requester", FIRAS_MSG_MAX_NAME)};
LAYOUT(scenario_request_l, "scenario_request_t", scenario_request_f);

static const field_t arm_state_f[] = {
    I64("utime"), I64("tick"), COUNT("num_joints", FIRAS_MAX_JOINTS),
    ARR("q", K_F64, 0, "num_joints", NULL, NULL),
    ARR("qd", K_F64, 0, "num_joints", NULL, NULL),
    ARR("tau", K_F64, 0, "num_joints", NULL, NULL),
    I32("faults"), I64("commands_applied"), I64("commands_dropped"),
    I64("deadline_misses"), I32("num_contacts"), F64("max_penetration"),
    F64("min_distance"), I32("closest_link"), I32("closest_object"),
    I64("run_id"), I64("holder_id"), I64("foreign_commands")};
LAYOUT(arm_state_l, "arm_state_t", arm_state_f);

static const field_t arm_command_f[] = {
    I64("utime"), I64("tick"), COUNT("num_joints", FIRAS_MAX_JOINTS),
    ARR("tau", K_F64, 0, "num_joints", NULL, NULL), I64("task_id"),
    I64("run_id"), I64("instance_id")};
LAYOUT(arm_command_l, "arm_command_t", arm_command_f);

/* OBJECTS and WORLD: per scenario object, presence and pose. */
#define OBJECT_POSES                                                      \
  COUNT("num_objects", FIRAS_MAX_OBJECTS),                                \
      ARR("present", K_I8, 0, "num_objects", NULL, NULL),                 \
      ARR("displacement", K_F64, 3, "num_objects", NULL, NULL),           \
      ARR("quaternion", K_F64, 4, "num_objects", NULL, NULL),             \
      ARR("velocity", K_F64, 3, "num_objects", NULL, NULL),               \
      ARR("angular_velocity", K_F64, 3, "num_objects", NULL, NULL)
static const field_t objects_f[] = {I64("utime"), I64("tick"), OBJECT_POSES};
LAYOUT(objects_l, "objects_t", objects_f);
static const field_t world_f[] = {I64("utime"), I64("tick"), I64("version"), OBJECT_POSES};
LAYOUT(world_l, "world_t", world_f);

/* ---- the walk ---- */

typedef struct {
  const unsigned char *b;
  int64_t pos, len;
  char *why;
  size_t whylen;
} walk_t;

static int64_t wire_size(kind_t k)
{
  switch (k) {
  case K_I8: return 1;
  case K_I32: case K_COUNT: return 4;
  default: return 8;
  }
}

/* Takes need bytes, or says the message is truncated there. */
static firas_status_t take(walk_t *w, int64_t need, const char *path, const char *name)
{
  if (need > w->len - w->pos)
    return reason(FIRAS_ERR_SIZE, w->why, w->whylen,
                  "%s.%s: %" PRId64 " bytes at byte %" PRId64 ", %" PRId64
                  " left (truncated)",
                  path, name, need, w->pos, w->len - w->pos);
  w->pos += need;
  return FIRAS_OK;
}

static int32_t be32(const unsigned char *p)
{
  return (int32_t)((uint32_t)p[0] << 24 | (uint32_t)p[1] << 16 | (uint32_t)p[2] << 8 | p[3]);
}

/* The value of the count `name` among the first n fields (-1: none, a
 * table fault). */
static int64_t count_of(const layout_t *t, const int64_t *val, int n, const char *name)
{
  for (int i = 0; i < n; i++)
    if (t->f[i].kind == K_COUNT && !strcmp(t->f[i].name, name))
      return val[i];
  return -1;
}

static firas_status_t walk(walk_t *w, const layout_t *t, const char *path);

/* A string: its length (1..max, NUL included), its bytes, its one NUL
 * at the end. */
static firas_status_t walk_string(walk_t *w, const field_t *f, const char *path)
{
  int64_t at = w->pos;
  firas_status_t st = take(w, 4, path, f->name);
  if (st != FIRAS_OK)
    return st;
  int64_t n = be32(w->b + at);
  if (n < 1 || n > f->max)
    return reason(FIRAS_ERR_SIZE, w->why, w->whylen,
                  "%s.%s length %" PRId64 ", expected 1..%" PRId64 " (its NUL included)",
                  path, f->name, n, f->max);
  if ((st = take(w, n, path, f->name)) != FIRAS_OK)
    return st;
  const unsigned char *s = w->b + w->pos - n, *nul = memchr(s, 0, (size_t)n);
  if (!nul)
    return reason(FIRAS_ERR_SIZE, w->why, w->whylen, "%s.%s does not end with its NUL",
                  path, f->name);
  if (nul != s + n - 1) /* what a receiver reads would not be what was sent */
    return reason(FIRAS_ERR_SIZE, w->why, w->whylen,
                  "%s.%s has a NUL at byte %" PRId64 " of its %" PRId64, path, f->name,
                  (int64_t)(nul - s), n);
  return FIRAS_OK;
}

/* Field f of n elements. */
static firas_status_t walk_field(walk_t *w, const field_t *f, int64_t n, const char *path,
                                 int64_t *count)
{
  if (f->kind == K_COUNT) {
    int64_t at = w->pos;
    firas_status_t st = take(w, 4, path, f->name);
    if (st != FIRAS_OK)
      return st;
    *count = be32(w->b + at);
    if (*count < 0 || *count > f->max)
      return reason(FIRAS_ERR_SIZE, w->why, w->whylen,
                    "%s.%s %" PRId64 ", expected 0..%" PRId64, path, f->name, *count,
                    f->max);
    return FIRAS_OK;
  }
  if (f->kind != K_STR && f->kind != K_STRUCT)
    return take(w, n * wire_size(f->kind), path, f->name);
  for (int64_t i = 0; i < n; i++) {
    firas_status_t st;
    if (f->kind == K_STR) {
      st = walk_string(w, f, path);
    } else {
      char sub[256];
      if (f->dim1 || f->fixed)
        snprintf(sub, sizeof sub, "%s.%s[%" PRId64 "]", path, f->name, i);
      else
        snprintf(sub, sizeof sub, "%s.%s", path, f->name);
      st = walk(w, f->sub, sub);
    }
    if (st != FIRAS_OK)
      return st;
  }
  return FIRAS_OK;
}

/* Every field of t, in order (path: where t is, for the reasons). */
static firas_status_t walk(walk_t *w, const layout_t *t, const char *path)
{
  int64_t val[MAX_FIELDS] = {0};
  if (t->n > MAX_FIELDS)
    return reason(FIRAS_ERR_INVALID_ARG, w->why, w->whylen, "%s: guard table too long", path);
  for (int i = 0; i < t->n; i++) {
    const field_t *f = &t->f[i];
    int64_t n = f->fixed > 0 ? f->fixed : 1;
    const char *dims[2] = {f->dim1, f->dim2};
    for (int d = 0; d < 2; d++) {
      if (!dims[d])
        continue;
      int64_t c = count_of(t, val, i, dims[d]);
      if (c < 0)
        return reason(FIRAS_ERR_INVALID_ARG, w->why, w->whylen,
                      "%s.%s: guard table has no count %s", path, f->name, dims[d]);
      n *= c; /* each count <= its bound (<= FIRAS_MSG_MAX_ATTEMPTS...): no overflow */
    }
    firas_status_t st = walk_field(w, f, n, path, &val[i]);
    if (st != FIRAS_OK)
      return st;
  }
  return FIRAS_OK;
}

/* Fingerprint, then the walk; *end: the bytes the message takes. */
static firas_status_t guard(const layout_t *t, int64_t hash, const void *buf, int len,
                            int64_t *end, char *why, size_t whylen)
{
  if (!buf || len < 0)
    return reason(FIRAS_ERR_INVALID_ARG, why, whylen, "%s: no bytes", t->name);
  walk_t w = {.b = buf, .pos = 8, .len = len, .why = why, .whylen = whylen};
  if (len < 8)
    return reason(FIRAS_ERR_SIZE, why, whylen,
                  "%s: %d bytes, shorter than its fingerprint (truncated)", t->name, len);
  uint64_t h = (uint64_t)(uint32_t)be32(w.b) << 32 | (uint32_t)be32(w.b + 4);
  if (h != (uint64_t)hash)
    return reason(FIRAS_ERR_INVALID_ARG, why, whylen,
                  "%s: fingerprint 0x%016" PRIx64 ", expected 0x%016" PRIx64
                  " (not a %s)",
                  t->name, h, (uint64_t)hash, t->name);
  firas_status_t st = walk(&w, t, t->name);
  *end = w.pos;
  return st;
}

/* The guard and the guarded decoder of firas_T_t. decode_cleanup on every
 * failure path: lcm-gen's decoder cannot fail on bytes the guard passed
 * while the tables follow the .lcm files; if it does, or decodes another
 * length, what it allocated is freed and the message is refused. */
#define GUARDED(T, L)                                                                       \
  firas_status_t firas_##T##_guard(const void *buf, int len, char *why, size_t whylen)       \
  {                                                                                          \
    int64_t end;                                                                             \
    return guard(&L, __firas_##T##_t_get_hash(), buf, len, &end, why, whylen);               \
  }                                                                                          \
  firas_status_t firas_##T##_decode_guarded(const void *buf, int len, firas_##T##_t *out,    \
                                            char *why, size_t whylen)                        \
  {                                                                                          \
    if (!out)                                                                                \
      return reason(FIRAS_ERR_INVALID_ARG, why, whylen, "%s: no output", L.name);           \
    memset(out, 0, sizeof *out);                                                             \
    int64_t end = 0;                                                                         \
    firas_status_t st = guard(&L, __firas_##T##_t_get_hash(), buf, len, &end, why, whylen);  \
    if (st != FIRAS_OK)                                                                      \
      return st;                                                                             \
    int n = firas_##T##_t_decode(buf, 0, len, out);                                          \
    if (n == end)                                                                            \
      return FIRAS_OK;                                                                       \
    firas_##T##_t_decode_cleanup(out);                                                       \
    memset(out, 0, sizeof *out);                                                             \
    return reason(FIRAS_ERR_INVALID_ARG, why, whylen,                                        \
                  "%s: lcm-gen decoded %d bytes, the guard walked %" PRId64                  \
                  " (lcmtypes/guard.c out of date with its .lcm)",                           \
                  L.name, n, end);                                                           \
  }

GUARDED(arm_state, arm_state_l)
GUARDED(arm_command, arm_command_l)
GUARDED(exec_task, exec_task_l)
GUARDED(exec_status, exec_status_l)
GUARDED(action, action_l)
GUARDED(action_status, action_status_l)
GUARDED(scenario_msg, scenario_l)
GUARDED(objects, objects_l)
GUARDED(world, world_l)
GUARDED(mission_status, mission_status_l)
GUARDED(scenario_request, scenario_request_l)
