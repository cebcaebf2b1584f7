/* The authenticated mode of the bus (firas/mac.h), over libsodium. */
#include "firas/mac.h"

#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include <sodium.h>

static const unsigned char MAGIC[4] = {'F', 'M', 'C', '1'};

static void say(char *why, size_t whylen, const char *fmt, const char *path, const char *what)
{
  if (why && whylen)
    snprintf(why, whylen, fmt, path, what);
}

/* The checks of a key file once open (fd), before its bytes are read. */
static int key_file_ok(int fd, const char *path, char *why, size_t whylen)
{
  struct stat sb;
  char what[96];
  if (fstat(fd, &sb) != 0) {
    say(why, whylen, "key file %s: %s", path, strerror(errno));
    return 0;
  }
  if (!S_ISREG(sb.st_mode)) {
    say(why, whylen, "key file %s: %s", path, "not a regular file");
    return 0;
  }
  if (sb.st_mode & 077) {
    snprintf(what, sizeof what, "mode %04o is group/world-accessible, expected 0600 (chmod 600)",
             (unsigned)(sb.st_mode & 07777));
    say(why, whylen, "key file %s: %s", path, what);
    return 0;
  }
  if (sb.st_size != FIRAS_MAC_KEY_BYTES) {
    snprintf(what, sizeof what, "%lld bytes, expected %d (./firas keygen FILE makes one)",
             (long long)sb.st_size, FIRAS_MAC_KEY_BYTES);
    say(why, whylen, "key file %s: %s", path, what);
    return 0;
  }
  return 1;
}

firas_status_t firas_mac_key_load(const char *path, firas_mac_key_t *out, char *why,
                                  size_t whylen)
{
  if (out)
    sodium_memzero(out, sizeof *out);
  if (!path || !out)
    return FIRAS_ERR_INVALID_ARG;
  if (sodium_init() < 0) {
    say(why, whylen, "key file %s: %s", path, "libsodium failed to start");
    return FIRAS_ERR_IO;
  }
  int fd = open(path, O_RDONLY | O_CLOEXEC | O_NONBLOCK);
  if (fd < 0) {
    say(why, whylen, "key file %s: %s", path, strerror(errno));
    return FIRAS_ERR_IO;
  }
  firas_status_t st = FIRAS_ERR_IO;
  if (key_file_ok(fd, path, why, whylen)) {
    ssize_t n = read(fd, out->key, FIRAS_MAC_KEY_BYTES);
    if (n == FIRAS_MAC_KEY_BYTES) {
      unsigned char h[32];
      crypto_generichash(h, sizeof h, out->key, FIRAS_MAC_KEY_BYTES, NULL, 0);
      memcpy(out->id, h, FIRAS_MAC_ID_BYTES);
      out->on = 1;
      st = FIRAS_OK;
    } else {
      say(why, whylen, "key file %s: %s", path, n < 0 ? strerror(errno) : "short read");
    }
  }
  close(fd);
  if (st != FIRAS_OK)
    sodium_memzero(out, sizeof *out);
  return st;
}

firas_status_t firas_mac_keygen(const char *path, char *why, size_t whylen)
{
  if (!path)
    return FIRAS_ERR_INVALID_ARG;
  if (sodium_init() < 0) {
    say(why, whylen, "%s: %s", path, "libsodium failed to start");
    return FIRAS_ERR_IO;
  }
  int fd = open(path, O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0600);
  if (fd < 0) {
    say(why, whylen, "%s: %s", path,
        errno == EEXIST ? "exists already (not overwritten)" : strerror(errno));
    return FIRAS_ERR_IO;
  }
  unsigned char k[crypto_auth_KEYBYTES];
  crypto_auth_keygen(k);
  ssize_t n = write(fd, k, sizeof k);
  sodium_memzero(k, sizeof k);
  int bad = n != (ssize_t)sizeof k || fchmod(fd, 0600) != 0;
  if (close(fd) != 0 || bad) {
    say(why, whylen, "%s: %s", path, "writing the key failed");
    unlink(path);
    return FIRAS_ERR_IO;
  }
  return FIRAS_OK;
}

static void tag_of(const firas_mac_key_t *key, const char *channel, const void *buf, int len,
                   unsigned char tag[FIRAS_MAC_TAG_BYTES])
{
  crypto_auth_hmacsha512256_state s;
  crypto_auth_hmacsha512256_init(&s, key->key, FIRAS_MAC_KEY_BYTES);
  crypto_auth_hmacsha512256_update(&s, (const unsigned char *)channel, strlen(channel) + 1);
  crypto_auth_hmacsha512256_update(&s, buf, (unsigned long long)len);
  crypto_auth_hmacsha512256_final(&s, tag);
  sodium_memzero(&s, sizeof s);
}

int firas_mac_sign(const firas_mac_key_t *key, const char *channel, void *buf, int len, int cap)
{
  if (!channel || !buf || len < 0)
    return -1;
  if (!key || !key->on)
    return len;
  if (cap - len < FIRAS_MAC_TRAILER_BYTES)
    return -1;
  unsigned char *t = (unsigned char *)buf + len;
  tag_of(key, channel, buf, len, t + 4 + FIRAS_MAC_ID_BYTES);
  memcpy(t, MAGIC, 4);
  memcpy(t + 4, key->id, FIRAS_MAC_ID_BYTES);
  return len + FIRAS_MAC_TRAILER_BYTES;
}

