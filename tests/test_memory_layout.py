"""What a run keeps beside its factor: one read-only copy of each index array, the matrix
handed to a factorization emptied before the factor is made (and only a matrix handed over),
and the NumPy memory alive at the numerical factorization within the budget of the arrays a
run must hold.  (The peak resident memory itself is a benchmark figure: `make bench`.)"""
import tracemalloc

import numpy as np
import pytest
import scipy.sparse as sp

from hydrolab import Material
from hydrolab.fem.elements import get
from hydrolab.fem.plan import Plan
from hydrolab.mesh import rectangle
from hydrolab.problem import Dirichlet, Problem, assemble_system, rollers
from hydrolab.problem.timefunctions import step
from hydrolab.solve import linsolve
from hydrolab.solve.linsolve import Factorized
from hydrolab.solve.pattern import Symmetric, increasing, same_pattern
from hydrolab.solve.stepping import BACKWARD_EULER, Operators
from hydrolab.solve import initial_state


def _spd(n: int, seed: int) -> sp.csr_matrix:
    rng = np.random.default_rng(seed)
    m = sp.random(n, n, density=0.1, random_state=rng, format="csr")
    a = (m @ m.T + n * sp.eye(n)).tocsr()
    a.sort_indices()
    return a


@pytest.mark.parametrize("kind", ["qdldl", "pardiso"])
def test_only_a_matrix_handed_over_is_emptied_and_both_solve(kind):
    """overwrite=True gives the matrix up: it is the zero matrix of its shape afterwards (its
    0.3 GB at 10⁶ unknowns are not kept beside the factor); without it the caller's matrix
    is untouched, values and pattern."""
    if kind == "pardiso" and not linsolve.available_direct(10**9, 10**9) == "pardiso":
        pytest.skip("pypardiso is not installed")
    a = _spd(300, 1)
    b = np.random.default_rng(2).standard_normal(300)
    x = np.linalg.solve(a.toarray(), b)
    kept, before = a.copy(), a.copy()
    f = Factorized(kept, kind, plan=Symmetric(kept))
    assert (kept != before).nnz == 0 and np.array_equal(kept.data, before.data)
    given = a.copy()
    g = Factorized(given, kind, overwrite=True, plan=Symmetric(given))
    assert given.shape == a.shape and given.nnz == 0
    for solver in (f, g):          # a residual bound: cond(A) ≈ 2, so 1e-12 is 1e4 ulps
        assert np.abs(solver.solve(b) - x).max() <= 1e-12 * np.abs(x).max()


def test_the_plans_matrices_share_its_read_only_pattern():
    """Step matrices and row blocks of one plan hold no copy of its indices: they are views
    of the plan's, read-only (a method that would change the pattern in place raises
    instead of changing every matrix of the plan), and the pattern check knows them at once
    while still telling a different pattern apart."""
    m = rectangle(1.0, 1.0, 3, 2, "q4")
    plan = Plan(m.cells, m.n_nodes, 2)
    one, two = plan.csr(np.ones(plan.nnz)), plan.csr(np.arange(plan.nnz, dtype=float))
    for mat in (one, two, plan.row_block(np.ones(plan.nnz_u), "u")):
        assert np.shares_memory(mat.indices, plan.indices) and not mat.indices.flags.writeable
    assert same_pattern(one, two.indptr, two.indices)
    other = two.indices.copy()
    other[3] = other[4]
    assert not same_pattern(one, two.indptr, other)
    with pytest.raises(ValueError):
        one.indices[0] = 1


@pytest.mark.parametrize("limit", [0, 1 << 16])
def test_a_small_plan_keeps_its_maps_and_a_large_one_makes_them_anew(monkeypatch, limit):
    """Up to KEEP_MAPS_UP_TO pattern entries the blocks' slot maps and indices are made
    once and kept read-only; above it they are made at each use (nothing kept beside a
    large factor).  Either way they are the same maps, and a block placed with them is the
    block assembled by scipy from the same element matrices."""
    from hydrolab import sizes
    monkeypatch.setattr(sizes, "KEEP_MAPS_UP_TO", limit)
    m = rectangle(1.0, 1.0, 3, 2, "q9")
    plan = Plan(m.cells, m.n_nodes, 2)
    fresh = Plan(m.cells, m.n_nodes, 2)
    for test, trial in (("u", "u"), ("u", "c"), ("c", "u"), ("c", "c")):
        first, again = plan.to_full(test, trial), plan.to_full(test, trial)
        assert np.array_equal(first, fresh._full_slots(test, trial))
        assert (first is again) == (limit > 0) and (not first.flags.writeable) == (limit > 0)
        assert np.array_equal(plan._block_layout(test, trial)[1], fresh._columns(test, trial))
        # the whole pattern's indices (made in one pass) hold each block's columns at its slots
        assert np.array_equal(plan.indices[first], fresh._columns(test, trial)
                              + (plan.n_u if trial == "c" else 0))
    rng = np.random.default_rng(3)
    k = rng.standard_normal((m.n_el, 9, 9))
    direct = sp.coo_matrix((k.ravel(), (np.repeat(m.cells, 9, axis=1).ravel(),
                                        np.tile(m.cells, (1, 9)).ravel())),
                           shape=(m.n_nodes,) * 2).toarray()
    placed = plan.csr(plan.place({("c", "c"): plan.values("c", "c", k)})).toarray()
    assert np.abs(placed[plan.n_u:, plan.n_u:] - direct).max() <= 1e-13 * np.abs(direct).max()
    assert not placed[:plan.n_u].any() and not placed[:, :plan.n_u].any()


