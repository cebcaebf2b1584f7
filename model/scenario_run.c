/*
 * Scenario sections that say how the run goes: "control" (gains, obstacle
 * and joint-limit potentials), "plan" (move / path / hold with their
 * attitude, via-points and unlocking budget), "sim", "camera".
 */
#include "scenario_internal.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

/* Defaults of the optional keys (docs/scenarios.md). */
#define DEFAULT_STALL_TIME_S 0.5
#define DEFAULT_REST_SPEED 0.002
#define DEFAULT_WATCHDOG_S 0.02
#define MAX_DT_S 0.01
#define DEFAULT_RHO_Q 0.2 /* rad or m, capped at a quarter of the range */
#define DEFAULT_APPROACH_SPEED 0.25 /* m/s */
#define DEFAULT_GOAL_RADIUS 0.1 /* m, docs/goal_near_objects.md */
#define DEFAULT_UNLOCK_ATTEMPTS 6
#define DEFAULT_UNLOCK_TIME_S 30.0 /* s of sim time, over all attempts */
#define MAX_UNLOCK_ATTEMPTS 1000
#define DEFAULT_RETRIES 2
#define MAX_RETRIES 100
#define DEFAULT_HOLD_S 2.0       /* s of sim time: the hold policy's HOLD */
#define DEFAULT_PLAN_TIME_S 2.0  /* s of wall time per replan */
#define DEFAULT_PLAN_MARGIN_M 0.05
#define DEFAULT_PLAN_POSTURE_GAIN 5.0 /* N.m/rad or N/m */

firas_status_t scn_parse_control(const ctx_t *c, const cJSON *root,
                                 firas_scenario_t *s, const pending_t *pend)
{
  static const char *const keys[] = {"kp", "xi1", "xi2", "stall_time",
                                     "potential", "eta", "influence", "eta_q",
                                     "rho_q", "approach_speed", "goal_radius", NULL};
  static const char *const potentials[] = {"paper", "distance", NULL};
  static const char *const kp_what =
      "a number >= 0 or an array of 3 numbers, each >= 0 (N/m)";
  static const char *const needed = "(required when there are objects)";
  const double stall = DEFAULT_STALL_TIME_S, zero = 0.0, nan = NAN,
               approach = DEFAULT_APPROACH_SPEED, goal_r = DEFAULT_GOAL_RADIUS;
  firas_control_spec_t *ctl = &s->control;
  const cJSON *o, *kp;
  char p[PATH_LEN], kpp[PATH_LEN];
  GOT_BUF;
  TRY(scn_get_object(c, root, "", "control", keys, &o, p));
  TRY(scn_member(c, o, p, "kp", kp_what, 1, &kp, kpp));
  if (cJSON_IsNumber(kp)) {
    TRY(scn_to_number(c, kp, kpp, NONNEGATIVE, NULL, &ctl->kp[0]));
    ctl->kp[1] = ctl->kp[2] = ctl->kp[0];
  } else if (cJSON_IsArray(kp)) {
    TRY(scn_to_vector(c, kp, kpp, 3, NONNEGATIVE, ctl->kp));
  } else {
    return scn_fail(c, kpp, "expected %s, got %s", kp_what, GOT(kp));
  }
  TRY(scn_get_number(c, o, p, "xi1", NONNEGATIVE, NULL, NULL, &ctl->xi1));
  TRY(scn_get_number(c, o, p, "xi2", NONNEGATIVE, NULL, NULL, &ctl->xi2));
  TRY(scn_get_number(c, o, p, "stall_time", POSITIVE, NULL, &stall,
                     &ctl->stall_time_s));

  int form;
  TRY(scn_get_choice(c, o, p, "potential", potentials, FIRAS_POTENTIAL_PAPER,
                     &form));
  ctl->potential = (firas_potential_form_t)form;
  /* 0 stands for "not given" when there is no object to use them on */
  int objects = s->num_objects > 0;
  static const char *const gains[] = {"eta", "influence"};
  double *gain_out[] = {&ctl->eta, &ctl->influence};
  for (int g = 0; g < 2; g++) {
    char gp[PATH_LEN];
    scn_path_key(gp, p, gains[g]);
    if (objects && cJSON_GetObjectItemCaseSensitive(o, gains[g]) == NULL)
      return scn_fail(c, gp, "expected a number > 0 %s, got %s", needed,
                      GOT(NULL));
    TRY(scn_get_number(c, o, p, gains[g], POSITIVE, objects ? needed : NULL,
                       &zero, gain_out[g]));
  }
  TRY(scn_get_number(c, o, p, "eta_q", NONNEGATIVE, NULL, &zero, &ctl->eta_q));
  TRY(scn_get_number(c, o, p, "approach_speed", POSITIVE, NULL, &approach,
                     &ctl->approach_speed));
  TRY(scn_get_number(c, o, p, "goal_radius", NONNEGATIVE, NULL, &goal_r,
                     &ctl->goal_radius));

  /* Joint-limit barrier reach: the joint's own limits.rho_q, else
   * control.rho_q, else min(DEFAULT_RHO_Q, range / 4). */
  double rho;
  char rp[PATH_LEN];
  TRY(scn_get_number(c, o, p, "rho_q", POSITIVE, NULL, &nan, &rho));
  scn_path_key(rp, p, "rho_q");
  for (int i = 0; i < s->num_joints; i++) {
    const firas_joint_spec_t *j = &s->joints[i];
    double range = j->upper - j->lower;
    if (!isnan(pend->rho_q[i])) {
      ctl->rho_q[i] = pend->rho_q[i];
    } else if (!isnan(rho)) {
      if (!(rho <= range / 2))
        return scn_fail(c, rp, "expected a number > 0 and at most half of "
                        "every joint's range (the two barriers of a joint must "
                        "not overlap), got %.10g, more than half the range "
                        "%.10g of joint \"%s\" (give that joint its own "
                        "limits.rho_q)", rho, range, j->name);
      ctl->rho_q[i] = rho;
    } else {
      ctl->rho_q[i] = fmin(DEFAULT_RHO_Q, range / 4);
    }
  }
  return FIRAS_OK;
}

