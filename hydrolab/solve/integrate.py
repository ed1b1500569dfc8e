"""Time integration of Eqs. (31)-(32) as a generator of ``(t, State)``: the step matrix is
factored once per distinct step size (and BDF2 step ratio) and reused; a step size within
1e-12 (relative) of one already seen counts as that one.  A factor is kept only while its
step size is still to come: after its last use it is released, and its solver's symbolic
analysis serves the next step size.  The same code serves every
dimension and constitutive case; the schemes are in :mod:`hydrolab.solve.stepping`.
"""
from __future__ import annotations

from collections import Counter
from dataclasses import dataclass, field
from typing import Iterator

import numpy as np

from ..problem.ladder import excess_for
from ..problem.system import assemble_system
from .bounds import sudden_loads, warn_if_not_monotone
from .dirichlet import DirichletSolver
from .grids import time_grid
from .newton import Newton, NonlinearOperators, as_newton, equilibrate
from .stepping import DEFAULT_SCHEME, Operators, make_scheme
from ..errors import InputError


@dataclass(frozen=True)
class State:
    """Nodal displacement u (m), (n_nodes,) in 1D or (n_nodes, dim), concentration
    increment c (mol/m³), (n_nodes,), and each rigid plate's displacement along its axis
    (m), (n_plates,) (empty without plates)."""

    u: np.ndarray
    c: np.ndarray
    plate: np.ndarray = field(default_factory=lambda: np.zeros(0))

    @property
    def y(self) -> np.ndarray:
        return np.concatenate([self.u.ravel(), self.c])


def initial_state(system, t0: float = 0.0) -> State:
    """c from the problem's initial concentration (Dirichlet values at t0 imposed) and the
    displacement in equilibrium with it, K_s u = F_s(t0) − χ RT β M c (Eq. (31)).

    When that right-hand side and the prescribed displacements all vanish, u = 0 without
    factoring K_s (the problem is well posed, checked when it was built, so 0 is the
    solution)."""
    n = system.n_u
    c = system.initial_c()
    fixed, g = system.fixed(), system.fixed_values(t0)
    c[fixed[fixed >= n] - n] = g[fixed >= n]
    f_s, _ = system.loads(t0)
    rhs = f_s - system.coupling * (system.M @ c) if c.any() else f_s   # (M not made for c = 0)
    g_u = g[fixed < n]
    if not (rhs.any() or g_u.any()):
        return State(np.zeros(system.u_shape), c)
    solver = DirichletSolver(n, fixed[fixed < n], ties=system.ties())
    u = solver.solve("u", lambda: system.K_s, rhs, g_u)
    return State(u.reshape(system.u_shape), c)


def state_of(system, y: np.ndarray) -> State:
    """The :class:`State` of y = [u, c] (copies), its plates' displacements read off the
    shared unknown of each."""
    u = y[:system.n_u].reshape(system.u_shape).copy()
    return State(u, y[system.n_u:].copy(), y[system.plate_unknowns])


def check_finite(y: np.ndarray, n_u: int, step: int, t: float) -> None:
    """Raise FloatingPointError naming the step, the time and the field if y has NaN or Inf."""
    if np.isfinite(y).all():                      # one pass in the common case
        return
    bad = {name: int(np.sum(~np.isfinite(part))) for name, part in (("c", y[n_u:]), ("u", y[:n_u]))}
    if any(bad.values()):
        where = " and ".join(f"{n} non-finite value(s) in {f}" for f, n in bad.items() if n)
        raise FloatingPointError(f"step {step} (t = {t:.6g} s): {where}; the scheme or the "
                                 "parameters are unstable")


def check_times(times) -> np.ndarray:
    """``times`` as a float array, refused unless 1D, finite, strictly increasing, ≥ 2."""
    t = np.asarray(times, dtype=float)
    if t.ndim != 1 or t.size < 2 or not np.all(np.isfinite(t)) or np.any(np.diff(t) <= 0):
        raise InputError(f"times (shape {t.shape}) out of range: allowed a 1D array of >= 2 "
                         "finite, strictly increasing times (s)")
    return t


