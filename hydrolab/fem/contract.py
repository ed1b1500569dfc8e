"""Tensor contractions over all cells at once with their order planned once.

``np.einsum(..., optimize=True)`` searches for a good pairwise order at every call, which
costs more than the contraction on a small mesh; :func:`contract` plans it once per
(subscripts, operand shapes) and reuses that plan, so the arithmetic (and every bit of the
result) is that of ``optimize=True``.
"""
from __future__ import annotations

from functools import lru_cache

import numpy as np


@lru_cache(maxsize=512)
def _path(subscripts: str, shapes: tuple) -> list:
    """The greedy contraction order of ``subscripts`` on operands of ``shapes``."""
    dummies = [np.broadcast_to(np.zeros(()), shape) for shape in shapes]   # shapes only
    return np.einsum_path(subscripts, *dummies, optimize="greedy")[0]


def contract(subscripts: str, *operands: np.ndarray) -> np.ndarray:
    """``np.einsum(subscripts, *operands, optimize=True)`` with its order planned once.

    >>> a, b = np.ones((3, 2, 4)), np.ones((3, 4, 5))
    >>> contract("eij,ejk->eik", a, b).shape
    (3, 2, 5)
    """
    shapes = tuple(np.shape(op) for op in operands)
    return np.einsum(subscripts, *operands, optimize=_path(subscripts, shapes))


__all__ = ["contract"]
