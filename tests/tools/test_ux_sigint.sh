#!/usr/bin/env bash
# Ctrl-C (SIGINT) in the middle of a real-time ./firas run: it stops every
# process, the log reads to its end with every tick up to the stop (judged
# by test_ux_log), exit status 130, nothing left running. Inside tools/netns.sh.
# usage: test_ux_sigint.sh BUILD SCENARIO
build=$1 scenario=$2
source "$(dirname "$0")/test_ux_lib.sh"
out=$(mktemp -d "${TMPDIR:-/tmp}/firas-ux-int.XXXXXX")
trap 'rm -rf "$out"' EXIT
# A longer plan (there and back, three times), so the run is surely mid-run.
python3 - "$scenario" "$out/long.json" <<'PY'
import json, sys
sc = json.load(open(sys.argv[1]))
op = sc["plan"][0]
sc["plan"] = [op, dict(op, goal=[0.5, 0, 0.7]), op, dict(op, goal=[0.5, 0, 0.7])]
json.dump(sc, open(sys.argv[2], "w"))
PY
# Job control: a background job of a script would otherwise ignore SIGINT,
# and so would the bash running ./firas.
set -m
"$root/firas" run --realtime --no-render --out "$out/run" "$out/long.json" >"$out/stdout.txt" 2>&1 &
pid=$!
set +m
# Wait until the progress shows the arm moving after 1 s of sim time.
moving() { grep -Eq '^sim +([1-9]|[0-9]{2,})\.[0-9]+ s  task [0-9]+ MOVING' "$out/stdout.txt" 2>/dev/null; }
for ((i = 0; i < 300; i++)); do
  moving && break
  sleep 0.1
done
moving || { cat "$out/stdout.txt"; kill -INT "$pid"; fail "the run never moved for 1 s"; }
kill -INT "$pid"
t0=$(date +%s)
status=0
wait "$pid" || status=$?
echo "stopped in $(($(date +%s) - t0)) s after SIGINT"
cat "$out/stdout.txt"
[ "$status" = 130 ] || fail "exit status $status after SIGINT, expected 130"
grep -q '^run stopped: interrupted (SIGINT)' "$out/stdout.txt" || fail "no interrupted line"
left=$(leftovers)
[ -z "$left" ] || fail "left running after SIGINT: $left"
"$build/tests/bin/test_ux_log" "$out/long.json" "$out/run/run.lcmlog" interrupted ||
  fail "the interrupted run's log"
test -s "$out/run/summary.json" || fail "no summary.json after SIGINT"
echo "ok"
