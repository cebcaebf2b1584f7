/* The field of forces: built from a scenario, checked once (field.h). */
#include "firas/field.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

firas_status_t firas_field_from_scenario(const firas_scenario_t *sc,
                                         firas_field_t *out)
{
  if (!sc || !out || sc->num_objects < 0 || sc->num_objects > FIRAS_MAX_OBJECTS ||
      sc->num_psps < 0 || sc->num_psps > FIRAS_MAX_PSPS)
    return FIRAS_ERR_INVALID_ARG;
  memset(out, 0, sizeof *out);
  out->potential = sc->control.potential;
  memcpy(out->objects, sc->objects, sizeof(sc->objects[0]) * sc->num_objects);
  out->num_objects = sc->num_objects;
  for (int i = 0; i < sc->num_objects; i++)
    out->object_id[i] = i;
  memcpy(out->psps, sc->psps, sizeof(sc->psps[0]) * sc->num_psps);
  out->num_psps = sc->num_psps;
  out->approach_speed = sc->control.approach_speed;
  out->eta_q = sc->control.eta_q;
  memcpy(out->rho_q, sc->control.rho_q, sizeof out->rho_q);
  return FIRAS_OK;
}

/* Writes the reason (if wanted) and returns st. */
static firas_status_t fail(firas_status_t st, char *why, size_t len,
                           const char *fmt, ...)
{
  if (why && len > 0) {
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(why, len, fmt, ap);
    va_end(ap);
  }
  return st;
}

static int pos_finite(double v) { return isfinite(v) && v > 0; }

static int finite3(const double v[3])
{
  return isfinite(v[0]) && isfinite(v[1]) && isfinite(v[2]);
}

static const char *const prim_names[] = {"box",       "cylinder",  "cone",
                                         "sphere",    "ellipsoid", "superquadric"};

/* One primitive or void; path names it. Every fault is INVALID_ARG (as
 * firas_object_init says of a bad shape). */
static firas_status_t check_prim(const firas_prim_spec_t *p, const char *path,
                                 char *why, size_t len)
{
  const firas_status_t bad = FIRAS_ERR_INVALID_ARG;
  if ((int)p->type < FIRAS_PRIM_BOX || (int)p->type > FIRAS_PRIM_SUPERQUADRIC)
    return fail(bad, why, len, "%s.type %d, expected 0..%d", path, (int)p->type,
                FIRAS_PRIM_SUPERQUADRIC);
  if (!finite3(p->pose.xyz) || !finite3(p->pose.rpy))
    return fail(bad, why, len, "%s: xyz or rpy not finite", path);
  for (int i = 0; i < 3; i++)
    if (!pos_finite(p->size[i]))
      return fail(bad, why, len, "%s.size[%d] = %g, expected finite > 0 (%s)",
                  path, i, p->size[i], prim_names[p->type]);
  const int sq = p->type == FIRAS_PRIM_SUPERQUADRIC;
  for (int i = 0; i < 3; i++)
    if (!isfinite(p->exponents[i]) || (sq && p->exponents[i] < 2.0))
      return fail(bad, why, len, "%s.exponents[%d] = %g, expected finite%s", path,
                  i, p->exponents[i], sq ? " >= 2 (superquadric)" : "");
  return FIRAS_OK;
}

static firas_status_t check_object(const firas_object_spec_t *o, int i,
                                   char *why, size_t len)
{
  if (o->num_primitives < 1 || o->num_primitives > FIRAS_MAX_OBJECT_PRIMS)
    return fail(FIRAS_ERR_INVALID_ARG, why, len,
                "objects[%d].num_primitives %d, expected 1..%d", i,
                o->num_primitives, FIRAS_MAX_OBJECT_PRIMS);
  if (o->num_voids < 0 || o->num_voids > FIRAS_MAX_OBJECT_PRIMS)
    return fail(FIRAS_ERR_INVALID_ARG, why, len,
                "objects[%d].num_voids %d, expected 0..%d", i, o->num_voids,
                FIRAS_MAX_OBJECT_PRIMS);
  if (!pos_finite(o->eta) || !pos_finite(o->influence))
    return fail(isnan(o->eta) || isnan(o->influence) ? FIRAS_ERR_NONFINITE
                                                     : FIRAS_ERR_INVALID_ARG,
                why, len, "objects[%d]: eta %g influence %g, expected finite > 0",
                i, o->eta, o->influence);
  char path[64];
  for (int j = 0; j < o->num_primitives + o->num_voids; j++) {
    const int v = j >= o->num_primitives, k = v ? j - o->num_primitives : j;
    snprintf(path, sizeof path, "objects[%d].%s[%d]", i, v ? "voids" : "primitives",
             k);
    firas_status_t st =
        check_prim(v ? &o->voids[k] : &o->primitives[k], path, why, len);
    if (st != FIRAS_OK)
      return st;
  }
  return FIRAS_OK;
}

