"""Time functions that scale boundary values and loads, fields that vary in space and time,
and piecewise-constant initial data.

A time function is a callable of t (s); values are SI.
"""
from __future__ import annotations

import bisect
from dataclasses import dataclass

import numpy as np
from ..errors import InputError

#: the time functions by name, as a scene's ``{kind = ...}`` tables name them
KINDS = ("constant", "ramp", "step", "staircase", "table")


@dataclass(frozen=True)
class TimeFunction:
    """A scalar function of time: use :func:`constant`, :func:`ramp`, :func:`step`,
    :func:`staircase`, :func:`table`.

    ``kind="linear"``: interpolate (times, values), held outside.  ``kind="steps"``:
    ``values[j]`` on (times[j-1], times[j]], so len(values) = len(times) + 1 (a load applied
    just after each listed time).

    >>> f = ramp(2.0, duration=10.0)
    >>> [float(f(t)) for t in (0.0, 5.0, 20.0)]
    [0.0, 1.0, 2.0]
    """

    times: tuple
    values: tuple
    kind: str = "linear"

    def __call__(self, t: float) -> float:
        if len(self.values) == 1:                                 # a constant
            return float(self.values[0])
        if self.kind == "steps":
            return float(self.values[bisect.bisect_left(self.times, t)])
        return float(np.interp(t, self.times, self.values))


def _finite(name: str, value) -> float:
    ok = isinstance(value, (int, float, np.integer, np.floating)) and not isinstance(value, bool)
    if not (ok and np.isfinite(value)):
        raise InputError(f"{name} = {value!r} is out of range: allowed a finite number")
    return float(value)


def constant(value: float) -> TimeFunction:
    """The same value at every time, t = 0 included."""
    v = _finite("value", value)
    return TimeFunction((0.0,), (v,))


def ramp(value: float, duration: float, start: float = 0.0) -> TimeFunction:
    """0 until ``start``, linear to ``value`` over ``duration`` (s), then held."""
    if not (np.isfinite(duration) and duration > 0):
        raise InputError(f"duration = {duration!r} is out of range: allowed a finite number > 0")
    return TimeFunction((float(start), float(start + duration)), (0.0, _finite("value", value)))


def step(value: float, start: float = 0.0) -> TimeFunction:
    """0 for t ≤ ``start`` and ``value`` after: a sudden load applied just after ``start``."""
    return TimeFunction((float(start),), (0.0, _finite("value", value)), kind="steps")


def staircase(increment: float, interval: float, count: int) -> TimeFunction:
    """0 at t = 0, then ``increment`` more on each interval (0, Δ], (Δ, 2Δ], … up to ``count``
    increments: the paper's "0.02 kmol/m³ at each time step" (Example 1) when Δ is the step.

    >>> f = staircase(20.0, 100.0, 3)
    >>> [f(t) for t in (0.0, 50.0, 100.0, 150.0, 1e6)]
    [0.0, 20.0, 20.0, 40.0, 60.0]
    """
    if not (np.isfinite(interval) and interval > 0):
        raise InputError(f"interval = {interval!r} is out of range: allowed a finite number > 0")
    if not (isinstance(count, (int, np.integer)) and count >= 1):
        raise InputError(f"count = {count!r} is out of range: allowed an integer >= 1")
    inc = _finite("increment", increment)
    return TimeFunction(tuple(interval * np.arange(count)), tuple(inc * np.arange(count + 1)),
                        kind="steps")


def table(times, values) -> TimeFunction:
    """Piecewise-linear interpolation of (times, values); held constant outside."""
    t = np.asarray(times, dtype=float)
    v = np.asarray(values, dtype=float)
    if t.ndim != 1 or t.shape != v.shape or t.size < 1:
        raise InputError(f"times, values: shapes {t.shape}, {v.shape} out of range: allowed two "
                         "1D arrays of the same length >= 1")
    if np.any(np.diff(t) <= 0) or not np.all(np.isfinite(t)):
        raise InputError(f"times = {t.tolist()} out of range: allowed finite, strictly increasing")
    if not np.all(np.isfinite(v)):
        raise InputError(f"values = {v.tolist()} out of range: allowed finite numbers")
    return TimeFunction(tuple(t), tuple(v))


@dataclass(frozen=True)
class Field:
    """A value that varies in space and time: ``fn(points, t)`` with points (n, dim) in m
    returns (n,) values (SI).  Used for manufactured solutions and non-uniform loads."""

    fn: object

    def __post_init__(self):
        if not callable(self.fn):
            raise InputError(f"Field: fn = {self.fn!r} is out of range: allowed a function "
                             "fn(points, t) of points (n, dim) in m and t in s")

    def at(self, points: np.ndarray, t: float) -> np.ndarray:
        return np.broadcast_to(np.asarray(self.fn(points, t), dtype=float), points.shape[:1])


@dataclass(frozen=True)
class FunctionOfTime:
    """A plain function of t (s) returning a number: data that depend on time only."""

    fn: object

    def __call__(self, t: float) -> float:
        return _finite(f"value at t = {t:.6g} s", self.fn(t))


def as_time_function(value):
    """Numbers become :func:`constant`; time functions and :class:`Field` pass through; a
    plain callable is a function of t alone (:class:`FunctionOfTime`); anything else is
    refused, naming it."""
    if isinstance(value, (TimeFunction, Field, FunctionOfTime)):
        return value
    if callable(value):
        return FunctionOfTime(value)
    if not isinstance(value, (int, float, np.integer, np.floating)) or isinstance(value, bool):
        raise InputError(f"value = {value!r} is out of range: allowed a number, a time function "
                         "(constant, ramp, step, staircase, table), a Field or a function of t")
    return constant(value)


def bounds(value) -> tuple[float, float] | None:
    """(min, max) a time function takes (None for fields and plain functions of t)."""
    if isinstance(value, TimeFunction):
        return min(value.values), max(value.values)
    return None


def evaluate(value, points: np.ndarray, t: float) -> np.ndarray:
    """A time function or :class:`Field` at points (n, dim) and time t: (n,) values."""
    if isinstance(value, Field):
        return value.at(points, t)
    return np.full(points.shape[0], value(t))


@dataclass(frozen=True)
class Piecewise:
    """Piecewise-constant initial concentration: ``values[k]`` on [breaks[k-1], breaks[k]).

    >>> p = Piecewise(breaks=(1.0,), values=(5.0, 0.0))
    >>> p(np.array([0.5, 1.0, 2.0])).tolist()
    [5.0, 0.0, 0.0]
    """

    breaks: tuple
    values: tuple

    def __post_init__(self):
        if len(self.values) != len(self.breaks) + 1:
            raise InputError(f"values: {len(self.values)} given, out of range: allowed "
                             f"len(breaks) + 1 = {len(self.breaks) + 1}")
        if np.any(np.diff(self.breaks) <= 0):
            raise InputError(f"breaks = {self.breaks} out of range: allowed strictly increasing")

    def __call__(self, x: np.ndarray) -> np.ndarray:
        return np.asarray(self.values, dtype=float)[np.searchsorted(self.breaks, x, side="right")]
