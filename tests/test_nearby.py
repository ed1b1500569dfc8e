"""Step sizes solved on a nearby size's factor (hydrolab.solve.nearby): the eigenvalue bound
the method rests on, the Chebyshev iteration's count against its a-priori bound, the
scheme's own step matrix equal to P + τQ, and whole runs on geometric grids equal to runs
that factor every step size."""
import sys

import numpy as np
import pytest
import scipy.linalg as sla

import hydrolab.sizes as sizes
from hydrolab import Material
from hydrolab.course.examples import SCENES
from hydrolab.fem.elements import get
from hydrolab.io import Scene
from hydrolab.mesh import rectangle
from hydrolab.problem import Dirichlet, Problem, assemble_system, rollers
from hydrolab.solve import integrate
from hydrolab.solve.nearby import chebyshev, iterations_needed, on_union
from hydrolab.solve.stepping import Operators
from hydrolab.solve.stepping.bdf2 import coefficients

L = 1e-3
INTEGRATE = sys.modules["hydrolab.solve.integrate"]
LIMIT = sizes.NEARBY_ITERATIONS
pytestmark = pytest.mark.filterwarnings("ignore::hydrolab.solve.bounds.MonotonicityWarning")


def gallery(name, n_steps, **geometry):
    sc = Scene.from_toml(SCENES / f"{name}.toml")
    data = sc.data
    data["geometry"].update(geometry)
    data["time"].update(n_steps=n_steps)
    sc = Scene(data, f"{name}.toml")
    return sc.problem, sc.times()


def plate(convention="printed"):
    return Problem(rectangle(2 * L, L, 8, 4, "q4"), get("q4"), Material(convention=convention),
                   dirichlet=rollers("left", "bottom") + (Dirichlet("c", "top", 10.0),))


PROBLEMS = {"printed plate": lambda: plate("printed"),
            "swelling plate": lambda: plate("swelling"),
            "Mandel (a tied plate)": lambda: gallery("gallery_mandel", 10, nx=8, ny=2)[0],
            "Cryer (axisymmetric)": lambda: gallery("gallery_cryer", 10, n=4)[0]}


def nearby_of(problem):
    return Operators(assemble_system(problem)).nearby


@pytest.mark.parametrize("name", PROBLEMS)
@pytest.mark.parametrize("r", [0.5, 1.3, 3.0])
def test_the_eigenvalues_of_the_preconditioned_step_matrix_lie_between_1_and_r(name, r):
    """M⁻¹A(τ), M = A(τ0), has real eigenvalues in [min(1, r), max(1, r)], r = τ/τ0, for
    either sign convention, with ties and on the axis (the module's derivation)."""
    nb = nearby_of(PROBLEMS[name]())
    tau0 = 10.0
    m = (nb.p_ff + tau0 * nb.q_ff).toarray()
    a = (nb.p_ff + r * tau0 * nb.q_ff).toarray()
    lam = sla.eigvals(a, m)
    assert np.abs(lam.imag).max() <= 1e-8 * np.abs(lam).max()
    lo, hi = min(1.0, r), max(1.0, r)
    assert lam.real.min() >= lo * (1 - 1e-8) and lam.real.max() <= hi * (1 + 1e-8)
    # the bound is reached: the diffusion rows' share of M spans (nearly) all of [0, 1/τ0]
    assert lam.real.max() - lam.real.min() >= 0.5 * (hi - lo)


