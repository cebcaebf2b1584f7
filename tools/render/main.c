/* firas-render: the scene off-screen (OSMesa) as a PNG sequence at a frame
 * rate of SIM time, from a log (LCM's file:// provider at full speed) or
 * live from the bus (which is also what lcm-logplayer replays into).
 *
 * Frame k is the instant t_k = floor(k * 1e6 / fps) us of sim time and
 * shows the latest ARM_STATE with utime <= t_k, the latest EXEC_TASK and
 * EXEC_STATUS with utime <= t_k (in arrival order). Frames run from the
 * first instant at or after the first state to the last instant at or
 * before the last state: a run logged from utime 0 to D us gives
 * floor(D * fps / 1e6) + 1 frames, named PREFIX%06d.png by k.
 *
 * Threads: the main thread receives and schedules (it never renders, so
 * a live bus is read while frames are drawn); one render thread owns the
 * OSMesa context and writes the PNGs, in frame order. */
#include <errno.h>
#include <getopt.h>
#include <lcm/eventlog.h>
#include <lcm/lcm.h>
#include <limits.h>
#include <math.h>
#include <pthread.h>
#include <signal.h>
#include <spawn.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "firas/bus.h"
#include "firas/task.h"
#include "firas_arm_state_t.h"
#include "firas_exec_status_t.h"
#include "firas_exec_task_t.h"
#include "render.h"
#include "firas_scenario_msg_t.h"

#define PROG "firas-render"
/* A frame is finalised once states reach this far past its instant, so
 * that an EXEC_TASK/EXEC_STATUS of that instant arriving a little after
 * the next state (another process) is still taken into account. */
#define FRAME_LAG_US 50000

extern char **environ;

typedef struct {
  const char *log, *out, *scenario, *prefix, *frame_prefix, *url;
  int live, fps, width, height, envelopes, mp4, bench, bench_frames;
  double idle_s;
} options_t;

typedef struct {
  int64_t utime;
  int8_t state;
  double distance;
  int have_clearance;
  double min_clearance;
} status_sum_t;

typedef struct {
  int64_t utime, task_id;
  double goal[3];
  int num_psps;
  firas_psp_spec_t *psps;
} task_entry_t;

typedef struct job {
  int64_t k, t_us;
  int n;
  double q[FIRAS_MAX_JOINTS];
  const task_entry_t *task; /* owned by the app, never freed before the end */
  int have_status;
  status_sum_t st;
  struct job *next;
} job_t;

typedef struct {
  options_t o;
  char ch_state[FIRAS_CHANNEL_MAX], ch_task[FIRAS_CHANNEL_MAX],
      ch_status[FIRAS_CHANNEL_MAX], ch_scn[FIRAS_CHANNEL_MAX];
  /* received (main thread only, except scn_json: under mu) */
  task_entry_t **tasks;
  int num_tasks, cap_tasks;
  status_sum_t *stats;
  int num_stats, cap_stats;
  int have_last, n_last;
  int64_t last_utime, next_k;
  double last_q[FIRAS_MAX_JOINTS];
  job_t *pend_head, *pend_tail;
  int64_t invalid, out_of_order, num_states, last_state_ns;
  /* shared with the render thread */
  pthread_mutex_t mu;
  pthread_cond_t cv;
  job_t *ready_head, *ready_tail;
  int producer_done;
  char *scn_json;
  int scn_differs;
  /* render thread results */
  int64_t frames, first_k, last_k;
  int failed; /* 1 runtime, 2 user error */
  char fail_msg[PATH_MAX + FIRAS_ERR_LEN];
} app_t;

static volatile sig_atomic_t g_stop;
static void on_signal(int sig) { (void)sig; g_stop = 1; }

