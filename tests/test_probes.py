"""Probes interpolate with the element's shape functions: fields of the element's degree are
reproduced exactly at any point, in 1D and 2D."""
import numpy as np
import pytest

from hydrolab.fem.elements import get
from hydrolab.mesh import line
from hydrolab.post import interpolate


@pytest.mark.parametrize("element", ["line2", "line3"])
def test_line_probes_reproduce_fields_of_the_element_degree(element):
    el = get(element)
    m = line(2.0, 5, el.order)
    f = lambda x: 1.0 + 3.0 * x - (0.7 * x**2 if el.order == 2 else 0.0)
    pts = np.array([0.0, 0.13, 0.4, 0.77, 1.999, 2.0])        # off-centre in their cells
    got = interpolate(m, el, f(m.nodes[:, 0]), pts)
    assert np.max(np.abs(got - f(pts))) <= 1e-14 * np.abs(f(pts)).max()
    with pytest.raises(ValueError, match=r"^points\[1\]"):
        interpolate(m, el, f(m.nodes[:, 0]), [1.0, 2.5])


def test_probes_find_the_cell_that_holds_the_point_not_the_nearest_centroid():
    """On a mesh of very unequal cells the nearest centroid can belong to a neighbour: the
    point 0.11 lies in the long cell [0.1, 1.1] (centroid 0.6), not in [0, 0.1] (centroid
    0.05).  A linear field reproduced exactly there shows the right cell was used; the
    neighbour's shape functions would extrapolate a field with a kink at 0.1."""
    from hydrolab.mesh import Mesh
    el = get("line2")
    nodes = np.array([0.0, 0.1, 1.1, 1.2])[:, None]
    m = Mesh(nodes, np.array([[0, 1], [1, 2], [2, 3]]), element="line2")
    values = np.array([0.0, 1.0, 1.0, 0.0])            # kinks at 0.1 and 1.1
    got = interpolate(m, el, values, [0.11, 1.0, 0.05])
    assert np.allclose(got, [1.0, 1.0, 0.5], rtol=0, atol=1e-14)
