/* firas-plant: the ODE arm on the LCM bus (flags, command intake, loops). */
#include <errno.h>
#include <getopt.h>
#include <stdarg.h>
#include <math.h>
#include <poll.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <lcm/lcm.h>
#include <lcm/lcm_coretypes.h>

#include "firas/bus.h"
#include "firas/scenario.h"
#include "firas_arm_command_t.h"
#include "firas_arm_state_t.h"
#include "firas_scenario_msg_t.h"
#include "plant.h"

#define PROG "firas-plant"
#define EXIT_USAGE 2
#define EXIT_UNSTABLE 3
#define WAITING_REPUBLISH_NS 20000000LL /* lockstep: state 0 every 20 ms */
#define SCENARIO_PERIOD_NS 1000000000LL /* SCENARIO every 1 s of wall time */
#define SCENARIO_MAX_BYTES (4 << 20)    /* largest scenario file accepted */

#define DEFAULT_WATCHDOG_S 0.020

static volatile sig_atomic_t g_stop;
static void on_signal(int sig) { (void)sig; g_stop = 1; }

typedef struct {
  const char *scenario;
  int lockstep;
  const char *prefix;
  const char *lcm_url;
  double watchdog_s; /* < 0: from the scenario */
  double duration_s; /* < 0: until a signal */
} options_t;

typedef struct {
  firas_scenario_t sc;
  options_t opt;
  firas_plant_t *plant;
  lcm_t *lcm;
  int n;
  char ch_state[FIRAS_CHANNEL_MAX];
  char ch_cmd[FIRAS_CHANNEL_MAX];
  int64_t dt_ns, watchdog_ns, max_ticks; /* max_ticks < 0: no limit */

  /* Command intake. The latest valid command waits in `pending` until a step
   * takes it; `cmd` is the one being held (zero-order hold). */
  double pending[FIRAS_MAX_JOINTS];
  int64_t pending_tick;
  int have_pending;
  double cmd[FIRAS_MAX_JOINTS];
  int64_t last_applied_tick; /* tick answered by the last applied command */
  int64_t published_tick;    /* tick of the last published state */
  int64_t last_valid_ns;     /* wall time the last valid command arrived */
  int64_t applied, dropped, misses;
  int braking, waiting;

  /* SCENARIO: the file's text, read once; the encoded message, rebuilt
   * (in place, same size) with the current utime before each publication. */
  char ch_scenario[FIRAS_CHANNEL_MAX];
  char *scenario_text;
  uint8_t *scenario_buf;
  int scenario_len;
  int64_t next_scenario_ns;

  /* Outgoing state, preallocated. */
  firas_arm_state_t msg;
  double q[FIRAS_MAX_JOINTS], qd[FIRAS_MAX_JOINTS], tau[FIRAS_MAX_JOINTS];
  uint8_t buf[64 + 3 * 8 * FIRAS_MAX_JOINTS + 64];
} runner_t;

static void usage(FILE *f)
{
  fprintf(f,
          "usage: " PROG " --scenario FILE [options]\n"
          "Simulates the scenario's arm (ODE) among its objects on the LCM "
          "bus: publishes ARM_STATE every step (with link-object contacts\n"
          "and distances), SCENARIO (the file's text) at start and every "
          "second, applies ARM_COMMAND torques.\n"
          "  --scenario FILE    scenario JSON (required)\n"
          "  --lockstep         step only when the command answering the last "
          "state arrives (deterministic)\n"
          "                     default: real time, one step per dt of wall "
          "time, zero-order hold\n"
          "  --prefix P         channel prefix (P + ARM_STATE, P + "
          "ARM_COMMAND, P + SCENARIO)\n"
          "  --lcm-url URL      LCM provider URL (default: $LCM_DEFAULT_URL "
          "or LCM's default)\n"
          "  --watchdog-ms MS   brake after MS ms of wall time without a "
          "valid command (default: scenario sim.watchdog)\n"
          "  --duration S       exit 0 after S seconds of sim time (default: "
          "until SIGINT/SIGTERM)\n"
          "  --help             this text\n"
          "Exit status: 0 done, 2 bad flag or scenario, 3 simulation became "
          "unstable, 1 other runtime error.\n");
}

