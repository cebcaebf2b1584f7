"""Reads a firas run's log (lcm-logger format) with the `lcm` package and
lcm-gen's Python types (build/lcmtypes/python, put on PYTHONPATH by ./firas), and
gives the plots what they draw.

The scenario and every figure come from the C tools (firasc.py): the
scenario as the loader reads it (the log's SCENARIO channel; a scenario
file can stand in for logs of older runs), and the arm's states with their
kinematics and margins as tools/metrics.c computes them. This module only
reads the execution level's messages (EXEC_STATUS, EXEC_TASK) itself."""
import math
import os

import numpy as np

import firasc

try:
    import lcm
    from firas import exec_status_t, exec_task_t, scenario_msg_t
except ImportError as e:  # pragma: no cover - said once, clearly
    raise SystemExit(f"firas plot: {e}: run it through ./firas plot (it sets up "
                     "build/venv and lcm-gen's Python types)")

# The execution level's states, named by the message's own constants
# (lcmtypes/exec_status_t.lcm), as firas_exec_state_name() names them in C.
STATE_NAMES = {v: k for k, v in vars(exec_status_t).items()
               if k.isupper() and isinstance(v, int)}


class LogError(Exception):
    pass


class Run:
    """A run's messages and figures as numpy arrays, in sim time (s).

    states (firas-summary --series): t, tick, q, tau (n x joints), tool
            (n x 3), links (n x joints x 6: each capsule axis, its shape
            start and tip, world),
            limit_margin (n x joints), num_contacts, max_penetration,
            min_distance (nan: no object)
    statuses: st_t, st_tick, task_id, state, tool_status, goal, distance, speed,
              clearance (min over objects, nan without), clearance_by_object
              (list per status), min_limit_margin, penetration
    tasks: the EXEC_TASK messages, first of each task_id, in order
    ops: summary.json's "ops" (per operation of the plan; empty when the
         log has no ACTION_STATUS, i.e. no strategic level ran)
    goals: (goal, tolerance) the plots draw: each op's (its ACTION's) when
           there are ops, else each task's (with strategic, a task's goal is
           an attractive point of the moment, not a goal of the plan)
    summary, figures: the run's figures (summary.json's, and more)
    scenario: the loaded scenario (firasc.scenario), scenario_source where
              it came from
    """


def _decode_all(path, prefix):
    channels = {prefix + "EXEC_TASK": ("task", exec_task_t),
                prefix + "EXEC_STATUS": ("status", exec_status_t),
                prefix + "SCENARIO": ("scenario", scenario_msg_t)}
    out = {k: [] for k, _ in channels.values()}
    bad = 0
    try:
        log = lcm.EventLog(path, "r")
    except (IOError, OSError) as e:
        raise LogError(f"{path}: cannot open: {e}")
    for ev in log:
        entry = channels.get(ev.channel)
        if entry is None:
            continue
        key, cls = entry
        try:
            out[key].append(cls.decode(ev.data))
        except ValueError:
            bad += 1
    log.close()
    return out, bad


def _scenario(run, msgs, path, prefix, scenario):
    """The loaded scenario: the log's, else `scenario`, else scenario.json
    beside the log. Returns the file used (None: the log's)."""
    if msgs["scenario"]:
        sm = msgs["scenario"][-1]
        run.scenario = firasc.scenario(text=sm.json)
        run.scenario_source = f"the log's {prefix}SCENARIO ({sm.path})"
        return None
    candidates = [scenario] if scenario else []
    candidates.append(os.path.join(os.path.dirname(os.path.abspath(path)), "scenario.json"))
    for c in candidates:
        if c and os.path.isfile(c):
            run.scenario = firasc.scenario(path=c)
            run.scenario_source = c
            return c
    raise LogError(f"{path}: the log has no {prefix}SCENARIO message and no "
                   "scenario file was found (give --scenario FILE)")


def _states(run, path, prefix, scenario_file):
    ser = firasc.series(path, prefix, scenario_file)
    if not ser["t"]:
        raise LogError(f"{path}: no {prefix}ARM_STATE message in the log")
    run.summary, run.figures = ser["summary"], ser["figures"]
    run.t = np.array(ser["t"], float)
    run.tick = np.array(ser["tick"], int)
    run.q = np.array(ser["q"], float)
    run.tau = np.array(ser["tau"], float)
    run.tool = np.array(ser["tool"], float)
    run.links = np.array(ser["links"], float)
    run.limit_margin = np.array(ser["limit_margin"], float)
    run.num_contacts = np.array(ser["num_contacts"], int)
    run.max_penetration = np.array(ser["max_penetration"], float)
    run.min_distance = np.array([np.nan if d is None else d for d in ser["min_distance"]])
    run.num_joints = run.q.shape[1]
    run.arm = Arm(run.scenario, ser)


