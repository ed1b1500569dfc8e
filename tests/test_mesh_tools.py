"""Mesh tools: moved meshes (inverted, flattened or non-finite maps refused), the standard
distortion of a rectangle (sides kept, no inversion in its allowed range), nodes found by
position, and the quarter disc (orientation, nodes on the circle, area convergence)."""
import numpy as np
import pytest

from hydrolab.fem.elements import CELLS, ELEMENTS

from hydrolab.fem.geometry import geometry
from hydrolab.mesh import (DISTORTION_LIMITS, distorted, line, moved, nearest_node, nodes_at,
                           quarter_disc, rectangle)

ELEMENT_NAMES = CELLS[2]
RATE = {"q4": 2.0, "t3": 2.0, "q8": 4.0, "q9": 4.0, "t6": 4.0}          # area error ~ h^RATE


def dets(mesh):
    """det J (n_el, nq) at every node and default quadrature point of every cell, written
    here from the shape functions (not through moved's check)."""
    el = ELEMENTS[mesh.element]
    pts = np.vstack([np.asarray(el.nodes, float), el.quadrature()[0]])
    return np.linalg.det(np.einsum("eai,qak->eqik", mesh.nodes[mesh.cells], el.dshape(pts)))


def signed_corner_area(mesh):
    """Shoelace area of each cell's corner polygon (n_el,): > 0 when counter-clockwise."""
    k = 3 if ELEMENTS[mesh.element].reference == "triangle" else 4
    p = mesh.nodes[mesh.cells[:, :k]]
    q = np.roll(p, -1, axis=1)
    return 0.5 * np.sum(p[..., 0] * q[..., 1] - q[..., 0] * p[..., 1], axis=1)


def area(mesh):
    return geometry(ELEMENTS[mesh.element], mesh.nodes[mesh.cells]).wdet.sum()


# --- moved ---------------------------------------------------------------------------------

def test_moved_keeps_cells_and_sets_and_does_not_touch_the_original():
    m = rectangle(2.0, 1.0, 3, 2, "q9")
    before = m.nodes.copy()

    def stretch(p):
        p[:, 0] *= 3.0                          # in place: moved hands fn a copy
        return p

    out = moved(m, stretch)
    assert np.array_equal(m.nodes, before)
    assert np.array_equal(out.nodes[:, 0], 3.0 * before[:, 0])
    assert out.cells is m.cells and out.element == "q9"
    assert all(np.array_equal(out.facets[k], m.facets[k]) for k in m.facets)
    assert area(out) == pytest.approx(6.0, rel=1e-14)


def test_an_inverted_cell_is_refused_and_named():
    m = rectangle(3.0, 1.0, 3, 1)                # cells 0, 1, 2 along x; only cell 2 has x = 3
    fold = lambda p: np.column_stack([np.where(p[:, 0] > 2.0, 4.0 - p[:, 0], p[:, 0]), p[:, 1]])
    with pytest.raises(ValueError, match=r"cell 2 is inverted .*allowed maps that keep every "
                                         r"cell counter-clockwise"):
        moved(m, fold)
    with pytest.raises(ValueError, match="cell 0 is inverted"):
        moved(m, lambda p: p * [-1.0, 1.0])          # a mirror: every cell clockwise


@pytest.mark.parametrize("element", ELEMENT_NAMES)
def test_a_flattened_or_clockwise_mesh_is_refused(element):
    m = rectangle(1.0, 1.0, 2, 2, element)
    with pytest.raises(ValueError, match="cell 0 is (degenerate|inverted)"):
        moved(m, lambda p: p * [1.0, 0.0])
    with pytest.raises(ValueError, match="cell 0 is degenerate"):      # det > 0 by round-off
        moved(m, lambda p: p * [1.0, 1e-14])
    reverse = list(ELEMENTS[element].reverse)
    clockwise = type(m)(m.nodes, m.cells[:, reverse], m.boundaries, m.facets, element)
    with pytest.raises(ValueError, match="cell 0 is inverted"):
        moved(clockwise, lambda p: p)


def test_a_wrongly_shaped_or_non_finite_output_is_refused():
    m = rectangle(1.0, 1.0, 1, 1)
    with pytest.raises(ValueError, match=r"shape \(4, 1\); allowed \(n_nodes, dim\) = \(4, 2\)"):
        moved(m, lambda p: p[:, :1])
    with pytest.raises(ValueError, match=r"node 3 is moved to \[nan, 1.0\]"):
        moved(m, lambda p: np.where(p.sum(axis=1, keepdims=True) == 2, [np.nan, 1.0], p))


