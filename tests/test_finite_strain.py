"""Rung 2 of the model ladder: a 1D layer at finite strain (neo-Hookean, content (c0 + c) λ,
Fick's flux pulled back), against its algebraic equilibria, manufactured solutions, the
content it conserves and the linear model it must contain."""
import dataclasses
import warnings

import hand_stepping
import numpy as np
import pytest
import sympy as sp
from scipy.optimize import brentq

from hydrolab.derive import ladder
from hydrolab.fem.elements import get
from hydrolab.mesh import line, rectangle
from hydrolab.model import Material
from hydrolab.problem import Dirichlet, Problem, layer, step
from hydrolab.problem.ladder import FiniteStrain1D
from hydrolab.problem.system import assemble_system
from hydrolab.solve import MonotonicityWarning, Newton, NewtonError, integrate
from hydrolab.solve.newton import NonlinearOperators
from hydrolab.post import fit_rate
from hydrolab.verify.manufactured import L, line_case, nodal_errors
from hydrolab.verify.studies import spatial_study

EPS = np.finfo(float).eps
RUNG2 = "finite-strain"
MAT = Material()


def _p_el():
    """P_el(λ) (Pa) from the sympy derivation, as a plain function of the stretch."""
    expr = ladder.nominal_stress().subs({ladder.lam_s: MAT.lam, ladder.mu_s: MAT.mu})
    f = sp.lambdify(ladder.eps, expr)
    return lambda stretch: float(f(stretch - 1.0))


def test_the_derivation_has_hookes_limit_van_t_hoff_and_the_pulled_back_flux():
    e, lam, mu = ladder.eps, ladder.lam_s, ladder.mu_s
    assert sp.simplify(sp.series(ladder.nominal_stress(), e, 0, 2).removeO() - (lam + 2 * mu) * e) == 0
    assert sp.simplify(ladder.nominal_osmotic_stress() + ladder.RT * ladder.c) == 0
    assert sp.simplify(ladder.reference_mobility() * (1 + e) - 1) == 0
    assert sp.simplify(ladder.neo_hookean_energy().subs(e, 0)) == 0      # stress-free reference


def _closed_layer(n_el=8, element="line2", model=RUNG2):
    return Problem(line(L, n_el, get(element, dim=1).order), get(element, dim=1), MAT,
                   dirichlet=(Dirichlet("u", "left", 0.0),),
                   initial_c=lambda x: 300.0 * np.exp(-((x - 0.3 * L) / (0.2 * L)) ** 2), model=model)


@pytest.mark.parametrize("element", ["line2", "line3"])
def test_the_jacobians_are_the_derivatives_of_the_excess_rows(element):
    """Central differences with a step of 1e-6 of each field's size: truncation ~1e-12 and
    round-off ~1e-10 of the row's size, so 1e-7 is far above both."""
    p = _closed_layer(6, element)
    ex = FiniteStrain1D(p)
    rng = np.random.default_rng(7)
    y = np.concatenate([1e-4 * rng.random(ex.n_u).cumsum() / ex.n_u, 200 * rng.random(ex.n_c)])
    y[0] = 0.0
    jac = {"equilibrium": ex.equilibrium_jacobian(y).toarray(), "diffusion": ex.diffusion_jacobian(y).toarray(),
           "content": ex.jacobian(y).toarray()}
    rows = {"equilibrium": ex.equilibrium, "diffusion": ex.diffusion, "content": ex}
    h = np.concatenate([np.full(ex.n_u, 1e-10), np.full(ex.n_c, 2e-4)])
    for j in range(y.size):
        e = np.zeros(y.size)
        e[j] = h[j]
        for name, f in rows.items():
            fd = (f(y + e) - f(y - e)) / (2 * h[j])
            scale = np.abs(f(y)).max() / np.abs(y).max(where=y != 0, initial=1e-300) + np.abs(jac[name][:, j]).max()
            assert np.abs(fd - jac[name][:, j]).max() <= 1e-7 * max(scale, np.abs(jac[name]).max()), (name, j)


