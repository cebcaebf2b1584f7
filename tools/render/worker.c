/* The render thread: waits for the scenario, builds the scene (it owns the
 * OSMesa context) and draws the frames the scheduler finishes, in order,
 * into DIR/PREFIX%06d.png. */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "app.h"

char *rnd_read_file(const char *path)
{
  FILE *f = fopen(path, "rb");
  if (!f)
    return NULL;
  size_t cap = 1 << 16, n = 0;
  char *b = malloc(cap);
  while (b) {
    size_t r = fread(b + n, 1, cap - n - 1, f);
    n += r;
    if (n < cap - 1)
      break;
    char *nb = realloc(b, cap *= 2);
    if (!nb)
      free(b);
    b = nb;
  }
  fclose(f);
  if (b)
    b[n] = 0;
  return b;
}

firas_status_t rnd_setup_scenario(const char *json, const char *source,
                                  firas_scenario_t *sc, firas_model_t **model,
                                  rnd_camera_t *cam, int w, int h, char *err,
                                  size_t err_len)
{
  char e[FIRAS_ERR_LEN];
  firas_status_t st = firas_scenario_parse(json, source, sc, e, sizeof e);
  if (st != FIRAS_OK) {
    snprintf(err, err_len, "%s", e);
    return st;
  }
  if ((st = firas_model_create(sc, model)) != FIRAS_OK) {
    snprintf(err, err_len, "%s: cannot build the model: %s", source, firas_strerror(st));
    return st;
  }
  if (sc->camera.given)
    rnd_camera_from_spec(&sc->camera, cam);
  else if ((st = rnd_camera_default(sc, *model, w, h, cam)) != FIRAS_OK) {
    snprintf(err, err_len, "%s: no default camera: %s", source, firas_strerror(st));
    return st;
  }
  return FIRAS_OK;
}

/* The first failure stops the run; later ones are not reported. */
static void fail(app_t *a, rnd_outcome_t code, const char *msg)
{
  pthread_mutex_lock(&a->mu);
  if (!a->failed) {
    a->failed = code;
    snprintf(a->fail_msg, sizeof a->fail_msg, "%s", msg);
  }
  pthread_mutex_unlock(&a->mu);
}

/* The scenario's JSON (malloc'd): the bus's, else (log: at its end; live:
 * at once) the --scenario file; NULL once failed. */
static char *scenario_json(app_t *a, const char **source)
{
  char *json = NULL;
  *source = "SCENARIO";
  pthread_mutex_lock(&a->mu);
  while (!a->scn_json && !a->producer_done && !(a->o.live && a->o.scenario))
    pthread_cond_wait(&a->cv, &a->mu);
  if (a->scn_json)
    json = strdup(a->scn_json);
  int have_jobs = a->ready_head != NULL;
  pthread_mutex_unlock(&a->mu);
  if (json) {
    if (a->o.scenario)
      fprintf(stderr, PROG ": the %s carries its SCENARIO: --scenario %s not used\n",
              a->o.live ? "bus" : "log", a->o.scenario);
    return json;
  }
  if (!a->o.scenario) {
    if (have_jobs || a->num_states)
      fail(a, RND_USER, a->o.live ? "no SCENARIO on the bus: give --scenario FILE"
                                  : "the log has no SCENARIO message: give --scenario FILE");
    else
      fail(a, RND_USER, a->o.live ? "nothing received (no ARM_STATE, no SCENARIO)"
                                  : "the log has no ARM_STATE and no SCENARIO");
    return NULL;
  }
  if (!(json = rnd_read_file(a->o.scenario))) {
    char err[PATH_MAX + FIRAS_ERR_LEN];
    snprintf(err, sizeof err, "%s: cannot read: %s", a->o.scenario, strerror(errno));
    fail(a, RND_USER, err);
    return NULL;
  }
  *source = a->o.scenario;
  return json;
}

/* The next finished frame, or NULL: no more, or the run failed. */
static job_t *next_job(app_t *a)
{
  pthread_mutex_lock(&a->mu);
  while (!a->ready_head && !a->producer_done && !a->failed)
    pthread_cond_wait(&a->cv, &a->mu);
  job_t *j = a->ready_head;
  if (j) {
    a->ready_head = j->next;
    if (!a->ready_head)
      a->ready_tail = NULL;
  }
  int stop = a->failed;
  pthread_mutex_unlock(&a->mu);
  if (!j || stop) {
    free(j);
    return NULL;
  }
  return j;
}

