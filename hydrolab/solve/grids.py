"""Time grids: uniform, and geometric (a diffusion spans decades of time, so its steps should
too; what every shipped gallery scene uses)."""
from __future__ import annotations

import numbers

import numpy as np

from ..errors import InputError


def geometric_times(t_end: float, n_steps: int, first_step: float, hold_steps: int = 0) -> np.ndarray:
    """Times (n_steps + 1,) in s from 0 to ``t_end``: ``hold_steps`` equal steps of
    ``first_step``, then sizes growing geometrically (the times themselves in geometric
    progression from the end of the held steps, or from ``first_step``, to ``t_end``).

    >>> geometric_times(100.0, 3, 1.0).round(6).tolist()
    [0.0, 1.0, 10.0, 100.0]
    >>> geometric_times(100.0, 3, 1.0, hold_steps=1).round(6).tolist()
    [0.0, 1.0, 10.0, 100.0]
    """
    real = lambda v: isinstance(v, numbers.Real) and not isinstance(v, bool) and np.isfinite(v)
    if not (real(t_end) and t_end > 0):
        raise InputError(f"t_end = {t_end!r} is out of range: allowed a finite number > 0 (s)")
    if not (isinstance(n_steps, numbers.Integral) and n_steps >= 1):
        raise InputError(f"n_steps = {n_steps!r} is out of range: allowed an integer >= 1")
    if not (real(first_step) and 0 < first_step <= t_end):
        raise InputError(f"first_step = {first_step!r} is out of range: allowed 0 < first_step "
                         f"<= t_end = {t_end} (s)")
    if not (isinstance(hold_steps, numbers.Integral) and 0 <= hold_steps < n_steps
            and hold_steps * first_step < t_end):
        raise InputError(f"hold_steps = {hold_steps!r} is out of range: allowed an integer, "
                         "0 <= hold_steps < n_steps and hold_steps * first_step < t_end")
    hold = int(hold_steps)
    head = first_step * np.arange(hold + 1)
    tail = np.geomspace(max(hold, 1) * first_step, t_end, n_steps - hold + (hold > 0))[(hold > 0):]
    return np.concatenate([head, tail]) if hold else np.concatenate([[0.0], tail])


def time_grid(t_end: float, n_steps: int, first_step: float | None = None,
              hold_steps: int = 0) -> np.ndarray:
    """Times (n_steps + 1,) in s from 0 to ``t_end``: uniform without ``first_step``,
    :func:`geometric_times` with it (a scene's ``[time]`` table and
    :func:`~hydrolab.solve.integrate` keywords both read this).

    >>> time_grid(10.0, 2).tolist(), time_grid(100.0, 2, first_step=10.0).round(6).tolist()
    ([0.0, 5.0, 10.0], [0.0, 10.0, 100.0])
    """
    if first_step is not None:
        return geometric_times(t_end, n_steps, first_step, hold_steps)
    geometric_times(t_end, n_steps, t_end)                 # the same checks of t_end, n_steps
    if hold_steps:
        raise InputError(f"hold_steps = {hold_steps!r} is out of range without first_step: "
                         "allowed 0 (a uniform grid holds nothing)")
    return np.linspace(0.0, t_end, n_steps + 1)
