// The execution level's control law (paper §I) behind include/firas/control.h:
// options, construction, the field of forces, the tick's entry point. The
// tick itself is control_step.cpp; the field's forces control_field.cpp.

#include "control_internal.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <new>

extern "C" firas_control_options_t firas_control_options_default(void)
{
  firas_control_options_t o;
  o.dt_s = 0.001;
  o.damping_margin = 0.5;
  o.stiffness_margin = 1.0;
  for (int j = 0; j < FIRAS_MAX_JOINTS; j++) {
    o.effort[j] = INFINITY;
    o.lower[j] = -INFINITY;
    o.upper[j] = INFINITY;
  }
  o.barrier_floor = 0.01;
  o.log = stderr;
  return o;
}

extern "C" firas_control_options_t firas_control_options_from_scenario(
    const firas_scenario_t *sc)
{
  firas_control_options_t o = firas_control_options_default();
  if (!sc)
    return o;
  o.dt_s = sc->sim.dt_s;
  for (int j = 0; j < sc->num_joints && j < FIRAS_MAX_JOINTS; j++) {
    o.effort[j] = sc->joints[j].effort;
    o.lower[j] = sc->joints[j].lower;
    o.upper[j] = sc->joints[j].upper;
  }
  return o;
}

extern "C" firas_status_t firas_control_create(const firas_model_t *model,
                                               const firas_control_options_t *opt,
                                               firas_control_t **out)
{
  if (out)
    *out = nullptr;
  if (!model || !out)
    return FIRAS_ERR_INVALID_ARG;
  firas_control_options_t o = opt ? *opt : firas_control_options_default();
  int n = firas_model_num_joints(model);
  if (n < 1 || n > kMax)
    return FIRAS_ERR_SIZE;
  if (!(o.dt_s > 0.0) || !std::isfinite(o.dt_s) || !(o.damping_margin > 0.0) ||
      !(o.damping_margin < 2.0) || !(o.stiffness_margin > 0.0) ||
      !(o.stiffness_margin < 3.0))
    return FIRAS_ERR_INVALID_ARG;
  for (int j = 0; j < n; j++)
    if (!(o.effort[j] > 0.0) || !(o.lower[j] < o.upper[j])) // rejects NaN too
      return FIRAS_ERR_INVALID_ARG;
  if (!(o.barrier_floor > 0.0) || !(o.barrier_floor < 1.0))
    return FIRAS_ERR_INVALID_ARG;

  firas_control_t *c;
  try {
    c = new firas_control(n);
  } catch (...) {
    return FIRAS_ERR_NOMEM;
  }
  c->model = model;
  c->opt = o;
  firas_status_t st = firas_data_create(model, &c->data);
  if (st != FIRAS_OK) {
    delete c;
    return st;
  }
  *out = c;
  return FIRAS_OK;
}

extern "C" void firas_control_destroy(firas_control_t *ctl)
{
  if (!ctl)
    return;
  firas_data_destroy(ctl->data);
  delete ctl;
}

static bool pos_finite(double v) { return std::isfinite(v) && v > 0.0; }

// The field's objects built into `built` (firas_field_check passed): each
// one firas_object_init accepts, with f0 > 0 for every primitive and void.
static firas_status_t build_objects(const firas_field_t *f, firas_object_t *built)
{
  for (int i = 0; i < f->num_objects; i++) {
    const firas_object_spec_t *os = &f->objects[i];
    firas_object_t *o = &built[i];
    if (firas_object_init(os, o) != FIRAS_OK)
      return FIRAS_ERR_INVALID_ARG;
    // the law reads eta and influence from the spec's values
    o->eta = os->eta;
    o->influence = os->influence;
    if (o->num_primitives != os->num_primitives || o->num_voids != os->num_voids)
      return FIRAS_ERR_INVALID_ARG;
    for (int j = 0; j < o->num_primitives; j++)
      if (!pos_finite(o->f0[j]))
        return FIRAS_ERR_INVALID_ARG;
    for (int j = 0; j < o->num_voids; j++)
      if (!pos_finite(o->f0_void[j]))
        return FIRAS_ERR_INVALID_ARG;
  }
  return FIRAS_OK;
}