@pytest.mark.parametrize("c_b", [100.0, 300.0])
def test_free_swelling_reaches_the_algebraic_equilibrium(c_b):
    """Traction-free, in a bath c_b: P_el(λ) = RT c_b, λ uniform; the linear model's
    u(L) = RT c_b L/(λ+2μ) is far off at c_b = 300 (ε = 0.94 against 0.67)."""
    p = dataclasses.replace(layer(c_b=c_b, n_el=8), model=RUNG2)
    times = np.concatenate([[0.0], np.geomspace(10.0, 500 * L**2 / MAT.D, 60)])
    *_, (_, s) = integrate(p, times, capacity="lumped")
    p_el = _p_el()
    stretch = brentq(lambda s_: p_el(s_) - MAT.RT * c_b, 1.0, 10.0, xtol=1e-15)
    assert np.abs(s.c - c_b).max() <= 1e-9 * c_b
    assert s.u[-1] == pytest.approx((stretch - 1) * L, rel=1e-9)
    assert np.allclose(s.u, (stretch - 1) * p.mesh.nodes[:, 0], rtol=1e-9, atol=1e-18)
    linear = MAT.RT * c_b * L / (MAT.lam + 2 * MAT.mu)
    assert abs(s.u[-1] / linear - 1) > (0.05 if c_b == 100.0 else 0.3)


def test_the_initial_state_is_the_nonlinear_equilibrium_under_a_traction():
    """A traction applied at t = 0 with c = 0: the first state already satisfies P_el(λ) = t."""
    load = -0.2 * MAT.E
    p = dataclasses.replace(layer(c_b=0.0, traction=load, n_el=4), model=RUNG2)
    (_, s), *_ = integrate(p, [0.0, 1.0])
    p_el = _p_el()
    stretch = brentq(lambda s_: p_el(s_) - load, 0.3, 1.0, xtol=1e-15)
    assert s.u[-1] == pytest.approx((stretch - 1) * L, rel=1e-9)


def test_rung2_time_rates_and_the_wrong_models_stall():
    case = line_case("line3", 4, model=RUNG2, amplitudes=(1e-4, 100.0))
    steps = (8, 16, 32)
    for scheme, order in (("backward-euler", 1.0), ("bdf2", 2.0)):
        err = [nodal_errors(case, np.linspace(case.t1, case.t2, n + 1), scheme, at="end")[1] for n in steps]
        assert abs(fit_rate([1 / n for n in steps], err) - order) <= 0.15, (scheme, err)
    for wrong in ("linear", "log-small-strain"):
        w = dataclasses.replace(case, problem=dataclasses.replace(case.problem, model=wrong))
        assert max(nodal_errors(w, np.linspace(case.t1, case.t2, 33), "bdf2", at="end")) > 0.1, wrong


def test_rung2_space_rate_with_quadratic_fields_on_linear_elements():
    s = spatial_study(lambda n: line_case("line2", n, model=RUNG2, amplitudes=(1e-4, 100.0), quadratic=True),
                      (4, 8, 16), L, 100)
    assert abs(s["rate_u"] - 2) <= 0.15 and abs(s["rate_c"] - 2) <= 0.15, s


@pytest.mark.parametrize("scheme", ["backward-euler", "bdf2"])
def test_rung2_keeps_its_content_in_a_closed_layer(scheme):
    """Σ m(y) = ∫ (c0 + c) λ − c0 dX is kept to round-off; the linear content is not."""
    p = _closed_layer()
    ops = NonlinearOperators(assemble_system(p), FiniteStrain1D(p), Newton())
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", MonotonicityWarning)
        ys = [s.y for _, s in integrate(p, np.geomspace(1.0, 2e3, 15) - 1.0, scheme)]
    total = np.array([ops.content((1.0, y)).sum() for y in ys])
    linear = np.array([(ops.capacity @ y).sum() for y in ys])
    assert np.abs(total - total[0]).max() <= 1e3 * EPS * np.abs(ops.content((1.0, ys[0]))).sum()
    assert np.abs(linear - linear[0]).max() > 1e-3 * abs(linear[0])


