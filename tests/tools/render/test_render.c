/*
 * The renderer's core and its frames.
 *
 * usage: test_render unit
 *        test_render pixels SCENARIO LOG FRAMES_DIR FPS
 *
 * unit:   frame schedule, planar/spatial detection, the scenario's
 *         "camera" key, projection, text.
 * pixels: in frames rendered by firas-render from LOG, the tool point of
 *         the state at or before each frame's instant (read from the log
 *         with tools/log.c, projected with the renderer's camera for
 *         SCENARIO) has the tool's colour, the goal of the task of that
 *         instant has the goal's colour, and a pixel away from both has
 *         neither.
 */
#include "check_main.h"
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "firas/log.h"
#include "firas/model.h"
#include "firas/scenario.h"
#include "render.h"

#ifndef FIRAS_SCENARIO_DIR
#error "FIRAS_SCENARIO_DIR must name the scenarios/ directory"
#endif

static const char *g_scenario, *g_log, *g_dir;
static int g_fps;

static void load(const char *path, firas_scenario_t *sc, firas_model_t **m)
{
  char err[FIRAS_ERR_LEN];
  ck_assert_msg(firas_scenario_load(path, sc, err, sizeof err) == FIRAS_OK, "%s", err);
  ck_assert_int_eq(firas_model_create(sc, m), FIRAS_OK);
}

/* ---- unit ---------------------------------------------------------------- */

START_TEST(schedule)
{
  ck_assert_int_eq(rnd_frame_utime(0, 30), 0);
  ck_assert_int_eq(rnd_frame_utime(1, 30), 33333);
  ck_assert_int_eq(rnd_frame_utime(30, 30), 1000000);
  ck_assert_int_eq(rnd_frame_utime(7, 7), 1000000);
  ck_assert_int_eq(rnd_first_frame(0, 30), 0);
  ck_assert_int_eq(rnd_first_frame(1, 30), 1);
  ck_assert_int_eq(rnd_first_frame(33333, 30), 1);
  ck_assert_int_eq(rnd_first_frame(33334, 30), 2);
  /* first frame: the smallest k whose instant is at or after u */
  for (int64_t u = 0; u < 200000; u += 977) {
    int64_t k = rnd_first_frame(u, 30);
    ck_assert(rnd_frame_utime(k, 30) >= u);
    ck_assert(k == 0 || rnd_frame_utime(k - 1, 30) < u);
  }
}
END_TEST

START_TEST(planar_detection)
{
  static firas_scenario_t sc;
  firas_model_t *m;
  double a[3];
  int planar;
  load(FIRAS_SCENARIO_DIR "/theta4.json", &sc, &m);
  ck_assert_int_eq(rnd_is_planar(&sc, m, &planar, a), FIRAS_OK);
  ck_assert_int_eq(planar, 1);
  ck_assert(fabs(fabs(a[1]) - 1) < 1e-12);
  firas_model_destroy(m);
  load(FIRAS_SCENARIO_DIR "/rotheta2.json", &sc, &m); /* R, prismatic in plane, R */
  ck_assert_int_eq(rnd_is_planar(&sc, m, &planar, a), FIRAS_OK);
  ck_assert_int_eq(planar, 1);
  firas_model_destroy(m);
  load(FIRAS_SCENARIO_DIR "/ram.json", &sc, &m);
  ck_assert_int_eq(rnd_is_planar(&sc, m, &planar, a), FIRAS_OK);
  ck_assert_int_eq(planar, 0);
  ck_assert_int_eq(rnd_is_planar(NULL, m, &planar, a), FIRAS_ERR_INVALID_ARG);
  firas_model_destroy(m);
}
END_TEST

