"""Rung 1 of the model ladder (the logarithmic potential at small strain): its derivation, its
discrete content, Newton's method, conservation, manufactured rates, the small-load limit and
the linear model recovered with the nonlinear term switched off."""
import dataclasses
import warnings

import hand_stepping
import numpy as np
import pytest
import sympy as sp

from hydrolab.derive import ladder
from hydrolab.fem.elements import get
from hydrolab.mesh import line, rectangle
from hydrolab.model import Material
from hydrolab.problem import Dirichlet, Problem, layer
from hydrolab.problem.ladder import ExcessContent
from hydrolab.problem.system import assemble_system
from hydrolab.solve import MonotonicityWarning, Newton, NewtonError, integrate
from hydrolab.solve.newton import NonlinearOperators
from hydrolab.verify.manufactured import line_case, nodal_errors, plane_case
from hydrolab.post import fit_rate
from hydrolab.verify.studies import SIDE, spatial_study

EPS = np.finfo(float).eps
RUNG1 = "log-small-strain"


def test_the_derivation_gives_the_papers_potential_van_t_hoff_and_the_content():
    """μ − μ0 = RT ln((c0 + c)/c0) (the paper's §2), the osmotic pressure RT c (linear in c),
    the content (c0 + c)(1 + ε_v) − c0 whose linear part is Eq. (20)'s, and the paper's route
    with the logarithm kept is not the rate of any content."""
    c, c0, rt = ladder.c, ladder.c0, ladder.RT
    mu = ladder.chemical_potential() - rt * sp.log((c0 + c) / c0)
    assert sp.simplify(sp.expand_log(mu, force=True)) == 0
    assert sp.simplify(ladder.osmotic_pressure() - rt * c) == 0
    assert sp.expand(ladder.linear_content() - (c + c0 * ladder.ev)) == 0
    assert sp.expand(ladder.excess() - c * ladder.ev) == 0
    assert ladder.paper_route_is_not_a_rate() != 0


def _plate(plane="strain", element="q4", n=(4, 3), model=RUNG1, c_init=None, convention="swelling"):
    """A closed plate (no concentration condition, no flux), clamped on the left, starting
    from a non-uniform field: every ion stays inside."""
    c_init = c_init or (lambda xy: 60.0 * np.exp(-((xy[:, 0] - 1e-3) ** 2 + xy[:, 1] ** 2) / 4e-7))
    return Problem(rectangle(2e-3, 1e-3, *n, element), get(element, dim=2), Material(convention=convention),
                   dirichlet=(Dirichlet("ux", "left", 0.0), Dirichlet("uy", "left", 0.0)),
                   initial_c=c_init, plane=plane, model=model)


@pytest.mark.parametrize("element,plane", [("q4", "strain"), ("q9", "stress"), ("t6", "strain"),
                                           ("t3", "stress")])
def test_the_jacobian_is_the_derivative_of_the_excess_content(element, plane):
    """n(y) is quadratic in y, so central differences are exact up to round-off."""
    p = _plate(plane, element)
    n = ExcessContent(p)
    rng = np.random.default_rng(3)
    y = np.concatenate([1e-5 * rng.standard_normal(n.n_u), 50 * rng.standard_normal(n.n_c)])
    jac = n.jacobian(y).toarray()
    h = np.concatenate([np.full(n.n_u, 1e-6), np.full(n.n_c, 1.0)])
    for j in rng.choice(y.size, 12, replace=False):
        e = np.zeros(y.size)
        e[j] = h[j]
        fd = (n(y + e) - n(y - e)) / (2 * h[j])
        scale = np.abs(n(y)).max() / np.abs(y[j]) + np.abs(jac[:, j]).max()
        assert np.abs(fd - jac[:, j]).max() <= 1e4 * EPS * scale


def test_the_linear_model_is_recovered_with_the_nonlinear_term_switched_off():
    """Newton's path with n ≡ 0 reproduces the linear integrator's states to round-off
    (BDF2, so both content terms of the history are exercised)."""
    p = _plate(model=RUNG1)
    times = np.linspace(0, 4e3, 9)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", MonotonicityWarning)
        linear = [s.y for _, s in integrate(dataclasses.replace(p, model="linear"), times, "bdf2")]
    ops = NonlinearOperators(assemble_system(p), ExcessContent(p, scale=0.0), Newton())
    for y, y_lin in zip(hand_stepping.states(ops, times, "bdf2"), linear):
        assert np.abs(y - y_lin).max() <= 1e3 * EPS * np.abs(y_lin).max()
    assert np.abs(linear[-1] - linear[0]).max() > 1e-3 * np.abs(linear[0]).max()   # it moved


