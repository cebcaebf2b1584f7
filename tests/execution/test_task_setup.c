/* Task set-up off the tick (issue 11): the control law's
 * firas_control_prepare_field / firas_control_swap_field, the node's
 * exec_task_admit / prepare / collect and the worker thread
 * (execution/task_worker.h).
 *  - the swap is atomic: a tick running while another thread prepares
 *    field after field sees one whole field: every object of field s is a
 *    sphere placed by (s, i) and field s has its own number of objects, so
 *    a tick's num_objects and clearances match exactly one field's;
 *  - the task and its field start together (the command's task_id names
 *    the field the tick used);
 *  - in lockstep (task_worker_collect's wait) a task starts at the first
 *    state after it arrived, as with the set-up on the bus's thread;
 *  - nothing allocates on the tick path (swap, collect, step, on_state).
 * Linked with --wrap=malloc/calloc/realloc to count allocations. */
#include "check_main.h"
#include <math.h>
#include <pthread.h>
#include <sched.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "exec.h"
#include "firas/task.h"
#include "task_worker.h"

extern long alloc_counter; /* tests/alloc_counter.c (linked with --wrap) */

#define NFIELDS 4
#define NTICKS 3000

static firas_scenario_t sc;
static firas_model_t *model;
static firas_control_options_t copt;
static firas_field_t fields[NFIELDS];
/* what a tick at q0 reports with field s alone */
static firas_control_info_t expect[NFIELDS];
static double q0[FIRAS_MAX_JOINTS], qd0[FIRAS_MAX_JOINTS];

/* Field s: the scenario's PSPs and scalars, 10 - s spheres placed by
 * (s, i): no two fields share an object or a count. */
static void make_field(int s, firas_field_t *f)
{
  ck_assert_int_eq(firas_field_from_scenario(&sc, f), FIRAS_OK);
  f->num_objects = 10 - s;
  for (int i = 0; i < f->num_objects; i++) {
    firas_object_spec_t *o = &f->objects[i];
    memset(o, 0, sizeof *o);
    snprintf(o->name, sizeof o->name, "field %d object %d", s, i);
    o->num_primitives = 1;
    o->primitives[0].type = FIRAS_PRIM_SPHERE;
    o->primitives[0].pose.xyz[0] = 0.8 + 0.07 * i;
    o->primitives[0].pose.xyz[1] = -0.6 + 0.3 * s;
    o->primitives[0].pose.xyz[2] = 0.9 + 0.01 * i;
    o->primitives[0].size[0] = o->primitives[0].size[1] =
        o->primitives[0].size[2] = 0.05 + 0.01 * s;
    o->eta = 0.01;
    o->influence = 0.1;
  }
}

static firas_control_task_t ctask(void)
{
  firas_control_task_t t;
  memset(&t, 0, sizeof t);
  memcpy(t.goal, sc.plan[0].goal, sizeof t.goal);
  memcpy(t.kp, sc.control.kp, sizeof t.kp);
  t.xi1 = sc.control.xi1;
  t.xi2 = sc.control.xi2;
  return t;
}

static void setup(void)
{
  char path[512], err[FIRAS_ERR_LEN];
  snprintf(path, sizeof path, "%s/ram_obstacles.json", FIRAS_SCENARIO_DIR);
  ck_assert_int_eq(firas_scenario_load(path, &sc, err, sizeof err), FIRAS_OK);
  ck_assert_int_eq(firas_model_create(&sc, &model), FIRAS_OK);
  copt = firas_control_options_from_scenario(&sc);
  copt.log = NULL;
  for (int j = 0; j < sc.num_joints; j++) {
    q0[j] = sc.q0[j];
    qd0[j] = 0.0;
  }
  firas_control_t *ref;
  ck_assert_int_eq(firas_control_create(model, &copt, &ref), FIRAS_OK);
  const firas_control_task_t t = ctask();
  double tau[FIRAS_MAX_JOINTS];
  for (int s = 0; s < NFIELDS; s++) {
    make_field(s, &fields[s]);
    ck_assert_int_eq(firas_control_set_field(ref, &fields[s]), FIRAS_OK);
    ck_assert_int_eq(firas_control_step(ref, &t, q0, qd0, tau, &expect[s]),
                     FIRAS_OK);
    ck_assert_int_eq(expect[s].num_objects, 10 - s);
  }
  firas_control_destroy(ref);
}

static void teardown(void)
{
  firas_model_destroy(model);
  model = NULL;
}

