"""The semi-permeable membrane J·n = h (c − c_bath): one facet form (h ∫ N Nᵀ into K_c, its
bath a load), verified against the exact series of the layer behind a skin (eigenvalues
β tan β = Bi), a 2D manufactured solution whose right side is a membrane, the ion balance
across the skin recovered from the states, and its two limits (an open face, a closed one)."""
import dataclasses
import warnings
from pathlib import Path

import numpy as np
import pytest

from hydrolab import Material
from hydrolab.post import fit_rate, ion_content
from hydrolab.problem import Membrane, layer
from hydrolab.solve import MonotonicityWarning, integrate
from hydrolab.verify import analytic, errors, membrane_case, plane_spatial_study, spatial_study
from hydrolab.verify.studies import LENGTH, time_study

EPS = np.finfo(float).eps


def test_the_robin_eigenvalues_solve_their_equation():
    for bi in (0.01, 1.0, 100.0):
        b = analytic.robin_roots(bi, 50)
        assert np.abs(b * np.tan(b) - bi).max() <= 1e-9 * max(bi, 1.0)
        assert np.all((b > np.pi * np.arange(50)) & (b < np.pi * np.arange(50) + np.pi / 2))
    assert analytic.robin_roots(1.0, 1)[0] == pytest.approx(0.8603335890, abs=1e-9)  # C&J table


@pytest.mark.parametrize("element, rate, biot", [("line2", 2.0, 0.1), ("line2", 2.0, 1.0),
                                                  ("line2", 2.0, 10.0), ("line3", 3.0, 1.0)])
def test_the_layer_behind_a_skin_converges_to_the_series_at_the_element_rate(element, rate, biot):
    s = spatial_study(lambda n: membrane_case(biot, n, element), (8, 16, 32), LENGTH, 800)
    assert abs(s["rate_c"] - rate) <= 0.15 and abs(s["rate_u"] - rate) <= 0.15


@pytest.mark.parametrize("scheme", ["bdf2", "tr-bdf2", "backward-euler"])
def test_the_layer_behind_a_skin_keeps_the_time_order(scheme):
    order = 1.0 if scheme == "backward-euler" else 2.0
    s = time_study(membrane_case(1.0, 64, "line3"), (10, 20, 40, 80), scheme)
    assert abs(s["rate_c"] - order) <= 0.1


def test_the_ions_crossing_the_skin_are_the_contents_change():
    """Backward Euler: N_{n+1} − N_n = −Δt h (c_{n+1}(L) − c_bath) to round-off, the content
    from ``post.ion_content`` and the flux from the face's nodal c (not from the solve)."""
    case = membrane_case(3.0, 12, "line2")
    p, h = case.problem, case.problem.membranes[0].h
    times = np.linspace(case.t1, case.t2, 21)
    states = list(integrate(p, times, "backward-euler"))
    right = int(np.argmax(p.mesh.nodes[:, 0]))
    for (t0, s0), (t1, s1) in zip(states, states[1:]):
        change = ion_content(p, s1.u, s1.c) - ion_content(p, s0.u, s0.c)
        crossed = -(t1 - t0) * h * (s1.c[right] - 10.0)
        assert change == pytest.approx(crossed, rel=1e-9, abs=1e3 * EPS * 10.0 * LENGTH)


def test_an_open_skin_is_a_prescribed_c_and_a_shut_one_a_closed_face():
    """Bi → ∞: the exact state behind the skin tends to that of c(L) = c_bath like 1/Bi, and
    the run at Bi = 10³ follows the series to its 16 cells' error (the gap to the run with
    c(L) held is larger: held, the face node starts at c_bath, content the skin must let in);
    Bi → 0: the layer stays uniform and takes up h·c_bath·t per unit area."""
    m = Material()
    t = np.linspace(0.0, 0.2 * LENGTH**2 / m.effective_diffusivity(), 41)
    closed = layer(m, LENGTH, 16, c_b=0.0)
    closed = dataclasses.replace(closed, dirichlet=tuple(d for d in closed.dirichlet if d.field != "c"))
    x = closed.mesh.nodes[:, 0]
    held = analytic.concentration_load(x, t[-1:], m, LENGTH, 10.0)[0][:, 0]
    behind = lambda bi: analytic.membrane_load(x, t[-1:], m, LENGTH, 10.0, bi * m.D / LENGTH)[0][:, 0]
    gaps = [np.abs(behind(bi) - held).max() for bi in (1e2, 1e3, 1e4)]
    assert fit_rate([1e-2, 1e-3, 1e-4], gaps) == pytest.approx(1.0, abs=0.01)
    p = dataclasses.replace(closed, membranes=(Membrane("right", 1e3 * m.D / LENGTH, 10.0),))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", MonotonicityWarning)
        c = list(integrate(p, t, "bdf2"))[-1][1].c
    assert np.abs(c - behind(1e3)).max() <= 1e-2 * 10.0          # h² error of 16 cells, ~4e-3
    tiny = 1e-6 * m.D / LENGTH
    p = dataclasses.replace(closed, membranes=(Membrane("right", tiny, 10.0),))
    s = list(integrate(p, t, "bdf2"))[-1][1]
    assert ion_content(p, s.u, s.c) == pytest.approx(tiny * 10.0 * t[-1], rel=1e-5)


@pytest.mark.parametrize("element", ["q4", "q9"])
def test_a_plate_with_a_membrane_side_converges_at_the_element_rate(element):
    """The 2D manufactured solution with its right side a membrane of Bi = 1 (its bath
    c − J·n/h from the exact fields): the membrane's facet form assembled on the plate's
    edges, plane strain."""
    s = plane_spatial_study(element, biot=1.0)
    rate = 2.0 if element == "q4" else 3.0
    assert abs(s["rate_u"] - rate) <= 0.15 and abs(s["rate_c"] - rate) <= 0.15


def test_bad_membranes_are_refused_naming_the_parameter():
    from hydrolab.errors import InputError
    for bad in (0.0, -1.0, np.inf, "1"):
        with pytest.raises(InputError, match=r"membrane h = .* is out of range: allowed a finite"):
            Membrane("right", bad, 1.0)
    p = layer(c_b=0.0)
    with pytest.raises(InputError, match=r"boundary = 'top' is out of range"):
        dataclasses.replace(p, membranes=(Membrane("top", 1e-6, 1.0),))


def test_a_scene_holds_a_membrane_table_and_refuses_a_bad_one():
    from hydrolab.io.scene import Scene
    from hydrolab.errors import InputError
    data = {"name": "skin", "geometry": {"kind": "line", "length": 1e-3, "n_el": 8},
            "material": {}, "time": {"t_end": 100.0, "n_steps": 10},
            "dirichlet": [{"field": "u", "boundary": "left", "value": 0.0}],
            "membrane": [{"boundary": "right", "h": 1e-9, "c_bath": {"kind": "step", "value": 10.0}}]}
    sc = Scene(data, "skin")
    (m,) = sc.problem.membranes
    assert m.boundary == "right" and m.h == 1e-9 and m.c_bath(1.0) == 10.0
    *_, (t, s) = integrate(sc.problem, sc.times(), **sc.integrator_options())
    assert ion_content(sc.problem, s.u, s.c) > 0                       # ions came in
    for bad, word in (({"boundary": "right", "h": 0.0}, r"membrane\[0\].*h"),
                      ({"boundary": "right", "h": 1e-9, "k": 1}, r"membrane\[0\].*k")):
        with pytest.raises(InputError, match=word):
            Scene(dict(data, membrane=[bad]), "skin")
