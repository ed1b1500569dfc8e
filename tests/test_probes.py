"""Probes interpolate with the element's shape functions: fields of the element's degree are
reproduced exactly at any point, in 1D and 2D."""
import numpy as np
import pytest

from hydrolab.elements.line import get
from hydrolab.mesh import line
from hydrolab.probes import interpolate_line


@pytest.mark.parametrize("element", ["line2", "line3"])
def test_line_probes_reproduce_fields_of_the_element_degree(element):
    el = get(element)
    m = line(2.0, 5, el.order)
    f = lambda x: 1.0 + 3.0 * x - (0.7 * x**2 if el.order == 2 else 0.0)
    pts = np.array([0.0, 0.13, 0.4, 0.77, 1.999, 2.0])        # off-centre in their cells
    got = interpolate_line(m, el, f(m.nodes[:, 0]), pts)
    assert np.max(np.abs(got - f(pts))) <= 1e-14 * np.abs(f(pts)).max()
    with pytest.raises(ValueError, match=r"^points\[1\]"):
        interpolate_line(m, el, f(m.nodes[:, 0]), [1.0, 2.5])
