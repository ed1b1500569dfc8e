"""One plotting style for the course: figures at 110 dpi, no text under 8 pt, visible
reference lines.  Notebooks call :func:`use` once, after importing matplotlib."""
from __future__ import annotations

#: matplotlib rcParams of the course
STYLE = {"figure.dpi": 110, "savefig.dpi": 110, "font.size": 9, "axes.titlesize": 9,
         "axes.labelsize": 9, "legend.fontsize": 8, "xtick.labelsize": 8, "ytick.labelsize": 8,
         "lines.linewidth": 1.4, "grid.linewidth": 0.4, "grid.alpha": 0.6}
#: the smallest font (pt) a course figure may use
SMALLEST_FONT = 8


def use() -> dict:
    """Apply :data:`STYLE` to matplotlib; returns it."""
    import matplotlib.pyplot as plt
    plt.rcParams.update(STYLE)
    return STYLE
