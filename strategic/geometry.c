/* The strategic level's view of the scene's geometry (geometry.h). */
#include "geometry.h"

#include "firas/motion.h"

#include <math.h>
#include <string.h>

#define MESH_RESOLUTION 32
#define CLEARANCE_SPACING_M 0.01
/* A void-surface vertex this far outside every primitive is in the opening. */
#define OPENING_GAP_M 1e-4

static double dot3(const double a[3], const double b[3])
{
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

/* Grows [lo, hi] by the vertices of the primitive's true surface mesh. */
static firas_status_t grow_box(const firas_primitive_t *p, double lo[3],
                               double hi[3])
{
  firas_mesh_t mesh;
  firas_status_t st = firas_primitive_mesh(p, MESH_RESOLUTION, &mesh);
  if (st != FIRAS_OK)
    return st;
  for (int v = 0; v < mesh.num_vertices; v++)
    for (int k = 0; k < 3; k++) {
      double x = mesh.vertices[3 * v + k];
      lo[k] = fmin(lo[k], x);
      hi[k] = fmax(hi[k], x);
    }
  firas_mesh_free(&mesh);
  return FIRAS_OK;
}

/* The opening of void j of object i: the void's surface points that lie
 * outside every primitive (not walled in by material). */
static firas_status_t find_opening(const firas_object_t *obj, int j,
                                   strat_opening_t *o)
{
  memset(o, 0, sizeof *o);
  const firas_primitive_t *vd = &obj->voids[j];
  firas_mesh_t mesh;
  firas_status_t st = firas_primitive_mesh(vd, MESH_RESOLUTION, &mesh);
  if (st != FIRAS_OK)
    return st;
  double sum[3] = {0, 0, 0}, vc[3] = {0, 0, 0};
  int n = 0;
  for (int v = 0; v < mesh.num_vertices; v++) {
    const double *x = &mesh.vertices[3 * v];
    for (int k = 0; k < 3; k++)
      vc[k] += x[k] / mesh.num_vertices;
    int outside = 1;
    for (int p = 0; p < obj->num_primitives && outside; p++)
      outside = firas_primitive_distance(&obj->primitives[p], x, NULL) >
                OPENING_GAP_M;
    if (outside) {
      for (int k = 0; k < 3; k++)
        sum[k] += x[k];
      n++;
    }
  }
  firas_mesh_free(&mesh);
  if (n == 0)
    return FIRAS_OK;
  double len = 0;
  for (int k = 0; k < 3; k++) {
    o->centre[k] = sum[k] / n;
    o->normal[k] = o->centre[k] - vc[k];
    len += o->normal[k] * o->normal[k];
  }
  len = sqrt(len);
  if (!(len > 1e-9))
    return FIRAS_OK; /* an opening all around: no one direction */
  for (int k = 0; k < 3; k++)
    o->normal[k] /= len;
  o->depth = len;
  o->found = 1;
  return FIRAS_OK;
}

static firas_status_t build_object(const firas_object_spec_t *spec, int i,
                                   strat_world_t *w)
{
  firas_object_spec_t solid = *spec;
  solid.num_voids = 0;
  firas_status_t st = firas_object_init(spec, &w->with_voids[i]);
  if (st == FIRAS_OK)
    st = firas_object_init(&solid, &w->solid[i]);
  if (st != FIRAS_OK)
    return st;
  for (int k = 0; k < 3; k++) {
    w->lo[i][k] = INFINITY;
    w->hi[i][k] = -INFINITY;
  }
  for (int p = 0; p < w->solid[i].num_primitives && st == FIRAS_OK; p++)
    st = grow_box(&w->solid[i].primitives[p], w->lo[i], w->hi[i]);
  for (int j = 0; j < w->with_voids[i].num_voids && st == FIRAS_OK; j++)
    st = find_opening(&w->with_voids[i], j, &w->opening[i][j]);
  double r2 = 0;
  for (int k = 0; k < 3; k++) {
    w->centre[i][k] = 0.5 * (w->lo[i][k] + w->hi[i][k]);
    double h = 0.5 * (w->hi[i][k] - w->lo[i][k]);
    r2 += h * h;
  }
  w->radius[i] = sqrt(r2);
  return st;
}

firas_status_t strat_world_build(const firas_scenario_t *sc, strat_world_t *w)
{
  if (!sc || !w || sc->num_objects < 0 || sc->num_objects > FIRAS_MAX_OBJECTS)
    return FIRAS_ERR_INVALID_ARG;
  memset(w, 0, sizeof *w);
  w->num_objects = sc->num_objects;
  for (int i = 0; i < sc->num_objects; i++) {
    /* before any WORLD: the scenario's word for t = 0 (an object that
     * appears later is not there yet) */
    firas_object_motion_at(&sc->objects[i], 0.0, NULL, NULL, &w->present[i]);
    firas_status_t st = build_object(&sc->objects[i], i, w);
    if (st != FIRAS_OK)
      return st;
  }
  return FIRAS_OK;
}

/* Object i of w, everything of it, by delta. */
static void translate_object(strat_world_t *w, int i, const double delta[3])
{
  firas_object_translate(&w->with_voids[i], delta);
  firas_object_translate(&w->solid[i], delta);
  for (int k = 0; k < 3; k++) {
    w->lo[i][k] += delta[k];
    w->hi[i][k] += delta[k];
    w->centre[i][k] += delta[k];
    w->displacement[i][k] += delta[k];
    for (int j = 0; j < FIRAS_MAX_OBJECT_PRIMS; j++)
      w->opening[i][j].centre[k] += delta[k];
  }
}

int strat_world_move(strat_world_t *w, const firas_object_poses_t *poses,
                     double horizon_s)
{
  if (!w || !poses || poses->num_objects != w->num_objects)
    return 0;
  int changed = 0;
  for (int i = 0; i < w->num_objects; i++) {
    const double *d = poses->displacement[i], *v = poses->velocity[i];
    const double delta[3] = {d[0] - w->displacement[i][0], d[1] - w->displacement[i][1],
                             d[2] - w->displacement[i][2]};
    if (delta[0] != 0 || delta[1] != 0 || delta[2] != 0)
      translate_object(w, i, delta);
    memcpy(w->displacement[i], d, sizeof w->displacement[i]); /* exact, not summed */
    changed |= w->present[i] != (poses->present[i] != 0);
    w->present[i] = poses->present[i] != 0;
    w->travel[i] = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]) * horizon_s;
  }
  return changed;
}

