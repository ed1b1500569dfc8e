"""PNG frames of a figure that a slider redraws in part: what does not move (the axes, their
ticks and labels) is drawn once and kept; each frame draws only what a move changes.

A slider's callback changes the data of a figure's lines and collections, a legend, a title
or a note, and sometimes the axes' limits.  Drawing every text of the figure again (its
hundred or so tick labels, axis labels and titles) is what a full draw spends most of its
time on, so :class:`Frames` keeps a picture of the figure without its moving artists (the
"background"), and for a frame puts the background back and draws the moving artists over it
(matplotlib's blitting, on the Agg canvas).  The background is drawn again whenever what it
shows may have changed: the axes' limits, scales or artists, or the figure's size.  So that
most moves keep the limits, :func:`rescale` keeps an axes' limits while its data fill them.

Moving artists are, in every axes: its lines, collections, texts, images, legend and title;
in the figure: its texts.  They are drawn over the background in that order, so where a
curve crosses a spine or a tick it is drawn over it (a full draw puts the spines over the
curves); every other pixel is the full draw's.  A moving artist that reaches into an axes
drawn after its own (which a full draw would lay over it) makes its frame a full draw.

The PNG is written with zlib's fastest level and no row filters (a frame is shown once, not
stored): :func:`png_bytes`.

Texts and legends that look as in an earlier frame are pasted from their pictures
(:mod:`hydrolab.course.sprites`): laying out and rendering glyphs was most of a frame's time.
"""
from __future__ import annotations

import struct
import zlib

import numpy as np

from .sprites import Sprites

PNG_LEVEL = 1       # zlib level of a frame's PNG: the fastest (3-4× faster than the default 6)


def moving(fig) -> list:
    """The artists a move may change, in the order they are drawn (see the module
    docstring)."""
    out = []
    for ax in fig.axes:
        out += list(ax.lines) + list(ax.collections) + list(ax.texts) + list(ax.images)
        out += [a for a in (ax.get_legend(), ax.title) if a is not None]
    return out + list(fig.texts)


def layout(fig) -> tuple:
    """What the background shows besides the moving artists: the figure's size and, per
    axes, its limits, scales, and which artists it holds (a new artist may change the
    background, a legend's place say)."""
    parts = [tuple(fig.get_size_inches()), fig.dpi]
    for ax in fig.axes:
        parts += [ax.get_xlim(), ax.get_ylim(), ax.get_xscale(), ax.get_yscale(),
                  ax.get_xlabel(), ax.get_ylabel(),
                  tuple(id(a) for a in ax.get_children())]
    return tuple(parts)


