/*
 * firas-plant as a process on a private LCM bus (run under tools/netns.sh).
 * The test is the controller stand-in: it subscribes ARM_STATE, answers with
 * ARM_COMMAND (gravity compensation from the model, plus whatever a test
 * injects), and every check reads the states that crossed the bus.
 *
 * usage: test_plant_bus [TCASE]   (gravity, watchdog_lockstep,
 *        watchdog_realtime, bad_commands, determinism, explode, contact_box,
 *        contact_cylinder, contact_cone, contact_sensed, enclosure,
 *        scenario_msg, scenario_request, scenario_urdf)
 */
#include "check_main.h"
#include <cjson/cJSON.h>
#include <errno.h>
#include <fcntl.h>
#include <glob.h>
#include <math.h>
#include <signal.h>
#include <spawn.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include <lcm/lcm.h>

#include "firas/bus.h"
#include "firas/model.h"
#include "firas/scenario.h"
#include "firas/urdf.h"
#include "firas_arm_command_t.h"
#include "firas_arm_state_t.h"
#include "firas_scenario_msg_t.h"
#include "firas_scenario_request_t.h"

#define THETA4 FIRAS_SCENARIO_DIR "/theta4.json"
#define PLANT_DATA FIRAS_TEST_DATA_DIR "/plant"
#define MS 1000000LL

extern char **environ;

typedef struct {
  int64_t tick, utime, applied, dropped, misses, recv_ns;
  int32_t faults, nj;
  double q[FIRAS_MAX_JOINTS], qd[FIRAS_MAX_JOINTS], tau[FIRAS_MAX_JOINTS];
  int32_t contacts, closest_link, closest_object;
  double penetration, min_distance;
} rec_t;

/* One SCENARIO message as it crossed the bus. */
typedef struct {
  int64_t utime, recv_ns;
  int after_states; /* ARM_STATE messages received before it */
  char *name, *path, *json;
} scn_rec_t;

typedef struct sess sess_t;
/* Called before the valid answer to state st: may publish bad commands. */
typedef void (*inject_fn)(sess_t *s, const rec_t *st);

struct sess {
  lcm_t *lcm;
  char ch_state[FIRAS_CHANNEL_MAX], ch_cmd[FIRAS_CHANNEL_MAX];
  firas_scenario_t sc;
  firas_model_t *model;
  firas_data_t *data;
  int n;
  rec_t *recs;
  int nrec, cap;
  int64_t last_answered;
  int64_t run_id;      /* the plant's, from its last state: our commands carry it */
  int64_t silent_from; /* do not answer states with tick >= this */
  double sin_amp;      /* extra sinusoidal torque, N.m */
  double huge_at[2];   /* tick -> +1e6, tick -> -1e6 on every joint */
  inject_fn inject;
  /* PD stand-in (pd set): joint 0 follows a target ramping from q0 at
   * pd_rate rad/s to pd_end, on top of the gravity torque. */
  int pd;
  double pd_end, pd_rate;
  scn_rec_t scn[64];
  int nscn, scn_bad;
  double sent[4096][FIRAS_MAX_JOINTS]; /* valid command sent per tick */
  int injected_before[4096];           /* bad commands sent before tick k */
  int injected;
};

/* ---- processes ---------------------------------------------------------- */

static pid_t spawn(const char *const *argv, const char *stderr_path)
{
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  if (stderr_path)
    posix_spawn_file_actions_addopen(&fa, 2, stderr_path,
                                     O_WRONLY | O_CREAT | O_TRUNC, 0644);
  pid_t pid;
  int rc = posix_spawn(&pid, argv[0], &fa, NULL, (char *const *)argv, environ);
  posix_spawn_file_actions_destroy(&fa);
  ck_assert_msg(rc == 0, "spawn %s: %s", argv[0], strerror(rc));
  return pid;
}

/* ---- bus ------------------------------------------------------------------ */

static void send_cmd(sess_t *s, int64_t tick, int nj, const double *tau)
{
  firas_arm_command_t c = {.utime = 0, .tick = tick, .num_joints = nj,
                           .tau = (double *)tau, .task_id = 0,
                           .run_id = s->run_id, .instance_id = 1};
  ck_assert_int_eq(firas_arm_command_t_publish(s->lcm, s->ch_cmd, &c), 0);
}

static void on_state(const lcm_recv_buf_t *rbuf, const char *ch,
                     const firas_arm_state_t *m, void *user)
{
  (void)ch;
  sess_t *s = user;
  if (s->nrec == s->cap) {
    s->cap = s->cap ? 2 * s->cap : 4096;
    s->recs = realloc(s->recs, sizeof(rec_t) * (size_t)s->cap);
  }
  rec_t *r = &s->recs[s->nrec++];
  memset(r, 0, sizeof *r);
  r->recv_ns = firas_wall_ns();
  (void)rbuf;
  s->run_id = m->run_id;
  r->tick = m->tick, r->utime = m->utime, r->faults = m->faults;
  r->applied = m->commands_applied, r->dropped = m->commands_dropped;
  r->misses = m->deadline_misses, r->nj = m->num_joints;
  ck_assert_int_eq(m->num_joints, s->n);
  memcpy(r->q, m->q, sizeof(double) * (size_t)s->n);
  memcpy(r->qd, m->qd, sizeof(double) * (size_t)s->n);
  memcpy(r->tau, m->tau, sizeof(double) * (size_t)s->n);
  r->contacts = m->num_contacts, r->penetration = m->max_penetration;
  r->min_distance = m->min_distance, r->closest_link = m->closest_link;
  r->closest_object = m->closest_object;

  if (m->tick <= s->last_answered || m->tick >= s->silent_from)
    return;
  double tau[FIRAS_MAX_JOINTS];
  firas_fk(s->model, s->data, m->q);
  firas_gravity_torque(s->model, s->data, tau);
  if (s->pd) {
    double tgt = s->sc.q0[0] + s->pd_rate * (double)m->tick * s->sc.sim.dt_s;
    if ((s->pd_end - tgt) * s->pd_rate < 0)
      tgt = s->pd_end;
    tau[0] += 30.0 * (tgt - m->q[0]) - 3.0 * m->qd[0];
  }
  for (int i = 0; i < s->n; i++) {
    tau[i] += s->sin_amp * sin(0.01 * (double)m->tick * (i + 1));
    if (m->tick == (int64_t)s->huge_at[0])
      tau[i] = 1e6;
    if (m->tick == (int64_t)s->huge_at[1])
      tau[i] = -1e6;
  }
  if (s->inject)
    s->inject(s, r);
  if (m->tick < 4096) {
    memcpy(s->sent[m->tick], tau, sizeof(double) * (size_t)s->n);
    s->injected_before[m->tick] = s->injected;
  }
  send_cmd(s, m->tick, s->n, tau);
  s->last_answered = m->tick;
}

