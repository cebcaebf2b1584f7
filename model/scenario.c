/*
 * Scenario files: JSON (cJSON) to firas_scenario_t, validating every key.
 * The format is documented in docs/scenarios.md; keep the two in step.
 *
 * Every check reports one line "SOURCE: JSON.PATH: expected ..., got ..."
 * through fail(); the helpers below thread the JSON path down the tree so
 * each message names exactly the value at fault.
 */
#include "firas/scenario.h"

#include "firas/model.h"
#include "firas/world.h"

#include <cJSON.h>
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define PATH_LEN 256
#define FIRAS_PI 3.14159265358979323846

/* Defaults of the optional keys (docs/scenarios.md). */
#define DEFAULT_STALL_TIME_S 0.5
#define DEFAULT_REST_SPEED 0.002
#define DEFAULT_WATCHDOG_S 0.02
#define MAX_DT_S 0.01
#define DEFAULT_RHO_Q 0.2          /* rad or m, capped at a quarter of the range */
#define DEFAULT_APPROACH_SPEED 0.25 /* m/s */
#define MAX_EXPONENT 100.0         /* superquadric exponents in [2, 100] */
#define VOID_MESH_RESOLUTION 32    /* segments around, for the void check */
#define VOID_TOLERANCE 1e-7        /* m: a void may touch its primitives' surface */

#define TRY(expr)                                                              \
  do {                                                                         \
    firas_status_t try_status_ = (expr);                                       \
    if (try_status_ != FIRAS_OK) return try_status_;                           \
  } while (0)

typedef struct {
  const char *source;
  char *err;
  size_t err_len;
} ctx_t;

/* What the file says that has no field of its own in firas_scenario_t until
 * a later section resolves it (per-joint overrides, per-object overrides). */
typedef struct {
  double rho_q[FIRAS_MAX_JOINTS]; /* arm.joints[i].limits.rho_q, NAN if absent */
  int eta_given[FIRAS_MAX_OBJECTS], influence_given[FIRAS_MAX_OBJECTS];
} pending_t;

/* A closed or open interval; an infinite end means "no bound". */
typedef struct {
  double lo, hi;
  int lo_open, hi_open;
} range_t;

static const range_t ANY = {-INFINITY, INFINITY, 0, 0};
static const range_t POSITIVE = {0.0, INFINITY, 1, 0};
static const range_t NONNEGATIVE = {0.0, INFINITY, 0, 0};

/* ---- messages ------------------------------------------------------------ */

/* Copies at most `max` characters of s, replacing control characters, so
 * text from the file can never break the one-line message. */
static void printable(char *dst, size_t n, const char *s, size_t max)
{
  size_t i = 0;
  for (; s[i] != '\0' && i < max && i + 1 < n; i++) {
    unsigned char ch = (unsigned char)s[i];
    dst[i] = (ch < 0x20 || ch == 0x7f) ? '?' : (char)ch;
  }
  dst[i] = '\0';
  if (s[i] != '\0' && i + 4 < n) strcat(dst, "...");
}

#define PRINTF_LIKE(f, a) __attribute__((format(printf, f, a)))

static firas_status_t vreport(const ctx_t *c, const char *where,
                              const char *fmt, va_list ap)
{
  if (c->err == NULL || c->err_len == 0) return FIRAS_ERR_SCENARIO;
  int k = snprintf(c->err, c->err_len, "%s%s", c->source, where);
  if (k >= 0 && (size_t)k < c->err_len)
    vsnprintf(c->err + k, c->err_len - (size_t)k, fmt, ap);
  for (char *p = c->err; *p != '\0'; p++)
    if (*p == '\n' || *p == '\r') *p = ' ';
  return FIRAS_ERR_SCENARIO;
}

/* "SOURCE<where><message>", e.g. where = ":3:14: " for a syntax error. */
PRINTF_LIKE(3, 4)
static firas_status_t fail_at(const ctx_t *c, const char *where,
                              const char *fmt, ...)
{
  va_list ap;
  va_start(ap, fmt);
  firas_status_t st = vreport(c, where, fmt, ap);
  va_end(ap);
  return st;
}

/* "SOURCE: PATH: <message>"; returns FIRAS_ERR_SCENARIO. */
PRINTF_LIKE(3, 4)
static firas_status_t fail(const ctx_t *c, const char *path, const char *fmt,
                           ...)
{
  char where[PATH_LEN + 4];
  snprintf(where, sizeof where, ": %s: ", path);
  va_list ap;
  va_start(ap, fmt);
  firas_status_t st = vreport(c, where, fmt, ap);
  va_end(ap);
  return st;
}

/* What a JSON value is, for the "got ..." half of a message. */
static const char *describe(const cJSON *it, char *buf, size_t n)
{
  if (it == NULL) {
    snprintf(buf, n, "nothing (the key is missing)");
  } else if (cJSON_IsNumber(it)) {
    if (isfinite(it->valuedouble))
      snprintf(buf, n, "%.10g", it->valuedouble);
    else
      snprintf(buf, n, "a number too large for a double (%s)",
               it->valuedouble > 0 ? "inf" : "-inf");
  } else if (cJSON_IsString(it)) {
    char s[48];
    printable(s, sizeof s, it->valuestring, 40);
    snprintf(buf, n, "the string \"%s\"", s);
  } else if (cJSON_IsArray(it)) {
    int len = cJSON_GetArraySize(it);
    snprintf(buf, n, "an array of %d element%s", len, len == 1 ? "" : "s");
  } else if (cJSON_IsObject(it)) {
    snprintf(buf, n, "an object");
  } else if (cJSON_IsBool(it)) {
    snprintf(buf, n, "%s", cJSON_IsTrue(it) ? "true" : "false");
  } else if (cJSON_IsNull(it)) {
    snprintf(buf, n, "null");
  } else {
    snprintf(buf, n, "an invalid value");
  }
  return buf;
}

#define GOT(it) describe((it), got_buf_, sizeof got_buf_)
#define GOT_BUF char got_buf_[96]

/* The bound alone: "> 0", "in (0, 0.01]", or "" when there is none. */
static const char *bound_text(range_t r, char *buf, size_t n)
{
  int has_lo = isfinite(r.lo), has_hi = isfinite(r.hi);
  if (has_lo && has_hi)
    snprintf(buf, n, "in %c%.10g, %.10g%c", r.lo_open ? '(' : '[', r.lo, r.hi,
             r.hi_open ? ')' : ']');
  else if (has_lo)
    snprintf(buf, n, "%s %.10g", r.lo_open ? ">" : ">=", r.lo);
  else if (has_hi)
    snprintf(buf, n, "%s %.10g", r.hi_open ? "<" : "<=", r.hi);
  else
    snprintf(buf, n, "%s", "");
  return buf;
}

/* "a number > 0", "a number in (0, 0.01]", "a finite number" */
static const char *range_text(range_t r, char *buf, size_t n)
{
  char b[80];
  bound_text(r, b, sizeof b);
  if (b[0] == '\0')
    snprintf(buf, n, "a finite number");
  else
    snprintf(buf, n, "a number %s", b);
  return buf;
}

