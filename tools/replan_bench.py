#!/usr/bin/env python3
"""The decision level's global replanning, measured on the trap scenes.

For each scene, N whole runs (./firas run --no-render, each on its own
private bus), planner seed 1..N (the scenario's mission.plan_seed). In
trap and wall the strategic level's unlocking is switched off in the
scene's copy (plan[k].unlock.attempts 0), so that every lock goes up to
decision at once; deep_trap runs as shipped (strategic tries first). Per
scene: the replans, their planning time (median, p95: decision's own
measure of the OMPL call, its line in decision.txt), how many found a
path, the margin the plans kept (planner budget and margin as the scene
gives, default 2 s and 10 mm, loosened at a start within it), and how
often the field then followed the via-points to the goal (the run's
verdict from its log: summary.json outcome "done", i.e. MISSION_STATUS
DONE and every op's end within its tolerance by the model), contacts.

usage: tools/replan_bench.py [--runs N] [-j J] [--scenes a,b,c] [--margin M] [--markdown]
"""
import argparse
import concurrent.futures as cf
import json
import os
import re
import statistics
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SCENES = {"trap": True, "wall": True, "deep_trap": False}  # name: unlocking off
PLANNED = re.compile(r"replan \d+: planned in ([0-9.]+) s: (\d+) waypoints, (\d+) via-points, "
                     r"margin ([0-9.]+) mm")
NOT_PLANNED = re.compile(r"planner: (\w+) in ([0-9.]+) s .*margin ([0-9.]+) mm")


def one_run(name, unlock_off, seed, work, margin=None):
    sc = json.load(open(os.path.join(ROOT, "scenarios", name + ".json")))
    sc.setdefault("mission", {})["plan_seed"] = seed
    if margin is not None:
        sc["mission"]["plan_margin"] = margin
    if unlock_off:
        for op in sc["plan"]:
            op["unlock"] = {"attempts": 0}
    out = os.path.join(work, "%s-%d" % (name, seed))
    os.makedirs(out, exist_ok=True)
    path = os.path.join(out, "in.json")
    json.dump(sc, open(path, "w"))
    st = subprocess.run([os.path.join(ROOT, "firas"), "run", "--no-render", "--watchdog-ms", "500",
                         "--out", out, path], stdout=subprocess.DEVNULL,
                        stderr=subprocess.DEVNULL).returncode
    text = open(os.path.join(out, "decision.txt")).read() if os.path.exists(
        os.path.join(out, "decision.txt")) else ""
    plans = [(float(m.group(1)), True, float(m.group(4))) for m in PLANNED.finditer(text)]
    plans += [(float(m.group(2)), False, float(m.group(3))) for m in NOT_PLANNED.finditer(text)]
    try:
        s = json.load(open(os.path.join(out, "summary.json")))
    except (OSError, ValueError):
        s = {}
    return {"status": st, "plans": plans, "done": s.get("outcome") == "done",
            "contacts": s.get("contact_ticks", -1)}


def pct(v, p):
    v = sorted(v)
    return v[min(len(v) - 1, int(round(p / 100.0 * (len(v) - 1))))] if v else float("nan")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--runs", type=int, default=10)
    ap.add_argument("-j", type=int, default=2)
    ap.add_argument("--scenes", default=",".join(SCENES))
    ap.add_argument("--markdown", action="store_true")
    ap.add_argument("--margin", type=float, help="mission.plan_margin, m (default: the scene's)")
    a = ap.parse_args()
    names = a.scenes.split(",")
    rows = []
    with tempfile.TemporaryDirectory(prefix="firas-replan-bench.") as work, \
            cf.ThreadPoolExecutor(a.j) as ex:
        jobs = {n: [ex.submit(one_run, n, SCENES.get(n, False), s, work, a.margin)
                    for s in range(1, a.runs + 1)] for n in names}
        for n in names:
            res = [j.result() for j in jobs[n]]
            plans = [p for r in res for p in r["plans"]]
            times = [p[0] for p in plans]
            found = [p for p in plans if p[1]]
            replanned = [r for r in res if r["plans"]]
            followed = [r for r in replanned if r["done"]]
            rows.append((n, len(res), len(plans), statistics.median(times) if times else float("nan"),
                         pct(times, 95), len(found), min((p[2] for p in found), default=float("nan")),
                         statistics.median([p[2] for p in found]) if found else float("nan"),
                         len(followed), len(replanned), sum(max(r["contacts"], 0) for r in res)))
    head = ("scene", "runs", "replans", "plan median s", "plan p95 s", "found",
            "margin min mm", "margin median mm", "followed to goal", "contact ticks")
    if a.markdown:
        print("| " + " | ".join(head) + " |")
        print("|" + "---|" * len(head))
    for r in rows:
        cells = [r[0], str(r[1]), str(r[2]), "%.3f" % r[3], "%.3f" % r[4], "%d/%d" % (r[5], r[2]),
                 "%.1f" % r[6], "%.1f" % r[7], "%d/%d" % (r[8], r[9]), str(r[10])]
        if a.markdown:
            print("| " + " | ".join(cells) + " |")
        else:
            print("  ".join("%s %s" % (h, c) for h, c in zip(head, cells)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
