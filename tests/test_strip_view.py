"""The loaded-width and probe sliders of Example 4 (hydrolab.course.strip_view) against
quantities computed another way: the image solution, the error function's half time, the
balance from the loaded area and a 2D finite-element run."""
import copy

import numpy as np
import pytest
from scipy.special import erfinv

from hydrolab.course import strip_view as sv
from hydrolab.course.example4 import TABLE1, half_time, storage_limits
from hydrolab.io import Scene, run
from hydrolab.course.examples import load

S_CONF, S_FREE = storage_limits(TABLE1)


@pytest.mark.parametrize("width", [0.1e-3, 0.275e-3, 1.3e-3, 5e-3])
def test_the_cosine_series_equals_the_image_solution(width):
    """Two exact forms of one solution: they agree to the series' tail bound (TAIL Δc) plus
    the round-off of summing ~80 error functions of size Δc (1e-13 Δc)."""
    d = TABLE1.D / S_CONF
    x = np.linspace(0.0, sv.LENGTH, 45)
    t = np.geomspace(1.0, 2e6, 13)
    diff = sv.strip_series(x, t, width, d) - sv.image_series(x, t, width, d)
    assert np.abs(diff).max() <= (sv.TAIL + 1e-13) * sv.INCREMENT


def test_an_odd_mode_in_the_series_breaks_the_agreement():
    """The check above can fail: the mirror symmetry kills the odd modes; a series that kept
    m = 1 (amplitude 4Δc sin(πw/L)/π) would differ from the images by far more than the
    tolerance."""
    d, w = TABLE1.D / S_CONF, 1e-3
    x, t = np.linspace(0.0, sv.LENGTH, 9), np.array([1e4])
    wrong = sv.strip_series(x, t, w, d) + 4 * sv.INCREMENT / np.pi * np.sin(np.pi * w / sv.LENGTH) \
        * np.cos(np.pi * x / sv.LENGTH) * np.exp(-(np.pi / sv.LENGTH) ** 2 * d * t[:, None])
    assert np.abs(wrong - sv.image_series(x, t, w, d)).max() > 1e3 * sv.TAIL * sv.INCREMENT


@pytest.mark.parametrize("width", [0.2e-3, 0.6e-3])
def test_s1_halves_when_the_single_strip_solution_says(width):
    """Early on, x = 0 sees only its own strip: c(0, t) = Δc erf(w/(2√(Dt/S))), which halves
    at t = w² S/(4 D erfinv(1/2)²) (Carslaw & Jaeger §2.2); the far strip's share then is
    below erfc(L/(4√(Dt/S))) < 1e-30.  Tolerance: the log-linear interpolation between the
    241 geometric samples, (Δ ln t)² / 8 times the curvature (< 1e-3 relative)."""
    for s in (S_CONF, S_FREE):
        h = sv.histories(width, 0.0)
        column = 0 if s == S_CONF else 1
        t = np.r_[0.0, h["t"]]
        c = np.r_[sv.INCREMENT, h["s1"][:, column] - TABLE1.c0]
        exact = width**2 * s / (4 * TABLE1.D * erfinv(0.5) ** 2)
        assert half_time(t, c) == pytest.approx(exact, rel=1e-3)


def test_the_late_state_is_the_balance_of_the_loaded_area():
    """At 2e6 s the slowest mode is down by exp(−(2π/L)² D t/S_free) < 1e-20: every probe
    reads c0 + Δc 2w/L."""
    for width in (0.3e-3, 2e-3):
        h = sv.histories(width, 7e-3)
        balance = TABLE1.c0 + sv.INCREMENT * 2 * width / sv.LENGTH
        assert h["balance"] == pytest.approx(balance, rel=1e-15)
        assert np.abs(h["probe"][-1] - balance).max() <= 1e-12 * balance
        assert np.abs(h["s1"][-1] - balance).max() <= 1e-12 * balance