/* ---- plan ---------------------------------------------------------------- */

/* An array of num_joints numbers, each strictly inside its joint's limits
 * (initial.q, a via's q). */
firas_status_t scn_to_q(const ctx_t *c, const cJSON *arr, const char *path,
                        const firas_scenario_t *s, double *q)
{
  char what[64];
  GOT_BUF;
  snprintf(what, sizeof what, "an array of %d number%s (one per joint)",
           s->num_joints, s->num_joints == 1 ? "" : "s");
  if (!cJSON_IsArray(arr) || cJSON_GetArraySize(arr) != s->num_joints)
    return scn_fail(c, path, "expected %s, got %s", what, GOT(arr));
  for (scn_elem_t it = SCN_ELEMS; scn_next(&it, arr, path);) {
    const firas_joint_spec_t *j = &s->joints[it.i];
    char note[128];
    snprintf(note, sizeof note, "(strictly inside the limits of joint \"%s\")",
             j->name);
    TRY(scn_to_number(c, it.e, it.path, (range_t){j->lower, j->upper, 1, 1},
                      note, &q[it.i]));
  }
  return FIRAS_OK;
}

/* obj[key] as a unit vector: a non-zero vec3, normalised. */
static firas_status_t get_direction(const ctx_t *c, const cJSON *obj,
                                    const char *path, const char *key,
                                    const char *frame, double v[3])
{
  TRY(scn_get_vector(c, obj, path, key, 3, ANY, v));
  double norm = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
  if (!(norm > 1e-9)) {
    char p[PATH_LEN];
    scn_path_key(p, path, key);
    return scn_fail(c, p, "expected a non-zero vector (%s), got [%g, %g, %g]",
                    frame, v[0], v[1], v[2]);
  }
  for (int k = 0; k < 3; k++) v[k] /= norm;
  return FIRAS_OK;
}

