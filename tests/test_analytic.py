"""The exact series satisfy their PDE and boundary conditions (checked by finite differences)."""
import numpy as np
import pytest

from hydrolab import Material
from hydrolab.verify import analytic
from hydrolab.verify.analytic import SHORT_TIME, cosine_series, image_series

L = 1e-3


@pytest.mark.parametrize("convention", ["swelling", "printed"])
@pytest.mark.parametrize("load", ["concentration", "traction"])
def test_series_solve_the_reduced_problem(convention, load):
    m = Material(convention=convention)
    mod, d = m.oedometric, m.D
    s = m.storage(mod)
    f = {"concentration": lambda x, t: analytic.concentration_load(x, t, m, L, 10.0),
         "traction": lambda x, t: analytic.traction_load(x, t, m, L, -1e4)}[load]
    t0 = 0.05 * L**2 / m.effective_diffusivity()
    dx, dt = 1e-3 * L, 1e-3 * t0
    x = np.linspace(0.1, 0.9, 5) * L
    c = lambda x, t: f(x, [t])[0][:, 0]
    u = lambda x, t: f(x, [t])[1][:, 0]
    c_t = (c(x, t0 + dt) - c(x, t0 - dt)) / (2 * dt)
    c_xx = (c(x + dx, t0) - 2 * c(x, t0) + c(x - dx, t0)) / dx**2
    # (20) in 1D with σ̇ = 0 for t > 0: S c_t = D c_xx; central differences err by O(dx², dt²)
    assert np.allclose(s * c_t, d * c_xx, rtol=1e-4)
    # strain from the displacement against ε = (σ − χRTc)/(λ+2μ)
    sigma = 0.0 if load == "concentration" else -1e4
    eps = (u(x + dx, t0) - u(x - dx, t0)) / (2 * dx)
    assert np.allclose(eps, (sigma - m.chi * m.RT * c(x, t0)) / mod, rtol=1e-5)
    # boundary conditions: no flux at 0 (c even), u(0) = 0, c(L) prescribed
    assert abs(c(np.array([dx]), t0)[0] - c(np.array([0.0]), t0)[0]) < 1e-5 * abs(c(x, t0)).max()
    assert u(np.array([0.0]), t0)[0] == 0.0
    c_l = 10.0 if load == "concentration" else 0.0
    assert c(np.array([L]), t0)[0] == pytest.approx(c_l, abs=1e-12)


def test_traction_starts_from_the_undrained_state():
    m = Material()
    # at τ = 1e-4 the front has moved ~2·sqrt(τ) L = 0.02 L: far from x = L, c is still c_i
    t = 1e-4 * L**2 / m.effective_diffusivity()
    c, _ = analytic.traction_load(np.array([0.0, 0.5 * L]), [t], m, L, -1e4)
    assert np.allclose(c[:, 0], analytic.undrained_concentration(m, -1e4), rtol=1e-12)


@pytest.mark.parametrize("tau", [1e-6, 0.02, SHORT_TIME, 0.2])
def test_image_and_cosine_series_agree(tau):
    """Two exact representations of one solution: equal to round-off where both converge."""
    m = Material()
    d = m.effective_diffusivity()
    x = np.linspace(0, L, 11)
    t = np.array([tau * L**2 / d])
    f_i, big_i = image_series(x, t, L, d)
    f_c, big_c = cosine_series(x, t, L, d, terms=4000)
    assert np.max(np.abs(f_i - f_c)) < 1e-12
    assert np.max(np.abs(big_i - big_c)) < 1e-12 * L


def test_short_times_stay_exact():
    # at τ = 1e-9 the front has moved sqrt(τ) L: 0.5 L away nothing has changed yet
    m = Material()
    t = 1e-9 * L**2 / m.effective_diffusivity()
    c, u = analytic.concentration_load(np.array([0.0, 0.5 * L]), [t], m, L, 20.0)
    assert np.all(np.abs(c) < 1e-300) and np.all(np.abs(u) < 1e-300)


def test_undrained_response_refuses_ill_posed_material():
    bad = Material(convention="printed", c0=500.0)
    with pytest.raises(ValueError, match="ill-posed"):
        analytic.undrained_concentration(bad, -1e4)
