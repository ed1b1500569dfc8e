"""What the paper reports about its examples, tested on the reproduction (Section 4).

Example 4's scene was fitted to two of the paper's numbers (its loaded width to the balance,
S2's position to the peak), so the tests of those two only guard the calibration.  The tests
named ``..._is_predicted`` check what the fit did not fix, against values derived from Table 1
(see ``hydrolab.course.example4.example4_predictions``); they fail when D, E or ν is wrong.

``HYDROLAB_EX4_SCENE=path/to/copy.toml`` runs the Example 4 tests on another scene file (for
instance a copy with a different material, to see which predictions catch it).
"""
import copy
import os

import numpy as np
import pytest
from scipy.special import erf, erfinv
from scipy.optimize import minimize_scalar

from hydrolab.course.example4 import (EX4_TOLERANCE, TABLE1, bdf2_gains, example4_measured,
                                      example4_predictions, half_time, peak_time,
                                      strip_reference, within)
from hydrolab.course.examples import EXAMPLES, KMOL, load
from hydrolab.io import Scene, run
from hydrolab.post import ion_content

pytestmark = pytest.mark.xdist_group("test_examples")  # one worker: module set-ups made once

EPS = np.finfo(float).eps
C0 = 159.0
EX4 = "example4_symmetric_load"


def scene4() -> Scene:
    path = os.environ.get("HYDROLAB_EX4_SCENE")
    return Scene.from_toml(path) if path else load(EX4)


@pytest.fixture(scope="module")
def results():
    out = {name: run(load(name)) for name in EXAMPLES + ("example2_reduced_1d",) if name != EX4}
    out[EX4] = run(scene4())
    return out


@pytest.fixture(scope="module")
def predicted():
    return example4_predictions(scene4())


def mirror_pairs(nodes, centre_x):
    """Index of each node's mirror image about x = centre_x (structured meshes)."""
    key = lambda x, y: np.round(x * 1e9).astype(np.int64) * 10**7 + np.round(y * 1e9).astype(np.int64)
    own = key(nodes[:, 0], nodes[:, 1])
    other = key(2 * centre_x - nodes[:, 0], nodes[:, 1])
    order = np.argsort(own)
    pair = order[np.searchsorted(own[order], other)]
    assert np.array_equal(own[pair], other)
    return pair


def test_example2_has_no_horizontal_displacement(results):
    r = results["example2_constrained_ends"]
    assert np.abs(r.u[..., 0]).max() <= 1e3 * EPS * np.abs(r.u[..., 1]).max()


def test_example2_equals_the_1d_model(results):
    r2, r1 = results["example2_constrained_ends"], results["example2_reduced_1d"]
    x, y = r2.nodes[:, 0], r2.nodes[:, 1]
    column = np.isclose(x, 11e-3) & (y >= 2e-3 - 1e-12)
    order = np.argsort(y[column])
    uy = r2.u[:, column, 1][:, order]
    c2 = r2.c[:, column][:, order]
    assert np.allclose(y[column][order] - 2e-3, r1.nodes[:, 0], atol=1e-15)
    assert np.max(np.abs(c2 - r1.c)) <= 1e3 * EPS * np.abs(r1.c).max()
    assert np.max(np.abs(uy - r1.u)) <= 1e3 * EPS * np.abs(r1.u).max()


def test_example4_calibrated_width_gives_the_reported_balance(results):
    """Calibration, not evidence: the loaded width was chosen to give 0.17 (two digits, so
    ±0.005); this guards the fit and the uniform end state."""
    r = results[EX4]
    final = (r.c[-1] + C0) / KMOL
    assert abs(final.mean() - 0.17) <= 0.005
    assert np.ptp(final) <= 1e-4 * final.mean()


