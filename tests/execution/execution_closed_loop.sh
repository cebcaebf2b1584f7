#!/usr/bin/env bash
# plant --lockstep + firas-execution + firas-strategic + firas-decision on one scenario, inside a
# private bus (run under tools/netns.sh); passes when firas-decision exits 0
# and firas-execution exits 0 on SIGTERM.
# usage: execution_closed_loop.sh BUILD_DIR SCENARIO
set -uo pipefail
build=$1 scenario=$2
# A run's processes, their arguments and stop order.
source "$(dirname "$0")/../../tools/run_processes.sh"
dir=$(mktemp -d "${TMPDIR:-/tmp}/firas-exec-loop.XXXXXX")
trap 'run_kill_all; wait 2>/dev/null; rm -rf "$dir"' EXIT
RUN_BIN=$build/bin RUN_SCENARIO=$scenario RUN_ERR_DIR=$dir RUN_PLANT_MODE=--lockstep
RUN_WALL_TIMEOUT=60
run_start_all plant execution strategic decision
rc=0
run_wait decision || rc=$?
run_stop_all
erc=${RUN_STATUS[execution]}
for f in decision strategic plant execution; do echo "--- $f log:"; tail -n 20 "$dir/$f.txt"; done
[ "$erc" -eq 0 ] || { echo "firas-execution exited $erc on SIGTERM"; exit 1; }
exit $rc
