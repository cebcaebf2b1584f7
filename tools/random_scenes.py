#!/usr/bin/env python3
"""The randomized suite: seeded obstacle scenes for Theta 4, RAM and the
seven-joint arm, each certified solvable by the global planner, then run
end to end with the strategic level and with execution alone.

For each arm, --count scenes are generated from --seed: a goal in the arm's
workspace, reachable (the planner's IK finds a configuration for it), and
one to four boxes, cylinders and spheres placed where they matter: near
the straight line from the tool to the goal, or on the arm's sweep (the
links along the obstacle-free joint-space path, from firas-certify). Each
scene is then certified by firas-certify (a collision-free joint-space
path with 1 cm of clearance, decision/planner.h). A scene that is not
certified has, as far as the planner can tell, no solution: it is counted
apart and not run (no failure of the controller). A scene whose start the
loader refuses or the planner finds within its margin is drawn again.

Each certified scene runs twice on the same file (`./firas run`, lockstep,
private bus): --mode strategic is the default run, --mode execution is
execution alone (`./firas run --no-unlock`; when `./firas run --help` does
not list that flag yet, both modes are the plain run and the output says
so). --mode strategic-no-goal-aware is the default run with the goal-aware
repulsion off (control.goal_radius 0, docs/goal_near_objects.md); --mode
goal runs it and then strategic on the same scenes: before and after. The outcome comes from the run's summary.json, which firas-summary
computes from the log alone (contacts and limit margins from the plant's
ARM_STATE, never from what a controller says of itself):

  reached  every op reached, no contact, every joint strictly inside its limits
  stalled  not reached, without contact or limit hit (with the strategic
           level: what its unlocking could not resolve, handed up)
  contact  the plant's collision detection saw a link touch an object
  limit    a joint reached its limit

and, among the stalled, the near misses: ops[0].final_distance_m of the
summary between the op's tolerance and NEAR_MISS_M (the arm held off a
clear goal by the field, docs/goal_near_objects.md).
Prints one line per scene and a table of totals per arm and mode with the
seed; --markdown FILE writes that table as the randomized-suite section of
FILE (docs/results.md), replacing the section if it is there. --check
exits 1 if any run ended in contact or at a limit. usage:
  random_scenes.py [--arm theta4|ram|arm7|all] [--seed S] [--count N]
                   [--mode strategic|execution|strategic-no-goal-aware|both|goal]
                   [--certify-time S]
                   [--certify-only] [--out DIR] [--check] [--markdown FILE]
"""
import argparse
import json
import math
import os
import random
import statistics
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "tools", "plot"))
import firasc  # noqa: E402  (the scenario through the C loader, the binaries)

FIRAS = os.path.join(ROOT, "firas")
# The field of forces the scenes run with (docs/scenarios.md); the rho_q
# fits every arm's ranges.
CONTROL = {"eta": 0.002, "influence": 0.12, "eta_q": 0.05, "rho_q": 0.3,
           "approach_speed": 0.3}
# Per arm: its file, whether it moves in the OXZ plane, the centre and the
# radii of the workspace shell goals are drawn in, objects per scene.
ARMS = {
    "theta4": {"file": "theta4.json", "planar": True, "centre": (0, 0, 0),
               "radii": (0.55, 1.15), "objects": (1, 3)},
    "ram": {"file": "ram.json", "planar": False, "centre": (0, 0, 0.2),
            "radii": (0.3, 0.7), "objects": (1, 4)},
    "arm7": {"file": "arm7.json", "planar": False, "centre": (0, 0, 0.34),
             "radii": (0.35, 0.85), "objects": (1, 4)},
}
OUTCOMES = ("reached", "stalled", "contact", "limit")
MODES = ("strategic", "execution", "strategic-no-goal-aware")
MODE_SETS = {"both": ("strategic", "execution"), "goal": ("strategic-no-goal-aware", "strategic")}
NEAR_MISS_M = 0.025  # a stalled run ending this close to the goal is a near miss, m
CLEAR_GOAL = 0.06  # an object's bounding sphere stays this far from the goal and the start tool, m
MARKER_BEGIN = "<!-- random_scenes.py: begin (./firas suite regenerates this section) -->"
MARKER_END = "<!-- random_scenes.py: end -->"