def given_times(times, t_end, n_steps, first_step):
    """``times``, or the grid of ``t_end``, ``n_steps`` and ``first_step``: one of the two."""
    grid = {"t_end": t_end, "n_steps": n_steps, "first_step": first_step}
    if times is not None and any(v is not None for v in grid.values()):
        raise InputError("times and t_end/n_steps/first_step are both given: allowed one of "
                         "the two (the times, or the grid that makes them)")
    if times is not None:
        return times
    if t_end is None or n_steps is None:
        raise InputError(f"times = None and t_end = {t_end!r}, n_steps = {n_steps!r}: allowed "
                         "the times (s), or t_end and n_steps (with first_step, a geometric grid)")
    return time_grid(t_end, n_steps, first_step)


def check_scheme_for_model(scheme, model: str) -> None:
    """Refuse the literal Eq. (38) schemes for a nonlinear model (Newton serves the θ family
    and BDF2, whose new content enters with one coefficient)."""
    if model != "linear" and scheme.name.startswith("paper-"):
        raise InputError(f"scheme = {scheme.name!r} is out of range for model = {model!r}: "
                         "allowed the theta family and bdf2")


def check_scheme_for_solver(scheme, solver: str) -> None:
    """Refuse a solver the literal Eq. (38) schemes would not use: their step matrix is not
    symmetric, and they solve it by LU ("auto" or "lu")."""
    if scheme.name.startswith("paper-") and solver not in ("auto", "lu"):
        raise InputError(f"solver = {solver!r} is out of range for scheme = {scheme.name!r}: "
                         "allowed 'auto' or 'lu' (its step matrix is not symmetric: LU)")


JUMPS = ("undrained", "smeared")


def mechanical_jump(system, t0: float) -> bool:
    """Whether a mechanical load (traction, pressure, body force, plate force, prescribed
    displacement) jumps just after t0: :func:`~hydrolab.solve.bounds.sudden_loads`' rule,
    the one the warning and the adaptive restarts use."""
    return any(mech and t == t0 for t, _, mech in sudden_loads(system.problem, t0))


def undrained_jump(ops: Operators, y0: np.ndarray, t0: float, at: float | None = None) -> np.ndarray:
    """The state at t0+ after a sudden load: equilibrium (31) under the loads and prescribed
    values of t0+ (of ``at``, if given), and the ion content of every free node kept (no time
    to diffuse), i.e. the step of any scheme as Δt → 0: [K_s, χRTβM; c0βMᵀ, X] y⁺ = [F_s(0+); m(y0)]."""
    t_plus = np.nextafter(t0, np.inf) if at is None else at
    f_s, _ = ops.loads(t_plus)
    build = lambda: ops.step_matrix(1.0, 1.0, 0.0)
    y = ops.solve(("undrained",), build, f_s, ops.content((1.0, y0)), t_plus, guess=y0)
    ops.linear.release(("undrained",))                # used once
    return y


def start_state(system, ops: Operators, t0: float) -> State:
    """The initial state (:meth:`~hydrolab.problem.Problem`'s ``initial_equilibrium``):
    "drained", the initial c with the displacement in equilibrium with it (Newton's for a
    nonlinear equilibrium row); "undrained", the undrained response at t0 of the undeformed
    body holding the initial c (each free node's content kept, the loads of t0)."""
    state = initial_state(system, t0)
    if system.problem.initial_equilibrium == "undrained":
        y0 = state.y
        y0[:system.n_u] = 0.0
        ops.step_index = 0
        with np.errstate(over="ignore", invalid="ignore"):      # check_finite reports it
            y = undrained_jump(ops, y0, t0, at=t0)
        check_finite(y, system.n_u, 0, t0)
        return state_of(system, y)
    if isinstance(ops, NonlinearOperators):               # a nonlinear equilibrium row
        return State(equilibrate(ops, state.y, t0).reshape(system.u_shape), state.c)
    return state


