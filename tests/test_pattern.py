"""The sparsity plans against scipy's own slicing, products, transposes and triangles: the
gathers made once per pattern must give, for any data on that pattern, the matrices scipy
computes from scratch."""
import numpy as np
import pytest
import scipy.sparse as sp

from hydrolab.fem.ties import tie_matrix
from hydrolab.solve.linsolve import asymmetry
from hydrolab.solve.pattern import Block, Symmetric
from hydrolab.solve.dirichlet import DirichletSolver


def _matrix(n: int, seed: int, symmetric: bool = True) -> sp.csr_matrix:
    rng = np.random.default_rng(seed)
    a = sp.random(n, n, density=0.15, random_state=rng, format="csr") + sp.eye(n)
    return (a + a.T).tocsr() if symmetric else a.tocsr()


@pytest.mark.parametrize("ties", [(), ([1, 4, 7],), ([0, 2], [5, 8, 9])])
def test_the_reduction_gives_scipys_free_block_and_its_ties_for_any_data(ties):
    n, fixed = 12, np.array([3, 6, 11])
    solver = DirichletSolver(n, fixed, "qdldl", ties=ties)
    free, tie = solver.free, tie_matrix(solver.free, ties)
    a = _matrix(n, 0)
    reduction = solver._reduction(a)
    rng = np.random.default_rng(1)
    for _ in range(3):                               # new values on the same pattern
        a.data = rng.standard_normal(a.nnz)
        rows = rng.uniform(0.5, 2.0, n)
        ra = sp.diags(rows) @ a
        want_ff = ra[free][:, free]
        want_fd = ra[free][:, fixed]
        if tie is not None:
            want_ff, want_fd = tie.T @ want_ff @ tie, tie.T @ want_fd
        got_ff, got_fd = reduction(a, rows)
        assert got_ff.has_sorted_indices and got_ff.shape == want_ff.shape
        bound = 8 * np.finfo(float).eps * abs(ra).max() * len(free)     # sums of ≤ n terms
        assert abs(got_ff - want_ff).max() <= bound
        assert abs(got_fd - want_fd).max() <= bound
    assert solver._reduction(a) is reduction                 # one plan per pattern


def test_a_block_that_merges_entries_sums_them():
    rows, cols = np.array([0, 0, 1, -1]), np.array([1, 1, 0, 0])   # two entries on (0, 1)
    block = Block(rows, cols, (2, 2))
    got = block(np.array([1.0, 2.0, 4.0, 8.0])).toarray()
    assert np.array_equal(got, [[0.0, 3.0], [4.0, 0.0]])


@pytest.mark.parametrize("symmetric", [True, False])
def test_the_symmetric_plan_matches_scipys_transpose_and_upper_triangle(symmetric):
    a = _matrix(30, 2, symmetric)
    plan = Symmetric(a)
    a.data = np.random.default_rng(3).standard_normal(a.nnz)        # not symmetric in value
    gap = plan.asymmetry(a)
    if plan.transpose is None:
        assert not symmetric and gap is None                   # the general check serves
    else:
        assert gap == asymmetry(a)
    up = plan.upper_csc(a)
    assert up.has_sorted_indices
    assert (up != sp.triu(a, format="csc")).nnz == 0


@pytest.mark.parametrize("sorted_rows", [True, False])
def test_the_transpose_positions_found_by_either_path(sorted_rows):
    """Each entry's transpose position, by the CSC conversion (rows in order) or the key
    search (rows out of order), against a brute-force map; a pattern that is not symmetric
    has none."""
    rng = np.random.default_rng(3)
    m = sp.random(40, 40, density=0.15, random_state=4, format="csr")
    a = (m + m.T + sp.eye(40)).tocsr()
    a.sort_indices()
    if not sorted_rows:                            # the same matrix, each row reversed
        for i in range(40):
            lo, hi = a.indptr[i], a.indptr[i + 1]
            a.indices[lo:hi], a.data[lo:hi] = a.indices[lo:hi][::-1].copy(), a.data[lo:hi][::-1].copy()
        a.has_sorted_indices = False
    plan = Symmetric(a)
    rows = np.repeat(np.arange(40), np.diff(a.indptr))
    where = {(r, c): k for k, (r, c) in enumerate(zip(rows, a.indices))}
    want = np.array([where[c, r] for r, c in zip(rows, a.indices)])
    assert np.array_equal(plan.transpose, want)
    a.data[:] = rng.standard_normal(a.nnz)
    gap = plan.asymmetry(a)                             # from the upper half's mirrors
    csr = plan.upper_csr(a)                  # PARDISO's triangle, by row, and its values
    assert csr.has_sorted_indices and np.array_equal(csr.toarray(), np.triu(a.toarray()))
    assert np.array_equal(plan.upper_data(a), csr.data)
    up = plan.upper_csc(a)              # by the transposes (rows in order) or by a sort
    assert np.array_equal(up.toarray(), np.triu(a.toarray()))
    resorted = up.copy()
    resorted.has_sorted_indices = False
    resorted.sort_indices()                     # each column's rows really in order
    assert np.array_equal(resorted.indices, up.indices)
    assert gap == asymmetry(a) > 0.1                    # (scipy's a - a.T sorts a's rows)
    lower = sp.tril(a, format="csr")
    lower.sort_indices()
    assert Symmetric(lower).transpose is None
