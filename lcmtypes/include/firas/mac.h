/**
 * @file mac.h
 * @brief The authenticated mode of the bus (--key FILE): a MAC trailer on
 *        every message a level publishes, checked and cut off before any
 *        decode on receive. docs/security.md says what it protects against.
 *
 * The trailer (FIRAS_MAC_TRAILER_BYTES = 40, after the LCM-encoded bytes):
 *   bytes 0..3   "FMC1" (magic and version)
 *   bytes 4..7   the key's id: the first 4 bytes of BLAKE2b-256(key), so a
 *                message of another key is named as such (it reveals
 *                nothing of the key)
 *   bytes 8..39  crypto_auth (HMAC-SHA-512-256, libsodium) of
 *                channel name, one NUL, the encoded message bytes.
 * The tag covers every byte of the message, so its run id, instance id,
 * tick and task ids (the binding, arm_state_t.lcm / arm_command_t.lcm)
 * cannot be changed without the key; the channel name, so a message cannot
 * be moved to another channel or another run's prefix.
 *
 * Why a trailer and not a field: every reader that has no key (lcm-spy,
 * lcm-logger, firas-logger, firas-summary, firas-render, replay) decodes
 * the message as before, since lcm-gen's decoders, the guards (guard.h)
 * and the fixed decoders (bus.h) ignore bytes after the message; and one
 * place (this file) signs and checks every type, whatever fields it has.
 *
 * Without a key (key NULL or key->on 0) nothing is added or checked: the
 * bytes are exactly those of lcm_publish.
 */
#ifndef FIRAS_MAC_H
#define FIRAS_MAC_H

#include <stddef.h>
#include <stdint.h>

#include <lcm/lcm.h>

#include "firas/bus.h"
#include "firas/status.h"

