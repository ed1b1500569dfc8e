"""Reference elements, one file each; this registry is the only list of them.

Adding an element: write its file (its nodes, edges, polynomial space and facts: meshio
and XDMF names, structured-mesh recipe, memory footprint, distortion limit, lumping,
rate; see ``q8.py``), run ``python -m hydrolab.derive`` (its shape functions from its nodes
and space), and register it below: nothing else in the package names an element.
"""
from __future__ import annotations

from . import line2, line3, point, q4, q8, q9, t3, t6
from .element import Element
from ...errors import InputError

ELEMENTS: dict[str, Element] = {m.ELEMENT.name: m.ELEMENT
                                for m in (point, line2, line3, q4, q8, q9, t3, t6)}
#: the elements a mesh can be made of, by dimension
CELLS = {1: ("line2", "line3"), 2: ("q4", "q8", "q9", "t3", "t6")}
#: the element a mesh of each dimension is made of unless one is named
DEFAULT = {1: "line2", 2: "q4"}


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


def line_of_order(order: int) -> Element:
    """The 1D element of polynomial degree ``order`` (1 or 2)."""
    for name in CELLS[1]:
        if ELEMENTS[name].order == order:
            return ELEMENTS[name]
    raise InputError(f"order = {order!r} is out of range: allowed 1 or 2")


def of_cells(cells, dim: int = 2) -> Element:
    """The element of a cell array (n_cells, nodes per cell) of a ``dim``-D mesh, by its
    number of nodes (each is distinct within a dimension)."""
    width = cells.shape[1]
    for name in CELLS[dim]:
        if ELEMENTS[name].nen == width:
            return ELEMENTS[name]
    raise InputError(f"cells with {width} nodes are out of range for a {dim}D mesh: allowed "
                     f"{sorted(ELEMENTS[n].nen for n in CELLS[dim])}")


def by_meshio(cell_type: str) -> Element:
    """The element of a meshio cell type ("quad", "triangle6", ...)."""
    for el in ELEMENTS.values():
        if el.meshio == cell_type and el.dim > 0:
            return el
    raise InputError(f"cell type {cell_type!r} is out of range: allowed one of "
                     f"{sorted(e.meshio for e in ELEMENTS.values() if e.dim > 0)}")


__all__ = ["CELLS", "DEFAULT", "ELEMENTS", "Element", "by_meshio", "get", "line_of_order", "of_cells"]