START_TEST(default_camera)
{
  static firas_scenario_t sc;
  firas_model_t *m;
  rnd_camera_t c;
  /* planar theta4 (axes along y): seen along y, world x to the right, z up */
  load(FIRAS_SCENARIO_DIR "/theta4.json", &sc, &m);
  ck_assert_int_eq(rnd_camera_default(&sc, m, 960, 720, &c), FIRAS_OK);
  ck_assert(fabs(c.eye[0] - c.target[0]) < 1e-9 && fabs(c.eye[2] - c.target[2]) < 1e-9);
  ck_assert(c.eye[1] < c.target[1]);
  double px0, py0, px1, py1, o[3] = {0, 0, 0}, x[3] = {0.5, 0, 0}, z[3] = {0, 0, 0.5};
  ck_assert(rnd_project(&c, 960, 720, o, &px0, &py0));
  ck_assert(rnd_project(&c, 960, 720, x, &px1, &py1));
  ck_assert(px1 > px0 + 50 && fabs(py1 - py0) < 1e-6);
  ck_assert(rnd_project(&c, 960, 720, z, &px1, &py1));
  ck_assert(py1 < py0 - 50 && fabs(px1 - px0) < 1e-6);
  /* the whole reach is in view: the tool at q0 and any stretched pose */
  ck_assert(px0 > 0 && px0 < 960 && py0 > 0 && py0 < 720);
  firas_model_destroy(m);
  /* spatial ram: from +x, -y, above */
  load(FIRAS_SCENARIO_DIR "/ram.json", &sc, &m);
  ck_assert_int_eq(rnd_camera_default(&sc, m, 960, 720, &c), FIRAS_OK);
  ck_assert(c.eye[0] > c.target[0] && c.eye[1] < c.target[1] && c.eye[2] > c.target[2]);
  firas_model_destroy(m);
}
END_TEST

START_TEST(camera_key)
{
  /* The loader validates the "camera" key (tests/data/bad/camera_*.json);
   * here the camera it gives looks where it says. */
  const firas_camera_spec_t spec = {.given = 1, .eye = {2, -3, 1},
                                    .target = {0, 0, 0.5}, .fov_deg = 30};
  rnd_camera_t c;
  rnd_camera_from_spec(&spec, &c);
  ck_assert(c.eye[0] == 2 && c.eye[1] == -3 && c.eye[2] == 1 && c.target[2] == 0.5);
  ck_assert(c.fovy_deg == 30);
  ck_assert(fabs(c.up[0] * 2 + c.up[1] * -3 + c.up[2] * 0.5) < 1e-12 || c.up[2] > 0);
  double px, py;
  ck_assert(rnd_project(&c, 960, 720, c.target, &px, &py));
  ck_assert(fabs(px - 480) < 1e-9 && fabs(py - 360) < 1e-9);
  /* A point above the target is above the image centre. */
  const double above[3] = {0, 0, 0.8};
  ck_assert(rnd_project(&c, 960, 720, above, &px, &py));
  ck_assert(py < 360);
}
END_TEST

START_TEST(text)
{
  unsigned char img[3 * 40 * 10] = {0}, white[3] = {255, 255, 255};
  int w = rnd_text(img, 40, 10, 0, 0, 1, white, "T1");
  ck_assert_int_eq(w, 12);
  ck_assert_int_eq(rnd_text_width("T1", 1), 11);
  /* T's top bar: row 0, columns 0..4 lit; column 5 (the gap) dark */
  for (int x = 0; x < 5; x++)
    ck_assert_int_eq(img[3 * x], 255);
  ck_assert_int_eq(img[3 * 5], 0);
  /* T's stem at column 2, rows 1..6; not at column 0 */
  for (int y = 1; y < 7; y++) {
    ck_assert_int_eq(img[3 * (y * 40 + 2)], 255);
    ck_assert_int_eq(img[3 * (y * 40 + 0)], 0);
  }
}
END_TEST

/* ---- pixels -------------------------------------------------------------- */

static int pixel_is(const unsigned char *rgb, int w, int h, double px, double py,
                    int r, int g, int b)
{
  int x = (int)floor(px), y = (int)floor(py);
  if (x < 0 || y < 0 || x >= w || y >= h)
    return 0;
  const unsigned char *p = rgb + 3 * ((size_t)y * w + x);
  return abs(p[0] - r) <= 2 && abs(p[1] - g) <= 2 && abs(p[2] - b) <= 2;
}

static int count_colour(const unsigned char *rgb, int w, int h, int r, int g, int b)
{
  int n = 0;
  for (int y = 0; y < h; y++)
    for (int x = 0; x < w; x++)
      n += pixel_is(rgb, w, h, x, y, r, g, b);
  return n;
}

/* The decision layer: a frame with via-points and an active object shows
 * the via colour at each via-point and the active set's outline; the same
 * frame without them shows neither colour anywhere. */
