/*
 * Scenario sections "objects" (obstacles: primitives, voids, gains, contact
 * mode) and "psps" (given, or placed by firas_psps_auto).
 */
#include "scenario_internal.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "firas/world.h"

#define MAX_EXPONENT 100.0 /* superquadric exponents in [2, 100] */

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
  const range_t size_range = {0.0, FIRAS_MAX_PRIM_SIZE, 1, 0};
  GOT_BUF;
  if (!cJSON_IsObject(obj))
    return scn_fail(c, path, "expected an object (a primitive), got %s",
                    GOT(obj));
  TRY(scn_check_keys(c, obj, path, keys));
  int type;
  TRY(scn_get_choice(c, obj, path, "type", prim_types, -1, &type));
  pr->type = (firas_prim_type_t)type;
  TRY(scn_get_vector(c, obj, path, "xyz", 3, ANY, pr->pose.xyz));
  const cJSON *it;
  char p[PATH_LEN];
  TRY(scn_member(c, obj, path, "rpy", "", 0, &it, p));
  if (it != NULL) TRY(scn_to_vector(c, it, p, 3, ANY, pr->pose.rpy));

  char want[160], arr_what[96];
  int n = prim_size_len[type];
  scn_array_text(n, size_range, arr_what, sizeof arr_what);
  snprintf(want, sizeof want, "%s for a %s: %s", prim_size_what[type],
           prim_types[type], arr_what);
  int given;
  TRY(scn_get_array(c, obj, path, "size", want, n, n, 1, &it, p, &given));
  TRY(scn_to_vector(c, it, p, n, size_range, pr->size));
  if (pr->type == FIRAS_PRIM_SPHERE) pr->size[1] = pr->size[2] = pr->size[0];
  /* cylinder, cone: the third entry repeats the radius so all are > 0 */
  if (n == 2) pr->size[2] = pr->size[0];

  int sq = pr->type == FIRAS_PRIM_SUPERQUADRIC;
  TRY(scn_member(c, obj, path, "exponents",
                 scn_array_text(3, exp_range, want, sizeof want), sq, &it, p));
  if (it != NULL && !sq)
    return scn_fail(c, p, "expected no exponents for a %s (only a superquadric "
                    "has them), got %s", prim_types[type], GOT(it));
  if (sq) TRY(scn_to_vector(c, it, p, 3, exp_range, pr->exponents));
  return FIRAS_OK;
}

/* obj[key]: an array of lo..FIRAS_MAX_OBJECT_PRIMS primitives. */
static firas_status_t parse_prim_list(const ctx_t *c, const cJSON *obj,
                                      const char *path, const char *key, int lo,
                                      firas_prim_spec_t *out, int *num)
{
  char what[96], p[PATH_LEN];
  const cJSON *arr;
  int n;
  snprintf(what, sizeof what, "an array of %d to %d %s", lo,
           FIRAS_MAX_OBJECT_PRIMS, lo ? "primitives" : "voids (primitives)");
  *num = 0;
  TRY(scn_get_array(c, obj, path, key, what, lo, FIRAS_MAX_OBJECT_PRIMS, lo > 0,
                    &arr, p, &n));
  if (arr == NULL) return FIRAS_OK;
  for (scn_elem_t it = SCN_ELEMS; scn_next(&it, arr, p);)
    TRY(parse_primitive(c, it.e, it.path, &out[it.i]));
  *num = n;
  return FIRAS_OK;
}

/* ---- motion and presence ------------------------------------------------ */

static firas_status_t parse_waypoints(const ctx_t *c, const cJSON *mo,
                                      const char *path, firas_motion_spec_t *m)
{
  static const char *const keys[] = {"t", "xyz", NULL};
  char what[96], p[PATH_LEN];
  const cJSON *arr;
  GOT_BUF;
  snprintf(what, sizeof what, "an array of 1 to %d waypoints {\"t\": s, "
           "\"xyz\": displacement}", FIRAS_MAX_WAYPOINTS);
  TRY(scn_get_array(c, mo, path, "waypoints", what, 1, FIRAS_MAX_WAYPOINTS, 1,
                    &arr, p, &m->num_waypoints));
  for (scn_elem_t it = SCN_ELEMS; scn_next(&it, arr, p);) {
    if (!cJSON_IsObject(it.e))
      return scn_fail(c, it.path, "expected an object (a waypoint), got %s",
                      GOT(it.e));
    TRY(scn_check_keys(c, it.e, it.path, keys));
    const range_t after = {it.i ? m->waypoint_t[it.i - 1] : 0.0, INFINITY,
                           it.i > 0, 0};
    TRY(scn_get_number(c, it.e, it.path, "t", after,
                       it.i ? "(waypoint times strictly increase)" : NULL, NULL,
                       &m->waypoint_t[it.i]));
    TRY(scn_get_vector(c, it.e, it.path, "xyz", 3, ANY, m->waypoint_d[it.i]));
  }
  return FIRAS_OK;
}

