"""The slider callbacks, called directly with several parameter sets."""
import matplotlib

matplotlib.use("Agg")
import numpy as np  # noqa: E402
import pytest  # noqa: E402

from hydrolab.verify import analytic  # noqa: E402
from hydrolab.course import interactive as ia, plot  # noqa: E402
from hydrolab.model import Material  # noqa: E402

pytestmark = pytest.mark.xdist_group("test_interactive")  # one worker: module set-ups made once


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


def _shown(axes):
    """What the figure shows now: the solid and dashed c lines, the legend's labels."""
    solid = [ln for ln in axes["c"].lines if ln.get_linestyle() == "-"]
    dashed = [ln for ln in axes["c"].lines if ln.get_linestyle() == "--"]
    return solid, dashed, [t.get_text() for t in axes["c"].get_legend().get_texts()]


def _assert_shows(axes, s):
    """Every updated artist holds the run of ``s`` (not an earlier one), and the limits
    contain it."""
    one, two = ia.layer_run(s), ia.plate_run(s)
    solid, dashed, labels = _shown(axes)
    picks = np.unique(np.searchsorted(one["times"], s.t_end * np.array([0.01, 0.05, 0.2, 1.0])))
    assert np.array_equal(ia.profile_picks(s, one["times"]), picks)
    assert len(solid) == len(dashed) == len(labels) == picks.size
    exact = ia.exact_layer(s, one["x"], one["times"][picks])
    for j, k in enumerate(picks):
        assert np.array_equal(solid[j].get_ydata(), one["c"][k] + s.c0)
        assert np.allclose(dashed[j].get_ydata(), exact[:, j] + s.c0, rtol=0, atol=1e-12)
        assert labels[j] == f"t = {one['times'][k]:.3g} s"
    lo, hi = axes["c"].get_ylim()
    assert lo <= np.min(one["c"][picks] + s.c0) and np.max(one["c"][picks] + s.c0) <= hi
    u_line, = axes["u"].lines
    assert np.array_equal(u_line.get_xdata(), one["times"]) and u_line.get_xdata()[0] == 0.0
    assert np.array_equal(u_line.get_ydata(), one["u"][:, -1] * 1e6)
    lo, hi = axes["u"].get_ylim()
    assert lo <= np.min(u_line.get_ydata()) and np.max(u_line.get_ydata()) <= hi
    after = axes["layer"].lines[1]
    assert np.allclose(after.get_ydata(), (one["x"] + one["u"][-1]) * 1e3, rtol=1e-14, atol=0)
    cells = axes["plate"].collections[0]
    corners = two["cells"][:, :4]
    assert len(cells.get_paths()) == len(corners)
    assert np.allclose(cells.get_paths()[-1].vertices[:4],
                       (two["nodes"] + two["u"])[corners[-1]] * 1e3, rtol=0, atol=1e-12)
    edges = plot.boundary_edges(two["cells"])
    assert np.allclose(axes["plate"].collections[1].get_segments(), two["nodes"][edges] * 1e3,
                       rtol=0, atol=1e-12)
    xy = (two["nodes"] + two["u"]) * 1e3
    (x0, x1), (y0, y1) = axes["plate"].get_xlim(), axes["plate"].get_ylim()
    assert x0 <= xy[:, 0].min() and xy[:, 0].max() <= x1 and y0 <= xy[:, 1].min() and xy[:, 1].max() <= y1
    assert not axes["c"].texts


def test_a_move_updates_the_same_artists_with_the_new_run():
    import matplotlib.pyplot as plt
    fig, axes = ia.make_figure()
    ia.draw(fig, axes, ia.settings(c_b=20.0))
    fig.canvas.draw()
    before = list(axes["c"].lines) + list(axes["u"].lines) + list(axes["plate"].collections)
    for values in ({"c_b": 80.0}, {"c_b": -40.0, "n": 12}, {"scheme": "crank-nicolson"}):
        s = ia.settings(**values)
        ia.draw(fig, axes, s)
        fig.canvas.draw()
        _assert_shows(axes, s)
    after = list(axes["c"].lines) + list(axes["u"].lines) + list(axes["plate"].collections)
    assert after == before                    # updated in place, not replotted
    plt.close(fig)