START_TEST(via_points_and_active_set)
{
  static firas_scenario_t sc;
  firas_model_t *m;
  char path[4096];
  snprintf(path, sizeof path, "%s/deep_trap.json", FIRAS_SCENARIO_DIR);
  load(path, &sc, &m);
  rnd_camera_t cam;
  const int w = 320, h = 240;
  ck_assert_int_eq(rnd_camera_default(&sc, m, w, h, &cam), FIRAS_OK);
  rnd_scene_t *scene = NULL;
  char err[256] = "";
  ck_assert_msg(rnd_scene_create(&sc, &cam, w, h, 0, &scene, err, sizeof err) == FIRAS_OK,
                "%s", err);
  static const double via[3][3] = {{0.5, 0, 0.15}, {0.7, 0, 0.05}, {0.8, 0, 0.2}};
  static const int32_t active[1] = {0};
  rnd_frame_t f = {.k = 0, .utime = 0, .num_joints = sc.num_joints, .q = sc.q0,
                   .num_via = 3, .via = via, .num_active = 1, .active = active};
  const unsigned char *rgb;
  ck_assert_int_eq(rnd_scene_render(scene, &f, &rgb), FIRAS_OK);
  for (int i = 0; i < 3; i++) {
    double px, py;
    ck_assert(rnd_project(&cam, w, h, via[i], &px, &py));
    ck_assert_msg(pixel_is(rgb, w, h, px, py, RND_VIA_RGB), "via-point %d not drawn", i);
  }
  ck_assert_int_gt(count_colour(rgb, w, h, RND_ACTIVE_RGB), 50);
  f.k = 1, f.num_via = 0, f.via = NULL, f.num_active = 0, f.active = NULL;
  ck_assert_int_eq(rnd_scene_render(scene, &f, &rgb), FIRAS_OK);
  ck_assert_int_eq(count_colour(rgb, w, h, RND_VIA_RGB), 0);
  ck_assert_int_eq(count_colour(rgb, w, h, RND_ACTIVE_RGB), 0);
  rnd_scene_destroy(scene);
  firas_model_destroy(m);
}
END_TEST

START_TEST(tool_and_goal_pixels)
{
  static firas_scenario_t sc;
  firas_model_t *m;
  firas_data_t *d;
  load(g_scenario, &sc, &m);
  ck_assert_int_eq(firas_data_create(m, &d), FIRAS_OK);
  rnd_camera_t cam;
  const int has = sc.camera.given;
  if (has)
    rnd_camera_from_spec(&sc.camera, &cam);
  firas_log_t *log;
  ck_assert_int_eq(firas_log_load(g_log, "", &log), FIRAS_OK);
  ck_assert_int_gt(log->num_states, 1);
  int64_t last_k = log->states[log->num_states - 1].utime * g_fps / 1000000;
  int checked = 0, goals = 0;
  for (int64_t k = 0; k <= last_k; k += 3) {
    int64_t t = rnd_frame_utime(k, g_fps);
    const firas_arm_state_t *s = NULL;
    for (int i = 0; i < log->num_states && log->states[i].utime <= t; i++)
      s = &log->states[i];
    ck_assert_ptr_nonnull(s);
    const firas_exec_task_t *task = NULL;
    for (int i = 0; i < log->num_tasks; i++)
      if (log->tasks[i].utime <= t)
        task = &log->tasks[i];
    char path[4096];
    snprintf(path, sizeof path, "%s/frame_%06lld.png", g_dir, (long long)k);
    int w, h;
    unsigned char *rgb;
    ck_assert_msg(rnd_png_read(path, &w, &h, &rgb) == FIRAS_OK, "cannot read %s", path);
    if (!has)
      ck_assert_int_eq(rnd_camera_default(&sc, m, w, h, &cam), FIRAS_OK);
    double x[3], px, py, gx = -1e9, gy = -1e9;
    ck_assert_int_eq(firas_fk(m, d, s->q), FIRAS_OK);
    ck_assert_int_eq(firas_tool(m, d, x, NULL), FIRAS_OK);
    ck_assert(rnd_project(&cam, w, h, x, &px, &py));
    ck_assert_msg(pixel_is(rgb, w, h, px, py, RND_TOOL_RGB),
                  "frame %lld: pixel (%.1f, %.1f) of the tool at [%.3f %.3f %.3f] "
                  "is not the tool's colour", (long long)k, px, py, x[0], x[1], x[2]);
    /* the tool marker is small: 3 radii away the tool colour is gone */
    double off = 3 * RND_TOOL_MARKER_PX;
    ck_assert(!pixel_is(rgb, w, h, px + off, py, RND_TOOL_RGB));
    ck_assert(!pixel_is(rgb, w, h, px, py + off, RND_TOOL_RGB));
    if (task && rnd_project(&cam, w, h, task->goal, &gx, &gy) &&
        hypot(gx - px, gy - py) > 3 * (RND_TOOL_MARKER_PX + RND_GOAL_MARKER_PX)) {
      ck_assert_msg(pixel_is(rgb, w, h, gx, gy, RND_GOAL_RGB),
                    "frame %lld: the goal's pixel (%.1f, %.1f) is not the goal's colour",
                    (long long)k, gx, gy);
      goals++;
    }
    free(rgb);
    checked++;
  }
  ck_assert_int_ge(checked, 5);
  ck_assert_int_ge(goals, 3);
  firas_log_destroy(log);
  firas_data_destroy(d);
  firas_model_destroy(m);
}
END_TEST