int strat_void_containing(const strat_world_t *w, int i, const double x[3])
{
  const firas_object_t *o = &w->with_voids[i];
  for (int j = 0; j < o->num_voids; j++)
    if (firas_primitive_distance(&o->voids[j], x, NULL) < 0)
      return j;
  return -1;
}

void strat_arm_capsules(const firas_model_t *m, const firas_data_t *d,
                        const firas_scenario_t *sc,
                        firas_capsule_t caps[FIRAS_MAX_JOINTS])
{
  for (int l = 0; l < sc->num_joints; l++) {
    firas_point_position(m, d, l, sc->joints[l].start, caps[l].a);
    firas_point_position(m, d, l, sc->joints[l].tip, caps[l].b);
    caps[l].radius = sc->joints[l].radius;
  }
}

double strat_point_segment(const double x[3], const double a[3],
                           const double b[3])
{
  double ab[3], ax[3];
  for (int k = 0; k < 3; k++) {
    ab[k] = b[k] - a[k];
    ax[k] = x[k] - a[k];
  }
  double L2 = dot3(ab, ab);
  double t = L2 > 0 ? fmax(0, fmin(1, dot3(ax, ab) / L2)) : 0;
  double d2 = 0;
  for (int k = 0; k < 3; k++) {
    double e = ax[k] - t * ab[k];
    d2 += e * e;
  }
  return sqrt(d2);
}

double strat_capsule_ball_gap(const strat_world_t *w, int i,
                              const firas_capsule_t *cap)
{
  return strat_point_segment(w->centre[i], cap->a, cap->b) - w->radius[i] -
         cap->radius;
}

double strat_capsule_clearance(const firas_capsule_t *cap,
                               const firas_object_t *obj)
{
  firas_clearance_t c;
  if (firas_capsules_clearance(cap, 1, obj, 1, CLEARANCE_SPACING_M, &c) !=
      FIRAS_OK)
    return -INFINITY;
  return c.distance;
}