def test_example4_calibrated_s2_peaks_near_0275_then_falls(results):
    """Calibration, not evidence: S2 was placed where the computed peak is nearest the
    paper's 0.275 (read off its Fig. 13, ±0.01); the rest are the initial values and the
    balance."""
    r = results[EX4]
    s2 = (r.probe("S2") + C0) / KMOL
    k = int(np.argmax(s2))
    assert abs(s2[k] - 0.275) <= 0.01
    assert 0 < k < s2.size - 1 and s2[-1] < s2[k] - 0.09
    s1, s3 = ((r.probe(n) + C0) / KMOL for n in ("S1", "S3"))
    assert s1[0] == pytest.approx(0.6) and s3[0] == pytest.approx(0.159)
    assert abs(s1[-1] - 0.17) <= 0.005 and abs(s3[-1] - 0.17) <= 0.005


def _check_prediction(results, predicted, key):
    value = example4_measured(results[EX4], predicted)[key]
    (low, high), margin = predicted[key], EX4_TOLERANCE[key]
    assert within(value, (low, high), margin), (
        f"{key} = {value:.6g} s, predicted from Table 1 between {low:.6g} and {high:.6g} s "
        f"(±{margin:.1%})")


def test_example4_s1_half_decay_time_is_predicted(results, predicted):
    """S1 falls to half its initial increment between the times of the 1D strip reference
    with D/S_conf and D/S_free (Table 1; 191.8 and 232.0 s on this mesh and grid)."""
    _check_prediction(results, predicted, "s1_half_time")


def test_example4_s2_peak_time_is_predicted(results, predicted):
    """S2 peaks between the peak times of the 1D strip reference with D/S_conf and D/S_free
    (Table 1; 323.4 and 391.1 s on this mesh and grid)."""
    _check_prediction(results, predicted, "s2_peak_time")


def test_example4_late_decay_time_is_predicted(results, predicted):
    """S1 − S3 decays with the slowest symmetric mode, whose decay time lies between
    S_strip/(D κ) and S_free/(D κ) (min–max principle; Table 1: 41045 and 41061 s)."""
    _check_prediction(results, predicted, "decay_time")


def test_strip_reference_tends_to_the_image_solution():
    """On a fine row of nodes (h = w/10), exactly in time, the 1D reference is the image
    solution of a strip of width w at a closed end (Carslaw & Jaeger §2.2; Crank Eq. (2.15)):
    c(0, t) = c_i erf(w/(2√(Dt))) halves at t = w²/(4 D erfinv(1/2)²), and
    c(2w, t) = (c_i/2)[erf(3w/(2√(Dt))) − erf(w/(2√(Dt)))] peaks where its t-derivative
    vanishes.  Two effects of the mesh make both times earlier: the border nodes carry the
    mean 220.5, a ramp over w ± h, which is the step smoothed by a kernel of variance h²/3,
    i.e. a time advance h²/(6D) (0.15 % of the half time, 0.09 % of the peak time); and the
    consistent-mass dispersion, eigenvalues high by (kh)²/12, i.e. about (h/√(Dt))²/12
    (0.08 %, 0.05 %).  Hence 0.5 %, twice their sum (both shrink as h²: with h = w/5 the
    measured shifts are four times larger)."""
    data = copy.deepcopy(load(EX4).data)
    data["geometry"].update(nx=800, ny=1)
    fine = Scene(data)
    w, ci, d = 0.275e-3, 441.0, 4.9e-10 / 1.5
    times = np.concatenate([[0.0], np.geomspace(1.0, 1e4, 400)])
    c = strip_reference(fine, d, [0.0, 2 * w], times=times, exact=True)
    t_half = w**2 / (4 * d * erfinv(0.5) ** 2)
    image = lambda t: ci / 2 * (erf(3 * w / (2 * np.sqrt(d * t))) - erf(w / (2 * np.sqrt(d * t))))
    t_peak = np.exp(minimize_scalar(lambda s: -image(np.exp(s)), bounds=(0, 10),
                                    method="bounded", options={"xatol": 1e-10}).x)
    assert half_time(times, c[:, 0]) == pytest.approx(t_half, rel=0.005)
    assert peak_time(times, c[:, 1]) == pytest.approx(t_peak, rel=0.005)