@pytest.mark.parametrize("name", PROBLEMS)
def test_the_scheme_matrices_are_p_plus_tau_q(name):
    """The row-scaled free block of BDF2's step matrix at (Δt, ω) and of Crank–Nicolson's at
    Δt is P + τQ with τ = Δt/a0(ω) and θΔt: the map from a scheme's weights to τ."""
    ops = Operators(assemble_system(PROBLEMS[name]()))
    nb = ops.nearby
    dt, w = 7.0, 1.3
    a0 = coefficients(w)[0]
    for (w_cap, w_diff), tau in (((a0, dt), dt / a0), ((1.0, 0.5 * dt), 0.5 * dt)):
        scheme, _ = ops.linear.reduced(ops.step_matrix(1.0, w_cap, w_diff), ops.rows(1.0, w_cap))
        ours = (nb.p_ff + tau * nb.q_ff).toarray()
        assert np.abs(scheme.toarray() - ours).max() <= 1e-13 * np.abs(ours).max()


@pytest.mark.parametrize("r", [0.8, 1.02, 1.1, 1.5, 2.0])
def test_chebyshev_converges_within_its_a_priori_count(r):
    """From a zero guess the iteration stops within iterations_needed(r) iterations, at the
    direct solution to the tolerance times κ (Mandel's tied plate, swelling convention)."""
    nb = nearby_of(PROBLEMS["Mandel (a tied plate)"]())
    tau0 = 20.0
    m = (nb.p_ff + tau0 * nb.q_ff).tocsc()
    a = (nb.p_ff + r * tau0 * nb.q_ff).tocsc()
    lu_m, lu_a = sla.lu_factor(m.toarray()), sla.lu_factor(a.toarray())
    f = np.random.default_rng(1).standard_normal(a.shape[0])
    x, k, ok = chebyshev(lambda v: a @ v, lambda v: sla.lu_solve(lu_m, v), f, r, 40,
                         nb.linear.n_u_free)
    exact = sla.lu_solve(lu_a, f)
    assert ok and 1 <= k <= iterations_needed(r)
    split = nb.linear.n_u_free
    for block in (slice(0, split), slice(split, None)):
        assert (np.abs(x[block] - exact[block]).max()
                <= 10 * max(r, 1 / r) * 1e-13 * np.abs(exact[block]).max())


def _mandel_pair(seed: int, r: float = 1.3, tau0: float = 20.0):
    """(apply A(r τ0), apply the factor of A(τ0), f, the exact solution, n_u) of Mandel's
    tied plate, f drawn from ``seed``."""
    nb = nearby_of(PROBLEMS["Mandel (a tied plate)"]())
    a = (nb.p_ff + r * tau0 * nb.q_ff).tocsc()
    lu_m = sla.lu_factor((nb.p_ff + tau0 * nb.q_ff).toarray())
    f = np.random.default_rng(seed).standard_normal(a.shape[0])
    exact = sla.lu_solve(sla.lu_factor(a.toarray()), f)
    return (lambda v: a @ v), (lambda v: sla.lu_solve(lu_m, v)), f, exact, nb.linear.n_u_free


def test_a_first_guess_at_the_solution_stops_after_one_iteration():
    """The convergence test is skipped until two short of the a-priori count, but not after
    the first iteration: from the exact solution (a state at equilibrium, say) the iteration
    stops there instead of iterating on."""
    r = 1.3
    apply_a, apply_m, f, exact, n_u = _mandel_pair(2, r)
    assert iterations_needed(r) >= 5
    x, k, ok = chebyshev(apply_a, apply_m, f, r, 40, n_u, x0=exact)
    assert ok and k == 1 and np.allclose(x, exact, rtol=1e-12, atol=0.0)


def test_a_limit_below_the_a_priori_count_still_tests_its_last_iteration():
    """With fewer iterations allowed than the count a zero guess needs, a first guess close to
    the solution still converges within them: the test is made at the last one."""
    r = 1.3
    apply_a, apply_m, f, exact, n_u = _mandel_pair(3, r)
    near = exact * (1 + 1e-9 * np.random.default_rng(4).standard_normal(exact.size))
    limit = iterations_needed(r) - 4
    x, k, ok = chebyshev(apply_a, apply_m, f, r, limit, n_u, x0=near)
    assert ok and k <= limit