/* objects[i].motion: a rigid translation of the object's scenario geometry. */
static firas_status_t parse_motion(const ctx_t *c, const cJSON *ob,
                                   const char *path, firas_motion_spec_t *m)
{
  static const char *const keys[] = {"type", "velocity", "start", "duration",
                                     "axis", "amplitude", "period", "phase",
                                     "waypoints", NULL};
  static const char *const kinds[] = {"linear", "periodic", "waypoints", NULL};
  static const char *const used[][5] = {
      {"velocity", "start", "duration", NULL},
      {"axis", "amplitude", "period", "phase", NULL},
      {"waypoints", NULL}};
  const double zero = 0.0, forever = INFINITY;
  const range_t duration = {0.0, INFINITY, 1, 0};
  char p[PATH_LEN];
  const cJSON *mo;
  TRY(scn_member(c, ob, path, "motion", "", 0, &mo, p));
  if (mo == NULL) return FIRAS_OK;
  GOT_BUF;
  if (!cJSON_IsObject(mo))
    return scn_fail(c, p, "expected an object (a motion), got %s", GOT(mo));
  TRY(scn_check_keys(c, mo, p, keys));
  int kind;
  TRY(scn_get_choice(c, mo, p, "type", kinds, -1, &kind));
  for (const cJSON *e = mo->child; e; e = e->next) { /* keys of another type */
    int ok = !strcmp(e->string, "type") || e->string[0] == '_';
    for (int k = 0; used[kind][k]; k++) ok |= !strcmp(e->string, used[kind][k]);
    if (!ok) {
      char q[PATH_LEN];
      scn_path_key(q, p, e->string);
      return scn_fail(c, q, "expected no %s for a %s motion", e->string,
                      kinds[kind]);
    }
  }
  m->kind = (firas_motion_kind_t)(kind + 1);
  if (m->kind == FIRAS_MOTION_LINEAR) {
    TRY(scn_get_vector(c, mo, p, "velocity", 3, ANY, m->velocity));
    TRY(scn_get_number(c, mo, p, "start", NONNEGATIVE, NULL, &zero, &m->start_s));
    TRY(scn_get_number(c, mo, p, "duration", duration, NULL, &forever,
                       &m->duration_s));
  } else if (m->kind == FIRAS_MOTION_PERIODIC) {
    TRY(scn_get_vector(c, mo, p, "axis", 3, ANY, m->axis));
    const double len = sqrt(m->axis[0] * m->axis[0] + m->axis[1] * m->axis[1] +
                            m->axis[2] * m->axis[2]);
    if (!(len > 1e-9)) {
      char q[PATH_LEN];
      scn_path_key(q, p, "axis");
      return scn_fail(c, q, "expected a non-zero vector, got length %g", len);
    }
    for (int i = 0; i < 3; i++) m->axis[i] /= len;
    TRY(scn_get_number(c, mo, p, "amplitude", POSITIVE, NULL, NULL, &m->amplitude));
    TRY(scn_get_number(c, mo, p, "period", POSITIVE, NULL, NULL, &m->period_s));
    TRY(scn_get_number(c, mo, p, "phase", ANY, NULL, &zero, &m->phase));
  } else {
    TRY(parse_waypoints(c, mo, p, m));
  }
  return FIRAS_OK;
}

/* objects[i].appears_at / disappears_at, s of sim time. */
static firas_status_t parse_presence(const ctx_t *c, const cJSON *ob,
                                     const char *path, firas_object_spec_t *o)
{
  const double zero = 0.0, never = 0.0; /* scenario.h: 0 is never */
  TRY(scn_get_number(c, ob, path, "appears_at", NONNEGATIVE, NULL, &zero,
                     &o->appears_at));
  const range_t later = {o->appears_at, INFINITY, 1, 0};
  char note[64];
  snprintf(note, sizeof note, "(after appears_at = %g)", o->appears_at);
  return scn_get_number(c, ob, path, "disappears_at", later, note, &never,
                        &o->disappears_at);
}