/* "attitude": {"axis", "direction", "angle", "gain"} or {"rpy", "angle",
 * "gain"}. */
static firas_status_t parse_attitude(const ctx_t *c, const cJSON *obj,
                                     const char *path,
                                     firas_attitude_spec_t *a)
{
  static const char *const keys[] = {"axis", "direction", "rpy", "angle",
                                     "gain", NULL};
  const cJSON *o;
  char p[PATH_LEN];
  if (!cJSON_GetObjectItemCaseSensitive(obj, "attitude"))
    return FIRAS_OK;
  TRY(scn_get_object(c, obj, path, "attitude", keys, &o, p));
  int axis = cJSON_GetObjectItemCaseSensitive(o, "axis") != NULL ||
             cJSON_GetObjectItemCaseSensitive(o, "direction") != NULL;
  int rpy = cJSON_GetObjectItemCaseSensitive(o, "rpy") != NULL;
  if (axis == rpy)
    return scn_fail(c, p, "expected either \"axis\" and \"direction\" (a tool "
                    "axis kept toward a world direction) or \"rpy\" (a tool "
                    "orientation), got %s", axis ? "both" : "neither");
  if (axis) {
    a->kind = FIRAS_ATTITUDE_AXIS;
    TRY(get_direction(c, o, p, "axis", "tool frame", a->tool_axis));
    TRY(get_direction(c, o, p, "direction", "world frame", a->direction));
  } else {
    a->kind = FIRAS_ATTITUDE_FRAME;
    TRY(scn_get_vector(c, o, p, "rpy", 3, ANY, a->rpy));
  }
  TRY(scn_get_number(c, o, p, "angle", (range_t){0, FIRAS_PI, 1, 0},
                     "(rad, the largest deviation allowed)", NULL, &a->angle));
  return scn_get_number(c, o, p, "gain", POSITIVE, "(N.m/rad)", NULL, &a->gain);
}

/* "via": [{"point", "q"}, ...] and "posture_gain" (> 0, only with a q). */
static firas_status_t parse_via(const ctx_t *c, const cJSON *obj,
                                const char *path, const firas_scenario_t *s,
                                firas_plan_op_t *op)
{
  static const char *const keys[] = {"point", "q", NULL};
  const cJSON *arr;
  char p[PATH_LEN], what[64], gp[PATH_LEN];
  int n, any_q = 0;
  snprintf(what, sizeof what, "an array of 0 to %d via-points", FIRAS_MAX_VIA);
  TRY(scn_get_array(c, obj, path, "via", what, 0, FIRAS_MAX_VIA, 0, &arr, p,
                    &n));
  op->num_via = n;
  for (scn_elem_t it = SCN_ELEMS; scn_next(&it, arr, p);) {
    firas_via_spec_t *v = &op->via[it.i];
    GOT_BUF;
    if (!cJSON_IsObject(it.e))
      return scn_fail(c, it.path, "expected an object (a via-point), got %s",
                      GOT(it.e));
    TRY(scn_check_keys(c, it.e, it.path, keys));
    TRY(scn_get_vector(c, it.e, it.path, "point", 3, ANY, v->point));
    const cJSON *q = cJSON_GetObjectItemCaseSensitive(it.e, "q");
    if (q != NULL) {
      char qp[PATH_LEN];
      scn_path_key(qp, it.path, "q");
      TRY(scn_to_q(c, q, qp, s, v->q));
      v->has_q = any_q = 1;
    }
  }
  scn_path_key(gp, path, "posture_gain");
  if (!any_q) {
    if (cJSON_GetObjectItemCaseSensitive(obj, "posture_gain"))
      return scn_fail(c, gp, "expected no posture_gain (it applies to a via's "
                      "q, and no via gives one), got one");
    return FIRAS_OK;
  }
  if (!cJSON_GetObjectItemCaseSensitive(obj, "posture_gain")) {
    GOT_BUF;
    return scn_fail(c, gp, "expected a number > 0 (N.m/rad or N/m; required "
                    "when a via gives q), got %s", GOT(NULL));
  }
  return scn_get_number(c, obj, path, "posture_gain", POSITIVE,
                        "(N.m/rad or N/m)", NULL, &op->posture_gain);
}

