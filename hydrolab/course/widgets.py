"""Sliders described as data, made into ipywidgets only where someone can move them.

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


def panel(fn, controls: dict, columns: int = 2):
    """The controls in ``columns`` columns above ``interactive_output(fn, ...)``, or,
    headless, ``fn`` called once with their values."""
    if headless():
        return fn(**{k: c.value for k, c in controls.items()})
    import ipywidgets as w
    made = {k: c.widget() for k, c in controls.items()}
    items = list(made.values())
    per = -(-len(items) // columns)
    boxes = [w.VBox(items[i:i + per]) for i in range(0, len(items), per)]
    return w.VBox([w.HBox(boxes), w.interactive_output(fn, made)])
