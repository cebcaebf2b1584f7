#include "guard_samples.h"

#include <stdlib.h>
#include <string.h>

/* Counts: variant 0 none, 1 the bound, else random in 0..min(bound, 3)
 * (small messages, for the tests that try every byte). */
static int count(int variant, int bound)
{
  return variant == 0 ? 0 : variant == 1 ? bound : rand() % ((bound < 3 ? bound : 3) + 1);
}

static double dbl(void) { return (rand() - RAND_MAX / 2) / 1000.0; }

static void dbls(double *v, int n)
{
  for (int i = 0; i < n; i++)
    v[i] = dbl();
}

static firas_primitive_msg_t prims[FIRAS_MAX_OBJECTS][2][FIRAS_MAX_OBJECT_PRIMS];
static firas_object_msg_t objects[FIRAS_MAX_OBJECTS];
static firas_psp_t psps[FIRAS_MAX_PSPS];
static double joints[4][FIRAS_MAX_JOINTS];
static double rows[FIRAS_MAX_PATH][3], vias[FIRAS_MAX_VIA][3];
static double posture[FIRAS_MAX_VIA][FIRAS_MAX_JOINTS];
static double *row_p[FIRAS_MAX_PATH], *via_p[FIRAS_MAX_VIA], *posture_p[FIRAS_MAX_VIA];
static double tol[FIRAS_MAX_PATH], clearance[FIRAS_MAX_OBJECTS];
static int8_t has_posture[FIRAS_MAX_VIA];
static int8_t present[FIRAS_MAX_OBJECTS];
static double pose3[3][FIRAS_MAX_OBJECTS][3], quat[FIRAS_MAX_OBJECTS][4];
static double *pose3_p[3][FIRAS_MAX_OBJECTS], *quat_p[FIRAS_MAX_OBJECTS];
static int32_t ints[3][FIRAS_MSG_MAX_ATTEMPTS];
static firas_unlock_attempt_t attempts[FIRAS_MSG_MAX_ATTEMPTS];
static char text[3][600];

static void prim(firas_primitive_msg_t *p)
{
  p->type = (int8_t)(rand() % 6);
  dbls(p->xyz, 3), dbls(p->rpy, 3), dbls(p->size, 3), dbls(p->exponents, 3);
}

static int exec_task(int v, void *buf, int cap)
{
  firas_exec_task_t m = {.utime = rand(), .task_id = 1 + rand(), .potential = 1,
                         .num_objects = count(v, FIRAS_MAX_OBJECTS), .objects = objects,
                         .num_psps = count(v, FIRAS_MAX_PSPS), .psps = psps,
                         .num_joints = count(v, FIRAS_MAX_JOINTS), .rho_q = joints[0],
                         .attitude = 1, .posture_q = joints[1], .posture_kq = joints[2],
                         .object_ids = ints[1]};
  m.num_posture = v == 0 ? 0 : m.num_joints;
  dbls(m.goal, 3), dbls(m.kp, 3), dbls(m.tool_axis, 3), dbls(m.attitude_direction, 3);
  dbls(m.attitude_rpy, 3);
  m.xi1 = dbl(), m.xi2 = dbl(), m.tolerance = dbl(), m.rest_speed = dbl();
  m.stall_time_s = dbl(), m.approach_speed = dbl(), m.eta_q = dbl();
  m.attitude_gain = dbl(), m.attitude_damping = dbl();
  for (int i = 0; i < m.num_objects; i++) {
    firas_object_msg_t *o = &objects[i];
    o->num_primitives = count(v, FIRAS_MAX_OBJECT_PRIMS);
    o->num_voids = count(v, FIRAS_MAX_OBJECT_PRIMS);
    o->primitives = prims[i][0], o->voids = prims[i][1];
    for (int j = 0; j < FIRAS_MAX_OBJECT_PRIMS; j++)
      prim(&prims[i][0][j]), prim(&prims[i][1][j]);
    o->eta = dbl(), o->influence = dbl();
  }
  for (int k = 0; k < m.num_psps; k++) {
    psps[k].link = rand() % FIRAS_MAX_JOINTS;
    dbls(psps[k].point, 3);
    psps[k].radius = dbl();
  }
  for (int r = 0; r < 3; r++)
    dbls(joints[r], FIRAS_MAX_JOINTS);
  for (int i = 0; i < FIRAS_MAX_OBJECTS; i++)
    ints[1][i] = rand() % FIRAS_MAX_OBJECTS - 1;
  m.instance_id = rand() + 1, m.run_id = rand() + 1;
  m.answers_tick = rand() - 1;
  return firas_exec_task_t_encoded_size(&m) > cap ? -1 : firas_exec_task_t_encode(buf, 0, cap, &m);
}

