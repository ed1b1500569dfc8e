"""The coupled 1D system against a manufactured solution in which every term of both
equations is active (``hydrolab/derive/manufactured_line.py``): body force, coupling, capacity,
the c0 ε̇ storage, diffusion, a traction and a flux that vary in time.

Its fields lie in the element's space, so the error is the time scheme's alone: linear in t
they are reproduced to round-off by every scheme; smooth in t the measured order of every
scheme, start-up and variable steps included, is the theoretical one."""
import numpy as np
import pytest

from hydrolab.post import fit_rate
from hydrolab.verify import line_case, nodal_errors

EPS = np.finfo(float).eps
SCHEMES = [("backward-euler", {}), ("crank-nicolson", {}), ("theta", {"theta": 0.75}),
           ("bdf2", {}), ("tr-bdf2", {}), ("crank-nicolson", {"startup": 2}),
           ("paper-corrected", {"theta": 1.0})]


@pytest.mark.parametrize("scheme, options", SCHEMES)
@pytest.mark.parametrize("convention", ["swelling", "printed"])
@pytest.mark.parametrize("element", ["line2", "line3"])
def test_linear_in_time_is_reproduced_to_round_off(element, convention, scheme, options):
    case = line_case(element, 6, convention, smooth=False)
    times = case.t2 * np.array([0.0, 0.1, 0.25, 0.3, 0.6, 1.0])     # steps of three sizes
    eu, ec = nodal_errors(case, times, scheme, **options)
    # ~10 solves of a system with condition number ~1e3 (Jacobi-scaled): 1e5 ulps
    assert eu <= 1e5 * EPS and ec <= 1e5 * EPS


ORDERS = [("backward-euler", {}, 1), ("crank-nicolson", {}, 2), ("theta", {"theta": 0.75}, 1),
          ("tr-bdf2", {}, 2),
          ("bdf2", {}, 2), ("crank-nicolson", {"startup": 2}, 2), ("paper-corrected", {"theta": 1.0}, 1)]


def rates(scheme, options, convention, grid):
    case = line_case("line3", 4, convention)
    ns = (8, 16, 32, 64)
    errs = [nodal_errors(case, case.t2 * grid(np.linspace(0, 1, n + 1)), scheme, "end", **options)
            for n in ns]
    dts = [1.0 / n for n in ns]
    return fit_rate(dts, [e[0] for e in errs]), fit_rate(dts, [e[1] for e in errs])


@pytest.mark.parametrize("scheme, options, order", ORDERS)
@pytest.mark.parametrize("convention", ["swelling", "printed"])
def test_time_order_of_every_scheme(scheme, options, order, convention):
    # no spatial error: the fitted slope of the error at t = T over 4 halvings of Δt is the
    # order to within 0.1 (the next term of the error expansion is one order higher)
    rate_u, rate_c = rates(scheme, options, convention, lambda s: s)
    assert abs(rate_u - order) <= 0.1 and abs(rate_c - order) <= 0.1


@pytest.mark.parametrize("scheme, order", [("bdf2", 2), ("tr-bdf2", 2), ("crank-nicolson", 2), ("backward-euler", 1)])
def test_time_order_on_a_smoothly_varying_grid(scheme, order):
    """t = T sin(πs/2) for uniform s: every step is shorter than the last (variable-step BDF2,
    step ratios from 1 down to 0)."""
    rate_u, rate_c = rates(scheme, {}, "swelling", lambda s: np.sin(np.pi * s / 2))
    assert abs(rate_u - order) <= 0.1 and abs(rate_c - order) <= 0.1
