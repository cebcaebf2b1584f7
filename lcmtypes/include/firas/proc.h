/**
 * @file proc.h
 * @brief The process skeleton every level and tool of the bus shares:
 *        flags, signals, the LCM loop, exit codes.
 *
 * A main declares its flags in a table, calls firas_proc_parse(), sets the
 * signals, and runs its node; the skeleton owns everything a process does
 * the same way as every other:
 *
 *   - common flags: --scenario FILE, --package-path DIRS (with --scenario:
 *     prepended to $FIRAS_PACKAGE_PATH, docs/urdf.md), --prefix P,
 *     --lcm-url URL (each only
 *     where the program takes it), --help, --version ("firas X.Y", the
 *     CMake project version); --flag=value and --flag value both work;
 *   - one-line errors "PROGRAM: ..." on stderr, then exit status 2;
 *   - SIGINT / SIGTERM set a stop flag (no SA_RESTART, so a wait returns);
 *   - the LCM loop with a timeout that ends on the flag;
 *   - (the rate-limited log of dropped messages is the bus library's,
 *     firas_drop() in firas/bus.h, so that a level's node uses it without
 *     linking this skeleton);
 *   - exit codes from firas_status_t: 0 ok, 1 failed, 2 bad input, 3 fault;
 *   - real-time hygiene (firas_proc_realtime): --rt-priority N, --cpu N,
 *     mlockall, SCHED_FIFO, the affinity, and the process's stderr lines
 *     written off the tick by a thread of normal priority.
 *
 * Nothing here allocates, but firas_proc_realtime (once, at start). The stop flag is process-global (one per
 * process, set from a signal handler): that is why this is a library of
 * its own (firas_proc), not part of the message library firas_lcmtypes that
 * tests and tools link without being processes of the bus.
 */
#ifndef FIRAS_PROC_H
#define FIRAS_PROC_H

#include <stdint.h>
#include <stdio.h>

#include <lcm/lcm.h>

#include "firas/bus.h"
#include "firas/mac.h"
#include "firas/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Kinds of a program's own flags. */
typedef enum {
  FIRAS_FLAG_STRING, /**< out: const char ** (points into argv) */
  FIRAS_FLAG_INT,    /**< out: long *, base 10, within [min, max] */
  FIRAS_FLAG_DOUBLE, /**< out: double *, finite, within [min, max]
                          (> min when min_exclusive) */
  FIRAS_FLAG_SWITCH  /**< out: int *, set to value; takes no argument */
} firas_flag_kind_t;

/** One of a program's own flags (a table ends with name NULL). */
typedef struct {
  const char *name;       /**< long name without "--", e.g. "watchdog-ms" */
  firas_flag_kind_t kind;
  void *out;              /**< where the value goes (see the kinds) */
  double min, max;        /**< INT and DOUBLE: the accepted range (give
                               both; HUGE_VAL or LONG_MAX for none) */
  int min_exclusive;      /**< DOUBLE: 1 if the value must be > min */
  const char *expected;   /**< INT and DOUBLE: what the error says after
                               "expected ", e.g. "a positive number" */
  int value;              /**< SWITCH: the value stored */
} firas_flag_t;

/** Common flags a program takes (firas_proc_spec_t.common). */
enum {
  FIRAS_PROC_SCENARIO = 1u,          /**< --scenario FILE */
  FIRAS_PROC_SCENARIO_REQUIRED = 3u, /**< --scenario FILE, required */
  FIRAS_PROC_PREFIX = 4u,            /**< --prefix P */
  FIRAS_PROC_LCM_URL = 8u,           /**< --lcm-url URL */
  FIRAS_PROC_BUS = 12u,              /**< --prefix and --lcm-url */
  FIRAS_PROC_REALTIME = 16u,         /**< --rt-priority N, --cpu N */
  FIRAS_PROC_PACKAGE_PATH = 32u,     /**< --package-path DIRS (implied by
                                          FIRAS_PROC_SCENARIO): prepended to
                                          $FIRAS_PACKAGE_PATH (docs/urdf.md) */
  FIRAS_PROC_KEY = 64u               /**< --key FILE: the authenticated mode
                                          (firas/mac.h, docs/security.md);
                                          the file is loaded and checked by
                                          the parse (a bad one: exit 2) */
};

/** The --help line of --key, for a usage text. */
#define FIRAS_PROC_KEY_USAGE                                                 \
  "  --key FILE         authenticated mode: every message signed and\n"      \
  "                     checked with the key in FILE (docs/security.md)\n"

