"""Initial concentrations by geometry (hydrolab.problem.initial): the projection keeps ∫c on
any mesh, stays within the data's range where lumped, and reduces to the cell regions where
the boxes follow the cells."""
import copy

import numpy as np
import pytest

from hydrolab.course.examples import load
from hydrolab.fem.elements import get
from hydrolab.fem.quadrature import gauss_line, gauss_quad, gauss_triangle, subdivided
from hydrolab.io import Scene
from hydrolab.mesh import line, rectangle, with_region
from hydrolab.model import Material
from hydrolab.problem import Boxes, Dirichlet, Problem, Projected, assemble_system, project

EPS = np.finfo(float).eps


def plate(element: str, nx: int = 10, ny: int = 4, initial=0.0, mesh=None):
    mesh = mesh or rectangle(2.0, 1.0, nx, ny, element)
    bcs = (Dirichlet("ux", "left", 0.0), Dirichlet("uy", "bottom", 0.0))
    return Problem(mesh, get(element), Material(), dirichlet=bcs, initial_c=initial)


def content(problem) -> float:
    """∫c_h of the initial field, with the consistent capacity (1ᵀ X c)."""
    return float(np.asarray(assemble_system(problem).X.sum(axis=0)).ravel() @ problem.initial_concentration())


@pytest.mark.parametrize("reference, rule", [("line", gauss_line(2)), ("quad", gauss_quad(2)),
                                             ("triangle", gauss_triangle(3))])
def test_the_composite_rule_integrates_what_its_base_rule_does(reference, rule):
    """On n^dim sub-cells the base rule stays exact for the same degree: x³y (quad), x²y
    (triangle), x³ (line), measured against the exact integrals."""
    pts, w = rule
    if reference == "line":
        pts = pts[:, None]
    p, wc = subdivided(reference, pts, w, 5)
    if reference == "line":
        exact, f = 2.0, p[:, 0] ** 3 + 1
    elif reference == "quad":
        exact, f = 4.0 / 3.0, p[:, 0] ** 3 * p[:, 1] + p[:, 1] ** 2
    else:
        exact, f = 1 / 60, p[:, 0] ** 2 * p[:, 1]
    assert np.sum(wc * f) == pytest.approx(exact, abs=20 * EPS)


@pytest.mark.parametrize("element", ["q4", "t3", "q9", "t6"])
def test_boxes_on_cell_edges_keep_the_integral_exactly(element):
    """A box whose edges lie on cell edges: ∫c_h = value × area to round-off (lumped for
    q4, t3, q9; consistent for t6, whose vertex row sums vanish)."""
    box = Boxes(((0.4, 1.2, 0.25, 0.75),), (3.0,))
    p = plate(element, initial=Projected(box))
    assert content(p) == pytest.approx(3.0 * 0.8 * 0.5, rel=100 * EPS)


@pytest.mark.parametrize("element", ["q4", "t3"])
def test_a_box_across_cells_keeps_the_integral_to_the_rule_error(element):
    """The box's edges cross cells.  Only sub-cells a jump crosses are in error, each by at
    most its measure: a vertical edge crosses one column of sub-cells in each of the ny cells
    of its column, a horizontal one a row in each of nx' cells, so |∫c_h − v·area| ≤
    v · (cells crossed) · (cell area)/n (n sub-cells a side).  Finer sub-cells shrink it."""
    box = Boxes(((0.33, 1.57, 0.11, 0.83),), (2.0,))
    nx, ny, exact = 10, 4, 2.0 * 1.24 * 0.72
    errors = []
    for n in (4, 8, 64):
        p = plate(element, nx, ny, Projected(box, subdivisions=n))
        crossed = 2 * ny + 2 * nx
        bound = 2.0 * crossed * (2.0 / nx) * (1.0 / ny) / n
        errors.append(abs(content(p) - exact))
        assert errors[-1] <= bound
    assert errors[-1] < errors[0]


