/*
 * Private to the message codecs of lcmtypes/ (task.c, action.c): the one
 * way they write a reason and judge a value.
 */
#ifndef FIRAS_LCMTYPES_CODEC_REASON_H
#define FIRAS_LCMTYPES_CODEC_REASON_H

#include <math.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>

#include "firas/status.h"

/* The reason (if wanted: why non-NULL, len > 0); returns st. */
static inline firas_status_t reason(firas_status_t st, char *why, size_t len,
                                    const char *fmt, ...)
    __attribute__((format(printf, 4, 5)));
static inline firas_status_t reason(firas_status_t st, char *why, size_t len,
                                    const char *fmt, ...)
{
  if (!why || len == 0)
    return st;
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(why, len, fmt, ap);
  va_end(ap);
  return st;
}

/* INVALID_ARG, or NONFINITE when the value is not finite. */
static inline firas_status_t code_of(double v)
{
  return isfinite(v) ? FIRAS_ERR_INVALID_ARG : FIRAS_ERR_NONFINITE;
}

static inline int pos_finite(double v) { return isfinite(v) && v > 0; }
static inline int nonneg_finite(double v) { return isfinite(v) && v >= 0; }
static inline int in_range(long v, long lo, long hi) { return v >= lo && v <= hi; }

#endif
