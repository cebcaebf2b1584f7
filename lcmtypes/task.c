/* The EXEC_TASK codec (task.h): field <-> message, and the message's checks. */
#include "firas/task.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "codec_reason.h"
#include "firas/bus.h"

/* ---- field -> message */

static void prim_to_msg(const firas_prim_spec_t *s, firas_primitive_msg_t *m)
{
  memset(m, 0, sizeof *m);
  m->type = (int8_t)s->type;
  memcpy(m->xyz, s->pose.xyz, sizeof m->xyz);
  memcpy(m->rpy, s->pose.rpy, sizeof m->rpy);
  memcpy(m->size, s->size, sizeof m->size);
  memcpy(m->exponents, s->exponents, sizeof m->exponents);
}

static int counts_fit(const firas_field_t *f, int n)
{
  if (!in_range(n, 1, FIRAS_MAX_JOINTS) ||
      !in_range(f->num_objects, 0, FIRAS_MAX_OBJECTS) ||
      !in_range(f->num_psps, 0, FIRAS_MAX_PSPS))
    return 0;
  for (int i = 0; i < f->num_objects; i++)
    if (!in_range(f->objects[i].num_primitives, 0, FIRAS_MAX_OBJECT_PRIMS) ||
        !in_range(f->objects[i].num_voids, 0, FIRAS_MAX_OBJECT_PRIMS))
      return 0;
  return 1;
}

firas_status_t firas_task_from_field(const firas_field_t *f, int num_joints,
                                     firas_task_storage_t *st,
                                     firas_exec_task_t *msg)
{
  if (!f || !st || !msg || !counts_fit(f, num_joints))
    return FIRAS_ERR_INVALID_ARG;
  msg->potential = (int8_t)f->potential;
  for (int i = 0; i < f->num_objects; i++) {
    const firas_object_spec_t *o = &f->objects[i];
    firas_object_msg_t *m = &st->objects[i];
    for (int j = 0; j < o->num_primitives; j++)
      prim_to_msg(&o->primitives[j], &st->primitives[i][j]);
    for (int j = 0; j < o->num_voids; j++)
      prim_to_msg(&o->voids[j], &st->voids[i][j]);
    m->num_primitives = o->num_primitives;
    m->primitives = st->primitives[i];
    m->num_voids = o->num_voids;
    m->voids = st->voids[i];
    m->eta = o->eta;
    m->influence = o->influence;
  }
  msg->num_objects = f->num_objects;
  msg->objects = st->objects;
  for (int i = 0; i < f->num_objects; i++)
    st->object_ids[i] = f->object_id[i];
  msg->object_ids = st->object_ids;
  for (int k = 0; k < f->num_psps; k++) {
    st->psps[k].link = f->psps[k].link;
    memcpy(st->psps[k].point, f->psps[k].point, sizeof st->psps[k].point);
    st->psps[k].radius = f->psps[k].radius;
  }
  msg->num_psps = f->num_psps;
  msg->psps = st->psps;
  msg->approach_speed = f->approach_speed;
  msg->eta_q = f->eta_q;
  memcpy(st->rho_q, f->rho_q, sizeof(double) * num_joints);
  msg->num_joints = num_joints;
  msg->rho_q = st->rho_q;
  return FIRAS_OK;
}

/* ---- message -> field. Counts are copied as they are (firas_field_check
 * judges them); arrays are read only when their count is in range. */

static void prim_to_spec(const firas_primitive_msg_t *m, firas_prim_spec_t *s)
{
  s->type = (firas_prim_type_t)m->type;
  memcpy(s->pose.xyz, m->xyz, sizeof s->pose.xyz);
  memcpy(s->pose.rpy, m->rpy, sizeof s->pose.rpy);
  memcpy(s->size, m->size, sizeof s->size);
  memcpy(s->exponents, m->exponents, sizeof s->exponents);
}

static int fits(int count) { return in_range(count, 0, FIRAS_MAX_OBJECT_PRIMS); }

static firas_status_t object_to_spec(const firas_object_msg_t *m, int i,
                                     firas_object_spec_t *o, char *why, size_t len)
{
  if (!m->primitives)
    return reason(FIRAS_ERR_INVALID_ARG, why, len,
                  "objects[%d].num_primitives %d, expected 1..%d", i,
                  (int)m->num_primitives, FIRAS_MAX_OBJECT_PRIMS);
  if (m->num_voids > 0 && !m->voids)
    return reason(FIRAS_ERR_INVALID_ARG, why, len,
                  "objects[%d].num_voids %d, expected 0..%d", i, (int)m->num_voids,
                  FIRAS_MAX_OBJECT_PRIMS);
  snprintf(o->name, sizeof o->name, "task object %d", i);
  o->num_primitives = m->num_primitives;
  o->num_voids = m->num_voids;
  for (int j = 0; fits(m->num_primitives) && j < m->num_primitives; j++)
    prim_to_spec(&m->primitives[j], &o->primitives[j]);
  for (int j = 0; fits(m->num_voids) && j < m->num_voids; j++)
    prim_to_spec(&m->voids[j], &o->voids[j]);
  o->eta = m->eta;
  o->influence = m->influence;
  o->contact = FIRAS_CONTACT_PHYSICAL;
  return FIRAS_OK;
}