static void usage(FILE *f)
{
  fprintf(f,
      "usage: " PROG " --log RUN.lcmlog --out DIR [options]\n"
      "       " PROG " --live --out DIR [options]\n"
      "       " PROG " --bench [--size WxH] [--frames N] [--scenario FILE]\n"
      "Renders a run off-screen (OSMesa) into DIR/PREFIX%%06d.png, frame k at\n"
      "sim time k/fps showing the latest ARM_STATE at or before it.\n"
      "  --log FILE          read an lcm-logger log (LCM file:// provider, full speed)\n"
      "  --live              subscribe to the bus (a run, or lcm-logplayer replaying)\n"
      "  --out DIR           where the frames go (created if missing)\n"
      "  --fps N             frames per second of sim time, 1..1000 (default 30)\n"
      "  --size WxH          frame size in pixels (default 960x720)\n"
      "  --frame-prefix P    frame file names P%%06d.png (default frame_)\n"
      "  --prefix P          channel prefix (P + ARM_STATE, ...), as the other levels\n"
      "  --envelopes         draw each object's influence envelope (translucent)\n"
      "  --scenario FILE     scenario to use when the log/bus carries no SCENARIO\n"
      "                      (live: used at once; a later SCENARIO must agree)\n"
      "  --mp4               also DIR/P.mp4 with ffmpeg, when ffmpeg is on PATH\n"
      "  --lcm-url URL       live: the bus (default: LCM_DEFAULT_URL)\n"
      "  --idle S            live: stop S seconds (wall) after the last ARM_STATE\n"
      "                      (default: run until SIGINT/SIGTERM)\n"
      "  --bench             render throughput and PNG encoding share, then exit\n"
      "  --frames N          frames for --bench (default 90)\n"
      "Exit status: 0 done, 1 rendering failed, 2 bad arguments or input.\n");
}

static int die2(const char *msg)
{
  fprintf(stderr, PROG ": %s\n", msg);
  return 2;
}

/* ---- scenario ----------------------------------------------------------- */

static char *read_file(const char *path)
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

/* Scenario, model and camera from JSON text. */
static int setup_scenario(const char *json, const char *source,
                          firas_scenario_t *sc, firas_model_t **model,
                          rnd_camera_t *cam, int w, int h, char *err,
                          size_t err_len)
{
  char e[FIRAS_ERR_LEN];
  firas_status_t st = firas_scenario_parse(json, source, sc, e, sizeof e);
  if (st != FIRAS_OK) {
    snprintf(err, err_len, "%s", e);
    return -1;
  }
  if ((st = firas_model_create(sc, model)) != FIRAS_OK) {
    snprintf(err, err_len, "%s: cannot build the model: %s", source, firas_strerror(st));
    return -1;
  }
  if (sc->camera.given)
    rnd_camera_from_spec(&sc->camera, cam);
  else if ((st = rnd_camera_default(sc, *model, w, h, cam)) != FIRAS_OK) {
    snprintf(err, err_len, "%s: no default camera: %s", source, firas_strerror(st));
    return -1;
  }
  return 0;
}

/* ---- the render thread --------------------------------------------------- */

static void fail(app_t *a, int code, const char *msg)
{
  pthread_mutex_lock(&a->mu);
  if (!a->failed) {
    a->failed = code;
    snprintf(a->fail_msg, sizeof a->fail_msg, "%s", msg);
  }
  pthread_mutex_unlock(&a->mu);
}

static void *render_thread(void *user)
{
  app_t *a = user;
  firas_scenario_t *sc = calloc(1, sizeof *sc);
  firas_model_t *model = NULL;
  rnd_scene_t *scene = NULL;
  rnd_camera_t cam;
  char err[PATH_MAX + FIRAS_ERR_LEN];
  if (!sc) {
    fail(a, 1, "out of memory");
    return NULL;
  }
  /* Wait for a scenario: the bus's, else (log: at its end; live: at once)
   * the --scenario file. */
  char *json = NULL;
  const char *source = "SCENARIO";
  pthread_mutex_lock(&a->mu);
  while (!a->scn_json && !a->producer_done && !(a->o.live && a->o.scenario))
    pthread_cond_wait(&a->cv, &a->mu);
  if (a->scn_json)
    json = strdup(a->scn_json);
  int have_jobs = a->ready_head != NULL;
  pthread_mutex_unlock(&a->mu);
  if (!json) {
    if (!a->o.scenario) {
      if (have_jobs || a->num_states)
        fail(a, 2, a->o.live ? "no SCENARIO on the bus: give --scenario FILE"
                             : "the log has no SCENARIO message: give --scenario FILE");
      else
        fail(a, 2, a->o.live ? "nothing received (no ARM_STATE, no SCENARIO)"
                             : "the log has no ARM_STATE and no SCENARIO");
      goto out;
    }
    if (!(json = read_file(a->o.scenario))) {
      snprintf(err, sizeof err, "%s: cannot read: %s", a->o.scenario, strerror(errno));
      fail(a, 2, err);
      goto out;
    }
    source = a->o.scenario;
  } else if (a->o.scenario) {
    fprintf(stderr, PROG ": the %s carries its SCENARIO: --scenario %s not used\n",
            a->o.live ? "bus" : "log", a->o.scenario);
  }
  if (setup_scenario(json, source, sc, &model, &cam, a->o.width, a->o.height, err,
                     sizeof err)) {
    fail(a, 2, err);
    goto out;
  }
  char serr[FIRAS_ERR_LEN];
  if (rnd_scene_create(sc, &cam, a->o.width, a->o.height, a->o.envelopes, &scene,
                       serr, sizeof serr) != FIRAS_OK) {
    snprintf(err, sizeof err, "cannot build the scene: %s", serr);
    fail(a, 1, err);
    goto out;
  }
  for (;;) {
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
      break;
    }
    if (j->n != sc->num_joints) {
      snprintf(err, sizeof err, "ARM_STATE has %d joints, the scenario %s %d",
               j->n, sc->name, sc->num_joints);
      fail(a, 2, err);
      free(j);
      break;
    }
    rnd_frame_t f = {.k = j->k, .utime = j->t_us, .num_joints = j->n, .q = j->q};
    if (j->task) {
      f.have_goal = 1;
      memcpy(f.goal, j->task->goal, sizeof f.goal);
      f.num_psps = j->task->num_psps;
      f.psps = j->task->psps;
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
      fail(a, 1, err);
      free(j);
      break;
    }
    if (a->frames++ == 0)
      a->first_k = j->k;
    a->last_k = j->k;
    free(j);
  }
