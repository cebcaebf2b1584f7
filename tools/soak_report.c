/*
 * firas-soak-report: the figures of a soak (./firas soak, tools/soak.sh)
 * from its log and from the memory samples taken of its processes'
 * /proc/PID/status while it ran -- never from what a process says of
 * itself: ARM_STATE ticks without gaps, every MISSION_STATUS sequence
 * received, the plant's deadline misses, watchdog ticks and dropped
 * commands as its states carry them, and each process's RSS over time
 * with its growth after the warm-up.
 * Exit: 0 a complete log and flat memory; 1 not; 2 bad input.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "firas/log.h"
#include "firas/proc.h"

static const char usage[] =
    "usage: firas-soak-report --rss SAMPLES [--prefix P] [--warmup S]\n"
    "                         [--tolerance-kb KB] RUN.lcmlog\n"
    "A soak's figures from its log and its memory samples (./firas soak):\n"
    "the log's completeness (ARM_STATE ticks, MISSION_STATUS sequences),\n"
    "deadline misses, watchdog ticks, dropped commands, and each process's\n"
    "RSS over time with its growth after the warm-up.\n"
    "  --rss SAMPLES      lines 'SECONDS NAME PID RSS_KB' (tools/soak.sh)\n"
    "  --warmup S         seconds not judged at the start (default 60)\n"
    "  --tolerance-kb KB  growth still called flat (default 256)\n"
    "Exit: 0 complete log and flat memory, 1 not, 2 bad input.\n";

#define MAX_PROCS 8
#define COLUMNS 11

typedef struct {
  char name[32];
  long pid, restarts;
  int n, cap;
  double *t;
  long *kb;
} series_t;

typedef struct {
  series_t p[MAX_PROCS];
  int num;
  double end_s;
} rss_t;

typedef struct {
  int states, missing, backwards, watchdog, waiting, contact;
  int64_t first_tick, last_tick, misses, dropped, applied;
  int statuses, seq_missing;
  int64_t seq_first, seq_last;
  int ops, done, failed, outcome;
  double wall_s;
} figs_t;

static series_t *series_of(rss_t *r, const char *name, long pid)
{
  for (int k = 0; k < r->num; k++)
    if (strcmp(r->p[k].name, name) == 0) {
      if (r->p[k].pid != pid)
        r->p[k].restarts++, r->p[k].pid = pid;
      return &r->p[k];
    }
  if (r->num == MAX_PROCS)
    return NULL;
  series_t *s = &r->p[r->num++];
  snprintf(s->name, sizeof s->name, "%s", name);
  s->pid = pid;
  return s;
}

static int push(series_t *s, double t, long kb)
{
  if (s->n == s->cap) {
    int cap = s->cap ? 2 * s->cap : 256;
    double *nt = realloc(s->t, (size_t)cap * sizeof *nt);
    if (nt) s->t = nt;
    long *nk = realloc(s->kb, (size_t)cap * sizeof *nk);
    if (nk) s->kb = nk;
    if (!nt || !nk)
      return -1;
    s->cap = cap;
  }
  s->t[s->n] = t, s->kb[s->n++] = kb;
  return 0;
}

/* Reads the samples; 0, or -1 with one line on stderr. */
static int read_rss(const char *path, rss_t *r)
{
  FILE *f = fopen(path, "r");
  if (!f) {
    fprintf(stderr, "firas-soak-report: %s: cannot open\n", path);
    return -1;
  }
  char line[256], name[32];
  double t;
  long pid, kb;
  int n = 0, bad = 0;
  while (!bad && fgets(line, sizeof line, f)) {
    n++;
    series_t *s = NULL;
    bad = sscanf(line, "%lf %31s %ld %ld", &t, name, &pid, &kb) != 4 || !isfinite(t) ||
          kb < 0 || !(s = series_of(r, name, pid)) || push(s, t, kb) != 0;
    if (!bad && t > r->end_s)
      r->end_s = t;
  }
  fclose(f);
  if (bad)
    fprintf(stderr, "firas-soak-report: %s:%d: expected 'SECONDS NAME PID RSS_KB' "
            "(at most %d processes)\n", path, n, MAX_PROCS);
  else if (r->num == 0)
    fprintf(stderr, "firas-soak-report: %s: no sample\n", path);
  return bad || r->num == 0 ? -1 : 0;
}

