"""The named forms and the one sparsity plan: every block of the plan equals scipy's own COO
assembly of the same element matrices (an independent path), the whole pattern is one CSR
pattern that every step matrix shares, and the terms are the model's blocks."""
import numpy as np
import pytest
import scipy.sparse as sp

import hydrolab as hl
from hydrolab.errors import InputError
from hydrolab.fem.elements import get
from hydrolab.fem.plan import Plan
from hydrolab.mesh import line, rectangle
from hydrolab.problem import Dirichlet, Membrane, Problem, assemble_system
from hydrolab.problem.forms import FACET_FORMS, FORMS, assemble_terms
from hydrolab.solve.stepping import Operators

MESHES = [("line2", lambda: line(1e-3, 5)), ("line3", lambda: line(1e-3, 4, order=2)),
          ("q4", lambda: rectangle(1e-3, 2e-3, 3, 2, "q4")), ("t6", lambda: rectangle(1e-3, 1e-3, 2, 2, "t6")),
          ("q9", lambda: rectangle(1e-3, 1e-3, 2, 3, "q9")), ("q8", lambda: rectangle(1e-3, 1e-3, 2, 2, "q8"))]


def _dofs(mesh, field):
    dim = mesh.dim
    if field == "c":
        return mesh.cells
    return (dim * mesh.cells[..., None] + np.arange(dim)).reshape(mesh.n_el, -1)


def _coo(rows, cols, mats, shape):
    r, s = rows.shape[1], cols.shape[1]
    return sp.coo_matrix((mats.ravel(), (np.repeat(rows, s, 1).ravel(), np.tile(cols, (1, r)).ravel())),
                         shape=shape).toarray()


@pytest.mark.parametrize("name,make", MESHES, ids=[m[0] for m in MESHES])
def test_every_block_of_the_plan_is_scipys_assembly_of_the_same_element_matrices(name, make):
    mesh = make()
    plan = Plan(mesh.cells, mesh.n_nodes, mesh.dim)
    for r in range(plan.n):                               # one canonical CSR pattern
        cols = plan.indices[plan.indptr[r]:plan.indptr[r + 1]]
        assert np.all(np.diff(cols) > 0) and 0 <= cols.min() and cols.max() < plan.n, r
    rng = np.random.default_rng(1)
    size = {"u": mesh.dim * mesh.n_nodes, "c": mesh.n_nodes}
    offset = {"u": 0, "c": plan.n_u}
    whole, blocks = np.zeros((plan.n, plan.n)), {}
    for test in "uc":
        for trial in "uc":
            rows, cols = _dofs(mesh, test), _dofs(mesh, trial)
            mats = rng.standard_normal((mesh.n_el, rows.shape[1], cols.shape[1]))
            want = _coo(rows, cols, mats, (size[test], size[trial]))
            blocks[test, trial] = plan.values(test, trial, mats)
            got = plan.block(blocks[test, trial], test, trial)
            assert np.abs(got.toarray() - want).max() <= 1e-14 * np.abs(want).max()
            whole[offset[test]:offset[test] + size[test], offset[trial]:offset[trial] + size[trial]] = want
    placed = plan.place(blocks)
    a = plan.csr(placed)
    assert np.abs(a.toarray() - whole).max() <= 1e-14 * np.abs(whole).max()
    top, bottom = plan.row_block(placed[:plan.nnz_u], "u"), plan.row_block(placed[plan.nnz_u:], "c")
    assert np.array_equal(sp.vstack([top, bottom]).toarray(), a.toarray())
    # the pattern is the node graph with a full (dim+1)² block per neighbouring pair
    graph = _coo(mesh.cells, mesh.cells, np.ones((mesh.n_el,) + mesh.cells.shape[1:] * 2), (mesh.n_nodes,) * 2)
    assert plan.nnz == (mesh.dim + 1) ** 2 * np.count_nonzero(graph)


def test_lumping_on_the_plan_puts_each_rows_sum_on_its_diagonal():
    mesh = rectangle(1e-3, 1e-3, 3, 2, "q4")
    plan = Plan(mesh.cells, mesh.n_nodes, 2)
    mats = np.random.default_rng(2).random((mesh.n_el, 4, 4))
    full = plan.block(plan.values("c", "c", mats), "c", "c").toarray()
    lumped = plan.block(plan.lumped(plan.values("c", "c", mats)), "c", "c").toarray()
    assert np.allclose(lumped, np.diag(full.sum(axis=1)), rtol=1e-14, atol=0)


def test_a_facet_off_the_mesh_and_an_unknown_field_are_refused():
    mesh = rectangle(1e-3, 1e-3, 2, 2, "q4")
    plan = Plan(mesh.cells, mesh.n_nodes, 2)
    with pytest.raises(InputError, match="facet's nodes do not share a cell"):
        plan.facet_pairs(np.array([[0, mesh.n_nodes - 1]]))
    with pytest.raises(InputError, match="field = 'p' is out of range"):
        plan.values("p", "c", np.zeros((mesh.n_el, 4, 4)))
    terms = assemble_terms(_plate())
    with pytest.raises(InputError, match="form = 'hoop' is out of range: allowed one of"):
        terms.block("hoop")
    with pytest.raises(InputError, match="lie in different blocks"):
        terms.block("elastic", "mass")


