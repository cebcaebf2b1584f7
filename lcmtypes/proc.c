/* The process skeleton (firas/proc.h). */
#include "firas/proc.h"

#include <errno.h>
#include <getopt.h>
#include <limits.h>
#include <malloc.h>
#include <math.h>
#include <pthread.h>
#include <sched.h>
#include <signal.h>
#include <stdarg.h>
#include <stdatomic.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>
#include <sys/prctl.h>
#include <time.h>
#include <unistd.h>

#ifndef FIRAS_VERSION
#define FIRAS_VERSION "?"
#endif

#define MAX_FLAGS 30
/* getopt_long values of the common flags; own flags are OWN + index. */
enum {
  C_SCENARIO = 1, C_PREFIX, C_LCM_URL, C_HELP, C_VERSION, C_RT_PRIORITY,
  C_CPU, C_PACKAGE_PATH, C_KEY, OWN = 256
};

/* The common flags with a value to check, parsed like own flags. */
static long g_parsed_priority, g_parsed_cpu;
static const firas_flag_t rt_priority_flag = {
    .name = "rt-priority", .kind = FIRAS_FLAG_INT, .out = &g_parsed_priority,
    .min = 0, .max = 99, .expected = "an integer 0..99"};
static const firas_flag_t cpu_flag = {
    .name = "cpu", .kind = FIRAS_FLAG_INT, .out = &g_parsed_cpu, .min = 0,
    .max = CPU_SETSIZE - 1, .expected = "a CPU number >= 0"};

static volatile sig_atomic_t g_stop;

static void on_signal(int sig)
{
  (void)sig;
  g_stop = 1;
}

/* $FIRAS_LAUNCHER_PID (tools/run_processes.sh sets it to the shell that
 * starts the process): the launcher's death sends SIGTERM, which stops the
 * process like a Ctrl-C. Set after the handler; then the parent is checked,
 * since a launcher that died before prctl() sends nothing: a parent other
 * than the launcher means it is gone already, and the process stops. */
static void follow_launcher(void)
{
  const char *v = getenv("FIRAS_LAUNCHER_PID");
  char *end = NULL;
  long pid = v ? strtol(v, &end, 10) : 0;
  if (!v || end == v || *end != '\0' || pid <= 1)
    return;
  if (prctl(PR_SET_PDEATHSIG, SIGTERM) != 0 || getppid() != (pid_t)pid)
    g_stop = 1;
}

void firas_proc_signals(unsigned flags)
{
  struct sigaction sa;
  memset(&sa, 0, sizeof sa);
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, NULL);
  sigaction(SIGTERM, &sa, NULL);
  if (flags & FIRAS_PROC_IGNORE_SIGPIPE)
    signal(SIGPIPE, SIG_IGN);
  follow_launcher();
}

int firas_proc_stopping(void) { return g_stop != 0; }
void firas_proc_stop(void) { g_stop = 1; }

static int bad_value(const firas_proc_spec_t *s, const firas_flag_t *f,
                     const char *v)
{
  fprintf(stderr, "%s: --%s: expected %s, got '%s'\n", s->program, f->name,
          f->expected ? f->expected : "a valid value", v);
  return -1;
}

/* Stores v into f's out. 0, or -1 after an error line. */
static int set_own(const firas_proc_spec_t *s, const firas_flag_t *f,
                   const char *v)
{
  char *end = NULL;
  errno = 0;
  switch (f->kind) {
  case FIRAS_FLAG_STRING: *(const char **)f->out = v; return 0;
  case FIRAS_FLAG_SWITCH: *(int *)f->out = f->value; return 0;
  case FIRAS_FLAG_INT: {
    long x = strtol(v, &end, 10);
    if (errno || end == v || *end != '\0' || x < f->min || x > f->max)
      return bad_value(s, f, v);
    *(long *)f->out = x;
    return 0;
  }
  case FIRAS_FLAG_DOUBLE: {
    double x = strtod(v, &end);
    if (errno || end == v || *end != '\0' || !isfinite(x) || x < f->min ||
        (f->min_exclusive && x <= f->min) || x > f->max)
      return bad_value(s, f, v);
    *(double *)f->out = x;
    return 0;
  }
  }
  return -1;
}