namespace {

// Owners of buffer 1 - cur and next_field (firas_control.prep_state).
enum { kPrepFree = 0, kPrepBusy, kPrepReady, kPrepTaking };

// Takes buffer 1 - cur for the preparer: from free, or from a prepared
// field not yet swapped (replaced); waits out a swap in progress (O(1)).
void prep_acquire(firas_control_t *c)
{
  for (;;) {
    int s = kPrepFree;
    if (c->prep_state.compare_exchange_weak(s, kPrepBusy, std::memory_order_acquire))
      return;
    s = kPrepReady;
    if (c->prep_state.compare_exchange_weak(s, kPrepBusy, std::memory_order_acquire))
      return;
  }
}

// The objects of `field` and their bounding spheres into buffer `next`.
firas_status_t build_into(firas_control_t *c, const firas_field_t *field, int next)
{
  firas_status_t st = firas_field_check(field, c->n, nullptr, 0);
  if (st == FIRAS_OK)
    st = build_objects(field, c->objbuf[next]);
  if (st != FIRAS_OK)
    return st;
  for (int i = 0; i < field->num_objects; i++) {
    const firas_object_t *o = &c->objbuf[next][i];
    for (int j = 0; j < o->num_primitives + o->num_voids; j++) {
      const firas_primitive_t *pr =
          j < o->num_primitives ? &o->primitives[j] : &o->voids[j - o->num_primitives];
      std::memcpy(c->bs_c[next][i][j], pr->p, sizeof pr->p);
      c->bs_r[next][i][j] = bound_radius(pr);
    }
  }
  set_field_balls(c, field, next);
  return FIRAS_OK;
}

// The used part of a field (counts, the objects and PSPs in use, scalars):
// what the tick reads, so a swap costs the field's size, not its capacity.
void copy_used(firas_field_t *dst, const firas_field_t *src)
{
  dst->potential = src->potential;
  dst->num_objects = src->num_objects;
  std::memcpy(dst->objects, src->objects,
              (size_t)src->num_objects * sizeof src->objects[0]);
  std::memcpy(dst->object_id, src->object_id,
              (size_t)src->num_objects * sizeof src->object_id[0]);
  dst->num_psps = src->num_psps;
  std::memcpy(dst->psps, src->psps, (size_t)src->num_psps * sizeof src->psps[0]);
  dst->approach_speed = src->approach_speed;
  dst->eta_q = src->eta_q;
  std::memcpy(dst->rho_q, src->rho_q, sizeof dst->rho_q);
}

} // namespace

extern "C" firas_status_t firas_control_prepare_field(firas_control_t *ctl,
                                                      const firas_field_t *field)
{
  if (!ctl)
    return FIRAS_ERR_INVALID_ARG;
  prep_acquire(ctl);
  // cur changes only in a swap, which needs kPrepReady: stable while busy
  const int next = 1 - ctl->cur;
  firas_status_t st = field ? build_into(ctl, field, next) : FIRAS_OK;
  if (st == FIRAS_OK && field)
    copy_used(&ctl->next_field, field);
  ctl->next_have_field = field != nullptr;
  ctl->prep_state.store(st == FIRAS_OK ? kPrepReady : kPrepFree,
                        std::memory_order_release);
  return st;
}

extern "C" int firas_control_swap_field(firas_control_t *ctl)
{
  if (!ctl)
    return 0;
  int s = kPrepReady;
  if (!ctl->prep_state.compare_exchange_strong(s, kPrepTaking,
                                               std::memory_order_acquire))
    return 0;
  const int next = 1 - ctl->cur;
  if (ctl->next_have_field)
    copy_used(&ctl->field, &ctl->next_field);
  // the warm starts' hints belong to the old field's shapes (tick-side
  // state: reset here, on the tick's thread, never by the preparer)
  for (int k = 0; k < ctl->field.num_psps; k++)
    for (int i = 0; i < ctl->field.num_objects; i++)
      for (auto &h : ctl->hint[k][i])
        h.valid = 0;
  ctl->cur = next;
  ctl->objects = ctl->objbuf[next];
  std::memset(ctl->moved, 0, sizeof ctl->moved); // built at the field's geometry
  std::memset(ctl->absent, 0, sizeof ctl->absent);
  ctl->have_field = ctl->next_have_field;
  ctl->prep_state.store(kPrepFree, std::memory_order_release);
  return 1;
}

