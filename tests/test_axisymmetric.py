"""Axisymmetric (r–z) elements: the sympy ring integrals against the numeric kernels, the
null space of the body of revolution, the cylinder patch test, manufactured rates for every
element in space and in time, conservation, the axis and the well-posedness guard."""
import dataclasses

import numpy as np
from pathlib import Path

from pages import flat

import pytest
import sympy as sp
from scipy.integrate import quad

from hydrolab import Material
from hydrolab.derive import axisymmetric as ax
from hydrolab.derive.manufactured import E, nu
from hydrolab.fem import kernels
from hydrolab.fem.elements import CELLS, ELEMENTS, get
from hydrolab.fem.geometry import geometry
from hydrolab.mesh import rectangle
from hydrolab.post import ion_content
from hydrolab.post.plates import plate_displacements
from hydrolab.problem import Dirichlet, Problem, assemble_system, rollers, step
from hydrolab.problem.conditions import plate
from hydrolab.solve import integrate
from hydrolab.verify import THEORY_TIME, theory_space
from hydrolab.verify.manufactured import L
from hydrolab.verify.manufactured_axi import axisymmetric_case
from hydrolab.verify.studies import spatial_study, time_study

pytestmark = pytest.mark.xdist_group("test_axisymmetric")  # one worker: module set-ups made once

EPS = np.finfo(float).eps
TRACE = (1.0, 1.0, 0.0, 1.0)
C_SYM = ax.elasticity_matrix().subs({E: 1, nu: sp.Rational(1, 4)})
C_NUM = np.array(C_SYM.evalf(), dtype=float)


def cell(name, r0=0.5, a=1.0, b=0.5):
    """The affine cell of :func:`hydrolab.derive.axisymmetric.cell_integrals`, (1, nen, 2)."""
    ref = np.asarray(ELEMENTS[name].nodes, float)
    if ELEMENTS[name].reference == "quad":
        return np.column_stack([r0 + a * (ref[:, 0] + 1) / 2, b * (ref[:, 1] + 1) / 2])[None]
    return np.column_stack([r0 + a * ref[:, 0], b * ref[:, 1]])[None]


def numeric(name, degree):
    g = geometry(ELEMENTS[name], cell(name), degree, axisymmetric=True)
    return {"stiffness": kernels.diffusion(g)[0], "mass": kernels.mass(g)[0],
            "coupling": kernels.coupling(g, TRACE)[0], "elastic": kernels.elastic(g, C_NUM)[0]}


@pytest.fixture(scope="module", params=CELLS[2])
def exact(request):
    name = request.param
    out = ax.cell_integrals(name, sp.Rational(1, 2), sp.Integer(1), sp.Rational(1, 2), C_SYM)
    return name, {k: np.array(v.evalf(), dtype=float) for k, v in out.items()}


def test_polynomial_ring_integrals_are_exact_with_the_assembly_rule(exact):
    """∫∇N·∇N 2πr, ∫NN 2πr and ∫B_vN 2πr are polynomials of degree ≤ 2p + 1 on an affine
    cell: the assembly's rule (degree 2p + 1) gives sympy's values to round-off."""
    name, ref = exact
    got = numeric(name, 2 * ELEMENTS[name].order + 1)
    for key in ("stiffness", "mass", "coupling"):
        assert np.abs(got[key] - ref[key]).max() <= 1e3 * EPS * np.abs(ref[key]).max(), key


def test_hoop_term_converges_to_the_exact_logarithms(exact):
    """K_s's hoop–hoop part ∫ N_a N_b / r has logarithms: Gauss converges geometrically
    (the pole r = 0 lies at ξ = −2 here, rate (2 + √3)^(−2n)), so raising the degree from
    2p + 1 to 16 must cut the error below 1e-9 and the rule of the assembly is within 1 %."""
    name, ref = exact
    errs = [np.abs(numeric(name, d)["elastic"] - ref["elastic"]).max() / np.abs(ref["elastic"]).max()
            for d in (2 * ELEMENTS[name].order + 1, 8, 16)]
    assert errs[0] < 1e-2 and errs[2] < 1e-9 and errs[0] > errs[1] > errs[2]


