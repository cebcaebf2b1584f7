#!/usr/bin/env python3
"""The randomized suite (./firas suite): seeded obstacle scenes for Theta 4,
RAM and the seven-joint arm, each certified solvable by the global planner,
then run end to end by each level of the hierarchy in turn.

Scenes. For each arm, --count scenes are generated from --seed: a goal in
the arm's workspace, reachable (the planner's IK finds a configuration for
it), and one to four boxes, cylinders and spheres placed where they
matter: near the straight line from the tool to the goal, or on the arm's
sweep (the links along the obstacle-free joint-space path, from
firas-certify). Each scene is then certified by firas-certify (a
collision-free joint-space path with 1 cm of clearance, decision/planner.h).
A scene that is not certified has, as far as the planner can tell, no
solution: it is counted apart and not run (no failure of the controller). A
scene whose start the loader refuses or the planner finds within its margin
is drawn again. Each arm's scenes are drawn in order from the seed alone:
scene i of an arm is the same whatever --count (> i), -j or the other arms.

Columns (--mode; the default, all, runs the three on the same scene file):
  execution  execution alone: `./firas run --no-unlock --full-field
             --no-replan`: every object and PSP of the scenario in the task
             (no active set), a lock ends the op at once (no unlocking) and
             decision does not plan around it
  strategic  + strategic: `./firas run --no-replan`: the active set,
             staging, unlocking; a lock it cannot resolve ends the op
  decision   + decision, the full hierarchy: `./firas run`; decision plans
             around a lock strategic hands up (issue 9)
A flag `./firas run --help` does not list is left out, and the output says
which columns are then the same run (decision equals strategic until
firas-decision knows --no-replan). --mode strategic-no-goal-aware is the
strategic column with control.goal_radius 0 (docs/goal_near_objects.md);
--mode goal runs it and the strategic column: before and after.

Runs. Every run is a lockstep `./firas run` on a private bus of its own:
its environment carries neither FIRAS_IN_NETNS nor LCM_DEFAULT_URL, so
./firas run puts it in a fresh network namespace (tools/netns.sh: loopback
only, ttl=0) even when the suite itself runs inside one (the ctest). -j N
runs N at a time (default: the machine's cores). The scenes are generated
and certified first (the arms side by side), then run; the output is in
scene order whatever N: only the wall times in [brackets] depend on it.

Outcomes, from the run's summary.json, which firas-summary computes from the
log alone (contacts and limit margins from the plant's ARM_STATE, never
from what a controller says of itself):

  reached  every op reached, no contact, every joint strictly inside its limits
  stalled  not reached, without contact or limit hit (what the levels in
           the run could not resolve)
  contact  the plant's collision detection saw a link touch an object
  limit    a joint reached its limit

and, among the stalled, the near misses: ops[0].final_distance_m between
the op's tolerance and NEAR_MISS_M (docs/goal_near_objects.md). A run whose
./firas run exits 3 or more (a process failed) is counted apart as well.
Prints one line per scene, then per arm the columns side by side, every
scene not reached in each column with its reason, and the certification's
figures; --markdown FILE writes them as the randomized-suite section of FILE
(docs/results.md), replacing that section. --check exits 1 if any run ended
in contact, at a limit, with a process failed or with tick gaps in its
log (how a shared bus shows: the states of another run's plant); 3 when the
suite cannot go on (a run left no summary). --scene ARM:I runs only
scene I of ARM (its files and logs under --out, for ./firas plot/replay).
usage:
  random_scenes.py [--arm theta4|ram|arm7|all] [--seed S] [--count N] [-j N]
                   [--mode all|execution|strategic|decision|both|goal|
                           strategic-no-goal-aware]
                   [--certify-time S] [--scene ARM:I] [--certify-only]
                   [--out DIR] [--check] [--markdown FILE]
"""
import argparse
import concurrent.futures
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
NO_REPLAN = "--no-replan"  # firas-decision without its global replanning
# Each mode's ./firas run flags (those ./firas run --help lists) and title.
COLUMNS = {"execution": (["--no-unlock", "--full-field", NO_REPLAN], "execution alone"),
           "strategic": ([NO_REPLAN], "+ strategic"),
           "decision": ([], "+ decision"),
           "strategic-no-goal-aware": ([NO_REPLAN], "strategic, goal-aware off")}
