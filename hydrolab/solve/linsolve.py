"""Sparse solvers for the step matrix, chosen by what the matrix is.

Scaled by rows (equilibrium rows by 1/θ, conservation rows by χRT/(a c0), a the capacity
coefficient of the scheme), the step matrix of (31)-(32) is symmetric: positive definite for
the "printed" convention, symmetric quasi-definite ([[K, B], [Bᵀ, −C]] with K, C positive
definite) for "swelling".  Both have an LDLᵀ factorization for every symmetric ordering
(Vanderbei, SIAM J. Optim. 5, 1995), which ``qdldl`` computes with an AMD ordering: half the
memory of an LU.  Without qdldl, SuperLU is used with a symmetric ordering and diagonal
pivots (its defaults, partial pivoting with COLAMD, about double the fill here).  A symmetric
Jacobi scaling makes the u and c rows of one size first.

``kind``: "auto" ("dense" up to 200 unknowns, then the first installed of "pardiso" (from
120,000 stored entries: about 4,600 unknowns on Q4 cells, 2,700 on Q9), "qdldl",
"superlu"), "dense" (LAPACK's LU with partial pivoting of the
dense matrix: for the small systems of 1D meshes, where a sparse factorization's set-up costs
more than the factorization), "pardiso" (MKL PARDISO via pypardiso, x86-64 only), "qdldl",
"superlu", "lu" (SuperLU with partial pivoting, for matrices that are not symmetric after
scaling), or "krylov" (MINRES with an algebraic-multigrid block preconditioner from pyamg,
for very large meshes).
"""
from __future__ import annotations

import warnings

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla
from ..errors import InputError
from ..sizes import DENSE_UP_TO, PARDISO_FROM

KINDS = ("auto", "dense", "pardiso", "qdldl", "superlu", "lu", "krylov")




def available_direct(n: int, entries: int) -> str:
    """The fastest installed for an n × n matrix of ``entries`` stored entries: "dense" up to
    DENSE_UP_TO unknowns, "pardiso" (MKL PARDISO through pypardiso: supernodal,
    multithreaded, METIS ordering) from PARDISO_FROM entries on, else "qdldl", else
    "superlu"."""
    if n <= DENSE_UP_TO:
        return "dense"
    if entries >= PARDISO_FROM:
        from .pardiso import installed
        if installed():
            return "pardiso"
    try:
        import qdldl  # noqa: F401
    except ImportError:
        return "superlu"
    return "qdldl"


def factored_densely(kind: str, n: int) -> bool:
    """Whether ``kind`` factors an n × n matrix densely: "dense", or "auto" up to
    DENSE_UP_TO unknowns (which sparse kind "auto" picks above is :class:`Factorized`'s, from
    the entries of the matrix it factors)."""
    return kind == "dense" or (kind == "auto" and n <= DENSE_UP_TO)


