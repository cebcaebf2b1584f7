/* --bench: render throughput and the share of PNG encoding, on the
 * embedded bench.json (a 4-joint spatial arm, compiled in by CMake: no
 * file to find at run time) or on --scenario FILE. */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "app.h"
#include "bench_scenario.h" /* bench_scenario[]: bench.json's text */

static double now_s(void) { return firas_wall_ns() * 1e-9; }

/* Times o->bench_frames frames, the first (it warms the caches) excluded. */
static rnd_outcome_t time_frames(const options_t *o, const firas_scenario_t *sc,
                                 rnd_scene_t *scene, FILE *sink, double *t_render,
                                 double *t_png)
{
  double q[FIRAS_MAX_JOINTS];
  for (int k = 0; k < o->bench_frames; k++) {
    for (int i = 0; i < sc->num_joints; i++) {
      double lo = sc->joints[i].lower, hi = sc->joints[i].upper;
      q[i] = sc->q0[i] + 0.3 * (hi - lo) / 2 * sin(0.1 * k + i);
      q[i] = fmin(fmax(q[i], lo), hi);
    }
    rnd_frame_t f = {.k = k, .utime = rnd_frame_utime(k, o->fps),
                     .num_joints = sc->num_joints, .q = q,
                     .have_goal = sc->num_ops > 0, .have_status = 1, .state = 1,
                     .distance = 0.1};
    if (sc->num_ops)
      memcpy(f.goal, sc->plan[0].goal, sizeof f.goal);
    const unsigned char *rgb;
    double t0 = now_s();
    if (rnd_scene_render(scene, &f, &rgb) != FIRAS_OK) {
      fprintf(stderr, PROG ": frame %d failed\n", k);
      return RND_FAILED;
    }
    double t1 = now_s();
    rewind(sink);
    if (rnd_png_write_stream(sink, o->width, o->height, rgb) != FIRAS_OK) {
      fprintf(stderr, PROG ": PNG encoding failed\n");
      return RND_FAILED;
    }
    double t2 = now_s();
    if (k > 0) { /* the first frame warms the caches and the JIT */
      *t_render += t1 - t0;
      *t_png += t2 - t1;
    }
  }
  return RND_DONE;
}

static void print_result(const options_t *o, double t_render, double t_png)
{
  int n = o->bench_frames - 1;
  double total = t_render + t_png;
  printf("render %dx%d: %.1f frames/s (%d frames), PNG encoding %.1f%% of the time "
         "(render %.1f ms/frame, PNG %.1f ms/frame)\n",
         o->width, o->height, total > 0 ? n / total : 0.0, n,
         total > 0 ? 100 * t_png / total : 0.0, 1e3 * t_render / n, 1e3 * t_png / n);
}

static rnd_outcome_t bench_scene(const options_t *o, const char *json, FILE *sink)
{
  firas_scenario_t *sc = calloc(1, sizeof *sc);
  firas_model_t *model = NULL;
  rnd_scene_t *scene = NULL;
  rnd_camera_t cam;
  char err[FIRAS_ERR_LEN + 64];
  rnd_outcome_t ret = RND_USER;
  double t_render = 0, t_png = 0;
  if (!sc) {
    fprintf(stderr, PROG ": out of memory or no /dev/null\n");
    goto out;
  }
  if (rnd_setup_scenario(json, o->scenario ? o->scenario : "bench", sc, &model, &cam,
                         o->width, o->height, err, sizeof err) != FIRAS_OK) {
    fprintf(stderr, PROG ": %s\n", err);
    goto out;
  }
  ret = RND_FAILED;
  if (rnd_scene_create(sc, &cam, o->width, o->height, o->envelopes, &scene, err,
                       sizeof err) != FIRAS_OK) {
    fprintf(stderr, PROG ": cannot build the scene: %s\n", err);
    goto out;
  }
  if ((ret = time_frames(o, sc, scene, sink, &t_render, &t_png)) == RND_DONE)
    print_result(o, t_render, t_png);
out:
  rnd_scene_destroy(scene);
  firas_model_destroy(model);
  free(sc);
  return ret;
}

rnd_outcome_t rnd_bench(const options_t *o)
{
  char *json = o->scenario ? rnd_read_file(o->scenario) : strdup(bench_scenario);
  if (!json) {
    fprintf(stderr, PROG ": %s: cannot read: %s\n", o->scenario ? o->scenario : "bench",
            strerror(errno));
    return RND_USER;
  }
  FILE *sink = fopen("/dev/null", "wb");
  rnd_outcome_t ret = RND_USER;
  if (!sink)
    fprintf(stderr, PROG ": out of memory or no /dev/null\n");
  else
    ret = bench_scene(o, json, sink);
  if (sink)
    fclose(sink);
  free(json);
  return ret;
}
