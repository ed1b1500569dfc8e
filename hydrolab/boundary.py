"""Boundary conditions on named boundaries and the time functions that scale them.

A time function is a callable of t (s).  Boundary values are SI: displacement (m),
concentration increment (mol/m³), traction on the **total** stress σ·n (Pa), outward ion
flux q̄ = J·n (mol/(m² s)).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

FIELDS = ("u", "c", "ux", "uy")   # "u" in 1D; "ux", "uy" in 2D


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
        if self.kind == "steps":
            return float(self.values[int(np.searchsorted(self.times, t, side="left"))])
        return float(np.interp(t, self.times, self.values))


def _finite(name: str, value) -> float:
    if not np.isfinite(value):
        raise ValueError(f"{name} = {value!r} is out of range: allowed a finite number")
    return float(value)


def constant(value: float) -> TimeFunction:
    """The same value at every time, t = 0 included."""
    v = _finite("value", value)
    return TimeFunction((0.0,), (v,))


def ramp(value: float, duration: float, start: float = 0.0) -> TimeFunction:
    """0 until ``start``, linear to ``value`` over ``duration`` (s), then held."""
    if not (np.isfinite(duration) and duration > 0):
        raise ValueError(f"duration = {duration!r} is out of range: allowed a finite number > 0")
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
        raise ValueError(f"interval = {interval!r} is out of range: allowed a finite number > 0")
    if not (isinstance(count, (int, np.integer)) and count >= 1):
        raise ValueError(f"count = {count!r} is out of range: allowed an integer >= 1")
    inc = _finite("increment", increment)
    return TimeFunction(tuple(interval * np.arange(count)), tuple(inc * np.arange(count + 1)),
                        kind="steps")


def table(times, values) -> TimeFunction:
    """Piecewise-linear interpolation of (times, values); held constant outside."""
    t = np.asarray(times, dtype=float)
    v = np.asarray(values, dtype=float)
    if t.ndim != 1 or t.shape != v.shape or t.size < 1:
        raise ValueError(f"times, values: shapes {t.shape}, {v.shape} out of range: allowed two "
                         "1D arrays of the same length >= 1")
    if np.any(np.diff(t) <= 0) or not np.all(np.isfinite(t)) or not np.all(np.isfinite(v)):
        raise ValueError(f"times = {t.tolist()} out of range: allowed finite, strictly increasing")
    return TimeFunction(tuple(t), tuple(v))


@dataclass(frozen=True)
class Field:
    """A value that varies in space and time: ``fn(points, t)`` with points (n, dim) in m
    returns (n,) values (SI).  Used for manufactured solutions and non-uniform loads."""

    fn: object

    def at(self, points: np.ndarray, t: float) -> np.ndarray:
        return np.broadcast_to(np.asarray(self.fn(points, t), dtype=float), points.shape[:1])


def as_time_function(value):
    """Numbers become :func:`constant`; time functions and :class:`Field` pass through."""
    return value if isinstance(value, (TimeFunction, Field)) else constant(value)


def evaluate(value, points: np.ndarray, t: float) -> np.ndarray:
    """A time function or :class:`Field` at points (n, dim) and time t: (n,) values."""
    if isinstance(value, Field):
        return value.at(points, t)
    return np.full(points.shape[0], value(t))


@dataclass(frozen=True)
class Dirichlet:
    """Prescribed ``field`` ("u" or "c") on the nodes of ``boundary``."""

    field: str
    boundary: str
    value: TimeFunction

    def __post_init__(self):
        if self.field not in FIELDS:
            raise ValueError(f"field = {self.field!r} is out of range: allowed one of {FIELDS}")
        object.__setattr__(self, "value", as_time_function(self.value))


@dataclass(frozen=True)
class Traction:
    """Traction t̄ = σ·n on the total stress (Pa) at ``boundary``; Eq. (26)."""

    boundary: str
    value: TimeFunction

    def __post_init__(self):
        object.__setattr__(self, "value", as_time_function(self.value))


@dataclass(frozen=True)
class Flux:
    """Outward ion flux q̄ = J·n (mol/(m² s)) at ``boundary``; Eq. (35) gives F_c = −∫ N q̄."""

    boundary: str
    value: TimeFunction

    def __post_init__(self):
        object.__setattr__(self, "value", as_time_function(self.value))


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
            raise ValueError(f"values: {len(self.values)} given, out of range: allowed "
                             f"len(breaks) + 1 = {len(self.breaks) + 1}")
        if np.any(np.diff(self.breaks) <= 0):
            raise ValueError(f"breaks = {self.breaks} out of range: allowed strictly increasing")

    def __call__(self, x: np.ndarray) -> np.ndarray:
        return np.asarray(self.values, dtype=float)[np.searchsorted(self.breaks, x, side="right")]


def check_boundaries(mesh, element, dirichlet, loads, fields, load_sets: dict) -> None:
    """Refuse, before any assembly: cells that do not fit the element, Dirichlet fields not
    in ``fields``, and boundary names the mesh does not have (Dirichlet conditions name node
    sets, loads name ``load_sets``)."""
    if mesh.cells.shape[1] != element.nen:
        raise ValueError(f"element = {element.name!r} has {element.nen} nodes, the mesh's "
                         f"cells have {mesh.cells.shape[1]}")
    for d in dirichlet:
        if d.field not in fields:
            raise ValueError(f"field = {d.field!r} is out of range: allowed one of {fields}")
    for bc, names in [(d, mesh.boundaries) for d in dirichlet] + [(q, load_sets) for q in loads]:
        if bc.boundary not in names:
            raise ValueError(f"boundary = {bc.boundary!r} is out of range: allowed one of "
                             f"{sorted(names)}")


class DirichletDofs:
    """The dofs that a tuple of :class:`Dirichlet` conditions prescribes, each counted once.

    ``dof_of(field, nodes)`` maps a field name and node indices (n,) to indices into the
    unknown vector (n,).  One rule for every dimension: a dof prescribed by two conditions
    must receive the same value from both.  Two different time functions on one dof are
    refused here, before any work; conditions given by a :class:`Field` are compared when
    evaluated (:meth:`values`), and a disagreement is refused there, naming both conditions.
    """

    def __init__(self, dirichlet, boundaries: dict, points: np.ndarray, dof_of):
        self._conditions = tuple(dirichlet)
        self._nodes = [np.asarray(boundaries[d.boundary], dtype=int) for d in self._conditions]
        self._points = points
        ids = [np.asarray(dof_of(d.field, n), dtype=int) for d, n in zip(self._conditions, self._nodes)]
        every = np.concatenate(ids) if ids else np.zeros(0, dtype=int)
        owner = np.repeat(np.arange(len(ids)), [i.size for i in ids])
        self.ids, first, where = np.unique(every, return_index=True, return_inverse=True)
        self._where, self._owner = where, owner
        again = np.flatnonzero(first[where] != np.arange(every.size))    # repeats of a dof
        self._repeat, self._first = again, first[where[again]]
        self._check_time_functions()

    def _describe(self, k: int) -> str:
        d = self._conditions[k]
        return f"dirichlet[{k}] ({d.field} on {d.boundary!r})"

    def _refuse(self, a: int, b: int, dof_node: int, detail: str) -> None:
        raise ValueError(f"{self._describe(a)} and {self._describe(b)} prescribe different "
                         f"values on the same dof (node {dof_node}{detail}); allowed: each dof "
                         "prescribed once, or twice with the same value")

    def _node(self, position: int) -> int:
        return int(np.concatenate(self._nodes)[position])

    def _check_time_functions(self) -> None:
        for pos, first in zip(self._repeat, self._first):
            a, b = self._owner[first], self._owner[pos]
            va, vb = self._conditions[a].value, self._conditions[b].value
            if not (isinstance(va, Field) or isinstance(vb, Field)) and va != vb:
                self._refuse(a, b, self._node(pos), "")

    def values(self, t: float) -> np.ndarray:
        """Prescribed values at time t (s), (n_fixed,), in the order of :attr:`ids`."""
        parts = [evaluate(d.value, self._points[n], t) for d, n in zip(self._conditions, self._nodes)]
        every = np.concatenate(parts) if parts else np.zeros(0)
        a, b = every[self._first], every[self._repeat]
        bad = np.abs(a - b) > 1e-12 * np.maximum(np.abs(a), np.abs(b))
        if bad.any():
            k = int(np.argmax(bad))
            pos = self._repeat[k]
            self._refuse(self._owner[self._first[k]], self._owner[pos], self._node(pos),
                         f": {a[k]:.6g} and {b[k]:.6g} at t = {t:.6g} s")
        out = np.empty(self.ids.size)
        out[self._where] = every            # repeats carry the same value
        return out
