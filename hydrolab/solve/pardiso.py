"""MKL PARDISO (through pypardiso) for the symmetric step matrices: its analysis once per
pattern, its numerical factorizations many.

PARDISO's phase 11 (the METIS ordering and the symbolic factorization) is more than half of a
factorization at 10⁵ unknowns (1.0 s of 1.7 s on one thread, measured on a Q4 plate), and it
depends on the pattern only.  A :class:`Pattern` keeps one PARDISO handle per pattern with
its analysis; each matrix of the pattern is factored by phase 22 into one of the handle's
``MAXFCT`` factor slots (PARDISO's ``mnum``: factors of one analysis, kept side by side),
solved by phase 33 with that slot and released by phase 0 when its step size is done.
Without a pattern plan, or with every slot taken, a factor gets a handle of its own (phase 12).
"""
from __future__ import annotations

import ctypes
import functools
import os
import weakref

import numpy as np
import scipy.sparse as sp

MAXFCT = 8            # factors of one analysis held at once (a run holds one to three)
MTYPE = -2            # real symmetric indefinite


@functools.cache
def _locate_mkl() -> None:
    """Find MKL's runtime library once per process and hand its path to pypardiso through
    its own setting ``PYPARDISO_MKL_RT``, before pypardiso is imported: without it, importing
    pypardiso (which makes a solver at import) and every PyPardisoSolver search the
    environment's whole library tree (0.7–1.5 s each, measured with NumPy and SciPy loaded;
    about 0.8 s a factorization on a 12 × 6 Q9 plate whose factorization itself takes a
    millisecond).  The ``mkl`` distribution's own file list names the library: no search."""
    if os.environ.get("PYPARDISO_MKL_RT"):
        return
    from ctypes.util import find_library
    found = _from_distribution() or find_library("mkl_rt") or find_library("mkl_rt.1")
    if found is None:                   # the first loadable of the shortest paths, as pypardiso
        import glob
        import site
        import sys
        paths = (glob.glob(f"{sys.prefix}/[Ll]ib*/**/*mkl_rt*", recursive=True)
                 or glob.glob(f"{site.USER_BASE}/[Ll]ib*/**/*mkl_rt*", recursive=True))
        found = next((p for p in sorted(paths, key=len) if _loads(p)), None)
    if found is not None:
        os.environ["PYPARDISO_MKL_RT"] = found


def installed() -> bool:
    """Whether pypardiso imports (MKL located first, so that the import does not search)."""
    _locate_mkl()
    try:
        import pypardiso  # noqa: F401
    except ImportError:
        return False
    return True


def _loads(path: str) -> bool:
    try:
        ctypes.CDLL(path)
    except OSError:
        return False
    return True


def _from_distribution() -> str | None:
    """The path of ``libmkl_rt`` as pip's ``mkl`` distribution records it, if it loads."""
    from importlib import metadata
    try:
        files = metadata.files("mkl") or []
    except metadata.PackageNotFoundError:
        return None
    for f in sorted((f for f in files if "mkl_rt" in f.name), key=lambda f: len(f.name)):
        path = str(f.locate())
        if os.path.exists(path) and _loads(path):
            return path
    return None


def _call(solver, phase: int, data: np.ndarray, ia: np.ndarray, ja: np.ndarray, b=None,
          mnum: int = 1, maxfct: int = 1) -> np.ndarray:
    """One call of MKL's pardiso(pt, maxfct, mnum, mtype, phase, n, a, ia, ja, perm, nrhs,
    iparm, msglvl, b, x, error) on ``solver``'s handle; ia, ja 1-based int32."""
    c_int, byref = ctypes.c_int32, ctypes.byref
    p_int, p_dbl = ctypes.POINTER(c_int), ctypes.POINTER(ctypes.c_double)
    n = ia.size - 1
    b = np.zeros(n) if b is None else np.ascontiguousarray(b, dtype=float)
    x, error = np.empty_like(b), c_int(0)
    solver._mkl_pardiso(solver.pt.ctypes.data_as(ctypes.POINTER(solver._pt_type[0])),
                        byref(c_int(maxfct)), byref(c_int(mnum)), byref(c_int(MTYPE)),
                        byref(c_int(phase)), byref(c_int(n)), data.ctypes.data_as(p_dbl),
                        ia.ctypes.data_as(p_int), ja.ctypes.data_as(p_int),
                        solver.perm.ctypes.data_as(p_int), byref(c_int(1)),
                        solver.iparm.ctypes.data_as(p_int), byref(c_int(0)),
                        b.ctypes.data_as(p_dbl), x.ctypes.data_as(p_dbl), byref(error))
    if error.value != 0:
        raise RuntimeError(f"PARDISO phase {phase} failed (error {error.value})")
    return x


