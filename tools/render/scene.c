/* The scene, drawn off-screen with OSMesa and legacy fixed-function GL.
 *
 * Every GL state the frame depends on is set explicitly in each frame, no
 * clock or random number is read: the same inputs give the same pixels.
 * Static geometry (floor, objects, envelopes, capsules) lives in display
 * lists built once. Drawing order: floor, opaque solids (lit), translucent
 * envelopes, then on top without depth test the trail, PSPs, goal and tool
 * markers (flat colours the tests look for), then the text overlay
 * written into the read-back image. */
#include <GL/gl.h>
#include <GL/osmesa.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "firas/bus.h"
#include "firas/world.h"
#include "render.h"

#define MESH_RES 32 /* segments around a circle for the world's meshes */

struct rnd_scene {
  OSMesaContext ctx;
  int w, h;
  unsigned char *rgba; /* OSMesa's colour buffer, bottom-up */
  unsigned char *rgb;  /* the frame, top-down */
  rnd_camera_t cam;
  double V[16], P[16];
  firas_scenario_t sc;
  firas_model_t *model;
  firas_data_t *data;
  int num_objects;
  firas_object_t objects[FIRAS_MAX_OBJECTS];
  /* objects_list + o: object o (hollow or not), envelopes_list + o its
   * envelopes: one list each, so that a frame can move or skip it */
  GLuint floor_list, objects_list, envelopes_list, sphere_list, cylinder_list;
  GLuint link_lists[FIRAS_MAX_JOINTS];
  int envelopes;
  double *trail;
  int trail_n, trail_cap;
  int64_t last_k;
};

/* ---- geometry ----------------------------------------------------------- */

/* Capsule of radius r along z from 0 to L (L = 0: a sphere). */
static void emit_capsule(double L, double r, int slices, int stacks)
{
  int rings = 2 * (stacks + 1);
  for (int i = 0; i + 1 < rings; i++) {
    glBegin(GL_TRIANGLE_STRIP);
    for (int s = 0; s <= slices; s++) {
      double th = 2 * M_PI * (s % slices) / slices;
      for (int k = 0; k < 2; k++) {
        int ring = i + 1 - k;
        int top = ring > stacks;
        int j = top ? ring - (stacks + 1) : ring;
        double phi = top ? M_PI / 2 * j / stacks : -M_PI / 2 + M_PI / 2 * j / stacks;
        double n[3] = {cos(phi) * cos(th), cos(phi) * sin(th), sin(phi)};
        glNormal3dv(n);
        glVertex3d(r * n[0], r * n[1], (top ? L : 0) + r * n[2]);
      }
    }
    glEnd();
  }
}

/* Closed cylinder of radius 1 along z from -1 to 1. */
static void emit_cylinder(int slices)
{
  glBegin(GL_QUAD_STRIP);
  for (int s = 0; s <= slices; s++) {
    double th = 2 * M_PI * (s % slices) / slices;
    glNormal3d(cos(th), sin(th), 0);
    glVertex3d(cos(th), sin(th), 1);
    glVertex3d(cos(th), sin(th), -1);
  }
  glEnd();
  for (int side = -1; side <= 1; side += 2) {
    glBegin(GL_TRIANGLE_FAN);
    glNormal3d(0, 0, side);
    glVertex3d(0, 0, side);
    for (int s = 0; s <= slices; s++) {
      double th = side * 2 * M_PI * (s % slices) / slices;
      glVertex3d(cos(th), sin(th), side);
    }
    glEnd();
  }
}

/* A world mesh with flat (per-triangle) normals. */
static void emit_mesh(const firas_mesh_t *m)
{
  glBegin(GL_TRIANGLES);
  for (int t = 0; t < m->num_triangles; t++) {
    const int *tri = m->triangles + 3 * t;
    if (tri[0] < 0 || tri[1] < 0 || tri[2] < 0 || tri[0] >= m->num_vertices ||
        tri[1] >= m->num_vertices || tri[2] >= m->num_vertices)
      continue;
    const double *a = m->vertices + 3 * tri[0], *b = m->vertices + 3 * tri[1],
                 *c = m->vertices + 3 * tri[2];
    double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
    double v[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
    double n[3] = {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2],
                   u[0] * v[1] - u[1] * v[0]};
    double l = sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    if (!(l > 0))
      continue;
    glNormal3d(n[0] / l, n[1] / l, n[2] / l);
    glVertex3dv(a);
    glVertex3dv(b);
    glVertex3dv(c);
  }
  glEnd();
}

