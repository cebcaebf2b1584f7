/* The authenticated mode's sign / verify (firas/mac.h) and its key-file
 * checks: a signed message is accepted on its channel with its key; one
 * byte changed anywhere, another channel (another run's prefix), another
 * run id in the message, a cut trailer, no trailer, another key: refused.
 * The key file: missing, a directory, a FIFO, the wrong size, group- or
 * world-readable: refused with a line naming the file and never its
 * bytes; --key through the skeleton exits 2. The bytes each way of
 * publishing sends. Also the MAC's cost, printed. */
#include "check_main.h"
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "firas/bus.h"
#include "firas/mac.h"
#include "firas/proc.h"
#include "firas_arm_command_t.h"

static char dir[] = "/tmp/firas_test_mac_XXXXXX";
static char keyfile[300], keyfile2[300];

static void setup(void)
{
  ck_assert_ptr_nonnull(mkdtemp(dir));
  snprintf(keyfile, sizeof keyfile, "%s/k1", dir);
  snprintf(keyfile2, sizeof keyfile2, "%s/k2", dir);
  ck_assert_int_eq(firas_mac_keygen(keyfile, NULL, 0), FIRAS_OK);
  ck_assert_int_eq(firas_mac_keygen(keyfile2, NULL, 0), FIRAS_OK);
}

static void teardown(void)
{
  char cmd[400];
  snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
  ck_assert_int_eq(system(cmd), 0);
}

/* An ARM_COMMAND of run_id, encoded into buf; its length. */
static int command(unsigned char *buf, int cap, int64_t run_id)
{
  double tau[7] = {1, 2, 3, 4, 5, 6, 7};
  firas_arm_command_t c = {.utime = 5, .tick = 42, .num_joints = 7, .tau = tau,
                           .task_id = 3, .run_id = run_id, .instance_id = 99};
  return firas_arm_command_t_encode(buf, 0, cap, &c);
}

static firas_status_t check(const firas_mac_key_t *k, const char *ch, const unsigned char *b,
                            int len, char *why)
{
  int n = -1;
  firas_status_t st = firas_mac_verify(k, ch, b, len, &n, why, 96);
  if (st == FIRAS_OK)
    ck_assert_int_eq(n, len - FIRAS_MAC_TRAILER_BYTES);
  return st;
}

START_TEST(sign_verify)
{
  firas_mac_key_t k, k2;
  char why[96];
  ck_assert_int_eq(firas_mac_key_load(keyfile, &k, why, sizeof why), FIRAS_OK);
  ck_assert_int_eq(firas_mac_key_load(keyfile2, &k2, why, sizeof why), FIRAS_OK);
  unsigned char b[512], c[512];
  int n = command(b, sizeof b, 0x1234);
  ck_assert_int_gt(n, 0);
  /* without a key: nothing added, everything accepted as is */
  ck_assert_int_eq(firas_mac_sign(NULL, "ARM_COMMAND", b, n, sizeof b), n);
  int m = -1;
  ck_assert_int_eq(firas_mac_verify(NULL, "ARM_COMMAND", b, n, &m, why, sizeof why), FIRAS_OK);
  ck_assert_int_eq(m, n);
  ck_assert_int_eq(firas_mac_sign(&k, "ARM_COMMAND", b, n, n + FIRAS_MAC_TRAILER_BYTES - 1), -1);
  int s = firas_mac_sign(&k, "ARM_COMMAND", b, n, sizeof b);
  ck_assert_int_eq(s, n + FIRAS_MAC_TRAILER_BYTES);
  ck_assert_int_eq(check(&k, "ARM_COMMAND", b, s, why), FIRAS_OK);
  /* the message still decodes with the trailer after it (readers without key) */
  firas_arm_command_fixed_t f;
  ck_assert_int_eq(firas_arm_command_decode_fixed(b, s, &f), FIRAS_OK);
  ck_assert_int_eq(f.run_id, 0x1234);
  for (int i = 0; i < s; i++) { /* one byte changed anywhere: refused */
    memcpy(c, b, (size_t)s);
    c[i] ^= 0x01;
    ck_assert_int_ne(check(&k, "ARM_COMMAND", c, s, why), FIRAS_OK);
  }
  ck_assert_int_eq(check(&k, "x/ARM_COMMAND", b, s, why), FIRAS_ERR_IO); /* channel */
  ck_assert_str_eq(why, "MAC does not match");
  ck_assert_int_eq(check(&k2, "ARM_COMMAND", b, s, why), FIRAS_ERR_IO); /* key */
  ck_assert_str_eq(why, "MAC of another key");
  for (int cut = 1; cut <= FIRAS_MAC_TRAILER_BYTES; cut++) /* trailer cut */
    ck_assert_int_ne(check(&k, "ARM_COMMAND", b, s - cut, why), FIRAS_OK);
  ck_assert_int_eq(check(&k, "ARM_COMMAND", b, n, why), FIRAS_ERR_SIZE); /* none */
  ck_assert_int_eq(check(&k, "ARM_COMMAND", b, 3, why), FIRAS_ERR_SIZE);
  /* another run's command, with this one's trailer: refused */
  int n2 = command(c, sizeof c, 0x1235);
  ck_assert_int_eq(n2, n);
  memcpy(c + n2, b + n, FIRAS_MAC_TRAILER_BYTES);
  ck_assert_int_eq(check(&k, "ARM_COMMAND", c, s, why), FIRAS_ERR_IO);
  ck_assert_int_eq(firas_mac_verify(&k, "ARM_COMMAND", NULL, s, &m, why, sizeof why),
                   FIRAS_ERR_INVALID_ARG);
}
END_TEST

