/*
 * The scenario's geometry, checked once everything is parsed: every void
 * cuts into its object's primitives (it may open through their surface)
 * without swallowing one whole, and the start pose is clear of every
 * object (link capsules and PSP spheres). Then the plan: every point the
 * tool is sent to within the arm's reach and, when the tool point moves in
 * a plane, in that plane.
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
      /* name a primitive whose f0 search gave up, if it is one */
      for (int k = 0; k < spec->num_primitives && st == FIRAS_OK; k++) {
        firas_primitive_init(&spec->primitives[k], &tmp);
        if (firas_primitive_f0(&tmp, spec->influence) == 0.0) {
          prim_path(p, i, 0, k);
          st = scn_fail(c, p, "expected a shape whose influence level f0 the "
                        "world model can find, got one too elongated for its "
                        "search (it did not converge)");
        }
      }
      if (st == FIRAS_OK) {
        scn_mark_truncated(p, snprintf(p, PATH_LEN, "objects[%d]", i));
        st = scn_fail(c, p, "expected an object the world model accepts, got "
                      "one firas_object_init refuses");
      }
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

/* ---- reach: every point the plan sends the tool to ---------------------- */

/* m: a planar arm's tool point stays this close to its plane (rounding) */
#define PLANE_TOLERANCE_M 1e-6
/* Fractions of each joint's range where planarity is confirmed besides q0:
 * a spatial arm singular at q0 is not singular at all three. */
static const double PLANE_PROBES[] = {0.37, 0.71};

typedef struct {
  double first[3], reach; /* firas_arm_reach */
  int planar;             /* 1: the tool point moves in the plane below */
  double normal[3], on[3];/* its unit normal and a point of it (world, m) */
} reach_t;

static double dot3(const double a[3], const double b[3])
{
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

/* Is the tool point's plane at q the plane (normal, on)? */
static int same_plane(firas_model_t *model, firas_data_t *data,
                      const double *q, const reach_t *r)
{
  int planar = 0;
  double n[3], x[3];
  if (firas_fk(model, data, q) != FIRAS_OK ||
      firas_tool_plane(model, data, &planar, n) != FIRAS_OK ||
      firas_tool(model, data, x, NULL) != FIRAS_OK)
    return 0;
  const double d[3] = {x[0] - r->on[0], x[1] - r->on[1], x[2] - r->on[2]};
  return planar && fabs(dot3(n, r->normal)) > 1 - 1e-9 &&
         fabs(dot3(d, r->normal)) <= PLANE_TOLERANCE_M;
}

/* The plane the tool point moves in, if it moves in one: planar at q0 and
 * in the same plane at every probe configuration. */
static firas_status_t find_plane(const ctx_t *c, const firas_scenario_t *s,
                                 reach_t *r)
{
  firas_model_t *model = NULL;
  firas_data_t *data = NULL;
  r->planar = 0;
  if (firas_model_create(s, &model) != FIRAS_OK ||
      firas_data_create(model, &data) != FIRAS_OK) {
    firas_model_destroy(model);
    return scn_fail(c, "arm", "expected an arm the kinematics accept, got a "
                    "failure of firas_model_create");
  }
  if (firas_fk(model, data, s->q0) == FIRAS_OK &&
      firas_tool_plane(model, data, &r->planar, r->normal) == FIRAS_OK &&
      firas_tool(model, data, r->on, NULL) == FIRAS_OK) {
    for (size_t k = 0; r->planar && k < sizeof PLANE_PROBES / sizeof *PLANE_PROBES; k++) {
      double q[FIRAS_MAX_JOINTS];
      for (int i = 0; i < s->num_joints; i++)
        q[i] = s->joints[i].lower +
               PLANE_PROBES[k] * (s->joints[i].upper - s->joints[i].lower);
      r->planar = same_plane(model, data, q, r);
    }
  } else {
    r->planar = 0;
  }
  for (int i = 0; i < 3; i++)
    r->normal[i] += 0.0; /* -0 printed as 0 */
  firas_data_destroy(data);
  firas_model_destroy(model);
  return FIRAS_OK;
}

/* One point the tool is sent to (path: its JSON path; tol: the op's
 * tolerance for it, m). */
static firas_status_t check_point(const ctx_t *c, const reach_t *r,
                                  const char *path, const double p[3],
                                  double tol)
{
  const double d[3] = {p[0] - r->first[0], p[1] - r->first[1], p[2] - r->first[2]};
  const double dist = sqrt(dot3(d, d));
  if (dist - tol > r->reach)
    return scn_fail(c, path, "expected a point within the arm's reach (%.4g m "
                    "from its first joint at [%.4g, %.4g, %.4g], with the "
                    "op's tolerance %.4g m), got one %.4g m from that joint",
                    r->reach, r->first[0], r->first[1], r->first[2], tol, dist);
  if (!r->planar) return FIRAS_OK;
  const double e[3] = {p[0] - r->on[0], p[1] - r->on[1], p[2] - r->on[2]};
  const double off = fabs(dot3(e, r->normal));
  if (off > tol)
    return scn_fail(c, path, "expected a point in the plane the arm's tool "
                    "moves in (normal [%.4g, %.4g, %.4g] through [%.4g, %.4g, "
                    "%.4g]), within the op's tolerance %.4g m, got one %.4g m "
                    "off it", r->normal[0], r->normal[1], r->normal[2],
                    r->on[0], r->on[1], r->on[2], tol, off);
  return FIRAS_OK;
}

firas_status_t scn_check_reach(const ctx_t *c, const firas_scenario_t *s)
{
  reach_t r;
  if (firas_arm_reach(s, r.first, &r.reach) != FIRAS_OK)
    return scn_fail(c, "arm", "expected an arm with at least one joint, got "
                    "none");
  TRY(find_plane(c, s, &r));
  char p[PATH_LEN];
  for (int k = 0; k < s->num_ops; k++) {
    const firas_plan_op_t *op = &s->plan[k];
    for (int j = 0; j < op->num_path; j++) {
      scn_mark_truncated(p, snprintf(p, PATH_LEN, "plan[%d].points[%d].point", k, j));
      TRY(check_point(c, &r, p, op->path[j], op->path_tolerance[j]));
    }
    if (op->op != FIRAS_OP_PATH) {
      scn_mark_truncated(p, snprintf(p, PATH_LEN, "plan[%d].goal", k));
      TRY(check_point(c, &r, p, op->goal, op->tolerance));
    }
    for (int j = 0; j < op->num_via; j++) {
      scn_mark_truncated(p, snprintf(p, PATH_LEN, "plan[%d].via[%d].point", k, j));
      TRY(check_point(c, &r, p, op->via[j].point, op->tolerance));
    }
  }
  return FIRAS_OK;
}