#ifdef __cplusplus
extern "C" {
#endif

#define FIRAS_MAC_KEY_BYTES 32     /**< crypto_auth_KEYBYTES */
#define FIRAS_MAC_TAG_BYTES 32     /**< crypto_auth_BYTES */
#define FIRAS_MAC_ID_BYTES 4
#define FIRAS_MAC_TRAILER_BYTES (4 + FIRAS_MAC_ID_BYTES + FIRAS_MAC_TAG_BYTES)

/** A loaded key. on 0: no key (every function then passes bytes as is). */
typedef struct {
  int on;
  unsigned char key[FIRAS_MAC_KEY_BYTES];
  unsigned char id[FIRAS_MAC_ID_BYTES];
} firas_mac_key_t;

/**
 * Loads the key file at path into out (out->on = 1). The file must be a
 * regular file (symbolic links followed) of exactly FIRAS_MAC_KEY_BYTES
 * bytes, readable, and neither group- nor world-accessible (mode & 077 == 0,
 * as ssh asks of a private key). Does not allocate.
 * @param why one line on error naming the file and what was expected (never
 *        the key's bytes); may be NULL with whylen 0
 * @return FIRAS_OK; FIRAS_ERR_INVALID_ARG (NULL path or out); FIRAS_ERR_IO
 *         (missing, unreadable, not a regular file, wrong size, too open,
 *         libsodium failed to start). On error out is zeroed.
 */
firas_status_t firas_mac_key_load(const char *path, firas_mac_key_t *out, char *why,
                                  size_t whylen);

/**
 * Writes a new random key (crypto_auth_keygen) to path, created with mode
 * 0600; an existing path is refused (never overwritten).
 * @return FIRAS_OK; FIRAS_ERR_INVALID_ARG (NULL); FIRAS_ERR_IO (why says).
 */
firas_status_t firas_mac_keygen(const char *path, char *why, size_t whylen);

/**
 * Appends the trailer to the len bytes at buf, sent on channel; cap is
 * buf's size. Never allocates.
 * @return the new length (len + FIRAS_MAC_TRAILER_BYTES), len when key is
 *         NULL or off, -1 if an argument is NULL, len < 0 or cap is short.
 */
int firas_mac_sign(const firas_mac_key_t *key, const char *channel, void *buf, int len,
                   int cap);

/**
 * Checks the trailer of the len bytes at buf, received on channel; on
 * FIRAS_OK *msg_len is the message's length without it (len when key is
 * NULL or off). Never allocates; constant time in the tag comparison.
 * @return FIRAS_OK; FIRAS_ERR_INVALID_ARG (NULL arguments, len < 0);
 *         FIRAS_ERR_SIZE "no MAC (N bytes, shorter than the trailer)" or
 *         "no MAC (no trailer)"; FIRAS_ERR_IO "MAC
 *         of another key" or "MAC does not match" (why says which).
 */
firas_status_t firas_mac_verify(const firas_mac_key_t *key, const char *channel,
                                const void *buf, int len, int *msg_len, char *why,
                                size_t whylen);

/** A growing buffer a sender publishes from (zero-initialise; free with
 *  firas_mac_buf_free). It allocates when a message longer than any before
 *  is published (the first of each size: not on a steady tick). */
typedef struct {
  unsigned char *p;
  size_t cap;
} firas_mac_buf_t;
void firas_mac_buf_free(firas_mac_buf_t *b);

/** Room in b for len bytes and a trailer. @return 0; -1 if b is NULL,
 *  len < 0 or memory is short. */
int firas_mac_buf_reserve(firas_mac_buf_t *b, int len);

/**
 * Publishes the len bytes at b->p on channel (room reserved by
 * firas_mac_buf_reserve), signed in place when key is on, else as they are.
 * @return lcm_publish's 0 / -1; -1 also for a NULL argument or len < 0.
 */
int firas_mac_publish_buf(lcm_t *lcm, const firas_mac_key_t *key, const char *channel,
                          firas_mac_buf_t *b, int len);

/**
 * Publishes len bytes at buf on channel, signed when key is on (copied into
 * scratch with the trailer, then firas_mac_publish_buf), else as
 * lcm_publish does.
 * @return lcm_publish's 0 / -1; -1 also if scratch cannot grow.
 */
int firas_mac_publish(lcm_t *lcm, const firas_mac_key_t *key, const char *channel,
                      const void *buf, int len, firas_mac_buf_t *scratch);

/** Publishes an lcm-gen message (type firas_X_t): encoded into buf (a
 *  firas_mac_buf_t *, grown as firas_mac_buf_reserve does), then
 *  firas_mac_publish_buf, signed when key is on. Without a key its bytes
 *  are those firas_X_t_publish sends. rc gets 0 / -1. */
#define FIRAS_MAC_PUBLISH(type, lcm, key, channel, msg, buf, rc)                \
  do {                                                                          \
    int n_ = type##_encoded_size(msg);                                          \
    (rc) = -1;                                                                  \
    if (firas_mac_buf_reserve((buf), n_) == 0 &&                                \
        type##_encode((buf)->p, 0, n_, (msg)) == n_)                            \
      (rc) = firas_mac_publish_buf((lcm), (key), (channel), (buf), n_);         \
  } while (0)

/** What a subscription does with a message whose MAC is refused: count and
 *  log it as the receiver counts any bad message. */
typedef void (*firas_mac_bad_fn)(void *ctx, const char *channel, const char *why);
/** A firas_mac_bad_fn for a receiver whose count is a firas_drop_log_t
 *  (ctx): firas_drop(ctx, "CHANNEL: WHY"). */
void firas_mac_bad_to_drops(void *drops, const char *channel, const char *why);

/** A subscription through the MAC check. Storage the caller owns; it must
 *  live as long as the subscription. */
typedef struct {
  const firas_mac_key_t *key;
  lcm_msg_handler_t handler;
  void *user;
  firas_mac_bad_fn bad;
  void *bad_ctx;
  lcm_subscription_t *sub;
} firas_mac_sub_t;

/**
 * Subscribes handler to channel. Key NULL or off: the handler gets every
 * message as from lcm_subscribe. Key on: a message whose trailer is missing
 * or wrong is handed to bad(bad_ctx, channel, why) (bad NULL: dropped
 * silently) and never to handler; a good one goes to handler without its
 * trailer (rbuf->data_size shortened). Does not allocate beyond
 * lcm_subscribe.
 * @return FIRAS_OK; FIRAS_ERR_INVALID_ARG (NULL s, lcm, channel, handler);
 *         FIRAS_ERR_LCM (lcm_subscribe failed).
 */
firas_status_t firas_mac_subscribe(firas_mac_sub_t *s, lcm_t *lcm, const firas_mac_key_t *key,
                                   const char *channel, lcm_msg_handler_t handler, void *user,
                                   firas_mac_bad_fn bad, void *bad_ctx);

#ifdef __cplusplus
}
#endif
#endif