def _plate(plane="strain", membranes=()):
    return Problem(rectangle(1e-3, 1e-3, 3, 3, "q9"), get("q9"), hl.Material(),
                   dirichlet=(Dirichlet("ux", "left", 0.0), Dirichlet("uy", "bottom", 0.0),
                              Dirichlet("c", "top", 1.0)), plane=plane, membranes=membranes)


@pytest.mark.parametrize("plane", ["strain", "stress", "axisymmetric"])
def test_the_terms_are_the_models_blocks(plane):
    """Every named form is assembled; "storage" is the coupling's transpose; the step
    matrix's rows are [K_s, χRTβ M] and [c0β Mᵀ, X] + w K_c, built from the blocks by scipy."""
    p = _plate(plane, (Membrane("right", 1e-6, 1.0),))
    terms = assemble_terms(p)
    assert set(terms.values) == {f.name for f in FORMS} | set(FACET_FORMS)
    m = terms.block("coupling")
    assert np.abs((terms.block("storage") - m.T).toarray()).max() <= 1e-15 * np.abs(m).max()
    s = assemble_system(p)
    a = Operators(s).step_matrix(1.0, 1.0, 0.5)
    want = sp.bmat([[s.K_s, s.coupling * s.M], [s.storage_coupling * s.M.T, s.X + 0.5 * s.K_c]]).toarray()
    assert np.abs(a.toarray() - want).max() <= 1e-14 * np.abs(want).max()
    assert np.abs(terms.block("membrane")).max() > 0          # the membrane's form is there
    assert np.array_equal(a.indptr, terms.plan.indptr) and np.array_equal(a.indices, terms.plan.indices)


@pytest.mark.parametrize("dense_up_to", [0, 200])
def test_the_steps_products_are_the_models_rows_dense_or_sparse(monkeypatch, dense_up_to):
    """The content m(y) = [c0β Mᵀ, X] y and the diffusion row K_c c a step multiplies by
    (dense arrays on a system of at most DENSE_UP_TO unknowns, CSR row blocks above) are
    the rows scipy builds from the model's blocks, on a 147-unknown plate."""
    from hydrolab import sizes
    monkeypatch.setattr(sizes, "DENSE_UP_TO", dense_up_to)
    s = assemble_system(_plate(membranes=(Membrane("right", 1e-6, 1.0),)))
    ops = Operators(s)
    assert isinstance(ops.products["capacity"], np.ndarray) == (dense_up_to > 0)
    y = np.random.default_rng(4).standard_normal(s.n_u + s.n_c)
    u, c = y[:s.n_u], y[s.n_u:]
    content = s.storage_coupling * (s.M.T @ u) + s.X @ c
    assert np.abs(ops.content((2.0, y), (-0.5, y)) - 1.5 * content).max() <= (
        1e-14 * np.abs(content).max())
    diffusion = s.K_c @ c
    assert np.abs(ops.diffusion_of(y) - diffusion).max() <= 1e-14 * np.abs(diffusion).max()


def test_every_step_matrix_of_a_run_shares_the_plans_pattern_whatever_its_weights():
    """Weights that zero a whole row block (w_eq = 0, w_diff = 0) keep the pattern: the
    solvers' gathers (hydrolab.solve.pattern) are made once per run."""
    ops = Operators(assemble_system(_plate(), "lumped" if get("q9").lumping else "consistent"))
    first = ops.step_matrix(1.0, 1.0, 1.0)
    for w in [(0.0, 1.0, 1.0), (1.0, 0.0, 1.0), (1.0, 1.0, 0.0), (2.0, 0.5, 1e-3)]:
        a = ops.step_matrix(*w)
        assert np.array_equal(a.indptr, first.indptr) and np.array_equal(a.indices, first.indices)


@pytest.mark.parametrize("model,dim", [("log-small-strain", 2), ("finite-strain", 1)])
def test_newtons_tangents_live_on_the_step_matrices_pattern(model, dim):
    """Full Newton on a nonlinear rung: every tangent is on the problem's plan, so the solver
    keeps one reduction (one set of gathers) for the steps and all their tangents."""
    from dataclasses import replace
    from hydrolab.problem import layer
    from hydrolab.solve.integrate import operators_for
    from hydrolab.solve.newton import Newton
    p = layer(c_b=20.0) if dim == 1 else _plate()
    p = replace(p, model=model)
    ops = operators_for(assemble_system(p), "lu", Newton("full"), None)
    y = np.zeros(ops.system.n_u + ops.system.n_c)
    y[ops.system.n_u:] = 5.0
    for k, t in enumerate([10.0, 20.0, 40.0]):
        rhs_u, rhs_c = ops.loads(t)
        y = ops.solve(("be", 10.0), lambda: ops.step_matrix(1.0, 1.0, 10.0), rhs_u,
                      ops.content((1.0, y)) + 10.0 * rhs_c, t, guess=y)
    assert len(ops.linear._plans) == 1
    assert ops.plan.is_pattern_of(ops._scaled(ops.step_matrix(1.0, 1.0, 1.0), np.ones(ops.plan.n)))