def run(problem, times, scheme, monkeypatch, limit):
    """The states of a run and its operators, with ``limit`` nearby iterations (0: none)."""
    monkeypatch.setattr(sizes, "NEARBY_ITERATIONS", limit)
    made = {}
    build = INTEGRATE.operators_for

    def spy(*args, **kw):
        made["ops"] = build(*args, **kw)
        return made["ops"]
    monkeypatch.setattr(INTEGRATE, "operators_for", spy)
    states = [s for _, s in integrate(problem, times, scheme)]
    return states, made["ops"]


def gap(ours, theirs, field):
    """max over the states of max |a − b| / max |b| for one field."""
    return max(np.abs(getattr(a, field) - getattr(b, field)).max()
               / np.abs(getattr(b, field)).max() for a, b in zip(ours, theirs))


@pytest.mark.parametrize("scheme", ["bdf2", "crank-nicolson", "tr-bdf2", "backward-euler"])
def test_a_fine_geometric_grid_is_solved_on_few_factors_with_the_same_states(scheme, monkeypatch):
    """Mandel on a geometric grid of 300 steps (ratio 1.03 per step): most steps are solved
    on a nearby factor (under a third of the steps factored), every iteration within the
    limit, and the states equal those of the run that factors every step size to 1e-10
    (two direct solvers differ by about 4e-12 on such a run: the gap allowed is the
    iteration's tolerance, 1e-13, times the steps and κ, and above round-off)."""
    problem, times = gallery("gallery_mandel", 300, nx=24, ny=4)
    direct, _ = run(problem, times, scheme, monkeypatch, 0)
    near, ops = run(problem, times, scheme, monkeypatch, LIMIT)
    its = np.array(ops.nearby.iterations)
    assert ops.nearby.factorizations < (times.size - 1) / 3
    assert its.max() <= LIMIT and (its > 0).sum() > (times.size - 1) / 2
    assert gap(near, direct, "u") <= 1e-10 and gap(near, direct, "c") <= 1e-10
    assert len(ops.linear.factors) <= 1                 # one factor kept at a time


def test_constant_steps_and_coarse_grids_factor_as_before(monkeypatch):
    """A uniform grid never uses the nearby path (its sizes recur), and a grid whose step
    sizes grow by 2 or more a step (more iterations than the limit) factors every size:
    the same bits as with the path switched off."""
    problem = plate()
    _, ops = run(problem, np.linspace(0, 100.0, 11), "bdf2", monkeypatch, LIMIT)
    assert "nearby" not in vars(ops)
    problem, _ = gallery("gallery_mandel", 12, nx=24, ny=4)
    times = np.concatenate([[0.0], 3.0 ** np.arange(9)])          # steps 1, 2, 6, 18, ...
    assert iterations_needed(2.0) > LIMIT
    direct, _ = run(problem, times, "backward-euler", monkeypatch, 0)
    near, ops = run(problem, times, "backward-euler", monkeypatch, LIMIT)
    assert set(ops.nearby.iterations) == {0}
    assert all(np.array_equal(a.u, b.u) and np.array_equal(a.c, b.c) for a, b in zip(near, direct))


def test_prescribed_concentrations_enter_each_step_with_its_own_tau(monkeypatch):
    """A plate whose top is held at c_b = 10 mol/m³ (the free-by-fixed block's diffusion
    share scales with τ), on a fine geometric grid of BDF2 steps: the same states as the
    run that factors every step size."""
    problem = Problem(rectangle(2 * L, L, 16, 8, "q4"), get("q4"), Material(),
                      dirichlet=rollers("left", "bottom") + (Dirichlet("c", "top", 10.0),))
    times = np.concatenate([[0.0], np.geomspace(1.0, 2e3, 150)])
    direct, _ = run(problem, times, "bdf2", monkeypatch, 0)
    near, ops = run(problem, times, "bdf2", monkeypatch, LIMIT)
    assert ops.nearby.factorizations < (times.size - 1) / 3
    assert gap(near, direct, "u") <= 1e-10 and gap(near, direct, "c") <= 1e-10


