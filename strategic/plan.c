/*
 * firas-plan: feeds a scenario's plan to the execution level, one EXEC_TASK
 * per op, until strategic/decision take over. For each op it publishes the
 * task (republished every 50 ms of wall time until an EXEC_STATUS carries its
 * task_id, then every 250 ms so that a restarted execution picks it up), and
 * waits for REACHED (next op), STALLED, the op's sim-time timeout or the
 * wall timeout (plan failed). One line per op outcome on stdout. Each task
 * carries the scenario's field of forces (objects, PSPs, barriers).
 * Exit: 0 every op reached, 1 the plan failed, 2 usage error.
 */
#include <getopt.h>
#include <lcm/lcm.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "firas/bus.h"
#include "firas/scenario.h"
#include "firas/task.h"
#include "firas_exec_status_t.h"
#include "firas_exec_task_t.h"

static volatile sig_atomic_t g_stop;
static void on_signal(int sig) { (void)sig; g_stop = 1; }

typedef struct {
  int64_t task_id;       /* the task we wait on */
  int seen;              /* a status carried task_id */
  int64_t first_utime;   /* utime of that first status, us */
  firas_exec_status_t last; /* without its arrays */
  int fresh;             /* last is new since the caller looked */
  double min_clearance;  /* smallest clearance over the task's statuses, m */
  int min_object;        /* its object (-1: none) */
  int penetration;       /* a status reported a penetration */
} wait_t;

static void on_status(const lcm_recv_buf_t *rbuf, const char *channel,
                      const firas_exec_status_t *msg, void *user)
{
  (void)rbuf;
  (void)channel;
  wait_t *w = user;
  if (msg->task_id != w->task_id)
    return;
  if (!w->seen) {
    w->seen = 1;
    w->first_utime = msg->utime;
  }
  w->last = *msg;
  /* the arrays are lcm's, valid only during this call */
  w->last.clearance = NULL;
  w->last.closest_psp = NULL;
  for (int i = 0; i < msg->num_objects; i++)
    if (msg->clearance[i] < w->min_clearance) {
      w->min_clearance = msg->clearance[i];
      w->min_object = i;
    }
  w->penetration |= msg->penetration != 0;
  w->fresh = 1;
}

/* The scenario's field of forces into the task message: every object with
 * its eta and influence, the PSPs (the scenario's, or those the loader
 * placed), the potential form, approach speed and joint barriers. The
 * arrays point into static storage. */
/* The scenario's field of forces into t (arrays in static storage). */
static firas_status_t fill_field(const firas_scenario_t *sc, firas_exec_task_t *t)
{
  static firas_field_t field;
  static firas_task_storage_t storage;
  firas_status_t st = firas_field_from_scenario(sc, &field);
  if (st != FIRAS_OK)
    return st;
  return firas_task_from_field(&field, sc->num_joints, &storage, t);
}

static void usage(FILE *f)
{
  fprintf(f,
          "usage: firas-plan --scenario FILE [--prefix P] [--lcm-url URL]\n"
          "                  [--wall-timeout S] [--help]\n"
          "  --scenario FILE    scenario JSON: its plan and control gains\n"
          "  --prefix P         channel prefix (default none)\n"
          "  --lcm-url URL      LCM provider (default $LCM_DEFAULT_URL)\n"
          "  --wall-timeout S   give up after S s of wall time (default 300)\n"
          "exit status: 0 every op reached, 1 the plan failed, 2 usage error\n");
}

static const char *state_name(int s)
{
  static const char *names[] = {"IDLE", "MOVING", "REACHED", "STALLED", "FAULT"};
  return s >= 0 && s <= 4 ? names[s] : "?";
}

