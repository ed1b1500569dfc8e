import math

import pytest

from hydrolab import Material
from hydrolab.problem import layer


def test_derived_moduli_invert_to_table1():
    """λ and μ recover Table 1's E and ν through the inverse relations E = μ(3λ+2μ)/(λ+μ),
    ν = λ/(2(λ+μ)), and the bulk and constrained moduli satisfy K = E/(3(1−2ν)),
    λ+2μ = 2μ(1−ν)/(1−2ν) (any elasticity text, e.g. Sadd, Elasticity, Table 4.1)."""
    m = Material()
    lam, mu = m.lam, m.mu
    assert mu * (3 * lam + 2 * mu) / (lam + mu) == pytest.approx(1.08e6, rel=1e-14)
    assert lam / (2 * (lam + mu)) == pytest.approx(0.1, rel=1e-14)
    assert m.bulk == pytest.approx(1.08e6 / (3 * (1 - 2 * 0.1)), rel=1e-14)
    assert m.oedometric == pytest.approx(2 * mu * (1 - 0.1) / (1 - 2 * 0.1), rel=1e-14)
    # MODEL.md: RT c0 ≈ 0.394 MPa, rounded to the digits given there
    assert abs(m.RTc0 / 1e6 - 0.394) < 5e-4


def test_default_convention_swells():
    assert Material().convention == "swelling" and Material().chi == -1.0


@pytest.mark.parametrize("name, value, allowed", [
    ("E", 0.0, "> 0"), ("E", -1.0, "> 0"), ("D", 0.0, "> 0"), ("c0", -5.0, "> 0"),
    ("T", 0.0, "> 0"), ("E", math.nan, "> 0"), ("nu", 0.5, "-1 < nu < 0.5"),
    ("nu", -1.0, "-1 < nu < 0.5"), ("nu", math.nan, "-1 < nu < 0.5"),
    ("convention", "other", "printed"),
])
def test_invalid_values_are_refused_with_name_value_and_range(name, value, allowed):
    with pytest.raises(ValueError) as err:
        Material(**{name: value})
    msg = str(err.value)
    assert msg.startswith(f"{name} = ") and repr(value) in msg and allowed in msg


def test_printed_convention_refused_past_its_bound():
    # RT c0 > λ + 2μ: c0 chosen 10 % past the bound
    m0 = Material(convention="printed")
    c0 = 1.1 * m0.oedometric / m0.RT
    bad = Material(convention="printed", c0=c0)
    with pytest.raises(ValueError, match="ill-posed.*RT\\*c0"):
        bad.effective_diffusivity()
    with pytest.raises(ValueError, match="ill-posed"):
        layer(bad, c_b=1.0)                 # refused before any assembly
    Material(convention="swelling", c0=c0).effective_diffusivity()   # the other convention is fine


@pytest.mark.parametrize("convention", ["swelling", "printed"])
def test_the_swelling_strain_is_the_strain_a_free_layer_takes(convention):
    """A layer free of load drained to c_b for many diffusion times: every cell's strain is
    the material's swelling strain times c_b/c0 (the stationary state of the coupled run, not
    the formula), and the storage is 1 plus it."""
    import numpy as np
    from hydrolab.problem import layer
    from hydrolab.solve.integrate import integrate
    m = Material(convention=convention)
    p = layer(m, 1e-3, 8, c_b=2.0)
    times = np.concatenate([[0.0], np.geomspace(1.0, 200 * 1e-6 / m.D, 60)])
    last = list(integrate(p, times, capacity="lumped"))[-1][1]
    strain = np.diff(np.ravel(last.u)) / np.diff(p.mesh.nodes[:, 0])
    assert np.allclose(strain, m.swelling_strain * 2.0 / m.c0, rtol=1e-9, atol=0)
    assert m.storage(m.oedometric) == 1.0 + m.swelling_strain
