#!/usr/bin/env python3
"""Reruns the paper's figures and regenerates docs/results.md (./firas results).

Figs. 1-2: for `ram` and `rotheta2`, the scenario's own gains (joint
damping xi1 plus the Cartesian term xi2 J'xd) against joint damping only
(xi2 = 0), with xi1 searched so that both settle in a comparable time; both
tool trajectories on one plot. Fig. 3: scenarios/obstacle.json (avoiding an
obstacle). Fig. 4: scenarios/theta4_enclosure.json (Theta 4 inside an
enclosure, an overlay of the arm's poses). Fig. 5: scenarios/saturation.json
with its joint-limit barrier and once more with control.eta_q = 0. A figure
whose scenario file does not exist is skipped with a message.

Every number is read from a fresh run: summary.json and firas-summary
--series (tools/metrics.c, from the log; tools/plot/firaslog.py). Scenarios
are written here as files, and read (also back) only through the C loader
(firas-scenario-check --json, tools/plot/firasc.py). PNGs go to
docs/figures/, with a PDF of each (vector: for a paper). Run it through
./firas results (it sets up build/venv).
  --only 1,3      draw only these figures (docs/results.md is then left alone)
  --format LIST   the files of each figure (default png,pdf; also svg)
  --dpi N         the PNGs' resolution (default 200: large enough to print)
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "tools", "plot"))

import drawing  # noqa: E402
import figures  # noqa: E402
import firasc  # noqa: E402
import firaslog  # noqa: E402

FIRAS = os.path.join(ROOT, "firas")
FIG_DIR = os.path.join(ROOT, "docs", "figures")
XI1_CANDIDATES = [0.5, 1, 2, 4, 6, 8, 12, 16, 24, 32]
# The plant's watchdog for these runs, ms of wall time: a lockstep run is
# reproducible only while it never brakes (a loaded machine can hold a
# command back beyond the 20 ms default: the run is then degraded and its
# figures are the load's, not the scenario's).
WATCHDOG_MS = 1000


def run(scenario, tmp, tag):
    """Runs a scenario (a dict in the file's keys) end to end; returns (its
    summary.json, its log, the scenario as loaded)."""
    path = os.path.join(tmp, f"{scenario['name']}-{tag}.json")
    with open(path, "w") as f:
        json.dump(scenario, f)
    loaded = firasc.scenario(path=path)
    out = os.path.join(tmp, f"out-{loaded['name']}-{tag}")
    proc = subprocess.run([FIRAS, "run", "--no-render", "--watchdog-ms", str(WATCHDOG_MS),
                           "--out", out, path],
                          stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    if proc.returncode not in (0, 1):
        sys.exit(f"results: run {tag} of {scenario['name']} failed:\n{proc.stdout}")
    with open(os.path.join(out, "summary.json")) as f:
        summary = json.load(f)
    if summary.get("degraded"):
        print(f"results: warning: run {tag} of {scenario['name']} was degraded "
              f"({summary.get('verdict')}): its figures are not reproducible")
    return summary, os.path.join(out, "run.lcmlog"), loaded


def load_scenario(name):
    """A shipped scenario's file as JSON, to write variants of (None: no file)."""
    path = os.path.join(ROOT, "scenarios", f"{name}.json")
    if not os.path.isfile(path):
        return None, path
    return firasc.scenario_file(path), path


def seconds(t, never):
    """A time of summary.json (null: never reached) for the table."""
    return never if t is None else f"{t:.3f}"


def row(name, label, ctl, t):
    ratio = t["path_length_m"] / t["straight_m"] if t["straight_m"] > 0 else float("nan")
    settle = seconds(t["settling_time_s"], "not settled")
    return (f"| {name} | {label} | {ctl['xi1']:g} | {ctl['xi2']:g} | {settle} | "
            f"{seconds(t['time_to_tolerance_s'], 'never')} | {ratio:.3f} | {1e3 * t['overshoot_m']:.1f} | "
            f"{1e3 * t['max_deviation_m']:.1f} | {1e3 * t['final_distance_m']:.2f} |")


def first_op(summary):
    """The run's first operation's figures: summary.json's ops[0] when
    strategic ran (per op of the plan), else tasks[0] (same keys)."""
    return (summary.get("ops") or summary["tasks"])[0]


def mm(x):
    return "none" if x is None else f"{1e3 * x:.1f} mm"


