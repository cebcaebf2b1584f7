"""Drawing pieces shared by the plot tool and the paper's figures."""
import os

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
    # The tool, from the last link's tip to the tool point (the point the
    # goal attracts): without it the arm looks short of its goal.
    if len(run.links[i]):
        ua, va = view.project(run.links[i][-1][3:])
        ut, vt = view.project(run.tool[i])
        ax.plot([ua, ut], [va, vt], color=colour, alpha=alpha,
                lw=max(1.0, 0.5 * (lw if lw is not None else 120 * run.arm.radius[-1])),
                solid_capstyle="butt")
        if joints:
            ax.plot([ut], [vt], "o", color=colour, ms=3.5, alpha=alpha)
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


# What save() writes: one file per format, PNG at `dpi` (PDF and SVG are
# vector; dpi only sizes what they embed). set_output() changes it.
FORMATS = ("png", "pdf", "svg")
OUTPUT = {"formats": ("png",), "dpi": None}  # dpi None: each figure's own


def parse_formats(text):
    """'png,pdf' -> ('png', 'pdf'); ValueError naming what was expected."""
    fmts = tuple(f.strip().lower() for f in text.split(",") if f.strip())
    bad = [f for f in fmts if f not in FORMATS]
    if not fmts or bad:
        raise ValueError(f"expected a comma-separated list of {', '.join(FORMATS)}, "
                         f"got '{text}'")
    return fmts


def set_output(formats=None, dpi=None):
    """The formats and PNG resolution (dots per inch, 10 to 1200) of every
    save() after it; None keeps the current one."""
    if formats is not None:
        OUTPUT["formats"] = parse_formats(",".join(formats))
    if dpi is not None:
        if not 10 <= dpi <= 1200:
            raise ValueError(f"expected a dpi from 10 to 1200, got {dpi}")
        OUTPUT["dpi"] = dpi


def save(fig, path, dpi=None):
    """Writes fig as path's stem in every format of OUTPUT (path's own
    extension is replaced); dpi: this figure's default when set_output was
    not given one. Returns the paths written."""
    fig.tight_layout()
    stem = os.path.splitext(path)[0]
    out = []
    for fmt in OUTPUT["formats"]:
        p = f"{stem}.{fmt}"
        # metadata: no date in PDF or SVG, so a figure drawn again is the same file
        meta = {"Date": None} if fmt in ("pdf", "svg") else {}
        fig.savefig(p, dpi=OUTPUT["dpi"] or dpi or 100, metadata=meta)
        out.append(p)
    plt.close(fig)
    return out