def test_pardiso_factors_serve_as_nearby_factors(monkeypatch):
    """With PARDISO (its factor slots on one analysis) the iteration gives the states of
    qdldl's run that factors every step size, to 1e-10."""
    pytest.importorskip("pypardiso")
    problem, times = gallery("gallery_mandel", 200, nx=24, ny=4)
    monkeypatch.setattr(sizes, "NEARBY_ITERATIONS", 0)
    direct = [s for _, s in integrate(problem, times, "bdf2", solver="qdldl")]
    monkeypatch.setattr(sizes, "NEARBY_ITERATIONS", LIMIT)
    made = {}
    build = INTEGRATE.operators_for
    monkeypatch.setattr(INTEGRATE, "operators_for",
                        lambda *a, **k: made.setdefault("ops", build(*a, **k)))
    near = [s for _, s in integrate(problem, times, "bdf2", solver="pardiso")]
    assert made["ops"].nearby.factorizations < (times.size - 1) / 3
    assert gap(near, direct, "u") <= 1e-10 and gap(near, direct, "c") <= 1e-10


def test_the_quoted_mandel_run_makes_29_factorizations(monkeypatch):
    """The figure docs/speed.md, docs/conventions.md and notebook 10 quote: Mandel on 80 × 16
    Q4 cells and 457 geometric BDF2 steps factors 29 step sizes, not 457 (the count is
    decided by the a-priori bound, so it is the same on every machine)."""
    import pages
    problem, times = gallery("gallery_mandel", 457, nx=80, ny=16)
    _, ops = run(problem, times, "bdf2", monkeypatch, LIMIT)
    assert ops.nearby.factorizations == 29
    for page in ("speed", "conventions"):
        assert "29 factorizations instead of 457" in pages.flat(page), page


def test_an_axisymmetric_body_on_a_fine_grid_is_solved_on_few_factors(monkeypatch):
    """Cryer's sphere (the axis, the pressure) on 300 geometric BDF2 steps: most steps on a
    nearby factor, the states within 1e-10 of the run that factors every size, measured
    against the run's largest value (the sphere drains: its last states are 1e-7 of its
    first, where even SuperLU and qdldl differ by 8e-9 of the state itself)."""
    problem, times = gallery("gallery_cryer", 300, n=8)
    direct, _ = run(problem, times, "bdf2", monkeypatch, 0)
    near, ops = run(problem, times, "bdf2", monkeypatch, LIMIT)
    assert ops.nearby.factorizations < (times.size - 1) / 3
    for field in ("u", "c"):
        ours, theirs = ([getattr(s, field) for s in states] for states in (near, direct))
        largest = max(np.abs(b).max() for b in theirs)
        assert max(np.abs(a - b).max() for a, b in zip(ours, theirs)) <= 1e-10 * largest, field


@pytest.mark.parametrize("within", [True, False], ids=["q within p", "patterns apart"])
def test_one_matrix_on_the_union_is_p_plus_tau_q(within):
    """A(τ) summed entry by entry on the union of the two patterns equals P + τQ (entries
    stored by one of them only included), and is set again for each τ."""
    import scipy.sparse as sp
    rng = np.random.default_rng(7)
    p = sp.random(30, 30, density=0.2, format="csr", random_state=rng) + sp.eye(30, format="csr")
    q = (p.multiply(rng.random(p.shape)) if within
         else sp.random(30, 30, density=0.2, format="csr", random_state=rng)).tocsr()
    a, p_values, q_values = on_union(p.copy(), q.copy())
    for tau in (0.0, 0.37, 5.0):
        a.data[:] = p_values + tau * q_values
        assert np.allclose(a.toarray(), (p + tau * q).toarray(), rtol=1e-15, atol=0.0)
    assert a.nnz == (abs(p) + abs(q)).nnz
