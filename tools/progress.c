/*
 * firas-progress: shows how a run is going, from what crosses the bus
 * (EXEC_STATUS and ARM_STATE): sim time, task, state, distance to the goal,
 * tool speed, clearance, contacts. On a terminal one line is rewritten in
 * place (at most 10 times a second of wall time) and kept whenever the task
 * or the state changes; otherwise one plain line per change of task or
 * state and, in between, one per second of wall time or half second of sim
 * time, whichever comes first. It only watches: it never
 * publishes, and it runs until SIGINT or SIGTERM (then prints the last
 * line it has and exits 0).
 * Exit: 0 on a signal, 1 LCM failed, 2 usage error.
 */
#include <getopt.h>
#include <lcm/lcm.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "firas/bus.h"
#include "firas_arm_state_t.h"
#include "firas_exec_status_t.h"

static volatile sig_atomic_t g_stop;
static void on_signal(int sig) { (void)sig; g_stop = 1; }

typedef struct {
  int have_state, have_status;
  /* from ARM_STATE */
  int64_t state_utime;
  int faults, contacts;
  double min_distance; /* m; >= 1e8: no object */
  /* from EXEC_STATUS */
  int64_t status_utime, task_id;
  int exec_state;
  int num_objects;                   /* of the current task */
  double distance, speed, clearance; /* clearance: NAN when no object */
  int64_t dropped;                   /* invalid messages ignored here */
} view_t;

static const char *state_name(int s)
{
  static const char *names[] = {"IDLE", "MOVING", "REACHED", "STALLED", "FAULT"};
  return s >= 0 && s <= 4 ? names[s] : "?";
}

static void on_arm_state(const lcm_recv_buf_t *rbuf, const char *channel,
                         const firas_arm_state_t *m, void *user)
{
  (void)rbuf;
  (void)channel;
  view_t *v = user;
  if (m->utime < 0 || !isfinite(m->min_distance) || m->num_contacts < 0) {
    v->dropped++;
    return;
  }
  v->have_state = 1;
  v->state_utime = m->utime;
  v->faults = m->faults;
  v->contacts = m->num_contacts;
  v->min_distance = m->min_distance;
}

static void on_exec_status(const lcm_recv_buf_t *rbuf, const char *channel,
                           const firas_exec_status_t *m, void *user)
{
  (void)rbuf;
  (void)channel;
  view_t *v = user;
  if (m->utime < 0 || !isfinite(m->distance) || !isfinite(m->speed) ||
      m->num_objects < 0 || !firas_all_finite(m->clearance, m->num_objects)) {
    v->dropped++;
    return;
  }
  v->have_status = 1;
  v->status_utime = m->utime;
  v->task_id = m->task_id;
  v->exec_state = m->state;
  v->distance = m->distance;
  v->speed = m->speed;
  v->clearance = NAN;
  v->num_objects = m->num_objects;
  for (int i = 0; i < m->num_objects; i++)
    if (isnan(v->clearance) || m->clearance[i] < v->clearance)
      v->clearance = m->clearance[i];
}

/* One line, without a newline. */
static void format_line(const view_t *v, char *out, size_t len)
{
  int64_t utime = v->state_utime > v->status_utime ? v->state_utime : v->status_utime;
  int n = snprintf(out, len, "sim %7.3f s", utime * 1e-6);
  if (v->have_status)
    n += snprintf(out + n, len - (size_t)n,
                  "  task %lld %-7s  distance %.4f m  speed %.3f m/s",
                  (long long)v->task_id, state_name(v->exec_state), v->distance,
                  v->speed);
  else
    n += snprintf(out + n, len - (size_t)n, "  (no EXEC_STATUS yet)");
  /* Clearance only when the task has objects: the plant's ground truth
   * (ARM_STATE min_distance) or the execution's PSP clearance, the smaller. */
  double clearance = v->clearance;
  if (v->num_objects > 0 && v->have_state && v->min_distance < 1e8 &&
      (isnan(clearance) || v->min_distance < clearance))
    clearance = v->min_distance;
  if (v->num_objects > 0 && !isnan(clearance))
    n += snprintf(out + n, len - (size_t)n, "  clearance %.4f m", clearance);
  if (v->have_state && v->contacts > 0)
    n += snprintf(out + n, len - (size_t)n, "  contacts %d", v->contacts);
  if (v->have_state && (v->faults & FIRAS_ARM_STATE_T_FAULT_WATCHDOG))
    n += snprintf(out + n, len - (size_t)n, "  BRAKING");
  else if (v->have_state && (v->faults & FIRAS_ARM_STATE_T_FAULT_WAITING))
    snprintf(out + n, len - (size_t)n, "  (plant waiting)");
}

static void usage(FILE *f)
{
  fprintf(f,
          "usage: firas-progress [--prefix P] [--lcm-url URL] [--tty|--plain] [--help]\n"
          "Watches EXEC_STATUS and ARM_STATE and shows the run's progress until\n"
          "SIGINT or SIGTERM.\n"
          "  --prefix P     channel prefix (default none)\n"
          "  --lcm-url URL  LCM provider (default $LCM_DEFAULT_URL)\n"
          "  --tty          one line rewritten in place (default when stdout is a terminal)\n"
          "  --plain        plain lines: one per change of task or state, else one\n"
          "                 per second of wall time or half second of sim time,\n"
          "                 whichever comes first (default when it is not)\n"
          "exit status: 0 stopped by a signal, 1 LCM failed, 2 usage error\n");
}

