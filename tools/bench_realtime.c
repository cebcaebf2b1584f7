/* The real-time measurements of firas-bench.
 *
 * floor: what the machine itself allows, the wake-up lateness of a loop
 * that does nothing but sleep to a 1 kHz deadline at the plant's priority
 * (a plant's deadline miss is a wake-up a period late: the same count).
 * On a virtual machine the hypervisor's pauses show here, whatever the
 * processes do; the plant's misses are to be read against it.
 *
 * tasks: EXEC_TASKs with 10 objects at a fixed period, the
 * sender of the benchmark's realtime-tasks line (tools/bench.sh: plant and
 * execution in real time, this beside them, firas-bench watch counting
 * the plant's deadline misses): a task's set-up must never delay a tick
 * (issue 11).
 *
 * Each task is the scenario's first op (goal, gains, tolerances) with the
 * scenario's objects and PSPs, padded to 10 objects by shapes whose f0 is
 * costly (ellipsoids, superquadrics, boxes, cylinders, cones) placed 3 m
 * away, beyond every influence: the motion is the plan's, the set-up
 * costs what 10 objects cost. The sender is one strategic instance (a
 * random instance id) working for whichever run the plant is in (run id
 * 0); its task ids count up from 1,000,000, each one new.
 *
 * What crossed the bus says whether execution took them: the EXEC_STATUS
 * messages heard meanwhile, whose task holder is this sender, give the
 * number of distinct task ids of ours that execution ran. */
#include <lcm/lcm.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "bench_realtime.h"
#include "firas/bus.h"
#include "firas/field.h"
#include "firas/guard.h"
#include "firas/task.h"
#include "firas_exec_status_t.h"
#include "firas_exec_task_t.h"

#define NUM_OBJECTS 10
#define FIRST_ID 1000000

/* Object i (beyond the scenario's) of the padding: a costly shape far away. */
static void pad_object(int i, firas_object_spec_t *o, const firas_scenario_t *sc)
{
  static const firas_prim_type_t types[] = {
      FIRAS_PRIM_ELLIPSOID, FIRAS_PRIM_SUPERQUADRIC, FIRAS_PRIM_BOX,
      FIRAS_PRIM_CYLINDER, FIRAS_PRIM_CONE};
  memset(o, 0, sizeof *o);
  snprintf(o->name, sizeof o->name, "bench %d", i);
  o->num_primitives = 1;
  firas_prim_spec_t *p = &o->primitives[0];
  p->type = types[i % 5];
  p->pose.xyz[0] = 3.0 + 0.5 * i;
  p->pose.xyz[1] = 0.3 * i;
  p->pose.xyz[2] = 0.5;
  p->pose.rpy[0] = 0.1 * i;
  p->pose.rpy[2] = 0.2 * i;
  p->size[0] = 0.1 + 0.01 * i;
  p->size[1] = p->type == FIRAS_PRIM_CYLINDER || p->type == FIRAS_PRIM_CONE
                   ? 0.15
                   : 0.07 + 0.01 * i;
  p->size[2] = 0.05 + 0.01 * i;
  if (p->type == FIRAS_PRIM_SUPERQUADRIC)
    p->exponents[0] = p->exponents[1] = p->exponents[2] = 4;
  o->eta = sc->num_objects > 0 ? sc->objects[0].eta : 0.01;
  o->influence = 0.1;
}

/* The task: the scenario's field padded to 10 objects, its first op. */
static firas_status_t make_task(const firas_scenario_t *sc, firas_field_t *f,
                                firas_task_storage_t *storage, firas_exec_task_t *t)
{
  if (sc->num_ops < 1 || sc->plan[0].op != FIRAS_OP_MOVE)
    return FIRAS_ERR_INVALID_ARG;
  firas_status_t st = firas_field_from_scenario(sc, f);
  if (st != FIRAS_OK)
    return st;
  for (int i = f->num_objects; i < NUM_OBJECTS; i++)
    pad_object(i, &f->objects[i], sc);
  if (f->num_objects < NUM_OBJECTS)
    f->num_objects = NUM_OBJECTS;
  memset(t, 0, sizeof *t);
  if ((st = firas_task_from_field(f, sc->num_joints, storage, t)) != FIRAS_OK)
    return st;
  memcpy(t->goal, sc->plan[0].goal, sizeof t->goal);
  memcpy(t->kp, sc->control.kp, sizeof t->kp);
  t->xi1 = sc->control.xi1;
  t->xi2 = sc->control.xi2;
  t->tolerance = sc->plan[0].tolerance;
  t->rest_speed = sc->plan[0].rest_speed;
  t->stall_time_s = sc->control.stall_time_s;
  return FIRAS_OK;
}

typedef struct {
  int64_t instance_id, last_task, started;
} heard_t;

