#!/usr/bin/env bash
# firas-execution against the fake plant (exec_fakeplant), inside a private
# bus (run under tools/netns.sh). Also checks SIGTERM gives exit 0.
# usage: execution_smoke.sh BUILD_DIR SCENARIO
set -uo pipefail
build=$1 scenario=$2
log=$(mktemp "${TMPDIR:-/tmp}/firas-exec-smoke.XXXXXX")
trap 'rm -f "$log"' EXIT
"$build/bin/firas-execution" --scenario "$scenario" --prefix SMOKE_ 2>"$log" &
pid=$!
"$build/tests/bin/exec_fakeplant" "$scenario" SMOKE_
rc=$?
kill -TERM "$pid"
wait "$pid"
erc=$?
echo "--- firas-execution log:"
cat "$log"
if [ "$erc" -ne 0 ]; then
  echo "firas-execution exited $erc on SIGTERM, expected 0"
  exit 1
fi
grep -q "dropped: ARM_STATE" "$log" || { echo "no drop line in the log"; exit 1; }
exit "$rc"