def test_example4_balance_on_a_refined_mesh_follows_from_the_loaded_area():
    """On twice the cells in each direction with the same region boxes, conservation of ∫c
    (a free closed plate: the linear virtual displacements (x − 11 mm, 0) and (0, y) are
    admissible, so ∫σ = 0 and ∫ε_v is a multiple of ∫c) gives the balance from the loaded
    area alone: c0 + 441 × 0.55/22 = 170.025 mol/m³, whatever mesh resolves the boxes (the
    area-weighted border values keep ∫c).  ∫c uses the trapezoid weights (the row sums of the
    Q4 mass).  Tolerances: the round-off of conservation, 10 eps Σ(1 + Δt D/h²) of the
    content (as in ``test_example4_conserves_its_ions``); and the spread left after 20 steps
    of 10⁵ s: the slowest symmetric mode, amplitude ≤ 2 × 441 × 0.55/11 mol/m³, times its
    BDF2 gain with the late decay time's predicted bracket (below 2e-9); faster modes are
    damped more."""
    data = copy.deepcopy(scene4().data)
    data["geometry"].update(nx=160, ny=16)
    data["time"] = {"t_end": 2e6, "n_steps": 20, "scheme": "bdf2"}
    data["probe"] = []
    scene = Scene(data)
    r = run(scene)
    g = data["geometry"]
    hx, hy = g["lx"] / g["nx"], g["ly"] / g["ny"]
    ix, iy = np.rint(r.nodes[:, 0] / hx).astype(int), np.rint(r.nodes[:, 1] / hy).astype(int)
    edge = lambda i, n: np.where((i == 0) | (i == n), 0.5, 1.0)
    weight = edge(ix, g["nx"]) * edge(iy, g["ny"])
    balance = C0 + 441.0 * 0.55 / 22
    mean = np.sum(weight * r.c[-1]) / weight.sum() + C0
    roundoff = 10 * EPS * np.sum(1 + np.diff(r.times) * scene.problem.material.D / hx**2)
    assert abs(mean - balance) <= roundoff * balance
    tau_low = example4_predictions(load(EX4))["decay_time"][0]
    gain = abs(bdf2_gains(np.array([1 / tau_low]), r.times)[-1, 0])
    assert gain <= 2e-9
    assert np.ptp(r.c[-1]) <= 2 * (2 * 441.0 * 0.55 / 11) * gain


def test_example4_conserves_its_ions(results):
    """Conservation rests on the zero row sums of Δt K_c: each step leaves a round-off of
    about eps (1 + Δt D/h²) of the content, so 60 steps up to Δt = 4e5 s allow
    10 eps Σ (1 + Δt D/h²) ≈ 3e-11 relative (the closed layer and plate tests, with
    Δt D/h² ≲ 1, meet 1e-12 over 1000 steps)."""
    r = results[EX4]
    p = scene4().problem
    content = np.array([ion_content(p, u, c) for u, c in zip(r.u, r.c)])
    h = 22e-3 / 80
    bound = 10 * EPS * np.sum(1 + np.diff(r.times) * p.material.D / h**2)
    assert bound < 1e-10
    assert np.max(np.abs(content - content[0])) <= bound * abs(content[0])


@pytest.mark.parametrize("name", ["example1_free_swelling", "example2_constrained_ends",
                                  "example3_traction", "example4_symmetric_load"])
def test_symmetric_scenes_give_symmetric_fields(results, name):
    r = results[name]
    pair = mirror_pairs(r.nodes, 11e-3)
    scale_u, scale_c = np.abs(r.u).max(), max(np.abs(r.c).max(), 1.0)
    assert np.max(np.abs(r.c - r.c[:, pair])) <= 1e4 * EPS * scale_c
    assert np.max(np.abs(r.u[..., 0] + r.u[:, pair, 0])) <= 1e4 * EPS * scale_u
    assert np.max(np.abs(r.u[..., 1] - r.u[:, pair, 1])) <= 1e4 * EPS * scale_u