class Factorized:
    """solve(b) for a sparse matrix A (n, n) that is symmetric after Jacobi scaling.

    ``A`` (sparse, or a dense array for "dense") is scaled as S A S with S = diag(|A_ii|^-1/2);
    ``nnz_factors`` counts the stored factor entries (for the bandwidth bound of a solve;
    qdldl's is counted when first asked for: its copy of L costs 2.8 ms at 3·10³ unknowns).
    ``overwrite``: scale a sparse ``A`` in place (the caller gives it up: it may be left
    empty).  ``plan``: a
    :class:`~hydrolab.solve.pattern.Symmetric` of A's CSR pattern, shared by the matrices of
    one run: the symmetry check and the upper triangle become gathers, and qdldl's factor is
    measured once per pattern.
    """

    def __init__(self, a: sp.spmatrix, kind: str = "auto", n_u: int | None = None,
                 overwrite: bool = False, plan=None):
        if kind not in KINDS:
            raise InputError(f"solver = {kind!r} is out of range: allowed one of {KINDS}")
        self.kind = available_direct(a.shape[0], _entries(a)) if kind == "auto" else kind
        d = np.abs(a.diagonal())
        self.scale = 1.0 / np.sqrt(np.where(d > 0, d, 1.0))
        a_s = (self.scale[:, None] * _as_dense(a) * self.scale if self.kind == "dense"
               else _scaled(a, self.scale, overwrite))
        plan = plan if plan is not None and sp.isspmatrix_csr(a_s) and plan.matches(a_s) else None
        if self.kind in SYMMETRIC:
            self.kind = _checked_symmetric(a_s, kind, self.kind, plan)
        self._solve, self._nnz = getattr(self, f"_{self.kind}")(a_s, n_u, plan)

    @property
    def nnz_factors(self) -> int:
        """The stored factor entries (a count made once)."""
        if callable(self._nnz):
            self._nnz = self._nnz()
        return self._nnz

    def solve(self, b: np.ndarray) -> np.ndarray:
        return self.scale * self._solve(self.scale * b)

    def recycle(self) -> None:
        """Give this factor up: a qdldl solver goes to its plan's pool, where the next matrix
        of the pattern is factored numerically only (its ordering and elimination tree
        kept), a PARDISO factor frees its slot of the pattern's analysis; solving with this
        object afterwards is an error."""
        give_up = getattr(self._solve, "recycle", None)
        if give_up is not None:
            give_up()
        self._solve = _released

    @staticmethod
    def _pardiso(a, _, plan):
        """Symmetric indefinite LDLᵀ (MKL PARDISO, mtype −2) of the upper triangle: with a
        pattern plan, its analysis (METIS ordering, symbolic factorization) is done once and
        every matrix of the pattern is factored numerically only (:mod:`.pardiso`)."""
        from .pardiso import factor
        return factor(a, plan, release=lambda: _emptied(a))

    @staticmethod
    def _dense(a, _, _plan):
        from scipy.linalg import lapack
        if np.abs(a - a.T).max() <= SYMMETRY_TOL * np.abs(a).max():
            ldl, piv, info = lapack.dsytrf(a, lower=1)             # Bunch–Kaufman LDLᵀ
            solve = lambda b: lapack.dsytrs(ldl, piv, b, lower=1)[0]
        else:
            lu, piv, info = lapack.dgetrf(a)                       # LU, partial pivoting
            solve = lambda b: lapack.dgetrs(lu, piv, b)[0]
        if info != 0:
            raise np.linalg.LinAlgError(f"the step matrix is singular (LAPACK info = {info})")
        # LAPACK's solves straight away: scipy.linalg's wrappers check more than the solve costs
        return solve, a.size

    @staticmethod
    def _qdldl(a, _, plan):
        import qdldl
        if plan is None:
            f, n = qdldl.Solver(sp.triu(a, format="csc"), upper=True), a.shape[0]
            return f.solve, lambda: f.factors()[0].nnz + n
        pool = plan.memo.setdefault("qdldl_pool", [])
        upper = plan.upper_csc(a)
        _emptied(a)                                      # only the triangle is factored
        if pool:                                         # numeric factorization only
            f = pool.pop()
            f.update(upper, upper=True)
        else:
            f = qdldl.Solver(upper, upper=True)
        n = a.shape[0]

        def nnz():                                       # one pattern, one ordering, one size
            if "qdldl_nnz" not in plan.memo:
                plan.memo["qdldl_nnz"] = f.factors()[0].nnz + n
            return plan.memo["qdldl_nnz"]
        return _Bound(f, pool), nnz

    @staticmethod
    def _superlu(a, _, _plan):
        lu = spla.splu(a.tocsc(), permc_spec="MMD_AT_PLUS_A", diag_pivot_thresh=0.0,
                       options={"SymmetricMode": True})
        return lu.solve, lu.L.nnz + lu.U.nnz

    @staticmethod
    def _lu(a, _, _plan):
        lu = spla.splu(a.tocsc())
        return lu.solve, lu.L.nnz + lu.U.nnz

    @staticmethod
    def _krylov(a, n_u, _plan):
        return _block_amg_minres(a, n_u), 0


class _Bound:
    """A qdldl solver's solve, and the pool its solver returns to when recycled."""

    def __init__(self, solver, pool: list):
        self.solver, self.pool = solver, pool

    def __call__(self, b):
        return self.solver.solve(b)

    def recycle(self) -> None:
        self.pool.append(self.solver)


def _released(b):
    raise RuntimeError("this factor was released (its solver now serves another matrix)")


