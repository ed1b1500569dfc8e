"""The slider callbacks, called directly with several parameter sets."""
import matplotlib

matplotlib.use("Agg")
import numpy as np  # noqa: E402
import pytest  # noqa: E402

from hydrolab import interactive as ia  # noqa: E402
from hydrolab.material import Material  # noqa: E402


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