static void on_scenario(const lcm_recv_buf_t *rbuf, const char *ch, void *user)
{
  (void)ch;
  sess_t *s = user;
  if (s->nscn == (int)(sizeof s->scn / sizeof s->scn[0]))
    return;
  scn_rec_t *r = &s->scn[s->nscn];
  firas_scenario_msg_t m;
  if (firas_scenario_msg_t_decode(rbuf->data, 0, (int)rbuf->data_size, &m) !=
      (int)rbuf->data_size) {
    s->scn_bad++;
    return;
  }
  r->utime = m.utime;
  r->name = strdup(m.name);
  r->path = strdup(m.path);
  r->json = strdup(m.json);
  firas_scenario_msg_t_decode_cleanup(&m);
  r->recv_ns = firas_wall_ns();
  r->after_states = s->nrec;
  s->nscn++;
}

static void sess_open(sess_t *s, const char *scenario, const char *prefix)
{
  memset(s, 0, sizeof *s);
  char err[FIRAS_ERR_LEN] = "";
  ck_assert_msg(firas_scenario_load(scenario, &s->sc, err, sizeof err) ==
                    FIRAS_OK, "%s", err);
  s->n = s->sc.num_joints;
  ck_assert_int_eq(firas_model_create(&s->sc, &s->model), FIRAS_OK);
  ck_assert_int_eq(firas_data_create(s->model, &s->data), FIRAS_OK);
  s->lcm = lcm_create(NULL);
  ck_assert_msg(s->lcm != NULL, "lcm_create");
  firas_channel_name(s->ch_state, sizeof s->ch_state, prefix, "ARM_STATE");
  firas_channel_name(s->ch_cmd, sizeof s->ch_cmd, prefix, "ARM_COMMAND");
  firas_arm_state_t_subscribe(s->lcm, s->ch_state, on_state, s);
  char ch_scn[FIRAS_CHANNEL_MAX];
  firas_channel_name(ch_scn, sizeof ch_scn, prefix, "SCENARIO");
  lcm_subscribe(s->lcm, ch_scn, on_scenario, s);
  s->last_answered = -1;
  s->silent_from = INT64_MAX;
  s->huge_at[0] = s->huge_at[1] = -1;
}

static void sess_close(sess_t *s)
{
  for (int k = 0; k < s->nscn; k++) {
    free(s->scn[k].name);
    free(s->scn[k].path);
    free(s->scn[k].json);
  }
  lcm_destroy(s->lcm);
  firas_data_destroy(s->data);
  firas_model_destroy(s->model);
  free(s->recs);
}

static void pump_ms(sess_t *s, int ms)
{
  int64_t end = firas_wall_ns() + ms * MS;
  while (firas_wall_ns() < end)
    lcm_handle_timeout(s->lcm, 5);
}

/* Serves the bus until pid exits; its exit status, or -1 on timeout. */
static int pump_until_exit(sess_t *s, pid_t pid, double timeout_s)
{
  int64_t end = firas_wall_ns() + (int64_t)(timeout_s * 1e9);
  int status;
  while (firas_wall_ns() < end) {
    lcm_handle_timeout(s->lcm, 5);
    pid_t w = waitpid(pid, &status, WNOHANG);
    if (w == pid) {
      pump_ms(s, 50); /* whatever is still in the socket */
      return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    }
  }
  kill(pid, SIGKILL);
  waitpid(pid, &status, 0);
  return -1;
}

static int stop_plant(sess_t *s, pid_t pid)
{
  kill(pid, SIGTERM);
  return pump_until_exit(s, pid, 5);
}

static void tool_of(sess_t *s, const double *q, double x[3])
{
  firas_fk(s->model, s->data, q);
  firas_tool(s->model, s->data, x, NULL);
}
static double dist(const double a[3], const double b[3])
{
  return sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
              (a[2] - b[2]) * (a[2] - b[2]));
}

static void all_finite_or_fail(const sess_t *s)
{
  for (int k = 0; k < s->nrec; k++) {
    const rec_t *r = &s->recs[k];
    ck_assert_msg(firas_all_finite(r->q, s->n) && firas_all_finite(r->qd, s->n) &&
                      firas_all_finite(r->tau, s->n),
                  "non-finite state at tick %lld", (long long)r->tick);
  }
}

/* Writes a copy of a scenario with edits; returns its path (static buf). */
typedef void (*edit_fn)(cJSON *root, const void *arg);
static const char *scenario_copy(const char *src, const char *tag, edit_fn edit,
                                 const void *arg)
{
  static char path[512];
  FILE *f = fopen(src, "rb");
  ck_assert_msg(f != NULL, "open %s", src);
  static char text[1 << 16];
  size_t len = fread(text, 1, sizeof text - 1, f);
  fclose(f);
  text[len] = '\0';
  /* a URDF arm as its imported chain: the copy lives in another folder */
  static firas_scenario_t sc;
  char err[FIRAS_ERR_LEN], *whole = NULL;
  ck_assert_msg(firas_scenario_load(src, &sc, err, sizeof err) == FIRAS_OK, "%s", err);
  ck_assert_msg(firas_scenario_self_contained(text, &sc, &whole, err, sizeof err) ==
                    FIRAS_OK, "%s", err);
  cJSON *root = cJSON_Parse(whole ? whole : text);
  free(whole);
  ck_assert_msg(root != NULL, "parse %s", src);
  edit(root, arg);
  char *out = cJSON_Print(root);
  const char *tmp = getenv("TMPDIR") ? getenv("TMPDIR") : "/tmp";
  snprintf(path, sizeof path, "%s/firas_plant_test_%d_%s.json", tmp,
           (int)getpid(), tag);
  f = fopen(path, "wb");
  ck_assert_msg(f != NULL, "write %s", path);
  fputs(out, f);
  fclose(f);
  free(out);
  cJSON_Delete(root);
  return path;
}

/* ---- 1. gravity: F_g alone holds the arm anywhere ----------------------- */

typedef struct { int n; double q[FIRAS_MAX_JOINTS]; } qvec_t;
/* New q0; objects removed (a random configuration may be inside one, and
 * a contact would push the arm: this test is about gravity alone). */
static void edit_q0(cJSON *root, const void *arg)
{
  const qvec_t *v = arg;
  cJSON *init = cJSON_GetObjectItem(root, "initial");
  cJSON_ReplaceItemInObject(init, "q", cJSON_CreateDoubleArray(v->q, v->n));
  cJSON_DeleteItemFromObject(root, "objects");
  cJSON_DeleteItemFromObject(root, "psps");
}

