"""The paper's figures, drawn from the logs of fresh runs (tools/results.py).

Each function takes loaded runs (firaslog.load) and writes one PNG; the
numbers shown beside the figures in docs/results.md come from
run_figures(), also computed from the logs."""
import matplotlib
import numpy as np

import firaslog
from drawing import (draw_arm, draw_goals, draw_objects, new_figure, save, setup_axes,
                     tool_path, workspace_bounds)

DPI = 80  # when set_output gives none (tools/results.py gives 200)


def run_figures(run):
    """Clearance, contacts and limit margins of a run (tools/metrics.c, from
    its log: firas-summary --series), the last status's state by name."""
    f = dict(run.figures)
    f["final_state"] = firaslog.STATE_NAMES.get(f["final_state"], "?") \
        if f["final_state"] >= 0 else "none"
    if f["final_distance_m"] is None:
        f["final_distance_m"] = float("nan")
    return f


def reached_index(run):
    """Index of the state where the last task was first REACHED (else the end)."""
    if len(run.st_t):
        last = run.task_id.max()
        hit = np.nonzero((run.task_id == last) & (run.state == 2))[0]
        if len(hit):
            return int(np.searchsorted(run.t, run.st_t[hit[0]]))
    return len(run.t) - 1


def _poses(ax, run, view, count, cmap="Blues"):
    end = min(reached_index(run), len(run.t) - 1)
    idx = np.unique(np.linspace(0, end, count).astype(int))
    colours = matplotlib.colormaps[cmap](np.linspace(0.3, 1.0, len(idx)))
    for k, (i, c) in enumerate(zip(idx, colours)):
        draw_arm(ax, run, i, view, colour=c, lw=2.0, alpha=0.9,
                 label=f"arm every {run.t[idx[1]] - run.t[idx[0]]:.2f} s"
                 if k == 1 and len(idx) > 1 else None, joints=False)
    return idx


def fig_damping(title, runs, labels, styles, path):
    """Figs. 1-2: the tool trajectories of two runs of one arm on one plot."""
    views = firaslog.views_for(runs[0].arm)
    fig, axes = new_figure(len(views), (5.2, 4.4))
    for ax, view in zip(axes, views):
        bounds = workspace_bounds(runs, view)
        start = draw_arm(ax, runs[0], 0, view, colour="#9aa7bd", label="arm at start")
        goal = runs[0].goals[0][0] if runs[0].goals else start
        su, sv = view.project(start)
        gu, gv = view.project(goal)
        ax.plot([su, gu], [sv, gv], color="#7f8c8d", lw=0.8, ls=":", label="straight line")
        for run, label, style in zip(runs, labels, styles):
            u, v = view.project(tool_path(run, max(1, len(run.q) // 1500)))
            ax.plot(u, v, style, color="black", lw=1.4, label=label)
        draw_goals(ax, runs[0], view)
        setup_axes(ax, view, bounds)
        ax.set_title(view.title, fontsize=9)
    axes[0].legend(fontsize=7, loc="best")
    fig.suptitle(title, fontsize=10)
    save(fig, path, DPI)


def fig_poses(title, run, path, count):
    """Figs. 3-4: the arm's poses over time among the objects, and the tool path."""
    views = firaslog.views_for(run.arm)
    fig, axes = new_figure(len(views), (5.6, 4.8))
    for ax, view in zip(axes, views):
        bounds = workspace_bounds([run], view)
        draw_objects(ax, [run], view, bounds)
        _poses(ax, run, view, count)
        u, v = view.project(tool_path(run, max(1, len(run.q) // 1500)))
        ax.plot(u, v, color="#e67e22", lw=1.3, label="tool path")
        draw_goals(ax, run, view)
        setup_axes(ax, view, bounds)
        ax.set_title(view.title, fontsize=9)
    axes[0].legend(fontsize=7, loc="best")
    fig.suptitle(title, fontsize=10)
    save(fig, path, DPI)


def saturation_joint(run_free, run_barrier):
    """The joint the run without the barrier brings closest to a limit."""
    return int(np.argmin(run_free.figures["joint_min_margin"]))


def fig_saturation(title, run_barrier, run_free, j, path):
    """Fig. 5: the joint's trajectory against its limit, with and without the
    barrier; and the tool paths."""
    fig, axes = new_figure(2, (5.0, 4.2))
    ax = axes[0]
    arm = run_barrier.arm
    lo, hi = arm.lower[j], arm.upper[j]
    ax.plot(run_barrier.t, run_barrier.q[:, j], "-", color="black", lw=1.4,
            label="with the barrier")
    ax.plot(run_free.t, run_free.q[:, j], "--", color="black", lw=1.2,
            label="without (eta_q = 0)")
    ax.axhline(lo, color="#c0392b", lw=1.2)
    ax.axhline(hi, color="#c0392b", lw=1.2, label="limits")
    for t in run_barrier.tasks:
        if t.eta_q > 0 and t.num_joints == arm.n:
            r = t.rho_q[j]
            ax.axhspan(lo, lo + r, color="#c0392b", alpha=0.08, lw=0)
            ax.axhspan(hi - r, hi, color="#c0392b", alpha=0.08, lw=0,
                       label="barrier's reach")
            break
    ax.set_xlabel("sim time (s)")
    ax.set_ylabel(f"{arm.names[j]} ({'m' if arm.prismatic[j] else 'rad'})")
    ax.grid(True, lw=0.3)
    ax.legend(fontsize=7, loc="best")
    ax.set_title(f"joint {arm.names[j]} against its limits", fontsize=9)
    ax = axes[1]
    view = firaslog.views_for(arm)[-1]
    bounds = workspace_bounds([run_barrier, run_free], view)
    draw_objects(ax, [run_barrier], view, bounds)
    draw_arm(ax, run_barrier, 0, view, colour="#9aa7bd", label="arm at start")
    draw_arm(ax, run_barrier, -1, view, colour="#3b5b92", lw=2, label="end, with")
    draw_arm(ax, run_free, -1, view, colour="#b0b0b0", lw=2, label="end, without")
    for run, style in ((run_barrier, "-"), (run_free, "--")):
        u, v = view.project(tool_path(run, max(1, len(run.q) // 1500)))
        ax.plot(u, v, style, color="black", lw=1.2)
    draw_goals(ax, run_barrier, view)
    setup_axes(ax, view, bounds)
    ax.set_title(f"tool paths, {view.title}", fontsize=9)
    ax.legend(fontsize=7, loc="best")
    fig.suptitle(title, fontsize=10)
    save(fig, path, DPI)
