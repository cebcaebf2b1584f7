#!/usr/bin/env python3
"""Follow or drive a firas run from Python over LCM, with lcm-gen's Python types.

An example to copy (docs/scripting.md): it starts nothing itself. It
listens to a run already on the bus (./firas run --host-bus, or the levels
started by hand), prints one line per second of sim time from ARM_STATE
(the plant's joints) and EXEC_STATUS (the tool point, the distance to the
goal), and ends with the mission's outcome from MISSION_STATUS (the
decision level's verdict, the one ./firas run's exit status is made of).
With --goal X Y Z it is the decision level itself, for levels started
without firas-decision: it sends one ACTION (MOVE to the goal, republished
every 250 ms as firas-decision does) and ends with the strategic level's
ACTION_STATUS for it (DONE, LOCKED or FAILED).

    python3 tools/examples/drive_run.py [--prefix P] [--lcm-url URL]
                                        [--wait S] [--json FILE]
                                        [--goal X Y Z [--tolerance M]]

Needs the `lcm` package and the types generated into build/lcmtypes/python (./firas
plot or ./firas test make both: build/venv/bin/python, PYTHONPATH=build/lcmtypes/python).
--json FILE writes what it heard: the outcome, the last MISSION_STATUS's
sequence and utime, the last ARM_STATE's tick and q, the last tool point.
Exit status: 0 mission (--goal: action) done, 1 failed (or held, or
locked), 2 bad usage, 3 no outcome heard within --wait seconds of wall time.
"""
import argparse
import secrets
import json
import select
import sys
import time

try:
    import lcm
    from firas import action_status_t, action_t, arm_state_t, exec_status_t, mission_status_t
except ImportError as e:
    sys.exit(f"drive_run: {e}: use build/venv/bin/python with PYTHONPATH=build/lcmtypes/python "
             "(see docs/scripting.md)")

# The mission's outcomes by the message's own constants (mission_status_t.lcm).
OUTCOMES = {v: k[len("OUTCOME_"):] for k, v in vars(mission_status_t).items()
            if k.startswith("OUTCOME_")}
ENDED = {mission_status_t.OUTCOME_DONE, mission_status_t.OUTCOME_FAILED,
         mission_status_t.OUTCOME_HELD}
ACTION_STATES = {v: k[len("STATE_"):] for k, v in vars(action_status_t).items()
                 if k.startswith("STATE_")}
ACTION_ENDED = {action_status_t.STATE_DONE, action_status_t.STATE_LOCKED,
                action_status_t.STATE_FAILED}


def move_action(action_id, instance_id, run_id, goal, tolerance, utime):
    """A MOVE action (lcmtypes/action_t.lcm): every field the strategic
    level checks (lcmtypes/action.c) set, the rest zero: no path, no
    attitude, no via-points. instance_id: this sender's own random id (the
    strategic level takes ACTIONs from one sender: the first, docs/
    architecture.md); run_id: the plant's run (0: none heard yet)."""
    a = action_t()
    a.utime, a.action_id, a.op = utime, action_id, action_t.OP_MOVE
    a.instance_id, a.run_id = instance_id, run_id
    a.answers_tick = -1  # not a lockstep answer
    a.goal = list(goal)
    a.tolerance, a.rest_speed, a.timeout_s = tolerance, 0.01, 10.0
    a.attitude = action_t.ATTITUDE_NONE
    a.unlock_attempts, a.unlock_time_s = 2, 4.0
    return a


