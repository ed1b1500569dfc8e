"""The solvers agree; the scaled step matrix is symmetric (definite or quasi-definite)."""
import numpy as np
import pytest
import scipy.sparse as sp

from hydrolab import Material
from hydrolab.problem import Dirichlet
from hydrolab.fem.elements import get
from hydrolab.solve.linsolve import Factorized
from hydrolab.mesh import rectangle
from hydrolab.problem import Problem, rollers
from hydrolab.solve import integrate

L = 1e-3


def plate(convention):
    return Problem(rectangle(2 * L, L, 12, 6, "q9"), get("q9"), Material(convention=convention),
                        dirichlet=rollers("left", "bottom") + (Dirichlet("c", "top", 10.0),))


@pytest.mark.parametrize("convention", ["swelling", "printed"])
@pytest.mark.parametrize("scheme", ["backward-euler", "bdf2"])
def test_all_solvers_give_the_same_states(convention, scheme):
    times = np.geomspace(1.0, 2e3, 8)
    times = np.concatenate([[0.0], times])
    runs = {k: [s for _, s in integrate(plate(convention), times, scheme, solver=k)]
            for k in ("dense", "pardiso", "qdldl", "superlu", "lu", "krylov")}
    ref = runs["lu"]
    for kind, states in runs.items():
        tol = 1e-7 if kind == "krylov" else 1e-10           # MINRES stops at 1e-12 residual
        for a, b in zip(states, ref):
            assert np.max(np.abs(a.c - b.c)) <= tol * np.abs(b.c).max()
            assert np.max(np.abs(a.u - b.u)) <= tol * np.abs(b.u).max()


@pytest.mark.parametrize("convention, negative", [("printed", 0), ("swelling", None)])
def test_scaled_step_matrix_is_symmetric_and_of_the_expected_inertia(convention, negative):
    from hydrolab.problem import assemble_system
    from hydrolab.solve.stepping import Operators
    s = assemble_system(plate(convention))
    ops = Operators(s)
    dt = 10.0
    a = sp.vstack([ops.equilibrium, ops.capacity + dt * ops.diffusion]).tocsr()
    a = (sp.diags(ops.rows()) @ a).toarray()
    free = np.setdiff1d(np.arange(a.shape[0]), s.fixed())
    a = a[np.ix_(free, free)]
    assert np.abs(a - a.T).max() <= 1e-12 * np.abs(a).max()
    ev = np.linalg.eigvalsh(a)
    n_c_free = int(np.sum(free >= s.n_u))
    if negative == 0:
        assert np.all(ev > 0)                         # "printed": positive definite
    else:
        assert np.sum(ev < 0) == n_c_free              # quasi-definite: one sign per block


def test_unknown_solver_is_refused():
    with pytest.raises(ValueError, match="^solver = 'cholmod' is out of range"):
        Factorized(sp.eye(3).tocsc(), "cholmod")


def unsymmetric():
    """A well-conditioned matrix whose upper triangle alone describes another matrix."""
    a = sp.diags([[1.0] * 5, [4.0] * 6, [-2.0] * 5], [-1, 0, 1]).tocsc()
    return a, a @ np.arange(1.0, 7.0)


@pytest.mark.parametrize("kind", ["qdldl", "superlu", "pardiso", "krylov"])
def test_a_symmetric_solver_refuses_an_unsymmetric_matrix(kind):
    a, _ = unsymmetric()
    with pytest.raises(ValueError, match=f"^solver = '{kind}' assumes a symmetric matrix"):
        Factorized(a, kind)


def big_unsymmetric(n=400):
    """As :func:`unsymmetric`, above the size that "auto" factors densely."""
    a = sp.diags([[1.0] * (n - 1), [4.0] * n, [-2.0] * (n - 1)], [-1, 0, 1]).tocsc()
    return a, a @ np.arange(1.0, n + 1.0)


def test_auto_falls_back_to_lu_for_an_unsymmetric_matrix():
    from hydrolab.solve.linsolve import DENSE_UP_TO
    a, b = big_unsymmetric()
    assert a.shape[0] > DENSE_UP_TO
    with pytest.warns(UserWarning, match="not symmetric.*'lu'"):
        f = Factorized(a, "auto")
    assert f.kind == "lu"
    x = np.arange(1.0, a.shape[0] + 1.0)
    assert np.max(np.abs(f.solve(b) - x)) <= 1e-13 * x.max()