static int exec_status(int v, void *buf, int cap)
{
  firas_exec_status_t m = {.utime = rand(), .tick = rand(), .task_id = rand(), .state = 2,
                           .num_objects = count(v, FIRAS_MAX_OBJECTS),
                           .clearance = clearance, .closest_psp = ints[0]};
  dbls(m.tool, 3), dbls(m.goal, 3), dbls(clearance, FIRAS_MAX_OBJECTS);
  m.distance = dbl(), m.speed = dbl(), m.min_limit_margin = dbl();
  m.world_version = rand(), m.world_tick = rand();
  m.run_id = rand() + 1, m.instance_id = rand() + 1, m.task_holder_id = rand();
  m.foreign_messages = rand();
  m.sync = (int8_t)(rand() % 2), m.num_joints = count(v, FIRAS_MAX_JOINTS), m.q = joints[3];
  dbls(joints[3], FIRAS_MAX_JOINTS);
  return firas_exec_status_t_encoded_size(&m) > cap ? -1
                                                     : firas_exec_status_t_encode(buf, 0, cap, &m);
}

static int action(int v, void *buf, int cap)
{
  firas_action_t m = {.utime = rand(), .action_id = 1 + rand(), .op = 2,
                      .num_path = count(v, FIRAS_MAX_PATH), .path = row_p,
                      .path_tolerance = tol, .num_via = count(v, FIRAS_MAX_VIA),
                      .via = via_p, .via_has_posture = has_posture,
                      .num_joints = count(v, FIRAS_MAX_JOINTS), .via_posture = posture_p,
                      .unlock_attempts = rand() % 5};
  for (int i = 0; i < FIRAS_MAX_PATH; i++)
    row_p[i] = rows[i], dbls(rows[i], 3), tol[i] = dbl();
  for (int i = 0; i < FIRAS_MAX_VIA; i++) {
    via_p[i] = vias[i], posture_p[i] = posture[i], has_posture[i] = (int8_t)(i % 2);
    dbls(vias[i], 3), dbls(posture[i], FIRAS_MAX_JOINTS);
  }
  dbls(m.goal, 3), dbls(m.tool_axis, 3), dbls(m.direction, 3), dbls(m.attitude_rpy, 3);
  m.tolerance = dbl(), m.timeout_s = dbl(), m.posture_gain = dbl();
  m.instance_id = rand() + 1, m.run_id = rand() + 1;
  m.answers_tick = rand() - 1;
  return firas_action_t_encoded_size(&m) > cap ? -1 : firas_action_t_encode(buf, 0, cap, &m);
}

static int action_status(int v, void *buf, int cap)
{
  int nd = count(v, 500);
  memset(text[0], 'd', (size_t)nd);
  text[0][nd] = '\0';
  firas_action_status_t m = {.utime = rand(), .tick = rand(), .action_id = rand(),
                             .state = 4, .reason = 3, .detail = text[0],
                             .num_active = count(v, FIRAS_MAX_OBJECTS), .active = ints[0],
                             .num_attempts = count(v, FIRAS_MSG_MAX_ATTEMPTS),
                             .attempts = attempts, .num_joints = count(v, FIRAS_MAX_JOINTS),
                             .q = joints[0], .num_holding = count(v, FIRAS_MAX_OBJECTS),
                             .holding = ints[1]};
  for (int i = 0; i < FIRAS_MSG_MAX_ATTEMPTS; i++) {
    attempts[i] = (firas_unlock_attempt_t){.kind = 1, .task_id = i, .object = i % 7};
    dbls(attempts[i].kp, 3), dbls(attempts[i].point, 3);
    ints[0][i] = ints[1][i] = i;
  }
  dbls(m.tool, 3), dbls(m.target, 3), dbls(joints[0], FIRAS_MAX_JOINTS);
  m.run_id = rand() + 1, m.instance_id = rand() + 1, m.action_holder_id = rand();
  m.foreign_messages = rand();
  m.sync_tick = rand() - 1;
  return firas_action_status_t_encoded_size(&m) > cap
             ? -1
             : firas_action_status_t_encode(buf, 0, cap, &m);
}

