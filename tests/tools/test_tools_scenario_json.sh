#!/usr/bin/env bash
# firas-scenario-check --json: the dump holds the file's values as the
# loader reads them (defaults filled in, PSPs placed), from a file or from
# stdin; a file the loader rejects gives its one error line, exit 2 and no
# dump. usage: test_tools_scenario_json.sh CHECK OBJECTS.json THETA4.json BAD.json
set -uo pipefail
check=$1 objects=$2 theta4=$3 bad=$4
tmp=$(mktemp -d "${TMPDIR:-/tmp}/firas-scn-json.XXXXXX")
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; exit 1; }

"$check" --json "$objects" >"$tmp/objects.dump" || fail "--json $objects"
"$check" --json - <"$objects" >"$tmp/stdin.dump" || fail "--json - <$objects"
"$check" --json <"$objects" >"$tmp/noarg.dump" || fail "--json <$objects"
"$check" --json "$theta4" >"$tmp/theta4.dump" || fail "--json $theta4"
cmp -s "$tmp/objects.dump" "$tmp/stdin.dump" || fail "stdin and file dumps differ"
cmp -s "$tmp/objects.dump" "$tmp/noarg.dump" || fail "no-argument and file dumps differ"

python3 - "$objects" "$tmp/objects.dump" "$theta4" "$tmp/theta4.dump" <<'PY' || fail "dump contents"
import json, math, sys
f = json.load(open(sys.argv[1]))
d = json.load(open(sys.argv[2]))
def eq(what, got, want):
    if isinstance(want, list):
        ok = len(got) == len(want) and all(math.isclose(g, w, rel_tol=0, abs_tol=1e-15)
                                           for g, w in zip(got, want))
    elif isinstance(want, float) or isinstance(want, int) and not isinstance(want, bool):
        ok = math.isclose(got, want, rel_tol=0, abs_tol=1e-15)
    else:
        ok = got == want
    print(("ok  " if ok else "BAD ") + f"{what}: {got!r} (file: {want!r})")
    return ok
ok = True
ok &= eq("name", d["name"], f["name"])
ok &= eq("gravity", d["gravity"], f["gravity"])
ok &= eq("base", d["base"], f["arm"]["base"])
ok &= eq("tool", d["tool"], f["arm"]["tool"])
ok &= eq("q0", d["q0"], f["initial"]["q"])
for i, (dj, fj) in enumerate(zip(d["joints"], f["arm"]["joints"])):
    for k in ("name", "type", "origin", "axis"):
        ok &= eq(f"joints[{i}].{k}", dj[k], fj[k])
    for k in ("lower", "upper", "effort", "velocity"):
        ok &= eq(f"joints[{i}].{k}", dj[k], fj["limits"][k])
    for k in ("mass", "com"):
        ok &= eq(f"joints[{i}].{k}", dj[k], fj["link"][k])
    ok &= eq(f"joints[{i}].start", dj["start"], fj["link"]["shape"].get("start", [0, 0, 0]))
    ok &= eq(f"joints[{i}].tip", dj["tip"], fj["link"]["shape"]["tip"])
    ok &= eq(f"joints[{i}].radius", dj["radius"], fj["link"]["shape"]["radius"])
    ok &= eq(f"joints[{i}].inertia_given", dj["inertia_given"], "inertia" in fj["link"])
    ok &= eq(f"joints[{i}].inertia has 6", len(dj["inertia"]), 6)
ok &= eq("joints", len(d["joints"]), len(f["arm"]["joints"]))
c, fc = d["control"], f["control"]
for k in ("kp", "xi1", "xi2", "potential", "eta", "influence", "eta_q", "approach_speed"):
    ok &= eq(f"control.{k}", c[k], fc[k])
ok &= eq("control.rho_q (joint's own)", c["rho_q"], [f["arm"]["joints"][0]["limits"]["rho_q"]])
ok &= eq("control.stall_time_s (default)", c["stall_time_s"], 0.5)
ok &= eq("objects", len(d["objects"]), len(f["objects"]))
for i, (do, fo) in enumerate(zip(d["objects"], f["objects"])):
    ok &= eq(f"objects[{i}].name", do["name"], fo["name"])
    ok &= eq(f"objects[{i}].eta", do["eta"], fo.get("eta", fc["eta"]))
    ok &= eq(f"objects[{i}].influence", do["influence"], fo.get("influence", fc["influence"]))
    ok &= eq(f"objects[{i}].contact", do["contact"], fo.get("contact", "physical"))
    for kind in ("primitives", "voids"):
        ok &= eq(f"objects[{i}].{kind}", len(do[kind]), len(fo.get(kind, [])))
        for m, (dp, fp) in enumerate(zip(do[kind], fo.get(kind, []))):
            w = f"objects[{i}].{kind}[{m}]"
            ok &= eq(w + ".type", dp["type"], fp["type"])
            ok &= eq(w + ".xyz", dp["pose"]["xyz"], fp["xyz"])
            ok &= eq(w + ".rpy", dp["pose"]["rpy"], fp.get("rpy", [0, 0, 0]))
            s = fp["size"]
            want = {"sphere": s * 3, "cylinder": s + s[:1], "cone": s + s[:1]}.get(fp["type"], s)
            ok &= eq(w + ".size", dp["size"], want)
            ok &= eq(w + ".exponents", dp["exponents"], fp.get("exponents", [0, 0, 0]))
