/* A process on the skeleton's real-time flags, for realtime.sh: applies
 * firas_proc_realtime, prints what it got on stdout, then writes LINES
 * numbered lines to stderr while counting every allocation of the process
 * (libc's own included: malloc is interposed here), printed last. */
#include <sched.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "firas/proc.h"

extern void *__libc_malloc(size_t n);
extern void *__libc_calloc(size_t n, size_t size);
extern void *__libc_realloc(void *p, size_t n);
static volatile int g_counting;
static volatile long g_allocs;
void *malloc(size_t n)
{
  g_allocs += g_counting;
  return __libc_malloc(n);
}
void *calloc(size_t n, size_t size)
{
  g_allocs += g_counting;
  return __libc_calloc(n, size);
}
void *realloc(void *p, size_t n)
{
  g_allocs += g_counting;
  return __libc_realloc(p, n);
}

/* 1 if /proc/self/status shows locked memory (VmLck > 0). */
static int memory_locked(void)
{
  FILE *f = fopen("/proc/self/status", "r");
  char line[256];
  long kb = 0;
  while (f && fgets(line, sizeof line, f))
    if (sscanf(line, "VmLck: %ld", &kb) == 1)
      break;
  if (f)
    fclose(f);
  return kb > 0;
}

int main(int argc, char **argv)
{
  long lines = 1000;
  const firas_flag_t flags[] = {
      {.name = "lines", .kind = FIRAS_FLAG_INT, .out = &lines, .min = 0,
       .max = 100000, .expected = "a count"},
      {0}};
  const firas_proc_spec_t spec = {.program = "realtime-prog",
                                  .usage = "usage: realtime-prog [flags]\n",
                                  .common = FIRAS_PROC_REALTIME,
                                  .flags = flags};
  firas_proc_t p;
  firas_status_t st = firas_proc_parse(&spec, argc, argv, &p);
  if (st != FIRAS_OK || p.exit_now)
    return firas_proc_exit_code(st);
  st = firas_proc_realtime(&p);
  struct sched_param sp;
  sched_getparam(0, &sp);
  cpu_set_t set;
  sched_getaffinity(0, sizeof set, &set);
  printf("status %s policy %s priority %d cpus %d cpu0 %d locked %d\n",
         st == FIRAS_OK ? "ok" : "refused",
         sched_getscheduler(0) == SCHED_FIFO ? "fifo" : "other",
         sp.sched_priority, CPU_COUNT(&set), CPU_ISSET(0, &set),
         memory_locked());
  g_counting = 1;
  free(strdup("probe")); /* libc's own malloc: must count 1 */
  long probe = g_allocs;
  g_allocs = 0;
  for (long i = 0; i < lines; i++)
    fprintf(stderr, "line %ld of %ld: %g\n", i, lines, (double)i * 0.5);
  g_counting = 0;
  if (probe != 1)
    printf("allocation counter broken: the probe counted %ld\n", probe);
  else
    printf("allocations %ld\n", g_allocs);
  return 0;
}
