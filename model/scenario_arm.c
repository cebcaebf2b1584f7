/*
 * Scenario sections "arm" (base, joints with their limits and links, the
 * inertia physics of a link) and "initial".
 */
#include "scenario_internal.h"
#include "urdf_internal.h"

#include <math.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ---- inertia ------------------------------------------------------------- */

static void inertia_matrix(const double in[6], double I[3][3])
{
  I[0][0] = in[0]; I[1][1] = in[1]; I[2][2] = in[2];
  I[0][1] = I[1][0] = in[3];
  I[0][2] = I[2][0] = in[4];
  I[1][2] = I[2][1] = in[5];
}

static double det3(double A[3][3])
{
  return A[0][0] * (A[1][1] * A[2][2] - A[1][2] * A[2][1]) -
         A[0][1] * (A[1][0] * A[2][2] - A[1][2] * A[2][0]) +
         A[0][2] * (A[1][0] * A[2][1] - A[1][1] * A[2][0]);
}

/* Sylvester: a symmetric 3x3 is positive definite iff its leading minors
 * are. */
static bool positive_definite(double A[3][3])
{
  return A[0][0] > 0 && A[0][0] * A[1][1] - A[0][1] * A[1][0] > 0 &&
         det3(A) > 0;
}

/*
 * A real body's inertia I has S = tr(I)/2 * E - I = integral of r r' dm
 * positive semidefinite (the triangle inequality of the principal moments).
 * Checks every principal minor of S, with a tolerance for rounded input.
 */
static bool physically_valid(double I[3][3])
{
  double tr = I[0][0] + I[1][1] + I[2][2], S[3][3];
  const double eps = 1e-9;
  for (int a = 0; a < 3; a++)
    for (int b = 0; b < 3; b++) S[a][b] = (a == b ? tr / 2 : 0) - I[a][b];
  for (int a = 0; a < 3; a++) {
    if (S[a][a] < -eps * tr) return false;
    int b = (a + 1) % 3;
    if (S[a][a] * S[b][b] - S[a][b] * S[a][b] < -eps * tr * tr) return false;
  }
  return det3(S) >= -eps * tr * tr * tr;
}

/*
 * Solid capsule (cylinder of length L = |tip - start| plus two hemispheres,
 * radius r, uniform density, total mass m) from start to tip, about the
 * given com (parallel axes from the capsule's centre (start + tip)/2), link
 * axes.
 */
static void capsule_inertia(double m, double r, const double start[3],
                            const double tip[3], const double com[3],
                            double out[6])
{
  double e[3] = {tip[0] - start[0], tip[1] - start[1], tip[2] - start[2]};
  double L = sqrt(e[0] * e[0] + e[1] * e[1] + e[2] * e[2]);
  double v_cyl = FIRAS_PI * r * r * L, v_sph = 4.0 / 3.0 * FIRAS_PI * r * r * r;
  double m_cyl = m * v_cyl / (v_cyl + v_sph), m_sph = m - m_cyl;
  double axial = m_cyl * r * r / 2 + m_sph * 2 * r * r / 5;
  /* Each hemisphere: 2/5 m r^2 about its flat face, shifted to the centre
   * through its own com (3r/8 from the face, L/2 + 3r/8 from the centre). */
  double transverse = m_cyl * (L * L / 12 + r * r / 4) +
                      m_sph * (2 * r * r / 5 + L * L / 4 + 3 * L * r / 8);
  double u[3] = {0, 0, 1}, d[3], I[3][3];
  if (L > 0)
    for (int a = 0; a < 3; a++) u[a] = e[a] / L;
  for (int a = 0; a < 3; a++) d[a] = com[a] - (start[a] + tip[a]) / 2;
  double d2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
  for (int a = 0; a < 3; a++)
    for (int b = 0; b < 3; b++)
      I[a][b] = (a == b ? transverse + m * d2 : 0) +
                (axial - transverse) * u[a] * u[b] - m * d[a] * d[b];
  out[0] = I[0][0]; out[1] = I[1][1]; out[2] = I[2][2];
  out[3] = I[0][1]; out[4] = I[0][2]; out[5] = I[1][2];
}

