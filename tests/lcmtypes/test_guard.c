/* The guard in front of lcm-gen's decoders (lcmtypes/include/firas/
 * guard.h): valid messages of every type pass and decode to what lcm-gen
 * encoded; every truncation, every hostile count (2^31-1, 2^29+1, -1, its
 * bound + 1) written at every position, bad strings, a wrong fingerprint
 * are refused, name their field and allocate nothing; the regression
 * files of tests/data/fuzz/crashes (each crashed or leaked an unguarded
 * level) are refused. Messages are placed to end at a PROT_NONE page, so
 * a read past them is a SIGSEGV, not a silent pass. Linked with
 * --wrap=malloc/calloc/realloc to count allocations. */
#include "check_main.h"
#include <dirent.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>
#include <unistd.h>

#include "guard_samples.h"

extern long alloc_counter; /* tests/alloc_counter.c */

#define CAP (1 << 17)
static unsigned char g_msg[CAP], g_out[CAP];
static char g_why[256];

/* A mapping whose last readable byte is right before a PROT_NONE page. */
typedef struct {
  unsigned char *base, *end;
  size_t size;
} fence_t;

static fence_t fence_make(size_t room)
{
  size_t pg = (size_t)sysconf(_SC_PAGESIZE), data = (room + pg - 1) / pg * pg + pg;
  fence_t f = {.size = data + pg};
  f.base = mmap(NULL, f.size, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
  ck_assert_ptr_ne(f.base, MAP_FAILED);
  ck_assert_int_eq(mprotect(f.base + data, pg, PROT_NONE), 0);
  f.end = f.base + data;
  return f;
}

/* msg's first len bytes, ending at the fence. */
static const unsigned char *fenced(const fence_t *f, const void *msg, int len)
{
  memcpy(f->end - len, msg, (size_t)len);
  return f->end - len;
}

static void fence_free(fence_t *f) { munmap(f->base, f->size); }

/* Refused by the guard and by the guarded decoder, without allocating. */
static firas_status_t refused(const sample_type_t *t, const void *buf, int len)
{
  long before = alloc_counter;
  firas_status_t st = t->guard(buf, len, g_why, sizeof g_why);
  int n = t->round_trip(buf, len, g_out, CAP, NULL, 0);
  long allocated = alloc_counter - before;
  ck_assert_msg(st != FIRAS_OK, "%s: %d bytes passed", t->name, len);
  ck_assert_int_eq(n, -1);
  ck_assert_int_eq(allocated, 0);
  return st;
}

static void put32(unsigned char *p, uint32_t v)
{
  p[0] = (unsigned char)(v >> 24), p[1] = (unsigned char)(v >> 16);
  p[2] = (unsigned char)(v >> 8), p[3] = (unsigned char)v;
}

START_TEST(valid_messages_pass_and_decode_equal)
{
  for (int k = 0; k < SAMPLE_TYPES; k++) {
    const sample_type_t *t = &sample_types[k];
    for (int v = 0; v < 40; v++) {
      int len = sample_encode(t, v, 100u + (unsigned)v, g_msg, CAP);
      ck_assert_int_gt(len, 8);
      fence_t f = fence_make((size_t)len);
      const unsigned char *b = fenced(&f, g_msg, len);
      ck_assert_msg(t->guard(b, len, g_why, sizeof g_why) == FIRAS_OK, "%s variant %d: %s",
                    t->name, v, g_why);
      ck_assert_int_eq(t->lcmgen_decode(b, len), len);
      int n = t->round_trip(b, len, g_out, CAP, g_why, sizeof g_why);
      ck_assert_msg(n == len, "%s variant %d: %d bytes back of %d: %s", t->name, v, n, len,
                    g_why);
      ck_assert_int_eq(memcmp(g_out, g_msg, (size_t)len), 0);
      fence_free(&f);
    }
  }
}
END_TEST

START_TEST(every_truncation_refused)
{
  for (int k = 0; k < SAMPLE_TYPES; k++) {
    const sample_type_t *t = &sample_types[k];
    for (int v = 1; v < 6; v++) {
      int len = sample_encode(t, v, 200u + (unsigned)v, g_msg, CAP);
      fence_t f = fence_make((size_t)len);
      /* every cut of the small ones; of the largest, every one in the
       * first 4 kB and one in 61 after */
      for (int cut = 0; cut < len; cut += cut < 4096 ? 1 : 61) {
        firas_status_t st = refused(t, fenced(&f, g_msg, cut), cut);
        ck_assert_msg(st == FIRAS_ERR_SIZE && strstr(g_why, "truncated"),
                      "%s cut %d: %d %s", t->name, cut, st, g_why);
      }
      fence_free(&f);
    }
  }
}
END_TEST

/* Every hostile count written at every position of small messages: never
 * a crash, a read past the end or an allocation on refusal; what passes
 * decodes and re-encodes to the same bytes. */
START_TEST(hostile_counts_anywhere)
{
  static const uint32_t hostile[] = {0x7fffffffu, 0x20000001u, 0xffffffffu, 0x80000000u,
                                     65u, 257u};
  for (int k = 0; k < SAMPLE_TYPES; k++) {
    const sample_type_t *t = &sample_types[k];
    for (int v = 2; v < 6; v++) {
      int len = sample_encode(t, v, 300u + (unsigned)v, g_msg, CAP);
      fence_t f = fence_make((size_t)len);
      unsigned char *b = (unsigned char *)fenced(&f, g_msg, len);
      for (int pos = 8; pos + 4 <= len; pos++) {
        for (size_t h = 0; h < sizeof hostile / sizeof hostile[0]; h++) {
          put32(b + pos, hostile[h]);
          if (t->guard(b, len, g_why, sizeof g_why) != FIRAS_OK) {
            refused(t, b, len);
          } else {
            int n = t->round_trip(b, len, g_out, CAP, g_why, sizeof g_why);
            ck_assert_msg(n > 0 && memcmp(g_out, b, (size_t)n) == 0, "%s pos %d: %s",
                          t->name, pos, g_why);
          }
          memcpy(b + pos, g_msg + pos, 4);
        }
      }
      fence_free(&f);
    }
  }
}
END_TEST

/* The counts the issue found crashing, each named in its reason. */
START_TEST(hostile_counts_named)
{
  struct {
    const char *type;
    int variant, offset;
    uint32_t value;
    const char *why;
  } cases[] = {
      {"exec_task", 0, 113, 0x7fffffffu, "exec_task_t.num_objects 2147483647, expected 0..32"},
      {"exec_task", 0, 113, 0x20000001u, "exec_task_t.num_objects 536870913, expected 0..32"},
      {"exec_task", 0, 113, 0xffffffffu, "exec_task_t.num_objects -1, expected 0..32"},
      {"exec_task", 0, 113, 33u, "exec_task_t.num_objects 33, expected 0..32"},
      {"exec_task", 0, 117, 257u, "exec_task_t.num_psps 257, expected 0..256"},
      {"exec_task", 1, 117, 0x20000001u,
       "exec_task_t.objects[0].num_primitives 536870913, expected 0..8"},
      {"exec_status", 0, 134, 0x20000001u,
       "exec_status_t.num_objects 536870913, expected 0..32"},
      {"arm_state", 0, 24, 17u, "arm_state_t.num_joints 17, expected 0..16"},
      {"action_status", 0, 34, 0u,
       "action_status_t.detail length 0, expected 1..4096 (its NUL included)"},
      {"action_status", 0, 34, 4097u,
       "action_status_t.detail length 4097, expected 1..4096 (its NUL included)"},
  };
  for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
    const sample_type_t *t = sample_type(cases[i].type);
    int len = sample_encode(t, cases[i].variant, 7, g_msg, CAP);
    put32(g_msg + cases[i].offset, cases[i].value);
    ck_assert_int_eq(refused(t, g_msg, len), FIRAS_ERR_SIZE);
    ck_assert_str_eq(g_why, cases[i].why);
  }
}
END_TEST

