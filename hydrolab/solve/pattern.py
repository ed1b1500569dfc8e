"""Sparsity plans: what every step matrix of one run shares, worked out once.

A run factors one step matrix per step size, and all of them have one sparsity pattern (the
union of the patterns of K_s, M, X and K_c).  Slicing out the free block, condensing the
ties, transposing (for the symmetry check) and taking the upper triangle (for an LDLᵀ)
depend on the pattern alone: each is an index array made for the first matrix, and for every
later one a gather (a sum, where ties merge entries) of its ``data``.
"""
from __future__ import annotations

import numpy as np
import scipy.sparse as sp


def _rows_of(a: sp.csr_matrix) -> np.ndarray:
    """The row of every stored entry of a CSR matrix, (nnz,)."""
    return np.repeat(np.arange(a.shape[0]), np.diff(a.indptr))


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
        keys = rows[src] * shape[1] + cols[src]
        slots, where = np.unique(keys, return_inverse=True)
        self.shape = shape
        self.indptr = np.concatenate([[0], np.cumsum(np.bincount(slots // shape[1],
                                                                 minlength=shape[0]))])
        self.indices = slots % shape[1]
        if slots.size == src.size:                       # a permutation: a plain gather
            self.gather = np.empty_like(src)
            self.gather[where] = src
            self.sum = None
        else:                                            # ties: slot = Σ of its entries
            self.gather = None
            self.sum = sp.csr_matrix((np.ones(src.size), (where, src)),
                                     shape=(slots.size, rows.size))

    def __call__(self, data: np.ndarray) -> sp.csr_matrix:
        values = data[self.gather] if self.sum is None else self.sum @ data
        out = sp.csr_matrix((values, self.indices.copy(), self.indptr.copy()), shape=self.shape)
        out.has_sorted_indices = True
        return out


class Symmetric:
    """For a square CSR pattern: the position of each entry's transpose (None if the pattern
    is not symmetric) and the upper triangle in CSC order; ``memo`` keeps what a solver
    learns once per pattern (the size of qdldl's factor)."""

    def __init__(self, a: sp.csr_matrix):
        n = a.shape[0]
        r, c = _rows_of(a), a.indices
        self.indptr, self.indices = a.indptr.copy(), a.indices.copy()
        order = np.argsort(r * n + c, kind="stable")
        keys = (r * n + c)[order]
        at = np.searchsorted(keys, c * n + r)
        found = (at < keys.size) & (keys[np.minimum(at, keys.size - 1)] == c * n + r)
        self.transpose = order[at] if found.all() else None
        up = np.flatnonzero(r <= c)
        up = up[np.lexsort((r[up], c[up]))]              # by column, then row: CSC
        self.upper = up
        self.upper_indices = r[up]
        self.upper_indptr = np.concatenate([[0], np.cumsum(np.bincount(c[up], minlength=n))])
        self.n = n
        self.memo: dict = {}

    def matches(self, a: sp.csr_matrix) -> bool:
        return same_pattern(a, self.indptr, self.indices)

    def asymmetry(self, a: sp.csr_matrix) -> float | None:
        """max |A − Aᵀ| / max |A| in one gather, or None if the pattern is not symmetric."""
        if self.transpose is None:
            return None
        big = np.abs(a.data).max(initial=0.0)
        return float(np.abs(a.data - a.data[self.transpose]).max() / big) if big > 0 else 0.0

    def upper_csr(self, a: sp.csr_matrix) -> sp.csr_matrix:
        """The upper triangle of ``a`` (diagonal included) as CSR, sorted indices (the rows
        and columns gathered once per pattern)."""
        if "upper_csr" not in self.memo:
            r = np.repeat(np.arange(self.n), np.diff(self.indptr))
            keep = np.flatnonzero(r <= self.indices)
            keep = keep[np.lexsort((self.indices[keep], r[keep]))]
            indptr = np.concatenate([[0], np.cumsum(np.bincount(r[keep], minlength=self.n))])
            self.memo["upper_csr"] = (keep, self.indices[keep], indptr)
        keep, indices, indptr = self.memo["upper_csr"]
        out = sp.csr_matrix((a.data[keep], indices, indptr), shape=a.shape)
        out.has_sorted_indices = True
        return out

    def upper_csc(self, a: sp.csr_matrix) -> sp.csc_matrix:
        """The upper triangle of ``a`` (diagonal included) as CSC, sorted indices."""
        out = sp.csc_matrix((a.data[self.upper], self.upper_indices.copy(),
                             self.upper_indptr.copy()), shape=a.shape)
        out.has_sorted_indices = True
        return out


__all__ = ["Block", "Symmetric", "same_pattern"]
