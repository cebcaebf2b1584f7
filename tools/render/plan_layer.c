/* The decision layer of the frames (main thread): ACTION's via-points and
 * ACTION_STATUS's active set, kept as snapshots in sim time (a new one on
 * every change of action or active set). Every message goes through its
 * guarded decoder (firas/guard.h). */
#include <stdlib.h>
#include <string.h>

#include "app.h"
#include "firas/guard.h"

/* Grows arr (n, cap) by one element of size `size`; NULL on failure. */
static void *grow_one(void **arr, int *n, int *cap, size_t size)
{
  if (*n == *cap) {
    int nc = *cap ? 2 * *cap : 16;
    void *na = realloc(*arr, (size_t)nc * size);
    if (!na)
      return NULL;
    *arr = na, *cap = nc;
  }
  return (char *)*arr + (size_t)(*n)++ * size;
}

static const action_via_t *via_of(const app_t *a, int64_t id)
{
  for (int i = a->num_acts - 1; i >= 0; i--)
    if (a->acts[i].action_id == id)
      return &a->acts[i];
  return NULL;
}

static void on_action(const lcm_recv_buf_t *rbuf, const char *ch, void *user)
{
  (void)ch;
  app_t *a = user;
  firas_action_t m;
  if (firas_action_decode_guarded(rbuf->data, (int)rbuf->data_size, &m, NULL, 0)) {
    a->invalid++;
    return;
  }
  if (m.num_via < 0 || m.num_via > FIRAS_MAX_VIA) {
    a->invalid++;
  } else if (!via_of(a, m.action_id)) {
    action_via_t *v = grow_one((void **)&a->acts, &a->num_acts, &a->cap_acts, sizeof *v);
    if (!v) {
      firas_proc_stop();
    } else {
      v->action_id = m.action_id, v->num_via = 0;
      for (int i = 0; i < m.num_via; i++)
        if (firas_all_finite(m.via[i], 3))
          memcpy(v->via[v->num_via++], m.via[i], sizeof v->via[0]);
    }
  }
  firas_action_t_decode_cleanup(&m);
}

/* A snapshot when the action or the active set changed. */
static void on_action_status(const lcm_recv_buf_t *rbuf, const char *ch, void *user)
{
  (void)ch;
  app_t *a = user;
  firas_action_status_t m;
  if (firas_action_status_decode_guarded(rbuf->data, (int)rbuf->data_size, &m, NULL, 0)) {
    a->invalid++;
    return;
  }
  const plan_snap_t *last = a->num_snaps ? &a->snaps[a->num_snaps - 1] : NULL;
  const action_via_t *v = via_of(a, m.action_id);
  int changed = !last || last->action_id != m.action_id || last->num_active != m.num_active ||
                memcmp(last->active, m.active, sizeof *m.active * (size_t)m.num_active) ||
                (v && last->num_via != v->num_via);
  if (m.action_id > 0 && m.utime >= 0 && m.num_active <= FIRAS_MAX_OBJECTS && changed) {
    plan_snap_t *s = grow_one((void **)&a->snaps, &a->num_snaps, &a->cap_snaps, sizeof *s);
    if (!s) {
      firas_proc_stop();
    } else {
      memset(s, 0, sizeof *s);
      s->utime = m.utime, s->action_id = m.action_id, s->num_active = m.num_active;
      memcpy(s->active, m.active, sizeof *m.active * (size_t)m.num_active);
      if (v)
        s->num_via = v->num_via, memcpy(s->via, v->via, sizeof s->via);
    }
  }
  firas_action_status_t_decode_cleanup(&m);
}

void rnd_plan_subscribe(app_t *a, lcm_t *lcm)
{
  lcm_subscription_set_queue_capacity(lcm_subscribe(lcm, a->o.proc.ch.action, on_action, a), 0);
  lcm_subscription_set_queue_capacity(
      lcm_subscribe(lcm, a->o.proc.ch.action_status, on_action_status, a), 0);
}

int rnd_plan_at(const app_t *a, int64_t t, plan_snap_t *out)
{
  for (int i = a->num_snaps - 1; i >= 0; i--)
    if (a->snaps[i].utime <= t) {
      *out = a->snaps[i];
      return 1;
    }
  return 0;
}

void rnd_plan_free(app_t *a)
{
  free(a->snaps);
  free(a->acts);
}
