"""Linear solves with prescribed dofs eliminated and tied dofs condensed, each distinct
matrix factored once.

A tie (a rigid plate) makes a group of dofs one unknown: y_free = T z, T (n_free × n_kept)
mapping each tied dof onto its group's first dof, and the free rows become Tᵀ A T z = Tᵀ b.
Tᵀ A T is symmetric whenever A's free block is, and the sum Tᵀ b of the group's rows is the
plate's equilibrium: the resultant of the loads on its nodes.
"""
from __future__ import annotations

import bisect
from functools import cached_property

import numpy as np
import scipy.sparse as sp

from ..fem.ties import kept_positions, tie_matrix
from .linsolve import Factorized, factored_densely
from .pattern import Block, Symmetric, index_type, kept, same_pattern


PLANS = 4      # sparsity patterns whose gathers a solver keeps


class DirichletSolver:
    """Solves A y = b with y[fixed] = g by elimination; factors each distinct A once.

    ``fixed`` (n_fixed,) are indices into y (n_total,); ``solver`` names the factorization
    (see :mod:`hydrolab.solve.linsolve`); ``n_u`` counts the displacement dofs first in y
    (the block preconditioner of "krylov" needs it).  ``rows`` (n_total,) scales the rows of
    A and b so that the free block is symmetric.  ``ties``: arrays of free dof indices, each
    group sharing one value (see the module docstring).
    """

    def __init__(self, n_total: int, fixed: np.ndarray, solver: str = "auto", n_u: int = 0,
                 ties=()):
        self.fixed = fixed
        self.free = np.setdiff1d(np.arange(n_total), fixed)
        self.tie = tie_matrix(self.free, ties)
        # the free positions that stand for their tied group (None: no ties)
        self.kept_index = None if self.tie is None else kept_positions(self.tie)
        kept = self.free if self.tie is None else self.free[self.kept_index]
        self.n_kept = int(kept.size)
        self.solver, self.n_u_free = solver, int(np.sum(kept < n_u))
        self._factors: dict = {}
        self._lift: dict = {}
        self._sizes: list[float] = []          # the step sizes seen, sorted
        self._first: list[float] = []          # ... the same, in the order first seen
        self._plans: list[_Reduction] = []
        self._size_of: dict = {}               # key -> the step size its factor serves
        self._canonical_of: dict = {}          # step size -> :meth:`canonical`'s answer
        self.n_factorizations = 0

    @property
    def factors(self) -> list:
        """The :class:`~hydrolab.solve.linsolve.Factorized` step matrices kept, in the order
        they were factored (their ``nnz_factors`` and ``kind`` say what is stored)."""
        return [lu for lu, _ in self._factors.values()]

    def canonical(self, dt: float) -> float:
        """The first step size seen within 1e-12 (relative) of ``dt``, or ``dt`` itself
        (``np.linspace`` grids differ in their last bits: they still share one factor)."""
        known = self._canonical_of.get(dt)
        if known is not None:                   # (a size seen before maps where it did)
            return known
        self._canonical_of[dt] = out = self._canonical(dt)
        return out

    def _canonical(self, dt: float) -> float:
        at = bisect.bisect_left(self._sizes, dt)
        near = [k for k in self._sizes[max(at - 1, 0):at + 1] if abs(dt - k) <= 1e-12 * k]
        if near:
            return min(near, key=self._first.index)
        self._sizes.insert(at, dt)
        self._first.append(dt)
        return dt

    def has(self, key) -> bool:
        """Whether a factor is kept under ``key``."""
        return key in self._factors

    def factored(self, key, build, rows: np.ndarray, solver: str | None = None,
                 size: float | None = None):
        """The factored free block of (rows·A) and its free-by-fixed block, A = ``build()``
        made and factored the first time ``key`` is seen (``size``: the step size it serves,
        for :meth:`release_size`)."""
        if size is not None:
            self._size_of[key] = size
        if key not in self._factors:
            kind = solver or self.solver
            a = build()
            a = a if sp.isspmatrix_csr(a) else sp.csr_matrix(a)
            dense = factored_densely(kind, self.n_kept)
            reduction = self._reduction(a, dense=dense)           # small: scattered densely
            sparse_plan = not dense and kind != "lu"
            a, a_fd = reduction(a, rows, shared=sparse_plan)   # the factor's: indices shared
            plan = reduction.symmetric if sparse_plan else None
            self._factors[key] = (Factorized(a, kind, self.n_u_free, overwrite=True, plan=plan),
                                  a_fd)
            del a                                   # only the factors are kept
            self.n_factorizations += 1
        return self._factors[key]

    def reduced(self, a, rows: np.ndarray | None = None):
        """The free-by-free block Tᵀ (R A)_ff T (CSR, n_kept × n_kept) and the free-by-fixed
        block Tᵀ (R A)_fd of a matrix A (n_total, n_total), R = diag(``rows``) (identity if
        None), by the gathers of A's pattern (a Newton tangent's, say)."""
        a = sp.csr_matrix(a)
        return self._reduction(a)(a, np.ones(a.shape[0]) if rows is None else rows)

    def _reduction(self, a: sp.csr_matrix, dense: bool = False) -> "_Reduction":
        """The :class:`_Reduction` (``dense``: :class:`_DenseReduction`) of ``a``'s pattern,
        made the first time it is seen (the last ``PLANS`` patterns are kept: a tangent's
        pattern may change within a run)."""
        kind = _DenseReduction if dense else _Reduction
        for k, plan in enumerate(self._plans):
            if type(plan) is kind and same_pattern(a, plan.indptr, plan.indices):
                self._plans.insert(0, self._plans.pop(k))
                return plan
        n_total = a.shape[0]
        kept_of = np.full(n_total, -1, dtype=index_type(n_total))
        kept_of[self.free] = (np.arange(self.free.size) if self.tie is None      # one entry
                              else self.tie.tocsr().indices)                       # per row of T
        fixed_pos = np.full(n_total, -1, dtype=index_type(n_total))
        fixed_pos[self.fixed] = np.arange(self.fixed.size)
        self._plans = [kind(a, kept_of, fixed_pos, self.n_kept)] + self._plans[:PLANS - 1]
        return self._plans[0]

    def release(self, key) -> None:
        """Drop the factor kept under ``key`` (if any): a factor that will not be used again
        (BDF2's backward-Euler start, the undrained start, a step size that does not recur)
        need not stay in memory; its solver's symbolic analysis serves the next factor of
        the same pattern (:meth:`Factorized.recycle`)."""
        lu, _ = self._factors.pop(key, (None, None))
        if lu is not None:
            lu.recycle()
        self._lift.pop(key, None)
        self._size_of.pop(key, None)

    def release_size(self, dt: float) -> list:
        """Drop every factor that serves the step size ``dt``; returns their keys."""
        keys = [k for k, size in self._size_of.items() if size == dt]
        for key in keys:
            self.release(key)
        return keys

    def solve(self, key, build, rhs: np.ndarray, g: np.ndarray, rows=None,
              solver: str | None = None, size: float | None = None) -> np.ndarray:
        """y with y[fixed] = g and the free rows of (rows·A) y = rows·b; ``build()`` makes A
        the first time ``key`` is seen; ``solver`` overrides the default kind for it."""
        rows = np.ones(rhs.size) if rows is None else rows
        lu, a_fd = self.factored(key, build, rows, solver, size)
        y = np.empty(rhs.size)
        y[self.fixed] = g
        y[self.free] = self.expand(lu.solve(self.reduce((rows * rhs)[self.free])
                                            - self.lifted(key, (a_fd,), g)[0]))
        return y

    def lifted(self, key, blocks: tuple, g: np.ndarray) -> tuple:
        """(B @ g for B in ``blocks``), free-by-fixed blocks (n_kept, n_fixed): the prescribed
        values' share of their free rows, remembered under ``key`` and recomputed only when g
        changes (it does not, step after step, for constant boundary values)."""
        last = self._lift.get(key)
        if last is None or last[0] != g.tobytes():     # bit for bit (same shape: the fixed dofs)
            last = self._lift[key] = (g.tobytes(), tuple(b @ g for b in blocks))
        return last[1]

    def reduce(self, a, both: bool = False):
        """Tᵀ a for free rows ``a`` (a vector (n_free,) or a matrix), and Tᵀ a T if ``both``;
        ``a`` itself without ties."""
        if self.tie is None:
            return a
        out = self.tie.T @ a
        if not both:
            return out
        out = out @ self.tie
        return out.tocsr() if sp.issparse(out) else np.asarray(out)

    def expand(self, z: np.ndarray) -> np.ndarray:
        """The free dofs T z (n_free,) of the condensed unknowns z (n_kept,)."""
        return z if self.tie is None else self.tie @ z


