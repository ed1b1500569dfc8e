"""The callbacks behind the sliders of ``12_interactive``: ordinary functions of the slider
values, which tests call directly.

A run is cached by its settings (a frozen dataclass), so moving a slider back costs nothing,
and within a run the step matrix is factored once (uniform steps).  Figures are redrawn, not
rebuilt.
"""
from __future__ import annotations

import time
from dataclasses import dataclass, replace
from functools import lru_cache

import numpy as np

from ..fem.elements import get
from ..mesh import rectangle
from ..model import Material
from ..problem import Dirichlet, Problem, layer
from ..solve import integrate
from ..verify import analytic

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
    scheme: str = "backward-euler"
    capacity: str = "lumped"

    def times(self) -> np.ndarray:
        n_steps = int(min(MAX_STEPS, max(2, np.ceil(self.t_end / self.dt))))
        return np.linspace(0.0, self.t_end, n_steps + 1)


THICKNESS, LENGTH = 4e-3, 22e-3


@lru_cache(maxsize=64)
def layer_run(s: Settings) -> dict:
    """The half thickness (2 mm) as a 1D layer under c_b: x (n,), times (nt,), c (nt, n), u (nt, n)."""
    m = Material(E=s.E, nu=s.nu, D=s.D, c0=s.c0, convention=s.convention)
    p = layer(m, THICKNESS / 2, s.n, "line2", c_b=s.c_b)
    t, states = s.times(), list(integrate(p, s.times(), s.scheme, capacity=s.capacity))
    return {"x": p.mesh.nodes[:, 0], "times": t, "c": np.array([st.c for _, st in states]),
            "u": np.array([st.u for _, st in states])}


@lru_cache(maxsize=16)
def plate_run(s: Settings) -> dict:
    """Example 1 on a coarse mesh (bottom clamped, c_b on the other sides): the final state."""
    m = Material(E=s.E, nu=s.nu, D=s.D, c0=s.c0, convention=s.convention)
    mesh = rectangle(LENGTH, THICKNESS, 5 * s.n // 2, s.n // 2, "q4")
    bcs = (Dirichlet("ux", "bottom", 0.0), Dirichlet("uy", "bottom", 0.0),
           *(Dirichlet("c", side, s.c_b) for side in ("left", "right", "top")))
    p = Problem(mesh, get("q4"), m, dirichlet=bcs)
    times = s.times()[:: max(1, s.times().size // 40)]
    *_, (t, st) = integrate(p, np.unique(np.r_[times, s.t_end]), "backward-euler", capacity="lumped")
    return {"nodes": mesh.nodes, "cells": mesh.cells, "t": t, "u": st.u, "c": st.c}


def exact_layer(s: Settings, x: np.ndarray, times: np.ndarray) -> np.ndarray:
    """The exact series of the slider's layer (:func:`analytic.concentration_load`):
    c (n_x, nt) mol/m³ at ``x`` (m) and ``times`` (s)."""
    m = Material(E=s.E, nu=s.nu, D=s.D, c0=s.c0, convention=s.convention)
    return analytic.concentration_load(x, times, m, THICKNESS / 2, s.c_b)[0]


def make_figure():
    """The figure the callbacks draw into: c(x, t), u(L, t), the deformed plate."""
    import matplotlib.pyplot as plt
    fig = plt.figure(figsize=(9, 5.2))
    # fixed margins: a tight layout per move would cost more than the solve
    grid = fig.add_gridspec(2, 3, height_ratios=[1, 0.9], width_ratios=[1, 1, 0.35],
                            left=0.08, right=0.98, bottom=0.07, top=0.94, wspace=0.35,
                            hspace=0.38)
    return fig, {"c": fig.add_subplot(grid[0, 0]), "u": fig.add_subplot(grid[0, 1]),
                 "layer": fig.add_subplot(grid[0, 2]), "plate": fig.add_subplot(grid[1, :])}


def draw(fig, axes, s: Settings) -> dict:
    """Solve (cached) and redraw the artists; returns {"seconds", "message", "u_top"}
    (message: why the settings were refused, else "").  The caller shows the figure
    (``plt.show()`` inline, ``fig.canvas.draw_idle()`` with an interactive backend)."""
    from . import plot
    start = time.perf_counter()
    for ax in axes.values():
        ax.clear()
    try:
        one, two = layer_run(s), plate_run(s)
    except ValueError as err:
        axes["c"].text(0.02, 0.5, str(err), wrap=True, fontsize=8, transform=axes["c"].transAxes)
        return {"seconds": time.perf_counter() - start, "message": str(err), "u_top": np.nan}
    picks = np.unique(np.searchsorted(one["times"], s.t_end * np.array([0.01, 0.05, 0.2, 1.0])))
    exact = exact_layer(s, one["x"], one["times"][picks])
    for j, k in enumerate(picks):
        line, = axes["c"].plot(one["x"] * 1e3, one["c"][k] + s.c0,
                               label=f"t = {one['times'][k]:.3g} s")
        axes["c"].plot(one["x"] * 1e3, exact[:, j] + s.c0, ls="--", lw=0.8,
                       color=line.get_color())
    axes["c"].set(xlabel="x from the mid-plane (mm)", ylabel="c (mol/m³)",
                  title=f"1D layer, {s.scheme}, {s.capacity} (dashed: exact series)")
    axes["c"].title.set_fontsize(8)
    axes["c"].legend(fontsize=8)
    plot.histories(axes["u"], one["times"], {"top": one["u"][:, -1] * 1e6},   # t = 0 at 0
                   "u at the surface (µm)", logx=False)
    _deformed_layer(axes["layer"], one)
    plot.outline(axes["plate"], two["nodes"], two["cells"], two["u"], 1.0, edgecolor="C0")
    plot.outline(axes["plate"], two["nodes"], two["cells"], edgecolor="0.3", linestyle=":",
                 boundary_only=True, linewidth=0.9)
    axes["plate"].set_title(f"plate at t = {two['t']:.3g} s (true scale)", fontsize=9)
    return {"seconds": time.perf_counter() - start, "message": "", "u_top": float(one["u"][-1, -1])}


def _deformed_layer(ax, one: dict) -> None:
    """The 1D layer's nodes before (grey) and after (blue) the run, at true scale."""
    x, u = one["x"] * 1e3, one["u"][-1] * 1e3
    ax.plot(np.zeros_like(x), x, "o", color="0.6", ms=3, label="before")
    ax.plot(np.ones_like(x), x + u, "o", color="C0", ms=3, label="after")
    ax.set(xlim=(-0.6, 1.6), xticks=[0, 1], xticklabels=["t = 0", "end"], ylabel="height (mm)",
           title="layer")


def settings(**values) -> Settings:
    """Settings from slider values (unknown names are refused by the dataclass)."""
    return replace(Settings(), **values)