/* The field s whose figures `in` carries whole, or -1 (a mix, or none). */
static int whole_field(const firas_control_info_t *in)
{
  const int s = 10 - in->num_objects;
  if (s < 0 || s >= NFIELDS)
    return -1;
  for (int i = 0; i < in->num_objects; i++)
    if (!(fabs(in->clearance[i] - expect[s].clearance[i]) <= 1e-9) ||
        in->closest_psp[i] != expect[s].closest_psp[i])
      return -1;
  return s;
}

/* ---- the control law: prepare on a thread, swap on the tick's */

typedef struct {
  firas_control_t *ctl;
  atomic_int stop;
  long prepared;
} preparer_t;

static void *prepare_loop(void *arg)
{
  preparer_t *p = arg;
  for (int s = 1; !atomic_load(&p->stop); s = (s + 1) % NFIELDS) {
    /* as exec.c does: the next set-up once the last one was taken (a
     * preparer replacing its own field at once would starve the swap) */
    while (firas_control_field_waiting(p->ctl) && !atomic_load(&p->stop))
      sched_yield();
    if (firas_control_prepare_field(p->ctl, &fields[s]) != FIRAS_OK)
      return (void *)1;
    p->prepared++;
  }
  return NULL;
}

START_TEST(swap_is_atomic_under_concurrent_preparation)
{
  setup();
  preparer_t p = {0};
  ck_assert_int_eq(firas_control_create(model, &copt, &p.ctl), FIRAS_OK);
  ck_assert_int_eq(firas_control_set_field(p.ctl, &fields[0]), FIRAS_OK);
  pthread_t th;
  ck_assert_int_eq(pthread_create(&th, NULL, prepare_loop, &p), 0);
  const firas_control_task_t t = ctask();
  double tau[FIRAS_MAX_JOINTS];
  firas_control_info_t in;
  int swaps = 0, seen[NFIELDS] = {0}, mixed = 0;
  for (int k = 0; k < NTICKS || swaps < 2 * NFIELDS; k++) {
    swaps += firas_control_swap_field(p.ctl);
    ck_assert_int_eq(firas_control_step(p.ctl, &t, q0, qd0, tau, &in), FIRAS_OK);
    const int s = whole_field(&in);
    if (s < 0)
      mixed++;
    else
      seen[s]++;
  }
  atomic_store(&p.stop, 1);
  void *rc;
  pthread_join(th, &rc);
  ck_assert_ptr_null(rc);
  ck_assert_msg(mixed == 0, "%d ticks saw a mix of fields", mixed);
  ck_assert_int_ge(swaps, 2 * NFIELDS);
  for (int s = 0; s < NFIELDS; s++)
    ck_assert_msg(seen[s] > 0, "field %d never current", s);
  firas_control_destroy(p.ctl);
  teardown();
}
END_TEST

START_TEST(prepared_field_waits_for_the_swap)
{
  setup();
  firas_control_t *ctl;
  ck_assert_int_eq(firas_control_create(model, &copt, &ctl), FIRAS_OK);
  ck_assert_int_eq(firas_control_set_field(ctl, &fields[0]), FIRAS_OK);
  ck_assert_int_eq(firas_control_field_waiting(ctl), 0);
  ck_assert_int_eq(firas_control_swap_field(ctl), 0); /* nothing prepared */
  const firas_control_task_t t = ctask();
  double tau[FIRAS_MAX_JOINTS];
  firas_control_info_t in;
  ck_assert_int_eq(firas_control_prepare_field(ctl, &fields[1]), FIRAS_OK);
  ck_assert_int_eq(firas_control_field_waiting(ctl), 1);
  ck_assert_int_eq(firas_control_step(ctl, &t, q0, qd0, tau, &in), FIRAS_OK);
  ck_assert_int_eq(whole_field(&in), 0); /* not before the swap */
  /* a newer preparation replaces the waiting one */
  ck_assert_int_eq(firas_control_prepare_field(ctl, &fields[2]), FIRAS_OK);
  ck_assert_int_eq(firas_control_swap_field(ctl), 1);
  ck_assert_int_eq(firas_control_swap_field(ctl), 0);
  ck_assert_int_eq(firas_control_step(ctl, &t, q0, qd0, tau, &in), FIRAS_OK);
  ck_assert_int_eq(whole_field(&in), 2);
  /* a bad field: nothing waits, the current one stays */
  firas_field_t *bad = malloc(sizeof *bad);
  *bad = fields[3];
  bad->objects[0].primitives[0].size[0] = -1;
  ck_assert_int_ne(firas_control_prepare_field(ctl, bad), FIRAS_OK);
  free(bad);
  ck_assert_int_eq(firas_control_field_waiting(ctl), 0);
  ck_assert_int_eq(firas_control_swap_field(ctl), 0);
  ck_assert_int_eq(firas_control_step(ctl, &t, q0, qd0, tau, &in), FIRAS_OK);
  ck_assert_int_eq(whole_field(&in), 2);
  /* NULL prepares "no field" */
  ck_assert_int_eq(firas_control_prepare_field(ctl, NULL), FIRAS_OK);
  ck_assert_int_eq(firas_control_swap_field(ctl), 1);
  ck_assert_int_eq(firas_control_step(ctl, &t, q0, qd0, tau, &in), FIRAS_OK);
  ck_assert_int_eq(in.num_objects, 0);
  ck_assert_int_eq(firas_control_prepare_field(NULL, &fields[0]),
                   FIRAS_ERR_INVALID_ARG);
  ck_assert_int_eq(firas_control_swap_field(NULL), 0);
  firas_control_destroy(ctl);
  teardown();
}
END_TEST

