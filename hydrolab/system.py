"""The discrete system of Eqs. (31)-(32) for a :class:`~hydrolab.problem.Problem`.

Unknowns are ordered y = [u (n_nodes), c (n_nodes)].  With χ the convention's sign,

    K_s u + χ RT M c = F_s                  (31), equilibrium at every time
    c0 Mᵀ u̇ + X ċ + K_c c = F_c             (32), with K_c = +∫ B_cᵀ D B_c (positive)

K_c carries the sign derived in ``03_weak_form``; the printed (33) has the opposite one.
"""
from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np
import scipy.sparse as sp

from .assembly import assemble, lump
from .boundary import DirichletDofs, evaluate
from .problem import Problem
from .quadrature import gauss_line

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
        bnd, x = self.problem.mesh.boundaries, self.problem.mesh.nodes
        for tr in self.problem.tractions:
            np.add.at(f_s, bnd[tr.boundary], evaluate(tr.value, x[bnd[tr.boundary]], t))
        for fl in self.problem.fluxes:
            np.add.at(f_c, bnd[fl.boundary], -evaluate(fl.value, x[bnd[fl.boundary]], t))
        for field, f in ((self.problem.body_force, f_s), (self.problem.source, f_c)):
            if field is not None:
                np.add.at(f, self.problem.mesh.cells, self._volume_integral(field, t))
        return f_s, f_c

    @cached_property
    def _quadrature(self):
        """Points (n_el·nq, 1) in m, shape functions (nq, nen) and weights·h/2 (n_el, nq) of a
        Gauss rule exact to degree 2p + 3 (polynomial loads of degree p + 3 exactly)."""
        mesh, el = self.problem.mesh, self.problem.element
        xi, w = gauss_line(el.order + 2)
        x = mesh.nodes[:, 0]
        xa, xb = x[mesh.cells[:, 0]], x[mesh.cells[:, 1]]
        points = xa[:, None] + (1 + xi[None, :]) * ((xb - xa) / 2)[:, None]
        return points.reshape(-1, 1), el.shape(xi), w[None, :] * ((xb - xa) / 2)[:, None]

    def _volume_integral(self, field, t: float) -> np.ndarray:
        """∫ N v dx over each element, (n_el, nen), for a :class:`Field` v."""
        points, n, wj = self._quadrature
        v = field.at(points, t).reshape(wj.shape)
        return (wj * v) @ n

    @cached_property
    def _dirichlet(self) -> DirichletDofs:
        offset = {"u": 0, "c": self.n}
        return DirichletDofs(self.problem.dirichlet, self.problem.mesh.boundaries,
                             self.problem.mesh.nodes, lambda field, nodes: nodes + offset[field])

    def fixed(self) -> np.ndarray:
        """Indices into y of the Dirichlet dofs (sorted, each once), (n_fixed,)."""
        return self._dirichlet.ids

    def fixed_values(self, t: float) -> np.ndarray:
        """Dirichlet values at time t, (n_fixed,), in the order of :meth:`fixed`."""
        return self._dirichlet.values(t)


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
