#!/usr/bin/env bash
# The benchmark (./firas bench): every figure of issue 11 and its reference
# from the same run, on a private bus (run through tools/netns.sh; --help
# and --markdown's table need no bus). See usage below.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)

usage() {
  cat <<'USAGE'
usage: tools/bench.sh [--quick] [--realtime-seconds S] [--load-other-core]
                      [--markdown FILE [--runs N]] BUILD
       (./firas bench [the same options]: builds, then runs this on a private bus)

Measures on this machine, as loaded now, and prints one line per figure; a
ratio is always of two figures measured in the same run, back to back:

  machine: CORES, CPU model, kernel, load average (1, 5, 15 min) at the start
  options: what this run measured with
Per scenario (theta4, rotheta2, ram):
  tick NAME: the execution tick (firas_control_step, no obstacles) at random
      states: median and 99th percentile, ns
  kdl NAME KERNEL: model/ against Orocos KDL on the same arm (the chain
      tests/model checks model/ against), ns per call from joint values,
      and firas/KDL (< 1: firas is faster): every link frame (fk), the tool
      Jacobian, every link Jacobian (KDL: one solver call per link), the
      gravity torques, the mass matrix
  lockstep NAME: plant + execution + strategic + decision in lockstep (the plant steps when
      the command for its last state arrives): ARM_STATE ticks/s, the mean
      of 5 rounds (2 with --quick); a bare LCM ping-pong between two
      processes (an ARM_STATE-sized message each way) in the same rounds,
      while the run's processes are stopped (SIGSTOP) and on a port of its
      own: the mean, the least and the most; lockstep / ping-pong (1 would
      be a loop as fast as the bus's round trip; goal >= 0.8); the CPU time
      (user + system, from /proc) each of the four processes used per tick
      over the rounds: where a tick's time goes ("ended": the process
      ended within them, as decision does after the mission). The ticks
      are counted from two ARM_STATEs a window apart, off the bus in
      between, and the pong process runs only during the pings: every
      process on a bus wakes for every message of it, a watcher too
  lockstep-pair theta4: the same with plant and execution alone
      (firas-bench tasks stands in for strategic: the scenario's first op,
      sent every 500 ms for 2 s, before the rounds): the control loop's own
      rate, without the upper levels on the bus
  lockstep-one-cpu theta4: the four again, plant and execution with --cpu 0
      (./firas run --cpu 0), and the ping-pong's two processes on CPU 0 as
      well: a loop that never waits for an idle CPU to wake (on a VM, waking
      an idle vCPU is the round trip's largest part)
  realtime NAME: the plant on the wall clock: its deadline misses over the
      window, of how many ticks, with the other core idle or loaded
  realtime-floor: the machine's own floor under those misses: a loop that
      only sleeps to a 1 kHz deadline with the plant's real-time set-up
      (SCHED_FIFO 40, mlockall), same window and load, a miss counted as
      the plant counts one (woken a period late), and its worst lateness
      (a virtual machine's pauses show here, whatever firas does)
  realtime-beside ram: plant and execution on CPU 0 (--cpu 0) and that
      loop on CPU 0 too, in the same window, the other core as for the
      realtime lines: the plant's misses beside the floor's of the very
      seconds and CPU it ran in (the floor swings from one minute and one
      vCPU to the next: a window apart says less)
  realtime-tasks ram: the same for plant and execution alone while
      firas-bench tasks, the only sender, publishes an EXEC_TASK of 10
      objects every 100 ms (the scenario's first op, its objects padded by
      costly shapes beyond every influence); how many were sent, and how
      many execution ran (distinct task ids in its EXEC_STATUS): a task's
      set-up must never delay a tick (goal: 0 misses)
Among obstacles (ram):
  field ram: the tick among 10 primitives x 30 PSPs and the bare tick, in
      alternating batches over the same states: median, p99, p99/median;
      the bare median and p99; field/bare median; each batch is timed 3
      times and this line gives the first pass (wall time, preemption and
      the other processes' load included)
  field-least ram: the same figures, each state's time the least of its 3
      passes: the tick's own cost, a preempted pass left out (issue 11's
      goal is judged on this line: field/bare median <= 2, p99/median <= 3)
  field-random ram, field-random-least ram: the same two lines among 10
      random primitives of the six types (box, cylinder, cone, sphere,
      ellipsoid, superquadric; 3-15 cm, random orientations, 0.3-1 m from
      the base: a user's clutter within reach) with the shipped clutter
      scenario's influence, 0.1 m; the same seed every run. The line above
      keeps its fixed ring of five types with a 0.6 m influence (most PSPs
      inside most objects' influence), for comparison with earlier runs
  setup ram: firas_control_set_field for that field (what a task with
      objects costs the thread that applies it), ns, and per primitive
  distance SHAPE: the exact distance from a point walking 1 mm per call to
      an ellipsoid or a superquadric: cold (firas_primitive_distance) and
      warm started from the last call's closest point
      (firas_primitive_distance_warm), median and p99 ns per call, and the
      share of calls the warm start certified (goal: warm <= 1 us)
The active set against the whole field (obstacle, ram_obstacles,
theta4_enclosure, clutter, trap, wall; --quick: obstacle, clutter):
  activeset NAME: the scenario run end to end (./firas run --no-render, its
      own prefix on this bus), then its logged ticks replayed through
      firas_control_step twice (firas-bench activeset): with the field of
      the EXEC_TASK each ARM_COMMAND names (the objects and PSPs the
      strategic level chose) and with the scenario's whole field, same
      goal and gains; each tick's time the least of 3 passes. Ticks, tasks,
      ticks skipped (task not in the log); per field the objects x PSPs
      (mean over the ticks), median and p99 us; full/active of the median
      and of the p99; the largest torque difference between the active
      replay and the logged ARM_COMMAND (0: the replay is the run's law;
      MISMATCH above 1e-6 N.m), and the same for the whole field's (small:
      what the active set leaves out exerts no force)
  render WxH: firas-render --bench: frames/s and the PNG share
  load after: the load average at the end

Options:
  --quick               a short run (fewer ticks and calls, 0.3 s windows,
                        1 s of real time, 5 frames): checks the lines, not
                        the figures (tests/tools/test_bench_format.sh)
  --realtime-seconds S  the real-time window per scenario (default 10)
  --load-other-core     during the real-time windows, a busy loop pinned to
                        the last CPU (taskset), always killed after
  --markdown FILE       run the bench N times (default 3), print each run,
                        and write FILE: the machine, the table of issue 11
                        (figure | now | goal) with each figure's range over
                        the runs, KDL's table, every run's lines
  --runs N              the number of runs for --markdown
  --help                this text (runs nothing)
USAGE
}

quick=0 rt_seconds="" load_core=0 markdown="" runs=3 build=""
while [ $# -gt 0 ]; do
  case $1 in
    -h|--help) usage; exit 0 ;;
    --quick) quick=1 ;;
    --realtime-seconds) rt_seconds=${2:?--realtime-seconds needs S}; shift ;;
    --load-other-core) load_core=1 ;;
    --markdown) markdown=${2:?--markdown needs FILE}; shift ;;
    --runs) runs=${2:?--runs needs N}; shift ;;
    -*) echo "bench.sh: unknown option '$1' (see --help)" >&2; exit 2 ;;
    *) [ -z "$build" ] || { echo "bench.sh: unexpected argument '$1'" >&2; exit 2; }
       build=$1 ;;
  esac
  shift