/* ---- the node: tasks carrying field s */

static firas_task_storage_t storage[NFIELDS];

/* Task `id` with field (id - 1) % NFIELDS; its arrays in storage[]. */
static firas_exec_task_t field_task(int64_t id)
{
  const int s = (int)((id - 1) % NFIELDS);
  firas_exec_task_t t;
  memset(&t, 0, sizeof t);
  ck_assert_int_eq(firas_task_from_field(&fields[s], sc.num_joints, &storage[s], &t),
                   FIRAS_OK);
  t.task_id = id;
  t.instance_id = 0x5eed; /* one strategic instance (exec_task_t.lcm) */
  memcpy(t.goal, sc.plan[0].goal, sizeof t.goal);
  memcpy(t.kp, sc.control.kp, sizeof t.kp);
  t.xi1 = sc.control.xi1;
  t.xi2 = sc.control.xi2;
  t.tolerance = 0.005;
  t.rest_speed = 0.01;
  t.stall_time_s = 0.5;
  return t;
}

/* The task as main.c hands it to the worker: decoded into the heap. */
static firas_exec_task_t *heap_task(int64_t id)
{
  firas_exec_task_t t = field_task(id);
  const int n = firas_exec_task_t_encoded_size(&t);
  void *buf = malloc((size_t)n);
  ck_assert_int_eq(firas_exec_task_t_encode(buf, 0, n, &t), n);
  firas_exec_task_t *h = calloc(1, sizeof *h);
  ck_assert_int_eq(firas_exec_task_t_decode(buf, 0, n, h), n);
  free(buf);
  return h;
}

static exec_arm_state_t state_at(int64_t tick)
{
  exec_arm_state_t s;
  memset(&s, 0, sizeof s);
  s.tick = tick;
  s.utime = tick * 1000;
  s.num_joints = sc.num_joints;
  s.min_distance = 1e9;
  s.closest_link = s.closest_object = -1;
  memcpy(s.q, q0, sizeof q0);
  return s;
}

static exec_node_t *make_node(void)
{
  exec_node_t *nd;
  ck_assert_int_eq(exec_node_create(model, &copt, 10, NULL, &nd), FIRAS_OK);
  return nd;
}

/* The state's command names the task whose field the tick used. */
static void assert_task_and_field_together(exec_node_t *nd, int64_t tick)
{
  const int64_t id = exec_node_command(nd)->task_id;
  const int s = whole_field(exec_node_info(nd));
  ck_assert_msg(s >= 0, "tick %lld: a mix of fields", (long long)tick);
  ck_assert_msg(s == (int)((id - 1) % NFIELDS),
                "tick %lld: task %lld with field %d", (long long)tick,
                (long long)id, s);
}