START_TEST(gravity_holds_anywhere)
{
  glob_t g;
  ck_assert_int_eq(glob(FIRAS_SCENARIO_DIR "/*.json", 0, NULL, &g), 0);
  unsigned seed = 20240601u;
  double worst = 0;
  for (size_t f = 0; f < g.gl_pathc; f++) {
    for (int c = 0; c < 4; c++) {
      sess_t *s = calloc(1, sizeof *s);
      sess_open(s, g.gl_pathv[f], "G_");
      qvec_t v = {.n = s->n};
      for (int i = 0; i < s->n; i++) {
        const firas_joint_spec_t *j = &s->sc.joints[i];
        double lo = j->lower + 0.1 * (j->upper - j->lower);
        double hi = j->upper - 0.1 * (j->upper - j->lower);
        v.q[i] = c == 0 ? s->sc.q0[i]
                        : lo + (hi - lo) * (rand_r(&seed) / (double)RAND_MAX);
      }
      const char *path = scenario_copy(g.gl_pathv[f], "gravity", edit_q0, &v);
      /* A generous watchdog: this test is about gravity, and a scheduling
       * hiccup of the loaded test machine must not brake the arm. */
      const char *argv[] = {FIRAS_PLANT_EXE, "--scenario", path, "--lockstep",
                            "--prefix", "G_", "--duration", "2",
                            "--watchdog-ms", "2000", NULL};
      int64_t t0 = firas_wall_ns();
      pid_t pid = spawn(argv, NULL);
      int rc = pump_until_exit(s, pid, 30);
      double wall = (firas_wall_ns() - t0) * 1e-9;
      unlink(path);
      ck_assert_msg(rc == 0, "plant exit %d", rc);
      all_finite_or_fail(s);
      ck_assert_msg(s->nrec >= 2001, "%d states", s->nrec);
      const rec_t *last = &s->recs[s->nrec - 1];
      ck_assert_int_eq(last->tick, 2000);
      ck_assert_int_eq(last->utime, 2000000);
      ck_assert_int_eq(last->applied, 2000);
      ck_assert_int_eq(last->dropped, 0);
      double x0[3], x[3], drift = 0;
      tool_of(s, s->recs[0].q, x0);
      for (int i = 0; i < s->n; i++)
        ck_assert_msg(fabs(s->recs[0].q[i] - v.q[i]) < 1e-12,
                      "state 0 q[%d] %g, asked %g", i, s->recs[0].q[i],
                      v.q[i]);
      for (int k = 0; k < s->nrec; k++) {
        tool_of(s, s->recs[k].q, x);
        drift = fmax(drift, dist(x, x0));
        ck_assert_int_eq(s->recs[k].faults & FIRAS_ARM_STATE_T_FAULT_WATCHDOG, 0);
        /* No objects: no contact, no distance. */
        ck_assert_int_eq(s->recs[k].contacts, 0);
        ck_assert(s->recs[k].penetration == 0);
        ck_assert(s->recs[k].min_distance == 1e9);
        ck_assert_int_eq(s->recs[k].closest_link, -1);
        ck_assert_int_eq(s->recs[k].closest_object, -1);
      }
      printf("gravity %s config %d: tool drift over 2 s %.3e mm "
             "(%.0f lockstep ticks/s wall, incl. start-up)\n",
             s->sc.name, c, drift * 1e3, 2000 / wall);
      ck_assert_msg(drift < 1e-3, "%s config %d: drift %g m", s->sc.name, c,
                    drift);
      worst = fmax(worst, drift);
      sess_close(s);
      free(s);
    }
  }
  printf("gravity: worst drift %.3e mm\n", worst * 1e3);
  globfree(&g);
}
END_TEST

/* ---- 2. watchdog ----------------------------------------------------------- */

/* Real time: the watchdog (50 ms here) brakes a silent controller's arm
 * and lets go when it comes back. */
static void watchdog_run(void)
{
  sess_t *s = calloc(1, sizeof *s);
  sess_open(s, THETA4, "W_");
  const int wd_ms = 50;
  const char *argv_r[] = {FIRAS_PLANT_EXE, "--scenario", THETA4,
                          "--watchdog-ms", "50", "--prefix", "W_", NULL};
  s->sin_amp = 1.5; /* the arm is moving when the controller goes quiet */
  s->silent_from = 500;
  pid_t pid = spawn(argv_r, NULL);
  int64_t end = firas_wall_ns() + 20000 * MS;
  while (s->last_answered < 499 && firas_wall_ns() < end)
    lcm_handle_timeout(s->lcm, 5);
  ck_assert_msg(s->last_answered == 499, "controller phase did not complete");
  int silent_idx = s->nrec; /* states from here on are not answered */
  pump_ms(s, 300);
  int resume_idx = s->nrec;
  s->silent_from = INT64_MAX; /* the controller comes back */
  pump_ms(s, 300);
  ck_assert_int_eq(stop_plant(s, pid), 0);
  all_finite_or_fail(s);

  /* The controller's last answer went out for tick 499 on receipt of
   * state 499; silence starts when state 500 arrives unanswered. */
  const rec_t *r500 = NULL;
  for (int k = 0; k < s->nrec && !r500; k++)
    if (s->recs[k].tick == 500)
      r500 = &s->recs[k];
  ck_assert(r500 != NULL);
  int64_t t_quiet = s->recs[silent_idx - 1].recv_ns; /* state 499 */
  const rec_t *first_wd = NULL;
  int braked = 0;
  double x0[3], xs[3] = {0}, x[3], stop = 0, drift = 0, vmax = 0;
  for (int k = silent_idx; k < resume_idx; k++) {
    const rec_t *r = &s->recs[k];
    /* Silent from state 500 on: answers to states before 500 still in
     * flight may land a step or two late (a loaded machine), but never
     * more than the 500 the controller sent. */
    if (k > silent_idx)
      ck_assert(r->applied >= s->recs[k - 1].applied && r->applied <= 500);
    if (r->faults & FIRAS_ARM_STATE_T_FAULT_WATCHDOG) {
      if (!first_wd) { /* from the last unbraked state on */
        first_wd = r;
        const rec_t *prev = &s->recs[k - 1];
        tool_of(s, prev->q, x0);
        for (int i = 0; i < s->n; i++)
          vmax = fmax(vmax, fabs(prev->qd[i]));
      }
      braked++;
      tool_of(s, r->q, x);
      stop = fmax(stop, dist(x, x0));
      /* Stopped after 50 braked steps: from then on the brake holds. */
      if (braked == 50)
        memcpy(xs, x, sizeof xs);
      if (braked > 50)
        drift = fmax(drift, dist(x, xs));
    } else {
      ck_assert_msg(!first_wd, "watchdog flag cleared while silent (tick %lld)",
                    (long long)r->tick);
    }
  }
  ck_assert_msg(first_wd != NULL, "no FAULT_WATCHDOG within 300 ms of silence");
  double react_ms = (first_wd->recv_ns - t_quiet) * 1e-6;
  printf("watchdog (%s, %d ms): flag after %.2f ms of silence (tick %lld), "
         "%d braked states in %.0f ms; braked from %.2f rad/s within %.2f mm, "
         "then drift %.3e mm\n",
         "real time", wd_ms, react_ms,
         (long long)first_wd->tick, braked,
         (s->recs[resume_idx - 1].recv_ns - first_wd->recv_ns) * 1e-6, vmax,
         stop * 1e3, drift * 1e3);
  ck_assert_msg(react_ms >= wd_ms - 2 && react_ms <= wd_ms + 30,
                "watchdog reacted after %.2f ms (watchdog %d ms)", react_ms,
                wd_ms);
  ck_assert_msg(braked >= 150, "plant published only %d states while braked",
                braked);
  ck_assert_msg(vmax > 0.05, "arm was not moving when braking began (%g)",
                vmax);
  ck_assert_msg(stop < 0.02, "brake took %g m to stop the arm", stop);
  ck_assert_msg(drift < 1e-4, "arm drifted %g m while braked", drift);
  for (int k = silent_idx + 1; k < resume_idx; k++)
    ck_assert_int_eq(s->recs[k].tick, s->recs[k - 1].tick + 1);

  /* Back under control: the flag clears and commands are applied again. */
  int cleared = -1;
  for (int k = resume_idx; k < s->nrec && cleared < 0; k++)
    if (!(s->recs[k].faults & FIRAS_ARM_STATE_T_FAULT_WATCHDOG))
      cleared = k;
  ck_assert_msg(cleared >= 0, "watchdog flag never cleared after resume");
  const rec_t *last = &s->recs[s->nrec - 1];
  ck_assert_int_eq(last->faults, 0);
  ck_assert_msg(last->applied > s->recs[resume_idx - 1].applied + 100,
                "applied %lld -> %lld", (long long)s->recs[resume_idx - 1].applied,
                (long long)last->applied);
  printf("watchdog: resumed %.2f ms after the controller came back, "
         "%lld commands applied at the end\n",
         (s->recs[cleared].recv_ns - s->recs[resume_idx - 1].recv_ns) * 1e-6,
         (long long)last->applied);
  {
    /* Real time: one tick per state, utime exact, started braked. */
    ck_assert_int_eq(s->recs[0].faults, FIRAS_ARM_STATE_T_FAULT_WATCHDOG |
                                            FIRAS_ARM_STATE_T_FAULT_WAITING);
    for (int k = silent_idx; k < s->nrec; k++)
      ck_assert_int_eq(s->recs[k].faults & FIRAS_ARM_STATE_T_FAULT_WAITING, 0);
    for (int k = 1; k < s->nrec; k++) {
      ck_assert_int_eq(s->recs[k].tick, s->recs[k - 1].tick + 1);
      ck_assert_int_eq(s->recs[k].utime, s->recs[k].tick * 1000);
    }
    double span = (last->recv_ns - s->recs[0].recv_ns) * 1e-9;
    printf("real time: %lld ticks in %.3f s wall (%.1f ticks/s), %lld "
           "deadline misses\n",
           (long long)last->tick, span, last->tick / span,
           (long long)last->misses);
    /* Paced by the wall clock: never ahead of it. Behind it only by the
     * deadlines missed on a loaded machine (the clock is re-anchored, no
     * catch-up burst), so a lower bound here would time the machine. */
    ck_assert_msg(last->tick / span < 1050, "ran ahead of the wall clock: %g ticks/s",
                  last->tick / span);
    ck_assert_msg(last->tick / span > 300, "hardly stepping: %g ticks/s",
                  last->tick / span);
  }
  sess_close(s);
  free(s);
}

