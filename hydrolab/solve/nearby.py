"""Many step sizes, few factorizations: each step matrix solved by a Chebyshev iteration
preconditioned by the factor of a nearby step size.

Row-scaled (:mod:`.linsolve`), the free block of the step matrix of every θ scheme and of
BDF2 is A(τ) = P + τ Q, with τ = w_diff / w_cap (the diffusion row's weight over the
capacity row's: θ Δt for the θ family, Δt / a0 for BDF2), P the undrained matrix (the
equilibrium and capacity rows) and Q the diffusion rows.  With M = A(τ0) factored,

    M⁻¹ A(τ) = I + (τ − τ0) M⁻¹ Q,

and the nonzero eigenvalues of M⁻¹ Q are those of S⁻¹ Q_cc, S = C(τ0) + Bᵀ K⁻¹ B the
Schur complement on the concentration rows (up to one sign for both under the "swelling"
convention), C(τ0) = X + τ0 Q_cc ⪰ τ0 Q_cc.  So they lie in [0, 1/τ0], and the eigenvalues
of M⁻¹ A(τ) are real and lie between 1 and r = τ/τ0, for either convention.

The Chebyshev iteration on [min(1, r), max(1, r)] (Saad, *Iterative Methods for Sparse
Linear Systems*, 2nd ed., SIAM 2003, Alg. 12.1) needs no inner products and reduces the
error at least by 1/T_k(σ) = 2ρᵏ/(1 + ρ²ᵏ) in k iterations, ρ = (√κ − 1)/(√κ + 1),
κ = max(r, 1/r): the iterations a step size needs are known before the first one.  A
factor is reused while that count is at most ``limit`` (:data:`~hydrolab.sizes.NEARBY_ITERATIONS`),
and the step size at hand is factored otherwise (its factor then serves the next ones).
The iteration stops when the preconditioned residual M⁻¹(f − A x) (which is the error to
within the factor κ) is below ``TOL`` of the solution in the max norm, for the
displacements and the concentrations each.
"""
from __future__ import annotations

import math

import numpy as np
import scipy.sparse as sp

from .pattern import small

TOL = 1e-13        # of max |x|: the stopping test on the preconditioned residual


def iterations_needed(r: float, tol: float = TOL) -> int:
    """The Chebyshev iterations (each one solve with the factor) that reduce the error of
    A(τ) x = f by ``tol`` when τ/τ0 = ``r`` (> 0): the smallest k with 2ρᵏ/(1 + ρ²ᵏ) ≤ tol.

    >>> iterations_needed(1.0), iterations_needed(1.1), iterations_needed(2.0)
    (0, 9, 18)
    """
    kappa = max(r, 1.0 / r)
    if kappa - 1.0 <= 1e-15:
        return 0
    rho = (math.sqrt(kappa) - 1.0) / (math.sqrt(kappa) + 1.0)
    return max(1, math.ceil(math.log(tol / 2.0) / math.log(rho)))


