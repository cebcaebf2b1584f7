/* firas-render's program (private to tools/render/: main.c, cli.c, run.c,
 * scheduler.c, worker.c, video.c, bench.c). render.h is the core it draws
 * with; this is the process around it.
 *
 * Threads: the main thread receives and schedules (scheduler.c; it never
 * renders, so a live bus is read while frames are drawn); one render
 * thread (worker.c) owns the OSMesa context and writes the PNGs, in frame
 * order. They share app_t's queue of finished frames under app_t.mu. */
#ifndef FIRAS_RENDER_APP_H
#define FIRAS_RENDER_APP_H

#include <limits.h>
#include <lcm/lcm.h>
#include <pthread.h>
#include <stdint.h>

#include "firas/bus.h"
#include "firas/proc.h"
#include "render.h"

#define PROG "firas-render"

/**
 * Outcome of each step of the program; main() maps it to the exit status
 * (the value of each is that status, RND_HELP excepted: exit 0).
 */
typedef enum {
  RND_DONE = 0,   /**< done: exit 0 */
  RND_FAILED = 1, /**< rendering (or another run-time step) failed: exit 1 */
  RND_USER = 2,   /**< bad arguments or input, said in one line: exit 2 */
  RND_HELP = 3    /**< --help printed, nothing more to do: exit 0 */
} rnd_outcome_t;

/** The command line (cli.c). Strings point into argv. */
typedef struct {
  firas_proc_t proc; /**< the common flags; proc.ch: the run's channels */
  const char *scenario, *url; /**< proc.scenario, proc.lcm_url */
  const char *log, *out, *frame_prefix;
  int live, fps, width, height, envelopes, mp4, bench, bench_frames;
  double idle_s; /**< --idle, wall-clock s; 0: none */
} options_t;

/** What a frame shows of an EXEC_STATUS. */
typedef struct {
  int64_t utime;
  int8_t state;
  double distance;
  int have_clearance;
  double min_clearance;
} status_sum_t;

/** An EXEC_TASK as drawn: goal and PSPs (psps malloc'd, owned). */
typedef struct {
  int64_t utime, task_id;
  double goal[3];
  int num_psps;
  firas_psp_spec_t *psps;
} task_entry_t;

/** The decision layer at an instant: the via-points of the action in
 *  force (its ACTION) and strategic's active set (ACTION_STATUS). */
typedef struct {
  int64_t utime, action_id;
  int num_via;
  double via[FIRAS_MAX_VIA][3];
  int num_active;
  int32_t active[FIRAS_MAX_OBJECTS];
} plan_snap_t;

/** An ACTION's via-points, by action_id (plan_layer.c). */
typedef struct {
  int64_t action_id;
  int num_via;
  double via[FIRAS_MAX_VIA][3];
} action_via_t;

/** One frame to draw: instant, state, latest task and status. */
typedef struct job {
  int64_t k, t_us;
  int n;
  double q[FIRAS_MAX_JOINTS];
  const task_entry_t *task; /* owned by the app, never freed before the end */
  int have_status;
  status_sum_t st;
  int have_objects;            /* the objects' poses (OBJECTS) at its state */
  firas_object_poses_t objects;
  int have_plan;
  plan_snap_t plan; /* the decision layer (a copy) */
  struct job *next;
} job_t;

typedef struct {
  options_t o;
  /* received (main thread only, except scn_json: under mu) */
  task_entry_t **tasks;
  int num_tasks, cap_tasks;
  status_sum_t *stats;
  int num_stats, cap_stats;
  int have_last, n_last;
  int64_t last_utime, next_k;
  double last_q[FIRAS_MAX_JOINTS];
  /* OBJECTS: the latest received, and the one of the last state (the
   * plant sends a state's OBJECTS before the state) */
  int have_objects, have_state_objects;
  firas_object_poses_t objects, state_objects;
  job_t *pend_head, *pend_tail;
  int64_t invalid, out_of_order, num_states, last_state_ns;
  plan_snap_t *snaps;     /* plan_layer.c: on every change, in order */
  int num_snaps, cap_snaps;
  action_via_t *acts;
  int num_acts, cap_acts;
  /* shared with the render thread */
  pthread_mutex_t mu;
  pthread_cond_t cv;
  job_t *ready_head, *ready_tail;
  int producer_done;
  char *scn_json;
  int scn_differs;
  /* render thread results */
  int64_t frames, first_k, last_k;
  rnd_outcome_t failed; /* RND_DONE, or why the render thread stopped */
  char fail_msg[PATH_MAX + FIRAS_ERR_LEN];
} app_t;

