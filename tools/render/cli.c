/* firas-render's command line on the process skeleton (firas/proc.h): the
 * common flags (--scenario, --prefix, --lcm-url, --help, --version), its
 * own flags in a table, then the checks that tie them together. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "app.h"

static const char usage[] =
    "usage: " PROG " --log RUN.lcmlog --out DIR [options]\n"
    "       " PROG " --live --out DIR [options]\n"
    "       " PROG " --bench [--size WxH] [--frames N] [--scenario FILE]\n"
    "Renders a run off-screen (OSMesa) into DIR/PREFIX%06d.png, frame k at\n"
    "sim time k/fps showing the latest ARM_STATE at or before it.\n"
    "  --log FILE          read an lcm-logger log (LCM file:// provider, full speed)\n"
    "  --live              subscribe to the bus (a run, or lcm-logplayer replaying);\n"
    "                      asks the plant for SCENARIO (SCENARIO_REQUEST) until one came\n"
    "  --out DIR           where the frames go (created if missing)\n"
    "  --fps N             frames per second of sim time, 1..1000 (default 30)\n"
    "  --size WxH          frame size in pixels (default 960x720)\n"
    "  --frame-prefix P    frame file names P%06d.png (default frame_)\n"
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
    "  --version           the firas version\n"
    "Exit status: 0 done, 1 rendering failed, 2 bad arguments or input.\n";

rnd_outcome_t rnd_die_user(const char *msg)
{
  fprintf(stderr, PROG ": %s\n", msg);
  return RND_USER;
}

/* The values the flag table cannot check. */
static rnd_outcome_t check_values(const char *size, options_t *o)
{
  if (size) {
    int w, h;
    char x;
    if (sscanf(size, "%d%c%d", &w, &x, &h) != 3 || (x != 'x' && x != 'X') || w < 16 ||
        h < 16 || w > 8192 || h > 8192)
      return rnd_die_user("--size: expected WxH, each in 16..8192");
    o->width = w, o->height = h;
  }
  if (strchr(o->frame_prefix, '/'))
    return rnd_die_user("--frame-prefix: no '/' allowed (the directory is --out)");
  return RND_DONE;
}

rnd_outcome_t rnd_cli_parse(int argc, char **argv, options_t *o)
{
  *o = (options_t){.fps = 30, .width = 960, .height = 720, .frame_prefix = "frame_",
                   .bench_frames = 90};
  long fps = o->fps, frames = o->bench_frames;
  const char *size = NULL;
  const firas_flag_t flags[] = {
      {.name = "log", .kind = FIRAS_FLAG_STRING, .out = &o->log},
      {.name = "live", .kind = FIRAS_FLAG_SWITCH, .out = &o->live, .value = 1},
      {.name = "out", .kind = FIRAS_FLAG_STRING, .out = &o->out},
      {.name = "fps", .kind = FIRAS_FLAG_INT, .out = &fps, .min = 1, .max = 1000,
       .expected = "an integer in 1..1000"},
      {.name = "size", .kind = FIRAS_FLAG_STRING, .out = &size},
      {.name = "frame-prefix", .kind = FIRAS_FLAG_STRING, .out = &o->frame_prefix},
      {.name = "envelopes", .kind = FIRAS_FLAG_SWITCH, .out = &o->envelopes, .value = 1},
      {.name = "mp4", .kind = FIRAS_FLAG_SWITCH, .out = &o->mp4, .value = 1},
      {.name = "idle", .kind = FIRAS_FLAG_DOUBLE, .out = &o->idle_s, .min = 0,
       .max = HUGE_VAL, .min_exclusive = 1, .expected = "a number of seconds > 0"},
      {.name = "bench", .kind = FIRAS_FLAG_SWITCH, .out = &o->bench, .value = 1},
      {.name = "frames", .kind = FIRAS_FLAG_INT, .out = &frames, .min = 2,
       .max = 100000, .expected = "an integer in 2..100000"},
      {.name = NULL}};
  const firas_proc_spec_t spec = {.program = PROG, .usage = usage,
                                  .common = FIRAS_PROC_SCENARIO | FIRAS_PROC_BUS,
                                  .flags = flags};
  if (firas_proc_parse(&spec, argc, argv, &o->proc) != FIRAS_OK)
    return RND_USER;
  if (o->proc.exit_now)
    return RND_HELP;
  o->fps = (int)fps, o->bench_frames = (int)frames;
  o->scenario = o->proc.scenario, o->url = o->proc.lcm_url;
  rnd_outcome_t r = check_values(size, o);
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
