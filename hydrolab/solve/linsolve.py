"""Sparse solvers for the step matrix, chosen by what the matrix is.

Scaled by rows (equilibrium rows by 1/θ, conservation rows by χRT/(a c0), a the capacity
coefficient of the scheme), the step matrix of (31)-(32) is symmetric: positive definite for
the "printed" convention, symmetric quasi-definite ([[K, B], [Bᵀ, −C]] with K, C positive
definite) for "swelling".  Both have an LDLᵀ factorization for every symmetric ordering
(Vanderbei, SIAM J. Optim. 5, 1995), which ``qdldl`` computes with an AMD ordering: half the
memory of an LU.  Without qdldl, SuperLU is used with a symmetric ordering and diagonal
pivots (its defaults, partial pivoting with COLAMD, about double the fill here).  A symmetric
Jacobi scaling makes the u and c rows of one size first.

``kind``: "auto" (the first installed of "pardiso" (from 20,000 unknowns), "qdldl",
"superlu"), "pardiso" (MKL
PARDISO via pypardiso, x86-64 only), "qdldl", "superlu", "lu" (SuperLU
with partial pivoting, for matrices that are not symmetric after scaling), or "krylov"
(MINRES with an algebraic-multigrid block preconditioner from pyamg, for very large meshes).
"""
from __future__ import annotations

import warnings
import weakref

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

KINDS = ("auto", "pardiso", "qdldl", "superlu", "lu", "krylov")


PARDISO_FROM = 20_000   # unknowns; below it PARDISO's set-up (~0.1 s) costs more than it saves


def available_direct(n: int = PARDISO_FROM) -> str:
    """The fastest installed for an n × n matrix: "pardiso" (MKL PARDISO through pypardiso:
    supernodal, multithreaded, METIS ordering) from PARDISO_FROM unknowns on, else "qdldl",
    else "superlu"."""
    kinds = (("pardiso", "pypardiso"), ("qdldl", "qdldl")) if n >= PARDISO_FROM else (("qdldl", "qdldl"),)
    for kind, module in kinds:
        try:
            __import__(module)
            return kind
        except ImportError:
            continue
    return "superlu"


class Factorized:
    """solve(b) for a sparse matrix A (n, n) that is symmetric after Jacobi scaling.

    ``A`` is scaled as S A S with S = diag(|A_ii|^-1/2); ``nnz_factors`` counts the stored
    factor entries (for the bandwidth bound of a solve).
    """

    def __init__(self, a: sp.spmatrix, kind: str = "auto", n_u: int | None = None):
        if kind not in KINDS:
            raise ValueError(f"solver = {kind!r} is out of range: allowed one of {KINDS}")
        self.kind = available_direct(a.shape[0]) if kind == "auto" else kind
        d = np.abs(a.diagonal())
        self.scale = 1.0 / np.sqrt(np.where(d > 0, d, 1.0))
        a_s = _scaled(a, self.scale)
        if self.kind in SYMMETRIC:
            self.kind = _checked_symmetric(a_s, kind, self.kind)
        self._solve, self.nnz_factors = getattr(self, f"_{self.kind}")(a_s, n_u)

    def solve(self, b: np.ndarray) -> np.ndarray:
        return self.scale * self._solve(self.scale * b)

    @staticmethod
    def _pardiso(a, _):
        """Symmetric indefinite LDLᵀ (mtype −2) of the upper triangle; solves go straight to
        PARDISO's phase 33 (pypardiso's solve() would compare the matrix with its copy),
        without iterative refinement unless pivots were perturbed (iparm[7] = 0) and with
        parallel substitution (iparm[24] = 2)."""
        import pypardiso
        solver = pypardiso.PyPardisoSolver(mtype=-2)
        solver.size_limit_storage = 0                 # keep a hash, not a copy, of the matrix
        upper = sp.triu(a, format="csr")
        upper.sort_indices()
        solver.factorize(upper)
        solver.iparm[7], solver.iparm[24] = 0, 2    # (the factorization phase resets them)

        def solve(b):
            solver.set_phase(33)
            return solver._call_pardiso(upper, np.ascontiguousarray(b, dtype=float))
        # MKL keeps the factors until told: free them when this solve function is dropped
        weakref.finalize(solve, solver.free_memory, True)
        return solve, int(solver.iparm[17])

    @staticmethod
    def _qdldl(a, _):
        import qdldl
        f = qdldl.Solver(sp.triu(a, format="csc"), upper=True)
        return f.solve, f.factors()[0].nnz + a.shape[0]

    @staticmethod
    def _superlu(a, _):
        lu = spla.splu(a, permc_spec="MMD_AT_PLUS_A", diag_pivot_thresh=0.0,
                       options={"SymmetricMode": True})
        return lu.solve, lu.L.nnz + lu.U.nnz

    @staticmethod
    def _lu(a, _):
        lu = spla.splu(a)
        return lu.solve, lu.L.nnz + lu.U.nnz

    @staticmethod
    def _krylov(a, n_u):
        return _block_amg_minres(a, n_u), 0


SYMMETRIC = ("pardiso", "qdldl", "superlu", "krylov")   # kinds that read one triangle or assume Aᵀ = A
SYMMETRY_TOL = 1e-10   # of max |A| after Jacobi scaling; row-scaled step matrices meet ~1e-16


def asymmetry(a: sp.spmatrix) -> float:
    """max |A − Aᵀ| / max |A|: 0 for a symmetric matrix (one pass over the nonzeros)."""
    big = abs(a).max()
    return float(abs(a - a.T).max() / big) if big > 0 else 0.0


def _checked_symmetric(a_s, requested: str, kind: str) -> str:
    """``kind`` if the scaled matrix is symmetric to :data:`SYMMETRY_TOL`; else "lu" (with a
    warning) when the choice was "auto", and a refusal when a symmetric solver was asked for."""
    gap = asymmetry(a_s)
    if gap <= SYMMETRY_TOL:
        return kind
    if requested == "auto":
        warnings.warn(f"the step matrix is not symmetric after scaling (max |A - A^T| = "
                      f"{gap:.3g} of max |A|): solver 'auto' uses 'lu' instead of {kind!r}",
                      UserWarning, stacklevel=4)
        return "lu"
    raise ValueError(f"solver = {requested!r} assumes a symmetric matrix, but max |A - A^T| = "
                     f"{gap:.3g} of max |A| (allowed <= {SYMMETRY_TOL:g}); allowed for this "
                     "matrix: 'lu', or 'auto' (which falls back to it)")


def _scaled(a: sp.spmatrix, scale: np.ndarray) -> sp.csc_matrix:
    """S A S for S = diag(scale), in one copy of A (CSC)."""
    a = sp.csc_matrix(a, copy=True)
    a.data *= scale[a.indices]                                    # rows
    a.data *= np.repeat(scale, np.diff(a.indptr))                 # columns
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
