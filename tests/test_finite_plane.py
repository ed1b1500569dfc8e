"""Rung 2 of the model ladder in 2D (plane strain, body of revolution): the derivation, the
consistent tangent, homogeneous free swelling against its algebraic equilibrium, the rollers
column against the 1D layer, objectivity, the small-load limit, the content a closed body keeps
and Newton's quadratic convergence.  (The manufactured solutions: test_finite_plane_mms.py.)"""
import dataclasses
import warnings

import numpy as np
import pytest
import sympy as sp
from scipy.optimize import brentq

from hydrolab.derive import finite
from hydrolab.fem.elements import get
from hydrolab.mesh import line, rectangle
from hydrolab.model import Material
from hydrolab.post import ion_content
from hydrolab.post.conserved import internal_forces
from hydrolab.post import fit_rate
from hydrolab.problem import Dirichlet, Problem, Traction, layer, ramp
from hydrolab.problem.finite_plane import FiniteStrain2D
from hydrolab.problem.system import assemble_system
from hydrolab.solve import MonotonicityWarning, integrate

RUNG2 = "finite-strain"
MAT = Material()
A = 1e-3
TAU = A**2 / MAT.D
ELEMENTS = ["q4", "q8", "q9", "t3", "t6"]
PLANES = ["strain", "axisymmetric"]
ROLLERS = (Dirichlet("ux", "left", 0.0), Dirichlet("uy", "bottom", 0.0))


def _square(element, plane, model=RUNG2, n=2, **kw):
    return Problem(rectangle(A, A, n, n, element), get(element), MAT, plane=plane, model=model, **kw)


def _run(p, times, **kw):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", MonotonicityWarning)
        return list(integrate(p, times, **kw))


def test_the_derivation_has_hookes_limit_van_t_hoff_and_frame_indifference():
    """The excesses are of second order in (H, c); the Cauchy stress of the osmotic part is
    χ RT c I exactly; P(QF) = Q P(F) for an in-plane rotation Q (numbers at a random F)."""
    ex = finite.excesses()
    rest = {v: 0 for v in finite.H + (finite.c, finite.g1, finite.g2)}
    for e in ex["stress"] + [ex["content"]] + ex["flux"]:          # zero with its gradient at rest
        assert sp.simplify(e.subs(rest)) == 0
        assert all(sp.simplify(sp.diff(e, v).subs(rest)) == 0 for v in rest)
    f = finite.deformation_gradient()
    osm = sp.Matrix(3, 3, lambda i, j: 0)
    for k, (i, j) in enumerate([(0, 0), (0, 1), (1, 0), (1, 1), (2, 2)]):
        osm[i, j] = finite.osmotic_stress()[k]
    at = dict(zip(finite.H, [sp.Rational(1, 7), sp.Rational(-2, 9), sp.Rational(3, 11), sp.Rational(1, 5),
                             sp.Rational(-1, 13)]))                  # exact, at a general F
    cauchy = (osm * f.T / f.det()).subs(at)
    assert sp.simplify(cauchy - finite.chirt * finite.c * sp.eye(3)) == sp.zeros(3, 3)
    rng = np.random.default_rng(3)
    values = dict(zip(finite.H, 0.2 * rng.standard_normal(5))) | {finite.lam: 1.2e5, finite.mu: 4.9e5}
    p_el = sp.Matrix([[finite.nominal_stress()[0], finite.nominal_stress()[1]],
                      [finite.nominal_stress()[2], finite.nominal_stress()[3]]])
    th = 0.7
    q = sp.Matrix([[np.cos(th), -np.sin(th)], [np.sin(th), np.cos(th)]])
    fr = q * f[:2, :2].subs(values)
    rotated = {finite.h11: fr[0, 0] - 1, finite.h12: fr[0, 1], finite.h21: fr[1, 0],
               finite.h22: fr[1, 1] - 1, finite.h33: values[finite.h33]}
    rotated |= {finite.lam: values[finite.lam], finite.mu: values[finite.mu]}
    gap = p_el.subs(rotated) - q * p_el.subs(values)
    assert max(abs(float(v)) for v in gap) <= 1e-9 * 4.9e5


def _random_state(ex, rng, strain=0.02):
    """Random nodal u (gradients of some 0.1) and c in [0, 100) mol/m³."""
    return np.concatenate([strain * A * rng.standard_normal(ex.n_u), 100 * rng.random(ex.n_c)])