def certify(path, seed, time_s, json_out):
    """firas-certify's verdict on a scene file: (exit status, its JSON or None)."""
    proc = subprocess.run([firasc._bin("firas-certify"), "--seed", str(seed), "--time", str(time_s),
                           "--json", json_out, path], capture_output=True, text=True)
    if proc.returncode == 2 or not os.path.exists(json_out):
        return 2, proc.stderr.strip()
    with open(json_out) as f:
        return proc.returncode, json.load(f)


def draw_goal(rng, arm):
    c, (r0, r1) = arm["centre"], arm["radii"]
    r = rng.uniform(r0, r1)
    if arm["planar"]:
        a = rng.uniform(-0.3, 1.2)
        return [c[0] + r * math.cos(a), 0.0, c[2] + r * math.sin(a)]
    while True:
        yaw, z = rng.uniform(-math.pi, math.pi), rng.uniform(-0.3, 0.9)
        g = [c[0] + r * math.sqrt(1 - z * z) * math.cos(yaw),
             c[1] + r * math.sqrt(1 - z * z) * math.sin(yaw), c[2] + r * z]
        if g[2] > 0.05:
            return g


def anchor(rng, start, goal, sweep):
    """A point where an object matters: on the straight tool line, or on
    the arm's axis at a state of its obstacle-free sweep."""
    if rng.random() < 0.5 or not sweep:
        t = rng.uniform(0.25, 0.75)
        return [s + t * (g - s) for s, g in zip(start, goal)]
    pts = sweep[rng.randint(3, len(sweep) - 4)]
    segs = [(a, b) for a, b in zip(pts, pts[1:]) if math.dist(a, b) > 0.02]
    a, b = rng.choices(segs, weights=[math.dist(a, b) for a, b in segs])[0]
    t = rng.random()
    return [p + t * (q - p) for p, q in zip(a, b)]


def primitive(rng, centre, planar):
    """(a primitive in the file's keys, its bounding radius)."""
    kind = rng.choice(("box", "cylinder", "sphere"))
    if planar:  # across the arm's plane
        x, z = centre[0], centre[2]
        if kind == "box":
            a, c = rng.uniform(0.03, 0.07), rng.uniform(0.03, 0.07)
            return {"type": "box", "xyz": [x, 0, z], "rpy": [0, rng.uniform(-0.8, 0.8), 0],
                    "size": [a, 0.2, c]}, math.hypot(a, c)
        if kind == "cylinder":
            r = rng.uniform(0.03, 0.06)
            return {"type": "cylinder", "xyz": [x, 0, z], "rpy": [math.pi / 2, 0, 0],
                    "size": [r, 0.2]}, r
        r = rng.uniform(0.04, 0.08)
        return {"type": "sphere", "xyz": [x, 0, z], "size": [r]}, r
    rpy = [rng.uniform(-math.pi, math.pi) for _ in range(3)]
    if kind == "box":
        s = [rng.uniform(0.03, 0.08) for _ in range(3)]
        return {"type": "box", "xyz": centre, "rpy": rpy, "size": s}, math.hypot(*s)
    if kind == "cylinder":
        r, h = rng.uniform(0.03, 0.06), rng.uniform(0.05, 0.15)
        return {"type": "cylinder", "xyz": centre, "rpy": rpy, "size": [r, h]}, math.hypot(r, h)
    r = rng.uniform(0.04, 0.09)
    return {"type": "sphere", "xyz": centre, "size": [r]}, r


def place_objects(rng, arm, start, goal, sweep):
    objects = []
    for k in range(rng.randint(*arm["objects"])):
        for _ in range(50):
            c = anchor(rng, start, goal, sweep)
            off = [rng.gauss(0, 1) for _ in range(3)]
            if arm["planar"]:
                off[1] = 0.0
            n, u = math.sqrt(sum(v * v for v in off)) or 1.0, rng.uniform(0, 0.1)
            c = [p + u * v / n for p, v in zip(c, off)]
            prim, bound = primitive(rng, c, arm["planar"])
            if min(math.dist(prim["xyz"], goal), math.dist(prim["xyz"], start)) > bound + CLEAR_GOAL:
                objects.append({"name": f"o{k}", "primitives": [prim]})
                break
    return objects


def write(sc, path):
    with open(path, "w") as f:
        json.dump(sc, f, indent=1)