def test_a_refusal_then_a_valid_move_shows_the_valid_run():
    import matplotlib.pyplot as plt
    fig, axes = ia.make_figure()
    ia.draw(fig, axes, ia.settings(c_b=20.0))
    out = ia.draw(fig, axes, ia.settings(convention="printed", c0=600.0))
    fig.canvas.draw()
    assert [t.get_text() for t in axes["c"].texts] == [out["message"]]
    assert not any(ax.lines or ax.collections for ax in axes.values())
    s = ia.settings(c_b=45.0, n=10)
    ia.draw(fig, axes, s)
    fig.canvas.draw()
    _assert_shows(axes, s)
    plt.close(fig)


def test_the_number_of_profiles_follows_the_run():
    """Δt = 40000 s leaves three steps: the four picked times fall on two of them; a move of
    Δt that keeps four changes the times (the legend's labels)."""
    import matplotlib.pyplot as plt
    fig, axes = ia.make_figure()
    for values, count in (({}, 4), ({"dt": 1000.0}, 4), ({"dt": 40000.0}, 2), ({"dt": 700.0}, 4)):
        s = ia.settings(**values)
        ia.draw(fig, axes, s)
        fig.canvas.draw()
        _assert_shows(axes, s)
        assert len(_shown(axes)[0]) == count
    plt.close(fig)


