"""Meshes read through meshio (gmsh ``.msh`` and the other formats meshio reads)."""
from __future__ import annotations

import numpy as np

from ..fem.elements import CELLS, ELEMENTS, by_meshio
from .checks import check_cells
from .mesh import Mesh
from ..errors import InputError

_AREA_CELLS = tuple(ELEMENTS[name].meshio for name in CELLS[2])


def from_meshio(source) -> Mesh:
    """A :class:`Mesh` from a ``meshio.Mesh`` or a file meshio reads (e.g. gmsh ``.msh``).

    The one 2D cell type present (of any 2D element: triangle, quad8, ...) gives it; line
    cells in named ``cell_sets`` (gmsh physical groups) give the named boundaries.  Node
    coordinates beyond x, y are dropped; cells are turned counter-clockwise if needed.
    """
    import meshio
    name = "mesh" if isinstance(source, meshio.Mesh) else str(source)
    m = source if isinstance(source, meshio.Mesh) else _read(meshio, source)
    kinds = [b.type for b in m.cells if b.type in _AREA_CELLS]
    if len(set(kinds)) != 1:
        raise InputError(f"{name}: 2D cell types {sorted(set(kinds))} found; allowed exactly one "
                         f"of {sorted(_AREA_CELLS)}")
    element = by_meshio(kinds[0])
    cells = np.concatenate([b.data for b in m.cells if b.type == kinds[0]]).astype(int)
    nodes = np.asarray(m.points, dtype=float)[:, :2]
    cells = counter_clockwise(nodes, cells, element.reverse)
    facets, regions = _named_sets(m, kinds[0], ELEMENTS[element.facet].meshio)
    boundaries = {k: np.unique(v) for k, v in facets.items()}
    mesh = Mesh(nodes, cells, boundaries, facets, element.name, regions)
    check_cells(mesh, element, name)
    return mesh


def _read(meshio, path):
    """meshio.read, with a missing file named as such and any failure naming the file."""
    from pathlib import Path
    if not Path(path).is_file():
        raise FileNotFoundError(f"{path}: no such mesh file")
    try:
        return meshio.read(path)
    except Exception as err:                   # meshio raises many kinds on a broken file
        raise InputError(f"{path}: cannot be read as a mesh ({type(err).__name__}: {err})") from None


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


def counter_clockwise(nodes: np.ndarray, cells: np.ndarray, reverse) -> np.ndarray:
    """``cells`` (n_el, nen) with those whose first three nodes turn clockwise reordered by
    the element's ``reverse`` permutation."""
    p = nodes[cells[:, :3]]
    a, b = p[:, 1] - p[:, 0], p[:, 2] - p[:, 0]
    area = a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0]
    out = cells.copy()
    out[area < 0] = cells[area < 0][:, list(reverse)]
    return out
