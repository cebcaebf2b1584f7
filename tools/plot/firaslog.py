"""Reads a firas run's log (lcm-logger format) with the `lcm` package and
lcm-gen's Python types (build/lcmpy, put on PYTHONPATH by ./firas), and
gives the arm's geometry from its scenario: forward kinematics, whether it
is planar, and the objects' solids on a grid, for the plots.

Everything here comes from the log: the states the plant published, the
tasks and statuses of the execution level, and the scenario (SCENARIO
channel; a scenario file can stand in for logs of older runs)."""
import json
import math
import os

import numpy as np

try:
    import lcm
    from firas import (arm_command_t, arm_state_t, exec_status_t, exec_task_t,
                       scenario_msg_t)
except ImportError as e:  # pragma: no cover - said once, clearly
    raise SystemExit(f"firas plot: {e}: run it through ./firas plot (it sets up "
                     "build/venv and lcm-gen's Python types)")

STATE_NAMES = {0: "IDLE", 1: "MOVING", 2: "REACHED", 3: "STALLED", 4: "FAULT"}
NO_OBJECT = 1e8  # ARM_STATE.min_distance at or above this: no object


class LogError(Exception):
    pass


class Run:
    """A run's messages as numpy arrays, in sim time (s).

    states: t, tick, q, qd, tau (n x joints), faults, num_contacts,
            max_penetration, min_distance (nan: no object)
    statuses: st_t, task_id, state, tool, goal, distance, speed,
              clearance (min over objects, nan without), clearance_by_object
              (list per status), min_limit_margin, penetration
    tasks: the EXEC_TASK messages, first of each task_id, in order
    scenario: the scenario's JSON as a dict, scenario_source where it came from
    """