MODE_SETS = {"all": ("execution", "strategic", "decision"), "both": ("execution", "strategic"),
             "goal": ("strategic-no-goal-aware", "strategic")}
TUNED_SEEDS = (1, 7, 11, 13, 4242, 9001)  # the seeds earlier sessions tuned the levels on
NEAR_MISS_M = 0.025  # a stalled run ending this close to the goal is a near miss, m
CLEAR_GOAL = 0.06  # an object's bounding sphere stays this far from the goal and the start tool, m
MARKER_BEGIN = "<!-- random_scenes.py: begin (./firas suite regenerates this section) -->"
MARKER_END = "<!-- random_scenes.py: end -->"


class SuiteError(Exception):
    """A scene or run the suite cannot go on from (its one-line message)."""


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


def run_flags(modes):
    """Each mode's ./firas run flags, left out those ./firas run --help
    does not list: ({mode: flags}, [the flags left out])."""
    text = subprocess.run([FIRAS, "run", "--help"], capture_output=True, text=True).stdout
    flags = {m: [f for f in COLUMNS[m][0] if f in text] for m in modes}
    missing = sorted({f for m in modes for f in COLUMNS[m][0] if f not in text})
    return flags, missing


def same_runs(flags, missing):
    """A sentence naming the columns that are the same run ('' if none)."""
    groups = {}
    for m, f in flags.items():
        groups.setdefault(tuple(f), []).append(COLUMNS[m][1])
    same = [" and ".join(g) for g in groups.values() if len(g) > 1]
    if not same:
        return ""
    return (f"`./firas run --help` does not list {', '.join(f'`{f}`' for f in missing)} yet: "
            + "; ".join(same) + " are the same run.")


def private_env():
    """The environment of one run: without the suite's own bus, so that
    ./firas run makes a fresh namespace for it (tools/netns.sh)."""
    return {k: v for k, v in os.environ.items() if k not in ("FIRAS_IN_NETNS", "LCM_DEFAULT_URL")}


def run_scene(path, out, flags):
    """One lockstep run of a scene file: its record (outcome, near miss,
    exit status, wall s, the line describing it). SuiteError when the run
    left no summary (a bad input)."""
    summary_path = os.path.join(out, "summary.json")
    if os.path.exists(summary_path):
        os.remove(summary_path)  # an earlier run's into the same --out
    t0 = time.monotonic()
    # No frames (not looked at here); a watchdog that a loaded machine's
    # scheduling cannot trip (these runs judge avoidance, not the watchdog).
    proc = subprocess.run([FIRAS, "run", "--no-render", "--watchdog-ms", "500", "--out", out]
                          + flags + [path], stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                          text=True, env=private_env())
    wall = time.monotonic() - t0
    if proc.returncode == 2 or not os.path.exists(summary_path):
        raise SuiteError(f"{path} left no summary (status {proc.returncode}):\n{proc.stdout}")
    with open(summary_path) as f:
        s = json.load(f)
    return {"kind": classify(s), "near": near_miss(s), "status": proc.returncode, "wall_s": wall,
            "gaps": s.get("tick_gaps", 0) > 0, "text": describe(s, proc.returncode), "out": out}


def describe(summary, status):
    """The outcome and its figures; for a run not reached, the reason the
    summary gives (strategic's typed state and reason of the op)."""
    op = (summary.get("ops") or summary.get("tasks") or [{}])[-1]
    kind = classify(summary)
    text = (f"{kind} (error {1e3 * op.get('final_distance_m', math.nan):.1f} mm, "
            f"closest {1e3 * summary.get('min_distance_m', math.nan):.1f} mm, "
            f"limit margin {summary.get('min_limit_margin', math.nan):.3f}")
    if kind != "reached":
        # Each level's typed outcome of the op, as the summary names them
        # (LEVEL_state, LEVEL_reason, LEVEL_detail: strategic's, decision's).
        whys = [f"{k[:-7]} " + " ".join(str(op[x]) for x in (k[:-7] + "_state", k)
                                         if op.get(x))
                + (f' "{op[k[:-7] + "_detail"]}"' if op.get(k[:-7] + "_detail") else "")
                for k in op if k.endswith("_reason")]
        text += "; " + ("; ".join(whys) or f"outcome {summary.get('outcome')}")
        if op.get("num_attempts"):
            text += f", {op['num_attempts']} unlocking attempts"
    if summary.get("tick_gaps"):  # the states of another run's plant, or lost ones
        text += f", {summary['tick_gaps']} plant ticks missing from the log"
    if summary.get("watchdog_ticks"):
        text += f", {summary['watchdog_ticks']} watchdog ticks"
    if status >= 3:
        text += f", ./firas run exit status {status}: a process failed"
    return text + ")"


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
    raise SuiteError(f"{name} scene {i}: 1000 draws, none usable")