/* The getopt_long table of spec: the common flags it takes, then its own. */
static int build_options(const firas_proc_spec_t *s, struct option *o)
{
  int k = 0;
  if (s->common & FIRAS_PROC_SCENARIO)
    o[k++] = (struct option){"scenario", required_argument, NULL, C_SCENARIO};
  if (s->common & (FIRAS_PROC_SCENARIO | FIRAS_PROC_PACKAGE_PATH))
    o[k++] = (struct option){"package-path", required_argument, NULL,
                             C_PACKAGE_PATH};
  if (s->common & FIRAS_PROC_PREFIX)
    o[k++] = (struct option){"prefix", required_argument, NULL, C_PREFIX};
  if (s->common & FIRAS_PROC_LCM_URL)
    o[k++] = (struct option){"lcm-url", required_argument, NULL, C_LCM_URL};
  if (s->common & FIRAS_PROC_KEY)
    o[k++] = (struct option){"key", required_argument, NULL, C_KEY};
  if (s->common & FIRAS_PROC_REALTIME) {
    o[k++] = (struct option){"rt-priority", required_argument, NULL,
                             C_RT_PRIORITY};
    o[k++] = (struct option){"cpu", required_argument, NULL, C_CPU};
  }
  o[k++] = (struct option){"help", no_argument, NULL, C_HELP};
  o[k++] = (struct option){"version", no_argument, NULL, C_VERSION};
  for (int i = 0; s->flags && s->flags[i].name; i++) {
    if (i >= MAX_FLAGS)
      return -1;
    int arg = s->flags[i].kind == FIRAS_FLAG_SWITCH ? no_argument
                                                    : required_argument;
    o[k++] = (struct option){s->flags[i].name, arg, NULL, OWN + i};
  }
  o[k] = (struct option){NULL, 0, NULL, 0};
  return 0;
}

/* --package-path DIRS: prepended to FIRAS_PACKAGE_PATH, which the
 * scenario loader and the children of the process then read. */
static int prepend_package_path(const firas_proc_spec_t *s, const char *dirs)
{
  const char *old = getenv("FIRAS_PACKAGE_PATH");
  size_t n = strlen(dirs) + (old ? strlen(old) : 0) + 2;
  char *v = dirs[0] ? malloc(n) : NULL;
  if (v == NULL) {
    fprintf(stderr, "%s: --package-path: %s\n", s->program,
            dirs[0] ? "out of memory" : "expected directories DIR[:DIR...], "
            "got ''");
    return -1;
  }
  snprintf(v, n, "%s%s%s", dirs, old && old[0] ? ":" : "", old ? old : "");
  int bad = setenv("FIRAS_PACKAGE_PATH", v, 1);
  free(v);
  if (bad) fprintf(stderr, "%s: --package-path: %s\n", s->program, strerror(errno));
  return bad ? -1 : 0;
}

/* One getopt_long result. 0: go on; 1: --help/--version done; -1: error. */
static int take(const firas_proc_spec_t *s, int c, char **argv,
                firas_proc_t *p)
{
  switch (c) {
  case C_SCENARIO: p->scenario = optarg; return 0;
  case C_PREFIX: p->prefix = optarg; return 0;
  case C_LCM_URL: p->lcm_url = optarg; return 0;
  case C_KEY: p->key_path = optarg; return 0;
  case C_PACKAGE_PATH: return prepend_package_path(s, optarg);
  case C_RT_PRIORITY:
    if (set_own(s, &rt_priority_flag, optarg))
      return -1;
    p->rt_priority = g_parsed_priority;
    return 0;
  case C_CPU:
    if (set_own(s, &cpu_flag, optarg))
      return -1;
    p->cpu = g_parsed_cpu;
    return 0;
  case C_HELP: fputs(s->usage, stdout); return 1;
  case C_VERSION: printf("firas %s\n", FIRAS_VERSION); return 1;
  case ':':
    fprintf(stderr, "%s: option '%s' needs a value (see --help)\n",
            s->program, argv[optind - 1]);
    return -1;
  case '?':
    fprintf(stderr, "%s: unknown option '%s' (see --help)\n", s->program,
            argv[optind - 1]);
    return -1;
  default: return set_own(s, &s->flags[c - OWN], optarg);
  }
}

