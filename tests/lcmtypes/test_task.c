/* The EXEC_TASK codec (lcmtypes/include/firas/task.h) and the field's one
 * check (model/include/firas/field.h): a field survives field -> message ->
 * LCM bytes -> message -> field bit for bit; every kind of bad message is
 * rejected with its reason; nothing allocates. Linked with --wrap=malloc/
 * calloc/realloc to count allocations. */
#include "check_main.h"
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "firas/field.h"
#include "firas/task.h"

extern long alloc_counter; /* tests/alloc_counter.c (linked with --wrap) */

#define N 4 /* joints of the test arm */

/* ---- random fields, in the canonical form a receiver produces */
static double uni(double lo, double hi) { return lo + (hi - lo) * (rand() / (double)RAND_MAX); }

static void random_prim(firas_prim_spec_t *p)
{
  p->type = (firas_prim_type_t)(rand() % 6);
  for (int i = 0; i < 3; i++) {
    p->pose.xyz[i] = uni(-2, 2);
    p->pose.rpy[i] = uni(-3.2, 3.2);
    p->size[i] = uni(0.01, 0.5);
    p->exponents[i] = p->type == FIRAS_PRIM_SUPERQUADRIC ? uni(2, 10) : 0;
  }
}

static void random_field(firas_field_t *f, int n)
{
  memset(f, 0, sizeof *f);
  f->potential = rand() % 2 ? FIRAS_POTENTIAL_DISTANCE : FIRAS_POTENTIAL_PAPER;
  f->num_objects = rand() % (FIRAS_MAX_OBJECTS + 1);
  for (int i = 0; i < f->num_objects; i++) {
    f->object_id[i] = rand() % (FIRAS_MAX_OBJECTS + 1) - 1;
    firas_object_spec_t *o = &f->objects[i];
    snprintf(o->name, sizeof o->name, "task object %d", i);
    o->num_primitives = 1 + rand() % FIRAS_MAX_OBJECT_PRIMS;
    o->num_voids = rand() % (FIRAS_MAX_OBJECT_PRIMS + 1);
    for (int j = 0; j < o->num_primitives; j++)
      random_prim(&o->primitives[j]);
    for (int j = 0; j < o->num_voids; j++)
      random_prim(&o->voids[j]);
    o->eta = uni(1e-4, 1);
    o->influence = uni(0.01, 0.5);
  }
  f->num_psps = rand() % (FIRAS_MAX_PSPS + 1);
  for (int k = 0; k < f->num_psps; k++) {
    f->psps[k].link = rand() % n;
    for (int i = 0; i < 3; i++)
      f->psps[k].point[i] = uni(-0.5, 0.5);
    f->psps[k].radius = rand() % 4 ? uni(0, 0.1) : 0.0;
  }
  f->approach_speed = uni(0.05, 2);
  f->eta_q = rand() % 2 ? uni(0, 1) : 0.0;
  for (int j = 0; j < n; j++)
    f->rho_q[j] = uni(0.01, 0.5);
}

/* msg -> LCM bytes -> msg -> field. */
static firas_status_t through_the_wire(const firas_exec_task_t *msg, int n,
                                       firas_field_t *out)
{
  static char buf[1 << 20];
  const int len = firas_exec_task_t_encoded_size(msg);
  ck_assert_int_le(len, (int)sizeof buf);
  ck_assert_int_eq(firas_exec_task_t_encode(buf, 0, len, msg), len);
  firas_exec_task_t back;
  ck_assert_int_eq(firas_exec_task_t_decode(buf, 0, len, &back), len);
  char why[200] = "";
  firas_status_t st = firas_task_to_field(&back, n, out, why, sizeof why);
  ck_assert_msg(st == FIRAS_OK, "rejected: %s", why);
  firas_exec_task_t_decode_cleanup(&back);
  return st;
}

static firas_field_t g_in, g_out;
static firas_task_storage_t g_store;

START_TEST(round_trip_is_identical)
{
  srand(7);
  for (int it = 0; it < 300; it++) {
    const int n = 1 + it % FIRAS_MAX_JOINTS;
    random_field(&g_in, n);
    char why[200] = "";
    ck_assert_msg(firas_field_check(&g_in, n, why, sizeof why) == FIRAS_OK, "%s", why);
    firas_exec_task_t msg;
    memset(&msg, 0, sizeof msg);
    ck_assert_int_eq(firas_task_from_field(&g_in, n, &g_store, &msg), FIRAS_OK);
    through_the_wire(&msg, n, &g_out);
    ck_assert_msg(memcmp(&g_in, &g_out, sizeof g_in) == 0, "iteration %d differs", it);
  }
}
END_TEST

