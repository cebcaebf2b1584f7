/* The evolving world (motion.h): an object's displacement, velocity and
 * presence at a sim time, and rigid translations of built objects. */
#include "firas/motion.h"

#include <math.h>
#include <string.h>

#define TWO_PI 6.28318530717958647692

static void scale3(const double a[3], double s, double out[3])
{
  for (int i = 0; i < 3; i++)
    out[i] = a[i] * s;
}

static void linear_at(const firas_motion_spec_t *m, double t, double d[3], double v[3])
{
  double s = t - m->start_s;
  int moving = s >= 0.0 && s < m->duration_s;
  s = s < 0.0 ? 0.0 : (s > m->duration_s ? m->duration_s : s);
  scale3(m->velocity, s, d);
  scale3(m->velocity, moving ? 1.0 : 0.0, v);
}

static void periodic_at(const firas_motion_spec_t *m, double t, double d[3], double v[3])
{
  const double w = TWO_PI / m->period_s, a = w * t + m->phase;
  scale3(m->axis, m->amplitude * sin(a), d);
  scale3(m->axis, m->amplitude * w * cos(a), v);
}

static void waypoints_at(const firas_motion_spec_t *m, double t, double d[3], double v[3])
{
  const int n = m->num_waypoints;
  memset(v, 0, 3 * sizeof(double));
  if (t <= m->waypoint_t[0]) {
    memcpy(d, m->waypoint_d[0], 3 * sizeof(double));
    return;
  }
  for (int k = 0; k + 1 < n; k++) {
    const double t0 = m->waypoint_t[k], t1 = m->waypoint_t[k + 1];
    if (t < t1) {
      const double u = (t - t0) / (t1 - t0);
      for (int i = 0; i < 3; i++) {
        const double a = m->waypoint_d[k][i], b = m->waypoint_d[k + 1][i];
        d[i] = a + u * (b - a);
        v[i] = (b - a) / (t1 - t0);
      }
      return;
    }
  }
  memcpy(d, m->waypoint_d[n - 1], 3 * sizeof(double));
}

firas_status_t firas_object_motion_at(const firas_object_spec_t *ob, double t_s,
                                      double d[3], double v[3], int *present)
{
  double dd[3] = {0, 0, 0}, vv[3] = {0, 0, 0};
  int pr = 0;
  firas_status_t st = FIRAS_OK;
  if (!ob) {
    st = FIRAS_ERR_INVALID_ARG;
  } else if (!isfinite(t_s)) {
    st = FIRAS_ERR_NONFINITE;
  } else {
    const firas_motion_spec_t *m = &ob->motion;
    switch (m->kind) {
    case FIRAS_MOTION_NONE: break;
    case FIRAS_MOTION_LINEAR: linear_at(m, t_s, dd, vv); break;
    case FIRAS_MOTION_PERIODIC: periodic_at(m, t_s, dd, vv); break;
    case FIRAS_MOTION_WAYPOINTS:
      if (m->num_waypoints < 1 || m->num_waypoints > FIRAS_MAX_WAYPOINTS)
        st = FIRAS_ERR_INVALID_ARG;
      else
        waypoints_at(m, t_s, dd, vv);
      break;
    default: st = FIRAS_ERR_INVALID_ARG;
    }
    if (st == FIRAS_OK)
      pr = ob->appears_at <= t_s && (ob->disappears_at <= 0.0 || t_s < ob->disappears_at);
    else
      memset(dd, 0, sizeof dd), memset(vv, 0, sizeof vv);
  }
  if (d) memcpy(d, dd, sizeof dd);
  if (v) memcpy(v, vv, sizeof vv);
  if (present) *present = pr;
  return st;
}

int firas_object_evolves(const firas_object_spec_t *ob)
{
  return ob && (ob->motion.kind != FIRAS_MOTION_NONE || ob->appears_at > 0.0 ||
                ob->disappears_at > 0.0);
}

int firas_scenario_evolves(const firas_scenario_t *sc)
{
  for (int i = 0; sc && i < sc->num_objects; i++)
    if (firas_object_evolves(&sc->objects[i]))
      return 1;
  return 0;
}

static int finite3(const double a[3])
{
  return isfinite(a[0]) && isfinite(a[1]) && isfinite(a[2]);
}

firas_status_t firas_object_translate(firas_object_t *obj, const double delta[3])
{
  if (!obj || !delta)
    return FIRAS_ERR_INVALID_ARG;
  if (!finite3(delta))
    return FIRAS_ERR_NONFINITE;
  for (int j = 0; j < obj->num_primitives; j++)
    for (int i = 0; i < 3; i++)
      obj->primitives[j].p[i] += delta[i];
  for (int j = 0; j < obj->num_voids; j++)
    for (int i = 0; i < 3; i++)
      obj->voids[j].p[i] += delta[i];
  return FIRAS_OK;
}

firas_status_t firas_object_spec_translate(firas_object_spec_t *spec,
                                           const double delta[3])
{
  if (!spec || !delta)
    return FIRAS_ERR_INVALID_ARG;
  if (!finite3(delta))
    return FIRAS_ERR_NONFINITE;
  for (int j = 0; j < spec->num_primitives; j++)
    for (int i = 0; i < 3; i++)
      spec->primitives[j].pose.xyz[i] += delta[i];
  for (int j = 0; j < spec->num_voids; j++)
    for (int i = 0; i < 3; i++)
      spec->voids[j].pose.xyz[i] += delta[i];
  return FIRAS_OK;
}