/* --key FILE: loaded now, so that a bad file ends the process before it
 * touches the bus (one line naming the file, never its bytes). */
static firas_status_t load_key(const firas_proc_spec_t *s, firas_proc_t *p)
{
  char why[256];
  if (!p->key_path)
    return FIRAS_OK;
  if (firas_mac_key_load(p->key_path, &p->key, why, sizeof why) != FIRAS_OK) {
    fprintf(stderr, "%s: --key: %s\n", s->program, why);
    return FIRAS_ERR_INVALID_ARG;
  }
  return FIRAS_OK;
}

/* After the flags: arguments, --scenario, channel names, the key. */
static firas_status_t check_rest(const firas_proc_spec_t *s, int argc,
                                 char **argv, firas_proc_t *p)
{
  p->args = argv + optind;
  p->num_args = argc - optind;
  if (p->num_args > s->max_args) {
    fprintf(stderr, "%s: unexpected argument '%s' (see --help)\n", s->program,
            argv[optind + s->max_args]);
    return FIRAS_ERR_INVALID_ARG;
  }
  if (p->num_args < s->min_args) {
    fprintf(stderr, "%s: %s is required (see --help)\n", s->program,
            s->args_name ? s->args_name : "an argument");
    return FIRAS_ERR_INVALID_ARG;
  }
  if ((s->common & FIRAS_PROC_SCENARIO_REQUIRED) ==
          FIRAS_PROC_SCENARIO_REQUIRED && !p->scenario) {
    fprintf(stderr, "%s: --scenario FILE is required (see --help)\n",
            s->program);
    return FIRAS_ERR_INVALID_ARG;
  }
  if (firas_channels_make(&p->ch, p->prefix) != FIRAS_OK) {
    fprintf(stderr,
            "%s: --prefix: too long (channel names are at most %d "
            "characters)\n", s->program, FIRAS_CHANNEL_MAX - 1);
    return FIRAS_ERR_INVALID_ARG;
  }
  return load_key(s, p);
}

firas_status_t firas_proc_parse(const firas_proc_spec_t *spec, int argc,
                                char **argv, firas_proc_t *out)
{
  struct option opts[MAX_FLAGS + 10];
  if (!spec || !spec->program || !spec->usage || !argv || !out ||
      build_options(spec, opts))
    return FIRAS_ERR_INVALID_ARG;
  *out = (firas_proc_t){.program = spec->program, .prefix = "",
                        .rt_priority = FIRAS_PROC_RT_PRIORITY_DEFAULT,
                        .cpu = -1};
  opterr = 0;
  optind = 1;
  int c;
  while ((c = getopt_long(argc, argv, ":", opts, NULL)) != -1) {
    int r = take(spec, c, argv, out);
    if (r < 0)
      return FIRAS_ERR_INVALID_ARG;
    if (r > 0) {
      out->exit_now = 1;
      return FIRAS_OK;
    }
  }
  return check_rest(spec, argc, argv, out);
}

firas_status_t firas_proc_start(const firas_proc_spec_t *spec, int argc,
                                char **argv, firas_proc_t *out,
                                firas_scenario_t *sc)
{
  firas_status_t st = firas_proc_parse(spec, argc, argv, out);
  if (st != FIRAS_OK || out->exit_now || !sc || !out->scenario)
    return st;
  char err[FIRAS_ERR_LEN];
  err[0] = '\0';
  st = firas_scenario_load(out->scenario, sc, err, sizeof err);
  if (st != FIRAS_OK)
    fprintf(stderr, "%s: %s\n", out->program, err[0] ? err : firas_strerror(st));
  return st;
}

firas_status_t firas_proc_lcm(const firas_proc_t *p, lcm_t **out)
{
  *out = lcm_create(p->lcm_url);
  if (*out)
    return FIRAS_OK;
  fprintf(stderr, "%s: cannot open LCM (%s)\n", p->program,
          p->lcm_url ? p->lcm_url : "default URL");
  return FIRAS_ERR_LCM;
}

firas_status_t firas_proc_handle(const firas_proc_t *p, lcm_t *lcm,
                                 int timeout_ms, int *handled)
{
  int r = lcm_handle_timeout(lcm, timeout_ms);
  if (handled)
    *handled = r > 0;
  if (r < 0 && !g_stop) {
    fprintf(stderr, "%s: LCM failed\n", p->program);
    return FIRAS_ERR_LCM;
  }
  return FIRAS_OK;
}

