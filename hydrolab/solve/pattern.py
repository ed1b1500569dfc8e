"""Sparsity plans: what every step matrix of one run shares, worked out once.

A run factors one step matrix per step size, and all of them have one sparsity pattern (the
union of the patterns of K_s, M, X and K_c).  Slicing out the free block, condensing the
ties, transposing (for the symmetry check) and taking the upper triangle (for an LDLᵀ)
depend on the pattern alone: each is an index array made for the first matrix, and for every
later one a gather (a sum, where ties merge entries) of its ``data``.  The gathers use
``ndarray.take``: with int32 positions (:func:`index_type`) it reads twice as fast as
indexing, which first converts the positions to int64.
"""
from __future__ import annotations

from functools import cached_property

import numpy as np
import scipy.sparse as sp


def _rows_of(a: sp.csr_matrix) -> np.ndarray:
    """The row of every stored entry of a CSR matrix, (nnz,)."""
    return np.repeat(np.arange(a.shape[0], dtype=index_type(a.shape[0])), np.diff(a.indptr))


def index_type(n: int):
    """int32 for positions below 2³¹ (half the memory of int64: at 10⁶ unknowns a gather
    over the step matrix's 2.7·10⁷ entries is 0.1 GB in int32), else int64."""
    return np.int32 if n < 2**31 - 1 else np.int64


def small(positions: np.ndarray, n: int) -> np.ndarray:
    """``positions`` (indices below ``n``) in :func:`index_type` (n)."""
    return positions.astype(index_type(n), copy=False)


def same_pattern(a: sp.csr_matrix, indptr: np.ndarray, indices: np.ndarray) -> bool:
    """Whether CSR ``a`` stores exactly the entries (indptr, indices)."""
    if _same_memory(a.indptr, indptr) and _same_memory(a.indices, indices):
        return True                                      # one read-only pattern, shared
    return (a.indptr.size == indptr.size and a.indices.size == indices.size
            and np.array_equal(a.indptr, indptr) and np.array_equal(a.indices, indices))


def _read_only(a: np.ndarray) -> np.ndarray:
    """A read-only view of ``a`` (index arrays shared by matrices of one pattern)."""
    view = a.view()
    view.flags.writeable = False
    return view


def _same_memory(a: np.ndarray, b: np.ndarray) -> bool:
    """Whether ``a`` and ``b`` are read-only views of one array's memory, of one size."""
    return (not a.flags.writeable and not b.flags.writeable and a.size == b.size
            and a.dtype == b.dtype and a.__array_interface__["data"] == b.__array_interface__["data"])


def pick(values: np.ndarray, where: np.ndarray) -> np.ndarray:
    """``values`` at ``where``: a mask (in order) or positions."""
    return values[where] if where.dtype == bool else values.take(where)


def kept(a: np.ndarray) -> np.ndarray:
    """``a`` itself if it is read-only (a pattern shared by construction), else a copy."""
    return a if not a.flags.writeable else a.copy()


def increasing(rows: np.ndarray, cols: np.ndarray, chunk: int = 1 << 22) -> bool:
    """Whether the entries (rows[k], cols[k]) are in strictly increasing (row, column)
    order, in pieces of ``chunk`` entries (no int64 key of every entry at once: at 10⁶
    unknowns such a key and its difference were 0.4 GB)."""
    for lo in range(0, max(rows.size - 1, 0), chunk):
        hi = min(lo + chunk + 1, rows.size)
        dr, dc = np.diff(rows[lo:hi]), np.diff(cols[lo:hi])
        if not ((dr > 0) | ((dr == 0) & (dc > 0))).all():
            return False
    return True


class Block:
    """The block of a CSR pattern whose rows map to ``rows`` ≥ 0 and columns to ``cols`` ≥ 0
    (the entries' new row and column, −1 for an entry left out), as a CSR matrix (n_r, n_c)
    with sorted indices; entries that land on one place are summed."""

    def __init__(self, rows: np.ndarray, cols: np.ndarray, shape: tuple[int, int]):
        inside = (rows >= 0) & (cols >= 0)
        src = np.flatnonzero(inside)
        r, c = rows.take(src), cols.take(src)
        self.shape = shape
        if increasing(r, c):                             # already in order, each once
            slots, where = None, None
        else:
            slots, where = np.unique(r.astype(np.int64) * shape[1] + c, return_inverse=True)
            r, c = np.divmod(slots, shape[1])
        self.indptr = small(np.concatenate([[0], np.cumsum(np.bincount(r, minlength=shape[0]))]),
                            r.size + 1)
        self.indices = small(c, max(shape[1], 1))
        # in order: the entries inside, by a mask (a byte an entry, against 4 for int32
        # positions: at 10⁶ unknowns 0.08 GB less beside the factor, for 2.5 ms more a gather
        # at 10⁵) when they are more than a quarter of the pattern, else by their positions
        mask = slots is None and 4 * src.size > rows.size
        self.inside, self.gather, self.sum = (inside if mask else None), None, None
        if slots is None and not mask:
            self.gather = small(src, rows.size)
        elif slots is not None and slots.size == src.size:   # a permutation
            self.gather = np.empty(src.size, dtype=index_type(rows.size))
            self.gather[where] = src
        elif slots is not None:                              # ties: slot = Σ of its entries
            self.sum = sp.csr_matrix((np.ones(src.size), (where, src)),
                                     shape=(slots.size, rows.size))

    def __call__(self, data: np.ndarray, shared: bool = False) -> sp.csr_matrix:
        """The block of the pattern's values ``data`` (nnz,); ``shared``: its index arrays
        are the block's own, read-only (a matrix factored and dropped needs no copy of them:
        at 10⁶ unknowns 0.1 GB), else copies."""
        values = (data[self.inside] if self.inside is not None
                  else data.take(self.gather) if self.gather is not None else self.sum @ data)
        indices, indptr = ((_read_only(self.indices), _read_only(self.indptr)) if shared
                           else (self.indices.copy(), self.indptr.copy()))
        out = sp.csr_matrix((values, indices, indptr), shape=self.shape)
        out.has_sorted_indices = True
        return out