/* "unlock": {"attempts", "time"}, each optional. */
static firas_status_t parse_unlock(const ctx_t *c, const cJSON *obj,
                                   const char *path, firas_plan_op_t *op)
{
  static const char *const keys[] = {"attempts", "time", NULL};
  const double time = DEFAULT_UNLOCK_TIME_S;
  const cJSON *o, *it;
  char p[PATH_LEN], ap[PATH_LEN];
  GOT_BUF;
  op->unlock_attempts = DEFAULT_UNLOCK_ATTEMPTS;
  op->unlock_time_s = time;
  if (!cJSON_GetObjectItemCaseSensitive(obj, "unlock"))
    return FIRAS_OK;
  TRY(scn_get_object(c, obj, path, "unlock", keys, &o, p));
  TRY(scn_member(c, o, p, "attempts", "", 0, &it, ap));
  if (it != NULL) {
    double v = cJSON_IsNumber(it) ? it->valuedouble : -1;
    if (!(v >= 0 && v <= MAX_UNLOCK_ATTEMPTS && v == floor(v)))
      return scn_fail(c, ap, "expected an integer in [0, %d], got %s",
                      MAX_UNLOCK_ATTEMPTS, GOT(it));
    op->unlock_attempts = (int)v;
  }
  return scn_get_number(c, o, p, "time", NONNEGATIVE, "(s of sim time)", &time,
                        &op->unlock_time_s);
}

/* "retries": an integer in [0, MAX_RETRIES], optional. */
static firas_status_t parse_retries(const ctx_t *c, const cJSON *obj,
                                    const char *path, firas_plan_op_t *op)
{
  const cJSON *it;
  char p[PATH_LEN];
  GOT_BUF;
  op->retries = DEFAULT_RETRIES;
  TRY(scn_member(c, obj, path, "retries", "", 0, &it, p));
  if (it == NULL)
    return FIRAS_OK;
  double v = cJSON_IsNumber(it) ? it->valuedouble : -1;
  if (!(v >= 0 && v <= MAX_RETRIES && v == floor(v)))
    return scn_fail(c, p, "expected an integer in [0, %d] (ACTIONs decision may "
                    "send for this op after the first), got %s", MAX_RETRIES, GOT(it));
  op->retries = (int)v;
  return FIRAS_OK;
}

/* "points": [{"point", "tolerance"}, ...]: the path, goal its last point. */
static firas_status_t parse_points(const ctx_t *c, const cJSON *obj,
                                   const char *path, firas_plan_op_t *op)
{
  static const char *const keys[] = {"point", "tolerance", NULL};
  const cJSON *arr;
  char p[PATH_LEN], what[64];
  int n;
  snprintf(what, sizeof what, "an array of 1 to %d points", FIRAS_MAX_PATH);
  TRY(scn_get_array(c, obj, path, "points", what, 1, FIRAS_MAX_PATH, 1, &arr,
                    p, &n));
  op->num_path = n;
  for (scn_elem_t it = SCN_ELEMS; scn_next(&it, arr, p);) {
    GOT_BUF;
    if (!cJSON_IsObject(it.e))
      return scn_fail(c, it.path, "expected an object (a point of the path), "
                      "got %s", GOT(it.e));
    TRY(scn_check_keys(c, it.e, it.path, keys));
    TRY(scn_get_vector(c, it.e, it.path, "point", 3, ANY, op->path[it.i]));
    if (it.i == n - 1 && cJSON_GetObjectItemCaseSensitive(it.e, "tolerance")) {
      char tp[PATH_LEN];
      scn_path_key(tp, it.path, "tolerance");
      return scn_fail(c, tp, "expected no tolerance on the last point (the "
                      "op's tolerance applies there), got one");
    }
    TRY(scn_get_number(c, it.e, it.path, "tolerance", POSITIVE, "(m)",
                       &op->tolerance, &op->path_tolerance[it.i]));
  }
  memcpy(op->goal, op->path[n - 1], sizeof op->goal);
  return FIRAS_OK;
}

