"""The mesh: node coordinates, cells and named sets as plain arrays."""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np


@dataclass(frozen=True)
class Mesh:
    """A mesh of one element type.

    Attributes
    ----------
    nodes : (n_nodes, dim) coordinates in m.
    cells : (n_el, nen) zero-based node indices, in the element's local node order.
    boundaries : name -> node indices (n,): where Dirichlet conditions apply.
    facets : name -> (n_f, nfn) node indices of the boundary's facets (the end node of a
        line, the edges of a 2D mesh, each in the facet element's order): where tractions
        and fluxes act.
    element : name of the element the cells are made for ("line2", "q4", "t6", ...).
    regions : name -> cell indices (e.g. gmsh physical surfaces).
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