/* Column-major transform T(p) * R * B where B's third column is unit d. */
static void frame_along(const double R[9], const double p[3], const double d[3],
                        double s, double M[16])
{
  double b3[3] = {d[0], d[1], d[2]}, t[3] = {1, 0, 0};
  if (fabs(b3[0]) > 0.9)
    t[0] = 0, t[1] = 1;
  double b1[3] = {t[1] * b3[2] - t[2] * b3[1], t[2] * b3[0] - t[0] * b3[2],
                  t[0] * b3[1] - t[1] * b3[0]};
  double l = sqrt(b1[0] * b1[0] + b1[1] * b1[1] + b1[2] * b1[2]);
  b1[0] /= l, b1[1] /= l, b1[2] /= l;
  double b2[3] = {b3[1] * b1[2] - b3[2] * b1[1], b3[2] * b1[0] - b3[0] * b1[2],
                  b3[0] * b1[1] - b3[1] * b1[0]};
  const double *B[3] = {b1, b2, b3};
  memset(M, 0, 16 * sizeof(double));
  for (int c = 0; c < 3; c++)
    for (int r = 0; r < 3; r++)
      M[4 * c + r] = s * (R[3 * r] * B[c][0] + R[3 * r + 1] * B[c][1] +
                          R[3 * r + 2] * B[c][2]);
  M[12] = p[0], M[13] = p[1], M[14] = p[2], M[15] = 1;
}

static void build_floor(rnd_scene_t *s)
{
  double dist = sqrt(pow(s->cam.eye[0] - s->cam.target[0], 2) +
                     pow(s->cam.eye[1] - s->cam.target[1], 2) +
                     pow(s->cam.eye[2] - s->cam.target[2], 2));
  double ext = ceil(fmin(fmax(1.5 * dist, 1.0), 20.0));
  double step = ext <= 4 ? 0.1 : 0.5;
  double cx = round(s->cam.target[0]), cy = round(s->cam.target[1]);
  int n = (int)lround(ext / step);
  s->floor_list = glGenLists(1);
  glNewList(s->floor_list, GL_COMPILE);
  glDisable(GL_LIGHTING);
  glEnable(GL_POLYGON_OFFSET_FILL);
  glPolygonOffset(1, 1);
  glColor3ub(214, 218, 222);
  glBegin(GL_QUADS);
  glVertex3d(cx - ext, cy - ext, 0);
  glVertex3d(cx + ext, cy - ext, 0);
  glVertex3d(cx + ext, cy + ext, 0);
  glVertex3d(cx - ext, cy + ext, 0);
  glEnd();
  glDisable(GL_POLYGON_OFFSET_FILL);
  glLineWidth(1);
  glBegin(GL_LINES);
  for (int i = -n; i <= n; i++) {
    double c = i * step;
    int major = (int)lround(c * 10) % 10 == 0;
    if (major)
      glColor3ub(150, 156, 162);
    else
      glColor3ub(188, 193, 198);
    glVertex3d(cx + c, cy - ext, 0);
    glVertex3d(cx + c, cy + ext, 0);
    glVertex3d(cx - ext, cy + c, 0);
    glVertex3d(cx + ext, cy + c, 0);
  }
  glEnd();
  glEndList();
}