@pytest.mark.parametrize("name", CELLS[2])
def test_only_the_axial_translation_is_free(name):
    """K_s of a ring cell: symmetric, u_z = const costs nothing, u_r = const strains only the
    hoop, with the energy uᵀKu = 2π (λ+2μ) ∫ dA / r (> 0: a body of revolution has no rigid
    radial motion), here 2π C_θθ ∫ dA / r computed by scipy's adaptive quadrature."""
    k = numeric(name, 16)["elastic"]
    assert np.abs(k - k.T).max() <= 1e3 * EPS * np.abs(k).max()
    nen = ELEMENTS[name].nen
    uz, ur = np.tile([0.0, 1.0], nen), np.tile([1.0, 0.0], nen)
    assert np.abs(k @ uz).max() <= 1e3 * EPS * np.abs(k).max()
    r0, a, b = 0.5, 1.0, 0.5
    if ELEMENTS[name].reference == "quad":
        area_over_r = b * np.log((r0 + a) / r0)
    else:
        area_over_r = quad(lambda s: a * b * (1 - s) / (r0 + a * s), 0, 1, epsabs=0, epsrel=1e-13)[0]
    assert ur @ k @ ur == pytest.approx(2 * np.pi * C_NUM[3, 3] * area_over_r, rel=1e-9)


@pytest.mark.parametrize("name", CELLS[2])
def test_drained_cylinder_under_a_plate_is_exact(name):
    """A cylinder of radius a pressed by a plate with force F, drained: σ_zz = F/(πa²), so
    ε_zz = σ/E and u_r = −ν σ r / E: linear fields, exact on every element (the hoop strain
    u_r / r is constant)."""
    a, h, force = 1e-3, 0.5e-3, -1.0
    m = Material()
    p = Problem(rectangle(a, h, 6, 3, name), get(name), m, plane="axisymmetric",
                dirichlet=rollers("left", "bottom") + (Dirichlet("c", "right", 0.0),),
                plates=(plate("top", "uy", force),))
    (_, s), = list(integrate(p, [0.0, 1.0]))[:1]
    sig = force / (np.pi * a**2)
    assert plate_displacements(assemble_system(p), s.u)[0] == pytest.approx(sig / m.E * h, rel=1e-12)
    r = p.mesh.nodes[:, 0]
    assert np.abs(s.u[:, 0] + m.nu * sig / m.E * r).max() <= 1e-12 * m.nu * abs(sig) / m.E * a


SPACE = [("q4", "swelling"), ("t3", "swelling"), ("q9", "swelling"), ("t6", "swelling"), ("q8", "swelling"),
         ("q4", "printed"), ("q9", "printed")]


@pytest.mark.parametrize("element, convention", SPACE)
def test_manufactured_spatial_rates(element, convention):
    """L2 errors of u and c on 3 meshes, BDF2 with enough steps that time is under a tenth
    of the error (200 linear, 400 quadratic: at most 1.3 % of the 16 × 16 error, measured
    against 3200 steps): the fitted rate is order + 1 within 0.15."""
    quadratic = ELEMENTS[element].order == 2
    s = spatial_study(lambda n: axisymmetric_case(element, n, convention),
                      (4, 8, 16) if quadratic else (8, 16, 32), L, 400 if quadratic else 200)
    assert abs(s["rate_u"] - theory_space(element)) <= 0.15
    assert abs(s["rate_c"] - theory_space(element)) <= 0.15
    if (element, convention) == ("q8", "swelling"):                       # the architecture page's figures
        readme = flat("architecture")
        assert f"{s['rate_u']:.2f} and {s['rate_c']:.2f} axisymmetric" in readme


@pytest.mark.parametrize("scheme", ["backward-euler", "bdf2"])
def test_manufactured_time_rates(scheme):
    s = time_study(axisymmetric_case("q9", 16), (4, 8, 16, 32), scheme)
    assert abs(s["rate_u"] - THEORY_TIME[scheme]) <= 0.15
    assert abs(s["rate_c"] - THEORY_TIME[scheme]) <= 0.15


