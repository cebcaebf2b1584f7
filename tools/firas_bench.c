/* firas-bench: the measuring parts of the benchmark (tools/bench.sh runs
 * them and prints the table).
 *   firas-bench control SCENARIO [TICKS]   execution tick compute time
 *   firas-bench field SCENARIO [TICKS]     the same among 10 primitives, 30 PSPs
 *   firas-bench pong                       answers every PING with a PONG
 *   firas-bench ping [SECONDS]             round trips per second to pong
 *   firas-bench watch [SECONDS] [PREFIX]   ARM_STATE rate and the plant's
 *                                          deadline misses over a window
 * LCM URL from --lcm-url or LCM_DEFAULT_URL: run inside tools/netns.sh.
 * Exit: 0 measured, 2 bad arguments or scenario, 1 the bus failed. */
#include <lcm/lcm.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "firas/bus.h"
#include "firas/control.h"
#include "firas/proc.h"
#include "firas_arm_state_t.h"

static int cmp_i64(const void *a, const void *b)
{
  int64_t x = *(const int64_t *)a, y = *(const int64_t *)b;
  return (x > y) - (x < y);
}

/* The field of the "field" benchmark: ten primitives of every kind around
 * the arm's start, beyond its reach of the start pose, and the scenario's
 * automatic PSPs (or its first 30). */
static void bench_field(const firas_scenario_t *sc, firas_field_t *f)
{
  static const firas_prim_type_t types[] = {FIRAS_PRIM_BOX, FIRAS_PRIM_CYLINDER,
                                            FIRAS_PRIM_CONE, FIRAS_PRIM_SPHERE,
                                            FIRAS_PRIM_BOX};
  firas_field_from_scenario(sc, f);
  f->num_objects = 10;
  for (int i = 0; i < 10; i++) {
    firas_object_spec_t *o = &f->objects[i];
    memset(o, 0, sizeof *o);
    snprintf(o->name, sizeof o->name, "o%d", i);
    o->num_primitives = 1;
    firas_prim_spec_t *p = &o->primitives[0];
    p->type = types[i % 5];
    const double a = 2 * 3.14159265358979 * i / 10;
    p->pose.xyz[0] = 0.9 * cos(a);
    p->pose.xyz[1] = 0.9 * sin(a);
    p->pose.xyz[2] = 0.3 + 0.05 * i;
    p->size[0] = p->size[1] = p->size[2] = 0.06;
    o->eta = 0.002;
    o->influence = 0.6; /* wide: every PSP feels most objects */
  }
  if (f->num_psps > 30)
    f->num_psps = 30;
}

static firas_status_t bench_control(const char *path, int ticks, int with_field)
{
  static firas_scenario_t sc;
  char err[FIRAS_ERR_LEN];
  firas_status_t st = firas_scenario_load(path, &sc, err, sizeof err);
  if (st != FIRAS_OK) {
    fprintf(stderr, "%s\n", err);
    return st;
  }
  firas_model_t *model = NULL;
  firas_control_t *ctl = NULL;
  firas_control_options_t opt = firas_control_options_from_scenario(&sc);
  opt.log = NULL;
  if (firas_model_create(&sc, &model) != FIRAS_OK ||
      firas_control_create(model, &opt, &ctl) != FIRAS_OK) {
    fprintf(stderr, "firas-bench: cannot build the controller for %s\n", path);
    return FIRAS_ERR_INVALID_ARG;
  }
  static firas_field_t field;
  if (with_field) {
    bench_field(&sc, &field);
    if (firas_control_set_field(ctl, &field) != FIRAS_OK) {
      fprintf(stderr, "firas-bench: the benchmark field was refused\n");
      return FIRAS_ERR_INVALID_ARG;
    }
  }
  firas_control_task_t task = {.xi1 = sc.control.xi1, .xi2 = sc.control.xi2};
  memcpy(task.goal, sc.plan[0].goal, sizeof task.goal);
  memcpy(task.kp, sc.control.kp, sizeof task.kp);
  int64_t *ns = malloc((size_t)ticks * sizeof *ns);
  double q[FIRAS_MAX_JOINTS], qd[FIRAS_MAX_JOINTS], tau[FIRAS_MAX_JOINTS];
  srand48(7);
  for (int k = 0; k < ticks; k++) {
    /* A fresh state every tick, as a run has: no cache is warm for free. */
    for (int i = 0; i < sc.num_joints; i++) {
      const firas_joint_spec_t *j = &sc.joints[i];
      q[i] = j->lower + (j->upper - j->lower) * drand48();
      qd[i] = j->velocity * (drand48() - 0.5);
    }
    int64_t t0 = firas_wall_ns();
    firas_control_step(ctl, &task, q, qd, tau, NULL);
    ns[k] = firas_wall_ns() - t0;
  }
  qsort(ns, (size_t)ticks, sizeof *ns, cmp_i64);
  printf("%s %d %lld %lld", sc.name, sc.num_joints, (long long)ns[ticks / 2],
         (long long)ns[(int)(0.99 * ticks)]);
  if (with_field)
    printf(" %d %d", field.num_objects, field.num_psps);
  printf("\n");
  free(ns);
  firas_control_destroy(ctl);
  firas_model_destroy(model);
  return FIRAS_OK;
}

