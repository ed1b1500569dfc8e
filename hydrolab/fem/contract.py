"""Tensor contractions over all cells at once with their order planned once.

``np.einsum(..., optimize=True)`` searches for a good pairwise order at every call, and even
with a given order it parses the subscripts again (about 60 µs a call): more than the
contraction itself on a small mesh.  :func:`contract` decides once per (subscripts, operand
shapes): a contraction of few terms is done in one pass of ``np.einsum`` (no intermediate,
no planning), a larger one in numpy's greedy pairwise order, planned once and reused.
"""
from __future__ import annotations

from functools import lru_cache
from math import prod

import numpy as np

ONE_PASS_UP_TO = 8192     # terms Π over all indices: one pass costs ~7 ns a term


@lru_cache(maxsize=512)
def _path(subscripts: str, shapes: tuple) -> list | bool:
    """The greedy contraction order of ``subscripts`` on operands of ``shapes``, or False
    for one pass (at most ONE_PASS_UP_TO terms: the product of every index's extent)."""
    extent = {}
    for letters, shape in zip(subscripts.split("->")[0].split(","), shapes):
        extent.update(zip(letters, shape))
    if prod(extent.values()) <= ONE_PASS_UP_TO:
        return False
    dummies = [np.broadcast_to(np.zeros(()), shape) for shape in shapes]   # shapes only
    return np.einsum_path(subscripts, *dummies, optimize="greedy")[0]


def contract(subscripts: str, *operands: np.ndarray) -> np.ndarray:
    """``np.einsum(subscripts, *operands)``: in one pass when it has few terms, else in the
    greedy pairwise order of ``optimize=True``, planned once (the same result to round-off;
    ``subscripts`` explicit, with "->", and no ellipsis).

    >>> a, b = np.ones((3, 2, 4)), np.ones((3, 4, 5))
    >>> contract("eij,ejk->eik", a, b).shape
    (3, 2, 5)
    """
    shapes = tuple(np.shape(op) for op in operands)
    return np.einsum(subscripts, *operands, optimize=_path(subscripts, shapes))


__all__ = ["ONE_PASS_UP_TO", "contract"]
