#!/usr/bin/env bash
# plant --lockstep + firas-execution + firas-plan on one scenario, inside a
# private bus (run under tools/netns.sh); passes when firas-plan exits 0.
# usage: execution_closed_loop.sh BUILD_DIR SCENARIO
set -uo pipefail
build=$1 scenario=$2
dir=$(mktemp -d "${TMPDIR:-/tmp}/firas-exec-loop.XXXXXX")
trap 'kill -TERM $ppid $epid 2>/dev/null; wait 2>/dev/null; rm -rf "$dir"' EXIT
"$build/bin/firas-plant" --scenario "$scenario" --lockstep 2>"$dir/plant.txt" &
ppid=$!
"$build/bin/firas-execution" --scenario "$scenario" 2>"$dir/execution.txt" &
epid=$!
"$build/bin/firas-plan" --scenario "$scenario" --wall-timeout 60
rc=$?
kill -TERM $epid
wait $epid
erc=$?
kill -TERM $ppid
wait $ppid 2>/dev/null
for f in plant execution; do echo "--- $f log:"; tail -n 20 "$dir/$f.txt"; done
[ "$erc" -eq 0 ] || { echo "firas-execution exited $erc on SIGTERM"; exit 1; }
exit $rc