static int scenario_msg(int v, void *buf, int cap)
{
  for (int i = 0; i < 3; i++) {
    int n = count(v, 500);
    memset(text[i], 'a' + i, (size_t)n);
    text[i][n] = '\0';
  }
  firas_scenario_msg_t m = {.utime = rand(), .name = text[0], .path = text[1],
                            .json = text[2]};
  return firas_scenario_msg_t_encoded_size(&m) > cap
             ? -1
             : firas_scenario_msg_t_encode(buf, 0, cap, &m);
}

static int scenario_request(int v, void *buf, int cap)
{
  int n = count(v, 60);
  memset(text[0], 'r', (size_t)n);
  text[0][n] = '\0';
  firas_scenario_request_t m = {.utime = rand(), .requester = text[0]};
  return firas_scenario_request_t_encoded_size(&m) > cap
             ? -1
             : firas_scenario_request_t_encode(buf, 0, cap, &m);
}

static int arm_state(int v, void *buf, int cap)
{
  firas_arm_state_t m = {.utime = rand(), .tick = rand(),
                         .num_joints = count(v, FIRAS_MAX_JOINTS), .q = joints[0],
                         .qd = joints[1], .tau = joints[2], .num_contacts = 1,
                         .run_id = rand() + 1, .holder_id = rand(),
                         .foreign_commands = rand()};
  m.min_distance = dbl();
  return firas_arm_state_t_encoded_size(&m) > cap ? -1
                                                   : firas_arm_state_t_encode(buf, 0, cap, &m);
}

static int arm_command(int v, void *buf, int cap)
{
  firas_arm_command_t m = {.utime = rand(), .tick = rand(),
                           .num_joints = count(v, FIRAS_MAX_JOINTS), .tau = joints[3],
                           .task_id = rand(), .run_id = rand() + 1,
                           .instance_id = rand() + 1};
  dbls(joints[3], FIRAS_MAX_JOINTS);
  return firas_arm_command_t_encoded_size(&m) > cap
             ? -1
             : firas_arm_command_t_encode(buf, 0, cap, &m);
}

/* OBJECTS' and WORLD's per-object poses, n objects. */
static void poses(int n)
{
  for (int i = 0; i < FIRAS_MAX_OBJECTS; i++) {
    present[i] = (int8_t)(rand() % 2);
    quat_p[i] = quat[i], dbls(quat[i], 4);
    for (int k = 0; k < 3; k++)
      pose3_p[k][i] = pose3[k][i], dbls(pose3[k][i], 3);
  }
  (void)n;
}

static int objects_msg(int v, void *buf, int cap)
{
  firas_objects_t m = {.utime = rand(), .tick = rand(),
                       .num_objects = count(v, FIRAS_MAX_OBJECTS), .present = present,
                       .displacement = pose3_p[0], .quaternion = quat_p,
                       .velocity = pose3_p[1], .angular_velocity = pose3_p[2]};
  poses(m.num_objects);
  return firas_objects_t_encoded_size(&m) > cap ? -1 : firas_objects_t_encode(buf, 0, cap, &m);
}

static int world(int v, void *buf, int cap)
{
  firas_world_t m = {.utime = rand(), .tick = rand(), .version = 1 + rand(),
                     .num_objects = count(v, FIRAS_MAX_OBJECTS), .present = present,
                     .displacement = pose3_p[0], .quaternion = quat_p,
                     .velocity = pose3_p[1], .angular_velocity = pose3_p[2]};
  poses(m.num_objects);
  return firas_world_t_encoded_size(&m) > cap ? -1 : firas_world_t_encode(buf, 0, cap, &m);
}