firas_status_t firas_field_check_psps(const firas_psp_spec_t *psps, int num_psps,
                                      int num_joints, char *why, size_t len)
{
  if (num_psps < 0 || num_psps > FIRAS_MAX_PSPS || (num_psps > 0 && !psps))
    return fail(FIRAS_ERR_INVALID_ARG, why, len, "num_psps %d, expected 0..%d",
                num_psps, FIRAS_MAX_PSPS);
  for (int k = 0; k < num_psps; k++) {
    const firas_psp_spec_t *p = &psps[k];
    if (p->link < 0 || p->link >= num_joints)
      return fail(FIRAS_ERR_INVALID_ARG, why, len, "psps[%d].link %d, expected 0..%d",
                  k, p->link, num_joints - 1);
    if (!finite3(p->point) || !isfinite(p->radius) || p->radius < 0)
      return fail(finite3(p->point) && isfinite(p->radius) ? FIRAS_ERR_INVALID_ARG
                                                           : FIRAS_ERR_NONFINITE,
                  why, len,
                  "psps[%d]: point [%g %g %g] radius %g, expected finite, radius >= 0",
                  k, p->point[0], p->point[1], p->point[2], p->radius);
  }
  return FIRAS_OK;
}

firas_status_t firas_field_check_rho_q(const double *rho_q, int n, char *why,
                                       size_t len)
{
  if (!rho_q)
    return fail(FIRAS_ERR_INVALID_ARG, why, len, "no rho_q");
  for (int j = 0; j < n; j++)
    if (!pos_finite(rho_q[j]))
      return fail(isnan(rho_q[j]) ? FIRAS_ERR_NONFINITE : FIRAS_ERR_INVALID_ARG, why,
                  len, "rho_q[%d] = %g, expected finite > 0", j, rho_q[j]);
  return FIRAS_OK;
}

/* The field's scalars: potential, counts, approach speed, joint barriers. */
static firas_status_t check_scalars(const firas_field_t *f, int n, char *why,
                                    size_t len)
{
  if (f->potential != FIRAS_POTENTIAL_PAPER && f->potential != FIRAS_POTENTIAL_DISTANCE)
    return fail(FIRAS_ERR_INVALID_ARG, why, len,
                "potential %d, expected 0 (paper) or 1 (distance)", (int)f->potential);
  if (f->num_objects < 0 || f->num_objects > FIRAS_MAX_OBJECTS)
    return fail(FIRAS_ERR_INVALID_ARG, why, len, "num_objects %d, expected 0..%d",
                f->num_objects, FIRAS_MAX_OBJECTS);
  if (f->num_psps < 0 || f->num_psps > FIRAS_MAX_PSPS)
    return fail(FIRAS_ERR_INVALID_ARG, why, len, "num_psps %d, expected 0..%d",
                f->num_psps, FIRAS_MAX_PSPS);
  if (!(f->approach_speed > 0))
    return fail(isnan(f->approach_speed) ? FIRAS_ERR_NONFINITE : FIRAS_ERR_INVALID_ARG,
                why, len, "approach_speed %g, expected > 0 (m/s; inf: no bound)",
                f->approach_speed);
  if (!isfinite(f->eta_q) || f->eta_q < 0)
    return fail(isfinite(f->eta_q) ? FIRAS_ERR_INVALID_ARG : FIRAS_ERR_NONFINITE, why,
                len, "eta_q %g, expected finite >= 0", f->eta_q);
  for (int i = 0; i < f->num_objects; i++)
    if (f->object_id[i] < -1 || f->object_id[i] >= FIRAS_MAX_OBJECTS)
      return fail(FIRAS_ERR_INVALID_ARG, why, len, "object_id[%d] %d, expected -1..%d", i,
                  f->object_id[i], FIRAS_MAX_OBJECTS - 1);
  return f->eta_q > 0 ? firas_field_check_rho_q(f->rho_q, n, why, len) : FIRAS_OK;
}

firas_status_t firas_field_check(const firas_field_t *f, int num_joints,
                                 char *why, size_t len)
{
  if (!f)
    return fail(FIRAS_ERR_INVALID_ARG, why, len, "no field");
  if (num_joints < 1 || num_joints > FIRAS_MAX_JOINTS)
    return fail(FIRAS_ERR_INVALID_ARG, why, len, "num_joints %d, expected 1..%d",
                num_joints, FIRAS_MAX_JOINTS);
  firas_status_t st = check_scalars(f, num_joints, why, len);
  if (st == FIRAS_OK)
    st = firas_field_check_psps(f->psps, f->num_psps, num_joints, why, len);
  for (int i = 0; st == FIRAS_OK && i < f->num_objects; i++)
    st = check_object(&f->objects[i], i, why, len);
  return st;
}
