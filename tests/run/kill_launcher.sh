#!/usr/bin/env bash
# SIGKILLs `./firas run` mid-run and checks that every process it started
# is gone within 2 s (they die with their launcher: PR_SET_PDEATHSIG,
# lcmtypes/proc.c). The processes are the launcher's children, recorded by
# pid and start time before the kill: nothing else on the machine is
# looked at. Run inside tools/netns.sh.
# usage: kill_launcher.sh SOURCE_DIR BUILD SCENARIO
set -euo pipefail
src=$1 build=$2 scenario=$3
out=$(mktemp -d "${TMPDIR:-/tmp}/firas-kill-launcher.XXXXXX")
declare -A started=() # pid -> its start time (field 22 of /proc/PID/stat)
start_time() { sed 's/^.*) //' "/proc/$1/stat" 2>/dev/null | awk '{print $20}'; }
state() { sed 's/^.*) //' "/proc/$1/stat" 2>/dev/null | awk '{print $1}'; }
# Alive: the same process (same start time), not a zombie.
alive() { [ "$(start_time "$1")" = "${started[$1]}" ] && [ "$(state "$1")" != Z ]; }
cleanup() {
  local p
  for p in "${!started[@]}"; do alive "$p" && kill -KILL "$p" 2>/dev/null; done
  [ -z "${launcher:-}" ] || kill -KILL "$launcher" 2>/dev/null || true
  wait 2>/dev/null || true
  rm -rf "$out"
}
trap cleanup EXIT
FIRAS_BUILD_DIR=$build "$src/firas" run --realtime --no-render --timeout 60 \
  --out "$out/run" "$scenario" >"$out/run.txt" 2>&1 &
launcher=$!
# Every process of the run started and the bus busy: the log grows.
want=6
for ((i = 0; i < 200; i++)); do
  # Its firas-* children (not a sleep or date of the script's loop).
  mapfile -t kids < <(ps -o pid=,comm= --ppid "$launcher" | awk '$2 ~ /^firas-/ {print $1}' || true)
  [ "${#kids[@]}" -lt "$want" ] || [ "$(stat -c %s "$out/run/run.lcmlog" 2>/dev/null || echo 0)" -lt 100000 ] || break
  sleep 0.05
done
[ "${#kids[@]}" -ge "$want" ] || { echo "only ${#kids[@]} processes started"; cat "$out/run.txt"; exit 1; }
for p in "${kids[@]}"; do started[$p]=$(start_time "$p"); [ -n "${started[$p]}" ] || { echo "pid $p exited before the kill"; exit 1; }; done
echo "processes of the run: $(for p in "${kids[@]}"; do printf '%s(%s) ' "$(cat /proc/$p/comm)" "$p"; done)"
kill -KILL "$launcher"
wait "$launcher" 2>/dev/null || true
launcher=""
for ((i = 0; i < 40; i++)); do
  left=()
  for p in "${kids[@]}"; do alive "$p" && left+=("$p($(cat /proc/$p/comm 2>/dev/null))"); done
  [ "${#left[@]}" -gt 0 ] || { echo "all ${#kids[@]} gone within $((i * 50)) ms of the launcher's SIGKILL"; exit 0; }
  sleep 0.05
done
echo "left running 2 s after the launcher's SIGKILL: ${left[*]}"
exit 1