out:
  rnd_scene_destroy(scene);
  firas_model_destroy(model);
  free(sc);
  free(json);
  pthread_mutex_lock(&a->mu);
  a->producer_done = 1; /* nothing more is taken: let the queue drain */
  pthread_mutex_unlock(&a->mu);
  return NULL;
}

/* ---- scheduling (main thread) -------------------------------------------- */

static int has_failed(app_t *a)
{
  pthread_mutex_lock(&a->mu);
  int f = a->failed;
  pthread_mutex_unlock(&a->mu);
  return f;
}

static void push_ready(app_t *a, job_t *j)
{
  j->next = NULL;
  pthread_mutex_lock(&a->mu);
  if (a->ready_tail)
    a->ready_tail->next = j;
  else
    a->ready_head = j;
  a->ready_tail = j;
  pthread_cond_broadcast(&a->cv);
  pthread_mutex_unlock(&a->mu);
}

/* Latest task/status (arrival order) with utime <= t. */
static void finalise(app_t *a, job_t *j)
{
  for (int i = a->num_tasks - 1; i >= 0; i--)
    if (a->tasks[i]->utime <= j->t_us) {
      j->task = a->tasks[i];
      break;
    }
  for (int i = a->num_stats - 1; i >= 0; i--)
    if (a->stats[i].utime <= j->t_us) {
      j->have_status = 1;
      j->st = a->stats[i];
      break;
    }
  push_ready(a, j);
}

static void finalise_until(app_t *a, int64_t u, int all)
{
  while (a->pend_head && (all || a->pend_head->t_us + FRAME_LAG_US < u)) {
    job_t *j = a->pend_head;
    a->pend_head = j->next;
    if (!a->pend_head)
      a->pend_tail = NULL;
    finalise(a, j);
  }
}

/* Frames at instants in [last_utime, u) get the last state. */
static int emit_frames_before(app_t *a, int64_t u, int inclusive)
{
  for (;;) {
    int64_t t = rnd_frame_utime(a->next_k, a->o.fps);
    if (inclusive ? t > u : t >= u)
      return 0;
    job_t *j = calloc(1, sizeof *j);
    if (!j)
      return -1;
    j->k = a->next_k++;
    j->t_us = t;
    j->n = a->n_last;
    memcpy(j->q, a->last_q, sizeof(double) * (size_t)a->n_last);
    if (a->pend_tail)
      a->pend_tail->next = j;
    else
      a->pend_head = j;
    a->pend_tail = j;
  }
}

static void on_state(const lcm_recv_buf_t *rbuf, const char *ch, void *user)
{
  (void)ch;
  app_t *a = user;
  firas_arm_state_t s;
  if (firas_arm_state_t_decode(rbuf->data, 0, (int)rbuf->data_size, &s) < 0) {
    a->invalid++;
    return;
  }
  if (s.num_joints < 1 || s.num_joints > FIRAS_MAX_JOINTS || s.utime < 0 ||
      !firas_all_finite(s.q, s.num_joints) ||
      (a->have_last && s.num_joints != a->n_last)) {
    a->invalid++;
  } else if (a->have_last && s.utime < a->last_utime) {
    a->out_of_order++;
  } else {
    if (!a->have_last)
      a->next_k = rnd_first_frame(s.utime, a->o.fps);
    else if (emit_frames_before(a, s.utime, 0))
      g_stop = 1;
    a->have_last = 1;
    a->n_last = s.num_joints;
    a->last_utime = s.utime;
    memcpy(a->last_q, s.q, sizeof(double) * (size_t)s.num_joints);
    a->num_states++;
    a->last_state_ns = firas_wall_ns();
    finalise_until(a, s.utime, 0);
  }
  firas_arm_state_t_decode_cleanup(&s);
}

