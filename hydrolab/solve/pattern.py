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
    return (a.indptr.size == indptr.size and a.indices.size == indices.size
            and np.array_equal(a.indptr, indptr) and np.array_equal(a.indices, indices))


class Block:
    """The block of a CSR pattern whose rows map to ``rows`` ≥ 0 and columns to ``cols`` ≥ 0
    (the entries' new row and column, −1 for an entry left out), as a CSR matrix (n_r, n_c)
    with sorted indices; entries that land on one place are summed."""

    def __init__(self, rows: np.ndarray, cols: np.ndarray, shape: tuple[int, int]):
        src = np.flatnonzero((rows >= 0) & (cols >= 0))
        r, c = rows.take(src), cols.take(src)
        keys = r.astype(np.int64) * shape[1] + c
        self.shape = shape
        if keys.size < 2 or (np.diff(keys) > 0).all():   # already in order, each once
            slots, where = None, None
        else:
            slots, where = np.unique(keys, return_inverse=True)
            r, c = np.divmod(slots, shape[1])
        self.indptr = small(np.concatenate([[0], np.cumsum(np.bincount(r, minlength=shape[0]))]),
                            r.size + 1)
        self.indices = small(c, max(shape[1], 1))
        if slots is None:                                # in order: a plain gather
            self.gather, self.sum = small(src, rows.size), None
        elif slots.size == src.size:                     # a permutation
            self.gather = np.empty(src.size, dtype=index_type(rows.size))
            self.gather[where] = src
            self.sum = None
        else:                                            # ties: slot = Σ of its entries
            self.gather = None
            self.sum = sp.csr_matrix((np.ones(src.size), (where, src)),
                                     shape=(slots.size, rows.size))

    def __call__(self, data: np.ndarray) -> sp.csr_matrix:
        values = data.take(self.gather) if self.sum is None else self.sum @ data
        out = sp.csr_matrix((values, self.indices.copy(), self.indptr.copy()), shape=self.shape)
        out.has_sorted_indices = True
        return out


def _transposed(a: sp.csr_matrix, key: np.ndarray, in_order: bool) -> np.ndarray | None:
    """The position of each entry's transpose in ``a``'s CSR data (None if the pattern is not
    symmetric).  Rows in order: the CSC form of the entries' own positions, whose layout is
    the CSR one exactly when the pattern is symmetric (one O(nnz) conversion); else by a
    search among the sorted keys (``key``: row · n + column of each entry)."""
    n = a.shape[0]
    if in_order:
        t = sp.csr_matrix((np.arange(1, key.size + 1), a.indices, a.indptr), shape=a.shape).tocsc()
        same = np.array_equal(t.indptr, a.indptr) and np.array_equal(t.indices, a.indices)
        return small(t.data - 1, key.size) if same else None
    key_t = a.indices.astype(np.int64) * n + key // n   # (column, row) of each entry
    order = np.argsort(key, kind="stable")
    keys = key[order]
    at = np.searchsorted(keys, key_t)
    found = (at < keys.size) & (keys[np.minimum(at, keys.size - 1)] == key_t)
    return small(order[at], key.size) if found.all() else None


class Symmetric:
    """For a square CSR pattern: the position of each entry's transpose (None if the pattern
    is not symmetric) and the upper triangle in CSC order; ``memo`` keeps what a solver
    learns once per pattern (the size of qdldl's factor)."""

    def __init__(self, a: sp.csr_matrix):
        n = a.shape[0]
        self.shape = a.shape
        r, c = _rows_of(a), a.indices
        self.indptr, self.indices = a.indptr.copy(), a.indices.copy()
        key = r.astype(np.int64) * n + c                 # (row, column) in one int64
        in_order = key.size < 2 or bool((np.diff(key) > 0).all())     # sorted CSR rows
        self.transpose = _transposed(a, key, in_order)
        self.sorted_rows = in_order
        self.n = n
        self.memo: dict = {}

    @cached_property
    def _upper_csc(self) -> tuple:
        """(gather, indices, indptr) of the upper triangle in CSC order (made when a qdldl
        factorization first asks: PARDISO reads the CSR one)."""
        r, c = _rows_of(self), self.indices
        if self.transpose is not None and self.sorted_rows:
            # column j of the upper triangle is row j's lower part transposed, in order
            low = np.flatnonzero(c <= r)
            up, rows, per = self.transpose.take(low), c.take(low), r.take(low)
        else:
            up = np.flatnonzero(r <= c)
            up = small(up[np.lexsort((r[up], c[up]))], r.size)   # by column, then row: CSC
            rows, per = r[up], c[up]
        indptr = np.concatenate([[0], np.cumsum(np.bincount(per, minlength=self.n))])
        return up, rows, small(indptr, up.size + 1)

    def matches(self, a: sp.csr_matrix) -> bool:
        return same_pattern(a, self.indptr, self.indices)

    def asymmetry(self, a: sp.csr_matrix) -> float | None:
        """max |A − Aᵀ| / max |A| in one gather, or None if the pattern is not symmetric."""
        if self.transpose is None:
            return None
        big = np.abs(a.data).max(initial=0.0)
        return float(np.abs(a.data - a.data.take(self.transpose)).max() / big) if big > 0 else 0.0

    def upper_csr(self, a: sp.csr_matrix) -> sp.csr_matrix:
        """The upper triangle of ``a`` (diagonal included) as CSR, sorted indices (the rows
        and columns gathered once per pattern)."""
        if "upper_csr" not in self.memo:
            r = _rows_of(self)
            keep = np.flatnonzero(r <= self.indices)
            if self.sorted_rows:                         # already by row, then column
                keep = small(keep, r.size)
            else:
                keep = small(keep[np.lexsort((self.indices[keep], r[keep]))], r.size)
            indptr = np.concatenate([[0], np.cumsum(np.bincount(r[keep], minlength=self.n))])
            self.memo["upper_csr"] = (keep, self.indices[keep], small(indptr, keep.size + 1))
        keep, indices, indptr = self.memo["upper_csr"]
        out = sp.csr_matrix((a.data.take(keep), indices, indptr), shape=a.shape)
        out.has_sorted_indices = True
        return out

    def upper_csc(self, a: sp.csr_matrix) -> sp.csc_matrix:
        """The upper triangle of ``a`` (diagonal included) as CSC, sorted indices."""
        up, indices, indptr = self._upper_csc
        out = sp.csc_matrix((a.data.take(up), indices.copy(), indptr.copy()), shape=a.shape)
        out.has_sorted_indices = True
        return out


__all__ = ["Block", "Symmetric", "index_type", "same_pattern", "small"]