class Follower:
    """What the run has said so far. ARM_STATE comes at every plant tick
    (thousands a second in lockstep): its handler keeps the raw bytes and
    decodes only the latest, when a line is printed, so that Python keeps up
    with the bus."""

    def __init__(self):
        self.state_bytes = None
        self.states_heard = 0
        self.status = None   # the latest exec_status_t
        self.mission = None  # the latest mission_status_t
        self.action = None   # the latest action_status_t about our ACTION
        self.action_id = None
        self.instance_id = secrets.randbits(63) or 1  # never 0
        self.next_line_s = 0.0

    def on_state(self, channel, data):
        self.state_bytes = data
        self.states_heard += 1

    def on_status(self, channel, data):
        self.status = exec_status_t.decode(data)

    def on_mission(self, channel, data):
        m = mission_status_t.decode(data)
        # a repeat or an older one changes nothing
        if self.mission is None or m.sequence >= self.mission.sequence:
            self.mission = m

    def on_action_status(self, channel, data):
        a = action_status_t.decode(data)
        # ours: the action we sent, by a strategic level that takes our ACTIONs
        if a.action_id == self.action_id and a.action_holder_id == self.instance_id:
            self.action = a

    def state(self):
        return arm_state_t.decode(self.state_bytes) if self.state_bytes else None

    def line(self):
        s = self.state()
        if s is None or s.utime * 1e-6 < self.next_line_s:
            return
        self.next_line_s = int(s.utime * 1e-6) + 1.0
        q = " ".join(f"{x:+.3f}" for x in s.q)
        extra = ""
        if self.status is not None:
            tool = " ".join(f"{x:.3f}" for x in self.status.tool)
            extra = f"  tool [{tool}]  distance {self.status.distance:.4f} m"
        print(f"sim {s.utime * 1e-6:7.3f} s  q [{q}]{extra}", flush=True)

    def ended(self):
        if self.action_id is not None:
            return self.action is not None and self.action.state in ACTION_ENDED
        return self.mission is not None and self.mission.outcome in ENDED

    def done(self):
        if self.action_id is not None:
            return self.action.state == action_status_t.STATE_DONE
        return self.mission.outcome == mission_status_t.OUTCOME_DONE

    def verdict(self):
        if self.action_id is not None:
            a = self.action
            return f"action {a.action_id} {ACTION_STATES.get(a.state, a.state)}: {a.detail}"
        return f"mission {OUTCOMES.get(self.mission.outcome)}: {self.mission.detail}"

    def report(self):
        s, m, st = self.state(), self.mission, self.status
        return {
            "outcome": OUTCOMES.get(m.outcome, str(m.outcome)) if m else None,
            "mission_sequence": m.sequence if m else None,
            "mission_utime": m.utime if m else None,
            "mission_detail": m.detail if m else None,
            "ops_state": list(m.op_state) if m else [],
            "last_tick": s.tick if s else None,
            "q": list(s.q) if s else [],
            "tool": list(st.tool) if st else None,
            "states_heard": self.states_heard,
            "action_id": self.action_id,
            "action_state": (ACTION_STATES.get(self.action.state) if self.action else None),
        }


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--prefix", default="", help="the run's channel prefix (./firas run --prefix)")
    ap.add_argument("--lcm-url", default=None,
                    help="LCM URL (default: LCM_DEFAULT_URL, else LCM's default)")
    ap.add_argument("--wait", type=float, default=300.0,
                    help="give up after this many seconds of wall time (default 300)")
    ap.add_argument("--json", help="write what was heard into this file")
    ap.add_argument("--goal", type=float, nargs=3, metavar=("X", "Y", "Z"),
                    help="send ACTION: MOVE the tool there (world, m), as the decision level")
    ap.add_argument("--tolerance", type=float, default=0.005,
                    help="--goal: done within this distance, m (default 0.005)")
    a = ap.parse_args(argv)
    if not a.wait > 0:
        print(f"drive_run: --wait: expected seconds > 0, got {a.wait}", file=sys.stderr)
        return 2
    if not a.tolerance > 0:
        print(f"drive_run: --tolerance: expected metres > 0, got {a.tolerance}", file=sys.stderr)
        return 2
    bus = lcm.LCM(a.lcm_url) if a.lcm_url else lcm.LCM()
    f = Follower()
    bus.subscribe(a.prefix + "ARM_STATE", f.on_state)
    bus.subscribe(a.prefix + "EXEC_STATUS", f.on_status)
    bus.subscribe(a.prefix + "MISSION_STATUS", f.on_mission)
    bus.subscribe(a.prefix + "ACTION_STATUS", f.on_action_status)
    print(f"drive_run: listening on {a.prefix or '(no prefix)'}ARM_STATE, "
          f"EXEC_STATUS, MISSION_STATUS, ACTION_STATUS", file=sys.stderr, flush=True)
    if a.goal:
        f.action_id = 1  # > 0, increasing per sender (instance_id)
    end = time.monotonic() + a.wait
    next_send = 0.0
    while not f.ended() and time.monotonic() < end:
        if a.goal and time.monotonic() >= next_send:
            s = f.state()
            msg = move_action(f.action_id, f.instance_id, s.run_id if s else 0, a.goal,
                              a.tolerance, s.utime if s else 0)
            bus.publish(a.prefix + "ACTION", msg.encode())
            next_send = time.monotonic() + 0.25
        # handle everything waiting, then print at most one line
        ready, _, _ = select.select([bus.fileno()], [], [], 0.1)
        while ready:
            bus.handle()
            ready, _, _ = select.select([bus.fileno()], [], [], 0)
        f.line()
    r = f.report()
    if a.json:
        with open(a.json, "w") as out:
            json.dump(r, out, indent=1)
    if not f.ended():
        print(f"drive_run: no {'ACTION_STATUS' if a.goal else 'mission'} outcome within "
              f"{a.wait:g} s ({r['states_heard']} ARM_STATE heard)", file=sys.stderr)
        return 3
    print(f"{f.verdict()}  (last tick {r['last_tick']}, tool {r['tool']})")
    return 0 if f.done() else 1


if __name__ == "__main__":
    sys.exit(main())