static void on_status(const lcm_recv_buf_t *rbuf, const char *ch, void *user)
{
  (void)ch;
  heard_t *h = user;
  firas_exec_status_t s;
  if (firas_exec_status_decode_guarded(rbuf->data, (int)rbuf->data_size, &s, NULL, 0))
    return;
  if (s.task_holder_id == h->instance_id && s.task_id >= FIRST_ID &&
      s.task_id != h->last_task) {
    h->last_task = s.task_id;
    h->started++;
  }
  firas_exec_status_t_decode_cleanup(&s);
}

firas_status_t bench_tasks(const firas_proc_t *p, char **a, int n)
{
  const double period_ms = n > 2 ? atof(a[2]) : 100.0;
  const double seconds = n > 3 ? atof(a[3]) : 10.0;
  static firas_scenario_t sc;
  static firas_field_t f;
  static firas_task_storage_t storage;
  static unsigned char buf[1 << 20];
  char err[FIRAS_ERR_LEN];
  firas_channels_t ch;
  firas_exec_task_t t;
  if (!(period_ms >= 1) || !(seconds > 0)) {
    fprintf(stderr, "firas-bench: tasks: PERIOD_MS >= 1 and S > 0 expected\n");
    return FIRAS_ERR_INVALID_ARG;
  }
  if (firas_scenario_load(a[1], &sc, err, sizeof err) != FIRAS_OK) {
    fprintf(stderr, "firas-bench: %s\n", err);
    return FIRAS_ERR_INVALID_ARG;
  }
  if (make_task(&sc, &f, &storage, &t) != FIRAS_OK) {
    fprintf(stderr, "firas-bench: tasks: %s: no task of its first op "
                    "(a move) with %d objects\n", a[1], NUM_OBJECTS);
    return FIRAS_ERR_INVALID_ARG;
  }
  if (firas_channels_make(&ch, p->prefix) != FIRAS_OK)
    return FIRAS_ERR_INVALID_ARG;
  heard_t h = {0};
  if (firas_random_id(&h.instance_id) != FIRAS_OK)
    return FIRAS_ERR_LCM;
  lcm_t *lcm = NULL;
  if (firas_proc_lcm(p, &lcm) != FIRAS_OK)
    return FIRAS_ERR_LCM;
  lcm_subscribe(lcm, ch.exec_status, on_status, &h);
  const long total = (long)(seconds * 1000.0 / period_ms);
  const int64_t period = (int64_t)(period_ms * 1e6);
  int64_t next = firas_wall_ns();
  long sent = 0;
  for (long k = 0; k < total; k++) {
    /* hear EXEC_STATUS until the next task is due (late by under 1 ms) */
    for (int64_t left; (left = next - firas_wall_ns()) > 0;)
      lcm_handle_timeout(lcm, left > 50000000 ? 50 : (int)(left / 1000000) + 1);
    next += period;
    t.task_id = FIRST_ID + k;
    t.instance_id = h.instance_id;
    const int len = firas_exec_task_t_encode(buf, 0, (int)sizeof buf, &t);
    if (len > 0 && lcm_publish(lcm, ch.exec_task, buf, len) == 0)
      sent++;
  }
  for (int i = 0; i < 4; i++) /* the last task's statuses */
    lcm_handle_timeout(lcm, 50);
  lcm_destroy(lcm);
  printf("%ld %lld %d %d\n", sent, (long long)h.started, NUM_OBJECTS, (int)t.num_psps);
  return sent == total ? FIRAS_OK : FIRAS_ERR_LCM;
}

firas_status_t bench_floor(const firas_proc_t *p, char **a, int n)
{
  const double seconds = n > 1 ? atof(a[1]) : 10.0;
  const double dt_ms = n > 2 ? atof(a[2]) : 1.0;
  if (!(seconds > 0) || !(dt_ms > 0)) {
    fprintf(stderr, "firas-bench: floor: S > 0 and DT_MS > 0 expected\n");
    return FIRAS_ERR_INVALID_ARG;
  }
  (void)firas_proc_realtime(p); /* refused: one warning line, measured anyway */
  const int64_t dt = (int64_t)(dt_ms * 1e6), ticks = (int64_t)(seconds * 1e3 / dt_ms);
  int64_t deadline = firas_wall_ns(), misses = 0, worst = 0;
  for (int64_t k = 0; k < ticks; k++) {
    deadline += dt;
    struct timespec ts = {(time_t)(deadline / 1000000000LL), (long)(deadline % 1000000000LL)};
    while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, NULL) != 0) {
    }
    const int64_t late = firas_wall_ns() - deadline;
    if (late > worst)
      worst = late;
    if (late > dt) { /* as the plant: a miss, re-anchored */
      misses++;
      deadline += late;
    }
  }
  printf("%lld %lld %.0f\n", (long long)misses, (long long)ticks, (double)worst * 1e-3);
  return FIRAS_OK;
}
