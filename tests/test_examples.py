"""What the paper reports about its examples, tested on the reproduction (Section 4)."""
import numpy as np
import pytest

from hydrolab.post2d import ion_content
from hydrolab.reproduce import EXAMPLES, KMOL, load
from hydrolab.run import run

EPS = np.finfo(float).eps
C0 = 159.0


@pytest.fixture(scope="module")
def results():
    return {name: run(load(name)) for name in EXAMPLES + ("example2_reduced_1d",)}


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


def test_example4_reaches_the_reported_balance(results):
    r = results["example4_symmetric_load"]
    final = (r.c[-1] + C0) / KMOL
    # the paper gives 0.17: two digits, so ±0.005; the field is uniform at the end
    assert abs(final.mean() - 0.17) <= 0.005
    assert np.ptp(final) <= 1e-4 * final.mean()


def test_example4_s2_peaks_near_0275_then_falls(results):
    r = results["example4_symmetric_load"]
    s2 = (r.probe("S2") + C0) / KMOL
    k = int(np.argmax(s2))
    assert abs(s2[k] - 0.275) <= 0.01                   # the paper's value, read off its Fig. 13
    assert 0 < k < s2.size - 1 and s2[-1] < s2[k] - 0.09
    s1, s3 = ((r.probe(n) + C0) / KMOL for n in ("S1", "S3"))
    assert s1[0] == pytest.approx(0.6) and s3[0] == pytest.approx(0.159)
    assert abs(s1[-1] - 0.17) <= 0.005 and abs(s3[-1] - 0.17) <= 0.005


def test_example4_conserves_its_ions(results):
    """Conservation rests on the zero row sums of Δt K_c: each step leaves a round-off of
    about eps (1 + Δt D/h²) of the content, so 60 steps up to Δt = 4e5 s allow
    10 eps Σ (1 + Δt D/h²) ≈ 3e-11 relative (the closed layer and plate tests, with
    Δt D/h² ≲ 1, meet 1e-12 over 1000 steps)."""
    r = results["example4_symmetric_load"]
    p = load("example4_symmetric_load").problem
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


def test_example1_swells_most_at_the_ends(results):
    """Fig. 2: 'a great deformation in left and right ends, but small change at the centre'."""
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