def outcome_lines(summary, log_figures):
    """The measured numbers of one run, as Markdown list items."""
    ops = summary.get("ops") or []
    what = "op" if ops else "task"
    lines = []
    for i, t in enumerate(ops or summary.get("tasks", [])):
        ttt = t.get("time_to_tolerance_s")
        extra = (f" ({t['tasks']} task{'s' if t['tasks'] != 1 else ''}, strategic "
                 f"{t['strategic_state']} "
                 f"{t['strategic_reason']}, {t['num_attempts']} unlocking attempts)"
                 if ops else "")
        lines.append(f"- {what} {i + 1}: final error {1e3 * t['final_distance_m']:.2f} mm, "
                     + (f"within tolerance after {ttt:.3f} s" if ttt is not None
                        else "never within tolerance") + extra)
    f = log_figures
    lines.append(f"- last status: {f['final_state']} at {f['final_distance_m'] * 1e3:.2f} mm "
                 f"from the goal, {f['sim_time_s']:.3f} s of sim time")
    lines.append(f"- smallest clearance: PSPs (EXEC_STATUS) {mm(f['min_psp_clearance_m'])}, "
                 f"links, true geometry (ARM_STATE) {mm(f['min_true_distance_m'])}")
    lines.append(f"- contacts: {f['contact_states']} states with a link-object contact"
                 + (f", deepest {1e3 * f['max_penetration_m']:.2f} mm"
                    if f["contact_states"] else ""))
    lines.append(f"- closest approach to a joint limit: {f['min_limit_margin']:.4f} "
                 f"(joint {f['min_limit_joint']})")
    return lines


def figs_damping(tmp, lines, draw):
    lines += [
        "## Figs. 1-2: damping by the tool velocity or not",
        "",
        "Joint damping only (xi2 = 0, xi1 searched among "
        + ", ".join(f"{x:g}" for x in XI1_CANDIDATES)
        + " for the settling time closest to the other run's) against the",
        "scenario's gains with the Cartesian term -xi2 J' xd. Settling: the",
        "tool stays within the tolerance from then on. Path ratio: tool path",
        "length over the straight start-goal distance (1 is a straight line).",
        "Overshoot: furthest travel past the goal along the start-goal line.",
        "Deviation: furthest distance from that line.",
        "",
        "| arm | damping | xi1 | xi2 | settling (s) | to tolerance (s) | path ratio | "
        "overshoot (mm) | deviation (mm) | final error (mm) |",
        "|---|---|---|---|---|---|---|---|---|---|",
    ]
    images = []
    for fig_no, name, arm in ((1, "ram", "RAM"), (2, "rotheta2", "Rotheta 2")):
        base, path = load_scenario(name)
        if base is None:
            print(f"results: Fig. {fig_no}: {path} does not exist; skipped")
            continue
        cart, cart_log, cart_sc = run(base, tmp, "cartesian")
        cart_t = first_op(cart)
        best = None
        for xi1 in XI1_CANDIDATES:
            sc = json.loads(json.dumps(base))
            sc["control"]["xi1"] = xi1
            sc["control"]["xi2"] = 0
            s, log, loaded = run(sc, tmp, f"joint-{xi1:g}")
            t = first_op(s)
            if t["settling_time_s"] is None:
                continue
            gap = abs(t["settling_time_s"] - cart_t["settling_time_s"])
            if best is None or gap < best[0]:
                best = (gap, loaded["control"], t, log)
        if best is None:
            sys.exit(f"results: no joint-damping run of {name} settled")
        lines.append(row(name, "joint only", best[1], best[2]))
        lines.append(row(name, "joint + Cartesian", cart_sc["control"], cart_t))
        print(lines[-2], lines[-1], sep="\n")
        if fig_no in draw:
            png = f"fig{fig_no}_{name}.png"
            runs = [firaslog.load(cart_log), firaslog.load(best[3])]
            figures.fig_damping(
                f"Fig. {fig_no}. Influence of damping by $\\dot{{x}}$ ({arm}) (full line)",
                runs, [f"joint + Cartesian (xi1 {cart_sc['control']['xi1']:g}, "
                       f"xi2 {cart_sc['control']['xi2']:g})",
                       f"joint only (xi1 {best[1]['xi1']:g})"],
                ["-", "--"], os.path.join(FIG_DIR, png))
            images.append(f"![Fig. {fig_no}: {arm}](figures/{png})")
            print(f"wrote docs/figures/{png} ({', '.join(drawing.OUTPUT['formats'])})")
    lines.append("")
    if images:
        lines += [" ".join(images), ""]


def fig_scene(tmp, lines, draw, fig_no, name, title, poses, about):
    lines += [f"## Fig. {fig_no}: {title}", ""]
    sc, path = load_scenario(name)
    if sc is None:
        msg = f"`scenarios/{name}.json` does not exist yet: figure skipped."
        print(f"results: Fig. {fig_no}: {path} does not exist yet; skipped")
        lines += [msg, ""]
        return
    summary, log, _ = run(sc, tmp, "fig")
    r = firaslog.load(log)
    lines += [about, ""]
    if fig_no in draw:
        png = f"fig{fig_no}_{name}.png"
        figures.fig_poses(f"Fig. {fig_no}. {title}", r, os.path.join(FIG_DIR, png), poses)
        lines += [f"![Fig. {fig_no}](figures/{png})", ""]
        print(f"wrote docs/figures/{png} ({', '.join(drawing.OUTPUT['formats'])})")
    lines += outcome_lines(summary, figures.run_figures(r)) + [""]