static void state_figures(const firas_log_t *log, figs_t *f)
{
  f->states = log->num_states;
  if (f->states == 0)
    return;
  const firas_arm_state_t *s = log->states, *last = &s[f->states - 1];
  f->first_tick = s[0].tick, f->last_tick = last->tick;
  f->misses = last->deadline_misses, f->dropped = last->commands_dropped;
  f->applied = last->commands_applied;
  f->wall_s = (log->state_wall_us[f->states - 1] - log->state_wall_us[0]) * 1e-6;
  for (int k = 0; k < f->states; k++) {
    if (s[k].faults & FIRAS_ARM_STATE_T_FAULT_WAITING)
      f->waiting++;
    else if (s[k].faults & FIRAS_ARM_STATE_T_FAULT_WATCHDOG)
      f->watchdog++;
    f->contact += s[k].num_contacts > 0;
    if (k == 0 || firas_log_state_repeats(log, k))
      continue;
    int64_t d = s[k].tick - s[k - 1].tick;
    if (d > 1)
      f->missing += (int)(d - 1);
    else if (d < 1)
      f->backwards++;
  }
}

static void mission_figures(const firas_log_t *log, figs_t *f)
{
  f->statuses = log->num_mission_statuses;
  const firas_mission_status_t *m = log->mission_statuses;
  for (int k = 0; k < f->statuses; k++) {
    if (k > 0 && m[k].sequence > m[k - 1].sequence + 1)
      f->seq_missing += (int)(m[k].sequence - m[k - 1].sequence - 1);
    if (k == 0 || m[k].sequence < f->seq_first)
      f->seq_first = m[k].sequence;
    if (k == 0 || m[k].sequence > f->seq_last)
      f->seq_last = m[k].sequence;
  }
  const firas_mission_status_t *last = firas_log_mission(log);
  if (!last)
    return;
  f->ops = last->num_ops, f->outcome = last->outcome;
  for (int k = 0; k < last->num_ops; k++) {
    f->done += last->op_state[k] == FIRAS_MISSION_STATUS_T_OP_DONE;
    f->failed += last->op_state[k] == FIRAS_MISSION_STATUS_T_OP_FAILED;
  }
}

/* Largest RSS among samples [k0, k1). */
static long max_of(const series_t *s, int k0, int k1)
{
  long m = -1;
  for (int k = k0; k < k1; k++)
    if (s->kb[k] > m)
      m = s->kb[k];
  return m;
}

/* The sample nearest t. */
static long at(const series_t *s, double t)
{
  int best = 0;
  for (int k = 1; k < s->n; k++)
    if (fabs(s->t[k] - t) < fabs(s->t[best] - t))
      best = k;
  return s->kb[best];
}

/* The RSS table and each process's growth; returns how many grew, or
 * had too few samples, or were restarted. */
static int print_rss(const rss_t *r, double warmup, double tol_kb)
{
  const double T = r->end_s;
  printf("rss KB at      ");
  for (int c = 0; c < COLUMNS; c++)
    printf(" %8.0fs", T * c / (COLUMNS - 1));
  printf("\n");
  int bad = 0;
  for (int k = 0; k < r->num; k++) {
    const series_t *s = &r->p[k];
    printf("%-15s", s->name);
    for (int c = 0; c < COLUMNS; c++)
      printf(" %9ld", at(s, T * c / (COLUMNS - 1)));
    printf("\n");
  }
  for (int k = 0; k < r->num; k++) {
    const series_t *s = &r->p[k];
    int k0 = 0;
    while (k0 < s->n && s->t[k0] < warmup)
      k0++;
    int m = (s->n - k0) / 10 > 1 ? (s->n - k0) / 10 : 1;
    long a = s->n - k0 >= 2 ? max_of(s, k0, k0 + m) : -1;
    long b = s->n - k0 >= 2 ? max_of(s, s->n - m, s->n) : -1;
    int flat = a >= 0 && b - a <= tol_kb && s->restarts == 0;
    bad += !flat;
    printf("rss growth %s: %+ld KB after %.0f s of warm-up (max of the first and of the "
           "last tenth of the %d samples after it: %ld, %ld KB; %ld restarts): %s\n",
           s->name, a >= 0 ? b - a : 0, warmup, s->n - k0, a, b, s->restarts,
           flat ? "flat" : a < 0 ? "TOO FEW SAMPLES" : s->restarts ? "RESTARTED" : "GREW");
  }
  return bad;
}

