/* A foreign controller for the binding tests: answers every ARM_STATE at
 * once with its own ARM_COMMAND (40 N.m on joint 1, 0 on the others; the
 * state's tick, utime and run id; an instance id of its own), until
 * SIGTERM or SIGINT. Prints how many it sent. Run inside tools/netns.sh.
 * usage: intruder [PREFIX] */
#include <lcm/lcm.h>
#include <signal.h>
#include <stdio.h>
#include <string.h>

#include "firas/bus.h"
#include "firas_arm_command_t.h"

static volatile sig_atomic_t stop;
static void on_signal(int sig) { (void)sig; stop = 1; }

typedef struct {
  lcm_t *lcm;
  firas_channels_t ch;
  int64_t instance_id;
  long sent;
} intruder_t;

static void on_state(const lcm_recv_buf_t *rbuf, const char *channel, void *user)
{
  (void)channel;
  intruder_t *x = user;
  firas_arm_state_fixed_t s;
  if (firas_arm_state_decode_fixed(rbuf->data, (int)rbuf->data_size, &s) != FIRAS_OK)
    return;
  double tau[FIRAS_MAX_JOINTS] = {40.0};
  firas_arm_command_t c = {.utime = s.utime, .tick = s.tick, .num_joints = s.num_joints,
                           .tau = tau, .run_id = s.run_id, .instance_id = x->instance_id};
  if (firas_arm_command_t_publish(x->lcm, x->ch.arm_command, &c) == 0)
    x->sent++;
}

int main(int argc, char **argv)
{
  intruder_t x = {0};
  if (argc > 2 || firas_channels_make(&x.ch, argc == 2 ? argv[1] : "") != FIRAS_OK) {
    fprintf(stderr, "usage: intruder [PREFIX]\n");
    return 2;
  }
  if (firas_random_id(&x.instance_id) != FIRAS_OK || !(x.lcm = lcm_create(NULL))) {
    fprintf(stderr, "intruder: no instance id or no LCM\n");
    return 1;
  }
  struct sigaction sa = {.sa_handler = on_signal};
  sigaction(SIGTERM, &sa, NULL);
  sigaction(SIGINT, &sa, NULL);
  lcm_subscribe(x.lcm, x.ch.arm_state, on_state, &x);
  while (!stop)
    lcm_handle_timeout(x.lcm, 100);
  printf("intruder %llx: %ld commands sent\n", (unsigned long long)x.instance_id, x.sent);
  lcm_destroy(x.lcm);
  return 0;
}
