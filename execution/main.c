/*
 * firas-execution: the paper's execution level as a process. Answers every
 * ARM_STATE with one ARM_COMMAND from the current EXEC_TASK (none before the
 * first task) and publishes EXEC_STATUS. The logic is in exec.c; this file
 * parses flags and moves bytes.
 */
#include <getopt.h>
#include <lcm/lcm.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "exec.h"
#include "firas/bus.h"

static volatile sig_atomic_t g_stop;
static void on_signal(int sig) { (void)sig; g_stop = 1; }

typedef struct {
  lcm_t *lcm;
  exec_node_t *node;
  char ch_cmd[FIRAS_CHANNEL_MAX], ch_status[FIRAS_CHANNEL_MAX];
  unsigned char buf[4096]; /* encode buffer: publishing never allocates */
} app_t;

static void publish(app_t *a, int mask)
{
  if (mask & EXEC_SEND_COMMAND) {
    int len = firas_arm_command_t_encode(a->buf, 0, sizeof a->buf,
                                         exec_node_command(a->node));
    if (len > 0)
      lcm_publish(a->lcm, a->ch_cmd, a->buf, len);
  }
  if (mask & EXEC_SEND_STATUS) {
    int len = firas_exec_status_t_encode(a->buf, 0, sizeof a->buf,
                                         exec_node_status(a->node));
    if (len > 0)
      lcm_publish(a->lcm, a->ch_status, a->buf, len);
  }
}

static void on_state(const lcm_recv_buf_t *rbuf, const char *channel,
                     void *user)
{
  (void)channel;
  app_t *a = user;
  exec_arm_state_t st;
  int rc = exec_decode_arm_state(rbuf->data, (int)rbuf->data_size, &st);
  publish(a, exec_on_state(a->node, rc, &st));
}

static void on_task(const lcm_recv_buf_t *rbuf, const char *channel,
                    void *user)
{
  app_t *a = user;
  /* Tasks are rare: lcm-gen's decoder may allocate their arrays here (never
   * on the per-tick ARM_STATE path); exec_on_task copies what it keeps. */
  firas_exec_task_t t;
  if (firas_exec_task_t_decode(rbuf->data, 0, (int)rbuf->data_size, &t) < 0) {
    exec_on_bad_message(a->node, channel, "cannot decode an exec_task_t");
    return;
  }
  if (exec_on_task(a->node, &t) == 0)
    fprintf(stderr,
            "firas-execution: task %lld: goal [%g %g %g] kp [%g %g %g] xi1 %g "
            "xi2 %g; %s potential, %d objects, %d PSPs, approach_speed %g m/s, "
            "eta_q %g\n",
            (long long)t.task_id, t.goal[0], t.goal[1], t.goal[2], t.kp[0],
            t.kp[1], t.kp[2], t.xi1, t.xi2,
            t.potential == FIRAS_EXEC_TASK_T_POTENTIAL_DISTANCE ? "distance"
                                                                : "paper",
            (int)t.num_objects, (int)t.num_psps, t.approach_speed, t.eta_q);
  firas_exec_task_t_decode_cleanup(&t);
}

static void usage(FILE *f)
{
  fprintf(f,
          "usage: firas-execution --scenario FILE [--prefix P] [--lcm-url URL]\n"
          "                       [--status-every N] [--help]\n"
          "  --scenario FILE    scenario JSON (the arm model, dt, efforts)\n"
          "  --prefix P         channel prefix (default none)\n"
          "  --lcm-url URL      LCM provider (default $LCM_DEFAULT_URL)\n"
          "  --status-every N   EXEC_STATUS every N states (default 10), and\n"
          "                     on every change of state\n");
}