START_TEST(watchdog_realtime) { watchdog_run(); }
END_TEST

/* Lockstep: sim time waits for the controller, so lateness is no danger
 * and the plant never brakes. Before the first command and while the
 * controller is silent, the state waiting for its command is offered again
 * every ~20 ms (WAITING only before the first), the arm not stepped; the
 * controller back, lockstep resumes at that very tick. Silent past
 * --silence-limit (1 s here): one line, exit 1. */
START_TEST(watchdog_lockstep)
{
  sess_t *s = calloc(1, sizeof *s);
  sess_open(s, THETA4, "W_");
  char err_path[] = "/tmp/firas_plant_silence_XXXXXX";
  int fd = mkstemp(err_path);
  ck_assert(fd >= 0);
  close(fd);
  const char *argv[] = {FIRAS_PLANT_EXE, "--scenario", THETA4, "--lockstep",
                        "--silence-limit", "1", "--prefix", "W_", NULL};
  s->sin_amp = 1.5; /* the arm is moving when the controller goes quiet */
  s->silent_from = 0;
  pid_t pid = spawn(argv, err_path);
  /* a late controller: state 0 offered again, WAITING (a loaded machine
   * may take long to start the plant: no time is judged) */
  const int64_t until = firas_wall_ns() + 20000 * MS;
  while (s->nrec < 3 && firas_wall_ns() < until)
    lcm_handle_timeout(s->lcm, 5);
  ck_assert_msg(s->nrec >= 3, "%d offers of state 0 in 20 s", s->nrec);
  for (int k = 0; k < s->nrec; k++) {
    ck_assert_int_eq(s->recs[k].tick, 0);
    ck_assert_int_eq(s->recs[k].faults, FIRAS_ARM_STATE_T_FAULT_WAITING);
    ck_assert_int_eq(memcmp(s->recs[k].q, s->recs[0].q, sizeof(double) * 4), 0);
  }
  printf("lockstep, no controller yet: state 0 offered %d times\n", s->nrec);
  s->silent_from = 500;
  int64_t end = firas_wall_ns() + 20000 * MS;
  while (s->last_answered < 499 && firas_wall_ns() < end)
    lcm_handle_timeout(s->lcm, 5);
  ck_assert_msg(s->last_answered == 499, "controller phase did not complete");
  pump_ms(s, 300); /* silent: state 500 only, offered again and again */
  int k500 = 0;
  while (k500 < s->nrec && s->recs[k500].tick != 500)
    k500++;
  ck_assert(k500 < s->nrec);
  const int silent_end = s->nrec;
  ck_assert_msg(silent_end - k500 >= 2, "state 500 offered %d times in 300 ms",
                silent_end - k500);
  for (int k = k500; k < silent_end; k++) {
    const rec_t *r = &s->recs[k];
    ck_assert_int_eq(r->tick, 500);
    ck_assert_int_eq(r->faults, 0); /* no brake, nor WAITING */
    ck_assert_int_eq(r->applied, 500);
    ck_assert_int_eq(memcmp(r->q, s->recs[k500].q, sizeof(double) * 4), 0);
    ck_assert_int_eq(memcmp(r->qd, s->recs[k500].qd, sizeof(double) * 4), 0);
  }
  printf("lockstep, controller silent 300 ms: state 500 offered %d times, "
         "never braked\n", silent_end - k500);
  s->silent_from = 800; /* back for 300 states, then silent for good */
  ck_assert_int_eq(pump_until_exit(s, pid, 20), 1);
  all_finite_or_fail(s);
  for (int k = k500 + 1; k < s->nrec; k++) {
    const rec_t *r = &s->recs[k], *p = &s->recs[k - 1];
    ck_assert_int_eq(r->faults, 0);
    ck_assert_msg(r->tick == p->tick || r->tick == p->tick + 1,
                  "tick %lld after %lld", (long long)r->tick, (long long)p->tick);
    if (r->tick == p->tick) /* offered again: the very same state */
      ck_assert_int_eq(memcmp(r->q, p->q, sizeof(double) * 4), 0);
  }
  const rec_t *last = &s->recs[s->nrec - 1];
  ck_assert_int_eq(last->tick, 800);
  ck_assert_int_eq(last->applied, 800);
  char line[512] = "";
  int said = 0;
  FILE *f = fopen(err_path, "r");
  ck_assert(f != NULL);
  while (fgets(line, sizeof line, f))
    said |= strstr(line, "no command for state 800 in 1 s") != NULL &&
            strstr(line, "the controller is silent") != NULL;
  fclose(f);
  unlink(err_path);
  ck_assert_msg(said, "no line saying the controller is silent");
  sess_close(s);
  free(s);
}
END_TEST

