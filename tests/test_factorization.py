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


def test_initial_state_skips_the_factorization_when_everything_vanishes(count_splu):
    """c0 = 0, c_b applied from t = 0+, no load, u = 0 prescribed: u0 = 0 without factoring
    K_s; with c_b present at t = 0 the same call factors K_s once and finds the swelling
    displacement."""
    from hydrolab.problem import assemble_system
    from hydrolab.problem.timefunctions import step
    from hydrolab.solve import initial_state
    s0 = initial_state(assemble_system(layer(c_b=step(1.0))))
    assert count_splu == [] and not s0.u.any()
    s1 = initial_state(assemble_system(layer(c_b=1.0)))
    assert count_splu == [(16, 16)] and np.abs(s1.u).max() > 0


def test_bdf2_releases_its_start_up_factor():
    """After the first BDF2 step only BDF2's own factor is kept: peak memory of one factor."""
    from hydrolab.problem import assemble_system
    from hydrolab.solve.stepping import BDF2, Operators
    ops = Operators(assemble_system(layer(c_b=1.0)))
    past = [(0.0, np.zeros(34))]
    for k, t in enumerate((1.0, 2.0, 3.0, 4.0), start=1):
        past = (past + [(t, BDF2().step(ops, past, t, k))])[-2:]
        assert len(ops.linear.factors) == 1
    assert ops.linear.n_factorizations == 2
