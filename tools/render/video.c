/* --mp4: DIR/NAME.mp4 from the PNGs with ffmpeg, when it is on PATH. */
#include <errno.h>
#include <limits.h>
#include <spawn.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include "app.h"

extern char **environ;

static int on_path(const char *prog)
{
  const char *path = getenv("PATH");
  if (!path)
    return 0;
  char buf[PATH_MAX];
  for (const char *p = path; *p;) {
    const char *e = strchr(p, ':');
    size_t n = e ? (size_t)(e - p) : strlen(p);
    snprintf(buf, sizeof buf, "%.*s/%s", (int)n, n ? p : ".", prog);
    if (access(buf, X_OK) == 0)
      return 1;
    p += n + (e ? 1 : 0);
    if (!e)
      break;
  }
  return 0;
}

rnd_outcome_t rnd_make_mp4(const options_t *o, int64_t first_k)
{
  if (!on_path("ffmpeg")) {
    fprintf(stderr, PROG ": ffmpeg is not installed (not on PATH): no MP4; "
                    "the PNGs are kept in %s\n", o->out);
    return RND_DONE;
  }
  char name[256], in[PATH_MAX], out[PATH_MAX], rate[16], start[32];
  snprintf(name, sizeof name, "%s", o->frame_prefix);
  size_t n = strlen(name);
  while (n && strchr("_-.", name[n - 1]))
    name[--n] = 0;
  snprintf(in, sizeof in, "%s/%s%%06d.png", o->out, o->frame_prefix);
  snprintf(out, sizeof out, "%s/%s.mp4", o->out, n ? name : "frames");
  snprintf(rate, sizeof rate, "%d", o->fps);
  snprintf(start, sizeof start, "%lld", (long long)first_k);
  char *argv[] = {"ffmpeg", "-y", "-loglevel", "error", "-framerate", rate,
                  "-start_number", start, "-i", in, "-vf",
                  "pad=ceil(iw/2)*2:ceil(ih/2)*2", "-c:v", "libx264",
                  "-pix_fmt", "yuv420p", out, NULL};
  pid_t pid;
  if (posix_spawnp(&pid, "ffmpeg", NULL, NULL, argv, environ) != 0) {
    fprintf(stderr, PROG ": cannot start ffmpeg: no MP4; the PNGs are kept\n");
    return RND_FAILED;
  }
  int status;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR)
    ;
  if (!WIFEXITED(status) || WEXITSTATUS(status)) {
    fprintf(stderr, PROG ": ffmpeg failed: no MP4; the PNGs are kept\n");
    return RND_FAILED;
  }
  printf(PROG ": %s\n", out);
  return RND_DONE;
}
