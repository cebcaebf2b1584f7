/*
 * Scenario sections that say how the run goes: "control" (gains, obstacle
 * and joint-limit potentials), "plan", "sim", "camera".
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

firas_status_t scn_parse_control(const ctx_t *c, const cJSON *root,
                                 firas_scenario_t *s, const pending_t *pend)
{
  static const char *const keys[] = {"kp", "xi1", "xi2", "stall_time",
                                     "potential", "eta", "influence", "eta_q",
                                     "rho_q", "approach_speed", NULL};
  static const char *const potentials[] = {"paper", "distance", NULL};
  static const char *const kp_what =
      "a number >= 0 or an array of 3 numbers, each >= 0 (N/m)";
  static const char *const needed = "(required when there are objects)";
  const double stall = DEFAULT_STALL_TIME_S, zero = 0.0, nan = NAN,
               approach = DEFAULT_APPROACH_SPEED;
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

static firas_status_t parse_op(const ctx_t *c, const cJSON *obj,
                               const char *path, firas_plan_op_t *op)
{
  static const char *const move_keys[] = {"op", "goal", "tolerance", "timeout",
                                          "rest_speed", NULL};
  static const char *const op_what = "\"move\"";
  const double rest = DEFAULT_REST_SPEED;
  const cJSON *it;
  char p[PATH_LEN];
  GOT_BUF;
  if (!cJSON_IsObject(obj))
    return scn_fail(c, path, "expected an object (an operation), got %s",
                    GOT(obj));
  TRY(scn_get_string(c, obj, path, "op", op_what, &it, p));
  if (strcmp(it->valuestring, "move") != 0)
    return scn_fail(c, p, "expected %s, got %s", op_what, GOT(it));
  op->op = FIRAS_OP_MOVE;
  TRY(scn_check_keys(c, obj, path, move_keys));
  TRY(scn_get_vector(c, obj, path, "goal", 3, ANY, op->goal));
  TRY(scn_get_number(c, obj, path, "tolerance", POSITIVE, NULL, NULL,
                     &op->tolerance));
  TRY(scn_get_number(c, obj, path, "timeout", POSITIVE, NULL, NULL,
                     &op->timeout_s));
  return scn_get_number(c, obj, path, "rest_speed", POSITIVE, NULL, &rest,
                        &op->rest_speed);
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
    TRY(parse_op(c, it.e, it.path, &s->plan[it.i]));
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