def operators_for(system, solver: str, newton: Newton, log) -> Operators:
    """The linear :class:`Operators` of ``system``, or Newton's for a nonlinear model (see
    :mod:`hydrolab.problem.ladder`)."""
    excess = excess_for(system.problem)
    if excess is None:
        return Operators(system, solver)
    return NonlinearOperators(system, excess, newton, solver, log)


def integrate(problem, times=None, scheme=DEFAULT_SCHEME, theta: float | None = None,
              capacity: str = "consistent", solver: str = "auto",
              startup: int = 0, newton: str | Newton = "full",
              log: list | None = None, jump: str = "undrained", *, t_end: float | None = None,
              n_steps: int | None = None, first_step: float | None = None
              ) -> Iterator[tuple[float, State]]:
    """Yield ``(t, State)`` at each of ``times`` (s), the first being the initial state.
    Instead of ``times``: ``t_end`` and ``n_steps`` (a uniform grid from 0), with
    ``first_step`` a geometric one (:func:`~hydrolab.solve.grids.time_grid`).

    ``scheme``: a name of :data:`hydrolab.solve.stepping.SCHEMES` (with ``theta`` and
    ``startup`` backward-Euler first steps) or a scheme object; ``solver``: see
    :mod:`hydrolab.solve.linsolve`.  For a nonlinear ``problem.model``, ``newton`` is
    "full", "modified" or a :class:`~hydrolab.solve.newton.Newton`, and ``log`` (a list)
    receives each step's iterations and residuals; the linear model ignores both.

    ``jump``: how a mechanical load applied suddenly just after ``times[0]`` (a ``step``
    time function, or any traction, plate force or prescribed displacement whose value at
    t0+ differs from that at t0) starts.  "undrained" (default): a zero-length step gives
    the undrained response at t0+ (content kept, equilibrium under the new load), and that
    state is the one yielded at t0; the body before the load is the equilibrium of t0.
    "smeared": no such step; the first step of the scheme meets the load.  A load given
    as a number is present from the start: the body starts in equilibrium with it, drained.

    >>> from hydrolab.problem import layer
    >>> run = integrate(layer(c_b=10.0, n_el=4), [0.0, 1e3, 2e3])
    >>> [round(t) for t, _ in run]
    [0, 1000, 2000]
    """
    t = check_times(given_times(times, t_end, n_steps, first_step))
    if jump not in JUMPS:
        raise InputError(f"jump = {jump!r} is out of range: allowed one of {JUMPS}")
    newton = as_newton(newton)
    method = make_scheme(scheme, theta, startup) if isinstance(scheme, str) else scheme
    check_scheme_for_model(method, problem.model)
    check_scheme_for_solver(method, solver)
    system = assemble_system(problem, capacity)
    warn_if_not_monotone(system, t, method.theta, capacity)
    ops = operators_for(system, solver, newton, log)
    y = start_state(system, ops, t[0]).y
    if jump == "undrained" and mechanical_jump(system, t[0]):
        ops.step_index = 0
        with np.errstate(over="ignore", invalid="ignore"):      # check_finite reports it
            y = undrained_jump(ops, y, t[0])
        check_finite(y, system.n_u, 0, t[0])
    state = state_of(system, y)
    yield t[0], state
    past = [(t[0], state.y)]
    sizes = [ops.canonical(dt) for dt in np.diff(t)]       # the step sizes, as the schemes see them
    left = Counter(sizes)
    ops.once = frozenset(s for s, n in left.items() if n == 1)
    for k in range(1, t.size):
        ops.step_index = k
        with np.errstate(over="ignore", invalid="ignore"):      # check_finite reports it
            y = method.step(ops, past, t[k], k)
        check_finite(y, system.n_u, k, t[k])
        left[sizes[k - 1]] -= 1
        if not left[sizes[k - 1]]:                # this size does not come again: its factor
            ops.release_size(sizes[k - 1])        # goes (a geometric grid keeps one at a time)
        past = (past + [(t[k], y)])[-max(method.history, 1):]
        yield t[k], state_of(system, y)
