/**
 * @file bus.h
 * @brief Channel names and message checks shared by every process.
 */
#ifndef FIRAS_BUS_H
#define FIRAS_BUS_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#define FIRAS_CH_ARM_STATE   "ARM_STATE"
#define FIRAS_CH_ARM_COMMAND "ARM_COMMAND"
#define FIRAS_CH_EXEC_TASK   "EXEC_TASK"
#define FIRAS_CH_EXEC_STATUS "EXEC_STATUS"
#define FIRAS_CH_SCENARIO    "SCENARIO"

/** Longest channel name (prefix included) the processes accept. */
#define FIRAS_CHANNEL_MAX 128

/**
 * Writes prefix + base into out. Returns 0, or -1 if it does not fit in
 * out_len bytes (out is then an empty string).
 */
int firas_channel_name(char *out, size_t out_len, const char *prefix,
                       const char *base);

/** 1 if all n values are finite (n == 0 gives 1), else 0. */
int firas_all_finite(const double *v, int n);

/**
 * Decodes n LCM doubles at buf + pos (len bytes in all) into out, without
 * allocating. Use it instead of lcm_coretypes.h's __double_decode_array,
 * which writes doubles through an int64_t pointer: under strict aliasing
 * the compiler may then check stale values. Returns the bytes read, or -1
 * if the buffer is too short or n is out of [0, FIRAS_DECODE_MAX].
 */
#define FIRAS_DECODE_MAX 64
int firas_decode_doubles(const void *buf, int pos, int len, double *out, int n);

/** Monotonic wall clock, ns. */
int64_t firas_wall_ns(void);

#ifdef __cplusplus
}
#endif
#endif
