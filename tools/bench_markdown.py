#!/usr/bin/env python3
"""docs/benchmarks.md from the lines of runs of tools/bench.sh (its --help
says what each line means): the machine, issue 11's table (figure | now |
goal) with every figure's range over the runs, the model kernels against
KDL, and every run's lines. Standard library only.

usage: bench_markdown.py --command CMD RUN.txt...   (the page on stdout)
"""
import argparse
import re
import sys

NUM = r"([0-9.]+)"
CPU = r"(\d+ us|ended)"  # a process's CPU per tick, or "ended" within the window


def lockstep_re(label, procs):
    """A lockstep line: its rate, the ping-pong of its rounds (mean, rounds,
    least, most), the ratio, each process's CPU."""
    cpu = ", ".join(f"{p} {CPU}" for p in procs)
    return re.compile(rf"^{label} (\S+): {NUM} ticks/s; bare ping-pong {NUM} \((\d+) rounds "
                      rf"interleaved, {NUM} to {NUM}\); lockstep/ping-pong {NUM}; "
                      rf"CPU per tick: {cpu}$")


PATTERNS = {
    "machine": re.compile(r"^machine: (.*), load ([0-9. ]+)$"),
    "options": re.compile(r"^options: (.*)$"),
    "tick": re.compile(rf"^tick (\S+): (\d+) joints, median {NUM} ns, p99 {NUM} ns$"),
    "kdl": re.compile(rf"^kdl (\S+) (.+): firas {NUM} ns, KDL {NUM} ns, firas/KDL {NUM}$"),
    "lockstep": lockstep_re("lockstep", ("plant", "execution", "strategic", "decision")),
    "lockstep_pair": lockstep_re("lockstep-pair", ("plant", "execution")),
    "lockstep_one_cpu": lockstep_re("lockstep-one-cpu", ("plant", "execution", "strategic", "decision")),
    "realtime": re.compile(rf"^realtime (\S+): {NUM} deadline misses of {NUM} ticks in "
                           rf"{NUM} s, other core (.*)$"),
    **{kind: re.compile(rf"^{line} (\S+): (\d+) primitives x (\d+) PSPs, median {NUM} ns, "
                        rf"p99 {NUM} ns, p99/median {NUM}; bare median {NUM} ns, p99 {NUM} ns; "
                        rf"field/bare median {NUM}$")
       for kind, line in (("field", "field"), ("field_least", "field-least"),
                          ("field_random", "field-random"),
                          ("field_random_least", "field-random-least"))},
    "realtime_beside": re.compile(rf"^realtime-beside (\S+): plant and execution on CPU 0, {NUM} deadline "
                                  rf"misses of {NUM} ticks in {NUM} s; the floor's loop on CPU 0 in the "
                                  rf"same window, {NUM} misses of {NUM} ticks \(worst wake-up {NUM} us "
                                  rf"late\), other core (.*)$"),
    "realtime_floor": re.compile(rf"^realtime-floor: {NUM} deadline misses of {NUM} ticks in {NUM} s "
                                 rf"\(worst wake-up {NUM} us late\), a bare loop at the plant's priority, "
                                 rf"other core (.*)$"),
    "realtime_tasks": re.compile(rf"^realtime-tasks (\S+): {NUM} deadline misses of {NUM} ticks in "
                                 rf"{NUM} s while (\d+) tasks of (\d+) objects x (\d+) PSPs arrived "
                                 rf"every 100 ms \((\d+) run by execution\), other core (.*)$"),
    "setup": re.compile(rf"^setup (\S+): .* thread {NUM} ns, {NUM} ns per primitive$"),
    "distance": re.compile(rf"^distance (\S+): cold median {NUM} ns, p99 {NUM} ns; "
                           rf"warm median {NUM} ns, p99 {NUM} ns; warm started {NUM}$"),
    "activeset": re.compile(rf"^activeset (\S+): (\d+) ticks \(least of (\d+) passes\), (\d+) tasks, "
                            rf"(\d+) skipped; active {NUM} objects x {NUM} PSPs: median {NUM} us, "
                            rf"p99 {NUM} us; full (\d+) objects x (\d+) PSPs: median {NUM} us, "
                            rf"p99 {NUM} us; full/active median {NUM}, p99 {NUM}; torques against "
                            rf"ARM_COMMAND: largest difference ([0-9.e+-]+) N\.m( MISMATCH)? "
                            rf"\(full field: ([0-9.e+-]+) N\.m\)$"),
    "render": re.compile(rf"^render (\S+): {NUM} frames/s .*PNG encoding {NUM}% "),
    "load_after": re.compile(r"^load after: ([0-9. ]+)$"),
}
SCENARIOS = ("theta4", "rotheta2", "ram")