static void on_task(const lcm_recv_buf_t *rbuf, const char *ch, void *user)
{
  (void)ch;
  app_t *a = user;
  firas_exec_task_t t;
  if (firas_exec_task_t_decode(rbuf->data, 0, (int)rbuf->data_size, &t) < 0) {
    a->invalid++;
    return;
  }
  /* Only the goal and the PSPs are drawn, so only they are judged (the
   * execution level judges the rest); links up to FIRAS_MAX_JOINTS, since
   * the scenario may come later than its tasks. */
  static firas_psp_spec_t psps[FIRAS_MAX_PSPS];
  int ok = t.task_id > 0 && firas_all_finite(t.goal, 3) &&
           firas_task_psps_to_field(&t, FIRAS_MAX_JOINTS, psps, NULL, 0) == FIRAS_OK;
  if (!ok) {
    a->invalid++;
  } else if (!a->num_tasks || a->tasks[a->num_tasks - 1]->task_id != t.task_id) {
    task_entry_t *e = calloc(1, sizeof *e);
    if (e && t.num_psps)
      e->psps = calloc((size_t)t.num_psps, sizeof *e->psps);
    if (a->num_tasks == a->cap_tasks) {
      int nc = a->cap_tasks ? 2 * a->cap_tasks : 16;
      task_entry_t **nt = realloc(a->tasks, (size_t)nc * sizeof *nt);
      if (nt)
        a->tasks = nt, a->cap_tasks = nc;
    }
    if (!e || (t.num_psps && !e->psps) || a->num_tasks == a->cap_tasks) {
      if (e)
        free(e->psps);
      free(e);
      g_stop = 1;
    } else {
      e->utime = t.utime, e->task_id = t.task_id, e->num_psps = t.num_psps;
      memcpy(e->goal, t.goal, sizeof e->goal);
      if (t.num_psps)
        memcpy(e->psps, psps, sizeof *e->psps * (size_t)t.num_psps);
      a->tasks[a->num_tasks++] = e;
    }
  }
  firas_exec_task_t_decode_cleanup(&t);
}

static void on_status(const lcm_recv_buf_t *rbuf, const char *ch, void *user)
{
  (void)ch;
  app_t *a = user;
  firas_exec_status_t m;
  if (firas_exec_status_t_decode(rbuf->data, 0, (int)rbuf->data_size, &m) < 0) {
    a->invalid++;
    return;
  }
  if (!isfinite(m.distance) || m.num_objects < 0 ||
      !firas_all_finite(m.clearance, m.num_objects)) {
    a->invalid++;
  } else {
    if (a->num_stats == a->cap_stats) {
      int nc = a->cap_stats ? 2 * a->cap_stats : 1024;
      status_sum_t *ns = realloc(a->stats, (size_t)nc * sizeof *ns);
      if (!ns) {
        g_stop = 1;
        firas_exec_status_t_decode_cleanup(&m);
        return;
      }
      a->stats = ns, a->cap_stats = nc;
    }
    status_sum_t *s = &a->stats[a->num_stats++];
    *s = (status_sum_t){.utime = m.utime, .state = m.state, .distance = m.distance};
    for (int i = 0; i < m.num_objects; i++)
      if (!s->have_clearance || m.clearance[i] < s->min_clearance)
        s->have_clearance = 1, s->min_clearance = m.clearance[i];
  }
  firas_exec_status_t_decode_cleanup(&m);
}

static void on_scenario(const lcm_recv_buf_t *rbuf, const char *ch, void *user)
{
  (void)ch;
  app_t *a = user;
  firas_scenario_msg_t m;
  if (firas_scenario_msg_t_decode(rbuf->data, 0, (int)rbuf->data_size, &m) < 0) {
    a->invalid++;
    return;
  }
  char *json = m.json ? strdup(m.json) : NULL;
  firas_scenario_msg_t_decode_cleanup(&m);
  if (!json) {
    a->invalid++;
    return;
  }
  pthread_mutex_lock(&a->mu);
  if (!a->scn_json) {
    a->scn_json = json;
    json = NULL;
    pthread_cond_broadcast(&a->cv);
  } else if (strcmp(a->scn_json, json)) {
    a->scn_differs = 1;
  }
  pthread_mutex_unlock(&a->mu);
  free(json);
}

