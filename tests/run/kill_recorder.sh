#!/usr/bin/env bash
# SIGKILLs the recorder (firas-logger) of a `./firas run` mid-run: the run
# must end with status 3 and say the log is incomplete, never exit 0
# "mission done" with a log that stops early. Run inside tools/netns.sh.
# usage: kill_recorder.sh SOURCE_DIR BUILD SCENARIO
set -euo pipefail
src=$1 build=$2 scenario=$3
out=$(mktemp -d "${TMPDIR:-/tmp}/firas-kill-recorder.XXXXXX")
cleanup() { [ -z "${launcher:-}" ] || kill -KILL "$launcher" 2>/dev/null || true; wait 2>/dev/null || true; rm -rf "$out"; }
trap cleanup EXIT
FIRAS_BUILD_DIR=$build "$src/firas" run --realtime --no-render --timeout 60 \
  --out "$out/run" "$scenario" >"$out/run.txt" 2>&1 &
launcher=$!
# The recorder running and the bus busy (its log grows), then its SIGKILL.
logger=""
for ((i = 0; i < 200; i++)); do
  logger=$(ps -o pid=,comm= --ppid "$launcher" | awk '$2 == "firas-logger" {print $1}') || true
  [ -z "$logger" ] || [ "$(stat -c %s "$out/run/run.lcmlog" 2>/dev/null || echo 0)" -lt 100000 ] || break
  sleep 0.05
done
[ -n "$logger" ] || { echo "no firas-logger started"; cat "$out/run.txt"; exit 1; }
kill -KILL "$logger"
status=0
wait "$launcher" || status=$?
launcher=""
cat "$out/run.txt"
[ "$status" = 3 ] || { echo "FAIL: ./firas run exited $status after its recorder's SIGKILL (expected 3)"; exit 1; }
grep -q '^run stopped: firas-logger (the recorder) exited during the run' "$out/run.txt" ||
  { echo "FAIL: no 'run stopped: firas-logger ... exited' line"; exit 1; }
grep -q '^result:  failed: the log is incomplete' "$out/run.txt" ||
  { echo "FAIL: the result line does not say the log is incomplete"; exit 1; }
echo "ok: status 3, the log called incomplete"
