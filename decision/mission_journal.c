/* The mission's journal (mission_node.h): after every change, the
 * MISSION_STATUS and the ACTION in force, LCM-encoded, written to FILE.tmp
 * and renamed over FILE (a reader sees the old journal or the new one,
 * never half of one). Layout: "FIRASJ1\n", then for each message a
 * 4-byte big-endian length and its bytes. A restarted decision reads it
 * back through the guard and goes on where the journal says. */
#include "mission_internal.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "firas/bus.h"
#include "firas/guard.h"

#define MAGIC "FIRASJ1\n"
#define MAGIC_LEN 8
#define JOURNAL_MAX (1 << 20)

static void put32(unsigned char *p, uint32_t v)
{
  p[0] = (unsigned char)(v >> 24), p[1] = (unsigned char)(v >> 16);
  p[2] = (unsigned char)(v >> 8), p[3] = (unsigned char)v;
}

static uint32_t get32(const unsigned char *p)
{
  return (uint32_t)p[0] << 24 | (uint32_t)p[1] << 16 | (uint32_t)p[2] << 8 | p[3];
}

/* The journal's bytes into buf (cap bytes); its length, or -1. */
static int encode(mission_node_t *nd, unsigned char *buf, int cap)
{
  mission_fill_status(nd);
  int k = MAGIC_LEN;
  memcpy(buf, MAGIC, MAGIC_LEN);
  int n = firas_mission_status_t_encode(buf, k + 4, cap - k - 4, &nd->status);
  if (n < 0)
    return -1;
  put32(buf + k, (uint32_t)n);
  k += 4 + n;
  n = firas_action_t_encode(buf, k + 4, cap - k - 4, &nd->action);
  if (n < 0)
    return -1;
  put32(buf + k, (uint32_t)n);
  return k + 4 + n;
}

void mission_journal_write(mission_node_t *nd)
{
  static unsigned char buf[JOURNAL_MAX];
  const char *path = nd->opt.journal;
  /* a stopped decision is to be restarted: its journal keeps the mission */
  if (!path || nd->abort_reason == FIRAS_MISSION_STATUS_T_REASON_STOPPED)
    return;
  char tmp[4200];
  snprintf(tmp, sizeof tmp, "%s.tmp", path);
  int len = encode(nd, buf, sizeof buf);
  FILE *f = len > 0 ? fopen(tmp, "wb") : NULL;
  int ok = f && fwrite(buf, 1, (size_t)len, f) == (size_t)len;
  if (f && fclose(f) != 0)
    ok = 0;
  if (!ok || rename(tmp, path) != 0)
    fprintf(nd->log, "firas-decision: %s: cannot write the journal\n", path);
}

/* The state the journal's status and action give. */
static firas_status_t restore(mission_node_t *nd, const firas_mission_status_t *m,
                              const firas_action_t *a)
{
  const firas_scenario_t *sc = nd->sc;
  if (m->num_ops != sc->num_ops || m->current_op >= sc->num_ops)
    return FIRAS_ERR_INVALID_ARG;
  memcpy(nd->op_state, m->op_state, (size_t)m->num_ops);
  memcpy(nd->op_reason, m->op_reason, (size_t)m->num_ops);
  memcpy(nd->op_attempts, m->op_attempts, (size_t)m->num_ops * sizeof *nd->op_attempts);
  memcpy(nd->op_replans, m->op_replans, (size_t)m->num_ops * sizeof *nd->op_replans);
  memcpy(nd->op_start, m->op_start_utime, (size_t)m->num_ops * sizeof *nd->op_start);
  memcpy(nd->op_end, m->op_end_utime, (size_t)m->num_ops * sizeof *nd->op_end);
  nd->sequence = m->sequence, nd->outcome = m->outcome, nd->replans = m->replans;
  nd->failed_op = m->failed_op, nd->latest_utime = m->utime;
  snprintf(nd->detail, sizeof nd->detail, "%s", m->detail);
  if (m->outcome != FIRAS_MISSION_STATUS_T_OUTCOME_RUNNING &&
      m->outcome != FIRAS_MISSION_STATUS_T_OUTCOME_HOLDING) {
    nd->done = 1, nd->op = sc->num_ops;
    return FIRAS_OK;
  }
  double lo[FIRAS_MAX_JOINTS], hi[FIRAS_MAX_JOINTS];
  for (int j = 0; j < sc->num_joints; j++)
    lo[j] = sc->joints[j].lower, hi[j] = sc->joints[j].upper;
  if (m->current_op < 0 || firas_action_to_op(a, sc->num_joints, lo, hi, &nd->work,
                                              NULL, 0) != FIRAS_OK)
    return FIRAS_ERR_INVALID_ARG;
  nd->work.retries = sc->plan[m->current_op].retries;
  nd->op = m->current_op;
  nd->holding = m->outcome == FIRAS_MISSION_STATUS_T_OUTCOME_HOLDING;
  nd->id_base = a->action_id / MISSION_IDS_PER_RUN * MISSION_IDS_PER_RUN;
  return mission_send(nd, a->action_id) == 0 ? FIRAS_OK : FIRAS_ERR_INVALID_ARG;
}