static int8_t states[FIRAS_MAX_PLAN], reasons[FIRAS_MAX_PLAN];
static int64_t longs[2][FIRAS_MAX_PLAN];

static int mission_status(int v, void *buf, int cap)
{
  int nd = count(v, 500);
  memset(text[1], 'm', (size_t)nd);
  text[1][nd] = '\0';
  firas_mission_status_t m = {.utime = rand(), .sequence = rand(), .outcome = 1,
                              .policy = 3, .current_op = rand() % 4, .action_id = rand(),
                              .replans = rand() % 3, .failed_op = -1, .detail = text[1],
                              .num_ops = count(v, FIRAS_MAX_PLAN), .op_state = states,
                              .op_reason = reasons, .op_attempts = ints[0],
                              .op_replans = ints[1], .op_start_utime = longs[0],
                              .op_end_utime = longs[1]};
  for (int i = 0; i < FIRAS_MAX_PLAN; i++) {
    states[i] = (int8_t)(i % 4), reasons[i] = (int8_t)(i % 17);
    longs[0][i] = rand(), longs[1][i] = -1;
  }
  m.run_id = rand() + 1, m.instance_id = rand() + 1, m.foreign_messages = rand();
  return firas_mission_status_t_encoded_size(&m) > cap
             ? -1
             : firas_mission_status_t_encode(buf, 0, cap, &m);
}

/* The per-type glue: guarded decode + re-encode, lcm-gen decode. */
#define GLUE(T)                                                                      \
  static int T##_round_trip(const void *buf, int len, void *out, int cap, char *why,  \
                            size_t whylen)                                            \
  {                                                                                   \
    firas_##T##_t m;                                                                  \
    if (firas_##T##_decode_guarded(buf, len, &m, why, whylen) != FIRAS_OK)            \
      return -1;                                                                      \
    int n = firas_##T##_t_encoded_size(&m) > cap ? -2                                 \
                                                 : firas_##T##_t_encode(out, 0, cap, &m); \
    firas_##T##_t_decode_cleanup(&m);                                                 \
    return n;                                                                         \
  }                                                                                   \
  static int T##_lcmgen(const void *buf, int len)                                     \
  {                                                                                   \
    firas_##T##_t m;                                                                  \
    memset(&m, 0, sizeof m);                                                          \
    int n = firas_##T##_t_decode(buf, 0, len, &m);                                    \
    if (n >= 0)                                                                       \
      firas_##T##_t_decode_cleanup(&m);                                               \
    return n;                                                                         \
  }

GLUE(exec_task)
GLUE(exec_status)
GLUE(action)
GLUE(action_status)
GLUE(scenario_msg)
GLUE(arm_state)
GLUE(arm_command)
GLUE(objects)
GLUE(world)
GLUE(mission_status)
GLUE(scenario_request)

#define TYPE(T) {#T, firas_##T##_guard, T##_round_trip, T##_lcmgen}
const sample_type_t sample_types[SAMPLE_TYPES] = {
    TYPE(exec_task),     TYPE(exec_status),  TYPE(action),     TYPE(action_status),
    TYPE(scenario_msg), TYPE(arm_state),    TYPE(arm_command), TYPE(objects),
    TYPE(world), TYPE(mission_status), TYPE(scenario_request)};

const sample_type_t *sample_type(const char *name)
{
  for (int i = 0; i < SAMPLE_TYPES; i++)
    if (!strcmp(sample_types[i].name, name))
      return &sample_types[i];
  return NULL;
}

int sample_encode(const sample_type_t *t, int variant, unsigned seed, void *buf, int cap)
{
  srand(seed);
  static int (*const enc[SAMPLE_TYPES])(int, void *, int) = {
      exec_task, exec_status, action, action_status, scenario_msg, arm_state, arm_command,
      objects_msg, world, mission_status, scenario_request};
  return enc[t - sample_types](variant, buf, cap);
}