/* ---- cli.c ---------------------------------------------------------------- */

/**
 * Parses and checks the command line into *o (defaults first). Says what is wrong in one line on stderr (or prints --help).
 * @return RND_DONE (go on), RND_HELP, RND_USER
 */
rnd_outcome_t rnd_cli_parse(int argc, char **argv, options_t *o);

/** "firas-render: msg" on stderr; returns RND_USER. */
rnd_outcome_t rnd_die_user(const char *msg);

/* ---- run.c ---------------------------------------------------------------- */

/**
 * Renders a log or the live bus (a->o, parsed) and prints the summary;
 * frees everything a holds. Makes the MP4 when asked and all went well.
 * @return RND_DONE, RND_FAILED (also when a log was interrupted), RND_USER
 */
rnd_outcome_t rnd_run(app_t *a);

/* ---- plan_layer.c (main thread) ------------------------------------------- */

/** Subscribes ACTION and ACTION_STATUS (unbounded queues): the via-points
 *  and the active set the frames draw. Refused messages count as invalid. */
void rnd_plan_subscribe(app_t *a, lcm_t *lcm);
/** The latest snapshot with utime <= t into *out; 0 if none. */
int rnd_plan_at(const app_t *a, int64_t t, plan_snap_t *out);
void rnd_plan_free(app_t *a);

/* ---- scheduler.c (main thread) -------------------------------------------- */

/**
 * Subscribes a's handlers to its four channels (ARM_STATE, EXEC_TASK,
 * EXEC_STATUS, SCENARIO) with unbounded queues. The handlers count bad
 * messages in a->invalid and finished frames go to the render thread.
 */
void rnd_sched_subscribe(app_t *a, lcm_t *lcm);

/** At the end: the frames up to the last state, all finished. */
void rnd_sched_flush(app_t *a);

/** a->failed under the lock. */
rnd_outcome_t rnd_has_failed(app_t *a);

/** Frees what the scheduler received (tasks, statuses, SCENARIO, queue). */
void rnd_sched_free(app_t *a);

/* ---- worker.c (the render thread) ----------------------------------------- */

/** The render thread: pthread entry, user = the app_t. */
void *rnd_worker(void *user);

/**
 * The whole file at path, malloc'd and NUL-terminated (caller frees), or
 * NULL with errno set.
 */
char *rnd_read_file(const char *path);

/**
 * Scenario, model (*model: caller destroys) and camera (the scenario's, else
 * the default for width x height) from JSON text; source names it in err.
 * @return FIRAS_OK, or the failing step's status with err set
 */
firas_status_t rnd_setup_scenario(const char *json, const char *source,
                                  firas_scenario_t *sc, firas_model_t **model,
                                  rnd_camera_t *cam, int width, int height,
                                  char *err, size_t err_len);

/* ---- video.c -------------------------------------------------------------- */

/**
 * DIR/NAME.mp4 from the frames with ffmpeg (NAME: --frame-prefix without
 * its trailing _-.). No ffmpeg on PATH: said once, RND_DONE (the PNGs
 * stay). @return RND_DONE, RND_FAILED (ffmpeg failed: said once)
 */
rnd_outcome_t rnd_make_mp4(const options_t *o, int64_t first_k);

/* ---- bench.c -------------------------------------------------------------- */

/**
 * --bench: renders o->bench_frames frames of the embedded scenario (or
 * --scenario) and prints frames/s and the PNG encoding share.
 * @return RND_DONE, RND_FAILED, RND_USER (the scenario)
 */
rnd_outcome_t rnd_bench(const options_t *o);

#endif