/* ---- MP4 ---------------------------------------------------------------- */

static int on_path(const char *prog)
{
  const char *path = getenv("PATH");
  if (!path)
    return 0;
  char buf[PATH_MAX];
  for (const char *p = path; *p;) {
    const char *e = strchr(p, ':');
    size_t n = e ? (size_t)(e - p) : strlen(p);
    snprintf(buf, sizeof buf, "%.*s/%s", (int)n, n ? p : ".", prog);
    if (access(buf, X_OK) == 0)
      return 1;
    p += n + (e ? 1 : 0);
    if (!e)
      break;
  }
  return 0;
}

static int make_mp4(const app_t *a)
{
  if (!on_path("ffmpeg")) {
    fprintf(stderr, PROG ": ffmpeg is not installed (not on PATH): no MP4; "
                    "the PNGs are kept in %s\n", a->o.out);
    return 0;
  }
  char name[256], in[PATH_MAX], out[PATH_MAX], rate[16], start[32];
  snprintf(name, sizeof name, "%s", a->o.frame_prefix);
  size_t n = strlen(name);
  while (n && strchr("_-.", name[n - 1]))
    name[--n] = 0;
  snprintf(in, sizeof in, "%s/%s%%06d.png", a->o.out, a->o.frame_prefix);
  snprintf(out, sizeof out, "%s/%s.mp4", a->o.out, n ? name : "frames");
  snprintf(rate, sizeof rate, "%d", a->o.fps);
  snprintf(start, sizeof start, "%lld", (long long)a->first_k);
  char *argv[] = {"ffmpeg", "-y", "-loglevel", "error", "-framerate", rate,
                  "-start_number", start, "-i", in, "-vf",
                  "pad=ceil(iw/2)*2:ceil(ih/2)*2", "-c:v", "libx264",
                  "-pix_fmt", "yuv420p", out, NULL};
  pid_t pid;
  if (posix_spawnp(&pid, "ffmpeg", NULL, NULL, argv, environ) != 0) {
    fprintf(stderr, PROG ": cannot start ffmpeg: no MP4; the PNGs are kept\n");
    return 1;
  }
  int status;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR)
    ;
  if (!WIFEXITED(status) || WEXITSTATUS(status)) {
    fprintf(stderr, PROG ": ffmpeg failed: no MP4; the PNGs are kept\n");
    return 1;
  }
  printf(PROG ": %s\n", out);
  return 0;
}

/* ---- bench -------------------------------------------------------------- */

static const char *bench_scenario =
    "{\"name\": \"bench\", \"gravity\": [0, 0, -9.81], \"arm\": {"
    "\"base\": {\"xyz\": [0, 0, 0], \"rpy\": [0, 0, 0]}, \"joints\": ["
    "{\"name\": \"j1\", \"type\": \"revolute\", \"origin\": {\"xyz\": [0, 0, 0], \"rpy\": [0, 0, 0]},"
    " \"axis\": [0, 0, 1], \"limits\": {\"lower\": -2.6, \"upper\": 2.6, \"effort\": 80, \"velocity\": 4},"
    " \"link\": {\"mass\": 3.0, \"com\": [0, 0, 0.1], \"shape\": {\"tip\": [0, 0, 0.2], \"radius\": 0.05}}},"
    "{\"name\": \"j2\", \"type\": \"revolute\", \"origin\": {\"xyz\": [0, 0, 0.2], \"rpy\": [0, 0, 0]},"
    " \"axis\": [0, 1, 0], \"limits\": {\"lower\": -2.6, \"upper\": 2.6, \"effort\": 50, \"velocity\": 4},"
    " \"link\": {\"mass\": 2.0, \"com\": [0, 0, 0.2], \"shape\": {\"tip\": [0, 0, 0.4], \"radius\": 0.04}}},"
    "{\"name\": \"j3\", \"type\": \"revolute\", \"origin\": {\"xyz\": [0, 0, 0.4], \"rpy\": [0, 0, 0]},"
    " \"axis\": [0, 1, 0], \"limits\": {\"lower\": -2.6, \"upper\": 2.6, \"effort\": 30, \"velocity\": 5},"
    " \"link\": {\"mass\": 1.2, \"com\": [0, 0, 0.15], \"shape\": {\"tip\": [0, 0, 0.3], \"radius\": 0.03}}},"
    "{\"name\": \"j4\", \"type\": \"revolute\", \"origin\": {\"xyz\": [0, 0, 0.3], \"rpy\": [0, 0, 0]},"
    " \"axis\": [0, 1, 0], \"limits\": {\"lower\": -2.6, \"upper\": 2.6, \"effort\": 15, \"velocity\": 6},"
    " \"link\": {\"mass\": 0.6, \"com\": [0, 0, 0.1], \"shape\": {\"tip\": [0, 0, 0.2], \"radius\": 0.025}}}"
    "], \"tool\": [0, 0, 0.25]}, \"initial\": {\"q\": [0.3, 0.5, 0.4, 0.2]},"
    " \"control\": {\"kp\": [60, 60, 60], \"xi1\": 2.0, \"xi2\": 30.0},"
    " \"plan\": [{\"op\": \"move\", \"goal\": [0.5, 0.3, 0.5], \"tolerance\": 0.005, \"timeout\": 8}],"
    " \"sim\": {\"dt\": 0.001}}";