static void print_log(const figs_t *f)
{
  printf("log: %d ARM_STATE (ticks %lld..%lld over %.1f s of wall time), %d ticks missing, "
         "%d out of order; %d MISSION_STATUS (sequence %lld..%lld), %d sequences missing\n",
         f->states, (long long)f->first_tick, (long long)f->last_tick, f->wall_s, f->missing,
         f->backwards, f->statuses, (long long)f->seq_first, (long long)f->seq_last,
         f->seq_missing);
  printf("plant: %lld deadline misses (%.2f %% of ticks), %d watchdog ticks (and %d "
         "waiting for a first command), %lld commands dropped, %lld applied, %d ticks "
         "with contact\n", (long long)f->misses,
         f->states ? 100.0 * (double)f->misses / f->states : 0.0, f->watchdog, f->waiting,
         (long long)f->dropped, (long long)f->applied, f->contact);
  printf("mission: %d ops, %d done, %d failed (outcome %d)\n", f->ops, f->done, f->failed,
         f->outcome);
}

int main(int argc, char **argv)
{
  const char *rss_path = NULL;
  double warmup = 60, tol = 256;
  const firas_flag_t flags[] = {
      {.name = "rss", .kind = FIRAS_FLAG_STRING, .out = &rss_path},
      {.name = "warmup", .kind = FIRAS_FLAG_DOUBLE, .out = &warmup, .min = 0,
       .max = 1e6, .expected = "seconds in [0, 1e6]"},
      {.name = "tolerance-kb", .kind = FIRAS_FLAG_DOUBLE, .out = &tol, .min = 0,
       .max = 1e9, .expected = "KB in [0, 1e9]"},
      {0}};
  const firas_proc_spec_t spec = {.program = "firas-soak-report", .usage = usage,
                                  .common = FIRAS_PROC_PREFIX, .flags = flags,
                                  .min_args = 1, .max_args = 1, .args_name = "RUN.lcmlog"};
  firas_proc_t p;
  if (firas_proc_parse(&spec, argc, argv, &p) != FIRAS_OK)
    return 2;
  if (p.exit_now)
    return 0;
  if (!rss_path) {
    fprintf(stderr, "firas-soak-report: --rss SAMPLES is required (see --help)\n");
    return 2;
  }
  static rss_t r;
  char why[256] = "";
  firas_log_t *log = NULL;
  if (read_rss(rss_path, &r) != 0)
    return 2;
  if (firas_log_check(p.args[0], why, sizeof why) != FIRAS_OK ||
      firas_log_load(p.args[0], p.prefix, &log) != FIRAS_OK) {
    fprintf(stderr, "firas-soak-report: %s: cannot read the log%s%s\n", p.args[0],
            why[0] ? ": " : "", why);
    return 2;
  }
  figs_t f = {0};
  state_figures(log, &f);
  mission_figures(log, &f);
  firas_log_destroy(log);
  print_log(&f);
  int grew = print_rss(&r, fmin(warmup, r.end_s / 2), tol);
  int complete = f.states > 0 && f.missing == 0 && f.backwards == 0 && f.statuses > 0 &&
                 f.seq_missing == 0;
  printf("verdict: %s log, %s memory (%d processes; tolerance %.0f KB)\n",
         complete ? "complete" : "INCOMPLETE", grew ? "GROWING" : "flat", r.num, tol);
  for (int k = 0; k < r.num; k++)
    free(r.p[k].t), free(r.p[k].kb);
  return complete && !grew ? 0 : 1;
}
