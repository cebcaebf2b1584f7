/* The world representation (world_model.h). */
#include "world_model.h"

#include "firas/motion.h"

#include <inttypes.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

void world_model_init(world_model_t *w, int num_objects)
{
  memset(w, 0, sizeof *w);
  w->num_objects = num_objects;
  w->world.poses.num_objects = num_objects;
  for (int i = 0; i < FIRAS_MAX_OBJECTS; i++)
    w->world.poses.quaternion[i][0] = 1;
}

static world_result_t refuse(char *why, size_t len, const char *fmt, int i, double v)
{
  if (why && len)
    snprintf(why, len, fmt, i, v);
  return WORLD_REFUSED;
}

/* One object's entry: present 0/1, finite, unit quaternion. */
static world_result_t check_object(const firas_object_poses_t *p, int i, char *why,
                                   size_t len)
{
  if (p->present[i] != 0 && p->present[i] != 1)
    return refuse(why, len, "OBJECTS present[%d] = %g, expected 0 or 1", i,
                  p->present[i]);
  const double *rows[4] = {p->displacement[i], p->quaternion[i], p->velocity[i],
                           p->angular_velocity[i]};
  static const char *const names[4] = {"displacement", "quaternion", "velocity",
                                       "angular_velocity"};
  for (int r = 0; r < 4; r++)
    if (!firas_all_finite(rows[r], r == 1 ? 4 : 3)) {
      char fmt[96];
      snprintf(fmt, sizeof fmt, "OBJECTS %s[%%d] not finite (%%g)", names[r]);
      return refuse(why, len, fmt, i, rows[r][0]);
    }
  const double *q = p->quaternion[i];
  const double n = sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  if (fabs(n - 1.0) > WORLD_QUAT_TOL)
    return refuse(why, len, "OBJECTS quaternion[%d] of length %.9g, expected 1", i, n);
  return WORLD_NEW;
}

static int same_poses(const firas_object_poses_t *a, const firas_object_poses_t *b, int n)
{
  for (int i = 0; i < n; i++)
    if (a->present[i] != b->present[i] ||
        memcmp(a->displacement[i], b->displacement[i], sizeof a->displacement[i]) ||
        memcmp(a->quaternion[i], b->quaternion[i], sizeof a->quaternion[i]) ||
        memcmp(a->velocity[i], b->velocity[i], sizeof a->velocity[i]) ||
        memcmp(a->angular_velocity[i], b->angular_velocity[i],
               sizeof a->angular_velocity[i]))
      return 0;
  return 1;
}

world_result_t world_model_on_objects(world_model_t *w, const firas_poses_msg_t *m,
                                      char *why, size_t len)
{
  if (!w || !m) {
    if (why && len)
      snprintf(why, len, "no world or message");
    return WORLD_REFUSED;
  }
  const int n = m->poses.num_objects;
  if (n != w->num_objects)
    return refuse(why, len, "OBJECTS num_objects %d, expected %g (the scenario's)", n,
                  (double)w->num_objects);
  if (w->observed && (m->tick < w->world.tick || m->utime < w->world.utime)) {
    if (why && len)
      snprintf(why, len, "OBJECTS tick %" PRId64 " older than the last (%" PRId64 ")",
               m->tick, w->world.tick);
    return WORLD_REFUSED;
  }
  for (int i = 0; i < n; i++)
    if (check_object(&m->poses, i, why, len) != WORLD_NEW)
      return WORLD_REFUSED;
  if (w->observed && m->tick == w->world.tick)
    return WORLD_REPEAT;
  if (!w->observed || !same_poses(&w->world.poses, &m->poses, n)) {
    w->world.version++;
    w->changes++;
  }
  const int64_t version = w->world.version;
  w->world = *m;
  w->world.version = version;
  w->observed = 1;
  return WORLD_NEW;
}

int world_model_due(const world_model_t *w, int64_t now_ns)
{
  return w && w->observed && now_ns - w->last_publish_ns >= WORLD_PERIOD_NS;
}

void world_model_published(world_model_t *w, int64_t now_ns)
{
  if (w)
    w->last_publish_ns = now_ns;
}

const firas_poses_msg_t *world_model_world(const world_model_t *w)
{
  return w ? &w->world : NULL;
}

int world_model_objects(const world_model_t *w, const firas_object_spec_t *rest, int n,
                        firas_object_spec_t *out, int *indices)
{
  if (!w || !rest || !out || n != w->num_objects)
    return -1;
  int k = 0;
  for (int i = 0; i < n; i++) {
    double d[3] = {0, 0, 0}, v[3];
    int present = 1;
    if (w->observed) {
      present = w->world.poses.present[i];
      memcpy(d, w->world.poses.displacement[i], sizeof d);
    } else if (firas_object_motion_at(&rest[i], 0, d, v, &present) != FIRAS_OK) {
      return -1;
    }
    if (!present)
      continue;
    out[k] = rest[i];
    if (firas_object_spec_translate(&out[k], d) != FIRAS_OK)
      return -1;
    if (indices)
      indices[k] = i;
    k++;
  }
  return k;
}
