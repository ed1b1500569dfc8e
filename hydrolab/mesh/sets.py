"""Named node sets, facet sets and regions of cells, chosen by coordinates."""
from __future__ import annotations

from dataclasses import replace

import numpy as np

from .mesh import Mesh
from ..errors import InputError


def with_node_set(mesh: Mesh, name: str, where) -> Mesh:
    """A copy of ``mesh`` with a named node set: ``where`` is node indices or a callable of
    the coordinates (n_nodes, dim) returning a boolean mask.

    >>> from hydrolab.mesh import rectangle
    >>> m = with_node_set(rectangle(2.0, 1.0, 2, 1), "corner", lambda xy: (xy[:, 0] == 0) & (xy[:, 1] == 0))
    >>> m.boundaries["corner"].tolist()
    [0]
    """
    ids = np.flatnonzero(where(mesh.nodes)) if callable(where) else np.asarray(where, dtype=int)
    if ids.size == 0:
        raise InputError(f"where: the node set {name!r} is empty; allowed: at least one node")
    return replace(mesh, boundaries={**mesh.boundaries, name: ids})


def with_facet_set(mesh: Mesh, name: str, side: str, where) -> Mesh:
    """A copy of ``mesh`` with the facets of ``side`` whose nodes all satisfy ``where`` (a
    callable of coordinates (n, dim) -> mask) as a named boundary (facets and nodes), e.g. the
    loaded part of an edge."""
    if side not in mesh.facets:
        raise InputError(f"side = {side!r} is out of range: allowed one of {sorted(mesh.facets)}")
    facets = mesh.facets[side]
    keep = where(mesh.nodes[facets.ravel()]).reshape(facets.shape).all(axis=1)
    if not keep.any():
        raise InputError(f"where: the facet set {name!r} is empty; allowed: at least one facet")
    return replace(mesh, facets={**mesh.facets, name: facets[keep]},
                   boundaries={**mesh.boundaries, name: np.unique(facets[keep])})


def with_region(mesh: Mesh, name: str, where) -> Mesh:
    """A copy of ``mesh`` with a named region of cells whose centroids satisfy ``where``
    (a callable of centroids (n_el, dim) returning a boolean mask), or given cell indices."""
    centroids = mesh.nodes[mesh.cells].mean(axis=1)
    ids = np.flatnonzero(where(centroids)) if callable(where) else np.asarray(where, dtype=int)
    if ids.size == 0:
        raise InputError(f"where: the region {name!r} is empty; allowed: at least one cell")
    return replace(mesh, regions={**mesh.regions, name: ids})
