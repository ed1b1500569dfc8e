"""The step matrix is factored once per distinct step size and reused."""
import numpy as np
import pytest

import hydrolab.solve.dirichlet as dirichlet
from hydrolab.solve import integrate
from hydrolab.problem import layer


@pytest.fixture
def count_splu(monkeypatch):
    """Shapes of the matrices factored (whatever the solver)."""
    calls = []

    class Counting(dirichlet.Factorized):
        def __init__(self, a, *args, **kw):
            calls.append(a.shape)
            super().__init__(a, *args, **kw)
    monkeypatch.setattr(dirichlet, "Factorized", Counting)
    return calls


@pytest.mark.parametrize("scheme, expected", [("backward-euler", 1), ("crank-nicolson", 1),
                                              ("bdf2", 2)])      # BDF2: its BE start + itself
def test_one_factorization_for_constant_steps(count_splu, scheme, expected):
    list(integrate(layer(c_b=1.0), np.linspace(0, 100.0, 101), scheme))
    n_nodes = 17
    steps = [s for s in count_splu if s[0] > n_nodes]          # leave out the initial u solve
    assert len(steps) == expected


def test_repeated_step_sizes_reuse_their_factors(count_splu):
    times = np.cumsum([0.0] + [1.0, 2.0] * 20)                  # two sizes, alternating
    list(integrate(layer(c_b=1.0), times, "backward-euler"))
    assert len([s for s in count_splu if s[0] > 17]) == 2


def test_linspace_grids_share_one_factorization(count_splu):
    """np.linspace steps differ in their last bits; they still count as one size."""
    times = np.linspace(0.37, 123.4, 801)
    assert len(set(np.diff(times))) > 1                         # the grid is not bit-uniform
    list(integrate(layer(c_b=1.0), times, "bdf2"))
    assert len([s for s in count_splu if s[0] > 17]) == 2