/* A frame's OBJECTS: an object is drawn where they put it and not at all
 * when absent (moving.json's block, rendered directly). */
static void rgb_at(const unsigned char *rgb, int w, double px, double py, unsigned char out[3])
{
  const int x = (int)lround(px), y = (int)lround(py);
  memcpy(out, rgb + 3 * ((size_t)y * (size_t)w + (size_t)x), 3);
}

START_TEST(moving_objects_drawn_where_they_are)
{
  static firas_scenario_t sc;
  firas_model_t *m;
  load(FIRAS_SCENARIO_DIR "/moving.json", &sc, &m);
  const int w = 320, h = 240;
  rnd_camera_t cam;
  ck_assert_int_eq(rnd_camera_default(&sc, m, w, h, &cam), FIRAS_OK);
  rnd_scene_t *s;
  char err[256];
  ck_assert_msg(rnd_scene_create(&sc, &cam, w, h, 0, &s, err, sizeof err) == FIRAS_OK, "%s", err);
  const double *rest = sc.objects[0].primitives[0].pose.xyz, d[3] = {-0.5, 0.8, 0.4};
  const double there[3] = {rest[0] + d[0], rest[1] + d[1], rest[2] + d[2]};
  double rx, ry, tx, ty;
  ck_assert(rnd_project(&cam, w, h, rest, &rx, &ry) && rnd_project(&cam, w, h, there, &tx, &ty));
  static firas_object_poses_t p;
  memset(&p, 0, sizeof p);
  p.num_objects = sc.num_objects;
  for (int i = 0; i < sc.num_objects; i++)
    p.present[i] = 1, p.quaternion[i][0] = 1;
  unsigned char pix[3][2][3]; /* [as given, moved, absent][at rest, there] */
  for (int c = 0; c < 3; c++) {
    memcpy(p.displacement[0], d, sizeof d);
    p.present[0] = c != 2;
    rnd_frame_t f = {.k = c, .utime = 0, .num_joints = sc.num_joints, .q = sc.q0,
                     .objects = c == 0 ? NULL : &p};
    const unsigned char *rgb;
    ck_assert_int_eq(rnd_scene_render(s, &f, &rgb), FIRAS_OK);
    rgb_at(rgb, w, rx, ry, pix[c][0]);
    rgb_at(rgb, w, tx, ty, pix[c][1]);
  }
  ck_assert(memcmp(pix[0][0], pix[1][0], 3) != 0); /* moved away from its rest pose */
  ck_assert(memcmp(pix[1][0], pix[2][0], 3) == 0); /* ... where it is as absent */
  ck_assert(memcmp(pix[1][1], pix[2][1], 3) != 0); /* drawn there, and not when absent */
  ck_assert(memcmp(pix[0][1], pix[2][1], 3) == 0);
  rnd_scene_destroy(s);
  firas_model_destroy(m);
}
END_TEST

