/* firas-render's command line: flags, their checks, --help. */
#include <errno.h>
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "app.h"

static void usage(FILE *f)
{
  fprintf(f,
      "usage: " PROG " --log RUN.lcmlog --out DIR [options]\n"
      "       " PROG " --live --out DIR [options]\n"
      "       " PROG " --bench [--size WxH] [--frames N] [--scenario FILE]\n"
      "Renders a run off-screen (OSMesa) into DIR/PREFIX%%06d.png, frame k at\n"
      "sim time k/fps showing the latest ARM_STATE at or before it.\n"
      "  --log FILE          read an lcm-logger log (LCM file:// provider, full speed)\n"
      "  --live              subscribe to the bus (a run, or lcm-logplayer replaying)\n"
      "  --out DIR           where the frames go (created if missing)\n"
      "  --fps N             frames per second of sim time, 1..1000 (default 30)\n"
      "  --size WxH          frame size in pixels (default 960x720)\n"
      "  --frame-prefix P    frame file names P%%06d.png (default frame_)\n"
      "  --prefix P          channel prefix (P + ARM_STATE, ...), as the other levels\n"
      "  --envelopes         draw each object's influence envelope (translucent)\n"
      "  --scenario FILE     scenario to use when the log/bus carries no SCENARIO\n"
      "                      (live: used at once; a later SCENARIO must agree)\n"
      "  --mp4               also DIR/P.mp4 with ffmpeg, when ffmpeg is on PATH\n"
      "  --lcm-url URL       live: the bus (default: LCM_DEFAULT_URL)\n"
      "  --idle S            live: stop S seconds (wall) after the last ARM_STATE\n"
      "                      (default: run until SIGINT/SIGTERM)\n"
      "  --bench             render throughput and PNG encoding share, then exit\n"
      "  --frames N          frames for --bench (default 90)\n"
      "Exit status: 0 done, 1 rendering failed, 2 bad arguments or input.\n");
}

rnd_outcome_t rnd_die_user(const char *msg)
{
  fprintf(stderr, PROG ": %s\n", msg);
  return RND_USER;
}

static int parse_int(const char *s, int lo, int hi, int *out)
{
  char *e;
  errno = 0;
  long v = strtol(s, &e, 10);
  if (errno || e == s || *e || v < lo || v > hi)
    return -1;
  *out = (int)v;
  return 0;
}

/* The flags that take a value and need a check. */
static rnd_outcome_t parse_value(int c, const char *arg, options_t *o)
{
  switch (c) {
  case 'f':
    if (parse_int(arg, 1, 1000, &o->fps))
      return rnd_die_user("--fps: expected an integer in 1..1000");
    break;
  case 's': {
    int w, h;
    char x;
    if (sscanf(arg, "%d%c%d", &w, &x, &h) != 3 || (x != 'x' && x != 'X') || w < 16 ||
        h < 16 || w > 8192 || h > 8192)
      return rnd_die_user("--size: expected WxH, each in 16..8192");
    o->width = w, o->height = h;
    break;
  }
  case 'F':
    if (strchr(arg, '/'))
      return rnd_die_user("--frame-prefix: no '/' allowed (the directory is --out)");
    o->frame_prefix = arg;
    break;
  case 'i': {
    char *e;
    o->idle_s = strtod(arg, &e);
    if (e == arg || *e || !(o->idle_s > 0) || !isfinite(o->idle_s))
      return rnd_die_user("--idle: expected a number of seconds > 0");
    break;
  }
  case 'n':
    if (parse_int(arg, 2, 100000, &o->bench_frames))
      return rnd_die_user("--frames: expected an integer in 2..100000");
    break;
  }
  return RND_DONE;
}

static rnd_outcome_t parse_flags(int argc, char **argv, options_t *o)
{
  static const struct option opts[] = {
      {"log", required_argument, 0, 'L'},      {"live", no_argument, 0, 'v'},
      {"out", required_argument, 0, 'o'},      {"fps", required_argument, 0, 'f'},
      {"size", required_argument, 0, 's'},     {"frame-prefix", required_argument, 0, 'F'},
      {"prefix", required_argument, 0, 'p'},   {"envelopes", no_argument, 0, 'e'},
      {"scenario", required_argument, 0, 'S'}, {"mp4", no_argument, 0, 'm'},
      {"lcm-url", required_argument, 0, 'u'},  {"idle", required_argument, 0, 'i'},
      {"bench", no_argument, 0, 'b'},          {"frames", required_argument, 0, 'n'},
      {"help", no_argument, 0, 'h'},           {0, 0, 0, 0}};
  int c;
  rnd_outcome_t r;
  while ((c = getopt_long(argc, argv, "h", opts, NULL)) != -1) {
    switch (c) {
    case 'L': o->log = optarg; break;
    case 'v': o->live = 1; break;
    case 'o': o->out = optarg; break;
    case 'p': o->prefix = optarg; break;
    case 'e': o->envelopes = 1; break;
    case 'S': o->scenario = optarg; break;
    case 'm': o->mp4 = 1; break;
    case 'u': o->url = optarg; break;
    case 'b': o->bench = 1; break;
    case 'f': case 's': case 'F': case 'i': case 'n':
      if ((r = parse_value(c, optarg, o)) != RND_DONE)
        return r;
      break;
    case 'h': usage(stdout); return RND_HELP;
    default: usage(stderr); return RND_USER;
    }
  }
  if (optind != argc)
    return rnd_die_user("unexpected argument (see --help)");
  return RND_DONE;
}

rnd_outcome_t rnd_cli_parse(int argc, char **argv, options_t *o)
{
  *o = (options_t){.fps = 30, .width = 960, .height = 720, .prefix = "",
                   .frame_prefix = "frame_", .bench_frames = 90};
  rnd_outcome_t r = parse_flags(argc, argv, o);
  if (r != RND_DONE || o->bench)
    return r;
  if (!!o->log + o->live != 1)
    return rnd_die_user("give exactly one of --log FILE and --live (see --help)");
  if (!o->out)
    return rnd_die_user("--out DIR is required");
  if (o->url && !o->live)
    return rnd_die_user("--lcm-url is for --live (a log is read with file://)");
  if (o->idle_s > 0 && !o->live)
    return rnd_die_user("--idle is for --live");
  return RND_DONE;
}