static firas_status_t build_world(rnd_scene_t *s, char *err, size_t err_len)
{
  const int no = s->num_objects > 0 ? s->num_objects : 1;
  s->objects_list = glGenLists(no);
  s->envelopes_list = glGenLists(no);
  /* Solid objects, then those with voids (an enclosure), which are drawn
   * translucent so that the arm inside them stays visible (draw_objects). */
  for (int hollow = 0; hollow < 2; hollow++) {
    for (int o = 0; o < s->num_objects; o++) {
      if ((s->objects[o].num_voids > 0) != hollow)
        continue;
      glNewList(s->objects_list + (GLuint)o, GL_COMPILE);
      firas_mesh_t m = {0};
      static const GLubyte tint[4][3] = {
          {214, 140, 80}, {176, 150, 110}, {200, 110, 100}, {150, 160, 120}};
      glColor4ub(tint[o % 4][0], tint[o % 4][1], tint[o % 4][2], hollow ? 90 : 255);
      if (firas_object_mesh(&s->objects[o], MESH_RES, &m) != FIRAS_OK) {
        glEndList();
        snprintf(err, err_len, "object %d (%s): no mesh", o, s->sc.objects[o].name);
        return FIRAS_ERR_INVALID_ARG;
      }
      emit_mesh(&m);
      firas_mesh_free(&m);
      glEndList();
    }
  }
  for (int o = 0; s->envelopes && o < s->num_objects; o++) {
    glNewList(s->envelopes_list + (GLuint)o, GL_COMPILE);
    const firas_object_t *ob = &s->objects[o];
    for (int i = 0; i < ob->num_primitives; i++) {
      firas_mesh_t m = {0};
      double f0 = firas_primitive_f0(&ob->primitives[i], ob->influence);
      if (firas_envelope_mesh(&ob->primitives[i], f0, MESH_RES, &m) != FIRAS_OK) {
        glEndList();
        snprintf(err, err_len, "object %d (%s): no envelope mesh", o,
                 s->sc.objects[o].name);
        return FIRAS_ERR_INVALID_ARG;
      }
      emit_mesh(&m);
      firas_mesh_free(&m);
    }
    glEndList();
  }
  return FIRAS_OK;
}

/* The objects whose list is `base + o` (solid, hollow or the envelopes),
 * each where f's OBJECTS puts it (the scenario's pose without them);
 * absent ones not at all. */
static void draw_objects(const rnd_scene_t *s, const rnd_frame_t *f, GLuint base, int hollow)
{
  const firas_object_poses_t *p = f->objects;
  for (int o = 0; o < s->num_objects; o++) {
    if (base != s->envelopes_list && (s->objects[o].num_voids > 0) != hollow)
      continue;
    const int known = p && o < p->num_objects;
    if (known && !p->present[o])
      continue;
    glPushMatrix();
    if (known)
      glTranslated(p->displacement[o][0], p->displacement[o][1], p->displacement[o][2]);
    glCallList(base + (GLuint)o);
    glPopMatrix();
  }
}

/* ---- life cycle --------------------------------------------------------- */

firas_status_t rnd_scene_create(const firas_scenario_t *sc,
                                const rnd_camera_t *cam, int width, int height,
                                int envelopes, rnd_scene_t **out, char *err,
                                size_t err_len)
{
  char dummy[8];
  if (!err)
    err = dummy, err_len = sizeof dummy;
  err[0] = 0;
  if (!sc || !cam || !out || width <= 0 || height <= 0)
    return FIRAS_ERR_INVALID_ARG;
  *out = NULL;
  rnd_scene_t *s = calloc(1, sizeof *s);
  if (!s)
    return FIRAS_ERR_NOMEM;
  s->w = width, s->h = height, s->cam = *cam, s->sc = *sc;
  s->envelopes = envelopes;
  s->last_k = INT64_MIN;
  rnd_camera_matrices(cam, width, height, s->V, s->P);
  firas_status_t st = FIRAS_ERR_NOMEM;
  s->rgba = malloc((size_t)width * height * 4);
  s->rgb = malloc((size_t)width * height * 3);
  if (!s->rgba || !s->rgb)
    goto fail;
  if ((st = firas_model_create(sc, &s->model)) != FIRAS_OK ||
      (st = firas_data_create(s->model, &s->data)) != FIRAS_OK) {
    snprintf(err, err_len, "cannot build the arm's model (%s)", firas_strerror(st));
    goto fail;
  }
  for (int o = 0; o < sc->num_objects; o++) {
    if ((st = firas_object_init(&sc->objects[o], &s->objects[o])) != FIRAS_OK) {
      snprintf(err, err_len, "object %d (%s): %s", o, sc->objects[o].name,
               firas_strerror(st));
      goto fail;
    }
    s->num_objects++;
  }
  st = FIRAS_ERR_IO;
  s->ctx = OSMesaCreateContextExt(OSMESA_RGBA, 24, 0, 0, NULL);
  if (!s->ctx) {
    snprintf(err, err_len, "OSMesaCreateContextExt failed");
    goto fail;
  }
  if (!OSMesaMakeCurrent(s->ctx, s->rgba, GL_UNSIGNED_BYTE, width, height)) {
    snprintf(err, err_len, "OSMesaMakeCurrent failed (size %dx%d)", width, height);
    goto fail;
  }
  build_floor(s);
  if ((st = build_world(s, err, err_len)) != FIRAS_OK)
    goto fail;
  s->sphere_list = glGenLists(1);
  glNewList(s->sphere_list, GL_COMPILE);
  emit_capsule(0, 1, 24, 8);
  glEndList();
  s->cylinder_list = glGenLists(1);
  glNewList(s->cylinder_list, GL_COMPILE);
  emit_cylinder(24);
  glEndList();
  for (int i = 0; i < sc->num_joints; i++) {
    const firas_joint_spec_t *j = &sc->joints[i];
    double e[3] = {j->tip[0] - j->start[0], j->tip[1] - j->start[1], j->tip[2] - j->start[2]};
    double L = sqrt(e[0] * e[0] + e[1] * e[1] + e[2] * e[2]);
    s->link_lists[i] = glGenLists(1);
    glNewList(s->link_lists[i], GL_COMPILE);
    emit_capsule(L, j->radius, 24, 6);
    glEndList();
  }
  if (glGetError() != GL_NO_ERROR) {
    snprintf(err, err_len, "OpenGL error while building the scene");
    goto fail;
  }
  *out = s;
  return FIRAS_OK;
fail:
  rnd_scene_destroy(s);
  return st;
}