#include "firas/world.h"

/* Exact distance cost per call, cold (firas_primitive_distance) and warm
 * (firas_primitive_distance_warm, the hint of the previous call), for an
 * ellipsoid and a superquadric, on a point walking 1 mm per call outside
 * them (as a PSP moves between ticks). Prints per shape: name, median and
 * p99 ns cold, median and p99 ns warm, the share of calls warm started. */
static firas_status_t bench_distance(int calls)
{
  static const firas_prim_spec_t shapes[] = {
      {FIRAS_PRIM_ELLIPSOID, {{0.4, -0.2, 0.3}, {0.3, -0.5, 1.1}}, {0.3, 0.15, 0.1}, {0}},
      {FIRAS_PRIM_SUPERQUADRIC, {{0.4, -0.2, 0.3}, {0.3, -0.5, 1.1}}, {0.25, 0.2, 0.15},
       {2.5, 4, 8}}};
  int64_t *ns[2] = {malloc((size_t)calls * sizeof(int64_t)),
                    malloc((size_t)calls * sizeof(int64_t))};
  for (int s = 0; s < 2 && ns[0] && ns[1]; s++) {
    firas_primitive_t P;
    firas_primitive_init(&shapes[s], &P);
    firas_distance_hint_t h = {{0, 0, 0}, 0};
    double x[3] = {0.9, 0.3, 0.5}, g[3], sink = 0;
    int warm = 0;
    srand48(11);
    for (int k = 0; k < calls; k++) {
      for (int i = 0; i < 3; i++)
        x[i] += 1e-3 * (2 * drand48() - 1);
      int64_t t0 = firas_wall_ns();
      sink += firas_primitive_distance(&P, x, g);
      int64_t t1 = firas_wall_ns();
      sink -= firas_primitive_distance_warm(&P, x, g, &h);
      ns[1][k] = firas_wall_ns() - t1;
      ns[0][k] = t1 - t0;
      warm += h.valid == 2;
    }
    for (int m = 0; m < 2; m++)
      qsort(ns[m], (size_t)calls, sizeof(int64_t), cmp_i64);
    printf("%s %lld %lld %lld %lld %.3f%s\n", s ? "superquadric" : "ellipsoid",
           (long long)ns[0][calls / 2], (long long)ns[0][(int)(0.99 * calls)],
           (long long)ns[1][calls / 2], (long long)ns[1][(int)(0.99 * calls)],
           (double)warm / calls, fabs(sink) < 1e-6 * calls ? "" : " MISMATCH");
  }
  free(ns[0]);
  free(ns[1]);
  return FIRAS_OK;
}

/* Ping-pong carries an ARM_STATE-sized message (6 joints) each way. */
typedef struct {
  lcm_t *lcm;
  int64_t count;
  int64_t last_tick;
} pp_t;

static void on_ping(const lcm_recv_buf_t *rbuf, const char *ch,
                    const firas_arm_state_t *msg, void *user)
{
  (void)rbuf;
  (void)ch;
  pp_t *pp = user;
  firas_arm_state_t_publish(pp->lcm, "PONG", msg);
}

static void on_pong(const lcm_recv_buf_t *rbuf, const char *ch,
                    const firas_arm_state_t *msg, void *user)
{
  (void)rbuf;
  (void)ch;
  pp_t *pp = user;
  pp->last_tick = msg->tick;
  pp->count++;
}

static firas_status_t bench_pingpong(const firas_proc_t *p, int ping,
                                     double seconds)
{
  pp_t pp = {0};
  if (firas_proc_lcm(p, &pp.lcm) != FIRAS_OK)
    return FIRAS_ERR_LCM;
  double v[6] = {0};
  firas_arm_state_t msg = {.num_joints = 6, .q = v, .qd = v, .tau = v};
  if (!ping) {
    firas_arm_state_t_subscribe(pp.lcm, "PING", on_ping, &pp);
    int64_t end = firas_wall_ns() + (int64_t)(seconds * 1e9);
    while (firas_wall_ns() < end)
      lcm_handle_timeout(pp.lcm, 100);
    lcm_destroy(pp.lcm);
    return FIRAS_OK;
  }
  firas_arm_state_t_subscribe(pp.lcm, "PONG", on_pong, &pp);
  /* Wait for the pong process to answer before timing. */
  int64_t give_up = firas_wall_ns() + 5000000000LL;
  while (pp.count == 0 && firas_wall_ns() < give_up) {
    firas_arm_state_t_publish(pp.lcm, "PING", &msg);
    lcm_handle_timeout(pp.lcm, 50);
  }
  if (pp.count == 0) {
    fprintf(stderr, "firas-bench: no pong\n");
    lcm_destroy(pp.lcm);
    return FIRAS_ERR_LCM;
  }
  pp.count = 0;
  int64_t t0 = firas_wall_ns(), end = t0 + (int64_t)(seconds * 1e9);
  while (firas_wall_ns() < end) {
    msg.tick++;
    firas_arm_state_t_publish(pp.lcm, "PING", &msg);
    while (pp.last_tick != msg.tick)
      if (lcm_handle_timeout(pp.lcm, 100) <= 0)
        break; /* a lost datagram: send the next one */
  }
  printf("%.0f\n", (double)pp.count / ((double)(firas_wall_ns() - t0) * 1e-9));
  lcm_destroy(pp.lcm);
  return FIRAS_OK;
}

