"""Pictures of a figure's texts and legends, drawn once and pasted while they look the same.

Drawing a text is most of a slider frame's cost (its glyphs are laid out and rendered each
time, about 3 ms a title or a legend at 110 dpi), yet most moves leave most texts as they
were: a legend of the same times, a title of the same scheme.  :class:`Sprites` draws such an
artist once onto a transparent canvas of the figure's size, keeps the part it covers (its
"picture", RGBA) under a key of everything that decides how it looks (:func:`key`), and
pastes the picture where the artist would be drawn, with the "over" rule that Agg uses to
draw it (:func:`paste`).  An artist whose look the key cannot describe (a text with a box or
path effects, a legend with handles that are not lines) is drawn as usual.

The key holds the artist's content and style and its place on the canvas in pixels; a
picture is valid for one figure size and dpi (the owner calls :meth:`Sprites.clear` when the
background is drawn again).
"""
from __future__ import annotations

import numpy as np
from matplotlib.colors import to_rgba
from matplotlib.legend import Legend
from matplotlib.lines import Line2D
from matplotlib.text import Text

KEPT = 64          # pictures kept at most (the oldest goes first)


def text_key(text: Text, placed: bool = True) -> tuple | None:
    """What decides how ``text`` looks, hashable; None if a text has a box, path effects,
    TeX or a clip path (drawn as usual).  ``placed``: with its position on the canvas (a
    legend's texts are placed by the legend, whose key holds its box)."""
    if (text.get_bbox_patch() is not None or text.get_path_effects() or text.get_usetex()
            or text.get_clip_path() is not None or text.get_agg_filter() is not None
            or text.get_sketch_params() is not None):
        return None
    where = ()
    if placed:
        x, y = text.get_transform().transform(text.get_unitless_position())
        clip = text.get_clip_box() if text.get_clip_on() else None
        where = (round(float(x), 3), round(float(y), 3),
                 None if clip is None else tuple(np.round(clip.bounds, 3)))
    return ("text", text.get_text(), where, to_rgba(text.get_color(), text.get_alpha()),
            hash(text.get_fontproperties()), text.get_rotation(), text.get_rotation_mode(),
            text.get_horizontalalignment(), text.get_verticalalignment(),
            text.get_linespacing(), text.get_wrap(), text.get_antialiased(),
            text.get_transform_rotates_text(), text.get_visible(), text.get_parse_math(),
            _hashable(text.get_fontfeatures()), _hashable(text.get_language()))


def _hashable(value):
    """A text's font features or language (None, a string, or a sequence) as a key part."""
    if value is None or isinstance(value, str):
        return value
    return tuple(value)


def line_key(line: Line2D) -> tuple:
    """What decides how a legend's sample line looks."""
    return ("line", to_rgba(line.get_color(), line.get_alpha()), line.get_linestyle(),
            line.get_linewidth(), str(line.get_marker()), line.get_markersize(),
            str(to_rgba(line.get_markerfacecolor())), str(to_rgba(line.get_markeredgecolor())),
            line.get_markeredgewidth(), line.get_drawstyle(), line.get_visible())


def legend_key(legend: Legend, renderer, box=None) -> tuple | None:
    """What decides how ``legend`` looks: its box on the canvas (where "best" put it; ``box``
    if measured already), its texts, title, sample lines and frame; None if it has other
    handles or effects."""
    handles = legend.legend_handles
    if (not all(isinstance(h, Line2D) for h in handles) or legend.get_path_effects()
            or legend.get_agg_filter() is not None):
        return None
    texts = tuple(text_key(t, placed=False) for t in legend.get_texts() + [legend.get_title()])
    if None in texts:
        return None
    frame = legend.get_frame()
    box = legend.get_window_extent(renderer) if box is None else box
    return ("legend", tuple(np.round(box.bounds, 3)), texts, tuple(line_key(h) for h in handles),
            legend.get_frame_on(),
            to_rgba(frame.get_facecolor()), to_rgba(frame.get_edgecolor()), frame.get_alpha(),
            frame.get_linewidth(), legend.get_alignment())