def chebyshev(apply_a, solve_m, f: np.ndarray, r: float, max_iter: int, split: int = 0,
              tol: float = TOL, x0: np.ndarray | None = None) -> tuple[np.ndarray, int, bool]:
    """(x, k, converged) for A x = f, the eigenvalues of M⁻¹A in [min(1, r), max(1, r)]
    (``apply_a(v)``: A v; ``solve_m(v)``: M⁻¹ v; f (n,)): x_k after k ≤ ``max_iter``
    Chebyshev iterations, which cost k + 1 solves with M (the last one tests x_k), and
    whether the test of the module docstring passed, on x[:split] (the displacements, m)
    and x[split:] (the concentrations, mol/m³) each against its own size.  ``x0``: the
    first guess (zero if None; the error bound is then relative to that of ``x0``)."""
    lo, hi = min(1.0, r), max(1.0, r)
    theta, delta = 0.5 * (hi + lo), 0.5 * (hi - lo)
    res = f.copy() if x0 is None else f - apply_a(x0)
    z = solve_m(res)
    if delta <= 1e-15 * theta:                         # M is A: the factor's own solve
        return (z if x0 is None else x0 + z), 0, True
    sigma = theta / delta
    rho = 1.0 / sigma
    d = z / theta
    x = d.copy() if x0 is None else x0 + d
    # the test is made after the first iteration (a first guess close to the solution), from
    # two short of the a-priori count on, and at the last iteration allowed: measured, every
    # solve of Cryer's grid met it at that count or one short of it, and 3 of Mandel's 428
    # three short (they now take one iteration more); a test costs a sixth of an iteration
    first = min(max(1, iterations_needed(r, tol) - 2), max_iter)
    for k in range(1, max_iter + 1):
        res -= apply_a(d)
        z = solve_m(res)                               # ≈ the error of x_k
        if (k == 1 or k >= first) and _small(z, x, split, tol):
            return x, k, True
        rho_new = 1.0 / (2.0 * sigma - rho)
        d = rho_new * rho * d + (2.0 * rho_new / delta) * z
        x += d
        rho = rho_new
    return x, max_iter, False


def _small(z: np.ndarray, x: np.ndarray, split: int, tol: float) -> bool:
    """max |z| ≤ tol · max |x| on each of the blocks [:split] and [split:]."""
    if 0 < split < z.size:                             # both blocks: one reduction each
        starts = [0, split]
        return bool((np.maximum.reduceat(np.abs(z), starts)
                     <= tol * np.maximum.reduceat(np.abs(x), starts)).all())
    return bool(np.abs(z).max(initial=0.0) <= tol * np.abs(x).max(initial=0.0))


class Nearby:
    """Solves the row-scaled free systems A(τ) x = f of one run (see the module docstring)
    on the factor of a nearby τ0, kept in ``linear`` (a
    :class:`~hydrolab.solve.dirichlet.DirichletSolver`) under the key ("nearby", τ0).

    ``step_matrix(w_eq, w_cap, w_diff)`` and ``rows`` (n,) are the operators' (the rows of
    θ_u = 1, a = 1), from which P and Q are made; ``iterations``: the Chebyshev iterations of each solve (0: factored),
    ``factorizations``: how many factors this object made."""

    def __init__(self, linear, step_matrix, rows: np.ndarray, limit: int):
        self.linear, self.limit = linear, limit
        p_ff, self.p_fd = linear.reduced(step_matrix(1.0, 1.0, 0.0), rows)
        q_ff, self.q_fd = linear.reduced(step_matrix(0.0, 0.0, 1.0), rows)
        q_ff.eliminate_zeros()                         # the diffusion rows alone
        self._a, self._p, self._q = on_union(p_ff, q_ff)
        self._a_tau: float | None = None               # the τ of the values in ``_a``
        self.tau0: float | None = None
        self.iterations: list[int] = []
        self.factorizations = 0

    def solve(self, tau: float, rhs: np.ndarray, g: np.ndarray, rows: np.ndarray, build,
              solver: str | None = None, guess: np.ndarray | None = None) -> np.ndarray:
        """y (n,) with y[fixed] = g and the free rows of (rows·A) y = rows·``rhs``, A =
        ``build()`` the scheme's step matrix (n, n), whose row-scaled free block is A(τ);
        ``guess`` (n,): where the iteration starts (the last state, say).  When the step
        size is factored, it is the scheme's own matrix, solved as without this object."""
        lin = self.linear
        if self.tau0 is not None and iterations_needed(tau / self.tau0) <= self.limit:
            p_g, q_g = lin.lifted(("nearby",), (self.p_fd, self.q_fd), g)
            f = lin.reduce((rows * rhs)[lin.free]) - (p_g + tau * q_g)
            lu, _ = lin.factored(("nearby", self.tau0), None, rows)
            a = self.a_of(tau)
            x, k, converged = chebyshev(a.dot, lu.solve, f, tau / self.tau0, self.limit,
                                        lin.n_u_free,
                                        x0=None if guess is None else self._kept(guess))
            self.iterations.append(k)
            if converged:
                y = np.empty(rhs.size)
                y[lin.fixed] = g
                y[lin.free] = lin.expand(x)
                return y
        if self.tau0 is not None:                      # the factor this one replaces
            lin.release(("nearby", self.tau0))
        self.tau0 = tau
        self.factorizations += 1
        self.iterations.append(0)
        return lin.solve(("nearby", tau), build, rhs, g, rows, solver)

    @property
    def p_ff(self) -> sp.csr_matrix:
        """P, the free block of the undrained rows (n_kept, n_kept), on the pattern of A(τ)."""
        return sp.csr_matrix((self._p, self._a.indices, self._a.indptr), shape=self._a.shape)

    @property
    def q_ff(self) -> sp.csr_matrix:
        """Q, the free block of the diffusion rows (n_kept, n_kept), on the pattern of A(τ)."""
        return sp.csr_matrix((self._q, self._a.indices, self._a.indptr), shape=self._a.shape)

    def a_of(self, tau: float) -> sp.csr_matrix:
        """A(τ) = P + τ Q (n_kept, n_kept), summed entry by entry into one matrix of the two
        patterns' union (one product per iteration instead of two); the matrix is reused,
        its values set again when τ changes."""
        if tau != self._a_tau:
            np.multiply(self._q, tau, out=self._a.data)
            self._a.data += self._p
            self._a_tau = tau
        return self._a

    def _kept(self, y: np.ndarray) -> np.ndarray:
        """The unknowns of the free system (n_kept,) of a state y (n,): the free dofs, one
        per tied group."""
        lin = self.linear
        return y[lin.free] if lin.tie is None else y[lin.free][lin.kept_index]


