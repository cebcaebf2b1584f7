/* The broad phase and the warm-started distances of the control law's
 * field (execution/control_field.cpp): on random scenes (every primitive
 * type, voids, both potential forms, approach-speed bound or none) around
 * the shipped arms, along random walks of the configuration,
 *  - the broad phase (cold distances) gives torques and tick reports equal
 *    bit for bit (memcmp) to the full evaluation of every pair (the law as
 *    it was before the broad phase, kept behind an internal switch);
 *  - the law as shipped (broad phase and warm starts) stays close to that:
 *    clearances within 1e-9 m, energies 1e-9, torques 1e-5 relative (the
 *    cold descent's own gradient error; boxes, cylinders, cones and spheres
 *    are never warm started: equal there);
 *  - nothing allocates in a tick with the warm starts and the broad phase.
 *
 * Linked with --wrap=malloc/calloc/realloc (tests/alloc_counter.c). */
#include "check_main.h"
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "firas/control.h"
#include "firas/model.h"
#include "firas/scenario.h"
#include "firas/world.h"

extern long alloc_counter; /* tests/alloc_counter.c (linked with --wrap) */

/* execution/control_internal.hpp: the test switches of the law. */
void firas_control_internal_modes(firas_control_t *c, int full, int cold);

static const char *const arms[] = {"ram.json", "theta4.json", "rotheta2.json"};

static firas_scenario_t sc;
static firas_model_t *model;
static firas_data_t *data;
static firas_field_t field;

static double uni(double lo, double hi) { return lo + (hi - lo) * drand48(); }

static void load_arm(int i)
{
  char path[512], err[FIRAS_ERR_LEN];
  snprintf(path, sizeof path, "%s/%s", FIRAS_SCENARIO_DIR, arms[i % 3]);
  ck_assert_msg(firas_scenario_load(path, &sc, err, sizeof err) == FIRAS_OK, "%s", err);
  ck_assert_int_eq(firas_model_create(&sc, &model), FIRAS_OK);
  ck_assert_int_eq(firas_data_create(model, &data), FIRAS_OK);
}

static void random_q(double *q)
{
  for (int j = 0; j < sc.num_joints; j++) {
    const firas_joint_spec_t *js = &sc.joints[j];
    const double lo = isfinite(js->lower) ? js->lower : -3, hi = isfinite(js->upper) ? js->upper : 3;
    q[j] = uni(lo, hi);
  }
}

static void random_prim(firas_prim_spec_t *p, const double at[3], double scale)
{
  memset(p, 0, sizeof *p);
  p->type = (firas_prim_type_t)(lrand48() % 6);
  for (int r = 0; r < 3; r++) {
    p->pose.xyz[r] = at[r];
    p->pose.rpy[r] = uni(-3, 3);
    p->size[r] = scale * uni(0.3, 1.0);
  }
  if (p->type == FIRAS_PRIM_SPHERE)
    p->size[1] = p->size[2] = p->size[0];
  if (p->type == FIRAS_PRIM_SUPERQUADRIC)
    for (int r = 0; r < 3; r++)
      p->exponents[r] = lrand48() % 2 ? uni(2, 6) : 2 + 2 * (lrand48() % 4);
}

/* Objects near the PSPs of a random configuration (some reached, some far),
 * their kinds, forms and reaches drawn at random. */