START_TEST(bad_strings_and_fingerprints)
{
  const sample_type_t *t = sample_type("action_status");
  int len = sample_encode(t, 0, 7, g_msg, CAP); /* detail "" at byte 34 */
  put32(g_msg + 34, (uint32_t)len);           /* past the end */
  ck_assert_int_eq(refused(t, g_msg, len), FIRAS_ERR_SIZE);
  ck_assert_ptr_nonnull(strstr(g_why, "action_status_t.detail: "));
  ck_assert_ptr_nonnull(strstr(g_why, "(truncated)"));
  put32(g_msg + 34, 1u);
  g_msg[38] = 'x'; /* its NUL replaced */
  ck_assert_int_eq(refused(t, g_msg, len), FIRAS_ERR_SIZE);
  ck_assert_str_eq(g_why, "action_status_t.detail does not end with its NUL");
  g_msg[38] = 0;
  ck_assert_int_eq(t->guard(g_msg, len, NULL, 0), FIRAS_OK);
  /* an EXEC_STATUS is not an EXEC_TASK */
  len = sample_encode(sample_type("exec_status"), 0, 7, g_msg, CAP);
  ck_assert_int_eq(refused(sample_type("exec_task"), g_msg, len), FIRAS_ERR_INVALID_ARG);
  ck_assert_ptr_nonnull(strstr(g_why, "(not a exec_task_t)"));
  ck_assert_int_eq(firas_exec_task_guard(NULL, 10, NULL, 0), FIRAS_ERR_INVALID_ARG);
  ck_assert_int_eq(firas_exec_task_guard(g_msg, -1, NULL, 0), FIRAS_ERR_INVALID_ARG);
  ck_assert_int_eq(firas_exec_task_decode_guarded(g_msg, len, NULL, NULL, 0),
                   FIRAS_ERR_INVALID_ARG);
}
END_TEST