@pytest.mark.parametrize("plane", ["strain", "stress"])
@pytest.mark.parametrize("scheme", ["backward-euler", "crank-nicolson", "bdf2"])
def test_rung1_keeps_its_ion_content_in_a_closed_plate(plane, scheme):
    """Σ m(y) = ∫ (c0 + c)(1 + ε_v) − c0 is kept to round-off (accumulated over the steps);
    the linear part alone is not: the excess c ε_v is active."""
    p = _plate(plane)
    system = assemble_system(p)
    ops = NonlinearOperators(system, ExcessContent(p), Newton())
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", MonotonicityWarning)
        ys = [s.y for _, s in integrate(p, np.geomspace(1.0, 2e4, 12) - 1.0, scheme)]
    total = np.array([ops.content((1.0, y)).sum() for y in ys])
    linear = np.array([(ops.capacity @ y).sum() for y in ys])
    assert np.abs(total - total[0]).max() <= 1e3 * EPS * np.abs(ops.content((1.0, ys[0]))).sum()
    assert np.abs(linear - linear[0]).max() > 1e-4 * abs(linear[0])


def test_rung1_time_rates_in_1d():
    """Fields in the element's space: the error is the scheme's, order 1 (BE) and 2 (BDF2).
    Solved with the linear model, rung 1's data stall at an error of 10 % or more."""
    case = line_case("line3", 4, model=RUNG1, amplitudes=(1e-4, 100.0))
    steps = (8, 16, 32)
    for scheme, order in (("backward-euler", 1.0), ("bdf2", 2.0)):
        err = [nodal_errors(case, np.linspace(case.t1, case.t2, n + 1), scheme, at="end")[1] for n in steps]
        assert abs(fit_rate([1 / n for n in steps], err) - order) <= 0.15, (scheme, err)
    wrong = dataclasses.replace(case, problem=dataclasses.replace(case.problem, model="linear"))
    assert nodal_errors(wrong, np.linspace(case.t1, case.t2, 33), "bdf2", at="end")[1] > 0.1


@pytest.mark.parametrize("element,plane", [("q4", "stress"), ("t3", "strain")])
def test_rung1_space_rates_in_2d(element, plane):
    """L2 rates of the 2D manufactured solution with rung 1's source: 2 for linear elements
    (100 BDF2 steps keep the time error below a tenth of the finest spatial one)."""
    order = 2.0
    s = spatial_study(lambda n: plane_case(element, n, plane=plane, model=RUNG1), (4, 8, 16), SIDE, 100)
    assert abs(s["rate_c"] - order) <= 0.2 and abs(s["rate_u"] - order) <= 0.2, s


def test_the_difference_from_the_linear_model_scales_as_the_load_squared():
    """Swelling of the 1D layer to c_b = 0.01, 0.02, 0.04 c0: the largest difference in c
    between rung 1 and the linear model grows as c_b² (the excess c ε_v is quadratic)."""
    loads = 159.0 * np.array([0.01, 0.02, 0.04])
    times = np.linspace(0.0, 2e3, 21)
    diffs = []
    for cb in loads:
        p = layer(c_b=cb, n_el=16)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", MonotonicityWarning)
            lin = [s.c for _, s in integrate(p, times, capacity="lumped")]
            non = [s.c for _, s in integrate(dataclasses.replace(p, model=RUNG1), times, capacity="lumped")]
        diffs.append(max(np.abs(a - b).max() for a, b in zip(lin, non)))
    exponent = fit_rate(loads, diffs)
    assert abs(exponent - 2.0) <= 0.05, (exponent, diffs)


def _swelling_log(newton):
    log = []
    p = layer(c_b=300.0, n_el=16, element="line3", material=None)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", MonotonicityWarning)
        list(integrate(dataclasses.replace(p, model=RUNG1), [0.0, 200.0, 2000.0], newton=newton, log=log))
    return log