def generate_arm(name, args):
    """Arm name's scenes, drawn in order from the seed and certified: its
    stats, with "scenes": [(i, path, certify's op)] of the certified ones."""
    arm = ARMS[name]
    base = firasc.scenario_file(os.path.join(ROOT, "scenarios", arm["file"]))
    base["control"].update(CONTROL)
    rng = random.Random(f"{args.seed}:{name}")
    tmp = os.path.join(args.out, name)
    os.makedirs(tmp, exist_ok=True)
    st = {"redrawn": dict.fromkeys(("unreachable", "near", "start"), 0), "uncertified": [],
          "detour": 0, "plan_times": [], "scenes": []}
    for i in range(args.count):
        path, cert, ok = certified_scene(rng, name, arm, base, tmp, i, args, st)
        op = cert["ops"][0]
        st["plan_times"].append(op["planning_time_s"])
        st["detour"] += len(op["waypoints"]) > 2
        if not ok:
            st["uncertified"].append((i, op["outcome"], op["planning_time_s"]))
        elif args.only is None or args.only == i:
            st["scenes"].append((i, path, op))
    return st


def scene_line(name, i, path, op, records, modes):
    """One scene's line; the wall times last, in [brackets]."""
    parts = [f"{m}: {records[m]['text']}" for m in modes]
    walls = "/".join(f"{records[m]['wall_s']:.1f}" for m in modes)
    return (f"{name} #{i} ({os.path.basename(path)}): certified, {len(op['waypoints'])} "
            f"waypoints; " + "; ".join(parts)
            + f" [certify {op['planning_time_s']:.3f} s; runs {walls} s]")


def run_all(pool, results, args, flags):
    """Runs every certified scene in every mode on the pool; prints one
    line per scene in scene order; fills each arm's counts and misses."""
    jobs = {}
    for name, st in results.items():
        for i, path, _ in st["scenes"]:
            for m in args.modes:
                p = without_goal_aware(path) if m == "strategic-no-goal-aware" else path
                out = os.path.join(args.out, name, f"run{i}_{m}")
                jobs[name, i, m] = pool.submit(run_scene, p, out, flags[m])
    for name, st in results.items():
        st["counts"] = {m: dict.fromkeys(OUTCOMES + ("near", "failed", "gaps"), 0)
                        for m in args.modes}
        st["missed"] = {m: [] for m in args.modes}
        for i, _, _ in st["uncertified"]:
            print(f"{name} #{i}: NOT certified: not run", flush=True)
        for i, path, op in st["scenes"]:
            records = {m: jobs[name, i, m].result() for m in args.modes}
            for m, r in records.items():
                st["counts"][m][r["kind"]] += 1
                st["counts"][m]["near"] += r["near"]
                st["counts"][m]["failed"] += r["status"] >= 3
                st["counts"][m]["gaps"] += r["gaps"]
                if r["kind"] != "reached" or r["status"] >= 3 or r["gaps"]:
                    st["missed"][m].append(f"{name} #{i} (`{os.path.basename(path)}`): {r['text']}")
            print(scene_line(name, i, path, op, records, args.modes), flush=True)


def pct(v, n):
    return f"{v} ({100 * v / n:.0f}%)" if n else "0"


