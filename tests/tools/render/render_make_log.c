/* Writes a deterministic lcm-logger log of a synthetic run for the renderer
 * tests: SCENARIO (the file's text) at utime 0 and 0.5 s, EXEC_TASK 1 at 0
 * and task 2 (another goal) at 0.6 s, ARM_STATE every 1 ms from 0 to
 * DURATION inclusive with q(t) = q0 + 0.5 (sin(pi t + j) - sin j), and
 * EXEC_STATUS every 10 ms. Same arguments, same bytes.
 *
 * usage: render_make_log SCENARIO.json OUT.lcmlog [DURATION_S] [--no-scenario]
 */
#include <lcm/eventlog.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "firas/bus.h"
#include "firas/model.h"
#include "firas/scenario.h"
#include "firas_arm_state_t.h"
#include "firas_exec_status_t.h"
#include "firas_exec_task_t.h"
#include "firas_scenario_msg_t.h"

#define T0 1700000000000000LL /* event timestamps: T0 + utime */

static lcm_eventlog_t *g_log;

static void write_event(int64_t utime, const char *ch, const void *data, int len)
{
  lcm_eventlog_event_t ev = {.timestamp = T0 + utime,
                             .channellen = (int32_t)strlen(ch),
                             .datalen = len,
                             .channel = (char *)ch,
                             .data = (void *)data};
  if (lcm_eventlog_write_event(g_log, &ev)) {
    fprintf(stderr, "render_make_log: write failed\n");
    exit(1);
  }
}

#define WRITE(type, ch, utime, msg)                                            \
  do {                                                                         \
    int n_ = type##_encoded_size(msg);                                         \
    void *b_ = malloc((size_t)n_);                                             \
    if (!b_ || type##_encode(b_, 0, n_, msg) != n_) {                          \
      fprintf(stderr, "render_make_log: encode failed\n");                     \
      exit(1);                                                                 \
    }                                                                          \
    write_event(utime, ch, b_, n_);                                            \
    free(b_);                                                                  \
  } while (0)

static char *slurp(const char *path)
{
  FILE *f = fopen(path, "rb");
  if (!f)
    return NULL;
  fseek(f, 0, SEEK_END);
  long n = ftell(f);
  fseek(f, 0, SEEK_SET);
  char *b = malloc((size_t)n + 1);
  if (b && fread(b, 1, (size_t)n, f) != (size_t)n) {
    free(b);
    b = NULL;
  }
  if (b)
    b[n] = 0;
  fclose(f);
  return b;
}

static void put_scenario(int64_t utime, const char *name, const char *path,
                         const char *json)
{
  firas_scenario_msg_t m = {.utime = utime, .name = (char *)name,
                            .path = (char *)path, .json = (char *)json};
  int len = firas_scenario_msg_t_encoded_size(&m);
  void *buf = malloc((size_t)len);
  if (!buf || firas_scenario_msg_t_encode(buf, 0, len, &m) != len) {
    fprintf(stderr, "render_make_log: encode failed\n");
    exit(1);
  }
  write_event(utime, FIRAS_CH_SCENARIO, buf, len);
  free(buf);
}

static void put_task(const firas_scenario_t *sc, int64_t utime, int64_t id,
                     const double goal[3])
{
  firas_psp_t psps[FIRAS_MAX_PSPS];
  double rho[FIRAS_MAX_JOINTS];
  for (int i = 0; i < sc->num_psps; i++) {
    psps[i].link = sc->psps[i].link;
    memcpy(psps[i].point, sc->psps[i].point, sizeof psps[i].point);
    psps[i].radius = sc->psps[i].radius;
  }
  for (int i = 0; i < sc->num_joints; i++)
    rho[i] = sc->control.rho_q[i] > 0 ? sc->control.rho_q[i] : 0.2;
  firas_exec_task_t t = {
      .utime = utime, .task_id = id, .xi1 = sc->control.xi1,
      .xi2 = sc->control.xi2, .tolerance = 0.005, .rest_speed = 0.002,
      .stall_time_s = 1, .potential = 0, .num_objects = 0, .objects = NULL,
      .num_psps = sc->num_psps, .psps = psps, .approach_speed = 0.2,
      .eta_q = 0, .num_joints = sc->num_joints, .rho_q = rho};
  memcpy(t.goal, goal, sizeof t.goal);
  memcpy(t.kp, sc->control.kp, sizeof t.kp);
  WRITE(firas_exec_task_t, FIRAS_CH_EXEC_TASK, utime, &t);
}