/* ---- 3. bad commands ------------------------------------------------------- */

static void inject_bad(sess_t *s, const rec_t *st)
{
  double bad[FIRAS_MAX_JOINTS + 1];
  for (int i = 0; i <= s->n; i++)
    bad[i] = 777.0; /* a finite value that must never show up as tau */
  int64_t k = st->tick;
  switch (k) {
  case 20: bad[1] = NAN; send_cmd(s, k, s->n, bad); break;
  case 30: bad[0] = INFINITY; send_cmd(s, k, s->n, bad); break;
  case 40: bad[3] = -INFINITY; send_cmd(s, k, s->n, bad); break;
  case 50: send_cmd(s, k, s->n - 1, bad); break;
  case 60: send_cmd(s, k, s->n + 1, bad); break;
  case 70: send_cmd(s, k - 1, s->n, bad); break; /* stale */
  case 80: send_cmd(s, k + 1, s->n, bad); break; /* future */
  case 90: {                                   /* not an arm_command_t */
    unsigned char junk[40];
    for (int i = 0; i < 40; i++)
      junk[i] = (unsigned char)(i * 37 + 11);
    lcm_publish(s->lcm, s->ch_cmd, junk, sizeof junk);
    break;
  }
  case 100: { /* truncated arm_command_t */
    firas_arm_command_t c = {.tick = k, .num_joints = s->n, .tau = bad};
    unsigned char buf[512];
    int len = firas_arm_command_t_encode(buf, 0, sizeof buf, &c);
    lcm_publish(s->lcm, s->ch_cmd, buf, (unsigned)len / 2);
    break;
  }
  default: return;
  }
  s->injected++;
}

START_TEST(bad_commands_dropped)
{
  sess_t *s = calloc(1, sizeof *s);
  sess_open(s, THETA4, "B_");
  s->inject = inject_bad;
  s->huge_at[0] = 150, s->huge_at[1] = 151;
  /* Not a watchdog test: a loaded machine must not brake it. */
  const char *argv[] = {FIRAS_PLANT_EXE, "--scenario", THETA4, "--lockstep",
                        "--prefix", "B_", "--duration", "0.3",
                        "--watchdog-ms", "2000", NULL};
  pid_t pid = spawn(argv, NULL);
  ck_assert_int_eq(pump_until_exit(s, pid, 20), 0);
  all_finite_or_fail(s);
  ck_assert_int_eq(s->injected, 9);
  const rec_t *last = &s->recs[s->nrec - 1];
  ck_assert_int_eq(last->tick, 300);
  ck_assert_int_eq(last->dropped, 9);
  ck_assert_int_eq(last->applied, 300);
  for (int k = 0; k < s->nrec; k++) {
    const rec_t *r = &s->recs[k];
    if (r->tick == 0)
      continue;
    /* State t shows exactly the command answering t-1, clamped. */
    for (int i = 0; i < s->n; i++) {
      double e = s->sc.joints[i].effort, want = s->sent[r->tick - 1][i];
      want = want > e ? e : (want < -e ? -e : want);
      ck_assert_msg(r->tau[i] == want, "tick %lld tau[%d] %.17g, sent %.17g",
                    (long long)r->tick, i, r->tau[i], want);
      ck_assert(r->tau[i] != 777.0);
    }
    ck_assert_msg(r->dropped == s->injected_before[r->tick - 1],
                  "tick %lld: dropped %lld", (long long)r->tick,
                  (long long)r->dropped);
    ck_assert_int_eq(r->applied, r->tick);
  }
  for (int k = 0; k < s->nrec; k++)
    if (s->recs[k].tick == 151 || s->recs[k].tick == 152)
      for (int i = 0; i < s->n; i++)
        ck_assert(fabs(s->recs[k].tau[i]) == s->sc.joints[i].effort);
  printf("bad commands: %d injected, %lld dropped, %lld applied; 1e6 N.m "
         "clamped to the efforts\n",
         s->injected, (long long)last->dropped, (long long)last->applied);
  sess_close(s);
  free(s);
}
END_TEST

/* ---- 4. lockstep determinism ----------------------------------------------- */

static sess_t *det_run(void)
{
  sess_t *s = calloc(1, sizeof *s);
  sess_open(s, THETA4, "D_");
  s->sin_amp = 4.0;
  /* A generous watchdog: a scheduling hiccup of the loaded test machine
   * must not brake one run and not the other; determinism is the point. */
  const char *argv[] = {FIRAS_PLANT_EXE, "--scenario", THETA4, "--lockstep",
                        "--prefix", "D_", "--duration", "1.5",
                        "--watchdog-ms", "2000", NULL};
  int64_t t0 = firas_wall_ns();
  pid_t pid = spawn(argv, NULL);
  ck_assert_int_eq(pump_until_exit(s, pid, 30), 0);
  printf("determinism run: %d states in %.3f s wall\n", s->nrec,
         (firas_wall_ns() - t0) * 1e-9);
  return s;
}

START_TEST(lockstep_is_deterministic)
{
  sess_t *a = det_run(), *b = det_run();
  /* Drop the repeated state 0 offered while waiting for the first command. */
  int ia = 0, ib = 0;
  while (ia + 1 < a->nrec && a->recs[ia + 1].tick == 0)
    ia++;
  while (ib + 1 < b->nrec && b->recs[ib + 1].tick == 0)
    ib++;
  ck_assert_int_eq(a->nrec - ia, 1501);
  ck_assert_int_eq(b->nrec - ib, 1501);
  double moved = 0;
  for (int k = 0; k < 1501; k++) {
    const rec_t *x = &a->recs[ia + k], *y = &b->recs[ib + k];
    ck_assert_int_eq(x->tick, k);
    ck_assert_int_eq(y->tick, k);
    ck_assert_int_eq(x->utime, y->utime);
    ck_assert_msg(memcmp(x->q, y->q, sizeof(double) * (size_t)a->n) == 0 &&
                      memcmp(x->qd, y->qd, sizeof(double) * (size_t)a->n) == 0 &&
                      memcmp(x->tau, y->tau, sizeof(double) * (size_t)a->n) == 0,
                  "runs differ at tick %d", k);
    ck_assert_int_eq(x->applied, y->applied);
    for (int i = 0; i < a->n; i++)
      moved = fmax(moved, fabs(x->q[i] - a->recs[ia].q[i]));
  }
  printf("determinism: 1501 states bit-identical, arm moved up to %.3f rad\n",
         moved);
  ck_assert_msg(moved > 0.01, "the arm did not move (%g)", moved);
  sess_close(a);
  sess_close(b);
  free(a);
  free(b);
}
END_TEST