/* An attitude and a posture cross the wire unchanged and still pass. */
START_TEST(attitude_and_posture_round_trip)
{
  static char buf[1 << 16];
  random_field(&g_in, N);
  firas_exec_task_t msg;
  memset(&msg, 0, sizeof msg);
  ck_assert_int_eq(firas_task_from_field(&g_in, N, &g_store, &msg), FIRAS_OK);
  msg.task_id = 9, msg.tolerance = msg.rest_speed = msg.stall_time_s = 0.1;
  msg.attitude = FIRAS_EXEC_TASK_T_ATTITUDE_AXIS;
  msg.tool_axis[1] = 1;
  msg.attitude_direction[0] = sqrt(0.5), msg.attitude_direction[2] = -sqrt(0.5);
  msg.attitude_rpy[2] = 0.25;
  msg.attitude_gain = 4, msg.attitude_damping = 0.3;
  msg.goal_radius = 0.125;
  for (int j = 0; j < N; j++)
    g_store.posture_q[j] = 0.3 * j - 0.5, g_store.posture_kq[j] = 1 + j;
  msg.num_posture = N;
  msg.posture_q = g_store.posture_q;
  msg.posture_kq = g_store.posture_kq;
  const int len = firas_exec_task_t_encoded_size(&msg);
  ck_assert_int_eq(firas_exec_task_t_encode(buf, 0, len, &msg), len);
  firas_exec_task_t back;
  ck_assert_int_eq(firas_exec_task_t_decode(buf, 0, len, &back), len);
  char why[200] = "";
  ck_assert_msg(firas_task_check_header(&back, why, sizeof why) == FIRAS_OK, "%s", why);
  ck_assert_msg(firas_task_to_field(&back, N, &g_out, why, sizeof why) == FIRAS_OK, "%s", why);
  ck_assert_int_eq(back.attitude, msg.attitude);
  ck_assert(back.goal_radius == msg.goal_radius);
  ck_assert(memcmp(back.tool_axis, msg.tool_axis, sizeof msg.tool_axis) == 0);
  ck_assert(memcmp(back.attitude_direction, msg.attitude_direction,
                   sizeof msg.attitude_direction) == 0);
  ck_assert(memcmp(back.attitude_rpy, msg.attitude_rpy, sizeof msg.attitude_rpy) == 0);
  ck_assert(back.attitude_gain == 4 && back.attitude_damping == 0.3);
  ck_assert_int_eq(back.num_posture, N);
  ck_assert(memcmp(back.posture_q, g_store.posture_q, sizeof(double) * N) == 0);
  ck_assert(memcmp(back.posture_kq, g_store.posture_kq, sizeof(double) * N) == 0);
  firas_exec_task_t_decode_cleanup(&back);
}
END_TEST

/* The comparison above sees a one-ulp change anywhere: it can fail. */
START_TEST(round_trip_sees_one_ulp)
{
  srand(11);
  random_field(&g_in, N);
  g_in.num_psps = 2;
  g_in.psps[1].radius = 0.02;
  for (int which = 0; which < 3; which++) {
    firas_exec_task_t msg;
    memset(&msg, 0, sizeof msg);
    ck_assert_int_eq(firas_task_from_field(&g_in, N, &g_store, &msg), FIRAS_OK);
    if (which == 0)
      g_store.rho_q[N - 1] = nextafter(g_store.rho_q[N - 1], 1);
    else if (which == 1)
      g_store.psps[1].radius = nextafter(g_store.psps[1].radius, 1);
    else
      msg.approach_speed = nextafter(msg.approach_speed, 10);
    through_the_wire(&msg, N, &g_out);
    ck_assert_msg(memcmp(&g_in, &g_out, sizeof g_in) != 0, "change %d unseen", which);
  }
}
END_TEST

/* ---- bad messages: one fault each, its status and its reason */
static firas_object_msg_t m_objs[2];
static firas_primitive_msg_t m_prims[2], m_void;
static firas_psp_t m_psps[3];
static double m_rho[FIRAS_MAX_JOINTS];
static int32_t m_ids[2];

