"""Global matrices from stacks of element matrices: one COO -> CSR per block, no loop over elements."""
from __future__ import annotations

import numpy as np
import scipy.sparse as sp


def assemble(cells: np.ndarray, element_matrices: np.ndarray, n_dofs: int) -> sp.csr_matrix:
    """Sum element matrices (n_el, nen, nen) into an (n_dofs, n_dofs) CSR matrix.

    ``cells`` (n_el, nen) maps each element's local dofs to global dofs.

    >>> k = np.array([[[1.0, -1.0], [-1.0, 1.0]]] * 2)
    >>> assemble(np.array([[0, 1], [1, 2]]), k, 3).toarray().tolist()
    [[1.0, -1.0, 0.0], [-1.0, 2.0, -1.0], [0.0, -1.0, 1.0]]
    """
    return assemble_rect(cells, cells, element_matrices, (n_dofs, n_dofs))


def assemble_rect(row_dofs: np.ndarray, col_dofs: np.ndarray, element_matrices: np.ndarray,
                  shape: tuple[int, int]) -> sp.csr_matrix:
    """Sum rectangular element matrices (n_el, r, s) with row map (n_el, r) and column map
    (n_el, s) into a CSR matrix of ``shape``."""
    r, s = row_dofs.shape[1], col_dofs.shape[1]
    rows = np.repeat(row_dofs, s, axis=1).ravel()
    cols = np.tile(col_dofs, (1, r)).ravel()
    return sp.coo_matrix((element_matrices.ravel(), (rows, cols)), shape=shape).tocsr()
