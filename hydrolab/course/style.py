"""One style for the course: figures at 110 dpi, no text under 8 pt, visible reference lines,
and warnings shown as one line.  Notebooks call :func:`use` once, after importing
matplotlib."""
from __future__ import annotations

#: matplotlib rcParams of the course
STYLE = {"figure.dpi": 110, "savefig.dpi": 110, "font.size": 9, "axes.titlesize": 9,
         "axes.labelsize": 9, "legend.fontsize": 8, "xtick.labelsize": 8, "ytick.labelsize": 8,
         "lines.linewidth": 1.4, "grid.linewidth": 0.4, "grid.alpha": 0.6}
#: the smallest font (pt) a course figure may use
SMALLEST_FONT = 8
#: the widest a figure is shown in the book (CSS px, 1/96 in): the article column of the book's
#: theme at a desktop window of 1440 px or more (measured in Chromium; 688 px at 1280)
BOOK_WIDTH_PX = 790


def widest_figure_inches() -> float:
    """The widest figure (in) whose smallest text still reads at :data:`SMALLEST_FONT` pt in
    the book: a wider one is scaled down to :data:`BOOK_WIDTH_PX` and its text with it.  A
    figure of w in is scaled by BOOK_WIDTH_PX / (96 w) whatever its dpi, so w ≤ 790 / 96."""
    return BOOK_WIDTH_PX / 96


def widest_figure_pixels() -> int:
    """:func:`widest_figure_inches` at the course's dpi: the widest stored PNG (px)."""
    return int(widest_figure_inches() * STYLE["figure.dpi"])


def use() -> dict:
    """Apply :data:`STYLE` to matplotlib, and show warnings as "Category: message" (not with
    the kernel's temporary file name and the source line that raised them); returns STYLE."""
    import warnings

    import matplotlib.pyplot as plt
    plt.rcParams.update(STYLE)
    warnings.formatwarning = one_line
    return STYLE


def one_line(message, category, filename, lineno, line=None) -> str:
    """A warning as the course shows it: its category and its message, one line."""
    return f"{category.__name__}: {message}\n"
