#!/usr/bin/env bash
# Hostile messages onto live levels (issue 10), on a private bus (run it in
# tools/netns.sh): firas-execution, firas-strategic, firas-decision and
# firas-progress on SCENARIO receive every regression file of
# DATA/crashes (10 times each, on its type's channel) and then 20,000
# truncated 131-byte EXEC_TASKs. Passes when every process is still alive,
# firas-execution's resident memory grew by less than 1 MB over the flood
# (/proc: lcm-gen unguarded leaked ~18 MB), each level logged the drops
# with the field's reason, and each stops cleanly (exit 0) on SIGTERM.
#   inject.sh BIN_DIR INJECT SCENARIO DATA
set -u
[ $# -eq 4 ] || { echo "usage: inject.sh BIN_DIR INJECT SCENARIO DATA" >&2; exit 2; }
bin=$1 inject=$2 scn=$3 data=$4
work=$(mktemp -d "${TMPDIR:-/tmp}/firas-inject.XXXXXX")
fail() { echo "FAIL: $*" >&2; tail -n 5 "$work"/*.err >&2; kill -TERM $pids 2>/dev/null; exit 1; }
"$bin/firas-execution" --scenario "$scn" 2>"$work/execution.err" & pe=$!
"$bin/firas-strategic" --scenario "$scn" 2>"$work/strategic.err" & ps=$!
"$bin/firas-decision" --scenario "$scn" --wall-timeout 120 >/dev/null 2>"$work/decision.err" & pd=$!
"$bin/firas-progress" --plain >/dev/null 2>"$work/progress.err" & pp=$!
pids="$pe $ps $pd $pp"
sleep 1
rss() { awk '/^VmRSS/ {print $2}' "/proc/$1/status"; }
# A level logs one drop a second (firas_drop): strategic's ACTION and
# EXEC_STATUS drops a second apart, so that both reasons show.
"$inject" "$data"/crashes/action-*.bin || fail "bus_inject (actions)"
sleep 1.2
"$inject" "$data"/crashes/exec_status-*.bin || fail "bus_inject (statuses)"
"$inject" --times 10 "$data"/crashes/*.bin || fail "bus_inject (regression files)"
sleep 0.5
before=$(rss $pe) || fail "firas-execution died on the regression files"
t0=$(date +%s%N)
"$inject" --times 20000 "$data/crashes/exec_task-truncated-131b.bin" || fail "bus_inject (flood)"
sleep 0.5
after=$(rss $pe) || fail "firas-execution died in the flood"
echo "firas-execution RSS: $before kB before 20,000 truncated tasks, $after kB after ($(( after - before )) kB), flood in $(( ($(date +%s%N) - t0) / 1000000 )) ms"
for p in $pids; do kill -0 "$p" 2>/dev/null || fail "process $p died"; done
[ $(( after - before )) -lt 1024 ] || fail "firas-execution grew by $(( after - before )) kB"
grep -q "dropped: EXEC_TASK: exec_task_t\." "$work/execution.err" || fail "execution logged no EXEC_TASK drop"
grep -q "dropped: ACTION: action_t\." "$work/strategic.err" || fail "strategic logged no ACTION drop"
grep -q "dropped: EXEC_STATUS: exec_status_t\." "$work/strategic.err" || fail "strategic logged no EXEC_STATUS drop"
grep -q "dropped: ACTION_STATUS: action_status_t\." "$work/decision.err" || fail "decision logged no ACTION_STATUS drop"
kill -TERM $pids
rc=0
for p in $pe $ps $pp; do wait "$p" || rc=$?; done
wait "$pd"   # decision: 1 (its mission cannot finish without a plant)
[ "$rc" -eq 0 ] || fail "a level did not stop cleanly (exit $rc)"
grep -h "dropped:" "$work"/*.err | head -n 8
rm -rf "$work"