def test_small_systems_are_factored_densely_and_agree_with_the_sparse_solvers():
    """A 1D layer's step matrix (under 200 unknowns) goes to LAPACK's dense LU, which needs no
    symmetry (the unsymmetric matrix is solved, not refused); the states agree with qdldl's
    and SuperLU's to round-off."""
    import warnings
    from hydrolab.problem import layer
    from hydrolab.problem.timefunctions import step
    a, b = unsymmetric()
    f = Factorized(a, "auto")
    assert f.kind == "dense" and np.max(np.abs(f.solve(b) - np.arange(1.0, 7.0))) <= 1e-13 * 6
    p = layer(c_b=step(10.0), n_el=16, element="line3")
    times = np.linspace(0.0, 400.0, 21)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        runs = {k: [s for _, s in integrate(p, times, "bdf2", solver=k)]
                for k in ("auto", "dense", "qdldl", "superlu")}
    from hydrolab.problem import assemble_system
    from hydrolab.solve.stepping import BACKWARD_EULER, Operators
    ops = Operators(assemble_system(p))
    BACKWARD_EULER.step(ops, [(0.0, np.zeros(ops.n_u + p.mesh.n_nodes))], 20.0, 1)
    assert [f.kind for f in ops.linear.factors] == ["dense"]
    for kind in ("dense", "qdldl", "superlu"):
        for a_, b_ in zip(runs[kind], runs["auto"]):
            assert np.max(np.abs(a_.c - b_.c)) <= 1e-11 * np.abs(b_.c).max(), kind
            assert np.max(np.abs(a_.u - b_.u)) <= 1e-11 * np.abs(b_.u).max(), kind


def test_the_dense_scatter_with_a_rigid_plate_agrees_with_the_sparse_blocks():
    """A small Mandel plate under a rigid plate (45 unknowns: factored densely, each entry
    of the step matrix added straight to its dense place, the plate's tied dofs summed there)
    gives the states of the sparse path (SuperLU's, and qdldl's on the same free blocks) to
    round-off."""
    import warnings
    import hydrolab as hl
    p = hl.Problem(hl.rectangle(2e-3, 1e-3, 4, 2), rollers=("left", "bottom"), drained="right",
                   plates={"top": hl.step(-10.0)})
    times = np.linspace(0.0, 200.0, 11)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        runs = {k: [s for _, s in integrate(p, times, "bdf2", solver=k)]
                for k in ("auto", "superlu", "qdldl")}
    for kind in ("superlu", "qdldl"):
        for a_, b_ in zip(runs[kind], runs["auto"]):
            assert np.max(np.abs(a_.c - b_.c)) <= 1e-11 * np.abs(b_.c).max(), kind
            assert np.max(np.abs(a_.u - b_.u)) <= 1e-11 * np.abs(b_.u).max(), kind
    assert np.abs(runs["auto"][-1].u).max() > 0 and np.abs(runs["auto"][-1].c).max() > 0


def test_pardiso_finds_its_library_once_per_process(monkeypatch):
    """pypardiso searches the environment's library tree for MKL at every solver it makes
    (0.8 s each here); hydrolab locates it once and hands pypardiso the path."""
    pytest.importorskip("pypardiso")
    import glob
    import os
    a = sp.diags([4.0] * 30 + [-4.0] * 30).tocsc() + sp.eye(60, k=30) + sp.eye(60, k=-30)
    Factorized(a.tocsc(), "pardiso")
    path = os.environ.get("PYPARDISO_MKL_RT")
    assert path and "mkl_rt" in os.path.basename(path)

    def no_search(*args, **kwargs):
        raise AssertionError(f"searched the library tree again: glob{args}")
    monkeypatch.setattr(glob, "glob", no_search)
    b = np.arange(60.0)
    x = Factorized(a.tocsc(), "pardiso").solve(b)
    assert np.abs(a @ x - b).max() <= 1e-12 * np.abs(b).max()


