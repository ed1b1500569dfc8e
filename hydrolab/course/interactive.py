"""The callbacks behind the sliders of ``12_interactive``: ordinary functions of the slider
values, which tests call directly.

A run is cached by its settings (a frozen dataclass), so moving a slider back costs nothing,
and within a run the step matrix is factored once (uniform steps).  Figures are updated, not
rebuilt: the artists are made on the first draw into a figure, and a move sets their data,
labels and limits in place (``ax.clear()`` and a replot would cost more than the solves).
"""
from __future__ import annotations

import time
from dataclasses import dataclass, replace
from functools import lru_cache
from types import MappingProxyType

import numpy as np

from ..fem.elements import get
from ..io.linearisation import Tracker, advice, serving
from ..mesh import rectangle
from ..model import Material
from ..problem import Dirichlet, Problem, layer
from ..solve import integrate
from ..solve.stepping import DEFAULT_SCHEME
from ..verify import analytic
from ..errors import InputError
from .frames import rescale

MAX_STEPS = 400


@dataclass(frozen=True)
class Settings:
    """Slider values (SI): material, convention, boundary concentration c_b (mol/m³),
    time step dt (s), mesh size n (elements through the thickness), end time (s), the time
    scheme and the capacity of the 1D layer."""

    E: float = 1.08e6
    nu: float = 0.1
    D: float = 4.9e-10
    c0: float = 159.0
    convention: str = "swelling"
    c_b: float = 20.0
    dt: float = 2000.0
    n: int = 8
    t_end: float = 1e5
    scheme: str = DEFAULT_SCHEME
    capacity: str = "lumped"

    def times(self) -> np.ndarray:
        n_steps = int(min(MAX_STEPS, max(2, np.ceil(self.t_end / self.dt))))
        return np.linspace(0.0, self.t_end, n_steps + 1)


THICKNESS, LENGTH = 4e-3, 22e-3
#: the titles' height (axes fraction) over the layer and plate views, where matplotlib's
#: automatic placement puts them too: their y axes (heights 0 to ~2 and ~4 mm) never show an
#: offset text to avoid, and set by hand it spares that search at each redraw
TITLE_Y = 1.0


@lru_cache(maxsize=64)
def layer_run(s: Settings) -> dict:
    """The half thickness (2 mm) as a 1D layer under c_b: x (n,), times (nt,), c (nt, n), u (nt, n),
    and ``linearisation``, the run's :class:`~hydrolab.io.linearisation.Measures` (how far the
    linear model is from rung 1 of the model ladder) with ``advice`` (a sentence, or None)."""
    m = Material(E=s.E, nu=s.nu, D=s.D, c0=s.c0, convention=s.convention)
    p = layer(m, THICKNESS / 2, s.n, "line2", c_b=s.c_b)
    t = s.times()
    states = list(integrate(p, t, s.scheme, capacity=s.capacity))
    tracker = Tracker(p)
    for _, st in states:
        tracker.see(st.y)
    measures = tracker.after()
    return _frozen({"x": p.mesh.nodes[:, 0], "times": t, "c": np.array([st.c for _, st in states]),
                    "u": np.array([st.u for _, st in states]), "linearisation": measures,
                    "advice": advice(p, measures), "serves": serving(p, measures)})


