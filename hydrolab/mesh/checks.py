"""Checks of a mesh when it is read or built: every message names the source, the cell and
the check that failed."""
from __future__ import annotations

import numpy as np

from .mesh import Mesh
from ..fem.geometry import determinants
from ..errors import InputError


def check_cells(mesh: Mesh, element, source: str = "mesh") -> None:
    """Refuse (InputError) node indices out of range, a node repeated in a cell, coordinates
    that are not finite, and cells that are inverted or degenerate (Jacobian determinant ≤ 0
    at a quadrature point of ``element``)."""
    nodes, cells = mesh.nodes, mesh.cells
    if not np.all(np.isfinite(nodes)):
        bad = int(np.argmax(~np.all(np.isfinite(nodes), axis=1)))
        raise InputError(f"{source}: node {bad} has coordinates {nodes[bad].tolist()}; allowed "
                         "finite numbers")
    if cells.size and (cells.min() < 0 or cells.max() >= mesh.n_nodes):
        bad = int(np.argmax(np.any((cells < 0) | (cells >= mesh.n_nodes), axis=1)))
        raise InputError(f"{source}: cell {bad} refers to nodes {cells[bad].tolist()}; allowed "
                         f"0 to {mesh.n_nodes - 1}")
    ordered = np.sort(cells, axis=1)
    repeated = np.any(ordered[:, 1:] == ordered[:, :-1], axis=1)
    if repeated.any():
        bad = int(np.argmax(repeated))
        raise InputError(f"{source}: cell {bad} repeats a node ({cells[bad].tolist()}); allowed "
                         "distinct nodes")
    det, flat = determinants(element, nodes[cells], element.quadrature()[0])
    if flat.any():
        bad = int(np.argmax(np.any(flat, axis=1)))
        kind = "inverted" if det[bad].min() < 0 else "degenerate"
        raise InputError(f"{source}: cell {bad} is {kind} (Jacobian determinant "
                         f"{det[bad].min():.3g} at a quadrature point); allowed cells in the "
                         f"element's orientation ({element.name}: nodes counter-clockwise) with "
                         "positive area")