@pytest.mark.parametrize("plane", PLANES)
@pytest.mark.parametrize("element", ELEMENTS)
def test_the_tangents_are_the_derivatives_of_the_excess_rows(element, plane):
    """Central differences with steps of 1e-6 of each field's size: truncation ~1e-12 and
    round-off ~1e-9 of a row's size, so 1e-6 is far above both and far below a wrong term."""
    p = _square(element, plane, dirichlet=ROLLERS)
    ex = FiniteStrain2D(p)
    y = _random_state(ex, np.random.default_rng(11))
    jac = {"equilibrium": ex.equilibrium_jacobian(y).toarray(), "diffusion": ex.diffusion_jacobian(y).toarray(),
           "content": ex.jacobian(y).toarray()}
    rows = {"equilibrium": ex.equilibrium, "diffusion": ex.diffusion, "content": ex}
    h = np.concatenate([np.full(ex.n_u, 1e-6 * 0.02 * A), np.full(ex.n_c, 1e-4)])
    for name, f in rows.items():
        fd = np.column_stack([(f(y + h[j] * e) - f(y - h[j] * e)) / (2 * h[j])
                              for j, e in enumerate(np.eye(y.size))])
        assert np.abs(fd - jac[name]).max() <= 1e-6 * np.abs(jac[name]).max(), name


def _free_stretch(c_b, n):
    """The stretch λ of free swelling in a bath c_b, from the principal Cauchy stress of the
    neo-Hookean solid (Holzapfel §6.5), σ = (μ(λ² − 1) + Λ ln J)/J − RT c_b = 0 with J = λⁿ
    (n = 2: plane strain, λ_z = 1; n = 3: a body free in every direction), on the branch that
    starts at λ = 1 (the stress has a largest value: a bath beyond it has no equilibrium)."""
    f = lambda s: (MAT.mu * (s * s - 1) + MAT.lam * np.log(s**n)) / s**n + MAT.chi * MAT.RT * c_b
    peak = max(np.linspace(1.0, 3.0, 2001), key=lambda s: f(s) - MAT.chi * MAT.RT * c_b)
    return brentq(f, 1.0, peak)


@pytest.mark.parametrize("plane,c_b", [("strain", 100.0), ("axisymmetric", 60.0)])
@pytest.mark.parametrize("element", ELEMENTS)
def test_free_swelling_reaches_the_algebraic_equilibrium_stretch(element, plane, c_b):
    """A square (plane strain: λ_x = λ_y = λ, λ_z = 1) or a cylinder (axisymmetric: free in r, z
    and the hoop: λ_r = λ_z = λ_θ = λ, a piece of a freely swelling sphere's state) on
    rollers in a bath c_b on its far sides: u = (λ − 1) X everywhere after 300 diffusion times.
    The linear model's strain is 20 % or more off."""
    p = _square(element, plane, dirichlet=ROLLERS + (Dirichlet("c", "right", c_b), Dirichlet("c", "top", c_b)))
    times = np.concatenate([[0.0], np.geomspace(1.0, 300 * TAU, 40)])
    (_, s), = _run(p, times)[-1:]
    stretch = _free_stretch(c_b, 2 if plane == "strain" else 3)
    u = s.u.reshape(-1, 2)
    assert np.abs(u - (stretch - 1) * p.mesh.nodes).max() <= 1e-9 * (stretch - 1) * A
    assert np.abs(s.c - c_b).max() <= 1e-9 * c_b
    (_, lin), = _run(dataclasses.replace(p, model="linear"), times)[-1:]
    assert np.abs(lin.u.reshape(-1, 2)[:, 0]).max() / A <= 0.8 * (stretch - 1)