/* "an array of 3 finite numbers", "an array of 3 numbers, each >= 0" */
static const char *array_text(int count, range_t r, char *buf, size_t n)
{
  char b[80];
  bound_text(r, b, sizeof b);
  const char *s = count == 1 ? "" : "s";
  if (b[0] == '\0')
    snprintf(buf, n, "an array of %d finite number%s", count, s);
  else if (count == 1)
    snprintf(buf, n, "an array of 1 number %s", b);
  else
    snprintf(buf, n, "an array of %d number%s, each %s", count, s, b);
  return buf;
}

static int in_range(double v, range_t r)
{
  if (!isfinite(v)) return 0;
  if (r.lo_open ? !(v > r.lo) : !(v >= r.lo)) return 0;
  if (r.hi_open ? !(v < r.hi) : !(v <= r.hi)) return 0;
  return 1;
}

/* ---- paths and members --------------------------------------------------- */

/* Paths are far shorter than PATH_LEN in practice; never cut one silently. */
static void mark_truncated(char out[PATH_LEN], int len)
{
  if (len < 0 || len >= PATH_LEN) memcpy(out + PATH_LEN - 4, "...", 4);
}

static void path_key(char out[PATH_LEN], const char *parent, const char *key)
{
  char k[64];
  printable(k, sizeof k, key, 48);
  int len = parent[0] == '\0' ? snprintf(out, PATH_LEN, "%s", k)
                               : snprintf(out, PATH_LEN, "%s.%s", parent, k);
  mark_truncated(out, len);
}

static void path_index(char out[PATH_LEN], const char *parent, int i)
{
  mark_truncated(out, snprintf(out, PATH_LEN, "%s[%d]", parent, i));
}

/*
 * Rejects keys not in `allowed` (NULL-terminated) and repeated keys: a typo
 * must not silently fall back to a default. Keys starting with '_' are
 * comments and skipped.
 */
static firas_status_t check_keys(const ctx_t *c, const cJSON *obj,
                                 const char *path, const char *const *allowed)
{
  const cJSON *it;
  cJSON_ArrayForEach(it, obj) {
    const char *key = it->string;
    char p[PATH_LEN];
    path_key(p, path, key);
    if (key[0] == '_') continue;
    int known = 0;
    for (const char *const *a = allowed; *a != NULL; a++)
      if (strcmp(*a, key) == 0) known = 1;
    if (!known) {
      char list[256] = "";
      for (const char *const *a = allowed; *a != NULL; a++) {
        if (a != allowed) strncat(list, ", ", sizeof list - strlen(list) - 1);
        strncat(list, *a, sizeof list - strlen(list) - 1);
      }
      return fail(c, p, "expected one of the keys %s (or a \"_comment\"), got "
                  "an unknown key", list);
    }
    for (const cJSON *prev = obj->child; prev != it; prev = prev->next)
      if (strcmp(prev->string, key) == 0)
        return fail(c, p, "expected each key once, got a repeated key");
  }
  return FIRAS_OK;
}

/* Finds obj[key] and its path; a missing required key is an error. */
static firas_status_t member(const ctx_t *c, const cJSON *obj, const char *path,
                             const char *key, const char *what, int required,
                             const cJSON **item, char item_path[PATH_LEN])
{
  path_key(item_path, path, key);
  *item = cJSON_GetObjectItemCaseSensitive(obj, key);
  if (*item == NULL && required) {
    GOT_BUF;
    return fail(c, item_path, "expected %s, got %s", what, GOT(NULL));
  }
  return FIRAS_OK;
}

/* obj[key] must be an object with only the allowed keys. */
static firas_status_t get_object(const ctx_t *c, const cJSON *obj,
                                 const char *path, const char *key,
                                 const char *const *allowed, const cJSON **out,
                                 char out_path[PATH_LEN])
{
  TRY(member(c, obj, path, key, "an object", 1, out, out_path));
  if (!cJSON_IsObject(*out)) {
    GOT_BUF;
    return fail(c, out_path, "expected an object, got %s", GOT(*out));
  }
  return check_keys(c, *out, out_path, allowed);
}

/* ---- values -------------------------------------------------------------- */

/* `note`, if not NULL, says why the range is what it is. */
static firas_status_t to_number(const ctx_t *c, const cJSON *it,
                                const char *path, range_t r, const char *note,
                                double *out)
{
  char want[96];
  GOT_BUF;
  range_text(r, want, sizeof want);
  if (!cJSON_IsNumber(it) || !in_range(it->valuedouble, r))
    return fail(c, path, "expected %s%s%s, got %s", want, note ? " " : "",
                note ? note : "", GOT(it));
  *out = it->valuedouble;
  return FIRAS_OK;
}

/* obj[key] as a number in r; def == NULL makes the key required. */
static firas_status_t get_number(const ctx_t *c, const cJSON *obj,
                                 const char *path, const char *key, range_t r,
                                 const char *note, const double *def,
                                 double *out)
{
  char want[96], p[PATH_LEN];
  const cJSON *it;
  TRY(member(c, obj, path, key, range_text(r, want, sizeof want), def == NULL,
             &it, p));
  if (it == NULL) {
    *out = *def;
    return FIRAS_OK;
  }
  return to_number(c, it, p, r, note, out);
}

/* `it` must be an array of exactly n numbers, each in r. */
static firas_status_t to_vector(const ctx_t *c, const cJSON *it,
                                const char *path, int n, range_t r,
                                double *out)
{
  char want[128];
  GOT_BUF;
  if (!cJSON_IsArray(it) || cJSON_GetArraySize(it) != n)
    return fail(c, path, "expected %s, got %s",
                array_text(n, r, want, sizeof want), GOT(it));
  int i = 0;
  const cJSON *e;
  cJSON_ArrayForEach(e, it) {
    char p[PATH_LEN];
    path_index(p, path, i);
    TRY(to_number(c, e, p, r, NULL, &out[i]));
    i++;
  }
  return FIRAS_OK;
}

static firas_status_t get_vector(const ctx_t *c, const cJSON *obj,
                                 const char *path, const char *key, int n,
                                 range_t r, double *out)
{
  char want[128], p[PATH_LEN];
  const cJSON *it;
  TRY(member(c, obj, path, key, array_text(n, r, want, sizeof want), 1, &it,
             p));
  return to_vector(c, it, p, n, r, out);
}

static firas_status_t get_string(const ctx_t *c, const cJSON *obj,
                                 const char *path, const char *key,
                                 const char *what, const cJSON **it,
                                 char p[PATH_LEN])
{
  GOT_BUF;
  TRY(member(c, obj, path, key, what, 1, it, p));
  if (!cJSON_IsString(*it))
    return fail(c, p, "expected %s, got %s", what, GOT(*it));
  return FIRAS_OK;
}

/* A name: 1 .. FIRAS_NAME_LEN-1 printable characters. */
static firas_status_t get_name(const ctx_t *c, const cJSON *obj,
                               const char *path, const char *key,
                               char out[FIRAS_NAME_LEN])
{
  char what[96], p[PATH_LEN];
  const cJSON *it;
  GOT_BUF;
  snprintf(what, sizeof what, "a name of 1 to %d printable characters",
           FIRAS_NAME_LEN - 1);
  TRY(get_string(c, obj, path, key, what, &it, p));
  size_t len = strlen(it->valuestring);
  int ok = len >= 1 && len < FIRAS_NAME_LEN;
  for (size_t i = 0; ok && i < len; i++)
    if ((unsigned char)it->valuestring[i] < 0x20) ok = 0;
  if (!ok) {
    if (len >= FIRAS_NAME_LEN)
      return fail(c, p, "expected %s, got a string of %zu characters", what,
                  len);
    return fail(c, p, "expected %s, got %s", what, GOT(it));
  }
  memcpy(out, it->valuestring, len + 1);
  return FIRAS_OK;
}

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