static double now_s(void) { return firas_wall_ns() * 1e-9; }

static int run_bench(const options_t *o)
{
  char *json = o->scenario ? read_file(o->scenario) : strdup(bench_scenario);
  if (!json) {
    fprintf(stderr, PROG ": %s: cannot read: %s\n", o->scenario, strerror(errno));
    return 2;
  }
  firas_scenario_t *sc = calloc(1, sizeof *sc);
  firas_model_t *model = NULL;
  rnd_scene_t *scene = NULL;
  rnd_camera_t cam;
  char err[FIRAS_ERR_LEN + 64];
  int ret = 2;
  FILE *sink = fopen("/dev/null", "wb");
  if (!sc || !sink) {
    fprintf(stderr, PROG ": out of memory or no /dev/null\n");
    goto out;
  }
  if (setup_scenario(json, o->scenario ? o->scenario : "bench", sc, &model, &cam,
                     o->width, o->height, err, sizeof err)) {
    fprintf(stderr, PROG ": %s\n", err);
    goto out;
  }
  ret = 1;
  if (rnd_scene_create(sc, &cam, o->width, o->height, o->envelopes, &scene, err,
                       sizeof err) != FIRAS_OK) {
    fprintf(stderr, PROG ": cannot build the scene: %s\n", err);
    goto out;
  }
  double t_render = 0, t_png = 0, q[FIRAS_MAX_JOINTS];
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
      goto out;
    }
    double t1 = now_s();
    rewind(sink);
    if (rnd_png_write_stream(sink, o->width, o->height, rgb) != FIRAS_OK) {
      fprintf(stderr, PROG ": PNG encoding failed\n");
      goto out;
    }
    double t2 = now_s();
    if (k > 0) { /* the first frame warms the caches and the JIT */
      t_render += t1 - t0;
      t_png += t2 - t1;
    }
  }
  int n = o->bench_frames - 1;
  double total = t_render + t_png;
  printf("render %dx%d: %.1f frames/s (%d frames), PNG encoding %.1f%% of the time "
         "(render %.1f ms/frame, PNG %.1f ms/frame)\n",
         o->width, o->height, total > 0 ? n / total : 0.0, n,
         total > 0 ? 100 * t_png / total : 0.0, 1e3 * t_render / n, 1e3 * t_png / n);
  ret = 0;
out:
  if (sink)
    fclose(sink);
  rnd_scene_destroy(scene);
  firas_model_destroy(model);
  free(sc);
  free(json);
  return ret;
}

/* ---- main --------------------------------------------------------------- */

static int mkdir_p(const char *dir)
{
  char buf[PATH_MAX];
  if (snprintf(buf, sizeof buf, "%s", dir) >= (int)sizeof buf)
    return -1;
  for (char *p = buf + 1; *p; p++)
    if (*p == '/') {
      *p = 0;
      if (mkdir(buf, 0777) && errno != EEXIST)
        return -1;
      *p = '/';
    }
  if (mkdir(buf, 0777) && errno != EEXIST)
    return -1;
  struct stat st;
  return stat(buf, &st) == 0 && S_ISDIR(st.st_mode) ? 0 : -1;
}

static int parse_int(const char *s, int lo, int hi, int *out)
{
  char *e;
  errno = 0;
  long v = strtol(s, &e, 10);
  if (errno || e == s || *e || v < lo || v > hi)
    return -1;
  *out = (int)v;
  return 0;
}