firas_status_t scn_check_inertia(const ctx_t *c, const char *path,
                                 const char *what, const double v[6])
{
  double I[3][3];
  inertia_matrix(v, I);
  if (!positive_definite(I))
    return scn_fail(c, path, "%sexpected a positive-definite inertia [ixx, "
                    "iyy, izz, ixy, ixz, iyz] (leading minors > 0), got "
                    "[%.6g, %.6g, %.6g, %.6g, %.6g, %.6g]", what, v[0], v[1],
                    v[2], v[3], v[4], v[5]);
  if (!physically_valid(I))
    return scn_fail(c, path, "%sexpected a physically possible inertia (each "
                    "principal moment at most the sum of the other two), got "
                    "[%.6g, %.6g, %.6g, %.6g, %.6g, %.6g]", what, v[0], v[1],
                    v[2], v[3], v[4], v[5]);
  return FIRAS_OK;
}

/* ---- sections ------------------------------------------------------------ */

static firas_status_t parse_pose(const ctx_t *c, const cJSON *obj,
                                 const char *path, const char *key,
                                 firas_pose_t *pose)
{
  static const char *const keys[] = {"xyz", "rpy", NULL};
  const cJSON *o;
  char p[PATH_LEN];
  TRY(scn_get_object(c, obj, path, key, keys, &o, p));
  TRY(scn_get_vector(c, o, p, "xyz", 3, ANY, pose->xyz));
  return scn_get_vector(c, o, p, "rpy", 3, ANY, pose->rpy);
}

static firas_status_t parse_limits(const ctx_t *c, const cJSON *obj,
                                   const char *path, firas_joint_spec_t *j,
                                   double *rho_q)
{
  static const char *const keys[] = {"lower", "upper", "effort", "velocity",
                                     "rho_q", NULL};
  static const char *const pi_note =
      "(a revolute joint's limits must lie within [-pi, pi] for the plant's "
      "hinge stops)";
  const cJSON *o;
  char p[PATH_LEN];
  TRY(scn_get_object(c, obj, path, "limits", keys, &o, p));
  int revolute = j->type == FIRAS_JOINT_REVOLUTE;
  range_t lower = revolute ? (range_t){-FIRAS_PI, FIRAS_PI, 0, 0} : ANY;
  TRY(scn_get_number(c, o, p, "lower", lower, revolute ? pi_note : NULL, NULL,
                     &j->lower));
  range_t upper = {j->lower, revolute ? FIRAS_PI : INFINITY, 1, 0};
  TRY(scn_get_number(c, o, p, "upper", upper,
                     revolute ? "(above lower, and within [-pi, pi] for the "
                            "plant's hinge stops)"
                          : "(above lower)",
                 NULL, &j->upper));
  TRY(scn_get_number(c, o, p, "effort", POSITIVE, NULL, NULL, &j->effort));
  TRY(scn_get_number(c, o, p, "velocity", POSITIVE, NULL, NULL, &j->velocity));
  /* the two barriers of a joint must not overlap */
  const double nan = NAN;
  range_t reach = {0, (j->upper - j->lower) / 2, 1, 0};
  return scn_get_number(c, o, p, "rho_q", reach, "(the joint-limit barrier's "
                        "reach, at most half the range)", &nan, rho_q);
}

static firas_status_t parse_link(const ctx_t *c, const cJSON *obj,
                                 const char *path, firas_joint_spec_t *j)
{
  static const char *const keys[] = {"mass", "com", "inertia", "shape", NULL};
  static const char *const shape_keys[] = {"start", "tip", "radius", NULL};
  const cJSON *o, *shape, *inertia, *start;
  char p[PATH_LEN], sp[PATH_LEN], ip[PATH_LEN], stp[PATH_LEN];
  TRY(scn_get_object(c, obj, path, "link", keys, &o, p));
  TRY(scn_get_number(c, o, p, "mass", POSITIVE, NULL, NULL, &j->mass));
  TRY(scn_get_vector(c, o, p, "com", 3, ANY, j->com));
  TRY(scn_get_object(c, o, p, "shape", shape_keys, &shape, sp));
  TRY(scn_member(c, shape, sp, "start", "", 0, &start, stp));
  memset(j->start, 0, sizeof j->start); /* the link origin unless given */
  if (start != NULL) TRY(scn_to_vector(c, start, stp, 3, ANY, j->start));
  TRY(scn_get_vector(c, shape, sp, "tip", 3, ANY, j->tip));
  TRY(scn_get_number(c, shape, sp, "radius", POSITIVE, NULL, NULL, &j->radius));
  TRY(scn_member(c, o, p, "inertia", "", 0, &inertia, ip));
  if (inertia == NULL) {
    capsule_inertia(j->mass, j->radius, j->start, j->tip, j->com, j->inertia);
    j->inertia_given = 0;
    return FIRAS_OK;
  }
  TRY(scn_to_vector(c, inertia, ip, 6, ANY, j->inertia));
  j->inertia_given = 1;
  return scn_check_inertia(c, ip, "", j->inertia);
}