# --- distorted -----------------------------------------------------------------------------

@pytest.mark.parametrize("element", ELEMENT_NAMES)
def test_a_distorted_rectangle_keeps_its_sides_and_area(element):
    lx, ly = 2e-3, 1e-3
    m = rectangle(lx, ly, 6, 4, element, grading={"top": 3.0})
    d = distorted(m, 0.9 * DISTORTION_LIMITS[element])
    lines = {"left": (0, 0.0), "right": (0, lx), "bottom": (1, 0.0), "top": (1, ly)}
    for side, (k, value) in lines.items():
        assert np.all(d.nodes[d.boundaries[side], k] == value), side
        assert np.all(d.nodes[d.facets[side].ravel(), k] == value), side
        assert np.array_equal(d.nodes[d.boundaries[side]], m.nodes[m.boundaries[side]])
    inner = np.setdiff1d(np.arange(m.n_nodes), np.concatenate(list(m.boundaries.values())))
    shift = np.abs(d.nodes[inner] - m.nodes[inner]) / [lx, ly]
    assert shift.max() > 0.3 * DISTORTION_LIMITS[element]             # really distorted
    assert area(d) == pytest.approx(lx * ly, rel=1e-12)             # no overlap, no gap
    assert signed_corner_area(d).min() > 0


@pytest.mark.parametrize("element", ELEMENT_NAMES)
def test_no_rectangle_inverts_in_the_allowed_range(element):
    """det J / det J₀ >= 1 − amplitude/limit (the documented bound), on coarse, fine, long and
    strongly graded rectangles, up to just below the limit."""
    rng = np.random.default_rng(1)
    limit = DISTORTION_LIMITS[element]
    for _ in range(40):
        nx, ny = (int(k) for k in rng.integers(1, 10, 2))
        grading = {s: float(10 ** rng.uniform(0, 3)) for s in ("left", "bottom", "top")
                   if rng.random() < 0.5}
        m = rectangle(float(10 ** rng.uniform(-1, 1)), 1.0, nx, ny, element, grading=grading)
        a = limit * rng.choice([0.5, 0.9, 0.999])
        ratio = dets(distorted(m, a)) / dets(m)
        assert ratio.min() >= 1 - a / limit - 1e-12, (nx, ny, grading)


def test_amplitudes_out_of_range_are_refused():
    m = rectangle(1.0, 1.0, 3, 3, "q9")
    for bad in (-0.01, DISTORTION_LIMITS["q9"], np.nan, "0.01"):
        with pytest.raises(ValueError, match=r"amplitude = .* is out of range: allowed 0 <="):
            distorted(m, bad)
    with pytest.raises(ValueError, match="element = 'line2' is out of range"):
        distorted(line(1.0, 4), 0.01)


# --- nodes by position ---------------------------------------------------------------------

def test_nodes_at_finds_nodes_within_a_tolerance_relative_to_the_mesh():
    m = rectangle(2e-3, 1e-3, 4, 2, "q9")          # node spacing 0.25 mm
    ids = [nodes_at(m, p) for p in m.nodes[::7]]
    assert ids == list(range(0, m.n_nodes, 7))
    centre = nearest_node(m, (1e-3, 5e-4))
    tol = 1e-6 * 0.25e-3                         # the default: REL_TOL times the spacing
    assert nodes_at(m, (1e-3 + 0.5 * tol, 5e-4)) == centre
    with pytest.raises(ValueError, match="within tol = 2.5e-10 m of a node"):
        nodes_at(m, (1e-3 + 2 * tol, 5e-4))
    with pytest.raises(ValueError, match=r"point = \[0.001, 0.0005001\] is out of range: .*"
                                         r"is 1e-07 m away"):
        nodes_at(m, (1e-3, 5.001e-4))
    assert nodes_at(m, (1e-3, 5.001e-4), tol=2e-7) == nearest_node(m, (1e-3, 5e-4))
    assert nearest_node(m, (1.9e-3, 0.1e-3)) == nodes_at(m, (2e-3, 0.0))