def _statuses(run, st):
    run.st_t = np.array([s.utime * 1e-6 for s in st])
    run.st_tick = np.array([s.tick for s in st], dtype=int)
    run.task_id = np.array([s.task_id for s in st], dtype=int)
    run.state = np.array([s.state for s in st], dtype=int)
    run.tool_status = np.array([s.tool for s in st]).reshape(-1, 3)
    run.goal = np.array([s.goal for s in st]).reshape(-1, 3)
    run.distance = np.array([s.distance for s in st])
    run.speed = np.array([s.speed for s in st])
    run.clearance_by_object = [list(s.clearance) for s in st]
    run.clearance = np.array([min(c) if c else np.nan for c in run.clearance_by_object])
    run.min_limit_margin = np.array([s.min_limit_margin for s in st])
    run.penetration = np.array([s.penetration for s in st], dtype=int)


def load(path, prefix="", scenario=None):
    """Reads the run at `path`. `scenario`: a scenario file to use when the
    log has no SCENARIO message (logs of runs before it existed)."""
    msgs, bad = _decode_all(path, prefix)
    run = Run()
    run.path = path
    run.undecoded = bad
    try:
        scenario_file = _scenario(run, msgs, path, prefix, scenario)
        _states(run, path, prefix, scenario_file)
    except firasc.ToolError as e:
        raise LogError(str(e))
    _statuses(run, msgs["status"])
    seen = set()
    run.tasks = []
    for t in msgs["task"]:
        if t.task_id not in seen:
            seen.add(t.task_id)
            run.tasks.append(t)
    run.ops = run.summary.get("ops", [])
    if run.ops:
        run.goals = [(np.array(o["goal"], float), o["tolerance_m"]) for o in run.ops
                     if o.get("goal") and None not in o["goal"]]
    else:
        run.goals = [(np.array(t.goal, float), t.tolerance) for t in run.tasks]
    run.objects = objects_of(run)
    return run


def kinematics_error(run):
    """Largest distance (m) between the tool point the plots draw (the C
    model's, firas-summary --series) and the one the execution level
    reported for that tick (nan: no status)."""
    index = {int(k): i for i, k in enumerate(run.tick)}
    worst = float("nan")
    idle = exec_status_t.IDLE  # no task held yet: no tool point reported
    for k, tool, state in zip(run.st_tick[::10], run.tool_status[::10], run.state[::10]):
        i = index.get(int(k))
        if i is None or state == idle:
            continue
        e = float(np.linalg.norm(run.tool[i] - tool))
        worst = e if not worst >= e else worst
    return worst


def rpy_matrix(rpy):
    """URDF's fixed-axis rpy (docs/scenarios.md), for the objects' drawing."""
    r, p, y = rpy
    cr, sr, cp, sp, cy, sy = (math.cos(r), math.sin(r), math.cos(p), math.sin(p),
                              math.cos(y), math.sin(y))
    rx = np.array([[1, 0, 0], [0, cr, -sr], [0, sr, cr]])
    ry = np.array([[cp, 0, sp], [0, 1, 0], [-sp, 0, cp]])
    rz = np.array([[cy, -sy, 0], [sy, cy, 0], [0, 0, 1]])
    return rz @ ry @ rx


class Arm:
    """The arm of a loaded scenario, with its joint axes and tool at q0
    from the C model (firas-summary --series)."""

    def __init__(self, sc, ser):
        joints = sc["joints"]
        self.n = len(joints)
        self.names = [j["name"] for j in joints]
        self.lower = np.array([j["lower"] for j in joints])
        self.upper = np.array([j["upper"] for j in joints])
        self.effort = np.array([j["effort"] for j in joints])
        self.prismatic = [j["type"] == "prismatic" for j in joints]
        self.radius = [j["radius"] for j in joints]
        self.axes_q0 = [np.array(a, float) for a in ser["q0_joint_axes"]]
        self.tool_q0 = np.array(ser["q0_tool"], float)

    def plane_normal(self):
        """The normal of the plane the arm moves in, or None if it is spatial:
        every revolute axis parallel to one n, every prismatic one across it."""
        axes = self.axes_q0
        rev = [a for a, pr in zip(axes, self.prismatic) if not pr]
        if not rev:
            return None
        n = rev[0]
        for a, pr in zip(axes, self.prismatic):
            c = abs(float(np.dot(a, n)))
            if (not pr and c < 1 - 1e-9) or (pr and c > 1e-9):
                return None
        return n


# ---- views ------------------------------------------------------------------

AXIS_NAMES = "xyz"


class View:
    """A projection of the workspace on two world axes (or any plane)."""

    def __init__(self, u, v, depth, label_u, label_v, title, offset=None):
        self.u, self.v, self.depth = (np.asarray(a, float) for a in (u, v, depth))
        self.label_u, self.label_v, self.title = label_u, label_v, title
        self.offset = offset  # depth of the section (planar arm), else None

    def project(self, pts):
        pts = np.asarray(pts, float)
        return pts @ self.u, pts @ self.v


