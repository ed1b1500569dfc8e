"""Adaptive time stepping: variable-step BDF2 with a local error estimate.

The estimate compares the BDF2 solution with the quadratic extrapolation of the last three
states; for constant steps y_{n+1} − y^P ≈ (11/9) h³ y''' while the BDF2 local error is
y_{n+1} − y(t_{n+1}) ≈ (2/9) h³ y''', so LTE ≈ (2/11)(y_{n+1} − y^P) (Hairer, Nørsett & Wanner, *Solving ODEs I*,
§III.7, for predictor–corrector estimates).  Step sizes are kept on a ladder
Δt0·2^(k/2), so that with the step ratio also on the ladder the factorizations repeat and are
reused; the last step is cut to land on t_end.  The first two steps are backward Euler, and
so are the two after each time a load jumps (a step lands on it and the history restarts
there: the error estimate cannot bridge a jump).
"""
from __future__ import annotations

import math
from typing import Iterator

import numpy as np

from ..problem.system import assemble_system
from .bounds import sudden_loads
from .integrate import (JUMPS, State, check_finite, mechanical_jump, operators_for,
                        start_state, state_of, undrained_jump)
from .newton import as_newton
from .stepping import BACKWARD_EULER, BDF2
from ..errors import InputError

LADDER = math.sqrt(2.0)
SMALLEST = 1e-12      # of max(t, Δt0): a step below it no longer advances t (t + Δt == t)


def _on_ladder(dt: float, dt0: float) -> float:
    """The ladder value Δt0·√2^k not above dt."""
    k = math.floor(math.log(dt / dt0, LADDER) + 1e-9)
    return dt0 * LADDER**k


def load_jumps(problem) -> list[float]:
    """Times (s) at which any load jumps (:func:`~hydrolab.solve.bounds.sudden_loads`): each
    a restart, the error estimate cannot bridge a jump."""
    return sorted({t for t, *_ in sudden_loads(problem)})


def floors(problem) -> tuple[float, float]:
    """The smallest scales of u (m) and c (mol/m³) the error is measured against: 1e-9 of the
    body's largest extent and 1e-6 of c0.  Without them a field that stays at zero (c under
    a load applied from the start, drained) would be measured against its round-off, and
    every step rejected."""
    extent = float(np.ptp(problem.mesh.nodes, axis=0).max())
    return 1e-9 * extent, 1e-6 * problem.material.c0


def _error(y_new, y_pred, n_u, scale_u, scale_c, tol):
    """max over fields of |LTE| / (tol · field scale)."""
    lte = (2.0 / 11.0) * (y_new - y_pred)
    return max(np.abs(lte[:n_u]).max() / (tol * scale_u), np.abs(lte[n_u:]).max() / (tol * scale_c))