static firas_status_t parse_object(const ctx_t *c, const cJSON *obj,
                                   const char *path, firas_object_spec_t *ob,
                                   int *eta_given, int *influence_given)
{
  static const char *const keys[] = {"name", "primitives", "voids", "eta",
                                     "influence", "contact", "motion",
                                     "appears_at", "disappears_at", NULL};
  static const char *const contacts[] = {"physical", "sensed", NULL};
  const double zero = 0.0;
  GOT_BUF;
  if (!cJSON_IsObject(obj))
    return scn_fail(c, path, "expected an object (an obstacle), got %s",
                    GOT(obj));
  TRY(scn_check_keys(c, obj, path, keys));
  TRY(scn_get_name(c, obj, path, "name", ob->name));
  TRY(parse_prim_list(c, obj, path, "primitives", 1, ob->primitives,
                      &ob->num_primitives));
  TRY(parse_prim_list(c, obj, path, "voids", 0, ob->voids, &ob->num_voids));
  /* 0 until parse_control's values fill them in */
  TRY(scn_get_number(c, obj, path, "eta", POSITIVE, NULL, &zero, &ob->eta));
  TRY(scn_get_number(c, obj, path, "influence", POSITIVE, NULL, &zero,
                     &ob->influence));
  *eta_given = ob->eta > 0;
  *influence_given = ob->influence > 0;
  int mode;
  TRY(scn_get_choice(c, obj, path, "contact", contacts, FIRAS_CONTACT_PHYSICAL,
                     &mode));
  ob->contact = (firas_contact_mode_t)mode;
  TRY(parse_motion(c, obj, path, &ob->motion));
  return parse_presence(c, obj, path, ob);
}

firas_status_t scn_parse_objects(const ctx_t *c, const cJSON *root,
                                 firas_scenario_t *s, pending_t *pend)
{
  char p[PATH_LEN], what[64];
  const cJSON *arr;
  int n;
  snprintf(what, sizeof what, "an array of 0 to %d objects", FIRAS_MAX_OBJECTS);
  s->num_objects = 0;
  TRY(scn_get_array(c, root, "", "objects", what, 0, FIRAS_MAX_OBJECTS, 0, &arr,
                    p, &n));
  if (arr == NULL) return FIRAS_OK;
  for (scn_elem_t it = SCN_ELEMS; scn_next(&it, arr, p);) {
    TRY(parse_object(c, it.e, it.path, &s->objects[it.i],
                     &pend->eta_given[it.i], &pend->influence_given[it.i]));
    TRY(scn_check_unique_name(c, s->objects[0].name, sizeof s->objects[0],
                              it.i, "object", it.path, p));
  }
  s->num_objects = n;
  return FIRAS_OK;
}

/* Objects without their own eta / influence take control's. */
void scn_resolve_object_gains(firas_scenario_t *s, const pending_t *pend)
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
    return scn_fail(c, path, "expected an object (a PSP), got %s", GOT(obj));
  TRY(scn_check_keys(c, obj, path, keys));
  snprintf(what, sizeof what, "a link index 0 to %d or the name of the joint "
           "that moves the link", s->num_joints - 1);
  TRY(scn_member(c, obj, path, "link", what, 1, &it, p));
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
    return scn_fail(c, p, "expected %s, got %s%s", what, GOT(it),
                    cJSON_IsString(it) ? " (no such joint)" : "");
  TRY(scn_get_vector(c, obj, path, "point", 3, ANY, psp->point));
  return scn_get_number(c, obj, path, "radius", NONNEGATIVE, NULL, NULL,
                        &psp->radius);
}

firas_status_t scn_parse_psps(const ctx_t *c, const cJSON *root,
                              firas_scenario_t *s)
{
  char p[PATH_LEN], what[64];
  const cJSON *arr;
  int n;
  snprintf(what, sizeof what, "an array of 1 to %d PSPs", FIRAS_MAX_PSPS);
  TRY(scn_get_array(c, root, "", "psps", what, 1, FIRAS_MAX_PSPS, 0, &arr, p,
                    &n));
  if (arr == NULL) {
    s->psps_given = 0;
    int needed = 0;
    firas_status_t st =
        firas_psps_auto(s, s->psps, FIRAS_MAX_PSPS, &needed);
    if (st == FIRAS_ERR_SIZE)
      return scn_fail(c, "arm.joints", "expected links that need at most %d "
                      "PSPs in all (automatic placement, no \"psps\" key), got "
                      "%d needed; give \"psps\" or thicker links",
                      FIRAS_MAX_PSPS, needed);
    if (st != FIRAS_OK)
      return scn_fail(c, "arm.joints", "expected links on which PSPs can be "
                      "placed, got status %d from firas_psps_auto", (int)st);
    s->num_psps = needed;
    return FIRAS_OK;
  }
  for (scn_elem_t it = SCN_ELEMS; scn_next(&it, arr, p);)
    TRY(parse_psp(c, it.e, it.path, s, &s->psps[it.i]));
  s->psps_given = 1;
  s->num_psps = n;
  return FIRAS_OK;
}
