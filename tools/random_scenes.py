#!/usr/bin/env python3
"""Randomized obstacle scenes for a planar arm, run end to end.

Generates N seeded scenes: Theta 4 (scenarios/theta4.json) with boxes and
cylinders placed between its tool and the goal, runs each through
`./firas run` (lockstep, private bus) and classifies the outcome from the
run's summary.json, which firas-summary computes from the log alone (the
scenes are written as files; the base is read once the C loader accepts it):

  reached  goal reached, no contact, every joint strictly inside its limits
  stall    plan failed without contact or limit hit (a local minimum: the
           strategic level's business, expected here)
  contact  the plant's collision detection saw a link touch an object
  limit    a joint reached its limit

Prints one line per scene and the totals; with --check, exits 1 if any
scene ended in contact or at a limit. usage:
  random_scenes.py [--seed S] [--count N] [--out DIR] [--check]
"""
import argparse
import json
import math
import os
import random
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "tools", "plot"))
import firasc  # noqa: E402  (the scenario through the C loader)

FIRAS = os.path.join(ROOT, "firas")
# Theta 4 at its initial configuration: tool and base in the OXZ plane.
START = (0.895, 0.777)
# The field of forces the scenes run with (docs/scenarios.md).
CONTROL = {"eta": 0.002, "influence": 0.12, "eta_q": 0.05, "rho_q": 0.3,
           "approach_speed": 0.3}


def make_scene(rng, base):
    sc = json.loads(json.dumps(base))
    # A goal in the arm's reachable annulus, away from the start.
    while True:
        r = rng.uniform(0.55, 1.15)
        a = rng.uniform(-0.3, 1.2)
        goal = (r * math.cos(a), r * math.sin(a))
        if math.dist(goal, START) > 0.4:
            break
    objects = []
    for k in range(rng.randint(1, 3)):
        t = rng.uniform(0.3, 0.7)
        cx = START[0] + t * (goal[0] - START[0])
        cz = START[1] + t * (goal[1] - START[1])
        # Off the straight line by up to 15 cm either side.
        nx, nz = -(goal[1] - START[1]), goal[0] - START[0]
        n = math.hypot(nx, nz)
        off = rng.uniform(-0.15, 0.15)
        cx += off * nx / n
        cz += off * nz / n
        if rng.random() < 0.5:
            prim = {"type": "box", "xyz": [cx, 0, cz], "rpy": [0, rng.uniform(-0.8, 0.8), 0],
                    "size": [rng.uniform(0.03, 0.07), 0.2, rng.uniform(0.03, 0.07)]}
        else:
            # Axis along y, across the arm's plane.
            prim = {"type": "cylinder", "xyz": [cx, 0, cz], "rpy": [math.pi / 2, 0, 0],
                    "size": [rng.uniform(0.03, 0.06), 0.2]}
        objects.append({"name": f"o{k}", "primitives": [prim]})
    sc["name"] = "random"
    sc["objects"] = objects
    sc["plan"] = [{"op": "move", "goal": [goal[0], 0, goal[1]], "tolerance": 0.01,
                   "timeout": 10}]
    return sc


def classify(summary):
    if summary.get("contact_ticks", 0) > 0:
        return "contact"
    if summary.get("min_limit_margin", 1) <= 0:
        return "limit"
    if summary.get("outcome") == "done":
        return "reached"
    return "stall"


def run_scene(sc, tmp, i):
    path = os.path.join(tmp, f"scene{i}.json")
    with open(path, "w") as f:
        json.dump(sc, f, indent=1)
    out = os.path.join(tmp, f"out{i}")
    # No frames (not looked at here); a watchdog that a loaded machine's
    # scheduling cannot trip (these runs judge avoidance, not the watchdog).
    proc = subprocess.run([FIRAS, "run", "--no-render", "--watchdog-ms", "500",
                           "--out", out, path], stdout=subprocess.PIPE,
                          stderr=subprocess.STDOUT, text=True)
    if proc.returncode == 2:
        return None, proc.stdout  # the loader refused it (e.g. start inside an object)
    summary_path = os.path.join(out, "summary.json")
    if not os.path.exists(summary_path):
        sys.exit(f"random_scenes: scene {i} left no summary:\n{proc.stdout}")
    with open(summary_path) as f:
        return json.load(f), proc.stdout


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--count", type=int, default=36)
    ap.add_argument("--out", help="keep the scenes and runs here")
    ap.add_argument("--check", action="store_true")
    args = ap.parse_args()
    base = firasc.scenario_file(os.path.join(ROOT, "scenarios", "theta4.json"))
    base["control"].update(CONTROL)
    rng = random.Random(args.seed)
    tmp = args.out or tempfile.mkdtemp(prefix="firas-random.")
    os.makedirs(tmp, exist_ok=True)
    counts = {"reached": 0, "stall": 0, "contact": 0, "limit": 0}
    i = refused = 0
    while sum(counts.values()) < args.count:
        sc = make_scene(rng, base)
        summary, text = run_scene(sc, tmp, i)
        i += 1
        if summary is None:
            refused += 1
            if refused > 10 * args.count:
                sys.exit("random_scenes: the loader refused too many scenes:\n" + text)
            continue
        c = classify(summary)
        counts[c] += 1
        t = summary["tasks"][0] if summary["tasks"] else {}
        print(f"scene {i - 1}: {c:8s} final error {1e3 * t.get('final_distance_m', float('nan')):7.1f} mm, "
              f"closest approach {1e3 * summary.get('min_distance_m', float('nan')):6.1f} mm, "
              f"limit margin {summary['min_limit_margin']:.3f}", flush=True)
    n = sum(counts.values())
    print(f"{n} scenes (seed {args.seed}, {refused} refused by the loader): "
          + ", ".join(f"{k} {v} ({100 * v / n:.0f}%)" for k, v in counts.items()))
    if args.check and (counts["contact"] or counts["limit"]):
        sys.exit(1)


if __name__ == "__main__":
    main()