/** --rt-priority when not given: SCHED_FIFO 40, below the kernel's
 *  threaded interrupt handlers (50) that carry the bus's traffic. */
#define FIRAS_PROC_RT_PRIORITY_DEFAULT 40

/** The --help line of --package-path, for a usage text. */
#define FIRAS_PROC_PACKAGE_PATH_USAGE                                        \
  "  --package-path DIRS  where a URDF's package://NAME is found: DIR/NAME\n" \
  "                     for each DIR of DIRS (colon-separated), before\n"    \
  "                     $FIRAS_PACKAGE_PATH (docs/urdf.md)\n"

/** The --help lines of FIRAS_PROC_REALTIME's flags, for a usage text. */
#define FIRAS_PROC_REALTIME_USAGE                                            \
  "  --rt-priority N    real time: mlockall, SCHED_FIFO priority N (1..99,\n" \
  "                     default 40), stderr written off the tick; 0: none\n" \
  "                     of it; what is not permitted: one warning line\n"    \
  "  --cpu N            real time: run on CPU N only (default: any)\n"

/** What a program is: its name, --help text, flags, arguments. */
typedef struct {
  const char *program;        /**< "firas-plant": starts every line */
  const char *usage;          /**< --help text, printed as is to stdout */
  unsigned common;            /**< FIRAS_PROC_* bits */
  const firas_flag_t *flags;  /**< own flags, ended by name NULL; may be NULL */
  int min_args, max_args;     /**< positional arguments accepted */
  const char *args_name;      /**< named when too few, e.g. "FILE" */
} firas_proc_spec_t;

/** A parsed command line. Strings point into argv (not owned). */
typedef struct {
  const char *program;  /**< spec->program */
  const char *scenario; /**< --scenario, NULL if not given */
  const char *prefix;   /**< --prefix, "" if not given */
  const char *lcm_url;  /**< --lcm-url, NULL: LCM's default */
  firas_channels_t ch;  /**< every channel of the run, from prefix */
  char **args;          /**< the positional arguments */
  int num_args;
  int exit_now;         /**< 1: --help or --version was printed: exit 0 */
  long rt_priority;     /**< --rt-priority (0..99; 0: off), else
                             FIRAS_PROC_RT_PRIORITY_DEFAULT */
  long cpu;             /**< --cpu, -1 if not given */
  const char *key_path; /**< --key, NULL if not given */
  firas_mac_key_t key;  /**< the key loaded from key_path (key.on 0: none) */
} firas_proc_t;

/**
 * Parses argv against spec into out (own flags into their out pointers,
 * which keep their defaults when a flag is not given). Prints --help or
 * --version to stdout (then out->exit_now = 1), or one error line to
 * stderr: "PROGRAM: unknown option '--x' (see --help)", "option '--x'
 * needs a value", "--flag: expected EXPECTED, got 'V'", "unexpected
 * argument 'A'", "--scenario FILE is required", "--prefix: too long".
 * Uses getopt_long (resets optind). Does not allocate.
 * @return FIRAS_OK; FIRAS_ERR_INVALID_ARG after an error line (or NULL
 *         arguments, or a table of more than 30 flags).
 */
firas_status_t firas_proc_parse(const firas_proc_spec_t *spec, int argc,
                                char **argv, firas_proc_t *out);

/**
 * firas_proc_parse(), then, when sc is non-NULL and --scenario was given,
 * loads it into sc (firas_scenario_load; on failure one line "PROGRAM:
 * <the loader's line>" on stderr). The start of every main:
 *     if ((st = firas_proc_start(...)) != FIRAS_OK || p.exit_now)
 *       return firas_proc_exit_code(st);
 * Allocates only inside the loader (freed before it returns).
 * @return FIRAS_OK (also after --help / --version: out->exit_now is 1);
 *         FIRAS_ERR_INVALID_ARG (a flag, see firas_proc_parse) or the
 *         loader's status (FIRAS_ERR_IO, FIRAS_ERR_SCENARIO, ...).
 */
firas_status_t firas_proc_start(const firas_proc_spec_t *spec, int argc,
                                char **argv, firas_proc_t *out,
                                firas_scenario_t *sc);

/** Flags for firas_proc_signals(). */
enum { FIRAS_PROC_IGNORE_SIGPIPE = 1 };