static firas_status_t parse_joint(const ctx_t *c, const cJSON *obj,
                                  const char *path, firas_joint_spec_t *j,
                                  double *rho_q)
{
  static const char *const keys[] = {"name", "type", "origin", "axis",
                                     "limits", "link", NULL};
  static const char *const type_what = "\"revolute\" or \"prismatic\"";
  GOT_BUF;
  if (!cJSON_IsObject(obj))
    return scn_fail(c, path, "expected an object (a joint), got %s", GOT(obj));
  TRY(scn_check_keys(c, obj, path, keys));
  TRY(scn_get_name(c, obj, path, "name", j->name));

  const cJSON *type;
  char p[PATH_LEN];
  TRY(scn_get_string(c, obj, path, "type", type_what, &type, p));
  if (strcmp(type->valuestring, "revolute") == 0)
    j->type = FIRAS_JOINT_REVOLUTE;
  else if (strcmp(type->valuestring, "prismatic") == 0)
    j->type = FIRAS_JOINT_PRISMATIC;
  else
    return scn_fail(c, p, "expected %s, got %s", type_what, GOT(type));

  TRY(parse_pose(c, obj, path, "origin", &j->origin));
  TRY(scn_get_vector(c, obj, path, "axis", 3, ANY, j->axis));
  double *a = j->axis, norm = sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
  if (!(norm > 1e-9)) {
    scn_path_key(p, path, "axis");
    return scn_fail(c, p, "expected a non-zero axis vector, got [%g, %g, %g]",
                    a[0], a[1], a[2]);
  }
  for (int k = 0; k < 3; k++) a[k] /= norm;
  TRY(parse_limits(c, obj, path, j, rho_q));
  return parse_link(c, obj, path, j);
}

/* ---- an arm from a URDF file (urdf.cpp imports it) ----------------------- */

void scn_scenario_dir(const ctx_t *c, char out[SCN_URDF_PATH_MAX])
{
  const char *slash = strrchr(c->source, '/');
  if (slash == NULL)
    snprintf(out, SCN_URDF_PATH_MAX, ".");
  else if (slash == c->source)
    snprintf(out, SCN_URDF_PATH_MAX, "/");
  else
    snprintf(out, SCN_URDF_PATH_MAX, "%.*s", (int)(slash - c->source),
             c->source);
}

/* The members of the map obj[key] (an object of names; absent: none), each
 * checked to be a name of a URDF element, distinct, at most max of them. */
static firas_status_t map_members(const ctx_t *c, const cJSON *obj,
                                  const char *path, const char *key,
                                  const cJSON **map, char mp[PATH_LEN])
{
  GOT_BUF;
  TRY(scn_member(c, obj, path, key, "", 0, map, mp));
  if (*map == NULL) return FIRAS_OK;
  if (!cJSON_IsObject(*map))
    return scn_fail(c, mp, "expected an object (names to values), got %s",
                    GOT(*map));
  int n = 0;
  for (const cJSON *e = (*map)->child; e != NULL; e = e->next, n++) {
    char ep[PATH_LEN];
    scn_path_key(ep, mp, e->string);
    if (n >= SCN_URDF_MAX_OVERRIDES)
      return scn_fail(c, ep, "expected at most %d entries", SCN_URDF_MAX_OVERRIDES);
    size_t len = strlen(e->string);
    if (len == 0 || len >= FIRAS_NAME_LEN)
      return scn_fail(c, ep, "expected a URDF name of 1 to %d characters",
                      FIRAS_NAME_LEN - 1);
    for (const cJSON *d = (*map)->child; d != e; d = d->next)
      if (strcmp(d->string, e->string) == 0)
        return scn_fail(c, ep, "expected each name once, got it twice");
  }
  return FIRAS_OK;
}

