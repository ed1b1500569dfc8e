"""The model ladder in the discrete system: which model a problem solves, and rung 1's
nonlinear part of the ion content (derived in :mod:`hydrolab.derive.ladder`).

=================== ===========================================================================
model               the content conserved, per reference volume (mol/m³)
=================== ===========================================================================
"linear"            c + c0 ε_v (Eq. (20)): the linearised logarithm, the paper's model
"log-small-strain"  (c0 + c)(1 + ε_v) − c0: the logarithmic potential kept, small strain
"finite-strain"     (c0 + c) J − c0, J = det F: rung 2, finite strain (in 1D J = λ = 1 + ∂u/∂X)
=================== ===========================================================================

Both have the same equilibrium row (the osmotic pressure RT c is linear in c) and the same
Fickian flux, so the discrete content of rung 1 is the linear one, ``capacity @ y`` (X c +
c0 β Mᵀ u), plus n(y)_i = ∫ φ_i e(c_h, ε_v,h) dV with e = c ε_v.  ε_v is the 3D volume strain:
β m·ε + (capacity factor − 1) c / c0 (the second term is plane stress's ε_zz; zero otherwise).

Rung 2 on a 1D layer keeps that content, exact in 1D (J = λ), and adds to the equilibrium row the
neo-Hookean stress's excess over Hooke's, ∫ φ' (P_el(λ) − (λ+2μ) ε), and to the diffusion row
the pull-back of Fick's flux to the reference layer, ∫ φ' D (1/λ − 1) ∂c/∂X.  Rung 2 in
plane strain and on a body of revolution: :mod:`hydrolab.problem.finite_plane` (plane stress
is refused there, naming the plane).
"""
from __future__ import annotations

import numpy as np
import scipy.sparse as sp

from ..fem import kernels
from ..fem.geometry import geometry, rule_degree
from ..model import generated_content as law
from ..errors import InputError
from .finite_plane import FiniteStrain2D

MODELS = ("linear", "log-small-strain", "finite-strain")
#: the models of a 2D mesh: every rung (rung 2 in plane strain and axisymmetry only,
#: :func:`check_model`)
MODELS_2D = MODELS


def check_model(model, dim: int = 1, plane: str | None = None, integration: str = "full") -> str:
    """``model`` if it is one of :data:`MODELS` (of :data:`MODELS_2D` on a 2D mesh) and, for
    rung 2, ``plane`` is not "stress" and ``integration`` not "selective", else a InputError
    naming it."""
    allowed = MODELS if dim == 1 else MODELS_2D
    if model not in allowed:
        where = "" if model not in MODELS else f" for a {dim}D mesh"
        raise InputError(f"model = {model!r} is out of range{where}: allowed one of {allowed}")
    if model == "finite-strain" and plane == "stress":
        raise InputError("model = 'finite-strain' is out of range for plane = 'stress': allowed "
                         "plane = 'strain' or 'axisymmetric' (in plane stress the thickness "
                         "stretch would be a local unknown at every point, not built)")
    if model == "finite-strain" and integration == "selective":
        raise InputError("integration = 'selective' is out of range for model = 'finite-strain': "
                         "allowed 'full' (rung 2's stress is integrated on one rule; a reduced "
                         "volumetric part would leave its small-strain limit inconsistent)")
    return model


def excess_for(problem):
    """The nonlinear part of ``problem``'s model (None for the linear model)."""
    if problem.model == "linear":
        return None
    if problem.model == "finite-strain" and problem.mesh.dim == 2:
        return FiniteStrain2D(problem)
    return EXCESS[problem.model](problem)