/* Sylvester: a symmetric 3x3 is positive definite iff its leading minors are. */
static int positive_definite(double A[3][3])
{
  return A[0][0] > 0 && A[0][0] * A[1][1] - A[0][1] * A[1][0] > 0 &&
         det3(A) > 0;
}

/*
 * A real body's inertia I has S = tr(I)/2 * E - I = integral of r r' dm
 * positive semidefinite (the triangle inequality of the principal moments).
 * Checks every principal minor of S, with a tolerance for rounded input.
 */
static int physically_valid(double I[3][3])
{
  double tr = I[0][0] + I[1][1] + I[2][2], S[3][3];
  const double eps = 1e-9;
  for (int a = 0; a < 3; a++)
    for (int b = 0; b < 3; b++) S[a][b] = (a == b ? tr / 2 : 0) - I[a][b];
  for (int a = 0; a < 3; a++) {
    if (S[a][a] < -eps * tr) return 0;
    int b = (a + 1) % 3;
    if (S[a][a] * S[b][b] - S[a][b] * S[a][b] < -eps * tr * tr) return 0;
  }
  return det3(S) >= -eps * tr * tr * tr;
}

/*
 * Solid capsule (cylinder of length L = |tip| plus two hemispheres, radius r,
 * uniform density, total mass m) from the link origin to tip, about the
 * given com (parallel axes from the capsule's centre tip/2), link axes.
 */
static void capsule_inertia(double m, double r, const double tip[3],
                            const double com[3], double out[6])
{
  double L = sqrt(tip[0] * tip[0] + tip[1] * tip[1] + tip[2] * tip[2]);
  double v_cyl = FIRAS_PI * r * r * L, v_sph = 4.0 / 3.0 * FIRAS_PI * r * r * r;
  double m_cyl = m * v_cyl / (v_cyl + v_sph), m_sph = m - m_cyl;
  double axial = m_cyl * r * r / 2 + m_sph * 2 * r * r / 5;
  /* Each hemisphere: 2/5 m r^2 about its flat face, shifted to the centre
   * through its own com (3r/8 from the face, L/2 + 3r/8 from the centre). */
  double transverse = m_cyl * (L * L / 12 + r * r / 4) +
                      m_sph * (2 * r * r / 5 + L * L / 4 + 3 * L * r / 8);
  double u[3] = {0, 0, 1}, d[3], I[3][3];
  if (L > 0)
    for (int a = 0; a < 3; a++) u[a] = tip[a] / L;
  for (int a = 0; a < 3; a++) d[a] = com[a] - tip[a] / 2;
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
  TRY(get_object(c, obj, path, key, keys, &o, p));
  TRY(get_vector(c, o, p, "xyz", 3, ANY, pose->xyz));
  return get_vector(c, o, p, "rpy", 3, ANY, pose->rpy);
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
  TRY(get_object(c, obj, path, "limits", keys, &o, p));
  int revolute = j->type == FIRAS_JOINT_REVOLUTE;
  range_t lower = revolute ? (range_t){-FIRAS_PI, FIRAS_PI, 0, 0} : ANY;
  TRY(get_number(c, o, p, "lower", lower, revolute ? pi_note : NULL, NULL,
                 &j->lower));
  range_t upper = {j->lower, revolute ? FIRAS_PI : INFINITY, 1, 0};
  TRY(get_number(c, o, p, "upper", upper,
                 revolute ? "(above lower, and within [-pi, pi] for the "
                            "plant's hinge stops)"
                          : "(above lower)",
                 NULL, &j->upper));
  TRY(get_number(c, o, p, "effort", POSITIVE, NULL, NULL, &j->effort));
  TRY(get_number(c, o, p, "velocity", POSITIVE, NULL, NULL, &j->velocity));
  /* the two barriers of a joint must not overlap */
  const double nan = NAN;
  range_t reach = {0, (j->upper - j->lower) / 2, 1, 0};
  return get_number(c, o, p, "rho_q", reach,
                    "(the joint-limit barrier's reach, at most half the range)",
                    &nan, rho_q);
}

static firas_status_t parse_link(const ctx_t *c, const cJSON *obj,
                                 const char *path, firas_joint_spec_t *j)
{
  static const char *const keys[] = {"mass", "com", "inertia", "shape", NULL};
  static const char *const shape_keys[] = {"tip", "radius", NULL};
  const cJSON *o, *shape, *inertia;
  char p[PATH_LEN], sp[PATH_LEN], ip[PATH_LEN];
  TRY(get_object(c, obj, path, "link", keys, &o, p));
  TRY(get_number(c, o, p, "mass", POSITIVE, NULL, NULL, &j->mass));
  TRY(get_vector(c, o, p, "com", 3, ANY, j->com));
  TRY(get_object(c, o, p, "shape", shape_keys, &shape, sp));
  TRY(get_vector(c, shape, sp, "tip", 3, ANY, j->tip));
  TRY(get_number(c, shape, sp, "radius", POSITIVE, NULL, NULL, &j->radius));
  TRY(member(c, o, p, "inertia", "", 0, &inertia, ip));
  if (inertia == NULL) {
    capsule_inertia(j->mass, j->radius, j->tip, j->com, j->inertia);
    j->inertia_given = 0;
    return FIRAS_OK;
  }
  TRY(to_vector(c, inertia, ip, 6, ANY, j->inertia));
  j->inertia_given = 1;
  double I[3][3];
  const double *v = j->inertia;
  inertia_matrix(v, I);
  if (!positive_definite(I))
    return fail(c, ip, "expected a positive-definite inertia [ixx, iyy, izz, "
                "ixy, ixz, iyz] (leading minors > 0), got [%.6g, %.6g, %.6g, "
                "%.6g, %.6g, %.6g]", v[0], v[1], v[2], v[3], v[4], v[5]);
  if (!physically_valid(I))
    return fail(c, ip, "expected a physically possible inertia (each principal "
                "moment at most the sum of the other two), got [%.6g, %.6g, "
                "%.6g, %.6g, %.6g, %.6g]", v[0], v[1], v[2], v[3], v[4], v[5]);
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
    return fail(c, path, "expected an object (a joint), got %s", GOT(obj));
  TRY(check_keys(c, obj, path, keys));
  TRY(get_name(c, obj, path, "name", j->name));

  const cJSON *type;
  char p[PATH_LEN];
  TRY(get_string(c, obj, path, "type", type_what, &type, p));
  if (strcmp(type->valuestring, "revolute") == 0)
    j->type = FIRAS_JOINT_REVOLUTE;
  else if (strcmp(type->valuestring, "prismatic") == 0)
    j->type = FIRAS_JOINT_PRISMATIC;
  else
    return fail(c, p, "expected %s, got %s", type_what, GOT(type));

  TRY(parse_pose(c, obj, path, "origin", &j->origin));
  TRY(get_vector(c, obj, path, "axis", 3, ANY, j->axis));
  double *a = j->axis, norm = sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
  if (!(norm > 1e-9)) {
    path_key(p, path, "axis");
    return fail(c, p, "expected a non-zero axis vector, got [%g, %g, %g]",
                a[0], a[1], a[2]);
  }
  for (int k = 0; k < 3; k++) a[k] /= norm;
  TRY(parse_limits(c, obj, path, j, rho_q));
  return parse_link(c, obj, path, j);
}

