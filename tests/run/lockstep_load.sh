#!/usr/bin/env bash
# Lockstep is reproducible under any load: the same scenario run twice in
# lockstep, once on a quiet machine and once with every core busy (busy-loop
# processes this script starts and kills), gives identical ARM_STATE
# streams: the same ticks, the same q at each tick (the logs' distinct
# states, firas-summary --series), and no watchdog tick in either.
# Run inside tools/netns.sh. usage: lockstep_load.sh BUILD SCENARIO
set -euo pipefail
build=$1 scenario=$2
root=$(cd "$(dirname "$0")/../.." && pwd)
out=$(mktemp -d "${TMPDIR:-/tmp}/firas-load.XXXXXX")
busy=()
cleanup() {
  for p in ${busy[@]+"${busy[@]}"}; do kill "$p" 2>/dev/null || true; done
  wait 2>/dev/null || true
  rm -rf "$out"
}
trap cleanup EXIT
run() { # run NAME: the scenario in lockstep, execution level alone
  FIRAS_BUILD_DIR=$build "$root/firas" run --no-render --lockstep --full-field \
    --no-unlock --no-replan --out "$out/$1" "$scenario" >"$out/$1.txt" 2>&1 || {
    echo "run $1 failed; it said:"; tail -n 30 "$out/$1.txt" "$out/$1"/*.txt; exit 1
  }
  "$build/bin/firas-summary" --series "$out/$1.json" "$out/$1/run.lcmlog" >/dev/null
}
run quiet
for _ in $(seq "$(nproc)"); do
  (while :; do :; done) &
  busy+=($!)
done
run loaded
for p in "${busy[@]}"; do kill "$p"; done
busy=()
python3 - "$out/quiet.json" "$out/loaded.json" <<'PY'
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:3])
for name, r in (("quiet", a), ("loaded", b)):
    s = r["summary"]
    print(f"{name}: {len(r['tick'])} states, {s['watchdog_ticks']} watchdog ticks, "
          f"{s['tick_gaps']} tick gaps, {s.get('states_again', 0)} states offered again, "
          f"outcome {s['outcome']}")
    assert s["watchdog_ticks"] == 0, f"{name}: the lockstep plant braked"
    assert s["tick_gaps"] == 0, f"{name}: the log lost states"
assert a["tick"] == b["tick"], "not the same ticks"
for k, (qa, qb) in enumerate(zip(a["q"], b["q"])):
    assert qa == qb, f"tick {a['tick'][k]}: q {qa} quiet, {qb} loaded"
print(f"identical: {len(a['tick'])} states, q bit for bit at every tick")
PY
