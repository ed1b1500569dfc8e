"""Biot's surface instability of a gel swelling on a rigid base: the half-space's dispersion
relation derived with sympy (hydrolab/derive/surface.py), and rung 2's drained tangent losing
positive definiteness at the stretch it predicts, at the rates of the elements; the linear
model's tangent never does."""
import numpy as np
import pytest
import sympy as sp
from scipy.optimize import brentq

from hydrolab.derive import surface
from hydrolab.model import Material
from hydrolab.post import fit_rate
from hydrolab.verify import surface_instability as si

MAT = Material()
VALUES = {surface.lam_s: MAT.lam, surface.mu_s: MAT.mu}


@pytest.fixture(scope="module")
def critical():
    """Biot's critical swelling stretch of the half-space, Table 1's constants."""
    condition = surface.surface_condition(VALUES)
    return brentq(lambda s: condition(s).real, 1.2, 2.5, xtol=1e-13)


def test_the_dispersion_relation_has_the_neo_hookean_factor_and_a_real_root(critical):
    """det M(q) = 0 factors as (q² − 1)(…): one decay rate is k itself, as for every
    neo-Hookean solid; the surface condition is real along its real axis, positive at small
    swelling (the unswollen layer is stable) and changes sign once, at λ_c ≈ 1.55, whose bath
    lies below the plane-strain free-swelling bound (RT c ≈ μ)."""
    _, det = surface.characteristic()
    q = sp.Symbol("q")
    assert sp.simplify(det.subs(q, 1)) == 0 and sp.simplify(det.subs(q, -1)) == 0
    condition = surface.surface_condition(VALUES)
    values = [condition(s) for s in np.linspace(1.01, 2.4, 40)]
    assert max(abs(v.imag) for v in values) <= 1e-12 * max(abs(v) for v in values)
    signs = np.sign([v.real for v in values])
    assert signs[0] > 0 and np.count_nonzero(np.diff(signs)) == 1
    assert 1.5 < critical < 1.6
    assert si.bath_for(critical, MAT) < MAT.mu / MAT.RT


def test_the_balance_is_the_1d_layers_free_swelling():
    """surface.balance() (P_YY = 0 of the effective energy) is the layer's P_el(λ) = RT c_b."""
    s = 1.37
    p = float(surface.balance().subs(VALUES).subs(surface.stretch, s))
    assert p == pytest.approx(MAT.chi * MAT.RT * si.bath_for(s, MAT), rel=1e-13)


@pytest.mark.parametrize("element,rate", [("q4", 2.0), ("q9", 4.0)])
def test_the_finite_strain_layer_loses_definiteness_at_biots_stretch(element, rate, critical):
    """A layer four times as deep as its half-wavelength: the stretch at which the drained
    tangent's smallest eigenvalue reaches zero is above λ_c (the discrete layer is stiffer) and
    tends to it as h^(2p), the order of an eigenvalue of elements of degree p (rate within
    0.3); on the finest mesh within 2e-2 (Q4) and 1e-4 (Q9) of Biot's value."""
    gaps = [si.critical_stretch(n, element) - critical for n in (2, 4, 8)]
    assert all(g > 0 for g in gaps)
    assert abs(fit_rate([2, 4, 8], gaps) + rate) <= 0.3, gaps
    assert gaps[-1] <= {"q4": 2e-2, "q9": 1e-4}[element]


def test_the_linear_models_tangent_never_loses_definiteness(critical):
    """The linear model's tangent is K_s whatever the swelling (the same matrix, entry for
    entry, at no swelling and at twice Biot's stretch) and positive definite; rung 2's at 1.9 is
    not."""
    k = lambda s: si.tangent(*si.layer(s, 4, "q9", model="linear"))
    small, large = k(1.0), k(2 * critical)
    assert (small != large).nnz == 0 and si.smallest_eigenvalue(small) > 0
    assert si.smallest_eigenvalue(si.tangent(*si.layer(1.9, 4, "q9"))) < 0
