#!/usr/bin/env bash
# Lockstep runs are the same under any load (docs/lockstep.md): each
# SCENARIO run N times with `./firas run` (lockstep, every level) while
# both cores are kept busy by busy loops, and the runs' ARM_STATE streams
# compared tick for tick, to the last tick, bit for bit
# (firas-state-stream: every field the physics sets). One line per
# scenario: runs, ticks, "identical" or the first tick that differs and
# its fields (and each run's exit status when one is not 0).
# usage: repeat_lockstep.sh FIRAS BIN N SCENARIO...   (./firas repeat N [SCENARIO...])
#   FIRAS_REPEAT_KEEP=DIR keeps the runs there (default: a temporary folder,
#   removed); FIRAS_REPEAT_LOAD=0 runs without the busy loops, =odd with
#   them in runs 1, 3, ... only (a quiet run against a loaded one).
# Exit: 0 every scenario's runs identical, 1 one differs, 2 bad usage.
set -u
firas=${1:-} bin=${2:-} n=${3:-}
shift 3 2>/dev/null || { echo "usage: repeat_lockstep.sh FIRAS BIN N SCENARIO..." >&2; exit 2; }
case $n in '' | *[!0-9]* | 0 | 1) echo "repeat: N must be an integer >= 2 (got '$n')" >&2; exit 2 ;; esac
[ $# -ge 1 ] || { echo "repeat: no scenario" >&2; exit 2; }
for s in "$@"; do
  [ -f "$s" ] || { echo "repeat: $s: no such scenario file" >&2; exit 2; }
done
[ -x "$bin/firas-state-stream" ] || { echo "repeat: $bin/firas-state-stream: not built" >&2; exit 2; }

if [ -n "${FIRAS_REPEAT_KEEP:-}" ]; then
  out=$FIRAS_REPEAT_KEEP
  mkdir -p "$out" || exit 2
else
  out=$(mktemp -d "${TMPDIR:-/tmp}/firas-repeat.XXXXXX") || exit 2
fi
load=${FIRAS_REPEAT_LOAD:-1}
case $load in 0 | 1 | odd) ;; *) echo "repeat: FIRAS_REPEAT_LOAD is 0, 1 or odd (got '$load')" >&2; exit 2 ;; esac
loads=()
# load_set 1|0: a busy loop per core running, or none.
load_set() {
  local pid c cores
  if [ "$1" = 1 ] && [ ${#loads[@]} = 0 ]; then
    cores=$(nproc 2>/dev/null || echo 2)
    for ((c = 0; c < cores; c++)); do
      (while :; do :; done) &
      loads+=($!)
    done
  elif [ "$1" = 0 ]; then
    for pid in "${loads[@]}"; do kill "$pid" 2>/dev/null; wait "$pid" 2>/dev/null; done
    loads=()
  fi
}
cleanup() {
  load_set 0
  [ -n "${FIRAS_REPEAT_KEEP:-}" ] || rm -rf "$out"
}
trap cleanup EXIT
trap 'exit 130' INT TERM

# first_difference A B: "tick T: FIELD..." of the first line that differs.
first_difference() {
  local line
  line=$(cmp "$1" "$2" 2>/dev/null | sed -n 's/.* line \([0-9]*\).*/\1/p')
  if [ -z "$line" ]; then # one is a prefix of the other
    echo "$(wc -l <"$1") vs $(wc -l <"$2") ticks (the same up to the shorter)"
    return
  fi
  paste -d '\n' <(sed -n "${line}p" "$1") <(sed -n "${line}p" "$2") | awk '
    NR == 1 { n = split($0, a, " ") } NR == 2 { split($0, b, " ") }
    END {
      tick = a[2]; what = ""; field = ""
      for (i = 1; i <= n; i++) {
        if (a[i] !~ /^[-0-9]/ && a[i] !~ /^0x/) { field = a[i]; continue }
        if (a[i] != b[i] && index(" " what " ", " " field " ") == 0) what = what " " field
      }
      printf "tick %s:%s\n", tick, what
    }'
}

status=0
for s in "$@"; do
  name=$(basename "$s" .json)
  verdicts="" ok=1 first=""
  for ((i = 1; i <= n; i++)); do
    dir=$out/$name/run$i
    rm -rf "$dir"
    case $load in 1) load_set 1 ;; 0) load_set 0 ;; odd) load_set $((i % 2)) ;; esac
    "$firas" run --no-render --out "$dir" "$s" >"$out/$name.run$i.txt" 2>&1
    rc=$?
    [ "$rc" = 0 ] || verdicts="$verdicts run $i exit $rc;"
    if ! "$bin/firas-state-stream" "$dir/run.lcmlog" >"$out/$name.stream$i" 2>"$out/$name.stream$i.err"; then
      verdicts="$verdicts run $i: no states ($(head -c 200 "$out/$name.stream$i.err"));"
      ok=0
      continue
    fi
    if [ "$i" -gt 1 ] && [ -z "$first" ] && ! cmp -s "$out/$name.stream1" "$out/$name.stream$i"; then
      first="run $i differs from run 1 at $(first_difference "$out/$name.stream1" "$out/$name.stream$i")"
      ok=0
    fi
  done
  ticks=$(wc -l <"$out/$name.stream1" 2>/dev/null || echo 0)
  last=$(tail -n 1 "$out/$name.stream1" 2>/dev/null | cut -d' ' -f2)
  if [ "$ok" = 1 ]; then
    echo "$name: $n runs, $ticks ticks (last $last): identical${verdicts:+ (${verdicts% ;})}"
  else
    echo "$name: $n runs, $ticks ticks in run 1 (last $last): ${first:-not compared}${verdicts:+ (${verdicts%;})}"
    status=1
  fi
done
exit "$status"