static int parse_positive(const char *flag, const char *s, double *out)
{
  char *end = NULL;
  errno = 0;
  double v = strtod(s, &end);
  if (errno || end == s || *end != '\0' || !isfinite(v) || v <= 0) {
    fprintf(stderr, PROG ": %s: expected a positive number, got '%s'\n", flag,
            s);
    return -1;
  }
  *out = v;
  return 0;
}

/* 0: run; 1: --help given; -1: error (already reported). */
static int parse_args(int argc, char **argv, options_t *o)
{
  static const struct option longopts[] = {
      {"scenario", required_argument, NULL, 's'},
      {"lockstep", no_argument, NULL, 'l'},
      {"prefix", required_argument, NULL, 'p'},
      {"lcm-url", required_argument, NULL, 'u'},
      {"watchdog-ms", required_argument, NULL, 'w'},
      {"duration", required_argument, NULL, 'd'},
      {"help", no_argument, NULL, 'h'},
      {NULL, 0, NULL, 0}};
  *o = (options_t){.prefix = "", .watchdog_s = -1, .duration_s = -1};
  opterr = 0;
  optind = 1;
  for (;;) {
    int idx = 0;
    int c = getopt_long(argc, argv, ":", longopts, &idx);
    if (c == -1)
      break;
    double v;
    switch (c) {
    case 's': o->scenario = optarg; break;
    case 'l': o->lockstep = 1; break;
    case 'p': o->prefix = optarg; break;
    case 'u': o->lcm_url = optarg; break;
    case 'w':
      if (parse_positive("--watchdog-ms", optarg, &v))
        return -1;
      o->watchdog_s = v * 1e-3;
      break;
    case 'd':
      if (parse_positive("--duration", optarg, &v))
        return -1;
      o->duration_s = v;
      break;
    case 'h': return 1;
    case ':':
      fprintf(stderr, PROG ": option '%s' needs a value (see --help)\n",
              argv[optind - 1]);
      return -1;
    default:
      fprintf(stderr, PROG ": unknown option '%s' (see --help)\n",
              argv[optind - 1]);
      return -1;
    }
  }
  if (optind < argc) {
    fprintf(stderr, PROG ": unexpected argument '%s' (see --help)\n",
            argv[optind]);
    return -1;
  }
  if (!o->scenario) {
    fprintf(stderr, PROG ": --scenario FILE is required (see --help)\n");
    return -1;
  }
  return 0;
}

/* ---- command intake ---------------------------------------------------- */

static void drop(runner_t *r, int64_t tick, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));
static void drop(runner_t *r, int64_t tick, const char *fmt, ...)
{
  r->dropped++;
  if (r->dropped > 10 && r->dropped % 1000 != 0)
    return;
  char why[160];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(why, sizeof why, fmt, ap);
  va_end(ap);
  char tk[32] = "?";
  if (tick != INT64_MIN)
    snprintf(tk, sizeof tk, "%lld", (long long)tick);
  fprintf(stderr,
          PROG ": dropped ARM_COMMAND (tick %s): %s [%lld dropped so far%s]\n",
          tk, why, (long long)r->dropped,
          r->dropped == 10 ? "; now logging every 1000th" : "");
}

/*
 * Decodes in place (the generated decoder mallocs an array sized by the
 * untrusted num_joints): fingerprint, utime, tick, num_joints, tau[], task_id.
 */