static firas_status_t parse_arm(const ctx_t *c, const cJSON *root,
                                firas_scenario_t *s, pending_t *pend)
{
  static const char *const keys[] = {"base", "joints", "tool", NULL};
  const cJSON *arm, *joints;
  char ap[PATH_LEN], jp[PATH_LEN];
  char what[64];
  GOT_BUF;
  TRY(get_object(c, root, "", "arm", keys, &arm, ap));
  TRY(parse_pose(c, arm, ap, "base", &s->base));
  snprintf(what, sizeof what, "an array of 1 to %d joints", FIRAS_MAX_JOINTS);
  TRY(member(c, arm, ap, "joints", what, 1, &joints, jp));
  int n = cJSON_IsArray(joints) ? cJSON_GetArraySize(joints) : 0;
  if (n < 1 || n > FIRAS_MAX_JOINTS)
    return fail(c, jp, "expected %s, got %s", what, GOT(joints));
  s->num_joints = n;
  int i = 0;
  const cJSON *e;
  cJSON_ArrayForEach(e, joints) {
    char p[PATH_LEN];
    path_index(p, jp, i);
    TRY(parse_joint(c, e, p, &s->joints[i], &pend->rho_q[i]));
    for (int k = 0; k < i; k++)
      if (strcmp(s->joints[k].name, s->joints[i].name) == 0) {
        char np[PATH_LEN], name[FIRAS_NAME_LEN];
        path_key(np, p, "name");
        printable(name, sizeof name, s->joints[i].name, FIRAS_NAME_LEN);
        return fail(c, np, "expected a unique joint name, got \"%s\" (also "
                    "%s[%d].name)", name, jp, k);
      }
    i++;
  }
  return get_vector(c, arm, ap, "tool", 3, ANY, s->tool);
}

static firas_status_t parse_initial(const ctx_t *c, const cJSON *root,
                                    firas_scenario_t *s)
{
  static const char *const keys[] = {"q", NULL};
  const cJSON *o, *q;
  char p[PATH_LEN], qp[PATH_LEN], what[64];
  GOT_BUF;
  TRY(get_object(c, root, "", "initial", keys, &o, p));
  snprintf(what, sizeof what, "an array of %d number%s (one per joint)",
           s->num_joints, s->num_joints == 1 ? "" : "s");
  TRY(member(c, o, p, "q", what, 1, &q, qp));
  if (!cJSON_IsArray(q) || cJSON_GetArraySize(q) != s->num_joints)
    return fail(c, qp, "expected %s, got %s", what, GOT(q));
  int i = 0;
  const cJSON *e;
  cJSON_ArrayForEach(e, q) {
    const firas_joint_spec_t *j = &s->joints[i];
    char ep[PATH_LEN], note[128];
    path_index(ep, qp, i);
    snprintf(note, sizeof note, "(strictly inside the limits of joint \"%s\")",
             j->name);
    TRY(to_number(c, e, ep, (range_t){j->lower, j->upper, 1, 1}, note,
                  &s->q0[i]));
    i++;
  }
  return FIRAS_OK;
}

/* obj[key] as one of the strings in `choices` (NULL-terminated); its index
 * in *out. def < 0 makes the key required, else it is the default index. */
static firas_status_t get_choice(const ctx_t *c, const cJSON *obj,
                                 const char *path, const char *key,
                                 const char *const *choices, int def, int *out)
{
  char what[160] = "", p[PATH_LEN];
  const cJSON *it;
  GOT_BUF;
  for (const char *const *ch = choices; *ch != NULL; ch++) {
    size_t len = strlen(what);
    snprintf(what + len, sizeof what - len, "%s\"%s\"",
             ch == choices ? "" : ch[1] == NULL ? " or " : ", ", *ch);
  }
  TRY(member(c, obj, path, key, what, def < 0, &it, p));
  if (it == NULL) {
    *out = def;
    return FIRAS_OK;
  }
  if (cJSON_IsString(it))
    for (int i = 0; choices[i] != NULL; i++)
      if (strcmp(choices[i], it->valuestring) == 0) {
        *out = i;
        return FIRAS_OK;
      }
  return fail(c, p, "expected %s, got %s", what, GOT(it));
}

static firas_status_t parse_control(const ctx_t *c, const cJSON *root,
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
  TRY(get_object(c, root, "", "control", keys, &o, p));
  TRY(member(c, o, p, "kp", kp_what, 1, &kp, kpp));
  if (cJSON_IsNumber(kp)) {
    TRY(to_number(c, kp, kpp, NONNEGATIVE, NULL, &ctl->kp[0]));
    ctl->kp[1] = ctl->kp[2] = ctl->kp[0];
  } else if (cJSON_IsArray(kp)) {
    TRY(to_vector(c, kp, kpp, 3, NONNEGATIVE, ctl->kp));
  } else {
    return fail(c, kpp, "expected %s, got %s", kp_what, GOT(kp));
  }
  TRY(get_number(c, o, p, "xi1", NONNEGATIVE, NULL, NULL, &ctl->xi1));
  TRY(get_number(c, o, p, "xi2", NONNEGATIVE, NULL, NULL, &ctl->xi2));
  TRY(get_number(c, o, p, "stall_time", POSITIVE, NULL, &stall,
                 &ctl->stall_time_s));

  int form;
  TRY(get_choice(c, o, p, "potential", potentials, FIRAS_POTENTIAL_PAPER,
                 &form));
  ctl->potential = (firas_potential_form_t)form;
  /* 0 stands for "not given" when there is no object to use them on */
  int objects = s->num_objects > 0;
  static const char *const gains[] = {"eta", "influence"};
  double *gain_out[] = {&ctl->eta, &ctl->influence};
  for (int g = 0; g < 2; g++) {
    char gp[PATH_LEN];
    path_key(gp, p, gains[g]);
    if (objects && cJSON_GetObjectItemCaseSensitive(o, gains[g]) == NULL)
      return fail(c, gp, "expected a number > 0 %s, got %s", needed,
                  GOT(NULL));
    TRY(get_number(c, o, p, gains[g], POSITIVE, objects ? needed : NULL,
                   &zero, gain_out[g]));
  }
  TRY(get_number(c, o, p, "eta_q", NONNEGATIVE, NULL, &zero, &ctl->eta_q));
  TRY(get_number(c, o, p, "approach_speed", POSITIVE, NULL, &approach,
                 &ctl->approach_speed));

  /* Joint-limit barrier reach: the joint's own limits.rho_q, else
   * control.rho_q, else min(DEFAULT_RHO_Q, range / 4). */
  double rho;
  char rp[PATH_LEN];
  TRY(get_number(c, o, p, "rho_q", POSITIVE, NULL, &nan, &rho));
  path_key(rp, p, "rho_q");
  for (int i = 0; i < s->num_joints; i++) {
    const firas_joint_spec_t *j = &s->joints[i];
    double range = j->upper - j->lower;
    if (!isnan(pend->rho_q[i])) {
      ctl->rho_q[i] = pend->rho_q[i];
    } else if (!isnan(rho)) {
      if (!(rho <= range / 2))
        return fail(c, rp, "expected a number > 0 and at most half of every "
                    "joint's range (the two barriers of a joint must not "
                    "overlap), got %.10g, more than half the range %.10g of "
                    "joint \"%s\" (give that joint its own limits.rho_q)",
                    rho, range, j->name);
      ctl->rho_q[i] = rho;
    } else {
      ctl->rho_q[i] = fmin(DEFAULT_RHO_Q, range / 4);
    }
  }
  return FIRAS_OK;
}

