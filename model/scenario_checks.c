/*
 * The scenario's geometry, checked once everything is parsed: every void
 * cuts into its object's primitives (it may open through their surface)
 * without swallowing one whole, and the start pose is clear of every
 * object (link capsules and PSP spheres).
 */
#include "scenario_internal.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "firas/model.h"
#include "firas/world.h"

#define VOID_MESH_RESOLUTION 32 /* segments around, for the void check */
/* m: the resolution for a PSP of radius 0 (a point: any value serves, its
 * axis has length 0) */
#define POINT_SPACING_M 1e-3
/* m: a void must cut deeper than this into its primitives, and a primitive
 * reach farther than this out of a void */
#define VOID_TOLERANCE 1e-7

/* ---- geometry: voids cut into their objects, the start pose clear ------- */

static void prim_path(char out[PATH_LEN], int object, int is_void, int k)
{
  scn_mark_truncated(out, snprintf(out, PATH_LEN, "objects[%d].%s[%d]", object,
                                   is_void ? "voids" : "primitives", k));
}

/* Signed distance (m) of x from the union of the object's primitives. */
static double prims_distance(const firas_object_t *ob, const double x[3])
{
  double d = INFINITY;
  for (int m = 0; m < ob->num_primitives; m++)
    d = fmin(d, firas_primitive_distance(&ob->primitives[m], x, NULL));
  return d;
}

/* The deepest of the primitive's mesh vertices and centre in the void
 * (the smallest void distance, m; < 0: inside it). */
static double deepest_in(const firas_primitive_t *vd, const firas_primitive_t *pr,
                         const firas_mesh_t *mesh)
{
  double worst = firas_primitive_distance(vd, pr->p, NULL);
  for (int k = 0; k < mesh->num_vertices; k++)
    worst = fmin(worst, firas_primitive_distance(vd, &mesh->vertices[3 * k], NULL));
  return worst;
}

/* The farthest of the primitive's mesh vertices from the void (the largest
 * void distance, m; <= 0: the primitive lies inside it). */
static double farthest_from(const firas_primitive_t *vd, const firas_mesh_t *mesh)
{
  double far = -INFINITY;
  for (int k = 0; k < mesh->num_vertices; k++)
    far = fmax(far, firas_primitive_distance(vd, &mesh->vertices[3 * k], NULL));
  return far;
}

/*
 * Void v of object i against the primitives: it must cut into them (some
 * point of its surface mesh or its centre strictly inside a primitive, or
 * a primitive's mesh vertex or centre strictly inside the void): a void
 * apart from the material carves nothing (a misplaced void, in which the
 * strategic level would still stage a goal); and it must not swallow a
 * whole primitive (every vertex
 * of that primitive's mesh inside or on the void: a convex void then holds
 * the primitive's hull), which would leave material that does not exist.
 * A void may open through the primitives' surface: its part outside them
 * is the object's opening (an open box).
 */
static firas_status_t check_void(const ctx_t *c, const firas_scenario_t *s,
                                 const firas_object_t *ob, int i, int v)
{
  char p[PATH_LEN];
  prim_path(p, i, 1, v);
  const firas_primitive_t *vd = &ob->voids[v];
  firas_mesh_t mesh = {0, NULL, 0, NULL};
  firas_status_t st = firas_primitive_mesh(vd, VOID_MESH_RESOLUTION, &mesh);
  if (st != FIRAS_OK)
    return scn_fail(c, p, "expected a void whose surface can be meshed, got "
                    "status %d from firas_primitive_mesh", (int)st);
  double deep = prims_distance(ob, vd->p);
  for (int k = 0; k < mesh.num_vertices; k++)
    deep = fmin(deep, prims_distance(ob, &mesh.vertices[3 * k]));
  firas_mesh_free(&mesh);
  for (int m = 0; m < ob->num_primitives; m++) {
    const firas_primitive_t *pr = &ob->primitives[m];
    if ((st = firas_primitive_mesh(pr, VOID_MESH_RESOLUTION, &mesh)) != FIRAS_OK)
      return scn_fail(c, p, "expected primitives whose surface can be meshed, "
                      "got status %d from firas_primitive_mesh", (int)st);
    deep = fmin(deep, deepest_in(vd, pr, &mesh));
    double far = farthest_from(vd, &mesh);
    firas_mesh_free(&mesh);
    if (!(far > VOID_TOLERANCE))
      return scn_fail(c, p, "expected a void that leaves material of object "
                      "\"%s\", got one holding its whole primitive %d",
                      s->objects[i].name, m);
  }
  if (!(deep < -VOID_TOLERANCE))
    return scn_fail(c, p, "expected a void that cuts into object \"%s\"'s "
                    "primitives, got one %.4g m clear of them",
                    s->objects[i].name, deep);
  return FIRAS_OK;
}

