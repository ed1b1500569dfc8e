"""Rung 2 (finite strain) in plane strain and on a body of revolution, against its own
manufactured data (``hydrolab/derive/manufactured_finite.py``, generated into
``hydrolab/verify/generated_mms_finite.py``): every load (body force, nominal traction on the
top, nominal flux on the right, ion source) is rung 2's, and every term of both equations is
active, at displacement gradients up to ~8 % and c up to ~0.3 c0.

The data are derived from the Cauchy stress σ = (μ(B − I) + Λ ln J I)/J + χRTc I and its Piola
transform P = JσF⁻ᵀ, a route of their own: the run-time laws (``hydrolab/derive/finite.py``)
differentiate the strain energy.  The first test compares the two routes pointwise; the rest
solve the problems.

Norm: the relative L2 error at the end time (:func:`hydrolab.verify.studies.errors`), fitted
over 8 × 8, 16 × 16 and 32 × 32 meshes of linear elements and 4 × 4, 8 × 8 and 16 × 16 of
quadratic ones (as :func:`hydrolab.verify.studies.plane_spatial_study`; T3's u is still short
of its rate on 4, 8, 16: 1.87 on the body of revolution).

Time steps of the spatial studies: the cases run over the first SPAN = 1/20 of the fields'
decay time T with BDF2, 8 steps for linear elements and 20 for quadratic ones (Δt = T/160 and
T/400).  BDF2's error here depends on Δt, not on the span (at Δt = T/16 it is 1.4e-3 over
[0, T] and 1.5e-3 over [0, T/4], Q9 8 × 8), and hardly on the mesh: doubling the steps moves
the finest errors by 2.8 % (c on Q4 32 × 32) and 1.1 % (c on Q9 16 × 16) or less, so the time
error is below a tenth of every finest spatial error, while the content's rate (the 1/Δt
terms) stays in every step.  The short span keeps the file's run time moderate: Newton solves
with a full tangent, three iterations a step.
"""
import dataclasses

import numpy as np
import pytest
import sympy as sp

from hydrolab.derive import manufactured as dm
from hydrolab.derive import manufactured_finite as mf
from hydrolab.fem.elements import ELEMENTS
from hydrolab.model import Material
from hydrolab.model import generated_finite as law
from hydrolab.verify import generated_mms as mms_plane
from hydrolab.verify import generated_mms_axi as mms_axi
from hydrolab.verify import generated_mms_finite as mms_finite
from hydrolab.verify.manufactured import FINITE_AMPLITUDES, plane_case
from hydrolab.verify.studies import SIDE, THEORY_TIME, errors, spatial_study, theory_space, time_study

RUNG2 = "finite-strain"
SPAN = 1 / 20                     # the spatial studies' span, a fraction of T
#: measured rates lie within 0.06 of theory; 0.15 as the linear model's 2D studies
#: (tests/test_convergence2d.py), the next term of the error expansion being one order higher
TOL = 0.15
LOADS = ("fx", "fy", "source", "top_tx", "top_ty", "right_flux")


def _case(element: str, n: int, plane: str = "strain", span: float = SPAN, model: str = RUNG2):
    """Rung 2's manufactured case over the first ``span`` of T, solved with ``model`` (rung 2's
    data whatever the model)."""
    case = plane_case(element, n, plane=plane, model=RUNG2)
    problem = case.problem if model == RUNG2 else dataclasses.replace(case.problem, model=model)
    return dataclasses.replace(case, problem=problem, t2=case.t1 + span * (case.t2 - case.t1))


def _steps(element: str) -> int:
    """The spatial studies' BDF2 steps over SPAN (module docstring)."""
    return 20 if ELEMENTS[element].order == 2 else 8


def _sizes(element: str) -> tuple:
    return (4, 8, 16) if ELEMENTS[element].order == 2 else (8, 16, 32)


def _prm(material: Material) -> dict:
    m = material
    return dict(L=SIDE, T=0.05 * SIDE**2 / m.D, U=FINITE_AMPLITUDES[0], C=FINITE_AMPLITUDES[1],
                E=m.E, nu=m.nu, c0=m.c0, RT=m.R * m.T, chi=m.chi, D=m.D)


@pytest.mark.parametrize("plane, convention", [("strain", "swelling"), ("axisymmetric", "printed")])
def test_the_cauchy_route_of_the_data_is_the_energy_route_of_the_code(plane, convention):
    """At random points and times, the data's P = JσF⁻ᵀ (five components), nominal flux and
    content equal the linear model's laws plus the run-time excesses of ∂W/∂F
    (``generated_finite.excess``) to round-off, and the excesses are not small."""
    m = Material(convention=convention)
    prm = _prm(m)
    subs = {getattr(dm, k): v for k, v in prm.items()}
    rng = np.random.default_rng(11)
    x, y, t = SIDE * (0.05 + 0.95 * rng.random(8)), SIDE * rng.random(8), prm["T"] * rng.random(8)
    at = lambda e: sp.lambdify((dm.x, dm.y, dm.t), sp.sympify(e).subs(subs), "numpy")(x, y, t) + 0 * x
    f = mf.fields(plane)
    big_f = mf.deformation_gradient(f, plane)
    p, q = mf.nominal_stress(big_f, f["c"]), mf.nominal_flux(big_f, f["c"])
    h = [at(big_f[0, 0] - 1), at(big_f[0, 1]), at(big_f[1, 0]), at(big_f[1, 1] - 1), at(big_f[2, 2] - 1)]
    c, g = at(f["c"]), [at(sp.diff(f["c"], v)) for v in (dm.x, dm.y)]
    ex = law.excess(*h, c, *g, m.lam, m.mu, m.chi * m.RT, m.c0)
    tr, osm = h[0] + h[3] + h[4], m.chi * m.RT * c
    shear = m.mu * (h[1] + h[2])
    linear = [m.lam * tr + 2 * m.mu * h[0] + osm, shear, shear, m.lam * tr + 2 * m.mu * h[3] + osm,
              m.lam * tr + 2 * m.mu * h[4] + osm]
    data = [at(p[0, 0]), at(p[0, 1]), at(p[1, 0]), at(p[1, 1]), at(p[2, 2])]
    scale = max(np.abs(a).max() for a in data)
    for k in range(5):
        assert np.abs(data[k] - linear[k] - ex["stress"][:, k]).max() <= 1e-12 * scale, k
    assert np.abs(ex["stress"]).max() > 0.02 * scale            # measured: 4-5 % of the largest P
    for k in range(2):
        flux = at(q[k])
        assert np.abs(flux - (-m.D * g[k] - m.D * ex["flux"][:, k])).max() <= 1e-12 * np.abs(flux).max(), k
    content = (m.c0 + c) * at(big_f.det()) - m.c0
    assert np.abs(content - (c + m.c0 * tr) - ex["content"]).max() <= 1e-12 * np.abs(content).max()


