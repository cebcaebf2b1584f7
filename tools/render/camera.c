/* Camera (default framing, scenario override, matrices, projection) and the
 * frame schedule. Pure functions: the tests project with exactly these. */
#include <cjson/cJSON.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "render.h"

#define DEG (M_PI / 180.0)
#define DEFAULT_FOV 40.0

static double dot3(const double a[3], const double b[3])
{
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}
static void cross3(const double a[3], const double b[3], double o[3])
{
  double t[3] = {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2],
                 a[0] * b[1] - a[1] * b[0]};
  memcpy(o, t, sizeof t);
}
static double norm3(const double a[3]) { return sqrt(dot3(a, a)); }
static int normalize3(double a[3])
{
  double n = norm3(a);
  if (!(n > 1e-12))
    return -1;
  a[0] /= n, a[1] /= n, a[2] /= n;
  return 0;
}
static void mat_vec(const double R[9], const double v[3], double o[3])
{
  for (int i = 0; i < 3; i++)
    o[i] = R[3 * i] * v[0] + R[3 * i + 1] * v[1] + R[3 * i + 2] * v[2];
}

firas_status_t rnd_is_planar(const firas_scenario_t *sc, const firas_model_t *model,
                             int *is_planar, double axis[3])
{
  if (!sc || !model || !is_planar)
    return FIRAS_ERR_INVALID_ARG;
  *is_planar = 0;
  firas_data_t *d = NULL;
  firas_status_t st = firas_data_create(model, &d);
  if (st != FIRAS_OK)
    return st;
  int planar = 0;
  double a[3] = {0, 0, 0};
  double world_axes[FIRAS_MAX_JOINTS][3];
  if ((st = firas_fk(model, d, sc->q0)) == FIRAS_OK) {
    int have = 0, ok = 1;
    for (int i = 0; i < sc->num_joints; i++) {
      double R[9], p[3];
      firas_link_pose(model, d, i, R, p);
      /* A joint's motion leaves its own axis unchanged: R_i axis_i is the
       * axis in the world whatever q_i. */
      mat_vec(R, sc->joints[i].axis, world_axes[i]);
      normalize3(world_axes[i]);
      if (sc->joints[i].type == FIRAS_JOINT_REVOLUTE && !have) {
        memcpy(a, world_axes[i], sizeof a);
        have = 1;
      }
    }
    for (int i = 0; have && i < sc->num_joints; i++) {
      double c = dot3(world_axes[i], a);
      if (sc->joints[i].type == FIRAS_JOINT_REVOLUTE)
        ok = ok && fabs(fabs(c) - 1.0) < 1e-9;
      else
        ok = ok && fabs(c) < 1e-9;
    }
    planar = have && ok;
  }
  firas_data_destroy(d);
  if (planar && axis)
    memcpy(axis, a, 3 * sizeof(double));
  *is_planar = planar;
  return st;
}

/* Grows box [lo, hi] to hold a sphere of radius r at c. */
static void grow(double lo[3], double hi[3], const double c[3], double r)
{
  for (int i = 0; i < 3; i++) {
    if (c[i] - r < lo[i])
      lo[i] = c[i] - r;
    if (c[i] + r > hi[i])
      hi[i] = c[i] + r;
  }
}

static void orient(double f[3], double up[3], double r[3], const double f_in[3],
                   const double up_in[3])
{
  memcpy(f, f_in, 3 * sizeof(double));
  normalize3(f);
  cross3(f, up_in, r);
  if (normalize3(r)) { /* up parallel to f: any perpendicular */
    double alt[3] = {0, 1, 0};
    cross3(f, alt, r);
    normalize3(r);
  }
  cross3(r, f, up);
  normalize3(up);
}

/* The arm's reach from its first joint: every offset, prismatic travel,
 * the tool, plus the thickest capsule; m, at least 1 mm. */
static double arm_reach(const firas_scenario_t *sc)
{
  double reach = norm3(sc->tool), rmax = 0;
  for (int i = 0; i < sc->num_joints; i++) {
    const firas_joint_spec_t *j = &sc->joints[i];
    if (i > 0)
      reach += norm3(j->origin.xyz);
    if (j->type == FIRAS_JOINT_PRISMATIC)
      reach += fmax(fabs(j->lower), fabs(j->upper));
    double ends = fmax(norm3(j->start), norm3(j->tip)); /* the capsule's */
    if (i == sc->num_joints - 1 && ends > norm3(sc->tool))
      reach += ends - norm3(sc->tool);
    if (j->radius > rmax)
      rmax = j->radius;
  }
  reach += rmax;
  if (!(reach > 1e-3))
    reach = 1e-3;
  return reach;
}

enum { MAXP = 512 }; /* points to frame, at most */

/* The scene's points at q0 (d holds its fk): the base, every link's origin
 * and tip, the tool, every op's goal and path points (*moving: how many
 * so far, where the arm goes), then each object primitive's bounding
 * sphere (6 points). Returns how many. */
