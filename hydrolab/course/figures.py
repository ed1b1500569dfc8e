"""Figures of the 1D verification study, written atomically under an output folder."""
from __future__ import annotations

from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np

from ..io import write_atomic
from ..model import Material
from ..problem import layer
from ..solve import integrate
from ..verify import analytic
from ..verify.studies import (C_LOAD, LENGTH, THEORY_TIME, layer_spatial_study, layer_time_study,
                              theory_space)
from . import plot


def save(fig, path: Path) -> Path:
    """Write ``fig`` to ``path`` atomically (no half-written figure), close it."""
    fig.tight_layout()
    write_atomic(path, lambda tmp: fig.savefig(tmp, dpi=90, format=Path(path).suffix[1:]))
    plt.close(fig)
    return Path(path)


def write_verification_figures(out) -> list[Path]:
    """Profiles against the exact series, and the convergence plots; returns the paths."""
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    m = Material()
    p = layer(m, LENGTH, 16, "line2", c_b=C_LOAD)
    scale = LENGTH**2 / m.effective_diffusivity()
    keep = scale * np.array([0.01, 0.05, 0.2, 1.0])
    times = np.union1d(np.linspace(0, keep[-1], 401), keep)
    states = {t: s for t, s in integrate(p, times, "backward-euler") if np.isin(t, keep)}
    x = p.mesh.nodes[:, 0]
    numeric = np.column_stack([states[t].c for t in keep])
    exact, _ = analytic.concentration_load(x, keep, m, LENGTH, C_LOAD)
    fig, ax = plt.subplots(figsize=(5, 3.2))
    plot.profiles(ax, x, numeric, exact, keep)
    ax.set_title("concentration load, 16 linear elements, backward Euler")
    paths = [save(fig, out / "profiles_1d.png")]
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(8.2, 3.4))
    for el in ("line2", "line3"):
        s = layer_spatial_study(el)
        plot.convergence(a1, s["h"], s["err_c"], s["rate_c"], f"{el} c")
        plot.convergence(a1, s["h"], s["err_u"], s["rate_u"], f"{el} u")
    for sch in THEORY_TIME:
        s = layer_time_study(sch)
        plot.convergence(a2, s["dt"], s["err_c"], s["rate_c"], sch, xlabel="Δt (s)")
    paths.append(save(fig, out / "convergence_1d.png"))
    return paths
