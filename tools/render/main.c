/* firas-render: the scene off-screen (OSMesa) as a PNG sequence at a frame
 * rate of SIM time, from a log (LCM's file:// provider at full speed) or
 * live from the bus (which is also what lcm-logplayer replays into); or
 * --bench. See README.md; the pieces:
 *   cli.c        flags and their checks
 *   run.c        the bus, the receive loop, the summary
 *   scheduler.c  messages -> frames (main thread)
 *   worker.c     the render thread: scene, frames -> PNGs
 *   video.c      --mp4 with ffmpeg
 *   bench.c      --bench on bench.json
 * Exit status: 0 done, 1 rendering failed, 2 bad arguments or input. */
#include "app.h"

static int exit_status(rnd_outcome_t r)
{
  switch (r) {
  case RND_DONE:
  case RND_HELP: return 0;
  case RND_FAILED: return 1;
  case RND_USER: return 2;
  }
  return 1;
}

int main(int argc, char **argv)
{
  static app_t app; /* zeroed; large */
  rnd_outcome_t r = rnd_cli_parse(argc, argv, &app.o);
  if (r == RND_DONE)
    r = app.o.bench ? rnd_bench(&app.o) : rnd_run(&app);
  return exit_status(r);
}