def side_by_side(results, args):
    """Per arm and in all: each column's reached share, contacts, limit
    hits, side by side."""
    titles = [COLUMNS[m][1] for m in args.modes]
    lines = ["| arm | certified scenes run | " + " | ".join(f"{t}: reached" for t in titles)
             + f" | contacts ({' / '.join(titles)}) | limit hits ({' / '.join(titles)}) |",
             "|---|---|" + "---|" * (len(titles) + 2)]
    rows = [(name, [st["counts"][m] for m in args.modes]) for name, st in results.items()]
    if len(rows) > 1:
        rows.append(("**all**", [{k: sum(r[1][j][k] for r in rows) for k in rows[0][1][j]}
                                 for j in range(len(args.modes))]))
    for name, counts in rows:
        n = sum(counts[0][k] for k in OUTCOMES)
        lines.append(f"| {name} | {n} | " + " | ".join(pct(c["reached"], n) for c in counts)
                     + f" | {' / '.join(str(c['contact']) for c in counts)}"
                     + f" | {' / '.join(str(c['limit']) for c in counts)} |")
    return lines


def details(results, args):
    """Per arm and mode: every outcome, the near misses, process failures."""
    lines = ["| arm | column | reached | stalled | of which near misses (tolerance < error "
             f"<= {1e3 * NEAR_MISS_M:g} mm) | contact | limit hit | a process failed | log with tick "
             "gaps (another run's plant on its bus, or states lost) |",
             "|---|---|---|---|---|---|---|---|---|"]
    for name, st in results.items():
        for m in args.modes:
            c = st["counts"][m]
            n = sum(c[k] for k in OUTCOMES)
            lines.append(f"| {name} | {COLUMNS[m][1]} | "
                         + " | ".join(pct(c[k], n) for k in ("reached", "stalled", "near", "contact",
                                                              "limit", "failed", "gaps"))
                         + " |")
    return lines


def misses(results, args):
    """Every scene not reached, per column, with its reason."""
    lines = []
    for m in args.modes:
        got = [x for st in results.values() for x in st["missed"][m]]
        lines += [f"Not reached (or a process failed, or tick gaps), {COLUMNS[m][1]} ({len(got)}):"
                  + ("" if got else " none."), ""]
        lines += [f"- {x}" for x in got] + ([""] if got else [])
    return lines


def certification(results, args):
    lines = ["Drawn again before certification (not counted among the scenes): a goal "
             "the planner's IK cannot reach even without objects, a goal within 0.3 m of the "
             "start, a start that touches an object or is within the margin of one.", "",
             "| arm | generated | not certified (not run) | planner time per scene: median (s) "
             "| p95 (s) | max (s) | certified path with a detour (> 2 waypoints: the objects "
             "are in the way) | drawn again: goal out of reach | goal near the start | "
             "start not clear |", "|---|---|---|---|---|---|---|---|---|---|"]
    for name, st in results.items():
        t = sorted(st["plan_times"]) or [math.nan]
        p95 = t[min(len(t) - 1, int(math.ceil(0.95 * len(t))) - 1)]
        r, bad = st["redrawn"], len(st["uncertified"])
        lines.append(f"| {name} | {args.count} | {bad} | {statistics.median(t):.3f} | {p95:.3f} | "
                     f"{t[-1]:.3f} | {pct(st['detour'], args.count - bad)} | {r['unreachable']} | "
                     f"{r['near']} | {r['start']} |")
    return lines