/* ---- objects ------------------------------------------------------------- */

static const char *const prim_types[] = {"box",       "cylinder", "cone",
                                         "sphere",    "ellipsoid",
                                         "superquadric", NULL};
/* How many numbers "size" holds per type, and what they are. */
static const int prim_size_len[] = {3, 2, 2, 1, 3, 3};
static const char *const prim_size_what[] = {
    "[a, b, c] half-extents", "[radius, half_height]",
    "[radius, half_height]",  "[radius]",
    "[a, b, c] semi-axes",    "[a, b, c] semi-axes"};

static firas_status_t parse_primitive(const ctx_t *c, const cJSON *obj,
                                      const char *path, firas_prim_spec_t *pr)
{
  static const char *const keys[] = {"type", "xyz", "rpy", "size", "exponents",
                                     NULL};
  const range_t exp_range = {2.0, MAX_EXPONENT, 0, 0};
  GOT_BUF;
  if (!cJSON_IsObject(obj))
    return fail(c, path, "expected an object (a primitive), got %s", GOT(obj));
  TRY(check_keys(c, obj, path, keys));
  int type;
  TRY(get_choice(c, obj, path, "type", prim_types, -1, &type));
  pr->type = (firas_prim_type_t)type;
  TRY(get_vector(c, obj, path, "xyz", 3, ANY, pr->pose.xyz));
  const cJSON *it;
  char p[PATH_LEN];
  TRY(member(c, obj, path, "rpy", "", 0, &it, p));
  if (it != NULL) TRY(to_vector(c, it, p, 3, ANY, pr->pose.rpy));

  char want[160], arr_what[96];
  int n = prim_size_len[type];
  snprintf(want, sizeof want, "%s for a %s: %s", prim_size_what[type],
           prim_types[type], array_text(n, POSITIVE, arr_what, sizeof arr_what));
  TRY(member(c, obj, path, "size", want, 1, &it, p));
  if (!cJSON_IsArray(it) || cJSON_GetArraySize(it) != n)
    return fail(c, p, "expected %s, got %s", want, GOT(it));
  TRY(to_vector(c, it, p, n, POSITIVE, pr->size));
  if (pr->type == FIRAS_PRIM_SPHERE) pr->size[1] = pr->size[2] = pr->size[0];
  /* cylinder, cone: the third entry repeats the radius so all are > 0 */
  if (n == 2) pr->size[2] = pr->size[0];

  int sq = pr->type == FIRAS_PRIM_SUPERQUADRIC;
  TRY(member(c, obj, path, "exponents",
             array_text(3, exp_range, want, sizeof want), sq, &it, p));
  if (it != NULL && !sq)
    return fail(c, p, "expected no exponents for a %s (only a superquadric "
                "has them), got %s", prim_types[type], GOT(it));
  if (sq) TRY(to_vector(c, it, p, 3, exp_range, pr->exponents));
  return FIRAS_OK;
}

/* obj[key]: an array of lo..FIRAS_MAX_OBJECT_PRIMS primitives. */
static firas_status_t parse_prim_list(const ctx_t *c, const cJSON *obj,
                                      const char *path, const char *key, int lo,
                                      firas_prim_spec_t *out, int *num)
{
  char what[96], p[PATH_LEN];
  const cJSON *arr;
  GOT_BUF;
  snprintf(what, sizeof what, "an array of %d to %d %s", lo,
           FIRAS_MAX_OBJECT_PRIMS, lo ? "primitives" : "voids (primitives)");
  TRY(member(c, obj, path, key, what, lo > 0, &arr, p));
  *num = 0;
  if (arr == NULL) return FIRAS_OK;
  int n = cJSON_IsArray(arr) ? cJSON_GetArraySize(arr) : -1;
  if (n < lo || n > FIRAS_MAX_OBJECT_PRIMS)
    return fail(c, p, "expected %s, got %s", what, GOT(arr));
  int i = 0;
  const cJSON *e;
  cJSON_ArrayForEach(e, arr) {
    char ep[PATH_LEN];
    path_index(ep, p, i);
    TRY(parse_primitive(c, e, ep, &out[i]));
    i++;
  }
  *num = n;
  return FIRAS_OK;
}

static firas_status_t parse_object(const ctx_t *c, const cJSON *obj,
                                   const char *path, firas_object_spec_t *ob,
                                   int *eta_given, int *influence_given)
{
  static const char *const keys[] = {"name", "primitives", "voids", "eta",
                                     "influence", "contact", NULL};
  static const char *const contacts[] = {"physical", "sensed", NULL};
  const double zero = 0.0;
  GOT_BUF;
  if (!cJSON_IsObject(obj))
    return fail(c, path, "expected an object (an obstacle), got %s", GOT(obj));
  TRY(check_keys(c, obj, path, keys));
  TRY(get_name(c, obj, path, "name", ob->name));
  TRY(parse_prim_list(c, obj, path, "primitives", 1, ob->primitives,
                      &ob->num_primitives));
  TRY(parse_prim_list(c, obj, path, "voids", 0, ob->voids, &ob->num_voids));
  /* 0 until parse_control's values fill them in */
  TRY(get_number(c, obj, path, "eta", POSITIVE, NULL, &zero, &ob->eta));
  TRY(get_number(c, obj, path, "influence", POSITIVE, NULL, &zero,
                 &ob->influence));
  *eta_given = ob->eta > 0;
  *influence_given = ob->influence > 0;
  int mode;
  TRY(get_choice(c, obj, path, "contact", contacts, FIRAS_CONTACT_PHYSICAL,
                 &mode));
  ob->contact = (firas_contact_mode_t)mode;
  return FIRAS_OK;
}

static firas_status_t parse_objects(const ctx_t *c, const cJSON *root,
                                    firas_scenario_t *s, pending_t *pend)
{
  char p[PATH_LEN], what[64];
  const cJSON *arr;
  GOT_BUF;
  snprintf(what, sizeof what, "an array of 0 to %d objects", FIRAS_MAX_OBJECTS);
  TRY(member(c, root, "", "objects", what, 0, &arr, p));
  s->num_objects = 0;
  if (arr == NULL) return FIRAS_OK;
  int n = cJSON_IsArray(arr) ? cJSON_GetArraySize(arr) : -1;
  if (n < 0 || n > FIRAS_MAX_OBJECTS)
    return fail(c, p, "expected %s, got %s", what, GOT(arr));
  int i = 0;
  const cJSON *e;
  cJSON_ArrayForEach(e, arr) {
    char ep[PATH_LEN];
    path_index(ep, p, i);
    firas_object_spec_t *ob = &s->objects[i];
    TRY(parse_object(c, e, ep, ob, &pend->eta_given[i],
                     &pend->influence_given[i]));
    for (int k = 0; k < i; k++)
      if (strcmp(s->objects[k].name, ob->name) == 0) {
        char np[PATH_LEN], name[FIRAS_NAME_LEN];
        path_key(np, ep, "name");
        printable(name, sizeof name, ob->name, FIRAS_NAME_LEN);
        return fail(c, np, "expected a unique object name, got \"%s\" (also "
                    "%s[%d].name)", name, p, k);
      }
    i++;
  }
  s->num_objects = n;
  return FIRAS_OK;
}