def make_scene(rng, arm, base, tmp, tag, seed):
    """A scene with a reachable goal and its objects: (scene, path), or
    the reason to draw it again ("unreachable", "near": within 0.3 m of
    the start tool)."""
    sc = json.loads(json.dumps(base))
    sc["name"] = tag
    sc["plan"] = [{"op": "move", "goal": draw_goal(rng, arm), "tolerance": 0.01, "timeout": 60}]
    path = os.path.join(tmp, tag + ".json")
    write(sc, path)
    rc, free = certify(path, seed, 0.5, path + ".free.json")
    if rc != 0:
        return "unreachable"  # no goal configuration even without objects
    sweep = free["ops"][0]["sweep"]
    start, goal = sweep[0][-1], sc["plan"][0]["goal"]
    if math.dist(start, goal) < 0.3:
        return "near"
    sc["objects"] = place_objects(rng, arm, start, goal, sweep)
    write(sc, path)
    return sc, path


def classify(summary):
    if summary.get("contact_ticks", 0) > 0:
        return "contact"
    if summary.get("min_limit_margin", 1) <= 0:
        return "limit"
    if summary.get("outcome") == "done":
        return "reached"
    return "stalled"


def near_miss(summary):
    """Stalled within NEAR_MISS_M of the goal but outside its tolerance."""
    op = (summary.get("ops") or [{}])[0]
    d, tol = op.get("final_distance_m", math.nan), op.get("tolerance_m", 0)
    return classify(summary) == "stalled" and tol < d <= NEAR_MISS_M


def without_goal_aware(path):
    """A copy of the scene file with control.goal_radius 0: its path."""
    with open(path) as f:
        sc = json.load(f)
    sc["control"]["goal_radius"] = 0
    out = path[:-len(".json")] + "_no_goal_aware.json"
    write(sc, out)
    return out


def no_unlock_flag():
    """['--no-unlock'] once ./firas run knows it (the strategic level), else []."""
    proc = subprocess.run([FIRAS, "run", "--help"], capture_output=True, text=True)
    return ["--no-unlock"] if "--no-unlock" in proc.stdout else []


def run_scene(path, out, extra):
    # No frames (not looked at here); a watchdog that a loaded machine's
    # scheduling cannot trip (these runs judge avoidance, not the watchdog).
    proc = subprocess.run([FIRAS, "run", "--no-render", "--watchdog-ms", "500", "--out", out]
                          + extra + [path], stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                          text=True)
    summary_path = os.path.join(out, "summary.json")
    if proc.returncode == 2 or not os.path.exists(summary_path):
        sys.exit(f"random_scenes: {path} left no summary (status {proc.returncode}):\n{proc.stdout}")
    with open(summary_path) as f:
        return json.load(f)


def describe(summary):
    t = summary["tasks"][-1] if summary["tasks"] else {}
    return (f"{classify(summary)} (error {1e3 * t.get('final_distance_m', math.nan):.1f} mm, "
            f"closest {1e3 * summary.get('min_distance_m', math.nan):.1f} mm, "
            f"limit margin {summary['min_limit_margin']:.3f})")


def certified_scene(rng, name, arm, base, tmp, i, args, stats):
    """Draws scene i until the loader and the planner take its start:
    (path, certify JSON, certified?)."""
    for k in range(1000):
        made = make_scene(rng, arm, base, tmp, f"{name}_{i}_{k}", args.seed)
        if isinstance(made, str):
            stats["redrawn"][made] += 1
            continue
        rc, cert = certify(made[1], args.seed, args.certify_time, made[1] + ".cert.json")
        if rc == 2 or cert["ops"][0]["outcome"] == "start_invalid":
            stats["redrawn"]["start"] += 1  # the start touches an object, or is within the margin
            continue
        return made[1], cert, rc == 0
    sys.exit(f"random_scenes: {name} scene {i}: 1000 draws, none usable")