def parse(path):
    """{kind: [match groups, ...]} of one run; every kind must be there."""
    run = {k: [] for k in PATTERNS}
    with open(path) as f:
        for line in f:
            for kind, pat in PATTERNS.items():
                m = pat.match(line.rstrip("\n"))
                if m:
                    run[kind].append(m.groups())
    missing = [k for k, v in run.items() if not v]
    if missing:
        sys.exit(f"bench_markdown.py: {path}: no line of kind {', '.join(missing)}")
    return run


def num(v):
    """Three significant digits or so, never an exponent."""
    return f"{v:.0f}" if abs(v) >= 100 else f"{v:.1f}" if abs(v) >= 10 else f"{v:.2f}"


def rng(values, scale=1.0, fmt=None):
    """'a–b' over the runs (one value when they agree)."""
    show = (lambda v: fmt.format(v)) if fmt else num
    lo, hi = (show(float(v) * scale) for v in (min(values, key=float),
                                                max(values, key=float)))
    return lo if lo == hi else f"{lo}–{hi}"


def by_name(runs, kind, name, index):
    return [g[index] for r in runs for g in r[kind] if g[0] == name]


def cpu_cell(values):
    """The range of a process's CPU per tick over the runs, µs; the runs in
    which it ended within the window are said."""
    us = [v.split()[0] for v in values if v != "ended"]
    ended = len(values) - len(us)
    cell = rng(us, fmt="{:.0f}") if us else ""
    return cell + (f"{' (' if cell else ''}ended in {ended} of {len(values)} runs{')' if cell else ''}"
                   if ended else "")


def field_cell(f):
    """A field line's figures: median, p99, the ratio to the bare tick."""
    us = 1e-3
    return (f"{rng([g[3] for g in f], us)} µs median, p99 {rng([g[4] for g in f], us)} µs "
            f"({rng([g[8] for g in f], fmt='{:.2f}')}× the bare tick of the same run, "
            f"{rng([g[6] for g in f], us)} µs; p99/median {rng([g[5] for g in f], fmt='{:.2f}')})")


