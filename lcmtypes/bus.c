#include "firas/bus.h"

#include <lcm/lcm_coretypes.h>
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <time.h>

int firas_channel_name(char *out, size_t out_len, const char *prefix,
                       const char *base)
{
  if (!out || out_len == 0)
    return -1;
  int n = snprintf(out, out_len, "%s%s", prefix ? prefix : "", base);
  if (n < 0 || (size_t)n >= out_len) {
    out[0] = '\0';
    return -1;
  }
  return 0;
}

int firas_all_finite(const double *v, int n)
{
  for (int i = 0; i < n; i++)
    if (!isfinite(v[i]))
      return 0;
  return 1;
}

int64_t firas_wall_ns(void)
{
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (int64_t)ts.tv_sec * 1000000000LL + ts.tv_nsec;
}

int firas_decode_doubles(const void *buf, int pos, int len, double *out, int n)
{
  if (n < 0 || n > FIRAS_DECODE_MAX)
    return -1;
  int64_t raw[FIRAS_DECODE_MAX];
  int r = __int64_t_decode_array(buf, pos, len - pos, raw, n);
  if (r < 0)
    return -1;
  memcpy(out, raw, sizeof(double) * (size_t)n);
  return r;
}