/* Objects without their own eta / influence take control's. */
static void resolve_object_gains(firas_scenario_t *s, const pending_t *pend)
{
  for (int i = 0; i < s->num_objects; i++) {
    if (!pend->eta_given[i]) s->objects[i].eta = s->control.eta;
    if (!pend->influence_given[i])
      s->objects[i].influence = s->control.influence;
  }
}

/* ---- PSPs ---------------------------------------------------------------- */

static firas_status_t parse_psp(const ctx_t *c, const cJSON *obj,
                                const char *path, const firas_scenario_t *s,
                                firas_psp_spec_t *psp)
{
  static const char *const keys[] = {"link", "point", "radius", NULL};
  char what[128], p[PATH_LEN];
  const cJSON *it;
  GOT_BUF;
  if (!cJSON_IsObject(obj))
    return fail(c, path, "expected an object (a PSP), got %s", GOT(obj));
  TRY(check_keys(c, obj, path, keys));
  snprintf(what, sizeof what, "a link index 0 to %d or the name of the joint "
           "that moves the link", s->num_joints - 1);
  TRY(member(c, obj, path, "link", what, 1, &it, p));
  psp->link = -1;
  if (cJSON_IsNumber(it)) {
    double v = it->valuedouble;
    if (isfinite(v) && v == floor(v) && v >= 0 && v < s->num_joints)
      psp->link = (int)v;
  } else if (cJSON_IsString(it)) {
    for (int i = 0; i < s->num_joints; i++)
      if (strcmp(s->joints[i].name, it->valuestring) == 0) psp->link = i;
  }
  if (psp->link < 0)
    return fail(c, p, "expected %s, got %s%s", what, GOT(it),
                cJSON_IsString(it) ? " (no such joint)" : "");
  TRY(get_vector(c, obj, path, "point", 3, ANY, psp->point));
  return get_number(c, obj, path, "radius", NONNEGATIVE, NULL, NULL,
                    &psp->radius);
}

static firas_status_t parse_psps(const ctx_t *c, const cJSON *root,
                                 firas_scenario_t *s)
{
  char p[PATH_LEN], what[64];
  const cJSON *arr;
  GOT_BUF;
  snprintf(what, sizeof what, "an array of 1 to %d PSPs", FIRAS_MAX_PSPS);
  TRY(member(c, root, "", "psps", what, 0, &arr, p));
  if (arr == NULL) {
    s->psps_given = 0;
    int needed = 0;
    firas_status_t st =
        firas_psps_auto(s, s->psps, FIRAS_MAX_PSPS, &needed);
    if (st == FIRAS_ERR_SIZE)
      return fail(c, "arm.joints", "expected links that need at most %d PSPs "
                  "in all (automatic placement, no \"psps\" key), got %d "
                  "needed; give \"psps\" or thicker links", FIRAS_MAX_PSPS,
                  needed);
    if (st != FIRAS_OK)
      return fail(c, "arm.joints", "expected links on which PSPs can be "
                  "placed, got status %d from firas_psps_auto", (int)st);
    s->num_psps = needed;
    return FIRAS_OK;
  }
  int n = cJSON_IsArray(arr) ? cJSON_GetArraySize(arr) : -1;
  if (n < 1 || n > FIRAS_MAX_PSPS)
    return fail(c, p, "expected %s, got %s", what, GOT(arr));
  int i = 0;
  const cJSON *e;
  cJSON_ArrayForEach(e, arr) {
    char ep[PATH_LEN];
    path_index(ep, p, i);
    TRY(parse_psp(c, e, ep, s, &s->psps[i]));
    i++;
  }
  s->psps_given = 1;
  s->num_psps = n;
  return FIRAS_OK;
}

/* ---- geometry: voids inside their objects, the start pose clear --------- */

static void prim_path(char out[PATH_LEN], int object, int is_void, int k)
{
  mark_truncated(out, snprintf(out, PATH_LEN, "objects[%d].%s[%d]", object,
                               is_void ? "voids" : "primitives", k));
}

/*
 * Every vertex of each void's true-surface mesh must lie inside (or on) the
 * union of its object's primitives. The mesh is inscribed in a curved
 * surface, so a void may bulge out between vertices by at most its size
 * times 1 - cos(pi / VOID_MESH_RESOLUTION) (0.5 %).
 */
static firas_status_t check_voids(const ctx_t *c, const firas_scenario_t *s,
                                  const firas_object_t *objs)
{
  for (int i = 0; i < s->num_objects; i++) {
    const firas_object_t *ob = &objs[i];
    for (int v = 0; v < ob->num_voids; v++) {
      char p[PATH_LEN];
      prim_path(p, i, 1, v);
      firas_mesh_t mesh = {0, NULL, 0, NULL};
      firas_status_t st =
          firas_primitive_mesh(&ob->voids[v], VOID_MESH_RESOLUTION, &mesh);
      if (st != FIRAS_OK)
        return fail(c, p, "expected a void whose surface can be meshed, got "
                    "status %d from firas_primitive_mesh", (int)st);
      double worst = -INFINITY, at[3] = {0, 0, 0};
      for (int k = 0; k < mesh.num_vertices; k++) {
        const double *x = &mesh.vertices[3 * k];
        double d = INFINITY; /* outside the union: > 0 */
        for (int m = 0; m < ob->num_primitives; m++)
          d = fmin(d, firas_primitive_distance(&ob->primitives[m], x, NULL));
        if (!(d <= worst)) {
          worst = d;
          memcpy(at, x, sizeof at);
        }
      }
      firas_mesh_free(&mesh);
      if (!(worst <= VOID_TOLERANCE))
        return fail(c, p, "expected a void inside the union of object \"%s\"'s "
                    "primitives, got a surface point [%.4g, %.4g, %.4g] %.4g m "
                    "outside them", s->objects[i].name, at[0], at[1], at[2],
                    worst);
    }
  }
  return FIRAS_OK;
}

/* Smallest clearance (m) of the sphere (x, r) from every object; which one. */
static double clearance(const firas_scenario_t *s, const firas_object_t *objs,
                        const double x[3], double r, int *which)
{
  double best = INFINITY;
  for (int i = 0; i < s->num_objects; i++) {
    double d = firas_object_distance(&objs[i], x, NULL) - r;
    if (d < best || isnan(d)) {
      best = d;
      *which = i;
      if (isnan(d)) break;
    }
  }
  return best;
}

/* Axis samples per link for the start-pose check: spacing <= radius / 8. */
#define CAPSULE_SAMPLES_MAX 4096

/*
 * At q0, every link capsule (its axis sampled at most radius / 8 apart, the
 * capsule being the axis swept by the radius) and every PSP sphere must
 * keep a positive clearance from every object.
 */
