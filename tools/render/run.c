/* A run of firas-render: the bus (a log through LCM's file:// provider, or
 * live), the render thread, the receive loop, the summary. */
#include <errno.h>
#include <lcm/eventlog.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "app.h"
#include "firas_scenario_request_t.h"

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

/* --out, created. */
static rnd_outcome_t make_out(const options_t *o)
{
  char msg[PATH_MAX + 128];
  if (mkdir_p(o->out)) {
    snprintf(msg, sizeof msg, "--out %s: cannot create the directory: %s", o->out,
             strerror(errno));
    return rnd_die_user(msg);
  }
  return RND_DONE;
}

/* The log through file:// at full speed, after checking it is one. */
static rnd_outcome_t open_log(const char *log, lcm_t **lcm)
{
  char real[PATH_MAX], url[PATH_MAX + 32], msg[PATH_MAX + 128];
  FILE *f = fopen(log, "rb");
  if (!f || !realpath(log, real)) {
    snprintf(msg, sizeof msg, "%s: cannot read: %s", log, strerror(errno));
    if (f)
      fclose(f);
    return rnd_die_user(msg);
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
  snprintf(msg, sizeof msg, "%s: not an LCM log (or empty)", log);
  if (!ev)
    return rnd_die_user(msg);
  /* speed=0: as fast as the events are handled, none skipped. */
  snprintf(url, sizeof url, "file://%s?speed=0", real);
  if (!(*lcm = lcm_create(url)))
    return rnd_die_user(msg);
  return RND_DONE;
}

static rnd_outcome_t open_bus(const options_t *o, lcm_t **lcm)
{
  if (o->log)
    return open_log(o->log, lcm);
  return firas_proc_lcm(&o->proc, lcm) == FIRAS_OK ? RND_DONE : RND_USER;
}

/* Live: a SCENARIO_REQUEST, every 500 ms of wall time until a SCENARIO
 * came (started after the plant's, the renderer would wait for the next
 * periodic one, or for none once the plant stopped). The SCENARIO handler
 * runs on this thread, so a->scn_json is read here without the lock. */
static void ask_scenario(app_t *a, lcm_t *lcm, int64_t *next_ns)
{
  const int64_t now = firas_wall_ns();
  if (a->scn_json || now < *next_ns)
    return;
  firas_scenario_request_t m = {.utime = a->have_last ? a->last_utime : 0,
                                .requester = (char *)PROG};
  uint8_t buf[128];
  const int len = firas_scenario_request_t_encode(buf, 0, sizeof buf, &m);
  if (len < 0 || lcm_publish(lcm, a->o.proc.ch.scenario_request, buf, (unsigned)len) != 0)
    fprintf(stderr, PROG ": warning: publishing %s failed\n", a->o.proc.ch.scenario_request);
  *next_ns = now + 500000000LL;
}

/* Receives until the log ends, a signal, a failure or --idle. */
static void receive(app_t *a, lcm_t *lcm)
{
  const options_t *o = &a->o;
  if (!o->live) {
    while (!firas_proc_stopping() && !rnd_has_failed(a) && lcm_handle(lcm) == 0)
      ;
    return;
  }
  fprintf(stderr, PROG ": listening (%s)\n", o->url ? o->url : "LCM_DEFAULT_URL");
  int64_t next_request_ns = 0;
  while (!firas_proc_stopping() && !rnd_has_failed(a)) {
    ask_scenario(a, lcm, &next_request_ns);
    if (firas_proc_handle(&o->proc, lcm, 100, NULL) != FIRAS_OK)
      break;
    if (o->idle_s > 0 && a->have_last &&
        (firas_wall_ns() - a->last_state_ns) * 1e-9 > o->idle_s)
      break;
  }
  while (lcm_handle_timeout(lcm, 0) > 0) /* what is already queued */
    ;
}

/* The summary and the warnings; the outcome of the run. */
static rnd_outcome_t report(const app_t *a, int interrupted)
{
  const options_t *o = &a->o;
  rnd_outcome_t ret = RND_DONE;
  if (a->failed) {
    fprintf(stderr, PROG ": %s\n", a->fail_msg);
    ret = a->failed;
  } else if (interrupted) {
    fprintf(stderr, PROG ": interrupted: %lld frames written\n", (long long)a->frames);
    ret = RND_FAILED;
  } else if (!a->frames) {
    fprintf(stderr, PROG ": no ARM_STATE %s: no frame\n", o->live ? "received" : "in the log");
    ret = RND_USER;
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
  return ret;
}

rnd_outcome_t rnd_run(app_t *a)
{
  lcm_t *lcm;
  rnd_outcome_t ret = make_out(&a->o);
  if (ret != RND_DONE || (ret = open_bus(&a->o, &lcm)) != RND_DONE)
    return ret;
  pthread_mutex_init(&a->mu, NULL);
  pthread_cond_init(&a->cv, NULL);
  rnd_sched_subscribe(a, lcm);
  firas_proc_signals(0);
  pthread_t th;
  if (pthread_create(&th, NULL, rnd_worker, a)) {
    lcm_destroy(lcm);
    fprintf(stderr, PROG ": cannot start the render thread\n");
    return RND_FAILED;
  }
  receive(a, lcm);
  int interrupted = a->o.log && firas_proc_stopping();
  rnd_sched_flush(a);
  pthread_join(th, NULL);
  lcm_destroy(lcm);
  ret = report(a, interrupted);
  if (ret == RND_DONE && a->o.mp4)
    rnd_make_mp4(&a->o, a->first_k); /* its failure is said; the frames stand */
  fflush(stdout);
  rnd_sched_free(a);
  return ret;
}