def test_the_balance_equals_a_plate_run_with_that_width():
    """The view's balance is what the 2D finite-element plate (Example 4's scene, strips by
    geometry, a width that is no whole number of cells) reaches: its mean at the end equals
    c0 + Δc 2w/L to the composite rule's error (the box edges fall on the rule's sub-cells
    here: exact) and the round-off of conservation."""
    width = 0.4125e-3                                     # 1.5 cells of the 40 x 4 mesh
    data = copy.deepcopy(load("example4_symmetric_load").data)
    data["geometry"].update(nx=40, ny=4)
    data["initial"] = {"boxes": [{"box": [0.0, width, 0.0, 4e-3], "c": sv.INCREMENT},
                                 {"box": [sv.LENGTH - width, sv.LENGTH, 0.0, 4e-3],
                                  "c": sv.INCREMENT}]}
    data["time"] = {"t_end": 2e6, "n_steps": 20, "scheme": "bdf2"}
    r = run(Scene(data))
    final = r.c[-1] + TABLE1.c0
    assert np.ptp(final) <= 1e-6 * final.mean()
    assert final.mean() == pytest.approx(sv.histories(width, 0.0)["balance"], rel=1e-10)


def test_a_farther_probe_peaks_lower_and_later():
    peaks = [sv.histories(0.275e-3, x)["peak"][0] for x in (0.55e-3, 1.1e-3, 2.2e-3)]
    values, times = zip(*peaks)
    assert values[0] > values[1] > values[2] and times[0] < times[1] < times[2]


@pytest.mark.parametrize("kw, name", [({"width": 0.0, "probe": 1e-3}, "width"),
                                      ({"width": 12e-3, "probe": 1e-3}, "width"),
                                      ({"width": 1e-3, "probe": -1e-3}, "probe"),
                                      ({"width": 1e-3, "probe": np.nan}, "probe")])
def test_bad_slider_values_are_refused_by_name(kw, name):
    with pytest.raises(ValueError, match=rf"{name} = .* out of range: allowed"):
        sv.histories(**kw)


def test_draw_shows_the_computed_history():
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots()
    h = sv.draw(ax, 0.5e-3, 1e-3)
    value, when = h["peak"][0]
    assert f"{value * 1e-3:.4f}" in ax.get_title() and f"{when:.3g}" in ax.get_title()
    s1 = ax.get_lines()[0].get_ydata()
    assert np.allclose(s1, h["s1"][:, 0] * 1e-3)
    plt.close(fig)


@pytest.mark.parametrize("width, probe", [(0.275e-3, 0.55e-3), (0.5e-3, 3e-3)])
def test_the_peak_time_is_that_of_the_image_solution(width, probe):
    """The probe's peak time from the samples (parabola in ln t through the largest sample
    and its neighbours, 6.2 % apart) against the maximum of the image solution found by a
    bounded minimiser.  The vertex of a parabola through samples Δ apart in ln t errs by
    O(Δ² f'''/f'') in ln t; with Δ = ln 1.062 and |f'''/f''| ≲ 1 near these peaks, 2e-3."""
    from scipy.optimize import minimize_scalar
    h = sv.histories(width, probe)
    for (value, when), s in zip(h["peak"], h["storages"]):
        d = TABLE1.D / s
        best = minimize_scalar(lambda lt: -sv.image_series([probe], [np.exp(lt)], width, d)[0, 0],
                               bounds=(0.0, 15.0), method="bounded", options={"xatol": 1e-10})
        assert when == pytest.approx(np.exp(best.x), rel=2e-3)
        # the largest sample lies within Δ/2 of the vertex: below the peak by ½|f''|(Δ/2)²
        assert value - TABLE1.c0 == pytest.approx(-best.fun, rel=5e-4)


def test_a_probe_inside_the_strip_has_no_peak():
    h = sv.histories(0.5e-3, 0.2e-3)
    assert all(np.isnan(t) for _, t in h["peak"])
