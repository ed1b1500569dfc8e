"""The slider callbacks, called directly with several parameter sets."""
import matplotlib

matplotlib.use("Agg")
import numpy as np  # noqa: E402
import pytest  # noqa: E402

from hydrolab.verify import analytic  # noqa: E402
from hydrolab.course import interactive as ia  # noqa: E402
from hydrolab.model import Material  # noqa: E402


@pytest.fixture(scope="module")
def figure():
    return ia.make_figure()


@pytest.mark.parametrize("values", [{}, {"convention": "printed"}, {"E": 3e6, "nu": 0.3},
                                    {"c_b": 50.0, "dt": 500.0, "n": 12}, {"D": 2e-9, "c0": 100.0}])
def test_callback_draws_and_swells_by_the_convention(figure, values):
    fig, axes = figure
    s = ia.settings(**values)
    out = ia.draw(fig, axes, s)
    assert out["message"] == ""
    m = Material(E=s.E, nu=s.nu, D=s.D, c0=s.c0, convention=s.convention)
    # the surface moves by −χ RT ∫c /(λ+2μ) → −χ RT c_b L /(λ+2μ) when c has filled the layer
    steady = -m.chi * m.RT * s.c_b * ia.THICKNESS / 2 / m.oedometric
    assert np.sign(out["u_top"]) == np.sign(steady) and abs(out["u_top"]) <= abs(steady) * (1 + 1e-9)
    assert len(axes["c"].lines) >= 2 and axes["plate"].collections


def test_ill_posed_settings_show_the_refusal(figure):
    fig, axes = figure
    out = ia.draw(fig, axes, ia.settings(convention="printed", c0=600.0))
    assert out["message"].startswith("ill-posed") and np.isnan(out["u_top"])


def test_results_are_cached(figure):
    fig, axes = figure
    s = ia.settings(c_b=33.0)
    ia.draw(fig, axes, s)
    hits = ia.layer_run.cache_info().hits
    ia.draw(fig, axes, s)
    assert ia.layer_run.cache_info().hits == hits + 1


def test_unknown_slider_is_refused():
    with pytest.raises(TypeError):
        ia.settings(colour=1.0)


@pytest.mark.parametrize("values", [{}, {"convention": "printed"}, {"E": 3e6, "nu": 0.3},
                                    {"c_b": 50.0, "dt": 500.0, "n": 12}, {"D": 2e-9, "c0": 100.0}])
def test_layer_callback_follows_the_exact_series(values):
    """The slider's 1D layer (backward Euler, lumped capacity, n linear elements over the
    half thickness) against the exact series at the same settings.

    Surface displacement u(L, t) = −χRT ∫c dx/(λ+2μ): its deviation from the steady value is
    carried by the cosine modes of c, the slowest with weight A0 = 8/π² and rate λ0 = (π/2L)² D/S.
    Backward Euler damps a mode by (1 + λΔt)^(−N) after N steps instead of exp(−λNΔt); lumped
    linear elements shift λ0 by (k h)²/12 (k = π/2L), a relative amplitude error ≤ (kh)²/(12e);
    the second mode (weight A0/9, rate 9λ0) is below A0/9 (1 + 9λ0Δt)^(−5) after five steps."""
    s = ia.settings(**values)
    one = ia.layer_run(s)
    m = Material(E=s.E, nu=s.nu, D=s.D, c0=s.c0, convention=s.convention)
    length = ia.THICKNESS / 2
    assert one["times"][-1] == s.t_end and np.allclose(one["x"], np.linspace(0, length, s.n + 1))
    c, u = analytic.concentration_load(one["x"], one["times"], m, length, s.c_b)
    u_ss = -m.chi * m.RT * s.c_b * length / m.oedometric
    # steady at t_end (λ0 t_end ≥ 20): c = c_b and u linear are in the space: exact to 1e-6
    assert np.max(np.abs(one["c"][-1] - s.c_b)) <= 1e-6 * s.c_b
    assert abs(one["u"][-1, -1] - u_ss) <= 1e-6 * abs(u_ss)
    dt, lam0 = s.times()[1], (np.pi / (2 * length)) ** 2 * m.effective_diffusivity()
    n = np.arange(5, one["times"].size)
    a0, kh = 8 / np.pi**2, np.pi / (2 * s.n)
    bound = (a0 * np.max((1 + lam0 * dt) ** -n - np.exp(-lam0 * dt * n)) + a0 * kh**2 / (12 * np.e)
             + a0 / 9 * (1 + 9 * lam0 * dt) ** -5)
    dev = np.abs(one["u"][5:, -1] - u[-1, 5:]) / abs(u_ss)
    assert dev.max() <= bound


@pytest.mark.parametrize("scheme", ["crank-nicolson", "bdf2"])
@pytest.mark.parametrize("capacity", ["consistent", "lumped"])
def test_the_scheme_and_capacity_sliders_reach_the_run(scheme, capacity):
    from hydrolab.problem import layer
    from hydrolab.solve import integrate
    s = ia.settings(scheme=scheme, capacity=capacity, n=6, dt=4000.0)
    m = Material(E=s.E, nu=s.nu, D=s.D, c0=s.c0, convention=s.convention)
    direct = [st.c for _, st in integrate(layer(m, ia.THICKNESS / 2, s.n, "line2", c_b=s.c_b),
                                          s.times(), scheme, capacity=capacity)]
    assert np.array_equal(ia.layer_run(s)["c"], np.array(direct))


def test_crank_nicolson_flips_where_backward_euler_decays():
    """At the default step the highest mode of the layer has z = λ_max Δt ≫ 2, where CN's
    factor (1 − z/2)/(1 + z/2) is negative and BE's 1/(1 + z) positive: next to the loaded
    surface CN's deviation from the exact series changes sign every step, BE's never."""
    flips = {}
    for scheme in ("crank-nicolson", "backward-euler"):
        s = ia.settings(scheme=scheme)
        one = ia.layer_run(s)
        dev = one["c"][1:12, -2] - ia.exact_layer(s, one["x"], one["times"][1:12])[-2]
        flips[scheme] = int(np.sum(np.sign(dev[1:]) != np.sign(dev[:-1])))
    assert flips == {"crank-nicolson": 10, "backward-euler": 0}


def test_the_exact_series_is_drawn_beside_each_profile(figure):
    fig, axes = figure
    s = ia.settings(scheme="bdf2", capacity="consistent")
    ia.draw(fig, axes, s)
    dashed = [ln for ln in axes["c"].lines if ln.get_linestyle() == "--"]
    solid = [ln for ln in axes["c"].lines if ln.get_linestyle() == "-"]
    assert len(dashed) == len(solid) >= 3
    one = ia.layer_run(s)
    m = Material(E=s.E, nu=s.nu, D=s.D, c0=s.c0, convention=s.convention)
    late = analytic.concentration_load(one["x"], one["times"][-1:], m, ia.THICKNESS / 2, s.c_b)[0]
    assert np.allclose(dashed[-1].get_ydata(), late[:, 0] + s.c0, rtol=0, atol=1e-9)
