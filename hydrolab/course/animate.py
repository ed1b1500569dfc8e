"""Animations of a run: the concentration front of a 1D layer and the swelling of a plate.

Written as HTML5 video (MP4) where ffmpeg is installed, else as an animated GIF (Pillow,
which matplotlib depends on); to a temporary file first, then renamed.  For a notebook, the
swelling front of a plate coloured by c (:func:`swelling_front`) is shown by a player held in
the page itself (:func:`jshtml`), which the book shows offline.
"""
from __future__ import annotations

from pathlib import Path

import matplotlib.animation as animation
import matplotlib.pyplot as plt
import numpy as np

from . import plot
from ..errors import InputError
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


#: the most frames :func:`swelling_front` draws (a notebook stores every one as a PNG)
MAX_FRAMES = 16


def cell_means(values: np.ndarray, cells: np.ndarray) -> np.ndarray:
    """The mean over each cell's nodes of nodal values: values (nt, n_nodes), cells
    (n_cells, nodes per cell) → (nt, n_cells), in the values' unit."""
    return np.asarray(values)[:, cells].mean(axis=-1)


def frame_levels(n_levels: int, frames: int = MAX_FRAMES) -> np.ndarray:
    """Indices of the kept time levels shown: all of them up to ``frames``, else ``frames``
    evenly spaced in index, the first and the last included."""
    return np.unique(np.linspace(0, n_levels - 1, min(n_levels, frames)).round().astype(int))


def swelling_front(result: Result, scale: float | None = None, c0: float = 0.0,
                   frames: int = MAX_FRAMES, figsize=(6.0, 2.5), dpi: int = 100,
                   interval: int = 400, label: str = "c (mol/m³)") -> animation.FuncAnimation:
    """The front of a 2D run: its mesh deformed (nodes + scale·u, drawn in mm) with each cell
    coloured by its mean c + c0 (mol/m³, :func:`cell_means`) under a colour bar fixed over the
    run, over the undeformed outline (dotted); the title gives t (s) and the scale.

    ``result``: nodes (n_nodes, 2) m, u (nt, n_nodes, 2) m, c (nt, n_nodes) mol/m³ (the
    increment over the reference; ``c0`` mol/m³ is added to it, 0 shows the increment itself).
    ``scale`` None takes :func:`hydrolab.course.examples.magnification`'s (1 when the
    displacements are already visible).  One frame per level of :func:`frame_levels`,
    ``interval`` ms apart.  The figure (``figsize`` in, ``dpi``) is not pyplot's, so a notebook
    shows only what :func:`jshtml` makes of the animation."""
    from matplotlib.figure import Figure
    from .examples import magnification
    if result.nodes.shape[1] != 2:
        raise InputError(f"nodes of dim = {result.nodes.shape[1]} are out of range for a swelling "
                         "front: allowed 2 (a plate or the section of a body of revolution)")
    scale = magnification(result) if scale is None else float(scale)
    levels = frame_levels(result.times.size, frames)
    corners = plot.cell_corners(result.cells)
    values = cell_means(result.c[levels], result.cells) + c0                 # (n_frames, n_cells)
    xy = (result.nodes + scale * result.u[levels]) * 1e3                     # (n_frames, n_nodes, 2) mm
    fig = Figure(figsize=figsize, dpi=dpi, layout="constrained")
    ax = fig.add_subplot()
    plot.outline(ax, result.nodes, result.cells, result.u[levels[0]], scale, facecolor="0.8",
                 edgecolor="0.25", linewidth=0.25)
    cells = ax.collections[-1]
    cells.set(array=values[0], cmap="viridis", clim=(values.min(), max(values.max(), values.min() + 1e-12)))
    plot.outline(ax, result.nodes, result.cells, edgecolor="0.2", linewidth=0.9, linestyle=":",
                 boundary_only=True)
    low, high = xy.reshape(-1, 2).min(axis=0), xy.reshape(-1, 2).max(axis=0)
    pad = 0.04 * (high - low).max()
    ax.set(xlim=(low[0] - pad, high[0] + pad), ylim=(low[1] - pad, high[1] + pad))
    fig.colorbar(cells, ax=ax, label=label, shrink=0.75, aspect=12)
    shown = "true scale" if scale == 1 else f"displacement × {scale:.3g}"
    title = ax.set_title("")

    def frame(i):
        cells.set_verts(xy[i][corners])
        cells.set_array(values[i])
        title.set_text(f"t = {result.times[levels[i]]:,.0f} s, {shown}")
        return cells, title
    frame(0)
    return animation.FuncAnimation(fig, frame, frames=levels.size, interval=interval, blit=False)


#: the player's buttons as text: matplotlib's player takes its icons from a web font
BUTTONS = {"minus": "−", "fast-backward": "|◀◀", "step-backward": "|◀", "play fa-flip-horizontal": "◀",
           "pause": "❚❚", "play": "▶", "step-forward": "▶|", "fast-forward": "▶▶|", "plus": "+"}


def jshtml(anim: animation.Animation) -> str:
    """The animation as a self-contained HTML player (frames as PNG at the figure's dpi, in
    the page): matplotlib's ``to_jshtml`` without the web font it links for its buttons'
    icons, whose labels are text instead, so that a page shows it offline."""
    import re
    import matplotlib
    with matplotlib.rc_context({"savefig.dpi": "figure"}):
        html = anim.to_jshtml()
    html = re.sub(r"<link[^>]*font-awesome[^>]*>", "", html)
    icon = lambda m: BUTTONS.get(m.group(1), m.group(1)).replace("▶", "▶\ufe0e").replace("◀", "◀\ufe0e")
    return re.sub(r'<i class="fa fa-([a-z -]+?)"></i>', icon, html)