def table(results, args, note):
    """The totals as markdown lines."""
    n = sum(len(st["scenes"]) for st in results.values())
    head = [f"Seed {args.seed}, {args.count} scenes generated per arm ({n} certified, run in "
            f"each column), certified by firas-certify (margin 1 cm, {args.certify_time:g} s "
            "per scene)." + (f" {note}" if note else ""), ""]
    return (head + side_by_side(results, args) + [""] + details(results, args) + [""]
            + misses(results, args) + certification(results, args))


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
    cols = "; ".join(f"**{COLUMNS[m][1]}**: `{' '.join(['./firas run'] + args.flags[m])}`"
                     for m in args.modes)
    return ["## The randomized suite", "",
            f"`./firas suite --seed {args.seed} --count {args.count} --arm {args.arm} --markdown` "
            "(tools/random_scenes.py; `-j N` runs N at a time, default the machine's cores, "
            f"and changes nothing but the wall time: {args.wall_s / 60:.1f} min for {args.runs} "
            f"runs at -j {args.jobs} here). Seed {args.seed} "
            + ("is one the levels were tuned on" if args.seed in TUNED_SEEDS else "is fresh: not "
               "one of those the levels were tuned on")
            + f" ({', '.join(map(str, TUNED_SEEDS))}). Obstacle scenes with boxes, cylinders and spheres placed on the "
            "tool's straight path or the arm's sweep, each certified solvable by the global "
            "planner (OMPL's RRTConnect in joint space, decision/planner.h) before it runs; a "
            "scene not certified is counted apart and not run. Each certified scene runs in "
            f"each column, on its own private bus (a network namespace per run): {cols} "
            "(the full hierarchy). Outcomes from each run's log (the plant's contacts and joint "
            "margins; the reason of a miss is strategic's typed outcome of the op). Scene "
            "`ARM #I` is `ARM/ARM_I_K.json` in the folder of "
            f"`python3 tools/random_scenes.py --seed {args.seed} --scene ARM:I --out DIR`, "
            "its runs' logs beside it.", ""] + lines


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
    ap.add_argument("-j", "--jobs", type=int, default=os.cpu_count() or 1,
                    help="runs at a time (default: the machine's cores)")
    ap.add_argument("--mode", choices=list(MODE_SETS) + list(COLUMNS), default="all")
    ap.add_argument("--certify-time", type=float, default=2.0, help="planner time per scene, s")
    ap.add_argument("--scene", metavar="ARM:I", help="only scene I of ARM (its files under --out)")
    ap.add_argument("--out", help="keep the scenes and runs here")
    ap.add_argument("--check", action="store_true")
    ap.add_argument("--certify-only", action="store_true",
                    help="generate and certify the scenes, run none")
    ap.add_argument("--markdown", metavar="FILE")
    args = ap.parse_args()
    if args.count < 1 or args.seed < 1 or args.jobs < 1 or not args.certify_time > 0:
        ap.error("--count, --seed and -j must be >= 1, --certify-time > 0")
    args.only = None
    if args.scene:
        name, _, i = args.scene.partition(":")
        if name not in ARMS or not i.isdigit():
            ap.error(f"--scene: expected ARM:I with ARM one of {', '.join(ARMS)}, got '{args.scene}'")
        args.arm, args.count, args.only = name, int(i) + 1, int(i)
    args.modes = MODE_SETS.get(args.mode, (args.mode,))
    args.out = os.path.abspath(args.out or tempfile.mkdtemp(prefix="firas-random."))
    return args


def suite(pool, args):
    """Generates (the arms side by side), runs and tallies: the results
    per arm, and the sentence on the columns that are the same run."""
    flags, missing = run_flags(args.modes)
    args.flags = flags
    note = same_runs(flags, missing)
    if note:
        print(f"random_scenes: {note}", flush=True)
    names = list(ARMS) if args.arm == "all" else [args.arm]
    gens = {name: pool.submit(generate_arm, name, args) for name in names}
    results = {name: gens[name].result() for name in names}
    if args.certify_only:
        for name, st in results.items():
            for i, path, op in st["scenes"]:
                print(f"{name} #{i} ({os.path.basename(path)}): certified "
                      f"[{op['planning_time_s']:.3f} s]")
        return results, note
    run_all(pool, results, args, flags)
    return results, note


def main():
    args = parse()
    t0 = time.monotonic()
    pool = concurrent.futures.ThreadPoolExecutor(args.jobs)
    try:
        results, note = suite(pool, args)
    except (SuiteError, firasc.ToolError) as e:
        pool.shutdown(wait=True, cancel_futures=True)
        print(f"random_scenes: {e}", file=sys.stderr)
        sys.exit(3)
    except KeyboardInterrupt:  # the runs under way have their SIGINT too: start no other
        pool.shutdown(wait=True, cancel_futures=True)
        sys.exit(130)
    pool.shutdown()
    if args.certify_only:
        return
    lines = table(results, args, note)
    print("\n".join(lines))
    args.runs = sum(len(st["scenes"]) for st in results.values()) * len(args.modes)
    args.wall_s = time.monotonic() - t0
    print(f"wall time {args.wall_s:.0f} s for {args.runs} runs at -j {args.jobs}; "
          f"scenes and runs in {args.out}")
    if args.markdown:
        write_markdown(args.markdown, lines, args)
    bad = sum(st["counts"][m][k] for st in results.values() for m in args.modes
              for k in ("contact", "limit", "failed", "gaps"))
    if args.check and bad:
        sys.exit(1)


if __name__ == "__main__":
    main()