def views_for(arm):
    """The arm's plane for a planar arm, else a top and a side view."""
    n = arm.plane_normal()
    eye = np.eye(3)
    if n is not None:
        k = int(np.argmax(np.abs(n)))
        offset = float(np.dot(arm.tool_q0, n))
        if abs(n[k]) > 1 - 1e-9:
            i, j = [a for a in range(3) if a != k]
            if k == 1:  # the paper's OXZ plane: x to the right, z up
                i, j = 0, 2
            return [View(eye[i], eye[j], eye[k], f"{AXIS_NAMES[i]} (m)",
                         f"{AXIS_NAMES[j]} (m)",
                         f"the arm's plane ({AXIS_NAMES[i].upper()}{AXIS_NAMES[j].upper()})",
                         offset)]
        u = np.cross(n, eye[2] if abs(n[2]) < 0.9 else eye[0])
        u /= np.linalg.norm(u)
        v = np.cross(n, u)
        return [View(u, v, n, "u (m)", "v (m)", "the arm's plane", offset)]
    return [View(eye[0], eye[1], eye[2], "x (m)", "y (m)", "top view (XY)"),
            View(eye[0], eye[2], eye[1], "x (m)", "z (m)", "side view (XZ)")]


# ---- objects ----------------------------------------------------------------

PRIM_TYPES = {"box": 0, "cylinder": 1, "cone": 2, "sphere": 3, "ellipsoid": 4,
              "superquadric": 5}


class Prim:
    def __init__(self, ptype, xyz, rpy, size, exponents):
        self.type = int(ptype)
        self.p = np.array(xyz, float)
        self.R = rpy_matrix(rpy)
        self.size = np.array(size, float)
        self.exponents = np.array(exponents, float)

    def inside(self, pts):
        """Boolean mask: world points (N x 3) inside the true shape."""
        local = (np.asarray(pts) - self.p) @ self.R  # R^T (x - p)
        x, y, z = local[:, 0], local[:, 1], local[:, 2]
        a, b, c = self.size
        t = self.type
        if t == 0:
            return (np.abs(x) <= a) & (np.abs(y) <= b) & (np.abs(z) <= c)
        if t == 1:
            return (x * x + y * y <= a * a) & (np.abs(z) <= b)
        if t == 2:  # base radius a at z = -b, apex at z = +b
            r = a * (b - z) / (2 * b)
            return (np.abs(z) <= b) & (x * x + y * y <= r * r)
        if t == 3:
            return x * x + y * y + z * z <= a * a
        if t == 4:
            return (x / a) ** 2 + (y / b) ** 2 + (z / c) ** 2 <= 1
        e = self.exponents
        return (np.abs(x / a) ** e[0] + np.abs(y / b) ** e[1] + np.abs(z / c) ** e[2]) <= 1

    def extent(self):
        r = float(np.linalg.norm(self.size))
        return self.p - r, self.p + r


class Obj:
    def __init__(self, name, prims, voids):
        self.name, self.prims, self.voids = name, prims, voids

    def inside(self, pts):
        m = np.zeros(len(pts), bool)
        for p in self.prims:
            m |= p.inside(pts)
        for v in self.voids:
            m &= ~v.inside(pts)
        return m


def _prim_from_msg(m):
    return Prim(m.type, m.xyz, m.rpy, m.size, m.exponents)


def _prim_from_scenario(p):
    """A primitive of the loaded scenario (firasc.scenario)."""
    return Prim(PRIM_TYPES[p["type"]], p["pose"]["xyz"], p["pose"]["rpy"], p["size"],
                p["exponents"])


def objects_of(run):
    """The objects of the run: from the tasks' messages (what the execution
    level avoided), else from the loaded scenario. With strategic (ops), the
    scenario's: a task carries only the active set, voids staged."""
    for t in ([] if run.ops else run.tasks):
        if t.num_objects > 0:
            return [Obj(f"object {i}", [_prim_from_msg(p) for p in o.primitives],
                        [_prim_from_msg(v) for v in o.voids])
                    for i, o in enumerate(t.objects)]
    return [Obj(o["name"], [_prim_from_scenario(p) for p in o["primitives"]],
                [_prim_from_scenario(p) for p in o["voids"]])
            for o in run.scenario["objects"]]


def object_mask(obj, view, umin, umax, vmin, vmax, res=300, depth_range=None):
    """Where obj is on the view's grid: its section at the view's offset (a
    planar arm's plane), else its projection along the depth axis."""
    us = np.linspace(umin, umax, res)
    vs = np.linspace(vmin, vmax, res)
    U, V = np.meshgrid(us, vs)
    base = U.reshape(-1, 1) * view.u + V.reshape(-1, 1) * view.v
    if view.offset is not None:
        depths = [view.offset]
    else:
        lo, hi = depth_range
        depths = np.linspace(lo, hi, 60)
    mask = np.zeros(base.shape[0], bool)
    for d in depths:
        mask |= obj.inside(base + d * view.depth)
    return us, vs, mask.reshape(res, res)