done
[ -n "$build" ] || { echo "bench.sh: BUILD folder missing (see --help)" >&2; exit 2; }
[ -n "$rt_seconds" ] || { rt_seconds=10; [ "$quick" = 0 ] || rt_seconds=1; }
[[ $rt_seconds =~ ^[0-9]+([.][0-9]+)?$ ]] || { echo "bench.sh: --realtime-seconds: expected seconds" >&2; exit 2; }
[[ $runs =~ ^[1-9][0-9]*$ ]] || { echo "bench.sh: --runs: expected a positive count" >&2; exit 2; }
bin=$build/bin
scenarios=(theta4 rotheta2 ram)
active_scenarios=(obstacle ram_obstacles theta4_enclosure clutter trap wall)
[ "$quick" = 0 ] || active_scenarios=(obstacle clutter)

# The sizes of a run.
if [ "$quick" = 1 ]; then
  ticks=2000 field_ticks=500 calls=5000 ping_s=0.3 lock_s=0.3 lock_rounds=2 frames=5
else
  ticks=20000 field_ticks=5000 calls=100000 ping_s=1 lock_s=1 lock_rounds=5 frames=90
fi

# A run's processes (plant, execution, strategic, decision), their arguments and stop order.
source "$root/tools/run_processes.sh"
RUN_BIN=$bin RUN_WALL_TIMEOUT=$(awk -v s="$rt_seconds" 'BEGIN { print int(s) + 20 }')
PONG="" BUSY="" TASKS="" FLOOR=""
cleanup() {
  run_kill_all
  local pid
  for pid in $PONG $BUSY $TASKS $FLOOR; do kill -KILL "$pid" 2>/dev/null || true; done
  PONG="" BUSY="" TASKS="" FLOOR=""
}
trap cleanup EXIT
trap 'exit 130' INT TERM