class _Reduction:
    """The free-by-free block Tᵀ (R A)_ff T and the free-by-fixed block Tᵀ (R A)_fd of CSR
    matrices A of one pattern, R = diag(rows), as gathers of A's data (see
    :mod:`hydrolab.solve.pattern`); ``symmetric`` serves the factorizations of the first."""

    def __init__(self, a: sp.csr_matrix, kept_of: np.ndarray, fixed_pos: np.ndarray,
                 n_kept: int):
        self.indptr, self.indices = kept(a.indptr), kept(a.indices)
        self.widths = np.diff(a.indptr)                 # entries per row
        row_kept = np.repeat(kept_of, self.widths)
        self.ff = Block(row_kept, kept_of.take(a.indices), (n_kept, n_kept))
        self.fd = Block(row_kept, fixed_pos.take(a.indices), (n_kept, int((fixed_pos >= 0).sum())))

    @cached_property
    def symmetric(self) -> Symmetric:
        """The transpose and upper-triangle gathers of the free block, made when a symmetric
        factorization first asks (not for a dense factor or a Newton tangent's LU)."""
        return Symmetric(self.ff(np.ones(self.indices.size), shared=True))

    def __call__(self, a: sp.csr_matrix, rows: np.ndarray, shared: bool = False):
        """The two blocks of ``a``; ``shared``: the free block's index arrays are the plan's
        own, read-only (see :class:`~hydrolab.solve.pattern.Block`)."""
        data = np.repeat(rows, self.widths) * a.data
        return self.ff(data, shared), self.fd(data)