firas_status_t firas_task_psps_to_field(const firas_exec_task_t *msg,
                                        int num_joints, firas_psp_spec_t *out,
                                        char *why, size_t len)
{
  if (!msg || !out)
    return reason(FIRAS_ERR_INVALID_ARG, why, len, "no message");
  if (msg->num_psps > 0 && !msg->psps)
    return reason(FIRAS_ERR_INVALID_ARG, why, len, "num_psps %d, expected 0..%d",
                  (int)msg->num_psps, FIRAS_MAX_PSPS);
  const int np = msg->num_psps <= FIRAS_MAX_PSPS ? msg->num_psps : 0;
  for (int k = 0; k < np; k++) {
    out[k].link = msg->psps[k].link;
    memcpy(out[k].point, msg->psps[k].point, sizeof out[k].point);
    out[k].radius = msg->psps[k].radius;
  }
  return firas_field_check_psps(out, msg->num_psps, num_joints, why, len);
}

/* What a message must satisfy beyond its field: its arrays, rho_q for every
 * joint of the model, a finite approach speed. */
static firas_status_t message_rules(const firas_exec_task_t *t, int n, char *why,
                                    size_t len)
{
  if (t->num_objects > 0 && !t->objects)
    return reason(FIRAS_ERR_INVALID_ARG, why, len, "num_objects %d, expected 0..%d",
                  (int)t->num_objects, FIRAS_MAX_OBJECTS);
  if (t->num_objects > 0 && !t->object_ids)
    return reason(FIRAS_ERR_INVALID_ARG, why, len, "object_ids missing for %d objects",
                  (int)t->num_objects);
  if (!pos_finite(t->approach_speed))
    return reason(isnan(t->approach_speed) ? FIRAS_ERR_NONFINITE
                                           : FIRAS_ERR_INVALID_ARG,
                  why, len, "approach_speed %g, expected finite > 0 (m/s)",
                  t->approach_speed);
  if (t->num_joints != n || !t->rho_q)
    return reason(FIRAS_ERR_INVALID_ARG, why, len,
                  "num_joints %d (rho_q), the model has %d", (int)t->num_joints, n);
  firas_status_t st = firas_field_check_rho_q(t->rho_q, n, why, len);
  return st == FIRAS_OK ? firas_task_check_posture(t, n, why, len) : st;
}

firas_status_t firas_task_check_posture(const firas_exec_task_t *t, int n, char *why,
                                        size_t len)
{
  if (!t)
    return reason(FIRAS_ERR_INVALID_ARG, why, len, "no message");
  if (t->num_posture == 0)
    return FIRAS_OK;
  if (t->num_posture != n)
    return reason(FIRAS_ERR_INVALID_ARG, why, len,
                  "num_posture %d, expected 0 or %d (the model's joints)",
                  (int)t->num_posture, n);
  if (!t->posture_q || !t->posture_kq)
    return reason(FIRAS_ERR_INVALID_ARG, why, len,
                  "num_posture %d without its posture_q or posture_kq", n);
  for (int j = 0; j < n; j++)
    if (!isfinite(t->posture_q[j]))
      return reason(FIRAS_ERR_NONFINITE, why, len, "posture_q[%d] = %g, expected finite",
                    j, t->posture_q[j]);
  for (int j = 0; j < n; j++)
    if (!nonneg_finite(t->posture_kq[j]))
      return reason(code_of(t->posture_kq[j]), why, len,
                    "posture_kq[%d] = %g, expected finite >= 0", j, t->posture_kq[j]);
  return FIRAS_OK;
}