static void random_field(void)
{
  ck_assert_int_eq(firas_field_from_scenario(&sc, &field), FIRAS_OK);
  if (field.num_psps == 0 || lrand48() % 3 == 0) {
    field.num_psps = 4 + (int)(lrand48() % 20);
    for (int k = 0; k < field.num_psps; k++) {
      firas_psp_spec_t *ps = &field.psps[k];
      ps->link = (int)(lrand48() % sc.num_joints);
      for (int r = 0; r < 3; r++)
        ps->point[r] = uni(-0.1, 0.1);
      ps->radius = lrand48() % 4 ? uni(0, 0.08) : 0.0;
    }
  }
  field.potential = lrand48() % 2 ? FIRAS_POTENTIAL_DISTANCE : FIRAS_POTENTIAL_PAPER;
  field.approach_speed = lrand48() % 2 ? INFINITY : uni(0.02, 0.5);
  double q[FIRAS_MAX_JOINTS], pw[3];
  random_q(q);
  ck_assert_int_eq(firas_fk(model, data, q), FIRAS_OK);
  field.num_objects = 1 + (int)(lrand48() % 8);
  for (int i = 0; i < field.num_objects; i++) {
    firas_object_spec_t *o = &field.objects[i];
    memset(o, 0, sizeof *o);
    snprintf(o->name, sizeof o->name, "r%d", i);
    const firas_psp_spec_t *ps = &field.psps[lrand48() % field.num_psps];
    ck_assert_int_eq(firas_point_position(model, data, ps->link, ps->point, pw), FIRAS_OK);
    const double reach = uni(0.02, 1.2);
    for (int r = 0; r < 3; r++)
      pw[r] += reach * uni(-1, 1);
    const double scale = uni(0.03, 0.25);
    o->num_primitives = 1 + (int)(lrand48() % 2);
    for (int j = 0; j < o->num_primitives; j++) {
      double at[3] = {pw[0] + j * scale, pw[1], pw[2]};
      random_prim(&o->primitives[j], at, scale);
    }
    if (lrand48() % 4 == 0) { /* a void inside the first primitive's frame */
      o->num_voids = 1;
      firas_prim_spec_t *v = &o->voids[0];
      *v = o->primitives[0];
      v->type = FIRAS_PRIM_SPHERE;
      double m = fmin(v->size[0], fmin(v->size[1], v->size[2]));
      v->size[0] = v->size[1] = v->size[2] = 0.5 * m;
      memset(v->exponents, 0, sizeof v->exponents);
    }
    o->eta = uni(0.0005, 0.01);
    o->influence = uni(0.03, 0.6);
  }
}

static firas_control_t *make(int full, int cold)
{
  firas_control_options_t o = firas_control_options_from_scenario(&sc);
  o.log = NULL;
  firas_control_t *c;
  ck_assert_int_eq(firas_control_create(model, &o, &c), FIRAS_OK);
  firas_control_internal_modes(c, full, cold);
  ck_assert_int_eq(firas_control_set_field(c, &field), FIRAS_OK);
  return c;
}

typedef struct {
  double tau[FIRAS_MAX_JOINTS];
  firas_control_info_t info;
} tick_t;

static void step(firas_control_t *c, const firas_control_task_t *task, const double *q,
                 const double *qd, tick_t *t)
{
  memset(t, 0, sizeof *t);
  ck_assert_int_eq(firas_control_step(c, task, q, qd, t->tau, &t->info), FIRAS_OK);
}

static double rel_diff(double a, double b) { return fabs(a - b) / (1.0 + fabs(b)); }

/* The shipped law against the full cold one: [0] torques (relative), [1]
 * clearances (m), [2] obstacle energy (relative). */
static void worst_warm(const tick_t *w, const tick_t *f, double worst[3])
{
  for (int j = 0; j < sc.num_joints; j++)
    worst[0] = fmax(worst[0], rel_diff(w->tau[j], f->tau[j]));
  for (int i = 0; i < f->info.num_objects; i++)
    worst[1] = fmax(worst[1], fabs(w->info.clearance[i] - f->info.clearance[i]));
  worst[2] = fmax(worst[2], rel_diff(w->info.obstacle_energy, f->info.obstacle_energy));
}

