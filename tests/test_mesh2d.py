import numpy as np
import pytest

from hydrolab.fem.elements import CELLS, get

from hydrolab.mesh import from_meshio, graded_coordinates, rectangle
from hydrolab.post import interpolate, locate

GMSH = """$MeshFormat
2.2 0 8
$EndMeshFormat
$PhysicalNames
3
1 1 "bottom"
1 2 "top"
2 3 "gel"
$EndPhysicalNames
$Nodes
4
1 0 0 0
2 1 0 0
3 1 1 0
4 0 1 0
$EndNodes
$Elements
4
1 1 2 1 1 1 2
2 1 2 2 3 3 4
3 2 2 3 5 1 2 3
4 2 2 3 5 1 4 3
$EndElements
"""


@pytest.mark.parametrize("element", CELLS[2])
def test_rectangle_covers_the_domain_with_named_sides(element):
    m = rectangle(2.0, 1.0, 4, 3, element, grading={"top": 3.0, "left": 2.0})
    from hydrolab.fem import geometry as pm, kernels as pk
    geo = pm.geometry(get(element), m.nodes[m.cells])
    assert geo.wdet.sum() == pytest.approx(2.0, rel=1e-14)          # area, all cells valid
    assert np.allclose(m.nodes[m.boundaries["top"], 1], 1.0)
    assert np.allclose(m.nodes[m.boundaries["left"], 0], 0.0)
    lengths = {s: np.sum(np.linalg.norm(np.diff(m.nodes[m.facets[s][:, :2]], axis=1), axis=-1))
               for s in ("bottom", "top", "left", "right")}
    assert lengths == pytest.approx({"bottom": 2.0, "top": 2.0, "left": 1.0, "right": 1.0})


def test_grading_ratio_and_bad_input():
    x = graded_coordinates(1.0, 6, ratio_start=4.0, ratio_end=4.0)
    h = np.diff(x)
    assert h[0] < h[2] and h[-1] < h[-3] and x[-1] == pytest.approx(1.0)
    with pytest.raises(ValueError, match="^ratio_end"):
        graded_coordinates(1.0, 4, ratio_end=0.5)
    with pytest.raises(ValueError, match="^grading"):
        rectangle(1.0, 1.0, 2, 2, grading={"middle": 2.0})
    with pytest.raises(ValueError, match="^nx"):
        rectangle(1.0, 1.0, 0, 2)
    with pytest.raises(ValueError, match="^element"):
        rectangle(1.0, 1.0, 2, 2, element="q12")


def test_gmsh_file_through_meshio(tmp_path):
    path = tmp_path / "square.msh"
    path.write_text(GMSH)
    m = from_meshio(path)
    assert m.element == "t3" and m.cells.shape == (2, 3)
    assert sorted(m.facets) == ["bottom", "top"] and m.regions["gel"].tolist() == [0, 1]
    # the second triangle was clockwise in the file: it is turned
    p = m.nodes[m.cells]
    a, b = p[:, 1] - p[:, 0], p[:, 2] - p[:, 0]
    assert np.all(a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0] > 0)


@pytest.mark.parametrize("element", CELLS[2])
def test_probes_interpolate_the_element_field(element):
    m = rectangle(2.0, 1.0, 5, 3, element, grading={"right": 2.0})
    order = get(element).order
    f = lambda p: 1 + 2 * p[:, 0] - 3 * p[:, 1] + (0.5 * p[:, 0] * p[:, 1] if order == 2 else 0)
    pts = np.array([[0.3, 0.7], [2.0, 1.0], [0.0, 0.0], [1.234, 0.5], [1.9, 0.01]])
    assert np.allclose(interpolate(m, get(element), f(m.nodes), pts), f(pts), atol=1e-13)
    with pytest.raises(ValueError, match=r"^points\[1\]"):
        locate(m, get(element), [[0.5, 0.5], [2.5, 0.5]])


def test_quadratic_triangles_through_meshio():
    import meshio
    pts = np.array([[0, 0], [1, 0], [0, 1], [0.5, 0], [0.5, 0.5], [0, 0.5]], dtype=float)
    m = meshio.Mesh(pts, [("triangle6", np.array([[0, 1, 2, 3, 4, 5]])),
                          ("line3", np.array([[0, 1, 3]]))],
                    cell_sets={"bottom": [np.array([], int), np.array([0])]})
    mesh = from_meshio(m)
    assert mesh.element == "t6" and mesh.facets["bottom"].tolist() == [[0, 1, 3]]
    from hydrolab.fem import geometry as pm, kernels as pk
    assert pm.geometry(get("t6"), mesh.nodes[mesh.cells]).wdet.sum() == pytest.approx(0.5)


def test_named_node_sets_and_regions():
    from hydrolab.mesh import with_node_set, with_region
    m = with_region(rectangle(2.0, 1.0, 4, 2), "left_half", lambda c: c[:, 0] < 1.0)
    assert m.regions["left_half"].size == 4
    m = with_node_set(m, "probe", [3])
    assert m.boundaries["probe"].tolist() == [3] and "left" in m.boundaries
    with pytest.raises(ValueError, match="^where"):
        with_node_set(m, "none", lambda xy: xy[:, 0] > 5)


@pytest.mark.parametrize("element", CELLS[2])
def test_every_element_reads_back_through_meshio_and_xdmf(element, tmp_path):
    """The element's own meshio and XDMF names (its file's facts) carry a mesh out and back:
    gmsh-ordered cells through meshio, and the XDMF topology meshio's reader knows."""
    import meshio
    from hydrolab.fem.elements import get as get_element
    from hydrolab.io import xdmf
    from hydrolab.mesh import from_meshio
    m = rectangle(2.0, 1.0, 3, 2, element)
    el = get_element(element)
    out = meshio.Mesh(m.nodes, [(el.meshio, m.cells)])
    back = from_meshio(out)
    assert back.element == element and np.array_equal(back.cells, m.cells)
    xdmf.write(tmp_path, "r", m.nodes, m.cells, el.meshio, np.array([0.0, 1.0]),
               {"c": np.stack([m.nodes[:, 0], 2 * m.nodes[:, 0]])})
    with meshio.xdmf.TimeSeriesReader(str(tmp_path / "r.xdmf")) as reader:
        points, cells = reader.read_points_cells()
        t, data, _ = reader.read_data(1)
    assert cells[0].type == el.meshio and np.array_equal(cells[0].data, m.cells)
    assert np.allclose(data["c"].ravel(), 2 * m.nodes[:, 0])
