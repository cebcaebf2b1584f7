/* The process skeleton (firas/proc.h). */
#include "firas/proc.h"

#include <errno.h>
#include <getopt.h>
#include <math.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>

#ifndef FIRAS_VERSION
#define FIRAS_VERSION "?"
#endif

#define MAX_FLAGS 30
/* getopt_long values of the common flags; own flags are OWN + index. */
enum { C_SCENARIO = 1, C_PREFIX, C_LCM_URL, C_HELP, C_VERSION, OWN = 256 };

static volatile sig_atomic_t g_stop;

static void on_signal(int sig)
{
  (void)sig;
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
  if (s->common & FIRAS_PROC_PREFIX)
    o[k++] = (struct option){"prefix", required_argument, NULL, C_PREFIX};
  if (s->common & FIRAS_PROC_LCM_URL)
    o[k++] = (struct option){"lcm-url", required_argument, NULL, C_LCM_URL};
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

/* One getopt_long result. 0: go on; 1: --help/--version done; -1: error. */
static int take(const firas_proc_spec_t *s, int c, char **argv,
                firas_proc_t *p)
{
  switch (c) {
  case C_SCENARIO: p->scenario = optarg; return 0;
  case C_PREFIX: p->prefix = optarg; return 0;
  case C_LCM_URL: p->lcm_url = optarg; return 0;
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

/* After the flags: arguments, --scenario, channel names. */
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
  return FIRAS_OK;
}

firas_status_t firas_proc_parse(const firas_proc_spec_t *spec, int argc,
                                char **argv, firas_proc_t *out)
{
  struct option opts[MAX_FLAGS + 6];
  if (!spec || !spec->program || !spec->usage || !argv || !out ||
      build_options(spec, opts))
    return FIRAS_ERR_INVALID_ARG;
  *out = (firas_proc_t){.program = spec->program, .prefix = ""};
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