@pytest.mark.parametrize("element,line_element", [("q4", "line2"), ("q9", "line3")])
def test_the_rollers_column_is_the_1d_layer_at_finite_strain(element, line_element):
    """A column on rollers at both sides (u_x = 0), fixed below, in a bath on top: uniaxial
    strain along y, F = diag(1, λ, 1), so J = λ and J C⁻¹ = 1/λ along y: the 1D layer's rung 2,
    to round-off, at every step (a traction on top as well)."""
    n = 6
    col = Problem(rectangle(0.2 * A, A, 1, n, element), get(element), MAT, model=RUNG2,
                  dirichlet=(Dirichlet("ux", "left", 0.0), Dirichlet("ux", "right", 0.0),
                             Dirichlet("uy", "bottom", 0.0), Dirichlet("c", "top", 200.0)),
                  tractions=(Traction("top", (0.0, ramp(-5e4, duration=TAU))),))
    lay = dataclasses.replace(layer(MAT, A, n, line_element, c_b=200.0, traction=ramp(-5e4, duration=TAU)),
                              model=RUNG2)
    times = np.concatenate([[0.0], np.geomspace(0.01 * TAU, 10 * TAU, 30)])
    y = col.mesh.nodes[:, 1]
    left = np.isclose(col.mesh.nodes[:, 0], 0.0)
    order = np.argsort(y[left])
    for (_, s2), (_, s1) in zip(_run(col, times), _run(lay, times)):
        u2 = s2.u.reshape(-1, 2)[left, 1][order]
        assert np.abs(u2 - s1.u).max() <= 1e-10 * np.abs(s1.u).max()
        assert np.abs(s2.c[left][order] - s1.c).max() <= 1e-10 * 200.0


def _transient(element="q9", n=3, c_b=150.0, model=RUNG2, steps=6):
    """A square on rollers half way to swelling in a bath on its far sides: a state with
    every gradient non-uniform."""
    p = _square(element, "strain", model=model, n=n,
                dirichlet=ROLLERS + (Dirichlet("c", "right", c_b), Dirichlet("c", "top", c_b)))
    (_, s), = _run(p, np.linspace(0.0, 0.05 * TAU, steps + 1))[-1:]
    return p, s


def test_a_rigid_rotation_changes_no_content_and_rotates_the_forces():
    """u' = Q(X + u) − X, c' = c for an in-plane rotation Q by 0.6 rad: rung 2's content and
    diffusion row are unchanged and its internal forces rotate (P(QF) = Q P(F)), to
    round-off; the linear model's do not (its strain is not objective)."""
    p, s = _transient()
    x = p.mesh.nodes
    q = np.array([[np.cos(0.6), -np.sin(0.6)], [np.sin(0.6), np.cos(0.6)]])
    u = s.u.reshape(-1, 2)
    u_rot = (x + u) @ q.T - x
    system = assemble_system(p)
    ex = FiniteStrain2D(p)
    total = ion_content(p, u, s.c)
    assert abs(ion_content(p, u_rot, s.c) - total) <= 1e-12 * MAT.c0 * A**2
    f, f_rot = (internal_forces(system, v, s.c).reshape(-1, 2) for v in (u, u_rot))
    assert np.abs(f_rot - f @ q.T).max() <= 1e-9 * np.abs(f).max()
    diffusion = lambda v: system.K_c @ s.c + ex.diffusion(np.concatenate([np.ravel(v), s.c]))
    assert np.abs(diffusion(u_rot) - diffusion(u)).max() <= 1e-9 * np.abs(diffusion(u)).max()
    lin = dataclasses.replace(p, model="linear")
    lin_system = assemble_system(lin)
    g, g_rot = (internal_forces(lin_system, v, s.c).reshape(-1, 2) for v in (u, u_rot))
    assert np.abs(g_rot - g @ q.T).max() >= 0.1 * np.abs(g).max()


@pytest.mark.parametrize("other", ["linear", "log-small-strain"])
def test_at_small_loads_rung_2_tends_to_the_lower_rungs_as_the_load_squared(other):
    """The bath concentration halved three times: the largest difference of u and of c between
    rung 2 and the linear model (rung 1) falls like the load squared (the excesses are of
    second order), the fitted exponent within 0.1 of 2."""
    loads, du, dc = [8.0, 4.0, 2.0, 1.0], [], []
    for c_b in loads:
        _, s2 = _transient(c_b=c_b, steps=3)
        _, s1 = _transient(c_b=c_b, steps=3, model=other)
        du.append(np.abs(s2.u - s1.u).max())
        dc.append(np.abs(s2.c - s1.c).max())
    assert abs(fit_rate(loads, du) - 2.0) <= 0.1, du
    assert abs(fit_rate(loads, dc) - 2.0) <= 0.1, dc