class ExcessContent:
    """n(y) (n_c,) and its Jacobian ∂n/∂y (n_c, n_u + n_c) for a problem, all cells at once;
    its excess equilibrium and diffusion rows are zero (``has_equilibrium`` and
    ``has_diffusion`` False; :class:`FiniteStrain1D` adds them).

    ``scale`` multiplies e (1 for rung 1; 0 switches the nonlinear term off, which must give
    the linear model back exactly).  The rule is exact to ``degree`` (default 3·order: the
    integrand φ c ε_v on affine cells).
    """

    has_equilibrium = has_diffusion = False

    def __init__(self, problem, scale: float = 1.0, degree: int | None = None):
        mesh, el, mat = problem.mesh, problem.element, problem.material
        _, self.beta, cap = problem.case.factors(mat)
        self.c_factor = (cap - 1.0) / mat.c0            # ∂ε_v/∂c: plane stress's ε_zz
        self.scale = float(scale)
        self.geo = geometry(el, mesh.nodes[mesh.cells], rule_degree(el, "content") if degree is None else degree,
                            axisymmetric=problem.case.axisymmetric)   # the hoop strain in ε_v
        self.b_v = np.einsum("i,eqia->eqa", np.asarray(problem.case.trace, dtype=float),
                             kernels.strain_matrix(self.geo))                # (n_el, nq, dim·nen)
        dim, n = mesh.dim, mesh.n_nodes
        self.cells = mesh.cells
        self.udofs = (dim * mesh.cells[..., None] + np.arange(dim)).reshape(mesh.n_el, -1)
        self.n_u, self.n_c = dim * n, n
        self.plan = problem.terms.plan                   # the tangents' pattern: the steps'

    def at_points(self, y: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """c and ε_v at the quadrature points, each (n_el, nq)."""
        u_e, c_e = y[: self.n_u][self.udofs], y[self.n_u:][self.cells]
        c_q = c_e @ self.geo.N.T
        ev_q = self.beta * np.einsum("eqa,ea->eq", self.b_v, u_e) + self.c_factor * c_q
        return c_q, ev_q

    def __call__(self, y: np.ndarray) -> np.ndarray:
        """n(y), (n_c,) in mol/m³·m^dim."""
        c_q, ev_q = self.at_points(y)
        per_cell = kernels.load(self.geo, self.scale * law.excess(c_q, ev_q))
        return np.bincount(self.cells.ravel(), per_cell.ravel(), minlength=self.n_c)

    def jacobian(self, y: np.ndarray) -> sp.csr_matrix:
        """∂n/∂y, (n_c, n_u + n_c), CSR on the plan's c rows."""
        return self._rows(self.content_blocks(y), "c")

    def content_blocks(self, y: np.ndarray) -> dict:
        """∂n/∂y as block values on the problem's plan, {("c", "u"): …, ("c", "c"): …}."""
        c_q, ev_q = self.at_points(y)
        w = self.geo.wdet * self.scale
        d_ev = law.excess_ev(c_q, ev_q)
        d_c = law.excess_c(c_q, ev_q) + d_ev * self.c_factor
        n_q = self.geo.N
        block_c = np.einsum("eq,qa,qb->eab", w * d_c, n_q, n_q)
        block_u = self.beta * np.einsum("eq,qa,eqb->eab", w * d_ev, n_q, self.b_v)
        return {("c", "u"): self.plan.values("c", "u", block_u, keep=True),
                ("c", "c"): self.plan.values("c", "c", block_c, keep=True)}

    def _rows(self, blocks: dict, field: str) -> sp.csr_matrix:
        """The rows of ``field`` of the blocks' sum as CSR on the plan's pattern."""
        return self.plan.row_block(self.plan.place(blocks, field), field)


class FiniteStrain1D(ExcessContent):
    """Rung 2 on a 1D layer: rung 1's content (exact in 1D) and the excess equilibrium and
    diffusion rows of finite strain (module docstring), with their Jacobians; all cells at
    once, on a rule exact to degree 3·order + 2 (the integrands are not polynomials).  In 1D
    the volume-strain row ``b_v`` (n_el, nq, nen) is ∂φ/∂X."""

    has_equilibrium = has_diffusion = True

    def __init__(self, problem, scale: float = 1.0):
        if problem.mesh.dim != 1:
            raise InputError(f"model = 'finite-strain' is out of range for a {problem.mesh.dim}D "
                             "mesh: allowed on 1D layers")
        super().__init__(problem, scale, rule_degree(problem.element, "excess"))
        self.lame, self.D = (problem.material.lam, problem.material.mu), problem.material.D

    def _strain(self, y):
        """ε = ∂u/∂X and ∂c/∂X at the quadrature points, (n_el, nq) each."""
        u_e, c_e = y[: self.n_u][self.udofs], y[self.n_u:][self.cells]
        return (np.einsum("eqa,ea->eq", self.b_v, u_e), np.einsum("eqa,ea->eq", self.b_v, c_e))

    def _nodal(self, values: np.ndarray) -> np.ndarray:
        """∫ φ_a' v dX for v at the quadrature points, summed into nodes (n_c,)."""
        per_cell = np.einsum("eq,eqa,eq->ea", self.geo.wdet, self.b_v, values)
        return np.bincount(self.cells.ravel(), per_cell.ravel(), minlength=self.n_c)

    def equilibrium(self, y):
        eps, _ = self._strain(y)
        return self.scale * self._nodal(law.stress_excess(eps, *self.lame))

    def diffusion(self, y):
        eps, dc = self._strain(y)
        return self.scale * self._nodal(self.D * law.mobility_excess(eps, *self.lame) * dc)

    def equilibrium_jacobian(self, y) -> sp.csr_matrix:
        """∂(excess equilibrium)/∂y, (n_u, n_u + n_c), CSR on the plan's u rows."""
        return self._rows(self.equilibrium_blocks(y), "u")

    def equilibrium_blocks(self, y) -> dict:
        eps, _ = self._strain(y)
        w = self.scale * self.geo.wdet * law.stress_excess_d(eps, *self.lame)
        block = np.einsum("eq,eqa,eqb->eab", w, self.b_v, self.b_v)
        return {("u", "u"): self.plan.values("u", "u", block, keep=True)}

    def diffusion_jacobian(self, y) -> sp.csr_matrix:
        """∂(excess diffusion)/∂y, (n_c, n_u + n_c), CSR on the plan's c rows."""
        return self._rows(self.diffusion_blocks(y), "c")

    def diffusion_blocks(self, y) -> dict:
        eps, dc = self._strain(y)
        w = self.scale * self.geo.wdet * self.D
        block_c = np.einsum("eq,eqa,eqb->eab", w * law.mobility_excess(eps, *self.lame), self.b_v, self.b_v)
        block_u = np.einsum("eq,eqa,eqb->eab", w * law.mobility_excess_d(eps, *self.lame) * dc, self.b_v, self.b_v)
        return {("c", "u"): self.plan.values("c", "u", block_u, keep=True),
                ("c", "c"): self.plan.values("c", "c", block_c, keep=True)}


#: the nonlinear part of each nonlinear model
EXCESS = {"log-small-strain": ExcessContent, "finite-strain": FiniteStrain1D}