def test_the_linear_model_is_recovered_with_the_excess_switched_off():
    p = dataclasses.replace(layer(c_b=300.0, n_el=8), model=RUNG2)
    times = np.linspace(0.0, 2e3, 6)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", MonotonicityWarning)
        linear = [s.y for _, s in integrate(dataclasses.replace(p, model="linear"), times, "bdf2")]
        ops = NonlinearOperators(assemble_system(p), FiniteStrain1D(p, scale=0.0), Newton())
        for y, y_lin in zip(hand_stepping.states(ops, times, "bdf2"), linear):
            assert np.abs(y - y_lin).max() <= 1e3 * EPS * np.abs(y_lin).max()


def test_the_difference_from_the_linear_model_scales_as_the_load_squared():
    loads = 159.0 * np.array([0.01, 0.02, 0.04])
    times = np.linspace(0.0, 2e3, 21)
    diffs = []
    for cb in loads:
        p = layer(c_b=cb, n_el=16)
        runs = [[s.u for _, s in integrate(dataclasses.replace(p, model=m), times, capacity="lumped")]
                for m in ("linear", RUNG2)]
        diffs.append(max(np.abs(a - b).max() for a, b in zip(*runs)))
    assert abs(fit_rate(loads, diffs) - 2.0) <= 0.05, diffs


def test_finite_strain_is_refused_in_plane_stress_by_name():
    with pytest.raises(ValueError, match=r"model = 'finite-strain' is out of range for plane = 'stress': allowed"):
        Problem(rectangle(1e-3, 1e-3, 2, 2, "q4"), get("q4", dim=2), MAT, plane="stress",
                dirichlet=(Dirichlet("ux", "left", 0.0), Dirichlet("uy", "left", 0.0)), model=RUNG2)


def test_a_stretch_through_zero_stops_newton_with_its_step():
    """A sudden compressive traction of 5 E would need λ ≤ 0: refused by Newton, naming the step
    (the undrained response at 0+ by default; the first step if the load is met by it)."""
    p = dataclasses.replace(layer(c_b=0.0, traction=step(-5.0 * MAT.E), n_el=4), model=RUNG2)
    with pytest.raises(NewtonError, match=r"undrained response .*: the residual is not finite.*stretch"):
        list(integrate(p, [0.0, 20.0], capacity="lumped"))
    with pytest.raises(NewtonError, match=r"step 1 \(t = 20 s\): the residual is not finite.*stretch"):
        list(integrate(p, [0.0, 20.0], capacity="lumped", jump="smeared"))


@pytest.mark.parametrize("element", ["line2", "line3"])
def test_the_flux_and_the_stress_at_finite_strain_are_rung_2s(element):
    """Mid-way through swelling by c_b = 100 mol/m³ (strains of ~20 %): post.ion_flux is the
    flux per reference area −D (∂c/∂X) / λ and post.stress the first Piola stress
    P_el(λ) + χRTc, each against central differences of the interpolated fields inside a
    cell; the linear forms differ from them by more than 1 %, so dropping λ shows."""
    from hydrolab.post import interpolate, ion_flux, stress
    from hydrolab.verify.pairs.exact import neo_hookean
    m = Material()
    p = dataclasses.replace(layer(m, 2e-3, 6, element, c_b=100.0), model="finite-strain")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", MonotonicityWarning)
        *_, (t, s) = integrate(p, np.linspace(0.0, 2e3, 21), "backward-euler")
    x = np.array([[0.71e-3], [1.53e-3]])
    h = 1e-9
    d = lambda v: (interpolate(p.mesh, p.element, v, x + h) - interpolate(p.mesh, p.element, v, x - h)) / (2 * h)
    stretch = 1 + d(s.u)
    want = -m.D * d(s.c) / stretch
    got = ion_flux(p, s.c, x, u=s.u)[:, 0]
    assert np.abs(got - want).max() <= 1e-6 * np.abs(want).max()
    assert np.abs(stretch - 1).min() > 0.01                        # λ matters here
    c = interpolate(p.mesh, p.element, s.c, x)
    sigma = np.array([neo_hookean(lam) for lam in stretch]) + m.chi * m.RT * c
    assert np.abs(stress(p, s.u, s.c, x)[:, 0] - sigma).max() <= 1e-6 * np.abs(sigma).max()
    with pytest.raises(ValueError, match="u = None is out of range for model = 'finite-strain'"):
        ion_flux(p, s.c, x)