static firas_exec_task_t good_task(void)
{
  firas_exec_task_t t;
  memset(&t, 0, sizeof t);
  t.task_id = 3;
  t.goal[0] = 0.5, t.goal[2] = 0.6;
  t.kp[0] = t.kp[1] = t.kp[2] = 100;
  t.xi1 = 1, t.xi2 = 5;
  t.tolerance = 0.01, t.rest_speed = 0.02, t.stall_time_s = 1;
  memset(m_prims, 0, sizeof m_prims);
  memset(&m_void, 0, sizeof m_void);
  m_prims[0].type = FIRAS_PRIMITIVE_MSG_T_TYPE_BOX;
  m_prims[1].type = FIRAS_PRIMITIVE_MSG_T_TYPE_SPHERE;
  m_void.type = FIRAS_PRIMITIVE_MSG_T_TYPE_SPHERE;
  for (int i = 0; i < 3; i++) {
    m_prims[0].size[i] = 0.2;
    m_prims[1].size[i] = 0.1;
    m_void.size[i] = 0.05;
  }
  m_prims[1].xyz[0] = 1;
  memset(m_objs, 0, sizeof m_objs);
  for (int i = 0; i < 2; i++) {
    m_objs[i].num_primitives = 1;
    m_objs[i].primitives = &m_prims[i];
    m_objs[i].eta = 0.01;
    m_objs[i].influence = 0.1;
  }
  m_objs[0].num_voids = 1;
  m_objs[0].voids = &m_void;
  t.num_objects = 2;
  t.objects = m_objs;
  m_ids[0] = 4, m_ids[1] = -1;
  t.object_ids = m_ids;
  memset(m_psps, 0, sizeof m_psps);
  for (int k = 0; k < 3; k++) {
    m_psps[k].link = k;
    m_psps[k].point[2] = 0.1;
    m_psps[k].radius = 0.03;
  }
  t.num_psps = 3;
  t.psps = m_psps;
  t.approach_speed = 0.5;
  t.eta_q = 0.1;
  for (int j = 0; j < FIRAS_MAX_JOINTS; j++)
    m_rho[j] = 0.1;
  t.num_joints = N;
  t.rho_q = m_rho;
  return t;
}

/* A valid attitude (AXIS or FRAME) and posture on t. */
static double m_pq[FIRAS_MAX_JOINTS], m_pk[FIRAS_MAX_JOINTS];

static void with_axis(firas_exec_task_t *t)
{
  t->attitude = FIRAS_EXEC_TASK_T_ATTITUDE_AXIS;
  t->tool_axis[2] = 1;
  t->attitude_direction[0] = 0.6, t->attitude_direction[2] = -0.8;
  t->attitude_gain = 5, t->attitude_damping = 0.5;
}

static void with_frame(firas_exec_task_t *t)
{
  t->attitude = FIRAS_EXEC_TASK_T_ATTITUDE_FRAME;
  t->attitude_rpy[0] = 3.1, t->attitude_rpy[2] = -0.5;
  t->attitude_gain = 5;
}

static void with_posture(firas_exec_task_t *t)
{
  for (int j = 0; j < FIRAS_MAX_JOINTS; j++)
    m_pq[j] = 0.1 * j - 3, m_pk[j] = j % 2 ? 2.0 : 0.0;
  t->num_posture = N;
  t->posture_q = m_pq;
  t->posture_kq = m_pk;
}

static void expect_bad(const char *what, firas_exec_task_t t, firas_status_t code,
                       const char *reason)
{
  char why[200] = "";
  firas_status_t st = firas_task_check_header(&t, why, sizeof why);
  if (st == FIRAS_OK)
    st = firas_task_to_field(&t, N, &g_out, why, sizeof why);
  ck_assert_msg(st == code, "%s: status %d, expected %d (%s)", what, st, code, why);
  ck_assert_msg(strcmp(why, reason) == 0, "%s: reason \"%s\", expected \"%s\"", what,
                why, reason);
}