/* ---- 5. an exploding state stops the plant ---------------------------------- */

static void edit_effort(cJSON *root, const void *arg)
{
  (void)arg;
  cJSON *j = cJSON_GetArrayItem(
      cJSON_GetObjectItem(cJSON_GetObjectItem(root, "arm"), "joints"), 3);
  cJSON *lim = cJSON_GetObjectItem(j, "limits");
  cJSON_ReplaceItemInObject(lim, "effort", cJSON_CreateNumber(1e12));
}

START_TEST(explosion_stops_with_status_3)
{
  const char *path = scenario_copy(THETA4, "explode", edit_effort, NULL);
  char logpath[600];
  snprintf(logpath, sizeof logpath, "%s.stderr", path);
  sess_t *s = calloc(1, sizeof *s);
  sess_open(s, path, "E_");
  s->huge_at[0] = 50; /* 1e6 on every joint; j4 (effort 1e12) takes it */
  const char *argv[] = {FIRAS_PLANT_EXE, "--scenario", path, "--lockstep",
                        "--prefix", "E_", "--duration", "1", NULL};
  pid_t pid = spawn(argv, logpath);
  int rc = pump_until_exit(s, pid, 20);
  char text[4096] = "";
  FILE *f = fopen(logpath, "r");
  if (f) {
    size_t len = fread(text, 1, sizeof text - 1, f);
    text[len] = '\0';
    fclose(f);
  }
  unlink(path);
  unlink(logpath);
  printf("explode: exit %d, plant said:\n%s", rc, text);
  ck_assert_int_eq(rc, 3);
  ck_assert_msg(strstr(text, "unstable at tick 51: joint") != NULL, "%s", text);
  all_finite_or_fail(s);
  int64_t maxtick = 0;
  for (int k = 0; k < s->nrec; k++) {
    maxtick = s->recs[k].tick > maxtick ? s->recs[k].tick : maxtick;
    for (int i = 0; i < s->n; i++)
      ck_assert(fabs(s->recs[k].qd[i]) <= 50 * s->sc.joints[i].velocity);
  }
  ck_assert_int_eq(maxtick, 50); /* the bad state 51 never went out */
  sess_close(s);
  free(s);
}
END_TEST


/* ---- 6. contacts: ODE's collision detection, judged from ARM_STATE -------- */

typedef struct {
  int nrec, contact_states, max_contacts, first_contact;
  double max_pen, min_dist, q_final, q_at_first_contact;
} bump_t;

/* Lockstep run of `file` with the PD stand-in ramping joint 0 at 1 rad/s
 * to q_end, for `duration` s of sim time. */
static bump_t bump_run(const char *file, double q_end, const char *duration,
                       sess_t **out)
{
  char path[512];
  snprintf(path, sizeof path, PLANT_DATA "/%s.json", file);
  sess_t *s = calloc(1, sizeof *s);
  sess_open(s, path, "C_");
  s->pd = 1, s->pd_end = q_end, s->pd_rate = q_end > s->sc.q0[0] ? 1.0 : -1.0;
  const char *argv[] = {FIRAS_PLANT_EXE, "--scenario", path, "--lockstep",
                        "--prefix", "C_", "--duration", duration,
                        "--watchdog-ms", "2000", NULL};
  pid_t pid = spawn(argv, NULL);
  ck_assert_int_eq(pump_until_exit(s, pid, 60), 0);
  all_finite_or_fail(s);
  bump_t b = {.nrec = s->nrec, .first_contact = -1, .min_dist = INFINITY};
  for (int k = 0; k < s->nrec; k++) {
    const rec_t *r = &s->recs[k];
    ck_assert_msg(r->contacts >= 0 && isfinite(r->penetration) &&
                      r->penetration >= 0 && isfinite(r->min_distance),
                  "tick %lld: contacts %d, penetration %g, min_distance %g",
                  (long long)r->tick, r->contacts, r->penetration,
                  r->min_distance);
    ck_assert_int_eq(r->closest_link, 0);
    ck_assert_int_eq(r->closest_object, 0);
    if (r->contacts > 0) {
      if (b.first_contact < 0) {
        b.first_contact = (int)r->tick;
        b.q_at_first_contact = r->q[0];
      }
      b.contact_states++;
    }
    b.max_contacts = r->contacts > b.max_contacts ? r->contacts : b.max_contacts;
    b.max_pen = fmax(b.max_pen, r->penetration);
    b.min_dist = fmin(b.min_dist, r->min_distance);
  }
  b.q_final = s->recs[s->nrec - 1].q[0];
  printf("%s: %d states, %d in contact (up to %d points, first at tick %d, "
         "q %.4f rad), max penetration %.3f mm, min_distance %.3f mm, final q "
         "%.4f rad (target %.2f), final min_distance %.3f mm\n",
         file, b.nrec, b.contact_states, b.max_contacts, b.first_contact,
         b.q_at_first_contact, b.max_pen * 1e3, b.min_dist * 1e3, b.q_final,
         q_end, s->recs[s->nrec - 1].min_distance * 1e3);
  *out = s;
  return b;
}

/* A physical object stops the link where the geometry says it first
 * touches (q_touch, analytic) with a shallow penetration, in contact from
 * there to the end; the ground-truth distance agrees (about zero). */
static void physical_bump(const char *file, double q_touch)
{
  sess_t *s;
  bump_t b = bump_run(file, 1.2, "2.2", &s);
  ck_assert_msg(b.contact_states > 500, "%s: %d states in contact", file,
                b.contact_states);
  ck_assert_msg(b.max_pen < 0.002, "%s: penetration %g m", file, b.max_pen);
  ck_assert_msg(fabs(b.q_at_first_contact - q_touch) < 0.02,
                "%s: first contact at q %g, geometry says %g", file,
                b.q_at_first_contact, q_touch);
  ck_assert_msg(fabs(b.q_final - q_touch) < 0.02,
                "%s: stopped at q %g, surface at %g", file, b.q_final, q_touch);
  ck_assert_msg(b.min_dist > -0.003, "%s: min_distance %g", file, b.min_dist);
  const rec_t *last = &s->recs[s->nrec - 1];
  ck_assert_msg(last->contacts > 0, "%s: not in contact at the end", file);
  ck_assert_msg(fabs(last->min_distance) < 0.002,
                "%s: final min_distance %g", file, last->min_distance);
  /* Until the first contact the distance is positive, and contacts come
   * only when it is small. */
  for (int k = 0; k < s->nrec; k++) {
    const rec_t *r = &s->recs[k];
    if (r->contacts > 0)
      ck_assert_msg(r->min_distance < 0.002, "tick %lld: contact at %g m",
                    (long long)r->tick, r->min_distance);
    else if (r->tick < b.first_contact)
      ck_assert_msg(r->min_distance > -0.001, "tick %lld: %g m without contact",
                    (long long)r->tick, r->min_distance);
  }
  sess_close(s);
  free(s);
}