def issue_table(runs):
    us = 1e-3
    tick_med = by_name(runs, "tick", "ram", 2)
    tick_p99 = by_name(runs, "tick", "ram", 3)
    f = [g for r in runs for g in r["field"]]
    fl = [g for r in runs for g in r["field_least"]]
    frl = [g for r in runs for g in r["field_random_least"]]
    rtt = [g for r in runs for g in r["realtime_tasks"]]
    floor = [g for r in runs for g in r["realtime_floor"]]
    nobj, npsp = f[0][1], f[0][2]
    setup = [g for r in runs for g in r["setup"]]
    rt = [g for r in runs for g in r["realtime"]]
    lock = {s: by_name(runs, "lockstep", s, 6) for s in SCENARIOS}
    rows = [
        ("execution tick, ram, no obstacles",
         f"{rng(tick_med, us)} µs median, p99 {rng(tick_p99, us)} µs", "keep"),
        (f"execution tick, ram among {nobj} primitives × {npsp} PSPs (the fixed ring, "
         "0.6 m influence), each state's least of 3 passes",
         field_cell(fl) + f"; first pass: {rng([g[3] for g in f], us)} µs median, "
         f"p99 {rng([g[4] for g in f], us)} µs", "≤ 2× the bare tick, median; p99 ≤ 3× its median"),
        (f"the same among {nobj} random primitives of the six types (0.1 m influence)",
         field_cell(frl), "(not in the issue)"),
        ("setting a new task with objects",
         f"firas_control_set_field of {nobj} primitives: {rng([g[1] for g in setup], 1e-6, '{:.2f}')} ms "
         f"({rng([g[2] for g in setup], 1e-6, '{:.2f}')} ms per primitive), on the worker thread; "
         f"in real time, plant and execution alone, other core {rtt[0][8]}: "
         f"{rng([g[1] for g in rtt], fmt='{:.0f}')} misses of ~{rng([g[2] for g in rtt], fmt='{:.0f}')} "
         f"ticks in {rtt[0][3]} s while {rng([g[4] for g in rtt], fmt='{:.0f}')} tasks of "
         f"{rtt[0][5]} objects arrived every 100 ms ({rng([g[7] for g in rtt], fmt='{:.0f}')} "
         "run by execution)",
         "never delays a tick: 0 deadline misses while tasks with 10 objects arrive "
         "every 100 ms in real time"),
        ("exact distance, ellipsoid / superquadric",
         "; ".join(f"{s}: cold {rng(by_name(runs, 'distance', s, 1), us)} µs median "
                   f"(p99 {rng(by_name(runs, 'distance', s, 2), us)}), warm "
                   f"{rng(by_name(runs, 'distance', s, 3), us)} µs median "
                   f"(p99 {rng(by_name(runs, 'distance', s, 4), us)})"
                   for s in ("ellipsoid", "superquadric")),
         "≤ 1 µs per call at the next tick (warm start from the last closest point), "
         "exact to 1e-9 m"),
        (f"real-time, {rt[0][3]} s per scenario, other core {rt[0][4]}",
         "; ".join(f"{s} {rng(by_name(runs, 'realtime', s, 1), fmt='{:.0f}')} misses of "
                   f"~{rng(by_name(runs, 'realtime', s, 2), fmt='{:.0f}')} ticks" for s in SCENARIOS) +
         f"; the machine's floor (a bare loop at the plant's priority): "
         f"{rng([g[0] for g in floor], fmt='{:.0f}')} misses of ~{rng([g[1] for g in floor], fmt='{:.0f}')} "
         f"ticks, worst wake-up {rng([g[3] for g in floor], fmt='{:.0f}')} µs late; "
         "plant and execution on CPU 0 beside that loop on CPU 0, the same window, plant / floor misses: " +
         ", ".join(f"{g[0]} run {k + 1} {float(g[1]):.0f} / {float(g[4]):.0f}"
                   for k, r in enumerate(runs) for g in r["realtime_beside"]),
         "0 misses in 60 s with the other core fully loaded"),
        ("lockstep loop rate over the bare LCM ping-pong (same run, interleaved windows)",
         "; ".join(f"{s} {rng(lock[s], fmt='{:.2f}')} ({rng(by_name(runs, 'lockstep', s, 1), fmt='{:.0f}')} "
                   f"ticks/s)" for s in SCENARIOS) +
         f"; ping-pong {rng([g[i] for r in runs for g in r['lockstep'] for i in (4, 5)], fmt='{:.0f}')} "
         "round trips/s; plant and execution alone: " +
         "; ".join(f"{g[0]} {rng(by_name(runs, 'lockstep_pair', g[0], 6), fmt='{:.2f}')} "
                   f"({rng(by_name(runs, 'lockstep_pair', g[0], 1), fmt='{:.0f}')} ticks/s)"
                   for g in runs[0]["lockstep_pair"]) +
         "; plant and execution on CPU 0, against a ping-pong on CPU 0: " +
         "; ".join(f"{g[0]} {rng(by_name(runs, 'lockstep_one_cpu', g[0], 6), fmt='{:.2f}')} "
                   f"({rng(by_name(runs, 'lockstep_one_cpu', g[0], 1), fmt='{:.0f}')} ticks/s, "
                   f"ping-pong {rng([x for r in runs for h in r['lockstep_one_cpu'] for x in (h[4], h[5])], fmt='{:.0f}')})"
                   for g in runs[0]["lockstep_one_cpu"]) +
         "; CPU per tick (µs): " +
         "; ".join(f"{s} " + ", ".join(f"{p} {cpu_cell(by_name(runs, 'lockstep', s, i))}"
                                       for i, p in ((7, "plant"), (8, "execution"),
                                                    (9, "strategic"), (10, "decision")))
                   for s in SCENARIOS),
         "≥ 0.8"),
    ]
    out = ["| figure | now | goal |", "|---|---|---|"]
    out += [f"| {a} | {b} | {c} |" for a, b, c in rows]
    return out


def kdl_table(runs):
    out = ["| arm | kernel | firas, ns | KDL, ns | firas/KDL |", "|---|---|---|---|---|"]
    kernels = []
    for g in runs[0]["kdl"]:
        if g[1] not in kernels:
            kernels.append(g[1])
    for s in SCENARIOS:
        for k in kernels:
            rows = [g for r in runs for g in r["kdl"] if g[0] == s and g[1] == k]
            out.append(f"| {s} | {k} | {rng([g[2] for g in rows], fmt='{:.0f}')} | "
                       f"{rng([g[3] for g in rows], fmt='{:.0f}')} | "
                       f"{rng([g[4] for g in rows], fmt='{:.2f}')} |")
    return out