static firas_status_t parse_urdf_overrides(const ctx_t *c, const cJSON *arm,
                                           const char *ap, scn_urdf_arm_t *a)
{
  static const char *const cap_keys[] = {"start", "tip", "radius", NULL};
  const cJSON *map;
  char mp[PATH_LEN], ep[PATH_LEN];
  TRY(map_members(c, arm, ap, "locked_joints", &map, mp));
  for (const cJSON *e = map ? map->child : NULL; e; e = e->next) {
    scn_urdf_lock_t *l = &a->locks[a->num_locks++];
    snprintf(l->name, sizeof l->name, "%s", e->string);
    scn_path_key(ep, mp, e->string);
    TRY(scn_to_number(c, e, ep, ANY, NULL, &l->value));
  }
  TRY(map_members(c, arm, ap, "joint_limits", &map, mp));
  for (const cJSON *e = map ? map->child : NULL; e; e = e->next) {
    scn_urdf_limits_t *l = &a->limits[a->num_limits++];
    double v[2];
    snprintf(l->name, sizeof l->name, "%s", e->string);
    scn_path_key(ep, mp, e->string);
    TRY(scn_to_vector(c, e, ep, 2, ANY, v));
    if (!(v[0] < v[1]))
      return scn_fail(c, ep, "expected [lower, upper] with lower < upper, got "
                      "[%g, %g]", v[0], v[1]);
    l->lower = v[0];
    l->upper = v[1];
  }
  TRY(map_members(c, arm, ap, "capsules", &map, mp));
  for (const cJSON *e = map ? map->child : NULL; e; e = e->next) {
    scn_urdf_capsule_t *k = &a->capsules[a->num_capsules++];
    snprintf(k->name, sizeof k->name, "%s", e->string);
    scn_path_key(ep, mp, e->string);
    GOT_BUF;
    if (!cJSON_IsObject(e))
      return scn_fail(c, ep, "expected an object {start, tip, radius}, got %s",
                      GOT(e));
    TRY(scn_check_keys(c, e, ep, cap_keys));
    TRY(scn_get_vector(c, e, ep, "start", 3, ANY, k->start));
    TRY(scn_get_vector(c, e, ep, "tip", 3, ANY, k->tip));
    TRY(scn_get_number(c, e, ep, "radius", POSITIVE, NULL, NULL, &k->radius));
  }
  return FIRAS_OK;
}

/* arm.package_path: directories relative to the scenario's folder. */
static firas_status_t parse_package_path(const ctx_t *c, const cJSON *arm,
                                         const char *ap, scn_urdf_arm_t *a)
{
  const cJSON *arr;
  char pp[PATH_LEN], what[64], dir[SCN_URDF_PATH_MAX];
  int n;
  snprintf(what, sizeof what, "an array of 1 to %d directories",
           SCN_URDF_MAX_DIRS);
  TRY(scn_get_array(c, arm, ap, "package_path", what, 1, SCN_URDF_MAX_DIRS, 0,
                    &arr, pp, &n));
  scn_scenario_dir(c, dir);
  for (scn_elem_t it = SCN_ELEMS; scn_next(&it, arr, pp);) {
    GOT_BUF;
    const char *d = cJSON_GetStringValue(it.e);
    if (d == NULL || d[0] == '\0')
      return scn_fail(c, it.path, "expected a directory, got %s", GOT(it.e));
    int len = d[0] == '/'
                  ? snprintf(a->dirs[it.i], SCN_URDF_PATH_MAX, "%s", d)
                  : snprintf(a->dirs[it.i], SCN_URDF_PATH_MAX, "%s/%s", dir, d);
    if (len >= SCN_URDF_PATH_MAX)
      return scn_fail(c, it.path, "expected a path shorter than %d bytes",
                      SCN_URDF_PATH_MAX);
  }
  a->num_dirs = n;
  return FIRAS_OK;
}