START_TEST(contact_box) { physical_bump("bump_box", asin(0.22 / 0.45)); }
END_TEST
START_TEST(contact_cylinder) { physical_bump("bump_cylinder", atan(0.75)); }
END_TEST
START_TEST(contact_cone) { physical_bump("bump_cone", 0.7119); }
END_TEST

/* Sensed objects: the same drive passes through; contacts are reported
 * (a solid box all along, a trimesh cone while the link crosses its
 * surface) and the box's penetration is deep. */
START_TEST(contact_sensed)
{
  sess_t *s;
  bump_t b = bump_run("bump_box_sensed", 1.2, "2.2", &s);
  ck_assert_msg(fabs(b.q_final - 1.2) < 0.01, "box: q %g, target 1.2", b.q_final);
  ck_assert_msg(b.contact_states > 1000, "box: %d states in contact",
                b.contact_states);
  ck_assert_msg(fabs(b.q_at_first_contact - asin(0.22 / 0.45)) < 0.02,
                "box: first contact at %g", b.q_at_first_contact);
  ck_assert_msg(b.max_pen > 0.05, "box: penetration only %g m", b.max_pen);
  ck_assert_msg(b.min_dist < -0.05, "box: min_distance %g", b.min_dist);
  sess_close(s);
  free(s);
  b = bump_run("bump_cone_sensed", 1.2, "2.2", &s);
  ck_assert_msg(fabs(b.q_final - 1.2) < 0.01, "cone: q %g, target 1.2", b.q_final);
  ck_assert_msg(b.contact_states > 20, "cone: %d states in contact",
                b.contact_states);
  ck_assert_msg(fabs(b.q_at_first_contact - 0.7119) < 0.02,
                "cone: first contact at %g", b.q_at_first_contact);
  ck_assert_msg(b.max_pen > 0.01, "cone: penetration only %g m", b.max_pen);
  sess_close(s);
  free(s);
}
END_TEST

/* Analytic clearance of the enclosure.json link (length 0.45, radius 0.03,
 * in the plane y = 0) from the void's walls at q. */
static double enclosure_clearance(double q)
{
  const double L = 0.45, r = 0.03;
  double xs[2] = {0, L * sin(q)}, zs[2] = {0, L * cos(q)};
  double xmax = fmax(xs[0], xs[1]), xmin = fmin(xs[0], xs[1]);
  double zmax = fmax(zs[0], zs[1]), zmin = fmin(zs[0], zs[1]);
  double d = fmin(fmin(0.4 - xmax, xmin + 0.6), fmin(0.7 - zmax, zmin + 0.5));
  return fmin(d, 0.25) - r;
}

/* Inside a hollow box: moving freely in the void touches nothing (and the
 * ground-truth distance is the analytic clearance from the inner walls);
 * driven at the inner wall x = 0.4, the link is stopped by it. */
START_TEST(enclosure_inner_walls)
{
  sess_t *s;
  bump_t b = bump_run("enclosure", 0.8, "1.8", &s);
  ck_assert_int_eq(b.contact_states, 0);
  ck_assert(b.max_pen == 0);
  double worst = 0;
  for (int k = 0; k < s->nrec; k++) {
    double want = enclosure_clearance(s->recs[k].q[0]);
    worst = fmax(worst, fabs(s->recs[k].min_distance - want));
  }
  printf("enclosure, free: min_distance within %.3e m of the analytic "
         "clearance on every state (final %.4f m)\n", worst,
         s->recs[s->nrec - 1].min_distance);
  ck_assert_msg(worst < 1e-4, "min_distance off by %g m", worst);
  ck_assert_msg(fabs(b.q_final - 0.8) < 0.01, "free run ended at q %g", b.q_final);
  sess_close(s);
  free(s);

  b = bump_run("enclosure", 1.4, "2.5", &s);
  double q_wall = asin(0.37 / 0.45);
  ck_assert_msg(b.contact_states > 500, "%d states in contact", b.contact_states);
  ck_assert_msg(b.max_pen < 0.002, "penetration %g m", b.max_pen);
  ck_assert_msg(fabs(b.q_final - q_wall) < 0.02, "stopped at %g, wall at %g",
                b.q_final, q_wall);
  ck_assert_msg(fabs(b.q_at_first_contact - q_wall) < 0.02,
                "first contact at %g, wall at %g", b.q_at_first_contact, q_wall);
  sess_close(s);
  free(s);
}
END_TEST

/* ---- 7. SCENARIO: the log is self-contained -------------------------------- */

static char *read_all(const char *path, size_t *len)
{
  FILE *f = fopen(path, "rb");
  ck_assert_msg(f != NULL, "open %s", path);
  char *buf = malloc(1 << 20);
  *len = fread(buf, 1, (1 << 20) - 1, f);
  buf[*len] = '\0';
  fclose(f);
  return buf;
}

static void scenario_msg_run(int lockstep)
{
  const char *path = PLANT_DATA "/enclosure.json";
  size_t len;
  char *text = read_all(path, &len);
  sess_t *s = calloc(1, sizeof *s);
  sess_open(s, path, "S_");
  const char *argv_l[] = {FIRAS_PLANT_EXE, "--scenario", path, "--lockstep",
                          "--prefix", "S_", "--watchdog-ms", "2000", NULL};
  const char *argv_r[] = {FIRAS_PLANT_EXE, "--scenario", path, "--prefix",
                          "S_", NULL};
  int64_t t0 = firas_wall_ns();
  pid_t pid = spawn(lockstep ? argv_l : argv_r, NULL);
  pump_ms(s, 2600);
  ck_assert_int_eq(stop_plant(s, pid), 0);
  printf("SCENARIO (%s): %d messages in %.2f s wall, %d states, %d undecodable\n",
         lockstep ? "lockstep" : "real time", s->nscn,
         (firas_wall_ns() - t0) * 1e-9, s->nrec, s->scn_bad);
  ck_assert_int_eq(s->scn_bad, 0);
  ck_assert_msg(s->nscn >= 3 && s->nscn <= 4, "%d SCENARIO messages in 2.6 s",
                s->nscn);
  /* At start: before any state but the first few on the bus. */
  ck_assert_msg(s->scn[0].after_states <= 1, "first SCENARIO after %d states",
                s->scn[0].after_states);
  for (int k = 0; k < s->nscn; k++) {
    const scn_rec_t *m = &s->scn[k];
    ck_assert_str_eq(m->name, "enclosure");
    ck_assert_str_eq(m->path, path);
    ck_assert_msg(strlen(m->json) == len && memcmp(m->json, text, len) == 0,
                  "message %d: json (%zu bytes) is not the file's %zu bytes",
                  k, strlen(m->json), len);
    /* utime: the sim time of the state published around it */
    ck_assert(m->utime >= 0 && m->utime % 1000 == 0);
    if (k > 0) {
      double gap = (m->recv_ns - s->scn[k - 1].recv_ns) * 1e-9;
      printf("  SCENARIO %d: utime %lld us, %.3f s after the previous\n", k,
             (long long)m->utime, gap);
      ck_assert_msg(gap > 0.9 && gap < 1.3, "gap %g s", gap);
      ck_assert(m->utime >= s->scn[k - 1].utime);
      if (m->after_states > 0) {
        /* no further from the last state before it than one step */
        int64_t prev = s->recs[m->after_states - 1].utime;
        ck_assert_msg(m->utime >= prev && m->utime <= prev + 1000,
                      "utime %lld, last state %lld", (long long)m->utime,
                      (long long)prev);
      }
    }
  }
  ck_assert_msg(s->scn[s->nscn - 1].utime > 0, "sim time did not advance");
  free(text);
  sess_close(s);
  free(s);
}