def test_nodes_at_in_1d_and_bad_points():
    m = line(1.0, 4, order=2)
    assert nodes_at(m, 0.125) == 1 and nodes_at(m, [1.0]) == 8 and nearest_node(m, 0.3) == 2
    with pytest.raises(ValueError, match="point = .* out of range: allowed 1 finite"):
        nodes_at(m, (0.5, 0.0))
    with pytest.raises(ValueError, match="point = .* out of range: allowed 2 finite"):
        nearest_node(rectangle(1.0, 1.0, 1, 1), (np.inf, 0.0))
    with pytest.raises(ValueError, match="tol = -1.0 is out of range"):
        nodes_at(m, 0.5, tol=-1.0)


# --- quarter disc --------------------------------------------------------------------------

@pytest.mark.parametrize("element", ELEMENT_NAMES)
@pytest.mark.parametrize("n", [1, 2, 3, 6])
def test_quarter_disc_cells_are_counter_clockwise_and_on_the_disc(element, n):
    R = 3e-3
    m = quarter_disc(R, n, element)
    assert m.element == element and m.n_el == n * n * (2 if element[0] == "t" else 1)
    assert dets(m).min() > 0 and signed_corner_area(m).min() > 0      # diagonal cells too
    x, y = m.nodes.T
    assert x.min() == 0.0 and y.min() == 0.0 and np.hypot(x, y).max() <= R * (1 + 1e-15)
    assert np.all(x[m.boundaries["axis"]] == 0.0) and np.all(y[m.boundaries["equator"]] == 0.0)
    surface = m.boundaries["surface"]
    assert np.allclose(np.hypot(x[surface], y[surface]), R, rtol=1e-15, atol=0)
    assert np.all(np.diff(np.arctan2(y[surface], x[surface])) > 0)     # counter-clockwise
    p = ELEMENTS[element].order
    assert surface.size == 2 * n * p + 1 and len(np.unique(surface)) == surface.size
    on_arc = np.isclose(np.hypot(x, y), R, rtol=1e-14, atol=0)
    assert np.array_equal(np.flatnonzero(on_arc), np.sort(surface))   # no other node at R
    for name, count in (("axis", n), ("equator", n), ("surface", 2 * n)):
        assert m.facets[name].shape == (count, p + 1)
        assert np.isin(m.facets[name], m.boundaries[name]).all()
    arc = m.facets["surface"]                 # a chain counter-clockwise from (R, 0)
    assert np.array_equal(arc[1:, 0], arc[:-1, 1]) and np.array_equal(m.nodes[arc[0, 0]], [R, 0])
    if p == 2:                                # the midside node at the middle angle
        phi = np.arctan2(m.nodes[arc][..., 1], m.nodes[arc][..., 0])
        assert np.allclose(phi[:, 2], phi[:, :2].mean(axis=1), rtol=0, atol=1e-14)
    assert m.boundaries["left"] is m.boundaries["axis"]
    assert m.facets["bottom"] is m.facets["equator"]


def arc_area(R, n, order):
    """Exact area of the mesh's domain: 2n equal-angle segments θ, chords (order 1) or
    parabolas through the arc's midpoint (order 2, Archimedes: 2/3 chord·height)."""
    theta = np.pi / (4 * n)
    chords = 2 * n * 0.5 * R**2 * np.sin(theta)
    if order == 1:
        return chords
    return chords + 2 * n * (2 / 3) * 2 * R * np.sin(theta / 2) * R * (1 - np.cos(theta / 2))


@pytest.mark.parametrize("element", ELEMENT_NAMES)
def test_quarter_disc_area_converges_at_the_geometric_rate(element):
    R, ns = 2.0, np.array([2, 4, 8, 16, 32])
    areas = np.array([area(quarter_disc(R, int(n), element)) for n in ns])
    order = ELEMENTS[element].order
    assert np.allclose(areas, [arc_area(R, n, order) for n in ns], rtol=1e-13, atol=0)
    err = np.abs(areas - np.pi * R**2 / 4)
    slope = np.polyfit(np.log(1.0 / ns), np.log(err), 1)[0]
    assert slope == pytest.approx(RATE[element], abs=0.3)


def test_quarter_disc_refuses_bad_arguments():
    for kwargs, name in (({"radius": 0.0, "n": 2}, "radius"), ({"radius": 1.0, "n": 0}, "n"),
                         ({"radius": np.nan, "n": 2}, "radius"), ({"radius": 1.0, "n": 2.0}, "n"),
                         ({"radius": 1.0, "n": 2, "element": "line2"}, "element")):
        with pytest.raises(ValueError, match=f"{name} = .* is out of range( for a 2D mesh)?: allowed"):
            quarter_disc(**kwargs)