class _DenseReduction:
    """The blocks of :class:`_Reduction` as dense arrays, each entry of A's data added
    straight to its place (ties merge by the sum): for the small systems factored densely,
    no sparse block is made (and no symmetric plan: a dense factor needs none)."""

    def __init__(self, a: sp.csr_matrix, kept_of: np.ndarray, fixed_pos: np.ndarray,
                 n_kept: int):
        self.indptr, self.indices = a.indptr.copy(), a.indices.copy()
        self.row = np.repeat(np.arange(a.shape[0]), np.diff(a.indptr))
        row_kept = kept_of[self.row]
        n_fixed = int((fixed_pos >= 0).sum())
        self.shapes = ((n_kept, n_kept), (n_kept, n_fixed))
        self.places = []
        for col, (_, width) in zip((kept_of[a.indices], fixed_pos[a.indices]), self.shapes):
            src = np.flatnonzero((row_kept >= 0) & (col >= 0))
            self.places.append((src, row_kept[src] * width + col[src]))

    def __call__(self, a: sp.csr_matrix, rows: np.ndarray, shared: bool = False):
        data = rows.take(self.row) * a.data            # take: a fast gather (int32 rows too)
        return tuple(np.bincount(at, data[src], minlength=shape[0] * shape[1]).reshape(shape)
                     for (src, at), shape in zip(self.places, self.shapes))
