/* firas-keygen: a key file for the authenticated mode (--key FILE,
 * firas/mac.h, docs/security.md), or the check of one. */
#include <stdio.h>

#include "firas/mac.h"
#include "firas/proc.h"

#define PROG "firas-keygen"

static const char usage[] =
    "usage: " PROG " [--check] FILE\n"
    "Writes a new random key (libsodium's crypto_auth_keygen, 32 bytes) to FILE,\n"
    "created with mode 0600 (an existing FILE is never overwritten). Give the\n"
    "same file to every process of a run (--key FILE; ./firas run --key FILE).\n"
    "  --check    only check FILE as the processes do (a regular file of 32\n"
    "             bytes, not group/world-accessible)\n"
    "  --help     this text\n"
    "  --version  the firas version\n"
    "Exit status: 0 done, 2 a bad command line or file.\n";

int main(int argc, char **argv)
{
  int check = 0;
  const firas_flag_t flags[] = {
      {.name = "check", .kind = FIRAS_FLAG_SWITCH, .out = &check, .value = 1}, {0}};
  const firas_proc_spec_t spec = {.program = PROG, .usage = usage, .flags = flags,
                                  .min_args = 1, .max_args = 1, .args_name = "FILE"};
  firas_proc_t p;
  firas_status_t st = firas_proc_parse(&spec, argc, argv, &p);
  if (st != FIRAS_OK || p.exit_now)
    return firas_proc_exit_code(st);
  char why[512];
  firas_mac_key_t k;
  st = check ? firas_mac_key_load(p.args[0], &k, why, sizeof why)
             : firas_mac_keygen(p.args[0], why, sizeof why);
  if (st != FIRAS_OK) {
    fprintf(stderr, PROG ": %s\n", why);
    return 2;
  }
  if (!check)
    fprintf(stderr, PROG ": %s: a new key (mode 0600)\n", p.args[0]);
  return 0;
}