START_TEST(scenario_msg)
{
  scenario_msg_run(1);
  scenario_msg_run(0);
}
END_TEST

/* Serves the bus until `n` more states have come (or 10 s of wall time). */
static void pump_states(sess_t *s, int n)
{
  const int want = s->nrec + n;
  const int64_t end = firas_wall_ns() + 10000 * MS;
  while (s->nrec < want && firas_wall_ns() < end)
    lcm_handle_timeout(s->lcm, 5);
}

/* A process that joins late asks for the scenario: the lockstep plant,
 * waiting for its first command, offers state 0 every 20 ms and SCENARIO
 * every second; a SCENARIO_REQUEST sent 10 states after the first
 * SCENARIO is answered within the next 15 states (the periodic one comes
 * some 50 states after the first), by the file's text. */
START_TEST(scenario_on_request)
{
  sess_t *s = calloc(1, sizeof *s);
  sess_open(s, THETA4, "R_");
  s->silent_from = 0; /* never answer: the plant stays at state 0 */
  const char *argv[] = {FIRAS_PLANT_EXE, "--scenario", THETA4, "--lockstep",
                        "--prefix", "R_", NULL};
  pid_t pid = spawn(argv, NULL);
  const int64_t end = firas_wall_ns() + 10000 * MS;
  while (s->nscn == 0 && firas_wall_ns() < end)
    lcm_handle_timeout(s->lcm, 5);
  ck_assert_int_eq(s->nscn, 1);
  pump_states(s, 10);
  ck_assert_int_eq(s->nscn, 1);
  char ch[FIRAS_CHANNEL_MAX];
  firas_channel_name(ch, sizeof ch, "R_", FIRAS_CH_SCENARIO_REQUEST);
  firas_scenario_request_t rq = {.utime = 0, .requester = "test_plant_bus"};
  const int asked_at = s->nrec;
  ck_assert_int_eq(firas_scenario_request_t_publish(s->lcm, ch, &rq), 0);
  pump_states(s, 15);
  ck_assert_int_eq(stop_plant(s, pid), 0);
  printf("SCENARIO on request: asked after %d states, %d SCENARIO, the second after %d states\n",
         asked_at, s->nscn, s->nscn > 1 ? s->scn[1].after_states : -1);
  ck_assert_int_ge(s->nscn, 2);
  ck_assert_int_le(s->scn[1].after_states, asked_at + 15);
  ck_assert_str_eq(s->scn[1].path, THETA4);
  sess_close(s);
  free(s);
}
END_TEST

/* A URDF arm: what crosses the bus is the chain it was imported into, which
 * parses back to the identical scenario with no URDF or mesh reachable (a
 * source in a folder that does not exist, no package path). */
START_TEST(scenario_urdf)
{
  const char *path = FIRAS_TEST_DATA_DIR "/urdf/ur5.json";
  sess_t *s = calloc(1, sizeof *s);
  sess_open(s, path, "U_");
  const char *argv[] = {FIRAS_PLANT_EXE, "--scenario", path, "--lockstep",
                        "--prefix", "U_", "--watchdog-ms", "2000", NULL};
  pid_t pid = spawn(argv, NULL);
  pump_ms(s, 1200);
  ck_assert_int_eq(stop_plant(s, pid), 0);
  ck_assert_msg(s->nscn >= 1 && s->scn_bad == 0, "%d SCENARIO, %d bad", s->nscn,
                s->scn_bad);
  ck_assert_msg(s->nrec > 0, "no ARM_STATE");
  const char *json = s->scn[0].json;
  ck_assert_msg(strstr(json, "\"urdf\":") == NULL && strstr(json, "\"joints\":"),
                "SCENARIO's arm is not the expanded chain");
  unsetenv("FIRAS_PACKAGE_PATH");
  firas_scenario_t *back = calloc(1, sizeof *back);
  char err[FIRAS_ERR_LEN] = "";
  ck_assert_msg(firas_scenario_parse(json, "/nonexistent/moved/ur5.json", back, err,
                                     sizeof err) == FIRAS_OK, "%s", err);
  ck_assert_msg(memcmp(back, &s->sc, sizeof *back) == 0,
                "the published scenario differs from the loaded one");
  free(back);
  sess_close(s);
  free(s);
}
END_TEST

const firas_tcase_t firas_tcases[] = {
    {"plant_bus", "gravity", 120, NULL, NULL, {FIRAS_TEST(gravity_holds_anywhere)}},
    {"plant_bus", "watchdog_lockstep", 120, NULL, NULL, {FIRAS_TEST(watchdog_lockstep)}},
    {"plant_bus", "watchdog_realtime", 120, NULL, NULL, {FIRAS_TEST(watchdog_realtime)}},
    {"plant_bus", "bad_commands", 120, NULL, NULL, {FIRAS_TEST(bad_commands_dropped)}},
    {"plant_bus", "determinism", 120, NULL, NULL, {FIRAS_TEST(lockstep_is_deterministic)}},
    {"plant_bus", "explode", 120, NULL, NULL, {FIRAS_TEST(explosion_stops_with_status_3)}},
    {"plant_bus", "contact_box", 120, NULL, NULL, {FIRAS_TEST(contact_box)}},
    {"plant_bus", "contact_cylinder", 120, NULL, NULL, {FIRAS_TEST(contact_cylinder)}},
    {"plant_bus", "contact_cone", 120, NULL, NULL, {FIRAS_TEST(contact_cone)}},
    {"plant_bus", "contact_sensed", 120, NULL, NULL, {FIRAS_TEST(contact_sensed)}},
    {"plant_bus", "enclosure", 120, NULL, NULL, {FIRAS_TEST(enclosure_inner_walls)}},
    {"plant_bus", "scenario_msg", 120, NULL, NULL, {FIRAS_TEST(scenario_msg)}},
    {"plant_bus", "scenario_request", 120, NULL, NULL, {FIRAS_TEST(scenario_on_request)}},
    {"plant_bus", "scenario_urdf", 120, NULL, NULL, {FIRAS_TEST(scenario_urdf)}},
    {NULL}};
