/* Valid messages of every type the guard knows (lcmtypes/include/firas/
 * guard.h), encoded by lcm-gen: for the guard's tests, the fuzzers' seed
 * corpus and the regression files (tests/fuzz/make_inputs.c). */
#ifndef FIRAS_TESTS_GUARD_SAMPLES_H
#define FIRAS_TESTS_GUARD_SAMPLES_H

#include <stddef.h>

#include "firas/guard.h"

/* One guarded type: its name (as in the .lcm, without _t) and functions. */
typedef struct {
  const char *name;
  firas_status_t (*guard)(const void *buf, int len, char *why, size_t whylen);
  /* guarded decode, re-encode into out (cap bytes), cleanup: the length
   * re-encoded, or -1 when the guarded decoder refused (reason in why) */
  int (*round_trip)(const void *buf, int len, void *out, int cap, char *why, size_t whylen);
  /* lcm-gen's own decode of buf then its cleanup: its return value */
  int (*lcmgen_decode)(const void *buf, int len);
} sample_type_t;

#define SAMPLE_TYPES 11
extern const sample_type_t sample_types[SAMPLE_TYPES];

/* The type named name, or NULL. */
const sample_type_t *sample_type(const char *name);

/* Encodes a valid message of type t into buf (cap bytes): variant 0 every
 * count 0 (strings ""), 1 every count at its bound, else small counts
 * (0..3) drawn from seed. Returns its length (> 0), or -1 if cap is too small. */
int sample_encode(const sample_type_t *t, int variant, unsigned seed, void *buf, int cap);

#endif