static firas_status_t check_start_clear(const ctx_t *c,
                                        const firas_scenario_t *s,
                                        const firas_object_t *objs,
                                        firas_model_t *model,
                                        firas_data_t *data)
{
  if (s->num_objects == 0) return FIRAS_OK;
  if (firas_fk(model, data, s->q0) != FIRAS_OK)
    return fail(c, "initial.q", "expected a configuration the kinematics "
                "accept, got a failure of firas_fk");
  for (int i = 0; i < s->num_joints; i++) {
    const firas_joint_spec_t *j = &s->joints[i];
    const double *t = j->tip;
    double L = sqrt(t[0] * t[0] + t[1] * t[1] + t[2] * t[2]);
    int n = (int)ceil(L / (j->radius / 8));
    if (n > CAPSULE_SAMPLES_MAX) n = CAPSULE_SAMPLES_MAX;
    /* the deepest point of the link, so the message says how far in */
    double worst = INFINITY, at[3] = {0, 0, 0};
    int worst_obj = 0;
    for (int k = 0; k <= n; k++) {
      double u = n > 0 ? (double)k / n : 0.0;
      double pl[3] = {u * t[0], u * t[1], u * t[2]}, pw[3];
      int which = 0;
      firas_point_position(model, data, i, pl, pw);
      double d = clearance(s, objs, pw, j->radius, &which);
      if (!(d >= worst)) {
        worst = d;
        worst_obj = which;
        memcpy(at, pw, sizeof at);
      }
    }
    if (!(worst > 0))
      return fail(c, "initial.q", "expected a start configuration clear of "
                  "every object, got link %d (joint \"%s\") %.4g m into "
                  "object \"%s\" at [%.4g, %.4g, %.4g]", i, j->name, -worst,
                  s->objects[worst_obj].name, at[0], at[1], at[2]);
  }
  for (int k = 0; k < s->num_psps; k++) {
    const firas_psp_spec_t *psp = &s->psps[k];
    double pw[3];
    int which = 0;
    firas_point_position(model, data, psp->link, psp->point, pw);
    double d = clearance(s, objs, pw, psp->radius, &which);
    if (!(d > 0))
      return fail(c, "initial.q", "expected a start configuration clear of "
                  "every object, got PSP %d on link %d (joint \"%s\") %.4g m "
                  "into object \"%s\" at [%.4g, %.4g, %.4g]", k, psp->link,
                  s->joints[psp->link].name, -d, s->objects[which].name, pw[0],
                  pw[1], pw[2]);
  }
  return FIRAS_OK;
}

static firas_status_t check_geometry(const ctx_t *c, const firas_scenario_t *s)
{
  if (s->num_objects == 0) return FIRAS_OK;
  firas_object_t *objs = calloc((size_t)s->num_objects, sizeof *objs);
  firas_model_t *model = NULL;
  firas_data_t *data = NULL;
  firas_status_t st = FIRAS_OK;
  if (objs == NULL) {
    st = fail(c, "objects", "expected objects that fit in memory, got an "
              "allocation failure");
    goto done;
  }
  for (int i = 0; i < s->num_objects && st == FIRAS_OK; i++) {
    const firas_object_spec_t *spec = &s->objects[i];
    char p[PATH_LEN];
    firas_primitive_t tmp;
    /* name the primitive a world function refuses, if it is one */
    for (int k = 0; k < spec->num_primitives && st == FIRAS_OK; k++)
      if (firas_primitive_init(&spec->primitives[k], &tmp) != FIRAS_OK) {
        prim_path(p, i, 0, k);
        st = fail(c, p, "expected a primitive the world model accepts, got "
                  "one firas_primitive_init refuses");
      }
    for (int k = 0; k < spec->num_voids && st == FIRAS_OK; k++)
      if (firas_primitive_init(&spec->voids[k], &tmp) != FIRAS_OK) {
        prim_path(p, i, 1, k);
        st = fail(c, p, "expected a void the world model accepts, got one "
                  "firas_primitive_init refuses");
      }
    if (st == FIRAS_OK && firas_object_init(spec, &objs[i]) != FIRAS_OK) {
      mark_truncated(p, snprintf(p, PATH_LEN, "objects[%d]", i));
      st = fail(c, p, "expected an object the world model accepts, got one "
                "firas_object_init refuses");
    }
  }
  if (st == FIRAS_OK) st = check_voids(c, s, objs);
  if (st != FIRAS_OK) goto done;
  if (firas_model_create(s, &model) != FIRAS_OK ||
      firas_data_create(model, &data) != FIRAS_OK) {
    st = fail(c, "arm", "expected an arm the kinematics accept, got a failure "
              "of firas_model_create");
    goto done;
  }
  st = check_start_clear(c, s, objs, model, data);
done:
  firas_data_destroy(data);
  firas_model_destroy(model);
  free(objs);
  return st;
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
    return fail(c, path, "expected an object (an operation), got %s", GOT(obj));
  TRY(get_string(c, obj, path, "op", op_what, &it, p));
  if (strcmp(it->valuestring, "move") != 0)
    return fail(c, p, "expected %s, got %s", op_what, GOT(it));
  op->op = FIRAS_OP_MOVE;
  TRY(check_keys(c, obj, path, move_keys));
  TRY(get_vector(c, obj, path, "goal", 3, ANY, op->goal));
  TRY(get_number(c, obj, path, "tolerance", POSITIVE, NULL, NULL,
                 &op->tolerance));
  TRY(get_number(c, obj, path, "timeout", POSITIVE, NULL, NULL,
                 &op->timeout_s));
  return get_number(c, obj, path, "rest_speed", POSITIVE, NULL, &rest,
                    &op->rest_speed);
}

static firas_status_t parse_plan(const ctx_t *c, const cJSON *root,
                                 firas_scenario_t *s)
{
  const cJSON *plan;
  char p[PATH_LEN], what[64];
  GOT_BUF;
  snprintf(what, sizeof what, "an array of 1 to %d operations", FIRAS_MAX_PLAN);
  TRY(member(c, root, "", "plan", what, 1, &plan, p));
  int n = cJSON_IsArray(plan) ? cJSON_GetArraySize(plan) : 0;
  if (n < 1 || n > FIRAS_MAX_PLAN)
    return fail(c, p, "expected %s, got %s", what, GOT(plan));
  s->num_ops = n;
  int i = 0;
  const cJSON *e;
  cJSON_ArrayForEach(e, plan) {
    char ep[PATH_LEN];
    path_index(ep, p, i);
    TRY(parse_op(c, e, ep, &s->plan[i]));
    i++;
  }
  return FIRAS_OK;
}

static firas_status_t parse_sim(const ctx_t *c, const cJSON *root,
                                firas_sim_spec_t *sim)
{
  static const char *const keys[] = {"dt", "watchdog", NULL};
  const double watchdog = DEFAULT_WATCHDOG_S;
  const cJSON *o;
  char p[PATH_LEN];
  TRY(get_object(c, root, "", "sim", keys, &o, p));
  TRY(get_number(c, o, p, "dt", (range_t){0, MAX_DT_S, 1, 0}, NULL, NULL,
                 &sim->dt_s));
  return get_number(c, o, p, "watchdog", POSITIVE, NULL, &watchdog,
                    &sim->watchdog_s);
}

