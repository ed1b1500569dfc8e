"""A step load on the 1D layer as a slider view: Δt·D/h², θ and the capacity.  Below the
monotonicity bound of :func:`hydrolab.solve.bounds.line2_bound` the first step from rest
undershoots (c < 0 next to the load); above it the step matrix is an M-matrix and it does not.
For Crank–Nicolson large ratios bring the other failure, steps that flip the highest modes.
"""
from __future__ import annotations

import time
import warnings

import numpy as np

from ..model import Material
from ..problem import layer
from ..solve import integrate
from ..solve.bounds import MonotonicityWarning, line2_bound
from ..errors import InputError

#: the layer (m), its linear elements, the step load (mol/m³) and the steps shown
L, N_EL, C_B, N_STEPS = 2e-3, 20, 20.0, 30


def run(ratio: float, theta: float = 1.0, capacity: str = "consistent",
        material: Material | None = None) -> dict:
    """The step load with Δt = ratio·h²/D and the θ-scheme.  Returns x (n,) m, times (nt,) s,
    c (nt, n) mol/m³, overshoot and undershoot (max c/c_b − 1, −min c/c_b over the steps, ≥ 0),
    first_undershoot (−min c/c_b after the first step, ≥ 0), bound_ratio (the bound as Δt D/h²),
    seconds (wall time)."""
    if not (np.isfinite(ratio) and ratio > 0):
        raise InputError(f"ratio = {ratio!r} is out of range: allowed a number > 0")
    start = time.perf_counter()
    m = material or Material()
    h = L / N_EL
    dt = ratio * h**2 / m.D
    times = dt * np.arange(N_STEPS + 1)
    with warnings.catch_warnings():                       # the warning's cause is the subject
        warnings.simplefilter("ignore", MonotonicityWarning)
        states = list(integrate(layer(m, L, N_EL, "line2", c_b=C_B), times, "theta",
                                theta=theta, capacity=capacity))
    c = np.array([s.c for _, s in states])
    return {"x": np.linspace(0.0, L, N_EL + 1), "times": times, "c": c,
            "overshoot": max(c[1:].max() / C_B - 1, 0.0), "undershoot": max(-c[1:].min() / C_B, 0.0),
            "first_undershoot": max(-c[1].min() / C_B, 0.0),
            "bound_ratio": line2_bound(m, h, theta, capacity) * m.D / h**2,
            "seconds": time.perf_counter() - start}


def draw(ax, ratio: float, theta: float = 1.0, capacity: str = "consistent") -> dict:
    """Draw c/c_b after steps 1, 2, 5 and 30 into ``ax``; returns :func:`run`'s dictionary."""
    r = run(ratio, theta, capacity)
    ax.clear()
    for k in (1, 2, 5, N_STEPS):
        ax.plot(r["x"] * 1e3, r["c"][k] / C_B, marker=".", label=f"step {k}")
    ax.axhline(0.0, color="0.3", lw=0.8)
    ax.axhline(1.0, color="0.3", lw=0.8, ls=":")
    side = "below" if ratio < r["bound_ratio"] else "above"
    ax.set(xlabel="x (mm)", ylabel="c / c_b",
           title=f"Δt D/h² = {ratio:.3g} ({side} the bound {r['bound_ratio']:.3f}), θ = {theta:g}, "
                 f"{capacity}: undershoot {100 * r['undershoot']:.2g} %, overshoot "
                 f"{100 * r['overshoot']:.2g} %")
    ax.title.set_fontsize(8)
    ax.legend(fontsize=8)
    return r
