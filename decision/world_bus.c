/* firas-decision's world representation on the bus (world_bus.h). */
#include "world_bus.h"

static void publish(world_bus_t *wb)
{
  int len = firas_world_encode_fixed(world_model_world(&wb->model), wb->buf,
                                     FIRAS_POSES_MSG_MAX_BYTES);
  if (len > 0)
    len = firas_mac_sign(wb->key, wb->channel, wb->buf, len, (int)sizeof wb->buf);
  if (len > 0)
    lcm_publish(wb->lcm, wb->channel, wb->buf, (unsigned)len);
  world_model_published(&wb->model, firas_wall_ns());
}

/* OBJECTS, decoded without allocating: a new observation goes out as WORLD,
 * and so does the last one again when the plant offers its tick again. */
static void on_objects(const lcm_recv_buf_t *rbuf, const char *channel, void *user)
{
  world_bus_t *wb = user;
  static firas_poses_msg_t m;
  wb->heard_ns = firas_wall_ns();
  char why[256] = "undecodable";
  world_result_t r = WORLD_REFUSED;
  if (firas_objects_decode_fixed(rbuf->data, (int)rbuf->data_size, &m) == FIRAS_OK)
    r = world_model_on_objects(&wb->model, &m, why, sizeof why);
  if (r == WORLD_REFUSED)
    firas_drop(wb->drops, "%s: %s", channel, why);
  else /* new, or offered again: the lockstep plant waits, a WORLD was lost maybe */
    publish(wb);
}

firas_status_t world_bus_start(world_bus_t *wb, lcm_t *lcm, const firas_mac_key_t *key,
                               const firas_channels_t *ch, int num_objects,
                               firas_drop_log_t *drops)
{
  wb->lcm = lcm, wb->key = key, wb->channel = ch->world, wb->drops = drops;
  wb->heard_ns = 0;
  world_model_init(&wb->model, num_objects);
  return firas_mac_subscribe(&wb->sub, lcm, key, ch->objects, on_objects, wb,
                             firas_mac_bad_to_drops, drops);
}

void world_bus_poll(world_bus_t *wb)
{
  if (world_model_due(&wb->model, firas_wall_ns()))
    publish(wb);
}

void world_bus_stop(world_bus_t *wb)
{
  if (wb->sub.sub)
    lcm_unsubscribe(wb->lcm, wb->sub.sub);
  wb->sub.sub = NULL;
}
