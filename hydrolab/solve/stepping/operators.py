"""What every time scheme of C ẏ + K y = F (Eqs. (31)-(32)) needs: the system's row blocks,
built once, its loads and prescribed values, and a solver that factors each step matrix once.

Row scales make the step matrix symmetric: 1/θ_u on the equilibrium rows and χRTβ/(a c0 β)
on the conservation rows, a the capacity coefficient of the scheme (see
:mod:`hydrolab.solve.linsolve`).
"""
from __future__ import annotations

from functools import cached_property

import numpy as np
import scipy.sparse as sp

from ... import sizes
from ..dirichlet import DirichletSolver
from ..linsolve import factored_densely
from ..nearby import Nearby, usable


class Operators:
    """Row blocks (n, n_u + n_c) of a :class:`~hydrolab.problem.System`:
    ``equilibrium`` [K_s, χRTβ M], ``capacity`` [c0β Mᵀ, X], ``diffusion`` [0, K_c] (CSR,
    each made when first asked for; a step multiplies by :attr:`products`)."""

    step_index = 0                    # the step being taken (for messages), set by the integrator
    once: frozenset = frozenset()     # step sizes the grid uses once, set by the integrator

    def __init__(self, system, solver: str = "auto"):
        s = system
        self.system = s
        self.n_u = s.n_u
        self.plan = s.terms.plan
        self.values = s.row_values()
        self.linear = DirichletSolver(s.n_u + s.n_c, s.fixed(), solver, s.n_u, s.ties())

    @cached_property
    def equilibrium(self) -> sp.csr_matrix:
        return self.plan.row_block(self.values["equilibrium"], "u")

    @cached_property
    def capacity(self) -> sp.csr_matrix:
        return self.plan.row_block(self.values["capacity"], "c")

    @cached_property
    def diffusion(self) -> sp.csr_matrix:
        return self.plan.row_block(self.values["diffusion"], "c")

    @cached_property
    def products(self) -> dict:
        """The "capacity" and "diffusion" rows as the step's products use them: dense arrays
        up to ``sizes.DENSE_UP_TO`` unknowns (a CSR product's call costs 2.7 µs on a 17 × 34
        block against 1.0 µs dense, and 3.7 against 3.0 µs at 100 × 200; no CSR row block is
        made), the CSR row blocks above."""
        if self.plan.n > sizes.DENSE_UP_TO:
            return {"capacity": self.capacity, "diffusion": self.diffusion}
        return {name: self.plan.row_dense(self.values[name], "c")
                for name in ("capacity", "diffusion")}

    def step_matrix(self, w_eq: float, w_cap: float, w_diff: float) -> sp.csr_matrix:
        """[w_eq · equilibrium; w_cap · capacity + w_diff · diffusion], (n, n): a weighted sum
        of the rows' values on the problem's one sparsity plan (:mod:`hydrolab.fem.plan`), so
        that every step matrix of a run shares one pattern (see :mod:`hydrolab.solve.pattern`)."""
        v = self.values
        return self.plan.csr(np.concatenate([w_eq * v["equilibrium"],
                                             w_cap * v["capacity"] + w_diff * v["diffusion"]]))

    @cached_property
    def capacity_printed(self) -> sp.csr_matrix:
        """[c0β Mᵀ, −X]: the right-hand side of the printed (38), built when first asked for."""
        s = self.system
        printed = {("c", "u"): s.storage_coupling * s.terms["storage"], ("c", "c"): -s.x_values()}
        return self.plan.row_block(self.plan.place(printed, "c"), "c")

    def content(self, *terms: tuple[float, np.ndarray]) -> np.ndarray:
        """Σ_k w_k m(y_k) for ``terms`` (w_k, y_k), m(y) = [c0β Mᵀ, X] y the discrete ion
        content, (n_c,); linear, so it is one product (the nonlinear rungs override it)."""
        (w, y), *more = terms
        y = y if w == 1.0 else w * y
        for w, other in more:
            y = y + w * other
        return self.products["capacity"] @ y

    def diffusion_of(self, y: np.ndarray) -> np.ndarray:
        """The diffusion row of y, (n_c,): K_c c (the nonlinear rungs add to it)."""
        return self.products["diffusion"] @ y

    def canonical(self, dt: float) -> float:
        """The step size under which ``dt``'s factorization is kept (see
        :meth:`DirichletSolver.canonical`)."""
        return self.linear.canonical(dt)

    def loads(self, t: float) -> tuple[np.ndarray, np.ndarray]:
        """F_s (n_u,) and F_c (n_c,) at time t (s)."""
        return self.system.loads(t)

    def rows(self, theta_u: float = 1.0, a: float = 1.0) -> np.ndarray:
        """Row scales (n_u + n_c,) that make the step matrix symmetric (made once per
        (θ_u, a); do not modify the array returned)."""
        if (theta_u, a) not in self._rows:
            s = self.system
            s_c = s.coupling / (a * s.storage_coupling)
            self._rows[theta_u, a] = np.concatenate([np.full(s.n_u, 1.0 / theta_u),
                                                     np.full(s.n_c, s_c)])
        return self._rows[theta_u, a]

    @cached_property
    def _rows(self) -> dict:
        return {}

    def solve(self, key, build, rhs_u, rhs_c, t1: float, theta_u: float = 1.0, a: float = 1.0,
              solver: str | None = None, w_diffusion: float = 0.0, guess=None,
              size: float | None = None) -> np.ndarray:
        """y at t1 from the step matrix ``build()`` (factored once per ``key``) and the
        right-hand sides of the two row blocks, with the prescribed values at t1
        (``w_diffusion``, the weight of the new level's diffusion row, and ``guess``, the state
        Newton starts from, serve the nonlinear rungs; ``size``, the step size (s) the factor
        serves, lets :meth:`release_size` drop it when that size will not come again)."""
        rhs = np.concatenate([rhs_u, rhs_c])
        g = self.system.fixed_values(t1)
        if self._nearby_serves(key, theta_u, solver, w_diffusion, size):
            return self.nearby.solve(w_diffusion / a, rhs, g, self.rows(theta_u, a), build,
                                     solver, guess)
        return self.linear.solve(key, build, rhs, g, self.rows(theta_u, a), solver, size=size)

    def _nearby_serves(self, key, theta_u, solver, w_diffusion, size) -> bool:
        """Whether a step matrix A(τ) = P + τQ (θ_u = 1, τ > 0) of a step size the grid uses
        once is solved on a nearby step size's factor (:mod:`hydrolab.solve.nearby`)."""
        if (solver is not None or theta_u != 1.0 or not w_diffusion > 0 or size not in self.once
                or self.linear.has(key) or sizes.NEARBY_ITERATIONS < 1):
            return False
        return self._factor_preconditions

    @cached_property
    def _factor_preconditions(self) -> bool:
        """Whether the run's solver makes factors the iteration may use (decided once)."""
        kind = self.linear.solver
        if kind == "auto":              # every sparse kind "auto" picks is usable, dense is not
            return not factored_densely(kind, self.linear.n_kept)
        return usable(kind)

    @cached_property
    def nearby(self) -> Nearby:
        """The :class:`~hydrolab.solve.nearby.Nearby` solver of this run (made when first
        needed: its two row blocks are kept for the run)."""
        return Nearby(self.linear, self.step_matrix, self.rows(1.0, 1.0), sizes.NEARBY_ITERATIONS)

    def release_size(self, dt: float) -> list:
        """Drop every factor kept for the step size ``dt`` (the keys dropped)."""
        return self.linear.release_size(dt)