/* Draws and writes frame j. @return RND_DONE, or why not (said by fail) */
static rnd_outcome_t draw_job(app_t *a, const firas_scenario_t *sc, rnd_scene_t *scene,
                              const job_t *j)
{
  char err[PATH_MAX + FIRAS_ERR_LEN];
  if (j->n != sc->num_joints) {
    snprintf(err, sizeof err, "ARM_STATE has %d joints, the scenario %s %d", j->n,
             sc->name, sc->num_joints);
    fail(a, RND_USER, err);
    return RND_USER;
  }
  rnd_frame_t f = {.k = j->k, .utime = j->t_us, .num_joints = j->n, .q = j->q,
                   .objects = j->have_objects ? &j->objects : NULL};
  if (j->task) {
    f.have_goal = 1;
    memcpy(f.goal, j->task->goal, sizeof f.goal);
    f.num_psps = j->task->num_psps;
    f.psps = j->task->psps;
  }
  if (j->have_plan) {
    f.num_via = j->plan.num_via, f.via = j->plan.via;
    f.num_active = j->plan.num_active, f.active = j->plan.active;
  }
  if (j->have_status) {
    f.have_status = 1, f.state = j->st.state, f.distance = j->st.distance;
    f.have_clearance = j->st.have_clearance, f.min_clearance = j->st.min_clearance;
  }
  const unsigned char *rgb;
  char path[PATH_MAX];
  firas_status_t st = rnd_scene_render(scene, &f, &rgb);
  snprintf(path, sizeof path, "%s/%s%06lld.png", a->o.out, a->o.frame_prefix,
           (long long)j->k);
  if (st == FIRAS_OK)
    st = rnd_png_write(path, a->o.width, a->o.height, rgb);
  if (st != FIRAS_OK) {
    snprintf(err, sizeof err, "frame %lld (%s): %s", (long long)j->k, path,
             firas_strerror(st));
    fail(a, RND_FAILED, err);
    return RND_FAILED;
  }
  if (a->frames++ == 0)
    a->first_k = j->k;
  a->last_k = j->k;
  return RND_DONE;
}

/* Scenario, model, camera and scene; *scene NULL once failed. */
static void build(app_t *a, firas_scenario_t *sc, firas_model_t **model,
                  rnd_scene_t **scene)
{
  const char *source;
  char *json = scenario_json(a, &source);
  char err[PATH_MAX + FIRAS_ERR_LEN], serr[FIRAS_ERR_LEN];
  rnd_camera_t cam;
  if (!json)
    return;
  if (rnd_setup_scenario(json, source, sc, model, &cam, a->o.width, a->o.height, err,
                         sizeof err) != FIRAS_OK) {
    fail(a, RND_USER, err);
  } else if (rnd_scene_create(sc, &cam, a->o.width, a->o.height, a->o.envelopes, scene,
                              serr, sizeof serr) != FIRAS_OK) {
    snprintf(err, sizeof err, "cannot build the scene: %s", serr);
    fail(a, RND_FAILED, err);
  }
  free(json);
}

void *rnd_worker(void *user)
{
  app_t *a = user;
  firas_scenario_t *sc = calloc(1, sizeof *sc);
  firas_model_t *model = NULL;
  rnd_scene_t *scene = NULL;
  if (!sc)
    fail(a, RND_FAILED, "out of memory");
  else
    build(a, sc, &model, &scene);
  job_t *j;
  while (scene && (j = next_job(a))) {
    rnd_outcome_t r = draw_job(a, sc, scene, j);
    free(j);
    if (r != RND_DONE)
      break;
  }
  rnd_scene_destroy(scene);
  firas_model_destroy(model);
  free(sc);
  pthread_mutex_lock(&a->mu);
  a->producer_done = 1; /* nothing more is taken: let the queue drain */
  pthread_mutex_unlock(&a->mu);
  return NULL;
}