static firas_status_t parse_camera(const ctx_t *c, const cJSON *root,
                                   firas_camera_spec_t *cam)
{
  static const char *const keys[] = {"eye", "target", "fov", NULL};
  const double fov = 40.0;
  const cJSON *o;
  char p[PATH_LEN];
  if (!cJSON_GetObjectItemCaseSensitive(root, "camera"))
    return FIRAS_OK;
  TRY(get_object(c, root, "", "camera", keys, &o, p));
  TRY(get_vector(c, o, p, "eye", 3, ANY, cam->eye));
  TRY(get_vector(c, o, p, "target", 3, ANY, cam->target));
  TRY(get_number(c, o, p, "fov", (range_t){1, 170, 1, 1}, "degrees", &fov,
                 &cam->fov_deg));
  double d2 = 0;
  for (int k = 0; k < 3; k++)
    d2 += (cam->target[k] - cam->eye[k]) * (cam->target[k] - cam->eye[k]);
  if (d2 < 1e-12) {
    char tp[PATH_LEN];
    path_key(tp, p, "target");
    return fail(c, tp, "expected a point other than camera.eye, got the same point");
  }
  cam->given = 1;
  return FIRAS_OK;
}

static firas_status_t parse_root(const ctx_t *c, const cJSON *root,
                                 firas_scenario_t *s)
{
  static const char *const keys[] = {"name", "description", "gravity", "arm",
                                     "initial", "objects", "control", "psps",
                                     "plan", "sim", "camera", NULL};
  pending_t pend;
  GOT_BUF;
  if (!cJSON_IsObject(root))
    return fail(c, "(top level)", "expected an object, got %s", GOT(root));
  TRY(check_keys(c, root, "", keys));
  TRY(get_name(c, root, "", "name", s->name));
  const cJSON *desc = cJSON_GetObjectItemCaseSensitive(root, "description");
  if (desc != NULL && !cJSON_IsString(desc))
    return fail(c, "description", "expected a string, got %s", GOT(desc));
  TRY(get_vector(c, root, "", "gravity", 3, ANY, s->gravity));
  memset(&pend, 0, sizeof pend);
  TRY(parse_arm(c, root, s, &pend));
  TRY(parse_initial(c, root, s));
  TRY(parse_objects(c, root, s, &pend));
  TRY(parse_control(c, root, s, &pend));
  resolve_object_gains(s, &pend);
  TRY(parse_psps(c, root, s));
  TRY(parse_plan(c, root, s));
  TRY(parse_camera(c, root, &s->camera));
  TRY(parse_sim(c, root, &s->sim));
  /* last: needs the whole arm, the objects and the PSPs */
  return check_geometry(c, s);
}

/* ---- entry points -------------------------------------------------------- */

/* text[len] must be '\0'. */
static firas_status_t parse_text(const char *text, size_t len,
                                 const char *source, firas_scenario_t *out,
                                 char *err, size_t err_len)
{
  ctx_t c = {source != NULL ? source : "<string>", err, err_len};
  if (err != NULL && err_len > 0) err[0] = '\0';
  memset(out, 0, sizeof *out);

  const char *end = NULL;
  cJSON *root = cJSON_ParseWithLengthOpts(text, len + 1, &end, 1);
  if (root == NULL) {
    size_t off = end != NULL && end >= text ? (size_t)(end - text) : len;
    if (off > len) off = len;
    int line = 1, col = 1;
    for (size_t i = 0; i < off; i++) {
      if (text[i] == '\n') {
        line++;
        col = 1;
      } else {
        col++;
      }
    }
    char near[32];
    size_t k = 0;
    while (k < 24 && off + k < len && text[off + k] != '\n') k++;
    char raw[32];
    memcpy(raw, text + off, k);
    raw[k] = '\0';
    printable(near, sizeof near, raw, 24);
    char where[32];
    snprintf(where, sizeof where, ":%d:%d: ", line, col);
    if (off >= len || text[off] == '\0')
      return fail_at(&c, where, "expected valid JSON, got a syntax error "
                     "(unexpected end of input)");
    return fail_at(&c, where, "expected valid JSON, got a syntax error near "
                   "'%s'", near);
  }
  firas_status_t st = parse_root(&c, root, out);
  cJSON_Delete(root);
  if (st != FIRAS_OK) memset(out, 0, sizeof *out);
  return st;
}

firas_status_t firas_scenario_parse(const char *json, const char *source,
                                    firas_scenario_t *out, char *err,
                                    size_t err_len)
{
  if (json == NULL || out == NULL) {
    if (err != NULL && err_len > 0)
      snprintf(err, err_len, "firas_scenario_parse: NULL argument");
    return FIRAS_ERR_INVALID_ARG;
  }
  return parse_text(json, strlen(json), source, out, err, err_len);
}

/* Reads a whole file into a '\0'-terminated buffer. */
static firas_status_t read_all(const char *path, char **text, size_t *len,
                               char *err, size_t err_len)
{
  FILE *f = fopen(path, "rb");
  if (f == NULL) {
    if (err != NULL && err_len > 0)
      snprintf(err, err_len, "%s: cannot open: %s", path, strerror(errno));
    return FIRAS_ERR_IO;
  }
  size_t cap = 4096, n = 0;
  char *buf = malloc(cap);
  firas_status_t st = buf != NULL ? FIRAS_OK : FIRAS_ERR_NOMEM;
  while (st == FIRAS_OK) {
    if (n + 1 >= cap) {
      char *bigger = realloc(buf, cap * 2);
      if (bigger == NULL) {
        st = FIRAS_ERR_NOMEM;
        break;
      }
      buf = bigger;
      cap *= 2;
    }
    size_t got = fread(buf + n, 1, cap - n - 1, f);
    n += got;
    if (got == 0) {
      if (ferror(f)) {
        if (err != NULL && err_len > 0)
          snprintf(err, err_len, "%s: cannot read: %s", path, strerror(errno));
        st = FIRAS_ERR_IO;
      }
      break;
    }
  }
  fclose(f);
  if (st == FIRAS_ERR_NOMEM && err != NULL && err_len > 0)
    snprintf(err, err_len, "%s: cannot read: out of memory", path);
  if (st != FIRAS_OK) {
    free(buf);
    return st;
  }
  buf[n] = '\0';
  *text = buf;
  *len = n;
  return FIRAS_OK;
}

firas_status_t firas_scenario_load(const char *path, firas_scenario_t *out,
                                   char *err, size_t err_len)
{
  if (path == NULL || out == NULL) {
    if (err != NULL && err_len > 0)
      snprintf(err, err_len, "firas_scenario_load: NULL argument");
    return FIRAS_ERR_INVALID_ARG;
  }
  memset(out, 0, sizeof *out);
  char *text = NULL;
  size_t len = 0;
  TRY(read_all(path, &text, &len, err, err_len));
  firas_status_t st;
  const char *nul = memchr(text, '\0', len);
  if (nul != NULL) {
    ctx_t c = {path, err, err_len};
    st = fail_at(&c, "", ": expected a text file, got a NUL byte at offset %zu",
                 (size_t)(nul - text));
  } else {
    st = parse_text(text, len, path, out, err, err_len);
  }
  free(text);
  return st;
}