@lru_cache(maxsize=16)
def plate_run(s: Settings) -> dict:
    """Example 1 on a coarse mesh (bottom clamped, c_b on the other sides), backward Euler
    with a lumped capacity at :func:`plate_times`: the final state, nodes (n, 2) m, cells
    (n_cells, 4), t (s), u (n, 2) m, c (n,) mol/m³."""
    m = Material(E=s.E, nu=s.nu, D=s.D, c0=s.c0, convention=s.convention)
    mesh = rectangle(LENGTH, THICKNESS, 5 * s.n // 2, s.n // 2, "q4")
    bcs = (Dirichlet("ux", "bottom", 0.0), Dirichlet("uy", "bottom", 0.0),
           *(Dirichlet("c", side, s.c_b) for side in ("left", "right", "top")))
    p = Problem(mesh, get("q4"), m, dirichlet=bcs)
    *_, (t, st) = integrate(p, plate_times(s), "backward-euler", capacity="lumped")
    return _frozen({"nodes": mesh.nodes, "cells": mesh.cells, "t": t, "u": st.u, "c": st.c})


def _frozen(result: dict) -> MappingProxyType:
    """A cached result as callers may read but not change it: a read-only view of the dict,
    its arrays read-only copies (a caller's ``out["c"] *= 2`` would otherwise change what the
    next slider move reads from the cache)."""
    def read_only(v):
        if isinstance(v, np.ndarray):
            v = v.copy()
            v.flags.writeable = False
        return v
    return MappingProxyType({k: read_only(v) for k, v in result.items()})


def plate_times(s: Settings) -> np.ndarray:
    """The plate's output times (nt,) s: uniform from 0 to t_end in about 40 steps, each
    ``stride`` slider steps long or less (stride = (steps + 1) // 40, at least 1), so the
    step matrix is factored once; only the last state is kept."""
    steps = s.times().size - 1
    stride = max(1, (steps + 1) // 40)
    return np.linspace(0.0, s.t_end, -(-steps // stride) + 1)


def exact_layer(s: Settings, x: np.ndarray, times: np.ndarray) -> np.ndarray:
    """The exact series of the slider's layer (:func:`analytic.concentration_load`):
    c (n_x, nt) mol/m³ at ``x`` (m) and ``times`` (s)."""
    m = Material(E=s.E, nu=s.nu, D=s.D, c0=s.c0, convention=s.convention)
    return analytic.concentration_load(x, times, m, THICKNESS / 2, s.c_b)[0]


def make_figure():
    """The figure the callbacks draw into: c(x, t), u(L, t), the deformed plate."""
    import matplotlib.pyplot as plt
    fig = plt.figure(figsize=(8.2, 5.2))
    # fixed margins: a tight layout per move would cost more than the solve
    grid = fig.add_gridspec(2, 3, height_ratios=[1, 0.9], width_ratios=[1, 1, 0.35],
                            left=0.08, right=0.98, bottom=0.07, top=0.94, wspace=0.35,
                            hspace=0.38)
    return fig, {"c": fig.add_subplot(grid[0, 0]), "u": fig.add_subplot(grid[0, 1]),
                 "layer": fig.add_subplot(grid[0, 2]), "plate": fig.add_subplot(grid[1, :])}


def draw(fig, axes, s: Settings) -> dict:
    """Solve (cached) and show the run; returns {"seconds", "message", "u_top", "linear_error"}
    (message: why the settings were refused, else ""; linear_error: the linear model's
    estimated difference from rung 2 of the model ladder, the richest for the 1D layer, shown
    in the figure's corner, red above 5 %).  The artists are made on the first draw into
    ``axes`` (and again after a refusal cleared them); later moves set their data, labels and
    limits in place.  The caller shows the figure (``plt.show()`` inline,
    ``fig.canvas.draw_idle()`` with an interactive backend)."""
    start = time.perf_counter()
    try:
        # the plate runs lumped backward Euler whatever the buttons say: one run serves them all
        one, two = layer_run(s), plate_run(replace(s, scheme=DEFAULT_SCHEME, capacity="lumped"))
    except InputError as err:
        _refuse(axes, str(err))
        return {"seconds": time.perf_counter() - start, "message": str(err), "u_top": np.nan}
    view = _view(axes, two)
    _show_profiles(axes["c"], view, s, one)
    _show_history(axes["u"], view.history, one)
    _show_layer(axes["layer"], view, one)
    _show_plate(axes["plate"], view, two)
    _show_indicator(fig, one)
    return {"seconds": time.perf_counter() - start, "message": "", "u_top": float(one["u"][-1, -1]),
            "linear_error": one["linearisation"].error2}


@dataclass
class _View:
    """The artists of one figure that moves update: (solid, dashed) line pairs of c(x) at
    the picked times, u(surface, t), the layer's nodes before/after, the deformed plate's
    cells (PolyCollection) and its undeformed boundary (LineCollection).  Each carries a
    group id (``GID`` + role, unique in the figure) by which it is found again in its axes:
    no registry keeps a figure alive."""

    pairs: list
    history: object
    before: object
    after: object
    cells: object
    boundary: object


GID = "hydrolab.interactive:"


def _tagged(ax, role: str) -> list:
    """The artists of ``ax`` tagged with ``role`` (or ``role`` and a number), in drawing
    order."""
    return [a for a in ax.get_children()
            if (a.get_gid() or "").rstrip("0123456789").rstrip() == GID + role]


def _tag(artist, role: str):
    """``artist`` with the group id of ``role``."""
    artist.set_gid(GID + role)
    return artist


def _view(axes: dict, two: dict) -> _View:
    """The figure's artists, made now if absent (first draw, or the axes were cleared)."""
    found = [_tagged(axes[name], role) for name, role in (
        ("u", "history"), ("layer", "before"), ("layer", "after"), ("plate", "cells"),
        ("plate", "boundary"))]
    if not all(found):
        return _build(axes, two)
    pairs = list(zip(_tagged(axes["c"], "c"), _tagged(axes["c"], "c exact")))
    return _View(pairs, *(artists[0] for artists in found))


def _build(axes: dict, two: dict) -> _View:
    """Empty artists and the fixed labels of the four axes, cleared first (of a refusal's
    message); the plate's artists are drawn for the mesh of ``two``."""
    from . import plot
    for ax in axes.values():
        if ax.has_data() or ax.texts or ax.get_title():     # (fresh axes need no clearing)
            ax.clear()
    axes["c"].set(xlabel="x from the mid-plane (mm)", ylabel="c (mol/m³)")
    plot.histories(axes["u"], [0.0], {"top": [0.0]}, "u at the surface (µm)", logx=False)
    ax = axes["layer"]
    before, = ax.plot([], [], "o", color="0.6", ms=3, label="before")
    after, = ax.plot([], [], "o", color="C0", ms=3, label="after")
    ax.set(xlim=(-0.6, 1.6), xticks=[0, 1], xticklabels=["t = 0", "end"], ylabel="height (mm)")
    ax.set_title("layer", y=TITLE_Y)
    plot.outline(axes["plate"], two["nodes"], two["cells"], two["u"], 1.0, edgecolor="C0")
    plot.outline(axes["plate"], two["nodes"], two["cells"], edgecolor="0.3", linestyle=":",
                 boundary_only=True, linewidth=0.9)
    cells, boundary = axes["plate"].collections[-2:]
    return _View([], _tag(axes["u"].lines[-1], "history"), _tag(before, "before"),
                 _tag(after, "after"), _tag(cells, "cells"), _tag(boundary, "boundary"))


def _refuse(axes: dict, message: str) -> None:
    """Clear the figure and show why the settings were refused (the next valid move
    rebuilds the artists)."""
    for ax in axes.values():
        ax.clear()
    for label in [t for t in axes["c"].figure.texts if t.get_gid() == GID + "indicator"]:
        label.remove()
    axes["c"].text(0.02, 0.5, message, wrap=True, fontsize=8, transform=axes["c"].transAxes)


def _show_profiles(ax, view: _View, s: Settings, one: dict) -> None:
    """c(x) + c0 (mol/m³) against x (mm) at up to four times of the run (solid) and the
    exact series there (dashed), with a legend of the times."""
    picks = profile_picks(s, one["times"])
    exact = exact_layer(s, one["x"], one["times"][picks])
    resized = _resize_pairs(ax, view.pairs, picks.size)
    for (solid, dashed), k, ex in zip(view.pairs, picks, exact.T):
        solid.set_data(one["x"] * 1e3, one["c"][k] + s.c0)
        dashed.set_data(one["x"] * 1e3, ex + s.c0)
        solid.set_label(f"t = {one['times'][k]:.3g} s")
    if resized or ax.get_legend() is None:
        ax.legend(fontsize=8)
    for text, (solid, _) in zip(ax.get_legend().get_texts(), view.pairs):
        text.set_text(solid.get_label())
    ax.set_title(f"1D layer, {s.scheme}, {s.capacity} (dashed: exact series)", fontsize=8)
    rescale(ax)


def profile_picks(s: Settings, times: np.ndarray) -> np.ndarray:
    """Indices into the run's ``times`` of the profiles drawn: the first times at or after
    1, 5, 20 and 100 % of t_end (fewer where two coincide)."""
    return np.unique(np.searchsorted(times, s.t_end * np.array([0.01, 0.05, 0.2, 1.0])))


def _resize_pairs(ax, pairs: list, count: int) -> bool:
    """Grow or cut ``pairs`` to ``count`` (solid, dashed) lines of colours C0, C1, ...;
    True if it changed (the legend must then be remade)."""
    resized = len(pairs) != count
    while len(pairs) > count:
        for line in pairs.pop():
            line.remove()
    while len(pairs) < count:
        j = len(pairs)
        pairs.append((_tag(ax.plot([], [], color=f"C{j}")[0], f"c {j}"),
                      _tag(ax.plot([], [], ls="--", lw=0.8, color=f"C{j}")[0], f"c exact {j}")))
    return resized


def _show_history(ax, line, one: dict) -> None:
    """u at the surface (µm) against t (s), from t = 0 (u = 0 there: the initial state)."""
    line.set_data(one["times"], one["u"][:, -1] * 1e6)
    rescale(ax)


def _show_layer(ax, view: _View, one: dict) -> None:
    """The 1D layer's nodes before (grey, at 0) and after (blue, at 1) the run: height (mm),
    at true scale."""
    x, u = one["x"] * 1e3, one["u"][-1] * 1e3
    view.before.set_data(np.zeros_like(x), x)
    view.after.set_data(np.ones_like(x), x + u)
    rescale(ax)


def _show_plate(ax, view: _View, two: dict) -> None:
    """The plate's cells displaced by u at true scale (mm) and its undeformed boundary."""
    from . import plot
    view.cells.set_verts((two["nodes"] + two["u"])[plot.cell_corners(two["cells"])] * 1e3)
    view.boundary.set_segments(two["nodes"][plot.boundary_edges(two["cells"])] * 1e3)
    ax.set_title(f"plate at t = {two['t']:.3g} s (true scale)", fontsize=9, y=TITLE_Y)
    rescale(ax)


def _show_indicator(fig, one: dict) -> None:
    """A line in the figure's top left corner: the layer's max|c|/c0 and the linear model's
    estimated difference from rung 2 (red, naming the model that serves, above 5 %); one
    text artist, found again by its group id."""
    m = one["linearisation"]
    text = f"max|c|/c0 = {m.c_ratio:.2f}: linear model ≈ {m.error2:.1%} from rung 2 (finite strain)"
    text += f" (use model = {one['serves']!r})" if one["advice"] else ""
    found = [t for t in fig.texts if t.get_gid() == GID + "indicator"]
    label = found[0] if found else fig.text(0.01, 0.985, "", fontsize=8, va="top", gid=GID + "indicator")
    label.set_text(text)
    label.set_color("C3" if one["advice"] else "0.3")


def settings(**values) -> Settings:
    """Settings from slider values (unknown names are refused by the dataclass)."""
    return replace(Settings(), **values)
