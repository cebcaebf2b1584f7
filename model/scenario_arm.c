/*
 * Scenario sections "arm" (base, joints with their limits and links, the
 * inertia physics of a link) and "initial".
 */
#include "scenario_internal.h"

#include <math.h>
#include <stdbool.h>
#include <stdio.h>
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
  double I[3][3];
  const double *v = j->inertia;
  inertia_matrix(v, I);
  if (!positive_definite(I))
    return scn_fail(c, ip, "expected a positive-definite inertia [ixx, iyy, "
                    "izz, ixy, ixz, iyz] (leading minors > 0), got [%.6g, "
                    "%.6g, %.6g, %.6g, %.6g, %.6g]", v[0], v[1], v[2], v[3],
                    v[4], v[5]);
  if (!physically_valid(I))
    return scn_fail(c, ip, "expected a physically possible inertia (each "
                    "principal moment at most the sum of the other two), got "
                    "[%.6g, %.6g, %.6g, %.6g, %.6g, %.6g]", v[0], v[1], v[2],
                    v[3], v[4], v[5]);
  return FIRAS_OK;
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

firas_status_t scn_parse_arm(const ctx_t *c, const cJSON *root,
                             firas_scenario_t *s, pending_t *pend)
{
  static const char *const keys[] = {"base", "joints", "tool", NULL};
  const cJSON *arm, *joints;
  char ap[PATH_LEN], jp[PATH_LEN], what[64];
  int n;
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
