#!/usr/bin/env bash
# ./firas bench's output format, not its figures (never timed): --help
# says what every line means and runs nothing; a --quick run (with the busy
# loop of --load-other-core) prints every line with its numbers, leaves no
# process behind, and --markdown writes the table of issue 11 and the
# active set's from it; the active set's replay reproduces the logged
# torques (no MISMATCH).
# usage: test_bench_format.sh BUILD   (inside tools/netns.sh)
build=$1
source "$(dirname "$0")/test_ux_lib.sh"
tmp=$(mktemp -d "${TMPDIR:-/tmp}/firas-bench-format.XXXXXX")
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

# --help: the meaning of every line, from all three entry points; nothing
# runs (no BUILD needed, nothing built).
for help in "$root/tools/bench.sh --help" "$root/firas bench --help" \
    "$root/firas bench --quick --help"; do
  FIRAS_BUILD_DIR=$tmp/nobuild $help >"$tmp/help.txt" 2>&1 || fail "$help exited $?"
  for key in "machine:" "tick NAME:" "kdl NAME KERNEL:" "lockstep NAME:" "lockstep-pair theta4:" "lockstep-one-cpu theta4:" "realtime NAME:" "realtime-floor:" "realtime-beside ram:" "realtime-tasks ram:" \
      "field ram:" "field-least ram:" "field-random ram" "setup ram:" "distance SHAPE:" "activeset NAME:" "render WxH:" "--quick" "--realtime-seconds" \
      "--load-other-core" "--markdown"; do
    grep -qF -- "$key" "$tmp/help.txt" || fail "$help does not explain '$key'"
  done
  [ ! -e "$tmp/nobuild" ] || fail "$help built something"
done
# (into a file first: grep -q leaving a pipe early would SIGPIPE the writer)
"$build/bin/firas-bench" --help >"$tmp/bench_help.txt" || fail "firas-bench --help exited $?"
grep -q 'kernels SCENARIO' "$tmp/bench_help.txt" || fail "firas-bench --help"
grep -q 'activeset RUN.lcmlog' "$tmp/bench_help.txt" || fail "firas-bench --help: activeset"
grep -q 'tasks SCENARIO' "$tmp/bench_help.txt" || fail "firas-bench --help: tasks"
grep -q 'floor \[S' "$tmp/bench_help.txt" || fail "firas-bench --help: floor"

# A quick run: every line, with numbers.
st=0
"$root/tools/bench.sh" --quick --load-other-core --runs 1 --markdown "$tmp/b.md" "$build" \
  >"$tmp/out.txt" 2>"$tmp/err.txt" || st=$?
[ "$st" = 0 ] || { cat "$tmp/err.txt" >&2; fail "bench.sh exited $st"; }
N='[0-9]+' R='[0-9]+\.[0-9]+'
expect() { # REGEX: exactly one line matches
  local n
  n=$(grep -cE "^$1\$" "$tmp/out.txt" || true)
  [ "$n" = 1 ] || { cat "$tmp/out.txt" >&2; fail "$n lines match '$1'"; }
}
expect "machine: $N cores, .+, Linux .+, load $R $R $R"
expect "options: quick yes, real time 1 s per scenario, other core loaded"
for s in theta4 rotheta2 ram; do
  expect "tick $s: $N joints, median $N ns, p99 $N ns"
  for k in 'fk \(every link frame\)' 'tool Jacobian \(6 x n\)' \
      'every link Jacobian \(6 x n each\)' 'gravity torques' 'mass matrix'; do
    expect "kdl $s $k: firas $N ns, KDL $N ns, firas/KDL $R"
  done
  expect "lockstep $s: $N ticks/s; bare ping-pong $N \\(2 rounds interleaved, $N to $N\\); lockstep/ping-pong $R; CPU per tick: plant $N us, execution $N us, strategic $N us, decision ($N us|ended)"
  expect "realtime $s: $N deadline misses of $N ticks in 1 s, other core loaded \(busy loop on CPU $N\)"