void rnd_scene_destroy(rnd_scene_t *s)
{
  if (!s)
    return;
  if (s->ctx)
    OSMesaDestroyContext(s->ctx);
  firas_data_destroy(s->data);
  firas_model_destroy(s->model);
  free(s->trail);
  free(s->rgba);
  free(s->rgb);
  free(s);
}

/* ---- one frame ---------------------------------------------------------- */

void rnd_psp_colour(int have_object, double r, float rgb[3])
{
  if (!have_object) {
    rgb[0] = rgb[1] = rgb[2] = 0.55f;
  } else if (r >= 1) {
    rgb[0] = 0.15f, rgb[1] = 0.75f, rgb[2] = 0.2f;
  } else if (r <= 0) {
    rgb[0] = 0.45f, rgb[1] = 0.0f, rgb[2] = 0.05f;
  } else if (r >= 0.5) { /* yellow -> green */
    float t = (float)((r - 0.5) / 0.5);
    rgb[0] = 1.0f - 0.85f * t, rgb[1] = 0.9f - 0.15f * t, rgb[2] = 0.2f * t;
  } else { /* red -> yellow */
    float t = (float)(r / 0.5);
    rgb[0] = 1.0f, rgb[1] = 0.9f * t, rgb[2] = 0.0f;
  }
}

static void set_lights(void)
{
  glMatrixMode(GL_MODELVIEW);
  glLoadIdentity(); /* lights fixed to the camera */
  GLfloat amb[4] = {0.32f, 0.32f, 0.34f, 1};
  GLfloat p0[4] = {-0.4f, 0.6f, 1.0f, 0}, d0[4] = {0.72f, 0.72f, 0.70f, 1};
  GLfloat p1[4] = {0.6f, -0.3f, 0.5f, 0}, d1[4] = {0.22f, 0.22f, 0.25f, 1};
  GLfloat spec[4] = {0.3f, 0.3f, 0.3f, 1}, none[4] = {0, 0, 0, 1};
  glLightModelfv(GL_LIGHT_MODEL_AMBIENT, amb);
  glLightModeli(GL_LIGHT_MODEL_TWO_SIDE, GL_TRUE);
  glLightfv(GL_LIGHT0, GL_POSITION, p0);
  glLightfv(GL_LIGHT0, GL_DIFFUSE, d0);
  glLightfv(GL_LIGHT0, GL_SPECULAR, spec);
  glLightfv(GL_LIGHT0, GL_AMBIENT, none);
  glLightfv(GL_LIGHT1, GL_POSITION, p1);
  glLightfv(GL_LIGHT1, GL_DIFFUSE, d1);
  glLightfv(GL_LIGHT1, GL_SPECULAR, none);
  glLightfv(GL_LIGHT1, GL_AMBIENT, none);
  glEnable(GL_LIGHT0);
  glEnable(GL_LIGHT1);
  GLfloat mspec[4] = {0.25f, 0.25f, 0.25f, 1};
  glMaterialfv(GL_FRONT_AND_BACK, GL_SPECULAR, mspec);
  glMaterialf(GL_FRONT_AND_BACK, GL_SHININESS, 32);
  glColorMaterial(GL_FRONT_AND_BACK, GL_AMBIENT_AND_DIFFUSE);
  glEnable(GL_COLOR_MATERIAL);
}