static int scene_points(const firas_scenario_t *sc, const firas_model_t *model,
                        const firas_data_t *d, double pts[MAXP][3], int *moving)
{
  int np = 0;
  double R[9];
  for (int i = 0; i < sc->num_joints && np + 2 <= MAXP; i++) {
    firas_link_pose(model, d, i, R, pts[np++]);
    firas_point_position(model, d, i, sc->joints[i].tip, pts[np++]);
  }
  if (np < MAXP)
    firas_tool(model, d, pts[np++], NULL);
  for (int i = 0; i < sc->num_ops; i++) {
    if (np < MAXP)
      memcpy(pts[np++], sc->plan[i].goal, sizeof pts[0]);
    for (int k = 0; k < sc->plan[i].num_path && np < MAXP; k++)
      memcpy(pts[np++], sc->plan[i].path[k], sizeof pts[0]);
  }
  *moving = np;
  for (int o = 0; o < sc->num_objects; o++) {
    const firas_object_spec_t *ob = &sc->objects[o];
    for (int i = 0; i < ob->num_primitives && np + 6 <= MAXP; i++) {
      const firas_prim_spec_t *p = &ob->primitives[i];
      double r = norm3(p->size);
      for (int k = 0; k < 6; k++) {
        memcpy(pts[np], p->pose.xyz, sizeof pts[np]);
        pts[np++][k / 2] += k % 2 ? r : -r;
      }
    }
  }
  return np;
}

/* What to frame: each of the scene's points, and each of the first
 * `moving` (the arm's and the goals') moved by half the arm's reach along
 * every world axis (in its plane only for a planar arm,
 * axis non-NULL) for where the arm goes between them, the moves never
 * beyond the reach around the base nor more than a tenth of it under the
 * floor. Into out (7 np at most); returns how many. */
static int frame_cloud(const double pts[][3], int np, int moving, const double base[3],
                       double reach, const double *axis, double (*out)[3])
{
  double lo0[3] = {1e300, 1e300, 1e300}, hi0[3] = {-1e300, -1e300, -1e300}, lo[3], hi[3];
  for (int k = 0; k < np; k++)
    grow(lo0, hi0, pts[k], 0);
  for (int i = 0; i < 3; i++) {
    lo[i] = fmin(lo0[i], base[i] - reach);
    hi[i] = fmax(hi0[i], base[i] + reach);
  }
  lo[2] = fmax(lo[2], fmin(lo0[2], fmin(0.0, base[2]) - 0.1 * reach));
  int n = 0;
  for (int k = 0; k < np; k++) {
    memcpy(out[n++], pts[k], sizeof out[0]);
    for (int i = 0; k < moving && i < 3; i++) {
      double m = 0.5 * reach * (axis ? 1 - fabs(axis[i]) : 1);
      if (!(m > 1e-9))
        continue;
      for (int sg = -1; sg <= 1; sg += 2) {
        memcpy(out[n], pts[k], sizeof out[0]);
        out[n][i] = fmin(hi[i], fmax(lo[i], pts[k][i] + sg * m));
        n++;
      }
    }
  }
  return n;
}

/* Viewing direction and up hint: perpendicular to a planar arm's plane
 * (world x to the right; from above when the plane is horizontal), else
 * three-quarter view. */
static void view_direction(int planar, const double axis[3], double fwd[3],
                           double up_hint[3])
{
  up_hint[0] = 0, up_hint[1] = 0, up_hint[2] = 1;
  if (planar) {
    if (fabs(axis[2]) > 0.99) { /* horizontal plane: from above */
      fwd[0] = 0, fwd[1] = 0, fwd[2] = -1;
      up_hint[0] = 0, up_hint[1] = 1, up_hint[2] = 0;
    } else { /* look along the axis, sign so that world x is to the right */
      double r[3];
      cross3(axis, up_hint, r);
      double sx = fabs(r[0]) > 1e-9 ? r[0] : r[1];
      double sg = sx >= 0 ? 1 : -1;
      fwd[0] = sg * axis[0], fwd[1] = sg * axis[1], fwd[2] = sg * axis[2];
    }
  } else { /* three-quarter view: eye at azimuth -45 deg, elevation 30 deg */
    double az = -45 * DEG, el = 30 * DEG;
    fwd[0] = -cos(el) * cos(az), fwd[1] = -cos(el) * sin(az), fwd[2] = -sin(el);
  }
}

/* The nearest eye distance at which every point is inside the view:
 * |v.r| <= tan(fovx/2) (dist + v.f), likewise for u; 5 % margin. */
static double fit_distance(const double pts[][3], int np, const double target[3],
                           const double f[3], const double u[3], const double r[3],
                           int width, int height)
{
  double ty = tan(DEFAULT_FOV * DEG / 2), tx = ty * width / height;
  double dist = 0;
  for (int k = 0; k < np; k++) {
    double v[3] = {pts[k][0] - target[0], pts[k][1] - target[1], pts[k][2] - target[2]};
    double need = fmax(fabs(dot3(v, r)) / (0.95 * tx), fabs(dot3(v, u)) / (0.95 * ty)) -
                  dot3(v, f);
    if (need > dist)
      dist = need;
  }
  if (!(dist > 1e-3))
    dist = 1.0;
  return dist;
}

