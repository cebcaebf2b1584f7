#!/usr/bin/env bash
# firas-summary --series: the per-state figures the plots draw are the
# summary's own (tools/metrics.c): their minima and counts are summary.json's,
# one entry per state it counted; the scenario read from the log gives the
# same summary as the file. Inside tools/netns.sh.
# usage: test_tools_series.sh BUILD SCENARIO
set -euo pipefail
build=$1 scenario=$2
root=$(cd "$(dirname "$0")/../.." && pwd)
out=$(mktemp -d "${TMPDIR:-/tmp}/firas-series.XXXXXX")
trap 'rm -rf "$out"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
FIRAS_BUILD_DIR=$build "$root/firas" run --no-render --watchdog-ms 500 --out "$out/run" "$scenario" \
  >"$out/stdout.txt" 2>&1 || { cat "$out/stdout.txt"; fail "./firas run"; }
rc=0
"$build/bin/firas-summary" --log "$out/run/run.lcmlog" --json "$out/fromlog.json" \
  --series "$out/series.json" >"$out/summary.txt" || rc=$?
[ "$rc" = 0 ] || fail "firas-summary --series: exit $rc"
cmp "$out/fromlog.json" "$out/run/summary.json" ||
  fail "the log's scenario and the file give different summaries"
rc=0
"$build/bin/firas-summary" --log "$out/missing.lcmlog" --series "$out/x.json" 2>"$out/err" || rc=$?
[ "$rc" = 2 ] && [ ! -e "$out/x.json" ] || fail "a missing log: exit $rc"
python3 - "$out/run/summary.json" "$out/series.json" <<'PY' || fail "series against summary"
import json, sys
s = json.load(open(sys.argv[1]))
d = json.load(open(sys.argv[2]))
ok = True
def check(what, cond):
    global ok
    print(("ok  " if cond else "BAD ") + what)
    ok &= bool(cond)
check("summary in the series is summary.json", d["summary"] == s)
n = s["states"]
for k in ("t", "tick", "q", "tau", "tool", "links", "limit_margin", "num_contacts",
          "max_penetration", "min_distance"):
    check(f"{k}: one entry per state ({len(d[k])} of {n})", len(d[k]) == n)
check("ticks increase", all(b > a for a, b in zip(d["tick"], d["tick"][1:])))
margins = [m for row in d["limit_margin"] for m in row]
check("min of limit_margin is min_limit_margin", min(margins) == s["min_limit_margin"])
cols = list(zip(*d["limit_margin"]))
check("joint_min_margin per joint", [min(c) for c in cols] == d["figures"]["joint_min_margin"])
check("states in contact", sum(c > 0 for c in d["num_contacts"]) == s["contact_ticks"])
check("deepest penetration", max(d["max_penetration"]) == s["max_penetration_m"])
dist = [x for x in d["min_distance"] if x is not None]
check("closest approach", min(dist) == s["min_distance_m"] == d["figures"]["min_true_distance_m"])
# The last link's tip and the tool: both on the last link, a fixed distance apart.
import math
gaps = [math.dist(l[-1][3:], t) for l, t in zip(d["links"], d["tool"])]
check("tool rigidly on the last link", max(gaps) - min(gaps) < 1e-9)
check("q0 axes, one per joint", len(d["q0_joint_axes"]) == len(d["q"][0]))
sys.exit(0 if ok else 1)
PY
echo ok