int main(int argc, char **argv)
{
  const char *scenario = NULL, *prefix = "", *url = NULL;
  long status_every = 10;
  static const struct option opts[] = {
      {"scenario", required_argument, 0, 's'},
      {"prefix", required_argument, 0, 'p'},
      {"lcm-url", required_argument, 0, 'u'},
      {"status-every", required_argument, 0, 'n'},
      {"help", no_argument, 0, 'h'},
      {0, 0, 0, 0}};
  opterr = 0;
  int c;
  while ((c = getopt_long(argc, argv, "", opts, NULL)) != -1) {
    switch (c) {
    case 's': scenario = optarg; break;
    case 'p': prefix = optarg; break;
    case 'u': url = optarg; break;
    case 'n': {
      char *end;
      status_every = strtol(optarg, &end, 10);
      if (*optarg == '\0' || *end != '\0' || status_every < 1 ||
          status_every > 1000000) {
        fprintf(stderr,
                "firas-execution: --status-every: expected an integer >= 1, "
                "got '%s'\n", optarg);
        return 2;
      }
      break;
    }
    case 'h': usage(stdout); return 0;
    default:
      fprintf(stderr, "firas-execution: unknown or incomplete option '%s' "
                      "(try --help)\n", argv[optind - 1]);
      return 2;
    }
  }
  if (optind < argc) {
    fprintf(stderr, "firas-execution: unexpected argument '%s' (try --help)\n",
            argv[optind]);
    return 2;
  }
  if (!scenario) {
    fprintf(stderr, "firas-execution: --scenario FILE is required (try --help)\n");
    return 2;
  }

  static firas_scenario_t sc;
  char err[FIRAS_ERR_LEN];
  firas_status_t st = firas_scenario_load(scenario, &sc, err, sizeof err);
  if (st != FIRAS_OK) {
    fprintf(stderr, "%s\n", err[0] ? err : firas_strerror(st));
    return 2;
  }

  static app_t a;
  if (firas_channel_name(a.ch_cmd, sizeof a.ch_cmd, prefix, FIRAS_CH_ARM_COMMAND) ||
      firas_channel_name(a.ch_status, sizeof a.ch_status, prefix,
                         FIRAS_CH_EXEC_STATUS)) {
    fprintf(stderr, "firas-execution: --prefix: too long\n");
    return 2;
  }
  char ch_state[FIRAS_CHANNEL_MAX], ch_task[FIRAS_CHANNEL_MAX];
  firas_channel_name(ch_state, sizeof ch_state, prefix, FIRAS_CH_ARM_STATE);
  firas_channel_name(ch_task, sizeof ch_task, prefix, FIRAS_CH_EXEC_TASK);

  firas_model_t *model = NULL;
  st = firas_model_create(&sc, &model);
  if (st != FIRAS_OK) {
    fprintf(stderr, "firas-execution: %s: cannot build the model: %s\n",
            scenario, firas_strerror(st));
    return 1;
  }
  firas_control_options_t copt = firas_control_options_from_scenario(&sc);
  st = exec_node_create(model, &copt, (int)status_every, stderr, &a.node);
  if (st != FIRAS_OK) {
    fprintf(stderr, "firas-execution: %s: %s\n", scenario, firas_strerror(st));
    firas_model_destroy(model);
    return 1;
  }

  a.lcm = lcm_create(url);
  if (!a.lcm) {
    fprintf(stderr, "firas-execution: cannot open LCM (%s)\n",
            url ? url : "default URL");
    exec_node_destroy(a.node);
    firas_model_destroy(model);
    return 1;
  }
  lcm_subscribe(a.lcm, ch_state, on_state, &a);
  lcm_subscribe(a.lcm, ch_task, on_task, &a);

  struct sigaction sa;
  memset(&sa, 0, sizeof sa);
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, NULL);
  sigaction(SIGTERM, &sa, NULL);

  fprintf(stderr, "firas-execution: %s, %d joints, dt %g s, channels %s*\n",
          sc.name, sc.num_joints, sc.sim.dt_s, prefix);
  int rc = 0;
  while (!g_stop) {
    if (lcm_handle_timeout(a.lcm, 100) < 0 && !g_stop) {
      fprintf(stderr, "firas-execution: LCM failed\n");
      rc = 1;
      break;
    }
  }
  lcm_destroy(a.lcm);
  exec_node_destroy(a.node);
  firas_model_destroy(model);
  return rc;
}