class Pattern:
    """One PARDISO handle and its analysis for the upper triangle of a symmetric pattern
    (CSR, ``indptr`` and ``indices`` 0-based), and its free factor slots."""

    def __init__(self, upper: sp.csr_matrix):
        _locate_mkl()                                # before the import: see there
        import pypardiso
        self.solver = pypardiso.PyPardisoSolver(mtype=MTYPE)
        self.ia = (upper.indptr + 1).astype(np.int32)
        self.ja = (upper.indices + 1).astype(np.int32)
        _call(self.solver, 11, np.ascontiguousarray(upper.data, dtype=float), self.ia, self.ja,
              maxfct=MAXFCT)
        self.free = list(range(MAXFCT, 0, -1))
        self.nnz = None
        weakref.finalize(self, _release_all, self.solver, self.ia, self.ja)

    def factor(self, data: np.ndarray):
        """solve(b) of the matrix with these upper-triangle values, factored numerically into
        a free slot; None when every slot is taken."""
        if not self.free:
            return None
        mnum, data = self.free.pop(), np.ascontiguousarray(data, dtype=float)
        _call(self.solver, 22, data, self.ia, self.ja, mnum=mnum, maxfct=MAXFCT)
        self.solver.iparm[7], self.solver.iparm[24] = 0, 2   # no refinement; parallel solves
        self.nnz = int(self.solver.iparm[17]) if self.nnz is None else self.nnz
        return _Slot(self, mnum, data)


class _Slot:
    """One factor of a :class:`Pattern`: solves by phase 33, released by phase 0 (by
    ``recycle``, or when dropped)."""

    def __init__(self, pattern: Pattern, mnum: int, data: np.ndarray):
        self.pattern, self.mnum, self.data = pattern, mnum, data
        self._done = weakref.finalize(self, _release_slot, pattern, mnum, data)

    def __call__(self, b):
        p = self.pattern
        return _call(p.solver, 33, self.data, p.ia, p.ja, b, mnum=self.mnum, maxfct=MAXFCT)

    def recycle(self) -> None:
        self._done()


def _release_slot(pattern: Pattern, mnum: int, data: np.ndarray) -> None:
    _call(pattern.solver, 0, data, pattern.ia, pattern.ja, mnum=mnum, maxfct=MAXFCT)
    pattern.free.append(mnum)


def _release_all(solver, ia, ja) -> None:
    _call(solver, -1, np.zeros(ja.size), ia, ja, maxfct=MAXFCT)


def factor(a: sp.csr_matrix, plan=None, release=None):
    """(solve, nnz of the factor) of the symmetric ``a`` (scaled CSR): through the plan's
    :class:`Pattern` when there is a plan and a free slot, else a handle of its own;
    ``release()`` (if given) is called once the plan's upper triangle is gathered, before
    the numerical factorization (to drop ``a``)."""
    if plan is not None:
        pattern = plan.memo.get("pardiso")
        if pattern is None:
            pattern = plan.memo["pardiso"] = Pattern(plan.upper_csr(a))
        if pattern.free:
            data = plan.upper_data(a)
            if release:
                release()                            # before the factor is made
            return pattern.factor(data), pattern.nnz
    return _own(a)


def _own(a: sp.csr_matrix):
    """A factor with a handle of its own (phase 12); solves go straight to phase 33
    (pypardiso's solve() would compare the matrix with its copy and convert the index arrays
    at every solve), without iterative refinement unless pivots were perturbed (iparm[7] = 0)
    and with parallel substitution (iparm[24] = 2)."""
    _locate_mkl()                                    # before the import: see there
    import pypardiso
    solver = pypardiso.PyPardisoSolver(mtype=MTYPE)
    solver.size_limit_storage = 0                 # keep a hash, not a copy, of the matrix
    upper = sp.triu(a, format="csr")
    upper.sort_indices()
    solver.factorize(upper)
    solver.iparm[7], solver.iparm[24] = 0, 2    # (the factorization phase resets them)
    solve = _substitution(solver, upper)
    weakref.finalize(solve, solver.free_memory, True)   # MKL keeps the factors until told
    return solve, int(solver.iparm[17])


def _substitution(solver, upper: sp.csr_matrix):
    """solve(b): PARDISO's phase 33 for the factored ``upper`` triangle, with its 1-based
    int32 index arrays made once (not at every solve).  The arguments follow MKL's
    pardiso(pt, maxfct, mnum, mtype, phase, n, a, ia, ja, perm, nrhs, iparm, msglvl, b, x,
    error)."""
    import ctypes
    c_int, byref = ctypes.c_int32, ctypes.byref
    p_int, p_dbl = ctypes.POINTER(c_int), ctypes.POINTER(ctypes.c_double)
    ia, ja = (upper.indptr + 1).astype(np.int32), (upper.indices + 1).astype(np.int32)
    data = np.ascontiguousarray(upper.data, dtype=float)
    const = (solver.pt.ctypes.data_as(ctypes.POINTER(solver._pt_type[0])), byref(c_int(1)),
             byref(c_int(1)), byref(c_int(solver.mtype)), byref(c_int(33)),
             byref(c_int(upper.shape[0])), data.ctypes.data_as(p_dbl), ia.ctypes.data_as(p_int),
             ja.ctypes.data_as(p_int), solver.perm.ctypes.data_as(p_int), byref(c_int(1)),
             solver.iparm.ctypes.data_as(p_int), byref(c_int(0)))

    def solve(b):
        b = np.ascontiguousarray(b, dtype=float)
        x, error = np.empty_like(b), c_int(0)
        solver._mkl_pardiso(*const, b.ctypes.data_as(p_dbl), x.ctypes.data_as(p_dbl), byref(error))
        if error.value != 0:
            raise RuntimeError(f"PARDISO's substitution failed (error {error.value})")
        return x
    solve.keep = (ia, ja, data)                      # the arrays the pointers point into
    return solve


__all__ = ["MAXFCT", "Pattern", "factor", "installed"]
