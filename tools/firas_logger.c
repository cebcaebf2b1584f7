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
#include <getopt.h>
#include <lcm/eventlog.h>
#include <lcm/lcm.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "firas/bus.h"

static volatile sig_atomic_t stop;
static void on_signal(int sig) { (void)sig; stop = 1; }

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
    stop = 1;
    return;
  }
  r->events++;
  r->bytes += ev.datalen;
}

static void usage(FILE *f)
{
  fprintf(f, "usage: firas-logger [--lcm-url URL] [--channel REGEX] [--force] FILE\n"
             "Records the bus (all channels, or those matching REGEX) into FILE in\n"
             "lcm-logger's format, dropping nothing, until SIGINT or SIGTERM.\n"
             "Without --force an existing FILE is left alone (exit 2).\n");
}

int main(int argc, char **argv)
{
  const char *url = NULL, *regex = ".*";
  int force = 0;
  static const struct option opts[] = {{"lcm-url", required_argument, 0, 'l'},
                                       {"channel", required_argument, 0, 'c'},
                                       {"force", no_argument, 0, 'f'},
                                       {"help", no_argument, 0, 'h'},
                                       {0, 0, 0, 0}};
  int c;
  while ((c = getopt_long(argc, argv, "l:c:fh", opts, NULL)) != -1) {
    switch (c) {
    case 'l': url = optarg; break;
    case 'c': regex = optarg; break;
    case 'f': force = 1; break;
    case 'h': usage(stdout); return 0;
    default: usage(stderr); return 2;
    }
  }
  if (optind != argc - 1) {
    usage(stderr);
    return 2;
  }
  const char *path = argv[optind];
  struct stat st;
  if (!force && stat(path, &st) == 0) {
    fprintf(stderr, "firas-logger: %s exists (use --force to overwrite)\n", path);
    return 2;
  }
  recorder_t r = {.log = lcm_eventlog_create(path, "w")};
  if (!r.log) {
    fprintf(stderr, "firas-logger: cannot create %s: %s\n", path, strerror(errno));
    return 2;
  }
  lcm_t *lcm = lcm_create(url);
  if (!lcm) {
    fprintf(stderr, "firas-logger: cannot create LCM on %s\n", url ? url : "the default URL");
    lcm_eventlog_destroy(r.log);
    return 3;
  }
  lcm_subscription_t *sub = lcm_subscribe(lcm, regex, on_message, &r);
  lcm_subscription_set_queue_capacity(sub, 0); /* 0: unbounded */
  struct sigaction sa = {.sa_handler = on_signal};
  sigaction(SIGINT, &sa, NULL);
  sigaction(SIGTERM, &sa, NULL);
  fprintf(stderr, "firas-logger: recording %s into %s\n", regex, path);
  while (!stop)
    if (lcm_handle_timeout(lcm, 100) < 0 && errno != EINTR)
      break;
  /* Take what is already queued, then close the file. */
  while (!r.failed && lcm_handle_timeout(lcm, 0) > 0)
    ;
  lcm_unsubscribe(lcm, sub);
  lcm_destroy(lcm);
  lcm_eventlog_destroy(r.log);
  fprintf(stderr, "firas-logger: %lld events, %lld bytes of messages\n", (long long)r.events,
          (long long)r.bytes);
  return r.failed ? 3 : 0;
}
