"""Sliders described as data, made into ipywidgets only where someone can move them, and
drawn at a few values each (:func:`stills`) where no one can.

A notebook executed without a front end (nbgrader's autograder, ``jupyter nbconvert
--execute``) gains nothing from live widgets, and the Jupyter execution client can stall on a
cell that opens widget comms (an intermittent hang, kernel idle).  With the environment
variable ``HYDROLAB_HEADLESS`` set, :func:`interact` and :func:`panel` therefore call the
callback once with the controls' values and create no widget; otherwise they build the
ipywidgets and behave as ``ipywidgets.interact`` and ``interactive_output`` do.
"""
from __future__ import annotations

import os
from dataclasses import dataclass

HEADLESS = "HYDROLAB_HEADLESS"


@dataclass(frozen=True)
class Slider:
    """A numeric slider: value, bounds; ``log`` for a base-10 log slider (bounds are then
    exponents), ``integer`` for whole numbers."""
    description: str
    value: float
    min: float
    max: float
    step: float | None = None
    log: bool = False
    integer: bool = False

    def widget(self):
        import ipywidgets as w
        common = dict(value=self.value, min=self.min, max=self.max, description=self.description,
                      continuous_update=False)
        if self.step is not None:
            common["step"] = self.step
        if self.log:
            return w.FloatLogSlider(base=10, **common)
        return (w.IntSlider if self.integer else w.FloatSlider)(**common)


@dataclass(frozen=True)
class Choice:
    """Toggle buttons; the first option is the value."""
    description: str
    options: tuple

    @property
    def value(self):
        return self.options[0]

    def widget(self):
        import ipywidgets as w
        return w.ToggleButtons(options=list(self.options), description=self.description)


def headless() -> bool:
    """Whether no one can move a slider here (``HYDROLAB_HEADLESS`` is set and not "0")."""
    return os.environ.get(HEADLESS, "0") not in ("", "0")


def interact(fn, **controls):
    """``ipywidgets.interact(fn, **widgets)`` of the controls, or, headless, ``fn`` called
    once with their values (its result returned)."""
    if headless():
        return fn(**{k: c.value for k, c in controls.items()})
    import ipywidgets as w
    return w.interact(fn, **{k: c.widget() for k, c in controls.items()})


def panel(fn, controls: dict, columns: int = 2, picture: bool = False):
    """The controls in ``columns`` columns above ``interactive_output(fn, ...)``, or,
    headless, ``fn`` called once with their values (its result returned).

    ``picture``: ``fn`` returns (PNG bytes, note): the picture is the value of an image
    widget under the controls and the note, preformatted, that of an HTML widget under it
    (headless: the picture displayed and the note printed, None returned).  No output area is
    cleared and filled again: the page swaps one image's bytes, sent as a binary buffer (not
    base64), and sets one widget's text (lines printed into an output after a figure are a
    stream the page renders again with each move, which in Voilà cost 20–40 ms a move).  An
    error in ``fn`` shows its traceback as the note and leaves the last picture."""
    if headless():
        out = fn(**{k: c.value for k, c in controls.items()})
        if not picture:
            return out
        from IPython.display import Image, display
        png, note = out
        display(Image(png))
        print(note)
        return None
    import ipywidgets as w
    made = {k: c.widget() for k, c in controls.items()}
    items = list(made.values())
    per = -(-len(items) // columns)
    boxes = w.HBox([w.VBox(items[i:i + per]) for i in range(0, len(items), per)])
    if picture:
        return w.VBox([boxes, *_pictured(fn, made)])
    return w.VBox([boxes, w.interactive_output(fn, made)])


def _preformatted(text) -> str:
    import html
    return f"<pre>{html.escape(str(text))}</pre>"


def _pictured(fn, made: dict) -> list:
    """An image widget and an HTML widget showing what ``fn`` returns, (PNG, note), for the
    values of the widgets ``made``, drawn now and again on every change of one of them."""
    import traceback

    import ipywidgets as w
    image, shown = w.Image(format="png"), w.HTML()

    def redraw(_change=None):
        try:
            png, text = fn(**{k: m.value for k, m in made.items()})
        except Exception:                              # shown where the note goes
            shown.value = _preformatted(traceback.format_exc())
            return
        image.value, shown.value = png, _preformatted(text)
    for m in made.values():
        m.observe(redraw, "value")
    redraw()
    return [image, shown]


def _shown(value) -> str:
    return f"{value:.3g}" if isinstance(value, float) else str(value)


def stills(render, controls: dict, values: dict, gap: int = 6, stacked: bool = False,
           dpi: float = 110) -> list:
    """A few states per control for a reader who cannot move them: headless, for each control
    named in ``values``, one row of what ``render`` draws at each of ``values[name]`` (the other
    controls at their values); live, [] (the sliders show every state) and ``render`` is not
    called.  ``render(**settings)`` returns an RGBA image (h, w, 4), the same shape each time,
    and a note; a setting drawn once is not drawn again.  Returns [(caption, PNG bytes)], the
    caption in Markdown (the control, each value with its note), the images side by side (one
    above the other if ``stacked``), ``gap`` white pixels apart, in a palette of 128 colours (a
    third of the bytes of RGB), the PNG saying its resolution, ``dpi``."""
    if not headless():
        return []
    import io

    import numpy as np
    from PIL import Image
    base = {k: c.value for k, c in controls.items()}
    drawn: dict = {}
    rows = []
    for name, picks in values.items():
        shots = []
        for v in picks:
            key = tuple(sorted({**base, name: v}.items()))
            if key not in drawn:
                drawn[key] = render(**dict(key))
            shots.append(drawn[key])
        h, w = shots[0][0].shape[:2]
        white = np.full((gap, w, 4) if stacked else (h, gap, 4), 255, dtype=np.uint8)
        row = (np.vstack if stacked else np.hstack)(
            [part for image, _ in shots for part in (image, white)][:-1])
        png = io.BytesIO()
        palette = Image.fromarray(row[..., :3]).quantize(128, method=Image.Quantize.FASTOCTREE)
        palette.save(png, format="png", dpi=(dpi, dpi))
        notes = "; ".join(f"{_shown(v)}{' (default)' if v == base[name] else ''}: {note}"
                          for v, (_, note) in zip(picks, shots))
        rows.append((f"**{controls[name].description}** — {notes}", png.getvalue()))
    return rows