firas_status_t rnd_camera_default(const firas_scenario_t *sc,
                                  const firas_model_t *model, int width,
                                  int height, rnd_camera_t *cam)
{
  if (!sc || !model || !cam || width <= 0 || height <= 0)
    return FIRAS_ERR_INVALID_ARG;
  firas_data_t *d = NULL;
  if (firas_data_create(model, &d) != FIRAS_OK)
    return FIRAS_ERR_NOMEM;
  double pts[MAXP][3];
  int np = 0, moving = 0;
  firas_status_t st = firas_fk(model, d, sc->q0);
  if (st == FIRAS_OK)
    np = scene_points(sc, model, d, pts, &moving);
  firas_data_destroy(d);
  if (st != FIRAS_OK)
    return st;
  const double *base = pts[0]; /* joint 0's origin */
  double reach = arm_reach(sc), axis[3];
  int planar;
  if ((st = rnd_is_planar(sc, model, &planar, axis)) != FIRAS_OK)
    return st;
  double(*cloud)[3] = malloc(7 * (size_t)np * sizeof *cloud);
  if (!cloud)
    return FIRAS_ERR_NOMEM;
  int nc = frame_cloud((const double(*)[3])pts, np, moving, base, reach, planar ? axis : NULL, cloud);
  double lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300}, target[3];
  for (int k = 0; k < nc; k++)
    grow(lo, hi, cloud[k], 0);
  for (int i = 0; i < 3; i++)
    target[i] = (lo[i] + hi[i]) / 2;
  double fwd[3], up_hint[3], f[3], u[3], r[3];
  view_direction(planar, axis, fwd, up_hint);
  orient(f, u, r, fwd, up_hint);
  double dist = fit_distance((const double(*)[3])cloud, nc, target, f, u, r, width, height);
  free(cloud);
  for (int i = 0; i < 3; i++) {
    cam->target[i] = target[i];
    cam->eye[i] = target[i] - dist * f[i];
    cam->up[i] = u[i];
  }
  cam->fovy_deg = DEFAULT_FOV;
  return FIRAS_OK;
}

void rnd_camera_from_spec(const firas_camera_spec_t *spec, rnd_camera_t *cam)
{
  double dir[3] = {spec->target[0] - spec->eye[0], spec->target[1] - spec->eye[1],
                   spec->target[2] - spec->eye[2]};
  normalize3(dir);
  /* Up is world z, unless looking straight up or down. */
  double up_hint[3] = {0, 0, 1}, f[3], r[3];
  if (fabs(dir[2]) > 0.999)
    up_hint[0] = 0, up_hint[1] = 1, up_hint[2] = 0;
  for (int k = 0; k < 3; k++) {
    cam->eye[k] = spec->eye[k];
    cam->target[k] = spec->target[k];
  }
  orient(f, cam->up, r, dir, up_hint);
  cam->fovy_deg = spec->fov_deg;
}

void rnd_camera_matrices(const rnd_camera_t *cam, int width, int height,
                         double view[16], double proj[16])
{
  double f[3] = {cam->target[0] - cam->eye[0], cam->target[1] - cam->eye[1],
                 cam->target[2] - cam->eye[2]};
  double dist = norm3(f), s[3], u[3];
  normalize3(f);
  cross3(f, cam->up, s);
  normalize3(s);
  cross3(s, f, u);
  memset(view, 0, 16 * sizeof(double));
  for (int i = 0; i < 3; i++) {
    view[4 * i + 0] = s[i];
    view[4 * i + 1] = u[i];
    view[4 * i + 2] = -f[i];
  }
  view[12] = -dot3(s, cam->eye);
  view[13] = -dot3(u, cam->eye);
  view[14] = dot3(f, cam->eye);
  view[15] = 1;
  double n = 0.02 * dist, fa = 20 * dist;
  double t = 1.0 / tan(cam->fovy_deg * DEG / 2), aspect = (double)width / height;
  memset(proj, 0, 16 * sizeof(double));
  proj[0] = t / aspect;
  proj[5] = t;
  proj[10] = (fa + n) / (n - fa);
  proj[11] = -1;
  proj[14] = 2 * fa * n / (n - fa);
}

int rnd_project(const rnd_camera_t *cam, int width, int height,
                const double X[3], double *px, double *py)
{
  double V[16], P[16], e[4], c[4];
  rnd_camera_matrices(cam, width, height, V, P);
  for (int i = 0; i < 4; i++)
    e[i] = V[i] * X[0] + V[4 + i] * X[1] + V[8 + i] * X[2] + V[12 + i];
  for (int i = 0; i < 4; i++)
    c[i] = P[i] * e[0] + P[4 + i] * e[1] + P[8 + i] * e[2] + P[12 + i] * e[3];
  if (!(c[3] > 0))
    return 0;
  *px = (c[0] / c[3] + 1) / 2 * width;
  *py = (1 - c[1] / c[3]) / 2 * height;
  return 1;
}

int64_t rnd_frame_utime(int64_t k, int fps) { return k * 1000000 / fps; }

int64_t rnd_first_frame(int64_t u, int fps)
{
  if (u <= 0)
    return 0;
  return (u * fps + 999999) / 1000000;
}
