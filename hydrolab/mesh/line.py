"""Line meshes of the 1D layer."""
from __future__ import annotations

import numpy as np

from ..fem.elements import line_of_order
from .mesh import Mesh
from ..errors import InputError


def line(length: float, n_el: int, order: int = 1) -> Mesh:
    """Uniform mesh of [0, length] with ``n_el`` elements of polynomial ``order`` (1 or 2).

    Nodes are numbered left to right; boundaries (and their point facets) are ``"left"``
    (x = 0) and ``"right"`` (x = length).

    >>> m = line(1.0, 2, order=2)
    >>> m.nodes[:, 0].tolist(), m.cells.tolist(), m.facets["right"].tolist()
    ([0.0, 0.25, 0.5, 0.75, 1.0], [[0, 2, 1], [2, 4, 3]], [[4]])
    """
    if not (isinstance(length, (int, float)) and np.isfinite(length) and length > 0):
        raise InputError(f"length = {length!r} is out of range: allowed a finite number > 0")
    if not (isinstance(n_el, (int, np.integer)) and n_el >= 1):
        raise InputError(f"n_el = {n_el!r} is out of range: allowed an integer >= 1")
    if order not in (1, 2):
        raise InputError(f"order = {order!r} is out of range: allowed 1 or 2")
    n_nodes = order * n_el + 1
    x = np.linspace(0.0, length, n_nodes)
    first = order * np.arange(n_el)
    ends = np.column_stack([first, first + order])
    cells = ends if order == 1 else np.column_stack([ends, first + 1])
    ends_of = {"left": np.array([0]), "right": np.array([n_nodes - 1])}
    return Mesh(x[:, None], cells, ends_of, {k: v[:, None] for k, v in ends_of.items()},
                element=line_of_order(order).name)
