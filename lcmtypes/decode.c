/* The no-allocation decoders of bus.h: LCM's wire format read directly
 * (big-endian integers, IEEE doubles as their 64-bit pattern), in the
 * field order of arm_state_t.lcm and arm_command_t.lcm. The fingerprints
 * come from lcm-gen's code, so a change of a .lcm file that is not made
 * here too fails the fingerprint check, and tests/lcmtypes/test_bus.c. */
#include "firas/bus.h"

#include <string.h>

#include "firas_arm_command_t.h"
#include "firas_arm_state_t.h"
#include "firas_mission_status_t.h"
#include "firas/guard.h"
#include "firas_objects_t.h"
#include "firas_world_t.h"

typedef struct {
  const unsigned char *b;
  int pos, len, bad;
} rd_t;

static uint64_t rd_bytes(rd_t *r, int n)
{
  uint64_t v = 0;
  if (r->bad || r->len - r->pos < n) {
    r->bad = 1;
    return 0;
  }
  for (int i = 0; i < n; i++)
    v = (v << 8) | r->b[r->pos + i];
  r->pos += n;
  return v;
}

static int64_t rd_i64(rd_t *r) { return (int64_t)rd_bytes(r, 8); }
static int32_t rd_i32(rd_t *r) { return (int32_t)(uint32_t)rd_bytes(r, 4); }

static double rd_f64(rd_t *r)
{
  uint64_t u = rd_bytes(r, 8);
  double d;
  memcpy(&d, &u, sizeof d);
  return d;
}

static void rd_f64s(rd_t *r, double *out, int n)
{
  for (int i = 0; i < n; i++)
    out[i] = rd_f64(r);
}

/* Fingerprint, utime, tick, num_joints: the head both messages share. */
static firas_status_t rd_head(rd_t *r, const void *buf, int len, int64_t hash,
                              int64_t *utime, int64_t *tick,
                              int32_t *num_joints)
{
  if (!buf || len < 0)
    return FIRAS_ERR_INVALID_ARG;
  *r = (rd_t){.b = buf, .len = len};
  *tick = FIRAS_DECODE_NO_TICK;
  *num_joints = FIRAS_DECODE_NO_JOINTS;
  if (r->len >= 8 && rd_i64(r) != hash)
    return FIRAS_ERR_INVALID_ARG;
  int64_t u = rd_i64(r), t = rd_i64(r);
  if (r->bad)
    return FIRAS_ERR_SIZE;
  *utime = u;
  *tick = t;
  int32_t n = rd_i32(r);
  if (r->bad)
    return FIRAS_ERR_SIZE;
  *num_joints = n;
  return n < 0 || n > FIRAS_MAX_JOINTS ? FIRAS_ERR_SIZE : FIRAS_OK;
}

firas_status_t firas_arm_state_decode_fixed(const void *buf, int len,
                                            firas_arm_state_fixed_t *s)
{
  rd_t r;
  firas_status_t st =
      s ? rd_head(&r, buf, len, __firas_arm_state_t_get_hash(), &s->utime,
                  &s->tick, &s->num_joints)
        : FIRAS_ERR_INVALID_ARG;
  if (st != FIRAS_OK)
    return st;
  rd_f64s(&r, s->q, s->num_joints);
  rd_f64s(&r, s->qd, s->num_joints);
  rd_f64s(&r, s->tau, s->num_joints);
  s->faults = rd_i32(&r);
  s->commands_applied = rd_i64(&r);
  s->commands_dropped = rd_i64(&r);
  s->deadline_misses = rd_i64(&r);
  s->num_contacts = rd_i32(&r);
  s->max_penetration = rd_f64(&r);
  s->min_distance = rd_f64(&r);
  s->closest_link = rd_i32(&r);
  s->closest_object = rd_i32(&r);
  s->run_id = rd_i64(&r);
  s->holder_id = rd_i64(&r);
  s->foreign_commands = rd_i64(&r);
  return r.bad ? FIRAS_ERR_SIZE : FIRAS_OK;
}

firas_status_t firas_arm_command_decode_fixed(const void *buf, int len,
                                              firas_arm_command_fixed_t *c)
{
  rd_t r;
  firas_status_t st =
      c ? rd_head(&r, buf, len, __firas_arm_command_t_get_hash(), &c->utime,
                  &c->tick, &c->num_joints)
        : FIRAS_ERR_INVALID_ARG;
  if (st != FIRAS_OK)
    return st;
  rd_f64s(&r, c->tau, c->num_joints);
  c->task_id = rd_i64(&r);
  c->run_id = rd_i64(&r);
  c->instance_id = rd_i64(&r);
  return r.bad ? FIRAS_ERR_SIZE : FIRAS_OK;
}

/* ---- OBJECTS and WORLD ---- */

