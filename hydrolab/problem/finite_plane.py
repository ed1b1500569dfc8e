"""Rung 2 in 2D: the plate in plane strain and the body of revolution at finite strain.

What rung 2 adds to the linear model's rows (derived in :mod:`hydrolab.derive.finite`, the
pointwise laws generated into :mod:`hydrolab.model.generated_finite`), for every 2D element
and all cells at once:

* equilibrium: ∫ Grad φ : (P_el + χRTc cof F − σ_lin) dV, the first Piola stress's excess
  over the linear model's total stress (Grad φ including the hoop row φ/R on a body of
  revolution);
* content: ∫ φ ((c0 + c) J − c0 − (c + c0 tr H)) dV;
* diffusion: ∫ ∇φ · D (J C⁻¹ − I) ∇_X c dV, Fick's flux pulled back to the reference.

The displacement gradient H = ∂u/∂X at a point is Bf u_e with Bf (n_el, nq, 5, 2·nen) the
rows (h11, h12, h21, h22, h33) of interleaved displacements (h33 = u_r/R on a body of
revolution, zero in plane strain).  Plane stress is refused: its thickness stretch would be a
local unknown at each point (σ_zz = 0 solved for F_zz), not built here.
"""
from __future__ import annotations

import numpy as np
import scipy.sparse as sp

from ..errors import InputError
from ..fem.contract import contract
from ..fem.geometry import geometry, rule_degree
from ..model import generated_finite as law


def gradient_matrix(geo) -> np.ndarray:
    """Bf (n_el, nq, 5, 2·nen) in 1/m: H's components (h11, h12, h21, h22, h33) of interleaved
    displacements at the quadrature points (h33 = N_a/R on the u_r dofs of an axisymmetric
    geometry)."""
    n_el, nq, nen, _ = geo.G.shape
    b = np.zeros((n_el, nq, 5, nen, 2))
    b[:, :, 0, :, 0] = geo.G[..., 0]
    b[:, :, 1, :, 0] = geo.G[..., 1]
    b[:, :, 2, :, 1] = geo.G[..., 0]
    b[:, :, 3, :, 1] = geo.G[..., 1]
    if geo.axisymmetric:
        b[:, :, 4, :, 0] = geo.N[None] / geo.radius[..., None]
    return b.reshape(n_el, nq, 5, 2 * nen)


