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
    nen = cells.shape[1]
    rows = np.repeat(cells, nen, axis=1).ravel()
    cols = np.tile(cells, (1, nen)).ravel()
    return sp.coo_matrix((element_matrices.ravel(), (rows, cols)), shape=(n_dofs, n_dofs)).tocsr()


def lump(matrix: sp.spmatrix) -> sp.csr_matrix:
    """Row-sum lumping: diag(Σ_j A_ij), the lumped capacity."""
    return sp.diags(np.asarray(matrix.sum(axis=1)).ravel()).tocsr()