class Frames:
    """PNG frames of ``fig`` (a figure on the Agg canvas, or one whose canvas can be
    replaced by it): call :meth:`png` after each move.  ``redrawn`` counts the frames that
    drew the background again, or the whole figure (when another axes would cover a moving
    artist)."""

    def __init__(self, fig):
        from matplotlib.backends.backend_agg import FigureCanvasAgg
        if not isinstance(fig.canvas, FigureCanvasAgg):
            FigureCanvasAgg(fig)                       # the canvas blitting works on
        self.fig = fig
        self._background = None
        self._layout = None
        self.redrawn = 0
        self.frames = 0
        self.sprites = Sprites(fig)

    def png(self) -> bytes:
        """The figure as it is now, as PNG bytes (RGBA, the figure's dpi)."""
        canvas = self.fig.canvas
        now = layout(self.fig)
        artists = moving(self.fig)
        self.frames += 1
        extents: dict = {}                            # id → window extent, measured once
        if self._covered(artists, extents):          # a full draw lays it under another axes
            canvas.draw()
            self._background = None
            self.redrawn += 1
            return self._encode(np.asarray(canvas.buffer_rgba()))
        if self._background is None or now != self._layout:
            self._draw_background(artists)
            self._layout = layout(self.fig)          # (drawing may settle the limits)
            extents.clear()                          # (and so move a legend placed "best")
        else:
            canvas.restore_region(self._background)
        renderer = canvas.get_renderer()
        rgba = np.asarray(canvas.buffer_rgba())
        for artist in artists:
            if artist.get_visible():
                self.sprites.draw(artist, renderer, rgba, extents.get(id(artist)))
        return self._encode(rgba)

    def _covered(self, artists: list, extents: dict) -> bool:
        """Whether a full draw would cover part of a moving artist by another axes drawn after
        its own (a refusal's long message, say): then only a full draw shows the figure as it
        is.  Clipped artists stay inside their axes, so only the others are measured (into
        ``extents``, by id), and axes that overlap each other are always covered."""
        boxes = [ax.get_window_extent() for ax in self.fig.axes]
        if any(a.overlaps(b) for i, a in enumerate(boxes) for b in boxes[i + 1:]):
            return True
        renderer = self.fig.canvas.get_renderer()
        order = {id(ax): k for k, ax in enumerate(self.fig.axes)}
        for artist in artists:
            k = order.get(id(artist.axes)) if artist.axes is not None else None
            if k is None or not artist.get_visible() or (artist.get_clip_on()
                                                          and artist.get_clip_box() is not None):
                continue
            extent = extents[id(artist)] = artist.get_window_extent(renderer)
            if any(extent.overlaps(b) for b in boxes[k + 1:]):
                return True
        return False

    def _draw_background(self, artists: list) -> None:
        """Draw the figure without ``artists`` and keep the picture."""
        shown = [a for a in artists if a.get_visible()]
        for a in shown:
            a.set_visible(False)
        try:
            self.fig.canvas.draw()
        finally:
            for a in shown:
                a.set_visible(True)
        self._background = self.fig.canvas.copy_from_bbox(self.fig.bbox)
        self.sprites.clear()
        self.redrawn += 1

    def _encode(self, rgba: np.ndarray) -> bytes:
        return png_bytes(rgba, self.fig.dpi)


def png_bytes(rgba: np.ndarray, dpi: float) -> bytes:
    """An RGBA image (h, w, 4) uint8 as PNG bytes: no row filter (PNG filter type 0) and
    zlib's fastest level, the resolution ``dpi`` in its pHYs chunk (PNG specification, 2nd
    ed., §11).  A third of the time of Pillow's writer on a slider's frame, whose adaptive row
    filters cost more than they save here (and RGB would cost a strided copy of the pixels,
    more than the alpha bytes cost zlib)."""
    h, w, depth = rgba.shape
    rows = np.empty((h, w * depth + 1), np.uint8)
    rows[:, 0] = 0                                          # filter type 0: none
    rows[:, 1:] = rgba.reshape(h, w * depth)
    per_metre = round(dpi / 0.0254)
    return b"".join([b"\x89PNG\r\n\x1a\n",
                     _chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 6, 0, 0, 0)),
                     _chunk(b"pHYs", struct.pack(">IIB", per_metre, per_metre, 1)),
                     _chunk(b"IDAT", zlib.compress(rows, PNG_LEVEL)),
                     _chunk(b"IEND", b"")])


def _chunk(kind: bytes, data: bytes) -> bytes:
    """A PNG chunk: length, type, data, CRC-32 of type and data."""
    return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data))


#: a move keeps an axes' limits while its data stay inside them and span at least this share
#: of them in each direction: only the curves are then redrawn
KEEP = 0.5


def rescale(ax) -> None:
    """Data limits from the artists now shown, and the view limits from them (the axes'
    margins; limits that were set by hand stay), unless the data still fill the limits the
    axes have (:data:`KEEP`): then those stay, and a frame redraws only the data."""
    ax.relim()
    keep_x = fills(ax.dataLim.intervalx, ax.get_xlim())
    keep_y = fills(ax.dataLim.intervaly, ax.get_ylim())
    if not (keep_x and keep_y):
        ax.autoscale_view(scalex=not keep_x, scaley=not keep_y)


def fills(data, view) -> bool:
    """Whether the interval ``data`` lies inside ``view`` and spans at least KEEP of it."""
    (d0, d1), (v0, v1) = sorted(data), sorted(view)
    return bool(np.isfinite([d0, d1]).all() and v0 <= d0 and d1 <= v1
                and d1 - d0 >= KEEP * (v1 - v0) > 0)


__all__ = ["KEEP", "Frames", "fills", "layout", "moving", "png_bytes", "rescale"]
