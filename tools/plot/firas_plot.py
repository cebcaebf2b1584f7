#!/usr/bin/env python3
"""firas plot: the plots of one logged run (run it as ./firas plot [--out DIR] LOG).

Writes into DIR (default: the log's folder/plots):
  trajectory.png      tool path in the workspace (the arm's plane for a planar
                      arm, else top and side views) with the objects, the
                      goals and the arm at start and end
  distance_speed.png  distance to the goal and tool speed over time
  joints.png          each joint's position against its limits
  torques.png         each joint's torque against its effort limit
  clearance.png       smallest clearance over time (EXEC_STATUS clearance per
                      object, ARM_STATE min_distance), contacts
  mission.png         the mission's operations on the time axis (the log's last
                      MISSION_STATUS: each op's span, state and typed reason;
                      each ACTION's start from ACTION_STATUS, replans marked),
                      over the distance to the goal
--format png,pdf,svg writes each plot in each of these formats (default png;
PDF and SVG are vector, for a paper), --dpi N the PNGs' resolution (default
100).
Exit: 0 written, 2 bad input (one line)."""
import argparse
import os
import sys

import numpy as np

import firaslog
from drawing import OUTPUT
from drawing import (ARM_COLOUR, draw_arm, draw_goals, draw_objects, new_figure,
                     parse_formats, save, set_output, setup_axes, tool_path,
                     workspace_bounds)


