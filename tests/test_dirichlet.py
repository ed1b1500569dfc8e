"""One rule for a dof prescribed by two Dirichlet conditions, in 1D and 2D: the same value
twice is harmless, two different values are an error naming both conditions."""
import numpy as np
import pytest

from hydrolab import Material
from hydrolab.problem import Dirichlet, Field, Traction, constant
from hydrolab.fem.elements import get as line_element
from hydrolab.fem.elements import get as plane_element
from hydrolab.mesh import line
from hydrolab.mesh import rectangle
from hydrolab.problem import Problem, rollers
from hydrolab.problem import Problem
from hydrolab.solve import integrate

L = 1e-3
TIMES = np.linspace(0.0, 2e3, 5)


def column(*concentrations):
    return Problem(line(L, 8, 1), line_element("line2"), Material(),
                   dirichlet=(Dirichlet("u", "left", 0.0),
                              *(Dirichlet("c", "right", v) for v in concentrations)),
                   tractions=(Traction("right", 0.0),))


def plate(*concentrations):
    return Problem(rectangle(2 * L, L, 4, 2), plane_element("q4"), Material(),
                        dirichlet=rollers("left", "bottom")
                        + tuple(Dirichlet("c", "top", v) for v in concentrations))


@pytest.mark.parametrize("build", [column, plate])
def test_the_same_value_twice_changes_nothing(build):
    once = [s for _, s in integrate(build(10.0), TIMES)]
    twice = [s for _, s in integrate(build(10.0, 10.0), TIMES)]
    for a, b in zip(once, twice):
        assert np.array_equal(a.c, b.c) and np.array_equal(a.u, b.u)


@pytest.mark.parametrize("build", [column, plate])
def test_two_values_on_one_dof_are_refused_naming_both(build):
    with pytest.raises(ValueError, match=r"dirichlet\[\d\] .* and dirichlet\[\d\] .* different"):
        build(10.0, 20.0)


def test_fields_that_disagree_are_refused_when_evaluated():
    """Space-time fields cannot be compared before they are evaluated: the first evaluation
    that disagrees is refused, naming both conditions and the node."""
    p = column(constant(10.0), Field(lambda x, t: 10.0 + t))
    with pytest.raises(ValueError, match=r"dirichlet\[1\] .* and dirichlet\[2\] .*\(node 8"):
        list(integrate(p, TIMES))
    same = column(constant(10.0), Field(lambda x, t: 10.0 + 0 * t))
    assert len(list(integrate(same, TIMES))) == TIMES.size
