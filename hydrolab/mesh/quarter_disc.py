"""Structured mesh of a quarter disc: the unit square's mesh moved by the concentric
(Shirley–Chiu) square-to-disc map, which keeps every cell non-degenerate."""
from __future__ import annotations

import numpy as np

from .mesh import Mesh
from .rectangle import rectangle
from .transform import moved
from ..errors import InputError

#: the named boundaries (and facet sets) of :func:`quarter_disc`
QUARTER_DISC_SIDES = ("axis", "equator", "surface", "left", "bottom")


def concentric_map(points: np.ndarray, radius: float) -> np.ndarray:
    """The concentric map of the unit square onto the quarter disc of ``radius`` (m).

    For u >= v: r = u, φ = (π/4)·v/u; else r = v, φ = π/2 − (π/4)·u/v; then
    (x, y) = radius·r·(cos φ, sin φ).  Its Jacobian determinant is π·radius²/4 everywhere
    (it preserves area up to that factor, and orientation): the lines u = 1 and v = 1 go to
    the arc, u = 0 to the axis x = 0, v = 0 to the equator y = 0, and u = v to φ = π/4.
    Unlike the elliptical map it stays non-degenerate at the corner (1, 1).

    Parameters
    ----------
    points : (n, 2) positions (u, v) in the unit square [0, 1]².
    radius : the disc's radius in m.

    Returns
    -------
    (n, 2) positions (x, y) in m; exactly 0 on the axis and on the equator.

    >>> uv = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 0.5]])
    >>> concentric_map(uv, 2.0).round(6).tolist()
    [[0.0, 0.0], [2.0, 0.0], [1.414214, 1.414214], [0.0, 1.0]]
    """
    u, v = points[:, 0], points[:, 1]
    r = np.maximum(u, v)
    lower = u >= v
    ratio = np.divide(np.where(lower, v, u), r, out=np.zeros_like(r), where=r > 0)
    phi = np.where(lower, np.pi / 4 * ratio, np.pi / 2 - np.pi / 4 * ratio)
    x, y = radius * r * np.cos(phi), radius * r * np.sin(phi)
    x[u == 0], y[v == 0] = 0.0, 0.0                   # cos(π/2) is not 0 in floating point
    return np.column_stack([x, y])


def quarter_disc(radius: float, n: int, element: str = "q4") -> Mesh:
    """Structured mesh of the quarter disc x >= 0, y >= 0, x² + y² <= radius² (m).

    The mesh of ``rectangle(1, 1, n, n, element)`` (q4, q9, t3 or t6 cells; triangles cut
    along the diagonal u = v of the square) moved by :func:`concentric_map`: all nodes,
    midside and centre nodes included, sit at their mapped positions, so a quadratic edge
    on the arc has its three nodes on the circle.  The arc is cut into 2n edges of equal
    angle π/(4n); :func:`~hydrolab.mesh.moved` checks every cell is counter-clockwise.

    One cell is poor for quadrilaterals, whatever the map: the corner (1, 1) of the square
    lies on the arc between two arc edges, so its q4/q9 cell has an angle π − π/(4n) there.
    det J at that node over its largest value in the cell is ≈ 0.31/n (q4), ≈ 0.012/n³ (q9);
    at quadrature points it stays above 0.27 (q4) and 0.44 (q9).  Triangles (t3, t6) are cut
    along that diagonal and keep their shape (ratio 1 and 0.86 for every n).

    Boundaries and facets: ``"axis"`` (x = 0, from the centre up), ``"equator"`` (y = 0, from
    the centre out), ``"surface"`` (the arc, counter-clockwise from (radius, 0)); ``"left"``
    and ``"bottom"`` are the same sets as axis and equator (the names symmetry conditions of
    a rectangle use).

    Parameters
    ----------
    radius : the radius in m, finite and > 0.
    n : cells along each side of the square (an integer >= 1): n² quadrilaterals or 2n²
        triangles.
    element : "q4", "q9", "t3" or "t6".

    >>> m = quarter_disc(2.0, 2)
    >>> m.nodes.shape, m.n_el, m.facets["surface"].tolist()
    ((9, 2), 4, [[2, 5], [5, 8], [8, 7], [7, 6]])
    >>> np.hypot(*m.nodes[m.boundaries["surface"]].T).round(12).tolist()
    [2.0, 2.0, 2.0, 2.0, 2.0]
    """
    if not (isinstance(radius, (int, float, np.floating)) and np.isfinite(radius) and radius > 0):
        raise InputError(f"radius = {radius!r} is out of range: allowed a finite number > 0 (m)")
    if not (isinstance(n, (int, np.integer)) and n >= 1):
        raise InputError(f"n = {n!r} is out of range: allowed an integer >= 1")
    square = rectangle(1.0, 1.0, n, n, element)

    def concentric(points):
        return concentric_map(points, float(radius))

    disc = moved(square, concentric)
    b, f = square.boundaries, square.facets
    top_back = f["top"][::-1][:, [1, 0] + list(range(2, f["top"].shape[1]))]
    boundaries = {"axis": b["left"], "equator": b["bottom"],
                  "surface": np.concatenate([b["right"], b["top"][::-1][1:]])}
    facets = {"axis": f["left"], "equator": f["bottom"],
              "surface": np.concatenate([f["right"], top_back])}
    for alias, name in (("left", "axis"), ("bottom", "equator")):
        boundaries[alias], facets[alias] = boundaries[name], facets[name]
    return Mesh(disc.nodes, disc.cells, boundaries, facets, disc.element)