def test_full_newton_converges_quadratically_and_modified_newton_linearly():
    """Full Newton: log(δ_{k+1}/δ_k) / log(δ_k/δ_{k−1}) ≈ 2 for the updates δ_k of the first
    step (above round-off);
    modified Newton needs no factorisation in its iterations and converges at a constant rate."""
    full = _swelling_log(Newton("full", tol=1e-13, max_iter=8))[0]["updates"]
    order = np.log(full[2] / full[1]) / np.log(full[1] / full[0])
    assert full[2] > 1e-13 and order >= 1.8, full
    mod = _swelling_log(Newton("modified", tol=1e-12))
    assert all(r["factorizations"] == 0 for r in mod)
    r = np.array(mod[0]["residuals"][:5])
    ratios = r[1:] / r[:-1]
    assert ratios.max() < 0.5 and ratios.max() / ratios.min() < 10.0, r


def test_newton_failure_names_the_step_time_and_residual():
    p = dataclasses.replace(layer(c_b=300.0, n_el=8), model=RUNG1)
    with pytest.raises(NewtonError, match=r"step 1 \(t = 100 s\).*1 iteration.*residual norm"):
        list(integrate(p, [0.0, 100.0], newton=Newton("modified", tol=1e-14, max_iter=1)))


def test_bad_model_and_newton_options_are_refused_by_name():
    p = layer(c_b=10.0, n_el=4)
    with pytest.raises(ValueError, match=r"model = 'quadratic' is out of range: allowed one of"):
        dataclasses.replace(p, model="quadratic")
    with pytest.raises(ValueError, match=r"newton method = 'exact' is out of range"):
        list(integrate(p, [0.0, 1.0], newton="exact"))
    with pytest.raises(ValueError, match=r"newton tol = 0 is out of range"):
        Newton(tol=0)
    with pytest.raises(ValueError, match=r"scheme = 'paper-printed' is out of range for model"):
        list(integrate(dataclasses.replace(p, model=RUNG1), [0.0, 1.0], "paper-printed"))


def test_chord_newton_factors_once_per_step_and_converges_where_modified_stalls():
    """At c_b/c0 = 2.8 the linear factor (coupling c0) understates the tangent's (c0 + c) by
    up to 3.8 and modified Newton stops contracting; the chord method's tangent, factored once
    per step, converges, to the full method's states."""
    p = dataclasses.replace(layer(c_b=2.8 * 159.0, n_el=16, element="line3"), model=RUNG1)
    times = np.concatenate([[0.0], np.geomspace(1.0, 4e3, 20)])
    runs, logs = {}, {}
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", MonotonicityWarning)
        for method in ("full", "chord"):
            logs[method] = []
            runs[method] = [s.y for _, s in integrate(p, times, "bdf2", newton=Newton(method, tol=1e-12),
                                                      log=logs[method])]
        with pytest.raises(NewtonError, match="modified"):
            list(integrate(p, times, "bdf2", newton="modified"))
    assert all(r["factorizations"] == 1 for r in logs["chord"])
    assert max(np.abs(a - b).max() / np.abs(a).max() for a, b in zip(runs["full"], runs["chord"])) < 1e-9
    assert np.mean([r["iterations"] for r in logs["chord"]]) > np.mean([r["iterations"] for r in logs["full"]])


@pytest.mark.parametrize("plane, dims", [("strain", 2), ("axisymmetric", 3)])
def test_the_volume_strain_of_a_uniform_expansion_counts_every_direction(plane, dims):
    """u = a x (every component): ε_v = β·a·(number of stretched directions), the hoop
    strain u_r/r included in axisymmetry (before, the linearisation measures of every
    axisymmetric run stopped with a shape error: the hoop row was missing)."""
    mesh = rectangle(1e-3, 2e-3, 3, 4, "q4")
    rollers = (Dirichlet("ux", "left", 0.0), Dirichlet("uy", "bottom", 0.0))
    problem = Problem(mesh, get("q4", dim=2), Material(), rollers, plane=plane)
    excess = ExcessContent(problem)
    a = 1e-3
    y = np.concatenate([a * mesh.nodes.ravel(), np.zeros(mesh.n_nodes)])
    _, ev = excess.at_points(y)
    assert np.allclose(ev, excess.beta * dims * a, rtol=1e-13, atol=0)
