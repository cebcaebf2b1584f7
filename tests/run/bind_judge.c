/* Judges the binding tests (tests/run/bind.sh) from what crossed the bus,
 * the raw events of lcm-logger's file (no firas_log filtering). The live
 * run is the plant of the log's first ARM_STATE.
 *   bind_judge same REF LOG     LOG's live q at every tick is REF's, bit for
 *                               bit; an intruder's 40 N.m commands crossed
 *                               the bus and the plant counted them foreign
 *   bind_judge refused LOG      two controllers commanded the live run; one
 *                               held the arm all along; the other said
 *                               NOT_IN_CONTROL; the plant counted it foreign
 *   bind_judge keyed REF LOG    (--key runs) LOG's live q is REF's; forged
 *                               40 N.m commands (no MAC, a wrong key, the
 *                               holder's ids copied) and another keyed run's
 *                               states and commands crossed the bus; the
 *                               plant counted the forged ones dropped, the
 *                               replayed ones foreign; one holder all along
 *   bind_judge replay REF LOG   another run's states and commands crossed
 *                               the bus; the live controller never answered
 *                               them; the live q is REF's; counted foreign
 * Exit 0 if all holds, 1 (one line per failure) if not, 2 on bad usage. */
#include <lcm/eventlog.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "firas/bus.h"
#include "firas/guard.h"

#define MAX_TICKS 200000

typedef struct {
  int64_t run_id, holder, last_foreign, last_dropped;
  int holders_seen;         /* changes of a non-zero holder */
  int64_t last_tick;
  double (*q)[FIRAS_MAX_JOINTS];
  unsigned char *have;
  int nj;
  long other_states;        /* of another run id */
  long cmds_other_run, cmds_other_run_by_holder, cmds_40, cmds_not_holder;
  int64_t instances[2];
  long not_in_control;
} run_t;

static int failures;
#define CHECK(c, ...) \
  do { if (!(c)) { failures++; printf("bind_judge: " __VA_ARGS__); printf("\n"); } } while (0)

static void on_state(run_t *r, const firas_arm_state_fixed_t *s)
{
  if (r->run_id == 0)
    r->run_id = s->run_id;
  if (s->run_id != r->run_id) {
    r->other_states++;
    return;
  }
  if (s->holder_id != 0 && s->holder_id != r->holder) {
    r->holders_seen++;
    r->holder = s->holder_id;
  }
  r->last_foreign = s->foreign_commands;
  r->last_dropped = s->commands_dropped;
  r->last_tick = s->tick;
  r->nj = s->num_joints;
  if (s->tick >= 0 && s->tick < MAX_TICKS) {
    memcpy(r->q[s->tick], s->q, sizeof(double) * (size_t)s->num_joints);
    r->have[s->tick] = 1;
  }
}

static void on_command(run_t *r, const firas_arm_command_fixed_t *c)
{
  if (c->run_id != r->run_id) {
    r->cmds_other_run++;
    r->cmds_other_run_by_holder += c->instance_id == r->holder && r->holder != 0;
    return;
  }
  r->cmds_40 += c->num_joints > 0 && c->tau[0] == 40.0;
  r->cmds_not_holder += r->holder != 0 && c->instance_id != r->holder;
  for (int k = 0; k < 2; k++) {
    if (r->instances[k] == c->instance_id)
      break;
    if (r->instances[k] == 0) {
      r->instances[k] = c->instance_id;
      break;
    }
  }
}

static void load(const char *path, run_t *r)
{
  memset(r, 0, sizeof *r);
  r->q = calloc(MAX_TICKS, sizeof *r->q);
  r->have = calloc(MAX_TICKS, 1);
  lcm_eventlog_t *el = lcm_eventlog_create(path, "r");
  if (!r->q || !r->have || !el) {
    fprintf(stderr, "bind_judge: %s: cannot read\n", path);
    exit(2);
  }
  lcm_eventlog_event_t *ev;
  while ((ev = lcm_eventlog_read_next_event(el)) != NULL) {
    firas_arm_state_fixed_t s;
    firas_arm_command_fixed_t c;
    firas_exec_status_t st;
    if (!strcmp(ev->channel, FIRAS_CH_ARM_STATE) &&
        firas_arm_state_decode_fixed(ev->data, ev->datalen, &s) == FIRAS_OK)
      on_state(r, &s);
    else if (!strcmp(ev->channel, FIRAS_CH_ARM_COMMAND) &&
             firas_arm_command_decode_fixed(ev->data, ev->datalen, &c) == FIRAS_OK)
      on_command(r, &c);
    else if (!strcmp(ev->channel, FIRAS_CH_EXEC_STATUS) &&
             firas_exec_status_decode_guarded(ev->data, ev->datalen, &st, NULL, 0) == FIRAS_OK) {
      r->not_in_control += st.state == FIRAS_EXEC_STATUS_T_NOT_IN_CONTROL;
      firas_exec_status_t_decode_cleanup(&st);
    }
    lcm_eventlog_free_event(ev);
  }
  lcm_eventlog_destroy(el);
  printf("%s: run %llx to tick %lld, holder %llx (%d), %lld foreign, %lld dropped, "
         "%ld other-run states, "
         "%ld other-run commands, %ld 40 N.m commands, %ld NOT_IN_CONTROL\n", path,
         (unsigned long long)r->run_id, (long long)r->last_tick, (unsigned long long)r->holder,
         r->holders_seen, (long long)r->last_foreign, (long long)r->last_dropped,
         r->other_states, r->cmds_other_run,
         r->cmds_40, r->not_in_control);
}

