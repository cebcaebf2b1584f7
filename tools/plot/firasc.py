"""What the Python tools know of a run comes from the C tools, never from
their own reading of a scenario file or their own arithmetic on a log:

  scenario()  the scenario as the C loader reads it
              (firas-scenario-check --json, docs/scenarios.md)
  scenario_file()  a file's JSON to write variants of, once the loader
              accepts it (the variants are read back through scenario())
  series()    a run's figures and every state's (firas-summary --series,
              tools/metrics.c)

Standard library only: tools/random_scenes.py runs it with the system's
python3. The binaries are FIRAS_BIN, else FIRAS_BUILD_DIR/bin, else build/bin."""
import json
import os
import subprocess
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


class ToolError(Exception):
    """A C tool refused its input; the message is its own line."""


def _bin(name):
    d = os.environ.get("FIRAS_BIN") or os.path.join(
        os.environ.get("FIRAS_BUILD_DIR") or os.path.join(ROOT, "build"), "bin")
    path = os.path.join(d, name)
    if not os.access(path, os.X_OK):
        raise ToolError(f"{path} is not built (./firas build)")
    return path


def scenario(path=None, text=None):
    """The loaded scenario (a dict in firas_scenario_t's field names) of the
    file at `path`, or of the scenario `text` (e.g. a log's SCENARIO)."""
    args = [_bin("firas-scenario-check"), "--json", "-" if path is None else path]
    proc = subprocess.run(args, input=text, capture_output=True, text=True)
    if proc.returncode != 0:
        raise ToolError(proc.stderr.strip() or f"firas-scenario-check: status {proc.returncode}")
    return json.loads(proc.stdout)


def scenario_file(path):
    """A scenario file's own JSON (the file's keys), to write variants of,
    once the loader has accepted it (ToolError with its line otherwise).
    What a tool reads of a scenario comes from scenario() instead."""
    scenario(path=path)
    with open(path) as f:
        return json.load(f)


def series(log, prefix="", scenario_path=None):
    """firas-summary --series of the run at `log` (the scenario from the log,
    else from `scenario_path`): {"summary": summary.json's figures,
    "figures": more of the run's, "q0_joint_axes", "q0_tool", and one list
    per state: "t", "tick", "q", "tau", "tool", "links", "limit_margin",
    "num_contacts", "max_penetration", "min_distance" (None: no object)}."""
    with tempfile.TemporaryDirectory(prefix="firas-series.") as tmp:
        out = os.path.join(tmp, "series.json")
        args = [_bin("firas-summary"), "--log", log, "--prefix", prefix, "--series", out]
        if scenario_path:
            args += ["--scenario", scenario_path]
        proc = subprocess.run(args, capture_output=True, text=True)
        # 1 is the run's verdict (a task not reached), not a failure to read it.
        if proc.returncode not in (0, 1) or not os.path.isfile(out):
            raise ToolError(proc.stderr.strip() or f"firas-summary: status {proc.returncode}")
        with open(out) as f:
            return json.load(f)