static void on_command(const lcm_recv_buf_t *rbuf, const char *channel,
                       void *user)
{
  (void)channel;
  runner_t *r = user;
  const void *b = rbuf->data;
  int len = (int)rbuf->data_size, pos = 0, k;
  int64_t hash, utime, tick = INT64_MIN, task_id; /* MIN: not decoded */
  int32_t nj;
  double tau[FIRAS_MAX_JOINTS] = {0};

#define GET(fn, ptr, cnt)                                                    \
  do {                                                                       \
    k = fn(b, pos, len - pos, ptr, cnt);                                     \
    if (k < 0) {                                                             \
      drop(r, tick, "malformed message (%u bytes, truncated)",               \
           (unsigned)rbuf->data_size);                                       \
      return;                                                                \
    }                                                                        \
    pos += k;                                                                \
  } while (0)

  GET(__int64_t_decode_array, &hash, 1);
  if (hash != __firas_arm_command_t_get_hash()) {
    drop(r, tick, "malformed message (not a firas.arm_command_t)");
    return;
  }
  GET(__int64_t_decode_array, &utime, 1);
  GET(__int64_t_decode_array, &tick, 1);
  GET(__int32_t_decode_array, &nj, 1);
  if (nj != r->n) {
    drop(r, tick, "num_joints %d, expected %d", (int)nj, r->n);
    return;
  }
  k = firas_decode_doubles(b, pos, len, tau, nj);
  if (k < 0) {
    drop(r, tick, "malformed message (%u bytes, truncated)", (unsigned)rbuf->data_size);
    return;
  }
  pos += k;
  GET(__int64_t_decode_array, &task_id, 1);
#undef GET
  (void)utime;
  (void)task_id;
  for (int i = 0; i < r->n; i++)
    if (!isfinite(tau[i])) {
      drop(r, tick, "tau[%d] = %g is not finite", i, tau[i]);
      return;
    }
  if (r->opt.lockstep) {
    if (tick != r->published_tick) {
      drop(r, tick, "%s tick: expected %lld (lockstep)",
           tick < r->published_tick ? "stale" : "future",
           (long long)r->published_tick);
      return;
    }
  } else {
    int64_t floor = r->have_pending ? r->pending_tick : r->last_applied_tick;
    if (tick < floor) {
      drop(r, tick, "stale tick: older than %lld", (long long)floor);
      return;
    }
    if (tick > r->published_tick) {
      drop(r, tick, "future tick: latest state is %lld",
           (long long)r->published_tick);
      return;
    }
  }
  memcpy(r->pending, tau, sizeof(double) * (size_t)r->n);
  r->pending_tick = tick;
  r->have_pending = 1;
  r->last_valid_ns = firas_wall_ns();
}

/* Moves the pending command into the held one. */
static void take_command(runner_t *r)
{
  memcpy(r->cmd, r->pending, sizeof(double) * (size_t)r->n);
  r->last_applied_tick = r->pending_tick;
  r->have_pending = 0;
  r->applied++;
}

/*
 * Handles bus traffic until wall time until_ns, or (stop_on_cmd) until a
 * valid command is pending, or a signal. 0 normally, -1 on an LCM failure.
 */
static int pump(runner_t *r, int64_t until_ns, int stop_on_cmd)
{
  struct pollfd pfd = {.fd = lcm_get_fileno(r->lcm), .events = POLLIN};
  for (;;) {
    if (g_stop || (stop_on_cmd && r->have_pending))
      return 0;
    int64_t rem = until_ns - firas_wall_ns();
    if (rem < 0)
      rem = 0;
    struct timespec ts = {rem / 1000000000LL, rem % 1000000000LL};
    int rc = ppoll(&pfd, 1, &ts, NULL);
    if (rc < 0) {
      if (errno == EINTR)
        continue;
      fprintf(stderr, PROG ": waiting for LCM traffic failed: %s\n",
              strerror(errno));
      return -1;
    }
    if (rc == 0) {
      if (rem == 0)
        return 0;
      continue;
    }
    if (lcm_handle(r->lcm) != 0) {
      fprintf(stderr, PROG ": lcm_handle failed\n");
      return -1;
    }
  }
}

static void sleep_until(int64_t t_ns)
{
  struct timespec ts = {t_ns / 1000000000LL, t_ns % 1000000000LL};
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, NULL) == EINTR &&
         !g_stop) {
  }
}

/* ---- state out ---------------------------------------------------------- */

static int64_t sim_utime(const runner_t *r)
{
  /* llround of the product, not tick * round(dt): exact for any dt that is
   * a whole number of us (1 ms -> 1000 us per tick) and never drifting for
   * the others. */
  return llround((double)firas_plant_tick(r->plant) * r->sc.sim.dt_s * 1e6);
}

/* Encodes the SCENARIO message at utime into buf (NULL: only its length);
 * the buffer is sized once at start, so publishing never allocates. */
