/* The no-allocation decoders of bus.h: LCM's wire format read directly
 * (big-endian integers, IEEE doubles as their 64-bit pattern), in the
 * field order of arm_state_t.lcm and arm_command_t.lcm. The fingerprints
 * come from lcm-gen's code, so a change of a .lcm file that is not made
 * here too fails the fingerprint check, and tests/lcmtypes/test_bus.c. */
#include "firas/bus.h"

#include <string.h>

#include "firas_arm_command_t.h"
#include "firas_arm_state_t.h"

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
  return r.bad ? FIRAS_ERR_SIZE : FIRAS_OK;
}
