"""Outward unit normals of boundary facets of a 2D mesh, at points along them: the facet's
tangent turned a quarter, pointing away from the cell the facet belongs to."""
from __future__ import annotations

import numpy as np

from .elements import ELEMENTS
from .geometry import rule_degree
from ..errors import InputError


def owning_cells(cells: np.ndarray, element, facets: np.ndarray) -> np.ndarray:
    """The cell (n_f,) each facet (n_f, nfn) is an edge of, found by its two end nodes."""
    n_nodes = int(max(cells.max(), facets.max())) + 1
    ends = np.array([f[:2] for f in element.facets])                   # local end nodes
    edges = np.sort(cells[:, ends], axis=-1).reshape(-1, 2)            # (n_el * n_edges, 2)
    keys = edges[:, 0] * n_nodes + edges[:, 1]
    order = np.argsort(keys)
    wanted = np.sort(facets[:, :2], axis=1)
    wanted = wanted[:, 0] * n_nodes + wanted[:, 1]
    pos = np.searchsorted(keys[order], wanted)
    if np.any(pos >= keys.size) or np.any(keys[order][np.minimum(pos, keys.size - 1)] != wanted):
        raise InputError("facets: a facet is not an edge of any cell; allowed boundary edges")
    return order[pos] // len(element.facets)


def outward_normals(nodes: np.ndarray, cells: np.ndarray, element_name: str,
                    facets: np.ndarray) -> np.ndarray:
    """Unit normals (n_f, nq, 2) at the facet quadrature points of
    :func:`~hydrolab.fem.geometry.facet_geometry` (default rule), outward from the owning
    cell: n = (t_y, −t_x)/|t| for the tangent t = dx/dξ, flipped where it points into the
    cell (towards its centroid)."""
    el = ELEMENTS[element_name]
    facet_el = ELEMENTS[el.facet]
    pts, _ = facet_el.quadrature(rule_degree(facet_el, "facets"))
    tangent = np.einsum("fai,qa->fqi", nodes[facets], facet_el.dshape(pts)[..., 0])
    normal = np.stack([tangent[..., 1], -tangent[..., 0]], axis=-1)
    normal /= np.linalg.norm(normal, axis=-1, keepdims=True)
    centroid = nodes[cells[owning_cells(cells, el, facets)]].mean(axis=1)       # (n_f, 2)
    middle = nodes[facets].mean(axis=1)
    sign = np.sign(np.einsum("fi,fi->f", normal.mean(axis=1), middle - centroid))
    return normal * sign[:, None, None]


__all__ = ["outward_normals", "owning_cells"]