/* A key file of mode, with len bytes; the loader's status and line. */
static firas_status_t load_made(int mode, int len, char *why)
{
  char path[320];
  snprintf(path, sizeof path, "%s/made", dir);
  unlink(path);
  int fd = open(path, O_WRONLY | O_CREAT | O_EXCL, 0600);
  ck_assert_int_ge(fd, 0);
  unsigned char z[64] = {0};
  ck_assert_int_eq(write(fd, z, (size_t)len), len);
  ck_assert_int_eq(fchmod(fd, (mode_t)mode), 0);
  close(fd);
  firas_mac_key_t k;
  return firas_mac_key_load(path, &k, why, 256);
}

START_TEST(key_file_checks)
{
  char why[256], path[320];
  firas_mac_key_t k;
  ck_assert_int_eq(load_made(0600, 32, why), FIRAS_OK);
  ck_assert_int_eq(load_made(0400, 32, why), FIRAS_OK);
  ck_assert_int_eq(load_made(0640, 32, why), FIRAS_ERR_IO);
  ck_assert_ptr_nonnull(strstr(why, "mode 0640 is group/world-accessible"));
  ck_assert_int_eq(load_made(0604, 32, why), FIRAS_ERR_IO);
  ck_assert_int_eq(load_made(0600, 31, why), FIRAS_ERR_IO);
  ck_assert_ptr_nonnull(strstr(why, "31 bytes, expected 32"));
  ck_assert_int_eq(load_made(0600, 33, why), FIRAS_ERR_IO);
  ck_assert_int_eq(load_made(0600, 0, why), FIRAS_ERR_IO);
  snprintf(path, sizeof path, "%s/none", dir);
  ck_assert_int_eq(firas_mac_key_load(path, &k, why, sizeof why), FIRAS_ERR_IO);
  ck_assert_ptr_nonnull(strstr(why, "No such file"));
  ck_assert_int_eq(firas_mac_key_load(dir, &k, why, sizeof why), FIRAS_ERR_IO);
  ck_assert_ptr_nonnull(strstr(why, "not a regular file"));
  snprintf(path, sizeof path, "%s/fifo", dir);
  ck_assert_int_eq(mkfifo(path, 0600), 0);
  ck_assert_int_eq(firas_mac_key_load(path, &k, why, sizeof why), FIRAS_ERR_IO);
  ck_assert_ptr_nonnull(strstr(why, "not a regular file"));
  ck_assert_int_eq(k.on, 0);
  /* keygen: 0600, 32 bytes, never over an existing file */
  struct stat sb;
  ck_assert_int_eq(stat(keyfile, &sb), 0);
  ck_assert_int_eq(sb.st_mode & 0777, 0600);
  ck_assert_int_eq(sb.st_size, 32);
  ck_assert_int_eq(firas_mac_keygen(keyfile, why, sizeof why), FIRAS_ERR_IO);
  ck_assert_ptr_nonnull(strstr(why, "exists already"));
  /* two keys differ */
  firas_mac_key_t a, b;
  ck_assert_int_eq(firas_mac_key_load(keyfile, &a, why, sizeof why), FIRAS_OK);
  ck_assert_int_eq(firas_mac_key_load(keyfile2, &b, why, sizeof why), FIRAS_OK);
  ck_assert_int_ne(memcmp(a.key, b.key, sizeof a.key), 0);
}
END_TEST