firas_status_t firas_proc_spin(const firas_proc_t *p, lcm_t *lcm)
{
  while (!g_stop) {
    firas_status_t st = firas_proc_handle(p, lcm, 100, NULL);
    if (st != FIRAS_OK)
      return st;
  }
  return FIRAS_OK;
}

int firas_proc_exit_code(firas_status_t st)
{
  switch (st) {
  case FIRAS_OK: return 0;
  case FIRAS_ERR_INVALID_ARG:
  case FIRAS_ERR_SCENARIO:
  case FIRAS_ERR_IO: return 2;
  case FIRAS_ERR_UNSTABLE: return 3;
  default: return 1;
  }
}

/* ---- real time: the off-tick log ----------------------------------------
 * stderr becomes a line-buffered stream (fopencookie, buffer preallocated)
 * whose writes go into a ring; a thread of normal priority writes the ring
 * to fd 2. One producer at a time (the writes run under the stream's own
 * lock), one consumer: head and tail are atomics, nothing waits. */

#define LOG_RING_BYTES (64 * 1024)
#define LOG_DRAIN_NS 10000000L /* the writer's period, 10 ms */
#define LOG_THREAD_STACK (128 * 1024)

static struct {
  char ring[LOG_RING_BYTES];
  char line[1024]; /* the stream's buffer */
  atomic_size_t head, tail; /* bytes ever written into / out of the ring */
  atomic_llong lost;        /* bytes dropped: the ring was full */
  atomic_int stop;
  const char *program;
  FILE *stream;
  pthread_t thread;
} g_log;

static ssize_t ring_write(void *cookie, const char *buf, size_t n)
{
  (void)cookie;
  size_t head = atomic_load_explicit(&g_log.head, memory_order_relaxed);
  size_t tail = atomic_load_explicit(&g_log.tail, memory_order_acquire);
  if (n > LOG_RING_BYTES - (head - tail)) {
    atomic_fetch_add(&g_log.lost, (long long)n);
    return (ssize_t)n; /* dropped whole, not a stream error */
  }
  size_t at = head % LOG_RING_BYTES, first = LOG_RING_BYTES - at;
  if (first > n)
    first = n;
  memcpy(g_log.ring + at, buf, first);
  memcpy(g_log.ring, buf + first, n - first);
  atomic_store_explicit(&g_log.head, head + n, memory_order_release);
  return (ssize_t)n;
}

static void write_all(const char *b, size_t n)
{
  while (n > 0) {
    ssize_t w = write(STDERR_FILENO, b, n);
    if (w < 0 && errno == EINTR)
      continue;
    if (w <= 0)
      return; /* nowhere to write: the bytes are gone */
    b += w;
    n -= (size_t)w;
  }
}

/* Writes out what the ring holds, then the count of lost bytes. */
static void ring_drain(void)
{
  size_t head = atomic_load_explicit(&g_log.head, memory_order_acquire);
  size_t tail = atomic_load_explicit(&g_log.tail, memory_order_relaxed);
  while (tail != head) {
    size_t at = tail % LOG_RING_BYTES, n = head - tail;
    if (n > LOG_RING_BYTES - at)
      n = LOG_RING_BYTES - at;
    write_all(g_log.ring + at, n);
    tail += n;
    atomic_store_explicit(&g_log.tail, tail, memory_order_release);
  }
  long long lost = atomic_exchange(&g_log.lost, 0);
  if (lost > 0) {
    char msg[128];
    int len = snprintf(msg, sizeof msg,
                       "%s: log: %lld bytes lost (the ring was full)\n",
                       g_log.program, lost);
    write_all(msg, (size_t)len);
  }
}

static void *log_thread(void *arg)
{
  (void)arg;
  const struct timespec period = {0, LOG_DRAIN_NS};
  while (!atomic_load(&g_log.stop)) {
    ring_drain();
    nanosleep(&period, NULL);
  }
  return NULL;
}

/* At exit: what the stream buffers, then the ring, written out. */
static void log_close(void)
{
  fflush(g_log.stream);
  atomic_store(&g_log.stop, 1);
  pthread_join(g_log.thread, NULL);
  ring_drain();
}