/* 2-D disc in pixel coordinates (the ortho pass). */
static void disc(double x, double y, double r)
{
  glBegin(GL_TRIANGLE_FAN);
  glVertex2d(x, y);
  for (int i = 0; i <= 32; i++)
    glVertex2d(x + r * cos(2 * M_PI * (i % 32) / 32), y + r * sin(2 * M_PI * (i % 32) / 32));
  glEnd();
}

static void square(double x, double y, double r)
{
  glBegin(GL_QUADS);
  glVertex2d(x - r, y - r);
  glVertex2d(x + r, y - r);
  glVertex2d(x + r, y + r);
  glVertex2d(x - r, y + r);
  glEnd();
}

/* Pixel sizes of the markers and lines drawn on top, scaled with the frame
 * as its text is (x1 up to about 720 px high, then half the text's
 * scale: x2 at 1440), so that a
 * frame rendered large for print keeps them in proportion. */
static double px_scale(const rnd_scene_t *s)
{
  int t = rnd_text_scale(s->w, s->h);
  return t > 2 ? t / 2.0 : 1.0;
}

static void overlay(rnd_scene_t *s, const rnd_frame_t *f)
{
  int scale = rnd_text_scale(s->w, s->h);
  char l1[160], l2[200], dist[32], clear[40];
  snprintf(l1, sizeof l1, "%.40s  T = %.3f S", s->sc.name, f->utime * 1e-6);
  if (f->have_status)
    snprintf(dist, sizeof dist, "%.4f M", f->distance);
  else
    snprintf(dist, sizeof dist, "-");
  if (f->have_status && f->have_clearance)
    snprintf(clear, sizeof clear, "%.4f M", f->min_clearance);
  else
    snprintf(clear, sizeof clear, "-");
  snprintf(l2, sizeof l2, "GOAL %s  %s  MIN CLEARANCE %s", dist,
           f->have_status ? firas_exec_state_name(f->state) : "NO STATUS", clear);
  int pad = 4 * scale, lh = 10 * scale;
  int bw = rnd_text_width(l1, scale), w2 = rnd_text_width(l2, scale);
  if (w2 > bw)
    bw = w2;
  int x1 = bw + 2 * pad, y1 = 2 * lh + 2 * pad - 3 * scale;
  for (int y = 0; y < y1 && y < s->h; y++)
    for (int x = 0; x < x1 && x < s->w; x++) {
      unsigned char *p = s->rgb + 3 * ((size_t)y * s->w + x);
      p[0] = (unsigned char)(p[0] / 3), p[1] = (unsigned char)(p[1] / 3),
      p[2] = (unsigned char)(p[2] / 3);
    }
  static const unsigned char white[3] = {255, 255, 255};
  rnd_text(s->rgb, s->w, s->h, pad, pad, scale, white, l1);
  rnd_text(s->rgb, s->w, s->h, pad, pad + lh, scale, white, l2);
}

/* The tool point at every frame so far (once per k). */
static firas_status_t trail_add(rnd_scene_t *s, int64_t k, const double tool[3])
{
  if (k == s->last_k)
    return FIRAS_OK;
  if (s->trail_n == s->trail_cap) {
    int nc = s->trail_cap ? 2 * s->trail_cap : 1024;
    double *nt = realloc(s->trail, (size_t)nc * 3 * sizeof(double));
    if (!nt)
      return FIRAS_ERR_NOMEM;
    s->trail = nt, s->trail_cap = nc;
  }
  memcpy(s->trail + 3 * s->trail_n++, tool, 3 * sizeof(double));
  s->last_k = k;
  return FIRAS_OK;
}