ratio() { awk -v a="$1" -v b="$2" 'BEGIN { printf "%.2f", (b > 0 ? a / b : 0) }'; }

loadavg() { cut -d' ' -f1-3 /proc/loadavg; }

machine_line() {
  echo "machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //')," \
    "$(uname -sr), load $(loadavg)"
}

# A bare LCM ping-pong between two processes: round trips/s over ping_s,
# on a port of its own (pp_url): the processes of a run, stopped
# meanwhile, are not its listeners (every process on a bus wakes for every
# message of it). The pong process lives only meanwhile (and ends by
# itself 10 s after).
pp_url=${LCM_DEFAULT_URL:-}
[[ $pp_url == udpm://*:7667* ]] && pp_url=${pp_url/:7667/:7668} ||
  { echo "bench.sh: LCM_DEFAULT_URL '$pp_url' is not tools/netns.sh's (run through it)" >&2; exit 2; }
#   pingpong [CPU]   both processes on that CPU only (default: any)
pingpong() {
  local on=()
  [ -z "${1:-}" ] || on=(taskset -c "$1")
  "${on[@]}" "$bin/firas-bench" --lcm-url "$pp_url" pong "$(awk -v s="$ping_s" 'BEGIN { print s + 10 }')" & PONG=$!
  "${on[@]}" "$bin/firas-bench" --lcm-url "$pp_url" ping "$ping_s"
  kill -KILL "$PONG" 2>/dev/null || true
  wait "$PONG" 2>/dev/null || true
  PONG=""
}

# CPU time a process has used so far, in clock ticks (user + system);
# nothing once it has ended.
cpu_of() { [ -n "$1" ] && awk '{ print $14 + $15 }' "/proc/$1/stat" 2>/dev/null || true; }

# Lockstep ticks/s against a bare ping-pong in interleaved windows: each
# of lock_rounds rounds stops the run's processes (SIGSTOP: in lockstep
# nothing ticks), pings, lets them go on and counts the plant's ticks over
# lock_s (firas-bench watch: two states, off the bus in between), so both
# see the machine as it is in the same seconds. The CPU time each process
# spent per tick over the rounds.
#   lockstep_line NAME            plant, execution, strategic, decision
#   lockstep_line NAME pair       plant and execution alone, given the
#                                 task of firas-bench tasks, which has
#                                 ended before the first round (again every
#                                 500 ms for 2 s: the first may come before
#                                 execution listens)
#   lockstep_line NAME one-cpu    the four, plant and execution with --cpu
#                                 0, and the ping-pong on CPU 0 too
lockstep_line() {
  local name=$1 label=lockstep procs=(plant execution strategic decision)
  local pids=() cpu=() pps=() rates=() rate ticks sum=0 p hz per="" i=0 r out pp lo hi on=""
  case ${2:-} in
    pair) label=lockstep-pair procs=(plant execution) ;;
    one-cpu) label=lockstep-one-cpu on=0 ;;
  esac
  RUN_SCENARIO=$root/scenarios/$name.json RUN_PLANT_MODE=--lockstep RUN_RT_ARGS=${on:+--cpu $on}
  run_start_all "${procs[@]}"
  RUN_RT_ARGS=""
  if [ "$label" = lockstep-pair ]; then
    out=$("$bin/firas-bench" tasks "$RUN_SCENARIO" 500 2) || { echo "bench.sh: firas-bench tasks failed" >&2; return 1; }
    read -r _ r _ <<<"$out"
    [ "$r" -gt 0 ] || { echo "bench.sh: execution ran none of firas-bench tasks' tasks ($out)" >&2; return 1; }
  fi
  for p in "${procs[@]}"; do pids+=("$(run_pid $p)"); cpu+=("$(cpu_of "$(run_pid $p)")"); done
  for ((r = 0; r < lock_rounds; r++)); do
    kill -STOP "${pids[@]}" 2>/dev/null || true # (decision may have ended)
    pps+=("$(pingpong "$on")")
    kill -CONT "${pids[@]}" 2>/dev/null || true
    read -r rate _ ticks < <("$bin/firas-bench" watch "$lock_s")
    rates+=("$rate")
    sum=$((sum + ticks))
  done
  hz=$(getconf CLK_TCK)
  for p in "${procs[@]}"; do
    # (a process that ended within the window, as decision does once the
    # mission is over, is said so)
    per+="${per:+, }$p $(awk -v a="${cpu[$i]}" -v b="$(cpu_of "${pids[$i]}")" -v hz="$hz" -v n="$sum" \
      'BEGIN { if (a == "" || b == "") print "ended"; else printf "%.0f us", (n > 0 ? (b - a) * 1e6 / hz / n : 0) }')"
    i=$((i + 1))
  done
  run_stop_all
  read -r rate pp lo hi < <(printf '%s\n' "${rates[@]}" "${pps[@]}" | awk -v k="${#rates[@]}" '
    NR <= k { t += $1; next } { $1 += 0; s += $1; if (lo == "" || $1 < lo) lo = $1; if ($1 > hi) hi = $1 }
    END { printf "%.0f %.0f %.0f %.0f\n", t / k, s / k, lo, hi }')
  echo "$label $name: $rate ticks/s; bare ping-pong $pp ($lock_rounds rounds interleaved, $lo to $hi);" \
    "lockstep/ping-pong $(ratio "$rate" "$pp"); CPU per tick: $per"
}

# With --load-other-core, a busy loop on the last CPU from busy_start to
# busy_stop; $other says which.
busy_start() {
  other=idle
  [ "$load_core" = 1 ] || return 0
  other="loaded (busy loop on CPU $(($(nproc) - 1)))"
  taskset -c "$(($(nproc) - 1))" bash -c 'while :; do :; done' & BUSY=$!
}
busy_stop() {
  [ -z "$BUSY" ] || { kill -KILL "$BUSY" 2>/dev/null || true; wait "$BUSY" 2>/dev/null || true; BUSY=""; }
}

# The plant on the wall clock, the other core idle or loaded.
realtime_line() {
  local name=$1 misses ticks other
  busy_start
  RUN_SCENARIO=$root/scenarios/$name.json RUN_PLANT_MODE=""
  run_start_all plant execution strategic decision
  read -r _ misses ticks < <("$bin/firas-bench" watch "$rt_seconds")
  run_stop_all
  busy_stop
  echo "realtime $name: $misses deadline misses of $ticks ticks in $rt_seconds s, other core $other"
}

# The machine's own floor under those misses: a loop that only sleeps to
# a 1 kHz deadline at the plant's priority, same window, same load.
realtime_floor_line() {
  local misses ticks worst other
  busy_start
  read -r misses ticks worst < <("$bin/firas-bench" floor "$rt_seconds")
  busy_stop
  echo "realtime-floor: $misses deadline misses of $ticks ticks in $rt_seconds s (worst wake-up" \
    "$worst us late), a bare loop at the plant's priority, other core $other"
}

# The four on the wall clock, plant and execution on CPU 0, and the
# floor's loop on CPU 0 in the same window (it wakes for a few µs a
# period: it delays no tick by a period).
realtime_beside_line() {
  local name=$1 misses ticks fm ft fw other out
  out=$(mktemp "${TMPDIR:-/tmp}/firas-bench-floor.XXXXXX")
  busy_start
  RUN_SCENARIO=$root/scenarios/$name.json RUN_PLANT_MODE="" RUN_RT_ARGS="--cpu 0"
  run_start_all plant execution strategic decision
  RUN_RT_ARGS=""
  taskset -c 0 "$bin/firas-bench" floor "$rt_seconds" >"$out" & FLOOR=$!
  read -r _ misses ticks < <("$bin/firas-bench" watch "$rt_seconds")
  wait "$FLOOR" || { echo "bench.sh: firas-bench floor failed" >&2; FLOOR=""; rm -f "$out"; return 1; }
  FLOOR=""
  run_stop_all
  busy_stop
  read -r fm ft fw <"$out"
  rm -f "$out"
  echo "realtime-beside $name: plant and execution on CPU 0, $misses deadline misses of $ticks ticks" \
    "in $rt_seconds s; the floor's loop on CPU 0 in the same window, $fm misses of $ft ticks" \
    "(worst wake-up $fw us late), other core $other"
}

# The plant and execution on the wall clock while firas-bench tasks sends
# an EXEC_TASK of 10 objects every 100 ms (no strategic level: it is the
# only sender), the other core as for realtime_line.
realtime_tasks_line() {
  local name=$1 misses ticks other sent started nobj npsp out
  out=$(mktemp "${TMPDIR:-/tmp}/firas-bench-tasks.XXXXXX")
  busy_start
  RUN_SCENARIO=$root/scenarios/$name.json RUN_PLANT_MODE=""
  run_start_all plant execution
  "$bin/firas-bench" tasks "$RUN_SCENARIO" 100 "$rt_seconds" >"$out" & TASKS=$!
  read -r _ misses ticks < <("$bin/firas-bench" watch "$rt_seconds")
  wait "$TASKS" || { echo "bench.sh: firas-bench tasks failed" >&2; TASKS=""; rm -f "$out"; return 1; }
  TASKS=""
  run_stop_all
  busy_stop
  read -r sent started nobj npsp <"$out"
  rm -f "$out"
  echo "realtime-tasks $name: $misses deadline misses of $ticks ticks in $rt_seconds s while" \
    "$sent tasks of $nobj objects x $npsp PSPs arrived every 100 ms ($started run by execution)," \
    "other core $other"
}

# A scenario run end to end, then its ticks replayed with the active set
# and with the whole field. The run's folder goes away after.
activeset_line() {
  local name=$1 dir st=0
  dir=$(mktemp -d "${TMPDIR:-/tmp}/firas-bench-activeset.XXXXXX")
  FIRAS_BUILD_DIR=$build "$root/firas" run --no-render --timeout 120 --prefix ACTIVESET_ \
    --out "$dir/run" "$root/scenarios/$name.json" >"$dir/run.txt" 2>&1 || st=$?
  if [ "$st" -gt 1 ]; then # 1: the mission failed, its ticks still count
    echo "bench.sh: ./firas run scenarios/$name.json exited $st:" >&2
    tail -5 "$dir/run.txt" >&2
    rm -rf "$dir"
    return 1
  fi
  st=0
  "$bin/firas-bench" activeset --prefix ACTIVESET_ "$dir/run/run.lcmlog" || st=$?
  rm -rf "$dir"
  return "$st"
}

# One whole run of the bench, its lines on stdout; a subshell with its own
# clean-up, so that no process of it outlives it, even in a pipeline.
bench_run() (
  trap cleanup EXIT
  trap 'exit 130' INT TERM
  machine_line
  echo "options: quick $([ $quick = 1 ] && echo yes || echo no), real time $rt_seconds s per scenario," \
    "other core $([ $load_core = 1 ] && echo loaded || echo idle)"
  for name in "${scenarios[@]}"; do
    "$bin/firas-bench" control "$root/scenarios/$name.json" "$ticks"
    "$bin/firas-bench" kernels "$root/scenarios/$name.json" "$calls"
    lockstep_line "$name"
    realtime_line "$name"
  done
  lockstep_line theta4 pair
  lockstep_line theta4 one-cpu
  realtime_floor_line
  realtime_beside_line ram
  realtime_tasks_line ram
  "$bin/firas-bench" field "$root/scenarios/ram.json" "$field_ticks"
  "$bin/firas-bench" distance "$calls" | while read -r shape cm cp wm wp share rest; do
    echo "distance $shape: cold median $cm ns, p99 $cp ns; warm median $wm ns, p99 $wp ns;" \
      "warm started $share${rest:+ $rest}"
  done
  for name in "${active_scenarios[@]}"; do
    activeset_line "$name"
  done
  "$bin/firas-render" --bench --frames "$frames"
  echo "load after: $(loadavg)"
)

if [ -z "$markdown" ]; then
  bench_run
  exit 0
fi
tmp=$(mktemp -d "${TMPDIR:-/tmp}/firas-bench.XXXXXX")
trap 'cleanup; rm -rf "$tmp"' EXIT
for ((i = 1; i <= runs; i++)); do
  echo "== run $i of $runs"
  bench_run | tee "$tmp/run$i.txt"
done
python3 "$root/tools/bench_markdown.py" --command "./firas bench --markdown $markdown$(
  [ "$runs" = 3 ] || echo " --runs $runs")$([ "$quick" = 0 ] || echo " --quick")$(
  [ "$rt_seconds" = 10 ] || [ "$quick" = 1 ] || echo " --realtime-seconds $rt_seconds")$(
  [ "$load_core" = 0 ] || echo " --load-other-core")" "$tmp"/run*.txt >"$tmp/page.md"
mv "$tmp/page.md" "$markdown"
echo "wrote $markdown"