typedef struct {
  int64_t first_tick, last_tick, first_ns, last_ns, misses0, misses;
  int seen;
} watch_t;

static void on_state(const lcm_recv_buf_t *rbuf, const char *ch,
                     const firas_arm_state_t *msg, void *user)
{
  (void)rbuf;
  (void)ch;
  watch_t *w = user;
  if (msg->faults & FIRAS_ARM_STATE_T_FAULT_WAITING)
    return; /* lockstep, not started yet */
  if (!w->seen++) {
    w->first_tick = msg->tick;
    w->first_ns = firas_wall_ns();
    w->misses0 = msg->deadline_misses;
  }
  w->last_tick = msg->tick;
  w->last_ns = firas_wall_ns();
  w->misses = msg->deadline_misses;
}

static firas_status_t bench_watch(const firas_proc_t *p, double seconds,
                                  const char *prefix)
{
  lcm_t *lcm = NULL;
  firas_channels_t chs;
  if (firas_channels_make(&chs, prefix) != FIRAS_OK) {
    fprintf(stderr, "firas-bench: PREFIX: too long\n");
    return FIRAS_ERR_INVALID_ARG;
  }
  if (firas_proc_lcm(p, &lcm) != FIRAS_OK)
    return FIRAS_ERR_LCM;
  const char *ch = chs.arm_state;
  watch_t w = {0};
  firas_arm_state_t_subscribe(lcm, ch, on_state, &w);
  int64_t give_up = firas_wall_ns() + 10000000000LL;
  while (w.seen < 2 && firas_wall_ns() < give_up)
    lcm_handle_timeout(lcm, 100);
  int64_t end = firas_wall_ns() + (int64_t)(seconds * 1e9);
  while (firas_wall_ns() < end)
    lcm_handle_timeout(lcm, 100);
  lcm_destroy(lcm);
  if (w.seen < 2 || w.last_ns == w.first_ns) {
    fprintf(stderr, "firas-bench: no ARM_STATE on %s\n", ch);
    return FIRAS_ERR_LCM;
  }
  printf("%.0f %lld %lld\n",
         (double)(w.last_tick - w.first_tick) / ((double)(w.last_ns - w.first_ns) * 1e-9),
         (long long)(w.misses - w.misses0), (long long)(w.last_tick - w.first_tick));
  return FIRAS_OK;
}

static const char usage[] =
    "usage: firas-bench [--lcm-url URL] control|field SCENARIO [TICKS] | pong [S] |\n"
    "                   ping [S] | watch [S] [PREFIX]\n"
    "  control SCENARIO [TICKS]  execution tick compute time (default 20000)\n"
    "  field SCENARIO [TICKS]    the same among 10 primitives, 30 PSPs (5000)\n"
    "  pong [S]                  answers every PING with a PONG for S s (30)\n"
    "  ping [S]                  round trips per second to pong over S s (3)\n"
    "  watch [S] [PREFIX]        ARM_STATE rate and deadline misses over S s (3)\n";

/* The measurement args names, with its arguments after it. */
static firas_status_t run(const firas_proc_t *p, char **a, int n)
{
  const char *cmd = a[0];
  if (n >= 2 && !strcmp(cmd, "control"))
    return bench_control(a[1], n > 2 ? atoi(a[2]) : 20000, 0);
  if (n >= 2 && !strcmp(cmd, "field"))
    return bench_control(a[1], n > 2 ? atoi(a[2]) : 5000, 1);
  if (!strcmp(cmd, "distance"))
    return bench_distance(n > 1 && atoi(a[1]) > 0 ? atoi(a[1]) : 20000);
  if (!strcmp(cmd, "pong"))
    return bench_pingpong(p, 0, n > 1 ? atof(a[1]) : 30);
  if (!strcmp(cmd, "ping"))
    return bench_pingpong(p, 1, n > 1 ? atof(a[1]) : 3);
  if (!strcmp(cmd, "watch"))
    return bench_watch(p, n > 1 ? atof(a[1]) : 3, n > 2 ? a[2] : "");
  fprintf(stderr, "firas-bench: unknown measurement '%s' (see --help)\n", cmd);
  return FIRAS_ERR_INVALID_ARG;
}

int main(int argc, char **argv)
{
  const firas_proc_spec_t spec = {
      .program = "firas-bench", .usage = usage, .common = FIRAS_PROC_LCM_URL,
      .min_args = 1, .max_args = 3, .args_name = "a measurement"};
  firas_proc_t p;
  firas_status_t st = firas_proc_parse(&spec, argc, argv, &p);
  if (st != FIRAS_OK || p.exit_now)
    return firas_proc_exit_code(st);
  return firas_proc_exit_code(run(&p, p.args, p.num_args));
}