static int encode_scenario(runner_t *r, uint8_t *buf, int maxlen, int64_t utime)
{
  firas_scenario_msg_t m = {.utime = utime,
                            .name = r->sc.name,
                            .path = (char *)r->opt.scenario,
                            .json = r->scenario_text};
  if (!buf)
    return firas_scenario_msg_t_encoded_size(&m);
  return firas_scenario_msg_t_encode(buf, 0, maxlen, &m);
}

/* Reads the scenario file (once, at start) and sizes the message buffer. */
static int scenario_setup(runner_t *r)
{
  FILE *f = fopen(r->opt.scenario, "rb");
  if (!f) {
    fprintf(stderr, PROG ": %s: cannot read: %s\n", r->opt.scenario,
            strerror(errno));
    return -1;
  }
  r->scenario_text = malloc(SCENARIO_MAX_BYTES + 1);
  size_t len = r->scenario_text
                   ? fread(r->scenario_text, 1, SCENARIO_MAX_BYTES + 1, f)
                   : 0;
  int bad = !r->scenario_text || ferror(f);
  fclose(f);
  if (bad || len > SCENARIO_MAX_BYTES) {
    fprintf(stderr, PROG ": %s: %s\n", r->opt.scenario,
            bad ? "cannot read" : "larger than 4 MiB");
    return -1;
  }
  if (memchr(r->scenario_text, '\0', len)) {
    fprintf(stderr, PROG ": %s: contains a NUL byte: not a JSON text\n",
            r->opt.scenario);
    return -1;
  }
  r->scenario_text[len] = '\0';
  r->scenario_len = encode_scenario(r, NULL, 0, 0);
  r->scenario_buf = malloc((size_t)r->scenario_len);
  if (!r->scenario_buf) {
    fprintf(stderr, PROG ": out of memory\n");
    return -1;
  }
  return 0;
}

/* Publishes SCENARIO now and schedules the next one a second later. */
static int publish_scenario(runner_t *r)
{
  int len = encode_scenario(r, r->scenario_buf, r->scenario_len, sim_utime(r));
  if (len != r->scenario_len ||
      lcm_publish(r->lcm, r->ch_scenario, r->scenario_buf, (unsigned)len) != 0) {
    fprintf(stderr, PROG ": publishing %s failed\n", r->ch_scenario);
    return -1;
  }
  r->next_scenario_ns = firas_wall_ns() + SCENARIO_PERIOD_NS;
  return 0;
}

static int publish(runner_t *r)
{
  firas_arm_state_t *m = &r->msg;
  int64_t tick = firas_plant_tick(r->plant);
  if (firas_wall_ns() >= r->next_scenario_ns && publish_scenario(r))
    return -1;
  firas_plant_state(r->plant, r->q, r->qd, r->tau);
  m->tick = tick;
  m->utime = sim_utime(r);
  m->faults = (r->braking ? FIRAS_ARM_STATE_T_FAULT_WATCHDOG : 0) |
              (r->waiting ? FIRAS_ARM_STATE_T_FAULT_WAITING : 0);
  m->commands_applied = r->applied;
  m->commands_dropped = r->dropped;
  m->deadline_misses = r->misses;
  firas_plant_truth_t gt;
  firas_plant_ground_truth(r->plant, &gt);
  m->num_contacts = gt.num_contacts;
  m->max_penetration = gt.max_penetration;
  m->min_distance = gt.min_distance;
  m->closest_link = gt.closest_link;
  m->closest_object = gt.closest_object;
  int len = firas_arm_state_t_encode(r->buf, 0, (int)sizeof r->buf, m);
  if (len < 0 || lcm_publish(r->lcm, r->ch_state, r->buf, (unsigned)len) != 0) {
    fprintf(stderr, PROG ": publishing %s failed\n", r->ch_state);
    return -1;
  }
  r->published_tick = tick;
  return 0;
}

static void set_braking(runner_t *r, int on, const char *why)
{
  if (on == r->braking)
    return;
  r->braking = on;
  long long t = (long long)firas_plant_tick(r->plant);
  if (on)
    fprintf(stderr, PROG ": watchdog: %s: braking at tick %lld\n", why, t);
  else
    fprintf(stderr, PROG ": watchdog: valid command received: control "
                    "resumed at tick %lld\n", t);
}