def _decode_all(path, prefix):
    channels = {prefix + "ARM_STATE": ("state", arm_state_t),
                prefix + "ARM_COMMAND": ("command", arm_command_t),
                prefix + "EXEC_TASK": ("task", exec_task_t),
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


def load_scenario_file(path):
    with open(path) as f:
        return json.load(f)


def load(path, prefix="", scenario=None):
    """Reads the run at `path`. `scenario`: a scenario file to use when the
    log has no SCENARIO message (logs of runs before it existed)."""
    msgs, bad = _decode_all(path, prefix)
    run = Run()
    run.path = path
    run.undecoded = bad
    # Lockstep repeats tick 0 while waiting for the first command: keep the
    # last message of each tick.
    by_tick = {}
    for s in msgs["state"]:
        by_tick[s.tick] = s
    states = [by_tick[k] for k in sorted(by_tick)]
    if not states:
        raise LogError(f"{path}: no {prefix}ARM_STATE message in the log")
    n = states[0].num_joints
    states = [s for s in states if s.num_joints == n]
    run.num_joints = n
    run.t = np.array([s.utime * 1e-6 for s in states])
    run.tick = np.array([s.tick for s in states])
    run.q = np.array([s.q for s in states])
    run.qd = np.array([s.qd for s in states])
    run.tau = np.array([s.tau for s in states])
    run.faults = np.array([s.faults for s in states])
    run.num_contacts = np.array([s.num_contacts for s in states])
    run.max_penetration = np.array([s.max_penetration for s in states])
    md = np.array([s.min_distance for s in states], dtype=float)
    has_obj = np.array([s.closest_object >= 0 for s in states]) & (md < NO_OBJECT)
    run.min_distance = np.where(has_obj, md, np.nan)

    st = msgs["status"]
    run.st_t = np.array([s.utime * 1e-6 for s in st])
    run.st_tick = np.array([s.tick for s in st], dtype=int)
    run.task_id = np.array([s.task_id for s in st], dtype=int)
    run.state = np.array([s.state for s in st], dtype=int)
    run.tool = np.array([s.tool for s in st]).reshape(-1, 3)
    run.goal = np.array([s.goal for s in st]).reshape(-1, 3)
    run.distance = np.array([s.distance for s in st])
    run.speed = np.array([s.speed for s in st])
    run.clearance_by_object = [list(s.clearance) for s in st]
    run.clearance = np.array([min(c) if c else np.nan for c in run.clearance_by_object])
    run.min_limit_margin = np.array([s.min_limit_margin for s in st])
    run.penetration = np.array([s.penetration for s in st], dtype=int)

    seen = set()
    run.tasks = []
    for t in msgs["task"]:
        if t.task_id not in seen:
            seen.add(t.task_id)
            run.tasks.append(t)

    run.scenario = None
    if msgs["scenario"]:
        sm = msgs["scenario"][-1]
        try:
            run.scenario = json.loads(sm.json)
            run.scenario_source = f"the log's {prefix}SCENARIO ({sm.path})"
        except ValueError:
            run.scenario = None
    if run.scenario is None:
        candidates = [scenario] if scenario else []
        candidates.append(os.path.join(os.path.dirname(os.path.abspath(path)), "scenario.json"))
        for c in candidates:
            if c and os.path.isfile(c):
                run.scenario = load_scenario_file(c)
                run.scenario_source = c
                break
    if run.scenario is None:
        raise LogError(f"{path}: the log has no {prefix}SCENARIO message and no "
                       "scenario file was found (give --scenario FILE)")
    run.arm = Arm(run.scenario)
    if run.arm.n != n:
        raise LogError(f"{path}: ARM_STATE has {n} joints, the scenario "
                       f"({run.scenario_source}) {run.arm.n}")
    run.objects = objects_of(run)
    return run


def kinematics_error(run):
    """Largest distance (m) between the tool point this module computes from
    a state's q and the one the execution level reported for that tick: the
    check that the plots draw the arm the C model moves (nan: no status)."""
    index = {int(k): i for i, k in enumerate(run.tick)}
    worst = float("nan")
    for k, tool in zip(run.st_tick[::10], run.tool[::10]):
        i = index.get(int(k))
        if i is None:
            continue
        e = float(np.linalg.norm(run.arm.tool_point(run.q[i]) - tool))
        worst = e if not worst >= e else worst
    return worst


# ---- kinematics -------------------------------------------------------------

def rpy_matrix(rpy):
    r, p, y = rpy
    cr, sr, cp, sp, cy, sy = (math.cos(r), math.sin(r), math.cos(p), math.sin(p),
                              math.cos(y), math.sin(y))
    rx = np.array([[1, 0, 0], [0, cr, -sr], [0, sr, cr]])
    ry = np.array([[cp, 0, sp], [0, 1, 0], [-sp, 0, cp]])
    rz = np.array([[cy, -sy, 0], [sy, cy, 0], [0, 0, 1]])
    return rz @ ry @ rx


def axis_angle(axis, angle):
    k = np.asarray(axis, float)
    k = k / np.linalg.norm(k)
    kx = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    return np.eye(3) + math.sin(angle) * kx + (1 - math.cos(angle)) * kx @ kx


class Arm:
    """The chain of a scenario (docs/scenarios.md, Conventions)."""

    def __init__(self, sc):
        arm = sc["arm"]
        self.base_R = rpy_matrix(arm["base"]["rpy"])
        self.base_p = np.array(arm["base"]["xyz"], float)
        self.joints = arm["joints"]
        self.n = len(self.joints)
        self.tool = np.array(arm["tool"], float)
        self.names = [j["name"] for j in self.joints]
        self.lower = np.array([j["limits"]["lower"] for j in self.joints])
        self.upper = np.array([j["limits"]["upper"] for j in self.joints])
        self.effort = np.array([j["limits"]["effort"] for j in self.joints])
        self.prismatic = [j["type"] == "prismatic" for j in self.joints]
        self.radius = [j["link"]["shape"]["radius"] for j in self.joints]
        self.q0 = np.array(sc["initial"]["q"], float)

    def frames(self, q):
        """World rotation and origin of every link frame at q."""
        R, p = self.base_R, self.base_p
        out = []
        for j, qi in zip(self.joints, q):
            o = j["origin"]
            p = p + R @ np.array(o["xyz"], float)
            R = R @ rpy_matrix(o["rpy"])
            axis = np.array(j["axis"], float)
            axis = axis / np.linalg.norm(axis)
            if j["type"] == "prismatic":
                p = p + R @ (axis * qi)
            else:
                R = R @ axis_angle(axis, qi)
            out.append((R, p))
        return out

    def links(self, q):
        """Each link's capsule axis (start, tip) in the world, and the tool."""
        fr = self.frames(q)
        segs = [(p, p + R @ np.array(j["link"]["shape"]["tip"], float))
                for (R, p), j in zip(fr, self.joints)]
        R, p = fr[-1]
        return segs, p + R @ self.tool

    def tool_point(self, q):
        return self.links(q)[1]

    def joint_axes_world(self, q):
        """World axis of each joint (in the joint frame, before moving)."""
        out = []
        R, p = self.base_R, self.base_p
        for j, qi in zip(self.joints, q):
            R = R @ rpy_matrix(j["origin"]["rpy"])
            axis = np.array(j["axis"], float)
            axis = axis / np.linalg.norm(axis)
            out.append(R @ axis)
            if j["type"] != "prismatic":
                R = R @ axis_angle(axis, qi)
        return out

    def plane_normal(self):
        """The normal of the plane the arm moves in, or None if it is spatial:
        every revolute axis parallel to one n, every prismatic one across it."""
        axes = self.joint_axes_world(self.q0)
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
        offset = float(np.dot(arm.tool_point(arm.q0), n))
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


def _prim_from_json(p):
    """A primitive from a scenario file's entry (keys as in docs/scenarios.md;
    a few spellings accepted, since the plots only need the shape)."""
    t = p["type"]
    ptype = PRIM_TYPES[t] if isinstance(t, str) else int(t)
    pose = p.get("pose", p)
    xyz = pose.get("xyz", [0, 0, 0])
    rpy = pose.get("rpy", [0, 0, 0])
    size = p.get("size")
    if size is None:
        for k in ("half_extents", "semi_axes", "axes"):
            if k in p:
                size = p[k]
        if size is None and "radius" in p:
            r = p["radius"]
            size = [r, p.get("half_height", r), r]
    if isinstance(size, (int, float)):
        size = [size] * 3
    size = list(size) + [size[0]] * (3 - len(size))
    if ptype == 3:
        size = [size[0]] * 3
    return Prim(ptype, xyz, rpy, size, p.get("exponents", [2, 2, 2]))


def objects_of(run):
    """The objects of the run: from the tasks' messages (what the execution
    level avoided), else from the scenario's "objects"."""
    for t in run.tasks:
        if t.num_objects > 0:
            return [Obj(f"object {i}", [_prim_from_msg(p) for p in o.primitives],
                        [_prim_from_msg(v) for v in o.voids])
                    for i, o in enumerate(t.objects)]
    out = []
    for i, o in enumerate(run.scenario.get("objects", [])):
        try:
            out.append(Obj(o.get("name", f"object {i}"),
                           [_prim_from_json(p) for p in o.get("primitives", [])],
                           [_prim_from_json(p) for p in o.get("voids", [])]))
        except (KeyError, TypeError, ValueError, IndexError):
            print(f"firas plot: cannot read objects[{i}] of the scenario; not drawn")
    return out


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