int main(int argc, char **argv)
{
  static app_t app;
  app_t *a = &app;
  options_t *o = &a->o;
  *o = (options_t){.fps = 30, .width = 960, .height = 720, .prefix = "",
                   .frame_prefix = "frame_", .bench_frames = 90};
  static const struct option opts[] = {
      {"log", required_argument, 0, 'L'},      {"live", no_argument, 0, 'v'},
      {"out", required_argument, 0, 'o'},      {"fps", required_argument, 0, 'f'},
      {"size", required_argument, 0, 's'},     {"frame-prefix", required_argument, 0, 'F'},
      {"prefix", required_argument, 0, 'p'},   {"envelopes", no_argument, 0, 'e'},
      {"scenario", required_argument, 0, 'S'}, {"mp4", no_argument, 0, 'm'},
      {"lcm-url", required_argument, 0, 'u'},  {"idle", required_argument, 0, 'i'},
      {"bench", no_argument, 0, 'b'},          {"frames", required_argument, 0, 'n'},
      {"help", no_argument, 0, 'h'},           {0, 0, 0, 0}};
  int c;
  char msg[PATH_MAX + 128];
  while ((c = getopt_long(argc, argv, "h", opts, NULL)) != -1) {
    switch (c) {
    case 'L': o->log = optarg; break;
    case 'v': o->live = 1; break;
    case 'o': o->out = optarg; break;
    case 'f':
      if (parse_int(optarg, 1, 1000, &o->fps))
        return die2("--fps: expected an integer in 1..1000");
      break;
    case 's': {
      int w, h;
      char x;
      if (sscanf(optarg, "%d%c%d", &w, &x, &h) != 3 || (x != 'x' && x != 'X') ||
          w < 16 || h < 16 || w > 8192 || h > 8192)
        return die2("--size: expected WxH, each in 16..8192");
      o->width = w, o->height = h;
      break;
    }
    case 'F':
      if (strchr(optarg, '/'))
        return die2("--frame-prefix: no '/' allowed (the directory is --out)");
      o->frame_prefix = optarg;
      break;
    case 'p': o->prefix = optarg; break;
    case 'e': o->envelopes = 1; break;
    case 'S': o->scenario = optarg; break;
    case 'm': o->mp4 = 1; break;
    case 'u': o->url = optarg; break;
    case 'i': {
      char *e;
      o->idle_s = strtod(optarg, &e);
      if (e == optarg || *e || !(o->idle_s > 0) || !isfinite(o->idle_s))
        return die2("--idle: expected a number of seconds > 0");
      break;
    }
    case 'b': o->bench = 1; break;
    case 'n':
      if (parse_int(optarg, 2, 100000, &o->bench_frames))
        return die2("--frames: expected an integer in 2..100000");
      break;
    case 'h': usage(stdout); return 0;
    default: usage(stderr); return 2;
    }
  }
  if (optind != argc)
    return die2("unexpected argument (see --help)");
  if (o->bench)
    return run_bench(o);
  if (!!o->log + o->live != 1)
    return die2("give exactly one of --log FILE and --live (see --help)");
  if (!o->out)
    return die2("--out DIR is required");
  if (o->url && !o->live)
    return die2("--lcm-url is for --live (a log is read with file://)");
  if (o->idle_s > 0 && !o->live)
    return die2("--idle is for --live");
  if (firas_channel_name(a->ch_state, sizeof a->ch_state, o->prefix, FIRAS_CH_ARM_STATE) ||
      firas_channel_name(a->ch_task, sizeof a->ch_task, o->prefix, FIRAS_CH_EXEC_TASK) ||
      firas_channel_name(a->ch_status, sizeof a->ch_status, o->prefix, FIRAS_CH_EXEC_STATUS) ||
      firas_channel_name(a->ch_scn, sizeof a->ch_scn, o->prefix, FIRAS_CH_SCENARIO))
    return die2("--prefix: too long");
  if (mkdir_p(o->out)) {
    snprintf(msg, sizeof msg, "--out %s: cannot create the directory: %s", o->out,
             strerror(errno));
    return die2(msg);
  }

  lcm_t *lcm;
  if (o->log) {
    char real[PATH_MAX], url[PATH_MAX + 32];
    FILE *f = fopen(o->log, "rb");
    if (!f || !realpath(o->log, real)) {
      snprintf(msg, sizeof msg, "%s: cannot read: %s", o->log, strerror(errno));
      if (f)
        fclose(f);
      return die2(msg);
    }
    fclose(f);
    /* A first event, checked here: LCM's provider would print its own
     * message about a file that is not a log. */
    lcm_eventlog_t *el = lcm_eventlog_create(real, "r");
    lcm_eventlog_event_t *ev = el ? lcm_eventlog_read_next_event(el) : NULL;
    if (ev)
      lcm_eventlog_free_event(ev);
    if (el)
      lcm_eventlog_destroy(el);
    if (!ev) {
      snprintf(msg, sizeof msg, "%s: not an LCM log (or empty)", o->log);
      return die2(msg);
    }
    /* speed=0: as fast as the events are handled, none skipped. */
    snprintf(url, sizeof url, "file://%s?speed=0", real);
    lcm = lcm_create(url);
    if (!lcm) {
      snprintf(msg, sizeof msg, "%s: not an LCM log (or empty)", o->log);
      return die2(msg);
    }
  } else {
    lcm = lcm_create(o->url);
    if (!lcm)
      return die2("cannot create the LCM bus (check --lcm-url / LCM_DEFAULT_URL)");
  }
  pthread_mutex_init(&a->mu, NULL);
  pthread_cond_init(&a->cv, NULL);
  lcm_subscription_t *subs[4] = {
      lcm_subscribe(lcm, a->ch_state, on_state, a),
      lcm_subscribe(lcm, a->ch_task, on_task, a),
      lcm_subscribe(lcm, a->ch_status, on_status, a),
      lcm_subscribe(lcm, a->ch_scn, on_scenario, a)};
  for (int i = 0; i < 4; i++)
    lcm_subscription_set_queue_capacity(subs[i], 0); /* 0: unbounded */

  struct sigaction sa = {.sa_handler = on_signal};
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, NULL);
  sigaction(SIGTERM, &sa, NULL);
  pthread_t th;
  if (pthread_create(&th, NULL, render_thread, a)) {
    lcm_destroy(lcm);
    fprintf(stderr, PROG ": cannot start the render thread\n");
    return 1;
  }

  if (o->live) {
    fprintf(stderr, PROG ": listening (%s)\n", o->url ? o->url : "LCM_DEFAULT_URL");
    while (!g_stop && !has_failed(a)) {
      int r = lcm_handle_timeout(lcm, 100);
      if (r < 0 && errno != EINTR)
        break;
      if (o->idle_s > 0 && a->have_last &&
          (firas_wall_ns() - a->last_state_ns) * 1e-9 > o->idle_s)
        break;
    }
    while (lcm_handle_timeout(lcm, 0) > 0) /* what is already queued */
      ;
  } else {
    while (!g_stop && !has_failed(a) && lcm_handle(lcm) == 0)
      ;
  }
  int interrupted = o->log && g_stop;
  if (a->have_last && emit_frames_before(a, a->last_utime, 1) == 0)
    finalise_until(a, 0, 1);
  pthread_mutex_lock(&a->mu);
  a->producer_done = 1;
  pthread_cond_broadcast(&a->cv);
  pthread_mutex_unlock(&a->mu);
  pthread_join(th, NULL);
  lcm_destroy(lcm);

  int ret = 0;
  if (a->failed) {
    fprintf(stderr, PROG ": %s\n", a->fail_msg);
    ret = a->failed;
  } else if (interrupted) {
    fprintf(stderr, PROG ": interrupted: %lld frames written\n", (long long)a->frames);
    ret = 1;
  } else if (!a->frames) {
    fprintf(stderr, PROG ": no ARM_STATE %s: no frame\n", o->live ? "received" : "in the log");
    ret = 2;
  } else {
    printf(PROG ": %lld frames (%06lld..%06lld) at %d fps, %dx%d, in %s\n",
           (long long)a->frames, (long long)a->first_k, (long long)a->last_k, o->fps,
           o->width, o->height, o->out);
  }
  if (a->scn_differs)
    fprintf(stderr, PROG ": warning: SCENARIO changed during the run; the first was used\n");
  if (a->invalid)
    fprintf(stderr, PROG ": %lld invalid messages ignored\n", (long long)a->invalid);
  if (a->out_of_order)
    fprintf(stderr, PROG ": %lld ARM_STATE older than the latest ignored\n",
            (long long)a->out_of_order);
  if (!ret && o->mp4)
    make_mp4(a);
  fflush(stdout);
  for (int i = 0; i < a->num_tasks; i++) {
    free(a->tasks[i]->psps);
    free(a->tasks[i]);
  }
  free(a->tasks);
  free(a->stats);
  free(a->scn_json);
  while (a->ready_head) {
    job_t *j = a->ready_head;
    a->ready_head = j->next;
    free(j);
  }
  return ret;
}
