"""Structured meshes of a rectangle: Q4 or Q9 cells, optionally graded, or cells cut from
those squares as the element's ``split`` says (two T3 or T6 triangles, a Q8 without the
centre node)."""
from __future__ import annotations

import numpy as np

from ..fem.elements import get
from .mesh import Mesh
from ..errors import InputError

SIDES = ("left", "right", "bottom", "top")


def graded_coordinates(length: float, n: int, ratio_start: float = 1.0,
                       ratio_end: float = 1.0) -> np.ndarray:
    """n + 1 coordinates on [0, length]; element sizes shrink geometrically towards an end by
    the given ratio (largest/smallest element); both ends graded: each half towards its end.

    >>> graded_coordinates(1.0, 2).tolist()
    [0.0, 0.5, 1.0]
    >>> x = graded_coordinates(1.0, 4, ratio_end=8.0); bool(np.isclose((x[1]-x[0])/(x[4]-x[3]), 8.0))
    True
    """
    for name, r in (("ratio_start", ratio_start), ("ratio_end", ratio_end)):
        if not (_real(r) and np.isfinite(r) and r >= 1.0):
            raise InputError(f"{name} = {r!r} is out of range: allowed a finite number >= 1")

    def towards_end(n_el, ratio):
        q = ratio ** (1.0 / max(n_el - 1, 1)) if n_el > 1 else 1.0
        sizes = q ** -np.arange(n_el, dtype=float)
        return np.concatenate([[0.0], np.cumsum(sizes) / sizes.sum()])

    if ratio_start > 1.0 and ratio_end > 1.0:
        half = n // 2
        left = towards_end(half, ratio_start)[::-1]
        right = towards_end(n - half, ratio_end)
        return length * np.concatenate([(1 - left) / 2, 0.5 + right[1:] / 2])
    if ratio_start > 1.0:
        return length * (1 - towards_end(n, ratio_start)[::-1])
    return length * towards_end(n, ratio_end)


def _check(lx, ly, nx, ny, grading):
    for name, v in (("lx", lx), ("ly", ly)):
        if not (_real(v) and np.isfinite(v) and v > 0):
            raise InputError(f"{name} = {v!r} is out of range: allowed a finite number > 0")
    for name, v in (("nx", nx), ("ny", ny)):
        if not (isinstance(v, (int, np.integer)) and v >= 1):
            raise InputError(f"{name} = {v!r} is out of range: allowed an integer >= 1")
    unknown = set(grading) - set(SIDES)
    if unknown:
        raise InputError(f"grading: sides {sorted(unknown)} out of range: allowed {SIDES}")
    for side, r in grading.items():
        if not (_real(r) and np.isfinite(r) and r >= 1.0):
            raise InputError(f"grading.{side} = {r!r} is out of range: allowed a finite number >= 1")


def _real(v) -> bool:
    return isinstance(v, (int, float, np.floating, np.integer)) and not isinstance(v, bool)


def rectangle(lx: float, ly: float, nx: int, ny: int, element: str = "q4",
              grading: dict | None = None) -> Mesh:
    """Structured mesh of [0, lx] × [0, ly] with nx × ny Q4 or Q9 cells, or the cells the
    element's ``split`` cuts from each of those squares (two T3 or T6 triangles along the
    diagonal, a Q8 without the centre; unused nodes dropped).

    ``grading`` maps side names to size ratios (>= 1), refining towards those sides, e.g.
    ``{"top": 4.0}``.  Boundaries and facets are named left, right, bottom, top.

    >>> m = rectangle(2.0, 1.0, 2, 1)
    >>> m.nodes.shape, m.cells.tolist(), m.facets["bottom"].tolist()
    ((6, 2), [[0, 1, 4, 3], [1, 2, 5, 4]], [[0, 1], [1, 2]])
    """
    el = get(element, dim=2)
    grading = dict(grading or {})
    _check(lx, ly, nx, ny, grading)
    x = graded_coordinates(lx, nx, grading.get("left", 1.0), grading.get("right", 1.0))
    y = graded_coordinates(ly, ny, grading.get("bottom", 1.0), grading.get("top", 1.0))
    square = el if el.split is None else get(el.split[0], dim=2)
    if square.order == 2:                           # straight edges, midside nodes at midpoints
        x = np.insert(x, np.arange(1, x.size), (x[:-1] + x[1:]) / 2)
        y = np.insert(y, np.arange(1, y.size), (y[:-1] + y[1:]) / 2)
    mesh = _structured(x, y, square.order, square.name)
    if el.split is None:
        return mesh
    cells = np.concatenate([mesh.cells[:, list(piece)] for piece in el.split[1]])
    return compact(Mesh(mesh.nodes, cells, mesh.boundaries, mesh.facets, el.name))


def compact(mesh: Mesh) -> Mesh:
    """``mesh`` without the nodes no cell uses (the centres a q9 square loses to q8), its
    nodes renumbered in their order; sets and facets follow."""
    used = np.unique(mesh.cells)
    if used.size == mesh.n_nodes:
        return mesh
    new = np.full(mesh.n_nodes, -1)
    new[used] = np.arange(used.size)
    return Mesh(mesh.nodes[used], new[mesh.cells], {k: new[v] for k, v in mesh.boundaries.items()},
                {k: new[v] for k, v in mesh.facets.items()}, mesh.element)


def _edges(on_line: np.ndarray, p: int) -> np.ndarray:
    """Edges (end, end[, middle]) along a line of nodes, (n_f, p + 1)."""
    cols = [on_line[:-p:p], on_line[p::p]] + ([on_line[1::p]] if p == 2 else [])
    return np.column_stack(cols)


def _structured(x, y, p, element):
    nxn = x.size
    xx, yy = np.meshgrid(x, y)                         # node (i, j) has index j * nxn + i
    nodes = np.column_stack([xx.ravel(), yy.ravel()])
    idx = lambda i, j: j * nxn + i
    i, j = np.meshgrid(p * np.arange((x.size - 1) // p), p * np.arange((y.size - 1) // p))
    i, j = i.ravel(), j.ravel()
    corners = [idx(i, j), idx(i + p, j), idx(i + p, j + p), idx(i, j + p)]
    if p == 1:
        cells = np.column_stack(corners)
    else:
        mids = [idx(i + 1, j), idx(i + 2, j + 1), idx(i + 1, j + 2), idx(i, j + 1), idx(i + 1, j + 1)]
        cells = np.column_stack(corners + mids)
    line_x, line_y = np.arange(nxn), np.arange(y.size)
    sides = {"bottom": idx(line_x, 0), "top": idx(line_x, y.size - 1),
             "left": idx(0, line_y), "right": idx(nxn - 1, line_y)}
    facets = {name: _edges(nodes_on, p) for name, nodes_on in sides.items()}
    return Mesh(nodes, cells, {k: v.astype(int) for k, v in sides.items()},
                {k: v.astype(int) for k, v in facets.items()}, element)
