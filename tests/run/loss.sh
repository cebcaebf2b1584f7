#!/usr/bin/env bash
# A run under packet loss (./firas run --drop-percent: an nftables rule in
# this private namespace), judged from its log (firas-summary's figures):
#   reach: the mission done, no contact, no watchdog tick in lockstep (the
#          plant re-sends the state it waits on: some re-sent states logged)
#   safe:  the run ends, done or not, with no contact, no joint past its
#          limit, and its "result:" line (or the plant's) saying why
# Run inside tools/netns.sh. usage: loss.sh BUILD SCENARIO MODE PERCENT reach|safe
set -euo pipefail
build=$1 scenario=$2 mode=$3 percent=$4 expect=$5
root=$(cd "$(dirname "$0")/../.." && pwd)
out=$(mktemp -d "${TMPDIR:-/tmp}/firas-loss.XXXXXX")
trap 'rm -rf "$out"' EXIT
status=0
FIRAS_BUILD_DIR=$build "$root/firas" run --no-render "--$mode" --drop-percent "$percent" \
  --out "$out/run" "$scenario" >"$out/stdout.txt" 2>&1 || status=$?
cat "$out/stdout.txt" | tail -n 4
[ "$status" -ne 2 ] && [ "$status" -ne 3 ] || {
  echo "the run failed (status $status):"; tail -n 20 "$out/run"/*.txt; exit 1
}
grep -q "dropping $percent % of the bus's packets" "$out/stdout.txt" ||
  { echo "no packet loss applied"; exit 1; }
"$build/bin/firas-summary" --json "$out/check.json" --log "$out/run/run.lcmlog" >/dev/null || true
python3 - "$out/check.json" "$mode" "$expect" "$status" "$out/stdout.txt" "$out/run/plant.txt" <<'PY'
import json, re, sys
path, mode, expect, status = sys.argv[1], sys.argv[2], sys.argv[3], int(sys.argv[4])
s = json.load(open(path))
print(f"{mode}, {expect}: exit {status}, outcome {s['outcome']}, {s['contact_ticks']} "
      f"contact ticks, limit margin {s['min_limit_margin']:.3f}, {s['watchdog_ticks']} "
      f"watchdog ticks, {s['states_again']} states offered again, {s['tick_gaps']} not logged")
assert s["contact_ticks"] == 0, "contact"
assert s["min_limit_margin"] >= 0, "a joint past its limit"
if expect == "reach":
    assert s["outcome"] == "done" and status == 0, "the goal was not reached"
    if mode == "lockstep":
        assert s["watchdog_ticks"] == 0, "the lockstep plant braked"
        assert s["states_again"] > 0, "no state offered again under loss"
else:
    said = [l for l in open(sys.argv[5]) if l.startswith("result:")]
    said += [l for l in open(sys.argv[6]) if "controller is silent" in l]
    assert said, "the run ended without saying why"
    print("it said:", said[-1].strip())
    if status != 0:
        assert re.search(r"failed|silent|timed out", said[-1]), "no reason given"
PY