firas_status_t firas_task_to_field(const firas_exec_task_t *t, int n,
                                   firas_field_t *f, char *why, size_t len)
{
  if (!t || !f || !in_range(n, 1, FIRAS_MAX_JOINTS))
    return reason(FIRAS_ERR_INVALID_ARG, why, len, "no message, field or model");
  firas_status_t st = message_rules(t, n, why, len);
  if (st != FIRAS_OK)
    return st;
  memset(f, 0, sizeof *f);
  f->potential = (firas_potential_form_t)t->potential;
  f->num_objects = t->num_objects;
  const int no = t->num_objects <= FIRAS_MAX_OBJECTS ? t->num_objects : 0;
  for (int i = 0; i < no; i++)
    if ((st = object_to_spec(&t->objects[i], i, &f->objects[i], why, len)) != FIRAS_OK)
      return st;
    else
      f->object_id[i] = t->object_ids[i];
  if ((st = firas_task_psps_to_field(t, n, f->psps, why, len)) != FIRAS_OK)
    return st;
  f->num_psps = t->num_psps;
  f->approach_speed = t->approach_speed;
  f->eta_q = t->eta_q;
  memcpy(f->rho_q, t->rho_q, sizeof(double) * n);
  return firas_field_check(f, n, why, len);
}

/* A unit vector within FIRAS_TASK_UNIT_TOL; else its reason. */
static firas_status_t unit_vector(const double v[3], const char *name, char *why,
                                  size_t len)
{
  const double nrm = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
  if (firas_all_finite(v, 3) && fabs(nrm - 1.0) <= FIRAS_TASK_UNIT_TOL)
    return FIRAS_OK;
  return reason(firas_all_finite(v, 3) ? FIRAS_ERR_INVALID_ARG : FIRAS_ERR_NONFINITE,
                why, len, "%s [%g %g %g], expected a unit vector (length within %g of 1)",
                name, v[0], v[1], v[2], FIRAS_TASK_UNIT_TOL);
}

/* The attitude part of the header (task.h). */
static firas_status_t check_attitude(const firas_exec_task_t *t, char *why, size_t len)
{
  if (t->attitude == FIRAS_EXEC_TASK_T_ATTITUDE_NONE)
    return FIRAS_OK;
  firas_status_t st = FIRAS_OK;
  if (t->attitude == FIRAS_EXEC_TASK_T_ATTITUDE_AXIS) {
    if ((st = unit_vector(t->tool_axis, "tool_axis", why, len)) != FIRAS_OK ||
        (st = unit_vector(t->attitude_direction, "attitude_direction", why, len)) !=
            FIRAS_OK)
      return st;
  } else if (t->attitude == FIRAS_EXEC_TASK_T_ATTITUDE_FRAME) {
    if (!firas_all_finite(t->attitude_rpy, 3))
      return reason(FIRAS_ERR_NONFINITE, why, len,
                    "attitude_rpy [%g %g %g], expected finite (rad)", t->attitude_rpy[0],
                    t->attitude_rpy[1], t->attitude_rpy[2]);
  } else {
    return reason(FIRAS_ERR_INVALID_ARG, why, len,
                  "attitude %d, expected 0 (none), 1 (axis) or 2 (frame)",
                  (int)t->attitude);
  }
  if (!pos_finite(t->attitude_gain))
    return reason(code_of(t->attitude_gain), why, len,
                  "attitude_gain %g, expected finite > 0 (N.m/rad)", t->attitude_gain);
  if (!nonneg_finite(t->attitude_damping))
    return reason(code_of(t->attitude_damping), why, len,
                  "attitude_damping %g, expected finite >= 0 (N.m.s/rad)",
                  t->attitude_damping);
  return FIRAS_OK;
}

firas_status_t firas_task_check_header(const firas_exec_task_t *t, char *why,
                                       size_t len)
{
  if (!t)
    return reason(FIRAS_ERR_INVALID_ARG, why, len, "no message");
  if (t->task_id <= 0)
    return reason(FIRAS_ERR_INVALID_ARG, why, len, "task_id %lld, expected > 0",
                  (long long)t->task_id);
  if (!firas_all_finite(t->goal, 3))
    return reason(FIRAS_ERR_NONFINITE, why, len, "goal not finite");
  for (int i = 0; i < 3; i++)
    if (!nonneg_finite(t->kp[i]))
      return reason(code_of(t->kp[i]), why, len, "kp[%d] = %g, expected finite >= 0",
                    i, t->kp[i]);
  if (!nonneg_finite(t->xi1) || !nonneg_finite(t->xi2))
    return reason(code_of(t->xi1 + t->xi2), why, len,
                  "xi1 %g xi2 %g, expected finite >= 0", t->xi1, t->xi2);
  if (!nonneg_finite(t->goal_radius))
    return reason(code_of(t->goal_radius), why, len,
                  "goal_radius %g, expected finite >= 0 (m; 0: off)", t->goal_radius);
  if (!pos_finite(t->tolerance) || !pos_finite(t->rest_speed) ||
      !pos_finite(t->stall_time_s))
    return reason(code_of(t->tolerance + t->rest_speed + t->stall_time_s), why, len,
                  "tolerance %g rest_speed %g stall_time_s %g, expected finite > 0",
                  t->tolerance, t->rest_speed, t->stall_time_s);
  return check_attitude(t, why, len);
}