def plot_trajectory(run, path):
    views = firaslog.views_for(run.arm)
    fig, axes = new_figure(len(views))
    every = max(1, len(run.q) // 2000)
    pts = tool_path(run, every)
    for ax, view in zip(axes, views):
        bounds = workspace_bounds([run], view)
        draw_objects(ax, [run], view, bounds)
        draw_arm(ax, run, 0, view, colour="#9aa7bd", label="arm at start")
        draw_arm(ax, run, -1, view, label="arm at end")
        u, v = view.project(pts)
        ax.plot(u, v, color="#e67e22", lw=1.5, label="tool path")
        ax.plot(u[:1], v[:1], "o", color="#e67e22", ms=5)
        draw_goals(ax, run, view)
        setup_axes(ax, view, bounds)
        ax.set_title(view.title, fontsize=10)
    axes[0].legend(fontsize=8, loc="best")
    fig.suptitle(f"{run.scenario['name']}: tool trajectory", fontsize=11)
    save(fig, path)


def plot_distance_speed(run, path):
    fig, axes = new_figure(1, (7, 4.5))
    ax = axes[0]
    if len(run.st_t):
        ax.plot(run.st_t, run.distance, color="#2c3e50", label="distance to goal")
        ax.set_ylabel("distance to goal (m)")
        ax2 = ax.twinx()
        ax2.plot(run.st_t, run.speed, color="#e67e22", lw=1, label="tool speed")
        ax2.set_ylabel("tool speed (m/s)", color="#e67e22")
        for tol in sorted({tol for _, tol in run.goals}):
            ax.axhline(tol, color="#2c3e50", ls=":", lw=0.8)
        # Task changes and their outcome.
        for k in range(1, len(run.st_t)):
            if run.state[k] != run.state[k - 1] and run.state[k] in (2, 3, 4):
                ax.axvline(run.st_t[k], color="#7f8c8d", lw=0.6, ls="--")
                ax.annotate(firaslog.STATE_NAMES.get(int(run.state[k]), "?"),
                            (run.st_t[k], ax.get_ylim()[1]), fontsize=7,
                            rotation=90, va="top", ha="right")
        lines = ax.get_legend_handles_labels()
        lines2 = ax2.get_legend_handles_labels()
        ax.legend(lines[0] + lines2[0], lines[1] + lines2[1], fontsize=8)
    else:
        ax.text(0.5, 0.5, "no EXEC_STATUS in the log", ha="center", transform=ax.transAxes)
    ax.set_xlabel("sim time (s)")
    ax.grid(True, lw=0.3)
    ax.set_title("distance to goal and speed (EXEC_STATUS)", fontsize=10)
    save(fig, path)


def barrier_reach(run):
    """rho_q per joint when the tasks carry a joint-limit barrier, else None."""
    for t in run.tasks:
        if t.eta_q > 0 and t.num_joints == run.num_joints:
            return np.array(t.rho_q)
    return None


def plot_joints(run, path):
    n = run.num_joints
    fig, axes_ = new_figure(1, (7, 1.5 + 1.3 * n))
    fig.clf()
    axes = fig.subplots(n, 1, sharex=True, squeeze=False)[:, 0]
    rho = barrier_reach(run)
    for j, ax in enumerate(axes):
        lo, hi = run.arm.lower[j], run.arm.upper[j]
        unit = "m" if run.arm.prismatic[j] else "rad"
        ax.plot(run.t, run.q[:, j], color=ARM_COLOUR, lw=1.2)
        ax.axhline(lo, color="#c0392b", lw=1)
        ax.axhline(hi, color="#c0392b", lw=1)
        if rho is not None:
            ax.axhspan(lo, lo + rho[j], color="#c0392b", alpha=0.08, lw=0)
            ax.axhspan(hi - rho[j], hi, color="#c0392b", alpha=0.08, lw=0)
        span = hi - lo
        ax.set_ylim(lo - 0.05 * span, hi + 0.05 * span)
        ax.set_ylabel(f"{run.arm.names[j]}\n({unit})", fontsize=8)
        ax.grid(True, lw=0.3)
    axes[-1].set_xlabel("sim time (s)")
    title = "joint positions and their limits (red)"
    if rho is not None:
        title += "; shaded: the barrier's reach"
    axes[0].set_title(title, fontsize=10)
    save(fig, path)


def plot_torques(run, path):
    n = run.num_joints
    fig, _ = new_figure(1, (7, 1.5 + 1.3 * n))
    fig.clf()
    axes = fig.subplots(n, 1, sharex=True, squeeze=False)[:, 0]
    for j, ax in enumerate(axes):
        e = run.arm.effort[j]
        unit = "N" if run.arm.prismatic[j] else "N.m"
        ax.plot(run.t, run.tau[:, j], color="#16a085", lw=1)
        ax.axhline(e, color="#c0392b", lw=1)
        ax.axhline(-e, color="#c0392b", lw=1)
        ax.set_ylim(-1.1 * e, 1.1 * e)
        ax.set_ylabel(f"{run.arm.names[j]}\n({unit})", fontsize=8)
        ax.grid(True, lw=0.3)
    axes[-1].set_xlabel("sim time (s)")
    axes[0].set_title("applied torques (ARM_STATE) and effort limits (red)", fontsize=10)
    save(fig, path)


def plot_clearance(run, path):
    fig, axes = new_figure(1, (7, 4.2))
    ax = axes[0]
    drew = False
    if len(run.st_t) and any(run.clearance_by_object):
        m = max(len(c) for c in run.clearance_by_object)
        for k in range(m):
            c = np.array([cl[k] if k < len(cl) else np.nan for cl in run.clearance_by_object])
            ax.plot(run.st_t, c, lw=1.2, label=f"PSP clearance, object {k} (EXEC_STATUS)")
        drew = True
    if np.isfinite(run.min_distance).any():
        ax.plot(run.t, run.min_distance, color="#2c3e50", lw=0.8, ls="--",
                label="link-object distance (ARM_STATE, true)")
        contact = run.num_contacts > 0
        if contact.any():
            ax.plot(run.t[contact], run.min_distance[contact], "x", color="#c0392b",
                    ms=4, label="contact")
        drew = True
    if drew:
        ax.axhline(0, color="#c0392b", lw=1)
        ax.legend(fontsize=8)
        low = [x for x in (run.figures["min_psp_clearance_m"], run.figures["min_true_distance_m"])
               if x is not None] or [np.inf]
        ax.set_title(f"minimum clearance over time (smallest {min(low):.4f} m)", fontsize=10)
    else:
        ax.text(0.5, 0.5, "no objects in this run", ha="center", va="center",
                transform=ax.transAxes)
        ax.set_title("minimum clearance over time", fontsize=10)
    ax.set_xlabel("sim time (s)")
    ax.set_ylabel("clearance (m)")
    ax.grid(True, lw=0.3)
    save(fig, path)


OP_COLOURS = {"done": "#27ae60", "failed": "#c0392b", "running": "#f39c12",
              "pending": "#bdc3c7"}


def plot_mission(run, path):
    fig, axes = new_figure(1, (8, 5))
    ax = axes[0]
    mission = run.summary.get("mission")
    end = float(run.t[-1]) if len(run.t) else 0.0
    if not mission:
        ax.text(0.5, 0.5, "no MISSION_STATUS in the log", ha="center", transform=ax.transAxes)
        save(fig, path)
        return
    ops = mission["ops"]
    n = len(ops)
    for k, op in enumerate(ops):
        row = n - k
        t0 = op["start_s"]  # null: not started
        if t0 is None:
            continue
        t1 = op["end_s"] if op["end_s"] is not None else end
        ax.barh(row, t1 - t0, left=t0, height=0.5, color=OP_COLOURS.get(op["state"], "#95a5a6"))
        ax.text(t0, row + 0.32, f"op {op['op']} {op['kind']}: {op['state'].upper()} "
                f"{op['reason']} ({op['actions']} action(s), {op['replans']} replan(s))",
                fontsize=7, va="bottom")
    # each action's start (ACTION_STATUS segments): retries and replans marked
    for a in run.ops:
        k = a.get("plan_op", -1)
        aid = int(a["action_id"])
        row = n - k if 0 <= k < n else n - max(0, (mission.get("failed_op") or 1) - 1)
        hold = aid % 1000 == 999
        ax.plot([a["start_s"]], [row], "v" if hold else "|", color="#2c3e50", ms=10)
        ax.annotate(f"{aid}{' hold' if hold else ''}{' retry' if aid % 1000 > 1 and not hold else ''}",
                    (a["start_s"], row - 0.3), fontsize=6, ha="left", va="top")
        if hold:
            ax.barh(row, end - a["start_s"], left=a["start_s"], height=0.5, color="none",
                    edgecolor="#2c3e50", hatch="//")
    ax.set_yticks(range(1, n + 1))
    ax.set_yticklabels([f"op {o['op']}" for o in reversed(ops)])
    ax.set_ylim(0.3, n + 1)
    ax.set_xlim(0, max(end, 1e-3))
    ax.set_xlabel("sim time (s)")
    if len(run.st_t):
        ax2 = ax.twinx()
        ax2.plot(run.st_t, run.distance, color="#34495e", lw=0.8, alpha=0.6)
        ax2.set_ylabel("distance to the attractive point (m)", color="#34495e")
    ax.grid(True, lw=0.3, axis="x")
    ax.set_title(f"{run.scenario['name']}: mission {mission['outcome'].upper()} (policy "
                 f"{mission['policy']}, {mission['replans']} replan(s))", fontsize=10)
    save(fig, path)


PLOTS = [("trajectory.png", plot_trajectory), ("distance_speed.png", plot_distance_speed),
         ("joints.png", plot_joints), ("torques.png", plot_torques),
         ("clearance.png", plot_clearance), ("mission.png", plot_mission)]


def main(argv=None):
    ap = argparse.ArgumentParser(prog="firas plot", description=__doc__.split("\n")[0])
    ap.add_argument("log", help="the run's log (run.lcmlog)")
    ap.add_argument("--out", help="folder for the PNGs (default: LOG's folder/plots)")
    ap.add_argument("--prefix", default="", help="channel prefix of the run")
    ap.add_argument("--scenario", help="scenario file, for logs without a SCENARIO message")
    ap.add_argument("--format", default="png", metavar="png,pdf,svg",
                    help="the formats to write, comma-separated (default png)")
    ap.add_argument("--dpi", type=int, default=100,
                    help="PNG resolution, dots per inch (default 100)")
    a = ap.parse_args(argv)
    for flag, apply in (("--format", lambda: set_output(formats=parse_formats(a.format))),
                        ("--dpi", lambda: set_output(dpi=a.dpi))):
        try:
            apply()
        except ValueError as e:
            print(f"firas plot: {flag}: {e}", file=sys.stderr)
            return 2
    out = a.out or os.path.join(os.path.dirname(os.path.abspath(a.log)), "plots")
    try:
        run = firaslog.load(a.log, a.prefix, a.scenario)
    except (firaslog.LogError, OSError, ValueError, KeyError) as e:
        print(f"firas plot: {e}", file=sys.stderr)
        return 2
    fk = firaslog.kinematics_error(run)
    if fk > 1e-6:
        print(f"firas plot: warning: the tool point from the scenario's kinematics is "
              f"{1e3 * fk:.3f} mm from the one EXEC_STATUS reports", file=sys.stderr)
    os.makedirs(out, exist_ok=True)
    for name, fn in PLOTS:
        fn(run, os.path.join(out, name))
    kinds = "/".join(f.upper() for f in OUTPUT["formats"])
    print(f"plots: {len(PLOTS)} {kinds} plots in {out} ({len(run.t)} states, "
          f"{run.t[-1]:.3f} s sim; scenario from {run.scenario_source}; "
          f"kinematics within {fk:.1e} m of EXEC_STATUS)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