/* Every GL state the frame depends on; camera matrices and lights. */
static void begin_frame(const rnd_scene_t *s)
{
  glViewport(0, 0, s->w, s->h);
  glDisable(GL_DITHER);
  glDisable(GL_BLEND);
  glDisable(GL_CULL_FACE);
  glDisable(GL_TEXTURE_2D);
  glDisable(GL_FOG);
  glShadeModel(GL_SMOOTH);
  glEnable(GL_NORMALIZE);
  glClearColor(0.93f, 0.94f, 0.96f, 1);
  glClearDepth(1);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LEQUAL);
  glDepthMask(GL_TRUE);
  glMatrixMode(GL_PROJECTION);
  glLoadMatrixd(s->P);
  set_lights();
  glMatrixMode(GL_MODELVIEW);
  glLoadMatrixd(s->V);
}

/* Display list `list` in the frame T(p) R B (B: z along d), scaled. */
static void call_along(const double R[9], const double p[3], const double d[3],
                       const double scale[3], GLuint list)
{
  double M[16];
  frame_along(R, p, d, 1, M);
  glPushMatrix();
  glMultMatrixd(M);
  if (scale)
    glScaled(scale[0], scale[1], scale[2]);
  glCallList(list);
  glPopMatrix();
}

/* Base plate, links (capsules), joints (lit, at the current fk). */
static void draw_arm(const rnd_scene_t *s)
{
  double R[9], p[3];
  firas_link_pose(s->model, s->data, 0, R, p);
  double z[3] = {0, 0, 1}, I[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  double r0 = s->sc.joints[0].radius;
  glColor3ub(70, 74, 80);
  call_along(I, p, z, (double[3]){2.2 * r0, 2.2 * r0, 0.25 * r0}, s->cylinder_list);
  for (int i = 0; i < s->sc.num_joints; i++) {
    const firas_joint_spec_t *j = &s->sc.joints[i];
    firas_link_pose(s->model, s->data, i, R, p);
    /* the capsule from its shape start to its tip */
    double e[3] = {j->tip[0] - j->start[0], j->tip[1] - j->start[1], j->tip[2] - j->start[2]};
    double L = sqrt(e[0] * e[0] + e[1] * e[1] + e[2] * e[2]), ps[3];
    double d[3] = {0, 0, 1};
    if (L > 1e-9)
      d[0] = e[0] / L, d[1] = e[1] / L, d[2] = e[2] / L;
    firas_point_position(s->model, s->data, i, j->start, ps);
    if (i % 2)
      glColor3ub(110, 150, 205);
    else
      glColor3ub(70, 110, 170);
    call_along(R, ps, d, NULL, s->link_lists[i]);
    /* joint: a dark cylinder along a revolute axis, a sphere otherwise */
    glColor3ub(55, 58, 64);
    if (j->type == FIRAS_JOINT_REVOLUTE)
      call_along(R, p, j->axis,
                 (double[3]){1.3 * j->radius, 1.3 * j->radius, 1.25 * j->radius},
                 s->cylinder_list);
    else
      call_along(R, p, j->axis,
                 (double[3]){1.2 * j->radius, 1.2 * j->radius, 1.2 * j->radius},
                 s->sphere_list);
  }
}

/* The tool: a thin steel rod from the last link's tip to the tool point
 * (the point the goal attracts; its marker is drawn on top). */
static void draw_tool(const rnd_scene_t *s)
{
  int n = s->sc.num_joints - 1;
  const firas_joint_spec_t *j = &s->sc.joints[n];
  double d[3] = {s->sc.tool[0] - j->tip[0], s->sc.tool[1] - j->tip[1],
                 s->sc.tool[2] - j->tip[2]};
  double L = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
  if (!(L > 1e-6))
    return;
  double R[9], p[3], mid[3], r = 0.4 * j->radius;
  firas_link_pose(s->model, s->data, n, R, p);
  for (int i = 0; i < 3; i++) {
    double m = j->tip[i] + d[i] / 2;
    d[i] /= L;
    mid[i] = m;
  }
  double mid_w[3];
  for (int i = 0; i < 3; i++)
    mid_w[i] = p[i] + R[3 * i] * mid[0] + R[3 * i + 1] * mid[1] + R[3 * i + 2] * mid[2];
  glColor3ub(150, 154, 160);
  call_along(R, mid_w, d, (double[3]){r, r, L / 2}, s->cylinder_list);
}

/* Translucent: hollow objects, then envelopes; blended, no depth writes. */
static void draw_translucent(const rnd_scene_t *s, const rnd_frame_t *f)
{
  glEnable(GL_BLEND);
  glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
  glDepthMask(GL_FALSE);
  draw_objects(s, f, s->objects_list, 1);
  if (s->envelopes) {
    glColor4ub(90, 150, 230, 56);
    draw_objects(s, f, s->envelopes_list, 0);
  }
  glDepthMask(GL_TRUE);
  glDisable(GL_BLEND);
  glDisable(GL_LIGHTING);
}

static void draw_trail(const rnd_scene_t *s)
{
  if (s->trail_n <= 1)
    return;
  glLineWidth((GLfloat)(2 * px_scale(s)));
  glColor3ub(240, 130, 20);
  glBegin(GL_LINE_STRIP);
  for (int i = 0; i < s->trail_n; i++)
    glVertex3dv(s->trail + 3 * i);
  glEnd();
}

/* The smallest clearance / influence ratio of a PSP sphere over objects. */
static double psp_ratio(const rnd_scene_t *s, const double pw[3], double rad)
{
  double best = INFINITY;
  for (int o = 0; o < s->num_objects; o++) {
    double c = firas_object_distance(&s->objects[o], pw, NULL) - rad;
    double r = c / s->objects[o].influence;
    if (r < best)
      best = r;
  }
  return best;
}

/* The frame's PSPs (the task's, else the scenario's): a dark outline,
 * then each coloured by its repulsion. */
static void draw_psps(const rnd_scene_t *s, const rnd_frame_t *f)
{
  const firas_psp_spec_t *psps = f->psps ? f->psps : s->sc.psps;
  int num_psps = f->psps ? f->num_psps : s->sc.num_psps;
  for (int pass = 0; pass < 2; pass++) {
    glPointSize((GLfloat)((pass ? 5 : 8) * px_scale(s)));
    glBegin(GL_POINTS);
    for (int i = 0; i < num_psps; i++) {
      int link = psps[i].link;
      double pw[3];
      if (link < 0 || link >= s->sc.num_joints ||
          firas_point_position(s->model, s->data, link, psps[i].point, pw) != FIRAS_OK)
        continue;
      if (pass == 0) {
        glColor3ub(20, 20, 20);
      } else {
        float col[3];
        rnd_psp_colour(s->num_objects > 0, psp_ratio(s, pw, psps[i].radius), col);
        glColor3fv(col);
      }
      glVertex3dv(pw);
    }
    glEnd();
  }
}

/* The pixel rectangle round primitive p's box (its 8 corners projected);
 * 0 if a corner is behind the camera. */
static int prim_rect(const rnd_scene_t *s, const firas_prim_spec_t *p, double r[4])
{
  double R[9];
  firas_rpy_to_matrix(p->pose.rpy, R);
  r[0] = r[1] = INFINITY, r[2] = r[3] = -INFINITY;
  for (int c = 0; c < 8; c++) {
    double l[3] = {c & 1 ? p->size[0] : -p->size[0], c & 2 ? p->size[1] : -p->size[1],
                   c & 4 ? p->size[2] : -p->size[2]},
           w[3], px, py;
    for (int i = 0; i < 3; i++)
      w[i] = p->pose.xyz[i] + R[3 * i] * l[0] + R[3 * i + 1] * l[1] + R[3 * i + 2] * l[2];
    if (!rnd_project(&s->cam, s->w, s->h, w, &px, &py))
      return 0;
    r[0] = fmin(r[0], px), r[1] = fmin(r[1], py), r[2] = fmax(r[2], px), r[3] = fmax(r[3], py);
  }
  return 1;
}

/* The decision layer: the active set's objects outlined, the action's
 * via-points joined in order (pixel space, under the goal and tool). */
static void draw_plan(const rnd_scene_t *s, const rnd_frame_t *f)
{
  const double k = px_scale(s);
  glLineWidth((GLfloat)(2 * k));
  glColor3ub(RND_ACTIVE_RGB);
  for (int i = 0; f->active && i < f->num_active; i++) {
    int o = f->active[i];
    if (o < 0 || o >= s->sc.num_objects)
      continue;
    for (int k = 0; k < s->sc.objects[o].num_primitives; k++) {
      double r[4];
      if (!prim_rect(s, &s->sc.objects[o].primitives[k], r))
        continue;
      glBegin(GL_LINE_LOOP);
      glVertex2d(r[0] - 3, r[1] - 3), glVertex2d(r[2] + 3, r[1] - 3);
      glVertex2d(r[2] + 3, r[3] + 3), glVertex2d(r[0] - 3, r[3] + 3);
      glEnd();
    }
  }
  double px, py;
  glColor3ub(RND_VIA_RGB);
  glBegin(GL_LINE_STRIP);
  for (int i = 0; f->via && i < f->num_via; i++)
    if (rnd_project(&s->cam, s->w, s->h, f->via[i], &px, &py))
      glVertex2d(px, py);
  glEnd();
  for (int i = 0; f->via && i < f->num_via; i++)
    if (rnd_project(&s->cam, s->w, s->h, f->via[i], &px, &py))
      square(px, py, RND_VIA_MARKER_PX * k);
}

/* Pixel-space markers: goal, then the tool (on top of everything). */
static void draw_markers(const rnd_scene_t *s, const rnd_frame_t *f, const double tool[3])
{
  glMatrixMode(GL_PROJECTION);
  glLoadIdentity();
  glOrtho(0, s->w, s->h, 0, -1, 1);
  glMatrixMode(GL_MODELVIEW);
  glLoadIdentity();
  draw_plan(s, f);
  double px, py, k = px_scale(s);
  if (f->have_goal && rnd_project(&s->cam, s->w, s->h, f->goal, &px, &py)) {
    glColor3ub(20, 20, 20);
    square(px, py, (RND_GOAL_MARKER_PX + 2) * k);
    glColor3ub(RND_GOAL_RGB);
    square(px, py, RND_GOAL_MARKER_PX * k);
  }
  if (rnd_project(&s->cam, s->w, s->h, tool, &px, &py)) {
    glColor3ub(20, 20, 20);
    disc(px, py, (RND_TOOL_MARKER_PX + 2) * k);
    glColor3ub(RND_TOOL_RGB);
    disc(px, py, RND_TOOL_MARKER_PX * k);
  }
}

/* OSMesa's buffer is bottom-up RGBA: the frame is top-down RGB. */
static void read_back(rnd_scene_t *s)
{
  for (int y = 0; y < s->h; y++) {
    const unsigned char *src = s->rgba + (size_t)4 * s->w * (s->h - 1 - y);
    unsigned char *dst = s->rgb + (size_t)3 * s->w * y;
    for (int x = 0; x < s->w; x++)
      dst[3 * x] = src[4 * x], dst[3 * x + 1] = src[4 * x + 1],
      dst[3 * x + 2] = src[4 * x + 2];
  }
}

firas_status_t rnd_scene_render(rnd_scene_t *s, const rnd_frame_t *f,
                                const unsigned char **rgb)
{
  if (!s || !f || !rgb || !f->q || f->num_joints != s->sc.num_joints)
    return FIRAS_ERR_INVALID_ARG;
  if (!firas_all_finite(f->q, f->num_joints))
    return FIRAS_ERR_NONFINITE;
  firas_status_t st = firas_fk(s->model, s->data, f->q);
  if (st != FIRAS_OK)
    return st;
  if (!OSMesaMakeCurrent(s->ctx, s->rgba, GL_UNSIGNED_BYTE, s->w, s->h))
    return FIRAS_ERR_IO;
  double tool[3];
  firas_tool(s->model, s->data, tool, NULL);
  if ((st = trail_add(s, f->k, tool)) != FIRAS_OK)
    return st;
  begin_frame(s);
  glCallList(s->floor_list);
  glEnable(GL_LIGHTING);
  draw_objects(s, f, s->objects_list, 0);
  draw_arm(s);
  draw_tool(s);
  draw_translucent(s, f);
  glDisable(GL_DEPTH_TEST); /* on top: trail, PSPs, markers */
  draw_trail(s);
  draw_psps(s, f);
  draw_markers(s, f, tool);
  glFinish();
  if (glGetError() != GL_NO_ERROR)
    return FIRAS_ERR_IO;
  read_back(s);
  overlay(s, f);
  rnd_legend(s->rgb, s->w, s->h,
             &(rnd_legend_t){.goal = f->have_goal,
                             .psps = (f->psps ? f->num_psps : s->sc.num_psps) > 0,
                             .objects = s->num_objects > 0,
                             .active = f->active && f->num_active > 0,
                             .via = f->via && f->num_via > 0});
  *rgb = s->rgb;
  return FIRAS_OK;
}