static firas_status_t poses_decode(const void *buf, int len, int64_t hash, int versioned,
                                   firas_poses_msg_t *m)
{
  if (!buf || len < 0 || !m)
    return FIRAS_ERR_INVALID_ARG;
  rd_t r = {.b = buf, .len = len};
  m->tick = FIRAS_DECODE_NO_TICK;
  if (r.len >= 8 && rd_i64(&r) != hash)
    return FIRAS_ERR_INVALID_ARG;
  m->utime = rd_i64(&r);
  m->tick = r.bad ? FIRAS_DECODE_NO_TICK : rd_i64(&r);
  m->version = versioned ? rd_i64(&r) : 0;
  firas_object_poses_t *p = &m->poses;
  p->num_objects = rd_i32(&r);
  if (r.bad)
    return FIRAS_ERR_SIZE;
  const int n = p->num_objects;
  if (n < 0 || n > FIRAS_MAX_OBJECTS)
    return FIRAS_ERR_SIZE;
  for (int i = 0; i < n; i++)
    p->present[i] = (int8_t)rd_bytes(&r, 1);
  for (int i = 0; i < n; i++)
    rd_f64s(&r, p->displacement[i], 3);
  for (int i = 0; i < n; i++)
    rd_f64s(&r, p->quaternion[i], 4);
  for (int i = 0; i < n; i++)
    rd_f64s(&r, p->velocity[i], 3);
  for (int i = 0; i < n; i++)
    rd_f64s(&r, p->angular_velocity[i], 3);
  return r.bad ? FIRAS_ERR_SIZE : FIRAS_OK;
}

firas_status_t firas_objects_decode_fixed(const void *buf, int len, firas_poses_msg_t *out)
{
  return poses_decode(buf, len, __firas_objects_t_get_hash(), 0, out);
}

firas_status_t firas_world_decode_fixed(const void *buf, int len, firas_poses_msg_t *out)
{
  return poses_decode(buf, len, __firas_world_t_get_hash(), 1, out);
}

/* mission_status_t in its field order (the guard has checked the
 * layout): the head, the detail string, then the op arrays. */
firas_status_t firas_mission_end_decode_fixed(const void *buf, int len, firas_mission_end_t *out)
{
  if (!out)
    return FIRAS_ERR_INVALID_ARG;
  firas_status_t st = firas_mission_status_guard(buf, len, NULL, 0);
  if (st != FIRAS_OK)
    return st;
  rd_t r = {.b = buf, .len = len};
  (void)rd_i64(&r); /* fingerprint */
  const int64_t utime = rd_i64(&r);
  (void)rd_i64(&r); /* sequence */
  out->outcome = (int8_t)rd_bytes(&r, 1);
  r.pos += 1 + 4 + 8 + 4 + 4; /* policy, current_op, action_id, replans, failed_op */
  const int32_t detail = rd_i32(&r); /* the detail's length, its NUL included */
  r.pos += detail;
  const int32_t n = rd_i32(&r);
  r.pos += n * (1 + 1 + 4 + 4 + 8); /* op_state, op_reason, op_attempts, op_replans, op_start_utime */
  int64_t end = -1;
  for (int k = 0; k < n; k++) {
    int64_t e = rd_i64(&r);
    end = e > end ? e : end;
  }
  out->run_id = rd_i64(&r);
  out->instance_id = rd_i64(&r);
  if (r.bad)
    return FIRAS_ERR_SIZE;
  out->end_utime =
      end >= 0 && out->outcome != FIRAS_MISSION_STATUS_T_OUTCOME_HELD ? end : utime;
  return FIRAS_OK;
}

/* lcm-gen's messages point into the fixed storage (row pointers on the
 * stack): encoding allocates nothing. */
typedef struct {
  int8_t present[FIRAS_MAX_OBJECTS];
  double *d[FIRAS_MAX_OBJECTS], *q[FIRAS_MAX_OBJECTS], *v[FIRAS_MAX_OBJECTS],
      *w[FIRAS_MAX_OBJECTS];
} rows_t;

static int rows_of(const firas_poses_msg_t *m, rows_t *r)
{
  if (!m || m->poses.num_objects < 0 || m->poses.num_objects > FIRAS_MAX_OBJECTS)
    return 0;
  firas_object_poses_t *p = (firas_object_poses_t *)&m->poses; /* lcm-gen's rows are not const */
  for (int i = 0; i < p->num_objects; i++) {
    r->present[i] = (int8_t)(p->present[i] != 0);
    r->d[i] = p->displacement[i], r->q[i] = p->quaternion[i];
    r->v[i] = p->velocity[i], r->w[i] = p->angular_velocity[i];
  }
  return 1;
}

int firas_objects_encode_fixed(const firas_poses_msg_t *m, void *buf, int cap)
{
  rows_t r;
  if (!buf || !rows_of(m, &r))
    return -1;
  const firas_objects_t o = {.utime = m->utime, .tick = m->tick,
                             .num_objects = m->poses.num_objects, .present = r.present,
                             .displacement = r.d, .quaternion = r.q, .velocity = r.v,
                             .angular_velocity = r.w};
  if (firas_objects_t_encoded_size(&o) > cap)
    return -1;
  return firas_objects_t_encode(buf, 0, cap, &o);
}

int firas_world_encode_fixed(const firas_poses_msg_t *m, void *buf, int cap)
{
  rows_t r;
  if (!buf || !rows_of(m, &r))
    return -1;
  const firas_world_t o = {.utime = m->utime, .tick = m->tick, .version = m->version,
                           .num_objects = m->poses.num_objects, .present = r.present,
                           .displacement = r.d, .quaternion = r.q, .velocity = r.v,
                           .angular_velocity = r.w};
  if (firas_world_t_encoded_size(&o) > cap)
    return -1;
  return firas_world_t_encode(buf, 0, cap, &o);
}
