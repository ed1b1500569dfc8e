import numpy as np
import pytest

from hydrolab.problem import Dirichlet, Piecewise, constant, ramp, step, table
from hydrolab.solve import integrate
from hydrolab.problem import layer


def test_time_functions():
    assert constant(3.0)(0.0) == 3.0 and constant(3.0)(1e9) == 3.0
    assert step(2.0)(0.0) == 0.0 and step(2.0)(1e-12) == 2.0
    r = ramp(4.0, duration=2.0, start=1.0)
    assert [r(t) for t in (0.0, 1.0, 2.0, 3.0, 9.0)] == [0.0, 0.0, 2.0, 4.0, 4.0]
    tab = table([0.0, 1.0, 3.0], [0.0, 2.0, -2.0])
    assert tab(2.0) == 0.0 and tab(5.0) == -2.0


@pytest.mark.parametrize("call, name", [
    (lambda: ramp(1.0, duration=0.0), "duration"),
    (lambda: table([0.0, 0.0], [1.0, 2.0]), "times"),
    (lambda: constant(np.nan), "value"),
    (lambda: Dirichlet("p", "left", 0.0), "field"),
    (lambda: Piecewise(breaks=(1.0,), values=(1.0,)), "values"),
    (lambda: layer(n_el=0), "n_el"),
    (lambda: layer(element="line4"), "element"),
    (lambda: list(integrate(layer(), [0.0, 0.0])), "times"),
    (lambda: list(integrate(layer(), [0.0, 1.0], scheme="rk4")), "scheme"),
    (lambda: list(integrate(layer(), [0.0, 1.0], scheme="theta", theta=1.5)), "theta"),
    (lambda: list(integrate(layer(), [0.0, 1.0], scheme="paper-printed", theta=0.0)), "theta"),
    (lambda: list(integrate(layer(), [0.0, 1.0], capacity="diagonal")), "capacity"),
])
def test_bad_input_names_the_parameter(call, name):
    with pytest.raises(ValueError, match=f"^{name}"):
        call()