done
expect "lockstep-pair theta4: $N ticks/s; bare ping-pong $N \\(2 rounds interleaved, $N to $N\\); lockstep/ping-pong $R; CPU per tick: plant $N us, execution $N us"
expect "lockstep-one-cpu theta4: $N ticks/s; bare ping-pong $N \\(2 rounds interleaved, $N to $N\\); lockstep/ping-pong $R; CPU per tick: plant $N us, execution $N us, strategic $N us, decision ($N us|ended)"
expect "realtime-floor: $N deadline misses of 1000 ticks in 1 s \\(worst wake-up $N us late\\), a bare loop at the plant's priority, other core loaded \\(busy loop on CPU $N\\)"
expect "realtime-beside ram: plant and execution on CPU 0, $N deadline misses of $N ticks in 1 s; the floor's loop on CPU 0 in the same window, $N misses of 1000 ticks \\(worst wake-up $N us late\\), other core loaded \\(busy loop on CPU $N\\)"
# 10 tasks in the 1 s window, and execution ran some (its EXEC_STATUS
# names them; a newer task may replace one whose set-up has not started):
# the set-up off the tick happened, not only the sending
expect "realtime-tasks ram: $N deadline misses of $N ticks in 1 s while 10 tasks of 10 objects x $N PSPs arrived every 100 ms \\([1-9][0-9]* run by execution\\), other core loaded \\(busy loop on CPU $N\\)"
expect "field ram: 10 primitives x 30 PSPs, median $N ns, p99 $N ns, p99/median $R; bare median $N ns, p99 $N ns; field/bare median $R"
expect "field-least ram: 10 primitives x 30 PSPs, median $N ns, p99 $N ns, p99/median $R; bare median $N ns, p99 $N ns; field/bare median $R"
for line in field-random field-random-least; do
  expect "$line ram: 10 primitives x 30 PSPs, median $N ns, p99 $N ns, p99/median $R; bare median $N ns, p99 $N ns; field/bare median $R"
done
expect "setup ram: set_field of 10 primitives x 30 PSPs on the calling thread $N ns, $N ns per primitive"
for shape in ellipsoid superquadric; do
  expect "distance $shape: cold median $N ns, p99 $N ns; warm median $N ns, p99 $N ns; warm started $R"
done
# --quick: obstacle and clutter; the replay's torques are the run's (a
# MISMATCH after N.m fails the match).
for s in obstacle clutter; do
  expect "activeset $s: $N ticks \(least of 3 passes\), $N tasks, $N skipped; active $R objects x $R PSPs: median $R us, p99 $R us; full $N objects x $N PSPs: median $R us, p99 $R us; full/active median $R, p99 $R; torques against ARM_COMMAND: largest difference [0-9.e+-]+ N\.m \(full field: [0-9.e+-]+ N\.m\)"
done
grep -qE '^activeset clutter: .* full 24 objects' "$tmp/out.txt" || fail "clutter's whole field is not its 24 objects"
expect "render ${N}x$N: $R frames/s .*"
expect "load after: $R $R $R"

# Nothing left running: no process of the run, no busy loop.
left=$(leftovers)
[ -z "$left" ] || fail "left running: $left"
ours=$(readlink /proc/self/ns/net)
for p in /proc/[0-9]*; do
  [ "$(readlink "$p/ns/net" 2>/dev/null)" = "$ours" ] || continue
  # (don[e]: the pattern does not match grep's own command line)
  if grep -qa 'while :; do :; don[e]' "$p/cmdline" 2>/dev/null; then
    fail "the busy loop ${p#/proc/} is still running"
  fi
done

# The page: every row of issue 11's table with numbers, KDL's table, the
# active set's table (F: a time, 3 significant digits: 123 or 4.56; a loaded
# machine's 108 µs has no decimals), the run.
F='[0-9]+(\.[0-9]+)?'
for row in "execution tick, ram, no obstacles \| $F µs" \
    "execution tick, ram among 10 primitives × 30 PSPs \(the fixed ring, 0.6 m influence\), each state's least of 3 passes \| $F µs median" \
    "the same among 10 random primitives of the six types \(0.1 m influence\) \| $F µs median" \
    "setting a new task with objects \| firas_control_set_field of 10 primitives: $F ms .* $N misses of ~$N ticks in 1 s while 10 tasks of 10 objects arrived every 100 ms" \
    "exact distance, ellipsoid / superquadric \| ellipsoid: cold $F µs median" \
    "real-time, 1 s per scenario, other core loaded .* \\| .*; the machine's floor \\(a bare loop at the plant's priority\\): $N misses of ~1000 ticks, worst wake-up $N(–$N)? µs late; plant and execution on CPU 0 beside that loop on CPU 0, the same window, plant / floor misses: ram run 1 $N / $N \\|" \
    "lockstep loop rate over the bare LCM ping-pong .* plant and execution alone: theta4 $R \\($N ticks/s\\); plant and execution on CPU 0, against a ping-pong on CPU 0: theta4 $R \\($N ticks/s, ping-pong $N(–$N)?\\)" \
    "ram \| mass matrix \| $N \| $N \| $R" \
    "## Tick cost: active set against the whole field" \
    "clutter \| $N \($N\) \| $R × $R \| $F / $F \| 24 × $N \| $F / $F \| $R / $R \| [0-9.e+-]+ / [0-9.e+-]+ N·m \|"; do
  grep -qE -- "$row" "$tmp/b.md" || { cat "$tmp/b.md" >&2; fail "the page has no row '$row'"; }
done
grep -q -- '--markdown' "$tmp/b.md" || fail "the page does not name its command"
echo ok
