"""Drawing pieces shared by the plot tool and the paper's figures."""
import matplotlib

matplotlib.use("Agg")  # files only: no display needed
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from firaslog import object_mask  # noqa: E402

OBJECT_COLOUR = "#8c6d5a"
ARM_COLOUR = "#3b5b92"


def workspace_bounds(runs, view, margin=0.1):
    """A box (u, v) holding every run's arm, tool path, goals and objects."""
    us, vs = [], []
    for run in runs:
        for i in (0, -1):
            for seg in run.links[i]:
                for p in (seg[:3], seg[3:]):
                    u, v = view.project(p)
                    us.append(u)
                    vs.append(v)
        tu, tv = view.project(tool_path(run))
        us += list(tu)
        vs += list(tv)
        for goal, _ in run.goals:
            u, v = view.project(goal)
            us.append(u)
            vs.append(v)
        for o in run.objects:
            for p in o.prims:
                lo, hi = p.extent()
                for c in (lo, hi):
                    u, v = view.project(c)
                    us.append(u)
                    vs.append(v)
    umin, umax, vmin, vmax = min(us), max(us), min(vs), max(vs)
    span = max(umax - umin, vmax - vmin, 0.2)
    return umin - margin * span, umax + margin * span, vmin - margin * span, vmax + margin * span


def tool_path(run, every=1):
    """Tool point at every logged state (the C model's, firas-summary --series)."""
    return run.tool[::every]


def draw_objects(ax, runs, view, bounds):
    umin, umax, vmin, vmax = bounds
    objs = runs[0].objects
    if not objs:
        return
    lo = min(p.extent()[0] @ view.depth for o in objs for p in o.prims)
    hi = max(p.extent()[1] @ view.depth for o in objs for p in o.prims)
    for k, o in enumerate(objs):
        us, vs, mask = object_mask(o, view, umin, umax, vmin, vmax,
                                   depth_range=(min(lo, hi), max(lo, hi)))
        if not mask.any():
            continue
        ax.contourf(us, vs, mask.astype(float), levels=[0.5, 1.5],
                    colors=[OBJECT_COLOUR], alpha=0.55)
        ax.contour(us, vs, mask.astype(float), levels=[0.5], colors=[OBJECT_COLOUR],
                   linewidths=1.0)
        if k == 0:
            ax.plot([], [], color=OBJECT_COLOUR, lw=6, alpha=0.55,
                    label="object (section)" if view.offset is not None
                    else "object (projection)")


def draw_arm(ax, run, i, view, colour=ARM_COLOUR, alpha=1.0, lw=None, label=None,
             joints=True):
    """The arm's link capsules at state i of the run (an index into run.t)."""
    for k, seg in enumerate(run.links[i]):
        ua, va = view.project(seg[:3])
        ub, vb = view.project(seg[3:])
        width = lw if lw is not None else max(1.5, 120 * run.arm.radius[k])
        ax.plot([ua, ub], [va, vb], color=colour, alpha=alpha, lw=width,
                solid_capstyle="round", label=label if k == 0 else None)
        if joints:
            ax.plot([ua], [va], "o", color="white", mec=colour, ms=3, alpha=alpha)
    return run.tool[i]


def setup_axes(ax, view, bounds):
    umin, umax, vmin, vmax = bounds
    ax.set_xlim(umin, umax)
    ax.set_ylim(vmin, vmax)
    ax.set_aspect("equal")
    ax.set_xlabel(view.label_u)
    ax.set_ylabel(view.label_v)
    ax.grid(True, lw=0.3, alpha=0.5)


def draw_goals(ax, run, view):
    for k, (goal, _) in enumerate(run.goals):
        u, v = view.project(goal)
        ax.plot([u], [v], marker="*", color="#c0392b", ms=12, ls="none",
                label="goal" if k == 0 else None, zorder=5)


def new_figure(ncols=1, size=(6.4, 4.8)):
    fig, axes = plt.subplots(1, ncols, figsize=(size[0] * ncols if ncols > 1 else size[0],
                                                size[1]), squeeze=False)
    return fig, list(axes[0])


def save(fig, path, dpi=100):
    fig.tight_layout()
    fig.savefig(path, dpi=dpi)
    plt.close(fig)
