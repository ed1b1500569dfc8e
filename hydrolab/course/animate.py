"""Animations of a run: the concentration front of a 1D layer and the swelling of a plate.

Written as HTML5 video (MP4) where ffmpeg is installed, else as an animated GIF (Pillow,
which matplotlib depends on); to a temporary file first, then renamed.
"""
from __future__ import annotations

from pathlib import Path

import matplotlib.animation as animation
import matplotlib.pyplot as plt
import numpy as np

from . import plot
from ..io import Result, write_atomic


def writer_for(path: Path) -> tuple[str, Path]:
    """("ffmpeg", path.mp4) when ffmpeg is available and an .mp4 was asked for, else
    ("pillow", path.gif)."""
    if path.suffix == ".mp4" and animation.writers.is_available("ffmpeg"):
        return "ffmpeg", path
    return "pillow", path.with_suffix(".gif")


def _write(anim, fig, path: Path, fps: int) -> Path:
    name, final = writer_for(Path(path))
    write_atomic(final, lambda tmp: anim.save(tmp, writer=name, fps=fps, dpi=72))
    plt.close(fig)
    return final


def concentration_front(result: Result, path, c0: float = 0.0, fps: int = 8) -> Path:
    """c(x, t) of a 1D result, one frame per kept time level; returns the written path."""
    x = result.nodes[:, 0]
    order = np.argsort(x)
    fig, ax = plt.subplots(figsize=(4.5, 3))
    line, = ax.plot(x[order] * 1e3, result.c[0][order] + c0)
    ax.set_ylim(np.min(result.c) + c0, np.max(result.c) + c0 + 1e-12)
    ax.set_xlabel("x (mm)")
    ax.set_ylabel("c (mol/m³)")
    title = ax.set_title("")

    def frame(k):
        line.set_ydata(result.c[k][order] + c0)
        title.set_text(f"t = {result.times[k]:.3g} s")
        return line, title
    anim = animation.FuncAnimation(fig, frame, frames=result.times.size, blit=False)
    return _write(anim, fig, path, fps)


def swelling(result: Result, path, scale: float = 1.0, fps: int = 8) -> Path:
    """The deformed 2D mesh (displacements × scale) over the undeformed outline."""
    fig, ax = plt.subplots(figsize=(6, 2.2))

    def frame(k):
        ax.clear()
        plot.outline(ax, result.nodes, result.cells, result.u[k], scale, edgecolor="C0")
        plot.outline(ax, result.nodes, result.cells, edgecolor="0.2", linewidth=0.9,
                     linestyle=":", boundary_only=True)
        ax.set_title(f"t = {result.times[k]:.3g} s, displacement × {scale:.3g}", fontsize=8)
        return ax.collections
    anim = animation.FuncAnimation(fig, frame, frames=result.times.size, blit=False)
    return _write(anim, fig, path, fps)