/* The live q of b is a's, bit for bit, at every tick up to the end of the
 * shorter run (a run's last ticks follow when the mission's end was heard:
 * load, not control), and each has every one of those ticks. */
static void same_q(const run_t *a, const run_t *b)
{
  const int64_t end = a->last_tick < b->last_tick ? a->last_tick : b->last_tick;
  CHECK(end > 0, "no common tick");
  long compared = 0;
  for (int64_t t = 0; t <= end && t < MAX_TICKS; t++) {
    if (!a->have[t] || !b->have[t]) {
      CHECK(0, "tick %lld missing from %s", (long long)t, a->have[t] ? "the run" : "the reference");
      return;
    }
    compared++;
    if (memcmp(a->q[t], b->q[t], sizeof(double) * (size_t)a->nj)) {
      CHECK(0, "tick %lld: q differs from the reference's (q1 %.17g vs %.17g)", (long long)t,
            b->q[t][0], a->q[t][0]);
      return;
    }
  }
  printf("bind_judge: q identical at %ld ticks (to tick %lld)\n", compared, (long long)end);
}

int main(int argc, char **argv)
{
  static run_t ref, run;
  if (argc == 4 && !strcmp(argv[1], "same")) {
    load(argv[2], &ref);
    load(argv[3], &run);
    same_q(&ref, &run);
    CHECK(run.cmds_40 > 0, "no intruder's command crossed the bus");
    CHECK(run.last_foreign > 0, "the plant counted no foreign command");
    CHECK(run.holders_seen == 1, "the arm changed hands %d times", run.holders_seen);
  } else if (argc == 3 && !strcmp(argv[1], "refused")) {
    load(argv[2], &run);
    CHECK(run.instances[1] != 0, "only one controller commanded the run");
    CHECK(run.holders_seen == 1, "the arm changed hands %d times", run.holders_seen);
    CHECK(run.cmds_not_holder > 0, "no command of another controller than the holder");
    CHECK(run.not_in_control > 0, "no EXEC_STATUS said NOT_IN_CONTROL");
    CHECK(run.last_foreign > 0, "the plant counted no foreign command");
  } else if (argc == 4 && !strcmp(argv[1], "keyed")) {
    load(argv[2], &ref);
    load(argv[3], &run);
    same_q(&ref, &run);
    CHECK(run.cmds_40 > 0, "no forged command crossed the bus");
    CHECK(run.last_dropped >= run.cmds_40 / 2,
          "the plant counted %lld commands dropped of %ld forged", (long long)run.last_dropped,
          run.cmds_40);
    CHECK(run.other_states > 0, "no replayed state crossed the bus");
    CHECK(run.cmds_other_run > 0, "no replayed command crossed the bus");
    CHECK(run.last_foreign > 0, "the plant counted no replayed command foreign");
    CHECK(run.holders_seen == 1, "the arm changed hands %d times", run.holders_seen);
  } else if (argc == 4 && !strcmp(argv[1], "replay")) {
    load(argv[2], &ref);
    load(argv[3], &run);
    same_q(&ref, &run);
    CHECK(run.other_states > 0, "no replayed state crossed the bus");
    CHECK(run.cmds_other_run > 0, "no replayed command crossed the bus");
    CHECK(run.cmds_other_run_by_holder == 0,
          "the live controller answered %ld replayed states", run.cmds_other_run_by_holder);
    CHECK(run.last_foreign > 0, "the plant counted no foreign command");
    CHECK(run.holders_seen == 1, "the arm changed hands %d times", run.holders_seen);
  } else {
    fprintf(stderr, "usage: bind_judge same REF LOG | refused LOG | keyed REF LOG | replay REF LOG\n");
    return 2;
  }
  return failures ? 1 : 0;
}