int main(int argc, char **argv)
{
  if (argc < 3) {
    fprintf(stderr, "usage: render_make_log SCENARIO.json OUT.lcmlog [DURATION_S] [--no-scenario]\n");
    return 2;
  }
  double duration = 1.0;
  int with_scenario = 1;
  for (int i = 3; i < argc; i++) {
    if (!strcmp(argv[i], "--no-scenario"))
      with_scenario = 0;
    else
      duration = atof(argv[i]);
  }
  static firas_scenario_t sc;
  char err[FIRAS_ERR_LEN];
  if (firas_scenario_load(argv[1], &sc, err, sizeof err) != FIRAS_OK) {
    fprintf(stderr, "render_make_log: %s\n", err);
    return 2;
  }
  char *json = slurp(argv[1]);
  firas_model_t *model;
  firas_data_t *data;
  if (!json || firas_model_create(&sc, &model) || firas_data_create(model, &data))
    return 1;
  remove(argv[2]);
  if (!(g_log = lcm_eventlog_create(argv[2], "w"))) {
    fprintf(stderr, "render_make_log: cannot write %s\n", argv[2]);
    return 2;
  }
  int n = sc.num_joints;
  double goal2[3] = {sc.plan[0].goal[0] - 0.2, sc.plan[0].goal[1], sc.plan[0].goal[2] + 0.2};
  int64_t last = (int64_t)llround(duration * 1e6);
  double q[FIRAS_MAX_JOINTS], qd[FIRAS_MAX_JOINTS], tau[FIRAS_MAX_JOINTS] = {0};
  for (int64_t tick = 0; tick * 1000 <= last; tick++) {
    int64_t u = tick * 1000;
    double t = u * 1e-6;
    if (with_scenario && (u == 0 || u == 500000))
      put_scenario(u, sc.name, argv[1], json);
    if (u == 0)
      put_task(&sc, 0, 1, sc.plan[0].goal);
    if (u == 600000)
      put_task(&sc, u, 2, goal2);
    for (int j = 0; j < n; j++) {
      q[j] = sc.q0[j] + 0.5 * (sin(M_PI * t + j) - sin((double)j));
      qd[j] = 0.5 * M_PI * cos(M_PI * t + j);
    }
    firas_arm_state_t s = {.utime = u, .tick = tick, .num_joints = n, .q = q,
                           .qd = qd, .tau = tau, .commands_applied = tick,
                           .min_distance = 1e9, .closest_link = -1,
                           .closest_object = -1};
    WRITE(firas_arm_state_t, FIRAS_CH_ARM_STATE, u, &s);
    if (tick % 10 == 0) {
      double x[3];
      firas_fk(model, data, q);
      firas_tool(model, data, x, NULL);
      const double *g = u >= 600000 ? goal2 : sc.plan[0].goal;
      double d = sqrt(pow(x[0] - g[0], 2) + pow(x[1] - g[1], 2) + pow(x[2] - g[2], 2));
      firas_exec_status_t st = {.utime = u, .tick = tick, .task_id = u >= 600000 ? 2 : 1,
                                .state = 1, .distance = d, .damping_scale_min = 1,
                                .num_objects = 0, .min_limit_margin = 1};
      memcpy(st.tool, x, sizeof st.tool);
      memcpy(st.goal, g, sizeof st.goal);
      WRITE(firas_exec_status_t, FIRAS_CH_EXEC_STATUS, u, &st);
    }
  }
  lcm_eventlog_destroy(g_log);
  firas_data_destroy(data);
  firas_model_destroy(model);
  free(json);
  return 0;
}
