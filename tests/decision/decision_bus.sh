#!/usr/bin/env bash
# firas-decision on a private bus (run inside tools/netns.sh) against
# fake_strategic, judged from what crossed the bus (the fake's record of
# every ACTION it received, read back with the codec) and from decision's
# own lines and exit status: every op done; a LOCKED op ends the mission;
# a silent strategic; a signal; the command line.
# usage: decision_bus.sh FIRAS-DECISION FAKE_STRATEGIC SCENARIO
set -uo pipefail
dec=$1 fake=$2 scn=$3
tmp=$(mktemp -d "${TMPDIR:-/tmp}/firas-decision.XXXXXX")
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; for f in "$tmp"/*; do echo "== $f"; cat "$f"; done; exit 1; }

# run NAME LOCK_ID DECISION-ARGS...: the fake (answers after 300 ms) and decision
run() {
  local name=$1 lock=$2; shift 2
  "$fake" "$scn" "${name}_" "$lock" 300 8000 >"$tmp/$name.bus" 2>&1 & local fp=$!
  rc=0
  "$dec" --scenario "$scn" --prefix "${name}_" --wall-timeout 20 "$@" \
    >"$tmp/$name.out" 2>"$tmp/$name.err" || rc=$?
  kill "$fp" 2>/dev/null; wait "$fp" 2>/dev/null
}

# 1. every op done, in order, each action read back valid by the codec
run all 0
[ "$rc" = 0 ] || fail "all: exit $rc, expected 0"
python3 - "$tmp/all.bus" "$tmp/all.out" <<'PY' || fail "all: bus or lines"
import re, sys
bus = [l.split() for l in open(sys.argv[1]) if l.startswith("action ")]
out = open(sys.argv[2]).read().splitlines()
ok = True
def want(cond, what):
    global ok
    print(("ok  " if cond else "BAD ") + what)
    ok &= bool(cond)
ids = [int(b[1]) for b in bus]
want(all(b[6] == "ok" for b in bus), "every ACTION valid for the codec")
want([i for k, i in enumerate(ids) if k == 0 or i != ids[k - 1]] == [1001, 2001, 3001],
     "action ids 1001, 2001, 3001 (op k's first) in order: %s" % sorted(set(ids)))
for k in (1, 2, 3):
    mine = [b for b in bus if int(b[1]) == k * 1000 + 1]
    want(len(mine) >= 2, "action %d republished until it ended (%d copies)" % (k, len(mine)))
    want(all(int(b[3]) == k for b in mine), "action %d has op %d" % (k, k))
    # utime: the latest sim time in ACTION_STATUS (the fake answers utime + 1 s)
    want(int(mine[0][5]) == (k - 1) * 1000000, "action %d utime %s" % (k, mine[0][5]))
want(len(out) == 4, "4 lines: %d" % len(out))
want(re.match(r'op 1/3 move goal \[0\.5 0 0\.4\]: DONE GOAL_REACHED "goal reached" at sim 1\.000 s, distance 1\.1 mm, no unlocking attempt$', out[0]), out[0])
want(out[1].startswith("op 2/3 path goal [0.3 0.3 0.5] (2 points): DONE GOAL_REACHED"), out[1])
want(out[2].startswith("op 3/3 hold goal [0.3 0.3 0.5] for 2 s: DONE GOAL_REACHED"), out[2])
want(out[3] == "mission DONE: 3/3 ops, 0 replans", out[3])
sys.exit(0 if ok else 1)
PY

# 2. LOCKED without the lock's q (the fake sends none): no replan is
# possible, the op fails START_INVALID and (policy stop) the mission ends:
# no third op's action on the bus
run locked 2001
[ "$rc" = 1 ] || fail "locked: exit $rc, expected 1"
grep -q '^op 2/3 path goal \[0.3 0.3 0.5\] (2 points): LOCKED STALLED_UNRESOLVED "held by the wall" at sim 2.000 s, distance 1.1 mm, 2 unlocking attempts (GAIN_WEIGHTING, INTERMEDIATE_POINT), held by object 0$' "$tmp/locked.out" ||
  fail "locked: no LOCKED line"
grep -qx 'op 2/3 FAILED START_INVALID (the LOCKED status carries no joint configuration) after 1 action, 0 replans; policy stop' "$tmp/locked.out" || fail "locked: no failure line"
grep -qx 'mission FAILED at op 2/3: START_INVALID (1/3 ops done, 0 replans)' "$tmp/locked.out" || fail "locked: no mission line"
! grep -q '^action 3001 ' "$tmp/locked.bus" || fail "locked: action 3001 was sent"

# 3. nobody answers (the fake listens on another prefix): silence, then the wall timeout
"$fake" "$scn" other_ 0 300 4000 >"$tmp/silent.bus" 2>&1 & fp=$!
rc=0
"$dec" --scenario "$scn" --prefix silent_ --wall-timeout 2.5 >"$tmp/silent.out" 2>"$tmp/silent.err" || rc=$?
kill "$fp" 2>/dev/null; wait "$fp" 2>/dev/null
[ "$rc" = 1 ] || fail "silent: exit $rc, expected 1"
grep -qx 'op 1/3 move goal \[0.5 0 0.4\]: WALL_TIMEOUT, no status for action 1001 (is firas-strategic running?)' "$tmp/silent.out" ||
  fail "silent: no line"
grep -q 'no status for action 1001 after 2 s' "$tmp/silent.err" || fail "silent: no log line"
! grep -q '^action' "$tmp/silent.bus" || fail "silent: the prefix leaked"

# 4. a signal ends the mission, failed
"$dec" --scenario "$scn" --prefix sig_ >"$tmp/sig.out" 2>&1 & dp=$!
sleep 0.5
kill -INT "$dp"
rc=0; wait "$dp" || rc=$?
[ "$rc" = 1 ] || fail "signal: exit $rc, expected 1"
grep -q '^op 1/3 move goal \[0.5 0 0.4\]: STOPPED' "$tmp/sig.out" || fail "signal: no line"

# 5. the command line (the skeleton's)
help=$("$dec" --help) || fail "--help exited $?"
grep -q '^usage: firas-decision --scenario FILE' <<<"$help" || fail "--help"
"$dec" --version | grep -q '^firas ' || fail "--version"
for args in "" "--scenario $scn --wall-timeout 0" "--scenario /no/such.json" "--scenario $scn --bogus"; do
  rc=0; "$dec" $args >/dev/null 2>"$tmp/usage.err" || rc=$?
  [ "$rc" = 2 ] || fail "'$args': exit $rc, expected 2"
  [ "$(wc -l <"$tmp/usage.err")" = 1 ] || fail "'$args': not one error line"
  grep -q '^firas-decision: ' "$tmp/usage.err" || fail "'$args': line not named"
done
echo ok
