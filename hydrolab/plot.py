"""Matplotlib only: arrays in, Axes out, no computation."""
from __future__ import annotations

import numpy as np


def profiles(ax, x, numeric, exact, times, label="c (mol/m³)"):
    """Numeric (markers) and exact (lines) profiles; numeric, exact: (nx, nt) arrays."""
    for k, t in enumerate(times):
        line, = ax.plot(x * 1e3, exact[:, k], lw=1)
        ax.plot(x * 1e3, numeric[:, k], "o", ms=3, color=line.get_color(), label=f"t = {t:.3g} s")
    ax.set_xlabel("x (mm)")
    ax.set_ylabel(label)
    ax.legend(fontsize=7)
    return ax


def convergence(ax, sizes, errors, rate, label, xlabel="h (m)"):
    """Log–log error against step or mesh size, with the fitted rate in the label."""
    ax.loglog(sizes, errors, "o-", label=f"{label}: rate {rate:.2f}")
    ax.set_xlabel(xlabel)
    ax.set_ylabel("relative L2 error")
    ax.grid(True, which="both", lw=0.3)
    ax.legend(fontsize=7)
    return ax
