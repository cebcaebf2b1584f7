/* A foreign controller for the binding tests: answers every ARM_STATE at
 * once with its own ARM_COMMAND (40 N.m on joint 1, 0 on the others; the
 * state's tick, utime and run id; an instance id of its own), until
 * SIGTERM or SIGINT. Prints how many it sent. Run inside tools/netns.sh.
 * With --copy-holder its commands carry the holder's instance id (read from
 * ARM_STATE: what a malicious sender can do); with --key FILE they carry a
 * MAC of that key (firas/mac.h: a wrong key, for the keyed tests).
 * usage: intruder [--copy-holder] [--key FILE] [PREFIX] */
#include <lcm/lcm.h>
#include <signal.h>
#include <stdio.h>
#include <string.h>

#include "firas/bus.h"
#include "firas/mac.h"
#include "firas_arm_command_t.h"

static volatile sig_atomic_t stop;
static void on_signal(int sig) { (void)sig; stop = 1; }

typedef struct {
  lcm_t *lcm;
  firas_channels_t ch;
  int64_t instance_id;
  int copy_holder;
  firas_mac_key_t key;
  long sent;
  firas_mac_buf_t out;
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
  if (x->copy_holder && s.holder_id != 0)
    c.instance_id = s.holder_id;
  int rc;
  FIRAS_MAC_PUBLISH(firas_arm_command_t, x->lcm, &x->key, x->ch.arm_command, &c, &x->out, rc);
  if (rc == 0)
    x->sent++;
}

int main(int argc, char **argv)
{
  static intruder_t x;
  char why[300];
  int a = 1;
  for (; a < argc && argv[a][0] == '-'; a++) {
    if (!strcmp(argv[a], "--copy-holder"))
      x.copy_holder = 1;
    else if (!strcmp(argv[a], "--key") && a + 1 < argc &&
             firas_mac_key_load(argv[a + 1], &x.key, why, sizeof why) == FIRAS_OK)
      a++;
    else
      break;
  }
  if (a < argc - 1 || (a < argc && argv[a][0] == '-') ||
      firas_channels_make(&x.ch, a < argc ? argv[a] : "") != FIRAS_OK) {
    fprintf(stderr, "usage: intruder [--copy-holder] [--key FILE] [PREFIX]\n");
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
  firas_mac_buf_free(&x.out);
  return 0;
}