@pytest.mark.parametrize("element", ["q4", "t3"])
def test_lumped_projection_stays_within_the_data(element):
    """c_i = ∫φ_i f / ∫φ_i with φ_i ≥ 0 is a weighted mean of f: no overshoot at a jump."""
    box = Boxes(((0.33, 1.57, 0.11, 0.83), (1.0, 2.0, 0.0, 0.4)), (2.0, -1.0))
    c = plate(element, initial=Projected(box)).initial_concentration()
    assert c.min() >= -1.0 - 10 * EPS and c.max() <= 2.0 + 10 * EPS
    assert np.any((c > -1.0 + 1e-3) & (c < 0.0 - 1e-3))      # a border value in between


def test_boxes_on_cells_reproduce_the_cell_regions():
    """With box edges on cell edges, Q4's lumped projection gives each node the
    measure-weighted mean of its cells' values: the cell-region initial field exactly."""
    mesh = with_region(rectangle(2.0, 1.0, 10, 4, "q4"), "strip",
                       lambda xy: (xy[:, 0] <= 0.6) & (xy[:, 1] >= 0.5))
    by_cells = plate("q4", mesh=mesh, initial={"strip": 5.0}).initial_concentration()
    by_box = plate("q4", initial=Projected(Boxes(((0.0, 0.6, 0.5, 1.0),), (5.0,))))
    assert np.abs(by_box.initial_concentration() - by_cells).max() <= 10 * EPS * 5.0


@pytest.mark.parametrize("element", ["line2", "line3"])
def test_one_dimensional_boxes(element):
    """In 1D a box is (x0, x1); the integral is kept (the box edges 0.35 and 0.7 fall on
    the sub-cells of 8 per cell of width 0.1) and line2 stays within the data."""
    mesh = line(1.0, 10, int(element[-1]) - 1)
    p = Problem(mesh, get(element), Material(), dirichlet=(Dirichlet("u", "left", 0.0),),
                initial_c=Projected(Boxes(((0.35, 0.7),), (4.0,)), subdivisions=20))
    c = p.initial_concentration()
    assert content(p) == pytest.approx(4.0 * 0.35, rel=100 * EPS)
    if element == "line2":
        assert c.min() >= 0.0 and c.max() <= 4.0


def test_example4_balance_does_not_depend_on_the_mesh():
    """On 40 x 4 cells (0.55 mm: the 0.275 mm strips are half a cell) the initial content
    is that of the strips, c0 + 441 × 0.55/22 = 170.025 mol/m³ on average; cells picked by
    their centroids gave 181.05 here (a whole cell column)."""
    for nx, ny in ((40, 4), (80, 8), (100, 8)):
        data = copy.deepcopy(load("example4_symmetric_load").data)
        data["geometry"].update(nx=nx, ny=ny)
        p = Scene(data).problem
        mean = content(p) / (22e-3 * 4e-3) + p.material.c0
        assert mean == pytest.approx(159.0 + 441.0 * 0.55 / 22, rel=1e-12)


@pytest.mark.parametrize("initial, match", [
    ({"c": 1.0, "boxes": [{"box": [0, 1e-3, 0, 1e-3], "c": 1.0}]}, r"c and boxes given"),
    ({"boxes": [{"box": [1e-3, 0, 0, 1e-3], "c": 1.0}]}, r"boxes\[0\] = .* out of range"),
    ({"boxes": [{"box": [0, 1e-3], "c": 1.0}]}, r"boxes\[0\].box: .* allowed 4 numbers"),
    ({"boxes": []}, r"boxes: \[\] is out of range"),
    ({"boxes": [{"box": [0, 1e-3, 0, 1e-3], "c": -500.0}]}, r"initial_c = -500 .* allowed >= -c0"),
])
def test_bad_boxes_in_a_scene_are_refused_by_name(initial, match):
    data = copy.deepcopy(load("example4_symmetric_load").data)
    data["initial"] = initial
    with pytest.raises(ValueError, match=match):
        Scene(data)


def test_a_projected_function_of_the_wrong_dimension_is_refused():
    with pytest.raises(ValueError, match="a box of dimension 1 for points of dimension 2"):
        project(Boxes(((0.0, 1.0),), (1.0,)), get("q4"), rectangle(2.0, 1.0, 2, 2, "q4"))
