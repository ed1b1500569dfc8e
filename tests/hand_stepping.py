"""Stepping a scheme by hand on given operators: for tests that give Newton an excess the
integrator would not choose (the nonlinear terms scaled to zero, say)."""
from hydrolab.solve import initial_state
from hydrolab.solve.stepping import make_scheme


def states(ops, times, scheme: str = "bdf2") -> list:
    """State vectors y at ``times`` (the first the initial state of ``ops.system``), stepped
    by ``scheme`` on ``ops`` as :func:`hydrolab.solve.integrate` steps them."""
    method = make_scheme(scheme)
    past = [(times[0], initial_state(ops.system, times[0]).y)]
    out = [past[0][1]]
    for k, t1 in enumerate(times[1:], start=1):
        ops.step_index = k
        out.append(method.step(ops, past, t1, k))
        past = (past + [(t1, out[-1])])[-max(method.history, 1):]
    return out
