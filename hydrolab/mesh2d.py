"""2D meshes: structured rectangles (Q4, Q9, optionally graded), general meshes via meshio,
and point location for probes."""
from __future__ import annotations

from dataclasses import replace

import numpy as np

from .mesh import Mesh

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
        if not (np.isfinite(r) and r >= 1.0):
            raise ValueError(f"{name} = {r!r} is out of range: allowed a finite number >= 1")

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


def rectangle(lx: float, ly: float, nx: int, ny: int, element: str = "q4",
              grading: dict | None = None) -> Mesh:
    """Structured mesh of [0, lx] × [0, ly] with nx × ny Q4 or Q9 cells, or each of those
    squares cut along its diagonal into two T3 or T6 triangles.

    ``grading`` maps side names to size ratios (>= 1), refining towards those sides, e.g.
    ``{"top": 4.0}``.  Boundaries and facets are named left, right, bottom, top.

    >>> m = rectangle(2.0, 1.0, 2, 1)
    >>> m.nodes.shape, m.cells.tolist(), m.facets["bottom"].tolist()
    ((6, 2), [[0, 1, 4, 3], [1, 2, 5, 4]], [[0, 1], [1, 2]])
    """
    for name, v in (("lx", lx), ("ly", ly)):
        if not (np.isfinite(v) and v > 0):
            raise ValueError(f"{name} = {v!r} is out of range: allowed a finite number > 0")
    for name, v in (("nx", nx), ("ny", ny)):
        if not (isinstance(v, (int, np.integer)) and v >= 1):
            raise ValueError(f"{name} = {v!r} is out of range: allowed an integer >= 1")
    if element not in _SPLIT:
        raise ValueError(f"element = {element!r} is out of range: allowed one of {sorted(_SPLIT)}")
    grading = dict(grading or {})
    unknown = set(grading) - set(SIDES)
    if unknown:
        raise ValueError(f"grading: sides {sorted(unknown)} out of range: allowed {SIDES}")
    x = graded_coordinates(lx, nx, grading.get("left", 1.0), grading.get("right", 1.0))
    y = graded_coordinates(ly, ny, grading.get("bottom", 1.0), grading.get("top", 1.0))
    p = 1 if element in ("q4", "t3") else 2
    if p == 2:                                       # straight edges, midside nodes at midpoints
        x = np.insert(x, np.arange(1, x.size), (x[:-1] + x[1:]) / 2)
        y = np.insert(y, np.arange(1, y.size), (y[:-1] + y[1:]) / 2)
    mesh = _structured(x, y, p, "q4" if p == 1 else "q9")
    if _SPLIT[element] is None:
        return mesh
    cells = np.concatenate([mesh.cells[:, list(half)] for half in _SPLIT[element]])
    return Mesh(mesh.nodes, cells, mesh.boundaries, mesh.facets, element)


# local Q4/Q9 nodes of the two triangles of each square (corners a b c d, mids 4-7, centre 8)
_SPLIT = {"q4": None, "q9": None, "t3": ((0, 1, 2), (0, 2, 3)),
          "t6": ((0, 1, 2, 4, 5, 8), (0, 2, 3, 8, 6, 7))}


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
    line_x = np.arange(nxn)
    line_y = np.arange(y.size)
    sides = {"bottom": idx(line_x, 0), "top": idx(line_x, y.size - 1),
             "left": idx(0, line_y), "right": idx(nxn - 1, line_y)}
    facets = {name: _edges(nodes_on, p) for name, nodes_on in sides.items()}
    return Mesh(nodes, cells, {k: v.astype(int) for k, v in sides.items()},
                {k: v.astype(int) for k, v in facets.items()}, element)


def with_node_set(mesh: Mesh, name: str, where) -> Mesh:
    """A copy of ``mesh`` with a named node set: ``where`` is node indices or a callable of
    the coordinates (n_nodes, 2) returning a boolean mask.

    >>> m = with_node_set(rectangle(2.0, 1.0, 2, 1), "corner", lambda xy: (xy[:, 0] == 0) & (xy[:, 1] == 0))
    >>> m.boundaries["corner"].tolist()
    [0]
    """
    ids = np.flatnonzero(where(mesh.nodes)) if callable(where) else np.asarray(where, dtype=int)
    if ids.size == 0:
        raise ValueError(f"where: the node set {name!r} is empty; allowed: at least one node")
    return replace(mesh, boundaries={**mesh.boundaries, name: ids})