@pytest.mark.parametrize("dt", [2.0, 100.0, 700.0, 2000.0, 40000.0])
def test_the_plate_steps_are_uniform_and_no_longer_than_a_stride(dt):
    s = ia.settings(dt=dt)
    t, steps = ia.plate_times(s), s.times().size - 1
    stride = max(1, (steps + 1) // 40)
    assert t[0] == 0.0 and t[-1] == s.t_end
    assert np.allclose(np.diff(t), np.diff(t)[0], rtol=1e-12, atol=0)
    assert np.diff(t).max() <= stride * s.times()[1] * (1 + 1e-12) and t.size - 1 <= 50


def test_a_closed_figure_is_not_kept_alive():
    """The artists are found again in the axes, not in a registry: the notebook makes a
    figure per move, and each must be freed once closed."""
    import gc
    import weakref
    import matplotlib.pyplot as plt
    fig, axes = ia.make_figure()
    ia.draw(fig, axes, ia.settings(c_b=25.0))
    ia.draw(fig, axes, ia.settings(c_b=30.0))
    ref = weakref.ref(fig)
    plt.close(fig)
    del fig, axes
    gc.collect()
    assert ref() is None


def test_the_indicator_reads_the_map_and_names_the_rung_above_five_percent(figure):
    """At c_b = 20 mol/m³ (c/c0 = 0.13) the linear model is within 5 % of rung 2, the richest
    rung of a 1D layer; at c_b = 300 (c/c0 = 1.9) it is not, and the figure says which model
    serves."""
    from hydrolab.post.validity import estimate
    fig, axes = figure
    low = ia.draw(fig, axes, ia.settings(c_b=20.0))
    label = [t for t in fig.texts if t.get_gid() == ia.GID + "indicator"]
    assert len(label) == 1 and "use model" not in label[0].get_text()
    assert low["linear_error"] == pytest.approx(estimate(20.0 / 159.0, 0.0, 0.0, dim=1, pair="rung2")[0], rel=1e-6)
    assert low["linear_error"] < 0.05
    high = ia.draw(fig, axes, ia.settings(c_b=300.0))
    label = [t for t in fig.texts if t.get_gid() == ia.GID + "indicator"]
    assert len(label) == 1 and "use model = 'finite-strain'" in label[0].get_text()
    assert high["linear_error"] > 0.05


@pytest.mark.parametrize("c0", [159.0, 300.0])
def test_the_indicator_turns_red_at_the_first_notch_above_the_maps_crossing(c0):
    """Exercise 12.1's claim: once the layer has filled, max|c|/c0 = c_b/c0, so the line turns
    red at c_b* = r* c0, r* the swelling family's crossing of 5 % (rung 2): grey at the c_b
    slider's notch below c_b*, red at the one above, whatever E, ν or the convention (c0
    alone moves it)."""
    from scipy.optimize import brentq
    from hydrolab.io.linearisation import WARN_ABOVE
    from hydrolab.post.validity import estimate
    r_star = brentq(lambda r: estimate(r, 0.0, 0.0, dim=1, pair="rung2")[0] - WARN_ABOVE, 1e-3, 3.0)
    above = 5.0 * np.ceil(r_star * c0 / 5.0)
    assert above - 5.0 < r_star * c0 < above
    for values in ({}, {"E": 3e6, "nu": 0.3}, {"convention": "printed"}):
        red = {c_b: ia.layer_run(ia.settings(c0=c0, c_b=c_b, **values))["advice"] is not None
               for c_b in (above - 5.0, above)}
        assert red == {above - 5.0: False, above: True}, values


def test_the_buttons_share_one_plate_run(figure):
    """The plate runs lumped backward Euler whatever the scheme and capacity buttons say: a
    move of a button re-solves the 1D layer only."""
    fig, axes = figure
    s = ia.settings(c_b=12.0)
    ia.draw(fig, axes, s)
    misses = ia.plate_run.cache_info().misses
    for values in ({"scheme": "crank-nicolson"}, {"scheme": "bdf2", "capacity": "consistent"}):
        ia.draw(fig, axes, ia.settings(c_b=12.0, **values))
    assert ia.plate_run.cache_info().misses == misses


@pytest.mark.parametrize("run", ["layer_run", "plate_run"])
def test_a_cached_result_cannot_be_changed_by_its_caller(run):
    s = ia.settings(n=8, c_b=7.0)
    out = getattr(ia, run)(s)
    before = out["c"].copy()
    with pytest.raises(ValueError, match="read-only"):
        out["c"][...] = 0.0                                # in place: refused
    with pytest.raises(TypeError):
        out["c"] = np.zeros_like(before)                   # the entry: refused
    assert np.array_equal(getattr(ia, run)(s)["c"], before)


@pytest.mark.parametrize("nu", [0.1, 0.35])
def test_the_plate_slider_is_the_plate_of_its_settings(nu):
    """Every slider reaches the 2D run: the plate the callback draws is the plate built here
    from the same settings (Example 1 on the coarse mesh: bottom clamped, c_b on the other
    sides, lumped backward Euler), to round-off; ν moves the top's rise by a third between
    0.1 and 0.35 (the constrained modulus λ + 2μ rises by 57 %), so a run that drops ν fails."""
    from hydrolab.fem.elements import get
    from hydrolab.mesh import rectangle
    from hydrolab.problem import Dirichlet, Problem
    from hydrolab.solve import integrate
    s = ia.settings(nu=nu, E=2e6, c_b=30.0, n=8)
    m = Material(E=2e6, nu=nu, D=s.D, c0=s.c0, convention=s.convention)
    bcs = (Dirichlet("ux", "bottom", 0.0), Dirichlet("uy", "bottom", 0.0),
           *(Dirichlet("c", side, 30.0) for side in ("left", "right", "top")))
    p = Problem(rectangle(ia.LENGTH, ia.THICKNESS, 20, 4, "q4"), get("q4"), m, dirichlet=bcs)
    *_, (t, ref) = integrate(p, ia.plate_times(s), "backward-euler", capacity="lumped")
    got = ia.plate_run(s)
    assert got["t"] == t == s.t_end
    scale = np.abs(ref.u).max()
    assert np.abs(got["u"] - ref.u).max() <= 1e-10 * scale
    assert np.abs(got["c"] - ref.c).max() <= 1e-10 * 30.0
    other = ia.plate_run(ia.settings(nu=0.45 - nu, E=2e6, c_b=30.0, n=8))
    rise = lambda run: run["u"][:, 1].max()
    assert abs(rise(other) / rise(got) - 1) > 0.3
