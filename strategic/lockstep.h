/*
 * firas-strategic --lockstep (docs/lockstep.md): execution's sync
 * EXEC_STATUSes stepped in tick order, each once, each after decision
 * answered the ACTION_STATUS of the one before; every step answered with
 * an EXEC_TASK and an ACTION_STATUS stamped with its tick. The bytes of
 * main.c's process; the step itself is strategic_lockstep_step (node.h).
 */
#ifndef FIRAS_STRATEGIC_LOCKSTEP_H
#define FIRAS_STRATEGIC_LOCKSTEP_H

#include <lcm/lcm.h>
#include <stdint.h>

#include "firas/mac.h"
#include "firas/proc.h"
#include "node.h"

/* WORLDs kept: more than the ticks execution can run ahead of a sync status
 * not yet answered (one status period, 10 by default) */
#define STRAT_WORLD_RING 64

typedef struct {
  int on;                  /* --lockstep */
  strategic_node_t *node;  /* borrowed */
  lcm_t *lcm;              /* borrowed */
  const firas_channels_t *ch;
  const firas_mac_key_t *key; /* --key: what we send is signed */
  firas_mac_buf_t *out;    /* borrowed: what we publish from */
  int64_t done;            /* tick of the last sync status stepped (-1: none) */
  int64_t sent;            /* sync_tick of the last ACTION_STATUS sent (-1: none) */
  int64_t reply;           /* highest answers_tick decision sent (-1: none) */
  int final;               /* decision's last word heard: nothing to wait for */
  int64_t sent_ns, said_ns; /* wall time: our status last sent; the last wait line */
  int pending_len;         /* > 0: a sync status waiting for decision's answer */
  int64_t pending_tick;    /* its tick */
  unsigned char pending[65536];
  /* the evolving world (set wait_world after init when the scenario's world
   * evolves): the WORLDs heard, by tick modulo STRAT_WORLD_RING; each sync
   * status of tick s is stepped with the WORLD of tick s */
  int wait_world;
  int64_t world_newest;    /* tick of the newest WORLD heard (-1: none) */
  int64_t world_said_ns;   /* wall time of the last line while WORLD is late */
  firas_poses_msg_t world[STRAT_WORLD_RING];
} strat_lockstep_t;

/* Ready to run: on, node, lcm, ch, key and out (borrowed) as given,
 * nothing heard yet. */
void strat_lockstep_init(strat_lockstep_t *ls, int on, strategic_node_t *node,
                         lcm_t *lcm, const firas_channels_t *ch,
                         const firas_mac_key_t *key, firas_mac_buf_t *out);

/* An ACTION strategic_on_action took (of the decision holding us): its
 * answers_tick counted (INT64_MAX: decision's last word). */
void strat_lockstep_on_action(strat_lockstep_t *ls, const firas_action_t *m);

/* An EXEC_STATUS decoded (`data`, `len` its bytes): a sync status newer
 * than the last stepped is kept and stepped as soon as decision's answer
 * is in; the last stepped one again gets our answer again; others are no
 * input in lockstep. */
void strat_lockstep_on_status(strat_lockstep_t *ls, const void *data, int len,
                              const firas_exec_status_t *m);

/* After each wait for traffic: the kept status stepped if decision's
 * answer came (and, with wait_world, a WORLD of its tick or newer), else
 * our status again every 5 ms of wall time. */
void strat_lockstep_poll(strat_lockstep_t *ls);

/* A WORLD (decoded; rc its status) kept for the step of its tick if
 * strategic_world_valid; 1 when kept. The step of tick s applies the WORLD
 * of tick s (strategic_on_world); if that one was lost on the bus, the
 * newest kept before s, said in a line (the run may then differ from
 * another). Never allocates. */
int strat_lockstep_on_world(strat_lockstep_t *ls, firas_status_t rc,
                            const firas_poses_msg_t *w);

#endif
