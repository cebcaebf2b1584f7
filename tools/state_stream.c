/*
 * firas-state-stream: a run's ARM_STATE stream as the physics made it,
 * from its log, one line per tick (the first copy of each: a lockstep
 * plant's re-offers of a state are the same state), every field the plant's
 * physics sets bit for bit (%a): "tick T utime U q .. qd .. tau .. faults F
 * contacts C pen P dist D link L object O". Left out: what a run draws at
 * random or counts of the bus (run_id, holder_id, commands_applied,
 * commands_dropped, deadline_misses, foreign_commands). Two runs of a
 * scenario compare by their streams (tools/repeat_lockstep.sh).
 * Exit: 0, 2 bad input (not a log, no state).
 */
#include <stdio.h>

#include "firas/log.h"
#include "firas/proc.h"

static const char usage[] =
    "usage: firas-state-stream [--prefix P] RUN.lcmlog\n"
    "The run's ARM_STATEs, one line per tick, each physics field bit for bit\n"
    "(%a): tick, utime, q, qd, tau, faults, contacts, penetration, distance,\n"
    "closest link and object (not the run id, holder, or bus counters).\n"
    "Exit: 0, 2 bad input.\n";

static void doubles(const char *name, const double *v, int n)
{
  printf(" %s", name);
  for (int j = 0; j < n; j++)
    printf(" %a", v[j]);
}

int main(int argc, char **argv)
{
  const firas_flag_t flags[] = {{0}};
  const firas_proc_spec_t spec = {.program = "firas-state-stream", .usage = usage,
                                  .common = FIRAS_PROC_PREFIX, .flags = flags,
                                  .min_args = 1, .max_args = 1, .args_name = "RUN.lcmlog"};
  firas_proc_t p;
  if (firas_proc_parse(&spec, argc, argv, &p) != FIRAS_OK)
    return 2;
  if (p.exit_now)
    return 0;
  char why[256] = "";
  firas_log_t *log = NULL;
  if (firas_log_check(p.args[0], why, sizeof why) != FIRAS_OK ||
      firas_log_load(p.args[0], p.prefix, &log) != FIRAS_OK || log->num_states == 0) {
    fprintf(stderr, "firas-state-stream: %s: not a log with states%s%s\n", p.args[0],
            why[0] ? ": " : "", why);
    firas_log_destroy(log);
    return 2;
  }
  for (int k = 0; k < log->num_states; k++) {
    if (firas_log_state_repeats(log, k))
      continue;
    const firas_arm_state_t *s = &log->states[k];
    printf("tick %lld utime %lld", (long long)s->tick, (long long)s->utime);
    doubles("q", s->q, s->num_joints);
    doubles("qd", s->qd, s->num_joints);
    doubles("tau", s->tau, s->num_joints);
    printf(" faults %d contacts %d pen %a dist %a link %d object %d\n", s->faults,
           s->num_contacts, s->max_penetration, s->min_distance, s->closest_link,
           s->closest_object);
  }
  firas_log_destroy(log);
  return 0;
}
