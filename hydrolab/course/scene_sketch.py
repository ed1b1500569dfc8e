"""A scene's conditions drawn on its plate, read from the problem itself: the faces in the bath
(a prescribed c), the held displacements, the loads and the initial field, so that the four
examples can be seen side by side before any equation (notebook 00)."""
from __future__ import annotations

import numpy as np

from . import plot
from ..errors import InputError

#: how each kind of condition is drawn: (matplotlib style, legend text)
STYLES = {"c": (dict(color="C0", lw=3.0), "bath: c prescribed"),
          "ux": (dict(marker=">", ls="none", ms=4, color="C3"), "u_x held"),
          "uy": (dict(marker="^", ls="none", ms=4, color="C2"), "u_y held"),
          "load": (dict(color="C1", lw=1.0), "traction (arrows)")}


def drawn(problem) -> dict:
    """What :func:`sketch` marks, from the problem alone: {"c": facets (n, 2) node pairs of
    the faces held at a concentration, "ux"/"uy": node indices (sorted) held in that
    direction, "load": facets of the tractions}; a 2D problem."""
    mesh = problem.mesh
    if mesh.dim != 2:
        raise InputError(f"mesh dim = {mesh.dim} is out of range for a scene sketch: allowed 2 "
                         "(a plate or the section of a body of revolution)")
    out = {"c": [], "ux": [], "uy": [], "load": []}
    for d in problem.dirichlet:
        if d.field == "c":
            out["c"] += [f[[0, 1]] for f in _facets(mesh, d.boundary)]     # its end nodes
        elif d.field in ("ux", "uy"):
            out[d.field] += list(mesh.boundaries[d.boundary])
    for load in problem.tractions:
        out["load"] += [f[[0, 1]] for f in _facets(mesh, load.boundary)]
    return {"c": np.array(out["c"], dtype=int).reshape(-1, 2),
            "ux": np.unique(np.array(out["ux"], dtype=int)), "uy": np.unique(np.array(out["uy"], dtype=int)),
            "load": np.array(out["load"], dtype=int).reshape(-1, 2)}


def _facets(mesh, name: str) -> np.ndarray:
    """The facets (n_f, nfn) of a boundary; a node set on a side has none (empty)."""
    return np.asarray(mesh.facets.get(name, np.zeros((0, 2), dtype=int)))


def sketch(ax, problem, title: str = "") -> dict:
    """Draw ``problem``'s plate (mm) with its initial concentration shaded, the faces held at
    a concentration, the held displacement components and the tractions; returns
    :func:`drawn`'s dict (what was marked) with "shaded": whether an initial field was."""
    from matplotlib.collections import LineCollection
    marks = drawn(problem)
    mesh = problem.mesh
    xy = mesh.nodes * 1e3
    c0 = problem.initial_concentration()
    marks["shaded"] = bool(np.ptp(c0) > 0)
    if marks["shaded"]:
        import matplotlib.tri as mtri
        tri = mtri.Triangulation(xy[:, 0], xy[:, 1], plot.cell_corners(mesh.cells)[:, [0, 1, 2]])
        ax.tripcolor(tri, c0, cmap="Blues", shading="gouraud", alpha=0.6)
    plot.outline(ax, mesh.nodes, mesh.cells, boundary_only=True, edgecolor="0.3", linewidth=0.8)
    style, _ = STYLES["c"]
    if len(marks["c"]):
        ax.add_collection(LineCollection(xy[marks["c"]], **style))
    for field in ("ux", "uy"):
        if len(marks[field]):
            ax.plot(xy[marks[field], 0], xy[marks[field], 1], **STYLES[field][0])
    if len(marks["load"]):
        mid = xy[marks["load"]].mean(axis=1)
        span = np.ptp(xy[:, 1])
        ax.quiver(mid[:, 0], mid[:, 1] + 0.35 * span, 0 * mid[:, 0], -0.3 * span + 0 * mid[:, 0],
                  angles="xy", scale_units="xy", scale=1, width=0.004, color=STYLES["load"][0]["color"])
    ax.set_title(title, fontsize=9)
    ax.set_xlim(xy[:, 0].min() - 0.5, xy[:, 0].max() + 0.5)
    ax.set_ylim(xy[:, 1].min() - 0.8, xy[:, 1].max() + (1.6 if len(marks["load"]) else 0.8))
    return marks


def legend(fig) -> None:
    """One legend for a figure of sketches: the kinds of :data:`STYLES` and the shading."""
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch
    handles = [Line2D([], [], **style) for style, _ in STYLES.values()]
    labels = [text for _, text in STYLES.values()]
    handles.append(Patch(color="C0", alpha=0.35))
    labels.append("initial c above the bath's (shaded)")
    fig.legend(handles, labels, loc="lower center", ncol=3, fontsize=8, frameon=False)