int main(int argc, char **argv)
{
  const char *scenario = NULL, *prefix = "", *url = NULL;
  double wall_timeout = 300;
  static const struct option opts[] = {
      {"scenario", required_argument, 0, 's'},
      {"prefix", required_argument, 0, 'p'},
      {"lcm-url", required_argument, 0, 'u'},
      {"wall-timeout", required_argument, 0, 'w'},
      {"help", no_argument, 0, 'h'},
      {0, 0, 0, 0}};
  opterr = 0;
  int c;
  while ((c = getopt_long(argc, argv, "", opts, NULL)) != -1) {
    switch (c) {
    case 's': scenario = optarg; break;
    case 'p': prefix = optarg; break;
    case 'u': url = optarg; break;
    case 'w': {
      char *end;
      wall_timeout = strtod(optarg, &end);
      if (*optarg == '\0' || *end != '\0' || !isfinite(wall_timeout) ||
          wall_timeout <= 0) {
        fprintf(stderr, "firas-plan: --wall-timeout: expected seconds > 0, "
                        "got '%s'\n", optarg);
        return 2;
      }
      break;
    }
    case 'h': usage(stdout); return 0;
    default:
      fprintf(stderr, "firas-plan: unknown or incomplete option '%s' "
                      "(try --help)\n", argv[optind - 1]);
      return 2;
    }
  }
  if (optind < argc) {
    fprintf(stderr, "firas-plan: unexpected argument '%s' (try --help)\n",
            argv[optind]);
    return 2;
  }
  if (!scenario) {
    fprintf(stderr, "firas-plan: --scenario FILE is required (try --help)\n");
    return 2;
  }
  static firas_scenario_t sc;
  char err[FIRAS_ERR_LEN];
  firas_status_t st = firas_scenario_load(scenario, &sc, err, sizeof err);
  if (st != FIRAS_OK) {
    fprintf(stderr, "%s\n", err[0] ? err : firas_strerror(st));
    return 2;
  }
  char ch_task[FIRAS_CHANNEL_MAX], ch_status[FIRAS_CHANNEL_MAX];
  if (firas_channel_name(ch_task, sizeof ch_task, prefix, FIRAS_CH_EXEC_TASK) ||
      firas_channel_name(ch_status, sizeof ch_status, prefix,
                         FIRAS_CH_EXEC_STATUS)) {
    fprintf(stderr, "firas-plan: --prefix: too long\n");
    return 2;
  }

  lcm_t *lcm = lcm_create(url);
  if (!lcm) {
    fprintf(stderr, "firas-plan: cannot open LCM (%s)\n",
            url ? url : "default URL");
    return 1;
  }
  wait_t w;
  memset(&w, 0, sizeof w);
  firas_exec_status_t_subscription_t *sub =
      firas_exec_status_t_subscribe(lcm, ch_status, on_status, &w);

  struct sigaction sa;
  memset(&sa, 0, sizeof sa);
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, NULL);
  sigaction(SIGTERM, &sa, NULL);

  const int64_t wall_end = firas_wall_ns() + (int64_t)(wall_timeout * 1e9);
  int failed = 0;
  for (int i = 0; i < sc.num_ops && !failed; i++) {
    const firas_plan_op_t *op = &sc.plan[i];
    firas_exec_task_t t;
    memset(&t, 0, sizeof t);
    t.task_id = i + 1;
    memcpy(t.goal, op->goal, sizeof t.goal);
    memcpy(t.kp, sc.control.kp, sizeof t.kp);
    t.xi1 = sc.control.xi1;
    t.xi2 = sc.control.xi2;
    t.tolerance = op->tolerance;
    t.rest_speed = op->rest_speed;
    t.stall_time_s = sc.control.stall_time_s;
    t.utime = w.seen ? w.last.utime : 0;
    if (fill_field(&sc, &t) != FIRAS_OK) { /* the loader bounds the counts */
      fprintf(stderr, "firas-plan: the scenario's field does not fit a task\n");
      failed = 1;
      break;
    }

    memset(&w, 0, sizeof w);
    w.task_id = t.task_id;
    w.min_clearance = INFINITY;
    w.min_object = -1;
    int64_t next_pub = 0;
    const char *outcome = NULL;
    while (!outcome) {
      int64_t now = firas_wall_ns();
      if (g_stop) {
        outcome = "INTERRUPTED";
        break;
      }
      if (now > wall_end) {
        outcome = "WALL_TIMEOUT";
        break;
      }
      if (now >= next_pub) {
        firas_exec_task_t_publish(lcm, ch_task, &t);
        next_pub = now + (w.seen ? 250 : 50) * 1000000LL;
      }
      if (lcm_handle_timeout(lcm, 10) < 0 && !g_stop) {
        fprintf(stderr, "firas-plan: LCM failed\n");
        outcome = "LCM_ERROR";
        break;
      }
      if (!w.fresh)
        continue;
      w.fresh = 0;
      if (w.last.state == FIRAS_EXEC_STATUS_T_REACHED)
        outcome = "REACHED";
      else if (w.last.state == FIRAS_EXEC_STATUS_T_STALLED)
        outcome = "STALLED";
      else if ((double)(w.last.utime - w.first_utime) > op->timeout_s * 1e6)
        outcome = "TIMEOUT";
    }
    if (strcmp(outcome, "REACHED") != 0)
      failed = 1;
    if (w.seen) {
      char field[160] = "";
      if (w.min_object >= 0)
        snprintf(field, sizeof field,
                 ", min clearance %.4g m (object %d, the controller's "
                 "figure)%s",
                 w.min_clearance, w.min_object,
                 w.penetration ? ", PENETRATION reported" : "");
      printf("op %d/%d move goal [%g %g %g]: %s at sim %.3f s (%.3f s after "
             "start), distance %.4g m, speed %.3g m/s, last state %s%s\n",
             i + 1, sc.num_ops, op->goal[0], op->goal[1], op->goal[2], outcome,
             w.last.utime * 1e-6, (w.last.utime - w.first_utime) * 1e-6,
             w.last.distance, w.last.speed, state_name(w.last.state), field);
    } else
      printf("op %d/%d move goal [%g %g %g]: %s, no status for task %lld "
             "(is firas-execution running?)\n",
             i + 1, sc.num_ops, op->goal[0], op->goal[1], op->goal[2], outcome,
             (long long)t.task_id);
    fflush(stdout);
  }
  firas_exec_status_t_unsubscribe(lcm, sub);
  lcm_destroy(lcm);
  return failed ? 1 : 0;
}
