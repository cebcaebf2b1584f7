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
#include <lcm/lcm.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "firas/bus.h"
#include "firas/guard.h"
#include "firas/proc.h"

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
  firas_drop_log_t drops;            /* invalid messages ignored here */
} view_t;

static void on_arm_state(const lcm_recv_buf_t *rbuf, const char *channel, void *user)
{
  view_t *v = user;
  firas_arm_state_fixed_t m;
  firas_status_t rc = firas_arm_state_decode_fixed(rbuf->data, (int)rbuf->data_size, &m);
  if (rc != FIRAS_OK || m.utime < 0 || !isfinite(m.min_distance) || m.num_contacts < 0) {
    firas_drop(&v->drops, "%s: %s", channel,
               rc != FIRAS_OK ? firas_strerror(rc) : "negative utime or contacts, or a NaN");
    return;
  }
  v->have_state = 1;
  v->state_utime = m.utime;
  v->faults = m.faults;
  v->contacts = m.num_contacts;
  v->min_distance = m.min_distance;
}

static void on_exec_status(const lcm_recv_buf_t *rbuf, const char *channel, void *user)
{
  view_t *v = user;
  firas_exec_status_t m;
  char why[256];
  if (firas_exec_status_decode_guarded(rbuf->data, (int)rbuf->data_size, &m, why,
                                       sizeof why) != FIRAS_OK) {
    firas_drop(&v->drops, "%s: %s", channel, why);
    return;
  }
  if (m.utime < 0 || !isfinite(m.distance) || !isfinite(m.speed) ||
      !firas_all_finite(m.clearance, m.num_objects)) {
    firas_drop(&v->drops, "%s: negative utime or a NaN", channel);
  } else if (m.state != FIRAS_EXEC_STATUS_T_NOT_IN_CONTROL) { /* a refused one's */
    v->have_status = 1;
    v->status_utime = m.utime;
    v->task_id = m.task_id;
    v->exec_state = m.state;
    v->distance = m.distance;
    v->speed = m.speed;
    v->clearance = NAN;
    v->num_objects = m.num_objects;
    for (int i = 0; i < m.num_objects; i++)
      if (isnan(v->clearance) || m.clearance[i] < v->clearance)
        v->clearance = m.clearance[i];
  }
  firas_exec_status_t_decode_cleanup(&m);
}

