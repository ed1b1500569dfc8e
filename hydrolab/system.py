"""The discrete system of Eqs. (31)-(32) for a :class:`~hydrolab.problem.Problem`.

Unknowns are ordered y = [u (n_nodes), c (n_nodes)].  With χ the convention's sign,

    K_s u + χ RT M c = F_s                  (31), equilibrium at every time
    c0 Mᵀ u̇ + X ċ + K_c c = F_c             (32), with K_c = +∫ B_cᵀ D B_c (positive)

K_c carries the sign derived in ``03_weak_form``; the printed (33) has the opposite one.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

from .assembly import assemble, lump
from .boundary import evaluate
from .problem import Problem

CAPACITIES = ("consistent", "lumped")


@dataclass(frozen=True)
class System:
    """Assembled blocks (CSR, n_nodes × n_nodes) and what is needed to load the system."""

    problem: Problem
    K_s: sp.csr_matrix
    K_c: sp.csr_matrix
    M: sp.csr_matrix
    X: sp.csr_matrix

    @property
    def n(self) -> int:
        return self.problem.mesh.n_nodes

    n_u = n_c = n

    @property
    def u_shape(self) -> tuple:
        return (self.n,)

    @property
    def storage_coupling(self) -> float:
        """c0 (mol/m³): the factor of Mᵀ in (32)."""
        return self.problem.material.c0

    def initial_c(self) -> np.ndarray:
        return self.problem.initial_concentration()

    @property
    def coupling(self) -> float:
        """χ RT (J/mol): the factor of M in (31)."""
        return self.problem.material.chi * self.problem.material.RT

    def loads(self, t: float) -> tuple[np.ndarray, np.ndarray]:
        """F_s (N/m²) and F_c (mol/(m² s)) at time t, each (n_nodes,); Eq. (35)."""
        f_s, f_c = np.zeros(self.n), np.zeros(self.n)
        bnd = self.problem.mesh.boundaries
        for tr in self.problem.tractions:
            np.add.at(f_s, bnd[tr.boundary], tr.value(t))
        for fl in self.problem.fluxes:
            np.add.at(f_c, bnd[fl.boundary], -fl.value(t))
        return f_s, f_c

    def fixed(self) -> np.ndarray:
        """Indices into y of the Dirichlet dofs, (n_fixed,), in the order of :meth:`fixed_values`."""
        bnd = self.problem.mesh.boundaries
        offset = {"u": 0, "c": self.n}
        parts = [bnd[d.boundary] + offset[d.field] for d in self.problem.dirichlet]
        return np.concatenate(parts).astype(int)

    def fixed_values(self, t: float) -> np.ndarray:
        """Dirichlet values at time t, (n_fixed,)."""
        bnd, x = self.problem.mesh.boundaries, self.problem.mesh.nodes
        return np.concatenate([evaluate(d.value, x[bnd[d.boundary]], t)
                               for d in self.problem.dirichlet])


def assemble_system(problem, capacity: str = "consistent"):
    """Assemble K_s, K_c, M, X (Eqs. (33)-(34)) for all elements at once; a 2D problem
    (:class:`~hydrolab.plate.PlateProblem`) gives a :class:`~hydrolab.plate.PlateSystem`."""
    if problem.mesh.dim == 2:
        from .plate import assemble_plate
        return assemble_plate(problem, capacity)
    if capacity not in CAPACITIES:
        raise ValueError(f"capacity = {capacity!r} is out of range: allowed one of {CAPACITIES}")
    mesh, el, mat = problem.mesh, problem.element, problem.material
    x = mesh.nodes[:, 0]
    h = x[mesh.cells[:, 1]] - x[mesh.cells[:, 0]]
    stiff = el.stiffness(h)
    n = mesh.n_nodes
    X = assemble(mesh.cells, el.mass(h), n)
    return System(problem,
                  K_s=assemble(mesh.cells, mat.oedometric * stiff, n),
                  K_c=assemble(mesh.cells, mat.D * stiff, n),
                  M=assemble(mesh.cells, el.coupling(h), n),
                  X=lump(X) if capacity == "lumped" else X)