/* One arm, one scene, one walk: broad == full bit for bit; shipped ~ full. */
START_TEST(broad_phase_changes_no_bit)
{
  srand48(1000 + _i);
  load_arm(_i);
  random_field();
  firas_control_t *broad = make(0, 1), *full = make(1, 1), *shipped = make(0, 0);
  firas_control_task_t task = {.xi1 = sc.control.xi1, .xi2 = sc.control.xi2};
  memcpy(task.goal, sc.plan[0].goal, sizeof task.goal);
  memcpy(task.kp, sc.control.kp, sizeof task.kp);
  double q[FIRAS_MAX_JOINTS], qd[FIRAS_MAX_JOINTS];
  random_q(q);
  int acted = 0, idle = 0;
  double worst[3] = {0, 0, 0};
  for (int t = 0; t < 60; t++) {
    if (t % 20 == 0)
      random_q(q); /* a jump: the warm starts far from the new points */
    for (int j = 0; j < sc.num_joints; j++) {
      q[j] += uni(-0.01, 0.01);
      qd[j] = uni(-1, 1);
    }
    tick_t a, b, s;
    step(broad, &task, q, qd, &a);
    step(full, &task, q, qd, &b);
    step(shipped, &task, q, qd, &s);
    ck_assert_msg(!memcmp(a.tau, b.tau, sizeof a.tau), "arm %d tick %d: torques differ", _i, t);
    ck_assert_msg(!memcmp(&a.info, &b.info, sizeof a.info), "arm %d tick %d: reports differ",
                  _i, t);
    worst_warm(&s, &b, worst);
    acted += b.info.obstacle_energy > 0;
    for (int i = 0; i < b.info.num_objects; i++)
      idle += b.info.clearance[i] > field.objects[i].influence;
  }
  /* distances within 1e-9 m and energies within 1e-9; the torques within
   * 1e-5: the cold descent's gradient (the normal at its last point) is
   * itself only good to ~1e-6 (test_world's warm suite measures it) */
  ck_assert_msg(worst[1] <= 1e-9 && worst[2] <= 1e-9 && worst[0] <= 1e-5,
                "arm %d: warm starts off by %g (torque, rel.), %g m, %g (energy, rel.)", _i,
                worst[0], worst[1], worst[2]);
  printf("broadphase: scene %2d (%s, %d objects, %d PSPs, %s): %2d/60 ticks in an influence, "
         "%3d object-ticks beyond the influence; warm vs cold: torque %.1e, clearance %.1e m, energy %.1e\n",
         _i, arms[_i % 3], field.num_objects, field.num_psps,
         field.potential == FIRAS_POTENTIAL_PAPER ? "paper" : "distance", acted, idle, worst[0],
         worst[1], worst[2]);
  firas_control_destroy(broad);
  firas_control_destroy(full);
  firas_control_destroy(shipped);
  firas_data_destroy(data);
  firas_model_destroy(model);
}
END_TEST

/* With the broad phase and the warm starts a tick still allocates nothing. */
START_TEST(no_allocation_with_broad_phase_and_warm_starts)
{
  srand48(77);
  load_arm(0);
  random_field();
  firas_control_t *c = make(0, 0);
  firas_control_task_t task = {.xi1 = sc.control.xi1, .xi2 = sc.control.xi2};
  memcpy(task.goal, sc.plan[0].goal, sizeof task.goal);
  memcpy(task.kp, sc.control.kp, sizeof task.kp);
  double q[FIRAS_MAX_JOINTS], qd[FIRAS_MAX_JOINTS] = {0};
  random_q(q);
  tick_t t;
  step(c, &task, q, qd, &t);
  int bad = 0, active = 0;
  const long allocs0 = alloc_counter;
  for (int k = 0; k < 50; k++) {
    for (int j = 0; j < sc.num_joints; j++)
      q[j] += 0.01;
    bad += firas_control_step(c, &task, q, qd, t.tau, &t.info) != FIRAS_OK;
    active += t.info.obstacle_energy > 0;
  }
  const long allocs = alloc_counter - allocs0; /* Check's asserts allocate */
  ck_assert_int_eq(bad, 0);
  ck_assert_int_eq(allocs, 0);
  ck_assert_msg(active > 0, "the field never acted");
  firas_control_destroy(c);
  firas_data_destroy(data);
  firas_model_destroy(model);
}
END_TEST

const firas_tcase_t firas_tcases[] = {
    {"control_broadphase", "broadphase", 300, NULL, NULL,
     {FIRAS_TEST_LOOP(broad_phase_changes_no_bit, 0, 24)}},
    {"control_broadphase", "alloc", 60, NULL, NULL,
     {FIRAS_TEST(no_allocation_with_broad_phase_and_warm_starts)}},
    {NULL}};
