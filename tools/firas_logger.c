/* firas-logger: records every message on the bus into an LCM log file, in
 * lcm-logger's own format (read by lcm-logplayer, lcm-spy, LCM's eventlog
 * API), without ever dropping one.
 *
 * Why not lcm-logger itself: LCM 1.3's udpm provider keeps at most as many
 * undispatched messages as its subscriptions' queue capacities, 30 by
 * default, and lcm-logger never raises it (upstream lcm-proj/lcm #345,
 * #611). A lockstep run publishes in bursts of 15-20k messages per second,
 * so lcm-logger loses some whenever it is scheduled a millisecond late.
 * Here the subscription's queue is unbounded (capacity 0). */
#include <errno.h>
#include <lcm/eventlog.h>
#include <lcm/lcm.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "firas/proc.h"

typedef struct {
  lcm_eventlog_t *log;
  int64_t events, bytes;
  int failed;
} recorder_t;

static void on_message(const lcm_recv_buf_t *rbuf, const char *channel, void *user)
{
  recorder_t *r = user;
  lcm_eventlog_event_t ev = {
      .timestamp = rbuf->recv_utime,
      .channellen = (int32_t)strlen(channel),
      .datalen = (int32_t)rbuf->data_size,
      .channel = (char *)channel,
      .data = rbuf->data,
  };
  if (lcm_eventlog_write_event(r->log, &ev) != 0) {
    if (!r->failed)
      fprintf(stderr, "firas-logger: write failed: %s\n", strerror(errno));
    r->failed = 1;
    firas_proc_stop();
    return;
  }
  r->events++;
  r->bytes += ev.datalen;
}

static const char usage[] =
    "usage: firas-logger [--lcm-url URL] [--channel REGEX] [--force] FILE\n"
    "Records the bus (all channels, or those matching REGEX) into FILE in\n"
    "lcm-logger's format, dropping nothing, until SIGINT or SIGTERM.\n"
    "Without --force an existing FILE is left alone (exit 2).\n"
    "Exit status: 0 done, 2 bad flag, or FILE exists, cannot be created or\n"
    "written, 1 LCM failed.\n";

/* Subscribes (LCM compiles the regex then), creates the log file only
 * once the regex is known good, and records until a signal or a write
 * failure. FIRAS_OK, FIRAS_ERR_INVALID_ARG (a bad regex: no file is made),
 * FIRAS_ERR_IO (the file cannot be created, or a write failed) or
 * FIRAS_ERR_LCM. */
static firas_status_t record(const firas_proc_t *p, lcm_t *lcm,
                             const char *regex, recorder_t *r)
{
  lcm_subscription_t *sub = lcm_subscribe(lcm, regex, on_message, r);
  if (sub == NULL) { /* LCM's own line above says where */
    fprintf(stderr, "firas-logger: --channel '%s' is not a valid regular expression\n",
            regex);
    return FIRAS_ERR_INVALID_ARG;
  }
  lcm_subscription_set_queue_capacity(sub, 0); /* 0: unbounded */
  /* No message is dispatched before firas_proc_spin: none is lost. */
  r->log = lcm_eventlog_create(p->args[0], "w");
  if (!r->log) {
    fprintf(stderr, "firas-logger: cannot create %s: %s\n", p->args[0], strerror(errno));
    lcm_unsubscribe(lcm, sub);
    return FIRAS_ERR_IO;
  }
  fprintf(stderr, "firas-logger: recording %s into %s\n", regex, p->args[0]);
  firas_status_t st = firas_proc_spin(p, lcm);
  /* Take what is already queued, then close the file. */
  while (!r->failed && lcm_handle_timeout(lcm, 0) > 0)
    ;
  lcm_unsubscribe(lcm, sub);
  lcm_eventlog_destroy(r->log);
  return r->failed ? FIRAS_ERR_IO : st;
}

int main(int argc, char **argv)
{
  const char *regex = ".*";
  int force = 0;
  const firas_flag_t flags[] = {
      {.name = "channel", .kind = FIRAS_FLAG_STRING, .out = &regex},
      {.name = "force", .kind = FIRAS_FLAG_SWITCH, .out = &force, .value = 1},
      {0}};
  const firas_proc_spec_t spec = {
      .program = "firas-logger", .usage = usage, .common = FIRAS_PROC_LCM_URL,
      .flags = flags, .min_args = 1, .max_args = 1, .args_name = "FILE"};
  firas_proc_t p;
  firas_status_t st = firas_proc_parse(&spec, argc, argv, &p);
  if (st != FIRAS_OK || p.exit_now)
    return firas_proc_exit_code(st);
  const char *path = p.args[0];
  struct stat sb;
  if (!force && stat(path, &sb) == 0) {
    fprintf(stderr, "firas-logger: %s exists (use --force to overwrite)\n", path);
    return firas_proc_exit_code(FIRAS_ERR_IO);
  }
  recorder_t r = {0};
  lcm_t *lcm = NULL;
  if ((st = firas_proc_lcm(&p, &lcm)) != FIRAS_OK)
    return firas_proc_exit_code(st);
  firas_proc_signals(0);
  st = record(&p, lcm, regex, &r);
  lcm_destroy(lcm);
  if (st == FIRAS_ERR_INVALID_ARG)
    return firas_proc_exit_code(st);
  fprintf(stderr, "firas-logger: %lld events, %lld bytes of messages\n", (long long)r.events,
          (long long)r.bytes);
  return firas_proc_exit_code(st);
}