START_TEST(task_and_field_start_together_off_the_tick)
{
  setup();
  exec_node_t *nd = make_node();
  task_worker_t *w;
  ck_assert_int_eq(task_worker_start(nd, &w), FIRAS_OK);
  firas_exec_task_t t1 = field_task(1);
  ck_assert_int_eq(exec_on_task(nd, &t1), EXEC_TASK_ACCEPTED); /* no worker yet */
  int64_t next_id = 2, started = 1, last_id = 1;
  for (int64_t k = 0; k < NTICKS || started < 2 * NFIELDS; k++) {
    if (k % 3 == 0) { /* tasks faster than a set-up: some are superseded */
      firas_exec_task_t *h = heap_task(next_id);
      ck_assert_int_eq(exec_task_admit(nd, h), EXEC_TASK_PREPARE);
      ck_assert_int_eq(exec_task_admit(nd, h), EXEC_TASK_REPEAT); /* in flight */
      task_worker_submit(w, h);
      next_id++;
    }
    if (task_worker_collect(w, 0) == EXEC_TASK_ACCEPTED)
      started++;
    exec_arm_state_t s = state_at(k);
    ck_assert(exec_on_state(nd, 0, &s) & EXEC_SEND_COMMAND);
    assert_task_and_field_together(nd, k);
    const int64_t id = exec_node_command(nd)->task_id;
    ck_assert_int_ge(id, last_id); /* never an older task back */
    last_id = id;
  }
  /* lockstep: the task that arrived before this state starts at it */
  firas_exec_task_t *h = heap_task(next_id);
  ck_assert_int_eq(exec_task_admit(nd, h), EXEC_TASK_PREPARE);
  task_worker_submit(w, h);
  ck_assert_int_eq(task_worker_collect(w, 1), EXEC_TASK_ACCEPTED);
  ck_assert_int_eq(task_worker_in_flight(w), 0);
  exec_arm_state_t s = state_at(NTICKS + 1000000);
  ck_assert(exec_on_state(nd, 0, &s) & EXEC_SEND_COMMAND);
  ck_assert_int_eq(exec_node_command(nd)->task_id, next_id);
  assert_task_and_field_together(nd, s.tick);
  ck_assert_int_eq(exec_node_status(nd)->messages_dropped, 0);
  task_worker_stop(w);
  exec_node_destroy(nd);
  teardown();
}
END_TEST

/* The attitude and the posture ride the set-up off the tick: the worker
 * frees the decoded message after its preparation, the law still has
 * them (their energies and error at the first state, from q0). */
START_TEST(attitude_and_posture_off_the_tick)
{
  setup(); /* ram_obstacles: a spatial arm, which can hold an axis */
  exec_node_t *nd = make_node();
  task_worker_t *w;
  ck_assert_int_eq(task_worker_start(nd, &w), FIRAS_OK);
  exec_arm_state_t s = state_at(0);
  exec_on_state(nd, 0, &s); /* the q the attitude is judged at */
  firas_exec_task_t t = field_task(1);
  static double pq[FIRAS_MAX_JOINTS], pk[FIRAS_MAX_JOINTS];
  double Vq = 0;
  for (int j = 0; j < sc.num_joints; j++) {
    pq[j] = q0[j] + 0.1 * (j + 1), pk[j] = 2.0;
    Vq += 0.5 * pk[j] * (q0[j] - pq[j]) * (q0[j] - pq[j]);
  }
  t.num_posture = sc.num_joints, t.posture_q = pq, t.posture_kq = pk;
  t.attitude = FIRAS_EXEC_TASK_T_ATTITUDE_AXIS;
  t.tool_axis[2] = 1, t.attitude_direction[2] = -1;
  t.attitude_gain = 3, t.attitude_damping = 0.1;
  const int n = firas_exec_task_t_encoded_size(&t);
  void *buf = malloc((size_t)n);
  ck_assert_int_eq(firas_exec_task_t_encode(buf, 0, n, &t), n);
  firas_exec_task_t *h = calloc(1, sizeof *h);
  ck_assert_int_eq(firas_exec_task_t_decode(buf, 0, n, h), n);
  free(buf);
  ck_assert_int_eq(exec_task_admit(nd, h), EXEC_TASK_PREPARE);
  task_worker_submit(w, h); /* the worker frees h */
  ck_assert_int_eq(task_worker_collect(w, 1), EXEC_TASK_ACCEPTED);
  s = state_at(1);
  ck_assert(exec_on_state(nd, 0, &s) & EXEC_SEND_COMMAND);
  const firas_control_info_t *in = exec_node_info(nd);
  double R[9];
  firas_data_t *d;
  ck_assert_int_eq(firas_data_create(model, &d), FIRAS_OK);
  firas_fk(model, d, q0);
  firas_link_pose(model, d, sc.num_joints - 1, R, NULL);
  firas_data_destroy(d);
  const double c = -R[8]; /* a.d with a = R z, d = -z */
  ck_assert_double_eq_tol(in->attitude_energy, 3 * (1 - c), 1e-12);
  ck_assert_double_eq_tol(in->attitude_error, acos(c), 1e-7);
  ck_assert_double_eq_tol(in->posture_energy, Vq, 1e-12);
  ck_assert_double_eq_tol(exec_node_status(nd)->attitude_error, acos(c), 1e-7);
  task_worker_stop(w);
  exec_node_destroy(nd);
  teardown();
}
END_TEST