def _transposed(a: sp.csr_matrix, key: np.ndarray | None, in_order: bool) -> np.ndarray | None:
    """The position of each entry's transpose in ``a``'s CSR data (None if the pattern is not
    symmetric).  Rows in order: the CSC form of the entries' own positions, whose layout is
    the CSR one exactly when the pattern is symmetric (one O(nnz) conversion); else by a
    search among the sorted keys (``key``: row · n + column of each entry)."""
    n, nnz = a.shape[0], a.indices.size
    if in_order:
        t = sp.csr_matrix((np.arange(nnz, dtype=index_type(nnz)), a.indices, a.indptr),
                          shape=a.shape).tocsc()
        same = np.array_equal(t.indptr, a.indptr) and np.array_equal(t.indices, a.indices)
        return t.data if same else None
    key_t = a.indices.astype(np.int64) * n + key // n   # (column, row) of each entry
    order = np.argsort(key, kind="stable")
    keys = key[order]
    at = np.searchsorted(keys, key_t)
    found = (at < keys.size) & (keys[np.minimum(at, keys.size - 1)] == key_t)
    return small(order[at], key.size) if found.all() else None


class Symmetric:
    """For a square CSR pattern: the upper triangle's entries (``upper_keep``, diagonal
    included, in CSR order: a mask when the rows are sorted, else positions), the position of each one's mirror image (``mirror``; None if
    the pattern is not symmetric: the symmetry check's one gather) and the upper triangle in
    CSC order; ``memo`` keeps what a solver learns once per pattern (the size of qdldl's
    factor)."""

    def __init__(self, a: sp.csr_matrix):
        self.shape, self.n = a.shape, a.shape[0]
        r, c = _rows_of(a), a.indices
        self.indptr, self.indices = kept(a.indptr), kept(a.indices)
        self.sorted_rows = increasing(r, c)
        if self.sorted_rows:                             # already by row, then column
            self.upper_keep = r <= c                     # (a mask: a byte an entry)
        else:
            keep = np.flatnonzero(r <= c)
            self.upper_keep = small(keep[np.lexsort((c[keep], r[keep]))], r.size)
        transpose = self.transpose                       # (half of it is kept)
        self.mirror = None if transpose is None else pick(transpose, self.upper_keep)
        self.memo: dict = {}

    @property
    def transpose(self) -> np.ndarray | None:
        """The position of each entry's transpose (None if the pattern is not symmetric),
        made at each call (only its upper half, ``mirror``, is kept)."""
        key = None if self.sorted_rows else _rows_of(self).astype(np.int64) * self.n + self.indices
        return _transposed(self, key, self.sorted_rows)

    @cached_property
    def _upper_csc(self) -> tuple:
        """(gather, indices, indptr) of the upper triangle in CSC order (made when a qdldl
        factorization first asks: PARDISO reads the CSR one)."""
        r, c = _rows_of(self), self.indices
        if self.mirror is not None and self.sorted_rows:
            # column j of the upper triangle is row j's lower part transposed, in order: the
            # lower entries by position, each read at its transpose (no sort)
            low = np.flatnonzero(r >= c)
            up = small(self.transpose.take(low), r.size)
            rows, per = c.take(low), r.take(low)
        else:
            up = np.flatnonzero(r <= c)
            up = small(up[np.lexsort((r[up], c[up]))], r.size)   # by column, then row: CSC
            rows, per = r[up], c[up]
        indptr = np.concatenate([[0], np.cumsum(np.bincount(per, minlength=self.n))])
        return up, rows, small(indptr, up.size + 1)

    def matches(self, a: sp.csr_matrix) -> bool:
        return same_pattern(a, self.indptr, self.indices)

    def asymmetry(self, a: sp.csr_matrix) -> float | None:
        """max |A − Aᵀ| / max |A| in two gathers, or None if the pattern is not symmetric."""
        if self.mirror is None:
            return None
        big = np.abs(a.data).max(initial=0.0)
        gap = np.abs(pick(a.data, self.upper_keep) - a.data.take(self.mirror)).max(initial=0.0)
        return float(gap / big) if big > 0 else 0.0

    def upper_data(self, a: sp.csr_matrix) -> np.ndarray:
        """The values of :meth:`upper_csr` (one gather: what a factor of the pattern, whose
        analysis holds the indices, needs)."""
        return pick(a.data, self.upper_keep)

    def upper_csr(self, a: sp.csr_matrix) -> sp.csr_matrix:
        """The upper triangle of ``a`` (diagonal included) as CSR, sorted indices (the
        positions gathered once per pattern; the indices made at each call)."""
        keep = self.upper_keep
        rows = pick(_rows_of(self), keep)
        indptr = small(np.concatenate([[0], np.cumsum(np.bincount(rows, minlength=self.n))]),
                       rows.size + 1)
        out = sp.csr_matrix((pick(a.data, keep), pick(self.indices, keep), indptr), shape=a.shape)
        out.has_sorted_indices = True
        return out

    def upper_csc(self, a: sp.csr_matrix) -> sp.csc_matrix:
        """The upper triangle of ``a`` (diagonal included) as CSC, sorted indices."""
        up, indices, indptr = self._upper_csc
        out = sp.csc_matrix((a.data.take(up), indices.copy(), indptr.copy()), shape=a.shape)
        out.has_sorted_indices = True
        return out


__all__ = ["Block", "Symmetric", "index_type", "same_pattern", "small"]
