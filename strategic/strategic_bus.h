/*
 * firas-strategic's bytes: ACTION, ARM_STATE, EXEC_STATUS and WORLD in
 * (guarded decoders: a refused message is counted and logged, never handed
 * to the node), EXEC_TASK and ACTION_STATUS out, and --lockstep
 * (lockstep.h). The logic is node.c's; the flags main.c's.
 */
#ifndef FIRAS_STRATEGIC_BUS_H
#define FIRAS_STRATEGIC_BUS_H

#include <lcm/lcm.h>

#include "firas/guard.h"
#include "firas/proc.h"
#include "lockstep.h"
#include "node.h"

typedef struct {
  strategic_node_t *node;
  const firas_channels_t *ch;
  lcm_t *lcm;
  firas_drop_log_t drops; /* messages that could not be decoded */
  strat_lockstep_t ls;    /* --lockstep */
  firas_mac_sub_t subs[4]; /* through the MAC check (firas/mac.h) */
  firas_mac_buf_t out;     /* what we publish, signed with --key */
} strategic_app_t;

/* The node on the bus until a signal (a->node, a->lcm, a->ch and a->ls set
 * by the caller): FIRAS_OK when stopped, or the LCM failure. */
firas_status_t strategic_bus_run(const firas_proc_t *p, strategic_app_t *a);

#endif