/* Starts the ring stream and its writer; stderr is then the stream. 0, or
 * -1 (errno set; stderr unchanged). */
static int log_start(const char *program)
{
  cookie_io_functions_t io = {.write = ring_write};
  FILE *f = fopencookie(NULL, "w", io);
  if (!f || setvbuf(f, g_log.line, _IOLBF, sizeof g_log.line)) {
    if (f)
      fclose(f);
    return -1;
  }
  g_log.program = program;
  g_log.stream = f;
  pthread_attr_t a;
  pthread_attr_init(&a);
  pthread_attr_setstacksize(&a, LOG_THREAD_STACK);
  pthread_attr_setinheritsched(&a, PTHREAD_EXPLICIT_SCHED);
  pthread_attr_setschedpolicy(&a, SCHED_OTHER);
  int rc = pthread_create(&g_log.thread, &a, log_thread, NULL);
  pthread_attr_destroy(&a);
  if (rc) {
    fclose(f);
    errno = rc;
    return -1;
  }
  fflush(stderr);
  stderr = f; /* glibc: stderr is a variable a program may set */
  atexit(log_close);
  return 0;
}

/* ---- real time: memory, affinity, policy ------------------------------- */

/* What firas_proc_realtime could not apply: "WHAT: strerror; ...". */
typedef struct {
  char why[512];
  int perm; /* one of them was a refusal (EPERM, or mlockall's ENOMEM) */
} refusals_t;

static void note(refusals_t *r, int err, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));
static void note(refusals_t *r, int err, const char *fmt, ...)
{
  size_t len = sizeof r->why, k = strlen(r->why);
  if (k + 4 >= len)
    return;
  if (k > 0) {
    strcpy(r->why + k, "; ");
    k += 2;
  }
  va_list ap;
  va_start(ap, fmt);
  int n = vsnprintf(r->why + k, len - k, fmt, ap);
  va_end(ap);
  if (n > 0 && k + (size_t)n < len)
    snprintf(r->why + k + n, len - k - (size_t)n, ": %s", strerror(err));
  r->perm |= err == EPERM || err == ENOMEM;
}

static void touch_stack(void)
{
  volatile char stack[256 * 1024];
  for (size_t i = 0; i < sizeof stack; i += 4096)
    stack[i] = 0;
}

/* The memory half: malloc keeps its memory, mlockall, the stack touched. */
static void lock_memory(refusals_t *r)
{
  mallopt(M_TRIM_THRESHOLD, -1);
  mallopt(M_MMAP_MAX, 0);
  if (mlockall(MCL_CURRENT | MCL_FUTURE))
    note(r, errno, "mlockall");
  else
    touch_stack();
  prctl(PR_SET_TIMERSLACK, 1UL, 0UL, 0UL, 0UL);
}

firas_status_t firas_proc_realtime(const firas_proc_t *p)
{
  if (!p)
    return FIRAS_ERR_INVALID_ARG;
  refusals_t r = {.perm = 0};
  if (p->rt_priority > 0) {
    lock_memory(&r);
    if (!g_log.stream && log_start(p->program))
      note(&r, errno, "stderr off the tick");
  }
  if (p->cpu >= 0) {
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET((int)p->cpu, &set);
    if (sched_setaffinity(0, sizeof set, &set))
      note(&r, errno, "--cpu %ld", p->cpu);
  }
  if (p->rt_priority > 0) {
    struct sched_param sp = {.sched_priority = (int)p->rt_priority};
    if (sched_setscheduler(0, SCHED_FIFO, &sp))
      note(&r, errno, "SCHED_FIFO priority %ld", p->rt_priority);
  }
  if (!r.why[0])
    return FIRAS_OK;
  fprintf(stderr, "%s: warning: real time: %s%s; going on without it\n",
          p->program, r.why,
          r.perm ? " (needs root, or CAP_SYS_NICE and CAP_IPC_LOCK)" : "");
  return FIRAS_ERR_IO;
}

firas_status_t firas_proc_thread_normal(void)
{
  struct sched_param sp = {.sched_priority = 0};
  return pthread_setschedparam(pthread_self(), SCHED_OTHER, &sp)
             ? FIRAS_ERR_INVALID_ARG
             : FIRAS_OK;
}
