/* Writes the fuzzers' seed corpus and the guard's regression files:
 *   make_inputs DIR   ->  DIR/seeds/TYPE/vN.bin   valid messages of each type
 *                         DIR/crashes/TYPE-what.bin
 * tests/data/fuzz/ was made by it. Each crash file is a message that
 * crashed, overran or leaked in lcm-gen's decoder before the guard (issue
 * 10): a count of 2^31-1 (the allocation fails, the decoder writes through
 * NULL), a count of 2^29+1 or more (8 * count overflows lcm_coretypes.h's
 * int total_size: the length check passes, it reads past the buffer), a
 * truncated task (what it allocated is never freed), a string length of
 * 0 (no NUL: a reader runs past it) or past the end. Offsets are those of
 * the .lcm layouts (see guard.c). Exit 0, or 1 if a file cannot be
 * written or one passes the guard. Prints the guard's reason for each. */
#include <stdint.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>

#include "guard_samples.h"

static unsigned char buf[1 << 17];

static int write_file(const char *dir, const char *name, const void *b, int len)
{
  char path[2100];
  snprintf(path, sizeof path, "%s/%s", dir, name);
  FILE *f = fopen(path, "wb");
  if (!f || fwrite(b, 1, (size_t)len, f) != (size_t)len) {
    fprintf(stderr, "make_inputs: %s: cannot write\n", path);
    if (f)
      fclose(f);
    return 1;
  }
  return fclose(f) != 0;
}

static void put32(unsigned char *p, uint32_t v)
{
  p[0] = (unsigned char)(v >> 24), p[1] = (unsigned char)(v >> 16);
  p[2] = (unsigned char)(v >> 8), p[3] = (unsigned char)v;
}

/* One crash file: variant's message with value at offset, cut to len
 * bytes (0: whole). */
static int crash(const char *dir, const char *name, const char *type, int variant,
                 int offset, uint32_t value, int len)
{
  const sample_type_t *t = sample_type(type);
  int n = sample_encode(t, variant, 7, buf, sizeof buf);
  if (offset >= 0)
    put32(buf + offset, value);
  n = len > 0 && len < n ? len : n;
  char why[256] = "";
  if (t->guard(buf, n, why, sizeof why) == FIRAS_OK) {
    fprintf(stderr, "make_inputs: %s passes the guard\n", name);
    return 1;
  }
  printf("%s: %s\n", name, why); /* what the guard says */
  return write_file(dir, name, buf, n);
}

int main(int argc, char **argv)
{
  if (argc != 2) {
    fprintf(stderr, "usage: make_inputs DIR\n");
    return 2;
  }
  char dir[900], sub[1000];
  int bad = 0;
  snprintf(dir, sizeof dir, "%s/seeds", argv[1]);
  mkdir(argv[1], 0777);
  mkdir(dir, 0777);
  for (int k = 0; k < SAMPLE_TYPES; k++) {
    snprintf(sub, sizeof sub, "%s/%s", dir, sample_types[k].name);
    mkdir(sub, 0777);
    for (int v = 0; v < 5; v++) {
      char name[32];
      snprintf(name, sizeof name, "v%d.bin", v);
      int n = sample_encode(&sample_types[k], v, 11u + (unsigned)v, buf, sizeof buf);
      bad |= write_file(sub, name, buf, n);
    }
  }
  snprintf(dir, sizeof dir, "%s/crashes", argv[1]);
  mkdir(dir, 0777);
  const uint32_t big = 0x7fffffffu, wrap = 0x20000001u;
  bad |= crash(dir, "exec_task-num_objects-2147483647-181b.bin", "exec_task", 0, 113, big, 181);
  bad |= crash(dir, "exec_task-num_objects-536870913.bin", "exec_task", 0, 113, wrap, 0);
  bad |= crash(dir, "exec_task-num_psps-2147483647.bin", "exec_task", 0, 117, big, 0);
  bad |= crash(dir, "exec_task-num_psps-536870913.bin", "exec_task", 0, 117, wrap, 0);
  bad |= crash(dir, "exec_task-num_joints-536870913.bin", "exec_task", 0, 137, wrap, 0);
  bad |= crash(dir, "exec_task-num_posture-negative.bin", "exec_task", 0, 230, 0xffffffffu, 0);
  bad |= crash(dir, "exec_task-primitives-2147483647.bin", "exec_task", 1, 117, big, 400);
  bad |= crash(dir, "exec_task-truncated-131b.bin", "exec_task", 1, -1, 0, 131);
  bad |= crash(dir, "exec_status-num_objects-536870913.bin", "exec_status", 0, 134, wrap, 0);
  bad |= crash(dir, "exec_status-num_objects-2147483647.bin", "exec_status", 0, 134, big, 0);
  bad |= crash(dir, "action-num_path-536870913.bin", "action", 0, 73, wrap, 0);
  bad |= crash(dir, "action-num_via-2147483647.bin", "action", 0, 174, big, 0);
  bad |= crash(dir, "action_status-detail-2147483647.bin", "action_status", 0, 34, big, 0);
  bad |= crash(dir, "action_status-detail-0.bin", "action_status", 0, 34, 0, 0);
  bad |= crash(dir, "action_status-num_attempts-536870913.bin", "action_status", 0, 123, wrap, 0);
  bad |= crash(dir, "scenario_msg-json-2147483647.bin", "scenario_msg", 0, 26, big, 0);
  bad |= crash(dir, "arm_state-num_joints-2147483647.bin", "arm_state", 0, 24, big, 0);
  bad |= crash(dir, "objects-num_objects-2147483647.bin", "objects", 0, 24, big, 0);
  bad |= crash(dir, "world-num_objects-536870913.bin", "world", 0, 32, wrap, 0);
  bad |= crash(dir, "mission_status-detail-2147483647.bin", "mission_status", 0, 46, big, 0);
  bad |= crash(dir, "mission_status-num_ops-536870913.bin", "mission_status", 0, 51, wrap, 0);
  return bad;
}