def test_example1_swells_and_its_ends_move_outwards(results):
    """Fig. 2 in kind: the top rises everywhere, its ends move outwards and its centre stays
    on the symmetry line (signs only: no magnitudes of the ends against the centre)."""
    r = results["example1_free_swelling"]
    top = np.isclose(r.nodes[:, 1], 4e-3)
    x = r.nodes[top, 0]
    uy = r.u[-1][top, 1]
    ux = r.u[-1][top, 0]
    assert np.all(uy > 0)                               # the swelling convention swells
    assert ux[np.argmin(x)] < 0 < ux[np.argmax(x)]      # the ends move outwards
    assert abs(ux[np.argmin(np.abs(x - 11e-3))]) <= 1e3 * EPS * np.abs(ux).max()


def test_example3_relaxes_towards_a_new_balance(results):
    """Fig. 9: the load first raises c (undrained response), then c falls back to the bath."""
    r = results["example3_traction"]
    for name in ("S1", "S2", "S3"):
        c = r.probe(name)
        assert c.max() > 0 and abs(c[-1]) < 0.05 * c.max()


def test_summary_labels_calibrated_numbers_as_calibrated(results):
    """What `hydrolab reproduce` prints: the two fitted numbers say so, the predictions say
    whether they fall inside their brackets."""
    from hydrolab.course.examples import format_summary, summary
    rows = {r[0]: r for r in summary(results)}
    assert rows["Ex. 4: balance concentration (kmol/m³)"][4].startswith("calibrated")
    assert rows["Ex. 4: peak at S2 (kmol/m³)"][4].startswith("calibrated")
    for key in ("S1 half-decay time", "S2 peak time", "slowest symmetric decay time"):
        assert rows[f"Ex. 4: {key} (s)"][4] == "predicted (inside)"
    assert "calibrated" in format_summary(list(rows.values()))


def test_the_printed_summary_speaks_the_papers_units(results):
    """The numbers `hydrolab reproduce` prints, read back from the text, against the paper's
    own (kmol/m³, as its Figs. 11-13): S1's and S3's starts are inputs (exact to the three
    digits printed), the balance and the peak the calibrated values (±0.005, ±0.01)."""
    import re
    from hydrolab.course.examples import format_summary, summary
    cells = {}
    for line in format_summary(summary(results)).splitlines()[2:]:
        quantity, paper, predicted, computed, kind = re.split(r"\s{2,}", line.strip())
        cells[quantity] = [float(v) for v in computed.split("/")]
    assert abs(cells["Ex. 4: balance concentration (kmol/m³)"][0] - 0.17) <= 0.005
    assert abs(cells["Ex. 4: peak at S2 (kmol/m³)"][0] - 0.275) <= 0.01
    s1_start, s1_end = cells["Ex. 4: S1 starts at / falls to (kmol/m³)"]
    s3_start, s3_end = cells["Ex. 4: S3 rises from / to (kmol/m³)"]
    assert (s1_start, s3_start) == (0.600, 0.159)
    assert abs(s1_end - 0.17) <= 0.005 and abs(s3_end - 0.17) <= 0.005


@pytest.mark.parametrize("name", EXAMPLES + ("example2_reduced_1d",))
def test_the_papers_scenes_run_without_a_monotonicity_warning(name):
    """`make demo` is clean: no scene of the paper takes a step below its monotonicity bound
    just after a sudden load (Examples 1-3 lump the capacity for that; Example 4 has no
    sudden load)."""
    import warnings
    from hydrolab.solve import MonotonicityWarning
    with warnings.catch_warnings():
        warnings.simplefilter("error", MonotonicityWarning)
        run(load(name))