/* One line, without a newline. */
static void format_line(const view_t *v, char *out, size_t len)
{
  int64_t utime = v->state_utime > v->status_utime ? v->state_utime : v->status_utime;
  int n = snprintf(out, len, "sim %7.3f s", utime * 1e-6);
  if (v->have_status)
    n += snprintf(out + n, len - (size_t)n,
                  "  task %lld %-7s  distance %.4f m  speed %.3f m/s",
                  (long long)v->task_id, firas_exec_state_name(v->exec_state), v->distance,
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

static const char usage[] =
    "usage: firas-progress [--prefix P] [--lcm-url URL] [--tty|--plain] [--help]\n"
    "Watches EXEC_STATUS and ARM_STATE and shows the run's progress until\n"
    "SIGINT or SIGTERM.\n"
    "  --prefix P     channel prefix (default none)\n"
    "  --lcm-url URL  LCM provider (default $LCM_DEFAULT_URL)\n"
    "  --tty          one line rewritten in place (default when stdout is a terminal)\n"
    "  --plain        plain lines: one per change of task or state, else one\n"
    "                 per second of wall time or half second of sim time,\n"
    "                 whichever comes first (default when it is not)\n"
    "  --version      the firas version\n"
    "exit status: 0 stopped by a signal, 1 LCM failed, 2 usage error\n";

/* What is on the screen, and when the next line is due. */
typedef struct {
  int tty;
  int64_t period_ns, next_print, shown_task, next_sim_print;
  int shown_state, dirty, line_open;
  char line[256];
} screen_t;

/* Shows v if the task or state changed, or a line is due. */
static void show(screen_t *o, const view_t *v)
{
  if (!v->have_state && !v->have_status)
    return;
  int changed = v->have_status &&
                (v->task_id != o->shown_task || v->exec_state != o->shown_state);
  int64_t now = firas_wall_ns();
  int64_t utime = v->state_utime > v->status_utime ? v->state_utime : v->status_utime;
  /* Plain lines: also every half second of sim time, so that a lockstep
   * run faster than the wall clock still shows its course. */
  int due = now >= o->next_print || (!o->tty && utime >= o->next_sim_print);
  if (!changed && (!o->dirty || !due))
    return;
  format_line(v, o->line, sizeof o->line);
  if (o->tty) {
    /* Keep the line of a state that ends (the next one starts below it). */
    printf("\r\033[K%s", o->line);
    o->line_open = 1;
    if (changed && v->exec_state != FIRAS_EXEC_STATUS_T_MOVING &&
        v->exec_state != FIRAS_EXEC_STATUS_T_IDLE) {
      printf("\n");
      o->line_open = 0;
    }
  } else {
    printf("%s\n", o->line);
  }
  fflush(stdout);
  if (v->have_status) {
    o->shown_task = v->task_id;
    o->shown_state = v->exec_state;
  }
  o->dirty = 0;
  o->next_print = now + o->period_ns;
  o->next_sim_print = utime + 500000;
}

/* Watches the bus until a signal. FIRAS_OK or FIRAS_ERR_LCM. */
static firas_status_t watch(const firas_proc_t *p, lcm_t *lcm, int tty)
{
  static view_t v;
  v.clearance = NAN;
  v.min_distance = 1e9;
  v.drops = (firas_drop_log_t){.program = "firas-progress", .log = stderr};
  lcm_subscription_t *s1 = lcm_subscribe(lcm, p->ch.arm_state, on_arm_state, &v);
  lcm_subscription_t *s2 = lcm_subscribe(lcm, p->ch.exec_status, on_exec_status, &v);
  /* A watcher may miss states: only the latest matters. */
  lcm_subscription_set_queue_capacity(s1, 4);
  screen_t o = {.tty = tty, .period_ns = tty ? 100000000LL : 1000000000LL,
                .shown_task = -1, .shown_state = -1};
  firas_status_t st = FIRAS_OK;
  while (!firas_proc_stopping() && st == FIRAS_OK) {
    int handled = 0;
    st = firas_proc_handle(p, lcm, 50, &handled);
    o.dirty |= handled;
    if (st == FIRAS_OK && !firas_proc_stopping())
      show(&o, &v);
  }
  /* The last word: where the run was when it was stopped. */
  if (st == FIRAS_OK && (v.have_state || v.have_status)) {
    format_line(&v, o.line, sizeof o.line);
    if (tty && (o.line_open || o.dirty))
      printf("\r\033[K%s\n", o.line);
    else if (!tty && o.dirty)
      printf("%s\n", o.line);
    fflush(stdout);
  }
  if (v.drops.dropped)
    fprintf(stderr, "firas-progress: ignored %lld invalid messages\n",
            (long long)v.drops.dropped);
  lcm_unsubscribe(lcm, s1);
  lcm_unsubscribe(lcm, s2);
  return st;
}

int main(int argc, char **argv)
{
  int tty = isatty(STDOUT_FILENO);
  const firas_flag_t flags[] = {
      {.name = "tty", .kind = FIRAS_FLAG_SWITCH, .out = &tty, .value = 1},
      {.name = "plain", .kind = FIRAS_FLAG_SWITCH, .out = &tty, .value = 0},
      {0}};
  const firas_proc_spec_t spec = {.program = "firas-progress", .usage = usage,
                                  .common = FIRAS_PROC_BUS, .flags = flags};
  firas_proc_t p;
  lcm_t *lcm = NULL;
  firas_status_t st = firas_proc_parse(&spec, argc, argv, &p);
  if (st != FIRAS_OK || p.exit_now)
    return firas_proc_exit_code(st);
  if ((st = firas_proc_lcm(&p, &lcm)) != FIRAS_OK)
    return firas_proc_exit_code(st);
  firas_proc_signals(FIRAS_PROC_IGNORE_SIGPIPE);
  st = watch(&p, lcm, tty);
  lcm_destroy(lcm);
  return firas_proc_exit_code(st);
}