int firas_test_args(int argc, char **argv, const char **only_case)
{
  if (argc == 2 && !strcmp(argv[1], "unit")) {
    *only_case = "unit";
    return -1;
  }
  if (argc == 6 && !strcmp(argv[1], "pixels")) {
    g_scenario = argv[2], g_log = argv[3], g_dir = argv[4], g_fps = atoi(argv[5]);
    *only_case = "pixels";
    return -1;
  }
  fprintf(stderr, "usage: test_render unit | pixels SCENARIO LOG DIR FPS\n");
  return 2;
}

/* The default view frames the arm: at q0 every joint, link tip and the
 * tool, and every goal, are inside the frame, and the arm spans at least
 * this much of the frame's height or width (framing the whole reach, as it
 * did, gave theta4 37 %, ram 17 %; theta4_enclosure, framed by its
 * enclosure, 33 % either way). */
START_TEST(framing)
{
  static const char *const names[] = {"theta4.json", "ram.json", "theta4_enclosure.json"};
  static const double least[] = {0.45, 0.25, 0.30};
  for (int n = 0; n < 3; n++) {
    static firas_scenario_t sc;
    firas_model_t *m;
    firas_data_t *d;
    char path[4096];
    snprintf(path, sizeof path, "%s/%s", FIRAS_SCENARIO_DIR, names[n]);
    load(path, &sc, &m);
    ck_assert_int_eq(firas_data_create(m, &d), FIRAS_OK);
    ck_assert_int_eq(firas_fk(m, d, sc.q0), FIRAS_OK);
    const int w = 960, h = 720;
    rnd_camera_t cam;
    ck_assert_int_eq(rnd_camera_default(&sc, m, w, h, &cam), FIRAS_OK);
    double pts[2 * FIRAS_MAX_JOINTS + 1 + FIRAS_MAX_PLAN][3], R[9];
    int np = 0;
    for (int i = 0; i < sc.num_joints; i++) {
      firas_link_pose(m, d, i, R, pts[np++]);
      firas_point_position(m, d, i, sc.joints[i].tip, pts[np++]);
    }
    firas_tool(m, d, pts[np++], NULL);
    int arm = np;
    for (int i = 0; i < sc.num_ops; i++)
      memcpy(pts[np++], sc.plan[i].goal, sizeof pts[0]);
    double x0 = 1e9, x1 = -1e9, y0 = 1e9, y1 = -1e9;
    for (int k = 0; k < np; k++) {
      double px, py;
      ck_assert(rnd_project(&cam, w, h, pts[k], &px, &py));
      ck_assert_msg(px >= 0 && px < w && py >= 0 && py < h, "%s: point %d at (%.0f, %.0f)",
                    names[n], k, px, py);
      if (k < arm)
        x0 = fmin(x0, px), x1 = fmax(x1, px), y0 = fmin(y0, py), y1 = fmax(y1, py);
    }
    double span = fmax((x1 - x0) / w, (y1 - y0) / h);
    ck_assert_msg(span >= least[n], "%s: the arm spans %.0f%% of the frame, less than %.0f%%",
                  names[n], 100 * span, 100 * least[n]);
    firas_data_destroy(d);
    firas_model_destroy(m);
  }
}
END_TEST

/* Magenta (the tool point's colour) pixels in the w x h box at (x0, y0). */
static int tool_colour_in(const unsigned char *rgb, int w, int h, int x0, int y0, int bw, int bh)
{
  int n = 0;
  for (int y = y0; y < y0 + bh; y++)
    for (int x = x0; x < x0 + bw; x++)
      n += pixel_is(rgb, w, h, x, y, RND_TOOL_RGB);
  return n;
}

/* The legend (bottom left: a tool-point swatch among its entries) and the
 * clearance scale (bottom right: rnd_psp_colour at 0.5) on a frame large
 * enough; neither on a small one; the font scales with the height. */