static firas_status_t check_voids(const ctx_t *c, const firas_scenario_t *s,
                                  const firas_object_t *objs)
{
  firas_status_t st = FIRAS_OK;
  for (int i = 0; i < s->num_objects && st == FIRAS_OK; i++)
    for (int v = 0; v < objs[i].num_voids && st == FIRAS_OK; v++)
      st = check_void(c, s, &objs[i], i, v);
  return st;
}

/* Clearance (m) of one capsule (or sphere: a == b) from every object, by
 * the model's one capsule-object clearance, resolved to a radius / 8 along
 * the axis; *which and at[] receive the object and the point. */
static double clearance(const firas_scenario_t *s, const firas_object_t *objs,
                        const double a[3], const double b[3], double r,
                        int *which, double at[3])
{
  firas_capsule_t cap = {{a[0], a[1], a[2]}, {b[0], b[1], b[2]}, r};
  firas_clearance_t res;
  double spacing = r > 0 ? r / 8 : POINT_SPACING_M;
  firas_capsules_clearance(&cap, 1, objs, s->num_objects, spacing, &res);
  *which = res.object >= 0 ? res.object : 0;
  memcpy(at, res.point, 3 * sizeof *at);
  return res.distance;
}

/*
 * At q0, every link capsule ([start, tip] swept by its radius) and every
 * PSP sphere must keep a positive clearance from every object.
 */
static firas_status_t check_start_clear(const ctx_t *c,
                                        const firas_scenario_t *s,
                                        const firas_object_t *objs,
                                        firas_model_t *model,
                                        firas_data_t *data)
{
  if (s->num_objects == 0) return FIRAS_OK;
  if (firas_fk(model, data, s->q0) != FIRAS_OK)
    return scn_fail(c, "initial.q", "expected a configuration the kinematics "
                    "accept, got a failure of firas_fk");
  for (int i = 0; i < s->num_joints; i++) {
    const firas_joint_spec_t *j = &s->joints[i];
    double a[3], b[3], at[3];
    int which;
    firas_point_position(model, data, i, j->start, a);
    firas_point_position(model, data, i, j->tip, b);
    /* the deepest point of the link, so the message says how far in */
    double worst = clearance(s, objs, a, b, j->radius, &which, at);
    if (!(worst > 0))
      return scn_fail(c, "initial.q", "expected a start configuration clear of "
                      "every object, got link %d (joint \"%s\") %.4g m into "
                      "object \"%s\" at [%.4g, %.4g, %.4g]", i, j->name, -worst,
                      s->objects[which].name, at[0], at[1], at[2]);
  }
  for (int k = 0; k < s->num_psps; k++) {
    const firas_psp_spec_t *psp = &s->psps[k];
    double pw[3], at[3];
    int which;
    firas_point_position(model, data, psp->link, psp->point, pw);
    double d = clearance(s, objs, pw, pw, psp->radius, &which, at);
    if (!(d > 0))
      return scn_fail(c, "initial.q", "expected a start configuration clear of "
                      "every object, got PSP %d on link %d (joint \"%s\") %.4g "
                      "m into object \"%s\" at [%.4g, %.4g, %.4g]", k,
                      psp->link, s->joints[psp->link].name, -d,
                      s->objects[which].name, pw[0], pw[1], pw[2]);
  }
  return FIRAS_OK;
}

firas_status_t scn_check_geometry(const ctx_t *c, const firas_scenario_t *s)
{
  if (s->num_objects == 0) return FIRAS_OK;
  firas_object_t *objs = calloc((size_t)s->num_objects, sizeof *objs);
  firas_model_t *model = NULL;
  firas_data_t *data = NULL;
  firas_status_t st = FIRAS_OK;
  if (objs == NULL) {
    st = scn_fail(c, "objects", "expected objects that fit in memory, got an "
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
        st = scn_fail(c, p, "expected a primitive the world model accepts, got "
                      "one firas_primitive_init refuses");
      }
    for (int k = 0; k < spec->num_voids && st == FIRAS_OK; k++)
      if (firas_primitive_init(&spec->voids[k], &tmp) != FIRAS_OK) {
        prim_path(p, i, 1, k);
        st = scn_fail(c, p, "expected a void the world model accepts, got one "
                      "firas_primitive_init refuses");
      }
    if (st == FIRAS_OK && firas_object_init(spec, &objs[i]) != FIRAS_OK) {
      scn_mark_truncated(p, snprintf(p, PATH_LEN, "objects[%d]", i));
      st = scn_fail(c, p, "expected an object the world model accepts, got one "
                    "firas_object_init refuses");
    }
  }
  if (st == FIRAS_OK) st = check_voids(c, s, objs);
  if (st != FIRAS_OK) goto done;
  if (firas_model_create(s, &model) != FIRAS_OK ||
      firas_data_create(model, &data) != FIRAS_OK) {
    st = scn_fail(c, "arm", "expected an arm the kinematics accept, got a "
                  "failure of firas_model_create");
    goto done;
  }
  st = check_start_clear(c, s, objs, model, data);
done:
  firas_data_destroy(data);
  firas_model_destroy(model);
  free(objs);
  return st;
}
