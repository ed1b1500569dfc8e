"""The exact-series slider view (hydrolab.course.series), called as the slider would call it:
the cut series differs from the converged one by no more than the tail bound, and by no less
than the alternating series' lower bound at the closed end; S sets the clock, τ = D t/(S L²)."""
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402

from hydrolab.course import series  # noqa: E402
from hydrolab.model import Material  # noqa: E402

D, L = Material().D, 2e-3
ROUND_OFF = 1e-13


@pytest.mark.parametrize("storage", [0.3, 0.7, 1.0, 1.6])
@pytest.mark.parametrize("terms", [1, 2, 3, 5, 8, 12])
def test_the_cut_series_is_within_its_two_sided_bounds(terms, storage):
    p = series.profiles(terms, storage, D, L)
    assert np.all(p["error"] <= p["bound"] + ROUND_OFF)
    # at x = 0 the series alternates with terms shrinking by at least r: |tail| ≥ a_K (1 − r),
    # and the bound is a_K / (1 − r)
    r = np.exp(-2 * np.pi**2 * p["tau"] * (terms + 1))
    visible = p["bound"] > 1e-10
    assert np.all(p["error"][visible] >= p["bound"][visible] * (1 - r[visible])**2 - ROUND_OFF)


def test_one_term_is_visibly_wrong_early_and_right_late():
    p = series.profiles(1, 1.0, D, L)
    assert p["error"][0] > 0.05 and p["error"][-1] < 1e-6


@pytest.mark.parametrize("storage", [0.4, 2.0])
def test_the_storage_sets_the_clock(storage):
    p, q = series.profiles(3, storage, D, L), series.profiles(3, 1.0, D / storage, L)
    assert np.allclose(p["tau"], D * p["t"] / (storage * L**2), rtol=1e-14)
    assert np.allclose(p["c_terms"], q["c_terms"], rtol=0, atol=1e-14)
    # a larger storage slows the front: less has entered at the mid-plane at every time
    slower = series.profiles(3, 1.5 * storage, D, L)
    assert np.all(slower["c_exact"][0] < p["c_exact"][0])


def test_draw_plots_one_line_and_one_set_of_dots_per_time():
    fig, ax = plt.subplots()
    p = series.draw(ax, 4, 0.8, D, L)
    assert len(ax.lines) == 2 * len(series.TIMES) and p["error"].shape == (len(series.TIMES),)
    plt.close(fig)


@pytest.mark.parametrize("terms, storage, name", [(0, 1.0, "terms"), (2.5, 1.0, "terms"),
                                                  (3, 0.0, "storage"), (3, np.nan, "storage")])
def test_bad_slider_values_are_named(terms, storage, name):
    with pytest.raises(ValueError, match=rf"{name} = .* out of range"):
        series.profiles(terms, storage, D, L)