int main(int argc, char **argv)
{
  const char *prefix = "", *url = NULL;
  int tty = isatty(STDOUT_FILENO);
  static const struct option opts[] = {{"prefix", required_argument, 0, 'p'},
                                       {"lcm-url", required_argument, 0, 'u'},
                                       {"tty", no_argument, 0, 't'},
                                       {"plain", no_argument, 0, 'P'},
                                       {"help", no_argument, 0, 'h'},
                                       {0, 0, 0, 0}};
  opterr = 0;
  int c;
  while ((c = getopt_long(argc, argv, "", opts, NULL)) != -1) {
    switch (c) {
    case 'p': prefix = optarg; break;
    case 'u': url = optarg; break;
    case 't': tty = 1; break;
    case 'P': tty = 0; break;
    case 'h': usage(stdout); return 0;
    default:
      fprintf(stderr, "firas-progress: unknown or incomplete option '%s' (try --help)\n",
              argv[optind - 1]);
      return 2;
    }
  }
  if (optind < argc) {
    fprintf(stderr, "firas-progress: unexpected argument '%s' (try --help)\n",
            argv[optind]);
    return 2;
  }
  char ch_state[FIRAS_CHANNEL_MAX], ch_status[FIRAS_CHANNEL_MAX];
  if (firas_channel_name(ch_state, sizeof ch_state, prefix, FIRAS_CH_ARM_STATE) ||
      firas_channel_name(ch_status, sizeof ch_status, prefix, FIRAS_CH_EXEC_STATUS)) {
    fprintf(stderr, "firas-progress: --prefix: too long\n");
    return 2;
  }
  lcm_t *lcm = lcm_create(url);
  if (!lcm) {
    fprintf(stderr, "firas-progress: cannot open LCM (%s)\n", url ? url : "default URL");
    return 1;
  }
  view_t v;
  memset(&v, 0, sizeof v);
  v.clearance = NAN;
  v.min_distance = 1e9;
  firas_arm_state_t_subscription_t *s1 =
      firas_arm_state_t_subscribe(lcm, ch_state, on_arm_state, &v);
  firas_exec_status_t_subscription_t *s2 =
      firas_exec_status_t_subscribe(lcm, ch_status, on_exec_status, &v);
  /* A watcher may miss states: only the latest matters. */
  firas_arm_state_t_subscription_set_queue_capacity(s1, 4);

  struct sigaction sa;
  memset(&sa, 0, sizeof sa);
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, NULL);
  sigaction(SIGTERM, &sa, NULL);
  signal(SIGPIPE, SIG_IGN);

  const int64_t period_ns = tty ? 100000000LL : 1000000000LL;
  int64_t next_print = 0;
  int64_t shown_task = -1, next_sim_print = 0;
  int shown_state = -1, dirty = 0, line_open = 0, status = 0;
  char line[256];
  while (!g_stop) {
    int r = lcm_handle_timeout(lcm, 50);
    if (r < 0) {
      if (g_stop)
        break;
      fprintf(stderr, "firas-progress: LCM failed\n");
      status = 1;
      break;
    }
    if (r > 0)
      dirty = 1;
    if (!v.have_state && !v.have_status)
      continue;
    int changed = v.have_status && (v.task_id != shown_task || v.exec_state != shown_state);
    int64_t now = firas_wall_ns();
    int64_t utime = v.state_utime > v.status_utime ? v.state_utime : v.status_utime;
    /* Plain lines: also every half second of sim time, so that a lockstep
     * run faster than the wall clock still shows its course. */
    int due = now >= next_print || (!tty && utime >= next_sim_print);
    if (!changed && (!dirty || !due))
      continue;
    format_line(&v, line, sizeof line);
    if (tty) {
      /* Keep the line of a state that ends (the next one starts below it). */
      printf("\r\033[K%s", line);
      line_open = 1;
      if (changed && v.exec_state != FIRAS_EXEC_STATUS_T_MOVING &&
          v.exec_state != FIRAS_EXEC_STATUS_T_IDLE) {
        printf("\n");
        line_open = 0;
      }
    } else {
      printf("%s\n", line);
    }
    fflush(stdout);
    if (v.have_status) {
      shown_task = v.task_id;
      shown_state = v.exec_state;
    }
    dirty = 0;
    next_print = now + period_ns;
    next_sim_print = utime + 500000;
  }
  /* The last word: where the run was when it was stopped. */
  if (status == 0 && (v.have_state || v.have_status)) {
    format_line(&v, line, sizeof line);
    if (tty && (line_open || dirty))
      printf("\r\033[K%s\n", line);
    else if (!tty && dirty)
      printf("%s\n", line);
    fflush(stdout);
  }
  if (v.dropped)
    fprintf(stderr, "firas-progress: ignored %lld invalid messages\n", (long long)v.dropped);
  firas_arm_state_t_unsubscribe(lcm, s1);
  firas_exec_status_t_unsubscribe(lcm, s2);
  lcm_destroy(lcm);
  return status;
}