def run_arm(name, args, extra, results):
    arm = ARMS[name]
    base = firasc.scenario_file(os.path.join(ROOT, "scenarios", arm["file"]))
    base["control"].update(CONTROL)
    rng = random.Random(f"{args.seed}:{name}")
    tmp = os.path.join(args.out, name)
    os.makedirs(tmp, exist_ok=True)
    stats = {"redrawn": dict.fromkeys(("unreachable", "near", "start"), 0), "uncertified": 0,
             "detour": 0, "plan_times": [], "run_s": [],
             "counts": {m: dict.fromkeys(OUTCOMES + ("near",), 0) for m in args.modes}}
    for i in range(args.count):
        path, cert, ok = certified_scene(rng, name, arm, base, tmp, i, args, stats)
        op = cert["ops"][0]
        stats["plan_times"].append(op["planning_time_s"])
        stats["detour"] += len(op["waypoints"]) > 2
        head = f"{name} scene {i}: "
        if not ok:
            stats["uncertified"] += 1
            print(head + f"NOT certified ({op['outcome']}, {op['planning_time_s']:.2f} s): not run",
                  flush=True)
            continue
        if args.certify_only:
            print(head + f"certified in {op['planning_time_s']:.3f} s", flush=True)
            continue
        parts = []
        for mode in args.modes:
            t0 = time.monotonic()
            p = without_goal_aware(path) if mode == "strategic-no-goal-aware" else path
            s = run_scene(p, os.path.join(tmp, f"run{i}_{mode}"), extra[mode])
            stats["run_s"].append(time.monotonic() - t0)
            stats["counts"][mode][classify(s)] += 1
            stats["counts"][mode]["near"] += near_miss(s)
            parts.append(f"{mode}: {describe(s)}")
        print(head + f"certified in {op['planning_time_s']:.3f} s ({len(op['waypoints'])} waypoints); "
              + "; ".join(parts), flush=True)
    results[name] = stats


def pct(v, n):
    return f"{v} ({100 * v / n:.0f}%)" if n else "0"


def table(results, args, same):
    """The totals as markdown lines."""
    lines = [f"Seed {args.seed}, {args.count} scenes generated per arm, certified by "
             f"firas-certify (margin 1 cm, {args.certify_time:g} s per scene)."
             + (" The strategic level is not in the runs yet (`./firas run` has no "
                "`--no-unlock`): both modes are the same run of firas-plan." if same else ""),
             "",
             "| arm | mode | seed | generated | not certified (not run) | run | reached | "
             f"stalled (handed up) | of which near misses (tolerance < error <= {1e3 * NEAR_MISS_M:g} mm) "
             "| contact | limit hit |",
             "|---|---|---|---|---|---|---|---|---|---|---|"]
    for name, st in results.items():
        for mode in args.modes:
            c = st["counts"][mode]
            n = sum(c[k] for k in OUTCOMES)
            lines.append(f"| {name} | {mode} | {args.seed} | {args.count} | {st['uncertified']} | {n} | "
                         + " | ".join(pct(c[k], n) for k in OUTCOMES[:2] + ("near",) + OUTCOMES[2:])
                         + " |")
    lines += ["", "Drawn again before certification (not counted among the scenes): a goal "
              "the planner's IK cannot reach even without objects, a goal within 0.3 m of the "
              "start, a start that touches an object or is within the margin of one.", "",
              "| arm | planner time per scene: median (s) | p95 (s) | max (s) | "
              "certified path with a detour (> 2 waypoints: the objects are in the way) | "
              "drawn again: goal out of reach | goal near the start | start not clear |",
              "|---|---|---|---|---|---|---|---|"]
    for name, st in results.items():
        t = sorted(st["plan_times"]) or [math.nan]
        p95 = t[min(len(t) - 1, int(math.ceil(0.95 * len(t))) - 1)]
        r = st["redrawn"]
        ok = args.count - st["uncertified"]
        lines.append(f"| {name} | {statistics.median(t):.3f} | {p95:.3f} | {t[-1]:.3f} | "
                     f"{pct(st['detour'], ok)} | {r['unreachable']} | {r['near']} | {r['start']} |")
    return lines


GOAL_BEGIN = "<!-- random_scenes.py: goal begin (--mode goal regenerates this part) -->"
GOAL_END = "<!-- random_scenes.py: goal end -->"


def between(text, begin, end):
    """(before, inside, after) of the first begin ... end of text, or None."""
    if begin not in text or end not in text.split(begin, 1)[1]:
        return None
    head, rest = text.split(begin, 1)
    inside, tail = rest.split(end, 1)
    return head, inside, tail


