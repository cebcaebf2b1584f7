/* libFuzzer harness of the guarded decoders (lcmtypes/include/firas/
 * guard.h), built with clang -fsanitize=fuzzer,address,undefined. The
 * type is FIRAS_FUZZ_TYPE (exec_task, exec_status, action, action_status,
 * scenario_msg, arm_state, arm_command, objects, world, mission_status,
 * scenario_request). Each input is one message: the
 * guarded decoder must refuse it or decode it so that lcm-gen re-encodes
 * exactly the bytes it took; a crash, an overrun, undefined behaviour, a
 * leak or a mismatch is a finding.
 * FIRAS_FUZZ_UNGUARDED=1 fuzzes lcm-gen's own decoder instead (with
 * decode_cleanup on success only, as the levels did): what the guard is
 * for — it finds crashes within seconds. */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "firas/guard.h"

static int g_type = -1, g_unguarded;
static unsigned char g_out[1 << 21];

#define TYPES(X) X(exec_task) X(exec_status) X(action) X(action_status) \
  X(scenario_msg) X(arm_state) X(arm_command) X(objects) X(world) X(mission_status) \
  X(scenario_request)

#define NAME(T) #T,
static const char *const names[] = {TYPES(NAME)};

#define CASE(T)                                                                     \
  static void fuzz_##T(const void *b, int len)                                       \
  {                                                                                  \
    firas_##T##_t m;                                                                 \
    if (g_unguarded) {                                                               \
      memset(&m, 0, sizeof m);                                                       \
      if (firas_##T##_t_decode(b, 0, len, &m) >= 0)                                  \
        firas_##T##_t_decode_cleanup(&m);                                            \
      return;                                                                        \
    }                                                                                \
    char why[256];                                                                   \
    if (firas_##T##_decode_guarded(b, len, &m, why, sizeof why) != FIRAS_OK)         \
      return;                                                                        \
    int n = firas_##T##_t_encoded_size(&m);                                          \
    if (n > len || firas_##T##_t_encode(g_out, 0, (int)sizeof g_out, &m) != n ||     \
        memcmp(g_out, b, (size_t)n) != 0) {                                          \
      fprintf(stderr, "fuzz_decode: " #T ": decoded, but re-encodes otherwise\n");  \
      abort();                                                                       \
    }                                                                                \
    firas_##T##_t_decode_cleanup(&m);                                                \
  }
TYPES(CASE)

#define FN(T) fuzz_##T,
static void (*const fns[])(const void *, int) = {TYPES(FN)};

int LLVMFuzzerInitialize(int *argc, char ***argv);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerInitialize(int *argc, char ***argv)
{
  (void)argc;
  (void)argv;
  const char *t = getenv("FIRAS_FUZZ_TYPE"), *u = getenv("FIRAS_FUZZ_UNGUARDED");
  for (int i = 0; t && i < (int)(sizeof names / sizeof names[0]); i++)
    if (!strcmp(t, names[i]))
      g_type = i;
  if (g_type < 0) {
    fprintf(stderr, "fuzz_decode: FIRAS_FUZZ_TYPE=%s: expected exec_task, exec_status, "
                    "action, action_status, scenario_msg, arm_state, arm_command, objects, world, mission_status or scenario_request\n",
            t ? t : "(unset)");
    exit(2);
  }
  g_unguarded = u && !strcmp(u, "1");
  return 0;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
  if (size <= (size_t)1 << 20)
    fns[g_type](data, (int)size);
  return 0;
}