START_TEST(every_bad_message_rejected_with_its_reason)
{
  firas_exec_task_t t = good_task();
  char why[200] = "";
  ck_assert_int_eq(firas_task_check_header(&t, why, sizeof why), FIRAS_OK);
  ck_assert_msg(firas_task_to_field(&t, N, &g_out, why, sizeof why) == FIRAS_OK, "%s", why);
  const firas_status_t I = FIRAS_ERR_INVALID_ARG, F = FIRAS_ERR_NONFINITE;
#define BAD(mod, code, reason)                                                 \
  do {                                                                         \
    t = good_task();                                                           \
    mod;                                                                       \
    expect_bad(#mod, t, code, reason);                                         \
  } while (0)
  /* the header */
  BAD(t.task_id = 0, I, "task_id 0, expected > 0");
  BAD(t.goal[1] = NAN, F, "goal not finite");
  BAD(t.kp[2] = -1, I, "kp[2] = -1, expected finite >= 0");
  BAD(t.xi1 = NAN, F, "xi1 nan xi2 5, expected finite >= 0");
  BAD(t.xi2 = -1, I, "xi1 1 xi2 -1, expected finite >= 0");
  BAD(t.tolerance = 0, I,
      "tolerance 0 rest_speed 0.02 stall_time_s 1, expected finite > 0");
  BAD(t.stall_time_s = INFINITY, F,
      "tolerance 0.01 rest_speed 0.02 stall_time_s inf, expected finite > 0");
  BAD(t.goal_radius = -0.1, I, "goal_radius -0.1, expected finite >= 0 (m; 0: off)");
  BAD(t.goal_radius = NAN, F, "goal_radius nan, expected finite >= 0 (m; 0: off)");
  /* the objects' scenario indices */
  BAD(t.object_ids = NULL, I, "object_ids missing for 2 objects");
  BAD(m_ids[1] = -2, I, "object_id[1] -2, expected -1..31");
  BAD(m_ids[0] = FIRAS_MAX_OBJECTS, I, "object_id[0] 32, expected -1..31");
  /* the attitude */
  BAD(t.attitude = 3, I, "attitude 3, expected 0 (none), 1 (axis) or 2 (frame)");
  BAD(t.attitude = -1, I, "attitude -1, expected 0 (none), 1 (axis) or 2 (frame)");
  BAD(with_axis(&t); t.tool_axis[2] = 1.00001, I,
      "tool_axis [0 0 1.00001], expected a unit vector (length within 1e-06 of 1)");
  BAD(with_axis(&t); t.tool_axis[2] = 0, I,
      "tool_axis [0 0 0], expected a unit vector (length within 1e-06 of 1)");
  BAD(with_axis(&t); t.attitude_direction[1] = NAN, F,
      "attitude_direction [0.6 nan -0.8], expected a unit vector (length within 1e-06 of 1)");
  BAD(with_axis(&t); t.attitude_direction[0] = 0.5, I,
      "attitude_direction [0.5 0 -0.8], expected a unit vector (length within 1e-06 of 1)");
  BAD(with_frame(&t); t.attitude_rpy[1] = INFINITY, F,
      "attitude_rpy [3.1 inf -0.5], expected finite (rad)");
  BAD(with_axis(&t); t.attitude_gain = 0, I, "attitude_gain 0, expected finite > 0 (N.m/rad)");
  BAD(with_frame(&t); t.attitude_gain = NAN, F,
      "attitude_gain nan, expected finite > 0 (N.m/rad)");
  BAD(with_axis(&t); t.attitude_damping = -1, I,
      "attitude_damping -1, expected finite >= 0 (N.m.s/rad)");
  BAD(with_frame(&t); t.attitude_damping = INFINITY, F,
      "attitude_damping inf, expected finite >= 0 (N.m.s/rad)");
  /* the joint posture (needs the model's joints: firas_task_to_field) */
  BAD(with_posture(&t); t.num_posture = N - 1, I,
      "num_posture 3, expected 0 or 4 (the model's joints)");
  BAD(with_posture(&t); t.num_posture = -1, I,
      "num_posture -1, expected 0 or 4 (the model's joints)");
  BAD(with_posture(&t); t.posture_q = NULL, I, "num_posture 4 without its posture_q or posture_kq");
  BAD(with_posture(&t); t.posture_kq = NULL, I, "num_posture 4 without its posture_q or posture_kq");
  BAD(with_posture(&t); m_pq[2] = NAN, F, "posture_q[2] = nan, expected finite");
  BAD(with_posture(&t); m_pk[3] = -0.5, I, "posture_kq[3] = -0.5, expected finite >= 0");
  BAD(with_posture(&t); m_pk[0] = INFINITY, F, "posture_kq[0] = inf, expected finite >= 0");
  /* the message's structure and its own rules */
  BAD(t.objects = NULL, I, "num_objects 2, expected 0..32");
  BAD(t.psps = NULL, I, "num_psps 3, expected 0..256");
  BAD(t.approach_speed = INFINITY, I, "approach_speed inf, expected finite > 0 (m/s)");
  BAD(t.approach_speed = NAN, F, "approach_speed nan, expected finite > 0 (m/s)");
  BAD(t.approach_speed = 0, I, "approach_speed 0, expected finite > 0 (m/s)");
  BAD(t.num_joints = N - 1, I, "num_joints 3 (rho_q), the model has 4");
  BAD(t.rho_q = NULL, I, "num_joints 4 (rho_q), the model has 4");
  BAD(t.eta_q = 0; m_rho[1] = 0, I, "rho_q[1] = 0, expected finite > 0");
  BAD(m_rho[3] = NAN, F, "rho_q[3] = nan, expected finite > 0");
  BAD(m_objs[1].primitives = NULL, I, "objects[1].num_primitives 1, expected 1..8");
  BAD(m_objs[0].voids = NULL, I, "objects[0].num_voids 1, expected 0..8");
  /* the field (firas_field_check) */
  BAD(t.potential = 2, I, "potential 2, expected 0 (paper) or 1 (distance)");
  BAD(t.potential = -1, I, "potential -1, expected 0 (paper) or 1 (distance)");
  BAD(t.num_objects = FIRAS_MAX_OBJECTS + 1, I, "num_objects 33, expected 0..32");
  BAD(t.num_objects = -1, I, "num_objects -1, expected 0..32");
  BAD(t.num_psps = FIRAS_MAX_PSPS + 1, I, "num_psps 257, expected 0..256");
  BAD(t.num_psps = -1, I, "num_psps -1, expected 0..256");
  BAD(t.eta_q = -0.1, I, "eta_q -0.1, expected finite >= 0");
  BAD(t.eta_q = NAN, F, "eta_q nan, expected finite >= 0");
  BAD(m_psps[0].link = N, I, "psps[0].link 4, expected 0..3");
  BAD(m_psps[1].link = -1, I, "psps[1].link -1, expected 0..3");
  BAD(m_psps[2].radius = -0.01, I,
      "psps[2]: point [0 0 0.1] radius -0.01, expected finite, radius >= 0");
  BAD(m_psps[2].point[0] = NAN, F,
      "psps[2]: point [nan 0 0.1] radius 0.03, expected finite, radius >= 0");
  BAD(m_objs[0].num_primitives = 0, I, "objects[0].num_primitives 0, expected 1..8");
  BAD(m_objs[0].num_primitives = FIRAS_MAX_OBJECT_PRIMS + 1, I,
      "objects[0].num_primitives 9, expected 1..8");
  BAD(m_objs[1].num_voids = -1, I, "objects[1].num_voids -1, expected 0..8");
  BAD(m_objs[1].eta = 0, I, "objects[1]: eta 0 influence 0.1, expected finite > 0");
  BAD(m_objs[1].influence = -1, I,
      "objects[1]: eta 0.01 influence -1, expected finite > 0");
  BAD(m_objs[0].influence = INFINITY, I,
      "objects[0]: eta 0.01 influence inf, expected finite > 0");
  BAD(m_objs[0].eta = NAN, F, "objects[0]: eta nan influence 0.1, expected finite > 0");
  BAD(m_prims[1].type = 6, I, "objects[1].primitives[0].type 6, expected 0..5");
  BAD(m_prims[1].type = -1, I, "objects[1].primitives[0].type -1, expected 0..5");
  BAD(m_prims[0].size[2] = -1, I,
      "objects[0].primitives[0].size[2] = -1, expected finite > 0 (box)");
  BAD(m_prims[1].size[1] = 0, I,
      "objects[1].primitives[0].size[1] = 0, expected finite > 0 (sphere)");
  BAD(m_void.size[2] = NAN, I,
      "objects[0].voids[0].size[2] = nan, expected finite > 0 (sphere)");
  BAD(m_prims[0].xyz[0] = INFINITY, I, "objects[0].primitives[0]: xyz or rpy not finite");
  BAD(m_void.rpy[2] = NAN, I, "objects[0].voids[0]: xyz or rpy not finite");
  BAD(m_prims[1].exponents[0] = NAN, I,
      "objects[1].primitives[0].exponents[0] = nan, expected finite");
  BAD(m_prims[1].type = FIRAS_PRIMITIVE_MSG_T_TYPE_SUPERQUADRIC;
      m_prims[1].exponents[0] = m_prims[1].exponents[1] = m_prims[1].exponents[2] = 1.5,
      I, "objects[1].primitives[0].exponents[0] = 1.5, expected finite >= 2 (superquadric)");
#undef BAD
  /* good attitudes and postures pass, also beyond the joint limits; fields
   * without an attitude are not read */
  void (*const goods[])(firas_exec_task_t *) = {with_axis, with_frame, with_posture};
  for (int i = 0; i < 3; i++) {
    t = good_task();
    goods[i](&t);
    ck_assert_msg(firas_task_check_header(&t, why, sizeof why) == FIRAS_OK, "%d: %s", i, why);
    ck_assert_msg(firas_task_to_field(&t, N, &g_out, why, sizeof why) == FIRAS_OK, "%d: %s",
                  i, why);
  }
  t = good_task();
  t.tool_axis[0] = NAN, t.attitude_gain = -1, t.attitude_rpy[0] = INFINITY;
  t.posture_q = NULL, t.posture_kq = NULL;
  ck_assert_int_eq(firas_task_check_header(&t, NULL, 0), FIRAS_OK);
  ck_assert_int_eq(firas_task_check_posture(&t, N, NULL, 0), FIRAS_OK);
  ck_assert_int_eq(firas_task_check_posture(NULL, N, NULL, 0), I);
  /* no reason wanted: the same verdict */
  t = good_task();
  m_psps[0].link = N;
  ck_assert_int_eq(firas_task_to_field(&t, N, &g_out, NULL, 0), I);
  ck_assert_int_eq(firas_task_to_field(NULL, N, &g_out, NULL, 0), I);
  ck_assert_int_eq(firas_task_to_field(&t, 0, &g_out, NULL, 0), I);
}
END_TEST

/* The field's check alone: the codes firas_control_set_field returns. */
START_TEST(field_check_codes_and_reasons)
{
  firas_exec_task_t t = good_task();
  ck_assert_int_eq(firas_task_to_field(&t, N, &g_in, NULL, 0), FIRAS_OK);
  char why[200];
  ck_assert_int_eq(firas_field_check(&g_in, N, why, sizeof why), FIRAS_OK);
  g_in.approach_speed = INFINITY; /* a field may have no bound */
  ck_assert_int_eq(firas_field_check(&g_in, N, why, sizeof why), FIRAS_OK);
  g_in.eta_q = 0;
  g_in.rho_q[2] = 0; /* unused without barriers */
  ck_assert_int_eq(firas_field_check(&g_in, N, why, sizeof why), FIRAS_OK);
  g_in.eta_q = 0.1;
  ck_assert_int_eq(firas_field_check(&g_in, N, why, sizeof why), FIRAS_ERR_INVALID_ARG);
  ck_assert_str_eq(why, "rho_q[2] = 0, expected finite > 0");
  g_in.rho_q[2] = 0.1;
  g_in.objects[1].primitives[0].type = FIRAS_PRIM_BOX;
  g_in.objects[1].primitives[0].size[2] = -1;
  ck_assert_int_eq(firas_field_check(&g_in, N, why, sizeof why), FIRAS_ERR_INVALID_ARG);
  ck_assert_str_eq(why, "objects[1].primitives[0].size[2] = -1, expected finite > 0 (box)");
  g_in.objects[1].primitives[0].size[2] = 0.1;
  g_in.approach_speed = NAN;
  ck_assert_int_eq(firas_field_check(&g_in, N, why, sizeof why), FIRAS_ERR_NONFINITE);
  ck_assert_str_eq(why, "approach_speed nan, expected > 0 (m/s; inf: no bound)");
  g_in.approach_speed = 1;
  g_in.psps[0].radius = INFINITY;
  ck_assert_int_eq(firas_field_check(&g_in, N, NULL, 0), FIRAS_ERR_NONFINITE);
  g_in.psps[0].radius = 0;
  ck_assert_int_eq(firas_field_check(&g_in, N, NULL, 0), FIRAS_OK);
  ck_assert_int_eq(firas_field_check(&g_in, FIRAS_MAX_JOINTS + 1, NULL, 0),
                   FIRAS_ERR_INVALID_ARG);
  ck_assert_int_eq(firas_field_check(NULL, N, NULL, 0), FIRAS_ERR_INVALID_ARG);
}
END_TEST

/* The PSPs alone (what the renderer judges), links up to a given bound. */
START_TEST(psps_alone)
{
  static firas_psp_spec_t out[FIRAS_MAX_PSPS];
  firas_exec_task_t t = good_task();
  m_psps[2].link = FIRAS_MAX_JOINTS - 1;
  m_objs[0].eta = NAN; /* not the PSPs' business */
  ck_assert_int_eq(firas_task_psps_to_field(&t, FIRAS_MAX_JOINTS, out, NULL, 0), FIRAS_OK);
  ck_assert_int_eq(out[2].link, FIRAS_MAX_JOINTS - 1);
  ck_assert_double_eq(out[1].radius, 0.03);
  char why[200];
  ck_assert_int_eq(firas_task_psps_to_field(&t, N, out, why, sizeof why),
                   FIRAS_ERR_INVALID_ARG);
  ck_assert_str_eq(why, "psps[2].link 15, expected 0..3");
  t.num_psps = 0;
  t.psps = NULL;
  ck_assert_int_eq(firas_task_psps_to_field(&t, N, out, NULL, 0), FIRAS_OK);
}
END_TEST

START_TEST(from_field_rejects_what_does_not_fit)
{
  firas_exec_task_t msg;
  memset(&msg, 0, sizeof msg);
  random_field(&g_in, N);
  g_in.num_objects = 1;
  ck_assert_int_eq(firas_task_from_field(&g_in, 0, &g_store, &msg), FIRAS_ERR_INVALID_ARG);
  ck_assert_int_eq(firas_task_from_field(NULL, N, &g_store, &msg), FIRAS_ERR_INVALID_ARG);
  ck_assert_int_eq(firas_task_from_field(&g_in, N, NULL, &msg), FIRAS_ERR_INVALID_ARG);
  g_in.objects[0].num_voids = FIRAS_MAX_OBJECT_PRIMS + 1;
  ck_assert_int_eq(firas_task_from_field(&g_in, N, &g_store, &msg), FIRAS_ERR_INVALID_ARG);
  g_in.objects[0].num_voids = 0;
  g_in.num_psps = FIRAS_MAX_PSPS + 1;
  ck_assert_int_eq(firas_task_from_field(&g_in, N, &g_store, &msg), FIRAS_ERR_INVALID_ARG);
  ck_assert_ptr_null(msg.objects); /* unchanged */
}
END_TEST

START_TEST(codec_never_allocates)
{
  srand(3);
  random_field(&g_in, N);
  firas_exec_task_t msg;
  memset(&msg, 0, sizeof msg);
  msg.task_id = 1;
  const long a0 = alloc_counter;
  firas_status_t s1 = firas_task_from_field(&g_in, N, &g_store, &msg);
  firas_status_t s2 = firas_task_to_field(&msg, N, &g_out, NULL, 0);
  firas_status_t s3 = firas_field_check(&g_out, N, NULL, 0);
  const long allocs = alloc_counter - a0;
  ck_assert_int_eq(s1, FIRAS_OK);
  ck_assert_int_eq(s2, FIRAS_OK);
  ck_assert_int_eq(s3, FIRAS_OK);
  ck_assert_int_eq(allocs, 0);
}
END_TEST

const firas_tcase_t firas_tcases[] = {
    {"task", "codec", 0, NULL, NULL,
     {FIRAS_TEST(round_trip_is_identical), FIRAS_TEST(round_trip_sees_one_ulp), FIRAS_TEST(attitude_and_posture_round_trip), FIRAS_TEST(every_bad_message_rejected_with_its_reason), FIRAS_TEST(field_check_codes_and_reasons), FIRAS_TEST(psps_alone), FIRAS_TEST(from_field_rejects_what_does_not_fit), FIRAS_TEST(codec_never_allocates)}},
    {NULL}};