def test_choosing_pardiso_imports_pypardiso_without_a_search():
    """Importing pypardiso makes a solver, which searches the library tree for MKL unless
    told where it is (0.7–1.5 s a process here): hydrolab locates MKL from the ``mkl``
    distribution's file list first, so neither the choice of solver nor the first
    factorization walks the tree (run in a fresh process, every glob refused)."""
    pytest.importorskip("pypardiso")
    import os
    import subprocess
    import sys
    code = "\n".join([
        "import glob",
        "def no_search(*a, **k): raise AssertionError(f'searched the library tree: glob{a}')",
        "glob.glob = no_search",
        "import numpy as np, scipy.sparse as sp",
        "from hydrolab.solve.linsolve import Factorized, available_direct",
        "assert available_direct(10**5, 10**7) == 'pardiso'",
        "a = sp.diags([4.0] * 30 + [-4.0] * 30).tocsc() + sp.eye(60, k=30) + sp.eye(60, k=-30)",
        "b = np.arange(60.0)",
        "x = Factorized(a.tocsc(), 'pardiso').solve(b)",
        "assert np.abs(a @ x - b).max() <= 1e-12 * np.abs(b).max()",
    ])
    env = {k: v for k, v in os.environ.items() if k != "PYPARDISO_MKL_RT"}
    out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True,
                         timeout=120)
    assert out.returncode == 0, out.stderr[-2000:]


@pytest.mark.parametrize("with_plan", [True, False])
def test_qdldls_factor_size_is_counted_when_asked_and_after_its_solver_is_recycled(with_plan):
    """``nnz_factors`` of a qdldl factor, counted only when first asked for: L's entries
    plus the diagonal, as qdldl's own factors give them, also once the solver has gone back
    to its pattern's pool and factored the next matrix (one pattern, one ordering)."""
    pytest.importorskip("qdldl")
    import qdldl
    from hydrolab.solve.pattern import Symmetric
    rng = np.random.default_rng(5)
    m = sp.random(60, 60, density=0.08, random_state=rng, format="csr")
    a = ((m + m.T) + 10 * sp.eye(60)).tocsr()
    a.sort_indices()
    plan = Symmetric(a) if with_plan else None
    first = Factorized(a.copy(), "qdldl", plan=plan)
    want = qdldl.Solver(sp.triu(a, format="csc"), upper=True).factors()[0].nnz + 60
    if with_plan:
        first.recycle()                                   # its solver serves the next one
        second = Factorized((2.0 * a).tocsr(), "qdldl", plan=plan)
        assert second.nnz_factors == want
    assert first.nnz_factors == want


def test_auto_chooses_pardiso_by_the_matrix_entries_not_the_unknowns():
    """PARDISO from PARDISO_FROM stored entries: a Q9 plate of 3,267 unknowns (149,769
    entries) is factored by PARDISO, a Q4 plate of more unknowns (4,107; 106,929 entries)
    by qdldl; at the threshold itself the choice flips."""
    pytest.importorskip("pypardiso")
    from hydrolab import Material
    from hydrolab.fem.elements import get
    from hydrolab.mesh import rectangle
    from hydrolab.problem import Dirichlet, Problem, assemble_system, rollers
    from hydrolab.problem.timefunctions import step
    from hydrolab.sizes import PARDISO_FROM
    from hydrolab.solve import initial_state
    from hydrolab.solve.linsolve import available_direct
    from hydrolab.solve.stepping import BACKWARD_EULER, Operators
    assert available_direct(10**4, PARDISO_FROM - 1) == "qdldl"
    assert available_direct(10**4, PARDISO_FROM) == "pardiso"
    kinds = {}
    for el, n in (("q9", 16), ("q4", 36)):
        p = Problem(rectangle(1e-3, 1e-3, n, n, el), get(el), Material(),
                    dirichlet=rollers("left", "right", "bottom") + (Dirichlet("c", "top", step(10.0)),))
        s = assemble_system(p)
        ops = Operators(s, "auto")
        BACKWARD_EULER.step(ops, [(0.0, initial_state(s).y)], 10.0, 1)
        kinds[el] = (s.n_u + s.n_c, s.terms.plan.nnz, ops.linear.factors[-1].kind)
    assert kinds == {"q9": (3267, 149_769, "pardiso"), "q4": (4107, 106_929, "qdldl")}
