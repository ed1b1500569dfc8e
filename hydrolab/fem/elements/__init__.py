"""Reference elements, one file each; this registry is the only list of them.

Adding an element: write its file (nodes, edges and the generated shape functions, see
``q4.py``), add its sympy derivation in ``hydrolab/derive``, and register it below.
"""
from __future__ import annotations

from . import line2, line3, point, q4, q9, t3, t6
from .element import Element
from ...errors import InputError

ELEMENTS: dict[str, Element] = {m.ELEMENT.name: m.ELEMENT
                                for m in (point, line2, line3, q4, q9, t3, t6)}
#: the elements a mesh can be made of, by dimension
CELLS = {1: ("line2", "line3"), 2: ("q4", "q9", "t3", "t6")}


def get(name: str, dim: int | None = None) -> Element:
    """The element called ``name`` (of dimension ``dim`` when given).

    >>> get("q9").nen, get("line3").facet
    (9, 'point')
    """
    allowed = CELLS.get(dim, CELLS[1] + CELLS[2])
    if name not in allowed:
        where = "" if dim is None else f" for a {dim}D mesh"
        raise InputError(f"element = {name!r} is out of range{where}: allowed one of {sorted(allowed)}")
    return ELEMENTS[name]


def by_meshio(cell_type: str) -> Element:
    """The element of a meshio cell type ("quad", "triangle6", ...)."""
    for el in ELEMENTS.values():
        if el.meshio == cell_type and el.dim > 0:
            return el
    raise InputError(f"cell type {cell_type!r} is out of range: allowed one of "
                     f"{sorted(e.meshio for e in ELEMENTS.values() if e.dim > 0)}")


__all__ = ["CELLS", "ELEMENTS", "Element", "by_meshio", "get"]