/**
 * SIGINT and SIGTERM set the stop flag (no SA_RESTART: a blocking wait
 * returns EINTR); with FIRAS_PROC_IGNORE_SIGPIPE, SIGPIPE is ignored (a
 * closed pipe on stdout is then a write error, not death).
 * With $FIRAS_LAUNCHER_PID set (a pid, by tools/run_processes.sh), the
 * process dies with its launcher: PR_SET_PDEATHSIG gives it SIGTERM when
 * its parent exits, and a parent other than that pid (the launcher died
 * before) sets the stop flag at once. Unset: no link to the parent.
 */
void firas_proc_signals(unsigned flags);
/**
 * Real-time hygiene for the calling thread, from p's --rt-priority and
 * --cpu (FIRAS_PROC_REALTIME), in this order:
 *   - rt_priority > 0: glibc's malloc keeps what is freed (no trim, no
 *     mmap: memory once touched stays mapped), mlockall(MCL_CURRENT |
 *     MCL_FUTURE), 256 KiB of stack touched; the timer slack set to 1 ns;
 *     stderr replaced by a stream into a 64 KiB ring (preallocated) that a
 *     thread of normal priority (SCHED_OTHER, started here) writes to file
 *     descriptor 2 every 10 ms and at exit (atexit): an fprintf(stderr) on
 *     a tick formats into memory and never waits on the file. Whole writes
 *     that do not fit are dropped and counted ("PROGRAM: log: N bytes
 *     lost"). Lines still in the ring when the process is killed (SIGKILL)
 *     are lost. FILE pointers taken before the call still write directly:
 *     call it before a node copies stderr;
 *   - cpu >= 0: sched_setaffinity to that CPU;
 *   - rt_priority > 0: SCHED_FIFO at that priority.
 * Affinity and policy are the calling thread's (and those of the threads it
 * creates afterwards, which inherit them: a thread that must not run at
 * that priority, e.g. one that prepares tasks, calls
 * firas_proc_thread_normal() first). What is refused (not root, no
 * CAP_IPC_LOCK / CAP_SYS_NICE, RLIMIT_MEMLOCK, no such CPU) is named in ONE
 * line "PROGRAM: warning: real time: ...; going on without it" on stderr;
 * the process goes on. rt_priority 0 and cpu -1: does nothing. Allocates
 * (the stream, the thread) once; call it once per process, at start.
 * @return FIRAS_OK (all asked applied, or nothing asked); FIRAS_ERR_IO
 *         after the warning line (the caller goes on: never a failure);
 *         FIRAS_ERR_INVALID_ARG if p is NULL.
 */
firas_status_t firas_proc_realtime(const firas_proc_t *p);

/** The calling thread back to SCHED_OTHER (priority 0); its CPU affinity
 *  is kept. Does not allocate. @return FIRAS_OK or FIRAS_ERR_INVALID_ARG
 *  (refused by the system). */
firas_status_t firas_proc_thread_normal(void);

/** 1 once a signal (or firas_proc_stop) asked the process to stop. */
int firas_proc_stopping(void);
/** Sets the stop flag, as a signal does (async-signal-safe). */
void firas_proc_stop(void);

/**
 * Creates the LCM instance at p->lcm_url; on failure prints "PROGRAM:
 * cannot open LCM (URL)". lcm_create allocates; release with lcm_destroy.
 * @return FIRAS_OK (*out set) or FIRAS_ERR_LCM (*out NULL).
 */
firas_status_t firas_proc_lcm(const firas_proc_t *p, lcm_t **out);

/**
 * Waits up to timeout_ms for traffic and dispatches it (lcm_handle_timeout).
 * A failure while stopping (a signal interrupted the wait) is not one.
 * @param handled set to 1 if a message was dispatched, else 0 (may be NULL)
 * @return FIRAS_OK, or FIRAS_ERR_LCM after "PROGRAM: LCM failed" on stderr.
 */
firas_status_t firas_proc_handle(const firas_proc_t *p, lcm_t *lcm,
                                 int timeout_ms, int *handled);

/** firas_proc_handle every 100 ms until the stop flag is set.
 *  @return FIRAS_OK (stopped) or FIRAS_ERR_LCM. */
firas_status_t firas_proc_spin(const firas_proc_t *p, lcm_t *lcm);

/**
 * The exit status for a status: FIRAS_OK 0; bad input (a flag or file the
 * user gave: FIRAS_ERR_INVALID_ARG, FIRAS_ERR_SCENARIO, FIRAS_ERR_IO) 2;
 * a fault of the system run (FIRAS_ERR_UNSTABLE) 3; anything else 1.
 */
int firas_proc_exit_code(firas_status_t st);

#ifdef __cplusplus
}
#endif
#endif