@pytest.mark.parametrize("plane", PLANES)
def test_a_closed_body_under_load_keeps_its_content(plane):
    """No flux anywhere, a Gaussian of ions inside, a traction ramped on top: ∫ ((c0 + c) J − c0)
    stays its first value to round-off at every step (the diffusion row sums to zero over the
    nodes, and Newton's last residual is quadratically small)."""
    centre = np.array([0.5 * A, 0.5 * A])
    p = _square("q9", plane, n=3, dirichlet=ROLLERS,
                tractions=(Traction("top", (0.0, ramp(-1e5, duration=TAU))),),
                initial_c=lambda xy: 150.0 * np.exp(-np.sum((xy - centre) ** 2, axis=1) / (0.3 * A) ** 2))
    states = _run(p, np.linspace(0.0, 2 * TAU, 9))
    amounts = [ion_content(p, s.u, s.c) for _, s in states]
    reference = MAT.c0 * (A**2 if plane == "strain" else np.pi * A**3)
    assert np.ptp(amounts) <= 1e-12 * reference
    assert np.abs(states[-1][1].u).max() > 0.01 * A                    # a finite deformation


def test_full_newton_converges_quadratically_and_chord_linearly():
    """The logged relative updates δ_k of two steps at finite strain, wherever 1e-9 < δ_k < 1e-2
    (near the root, above round-off): full Newton squares them, δ_{k+1} ≤ 10 δ_k² (measured:
    0.2–0.3 δ_k²); the chord method (its tangent of the step's first iterate) only shrinks
    them by a factor, δ_{k+1} > 10 δ_k² (measured 0.01–0.1 δ_k)."""
    for method, quadratic in [("full", True), ("chord", False)]:
        p = _square("q4", "strain", n=3,
                    dirichlet=ROLLERS + (Dirichlet("c", "right", 120.0), Dirichlet("c", "top", 120.0)))
        log = []
        _run(p, [0.0, 2 * TAU, 4 * TAU], newton=method, log=log)
        pairs = [(a, b) for r in log for a, b in zip(r["updates"], r["updates"][1:]) if 1e-9 < a < 1e-2]
        assert len(pairs) >= 3, log
        assert [b <= 10 * a * a for a, b in pairs] == [quadratic] * len(pairs), (method, pairs)


def _strips(model, start):
    """A free plate (pinned against rigid motion on its symmetry lines) whose left and right
    quarters start at c = 300 mol/m³: RT c = 0.74 MPa, above μ = 0.49 MPa."""
    rich = lambda xy: np.where(np.abs(xy[:, 0] - 0.5 * A) >= 0.25 * A, 300.0, 0.0)
    return Problem(rectangle(A, 0.5 * A, 8, 4, "q4"), get("q4"), MAT, model=model,
                   initial_c=rich, initial_equilibrium=start,
                   dirichlet=(Dirichlet("ux", "left", 0.0), Dirichlet("uy", "bottom", 0.0)))


def test_a_drained_start_beyond_the_networks_strength_is_refused_by_newton_naming_the_bound():
    """The drained start holds c = 300 on free corners: no rung-2 equilibrium exists (the
    biaxial Cauchy stress of the neo-Hookean solid in plane strain, μ(1 − x) − Λ x ln x with
    x = 1/λ², peaks at μ + Λ e^−(1 + μ/Λ) = 1.002 μ = RT · 198.5 mol/m³); Newton says so and
    names the undrained start."""
    from hydrolab.solve import NewtonError
    with pytest.raises(NewtonError, match=r"initial state .*μ/RT = 198\.1 mol/m³.*initial_equilibrium = 'undrained'"):
        _run(_strips(RUNG2, "drained"), [0.0, TAU])


@pytest.mark.parametrize("model", ["linear", "log-small-strain", RUNG2])
def test_the_undrained_start_keeps_each_points_content_and_is_in_equilibrium(model):
    """initial_equilibrium = 'undrained': the body starts undeformed with the given c and takes
    its equilibrium at once with the content kept: ∫ content equals ∫ c_initial (J = 1 at the
    start) to round-off, the internal forces vanish at the free dofs, and c falls where the
    strips swell (the drained start keeps c = 300 there)."""
    p = _strips(model, "undrained")
    (_, s0), = _run(p, [0.0, 1.0])[:1]
    system = assemble_system(p)
    c_given = system.initial_c()
    assert abs(ion_content(p, s0.u, s0.c) - ion_content(p, 0 * s0.u, c_given)) <= 1e-12 * MAT.c0 * A**2
    f = internal_forces(system, s0.u, s0.c)
    free = np.setdiff1d(np.arange(f.size), system.fixed()[system.fixed() < f.size])
    assert np.abs(f[free]).max() <= 1e-9 * MAT.RT * 300.0 * A
    assert s0.c.max() < 0.9 * 300.0 and np.abs(s0.u).max() > 0.01 * A


