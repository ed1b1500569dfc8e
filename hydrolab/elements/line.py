"""1D Lagrange elements (line2: linear, line3: quadratic), built on the generated kernels."""
from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import numpy as np

from . import _generated as g


@dataclass(frozen=True)
class LineElement:
    """A 1D element: local node order is (left end, right end, interior nodes).

    The kernels take element lengths h, shape (n_el,) in m, and return (n_el, nen, nen).
    """

    name: str
    order: int
    shape: Callable[[np.ndarray], np.ndarray]
    dshape: Callable[[np.ndarray], np.ndarray]
    stiffness: Callable[[np.ndarray], np.ndarray]
    mass: Callable[[np.ndarray], np.ndarray]
    coupling: Callable[[np.ndarray], np.ndarray]

    @property
    def nen(self) -> int:
        """Number of element nodes."""
        return self.order + 1


def _element(name: str, order: int) -> LineElement:
    kernels = {k: getattr(g, f"{name}_{k}") for k in ("shape", "dshape", "stiffness", "mass",
                                                     "coupling")}
    return LineElement(name=name, order=order, **kernels)


LINE2 = _element("line2", 1)
LINE3 = _element("line3", 2)
ELEMENTS = {e.name: e for e in (LINE2, LINE3)}


def get(name: str) -> LineElement:
    """The element called ``name`` ("line2" or "line3")."""
    if name not in ELEMENTS:
        raise ValueError(f"element = {name!r} is out of range: allowed one of {sorted(ELEMENTS)}")
    return ELEMENTS[name]