SYMMETRIC = ("pardiso", "qdldl", "superlu", "krylov")   # kinds that read one triangle or assume Aᵀ = A
SYMMETRY_TOL = 1e-10   # of max |A| after Jacobi scaling; row-scaled step matrices meet ~1e-16


def asymmetry(a: sp.spmatrix) -> float:
    """max |A − Aᵀ| / max |A|: 0 for a symmetric matrix (one pass over the nonzeros)."""
    big = abs(a).max()
    return float(abs(a - a.T).max() / big) if big > 0 else 0.0


def _checked_symmetric(a_s, requested: str, kind: str, plan=None) -> str:
    """``kind`` if the scaled matrix is symmetric to :data:`SYMMETRY_TOL`; else "lu" (with a
    warning) when the choice was "auto", and a refusal when a symmetric solver was asked for."""
    gap = plan.asymmetry(a_s) if plan is not None else None
    gap = asymmetry(a_s) if gap is None else gap
    if gap <= SYMMETRY_TOL:
        return kind
    if requested == "auto":
        warnings.warn(f"the step matrix is not symmetric after scaling (max |A - A^T| = "
                      f"{gap:.3g} of max |A|): solver 'auto' uses 'lu' instead of {kind!r}",
                      UserWarning, stacklevel=4)
        return "lu"
    raise InputError(f"solver = {requested!r} assumes a symmetric matrix, but max |A - A^T| = "
                     f"{gap:.3g} of max |A| (allowed <= {SYMMETRY_TOL:g}); allowed for this "
                     "matrix: 'lu', or 'auto' (which falls back to it)")


def _emptied(a: sp.csr_matrix) -> None:
    """Make the scaled copy ``a`` (the factorization's own, or one its caller gave up) the
    zero matrix of its shape, its arrays freed before the factor is made: at 10⁶ unknowns
    they are 0.3 GB beside it."""
    a.data, a.indices = np.empty(0), np.empty(0, dtype=a.indices.dtype)
    a.indptr = np.zeros(a.indptr.size, dtype=a.indptr.dtype)


def _entries(a) -> int:
    """The stored entries of a sparse matrix, the nonzeros of a dense one."""
    return int(a.nnz) if sp.issparse(a) else int(np.count_nonzero(a))


def _as_dense(a) -> np.ndarray:
    """``a`` as a dense array (a copy only if it is sparse)."""
    return a.toarray() if sp.issparse(a) else np.asarray(a)


def _scaled(a: sp.spmatrix, scale: np.ndarray, overwrite: bool = False) -> sp.spmatrix:
    """S A S for S = diag(scale), CSR or CSC as ``a`` is (other formats become CSC): in one
    copy of A, or in A itself with ``overwrite`` (a matrix nobody else reads: at 10⁶
    unknowns the copy is 0.3 GB at the peak of a factorization)."""
    if not (sp.isspmatrix_csr(a) or sp.isspmatrix_csc(a)):
        a, overwrite = sp.csc_matrix(a), True
    if not overwrite:
        a = a.copy()
    major = np.repeat(scale, np.diff(a.indptr))                   # rows of CSR, columns of CSC
    a.data *= scale.take(a.indices) * major                  # take: fast for int32 indices
    return a


def _block_amg_minres(a, n_u):
    """MINRES preconditioned by AMG on the two diagonal blocks (absolute values), tol 1e-12."""
    import pyamg
    n_u = a.shape[0] // 2 if n_u is None else n_u
    blocks = [a[:n_u, :n_u], a[n_u:, n_u:]]
    signs = [np.sign(b.diagonal().sum()) or 1.0 for b in blocks]
    amg = [pyamg.smoothed_aggregation_solver((sgn * b).tocsr()) for b, sgn in zip(blocks, signs)]

    def apply(r):
        return np.concatenate([amg[0].solve(r[:n_u], tol=1e-3, maxiter=1, cycle="V"),
                               amg[1].solve(r[n_u:], tol=1e-3, maxiter=1, cycle="V")])
    prec = spla.LinearOperator(a.shape, matvec=apply)

    def solve(b):
        x, info = spla.minres(a, b, M=prec, rtol=1e-12, maxiter=2000)
        if info != 0:
            raise RuntimeError(f"MINRES did not converge (info = {info})")
        return x
    return solve