def test_a_bad_initial_equilibrium_is_refused_by_name():
    with pytest.raises(ValueError, match=r"initial_equilibrium = 'wet' is out of range: allowed one of \('drained', 'undrained'\)"):
        _strips("linear", "wet")


def test_a_scene_says_its_initial_equilibrium_and_a_bad_one_is_refused_by_key(tmp_path):
    from hydrolab.course.examples import SCENES
    from hydrolab.io import Scene
    text = (SCENES / "example4_symmetric_load.toml").read_text()
    assert "[initial]\n" in text
    for value, ok in [("undrained", True), ("soaked", False)]:
        path = tmp_path / f"{value}.toml"
        path.write_text(text.replace("[initial]\n", f'[initial]\nequilibrium = "{value}"\n'))
        if ok:
            assert Scene.from_toml(path).problem.initial_equilibrium == "undrained"
        else:
            with pytest.raises(ValueError, match=r"initial.equilibrium: 'soaked' is out of range: allowed one of \['drained', 'undrained'\]"):
                Scene.from_toml(path)


@pytest.mark.parametrize("element", ["q4", "q9"])
def test_a_free_sphere_swells_to_the_algebraic_stretch(element):
    """A sphere (a quarter disc in (r, z), axisymmetric) in a bath c_b = 60 mol/m³ on its
    surface, u_r = 0 on the axis and u_z = 0 on the equator: after 300 diffusion times
    u = (λ − 1) X with λ the root of the principal Cauchy stress, J = λ³ (on the curved cells
    the state is still linear in X, so every element holds it up to Newton's tolerance)."""
    from hydrolab.mesh import quarter_disc
    mesh = quarter_disc(A, 3, element)
    p = Problem(mesh, get(element), MAT, plane="axisymmetric", model=RUNG2,
                dirichlet=(Dirichlet("ux", "axis", 0.0), Dirichlet("uy", "equator", 0.0),
                           Dirichlet("c", "surface", 60.0)))
    (_, s), = _run(p, np.concatenate([[0.0], np.geomspace(1.0, 300 * TAU, 40)]))[-1:]
    stretch = _free_stretch(60.0, 3)
    assert np.abs(s.u.reshape(-1, 2) - (stretch - 1) * mesh.nodes).max() <= 1e-9 * (stretch - 1) * A
    assert np.abs(s.c - 60.0).max() <= 1e-9 * 60.0


def test_hydrolab_run_on_rung_2_names_its_model_and_does_not_warn(tmp_path, capsys):
    """Example 3 (a small traction: every rung within 0.3 % of rung 2) on rung 2, its first 6
    geometric steps: the run says its model and the linearisation measures, and warns of
    nothing."""
    from hydrolab import cli
    from hydrolab.course.examples import SCENES
    path = tmp_path / "ex3.toml"
    text = (SCENES / "example3_traction.toml").read_text()
    assert "n_steps = 40" in text
    path.write_text('model = "finite-strain"\n' + text.replace("n_steps = 40", "n_steps = 6"))
    assert cli.main(["run", str(path), "--out", str(tmp_path / "out"), "--quiet"]) == 0
    out, err = capsys.readouterr()
    assert "model = 'finite-strain'" in out and "from rung 2 (finite-strain)" in out
    assert "warning" not in out + err


@pytest.mark.parametrize("model", ["linear", RUNG2])
def test_adaptive_bdf2_starts_from_the_same_undrained_state(model):
    """integrate_adaptive shares the start: its first state equals integrate's, bit for bit."""
    from hydrolab.solve import integrate_adaptive
    p = _strips(model, "undrained")
    (_, fixed), = _run(p, [0.0, 1.0])[:1]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", MonotonicityWarning)
        _, adaptive = next(iter(integrate_adaptive(p, TAU, tol=1e-4)))
    assert np.array_equal(adaptive.u, fixed.u) and np.array_equal(adaptive.c, fixed.c)


def test_selective_integration_is_refused_on_rung_2_by_name():
    with pytest.raises(ValueError, match=r"integration = 'selective' is out of range for model = 'finite-strain'"):
        _square("q4", "strain", dirichlet=ROLLERS, integration="selective")
    _square("q4", "strain", model="log-small-strain", dirichlet=ROLLERS, integration="selective")
