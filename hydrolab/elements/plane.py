"""2D reference elements: bilinear Q4, biquadratic Q9, linear T3 and quadratic T6."""
from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import numpy as np

from . import _generated_plane as g
from .line import LINE2, LINE3, LineElement
from ..quadrature import gauss_quad, gauss_triangle

# local node indices of the edges (end, end[, middle]), as derived in hydrolab/derive/plane.py
_EDGES = {
    "q4": ((0, 1), (1, 2), (2, 3), (3, 0)),
    "q9": ((0, 1, 4), (1, 2, 5), (2, 3, 6), (3, 0, 7)),
    "t3": ((0, 1), (1, 2), (2, 0)),
    "t6": ((0, 1, 3), (1, 2, 4), (2, 0, 5)),
}


@dataclass(frozen=True)
class PlaneElement:
    """A 2D Lagrange element.

    ``shape(xi, eta)`` -> (nq, nen); ``dshape(xi, eta)`` -> (nq, nen, 2);
    ``reference`` is "quad" ([−1, 1]²) or "triangle" (ξ, η ≥ 0, ξ + η ≤ 1).
    """

    name: str
    order: int
    reference: str
    shape: Callable
    dshape: Callable
    edges: tuple
    edge_element: LineElement

    @property
    def nen(self) -> int:
        return {"q4": 4, "q9": 9, "t3": 3, "t6": 6}[self.name]

    def quadrature(self, degree: int | None = None) -> tuple[np.ndarray, np.ndarray]:
        """Points (nq, 2) and weights (nq,) exact to ``degree`` (default 2·order: the mass
        matrix on affine elements; quadrilaterals get one more point per direction)."""
        degree = 2 * self.order if degree is None else degree
        if self.reference == "quad":
            return gauss_quad(degree // 2 + 1)
        return gauss_triangle(degree)

    def inside(self, ref: np.ndarray, tol: float = 1e-10) -> np.ndarray:
        """Whether reference points (..., 2) lie in the reference element (with ``tol``)."""
        xi, eta = ref[..., 0], ref[..., 1]
        if self.reference == "quad":
            return (np.abs(xi) <= 1 + tol) & (np.abs(eta) <= 1 + tol)
        return (xi >= -tol) & (eta >= -tol) & (xi + eta <= 1 + tol)


def _element(name, order, reference):
    return PlaneElement(name, order, reference, getattr(g, f"{name}_shape"),
                        getattr(g, f"{name}_dshape"), _EDGES[name], LINE2 if order == 1 else LINE3)


Q4 = _element("q4", 1, "quad")
Q9 = _element("q9", 2, "quad")
T3 = _element("t3", 1, "triangle")
T6 = _element("t6", 2, "triangle")
ELEMENTS = {e.name: e for e in (Q4, Q9, T3, T6)}


def get(name: str) -> PlaneElement:
    """The element called ``name`` (q4, q9, t3, t6)."""
    if name not in ELEMENTS:
        raise ValueError(f"element = {name!r} is out of range: allowed one of {sorted(ELEMENTS)}")
    return ELEMENTS[name]
