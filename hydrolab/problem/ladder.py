"""The model ladder in the discrete system: which model a problem solves, and rung 1's
nonlinear part of the ion content (derived in :mod:`hydrolab.derive.ladder`).

=================== ===========================================================================
model               the content conserved, per reference volume (mol/m³)
=================== ===========================================================================
"linear"            c + c0 ε_v (Eq. (20)): the linearised logarithm, the paper's model
"log-small-strain"  (c0 + c)(1 + ε_v) − c0: the logarithmic potential kept, small strain
=================== ===========================================================================

Both have the same equilibrium row (the osmotic pressure RT c is linear in c) and the same
Fickian flux, so the discrete content of rung 1 is the linear one, ``capacity @ y`` (X c +
c0 β Mᵀ u), plus n(y)_i = ∫ φ_i e(c_h, ε_v,h) dV with e = c ε_v.  ε_v is the 3D volume strain:
β m·ε + (capacity factor − 1) c / c0 (the second term is plane stress's ε_zz; zero otherwise).
"""
from __future__ import annotations

import numpy as np
import scipy.sparse as sp

from ..fem import kernels
from ..fem.geometry import geometry
from ..model import generated_content as law

MODELS = ("linear", "log-small-strain")


def check_model(model) -> str:
    """``model`` if it is one of :data:`MODELS`, else a ValueError naming it."""
    if model not in MODELS:
        raise ValueError(f"model = {model!r} is out of range: allowed one of {MODELS}")
    return model


class ExcessContent:
    """n(y) (n_c,) and its Jacobian ∂n/∂y (n_c, n_u + n_c) for a problem, all cells at once.

    ``scale`` multiplies e (1 for rung 1; 0 switches the nonlinear term off, which must give
    the linear model back exactly).  The rule is exact to degree 3·order (the integrand
    φ c ε_v on affine cells).
    """

    def __init__(self, problem, scale: float = 1.0):
        mesh, el, mat = problem.mesh, problem.element, problem.material
        _, self.beta, cap = problem.case.factors(mat)
        self.c_factor = (cap - 1.0) / mat.c0            # ∂ε_v/∂c: plane stress's ε_zz
        self.scale = float(scale)
        self.geo = geometry(el, mesh.nodes[mesh.cells], 3 * el.order)
        self.b_v = np.einsum("i,eqia->eqa", np.asarray(problem.case.trace, dtype=float),
                             kernels.strain_matrix(self.geo))                # (n_el, nq, dim·nen)
        dim, n = mesh.dim, mesh.n_nodes
        self.cells = mesh.cells
        self.udofs = (dim * mesh.cells[..., None] + np.arange(dim)).reshape(mesh.n_el, -1)
        self.n_u, self.n_c = dim * n, n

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
        """∂n/∂y, (n_c, n_u + n_c), CSR."""
        c_q, ev_q = self.at_points(y)
        w = self.geo.wdet * self.scale
        d_ev = law.excess_ev(c_q, ev_q)
        d_c = law.excess_c(c_q, ev_q) + d_ev * self.c_factor
        n_q = self.geo.N
        block_c = np.einsum("eq,qa,qb->eab", w * d_c, n_q, n_q)
        block_u = self.beta * np.einsum("eq,qa,eqb->eab", w * d_ev, n_q, self.b_v)
        rows = np.concatenate([np.repeat(self.cells, self.udofs.shape[1], axis=1).ravel(),
                               np.repeat(self.cells, self.cells.shape[1], axis=1).ravel()])
        cols = np.concatenate([np.tile(self.udofs, (1, self.cells.shape[1])).ravel(),
                               self.n_u + np.tile(self.cells, (1, self.cells.shape[1])).ravel()])
        data = np.concatenate([block_u.ravel(), block_c.ravel()])
        return sp.coo_matrix((data, (rows, cols)), shape=(self.n_c, self.n_u + self.n_c)).tocsr()