#define STEP_DONE (-1)
/* One step, then publish. 0: go on; STEP_DONE: --duration reached; else an
 * exit code (EXIT_UNSTABLE: nothing was published for the bad state). */
static int step_publish(runner_t *r)
{
  char err[FIRAS_ERR_LEN];
  firas_status_t st =
      firas_plant_step(r->plant, r->cmd, r->braking, err, sizeof err);
  if (st != FIRAS_OK) {
    fprintf(stderr, PROG ": %s\n", err);
    return st == FIRAS_ERR_UNSTABLE ? EXIT_UNSTABLE : 1;
  }
  if (publish(r))
    return 1;
  if (r->max_ticks >= 0 && firas_plant_tick(r->plant) >= r->max_ticks)
    return STEP_DONE;
  return 0;
}

/* ---- loops -------------------------------------------------------------- */

static int run_lockstep(runner_t *r)
{
  r->waiting = 1;
  if (publish(r))
    return 1;
  /* Not a single step before the first command: keep offering state 0. */
  while (!g_stop && !r->have_pending) {
    if (pump(r, firas_wall_ns() + WAITING_REPUBLISH_NS, 1))
      return 1;
    if (!r->have_pending && !g_stop && publish(r))
      return 1;
  }
  r->waiting = 0;
  int64_t deadline = 0;
  while (!g_stop) {
    if (!r->braking) {
      if (pump(r, r->last_valid_ns + r->watchdog_ns, 1))
        return 1;
      if (g_stop)
        break;
      if (!r->have_pending) {
        set_braking(r, 1, "no valid command");
        deadline = firas_wall_ns();
      }
    }
    if (r->braking) {
      /* Braked: wall-clock steps, still accepting the answer to the last
       * published state (which resumes lockstep at once). */
      deadline += r->dt_ns;
      if (pump(r, deadline, 1))
        return 1;
      if (g_stop)
        break;
      if (r->have_pending)
        set_braking(r, 0, NULL);
      else
        sleep_until(deadline);
    }
    if (r->have_pending)
      take_command(r);
    int rc = step_publish(r);
    if (rc)
      return rc == STEP_DONE ? 0 : rc;
  }
  return 0;
}

static int run_realtime(runner_t *r)
{
  /* A real arm powers up with its brakes on: hold until the first command,
   * flagged WATCHDOG (braked) | WAITING (no first command yet), so that a
   * consumer can tell start-up from a controller that went silent. */
  r->braking = 1;
  r->waiting = 1;
  fprintf(stderr, PROG ": watchdog: no command yet: braking\n");
  if (publish(r))
    return 1;
  int64_t deadline = firas_wall_ns();
  while (!g_stop) {
    deadline += r->dt_ns;
    if (pump(r, deadline, 0))
      return 1;
    sleep_until(deadline);
    if (g_stop)
      break;
    int64_t now = firas_wall_ns();
    if (now - deadline > r->dt_ns) {
      r->misses++;
      deadline = now; /* re-anchor rather than burst to catch up */
    }
    if (r->have_pending) {
      take_command(r);
      r->waiting = 0;
      set_braking(r, 0, NULL);
    } else if (!r->braking && now - r->last_valid_ns > r->watchdog_ns) {
      set_braking(r, 1, "no valid command");
    }
    int rc = step_publish(r);
    if (rc)
      return rc == STEP_DONE ? 0 : rc;
  }
  return 0;
}

