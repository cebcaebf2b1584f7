#!/usr/bin/env bash
# A lockstep run's length is the scenario's, not the wall clock's: two
# `./firas run`s of SCENARIO log the same states up to TAIL_TICKS after the
# mission's end, with the same joint positions there bit for bit, and the
# plant (--end-after) stops there, judged from the logs (log_digest). In
# lockstep through every level (docs/lockstep.md) the plant cannot run past
# the mission's end before it hears it, so both runs stop on that tick
# (tests/run run.repeat_lockstep compares whole streams). Inside
# tools/netns.sh.
# usage: test_ux_repeat.sh BUILD SCENARIO TAIL_TICKS
build=$1 scenario=$2 tail_ticks=$3
source "$(dirname "$0")/test_ux_lib.sh"
out=$(mktemp -d "${TMPDIR:-/tmp}/firas-ux-repeat.XXXXXX")
trap 'rm -rf "$out"' EXIT
for i in 1 2; do
  # a watchdog the suite's load cannot trip: a run that brakes is degraded,
  # and its length is the load's (its verdict says so)
  "$root/firas" run --no-render --watchdog-ms "$UX_WATCHDOG_MS" --out "$out/run$i" "$scenario" \
    >"$out/stdout$i.txt" 2>&1 ||
    { cat "$out/stdout$i.txt"; fail "run $i exited $?"; }
  tail -n 1 "$out/stdout$i.txt" # the verdict: degraded or not
  "$build/tests/bin/log_digest" "$scenario" "$out/run$i/run.lcmlog" "$tail_ticks" >"$out/digest$i.txt" ||
    fail "run $i: no digest of its log"
  cat "$out/digest$i.txt"
done
cmp -s <(head -n 1 "$out/digest1.txt") <(head -n 1 "$out/digest2.txt") ||
  fail "two runs of $scenario differ"
read -r _ states _ end _ q0 _ <"$out/digest1.txt"
[ "$end" -ge 0 ] || fail "no mission end in the log"
[ "$q0" != none ] || fail "no state at tick $((end + tail_ticks)), $tail_ticks after the mission's end ($end)"
[ "$states" = $((end + tail_ticks + 1)) ] || fail "$states states for ticks 0..$((end + tail_ticks))"
for i in 1 2; do
  last=$(sed -n 's/^last_tick //p' "$out/digest$i.txt")
  [ "$last" = $((end + tail_ticks)) ] ||
    fail "run $i stopped at tick $last, not $tail_ticks after the mission's end ($end)"
done
echo "ok"
