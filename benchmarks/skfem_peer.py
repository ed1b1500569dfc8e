"""The same coupled problem written with scikit-fem's public API, as a peer for the benchmarks.

Plane strain, bilinear quadrilaterals for u and c, backward Euler with the step matrix
factored once by SciPy's SuperLU (its defaults), Dirichlet conditions by condensation.
Written here against skfem's documented API (Basis, BilinearForm, asm, condense).
"""
from __future__ import annotations

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla
from skfem import Basis, BilinearForm, ElementQuad1, ElementVector, MeshQuad, asm
from skfem.helpers import div, dot, grad, sym_grad, trace, eye, ddot


def forms(lam, mu, D, chi_rt):
    @BilinearForm
    def elastic(u, v, w):
        e_u, e_v = sym_grad(u), sym_grad(v)
        return lam * trace(e_u) * trace(e_v) + 2 * mu * ddot(e_u, e_v)

    @BilinearForm
    def diffusion(c, q, w):
        return D * dot(grad(c), grad(q))

    @BilinearForm
    def mass(c, q, w):
        return c * q

    @BilinearForm
    def coupling(c, v, w):          # ∫ div(v) c: rows u, columns c
        return div(v) * c
    return elastic, diffusion, mass, coupling


class Peer:
    """Rollers on left, right and bottom; c = c_b on the top: the rollers plate."""

    def __init__(self, material, lx, ly, nx, ny, c_b):
        self.mesh = MeshQuad.init_tensor(np.linspace(0, lx, nx + 1), np.linspace(0, ly, ny + 1))
        self.bu = Basis(self.mesh, ElementVector(ElementQuad1()))
        self.bc = Basis(self.mesh, ElementQuad1())
        self.m, self.c_b = material, c_b
        self.lx, self.ly = lx, ly

    def assemble(self):
        m = self.m
        elastic, diffusion, mass, coupling = forms(m.lam, m.mu, m.D, m.chi * m.RT)
        self.K = asm(elastic, self.bu)
        self.Kc = asm(diffusion, self.bc)
        self.X = asm(mass, self.bc)
        self.Mc = asm(coupling, self.bc, self.bu)
        return self

    def _dofs(self):
        x, y = self.mesh.p
        tol = 1e-12 * max(self.lx, self.ly)
        ux = self.bu.get_dofs(lambda p: (np.abs(p[0]) < tol) | (np.abs(p[0] - self.lx) < tol))
        uy = self.bu.get_dofs(lambda p: np.abs(p[1]) < tol)
        fixed_u = np.concatenate([ux.nodal["u^1"], uy.nodal["u^2"]])
        top = self.bc.get_dofs(lambda p: np.abs(p[1] - self.ly) < tol).nodal["u"]
        return fixed_u, top

    def factor(self, dt):
        m = self.m
        n_u = self.K.shape[0]
        A = sp.bmat([[self.K, m.chi * m.RT * self.Mc], [m.c0 * self.Mc.T, self.X + dt * self.Kc]]).tocsc()
        fixed_u, top = self._dofs()
        self.fixed = np.concatenate([fixed_u, n_u + top])
        self.values = np.concatenate([np.zeros(fixed_u.size), np.full(top.size, self.c_b)])
        self.free = np.setdiff1d(np.arange(A.shape[0]), self.fixed)
        self.A_fd = A[self.free][:, self.fixed]
        self.lu = spla.splu(A[self.free][:, self.free].tocsc())
        self.n_u, self.dt = n_u, dt
        return self

    def step(self, y):
        m = self.m
        rhs = np.concatenate([np.zeros(self.n_u), m.c0 * (self.Mc.T @ y[:self.n_u]) + self.X @ y[self.n_u:]])
        out = np.empty_like(y)
        out[self.fixed] = self.values
        out[self.free] = self.lu.solve(rhs[self.free] - self.A_fd @ self.values)
        return out

    def initial(self):
        y = np.zeros(self.K.shape[0] + self.X.shape[0])
        return y

    def c_nodal(self, y):
        """c at the mesh vertices (ElementQuad1 dofs are the vertices, in order)."""
        return y[self.n_u:]

    @property
    def n_elements(self):
        return self.mesh.t.shape[1]
