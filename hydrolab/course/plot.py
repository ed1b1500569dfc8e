"""Matplotlib only: arrays in, Axes out, no computation."""
from __future__ import annotations

import numpy as np

from ..fem.elements import of_cells


def profiles(ax, x, numeric, exact, times, label="c (mol/m³)"):
    """Numeric (markers) and exact (lines) profiles; numeric, exact: (nx, nt) arrays."""
    for k, t in enumerate(times):
        line, = ax.plot(x * 1e3, exact[:, k], lw=1)
        ax.plot(x * 1e3, numeric[:, k], "o", ms=3, color=line.get_color(), label=f"t = {t:.3g} s")
    ax.set_xlabel("x (mm)")
    ax.set_ylabel(label)
    ax.legend(fontsize=8)
    return ax


def convergence(ax, sizes, errors, rate, label, xlabel="h (m)"):
    """Log–log error against step or mesh size, with the fitted rate in the label."""
    ax.loglog(sizes, errors, "o-", label=f"{label}: rate {rate:.2f}")
    ax.set_xlabel(xlabel)
    ax.set_ylabel("relative L2 error")
    ax.grid(True, which="both", lw=0.3)
    ax.legend(fontsize=8)
    return ax


def triangles(cells: np.ndarray) -> np.ndarray:
    """Corner triangles of the cells (the element's ``corner_triangles``), for matplotlib."""
    return np.concatenate([cells[:, list(t)] for t in of_cells(cells).corner_triangles])


def cell_corners(cells: np.ndarray) -> np.ndarray:
    """The corner nodes of each cell, in order around it: (n_cells, 3 or 4) node indices."""
    return cells[:, list(of_cells(cells).corners)]


def boundary_edges(cells: np.ndarray) -> np.ndarray:
    """The outer boundary of a mesh: the corner-to-corner cell edges that belong to one cell
    only, as node index pairs (n_edges, 2); cells (n_cells, nodes per cell)."""
    corners = cell_corners(cells)
    edges = np.stack([corners, np.roll(corners, -1, axis=1)], axis=-1).reshape(-1, 2)
    _, inverse, counts = np.unique(np.sort(edges, axis=1), axis=0, return_inverse=True,
                                   return_counts=True)
    return edges[counts[inverse.ravel()] == 1]


def outline(ax, nodes, cells, u=None, scale=1.0, boundary_only=False, **style):
    """Cell edges of the mesh displaced by scale·u (m); u None draws the undeformed mesh;
    ``boundary_only`` draws just the outer boundary (edges that belong to one cell)."""
    from matplotlib.collections import LineCollection, PolyCollection
    xy = nodes if u is None else nodes + scale * u
    style = {"facecolor": "none", "edgecolor": "k", "linewidth": 0.3, **style}
    if boundary_only:
        style.pop("facecolor")
        ax.add_collection(LineCollection(xy[boundary_edges(cells)] * 1e3,
                                         colors=style.pop("edgecolor"), **style))
    else:
        ax.add_collection(PolyCollection(xy[cell_corners(cells)] * 1e3, **style))
    ax.autoscale_view()
    ax.set_aspect("equal")
    ax.set_xlabel("x (mm)")
    ax.set_ylabel("y (mm)")
    return ax


def contour(ax, nodes, cells, values, label, levels=12, cmap="viridis"):
    """Filled contours of a nodal field on the mesh (coordinates shown in mm)."""
    import matplotlib.tri as mtri
    tri = mtri.Triangulation(nodes[:, 0] * 1e3, nodes[:, 1] * 1e3, triangles(cells))
    cs = ax.tricontourf(tri, values, levels=levels, cmap=cmap)
    ax.figure.colorbar(cs, ax=ax, label=label, shrink=0.8)
    ax.set_aspect("equal")
    ax.set_xlabel("x (mm)")
    ax.set_ylabel("y (mm)")
    return ax


def histories(ax, times, series: dict, ylabel, logx=True):
    """Time histories {label: (nt,) values} against t (s).  On a log axis t = 0 has no place:
    the states after it are drawn as lines, and each initial value as an open marker of the
    line's colour at a quarter of the first positive time, not joined to it (a line from a
    clamped t = 0 would draw a kink that is not in the solution)."""
    t = np.asarray(times, dtype=float)
    start = logx and t.size > 1 and t[0] <= 0
    for label, v in series.items():
        v = np.asarray(v)
        line, = ax.plot(t[1:] if start else t, v[1:] if start else v, label=label)
        if start:
            ax.plot([t[1] / 4], [v[0]], "o", mfc="none", ms=4, color=line.get_color())
    if start:
        ax.plot([], [], "o", mfc="none", ms=4, color="0.4", label="t = 0 (initial state)")
    if logx:
        ax.set_xscale("log")
    ax.set_xlabel("t (s)")
    ax.set_ylabel(ylabel)
    ax.grid(True, lw=0.3)
    ax.legend(fontsize=8)
    return ax