def fig_saturation(tmp, lines, draw):
    lines += ["## Fig. 5: taking saturation into account", ""]
    sc, path = load_scenario("saturation")
    if sc is None:
        print(f"results: Fig. 5: {path} does not exist yet; skipped")
        lines += ["`scenarios/saturation.json` does not exist yet: figure skipped.", ""]
        return
    with_s, with_log, with_sc = run(sc, tmp, "barrier")
    free = json.loads(json.dumps(sc))
    free["control"]["eta_q"] = 0
    free_s, free_log, _ = run(free, tmp, "no-barrier")
    rb, rf = firaslog.load(with_log), firaslog.load(free_log)
    j = figures.saturation_joint(rf, rb)
    eta_q = with_sc["control"]["eta_q"]
    lines += [f"`scenarios/saturation.json` as it is (joint-limit barrier, "
              f"control.eta_q = {eta_q:g}) and once more with control.eta_q = 0. "
              f"The joint shown is the one the run without the barrier brings "
              f"closest to a limit: `{rb.arm.names[j]}`.", ""]
    if 5 in draw:
        png = "fig5_saturation.png"
        figures.fig_saturation("Fig. 5. Taking saturation into account", rb, rf, j,
                               os.path.join(FIG_DIR, png))
        lines += [f"![Fig. 5](figures/{png})", ""]
        print(f"wrote docs/figures/{png} ({', '.join(drawing.OUTPUT['formats'])})")
    for label, s, r in (("with the barrier", with_s, rb), ("without (eta_q = 0)", free_s, rf)):
        lo, hi = r.arm.lower[j], r.arm.upper[j]
        margin = r.figures["joint_min_margin"][j]
        lines.append(f"**{label}**: joint `{r.arm.names[j]}` comes within "
                     f"{margin:.4f} of its limit [{lo:g}, {hi:g}]")
        lines.append("")
        lines += outcome_lines(s, figures.run_figures(r)) + [""]


def main():
    ap = argparse.ArgumentParser(description="rerun the paper's figures")
    ap.add_argument("--only", help="comma-separated figure numbers (1-5); "
                    "docs/results.md is not rewritten")
    ap.add_argument("--format", default="png,pdf",
                    help="comma-separated: png, pdf, svg (default png,pdf)")
    ap.add_argument("--dpi", type=int, default=200,
                    help="PNG resolution, dots per inch (default 200)")
    a = ap.parse_args()
    try:
        drawing.set_output(drawing.parse_formats(a.format), a.dpi)
    except ValueError as e:
        sys.exit(f"results: --format/--dpi: {e}")
    draw = {1, 2, 3, 4, 5}
    if a.only:
        try:
            draw = {int(x) for x in a.only.split(",")}
        except ValueError:
            sys.exit("results: --only: expected figure numbers such as 1,3")
    os.makedirs(FIG_DIR, exist_ok=True)
    lines = [
        "# Results",
        "",
        "Regenerated by `./firas results` from fresh lockstep runs; every figure",
        "is computed from the run's log (tools/metrics.c, tools/plot/). Do not",
        "edit by hand. Each figure is in docs/figures/ as "
        + " and ".join(f.upper() for f in drawing.OUTPUT["formats"])
        + (f" (PNG at {drawing.OUTPUT['dpi']} dpi)" if "png" in drawing.OUTPUT["formats"] else "")
        + ".",
        "",
    ]
    with tempfile.TemporaryDirectory() as tmp:
        if draw & {1, 2}:
            figs_damping(tmp, lines, draw)
        if 3 in draw:
            fig_scene(tmp, lines, draw, 3, "obstacle", "Avoiding an obstacle", 10,
                      "`scenarios/obstacle.json`: the tool goes to a goal behind an "
                      "obstacle; the repulsion on the PSPs takes the arm around it. "
                      "The arm is drawn at regular times until the goal is reached.")
        if 4 in draw:
            fig_scene(tmp, lines, draw, 4, "theta4_enclosure",
                      "Displacement of THETA 4 inside an enclosure", 14,
                      "`scenarios/theta4_enclosure.json`: Theta 4 moves inside an "
                      "enclosure (an object with a void); the overlay shows its "
                      "poses at regular times, light to dark.")
        if 5 in draw:
            fig_saturation(tmp, lines, draw)
    if a.only:
        print("--only: docs/results.md left as it was")
        return
    path = os.path.join(ROOT, "docs", "results.md")
    kept = kept_sections(path)
    with open(path, "w") as f:
        f.write("\n".join(lines))
        if kept:
            f.write("\n" + kept)
    print("wrote docs/results.md" + (" (the sections of other commands kept)" if kept else ""))


# Sections other commands regenerate (./firas suite: tools/random_scenes.py;
# ./firas faults: tools/fault_matrix.sh; the loss table: tools/loss_table.py),
# kept as they are when the paper's figures are rewritten.
KEPT = (("<!-- random_scenes.py: begin", "<!-- random_scenes.py: end -->"),
        ("<!-- fault_matrix.sh: begin", "<!-- fault_matrix.sh: end -->"),
        ("<!-- loss_table.py: begin", "<!-- loss_table.py: end -->"))


def kept_sections(path):
    try:
        text = open(path).read()
    except FileNotFoundError:
        return ""
    kept = ""
    for begin, end in KEPT:
        a = text.find(begin)
        b = text.find(end)
        if a >= 0 and b > a:
            kept += text[a:b + len(end)] + "\n"
    return kept


if __name__ == "__main__":
    main()