firas_status_t firas_mac_verify(const firas_mac_key_t *key, const char *channel,
                                const void *buf, int len, int *msg_len, char *why,
                                size_t whylen)
{
  if (!channel || !buf || len < 0 || !msg_len)
    return FIRAS_ERR_INVALID_ARG;
  *msg_len = len;
  if (!key || !key->on)
    return FIRAS_OK;
  if (len < FIRAS_MAC_TRAILER_BYTES) {
    if (why && whylen)
      snprintf(why, whylen, "no MAC (%d bytes, shorter than the %d-byte trailer)", len,
               FIRAS_MAC_TRAILER_BYTES);
    return FIRAS_ERR_SIZE;
  }
  const unsigned char *t = (const unsigned char *)buf + (len - FIRAS_MAC_TRAILER_BYTES);
  if (memcmp(t, MAGIC, 4) != 0) {
    say(why, whylen, "%s%s", "no MAC (no trailer)", "");
    return FIRAS_ERR_SIZE;
  }
  if (memcmp(t + 4, key->id, FIRAS_MAC_ID_BYTES) != 0) {
    say(why, whylen, "%s%s", "MAC of another key", "");
    return FIRAS_ERR_IO;
  }
  unsigned char tag[FIRAS_MAC_TAG_BYTES];
  tag_of(key, channel, buf, len - FIRAS_MAC_TRAILER_BYTES, tag);
  if (sodium_memcmp(tag, t + 4 + FIRAS_MAC_ID_BYTES, FIRAS_MAC_TAG_BYTES) != 0) {
    say(why, whylen, "%s%s", "MAC does not match", "");
    return FIRAS_ERR_IO;
  }
  *msg_len = len - FIRAS_MAC_TRAILER_BYTES;
  return FIRAS_OK;
}

void firas_mac_buf_free(firas_mac_buf_t *b)
{
  if (b) {
    free(b->p);
    *b = (firas_mac_buf_t){0};
  }
}

int firas_mac_buf_reserve(firas_mac_buf_t *b, int len)
{
  if (!b || len < 0)
    return -1;
  const size_t need = (size_t)len + FIRAS_MAC_TRAILER_BYTES;
  if (b->cap < need) {
    unsigned char *p = realloc(b->p, need);
    if (!p)
      return -1;
    b->p = p, b->cap = need;
  }
  return 0;
}

int firas_mac_publish_buf(lcm_t *lcm, const firas_mac_key_t *key, const char *channel,
                          firas_mac_buf_t *b, int len)
{
  if (!lcm || !channel || !b || !b->p || len < 0 || (size_t)len > b->cap)
    return -1;
  const int n = firas_mac_sign(key, channel, b->p, len, (int)b->cap);
  return n < 0 ? -1 : lcm_publish(lcm, channel, b->p, (unsigned)n);
}

int firas_mac_publish(lcm_t *lcm, const firas_mac_key_t *key, const char *channel,
                      const void *buf, int len, firas_mac_buf_t *scratch)
{
  if (!lcm || !channel || !buf || len < 0)
    return -1;
  if (!key || !key->on)
    return lcm_publish(lcm, channel, buf, (unsigned)len);
  if (firas_mac_buf_reserve(scratch, len) != 0)
    return -1;
  memcpy(scratch->p, buf, (size_t)len);
  return firas_mac_publish_buf(lcm, key, channel, scratch, len);
}

void firas_mac_bad_to_drops(void *drops, const char *channel, const char *why)
{
  firas_drop(drops, "%s: %s", channel, why);
}

static void on_signed(const lcm_recv_buf_t *rbuf, const char *channel, void *user)
{
  const firas_mac_sub_t *s = user;
  lcm_recv_buf_t cut = *rbuf;
  int n = 0;
  char why[96];
  if (firas_mac_verify(s->key, channel, rbuf->data, (int)rbuf->data_size, &n, why,
                       sizeof why) != FIRAS_OK) {
    if (s->bad)
      s->bad(s->bad_ctx, channel, why);
    return;
  }
  cut.data_size = (uint32_t)n;
  s->handler(&cut, channel, s->user);
}

firas_status_t firas_mac_subscribe(firas_mac_sub_t *s, lcm_t *lcm, const firas_mac_key_t *key,
                                   const char *channel, lcm_msg_handler_t handler, void *user,
                                   firas_mac_bad_fn bad, void *bad_ctx)
{
  if (!s || !lcm || !channel || !handler)
    return FIRAS_ERR_INVALID_ARG;
  *s = (firas_mac_sub_t){.key = key, .handler = handler, .user = user, .bad = bad,
                         .bad_ctx = bad_ctx};
  s->sub = key && key->on ? lcm_subscribe(lcm, channel, on_signed, s)
                          : lcm_subscribe(lcm, channel, handler, user);
  return s->sub ? FIRAS_OK : FIRAS_ERR_LCM;
}