static firas_status_t parse_op(const ctx_t *c, const cJSON *obj,
                               const char *path, const firas_scenario_t *s,
                               firas_plan_op_t *op)
{
  static const char *const kinds[] = {"move", "path", "hold", NULL};
#define COMMON_KEYS "op", "tolerance", "timeout", "rest_speed", "attitude", \
                    "via", "posture_gain", "unlock", "retries"
  static const char *const keys[3][13] = {
      {COMMON_KEYS, "goal", NULL},
      {COMMON_KEYS, "points", NULL},
      {COMMON_KEYS, "goal", "duration", NULL}};
#undef COMMON_KEYS
  const double rest = DEFAULT_REST_SPEED;
  int kind;
  GOT_BUF;
  if (!cJSON_IsObject(obj))
    return scn_fail(c, path, "expected an object (an operation), got %s",
                    GOT(obj));
  TRY(scn_get_choice(c, obj, path, "op", kinds, -1, &kind));
  op->op = (firas_op_type_t)kind;
  TRY(scn_check_keys(c, obj, path, keys[kind]));
  TRY(scn_get_number(c, obj, path, "tolerance", POSITIVE, NULL, NULL,
                     &op->tolerance));
  if (op->op == FIRAS_OP_PATH)
    TRY(parse_points(c, obj, path, op));
  else
    TRY(scn_get_vector(c, obj, path, "goal", 3, ANY, op->goal));
  if (op->op == FIRAS_OP_HOLD)
    TRY(scn_get_number(c, obj, path, "duration", POSITIVE, "(s of sim time)",
                       NULL, &op->hold_s));
  TRY(scn_get_number(c, obj, path, "timeout", POSITIVE, NULL, NULL,
                     &op->timeout_s));
  if (op->op == FIRAS_OP_HOLD && !(op->timeout_s > op->hold_s)) {
    char tp[PATH_LEN];
    scn_path_key(tp, path, "timeout");
    return scn_fail(c, tp, "expected a number > duration (%.10g s), got %.10g",
                    op->hold_s, op->timeout_s);
  }
  TRY(scn_get_number(c, obj, path, "rest_speed", POSITIVE, NULL, &rest,
                     &op->rest_speed));
  TRY(parse_attitude(c, obj, path, &op->attitude));
  TRY(parse_via(c, obj, path, s, op));
  TRY(parse_retries(c, obj, path, op));
  return parse_unlock(c, obj, path, op);
}

firas_status_t scn_parse_plan(const ctx_t *c, const cJSON *root,
                              firas_scenario_t *s)
{
  const cJSON *plan;
  char p[PATH_LEN], what[64];
  int n;
  snprintf(what, sizeof what, "an array of 1 to %d operations", FIRAS_MAX_PLAN);
  TRY(scn_get_array(c, root, "", "plan", what, 1, FIRAS_MAX_PLAN, 1, &plan, p,
                    &n));
  s->num_ops = n;
  for (scn_elem_t it = SCN_ELEMS; scn_next(&it, plan, p);)
    TRY(parse_op(c, it.e, it.path, s, &s->plan[it.i]));
  return FIRAS_OK;
}

/* "mission": {"on_failure", "hold_time", "plan_time", "plan_margin",
 * "posture_gain", "plan_seed"},
 * optional, each key optional. */
