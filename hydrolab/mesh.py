"""Meshes: node coordinates, cells and named boundaries as plain arrays."""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np


@dataclass(frozen=True)
class Mesh:
    """A mesh.

    Attributes
    ----------
    nodes : (n_nodes, dim) coordinates in m.
    cells : (n_el, nen) zero-based node indices, in the element's local node order.
    boundaries : name -> array of node indices.
    facets : name -> (n_f, nfn) node indices of the boundary's edges (2D meshes), each in
        the edge element's order (end, end[, middle]).
    element : name of the element the cells are made for ("line2", "q4", "t6", ...).
    regions : name -> array of cell indices (e.g. gmsh physical surfaces).
    """

    nodes: np.ndarray
    cells: np.ndarray
    boundaries: dict = field(default_factory=dict)
    facets: dict = field(default_factory=dict)
    element: str = ""
    regions: dict = field(default_factory=dict)

    @property
    def dim(self) -> int:
        return self.nodes.shape[1]

    @property
    def n_nodes(self) -> int:
        return self.nodes.shape[0]

    @property
    def n_el(self) -> int:
        return self.cells.shape[0]


def line(length: float, n_el: int, order: int = 1) -> Mesh:
    """Uniform mesh of [0, length] with ``n_el`` elements of polynomial ``order`` (1 or 2).

    Nodes are numbered left to right; boundaries are ``"left"`` (x = 0) and ``"right"``.

    >>> m = line(1.0, 2, order=2)
    >>> m.nodes[:, 0].tolist(), m.cells.tolist()
    ([0.0, 0.25, 0.5, 0.75, 1.0], [[0, 2, 1], [2, 4, 3]])
    """
    if not (isinstance(length, (int, float)) and np.isfinite(length) and length > 0):
        raise ValueError(f"length = {length!r} is out of range: allowed a finite number > 0")
    if not (isinstance(n_el, (int, np.integer)) and n_el >= 1):
        raise ValueError(f"n_el = {n_el!r} is out of range: allowed an integer >= 1")
    if order not in (1, 2):
        raise ValueError(f"order = {order!r} is out of range: allowed 1 or 2")
    n_nodes = order * n_el + 1
    x = np.linspace(0.0, length, n_nodes)
    first = order * np.arange(n_el)
    ends = np.column_stack([first, first + order])
    cells = ends if order == 1 else np.column_stack([ends, first + 1])
    return Mesh(x[:, None], cells, {"left": np.array([0]), "right": np.array([n_nodes - 1])},
                element="line2" if order == 1 else "line3")