/* Reads the two messages of buf[len]; FIRAS_OK and both decoded, or an error. */
static firas_status_t decode(const unsigned char *buf, long len, firas_mission_status_t *m,
                             firas_action_t *a, char *why, size_t wl)
{
  if (len < MAGIC_LEN + 8 || memcmp(buf, MAGIC, MAGIC_LEN) != 0) {
    snprintf(why, wl, "not a journal");
    return FIRAS_ERR_INVALID_ARG;
  }
  long k = MAGIC_LEN, n1 = get32(buf + k);
  if (n1 > len - k - 8) {
    snprintf(why, wl, "truncated");
    return FIRAS_ERR_INVALID_ARG;
  }
  firas_status_t st = firas_mission_status_decode_guarded(buf + k + 4, (int)n1, m, why, wl);
  if (st != FIRAS_OK)
    return st;
  k += 4 + n1;
  long n2 = get32(buf + k);
  if (n2 > len - k - 4) {
    firas_mission_status_t_decode_cleanup(m);
    snprintf(why, wl, "truncated");
    return FIRAS_ERR_INVALID_ARG;
  }
  st = firas_action_decode_guarded(buf + k + 4, (int)n2, a, why, wl);
  if (st != FIRAS_OK)
    firas_mission_status_t_decode_cleanup(m);
  return st;
}

firas_status_t mission_journal_resume(mission_node_t *nd)
{
  static unsigned char buf[JOURNAL_MAX];
  const char *path = nd->opt.journal;
  FILE *f = path ? fopen(path, "rb") : NULL;
  if (!f)
    return FIRAS_OK; /* no journal yet: a fresh mission */
  long len = (long)fread(buf, 1, sizeof buf, f);
  fclose(f);
  firas_mission_status_t m;
  firas_action_t a;
  char why[256] = "";
  firas_status_t st = decode(buf, len, &m, &a, why, sizeof why);
  if (st == FIRAS_OK) {
    st = restore(nd, &m, &a);
    if (st != FIRAS_OK)
      snprintf(why, sizeof why, "a journal of another plan (%d ops, op %d)",
               (int)m.num_ops, (int)m.current_op + 1);
    firas_mission_status_t_decode_cleanup(&m);
    firas_action_t_decode_cleanup(&a);
  }
  if (st != FIRAS_OK) {
    fprintf(nd->log, "firas-decision: %s: %s\n", path, why);
    return FIRAS_ERR_INVALID_ARG;
  }
  fprintf(nd->log, "firas-decision: resumed from %s: mission %s, op %d/%d, action %lld, "
          "%d replan%s so far\n", path, firas_mission_outcome_name(nd->outcome),
          nd->op + 1 > nd->sc->num_ops ? nd->sc->num_ops : nd->op + 1, nd->sc->num_ops,
          (long long)nd->action.action_id, nd->replans, nd->replans == 1 ? "" : "s");
  nd->changed = 1;
  return FIRAS_OK;
}