ok &= eq("psps_given", d["psps_given"], True)
ok &= eq("psps", [p["link"] for p in d["psps"]], [0, 0])
for k, (dp, fp) in enumerate(zip(d["psps"], f["psps"])):
    ok &= eq(f"psps[{k}].point", dp["point"], fp["point"])
    ok &= eq(f"psps[{k}].radius", dp["radius"], fp["radius"])
for k, (dp, fp) in enumerate(zip(d["plan"], f["plan"])):
    ok &= eq(f"plan[{k}].op", dp["op"], fp["op"])
    ok &= eq(f"plan[{k}].goal", dp["goal"], fp["goal"])
    ok &= eq(f"plan[{k}].tolerance", dp["tolerance"], fp["tolerance"])
    ok &= eq(f"plan[{k}].timeout_s", dp["timeout_s"], fp["timeout"])
    ok &= eq(f"plan[{k}].rest_speed (default)", dp["rest_speed"], 0.002)
    for key, want in (("hold_s", 0), ("path", []), ("path_tolerance", []), ("via", []),
                      ("posture_gain", 0), ("unlock_attempts", 6), ("unlock_time_s", 30)):
        ok &= eq(f"plan[{k}].{key} (default)", dp[key], want)
    ok &= eq(f"plan[{k}].attitude.kind (default)", dp["attitude"]["kind"], "none")
ok &= eq("sim.dt_s", d["sim"]["dt_s"], f["sim"]["dt"])
ok &= eq("sim.watchdog_s (default)", d["sim"]["watchdog_s"], 0.02)
ok &= eq("camera.given", d["camera"]["given"], False)
# theta4: no psps key, so the loader placed them; a scalar kp; no objects.
t = json.load(open(sys.argv[4]))
ok &= eq("theta4 psps_given", t["psps_given"], False)
ok &= eq("theta4 placed PSPs on every link", sorted({p["link"] for p in t["psps"]}), [0, 1, 2, 3])
ok &= eq("theta4 objects", t["objects"], [])
ok &= eq("theta4 control.rho_q (default)", t["control"]["rho_q"], [0.2] * 4)
sys.exit(0 if ok else 1)
PY

# A link's shape.start, given: in the dump as written (theta4's first link).
python3 - "$theta4" >"$tmp/start.json" <<'PY' || fail "writing the start variant"
import json, sys
f = json.load(open(sys.argv[1]))
f["arm"]["joints"][0]["link"]["shape"]["start"] = [0, 0, 0.01]
print(json.dumps(f))
PY
"$check" --json "$tmp/start.json" >"$tmp/start.dump" || fail "--json with shape.start"
python3 -c 'import json, sys; s = json.load(open(sys.argv[1]))["joints"][0]["start"]
sys.exit(0 if s == [0, 0, 0.01] else 1)' "$tmp/start.dump" || fail "joints[0].start not in the dump"

# Rejected: the loader's line, exit 2, nothing on stdout; from stdin too.
for src in file stdin; do
  rc=0
  if [ $src = file ]; then
    "$check" --json "$bad" >"$tmp/out" 2>"$tmp/err" || rc=$?
    name=$bad
  else
    "$check" --json - <"$bad" >"$tmp/out" 2>"$tmp/err" || rc=$?
    name=/dev/stdin
  fi
  cat "$tmp/err"
  [ "$rc" = 2 ] || fail "$src: exit $rc for a bad scenario, expected 2"
  [ ! -s "$tmp/out" ] || fail "$src: a dump of a bad scenario"
  [ "$(wc -l <"$tmp/err")" = 1 ] || fail "$src: expected one error line"
  grep -qF "$name: arm.joints[0].link.mass: expected a number > 0" "$tmp/err" ||
    fail "$src: not the loader's line"
done
rc=0
"$check" --json "$objects" "$theta4" >/dev/null 2>&1 || rc=$?
[ "$rc" = 2 ] || fail "--json with two files: exit $rc, expected 2"
echo "ok"