def test_closed_cylinder_keeps_its_ion_content():
    """No flux anywhere, a sudden plate force and a non-uniform start: ∫(c + c0 ε_v) 2πr,
    ε_v with the hoop strain, is kept to round-off."""
    m = Material()
    p = Problem(rectangle(1e-3, 1e-3, 6, 6, "q9"), get("q9"), m, plane="axisymmetric",
                dirichlet=rollers("left", "bottom"), plates=(plate("top", "uy", step(-1.0)),),
                initial_c=lambda xy: 10.0 * (xy[:, 0] < 0.5e-3))
    contents = [ion_content(p, s.u, s.c) for _, s in integrate(p, [0.0, 10.0, 1e3, 1e4])]
    # exact in exact arithmetic; each of the 4 solves (the undrained start and 3 steps) is
    # backward stable with |ΔA| ≤ γ_3n |L||D||Lᵀ| (Higham, Accuracy and Stability, §9.3 and
    # §11.1), so the content moves by at most about 4 · 3n ε, n the unknowns
    n = 3 * p.mesh.n_nodes
    assert np.ptp(contents) <= 4 * 3 * n * EPS * np.abs(contents).max()


def test_axis_refusals_and_every_rung_accepted():
    mesh = rectangle(1e-3, 1e-3, 2, 2, "q4")
    kw = dict(plane="axisymmetric")
    with pytest.raises(ValueError, match="on the axis r = 0 .* u_r free"):
        Problem(mesh, get("q4"), Material(), dirichlet=rollers("bottom"), **kw)
    for model in ("log-small-strain", "finite-strain"):          # every rung of the ladder
        Problem(mesh, get("q4"), Material(), dirichlet=rollers("left", "bottom"), model=model, **kw)
    shifted = dataclasses.replace(mesh, nodes=mesh.nodes - [0.5e-3, 0.0])
    with pytest.raises(ValueError, match="r = x = -0.0005"):
        Problem(shifted, get("q4"), Material(), dirichlet=rollers("left", "bottom"), **kw)


def test_guard_judges_the_body_of_revolution():
    """"printed" with K = λ+2μ/3 < RT c0 < λ+μ: a free plane-strain plate is well posed, the
    same cross-section as a body of revolution is not (its free modulus is the 3D bulk K)."""
    m0 = Material(convention="printed")
    target = 0.5 * (m0.bulk + m0.plane_strain_bulk)
    m = Material(convention="printed", c0=target / m0.RT)
    mesh = rectangle(1e-3, 1e-3, 4, 4, "q4")
    Problem(mesh, get("q4"), m, dirichlet=rollers("left", "bottom"))
    with pytest.raises(ValueError, match="ill-posed"):
        Problem(mesh, get("q4"), m, dirichlet=rollers("left", "bottom"), plane="axisymmetric")


def test_rung_1_on_a_body_of_revolution_keeps_its_content():
    """A closed cylinder with a Gaussian of ions and a pressure ramped on its top, rung 1:
    ∫ ((c0 + c)(1 + ε_v) − c0) 2πr dA, ε_v with the hoop strain, stays its first value to
    round-off at every step."""
    import numpy as np
    from hydrolab.post import ion_content
    from hydrolab.problem import Pressure, ramp
    from hydrolab.solve import integrate
    a = 1e-3
    m = Material()
    p = Problem(rectangle(a, a, 4, 4, "q9"), get("q9"), m, dirichlet=rollers("left", "bottom"),
                plane="axisymmetric", model="log-small-strain",
                pressures=(Pressure("top", ramp(1e5, duration=a**2 / m.D)),),
                initial_c=lambda xy: 150.0 * np.exp(-np.sum((xy - 0.5 * a) ** 2, axis=1) / (0.3 * a) ** 2))
    amounts = [ion_content(p, s.u, s.c) for _, s in integrate(p, np.linspace(0.0, 2 * a**2 / m.D, 9),
                                                              capacity="lumped")]
    assert np.ptp(amounts) <= 1e-12 * m.c0 * np.pi * a**3
