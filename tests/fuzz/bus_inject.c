/* Publishes hostile messages onto a live bus (LCM_DEFAULT_URL: run it in
 * tools/netns.sh with the processes under test):
 *   bus_inject [--prefix P] [--times N] [--gap-us U] FILE...
 * Each FILE, TYPE-what.bin as in tests/data/fuzz/crashes, is published N
 * times (default 1) on its type's channel (exec_task -> EXEC_TASK, ...),
 * U microseconds apart (default 100, so that the receiver's socket buffer
 * does not drop them). Exit 0 when every message was published, 1 if not,
 * 2 on a bad command line. */
#define _POSIX_C_SOURCE 200809L
#include <lcm/lcm.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "firas/bus.h"

static const struct {
  const char *type, *channel;
} channels[] = {{"exec_task", FIRAS_CH_EXEC_TASK},     {"exec_status", FIRAS_CH_EXEC_STATUS},
                {"action", FIRAS_CH_ACTION},           {"action_status", FIRAS_CH_ACTION_STATUS},
                {"scenario_msg", FIRAS_CH_SCENARIO},   {"arm_state", FIRAS_CH_ARM_STATE},
                {"arm_command", FIRAS_CH_ARM_COMMAND}, {"objects", FIRAS_CH_OBJECTS},
                {"world", FIRAS_CH_WORLD},
                {"mission_status", FIRAS_CH_MISSION_STATUS},
                {"scenario_request", FIRAS_CH_SCENARIO_REQUEST}};

/* FILE's channel from its name (TYPE-...), or NULL. */
static const char *channel_of(const char *path)
{
  const char *base = strrchr(path, '/');
  base = base ? base + 1 : path;
  size_t n = strcspn(base, "-");
  for (size_t i = 0; i < sizeof channels / sizeof channels[0]; i++)
    if (strlen(channels[i].type) == n && !strncmp(base, channels[i].type, n))
      return channels[i].channel;
  return NULL;
}

static int publish_file(lcm_t *lcm, const char *prefix, const char *path, long times,
                        long gap_us)
{
  static unsigned char buf[1 << 20];
  const char *base = channel_of(path);
  char ch[FIRAS_CHANNEL_MAX];
  FILE *f = fopen(path, "rb");
  if (!base || !f || firas_channel_name(ch, sizeof ch, prefix, base) != FIRAS_OK) {
    fprintf(stderr, "bus_inject: %s: %s\n", path,
            !base ? "not TYPE-what.bin of a known type" : "cannot read it");
    if (f)
      fclose(f);
    return 1;
  }
  int len = (int)fread(buf, 1, sizeof buf, f);
  fclose(f);
  struct timespec gap = {gap_us / 1000000, (gap_us % 1000000) * 1000};
  for (long i = 0; i < times; i++) {
    if (lcm_publish(lcm, ch, buf, len) != 0)
      return 1;
    if (gap_us > 0)
      nanosleep(&gap, NULL);
  }
  return 0;
}

int main(int argc, char **argv)
{
  const char *prefix = NULL;
  long times = 1, gap_us = 100;
  int i = 1;
  for (; i + 1 < argc && argv[i][0] == '-'; i += 2) {
    char *end;
    long v = strtol(argv[i + 1], &end, 10);
    if (!strcmp(argv[i], "--prefix"))
      prefix = argv[i + 1];
    else if (!strcmp(argv[i], "--times") && *end == '\0' && v >= 1)
      times = v;
    else if (!strcmp(argv[i], "--gap-us") && *end == '\0' && v >= 0)
      gap_us = v;
    else
      break;
  }
  if (i >= argc || argv[i][0] == '-') {
    fprintf(stderr, "usage: bus_inject [--prefix P] [--times N] [--gap-us U] FILE...\n");
    return 2;
  }
  lcm_t *lcm = lcm_create(NULL);
  if (!lcm) {
    fprintf(stderr, "bus_inject: cannot open the bus\n");
    return 1;
  }
  int bad = 0;
  for (; i < argc; i++)
    bad |= publish_file(lcm, prefix, argv[i], times, gap_us);
  lcm_destroy(lcm);
  return bad;
}