def with_facet_set(mesh: Mesh, name: str, side: str, where) -> Mesh:
    """A copy of ``mesh`` with the facets of ``side`` whose nodes all satisfy ``where`` (a
    callable of coordinates (n, 2) -> mask) as a named boundary (facets and nodes), e.g. the
    loaded part of an edge."""
    if side not in mesh.facets:
        raise ValueError(f"side = {side!r} is out of range: allowed one of {sorted(mesh.facets)}")
    facets = mesh.facets[side]
    keep = where(mesh.nodes[facets.ravel()]).reshape(facets.shape).all(axis=1)
    if not keep.any():
        raise ValueError(f"where: the facet set {name!r} is empty; allowed: at least one facet")
    return replace(mesh, facets={**mesh.facets, name: facets[keep]},
                   boundaries={**mesh.boundaries, name: np.unique(facets[keep])})


def with_region(mesh: Mesh, name: str, where) -> Mesh:
    """A copy of ``mesh`` with a named region of cells whose centroids satisfy ``where``
    (a callable of centroids (n_el, 2) returning a boolean mask), or given cell indices."""
    centroids = mesh.nodes[mesh.cells].mean(axis=1)
    ids = np.flatnonzero(where(centroids)) if callable(where) else np.asarray(where, dtype=int)
    if ids.size == 0:
        raise ValueError(f"where: the region {name!r} is empty; allowed: at least one cell")
    return replace(mesh, regions={**mesh.regions, name: ids})


_MESHIO_CELLS = {"quad": "q4", "quad9": "q9", "triangle": "t3", "triangle6": "t6"}
_MESHIO_FACETS = {"q4": "line", "t3": "line", "q9": "line3", "t6": "line3"}


def from_meshio(source) -> Mesh:
    """A :class:`Mesh` from a ``meshio.Mesh`` or a file meshio reads (e.g. gmsh ``.msh``).

    The one 2D cell type present (triangle, triangle6, quad, quad9) gives the element; line
    cells in named ``cell_sets`` (gmsh physical groups) give the named boundaries.  Node
    coordinates beyond x, y are dropped; cells are turned counter-clockwise if needed.
    """
    import meshio
    m = source if isinstance(source, meshio.Mesh) else meshio.read(source)
    kinds = [b.type for b in m.cells if b.type in _MESHIO_CELLS]
    if len(set(kinds)) != 1:
        raise ValueError(f"cells: 2D cell types {sorted(set(kinds))} found; allowed exactly one "
                         f"of {sorted(_MESHIO_CELLS)}")
    element = _MESHIO_CELLS[kinds[0]]
    cells = np.concatenate([b.data for b in m.cells if b.type == kinds[0]]).astype(int)
    nodes = np.asarray(m.points, dtype=float)[:, :2]
    cells = _counter_clockwise(nodes, cells, element)
    facets, regions = _named_sets(m, kinds[0], _MESHIO_FACETS[element])
    boundaries = {k: np.unique(v) for k, v in facets.items()}
    return Mesh(nodes, cells, boundaries, facets, element, regions)


def _named_sets(m, cell_type: str, facet_type: str) -> tuple[dict, dict]:
    """Named facets (node ids) and regions (cell ids) from meshio's cell_sets, or from gmsh
    physical groups (``cell_data["gmsh:physical"]`` with ``field_data`` names)."""
    sets = dict(m.cell_sets)
    tags = m.cell_data.get("gmsh:physical")
    if not sets and tags is not None:
        for name, (tag, _dim) in m.field_data.items():
            sets[name] = [np.flatnonzero(np.asarray(t) == tag) for t in tags]
    facets, regions = {}, {}
    offsets = np.cumsum([0] + [len(b.data) for b in m.cells if b.type == cell_type])
    for name, per_block in sets.items():
        f_parts, r_parts, k_cell = [], [], 0
        for k, ids in enumerate(per_block):
            ids = np.asarray(ids if ids is not None else [], dtype=int)
            block = m.cells[k]
            if block.type == facet_type and ids.size:
                f_parts.append(block.data[ids])
            if block.type == cell_type:
                r_parts.append(ids + offsets[k_cell])
                k_cell += 1
        if f_parts:
            facets[name] = np.concatenate(f_parts).astype(int)
        if r_parts and sum(r.size for r in r_parts):
            regions[name] = np.concatenate(r_parts).astype(int)
    return facets, regions


_REVERSE = {"q4": [0, 3, 2, 1], "t3": [0, 2, 1], "q9": [0, 3, 2, 1, 7, 6, 5, 4, 8],
            "t6": [0, 2, 1, 5, 4, 3]}


def _counter_clockwise(nodes, cells, element):
    p = nodes[cells[:, :3]]
    a, b = p[:, 1] - p[:, 0], p[:, 2] - p[:, 0]
    area = a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0]
    out = cells.copy()
    out[area < 0] = cells[area < 0][:, _REVERSE[element]]
    return out
