"""Tied dofs: groups of unknowns that share one value (a rigid plate's normal displacement),
condensed by the map y_free = T z (see :mod:`hydrolab.solve.dirichlet`)."""
from __future__ import annotations

import numpy as np
import scipy.sparse as sp
from ..errors import InputError


def tie_matrix(free: np.ndarray, ties) -> sp.csr_matrix | None:
    """T (n_free × n_kept): 1 at (i, the column of i's group's first dof), identity on the
    untied free dofs; None without ties.  Tied dofs must be free and in one group each."""
    ties = [np.unique(np.asarray(t, dtype=int)) for t in ties if len(t) > 1]
    if not ties:
        return None
    target = np.arange(free.size)
    position = np.searchsorted(free, np.concatenate(ties))
    if np.any(position >= free.size) or np.any(free[np.minimum(position, free.size - 1)]
                                               != np.concatenate(ties)):
        raise InputError("ties: a tied dof is prescribed; allowed: tied dofs that are free")
    start = 0
    for group in ties:
        target[position[start:start + group.size]] = position[start]
        start += group.size
    kept, column = np.unique(target, return_inverse=True)
    return sp.csr_matrix((np.ones(free.size), (np.arange(free.size), column)),
                         shape=(free.size, kept.size))


def kept_positions(tie: sp.csr_matrix) -> np.ndarray:
    """Positions among the free dofs of the kept (first-of-group and untied) dofs: the first
    row of each column of T (one entry per row, the group's first dof being its smallest)."""
    return np.unique(tie.tocsr().indices, return_index=True)[1]


__all__ = ["kept_positions", "tie_matrix"]