def key(artist, renderer, box=None) -> tuple | None:
    """The key of a text or a legend (None for any other artist, or one drawn as usual);
    ``box``: the artist's window extent, if measured already."""
    if isinstance(artist, Legend):
        return legend_key(artist, renderer, box)
    if type(artist) is Text:                     # (not its subclasses: annotations, ...)
        return text_key(artist)
    return None


def paste(canvas_rgba: np.ndarray, picture: tuple) -> None:
    """Lay ``picture`` (row, column, RGBA (h, w, 4) uint8, not premultiplied) over the canvas
    (H, W, 4) uint8, in place: Porter and Duff's "over", as Agg blends a drawing into the
    canvas (Agg's pixel format for matplotlib is plain RGBA)."""
    r0, c0, top = picture
    if top.size == 0:
        return
    under = canvas_rgba[r0:r0 + top.shape[0], c0:c0 + top.shape[1]]
    a = top[..., 3:4].astype(np.float32) / 255.0
    b = under[..., 3:4].astype(np.float32) / 255.0 * (1.0 - a)
    out_a = a + b
    rgb = (top[..., :3] * a + under[..., :3] * b) / np.where(out_a > 0, out_a, 1.0)
    under[..., :3] = np.rint(rgb).astype(np.uint8)
    under[..., 3:4] = np.rint(out_a * 255.0).astype(np.uint8)


class Sprites:
    """The pictures of ``fig``'s texts and legends: :meth:`draw` pastes an artist's picture
    (drawing it first if its key is new); ``made`` and ``reused`` count the two cases."""

    def __init__(self, fig):
        self.fig = fig
        self._pictures: dict = {}
        self._canvas = None
        self.made = self.reused = 0

    def clear(self) -> None:
        """Forget every picture (the figure's size, dpi or axes changed)."""
        self._pictures.clear()
        self._canvas = None

    def draw(self, artist, renderer, canvas_rgba: np.ndarray, box=None) -> None:
        """Draw ``artist`` into the canvas (H, W, 4) that ``renderer`` draws on: its picture
        if its key is known, else the artist itself (``box``: its window extent, if measured
        already in this state of the figure)."""
        k = key(artist, renderer, box)
        if k is None:
            artist.draw(renderer)
            return
        picture = self._pictures.get(k)
        if picture is None:
            picture = self._picture(artist, canvas_rgba.shape)
            if len(self._pictures) >= KEPT:
                self._pictures.pop(next(iter(self._pictures)))
            self._pictures[k] = picture
            self.made += 1
        else:
            self.reused += 1
        paste(canvas_rgba, picture)

    def _picture(self, artist, shape: tuple) -> tuple:
        """``artist`` drawn alone onto a transparent canvas of the figure's size: the smallest
        box of the pixels it covers, (row, column, RGBA (h, w, 4))."""
        from matplotlib.backends.backend_agg import RendererAgg
        height, width = shape[:2]
        if self._canvas is None or self._canvas.height != height or self._canvas.width != width:
            self._canvas = RendererAgg(width, height, self.fig.dpi)
        self._canvas.clear()
        artist.draw(self._canvas)
        rgba = np.asarray(self._canvas.buffer_rgba())
        covered = rgba[..., 3] > 0
        rows, cols = np.flatnonzero(covered.any(axis=1)), np.flatnonzero(covered.any(axis=0))
        if rows.size == 0:
            return 0, 0, np.zeros((0, 0, 4), np.uint8)
        return (int(rows[0]), int(cols[0]),
                rgba[rows[0]:rows[-1] + 1, cols[0]:cols[-1] + 1].copy())


__all__ = ["KEPT", "Sprites", "key", "legend_key", "line_key", "paste", "text_key"]