def on_union(p: sp.csr_matrix, q: sp.csr_matrix) -> tuple:
    """(A, p_values, q_values): a CSR matrix A of the union of the patterns of ``p`` and
    ``q`` (one shape; rows in order, each entry once) and the values (nnz_A,) of p and of q
    on it, zero where one of them stores nothing; A's values are p's."""
    n_cols = p.shape[1]
    keys = []
    for m in (p, q):
        m.sum_duplicates()                             # (canonical: each entry once, in order)
        rows = np.repeat(np.arange(m.shape[0], dtype=np.int64), np.diff(m.indptr))
        keys.append(rows * n_cols + m.indices)
    at = np.searchsorted(keys[0], keys[1])             # p's keys are sorted (canonical CSR)
    inside = at < keys[0].size
    if inside.all() and np.array_equal(keys[0].take(at), keys[1]):
        union = keys[0]                                # q's pattern within p's: no sort
    else:
        union = np.union1d(*keys)
    values = []
    for m, key in zip((p, q), keys):
        v = np.zeros(union.size)
        v[np.searchsorted(union, key)] = m.data
        values.append(v)
    indptr = np.concatenate([[0], np.cumsum(np.bincount(union // n_cols, minlength=p.shape[0]))])
    a = sp.csr_matrix((values[0].copy(), small(union % n_cols, max(n_cols, 1)),
                       small(indptr, union.size + 1)), shape=p.shape)
    a.has_sorted_indices = True
    return a, values[0], values[1]


def usable(kind: str) -> bool:
    """Whether a factor of ``kind`` (a chosen solver, see :mod:`.linsolve`) may serve as the
    preconditioner: the sparse direct ones for a symmetric matrix (a dense factor is cheaper
    to remake than to iterate on; "lu" serves matrices that are not symmetric, for which the
    eigenvalue bound is not proved; "krylov" is itself an iteration)."""
    return kind in ("qdldl", "pardiso", "superlu")


__all__ = ["Nearby", "chebyshev", "iterations_needed", "on_union", "usable"]