class FiniteStrain2D:
    """Rung 2's excess rows on a 2D mesh (module docstring) and their Jacobians as block
    values on the problem's plan; the interface of :class:`~hydrolab.problem.ladder.ExcessContent`.
    ``scale`` multiplies every excess (0 gives the linear model back exactly); the rule is
    exact to degree 3·order + 2 (the integrands are not polynomials)."""

    has_equilibrium = has_diffusion = True

    def __init__(self, problem, scale: float = 1.0):
        if problem.mesh.dim != 2 or problem.case.plane_stress:
            raise InputError(f"model = 'finite-strain' is out of range for plane = {problem.plane!r}: "
                             "allowed plane = 'strain' or 'axisymmetric' (in plane stress the "
                             "thickness stretch would be a local unknown, not built)")
        mesh, el, mat = problem.mesh, problem.element, problem.material
        axi = problem.case.axisymmetric
        self.geo = geometry(el, mesh.nodes[mesh.cells], rule_degree(el, "excess"), axisymmetric=axi)
        self.bf = gradient_matrix(self.geo)
        self.cells = mesh.cells
        self.udofs = (2 * mesh.cells[..., None] + np.arange(2)).reshape(mesh.n_el, -1)
        self.n_u, self.n_c = 2 * mesh.n_nodes, mesh.n_nodes
        self.plan = problem.terms.plan
        self.scale, self.D = float(scale), mat.D
        self.constants = (mat.lam, mat.mu, mat.chi * mat.RT, mat.c0)
        self._last = (None, None)

    def laws(self, y: np.ndarray) -> dict:
        """The generated laws at the quadrature points for the state y (n_u + n_c,), and the
        fields they were evaluated at (``h`` (n_el, nq, 5), ``c`` (n_el, nq), ``g`` (n_el,
        nq, 2)); the last state's are kept (Newton asks for rows and tangents at one y)."""
        if self._last[0] is not None and np.array_equal(self._last[0], y):
            return self._last[1]
        u_e, c_e = y[: self.n_u][self.udofs], y[self.n_u:][self.cells]
        h = np.einsum("eqka,ea->eqk", self.bf, u_e)
        c_q = c_e @ self.geo.N.T
        g = np.einsum("eqai,ea->eqi", self.geo.G, c_e)
        out = law.excess(*np.moveaxis(h, -1, 0), c_q, g[..., 0], g[..., 1], *self.constants)
        out.update(h=h, c=c_q, g=g)
        self._last = (y.copy(), out)
        return out

    # --- the rows ------------------------------------------------------------------------
    def __call__(self, y: np.ndarray) -> np.ndarray:
        """The excess content n(y), (n_c,) in mol (per m of thickness in plane strain)."""
        per_cell = np.einsum("eq,qa,eq->ea", self.geo.wdet, self.geo.N, self.laws(y)["content"])
        return self.scale * self._sum(self.cells, per_cell, self.n_c)

    def equilibrium(self, y: np.ndarray) -> np.ndarray:
        """The excess internal forces, (n_u,) in N (per m of thickness in plane strain)."""
        per_cell = np.einsum("eq,eqka,eqk->ea", self.geo.wdet, self.bf, self.laws(y)["stress"])
        return self.scale * self._sum(self.udofs, per_cell, self.n_u)

    def diffusion(self, y: np.ndarray) -> np.ndarray:
        """The excess diffusion row, (n_c,) in mol/s (per m of thickness in plane strain)."""
        per_cell = np.einsum("eq,eqai,eqi->ea", self.geo.wdet, self.geo.G, self.laws(y)["flux"])
        return self.scale * self.D * self._sum(self.cells, per_cell, self.n_c)

    @staticmethod
    def _sum(dofs: np.ndarray, per_cell: np.ndarray, n: int) -> np.ndarray:
        return np.bincount(dofs.ravel(), per_cell.ravel(), minlength=n)

    # --- their derivatives, as block values on the plan ----------------------------------
    def content_blocks(self, y: np.ndarray) -> dict:
        f, w, n = self.laws(y), self.scale * self.geo.wdet, self.geo.N
        block_u = contract("eq,qa,eqk,eqkb->eab", w, n, f["content_dh"], self.bf)
        block_c = np.einsum("eq,qa,qb->eab", w * f["content_dc"], n, n)
        return {("c", "u"): self.plan.values("c", "u", block_u, keep=True),
                ("c", "c"): self.plan.values("c", "c", block_c, keep=True)}

    def equilibrium_blocks(self, y: np.ndarray) -> dict:
        f, w = self.laws(y), self.scale * self.geo.wdet
        wb = w[..., None, None] * self.bf
        block_u = contract("eqka,eqkb->eab", wb, f["stress_dh"] @ self.bf)
        block_c = contract("eqka,eqk,qb->eab", wb, f["stress_dc"], self.geo.N)
        return {("u", "u"): self.plan.values("u", "u", block_u, keep=True),
                ("u", "c"): self.plan.values("u", "c", block_c, keep=True)}

    def diffusion_blocks(self, y: np.ndarray) -> dict:
        f, w, gr = self.laws(y), self.scale * self.D * self.geo.wdet, self.geo.G
        block_u = contract("eq,eqai,eqik,eqkb->eab", w, gr, f["flux_dh"], self.bf)
        block_c = contract("eq,eqai,eqij,eqbj->eab", w, gr, f["flux_dg"], gr)
        return {("c", "u"): self.plan.values("c", "u", block_u, keep=True),
                ("c", "c"): self.plan.values("c", "c", block_c, keep=True)}

    def jacobian(self, y: np.ndarray) -> sp.csr_matrix:
        """∂n/∂y, (n_c, n_u + n_c), CSR on the plan's c rows."""
        return self._rows(self.content_blocks(y), "c")

    def equilibrium_jacobian(self, y: np.ndarray) -> sp.csr_matrix:
        """∂(excess equilibrium)/∂y, (n_u, n_u + n_c), CSR on the plan's u rows."""
        return self._rows(self.equilibrium_blocks(y), "u")

    def diffusion_jacobian(self, y: np.ndarray) -> sp.csr_matrix:
        """∂(excess diffusion)/∂y, (n_c, n_u + n_c), CSR on the plan's c rows."""
        return self._rows(self.diffusion_blocks(y), "c")

    def _rows(self, blocks: dict, field: str) -> sp.csr_matrix:
        return self.plan.row_block(self.plan.place(blocks, field), field)
