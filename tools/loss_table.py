#!/usr/bin/env python3
"""The loss table: one run per mode (lockstep, real time) and packet loss
(./firas run --drop-percent: 0, 2, 10, 30 % by default), each judged from
its own log (firas-summary's summary.json, the run's "result:" line, the
plant's last lines). Prints the table; --markdown writes it into
docs/results.md between its markers (the rest of the file is left alone,
and ./firas results keeps the section).

usage: tools/loss_table.py [--scenario FILE] [--percent 0,2,10,30]
                           [--out DIR] [--timeout S] [--markdown]
Exit status: 0 the table was made (whatever the runs' outcomes), 2 bad
input, 3 a run left no summary.json."""
import argparse
import json
import os
import re
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BEGIN = "<!-- loss_table.py: begin (tools/loss_table.py --markdown regenerates this section) -->"
END = "<!-- loss_table.py: end -->"
MODES = (("lockstep", "--lockstep"), ("real time", "--realtime"))


def parse():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--scenario", default=os.path.join(ROOT, "scenarios", "obstacle.json"))
    p.add_argument("--percent", default="0,2,10,30",
                   help="comma-separated whole percentages 0..100")
    p.add_argument("--out", help="keep the runs in this folder (default: a temporary one)")
    p.add_argument("--timeout", type=int, default=240, help="wall seconds per run")
    p.add_argument("--markdown", action="store_true",
                   help="write the section of docs/results.md")
    a = p.parse_args()
    try:
        a.percents = [int(x) for x in a.percent.split(",")]
    except ValueError:
        p.error(f"--percent: expected whole numbers 0..100, got '{a.percent}'")
    if any(x < 0 or x > 100 for x in a.percents):
        p.error(f"--percent: expected whole numbers 0..100, got '{a.percent}'")
    if a.timeout <= 0:
        p.error("--timeout: expected seconds > 0")
    if not os.path.isfile(a.scenario):
        p.error(f"--scenario {a.scenario}: no such file")
    return a


def last_line(path, pattern):
    """The last line of path matching pattern ("" when none or no file)."""
    found = ""
    try:
        with open(path, errors="replace") as f:
            for line in f:
                if re.search(pattern, line):
                    found = line.strip()
    except FileNotFoundError:
        pass
    return found


def one_run(out, mode_flag, percent, scenario, timeout):
    """Runs one scenario under loss; its row, from what the run wrote."""
    os.makedirs(out, exist_ok=True)
    cmd = [os.path.join(ROOT, "firas"), "run", "--no-render", mode_flag,
           "--drop-percent", str(percent), "--timeout", str(timeout),
           "--out", out, scenario]
    with open(os.path.join(out, "stdout.txt"), "w") as f:
        rc = subprocess.run(cmd, stdout=f, stderr=subprocess.STDOUT).returncode
    try:
        with open(os.path.join(out, "summary.json")) as f:
            s = json.load(f)
    except (FileNotFoundError, ValueError) as e:
        print(f"loss_table: {out}: no summary.json ({e}); the run said:", file=sys.stderr)
        sys.stderr.write(open(os.path.join(out, "stdout.txt")).read()[-2000:])
        sys.exit(3)
    result = last_line(os.path.join(out, "stdout.txt"), r"^result:")
    silent = last_line(os.path.join(out, "plant.txt"), r"controller is silent")
    return {"exit": rc, "outcome": s["outcome"], "contacts": s["contact_ticks"],
            "margin": s["min_limit_margin"], "watchdog": s["watchdog_ticks"],
            "again": s.get("states_again", 0), "gaps": s["tick_gaps"],
            "dropped": s["commands_dropped"],
            "reason": silent or result or "(no result line)"}


def table(rows, scenario):
    name = os.path.relpath(scenario, ROOT)
    lines = ["## Packet loss", "",
             f"`{name}` run end to end by `./firas run --drop-percent N` (N % of "
             "the bus's packets dropped at random by an nftables rule in the "
             "run's private namespace: states, commands, tasks and statuses "
             "alike, the recorder's too), once per mode and loss, by "
             "`tools/loss_table.py --markdown`; every figure from the run's "
             "log (summary.json). Re-sent: states the lockstep plant offered "
             "again while their command was late or lost (as logged); "
             "not logged: ticks the recorder lost.", "",
             "| mode | loss | exit | outcome | contact ticks | min limit margin (rad) "
             "| watchdog ticks | re-sent states | not logged | dropped commands | the run's last word |",
             "|---|---|---|---|---|---|---|---|---|---|---|"]
    for (mode, percent), r in rows:
        reason = r["reason"].replace("|", "\\|")
        lines.append(f"| {mode} | {percent} % | {r['exit']} | {r['outcome']} | "
                     f"{r['contacts']} | {r['margin']:.3f} | {r['watchdog']} | "
                     f"{r['again']} | {r['gaps']} | {r['dropped']} | {reason} |")
    return lines


def write_markdown(lines):
    path = os.path.join(ROOT, "docs", "results.md")
    text = open(path).read()
    section = BEGIN + "\n" + "\n".join(lines) + "\n" + END
    a, b = text.find(BEGIN), text.find(END)
    if a >= 0 and b > a:
        text = text[:a] + section + text[b + len(END):]
    else:
        text = text.rstrip("\n") + "\n\n" + section + "\n"
    with open(path, "w") as f:
        f.write(text)
    print("wrote the packet loss section of docs/results.md")


def main():
    a = parse()
    base = a.out or tempfile.mkdtemp(prefix="firas-loss.")
    rows = []
    for mode, flag in MODES:
        for percent in a.percents:
            out = os.path.join(base, f"{flag.strip('-')}-{percent}")
            r = one_run(out, flag, percent, a.scenario, a.timeout)
            print(f"loss_table: {mode}, {percent} %: exit {r['exit']}, {r['outcome']}, "
                  f"{r['contacts']} contact ticks, {r['watchdog']} watchdog ticks, "
                  f"{r['again']} re-sent ({out})", file=sys.stderr)
            rows.append(((mode, percent), r))
    lines = table(rows, a.scenario)
    print("\n".join(lines))
    if a.markdown:
        write_markdown(lines)


if __name__ == "__main__":
    main()