@pytest.mark.parametrize("plane", ["strain", "axisymmetric"])
def test_the_linear_model_cannot_meet_rung_2s_data(plane):
    """Each load of rung 2 differs from the linear model's (``generated_mms``,
    ``generated_mms_axi``) by more than 2.5 % of its size (measured: 2.8–23 %), and solved with the
    linear model rung 2's data give Q9 errors that do not converge: the 16 × 16 error is
    within 10 % of the 8 × 8 one and over ten times rung 2's own 8 × 8 error, so some 80 times
    its 16 × 16 error (measured: 100–200 times for u, 15–30 times for c)."""
    prm = _prm(Material())
    x, y = np.meshgrid(np.linspace(0.02, 1.0, 40) * SIDE, np.linspace(0.0, 1.0, 40) * SIDE)
    t = np.full_like(x, 0.02 * prm["T"])
    linear_module, suffix = (mms_plane, "_strain") if plane == "strain" else (mms_axi, "")
    for name in LOADS:
        lin = getattr(linear_module, name + suffix)(x, y, t, **prm)
        fin = getattr(mms_finite, f"finite_{name}_{mf.GEOMETRIES[plane]}")(x, y, t, **prm)
        assert np.abs(fin - lin).max() >= 0.025 * np.abs(lin).max(), name
    own = errors(_case("q9", 8, plane), _steps("q9"))
    wrong = [errors(_case("q9", n, plane, model="linear"), _steps("q9")) for n in (8, 16)]
    for field in ("u", "c"):
        assert wrong[1][field] >= 0.9 * wrong[0][field], (field, wrong)
        assert wrong[1][field] >= 10 * own[field], (field, wrong, own)


#: every element in plane strain; on a body of revolution one element of each order (the hoop
#: terms are the element's own otherwise: T3's axisymmetric rates, 1.95 and 1.99 on meshes 8,
#: 16, 32, are not run to keep the suite's time)
SPACE = [("q4", "strain"), ("t3", "strain"), ("q9", "strain"), ("t6", "strain"),
         ("q4", "axisymmetric"), ("q9", "axisymmetric")]


@pytest.mark.parametrize("element, plane", SPACE)
def test_spatial_rates_with_every_term_of_rung_2(element, plane):
    """L2 rates 2 (Q4, T3) and 3 (Q9, T6), u and c, within TOL (module docstring: the norm, the
    meshes, the steps)."""
    s = spatial_study(lambda n: _case(element, n, plane), _sizes(element), SIDE, _steps(element))
    order = theory_space(element)
    assert abs(s["rate_u"] - order) <= TOL and abs(s["rate_c"] - order) <= TOL, s


@pytest.mark.parametrize("element", ["q4", "q9"])
def test_the_spatial_studies_time_error_is_below_a_tenth_of_their_finest_error(element):
    """Doubling the steps on the 8 × 8 mesh moves its errors by less than a tenth of the finest
    error that the theoretical rate gives from the 8 × 8 one (the time error hardly depends on
    the mesh); measured: Q4 0.6 % (u) and 2.8 % (c), Q9 0.1 % and 0.6 %."""
    case, k = _case(element, 8), _steps(element)
    finest = 8 / max(_sizes(element))
    base, doubled = errors(case, k), errors(case, 2 * k)
    for field in ("u", "c"):
        bound = 0.1 * base[field] * finest ** theory_space(element)
        assert abs(base[field] - doubled[field]) <= bound, (field, base, doubled)


@pytest.mark.parametrize("scheme, steps", [("backward-euler", (8, 16, 32)), ("bdf2", (4, 8, 16))])
def test_time_orders_on_a_fine_q9_mesh(scheme, steps):
    """Over the whole span [0, T] on an 8 × 8 Q9 mesh: order 1 for backward Euler and 2 for
    BDF2 within TOL (measured 0.98 and 2.07 for u, 0.98 and 2.09 for c).  The mesh's spatial
    errors (3.5e-4 for u, 1.2e-4 for c) are a thirtieth of backward Euler's smallest errors
    and a quarter (u) and a tenth (c) of BDF2's (1.4e-3, 1.2e-3), but they hardly add to them:
    on a 16 × 16 mesh (spatial errors 8 times smaller) BDF2's errors at 16 steps are the same
    within 3.5 % and its fitted rates 2.09 for both fields."""
    s = time_study(_case("q9", 8, span=1.0), steps, scheme)
    order = THEORY_TIME[scheme]
    assert abs(s["rate_u"] - order) <= TOL and abs(s["rate_c"] - order) <= TOL, s
