"""The same coupled problem written with scikit-fem's public API, as a peer for the benchmarks.

Plane strain, Q1 or Q2 quadrilaterals for u and c (equal order, as hydrolab's q4 and q9),
backward Euler or constant-step BDF2 (its first step backward Euler), Dirichlet conditions by
condensation with the free and free-by-fixed blocks sliced once.  The exact problem's initial
state: c = 0 everywhere at t = 0, the boundary value c_b imposed from the first step on.

The step matrix [[K, χRT B], [a c0 Bᵀ, a X + Δt K_c]] (a = 1 for BE, 3/2 for BDF2) is made
symmetric by scaling its conservation rows by χRT/(a c0), and is factored once by

- ``"superlu"``: SciPy's SuperLU configured as its user guide recommends for a matrix with a
  symmetric pattern and a strong diagonal: symmetric mode, minimum-degree ordering on Aᵀ + A,
  diagonal pivots (threshold 0) and equilibration.  SciPy's defaults (COLAMD, partial
  pivoting) store 1.7× the fill at 10⁴ unknowns; a threshold of 0.01 lets off-diagonal
  pivots in and stores 30×;
- ``"same"``: the sparse direct solver hydrolab itself chooses for the matrix (qdldl below
  120,000 matrix entries, about 4,600 unknowns on Q4 cells, PARDISO above when installed), through the same call
  (:class:`hydrolab.solve.linsolve.Factorized`), so that a ratio taken with it measures
  everything but the solver.

Written here against skfem's documented API (Basis, BilinearForm, Functional, asm).
"""
from __future__ import annotations

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla
from skfem import (Basis, BilinearForm, ElementQuad1, ElementQuad2, ElementVector, Functional,
                   MeshQuad, asm)
from skfem.helpers import ddot, div, dot, grad, sym_grad, trace

ELEMENTS = {"q1": ElementQuad1, "q2": ElementQuad2}
SCHEMES = {"be": 1.0, "bdf2": 1.5}
SOLVERS = ("superlu", "same")


def forms(lam, mu, D):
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


class _Superlu:
    """SuperLU with the options of its user guide for a symmetric pattern (see module)."""

    def __init__(self, a):
        self.lu = spla.splu(a.tocsc(), permc_spec="MMD_AT_PLUS_A", diag_pivot_thresh=0.0,
                            options={"SymmetricMode": True, "Equil": True})
        self.solve = self.lu.solve
        self.nnz_factors = self.lu.L.nnz + self.lu.U.nnz


def _factor(a, solver):
    if solver == "superlu":
        return _Superlu(a)
    from hydrolab.solve.linsolve import Factorized
    return Factorized(a, "auto")


class Peer:
    """Rollers on left, right and bottom; c = c_b on the top from t = 0+: the rollers plate.

    ``element`` "q1" | "q2", ``solver`` "superlu" | "same"; SI units.
    """

    def __init__(self, material, lx, ly, nx, ny, c_b, element="q1", solver="superlu"):
        if solver not in SOLVERS:
            raise ValueError(f"solver = {solver!r} is out of range: allowed one of {SOLVERS}")
        self.mesh = MeshQuad.init_tensor(np.linspace(0, lx, nx + 1), np.linspace(0, ly, ny + 1))
        el = ELEMENTS[element]()
        self.bu = Basis(self.mesh, ElementVector(el))
        self.bc = Basis(self.mesh, el)
        self.m, self.c_b, self.solver = material, c_b, solver
        self.lx, self.ly = lx, ly

    def assemble(self):
        m = self.m
        elastic, diffusion, mass, coupling = forms(m.lam, m.mu, m.D)
        self.K = asm(elastic, self.bu)
        self.Kc = asm(diffusion, self.bc)
        self.X = asm(mass, self.bc)
        self.B = asm(coupling, self.bc, self.bu)
        self.n_u = self.K.shape[0]
        self._dofs()
        return self

    def _dofs(self):
        tol = 1e-12 * max(self.lx, self.ly)
        ux = self.bu.get_dofs(lambda p: (np.abs(p[0]) < tol) | (np.abs(p[0] - self.lx) < tol))
        uy = self.bu.get_dofs(lambda p: np.abs(p[1]) < tol)
        component = lambda d, k: np.concatenate([d.nodal[k], d.facet.get(k, np.zeros(0, int))])
        fixed_u = np.concatenate([component(ux, "u^1"), component(uy, "u^2")]).astype(int)
        top = self.bc.get_dofs(lambda p: np.abs(p[1] - self.ly) < tol).all()
        self.fixed = np.concatenate([fixed_u, self.n_u + top])
        self.values = np.concatenate([np.zeros(fixed_u.size), np.full(top.size, self.c_b)])
        n = self.n_u + self.X.shape[0]
        self.free = np.setdiff1d(np.arange(n), self.fixed)
        crt = self.m.chi * self.m.RT
        self.content = sp.hstack([self.m.c0 * self.B.T, self.X]).tocsr()     # ion content m(y)
        self.rows_c = crt / self.m.c0

    def factor(self, dt, scheme="be"):
        """Factor the step matrix of ``scheme`` for the step ``dt`` (s); returns self."""
        a = SCHEMES[scheme]
        m, crt = self.m, self.m.chi * self.m.RT
        s = self.rows_c / a                                       # conservation row scale
        A = sp.bmat([[self.K, crt * self.B],
                     [s * a * m.c0 * self.B.T, s * (a * self.X + dt * self.Kc)]]).tocsr()
        A_free = A[self.free]
        self.A_fd = A_free[:, self.fixed].tocsr()
        self.lu = _factor(A_free[:, self.free], self.solver)
        self.scale_c, self.a, self.dt = s, a, dt
        return self

    def _solve(self, content_rhs):
        rhs = np.concatenate([np.zeros(self.n_u), self.scale_c * content_rhs])
        out = np.empty(rhs.size)
        out[self.fixed] = self.values
        out[self.free] = self.lu.solve(rhs[self.free] - self.A_fd @ self.values)
        return out

    def step_be(self, y):
        return self._solve(self.content @ y)

    def step_bdf2(self, y, y_prev):
        return self._solve(self.content @ (2.0 * y - 0.5 * y_prev))

    def initial(self):
        """The exact problem's state at t = 0: u = 0, c = 0 (the load comes at t = 0+)."""
        return np.zeros(self.n_u + self.X.shape[0])

    def run(self, t_end, steps, scheme="be"):
        """The state at ``t_end`` after ``steps`` constant steps (all factorizations included)."""
        dt = t_end / steps
        y_prev, y = None, self.initial()
        self.factor(dt, "be")
        y_prev, y = y, self.step_be(y)
        if scheme == "bdf2" and steps > 1:
            self.factor(dt, "bdf2")                              # the BE factor is dropped
            for _ in range(steps - 1):
                y_prev, y = y, self.step_bdf2(y, y_prev)
        else:
            for _ in range(steps - 1):
                y = self.step_be(y)
        return y

    def c_error(self, y, exact_of_y):
        """Relative L2 error of c against ``exact_of_y`` (a function of the coordinate y),
        both integrated by skfem on the peer's own basis."""
        @Functional
        def err2(w):
            return (w["c"] - exact_of_y(w.x[1])) ** 2

        @Functional
        def norm2(w):
            return exact_of_y(w.x[1]) ** 2
        c_h = self.bc.interpolate(y[self.n_u:])
        return float(np.sqrt(err2.assemble(self.bc, c=c_h) / norm2.assemble(self.bc)))

    @property
    def n_elements(self):
        return self.mesh.t.shape[1]