def integrate_adaptive(problem, t_end: float, tol: float = 1e-4, dt0: float | None = None,
                       capacity: str = "consistent", solver: str = "auto", outputs=(),
                       stats: dict | None = None, newton="full",
                       log: list | None = None, jump: str = "undrained") -> Iterator[tuple[float, State]]:
    """Yield ``(t, State)`` at the accepted steps up to ``t_end`` (s).

    ``tol``: local error per step relative to the largest |u| and |c| seen so far, never
    less than :func:`floors` (a field that stays at zero is not held to its round-off);
    ``dt0``: the first step (default t_end·1e-7); ``outputs``: times (s) that steps land on
    exactly (besides t_end).  ``stats`` (optional dict) receives "accepted", "rejected" and
    "factorizations".  A nonlinear ``problem.model`` is stepped by Newton (``newton`` and
    ``log`` as in :func:`~hydrolab.solve.integrate.integrate`), the model the fixed steps use.
    ``jump``: a mechanical load applied suddenly just after t = 0 is met by the undrained
    response ("undrained", the state yielded at 0) or by the first step ("smeared"), as in
    :func:`~hydrolab.solve.integrate.integrate`.
    """
    if not (np.isfinite(t_end) and t_end > 0):
        raise InputError(f"t_end = {t_end!r} is out of range: allowed a finite number > 0")
    if not (np.isfinite(tol) and 0 < tol < 1):
        raise InputError(f"tol = {tol!r} is out of range: allowed 0 < tol < 1")
    if jump not in JUMPS:
        raise InputError(f"jump = {jump!r} is out of range: allowed one of {JUMPS}")
    dt0 = t_end * 1e-7 if dt0 is None else dt0
    if not (np.isfinite(dt0) and 0 < dt0 < t_end):
        raise InputError(f"dt0 = {dt0!r} is out of range: allowed 0 < dt0 < t_end")
    system = assemble_system(problem, capacity)
    ops = operators_for(system, solver, as_newton(newton), log)     # Newton for a nonlinear rung
    n_u = system.n_u
    y = start_state(system, ops, 0.0).y
    if jump == "undrained" and mechanical_jump(system, 0.0):
        ops.step_index = 0
        y = undrained_jump(ops, y, 0.0)
        check_finite(y, n_u, 0, 0.0)
    state = state_of(system, y)
    yield 0.0, state
    hist = [(0.0, state.y)]
    floor_u, floor_c = floors(problem)
    scale = [max(np.abs(state.u).max(), floor_u), max(np.abs(state.c).max(), floor_c)]
    counts = {"accepted": 0, "rejected": 0}
    t, dt = 0.0, dt0
    restarts = {float(v) for v in load_jumps(problem) if 0 < v < t_end}
    stops = sorted({float(v) for v in outputs if 0 < v < t_end} | restarts | {float(t_end)})
    while t < t_end * (1 - 1e-12):
        next_stop = next(v for v in stops if v > t * (1 + 1e-12))
        dt_try = min(dt, next_stop - t)
        if dt_try <= SMALLEST * max(t, dt0):
            raise FloatingPointError(
                f"adaptive stepping: the step fell to {dt_try:.3g} s at t = {t:.6g} s "
                f"without meeting tol = {tol:g} (rejected {counts['rejected']} steps); "
                "a load that changes suddenly there can be given as a step time function "
                "(its jump is then a restart), or use fixed steps")
        ops.step_index = counts["accepted"] + 1                 # for Newton's messages
        with np.errstate(over="ignore", invalid="ignore"):      # check_finite reports it
            y_new = _attempt(ops, hist, t + dt_try)
        check_finite(y_new, n_u, counts["accepted"] + 1, t + dt_try)
        if len(hist) >= 3:
            err = _error(y_new, _extrapolate(hist, t + dt_try), n_u, *scale, tol)
            factor = min(2.0, max(0.25, 0.9 * err ** (-1 / 3) if err > 0 else 2.0))
            if err > 1.0:
                counts["rejected"] += 1
                dt = _on_ladder(dt_try * factor, dt0)
                continue
            cut = dt_try < dt                   # shortened to land on an output time
            if factor < 1 or (factor > LADDER and not cut):
                dt = _on_ladder(dt_try * factor, dt0)   # else keep dt (a cut does not shrink it)
        t = next_stop if abs(t + dt_try - next_stop) <= 1e-12 * next_stop else t + dt_try
        hist = (hist + [(t, y_new)])[-3:]
        if t in restarts:                # a load jumps just after t: start again from t,
            hist, dt = [(t, y_new)], dt0  # backward Euler twice, then BDF2 (as at t = 0)
        new = state_of(system, y_new)
        scale = [max(scale[0], np.abs(new.u).max()), max(scale[1], np.abs(new.c).max())]
        counts["accepted"] += 1
        yield t, new
    if stats is not None:
        stats.update(counts, factorizations=ops.linear.n_factorizations)


def _attempt(ops, hist, t1):
    """One step from the last state to t1: backward Euler for the first two, BDF2 after."""
    if len(hist) < 3:
        return BACKWARD_EULER.step(ops, hist[-1:], t1, len(hist))
    return BDF2().step(ops, hist[-2:], t1, len(hist))


def _extrapolate(hist, t_new):
    """Quadratic through the last three (t, y), evaluated at t_new."""
    (t0, y0), (t1, y1), (t2, y2) = hist
    l0 = (t_new - t1) * (t_new - t2) / ((t0 - t1) * (t0 - t2))
    l1 = (t_new - t0) * (t_new - t2) / ((t1 - t0) * (t1 - t2))
    l2 = (t_new - t0) * (t_new - t1) / ((t2 - t0) * (t2 - t1))
    return l0 * y0 + l1 * y1 + l2 * y2