def activeset_table(runs):
    """Per scenario, in the order of the first run: the tick with the
    strategic level's active set against the tick with the whole field."""
    names = []
    for g in runs[0]["activeset"]:
        if g[0] not in names:
            names.append(g[0])
    out = ["| scenario | ticks (tasks) | active set: objects × PSPs | active set, µs median / p99 "
           "| whole field: objects × PSPs | whole field, µs median / p99 | whole/active, median / p99 "
           "| torques vs ARM_COMMAND, largest difference: active set / whole field |",
           "|---|---|---|---|---|---|---|---|"]
    for s in names:
        rows = [g for r in runs for g in r["activeset"] if g[0] == s]
        col = lambda i, fmt=None: rng([g[i] for g in rows], fmt=fmt)
        worst = max(float(g[15]) for g in rows)
        worst_full = max(float(g[17]) for g in rows)
        out.append(f"| {s} | {col(1, '{:.0f}')} ({col(3, '{:.0f}')}) | "
                   f"{col(5, '{:.1f}')} × {col(6, '{:.1f}')} | {col(7)} / {col(8)} | "
                   f"{rows[0][9]} × {rows[0][10]} | {col(11)} / {col(12)} | "
                   f"{col(13, '{:.2f}')} / {col(14, '{:.2f}')} | {worst:.2g}"
                   f"{' MISMATCH' if any(g[16] for g in rows) else ''} / {worst_full:.2g} N·m |")
    return out


def page(runs, texts, command):
    m = runs[0]["machine"][0][0]
    loads = "; ".join(f"run {i}: {r['machine'][0][1]} at the start, {r['load_after'][0][0]} at the end"
                      for i, r in enumerate(runs, 1))
    render = [g[1] for r in runs for g in r["render"]]
    out = [
        "# Benchmarks",
        "",
        f"Generated by `{command}`",
        "(tools/bench.sh; `./firas bench --help` says what each line means).",
        "Do not edit: run the command again. Where the time goes and what limits",
        "each figure: docs/performance.md.",
        "",
        f"Machine: {m}.",
        f"Load average (1, 5, 15 min): {loads}.",
        "A load above the number of cores means other work shared the machine",
        "meanwhile: the figures then spread, hence the ranges.",
        "",
        f"{len(runs)} runs; each figure is its range over them (a–b). Every ratio",
        "divides two figures of the same run, measured back to back.",
        "",
        "## Issue 11",
        "",
        *issue_table(runs),
        "",
        "## Model kernels against Orocos KDL",
        "",
        "ns per call from joint values (firas: firas_fk then the kernel; KDL: its",
        "solver), the same arm as tests/model/test_model_kdl.cpp checks;",
        "firas/KDL < 1 means firas is faster.",
        "",
        *kdl_table(runs),
        "",
        f"Renderer (firas-render --bench): {rng(render)} frames/s.",
        "",
        "## Tick cost: active set against the whole field",
        "",
        "Each scenario run end to end (`./firas run --no-render`: strategic sends",
        "execution the active set, the objects and the PSPs of the links that can",
        "meet them, re-selected as the arm moves), then its logged ticks replayed",
        "through `firas_control_step` (`firas-bench activeset`): with the field",
        "of the EXEC_TASK each ARM_COMMAND names, and with the scenario's whole",
        "field (what `--full-field` sends), same goal and gains. A tick's time is",
        f"the least of {runs[0]['activeset'][0][2]} passes over the log (preemptions out); objects × PSPs are",
        "means over the ticks. The last column: the largest difference between",
        "the torques of each replay and the logged ARM_COMMANDs' (active set 0:",
        "the replay is the run's own law, tick for tick; whole field small: what",
        "the active set leaves out exerts no force on the arm).",
        "",
        *activeset_table(runs),
        "",
        "## The runs",
    ]
    for i, t in enumerate(texts, 1):
        out += ["", f"Run {i}:", "", "```", t.rstrip("\n"), "```"]
    return "\n".join(out) + "\n"


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--command", required=True, help="the command that regenerates the page")
    ap.add_argument("runs", nargs="+")
    a = ap.parse_args()
    runs = [parse(p) for p in a.runs]
    texts = [open(p).read() for p in a.runs]
    sys.stdout.write(page(runs, texts, a.command))


if __name__ == "__main__":
    main()