/* Each file of tests/data/fuzz/crashes, TYPE-what.bin, is refused by
 * TYPE's guard (each crashed or leaked lcm-gen's decoder unguarded); the
 * scenario loader's regression files (scenario-what.json) are fuzz.scenario's. */
START_TEST(regression_files_refused)
{
  DIR *d = opendir(FIRAS_FUZZ_CRASHES);
  ck_assert_ptr_nonnull(d);
  int files = 0;
  struct dirent *e;
  while ((e = readdir(d)) != NULL) {
    size_t n = strlen(e->d_name);
    if (e->d_name[0] == '.' || n < 4 || strcmp(e->d_name + n - 4, ".bin") != 0)
      continue;
    char type[64], path[1024];
    snprintf(type, sizeof type, "%.*s", (int)strcspn(e->d_name, "-"), e->d_name);
    const sample_type_t *t = sample_type(type);
    ck_assert_msg(t != NULL, "%s: no type %s", e->d_name, type);
    snprintf(path, sizeof path, "%s/%s", FIRAS_FUZZ_CRASHES, e->d_name);
    FILE *fp = fopen(path, "rb");
    ck_assert_ptr_nonnull(fp);
    int len = (int)fread(g_msg, 1, CAP, fp);
    fclose(fp);
    fence_t f = fence_make((size_t)len + 1);
    refused(t, fenced(&f, g_msg, len), len);
    fence_free(&f);
    files++;
  }
  closedir(d);
  ck_assert_int_ge(files, 10);
}
END_TEST

const firas_tcase_t firas_tcases[] = {
    {"guard", "decoders", 60, NULL, NULL,
     {FIRAS_TEST(valid_messages_pass_and_decode_equal), FIRAS_TEST(every_truncation_refused),
      FIRAS_TEST(hostile_counts_anywhere), FIRAS_TEST(hostile_counts_named),
      FIRAS_TEST(bad_strings_and_fingerprints), FIRAS_TEST(regression_files_refused)}},
    {NULL}};
