/*
 * A program of another project, built against the installed firas only
 * (tests/install/test_install.sh builds it with find_package(firas) and
 * with pkg-config; the build tree builds it too, for the reference): loads
 * a scenario, computes the forward kinematics at its start pose, encodes an
 * ARM_STATE as a plant would send it (on its channel) and decodes it back through the bus's
 * guard. Prints the figures, 17 significant digits.
 * usage: consumer SCENARIO.json   Exit: 0 ok, 1 a call failed, 2 usage.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <firas/bus.h>
#include <firas/firas_arm_state_t.h>
#include <firas/guard.h>
#include <firas/model.h>
#include <firas/scenario.h>

static int failed(const char *what, firas_status_t st)
{
  fprintf(stderr, "consumer: %s: %s\n", what, firas_strerror(st));
  return 1;
}

/* The tool point and every link origin at sc's q0. */
static int kinematics(const firas_scenario_t *sc)
{
  firas_model_t *m = NULL;
  firas_data_t *d = NULL;
  firas_status_t st = firas_model_create(sc, &m);
  if (st == FIRAS_OK)
    st = firas_data_create(m, &d);
  if (st == FIRAS_OK)
    st = firas_fk(m, d, sc->q0);
  double x[3] = {0}, p[3];
  if (st == FIRAS_OK)
    st = firas_tool(m, d, x, NULL);
  if (st == FIRAS_OK)
    printf("tool %.17g %.17g %.17g\n", x[0], x[1], x[2]);
  for (int i = 0; st == FIRAS_OK && i < firas_model_num_joints(m); i++) {
    st = firas_link_pose(m, d, i, NULL, p);
    if (st == FIRAS_OK)
      printf("link %d origin %.17g %.17g %.17g\n", i, p[0], p[1], p[2]);
  }
  firas_data_destroy(d);
  firas_model_destroy(m);
  return st == FIRAS_OK ? 0 : failed("kinematics", st);
}

/* An ARM_STATE at q0, through lcm-gen's encoder, the guard and decoder. */
static int message(const firas_scenario_t *sc)
{
  double q[FIRAS_MAX_JOINTS], zero[FIRAS_MAX_JOINTS] = {0};
  memcpy(q, sc->q0, sizeof q);
  firas_arm_state_t s = {.utime = 1000, .tick = 1, .num_joints = sc->num_joints,
                         .q = q, .qd = zero, .tau = zero, .min_distance = 1e9,
                         .closest_link = -1, .closest_object = -1};
  int len = firas_arm_state_t_encoded_size(&s);
  char *buf = malloc((size_t)len);
  if (!buf || firas_arm_state_t_encode(buf, 0, len, &s) != len) {
    free(buf);
    return failed("encode", FIRAS_ERR_NOMEM);
  }
  firas_arm_state_t back;
  char why[128] = "";
  firas_status_t st = firas_arm_state_decode_guarded(buf, len, &back, why, sizeof why);
  printf("arm_state_t ");
  for (int i = 0; i < len; i++)
    printf("%02x", (unsigned char)buf[i]);
  printf("\n");
  free(buf);
  if (st != FIRAS_OK) {
    fprintf(stderr, "consumer: decode: %s\n", why);
    return 1;
  }
  firas_channels_t ch;
  if (firas_channels_make(&ch, "") != FIRAS_OK) {
    firas_arm_state_t_decode_cleanup(&back);
    return failed("channels", FIRAS_ERR_INVALID_ARG);
  }
  printf("%s %d bytes, tick %lld, q", ch.arm_state, len, (long long)back.tick);
  for (int i = 0; i < back.num_joints; i++)
    printf(" %.17g", back.q[i]);
  printf("\n");
  firas_arm_state_t_decode_cleanup(&back);
  return 0;
}

int main(int argc, char **argv)
{
  if (argc != 2) {
    fprintf(stderr, "usage: consumer SCENARIO.json\n");
    return 2;
  }
  static firas_scenario_t sc; /* large: not on the stack */
  char err[FIRAS_ERR_LEN];
  firas_status_t st = firas_scenario_load(argv[1], &sc, err, sizeof err);
  if (st != FIRAS_OK) {
    fprintf(stderr, "consumer: %s\n", err);
    return 2;
  }
  printf("scenario %s: %d joints, %d objects\n", sc.name, sc.num_joints, sc.num_objects);
  int rc = kinematics(&sc);
  return rc ? rc : message(&sc);
}