START_TEST(proc_key_flag)
{
  static const firas_proc_spec_t spec = {.program = "t", .usage = "u\n",
                                         .common = FIRAS_PROC_BUS | FIRAS_PROC_KEY};
  firas_proc_t p;
  char none[320];
  snprintf(none, sizeof none, "%s/none", dir);
  char *ok[] = {"t", "--key", keyfile, NULL};
  ck_assert_int_eq(firas_proc_parse(&spec, 3, ok, &p), FIRAS_OK);
  ck_assert_int_eq(p.key.on, 1);
  char *bad[] = {"t", "--key", none, NULL};
  ck_assert_int_eq(firas_proc_parse(&spec, 3, bad, &p), FIRAS_ERR_INVALID_ARG);
  ck_assert_int_eq(firas_proc_exit_code(FIRAS_ERR_INVALID_ARG), 2);
  char *no[] = {"t", NULL};
  ck_assert_int_eq(firas_proc_parse(&spec, 1, no, &p), FIRAS_OK);
  ck_assert_int_eq(p.key.on, 0);
  static const firas_proc_spec_t nokey = {.program = "t", .usage = "u\n",
                                          .common = FIRAS_PROC_BUS};
  ck_assert_int_eq(firas_proc_parse(&nokey, 3, ok, &p), FIRAS_ERR_INVALID_ARG);
}
END_TEST

/* The cost of a MAC on an ARM_COMMAND of 7 joints (printed: a figure, not
 * an assertion). */
/* The bytes each way of publishing puts on a bus (LCM's in-process memq://
 * provider, no network): the macro and firas_mac_publish sign the same
 * message into the same bytes, the message's encoding then its trailer;
 * without a key the bytes are exactly the message's (what lcm-gen's
 * _publish sends). The buffer grows once, then is reused. */
typedef struct {
  unsigned char b[1024];
  int len, count;
} heard_t;

static void on_raw(const lcm_recv_buf_t *rbuf, const char *ch, void *user)
{
  (void)ch;
  heard_t *h = user;
  ck_assert_int_le((int)rbuf->data_size, (int)sizeof h->b);
  memcpy(h->b, rbuf->data, rbuf->data_size);
  h->len = (int)rbuf->data_size;
  h->count++;
}