def suite_section(lines, args):
    return ["## The randomized suite", "",
            f"`./firas suite --seed {args.seed} --count {args.count} --arm {args.arm} --markdown` "
            "(tools/random_scenes.py): obstacle scenes with boxes, cylinders and spheres "
            "placed on the tool's straight path or the arm's sweep, each certified "
            "solvable by the global planner (OMPL's RRTConnect in joint space, "
            "decision/planner.h) before it runs; a scene not certified is counted apart "
            "and not run. Outcomes from each run's log (the plant's contacts and joint "
            "margins).", ""] + lines


def goal_section(lines, args):
    return ["### A clear goal near objects: before and after the goal-aware repulsion", "",
            f"`python3 tools/random_scenes.py --mode goal --seed {args.seed} --count {args.count} "
            f"--arm {args.arm} --markdown docs/results.md`: the same certified scenes run with "
            "the strategic level, first with the goal-aware repulsion off (control.goal_radius "
            "0: the law as it was), then on (the default, 0.1 m; "
            "docs/goal_near_objects.md). A near miss is a run that ends stalled within "
            f"{1e3 * NEAR_MISS_M:g} mm of the goal but outside its tolerance (10 mm): the "
            "arm held off a goal it can rest at.", ""] + lines


def write_markdown(path, lines, args):
    """The suite's section of path (docs/results.md), which holds the goal
    part (--mode goal) at its end; each mode replaces only its own part."""
    text = open(path).read() if os.path.exists(path) else ""
    outer = between(text, MARKER_BEGIN, MARKER_END)
    if outer is None:
        text = text.rstrip("\n") + "\n\n" + MARKER_BEGIN + "\n" + MARKER_END + "\n"
        outer = between(text, MARKER_BEGIN, MARKER_END)
    head, inside, tail = outer
    part = between(inside, GOAL_BEGIN, GOAL_END)
    suite, goal = (part[0], GOAL_BEGIN + part[1] + GOAL_END + "\n") if part else (inside, "")
    if args.mode == "goal":
        goal = "\n".join([GOAL_BEGIN] + goal_section(lines, args) + [GOAL_END]) + "\n"
    else:
        suite = "\n" + "\n".join(suite_section(lines, args)) + "\n"
    text = head + MARKER_BEGIN + (suite if suite.strip() else "\n") + ("\n" + goal if goal else "") + MARKER_END + tail
    with open(path, "w") as f:
        f.write(text)
    print(f"wrote the randomized-suite section of {path}")


def parse():
    ap = argparse.ArgumentParser(description="the randomized suite (see the file's docstring)")
    ap.add_argument("--arm", choices=list(ARMS) + ["all"], default="theta4")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--count", type=int, default=36, help="scenes generated per arm")
    ap.add_argument("--mode", choices=list(MODES) + list(MODE_SETS), default="both")
    ap.add_argument("--certify-time", type=float, default=2.0, help="planner time per scene, s")
    ap.add_argument("--out", help="keep the scenes and runs here")
    ap.add_argument("--check", action="store_true")
    ap.add_argument("--certify-only", action="store_true",
                    help="generate and certify the scenes, run none")
    ap.add_argument("--markdown", metavar="FILE")
    args = ap.parse_args()
    if args.count < 1 or args.seed < 1 or not args.certify_time > 0:
        ap.error("--count and --seed must be >= 1, --certify-time > 0")
    args.modes = MODE_SETS.get(args.mode, (args.mode,))
    args.out = args.out or tempfile.mkdtemp(prefix="firas-random.")
    return args


def main():
    args = parse()
    flag = no_unlock_flag()
    extra = {"strategic": [], "execution": flag, "strategic-no-goal-aware": []}
    same = not flag and "execution" in args.modes
    if same and len(args.modes) > 1:
        print("random_scenes: ./firas run has no --no-unlock yet: both modes are the same run")
    results = {}
    for name in (ARMS if args.arm == "all" else [args.arm]):
        run_arm(name, args, extra, results)
    lines = table(results, args, same)
    print("\n".join(lines))
    print(f"scenes and runs in {args.out}")
    if args.markdown:
        write_markdown(args.markdown, lines, args)
    bad = sum(st["counts"][m]["contact"] + st["counts"][m]["limit"]
              for st in results.values() for m in args.modes)
    if args.check and bad:
        sys.exit(1)


if __name__ == "__main__":
    main()