START_TEST(legend_and_scale)
{
  ck_assert_int_eq(rnd_text_scale(320, 240), 1);
  ck_assert_int_eq(rnd_text_scale(960, 720), 2);
  ck_assert_int_eq(rnd_text_scale(1920, 1440), 4);
  static firas_scenario_t sc;
  firas_model_t *m;
  load(FIRAS_SCENARIO_DIR "/obstacle.json", &sc, &m);
  ck_assert_int_gt(sc.num_objects, 0);
  float mid[3];
  rnd_psp_colour(1, 0.5, mid);
  for (int big = 0; big < 2; big++) {
    const int w = big ? 960 : 320, h = big ? 720 : 240;
    rnd_camera_t cam;
    ck_assert_int_eq(rnd_camera_default(&sc, m, w, h, &cam), FIRAS_OK);
    rnd_scene_t *s;
    char err[256];
    ck_assert_msg(rnd_scene_create(&sc, &cam, w, h, 0, &s, err, sizeof err) == FIRAS_OK, "%s", err);
    rnd_frame_t f = {.k = 0, .utime = 0, .num_joints = sc.num_joints, .q = sc.q0};
    const unsigned char *rgb;
    ck_assert_int_eq(rnd_scene_render(s, &f, &rgb), FIRAS_OK);
    int swatch = tool_colour_in(rgb, w, h, 0, h - 120, 40, 120);
    int scale = count_colour(rgb, w, h, (int)lroundf(255 * mid[0]), (int)lroundf(255 * mid[1]),
                             (int)lroundf(255 * mid[2]));
    if (big) {
      ck_assert_msg(swatch >= 49, "legend: %d tool-coloured pixels bottom left", swatch);
      ck_assert_msg(scale >= 14, "clearance scale: %d pixels of its middle colour", scale);
    } else {
      ck_assert_int_eq(swatch, 0);
    }
    rnd_scene_destroy(s);
  }
  firas_model_destroy(m);
}
END_TEST

/* The markers drawn on top grow with a frame rendered for print: the tool
 * point's disc covers four times the pixels at 1920 x 1440 as at 960 x 720
 * (twice the radius), as the text does. */
START_TEST(markers_scale)
{
  static firas_scenario_t sc;
  firas_model_t *m;
  firas_data_t *d;
  load(FIRAS_SCENARIO_DIR "/theta4.json", &sc, &m);
  ck_assert_int_eq(firas_data_create(m, &d), FIRAS_OK);
  ck_assert_int_eq(firas_fk(m, d, sc.q0), FIRAS_OK);
  double tool[3];
  firas_tool(m, d, tool, NULL);
  int disc[2];
  for (int big = 0; big < 2; big++) {
    const int w = big ? 1920 : 960, h = big ? 1440 : 720;
    rnd_camera_t cam;
    ck_assert_int_eq(rnd_camera_default(&sc, m, w, h, &cam), FIRAS_OK);
    rnd_scene_t *s;
    char err[256];
    ck_assert_msg(rnd_scene_create(&sc, &cam, w, h, 0, &s, err, sizeof err) == FIRAS_OK, "%s", err);
    rnd_frame_t f = {.k = 0, .utime = 0, .num_joints = sc.num_joints, .q = sc.q0};
    const unsigned char *rgb;
    ck_assert_int_eq(rnd_scene_render(s, &f, &rgb), FIRAS_OK);
    double px, py;
    ck_assert(rnd_project(&cam, w, h, tool, &px, &py));
    int r = 4 * RND_TOOL_MARKER_PX * (big + 1);
    disc[big] = tool_colour_in(rgb, w, h, (int)px - r, (int)py - r, 2 * r, 2 * r);
    rnd_scene_destroy(s);
  }
  ck_assert_msg(disc[1] > 3 * disc[0] && disc[1] < 5 * disc[0],
                "tool disc: %d pixels at 960 x 720, %d at 1920 x 1440", disc[0], disc[1]);
  firas_data_destroy(d);
  firas_model_destroy(m);
}
END_TEST

const firas_tcase_t firas_tcases[] = {
    {"render", "unit", 60, NULL, NULL,
     {FIRAS_TEST(schedule), FIRAS_TEST(planar_detection), FIRAS_TEST(default_camera), FIRAS_TEST(camera_key), FIRAS_TEST(text),
      FIRAS_TEST(moving_objects_drawn_where_they_are), FIRAS_TEST(via_points_and_active_set),
      FIRAS_TEST(legend_and_scale), FIRAS_TEST(framing), FIRAS_TEST(markers_scale)}},
    {"render", "pixels", 60, NULL, NULL, {FIRAS_TEST(tool_and_goal_pixels)}},
    {NULL}};