firas_status_t scn_parse_mission(const ctx_t *c, const cJSON *root,
                                 firas_mission_spec_t *m)
{
  static const char *const keys[] = {"on_failure", "hold_time", "plan_time",
                                     "plan_margin", "posture_gain", "plan_seed", NULL};
  static const char *const policies[] = {"stop", "skip", "hold", NULL};
  const double hold = DEFAULT_HOLD_S, plan_time = DEFAULT_PLAN_TIME_S,
               margin = DEFAULT_PLAN_MARGIN_M, gain = DEFAULT_PLAN_POSTURE_GAIN;
  const cJSON *o;
  char p[PATH_LEN];
  m->on_failure = FIRAS_ON_FAILURE_STOP;
  m->hold_s = hold, m->plan_time_s = plan_time, m->plan_margin_m = margin;
  m->posture_gain = gain;
  m->plan_seed = 1;
  if (!cJSON_GetObjectItemCaseSensitive(root, "mission"))
    return FIRAS_OK;
  TRY(scn_get_object(c, root, "", "mission", keys, &o, p));
  int k;
  TRY(scn_get_choice(c, o, p, "on_failure", policies, 0, &k));
  m->on_failure = (firas_on_failure_t)k;
  TRY(scn_get_number(c, o, p, "hold_time", POSITIVE, "(s of sim time)", &hold,
                     &m->hold_s));
  TRY(scn_get_number(c, o, p, "plan_time", POSITIVE, "(s of wall time per replan)",
                     &plan_time, &m->plan_time_s));
  TRY(scn_get_number(c, o, p, "plan_margin", NONNEGATIVE, "(m)", &margin,
                     &m->plan_margin_m));
  TRY(scn_get_number(c, o, p, "posture_gain", POSITIVE, "(N.m/rad or N/m)",
                     &gain, &m->posture_gain));
  const cJSON *it;
  char sp[PATH_LEN];
  GOT_BUF;
  TRY(scn_member(c, o, p, "plan_seed", "", 0, &it, sp));
  if (it == NULL)
    return FIRAS_OK;
  double v = cJSON_IsNumber(it) ? it->valuedouble : -1;
  if (!(v >= 1 && v <= 2147483647.0 && v == floor(v)))
    return scn_fail(c, sp, "expected an integer in [1, 2147483647], got %s", GOT(it));
  m->plan_seed = (unsigned)v;
  return FIRAS_OK;
}

firas_status_t scn_parse_sim(const ctx_t *c, const cJSON *root,
                             firas_sim_spec_t *sim)
{
  static const char *const keys[] = {"dt", "watchdog", NULL};
  const double watchdog = DEFAULT_WATCHDOG_S;
  const cJSON *o;
  char p[PATH_LEN];
  TRY(scn_get_object(c, root, "", "sim", keys, &o, p));
  TRY(scn_get_number(c, o, p, "dt", (range_t){0, MAX_DT_S, 1, 0}, NULL, NULL,
                     &sim->dt_s));
  return scn_get_number(c, o, p, "watchdog", POSITIVE, NULL, &watchdog,
                        &sim->watchdog_s);
}

firas_status_t scn_parse_camera(const ctx_t *c, const cJSON *root,
                                firas_camera_spec_t *cam)
{
  static const char *const keys[] = {"eye", "target", "fov", NULL};
  const double fov = 40.0;
  const cJSON *o;
  char p[PATH_LEN];
  if (!cJSON_GetObjectItemCaseSensitive(root, "camera"))
    return FIRAS_OK;
  TRY(scn_get_object(c, root, "", "camera", keys, &o, p));
  TRY(scn_get_vector(c, o, p, "eye", 3, ANY, cam->eye));
  TRY(scn_get_vector(c, o, p, "target", 3, ANY, cam->target));
  TRY(scn_get_number(c, o, p, "fov", (range_t){1, 170, 1, 1}, "degrees", &fov,
                     &cam->fov_deg));
  double d2 = 0;
  for (int k = 0; k < 3; k++)
    d2 += (cam->target[k] - cam->eye[k]) * (cam->target[k] - cam->eye[k]);
  if (d2 < 1e-12) {
    char tp[PATH_LEN];
    scn_path_key(tp, p, "target");
    return scn_fail(c, tp, "expected a point other than camera.eye, got the "
                    "same point");
  }
  cam->given = 1;
  return FIRAS_OK;
}
