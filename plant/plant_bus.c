/* firas-plant's bytes (plant_bus.h). */
#include "plant_bus.h"

#include <errno.h>
#include <poll.h>
#include <stdio.h>
#include <string.h>

#define PROG PLANT_NODE_PROG

/* plant_io_t on LCM: wait on the socket, handle what arrived. */
static int edge_wait(void *ctx, int64_t timeout_ns)
{
  plant_bus_t *e = ctx;
  struct pollfd pfd = {.fd = lcm_get_fileno(e->lcm), .events = POLLIN};
  struct timespec ts = {timeout_ns / 1000000000LL, timeout_ns % 1000000000LL};
  int rc = ppoll(&pfd, 1, &ts, NULL);
  if (rc < 0 && errno == EINTR)
    return 1;
  if (rc < 0) {
    fprintf(stderr, PROG ": waiting for LCM traffic failed: %s\n",
            strerror(errno));
    return -1;
  }
  if (rc == 0)
    return 0;
  if (lcm_handle(e->lcm) != 0) {
    fprintf(stderr, PROG ": lcm_handle failed\n");
    return -1;
  }
  return 1;
}

static int edge_publish(void *ctx, const char *channel, const void *buf,
                        int len)
{
  plant_bus_t *e = ctx;
  return firas_mac_publish(e->lcm, &e->proc->key, channel, buf, len, &e->signed_buf) == 0
             ? 0 : -1;
}

static void on_message(const lcm_recv_buf_t *rbuf, const char *channel,
                       void *user)
{
  (void)channel;
  const plant_route_t *r = user;
  r->intake(r->e->node, rbuf->data, (int)rbuf->data_size);
}

static void on_bad(void *node, const char *channel, const char *why)
{
  plant_node_on_bad_message(node, channel, why);
}

plant_io_t plant_bus_io(plant_bus_t *e, const firas_proc_t *p)
{
  e->proc = p;
  return (plant_io_t){.ctx = e, .wait = edge_wait, .publish = edge_publish,
                      .stopping = firas_proc_stopping};
}

firas_status_t plant_bus_run(plant_bus_t *e, int mission)
{
  const firas_proc_t *p = e->proc;
  firas_status_t st = firas_proc_lcm(p, &e->lcm);
  if (st != FIRAS_OK)
    return st;
  e->routes[0] = (plant_route_t){e, plant_node_on_command};
  e->routes[1] = (plant_route_t){e, plant_node_on_scenario_request};
  e->routes[2] = (plant_route_t){e, plant_node_on_mission};
  const char *channels[3] = {p->ch.arm_command, p->ch.scenario_request,
                             mission ? p->ch.mission_status : NULL};
  for (int k = 0; k < 3; k++)
    if (channels[k])
      (void)firas_mac_subscribe(&e->subs[k], e->lcm, &p->key, channels[k], on_message,
                                &e->routes[k], on_bad, e->node); /* as lcm_subscribe */
  firas_proc_signals(0);
  st = plant_node_run(e->node);
  for (int k = 0; k < 3; k++)
    if (e->subs[k].sub)
      lcm_unsubscribe(e->lcm, e->subs[k].sub);
  lcm_destroy(e->lcm);
  firas_mac_buf_free(&e->signed_buf);
  return st;
}