@pytest.mark.parametrize("chunk", [1, 2, 3, 5, 1 << 22])
def test_the_order_check_agrees_with_the_keys_across_its_pieces(chunk):
    """The (row, column) order test made in pieces against the int64 keys it replaces: a
    step back or a repeat at any place (a piece's border too) is seen."""
    rng = np.random.default_rng(7)
    rows = np.sort(rng.integers(0, 6, 40)).astype(np.int32)
    cols = rng.permutation(40).astype(np.int32)
    order = np.lexsort((cols, rows))
    r, c = rows[order], cols[order]
    assert increasing(r, c, chunk)
    for k in range(1, r.size):
        for bad in (c[k - 1], c[k - 1] - 1):            # a repeat, then a step back
            c2 = c.copy()
            c2[k], r2 = bad, r.copy()
            r2[k] = r[k - 1]
            keys = r2.astype(np.int64) * 100 + c2
            assert increasing(r2, c2, chunk) == bool((np.diff(keys) > 0).all()) is False


def _plate(n: int):
    p = Problem(rectangle(1e-3, 1e-3, n, n, "q4"), get("q4"), Material(),
                dirichlet=rollers("left", "right", "bottom") + (Dirichlet("c", "top", step(10.0)),))
    return assemble_system(p)


def _budget(s, ops) -> dict:
    """Bytes of the arrays a run must hold at its first factorization, by what they are
    (sizes from the plan: N pattern entries, N_u of them on the u rows; the free block's
    N_f entries and n_f rows, its upper triangle's N_t = (N_f + n_f) / 2)."""
    plan, lin = s.terms.plan, ops.linear
    big, n_u_rows = plan.nnz, plan.nnz_u
    ff = lin._plans[0].ff
    n_f, big_f = ff.shape[0], ff.indices.size
    tri = (big_f + n_f) // 2
    pairs, n_el, nen = big // 9, plan._pair_of.shape[0], plan._pair_of.shape[1]
    return {"the forms' values": sum(v.nbytes for v in s.terms.values.values()),
            "the row blocks' values (u rows once, c rows twice)": 8 * (2 * big - n_u_rows),
            "the pattern's indices, and the c rows' copy": 4 * big + 4 * (big - n_u_rows),
            "the free block's indices and its mask on the pattern": 4 * big_f + big,
            "the upper triangle's mask and mirror positions": big_f + 4 * tri,
            "the factor's input triangle and its kept CSC gathers": (8 + 4) * tri + 8 * tri,
            "the node graph": 20 * pairs + 4 * n_el * nen**2,
            "the mesh and 16 vectors of the unknowns": 8 * 3 * s.n_c + 32 * n_el + 16 * 8 * (s.n_u + s.n_c)}


def test_the_memory_alive_at_the_factorization_is_what_a_run_must_hold(monkeypatch):
    """At the numerical factorization of a 19,683-unknown Q4 plate (N = 522,729 pattern
    entries) the live NumPy memory is within 2 % of the arrays a run must hold
    (:func:`_budget`: about 52 B per pattern entry; the initial state
    makes no coupling block M when c starts at zero).  A copy of the pattern kept by mistake
    is 4 B an entry (a transpose map, the placement), the step matrix kept beside its
    factor 12 B: each fails it."""
    import qdldl
    captured, real = {}, qdldl.Solver

    def measured(*args, **kwargs):               # the factorization, its input made
        captured.setdefault("live", tracemalloc.get_traced_memory()[0])
        return real(*args, **kwargs)
    monkeypatch.setattr(qdldl, "Solver", measured)
    tracemalloc.start()
    try:
        s = _plate(80)
        ops = Operators(s, "qdldl")
        past = [(0.0, initial_state(s).y)]
        BACKWARD_EULER.step(ops, past, 10.0, 1)
    finally:
        tracemalloc.stop()
    budget = _budget(s, ops)
    assert s.terms.plan.nnz == 522_729
    assert captured["live"] <= 1.02 * sum(budget.values()), (captured["live"], budget)