START_TEST(publish_through_the_buffer)
{
  firas_mac_key_t k, off = {0};
  ck_assert_int_eq(firas_mac_key_load(keyfile, &k, NULL, 0), FIRAS_OK);
  lcm_t *lcm = lcm_create("memq://");
  ck_assert_ptr_nonnull(lcm);
  heard_t h = {0};
  lcm_subscribe(lcm, "ARM_COMMAND", on_raw, &h);
  double tau[7] = {1, 2, 3, 4, 5, 6, 7};
  firas_arm_command_t c = {.utime = 5, .tick = 42, .num_joints = 7, .tau = tau,
                           .task_id = 3, .run_id = 11, .instance_id = 99};
  unsigned char plain[512];
  const int n = firas_arm_command_t_encode(plain, 0, sizeof plain, &c);
  ck_assert_int_gt(n, 0);
  firas_mac_buf_t buf = {0};
  int rc = -1;

  FIRAS_MAC_PUBLISH(firas_arm_command_t, lcm, &k, "ARM_COMMAND", &c, &buf, rc);
  ck_assert_int_eq(rc, 0);
  ck_assert_int_eq(lcm_handle_timeout(lcm, 1000), 1);
  ck_assert_int_eq(h.len, n + FIRAS_MAC_TRAILER_BYTES);
  ck_assert_mem_eq(h.b, plain, (size_t)n);
  char why[96];
  ck_assert_int_eq(check(&k, "ARM_COMMAND", h.b, h.len, why), FIRAS_OK);
  unsigned char *first = buf.p;
  ck_assert_uint_ge(buf.cap, (size_t)n + FIRAS_MAC_TRAILER_BYTES);

  unsigned char signed_by_macro[1024];
  memcpy(signed_by_macro, h.b, (size_t)h.len);
  firas_mac_buf_t scratch = {0};
  ck_assert_int_eq(firas_mac_publish(lcm, &k, "ARM_COMMAND", plain, n, &scratch), 0);
  ck_assert_int_eq(lcm_handle_timeout(lcm, 1000), 1);
  ck_assert_int_eq(h.len, n + FIRAS_MAC_TRAILER_BYTES);
  ck_assert_mem_eq(h.b, signed_by_macro, (size_t)h.len);

  FIRAS_MAC_PUBLISH(firas_arm_command_t, lcm, &off, "ARM_COMMAND", &c, &buf, rc);
  ck_assert_int_eq(rc, 0);
  ck_assert_int_eq(lcm_handle_timeout(lcm, 1000), 1);
  ck_assert_int_eq(h.len, n);
  ck_assert_mem_eq(h.b, plain, (size_t)n);
  ck_assert_ptr_eq(buf.p, first); /* the same size again: no new allocation */
  ck_assert_int_eq(h.count, 3);

  ck_assert_int_eq(firas_mac_buf_reserve(NULL, 1), -1);
  ck_assert_int_eq(firas_mac_buf_reserve(&buf, -1), -1);
  ck_assert_int_eq(firas_mac_publish_buf(lcm, &k, "ARM_COMMAND", &buf, (int)buf.cap + 1), -1);
  firas_mac_buf_free(&buf);
  firas_mac_buf_free(&scratch);
  ck_assert_ptr_null(buf.p);
  lcm_destroy(lcm);
}
END_TEST

START_TEST(cost)
{
  firas_mac_key_t k;
  ck_assert_int_eq(firas_mac_key_load(keyfile, &k, NULL, 0), FIRAS_OK);
  unsigned char b[512];
  int n = command(b, sizeof b, 7);
  enum { N = 200000 };
  int64_t t0 = firas_wall_ns();
  for (int i = 0; i < N; i++)
    ck_assert_int_gt(firas_mac_sign(&k, "ARM_COMMAND", b, n, sizeof b), 0);
  int64_t t1 = firas_wall_ns();
  int m;
  for (int i = 0; i < N; i++)
    ck_assert_int_eq(firas_mac_verify(&k, "ARM_COMMAND", b, n + FIRAS_MAC_TRAILER_BYTES, &m,
                                      NULL, 0), FIRAS_OK);
  int64_t t2 = firas_wall_ns();
  printf("mac cost: %d-byte ARM_COMMAND: sign %.0f ns, verify %.0f ns\n", n,
         (double)(t1 - t0) / N, (double)(t2 - t1) / N);
}
END_TEST

const firas_tcase_t firas_tcases[] = {
    {"mac", "mac", 60, setup, teardown,
     {FIRAS_TEST(sign_verify), FIRAS_TEST(key_file_checks), FIRAS_TEST(proc_key_flag),
      FIRAS_TEST(publish_through_the_buffer), FIRAS_TEST(cost)}},
    {NULL}};