int main(int argc, char **argv)
{
  static runner_t r; /* large: keep it off the stack */
  int rc = parse_args(argc, argv, &r.opt);
  if (rc == 1) {
    usage(stdout);
    return 0;
  }
  if (rc < 0)
    return EXIT_USAGE;

  char err[FIRAS_ERR_LEN];
  if (firas_scenario_load(r.opt.scenario, &r.sc, err, sizeof err) != FIRAS_OK) {
    fprintf(stderr, PROG ": %s\n", err);
    return EXIT_USAGE;
  }
  r.n = r.sc.num_joints;
  if (scenario_setup(&r))
    return EXIT_USAGE;
  if (firas_channel_name(r.ch_state, sizeof r.ch_state, r.opt.prefix,
                         FIRAS_CH_ARM_STATE) ||
      firas_channel_name(r.ch_cmd, sizeof r.ch_cmd, r.opt.prefix,
                         FIRAS_CH_ARM_COMMAND) ||
      firas_channel_name(r.ch_scenario, sizeof r.ch_scenario, r.opt.prefix,
                         FIRAS_CH_SCENARIO)) {
    fprintf(stderr, PROG ": --prefix: too long (channel names are at most %d "
                         "characters)\n", FIRAS_CHANNEL_MAX - 1);
    return EXIT_USAGE;
  }
  double wd = r.opt.watchdog_s > 0 ? r.opt.watchdog_s
              : r.sc.sim.watchdog_s > 0 ? r.sc.sim.watchdog_s
                                        : DEFAULT_WATCHDOG_S;
  r.watchdog_ns = llround(wd * 1e9);
  r.dt_ns = llround(r.sc.sim.dt_s * 1e9);
  r.max_ticks = r.opt.duration_s > 0
                    ? (int64_t)ceil(r.opt.duration_s / r.sc.sim.dt_s - 1e-9)
                    : -1;

  firas_status_t pst = firas_plant_create(&r.sc, &r.plant, err, sizeof err);
  if (pst != FIRAS_OK) {
    fprintf(stderr, PROG ": %s\n", err);
    /* Geometry the user wrote (an object ODE or the world model refuses)
     * is a scenario error. */
    return pst == FIRAS_ERR_INVALID_ARG ? EXIT_USAGE : 1;
  }
  r.lcm = lcm_create(r.opt.lcm_url);
  if (!r.lcm) {
    fprintf(stderr, PROG ": cannot create LCM (url %s)\n",
            r.opt.lcm_url ? r.opt.lcm_url : "default");
    firas_plant_destroy(r.plant);
    return 1;
  }
  r.msg.num_joints = r.n;
  r.msg.q = r.q;
  r.msg.qd = r.qd;
  r.msg.tau = r.tau;
  r.last_applied_tick = -1;
  r.published_tick = -1;
  r.last_valid_ns = firas_wall_ns();
  lcm_subscription_t *sub = lcm_subscribe(r.lcm, r.ch_cmd, on_command, &r);

  struct sigaction sa;
  memset(&sa, 0, sizeof sa);
  sa.sa_handler = on_signal; /* no SA_RESTART: waits return on a signal */
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, NULL);
  sigaction(SIGTERM, &sa, NULL);

  fprintf(stderr, PROG ": %s, %d joints, dt %g s, %s, watchdog %g ms, %s -> %s\n",
          r.sc.name, r.n, r.sc.sim.dt_s, r.opt.lockstep ? "lockstep" : "real time",
          wd * 1e3, r.ch_cmd, r.ch_state);
  rc = r.opt.lockstep ? run_lockstep(&r) : run_realtime(&r);
  if (rc == 0)
    fprintf(stderr,
            PROG ": stopped at tick %lld: %lld commands applied, %lld dropped, "
                 "%lld deadline misses\n",
            (long long)firas_plant_tick(r.plant), (long long)r.applied,
            (long long)r.dropped, (long long)r.misses);
  if (rc == 0) {
    firas_plant_costs_t pc;
    firas_plant_costs(r.plant, &pc);
    if (r.sc.num_objects > 0 && pc.measures > 0)
      fprintf(stderr,
              PROG ": ground truth per step: collision %.2f us, min_distance "
                   "%.2f us (worst %.2f us wall), %.1f distance evaluations "
                   "(at most %lld)\n",
              pc.collide_s / (double)pc.measures * 1e6,
              pc.distance_s / (double)pc.measures * 1e6,
              pc.distance_max_s * 1e6,
              (double)pc.distance_evals / (double)pc.measures,
              (long long)pc.distance_evals_max);
  }
  lcm_unsubscribe(r.lcm, sub);
  lcm_destroy(r.lcm);
  firas_plant_destroy(r.plant);
  free(r.scenario_text);
  free(r.scenario_buf);
  return rc;
}
