/* A sender of EXEC_TASKs with 10 objects at a fixed period, to measure
 * that a task's set-up never delays a tick (issue 11): run it beside
 * `./firas run --realtime` on the same private bus and read the plant's
 * deadline misses (ARM_STATE.deadline_misses, printed by firas-summary).
 *
 * usage: exec_task_flood SCENARIO [PERIOD_MS [DURATION_S [PREFIX]]]
 * (defaults 100 ms, 10 s, no prefix). Each task is the scenario's first op
 * (goal, gains, tolerances) with the scenario's objects and PSPs, padded to
 * 10 objects by shapes whose f0 is costly (ellipsoids, superquadrics,
 * boxes, cylinders, cones) placed 3 m away, beyond every influence: the
 * motion is the plan's, the set-up costs what 10 objects cost. task_id
 * counts up from 1000000, so each one is new and wins over the strategic level's.
 * Exit 0 when every task was published. */
#define _POSIX_C_SOURCE 200809L
#include <lcm/lcm.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "firas/bus.h"
#include "firas/field.h"
#include "firas/scenario.h"
#include "firas/task.h"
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
  snprintf(o->name, sizeof o->name, "flood %d", i);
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

static long long now_ns(void)
{
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (long long)ts.tv_sec * 1000000000LL + ts.tv_nsec;
}

static void sleep_until(long long t)
{
  struct timespec ts = {(time_t)(t / 1000000000LL), (long)(t % 1000000000LL)};
  clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, NULL);
}

/* The task: the scenario's field padded to 10 objects, its first op. */
static int make_task(const firas_scenario_t *sc, firas_field_t *f,
                     firas_task_storage_t *storage, firas_exec_task_t *t)
{
  if (firas_field_from_scenario(sc, f) != FIRAS_OK)
    return -1;
  for (int i = f->num_objects; i < NUM_OBJECTS; i++)
    pad_object(i, &f->objects[i], sc);
  f->num_objects = NUM_OBJECTS;
  memset(t, 0, sizeof *t);
  if (firas_task_from_field(f, sc->num_joints, storage, t) != FIRAS_OK)
    return -1;
  memcpy(t->goal, sc->plan[0].goal, sizeof t->goal);
  memcpy(t->kp, sc->control.kp, sizeof t->kp);
  t->xi1 = sc->control.xi1;
  t->xi2 = sc->control.xi2;
  t->tolerance = sc->plan[0].tolerance;
  t->rest_speed = sc->plan[0].rest_speed;
  t->stall_time_s = sc->control.stall_time_s;
  return 0;
}

int main(int argc, char **argv)
{
  if (argc < 2 || argc > 5) {
    fprintf(stderr,
            "usage: exec_task_flood SCENARIO [PERIOD_MS [DURATION_S [PREFIX]]]\n");
    return 2;
  }
  const double period_ms = argc > 2 ? atof(argv[2]) : 100.0;
  const double duration_s = argc > 3 ? atof(argv[3]) : 10.0;
  const char *prefix = argc > 4 ? argv[4] : "";
  static firas_scenario_t sc;
  static firas_field_t f;
  static firas_task_storage_t storage;
  static unsigned char buf[1 << 20];
  char err[FIRAS_ERR_LEN];
  firas_channels_t ch;
  firas_exec_task_t t;
  if (!(period_ms > 0) || !(duration_s > 0) ||
      firas_scenario_load(argv[1], &sc, err, sizeof err) != FIRAS_OK ||
      sc.num_ops < 1 || make_task(&sc, &f, &storage, &t) != 0 ||
      firas_channels_make(&ch, prefix) != FIRAS_OK) {
    fprintf(stderr, "exec_task_flood: %s: cannot make the task\n", argv[1]);
    return 1;
  }
  lcm_t *lcm = lcm_create(NULL);
  if (!lcm)
    return 1;
  const long n = (long)(duration_s * 1000.0 / period_ms);
  const long long period = (long long)(period_ms * 1e6);
  long long next = now_ns();
  long sent = 0;
  for (long k = 0; k < n; k++) {
    sleep_until(next);
    next += period;
    t.task_id = FIRST_ID + k;
    t.instance_id = 0x5eed; /* one strategic instance */
    const int len = firas_exec_task_t_encode(buf, 0, (int)sizeof buf, &t);
    if (len > 0 && lcm_publish(lcm, ch.exec_task, buf, len) == 0)
      sent++;
  }
  lcm_destroy(lcm);
  fprintf(stderr, "exec_task_flood: %ld tasks of %d objects, %d PSPs, every %g ms\n",
          sent, NUM_OBJECTS, (int)t.num_psps, period_ms);
  return sent == n ? 0 : 1;
}