namespace {

// Where object i of the current field is to be, from world (follow_world).
bool world_target(const firas_control_t *c, int i, const firas_object_poses_t *w,
                  double ahead_s, double d[3], int *present)
{
  const int id = c->field.object_id[i];
  *present = 1;
  d[0] = d[1] = d[2] = 0.0;
  if (id < 0 || id >= w->num_objects)
    return true;
  *present = w->present[id] != 0;
  for (int a = 0; a < 3; a++)
    d[a] = w->displacement[id][a] + ahead_s * w->velocity[id][a];
  return finite3(d);
}

// Object i of the current buffer translated by delta, with its balls.
void translate_object(firas_control_t *c, int i, const double delta[3])
{
  const int cur = c->cur;
  firas_object_t *o = &c->objbuf[cur][i];
  firas_object_translate(o, delta);
  for (int j = 0; j < o->num_primitives + o->num_voids; j++)
    for (int a = 0; a < 3; a++) {
      c->bs_c[cur][i][j][a] += delta[a];
      c->act[cur][i][j].c[a] += delta[a];
    }
}

} // namespace

extern "C" firas_status_t firas_control_follow_world(firas_control_t *ctl,
                                                     const firas_object_poses_t *world,
                                                     double ahead_s)
{
  if (!ctl || !world || world->num_objects < 0 || world->num_objects > FIRAS_MAX_OBJECTS)
    return FIRAS_ERR_INVALID_ARG;
  if (!std::isfinite(ahead_s))
    return FIRAS_ERR_NONFINITE;
  const int n = ctl->have_field ? ctl->field.num_objects : 0;
  double d[FIRAS_MAX_OBJECTS][3];
  int present[FIRAS_MAX_OBJECTS];
  for (int i = 0; i < n; i++)
    if (!world_target(ctl, i, world, ahead_s, d[i], &present[i]))
      return FIRAS_ERR_NONFINITE;
  for (int i = 0; i < n; i++) {
    ctl->absent[i] = !present[i];
    const double delta[3] = {d[i][0] - ctl->moved[i][0], d[i][1] - ctl->moved[i][1],
                             d[i][2] - ctl->moved[i][2]};
    if (delta[0] != 0 || delta[1] != 0 || delta[2] != 0)
      translate_object(ctl, i, delta);
    std::memcpy(ctl->moved[i], d[i], sizeof ctl->moved[i]);
  }
  return FIRAS_OK;
}

extern "C" int firas_control_field_waiting(const firas_control_t *ctl)
{
  return ctl && ctl->prep_state.load(std::memory_order_acquire) == kPrepReady;
}

extern "C" firas_status_t firas_control_set_field(firas_control_t *ctl,
                                                  const firas_field_t *field)
{
  firas_status_t st = firas_control_prepare_field(ctl, field);
  if (st == FIRAS_OK)
    firas_control_swap_field(ctl);
  return st;
}

extern "C" firas_status_t firas_control_step(firas_control_t *ctl,
                                             const firas_control_task_t *task,
                                             const double *q, const double *qd,
                                             double *tau,
                                             firas_control_info_t *info)
{
  if (!ctl || !task || !q || !qd || !tau)
    return FIRAS_ERR_INVALID_ARG;
  try {
    return control_tick(ctl, task, q, qd, tau, info);
  } catch (...) { // Eigen does not throw with fixed-max sizes; belt and braces
    return FIRAS_ERR_NOMEM;
  }
}