START_TEST(failed_set_up_dropped_at_collect)
{
  setup();
  exec_node_t *nd = make_node();
  firas_exec_task_t t = field_task(1);
  ck_assert_int_eq(exec_on_task(nd, &t), EXEC_TASK_ACCEPTED);
  firas_exec_task_t b = field_task(2);
  storage[1].primitives[0][0].size[0] = -1; /* field 1's first sphere */
  ck_assert_int_eq(exec_task_admit(nd, &b), EXEC_TASK_PREPARE);
  ck_assert_int_eq(exec_task_prepare(nd, &b), 1);
  ck_assert_int_eq(exec_task_prepare(nd, &b), 0); /* the result waits */
  ck_assert_int_eq(exec_node_status(nd)->messages_dropped, 0);
  ck_assert_int_eq(exec_task_collect(nd), EXEC_TASK_DROPPED);
  ck_assert_int_eq(exec_task_collect(nd), EXEC_TASK_NONE);
  ck_assert_int_eq(exec_node_status(nd)->messages_dropped, 1);
  /* judged again when sent again; task 1 and its field stay */
  ck_assert_int_eq(exec_task_admit(nd, &b), EXEC_TASK_PREPARE);
  exec_arm_state_t s = state_at(0);
  ck_assert(exec_on_state(nd, 0, &s) & EXEC_SEND_COMMAND);
  ck_assert_int_eq(exec_node_command(nd)->task_id, 1);
  assert_task_and_field_together(nd, 0);
  exec_node_destroy(nd);
  teardown();
}
END_TEST

START_TEST(no_allocation_on_the_tick_path)
{
  setup();
  firas_control_t *ctl;
  ck_assert_int_eq(firas_control_create(model, &copt, &ctl), FIRAS_OK);
  const firas_control_task_t t = ctask();
  double tau[FIRAS_MAX_JOINTS];
  firas_control_info_t in;
  exec_node_t *nd = make_node();
  for (int r = 0; r < 2 * NFIELDS; r++) {
    ck_assert_int_eq(firas_control_prepare_field(ctl, &fields[r % NFIELDS]),
                     FIRAS_OK);
    firas_exec_task_t task = field_task(r + 1);
    ck_assert_int_eq(exec_task_admit(nd, &task), EXEC_TASK_PREPARE);
    ck_assert_int_eq(exec_task_prepare(nd, &task), 1);
    exec_arm_state_t s[5];
    for (int k = 0; k < 5; k++)
      s[k] = state_at(10 * r + k);
    int out = EXEC_SEND_COMMAND;
    const long allocs0 = alloc_counter;
    const int swapped = firas_control_swap_field(ctl);
    const firas_status_t st = firas_control_step(ctl, &t, q0, qd0, tau, &in);
    const exec_task_result_t got = exec_task_collect(nd);
    for (int k = 0; k < 5; k++)
      out &= exec_on_state(nd, 0, &s[k]);
    const long allocs = alloc_counter - allocs0;
    ck_assert_int_eq(swapped, 1);
    ck_assert_int_eq(st, FIRAS_OK);
    ck_assert_int_eq(got, EXEC_TASK_ACCEPTED);
    ck_assert(out & EXEC_SEND_COMMAND);
    ck_assert_int_eq(allocs, 0);
    ck_assert_int_eq(whole_field(&in), r % NFIELDS);
    assert_task_and_field_together(nd, r);
  }
  exec_node_destroy(nd);
  firas_control_destroy(ctl);
  teardown();
}
END_TEST

const firas_tcase_t firas_tcases[] = {
    {"task_setup", "control", 60, NULL, NULL,
     {FIRAS_TEST(swap_is_atomic_under_concurrent_preparation),
      FIRAS_TEST(prepared_field_waits_for_the_swap)}},
    {"task_setup", "node", 60, NULL, NULL,
     {FIRAS_TEST(task_and_field_start_together_off_the_tick),
      FIRAS_TEST(failed_set_up_dropped_at_collect),
      FIRAS_TEST(attitude_and_posture_off_the_tick),
      FIRAS_TEST(no_allocation_on_the_tick_path)}},
    {NULL}};