static firas_status_t parse_urdf_keys(const ctx_t *c, const cJSON *root,
                                      firas_scenario_t *s, scn_urdf_arm_t *a)
{
  static const char *const keys[] = {"urdf", "base_link", "tip_link", "tool",
                                     "base", "package_path", "locked_joints",
                                     "joint_limits", "capsules", NULL};
  const cJSON *arm, *urdf;
  char ap[PATH_LEN], up[PATH_LEN];
  TRY(scn_get_object(c, root, "", "arm", keys, &arm, ap));
  TRY(scn_get_string(c, arm, ap, "urdf", "a URDF file (path or package:// "
                     "URI)", &urdf, up));
  a->urdf = urdf->valuestring;
  TRY(scn_get_name(c, arm, ap, "base_link", a->base_link));
  TRY(scn_get_name(c, arm, ap, "tip_link", a->tip_link));
  TRY(scn_get_vector(c, arm, ap, "tool", 3, ANY, a->tool));
  TRY(parse_pose(c, arm, ap, "base", &s->base));
  TRY(parse_package_path(c, arm, ap, a));
  return parse_urdf_overrides(c, arm, ap, a);
}

/* An arm {"urdf": ...}: its keys, then urdf.cpp's import. */
static firas_status_t parse_urdf_arm(const ctx_t *c, const cJSON *root,
                                     firas_scenario_t *s)
{
  scn_urdf_arm_t *a = calloc(1, sizeof *a); /* 64 KiB of paths */
  if (a == NULL) {
    scn_fail(c, "arm", "out of memory");
    return FIRAS_ERR_NOMEM;
  }
  firas_status_t st = parse_urdf_keys(c, root, s, a);
  if (st == FIRAS_OK) st = scn_urdf_import(c, a, s);
  free(a);
  return st;
}

firas_status_t scn_parse_arm(const ctx_t *c, const cJSON *root,
                             firas_scenario_t *s, pending_t *pend)
{
  static const char *const keys[] = {"base", "joints", "tool", NULL};
  const cJSON *arm, *joints;
  char ap[PATH_LEN], jp[PATH_LEN], what[64];
  int n;
  arm = cJSON_GetObjectItemCaseSensitive(root, "arm");
  if (cJSON_IsObject(arm) && cJSON_HasObjectItem(arm, "urdf")) {
    /* no joint of a URDF arm has its own barrier reach */
    for (int i = 0; i < FIRAS_MAX_JOINTS; i++) pend->rho_q[i] = NAN;
    return parse_urdf_arm(c, root, s);
  }
  TRY(scn_get_object(c, root, "", "arm", keys, &arm, ap));
  TRY(parse_pose(c, arm, ap, "base", &s->base));
  snprintf(what, sizeof what, "an array of 1 to %d joints", FIRAS_MAX_JOINTS);
  TRY(scn_get_array(c, arm, ap, "joints", what, 1, FIRAS_MAX_JOINTS, 1,
                    &joints, jp, &n));
  s->num_joints = n;
  for (scn_elem_t it = SCN_ELEMS; scn_next(&it, joints, jp);) {
    TRY(parse_joint(c, it.e, it.path, &s->joints[it.i], &pend->rho_q[it.i]));
    TRY(scn_check_unique_name(c, s->joints[0].name, sizeof s->joints[0], it.i,
                              "joint", it.path, jp));
  }
  return scn_get_vector(c, arm, ap, "tool", 3, ANY, s->tool);
}

firas_status_t scn_parse_initial(const ctx_t *c, const cJSON *root,
                                 firas_scenario_t *s)
{
  static const char *const keys[] = {"q", NULL};
  const cJSON *o, *q;
  char p[PATH_LEN], qp[PATH_LEN], what[64];
  TRY(scn_get_object(c, root, "", "initial", keys, &o, p));
  snprintf(what, sizeof what, "an array of %d number%s (one per joint)",
           s->num_joints, s->num_joints == 1 ? "" : "s");
  TRY(scn_member(c, o, p, "q", what, 1, &q, qp));
  return scn_to_q(c, q, qp, s, s->q0);
}
