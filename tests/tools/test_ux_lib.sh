# Shared by tests/tools/test_ux_*.sh (sourced): where things are, and what is left
# running in this network namespace.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
export FIRAS_BUILD_DIR=$build

# Processes of a run (firas-*, lcm-*) still alive in this network namespace
# (tests run in one of their own: tools/netns.sh), as "pid name" lines.
leftovers() {
  local ours p comm
  ours=$(readlink /proc/self/ns/net)
  for p in /proc/[0-9]*; do
    [ "$(readlink "$p/ns/net" 2>/dev/null)" = "$ours" ] || continue
    comm=$(cat "$p/comm" 2>/dev/null) || continue
    case $comm in firas-*|lcm-*) echo "${p#/proc/} $comm" ;; esac
  done
}

# count_pngs DIR: PNG files in DIR that start with the PNG signature.
count_pngs() {
  local n=0 f
  for f in "$1"/*.png; do
    [ -f "$f" ] || continue
    [ "$(head -c 8 "$f" | od -An -tx1 | tr -d ' \n')" = 89504e470d0a1a0a ] || {
      echo "not a PNG: $f" >&2; return 1; }
    n=$((n + 1))
  done
  echo "$n"
}

fail() { echo "FAIL: $*"; exit 1; }

# The runs here judge the user's view of a run; on a loaded 2-core machine a
# process can be late by 20 ms without being dead, which would brake the arm
# (the watchdog itself is tested by plant.watchdog_* and run.kill_execution).
UX_WATCHDOG_MS=500
